//! One kinematic control step over the [`Mechanism`] trait, allocation- and
//! panic-free: close the loops, then the runtime's control law
//! ([`mechgen_runtime::control::Controller`]):
//!
//! ```text
//! θ_p = solve_closure(θ_a, warm start)             (eq. 2, 5, 7)
//! e   = desired ⊖ pose(θ), task rows               (Posture::error_to)
//! J̄   = reduced_jacobian(θ), C = consistency(θ)    (eq. 8)
//! u   = G⁺ K e, G = [J̄_task; C]                    (= J̄_task⁻¹ K e when square)
//! ```
//!
//! [`control_step`] is that step (damped near singularities, `C u = 0`
//! enforced when `n_p < r`), the one behind the exported
//! `mg_*_control_step_f32`. [`lu_control_step`] is the plain form of the
//! issue, `u = J̄_task⁻¹ K e` by `lu_solve` (minimum-norm when `n_t < n_a`,
//! normal equations when `n_t > n_a`, `C u = 0` not enforced), written before
//! `mechgen_runtime::control` existed and kept as the cross-check of the
//! tests.

// Index loops over const-generic arrays mirror the equations (as in the runtime).
#![allow(clippy::needless_range_loop)]

use mechgen_runtime::control::{ControlError, Controller, Origin};
use mechgen_runtime::{
    lu_solve, ClosureSolution, Matrix, Mechanism, Posture, Real, Singular, SolveError, SolveOptions,
};

/// The outcome of one control step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step<T, const NA: usize, const NP: usize> {
    /// The commanded active joint rates `u`.
    pub rates: [T; NA],
    /// The closure solution: the passive joints (next warm start), residual, iterations.
    pub closure: ClosureSolution<T, NP>,
}

/// Why a control step failed: every input is answered, never a panic or a hang.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepError<T> {
    /// The loops could not be closed (non-finite input, singular `J_cp`, no convergence).
    Closure(SolveError<T>),
    /// `J̄` could not be formed (`J_cp` singular or non-finite).
    ReducedJacobian(Singular<T>),
    /// [`lu_control_step`]: the task rows of `J̄` are singular (a task
    /// singularity), or the gains or the error are not finite.
    Task(Singular<T>),
    /// [`control_step`]: the runtime's control law gave no rates.
    Control(ControlError<T>),
}

/// One control step: the rates `u` that drive the task pose toward `desired`
/// with diagonal gains `gains` (one per task row, s⁻¹; no feedforward), from
/// the measured active joints and the previous passive solution as warm
/// start. The law is [`Controller::new`]`(gains)` of the runtime (its default
/// damping, no objectives).
#[allow(clippy::type_complexity)]
pub fn control_step<
    T: Real,
    M: Mechanism<T, N, NA, NP, R, TW, NT>,
    const N: usize,
    const NA: usize,
    const NP: usize,
    const R: usize,
    const TW: usize,
    const NT: usize,
>(
    model: &M,
    active: &[T; NA],
    warm_start: &[T; NP],
    desired: &M::Pose,
    gains: &[T; NT],
    options: &SolveOptions<T>,
) -> Result<Step<T, NA, NP>, StepError<T>>
where
    M::Pose: Origin<T>,
{
    let closure = model
        .solve_closure(active, warm_start, options)
        .map_err(StepError::Closure)?;
    let q = model.joints(active, &closure.passive);
    let out = Controller::new(*gains)
        .step(model, &q, desired, &[T::ZERO; NT], &[])
        .map_err(StepError::Control)?;
    Ok(Step {
        rates: out.rates,
        closure,
    })
}

/// The plain step `u = J̄_task⁻¹ K e` (see the module docs), same arguments
/// as [`control_step`].
#[allow(clippy::type_complexity)]
pub fn lu_control_step<
    T: Real,
    M: Mechanism<T, N, NA, NP, R, TW, NT>,
    const N: usize,
    const NA: usize,
    const NP: usize,
    const R: usize,
    const TW: usize,
    const NT: usize,
>(
    model: &M,
    active: &[T; NA],
    warm_start: &[T; NP],
    desired: &M::Pose,
    gains: &[T; NT],
    options: &SolveOptions<T>,
) -> Result<Step<T, NA, NP>, StepError<T>> {
    let closure = model
        .solve_closure(active, warm_start, options)
        .map_err(StepError::Closure)?;
    let q = model.joints(active, &closure.passive);
    let error = model.task_pose(&q).error_to(desired);
    let jbar = model
        .reduced_jacobian(&q)
        .map_err(StepError::ReducedJacobian)?;
    // The task rows of J̄ and K e.
    let mut jt = [[T::ZERO; NA]; NT];
    let mut ke = [[T::ZERO; 1]; NT];
    for (k, &row) in M::TASK.iter().enumerate() {
        if let (Some(j), Some(&e)) = (jbar.get(row), error.get(row)) {
            jt[k] = *j;
            ke[k][0] = gains[k] * e;
        }
    }
    let rates = task_rates(&jt, &ke).map_err(StepError::Task)?;
    Ok(Step { rates, closure })
}

/// `u` with `J u = b`: LU when square, minimum norm when `NT < NA`, least
/// squares when `NT > NA`.
fn task_rates<T: Real, const NT: usize, const NA: usize>(
    j: &Matrix<T, NT, NA>,
    b: &Matrix<T, NT, 1>,
) -> Result<[T; NA], Singular<T>> {
    let mut u = [T::ZERO; NA];
    if NT == NA {
        // The same matrix as NA×NA (the copies are exact when NT == NA).
        let mut a = [[T::ZERO; NA]; NA];
        for (dst, src) in a.iter_mut().zip(j.iter()) {
            *dst = *src;
        }
        let mut rhs = [[T::ZERO; 1]; NA];
        for (dst, src) in rhs.iter_mut().zip(b.iter()) {
            *dst = *src;
        }
        let x = lu_solve(&a, &rhs)?;
        for (o, xi) in u.iter_mut().zip(x.iter()) {
            *o = xi[0];
        }
    } else if NT < NA {
        // u = Jᵀ y, (J Jᵀ) y = b.
        let mut jjt = [[T::ZERO; NT]; NT];
        for (i, row) in jjt.iter_mut().enumerate() {
            for (k, e) in row.iter_mut().enumerate() {
                for c in 0..NA {
                    *e += j[i][c] * j[k][c];
                }
            }
        }
        let y = lu_solve(&jjt, b)?;
        for (c, o) in u.iter_mut().enumerate() {
            for (i, yi) in y.iter().enumerate() {
                *o += j[i][c] * yi[0];
            }
        }
    } else {
        // Normal equations (JᵀJ) u = Jᵀ b (`lstsq` would not monomorphise for
        // the NT < NA instances of this function).
        let mut jtj = [[T::ZERO; NA]; NA];
        let mut jtb = [[T::ZERO; 1]; NA];
        for (c, (row, rhs)) in jtj.iter_mut().zip(jtb.iter_mut()).enumerate() {
            for (k, e) in row.iter_mut().enumerate() {
                for i in 0..NT {
                    *e += j[i][c] * j[i][k];
                }
            }
            for i in 0..NT {
                rhs[0] += j[i][c] * b[i][0];
            }
        }
        let x = lu_solve(&jtj, &jtb)?;
        for (o, xi) in u.iter_mut().zip(x.iter()) {
            *o = xi[0];
        }
    }
    Ok(u)
}
