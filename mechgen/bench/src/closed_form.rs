//! The four-bar's closed-form closure (Remark 2) in a control step: from θ1,
//! the passive angles, the task pose and J̄, by the generated
//! `solve_closure_closed_form` and `task_pose_and_reduced_jacobian`, against
//! the same written by hand in vector form (circle–circle intersection, then
//! the velocity of the coupler from the rocker's circle); and the 6-UPS's
//! closed-form inverse kinematics (leg lengths and inverse Jacobian from the
//! platform pose). Checked before timing.

use super::{check, job, max_diff_wrapped, Job, CONFIGS};
use mechanisms::four_bar as g;
use std::hint::black_box as bb;

/// θ_p, pose [x, y, phi] and J̄ (3×1) of the four-bar by hand, on the branch
/// `sigma` (±1) of the intersection.
pub fn four_bar_by_hand(t1: f64, sigma: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let (s, c) = t1.sin_cos();
    let a = [-0.5 + 1.2 * c, 1.2 * s];
    let b = [0.5, 0.0];
    // P: 0.6 from the crank tip a (coupler), 1.4 from the pivot b (rocker).
    let d = [b[0] - a[0], b[1] - a[1]];
    let d2 = d[0] * d[0] + d[1] * d[1];
    let k = 0.5 * (0.36 - 1.96 + d2);
    let h = sigma * (0.36 * d2 - k * k).sqrt();
    let r = [(k * d[0] - h * d[1]) / d2, (k * d[1] + h * d[0]) / d2];
    let p = [a[0] + r[0], a[1] + r[1]];
    let n = [p[0] - b[0], p[1] - b[1]];
    let u = r[1].atan2(r[0]);
    let t2 = n[1].atan2(n[0]);
    let passive = [t2, u - t1, u - t2];
    // The task frame: 2.0 along the coupler from a.
    let e = [a[0] + r[0] / 0.3, a[1] + r[1] / 0.3];
    // Rates per unit crank rate: v_P = v_a + ω perp(r) must be normal to n.
    let va = [-1.2 * s, 1.2 * c];
    let omega = -(va[0] * n[0] + va[1] * n[1]) / (-r[1] * n[0] + r[0] * n[1]);
    let ve = [va[0] - omega * (e[1] - a[1]), va[1] + omega * (e[0] - a[0])];
    (passive, [e[0], e[1], u], [ve[0], ve[1], omega])
}

fn generated(t1: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let p = g::solve_closure_closed_form(&[t1], &g::BRANCH).expect("inside");
    let (pose, jbar) = g::task_pose_and_reduced_jacobian(&g::joints(&[t1], &p)).expect("regular");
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
        check("four_bar closed form + pose + J_bar by hand", err);
    }
    let function = "closed_form+task_pose+reduced_jacobian";
    let ts = t1s.clone();
    jobs.push(job("four_bar", function, "generated", move |iters| {
        for i in 0..iters as usize {
            bb(generated(bb(ts[i % CONFIGS])));
        }
    }));
    jobs.push(job("four_bar", function, "hand-written", move |iters| {
        for i in 0..iters as usize {
            bb(four_bar_by_hand(bb(t1s[i % CONFIGS]), sigma));
        }
    }));
}

/// The 6-UPS's legs and J⁻¹ from the pose: the legs equal the active joints
/// of assembled configurations and J⁻¹ J̄ = I, then timed.
fn six_ups_inverse_kinematics(jobs: &mut Vec<Job>) {
    use mechanisms::stewart_gough_6ups as ups;
    let (m, ev) = generated_tests::interpreter("stewart_gough_6ups");
    let qs: Vec<[f64; ups::N]> = generated_tests::configurations(&m, &ev, CONFIGS, 7)
        .iter()
        .map(|q| core::array::from_fn(|i| q[i]))
        .collect();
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
                bb(ups::inverse_kinematics_and_jacobian(
                    bb(&poses[i % CONFIGS]),
                ));
            }
        },
    ));
}
