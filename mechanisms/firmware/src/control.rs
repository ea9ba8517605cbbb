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
//! (For the square platforms the law takes J̄⁻¹ in closed form from the pose,
//! `Mechanism::inverse_jacobian`, without J̄, where the step is undamped.)
//!
//! [`control_step`] is that step (damped near singularities, `C u = 0`
//! enforced when `n_p < r`), the one behind the exported
//! `mg_*_control_step_f32`. The law itself is only the runtime's; its
//! independent check is a dense nalgebra pseudo-inverse in
//! `generated-tests/tests/control_dense.rs`.

use mechgen_runtime::control::{ControlError, Controller, Origin};
use mechgen_runtime::{ClosureSolution, Mechanism, Real, SolveError, SolveOptions};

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
    /// The runtime's control law gave no rates (`J_cp` singular: no `J̄`;
    /// non-finite numbers).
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
