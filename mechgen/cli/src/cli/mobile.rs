//! The commands on a file with a `mobile_base` (docs/nonholonomic.md):
//! `check` prints the nonholonomic analysis, `generate` the module,
//! `simulate` tracks a reference with the input–output linearising law,
//! `eval` gives the posture, frames and velocity maps at a configuration
//! (docs/eval-json.md, "A wheeled robot") and `draw` draws it there.

use super::eval::matrix;
use super::json::Json;
use super::set_value::{read_setting_over, Coordinate};
use super::simulate::SimulateArgs;
use crate::sim::mobile::{
    draw_posture, fit_rate, simulate_mobile, write_mobile_outputs, MobileCase, MobileSim, PathShape,
};
use mechgen::analysis::Dense;
use mechgen::ir::Id;
use mechgen::mobile::generate_mobile;
use mechgen::mobile::report;
use mechgen::mobile::{build, values, MobileModel};
use mechgen::mobile::{is_mobile_file, parse_file, Parsed};
use mechgen::model::MobileRobot;
use std::path::Path;
use std::process::ExitCode;

/// `None` when the file is not a mobile robot (or unreadable: the holonomic
/// path reports that); else the robot or its diagnostics, printed.
pub fn load_mobile(path: &Path) -> Option<Result<MobileRobot, ()>> {
    let text = std::fs::read_to_string(path).ok()?;
    match parse_file(&path.display().to_string(), &text) {
        Ok(Parsed::Mobile(r)) => Some(Ok(*r)),
        Ok(Parsed::Mechanism(_)) => None,
        Err(d) => is_mobile_file(&text).then(|| eprintln!("{d}")).map(Err),
    }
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
    Some(super::write_generated(
        generate_mobile(&robot),
        &robot.source,
        out,
    ))
}

/// `mechgen simulate` of a mobile robot: `--reference circle(R,omega)` (the
/// default, `circle(1,0.3)`) or `eight(a,omega)`, `--gain k`, from home with
/// an initial error of (−0.3, 0.2) m.
pub fn simulate(sim: &MobileSim, a: &SimulateArgs) -> Result<(), String> {
    let reference = if a.reference == "hold" {
        "circle(1,0.3)"
    } else {
        a.reference.as_str()
    };
    let gain: f64 = a
        .gain
        .trim()
        .parse()
        .map_err(|_| format!("--gain {}: one positive number for a mobile robot", a.gain))?;
    if !(gain > 0.0 && a.dt > 0.0 && a.duration > 0.0) {
        return Err("--gain, --dt and --duration must be positive".into());
    }
    let case = MobileCase {
        path: PathShape::parse(reference)?,
        gain,
        offset: [-0.3, 0.2],
        duration: a.duration,
        dt: a.dt,
    };
    let run = simulate_mobile(sim, &case);
    let files = write_mobile_outputs(sim, &run, &a.out, &sim.robot.name)?;
    println!(
        "{}: {} steps, RK4, u = D⁺(ṗ_d + K e) (input-output linearisation)",
        sim.robot.name,
        run.samples.len()
    );
    for (c, name) in run.task_names.iter().enumerate() {
        let last = run.samples.last().map_or(f64::NAN, |s| s.error[c]);
        println!(
            "  {name}: gain {gain}, fitted decay rate {}, final error {last:.3e}",
            fit_rate(&run, c).map_or("–".into(), |r| format!("{r:.4}"))
        );
    }
    println!("  max |A θ̇| {:.3e}", run.max_residual);
    println!("  wrote {}", files.join(", "));
    match &run.failure {
        Some(f) => Err(f.clone()),
        None => Ok(()),
    }
}

/// θ of a wheeled robot: home with the `--set NAME=VALUE` coordinates (any
/// of θ: the posture x, y, phi, steering angles, arm joints; no constraint
/// ties them, the wheels constrain velocities only). Values outside limits
/// are warned about on standard error.
pub fn configuration(robot: &MobileRobot, sets: &[String]) -> Result<Vec<f64>, String> {
    let coordinates: Vec<Coordinate> = robot
        .variables
        .iter()
        .map(|v| Coordinate {
            name: &v.name,
            limits: v.limits,
        })
        .collect();
    let parameters = robot.arm.as_ref().map_or(&[][..], |a| &a.parameters[..]);
    let mut q = robot.home();
    for arg in sets {
        let set = read_setting_over(&coordinates, "coordinate", parameters, arg)?;
        if let Some(w) = &set.warning {
            eprintln!("warning: {w}");
        }
        q[set.joint] = set.value;
    }
    Ok(q)
}

/// `mechgen eval` of a wheeled robot: `None` if the file is not one, else
/// the JSON object of docs/eval-json.md ("A wheeled robot") or the error.
pub fn eval(path: &Path, sets: &[String]) -> Option<Result<Json, String>> {
    let Ok(robot) = load_mobile(path)? else {
        return Some(Err(format!("{}: not a valid file", path.display())));
    };
    Some(build(&robot).map_err(|e| e.0).and_then(|model| {
        let q = configuration(&robot, sets)?;
        Ok(eval_json(&robot, &model, &q))
    }))
}

/// The posture, tracking point, task frame and velocity maps of `robot` at θ = `q`.
fn eval_json(robot: &MobileRobot, model: &MobileModel, q: &[f64]) -> Json {
    let g = &model.graph;
    let at = |nodes: &[Id]| values(g, nodes, q);
    let flat = |m: &[Vec<Id>]| -> Vec<Id> { m.iter().flatten().copied().collect() };
    let labelled = |rows: Vec<String>, nodes: &[Vec<Id>]| {
        let dense = Dense::from_row_slice(nodes.len(), model.n_inputs(), &at(&flat(nodes)));
        matrix(rows, model.inputs.clone(), &dense)
    };
    let strings = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let point = at(&model.point);
    let pose = at(&model.task_pose);
    Json::obj(vec![
        ("name", Json::str(&robot.name)),
        ("space", Json::str("planar")),
        ("kind", Json::str("mobile")),
        (
            "coordinates",
            Json::Obj(
                model
                    .names
                    .iter()
                    .zip(q)
                    .map(|(n, &v)| (n.clone(), Json::Num(v)))
                    .collect(),
            ),
        ),
        ("inputs", Json::strs(&model.inputs)),
        ("tracking_point", Json::nums(point)),
        (
            "pose",
            Json::obj(vec![
                ("x", Json::Num(pose[0])),
                ("y", Json::Num(pose[1])),
                ("phi", Json::Num(pose[2])),
            ]),
        ),
        (
            "annihilator",
            labelled(model.names.clone(), &model.annihilator),
        ),
        (
            "point_jacobian",
            labelled(strings(&["x", "y"]), &model.point_jacobian),
        ),
        (
            "task_jacobian",
            labelled(strings(&["x", "y", "phi"]), &model.task_jacobian),
        ),
    ])
}

/// `mechgen draw` of a wheeled robot: `None` if the file is not one.
pub fn draw(path: &Path, sets: &[String], out: &Path) -> Option<Result<(), String>> {
    let sim = match MobileSim::load(path)? {
        Ok(sim) => sim,
        Err(e) => return Some(Err(e)),
    };
    Some(configuration(&sim.robot, sets).and_then(|q| {
        let label = if sets.is_empty() {
            "home".to_string()
        } else {
            sets.join(", ")
        };
        draw_posture(&sim, &q, &label, out)?;
        println!("wrote {}", out.display());
        Ok(())
    }))
}
