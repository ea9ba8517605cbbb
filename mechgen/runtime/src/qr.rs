//! Householder QR for the general case `n_p < r` (paper-mechanisms.md, "The general
//! case"): with `J_cp` (`r`×`n_p`) of full column rank,
//!
//! * `θ̇_p = −J_cp⁺ J_ca θ̇_a` and `J̄ = J_ma − J_mp J_cp⁺ J_ca` (eq. 7–8 generalised),
//! * the active rates must satisfy `C θ̇_a = 0`, whose `r − n_p` independent rows are
//!   `C = Q₂ᵀ J_ca`, with `J_cp = [Q₁ Q₂] [R₁; 0]` and `Q₂` an orthonormal basis of the
//!   left null space of `J_cp` (the same constraint as `(I − J_cp J_cp⁺) J_ca = Q₂Q₂ᵀJ_ca`).
//!
//! Every function takes `A` as `R`×`P` with `P ≤ R` (checked at compile time) and
//! never panics or allocates.

use crate::lu::{back_substitute, rank_tolerance, slice_max_abs, Singular};
use crate::matrix::{zeros, Matrix};
use crate::Real;

/// The Euclidean norm of column `j` of the row-major `a` (rows of `p` entries)
/// from row `from` down, scaled against overflow and underflow (finite input
/// assumed).
#[inline(always)]
fn column_norm<T: Real>(a: &[T], p: usize, j: usize, from: usize) -> T {
    let mut m = T::ZERO;
    for row in a.chunks_exact(p.max(1)).skip(from) {
        if let Some(&x) = row.get(j) {
            m = m.max(x.abs());
        }
    }
    if m == T::ZERO {
        return m;
    }
    let mut s = T::ZERO;
    for row in a.chunks_exact(p.max(1)).skip(from) {
        if let Some(&x) = row.get(j) {
            let y = x / m;
            s += y * y;
        }
    }
    m * s.sqrt()
}

/// Reduces `a` (`r`×`p`, row-major, `p ≤ r`) to upper-triangular `R₁` (in its
/// first `p` rows) by `p` Householder reflections, applying them to `b`
/// (`r`×`m`) as well, which becomes `Qᵀb`.
///
/// Fails if an entry is not finite, the sizes do not match, or a diagonal
/// entry `|R_jj|` is at most `r·ε·(largest column norm of a)`
/// ([`crate::rank_tolerance`]).
#[inline(always)]
fn householder<T: Real>(
    a: &mut [T],
    b: &mut [T],
    r: usize,
    p: usize,
    m: usize,
) -> Result<(), Singular<T>> {
    if p > r || a.len() != r * p || b.len() != r * m {
        return Err(Singular::non_finite());
    }
    if !slice_max_abs(a).is_finite() || !slice_max_abs(b).is_finite() {
        return Err(Singular::non_finite());
    }
    let mut scale = T::ZERO;
    for j in 0..p {
        scale = scale.max(column_norm(a, p, j, 0));
    }
    let tol = rank_tolerance(r, scale);

    for j in 0..p {
        let sigma = column_norm(a, p, j, j);
        if sigma <= tol {
            return Err(Singular {
                pivot: j,
                magnitude: sigma,
            });
        }
        // H = I − τ v vᵀ with v_j = 1 maps the column to β e_j (LAPACK's dlarfg):
        // β = −sign(x₀)σ, τ = (β − x₀)/β ∈ [1, 2], v_i = x_i / (x₀ − β);
        // |β| = σ > 0 and |x₀ − β| = |x₀| + σ > 0, so both divisions are safe.
        // v_i (i > j) is kept below the diagonal of column j until the
        // reflection has been applied, then that part is zeroed.
        let x0 = a.get(j * p + j).copied().unwrap_or(T::ZERO);
        let beta = -sigma.copysign(x0);
        let tau = (beta - x0) / beta;
        let denom = x0 - beta;
        for row in a.chunks_exact_mut(p).skip(j + 1) {
            if let Some(x) = row.get_mut(j) {
                *x /= denom;
            }
        }
        if let Some(x) = a.get_mut(j * p + j) {
            *x = beta;
        }
        let v = |a: &[T], i: usize| -> T {
            if i == j {
                T::ONE
            } else {
                a.get(i * p + j).copied().unwrap_or(T::ZERO)
            }
        };
        for c in (j + 1)..p {
            let mut s = T::ZERO;
            for (i, row) in a.chunks_exact(p).enumerate().skip(j) {
                s += v(a, i) * row.get(c).copied().unwrap_or(T::ZERO);
            }
            s *= tau;
            for i in j..r {
                let vi = v(a, i);
                if let Some(x) = a.get_mut(i * p + c) {
                    *x -= s * vi;
                }
            }
        }
        for c in 0..m {
            let mut s = T::ZERO;
            for (i, row) in b.chunks_exact(m.max(1)).enumerate().skip(j) {
                s += v(a, i) * row.get(c).copied().unwrap_or(T::ZERO);
            }
            s *= tau;
            for (i, row) in b.chunks_exact_mut(m.max(1)).enumerate().skip(j) {
                if let Some(x) = row.get_mut(c) {
                    *x -= s * v(a, i);
                }
            }
        }
        for row in a.chunks_exact_mut(p).skip(j + 1) {
            if let Some(x) = row.get_mut(j) {
                *x = T::ZERO;
            }
        }
    }
    Ok(())
}

/// [`lstsq`] at run-time sizes: `a` is `r`×`p` (`p ≤ r`) and `b` is `r`×`m`,
/// both row-major and overwritten; on success the first `p·m` entries of `b`
/// are `X = A⁺B` (row-major `p`×`m`) and the remaining `(r − p)·m` are `Q₂ᵀB`
/// (the least-squares residual, and the consistency rows of the general case).
/// The same routine as the const-generic solvers; no allocation, no panic.
#[inline(always)]
pub fn lstsq_slice<T: Real>(
    a: &mut [T],
    b: &mut [T],
    r: usize,
    p: usize,
    m: usize,
) -> Result<(), Singular<T>> {
    householder(a, b, r, p, m)?;
    // R₁ is the upper triangle of the first p rows (rows of p entries).
    back_substitute(a, b, p, m);
    if slice_max_abs(b).is_finite() {
        Ok(())
    } else {
        Err(Singular::non_finite())
    }
}

/// `(X, Q₂ᵀB)` of `A X ≈ B` at sizes known at compile time, by [`lstsq_slice`].
#[allow(clippy::type_complexity)]
#[inline(always)]
fn solve_with_rest<T: Real, const R: usize, const P: usize, const M: usize>(
    a: &Matrix<T, R, P>,
    b: &Matrix<T, R, M>,
) -> Result<Matrix<T, R, M>, Singular<T>> {
    const { assert!(P <= R, "QR needs at least as many rows as columns (P <= R)") }
    let mut a = *a;
    let mut qtb = *b;
    lstsq_slice(a.as_flattened_mut(), qtb.as_flattened_mut(), R, P, M)?;
    Ok(qtb)
}

/// Least squares: `X = A⁺B`, minimising `‖A X − B‖` column by column, for `A` (`R`×`P`,
/// `P ≤ R`) of full column rank.
///
/// Same as [`lstsq_with_null`] without the null-space part; usable where
/// `K = R − P` cannot be named (it is what [`crate::solve_closure`] calls).
/// `P = 0` gives the empty matrix.
pub fn lstsq<T: Real, const R: usize, const P: usize, const M: usize>(
    a: &Matrix<T, R, P>,
    b: &Matrix<T, R, M>,
) -> Result<Matrix<T, P, M>, Singular<T>> {
    let qtb = solve_with_rest(a, b)?;
    let mut x = zeros::<T, P, M>();
    for (dst, src) in x.iter_mut().zip(qtb.iter()) {
        *dst = *src;
    }
    Ok(x)
}

/// Least squares with the left null space: returns `(X, Q₂ᵀB)` where `X = A⁺B`
/// (`P`×`M`) and `Q₂` (`R`×`K`, `K = R − P`, checked at compile time) is an
/// orthonormal basis of the left null space of `A` (`Q₂ᵀA = 0`, `Q₂ᵀQ₂ = I`).
///
/// With `A = J_cp`, `B = J_ca` this gives `J_cp⁺ J_ca` for `J̄ = J_ma − J_mp J_cp⁺ J_ca`
/// and the consistency matrix `C = Q₂ᵀ J_ca` (`r − n_p` rows; `C θ̇_a = 0` is the
/// constraint on the active rates). `‖Q₂ᵀB‖` is also the least-squares residual norm.
///
/// `P = 0`: `X` is empty and `Q₂ = I`, so the second result is `B`.
/// Fails with [`Singular`] on rank deficiency (`|R_jj| ≤ R·ε·max column norm`) or a
/// non-finite entry.
#[allow(clippy::type_complexity)]
pub fn lstsq_with_null<T: Real, const R: usize, const P: usize, const M: usize, const K: usize>(
    a: &Matrix<T, R, P>,
    b: &Matrix<T, R, M>,
) -> Result<(Matrix<T, P, M>, Matrix<T, K, M>), Singular<T>> {
    const { assert!(P + K == R, "lstsq_with_null needs K = R - P") }
    let qtb = solve_with_rest(a, b)?;
    let mut x = zeros::<T, P, M>();
    for (dst, src) in x.iter_mut().zip(qtb.iter()) {
        *dst = *src;
    }
    let mut c = zeros::<T, K, M>();
    for (dst, src) in c.iter_mut().zip(qtb.iter().skip(P)) {
        *dst = *src;
    }
    Ok((x, c))
}

/// `Q₂ᵀ` (`K`×`R`, `K = R − P`): the rows are an orthonormal basis of the left null
/// space of `A` (`R`×`P`, full column rank). The same basis as [`lstsq_with_null`]
/// uses.
pub fn left_null_space<T: Real, const R: usize, const P: usize, const K: usize>(
    a: &Matrix<T, R, P>,
) -> Result<Matrix<T, K, R>, Singular<T>> {
    let (_, q2t) = lstsq_with_null::<T, R, P, R, K>(a, &crate::matrix::identity::<T, R>())?;
    Ok(q2t)
}
