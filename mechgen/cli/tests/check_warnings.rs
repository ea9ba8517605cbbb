//! `mechgen check --deny-warnings` through the binary: the lints of the
//! error corpus (`mechgen/tests/errors/`) are warnings, or errors when denied.

fn corpus_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/errors")
}

#[test]
fn warnings_are_errors_when_denied() {
    let path = corpus_dir().join("lint_degrees.yaml");
    let run = |deny: bool| {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_mechgen"));
        cmd.arg("check").arg(&path);
        if deny {
            cmd.arg("--deny-warnings");
        }
        cmd.output().unwrap()
    };
    let warned = run(false);
    let stderr = String::from_utf8_lossy(&warned.stderr);
    assert!(warned.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning: a `rotate` angle is 90"),
        "{stderr}"
    );
    assert!(stderr.contains("warning: 5 warnings in"), "{stderr}");
    let denied = run(true);
    let stderr = String::from_utf8_lossy(&denied.stderr);
    assert!(!denied.status.success());
    assert!(stderr.contains("error: a `rotate` angle is 90"), "{stderr}");
    assert!(
        stderr.contains("warnings are errors (--deny-warnings)"),
        "{stderr}"
    );
}
