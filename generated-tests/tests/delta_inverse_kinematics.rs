//! The closed-form inverse kinematics of the Delta robots (one active
//! revolute per leg: Paden–Kahan subproblem 3 per leg) on `mechanisms/delta.yaml`
//! and the held-out Clavel fixture: the active angles of assembled
//! configurations from their platform pose, each leg's forearm length by hand
//! on both branches, the inverse Jacobian against the rows written here and
//! J⁻¹ J̄ = I to 1e-12, the round trip through Newton's closure solve, and the
//! typed error when a forearm cannot reach.

use generated_tests::configurations;
use mechgen_runtime::{Pose3, SolveOptions};
use nalgebra::{Matrix3, SMatrix, Vector3};
use std::f64::consts::PI;

mechgen_macros::mechanism!("../fixtures/clavel_delta.yaml");

fn wrapped(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

/// A Delta leg by hand: its azimuth, base radius, arm, forearm and platform
/// radius; the elbow E(θ) and the platform point P = p + Rz(α)(rp, 0, 0).
struct Leg {
    alpha: f64,
    rb: f64,
    la: f64,
    lf: f64,
    rp: f64,
}

impl Leg {
    fn rz(&self, v: Vector3<f64>) -> Vector3<f64> {
        let (c, s) = (self.alpha.cos(), self.alpha.sin());
        Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
    }
    fn elbow(&self, t: f64) -> Vector3<f64> {
        self.rz(Vector3::new(
            self.rb + self.la * t.cos(),
            0.0,
            -self.la * t.sin(),
        ))
    }
    fn platform(&self, p: Vector3<f64>) -> Vector3<f64> {
        p + self.rz(Vector3::new(self.rp, 0.0, 0.0))
    }
    /// The inverse Jacobian's translational row f / (f · E'(θ)).
    fn row(&self, p: Vector3<f64>, t: f64) -> Vector3<f64> {
        let f = self.platform(p) - self.elbow(t);
        let de = self.rz(Vector3::new(-self.la * t.sin(), 0.0, -self.la * t.cos()));
        f / f.dot(&de)
    }
}

fn legs(rb: f64, la: f64, lf: f64, rp: f64) -> Vec<Leg> {
    (0..3)
        .map(|i| Leg {
            alpha: (120.0 * i as f64).to_radians(),
            rb,
            la,
            lf,
            rp,
        })
        .collect()
}

macro_rules! delta_ik {
    ($test:ident, $g:path, $name:expr, $file:expr, $legs:expr) => {
        #[test]
        fn $test() {
            use $g as g;
            let legs: Vec<Leg> = $legs;
            let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join($file);
            let m = mechgen::load_mechanism(&path).unwrap_or_else(|d| panic!("{d}"));
            let ev = mechgen::analysis::Evaluator::new(&m).expect("lowers");
            let mut worst = 0.0f64;
            for q in configurations(&m, &ev, 12, 21) {
                let q: [f64; g::N] = q.try_into().unwrap();
                let (active, _) = g::split(&q);
                let pose = g::task_pose(&q);
                let p = Vector3::from(pose.position);
                let (angles, jinv) =
                    g::inverse_kinematics_and_jacobian(&pose, &g::IK_BRANCH).expect("reachable");
                assert_eq!(
                    Ok(angles),
                    g::inverse_kinematics(&pose, &g::IK_BRANCH),
                    $name
                );
                for i in 0..3 {
                    assert!(
                        wrapped(angles[i], active[i]) < 1e-12,
                        "{}: leg {i}: {} vs {}",
                        $name,
                        angles[i],
                        active[i]
                    );
                    let f = (legs[i].platform(p) - legs[i].elbow(angles[i])).norm();
                    assert!((f - legs[i].lf).abs() < 1e-12, "forearm {f}");
                    let row = legs[i].row(p, angles[i]);
                    for k in 0..3 {
                        assert!(
                            (jinv[i][k] - row[k]).abs() < 1e-9 * row.amax().max(1.0),
                            "row {i}"
                        );
                    }
                    // The other branch: the other root of the forearm's length.
                    let mut other = g::IK_BRANCH;
                    other[i] = other[i].other();
                    let o = g::inverse_kinematics(&pose, &other).expect("reachable");
                    let f = (legs[i].platform(p) - legs[i].elbow(o[i])).norm();
                    assert!((f - legs[i].lf).abs() < 1e-12 && wrapped(o[i], angles[i]) > 1e-6);
                }
                let jbar = g::reduced_jacobian(&q).expect("regular");
                let jinv = SMatrix::<f64, 3, 6>::from_fn(|i, j| jinv[i][j]);
                let jbar = SMatrix::<f64, 6, 3>::from_fn(|i, j| jbar[i][j]);
                let err = (jinv * jbar - Matrix3::identity()).amax();
                worst = worst.max(err);
                assert!(err < 1e-12, "{}: J_inv J_bar - I = {err:e}", $name);
            }
            println!("{}: max |J_inv J_bar - I| = {worst:.1e}", $name);

            // The round trip: angles for a pose off home, Newton closes the
            // loops at them and the platform is at the pose.
            let home = g::home::<f64>();
            let (_, home_passive) = g::split(&home);
            let h = g::task_pose(&home);
            for k in 0..8 {
                let t = k as f64 / 8.0;
                let pose = Pose3 {
                    position: [
                        h.position[0] + 0.05 * t,
                        h.position[1] - 0.04 * t,
                        h.position[2] + 0.03 * t,
                    ],
                    rotation: h.rotation,
                };
                let angles = g::inverse_kinematics(&pose, &g::IK_BRANCH).expect("reachable");
                let sol = g::solve_closure(&angles, &home_passive, &SolveOptions::default())
                    .expect("closes");
                let got = g::task_pose(&g::joints(&angles, &sol.passive));
                for i in 0..3 {
                    assert!(
                        (got.position[i] - pose.position[i]).abs() < 1e-10,
                        "round trip {k}"
                    );
                }
            }
            // Out of reach: the typed error, negative margin.
            let far = Pose3 {
                position: [0.0, 0.0, h.position[2] - 2.0],
                rotation: h.rotation,
            };
            let e = g::inverse_kinematics(&far, &g::IK_BRANCH).expect_err("out of reach");
            assert!(e.margin < 0.0 && e.dyad < 3, "{e:?}");
        }
    };
}

delta_ik!(
    delta_inverse_kinematics_and_jacobian,
    mechanisms::delta,
    "delta",
    "../mechanisms/delta.yaml",
    legs(0.2, 0.3, 0.6, 0.05)
);
delta_ik!(
    clavel_inverse_kinematics_and_jacobian,
    clavel_delta,
    "clavel",
    "fixtures/clavel_delta.yaml",
    legs(0.15, 0.25, 0.5, 0.0)
);
