//! Tick labels are distinct strings on every axis of every figure:
//! the figures `mechgen paper` writes (its runs shortened, the same
//! plotting code) and panels over tiny, huge and offset ranges. The labels
//! are read back from the SVG text.

use mechgen_cli::sim::mobile::{
    paper_cases as mobile_cases, simulate_mobile, write_mobile_outputs, MobileSim,
};
use mechgen_cli::sim::paper::{cases, four_bar_scan, run_case};
use mechgen_cli::sim::plot::{write_panels, Panel, Series};
use std::collections::BTreeMap;
use std::path::Path;

mod common;

/// Whether `s` reads as a tick label (a number, maybe with an offset: `6.5562+2e-9`).
fn is_tick(s: &str) -> bool {
    !s.is_empty()
        && s.chars().any(|c| c.is_ascii_digit())
        && s.chars().all(|c| c.is_ascii_digit() || ".e+-".contains(c))
}

/// The tick labels of an SVG by axis: the y axes' labels (anchored at their
/// end) share their x, the x axes' labels (centred) share their y; stacked
/// panels are told apart by the captions written between their ticks.
fn axes(svg: &Path) -> BTreeMap<String, Vec<String>> {
    let text = std::fs::read_to_string(svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let mut axes: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut panel = 0;
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let label = t.text().unwrap_or("").trim().to_string();
        if !is_tick(&label) || t.attribute("transform").is_some() {
            panel += 1;
            continue;
        }
        let key = match t.attribute("text-anchor") {
            Some("end") => format!("{panel}: y axis at x = {}", t.attribute("x").unwrap()),
            _ => format!("{panel}: x axis at y = {}", t.attribute("y").unwrap()),
        };
        axes.entry(key).or_default().push(label);
    }
    axes
}

/// Every axis of `svg` with two or more ticks has distinct labels; returns
/// how many such axes there were.
fn distinct_ticks(svg: &Path) -> usize {
    let axes = axes(svg);
    let mut checked = 0;
    for (axis, labels) in &axes {
        if labels.len() < 2 {
            continue;
        }
        let mut sorted = labels.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(
            sorted.len(),
            labels.len(),
            "{}: {axis}: repeated tick labels {labels:?}",
            svg.display()
        );
        checked += 1;
    }
    checked
}

#[test]
fn every_paper_figure_has_distinct_tick_labels() {
    let out = common::scratch("plot-ticks-paper");
    let mechanisms = common::root().join("mechanisms");
    let mut figures = Vec::new();
    for mut case in cases() {
        case.duration = case.duration.min(1.0);
        let o = run_case(&case, &mechanisms, &out).unwrap();
        figures.extend(o.files.into_iter().filter(|f| f.ends_with(".svg")));
    }
    four_bar_scan(&mechanisms, &out).unwrap();
    figures.push("four_bar_singularities.svg".into());
    for mut c in mobile_cases() {
        c.case.duration = c.case.duration.min(2.0);
        let path = mechanisms.join("mobile").join(format!("{}.yaml", c.file));
        let sim = MobileSim::load(&path).unwrap().unwrap();
        let run = simulate_mobile(&sim, &c.case);
        let files = write_mobile_outputs(&sim, &run, &out, c.key).unwrap();
        figures.extend(files.into_iter().filter(|f| f.ends_with(".svg")));
    }
    assert!(figures.len() >= 30, "{figures:?}");
    for f in &figures {
        let axes = distinct_ticks(&out.join(f));
        assert!(axes >= 1, "{f}: {axes} labelled axes");
    }
}

/// Panels over ranges where four decimals are not enough (the φ error of a
/// tiny range labelled "0.1" everywhere before), far from zero, huge and tiny.
#[test]
fn tiny_and_huge_ranges_have_distinct_tick_labels() {
    let out = common::scratch("plot-ticks-ranges");
    for (k, (lo, span)) in [
        (0.1, 1e-6),
        (6.5562, 1e-12),
        (-3.0, 2e-3),
        (1e5, 3.0),
        (0.0, 1e-9),
        (-2e7, 4e7),
        (1.0, 0.6),
    ]
    .into_iter()
    .enumerate()
    {
        let points: Vec<(f64, f64)> = (0..=100)
            .map(|i| {
                let s = i as f64 / 100.0;
                (lo + span * s, lo + span * (1.0 - s) * s * 4.0)
            })
            .collect();
        let svg = out.join(format!("range{k}.svg"));
        let panel = |log_y| Panel {
            title: format!("{lo} + {span}"),
            y_label: "v".into(),
            log_y,
            series: vec![Series::new("v", points.clone())],
        };
        write_panels(&svg, "ticks", "x", &[panel(false)]).unwrap();
        assert_eq!(distinct_ticks(&svg), 2, "{lo} + {span}: {:?}", axes(&svg));
        let labels = axes(&svg).into_values().flatten().collect::<Vec<_>>();
        assert!(labels.iter().all(|l| l.len() <= 16), "{labels:?}");
        if lo > 0.0 {
            write_panels(&svg, "ticks", "x", &[panel(true)]).unwrap();
            assert!(
                distinct_ticks(&svg) >= 1,
                "log {lo} + {span}: {:?}",
                axes(&svg)
            );
        }
    }
}
