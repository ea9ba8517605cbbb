//! Slice linear algebra for the control laws: sizes are arguments, storage is
//! the caller's (row-major, with an explicit row stride), nothing allocates,
//! every loop is bounded.

use crate::real::Real;

/// Maximum number of cyclic Jacobi sweeps of [`sym_eigen`].
pub const EIGEN_SWEEPS: usize = 40;

/// Eigen-decomposition of the symmetric `n`×`n` matrix `a` (row stride `s`) by
/// cyclic Jacobi rotations. On return the diagonal of `a` holds the eigenvalues
/// sorted in decreasing order and the columns `0..n` of `v` (stride `s`) the
/// matching orthonormal eigenvectors. Returns the sweeps used.
///
/// Jacobi is chosen over QR iterations because it is short, needs no extra
/// storage, and is accurate for the small (≤ 8×8) Gram matrices it is used on.
pub fn sym_eigen<T: Real>(a: &mut [T], v: &mut [T], n: usize, s: usize) -> usize {
    for i in 0..n {
        for j in 0..n {
            v[i * s + j] = if i == j { T::ONE } else { T::ZERO };
        }
    }
    let mut sweeps = 0;
    for sweep in 0..EIGEN_SWEEPS {
        sweeps = sweep;
        let mut off = T::ZERO;
        let mut diag = T::ZERO;
        for i in 0..n {
            diag += a[i * s + i] * a[i * s + i];
            for j in 0..n {
                if i != j {
                    off += a[i * s + j] * a[i * s + j];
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
                let apq = a[p * s + q];
                if apq == T::ZERO {
                    continue;
                }
                let theta = (a[q * s + q] - a[p * s + p]) / (T::TWO * apq);
                let t = T::ONE.copysign(theta) / (theta.abs() + (theta * theta + T::ONE).sqrt());
                let c = T::ONE / (t * t + T::ONE).sqrt();
                let sn = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k * s + p], a[k * s + q]);
                    a[k * s + p] = c * akp - sn * akq;
                    a[k * s + q] = sn * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p * s + k], a[q * s + k]);
                    a[p * s + k] = c * apk - sn * aqk;
                    a[q * s + k] = sn * apk + c * aqk;
                }
                a[p * s + q] = T::ZERO;
                a[q * s + p] = T::ZERO;
                for k in 0..n {
                    let (vkp, vkq) = (v[k * s + p], v[k * s + q]);
                    v[k * s + p] = c * vkp - sn * vkq;
                    v[k * s + q] = sn * vkp + c * vkq;
                }
            }
        }
    }
    // Selection sort, decreasing, swapping eigenvector columns along.
    for i in 0..n {
        let mut best = i;
        for j in (i + 1)..n {
            if a[j * s + j] > a[best * s + best] {
                best = j;
            }
        }
        if best != i {
            a.swap(i * s + i, best * s + best);
            for k in 0..n {
                v.swap(k * s + i, k * s + best);
            }
        }
    }
    sweeps + 1
}

/// `out = Aᵀ A` for `A` `m`×`n` (stride `sa`); `out` `n`×`n` (stride `so`).
pub fn gram<T: Real>(a: &[T], m: usize, n: usize, sa: usize, out: &mut [T], so: usize) {
    for i in 0..n {
        for j in 0..n {
            let mut acc = T::ZERO;
            for k in 0..m {
                acc += a[k * sa + i] * a[k * sa + j];
            }
            out[i * so + j] = acc;
        }
    }
}

/// Singular values of `A` (`m`×`n`, stride `sa`), decreasing, into `sv`
/// (`min(m, n)` of them), from the eigenvalues of AᵀA; `work` holds 2 n² values.
/// Returns the count written.
pub fn singular_values_into<T: Real>(
    a: &[T],
    m: usize,
    n: usize,
    sa: usize,
    sv: &mut [T],
    work: &mut [T],
) -> usize {
    let (g, v) = work.split_at_mut(n * n);
    gram(a, m, n, sa, g, n);
    sym_eigen(g, v, n, n);
    let k = m.min(n);
    for i in 0..k {
        sv[i] = g[i * n + i].max(T::ZERO).sqrt();
    }
    k
}
