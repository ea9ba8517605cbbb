//! The scalar type of generated kinematics.
//!
//! Generated code is generic over [`Real`] (`fn f<T: Real>(q: &[T; N]) -> ...`) so one
//! source serves `f32` (single-precision FPUs such as a Cortex-M4F) and `f64`. Every
//! transcendental goes through [`libm`], so the trait works in `no_std`, except the
//! `f32` sine and cosine on bare-metal targets (`target_os = "none"`), which use the
//! `f32`-native kernel of [`crate::trig`] (libm's `sinf`/`cosf` compute in `f64`,
//! soft-float on a single-precision FPU). [`Real::sin_cos_batch`] takes the same
//! routine per type: libm per lane for `f64` and for `f32` on hosted targets (faster
//! there than the batched kernels, see BENCHMARKS.md), the `f32` kernel on bare metal.
//!
//! The trait is not sealed: a user may implement it for their own scalar (a dual
//! number for automatic differentiation, a fixed-point type), as long as every
//! function is total (no panic on any input).

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real scalar: `f32` or `f64` (or a user type with the same total behaviour).
///
/// The functions follow IEEE 754 / C99 semantics as implemented by `libm`: they never
/// panic, a NaN argument gives NaN except where noted ([`Real::max`] and [`Real::min`]
/// return the other argument when one is NaN, like C's `fmax`/`fmin`).
pub trait Real:
    Copy
    + PartialEq
    + PartialOrd
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Default
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// 2.
    const TWO: Self;
    /// π.
    const PI: Self;
    /// Machine epsilon: the distance from 1 to the next larger number.
    const EPSILON: Self;
    /// Not a number.
    const NAN: Self;
    /// Positive infinity (used as the "non-finite" marker of [`crate::Singular`]).
    const INFINITY: Self;
    /// The default absolute tolerance of the loop-closure solver
    /// ([`crate::SolveOptions::default`]): `1e-12` for `f64`, `1e-5` for `f32`.
    const DEFAULT_TOLERANCE: Self;

    /// Converts from `f64` (for `f32`: an `as` cast, rounding to nearest).
    fn from_f64(v: f64) -> Self;
    /// Converts to `f64` (exact for `f32` and `f64`).
    fn to_f64(self) -> f64;

    /// Sine (radians).
    fn sin(self) -> Self;
    /// Cosine (radians).
    fn cos(self) -> Self;
    /// `(sin, cos)` at once.
    fn sin_cos(self) -> (Self, Self);
    /// `(sin, cos)` of every lane of `x` at once: what generated code calls for all
    /// the angles of a function. This default calls [`Real::sin_cos`] per lane;
    /// `f64` uses libm per lane, `f32` the `f32`-native kernel of [`crate::trig`]
    /// on bare metal and libm per lane on hosted targets (the fastest measured).
    #[inline]
    fn sin_cos_batch<const K: usize>(x: [Self; K]) -> ([Self; K], [Self; K]) {
        let mut s = [Self::ZERO; K];
        let mut c = [Self::ZERO; K];
        for i in 0..K {
            (s[i], c[i]) = x[i].sin_cos();
        }
        (s, c)
    }
    /// Tangent (radians).
    fn tan(self) -> Self;
    /// Square root (NaN for a negative argument).
    fn sqrt(self) -> Self;
    /// Four-quadrant arc tangent of `self / x` (`self` is y), in (−π, π].
    fn atan2(self, x: Self) -> Self;
    /// Arc sine, in [−π/2, π/2] (NaN outside [−1, 1]).
    fn asin(self) -> Self;
    /// Arc cosine, in [0, π] (NaN outside [−1, 1]).
    fn acos(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `true` unless the value is NaN or ±∞.
    fn is_finite(self) -> bool;
    /// `true` if the value is NaN.
    fn is_nan(self) -> bool;
    /// The larger of two values (the other one if either is NaN).
    fn max(self, other: Self) -> Self;
    /// The smaller of two values (the other one if either is NaN).
    fn min(self, other: Self) -> Self;
    /// `sqrt(self² + other²)` without undue overflow or underflow.
    fn hypot(self, other: Self) -> Self;
    /// The magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
}

macro_rules! impl_real {
    ($t:ty, $tol:expr, $batch:path, $sin:ident, $cos:ident, $sincos:ident, $tan:ident, $sqrt:ident,
     $atan2:ident, $asin:ident, $acos:ident, $fabs:ident,
     $hypot:ident, $copysign:ident) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const PI: Self = core::f64::consts::PI as $t;
            const EPSILON: Self = <$t>::EPSILON;
            const NAN: Self = <$t>::NAN;
            const INFINITY: Self = <$t>::INFINITY;
            const DEFAULT_TOLERANCE: Self = $tol;

            #[inline]
            fn from_f64(v: f64) -> Self {
                v as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn sin(self) -> Self {
                $sin(self)
            }
            #[inline]
            fn cos(self) -> Self {
                $cos(self)
            }
            #[inline]
            fn sin_cos(self) -> (Self, Self) {
                $sincos(self)
            }
            #[inline]
            fn sin_cos_batch<const K: usize>(x: [Self; K]) -> ([Self; K], [Self; K]) {
                $batch(x)
            }
            #[inline]
            fn tan(self) -> Self {
                libm::$tan(self)
            }
            #[inline]
            fn sqrt(self) -> Self {
                $sqrt(self)
            }
            #[inline]
            fn atan2(self, x: Self) -> Self {
                libm::$atan2(self, x)
            }
            #[inline]
            fn asin(self) -> Self {
                libm::$asin(self)
            }
            #[inline]
            fn acos(self) -> Self {
                libm::$acos(self)
            }
            #[inline]
            fn abs(self) -> Self {
                libm::$fabs(self)
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline]
            fn is_nan(self) -> bool {
                <$t>::is_nan(self)
            }
            #[inline]
            fn max(self, other: Self) -> Self {
                // core's max is C's fmax, inlined (libm's is a call).
                <$t>::max(self, other)
            }
            #[inline]
            fn min(self, other: Self) -> Self {
                <$t>::min(self, other)
            }
            #[inline]
            fn hypot(self, other: Self) -> Self {
                libm::$hypot(self, other)
            }
            #[inline]
            fn copysign(self, sign: Self) -> Self {
                libm::$copysign(self, sign)
            }
        }
    };
}

use libm::{cos, sin, sincos};

// The trigonometry per scalar type (issue 14; the measurements are in
// BENCHMARKS.md, "Trigonometry per scalar type"): generated code calls
// `T::sin_cos_batch` (or `T::sin_cos`) in one text, and each type picks what
// is fastest where it runs, within 2 ulp everywhere.
// - f64: libm's `sincos` per lane on every target; the batched kernel
//   `trig::sin_cos_f64` and the inlined one-angle `trig::sin_cos_inline_f64`
//   stay available (and tested) but are slower than libm at the x86-64
//   baseline (SSE2), the inlined one also inside the Panda's FK + J.
// - f32 on bare-metal targets (`target_os = "none"`, e.g. a Cortex-M4F with a
//   single-precision FPU): the f32-native kernel of `crate::trig`, no double
//   arithmetic (libm's `sinf`/`cosf` compute in f64, soft-float there).
// - f32 on hosted targets (an FPU with f64): libm's `sincosf` per lane, faster
//   there than the f32-native kernel.

// The square root by the target's instruction. On x86 through the SSE2
// intrinsics, which the compiler encodes for the target's features (VEX
// where AVX is on): libm's x86 `sqrt` is an inline `sqrtsd`, legacy SSE,
// and legacy SSE inside AVX code pays for every transition (measured: a
// control step built with `-C target-cpu=x86-64-v3` 3× slower than at the
// baseline; BENCHMARKS.md, "Session 7"). Elsewhere libm's (on a Cortex-M4F
// its portable `sqrtf`, about 50 instructions: `vsqrt.f32` would need inline
// assembly in a register class that stable Rust gates on a feature it does
// not report for thumbv7em-none-eabihf).

/// `√x` (f64).
#[inline]
fn sqrt_f64(x: f64) -> f64 {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    {
        use core::arch::x86_64::{_mm_cvtsd_f64, _mm_set_sd, _mm_sqrt_sd};
        // SAFETY: SSE2 is enabled for the whole build (the cfg above); the
        // intrinsics only compute on registers.
        #[allow(unsafe_code)]
        unsafe {
            let v = _mm_set_sd(x);
            _mm_cvtsd_f64(_mm_sqrt_sd(v, v))
        }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    {
        libm::sqrt(x)
    }
}

/// `√x` (f32).
#[inline]
fn sqrt_f32(x: f32) -> f32 {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse"))]
    {
        use core::arch::x86_64::{_mm_cvtss_f32, _mm_set_ss, _mm_sqrt_ss};
        // SAFETY: SSE is enabled for the whole build (the cfg above); the
        // intrinsics only compute on registers.
        #[allow(unsafe_code)]
        unsafe {
            _mm_cvtss_f32(_mm_sqrt_ss(_mm_set_ss(x)))
        }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse")))]
    {
        libm::sqrtf(x)
    }
}

/// `sin_cos` of every lane through libm (the f64 batch).
#[inline]
fn sin_cos_lanes_f64<const K: usize>(x: [f64; K]) -> ([f64; K], [f64; K]) {
    let v = x.map(sincos);
    (v.map(|p| p.0), v.map(|p| p.1))
}

/// The f32 batch: the f32-native kernel on bare metal, libm per lane elsewhere.
#[inline]
fn sin_cos_batch_f32<const K: usize>(x: [f32; K]) -> ([f32; K], [f32; K]) {
    #[cfg(target_os = "none")]
    {
        crate::trig::sin_cos_f32(x)
    }
    #[cfg(not(target_os = "none"))]
    {
        let v = x.map(libm::sincosf);
        (v.map(|p| p.0), v.map(|p| p.1))
    }
}

/// `sinf` by the f32 batch's routine.
#[inline]
fn sin_f32(x: f32) -> f32 {
    sin_cos_batch_f32([x]).0[0]
}

/// `cosf` by the f32 batch's routine.
#[inline]
fn cos_f32(x: f32) -> f32 {
    sin_cos_batch_f32([x]).1[0]
}

/// `sincosf` by the f32 batch's routine.
#[inline]
fn sin_cos_f32(x: f32) -> (f32, f32) {
    let (s, c) = sin_cos_batch_f32([x]);
    (s[0], c[0])
}

impl_real!(
    f64,
    1e-12,
    sin_cos_lanes_f64,
    sin,
    cos,
    sincos,
    tan,
    sqrt_f64,
    atan2,
    asin,
    acos,
    fabs,
    hypot,
    copysign
);
impl_real!(
    f32,
    1e-5,
    sin_cos_batch_f32,
    sin_f32,
    cos_f32,
    sin_cos_f32,
    tanf,
    sqrt_f32,
    atan2f,
    asinf,
    acosf,
    fabsf,
    hypotf,
    copysignf
);
