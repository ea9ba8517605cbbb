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

mod slice;

use slice::{branch_invariant, solve_closure_slice_by};
pub use slice::{
    same_branch_slice, solve_closure_slice, NewtonWork, PassiveSlices, Reference, SliceSolution,
};

use crate::lu::{lu_solve_slice, Singular};
use crate::matrix::{zeros, Matrix};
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
    /// The same description at run-time sizes, for [`solve_closure_slice`].
    pub fn slices(&self) -> PassiveSlices<'_> {
        PassiveSlices {
            revolute: &self.revolute,
            column_block: &self.column_block,
            row_block: &self.row_block,
        }
    }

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
    let mut square = zeros::<T, NP, NP>();
    same_branch_slice(
        start.as_flattened(),
        end.as_flattened(),
        NP,
        R,
        passive.slices(),
        square.as_flattened_mut(),
    )
}

/// [`solve_closure`] with the Newton step `Δ` (`J_cp Δ = −c`, least squares
/// when `NP < R`) computed by `step(J_cp, c)`: the generator passes the
/// structured elimination it emits for the mechanism's J_cp, instead of the
/// dense solve.
pub fn solve_closure_with<T: Real, const NP: usize, const R: usize, F, S>(
    residual_and_jacobian: F,
    step: S,
    warm_start: &[T; NP],
    passive: &PassiveJoints<NP, R>,
    options: &SolveOptions<T>,
) -> Result<ClosureSolution<T, NP>, SolveError<T>>
where
    F: FnMut(&[T; NP]) -> ([T; R], Matrix<T, R, NP>),
    S: FnMut(&Matrix<T, R, NP>, &[T; R]) -> Result<[T; NP], Singular<T>>,
{
    let blocks = passive.slices();
    solve_closure_fixed(
        residual_and_jacobian,
        step,
        |start: &[T], end: &[T], square: &mut [T], finite: bool| {
            branch_invariant(start, end, (NP, R), blocks, square, finite)
        },
        warm_start,
        passive,
        options,
    )
}

/// [`solve_closure_with`] with the branch invariant computed by
/// `branch(J_cp at the warm start, J_cp at the solution)` instead of
/// [`same_branch`] (same contract: `Err((block, at_start, at_solution))`
/// when the mode changed): the generator passes the sign of det J_cp by the
/// legs of a platform, which needs no dense determinant.
pub fn solve_closure_with_invariant<T: Real, const NP: usize, const R: usize, F, S, B>(
    residual_and_jacobian: F,
    step: S,
    branch: B,
    warm_start: &[T; NP],
    passive: &PassiveJoints<NP, R>,
    options: &SolveOptions<T>,
) -> Result<ClosureSolution<T, NP>, SolveError<T>>
where
    F: FnMut(&[T; NP]) -> ([T; R], Matrix<T, R, NP>),
    S: FnMut(&Matrix<T, R, NP>, &[T; R]) -> Result<[T; NP], Singular<T>>,
    B: Fn(&Matrix<T, R, NP>, &Matrix<T, R, NP>) -> Result<(), (usize, T, T)>,
{
    solve_closure_fixed(
        residual_and_jacobian,
        step,
        |start: &[T], end: &[T], _: &mut [T], _: bool| match (as_matrix(start), as_matrix(end)) {
            (Some(start), Some(end)) => branch(start, end),
            _ => Err((0, T::NAN, T::NAN)),
        },
        warm_start,
        passive,
        options,
    )
}

/// The slice core at compile-time sizes, with the branch invariant
/// `branch(reference, J_cp, square scratch, all finite)`: the body of
/// [`solve_closure_with`] and [`solve_closure_with_invariant`].
#[inline(always)]
fn solve_closure_fixed<T: Real, const NP: usize, const R: usize, F, S, B>(
    mut residual_and_jacobian: F,
    mut step: S,
    branch: B,
    warm_start: &[T; NP],
    passive: &PassiveJoints<NP, R>,
    options: &SolveOptions<T>,
) -> Result<ClosureSolution<T, NP>, SolveError<T>>
where
    F: FnMut(&[T; NP]) -> ([T; R], Matrix<T, R, NP>),
    S: FnMut(&Matrix<T, R, NP>, &[T; R]) -> Result<[T; NP], Singular<T>>,
    B: FnMut(&[T], &[T], &mut [T], bool) -> Result<(), (usize, T, T)>,
{
    const {
        assert!(
            NP <= R,
            "solve_closure needs NP <= R (no more passive joints than residuals)"
        )
    }
    let mut theta = *warm_start;
    let (mut c, mut jac, mut reference) = ([T::ZERO; R], zeros::<T, R, NP>(), zeros::<T, R, NP>());
    let (mut trial, mut trial_c, mut trial_jac) =
        ([T::ZERO; NP], [T::ZERO; R], zeros::<T, R, NP>());
    let (mut delta, mut warm, mut square) = ([T::ZERO; NP], [T::ZERO; NP], zeros::<T, NP, NP>());
    let work = NewtonWork {
        residual: &mut c,
        jacobian: jac.as_flattened_mut(),
        reference: reference.as_flattened_mut(),
        trial: &mut trial,
        trial_residual: &mut trial_c,
        trial_jacobian: trial_jac.as_flattened_mut(),
        step: &mut delta,
        warm_start: &mut warm,
        square: square.as_flattened_mut(),
    };
    // The slice core at this monomorphisation's sizes: its buffers have the
    // lengths of these arrays (the core checks them), so they are viewed as
    // arrays, not copied.
    let evaluate = |theta: &[T], c: &mut [T], j: &mut [T]| {
        let (Ok(at), Ok(ca)) = (
            <&[T; NP]>::try_from(theta),
            <&mut [T; R]>::try_from(&mut *c),
        ) else {
            // Never (the core checks the lengths); a NaN residual stops it.
            c.fill(T::NAN);
            return;
        };
        let (ci, ji) = residual_and_jacobian(at);
        *ca = ci;
        copy(j, ji.as_flattened());
    };
    let newton_step = |j: &[T], c: &[T], delta: &mut [T]| {
        let (Some(j), Ok(c)) = (as_matrix(j), <&[T; R]>::try_from(c)) else {
            return Err(Singular::non_finite());
        };
        copy(delta, &step(j, c)?);
        Ok(())
    };
    let solved = solve_closure_slice_by(
        evaluate,
        newton_step,
        branch,
        &mut theta,
        NP,
        R,
        passive.slices(),
        Reference::WarmStart,
        options,
        work,
    )?;
    Ok(ClosureSolution {
        passive: theta,
        residual: solved.residual,
        iterations: solved.iterations,
    })
}

/// `dst ← src`, entry by entry.
#[inline(always)]
fn copy<T: Copy>(dst: &mut [T], src: &[T]) {
    for (d, &s) in dst.iter_mut().zip(src.iter()) {
        *d = s;
    }
}

/// A row-major slice of `R·C` entries as an `R`×`C` matrix, in place
/// (`None` for another length; a matrix without columns is never needed).
#[inline(always)]
fn as_matrix<T, const R: usize, const C: usize>(v: &[T]) -> Option<&Matrix<T, R, C>> {
    if C == 0 {
        return None;
    }
    match v.as_chunks::<C>() {
        (rows, []) => rows.try_into().ok(),
        _ => None,
    }
}
