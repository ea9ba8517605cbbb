//! The `mechgen` command: `check`, `generate`, `eval`, `simulate`,
//! `singularities`, `draw`, `paper`, `format`, `import`.

pub mod check;
pub mod eval;
pub mod eval_path;
pub mod format_help;
pub mod import;
pub mod json;
pub mod mobile;
pub mod number;
pub mod set_value;
pub mod simulate;
pub mod warnings;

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
        /// Make the warnings (angles that look like degrees, mixed units, ...) errors.
        #[arg(long)]
        deny_warnings: bool,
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
        /// Set a joint: NAME=VALUE (repeatable; for a wheeled robot any coordinate: x, y, phi, ...).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        sets: Vec<String>,
        /// Start from here instead of home: NAME=VALUE (repeatable; any joints, the
        /// others keep home's values). It picks the assembly mode: the loops are
        /// closed there first, then followed to the `--set` values.
        #[arg(long = "from", value_name = "NAME=VALUE")]
        from: Vec<String>,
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
        /// Write the plot of the margins: a file `*.svg`, or a folder that gets
        /// NAME_singularities.svg. Without it nothing is written.
        #[arg(short, long, visible_alias = "plot", value_name = "FILE.svg|DIR")]
        out: Option<PathBuf>,
    },
    /// Draw a mechanism at a configuration (SVG; spatial ones in orthographic projection).
    Draw {
        file: PathBuf,
        /// Set an active joint: NAME=VALUE (repeatable; for a wheeled robot any coordinate: x, y, phi, ...).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        sets: Vec<String>,
        /// The projection of a spatial mechanism: three views (top, front, side) or one isometric view.
        #[arg(long, value_enum, default_value_t)]
        view: crate::sim::spatial_draw::View,
        #[arg(short, long)]
        out: PathBuf,
    },
    /// Import a robot description (URDF or MJCF) as a mechanism file.
    Import(import::ImportArgs),
    /// Reproduce the paper's Section 6 (Fig. 4, 5, 6) and the 6-UPS run: figures, CSVs and index.md.
    Paper {
        #[arg(long)]
        out: PathBuf,
        /// The folder of the mechanism files (default ./mechanisms, else the
        /// mechanisms/ of the source tree the binary was built from; the folder
        /// used is printed on stderr).
        #[arg(long)]
        mechanisms: Option<PathBuf>,
    },
    /// Where the mechanism format is documented (docs/format.md), and a one-screen summary.
    #[command(long_about = format_help::SUMMARY)]
    Format,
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
pub fn load(path: &std::path::Path) -> Option<mechgen::model::Mechanism> {
    match mechgen::load_mechanism(path) {
        Ok(m) => Some(m),
        Err(d) => {
            eprintln!("{d}");
            None
        }
    }
}

pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Format => {
            print!("{}", format_help::SUMMARY);
            ExitCode::SUCCESS
        }
        Command::Import(a) => import::run_import(&a),
        Command::Simulate(a) => done(simulate::run_simulate(&a)),
        Command::Singularities { file, scans, out } => {
            done(simulate::run_singularities(&file, &scans, out.as_deref()))
        }
        Command::Draw {
            file,
            sets,
            out,
            view,
        } => match mobile::draw(&file, &sets, &out) {
            Some(r) => done(r),
            None => done(simulate::run_draw(&file, &sets, &out, view)),
        },
        Command::Paper { out, mechanisms } => {
            done(simulate::run_paper(mechanisms.as_deref(), &out))
        }
        Command::Check {
            files,
            json,
            deny_warnings,
        } => {
            let mut ok = true;
            let mut reports = Vec::new();
            for f in &files {
                if let Some(r) = mobile::check(f) {
                    match r {
                        Ok((_, j)) if json => reports.push(j),
                        Ok((text, _)) => println!("{text}"),
                        Err(()) => ok = false,
                    }
                    continue;
                }
                let Some(m) = load(f) else {
                    ok = false;
                    continue;
                };
                let lints = warnings::file_warnings(f, &m);
                ok &= warnings::print_warnings(&lints, &m, deny_warnings);
                match check::analyse(&m) {
                    Ok(r) => {
                        if json {
                            reports.push(r.json(warnings::warnings_json(&lints)));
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
            if let Some(code) = mobile::generate(&file, out.as_deref()) {
                return code;
            }
            let Some(m) = load(&file) else {
                return ExitCode::FAILURE;
            };
            write_generated(mechgen::generate(&m), &m.source, out.as_deref())
        }
        Command::Eval {
            file,
            sets,
            from,
            json: _,
        } => {
            if let Some(r) = mobile::eval(&file, &sets) {
                if !from.is_empty() {
                    return done(Err(
                        "--from: a wheeled robot has no loops to close; --set its coordinates"
                            .into(),
                    ));
                }
                return match r {
                    Ok(json) => {
                        println!("{json}");
                        ExitCode::SUCCESS
                    }
                    Err(e) => done(Err(e)),
                };
            }
            let Some(m) = load(&file) else {
                return ExitCode::FAILURE;
            };
            let result = eval::parse_sets(&m, &sets).and_then(|s| {
                let from =
                    eval::parse_sets(&m, &from).map_err(|e| e.replacen("--set", "--from", 1))?;
                eval::evaluate_from(&m, &s, &from)
            });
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

/// `mechgen generate`'s output: the module written to `out` (only when its
/// bytes changed) or printed, or the error of `source`.
pub fn write_generated(
    generated: Result<mechgen::Generated, mechgen::GenerateError>,
    source: &str,
    out: Option<&std::path::Path>,
) -> ExitCode {
    match generated {
        Ok(g) => match out {
            Some(path) => match mechgen::write_if_changed(path, &g.source) {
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
            eprintln!("error: {source}: {e}");
            ExitCode::FAILURE
        }
    }
}
