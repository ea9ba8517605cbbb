//! Branch-preserving loop-closure solves through the interpreter, and
//! continuation: reaching a far configuration from a solved one (home) by
//! path-following in the active joints, never by one jump.
//!
//! The corrector is the runtime's Newton (`mechgen_runtime::newton`) on
//! dynamic sizes: steps of at most [`MAX_STEP`] per joint, revolute joints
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
const MAX_BACKTRACKS: usize = 8;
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

    /// The branch invariant between J_cp at a reference and at a solution:
    /// the smallest over the blocks of det(B_ref) · det(B), or
    /// det(J_refᵀ J_cp) when n_p < r; positive on the reference's mode.
    pub fn invariant(&self, reference: &Dense, jcp: &Dense) -> f64 {
        let n = jcp.ncols();
        if n == 0 {
            return 1.0;
        }
        if jcp.nrows() != n {
            return (&reference.transpose() * jcp).determinant();
        }
        let block = |j: &Dense, b: usize| -> f64 {
            let rows: Vec<usize> = (0..n).filter(|&i| self.row_block[i] == b).collect();
            let cols: Vec<usize> = (0..n).filter(|&k| self.column_block[k] == b).collect();
            Dense::from_fn(rows.len(), cols.len(), |i, k| j[(rows[i], cols[k])]).determinant()
        };
        (0..n)
            .filter(|b| self.column_block.contains(b))
            .map(|b| block(reference, b) * block(jcp, b))
            .fold(f64::INFINITY, f64::min)
    }
}

/// J_cp at θ.
pub fn passive_jacobian(ev: &Evaluator, q: &[f64]) -> Dense {
    columns(&ev.constraint_jacobian(q), &ev.passive)
}

/// The passive joints of `warm` solved for its active ones, on the mode of
/// `reference` (a J_cp; `None`: the warm start's own).
pub fn solve_on_branch(
    ev: &Evaluator,
    joints: &Passive,
    warm: &[f64],
    reference: Option<&Dense>,
    max_iterations: usize,
) -> Result<(Vec<f64>, f64), Failure> {
    let passive = &ev.passive;
    let own;
    let reference = match reference {
        Some(r) => r,
        None => {
            own = passive_jacobian(ev, warm);
            &own
        }
    };
    let mut q = warm.to_vec();
    let mut c = ev.residual(&q);
    let mut res = c.norm();
    for _ in 0..max_iterations {
        if res <= TOLERANCE || !res.is_finite() {
            break;
        }
        let j = passive_jacobian(ev, &q);
        let Some(mut delta) = newton_step(&j, &c) else {
            break;
        };
        let largest = delta.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if largest > MAX_STEP {
            delta.iter_mut().for_each(|v| *v *= MAX_STEP / largest);
        }
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..=MAX_BACKTRACKS {
            let mut trial = q.clone();
            for (k, &p) in passive.iter().enumerate() {
                trial[p] = wrap_near(trial[p] + lambda * delta[k], warm[p], joints.revolute[p]);
            }
            let ct = ev.residual(&trial);
            let rt = ct.norm();
            if rt < res {
                (q, c, res) = (trial, ct, rt);
                accepted = true;
                break;
            }
            lambda /= 2.0;
        }
        if !accepted {
            break;
        }
    }
    if res > TOLERANCE || !res.is_finite() {
        return Err(Failure::NoConvergence { q, residual: res });
    }
    if joints.invariant(reference, &passive_jacobian(ev, &q)) > 0.0 {
        Ok((q, res))
    } else {
        Err(Failure::BranchChanged { q, residual: res })
    }
}

/// Δ with J_cp Δ = −c (least squares when n_p < r), as the runtime's
/// `solve_closure` steps: LU when square, Householder QR when tall; `None`
/// when their pivot test finds J_cp singular (`|p| ≤ r·ε·scale`,
/// [`mechgen_runtime::rank_tolerance`]).
fn newton_step(j: &Dense, c: &Dense) -> Option<Vec<f64>> {
    if j.ncols() == 0 || j.ncols() > j.nrows() {
        return None;
    }
    let minus_c = Dense::column(c.iter().map(|v| -v).collect());
    let step = if j.is_square() {
        j.lu_solve(&minus_c)
    } else {
        j.qr_solve(&minus_c)
    };
    step.ok().map(|x| x.as_slice().to_vec())
}

/// `v` moved by a multiple of 2π to within π of `reference` when `revolute`.
fn wrap_near(v: f64, reference: f64, revolute: bool) -> f64 {
    let d = v - reference;
    if revolute && d.abs() > std::f64::consts::PI {
        reference + d.sin().atan2(d.cos())
    } else {
        v
    }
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
    if let Some(dp) = newton_step(jcp, &jca_da) {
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
    let invariant = Passive::of(m, ev).invariant(
        &passive_jacobian(ev, written),
        &passive_jacobian(ev, polished),
    );
    if invariant <= 0.0 {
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
