//! The control step with consistency rows (`n_p < r`, the general case of
//! `paper-mechanisms.md`: `C θ̇_a = 0`) without eigen-decompositions: the
//! null space of `C` from a Householder QR of `Cᵀ` with column pivoting,
//! `Cᵀ P = Q R`, `N` = the last `k = n_a − rank C` columns of `Q` (never
//! formed: `A = J̄ N` is `J̄ Q` without its first columns, `θ̇_a = Q [0; z]`),
//! then the [`super::direct`] step on `A` in the coordinates `z`
//! (`A z = rhs`, ū projected as `Nᵀ ū`). `A Aᵀ = J̄ (N Nᵀ) J̄ᵀ` does not depend
//! on the basis, so the damping and the rates are those of the decomposition
//! path. `None` (take that path) when `C` is numerically of lower rank than
//! its structural `r − n_p`, or when `n_t > k`.

use super::direct::{direct_step, Scratch};
use super::law::{DlsParams, Status, Work};
use super::linalg::{at, put};
use super::sigma::WarmSlices;
use crate::real::Real;
use core::cmp::Ordering::{Equal, Greater, Less};

/// The step (module docs); `c` `rc`×`na`, `c_rank` its structural rank.
/// Returns the status and the iterations of the σ_min estimate.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn projected_step<T: Real>(
    j: &[T],
    nt: usize,
    na: usize,
    c: &[T],
    rc: usize,
    c_rank: usize,
    rhs: &[T],
    ubar: &[T],
    p: &DlsParams<T>,
    work: &mut Work<'_, T>,
    warm: Option<&mut WarmSlices<'_, T>>,
    u: &mut [T],
) -> Option<(Status<T>, usize)> {
    let k = na.checked_sub(c_rank)?;
    if c_rank == 0 || rc > na || rc < c_rank || nt > k || nt == 0 {
        return None;
    }
    let Work {
        basis: h,
        gram,
        v,
        w,
        a,
        vecs,
    } = work;
    let (x, rest) = vecs.split_at_mut_checked(na)?;
    let (y, rest) = rest.split_at_mut_checked(na)?;
    let (z, rest) = rest.split_at_mut_checked(na)?;
    let (t, rest) = rest.split_at_mut_checked(na)?;
    let (s, rest) = rest.split_at_mut_checked(na)?;
    let (beta, rest) = rest.split_at_mut_checked(na)?;
    let (ub, full) = rest.split_at_mut_checked(na)?;

    // H = Cᵀ (na × rc, stride rc), reduced in place.
    for i in 0..na {
        for col in 0..rc {
            put(h, i * rc + col, at(c, col * na + i));
        }
    }
    let col_norm2 = |h: &[T], col: usize, from: usize| {
        let mut acc = T::ZERO;
        for i in from..na {
            acc += at(h, i * rc + col) * at(h, i * rc + col);
        }
        acc
    };
    // The scale of C: its largest row norm (a column of H), at least 1.
    let top2 = (0..rc).fold(T::ZERO, |m, col| m.max(col_norm2(h, col, 0)));
    let thresh2 = p.rank_tolerance * p.rank_tolerance * top2.max(T::ONE);
    for step in 0..c_rank {
        // Column pivoting: the largest remaining column first.
        let mut best = step;
        let mut best_norm2 = col_norm2(h, step, step);
        for col in step + 1..rc {
            let n2 = col_norm2(h, col, step);
            if n2 > best_norm2 {
                best = col;
                best_norm2 = n2;
            }
        }
        if best_norm2.partial_cmp(&thresh2) != Some(Greater) {
            return None;
        }
        if best != step {
            for i in 0..na {
                let (e1, e2) = (at(h, i * rc + step), at(h, i * rc + best));
                put(h, i * rc + step, e2);
                put(h, i * rc + best, e1);
            }
        }
        // v = x − α e₁, α = −sign(x₀)‖x‖; β = 2/(vᵀv).
        let x0 = at(h, step * rc + step);
        let alpha = -best_norm2.sqrt().copysign(x0);
        let v0 = x0 - alpha;
        put(h, step * rc + step, v0);
        let vv = best_norm2 - x0 * x0 + v0 * v0;
        let b = T::TWO / vv;
        put(beta, step, b);
        for col in step + 1..rc {
            let mut d = T::ZERO;
            for i in step..na {
                d += at(h, i * rc + step) * at(h, i * rc + col);
            }
            let f = b * d;
            for i in step..na {
                put(
                    h,
                    i * rc + col,
                    at(h, i * rc + col) - f * at(h, i * rc + step),
                );
            }
        }
    }
    // The rank is exactly c_rank: what is left of Cᵀ vanishes.
    for col in c_rank..rc {
        if !matches!(
            col_norm2(h, col, c_rank).partial_cmp(&thresh2),
            Some(Less | Equal)
        ) {
            return None;
        }
    }
    // Q x = H₁(H₂(…H_c x)); Qᵀ x = H_c(…H₁ x). Reflection `r` on a vector.
    let reflect = |h: &[T], beta: &[T], r: usize, vec: &mut [T]| {
        let mut d = T::ZERO;
        for i in r..na {
            d += at(h, i * rc + r) * at(vec, i);
        }
        let f = at(beta, r) * d;
        for i in r..na {
            put(vec, i, at(vec, i) - f * at(h, i * rc + r));
        }
    };
    // A = (J̄ Q)[:, c..] (nt × k, stride k): row i of J̄ times Q is (Qᵀ J̄ᵢᵀ)ᵀ.
    for i in 0..nt {
        for l in 0..na {
            put(full, l, at(j, i * na + l));
        }
        for r in 0..c_rank {
            reflect(h, beta, r, full);
        }
        for l in 0..k {
            put(a, i * k + l, at(full, c_rank + l));
        }
    }
    // ū' = (Qᵀ ū)[c..].
    if !ubar.is_empty() {
        for l in 0..na {
            put(full, l, at(ubar, l));
        }
        for r in 0..c_rank {
            reflect(h, beta, r, full);
        }
        for l in 0..k {
            put(ub, l, at(full, c_rank + l));
        }
    }
    let scratch = Scratch {
        m: gram,
        f: v,
        l: w,
        x,
        y,
        z,
        t,
        s,
    };
    let ubar_k: &[T] = if ubar.is_empty() { &[] } else { ub };
    let (status, iterations) = direct_step(a, nt, k, rhs, ubar_k, p, scratch, warm, full)?;
    // θ̇_a = Q [0; z].
    for l in (0..k).rev() {
        put(full, c_rank + l, at(full, l));
    }
    for l in 0..c_rank {
        put(full, l, T::ZERO);
    }
    for r in (0..c_rank).rev() {
        reflect(h, beta, r, full);
    }
    for l in 0..na {
        put(u, l, at(full, l));
    }
    Some((
        Status {
            constraint_rank: c_rank,
            ..status
        },
        iterations,
    ))
}
