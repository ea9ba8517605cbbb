//! Branch-preserving loop-closure solves through the interpreter, and
//! continuation: reaching a far configuration from a solved one (home) by
//! path-following in the active joints, never by one jump.
//!
//! The corrector is the runtime's Newton, the one closure solver
//! (`mechgen_runtime::solve_closure_slice`, which the generated
//! `solve_closure` calls too) on the interpreter's residual and J_cp: steps of at most [`MAX_STEP`] per joint, revolute joints
//! wrapped to within π of the warm start, and the branch invariant after
//! the solve against J_ref, J_cp at the configuration the step starts from:
//! for n_p = r the sign of the determinant of every diagonal block of J_cp's
//! block-triangular form (one per loop solved in sequence; each changes only
//! through an actuator singularity, where assembly modes meet), for n_p < r
//! sign det(J_refᵀ J_cp) > 0. The path ([`continue_to`]) moves the active joints along the
//! straight line to the target in steps of at most [`MAX_ACTIVE_STEP`],
//! predicts the passive joints with the tangent −J_cp⁺ J_ca Δθ_a (eq. 7),
//! corrects, and halves the step when the corrector fails or the branch
//! changes, down to [`MIN_FRACTION`] of the way.

use super::dense::Dense;
use super::evaluate::{columns, Evaluator};
use crate::model::{JointKind, Mechanism};
use mechgen_runtime::{NewtonWork, PassiveSlices, Reference, Singular, SolveError, SolveOptions};

/// The most a joint moves in one Newton step (radians or metres).
pub const MAX_STEP: f64 = 0.5;
/// The largest step of the active joints along the path (radians or metres).
pub const MAX_ACTIVE_STEP: f64 = 0.05;
/// The smallest path step, as a fraction of the whole way, before giving up.
pub const MIN_FRACTION: f64 = 1e-7;
/// The residual a corrector must reach.
pub const TOLERANCE: f64 = 1e-12;
/// Newton steps of a standalone solve ([`solve_on_branch`]).
pub const MAX_ITERATIONS: usize = 50;
/// Newton steps of the corrector after the tangent predictor: it converges
/// quadratically from there, so more steps mean the path step is too long.
const CORRECTOR_ITERATIONS: usize = 8;
/// The most path steps (the halving bound makes the count finite anyway).
const MAX_PATH_STEPS: usize = 200_000;

/// Why a branch-preserving solve failed.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// Newton could not reach the tolerance; `q` is the best point reached.
    NoConvergence {
        /// The best configuration reached.
        q: Vec<f64>,
        /// max |c(θ)| there.
        residual: f64,
    },
    /// It converged, on another assembly mode (the invariant changed sign).
    BranchChanged {
        /// The configuration reached.
        q: Vec<f64>,
        /// max |c(θ)| there.
        residual: f64,
    },
}

impl Failure {
    /// The configuration reached (the best one when Newton did not converge).
    pub fn q(&self) -> &[f64] {
        match self {
            Failure::NoConvergence { q, .. } | Failure::BranchChanged { q, .. } => q,
        }
    }
    /// max |c(θ)| there.
    pub fn residual(&self) -> f64 {
        match self {
            Failure::NoConvergence { residual, .. } | Failure::BranchChanged { residual, .. } => {
                *residual
            }
        }
    }
}

/// What the solves know of the joints: which are angles (wrapped within π
/// of the warm start), and the diagonal blocks of J_cp (rows and passive
/// columns, as in the generated `PASSIVE_JOINTS`).
#[derive(Clone, Debug, PartialEq)]
pub struct Passive {
    /// Per joint of θ.
    pub revolute: Vec<bool>,
    /// Per constraint row: its diagonal block of J_cp.
    pub row_block: Vec<usize>,
    /// Per passive column: its diagonal block of J_cp.
    pub column_block: Vec<usize>,
}

impl Passive {
    /// The joints of `m` as the solves see them.
    pub fn of(m: &Mechanism, ev: &Evaluator) -> Passive {
        let np = ev.passive.len();
        let r = ev.kinematics.residual.len();
        let (row_block, column_block) =
            crate::codegen::blocks::of_passive(&ev.kinematics, &ev.passive)
                .unwrap_or_else(|| (vec![0; r], vec![0; np]));
        Passive {
            revolute: m
                .joints
                .iter()
                .map(|j| j.kind == JointKind::Revolute)
                .collect(),
            row_block,
            column_block,
        }
    }

    /// Whether J_cp at a solution is on the mode of J_cp at a reference:
    /// the runtime's branch invariant ([`mechgen_runtime::same_branch_slice`]),
    /// per diagonal block of J_cp, or det(J_refᵀ J_cp) when n_p < r.
    pub fn same_mode(&self, reference: &Dense, jcp: &Dense) -> bool {
        let (r, np) = (jcp.nrows(), jcp.ncols());
        let revolute = vec![false; np];
        let mut square = vec![0.0; np * np];
        mechgen_runtime::same_branch_slice(
            reference.as_slice(),
            jcp.as_slice(),
            np,
            r,
            self.slices(&revolute),
            &mut square,
        )
        .is_ok()
    }

    /// The runtime's description of the passive joints, with `revolute` one
    /// entry per passive joint.
    fn slices<'a>(&'a self, revolute: &'a [bool]) -> PassiveSlices<'a> {
        PassiveSlices {
            revolute,
            column_block: &self.column_block,
            row_block: &self.row_block,
        }
    }
}

/// J_cp at θ.
pub fn passive_jacobian(ev: &Evaluator, q: &[f64]) -> Dense {
    columns(&ev.constraint_jacobian(q), &ev.passive)
}

/// The passive joints of `warm` solved for its active ones, on the mode of
/// `reference` (a J_cp; `None`: the warm start's own), by the runtime's
/// closure solver ([`mechgen_runtime::solve_closure_slice`]) with a
/// residual and J_cp evaluated by the interpreter.
pub fn solve_on_branch(
    ev: &Evaluator,
    joints: &Passive,
    warm: &[f64],
    reference: Option<&Dense>,
    max_iterations: usize,
) -> Result<(Vec<f64>, f64), Failure> {
    let passive = &ev.passive;
    let (np, r) = (passive.len(), ev.kinematics.residual.len());
    let own;
    let reference = match reference {
        Some(j) => j,
        None => {
            own = passive_jacobian(ev, warm);
            &own
        }
    };
    let with_passive = |theta: &[f64]| {
        let mut q = warm.to_vec();
        for (&p, &t) in passive.iter().zip(theta) {
            q[p] = t;
        }
        q
    };
    let evaluate = |theta: &[f64], c: &mut [f64], j: &mut [f64]| {
        let q = with_passive(theta);
        c.copy_from_slice(ev.residual(&q).as_slice());
        j.copy_from_slice(passive_jacobian(ev, &q).as_slice());
    };
    let revolute: Vec<bool> = passive.iter().map(|&p| joints.revolute[p]).collect();
    let mut theta: Vec<f64> = passive.iter().map(|&p| warm[p]).collect();
    let [mut c, mut trial_c] = [(); 2].map(|()| vec![0.0; r]);
    let [mut jac, mut ref_jac, mut trial_jac] = [(); 3].map(|()| vec![0.0; r * np]);
    let [mut trial, mut delta, mut warm_p] = [(); 3].map(|()| vec![0.0; np]);
    let mut square = vec![0.0; np * np];
    let options = SolveOptions {
        max_iterations: u32::try_from(max_iterations).unwrap_or(u32::MAX),
        tolerance: TOLERANCE,
        max_step: MAX_STEP,
    };
    let solved = mechgen_runtime::solve_closure_slice(
        evaluate,
        dense_step,
        &mut theta,
        np,
        r,
        joints.slices(&revolute),
        Reference::Given(reference.as_slice()),
        &options,
        NewtonWork {
            residual: &mut c,
            jacobian: &mut jac,
            reference: &mut ref_jac,
            trial: &mut trial,
            trial_residual: &mut trial_c,
            trial_jacobian: &mut trial_jac,
            step: &mut delta,
            warm_start: &mut warm_p,
            square: &mut square,
        },
    );
    let q = with_passive(&theta);
    match solved {
        Ok(s) => Ok((q, s.residual)),
        Err(SolveError::BranchChanged { residual, .. }) => {
            Err(Failure::BranchChanged { q, residual })
        }
        Err(_) => {
            let residual = ev.residual(&q).norm();
            Err(Failure::NoConvergence { q, residual })
        }
    }
}

/// The runtime solver's step Δ with J_cp Δ = −c, by [`newton_step`].
fn dense_step(j: &[f64], c: &[f64], delta: &mut [f64]) -> Result<(), Singular<f64>> {
    let (np, r) = (delta.len(), c.len());
    let j = Dense::from_fn(r, np, |i, k| j[i * np + k]);
    delta.copy_from_slice(&newton_step(&j, &Dense::column(c.to_vec()))?);
    Ok(())
}

/// Δ with J_cp Δ = −c (least squares when n_p < r), as the runtime's
/// `solve_closure` steps: LU when square, Householder QR when tall; an error
/// when their pivot test finds J_cp singular (`|p| ≤ r·ε·scale`,
/// [`mechgen_runtime::rank_tolerance`]).
fn newton_step(j: &Dense, c: &Dense) -> Result<Vec<f64>, Singular<f64>> {
    let minus_c = Dense::column(c.iter().map(|v| -v).collect());
    let step = if j.is_square() {
        j.lu_solve(&minus_c)
    } else {
        j.qr_solve(&minus_c)
    };
    step.map(|x| x.as_slice().to_vec())
}

/// A configuration reached by continuation.
#[derive(Clone, Debug, PartialEq)]
pub struct Reached {
    /// The configuration reached.
    pub q: Vec<f64>,
    /// max |c(θ)| there.
    pub residual: f64,
    /// Path steps accepted.
    pub steps: usize,
}

/// The path stopped before the target.
#[derive(Clone, Debug, PartialEq)]
pub struct Stopped {
    /// The last configuration reached on the branch (closed, on the path).
    pub q: Vec<f64>,
    /// Its residual (the one every message and JSON report).
    pub residual: f64,
    /// How far along the way it got (0 = the start, 1 = the target).
    pub fraction: f64,
    /// σ_min(J_cp) there: small at an actuator singularity.
    pub jcp_sigma_min: f64,
    /// The last failure seen: the corrector's residual and whether it was a
    /// change of mode.
    pub branch_changed: bool,
}

/// From `start` (closed, on the wanted mode) to the active values `target`
/// (one per active joint) along the straight line in the active joints.
pub fn continue_to(
    ev: &Evaluator,
    joints: &Passive,
    start: &[f64],
    target: &[f64],
) -> Result<Reached, Stopped> {
    let from: Vec<f64> = ev.active.iter().map(|&a| start[a]).collect();
    let span = from
        .iter()
        .zip(target)
        .map(|(a, b)| (b - a).abs())
        .fold(0.0, f64::max);
    let h_max = if span > MAX_ACTIVE_STEP {
        MAX_ACTIVE_STEP / span
    } else {
        1.0
    };
    let mut q = start.to_vec();
    let mut s = 0.0;
    let mut h = h_max;
    let mut steps = 0;
    let mut branch_changed = false;
    let at = |s: f64| -> Vec<f64> {
        from.iter()
            .zip(target)
            .map(|(a, b)| if s >= 1.0 { *b } else { a + s * (b - a) })
            .collect()
    };
    let mut jc = ev.constraint_jacobian(&q);
    while s < 1.0 && steps < MAX_PATH_STEPS {
        let next = (s + h).min(1.0);
        let reference = columns(&jc, &ev.passive);
        let predicted = predict(ev, &q, &jc, &reference, &at(next));
        match solve_on_branch(
            ev,
            joints,
            &predicted,
            Some(&reference),
            CORRECTOR_ITERATIONS,
        ) {
            Ok((solved, _)) => {
                q = solved;
                s = next;
                if s < 1.0 {
                    jc = ev.constraint_jacobian(&q);
                }
                steps += 1;
                h = (2.0 * h).min(h_max);
            }
            Err(f) => {
                branch_changed = matches!(f, Failure::BranchChanged { .. });
                h /= 2.0;
                if h < MIN_FRACTION {
                    break;
                }
            }
        }
    }
    let residual = ev.residual(&q).norm();
    if s >= 1.0 {
        Ok(Reached { q, residual, steps })
    } else {
        let jcp = passive_jacobian(ev, &q);
        let jcp_sigma_min = if jcp.ncols() == 0 {
            f64::INFINITY
        } else {
            jcp.singular_values().last().copied().unwrap_or(0.0)
        };
        Err(Stopped {
            q,
            residual,
            fraction: s,
            jcp_sigma_min,
            branch_changed,
        })
    }
}

/// θ with the active joints at `active` and the passive ones moved along the
/// tangent of the closure, Δθ_p = −J_cp⁺ J_ca Δθ_a (eq. 7).
fn predict(ev: &Evaluator, q: &[f64], jc: &Dense, jcp: &Dense, active: &[f64]) -> Vec<f64> {
    let mut out = q.to_vec();
    let da: Vec<f64> = ev
        .active
        .iter()
        .zip(active)
        .map(|(&a, &v)| v - q[a])
        .collect();
    for (&a, &v) in ev.active.iter().zip(active) {
        out[a] = v;
    }
    if jcp.ncols() == 0 {
        return out;
    }
    // J_cp Δθ_p = −J_ca Δθ_a: the Newton step of the residual J_ca Δθ_a.
    let jca_da = Dense::column(columns(jc, &ev.active).mul_vec(&da));
    if let Ok(dp) = newton_step(jcp, &jca_da) {
        if dp.iter().all(|v| v.is_finite()) {
            for (k, &p) in ev.passive.iter().enumerate() {
                out[p] += dp[k];
            }
        }
    }
    out
}

/// A move of a passive joint this large (radians or metres) by the polishing
/// of home is reported by `check`.
pub const HOME_MOVE_WARNING: f64 = 0.2;

/// Why the polished home may not be the configuration the file meant: it is
/// on another assembly mode than the written home (the branch invariant of
/// J_cp changed sign), or a passive joint moved by more than
/// `HOME_MOVE_WARNING` (0.2 rad or m). `None` when neither.
pub fn home_moved(
    ev: &Evaluator,
    m: &Mechanism,
    written: &[f64],
    polished: &[f64],
) -> Option<String> {
    if ev.passive.is_empty() {
        return None;
    }
    let (worst, moved) = ev
        .passive
        .iter()
        .map(|&p| (p, (polished[p] - written[p]).abs()))
        .fold((ev.passive[0], 0.0), |a, b| if b.1 > a.1 { b } else { a });
    let same_mode = Passive::of(m, ev).same_mode(
        &passive_jacobian(ev, written),
        &passive_jacobian(ev, polished),
    );
    if !same_mode {
        Some(format!(
            "polishing moved home to another assembly mode (det J_cp changed sign; `{}` moved by {moved:.3e}): the written `home` values are closer to a singularity than to an assembled configuration; write the passive values of the mode you mean",
            m.joints[worst].name
        ))
    } else if moved > HOME_MOVE_WARNING {
        Some(format!(
            "polishing moved `{}` by {moved:.3e} (more than {HOME_MOVE_WARNING}): check that the assembled home is the assembly mode you mean",
            m.joints[worst].name
        ))
    } else {
        None
    }
}
