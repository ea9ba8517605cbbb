//! Slice linear algebra for the control laws: sizes are arguments, storage is
//! the caller's (row-major, with an explicit row stride), nothing allocates,
//! every loop is bounded.
//!
//! No function here can panic: the sizes are checked once at the top (a slice
//! too short for them gives the documented early return), and every access
//! goes through `get`/`get_mut`, so no bounds check is left
//! in the optimised code.

use crate::real::Real;

/// Maximum number of cyclic Jacobi sweeps of [`sym_eigen`].
pub const EIGEN_SWEEPS: usize = 40;

/// Whether a slice of `len` values holds a `rows`×`cols` matrix with row
/// stride `stride` (every index `i·stride + j`, `i < rows`, `j < cols`, is in
/// range; without overflow).
pub(crate) fn fits(len: usize, rows: usize, cols: usize, stride: usize) -> bool {
    rows == 0
        || cols == 0
        || (rows - 1)
            .checked_mul(stride)
            .and_then(|x| x.checked_add(cols))
            .is_some_and(|end| end <= len)
}

/// `x[i]`, or zero when `i` is out of range (never, after a size check).
#[inline(always)]
pub(crate) fn at<T: Real>(x: &[T], i: usize) -> T {
    match x.get(i) {
        Some(&v) => v,
        None => T::ZERO,
    }
}

/// `x[i] = v`; nothing when `i` is out of range (never, after a size check).
#[inline(always)]
pub(crate) fn put<T: Real>(x: &mut [T], i: usize, v: T) {
    if let Some(e) = x.get_mut(i) {
        *e = v;
    }
}

/// `x[i] += v`; nothing when `i` is out of range (never, after a size check).
#[inline(always)]
pub(crate) fn add<T: Real>(x: &mut [T], i: usize, v: T) {
    if let Some(e) = x.get_mut(i) {
        *e += v;
    }
}

/// Swap `x[i]` and `x[j]`; nothing when either is out of range.
#[inline(always)]
fn swap<T>(x: &mut [T], i: usize, j: usize) {
    if i < x.len() && j < x.len() {
        x.swap(i, j);
    }
}

/// Eigen-decomposition of the symmetric `n`×`n` matrix `a` (row stride `s`) by
/// cyclic Jacobi rotations. On return the diagonal of `a` holds the eigenvalues
/// sorted in decreasing order and the columns `0..n` of `v` (stride `s`) the
/// matching orthonormal eigenvectors. Returns the sweeps used (at least 1), or
/// 0, with nothing written, when `a` or `v` is too short for `n`, `s`.
///
/// Jacobi is chosen over QR iterations because it is short, needs no extra
/// storage, and is accurate for the small (≤ 8×8) Gram matrices it is used on.
pub fn sym_eigen<T: Real>(a: &mut [T], v: &mut [T], n: usize, s: usize) -> usize {
    if !fits(a.len(), n, n, s) || !fits(v.len(), n, n, s) {
        return 0;
    }
    for i in 0..n {
        for j in 0..n {
            put(v, i * s + j, if i == j { T::ONE } else { T::ZERO });
        }
    }
    let mut sweeps = 0;
    for sweep in 0..EIGEN_SWEEPS {
        sweeps = sweep;
        let mut off = T::ZERO;
        let mut diag = T::ZERO;
        for i in 0..n {
            let aii = at(a, i * s + i);
            diag += aii * aii;
            for j in 0..n {
                if i != j {
                    let aij = at(a, i * s + j);
                    off += aij * aij;
                }
            }
        }
        // NaN input: `!(off > …)` stops instead of sweeping on NaN.
        let converged = off.partial_cmp(&(T::EPSILON * T::EPSILON * diag))
            != Some(core::cmp::Ordering::Greater);
        if converged || off == T::ZERO {
            break;
        }
        for p in 0..n {
            for q in (p + 1)..n {
                let apq = at(a, p * s + q);
                if apq == T::ZERO {
                    continue;
                }
                let theta = (at(a, q * s + q) - at(a, p * s + p)) / (T::TWO * apq);
                let t = T::ONE.copysign(theta) / (theta.abs() + (theta * theta + T::ONE).sqrt());
                let c = T::ONE / (t * t + T::ONE).sqrt();
                let sn = t * c;
                for k in 0..n {
                    let (akp, akq) = (at(a, k * s + p), at(a, k * s + q));
                    put(a, k * s + p, c * akp - sn * akq);
                    put(a, k * s + q, sn * akp + c * akq);
                }
                for k in 0..n {
                    let (apk, aqk) = (at(a, p * s + k), at(a, q * s + k));
                    put(a, p * s + k, c * apk - sn * aqk);
                    put(a, q * s + k, sn * apk + c * aqk);
                }
                put(a, p * s + q, T::ZERO);
                put(a, q * s + p, T::ZERO);
                for k in 0..n {
                    let (vkp, vkq) = (at(v, k * s + p), at(v, k * s + q));
                    put(v, k * s + p, c * vkp - sn * vkq);
                    put(v, k * s + q, sn * vkp + c * vkq);
                }
            }
        }
    }
    // Selection sort, decreasing, swapping eigenvector columns along.
    for i in 0..n {
        let mut best = i;
        for j in (i + 1)..n {
            if at(a, j * s + j) > at(a, best * s + best) {
                best = j;
            }
        }
        if best != i {
            swap(a, i * s + i, best * s + best);
            for k in 0..n {
                swap(v, k * s + i, k * s + best);
            }
        }
    }
    sweeps + 1
}

/// `out = Aᵀ A` for `A` `m`×`n` (stride `sa`); `out` `n`×`n` (stride `so`).
/// Nothing is written when `a` or `out` is too short for the sizes.
pub fn gram<T: Real>(a: &[T], m: usize, n: usize, sa: usize, out: &mut [T], so: usize) {
    if !fits(a.len(), m, n, sa) || !fits(out.len(), n, n, so) {
        return;
    }
    for i in 0..n {
        for j in 0..n {
            let mut acc = T::ZERO;
            for k in 0..m {
                acc += at(a, k * sa + i) * at(a, k * sa + j);
            }
            put(out, i * so + j, acc);
        }
    }
}

/// Singular values of `A` (`m`×`n`, stride `sa`), decreasing, into `sv`
/// (`min(m, n)` of them), from the eigenvalues of AᵀA; `work` holds 2 n² values.
/// Returns the count written: 0 when a slice is too short for the sizes.
pub fn singular_values_into<T: Real>(
    a: &[T],
    m: usize,
    n: usize,
    sa: usize,
    sv: &mut [T],
    work: &mut [T],
) -> usize {
    let k = m.min(n);
    let Some(nn) = n.checked_mul(n) else {
        return 0;
    };
    if !fits(a.len(), m, n, sa) || sv.len() < k {
        return 0;
    }
    let Some((g, v)) = work.split_at_mut_checked(nn) else {
        return 0;
    };
    if v.len() < nn {
        return 0;
    }
    gram(a, m, n, sa, g, n);
    sym_eigen(g, v, n, n);
    for (i, x) in sv.iter_mut().take(k).enumerate() {
        *x = at(g, i * n + i).max(T::ZERO).sqrt();
    }
    k
}
