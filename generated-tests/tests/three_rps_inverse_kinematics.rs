//! The 3-RPS (held-out fixture `fixtures/three_rps.yaml`): three legs, so
//! three of the platform's six pose components are dependent (the task is z,
//! rx, ry). Its leg lengths and inverse Jacobian from the full platform pose,
//! against the legs written here (B_i, a_i at 0/120/240 degrees), J⁻¹ J̄ = I
//! (3 × 6 times 6 × 3) to 1e-12 on assembled configurations, and the round
//! trip through Newton's closure solve back to the same pose.

use generated_tests::configurations;
use mechgen_runtime::SolveOptions;
use nalgebra::{Matrix3, SMatrix, Vector3};

mechgen_macros::mechanism!("../fixtures/three_rps.yaml");

const RB: f64 = 0.3;
const RP: f64 = 0.15;

fn radial(alpha: f64, r: f64) -> Vector3<f64> {
    Vector3::new(r * alpha.cos(), r * alpha.sin(), 0.0)
}

#[test]
fn three_rps_legs_inverse_jacobian_and_round_trip() {
    use three_rps as g;
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/three_rps.yaml");
    let m = mechgen::load_mechanism(&path).unwrap_or_else(|d| panic!("{d}"));
    let ev = mechgen::analysis::Evaluator::new(&m).expect("lowers");
    let d = [g::joint::D1, g::joint::D2, g::joint::D3];
    let (_, home_passive) = g::split(&g::home::<f64>());
    let mut worst = 0.0f64;
    for q in configurations(&m, &ev, 12, 31) {
        let q: [f64; g::N] = q.try_into().unwrap();
        let pose = g::task_pose(&q);
        let p = Vector3::from(pose.position);
        let r = nalgebra::Matrix3::from_fn(|i, j| pose.rotation[i][j]);
        let (legs, jinv) = g::inverse_kinematics_and_jacobian(&pose);
        assert_eq!(legs, g::inverse_kinematics(&pose));
        for i in 0..3 {
            let alpha = (120.0 * i as f64).to_radians();
            let ra = r * radial(alpha, RP);
            let leg = p + ra - radial(alpha, RB);
            assert!(
                (legs[i] - q[d[i]]).abs() < 1e-12,
                "leg {i}: {} vs {}",
                legs[i],
                q[d[i]]
            );
            assert!((leg.norm() - legs[i]).abs() < 1e-12);
            let u = leg / leg.norm();
            let w = ra.cross(&u);
            for k in 0..3 {
                assert!((jinv[i][k] - u[k]).abs() < 1e-12 && (jinv[i][3 + k] - w[k]).abs() < 1e-12);
            }
        }
        let jbar = g::reduced_jacobian(&q).expect("regular");
        let jinv = SMatrix::<f64, 3, 6>::from_fn(|i, j| jinv[i][j]);
        let jbar = SMatrix::<f64, 6, 3>::from_fn(|i, j| jbar[i][j]);
        let err = (jinv * jbar - Matrix3::identity()).amax();
        worst = worst.max(err);
        assert!(err < 1e-12, "J_inv J_bar - I = {err:e}");
        // Round trip: the lengths, Newton from home, the same pose.
        let sol = g::solve_closure(&legs, &home_passive, &SolveOptions::default()).expect("closes");
        let got = g::task_pose(&g::joints(&legs, &sol.passive));
        for i in 0..3 {
            assert!((got.position[i] - pose.position[i]).abs() < 1e-10);
            for j in 0..3 {
                assert!((got.rotation[i][j] - pose.rotation[i][j]).abs() < 1e-10);
            }
        }
    }
    println!("3-RPS: max |J_inv J_bar - I| = {worst:.1e}");
}
