//! `mechgen import urdf ROBOT.urdf --tip LINK [--tip LINK …] [--base LINK] [--home NAME=VALUE …] [--loops ROBOT.yaml] [-o FILE.yaml]`;
//! the import's notes (docs/urdf.md) go to standard error.

use clap::{Args, Subcommand};
use mechgen::{import_urdf_with_notes, UrdfOptions};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args, Debug)]
pub struct ImportArgs {
    #[command(subcommand)]
    pub format: ImportFormat,
}

#[derive(Subcommand, Debug)]
pub enum ImportFormat {
    /// A URDF robot: one chain per tip link, fixed joints folded into origins.
    Urdf(UrdfArgs),
}

#[derive(Args, Debug)]
pub struct UrdfArgs {
    pub file: PathBuf,
    /// An end link (repeatable): one chain from the base to it.
    #[arg(long = "tip", value_name = "LINK", required = true)]
    pub tips: Vec<String>,
    /// The base link (default: the root link of the URDF).
    #[arg(long)]
    pub base: Option<String>,
    /// The home value of a joint, by URDF name (repeatable; default: the middle of its limits, else 0).
    #[arg(long = "home", value_name = "NAME=VALUE")]
    pub home: Vec<String>,
    /// An Extended-URDF loops file (`closed_loop`, `type`, `name_mot`): closures, active joints, mounted home.
    #[arg(long, value_name = "ROBOT.yaml")]
    pub loops: Option<PathBuf>,
    /// Write the YAML to this file (only when it changed) instead of standard output.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
}

/// Runs the import, printing the YAML or every problem (as `file:line:column`).
pub fn run_import(args: &ImportArgs) -> ExitCode {
    match import(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

fn import(args: &ImportArgs) -> Result<(), String> {
    let ImportFormat::Urdf(a) = &args.format;
    let mut home = Vec::new();
    for h in &a.home {
        let parsed = h
            .split_once('=')
            .and_then(|(n, v)| Some((n.trim().to_string(), v.trim().parse::<f64>().ok()?)));
        match parsed {
            Some(p) => home.push(p),
            None => {
                return Err(format!(
                    "error: --home `{h}`: write NAME=VALUE, as in --home panda_joint4=-1.5"
                ))
            }
        }
    }
    let options = UrdfOptions {
        tips: a.tips.clone(),
        base: a.base.clone(),
        home,
        loops: a.loops.clone(),
    };
    let source = a.file.display().to_string();
    let text = std::fs::read_to_string(&a.file)
        .map_err(|e| format!("error: cannot read `{source}`: {e}"))?;
    let imported = import_urdf_with_notes(&source, &text, &options).map_err(|d| d.to_string())?;
    for note in &imported.notes {
        eprintln!("note: {note}");
    }
    let yaml = imported.yaml;
    match &a.out {
        Some(path) => mechgen::write_if_changed(path, &yaml).map_err(|e| e.to_string()),
        None => {
            print!("{yaml}");
            Ok(())
        }
    }
}
