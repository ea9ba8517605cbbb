//! The constraint structure done exactly (docs/method.md "Dependent closure
//! rows" and "Idle motions"), on held-out fixtures in `generated-tests/fixtures/` ([`STRUCTURE_FIXTURES`]):
//! the rows kept, the class, the joints locked, and that the rule changes
//! neither the task pose nor J̄.

use mechgen::analysis::{self, Dense, Evaluator};
use mechgen::model::{Actuation, Mechanism};
use std::path::PathBuf;

/// The fixtures of `generated-tests/fixtures/` written for these tests:
/// each has dependent rows or an idle motion.
const STRUCTURE_FIXTURES: [&str; 4] = [
    "five_bar_spatial",
    "five_bar_tilted",
    "rssr_ball_ball",
    "spherical_5r",
];

fn fixture(name: &str) -> Mechanism {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../generated-tests/fixtures")
        .join(format!("{name}.yaml"));
    mechgen::load_mechanism(&path).unwrap_or_else(|d| panic!("{d}"))
}

fn prepared(m: &Mechanism) -> mechgen::Prepared {
    mechgen::prepare(m).unwrap_or_else(|d| panic!("{}", d.located()))
}

/// The passive joints solved for the active ones of `q` (reduced rows: a square J_cp), by Newton to 1e-15.
fn newton(ev: &Evaluator, q: &[f64]) -> Vec<f64> {
    let mut q = q.to_vec();
    for _ in 0..30 {
        let c = ev.residual(&q);
        if c.amax() < 1e-15 {
            break;
        }
        let jcp = ev.constraint_jacobian(&q).columns(&ev.passive);
        let minus: Vec<f64> = c.iter().map(|v| -v).collect();
        let step = jcp.lu_solve(&Dense::column(minus)).expect("J_cp regular");
        for (k, &p) in ev.passive.iter().enumerate() {
            q[p] += step.as_slice()[k];
        }
    }
    q
}

/// A copy of `m` whose written home is `q`.
fn with_home(m: &Mechanism, q: &[f64]) -> Mechanism {
    let mut out = m.clone();
    for (j, &v) in out.joints.iter_mut().zip(q) {
        j.home = v;
    }
    out
}

#[test]
fn spherical_five_bar_is_exact_with_two_dof_whatever_its_home_residual() {
    let m = fixture("spherical_5r");
    let p = prepared(&m);
    let exact = newton(&p.evaluator, &p.assembly.q);
    // Home polished to ~1e-16, and one passive joint moved off it by 1e-14
    // (left as written: below the assembly's stopping residual).
    let mut rough = exact.clone();
    rough[1] += 2e-14;
    let mut residuals = Vec::new();
    for q in [&exact, &rough] {
        let p = prepared(&with_home(&m, q));
        let mo = p.mobility;
        assert_eq!((mo.n, mo.r, mo.n_e), (4, 2, 2), "{mo:?}");
        assert_eq!(mo.actuation, Actuation::Exact);
        assert_eq!(p.home.margins.constraint_rank, 2);
        let sel = p.mechanism.closures[0]
            .selection
            .as_ref()
            .expect("a row dropped");
        assert_eq!(sel.frame, mechgen::model::RowFrame::Reference);
        assert!(sel.reason.contains("spherical loop"), "{}", sel.reason);
        assert_eq!(p.rows.generic_rank, 2);
        residuals.push(p.assembly.residual_before);
    }
    assert!(
        residuals[0] < 1e-15 && residuals[1] > 5e-15,
        "{residuals:?}"
    );
}

/// The task pose as the flat task components (position rows of the task).
fn task_position(ev: &Evaluator, m: &Mechanism, q: &[f64]) -> Vec<f64> {
    let pose = &ev.at(q).poses[m.end_effector];
    m.task.iter().map(|&t| pose[t]).collect()
}

/// J̄'s task rows against central differences of the solved task pose, at
/// home moved by `offsets` of the active joints.
fn assert_jbar_is_the_derivative(m: &Mechanism, ev: &Evaluator, home: &[f64], offsets: &[f64]) {
    let mut q = home.to_vec();
    for (&a, d) in ev.active.iter().zip(offsets) {
        q[a] += d;
    }
    let q = newton(ev, &q);
    assert!(ev.residual(&q).amax() <= 1e-12);
    let c = analysis::configuration(ev, m, &q);
    let jbar = c.reduced.expect("J_cp regular").jbar;
    let h = 1e-6;
    for (col, &a) in ev.active.iter().enumerate() {
        let (mut up, mut down) = (q.clone(), q.clone());
        up[a] += h;
        down[a] -= h;
        let (up, down) = (newton(ev, &up), newton(ev, &down));
        let (pu, pd) = (task_position(ev, m, &up), task_position(ev, m, &down));
        for (row, &t) in m.task.iter().enumerate() {
            let fd = (pu[row] - pd[row]) / (2.0 * h);
            let got = jbar[(t, col)];
            assert!(
                (fd - got).abs() < 1e-7 * got.abs().max(1.0),
                "{}: d task[{t}] / d {a} = {got} vs {fd}",
                m.name
            );
        }
    }
}

#[test]
fn spatial_five_bar_keeps_three_rows_locks_one_cut_joint_and_its_jbar_is_the_derivative() {
    for (name, dropped) in [
        ("five_bar_spatial", ["vx", "wy", "wz"]),
        ("five_bar_tilted", ["vz", "wy", "wz"]),
    ] {
        let m = fixture(name);
        let p = prepared(&m);
        let mo = p.mobility;
        assert_eq!((mo.n, mo.n_passive, mo.r, mo.n_e), (5, 3, 3, 2), "{name}");
        assert_eq!(mo.actuation, Actuation::Exact, "{name}");
        let rows = &analysis::closure_rows(&p.mechanism)[0];
        let labels: Vec<String> = dropped.iter().map(|t| format!("left-right.{t}")).collect();
        assert_eq!(rows.dropped, labels, "{name}");
        assert!(rows.reason.as_deref().unwrap().starts_with("planar loop"));
        let [locked] = p.mechanism.locked.as_slice() else {
            panic!("{name}: one joint locked, got {:?}", p.mechanism.locked)
        };
        assert!(["cut_a", "cut_b"].contains(&locked.name.as_str()), "{name}");
        assert!(locked.reason.contains("coaxial"));
        assert_jbar_is_the_derivative(&p.mechanism, &p.evaluator, &p.assembly.q, &[0.05, -0.04]);
    }
}

#[test]
fn ball_ball_rod_spin_is_idle_and_one_revolute_of_the_ball_is_locked() {
    let m = fixture("rssr_ball_ball");
    let p = prepared(&m);
    let [locked] = p.mechanism.locked.as_slice() else {
        panic!("one joint locked, got {:?}", p.mechanism.locked)
    };
    assert!(locked.name.starts_with("u_"), "{}", locked.name);
    assert!(locked.reason.contains("spins about its own axis"));
    let mo = p.mobility;
    assert_eq!((mo.n, mo.n_passive, mo.r), (4, 3, 3));
    assert_eq!(mo.actuation, Actuation::Exact);
    assert_jbar_is_the_derivative(&p.mechanism, &p.evaluator, &p.assembly.q, &[0.3]);
}

/// θ of the reduced mechanism with its locked joints put back at their
/// values: θ of the mechanism as written.
fn unreduced(written: &Mechanism, reduced: &Mechanism, q: &[f64]) -> Vec<f64> {
    written
        .joints
        .iter()
        .map(
            |j| match reduced.joints.iter().position(|r| r.name == j.name) {
                Some(i) => q[i],
                None => {
                    reduced
                        .locked
                        .iter()
                        .find(|l| l.name == j.name)
                        .unwrap()
                        .value
                }
            },
        )
        .collect()
}

#[test]
fn locking_changes_neither_the_task_pose_nor_jbar() {
    for (name, offsets) in [
        (
            "five_bar_spatial",
            vec![[0.05, -0.04], [-0.1, 0.08], [0.12, 0.1]],
        ),
        ("rssr_ball_ball", vec![[0.4, 0.0], [-0.5, 0.0], [1.2, 0.0]]),
    ] {
        let written = fixture(name);
        let p = prepared(&written);
        let (m, ev) = (&p.mechanism, &p.evaluator);
        assert!(!m.locked.is_empty(), "{name}");
        // The description as written: every row, every joint.
        let full = Evaluator::new(&written).unwrap();
        for d in offsets {
            let mut q = p.assembly.q.clone();
            for (&a, v) in ev.active.iter().zip(d) {
                q[a] += v;
            }
            let q = newton(ev, &q);
            let qf = unreduced(&written, m, &q);
            assert!(
                full.residual(&qf).amax() < 1e-12,
                "{name}: closed as written too"
            );
            assert_eq!(
                task_position(ev, m, &q),
                task_position(&full, &written, &qf)
            );
            // J̄ = J_ma − J_mp J_cp⁺ J_ca of the unreduced model: well
            // defined on the task rows, J_mp k = 0 along the idle motion.
            let n = full.at(&qf);
            let parts = n.partitions(&full.active, &full.passive);
            let jbar = analysis::configuration(ev, m, &q).reduced.unwrap().jbar;
            for (col, _) in full.active.iter().enumerate() {
                let jca: Vec<f64> = (0..parts.jca.nrows())
                    .map(|i| parts.jca[(i, col)])
                    .collect();
                let x = parts.jcp.min_norm_solve(&jca, 1e-10);
                let jmp_x = parts.jmp.mul_vec(&x);
                for &t in &written.task {
                    let pinv = parts.jma[(t, col)] - jmp_x[t];
                    assert!(
                        (pinv - jbar[(t, col)]).abs() < 1e-10,
                        "{name}: J_bar[{t}, {col}] {} vs pseudo-inverse {pinv}",
                        jbar[(t, col)]
                    );
                }
            }
        }
    }
}

#[test]
fn existing_mechanisms_keep_every_row_and_every_joint() {
    // the files written for mechgen (the imported robots of mjcf/, gepetto/
    // and onshape/ drop rows and lock idle motions: tests/structure.rs's
    // other tests and the CLI's check tests)
    let top = mechgen_test_support::mechanisms_dir();
    let mut files: Vec<PathBuf> = mechanisms::MECHANISMS
        .iter()
        .map(|n| mechgen_test_support::yaml_path(n))
        .filter(|p| p.parent() == Some(top.as_path()))
        .collect();
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../generated-tests/fixtures");
    for e in std::fs::read_dir(&fixtures).unwrap() {
        let path = e.unwrap().path();
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        if !STRUCTURE_FIXTURES.contains(&stem.as_str()) {
            files.push(path);
        }
    }
    assert!(files.len() > 15);
    for f in files {
        let m = mechgen::load_mechanism(&f).unwrap_or_else(|d| panic!("{d}"));
        let p = prepared(&m);
        assert!(
            p.mechanism.closures.iter().all(|c| c.selection.is_none()),
            "{}: rows dropped",
            f.display()
        );
        assert!(p.mechanism.locked.is_empty(), "{}", f.display());
        assert_eq!(p.mobility.r, m.constraint_count(), "{}", f.display());
        assert_eq!(p.rows.generic_rank, p.rows.written, "{}", f.display());
    }
}

/// A fixture's text edited: each `(from, to)` replaced once.
fn edited(name: &str, edits: &[(&str, &str)]) -> Mechanism {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../generated-tests/fixtures/{name}.yaml"));
    let mut text = std::fs::read_to_string(path).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    mechgen::parse_mechanism(&format!("{name}_edited.yaml"), &text)
        .unwrap_or_else(|d| panic!("{d}"))
}

#[test]
fn a_pose_closure_on_a_spherical_loop_keeps_its_rotation_rows() {
    // The spherical 5R with its fifth revolute (about the radial line through
    // the closure point) written out, and a 6-D pose closure.
    let m = edited(
        "spherical_5r",
        &[
            (
                "  b1: { type: revolute",
                "  a3: { type: revolute, home: -2.502779845216342 }\n  b1: { type: revolute",
            ),
            (
                "    - translate: [0, 0, 1]\n  right:",
                "    - translate: [0, 0, 1]\n    - joint: a3\n  right:",
            ),
            ("    constrain: position\n", ""),
        ],
    );
    let p = prepared(&m);
    let mo = p.mobility;
    assert_eq!(
        (mo.n, mo.r, mo.n_e, mo.actuation),
        (5, 3, 2, Actuation::Exact)
    );
    let rows = &analysis::closure_rows(&p.mechanism)[0];
    assert_eq!(
        rows.kept,
        ["left-right.wx", "left-right.wy", "left-right.wz"]
    );
    assert!(rows
        .reason
        .as_deref()
        .unwrap()
        .contains("position rows follow from the rotation rows"));
    assert!(p.mechanism.locked.is_empty());
    assert_jbar_is_the_derivative(&p.mechanism, &p.evaluator, &p.assembly.q, &[0.1, -0.1]);
}

#[test]
fn a_point_closure_on_a_planar_loop_in_space_keeps_two_rows() {
    // The spatial five-bar without its cut joints, pinned at a point.
    let m = edited(
        "five_bar_tilted",
        &[
            ("  cut_a: { type: revolute, home: 0 }\n", ""),
            ("  cut_b: { type: revolute, home: 0.3626 }\n", ""),
            ("    - joint: cut_a\n", ""),
            ("    - joint: cut_b\n", ""),
            (
                "  - chains: [left, right]\n",
                "  - chains: [left, right]\n    constrain: position\n",
            ),
        ],
    );
    let p = prepared(&m);
    let mo = p.mobility;
    assert_eq!(
        (mo.n, mo.r, mo.n_e, mo.actuation),
        (4, 2, 2, Actuation::Exact)
    );
    let rows = &analysis::closure_rows(&p.mechanism)[0];
    assert_eq!((rows.kept.len(), rows.dropped.len()), (2, 1));
    assert!(rows
        .reason
        .as_deref()
        .unwrap()
        .contains("the translation along that axis vanishes"));
    assert_jbar_is_the_derivative(&p.mechanism, &p.evaluator, &p.assembly.q, &[0.05, -0.04]);
}

#[test]
fn a_real_under_actuation_names_the_joints_of_its_free_motion() {
    // The ball-ball rod with its crank made passive: the crank and the
    // linkage move freely, no pattern explains it.
    let m = edited(
        "rssr_ball_ball",
        &[(
            "t1: { type: revolute, actuated: true",
            "t1: { type: revolute",
        )],
    );
    let err = mechgen::prepare(&m).expect_err("under-actuated").located();
    assert!(
        err.contains("passive joints but only 3 constraint equations"),
        "{err}"
    );
    assert!(err.contains("the free motion moves t1"), "{err}");
}
