//! The control step's fast path for the common case the generator knows: `C = 0`
//! (`n_p = r`, no consistency rows: `N = I`) and a square task Jacobian
//! (`n_t = n_a`). There `G⁺[rhs; 0] = J̄_task⁻¹ rhs` (eq. 9, 26, 46) and the
//! null-space term vanishes, so the step is one Gauss–Jordan inverse instead of
//! the Jacobi eigen-decomposition of `AᵀA`.
//!
//! The damping rule needs σ_min only to decide whether `σ_min < ε`. The inverse
//! gives a certified lower bound, `σ_min ≥ 1/‖J̄⁻¹‖_F`; when that bound is at least
//! `ε` (and far above the rank tolerance) the step is undamped and this path is
//! exact. Otherwise (near a singularity) it returns `None` and the caller takes
//! the full decomposition, so the damping is the same as before. The σ_min it
//! reports is a power-iteration estimate of `1/σ_max(J̄⁻¹)` (an upper bound that
//! converges to σ_min; used only for the status).

use super::law::DlsParams;
use super::linalg::{at, put};
use crate::real::Real;

/// The smallest `n` for which this path is taken (smaller ones are as cheap
/// through the decomposition).
pub(crate) const MIN_SIZE: usize = 4;

/// Power-iteration steps for the reported σ_min.
const POWER_STEPS: usize = 8;

/// `u = J̄⁻¹ rhs` when `J̄` (`n`×`n`, row-major, stride `n`) is certified
/// undamped (see the module docs); returns the σ_min estimate. `a` and `inv`
/// hold `n`×`n` values, `x` and `y` `n` (callers' scratch; checked by the caller).
#[allow(clippy::too_many_arguments)]
pub(crate) fn square_step<T: Real>(
    j: &[T],
    n: usize,
    rhs: &[T],
    p: &DlsParams<T>,
    a: &mut [T],
    inv: &mut [T],
    x: &mut [T],
    y: &mut [T],
    u: &mut [T],
) -> Option<T> {
    let mut frobenius = T::ZERO;
    for i in 0..n {
        for k in 0..n {
            let v = at(j, i * n + k);
            frobenius += v * v;
            put(a, i * n + k, v);
            put(inv, i * n + k, if i == k { T::ONE } else { T::ZERO });
        }
    }
    let frobenius2 = frobenius;
    // |pivot| > tol·max(‖J̄‖_F, 1) ⇔ pivot² > tol²·max(‖J̄‖_F², 1).
    let tiny2 = p.rank_tolerance * p.rank_tolerance * frobenius2.max(T::ONE);
    // Gauss–Jordan with partial pivoting: a → I, inv → J̄⁻¹.
    for col in 0..n {
        let mut pivot_row = col;
        for r in col + 1..n {
            if at(a, r * n + col).abs() > at(a, pivot_row * n + col).abs() {
                pivot_row = r;
            }
        }
        let pivot = at(a, pivot_row * n + col);
        if pivot.is_nan() || pivot * pivot <= tiny2 {
            return None;
        }
        if pivot_row != col {
            for k in 0..n {
                swap(a, col * n + k, pivot_row * n + k);
                swap(inv, col * n + k, pivot_row * n + k);
            }
        }
        let scale = T::ONE / pivot;
        for k in 0..n {
            put(a, col * n + k, at(a, col * n + k) * scale);
            put(inv, col * n + k, at(inv, col * n + k) * scale);
        }
        for r in 0..n {
            let f = at(a, r * n + col);
            if r == col || f == T::ZERO {
                continue;
            }
            for k in 0..n {
                put(a, r * n + k, at(a, r * n + k) - f * at(a, col * n + k));
                put(
                    inv,
                    r * n + k,
                    at(inv, r * n + k) - f * at(inv, col * n + k),
                );
            }
        }
    }
    let mut inv_frobenius = T::ZERO;
    for i in 0..n * n {
        inv_frobenius += at(inv, i) * at(inv, i);
    }
    // σ_min² ≥ 1/‖J̄⁻¹‖_F², compared squared (no square root on this path).
    let lower2 = T::ONE / inv_frobenius;
    let floor2 = T::TWO * T::TWO * tiny2; // (2·tol·max(‖J̄‖_F, 1))²
    let certain = lower2.is_finite() && lower2 >= p.epsilon * p.epsilon && lower2 > floor2;
    if !certain {
        return None;
    }
    for i in 0..n {
        let mut acc = T::ZERO;
        for k in 0..n {
            acc += at(inv, i * n + k) * at(rhs, k);
        }
        put(u, i, acc);
    }
    // σ_max(J̄⁻¹) by power iteration on J̄⁻ᵀ J̄⁻¹ (scaled by the largest entry,
    // so that only the final estimate takes a square root: sqrt is a library
    // call on a Cortex-M4F).
    for k in 0..n {
        put(x, k, T::ONE);
    }
    for _ in 0..POWER_STEPS {
        mat_vec(inv, n, x, y, false);
        mat_vec(inv, n, y, x, true);
        let peak = (0..n).fold(T::ZERO, |m, k| m.max(at(x, k).abs()));
        if peak.is_nan() || peak <= T::ZERO {
            break;
        }
        let scale = T::ONE / peak;
        for k in 0..n {
            put(x, k, at(x, k) * scale);
        }
    }
    // ‖J̄⁻¹ x‖ / ‖x‖ ≤ σ_max(J̄⁻¹) for any x: σ_min ≤ ‖x‖ / ‖J̄⁻¹ x‖.
    mat_vec(inv, n, x, y, false);
    let (mut xx, mut yy) = (T::ZERO, T::ZERO);
    for k in 0..n {
        xx += at(x, k) * at(x, k);
        yy += at(y, k) * at(y, k);
    }
    let estimate = (xx / yy).sqrt();
    if estimate.is_finite() && estimate * estimate >= lower2 {
        Some(estimate)
    } else {
        Some(lower2.sqrt())
    }
}

/// `out = M v` (or `Mᵀ v`), `M` `n`×`n` row-major.
fn mat_vec<T: Real>(m: &[T], n: usize, v: &[T], out: &mut [T], transpose: bool) {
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

fn swap<T: Real>(x: &mut [T], i: usize, k: usize) {
    let (a, b) = (at(x, i), at(x, k));
    put(x, i, b);
    put(x, k, a);
}
