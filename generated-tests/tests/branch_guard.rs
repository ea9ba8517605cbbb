//! The branch guard of the generated Newton `solve_closure` where the loops
//! have a closed form: the branch of the solution (each dyad's branch
//! indicator, σ·√margin read off the joints) is compared with the module's
//! `BRANCH` (or the branch asked for), so that a warm start already on the
//! other assembly mode reports `BranchChanged` (the det J_cp test alone
//! compares with the warm start and does not see it), while a warm start on
//! the right mode converges to the closed form.

use mechgen_runtime::{Branch, SolveError, SolveOptions};
use std::f64::consts::PI;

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

fn wrapped(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

/// At each active value of `$path` (inside both branches): the indicators of
/// every branch's closed form have that branch's signs; Newton from the home
/// branch's closed form (perturbed by 1e-3) returns it; Newton from every other
/// branch's closed form (perturbed) reports `BranchChanged` from
/// `solve_closure`, and succeeds from `solve_closure_on_branch` asked for that
/// branch.
macro_rules! guard {
    ($test:ident, $m:ident, $path:expr) => {
        #[test]
        fn $test() {
            use mechanisms::$m as g;
            let options = SolveOptions::<f64>::default();
            let path: Vec<[f64; g::N_ACTIVE]> = $path;
            let (mut checked, mut changed) = (0, 0);
            for active in &path {
                let Ok(home_cf) = g::solve_closure_closed_form(active, &g::BRANCH) else {
                    continue;
                };
                let perturbed = |p: [f64; g::N_PASSIVE]| p.map(|x| x + 1e-3);
                // Branch signs of every closed-form solution.
                let mut all = other_branches(g::BRANCH);
                all.push(g::BRANCH);
                for branch in &all {
                    let Ok(cf) = g::solve_closure_closed_form(active, branch) else {
                        continue;
                    };
                    let h = g::branch_indicators(&g::joints(active, &cf));
                    for k in 0..g::N_DYADS {
                        assert_eq!(
                            Branch::of(h[k]),
                            Some(branch[k]),
                            "{active:?} {branch:?} {h:?}"
                        );
                    }
                }
                let ok = g::solve_closure(active, &perturbed(home_cf), &options)
                    .unwrap_or_else(|e| panic!("{active:?}: right mode failed: {e:?}"));
                for k in 0..g::N_PASSIVE {
                    assert!(wrapped(ok.passive[k], home_cf[k]) < 1e-9, "{active:?}");
                }
                for branch in other_branches(g::BRANCH) {
                    let Ok(other) = g::solve_closure_closed_form(active, &branch) else {
                        continue;
                    };
                    checked += 1;
                    match g::solve_closure(active, &perturbed(other), &options) {
                        Err(SolveError::BranchChanged {
                            block,
                            at_start,
                            at_solution,
                            ..
                        }) => {
                            changed += 1;
                            assert!(block < g::N_DYADS);
                            assert_eq!(branch[block], g::BRANCH[block].other());
                            assert_eq!(at_start, g::BRANCH[block].sign::<f64>());
                            assert!(at_start * at_solution < 0.0);
                        }
                        r => {
                            panic!("{active:?} {branch:?}: warm start on the other mode gave {r:?}")
                        }
                    }
                    // Asked for that branch, the same warm start succeeds.
                    let s =
                        g::solve_closure_on_branch(active, &perturbed(other), &branch, &options)
                            .unwrap_or_else(|e| panic!("{active:?} {branch:?}: {e:?}"));
                    for k in 0..g::N_PASSIVE {
                        assert!(
                            wrapped(s.passive[k], other[k]) < 1e-9,
                            "{active:?} {branch:?}"
                        );
                    }
                }
            }
            assert!(checked >= 20, "only {checked} warm starts on another mode");
            assert_eq!(changed, checked);
        }
    };
}

fn sweep(lo: f64, hi: f64, n: usize) -> Vec<[f64; 1]> {
    (0..=n)
        .map(|s| [lo + (hi - lo) * s as f64 / n as f64])
        .collect()
}

guard!(
    four_bar_reports_the_other_mode,
    four_bar,
    sweep(0.75, 2.25, 40)
);
guard!(
    slider_crank_reports_the_other_mode,
    slider_crank,
    sweep(1.0 - PI, 1.0 + PI, 40)
);
guard!(
    six_bar_watt_reports_the_other_mode,
    six_bar_watt,
    sweep(1.2 - PI, 1.2 + PI, 40)
);
guard!(five_bar_reports_the_other_mode, five_bar, {
    let mut v = Vec::new();
    for i in 0..=6 {
        for j in 0..=6 {
            v.push([1.6 + i as f64 / 6.0, 0.54 + j as f64 / 6.0]);
        }
    }
    v
});
