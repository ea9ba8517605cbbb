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

use crate::lu::Singular;
use crate::matrix::{max_abs, zeros, Matrix};
use crate::Real;

/// The Euclidean norm of column `j` of `a` from row `from` down, scaled against
/// overflow and underflow (finite input assumed).
fn column_norm<T: Real, const R: usize, const P: usize>(
    a: &Matrix<T, R, P>,
    j: usize,
    from: usize,
) -> T {
    let mut m = T::ZERO;
    for row in a.iter().skip(from) {
        if let Some(&x) = row.get(j) {
            m = m.max(x.abs());
        }
    }
    if m == T::ZERO {
        return m;
    }
    let mut s = T::ZERO;
    for row in a.iter().skip(from) {
        if let Some(&x) = row.get(j) {
            let y = x / m;
            s += y * y;
        }
    }
    m * s.sqrt()
}

/// Reduces `a` to upper-triangular `R₁` (in its first `P` rows) by `P` Householder
/// reflections, applying them to `b` as well, which becomes `Qᵀb`.
///
/// Fails if an entry is not finite or a diagonal entry `|R_jj|` is at most
/// `R·ε·(largest column norm of a)`.
fn householder<T: Real, const R: usize, const P: usize, const M: usize>(
    a: &mut Matrix<T, R, P>,
    b: &mut Matrix<T, R, M>,
) -> Result<(), Singular<T>> {
    const { assert!(P <= R, "QR needs at least as many rows as columns (P <= R)") }
    if !max_abs(a).is_finite() || !max_abs(b).is_finite() {
        return Err(Singular::non_finite());
    }
    let mut scale = T::ZERO;
    for j in 0..P {
        scale = scale.max(column_norm(a, j, 0));
    }
    let tol = crate::lu::rank_tolerance(R, scale);

    let mut v = [T::ZERO; R];
    for j in 0..P.min(R) {
        let sigma = column_norm(a, j, j);
        if sigma <= tol {
            return Err(Singular {
                pivot: j,
                magnitude: sigma,
            });
        }
        // H = I − τ v vᵀ with v_j = 1 maps the column to β e_j (LAPACK's dlarfg):
        // β = −sign(x₀)σ, τ = (β − x₀)/β ∈ [1, 2], v_i = x_i / (x₀ − β);
        // |β| = σ > 0 and |x₀ − β| = |x₀| + σ > 0, so both divisions are safe.
        let x0 = a[j][j];
        let beta = -sigma.copysign(x0);
        let tau = (beta - x0) / beta;
        let denom = x0 - beta;
        for i in 0..R {
            v[i] = if i < j {
                T::ZERO
            } else if i == j {
                T::ONE
            } else {
                a[i][j] / denom
            };
        }
        a[j][j] = beta;
        for i in (j + 1)..R {
            a[i][j] = T::ZERO;
        }
        for c in (j + 1)..P {
            let mut s = T::ZERO;
            for i in j..R {
                s += v[i] * a[i][c];
            }
            s *= tau;
            for i in j..R {
                a[i][c] -= s * v[i];
            }
        }
        for c in 0..M {
            let mut s = T::ZERO;
            for i in j..R {
                s += v[i] * b[i][c];
            }
            s *= tau;
            for i in j..R {
                b[i][c] -= s * v[i];
            }
        }
    }
    Ok(())
}

/// Solves `R₁ x = y` (upper-triangular `R₁` = the first `P` rows of `a`, `y` = the
/// first `P` rows of `qtb`).
fn back_substitute<T: Real, const R: usize, const P: usize, const M: usize>(
    a: &Matrix<T, R, P>,
    qtb: &Matrix<T, R, M>,
) -> Matrix<T, P, M> {
    let mut r1 = zeros::<T, P, P>();
    for (dst, src) in r1.iter_mut().zip(a.iter()) {
        *dst = *src;
    }
    let mut x = zeros::<T, P, M>();
    for (dst, src) in x.iter_mut().zip(qtb.iter()) {
        *dst = *src;
    }
    for k in (0..P).rev() {
        for i in (k + 1)..P {
            let rki = r1[k][i];
            for j in 0..M {
                let xij = x[i][j];
                x[k][j] -= rki * xij;
            }
        }
        // |R_kk| passed the rank test in `householder`.
        let d = r1[k][k];
        for j in 0..M {
            x[k][j] /= d;
        }
    }
    x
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
    let mut a = *a;
    let mut qtb = *b;
    householder(&mut a, &mut qtb)?;
    let x = back_substitute(&a, &qtb);
    if max_abs(&x).is_finite() {
        Ok(x)
    } else {
        Err(Singular::non_finite())
    }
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
    let mut a = *a;
    let mut qtb = *b;
    householder(&mut a, &mut qtb)?;
    let x = back_substitute(&a, &qtb);
    let mut c = zeros::<T, K, M>();
    for (dst, src) in c.iter_mut().zip(qtb.iter().skip(P)) {
        *dst = *src;
    }
    if max_abs(&x).is_finite() && max_abs(&c).is_finite() {
        Ok((x, c))
    } else {
        Err(Singular::non_finite())
    }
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
