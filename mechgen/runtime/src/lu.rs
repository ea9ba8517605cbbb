//! LU factorisation with partial pivoting, for the square case `n_p = r` of the paper:
//! `J_cp X = J_ca` gives `X = J_cp⁻¹ J_ca` (eq. 7–8) and the Newton step
//! `J_cp Δθ_p = −c` of the loop-closure solver.

use crate::matrix::{max_abs, Matrix};
use crate::Real;

/// A matrix found (numerically) singular, or unusable.
///
/// * Rank deficiency: `pivot` is the index of the elimination step (the column) whose
///   best pivot was too small, `magnitude` its absolute value (finite, `≥ 0`).
///   A zero matrix gives `pivot: 0, magnitude: 0`.
/// * Non-finite input (a NaN or ±∞ entry in the matrix or the right side), or a
///   result that overflowed: `pivot: 0, magnitude: T::INFINITY`
///   (see [`Singular::is_non_finite`]). NaN never comes out of these solvers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singular<T> {
    /// The step (column) at which the factorisation failed.
    pub pivot: usize,
    /// The absolute value of the rejected pivot, or +∞ for non-finite input.
    pub magnitude: T,
}

impl<T: Real> Singular<T> {
    /// The error for a non-finite input or an overflowed result.
    #[inline]
    pub fn non_finite() -> Self {
        Singular {
            pivot: 0,
            magnitude: T::INFINITY,
        }
    }

    /// `true` if this error reports non-finite input (or overflow), not rank deficiency.
    #[inline]
    pub fn is_non_finite(&self) -> bool {
        !self.magnitude.is_finite()
    }
}

impl<T: Real> core::fmt::Display for Singular<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.is_non_finite() {
            write!(f, "non-finite matrix entry or result")
        } else {
            write!(
                f,
                "singular matrix: pivot {} has magnitude {:?}",
                self.pivot, self.magnitude
            )
        }
    }
}

/// The rank tolerance `n·ε·max|a|` used by [`lu_solve`] and the QR solvers.
#[inline]
pub(crate) fn rank_tolerance<T: Real>(n: usize, max_abs_a: T) -> T {
    T::from_f64(n as f64) * T::EPSILON * max_abs_a
}

/// Solves `a·x = b` for `x` (`N`×`M`) by LU factorisation with partial pivoting.
///
/// Fails with [`Singular`] when a pivot satisfies `|p| ≤ N·ε·max|a|` (which includes
/// the zero matrix), when any entry of `a` or `b` is not finite, or when the result
/// overflows. `N = 0` returns the empty matrix. Cost `N³/3 + N²M` multiply–adds; no
/// allocation, no panic.
pub fn lu_solve<T: Real, const N: usize, const M: usize>(
    a: &Matrix<T, N, N>,
    b: &Matrix<T, N, M>,
) -> Result<Matrix<T, N, M>, Singular<T>> {
    let scale = max_abs(a);
    if !scale.is_finite() || !max_abs(b).is_finite() {
        return Err(Singular::non_finite());
    }
    let tol = rank_tolerance(N, scale);
    let mut a = *a;
    let mut x = *b;

    for k in 0..N {
        // Partial pivoting: the largest |a[i][k]|, i ≥ k.
        let mut p = k;
        let mut best = a[k][k].abs();
        for i in (k + 1)..N {
            let v = a[i][k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best <= tol {
            return Err(Singular {
                pivot: k,
                magnitude: best,
            });
        }
        // Swap rows k and p (written with the loop index so that every index is
        // provably in range).
        for i in (k + 1)..N {
            if i == p {
                a.swap(k, i);
                x.swap(k, i);
            }
        }
        // |a[k][k]| = best > tol ≥ 0: the division is safe.
        let inv = T::ONE / a[k][k];
        for i in (k + 1)..N {
            let l = a[i][k] * inv;
            if l == T::ZERO {
                continue;
            }
            a[i][k] = l;
            for j in (k + 1)..N {
                let akj = a[k][j];
                a[i][j] -= l * akj;
            }
            for j in 0..M {
                let xkj = x[k][j];
                x[i][j] -= l * xkj;
            }
        }
    }

    // Back substitution with the upper triangle; every diagonal entry passed the
    // pivot test above.
    for k in (0..N).rev() {
        for i in (k + 1)..N {
            let aki = a[k][i];
            for j in 0..M {
                let xij = x[i][j];
                x[k][j] -= aki * xij;
            }
        }
        let d = a[k][k];
        for j in 0..M {
            x[k][j] /= d;
        }
    }

    if max_abs(&x).is_finite() {
        Ok(x)
    } else {
        Err(Singular::non_finite())
    }
}

/// The determinant of `a` by LU with partial pivoting (`1` for `N = 0`).
///
/// Exactly `0` when a pivot is exactly zero; NaN if an entry is NaN. Provided for
/// diagnostics (the sign tells the assembly mode); use the singular values for
/// conditioning.
pub fn determinant<T: Real, const N: usize>(a: &Matrix<T, N, N>) -> T {
    let mut a = *a;
    let mut det = T::ONE;
    for k in 0..N {
        let mut p = k;
        let mut best = a[k][k].abs();
        for i in (k + 1)..N {
            let v = a[i][k].abs();
            if v > best || v.is_nan() {
                best = v;
                p = i;
            }
        }
        if best.is_nan() {
            return best;
        }
        if best == T::ZERO {
            return T::ZERO;
        }
        for i in (k + 1)..N {
            if i == p {
                a.swap(k, i);
                det = -det;
            }
        }
        let akk = a[k][k];
        det *= akk;
        for i in (k + 1)..N {
            let l = a[i][k] / akk;
            for j in (k + 1)..N {
                let akj = a[k][j];
                a[i][j] -= l * akj;
            }
        }
    }
    det
}
