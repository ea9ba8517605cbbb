//! `mechgen check` of serial arms and trees: what holds
//! for an open chain (n_e = n, the task's redundancy n - n_t, no negative
//! redundancy), short numbers (no `-0`, nothing longer than 12 characters),
//! and the singular-home lint positioned at a `home`.

mod common;
use common::{import_baxter_tree, import_urdf, line_of, mechgen, scratch};

/// Every number of `text`: the tokens between spaces and `,()[]=;` that
/// read as one.
fn numbers(text: &str) -> Vec<&str> {
    text.split(|c: char| c.is_whitespace() || ",()[]=;".contains(c))
        .filter(|t| t.parse::<f64>().is_ok())
        .collect()
}

fn check(path: &std::path::Path) -> (bool, String, String) {
    mechgen(&["check", path.to_str().unwrap()])
}

/// The line `file:LINE:COL` of the first warning containing `what`.
fn warned_line<'t>(err: &str, what: &str, file: &str, text: &'t str) -> &'t str {
    let w = err
        .split("warning: ")
        .find(|w| w.contains(what))
        .unwrap_or_else(|| panic!("a warning `{what}` in {err}"));
    let line = line_of(w, file);
    text.lines().nth(line - 1).unwrap()
}

#[test]
fn an_imported_ur5_at_its_zero_home_is_checked_as_an_open_chain_and_warned_singular() {
    let dir = scratch("check_ur5");
    let file = dir.join("ur5.yaml");
    import_urdf("mechanisms/urdf/ur5_robot.urdf", &["ee_link"], &file);
    let (ok, out, err) = check(&file);
    assert!(ok, "{err}");
    assert!(
        out.contains("an open chain (no closures): r = 0, every joint active, n_e = n = 6"),
        "{out}"
    );
    assert!(
        out.contains("non-redundant (Definition 1): n = n_t"),
        "{out}"
    );
    assert!(
        !out.contains("null space: -") && !out.contains("J_cp"),
        "{out}"
    );
    assert!(
        out.contains("(singular)"),
        "the condition number is marked: {out}"
    );
    for n in numbers(&out) {
        assert!(n.len() <= 12, "`{n}` in {out}");
        assert!(
            n.parse::<f64>().unwrap() != 0.0 || !n.starts_with('-'),
            "`{n}` in {out}"
        );
    }
    let text = std::fs::read_to_string(&file).unwrap();
    let line = warned_line(&err, "the home is singular", "ur5.yaml", &text);
    assert!(line.contains("home: 0"), "blamed at a home: {line}");
    assert!(err.contains("`rx` does not move at all"), "{err}");
    // --json: the warning is listed, zeros are unsigned
    let (ok, json, _) = mechgen(&["check", "--json", file.to_str().unwrap()]);
    assert!(ok);
    assert!(
        json.contains("the home is singular") && !json.contains("-0.0"),
        "{json}"
    );
}

const PENDULUM: &str = "format: 1
name: double_pendulum
space: planar
joints:
  q1: { type: revolute, actuated: true, home: 0.5 }
  q2: { type: revolute, actuated: true, home: HOME }
chains:
  arm:
    - joint: q1
    - translate: [1, 0]
    - joint: q2
    - translate: [1, 0]
end_effector: arm
task: TASK
";

fn pendulum(name: &str, home: &str, task: &str) -> (String, bool, String, String) {
    let text = PENDULUM.replace("HOME", home).replace("TASK", task);
    let path = scratch(name).join("double_pendulum.yaml");
    std::fs::write(&path, &text).unwrap();
    let (ok, out, err) = check(&path);
    (text, ok, out, err)
}

#[test]
fn a_stretched_double_pendulum_is_warned_at_the_home_that_bends_it() {
    let (text, ok, out, err) = pendulum("pendulum_straight", "0", "[x, y]");
    assert!(ok, "{err}");
    assert!(out.contains("condition = inf (singular)"), "{out}");
    let line = warned_line(&err, "the home is singular", "double_pendulum.yaml", &text);
    assert!(line.starts_with("  q2:"), "q2 bends the arm: {line}");
    assert!(err.contains("move the home of `q2`"), "{err}");
    // bent, the same arm is regular: no warning
    let (_, ok, out, err) = pendulum("pendulum_bent", "0.7", "[x, y]");
    assert!(ok, "{err}");
    assert!(
        !err.contains("warning") && !out.contains("singular"),
        "{out}{err}"
    );
}

#[test]
fn a_task_with_more_components_than_joints_is_warned_at_the_task() {
    let (text, ok, out, err) = pendulum("pendulum_three", "0.7", "[x, y, phi]");
    assert!(ok, "{err}");
    assert!(
        out.contains("the task has 1 more component than joints (n_t > n)"),
        "{out}"
    );
    let line = warned_line(
        &err,
        "not every task component can be reached",
        "double_pendulum.yaml",
        &text,
    );
    assert!(line.starts_with("task:"), "{line}");
}

#[test]
fn a_tree_says_which_joints_move_its_task_frame() {
    let file = scratch("check_baxter_tree").join("baxter.yaml");
    import_baxter_tree(&file);
    let (ok, out, err) = check(&file);
    assert!(ok, "{err}");
    assert!(out.contains("n = 14, n_t = 6; an open chain"), "{out}");
    assert!(
        out.contains("the task frame (chain `left_gripper`) is moved by 7 of the 14 joints"),
        "{out}"
    );
    assert!(
        !out.contains("J_cp") && !out.contains("null space: -"),
        "{out}"
    );
    // a serial arm has no such line
    let (_, _, out, _) = pendulum("pendulum_no_tree", "0.7", "[x, y]");
    assert!(!out.contains("  tree "), "{out}");
}
