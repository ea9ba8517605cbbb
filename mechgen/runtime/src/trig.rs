//! Batched `sin_cos` over `[T; K]`: every angle of a generated function at once.
//!
//! Generated kinematics need the sine and cosine of every joint angle (and of sums
//! of them, eq. 1). They are all known before any is used, so the generated code
//! collects them into one array and calls [`crate::Real::sin_cos_batch`], which for
//! `f32` on bare-metal targets lands here (for `f64`, and `f32` on hosted targets,
//! libm per lane measured faster, at the x86-64 baseline and with AVX2 alike; see
//! `real.rs`). Each lane is the same branch-free sequence; the `f64` kernel is one
//! loop per stage, which LLVM vectorises on the host (SSE2/AVX2), and in `f32` only
//! `f32` arithmetic is used (a Cortex-M4F never calls the soft-float `__aeabi_d*`
//! helpers).
//!
//! # Method
//!
//! 1. Cody–Waite range reduction: `n = round(x·2/π)`, `r = x − n·π/2` with π/2 split
//!    into parts whose products with `n` are exact (f64: fdlibm's three 33-bit parts
//!    and a tail; f32: four 12-bit parts and a 24-bit one), the rounding error of
//!    every subtraction kept (TwoSum), so that `r = hi + lo` to about 2⁻⁷⁰·|r| even
//!    next to a multiple of π/2.
//! 2. Minimax polynomials on `[−π/4, π/4]` (f64: fdlibm's `__sin`/`__cos` kernels,
//!    degree 13 and 14; f32: Cephes' `sinf`/`cosf`, degree 7 and 8), with the tail
//!    `lo` folded in to first order.
//! 3. The quadrant `n mod 4` swaps sine and cosine and flips their signs (bit
//!    operations, no branch).
//!
//! # Accuracy and range (tested in `tests/trig.rs` against a double-double reference)
//!
//! * `f64`, `|x| ≤ 2²⁰·π/2` (≈ 1.6·10⁶): at most 2 ulp (measured worst: 0.76 ulp on
//!   200,000 random angles, 0.50 ulp next to the multiples of π/2).
//! * `f32`, `|x| ≤ 2¹²·π/2` (≈ 6434, far beyond any joint angle): at most 2 ulp
//!   (measured worst: 0.77 ulp on every 257th float and next to each k·π/2).
//! * Larger finite angles take a scalar fallback lane by lane after the vector loop:
//!   `f64` calls `libm::sincos` (Payne–Hanek reduction, < 1 ulp); `f32` uses an
//!   integer Payne–Hanek reduction (a 32×96-bit product with 192 bits of 2/π, as in
//!   glibc's `sinf`; no `f64` arithmetic), accurate to 2 ulp as well (measured worst:
//!   1.47 ulp on 100,000 log-uniform angles up to `f32::MAX`).
//! * `±∞` and NaN give NaN for both the sine and the cosine (as C's `sin`/`cos`).
//! * One `f64` angle inlined, [`sin_cos_inline_f64`]: a two-part reduction up to
//!   2¹⁰·π/2, ≤ 2 ulp (measured worst 1.47 ulp), libm beyond and for non-finite.
//! * `sin(−0) = −0`, and every result lies in `[−1, 1]`.

// The polynomial and π/2 constants are quoted digit for digit from fdlibm and Cephes.
#![allow(clippy::excessive_precision)]

// ---------------------------------------------------------------- f64 ----

/// 2/π.
const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
/// 1.5·2⁵²: adding it rounds to an integer, which then sits in the low mantissa bits.
const TOINT: f64 = 6755399441055744.0;
/// π/2 in three parts of 33 bits and a tail (fdlibm `__rem_pio2`).
const PIO2_1: f64 = 1.57079632673412561417e+00;
const PIO2_2: f64 = 6.07710050630396597660e-11;
const PIO2_3: f64 = 2.02226624871116645580e-21;
const PIO2_3T: f64 = 8.47842766036889956997e-32;
/// The vector path's bound: `n·PIO2_1` is exact while `|n| < 2²⁰`.
const BOUND_F64: f64 = 1.6470993291652855e6; // 2^20 · π/2

const S1: f64 = -1.66666666666666324348e-01;
const S2: f64 = 8.33333333332248946124e-03;
const S3: f64 = -1.98412698298579493134e-04;
const S4: f64 = 2.75573137070700676789e-06;
const S5: f64 = -2.50507602534068634195e-08;
const S6: f64 = 1.58969099521155010221e-10;
const C1: f64 = 4.16666666666666019037e-02;
const C2: f64 = -1.38888888888741095749e-03;
const C3: f64 = 2.48015872894767294178e-05;
const C4: f64 = -2.75573143513906633035e-07;
const C5: f64 = 2.08757232129817482790e-09;
const C6: f64 = -1.13596475577881948265e-11;

/// `sin(x + y)` for `|x + y| ≤ π/4`, `y` the tail of `x` (fdlibm `__sin`).
#[inline(always)]
fn sin_kernel_f64(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// `cos(x + y)` for `|x + y| ≤ π/4` (fdlibm `__cos`), given `xy = x·y`.
#[inline(always)]
fn cos_kernel_f64(x: f64, xy: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    one_minus + (((1.0 - one_minus) - hz) + (z * r - xy))
}

/// `a − b = d + e` exactly (Knuth's TwoSum).
#[inline(always)]
fn two_diff_f64(a: f64, b: f64) -> (f64, f64) {
    let d = a - b;
    let bb = a - d;
    (d, (a - (d + bb)) + (bb - b))
}

/// Rotate `(sin r, cos r)` by `n·π/2`: swap where `n` is odd, and flip the
/// signs by bit 1 of `n` and of `n + 1`. Bit operations only (no compare),
/// so that the loop over lanes vectorises at SSE2 as well.
#[inline(always)]
fn quadrant_f64(n: u64, s: f64, c: f64) -> (f64, f64) {
    let odd = 0u64.wrapping_sub(n & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let a = (cb & odd) | (sb & !odd);
    let b = (sb & odd) | (cb & !odd);
    let sign_s = (n & 2) << 62;
    let sign_c = (n.wrapping_add(1) & 2) << 62;
    (f64::from_bits(a ^ sign_s), f64::from_bits(b ^ sign_c))
}

/// `(sin x, cos x)` of every lane, `f64` (accuracy: see the module documentation).
///
/// Written as one loop per stage over the lanes (reduction, kernels,
/// quadrant), each the same branch-free sequence per lane, so that LLVM
/// vectorises every stage (2 lanes at SSE2, 4 with AVX2). Seven angles at
/// SSE2: 60–83 ns (median 63 of six runs) instead of 81 ns as one loop of
/// whole lanes, still slower than libm per lane there and with AVX2
/// (BENCHMARKS.md). The lanes valid for
/// `|x| ≤ BOUND_F64` (garbage, never a panic, outside) are then fixed by a
/// scalar pass.
#[inline]
pub fn sin_cos_f64<const K: usize>(x: [f64; K]) -> ([f64; K], [f64; K]) {
    // Cody–Waite: n = round(x·2/π) by the 1.5·2⁵² shift (its low bits hold n
    // in two's complement); every product with f is exact, each subtraction
    // keeps its error; r = hi + lo.
    let mut n = [0u64; K];
    let mut hi = [0.0; K];
    let mut lo = [0.0; K];
    for i in 0..K {
        let shifted = x[i] * INV_PIO2 + TOINT;
        n[i] = shifted.to_bits();
        let f = shifted - TOINT;
        let r1 = x[i] - f * PIO2_1; // exact
        let (r2, e2) = two_diff_f64(r1, f * PIO2_2);
        let (r3, e3) = two_diff_f64(r2, f * PIO2_3);
        // The tail negated, so that x = −0 keeps its sign (−0 − +0 = −0).
        let minus_tail = f * PIO2_3T - (e2 + e3);
        hi[i] = r3 - minus_tail;
        lo[i] = (r3 - hi[i]) - minus_tail;
    }
    let mut s = [0.0; K];
    let mut c = [0.0; K];
    for i in 0..K {
        s[i] = sin_kernel_f64(hi[i], lo[i]);
        c[i] = cos_kernel_f64(hi[i], hi[i] * lo[i]);
    }
    for i in 0..K {
        (s[i], c[i]) = quadrant_f64(n[i], s[i], c[i]);
    }
    for i in 0..K {
        // Huge, ±∞ or NaN: libm (NaN for ±∞ and NaN).
        if x[i].is_nan() || x[i].abs() > BOUND_F64 {
            (s[i], c[i]) = libm::sincos(x[i]);
        }
    }
    (s, c)
}

// ------------------------------------------------- f64, one angle inline ----

/// π/2 − `PIO2_1` − `PIO2_2` to 53 bits (fdlibm's `pio2_2t`).
const PIO2_2T: f64 = 2.02226624879595063154e-21;
/// The inline path's bound, 2¹⁰·π/2 (≈ 1608 rad, far beyond any joint angle):
/// below it the two-part reduction keeps `sin_cos_inline_f64` within 2 ulp (tested
/// next to every multiple of π/2 up to it).
pub const INLINE_BOUND_F64: f64 = 1608.4954386379741;

/// `(sin(r + n·π/2), cos(r + n·π/2))` from `(sin r, cos r)`: `(A s + B c, A c − B s)`
/// with `(A, B)` per `n mod 4`. `B = −0` in quadrant 0 keeps `sin(−0) = −0`.
const QUADRANT_F64: [[f64; 2]; 4] = [[1.0, -0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]];

/// `(sin x, cos x)` of one `f64` angle, inlined where it is called: no libm call on
/// the path of every `|x| ≤ INLINE_BOUND_F64`.
///
/// Cody–Waite reduction `r = x − n·π/2` (`n` rounded by the `1.5·2⁵²` trick) with
/// π/2 in two 33-bit parts and a 53-bit tail (fdlibm's second level): `n·PIO2_1`
/// and `n·PIO2_2` are exact, `x − n·PIO2_1` is exact, the error of the next
/// subtraction is kept (Fast2Sum; exact as well where it cancels), and only the
/// tail product rounds. The fdlibm kernels `__sin`/`__cos` on `[−π/4, π/4]`
/// without a tail argument (`r` rounded to one `f64`), and the quadrant by a
/// table of `(A, B)` (no branch). Measured worst error 1.47 ulp
/// (`tests/trig.rs`: ≤ 2 ulp against a double-double reference on random
/// angles and next to each `k·π/2` up to the bound; `sin(±0) = ±0`).
///
/// Beyond the bound, and for ±∞ and NaN, one rarely taken branch calls
/// `libm::sincos` (its Payne–Hanek reduction; NaN for ±∞ and NaN).
///
/// Not `Real`'s default: at the x86-64 baseline (SSE2, no FMA) libm's `sincos`
/// is faster, alone and inside the Panda's FK + J (BENCHMARKS.md, issue 14).
#[inline(always)]
pub fn sin_cos_inline_f64(x: f64) -> (f64, f64) {
    // Beyond the bound, ±∞ and NaN.
    if x.is_nan() || x.abs() > INLINE_BOUND_F64 {
        return sin_cos_beyond_bound_f64(x);
    }
    let shifted = x * INV_PIO2 + TOINT;
    let n = shifted.to_bits(); // low bits: round(x·2/π) in two's complement
    let f = shifted - TOINT;
    let r1 = x - f * PIO2_1; // exact
    let w = f * PIO2_2; // exact
    let d = r1 - w;
    let e = (r1 - d) - w; // r1 − w = d + e exactly
    let r = d - (f * PIO2_2T - e);
    let s = sin_kernel_f64(r, 0.0);
    let c = cos_kernel_f64(r, 0.0);
    let [a, b] = QUADRANT_F64[(n & 3) as usize];
    (s * a + c * b, c * a - s * b)
}

/// The fallback of [`sin_cos_inline_f64`]: libm, out of line.
#[cold]
#[inline(never)]
fn sin_cos_beyond_bound_f64(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

// ---------------------------------------------------------------- f32 ----

const INV_PIO2_F32: f32 = f32::from_bits(0x3f22_f983); // 0.63661975
/// 1.5·2²³.
const TOINT_F32: f32 = 12_582_912.0;
/// π/2 = P1 + P2 + P3 + P4 + P5 (+ 2.7·10⁻²⁴): P1 … P4 have 12 significant bits (so
/// their products with `n` are exact while `|n| < 2¹²`), P5 24.
const P1_F32: f32 = f32::from_bits(0x3fc9_0000); // 1.5703125
const P2_F32: f32 = f32::from_bits(0x39fd_a000); // 4.8375130e-4
const P3_F32: f32 = f32::from_bits(0x33a2_2000); // 7.5495336e-8
const P4_F32: f32 = f32::from_bits(0x2c34_6000); // 2.5632829e-12
const P5_F32: f32 = f32::from_bits(0x248d_3132); // 6.1232343e-17
/// The vector path's bound: 2¹²·π/2.
const BOUND_F32: f32 = 6433.981;

const S1_F32: f32 = -1.666_665_5e-1;
const S2_F32: f32 = 8.332_161e-3;
const S3_F32: f32 = -1.951_529_6e-4;
const C1_F32: f32 = 4.166_664_6e-2;
const C2_F32: f32 = -1.388_731_6e-3;
const C3_F32: f32 = 2.443_315_7e-5;

/// `(sin(x + y), cos(x + y))` for `|x + y| ≤ π/4`, in `f32`.
#[inline(always)]
fn kernel_f32(x: f32, y: f32) -> (f32, f32) {
    let z = x * x;
    let v = z * x;
    // fdlibm's order keeps sin(−0) = −0.
    let s = x - ((z * (0.5 * y - v * (S2_F32 + z * S3_F32)) - y) - v * S1_F32);
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    let c = one_minus
        + (((1.0 - one_minus) - hz) + (z * z * (C1_F32 + z * (C2_F32 + z * C3_F32)) - x * y));
    (s, c)
}

/// `a − b = d + e` exactly (Knuth's TwoSum).
#[inline(always)]
fn two_diff_f32(a: f32, b: f32) -> (f32, f32) {
    let d = a - b;
    let bb = a - d;
    (d, (a - (d + bb)) + (bb - b))
}

/// Rotate `(sin r, cos r)` by `n·π/2`.
#[inline(always)]
fn quadrant_f32(n: u32, s: f32, c: f32) -> (f32, f32) {
    let swap = n & 1 == 1;
    let (a, b) = if swap { (c, s) } else { (s, c) };
    let sign_s = (n & 2) << 30;
    let sign_c = (n.wrapping_add(1) & 2) << 30;
    (
        f32::from_bits(a.to_bits() ^ sign_s),
        f32::from_bits(b.to_bits() ^ sign_c),
    )
}

/// One lane of the vector path, valid for `|x| ≤ BOUND_F32`.
#[inline(always)]
fn sin_cos_lane_f32(x: f32) -> (f32, f32) {
    let shifted = x * INV_PIO2_F32 + TOINT_F32;
    let n = shifted.to_bits();
    let f = shifted - TOINT_F32;
    let r1 = x - f * P1_F32; // exact
    let (r2, e2) = two_diff_f32(r1, f * P2_F32);
    let (r3, e3) = two_diff_f32(r2, f * P3_F32);
    let (r4, e4) = two_diff_f32(r3, f * P4_F32);
    let minus_tail = f * P5_F32 - ((e2 + e3) + e4);
    let hi = r4 - minus_tail;
    let lo = (r4 - hi) - minus_tail;
    let (s, c) = kernel_f32(hi, lo);
    quadrant_f32(n, s, c)
}

/// 2/π in binary, 8 bits per step: word `k` is ⌊2/π · 2^(8k+8)⌋ mod 2³² (glibc's
/// `__inv_pio4`), so any 96-bit window is three words.
const INV_PIO2_BITS: [u32; 24] = [
    0xa2, 0xa2f9, 0xa2f983, 0xa2f9836e, 0xf9836e4e, 0x836e4e44, 0x6e4e4415, 0x4e441529, 0x441529fc,
    0x1529fc27, 0x29fc2757, 0xfc2757d1, 0x2757d1f5, 0x57d1f534, 0xd1f534dd, 0xf534ddc0, 0x34ddc0db,
    0xddc0db62, 0xc0db6295, 0xdb629599, 0x6295993c, 0x95993c43, 0x993c4390, 0x3c439041,
];

/// π/2·2⁻⁶² as the sum of two `f32` (bit patterns: the decimal would round).
const PI63_HI: f32 = f32::from_bits(0x20c9_0fdb); // 3.4061217e-19
const PI63_LO: f32 = f32::from_bits(0x943b_bd2e); // -9.4783964e-27

/// Payne–Hanek reduction of a finite `|x| ≥ BOUND_F32` in integer arithmetic (a
/// 32×96-bit product of the mantissa with the 2/π window its exponent selects, as
/// in glibc's `sinf`): the quadrant and `r = x − n·π/2` as `hi + lo`.
fn reduce_large_f32(x: f32) -> (u32, f32, f32) {
    let xi = x.to_bits();
    let start = ((xi >> 26) & 15) as usize;
    let shift = (xi >> 23) & 7;
    let m = ((xi & 0x00ff_ffff) | 0x0080_0000) << shift;
    let (a0, a4, a8) = (
        INV_PIO2_BITS[start],
        INV_PIO2_BITS[start + 4],
        INV_PIO2_BITS[start + 8],
    );
    let res0 = u64::from(m.wrapping_mul(a0));
    let res1 = u64::from(m) * u64::from(a4);
    let res2 = u64::from(m) * u64::from(a8);
    let res = ((res2 >> 32) | (res0 << 32)).wrapping_add(res1);
    let n = res.wrapping_add(1 << 61) >> 62;
    let frac = res.wrapping_sub(n << 62) as i64; // 2.62 fixed point in [−½, ½)
    let hi_i = frac as f32;
    let lo_i = frac.wrapping_sub(hi_i as i64) as f32;
    let hi = hi_i * PI63_HI;
    let lo = lo_i * PI63_HI + hi_i * PI63_LO;
    let r = hi + lo;
    let tail = (hi - r) + lo;
    let n = n as u32;
    if x.is_sign_negative() {
        (n.wrapping_neg(), -r, -tail)
    } else {
        (n, r, tail)
    }
}

/// `(sin x, cos x)` of every lane, `f32` arithmetic only (accuracy: see the module
/// documentation).
#[inline]
pub fn sin_cos_f32<const K: usize>(x: [f32; K]) -> ([f32; K], [f32; K]) {
    let mut s = [0.0; K];
    let mut c = [0.0; K];
    for i in 0..K {
        (s[i], c[i]) = sin_cos_lane_f32(x[i]);
    }
    for i in 0..K {
        if x[i].is_nan() || x[i].abs() > BOUND_F32 {
            (s[i], c[i]) = sin_cos_large_f32(x[i]);
        }
    }
    (s, c)
}

/// The scalar fallback: NaN for ±∞ and NaN, else the integer reduction.
#[inline(never)]
fn sin_cos_large_f32(x: f32) -> (f32, f32) {
    if !x.is_finite() {
        return (f32::NAN, f32::NAN);
    }
    let (n, hi, lo) = reduce_large_f32(x);
    let (s, c) = kernel_f32(hi, lo);
    quadrant_f32(n, s, c)
}
