//! The loop-closure solver behind generated `solve_closure`: Newton's method on the
//! closure residual `c(θ_a, θ_p) = 0` in the passive joints `θ_p`, with `θ_a` fixed.
//!
//! Each step solves `J_cp Δ = −c` (the position-level form of eq. 5/7:
//! `J_ca θ̇_a + J_cp θ̇_p = 0`): by LU when `n_p = r`, by Householder least squares
//! (Gauss–Newton) when `n_p < r` (the general case of paper-mechanisms.md). A bounded
//! backtracking line search halves the step up to [`MAX_BACKTRACKS`] times until the
//! residual norm decreases, so a poor warm start does not diverge. Every loop is
//! bounded; NaN or ±∞ gives [`SolveError::NonFinite`], never a hang or a NaN result.

use crate::lu::{lu_solve, Singular};
use crate::matrix::{all_finite, norm, vec_max_abs, zeros, Matrix};
use crate::qr::lstsq;
use crate::Real;

/// The most times one Newton step is halved by the line search.
pub const MAX_BACKTRACKS: u32 = 8;

/// Options of [`solve_closure`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions<T> {
    /// The most Newton steps taken.
    pub max_iterations: u32,
    /// Success when the Euclidean norm of the residual `c` is at most this (absolute,
    /// in the residual's units: metres and radians for a pose closure).
    pub tolerance: T,
}

impl<T: Real> Default for SolveOptions<T> {
    /// 50 iterations, tolerance [`Real::DEFAULT_TOLERANCE`] (`1e-12` for `f64`, `1e-5`
    /// for `f32`).
    fn default() -> Self {
        SolveOptions {
            max_iterations: 50,
            tolerance: T::DEFAULT_TOLERANCE,
        }
    }
}

/// A solved closure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosureSolution<T, const NP: usize> {
    /// The passive joint values `θ_p`.
    pub passive: [T; NP],
    /// `‖c(θ_a, θ_p)‖₂` at `passive` (at most the tolerance).
    pub residual: T,
    /// The number of Newton steps taken (0 if the warm start already satisfied the
    /// tolerance).
    pub iterations: u32,
}

/// Why [`solve_closure`] failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolveError<T> {
    /// The warm start, the residual or the Jacobian contained NaN or ±∞ (or every
    /// trial point of a line search did).
    NonFinite,
    /// `J_cp` was (numerically) rank deficient at the start of Newton step
    /// `iteration` (0-based: the number of steps already taken); `pivot` and
    /// `magnitude` as in [`Singular`]. Near an actuator singularity.
    Singular {
        /// Steps taken before the failure.
        iteration: u32,
        /// The failing pivot (column).
        pivot: usize,
        /// Its magnitude.
        magnitude: T,
    },
    /// The residual did not reach the tolerance: `max_iterations` steps were taken,
    /// or the line search could not decrease the residual (a local minimum of `‖c‖`,
    /// e.g. an unreachable configuration). `residual` is the best reached.
    NoConvergence {
        /// The smallest residual norm reached.
        residual: T,
        /// Steps taken.
        iterations: u32,
    },
}

impl<T: Real> core::fmt::Display for SolveError<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SolveError::NonFinite => write!(f, "closure residual or Jacobian is not finite"),
            SolveError::Singular {
                iteration,
                pivot,
                magnitude,
            } => write!(
                f,
                "passive Jacobian singular at iteration {iteration} (pivot {pivot}, magnitude {magnitude:?})"
            ),
            SolveError::NoConvergence {
                residual,
                iterations,
            } => write!(
                f,
                "closure did not converge: residual {residual:?} after {iterations} iterations"
            ),
        }
    }
}

/// The Newton (`NP = R`) or Gauss–Newton (`NP < R`) step `Δ` with `J Δ ≈ −c`.
fn newton_step<T: Real, const NP: usize, const R: usize>(
    j: &Matrix<T, R, NP>,
    c: &[T; R],
) -> Result<[T; NP], Singular<T>> {
    let mut rhs = [[T::ZERO; 1]; R];
    for (r, &ci) in rhs.iter_mut().zip(c.iter()) {
        r[0] = -ci;
    }
    let x: Matrix<T, NP, 1> = if NP == R {
        // Square: the same matrix as NP×NP (the copies are exact when NP == R).
        let mut a = zeros::<T, NP, NP>();
        for (dst, src) in a.iter_mut().zip(j.iter()) {
            *dst = *src;
        }
        let mut b = [[T::ZERO; 1]; NP];
        for (dst, src) in b.iter_mut().zip(rhs.iter()) {
            *dst = *src;
        }
        lu_solve(&a, &b)?
    } else {
        lstsq(j, &rhs)?
    };
    let mut out = [T::ZERO; NP];
    for (o, xi) in out.iter_mut().zip(x.iter()) {
        *o = xi[0];
    }
    Ok(out)
}

/// Solves the loop closure `c(θ_p) = 0` (`R` residuals, `NP ≤ R` passive joints,
/// checked at compile time) from `warm_start`.
///
/// `residual_and_jacobian(θ_p)` returns `(c, J_cp)` with `J_cp = ∂c/∂θ_p` (`R`×`NP`).
/// This one function covers both cases, chosen per monomorphisation: `NP == R` takes
/// LU Newton steps, `NP < R` Gauss–Newton steps by QR least squares (which converge
/// to `c = 0` when the closure is consistent, and otherwise stop with
/// [`SolveError::NoConvergence`] at the least-squares point). `NP = 0` only evaluates
/// the residual. The generator calls this function for every mechanism.
///
/// Returns as soon as `‖c‖₂ ≤ options.tolerance`. At most
/// `options.max_iterations × (MAX_BACKTRACKS + 1) + 1` evaluations.
pub fn solve_closure<T: Real, const NP: usize, const R: usize, F>(
    residual_and_jacobian: F,
    warm_start: &[T; NP],
    options: &SolveOptions<T>,
) -> Result<ClosureSolution<T, NP>, SolveError<T>>
where
    F: FnMut(&[T; NP]) -> ([T; R], Matrix<T, R, NP>),
{
    solve_closure_with(residual_and_jacobian, newton_step, warm_start, options)
}

/// [`solve_closure`] with the Newton step `Δ` (`J_cp Δ = −c`, least squares
/// when `NP < R`) computed by `step(J_cp, c)`: the generator passes the
/// structured elimination it emits for the mechanism's J_cp, instead of the
/// dense solve.
pub fn solve_closure_with<T: Real, const NP: usize, const R: usize, F, S>(
    mut residual_and_jacobian: F,
    mut step: S,
    warm_start: &[T; NP],
    options: &SolveOptions<T>,
) -> Result<ClosureSolution<T, NP>, SolveError<T>>
where
    F: FnMut(&[T; NP]) -> ([T; R], Matrix<T, R, NP>),
    S: FnMut(&Matrix<T, R, NP>, &[T; R]) -> Result<[T; NP], Singular<T>>,
{
    const {
        assert!(
            NP <= R,
            "solve_closure needs NP <= R (no more passive joints than residuals)"
        )
    }
    if !vec_max_abs(warm_start).is_finite() {
        return Err(SolveError::NonFinite);
    }
    let tol = options.tolerance;
    let mut theta = *warm_start;
    let (mut c, mut jac) = residual_and_jacobian(&theta);
    let mut res = norm(&c);
    if !res.is_finite() || !all_finite(&jac) {
        return Err(SolveError::NonFinite);
    }
    if NP == 0 {
        return if res <= tol {
            Ok(ClosureSolution {
                passive: theta,
                residual: res,
                iterations: 0,
            })
        } else {
            Err(SolveError::NoConvergence {
                residual: res,
                iterations: 0,
            })
        };
    }

    for iteration in 0..options.max_iterations {
        if res <= tol {
            return Ok(ClosureSolution {
                passive: theta,
                residual: res,
                iterations: iteration,
            });
        }
        let delta = match step(&jac, &c) {
            Ok(s) => s,
            Err(e) if e.is_non_finite() => return Err(SolveError::NonFinite),
            Err(e) => {
                return Err(SolveError::Singular {
                    iteration,
                    pivot: e.pivot,
                    magnitude: e.magnitude,
                })
            }
        };
        let mut lambda = T::ONE;
        let mut accepted = false;
        let mut any_finite = false;
        for _ in 0..=MAX_BACKTRACKS {
            let mut trial = theta;
            for (t, &s) in trial.iter_mut().zip(delta.iter()) {
                *t += lambda * s;
            }
            let (ct, jt) = residual_and_jacobian(&trial);
            let rt = norm(&ct);
            if rt.is_finite() && all_finite(&jt) && vec_max_abs(&trial).is_finite() {
                any_finite = true;
                if rt < res {
                    theta = trial;
                    c = ct;
                    jac = jt;
                    res = rt;
                    accepted = true;
                    break;
                }
            }
            lambda /= T::TWO;
        }
        if !accepted {
            return Err(if !any_finite {
                SolveError::NonFinite
            } else {
                SolveError::NoConvergence {
                    residual: res,
                    iterations: iteration,
                }
            });
        }
    }
    if res <= tol {
        Ok(ClosureSolution {
            passive: theta,
            residual: res,
            iterations: options.max_iterations,
        })
    } else {
        Err(SolveError::NoConvergence {
            residual: res,
            iterations: options.max_iterations,
        })
    }
}
