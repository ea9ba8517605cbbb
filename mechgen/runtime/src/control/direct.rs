//! The control step's direct path for the case the generator knows
//! structurally: `C = 0` (`n_p = r`: no consistency rows, `N = I`, no
//! null-space basis) and `n_t ≤ n_a`. There the step of [`super::law`] is
//! `u = J̄ᵀ (J̄ J̄ᵀ + λ² I)⁻¹ (rhs − J̄ ū) + ū` (eq. 9, 26, 46 with damping and
//! the null-space term; `= J̄⁻¹ rhs` for a square undamped `J̄`), computed
//! without the Jacobi eigen-decomposition of `AᵀA`:
//!
//! * square `J̄`: one Gauss–Jordan inverse `F = J̄⁻¹` (LU with partial
//!   pivoting, carried to the inverse), for every size from 1×1;
//! * `n_t < n_a` (redundant: the Panda's 6×7, the arms): the Cholesky factor
//!   `J̄ J̄ᵀ = L Lᵀ` (`n_t`×`n_t`) and `F = L⁻¹`;
//! * the cheap condition estimate `σ_min² ≥ 1/‖F‖_F²` (`‖F‖_F² = trace (J̄J̄ᵀ)⁻¹
//!   = Σ σ_i⁻²`) decides "undamped" with certainty when it is at least `ε²`;
//! * below that, σ_min from [`super::sigma`] (inverse iteration, warm-started
//!   from the previous step's vector): when certified, `λ²` by the damping
//!   rule and a Cholesky solve of `J̄ J̄ᵀ + λ² I`; when not, or when `J̄` is
//!   (numerically) rank deficient, `None`: the caller takes the full
//!   decomposition, so the damping is the same as there.

use super::law::{damping_squared, DlsParams, Status};
use super::linalg::{at, put};
use super::sigma::{
    largest_eigenvalue, mat_vec, WarmSlices, COLD_ITERATIONS, COLD_REPORT_ITERATIONS,
    WARM_ITERATIONS,
};
use crate::real::Real;

/// Scratch of [`direct_step`]: three `n_t`×`n_t` matrices and five `n_t`-vectors.
pub(crate) struct Scratch<'a, T> {
    /// The matrix being factored (Gauss–Jordan copy, `J̄J̄ᵀ`, its Cholesky factor).
    pub m: &'a mut [T],
    /// `F`.
    pub f: &'a mut [T],
    /// The factor of `J̄J̄ᵀ + λ²I`.
    pub l: &'a mut [T],
    /// The cold-start iterate.
    pub x: &'a mut [T],
    /// Vectors.
    pub y: &'a mut [T],
    /// Vectors.
    pub z: &'a mut [T],
    /// `rhs − J̄ ū`.
    pub t: &'a mut [T],
    /// Vectors.
    pub s: &'a mut [T],
}

/// The direct step (module docs). `j` `nt`×`na` row-major, `nt ≤ na`; `ubar`
/// empty or `na`; the scratch is the caller's (checked there). `warm`: the
/// previous vector (`Some` with `valid`), or `None` for a cold start. Returns
/// the status and the iterations used, or `None` for "take the full
/// decomposition".
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn direct_step<T: Real>(
    j: &[T],
    nt: usize,
    na: usize,
    rhs: &[T],
    ubar: &[T],
    p: &DlsParams<T>,
    w: Scratch<'_, T>,
    warm: Option<&mut WarmSlices<'_, T>>,
    u: &mut [T],
) -> Option<(Status<T>, usize)> {
    let Scratch {
        m,
        f,
        l,
        x,
        y,
        z,
        t,
        s,
    } = w;
    let mut frobenius2 = T::ZERO;
    for i in 0..nt * na {
        frobenius2 += at(j, i) * at(j, i);
    }
    // |pivot| > tol·max(‖J̄‖_F, 1), compared squared.
    let tiny2 = p.rank_tolerance * p.rank_tolerance * frobenius2.max(T::ONE);
    if nt == na {
        gauss_jordan(j, nt, m, f, tiny2)?;
    } else {
        row_gram(j, nt, na, T::ZERO, m);
        // The pivots of J̄J̄ᵀ are on the scale of the squared pivots of J̄.
        cholesky(m, nt, tiny2)?;
        lower_inverse(m, nt, f);
    }
    let mut trace = T::ZERO;
    for i in 0..nt * nt {
        trace += at(f, i) * at(f, i);
    }
    // σ_min² ≥ 1/‖F‖_F²: undamped with certainty above ε².
    let lower2 = T::ONE / trace;
    let floor2 = T::TWO * T::TWO * tiny2; // (2·tol·max(‖J̄‖_F, 1))²
    let undamped = lower2.is_finite() && lower2 >= p.epsilon * p.epsilon && lower2 > floor2;

    // Where the bound already says "undamped", σ_min is only reported: one
    // product refines the warm vector (it converges over the steps), two
    // from the cold start.
    let (x, iterations) = match warm {
        Some(wm) => (&mut *wm.vector, if undamped { 1 } else { WARM_ITERATIONS }),
        None => {
            for k in 0..nt {
                put(x, k, T::ONE);
            }
            (
                x,
                if undamped {
                    COLD_REPORT_ITERATIONS
                } else {
                    COLD_ITERATIONS
                },
            )
        }
    };
    let est = largest_eigenvalue(f, nt, trace, x, y, z, iterations);
    let sigma2 = T::ONE / est.mu;
    let lambda2 = if undamped {
        T::ZERO
    } else if est.certified && sigma2 > floor2 {
        damping_squared(sigma2.sqrt(), p)
    } else {
        return None;
    };

    // t = rhs − J̄ ū.
    for i in 0..nt {
        let mut acc = at(rhs, i);
        if !ubar.is_empty() {
            for k in 0..na {
                acc -= at(j, i * na + k) * at(ubar, k);
            }
        }
        put(t, i, acc);
    }
    if lambda2 == T::ZERO && nt == na {
        // u = J̄⁻¹ rhs (the null-space term vanishes).
        mat_vec(f, nt, rhs, u, false);
    } else {
        // y = (J̄J̄ᵀ + λ²I)⁻¹ t: by F = L⁻¹ when undamped, else a new factor.
        if lambda2 == T::ZERO {
            mat_vec(f, nt, t, s, false);
            mat_vec(f, nt, s, y, true);
        } else {
            row_gram(j, nt, na, lambda2, l);
            cholesky(l, nt, T::ZERO)?;
            cholesky_solve(l, nt, t, s, y);
        }
        for k in 0..na {
            let mut acc = if ubar.is_empty() {
                T::ZERO
            } else {
                at(ubar, k)
            };
            for i in 0..nt {
                acc += at(j, i * na + k) * at(y, i);
            }
            put(u, k, acc);
        }
    }
    let status = Status {
        sigma_min: sigma2.sqrt(),
        lambda: lambda2.sqrt(),
        damping: lambda2 > T::ZERO,
        constraint_rank: 0,
        task_rank: nt,
        saturated: false,
        scale: T::ONE,
        ok: true,
    };
    Some((status, est.iterations))
}

/// Gauss–Jordan with partial pivoting: `f = J⁻¹` (`n`×`n`), `a` scratch;
/// `None` at a pivot with `pivot² ≤ tiny2` (or NaN).
#[inline(always)]
fn gauss_jordan<T: Real>(j: &[T], n: usize, a: &mut [T], f: &mut [T], tiny2: T) -> Option<()> {
    for i in 0..n {
        for k in 0..n {
            put(a, i * n + k, at(j, i * n + k));
            put(f, i * n + k, if i == k { T::ONE } else { T::ZERO });
        }
    }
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
                swap(f, col * n + k, pivot_row * n + k);
            }
        }
        let scale = T::ONE / pivot;
        for k in 0..n {
            put(a, col * n + k, at(a, col * n + k) * scale);
            put(f, col * n + k, at(f, col * n + k) * scale);
        }
        for r in 0..n {
            let g = at(a, r * n + col);
            if r == col || g == T::ZERO {
                continue;
            }
            for k in 0..n {
                put(a, r * n + k, at(a, r * n + k) - g * at(a, col * n + k));
                put(f, r * n + k, at(f, r * n + k) - g * at(f, col * n + k));
            }
        }
    }
    Some(())
}

/// `out = J Jᵀ + shift·I` (`J` `nt`×`na`; `out` `nt`×`nt`).
#[inline(always)]
fn row_gram<T: Real>(j: &[T], nt: usize, na: usize, shift: T, out: &mut [T]) {
    for i in 0..nt {
        for k in 0..=i {
            let mut acc = if i == k { shift } else { T::ZERO };
            for c in 0..na {
                acc += at(j, i * na + c) * at(j, k * na + c);
            }
            put(out, i * nt + k, acc);
            put(out, k * nt + i, acc);
        }
    }
}

/// In-place Cholesky `A = L Lᵀ` (lower triangle of `a`, `n`×`n`); `None` when
/// a pivot `d = L_ii²` is not above `tiny` (or NaN).
#[inline(always)]
fn cholesky<T: Real>(a: &mut [T], n: usize, tiny: T) -> Option<()> {
    for i in 0..n {
        for k in 0..=i {
            let mut acc = at(a, i * n + k);
            for c in 0..k {
                acc -= at(a, i * n + c) * at(a, k * n + c);
            }
            if i == k {
                if acc.partial_cmp(&tiny) != Some(core::cmp::Ordering::Greater) {
                    return None;
                }
                put(a, i * n + i, acc.sqrt());
            } else {
                put(a, i * n + k, acc / at(a, k * n + k));
            }
        }
        for k in i + 1..n {
            put(a, i * n + k, T::ZERO);
        }
    }
    Some(())
}

/// `f = L⁻¹` of a lower-triangular `L` with non-zero diagonal (`n`×`n`).
#[inline(always)]
fn lower_inverse<T: Real>(l: &[T], n: usize, f: &mut [T]) {
    for c in 0..n {
        for i in 0..n {
            let v = if i < c {
                T::ZERO
            } else if i == c {
                T::ONE / at(l, i * n + i)
            } else {
                let mut acc = T::ZERO;
                for k in c..i {
                    acc += at(l, i * n + k) * at(f, k * n + c);
                }
                -acc / at(l, i * n + i)
            };
            put(f, i * n + c, v);
        }
    }
}

/// `x = (L Lᵀ)⁻¹ b` by forward and back substitution; `s` scratch.
#[inline(always)]
fn cholesky_solve<T: Real>(l: &[T], n: usize, b: &[T], s: &mut [T], x: &mut [T]) {
    for i in 0..n {
        let mut acc = at(b, i);
        for k in 0..i {
            acc -= at(l, i * n + k) * at(s, k);
        }
        put(s, i, acc / at(l, i * n + i));
    }
    for i in (0..n).rev() {
        let mut acc = at(s, i);
        for k in i + 1..n {
            acc -= at(l, k * n + i) * at(x, k);
        }
        put(x, i, acc / at(l, i * n + i));
    }
}

#[inline(always)]
fn swap<T: Real>(x: &mut [T], i: usize, k: usize) {
    let (a, b) = (at(x, i), at(x, k));
    put(x, i, b);
    put(x, k, a);
}
