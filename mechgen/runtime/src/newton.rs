//! The loop-closure solver behind generated `solve_closure`: Newton's method on the
//! closure residual `c(θ_a, θ_p) = 0` in the passive joints `θ_p`, with `θ_a` fixed.
//!
//! Each step solves `J_cp Δ = −c` (the position-level form of eq. 5/7:
//! `J_ca θ̇_a + J_cp θ̇_p = 0`): by LU when `n_p = r`, by Householder least squares
//! (Gauss–Newton) when `n_p < r` (the general case of paper-mechanisms.md). A bounded
//! backtracking line search halves the step up to [`MAX_BACKTRACKS`] times until the
//! residual norm decreases, so a poor warm start does not diverge. Every loop is
//! bounded; NaN or ±∞ gives [`SolveError::NonFinite`], never a hang or a NaN result.
//!
//! # Staying on the warm start's assembly mode
//!
//! A closure has several solutions for the same active joints (assembly modes:
//! elbow up/down, the four-bar's mirror image). The solver keeps the one the
//! warm start is on, or says it could not:
//!
//! * **Bounded steps**: every Newton step is scaled down so that no joint moves
//!   by more than [`SolveOptions::max_step`] (radians or metres) in one step.
//! * **No multi-turn jumps**: every iterate's revolute joints (the `revolute`
//!   mask the generated code passes) are wrapped to within π of the warm start;
//!   the closure is 2π-periodic in them, so the residual does not change.
//! * **Branch invariant** ([`same_branch`]), checked after every solve that took
//!   a step: for `n_p = r` the sign of det J_cp at the solution must equal its
//!   sign at the warm start (it changes only through an actuator singularity,
//!   where assembly modes meet), per diagonal block of J_cp's block-triangular
//!   form ([`PassiveJoints`]: loops solved in sequence each keep their sign);
//!   for `n_p < r` the analogue is the sign of
//!   det(J_w^T J_cp), `J_w` the warm start's J_cp: with `J_w = Q₁R` it is the
//!   orientation of J_cp's columns seen in the warm start's column space
//!   (det(Q₁^T J_cp) / det R), positive at the warm start, and it reduces to the
//!   det J_cp test when `n_p = r`. A converged solve that fails it returns
//!   [`SolveError::BranchChanged`], never a silent success.

use crate::lu::{determinant, lu_solve_slice, Singular};
use crate::matrix::{all_finite, norm, vec_max_abs, zeros, Matrix};
use crate::qr::lstsq;
use crate::Real;

/// The most times one Newton step is halved by the line search.
pub const MAX_BACKTRACKS: u32 = 8;

/// The default bound of one Newton step per joint, [`SolveOptions::max_step`]:
/// 0.5 rad (29°) or 0.5 m.
pub const DEFAULT_MAX_STEP: f64 = 0.5;

/// Options of [`solve_closure`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions<T> {
    /// The most Newton steps taken.
    pub max_iterations: u32,
    /// Success when the Euclidean norm of the residual `c` is at most this (absolute,
    /// in the residual's units: metres and radians for a pose closure).
    pub tolerance: T,
    /// The step clamp: a Newton step in which some joint would move by more than
    /// this (radians for revolute, metres for prismatic joints) is scaled down
    /// to it, before the line search. `T::INFINITY` disables the clamp.
    pub max_step: T,
}

impl<T: Real> Default for SolveOptions<T> {
    /// 50 iterations, tolerance [`Real::DEFAULT_TOLERANCE`] (`1e-12` for `f64`, `1e-5`
    /// for `f32`), steps of at most [`DEFAULT_MAX_STEP`].
    fn default() -> Self {
        SolveOptions {
            max_iterations: 50,
            tolerance: T::DEFAULT_TOLERANCE,
            max_step: T::from_f64(DEFAULT_MAX_STEP),
        }
    }
}

/// What the solver knows of the passive joints (the generated code passes
/// its `PASSIVE` constant).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PassiveJoints<const NP: usize, const R: usize> {
    /// `revolute[i]`: passive joint `i` is an angle, kept within π of the warm start.
    pub revolute: [bool; NP],
    /// The diagonal block of J_cp's block-triangular form (a loop, or a group
    /// of loops solved together) that each passive joint (column) belongs to,
    /// numbered from 0. For `n_p = r`, det J_cp is the product of the blocks'
    /// determinants and each of them changes sign only at an actuator
    /// singularity, so the branch invariant is checked per block: a jump of
    /// two loops at once (det J_cp keeps its sign) is seen too.
    pub column_block: [usize; NP],
    /// The block of each constraint row (as many rows as columns per block).
    pub row_block: [usize; R],
}

impl<const NP: usize, const R: usize> PassiveJoints<NP, R> {
    /// J_cp taken as one block, with the given revolute mask.
    pub const fn revolute(revolute: [bool; NP]) -> Self {
        PassiveJoints {
            revolute,
            column_block: [0; NP],
            row_block: [0; R],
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
    /// The residual reached the tolerance, but on another assembly mode than the
    /// warm start's: the branch invariant ([`same_branch`]) changed sign, i.e.
    /// the iterates crossed (or jumped over) an actuator singularity. The
    /// solution is not returned as a success: warm-start closer (by continuation
    /// in the active joints), or accept the other mode explicitly. Where the
    /// loops have a closed form, the generated solve also compares the
    /// solution's branch with the requested one ([`crate::on_branch`]): then
    /// `block` is the dyad, `at_start` the requested sign (±1) and
    /// `at_solution` the dyad's branch indicator.
    BranchChanged {
        /// `‖c‖₂` at the other mode's solution (at most the tolerance).
        residual: T,
        /// Steps taken.
        iterations: u32,
        /// The block of J_cp ([`PassiveJoints::column_block`]) whose sign changed.
        block: usize,
        /// The invariant at the warm start: det J_cp (`n_p = r`), det(J_w^T J_w) (`n_p < r`).
        at_start: T,
        /// The invariant at the solution: det J_cp, or det(J_w^T J_cp).
        at_solution: T,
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
            SolveError::BranchChanged {
                residual,
                iterations,
                block,
                at_start,
                at_solution,
            } => write!(
                f,
                "closure converged on another assembly mode (residual {residual:?} after {iterations} iterations): the branch invariant of block {block} went from {at_start:?} at the warm start to {at_solution:?}"
            ),
        }
    }
}

/// The Newton (`NP = R`) or Gauss–Newton (`NP < R`) step `Δ` with `J Δ ≈ −c`.
fn newton_step<T: Real, const NP: usize, const R: usize>(
    j: &Matrix<T, R, NP>,
    c: &[T; R],
) -> Result<[T; NP], Singular<T>> {
    let mut delta = [T::ZERO; NP];
    if NP == R {
        // Square: J and −c copied once into the factorisation's buffers
        // (of equal lengths, NP == R).
        let mut a = zeros::<T, NP, NP>();
        for (dst, &src) in a.as_flattened_mut().iter_mut().zip(j.as_flattened()) {
            *dst = src;
        }
        for (dst, &ci) in delta.iter_mut().zip(c.iter()) {
            *dst = -ci;
        }
        lu_solve_slice(a.as_flattened_mut(), &mut delta, NP, 1)?;
    } else {
        let x = lstsq(j, &c.map(|ci| [-ci]))?;
        for (o, xi) in delta.iter_mut().zip(x.iter()) {
            *o = xi[0];
        }
    }
    Ok(delta)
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
/// `passive.revolute[i]` says that passive joint `i` is an angle (wrapped to
/// within π of `warm_start[i]`); the solution stays on the warm start's
/// assembly mode or the result is [`SolveError::BranchChanged`] (see the
/// module documentation).
///
/// Returns as soon as `‖c‖₂ ≤ options.tolerance`. At most
/// `options.max_iterations × (MAX_BACKTRACKS + 1) + 1` evaluations.
pub fn solve_closure<T: Real, const NP: usize, const R: usize, F>(
    residual_and_jacobian: F,
    warm_start: &[T; NP],
    passive: &PassiveJoints<NP, R>,
    options: &SolveOptions<T>,
) -> Result<ClosureSolution<T, NP>, SolveError<T>>
where
    F: FnMut(&[T; NP]) -> ([T; R], Matrix<T, R, NP>),
{
    solve_closure_with(
        residual_and_jacobian,
        newton_step,
        warm_start,
        passive,
        options,
    )
}

/// The branch invariant of the module documentation, between the warm start's
/// J_cp `start` and J_cp at a solution `end`: `Ok(())` when it holds, else
/// `Err((block, at_start, at_solution))`. For `n_p = r` the values are the
/// determinants of each diagonal block of J_cp (`passive`'s blocks; one block:
/// det J_cp) at both ends, which must be non-zero and of one sign; for
/// `n_p < r`, det(J_wᵀ J_w) and det(J_wᵀ J_cp) with `J_w = start`.
pub fn same_branch<T: Real, const NP: usize, const R: usize>(
    start: &Matrix<T, R, NP>,
    end: &Matrix<T, R, NP>,
    passive: &PassiveJoints<NP, R>,
) -> Result<(), (usize, T, T)> {
    let differ = |a: T, b: T| !((a > T::ZERO && b > T::ZERO) || (a < T::ZERO && b < T::ZERO));
    if NP < R {
        let (a, b) = (gram_determinant(start, start), gram_determinant(start, end));
        return if differ(a, b) { Err((0, a, b)) } else { Ok(()) };
    }
    for block in 0..NP {
        if !passive.column_block.contains(&block) {
            continue;
        }
        let a = block_determinant(start, passive, block);
        let b = block_determinant(end, passive, block);
        if differ(a, b) {
            return Err((block, a, b));
        }
    }
    Ok(())
}

/// det of the diagonal block `block` of a square J_cp: its rows and columns
/// gathered in order into the top-left corner of an identity. A block with
/// more rows than columns (an inconsistent `passive`) gathers only as many.
fn block_determinant<T: Real, const NP: usize, const R: usize>(
    j: &Matrix<T, R, NP>,
    passive: &PassiveJoints<NP, R>,
    block: usize,
) -> T {
    let mut a = zeros::<T, NP, NP>();
    for (k, row) in a.iter_mut().enumerate() {
        row[k] = T::ONE;
    }
    let mut dst_row = 0;
    for (src, &rb) in j.iter().zip(passive.row_block.iter()) {
        if rb != block {
            continue;
        }
        let Some(dst) = a.get_mut(dst_row) else {
            break;
        };
        let mut dst_col = 0;
        for (&v, &cb) in src.iter().zip(passive.column_block.iter()) {
            if cb == block {
                if let Some(d) = dst.get_mut(dst_col) {
                    *d = v;
                }
                dst_col += 1;
            }
        }
        dst_row += 1;
    }
    determinant(&a)
}

/// det(aᵀ b) for `R`×`NP` matrices.
fn gram_determinant<T: Real, const NP: usize, const R: usize>(
    a: &Matrix<T, R, NP>,
    b: &Matrix<T, R, NP>,
) -> T {
    let mut g = zeros::<T, NP, NP>();
    for (ra, rb) in a.iter().zip(b.iter()) {
        for (gi, &ai) in g.iter_mut().zip(ra.iter()) {
            for (gij, &bj) in gi.iter_mut().zip(rb.iter()) {
                *gij += ai * bj;
            }
        }
    }
    determinant(&g)
}

/// `theta` with its revolute entries wrapped to within π of `reference`.
fn wrapped<T: Real, const NP: usize>(
    mut theta: [T; NP],
    reference: &[T; NP],
    revolute: &[bool; NP],
) -> [T; NP] {
    for ((t, &w), &rev) in theta.iter_mut().zip(reference.iter()).zip(revolute.iter()) {
        let d = *t - w;
        if rev && d.abs() > T::PI {
            let (s, c) = d.sin_cos();
            *t = w + s.atan2(c);
        }
    }
    theta
}

/// `delta` scaled so that no entry exceeds `max_step` in magnitude.
fn clamped<T: Real, const NP: usize>(mut delta: [T; NP], max_step: T) -> [T; NP] {
    let largest = vec_max_abs(&delta);
    if largest > max_step {
        let scale = max_step / largest;
        for d in delta.iter_mut() {
            *d *= scale;
        }
    }
    delta
}

/// [`solve_closure`] with the Newton step `Δ` (`J_cp Δ = −c`, least squares
/// when `NP < R`) computed by `step(J_cp, c)`: the generator passes the
/// structured elimination it emits for the mechanism's J_cp, instead of the
/// dense solve.
pub fn solve_closure_with<T: Real, const NP: usize, const R: usize, F, S>(
    mut residual_and_jacobian: F,
    mut step: S,
    warm_start: &[T; NP],
    passive: &PassiveJoints<NP, R>,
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
    let start_jac = jac;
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

    let solved = |theta: [T; NP], jac: &Matrix<T, R, NP>, res: T, iterations: u32| {
        if iterations == 0 {
            return Ok(ClosureSolution {
                passive: theta,
                residual: res,
                iterations,
            });
        }
        match same_branch(&start_jac, jac, passive) {
            Ok(()) => Ok(ClosureSolution {
                passive: theta,
                residual: res,
                iterations,
            }),
            Err((block, at_start, at_solution)) => Err(SolveError::BranchChanged {
                residual: res,
                iterations,
                block,
                at_start,
                at_solution,
            }),
        }
    };
    for iteration in 0..options.max_iterations {
        if res <= tol {
            return solved(theta, &jac, res, iteration);
        }
        let delta = match step(&jac, &c) {
            Ok(s) => clamped(s, options.max_step),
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
            let trial = wrapped(trial, warm_start, &passive.revolute);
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
        solved(theta, &jac, res, options.max_iterations)
    } else {
        Err(SolveError::NoConvergence {
            residual: res,
            iterations: options.max_iterations,
        })
    }
}
