//! The commands `simulate`, `singularities` and `draw` end to end: their CSV
//! and SVG files parsed (series present, axis labels, finite values).

use std::path::{Path, PathBuf};
use std::process::Command;

use mechgen_test_support::yaml_path as mechanism;

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mechgen-sim-outputs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn mechgen(args: &[&str]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_mechgen"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into(),
        String::from_utf8_lossy(&o.stderr).into(),
    )
}

/// (header, rows) of a CSV; every value must parse as a finite number
/// (except sigma columns that are NaN by definition without passive joints).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap_or_else(|_| panic!("{v}")))
                .collect()
        })
        .collect();
    for r in &rows {
        assert_eq!(r.len(), header.len());
        for (v, h) in r.iter().zip(&header) {
            assert!(v.is_finite() || h == "jcp_sigma_min", "{h} = {v}");
        }
    }
    (header, rows)
}

/// The polylines of an SVG: every point finite; returns their count.
fn polylines(svg: &str) -> usize {
    let mut n = 0;
    for part in svg.split("<polyline").skip(1) {
        let pts = part
            .split("points=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        for xy in pts.split_whitespace() {
            for v in xy.split(',') {
                assert!(v.parse::<f64>().unwrap().is_finite());
            }
        }
        n += 1;
    }
    n
}

fn check_svg(path: &Path, labels: &[&str]) -> String {
    let svg = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        svg.starts_with("<svg") || svg.contains("<svg"),
        "{}",
        path.display()
    );
    for l in labels {
        assert!(svg.contains(l), "{}: no `{l}`", path.display());
    }
    assert!(polylines(&svg) >= 1, "{}: no series", path.display());
    svg
}

#[test]
fn simulate_four_bar_writes_csv_and_figures() {
    let dir = out_dir("four_bar");
    let (ok, stdout, stderr) = mechgen(&[
        "simulate",
        mechanism("four_bar").to_str().unwrap(),
        "--reference",
        "phi=sine(0.24,0.6,0.5)",
        "--gain",
        "50",
        "--duration",
        "1",
        "--dt",
        "0.002",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    assert!(stdout.contains("fitted decay rate"), "{stdout}");
    let (header, rows) = read_csv(&dir.join("four_bar.csv"));
    for h in [
        "t",
        "phi_d",
        "phi",
        "e_phi",
        "q_theta1",
        "q_theta4",
        "u_theta1",
        "residual",
        "sigma_min",
        "damping",
        "saturated",
    ] {
        assert!(header.iter().any(|x| x == h), "no column {h}");
    }
    assert_eq!(rows.len(), 501);
    let res = header.iter().position(|h| h == "residual").unwrap();
    assert!(rows.iter().all(|r| r[res] < 1e-10));
    check_svg(
        &dir.join("four_bar_posture.svg"),
        &["t [s]", "phi [rad]", "phi_d (reference)", "phi (actual)"],
    );
    check_svg(
        &dir.join("four_bar_error.svg"),
        &["t [s]", "|e_phi|", "log scale"],
    );
    check_svg(
        &dir.join("four_bar_joints.svg"),
        &["theta1", "theta4", "u = dθ_a/dt"],
    );
    check_svg(
        &dir.join("four_bar_residual.svg"),
        &["closure residual", "‖c(θ)‖₂"],
    );
    check_svg(
        &dir.join("four_bar_drawing.svg"),
        &["x [m]", "y [m]", "task-frame path", "t = 0.00 s"],
    );
}

#[test]
fn simulate_3rpr_circle_and_csv_reference() {
    let dir = out_dir("rpr");
    // A CSV reference of time-stamped postures (a slow line in x).
    let csv = dir.join("ref.csv");
    std::fs::write(&csv, "t,x,y,phi\n0,0,0,0\n0.5,0.05,0,0.02\n1,0.1,0,0.0\n").unwrap();
    let (ok, stdout, stderr) = mechgen(&[
        "simulate",
        mechanism("planar_gough_stewart").to_str().unwrap(),
        "--reference",
        &format!("csv:{}", csv.display()),
        "--gain",
        "50,50,1",
        "--duration",
        "1",
        "--dt",
        "0.005",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    let (header, rows) = read_csv(&dir.join("planar_gough_stewart.csv"));
    let xd = header.iter().position(|h| h == "x_d").unwrap();
    let last = rows.last().unwrap();
    assert!((last[xd] - 0.1).abs() < 1e-12);
    check_svg(
        &dir.join("planar_gough_stewart_posture.svg"),
        &["x [m]", "y [m]", "phi [rad]"],
    );
    check_svg(
        &dir.join("planar_gough_stewart_drawing.svg"),
        &["task-frame path"],
    );
}

#[test]
fn singularities_command_finds_the_toggles() {
    let dir = out_dir("scan");
    let plot = dir.join("fb.svg");
    let (ok, stdout, stderr) = mechgen(&[
        "singularities",
        mechanism("four_bar").to_str().unwrap(),
        "--scan",
        "theta1=0.5:2.5:41",
        "-o",
        plot.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    let found: Vec<f64> = stdout
        .lines()
        .filter(|l| l.contains("actuator singularity at theta1 = "))
        .map(|l| {
            l.split("theta1 = ")
                .nth(1)
                .unwrap()
                .split_whitespace()
                .next()
                .unwrap()
                .parse()
                .unwrap()
        })
        .collect();
    assert_eq!(found.len(), 2, "{stdout}");
    assert!(
        (found[0] - 0.722734).abs() < 1e-6 && (found[1] - 2.278381).abs() < 1e-6,
        "{found:?}"
    );
    check_svg(
        &plot,
        &[
            "σ_min(J_cp)",
            "theta1 [rad, m]",
            "actuator at theta1 = 0.722734",
        ],
    );
}

#[test]
fn two_joint_scan_runs() {
    let dir = out_dir("scan2");
    let (ok, stdout, stderr) = mechgen(&[
        "singularities",
        mechanism("planar_gough_stewart").to_str().unwrap(),
        "--scan",
        "d2=1.6:2.2:4",
        "--scan",
        "d5=1.0:3.0:21",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    // A folder: the plot is NAME_singularities.svg in it.
    let plot = dir.join("planar_gough_stewart_singularities.svg");
    assert!(
        stdout.contains(&format!("wrote {}", plot.display())),
        "{stdout}"
    );
    assert!(std::fs::read_to_string(&plot).unwrap().contains("d5"));
}

/// Without `--out` / `-o` the scan prints its findings and writes nothing
///: the current folder stays as it was.
#[test]
fn singularities_without_out_writes_nothing() {
    let dir = out_dir("scan-no-out");
    std::fs::write(dir.join("keep.txt"), "here before").unwrap();
    let listing = |d: &Path| -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        v.sort();
        v
    };
    let before = listing(&dir);
    for (file, scans) in [
        ("four_bar", &["--scan", "theta1=0.5:2.5:21"][..]),
        (
            "planar_gough_stewart",
            &["--scan", "d2=1.6:2.2:3", "--scan", "d5=1.0:3.0:5"][..],
        ),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_mechgen"))
            .arg("singularities")
            .arg(mechanism(file))
            .args(scans)
            .current_dir(&dir)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&o.stdout);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{scans:?}: {stdout}\n{stderr}");
        assert!(stdout.contains("scanned"), "{stdout}");
        assert!(
            stdout.contains("no plot written: add --out DIR or -o FILE.svg"),
            "{stdout}"
        );
        assert!(!stdout.contains("wrote"), "{stdout}");
    }
    assert_eq!(listing(&dir), before);
}

#[test]
fn draw_command() {
    let dir = out_dir("draw");
    let out = dir.join("fb.svg");
    let (ok, stdout, stderr) = mechgen(&[
        "draw",
        mechanism("four_bar").to_str().unwrap(),
        "--set",
        "theta1=1.2",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    check_svg(&out, &["theta1=1.2", "x [m]"]);
    // a spatial mechanism: three orthographic views (tests/spatial_draw.rs checks them)
    let (ok, stdout, stderr) = mechgen(&[
        "draw",
        mechanism("stewart_gough_6ups").to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    check_svg(&out, &["top (x, y)", "front (x, z)", "side (y, z)"]);
}

/// The column `name` of a CSV's rows.
fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let c = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("{name}"));
    rows.iter().map(|r| r[c]).collect()
}

/// Every reference is relative to home: a step of φ and a
/// circle of (x, y) in one run of the two arms, whose home is (x, y) ≈ (0, 1.5).
#[test]
fn step_and_circle_are_relative_to_home() {
    let dir = out_dir("relative");
    let (ok, stdout, stderr) = mechgen(&[
        "simulate",
        mechanism("coop_arms_contacts").to_str().unwrap(),
        "--reference",
        "circle(0.1,0.5); phi=step(0, 0.01, 0.5)",
        "--gain",
        "50,50,50",
        "--duration",
        "1",
        "--dt",
        "0.005",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    let (header, rows) = read_csv(&dir.join("coop_arms_contacts.csv"));
    let col = |n: &str| column(&header, &rows, n);
    let (x, y, phi) = (col("x"), col("y"), col("phi"));
    let (xd, yd, phid) = (col("x_d"), col("y_d"), col("phi_d"));
    // Row 0 is home.
    assert!((y[0] - 1.5).abs() < 1e-6, "home y {}", y[0]);
    assert!((xd[0] - (x[0] + 0.1)).abs() < 1e-12, "{} {}", xd[0], x[0]);
    assert!((yd[0] - y[0]).abs() < 1e-12, "{} {}", yd[0], y[0]);
    assert!((phid[0] - phi[0]).abs() < 1e-12, "{} {}", phid[0], phi[0]);
    let last = rows.len() - 1;
    assert!((phid[last] - (phi[0] + 0.01)).abs() < 1e-12);
    assert!(
        (phi[last] - (phi[0] + 0.01)).abs() < 1e-6,
        "{} vs home {}",
        phi[last],
        phi[0]
    );
}

/// The summary counts the saturated steps and names the joints:
/// a step of φ asking 50 × 0.3 rad/s of a crank limited to
/// 0.5 rad/s saturates; the same run without a limit does not.
#[test]
fn the_summary_reports_saturation() {
    let dir = out_dir("saturation");
    let run = |extra: &[&str]| -> String {
        let (ok, stdout, stderr) = mechgen(
            &[
                &[
                    "simulate",
                    mechanism("four_bar").to_str().unwrap(),
                    "--reference",
                    "phi=const(0.3)",
                    "--duration",
                    "0.5",
                    "--dt",
                    "0.005",
                    "--out",
                    dir.to_str().unwrap(),
                ][..],
                extra,
            ]
            .concat(),
        );
        assert!(ok, "{stdout}\n{stderr}");
        stdout
    };
    let count = |out: &str| -> (usize, usize) {
        let s = out
            .split("saturated steps ")
            .nth(1)
            .unwrap_or_else(|| panic!("{out}"));
        let mut w = s.split_whitespace();
        let n = w.next().unwrap().parse().unwrap();
        assert_eq!(w.next(), Some("of"));
        (n, w.next().unwrap().trim_end_matches(';').parse().unwrap())
    };
    let free = run(&[]);
    assert_eq!(count(&free), (0, 101), "{free}");
    let limited = run(&["--max-rate", "0.5"]);
    let (n, of) = count(&limited);
    assert_eq!(of, 101);
    assert!(n > 50, "{limited}");
    assert!(
        limited.contains("rates scaled to --max-rate at"),
        "{limited}"
    );
    assert!(limited.contains("joints theta1"), "{limited}");
    let peak: f64 = limited
        .split("peak requested/allowed ")
        .nth(1)
        .and_then(|s| s.split(',').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{limited}"));
    assert!(peak > 5.0, "{limited}");
}
