//! The build.rs facade: one file per mechanism, written only when its bytes
//! change, an index, and every front-end problem of every file in one error.

use std::path::{Path, PathBuf};

use mechgen_test_support::mechanisms_dir as mechanisms;

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mechgen-builder-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn writes_each_module_once_and_only_when_changed() {
    let out = temp("out");
    let build = || {
        mechgen::Builder::new()
            .quiet()
            .mechanism(mechanisms().join("four_bar.yaml"))
            .mechanism(mechanisms().join("panda.yaml"))
            .out_dir(&out)
            .index("all.rs")
            .compile()
            .expect("builds")
    };
    let written = build();
    assert_eq!(written.len(), 2);
    let four_bar = out.join("four_bar.rs");
    let text = std::fs::read_to_string(&four_bar).unwrap();
    assert!(text.contains("pub mod four_bar"));
    let index = std::fs::read_to_string(out.join("all.rs")).unwrap();
    assert!(index.contains("/four_bar.rs\"));") && index.contains("/panda.rs\"));"));
    // Mark the file, rebuild: unchanged bytes are not rewritten.
    let before = std::fs::metadata(&four_bar).unwrap().modified().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(20));
    build();
    let after = std::fs::metadata(&four_bar).unwrap().modified().unwrap();
    assert_eq!(before, after, "rewritten although nothing changed");
    // A stale file is replaced.
    std::fs::write(&four_bar, "stale").unwrap();
    build();
    assert_eq!(std::fs::read_to_string(&four_bar).unwrap(), text);
}

#[test]
fn reports_every_problem_of_every_file() {
    let dir = temp("bad");
    let a = dir.join("a.yaml");
    let b = dir.join("b.yaml");
    std::fs::write(
        &a,
        "format: 1\nname: a\nspace: planer\njoints: {}\nchains: {}\n",
    )
    .unwrap();
    std::fs::write(
        &b,
        "format: 2\nname: b\nspace: planar\njoints: {}\nchains: {}\n",
    )
    .unwrap();
    let err = mechgen::Builder::new()
        .quiet()
        .mechanism(&a)
        .mechanism(&b)
        .out_dir(dir.join("out"))
        .compile()
        .expect_err("invalid");
    let text = err.to_string();
    assert!(text.contains("a.yaml:3:"), "{text}");
    assert!(text.contains("b.yaml:1:"), "{text}");
    assert!(!dir.join("out").join("a.rs").exists());
}

#[test]
fn deny_warnings_refuses_a_file_that_check_warns_about() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/errors");
    let build = |deny: bool| {
        let b = mechgen::Builder::new()
            .quiet()
            .mechanism(corpus.join("lint_lengths.yaml"))
            .out_dir(temp(if deny { "deny" } else { "warn" }));
        if deny {
            b.deny_warnings().compile()
        } else {
            b.compile()
        }
    };
    // a warning alone does not stop the build
    assert_eq!(build(false).expect("builds").len(), 1);
    let text = build(true).expect_err("denied").to_string();
    assert!(text.contains("lint_lengths.yaml:18:18"), "{text}");
    assert!(text.contains("span a factor of"), "{text}");
}

/// Set in the child process of
/// [`a_urdf_named_only_in_imports_is_watched_by_cargo`]: run the Builder
/// with its `cargo:` lines on standard output, into this folder.
const CHILD: &str = "MECHGEN_BUILDER_CARGO_LINES";

#[test]
fn a_urdf_named_only_in_imports_is_watched_by_cargo() {
    let grasp = mechanisms().join("urdf/baxter_grasp.yaml");
    if let Some(out) = std::env::var_os(CHILD) {
        mechgen::Builder::new()
            .mechanism(&grasp)
            .out_dir(out)
            .compile()
            .expect("builds");
        return;
    }
    // the Builder prints `cargo:` lines only outside `quiet()`: run this test
    // again in a child process and read what a build script would print
    let out = temp("cargo_lines");
    let child = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "a_urdf_named_only_in_imports_is_watched_by_cargo",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD, &out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&child.stdout);
    assert!(child.status.success(), "{stdout}");
    let watched: Vec<PathBuf> = stdout
        .lines()
        // (the harness's `test NAME ... ` may stand before the first line)
        .filter_map(|l| l.split_once("cargo:rerun-if-changed=").map(|(_, p)| p))
        .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.into()))
        .collect();
    // the file itself, and the URDF that only its `imports:` names (the
    // Builder is not told about it)
    let urdf = std::fs::canonicalize(mechanisms().join("urdf/baxter.urdf")).unwrap();
    assert!(
        watched.contains(&std::fs::canonicalize(&grasp).unwrap()),
        "{stdout}"
    );
    assert!(watched.contains(&urdf), "{stdout}");
}
