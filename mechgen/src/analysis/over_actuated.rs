//! A home that only active joints can close: the closure rows that still
//! miss after the passive solve (c(θ) = 0 over θ_p, eq. 5) are rows the
//! passive joints do not move, so with the active values as written the
//! mechanism is over-actuated for exact assembly. Which active joints, made
//! passive, would let the passive solve close it: the ones with non-zero
//! columns of J_c in the missing rows, taken while they raise the rank of
//! J_cp, until it reaches rank J_c, and checked by assembling again.

use super::assembly::{assemble, levenberg_marquardt, ASSEMBLED};
use super::singularity::rank;
use super::Evaluator;
use crate::model::Mechanism;

/// The active joints (indices into `m.joints`, in the order chosen) that,
/// made passive, let the home `home` of `m` be assembled; `None` when the
/// passive joints are not the trouble or no such choice closes the loops.
/// `closure_of_row` as for [`assemble`].
pub fn joints_to_free(
    m: &Mechanism,
    ev: &Evaluator,
    home: &[f64],
    closure_of_row: &[usize],
) -> Option<Vec<usize>> {
    let mut q = home.to_vec();
    if !ev.passive.is_empty() {
        levenberg_marquardt(ev, &mut q, &ev.passive.clone(), &[]);
    }
    let c = ev.residual(&q);
    let jc = ev.constraint_jacobian(&q);
    let missing: Vec<usize> = (0..c.nrows())
        .filter(|&i| c[(i, 0)].abs() > ASSEMBLED)
        .collect();
    let tiny = 1e-9 * jc.amax();
    // the active joints that move the missing rows, the strongest first
    let mut candidates: Vec<(usize, f64)> = ev
        .active
        .iter()
        .map(|&a| {
            (
                a,
                missing
                    .iter()
                    .map(|&i| jc[(i, a)].abs())
                    .fold(0.0, f64::max),
            )
        })
        .filter(|&(_, w)| w > tiny)
        .collect();
    candidates.sort_by(|x, y| y.1.total_cmp(&x.1));
    let target = rank(&jc);
    let mut free = ev.passive.clone();
    let mut freed = Vec::new();
    for (a, _) in candidates {
        if rank(&jc.columns(&free)) >= target {
            break;
        }
        let mut with = free.clone();
        with.push(a);
        if rank(&jc.columns(&with)) > rank(&jc.columns(&free)) {
            free = with;
            freed.push(a);
        }
    }
    if freed.is_empty() {
        return None;
    }
    let mut passive = m.clone();
    for &a in &freed {
        passive.joints[a].actuated = false;
    }
    let ev = Evaluator::new(&passive).ok()?;
    assemble(&ev, home, closure_of_row).ok().map(|_| freed)
}
