//! `mechgen import mjcf`: the imported chains against MuJoCo's own
//! kinematics (reference poses from `mj_kinematics`, written once by
//! `tests/mjcf/mujoco_poses.py` into `tests/mjcf/poses.json`), what the
//! vendored models import as (Cassie's leg loops, the 2F-85's four-bars and
//! coupling), determinism, and every refusal with its position.

mod common;

use common::{mechgen, refused, root, scratch};
use mechgen::analysis::Evaluator;
use mechgen::{import_mjcf, MjcfOptions};

const FORMS: &str = "mechgen/tests/mjcf/every_form.xml";
const CASSIE: &str = "mechanisms/mjcf/cassie.xml";
const GRIPPER: &str = "mechanisms/mjcf/2f85.xml";

fn strings(v: &serde_json::Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn chain_poses_equal_mujocos_mj_kinematics_at_qpos0_and_at_random_qpos() {
    let text = std::fs::read_to_string(root().join("mechgen/cli/tests/mjcf/poses.json")).unwrap();
    let data: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut compared = 0;
    for model in data["models"].as_array().unwrap() {
        let file = model["file"].as_str().unwrap();
        let options = MjcfOptions {
            tips: strings(&model["tips"]),
            lock: strings(&model["lock"]),
            ..Default::default()
        };
        let mut xml = std::fs::read_to_string(root().join(file)).unwrap();
        if model["uncoupled"].as_bool() == Some(true) {
            // the 2F-85 without its drivers' coupling (a mimic joint, not in the format
            // yet): its frames are checked with both drivers free
            let start = xml.find("<joint joint1=").unwrap();
            let end = start + xml[start..].find("/>").unwrap() + 2;
            xml.replace_range(start..end, "");
        }
        let yaml = import_mjcf(file, &xml, &options).unwrap_or_else(|d| panic!("{d}"));
        let m = mechgen::parse_mechanism("imported.yaml", &yaml).unwrap_or_else(|d| panic!("{d}"));
        let evaluator = Evaluator::new(&m).unwrap();
        for case in model["cases"].as_array().unwrap() {
            let q: Vec<f64> = m
                .joints
                .iter()
                .map(|j| {
                    case["q"][&j.name]
                        .as_f64()
                        .unwrap_or_else(|| panic!("{file}: no value for `{}`", j.name))
                })
                .collect();
            let numbers = evaluator.at(&q);
            let mut bodies = 0;
            for (chain, pose) in m.chains.iter().zip(&numbers.poses) {
                let Some(reference) = case["poses"][&chain.name].as_array() else {
                    continue; // a closure side: a frame in a body, not a body
                };
                for (k, (got, want)) in pose.iter().zip(reference).enumerate() {
                    let want = want.as_f64().unwrap();
                    assert!(
                        (got - want).abs() < 1e-12,
                        "{file}: chain `{}` component {k}: {got} vs MuJoCo {want} (diff {:.2e})",
                        chain.name,
                        got - want
                    );
                }
                bodies += 1;
            }
            // every body and site chain was compared (the closure sides are named `…_on_…`)
            let expected = m.chains.iter().filter(|c| !c.name.contains("_on_")).count();
            assert_eq!(bodies, expected, "{file}");
            compared += bodies;
        }
    }
    assert!(compared >= 70, "{compared} poses compared");
}

fn import(args: &[&str]) -> String {
    let (ok, yaml, err) = mechgen(&[&["import", "mjcf"][..], args].concat());
    assert!(ok, "{err}");
    yaml
}

#[test]
fn cassies_leg_has_its_two_rod_loops_five_actuators_and_the_springs_locked() {
    let yaml = import(&[
        CASSIE,
        "--tip",
        "left-foot",
        "--lock",
        "left-shin",
        "--lock",
        "left-heel-spring",
    ]);
    // only the left leg: the right leg's loops do not close on its path
    assert!(!yaml.contains("right"), "{yaml}");
    let m = mechgen::parse_mechanism("cassie.yaml", &yaml).unwrap_or_else(|d| panic!("{d}"));
    let active: Vec<&str> = m
        .active()
        .iter()
        .map(|&i| m.joints[i].name.as_str())
        .collect();
    assert_eq!(
        active,
        [
            "left_hip_roll",
            "left_hip_yaw",
            "left_hip_pitch",
            "left_knee",
            "left_foot"
        ]
    );
    // the achilles rod: a ball joint and a point closure; the plantar rod: a point closure
    assert!(yaml.contains("  left_achilles_rod: { type: spherical, home: [0, 0, 0] }"));
    assert_eq!(m.closures.len(), 2);
    assert!(yaml
        .contains("# free joint `cassie-pelvis_joint`: the floating root, held at its qpos0 pose"));
    assert!(yaml.contains("# hinge joint `left-shin`: locked (--lock)"));
    // the knee's ref (-45 degrees) is its home, and the zero of its motion
    assert!(yaml.contains("home: -0.7853981633974483 }"), "{yaml}");
    // the loops close at qpos0, as MuJoCo places body2's anchor there
    let evaluator = Evaluator::new(&m).unwrap();
    let residual = evaluator.residual(&m.home());
    let worst = (0..6).map(|i| residual[(i, 0)].abs()).fold(0.0, f64::max);
    assert!(worst < 1e-12, "residual {worst:e} at home");
}

#[test]
fn the_2f85_couples_its_second_driver_and_closes_both_four_bars() {
    let yaml = import(&[GRIPPER, "--tip", "right_pad", "--tip", "left_pad"]);
    // the tendon actuator drives its first joint; the equality couples the other to it
    assert!(yaml.contains("  right_driver_joint: { type: revolute, actuated: true, axis: x, limits: [0, 0.8], home: 0 }"), "{yaml}");
    assert!(yaml.contains("  left_driver_joint: { type: revolute, axis: x, limits: [0, 0.8], mimic: { joint: right_driver_joint, multiplier: 1, offset: 0 } }"), "{yaml}");
    // the follower's joint sits at its class's pos: it turns about that axis
    assert!(yaml.contains("    - translate: [0, -0.018, 0.0065]   # the axis of `right_follower_joint`\n    - joint: right_follower_joint\n    - translate: [0, 0.018, -0.0065]\n"), "{yaml}");
    assert_eq!(yaml.matches("constrain: position").count(), 2);
    // with the left driver made the active one, the relation is inverted
    let yaml = import(&[
        GRIPPER,
        "--tip",
        "right_pad",
        "--tip",
        "left_pad",
        "--active",
        "left_driver_joint",
    ]);
    assert!(yaml.contains("  right_driver_joint: { type: revolute, axis: x, limits: [0, 0.8], mimic: { joint: left_driver_joint, multiplier: 1, offset: 0 } }"), "{yaml}");
}

#[test]
fn a_coupling_with_slope_and_offset_is_inverted_when_its_first_joint_is_active() {
    let xml = std::fs::read_to_string(root().join(GRIPPER)).unwrap();
    let xml = xml.replace("polycoef=\"0 1 0 0 0\"", "polycoef=\"0.1 2 0 0 0\"");
    let options = |active: &[&str]| MjcfOptions {
        tips: vec!["right_pad".into(), "left_pad".into()],
        active: active.iter().map(|s| s.to_string()).collect(),
        ..Default::default()
    };
    // right = 0.1 + 2 left: with left active, right follows it
    let yaml = import_mjcf("g.xml", &xml, &options(&["left_driver_joint"])).unwrap();
    assert!(
        yaml.contains("mimic: { joint: left_driver_joint, multiplier: 2, offset: 0.1 }"),
        "{yaml}"
    );
    // with right active: left = (right - 0.1) / 2
    let yaml = import_mjcf("g.xml", &xml, &options(&["right_driver_joint"])).unwrap();
    assert!(
        yaml.contains("mimic: { joint: right_driver_joint, multiplier: 0.5, offset: -0.05 }"),
        "{yaml}"
    );
    let both = options(&["right_driver_joint", "left_driver_joint"]);
    let err = import_mjcf("g.xml", &xml, &both).unwrap_err().to_string();
    let line = xml.lines().position(|l| l.contains("polycoef")).unwrap() + 1;
    let place = format!("g.xml:{line}:5");
    assert!(
        err.contains("are coupled and both active") && err.contains(&place),
        "{err}"
    );
}

#[test]
fn importing_twice_gives_the_same_bytes() {
    let dir = scratch("mjcf_twice");
    let (a, b) = (dir.join("a.yaml"), dir.join("b.yaml"));
    for out in [&a, &b] {
        import(&[
            FORMS,
            "--tip",
            "tool",
            "--tip",
            "strut_end",
            "-o",
            out.to_str().unwrap(),
        ]);
    }
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(a.len() > 2000);
    assert_eq!(a, b);
    let stdout = import(&[FORMS, "--tip", "tool", "--tip", "strut_end"]);
    assert_eq!(stdout.as_bytes(), &a[..]);
}

/// `FORMS` with `from` replaced by `to` (once) is refused with every one of `expected`.
fn broken(name: &str, (from, to): (&str, &str), tip: &str, expected: &[&str]) {
    let text = std::fs::read_to_string(root().join(FORMS)).unwrap();
    assert!(text.contains(from), "{from}");
    let path = scratch(name).join("model.xml");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    refused(
        &["import", "mjcf", path.to_str().unwrap(), "--tip", tip],
        expected,
    );
}

/// `model.xml:LINE:COL` of the first line of the test model with `what`.
fn at(what: &str, col: usize) -> String {
    let text = std::fs::read_to_string(root().join(FORMS)).unwrap();
    let line = text.lines().position(|l| l.contains(what)).unwrap() + 1;
    format!("model.xml:{line}:{col}")
}

#[test]
fn malformed_mjcf_is_refused_with_positions() {
    broken(
        "bad_xml",
        ("<body name=\"strut\"", "<body name=\"strut\" <"),
        "tool",
        &[
            "malformed XML",
            at("name=\"strut\"", 1).rsplit_once(':').unwrap().0,
        ],
    );
    broken(
        "unknown_type",
        ("type=\"slide\"", "type=\"slid\""),
        "tool",
        &[
            "joint `extend` has an unknown type `slid`",
            "did you mean `slide`?",
            &at("name=\"extend\"", 13),
        ],
    );
    broken(
        "higher_order",
        (
            "<connect",
            "<joint joint1=\"twist\" joint2=\"roll\" polycoef=\"0 1 0.5 0 0\"/>\n    <connect",
        ),
        "tool",
        &[
            "the coupling of `twist` has higher-order terms",
            "polycoef",
            "model.xml:",
        ],
    );
    broken(
        "frame",
        (
            "<body name=\"strut\"",
            "<frame pos=\"0 0 1\"/><body name=\"strut\"",
        ),
        "tool",
        &[
            "<frame> changes the kinematics and is not imported",
            &at("name=\"strut\"", 7),
        ],
    );
    broken(
        "include",
        ("<worldbody>", "<include file=\"more.xml\"/>\n  <worldbody>"),
        "tool",
        &["<include> changes the kinematics", &at("<worldbody>", 3)],
    );
    broken(
        "missing_body",
        ("body1=\"strut_end\"", "body1=\"strut_edn\""),
        "tool",
        &[
            "names a missing body `strut_edn` as its body1",
            "did you mean `strut_end`?",
            &at("name=\"to_ground\"", 5),
        ],
    );
    broken(
        "two_orientations",
        (
            "quat=\"0.5 0.5 -0.5 0.5\"",
            "quat=\"0.5 0.5 -0.5 0.5\" euler=\"0 0 1\"",
        ),
        "tool",
        &["has 2 orientations (quat, euler)", &at("name=\"hand\"", 13)],
    );
    broken(
        "tendon_equality",
        ("<connect", "<tendon tendon1=\"t\"/>\n    <connect"),
        "tool",
        &["<equality><tendon> is not imported"],
    );
    let tip = ("<mujoco", "<mujoco");
    broken(
        "missing_tip",
        tip,
        "tol",
        &[
            "--tip `tol`: the model has no body or site",
            "did you mean `tool`?",
        ],
    );
    refused(
        &["import", "mjcf", FORMS, "--tip", "tool", "--lock", "elbo"],
        &[
            "--lock `elbo`: the model has no joint of that name",
            "did you mean `elbow`?",
        ],
    );
    refused(
        &[
            "import",
            "mjcf",
            CASSIE,
            "--tip",
            "left-foot",
            "--active",
            "right-knee",
        ],
        &["joint `right-knee` is not on the paths to the tips"],
    );
}

#[test]
fn the_held_out_model_imports_every_form_with_classes_and_a_weld() {
    let yaml = import(&[FORMS, "--tip", "tool", "--tip", "strut_end"]);
    // the nested class `wrist` (in `arm`, by childclass) gives roll its pos and axis
    assert!(yaml.contains("  roll: { type: revolute, axis: [0.7071067811865475, 0.7071067811865475, 0], limits: [0, 1.0471975511965976], home: 0 }"), "{yaml}");
    // limited="false" drops the range; degrees are converted
    assert!(
        yaml.contains("  twist: { type: revolute, axis: x, home: 0 }"),
        "{yaml}"
    );
    assert!(yaml.contains("  shoulder: { type: revolute, actuated: true, axis: y, limits: [-1.5707963267948966, 1.5707963267948966], home: 0.2617993877991494 }"), "{yaml}");
    // the slide's ref shifts its zero
    assert!(
        yaml.contains("    - joint: extend\n    - translate: [0, 0, -0.05]\n"),
        "{yaml}"
    );
    // the weld keeps relpose; the connect to the world has a world-frame side
    assert!(
        yaml.contains("  - chains: [grip_on_hand, grip_on_strut_end]\n    constrain: pose"),
        "{yaml}"
    );
    assert!(yaml.contains("  to_ground_on_world:"), "{yaml}");
    assert!(yaml.contains("end_effector: tool\n"), "{yaml}");
}

#[test]
fn a_mechanism_file_imports_the_cassie_leg_with_its_loops() {
    let (ok, out, err) = mechgen(&["check", "mechanisms/mjcf/cassie_leg.yaml"]);
    assert!(ok, "{err}");
    // the model's two loops come with the import (six point-closure rows);
    // the plantar loop is planar (one row dropped) and the achilles rod's
    // spin about its own axis is an idle motion: one revolute of the ball,
    // the one along the rod, is locked
    assert!(
        out.contains("n = 10, n_a = 5, n_p = 5, r = 5, n_e = 5"),
        "{out}"
    );
    assert!(out.contains("class     non-redundant, exact"), "{out}");
    assert!(
        out.contains("rows      connect2_on_left_achilles_rod-connect2_on_left_heel_spring: every row kept (3)"),
        "{out}"
    );
    assert!(
        out.contains("dropped connect1_on_left_plantar_rod-connect1_on_left_foot.vz: planar loop"),
        "{out}"
    );
    assert!(
        out.contains("  idle      left_achilles_rod_x locked at ")
            && out.contains("spins about its own axis"),
        "{out}"
    );
    // an unknown import field is refused where it stands, with a suggestion
    let dir = scratch("mjcf_import_field");
    let yaml = std::fs::read_to_string(root().join("mechanisms/mjcf/cassie_leg.yaml"))
        .unwrap()
        .replace("    lock:", "    lokc:")
        .replace(
            "mjcf: cassie.xml",
            &format!("mjcf: {}", root().join(CASSIE).display()),
        );
    let line = 1 + yaml
        .lines()
        .position(|l| l.starts_with("    lokc:"))
        .expect("the misspelt field");
    let path = dir.join("leg.yaml");
    std::fs::write(&path, &yaml).unwrap();
    refused(
        &["check", path.to_str().unwrap()],
        &[
            "unknown field `lokc` in an import",
            "did you mean `lock`?",
            &format!("leg.yaml:{line}:5"),
        ],
    );
}

#[test]
fn a_locked_or_missing_master_holds_its_follower() {
    let xml = std::fs::read_to_string(root().join(GRIPPER)).unwrap();
    let options = |lock: &[&str]| MjcfOptions {
        tips: vec!["right_pad".into(), "left_pad".into()],
        lock: lock.iter().map(|s| s.to_string()).collect(),
        ..Default::default()
    };
    // the right driver locked at qpos0: the left one (its follower, inverted) is held too
    let with = xml.replace("polycoef=\"0 1 0 0 0\"", "polycoef=\"0.1 2 0 0 0\"");
    let yaml = import_mjcf("g.xml", &with, &options(&["right_driver_joint"])).unwrap();
    assert!(
        yaml.contains("# hinge joint `right_driver_joint`: locked (--lock)"),
        "{yaml}"
    );
    // right = 0.1 + 2 left, right = 0: left = -0.05, a fixed turn in its chain
    assert!(yaml.contains("# hinge joint `left_driver_joint`: coupled to a held joint\n    - rotate: { axis: x, angle: -0.05 }   # the held value\n"), "{yaml}");
    assert!(
        !yaml.contains("  left_driver_joint:"),
        "not a joint: {yaml}"
    );
    // without joint2, joint1 is held at its qpos0 + c0
    let alone = xml.replace(
        "joint2=\"left_driver_joint\" polycoef=\"0 1 0 0 0\"",
        "polycoef=\"0.3 0 0 0 0\"",
    );
    let yaml = import_mjcf("g.xml", &alone, &options(&[])).unwrap();
    assert!(yaml.contains("# hinge joint `right_driver_joint`: fixed by a joint equality\n    - rotate: { axis: x, angle: 0.3 }   # the held value\n"), "{yaml}");
    // both ends of a coupling fixed: refused
    let err = import_mjcf("g.xml", &xml, &options(&["left_driver_joint"]))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("are coupled and both active (or locked)"),
        "{err}"
    );
}

#[test]
fn a_site_of_the_world_is_a_tip_and_an_inactive_equality_is_not_a_loop() {
    let xml = std::fs::read_to_string(root().join(FORMS)).unwrap()
        .replace("<worldbody>", "<worldbody>\n    <site name=\"mark\" pos=\"1 2 3\"/>")
        .replace("<default>", "<default>\n    <equality active=\"false\"/>\n    <default class=\"on\"><equality active=\"true\"/></default>")
        .replace("<connect name=\"to_ground\"", "<connect class=\"on\" name=\"to_ground\"");
    let options = MjcfOptions {
        tips: vec!["mark".into(), "strut_end".into()],
        ..Default::default()
    };
    let yaml = import_mjcf("m.xml", &xml, &options).unwrap_or_else(|d| panic!("{d}"));
    assert!(
        yaml.contains("  mark:   # MJCF site `mark` of body `world`\n    - translate: [1, 2, 3]"),
        "{yaml}"
    );
    // the weld is inactive by the main class; the connect active by its own class
    assert!(
        yaml.contains("to_ground_on_world") && !yaml.contains("grip_on"),
        "{yaml}"
    );
}

#[test]
fn no_line_removed_or_doubled_makes_the_importer_panic() {
    for (file, tips) in [
        (FORMS, vec!["tool", "strut_end"]),
        (GRIPPER, vec!["right_pad", "left_pad"]),
    ] {
        let xml = std::fs::read_to_string(root().join(file)).unwrap();
        let lines: Vec<&str> = xml.lines().collect();
        let options = MjcfOptions {
            tips: tips.iter().map(|s| s.to_string()).collect(),
            ..Default::default()
        };
        let mut refused = 0;
        for i in 0..lines.len() {
            for doubled in [false, true] {
                let mut edited = lines.clone();
                if doubled {
                    edited.insert(i, lines[i]);
                } else {
                    edited.remove(i);
                }
                // an answer either way, never a panic; a refusal has a position
                if let Err(d) = import_mjcf("m.xml", &edited.join("\n"), &options) {
                    assert!(d.to_string().contains("m.xml:"), "{d}");
                    refused += 1;
                }
            }
        }
        assert!(refused > lines.len() / 2, "{file}: {refused} refusals");
    }
}
