//! The one middle stage between the front end and every back end: mobility
//! (Sec. 2, Definition 1, Assumption 3), the IR and its interpreter, the home
//! configuration assembled (the passive `home` values polished, eq. 5), the
//! constraint structure done exactly on closed configurations near it (the
//! dependent closure rows dropped, idle motions removed by locking a joint:
//! docs/method.md, `analysis::structure`), and the singularity margins there. `generate`, `check`, `eval` and `simulate`
//! all start here, so they agree on what is refused and why.

use crate::analysis::{self, Assembly, AssemblyError, Configuration, Evaluator};
use crate::frontend::diagnostic::{Diagnostic, Span};
use crate::model::mobility::Mobility;
use crate::model::Mechanism;

/// A mechanism ready for code generation, analysis or simulation.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The checked mechanism, as the front end read it, with its dependent
    /// closure rows dropped and its idle motions removed (docs/method.md):
    /// its joints are θ of the evaluator and of the generated code.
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
    /// How the independent closure rows were decided (generic rank, samples);
    /// the kept rows are in `mechanism.closures[..].selection`, the joints
    /// locked to remove idle motions in `mechanism.locked`.
    pub rows: analysis::RowReport,
}

/// Mobility, IR, assembled home and margins of a checked mechanism, or the
/// positioned reason it cannot be used.
pub fn prepare(m: &Mechanism) -> Result<Prepared, Diagnostic> {
    let written = Mobility::of(m);
    let evaluator =
        Evaluator::new(m).map_err(|e| Diagnostic::new(&m.source, Span::start(), e.0))?;
    let rows = analysis::closure_of_rows(m);
    let mut mounted = None;
    let assembly = analysis::assemble(&evaluator, &m.home(), &rows)
        .or_else(|e| mount_instead(&evaluator, m, &rows, e, &mut mounted))
        .map_err(|(e, mount)| {
            if written.n_passive > written.r {
                return under_actuated(m, &written, &[]);
            }
            refusal(m, &evaluator, &rows, &e, &mount)
        })?;
    // Dependent rows dropped, idle motions removed (docs/method.md).
    let structure = analysis::structure::reduce(evaluator, m, assembly)
        .map_err(|e| Diagnostic::new(&m.source, Span::start(), e.0))?;
    let (m, evaluator, assembly) = (
        &structure.mechanism,
        structure.evaluator,
        structure.assembly,
    );
    let mobility = Mobility::of(m);
    if mobility.n_passive > mobility.r {
        let free = analysis::idle::free_motion(&evaluator, m, &assembly.q);
        return Err(under_actuated(m, &mobility, &free));
    }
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
        rows: structure.rows,
    })
}

/// Why the home cannot be assembled, positioned at the closure that misses
/// most: over-actuated for exact assembly when some active joints, made
/// passive, would let the passive solve close it
/// ([`joints_to_free`](analysis::joints_to_free)), else the home or the
/// lengths are off; with what mounting (every joint free) reached.
fn refusal(
    m: &Mechanism,
    ev: &Evaluator,
    rows: &[usize],
    e: &AssemblyError,
    mount: &analysis::MountError,
) -> Diagnostic {
    let closure = &m.closures[e.closure.min(m.closures.len().saturating_sub(1))];
    let chains: Vec<&str> = closure
        .chains
        .iter()
        .map(|&c| m.chains[c].name.as_str())
        .collect();
    let misses = format!(
        "closure of [{}] misses in `{}` by {:.3e} (residual {:.3e} at home, {:.3e} after polishing; mounting with every joint free reached {:.3e} in `{}`)",
        chains.join(", "),
        e.worst_row,
        e.worst_value,
        e.residual_before,
        e.residual_after,
        mount.residual,
        mount.worst_row,
    );
    let diagnostic = |message: String, hint: String| {
        Diagnostic::new(&m.source, closure.span, message).with_hint(hint)
    };
    match over_actuated(m, ev, rows) {
        Some(names) => diagnostic(
            format!(
                "the mechanism is over-actuated for exact assembly: the passive joints cannot move the rows that miss, so only active joints could close them; {misses}"
            ),
            format!(
                "make {names} passive (`actuated: false`): then the passive solve closes the loops at this home (checked); or write active `home` values that close them exactly"
            ),
        ),
        None => diagnostic(
            format!("the mechanism cannot be assembled near its home: {misses}"),
            "correct the `home` values (they choose the assembly mode), or check the lengths of the chains".into(),
        ),
    }
}

/// The active joints that, made passive, let the passive solve close home
/// (a redundant actuator), as a list of names.
fn over_actuated(m: &Mechanism, ev: &Evaluator, rows: &[usize]) -> Option<String> {
    let free = analysis::joints_to_free(m, ev, &m.home(), rows)?;
    let names: Vec<String> = free
        .iter()
        .map(|&j| format!("`{}`", m.joints[j].name))
        .collect();
    Some(names.join(", "))
}

/// Where the passive joints cannot close home, the mounting (every joint
/// free, [`analysis::mount`]): its report becomes the home warning, so that
/// the generated `HOME` is the mounted configuration and says so; where
/// active joints had to move because the mechanism is over-actuated for
/// exact assembly, the warning names the joints to make passive.
fn mount_instead(
    ev: &Evaluator,
    m: &Mechanism,
    rows: &[usize],
    e: analysis::AssemblyError,
    report: &mut Option<String>,
) -> Result<Assembly, (analysis::AssemblyError, analysis::MountError)> {
    let mounted = analysis::mount(ev, m, &m.home()).map_err(|f| (e, f))?;
    let mut text = mounted.report(m);
    if let Some(names) = over_actuated(m, ev, rows) {
        text.push_str(&format!(
            "; the mechanism is over-actuated for exact assembly: make {names} passive (`actuated: false`) to keep the active home values as written"
        ));
    }
    *report = Some(text);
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

/// More passive joints than constraint equations: the active joints do not
/// determine the passive ones; `free` names the joints of the free motion.
fn under_actuated(m: &Mechanism, mobility: &Mobility, free: &[String]) -> Diagnostic {
    let first = m
        .joints
        .iter()
        .find(|j| !j.actuated)
        .map(|j| j.span)
        .unwrap_or_default();
    let mut moving = if free.is_empty() {
        String::new()
    } else {
        format!("; the free motion moves {}", free.join(", "))
    };
    if !m.locked.is_empty() {
        let locked: Vec<&str> = m.locked.iter().map(|l| l.name.as_str()).collect();
        moving += &format!(" (counted with {} locked: idle motions)", locked.join(", "));
    }
    Diagnostic::new(
        &m.source,
        first,
        format!(
            "{} passive joints but only {} constraint equations: the active joints do not determine the passive ones (n_a = {} < n_e = {}){moving}",
            mobility.n_passive, mobility.r, mobility.n_active, mobility.n_e
        ),
    )
    .with_hint(format!(
        "make {} more joints active (`actuated: true`), or close more loops",
        mobility.n_passive - mobility.r
    ))
}
