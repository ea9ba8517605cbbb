//! `mechgen import urdf ROBOT.urdf --tip LINK [--tip LINK …] [--base LINK] [--home NAME=VALUE …] [--loops ROBOT.yaml] [-o FILE.yaml]`
//! and `mechgen import mjcf MODEL.xml --tip BODY|SITE [--tip …] [--active J]… [--passive J]… [--lock J]… [-o FILE.yaml]`.

use clap::{Args, Subcommand};
use mechgen::{import_mjcf, import_urdf_with_notes, MjcfOptions, UrdfOptions};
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
    /// A MuJoCo MJCF model: one chain per tip body or site, `<equality>` loops as closures.
    Mjcf(MjcfArgs),
}

#[derive(Args, Debug)]
pub struct MjcfArgs {
    pub file: PathBuf,
    /// An end body or site (repeatable): one chain from the world to it.
    #[arg(long = "tip", value_name = "BODY|SITE", required = true)]
    pub tips: Vec<String>,
    /// Exactly these joints are active (repeatable; default: the joints the actuators drive).
    #[arg(long = "active", value_name = "JOINT")]
    pub active: Vec<String>,
    /// Make this joint passive even if an actuator drives it (repeatable).
    #[arg(long = "passive", value_name = "JOINT")]
    pub passive: Vec<String>,
    /// Hold this joint at its qpos0 (repeatable), e.g. a stiff spring.
    #[arg(long = "lock", value_name = "JOINT")]
    pub lock: Vec<String>,
    /// Write the YAML to this file (only when it changed) instead of standard output.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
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
    let (yaml, out) = match &args.format {
        ImportFormat::Urdf(a) => (import_urdf_file(a)?, &a.out),
        ImportFormat::Mjcf(a) => {
            let options = MjcfOptions {
                tips: a.tips.clone(),
                active: a.active.clone(),
                passive: a.passive.clone(),
                lock: a.lock.clone(),
            };
            let (source, text) = read(&a.file)?;
            let yaml = import_mjcf(&source, &text, &options).map_err(|d| d.to_string())?;
            (yaml, &a.out)
        }
    };
    match out {
        Some(path) => mechgen::write_if_changed(path, &yaml).map_err(|e| e.to_string()),
        None => {
            print!("{yaml}");
            Ok(())
        }
    }
}

/// The file as messages name it, and its text.
fn read(file: &std::path::Path) -> Result<(String, String), String> {
    let source = file.display().to_string();
    let text =
        std::fs::read_to_string(file).map_err(|e| format!("error: cannot read `{source}`: {e}"))?;
    Ok((source, text))
}

fn import_urdf_file(a: &UrdfArgs) -> Result<String, String> {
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
    let (source, text) = read(&a.file)?;
    let imported = import_urdf_with_notes(&source, &text, &options).map_err(|d| d.to_string())?;
    for note in &imported.notes {
        eprintln!("note: {note}");
    }
    Ok(imported.yaml)
}
