//! The one middle stage between the front end and every back end: mobility
//! (Sec. 2, Definition 1, Assumption 3), the IR and its interpreter, the home
//! configuration assembled (the passive `home` values polished, eq. 5), and
//! the singularity margins there. `generate`, `check`, `eval` and `simulate`
//! all start here, so they agree on what is refused and why.

use crate::analysis::{self, Assembly, Configuration, Evaluator};
use crate::frontend::diagnostic::{Diagnostic, Span};
use crate::model::mobility::Mobility;
use crate::model::Mechanism;

/// A mechanism ready for code generation, analysis or simulation.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The checked mechanism, as the front end read it.
    pub mechanism: Mechanism,
    /// Joint and constraint counts and the class of the mechanism.
    pub mobility: Mobility,
    /// The IR of the kinematics and its interpreter.
    pub evaluator: Evaluator,
    /// The home configuration, assembled.
    pub assembly: Assembly,
    /// Every quantity at the assembled home (poses, Jacobians, J̄, margins).
    pub home: Configuration,
    /// n − rank J_c at home: the instantaneous mobility.
    pub instantaneous_mobility: isize,
    /// Set when polishing moved home to another assembly mode, or far
    /// ([`analysis::continuation::home_moved`]), or when home had to be
    /// mounted with every joint free ([`analysis::mount`], the report of
    /// the branch and the moves): a warning, not a refusal.
    pub home_warning: Option<String>,
}

/// Mobility, IR, assembled home and margins of a checked mechanism, or the
/// positioned reason it cannot be used.
pub fn prepare(m: &Mechanism) -> Result<Prepared, Diagnostic> {
    let mobility = Mobility::of(m);
    if mobility.n_passive > mobility.r {
        let first = m
            .joints
            .iter()
            .find(|j| !j.actuated)
            .map(|j| j.span)
            .unwrap_or_default();
        return Err(Diagnostic::new(
            &m.source,
            first,
            format!(
                "{} passive joints but only {} constraint equations: the active joints do not determine the passive ones (n_a = {} < n_e = {})",
                mobility.n_passive, mobility.r, mobility.n_active, mobility.n_e
            ),
        )
        .with_hint(format!(
            "make {} more joints active (`actuated: true`), or close more loops",
            mobility.n_passive - mobility.r
        )));
    }
    let evaluator =
        Evaluator::new(m).map_err(|e| Diagnostic::new(&m.source, Span::start(), e.0))?;
    let mut mounted = None;
    let assembly = analysis::assemble(&evaluator, &m.home(), &analysis::closure_of_rows(m))
        .or_else(|e| mount_instead(&evaluator, m, e, &mut mounted))
        .map_err(|(e, mount)| {
            let closure = &m.closures[e.closure.min(m.closures.len().saturating_sub(1))];
            let chains: Vec<&str> = closure
                .chains
                .iter()
                .map(|&c| m.chains[c].name.as_str())
                .collect();
            Diagnostic::new(
                &m.source,
                closure.span,
                format!(
                    "the mechanism cannot be assembled near its home: closure of [{}] misses in `{}` by {:.3e} (residual {:.3e} at home, {:.3e} after polishing; mounting with every joint free reached {:.3e} in `{}`)",
                    chains.join(", "),
                    e.worst_row,
                    e.worst_value,
                    e.residual_before,
                    e.residual_after,
                    mount.residual,
                    mount.worst_row,
                ),
            )
            .with_hint(
                "correct the `home` values (they choose the assembly mode), or check the lengths of the chains",
            )
        })?;
    let home = analysis::configuration(&evaluator, m, &assembly.q);
    let instantaneous_mobility = m.joints.len() as isize - home.margins.constraint_rank as isize;
    let home_warning = mounted
        .or_else(|| analysis::continuation::home_moved(&evaluator, m, &m.home(), &assembly.q));
    Ok(Prepared {
        home_warning,
        mechanism: m.clone(),
        mobility,
        evaluator,
        assembly,
        home,
        instantaneous_mobility,
    })
}

/// Where the passive joints cannot close home, the mounting (every joint
/// free, [`analysis::mount`]): its report becomes the home warning, so that
/// the generated `HOME` is the mounted configuration and says so.
fn mount_instead(
    ev: &Evaluator,
    m: &Mechanism,
    e: analysis::AssemblyError,
    report: &mut Option<String>,
) -> Result<Assembly, (analysis::AssemblyError, analysis::MountError)> {
    let mounted = analysis::mount(ev, m, &m.home()).map_err(|f| (e, f))?;
    *report = Some(mounted.report(m));
    Ok(Assembly {
        residual_before: mounted.residual_before,
        residual_after: mounted.residual,
        iterations: 0,
        corrected_active: ev
            .active
            .iter()
            .map(|&a| (a, mounted.moves[a].1, mounted.moves[a].2))
            .filter(|(_, from, to)| from != to)
            .collect(),
        q: mounted.q,
    })
}
