//! Helpers of the command's tests: the repository root, a mechanism's
//! simulator model, the `mechgen` binary run from it, scratch folders, and refusals (each test
//! binary uses a part of them).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

pub fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The simulator's model of `mechanisms/NAME.yaml`.
pub fn model(name: &str) -> mechgen_cli::sim::SimModel {
    mechgen_cli::sim::SimModel::load(&mechgen_test_support::yaml_path(name)).expect("loads")
}

/// Runs the binary from the repository root: (success, stdout, stderr).
pub fn mechgen(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mechgen"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A scratch folder of this test (under target/), emptied.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Asserts that `stderr` of a failed run contains every one of `expected`.
pub fn refused(args: &[&str], expected: &[&str]) {
    let (ok, _, err) = mechgen(args);
    assert!(!ok, "refused: {args:?}");
    for e in expected {
        assert!(err.contains(e), "`{e}` in {err}");
    }
}

/// `mechgen import urdf` of the vendored Baxter, both grippers (a tree), into `out`.
pub fn import_baxter_tree(out: &Path) {
    import_urdf(
        "mechanisms/urdf/baxter.urdf",
        &["left_gripper", "right_gripper"],
        out,
    );
}

/// `mechgen import urdf URDF --tip T... -o OUT` (the URDF from the root), which must succeed.
pub fn import_urdf(urdf: &str, tips: &[&str], out: &Path) {
    let mut args = vec!["import", "urdf", urdf];
    for t in tips {
        args.extend(["--tip", t]);
    }
    args.extend(["-o", out.to_str().unwrap()]);
    let (ok, _, err) = mechgen(&args);
    assert!(ok, "{err}");
}

/// The keys of the tables of a Markdown text: the first column of every
/// `| \`key\` |` row, `\`a\`, \`b\`` cells split, in order.
pub fn table_keys(markdown: &str) -> Vec<String> {
    markdown
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .flat_map(|l| {
            let cell = l.split(" |").next().unwrap_or("");
            format!("`{cell}")
                .split(", ")
                .map(|k| k.trim_matches('`').to_string())
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The line of `file:LINE:COL` in one printed warning (or error).
pub fn line_of(warning: &str, file: &str) -> usize {
    warning
        .split(&format!("{file}:"))
        .nth(1)
        .and_then(|s| s.split(':').next())
        .and_then(|l| l.parse().ok())
        .unwrap_or_else(|| panic!("a position in {file} in {warning}"))
}
