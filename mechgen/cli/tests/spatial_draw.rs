//! Drawings of spatial mechanisms: the points drawn are the interpreter's
//! chain ends (an independent walk of the chain elements), and `mechgen draw`
//! writes an SVG for the Panda, the 6-UPS and an imported tree (Baxter), checked
//! by parsing it: one circle per joint per view, one polyline per chain per view,
//! the view titles.

use mechgen::model::Element;
use mechgen_cli::sim::spatial_draw::spatial_points;
use mechgen_cli::sim::SimModel;
mod common;

use common::scratch;
use mechgen_test_support::yaml_path;
use std::path::{Path, PathBuf};

/// Runs the binary, which must succeed; its standard output.
fn mechgen(args: &[&str]) -> String {
    let (ok, out, err) = common::mechgen(args);
    assert!(ok, "{err}");
    out
}

/// The imported Baxter tree (two arms sharing the torso), written to a scratch file.
fn baxter_tree(name: &str) -> PathBuf {
    let path = scratch(name).join("baxter.yaml");
    common::import_baxter_tree(&path);
    path
}

#[test]
fn the_drawn_chain_ends_are_the_interpreters_poses() {
    for path in [
        yaml_path("panda"),
        yaml_path("stewart_gough_6ups"),
        baxter_tree("tree_points"),
    ] {
        let model = SimModel::load(&path).unwrap();
        // home and a moved configuration (the passive joints as they are: any θ has chain ends)
        let mut moved = model.home.clone();
        for (i, v) in moved.iter_mut().enumerate() {
            *v += 0.1 * (i as f64 + 1.0).sin();
        }
        for q in [&model.home, &moved] {
            let numbers = model.ev.at(q);
            let pts = spatial_points(&model, q);
            assert_eq!(pts.len(), model.m.chains.len());
            for (c, chain) in pts.iter().enumerate() {
                let end = chain.last().unwrap();
                for (k, x) in end.iter().enumerate() {
                    assert!(
                        (x - numbers.poses[c][k]).abs() < 1e-12,
                        "{}: chain {c}",
                        path.display()
                    );
                }
            }
        }
    }
}

/// Joints drawn per view: every joint element of every chain.
fn joint_count(path: &Path) -> usize {
    let model = SimModel::load(path).unwrap();
    model
        .m
        .chains
        .iter()
        .map(|c| {
            c.elements
                .iter()
                .filter(|e| matches!(e, Element::Joint(_)))
                .count()
        })
        .sum()
}

fn check_svg(svg: &Path, joints: usize, chains: usize, titles: &[&str]) {
    let text = std::fs::read_to_string(svg).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("the SVG is XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let count = |tag: &str| {
        doc.descendants()
            .filter(|n| n.tag_name().name() == tag)
            .count()
    };
    let views = titles.len();
    assert_eq!(
        count("circle"),
        joints * views,
        "{}: one circle per joint per view",
        svg.display()
    );
    // the chains, plus the grid lines and axes of each view
    assert!(count("polyline") >= chains * views, "{}", svg.display());
    let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
    for t in titles {
        assert!(
            texts.iter().any(|x| x.contains(t)),
            "{}: no `{t}`",
            svg.display()
        );
    }
    // every coordinate is a number
    for n in doc
        .descendants()
        .filter(|n| n.tag_name().name() == "circle")
    {
        for a in ["cx", "cy"] {
            assert!(n.attribute(a).unwrap().parse::<f64>().unwrap().is_finite());
        }
    }
}

#[test]
fn draw_writes_three_views_of_the_panda() {
    let dir = scratch("draw_panda");
    let svg = dir.join("panda.svg");
    let file = yaml_path("panda");
    mechgen(&[
        "draw",
        file.to_str().unwrap(),
        "--set",
        "q2=0.3",
        "-o",
        svg.to_str().unwrap(),
    ]);
    check_svg(
        &svg,
        joint_count(&file),
        1,
        &["top (x, y)", "front (x, z)", "side (y, z)"],
    );
}

#[test]
fn draw_writes_an_isometric_view_of_the_6ups() {
    let dir = scratch("draw_6ups");
    let svg = dir.join("ups.svg");
    let file = yaml_path("stewart_gough_6ups");
    mechgen(&[
        "draw",
        file.to_str().unwrap(),
        "--view",
        "iso",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(joint_count(&file), 36);
    check_svg(&svg, 36, 6, &["isometric"]);
}

#[test]
fn draw_writes_the_imported_tree() {
    let file = baxter_tree("tree_draw");
    let svg = file.with_extension("svg");
    mechgen(&["draw", file.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    assert_eq!(joint_count(&file), 14);
    check_svg(&svg, 14, 3, &["top (x, y)", "front (x, z)", "side (y, z)"]);
}

/// A spherical mechanism (every joint at the centre) is drawn on its sphere
///: the five joints where their axes pierce the unit
/// sphere, apart in every view, not one dot at the centre.
#[test]
fn a_spherical_five_bar_is_drawn_on_its_sphere() {
    let file = common::root().join("mechgen/cli/tests/fixtures/spherical_5r.yaml");
    let model = SimModel::load(&file).unwrap();
    // Every joint is at the centre: as points, the drawing would be one dot.
    for chain in spatial_points(&model, &model.home) {
        assert!(chain.iter().flatten().all(|v| v.abs() < 1e-12), "{chain:?}");
    }
    let svg = scratch("draw_spherical").join("s5r.svg");
    mechgen(&["draw", file.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    let views = ["top (x, y)", "front (x, z)", "side (y, z)"];
    check_svg(&svg, 5, 2, &views);
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let circles: Vec<(f64, f64)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .map(|n| {
            let at = |a| n.attribute(a).unwrap().parse::<f64>().unwrap();
            (at("cx"), at("cy"))
        })
        .collect();
    // One view after the other, five joints each (a view is 460 px wide).
    for (v, joints) in circles.chunks(5).enumerate() {
        assert!(
            joints.iter().all(|c| (c.0 / 460.0).floor() as usize == v),
            "{joints:?}"
        );
        let apart = |a: &(f64, f64), b: &(f64, f64)| (a.0 - b.0).hypot(a.1 - b.1) > 3.0;
        let distinct = joints
            .iter()
            .enumerate()
            .filter(|(i, a)| joints[..*i].iter().all(|b| apart(a, b)))
            .count();
        // The side view sees the two symmetric halves on top of each other.
        assert!(distinct >= 3, "{}: {joints:?}", views[v]);
        let spread = joints
            .iter()
            .flat_map(|a| joints.iter().map(move |b| (a.0 - b.0).hypot(a.1 - b.1)))
            .fold(0.0, f64::max);
        assert!(spread > 60.0, "{}: {joints:?}", views[v]);
    }
}
