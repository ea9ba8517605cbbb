//! `mechgen check` and `mechgen eval` on the paper's mechanisms: the numbers
//! they report (r, n_e, class, home, margins) and the JSON contract of
//! eval-json.md, through the real binary.

use mechgen_cli::cli::check::analyse;
use serde_json::Value;

mod common;
use common::mechgen;

fn load(name: &str) -> mechgen::model::Mechanism {
    mechgen::load_mechanism(&mechgen_test_support::yaml_path(name))
        .unwrap_or_else(|d| panic!("{d}"))
}

#[test]
fn counts_agree_with_the_paper() {
    // (name, n, n_a, n_p, r, n_e, n_t, assumption 3)
    let expected = [
        ("four_bar", 4, 1, 3, 3, 1, 1, true),
        ("planar_gough_stewart", 9, 3, 6, 6, 3, 3, true),
        ("coop_arms_rigid", 6, 6, 0, 3, 3, 3, false),
        ("coop_arms_contacts", 8, 6, 2, 3, 5, 3, false),
        ("stewart_gough_6ups", 36, 6, 30, 30, 6, 6, true),
        ("panda", 7, 7, 0, 0, 7, 6, true),
        ("five_bar", 4, 2, 2, 2, 2, 2, true),
        // theta2 coupled to theta1: not in θ, no freedom of its own
        ("geared_five_bar", 3, 1, 2, 2, 1, 1, true),
        ("slider_crank", 3, 1, 2, 2, 1, 1, true),
        ("six_bar_watt", 5, 1, 4, 4, 1, 1, true),
        ("delta", 15, 3, 12, 12, 3, 3, true),
        // imported robots: counts after dependent rows are
        // dropped and idle motions locked
        ("cassie_leg", 10, 5, 5, 5, 5, 6, true),
        ("robotiq_2f85", 5, 1, 4, 4, 1, 1, true),
        ("five_bar_gepetto", 5, 2, 3, 3, 2, 2, true),
        ("delta_gepetto", 11, 2, 9, 9, 2, 2, true),
        ("cassie_gepetto", 17, 5, 12, 12, 5, 6, true),
        ("four_bar_onshape", 3, 1, 2, 2, 1, 1, true),
    ];
    let mut names: Vec<&str> = expected.iter().map(|e| e.0).collect();
    names.sort_unstable();
    assert_eq!(names, mechanisms::MECHANISMS, "one row per mechanism");
    for (name, n, na, np, r, ne, nt, a3) in expected {
        let rep = analyse(&load(name)).expect("valid");
        let m = rep.mobility;
        assert_eq!(
            (m.n, m.n_active, m.n_passive, m.r, m.n_e, m.n_t),
            (n, na, np, r, ne, nt),
            "{name}"
        );
        assert_eq!(m.assumption3(), a3, "{name}");
        // The spatial Gruebler-Kutzbach count is wrong where rows are
        // dependent (a planar loop in space: the imported robots), which is
        // why r comes from the generic rank (docs/method.md).
        if rep.rows.generic_rank == rep.rows.written {
            assert_eq!(m.gruebler, ne, "{name}: Gruebler-Kutzbach");
        }
        assert_eq!(rep.instantaneous_mobility, ne, "{name}: n - rank J_c");
        assert!(rep.assembly.residual_after < 1e-12, "{name} assembles");
    }
    // The redundancy of the general case (paper-mechanisms.md): G square for
    // the rigid grasp, two degrees left with point contacts.
    assert_eq!(
        analyse(&load("coop_arms_rigid"))
            .unwrap()
            .mobility
            .redundancy,
        0
    );
    assert_eq!(
        analyse(&load("coop_arms_contacts"))
            .unwrap()
            .mobility
            .redundancy,
        2
    );
}

#[test]
fn four_bar_home_is_the_closed_form() {
    let rep = analyse(&load("four_bar")).unwrap();
    let q = &rep.assembly.q;
    // Sec. 3.2.1 at θ1 = 1.5 (see generated-tests/tests/four_bar_closed_form.rs).
    let closed = [1.8141419408849886, 5.056159829956427, 4.742017889071439];
    for k in 0..3 {
        assert!((q[1 + k] - closed[k]).abs() < 1e-10);
    }
    // paper-mechanisms.md's digits, which are off by up to 7e-5.
    for (k, v) in [1.81408, 5.05617, 4.74197].into_iter().enumerate() {
        assert!((q[1 + k] - v).abs() < 1e-4);
    }
    let mg = &rep.home.margins;
    assert!(mg.jcp_sigma_min.unwrap() > 0.1);
    assert_eq!(mg.jbar_singular_values.len(), 1);
    assert!((mg.condition - 1.0).abs() < 1e-12);
}

#[test]
fn check_prints_every_report_and_json() {
    let files: Vec<String> = [
        "four_bar",
        "planar_gough_stewart",
        "coop_arms_rigid",
        "coop_arms_contacts",
    ]
    .iter()
    .map(|n| format!("mechanisms/{n}.yaml"))
    .collect();
    let mut args = vec!["check"];
    args.extend(files.iter().map(String::as_str));
    let (ok, out, err) = mechgen(&args);
    assert!(ok, "{err}");
    for f in &files {
        assert!(out.contains(&format!("{f}: ")), "report for {f}");
    }
    assert_eq!(out.matches("  margins ").count(), 4);
    args.push("--json");
    let (ok, out, _) = mechgen(&args);
    assert!(ok);
    let v: Value = serde_json::from_str(&out).expect("valid JSON");
    let reports = v.as_array().unwrap();
    assert_eq!(reports.len(), 4);
    assert_eq!(reports[1]["r"], 6.0);
    assert_eq!(reports[1]["n_e"], 3.0);
    assert_eq!(reports[3]["class"], "redundant, over-actuated");
}

#[test]
fn check_json_carries_the_lint_warnings_with_their_positions() {
    let (ok, out, err) = mechgen(&[
        "check",
        "--json",
        "mechgen/tests/errors/lint_degrees.yaml",
        "mechgen/tests/errors/lint_degrees_clean.yaml",
    ]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).expect("valid JSON");
    let warnings = v[0]["warnings"].as_array().expect("a warnings array");
    // the same five warnings as on standard error, in the same order
    let positions: Vec<(f64, f64)> = warnings
        .iter()
        .map(|w| (w["line"].as_f64().unwrap(), w["column"].as_f64().unwrap()))
        .collect();
    assert_eq!(
        positions,
        [
            (13.0, 9.0),
            (15.0, 50.0),
            (15.0, 56.0),
            (15.0, 68.0),
            (19.0, 15.0)
        ]
    );
    assert_eq!(
        err.matches("warning: ").count(),
        warnings.len() + 1,
        "{err}"
    );
    assert!(warnings[0]["message"].as_str().unwrap().contains("`tilt`"));
    assert!(warnings[0]["hint"].as_str().unwrap().contains("deg(45)"));
    assert_eq!(v[1]["warnings"], serde_json::json!([]));
}

#[test]
fn check_fails_on_a_broken_file_with_its_position() {
    let dir = std::env::temp_dir().join(format!("mechgen-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, "format: 1\nname: bad\nspace: planar\njoints:\n  a: { type: revolute, actuated: true, home: 0 }\nchains:\n  c:\n    - joint: b\n").unwrap();
    let (ok, _, err) = mechgen(&["check", bad.to_str().unwrap()]);
    assert!(!ok);
    assert!(err.contains("bad.yaml:8:"), "{err}");
}

#[test]
fn check_refuses_a_mechanism_that_cannot_be_assembled() {
    let text = mechgen_test_support::yaml_source("four_bar");
    // A rocker of 5 m cannot reach the coupler: no assembly near home.
    let broken = text.replace("l2: 1.4", "l2: 5.0");
    assert_ne!(broken, text);
    let m = mechgen::parse_mechanism("long_rocker.yaml", &broken).expect("valid file");
    let err = analyse(&m).err().expect("refused");
    let closure_line = broken
        .lines()
        .position(|l| l.contains("- chains: [chain1, chain2]"))
        .unwrap()
        + 1;
    assert!(
        err.starts_with(&format!("long_rocker.yaml:{closure_line}:")),
        "{err}"
    );
    assert!(err.contains("cannot be assembled near its home"), "{err}");
    assert!(
        err.contains("chain1-chain2."),
        "names the rows that miss: {err}"
    );
}

#[test]
fn check_refuses_an_under_actuated_mechanism() {
    let dir = std::env::temp_dir().join(format!("mechgen-under-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("under.yaml");
    // Two 2R arms meeting at a point (r = 2) with four passive joints.
    std::fs::write(
        &file,
        "format: 1\nname: under\nspace: planar\njoints:\n  a: { type: revolute, actuated: true, home: 0.5 }\n  b: { type: revolute, home: 0.1 }\n  c: { type: revolute, home: 0.1 }\n  d: { type: revolute, home: 0.1 }\n  e: { type: revolute, home: 0.1 }\nchains:\n  l: [{ joint: a }, { translate: [1, 0] }, { joint: b }, { translate: [1, 0] }]\n  r: [{ translate: [1.5, 0] }, { joint: c }, { translate: [1, 0] }, { joint: d }, { translate: [1, 0] }, { joint: e }]\nclosures:\n  - { chains: [l, r], constrain: position }\n",
    )
    .unwrap();
    let (ok, _, err) = mechgen(&["check", file.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.contains("under.yaml:6:3: error: 4 passive joints but only 2 constraint equations"),
        "{err}"
    );
    assert!(err.contains("make 2 more joints active"), "{err}");
}

#[test]
fn eval_follows_the_json_contract() {
    let (ok, out, err) = mechgen(&[
        "eval",
        "mechanisms/four_bar.yaml",
        "--set",
        "theta1=1.2",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["name"], "four_bar");
    assert_eq!(v["space"], "planar");
    assert_eq!(v["solved"], true);
    assert!(v["residual"].as_f64().unwrap() < 1e-12);
    assert_eq!(v["joints"]["theta1"], 1.2);
    assert_eq!(v["active"], serde_json::json!(["theta1"]));
    assert_eq!(
        v["passive"],
        serde_json::json!(["theta2", "theta3", "theta4"])
    );
    for key in [
        "stacked_jacobian",
        "constraint_jacobian",
        "manipulator_jacobian",
        "reduced_jacobian",
        "consistency",
    ] {
        let m = &v[key];
        let rows = m["rows"].as_array().unwrap().len();
        let cols = m["cols"].as_array().unwrap().len();
        let data = m["data"].as_array().unwrap();
        assert_eq!(data.len(), rows, "{key}");
        assert!(
            data.iter().all(|r| r.as_array().unwrap().len() == cols),
            "{key}"
        );
    }
    assert_eq!(v["stacked_jacobian"]["rows"][3], "chain2.x");
    assert_eq!(
        v["reduced_jacobian"]["rows"],
        serde_json::json!(["x", "y", "phi"])
    );
    // φ = θ1 + θ3 and J̄'s φ row against the interpreter's own difference quotient.
    let phi = v["pose"]["phi"].as_f64().unwrap();
    assert!((phi - 1.2 - v["joints"]["theta3"].as_f64().unwrap()).abs() < 1e-12);
    let (_, out2, _) = mechgen(&[
        "eval",
        "mechanisms/four_bar.yaml",
        "--set",
        "theta1=1.2000001",
    ]);
    let v2: Value = serde_json::from_str(&out2).unwrap();
    let fd = (v2["pose"]["phi"].as_f64().unwrap() - phi) / 1e-7;
    assert!((fd - v["reduced_jacobian"]["data"][2][0].as_f64().unwrap()).abs() < 1e-5);
    let s = &v["singularity"];
    assert!(s["jcp_sigma_min"].as_f64().unwrap() > 0.0);
    assert!(s["manipulability"].as_f64().unwrap() > 0.0);
}

#[test]
fn eval_spatial_pose_and_unreachable_values() {
    let (ok, out, _) = mechgen(&[
        "eval",
        "mechanisms/stewart_gough_6ups.yaml",
        "--set",
        "d1=1.2",
    ]);
    assert!(ok);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["pose"]["position"].as_array().unwrap().len(), 3);
    assert_eq!(v["pose"]["rotation"].as_array().unwrap().len(), 3);
    // A crank angle the four-bar cannot reach: not solved, error set, non-zero exit.
    let (ok, out, _) = mechgen(&["eval", "mechanisms/four_bar.yaml", "--set", "theta1=0.2"]);
    assert!(!ok);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["solved"], false);
    // The path from home stops at the toggle; the message quotes the JSON's residual.
    let error = v["error"].as_str().unwrap();
    assert!(error.contains("could not be followed from home"), "{error}");
    let residual = v["residual"].as_f64().unwrap();
    assert!(
        error.contains(&format!("residual {residual:.3e}")),
        "{error}"
    );
    // Every joint given: evaluated as given, the residual tells how far off.
    let (ok, out, _) = mechgen(&[
        "eval",
        "mechanisms/four_bar.yaml",
        "--set",
        "theta1=1.5",
        "--set",
        "theta2=1.8",
        "--set",
        "theta3=5.0",
        "--set",
        "theta4=4.7",
    ]);
    assert!(ok);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!(v["residual"].as_f64().unwrap() > 1e-3);
    assert_eq!(v["joints"]["theta2"], 1.8);
}

#[test]
fn check_lists_the_coupled_joints() {
    let file = "mechanisms/geared_five_bar.yaml";
    let (ok, out, err) = mechgen(&["check", file]);
    assert!(ok, "{err}");
    assert!(
        out.contains("\n  coupled   theta2 = -1 * theta1 + 3.1\n"),
        "{out}"
    );
    assert!(out.contains("joints    theta1 (revolute, active), theta3 (revolute, passive), theta4 (revolute, passive)\n"), "{out}");
    let (ok, out, _) = mechgen(&["check", "--json", file]);
    assert!(ok);
    let v: Value = serde_json::from_str(&out).expect("valid JSON");
    let c = &v[0]["coupled"][0];
    assert_eq!(
        (&c["name"], &c["master"]),
        (&Value::from("theta2"), &Value::from("theta1"))
    );
    assert_eq!(
        (c["multiplier"].as_f64(), c["offset"].as_f64()),
        (Some(-1.0), Some(3.1))
    );
    assert_eq!(v[0]["coupled"].as_array().map(Vec::len), Some(1));
}

#[test]
fn check_names_dropped_rows_and_locked_joints_and_eval_solves_the_spatial_five_bar() {
    let file = "generated-tests/fixtures/five_bar_spatial.yaml";
    let (ok, out, err) = mechgen(&["check", file]);
    assert!(ok, "{err}");
    assert!(
        out.contains("  rows      left-right: kept left-right.vy, left-right.vz, left-right.wx; dropped left-right.vx, left-right.wy, left-right.wz: planar loop"),
        "{out}"
    );
    assert!(
        out.contains("  idle      cut_b locked at 0.362675799"),
        "{out}"
    );
    assert!(
        out.contains("n = 5, n_a = 2, n_p = 3, r = 3, n_e = 2"),
        "{out}"
    );
    let (ok, out, err) = mechgen(&["check", "--json", file]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    let v = if v.is_array() { &v[0] } else { &v };
    assert_eq!(v["generic_constraint_rank"], 3.0);
    assert_eq!(v["written_constraint_rows"], 6.0);
    assert_eq!(v["closure_rows"][0]["dropped"].as_array().unwrap().len(), 3);
    assert_eq!(v["locked"][0]["joint"], "cut_b");
    assert_eq!(v["class"], "non-redundant, exact");
    // home + (0.05, -0.04), as the issue's `eval --set mot1=0.05 --set mot2=-0.04` from its home.
    let (ok, out, err) = mechgen(&["eval", file, "--set", "mot1=0.55", "--set", "mot2=-0.54"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["solved"], true);
    assert!(v["residual"].as_f64().unwrap() < 1e-12);
    let (ok, _, err) = mechgen(&["eval", file, "--set", "cut_b=0.3", "--set", "mot1=0.5"]);
    assert!(!ok && err.contains("`cut_b` is locked"), "{err}");
    // Every file of mechanisms/ keeps every row.
    let (ok, out, err) = mechgen(&["check", "mechanisms/four_bar.yaml"]);
    assert!(ok, "{err}");
    assert!(
        out.contains("  rows      chain1-chain2: every row kept (3)"),
        "{out}"
    );
}
