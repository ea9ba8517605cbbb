//! The `mechgen` command; the work is in [`mechgen_cli::cli`].

use clap::Parser;

fn main() -> std::process::ExitCode {
    quiet_on_closed_pipe();
    mechgen_cli::cli::run(mechgen_cli::cli::Cli::parse())
}

/// A closed pipe (`mechgen generate FILE | head -1`) ends the command
/// quietly, as it ends any Unix filter: SIGPIPE is reset to its default
/// action, so the first write to the closed pipe terminates the process
/// (status 141 in a shell) instead of Rust's default (SIGPIPE ignored, the
/// write fails with EPIPE and `println!` panics with status 101).
///
/// One call here covers every write of every command (including clap's
/// help). Nothing is lost by not unwinding: the files a command writes are
/// complete before it prints their names.
fn quiet_on_closed_pipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any thread exists; setting a
    // signal's disposition to SIG_DFL has no other precondition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
