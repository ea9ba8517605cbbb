//! The parallel platforms against their closed-form inverse kinematics, an
//! independent check of J̄ and of the closure solve: a leg's length is the
//! distance between its base and platform points, and the inverse Jacobian
//! whose rows are [u_iᵀ, ((R a_i) × u_i)ᵀ] (ḋ_i = u_i · (v + ω × R a_i)) is
//! the inverse of J̄.

use generated_tests::{configurations, interpreter};
use mechanisms::{planar_gough_stewart as rpr, stewart_gough_6ups as ups};
use nalgebra::{Matrix3, Matrix6, Vector3};

fn deg(v: f64) -> f64 {
    v.to_radians()
}

#[test]
fn six_ups_legs_and_inverse_jacobian() {
    let b = [-15.0, 15.0, 105.0, 135.0, 225.0, 255.0].map(deg);
    let p = [-45.0, 45.0, 75.0, 165.0, 195.0, 285.0].map(deg);
    let (m, ev) = interpreter("stewart_gough_6ups");
    for q in configurations(&m, &ev, 8, 11) {
        let q: [f64; ups::N] = q.try_into().unwrap();
        let pose = ups::task_pose(&q);
        let pos = Vector3::from(pose.position);
        let r = Matrix3::from_fn(|i, j| pose.rotation[i][j]);
        let jbar = ups::reduced_jacobian(&q).expect("regular");
        let jbar = Matrix6::from_fn(|i, j| jbar[i][j]);
        let mut inverse = Matrix6::zeros();
        let d = [
            ups::joint::D1,
            ups::joint::D2,
            ups::joint::D3,
            ups::joint::D4,
            ups::joint::D5,
            ups::joint::D6,
        ];
        for i in 0..6 {
            let base = Vector3::new(b[i].cos(), b[i].sin(), 0.0);
            let ra = r * Vector3::new(0.5 * p[i].cos(), 0.5 * p[i].sin(), 0.0);
            let leg = pos + ra - base;
            assert!(
                (leg.norm() - q[d[i]]).abs() < 1e-10,
                "leg {i}: {} vs d = {}",
                leg.norm(),
                q[d[i]]
            );
            let u = leg / leg.norm();
            let w = ra.cross(&u);
            for k in 0..3 {
                inverse[(i, k)] = u[k];
                inverse[(i, 3 + k)] = w[k];
            }
        }
        let err = (inverse * jbar - Matrix6::identity()).amax();
        assert!(err < 1e-9, "J_inv J_bar - I = {err}");
        // The generated closed form: the same legs and rows, and J⁻¹ J̄ = I.
        let (legs, jinv) = ups::inverse_kinematics_and_jacobian(&pose);
        assert_eq!(legs, ups::inverse_kinematics(&pose));
        let generated = Matrix6::from_fn(|i, j| jinv[i][j]);
        for i in 0..6 {
            assert!((legs[i] - q[d[i]]).abs() < 1e-12, "leg {i}");
        }
        assert!((generated - inverse).amax() < 1e-12);
        let err = (generated * jbar - Matrix6::identity()).amax();
        assert!(err < 1e-12, "generated J_inv J_bar - I = {err}");
    }
}

#[test]
fn three_rpr_legs_and_inverse_jacobian() {
    let b = [90.0, 210.0, 330.0].map(deg);
    let g = [30.0, 150.0, 270.0].map(deg);
    let (m, ev) = interpreter("planar_gough_stewart");
    for q in configurations(&m, &ev, 8, 12) {
        let q: [f64; rpr::N] = q.try_into().unwrap();
        let pose = rpr::task_pose(&q);
        let (c, s) = (pose.phi.cos(), pose.phi.sin());
        let jbar = rpr::reduced_jacobian(&q).expect("regular");
        let jbar = Matrix3::from_fn(|i, j| jbar[i][j]);
        let mut inverse = Matrix3::zeros();
        let d = [rpr::joint::D2, rpr::joint::D5, rpr::joint::D8];
        for i in 0..3 {
            let base = (2.0 * b[i].cos(), 2.0 * b[i].sin());
            let ra = (
                0.5 * (c * g[i].cos() - s * g[i].sin()),
                0.5 * (s * g[i].cos() + c * g[i].sin()),
            );
            let leg = (pose.x + ra.0 - base.0, pose.y + ra.1 - base.1);
            let len = leg.0.hypot(leg.1);
            assert!((len - q[d[i]]).abs() < 1e-10, "leg {i}");
            let u = (leg.0 / len, leg.1 / len);
            inverse[(i, 0)] = u.0;
            inverse[(i, 1)] = u.1;
            inverse[(i, 2)] = ra.0 * u.1 - ra.1 * u.0;
        }
        let err = (inverse * jbar - Matrix3::identity()).amax();
        assert!(err < 1e-9, "J_inv J_bar - I = {err}");
        let (legs, jinv) = rpr::inverse_kinematics_and_jacobian(&pose);
        assert_eq!(legs, rpr::inverse_kinematics(&pose));
        let generated = Matrix3::from_fn(|i, j| jinv[i][j]);
        for i in 0..3 {
            assert!((legs[i] - q[d[i]]).abs() < 1e-12, "leg {i}");
        }
        assert!((generated - inverse).amax() < 1e-12);
        let err = (generated * jbar - Matrix3::identity()).amax();
        assert!(err < 1e-12, "generated J_inv J_bar - I = {err}");
    }
}

/// Inverse kinematics of poses away from home, then the loops closed by
/// Newton from home at those leg lengths: the residual is zero and the
/// platform is at the pose asked for.
#[test]
fn inverse_kinematics_then_the_closure_gives_the_pose() {
    use mechgen_runtime::{Pose2, Pose3, SolveOptions};
    let options = SolveOptions::default();
    for k in 0..10 {
        let t = k as f64 / 10.0;
        let pose = Pose2 {
            x: 0.15 * t,
            y: -0.1 * t,
            phi: 0.2 * t,
        };
        let legs = rpr::inverse_kinematics(&pose);
        let (_, home) = rpr::split(&rpr::home::<f64>());
        let sol = rpr::solve_closure(&legs, &home, &options).expect("closes");
        let q = rpr::joints(&legs, &sol.passive);
        let got = rpr::task_pose(&q);
        assert!(rpr::constraint_residual(&q).iter().all(|r| r.abs() < 1e-12));
        assert!((got.x - pose.x).abs() < 1e-10 && (got.y - pose.y).abs() < 1e-10);
        // phi is the leg's angle sum: equal modulo 2π.
        let dphi = got.phi - pose.phi;
        assert!(
            dphi.sin().atan2(dphi.cos()).abs() < 1e-10,
            "phi {} vs {}",
            got.phi,
            pose.phi
        );

        // 6-UPS: lifted, shifted and turned about z by a small angle.
        let (c, s) = ((0.1 * t).cos(), (0.1 * t).sin());
        let pose = Pose3 {
            position: [0.05 * t, -0.03 * t, 1.0 + 0.1 * t],
            rotation: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
        };
        let legs = ups::inverse_kinematics(&pose);
        let (_, home) = ups::split(&ups::home::<f64>());
        let sol = ups::solve_closure(&legs, &home, &options).expect("closes");
        let q = ups::joints(&legs, &sol.passive);
        let got = ups::task_pose(&q);
        assert!(ups::constraint_residual(&q).iter().all(|r| r.abs() < 1e-12));
        for i in 0..3 {
            assert!((got.position[i] - pose.position[i]).abs() < 1e-10);
            for j in 0..3 {
                assert!((got.rotation[i][j] - pose.rotation[i][j]).abs() < 1e-10);
            }
        }
    }
}
