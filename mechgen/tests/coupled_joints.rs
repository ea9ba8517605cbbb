//! Coupled joints (`mimic:`, docs/format.md "Coupled joints"): the model
//! keeps them out of θ, the interpreter's poses equal a hand-written formula,
//! its Jacobian columns equal central differences of its poses (the coupled
//! joint's column, times k, in its master's), J̄ of a closed mechanism with a
//! coupling equals central differences of the solved task pose, and the
//! counts give a coupled joint no freedom of its own.

use mechgen::analysis::{self, Evaluator};
use mechgen::model::Mechanism;
use mechgen::parse_mechanism;

fn parse(text: &str) -> Mechanism {
    parse_mechanism("coupled.yaml", text).unwrap_or_else(|d| panic!("{d}"))
}

/// A wrist and a two-finger gripper: `right` slides opposite to `left`
/// (k = −1, with an offset), `tilt` turns with half the wrist's `w_y` (a part
/// of a universal joint), and `tip` follows `tilt` (a coupling of a coupling,
/// so k and c compose: θ_tip = 3 (0.5 w_y − 0.1) + 0.2).
const GRIPPER: &str = "
format: 1
name: gripper
space: spatial
parameters:
  h: 0.1
joints:
  w: { type: universal, actuated: true }
  left: { type: prismatic, actuated: true, axis: y, limits: [0, 0.04], home: 0.02 }
  right: { type: prismatic, axis: [0, -1, 0], limits: [0, 0.05], mimic: { joint: left, multiplier: -1, offset: 0.05 } }
  tilt: { type: revolute, axis: x, mimic: { joint: w_y, multiplier: 0.5, offset: -0.1 } }
  tip: { type: revolute, axis: z, mimic: { joint: tilt, multiplier: 3, offset: 0.2 } }
chains:
  left_finger:
    - joint: w
    - translate: [0, 0, h]
    - joint: left
    - translate: [0, 0, 0.05]
  right_finger:
    - joint: w
    - translate: [0, 0, h]
    - joint: right
    - translate: [0, 0, 0.05]
    - joint: tilt
    - translate: [0, 0.02, 0.03]
    - joint: tip
    - translate: [0.01, 0, 0.02]
end_effector: right_finger
";

type M3 = [[f64; 3]; 3];

fn mat_mul(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn mat_vec(a: &M3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

fn rx(t: f64) -> M3 {
    let (s, c) = t.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

fn ry(t: f64) -> M3 {
    let (s, c) = t.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

fn rz(t: f64) -> M3 {
    let (s, c) = t.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The right finger's end frame written out by hand from the file above
/// (θ = [w_x, w_y, left]).
fn right_finger(q: &[f64]) -> ([f64; 3], M3) {
    let r_w = mat_mul(&rx(q[0]), &ry(q[1]));
    let right = -q[2] + 0.05;
    let tilt = 0.5 * q[1] - 0.1;
    let tip = 3.0 * tilt + 0.2;
    let mut p = mat_vec(&r_w, [0.0, -right, 0.1 + 0.05]);
    let r_tilt = mat_mul(&r_w, &rx(tilt));
    p = add(p, mat_vec(&r_tilt, [0.0, 0.02, 0.03]));
    let r_tip = mat_mul(&r_tilt, &rz(tip));
    p = add(p, mat_vec(&r_tip, [0.01, 0.0, 0.02]));
    (p, r_tip)
}

/// Linear and angular velocity from poses at ±h (flat `[p; rows of R]`):
/// (p₊ − p₋)/2h and the axial vector of (R₊ − R₋) R₀ᵀ / 2h.
fn twist(minus: &[f64], plus: &[f64], mid: &[f64], h: f64) -> [f64; 6] {
    let r = |f: &[f64], i: usize, j: usize| f[3 + 3 * i + j];
    let d = |i: usize, j: usize| {
        (0..3)
            .map(|k| (r(plus, i, k) - r(minus, i, k)) * r(mid, j, k))
            .sum::<f64>()
            / (2.0 * h)
    };
    [
        (plus[0] - minus[0]) / (2.0 * h),
        (plus[1] - minus[1]) / (2.0 * h),
        (plus[2] - minus[2]) / (2.0 * h),
        0.5 * (d(2, 1) - d(1, 2)),
        0.5 * (d(0, 2) - d(2, 0)),
        0.5 * (d(1, 0) - d(0, 1)),
    ]
}

#[test]
fn coupled_joints_are_not_in_theta() {
    let m = parse(GRIPPER);
    let names: Vec<&str> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["w_x", "w_y", "left"]);
    let coupled: Vec<(&str, usize, f64, f64)> = m
        .coupled
        .iter()
        .map(|c| {
            (
                c.name.as_str(),
                c.master,
                c.multiplier.eval(&[]),
                c.offset.eval(&[]),
            )
        })
        .collect();
    // tip: 3 (0.5 w_y − 0.1) + 0.2 = 1.5 w_y − 0.1
    assert_eq!(
        coupled,
        [
            ("right", 2, -1.0, 0.05),
            ("tilt", 1, 0.5, -0.1),
            ("tip", 1, 1.5, 3.0 * -0.1 + 0.2)
        ]
    );
    let p = mechgen::prepare(&m).unwrap_or_else(|d| panic!("{d}"));
    let mo = p.mobility;
    assert_eq!((mo.n, mo.n_active, mo.n_passive, mo.r), (3, 3, 0, 0));
    // bodies after w_x, w_y, left and the three coupled joints; six joints
    // with six freedoms, three couplings: λ(6 − 6) + 6 − 3 = 3 = n
    assert_eq!((mo.gruebler, mo.links), (3, 6));
}

#[test]
fn interpreter_pose_and_jacobian_with_coupled_joints() {
    let m = parse(GRIPPER);
    let ev = Evaluator::new(&m).expect("lowers");
    let chain = m.end_effector;
    let h = 1e-6;
    for q in [[0.3, -0.4, 0.01], [-0.7, 0.9, 0.035], [0.0, 0.0, 0.02]] {
        let n = ev.at(&q);
        let (p, r) = right_finger(&q);
        let flat: Vec<f64> = p.into_iter().chain(r.into_iter().flatten()).collect();
        let pose_error = flat
            .iter()
            .zip(&n.poses[chain])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(pose_error < 1e-15, "pose off by {pose_error:e} at {q:?}");
        let coupled = ev.coupled(&q);
        let by_hand = [-q[2] + 0.05, 0.5 * q[1] - 0.1, 1.5 * q[1] - 0.1];
        for (a, b) in coupled.iter().zip(by_hand) {
            assert!((a - b).abs() < 1e-15, "coupled values {coupled:?}");
        }
        for col in 0..3 {
            let (mut qp, mut qm) = (q, q);
            qp[col] += h;
            qm[col] -= h;
            let pose = |q: &[f64; 3]| ev.at(q).poses[chain].clone();
            let fd = twist(&pose(&qm), &pose(&qp), &n.poses[chain], h);
            for (row, v) in fd.iter().enumerate() {
                let exact = n.manipulator_jacobian[(row, col)];
                assert!(
                    (v - exact).abs() < 1e-8,
                    "row {row} joint {col} at {q:?}: FD {v} vs J {exact}"
                );
            }
        }
    }
}

/// The geared five-bar of `mechanisms/`: θ2 = −θ1 + 3.1 closes a five-bar
/// with one actuator.
#[test]
fn reduced_jacobian_of_a_geared_five_bar_matches_the_solved_pose() {
    let path = mechgen_test_support::mechanisms_dir().join("geared_five_bar.yaml");
    let m = mechgen::load_mechanism(&path).unwrap_or_else(|d| panic!("{d}"));
    let p = mechgen::prepare(&m).unwrap_or_else(|d| panic!("{d}"));
    let mo = p.mobility;
    assert_eq!(
        (mo.n, mo.n_active, mo.n_passive, mo.r, mo.n_e, mo.gruebler),
        (3, 1, 2, 2, 1, 1)
    );
    assert!(
        analysis::loops_text(&m, &p.assembly.q).contains("Newton: a chain has a coupled joint"),
        "the dyad closed form refuses the coupled crank"
    );
    let ev = &p.evaluator;
    let h = 1e-6;
    let mut q = p.assembly.q.clone();
    for theta1 in [1.7, 2.0, 2.3] {
        q[0] = theta1;
        q = analysis::solve_passive(ev, &q).expect("assembles").0;
        let c = analysis::configuration(ev, &m, &q);
        let jbar = c.reduced.expect("J_cp regular").jbar;
        let solved = |t: f64| {
            let mut qq = q.clone();
            qq[0] = t;
            let qq = analysis::solve_passive(ev, &qq).expect("assembles").0;
            ev.at(&qq).poses[m.end_effector].clone()
        };
        let (plus, minus) = (solved(theta1 + h), solved(theta1 - h));
        for row in 0..3 {
            let fd = (plus[row] - minus[row]) / (2.0 * h);
            assert!(
                (fd - jbar[(row, 0)]).abs() < 1e-7,
                "row {row} at theta1 = {theta1}: FD {fd} vs J_bar {}",
                jbar[(row, 0)]
            );
        }
        // the right crank is where the gear puts it
        let right_crank = [0.5 + 0.8 * (3.1 - theta1).cos(), 0.8 * (3.1 - theta1).sin()];
        let tool = &c.numbers.poses[1];
        let reach =
            ((tool[0] - right_crank[0]).powi(2) + (tool[1] - right_crank[1]).powi(2)).sqrt();
        assert!(
            (reach - 1.5).abs() < 1e-12,
            "distal link l4 = 1.5, got {reach}"
        );
    }
}

#[test]
fn limits_the_master_maps_outside_are_warned() {
    let file = |limits: &str| {
        format!(
            "
format: 1
name: arm
space: planar
joints:
  a: {{ type: revolute, actuated: true, limits: [0, 1] }}
  b: {{ type: revolute, limits: {limits}, mimic: {{ joint: a, multiplier: -2, offset: 0.5 }} }}
chains:
  c: [{{ joint: a }}, {{ translate: [1, 0] }}, {{ joint: b }}, {{ translate: [1, 0] }}]
"
        )
    };
    // a over [0, 1] moves b over [-1.5, 0.5]
    let inside = file("[-1.5, 0.5]");
    assert!(analysis::warnings("arm.yaml", &inside, &parse(&inside)).is_empty());
    let outside = file("[-1, 0.5]");
    let w = analysis::warnings("arm.yaml", &outside, &parse(&outside));
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!((w[0].span.line, w[0].span.col), (7, 32));
    assert!(
        w[0].message.contains("moves over [-1.5, 0.5]"),
        "{}",
        w[0].message
    );
}

/// The four-bar of `mechanisms/` with a pointer on a third chain, coupled to
/// the passive rocker `theta2` (k = 2, c = −1): J̄ reaches the pointer only
/// through J_mp J_cp⁻¹ J_ca, the master's column carrying the coupled one.
#[test]
fn a_passive_master_moves_its_coupled_joint_with_the_loop() {
    let four_bar =
        std::fs::read_to_string(mechgen_test_support::mechanisms_dir().join("four_bar.yaml"))
            .expect("four_bar.yaml");
    let edits = [
        (
            "  theta4: { type: revolute, home: 4.7420 }\n",
            "  theta4: { type: revolute, home: 4.7420 }\n  needle: { type: revolute, mimic: { joint: theta2, multiplier: 2, offset: -1 } }\n",
        ),
        (
            "closures:",
            "  pointer:\n    - translate: [0, -0.5]\n    - joint: needle\n    - translate: [0.3, 0]\nclosures:",
        ),
        ("end_effector: chain1 ", "end_effector: pointer "),
        ("task: [phi] ", "task: [x, y] "),
    ];
    let mut text = four_bar.clone();
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let m = parse(&text);
    let p = mechgen::prepare(&m).unwrap_or_else(|d| panic!("{d}"));
    let ev = &p.evaluator;
    let h = 1e-6;
    let mut q = p.assembly.q.clone();
    for theta1 in [1.0, 1.5, 2.0] {
        q[0] = theta1;
        q = analysis::solve_passive(ev, &q).expect("assembles").0;
        let jbar = analysis::configuration(ev, &m, &q)
            .reduced
            .expect("J_cp regular")
            .jbar;
        // the pointer by hand: (0.3 cos φ, −0.5 + 0.3 sin φ), φ = 2 θ2 − 1
        let pointer = |q: &[f64]| {
            let phi = 2.0 * q[1] - 1.0;
            [0.3 * phi.cos(), -0.5 + 0.3 * phi.sin()]
        };
        let pose = &ev.at(&q).poses[m.end_effector];
        assert!(
            (pose[0] - pointer(&q)[0]).abs() < 1e-15 && (pose[1] - pointer(&q)[1]).abs() < 1e-15
        );
        let solved = |t: f64| {
            let mut qq = q.clone();
            qq[0] = t;
            pointer(&analysis::solve_passive(ev, &qq).expect("assembles").0)
        };
        let (plus, minus) = (solved(theta1 + h), solved(theta1 - h));
        for row in 0..2 {
            let fd = (plus[row] - minus[row]) / (2.0 * h);
            assert!(
                (fd - jbar[(row, 0)]).abs() < 1e-7,
                "row {row} at theta1 = {theta1}: FD {fd} vs J_bar {}",
                jbar[(row, 0)]
            );
        }
        assert!(
            jbar[(0, 0)].abs() > 1e-3,
            "the pointer moves with the crank"
        );
    }
}

/// In a `repeat` block, `{i}` in a `mimic`'s master is each copy's value.
#[test]
fn repeat_copies_couple_to_their_own_master() {
    let m = parse(
        "
format: 1
name: fingers
space: planar
repeat:
  - for: { i: 1..2 }
    joints:
      a{i}: { type: revolute, actuated: true }
      b{i}: { type: revolute, mimic: { joint: \"a{i}\", multiplier: 0.5 } }
    chains:
      f{i}: [{ translate: [i, 0] }, { joint: \"a{i}\" }, { translate: [1, 0] }, { joint: \"b{i}\" }]
end_effector: f1
",
    );
    let masters: Vec<(&str, &str)> = m
        .coupled
        .iter()
        .map(|c| (c.name.as_str(), m.joints[c.master].name.as_str()))
        .collect();
    assert_eq!(masters, [("b1", "a1"), ("b2", "a2")]);
}
