//! Branch-preserving loop-closure solves through the interpreter, and
//! continuation: reaching a far configuration from a solved one (home) by
//! path-following in the active joints, never by one jump.
//!
//! The corrector is the runtime's Newton (`mechgen_runtime::newton`) on
//! dynamic sizes: steps of at most [`MAX_STEP`] per joint, revolute joints
//! wrapped to within π of the warm start, and the branch invariant
//! sign det(J_refᵀ J_cp) > 0 after the solve, where J_ref is J_cp at the
//! configuration the step starts from (for n_p = r: the sign of det J_cp is
//! kept; it changes only through an actuator singularity, where assembly
//! modes meet). The path ([`continue_to`]) moves the active joints along the
//! straight line to the target in steps of at most [`MAX_ACTIVE_STEP`],
//! predicts the passive joints with the tangent −J_cp⁺ J_ca Δθ_a (eq. 7),
//! corrects, and halves the step when the corrector fails or the branch
//! changes, down to [`MIN_FRACTION`] of the way.

use super::evaluate::{columns, Evaluator};
use crate::model::{JointKind, Mechanism};
use nalgebra::{DMatrix, DVector};

/// The most a joint moves in one Newton step (radians or metres).
pub const MAX_STEP: f64 = 0.5;
/// The largest step of the active joints along the path (radians or metres).
pub const MAX_ACTIVE_STEP: f64 = 0.05;
/// The smallest path step, as a fraction of the whole way, before giving up.
pub const MIN_FRACTION: f64 = 1e-7;
/// The residual a corrector must reach.
pub const TOLERANCE: f64 = 1e-12;
const MAX_ITERATIONS: usize = 50;
const MAX_BACKTRACKS: usize = 8;
/// The most path steps (the halving bound makes the count finite anyway).
const MAX_PATH_STEPS: usize = 200_000;

/// Why a branch-preserving solve failed.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// Newton could not reach the tolerance; `q` is the best point reached.
    NoConvergence { q: Vec<f64>, residual: f64 },
    /// It converged, on another assembly mode (the invariant changed sign).
    BranchChanged { q: Vec<f64>, residual: f64 },
}

impl Failure {
    pub fn q(&self) -> &[f64] {
        match self {
            Failure::NoConvergence { q, .. } | Failure::BranchChanged { q, .. } => q,
        }
    }
    pub fn residual(&self) -> f64 {
        match self {
            Failure::NoConvergence { residual, .. } | Failure::BranchChanged { residual, .. } => {
                *residual
            }
        }
    }
}

/// Which joints of θ are angles (wrapped within π of the warm start).
pub fn revolute_mask(m: &Mechanism) -> Vec<bool> {
    m.joints
        .iter()
        .map(|j| j.kind == JointKind::Revolute)
        .collect()
}

/// J_cp at θ.
pub fn passive_jacobian(ev: &Evaluator, q: &[f64]) -> DMatrix<f64> {
    columns(&ev.constraint_jacobian(q), &ev.passive)
}

/// The branch invariant between J_cp at a reference and at a solution:
/// det(J_refᵀ J_cp), positive on the reference's assembly mode (= det J_ref ·
/// det J_cp when n_p = r).
pub fn branch_invariant(reference: &DMatrix<f64>, jcp: &DMatrix<f64>) -> f64 {
    if reference.ncols() == 0 {
        return 1.0;
    }
    (reference.transpose() * jcp).determinant()
}

/// The sign of det J_cp at θ (n_p = r), or 0 when it is not square or singular.
pub fn det_sign(ev: &Evaluator, q: &[f64]) -> f64 {
    let j = passive_jacobian(ev, q);
    if j.nrows() != j.ncols() || j.ncols() == 0 {
        return 0.0;
    }
    let d = j.determinant();
    if d == 0.0 || !d.is_finite() {
        0.0
    } else {
        d.signum()
    }
}

/// The passive joints of `warm` solved for its active ones, on the mode of
/// `reference` (a J_cp; `None`: the warm start's own).
pub fn solve_on_branch(
    ev: &Evaluator,
    revolute: &[bool],
    warm: &[f64],
    reference: Option<&DMatrix<f64>>,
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
    for _ in 0..MAX_ITERATIONS {
        if res <= TOLERANCE || !res.is_finite() {
            break;
        }
        let j = passive_jacobian(ev, &q);
        let Some(mut delta) = newton_step(&j, &c) else {
            break;
        };
        let largest = delta.amax();
        if largest > MAX_STEP {
            delta *= MAX_STEP / largest;
        }
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..=MAX_BACKTRACKS {
            let mut trial = q.clone();
            for (k, &p) in passive.iter().enumerate() {
                trial[p] = wrap_near(trial[p] + lambda * delta[k], warm[p], revolute[p]);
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
    if branch_invariant(reference, &passive_jacobian(ev, &q)) > 0.0 {
        Ok((q, res))
    } else {
        Err(Failure::BranchChanged { q, residual: res })
    }
}

/// Δ with J_cp Δ = −c (least squares when n_p < r); `None` when singular.
fn newton_step(j: &DMatrix<f64>, c: &DVector<f64>) -> Option<DVector<f64>> {
    let svd = j.clone().svd(true, true);
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    if j.ncols() == 0 || smin <= 1e-13 * smax.max(1.0) {
        return None;
    }
    svd.solve(&(-c), 0.0).ok()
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
    pub q: Vec<f64>,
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
    revolute: &[bool],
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
    while s < 1.0 && steps < MAX_PATH_STEPS {
        let next = (s + h).min(1.0);
        let reference = passive_jacobian(ev, &q);
        let predicted = predict(ev, &q, &reference, &at(next));
        match solve_on_branch(ev, revolute, &predicted, Some(&reference)) {
            Ok((solved, _)) => {
                q = solved;
                s = next;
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
            jcp.singular_values().min()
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
fn predict(ev: &Evaluator, q: &[f64], jcp: &DMatrix<f64>, active: &[f64]) -> Vec<f64> {
    let mut out = q.to_vec();
    let da = DVector::from_iterator(
        active.len(),
        ev.active.iter().zip(active).map(|(&a, &v)| v - q[a]),
    );
    for (&a, &v) in ev.active.iter().zip(active) {
        out[a] = v;
    }
    if jcp.ncols() == 0 {
        return out;
    }
    let jca = columns(&ev.constraint_jacobian(q), &ev.active);
    let rhs = -(jca * da);
    if let Ok(dp) = jcp.clone().svd(true, true).solve(&rhs, 1e-12) {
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
/// [`HOME_MOVE_WARNING`]. `None` when neither.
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
    let invariant = branch_invariant(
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
