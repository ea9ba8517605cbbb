//! The control step of a square parallel robot from its closed-form inverse
//! Jacobian (issue 11 point 3, issue 14 point 4): with `F = J̄⁻¹` given
//! ([`Mechanism::inverse_jacobian`], rows `[u_iᵀ, ((R a_i) × u_i)ᵀ]` per leg)
//! the step `u = J̄⁻¹ (ẋ_d + K e)` (eq. 9) needs neither J̄ (eq. 8: no
//! elimination of J_cp) nor its inverse. It is taken only where the direct
//! path of the law ([`super::law`]) is certainly undamped: `σ_min² ≥
//! 1/‖F‖_F² ≥ ε²`; there the law computes the same `u = F rhs` (its
//! Gauss–Jordan `F` equals this one to rounding), and σ_min is reported the
//! same way (power iteration on `FᵀF`, warm-started like the law's). Below
//! that bound (near a singularity, where damping may apply), or for a
//! non-finite `F` or right-hand side, the caller takes the law with J̄, so the damping is the
//! law's.

use super::law::{DlsParams, Status};
use super::sigma::{largest_eigenvalue, mat_vec, SigmaWarm, COLD_REPORT_ITERATIONS};
use crate::mechanism::Mechanism;
use crate::real::Real;

/// `u = F rhs` and its status where the module docs allow it, else `None`.
/// Only for `NA = NT = TW` with the task rows in twist order; `warm` as in
/// [`super::Controller::step_warm`] (an empty warm state: `None`, the law's
/// first step takes the full decomposition).
#[allow(clippy::type_complexity)]
pub(crate) fn step<
    T,
    M,
    const N: usize,
    const NA: usize,
    const NP: usize,
    const R: usize,
    const TW: usize,
    const NT: usize,
>(
    m: &M,
    pose: &M::Pose,
    rhs: &[T; NT],
    p: &DlsParams<T>,
    warm: Option<&mut SigmaWarm<T, NT>>,
) -> Option<([T; NA], Status<T>)>
where
    T: Real,
    M: Mechanism<T, N, NA, NP, R, TW, NT>,
{
    let square = NA == NT && NT == TW && M::TASK.iter().enumerate().all(|(i, &row)| i == row);
    if !square || warm.as_ref().is_some_and(|w| !w.valid) {
        return None;
    }
    let jinv = m.inverse_jacobian(pose)?;
    let f = jinv.as_flattened();
    let finite = f.iter().chain(rhs).all(|x| x.is_finite());
    if f.len() != NT * NT || !finite {
        return None;
    }
    let trace = f.iter().fold(T::ZERO, |s, &x| s + x * x);
    let lower2 = T::ONE / trace;
    if !(lower2.is_finite() && lower2 >= p.epsilon * p.epsilon) {
        return None;
    }
    let (mut y, mut z, mut cold) = ([T::ZERO; NT], [T::ZERO; NT], [T::ONE; NT]);
    let est = match warm {
        Some(w) => {
            let est = largest_eigenvalue(f, NT, trace, &mut w.vector, &mut y, &mut z, 1);
            w.counts.estimates += 1;
            w.counts.iterations += est.iterations as u32;
            est
        }
        None => largest_eigenvalue(
            f,
            NT,
            trace,
            &mut cold,
            &mut y,
            &mut z,
            COLD_REPORT_ITERATIONS,
        ),
    };
    let mut u = [T::ZERO; NA];
    mat_vec(f, NT, rhs, &mut u, false);
    let peak = u.iter().fold(T::ZERO, |peak, x| peak.max(x.abs()));
    let scale = if peak > p.max_rate {
        p.max_rate / peak
    } else {
        T::ONE
    };
    for x in u.iter_mut() {
        *x *= scale;
    }
    let status = Status {
        sigma_min: (T::ONE / est.mu).sqrt(),
        lambda: T::ZERO,
        damping: false,
        constraint_rank: 0,
        task_rank: NT,
        saturated: scale < T::ONE,
        scale,
        ok: true,
    };
    Some((u, status))
}
