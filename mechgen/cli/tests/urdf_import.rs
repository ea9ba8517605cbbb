//! `mechgen import urdf` through the binary: what it writes (deterministic,
//! names, fixed joints folded, limits, home, trees through `include`) and
//! every refusal, each naming the element and its line, with a non-zero exit.

mod common;

use common::{import_baxter_tree, mechgen, refused, root, scratch};

const TEST_ROBOT: &str = "mechgen/tests/urdf/two_links.urdf";

/// `mechgen import urdf` of Baxter's two grippers (from the repository root).
const BAXTER_TWO_ARMS: [&str; 7] = [
    "import",
    "urdf",
    "mechanisms/urdf/baxter.urdf",
    "--tip",
    "left_gripper",
    "--tip",
    "right_gripper",
];

#[test]
fn a_small_robot_is_imported_with_names_limits_home_and_folded_fixed_joints() {
    let (ok, yaml, err) = mechgen(&[
        "import",
        "urdf",
        TEST_ROBOT,
        "--tip",
        "tool",
        "--home",
        "slide=0.05",
    ]);
    assert!(ok, "{err}");
    // the URDF name `shoulder-pitch` is made an identifier, and says so
    assert!(yaml.contains("  shoulder_pitch: { type: revolute, actuated: true, axis: y, limits: [-1, 2], home: 0.5 }   # URDF revolute joint `shoulder-pitch`, renamed"), "{yaml}");
    // continuous: no limits, home 0, the axis as written
    assert!(
        yaml.contains("  elbow: { type: revolute, actuated: true, axis: [0, 0, -1], home: 0 }"),
        "{yaml}"
    );
    // prismatic with the URDF default axis x and the given home
    assert!(
        yaml.contains(
            "  slide: { type: prismatic, actuated: true, axis: x, limits: [0, 0.2], home: 0.05 }"
        ),
        "{yaml}"
    );
    // the fixed tool joint is an origin element, with its URDF names in a comment
    assert!(yaml.contains("    - origin: { xyz: [0, 0, 0.1], rpy: [0, 0, 1.5707963267948966] }   # fixed joint `tool_joint`: `l3` -> `tool`"), "{yaml}");
    assert!(yaml.contains("name: test_bot\n"), "{yaml}");
    assert!(
        !yaml.contains("free"),
        "the floating joint is off the path: {yaml}"
    );
    // and it is a valid mechanism
    let m = mechgen::parse_mechanism("imported.yaml", &yaml).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(m.joints.len(), 3);
}

#[test]
fn importing_twice_gives_the_same_bytes() {
    let dir = scratch("import_twice");
    let (a, b) = (dir.join("a.yaml"), dir.join("b.yaml"));
    for out in [&a, &b] {
        import_baxter_tree(out);
    }
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(a.len() > 1000);
    assert_eq!(a, b);
    let (_, stdout, _) = mechgen(&BAXTER_TWO_ARMS);
    assert_eq!(stdout.as_bytes(), &a[..], "-o and standard output agree");
}

#[test]
fn two_tips_share_their_prefix_through_include() {
    let (ok, yaml, err) = mechgen(&BAXTER_TWO_ARMS);
    assert!(ok, "{err}");
    // the paths part at `torso`: a chain of its own, included by both arms
    assert!(
        yaml.contains("  torso:   # URDF link `torso`, from `base`"),
        "{yaml}"
    );
    assert_eq!(yaml.matches("    - include: torso\n").count(), 2, "{yaml}");
    let m = mechgen::parse_mechanism("baxter.yaml", &yaml).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(m.joints.len(), 14);
    assert_eq!(m.chains.len(), 3);
}

/// Imports the test robot with `from` replaced by `to` (to tip `tool`): it
/// is refused, and the message has every one of `expected`.
fn broken(name: &str, edit: (&str, &str), expected: &[&str]) {
    broken_robot(TEST_ROBOT, &["tool"], name, edit, expected);
}

/// Imports `robot` with `from` replaced by `to` (to `tips`): it is refused,
/// and the message has every one of `expected`.
fn broken_robot(
    robot: &str,
    tips: &[&str],
    name: &str,
    (from, to): (&str, &str),
    expected: &[&str],
) {
    let text = std::fs::read_to_string(root().join(robot)).unwrap();
    assert!(text.contains(from), "{from}");
    let path = scratch(name).join("robot.urdf");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    let mut args = vec!["import", "urdf", path.to_str().unwrap()];
    for tip in tips {
        args.extend(["--tip", tip]);
    }
    refused(&args, expected);
}

/// `robot.urdf:LINE:COL` of the first line of the test robot with `what`.
fn at(what: &str, col: &str) -> String {
    let text = std::fs::read_to_string(root().join(TEST_ROBOT)).unwrap();
    let line = text.lines().position(|l| l.contains(what)).unwrap() + 1;
    format!("robot.urdf:{line}:{col}")
}

#[test]
fn malformed_xml_names_its_line() {
    // the unclosed <child> is found where its joint closes, the line after the axis
    let axis = at("<axis xyz=\"0 0 -1\"/>", "");
    let line: usize = axis.split(':').nth(1).unwrap().parse().unwrap();
    let edit = ("<child link=\"l2\"/>", "<child link=\"l2\">");
    broken(
        "bad_xml",
        edit,
        &["malformed XML", &format!("robot.urdf:{}:", line + 1)],
    );
}

#[test]
fn a_missing_link_names_the_joint_and_its_line() {
    let edit = ("<child link=\"l2\"/>", "<child link=\"l9\"/>");
    let message = "joint `elbow` names a missing link `l9` as its child";
    broken("missing_link", edit, &[message, &at("name=\"elbow\"", "3")]);
}

#[test]
fn a_joint_cycle_is_refused_with_its_joints() {
    // l1's parent becomes l3: shoulder-pitch's child is l1, so l1 -> l2 -> l3 -> l1
    let edit = (
        "<parent link=\"base\"/>\n    <child link=\"l1\"/>",
        "<parent link=\"l3\"/>\n    <child link=\"l1\"/>",
    );
    let joints = ["`shoulder-pitch`", "`elbow`", "`slide`"];
    let line = at("name=\"shoulder-pitch\"", "3");
    broken(
        "cycle",
        edit,
        &["form a cycle", joints[0], joints[1], joints[2], &line],
    );
}

#[test]
fn an_unknown_joint_type_is_refused_with_a_suggestion() {
    let edit = ("type=\"prismatic\"", "type=\"prismatc\"");
    let message = "joint `slide` has an unknown type `prismatc`";
    let line = at("name=\"slide\"", "3");
    broken(
        "unknown_type",
        edit,
        &[message, "did you mean `prismatic`?", &line],
    );
}

#[test]
fn a_tip_that_does_not_exist_is_refused() {
    let at = at("<robot", "").replace("robot.urdf", "two_links.urdf");
    let args = ["import", "urdf", TEST_ROBOT, "--tip", "tol"];
    let message = "--tip `tol`: the robot `TestBot` has no link of that name";
    refused(&args, &[message, "did you mean `tool`?", &at]);
}

#[test]
fn a_floating_joint_on_the_path_is_refused() {
    let at = at("name=\"free\"", "3").replace("robot.urdf", "two_links.urdf");
    let args = ["import", "urdf", TEST_ROBOT, "--tip", "drone"];
    refused(
        &args,
        &[
            "joint `free` on the path to `drone` is a floating joint",
            &at,
        ],
    );
}

const MIMIC_ROBOT: &str = "mechgen/tests/urdf/mimic_gripper.urdf";

#[test]
fn a_mimic_joint_imports_as_a_coupled_joint() {
    let (ok, yaml, err) = mechgen(&[
        "import",
        "urdf",
        MIMIC_ROBOT,
        "--tip",
        "camera",
        "--tip",
        "knuckle",
    ]);
    assert!(ok, "{err}");
    // multiplier −1 and an offset; no `actuated`, no `home`
    assert!(yaml.contains("  right_slide: { type: prismatic, axis: y, limits: [-0.04, 0.01], mimic: { joint: left_slide, multiplier: -1, offset: 0.01 } }   # URDF prismatic joint `right_slide`, mimics `left_slide`\n"), "{yaml}");
    // the masters off the paths are joints of θ anyway, and say why
    assert!(yaml.contains("  left_slide: { type: prismatic, actuated: true, axis: y, limits: [0, 0.04], home: 0.02 }   # URDF prismatic joint `left_slide`: not on the paths to the tips, declared as the master of a <mimic>\n"), "{yaml}");
    assert!(yaml.contains("  drive: { type: revolute, actuated: true, axis: x, home: 0 }   # URDF continuous joint `drive`: not on the paths"), "{yaml}");
    // a fixed joint's stray <mimic> leaves it fixed
    assert!(yaml.contains("# fixed joint `camera_mount`: `right` -> `camera`; its <mimic> of `left_slide` is ignored: a fixed joint does not move\n"), "{yaml}");
    let m = mechgen::parse_mechanism("imported.yaml", &yaml).unwrap_or_else(|d| panic!("{d}"));
    let names: Vec<&str> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["wrist", "left_slide", "drive"]);
    let coupled: Vec<&str> = m.coupled.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(coupled, ["right_slide", "knuckle_joint"]);
    // the camera frame, by hand: Rz(w) ((0, 0, 0.2) + (0, −0.01 + s, 0.08)),
    // s = −left + 0.01
    let ev = mechgen::analysis::Evaluator::new(&m).expect("lowers");
    let q = [0.4, 0.03, 1.1];
    let pose = &ev.at(&q).poses[m.end_effector];
    let s = -q[1] + 0.01;
    let (sw, cw) = q[0].sin_cos();
    let y = -0.01 + s;
    let expected = [-sw * y, cw * y, 0.28];
    for (k, e) in expected.iter().enumerate() {
        assert!((pose[k] - e).abs() < 1e-15, "{pose:?} vs {expected:?}");
    }
    assert_eq!(ev.coupled(&q), [s, 0.5 * q[2] - 0.2]);
}

#[test]
fn the_pandas_right_finger_imports_coupled_to_the_left() {
    let panda = "mechanisms/urdf/panda.urdf";
    let (ok, yaml, err) = mechgen(&["import", "urdf", panda, "--tip", "panda_rightfinger"]);
    assert!(ok, "{err}");
    assert!(yaml.contains("  panda_finger_joint2: { type: prismatic, axis: [0, -1, 0], limits: [0, 0.04], mimic: { joint: panda_finger_joint1, multiplier: 1, offset: 0 } }"), "{yaml}");
    let m = mechgen::parse_mechanism("imported.yaml", &yaml).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(m.joints.len(), 8, "seven arm joints and the master finger");
    assert_eq!(m.coupled.len(), 1);
}

#[test]
fn a_mimic_of_no_moving_joint_is_refused_at_the_mimic() {
    let line = |what: &str| {
        let text = std::fs::read_to_string(root().join(MIMIC_ROBOT)).unwrap();
        text.lines().position(|l| l.contains(what)).unwrap() + 1
    };
    let at = format!("robot.urdf:{}:5", line("<mimic joint=\"drive\""));
    let broken_mimic = |name, edit, expected: &[&str]| {
        broken_robot(MIMIC_ROBOT, &["camera", "knuckle"], name, edit, expected)
    };
    broken_mimic(
        "mimic_missing",
        ("<mimic joint=\"drive\"", "<mimic joint=\"drve\""),
        &[
            "joint `knuckle_joint` mimics `drve`, which is not a joint of the robot",
            &at,
        ],
    );
    broken_mimic(
        "mimic_fixed",
        ("<mimic joint=\"drive\"", "<mimic joint=\"camera_mount\""),
        &[
            "joint `knuckle_joint` mimics `camera_mount`, which is a fixed joint",
            &at,
        ],
    );
}

#[test]
fn a_home_for_an_unknown_joint_is_refused() {
    let args = [
        "import", "urdf", TEST_ROBOT, "--tip", "tool", "--home", "elbw=1",
    ];
    refused(&args, &["--home `elbw`", "did you mean `elbow`?"]);
}

/// A held-out robot for the importer's edge cases: a name
/// that is not an identifier, a revolute with `lower="0" upper="0"`, limits
/// of ±1e16, a joint origin of 6.2e-78, and a link below fixed joints only.
const EDGE_ROBOT: &str = r#"<robot name="2dof_planar">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="rotor"/>
  <link name="camera"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <origin xyz="0.5 0 6.1876044703704446752e-78" rpy="0 0 0"/>
    <parent link="l1"/>
    <child link="l2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e16" upper="1e16" effort="1" velocity="1"/>
  </joint>
  <joint name="rotor_joint" type="continuous">
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <parent link="l2"/>
    <child link="rotor"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="camera"/>
  </joint>
</robot>
"#;

/// `mechgen import urdf` of [`EDGE_ROBOT`] to `tip`: (ok, YAML, standard error, the URDF's path).
fn import_edge_robot(name: &str, tip: &str) -> (bool, String, String, std::path::PathBuf) {
    let path = scratch(name).join("robot.urdf");
    std::fs::write(&path, EDGE_ROBOT).unwrap();
    let (ok, yaml, err) = mechgen(&["import", "urdf", path.to_str().unwrap(), "--tip", tip]);
    (ok, yaml, err, path)
}

#[test]
fn a_robot_name_that_is_not_an_identifier_is_made_one_with_a_note() {
    let (ok, yaml, err, _) = import_edge_robot("edge_name", "rotor");
    assert!(ok, "{err}");
    assert!(yaml.contains("name: robot_2dof_planar\n"), "{yaml}");
    let note = "the robot name `2dof_planar` is not an identifier: the mechanism is named `robot_2dof_planar`";
    assert!(err.contains(&format!("note: {note}")), "{err}");
    assert!(yaml.contains(&format!("# Note: {note}")), "{yaml}");
}

#[test]
fn zero_and_huge_limits_are_read_as_none_with_a_note() {
    let (ok, yaml, err, _) = import_edge_robot("edge_limits", "rotor");
    assert!(ok, "{err}");
    assert!(
        yaml.contains("  j1: { type: revolute, actuated: true, axis: z, home: 0 }"),
        "{yaml}"
    );
    assert!(
        yaml.contains("  j2: { type: revolute, actuated: true, axis: z, home: 0 }"),
        "{yaml}"
    );
    assert!(
        err.contains("note: `<limit lower=\"0\" upper=\"0\">` is read as no limits"),
        "{err}"
    );
    assert!(err.contains("`j1`"), "{err}");
    assert!(
        err.contains(
            "note: limits of magnitude 1e6 or more are read as no limits: `j2` [-1e16, 1e16]"
        ),
        "{err}"
    );
    // and `check` of the file has no "degrees?" lint about them
    let file = scratch("edge_limits").join("robot.yaml");
    std::fs::write(&file, &yaml).unwrap();
    let (_, out, err) = mechgen(&["check", file.to_str().unwrap()]);
    assert!(
        !out.contains("degrees") && !err.contains("degrees"),
        "{out}{err}"
    );
}

#[test]
fn a_tip_below_fixed_joints_only_is_refused_at_its_link() {
    let (ok, yaml, err, path) = import_edge_robot("edge_fixed", "camera");
    assert!(!ok, "{yaml}");
    let line = EDGE_ROBOT
        .lines()
        .position(|l| l.contains("<link name=\"camera\"/>"))
        .unwrap()
        + 1;
    assert!(
        err.contains(&format!("{}:{line}:", path.display())),
        "{err}"
    );
    assert!(
        err.contains("the path from `base` to `camera` has no movable joint (only fixed joints)"),
        "{err}"
    );
}

#[test]
fn every_number_written_is_short_and_reads_back() {
    let (ok, yaml, err, _) = import_edge_robot("edge_numbers", "rotor");
    assert!(ok, "{err}");
    assert!(
        yaml.contains("xyz: [0.5, 0, 6.187604470370445e-78]"),
        "{yaml}"
    );
    // the vendored Gepetto 5-bar: origins of 1e-30 … 1e-78 as exported by onshape-to-robot
    let (ok, five_bar, err) = mechgen(&[
        "import",
        "urdf",
        "mechanisms/gepetto/robots/5bar_linkage.urdf",
        "--tip",
        "effector",
    ]);
    assert!(ok, "{err}");
    // every number of an origin is at most 24 characters and is one of the URDF's numbers, to the bit
    let urdf = std::fs::read_to_string(root().join("mechanisms/gepetto/robots/5bar_linkage.urdf"))
        .unwrap();
    let written: Vec<f64> = [EDGE_ROBOT, urdf.as_str()]
        .iter()
        .flat_map(|u| u.split('"'))
        .flat_map(str::split_whitespace)
        .filter_map(|t| t.parse::<f64>().ok())
        .collect();
    let mut numbers = 0;
    for text in [&yaml, &five_bar] {
        for line in text.lines().filter(|l| l.contains("- origin:")) {
            let code = line.split("   #").next().unwrap();
            for token in code.split(['[', ']', ',', ' ', '{', '}']) {
                if let Ok(x) = token.parse::<f64>() {
                    numbers += 1;
                    assert!(token.len() <= 24, "{token}");
                    let same = x == 0.0 || written.iter().any(|w| w.to_bits() == x.to_bits());
                    assert!(same, "{token} is not a number of the URDF");
                }
            }
        }
    }
    assert!(numbers >= 30, "{numbers}");
}

#[test]
fn eval_of_a_robot_without_loops_sets_any_value() {
    let (ok, yaml, err, _) = import_edge_robot("edge_eval", "rotor");
    assert!(ok, "{err}");
    let file = scratch("edge_eval").join("robot.yaml");
    std::fs::write(&file, &yaml).unwrap();
    let (ok, out, err) = mechgen(&["eval", file.to_str().unwrap(), "--set", "rotor_joint=20000"]);
    assert!(ok, "{out}{err}");
    assert!(!err.contains("do not close"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["joints"]["rotor_joint"].as_f64(), Some(20000.0), "{out}");
    assert_eq!(v["solved"].as_bool(), Some(true), "{out}");
}
