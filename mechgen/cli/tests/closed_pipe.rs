//! A closed pipe ends every command quietly: the reader
//! goes away before the command writes, and the command must end by SIGPIPE
//! (status 141 in a shell) or with status 0, never with Rust's panic
//! ("failed printing to stdout: Broken pipe", status 101).

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

mod common;

/// How `args` ended with its standard output closed after `lines` lines
/// (0: closed before the command wrote anything): (exit code, signal, stderr).
fn closed_after(args: &[&str], lines: usize) -> (Option<i32>, Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_mechgen"))
        .args(args)
        .current_dir(common::root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    let mut reader = BufReader::new(child.stdout.take().expect("piped"));
    for _ in 0..lines {
        let mut line = String::new();
        reader.read_line(&mut line).expect("reads");
    }
    drop(reader); // closes the read end
    let out = child.wait_with_output().expect("waits");
    #[cfg(unix)]
    let signal = std::os::unix::process::ExitStatusExt::signal(&out.status);
    #[cfg(not(unix))]
    let signal = None;
    (
        out.status.code(),
        signal,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn every_command_ends_quietly_on_a_closed_pipe() {
    let dir = common::scratch("closed-pipe");
    let sim_out = dir.join("sim");
    let commands: Vec<Vec<&str>> = vec![
        vec!["generate", "mechanisms/stewart_gough_6ups.yaml"],
        vec!["check", "mechanisms/stewart_gough_6ups.yaml"],
        vec!["check", "--json", "mechanisms/four_bar.yaml"],
        vec!["eval", "mechanisms/stewart_gough_6ups.yaml"],
        vec![
            "import",
            "urdf",
            "mechanisms/urdf/panda_arm.urdf",
            "--tip",
            "panda_link8",
        ],
        vec!["help", "format"],
        vec!["format"],
        vec!["--help"],
        vec![
            "singularities",
            "mechanisms/four_bar.yaml",
            "--scan",
            "theta1=0.5:2.5:21",
        ],
        vec![
            "simulate",
            "mechanisms/four_bar.yaml",
            "--duration",
            "0.05",
            "--out",
            sim_out.to_str().unwrap(),
        ],
    ];
    for args in &commands {
        for lines in [0, 1] {
            let (code, signal, err) = closed_after(args, lines);
            assert!(
                !err.contains("panicked") && !err.contains("Broken pipe"),
                "{args:?} after {lines} lines: {err}"
            );
            assert!(
                code == Some(0) || signal == Some(13),
                "{args:?} after {lines} lines: code {code:?}, signal {signal:?}: {err}"
            );
        }
    }
}
