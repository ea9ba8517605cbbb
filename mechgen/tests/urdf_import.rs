//! `mechgen import urdf` through the binary: what it writes (deterministic,
//! names, fixed joints folded, limits, home, trees through `include`) and
//! every refusal, each naming the element and its line, with a non-zero exit.

mod common;

use common::{mechgen, refused, root, scratch};

const TEST_ROBOT: &str = "mechgen/tests/urdf/two_links.urdf";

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
    let m = mechgen::frontend::parse_mechanism("imported.yaml", &yaml)
        .unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(m.joints.len(), 3);
}

#[test]
fn importing_twice_gives_the_same_bytes() {
    let dir = scratch("import_twice");
    let (a, b) = (dir.join("a.yaml"), dir.join("b.yaml"));
    for out in [&a, &b] {
        let (ok, _, err) = mechgen(&[
            "import",
            "urdf",
            "mechanisms/urdf/baxter.urdf",
            "--tip",
            "left_gripper",
            "--tip",
            "right_gripper",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(ok, "{err}");
    }
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(a.len() > 1000);
    assert_eq!(a, b);
    let (_, stdout, _) = mechgen(&[
        "import",
        "urdf",
        "mechanisms/urdf/baxter.urdf",
        "--tip",
        "left_gripper",
        "--tip",
        "right_gripper",
    ]);
    assert_eq!(stdout.as_bytes(), &a[..], "-o and standard output agree");
}

#[test]
fn two_tips_share_their_prefix_through_include() {
    let (ok, yaml, err) = mechgen(&[
        "import",
        "urdf",
        "mechanisms/urdf/baxter.urdf",
        "--tip",
        "left_gripper",
        "--tip",
        "right_gripper",
    ]);
    assert!(ok, "{err}");
    // the paths part at `torso`: a chain of its own, included by both arms
    assert!(
        yaml.contains("  torso:   # URDF link `torso`, from `base`"),
        "{yaml}"
    );
    assert_eq!(yaml.matches("    - include: torso\n").count(), 2, "{yaml}");
    let m =
        mechgen::frontend::parse_mechanism("baxter.yaml", &yaml).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(m.joints.len(), 14);
    assert_eq!(m.chains.len(), 3);
}

/// Writes a broken variant of the test robot and imports it: the exit status and the message.
fn broken(name: &str, from: &str, to: &str, tip: &str) -> String {
    let text = std::fs::read_to_string(root().join(TEST_ROBOT)).unwrap();
    assert!(text.contains(from), "{from}");
    let dir = scratch(name);
    let path = dir.join("robot.urdf");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    let (ok, _, err) = mechgen(&["import", "urdf", path.to_str().unwrap(), "--tip", tip]);
    assert!(!ok, "a broken URDF is refused");
    err
}

/// The line of the first occurrence of `what` in the test robot.
fn line_of(what: &str) -> usize {
    let text = std::fs::read_to_string(root().join(TEST_ROBOT)).unwrap();
    text.lines().position(|l| l.contains(what)).unwrap() + 1
}

#[test]
fn malformed_xml_names_its_line() {
    let err = broken(
        "bad_xml",
        "<child link=\"l2\"/>",
        "<child link=\"l2\">",
        "tool",
    );
    assert!(err.contains("malformed XML"), "{err}");
    // the unclosed <child> is found where its parent joint closes
    assert!(
        err.contains(&format!(
            "robot.urdf:{}:",
            line_of("<axis xyz=\"0 0 -1\"/>") + 1
        )),
        "{err}"
    );
}

#[test]
fn a_missing_link_names_the_joint_and_its_line() {
    let err = broken(
        "missing_link",
        "<child link=\"l2\"/>",
        "<child link=\"l9\"/>",
        "tool",
    );
    assert!(
        err.contains("joint `elbow` names a missing link `l9` as its child"),
        "{err}"
    );
    assert!(
        err.contains(&format!("robot.urdf:{}:3", line_of("name=\"elbow\""))),
        "{err}"
    );
}

#[test]
fn a_joint_cycle_is_refused_with_its_joints() {
    // l1's parent becomes l3: shoulder-pitch's child is l1, so l1 -> l2 -> l3 -> l1
    let err = broken(
        "cycle",
        "<parent link=\"base\"/>\n    <child link=\"l1\"/>",
        "<parent link=\"l3\"/>\n    <child link=\"l1\"/>",
        "tool",
    );
    assert!(err.contains("form a cycle"), "{err}");
    assert!(
        err.contains("`shoulder-pitch`") && err.contains("`elbow`") && err.contains("`slide`"),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "robot.urdf:{}:3",
            line_of("name=\"shoulder-pitch\"")
        )),
        "{err}"
    );
}

#[test]
fn an_unknown_joint_type_is_refused_with_a_suggestion() {
    let err = broken(
        "unknown_type",
        "type=\"prismatic\"",
        "type=\"prismatc\"",
        "tool",
    );
    assert!(
        err.contains("joint `slide` has an unknown type `prismatc`"),
        "{err}"
    );
    assert!(err.contains("did you mean `prismatic`?"), "{err}");
    assert!(
        err.contains(&format!("robot.urdf:{}:3", line_of("name=\"slide\""))),
        "{err}"
    );
}

#[test]
fn a_tip_that_does_not_exist_is_refused() {
    let at = format!("two_links.urdf:{}:", line_of("<robot"));
    let args = ["import", "urdf", TEST_ROBOT, "--tip", "tol"];
    let message = "--tip `tol`: the robot `TestBot` has no link of that name";
    refused(&args, &[message, "did you mean `tool`?", &at]);
}

#[test]
fn a_floating_joint_on_the_path_is_refused() {
    let at = format!("two_links.urdf:{}:3", line_of("name=\"free\""));
    let args = ["import", "urdf", TEST_ROBOT, "--tip", "drone"];
    refused(
        &args,
        &[
            "joint `free` on the path to `drone` is a floating joint",
            &at,
        ],
    );
}

#[test]
fn a_mimic_joint_on_the_path_is_refused_by_name() {
    let panda = "mechanisms/urdf/panda.urdf";
    let message = "joint `panda_finger_joint2` on the path to `panda_rightfinger` mimics `panda_finger_joint1`";
    refused(
        &["import", "urdf", panda, "--tip", "panda_rightfinger"],
        &[message, "panda.urdf:"],
    );
    // the other finger, not a mimic joint, is imported
    let (ok, _, err) = mechgen(&["import", "urdf", panda, "--tip", "panda_leftfinger"]);
    assert!(ok, "{err}");
}

#[test]
fn a_home_for_an_unknown_joint_is_refused() {
    let args = [
        "import", "urdf", TEST_ROBOT, "--tip", "tool", "--home", "elbw=1",
    ];
    refused(&args, &["--home `elbw`", "did you mean `elbow`?"]);
}
