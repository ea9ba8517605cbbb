//! criterion benchmarks of every job of `mechgen_bench::all_jobs` (every
//! mechanism of `mechanisms/`: chain poses, stacked J, partitions,
//! reduced_jacobian (and its dense path), pose + J̄, solve_closure from a warm
//! start, the runtime controller's step (cold and warm-started σ_min); f64 and
//! f32; against the interpreter, the hand-written nalgebra implementation and
//! `k`). The methods are checked to agree to 1e-9 before anything is timed.
//!
//! `cargo bench -p mechgen-bench --bench kinematics [-- FILTER]`, e.g.
//! `-- stewart_gough_6ups/reduced_jacobian`. Group = mechanism/function,
//! benchmark = method.

use criterion::{criterion_group, criterion_main, Criterion};
use mechgen_bench::timing::now_ns;
use std::time::Duration;

fn all(c: &mut Criterion) {
    let mut jobs = mechgen_bench::all_jobs();
    let mut names: Vec<(String, String)> = Vec::new();
    for j in &jobs {
        let g = format!("{}/{}", j.mechanism, j.function);
        if !names.iter().any(|(n, _)| n == &g) {
            names.push((g, String::new()));
        }
    }
    for (group, _) in &names {
        let mut g = c.benchmark_group(group.as_str());
        for j in jobs
            .iter_mut()
            .filter(|j| &format!("{}/{}", j.mechanism, j.function) == group)
        {
            let run = &mut j.run;
            g.bench_function(j.method, |b| {
                // The thread's CPU time (see mechgen_bench::timing::now_ns):
                // the machine is shared.
                b.iter_custom(|iters| {
                    let t = now_ns();
                    run(iters);
                    Duration::from_nanos((now_ns() - t).max(0.0) as u64)
                })
            });
        }
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .sample_size(20);
    targets = all
}
criterion_main!(benches);
