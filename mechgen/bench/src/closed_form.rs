//! The four-bar's closed-form closure (Remark 2) in a control step: from θ1,
//! the passive angles, the task pose and J̄, by the generated
//! `solve_closure_closed_form` and `task_pose_and_reduced_jacobian`, by the
//! fused `closed_form_pose_and_reduced_jacobian`, against
//! the same written by hand in vector form
//! ([`super::hand_written::four_bar_closed_form`]); and the 6-UPS's
//! closed-form inverse kinematics (leg lengths and inverse Jacobian from the
//! platform pose). Checked before timing.

use super::hand_written::{four_bar_closed_form as four_bar_by_hand, TOLERANCE};
use super::{check, job, max_diff_wrapped, Job, CONFIGS};
use mechanisms::four_bar as g;
use std::hint::black_box as bb;

fn generated(t1: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let p = g::solve_closure_closed_form(&[t1], &g::BRANCH).expect("inside");
    let (pose, jbar) = g::task_pose_and_reduced_jacobian(&g::joints(&[t1], &p)).expect("regular");
    (
        p,
        [pose.x, pose.y, pose.phi],
        [jbar[0][0], jbar[1][0], jbar[2][0]],
    )
}

/// The same by the one generated function, `closed_form_pose_and_reduced_jacobian`.
fn fused(t1: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let g::ClosedFormPoseAndJacobian {
        passive: p,
        pose,
        jbar,
    } = g::closed_form_pose_and_reduced_jacobian(&[t1], &g::BRANCH).expect("inside, regular");
    (
        p,
        [pose.x, pose.y, pose.phi],
        [jbar[0][0], jbar[1][0], jbar[2][0]],
    )
}

fn flat(v: ([f64; 3], [f64; 3], [f64; 3])) -> Vec<f64> {
    v.0.into_iter().chain(v.1).chain(v.2).collect()
}

/// The jobs, after the checks.
pub fn jobs(jobs: &mut Vec<Job>) {
    six_ups_inverse_kinematics(jobs);
    let t1s: Vec<f64> = (0..CONFIGS)
        .map(|i| 0.8 + 1.4 * i as f64 / CONFIGS as f64)
        .collect();
    // The branch home is on, as the hand-written code would fix it.
    let home = flat(generated(1.5));
    let sigma = if max_diff_wrapped(&flat(four_bar_by_hand(1.5, 1.0)), &home, &[0, 1, 2, 5]) < 1e-9
    {
        1.0
    } else {
        -1.0
    };
    for &t1 in &t1s {
        let err = max_diff_wrapped(
            &flat(four_bar_by_hand(t1, sigma)),
            &flat(generated(t1)),
            &[0, 1, 2, 5],
        );
        assert!(
            err <= TOLERANCE,
            "four_bar closed form + pose + J_bar by hand: {err:e} (> {TOLERANCE:e})"
        );
        check(
            "four_bar closed_form_pose_and_reduced_jacobian",
            max_diff_wrapped(&flat(fused(t1)), &flat(generated(t1)), &[0, 1, 2, 5]),
        );
    }
    let function = "closed_form+task_pose+reduced_jacobian";
    let ts = t1s.clone();
    jobs.push(job("four_bar", function, "generated", move |iters| {
        for i in 0..iters as usize {
            bb(&generated(bb(ts[i % CONFIGS])));
        }
    }));
    let ts = t1s.clone();
    jobs.push(job("four_bar", function, "generated fused", move |iters| {
        for i in 0..iters as usize {
            bb(&fused(bb(ts[i % CONFIGS])));
        }
    }));
    jobs.push(job("four_bar", function, "hand-written", move |iters| {
        for i in 0..iters as usize {
            bb(&four_bar_by_hand(bb(t1s[i % CONFIGS]), sigma));
        }
    }));
}

/// The 6-UPS's legs and J⁻¹ from the pose: the legs equal the active joints
/// of assembled configurations and J⁻¹ J̄ = I, then timed.
fn six_ups_inverse_kinematics(jobs: &mut Vec<Job>) {
    use mechanisms::stewart_gough_6ups as ups;
    let qs: Vec<[f64; ups::N]> =
        generated_tests::configuration_arrays("stewart_gough_6ups", CONFIGS, 7);
    let poses: Vec<_> = qs.iter().map(ups::task_pose).collect();
    for (q, pose) in qs.iter().zip(&poses) {
        let (legs, jinv) = ups::inverse_kinematics_and_jacobian(pose);
        check(
            "stewart_gough_6ups inverse_kinematics",
            generated_tests::max_diff(&legs, &ups::split(q).0),
        );
        let jbar = ups::reduced_jacobian(q).expect("regular");
        let product = mechgen_runtime::mat_mul(&jinv, &jbar);
        let identity: mechgen_runtime::Matrix<f64, 6, 6> = mechgen_runtime::identity();
        check(
            "stewart_gough_6ups J_inv J_bar = I",
            generated_tests::max_diff(
                &generated_tests::flat_matrix(&product),
                &generated_tests::flat_matrix(&identity),
            ),
        );
    }
    jobs.push(job(
        "stewart_gough_6ups",
        "inverse_kinematics_and_jacobian",
        "generated",
        move |iters| {
            for i in 0..iters as usize {
                bb(&ups::inverse_kinematics_and_jacobian(bb(
                    &poses[i % CONFIGS]
                )));
            }
        },
    ));
}
