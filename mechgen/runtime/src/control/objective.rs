//! Objective functions of eq. (61) and their gradients, over slices.
//!
//! `ū = Σ_f K̄_f (∂f/∂θ_a)ᵀ` with the objectives of Sec. 4.4:
//! manipulability `√det(J̄ J̄ᵀ)`, distance from obstacle points, and the
//! joint-limit measure. The joint-limit gradient is analytic; the other two
//! depend on θ_a through the closure solve, so the back ends take them by
//! central differences through that solve ([`tangent_gradient`]), along an
//! orthonormal basis of the admissible active velocities (the null space of
//! `C`, all of `R^{n_a}` when `n_p = r`): only those components reach the
//! controller anyway, since `ū` is projected onto `null C ∩ null J̄`.

use super::linalg::{add, at, singular_values_into};
use crate::real::Real;

/// The joint-limit measure `f = −1/(2n) Σ ((θ_i − θ̄_i)/(θ_M,i − θ_m,i))²` over
/// the `n` joints that have finite limits (`lo < hi`), and its gradient into
/// `grad` (zero for unlimited joints).
pub fn joint_limit_measure<T: Real>(q: &[T], lo: &[T], hi: &[T], grad: &mut [T]) -> T {
    let count = q
        .iter()
        .zip(lo.iter().zip(hi.iter()))
        .filter(|(_, (l, h))| l.is_finite() && h.is_finite() && *h > *l)
        .fold(0usize, |n, _| n.wrapping_add(1));
    for g in grad.iter_mut() {
        *g = T::ZERO;
    }
    if count == 0 {
        return T::ZERO;
    }
    let n = T::from_f64(count as f64);
    let mut f = T::ZERO;
    for (((&qi, &l), &h), g) in q.iter().zip(lo).zip(hi).zip(grad.iter_mut()) {
        if !(l.is_finite() && h.is_finite() && h > l) {
            continue;
        }
        let mid = (l + h) / T::TWO;
        let range = h - l;
        let x = (qi - mid) / range;
        f -= x * x / (T::TWO * n);
        *g = -(qi - mid) / (range * range * n);
    }
    f
}

/// Manipulability `Π σ_i = √det(J Jᵀ)` of `J` (`m`×`n`, row-major) from its
/// `min(m, n)` singular values; `work` holds `2n² + n` values.
pub fn manipulability_of<T: Real>(j: &[T], m: usize, n: usize, work: &mut [T]) -> T {
    let need = n
        .checked_mul(n)
        .and_then(|nn| nn.checked_mul(2))
        .and_then(|x| x.checked_add(n));
    let fits =
        need.is_some_and(|x| work.len() >= x) && m.checked_mul(n).is_some_and(|x| j.len() >= x);
    if !fits {
        return T::NAN;
    }
    let Some((sv, rest)) = work.split_at_mut_checked(n) else {
        return T::NAN;
    };
    let k = singular_values_into(j, m, n, n, sv, rest);
    let mut p = T::ONE;
    for s in sv.iter().take(k) {
        p *= *s;
    }
    p
}

/// The smallest distance from any of the points `p` to any obstacle point.
pub fn obstacle_distance<T: Real>(points: &[[T; 3]], obstacles: &[[T; 3]]) -> T {
    let mut best = T::INFINITY;
    for p in points {
        for o in obstacles {
            let d = ((p[0] - o[0]) * (p[0] - o[0])
                + (p[1] - o[1]) * (p[1] - o[1])
                + (p[2] - o[2]) * (p[2] - o[2]))
                .sqrt();
            best = best.min(d);
        }
    }
    best
}

/// `grad = Σ_j (f(x + h n_j) − f(x − h n_j)) / (2h) · n_j` over the columns
/// `0..k` of `basis` (`na`×`na`, stride `na`): the central-difference gradient
/// of `f` projected on their span. `buf` is `na` work. Returns `false` (and a
/// zero gradient) if `f` fails (`None`, e.g. the closure solve) or is not finite.
#[allow(clippy::too_many_arguments)]
pub fn tangent_gradient<T: Real, F: FnMut(&[T]) -> Option<T>>(
    x: &[T],
    basis: &[T],
    k: usize,
    na: usize,
    h: T,
    buf: &mut [T],
    grad: &mut [T],
    mut f: F,
) -> bool {
    for g in grad.iter_mut().take(na) {
        *g = T::ZERO;
    }
    let basis_fits = na.checked_mul(na).is_some_and(|nn| basis.len() >= nn);
    if x.len() < na || buf.len() < na || grad.len() < na || !basis_fits {
        return false;
    }
    let (Some(x), Some(buf)) = (x.get(..na), buf.get_mut(..na)) else {
        return false;
    };
    for jj in 0..k.min(na) {
        let mut value = [T::ZERO; 2];
        for (side, sign) in [T::ONE, -T::ONE].into_iter().enumerate() {
            for (i, (b, &xi)) in buf.iter_mut().zip(x).enumerate() {
                *b = xi + sign * h * at(basis, i * na + jj);
            }
            match f(buf) {
                Some(v) if v.is_finite() => {
                    if let Some(s) = value.get_mut(side) {
                        *s = v;
                    }
                }
                _ => {
                    for g in grad.iter_mut().take(na) {
                        *g = T::ZERO;
                    }
                    return false;
                }
            }
        }
        let d = (value[0] - value[1]) / (T::TWO * h);
        for i in 0..na {
            add(grad, i, d * at(basis, i * na + jj));
        }
    }
    true
}

/// Storage of [`ubar`]: three `na`×`na` matrices and two `na`-vectors.
pub struct UbarWork<'a, T> {
    /// The null-space basis of `C`.
    pub basis: &'a mut [T],
    /// Work of [`super::law::null_basis`].
    pub gram: &'a mut [T],
    /// Work of [`super::law::null_basis`].
    pub v: &'a mut [T],
    /// Work of [`tangent_gradient`].
    pub buf: &'a mut [T],
    /// The smooth objective's gradient.
    pub grad: &'a mut [T],
}

/// The terms of [`ubar`] besides the storage: the active joints, their
/// limits (non-finite: none) and the weights.
pub struct UbarTerms<'a, T> {
    /// θ_a.
    pub active: &'a [T],
    /// Lower limits of the active joints.
    pub lo: &'a [T],
    /// Upper limits.
    pub hi: &'a [T],
    /// K̄ of the joint-limit measure (0: unused).
    pub joint_limits: T,
    /// Whether the smooth objective `f` of [`ubar`] is used.
    pub smooth: bool,
    /// Central-difference step of its gradient.
    pub step: T,
}

/// ū of eq. (61), written once for the generated code's controller and the
/// interpreter's simulator: `K̄_l ∇f_l` (the joint-limit measure, analytic)
/// plus, when `terms.smooth`, the gradient of `f` (the weighted sum of the
/// other objectives at the given active joints, evaluated through the
/// closure solve by the caller) by central differences along the null space
/// of `C` (`rc`×`na`, structural rank `c_rank`). Returns `false`, with `ubar`
/// zero, when no term applies (or the only smooth term failed).
#[allow(clippy::too_many_arguments)]
pub fn ubar<T: Real, F: FnMut(&[T]) -> Option<T>>(
    terms: &UbarTerms<'_, T>,
    c: &[T],
    rc: usize,
    na: usize,
    c_rank: usize,
    rank_tolerance: T,
    work: UbarWork<'_, T>,
    f: F,
    ubar: &mut [T],
) -> bool {
    for x in ubar.iter_mut().take(na) {
        *x = T::ZERO;
    }
    let mut used = false;
    if terms.joint_limits != T::ZERO {
        joint_limit_measure(terms.active, terms.lo, terms.hi, work.grad);
        for i in 0..na {
            add(ubar, i, terms.joint_limits * at(work.grad, i));
        }
        used = true;
    }
    if terms.smooth {
        let (k, _) = super::law::null_basis(
            c,
            rc,
            na,
            c_rank,
            rank_tolerance,
            work.basis,
            work.gram,
            work.v,
        );
        let basis: &[T] = work.basis;
        if tangent_gradient(
            terms.active,
            basis,
            k,
            na,
            terms.step,
            work.buf,
            work.grad,
            f,
        ) {
            for i in 0..na {
                add(ubar, i, at(work.grad, i));
            }
            used = true;
        }
    }
    used
}
