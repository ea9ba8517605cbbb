//! The four-bar's passive joints against the closed form of paper Sec. 3.2.1
//! over θ1 ∈ [0.73, 2.27], solved by the generated `solve_closure` by
//! continuation from home (the assembly mode with θ4 in (π, 2π)).

use mechanisms::four_bar as g;
use mechgen_runtime::SolveOptions;
use std::f64::consts::PI;

/// Sec. 3.2.1, with l_d the distance from joint 2 to joint 3.
fn closed_form(t1: f64) -> [f64; 3] {
    let (l0, l1, l2, l3) = (1.0f64, 1.2f64, 1.4f64, 0.6f64);
    let ld2 = l0 * l0 + l1 * l1 - 2.0 * l0 * l1 * t1.cos();
    let ld = ld2.sqrt();
    let t2 = PI
        - ((l0 * l0 - l1 * l1 + ld2) / (2.0 * l0 * ld)).acos()
        - ((l2 * l2 - l3 * l3 + ld2) / (2.0 * l2 * ld)).acos();
    let t3 = PI
        + ((l1 * l1 - l0 * l0 + ld2) / (2.0 * l1 * ld)).acos()
        + ((l3 * l3 - l2 * l2 + ld2) / (2.0 * l3 * ld)).acos();
    let t4 = 2.0 * PI - ((l2 * l2 + l3 * l3 - ld2) / (2.0 * l2 * l3)).acos();
    [t2, t3, t4]
}

fn wrapped(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

#[test]
fn passive_joints_match_the_closed_form() {
    let options = SolveOptions::default();
    // From home down to 0.73, then from home up to 2.27.
    for (from, to) in [(1.5, 0.73), (1.5, 2.27)] {
        let mut passive = g::split(&g::home::<f64>()).1;
        let steps = 400;
        for s in 0..=steps {
            let t1 = from + (to - from) * s as f64 / steps as f64;
            let sol = g::solve_closure(&[t1], &passive, &options).expect("assembles");
            passive = sol.passive;
            let exact = closed_form(t1);
            for k in 0..3 {
                assert!(
                    wrapped(passive[k], exact[k]) < 1e-10,
                    "theta1 = {t1}: passive {k} = {} vs closed form {}",
                    passive[k],
                    exact[k]
                );
            }
        }
    }
}

#[test]
fn home_matches_paper_mechanisms() {
    let home = g::HOME;
    let exact = closed_form(1.5);
    for k in 0..3 {
        assert!((home[1 + k] - exact[k]).abs() < 1e-12, "closed form");
    }
    // paper-mechanisms.md gives 1.81408, 5.05617, 4.74197: the closed form
    // gives 1.8141419, 5.0561598, 4.7420179, so those digits agree to 7e-5.
    let stated = [1.81408, 5.05617, 4.74197];
    for k in 0..3 {
        assert!((home[1 + k] - stated[k]).abs() < 1e-4);
    }
}
