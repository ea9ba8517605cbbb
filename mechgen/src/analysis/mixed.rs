//! The closed form of part of a mechanism (paper Remark 2 where only some
//! loops have one): the dyads that the recogniser solves in sequence from the
//! active joints, and the loops and passive joints left to Newton.
//!
//! A dyad's loop has only the active joints and earlier dyads' joints besides
//! its own, so the rows of the closed-form loops do not depend on the joints
//! left to Newton: ordered [closed form; Newton], J_cp is block lower
//! triangular, det J_cp = det J_cp,cf · det J_cp,N, and the Newton block is
//! a square system of its own once the dyads' joints are substituted.

use super::assur::{ClosedForm, LoopMethod};
use crate::model::Mechanism;

/// The partial closed form and what is left to Newton.
#[derive(Clone, Debug)]
pub struct Mixed {
    /// The dyads' closed form: `closed_form.passive[k]` is joint `solved[k]`.
    pub closed_form: ClosedForm,
    /// The passive joints the dyads give, in the order of [`Mechanism::passive`].
    pub solved: Vec<usize>,
    /// The passive joints left to Newton, in the same order.
    pub newton: Vec<usize>,
    /// The constraint rows of the loops left to Newton, ascending.
    pub rows: Vec<usize>,
}

/// The split, when some dyads have a closed form and the loops left to Newton
/// have as many rows as unknown joints (else the whole closure keeps Newton).
pub(super) fn split(
    m: &Mechanism,
    loops: &[LoopMethod],
    solved: Vec<usize>,
    closed_form: ClosedForm,
) -> Option<Mixed> {
    if closed_form.dyads.is_empty() {
        return None;
    }
    let newton: Vec<usize> = m
        .passive()
        .into_iter()
        .filter(|p| !solved.contains(p))
        .collect();
    let rows: Vec<usize> = super::closure_of_rows(m)
        .into_iter()
        .enumerate()
        .filter(|&(_, ci)| matches!(loops[ci], LoopMethod::Newton(_)))
        .map(|(row, _)| row)
        .collect();
    (!newton.is_empty() && rows.len() == newton.len()).then_some(Mixed {
        closed_form,
        solved,
        newton,
        rows,
    })
}

/// Why a mechanism with some closed-form loops keeps Newton for all of them,
/// or None when [`split`] applies.
pub fn why_not(m: &Mechanism, loops: &[LoopMethod], mixed: &Option<Mixed>) -> Option<String> {
    let some = loops.iter().any(|l| matches!(l, LoopMethod::ClosedForm(_)));
    (some && mixed.is_none()).then(|| {
        let rows = super::closure_of_rows(m)
            .into_iter()
            .filter(|&ci| matches!(loops[ci], LoopMethod::Newton(_)))
            .count();
        format!("the loops left to Newton have {rows} rows, not one per joint left: the closed form is not split off")
    })
}
