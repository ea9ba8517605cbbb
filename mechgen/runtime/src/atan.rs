//! The arc tangent of the rotation error ([`crate::Posture::error_to`] of
//! `Pose3`, rotation errors beyond the small-angle series): `atan(√z)/√z`
//! on `z ∈ [0, 1]` as one polynomial in `z`. The rotation error needs
//! `θ/(2 sin θ)`, which this gives from `z = tan²(θ/2)` (or of `(π − θ)/2`)
//! with one division and no square root on its chain: no `atan2`, whose
//! range reduction (a second division and selects) and the square root
//! before it made the far rotation error the longest chain of the control
//! step (BENCHMARKS.md, "Session 8").
//!
//! # Method and accuracy
//!
//! `atan(√z)/√z = Σ (−z)ᵏ/(2k+1)` is analytic on `z > −1`: on `[0, 1]` its
//! Chebyshev interpolant converges like `(3 + √8)⁻ⁿ`, 20 terms in f64 and 9
//! in f32, evaluated by Estrin's scheme (five and four levels of
//! independent products). The coefficients are from
//! `scripts/fit_atan_ratio.py` (60 digits, rounded to the type); relative
//! error at most 1.83 ε in f64 and 1.40 ε in f32 (the script's bound, each
//! operation rounded; `tests/atan.rs` checks 3 ε against libm's `atan` in
//! f64 over the whole interval). NaN in, NaN out.

// The coefficients are quoted digit for digit from the fit.
#![allow(clippy::excessive_precision)]

use crate::real::Real;

/// `atan(√z)/√z` on `z ∈ [0, 1]` (`= Σ (−z)ᵏ/(2k+1)`; ½·`θ / tan(θ/2)` for
/// `z = tan²(θ/2)`, θ up to a quarter turn): one polynomial in `z`, no
/// range reduction, no division (coefficients: `scripts/fit_atan_ratio.py`,
/// Chebyshev interpolation at 60 digits; relative error at most 1.83 ε in
/// f64 with 20 terms, 1.40 ε in f32 with 9, tested in `tests/atan.rs`).
/// Outside `[0, 1]` it is the polynomial, not the function.
#[inline(always)]
pub fn atan_ratio<T: Real>(z: T) -> T {
    if T::EPSILON > T::from_f64(1e-10) {
        estrin(&ATAN_RATIO_F32, z)
    } else {
        estrin(&ATAN_RATIO_F64, z)
    }
}

/// `Σ c_k zᵏ` by Estrin's scheme (pairs `c_2i + z c_2i+1`, then pairs of
/// those with `z²`, `z⁴`, …: ⌈log₂ N⌉ levels of independent products
/// instead of Horner's chain of N).
#[inline(always)]
fn estrin<T: Real, const N: usize>(c: &[f64; N], z: T) -> T {
    let mut level: [T; N] = core::array::from_fn(|i| T::from_f64(c[i]));
    let (mut len, mut power) = (N, z);
    while len > 1 {
        for i in 0..len.div_ceil(2) {
            level[i] = if 2 * i + 1 < len {
                level[2 * i] + power * level[2 * i + 1]
            } else {
                level[2 * i]
            };
        }
        len = len.div_ceil(2);
        power = power * power;
    }
    level[0]
}

/// [`atan_ratio`] in f64 (`scripts/fit_atan_ratio.py`).
const ATAN_RATIO_F64: [f64; 20] = [
    1.0,
    -0.333333333333307,
    0.1999999999964796,
    -0.14285714266926733,
    0.11111110578002083,
    -0.09090899793217341,
    0.07692198997458294,
    -0.06665764910689723,
    0.058768281144872724,
    -0.052374234719188166,
    0.04668745304848529,
    -0.040811247503178855,
    0.03387126702700675,
    -0.02556862364437174,
    0.01671959606350739,
    -0.00899108054265826,
    0.003751138483965141,
    -0.0011252544302234645,
    0.00021423810738603946,
    -1.93423475928923e-05,
];
/// [`atan_ratio`] in f32, the f32 values (`scripts/fit_atan_ratio.py`).
const ATAN_RATIO_F32: [f64; 9] = [
    1.0,
    -0.333330363035202,
    0.1999187171459198,
    -0.14197798073291779,
    0.10618370771408081,
    -0.07456854730844498,
    0.04213762283325195,
    -0.015731249004602432,
    0.0027662834618240595,
];
