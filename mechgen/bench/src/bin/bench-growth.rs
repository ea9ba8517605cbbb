//! `cargo run --release -p mechgen-bench --bin bench-growth`: how generation
//! and the generated code grow with size, for serial planar chains of 2..64
//! joints and planar platforms of 3..12 RPR legs (families.rs; more than 3
//! legs is the general case n_p < r). One JSON line per size, then the
//! log-log least-squares growth exponents. Every size is timed in
//! `MECHGEN_BENCH_ROUNDS` interleaved rounds (default 5): `*_ns` is the median
//! of the rounds' medians, `*_fastest_ns` the fastest batch of any round (the
//! machine is shared and noisy, and other jobs only ever add time; the
//! exponents are fitted to both). `MECHGEN_BENCH_MS` sets the milliseconds
//! per measurement, over all rounds (default 100).

use mechgen_bench::growth::{run, Point};
use mechgen_bench::timing::loglog_slope;

fn main() {
    let budget = std::env::var("MECHGEN_BENCH_MS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100);
    // Generation of every mechanism of mechanisms/ together (parse + generate,
    // in-process, release build; thread CPU time), median of 5.
    let mut t = Vec::new();
    for _ in 0..5 {
        let start = mechgen_bench::timing::now_ns();
        let n = mechgen_bench::growth::mechanism_sources().len();
        t.push((mechgen_bench::timing::now_ns() - start) * 1e-6);
        assert_eq!(n, mechanisms::MECHANISMS.len());
    }
    println!(
        "{{\"all_mechanisms_generate_ms\":{:.1}}}",
        mechgen_bench::timing::median(&mut t)
    );
    let rounds = std::env::var("MECHGEN_BENCH_ROUNDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let points = run(budget, rounds);
    for p in &points {
        println!(
            "{{\"family\":\"{}\",\"size\":{},\"generate_ms\":{:.2},\"lines\":{},\"fk_ops\":{},\"fk_sin_cos\":{},\"j_ops\":{},\"jbar_ops\":{},\"fk_ns\":{:.1},\"j_ns\":{:.1},\"jbar_ns\":{:.1},\"fk_fastest_ns\":{:.1},\"j_fastest_ns\":{:.1},\"jbar_fastest_ns\":{:.1}}}",
            p.family, p.size, p.generate_ms, p.lines, p.fk_ops.flops(), p.fk_ops.sin_cos, p.j_ops.flops(), p.jbar_ops.flops(), p.fk_ns, p.j_ns, p.jbar_ns, p.fk_fastest_ns, p.j_fastest_ns, p.jbar_fastest_ns
        );
    }
    for family in ["serial", "platform"] {
        let ps: Vec<&Point> = points.iter().filter(|p| p.family == family).collect();
        let x: Vec<f64> = ps.iter().map(|p| p.size as f64).collect();
        let fit = |f: &dyn Fn(&Point) -> f64| {
            let y: Vec<f64> = ps.iter().map(|p| f(p).max(1e-9)).collect();
            loglog_slope(&x, &y)
        };
        println!(
            "{{\"family\":\"{family}\",\"exponents\":{{\"generate_ms\":{:.2},\"lines\":{:.2},\"fk_ops\":{:.2},\"j_ops\":{:.2},\"jbar_ops\":{:.2},\"fk_ns\":{:.2},\"j_ns\":{:.2},\"jbar_ns\":{:.2},\"fk_fastest_ns\":{:.2},\"j_fastest_ns\":{:.2},\"jbar_fastest_ns\":{:.2}}}}}",
            fit(&|p| p.generate_ms),
            fit(&|p| p.lines as f64),
            fit(&|p| p.fk_ops.flops() + p.fk_ops.sin_cos),
            fit(&|p| p.j_ops.flops() + p.j_ops.sin_cos),
            fit(&|p| p.jbar_ops.flops() + p.jbar_ops.sin_cos),
            fit(&|p| p.fk_ns),
            fit(&|p| p.j_ns),
            fit(&|p| p.jbar_ns),
            fit(&|p| p.fk_fastest_ns),
            fit(&|p| p.j_fastest_ns),
            fit(&|p| p.jbar_fastest_ns),
        );
    }
}
