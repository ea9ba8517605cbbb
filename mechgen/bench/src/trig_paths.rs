//! The two trigonometry settings of the generator side by side: the
//! `mechanisms` crate (batched `sin_cos`, the default) against the same files
//! generated with `Trig::Libm` (one `sin_cos` per angle, built by build.rs),
//! checked to agree (1e-12) before timing. Method `"libm"` in `bench-summary`.

use crate::{check, job, Job, CONFIGS};
use generated_tests::FlatPose;
use std::hint::black_box as bb;

/// The modules generated with `Trig::Libm`: `libm_trig::four_bar`, `libm_trig::panda`.
pub mod libm_trig {
    include!(concat!(env!("OUT_DIR"), "/libm_trig.rs"));
}

/// Four-bar pose + J̄ (all angles given) and Panda FK + Jacobian, libm path.
pub fn jobs(jobs: &mut Vec<Job>) {
    macro_rules! pose_and_jbar {
        ($m:ident, $function:literal) => {{
            use libm_trig::$m as l;
            use mechanisms::$m as g;
            let (mech, ev) = generated_tests::interpreter(stringify!($m));
            let qs: Vec<[f64; g::N]> = generated_tests::configurations(&mech, &ev, CONFIGS, 7)
                .iter()
                .map(|q| core::array::from_fn(|i| q[i]))
                .collect();
            for q in &qs {
                let (pb, jb) = g::task_pose_and_reduced_jacobian(q).expect("regular");
                let (pl, jl) = l::task_pose_and_reduced_jacobian(q).expect("regular");
                let diff = |a: &[f64], b: &[f64]| generated_tests::max_diff(a, b);
                let err = diff(
                    &generated_tests::flat_matrix(&jb),
                    &generated_tests::flat_matrix(&jl),
                )
                .max(diff(&pb.flat(), &pl.flat()));
                check(concat!(stringify!($m), " batched vs libm trig"), err * 1e3);
            }
            let n = CONFIGS as u64;
            jobs.push(job(stringify!($m), $function, "libm", move |iters| {
                for k in 0..iters {
                    let _ = bb(l::task_pose_and_reduced_jacobian(bb(&qs[(k % n) as usize])));
                }
            }));
        }};
    }
    pose_and_jbar!(four_bar, "task_pose+reduced_jacobian");
    pose_and_jbar!(panda, "fk+jacobian");
}
