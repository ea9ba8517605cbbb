//! The `mechgen` command; the work is in [`mechgen::cli`].

use clap::Parser;

fn main() -> std::process::ExitCode {
    mechgen::cli::run(mechgen::cli::Cli::parse())
}
