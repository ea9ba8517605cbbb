//! SVG figures of a run (plotters, SVG back end): posture against reference,
//! error (log scale available), joints, closure residual; a stacked-panel
//! helper the scan and the paper figures share.

use super::run::Run;
use plotters::prelude::*;
use std::path::Path;

/// One line of a panel.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    /// Draw as the reference (black, thicker).
    pub reference: bool,
}

impl Series {
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
            reference: false,
        }
    }
}

/// One chart of a figure.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub y_label: String,
    pub log_y: bool,
    pub series: Vec<Series>,
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// At most `max` points, evenly picked (first and last kept).
fn thin(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    if points.len() <= max {
        return points.to_vec();
    }
    let step = points.len() as f64 / max as f64;
    let mut v: Vec<(f64, f64)> = (0..max)
        .map(|i| points[(i as f64 * step) as usize])
        .collect();
    v.push(points[points.len() - 1]);
    v
}

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { (1e-16, 1.0) } else { (-1.0, 1.0) };
    }
    if log {
        (lo / 2.0, hi * 2.0)
    } else {
        let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
        (lo - pad, hi + pad)
    }
}

/// The corner of a panel whose legend box covers the fewest data points
/// (upper right on a tie): the box is taken as a quarter of the width and
/// 18 px per entry of the panel's 250 px plot height (log y: in log space).
fn free_corner(panel: &Panel, x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    let fy = |v: f64| {
        if panel.log_y {
            v.max(1e-300).log10()
        } else {
            v
        }
    };
    let (y0, y1) = (fy(y.0), fy(y.1));
    let w = 0.25 * (x.1 - x.0);
    let h = ((18 * panel.series.len() + 10) as f64 / 250.0).min(1.0) * (y1 - y0);
    let covered = |left: bool, top: bool| {
        let xs = if left { (x.0, x.0 + w) } else { (x.1 - w, x.1) };
        let ys = if top { (y1 - h, y1) } else { (y0, y0 + h) };
        panel
            .series
            .iter()
            .flat_map(|s| &s.points)
            .filter(|p| {
                let py = fy(p.1);
                p.0 >= xs.0 && p.0 <= xs.1 && py >= ys.0 && py <= ys.1
            })
            .count()
    };
    [
        (false, true, SeriesLabelPosition::UpperRight),
        (true, true, SeriesLabelPosition::UpperLeft),
        (false, false, SeriesLabelPosition::LowerRight),
        (true, false, SeriesLabelPosition::LowerLeft),
    ]
    .into_iter()
    .min_by_key(|(l, t, _)| covered(*l, *t))
    .map(|(_, _, p)| p)
    .unwrap_or(SeriesLabelPosition::UpperRight)
}

/// Panels stacked vertically in one SVG, sharing the x label.
pub fn write_panels(
    path: &Path,
    title: &str,
    x_label: &str,
    panels: &[Panel],
) -> Result<(), String> {
    let height = 60 + 300 * panels.len() as u32;
    let root = SVGBackend::new(path, (900, height)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let (x0, x1) = range(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
            false,
        );
        let (y0, y1) = range(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1)),
            panel.log_y,
        );
        let ticks = Ticks::new((x0, x1), (y0, y1), panel.log_y);
        let mut b = ChartBuilder::on(area);
        b.caption(&panel.title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(80);
        macro_rules! draw {
            ($chart:expr) => {{
                let mut chart = $chart;
                ticks
                    .apply(&mut chart.configure_mesh())
                    .x_desc(x_label)
                    .y_desc(panel.y_label.as_str())
                    .draw()
                    .map_err(err)?;
                let mut colour = 0;
                for s in &panel.series {
                    let pts: Vec<(f64, f64)> = thin(&s.points, 1500)
                        .into_iter()
                        .filter(|p| p.1.is_finite() && (!panel.log_y || p.1 > 0.0))
                        .collect();
                    let style = if s.reference {
                        ShapeStyle::from(&BLACK).stroke_width(2)
                    } else {
                        colour += 1;
                        ShapeStyle::from(&Palette99::pick(colour - 1)).stroke_width(2)
                    };
                    chart
                        .draw_series(LineSeries::new(pts, style))
                        .map_err(err)?
                        .label(s.name.as_str())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                }
                chart
                    .configure_series_labels()
                    .position(free_corner(panel, (x0, x1), (y0, y1)))
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .draw()
                    .map_err(err)?;
            }};
        }
        if panel.log_y {
            draw!(b
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(err)?);
        } else {
            draw!(b.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?);
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// At most this many labelled ticks per axis (which [`TickFormat`] relies on).
pub const TICKS: usize = 10;

/// The tick labels of one axis, chosen from its range so that every label
/// shows enough digits to differ from its neighbours:
/// plain decimals with as many places as the tick step needs; exponents
/// for magnitudes ≥ 1e4 or < 1e-3; an offset (`6.5562+2e-9`) when the span
/// is too small beside the values for ten significant digits; log axes with
/// up to three significant digits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TickFormat {
    /// `v` with this many decimals.
    Fixed(usize),
    /// `v` in exponent form with this many decimals of the mantissa.
    Exponent(usize),
    /// `offset` then `v − offset` in exponent form (this many decimals).
    Offset(f64, usize),
    /// A log axis.
    Log,
}

impl TickFormat {
    /// The format of an axis over `lo..hi` with at most [`TICKS`] ticks.
    pub fn new(lo: f64, hi: f64, log: bool) -> TickFormat {
        let span = hi - lo;
        if log || !(span > 0.0 && span.is_finite()) {
            return TickFormat::Log;
        }
        // plotters' step is 1, 2 or 5 times a power of ten, with at most
        // TICKS ticks inside the range: at least span / (TICKS + 1). Every
        // tick is a multiple of the decade `quantum` of the smallest such step.
        let raw = span / (TICKS + 1) as f64;
        let decade = raw.log10().floor() as i32;
        let quantum = if raw / 10f64.powi(decade) > 5.0 {
            decade + 1
        } else {
            decade
        };
        let magnitude = lo.abs().max(hi.abs()).log10().floor() as i32;
        let digits = (magnitude - quantum).max(0) as usize;
        if digits > 9 {
            let scale = 10f64.powi(span.log10().ceil() as i32);
            let offset = (lo / scale).floor() * scale;
            let delta = (span.log10().ceil() as i32 - quantum).max(0) as usize;
            return TickFormat::Offset(offset, delta);
        }
        if !(-3..4).contains(&magnitude) {
            return TickFormat::Exponent(digits);
        }
        TickFormat::Fixed((-quantum).max(0) as usize)
    }

    /// The label of the tick at `v`.
    pub fn format(&self, v: f64) -> String {
        let zero_free = |s: String| {
            // `-0`, `-0.00` are 0.
            if s.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                s.trim_start_matches('-').to_string()
            } else {
                s
            }
        };
        match *self {
            TickFormat::Fixed(d) => zero_free(format!("{v:.d$}")),
            TickFormat::Exponent(d) => format!("{v:.d$e}"),
            TickFormat::Offset(offset, d) => {
                format!("{}{:+.d$e}", TickFormat::Log.format(offset), v - offset)
            }
            TickFormat::Log => {
                let s = format!("{v:.2e}");
                match s.split_once('e') {
                    Some((m, e)) if m.contains('.') => {
                        format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
                    }
                    _ => s,
                }
            }
        }
    }
}

/// A tick label formatter, as the mesh takes it.
type Label = Box<dyn Fn(&f64) -> String>;

/// The tick labels of a chart's two axes; [`Ticks::apply`] sets them on its mesh.
pub struct Ticks {
    x: Label,
    y: Label,
}

impl Ticks {
    /// The labels of a chart over `x` and `y` (`log_y`: a log y axis).
    pub fn new(x: (f64, f64), y: (f64, f64), log_y: bool) -> Ticks {
        let (fx, fy) = (
            TickFormat::new(x.0, x.1, false),
            TickFormat::new(y.0, y.1, log_y),
        );
        Ticks {
            x: Box::new(move |v| fx.format(*v)),
            y: Box::new(move |v| fy.format(*v)),
        }
    }

    /// At most [`TICKS`] labels per axis, formatted by [`TickFormat`].
    pub fn apply<'a, 'b, 'c, X, Y, DB>(
        &'b self,
        mesh: &'a mut plotters::chart::MeshStyle<'c, 'b, X, Y, DB>,
    ) -> &'a mut plotters::chart::MeshStyle<'c, 'b, X, Y, DB>
    where
        X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
        Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
        DB: DrawingBackend,
    {
        mesh.x_labels(TICKS)
            .y_labels(TICKS)
            .x_label_formatter(&*self.x)
            .y_label_formatter(&*self.y)
    }
}

fn unit(name: &str) -> &'static str {
    match name {
        "phi" | "rx" | "ry" | "rz" => "rad",
        _ => "m",
    }
}

/// The figures of a run into `dir` as `{prefix}_*.svg`; returns the files written.
pub fn run_figures(
    run: &Run,
    dir: &Path,
    prefix: &str,
    log_error: bool,
) -> Result<Vec<String>, String> {
    let mut files = Vec::new();
    let t = |f: &dyn Fn(&super::run::Sample) -> f64| -> Vec<(f64, f64)> {
        run.samples.iter().map(|s| (s.t, f(s))).collect()
    };
    // Posture vs reference, one panel per task component.
    let panels: Vec<Panel> = run
        .task_names
        .iter()
        .enumerate()
        .map(|(i, c)| Panel {
            title: format!("{c}: reference and actual"),
            y_label: format!("{c} [{}]", unit(c)),
            log_y: false,
            series: vec![
                Series {
                    name: format!("{c}_d (reference)"),
                    points: t(&|s| s.desired[i]),
                    reference: true,
                },
                Series::new(format!("{c} (actual)"), t(&|s| s.actual[i])),
            ],
        })
        .collect();
    let f = format!("{prefix}_posture.svg");
    write_panels(
        &dir.join(&f),
        &format!("{}: task posture", run.name),
        "t [s]",
        &panels,
    )?;
    files.push(f);
    // Error.
    let series: Vec<Series> = run
        .task_names
        .iter()
        .enumerate()
        .map(|(i, c)| {
            Series::new(
                format!("{}e_{c}", if log_error { "|" } else { "" })
                    + if log_error { "|" } else { "" },
                t(&|s| {
                    if log_error {
                        s.error[i].abs()
                    } else {
                        s.error[i]
                    }
                }),
            )
        })
        .collect();
    let f = format!("{prefix}_error.svg");
    write_panels(
        &dir.join(&f),
        &format!("{}: tracking error", run.name),
        "t [s]",
        &[Panel {
            title: if log_error {
                "|e| (log scale)".into()
            } else {
                "e".into()
            },
            y_label: "error [m, rad]".into(),
            log_y: log_error,
            series,
        }],
    )?;
    files.push(f);
    // Joints.
    let series: Vec<Series> = run
        .joint_names
        .iter()
        .enumerate()
        .map(|(i, j)| Series::new(j.clone(), t(&|s| s.q[i])))
        .collect();
    let rates: Vec<Series> = run
        .active_names
        .iter()
        .enumerate()
        .map(|(i, j)| Series::new(format!("d{j}/dt"), t(&|s| s.u[i])))
        .collect();
    let f = format!("{prefix}_joints.svg");
    write_panels(
        &dir.join(&f),
        &format!("{}: joints", run.name),
        "t [s]",
        &[
            Panel {
                title: "joint values θ".into(),
                y_label: "θ [rad, m]".into(),
                log_y: false,
                series,
            },
            Panel {
                title: "active rates u = dθ_a/dt".into(),
                y_label: "u [rad/s, m/s]".into(),
                log_y: false,
                series: rates,
            },
        ],
    )?;
    files.push(f);
    // Closure residual.
    let f = format!("{prefix}_residual.svg");
    write_panels(
        &dir.join(&f),
        &format!("{}: closure residual", run.name),
        "t [s]",
        &[Panel {
            title: format!("‖c(θ)‖ ({:?})", run.method),
            y_label: "‖c(θ)‖₂".into(),
            log_y: true,
            series: vec![Series::new(
                "closure residual",
                t(&|s| s.residual.max(1e-17)),
            )],
        }],
    )?;
    files.push(f);
    Ok(files)
}
