//! The `mechgen` command: `check`, `generate`, `eval`, `simulate`,
//! `singularities`, `draw`, `paper`, `import`.

pub mod check;
pub mod eval;
pub mod import;
pub mod json;
pub mod simulate;

use crate::frontend;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "mechgen",
    version,
    about = "A compiler for constrained robot mechanisms"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Check mechanism files: mobility, assumptions, assembly at home, singularity margins.
    Check {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print one JSON object per file (a JSON list).
        #[arg(long)]
        json: bool,
    },
    /// Print (or write) the generated Rust module of a mechanism.
    Generate {
        file: PathBuf,
        /// Write to this file instead of standard output (only when it changed).
        #[arg(short, long)]
        out: Option<PathBuf>,
    },
    /// Evaluate the kinematics at one configuration (eval-json.md).
    Eval {
        file: PathBuf,
        /// Set a joint: NAME=VALUE (repeatable).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        sets: Vec<String>,
        /// Print JSON (the contract of eval-json.md); the default is JSON too, pretty text is not offered.
        #[arg(long)]
        json: bool,
    },
    /// Simulate the kinematic control law (eq. 9/26/46/60) and write a CSV and SVG plots.
    Simulate(simulate::SimulateArgs),
    /// Scan one or two active joints for singularities (actuator, end-effector, structural).
    Singularities {
        file: PathBuf,
        /// JOINT=LO:HI:N (once or twice).
        #[arg(long = "scan", value_name = "JOINT=LO:HI:N", required = true)]
        scans: Vec<String>,
        /// The SVG of the margins (default NAME_singularities.svg).
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Draw a mechanism at a configuration (SVG; spatial ones in orthographic projection).
    Draw {
        file: PathBuf,
        /// Set an active joint: NAME=VALUE (repeatable).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        sets: Vec<String>,
        /// The projection of a spatial mechanism: three views (top, front, side) or one isometric view.
        #[arg(long, value_enum, default_value_t)]
        view: crate::sim::spatial_draw::View,
        #[arg(short, long)]
        out: PathBuf,
    },
    /// Import a robot description (URDF) as a mechanism file.
    Import(import::ImportArgs),
    /// Reproduce the paper's Section 6 (Fig. 4, 5, 6) and the 6-UPS run: figures, CSVs and index.md.
    Paper {
        #[arg(long)]
        out: PathBuf,
        /// The folder of the mechanism files (default ./mechanisms).
        #[arg(long)]
        mechanisms: Option<PathBuf>,
    },
}

fn done(r: Result<(), String>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Read and check a file, printing its diagnostics on failure.
pub fn load(path: &std::path::Path) -> Option<crate::model::Mechanism> {
    match frontend::load_mechanism(path) {
        Ok(m) => Some(m),
        Err(d) => {
            eprintln!("{d}");
            None
        }
    }
}

pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Import(a) => import::run_import(&a),
        Command::Simulate(a) => done(simulate::run_simulate(&a)),
        Command::Singularities { file, scans, plot } => {
            done(simulate::run_singularities(&file, &scans, plot.as_deref()))
        }
        Command::Draw {
            file,
            sets,
            out,
            view,
        } => done(simulate::run_draw(&file, &sets, &out, view)),
        Command::Paper { out, mechanisms } => {
            done(simulate::run_paper(mechanisms.as_deref(), &out))
        }
        Command::Check { files, json } => {
            let mut ok = true;
            let mut reports = Vec::new();
            for f in &files {
                let Some(m) = load(f) else {
                    ok = false;
                    continue;
                };
                match check::analyse(&m) {
                    Ok(r) => {
                        if json {
                            reports.push(r.json());
                        } else {
                            println!("{}", r.text());
                        }
                    }
                    Err(e) => {
                        eprintln!("{e}");
                        ok = false;
                    }
                }
            }
            if json {
                println!("{}", json::Json::Arr(reports));
            }
            if ok {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Command::Generate { file, out } => {
            let Some(m) = load(&file) else {
                return ExitCode::FAILURE;
            };
            match crate::generate(&m) {
                Ok(g) => match out {
                    Some(path) => match crate::codegen::builder::write_if_changed(&path, &g.source)
                    {
                        Ok(()) => ExitCode::SUCCESS,
                        Err(e) => {
                            eprintln!("{e}");
                            ExitCode::FAILURE
                        }
                    },
                    None => {
                        print!("{}", g.source);
                        ExitCode::SUCCESS
                    }
                },
                Err(e) => {
                    eprintln!("error: {}: {e}", m.source);
                    ExitCode::FAILURE
                }
            }
        }
        Command::Eval {
            file,
            sets,
            json: _,
        } => {
            let Some(m) = load(&file) else {
                return ExitCode::FAILURE;
            };
            let result = eval::parse_sets(&m, &sets).and_then(|s| eval::evaluate(&m, &s));
            match result {
                Ok(e) => {
                    println!("{}", e.json);
                    if e.solved {
                        ExitCode::SUCCESS
                    } else {
                        ExitCode::FAILURE
                    }
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
    }
}
