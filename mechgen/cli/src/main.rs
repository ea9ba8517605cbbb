//! The `mechgen` command; the work is in [`mechgen_cli::cli`].

use clap::Parser;

fn main() -> std::process::ExitCode {
    mechgen_cli::cli::run(mechgen_cli::cli::Cli::parse())
}
