//! A home that only active joints can close: `check`
//! mounts it (every joint free, the nearest closed
//! configuration), and says in the warning that the mechanism is
//! over-actuated for exact assembly and which joints to make passive; the
//! advice works. Where nothing closes it, the refusal says so at the closure.

mod common;
use common::{mechgen, root, scratch};

#[test]
fn an_over_actuated_home_names_the_joints_to_make_passive() {
    let fixture = root().join("mechgen/cli/tests/fixtures/over_actuated_slider.yaml");
    let text = std::fs::read_to_string(&fixture).unwrap();
    let (ok, out, err) = mechgen(&["check", fixture.to_str().unwrap()]);
    assert!(ok, "mounted: {err}");
    let warning = out
        .lines()
        .find(|l| {
            l.trim_start()
                .starts_with("warning: the reference configuration does not close")
        })
        .unwrap_or_else(|| panic!("a mounting warning: {out}"));
    assert!(
        warning.contains("over-actuated for exact assembly"),
        "{warning}"
    );
    let err = warning;
    // the hint names joints that are active in the file; following it closes the loop
    let named: Vec<&str> = ["q1", "d"]
        .into_iter()
        .filter(|j| err.contains(&format!("make `{j}`")) || err.contains(&format!(", `{j}`")))
        .collect();
    assert_eq!(named.len(), 1, "one joint to free: {err}");
    let freed = ["revolute", "prismatic"]
        .iter()
        .fold(text.clone(), |t, kind| {
            t.replace(
                &format!("  {}: {{ type: {kind}, actuated: true", named[0]),
                &format!("  {}: {{ type: {kind}, actuated: false", named[0]),
            )
        });
    assert_ne!(freed, text);
    let path = scratch("over_actuated").join("freed.yaml");
    std::fs::write(&path, &freed).unwrap();
    let (ok, out, err) = mechgen(&["check", path.to_str().unwrap()]);
    assert!(ok, "the advice closes the loop: {err}\n{freed}");
    assert!(out.contains("n_a = 1, n_p = 2, r = 2"), "{out}");
    assert!(
        !out.contains("does not close the loops"),
        "no mounting: {out}"
    );
}

#[test]
fn a_home_that_no_joint_choice_closes_keeps_the_old_refusal() {
    // the slider 3 m above the ground, beyond the arm's reach of 2 m:
    // nothing made passive helps
    let fixture = root().join("mechgen/cli/tests/fixtures/over_actuated_slider.yaml");
    let text = std::fs::read_to_string(&fixture).unwrap();
    let far = text.replace(
        "    - joint: d\n",
        "    - translate: [0, 3]\n    - joint: d\n",
    );
    assert_ne!(far, text);
    let path = scratch("over_actuated_far").join("far.yaml");
    std::fs::write(&path, &far).unwrap();
    let (ok, _, err) = mechgen(&["check", path.to_str().unwrap()]);
    assert!(!ok);
    assert!(err.contains("cannot be assembled near its home"), "{err}");
    assert!(!err.contains("over-actuated"), "{err}");
}
