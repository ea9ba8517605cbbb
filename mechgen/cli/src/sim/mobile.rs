//! Simulation of a mobile robot (paper Sec. 5): θ̇ = Ã(θ) u integrated by RK4
//! through the interpreter, u from the runtime's input–output linearising law
//! ([`mechgen_runtime::control::tracking::point_tracking`]) evaluated at every
//! stage, tracking a time-varying path of the tracking point (or, with an arm,
//! of the task frame's origin). The run is a [`Run`], so its CSV and figures
//! are the holonomic ones, plus a drawing of the robot on its path.
//!
//! In the CSV, `residual` is max |A(θ) θ̇| (the constraint the motion obeys),
//! `manipulability` is |det D D ᵀ|^½ of the decoupling matrix D.

use super::csv::to_csv;
use super::plot::run_figures;
use super::run::{Method, Run, Sample};
use mechgen::ir::{Id, Tape};
use mechgen::mobile::{build, MobileModel};
use mechgen::mobile::{parse_file, Parsed};
use mechgen::model::MobileRobot;
use mechgen_runtime::control::tracking::point_tracking;
use plotters::prelude::*;
use std::path::Path;

/// A reference path of the tracked point: a displacement s(t), s(0) = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PathShape {
    /// R [sin ωt, 1 − cos ωt]: a circle of radius R, tangent to the body's x axis at the start.
    Circle { radius: f64, omega: f64 },
    /// [a sin ωt, (a/2) sin 2ωt]: a figure-eight (lemniscate of Gerono) of width 2a.
    FigureEight { size: f64, omega: f64 },
}

impl PathShape {
    /// s(t) and ṡ(t).
    pub fn at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        match *self {
            PathShape::Circle {
                radius: r,
                omega: w,
            } => (
                [r * (w * t).sin(), r * (1.0 - (w * t).cos())],
                [r * w * (w * t).cos(), r * w * (w * t).sin()],
            ),
            PathShape::FigureEight { size: a, omega: w } => (
                [a * (w * t).sin(), 0.5 * a * (2.0 * w * t).sin()],
                [a * w * (w * t).cos(), a * w * (2.0 * w * t).cos()],
            ),
        }
    }

    /// `circle(R,omega)` or `eight(a,omega)`.
    pub fn parse(s: &str) -> Result<PathShape, String> {
        let s = s.trim();
        let (name, rest) = s.split_once('(').ok_or_else(|| {
            format!("reference `{s}`: expected circle(R,omega) or eight(a,omega)")
        })?;
        let args: Result<Vec<f64>, _> = rest
            .trim_end_matches(')')
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect();
        let args = args.map_err(|_| format!("reference `{s}`: the arguments are numbers"))?;
        match (name.trim(), args.as_slice()) {
            ("circle", [r, w]) => Ok(PathShape::Circle {
                radius: *r,
                omega: *w,
            }),
            ("eight", [a, w]) => Ok(PathShape::FigureEight {
                size: *a,
                omega: *w,
            }),
            _ => Err(format!(
                "reference `{s}`: a mobile robot follows circle(R,omega) or eight(a,omega)"
            )),
        }
    }
}

/// One tracking run.
#[derive(Clone, Debug, PartialEq)]
pub struct MobileCase {
    pub path: PathShape,
    /// k of K = diag(k, k).
    pub gain: f64,
    /// p_d(0) − P(home): the initial error.
    pub offset: [f64; 2],
    pub duration: f64,
    pub dt: f64,
}

/// A robot ready to simulate: its model and the interpreter's tapes.
pub struct MobileSim {
    pub robot: MobileRobot,
    pub model: MobileModel,
    annihilator: Tape,
    pfaffian: Tape,
    /// The tracked point and its 2 × n_u Jacobian through Ã, flat.
    output: Tape,
}

impl MobileSim {
    pub fn new(robot: MobileRobot) -> Result<MobileSim, String> {
        let model = build(&robot).map_err(|e| e.0)?;
        let flat = |m: &[Vec<Id>]| m.iter().flatten().copied().collect::<Vec<Id>>();
        let mut out: Vec<Id>;
        if robot.arm.is_some() {
            out = model.task_pose[..2].to_vec();
            out.extend(flat(&model.task_jacobian[..2]));
        } else {
            out = model.point.to_vec();
            out.extend(flat(&model.point_jacobian));
        }
        Ok(MobileSim {
            annihilator: Tape::new(&model.graph, &flat(&model.annihilator)),
            pfaffian: Tape::new(&model.graph, &flat(&model.pfaffian)),
            output: Tape::new(&model.graph, &out),
            robot,
            model,
        })
    }

    /// `None` when the file has no `mobile_base`.
    pub fn load(path: &Path) -> Option<Result<MobileSim, String>> {
        let text = std::fs::read_to_string(path).ok()?;
        match parse_file(&path.display().to_string(), &text) {
            Ok(Parsed::Mobile(r)) => Some(MobileSim::new(*r)),
            Ok(Parsed::Mechanism(_)) => None,
            Err(d) => mechgen::mobile::is_mobile_file(&text).then(|| Err(d.to_string())),
        }
    }

    /// The tracked point and D (2 × n_u).
    pub fn output(&self, q: &[f64]) -> ([f64; 2], Vec<f64>) {
        let v = self.output.eval(q, &[]);
        ([v[0], v[1]], v[2..].to_vec())
    }

    /// θ̇ = Ã(θ) u.
    pub fn velocity(&self, q: &[f64], u: &[f64]) -> Vec<f64> {
        let at = self.annihilator.eval(q, &[]);
        let nu = u.len();
        (0..q.len())
            .map(|i| (0..nu).map(|k| at[i * nu + k] * u[k]).sum())
            .collect()
    }

    /// The law's input at time t (`Err` if D is singular).
    pub fn control(
        &self,
        case: &MobileCase,
        p0: [f64; 2],
        t: f64,
        q: &[f64],
    ) -> Result<Vec<f64>, String> {
        let (p, d) = self.output(q);
        let (s, sdot) = case.path.at(t);
        let pd = [p0[0] + case.offset[0] + s[0], p0[1] + case.offset[1] + s[1]];
        let nu = self.model.n_inputs();
        macro_rules! law {
            ($m:literal) => {{
                let mut dm = [[0.0; $m]; 2];
                for i in 0..2 {
                    dm[i].copy_from_slice(&d[i * $m..(i + 1) * $m]);
                }
                point_tracking(&dm, &p, &pd, &sdot, &[case.gain; 2]).map(|u| u.to_vec())
            }};
        }
        let u = match nu {
            2 => law!(2),
            3 => law!(3),
            4 => law!(4),
            5 => law!(5),
            6 => law!(6),
            _ => return Err(format!("{nu} inputs: the tracking law takes 2 to 6")),
        };
        u.map_err(|e| {
            format!(
                "t = {t:.3}: the decoupling matrix is singular ({:.2e})",
                e.magnitude
            )
        })
    }

    /// max |A(θ) θ̇|.
    fn constraint_violation(&self, q: &[f64], qdot: &[f64]) -> f64 {
        let a = self.pfaffian.eval(q, &[]);
        a.chunks(q.len().max(1))
            .map(|row| row.iter().zip(qdot).map(|(x, y)| x * y).sum::<f64>().abs())
            .fold(0.0, f64::max)
    }
}

/// Simulates a case from home; a singular D stops the run (`Run::failure`).
pub fn simulate_mobile(sim: &MobileSim, case: &MobileCase) -> Run {
    let q0 = sim.robot.home();
    let (p0, _) = sim.output(&q0);
    let mut q = q0;
    let steps = (case.duration / case.dt).round() as usize;
    let mut samples = Vec::with_capacity(steps + 1);
    let mut failure = None;
    let f = |t: f64, q: &[f64]| -> Result<(Vec<f64>, Vec<f64>), String> {
        let u = sim.control(case, p0, t, q)?;
        Ok((sim.velocity(q, &u), u))
    };
    for k in 0..=steps {
        let t = k as f64 * case.dt;
        let (p, d) = sim.output(&q);
        let (s, _) = case.path.at(t);
        let pd = [p0[0] + case.offset[0] + s[0], p0[1] + case.offset[1] + s[1]];
        let (qdot, u) = match f(t, &q) {
            Ok(v) => v,
            Err(e) => {
                failure = Some(e);
                break;
            }
        };
        let nu = u.len();
        let dd = [
            (0..nu).map(|i| d[i] * d[i]).sum::<f64>(),
            (0..nu).map(|i| d[i] * d[nu + i]).sum::<f64>(),
            (0..nu).map(|i| d[nu + i] * d[nu + i]).sum::<f64>(),
        ];
        samples.push(Sample {
            t,
            desired: pd.to_vec(),
            actual: p.to_vec(),
            error: vec![pd[0] - p[0], pd[1] - p[1]],
            q: q.clone(),
            u: u.clone(),
            residual: sim.constraint_violation(&q, &qdot),
            sigma_min: f64::NAN,
            lambda: 0.0,
            damping: false,
            saturated: false,
            manipulability: (dd[0] * dd[2] - dd[1] * dd[1]).abs().sqrt(),
            jcp_sigma_min: f64::NAN,
        });
        if k == steps {
            break;
        }
        // RK4 with the law evaluated at every stage (continuous feedback)
        let h = case.dt;
        let step = |q: &[f64], k: &[f64], s: f64| -> Vec<f64> {
            q.iter().zip(k).map(|(a, b)| a + s * b).collect()
        };
        let k1 = qdot;
        let stages = f(t + h / 2.0, &step(&q, &k1, h / 2.0)).and_then(|(k2, _)| {
            let (k3, _) = f(t + h / 2.0, &step(&q, &k2, h / 2.0))?;
            let (k4, _) = f(t + h, &step(&q, &k3, h))?;
            Ok((k2, k3, k4))
        });
        match stages {
            Ok((k2, k3, k4)) => {
                for i in 0..q.len() {
                    q[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
    }
    let max_residual = samples.iter().map(|s| s.residual).fold(0.0, f64::max);
    Run {
        name: sim.robot.name.clone(),
        planar: true,
        task_names: vec!["px".into(), "py".into()],
        joint_names: sim.model.names.clone(),
        active_names: sim.model.inputs.clone(),
        samples,
        failure,
        method: Method::Rk4,
        max_residual,
        scaled_steps: 0,
        saturation: Default::default(),
        damped_steps: 0,
    }
}

/// The CSV, the figures of a run and the drawing of the robot on its path.
pub fn write_mobile_outputs(
    sim: &MobileSim,
    run: &Run,
    dir: &Path,
    prefix: &str,
) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let csv = format!("{prefix}.csv");
    std::fs::write(dir.join(&csv), to_csv(run)).map_err(|e| e.to_string())?;
    let mut files = vec![csv];
    files.extend(run_figures(run, dir, prefix, true)?);
    let f = format!("{prefix}_drawing.svg");
    draw_path(sim, run, &dir.join(&f), 6)?;
    files.push(f);
    Ok(files)
}

/// A polyline in the world plane.
type Polyline = Vec<(f64, f64)>;

/// The body's outline and wheels at configuration q, as world polylines.
fn robot_lines(sim: &MobileSim, q: &[f64]) -> (Polyline, Vec<Polyline>) {
    let (x, y, phi) = (q[0], q[1], q[2]);
    let world = |bx: f64, by: f64| {
        (
            x + phi.cos() * bx - phi.sin() * by,
            y + phi.sin() * bx + phi.cos() * by,
        )
    };
    let r = &sim.robot;
    let mut xs: Vec<f64> = r.wheels.iter().map(|w| w.position[0]).collect();
    let mut ys: Vec<f64> = r.wheels.iter().map(|w| w.position[1]).collect();
    xs.extend([-0.1, 0.1]);
    ys.extend([-0.1, 0.1]);
    let (x0, x1) = xs
        .iter()
        .fold((f64::MAX, f64::MIN), |a, v| (a.0.min(*v), a.1.max(*v)));
    let (y0, y1) = ys
        .iter()
        .fold((f64::MAX, f64::MIN), |a, v| (a.0.min(*v), a.1.max(*v)));
    let nose = x1 + 0.5 * (y1 - y0).max(0.1);
    let outline = vec![
        world(x0, y0),
        world(x1, y0),
        world(nose, 0.5 * (y0 + y1)),
        world(x1, y1),
        world(x0, y1),
        world(x0, y0),
    ];
    let wheels = r
        .wheels
        .iter()
        .map(|w| {
            let a = w.orientation + w.variable.map_or(0.0, |v| q[v]);
            let (cx, cy) = (w.position[0], w.position[1]);
            let (dx, dy) = (w.radius * a.cos(), w.radius * a.sin());
            vec![world(cx - dx, cy - dy), world(cx + dx, cy + dy)]
        })
        .collect();
    (outline, wheels)
}

/// The robot at one configuration `q` (`mechgen draw`): its body, wheels
/// and tracked point, captioned with `label`.
pub fn draw_posture(sim: &MobileSim, q: &[f64], label: &str, out: &Path) -> Result<(), String> {
    let (p, _) = sim.output(q);
    let at = Sample {
        t: 0.0,
        desired: p.to_vec(),
        actual: p.to_vec(),
        error: vec![0.0, 0.0],
        q: q.to_vec(),
        u: vec![0.0; sim.model.n_inputs()],
        residual: 0.0,
        sigma_min: f64::NAN,
        lambda: 0.0,
        damping: false,
        saturated: false,
        manipulability: f64::NAN,
        jcp_sigma_min: f64::NAN,
    };
    let run = Run {
        name: sim.robot.name.clone(),
        planar: true,
        task_names: vec!["px".into(), "py".into()],
        joint_names: sim.model.names.clone(),
        active_names: sim.model.inputs.clone(),
        samples: vec![at],
        failure: None,
        method: Method::Rk4,
        max_residual: 0.0,
        scaled_steps: 0,
        damped_steps: 0,
        saturation: Default::default(),
    };
    draw_robot(sim, &run, out, 1, &format!("{} at {label}", run.name))
}

/// The path in the plane: reference, the tracked point, the body, and the
/// robot drawn at `instants` times.
pub fn draw_path(sim: &MobileSim, run: &Run, out: &Path, instants: usize) -> Result<(), String> {
    draw_robot(
        sim,
        run,
        out,
        instants,
        &format!("{}: path in the plane", run.name),
    )
}

/// The robot at `instants` samples of `run`, under `caption`; with more
/// than one sample also the reference, the tracked point and the body's path.
fn draw_robot(
    sim: &MobileSim,
    run: &Run,
    out: &Path,
    instants: usize,
    caption: &str,
) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for s in &run.samples {
        pts.push((s.desired[0], s.desired[1]));
        pts.push((s.actual[0], s.actual[1]));
        pts.push((s.q[0], s.q[1]));
    }
    // the robot drawn at the instants fits too (one posture has no path)
    let n = run.samples.len();
    let drawn: Vec<&Sample> = (0..instants.min(n))
        .map(|k| &run.samples[(k * (n - 1)) / (instants - 1).max(1)])
        .collect();
    for s in &drawn {
        pts.extend(robot_lines(sim, &s.q).0);
    }
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in &pts {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    let span = (x1 - x0).max(y1 - y0).max(1e-3) * 0.6 + 0.3;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let root = SVGBackend::new(out, (800, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(cx - span..cx + span, cy - span..cy + span)
        .map_err(|x| e(&x))?;
    let ticks = super::plot::Ticks::new((cx - span, cx + span), (cy - span, cy + span), false);
    ticks
        .apply(&mut chart.configure_mesh())
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()
        .map_err(|x| e(&x))?;
    if run.samples.len() > 1 {
        let series =
            |f: &dyn Fn(&Sample) -> (f64, f64)| run.samples.iter().map(f).collect::<Vec<_>>();
        chart
            .draw_series(LineSeries::new(
                series(&|s| (s.desired[0], s.desired[1])),
                BLACK.stroke_width(2),
            ))
            .map_err(|x| e(&x))?
            .label("reference p_d(t)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        chart
            .draw_series(LineSeries::new(
                series(&|s| (s.actual[0], s.actual[1])),
                BLUE,
            ))
            .map_err(|x| e(&x))?
            .label("tracked point P(θ)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        chart
            .draw_series(LineSeries::new(
                series(&|s| (s.q[0], s.q[1])),
                RGBColor(150, 150, 150),
            ))
            .map_err(|x| e(&x))?
            .label("body origin (x, y)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(150, 150, 150)));
    }
    for s in drawn {
        let (outline, wheels) = robot_lines(sim, &s.q);
        chart
            .draw_series(std::iter::once(PathElement::new(
                outline,
                RED.stroke_width(2),
            )))
            .map_err(|x| e(&x))?;
        for w in wheels {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    w.to_vec(),
                    BLACK.stroke_width(4),
                )))
                .map_err(|x| e(&x))?;
        }
        chart
            .draw_series(std::iter::once(Circle::new(
                (s.actual[0], s.actual[1]),
                4,
                BLUE.filled(),
            )))
            .map_err(|x| e(&x))?;
    }
    if run.samples.len() > 1 {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

/// The fitted decay rate of error component c over the transient (|e| above
/// max(1e-7, 1e-7 |e(0)|)), as `mechgen paper` fits the holonomic runs.
pub fn fit_rate(run: &Run, c: usize) -> Option<f64> {
    let e0 = run.samples.first()?.error[c].abs();
    let floor = (1e-7 * e0).max(1e-7);
    let end = run
        .samples
        .iter()
        .position(|s| s.error[c].abs() < floor)
        .unwrap_or(run.samples.len());
    super::run::decay_rate(&run.samples[..end], c, 0.0, f64::INFINITY, floor)
}

/// One run of `mechgen paper` for the mobile robots of `mechanisms/mobile/`.
#[derive(Clone, Debug)]
pub struct MobilePaperCase {
    pub key: &'static str,
    pub file: &'static str,
    pub title: &'static str,
    pub case: MobileCase,
}

/// Circles and figure-eights for the differential drive and the car, the
/// unicycle and the mobile manipulator's task point: k = 1 s⁻¹, an initial
/// error of (−0.3, 0.2) m.
pub fn paper_cases() -> Vec<MobilePaperCase> {
    let case = |path, duration| MobileCase {
        path,
        gain: 1.0,
        offset: [-0.3, 0.2],
        duration,
        dt: 0.01,
    };
    vec![
        MobilePaperCase {
            key: "diffdrive_circle",
            file: "differential_drive",
            title: "Differential drive, point 0.2 m ahead of the axle on a circle R = 1 m at 0.3 rad/s",
            case: case(PathShape::Circle { radius: 1.0, omega: 0.3 }, 25.0),
        },
        MobilePaperCase {
            key: "diffdrive_eight",
            file: "differential_drive",
            title: "Differential drive, figure-eight a = 1.5 m at 0.25 rad/s",
            case: case(PathShape::FigureEight { size: 1.5, omega: 0.25 }, 30.0),
        },
        MobilePaperCase {
            key: "car_circle",
            file: "car_like",
            title: "Car-like (kinematic bicycle, L = 1.2 m), point 0.5 m ahead of the front wheel, circle R = 3 m at 0.2 rad/s",
            case: case(PathShape::Circle { radius: 3.0, omega: 0.2 }, 30.0),
        },
        MobilePaperCase {
            key: "car_eight",
            file: "car_like",
            title: "Car-like, figure-eight a = 4 m at 0.15 rad/s",
            case: case(PathShape::FigureEight { size: 4.0, omega: 0.15 }, 40.0),
        },
        MobilePaperCase {
            key: "unicycle_circle",
            file: "unicycle",
            title: "Unicycle, point 0.4 m ahead, circle R = 1 m at 0.3 rad/s",
            case: case(PathShape::Circle { radius: 1.0, omega: 0.3 }, 25.0),
        },
        MobilePaperCase {
            key: "mobile_manipulator_eight",
            file: "mobile_manipulator",
            title: "Mobile manipulator, the arm's end point on a figure-eight a = 1 m at 0.25 rad/s (least-norm u over base and arm)",
            case: case(PathShape::FigureEight { size: 1.0, omega: 0.25 }, 30.0),
        },
    ]
}

/// Runs [`paper_cases`] from `mechanisms/mobile/`, writes their outputs into
/// `out` and returns the section of `index.md`.
pub fn paper_mobile(mechanisms: &Path, out: &Path) -> Result<String, String> {
    let mut table = String::from(
        "\n## Nonholonomic robots (Sec. 5)\n\n\
         θ̇ = Ã(θ) u, u = D⁺(ṗ_d + K e) with D = ∂P/∂θ Ã (input–output linearisation of a point off the \
         axle, De Luca, Oriolo & Samson 1998): ė = −K e, so each |e_i| decays at k = 1 s⁻¹. \
         `residual` in the CSV is max |A(θ) θ̇|.\n\n\
         | run | fitted decay rates (gain) | max \\|e\\| for t ≥ 16 s | max \\|A θ̇\\| |\n|---|---|---|---|\n",
    );
    let mut sections = String::new();
    for c in paper_cases() {
        let path = mechanisms.join("mobile").join(format!("{}.yaml", c.file));
        let sim = MobileSim::load(&path)
            .ok_or_else(|| format!("{}: not a mobile robot", path.display()))??;
        let run = simulate_mobile(&sim, &c.case);
        if let Some(f) = &run.failure {
            return Err(format!("{}: {f}", c.key));
        }
        let files = write_mobile_outputs(&sim, &run, out, c.key)?;
        let rates: Vec<String> = (0..2)
            .map(|i| fit_rate(&run, i).map_or("–".into(), |r| format!("{r:.4}")))
            .collect();
        let after = run
            .samples
            .iter()
            .filter(|s| s.t >= 16.0)
            .map(|s| s.error[0].abs().max(s.error[1].abs()))
            .fold(0.0, f64::max);
        table.push_str(&format!(
            "| `{}` | {} ({}) | {:.1e} | {:.1e} |\n",
            c.key,
            rates.join(", "),
            c.case.gain,
            after,
            run.max_residual
        ));
        sections.push_str(&format!(
            "\n### {}\n\nMechanism `mobile/{}.yaml`. Data: [{}]({}).\n\n",
            c.title, c.file, files[0], files[0]
        ));
        for f in files.iter().skip(1) {
            sections.push_str(&format!("![{f}]({f})\n\n"));
        }
        eprintln!("{}: {} steps", c.key, run.samples.len());
    }
    Ok(table + &sections)
}
