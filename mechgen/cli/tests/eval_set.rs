//! `mechgen eval --set NAME=EXPR` through the binary: expressions of the
//! format, a positioned error for a bad one, a warning outside the limits,
//! and the JSON contract unchanged.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn eval(sets: &[&str]) -> (bool, String, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mechgen"));
    cmd.current_dir(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")))
        .args(["eval", "mechanisms/four_bar.yaml"]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let out = cmd.output().expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn an_expression_gives_the_same_evaluation_as_its_number() {
    let (ok, by_expr, err) = eval(&["theta1=pi/2 - deg(10)"]);
    assert!(ok, "{err}");
    assert!(err.is_empty(), "no warning inside the limits: {err}");
    let v: Value = serde_json::from_str(&by_expr).unwrap();
    let theta1 = std::f64::consts::FRAC_PI_2 - 10f64.to_radians();
    assert!((v["joints"]["theta1"].as_f64().unwrap() - theta1).abs() < 1e-15);
    let (_, by_number, _) = eval(&[&format!("theta1={theta1:?}")]);
    assert_eq!(by_expr, by_number);
    // a parameter of the file: l1 - l3 = 0.6 ... outside the limits [0.72, 2.27]
    let (ok, out, err) = eval(&["theta1=l1 - l3"]);
    assert!(
        err.contains(
            "warning: --set theta1=l1 - l3: 0.6 is outside the limits [0.72, 2.27] of `theta1`"
        ),
        "{err}"
    );
    // 0.6 lies past the toggle at 0.7227: the continuation from home stops
    // there and says so (solved: false, non-zero exit).
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["solved"], false, "{out}");
    assert!(!ok);
    assert!(
        v["error"]
            .as_str()
            .unwrap()
            .contains("actuator singularity"),
        "{out}"
    );
}

#[test]
fn a_bad_expression_is_an_error_with_its_position() {
    let (ok, out, err) = eval(&["theta1=deg(30"]);
    assert!(!ok);
    assert!(out.is_empty());
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.contains("--> --set:1:"), "{err}");
    assert!(err.contains("1 | theta1=deg(30\n"), "{err}");
    let (ok, _, err) = eval(&["theta1=60deg"]);
    assert!(!ok);
    assert!(err.contains("`deg(60)`"), "{err}");
}
