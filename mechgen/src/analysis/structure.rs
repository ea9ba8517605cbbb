//! The constraint structure done exactly, between assembly and everything
//! else: the dependent closure rows dropped ([`super::rows`]), then the idle
//! motions removed ([`super::idle`]), on closed configurations sampled near
//! the assembled home. A mechanism with neither comes back unchanged.

use super::assembly::Assembly;
use super::evaluate::Evaluator;
use super::rows::{closed_samples, select, RowReport};
use crate::ir::lower::LowerError;
use crate::model::Mechanism;

/// A mechanism with its independent rows and without its idle motions, its
/// interpreter and its assembled home.
pub(crate) struct Structure {
    /// The mechanism: closures with their row selections, locked joints out of θ.
    pub mechanism: Mechanism,
    /// Its interpreter.
    pub evaluator: Evaluator,
    /// The assembled home, over its joints.
    pub assembly: Assembly,
    /// How the rows were decided.
    pub rows: RowReport,
}

/// Drop the dependent rows of `m` and remove its idle motions (`ev` and
/// `assembly`: its interpreter and assembled home, every row written).
pub(crate) fn reduce(
    ev: Evaluator,
    m: &Mechanism,
    assembly: Assembly,
) -> Result<Structure, LowerError> {
    let rows = RowReport {
        generic_rank: ev.kinematics.residual.len(),
        written: ev.kinematics.residual.len(),
        samples: 0,
        warning: None,
    };
    if m.closures.is_empty() {
        return Ok(Structure {
            mechanism: m.clone(),
            evaluator: ev,
            assembly,
            rows,
        });
    }
    let samples = closed_samples(&ev, &assembly.q);
    let (selected, rows) = select(&ev, m, &samples);
    let ev = if selected == *m {
        ev
    } else {
        Evaluator::new(&selected)?
    };
    // Closed for every written row, the samples are closed for the kept ones.
    let (mechanism, evaluator, q) = match super::idle::remove(&ev, &selected, &assembly.q, &samples)
    {
        Some((reduced, q)) => {
            let ev = Evaluator::new(&reduced)?;
            (reduced, ev, q)
        }
        None => (selected, ev, assembly.q.clone()),
    };
    let assembly = remapped(assembly, m, &mechanism, &evaluator, q);
    Ok(Structure {
        mechanism,
        evaluator,
        assembly,
        rows,
    })
}

/// The assembly of `from` over the joints of `to` (some locked), at `q`.
fn remapped(
    a: Assembly,
    from: &Mechanism,
    to: &Mechanism,
    ev: &Evaluator,
    q: Vec<f64>,
) -> Assembly {
    let index = |i: usize| to.joints.iter().position(|j| j.name == from.joints[i].name);
    Assembly {
        residual_after: ev.residual(&q).norm(),
        q,
        corrected_active: a
            .corrected_active
            .iter()
            .filter_map(|&(i, x, y)| index(i).map(|k| (k, x, y)))
            .collect(),
        ..a
    }
}
