//! How `eval` gets to the configuration it evaluates: from home (or `--from`)
//! to the `--set` active values by continuation on home's assembly mode
//! (`mechgen::analysis::continue_to`), never by one Newton jump. A failure keeps the
//! last configuration reached, so the message and the JSON report the same
//! residual.

use mechgen::analysis::Evaluator;
use mechgen::analysis::{self, Failure};
use mechgen::model::Mechanism;

/// The configuration reached and the message of why it is not the one asked for.
type Partial = (Vec<f64>, String);

fn names(m: &Mechanism, idx: &[usize], q: &[f64]) -> String {
    idx.iter()
        .map(|&i| format!("{} = {:.6}", m.joints[i].name, q[i]))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Home, or home with the `--from` values: closed there on the mode of that
/// warm start when it sets passive joints, reached by continuation from home
/// when it sets active joints only.
pub fn start(
    ev: &Evaluator,
    m: &Mechanism,
    home: Vec<f64>,
    from: &[(usize, f64)],
) -> Result<Vec<f64>, Partial> {
    if from.is_empty() {
        return Ok(home);
    }
    let mut warm = home.clone();
    for &(i, v) in from {
        warm[i] = v;
    }
    if from.iter().all(|&(i, _)| m.joints[i].actuated) {
        let active: Vec<(usize, f64)> = from.to_vec();
        return reach(ev, m, &home, &active, false);
    }
    let joints = analysis::Passive::of(m, ev);
    analysis::solve_on_branch(ev, &joints, &warm, None, analysis::BRANCH_MAX_ITERATIONS)
        .map(|(q, _)| q)
        .map_err(|f| {
            let why = match f {
                Failure::BranchChanged { .. } => {
                    "Newton converged on another assembly mode than the one of --from"
                }
                Failure::NoConvergence { .. } => "the loops do not close near --from",
            };
            let residual = f.residual();
            (
                f.q().to_vec(),
                format!(
                    "{why} (residual {residual:.3e}): give --from values closer to an assembled configuration"
                ),
            )
        })
}

/// `q` (closed) with the active joints of `sets` moved to their values, the
/// passive ones followed along the way.
pub fn reach(
    ev: &Evaluator,
    m: &Mechanism,
    q: &[f64],
    sets: &[(usize, f64)],
    from_given: bool,
) -> Result<Vec<f64>, Partial> {
    let origin = if from_given { "--from" } else { "home" };
    let mut target_q = q.to_vec();
    for &(i, v) in sets {
        target_q[i] = v;
    }
    if ev.kinematics.residual.is_empty() {
        // no loops (a serial arm, a tree): every active value is a configuration
        return Ok(target_q);
    }
    let target: Vec<f64> = ev.active.iter().map(|&a| target_q[a]).collect();
    let joints = analysis::Passive::of(m, ev);
    if ev.passive.len() < ev.kinematics.residual.len() {
        // n_p < r: the straight path in the active joints leaves the constraint
        // manifold (C θ̇_a = 0), so one least-squares solve on the start's mode.
        let reference = analysis::passive_jacobian(ev, q);
        return analysis::solve_on_branch(
            ev,
            &joints,
            &target_q,
            Some(&reference),
            analysis::BRANCH_MAX_ITERATIONS,
        )
            .map(|(q, _)| q)
            .map_err(|f| {
                let residual = f.residual();
                let why = match f {
                    Failure::BranchChanged { .. } => format!("converged on another assembly mode than {origin}'s"),
                    Failure::NoConvergence { .. } => "did not converge: these active values may not be consistent with the closures (n_p < r)".to_string(),
                };
                (f.q().to_vec(), format!("the loop-closure solver {why} (residual {residual:.3e})"))
            });
    }
    analysis::continue_to(ev, &joints, q, &target).map(|r| r.q).map_err(|s| {
        let why = if s.jcp_sigma_min < 1e-3 {
            "at an actuator singularity (sigma_min(J_cp) small), where the assembly modes meet: beyond it the loops do not close on this mode"
        } else if s.branch_changed {
            "the next step would change the assembly mode"
        } else {
            "the loops do not close beyond it: these active values may not be reachable on this assembly mode"
        };
        let message = format!(
            "the closure could not be followed from {origin} to these active values: it stopped {:.1}% of the way, at {}, sigma_min(J_cp) = {:.3e}, residual {:.3e}: {why}",
            100.0 * s.fraction,
            names(m, &ev.active, &s.q),
            s.jcp_sigma_min,
            s.residual,
        );
        (s.q, message)
    })
}
