//! σ_min of the task Jacobian without an eigen-decomposition: inverse
//! iteration on `J Jᵀ`, i.e. power iteration on `B = (J Jᵀ)⁻¹ = Fᵀ F`, where
//! `F` is the inverse the control step has anyway (`J⁻¹` for a square `J`,
//! `L⁻¹` of the Cholesky factor `J Jᵀ = L Lᵀ` otherwise). `λ_max(B) = 1/σ_min²`
//! and its eigenvector is the left singular vector of σ_min, which changes
//! little from one control step to the next: the previous step's vector
//! ([`SigmaWarm`]) starts the iteration, so one or two products suffice.
//!
//! # Reliability test
//!
//! For a unit `x`, the Rayleigh quotient `μ = xᵀBx = ‖F x‖²` is at most
//! `λ_max(B)` (so `1/√μ ≥ σ_min`), and some eigenvalue of `B` lies within
//! `‖r‖ = ‖Bx − μx‖` of `μ`. That eigenvalue is the largest one when
//! `μ − ‖r‖ > trace(B) − μ` (every other eigenvalue of the positive
//! semi-definite `B` is at most `trace(B) − λ_max ≤ trace(B) − μ`). With also
//! `‖r‖ ≤ τ μ` (`τ = √ε`) the estimate is *certified*: `λ_max − μ ≤ ‖r‖²/gap`,
//! i.e. σ_min to about `ε` relative. `trace(B) = ‖F‖_F²` is known from `F`.
//! Nothing here takes a square root except the final `σ = 1/√μ` (a library
//! call on a Cortex-M4F).

use super::linalg::{at, put};
use crate::real::Real;
use core::cmp::Ordering::Greater;

/// Iterations of a warm-started estimate before it is declared unreliable
/// (where the damping needs it; one where the condition bound already says
/// "undamped").
pub const WARM_ITERATIONS: usize = 3;
/// Iterations from the cold start (the all-ones vector) where the damping
/// needs σ_min.
pub const COLD_ITERATIONS: usize = 8;
/// Iterations from the cold start where the condition bound already says
/// "undamped": σ_min is then only reported (an upper bound, rough).
pub const COLD_REPORT_ITERATIONS: usize = 2;

/// What the estimator did, over the steps of one [`SigmaWarm`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SigmaCounts {
    /// Steps whose σ_min came from (warm-started) inverse iteration.
    pub estimates: u32,
    /// Steps that took the full decomposition instead (first step, estimate
    /// not certified where the damping needs it, rank-deficient `J̄_task`).
    pub fallbacks: u32,
    /// Products `B x` computed in all.
    pub iterations: u32,
}

/// The controller's state between steps: the last left singular vector of
/// σ_min(J̄_task) (for `n_t` task rows) and the counts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SigmaWarm<T, const NT: usize> {
    /// The vector (any scale; meaningful when `valid`).
    pub vector: [T; NT],
    /// `false` before the first step: that step takes the full decomposition.
    pub valid: bool,
    /// What happened so far.
    pub counts: SigmaCounts,
}

impl<T: Real, const NT: usize> Default for SigmaWarm<T, NT> {
    fn default() -> Self {
        SigmaWarm {
            vector: [T::ZERO; NT],
            valid: false,
            counts: SigmaCounts::default(),
        }
    }
}

impl<T: Real, const NT: usize> SigmaWarm<T, NT> {
    /// The slice view taken by [`super::law::constrained_step_warm`].
    pub fn as_slices(&mut self) -> WarmSlices<'_, T> {
        WarmSlices {
            vector: &mut self.vector,
            valid: &mut self.valid,
            counts: &mut self.counts,
        }
    }
}

/// [`SigmaWarm`] over a slice (sizes known at run time: the interpreter).
pub struct WarmSlices<'a, T> {
    /// The vector (`n_t` values).
    pub vector: &'a mut [T],
    /// Whether `vector` holds the previous step's vector.
    pub valid: &'a mut bool,
    /// The counts.
    pub counts: &'a mut SigmaCounts,
}

/// One estimate of `μ ≈ λ_max(FᵀF) = 1/σ_min²`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Estimate<T> {
    /// The last Rayleigh quotient (≤ λ_max).
    pub mu: T,
    /// It passed the reliability test.
    pub certified: bool,
    /// Products used.
    pub iterations: usize,
}

/// Power iteration on `FᵀF` (`F` `n`×`n`, row-major) from `x` (overwritten by
/// the last iterate, scaled to a largest entry of 1); `trace` = `‖F‖_F²`;
/// `y`, `z`: `n` values of scratch. Stops when certified (module docs) or
/// after `max_iterations`.
#[inline(always)]
pub(crate) fn largest_eigenvalue<T: Real>(
    f: &[T],
    n: usize,
    trace: T,
    x: &mut [T],
    y: &mut [T],
    z: &mut [T],
    max_iterations: usize,
) -> Estimate<T> {
    let mut est = Estimate {
        mu: T::ZERO,
        certified: false,
        iterations: 0,
    };
    for it in 0..max_iterations {
        let mut xx = T::ZERO;
        for k in 0..n {
            xx += at(x, k) * at(x, k);
        }
        if xx.partial_cmp(&T::ZERO) != Some(Greater) || !xx.is_finite() {
            // Restart from the all-ones vector (counted, not converted: no
            // integer-to-double helper on an f32-only FPU).
            xx = T::ZERO;
            for k in 0..n {
                put(x, k, T::ONE);
                xx += T::ONE;
            }
        }
        mat_vec(f, n, x, y, false);
        let mut yy = T::ZERO;
        for k in 0..n {
            yy += at(y, k) * at(y, k);
        }
        let mu = yy / xx;
        mat_vec(f, n, y, z, true);
        let mut rr = T::ZERO;
        let mut peak = T::ZERO;
        for k in 0..n {
            let d = at(z, k) - mu * at(x, k);
            rr += d * d;
            peak = peak.max(at(z, k).abs());
        }
        let r2 = rr / xx;
        est = Estimate {
            mu,
            certified: false,
            iterations: it + 1,
        };
        let gap = mu + mu - trace;
        if mu.is_finite() && gap > T::ZERO && r2 < gap * gap && r2 <= T::EPSILON * mu * mu {
            est.certified = true;
        }
        if peak.partial_cmp(&T::ZERO) != Some(Greater) || !peak.is_finite() {
            break;
        }
        let scale = T::ONE / peak;
        for k in 0..n {
            put(x, k, at(z, k) * scale);
        }
        if est.certified {
            break;
        }
    }
    est
}

/// `out = M v` (or `Mᵀ v`), `M` `n`×`n` row-major.
#[inline(always)]
pub(crate) fn mat_vec<T: Real>(m: &[T], n: usize, v: &[T], out: &mut [T], transpose: bool) {
    for i in 0..n {
        let mut acc = T::ZERO;
        for k in 0..n {
            let e = if transpose {
                at(m, k * n + i)
            } else {
                at(m, i * n + k)
            };
            acc += e * at(v, k);
        }
        put(out, i, acc);
    }
}
