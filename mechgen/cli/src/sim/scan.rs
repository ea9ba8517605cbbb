//! `mechgen singularities`: scan one or two active joints, the passive joints
//! by the closure solve with continuation along the scan, detect the rank drops
//! (Sec. 2, 3.1, 4.5) and refine each by bisection.
//!
//! Detected, between consecutive samples:
//! * **actuator** singularity (J_cp loses rank): `det J_cp` changes sign
//!   (square J_cp), or the loop stops closing (a fold of the closure: beyond
//!   it there is no assembly, and at it J_cp is singular);
//! * **end-effector** singularity (J̄_task loses rank; for an over-actuated
//!   mechanism, J̄_task N with N a basis of null C, the admissible rates): `det J̄_task` changes
//!   sign (square), or σ_min(J̄_task) has a local minimum below 1e-3 σ_max;
//! * **structural**: both within 1e-4 of each other.
//!
//! Each is refined by bisection to an interval below 1e-7.

use super::model::SimModel;
use super::plot::{write_panels, Panel, Series};
use mechgen::analysis;
use std::path::Path;

/// One scanned joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Index in θ.
    pub joint: usize,
    /// Index in θ_a.
    pub active: usize,
    pub name: String,
    pub lo: f64,
    pub hi: f64,
    pub n: usize,
}

impl Axis {
    pub fn parse(model: &SimModel, spec: &str) -> Result<Axis, String> {
        let (name, range) = spec
            .split_once('=')
            .ok_or_else(|| format!("--scan {spec}: expected JOINT=LO:HI:N"))?;
        let parts: Vec<&str> = range.split(':').collect();
        let [lo, hi, n] = parts.as_slice() else {
            return Err(format!("--scan {spec}: expected JOINT=LO:HI:N"));
        };
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| format!("--scan {spec}: `{s}` is not a number"))
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("--scan {spec}: `{n}` is not a count"))?;
        if hi.is_nan() || lo.is_nan() || hi <= lo || n < 2 {
            return Err(format!("--scan {spec}: needs LO < HI and N ≥ 2"));
        }
        let joint = model
            .m
            .joints
            .iter()
            .position(|j| j.name == name.trim())
            .ok_or_else(|| format!("--scan {spec}: no joint `{}`", name.trim()))?;
        let active = model
            .ev
            .active
            .iter()
            .position(|&a| a == joint)
            .ok_or_else(|| {
                format!(
                    "--scan {spec}: `{}` is passive; scan active joints",
                    name.trim()
                )
            })?;
        Ok(Axis {
            joint,
            active,
            name: name.trim().to_string(),
            lo,
            hi,
            n,
        })
    }

    pub fn value(&self, i: usize) -> f64 {
        self.lo + (self.hi - self.lo) * i as f64 / (self.n - 1) as f64
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Actuator,
    EndEffector,
    Structural,
}

impl Kind {
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Actuator => "actuator",
            Kind::EndEffector => "end-effector",
            Kind::Structural => "structural",
        }
    }
}

/// Margins at one sample.
#[derive(Clone, Debug)]
pub struct Point {
    pub value: f64,
    pub q: Option<Vec<f64>>,
    pub jcp_sigma_min: f64,
    pub jcp_det: f64,
    pub jbar_sigma_min: f64,
    pub jbar_det: f64,
    pub manipulability: f64,
    pub condition: f64,
}

/// A refined singularity.
#[derive(Clone, Debug)]
pub struct Found {
    pub kind: Kind,
    /// The scanned joint's value.
    pub at: f64,
    /// The other scanned joint's value (2-D scans).
    pub other: Option<f64>,
    pub how: String,
    pub jcp_sigma_min: f64,
    pub jbar_sigma_min: f64,
    /// θ at the refined point.
    pub q: Vec<f64>,
}

/// Measures at a solved θ.
pub fn measure(model: &SimModel, value: f64, q: Option<Vec<f64>>) -> Point {
    let nan = f64::NAN;
    let Some(qq) = q.clone() else {
        return Point {
            value,
            q,
            jcp_sigma_min: nan,
            jcp_det: nan,
            jbar_sigma_min: nan,
            jbar_det: nan,
            manipulability: nan,
            condition: nan,
        };
    };
    let numbers = model.ev.at(&qq);
    let p = numbers.partitions(&model.ev.active, &model.ev.passive);
    let (jcp_sigma_min, jcp_det) = if p.jcp.ncols() == 0 {
        (nan, nan)
    } else {
        let sv = analysis::singular_values(&p.jcp);
        let det = if p.jcp.is_square() {
            p.jcp.determinant()
        } else {
            nan
        };
        (sv.last().copied().unwrap_or(0.0), det)
    };
    let (mut jbar_sigma_min, mut jbar_det, mut manipulability, mut condition) =
        (nan, nan, nan, nan);
    if let Ok(red) = analysis::reduced_jacobian(&p) {
        let mut jt = analysis::task_rows(&red.jbar, &model.m.task);
        if model.c_rank() > 0 {
            // Over-actuated: the task map on the admissible rates, J̄_task N
            // with N a basis of null C (what the controller inverts).
            let na = model.na();
            let c = super::model::row_major(&red.consistency);
            let (mut basis, mut g, mut v) =
                (vec![0.0; na * na], vec![0.0; na * na], vec![0.0; na * na]);
            let (k, _) = mechgen_runtime::control::null_basis(
                &c,
                red.consistency.nrows(),
                na,
                model.c_rank(),
                1e-9,
                &mut basis,
                &mut g,
                &mut v,
            );
            let n = mechgen::analysis::Dense::from_fn(na, k, |i, j| basis[i * na + j]);
            jt = &jt * &n;
        }
        let sv = analysis::singular_values(&jt);
        jbar_sigma_min = sv.last().copied().unwrap_or(0.0);
        // The sign of det(J̄_task N) depends on the arbitrary orientation of N:
        // only the plain square case uses the sign test.
        jbar_det = if jt.is_square() && model.c_rank() == 0 {
            jt.determinant()
        } else {
            nan
        };
        manipulability = sv.iter().product();
        condition = match (sv.first(), sv.last()) {
            (Some(&a), Some(&b)) if b > 0.0 => a / b,
            _ => f64::INFINITY,
        };
    }
    Point {
        value,
        q,
        jcp_sigma_min,
        jcp_det,
        jbar_sigma_min,
        jbar_det,
        manipulability,
        condition,
    }
}

/// θ with the scanned active joint at `v`, from `from` (continuation). For an
/// over-actuated mechanism (n_p < r, the active joints themselves constrained)
/// the other joints, active and passive, close the loop by the smallest change.
fn solve_at(model: &SimModel, axis: &Axis, v: f64, from: &[f64]) -> Option<Vec<f64>> {
    let q = if model.c_rank() > 0 {
        let mut q = from.to_vec();
        q[axis.joint] = v;
        close_others(model, axis.joint, q)?
    } else {
        let mut qa = model.active_of(from);
        qa[axis.active] = v;
        model.solve(&qa, from).ok()?
    };
    let jump = model
        .ev
        .passive
        .iter()
        .map(|&i| (q[i] - from[i]).abs())
        .fold(0.0, f64::max);
    (jump <= 0.5).then_some(q)
}

/// Gauss–Newton θ_o ← θ_o − J_o⁺ c over every joint but `fixed`.
fn close_others(model: &SimModel, fixed: usize, mut q: Vec<f64>) -> Option<Vec<f64>> {
    let vars: Vec<usize> = (0..q.len()).filter(|&i| i != fixed).collect();
    for _ in 0..50 {
        let c = model.ev.residual(&q);
        if c.norm() <= 1e-13 {
            break;
        }
        let j = mechgen::analysis::columns(&model.ev.constraint_jacobian(&q), &vars);
        let step = j.min_norm_solve(c.as_slice(), 1e-12);
        for (k, &i) in vars.iter().enumerate() {
            q[i] -= step[k];
        }
    }
    (model.residual(&q) <= 1e-10).then_some(q)
}

/// Move the scanned joint from its value in `q` to `v` in small steps.
fn homotopy(model: &SimModel, axis: &Axis, v: f64, q: &[f64]) -> Option<Vec<f64>> {
    let start = q[axis.joint];
    let steps = (((v - start).abs() / 0.01).ceil() as usize).max(1);
    let mut cur = q.to_vec();
    for k in 1..=steps {
        let x = start + (v - start) * k as f64 / steps as f64;
        cur = solve_at(model, axis, x, &cur)?;
    }
    Some(cur)
}

const REFINED: f64 = 1e-7;

/// Bisection between `a` (with `qa` solved) and `b`, on `pred(point) == side_a`.
fn bisect(
    model: &SimModel,
    axis: &Axis,
    mut a: f64,
    mut qa: Vec<f64>,
    mut b: f64,
    side: impl Fn(&Point) -> Option<bool>,
) -> (f64, Vec<f64>) {
    let sa = side(&measure(model, a, Some(qa.clone())));
    for _ in 0..80 {
        if (b - a).abs() < REFINED {
            break;
        }
        let mid = 0.5 * (a + b);
        let qm = solve_at(model, axis, mid, &qa).or_else(|| homotopy(model, axis, mid, &qa));
        match qm {
            Some(qm) => {
                let s = side(&measure(model, mid, Some(qm.clone())));
                if s == sa {
                    a = mid;
                    qa = qm;
                } else {
                    b = mid;
                }
            }
            None => b = mid,
        }
    }
    (0.5 * (a + b), qa)
}

/// Golden-section minimum of σ_min(J̄_task) on [a, b] from the solution `q`.
fn minimise(model: &SimModel, axis: &Axis, mut a: f64, mut b: f64, q: &[f64]) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let f = |x: f64| {
        solve_at(model, axis, x, q)
            .map(|qq| measure(model, x, Some(qq)).jbar_sigma_min)
            .unwrap_or(f64::INFINITY)
    };
    for _ in 0..200 {
        if b - a < REFINED {
            break;
        }
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let x = 0.5 * (a + b);
    (x, f(x))
}

fn sign_change(a: f64, b: f64) -> bool {
    a.is_finite() && b.is_finite() && (a > 0.0) != (b > 0.0) && a != 0.0
}

/// A 1-D scan of `axis` from the configuration `base` (assembled).
pub fn scan_1d(model: &SimModel, axis: &Axis, base: &[f64]) -> (Vec<Point>, Vec<Found>) {
    let n = axis.n;
    let mut points: Vec<Option<Point>> = vec![None; n];
    let mut found = Vec::new();
    // Start at the grid value nearest to base.
    let b = base[axis.joint];
    let start = (0..n)
        .min_by(|&i, &j| {
            (axis.value(i) - b)
                .abs()
                .total_cmp(&(axis.value(j) - b).abs())
        })
        .unwrap_or(0);
    let q0 = homotopy(model, axis, axis.value(start), base);
    points[start] = Some(measure(model, axis.value(start), q0.clone()));
    for dir in [1isize, -1] {
        let mut prev = q0.clone();
        let mut i = start as isize;
        loop {
            let j = i + dir;
            if j < 0 || j >= n as isize {
                break;
            }
            let (iu, ju) = (i as usize, j as usize);
            let v = axis.value(ju);
            let q = prev.as_ref().and_then(|p| solve_at(model, axis, v, p));
            let pj = measure(model, v, q.clone());
            let pi = points[iu]
                .clone()
                .unwrap_or_else(|| measure(model, axis.value(iu), None));
            if let Some(qi) = &pi.q {
                events(model, axis, &pi, qi, &pj, &mut found);
            }
            points[ju] = Some(pj);
            prev = q;
            i = j;
        }
    }
    found.sort_by(|a, b| a.at.total_cmp(&b.at));
    // Merge actuator and end-effector at the same place into structural.
    let mut merged: Vec<Found> = Vec::new();
    for f in found {
        if let Some(last) = merged.last_mut() {
            if (last.at - f.at).abs() < 1e-4 && last.kind != f.kind {
                last.kind = Kind::Structural;
                last.how = format!("{}; {}", last.how, f.how);
                continue;
            }
            if (last.at - f.at).abs() < 1e-6 && last.kind == f.kind {
                continue;
            }
        }
        merged.push(f);
    }
    // The refined points join the samples (the margins at the singularities).
    let mut points: Vec<Point> = points.into_iter().flatten().collect();
    for f in &merged {
        points.push(measure(model, f.at, Some(f.q.clone())));
    }
    points.sort_by(|a, b| a.value.total_cmp(&b.value));
    (points, merged)
}

fn events(
    model: &SimModel,
    axis: &Axis,
    pi: &Point,
    qi: &[f64],
    pj: &Point,
    found: &mut Vec<Found>,
) {
    let (a, b) = (pi.value, pj.value);
    let mk = |kind, at: f64, how: String, q: &[f64]| {
        let p = measure(model, at, Some(q.to_vec()));
        Found {
            kind,
            at,
            other: None,
            how,
            jcp_sigma_min: p.jcp_sigma_min,
            jbar_sigma_min: p.jbar_sigma_min,
            q: q.to_vec(),
        }
    };
    if pj.q.is_none() {
        let (x, q) = bisect(model, axis, a, qi.to_vec(), b, |_| Some(true));
        // A fold has a singular J_cp; otherwise the continuation was lost
        // (reported on standard error, not as a singularity).
        let p = measure(model, x, Some(q.clone()));
        let fold = p.jcp_sigma_min.is_nan()
            || p.jcp_sigma_min < 1e-3
            || p.jcp_sigma_min < 1e-2 * pi.jcp_sigma_min;
        if fold {
            found.push(mk(
                Kind::Actuator,
                x,
                "the loop stops closing (fold: J_cp loses rank)".into(),
                &q,
            ));
        } else {
            eprintln!(
                "note: {} = {x:.7}: the closure continuation was lost (σ_min(J_cp) = {:.3e}, not a fold)",
                axis.name, p.jcp_sigma_min
            );
        }
        return;
    }
    if sign_change(pi.jcp_det, pj.jcp_det) {
        let (x, q) = bisect(model, axis, a, qi.to_vec(), b, |p| Some(p.jcp_det > 0.0));
        found.push(mk(Kind::Actuator, x, "det J_cp changes sign".into(), &q));
    }
    if sign_change(pi.jbar_det, pj.jbar_det) {
        let (x, q) = bisect(model, axis, a, qi.to_vec(), b, |p| Some(p.jbar_det > 0.0));
        // A sign change through infinity (J̄ blowing up at a J_cp rank drop) is
        // the actuator singularity already reported.
        let p = measure(model, x, Some(q.clone()));
        if p.jbar_sigma_min.is_finite() && p.jbar_sigma_min < 1e-3 {
            found.push(mk(
                Kind::EndEffector,
                x,
                "det J̄_task changes sign".into(),
                &q,
            ));
        }
    } else if pi.jbar_det.is_nan() && pi.jbar_sigma_min.is_finite() {
        // Non-square J̄_task: a small local minimum of σ_min inside [a, b].
        let (x, s) = minimise(model, axis, a.min(b), a.max(b), qi);
        if s < 1e-6 && (x - a).abs() > REFINED && (x - b).abs() > REFINED {
            if let Some(q) = solve_at(model, axis, x, qi) {
                found.push(mk(
                    Kind::EndEffector,
                    x,
                    "σ_min(J̄_task) reaches zero".into(),
                    &q,
                ));
            }
        }
    }
}

/// The margins figure of a 1-D scan.
pub fn plot_1d(
    path: &Path,
    name: &str,
    axis: &Axis,
    points: &[Point],
    found: &[Found],
) -> Result<(), String> {
    let pts = |f: &dyn Fn(&Point) -> f64| -> Vec<(f64, f64)> {
        points
            .iter()
            .filter(|p| p.q.is_some())
            .map(|p| (p.value, f(p)))
            .filter(|p| p.1.is_finite() && p.1 > 0.0)
            .collect()
    };
    let mut panels = vec![
        Panel {
            title: "actuator margin σ_min(J_cp)".into(),
            y_label: "σ_min(J_cp)".into(),
            log_y: true,
            series: vec![Series::new("σ_min(J_cp)", pts(&|p| p.jcp_sigma_min))],
        },
        Panel {
            title: "end-effector margin σ_min(J̄_task), manipulability".into(),
            y_label: "σ, √det(J̄J̄ᵀ)".into(),
            log_y: true,
            series: vec![
                Series::new("σ_min(J̄_task)", pts(&|p| p.jbar_sigma_min)),
                Series::new("manipulability", pts(&|p| p.manipulability)),
            ],
        },
    ];
    if points
        .iter()
        .any(|p| p.condition.is_finite() && (p.condition - 1.0).abs() > 1e-12)
    {
        panels.push(Panel {
            title: "condition number of J̄_task".into(),
            y_label: "κ(J̄_task)".into(),
            log_y: true,
            series: vec![Series::new("κ", pts(&|p| p.condition))],
        });
    }
    for f in found {
        for panel in panels.iter_mut() {
            let ys: Vec<f64> = panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .collect();
            let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if lo.is_finite() {
                panel.series.push(Series {
                    name: format!("{} at {} = {:.6}", f.kind.as_str(), axis.name, f.at),
                    points: vec![(f.at, lo), (f.at, hi)],
                    reference: true,
                });
            }
        }
    }
    if panels
        .iter()
        .all(|p| p.series.iter().all(|s| s.points.is_empty()))
    {
        return Err("no assembled sample to plot".into());
    }
    panels.retain(|p| p.series.iter().any(|s| !s.points.is_empty()));
    write_panels(
        path,
        &format!("{name}: singularity margins"),
        &format!("{} [rad, m]", axis.name),
        &panels,
    )
}

/// A 2-D scan: for each value of `a1`, a 1-D scan of `a2`.
pub fn scan_2d(model: &SimModel, a1: &Axis, a2: &Axis, base: &[f64]) -> Vec<Found> {
    let mut out = Vec::new();
    let mut row_base = Some(base.to_vec());
    for i in 0..a1.n {
        let v1 = a1.value(i);
        let Some(b) = row_base.as_ref().and_then(|b| homotopy(model, a1, v1, b)) else {
            continue;
        };
        let (_, found) = scan_1d(model, a2, &b);
        for mut f in found {
            f.other = Some(v1);
            out.push(f);
        }
        row_base = Some(b);
    }
    out
}

/// The singular points of a 2-D scan in the plane of the two joints. The
/// legend stands in a strip right of the plot area, so it covers no point.
pub fn plot_2d(
    path: &Path,
    name: &str,
    a1: &Axis,
    a2: &Axis,
    found: &[Found],
) -> Result<(), String> {
    use plotters::prelude::*;
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let root = SVGBackend::new(path, (960, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (plot_area, legend_area) = root.split_horizontally(780);
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(
            format!("{name}: singularities over ({}, {})", a1.name, a2.name),
            ("sans-serif", 20),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(a1.lo..a1.hi, a2.lo..a2.hi)
        .map_err(|x| e(&x))?;
    let ticks = super::plot::Ticks::new((a1.lo, a1.hi), (a2.lo, a2.hi), false);
    ticks
        .apply(&mut chart.configure_mesh())
        .x_desc(a1.name.as_str())
        .y_desc(a2.name.as_str())
        .draw()
        .map_err(|x| e(&x))?;
    let font = ("sans-serif", 14).into_font();
    for (k, kind) in [Kind::Actuator, Kind::EndEffector, Kind::Structural]
        .into_iter()
        .enumerate()
    {
        let colour = Palette99::pick(k).to_rgba();
        let pts: Vec<(f64, f64)> = found
            .iter()
            .filter(|f| f.kind == kind)
            .map(|f| (f.other.unwrap_or(0.0), f.at))
            .collect();
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))
            .map_err(|x| e(&x))?;
        let y = 60 + 24 * k as i32;
        legend_area
            .draw(&Circle::new((14, y), 4, colour.filled()))
            .map_err(|x| e(&x))?;
        legend_area
            .draw(&Text::new(
                format!("{} ({})", kind.as_str(), pts.len()),
                (26, y - 7),
                font.clone(),
            ))
            .map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}
