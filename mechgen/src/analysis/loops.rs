//! The `loops` section of `mechgen check`: per loop, the method the generated
//! code closes it with (closed form of Remark 2, a dyad with home's branch,
//! or Newton) and why.

use super::assur::LoopMethod;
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
        let what = match (method, &r.closed_form) {
            (LoopMethod::ClosedForm(d), Some(cf)) => {
                let dyad = &cf.dyads[*d];
                let joints: Vec<&str> = dyad.joints.iter().map(|&j| m.joints[j].name.as_str()).collect();
                format!(
                    "closed form, dyad {} ({}: {}), home on branch {} (solve_closure_closed_form; Newton in solve_closure beside it)",
                    d + 1,
                    dyad.kind.describe(),
                    joints.join(", "),
                    if dyad.home_plus { "Plus" } else { "Minus" }
                )
            }
            (LoopMethod::ClosedForm(_), None) => {
                "Newton: this loop has a closed form, but another has not (the closed form is generated when every loop has one)".into()
            }
            (LoopMethod::Newton(why), _) => format!("Newton: {why}"),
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
    }
    s
}
