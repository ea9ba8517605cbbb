//! Closures over imported robots: `baxter_grasp.yaml` imports the Baxter URDF
//! (two arms on one torso), makes six joints of the right arm passive with an
//! `overrides` block and adds a rigid-grasp closure; it passes `check` and
//! `simulate` through the binary. Also a `file:` import and the overlay's errors.

mod common;

use common::{line_of, mechgen, scratch};

const GRASP: &str = "mechanisms/urdf/baxter_grasp.yaml";

#[test]
fn the_two_arm_grasp_passes_check() {
    let (ok, out, err) = mechgen(&["check", GRASP]);
    assert!(ok, "{err}");
    assert!(
        out.contains("n = 14, n_a = 8, n_p = 6, r = 6, n_e = 8, n_t = 6"),
        "{out}"
    );
    assert!(
        out.contains("right_s0 (revolute, passive)") && out.contains("right_w2 (revolute, active)"),
        "{out}"
    );
    assert!(out.contains("Assumption 3 holds"), "{out}");
    let assembled: f64 = out
        .split("as written, ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{out}"));
    assert!(assembled < 1e-12, "{out}");
}

#[test]
fn the_two_arm_grasp_is_simulated() {
    let dir = scratch("grasp_sim");
    let (ok, out, err) = mechgen(&[
        "simulate",
        GRASP,
        "--reference",
        "x=const(0.05)",
        "--duration",
        "0.4",
        "--dt",
        "0.001",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let field = |after: &str| -> f64 {
        out.split(after)
            .nth(1)
            .and_then(|s| {
                s.split(|c: char| c == ',' || c.is_whitespace() || c == ';')
                    .find(|t| !t.is_empty())
            })
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("`{after}` in {out}"))
    };
    let rate = field("x: gain 50, fitted decay rate ");
    assert!((rate - 50.0).abs() < 2.5, "decay rate {rate}: {out}");
    assert!(field("max closure residual ") < 1e-10, "{out}");
    let settled: f64 = out
        .split("max |e| for t ≥ ")
        .nth(1)
        .and_then(|s| s.split(": ").nth(1))
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{out}"));
    assert!(settled < 1e-6, "{out}");
    let csv = std::fs::read_to_string(dir.join("baxter_grasp.csv")).unwrap();
    assert!(csv.lines().count() > 400, "one row a step");
    // the spatial drawing of the run (parsed in spatial_draw.rs for `mechgen draw`)
    let svg = std::fs::read_to_string(dir.join("baxter_grasp_drawing.svg")).unwrap();
    assert!(
        svg.contains("front (x, z)") && svg.matches("<circle").count() >= 5 * 14 * 3,
        "five instants, 14 joints, three views"
    );
}

/// Writes `files` into a scratch folder and checks the first.
fn check_files(name: &str, files: &[(&str, &str)]) -> (bool, String, String) {
    let dir = scratch(name);
    for (f, text) in files {
        std::fs::write(dir.join(f), text).unwrap();
    }
    let path = dir.join(files[0].0);
    mechgen(&["check", path.to_str().unwrap()])
}

const ARM: &str = "format: 1
name: arm
space: planar
joints:
  q1: { type: revolute, actuated: true, home: 0.5 }
  q2: { type: revolute, actuated: true, home: 1.0 }
chains:
  arm:
    - joint: q1
    - translate: [1, 0]
    - joint: q2
    - translate: [1, 0]
end_effector: arm
";

/// A planar five-bar: the imported arm, its `OVERRIDES` (lines from line 7
/// on), and a second arm whose passive joint `p2` starts at `P2_HOME`.
const FIVE_BAR: &str = "format: 1
name: five_bar
space: planar
imports:
  - file: arm.yaml
overrides:
OVERRIDES
joints:
  p1: { type: revolute, actuated: true, home: 2.6 }
  p2: { type: revolute, home: P2_HOME }
chains:
  other:
    - translate: [1, 0]
    - joint: p1
    - translate: [1, 0]
    - joint: p2
    - translate: [1, 0]
closures:
  - chains: [arm, other]
    constrain: position
end_effector: arm
task: [x, y]
";

#[test]
fn a_file_import_gives_its_chains_to_the_overlay() {
    // a second arm and a closure: a planar five-bar made of two imported arms, one joint passive each
    let overlay = FIVE_BAR
        .replace("OVERRIDES", "  q2: { actuated: false, home: 1.2 }")
        .replace("P2_HOME", "-1.2");
    let overlay = overlay.as_str();
    let (ok, out, err) = check_files(
        "file_import",
        &[("five_bar.yaml", overlay), ("arm.yaml", ARM)],
    );
    assert!(ok, "{err}");
    assert!(out.contains("q1 (revolute, active), q2 (revolute, passive), p1 (revolute, active), p2 (revolute, passive)"), "{out}");
    assert!(out.contains("n = 4, n_a = 2, n_p = 2, r = 2"), "{out}");
}

#[test]
fn an_override_of_an_unknown_joint_names_its_line() {
    let overlay = "format: 1
name: bad
space: planar
imports:
  - file: arm.yaml
overrides:
  q3: { actuated: false }
chains: {}
end_effector: arm
";
    let (ok, _, err) = check_files("bad_override", &[("bad.yaml", overlay), ("arm.yaml", ARM)]);
    assert!(!ok);
    assert!(err.contains("override of an unknown joint `q3`"), "{err}");
    assert!(err.contains("bad.yaml:7:3"), "{err}");
    assert!(
        err.contains("did you mean `q1`?") || err.contains("did you mean `q2`?"),
        "{err}"
    );
}

#[test]
fn a_broken_import_is_reported_in_its_own_file() {
    let overlay = "format: 1\nname: top\nspace: planar\nimports:\n  - file: arm.yaml\nchains: {}\nend_effector: arm\n";
    let broken = ARM.replace(
        "type: revolute, actuated: true, home: 0.5",
        "type: revolut, actuated: true, home: 0.5",
    );
    let (ok, _, err) = check_files(
        "broken_import",
        &[("top.yaml", overlay), ("arm.yaml", &broken)],
    );
    assert!(!ok);
    assert!(err.contains("arm.yaml:5:"), "{err}");
    let (ok, _, err) = check_files(
        "missing_import",
        &[("top.yaml", &overlay.replace("arm.yaml", "nowhere.yaml"))],
    );
    assert!(!ok);
    assert!(
        err.contains("cannot read the import `nowhere.yaml`") && err.contains("top.yaml:5:"),
        "{err}"
    );
}

/// Every `check` warning about a joint points at a line of `text` that
/// writes that joint (its declaration or its override); returns the count.
fn warnings_point_at_their_joints(err: &str, file: &str, text: &str) -> usize {
    let lines: Vec<&str> = text.lines().collect();
    let mut checked = 0;
    for w in err.split("warning: ").skip(1) {
        let Some(joint) = w.split('`').nth(1) else {
            continue;
        };
        let at = line_of(w, file);
        let line = lines[at - 1].trim_start();
        assert!(
            line.starts_with(&format!("{joint}:")),
            "the warning about `{joint}` points at line {at}, `{line}`: {err}"
        );
        checked += 1;
    }
    checked
}

#[test]
fn a_lint_on_an_overridden_joint_points_at_its_override() {
    // q1 and q2 are declared on lines 5 and 6 of arm.yaml; the overrides
    // below stand on lines 7 to 8 of the overlay, one entry apart: a span of
    // the imported file shown against the overlay would miss by one line
    let overlay = FIVE_BAR
        .replace(
            "OVERRIDES",
            "  q1: { actuated: true }\n  q2: { actuated: false }",
        )
        .replace("P2_HOME", "-0.3");
    let overlay = overlay.as_str();
    let (ok, _, err) = check_files(
        "override_lint",
        &[("five_bar.yaml", overlay), ("arm.yaml", ARM)],
    );
    assert!(ok, "{err}");
    assert!(err.contains("five_bar.yaml:8:3"), "q2's override: {err}");
    assert_eq!(
        warnings_point_at_their_joints(&err, "five_bar.yaml", overlay),
        2
    );
    // an override that writes the home is blamed at that value
    let with_home = overlay.replace(
        "q2: { actuated: false }",
        "q2: { actuated: false, home: 0.4 }",
    );
    let (ok, _, err) = check_files(
        "override_lint_home",
        &[("five_bar.yaml", &with_home), ("arm.yaml", ARM)],
    );
    assert!(ok, "{err}");
    assert!(err.contains("five_bar.yaml:8:32"), "q2's home: {err}");
    assert_eq!(
        warnings_point_at_their_joints(&err, "five_bar.yaml", &with_home),
        2
    );
}
