//! Is the assembled home an end-effector singularity (paper Sec. 3.1: the
//! task rows of J̄ lose rank) or asks the task for more components than the
//! mechanism can move? `check`'s lint of that name words and positions the
//! answer ([`lints`](super::lints)); this module finds it: the task
//! components that do not move at all, and the active joint whose home, moved
//! a little, restores the rank the most.

use super::{assemble, closure_of_rows, configuration, Evaluator};
use crate::model::{JointKind, Mechanism};

/// σ_min(J̄_task) at or below this fraction of σ_max counts as singular.
pub const SINGULAR_HOME: f64 = 1e-9;
/// The trial step of an active joint's home (radians, or metres times the
/// mechanism's longest translation for a prismatic joint).
pub const TRIAL_STEP: f64 = 0.1;

/// What is wrong with the task at home.
#[derive(Clone, Debug, PartialEq)]
pub enum HomeSingularity {
    /// n_t task components but only `dof` independent velocities of the
    /// end effector (n − rank J_c, at most the active joints that move it):
    /// some component is unreachable.
    TooManyComponents {
        /// The number of independent task velocities the mechanism has.
        dof: usize,
    },
    /// J̄_task is rank-deficient at home.
    Singular {
        /// Its numerical rank (of n_t).
        rank: usize,
        /// σ_min(J̄_task).
        sigma_min: f64,
        /// σ_max(J̄_task).
        sigma_max: f64,
        /// Task components (indices into `m.task`) whose row of J̄ is zero:
        /// no joint velocity moves them at home.
        frozen: Vec<usize>,
        /// The active joint whose home moved by [`TRIAL_STEP`] (the passive
        /// ones re-assembled) raises σ_min the most, or, when no single one
        /// leaves the singularity, every active joint moved together; and
        /// σ_min there. `None` when neither helps.
        remedy: Option<(Vec<usize>, f64)>,
    },
}

/// The singularity of the assembled home `q` of `m`, if it has one; `scale`
/// is the longest translation (for the prismatic trial step).
pub fn home_singularity(
    ev: &Evaluator,
    m: &Mechanism,
    q: &[f64],
    scale: f64,
) -> Option<HomeSingularity> {
    let here = configuration(ev, m, q);
    let reduced = here.reduced.as_ref().ok()?;
    let n_t = m.task.len();
    // n − rank J_c (the instantaneous mobility), and at most the active
    // joints that move the end effector at all (a tree's other branches do not)
    let jbar = &reduced.jbar;
    let tiny = SINGULAR_HOME * jbar.amax();
    let movers = (0..jbar.ncols())
        .filter(|&c| (0..jbar.nrows()).any(|r| jbar[(r, c)].abs() > tiny))
        .count();
    let dof = m
        .joints
        .len()
        .saturating_sub(here.margins.constraint_rank)
        .min(movers);
    if n_t > dof {
        return Some(HomeSingularity::TooManyComponents { dof });
    }
    let sv = &here.margins.jbar_singular_values;
    let (&sigma_max, &sigma_min) = (sv.first()?, sv.last()?);
    if sigma_min > SINGULAR_HOME * sigma_max {
        return None;
    }
    let rank = sv
        .iter()
        .filter(|&&s| s > SINGULAR_HOME * sigma_max)
        .count();
    let frozen = m
        .task
        .iter()
        .enumerate()
        .filter(|&(_, &row)| {
            (0..jbar.ncols()).all(|c| jbar[(row, c)].abs() <= SINGULAR_HOME * sigma_max)
        })
        .map(|(k, _)| k)
        .collect();
    let rows = closure_of_rows(m);
    let regular = |s: f64| s > SINGULAR_HOME * sigma_max;
    // σ_min with the homes of `joints` moved by one trial step each (the
    // passive joints re-assembled), if that assembles
    let trial = |joints: &[usize]| {
        let mut moved = q.to_vec();
        for &a in joints {
            moved[a] += match m.joints[a].kind {
                JointKind::Revolute => TRIAL_STEP,
                JointKind::Prismatic => TRIAL_STEP * scale,
            };
        }
        let there = assemble(ev, &moved, &rows).ok()?;
        let sv = configuration(ev, m, &there.q).margins.jbar_singular_values;
        Some(sv.last().copied().unwrap_or(0.0))
    };
    let single = ev
        .active
        .iter()
        .filter_map(|&a| Some((vec![a], trial(&[a])?)))
        .filter(|&(_, s)| regular(s))
        .max_by(|x, y| x.1.total_cmp(&y.1));
    let remedy = single.or_else(|| {
        let every = ev.active.clone();
        let s = trial(&every)?;
        regular(s).then_some((every, s))
    });
    Some(HomeSingularity::Singular {
        rank,
        sigma_min,
        sigma_max,
        frozen,
        remedy,
    })
}
