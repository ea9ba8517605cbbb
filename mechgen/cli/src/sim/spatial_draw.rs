//! Drawings of spatial mechanisms (plotters, SVG), in orthographic
//! projection: three views (top x–y, front x–z, side y–z) or one isometric
//! view. Each chain is a polyline from the base frame through its joints
//! (circles) to its end frame, the base frame is a triangle, the task-frame
//! origin a cross, and for a run the mechanism at a few instants with the path
//! of the task frame, as in the planar drawings.

use super::model::SimModel;
use mechgen::model::{Element, Expr, JointKind, Rotation};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use plotters::prelude::*;
use std::path::Path;

/// How a spatial mechanism is projected.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum View {
    /// Top (x, y), front (x, z) and side (y, z), side by side.
    #[default]
    Three,
    /// One isometric view, looking at the origin from (1, 1, 1).
    Iso,
}

/// One panel: its title and the orthographic projection onto its plane.
struct Panel {
    title: &'static str,
    axes: (&'static str, &'static str),
    project: fn(&[f64; 3]) -> (f64, f64),
}

fn panels(view: View) -> Vec<Panel> {
    match view {
        View::Three => vec![
            Panel {
                title: "top (x, y)",
                axes: ("x [m]", "y [m]"),
                project: |p| (p[0], p[1]),
            },
            Panel {
                title: "front (x, z)",
                axes: ("x [m]", "z [m]"),
                project: |p| (p[0], p[2]),
            },
            Panel {
                title: "side (y, z)",
                axes: ("y [m]", "z [m]"),
                project: |p| (p[1], p[2]),
            },
        ],
        View::Iso => vec![Panel {
            title: "isometric",
            axes: ("(y - x)/sqrt 2 [m]", "(2z - x - y)/sqrt 6 [m]"),
            project: |p| {
                (
                    (p[1] - p[0]) / 2f64.sqrt(),
                    (2.0 * p[2] - p[0] - p[1]) / 6f64.sqrt(),
                )
            },
        }],
    }
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn vec3(v: &[Expr; 3], params: &[f64]) -> Vector3<f64> {
    Vector3::new(v[0].eval(params), v[1].eval(params), v[2].eval(params))
}

/// A chain element's rotation (mechanism-format.md: rpy is Rz(y) Ry(p) Rx(r)).
fn rotation(rot: &Rotation, params: &[f64]) -> Matrix3<f64> {
    match rot {
        Rotation::Planar(a) => {
            *Rotation3::from_axis_angle(&Vector3::z_axis(), a.eval(params)).matrix()
        }
        Rotation::Rpy(rpy) => {
            let v = vec3(rpy, params);
            *Rotation3::from_euler_angles(v[0], v[1], v[2]).matrix()
        }
        Rotation::AxisAngle { axis, angle } => *Rotation3::from_axis_angle(
            &Unit::new_normalize(vec3(axis, params)),
            angle.eval(params),
        )
        .matrix(),
        Rotation::ZAlong(d) => Rotation3::rotation_between(&Vector3::z(), &vec3(d, params))
            .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
            .into_inner(),
    }
}

/// One chain at θ: the base-frame origin, every joint's position and the
/// end-frame origin; the joints' axes and the end frame's orientation, in
/// the base frame.
struct ChainPose {
    points: Vec<[f64; 3]>,
    axes: Vec<(JointKind, Vector3<f64>)>,
    end_rotation: Matrix3<f64>,
}

fn chain_poses(model: &SimModel, q: &[f64]) -> Vec<ChainPose> {
    let params = &model.ev.params;
    model
        .m
        .chains
        .iter()
        .map(|ch| {
            let (mut r, mut p) = (Matrix3::identity(), Vector3::zeros());
            let mut points = vec![[0.0; 3]];
            let mut axes = Vec::new();
            for e in &ch.elements {
                match e {
                    Element::Translate(t) => p += r * vec3(t, params),
                    Element::Rotate(rot) => r *= rotation(rot, params),
                    Element::Joint(_) | Element::Coupled(_) => {
                        let Some((kind, axis, v)) = model.m.moving(e, q) else {
                            continue;
                        };
                        let axis = Vector3::from(axis);
                        points.push([p[0], p[1], p[2]]);
                        axes.push((kind, (r * axis).normalize()));
                        match kind {
                            JointKind::Revolute => {
                                r *= Rotation3::from_axis_angle(&Unit::new_normalize(axis), v)
                                    .matrix()
                            }
                            JointKind::Prismatic => p += r * axis * v,
                        }
                    }
                }
            }
            points.push([p[0], p[1], p[2]]);
            ChainPose {
                points,
                axes,
                end_rotation: r,
            }
        })
        .collect()
}

/// Per chain: the base-frame origin, every joint's position and the end-frame origin, at θ.
pub fn spatial_points(model: &SimModel, q: &[f64]) -> Vec<Vec<[f64; 3]>> {
    chain_poses(model, q)
        .into_iter()
        .map(|c| c.points)
        .collect()
}

/// The centre and radius of the sphere of a spherical mechanism: every joint
/// revolute and at one point (the centre). Drawn as points, such a mechanism
/// is one dot; it is drawn on this sphere instead. The radius is the largest
/// distance of a base or end frame from the centre, 1 when they are at it.
fn sphere_of(chains: &[ChainPose]) -> Option<([f64; 3], f64)> {
    let joints = || chains.iter().flat_map(|c| &c.points[1..c.points.len() - 1]);
    let centre = *joints().next()?;
    let dist = |p: &[f64; 3]| {
        ((p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2) + (p[2] - centre[2]).powi(2))
            .sqrt()
    };
    let scale = centre.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let revolute = chains
        .iter()
        .flat_map(|c| &c.axes)
        .all(|(k, _)| *k == JointKind::Revolute);
    if !revolute || joints().count() < 3 || joints().any(|p| dist(p) > 1e-9 * scale) {
        return None;
    }
    let ends = chains
        .iter()
        .flat_map(|c| [&c.points[0], &c.points[c.points.len() - 1]]);
    let radius = ends.map(dist).fold(0.0, f64::max);
    Some((centre, if radius > 1e-9 * scale { radius } else { 1.0 }))
}

/// The great-circle arc from `a` to `b` on the sphere (`centre`, `radius`),
/// both directions of unit length, as points.
fn arc(centre: [f64; 3], radius: f64, a: Vector3<f64>, b: Vector3<f64>) -> Vec<[f64; 3]> {
    let angle = a.angle(&b);
    let steps = ((angle / 0.05).ceil() as usize).max(1);
    (0..=steps)
        .map(|i| {
            let t = i as f64 / steps as f64;
            let d = if angle < 1e-12 {
                a
            } else {
                (a * ((1.0 - t) * angle).sin() + b * (t * angle).sin()) / angle.sin()
            };
            [
                centre[0] + radius * d[0],
                centre[1] + radius * d[1],
                centre[2] + radius * d[2],
            ]
        })
        .collect()
}

/// What is drawn of one chain: its polyline and its joints.
struct Drawn {
    line: Vec<[f64; 3]>,
    joints: Vec<[f64; 3]>,
}

/// The chains as drawn: through the joints' positions; for a spherical
/// mechanism (`sphere`) through the points where the joints' axes pierce the
/// sphere, by great-circle arcs (the links), to the end frame's z axis.
fn drawn(chains: &[ChainPose], sphere: Option<([f64; 3], f64)>) -> Vec<Drawn> {
    chains
        .iter()
        .map(|c| match sphere {
            None => Drawn {
                line: c.points.clone(),
                joints: c.points[1..c.points.len() - 1].to_vec(),
            },
            Some((centre, radius)) => {
                let mut dirs: Vec<Vector3<f64>> = c.axes.iter().map(|(_, a)| *a).collect();
                let joints = arc_points(centre, radius, &dirs);
                dirs.push(c.end_rotation * Vector3::z());
                let line = dirs
                    .windows(2)
                    .flat_map(|w| arc(centre, radius, w[0], w[1]))
                    .collect();
                Drawn { line, joints }
            }
        })
        .collect()
}

/// The points `centre + radius · d` of the directions `dirs`.
fn arc_points(centre: [f64; 3], radius: f64, dirs: &[Vector3<f64>]) -> Vec<[f64; 3]> {
    dirs.iter()
        .map(|d| {
            [
                centre[0] + radius * d[0],
                centre[1] + radius * d[1],
                centre[2] + radius * d[2],
            ]
        })
        .collect()
}

/// Draw the mechanism at the configurations `qs` (coloured by instant when
/// several), with the task-frame path `path`, into `out`.
pub fn draw_spatial(
    model: &SimModel,
    qs: &[(String, Vec<f64>)],
    path: &[[f64; 3]],
    out: &Path,
    title: &str,
    view: View,
) -> Result<(), String> {
    let poses: Vec<Vec<ChainPose>> = qs.iter().map(|(_, q)| chain_poses(model, q)).collect();
    let sphere = poses.first().and_then(|c| sphere_of(c));
    let shapes: Vec<Vec<Drawn>> = poses.iter().map(|c| drawn(c, sphere)).collect();
    // The sphere's outline: its great circles in the three coordinate planes.
    let outline: Vec<Vec<[f64; 3]>> = sphere
        .map(|(c, r)| {
            let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
            [(x, y), (y, z), (z, x)]
                .iter()
                .map(|&(a, b)| {
                    [a, b, -a, -b, a]
                        .windows(2)
                        .flat_map(|w| arc(c, r, w[0], w[1]))
                        .collect()
                })
                .collect()
        })
        .unwrap_or_default();
    let frames: Vec<[f64; 3]> = qs
        .iter()
        .map(|(_, q)| {
            let p = model.pose(q);
            [p[0], p[1], p[2]]
        })
        .collect();
    let all: Vec<[f64; 3]> = shapes
        .iter()
        .flatten()
        .flat_map(|d| &d.line)
        .chain(outline.iter().flatten())
        .chain(path)
        .copied()
        .collect();
    if all.is_empty() || all.iter().flatten().any(|v| !v.is_finite()) {
        return Err("nothing finite to draw".into());
    }
    let panels = panels(view);
    let side = 460u32;
    let root = SVGBackend::new(out, (side * panels.len() as u32, side + 40)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(err)?;
    let areas = root.split_evenly((1, panels.len()));
    for (panel, area) in panels.iter().zip(&areas) {
        let flat: Vec<(f64, f64)> = all.iter().map(panel.project).collect();
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (x, y) in &flat {
            (x0, x1, y0, y1) = (x0.min(*x), x1.max(*x), y0.min(*y), y1.max(*y));
        }
        // equal aspect: the same span on both axes, around the middle
        let span = 1.2 * (x1 - x0).max(y1 - y0).max(0.1);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let mut chart = ChartBuilder::on(area)
            .caption(panel.title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(
                cx - span / 2.0..cx + span / 2.0,
                cy - span / 2.0..cy + span / 2.0,
            )
            .map_err(err)?;
        let (xs, ys) = (
            (cx - span / 2.0, cx + span / 2.0),
            (cy - span / 2.0, cy + span / 2.0),
        );
        let ticks = super::plot::Ticks::new(xs, ys, false);
        ticks
            .apply(&mut chart.configure_mesh())
            .x_desc(panel.axes.0)
            .y_desc(panel.axes.1)
            .draw()
            .map_err(err)?;
        if !path.is_empty() {
            let style = ShapeStyle::from(&RGBColor(200, 30, 30)).stroke_width(1);
            chart
                .draw_series(LineSeries::new(path.iter().map(panel.project), style))
                .map_err(err)?;
        }
        let grey = ShapeStyle::from(&RGBColor(180, 180, 180)).stroke_width(1);
        for circle in &outline {
            chart
                .draw_series(LineSeries::new(circle.iter().map(panel.project), grey))
                .map_err(err)?;
        }
        if let Some((c, _)) = sphere {
            // The joints' axes, from the centre.
            for d in shapes.iter().flatten() {
                for j in &d.joints {
                    chart
                        .draw_series(LineSeries::new([c, *j].iter().map(panel.project), grey))
                        .map_err(err)?;
                }
            }
        }
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (panel.project)(&[0.0; 3]),
                8,
                RGBColor(90, 90, 90).filled(),
            )))
            .map_err(err)?;
        let n = shapes.len();
        for (k, chains) in shapes.iter().enumerate() {
            let colour = if n > 1 {
                Palette99::pick(k).to_rgba()
            } else {
                RGBColor(30, 30, 30).to_rgba()
            };
            let style = ShapeStyle::from(&colour).stroke_width(2);
            for d in chains {
                chart
                    .draw_series(LineSeries::new(d.line.iter().map(panel.project), style))
                    .map_err(err)?;
                chart
                    .draw_series(d.joints.iter().map(|p| {
                        Circle::new(
                            (panel.project)(p),
                            3,
                            ShapeStyle::from(&colour).stroke_width(1),
                        )
                    }))
                    .map_err(err)?;
            }
            chart
                .draw_series(std::iter::once(Cross::new(
                    (panel.project)(&frames[k]),
                    6,
                    ShapeStyle::from(&BLACK).stroke_width(2),
                )))
                .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}
