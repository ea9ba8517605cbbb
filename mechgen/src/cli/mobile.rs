//! The commands on a file with a `mobile_base` (docs/nonholonomic.md):
//! `check` prints the nonholonomic analysis, `generate` the module,
//! `simulate` tracks a reference with the input–output linearising law.

use super::json::Json;
use crate::analysis::nonholonomic::report;
use crate::codegen::nonholonomic::generate_mobile;
use crate::frontend::wheels::{is_mobile, lower_mobile};
use crate::frontend::{diagnostic::Diagnostics, yaml::parse_yaml};
use crate::ir::nonholonomic::build;
use crate::model::mobile::MobileRobot;
use std::path::Path;
use std::process::ExitCode;

/// `None` when the file is not a mobile robot (or unreadable: the holonomic
/// path reports that); else the robot or its diagnostics, printed.
pub fn load_mobile(path: &Path) -> Option<Result<MobileRobot, ()>> {
    let text = std::fs::read_to_string(path).ok()?;
    let root = parse_yaml(&text).ok()?;
    if !is_mobile(&root) {
        return None;
    }
    let source = path.display().to_string();
    Some(lower_mobile(&source, &root).map_err(|items| {
        eprintln!("{}", Diagnostics::from_items(&source, &text, items));
    }))
}

/// `mechgen check` of one mobile robot: `None` if the file is not one, else
/// its text and JSON reports, or `Err` (already printed).
pub fn check(path: &Path) -> Option<Result<(String, Json), ()>> {
    let Ok(robot) = load_mobile(path)? else {
        return Some(Err(()));
    };
    let model = match build(&robot) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {}: {}", robot.source, e.0);
            return Some(Err(()));
        }
    };
    let r = report(&robot, &model);
    let text = format!(
        "{}: {} (mobile, nonholonomic model θ̇ = Ã(θ) u) ok\n{}",
        robot.source,
        robot.name,
        r.text(&robot, &model)
    );
    let a = &r.accessibility;
    let opt = |v: Option<usize>| v.map_or(Json::Null, |v| Json::Num(v as f64));
    let json = Json::obj(vec![
        ("file", Json::str(robot.source.clone())),
        ("name", Json::str(robot.name.clone())),
        ("kind", Json::str("mobile")),
        ("coordinates", Json::strs(&model.names)),
        ("inputs", Json::strs(&model.inputs)),
        ("rows", Json::Num(r.rows as f64)),
        ("rank_a", Json::Num(r.rank_a as f64)),
        ("degree_of_mobility", opt(r.mobility)),
        ("degree_of_steerability", opt(r.steerability)),
        ("holonomic", Json::Bool(a.holonomic())),
        ("distribution_rank", Json::Num(a.distribution as f64)),
        ("involutive_closure_rank", Json::Num(a.with_brackets as f64)),
        ("accessibility_rank", Json::Num(a.accessibility as f64)),
        ("max_a_annihilator", Json::Num(r.max_a_annihilator)),
    ]);
    Some(Ok((text, json)))
}

/// `mechgen generate` of a mobile robot: `None` if the file is not one.
pub fn generate(path: &Path, out: Option<&Path>) -> Option<ExitCode> {
    let Ok(robot) = load_mobile(path)? else {
        return Some(ExitCode::FAILURE);
    };
    Some(match generate_mobile(&robot) {
        Ok(g) => match out {
            Some(p) => match crate::codegen::builder::write_if_changed(p, &g.source) {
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
            eprintln!("error: {}: {e}", robot.source);
            ExitCode::FAILURE
        }
    })
}
