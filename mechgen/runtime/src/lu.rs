//! LU factorisation with partial pivoting, for the square case `n_p = r` of the paper:
//! `J_cp X = J_ca` gives `X = J_cp⁻¹ J_ca` (eq. 7–8) and the Newton step
//! `J_cp Δθ_p = −c` of the loop-closure solver.

use crate::matrix::Matrix;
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

/// The one rank tolerance of mechgen: a pivot (LU, the generated elimination),
/// a diagonal entry of R (QR) or a singular value counts as zero when it is at
/// most `n·ε·s`, with `n` the number of rows (of the larger side, for the
/// singular values), `ε` the machine epsilon of `T` and `s` the scale of the
/// matrix (`max|a|` for LU and the generated elimination, the largest column
/// norm for QR, `σ_max` for the singular values). `mechgen check`, the margins
/// of `prepare` and the generated code all decide "singular" with it.
#[inline]
pub fn rank_tolerance<T: Real>(n: usize, scale: T) -> T {
    T::from_f64(n as f64) * T::EPSILON * scale
}

/// The largest absolute entry of a slice (NaN if one is NaN; `0` if empty).
/// Four running maxima, compared without branches: no chain of dependent
/// compares, no mispredicted jumps (2–3× faster than one running maximum,
/// the same value).
#[inline(always)]
pub(crate) fn slice_max_abs<T: Real>(v: &[T]) -> T {
    let larger = |a: T, b: T| if b > a { b } else { a };
    let mut m = [T::ZERO; 4];
    let mut nan = false;
    let (quads, rest) = v.as_chunks::<4>();
    for quad in quads {
        for (mi, &x) in m.iter_mut().zip(quad) {
            let ax = x.abs();
            nan |= ax.is_nan();
            *mi = larger(*mi, ax);
        }
    }
    for (mi, &x) in m.iter_mut().zip(rest) {
        let ax = x.abs();
        nan |= ax.is_nan();
        *mi = larger(*mi, ax);
    }
    if nan {
        T::NAN
    } else {
        larger(larger(m[0], m[1]), larger(m[2], m[3]))
    }
}

/// Solves `a·x = b` for `x` (`N`×`M`) by LU factorisation with partial pivoting.
///
/// Fails with [`Singular`] when a pivot satisfies `|p| ≤ N·ε·max|a|`
/// ([`rank_tolerance`]; which includes the zero matrix), when any entry of `a`
/// or `b` is not finite, or when the result overflows. `N = 0` returns the
/// empty matrix. Cost `N³/3 + N²M` multiply–adds; no allocation, no panic.
/// The same routine as [`lu_solve_slice`], at sizes known at compile time.
#[inline]
pub fn lu_solve<T: Real, const N: usize, const M: usize>(
    a: &Matrix<T, N, N>,
    b: &Matrix<T, N, M>,
) -> Result<Matrix<T, N, M>, Singular<T>> {
    let mut a = *a;
    let mut x = *b;
    lu_solve_slice(a.as_flattened_mut(), x.as_flattened_mut(), N, M)?;
    Ok(x)
}

/// [`lu_solve`] at run-time sizes: `a` is `n`×`n`, `x` is `n`×`m`, both
/// row-major; `x` holds `b` on entry and the solution on success, `a` is
/// overwritten by its factors. Slices of the wrong length are refused as
/// [`Singular::non_finite`]. No allocation, no panic.
#[inline(always)]
pub fn lu_solve_slice<T: Real>(
    a: &mut [T],
    x: &mut [T],
    n: usize,
    m: usize,
) -> Result<(), Singular<T>> {
    if a.len() != n * n || x.len() != n * m {
        return Err(Singular::non_finite());
    }
    let scale = slice_max_abs(a);
    if !scale.is_finite() || !slice_max_abs(x).is_finite() {
        return Err(Singular::non_finite());
    }
    let tol = rank_tolerance(n, scale);
    // Rows as `chunks_exact(n)` (n ≥ 1 inside the loop) and checked ranges:
    // nothing here can index out of bounds, and the checks stay out of the
    // inner loops.
    for k in 0..n {
        let (p, best) = pivot(a, n, k);
        if best <= tol {
            return Err(Singular {
                pivot: k,
                magnitude: best,
            });
        }
        swap_rows(a, n, k, p);
        swap_rows(x, m, k, p);
        let Some((top, below)) = a.split_at_mut_checked((k + 1) * n) else {
            return Err(Singular::non_finite());
        };
        let (akk, pivot_tail) = split_diagonal(top, n, k);
        // |a[k][k]| = best > tol ≥ 0: the division is safe.
        let inv = T::ONE / akk;
        let Some((xtop, xbelow)) = x.split_at_mut_checked((k + 1) * m) else {
            return Err(Singular::non_finite());
        };
        let x_pivot = xtop.get(k * m..).unwrap_or(&[]);
        let mut x_rows = xbelow.chunks_exact_mut(m.max(1));
        for row in below.chunks_exact_mut(n) {
            let x_row = x_rows.next().unwrap_or(&mut []);
            let Some((lk, tail)) = row.get_mut(k..).and_then(|r| r.split_first_mut()) else {
                continue;
            };
            let l = *lk * inv;
            if l == T::ZERO {
                continue;
            }
            *lk = l;
            for (v, &akj) in tail.iter_mut().zip(pivot_tail) {
                *v -= l * akj;
            }
            for (v, &xkj) in x_row.iter_mut().zip(x_pivot) {
                *v -= l * xkj;
            }
        }
    }

    // Back substitution with the upper triangle; every diagonal entry passed the
    // pivot test above.
    back_substitute(a, x, n, m);

    if slice_max_abs(x).is_finite() {
        Ok(())
    } else {
        Err(Singular::non_finite())
    }
}

/// Solves `U x = y` in place: `U` is the upper triangle of the first `n` rows
/// of `a` (rows of `n` entries), `y` the first `n` rows of `x` (rows of `m`
/// entries), overwritten by the solution. The diagonal has passed a pivot
/// test (LU here, the QR of [`crate::lstsq_slice`]).
#[inline(always)]
pub(crate) fn back_substitute<T: Real>(a: &[T], x: &mut [T], n: usize, m: usize) {
    for k in (0..n).rev() {
        let row = a.get(k * n..(k + 1) * n).unwrap_or(&[]);
        let Some((xtop, xbelow)) = x.split_at_mut_checked((k + 1) * m) else {
            return;
        };
        let xk = xtop.get_mut(k * m..).unwrap_or(&mut []);
        // x_k −= a[k][i] x_i for i > k: the rows of `xbelow` in order
        // (chunks, not index arithmetic: nothing here can overflow).
        let upper = row.get(k.wrapping_add(1)..).unwrap_or(&[]);
        for (&aki, xi) in upper.iter().zip(xbelow.chunks_exact(m.max(1))) {
            for (v, &xij) in xk.iter_mut().zip(xi.iter()) {
                *v -= aki * xij;
            }
        }
        let d = row.get(k).copied().unwrap_or(T::ONE);
        for v in xk.iter_mut() {
            *v /= d;
        }
    }
}

/// Partial pivoting at step `k` of an `n`×`n` row-major `a`: the row
/// `p ≥ k` with the largest `|a[p][k]|` (the first of equals) and that
/// magnitude; a NaN is never chosen over a number (see [`determinant_slice`]
/// for the NaN-propagating variant).
#[inline(always)]
fn pivot<T: Real>(a: &[T], n: usize, k: usize) -> (usize, T) {
    // Column k from row k down: every n-th entry from a[k][k].
    let mut column = a.get(k * n + k..).unwrap_or(&[]).iter().step_by(n.max(1));
    let mut best = column.next().map_or(T::ZERO, |v| v.abs());
    let mut p = k;
    for (i, v) in ((k + 1)..n).zip(column) {
        let v = v.abs();
        if v > best {
            best = v;
            p = i;
        }
    }
    (p, best)
}

/// Row `k` of `top` (rows of `n`, `top` holding at least `k + 1` of them)
/// from its diagonal on: `a[k][k]` and the entries right of it.
#[inline(always)]
fn split_diagonal<T: Real>(top: &[T], n: usize, k: usize) -> (T, &[T]) {
    match top.get(k * n + k..) {
        Some([d, tail @ ..]) => (*d, tail),
        _ => (T::ONE, &[]),
    }
}

/// Swaps rows `i ≤ j` of a row-major matrix with rows of `cols` entries.
#[inline(always)]
fn swap_rows<T: Real>(a: &mut [T], cols: usize, i: usize, j: usize) {
    if i == j {
        return;
    }
    if let Some((top, bottom)) = a.split_at_mut_checked(j * cols) {
        if let (Some(ri), Some(rj)) = (
            top.get_mut(i * cols..(i + 1) * cols),
            bottom.get_mut(..cols),
        ) {
            // Entry by entry: `swap_with_slice` asserts equal lengths, which
            // the optimiser cannot always prove at run-time sizes.
            for (a, b) in ri.iter_mut().zip(rj.iter_mut()) {
                core::mem::swap(a, b);
            }
        }
    }
}

/// The determinant of `a` by LU with partial pivoting (`1` for `N = 0`).
///
/// Exactly `0` when a pivot is exactly zero; NaN if an entry is NaN. Provided for
/// diagnostics (the sign tells the assembly mode); use the singular values for
/// conditioning. The same routine as [`determinant_slice`].
#[inline]
pub fn determinant<T: Real, const N: usize>(a: &Matrix<T, N, N>) -> T {
    let mut a = *a;
    determinant_slice(a.as_flattened_mut(), N)
}

/// [`determinant`] of a row-major `n`×`n` matrix at run-time size (`a` is
/// overwritten; NaN for a slice of the wrong length).
#[inline(always)]
pub fn determinant_slice<T: Real>(a: &mut [T], n: usize) -> T {
    eliminate_determinant(a, n, false)
}

/// The elimination of [`determinant_slice`]. With `skip_zero_rows` (for
/// matrices whose entries are all finite only: else a NaN or ±∞ in a
/// skipped row would not spread) the rows whose entry in the pivot column
/// is zero are left alone: the same value bit for bit (such a row changes
/// only in the sign of its zeros), in fewer operations for a sparse matrix.
#[inline(always)]
pub(crate) fn eliminate_determinant<T: Real>(a: &mut [T], n: usize, skip_zero_rows: bool) -> T {
    if a.len() != n * n {
        return T::NAN;
    }
    let mut det = T::ONE;
    for k in 0..n {
        // Partial pivoting as in `pivot`, but a NaN is chosen (and returned).
        let mut column = a.get(k * n + k..).unwrap_or(&[]).iter().step_by(n.max(1));
        let mut best = column.next().map_or(T::ZERO, |v| v.abs());
        let mut p = k;
        for (i, v) in ((k + 1)..n).zip(column) {
            let v = v.abs();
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
        if p != k {
            swap_rows(a, n, k, p);
            det = -det;
        }
        let Some((top, below)) = a.split_at_mut_checked((k + 1) * n) else {
            return T::NAN;
        };
        let (akk, pivot_tail) = split_diagonal(top, n, k);
        det *= akk;
        for row in below.chunks_exact_mut(n) {
            let Some((lk, tail)) = row.get_mut(k..).and_then(|r| r.split_first_mut()) else {
                continue;
            };
            if skip_zero_rows && *lk == T::ZERO {
                continue;
            }
            let l = *lk / akk;
            for (v, &akj) in tail.iter_mut().zip(pivot_tail) {
                *v -= l * akj;
            }
        }
    }
    det
}

#[cfg(test)]
mod tests {
    use super::slice_max_abs;

    #[test]
    fn largest_entry_at_every_position_and_length() {
        for n in 0..13usize {
            for at in 0..n.max(1) {
                let mut v: [f64; 12] = core::array::from_fn(|i| 0.1 * i as f64 - 0.3);
                let v = &mut v[..n];
                if let Some(x) = v.get_mut(at) {
                    *x = -7.0;
                }
                let expected = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                assert_eq!(slice_max_abs(v), expected, "n {n}, at {at}");
                if at < n {
                    v[at] = f64::NAN;
                    assert!(slice_max_abs(v).is_nan(), "n {n}, NaN at {at}");
                    v[at] = f64::NEG_INFINITY;
                    assert_eq!(slice_max_abs(v), f64::INFINITY, "n {n}, -inf at {at}");
                }
            }
        }
    }
}
