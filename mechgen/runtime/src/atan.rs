//! `atan2(y, x)` on the upper half plane (`y ≥ 0`, the angle in `[0, π]`)
//! with no branch: the angle of a rotation from its `(sin θ, cos θ)`, on the
//! control step's path ([`crate::Posture::error_to`] of `Pose3`, rotation
//! errors beyond the small-angle series). libm's `atan2` picks among its
//! ranges by branches, which a rotation error that changes from step to
//! step can mispredict; here every range is a select of the operands, and
//! the one division and the polynomial are the same for all of them.
//! Measured (`step_profile`, Panda, desired poses 0.3 rad per joint away):
//! the pose and its error 88.9 → 85.7 ns, the control step 221.7 → 220.8 ns
//! (BENCHMARKS.md, "Session 7": the far error's cost is mostly its chain of
//! square root, division and polynomial, not mispredicts).
//!
//! # Method
//!
//! With `a = min(y, |x|)`, `b = max(y, |x|)`, `φ = atan(a/b) ∈ [0, π/4]`
//! takes fdlibm's `atan` on `t = a/b`: `t ≤ 7/16` directly,
//! `t ≤ 11/16` as `atan(½) + atan((2a − b)/(2b + a))`, else
//! `π/4 + atan((a − b)/(a + b))` (the offsets in two parts), the same
//! polynomial on `|·| ≤ 7/16` (f64: fdlibm's 11 terms; f32: its 5).
//! Then `θ = φ`, `π/2 − φ` (`y > |x|`), `π − φ` (`x < 0`) or `π/2 + φ`
//! (both), the constants again in two parts.
//!
//! # Accuracy (tested in `tests/atan.rs`)
//!
//! f64: within 2 ulp of libm's `atan2` (itself within 1 ulp) for every
//! finite `y ≥ 0`, `x` (measured worst: 1.0 ulp); f32: within 2 ulp of the
//! true angle (measured worst: 1.41 ulp). `atan2_upper(0, ±0) = 0` (libm: π for `−0`: the
//! sign of a zero is not read); NaN in, NaN out; both
//! infinite: NaN (libm: π/4 or 3π/4). `y < 0` is outside the contract.

// The polynomials and split constants are quoted digit for digit from fdlibm.
#![allow(clippy::excessive_precision)]

use crate::real::Real;
use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI as PI_F64};

/// fdlibm `atan`'s polynomial on `|x| ≤ 7/16` (f64).
const AT_F64: [f64; 11] = [
    3.33333333333329318027e-01,
    -1.99999999998764832476e-01,
    1.42857142725034663711e-01,
    -1.11111104054623557880e-01,
    9.09088713343650656196e-02,
    -7.69187620504482999495e-02,
    6.66107313738753120669e-02,
    -5.83357013379057348645e-02,
    4.97687799461593236017e-02,
    -3.65315727442169155270e-02,
    1.62858201153657823623e-02,
];

/// fdlibm `atanf`'s polynomial (f32).
const AT_F32: [f64; 5] = [
    3.3333328366e-01,
    -1.9999158382e-01,
    1.4253635705e-01,
    -1.0648017377e-01,
    6.1687607318e-02,
];

/// `atan(½)` and `π/4` in two parts: `(hi, lo)` for f64 and f32 (fdlibm;
/// the f64 leading parts of π/4, π/2 and π are core's constants, the same
/// doubles).
const ATAN_HALF: [(f64, f64); 2] = [
    (4.63647609000806093515e-01, 2.26987774529616870924e-17),
    (4.6364760399e-01, 5.0121582440e-09),
];
const QUARTER_PI: [(f64, f64); 2] = [
    (FRAC_PI_4, 3.06161699786838301793e-17),
    (7.8539812565e-01, 3.7748947079e-08),
];
/// `π/2` and `π` in two parts (fdlibm `atan2`'s `pi_lo` halved for `π/2`).
const HALF_PI: [(f64, f64); 2] = [
    (FRAC_PI_2, 6.12323399573676603587e-17),
    (1.5707962513e+00, 7.5497894159e-08),
];
const PI: [(f64, f64); 2] = [
    (PI_F64, 1.2246467991473531772e-16),
    (3.1415925026e+00, 1.5099578832e-07),
];

/// `atan2(y, x)` for `y ≥ 0`, in `[0, π]`, with no branch (module docs).
#[inline(always)]
pub fn atan2_upper<T: Real>(y: T, x: T) -> T {
    // f32 where the type's precision is single (a constant: folds).
    let single = T::EPSILON > T::from_f64(1e-10);
    let part = |c: &[(f64, f64); 2]| {
        let (hi, lo) = c[usize::from(single)];
        (T::from_f64(hi), T::from_f64(lo))
    };
    let ax = x.abs();
    let swap = y > ax;
    let (a, b) = if swap { (ax, y) } else { (y, ax) };
    // Near overflow, both scaled by a power of two (exact; the ratio kept).
    // (Each constant converted where it is written: no conversion from f64
    // at run time, which is soft-float on a Cortex-M4F.)
    let limit = if single {
        T::from_f64(1e30)
    } else {
        T::from_f64(1e300)
    };
    let scale = if b > limit {
        T::from_f64(1.0 / 256.0)
    } else {
        T::ONE
    };
    let (a, b) = (a * scale, b * scale);
    // t = a/b against 7/16 and 11/16, multiplied out (no division yet).
    let mid = a > T::from_f64(7.0 / 16.0) * b;
    let high = a > T::from_f64(11.0 / 16.0) * b;
    let (num, den) = if high {
        (a - b, a + b)
    } else if mid {
        (a + a - b, b + b + a)
    } else {
        (a, b)
    };
    let zero = (T::ZERO, T::ZERO);
    let (off_hi, off_lo) = if high {
        part(&QUARTER_PI)
    } else if mid {
        part(&ATAN_HALF)
    } else {
        zero
    };
    // b = 0 only at the origin (then `a = 0`, neither `mid` nor `high`):
    // 0/1 there, atan2(0, 0) = 0. A NaN `b` stays in `den`.
    let den = if b == T::ZERO { T::ONE } else { den };
    let t = num / den;
    let z = t * t;
    let w = z * z;
    let p = if single {
        let c = |i: usize| T::from_f64(AT_F32[i]);
        z * (c(0) + w * (c(2) + w * c(4))) + w * (c(1) + w * c(3))
    } else {
        let c = |i: usize| T::from_f64(AT_F64[i]);
        // Estrin in w = t⁴ for each of fdlibm's two halves.
        let w2 = w * w;
        let w4 = w2 * w2;
        let odd = (c(0) + w * c(2)) + w2 * (c(4) + w * c(6)) + w4 * (c(8) + w * c(10));
        let even = (c(1) + w * c(3)) + w2 * (c(5) + w * c(7)) + w4 * c(9);
        z * odd + w * even
    };
    // atan(t), small: φ = atan(a/b) = off + r.
    let r = t - t * p;
    let negative = x < T::ZERO;
    let (base_hi, base_lo) = match (swap, negative) {
        (false, false) => zero,
        (true, _) => part(&HALF_PI),
        (false, true) => part(&PI),
    };
    // θ = base ± φ (minus where exactly one of swap, negative holds), the
    // sum of the leading parts exact by TwoSum (off the division's path).
    let minus = swap != negative;
    let (off_hi, off_lo, r) = if minus {
        (-off_hi, -off_lo, -r)
    } else {
        (off_hi, off_lo, r)
    };
    let h = base_hi + off_hi;
    let v = h - base_hi;
    let e = (base_hi - (h - v)) + (off_hi - v);
    h + (r + (e + (base_lo + off_lo)))
}
