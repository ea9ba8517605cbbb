//! `cargo run --release -p mechgen-bench --bin bench-summary`: a short run of
//! every benchmark (about a minute), one JSON line per (mechanism, function,
//! method) on stdout:
//! `{"mechanism":…,"function":…,"method":…,"median_ns":…,"ratio":…,"fastest_ns":…}`
//! with `ratio` = this method's median / the generated code's and
//! `fastest_ns` the fastest of the batches (the least disturbed by other jobs
//! on the shared machine). Functions ending in
//! `_f32` are the generated code in f32 (ratio 1). Medians of 15 batches of
//! the thread's CPU time (`timing::now_ns`; `MECHGEN_BENCH_WALL=1` for wall
//! time); the machine is shared, so read them as ±10–20 %. `MECHGEN_BENCH_MS` sets the
//! milliseconds per measurement (default 200). Before timing, every method is
//! checked against the generated code to 1e-9 (a mismatch aborts).
//! `MECHGEN_BENCH_FILTER=four_bar,panda/fk` times only the entries whose
//! `mechanism/function` contains one of the comma-separated strings.
//! The floor table (op counts, the cost of sin_cos etc.) goes to stderr.

use mechgen_bench::timing::{batched, budget};
use mechgen_bench::{all_jobs, growth};

fn main() {
    let b = budget(200);
    let mut jobs = all_jobs();
    if let Ok(filter) = std::env::var("MECHGEN_BENCH_FILTER") {
        jobs.retain(|j| {
            let name = format!("{}/{}", j.mechanism, j.function);
            filter.split(',').any(|f| name.contains(f))
        });
    }
    eprintln!(
        "bench-summary: {} measurements of {:?} each; methods agree to 1e-9",
        jobs.len(),
        b
    );
    let mut rows: Vec<(String, String, &'static str, f64)> = Vec::new();
    let mut fastest = Vec::new();
    for j in &mut jobs {
        let t = batched(&mut j.run, b);
        rows.push((j.mechanism.clone(), j.function.clone(), j.method, t.median));
        fastest.push(t.fastest);
    }
    for ((m, f, method, ns), fast) in rows.iter().zip(&fastest) {
        let base = rows
            .iter()
            .find(|(m2, f2, me, _)| m2 == m && f2 == f && *me == "generated")
            .map(|r| r.3)
            .unwrap_or(f64::NAN);
        println!(
            "{{\"mechanism\":\"{m}\",\"function\":\"{f}\",\"method\":\"{method}\",\"median_ns\":{ns:.1},\"ratio\":{:.2},\"fastest_ns\":{fast:.1}}}",
            ns / base
        );
    }
    growth::print_floor_table(&rows);
}
