//! `mechgen simulate`, `mechgen singularities`, `mechgen draw`, `mechgen paper`:
//! the control laws and the singularity analysis through the interpreter.

use crate::sim::model::{ControlConfig, Objectives};
use crate::sim::paper;
use crate::sim::run::{simulate, Method, SimConfig};
use crate::sim::scan::{plot_1d, plot_2d, scan_1d, scan_2d, Axis};
use crate::sim::{draw, Reference, SimModel};
use std::path::{Path, PathBuf};

/// Options of `mechgen simulate`.
#[derive(clap::Args, Debug, Clone)]
pub struct SimulateArgs {
    pub file: PathBuf,
    /// The reference: `;`-separated items, every value relative to home (the
    /// reference is home plus the signal), e.g. `phi=triangle(-0.5,1,0.3)`,
    /// `phi=sine(0.2,0.6,0.5)`, `x=step(0,0.1,0.5)` (home, then home + 0.1 from
    /// t = 0.5 s), `circle(0.2,0.5)` (around home), `axis(1,1,1); angle=sine(0,0.1,1)`
    /// (spatial), `csv:FILE` (rows t,x,y,phi or t,x,y,z,angle of offsets from home).
    /// Default: hold home.
    #[arg(long, default_value = "hold")]
    pub reference: String,
    /// The diagonal of K: one value for all task components, or one per component (comma-separated).
    #[arg(long, default_value = "50")]
    pub gain: String,
    /// Simulated time, s.
    #[arg(long, default_value_t = 10.0)]
    pub duration: f64,
    /// Fixed step, s.
    #[arg(long, default_value_t = 1e-3)]
    pub dt: f64,
    /// rk4 (default), euler, or eq7 (integrate eq. 7 for the passive joints, no closure solve: drift reported).
    #[arg(long, default_value = "rk4")]
    pub integrator: String,
    /// Weight K̄ of the manipulability gradient in ū (eq. 61).
    #[arg(long, default_value_t = 0.0)]
    pub manipulability: f64,
    /// Weight K̄ of the joint-limit measure gradient in ū.
    #[arg(long, default_value_t = 0.0)]
    pub joint_limits: f64,
    /// An obstacle point `x,y[,z]` (repeatable); used with --obstacle-weight.
    #[arg(long = "obstacle", value_name = "X,Y[,Z]")]
    pub obstacles: Vec<String>,
    /// Weight K̄ of the obstacle-distance gradient in ū.
    #[arg(long, default_value_t = 0.0)]
    pub obstacle_weight: f64,
    /// ε of the damping rule (damped below σ_min = ε).
    #[arg(long, default_value_t = 1e-2)]
    pub damping_eps: f64,
    /// λ_max of the damping rule (0: plain pseudo-inverse).
    #[arg(long, default_value_t = 5e-2)]
    pub lambda_max: f64,
    /// Largest active joint rate (the rates are scaled down uniformly above it).
    #[arg(long)]
    pub max_rate: Option<f64>,
    /// Plot |e| on a linear instead of a log scale.
    #[arg(long)]
    pub linear_error: bool,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

fn parse_gains(s: &str, nt: usize) -> Result<Vec<f64>, String> {
    let v: Result<Vec<f64>, _> = s.split(',').map(|x| x.trim().parse::<f64>()).collect();
    let v = v.map_err(|_| format!("--gain {s}: not numbers"))?;
    if v.iter().any(|k| k.is_nan() || *k <= 0.0) {
        return Err(format!("--gain {s}: gains must be positive"));
    }
    match v.len() {
        1 => Ok(vec![v[0]; nt]),
        n if n == nt => Ok(v),
        n => Err(format!("--gain {s}: {n} values for {nt} task components")),
    }
}

fn parse_point(s: &str) -> Result<[f64; 3], String> {
    let v: Result<Vec<f64>, _> = s.split(',').map(|x| x.trim().parse::<f64>()).collect();
    match v
        .map_err(|_| format!("--obstacle {s}: not numbers"))?
        .as_slice()
    {
        [x, y] => Ok([*x, *y, 0.0]),
        [x, y, z] => Ok([*x, *y, *z]),
        _ => Err(format!("--obstacle {s}: expected x,y or x,y,z")),
    }
}

/// The summary's saturation line: how many steps saturated, which joints,
/// by how much.
fn saturation_summary(run: &crate::sim::Run) -> String {
    let sat = &run.saturation;
    let saturated = run.samples.iter().filter(|s| s.saturated).count();
    let names = |set: &std::collections::BTreeSet<usize>| -> String {
        let v: Vec<&str> = set.iter().map(|&i| run.active_names[i].as_str()).collect();
        v.join(", ")
    };
    let mut line = format!("saturated steps {saturated} of {}", run.samples.len());
    if sat.rate_steps > 0 {
        line += &format!(
            "; rates scaled to --max-rate at {} steps (peak requested/allowed {:.3}, joints {})",
            sat.rate_steps,
            sat.peak_ratio,
            names(&sat.rate_joints)
        );
    }
    if run.scaled_steps > 0 {
        line += &format!("; steps shortened at {}", run.scaled_steps);
        line += &if sat.limit_joints.is_empty() {
            " (by the closure)".to_string()
        } else {
            format!(" (at a limit: {})", names(&sat.limit_joints))
        };
    }
    line
}

pub fn run_simulate(a: &SimulateArgs) -> Result<(), String> {
    if let Some(sim) = crate::sim::mobile::MobileSim::load(&a.file) {
        return super::mobile::simulate(&sim?, a);
    }
    let model = SimModel::load(&a.file)?;
    let home_pose = model.pose(&model.home);
    let reference = Reference::parse(&a.reference, model.planar(), &home_pose)?;
    let mut control = ControlConfig::new(parse_gains(&a.gain, model.nt())?);
    control.dls.epsilon = a.damping_eps;
    control.dls.lambda_max = a.lambda_max;
    control.dls.max_rate = a.max_rate.unwrap_or(f64::INFINITY);
    control.objectives = Objectives {
        manipulability: a.manipulability,
        joint_limits: a.joint_limits,
        obstacles: a.obstacle_weight,
        obstacle_points: a
            .obstacles
            .iter()
            .map(|s| parse_point(s))
            .collect::<Result<_, _>>()?,
    };
    if !(a.dt > 0.0 && a.duration > 0.0) {
        return Err("--dt and --duration must be positive".into());
    }
    let cfg = SimConfig {
        dt: a.dt,
        duration: a.duration,
        method: a.integrator.parse::<Method>()?,
        control,
    };
    let run = simulate(&model, &reference, &cfg, &model.home);
    let files = paper::write_outputs(&model, &run, &a.out, &model.m.name, !a.linear_error)?;
    let nt = model.nt();
    println!(
        "{}: {} steps, integrator {:?}",
        model.m.name,
        run.samples.len(),
        run.method
    );
    for (c, name) in run.task_names.iter().enumerate() {
        let rate = paper::fit_rate(&run.samples, c);
        let last = run.samples.last().map(|s| s.error[c]).unwrap_or(f64::NAN);
        println!(
            "  {name}: gain {}, fitted decay rate {}, final error {last:.3e}",
            cfg.control.gains[c],
            rate.map(|r| format!("{r:.4}"))
                .unwrap_or_else(|| "–".into())
        );
    }
    let after = paper::settled_after(&cfg.control.gains, a.duration);
    let tr = paper::tracking(&run.samples, after, nt);
    println!(
        "  max |e| for t ≥ {after:.3} s: {:.3e}",
        tr.iter().copied().fold(0.0, f64::max)
    );
    println!(
        "  max closure residual {:.3e}{}; damped steps {}",
        run.max_residual,
        if run.method == Method::Eq7 {
            " (eq. 7 drift)"
        } else {
            ""
        },
        run.damped_steps,
    );
    println!("  {}", saturation_summary(&run));
    for f in &files {
        println!("  wrote {}", a.out.join(f).display());
    }
    match run.failure {
        Some(f) => Err(format!("the run stopped early: {f}")),
        None => Ok(()),
    }
}

/// Where `singularities --out PATH` writes its plot: `PATH` itself when it
/// names an SVG file, else `PATH/NAME_singularities.svg` (the folder created).
fn scan_plot_path(out: &Path, name: &str) -> Result<PathBuf, String> {
    if out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
    {
        return Ok(out.to_path_buf());
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(out.join(format!("{name}_singularities.svg")))
}

/// `mechgen singularities`: the scan's findings on standard output; the plot
/// of the margins only where `out` asks for it.
pub fn run_singularities(file: &Path, scans: &[String], out: Option<&Path>) -> Result<(), String> {
    let model = SimModel::load(file)?;
    let axes: Vec<Axis> = scans
        .iter()
        .map(|s| Axis::parse(&model, s))
        .collect::<Result<_, _>>()?;
    let plot = out.map(|o| scan_plot_path(o, &model.m.name)).transpose()?;
    match axes.as_slice() {
        [a] => {
            let (points, found) = scan_1d(&model, a, &model.home);
            let assembled = points.iter().filter(|p| p.q.is_some()).count();
            println!(
                "{}: scanned {} = {}..{} ({} samples, {} assembled)",
                model.m.name, a.name, a.lo, a.hi, a.n, assembled
            );
            if found.is_empty() {
                println!("  no rank drop found");
            }
            for f in &found {
                println!(
                    "  {} singularity at {} = {:.7} ({}; σ_min(J_cp) = {:.3e}, σ_min(J̄_task) = {:.3e})",
                    f.kind.as_str(),
                    a.name,
                    f.at,
                    f.how,
                    f.jcp_sigma_min,
                    f.jbar_sigma_min
                );
            }
            if let Some(plot) = &plot {
                plot_1d(plot, &model.m.name, a, &points, &found)?;
            }
        }
        [a1, a2] => {
            let found = scan_2d(&model, a1, a2, &model.home);
            println!(
                "{}: scanned {} × {} ({} × {} samples)",
                model.m.name, a1.name, a2.name, a1.n, a2.n
            );
            for f in &found {
                println!(
                    "  {} singularity at {} = {:.7}, {} = {:.7} ({})",
                    f.kind.as_str(),
                    a1.name,
                    f.other.unwrap_or(f64::NAN),
                    a2.name,
                    f.at,
                    f.how
                );
            }
            if let Some(plot) = &plot {
                plot_2d(plot, &model.m.name, a1, a2, &found)?;
            }
        }
        _ => return Err("give one or two --scan JOINT=LO:HI:N".into()),
    }
    match plot {
        Some(plot) => println!("  wrote {}", plot.display()),
        None => println!(
            "  (no plot written: add --out DIR or -o FILE.svg for the plot of the margins)"
        ),
    }
    Ok(())
}

pub fn run_draw(
    file: &Path,
    sets: &[String],
    out: &Path,
    view: crate::sim::spatial_draw::View,
) -> Result<(), String> {
    let model = SimModel::load(file)?;
    let s = super::eval::parse_sets(&model.m, sets)?;
    if s.iter().any(|(i, _)| !model.m.joints[*i].actuated) {
        return Err("--set active joints only; the passive ones are solved".into());
    }
    let mut qa = model.active_of(&model.home);
    for (i, v) in &s {
        if let Some(k) = model.ev.active.iter().position(|a| a == i) {
            qa[k] = *v;
        }
    }
    let q = model
        .solve(&qa, &model.home)
        .map_err(|r| format!("the loop does not close there (residual {r:.3e})"))?;
    let label = if sets.is_empty() {
        "home".to_string()
    } else {
        sets.join(", ")
    };
    if model.planar() {
        draw::draw(&model, &[(label, q)], &[], out, &model.m.name)?;
    } else {
        crate::sim::spatial_draw::draw_spatial(
            &model,
            &[(label, q)],
            &[],
            out,
            &model.m.name,
            view,
        )?;
    }
    println!("wrote {}", out.display());
    Ok(())
}

pub fn run_paper(mechanisms: Option<&Path>, out: &Path) -> Result<(), String> {
    let (dir, why) = paper::mechanisms_folder(mechanisms)?;
    eprintln!("{why}");
    let outcomes = paper::paper(&dir, out)?;
    for o in &outcomes {
        let rates: Vec<String> = o
            .rates
            .iter()
            .map(|r| r.map(|r| format!("{r:.3}")).unwrap_or_else(|| "–".into()))
            .collect();
        println!(
            "{:14} rates [{}] (gains {:?}); max |e| after {:.2} s: {:.2e}; max residual {:.2e}",
            o.case.key,
            rates.join(", "),
            o.case.gains,
            o.settled_after,
            o.tracking.iter().copied().fold(0.0, f64::max),
            o.run.max_residual
        );
    }
    println!("wrote {}", out.join("index.md").display());
    Ok(())
}
