//! A loop of one control step (or its kinematics) for profiling and for
//! steady timings on a shared machine:
//!
//! ```sh
//! MECH=panda FAR=0.3 cargo run --release -p mechanisms --example step_profile
//! ```
//!
//! `MECH`: `panda`, `rigid` (coop_arms_rigid, the default), `contacts`,
//! `four_bar`. `MODE`: empty for `Controller::step_warm`, `kin` for the fused
//! pose + J̄, `kinc` for pose + J̄ + C, `pose` for the task pose alone and
//! `err` for the pose and its error against the desired one (the step's
//! `Posture::error_to`). The 16 configurations are home moved by
//! ±1e-3 per joint; the desired poses are those of configurations `FAR` rad
//! (or m) per joint further away (0.3 by default: the rotation error's atan2
//! path; 0.001: its series). `N` steps (10⁷) in batches of 2,000; it prints
//! the fastest batch's time per step (other jobs on the machine only ever add
//! time) and a checksum of the rates and σ_min, which must not change with a
//! change that keeps the results. Instructions per step:
//! `valgrind --tool=callgrind` of two runs with different `N`.

use mechgen_runtime::control::{Controller, SigmaWarm};
use mechgen_runtime::Mechanism;
use std::hint::black_box as bb;

const BATCH: usize = 2000;

macro_rules! run {
    ($m:ident, $steps:expr, $far:expr, $mode:expr) => {{
        use mechanisms::$m as g;
        let offset = |k: usize, i: usize| 1e-3 * (((k * 7 + i * 3) % 5) as f64 - 2.0);
        let qs: Vec<[f64; g::N]> = (0..16)
            .map(|k| core::array::from_fn(|i| g::HOME[i] + offset(k, i)))
            .collect();
        let targets: Vec<_> = (0..16)
            .map(|k| {
                let step = |i: usize| $far * (((k + i) % 3) as f64 - 1.0);
                g::task_pose(&core::array::from_fn(|i| qs[k][i] + step(i)))
            })
            .collect();
        let ctl = Controller::<f64, { g::N_TASK }>::new([1.0; g::N_TASK]);
        let ff = [0.0; g::N_TASK];
        let model = g::Model;
        let mut warm = SigmaWarm::default();
        let (mut checksum, mut best, mut k) = (0.0, f64::INFINITY, 0usize);
        for _ in 0..($steps / BATCH).max(1) {
            let t = std::time::Instant::now();
            for _ in 0..BATCH {
                let q = bb(&qs[k % 16]);
                match $mode {
                    "kin" => {
                        let _ = bb(&g::task_pose_and_reduced_jacobian(q));
                    }
                    "err" => {
                        use mechgen_runtime::Posture;
                        let p = g::task_pose(q);
                        let e = p.error_to(bb(&targets[k % 16]));
                        checksum += e[0];
                        bb(&e);
                    }
                    "pose" => {
                        let p = g::task_pose(q);
                        bb(&p);
                    }
                    "kinc" => {
                        let _ = bb(&model.task_pose_reduced_jacobian_and_consistency(q));
                    }
                    _ => {
                        if let Ok(o) =
                            ctl.step_warm(&mut warm, &model, q, &targets[k % 16], &ff, &[])
                        {
                            checksum += o.rates[0] + o.status.sigma_min;
                            bb(&o);
                        }
                    }
                }
                k += 1;
            }
            best = best.min(t.elapsed().as_nanos() as f64 / BATCH as f64);
        }
        println!(
            "{} {}: {best:.1} ns (checksum {checksum:.12e})",
            stringify!($m),
            $mode
        );
    }};
}

fn main() {
    let var = |k: &str| std::env::var(k).ok();
    let steps: usize = var("N").and_then(|s| s.parse().ok()).unwrap_or(10_000_000);
    let far: f64 = var("FAR").and_then(|s| s.parse().ok()).unwrap_or(0.3);
    let mode = var("MODE").unwrap_or_default();
    match var("MECH").as_deref() {
        Some("panda") => run!(panda, steps, far, mode.as_str()),
        Some("contacts") => run!(coop_arms_contacts, steps, far, mode.as_str()),
        Some("four_bar") => run!(four_bar, steps, far, mode.as_str()),
        _ => run!(coop_arms_rigid, steps, far, mode.as_str()),
    }
}
