//! The two J̄ strategies of L-leg platforms side by side: the `mechanisms`
//! crate (the per-leg Schur complement, `reduced_jacobian_by_legs`, the
//! default) against the same files generated with
//! `Settings::per_leg_schur(false)` (the structured elimination of J_cp,
//! `generated_tests::platforms::structured`), checked to agree (1e-12)
//! before timing. Method `"structured"` of `reduced_jacobian` and
//! `solve_closure` in `bench-summary` (the closure solve's Newton step and
//! branch invariant by the legs against the structured elimination and the
//! dense determinant), and method `"with J̄"` of `control_step` (the law with
//! J̄, against the closed-form inverse Jacobian of the "generated" row).

use crate::{check, job, warm_start, Job, CONFIGS};
use std::hint::black_box as bb;

/// `reduced_jacobian` and `solve_closure` of the 3-RPR and the 6-UPS by the
/// structured elimination, and their control step with J̄.
pub fn jobs(jobs: &mut Vec<Job>) {
    macro_rules! structured {
        ($m:ident) => {{
            use generated_tests::platforms::structured::$m as s;
            use mechanisms::$m as g;
            let qs: Vec<[f64; g::N]> =
                generated_tests::configuration_arrays(stringify!($m), CONFIGS, 7);
            for q in &qs {
                let err = generated_tests::max_diff(
                    &generated_tests::flat_matrix(&g::reduced_jacobian(q).expect("regular")),
                    &generated_tests::flat_matrix(&s::reduced_jacobian(q).expect("regular")),
                );
                check(
                    concat!(stringify!($m), " per-leg vs structured J̄"),
                    err * 1e3,
                );
            }
            let n = CONFIGS as u64;
            let qs2 = qs.clone();
            jobs.push(job(
                stringify!($m),
                "reduced_jacobian",
                "structured",
                move |iters| {
                    for k in 0..iters {
                        let _ = bb(&s::reduced_jacobian(bb(&qs2[(k % n) as usize])));
                    }
                },
            ));
            // The closure solve by the structured elimination and the dense
            // det J_cp branch invariant (the "generated" row: by the legs,
            // platform_newton.rs), from the warm starts of lib.rs's row.
            let warm: Vec<[f64; g::N_PASSIVE]> =
                qs.iter().map(|q| warm_start(&g::split(q).1)).collect();
            let opts = mechgen_runtime::SolveOptions::<f64>::default();
            for (q, w) in qs.iter().zip(&warm) {
                let a = g::split(q).0;
                let (ours, theirs) = (
                    g::solve_closure(&a, w, &opts).expect("converges"),
                    s::solve_closure(&a, w, &opts).expect("converges"),
                );
                check(
                    concat!(stringify!($m), " solve_closure by legs vs structured"),
                    generated_tests::max_diff(&ours.passive, &theirs.passive) * 1e3,
                );
            }
            let qs2 = qs.clone();
            jobs.push(job(
                stringify!($m),
                "solve_closure",
                "structured",
                move |iters| {
                    for k in 0..iters {
                        let i = (k % n) as usize;
                        let (a, _) = s::split(&qs2[i]);
                        let _ = bb(&s::solve_closure(bb(&a), bb(&warm[i]), &opts));
                    }
                },
            ));
            // The control step with J̄ (the law as before the closed-form
            // inverse Jacobian; the "generated" row takes it, lib.rs).
            let law = generated_tests::JbarLaw::new(g::Model, true);
            let ctl =
                mechgen_runtime::control::Controller::<f64, { g::N_TASK }>::new([1.0; g::N_TASK]);
            let targets: Vec<_> = (0..CONFIGS)
                .map(|i| g::task_pose(&qs[(i + 1) % CONFIGS]))
                .collect();
            let ff = [0.0; g::N_TASK];
            for (q, t) in qs.iter().zip(&targets) {
                let (a, b) = (
                    ctl.step(&g::Model, q, t, &ff, &[]).expect("regular"),
                    ctl.step(&law, q, t, &ff, &[]).expect("regular"),
                );
                check(
                    concat!(stringify!($m), " control step by J̄⁻¹ vs J̄"),
                    generated_tests::max_diff(&a.rates, &b.rates) * 1e3,
                );
            }
            jobs.push(job(
                stringify!($m),
                "control_step",
                "with J̄",
                move |iters| {
                    for k in 0..iters {
                        let i = (k % n) as usize;
                        let _ = bb(&ctl.step(&law, bb(&qs[i]), &targets[i], &ff, &[]));
                    }
                },
            ));
        }};
    }
    structured!(planar_gough_stewart);
    structured!(stewart_gough_6ups);
}
