//! `mechgen eval` beyond the task frame: every chain's
//! end-frame pose (`chain_poses`), and wheeled-robot files for `eval` and
//! `draw` (docs/eval-json.md, "A wheeled robot").

use serde_json::Value;

mod common;
use common::{import_baxter_tree, mechgen, root, scratch, table_keys};

fn eval(args: &[&str]) -> Value {
    let (ok, out, err) = mechgen(&[&["eval"][..], args].concat());
    assert!(ok, "{err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

fn close(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            (x.as_f64().unwrap() - y.as_f64().unwrap()).abs() < 1e-12
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(x, y)| close(x, y))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| close(v, w)))
        }
        _ => a == b,
    }
}

#[test]
fn eval_lists_the_pose_of_every_tip_of_a_tree() {
    // Baxter with both grippers: a tree of two chains; the task is the left gripper
    let dir = scratch("eval_tree");
    let file = dir.join("baxter.yaml");
    import_baxter_tree(&file);
    let set = ["--set", "left_s0=0.3", "--set", "right_e1=1.1"];
    let v = eval(&[&[file.to_str().unwrap()][..], &set].concat());
    let poses = v["chain_poses"].as_object().expect("chain_poses");
    // the import's chains: the shared torso prefix and the two grippers
    // (serde_json sorts the keys; the output keeps the file's order)
    assert_eq!(
        poses.keys().collect::<Vec<_>>(),
        ["left_gripper", "right_gripper", "torso"]
    );
    assert!(
        close(&poses["left_gripper"], &v["pose"]),
        "the task frame is one of them"
    );
    assert!(!close(&poses["right_gripper"], &v["pose"]));
    // the right tip, as the task of a copy of the file, is the same frame
    let text = std::fs::read_to_string(&file).unwrap();
    let right = if text.contains("end_effector: left_gripper") {
        text.replace("end_effector: left_gripper", "end_effector: right_gripper")
    } else {
        format!("{text}end_effector: right_gripper\n")
    };
    let copy = dir.join("baxter_right.yaml");
    std::fs::write(&copy, right).unwrap();
    let w = eval(&[&[copy.to_str().unwrap()][..], &set].concat());
    assert!(
        close(&w["pose"], &poses["right_gripper"]),
        "{} vs {}",
        w["pose"],
        poses["right_gripper"]
    );
}

#[test]
fn eval_of_a_closed_mechanism_gives_both_sides_of_its_closure() {
    // the four-bar's two chains meet at the coupler point (a position closure)
    let v = eval(&["mechanisms/four_bar.yaml", "--set", "theta1=1.2"]);
    let p = &v["chain_poses"];
    for k in ["x", "y"] {
        let (a, b) = (
            p["chain1"][k].as_f64().unwrap(),
            p["chain2"][k].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 1e-9, "{k}: {a} vs {b}");
    }
}

/// The keys of the wheeled table of docs/eval-json.md, in order.
fn wheeled_keys() -> Vec<String> {
    let doc = std::fs::read_to_string(root().join("docs/eval-json.md")).unwrap();
    let table = doc
        .split("| key (wheeled robot) |")
        .nth(1)
        .expect("the wheeled table");
    table_keys(table)
}

#[test]
fn eval_of_a_mobile_manipulator_gives_its_posture_and_frames() {
    let (x, y, phi, q1, q2): (f64, f64, f64, f64, f64) = (1.0, 2.0, 0.3, 0.2, -0.5);
    let sets: Vec<String> = [("x", x), ("y", y), ("phi", phi), ("q1", q1), ("q2", q2)]
        .iter()
        .map(|(n, v)| format!("{n}={v}"))
        .collect();
    let mut args = vec!["mechanisms/mobile/mobile_manipulator.yaml"];
    for s in &sets {
        args.extend(["--set", s]);
    }
    let (ok, out, err) = mechgen(&[&["eval"][..], &args].concat());
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let printed: Vec<&String> = v.as_object().unwrap().keys().collect();
    let mut documented = wheeled_keys();
    documented.sort();
    let mut sorted: Vec<String> = printed.iter().map(|k| k.to_string()).collect();
    sorted.sort();
    assert_eq!(sorted, documented, "every key documented, and only those");
    assert!(
        out.find("\"kind\"") < out.find("\"task_jacobian\""),
        "in the documented order"
    );
    assert_eq!(v["kind"], "mobile");
    assert_eq!(v["coordinates"]["q2"], q2);
    // the file: the shoulder 0.1 ahead of the body, links l1 = 0.4, l2 = 0.3,
    // the tracked point 0.25 ahead of the body
    let (bx, by) = (
        0.1 + 0.4 * q1.cos() + 0.3 * (q1 + q2).cos(),
        0.4 * q1.sin() + 0.3 * (q1 + q2).sin(),
    );
    let expected = [
        x + phi.cos() * bx - phi.sin() * by,
        y + phi.sin() * bx + phi.cos() * by,
        phi + q1 + q2,
    ];
    let pose = &v["pose"];
    for (k, e) in ["x", "y", "phi"].iter().zip(expected) {
        assert!((pose[k].as_f64().unwrap() - e).abs() < 1e-12, "{k}: {pose}");
    }
    let p = &v["tracking_point"];
    assert!(
        (p[0].as_f64().unwrap() - (x + 0.25 * phi.cos())).abs() < 1e-12,
        "{p}"
    );
    assert!(
        (p[1].as_f64().unwrap() - (y + 0.25 * phi.sin())).abs() < 1e-12,
        "{p}"
    );
    // Ã: the base moves along its heading, the arm joints at their rates
    let a = &v["annihilator"]["data"];
    assert!((a[0][0].as_f64().unwrap() - phi.cos()).abs() < 1e-12, "{a}");
    assert!((a[1][0].as_f64().unwrap() - phi.sin()).abs() < 1e-12, "{a}");
    assert_eq!(v["annihilator"]["rows"].as_array().unwrap().len(), 5);
}

#[test]
fn a_wheeled_robot_is_drawn_at_a_configuration() {
    let dir = scratch("draw_wheeled");
    let out = dir.join("car.svg");
    let (ok, stdout, err) = mechgen(&[
        "draw",
        "mechanisms/mobile/car_like.yaml",
        "--set",
        "front=0.4",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("wrote"), "{stdout}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(
        svg.contains("car_like at front=0.4"),
        "captioned with the configuration"
    );
    assert!(
        !svg.contains("reference p_d(t)"),
        "no path legend for one posture"
    );
    // a coordinate that does not exist is refused with the names
    let (ok, _, err) = mechgen(&[
        "eval",
        "mechanisms/mobile/unicycle.yaml",
        "--set",
        "steer=1",
    ]);
    assert!(!ok);
    assert!(
        err.contains("no coordinate `steer`") && err.contains("x, y, phi"),
        "{err}"
    );
}
