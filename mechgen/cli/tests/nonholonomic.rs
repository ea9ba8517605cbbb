//! Nonholonomic systems (paper Sec. 5): A Ã = 0, the Frobenius / Lie-bracket
//! test against hand-derived brackets and known classifications, the degrees
//! of Campion et al., ∂P/∂θ Ã against finite differences, tracking errors
//! from the CSV of `mechgen simulate`, `check` through the binary, and the
//! mobile front end under mutation (no panic, positioned errors).

#![allow(clippy::needless_range_loop)] // matrix entries read best by index

use mechgen::mobile::{accessibility, bracket, report};
use mechgen::mobile::{build, samples, values, MobileModel};
use mechgen::mobile::{parse_file, Parsed};
use mechgen::model::MobileRobot;
use std::path::{Path, PathBuf};

mod common;
use common::{mechgen, root};

fn file(rel: &str) -> PathBuf {
    root().join(rel)
}

fn robot(rel: &str) -> MobileRobot {
    let text = std::fs::read_to_string(file(rel)).expect("readable");
    match parse_file(rel, &text).unwrap_or_else(|d| panic!("{d}")) {
        Parsed::Mobile(r) => *r,
        Parsed::Mechanism(_) => panic!("{rel} is not a mobile robot"),
    }
}

/// Every robot of `mechanisms/mobile/`, relative to the repository root.
fn examples() -> Vec<String> {
    mechanisms::MOBILE_ROBOTS
        .iter()
        .map(|n| format!("mechanisms/mobile/{n}.yaml"))
        .collect()
}
const FIXTURES: [&str; 4] = [
    "mechgen/tests/mobile/integrable.yaml",
    "mechgen/tests/mobile/three_fixed_wheels.yaml",
    "mechgen/tests/mobile/two_fixed_non_collinear.yaml",
    "mechgen/tests/mobile/unicycle_rows.yaml",
];

fn matrix(model: &MobileModel, m: &[Vec<mechgen::ir::Id>], q: &[f64]) -> Vec<Vec<f64>> {
    let cols = m.first().map_or(0, Vec::len);
    let flat: Vec<_> = m.iter().flatten().copied().collect();
    let v = values(&model.graph, &flat, q);
    if cols == 0 {
        return vec![Vec::new(); m.len()];
    }
    v.chunks(cols).map(<[f64]>::to_vec).collect()
}

#[test]
fn a_times_annihilator_vanishes_over_sampled_configurations() {
    for rel in examples().iter().map(String::as_str).chain(FIXTURES) {
        let r = robot(rel);
        let model = build(&r).expect("builds");
        let n = r.dim();
        assert_eq!(model.pfaffian[0].len(), n, "{rel}");
        for q in samples(&r, 200, 3) {
            let a = matrix(&model, &model.pfaffian, &q);
            let at = matrix(&model, &model.annihilator, &q);
            for row in &a {
                for k in 0..model.n_inputs() {
                    let s: f64 = (0..n).map(|j| row[j] * at[j][k]).sum();
                    assert!(s.abs() < 1e-12, "{rel}: (A Ã) = {s:e} at {q:?}");
                }
            }
        }
    }
}

#[test]
fn the_annihilator_has_full_column_rank_and_the_right_size() {
    // n − rank A columns, independent: Ã is a basis, not just in the kernel
    let want = [
        ("unicycle", 2),
        ("differential_drive", 2),
        ("car_like", 2),
        ("mobile_manipulator", 4),
    ];
    assert_eq!(want.len(), examples().len(), "one row per robot");
    for rel in &examples() {
        let r = robot(rel);
        let (_, nu) = *want.iter().find(|w| w.0 == r.name).expect("a row for it");
        let model = build(&r).expect("builds");
        assert_eq!(model.n_inputs(), nu, "{rel}");
        let rep = report(&r, &model);
        assert_eq!(rep.n - rep.rank_a, nu, "{rel}");
        assert_eq!(rep.accessibility.distribution, nu, "{rel}: rank Ã");
    }
}

#[test]
fn frobenius_says_nonholonomic_for_the_wheeled_robots() {
    // (file, rank Δ + [Δ, Δ], accessibility rank, depth): the unicycle needs one
    // bracket, the car two (Murray, Li & Sastry 1994, Sec. 8.2 and 8.4)
    let want = [
        ("mechanisms/mobile/unicycle.yaml", 3, 3, 2),
        ("mechanisms/mobile/differential_drive.yaml", 3, 4, 3),
        ("mechanisms/mobile/car_like.yaml", 3, 4, 3),
        ("mechanisms/mobile/mobile_manipulator.yaml", 5, 5, 2),
        ("mechgen/tests/mobile/unicycle_rows.yaml", 3, 3, 2),
    ];
    for (rel, with_brackets, acc, depth) in want {
        let r = robot(rel);
        let model = build(&r).expect("builds");
        let a = accessibility(&model, &samples(&r, 10, 5));
        assert!(!a.holonomic(), "{rel}: {a:?}");
        assert_eq!(
            (a.with_brackets, a.accessibility, a.depth),
            (with_brackets, acc, depth),
            "{rel}: {a:?}"
        );
        assert_eq!(a.hidden_holonomic(), 0, "{rel}");
    }
}

#[test]
fn frobenius_says_holonomic_for_integrable_constraints() {
    // d(x + y cos φ) = 0 written as a Pfaffian row: involutive, rank 2 in R³
    for (rel, rank) in [
        ("mechgen/tests/mobile/integrable.yaml", 2),
        ("mechgen/tests/mobile/two_fixed_non_collinear.yaml", 1),
        ("mechgen/tests/mobile/three_fixed_wheels.yaml", 0),
    ] {
        let r = robot(rel);
        let model = build(&r).expect("builds");
        let a = accessibility(&model, &samples(&r, 10, 5));
        assert!(a.holonomic(), "{rel}: {a:?}");
        assert_eq!((a.distribution, a.accessibility), (rank, rank), "{rel}");
        assert_eq!(a.hidden_holonomic(), 3 - rank, "{rel}");
    }
}

#[test]
fn the_unicycle_bracket_is_the_hand_derived_one() {
    // g1 = (cos φ, sin φ, 0), g2 = (0, 0, 1): [g1, g2] = −∂g1/∂φ = (sin φ, −cos φ, 0)
    let r = robot("mechanisms/mobile/unicycle.yaml");
    let model = build(&r).expect("builds");
    let mut g = model.graph.clone();
    let col = |k: usize| -> Vec<_> { model.annihilator.iter().map(|row| row[k]).collect() };
    let b = bracket(&mut g, &col(0), &col(1));
    for q in samples(&r, 20, 9) {
        let v = values(&g, &b, &q);
        let want = [q[2].sin(), -q[2].cos(), 0.0];
        for i in 0..3 {
            assert!((v[i] - want[i]).abs() < 1e-14, "{v:?} vs {want:?}");
        }
    }
}

#[test]
fn degrees_of_mobility_and_steerability() {
    // Campion et al. 1996: the unicycle and the differential drive are type
    // (2, 0), the car (1, 1); three fixed wheels with non-concurrent axles
    // leave no mobility; two fixed wheels on non-collinear axles still turn
    // about the point where their axles meet (δm = 1)
    let want = [
        ("mechanisms/mobile/unicycle.yaml", Some(2), Some(0)),
        (
            "mechanisms/mobile/differential_drive.yaml",
            Some(2),
            Some(0),
        ),
        ("mechanisms/mobile/car_like.yaml", Some(1), Some(1)),
        (
            "mechgen/tests/mobile/three_fixed_wheels.yaml",
            Some(0),
            Some(0),
        ),
        (
            "mechgen/tests/mobile/two_fixed_non_collinear.yaml",
            Some(1),
            Some(0),
        ),
        ("mechgen/tests/mobile/integrable.yaml", None, None),
    ];
    for (rel, m, s) in want {
        let r = robot(rel);
        let rep = report(&r, &build(&r).expect("builds"));
        assert_eq!((rep.mobility, rep.steerability), (m, s), "{rel}");
    }
}

#[test]
fn jacobians_through_the_annihilator_match_finite_differences() {
    // D u = d/dt P(θ(t)) along θ̇ = Ã u, by central differences of P along Ã u
    for rel in &examples() {
        let r = robot(rel);
        let model = build(&r).expect("builds");
        let nu = model.n_inputs();
        for (s, q) in samples(&r, 30, 13).into_iter().enumerate() {
            let u: Vec<f64> = (0..nu)
                .map(|k| ((s * 7 + k * 3) % 5) as f64 * 0.3 - 0.6)
                .collect();
            let at = matrix(&model, &model.annihilator, &q);
            let qdot: Vec<f64> = (0..q.len())
                .map(|i| (0..nu).map(|k| at[i][k] * u[k]).sum())
                .collect();
            let h = 1e-6;
            let moved = |sgn: f64| -> Vec<f64> {
                q.iter().zip(&qdot).map(|(a, b)| a + sgn * h * b).collect()
            };
            for (outputs, jac) in [
                (model.point.to_vec(), &model.point_jacobian),
                (model.task_pose.to_vec(), &model.task_jacobian),
            ] {
                let (plus, minus) = (
                    values(&model.graph, &outputs, &moved(1.0)),
                    values(&model.graph, &outputs, &moved(-1.0)),
                );
                let d = matrix(&model, jac, &q);
                for i in 0..outputs.len() {
                    let fd = (plus[i] - minus[i]) / (2.0 * h);
                    let du: f64 = (0..nu).map(|k| d[i][k] * u[k]).sum();
                    assert!((fd - du).abs() < 1e-7, "{rel}: row {i}: {fd} vs {du}");
                }
            }
        }
    }
}

#[test]
fn wheel_speeds_roll_without_slipping() {
    // the differential drive: ψ̇_left = (v − b ω)/r, ψ̇_right = (v + b ω)/r
    let r = robot("mechanisms/mobile/differential_drive.yaml");
    let model = build(&r).expect("builds");
    let (b, rad) = (0.15, 0.05);
    for q in samples(&r, 10, 17) {
        let w = matrix(&model, &model.wheel_speeds, &q);
        for (u, name) in [([1.0, 0.0], "v"), ([0.0, 1.0], "omega")] {
            let want = [(u[0] - b * u[1]) / rad, (u[0] + b * u[1]) / rad];
            for i in 0..2 {
                let got = w[i][0] * u[0] + w[i][1] * u[1];
                assert!(
                    (got - want[i]).abs() < 1e-12,
                    "{name}: wheel {i}: {got} vs {}",
                    want[i]
                );
            }
        }
    }
}

#[test]
fn check_reports_the_analysis_and_no_mobility() {
    let (ok, out, err) = mechgen(&[
        "check",
        "mechanisms/mobile/car_like.yaml",
        "mechgen/tests/mobile/three_fixed_wheels.yaml",
        "mechanisms/four_bar.yaml",
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("car_like (mobile"), "{out}");
    assert!(
        out.contains("mobility δm = 1, steerability δs = 1"),
        "{out}"
    );
    assert!(out.contains("Frobenius nonholonomic"), "{out}");
    assert!(out.contains("accessibility rank 4 of n = 4"), "{out}");
    assert!(out.contains("mobility δm = 0"), "{out}");
    assert!(out.contains("no mobility"), "{out}");
    assert!(
        out.contains("four_bar (planar) ok"),
        "holonomic files still checked: {out}"
    );
    let (ok, out, err) = mechgen(&[
        "check",
        "--json",
        "mechgen/tests/mobile/three_fixed_wheels.yaml",
        "mechgen/tests/mobile/integrable.yaml",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v[0]["degree_of_mobility"].as_f64(), Some(0.0), "{v}");
    assert_eq!(v[1]["holonomic"], true, "{v}");
    assert_eq!(v[1]["accessibility_rank"].as_f64(), Some(2.0), "{v}");
}

#[test]
fn check_shows_positioned_errors_for_bad_wheels() {
    let (ok, _, err) = mechgen(&["check", "mechgen/tests/errors/wheel_radius_zero.yaml"]);
    assert!(!ok);
    assert!(err.contains("wheel_radius_zero.yaml:8:71"), "{err}");
    assert!(err.contains("help:"), "{err}");
}

/// The CSV of `mechgen simulate` as (header, rows).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("CSV written");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn tracking_errors_decay_at_the_gain_on_a_circle_and_a_figure_eight() {
    // the law gives ė = −K e: ln|e_i| falls with slope −k exactly (RK4 with
    // the law at every stage); checked from the CSV, by least squares over
    // the transient, and the error stays below 1e-9 afterwards
    let dir = std::env::temp_dir().join(format!("mechgen-h13-track-{}", std::process::id()));
    for (file, reference, gain) in [
        ("differential_drive", "circle(1,0.3)", "1.5"),
        ("differential_drive", "eight(1.5,0.25)", "1"),
        ("car_like", "circle(3,0.2)", "1"),
        ("car_like", "eight(4,0.15)", "2"),
    ] {
        let out = dir.join(format!("{file}-{}", &reference[..5]));
        let (ok, stdout, err) = mechgen(&[
            "simulate",
            &format!("mechanisms/mobile/{file}.yaml"),
            "--reference",
            reference,
            "--gain",
            gain,
            "--duration",
            "25",
            "--dt",
            "0.01",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(ok, "{file} {reference}: {err}");
        let k: f64 = gain.parse().unwrap();
        let (header, rows) = read_csv(&out.join(format!("{file}.csv")));
        let col = |name: &str| {
            header
                .iter()
                .position(|h| h == name)
                .unwrap_or_else(|| panic!("{name}"))
        };
        let (t, res) = (col("t"), col("residual"));
        for e in [col("e_px"), col("e_py")] {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r[t] <= 8.0 / k)
                .map(|r| (r[t], r[e].abs().ln()))
                .collect();
            let n = pts.len() as f64;
            let (mt, my) = (
                pts.iter().map(|p| p.0).sum::<f64>() / n,
                pts.iter().map(|p| p.1).sum::<f64>() / n,
            );
            let slope = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum::<f64>()
                / pts.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
            assert!(
                (-slope - k).abs() < 1e-3 * k,
                "{file} {reference} {}: rate {} vs gain {k}\n{stdout}",
                header[e],
                -slope
            );
            let late = rows
                .iter()
                .filter(|r| r[t] >= 20.0 / k)
                .map(|r| r[e].abs())
                .fold(0.0, f64::max);
            assert!(late < 1e-7, "{file} {reference}: |e| = {late:e} late");
        }
        let worst = rows.iter().map(|r| r[res]).fold(0.0, f64::max);
        assert!(worst < 1e-12, "{file}: max |A θ̇| = {worst:e}");
        for svg in ["drawing", "error", "joints"] {
            let p = out.join(format!("{file}_{svg}.svg"));
            let text = std::fs::read_to_string(&p).expect("figure written");
            assert!(
                text.starts_with("<svg") && text.contains("polyline"),
                "{}",
                p.display()
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_mobile_front_end_never_panics_and_always_positions_its_errors() {
    // truncations and character substitutions of every example
    let subs = [
        ("0.05", "-1"),
        ("fixed", "fixd"),
        ("[", "{"),
        (":", " "),
        ("r", "0"),
    ];
    for rel in examples().iter().map(String::as_str).chain(FIXTURES) {
        let text = std::fs::read_to_string(file(rel)).unwrap();
        let mut variants: Vec<String> = (0..text.len())
            .step_by(7)
            .filter(|&i| text.is_char_boundary(i))
            .map(|i| text[..i].to_string())
            .collect();
        for (a, b) in subs {
            for (i, _) in text.match_indices(a) {
                variants.push(format!("{}{b}{}", &text[..i], &text[i + a.len()..]));
            }
        }
        for v in variants {
            if let Err(d) = parse_file("fuzz.yaml", &v) {
                let s = d.to_string();
                assert!(s.contains("fuzz.yaml:"), "no position:\n{s}\n--- for\n{v}");
            }
        }
    }
}
