//! The two trigonometry settings of the generator side by side: the
//! `mechanisms` crate (batched `sin_cos`, the default) against the same files
//! generated with `Trig::Libm` (one `sin_cos` per angle, built by build.rs),
//! checked to agree (1e-12) before timing. Method `"libm"` in `bench-summary`.
//! And the routines themselves on the Panda's seven angles ([`routines`]):
//! `Real::sin_cos_batch` (method `"generated"`, what generated code calls)
//! against the runtime's batched kernel, its inlined one-angle `f64` routine
//! (`trig::sin_cos_inline_f64`, method `"inline"`), `libm` per lane and `std` per lane,
//! in `f64` and `f32`: the measurements behind the default per scalar type.

use crate::{check, job, Job, CONFIGS, TOLERANCE};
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
            let qs: Vec<[f64; g::N]> =
                generated_tests::configuration_arrays(stringify!($m), CONFIGS, 7);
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
                    let _ = bb(&l::task_pose_and_reduced_jacobian(
                        bb(&qs[(k % n) as usize]),
                    ));
                }
            }));
        }};
    }
    pose_and_jbar!(four_bar, "task_pose+reduced_jacobian");
    pose_and_jbar!(panda, "fk+jacobian");
    routines(jobs);
}

/// `sin_cos` of seven angles (the Panda's, cycled) by each routine, `f64`
/// and `f32`, after checking that they agree (4 ulp).
fn routines(jobs: &mut Vec<Job>) {
    use mechgen_runtime::{trig, Real};
    let qs: Vec<[f64; 7]> = generated_tests::configuration_arrays("panda", CONFIGS, 7);
    let q32: Vec<[f32; 7]> = qs.iter().map(|q| q.map(|v| v as f32)).collect();
    for (q, q32) in qs.iter().zip(&q32) {
        let reference = q.map(f64::sin_cos);
        for (name, (s, c)) in [
            ("Real::sin_cos_batch", <f64 as Real>::sin_cos_batch(*q)),
            ("trig::sin_cos_f64", trig::sin_cos_f64(*q)),
            (
                "trig::sin_cos_inline_f64",
                unzip(q.map(trig::sin_cos_inline_f64)),
            ),
            ("libm::sincos", unzip(q.map(libm::sincos))),
        ] {
            for i in 0..7 {
                let err = (s[i] - reference[i].0)
                    .abs()
                    .max((c[i] - reference[i].1).abs());
                check(name, err / (4.0 * f64::EPSILON) * TOLERANCE);
            }
        }
        let reference = q32.map(|x| (x as f64).sin_cos());
        for (name, (s, c)) in [
            (
                "Real::sin_cos_batch f32",
                <f32 as Real>::sin_cos_batch(*q32),
            ),
            ("trig::sin_cos_f32", trig::sin_cos_f32(*q32)),
            ("libm::sincosf", unzip(q32.map(libm::sincosf))),
        ] {
            for i in 0..7 {
                let err = (s[i] as f64 - reference[i].0)
                    .abs()
                    .max((c[i] as f64 - reference[i].1).abs());
                check(name, err / (4.0 * f32::EPSILON as f64) * TOLERANCE);
            }
        }
    }
    let n = CONFIGS;
    macro_rules! time {
        ($qs:expr, $function:literal, $method:literal, $f:expr) => {{
            let qs = $qs.clone();
            jobs.push(job("trig", $function, $method, move |iters| {
                for k in 0..iters as usize {
                    bb($f(bb(qs[k % n])));
                }
            }));
        }};
    }
    time!(
        qs,
        "sin_cos[7]",
        "generated",
        <f64 as Real>::sin_cos_batch::<7>
    );
    time!(qs, "sin_cos[7]", "batched", trig::sin_cos_f64::<7>);
    time!(qs, "sin_cos[7]", "inline", |q: [f64; 7]| q
        .map(trig::sin_cos_inline_f64));
    time!(qs, "sin_cos[7]", "libm", |q: [f64; 7]| q.map(libm::sincos));
    time!(qs, "sin_cos[7]", "std", |q: [f64; 7]| q.map(f64::sin_cos));
    time!(
        q32,
        "sin_cos[7]_f32",
        "generated",
        <f32 as Real>::sin_cos_batch::<7>
    );
    time!(q32, "sin_cos[7]_f32", "batched", trig::sin_cos_f32::<7>);
    time!(q32, "sin_cos[7]_f32", "libm", |q: [f32; 7]| q
        .map(libm::sincosf));
    time!(q32, "sin_cos[7]_f32", "std", |q: [f32; 7]| q
        .map(f32::sin_cos));
}

fn unzip<T: Copy, const K: usize>(v: [(T, T); K]) -> ([T; K], [T; K]) {
    (v.map(|p| p.0), v.map(|p| p.1))
}
