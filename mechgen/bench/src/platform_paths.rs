//! The two J̄ strategies of L-leg platforms side by side: the `mechanisms`
//! crate (the per-leg Schur complement, `reduced_jacobian_by_legs`, the
//! default) against the same files generated with
//! `Settings::per_leg_schur(false)` (the structured elimination of J_cp,
//! `generated_tests::platforms::structured`), checked to agree (1e-12)
//! before timing. Method `"structured"` of `reduced_jacobian` in `bench-summary`.

use crate::{check, job, Job, CONFIGS};
use std::hint::black_box as bb;

/// `reduced_jacobian` of the 3-RPR and the 6-UPS by the structured elimination.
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
            jobs.push(job(
                stringify!($m),
                "reduced_jacobian",
                "structured",
                move |iters| {
                    for k in 0..iters {
                        let _ = bb(s::reduced_jacobian(bb(&qs[(k % n) as usize])));
                    }
                },
            ));
        }};
    }
    structured!(planar_gough_stewart);
    structured!(stewart_gough_6ups);
}
