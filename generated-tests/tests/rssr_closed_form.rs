//! The spatial closed form (Paden–Kahan subproblems 3 then 2) of the RSSR
//! linkage, on held-out fixtures: `rssr_linkage` (the crank turns fully) equals
//! Newton by continuation to 1e-12 over the crank's whole turn; its other
//! subproblem-3 branch is the other root of |C(t2) − B| = l found here by a
//! scan and bisection of the distance written by hand; the other
//! subproblem-2 branch is the universal joint's other pair of angles for the
//! same coupler; `rssr_short_coupler` (the loop opens for part of the turn)
//! gives the typed outside-workspace error exactly where the scan finds no
//! root, with a negative margin, and solves elsewhere. Newton warm-started on
//! another branch reports `BranchChanged`.

use mechgen_runtime::{Branch, SolveError, SolveOptions};
use std::f64::consts::PI;

mechgen_macros::mechanism!("../fixtures/rssr_linkage.yaml");
mechgen_macros::mechanism!("../fixtures/rssr_short_coupler.yaml");

fn wrapped(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

/// The fixtures' geometry by hand: the crank's end B(t1) and the rocker's
/// end C(t2) (axis along the base x through D, arm r2 starting along −z).
const R1: f64 = 0.4;
const R2: f64 = 0.7;
const D: [f64; 3] = [0.3, 0.2, 1.2];

fn b(t1: f64) -> [f64; 3] {
    [R1 * t1.cos(), R1 * t1.sin(), 0.0]
}

fn c(t2: f64) -> [f64; 3] {
    [D[0], D[1] + R2 * t2.sin(), D[2] - R2 * t2.cos()]
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The roots t2 of |C(t2) − B(t1)| = l, by a scan of 3600 steps and bisection.
fn roots(t1: f64, l: f64) -> Vec<f64> {
    let f = |t: f64| dist(b(t1), c(t)) - l;
    let n = 3600;
    let mut out = Vec::new();
    for k in 0..n {
        let (mut lo, mut hi) = (
            2.0 * PI * k as f64 / n as f64,
            2.0 * PI * (k + 1) as f64 / n as f64,
        );
        if f(lo) * f(hi) > 0.0 {
            continue;
        }
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if f(lo) * f(mid) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        out.push(lo);
    }
    out
}

#[test]
fn the_loop_is_recognised_as_subproblems_3_and_2() {
    use rssr_linkage as g;
    assert_eq!(g::N_DYADS, 2);
    assert!(
        g::DYADS[0].contains("subproblem 3") && g::DYADS[0].contains("(t2)"),
        "{:?}",
        g::DYADS
    );
    assert!(g::DYADS[1].contains("subproblem 2"), "{:?}", g::DYADS);
}

#[test]
fn closed_form_equals_newton_over_the_whole_turn_and_the_other_branch_is_the_other_root() {
    use rssr_linkage as g;
    let options = SolveOptions {
        tolerance: 1e-15,
        ..SolveOptions::default()
    };
    let fallback = SolveOptions {
        tolerance: 1e-14,
        ..SolveOptions::default()
    };
    let home = g::home::<f64>();
    let (home_active, mut passive) = g::split(&home);
    let t2 = 2; // u_x, u_y, t2 in PASSIVE order
    assert_eq!(g::JOINT_NAMES[g::PASSIVE[t2]], "t2");
    let n = 720;
    let mut worst = 0.0f64;
    for k in 0..=n {
        let active = [home_active[0] + 2.0 * PI * k as f64 / n as f64];
        passive = g::solve_closure(&active, &passive, &options)
            .or_else(|_| g::solve_closure(&active, &passive, &fallback))
            .unwrap_or_else(|e| panic!("{active:?}: {e:?}"))
            .passive;
        let cf = g::solve_closure_closed_form(&active, &g::BRANCH).expect("inside");
        for i in 0..g::N_PASSIVE {
            let d = wrapped(cf[i], passive[i]);
            worst = worst.max(d);
            assert!(
                d < 1e-12,
                "{active:?}: {} closed form {} vs Newton {}",
                g::JOINT_NAMES[g::PASSIVE[i]],
                cf[i],
                passive[i]
            );
            assert!((cf[i] - home[g::PASSIVE[i]]).abs() <= PI + 1e-12);
        }
        let res = g::constraint_residual(&g::joints(&active, &cf));
        assert!(res.iter().all(|r| r.abs() < 1e-12), "{res:?}");
        // Subproblem 3's two branches are the two roots by hand.
        let by_hand = roots(active[0], 1.3);
        assert_eq!(by_hand.len(), 2, "{active:?}");
        let other3 = g::solve_closure_closed_form(&active, &[g::BRANCH[0].other(), g::BRANCH[1]])
            .expect("inside");
        let (x, y) = (cf[t2], other3[t2]);
        let near = |t: f64| {
            by_hand
                .iter()
                .map(|&r| wrapped(r, t))
                .fold(f64::MAX, f64::min)
        };
        assert!(
            near(x) < 1e-9 && near(y) < 1e-9,
            "{active:?}: {x} {y} vs {by_hand:?}"
        );
        assert!(
            wrapped(x, y) > 1e-6,
            "{active:?}: the other branch is the same root"
        );
        // Every branch closes the loop; subproblem 2's other branch keeps t2
        // (the same coupler) with other universal angles.
        for branch in [
            [g::BRANCH[0], g::BRANCH[1].other()],
            [g::BRANCH[0].other(), g::BRANCH[1].other()],
        ] {
            let o = g::solve_closure_closed_form(&active, &branch).expect("inside");
            let res = g::constraint_residual(&g::joints(&active, &o));
            assert!(res.iter().all(|r| r.abs() < 1e-11), "{branch:?} {res:?}");
            let h = g::branch_indicators(&g::joints(&active, &o));
            assert_eq!([Branch::of(h[0]), Branch::of(h[1])], branch.map(Some));
        }
        let o2 =
            g::solve_closure_closed_form(&active, &[g::BRANCH[0], g::BRANCH[1].other()]).unwrap();
        assert!(wrapped(o2[t2], cf[t2]) < 1e-12 && wrapped(o2[0], cf[0]) > 1e-6);
        // Newton from another branch's configuration reports the change.
        if k % 10 == 0 {
            let warm = other3.map(|x| x + 1e-4);
            assert!(matches!(
                g::solve_closure(&active, &warm, &options),
                Err(SolveError::BranchChanged { block: 0, .. })
            ));
        }
    }
    println!("rssr: closed form vs Newton, max difference {worst:.2e}");
}

#[test]
fn outside_the_workspace_the_typed_error_with_a_negative_margin() {
    use rssr_short_coupler as g;
    let (mut inside, mut outside) = (0, 0);
    for k in 0..720 {
        let t1 = 2.0 * PI * k as f64 / 720.0;
        let by_hand = roots(t1, 0.7);
        match g::solve_closure_closed_form(&[t1], &g::BRANCH) {
            Ok(cf) => {
                inside += 1;
                assert_eq!(
                    by_hand.len(),
                    2,
                    "{t1}: solved where the scan finds {by_hand:?}"
                );
                let res = g::constraint_residual(&g::joints(&[t1], &cf));
                assert!(res.iter().all(|r| r.abs() < 1e-11), "{t1}: {res:?}");
            }
            Err(e) => {
                outside += 1;
                assert!(
                    by_hand.is_empty(),
                    "{t1}: {e:?} but the scan finds {by_hand:?}"
                );
                assert_eq!(e.dyad, 0);
                assert!(e.margin < 0.0);
            }
        }
    }
    assert!(
        inside > 200 && outside > 200,
        "{inside} inside, {outside} outside"
    );
}
