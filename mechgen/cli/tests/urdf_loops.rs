//! `mechgen import urdf` of robots with loops: the
//! Gepetto Extended-URDF robots (`--loops ROBOT.yaml`) and an
//! onshape-to-robot URDF with closing frames; their chain poses against
//! Pinocchio, the closure at the mounted home, the mounting's report, and
//! the positioned errors of a malformed loops file.

mod common;

use common::{mechgen, scratch};
use mechgen::analysis::Evaluator;

const GEPETTO: &str = "mechanisms/gepetto/robots";

/// `mechgen import urdf` of a vendored Gepetto robot with its loops file: (YAML, standard error).
fn import_gepetto(robot: &str, tip: &str) -> (String, String) {
    let urdf = format!("{GEPETTO}/{robot}.urdf");
    let loops = format!("{GEPETTO}/{robot}.yaml");
    let (ok, yaml, err) = mechgen(&["import", "urdf", &urdf, "--loops", &loops, "--tip", tip]);
    assert!(ok, "{err}");
    (yaml, err)
}

fn evaluator(yaml: &str) -> (mechgen::model::Mechanism, Evaluator) {
    let m = mechgen::parse_mechanism("imported.yaml", yaml).unwrap_or_else(|d| panic!("{d}"));
    let ev = Evaluator::new(&m).expect("kinematics");
    (m, ev)
}

// Reference vectors: a one-off Python cross-check with Pinocchio 4.1.0
// (`pin.buildModelFromUrdf` of the vendored URDF, `framesForwardKinematics`,
// `oMf` of the BODY frame of each chain's end link, flattened as mechgen's
// chain poses: position, then the rows of R), at q_i = 0.1 (i+1) (-1)^i in
// Pinocchio's joint order. Regenerate only if the vendored URDFs change.
include!("reference/urdf_loops.rs");

/// The imported chains' end poses at `q` (by URDF joint name) against Pinocchio's: the largest difference.
fn largest_pose_difference(yaml: &str, q: &[(&str, f64)], reference: &[(&str, [f64; 12])]) -> f64 {
    let (m, ev) = evaluator(yaml);
    let theta: Vec<f64> = m
        .joints
        .iter()
        .map(|j| {
            q.iter()
                .find(|(n, _)| *n == j.name)
                .unwrap_or_else(|| panic!("joint {} in the reference", j.name))
                .1
        })
        .collect();
    let poses = ev.at(&theta).poses;
    assert_eq!(reference.len(), m.chains.len(), "every chain is checked");
    let mut worst = 0.0_f64;
    for (chain, expected) in reference {
        let i = m
            .chains
            .iter()
            .position(|c| c.name == *chain)
            .unwrap_or_else(|| panic!("chain {chain}"));
        for (a, b) in poses[i].iter().zip(expected) {
            worst = worst.max((a - b).abs());
        }
    }
    worst
}

#[test]
fn the_gepetto_robots_chain_poses_equal_pinocchio() {
    for (robot, tip, q, reference) in [
        ("5bar_linkage", "effector", FIVE_BAR_Q, FIVE_BAR_POSES),
        ("robot_delta", "eff", DELTA_Q, DELTA_POSES),
        ("cassie_like", "foot", CASSIE_Q, CASSIE_POSES),
    ] {
        let (yaml, _) = import_gepetto(robot, tip);
        let worst = largest_pose_difference(&yaml, q, reference);
        assert!(worst < 1e-12, "{robot}: {worst:e}");
    }
}

#[test]
fn the_gepetto_robots_close_at_their_mounted_home() {
    for (robot, tip, closures, active) in [
        ("5bar_linkage", "effector", 1, ["mot1", "mot2"].as_slice()),
        ("robot_delta", "eff", 3, &["mot1_rod1", "mot1_rod2"]),
        (
            "cassie_like",
            "foot",
            2,
            &[
                "motor_hip1",
                "motor_hip2",
                "motor_tigh",
                "motor_knee",
                "motor_ankle",
            ],
        ),
    ] {
        let (yaml, err) = import_gepetto(robot, tip);
        let (m, ev) = evaluator(&yaml);
        assert_eq!(m.closures.len(), closures, "{robot}");
        let actuated: Vec<&str> = m
            .joints
            .iter()
            .filter(|j| j.actuated)
            .map(|j| j.name.as_str())
            .collect();
        let mut expected = active.to_vec();
        expected.sort();
        let mut actuated_sorted = actuated.clone();
        actuated_sorted.sort();
        assert_eq!(
            actuated_sorted, expected,
            "{robot}: name_mot are the active joints"
        );
        // the neutral configuration does not close; the written (mounted) home does
        let neutral = vec![0.0; m.joints.len()];
        assert!(ev.residual(&neutral).amax() > 1e-3, "{robot}");
        let residual = ev.residual(&m.home()).amax();
        assert!(residual <= 1e-12, "{robot}: {residual:e}");
        // the note says how far each joint moved, and each moved line keeps its neutral value
        assert!(
            err.contains("note: the reference configuration does not close the loops"),
            "{err}"
        );
        assert!(err.contains("moved: `"), "{err}");
        assert!(yaml.contains("; home mounted (neutral: 0)"), "{yaml}");
        // the 6-D pairs are pose closures between the links of the named frames
        assert!(yaml.contains("constrain: pose"), "{yaml}");
    }
}

#[test]
fn the_five_bar_mounts_symmetrically_near_neutral() {
    let (yaml, err) = import_gepetto("5bar_linkage", "effector");
    let (m, _) = evaluator(&yaml);
    let home = |name: &str| m.joints.iter().find(|j| j.name == name).unwrap().home;
    // the vendored 5-bar is symmetric about its middle plane: so is the nearest closed configuration
    assert!((home("mot1") + home("mot2")).abs() < 1e-9, "{yaml}");
    assert!((home("free1") + home("free2")).abs() < 1e-9, "{yaml}");
    assert!(
        home("mot1").abs() > 1e-3 && home("mot1").abs() < 0.5,
        "{yaml}"
    );
    // every joint's move is reported, the largest first
    for joint in [
        "mot1",
        "mot2",
        "free1",
        "free2",
        "closedloop1_A",
        "closedloop1_B",
    ] {
        assert!(err.contains(&format!("`{joint}` ")), "{joint} in {err}");
    }
    // the frames `closedloop1_A`/`_B` are joints of the URDF: their child links' frames
    assert!(
        yaml.contains(
            "  - chains: [sphere, sphere_2]   # frames `closedloop1_A` and `closedloop1_B` (6d)"
        ),
        "{yaml}"
    );
}

#[test]
fn an_onshape_closing_frame_pair_is_a_mounted_point_closure() {
    let (ok, yaml, err) = mechgen(&[
        "import",
        "urdf",
        "mechanisms/onshape/four_bar_closing.urdf",
        "--tip",
        "tool",
    ]);
    assert!(ok, "{err}");
    assert!(
        yaml.contains("  - chains: [closing_pin_1, closing_pin_2]   # frames `closing_pin_1` and `closing_pin_2` (3d)\n    constrain: position\n"),
        "{yaml}"
    );
    assert!(err.contains("say nothing of actuation"), "{err}");
    let (m, ev) = evaluator(&yaml);
    assert!(ev.residual(&[0.0; 3]).amax() > 0.1);
    let home = m.home();
    assert!(ev.residual(&home).amax() <= 1e-12, "{yaml}");
    // independently: the pins meet, by planar geometry of the four-bar as written
    let (t1, t2, t3) = (home[0], home[1], home[2]);
    let pin1 = [
        0.2 * t1.cos() + 0.5 * (t1 + t2).cos(),
        0.2 * t1.sin() + 0.5 * (t1 + t2).sin(),
    ];
    let pin2 = [0.4 + 0.45 * t3.cos(), 0.45 * t3.sin()];
    assert!((pin1[0] - pin2[0]).abs() < 1e-12 && (pin1[1] - pin2[1]).abs() < 1e-12);
    // within the crank's limits
    assert!(t1.abs() <= 3.0);
}

#[test]
fn an_onshape_closing_frame_without_its_partner_is_refused_at_its_line() {
    let dir = scratch("closing_partner");
    let text =
        std::fs::read_to_string(common::root().join("mechanisms/onshape/four_bar_closing.urdf"))
            .unwrap()
            .replace("closing_pin_2", "closing_pin_3");
    let urdf = dir.join("broken.urdf");
    std::fs::write(&urdf, &text).unwrap();
    let line = text
        .lines()
        .position(|l| l.contains("<link name=\"closing_pin_1\""))
        .unwrap()
        + 1;
    let (ok, _, err) = mechgen(&["import", "urdf", urdf.to_str().unwrap(), "--tip", "tool"]);
    assert!(!ok);
    assert!(err.contains(&format!("broken.urdf:{line}:")), "{err}");
    assert!(err.contains("has no partner `closing_pin_2`"), "{err}");
}

/// Imports the vendored 5-bar with `loops` as its loops file; the standard error.
fn refused_loops(name: &str, loops: &str) -> String {
    let dir = scratch(name);
    let path = dir.join("robot.yaml");
    std::fs::write(&path, loops).unwrap();
    let urdf = format!("{GEPETTO}/5bar_linkage.urdf");
    let (ok, _, err) = mechgen(&[
        "import",
        "urdf",
        &urdf,
        "--loops",
        path.to_str().unwrap(),
        "--tip",
        "effector",
    ]);
    assert!(!ok, "refused: {loops}");
    err
}

/// `err` has the error `message` at `position` (`file:line:column`).
fn assert_at(err: &str, position: &str, message: &str) {
    assert!(
        err.contains(&format!("error: {message}")),
        "{message} in {err}"
    );
    assert!(
        err.contains(&format!("/{position}\n")),
        "{position} in {err}"
    );
}

#[test]
fn a_malformed_loops_file_gives_positioned_errors() {
    let err = refused_loops(
        "loops_unknown_frame",
        "closed_loop: [['closedloop1_A', 'closedlop1_B']]\ntype: ['6d']\nname_mot: ['mot1', 'mot2']\n",
    );
    assert_at(
        &err,
        "robot.yaml:1:33",
        "the robot has no frame (link or joint) `closedlop1_B`",
    );
    assert!(err.contains("did you mean `closedloop1_B`"), "{err}");

    let err = refused_loops(
        "loops_bad_type",
        "closed_loop: [['closedloop1_A', 'closedloop1_B']]\ntype: ['4d']\nname_mot: ['mot1', 'mot2']\n",
    );
    assert_at(&err, "robot.yaml:2:8", "closure type `4d`");
    assert!(err.contains("`3d`"), "{err}");

    let err = refused_loops(
        "loops_lengths",
        "closed_loop: [['closedloop1_A', 'closedloop1_B']]\ntype: ['6d', '3d']\nname_mot: ['mot1', 'mot2']\n",
    );
    assert_at(
        &err,
        "robot.yaml:2:1",
        "1 pairs in `closed_loop` but 2 entries in `type`",
    );

    let err = refused_loops(
        "loops_triple",
        "closed_loop: [['closedloop1_A', 'closedloop1_B', 'free1']]\ntype: ['6d']\nname_mot: ['mot1', 'mot2']\n",
    );
    assert_at(
        &err,
        "robot.yaml:1:15",
        "a loop is a pair of frames, got 3 names",
    );

    let err = refused_loops(
        "loops_name_mot",
        "closed_loop: [['closedloop1_A', 'closedloop1_B']]\ntype: ['6d']\nname_mot: ['mot1', 'mot3']\n",
    );
    assert_at(
        &err,
        "robot.yaml:3:20",
        "`name_mot`: the robot has no moving joint `mot3`",
    );
    assert!(err.contains("did you mean `mot1`"), "{err}");

    let err = refused_loops("loops_not_yaml", "closed_loop: [['closedloop1_A'\n");
    assert!(err.contains("robot.yaml:"), "{err}");

    let err = refused_loops(
        "loops_field",
        "closed_loops: [['closedloop1_A', 'closedloop1_B']]\ntype: ['6d']\n",
    );
    assert_at(&err, "robot.yaml:1:1", "unknown field `closed_loops`");
    assert!(err.contains("did you mean `closed_loop`"), "{err}");
}

#[test]
fn loops_that_cannot_close_are_refused_at_the_pair() {
    // the links after the two motors welded: their pivots are 0.3 m apart, always
    let err = refused_loops(
        "loops_unreachable",
        "closed_loop: [['closedloop1_A', 'closedloop1_B'], ['rod', 'rod_3']]\ntype: ['6d', '6d']\nname_mot: ['mot1', 'mot2']\n",
    );
    assert_at(
        &err,
        "robot.yaml:1:51",
        "the loops cannot be closed within the joint limits",
    );
    assert!(err.contains("max |c| = "), "{err}");
}

/// The Gepetto mechanism files (`imports:` with `loops:`) as `check` sees
/// them: their 6-D welds on planar loops keep 3 rows, each pair of coaxial
/// revolutes at a cut is an idle motion with one joint locked, and the robots
/// get their real counts: the 5-bar a 2-DOF planar
/// five-bar, the Delta 2 DOF, the Cassie-like leg 5 motors for 5 DOF.
#[test]
fn the_gepetto_mechanism_files_are_the_robots_they_describe() {
    for (file, closures, counts, locked) in [
        (
            "five_bar_gepetto",
            1,
            "n = 5, n_a = 2, n_p = 3, r = 3, n_e = 2",
            1,
        ),
        (
            "delta_gepetto",
            3,
            "n = 11, n_a = 2, n_p = 9, r = 9, n_e = 2",
            3,
        ),
        (
            "cassie_gepetto",
            2,
            "n = 17, n_a = 5, n_p = 12, r = 12, n_e = 5",
            2,
        ),
    ] {
        let path = format!("mechanisms/gepetto/{file}.yaml");
        let (ok, out, err) = mechgen(&["check", &path]);
        assert!(ok, "{out}{err}");
        assert!(out.contains(counts), "{file}: {out}");
        assert!(
            out.contains("class     non-redundant, exact"),
            "{file}: {out}"
        );
        let idle = out.lines().filter(|l| l.starts_with("  idle ")).count();
        assert_eq!(idle, locked, "{file}: {out}");
        let m =
            mechgen::load_mechanism(&common::root().join(&path)).unwrap_or_else(|d| panic!("{d}"));
        assert_eq!(
            m.closures.len(),
            closures,
            "the URDF's loops are taken by `imports`"
        );
        let ev = Evaluator::new(&m).unwrap();
        let residual = ev.residual(&m.home()).amax();
        assert!(residual <= 1e-12, "{file}: {residual:e}");
    }
}

#[test]
fn prepare_mounts_a_home_that_the_passive_joints_cannot_close() {
    // the onshape four-bar imported with every joint active, its home set back to the neutral zeros
    let dir = scratch("prepare_mounts");
    std::fs::copy(
        common::root().join("mechanisms/onshape/four_bar_closing.urdf"),
        dir.join("four_bar_closing.urdf"),
    )
    .unwrap();
    let file = dir.join("neutral.yaml");
    std::fs::write(
        &file,
        "format: 1\nname: neutral\nspace: spatial\nimports:\n  - urdf: four_bar_closing.urdf\n    tips: [tool]\noverrides:\n  crank: { home: 0 }\n  coupler: { home: 0 }\n  rocker: { home: 0 }\nend_effector: tool\ntask: [x, y]\n",
    )
    .unwrap();
    let m = mechgen::load_mechanism(&file).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(m.home(), vec![0.0; 3]);
    let p = mechgen::prepare(&m).unwrap_or_else(|d| panic!("{d}"));
    let ev = Evaluator::new(&m).unwrap();
    assert!(ev.residual(&p.assembly.q).amax() <= 1e-12);
    let warning = p.home_warning.expect("mounting is reported");
    assert!(warning.contains("mounted at the nearest of"), "{warning}");
    for joint in ["crank", "coupler", "rocker"] {
        assert!(warning.contains(&format!("`{joint}` ")), "{warning}");
    }
    // every active joint that moved is listed with its move
    assert_eq!(
        p.assembly.corrected_active.len(),
        3,
        "{:?}",
        p.assembly.corrected_active
    );
    // deterministic: the same mounted home twice
    assert_eq!(mechgen::prepare(&m).unwrap().assembly.q, p.assembly.q);
}

#[test]
fn joint_types_of_the_loops_file_replace_revolutes_as_the_loader_does() {
    let dir = scratch("loops_joint_types");
    let loops = dir.join("robot.yaml");
    std::fs::write(
        &loops,
        "closed_loop: [['closedloop1_A', 'closedloop1_B']]\ntype: ['6d']\nname_mot: ['mot1', 'mot2']\njoint_name: ['free1', 'free2', 'closedloop1_B']\njoint_type: ['SPHERICAL', 'UJOINT_ZX', 'FIXED']\n",
    )
    .unwrap();
    let urdf = format!("{GEPETTO}/5bar_linkage.urdf");
    let (ok, yaml, err) = mechgen(&[
        "import",
        "urdf",
        &urdf,
        "--loops",
        loops.to_str().unwrap(),
        "--tip",
        "effector",
    ]);
    assert!(ok, "{err}");
    let (m, ev) = evaluator(&yaml);
    let names: Vec<&str> = m.joints.iter().map(|j| j.name.as_str()).collect();
    for expected in ["free1_x", "free1_y", "free1_z", "free2_z", "free2_x"] {
        assert!(names.contains(&expected), "{expected} in {names:?}");
    }
    assert!(
        !names.contains(&"closedloop1_B") && !names.contains(&"free1"),
        "{names:?}"
    );
    // with only the rotation about the URDF axis (z) turned, the chains are the
    // plain import's with the revolute at that angle (and the FIXED joint at 0)
    let (plain, _) = import_gepetto("5bar_linkage", "effector");
    let (pm, pev) = evaluator(&plain);
    let value = |name: &str| match name {
        "mot1" => 0.1,
        "mot2" => -0.2,
        "free1" | "free1_z" => 0.3,
        "free2" | "free2_z" => -0.4,
        "closedloop1_A" => 0.5,
        _ => 0.0,
    };
    let q: Vec<f64> = m.joints.iter().map(|j| value(&j.name)).collect();
    let pq: Vec<f64> = pm.joints.iter().map(|j| value(&j.name)).collect();
    let (poses, plain_poses) = (ev.at(&q).poses, pev.at(&pq).poses);
    for (i, chain) in m.chains.iter().enumerate() {
        let j = pm.chains.iter().position(|c| c.name == chain.name).unwrap();
        for (a, b) in poses[i].iter().zip(&plain_poses[j]) {
            assert!((a - b).abs() < 1e-14, "{}: {a} vs {b}", chain.name);
        }
    }
    // and the mounted home closes
    assert!(ev.residual(&m.home()).amax() <= 1e-12);

    let err = refused_loops(
        "loops_joint_type_bad",
        "closed_loop: [['closedloop1_A', 'closedloop1_B']]\ntype: ['6d']\nname_mot: ['mot1', 'mot2']\njoint_name: ['free1', 'fre2']\njoint_type: ['UJOINT_XX', 'SPHERICAL']\n",
    );
    assert_at(
        &err,
        "robot.yaml:4:23",
        "`joint_name`: the robot has no revolute joint `fre2`",
    );
    assert_at(&err, "robot.yaml:5:14", "joint type `UJOINT_XX`");
}
