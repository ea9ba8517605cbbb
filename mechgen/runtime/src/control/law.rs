//! The one numeric core of the control laws (eq. 9, 26, 46, 59–60 and the
//! general case of `paper-mechanisms.md`), over slices.
//!
//! With `G = [J̄_task; C]` the controller wants
//! `θ̇_a = G⁺ [ẋ_d + K e; 0] + (I − G⁺ G) ū`.
//! It is computed without forming `G⁺` and without choosing rows of `C`:
//!
//! 0. When `C = 0` (`c_rank = 0`) and `n_t ≤ n_a`, [`super::direct`] solves
//!    it by one inverse (square) or a Cholesky factor of `J̄ J̄ᵀ (+ λ² I)`, with
//!    σ_min from warm-started inverse iteration ([`super::sigma`]), unless the
//!    estimate is unreliable where the damping needs it (then on to 1.).
//! 1. `N` (n_a×k): an orthonormal basis of the null space of `C` (the active
//!    velocities that keep the passive rates solvable, `C θ̇_a = 0`), from the
//!    eigenvectors of `CᵀC`; `rank C` is the structural `r − n_p` (capped by the
//!    numerical rank). When `n_p = r`, `C = 0` and `N = I`.
//! 2. `A = J̄_task N` and the eigen-decomposition `AᵀA = W S² Wᵀ`.
//! 3. `z = Σ_i w_i (w_iᵀ Aᵀ rhs) / (s_i² + λ²) + Σ_i ρ_i w_i (w_iᵀ Nᵀ ū)`,
//!    `ρ_i = λ² / (s_i² + λ²)` (1 for the null directions of `A`), and
//!    `θ̇_a = N z`.
//!
//! With `λ = 0` this is exactly `G⁺[rhs; 0] + (I − G⁺G) ū` (the minimum-norm
//! solution of `C u = 0, J̄ u = rhs` is `N A⁺ rhs`, and `N (I − A⁺A) Nᵀ` is the
//! projector on `null C ∩ null J̄`); for a square invertible `J̄_task` it is
//! `J̄⁻¹ rhs` (eq. 9, 26, 46).
//!
//! # Damping rule
//!
//! With `σ_min` the smallest of the `min(n_t, k)` singular values of `A`
//! (= σ_min(J̄_task) when `n_p = r`):
//! `λ² = 0` if `σ_min ≥ ε`, else `λ² = (1 − (σ_min/ε)²) λ_max²`
//! (Nakamura–Hanafusa / Maciejewski–Klein). A direction whose `s_i² + λ²` is
//! below `(tol · max(s_1, 1))²` is treated as a null direction: it gets no
//! task component, so no pivot that vanishes is ever divided by.
//!
//! # Rate saturation
//!
//! If some `|θ̇_a,i|` exceeds `max_rate`, the whole vector is scaled down by the
//! same factor (its direction, hence `C θ̇_a = 0` and the task direction, are
//! kept) and the status says so.

use super::direct::{direct_step, Scratch};
use super::linalg::{add, at, fits, gram, put, sym_eigen};
use super::projected::projected_step;
use super::sigma::WarmSlices;
use crate::real::Real;

/// Parameters of the damped, constrained least-squares step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DlsParams<T> {
    /// ε: below this σ_min the step is damped.
    pub epsilon: T,
    /// λ_max: the damping at σ_min = 0. Zero gives the plain pseudo-inverse.
    pub lambda_max: T,
    /// Relative tolerance for the numerical rank of `C` and `A`.
    pub rank_tolerance: T,
    /// Largest joint rate allowed, per joint (`INFINITY`: no limit).
    pub max_rate: T,
}

impl<T: Real> Default for DlsParams<T> {
    fn default() -> Self {
        DlsParams {
            epsilon: T::from_f64(1e-2),
            lambda_max: T::from_f64(5e-2),
            rank_tolerance: T::from_f64(1e-9).max(T::EPSILON * T::from_f64(1e3)),
            max_rate: T::INFINITY,
        }
    }
}

/// What the controller did at one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Status<T> {
    /// Smallest singular value of the task map `A = J̄_task N`.
    pub sigma_min: T,
    /// Damping λ applied (0: none).
    pub lambda: T,
    /// The step was damped (`λ > 0`).
    pub damping: bool,
    /// Rank of `C` used (number of consistency constraints).
    pub constraint_rank: usize,
    /// Number of task directions used (`< min(n_t, k)`: rank deficient).
    pub task_rank: usize,
    /// The rates (or, in the simulator, the step) were scaled down.
    pub saturated: bool,
    /// The scale factor applied (1: none).
    pub scale: T,
    /// `false` when the inputs were inconsistent or not finite: the rates are zero.
    pub ok: bool,
}

impl<T: Real> Status<T> {
    fn failed() -> Self {
        Status {
            sigma_min: T::ZERO,
            lambda: T::ZERO,
            damping: false,
            constraint_rank: 0,
            task_rank: 0,
            saturated: false,
            scale: T::ZERO,
            ok: false,
        }
    }
}

/// The damping rule: `λ²` for a given `σ_min` (see the module docs).
pub fn damping_squared<T: Real>(sigma_min: T, p: &DlsParams<T>) -> T {
    use core::cmp::Ordering::{Greater, Less};
    let below = sigma_min.partial_cmp(&p.epsilon) == Some(Less);
    let positive = p.epsilon.partial_cmp(&T::ZERO) == Some(Greater);
    if !below || !positive {
        return T::ZERO;
    }
    let r = sigma_min.max(T::ZERO) / p.epsilon;
    (T::ONE - r * r) * p.lambda_max * p.lambda_max
}

/// Length of the flat scratch slice [`Work::split`] needs.
/// (Saturating: sizes whose storage cannot exist give `usize::MAX`.)
pub const fn scratch_len(na: usize, nt: usize) -> usize {
    let nn = na.saturating_mul(na);
    nn.saturating_mul(4)
        .saturating_add(nt.saturating_mul(na))
        .saturating_add(na.saturating_mul(VECTORS))
}

/// The number of `na`-vectors in [`Work::vecs`].
pub const VECTORS: usize = 8;

/// Caller-provided storage of [`constrained_step`]: four `na`×`na` matrices,
/// one `nt`×`na` and [`VECTORS`] `na`-vectors (row-major, stride `na`).
pub struct Work<'a, T> {
    /// N, the null-space basis of C (columns `0..k`).
    pub basis: &'a mut [T],
    /// Gram matrices / eigenvalues.
    pub gram: &'a mut [T],
    /// Eigenvectors of CᵀC.
    pub v: &'a mut [T],
    /// Eigenvectors of AᵀA.
    pub w: &'a mut [T],
    /// A = J̄_task N.
    pub a: &'a mut [T],
    /// [`VECTORS`] vectors of `na`.
    pub vecs: &'a mut [T],
}

impl<'a, T> Work<'a, T> {
    /// Cut one flat slice of at least [`scratch_len`]`(na, nt)` values into the
    /// pieces; `None` when it is too short.
    pub fn split(s: &'a mut [T], na: usize, nt: usize) -> Option<Self> {
        if s.len() < scratch_len(na, nt) {
            return None;
        }
        // No product overflows: scratch_len did not saturate.
        let (nn, tn) = (na.checked_mul(na)?, nt.checked_mul(na)?);
        let (basis, rest) = s.split_at_mut_checked(nn)?;
        let (gram, rest) = rest.split_at_mut_checked(nn)?;
        let (v, rest) = rest.split_at_mut_checked(nn)?;
        let (w, rest) = rest.split_at_mut_checked(nn)?;
        let (a, vecs) = rest.split_at_mut_checked(tn)?;
        Some(Work {
            basis,
            gram,
            v,
            w,
            a,
            vecs,
        })
    }

    fn fits(&self, na: usize, nt: usize) -> bool {
        let (Some(nn), Some(tn), Some(n3)) = (
            na.checked_mul(na),
            nt.checked_mul(na),
            na.checked_mul(VECTORS),
        ) else {
            return false;
        };
        self.basis.len() >= nn
            && self.gram.len() >= nn
            && self.v.len() >= nn
            && self.w.len() >= nn
            && self.a.len() >= tn
            && self.vecs.len() >= n3
    }
}

/// An orthonormal basis of the null space of `C` (`rc`×`na`) into the columns
/// `0..k` of `basis` (stride `na`), `k = na − rank`, `rank = min(c_rank,
/// numerical rank)`. `gram` and `v` are `na`×`na` work. Returns `(k, rank)`;
/// `(0, 0)`, with nothing written, when a slice is too short for the sizes.
#[allow(clippy::too_many_arguments)]
pub fn null_basis<T: Real>(
    c: &[T],
    rc: usize,
    na: usize,
    c_rank: usize,
    tolerance: T,
    basis: &mut [T],
    gram_work: &mut [T],
    v: &mut [T],
) -> (usize, usize) {
    let uses_c = rc > 0 && c_rank > 0;
    let square = |x: &[T]| fits(x.len(), na, na, na);
    if !square(basis) || (uses_c && !(fits(c.len(), rc, na, na) && square(gram_work) && square(v)))
    {
        return (0, 0);
    }
    let mut rank_c = 0;
    if uses_c {
        gram(c, rc, na, na, gram_work, na);
        sym_eigen(gram_work, v, na, na);
        let top = at(gram_work, 0).max(T::ZERO).sqrt().max(T::ONE);
        let tol = tolerance * top;
        // a fold, not `count()`, whose overflow check would be a panic path
        let numerical = (0..na)
            .filter(|&i| at(gram_work, i * na + i) > tol * tol)
            .fold(0usize, |n, _| n.wrapping_add(1));
        rank_c = c_rank.min(numerical).min(na);
        for i in 0..na {
            for jj in 0..na {
                let x = if jj + rank_c < na {
                    at(v, i * na + jj + rank_c)
                } else {
                    T::ZERO
                };
                put(basis, i * na + jj, x);
            }
        }
    } else {
        for i in 0..na {
            for jj in 0..na {
                put(basis, i * na + jj, if i == jj { T::ONE } else { T::ZERO });
            }
        }
    }
    (na.saturating_sub(rank_c), rank_c)
}

/// `θ̇_a = G⁺ [rhs; 0] + (I − G⁺ G) ū`, damped (module docs).
///
/// * `j`: `J̄_task`, `nt`×`na` row-major;
/// * `c`: `C`, `rc`×`na` row-major (may be empty with `rc = 0`);
/// * `c_rank`: the structural rank of `C`, `r − n_p` (0 when `n_p = r`);
/// * `rhs`: `ẋ_d + K e` (`nt`); `ubar`: `ū` (`na`, or empty for none);
/// * `work`: storage for `na`, `nt`; `u`: `na` outputs.
///
/// Wrong sizes or non-finite inputs give zero rates and `ok = false`.
#[allow(clippy::too_many_arguments)]
pub fn constrained_step<T: Real>(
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
    u: &mut [T],
) -> Status<T> {
    constrained_step_warm(j, nt, na, c, rc, c_rank, rhs, ubar, p, work, None, u)
}

/// [`constrained_step`] with the σ_min estimate warm-started from the
/// previous step (`warm`, `n_t` values; [`super::sigma`]): a first step
/// (`valid = false`) takes the full decomposition and leaves its vector
/// there; `None` is a cold start every time (as [`constrained_step`]).
/// Inlined, so that a caller with sizes known at compile time (the
/// const-generic [`super::Controller`]) gets the direct and projected paths
/// with constant sizes: unrolled loops, no bounds checks.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn constrained_step_warm<T: Real>(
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
    mut warm: Option<WarmSlices<'_, T>>,
    u: &mut [T],
) -> Status<T> {
    if u.len() < na {
        return Status::failed();
    }
    for x in u.iter_mut().take(na) {
        *x = T::ZERO;
    }
    let (Some(jn), Some(cn)) = (nt.checked_mul(na), rc.checked_mul(na)) else {
        return Status::failed();
    };
    let sizes_ok = j.len() >= jn
        && c.len() >= cn
        && rhs.len() >= nt
        && (ubar.is_empty() || ubar.len() >= na)
        && work.fits(na, nt)
        && warm.as_ref().is_none_or(|w| w.vector.len() >= nt);
    let finite = j.iter().take(jn).all(|x| x.is_finite())
        && c.iter().take(cn).all(|x| x.is_finite())
        && rhs.iter().take(nt).all(|x| x.is_finite())
        && ubar.iter().take(na).all(|x| x.is_finite());
    if !sizes_ok || !finite || na == 0 {
        return Status::failed();
    }
    // Sizes checked by `work.fits` above: the splits below never fail.
    // C = 0 and n_t ≤ n_a: the direct path; C ≠ 0: the same after a QR of
    // Cᵀ (module docs, 0.).
    let direct = nt > 0 && nt + c_rank <= na;
    let first = warm.as_ref().is_some_and(|w| !*w.valid);
    if direct && !first && c_rank > 0 {
        if let Some((status, iterations)) = projected_step(
            j,
            nt,
            na,
            c,
            rc,
            c_rank,
            rhs,
            ubar,
            p,
            work,
            warm.as_mut(),
            u,
        ) {
            if let Some(wm) = warm.as_mut() {
                wm.counts.estimates += 1;
                wm.counts.iterations += iterations as u32;
            }
            return saturate(u, na, p, status);
        }
    }
    let Work {
        basis,
        gram: g,
        v,
        w,
        a,
        vecs,
    } = work;
    if direct && !first && c_rank == 0 {
        let (y, rest) = vecs.split_at_mut_checked(na).unwrap_or_default();
        let (z, rest) = rest.split_at_mut_checked(na).unwrap_or_default();
        let (t, _) = rest.split_at_mut_checked(na).unwrap_or_default();
        let scratch = Scratch {
            m: &mut basis[..],
            f: &mut g[..],
            l: &mut v[..],
            x: &mut a[..],
            y,
            z,
            t,
            s: &mut w[..],
        };
        if let Some((status, iterations)) =
            direct_step(j, nt, na, rhs, ubar, p, scratch, warm.as_mut(), u)
        {
            if let Some(wm) = warm.as_mut() {
                wm.counts.estimates += 1;
                wm.counts.iterations += iterations as u32;
            }
            return saturate(u, na, p, status);
        }
    }
    if let Some(wm) = warm.as_mut() {
        if direct {
            wm.counts.fallbacks += 1;
        }
    }
    let Some((b, rest)) = vecs.split_at_mut_checked(na) else {
        return Status::failed();
    };
    let Some((ub, z)) = rest.split_at_mut_checked(na) else {
        return Status::failed();
    };

    general_step(
        j, nt, na, c, rc, c_rank, rhs, ubar, p, basis, g, v, w, a, b, ub, z, direct, warm, u,
    )
}

/// Steps 1–3 of the module docs: the eigen-decompositions (the first step of
/// a warm controller, rank-deficient or unreliable cases); kept out of line.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn general_step<T: Real>(
    j: &[T],
    nt: usize,
    na: usize,
    c: &[T],
    rc: usize,
    c_rank: usize,
    rhs: &[T],
    ubar: &[T],
    p: &DlsParams<T>,
    basis: &mut [T],
    g: &mut [T],
    v: &mut [T],
    w: &mut [T],
    a: &mut [T],
    b: &mut [T],
    ub: &mut [T],
    z: &mut [T],
    direct: bool,
    mut warm: Option<WarmSlices<'_, T>>,
    u: &mut [T],
) -> Status<T> {
    // 1. N: null space of C.
    let (k, rank_c) = null_basis(c, rc, na, c_rank, p.rank_tolerance, basis, g, v);

    // 2. A = J̄ N (nt×k, stride na); AᵀA = W S² Wᵀ.
    for i in 0..nt {
        for jj in 0..k {
            let mut acc = T::ZERO;
            for l in 0..na {
                acc += at(j, i * na + l) * at(basis, l * na + jj);
            }
            put(a, i * na + jj, acc);
        }
    }
    gram(a, nt, k, na, g, na);
    sym_eigen(g, w, k, na);
    let m = nt.min(k);
    let s2 = |i: usize, g: &[T]| at(g, i * na + i).max(T::ZERO);
    let sigma_min = if m > 0 { s2(m - 1, g).sqrt() } else { T::ZERO };
    let lambda2 = damping_squared(sigma_min, p);
    let top = if k > 0 {
        s2(0, g).sqrt().max(T::ONE)
    } else {
        T::ONE
    };
    let floor = (p.rank_tolerance * top) * (p.rank_tolerance * top);

    // 3. b = Aᵀ rhs, ub = Nᵀ ū, z, u = N z.
    for jj in 0..k {
        let mut acc = T::ZERO;
        for i in 0..nt {
            acc += at(a, i * na + jj) * at(rhs, i);
        }
        put(b, jj, acc);
        let mut acc = T::ZERO;
        if !ubar.is_empty() {
            for l in 0..na {
                acc += at(basis, l * na + jj) * at(ubar, l);
            }
        }
        put(ub, jj, acc);
        put(z, jj, T::ZERO);
    }
    let mut task_rank = 0;
    for i in 0..k {
        let mut wb = T::ZERO;
        let mut wu = T::ZERO;
        for l in 0..k {
            wb += at(w, l * na + i) * at(b, l);
            wu += at(w, l * na + i) * at(ub, l);
        }
        let d = s2(i, g) + lambda2;
        let (task, rho) = if i < m && s2(i, g) > floor && d > floor {
            task_rank += 1;
            (wb / d, lambda2 / d)
        } else {
            (T::ZERO, T::ONE)
        };
        let coef = task + rho * wu;
        for l in 0..k {
            add(z, l, coef * at(w, l * na + i));
        }
    }
    for i in 0..na {
        let mut acc = T::ZERO;
        for jj in 0..k {
            acc += at(basis, i * na + jj) * at(z, jj);
        }
        put(u, i, acc);
    }
    // Seed the warm start: the left singular vector of σ_min, A w_{m−1}.
    if let Some(wm) = warm.as_mut() {
        if direct && m > 0 {
            for i in 0..nt {
                let mut acc = T::ZERO;
                for l in 0..k {
                    acc += at(a, i * na + l) * at(w, l * na + m - 1);
                }
                put(wm.vector, i, acc);
            }
            *wm.valid = true;
        }
    }
    let status = Status {
        sigma_min,
        lambda: lambda2.sqrt(),
        damping: lambda2 > T::ZERO,
        constraint_rank: rank_c,
        task_rank,
        saturated: false,
        scale: T::ONE,
        ok: true,
    };
    saturate(u, na, p, status)
}

/// Rate saturation (module docs): scales `u` down to `max_rate` if needed.
#[inline]
pub(crate) fn saturate<T: Real>(
    u: &mut [T],
    na: usize,
    p: &DlsParams<T>,
    status: Status<T>,
) -> Status<T> {
    // No limit (the default, `max_rate = ∞`): nothing to compare; the same
    // status as below, where no peak exceeds ∞.
    if p.max_rate == T::INFINITY {
        return Status {
            saturated: false,
            scale: T::ONE,
            ..status
        };
    }
    // Four running maxima (NaN ignored, as by `max`; the same peak as one
    // running maximum, in a quarter of the chain of dependent compares).
    let mut lanes = [T::ZERO; 4];
    for (i, x) in u.iter().take(na).enumerate() {
        lanes[i % 4] = lanes[i % 4].max(x.abs());
    }
    let peak = lanes[0].max(lanes[1]).max(lanes[2].max(lanes[3]));
    let mut scale = T::ONE;
    if peak > p.max_rate {
        scale = p.max_rate / peak;
        for x in u.iter_mut().take(na) {
            *x *= scale;
        }
    }
    Status {
        saturated: scale < T::ONE,
        scale,
        ..status
    }
}

/// The largest `s ∈ [0, 1]` such that `q + s·dq` stays inside the limits
/// (`lo[i] ≤ q_i + s dq_i ≤ hi[i]`; infinite bounds for unlimited joints).
/// A joint already outside its limits and moving further out gives `s = 0`.
pub fn limit_scale<T: Real>(q: &[T], dq: &[T], lo: &[T], hi: &[T]) -> T {
    let mut s = T::ONE;
    for (((&q, &dq), &lo), &hi) in q.iter().zip(dq).zip(lo).zip(hi) {
        let next = q + dq;
        if dq > T::ZERO && next > hi {
            s = s.min(((hi - q) / dq).max(T::ZERO));
        } else if dq < T::ZERO && next < lo {
            s = s.min(((lo - q) / dq).max(T::ZERO));
        }
    }
    if s.is_nan() {
        T::ZERO
    } else {
        s
    }
}
