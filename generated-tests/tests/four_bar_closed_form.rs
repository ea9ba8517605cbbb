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

/// The generated closed form (Remark 2) on home's branch against Sec. 3.2.1
/// over the whole range between the toggles, θ1 ∈ [0.7228, 2.2783].
#[test]
fn generated_closed_form_equals_the_papers_formulas() {
    for i in 0..=2000 {
        let t1 = 0.7228 + (2.2783 - 0.7228) * i as f64 / 2000.0;
        let cf = g::solve_closure_closed_form(&[t1], &g::BRANCH).expect("inside");
        let exact = closed_form(t1);
        for k in 0..3 {
            assert!(
                wrapped(cf[k], exact[k]) < 1e-12,
                "theta1 = {t1}: passive {k} = {} vs Sec. 3.2.1 {}",
                cf[k],
                exact[k]
            );
        }
    }
}

/// The other branch is the other assembly mode: the joint between rocker and
/// coupler (θ4's, at P) mirrored in the line from the crank tip A to the
/// rocker's pivot B, with the loop closed.
#[test]
fn the_other_branch_is_the_mirror_image() {
    let other_branch = [g::BRANCH[0].other()];
    for i in 0..=200 {
        let t1 = 0.7228 + (2.2783 - 0.7228) * i as f64 / 200.0;
        let home = g::solve_closure_closed_form(&[t1], &g::BRANCH).expect("inside");
        let other = g::solve_closure_closed_form(&[t1], &other_branch).expect("inside");
        let residual = g::constraint_residual(&g::joints(&[t1], &other));
        assert!(residual.iter().all(|r| r.abs() < 1e-12), "{residual:?}");
        let a = [-0.5 + 1.2 * t1.cos(), 1.2 * t1.sin()];
        let b = [0.5, 0.0];
        let p = |t2: f64| [0.5 + 1.4 * t2.cos(), 1.4 * t2.sin()];
        let (ph, po) = (p(home[0]), p(other[0]));
        // Reflect ph in the line a-b.
        let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
        let n = (ux * ux + uy * uy).sqrt();
        let (ux, uy) = (ux / n, uy / n);
        let (rx, ry) = (ph[0] - a[0], ph[1] - a[1]);
        let along = rx * ux + ry * uy;
        let mirror = [a[0] + 2.0 * along * ux - rx, a[1] + 2.0 * along * uy - ry];
        assert!((mirror[0] - po[0]).abs() < 1e-12 && (mirror[1] - po[1]).abs() < 1e-12);
        // A different configuration, away from the toggles.
        if (0.8..2.2).contains(&t1) {
            assert!((ph[0] - po[0]).hypot(ph[1] - po[1]) > 1e-2);
        }
    }
}

/// Outside the toggles: the typed error, its margin (the argument of the
/// square root) negative, and positive just inside; it crosses zero at the
/// actuator singularities θ1 = 0.722734 and 2.278381.
#[test]
fn outside_the_toggles_is_the_typed_error_with_a_negative_margin() {
    for t1 in [0.0, 0.5, 0.7227, 2.2784, 2.5, 3.0] {
        let e = g::solve_closure_closed_form(&[t1], &g::BRANCH).expect_err("outside");
        assert_eq!(e.dyad, 0);
        assert!(e.margin < 0.0, "theta1 = {t1}: {e:?}");
        // The other branch meets the same circles: the same error.
        let o = g::solve_closure_closed_form(&[t1], &[g::BRANCH[0].other()]).expect_err("outside");
        assert_eq!(o, e);
    }
    for t1 in [0.7228, 1.5, 2.2783] {
        assert!(g::solve_closure_closed_form(&[t1], &g::BRANCH).is_ok());
    }
    // The margin's zero is the toggle: bisect on the error.
    let toggle = |mut inside: f64, mut outside: f64| {
        for _ in 0..60 {
            let m = 0.5 * (inside + outside);
            match g::solve_closure_closed_form(&[m], &g::BRANCH) {
                Ok(_) => inside = m,
                Err(_) => outside = m,
            }
        }
        inside
    };
    assert!((toggle(1.5, 0.5) - 0.722734).abs() < 1e-6);
    assert!((toggle(1.5, 2.5) - 2.278381).abs() < 1e-6);
}
