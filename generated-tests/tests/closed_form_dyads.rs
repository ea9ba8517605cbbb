//! The generated closed-form closures (Remark 2) of the planar linkages:
//! against Newton (`solve_closure`, by continuation from home) and against
//! closed forms written here by hand, over each one's range of the active
//! joints; every other branch closes the loops too and is another
//! configuration; outside the workspace the typed error with a negative margin.

use mechgen_runtime::{Branch, Real, SolveOptions};
use std::f64::consts::PI;

fn wrapped(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Every combination of branches but `home`.
fn other_branches<const K: usize>(home: [Branch; K]) -> Vec<[Branch; K]> {
    (1..1usize << K)
        .map(|mask| {
            let mut b = home;
            for (k, x) in b.iter_mut().enumerate() {
                if mask >> k & 1 == 1 {
                    *x = x.other();
                }
            }
            b
        })
        .collect()
}

/// Sweeps the active joints along `path` (from home): Newton by continuation
/// and the closed form on home's branch agree to `tol`, both close the loops,
/// the closed form stays within π of home, and every other branch is a
/// different closed configuration.
macro_rules! against_newton {
    ($test:ident, $m:ident, $path:expr, $tol:expr) => {
        #[test]
        fn $test() {
            use mechanisms::$m as g;
            // Tighter than the default 1e-12: near a toggle σ_min(J_cp) is
            // small and the joints are only as accurate as residual / σ_min.
            // (1e-15 where the residual's rounding floor allows it, else 1e-14.)
            let options = SolveOptions {
                max_iterations: 50,
                tolerance: 1e-15,
                ..SolveOptions::default()
            };
            let fallback = SolveOptions {
                max_iterations: 50,
                tolerance: 1e-14,
                ..SolveOptions::default()
            };
            let home = g::home::<f64>();
            let (_, mut passive) = g::split(&home);
            let path: Vec<[f64; g::N_ACTIVE]> = $path;
            assert!(path.len() > 100);
            let mut worst = 0.0f64;
            let (home_active, home_passive) = g::split(&home);
            for active in &path {
                // Each leg of the path starts again from home.
                if *active == home_active {
                    passive = home_passive;
                }
                // Newton from the point before.
                passive = match g::solve_closure(active, &passive, &options)
                    .or_else(|_| g::solve_closure(active, &passive, &fallback))
                {
                    Ok(s) => s.passive,
                    Err(e) => panic!("{active:?}: {e:?}"),
                };
                let cf = g::solve_closure_closed_form(active, &g::BRANCH).expect("inside");
                let res = max_abs(&g::constraint_residual(&g::joints(active, &cf)));
                assert!(res < 1e-12, "{active:?}: closed-form residual {res:e}");
                for k in 0..g::N_PASSIVE {
                    let j = g::PASSIVE[k];
                    let is_angle = g::JOINT_NAMES[j] != "s";
                    let d = if is_angle {
                        wrapped(cf[k], passive[k])
                    } else {
                        (cf[k] - passive[k]).abs()
                    };
                    worst = worst.max(d);
                    assert!(
                        d < $tol,
                        "{active:?}: {} closed form {} vs Newton {}",
                        g::JOINT_NAMES[j],
                        cf[k],
                        passive[k]
                    );
                    if is_angle {
                        assert!(
                            (cf[k] - home[j]).abs() <= PI + 1e-12,
                            "{} not within pi of home",
                            g::JOINT_NAMES[j]
                        );
                    }
                }
                for branch in other_branches(g::BRANCH) {
                    if let Ok(other) = g::solve_closure_closed_form(active, &branch) {
                        let res = max_abs(&g::constraint_residual(&g::joints(active, &other)));
                        assert!(res < 1e-11, "{active:?} {branch:?}: residual {res:e}");
                        let apart = (0..g::N_PASSIVE)
                            .map(|k| wrapped(other[k], cf[k]))
                            .fold(0.0, f64::max);
                        assert!(apart > 1e-6, "{active:?} {branch:?} is home's branch again");
                    }
                }
            }
            println!(
                "{}: closed form vs Newton, max difference {worst:.2e} over {} points",
                stringify!($m),
                path.len()
            );
        }
    };
}

/// From home to `lo`, then from home to `hi`, in `n` steps each.
fn there_and_back(home: f64, lo: f64, hi: f64, n: usize) -> Vec<[f64; 1]> {
    let mut v = Vec::new();
    for to in [lo, hi] {
        v.extend((0..=n).map(|s| [home + (to - home) * s as f64 / n as f64]));
    }
    v
}

against_newton!(
    four_bar_against_newton,
    four_bar,
    there_and_back(1.5, 0.7228, 2.2783, 400),
    1e-12
);
against_newton!(
    slider_crank_against_newton,
    slider_crank,
    there_and_back(1.0, 1.0 - PI, 1.0 + PI, 400),
    1e-12
);
against_newton!(
    six_bar_watt_against_newton,
    six_bar_watt,
    there_and_back(1.2, 1.2 - PI, 1.2 + PI, 400),
    1e-12
);
against_newton!(
    five_bar_against_newton,
    five_bar,
    // A raster over the limits, walked as a snake so that each point is near
    // the one before.
    {
        let n = 24;
        let mut v = Vec::new();
        for i in 0..=n {
            let t1 = 1.6 + 1.0 * i as f64 / n as f64;
            for j in 0..=n {
                let j = if i % 2 == 0 { j } else { n - j };
                v.push([t1, 0.54 + 1.0 * j as f64 / n as f64]);
            }
        }
        // Continue there from home.
        let start: Vec<[f64; 2]> = (0..=20)
            .map(|s| {
                let t = s as f64 / 20.0;
                [2.0 + t * (1.6 - 2.0), 1.1416 + t * (0.54 - 1.1416)]
            })
            .collect();
        start.into_iter().chain(v).collect()
    },
    1e-12
);

/// Circle–circle by hand: the point at distance r1 from p and r2 from q, on
/// the left of p → q for `left`.
fn circles(p: [f64; 2], r1: f64, q: [f64; 2], r2: f64, left: bool) -> Option<[f64; 2]> {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let d = dx.hypot(dy);
    let a = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
    let h2 = r1 * r1 - a * a;
    if h2 < 0.0 {
        return None;
    }
    let h = if left { h2.sqrt() } else { -h2.sqrt() };
    Some([p[0] + (a * dx - h * dy) / d, p[1] + (a * dy + h * dx) / d])
}

fn angle(from: [f64; 2], to: [f64; 2]) -> f64 {
    (to[1] - from[1]).atan2(to[0] - from[0])
}

#[test]
fn five_bar_matches_the_circle_intersection_by_hand() {
    use mechanisms::five_bar as g;
    for i in 0..=40 {
        for j in 0..=40 {
            let (t1, t2) = (1.6 + i as f64 / 40.0, 0.54 + j as f64 / 40.0);
            let a = [-0.5 + t1.cos(), t1.sin()];
            let b = [0.5 + t2.cos(), t2.sin()];
            // The tool point above the cranks: on the left of a → b.
            let tip = circles(a, 1.4, b, 1.4, true).expect("reachable");
            let exact = [angle(a, tip) - t1, angle(b, tip) - t2];
            let cf = g::solve_closure_closed_form(&[t1, t2], &g::BRANCH).expect("inside");
            for k in 0..2 {
                assert!(
                    wrapped(cf[k], exact[k]) < 1e-12,
                    "({t1}, {t2}) {k}: {} vs {}",
                    cf[k],
                    exact[k]
                );
            }
            // The other branch: the tool point mirrored in the line a-b.
            let other =
                g::solve_closure_closed_form(&[t1, t2], &[g::BRANCH[0].other()]).expect("inside");
            let low = circles(a, 1.4, b, 1.4, false).expect("reachable");
            assert!(wrapped(other[0], angle(a, low) - t1) < 1e-12);
            assert!(wrapped(other[1], angle(b, low) - t2) < 1e-12);
        }
    }
}

#[test]
fn five_bar_outside_is_the_typed_error_with_a_negative_margin() {
    use mechanisms::five_bar as g;
    // Tips 2.985 apart, more than 1.4 + 1.4.
    let e = g::solve_closure_closed_form(&[3.0, 0.1], &g::BRANCH).expect_err("outside");
    assert_eq!(e.dyad, 0);
    assert!(e.margin < 0.0, "{e:?}");
    // Approaching the boundary from inside, the margin goes to zero: tips
    // exactly 2.8 apart (both cranks turned out symmetrically).
    let (lo, hi) = (2.0f64, 3.1f64);
    let gap = |t: f64| {
        let a = [-0.5 + t.cos(), t.sin()];
        let b = [0.5 + (PI - t).cos(), (PI - t).sin()];
        (b[0] - a[0]).hypot(b[1] - a[1]) - 2.8
    };
    let (mut l, mut h) = (lo, hi);
    for _ in 0..200 {
        let m = 0.5 * (l + h);
        if gap(m) < 0.0 {
            l = m;
        } else {
            h = m;
        }
    }
    let inside = g::solve_closure_closed_form(&[l - 1e-9, PI - l + 1e-9], &g::BRANCH);
    assert!(inside.is_ok());
    let outside =
        g::solve_closure_closed_form(&[h + 1e-9, PI - h - 1e-9], &g::BRANCH).expect_err("outside");
    assert!(
        outside.margin < 0.0 && outside.margin > -1e-6,
        "{outside:?}"
    );
    // NaN in: the typed error, not NaN out.
    assert!(g::solve_closure_closed_form(&[f64::NAN, 1.0], &g::BRANCH).is_err());
}

#[test]
fn slider_crank_matches_the_circle_line_intersection_by_hand() {
    use mechanisms::slider_crank as g;
    let (r, l, e) = (0.4f64, 1.2f64, 0.1f64);
    for i in 0..=720 {
        let t1 = -PI + 2.0 * PI * i as f64 / 720.0;
        let (x, y) = (r * t1.cos(), r * t1.sin());
        let s = x + (l * l - (e - y) * (e - y)).sqrt();
        let t2 = (e - y).atan2(s - x) - t1;
        let cf = g::solve_closure_closed_form(&[t1], &g::BRANCH).expect("inside");
        assert!(
            wrapped(cf[0], t2) < 1e-12 && (cf[1] - s).abs() < 1e-12,
            "{t1}: {cf:?} vs {t2}, {s}"
        );
        // The other branch: the slider on the far side of the crank.
        let other = g::solve_closure_closed_form(&[t1], &[g::BRANCH[0].other()]).expect("inside");
        let s_other = x - (l * l - (e - y) * (e - y)).sqrt();
        assert!((other[1] - s_other).abs() < 1e-12);
    }
}

#[test]
fn six_bar_matches_two_circle_intersections_by_hand() {
    use mechanisms::six_bar_watt as g;
    for i in 0..=720 {
        let t1 = -PI + 2.0 * PI * i as f64 / 720.0;
        let b = [0.4 * t1.cos(), 0.4 * t1.sin()];
        let d = [1.0, 0.0];
        let c = circles(b, 1.2, d, 0.9, true).expect("loop 1");
        let t2 = angle(d, c);
        let t3 = angle(b, c) - t1;
        let cp = [1.0 + 0.6 * (t2 + 0.9).cos(), 0.6 * (t2 + 0.9).sin()];
        let f = [2.2, 0.0];
        let e = circles(cp, 1.3, f, 0.8, true).expect("loop 2");
        let t5 = angle(cp, e) - (t2 + 0.9);
        let t6 = angle(f, e);
        let cf = g::solve_closure_closed_form(&[t1], &g::BRANCH).expect("inside");
        for (k, x) in [t2, t3, t5, t6].into_iter().enumerate() {
            assert!(wrapped(cf[k], x) < 1e-12, "{t1} {k}: {} vs {x}", cf[k]);
        }
    }
}

/// The same source in f32: within 1e-4 of f64 over the four-bar's range.
#[test]
fn closed_form_in_f32() {
    use mechanisms::four_bar as g;
    for i in 0..=200 {
        let t1 = 0.75 + 1.5 * i as f64 / 200.0;
        let a = g::solve_closure_closed_form(&[t1], &g::BRANCH).expect("f64");
        let b = g::solve_closure_closed_form(&[t1 as f32], &g::BRANCH).expect("f32");
        for k in 0..3 {
            assert!((a[k] - b[k].to_f64()).abs() < 1e-4, "{t1}: {a:?} vs {b:?}");
        }
    }
}
