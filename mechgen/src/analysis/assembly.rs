//! Assembling at home: the passive `home` values are seeds; a bounded
//! Levenberg–Marquardt solve of c(θ) = 0 over θ_p polishes them. Where the
//! passive joints cannot absorb the error (closures of active joints only, the
//! general case n_p < r), the smallest change of all joints, θ ← θ − J_c⁺ c,
//! closes a home that is already within [`ACTIVE_CLOSE`], and says so.
//!
//! Why Levenberg–Marquardt here and not the runtime's Newton
//! (`solve_closure`, which the generated code and the interpreter's branch
//! continuation use): the written home is a seed that may be far from the
//! closure (a hand-typed `home`, a crank angle in degrees by mistake), and
//! there J_cp may be singular or Newton's full step may leave the basin;
//! the damped step λ(1 + diag JᵀJ) always exists and only accepts steps that
//! lower |c|², so assembly either closes or fails with a message rather than
//! jumping to another assembly mode. It also handles n_p > rank J_cp (the
//! least-squares polish of a redundant description), where Newton's pivot
//! test refuses. Its linear algebra is the runtime's: the damped normal
//! equations are solved by the runtime's LU, the minimum-norm step by the
//! runtime's Jacobi SVD.

use super::dense::Dense;
use super::evaluate::{columns, Evaluator};

/// A residual this small counts as assembled.
pub const ASSEMBLED: f64 = 1e-10;
/// How far a home may miss where only active joints can close it.
pub const ACTIVE_CLOSE: f64 = 1e-6;
const MAX_ITERATIONS: usize = 200;
/// Singular values below this fraction of σ_max are dropped from J_c⁺.
const PSEUDO_INVERSE_CUTOFF: f64 = 1e-12;

/// The home configuration assembled: the passive `home` values polished so that c(θ) = 0 (eq. 5), active joints kept.
#[derive(Clone, Debug, PartialEq)]
pub struct Assembly {
    /// The polished home configuration.
    pub q: Vec<f64>,
    /// max |c(θ)| at home as written.
    pub residual_before: f64,
    /// max |c(θ)| at the polished home.
    pub residual_after: f64,
    /// Iterations of the closure solve.
    pub iterations: usize,
    /// Active joints moved to close the loops: (joint index, from, to).
    pub corrected_active: Vec<(usize, f64, f64)>,
}

/// The mechanism does not close near its home.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyError {
    /// max |c(θ)| at home as written.
    pub residual_before: f64,
    /// max |c(θ)| after polishing.
    pub residual_after: f64,
    /// The constraint row that misses most, as `chain1-chain2.x`.
    pub worst_row: String,
    /// The value of that row.
    pub worst_value: f64,
    /// Index of the closure that row belongs to.
    pub closure: usize,
}

/// Assemble home `q0`: the passive joints solved for c(θ) = 0 (eq. 5), or the closure that does not close (`closure_of_rows` maps each constraint row to its closure).
pub fn assemble(
    ev: &Evaluator,
    home: &[f64],
    closure_of_row: &[usize],
) -> Result<Assembly, AssemblyError> {
    let mut q = home.to_vec();
    let before = ev.residual(&q).norm();
    let mut iterations = 0;
    if !ev.passive.is_empty() {
        iterations = levenberg_marquardt(ev, &mut q, &ev.passive.clone(), &[]);
    }
    let mut corrected_active = Vec::new();
    let mut after = ev.residual(&q).norm();
    if after > ASSEMBLED && after <= ACTIVE_CLOSE {
        let all: Vec<usize> = (0..q.len()).collect();
        let start = q.clone();
        iterations += gauss_newton_min_norm(ev, &mut q, &all);
        after = ev.residual(&q).norm();
        for &a in &ev.active {
            if q[a] != start[a] {
                corrected_active.push((a, start[a], q[a]));
            }
        }
    }
    if after <= ASSEMBLED {
        Ok(Assembly {
            q,
            residual_before: before,
            residual_after: after,
            iterations,
            corrected_active,
        })
    } else {
        let (worst, value, worst_row) = worst_row(ev, &q);
        Err(AssemblyError {
            residual_before: before,
            residual_after: after,
            worst_row,
            worst_value: value,
            closure: closure_of_row.get(worst).copied().unwrap_or(0),
        })
    }
}

/// The constraint row of c(q) that misses most (a NaN first): its index, value and name (`chain1-chain2.x`).
pub(crate) fn worst_row(ev: &Evaluator, q: &[f64]) -> (usize, f64, String) {
    let c = ev.residual(q);
    let (worst, value) = c
        .iter()
        .enumerate()
        .fold((0, 0.0_f64), |(bi, bv), (i, &v)| {
            if v.abs() > bv.abs() || v.is_nan() {
                (i, v)
            } else {
                (bi, bv)
            }
        });
    let name = ev
        .kinematics
        .constraint_rows
        .get(worst)
        .cloned()
        .unwrap_or_default();
    (worst, value, name)
}

/// Close the loops from `q` by moving every joint as little as possible
/// (θ ← θ − J_c⁺ c after the passive solve): configurations on the constraint
/// manifold of an over-actuated mechanism, for sampling and tests.
pub fn close_all_joints(ev: &Evaluator, q: &[f64]) -> Result<Vec<f64>, f64> {
    let mut q = q.to_vec();
    if !ev.passive.is_empty() {
        levenberg_marquardt(ev, &mut q, &ev.passive.clone(), &[]);
    }
    let all: Vec<usize> = (0..q.len()).collect();
    gauss_newton_min_norm(ev, &mut q, &all);
    let residual = ev.residual(&q).norm();
    if residual <= ASSEMBLED {
        Ok(q)
    } else {
        Err(residual)
    }
}

/// The passive joints for given active ones, from the passive values in `q`
/// (the interpreter's loop-closure solve): the solution and its residual
/// and iterations, or the residual it got stuck at.
pub fn solve_passive(ev: &Evaluator, q: &[f64]) -> Result<(Vec<f64>, f64, usize), f64> {
    let mut q = q.to_vec();
    let iterations = levenberg_marquardt(ev, &mut q, &ev.passive.clone(), &[]);
    let residual = ev.residual(&q).norm();
    if residual <= ASSEMBLED {
        Ok((q, residual, iterations))
    } else {
        Err(residual)
    }
}

/// Bounded Levenberg–Marquardt over the joints `vars`; returns the
/// iterations. `limits` (empty, or one entry per joint) keeps every trial
/// step inside the joints' limits (the mounting's search, `mounting.rs`).
pub(crate) fn levenberg_marquardt(
    ev: &Evaluator,
    q: &mut [f64],
    vars: &[usize],
    limits: &[Option<(f64, f64)>],
) -> usize {
    let mut mu = 1e-3;
    let mut c = ev.residual(q);
    let mut cost = c.norm_squared();
    for it in 0..MAX_ITERATIONS {
        if cost.sqrt() <= ASSEMBLED * 1e-3 || !cost.is_finite() {
            return it;
        }
        let j = columns(&ev.constraint_jacobian(q), vars);
        let jt = j.transpose();
        let g = &jt * &c;
        let h = &jt * &j;
        let minus_g: Vec<f64> = g.iter().map(|v| -v).collect();
        let mut improved = false;
        for _ in 0..20 {
            let mut a = h.clone();
            for k in 0..vars.len() {
                a[(k, k)] += mu * (1.0 + h[(k, k)]);
            }
            // The runtime's LU (the pivot test of every solve): a is
            // symmetric positive definite for μ > 0 unless H is not finite.
            let Ok(step) = a.lu_solve(&Dense::column(minus_g.clone())) else {
                mu *= 10.0;
                continue;
            };
            let step = step.as_slice();
            let mut trial = moved(q, vars, step);
            clamp(&mut trial, limits);
            let ct = ev.residual(&trial);
            let trial_cost = ct.norm_squared();
            if trial_cost < cost {
                q.copy_from_slice(&trial);
                c = ct;
                cost = trial_cost;
                mu = (mu * 0.1).max(1e-12);
                improved = true;
                break;
            }
            mu *= 10.0;
        }
        if !improved {
            return it + 1;
        }
    }
    MAX_ITERATIONS
}

/// θ ← θ − J_c⁺ c over `vars`, a few steps: the smallest change that closes.
pub(crate) fn gauss_newton_min_norm(ev: &Evaluator, q: &mut [f64], vars: &[usize]) -> usize {
    for it in 0..20 {
        let c = ev.residual(q);
        if c.norm() <= ASSEMBLED * 1e-3 {
            return it;
        }
        let j = columns(&ev.constraint_jacobian(q), vars);
        let minus_c: Vec<f64> = c.iter().map(|v| -v).collect();
        let step = j.min_norm_solve(&minus_c, PSEUDO_INVERSE_CUTOFF);
        let trial = moved(q, vars, &step);
        if ev.residual(&trial).norm() >= ev.residual(q).norm() {
            return it + 1;
        }
        q.copy_from_slice(&trial);
    }
    20
}

/// Each joint with limits (when `limits` has one entry per joint) held inside them.
pub(crate) fn clamp(q: &mut [f64], limits: &[Option<(f64, f64)>]) {
    for (v, l) in q.iter_mut().zip(limits) {
        if let Some((lo, hi)) = *l {
            *v = v.clamp(lo, hi);
        }
    }
}

fn moved(q: &[f64], vars: &[usize], step: &[f64]) -> Vec<f64> {
    let mut t = q.to_vec();
    for (k, &v) in vars.iter().enumerate() {
        t[v] += step[k];
    }
    t
}
