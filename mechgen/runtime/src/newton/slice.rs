//! The one Newton/Gauss–Newton loop-closure solver, at run-time sizes: the
//! const-generic [`solve_closure_with`](super::solve_closure_with) (the
//! generated code) and the generator's interpreter (its branch-preserving
//! corrector) both call [`solve_closure_slice`]. Matrices are row-major
//! slices of explicit sizes; no allocation, no panic.

use super::{SolveError, MAX_BACKTRACKS};
use crate::lu::{eliminate_determinant, slice_max_abs, Singular};
use crate::matrix::slice_norm;
use crate::Real;

/// [`PassiveJoints`](super::PassiveJoints) at run-time sizes: `revolute` and
/// `column_block` have one entry per passive joint, `row_block` one per
/// constraint row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PassiveSlices<'a> {
    /// Passive joint `i` is an angle, kept within π of the warm start.
    pub revolute: &'a [bool],
    /// The diagonal block of J_cp that each passive column belongs to.
    pub column_block: &'a [usize],
    /// The diagonal block of each constraint row.
    pub row_block: &'a [usize],
}

/// The scratch of [`solve_closure_slice`] for `n_p` passive joints and `r`
/// residuals (`n_p ≤ r`): every buffer's length is in its comment.
#[derive(Debug)]
pub struct NewtonWork<'a, T> {
    /// `c` at the current iterate (`r`).
    pub residual: &'a mut [T],
    /// J_cp at the current iterate (`r·n_p`).
    pub jacobian: &'a mut [T],
    /// The J_cp the branch invariant compares with (`r·n_p`).
    pub reference: &'a mut [T],
    /// A line-search trial point (`n_p`).
    pub trial: &'a mut [T],
    /// `c` at the trial (`r`).
    pub trial_residual: &'a mut [T],
    /// J_cp at the trial (`r·n_p`).
    pub trial_jacobian: &'a mut [T],
    /// The Newton step Δ (`n_p`).
    pub step: &'a mut [T],
    /// The warm start, the centre of the revolute wrap (`n_p`).
    pub warm_start: &'a mut [T],
    /// The matrices whose determinants the branch test takes (`n_p·n_p`).
    pub square: &'a mut [T],
}

impl<T> NewtonWork<'_, T> {
    /// Whether every buffer has its length for `np` passive joints and `r` residuals.
    fn fits(&self, np: usize, r: usize) -> bool {
        self.residual.len() == r
            && self.jacobian.len() == r * np
            && self.reference.len() == r * np
            && self.trial.len() == np
            && self.trial_residual.len() == r
            && self.trial_jacobian.len() == r * np
            && self.step.len() == np
            && self.warm_start.len() == np
            && self.square.len() == np * np
    }
}

/// What [`solve_closure_slice`] did on success: the solution is in `theta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceSolution<T> {
    /// `‖c‖₂` at the solution (at most the tolerance).
    pub residual: T,
    /// Newton steps taken.
    pub iterations: u32,
}

/// Where the branch invariant's reference J_cp comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reference<'a, T> {
    /// J_cp at the warm start; the test is skipped when no step was taken.
    WarmStart,
    /// A given J_cp (`r·n_p`, e.g. at the previous point of a path): the
    /// test is made even when the warm start already met the tolerance.
    Given(&'a [T]),
}

/// `dst ← src`, entry by entry (the lengths were checked by the caller).
#[inline(always)]
fn copy<T: Copy>(dst: &mut [T], src: &[T]) {
    for (d, &s) in dst.iter_mut().zip(src.iter()) {
        *d = s;
    }
}

/// The loop-closure solve of [`solve_closure_with`](super::solve_closure_with)
/// (its documentation and the module's say what it guarantees) at run-time
/// sizes: `theta` (`np` entries) holds the warm start on entry and, on
/// return, the solution, or (on failure) the best iterate reached (the other
/// mode's solution for [`SolveError::BranchChanged`]).
///
/// `residual_and_jacobian(θ_p, c, J_cp)` writes `c` (`r`) and J_cp
/// (`r×np`, row-major); `step(J_cp, c, Δ)` writes Δ with `J_cp Δ = −c`
/// (least squares when `np < r`). Buffers of the wrong length (`np > r`
/// included) give [`SolveError::NonFinite`], as [`crate::lu_solve_slice`]
/// refuses them.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn solve_closure_slice<T: Real, F, S>(
    residual_and_jacobian: F,
    step: S,
    theta: &mut [T],
    np: usize,
    r: usize,
    passive: PassiveSlices<'_>,
    reference: Reference<'_, T>,
    options: &super::SolveOptions<T>,
    work: NewtonWork<'_, T>,
) -> Result<SliceSolution<T>, SolveError<T>>
where
    F: FnMut(&[T], &mut [T], &mut [T]),
    S: FnMut(&[T], &[T], &mut [T]) -> Result<(), Singular<T>>,
{
    solve_closure_slice_by(
        residual_and_jacobian,
        step,
        |start: &[T], end: &[T], square: &mut [T], finite: bool| {
            branch_invariant(start, end, (np, r), passive, square, finite)
        },
        theta,
        np,
        r,
        passive,
        reference,
        options,
        work,
    )
}

/// [`solve_closure_slice`] with the branch invariant computed by
/// `branch(reference J_cp, J_cp at the solution, square scratch, all
/// finite)` (the default: [`same_branch_slice`]'s test; a platform's
/// generated solve passes the sign of det J_cp by its legs).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn solve_closure_slice_by<T: Real, F, S, B>(
    mut residual_and_jacobian: F,
    mut step: S,
    branch: B,
    theta: &mut [T],
    np: usize,
    r: usize,
    passive: PassiveSlices<'_>,
    reference: Reference<'_, T>,
    options: &super::SolveOptions<T>,
    work: NewtonWork<'_, T>,
) -> Result<SliceSolution<T>, SolveError<T>>
where
    F: FnMut(&[T], &mut [T], &mut [T]),
    S: FnMut(&[T], &[T], &mut [T]) -> Result<(), Singular<T>>,
    B: FnMut(&[T], &[T], &mut [T], bool) -> Result<(), (usize, T, T)>,
{
    let given = match reference {
        Reference::Given(j) => Some(j),
        Reference::WarmStart => None,
    };
    if np > r
        || theta.len() != np
        || !work.fits(np, r)
        || passive.revolute.len() != np
        || passive.column_block.len() != np
        || passive.row_block.len() != r
        || given.is_some_and(|j| j.len() != r * np)
    {
        return Err(SolveError::NonFinite);
    }
    if !slice_max_abs(theta).is_finite() {
        return Err(SolveError::NonFinite);
    }
    let NewtonWork {
        mut residual,
        mut jacobian,
        reference,
        trial,
        mut trial_residual,
        mut trial_jacobian,
        step: delta,
        warm_start,
        square,
    } = work;
    copy(warm_start, theta);
    let tol = options.tolerance;
    residual_and_jacobian(theta, residual, jacobian);
    let mut res = slice_norm(residual);
    if !res.is_finite() || !slice_max_abs(jacobian).is_finite() {
        return Err(SolveError::NonFinite);
    }
    copy(reference, given.unwrap_or(jacobian));
    if np == 0 {
        return if res <= tol {
            Ok(SliceSolution {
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

    // A given reference is tested even without a step; every J_cp the
    // solve keeps is finite, the given one is checked here.
    let check = given.is_some();
    let finite = given.is_none_or(|j| slice_max_abs(j).is_finite());
    let mut iterations = options.max_iterations;
    for iteration in 0..options.max_iterations {
        if res <= tol {
            iterations = iteration;
            break;
        }
        match step(jacobian, residual, delta) {
            Ok(()) => clamp(delta, options.max_step),
            Err(e) if e.is_non_finite() => return Err(SolveError::NonFinite),
            Err(e) => {
                return Err(SolveError::Singular {
                    iteration,
                    pivot: e.pivot,
                    magnitude: e.magnitude,
                })
            }
        }
        let mut lambda = T::ONE;
        let mut accepted = false;
        let mut any_finite = false;
        for _ in 0..=MAX_BACKTRACKS {
            for (((t, &th), &s), (&w, &rev)) in trial
                .iter_mut()
                .zip(theta.iter())
                .zip(delta.iter())
                .zip(warm_start.iter().zip(passive.revolute.iter()))
            {
                *t = wrap_near(th + lambda * s, w, rev);
            }
            residual_and_jacobian(trial, trial_residual, trial_jacobian);
            let rt = slice_norm(trial_residual);
            if rt.is_finite()
                && slice_max_abs(trial_jacobian).is_finite()
                && slice_max_abs(trial).is_finite()
            {
                any_finite = true;
                if rt < res {
                    copy(theta, trial);
                    core::mem::swap(&mut residual, &mut trial_residual);
                    core::mem::swap(&mut jacobian, &mut trial_jacobian);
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
        // A function, not a closure: inlined, with `np` and `r` constant in
        // the const-generic solve.
        solved(
            reference,
            jacobian,
            branch,
            square,
            (check, finite),
            res,
            iterations,
        )
    } else {
        // Also a NaN tolerance, which is never met.
        Err(SolveError::NoConvergence {
            residual: res,
            iterations,
        })
    }
}

/// The result of a solve that reached the tolerance after `iterations`
/// steps: a success on the reference's mode, else [`SolveError::BranchChanged`].
/// The test is skipped when no step was taken unless `check` (a given
/// reference); `finite`: the reference's entries are all finite.
#[inline(always)]
fn solved<T: Real, B>(
    reference: &[T],
    jacobian: &[T],
    mut branch: B,
    square: &mut [T],
    (check, finite): (bool, bool),
    res: T,
    iterations: u32,
) -> Result<SliceSolution<T>, SolveError<T>>
where
    B: FnMut(&[T], &[T], &mut [T], bool) -> Result<(), (usize, T, T)>,
{
    if iterations == 0 && !check {
        return Ok(SliceSolution {
            residual: res,
            iterations,
        });
    }
    match branch(reference, jacobian, square, finite) {
        Ok(()) => Ok(SliceSolution {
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
}

/// `v` moved by a multiple of 2π to within π of `reference` when `revolute`.
#[inline(always)]
fn wrap_near<T: Real>(v: T, reference: T, revolute: bool) -> T {
    let d = v - reference;
    if revolute && d.abs() > T::PI {
        let (s, c) = d.sin_cos();
        reference + s.atan2(c)
    } else {
        v
    }
}

/// `delta` scaled so that no entry exceeds `max_step` in magnitude.
#[inline(always)]
fn clamp<T: Real>(delta: &mut [T], max_step: T) {
    let largest = slice_max_abs(delta);
    if largest > max_step {
        let scale = max_step / largest;
        for d in delta.iter_mut() {
            *d *= scale;
        }
    }
}

/// [`same_branch`](super::same_branch) at run-time sizes: `start` and `end`
/// are `r×np` row-major, `square` (`np·np`) is scratch. Buffers of the wrong
/// length fail the test (with NaN values). Inlined, so that the
/// const-generic [`same_branch`](super::same_branch) takes determinants at
/// sizes known at compile time.
#[inline(always)]
pub fn same_branch_slice<T: Real>(
    start: &[T],
    end: &[T],
    np: usize,
    r: usize,
    passive: PassiveSlices<'_>,
    square: &mut [T],
) -> Result<(), (usize, T, T)> {
    let finite = slice_max_abs(start).is_finite() && slice_max_abs(end).is_finite();
    branch_invariant(start, end, (np, r), passive, square, finite)
}

/// [`same_branch_slice`], told whether every entry of `start` and `end` is
/// finite (the solve has checked every J_cp it keeps): then the
/// determinants skip the rows with a zero in the pivot column.
#[inline(always)]
pub(super) fn branch_invariant<T: Real>(
    start: &[T],
    end: &[T],
    (np, r): (usize, usize),
    passive: PassiveSlices<'_>,
    square: &mut [T],
    finite: bool,
) -> Result<(), (usize, T, T)> {
    let differ = |a: T, b: T| !((a > T::ZERO && b > T::ZERO) || (a < T::ZERO && b < T::ZERO));
    if start.len() != r * np || end.len() != r * np || square.len() != np * np {
        return Err((0, T::NAN, T::NAN));
    }
    if np == 0 {
        return Ok(());
    }
    if np < r {
        // The Gram matrices are dense (and may overflow): no rows to skip.
        gram(square, start, start, np);
        let a = eliminate_determinant(square, np, false);
        gram(square, start, end, np);
        let b = eliminate_determinant(square, np, false);
        return if differ(a, b) { Err((0, a, b)) } else { Ok(()) };
    }
    for block in 0..np {
        if !passive.column_block.contains(&block) {
            continue;
        }
        let a = block_determinant(square, start, np, passive, block, finite);
        let b = block_determinant(square, end, np, passive, block, finite);
        if differ(a, b) {
            return Err((block, a, b));
        }
    }
    Ok(())
}

/// det of the diagonal block `block` of a square J_cp `j` (`np×np`): its
/// `k` columns and (up to `k`) rows gathered in order into a `k×k` matrix at
/// the start of `square`, rows it lacks (an inconsistent `passive`) left as
/// identity rows. The same value as the block in the corner of an `np×np`
/// identity, at `k³/3` instead of `np³/3` multiply–adds; a J_cp of one
/// block is copied whole.
#[inline(always)]
fn block_determinant<T: Real>(
    square: &mut [T],
    j: &[T],
    np: usize,
    passive: PassiveSlices<'_>,
    block: usize,
    finite: bool,
) -> T {
    let k = passive
        .column_block
        .iter()
        .fold(0usize, |k, &cb| k.wrapping_add(usize::from(cb == block)));
    if k == np && passive.row_block.iter().all(|&rb| rb == block) {
        // J_cp is this one block: its own determinant, at the solve's size.
        copy(square, j);
        return eliminate_determinant(square, np, finite);
    }
    let Some(b) = square.get_mut(..k.wrapping_mul(k)) else {
        return T::NAN;
    };
    for (row, i) in b.chunks_exact_mut(k.max(1)).zip(0..k) {
        for (v, c) in row.iter_mut().zip(0..k) {
            *v = if i == c { T::ONE } else { T::ZERO };
        }
    }
    let mut dst_rows = b.chunks_exact_mut(k.max(1));
    for (src, &rb) in j.chunks_exact(np.max(1)).zip(passive.row_block.iter()) {
        if rb != block {
            continue;
        }
        let Some(dst) = dst_rows.next() else {
            break;
        };
        let mut dst_cols = dst.iter_mut();
        for (&v, &cb) in src.iter().zip(passive.column_block.iter()) {
            if cb == block {
                if let Some(d) = dst_cols.next() {
                    *d = v;
                }
            }
        }
    }
    eliminate_determinant(b, k, finite)
}

/// `g ← aᵀ b` for row-major `r×np` matrices `a`, `b` (`g` is `np×np`).
#[inline(always)]
fn gram<T: Real>(g: &mut [T], a: &[T], b: &[T], np: usize) {
    for v in g.iter_mut() {
        *v = T::ZERO;
    }
    for (ra, rb) in a.chunks_exact(np.max(1)).zip(b.chunks_exact(np.max(1))) {
        for (gi, &ai) in g.chunks_exact_mut(np.max(1)).zip(ra.iter()) {
            for (gij, &bj) in gi.iter_mut().zip(rb.iter()) {
                *gij += ai * bj;
            }
        }
    }
}
