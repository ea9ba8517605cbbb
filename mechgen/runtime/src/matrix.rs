//! Fixed-size matrices as plain nested arrays.
//!
//! [`Matrix<T, R, C>`] is `[[T; C]; R]`: row-major, a list of `R` rows of `C` entries,
//! so `m[i][j]` is row `i`, column `j`, and a matrix literal reads as it is printed.
//! Every helper works for any sizes, including 0, and never panics (all indices come
//! from loops bounded by the array lengths).

use crate::Real;

/// An `R`×`C` matrix, row-major: `R` rows of `C` entries.
pub type Matrix<T, const R: usize, const C: usize> = [[T; C]; R];

/// The `R`×`C` zero matrix.
#[inline]
pub fn zeros<T: Real, const R: usize, const C: usize>() -> Matrix<T, R, C> {
    [[T::ZERO; C]; R]
}

/// The `N`×`N` identity matrix.
#[inline]
pub fn identity<T: Real, const N: usize>() -> Matrix<T, N, N> {
    let mut m = zeros::<T, N, N>();
    for i in 0..N {
        m[i][i] = T::ONE;
    }
    m
}

/// The product `a·b` of an `R`×`K` and a `K`×`C` matrix.
pub fn mat_mul<T: Real, const R: usize, const K: usize, const C: usize>(
    a: &Matrix<T, R, K>,
    b: &Matrix<T, K, C>,
) -> Matrix<T, R, C> {
    let mut out = zeros::<T, R, C>();
    for i in 0..R {
        for k in 0..K {
            let aik = a[i][k];
            for j in 0..C {
                out[i][j] += aik * b[k][j];
            }
        }
    }
    out
}

/// The transpose `aᵀ` (`C`×`R`) of an `R`×`C` matrix.
pub fn transpose<T: Real, const R: usize, const C: usize>(a: &Matrix<T, R, C>) -> Matrix<T, C, R> {
    let mut out = zeros::<T, C, R>();
    for i in 0..R {
        for j in 0..C {
            out[j][i] = a[i][j];
        }
    }
    out
}

/// `a − b·c`: the step `J̄ = J_ma − J_mp·X` of the reduced Jacobian (paper eq. 8, with
/// `X = J_cp⁻¹ J_ca`, or `X = J_cp⁺ J_ca` in the general case `n_p < r`).
pub fn mat_sub_mul<T: Real, const R: usize, const K: usize, const C: usize>(
    a: &Matrix<T, R, C>,
    b: &Matrix<T, R, K>,
    c: &Matrix<T, K, C>,
) -> Matrix<T, R, C> {
    let mut out = *a;
    for i in 0..R {
        for k in 0..K {
            let bik = b[i][k];
            for j in 0..C {
                out[i][j] -= bik * c[k][j];
            }
        }
    }
    out
}

/// The sum `a + b`.
pub fn mat_add<T: Real, const R: usize, const C: usize>(
    a: &Matrix<T, R, C>,
    b: &Matrix<T, R, C>,
) -> Matrix<T, R, C> {
    let mut out = *a;
    for i in 0..R {
        for j in 0..C {
            out[i][j] += b[i][j];
        }
    }
    out
}

/// The difference `a − b`.
pub fn mat_sub<T: Real, const R: usize, const C: usize>(
    a: &Matrix<T, R, C>,
    b: &Matrix<T, R, C>,
) -> Matrix<T, R, C> {
    let mut out = *a;
    for i in 0..R {
        for j in 0..C {
            out[i][j] -= b[i][j];
        }
    }
    out
}

/// The product `s·a` of a scalar and a matrix.
pub fn mat_scale<T: Real, const R: usize, const C: usize>(
    s: T,
    a: &Matrix<T, R, C>,
) -> Matrix<T, R, C> {
    let mut out = *a;
    for row in out.iter_mut() {
        for x in row.iter_mut() {
            *x *= s;
        }
    }
    out
}

/// The matrix–vector product `a·x`.
pub fn mat_vec<T: Real, const R: usize, const C: usize>(a: &Matrix<T, R, C>, x: &[T; C]) -> [T; R] {
    let mut out = [T::ZERO; R];
    for i in 0..R {
        let mut s = T::ZERO;
        for j in 0..C {
            s += a[i][j] * x[j];
        }
        out[i] = s;
    }
    out
}

/// The dot product `xᵀy`.
pub fn dot<T: Real, const N: usize>(x: &[T; N], y: &[T; N]) -> T {
    let mut s = T::ZERO;
    for i in 0..N {
        s += x[i] * y[i];
    }
    s
}

/// The largest absolute value of a vector's entries; `0` for an empty vector.
///
/// NaN if any entry is NaN (so `vec_max_abs(v).is_finite()` tells whether every
/// entry is finite).
pub fn vec_max_abs<T: Real, const N: usize>(v: &[T; N]) -> T {
    let mut m = T::ZERO;
    for &x in v.iter() {
        let ax = x.abs();
        // Once `m` is NaN neither test is true, so NaN sticks.
        if ax > m || ax.is_nan() {
            m = ax;
        }
    }
    m
}

/// The largest absolute value of a matrix's entries; `0` for an empty matrix.
///
/// NaN if any entry is NaN, +∞ if some entry is infinite and none is NaN: so
/// `max_abs(a).is_finite()` tells whether every entry is finite.
pub fn max_abs<T: Real, const R: usize, const C: usize>(a: &Matrix<T, R, C>) -> T {
    let mut m = T::ZERO;
    for row in a.iter() {
        let r = vec_max_abs(row);
        if r > m || r.is_nan() {
            m = r;
        }
    }
    m
}

/// The Euclidean norm `‖v‖₂` of a vector, scaled so that it neither overflows nor
/// underflows for finite entries. NaN if any entry is NaN, +∞ if any is infinite.
pub fn norm<T: Real, const N: usize>(v: &[T; N]) -> T {
    slice_norm(v)
}

/// [`norm`] of a slice.
#[inline(always)]
pub(crate) fn slice_norm<T: Real>(v: &[T]) -> T {
    let m = crate::lu::slice_max_abs(v);
    if !m.is_finite() || m == T::ZERO {
        return m;
    }
    let mut s = T::ZERO;
    for &x in v.iter() {
        let y = x / m;
        s += y * y;
    }
    m * s.sqrt()
}

/// `true` if every entry of the matrix is finite (no NaN, no ±∞).
pub fn all_finite<T: Real, const R: usize, const C: usize>(a: &Matrix<T, R, C>) -> bool {
    all_finite_rows(a)
}

/// `true` if every entry of the rows is finite: the sum of `0·x` over them is
/// 0 exactly then (`0·±∞` and `0·NaN` are NaN, which the sum keeps). One sum
/// per row and no branch per entry, so it is straight-line code after the
/// last entry (measured fewer instructions than a test and branch per entry
/// in the control step, BENCHMARKS.md, h14-control).
#[inline(always)]
pub fn all_finite_rows<T: Real, const C: usize>(rows: &[[T; C]]) -> bool {
    let mut acc = T::ZERO;
    for row in rows {
        let mut r = T::ZERO;
        for &x in row {
            r += x * T::ZERO;
        }
        acc += r;
    }
    acc == T::ZERO
}

/// `true` if every value is finite. What generated code tests instead of
/// [`all_finite`] on a result that the generator proved finite exactly when
/// these values are (the Jacobians of revolute chains: sines and cosines of
/// these angles, and bounded sums and products of them). Every test is made
/// (`&`, not `&&`): straight-line code.
#[inline]
pub fn all_finite_in<T: Real, const K: usize>(values: [T; K]) -> bool {
    let mut finite = true;
    for x in values {
        finite &= x.is_finite();
    }
    finite
}

/// A vector as a one-column matrix.
pub fn column<T: Real, const N: usize>(v: &[T; N]) -> Matrix<T, N, 1> {
    let mut out = [[T::ZERO; 1]; N];
    for (o, &x) in out.iter_mut().zip(v.iter()) {
        o[0] = x;
    }
    out
}
