//! Singular value decomposition by one-sided (Hestenes) Jacobi, for the singularity
//! analysis of paper Sec. 2, 3.1 and 4.5:
//!
//! * actuator (parallel) singularity: the smallest singular value of `J_cp`;
//! * end-effector (serial) singularity: `J̄` loses rank; `J̄ = U Σ Vᵀ` gives the
//!   feasible velocities (range: the first `rank` columns of `U`) and the null-space
//!   velocities (the last `C − rank` columns of `V`), eq. (62);
//! * manipulability `√det(J̄ J̄ᵀ) = σ₁⋯σ_m` and the condition number `σ_max/σ_min`.
//!
//! One-sided Jacobi orthogonalises the columns of `A` (of `Aᵀ` when `A` is wide) by
//! plane rotations, accumulated in `V`; it is accurate for small singular values and
//! needs no allocation. At most [`MAX_SWEEPS`] sweeps are made; a sweep with no
//! rotation (every column pair orthogonal to within `ε`) ends it early. The input is
//! scaled by its largest entry first, so nothing overflows or underflows for finite
//! input.

use crate::lu::slice_max_abs;
use crate::matrix::{identity, max_abs, transpose, zeros, Matrix};
use crate::Real;

/// The most Jacobi sweeps made (small matrices converge in well under 10).
pub const MAX_SWEEPS: u32 = 30;

/// `A = U Σ Vᵀ` for an `R`×`C` matrix `A`, `K = min(R, C)`.
///
/// `u` (`R`×`R`) and `v` (`C`×`C`) are orthogonal; `sigma` holds the `K` singular
/// values in descending order (`Σ` is `R`×`C` with `sigma` on its diagonal). Columns
/// of `u` for singular values below the rank tolerance (and the columns past `K`) are
/// completed to an orthonormal basis by Gram–Schmidt on the unit vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Svd<T, const R: usize, const C: usize, const K: usize> {
    /// Left singular vectors, as columns (`u[i][j]` is entry `i` of vector `j`).
    pub u: Matrix<T, R, R>,
    /// Singular values, descending.
    pub sigma: [T; K],
    /// Right singular vectors, as columns (`v[i][j]` is entry `i` of vector `j`).
    pub v: Matrix<T, C, C>,
}

impl<T: Real, const R: usize, const C: usize, const K: usize> Svd<T, R, C, K> {
    /// The default rank tolerance `max(R, C)·ε·σ_max`.
    pub fn default_tolerance(&self) -> T {
        let n = if R > C { R } else { C };
        let smax = self.sigma.first().copied().unwrap_or(T::ZERO);
        T::from_f64(n as f64) * T::EPSILON * smax
    }

    /// The number of singular values above `tol`: the range of `A` is spanned by the
    /// first `rank` columns of `u`, its null space by the last `C − rank` columns of `v`.
    pub fn rank_with_tolerance(&self, tol: T) -> usize {
        self.sigma.iter().filter(|&&s| s > tol).count()
    }

    /// The rank with [`Svd::default_tolerance`].
    pub fn rank(&self) -> usize {
        self.rank_with_tolerance(self.default_tolerance())
    }

    /// See [`manipulability_from_singular_values`].
    pub fn manipulability(&self) -> T {
        manipulability_from_singular_values(&self.sigma)
    }

    /// See [`condition_from_singular_values`].
    pub fn condition(&self) -> Option<T> {
        condition_from_singular_values(&self.sigma)
    }
}

/// The Euclidean norm of column `j` of the row-major `w` (rows of `n`
/// entries), scaled against underflow.
#[inline(always)]
fn col_norm<T: Real>(w: &[T], n: usize, j: usize) -> T {
    let mut m = T::ZERO;
    for row in w.chunks_exact(n.max(1)) {
        if let Some(&x) = row.get(j) {
            m = m.max(x.abs());
        }
    }
    if m == T::ZERO {
        return m;
    }
    let mut s = T::ZERO;
    for row in w.chunks_exact(n.max(1)) {
        if let Some(&x) = row.get(j) {
            let y = x / m;
            s += y * y;
        }
    }
    m * s.sqrt()
}

/// Rotates columns `p` and `q` of the row-major `w` (rows of `n` entries).
#[inline(always)]
fn rotate<T: Real>(w: &mut [T], n: usize, p: usize, q: usize, c: T, s: T) {
    for row in w.chunks_exact_mut(n.max(1)) {
        let (x, y) = (
            row.get(p).copied().unwrap_or(T::ZERO),
            row.get(q).copied().unwrap_or(T::ZERO),
        );
        if let Some(v) = row.get_mut(p) {
            *v = c * x - s * y;
        }
        if let Some(v) = row.get_mut(q) {
            *v = s * x + c * y;
        }
    }
}

/// Swaps columns `i` and `j` of the row-major `w` (rows of `n` entries).
#[inline(always)]
fn swap_columns<T: Real>(w: &mut [T], n: usize, i: usize, j: usize) {
    for row in w.chunks_exact_mut(n.max(1)) {
        if i < row.len() && j < row.len() {
            row.swap(i, j);
        }
    }
}

/// One-sided (Hestenes) Jacobi at run-time sizes, in place: `w` is `m`×`n`
/// row-major (meant for `m ≥ n`), finite, already scaled by its largest entry;
/// its columns are rotated until orthogonal (`W ← A V`), the rotations are
/// accumulated in `v` (`n`×`n` row-major, the identity on entry) if given,
/// `sigma` (length `n`) receives the column norms, and columns, `sigma` and `v`
/// are sorted by descending `sigma`. The routine behind [`singular_values`],
/// [`svd`] and [`singular_values_slice`]; no allocation, no panic.
#[inline(always)]
pub fn jacobi_in_place<T: Real>(
    w: &mut [T],
    m: usize,
    n: usize,
    mut v: Option<&mut [T]>,
    sigma: &mut [T],
) {
    if w.len() != m * n || sigma.len() != n {
        return;
    }
    for _sweep in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..n {
            for q in (p + 1)..n {
                let (mut alpha, mut beta, mut gamma) = (T::ZERO, T::ZERO, T::ZERO);
                for row in w.chunks_exact(n) {
                    let (x, y) = (
                        row.get(p).copied().unwrap_or(T::ZERO),
                        row.get(q).copied().unwrap_or(T::ZERO),
                    );
                    alpha += x * x;
                    beta += y * y;
                    gamma += x * y;
                }
                if gamma.abs() <= T::EPSILON * alpha.sqrt() * beta.sqrt() {
                    continue;
                }
                rotated = true;
                // Rotation that zeroes the (p, q) entry of WᵀW; gamma ≠ 0 here.
                // zeta may overflow to ±∞, which gives t = 0 (no rotation), not NaN.
                let zeta = (beta - alpha) / (T::TWO * gamma);
                let t = T::ONE.copysign(zeta) / (zeta.abs() + T::ONE.hypot(zeta));
                let c = T::ONE / T::ONE.hypot(t);
                let s = c * t;
                rotate(w, n, p, q, c, s);
                if let Some(v) = v.as_deref_mut() {
                    rotate(v, n, p, q, c, s);
                }
            }
        }
        if !rotated {
            break;
        }
    }

    for (j, sj) in sigma.iter_mut().enumerate() {
        *sj = col_norm(w, n, j);
    }
    // Sort descending (selection sort).
    for i in 0..n {
        let mut best = i;
        for j in (i + 1)..n {
            if sigma.get(j) > sigma.get(best) {
                best = j;
            }
        }
        if best != i {
            sigma.swap(i, best);
            swap_columns(w, n, i, best);
            if let Some(v) = v.as_deref_mut() {
                swap_columns(v, n, i, best);
            }
        }
    }
}

/// The singular values of the row-major `rows`×`cols` matrix `a`, descending,
/// into `sigma` (length `min(rows, cols)`), at run-time sizes. `a` is
/// overwritten; when `rows < cols` it must hold `Aᵀ` instead (`cols`×`rows`),
/// as the one-sided Jacobi works on the taller side. All NaN if an entry is
/// not finite. The same routine as [`singular_values`].
#[inline(always)]
pub fn singular_values_slice<T: Real>(a: &mut [T], rows: usize, cols: usize, sigma: &mut [T]) {
    let (m, n) = if rows >= cols {
        (rows, cols)
    } else {
        (cols, rows)
    };
    let scale = slice_max_abs(a);
    if !scale.is_finite() {
        sigma.iter_mut().for_each(|s| *s = T::NAN);
        return;
    }
    if scale == T::ZERO {
        sigma.iter_mut().for_each(|s| *s = T::ZERO);
        return;
    }
    for x in a.iter_mut() {
        *x /= scale;
    }
    jacobi_in_place(a, m, n, None, sigma);
    for s in sigma.iter_mut() {
        *s *= scale;
    }
}

/// One-sided Jacobi on `a` (`M`×`N`, meant for `M ≥ N`; total for any sizes).
/// Returns `(U, σ, V)` with `σ` descending and not yet unscaled, and the scale `s`
/// (`a = s·U Σ Vᵀ`). Without `vectors`, `U` and `V` are left as identities.
/// The caller has checked that `a` is finite.
#[allow(clippy::type_complexity)]
fn jacobi<T: Real, const M: usize, const N: usize>(
    a: &Matrix<T, M, N>,
    vectors: bool,
) -> (Matrix<T, M, M>, [T; N], Matrix<T, N, N>, T) {
    let mut u = identity::<T, M>();
    let mut v = identity::<T, N>();
    let mut sigma = [T::ZERO; N];
    let scale = max_abs(a);
    if scale == T::ZERO {
        return (u, sigma, v, T::ONE);
    }
    // Scaled copy: entries in [−1, 1].
    let mut w = *a;
    for row in w.iter_mut() {
        for x in row.iter_mut() {
            *x /= scale;
        }
    }
    let vv = if vectors {
        Some(v.as_flattened_mut())
    } else {
        None
    };
    jacobi_in_place(w.as_flattened_mut(), M, N, vv, &mut sigma);
    if !vectors {
        return (u, sigma, v, scale);
    }

    // U: normalised columns of W for the significant singular values, then an
    // orthonormal completion.
    let n = if M > N { M } else { N };
    let smax = sigma.first().copied().unwrap_or(T::ZERO);
    let tol = T::from_f64(n as f64) * T::EPSILON * smax;
    u = zeros::<T, M, M>();
    for j in 0..M {
        let sj = sigma.get(j).copied().unwrap_or(T::ZERO);
        if sj > tol {
            for i in 0..M {
                u[i][j] = w[i].get(j).copied().unwrap_or(T::ZERO) / sj;
            }
            continue;
        }
        // The unit vector e_k with the largest component orthogonal to columns
        // 0..j (at least 1/√M of it is), orthogonalised twice and normalised.
        let mut best = [T::ZERO; M];
        let mut best_norm = -T::ONE;
        for k in 0..M {
            let mut r = [T::ZERO; M];
            r[k] = T::ONE;
            for l in 0..j {
                let d = u[k][l];
                for i in 0..M {
                    r[i] -= d * u[i][l];
                }
            }
            let rn = crate::matrix::norm(&r);
            if rn > best_norm {
                best_norm = rn;
                best = r;
            }
        }
        for l in 0..j {
            let mut d = T::ZERO;
            for i in 0..M {
                d += u[i][l] * best[i];
            }
            for i in 0..M {
                best[i] -= d * u[i][l];
            }
        }
        let bn = crate::matrix::norm(&best);
        if bn > T::ZERO {
            for i in 0..M {
                u[i][j] = best[i] / bn;
            }
        }
    }
    (u, sigma, v, scale)
}

fn copy_into<T: Real, const A: usize, const B: usize>(src: &[T; A]) -> [T; B] {
    let mut out = [T::ZERO; B];
    for (o, &s) in out.iter_mut().zip(src.iter()) {
        *o = s;
    }
    out
}

/// The `K = min(R, C)` singular values of `a` (`R`×`C`), descending.
///
/// `K` must be `min(R, C)` (checked at compile time); it can be inferred from the
/// result type: `let s: [f64; 3] = singular_values(&j);`. If an entry of `a` is not
/// finite the result is all NaN (so `condition` gives `None` and comparisons fail).
pub fn singular_values<T: Real, const R: usize, const C: usize, const K: usize>(
    a: &Matrix<T, R, C>,
) -> [T; K] {
    const { assert!(K == if R < C { R } else { C }, "K must be min(R, C)") }
    if !max_abs(a).is_finite() {
        return [T::NAN; K];
    }
    let (sigma, scale) = if R >= C {
        let (_, s, _, scale) = jacobi::<T, R, C>(a, false);
        (copy_into::<T, C, K>(&s), scale)
    } else {
        let (_, s, _, scale) = jacobi::<T, C, R>(&transpose(a), false);
        (copy_into::<T, R, K>(&s), scale)
    };
    let mut out = sigma;
    for s in out.iter_mut() {
        *s *= scale;
    }
    out
}

/// The full SVD `a = U Σ Vᵀ` (see [`Svd`]); `K = min(R, C)` (checked at compile
/// time). `None` if an entry of `a` is not finite (or the singular values overflow).
pub fn svd<T: Real, const R: usize, const C: usize, const K: usize>(
    a: &Matrix<T, R, C>,
) -> Option<Svd<T, R, C, K>> {
    const { assert!(K == if R < C { R } else { C }, "K must be min(R, C)") }
    if !max_abs(a).is_finite() {
        return None;
    }
    let out = if R >= C {
        let (u, s, v, scale) = jacobi::<T, R, C>(a, true);
        let mut sigma = copy_into::<T, C, K>(&s);
        for x in sigma.iter_mut() {
            *x *= scale;
        }
        Svd { u, sigma, v }
    } else {
        // Aᵀ = U_b Σ V_bᵀ, so A = V_b Σ U_bᵀ.
        let (ub, s, vb, scale) = jacobi::<T, C, R>(&transpose(a), true);
        let mut sigma = copy_into::<T, R, K>(&s);
        for x in sigma.iter_mut() {
            *x *= scale;
        }
        Svd {
            u: vb,
            sigma,
            v: ub,
        }
    };
    if out.sigma.iter().all(|s| s.is_finite()) {
        Some(out)
    } else {
        None
    }
}

/// The manipulability `σ₁σ₂⋯σ_K`: `√det(J Jᵀ)` for a `J` with no more rows than
/// columns (`R ≤ C`, the usual task Jacobian), `√det(JᵀJ)` when `R ≥ C`.
/// `1` for `K = 0`; NaN if any value is NaN.
pub fn manipulability_from_singular_values<T: Real, const K: usize>(sigma: &[T; K]) -> T {
    let mut p = T::ONE;
    for &s in sigma.iter() {
        p *= s;
    }
    p
}

/// The condition number `σ_max/σ_min` of descending singular values.
///
/// Choice: `None` when `σ_min = 0` (the matrix is exactly rank deficient), when the
/// ratio overflows, or when a value is NaN, instead of returning +∞; a caller that
/// wants a number can write `.unwrap_or(T::INFINITY)`. `Some(1)` for `K = 0`.
pub fn condition_from_singular_values<T: Real, const K: usize>(sigma: &[T; K]) -> Option<T> {
    match (sigma.first(), sigma.last()) {
        (Some(&max), Some(&min)) => {
            if min > T::ZERO {
                let c = max / min;
                if c.is_finite() {
                    Some(c)
                } else {
                    None
                }
            } else {
                None
            }
        }
        _ => Some(T::ONE),
    }
}

/// `√det(J Jᵀ)` (`R ≤ C`) or `√det(JᵀJ)` (`R ≥ C`) of `a`, the product of its
/// singular values; see [`manipulability_from_singular_values`]. NaN for a
/// non-finite input.
pub fn manipulability<T: Real, const R: usize, const C: usize, const K: usize>(
    a: &Matrix<T, R, C>,
) -> T {
    manipulability_from_singular_values(&singular_values::<T, R, C, K>(a))
}

/// The condition number of `a`; see [`condition_from_singular_values`] (`None` also
/// for a non-finite input).
pub fn condition<T: Real, const R: usize, const C: usize, const K: usize>(
    a: &Matrix<T, R, C>,
) -> Option<T> {
    condition_from_singular_values(&singular_values::<T, R, C, K>(a))
}
