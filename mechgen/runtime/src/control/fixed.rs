//! The direct step of [`super::direct`] (`C = 0`, `n_t ≤ n_a`; eq. 9, 26, 46
//! with damping) with the sizes as const generics, for the generated
//! mechanisms ([`super::Controller`]): `[[T; NA]; NT]` storage, loops of
//! constant length that LLVM unrolls, no bounds checks, the reciprocal of each
//! pivot computed once. The same steps as the slice version (which stays the
//! core for sizes known at run time, the interpreter): `F = J̄⁻¹` (square) or
//! `F = L⁻¹` of `J̄ J̄ᵀ = L Lᵀ`, the bound `σ_min² ≥ 1/‖F‖_F²`, σ_min by
//! warm-started power iteration on `FᵀF` ([`super::sigma`]) where the damping
//! needs it, `None` (take the full decomposition) where it is not certified.
//! Results agree with the slice version to rounding.

use super::law::{damping_squared, DlsParams, Status};
use super::sigma::{COLD_ITERATIONS, COLD_REPORT_ITERATIONS, WARM_ITERATIONS};
use crate::real::Real;
use core::cmp::Ordering::Greater;

/// The direct step: `u` (`NA` rates) and the status with the iterations of
/// the σ_min estimate, or `None` for "take the full decomposition". `ubar`:
/// the null-space term ū (`None`: none); `warm`: the previous step's vector
/// (`None`: cold start). The inputs are finite (checked by the caller).
#[inline(always)]
pub(crate) fn direct_step<T: Real, const NT: usize, const NA: usize>(
    j: &[[T; NA]; NT],
    rhs: &[T; NT],
    ubar: Option<&[T; NA]>,
    p: &DlsParams<T>,
    warm: Option<&mut [T; NT]>,
) -> Option<([T; NA], Status<T>, usize)> {
    let mut frobenius2 = T::ZERO;
    for row in j {
        for &e in row {
            frobenius2 += e * e;
        }
    }
    // |pivot| > tol·max(‖J̄‖_F, 1), compared squared.
    let tiny2 = p.rank_tolerance * p.rank_tolerance * frobenius2.max(T::ONE);
    let f = if NT == NA {
        inverse(j, tiny2)?
    } else {
        let mut l = row_gram(j, T::ZERO);
        // The pivots of J̄J̄ᵀ are on the scale of the squared pivots of J̄.
        let d = cholesky(&mut l, tiny2)?;
        lower_inverse(&l, &d)
    };
    let mut trace = T::ZERO;
    for row in &f {
        for &e in row {
            trace += e * e;
        }
    }
    // σ_min² ≥ 1/‖F‖_F²: undamped with certainty above ε².
    let lower2 = T::ONE / trace;
    let floor2 = T::TWO * T::TWO * tiny2;
    let undamped = lower2.is_finite() && lower2 >= p.epsilon * p.epsilon && lower2 > floor2;
    let mut cold = [T::ONE; NT];
    let (x, iterations) = match warm {
        Some(v) => (v, if undamped { 1 } else { WARM_ITERATIONS }),
        None => (
            &mut cold,
            if undamped {
                COLD_REPORT_ITERATIONS
            } else {
                COLD_ITERATIONS
            },
        ),
    };
    let (mu, certified, used) = largest_eigenvalue(&f, trace, x, iterations);
    let sigma2 = T::ONE / mu;
    let lambda2 = if undamped {
        T::ZERO
    } else if certified && sigma2 > floor2 {
        damping_squared(sigma2.sqrt(), p)
    } else {
        return None;
    };

    let mut u = [T::ZERO; NA];
    if lambda2 == T::ZERO && NT == NA {
        // u = J̄⁻¹ rhs (the null-space term vanishes).
        for (uk, vk) in u.iter_mut().zip(mat_vec(&f, rhs)) {
            *uk = vk;
        }
    } else {
        // t = rhs − J̄ ū; y = (J̄J̄ᵀ + λ²I)⁻¹ t: by F = L⁻¹ when undamped.
        let mut t = *rhs;
        if let Some(ub) = ubar {
            for (ti, row) in t.iter_mut().zip(j) {
                *ti -= dot(row, ub);
            }
        }
        let y = if lambda2 == T::ZERO {
            mat_t_vec(&f, &mat_vec(&f, &t))
        } else {
            let mut l = row_gram(j, lambda2);
            let d = cholesky(&mut l, T::ZERO)?;
            cholesky_solve(&l, &d, &t)
        };
        if let Some(ub) = ubar {
            u = *ub;
        }
        for (row, &yi) in j.iter().zip(&y) {
            for (uk, &e) in u.iter_mut().zip(row) {
                *uk += e * yi;
            }
        }
    }
    let status = Status {
        sigma_min: sigma2.sqrt(),
        lambda: lambda2.sqrt(),
        damping: lambda2 > T::ZERO,
        constraint_rank: 0,
        task_rank: NT,
        saturated: false,
        scale: T::ONE,
        ok: true,
    };
    Some((u, status, used))
}

#[inline(always)]
fn dot<T: Real, const N: usize>(a: &[T; N], b: &[T; N]) -> T {
    let mut acc = T::ZERO;
    for (&x, &y) in a.iter().zip(b) {
        acc += x * y;
    }
    acc
}

/// `M v`.
#[inline(always)]
fn mat_vec<T: Real, const N: usize>(m: &[[T; N]; N], v: &[T; N]) -> [T; N] {
    m.map(|row| dot(&row, v))
}

/// `Mᵀ v`.
#[inline(always)]
fn mat_t_vec<T: Real, const N: usize>(m: &[[T; N]; N], v: &[T; N]) -> [T; N] {
    let mut out = [T::ZERO; N];
    for (row, &vi) in m.iter().zip(v) {
        for (o, &e) in out.iter_mut().zip(row) {
            *o += e * vi;
        }
    }
    out
}

/// `J Jᵀ + shift·I`.
#[inline(always)]
fn row_gram<T: Real, const NT: usize, const NA: usize>(
    j: &[[T; NA]; NT],
    shift: T,
) -> [[T; NT]; NT] {
    let mut out = [[T::ZERO; NT]; NT];
    for i in 0..NT {
        for k in 0..=i {
            let acc = dot(&j[i], &j[k]) + if i == k { shift } else { T::ZERO };
            out[i][k] = acc;
            out[k][i] = acc;
        }
    }
    out
}

/// In-place Cholesky `A = L Lᵀ` (lower triangle; the upper one is left as
/// it is and never read), returning the reciprocals `1/L_ii`; `None` when a
/// pivot `L_ii²` is not above `tiny` (or NaN).
#[inline(always)]
fn cholesky<T: Real, const N: usize>(a: &mut [[T; N]; N], tiny: T) -> Option<[T; N]> {
    let mut inv = [T::ZERO; N];
    for i in 0..N {
        for k in 0..=i {
            let mut acc = a[i][k];
            for c in 0..k {
                acc -= a[i][c] * a[k][c];
            }
            if i == k {
                if acc.partial_cmp(&tiny) != Some(Greater) {
                    return None;
                }
                let d = acc.sqrt();
                a[i][i] = d;
                inv[i] = T::ONE / d;
            } else {
                a[i][k] = acc * inv[k];
            }
        }
    }
    Some(inv)
}

/// `L⁻¹` of the lower triangle of `l`, `inv` the reciprocals of its diagonal.
#[inline(always)]
fn lower_inverse<T: Real, const N: usize>(l: &[[T; N]; N], inv: &[T; N]) -> [[T; N]; N] {
    let mut f = [[T::ZERO; N]; N];
    for c in 0..N {
        f[c][c] = inv[c];
        for i in c + 1..N {
            let mut acc = T::ZERO;
            for k in c..i {
                acc += l[i][k] * f[k][c];
            }
            f[i][c] = -acc * inv[i];
        }
    }
    f
}

/// `x = (L Lᵀ)⁻¹ b` by forward and back substitution.
#[inline(always)]
fn cholesky_solve<T: Real, const N: usize>(l: &[[T; N]; N], inv: &[T; N], b: &[T; N]) -> [T; N] {
    let mut s = [T::ZERO; N];
    for i in 0..N {
        let mut acc = b[i];
        for k in 0..i {
            acc -= l[i][k] * s[k];
        }
        s[i] = acc * inv[i];
    }
    let mut x = [T::ZERO; N];
    for i in (0..N).rev() {
        let mut acc = s[i];
        for k in i + 1..N {
            acc -= l[k][i] * x[k];
        }
        x[i] = acc * inv[i];
    }
    x
}

/// `J⁻¹` of a square `J` (`NT = NA`) by Gauss–Jordan with partial pivoting;
/// `None` at a pivot with `pivot² ≤ tiny2` (or NaN).
#[inline(always)]
fn inverse<T: Real, const NT: usize, const NA: usize>(
    j: &[[T; NA]; NT],
    tiny2: T,
) -> Option<[[T; NT]; NT]> {
    let mut a = *j;
    let mut f = [[T::ZERO; NT]; NT];
    for (i, row) in f.iter_mut().enumerate() {
        row[i] = T::ONE;
    }
    for col in 0..NT.min(NA) {
        let mut pivot_row = col;
        for r in col + 1..NT {
            if a[r][col].abs() > a[pivot_row][col].abs() {
                pivot_row = r;
            }
        }
        let pivot = a[pivot_row][col];
        if pivot.is_nan() || pivot * pivot <= tiny2 {
            return None;
        }
        a.swap(col, pivot_row);
        f.swap(col, pivot_row);
        let scale = T::ONE / pivot;
        for e in a[col].iter_mut() {
            *e *= scale;
        }
        for e in f[col].iter_mut() {
            *e *= scale;
        }
        let (pa, pf) = (a[col], f[col]);
        for r in 0..NT {
            let g = a[r][col];
            if r == col || g == T::ZERO {
                continue;
            }
            for (e, &x) in a[r].iter_mut().zip(&pa) {
                *e -= g * x;
            }
            for (e, &x) in f[r].iter_mut().zip(&pf) {
                *e -= g * x;
            }
        }
    }
    Some(f)
}

/// Power iteration on `FᵀF` from `x` ([`super::sigma`]'s estimate, with its
/// reliability test): `(μ, certified, products used)`; `x` is left as the
/// last iterate scaled to a largest entry of 1.
#[inline(always)]
fn largest_eigenvalue<T: Real, const N: usize>(
    f: &[[T; N]; N],
    trace: T,
    x: &mut [T; N],
    max_iterations: usize,
) -> (T, bool, usize) {
    let (mut mu, mut certified, mut used) = (T::ZERO, false, 0);
    for it in 0..max_iterations {
        let mut xx = dot(x, x);
        if xx.partial_cmp(&T::ZERO) != Some(Greater) || !xx.is_finite() {
            // Restart from the all-ones vector (counted, not converted).
            xx = T::ZERO;
            for e in x.iter_mut() {
                *e = T::ONE;
                xx += T::ONE;
            }
        }
        let y = mat_vec(f, x);
        mu = dot(&y, &y) / xx;
        let z = mat_t_vec(f, &y);
        let mut rr = T::ZERO;
        let mut peak = T::ZERO;
        for (&zk, &xk) in z.iter().zip(x.iter()) {
            let d = zk - mu * xk;
            rr += d * d;
            peak = peak.max(zk.abs());
        }
        let r2 = rr / xx;
        used = it + 1;
        let gap = mu + mu - trace;
        certified = mu.is_finite() && gap > T::ZERO && r2 < gap * gap && r2 <= T::EPSILON * mu * mu;
        if peak.partial_cmp(&T::ZERO) != Some(Greater) || !peak.is_finite() {
            break;
        }
        let scale = T::ONE / peak;
        for (e, &zk) in x.iter_mut().zip(&z) {
            *e = zk * scale;
        }
        if certified {
            break;
        }
    }
    (mu, certified, used)
}
