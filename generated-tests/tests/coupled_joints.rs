//! The generated code of a mechanism with coupled joints (`mimic:`,
//! fixtures/parallel_gripper.yaml: a finger at k = −1 with an offset, a tilt
//! coupled to a part of a universal joint) against the interpreter, which
//! reads the same IR (the interpreter's Jacobian against central differences
//! and its poses against a hand formula: mechgen/tests/coupled_joints.rs), and
//! `coupled_joints` against k θ_master + c written out.

use generated_tests::{flat_matrix, max_diff, FlatPose};
use mechgen::analysis::Evaluator;
use mechgen_test_support::Rng;

mechgen_macros::mechanism!("../fixtures/parallel_gripper.yaml");

use parallel_gripper as g;

fn interpreter() -> (mechgen::model::Mechanism, Evaluator) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/parallel_gripper.yaml");
    let m = mechgen::load_mechanism(&path).unwrap_or_else(|d| panic!("{d}"));
    let ev = Evaluator::new(&m).expect("lowers");
    (m, ev)
}

/// Seeded configurations: the wrist within ±1 rad, the finger within its limits.
fn samples() -> Vec<[f64; g::N]> {
    let mut rng = Rng::new(23);
    (0..20)
        .map(|_| {
            [
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(0.0, 0.04),
            ]
        })
        .collect()
}

#[test]
fn generated_matches_the_interpreter() {
    let (m, ev) = interpreter();
    assert_eq!(g::COUPLED_NAMES, ["right", "tilt"]);
    assert_eq!(g::JOINT_NAMES, ["wrist_x", "wrist_y", "left"]);
    for q in samples() {
        let n = ev.at(&q);
        for (c, pose) in g::chain_poses(&q).iter().enumerate() {
            assert!(max_diff(&pose.flat(), &n.poses[c]) < 1e-15, "chain {c}");
        }
        let j = flat_matrix(&g::stacked_jacobian(&q));
        assert!(max_diff(&j, n.stacked_jacobian.as_slice()) < 1e-15);
        let coupled = g::coupled_joints(&q);
        assert!(max_diff(&coupled, &ev.coupled(&q)) < 1e-15);
        // right = −left + 0.05, tilt = 0.5 wrist_y
        assert!(max_diff(&coupled, &[-q[2] + 0.05, 0.5 * q[1]]) < 1e-15);
        assert_eq!(m.coupled.len(), g::N_COUPLED);
    }
}
