//! `cargo run --release -p mechgen-bench --bin bench-compare -- OLD.jsonl NEW.jsonl [--band F]`:
//! compares two outputs of `bench-summary` (see `mechgen_bench::compare`).
//! Either side may be several runs, comma-separated (`a.jsonl,b.jsonl`): per
//! row the fastest of their medians is compared.
//! Prints per (mechanism, function, method) the medians, the ratio new/old
//! and the ratio with the run-wide drift removed, marks rows beyond the
//! noise band (`slower`/`faster`), then the drift, the 50/95/100 % spread and
//! the count of marked rows. Exits 1 when a row is slower beyond the band.

use mechgen_bench::compare::{compare, fastest_of, flagged, parse, spread, NOISE_BAND};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut band = NOISE_BAND;
    let mut files = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--band" {
            band = it.next().and_then(|b| b.parse().ok()).unwrap_or_else(|| {
                eprintln!("error: --band takes a factor, e.g. --band 1.35");
                std::process::exit(2)
            });
        } else {
            files.push(a.clone());
        }
    }
    let [old, new] = files.as_slice() else {
        eprintln!("usage: bench-compare OLD.jsonl[,OLD2.jsonl…] NEW.jsonl[,NEW2.jsonl…] [--band F]  (outputs of bench-summary)");
        std::process::exit(2)
    };
    let read = |list: &String| {
        let runs: Vec<_> = list
            .split(',')
            .map(|p| {
                parse(&std::fs::read_to_string(p).unwrap_or_else(|e| {
                    eprintln!("error: {p}: {e}");
                    std::process::exit(2)
                }))
            })
            .collect();
        fastest_of(&runs)
    };
    let c = compare(&read(old), &read(new));
    println!("| mechanism | function | method | old ns | new ns | new/old | drift removed | |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut slower = 0;
    let mut faster = 0;
    for r in &c.rows {
        let mark = if !flagged(r, band) {
            ""
        } else if r.normalized > 1.0 {
            slower += 1;
            "slower"
        } else {
            faster += 1;
            "faster"
        };
        let (m, f, me) = &r.key;
        println!(
            "| {m} | {f} | {me} | {:.1} | {:.1} | {:.3} | {:.3} | {mark} |",
            r.old_ns, r.new_ns, r.ratio, r.normalized
        );
    }
    for (what, keys) in [("only in OLD", &c.only_old), ("only in NEW", &c.only_new)] {
        for (m, f, me) in keys {
            println!("{what}: {m} {f} {me}");
        }
    }
    println!(
        "\n{} rows; drift (geometric mean of new/old) {:.3}; spread of the drift-removed ratios: \
         50 % within x{:.3}, 95 % within x{:.3}, all within x{:.3}",
        c.rows.len(),
        c.drift,
        spread(&c.rows, 0.5),
        spread(&c.rows, 0.95),
        spread(&c.rows, 1.0)
    );
    println!("beyond the band x{band}: {slower} slower, {faster} faster");
    if slower > 0 {
        std::process::exit(1);
    }
}
