//! `mechgen paper` says which mechanism folder it uses:
//! ./mechanisms, else the source tree's, named on stderr before any run; a
//! folder without the files is refused with the hint.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

mod common;

/// The first line `mechgen paper` prints on stderr when run in `dir` (the
/// run itself is then ended: only the choice of folder is under test).
fn first_line_in(dir: &std::path::Path, out: &std::path::Path) -> String {
    let mut child = Command::new(env!("CARGO_BIN_EXE_mechgen"))
        .args(["paper", "--out", out.to_str().unwrap()])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    let mut line = String::new();
    BufReader::new(child.stderr.take().unwrap())
        .read_line(&mut line)
        .expect("reads");
    child.kill().expect("ends the run it started");
    child.wait().expect("waits");
    line
}

#[test]
fn paper_names_the_mechanism_folder_it_uses() {
    let scratch = common::scratch("paper-folder");
    let out = scratch.join("out");
    // In the repository: ./mechanisms.
    let line = first_line_in(common::root(), &out);
    assert_eq!(line.trim(), "mechanism files from ./mechanisms", "{line}");
    // Elsewhere: the source tree's folder, named, with the option to choose.
    let line = first_line_in(&scratch, &out);
    let source = common::root().join("mechanisms").canonicalize().unwrap();
    assert!(
        line.starts_with("no ./mechanisms here: mechanism files from "),
        "{line}"
    );
    assert!(line.contains(&source.display().to_string()), "{line}");
    assert!(line.contains("--mechanisms DIR"), "{line}");
}

#[test]
fn paper_refuses_a_folder_without_the_files() {
    let scratch = common::scratch("paper-folder-empty");
    let out = scratch.join("out");
    common::refused(
        &[
            "paper",
            "--out",
            out.to_str().unwrap(),
            "--mechanisms",
            scratch.to_str().unwrap(),
        ],
        &["no four_bar.yaml there", "--mechanisms DIR"],
    );
    assert!(!out.exists(), "nothing written");
}
