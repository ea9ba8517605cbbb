//! The direct step of [`super::direct`] and [`super::projected`] (eq. 9, 26,
//! 46 with damping and the consistency rows) with the sizes as const
//! generics, for the generated mechanisms ([`super::Controller`]):
//! `[[T; NA]; NT]` storage, loops of constant length that LLVM unrolls, no
//! bounds checks, the reciprocal of each pivot computed once. The same steps
//! as the slice versions (which stay the core for sizes known at run time,
//! the interpreter): `F = J̄⁻¹` (square) or `F = L⁻¹` of `A Aᵀ = L Lᵀ` (from `L D Lᵀ`), the
//! bound `σ_min² ≥ 1/‖F‖_F²` (warm: first `σ_min² ≥ 1/U`, `U ≥ ‖F‖_F²` from
//! the factor, the same decision where it holds), σ_min by warm-started power iteration on `FᵀF`
//! ([`super::sigma`]) where the damping needs it, `None` (take the full
//! decomposition) where it is not certified.
//!
//! With consistency rows (`C ≠ 0`, rank `c = r − n_p`) the task map is
//! `A = J̄ N`, `N` an orthonormal basis of `null C`; nothing here needs `N`
//! itself, only the projector `P = N Nᵀ = I − C_Sᵀ (C_S C_Sᵀ)⁻¹ C_S` (`C_S`: `c`
//! independent rows of `C`, chosen by a pivoted Cholesky of `C Cᵀ`, which is
//! the column-pivoted QR of `Cᵀ` of the slice version in exact arithmetic):
//! `A Aᵀ = J̄ J̄ᵀ − Wᵀ W` with `W = L_c⁻¹ C_S J̄ᵀ`, and the rates
//! `θ̇_a = P J̄ᵀ y + P ū`, `y = (A Aᵀ + λ² I)⁻¹ (rhs − J̄ P ū)`. Results agree
//! with the slice versions to rounding.

use super::law::{damping_squared, DlsParams, Status};
use super::sigma::{COLD_ITERATIONS, COLD_REPORT_ITERATIONS, WARM_ITERATIONS};
use crate::real::Real;
use core::cmp::Ordering::Greater;

/// The projector on `null C` (module docs): `rank` rows of `C` in pivot
/// order (borrowed, with their order: no copy of `C`) and the `L D Lᵀ`
/// factor of their Gram matrix (no square root).
/// `rank` is not stored: every method takes it from the caller, where it is
/// the constant `r − n_p`, so that the loops to it unroll.
struct NullProjector<'c, T, const RC: usize, const NA: usize> {
    c: &'c [[T; NA]; RC],
    /// Row `r` of `C_S` is `c[order[r]]` (the identity without pivoting).
    order: [usize; RC],
    /// The unit lower-triangular factor (strict lower triangle).
    l: [[T; RC]; RC],
    /// `1/D_ii`.
    inv: [T; RC],
}

impl<'c, T: Real, const RC: usize, const NA: usize> NullProjector<'c, T, RC, NA> {
    /// `None` when `C` is numerically of lower rank than `rank` (a pivot `D_ii`,
    /// the square of the Cholesky pivot, not above `tol²·max(max_i ‖c_i‖², 1)`,
    /// the scale of [`super::projected`]'s QR)
    /// or of higher rank (a remainder above it, with the rounding of the
    /// squared scale). `c` is finite (checked by the caller).
    #[inline(always)]
    fn new(c: &'c [[T; NA]; RC], rank: usize, tolerance: T) -> Option<Self> {
        if rank == 0 || rank > RC || rank > NA {
            return None;
        }
        let mut order: [usize; RC] = core::array::from_fn(|i| i);
        let mut g = row_gram(c, T::ZERO);
        let mut d = [T::ZERO; RC];
        let mut scale = T::ZERO; // max ‖c_i‖²
        for (i, di) in d.iter_mut().enumerate() {
            *di = g[i][i];
            scale = larger(scale, *di);
        }
        let thresh2 = tolerance * tolerance * larger(scale, T::ONE);
        let mut l = [[T::ZERO; RC]; RC];
        let mut inv = [T::ZERO; RC];
        // Loops to the constant RC with `rank` (a constant where inlined) as a
        // condition: unrolled, and the same arithmetic as loops to `rank`.
        for s in (0..RC).filter(|&s| s < rank) {
            // Pivoting picks rows only where some are left out (rank < RC).
            let mut best = s;
            if rank < RC {
                for i in s + 1..RC {
                    if d[i] > d[best] {
                        best = i;
                    }
                }
            }
            let best = best.min(RC - 1); // in range (see `inverse`)
            if d[best].partial_cmp(&thresh2) != Some(Greater) {
                return None;
            }
            if best != s {
                order.swap(s, best);
                g.swap(s, best);
                for row in g.iter_mut() {
                    row.swap(s, best);
                }
                l.swap(s, best);
                d.swap(s, best);
            }
            inv[s] = T::ONE / d[s];
            // w = (L D)_is, L_is = w / D_ss, d_i −= L_is w.
            for i in s + 1..RC {
                let mut w = g[i][s];
                for k in 0..s {
                    w -= l[i][k] * l[s][k] * d[k];
                }
                let e = w * inv[s];
                l[i][s] = e;
                d[i] -= e * w;
            }
        }
        // The rest of C lies in the span of the chosen rows (the squared
        // remainders carry the rounding of the Gram matrix, ~ε·max‖c_i‖²).
        let slack = thresh2 + T::from_f64(8.0 * RC as f64) * T::EPSILON * scale;
        for (i, &x) in d.iter().enumerate() {
            if i >= rank && x.partial_cmp(&slack) == Some(Greater) {
                return None;
            }
        }
        Some(NullProjector { c, order, l, inv })
    }

    /// Row `r` of `C_S`.
    #[inline(always)]
    fn row(&self, r: usize) -> &[T; NA] {
        &self.c[self.order[r.min(RC - 1)].min(RC - 1)]
    }

    /// `L⁻¹ b` on the first `rank` entries (`L` unit lower triangular).
    #[inline(always)]
    fn forward(&self, b: &[T; RC], rank: usize) -> [T; RC] {
        let rank = rank.min(RC); // in range: lets the optimiser drop bounds checks
        let mut s = [T::ZERO; RC];
        for i in (0..RC).filter(|&i| i < rank) {
            let mut acc = b[i];
            for k in 0..i {
                acc -= self.l[i][k] * s[k];
            }
            s[i] = acc;
        }
        s
    }

    /// `(L D Lᵀ)⁻¹ b` on the first `rank` entries.
    #[inline(always)]
    fn gram_solve(&self, b: &[T; RC], rank: usize) -> [T; RC] {
        let rank = rank.min(RC); // in range: lets the optimiser drop bounds checks
        let s = weighted(&self.inv, self.forward(b, rank));
        let mut x = [T::ZERO; RC];
        for i in (0..RC).rev().filter(|&i| i < rank) {
            let mut acc = s[i];
            for k in (i + 1..RC).filter(|&k| k < rank) {
                acc -= self.l[k][i] * x[k];
            }
            x[i] = acc;
        }
        x
    }

    /// `P v = v − C_Sᵀ (C_S C_Sᵀ)⁻¹ C_S v`.
    #[inline(always)]
    fn apply(&self, v: &[T; NA], rank: usize) -> [T; NA] {
        let rank = rank.min(RC); // in range: lets the optimiser drop bounds checks
        let mut w = [T::ZERO; RC];
        for (r, wr) in w.iter_mut().enumerate() {
            if r < rank {
                *wr = dot(self.row(r), v);
            }
        }
        let x = self.gram_solve(&w, rank);
        let mut out = *v;
        for (r, &xr) in x.iter().enumerate() {
            if r < rank {
                for (o, &e) in out.iter_mut().zip(self.row(r)) {
                    *o -= e * xr;
                }
            }
        }
        out
    }

    /// `J̄ J̄ᵀ + shift·I − Vᵀ D⁻¹ V`, `V = L⁻¹ C_S J̄ᵀ` (`= A Aᵀ + shift·I`),
    /// and `Y = (C_S C_Sᵀ)⁻¹ C_S J̄ᵀ = L⁻ᵀ D⁻¹ V`, with which
    /// `P J̄ᵀ y = J̄ᵀ y − C_Sᵀ (Y y)` ([`NullProjector::project_rates`]).
    #[inline(always)]
    fn task_gram<const NT: usize>(
        &self,
        j: &[[T; NA]; NT],
        shift: T,
        rank: usize,
    ) -> ([[T; NT]; NT], [[T; NT]; RC]) {
        let rank = rank.min(RC); // in range: lets the optimiser drop bounds checks
        let mut v = [[T::ZERO; NT]; RC];
        for r in (0..RC).filter(|&r| r < rank) {
            for i in 0..NT {
                let mut acc = dot(self.row(r), &j[i]);
                for k in 0..r {
                    acc -= self.l[r][k] * v[k][i];
                }
                v[r][i] = acc;
            }
        }
        let mut out = row_gram(j, shift);
        for i in 0..NT {
            for k in 0..=i {
                let mut acc = T::ZERO;
                for (r, vr) in v.iter().enumerate() {
                    if r < rank {
                        acc += vr[i] * vr[k] * self.inv[r];
                    }
                }
                out[i][k] -= acc;
                if k != i {
                    out[k][i] = out[i][k];
                }
            }
        }
        let mut map = [[T::ZERO; NT]; RC];
        for r in (0..RC).rev().filter(|&r| r < rank) {
            for i in 0..NT {
                let mut acc = v[r][i] * self.inv[r];
                for k in (r + 1..RC).filter(|&k| k < rank) {
                    acc -= self.l[k][r] * map[k][i];
                }
                map[r][i] = acc;
            }
        }
        (out, map)
    }

    /// `P J̄ᵀ y = J̄ᵀ y − C_Sᵀ (Y y)` from `u = J̄ᵀ y` and `Y` of
    /// [`NullProjector::task_gram`] (the same as `P u`, with no solve after
    /// `y`: `Y` is ready before it).
    #[inline(always)]
    fn project_rates<const NT: usize>(
        &self,
        mut u: [T; NA],
        map: &[[T; NT]; RC],
        y: &[T; NT],
        rank: usize,
    ) -> [T; NA] {
        let rank = rank.min(RC); // in range: lets the optimiser drop bounds checks
        for (r, m) in map.iter().enumerate() {
            if r < rank {
                let s = dot(m, y);
                for (o, &e) in u.iter_mut().zip(self.row(r)) {
                    *o -= e * s;
                }
            }
        }
        u
    }
}

/// The larger of two numbers that are not NaN (one `maxsd`; `Real::max`
/// also orders NaN, which costs a serial chain of compares in a loop).
#[inline(always)]
fn larger<T: Real>(a: T, b: T) -> T {
    if a > b {
        a
    } else {
        b
    }
}

/// The direct step: `u` (`NA` rates) and the status with the iterations of
/// the σ_min estimate, or `None` for "take the full decomposition". `c`: the
/// consistency rows with their structural rank (`None` when `C = 0`);
/// `ubar`: the null-space term ū (`None`: none); `warm`: the previous step's
/// vector (`None`: cold start). The inputs are finite (checked by the caller).
///
/// `F = J̄⁻¹` (square, no C), or `F = D^{-1/2} L_u⁻¹` of `A Aᵀ = L_u D L_uᵀ`,
/// never formed: its products by substitution with the factor, `‖F‖_F²`
/// through `L_u⁻¹` and `D` (no square root of a pivot), and where warm
/// first the cheaper bound [`trace_bound`] `≥ ‖F‖_F²` (no `L_u⁻¹` where it
/// already says "undamped").
#[inline(always)]
pub(crate) fn direct_step<T: Real, const NT: usize, const NA: usize, const RC: usize>(
    j: &[[T; NA]; NT],
    c: Option<(&[[T; NA]; RC], usize)>,
    rhs: &[T; NT],
    ubar: Option<&[T; NA]>,
    p: &DlsParams<T>,
    warm: Option<&mut [T; NT]>,
) -> Option<([T; NA], Status<T>, usize)> {
    let projector = match c {
        Some((c, rank)) => Some((NullProjector::new(c, rank, p.rank_tolerance)?, rank)),
        None => None,
    };
    let rank = projector.as_ref().map_or(0, |(_, rank)| *rank);
    // |pivot| > tol·max(‖A‖_F, 1), compared squared.
    let tiny = |frobenius2: T| p.rank_tolerance * p.rank_tolerance * frobenius2.max(T::ONE);
    if NT == NA && projector.is_none() {
        let mut frobenius2 = T::ZERO;
        for row in j {
            frobenius2 += dot(row, row);
        }
        let tiny2 = tiny(frobenius2);
        let f = inverse(j, tiny2)?;
        let (lambda2, sigma_min, used) = damping(&Product::Inverse(&f), tiny2, p, warm)?;
        let u = if lambda2 == T::ZERO {
            // u = J̄⁻¹ rhs (the null-space term vanishes).
            let v = mat_vec(&f, rhs);
            core::array::from_fn(|k| v[k.min(NT - 1)])
        } else {
            rates::<T, NT, NA, RC>(j, None, &[[T::ZERO; NT]; RC], rhs, ubar, lambda2, None)?
        };
        return Some((u, step_status(sigma_min, lambda2, rank, NT), used));
    }
    let (mut l, map) = task_gram(projector.as_ref(), j, T::ZERO);
    let mut frobenius2 = T::ZERO; // ‖A‖_F² = trace A Aᵀ
    for (i, row) in l.iter().enumerate() {
        frobenius2 += row[i];
    }
    // The pivots of A Aᵀ are on the scale of the squared pivots of A.
    let tiny2 = tiny(frobenius2);
    let d = ldl(&mut l, tiny2)?;
    let op = Product::Factor(&l, &d);
    let (lambda2, sigma_min, used) = match warm {
        // Warm, and a bound above ‖F‖_F² from the factor already says
        // "undamped": the report's one product, and no `E = L⁻¹` (which
        // only the exact ‖F‖_F² needs). The same decision as from ‖F‖_F².
        Some(x) if undamped(T::ONE / trace_bound(&l, &d), tiny2, p) => report_warm(&op, x),
        warm => damping(&op, tiny2, p, warm)?,
    };
    // Undamped: (A Aᵀ)⁻¹ t from the factor itself.
    let factor = (lambda2 == T::ZERO).then_some((&l, &d));
    let u = rates(j, projector.as_ref(), &map, rhs, ubar, lambda2, factor)?;
    Some((u, step_status(sigma_min, lambda2, rank, NT), used))
}

/// The status of a direct step of task rank `task_rank`.
#[inline(always)]
fn step_status<T: Real>(sigma_min: T, lambda2: T, rank: usize, task_rank: usize) -> Status<T> {
    Status {
        sigma_min,
        lambda: lambda2.sqrt(),
        damping: lambda2 > T::ZERO,
        constraint_rank: rank,
        task_rank,
        saturated: false,
        scale: T::ONE,
        ok: true,
    }
}

/// The damping from σ_min: `σ_min² ≥ 1/‖F‖_F²` certifies "undamped" above
/// ε²; else σ_min by power iteration on `FᵀF`, warm from the previous step's
/// vector or cold (by `op`'s products).
/// `(λ², σ_min, products used)`, `None` where the damping is needed but the
/// estimate is not certified.
#[inline(always)]
fn damping<T: Real, const N: usize>(
    op: &Product<'_, T, N>,
    tiny2: T,
    p: &DlsParams<T>,
    warm: Option<&mut [T; N]>,
) -> Option<(T, T, usize)> {
    let trace = op.frobenius2();
    let undamped = undamped(T::ONE / trace, tiny2, p);
    let mut cold = [T::ONE; N];
    let (mu, certified, used) = match warm {
        Some(x) if undamped => return Some(report_warm(op, x)),
        Some(x) => largest_eigenvalue(op, trace, x, WARM_ITERATIONS),
        None if undamped => largest_eigenvalue(op, trace, &mut cold, COLD_REPORT_ITERATIONS),
        None => largest_eigenvalue(op, trace, &mut cold, COLD_ITERATIONS),
    };
    let sigma2 = T::ONE / mu;
    let sigma_min = sigma2.sqrt();
    let lambda2 = if undamped {
        T::ZERO
    } else if certified && sigma2 > rank_floor2(tiny2) {
        damping_squared(sigma_min, p)
    } else {
        return None;
    };
    Some((lambda2, sigma_min, used))
}

/// `σ_min² ≥ lower2` certifies "undamped": `lower2` is finite, at least ε²
/// and above the [`rank_floor2`].
#[inline(always)]
fn undamped<T: Real>(lower2: T, tiny2: T, p: &DlsParams<T>) -> bool {
    lower2.is_finite() && lower2 >= p.epsilon * p.epsilon && lower2 > rank_floor2(tiny2)
}

/// The rank floor `(2·tol·max(‖A‖_F, 1))²` of σ_min² from the pivot
/// threshold `tiny2 = (tol·max(‖A‖_F, 1))²`.
#[inline(always)]
fn rank_floor2<T: Real>(tiny2: T) -> T {
    T::TWO * T::TWO * tiny2
}

/// Undamped and warm: one product, for the σ_min reported and the next
/// step's vector (its reliability is not needed): `(0, σ_min, 1)`.
#[inline(always)]
fn report_warm<T: Real, const N: usize>(op: &Product<'_, T, N>, x: &mut [T; N]) -> (T, T, usize) {
    let (mu, z, _) = op.apply(x);
    advance(x, &z);
    (T::ZERO, (T::ONE / mu).sqrt(), 1)
}

/// A bound `U ≥ ‖F‖_F² = trace (L D Lᵀ)⁻¹ = Σ_i ‖row i of L⁻¹‖² / D_ii` from
/// the factor alone (no `L⁻¹`): the rows of `|L⁻¹|` are bounded entrywise
/// by those of `M⁻¹`, `M` the comparison matrix of the unit lower-triangular
/// `L` (1 on the diagonal, `−|L_ik|` below), whose row sums `y = M⁻¹ 𝟙`
/// (`y_i = 1 + Σ_{k<i} |L_ik| y_k`) bound each row's 1-norm, hence its
/// 2-norm: `U = Σ_i y_i² / D_ii`. `inv`: `1/D_ii`.
#[inline(always)]
fn trace_bound<T: Real, const N: usize>(l: &[[T; N]; N], inv: &[T; N]) -> T {
    let mut y = [T::ONE; N];
    let mut bound = T::ZERO;
    for i in 0..N {
        let mut acc = T::ONE;
        for k in 0..i {
            acc += l[i][k].abs() * y[k];
        }
        y[i] = acc;
        bound += acc * acc * inv[i];
    }
    bound
}

/// The rates `u = P (J̄ᵀ y) + P ū` with ū projected on `null C`,
/// `t = rhs − J̄ P ū` and `y = (A Aᵀ + λ²I)⁻¹ t`, by `factor` (the
/// `L D Lᵀ` of `A Aᵀ`, undamped) or a new factor of `A Aᵀ + λ²I`; `map`:
/// the `Y` of [`NullProjector::task_gram`] where there is a projector.
#[inline(always)]
fn rates<T: Real, const NT: usize, const NA: usize, const RC: usize>(
    j: &[[T; NA]; NT],
    projector: Option<&(NullProjector<T, RC, NA>, usize)>,
    map: &[[T; NT]; RC],
    rhs: &[T; NT],
    ubar: Option<&[T; NA]>,
    lambda2: T,
    factor: Option<(&[[T; NT]; NT], &[T; NT])>,
) -> Option<[T; NA]> {
    let ub = ubar.map(|ub| match projector {
        Some((pr, rank)) => pr.apply(ub, *rank),
        None => *ub,
    });
    let mut t = *rhs;
    if let Some(ub) = &ub {
        for (ti, row) in t.iter_mut().zip(j) {
            *ti -= dot(row, ub);
        }
    }
    let y = match factor {
        Some((l, d)) => ldl_solve(l, d, &t),
        None => {
            let (mut l, _) = task_gram(projector, j, lambda2);
            let d = ldl(&mut l, T::ZERO)?;
            ldl_solve(&l, &d, &t)
        }
    };
    let mut u = [T::ZERO; NA];
    for (row, &yi) in j.iter().zip(&y) {
        for (uk, &e) in u.iter_mut().zip(row) {
            *uk += e * yi;
        }
    }
    if let Some((pr, rank)) = projector {
        u = pr.project_rates(u, map, &y, *rank);
    }
    if let Some(ub) = &ub {
        for (uk, &e) in u.iter_mut().zip(ub) {
            *uk += e;
        }
    }
    Some(u)
}

/// `A Aᵀ + shift·I`: `J̄ J̄ᵀ + shift·I` without consistency rows.
#[inline(always)]
fn task_gram<T: Real, const NT: usize, const NA: usize, const RC: usize>(
    projector: Option<&(NullProjector<T, RC, NA>, usize)>,
    j: &[[T; NA]; NT],
    shift: T,
) -> ([[T; NT]; NT], [[T; NT]; RC]) {
    match projector {
        Some((pr, rank)) => pr.task_gram(j, shift, *rank),
        None => (row_gram(j, shift), [[T::ZERO; NT]; RC]),
    }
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
    let mut out = [T::ZERO; N];
    for (o, row) in out.iter_mut().zip(m) {
        *o = dot(row, v);
    }
    out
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

/// `J Jᵀ + shift·I`. Each entry is the sum over the columns in order, either
/// as a dot product of two rows or, for `NT ≤ 3` (the plane), as the columns'
/// outer products added into whole rows of the result: the same numbers;
/// the second measured faster for the planar arms (rigid grasp 148 -> 143
/// ns a step), slower for the Panda's 6 × 7 (225 -> 229 ns).
#[inline(always)]
fn row_gram<T: Real, const NT: usize, const NA: usize>(
    j: &[[T; NA]; NT],
    shift: T,
) -> [[T; NT]; NT] {
    let mut out = [[T::ZERO; NT]; NT];
    if NT <= 3 {
        for c in 0..NA {
            let col: [T; NT] = core::array::from_fn(|i| j[i][c]);
            for (row, &ci) in out.iter_mut().zip(&col) {
                for (o, &ck) in row.iter_mut().zip(&col) {
                    *o += ci * ck;
                }
            }
        }
        for (i, row) in out.iter_mut().enumerate() {
            row[i] += shift;
        }
        return out;
    }
    for i in 0..NT {
        for k in 0..=i {
            let acc = dot(&j[i], &j[k]) + if i == k { shift } else { T::ZERO };
            out[i][k] = acc;
            out[k][i] = acc;
        }
    }
    out
}

/// In-place `A = L D Lᵀ` (`L` unit lower triangular, in the strict lower
/// triangle of `a`; the rest is left as it is and never read), returning the
/// reciprocals `1/D_ii`; `None` when a pivot `D_ii` (the square of the
/// Cholesky factor's `L_ii`) is not above `tiny` (or NaN). No square root.
/// 3×3 by [`ldl3`], else by rows ([`ldl_by_rows`]).
#[inline(always)]
fn ldl<T: Real, const N: usize>(a: &mut [[T; N]; N], tiny: T) -> Option<[T; N]> {
    if let Ok(a3) = <&mut [T; 9]>::try_from(a.as_flattened_mut()) {
        let inv = ldl3(a3, tiny)?;
        return Some(core::array::from_fn(|i| inv[i.min(2)]));
    }
    ldl_by_rows(a, tiny)
}

/// [`ldl`] row by row: one division per pivot, on the chain of pivots.
#[inline(always)]
fn ldl_by_rows<T: Real, const N: usize>(a: &mut [[T; N]; N], tiny: T) -> Option<[T; N]> {
    let mut inv = [T::ZERO; N];
    for i in 0..N {
        // w_k = (L D)_ik, then L_ik = w_k / D_kk and D_ii = A_ii − Σ L_ik w_k.
        let mut w = [T::ZERO; N];
        for k in 0..i {
            let mut acc = a[i][k];
            for c in 0..k {
                acc -= w[c] * a[k][c];
            }
            w[k] = acc;
        }
        let mut d = a[i][i];
        for k in 0..i {
            let l = w[k] * inv[k];
            a[i][k] = l;
            d -= l * w[k];
        }
        if d.partial_cmp(&tiny) != Some(Greater) {
            return None;
        }
        inv[i] = T::ONE / d;
    }
    Some(inv)
}

/// [`ldl`] of a 3×3 `a` (row-major; the plane's task Grams) from its
/// leading minors `m₁, m₂, m₃`: `D = (m₁, m₂/m₁, m₃/m₂)`,
/// `L₂₁ = (a₀₀a₂₁ − a₁₀a₂₀)/m₂`, so that the three reciprocals are
/// independent of each other instead of one chain of three (the same
/// factor to rounding). `None` as there.
#[inline(always)]
fn ldl3<T: Real>(a: &mut [T; 9], tiny: T) -> Option<[T; 3]> {
    let (a00, a10, a11, a20, a21, a22) = (a[0], a[3], a[4], a[6], a[7], a[8]);
    let m1 = a00;
    let m2 = a00 * a11 - a10 * a10;
    let m3 = a00 * (a11 * a22 - a21 * a21) - a10 * (a10 * a22 - a21 * a20)
        + a20 * (a10 * a21 - a11 * a20);
    let (r1, r2, r3) = (T::ONE / m1, T::ONE / m2, T::ONE / m3);
    for d in [m1, m2 * r1, m3 * r2] {
        if d.partial_cmp(&tiny) != Some(Greater) {
            return None;
        }
    }
    a[3] = a10 * r1;
    a[6] = a20 * r1;
    a[7] = (a00 * a21 - a10 * a20) * r2;
    Some([r1, m1 * r2, m2 * r3])
}

/// `E = L_u⁻¹` of [`ldl`]'s unit lower-triangular factor (the Cholesky
/// factor's inverse is `F = D^{-1/2} E`).
#[inline(always)]
fn unit_lower_inverse<T: Real, const N: usize>(l: &[[T; N]; N]) -> [[T; N]; N] {
    let mut f = [[T::ZERO; N]; N];
    for c in 0..N {
        f[c][c] = T::ONE;
        for i in c + 1..N {
            let mut acc = T::ZERO;
            for k in c..i {
                acc += l[i][k] * f[k][c];
            }
            f[i][c] = -acc;
        }
    }
    f
}

/// `W v` for the diagonal `W = diag(w)`.
#[inline(always)]
fn weighted<T: Real, const N: usize>(w: &[T; N], mut v: [T; N]) -> [T; N] {
    for (e, &wi) in v.iter_mut().zip(w) {
        *e *= wi;
    }
    v
}

/// `x = (L D Lᵀ)⁻¹ b` by forward substitution, scaling and back substitution.
#[inline(always)]
fn ldl_solve<T: Real, const N: usize>(l: &[[T; N]; N], inv: &[T; N], b: &[T; N]) -> [T; N] {
    let mut s = [T::ZERO; N];
    for i in 0..N {
        let mut acc = b[i];
        for k in 0..i {
            acc -= l[i][k] * s[k];
        }
        s[i] = acc;
    }
    for (e, &d) in s.iter_mut().zip(inv) {
        *e *= d;
    }
    let mut x = [T::ZERO; N];
    for i in (0..N).rev() {
        let mut acc = s[i];
        for k in i + 1..N {
            acc -= l[k][i] * x[k];
        }
        x[i] = acc;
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
        // In range already; the clamp says so to the optimiser (no bounds
        // check, no panic path where the loops are not unrolled).
        let pivot_row = pivot_row.min(NT - 1);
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
    op: &Product<'_, T, N>,
    trace: T,
    x: &mut [T; N],
    max_iterations: usize,
) -> (T, bool, usize) {
    let (mut mu, mut certified, mut used) = (T::ZERO, false, 0);
    for it in 0..max_iterations {
        let (m, z, xx) = op.apply(x);
        mu = m;
        let mut rr = T::ZERO;
        for (&zk, &xk) in z.iter().zip(x.iter()) {
            let d = zk - mu * xk;
            rr += d * d;
        }
        used = it + 1;
        let gap = mu + mu - trace;
        // ‖r‖² = rr/xx against gap² and ε μ², multiplied out (no division).
        certified = mu.is_finite()
            && gap > T::ZERO
            && rr < gap * gap * xx
            && rr <= T::EPSILON * mu * mu * xx;
        if !advance(x, &z) || certified {
            break;
        }
    }
    (mu, certified, used)
}

/// `FᵀF = (A Aᵀ)⁻¹` of the power iteration, and `‖F‖_F²`.
enum Product<'a, T, const N: usize> {
    /// `F = J̄⁻¹` itself (square, no consistency rows).
    Inverse(&'a [[T; N]; N]),
    /// The `L D Lᵀ` of `A Aᵀ` ([`ldl`]'s `L` and `1/D_ii`): `F = D^{-1/2} L⁻¹`,
    /// its products by substitution (no `L⁻¹`).
    Factor(&'a [[T; N]; N], &'a [T; N]),
}

impl<T: Real, const N: usize> Product<'_, T, N> {
    /// `‖F‖_F² = Σ σ_i⁻²`; for the factor `Σ_i ‖row i of E‖² / D_ii` with
    /// `E = L⁻¹` (its zeros above the diagonal skipped).
    #[inline(always)]
    fn frobenius2(&self) -> T {
        let mut trace = T::ZERO;
        match self {
            Product::Inverse(f) => {
                for row in f.iter() {
                    trace += dot(row, row);
                }
            }
            Product::Factor(l, inv) => {
                let e = unit_lower_inverse(l);
                for (i, (row, &wi)) in e.iter().zip(inv.iter()).enumerate() {
                    let mut acc = T::ZERO;
                    for &x in row.iter().take(i + 1) {
                        acc += x * x;
                    }
                    trace += wi * acc;
                }
            }
        }
        trace
    }

    /// One product at `x` (restarted from the all-ones vector where `x` is
    /// zero or not finite): `(μ = xᵀ FᵀF x / ‖x‖², FᵀF x, ‖x‖²)`.
    #[inline(always)]
    fn apply(&self, x: &mut [T; N]) -> (T, [T; N], T) {
        let mut xx = dot(x, x);
        if xx.partial_cmp(&T::ZERO) != Some(Greater) || !xx.is_finite() {
            // Restart from the all-ones vector (counted, not converted).
            xx = T::ZERO;
            for e in x.iter_mut() {
                *e = T::ONE;
                xx += T::ONE;
            }
        }
        match self {
            Product::Factor(l, inv) => {
                let z = ldl_solve(l, inv, x);
                (dot(x, &z) / xx, z, xx)
            }
            // ‖F x‖², FᵀF x = Fᵀ (F x).
            Product::Inverse(f) => {
                let e = mat_vec(f, x);
                (dot(&e, &e) / xx, mat_t_vec(f, &e), xx)
            }
        }
    }
}

/// `x = z / max|z_k|` where that peak is finite and nonzero (else `false`,
/// `x` unchanged).
#[inline(always)]
fn advance<T: Real, const N: usize>(x: &mut [T; N], z: &[T; N]) -> bool {
    // Two running maxima by `larger` (one compare each; a NaN entry may be
    // dropped or kept, and a kept one fails the test below, leaving `x`).
    let mut peaks = [T::ZERO; 2];
    for (k, &zk) in z.iter().enumerate() {
        peaks[k % 2] = larger(peaks[k % 2], zk.abs());
    }
    let peak = larger(peaks[0], peaks[1]);
    if peak.partial_cmp(&T::ZERO) != Some(Greater) || !peak.is_finite() {
        return false;
    }
    let scale = T::ONE / peak;
    for (e, &zk) in x.iter_mut().zip(z) {
        *e = zk * scale;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `J Jᵀ` of a pseudo-random 6×7 `J` (entries in [−1, 1], row `k` scaled
    /// by `scale^k`: conditioning from 1 to `scale^-5`).
    fn gram(seed: u64, scale: f64) -> [[f64; 6]; 6] {
        let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut j = [[0.0; 7]; 6];
        for (k, row) in j.iter_mut().enumerate() {
            for e in row.iter_mut() {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                *e =
                    ((state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale.powi(k as i32);
            }
        }
        row_gram(&j, 0.0)
    }

    #[test]
    fn the_three_by_three_factor_from_minors_is_the_factor_by_rows() {
        for seed in 0..3000 {
            for scale in [1.0, 0.3, 0.05] {
                let g6 = gram(seed, scale);
                // The leading 3×3 of a 6×6 Gram is the Gram of three rows.
                let g: [[f64; 3]; 3] = core::array::from_fn(|i| core::array::from_fn(|k| g6[i][k]));
                let (mut by_minors, mut by_rows) = (g, g);
                let inv = ldl(&mut by_minors, 0.0).expect("positive definite");
                let want = ldl_by_rows(&mut by_rows, 0.0).expect("positive definite");
                for i in 0..3 {
                    assert!(
                        (inv[i] - want[i]).abs() <= 1e-11 * want[i],
                        "seed {seed}: {inv:?} {want:?}"
                    );
                    for k in 0..i {
                        let (x, y) = (by_minors[i][k], by_rows[i][k]);
                        assert!(
                            (x - y).abs() <= 1e-11 * (1.0 + y.abs()),
                            "seed {seed}: {x} {y}"
                        );
                    }
                }
            }
        }
        // Singular (the third row the sum of the others) or indefinite: None.
        let s = [[2.0, 1.0, 3.0], [1.0, 2.0, 3.0], [3.0, 3.0, 6.0]];
        assert!(ldl(&mut s.clone(), 1e-12).is_none());
        assert!(ldl_by_rows(&mut s.clone(), 1e-12).is_none());
        let indefinite = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(ldl(&mut indefinite.clone(), 0.0).is_none());
        assert!(ldl(&mut [[f64::NAN; 3]; 3], 0.0).is_none());
    }

    #[test]
    fn the_trace_bound_is_above_the_trace_and_exact_for_a_diagonal() {
        let mut worst = f64::INFINITY;
        for seed in 0..2000 {
            for scale in [1.0, 0.3, 0.05] {
                let mut l = gram(seed, scale);
                let inv = ldl(&mut l, 0.0).expect("positive definite");
                let exact = Product::Factor(&l, &inv).frobenius2();
                let bound = trace_bound(&l, &inv);
                assert!(
                    bound >= exact * (1.0 - 1e-14),
                    "seed {seed}: {bound} < {exact}"
                );
                worst = worst.min(exact / bound);
            }
        }
        // Not vacuous: the bound is within a small factor of the trace.
        assert!(worst > 1e-3, "the bound is {} times the trace", 1.0 / worst);
        let mut d = [[0.0; 6]; 6];
        for (i, row) in d.iter_mut().enumerate() {
            row[i] = 0.5 + i as f64;
        }
        let inv = ldl(&mut d, 0.0).expect("positive definite");
        assert_eq!(
            trace_bound(&d, &inv),
            Product::Factor(&d, &inv).frobenius2()
        );
    }
}
