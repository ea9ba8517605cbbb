//! The singularity scan finds the four-bar toggles (paper-mechanisms.md §1).

use mechgen_cli::sim::scan::{plot_1d, scan_1d, Axis, Kind};

mod common;
use common::model;

#[test]
fn four_bar_toggles_to_1e_6() {
    let m = model("four_bar");
    let axis = Axis::parse(&m, "theta1=0.5:2.5:81").unwrap();
    let (points, found) = scan_1d(&m, &axis, &m.home);
    for f in &found {
        println!(
            "{:?} at {:.9} ({}) σ_min(J_cp) = {:e}",
            f.kind, f.at, f.how, f.jcp_sigma_min
        );
    }
    let act: Vec<f64> = found
        .iter()
        .filter(|f| f.kind == Kind::Actuator)
        .map(|f| f.at)
        .collect();
    assert_eq!(act.len(), 2, "{found:?}");
    assert!((act[0] - 0.722734).abs() < 1e-6, "{}", act[0]);
    assert!((act[1] - 2.278381).abs() < 1e-6, "{}", act[1]);
    // The closed form: |B2 J3|² = 2.44 − 2.4 cos θ1 = (l2 ∓ l3)².
    assert!((act[0] - 0.75f64.acos()).abs() < 1e-6);
    assert!((act[1] - (-0.65f64).acos()).abs() < 1e-6);
    assert!(found.iter().all(|f| f.kind == Kind::Actuator));
    let dir = std::env::temp_dir().join("mechgen-sim-scan");
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("four_bar_margins.svg");
    plot_1d(&svg, "four_bar", &axis, &points, &found).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("σ_min(J_cp)") && text.contains("theta1"));
}
