//! The cost of the branch check in `solve_closure`: the generated solve (Newton
//! from a warm start 1e-3 off the solution, with its tests) against the check
//! alone, timed on the same inputs: the det J_cp test ([`same_branch`] between
//! the warm start's J_cp and the solution's, per block of `PASSIVE_JOINTS`;
//! for the platforms the sign of det J_cp by the legs,
//! `passive_determinant_by_legs`, which their solve uses) and, where the loops have a closed form (the four-bar), the comparison of
//! the solution's branch with `BRANCH` (`branch_indicators` + [`on_branch`]).
//! The ratio (check / solve) is the share of the solve the check costs; the
//! solve without it is the difference. Checked before timing: each solve
//! converges to the configuration it started near, and the check passes.
//!
//! [`same_branch`]: mechgen_runtime::same_branch
//! [`on_branch`]: mechgen_runtime::on_branch

use super::{check, job, Job, CONFIGS};
use mechgen_runtime::{same_branch, SolveOptions};
use std::hint::black_box as bb;

/// The function name of these rows in bench-summary.
pub const FUNCTION: &str = "solve_closure (branch check)";

macro_rules! branch_jobs {
    ($jobs:expr, $m:ident, $seed:expr, $invariant:expr, |$q:ident, $sol:ident| $guard:expr) => {{
        use mechanisms::$m as g;
        let qs: Vec<[f64; g::N]> =
            generated_tests::configuration_arrays(stringify!($m), CONFIGS, $seed);
        let inputs: Vec<([f64; g::N_ACTIVE], [f64; g::N_PASSIVE])> = qs
            .iter()
            .map(|q| {
                let (a, p) = g::split(q);
                (a, p.map(|x| x + 1e-3))
            })
            .collect();
        let options = SolveOptions::default();
        // The J_cp matrices the check compares, and the solutions.
        let mut pairs = Vec::new();
        for ((active, warm), q) in inputs.iter().zip(&qs) {
            let $sol = g::solve_closure(active, warm, &options).expect("converges");
            check(
                concat!(stringify!($m), " solve_closure from 1e-3 off"),
                generated_tests::max_diff(&$sol.passive, &g::split(q).1) * 1e-3,
            );
            let start = g::residual_and_passive_jacobian(&g::joints(active, warm)).1;
            let $q = g::joints(active, &$sol.passive);
            let end = g::residual_and_passive_jacobian(&$q).1;
            let invariant = $invariant;
            assert!(invariant(&start, &end));
            assert!($guard.is_ok());
            pairs.push((start, end, $q, $sol));
        }
        let solve_inputs = inputs.clone();
        $jobs.push(job(stringify!($m), FUNCTION, "generated", move |iters| {
            for i in 0..iters as usize {
                let (a, w) = &solve_inputs[i % CONFIGS];
                let _ = bb(&g::solve_closure(bb(a), bb(w), &options));
            }
        }));
        $jobs.push(job(
            stringify!($m),
            FUNCTION,
            "branch check only",
            move |iters| {
                for i in 0..iters as usize {
                    let (start, end, $q, $sol) = bb(&pairs[i % CONFIGS]);
                    let ($q, $sol) = (*$q, *$sol);
                    let _ = bb($invariant(start, end));
                    let _ = bb($guard);
                }
            },
        ));
    }};
}

/// The dense det J_cp test of `solve_closure` (per block of `PASSIVE_JOINTS`).
macro_rules! dense {
    ($m:ident) => {{
        use mechanisms::$m as g;
        |start: &_, end: &_| same_branch(start, end, &g::PASSIVE_JOINTS).is_ok()
    }};
}

/// The platforms' test: the sign of det J_cp by the legs at both ends
/// (`passive_determinant_by_legs`, what their `solve_closure` calls).
macro_rules! by_legs {
    ($m:ident) => {{
        use mechanisms::$m as g;
        |start: &_, end: &_| {
            let (a, b) = (
                g::passive_determinant_by_legs(start),
                g::passive_determinant_by_legs(end),
            );
            (a > 0.0) == (b > 0.0) && a != 0.0 && b != 0.0
        }
    }};
}

/// The jobs of the four-bar (det J_cp and BRANCH), the 3-RPR and the 6-UPS
/// (det J_cp by the legs: no closed form of the closure).
pub fn jobs(jobs: &mut Vec<Job>) {
    branch_jobs!(jobs, four_bar, 41, dense!(four_bar), |q, sol| {
        mechgen_runtime::on_branch(sol, &g::branch_indicators(&q), &g::BRANCH)
    });
    branch_jobs!(
        jobs,
        planar_gough_stewart,
        42,
        by_legs!(planar_gough_stewart),
        |q, sol| {
            let _ = (q, sol);
            Ok::<(), ()>(())
        }
    );
    branch_jobs!(
        jobs,
        stewart_gough_6ups,
        43,
        by_legs!(stewart_gough_6ups),
        |q, sol| {
            let _ = (q, sol);
            Ok::<(), ()>(())
        }
    );
}
