//! The paper's Section 6 reproduced (Fig. 4, 5, 6) plus the spatial 6-UPS
//! platform: every run's CSV and figures into one folder with an index.

use super::csv::to_csv;
use super::draw::draw_run;
use super::model::{ControlConfig, SimModel};
use super::plot::run_figures;
use super::reference::Reference;
use super::run::{simulate, Method, Run, Sample, SimConfig};
use super::scan::{plot_1d, scan_1d, Axis, Found};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// One simulation of the paper.
#[derive(Clone, Debug)]
pub struct Case {
    pub key: &'static str,
    pub figure: &'static str,
    pub title: &'static str,
    pub mechanism: &'static str,
    pub reference: &'static str,
    pub gains: Vec<f64>,
    pub duration: f64,
    pub dt: f64,
}

/// The runs of `mechgen paper` (gains of Sec. 6: k_φ = 50, K = diag(50, 50, 1)).
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            key: "fig4_ramps",
            figure: "Fig. 4(a, b)",
            title: "Four-bar linkage, train of ramps for φ (6.0 ↔ 7.5 at 0.3 rad/s; home φ = 6.556159829956429), k_φ = 50",
            mechanism: "four_bar",
            reference: "phi=triangle(-0.556159829956429,0.943840170043571,0.3)",
            gains: vec![50.0],
            duration: 20.0,
            dt: 2e-3,
        },
        Case {
            key: "fig4_sine",
            figure: "Fig. 4(c, d)",
            title: "Four-bar linkage, φ_d = 6.8 + 0.6 sin(0.5 t) (home φ = 6.556159829956429), k_φ = 50",
            mechanism: "four_bar",
            reference: "phi=sine(0.243840170043571,0.6,0.5)",
            gains: vec![50.0],
            duration: 20.0,
            dt: 2e-3,
        },
        Case {
            key: "fig5_3rpr",
            figure: "Fig. 5",
            title: "Planar Gough–Stewart (3-RPR): circle of radius 0.2 around home, φ_d = home + 0.1 cos(0.5 t), K = diag(50, 50, 1)",
            mechanism: "planar_gough_stewart",
            reference: "circle(0.2,0.5,0.7853981633974483); phi=sine(0,0.1,0.5,1.5707963267948966)",
            gains: vec![50.0, 50.0, 1.0],
            duration: 20.0,
            dt: 5e-3,
        },
        Case {
            key: "fig6_contacts",
            figure: "Fig. 6",
            title: "Two cooperating arms, point contacts (n_p = 2 < r = 3): object on a circle of radius 0.1 around home, φ_d = home + 0.1 cos(0.5 t), K = diag(50, 50, 1)",
            mechanism: "coop_arms_contacts",
            reference: "circle(0.1,0.5,0.7853981633974483); phi=sine(0,0.1,0.5,1.5707963267948966)",
            gains: vec![50.0, 50.0, 1.0],
            duration: 20.0,
            dt: 5e-3,
        },
        Case {
            key: "fig6_rigid",
            figure: "Fig. 6 (rigid grasp)",
            title: "Two cooperating arms, rigid grasp (n_p = 0): same reference, K = diag(50, 50, 1)",
            mechanism: "coop_arms_rigid",
            reference: "circle(0.1,0.5,0.7853981633974483); phi=sine(0,0.1,0.5,1.5707963267948966)",
            gains: vec![50.0, 50.0, 1.0],
            duration: 20.0,
            dt: 5e-3,
        },
        Case {
            key: "ups6_spatial",
            figure: "spatial",
            title: "6-UPS Stewart–Gough platform: 6-D trajectory around home (circle in x-y, z oscillation, rotation about (1,2,3)), K = 50 I",
            mechanism: "stewart_gough_6ups",
            reference: "x=sine(0,0.1,1,1.5707963267948966); y=sine(0,0.1,1,0.7853981633974483); z=sine(0,0.05,2,0.7853981633974483); axis(1,2,3); angle=sine(0,0.1,1,1.5707963267948966)",
            gains: vec![50.0; 6],
            duration: std::f64::consts::TAU,
            dt: 5e-3,
        },
    ]
}

/// Measured numbers of one run.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub case: Case,
    pub run: Run,
    /// Fitted decay rate of each error component (None: no initial error).
    pub rates: Vec<Option<f64>>,
    /// Time after which the transient is considered over.
    pub settled_after: f64,
    /// max |e| after the transient, per component.
    pub tracking: Vec<f64>,
    pub files: Vec<String>,
    pub seconds: f64,
}

/// Fit the decay rate of component `c` over the initial transient: from t = 0
/// until |e| falls below max(1e-6, 1e-6 |e(0)|), for |e(0)| > 1e-5 (above the
/// integrator's tracking floor).
pub fn fit_rate(samples: &[Sample], c: usize) -> Option<f64> {
    let e0 = samples.first()?.error[c].abs();
    if e0 < 1e-5 {
        return None;
    }
    let floor = (1e-6 * e0).max(1e-6);
    let end = samples
        .iter()
        .position(|s| s.error[c].abs() < floor)
        .unwrap_or(samples.len());
    super::run::decay_rate(&samples[..end], c, 0.0, f64::INFINITY, floor)
}

/// The transient is over after 16 / k_min (|e| below e^-16 of its start), at
/// most 3/4 of the run.
pub fn settled_after(gains: &[f64], duration: f64) -> f64 {
    let kmin = gains.iter().copied().fold(f64::INFINITY, f64::min);
    (16.0 / kmin).min(0.75 * duration)
}

pub fn tracking(samples: &[Sample], after: f64, nt: usize) -> Vec<f64> {
    (0..nt)
        .map(|c| {
            samples
                .iter()
                .filter(|s| s.t >= after)
                .map(|s| s.error[c].abs())
                .fold(0.0, f64::max)
        })
        .collect()
}

/// The CSV, the figures and the drawing of a run into `dir`.
pub fn write_outputs(
    model: &SimModel,
    run: &Run,
    dir: &Path,
    prefix: &str,
    log_error: bool,
) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let csv = format!("{prefix}.csv");
    std::fs::write(dir.join(&csv), to_csv(run)).map_err(|e| e.to_string())?;
    let mut files = vec![csv];
    files.extend(run_figures(run, dir, prefix, log_error)?);
    let f = format!("{prefix}_drawing.svg");
    draw_run(model, run, &dir.join(&f), 5)?;
    files.push(f);
    Ok(files)
}

/// Run one case from the mechanism folder `mechanisms`.
pub fn run_case(case: &Case, mechanisms: &Path, out: &Path) -> Result<Outcome, String> {
    let start = std::time::Instant::now();
    let model = SimModel::load(&mechanisms.join(format!("{}.yaml", case.mechanism)))?;
    let home_pose = model.pose(&model.home);
    let reference = Reference::parse(case.reference, model.planar(), &home_pose)?;
    let cfg = SimConfig {
        dt: case.dt,
        duration: case.duration,
        method: Method::Rk4,
        control: ControlConfig::new(case.gains.clone()),
    };
    let run = simulate(&model, &reference, &cfg, &model.home);
    if let Some(f) = &run.failure {
        return Err(format!("{}: {f}", case.key));
    }
    let files = write_outputs(&model, &run, out, case.key, true)?;
    let nt = model.nt();
    let rates = (0..nt).map(|c| fit_rate(&run.samples, c)).collect();
    let after = settled_after(&case.gains, case.duration);
    Ok(Outcome {
        tracking: tracking(&run.samples, after, nt),
        case: case.clone(),
        run,
        rates,
        settled_after: after,
        files,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The folder of the paper's mechanism files and why it was chosen (the line
/// `mechgen paper` prints on stderr): `given` (`--mechanisms`), else
/// `./mechanisms`, else the `mechanisms` folder of the source tree this binary
/// was built from; an error with the hint when the chosen one lacks the files.
pub fn mechanisms_folder(given: Option<&Path>) -> Result<(PathBuf, String), String> {
    let has_files = |d: &Path| d.join("four_bar.yaml").is_file();
    let hint = "give the folder of the mechanism files with --mechanisms DIR \
                (the repository's mechanisms/)";
    if let Some(d) = given {
        return if has_files(d) {
            Ok((
                d.to_path_buf(),
                format!("mechanism files from {}", d.display()),
            ))
        } else {
            Err(format!(
                "--mechanisms {}: no four_bar.yaml there; {hint}",
                d.display()
            ))
        };
    }
    let local = PathBuf::from("mechanisms");
    if has_files(&local) {
        return Ok((local, "mechanism files from ./mechanisms".into()));
    }
    let built = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../mechanisms");
    if has_files(&built) {
        let shown = built.canonicalize().unwrap_or(built.clone());
        let why = format!(
            "no ./mechanisms here: mechanism files from {}, the source tree this binary was built from \
             (--mechanisms DIR chooses another)",
            shown.display()
        );
        return Ok((built, why));
    }
    Err(format!("no ./mechanisms here; {hint}"))
}

/// The four-bar's toggles: the scan of θ1 over 0.5..2.5 and its plot
/// `four_bar_singularities.svg` in `out`.
pub fn four_bar_scan(mechanisms: &Path, out: &Path) -> Result<Vec<Found>, String> {
    let fb = SimModel::load(&mechanisms.join("four_bar.yaml"))?;
    let axis = Axis::parse(&fb, "theta1=0.5:2.5:81")?;
    let (points, found) = scan_1d(&fb, &axis, &fb.home);
    plot_1d(
        &out.join("four_bar_singularities.svg"),
        "four_bar",
        &axis,
        &points,
        &found,
    )?;
    Ok(found)
}

/// All runs, the four-bar singularity scan, and `index.md`.
pub fn paper(mechanisms: &Path, out: &Path) -> Result<Vec<Outcome>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut outcomes = Vec::new();
    for case in cases() {
        let o = run_case(&case, mechanisms, out)?;
        eprintln!(
            "{}: {} steps in {:.2} s",
            case.key,
            o.run.samples.len(),
            o.seconds
        );
        outcomes.push(o);
    }
    let found = four_bar_scan(mechanisms, out)?;

    let mut md = String::new();
    let _ = writeln!(
        md,
        "# The paper's Section 6, reproduced by `mechgen paper`\n"
    );
    let _ = writeln!(
        md,
        "Kinematic control u = G⁺[ẋ_d + K e; 0] + (I − G⁺G) ū (eq. 9, 26, 46, 60; ū = 0 here), \
         integrated with RK4, the passive joints by the loop-closure solve at every stage. \
         The error of a proportional-plus-feedforward law obeys ė = −K e, so each |e_i| decays \
         at the rate k_i: the fitted rates below are the least-squares slopes of ln|e_i(t)| over the \
         transient. Every run's CSV has one row per step.\n"
    );
    let _ = writeln!(md, "| run | figure | steps | fitted decay rates (gains) | max \\|e\\| after the transient | max closure residual | time |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for o in &outcomes {
        let rates: Vec<String> = o
            .rates
            .iter()
            .zip(&o.case.gains)
            .zip(&o.run.task_names)
            .map(|((r, k), n)| match r {
                Some(r) => format!("{n}: {r:.3} ({k})"),
                None => format!("{n}: – ({k})"),
            })
            .collect();
        let track = o.tracking.iter().copied().fold(0.0, f64::max);
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} | {:.2e} (t ≥ {:.2} s) | {:.2e} | {:.2} s |",
            o.case.key,
            o.case.figure,
            o.run.samples.len(),
            rates.join(", "),
            track,
            o.settled_after,
            o.run.max_residual,
            o.seconds
        );
    }
    let _ = writeln!(
        md,
        "\nThe ramp train is not smooth: at each corner the feedforward jumps by 2 × 0.3 rad/s \
         inside one step, which leaves an error of order 1e-4 that then decays at k_φ (visible \
         in its error plot); the smooth references track below 1e-7 once the transient is over \
         (after 16/k_min). The closure residual is ‖c(θ)‖₂ after the solve of every step.\n"
    );
    for o in &outcomes {
        let _ = writeln!(md, "## {} — {}\n", o.case.figure, o.case.title);
        let _ = writeln!(
            md,
            "Mechanism `{}.yaml`, reference `{}`, dt = {} s, {} s. Data: [{}]({}).\n",
            o.case.mechanism, o.case.reference, o.case.dt, o.case.duration, o.files[0], o.files[0]
        );
        for f in o.files.iter().skip(1) {
            let _ = writeln!(md, "![{f}]({f})\n");
        }
    }
    let _ = writeln!(md, "## Four-bar singularities (Sec. 3.1)\n");
    for f in &found {
        let _ = writeln!(
            md,
            "- {} singularity at θ1 = {:.7} ({}; σ_min(J_cp) = {:.2e})",
            f.kind.as_str(),
            f.at,
            f.how,
            f.jcp_sigma_min
        );
    }
    let _ = writeln!(
        md,
        "\n![four_bar_singularities.svg](four_bar_singularities.svg)\n"
    );
    md.push_str(&super::mobile::paper_mobile(mechanisms, out)?);
    std::fs::write(out.join("index.md"), md).map_err(|e| e.to_string())?;
    Ok(outcomes)
}
