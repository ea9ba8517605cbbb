//! Growth with size (the synthetic families of [`crate::families`], generated
//! by build.rs and compiled into [`synthetic`]), operation counts from the
//! generated headers, the cost of the primitives (sin_cos, atan2, sqrt, div)
//! measured here, and the floor they imply.

use crate::timing::{batched, median, median_batched, ms, Timing};
use std::hint::black_box as bb;
use std::time::Duration;

/// The synthetic families, generated at build time.
#[allow(clippy::all, clippy::pedantic, missing_docs, unused)]
pub mod synthetic {
    include!(concat!(env!("OUT_DIR"), "/growth.rs"));
}

/// An operation count read back from a generated header line.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Ops {
    pub add: f64,
    pub mul: f64,
    pub div: f64,
    pub sin_cos: f64,
    pub sqrt: f64,
    pub atan2: f64,
}

impl Ops {
    pub fn flops(&self) -> f64 {
        self.add + self.mul + self.div + self.sqrt
    }
}

/// The count of function `name` in a generated module's header
/// (`//   name: 6 add, 8 mul, 0 div, 4 sin_cos, 0 sqrt, 0 atan2 …`).
pub fn header_ops(source: &str, name: &str) -> Option<Ops> {
    let prefix = format!("//   {name}: ");
    let line = source.lines().find(|l| l.starts_with(&prefix))?;
    let rest = &line[prefix.len()..];
    let mut o = Ops::default();
    for part in rest.split(',').take(6) {
        let mut w = part.split_whitespace();
        let v: f64 = w.next()?.parse().ok()?;
        match w.next()? {
            "add" => o.add = v,
            "mul" => o.mul = v,
            "div" => o.div = v,
            "sin_cos" => o.sin_cos = v,
            "sqrt" => o.sqrt = v,
            "atan2" => o.atan2 = v,
            _ => {}
        }
    }
    Some(o)
}

/// Measured cost of the primitives through `mechgen_runtime::Real` (libm),
/// in ns, and the machine's clock.
#[derive(Clone, Copy, Debug)]
pub struct Primitives {
    pub sin_cos: f64,
    pub atan2: f64,
    pub sqrt: f64,
    pub div: f64,
    pub ghz: f64,
    /// Double-precision flops per cycle at peak (FMA units × lanes × 2).
    pub peak_flops_per_cycle: f64,
}

/// The CPU model and clock from /proc/cpuinfo.
pub fn cpu() -> (String, f64, bool, bool) {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let field = |k: &str| {
        info.lines()
            .find(|l| l.starts_with(k))
            .and_then(|l| l.split(':').nth(1))
            .map(|s| s.trim().to_string())
            .unwrap_or_default()
    };
    let flags = field("flags");
    let has = |f: &str| flags.split_whitespace().any(|x| x == f);
    (
        field("model name"),
        field("cpu MHz").parse::<f64>().unwrap_or(0.0) / 1000.0,
        has("avx512f"),
        has("fma"),
    )
}

pub fn measure_primitives() -> Primitives {
    use mechgen_runtime::Real;
    let xs: Vec<f64> = (0..64).map(|i| 0.1 + 0.05 * i as f64).collect();
    let n = xs.len() as u64;
    let sin_cos = median_batched(
        &mut |iters| {
            for k in 0..iters {
                bb(Real::sin_cos(bb(xs[(k % n) as usize])));
            }
        },
        ms(150),
    );
    let atan2 = median_batched(
        &mut |iters| {
            for k in 0..iters {
                let x = bb(xs[(k % n) as usize]);
                bb(Real::atan2(x, bb(0.7)));
            }
        },
        ms(150),
    );
    let sqrt = median_batched(
        &mut |iters| {
            for k in 0..iters {
                bb(Real::sqrt(bb(xs[(k % n) as usize])));
            }
        },
        ms(150),
    );
    let div = median_batched(
        &mut |iters| {
            for k in 0..iters {
                bb(bb(1.0f64) / bb(xs[(k % n) as usize]));
            }
        },
        ms(150),
    );
    let (_, ghz, avx512, fma) = cpu();
    Primitives {
        sin_cos,
        atan2,
        sqrt,
        div,
        ghz,
        peak_flops_per_cycle: if avx512 {
            32.0
        } else if fma {
            16.0
        } else {
            8.0
        },
    }
}

/// The floor of a count: its flops at the machine's peak plus the
/// transcendentals at their measured cost (ns).
pub fn floor_ns(o: &Ops, p: &Primitives) -> f64 {
    o.flops() / (p.peak_flops_per_cycle * p.ghz) + o.sin_cos * p.sin_cos + o.atan2 * p.atan2
}

/// A stricter floor for straight-line scalar code: 2 scalar FP operations
/// per cycle (two FMA ports) plus the transcendentals.
pub fn scalar_floor_ns(o: &Ops, p: &Primitives) -> f64 {
    o.flops() / (2.0 * p.ghz) + o.sin_cos * p.sin_cos + o.atan2 * p.atan2
}

/// The generated source of each mechanism of `mechanisms/` (generated again,
/// in-process), by name.
pub fn mechanism_sources() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for &name in mechanisms::MECHANISMS {
        // From the file itself (its folder: mjcf/, gepetto/, ...), so that
        // its imports resolve relative to it.
        let m = mechgen::load_mechanism(&mechgen_test_support::yaml_path(name))
            .unwrap_or_else(|d| panic!("{d}"));
        out.push((
            name.to_string(),
            mechgen::generate(&m).expect("generates").source,
        ));
    }
    out
}

/// To stderr: per generated function of the summary, its op count, the
/// floors and measured/floor.
pub fn print_floor_table(rows: &[(String, String, &'static str, f64)]) {
    let p = measure_primitives();
    eprintln!(
        "primitives (median ns, libm through Real): sin_cos {:.2}, atan2 {:.2}, sqrt {:.2}, div {:.2}; {:.2} GHz, peak {} flop/cycle",
        p.sin_cos, p.atan2, p.sqrt, p.div, p.ghz, p.peak_flops_per_cycle
    );
    let sources = mechanism_sources();
    eprintln!("mechanism | function | add mul div sin_cos sqrt atan2 | floor_peak_ns | floor_scalar_ns | measured_ns | measured/floor_peak | measured/floor_scalar");
    for (m, f, method, ns) in rows {
        if *method != "generated" || f.ends_with("_f32") {
            continue;
        }
        let Some((_, src)) = sources.iter().find(|(n, _)| n == m) else {
            continue;
        };
        let parts: Vec<&str> = f.split('+').collect();
        let mut o = Ops::default();
        let mut ok = true;
        for part in parts {
            let name = if part == "fk" {
                "task_pose"
            } else if part == "jacobian" {
                "stacked_jacobian"
            } else {
                part
            };
            match header_ops(src, name) {
                Some(x) => {
                    o = Ops {
                        add: o.add + x.add,
                        mul: o.mul + x.mul,
                        div: o.div + x.div,
                        sin_cos: o.sin_cos + x.sin_cos,
                        sqrt: o.sqrt + x.sqrt,
                        atan2: o.atan2 + x.atan2,
                    }
                }
                None => ok = false,
            }
        }
        if !ok {
            continue;
        }
        let (fp, fs) = (floor_ns(&o, &p), scalar_floor_ns(&o, &p));
        eprintln!(
            "{m} | {f} | {} {} {} {} {} {} | {fp:.1} | {fs:.1} | {ns:.1} | {:.1} | {:.1}",
            o.add,
            o.mul,
            o.div,
            o.sin_cos,
            o.sqrt,
            o.atan2,
            ns / fp,
            ns / fs
        );
    }
}

/// One size of a family: what `bench-growth` reports. The times are per
/// call, over the interleaved rounds of [`run`]: `*_ns` the median of the
/// rounds' medians, `*_fastest_ns` the fastest batch of any round.
#[derive(Clone, Debug)]
pub struct Point {
    pub family: &'static str,
    pub size: usize,
    pub generate_ms: f64,
    pub lines: usize,
    pub fk_ops: Ops,
    pub j_ops: Ops,
    pub jbar_ops: Ops,
    pub fk_ns: f64,
    pub j_ns: f64,
    pub jbar_ns: f64,
    pub fk_fastest_ns: f64,
    pub j_fastest_ns: f64,
    pub jbar_fastest_ns: f64,
}

/// Median time (thread CPU time, see `timing::now_ns`) of parse + generate
/// of `text` (ms), and the source.
pub fn time_generation(name: &str, text: &str, runs: usize) -> (f64, String) {
    let mut times = Vec::new();
    let mut source = String::new();
    for _ in 0..runs {
        let t = crate::timing::now_ns();
        let m = mechgen::parse_mechanism(&format!("growth/{name}.yaml"), text)
            .unwrap_or_else(|d| panic!("{d}"));
        source = mechgen::generate(&m).expect("generates").source;
        times.push((crate::timing::now_ns() - t) * 1e-6);
    }
    (crate::timing::median(&mut times), source)
}

/// FK, J and J̄ timings of one size in one round.
type Times = [Timing; 3];

/// Times one size for a budget per function.
type Timer = Box<dyn FnMut(Duration) -> Times>;

/// A timer of one synthetic module: FK (chain_poses), J (stacked), J̄
/// (reduced_jacobian), at home with small perturbations, each for `budget`.
macro_rules! eval_timer {
    ($m:ident) => {{
        use synthetic::$m as g;
        let home: [f64; g::N] = g::home();
        let qs: Vec<[f64; g::N]> = (0..16)
            .map(|k| core::array::from_fn(|i| home[i] + 1e-3 * ((k * 7 + i) % 5) as f64))
            .collect();
        assert!(g::reduced_jacobian(&qs[0]).is_ok(), "J̄ at home");
        let n = qs.len() as u64;
        Box::new(move |budget: Duration| -> Times {
            let fk = batched(
                &mut |iters| {
                    for k in 0..iters {
                        bb(g::chain_poses(bb(&qs[(k % n) as usize])));
                    }
                },
                budget,
            );
            let j = batched(
                &mut |iters| {
                    for k in 0..iters {
                        bb(g::stacked_jacobian(bb(&qs[(k % n) as usize])));
                    }
                },
                budget,
            );
            let jbar = batched(
                &mut |iters| {
                    for k in 0..iters {
                        let _ = bb(g::reduced_jacobian(bb(&qs[(k % n) as usize])));
                    }
                },
                budget,
            );
            [fk, j, jbar]
        }) as Timer
    }};
}

fn point(family: &'static str, size: usize, text: &str, rounds: &[Times]) -> Point {
    let name = format!("{family}_{size}");
    let (generate_ms, source) = time_generation(&name, text, 3);
    let ops = |f: &str| header_ops(&source, f).unwrap_or_default();
    let med = |k: usize| median(&mut rounds.iter().map(|t| t[k].median).collect::<Vec<_>>());
    let fastest = |k: usize| {
        rounds
            .iter()
            .map(|t| t[k].fastest)
            .fold(f64::INFINITY, f64::min)
    };
    Point {
        family,
        size,
        generate_ms,
        lines: source.lines().count(),
        fk_ops: ops("chain_poses"),
        j_ops: ops("stacked_jacobian"),
        jbar_ops: ops("reduced_jacobian"),
        fk_ns: med(0),
        j_ns: med(1),
        jbar_ns: med(2),
        fk_fastest_ns: fastest(0),
        j_fastest_ns: fastest(1),
        jbar_fastest_ns: fastest(2),
    }
}

/// Every size of both families, timed in `rounds` interleaved rounds (each
/// round times every size once, for `budget_ms / rounds` per function), so
/// that a slow spell of the shared machine falls on every size alike
/// instead of bending the fitted exponent.
pub fn run(budget_ms: u64, rounds: usize) -> Vec<Point> {
    use crate::families::{platform_yaml, serial_yaml};
    let rounds = rounds.max(1);
    let b = ms((budget_ms / rounds as u64).max(1));
    let mut sizes: Vec<(&'static str, usize, String, Timer)> = vec![
        ("serial", 2, serial_yaml(2), eval_timer!(serial_2)),
        ("serial", 4, serial_yaml(4), eval_timer!(serial_4)),
        ("serial", 8, serial_yaml(8), eval_timer!(serial_8)),
        ("serial", 16, serial_yaml(16), eval_timer!(serial_16)),
        ("serial", 32, serial_yaml(32), eval_timer!(serial_32)),
        ("serial", 64, serial_yaml(64), eval_timer!(serial_64)),
        ("platform", 3, platform_yaml(3), eval_timer!(platform_3)),
        ("platform", 4, platform_yaml(4), eval_timer!(platform_4)),
        ("platform", 5, platform_yaml(5), eval_timer!(platform_5)),
        ("platform", 6, platform_yaml(6), eval_timer!(platform_6)),
        ("platform", 7, platform_yaml(7), eval_timer!(platform_7)),
        ("platform", 8, platform_yaml(8), eval_timer!(platform_8)),
        ("platform", 9, platform_yaml(9), eval_timer!(platform_9)),
        ("platform", 10, platform_yaml(10), eval_timer!(platform_10)),
        ("platform", 11, platform_yaml(11), eval_timer!(platform_11)),
        ("platform", 12, platform_yaml(12), eval_timer!(platform_12)),
    ];
    let mut times: Vec<Vec<Times>> = sizes.iter().map(|_| Vec::new()).collect();
    for _ in 0..rounds {
        for (timer, t) in sizes.iter_mut().map(|s| &mut s.3).zip(&mut times) {
            t.push(timer(b));
        }
    }
    sizes
        .iter()
        .zip(&times)
        .map(|((family, size, text, _), t)| point(family, *size, text, t))
        .collect()
}
