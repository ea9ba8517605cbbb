//! The `loops` section of `mechgen check`: per loop, the method the generated
//! code closes it with (closed form of Remark 2, a dyad with home's branch,
//! or Newton) and why.

use super::assur::{ClosedForm, LoopMethod};
use crate::model::Mechanism;
use std::fmt::Write;

/// The section's lines, for the assembled home `q`.
pub fn loops_text(m: &Mechanism, q: &[f64]) -> String {
    let r = super::assur::recognise(m, q);
    let mut s = String::new();
    for (i, (closure, method)) in m.closures.iter().zip(&r.loops).enumerate() {
        let chains: Vec<&str> = closure
            .chains
            .iter()
            .map(|&c| m.chains[c].name.as_str())
            .collect();
        let names = |joints: &[usize]| -> String {
            let names: Vec<&str> = joints.iter().map(|&j| m.joints[j].name.as_str()).collect();
            names.join(", ")
        };
        let what = match (method, &r.closed_form, &r.mixed) {
            (LoopMethod::ClosedForm(_), Some(cf), _) => format!(
                "closed form, {} (solve_closure_closed_form, with the pose and J_bar in closed_form_pose_and_reduced_jacobian; Newton in solve_closure beside it, checked against BRANCH)",
                steps(m, cf, i)
            ),
            (LoopMethod::ClosedForm(_), None, Some(mixed)) => format!(
                "closed form, {} (solve_closure_mixed, then Newton over {} for the other loops; Newton over every passive joint in solve_closure beside it)",
                steps(m, &mixed.closed_form, i),
                names(&mixed.newton)
            ),
            (LoopMethod::ClosedForm(_), None, None) => format!(
                "Newton: this loop has a closed form, but {}",
                super::mixed::why_not(m, &r).unwrap_or_default()
            ),
            (LoopMethod::Newton(why), _, Some(mixed)) => format!(
                "Newton over {} in solve_closure_mixed, the closed form's {} substituted (home's sign of det J_cp of these rows and joints: NEWTON_BRANCH): {why}",
                names(&mixed.newton),
                names(&mixed.solved)
            ),
            (LoopMethod::Newton(why), _, None) => format!("Newton: {why}"),
        };
        let label = if i == 0 {
            "  loops     "
        } else {
            "            "
        };
        let _ = writeln!(s, "{label}{}: {what}", chains.join("-"));
    }
    if super::platform::recognise(m).is_some() {
        let _ = writeln!(
            s,
            "            inverse kinematics in closed form: leg lengths and inverse Jacobian from the platform pose (inverse_kinematics, inverse_kinematics_and_jacobian)"
        );
    } else if let Some(ik) = super::revolute_legs::recognise(m, q) {
        let branches: Vec<&str> = ik
            .home_plus
            .iter()
            .map(|&p| if p { "Plus" } else { "Minus" })
            .collect();
        let _ = writeln!(
            s,
            "            inverse kinematics in closed form: per leg the active angle by a rotation to a distance (Paden-Kahan subproblem 3), home on branches [{}] (IK_BRANCH), and the inverse Jacobian from the forearm directions (inverse_kinematics, inverse_kinematics_and_jacobian)",
            branches.join(", ")
        );
    }
    s
}

/// The dyads of closed form `cf` that close loop `i` (a spatial loop has two
/// steps), each with its kind, joints and home's branch.
fn steps(m: &Mechanism, cf: &ClosedForm, i: usize) -> String {
    let steps: Vec<String> = cf
        .dyads
        .iter()
        .enumerate()
        .filter(|(_, d)| d.closure == i)
        .map(|(k, dyad)| {
            let joints: Vec<&str> = dyad
                .joints
                .iter()
                .map(|&j| m.joints[j].name.as_str())
                .collect();
            let branch = match (dyad.kind.has_branch(), dyad.home_plus) {
                (false, _) => "one solution, no branch",
                (true, true) => "home on branch Plus",
                (true, false) => "home on branch Minus",
            };
            format!(
                "dyad {} ({}: {}), {branch}",
                k + 1,
                dyad.kind.describe(),
                joints.join(", ")
            )
        })
        .collect();
    steps.join(", then ")
}
