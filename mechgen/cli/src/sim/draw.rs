//! Drawings of planar mechanisms (plotters, SVG): the chains as polylines
//! through their joints, the joints as circles, the task frame, and for a run
//! the mechanism at a few instants with the path of the task frame.

use super::model::SimModel;
use super::run::Run;
use super::spatial_draw::{draw_spatial, View};
use plotters::prelude::*;
use std::path::Path;

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Draw the mechanism at the configurations `qs` (lighter for earlier ones),
/// with an optional task-frame path, into `path`.
pub fn draw(
    model: &SimModel,
    qs: &[(String, Vec<f64>)],
    path_pts: &[(f64, f64)],
    out: &Path,
    title: &str,
) -> Result<(), String> {
    if !model.planar() {
        return Err(format!(
            "{}: drawings are for planar mechanisms",
            model.m.name
        ));
    }
    let shapes: Vec<Vec<Vec<[f64; 2]>>> =
        qs.iter().map(|(_, q)| model.structure_points(q)).collect();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in shapes
        .iter()
        .flatten()
        .flatten()
        .map(|p| (p[0], p[1]))
        .chain(path_pts.iter().copied())
    {
        x0 = x0.min(p.0);
        x1 = x1.max(p.0);
        y0 = y0.min(p.1);
        y1 = y1.max(p.1);
    }
    if !x0.is_finite() {
        return Err("nothing to draw".into());
    }
    let pad = 0.1 * (x1 - x0).max(y1 - y0).max(0.1);
    let (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);
    // Equal aspect: 800 px plot width, height by the data.
    let w = 800u32;
    let h = ((w as f64) * (y1 - y0) / (x1 - x0)).clamp(250.0, 1200.0) as u32;
    let root = SVGBackend::new(out, (w + 90, h + 110)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let ticks = super::plot::Ticks::new((x0, x1), (y0, y1), false);
    ticks
        .apply(&mut chart.configure_mesh())
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()
        .map_err(err)?;
    if !path_pts.is_empty() {
        let style = ShapeStyle::from(&RGBColor(200, 30, 30)).stroke_width(1);
        chart
            .draw_series(LineSeries::new(path_pts.to_vec(), style))
            .map_err(err)?
            .label("task-frame path")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    // The ground: the first joints of the chains.
    if let Some(chains) = shapes.first() {
        let mut ground: Vec<(f64, f64)> = chains
            .iter()
            .filter_map(|c| c.first())
            .map(|p| (p[0], p[1]))
            .collect();
        // Around their centroid, closed when there are more than two.
        let n = ground.len().max(1) as f64;
        let (cx, cy) = (
            ground.iter().map(|p| p.0).sum::<f64>() / n,
            ground.iter().map(|p| p.1).sum::<f64>() / n,
        );
        ground.sort_by(|a, b| {
            (a.1 - cy)
                .atan2(a.0 - cx)
                .total_cmp(&(b.1 - cy).atan2(b.0 - cx))
        });
        ground.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12);
        if ground.len() > 2 {
            ground.push(ground[0]);
        }
        if ground.len() > 1 {
            let gs = ShapeStyle::from(&RGBColor(120, 120, 120)).stroke_width(5);
            chart
                .draw_series(LineSeries::new(ground.clone(), gs))
                .map_err(err)?;
        }
        chart
            .draw_series(
                ground
                    .iter()
                    .map(|&p| TriangleMarker::new(p, 8, RGBColor(90, 90, 90).filled())),
            )
            .map_err(err)?;
    }
    let n = shapes.len();
    for (k, (chains, (label, _))) in shapes.iter().zip(qs).enumerate() {
        let base = Palette99::pick(k);
        let colour = if n > 1 {
            base.to_rgba()
        } else {
            RGBColor(30, 30, 30).to_rgba()
        };
        let style = ShapeStyle::from(&colour).stroke_width(3);
        for (c, pts) in chains.iter().enumerate() {
            let line: Vec<(f64, f64)> = pts.iter().map(|p| (p[0], p[1])).collect();
            let series = chart
                .draw_series(LineSeries::new(line.clone(), style))
                .map_err(err)?;
            if c == 0 {
                series
                    .label(label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
            chart
                .draw_series(
                    line.iter()
                        .map(|&p| Circle::new(p, 4, ShapeStyle::from(&colour).stroke_width(1))),
                )
                .map_err(err)?;
        }
        // The task frame origin.
        let pose = model.pose(&qs[k].1);
        chart
            .draw_series(std::iter::once(Cross::new(
                (pose[0], pose[1]),
                6,
                ShapeStyle::from(&BLACK).stroke_width(2),
            )))
            .map_err(err)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The mechanism at `instants` evenly spread over the run, and the task path
/// (spatial mechanisms: in three orthographic views).
pub fn draw_run(model: &SimModel, run: &Run, out: &Path, instants: usize) -> Result<(), String> {
    let n = run.samples.len();
    if n == 0 {
        return Err("empty run".into());
    }
    let picks: Vec<usize> = (0..instants.max(1))
        .map(|i| {
            if instants <= 1 {
                0
            } else {
                i * (n - 1) / (instants - 1)
            }
        })
        .collect();
    let qs: Vec<(String, Vec<f64>)> = picks
        .iter()
        .map(|&i| {
            (
                format!("t = {:.2} s", run.samples[i].t),
                run.samples[i].q.clone(),
            )
        })
        .collect();
    let title = format!("{}: mechanism and task-frame path", run.name);
    if !model.planar() {
        let path: Vec<[f64; 3]> = run
            .samples
            .iter()
            .map(|s| {
                let p = model.pose(&s.q);
                [p[0], p[1], p[2]]
            })
            .collect();
        return draw_spatial(model, &qs, &path, out, &title, View::Three);
    }
    let path: Vec<(f64, f64)> = run
        .samples
        .iter()
        .map(|s| {
            let p = model.pose(&s.q);
            (p[0], p[1])
        })
        .collect();
    draw(model, &qs, &path, out, &title)
}
