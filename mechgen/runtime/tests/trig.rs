//! Accuracy of the batched `sin_cos` (`mechgen_runtime::trig`) against a
//! double-double reference (≈ 104 bits): f64 ≤ 2 ulp up to 2²⁰·π/2, f32 ≤ 2 ulp up
//! to 2¹²·π/2 and in the integer fallback beyond, the libm fallback for huge f64,
//! NaN for non-finite angles.

#![allow(clippy::needless_range_loop)]

mod common;

use common::{RandomMatrices, Rng};
use mechgen_runtime::trig::{sin_cos_f32, sin_cos_f64, sin_cos_inline_f64, INLINE_BOUND_F64};
use mechgen_runtime::Real;

// ------------------------------------------------ double-double reference ----

#[derive(Clone, Copy, Debug)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd(s, (a - (s - bb)) + (b - bb))
}

fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd(s, b - (s - a))
}

fn split(a: f64) -> (f64, f64) {
    let t = 134_217_729.0 * a; // 2^27 + 1
    let hi = t - (t - a);
    (hi, a - hi)
}

fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    Dd(p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

/// The accurate double-double sum (relative error ≤ 3u², Joldes–Muller–Popescu).
fn add(a: Dd, b: Dd) -> Dd {
    let s = two_sum(a.0, b.0);
    let t = two_sum(a.1, b.1);
    let v = quick_two_sum(s.0, s.1 + t.0);
    quick_two_sum(v.0, v.1 + t.1)
}

fn neg(a: Dd) -> Dd {
    Dd(-a.0, -a.1)
}

fn mul(a: Dd, b: Dd) -> Dd {
    let p = two_prod(a.0, b.0);
    quick_two_sum(p.0, p.1 + (a.0 * b.1 + a.1 * b.0))
}

fn div_f(a: Dd, d: f64) -> Dd {
    let q1 = a.0 / d;
    let r = add(a, neg(two_prod(q1, d)));
    let q2 = r.0 / d;
    quick_two_sum(q1, q2)
}

/// π/2 as four doubles (212 bits).
const PIO2: [f64; 4] = [
    core::f64::consts::FRAC_PI_2,
    6.123233995736766e-17,
    -1.4973849048591698e-33,
    5.562271104316826e-50,
];

/// `(sin x, cos x)` as double-doubles, for `|x| ≤ 2²⁶`.
fn reference(x: f64) -> (Dd, Dd) {
    let n = (x / PIO2[0]).round();
    let mut r = Dd(x, 0.0);
    for p in PIO2 {
        r = add(r, neg(two_prod(n, p)));
    }
    let r2 = mul(r, r);
    // Taylor series; |r| ≤ π/4 + ε, 30 terms reach far below 2^-110.
    let (mut s, mut term) = (r, r);
    for k in 1..30 {
        term = div_f(mul(term, neg(r2)), (2 * k * (2 * k + 1)) as f64);
        s = add(s, term);
    }
    let (mut c, mut term) = (Dd(1.0, 0.0), Dd(1.0, 0.0));
    for k in 1..30 {
        term = div_f(mul(term, neg(r2)), ((2 * k - 1) * (2 * k)) as f64);
        c = add(c, term);
    }
    match (n as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, neg(s)),
        2 => (neg(s), neg(c)),
        _ => (neg(c), s),
    }
}

/// |y − reference| in units of the last place of the reference, for `bits`
/// significand bits (53 or 24). A zero reference (x = 0) counts its sign only.
fn ulp_error(y: f64, reference: Dd, bits: i32) -> f64 {
    if reference.0 == 0.0 {
        return if y == 0.0 { 0.0 } else { f64::INFINITY };
    }
    let exponent = reference.0.abs().log2().floor() as i32;
    let min_exponent = if bits == 24 { -126 } else { -1022 };
    let ulp = 2f64.powi(exponent.max(min_exponent) - (bits - 1));
    ((y - reference.0) - reference.1).abs() / ulp
}

/// The largest error of the batched kernel over `xs` (sine and cosine), with the
/// worst argument.
fn worst_f64(xs: &[f64]) -> (f64, f64) {
    worst_f64_by(xs, sin_cos_f64)
}

/// The same for any `f64` routine over 8 lanes.
fn worst_f64_by(xs: &[f64], f: impl Fn([f64; 8]) -> ([f64; 8], [f64; 8])) -> (f64, f64) {
    let mut worst = (0.0, 0.0);
    for chunk in xs.chunks_exact(8) {
        let lanes: [f64; 8] = chunk.try_into().unwrap();
        let (s, c) = f(lanes);
        for i in 0..8 {
            let (rs, rc) = reference(lanes[i]);
            let e = ulp_error(s[i], rs, 53).max(ulp_error(c[i], rc, 53));
            if e > worst.0 {
                worst = (e, lanes[i]);
            }
        }
    }
    worst
}

fn worst_f32(xs: &[f32]) -> (f64, f32) {
    let mut worst = (0.0, 0.0);
    for chunk in xs.chunks_exact(8) {
        let lanes: [f32; 8] = chunk.try_into().unwrap();
        let (s, c) = sin_cos_f32(lanes);
        for i in 0..8 {
            // libm's f64 sincos (< 1 ulp of f64) is a 2^-29-ulp reference for f32.
            let (rs, rc) = libm::sincos(lanes[i] as f64);
            let e = ulp_error(s[i] as f64, Dd(rs, 0.0), 24).max(ulp_error(
                c[i] as f64,
                Dd(rc, 0.0),
                24,
            ));
            if e > worst.0 {
                worst = (e, lanes[i]);
            }
        }
    }
    worst
}

/// The doubles nearest to k·π/2 and their neighbours: the hardest reductions.
fn near_multiples_f64(k_max: i64, step: i64) -> Vec<f64> {
    let mut xs = Vec::new();
    let mut k = 1;
    while k <= k_max {
        let mut m = Dd(0.0, 0.0);
        for p in PIO2 {
            m = add(m, two_prod(k as f64, p));
        }
        for d in -2i64..=2 {
            let x = f64::from_bits((m.0.to_bits() as i64 + d) as u64);
            xs.push(x);
            xs.push(-x);
        }
        k += step;
    }
    xs.resize(xs.len().div_ceil(8) * 8, 0.5);
    xs
}

#[test]
fn the_reference_agrees_with_libm() {
    let mut rng = Rng::new(7);
    for _ in 0..2000 {
        let x = (rng.uniform() - 0.5) * 200.0;
        let (s, c) = reference(x);
        assert!(ulp_error(libm::sin(x), s, 53) <= 1.0, "sin {x}");
        assert!(ulp_error(libm::cos(x), c, 53) <= 1.0, "cos {x}");
    }
}

#[test]
fn f64_within_2_ulp_up_to_the_vector_bound() {
    let mut rng = Rng::new(11);
    let mut xs = Vec::new();
    for scale in [1.0, 10.0, 1e3, 1e5, 1.6e6] {
        for _ in 0..40_000 {
            xs.push((rng.uniform() - 0.5) * 2.0 * scale);
        }
    }
    for e in -300..0 {
        xs.push(1.37 * 10f64.powi(e));
        xs.push(-0.71 * 10f64.powi(e));
    }
    xs.resize(xs.len().div_ceil(8) * 8, 0.25);
    let (e, x) = worst_f64(&xs);
    println!("f64 random: max error {e:.3} ulp at {x:e}");
    assert!(e <= 2.0, "{e} ulp at {x:e}");
    let (e, x) = worst_f64(&near_multiples_f64(1 << 20, 97));
    println!("f64 near k·π/2: max error {e:.3} ulp at {x:e}");
    assert!(e <= 2.0, "{e} ulp at {x:e}");
}

#[test]
fn f64_huge_angles_take_libm() {
    for x in [1.7e6, -3.3e7, 1e22, -1e300, f64::MAX, 2f64.powi(1000) * 1.1] {
        let (s, c) = sin_cos_f64([x, 0.5]);
        let (ls, lc) = libm::sincos(x);
        assert_eq!(
            (s[0].to_bits(), c[0].to_bits()),
            (ls.to_bits(), lc.to_bits())
        );
        assert!(s[0].abs() <= 1.0 && c[0].abs() <= 1.0);
        assert_eq!((s[1], c[1]), libm::sincos(0.5), "other lanes unaffected");
    }
}

#[test]
fn f32_within_2_ulp_up_to_the_vector_bound() {
    // Every 257th f32 from 0 to 2^12·π/2, both signs.
    let top = 6433.98f32.to_bits();
    let mut xs: Vec<f32> = (0..top)
        .step_by(257)
        .flat_map(|b| [f32::from_bits(b), -f32::from_bits(b)])
        .collect();
    // The floats nearest to k·π/2 and their neighbours.
    for k in 1..=4096 {
        let m = (k as f64 * core::f64::consts::FRAC_PI_2) as f32;
        for d in -3i32..=3 {
            let x = f32::from_bits((m.to_bits() as i32 + d) as u32);
            xs.extend([x, -x]);
        }
    }
    xs.resize(xs.len().div_ceil(8) * 8, 0.5);
    let (e, x) = worst_f32(&xs);
    println!("f32 up to 6434: max error {e:.3} ulp at {x:e}");
    assert!(e <= 2.0, "{e} ulp at {x:e}");
}

#[test]
fn f32_large_angles_use_the_integer_reduction_within_2_ulp() {
    let mut rng = Rng::new(5);
    let mut xs: Vec<f32> = (0..100_000)
        .map(|_| {
            // Log-uniform over [6434, 3.4e38].
            let e = 12.65 + rng.uniform() * (127.0 - 12.65);
            let x = 2f64.powf(e) as f32;
            if rng.uniform() < 0.5 {
                -x
            } else {
                x
            }
        })
        .collect();
    xs.extend([6434.0, -6434.0, 1e5, 16_777_216.0, f32::MAX, -f32::MAX]);
    xs.resize(xs.len().div_ceil(8) * 8, 0.5);
    let (e, x) = worst_f32(&xs);
    println!("f32 beyond 6434: max error {e:.3} ulp at {x:e}");
    assert!(e <= 2.0, "{e} ulp at {x:e}");
}

#[test]
fn non_finite_angles_give_nan_and_signs_are_kept() {
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos_f64([x, 1.0]);
        assert!(s[0].is_nan() && c[0].is_nan(), "{x}");
        assert_eq!((s[1], c[1]), libm::sincos(1.0));
    }
    for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let (s, c) = sin_cos_f32([x, 1.0]);
        assert!(s[0].is_nan() && c[0].is_nan(), "{x}");
        assert!((s[1] as f64 - 1f64.sin()).abs() < 1e-7);
    }
    let (s, c) = sin_cos_f64([-0.0, 0.0]);
    assert_eq!((s[0].to_bits(), c[0]), ((-0.0f64).to_bits(), 1.0));
    assert_eq!((s[1].to_bits(), c[1]), (0.0f64.to_bits(), 1.0));
    let (s, c) = sin_cos_f32([-0.0, 0.0]);
    assert_eq!((s[0].to_bits(), c[0]), ((-0.0f32).to_bits(), 1.0));
    assert_eq!((s[1].to_bits(), c[1]), (0.0f32.to_bits(), 1.0));
}

#[test]
fn every_result_lies_in_the_unit_interval() {
    let mut rng = Rng::new(3);
    for _ in 0..20_000 {
        let x = (rng.uniform() - 0.5) * 2e4;
        let (s, c) = sin_cos_f64([x]);
        assert!(s[0].abs() <= 1.0 && c[0].abs() <= 1.0, "{x}");
        let (s, c) = sin_cos_f32([x as f32]);
        assert!(s[0].abs() <= 1.0 && c[0].abs() <= 1.0, "{x}");
    }
}

#[test]
fn the_trait_routes_batches_and_f32_scalars_by_type_and_target() {
    let x = [0.3, -2.0, 7.5];
    let (s, c) = <f64 as Real>::sin_cos_batch(x);
    for i in 0..3 {
        assert_eq!((s[i], c[i]), libm::sincos(x[i]));
    }
    let x32 = [0.3f32, -2.0, 7.5];
    // This test runs on a hosted target: libm per lane (the f32 kernel on bare metal).
    let (s, c) = <f32 as Real>::sin_cos_batch(x32);
    for i in 0..3 {
        assert_eq!((s[i], c[i]), libm::sincosf(x32[i]));
    }
    for i in 0..3 {
        assert_eq!(Real::sin(x32[i]), s[i]);
        assert_eq!(Real::cos(x32[i]), c[i]);
        assert_eq!(Real::sin_cos(x32[i]), (s[i], c[i]));
    }
}

// ------------------------------------------- f64, one angle inline ----

/// `sin_cos_inline_f64` over 8 lanes, for `worst_f64_by`.
fn inline_lanes(x: [f64; 8]) -> ([f64; 8], [f64; 8]) {
    let v = x.map(sin_cos_inline_f64);
    (v.map(|p| p.0), v.map(|p| p.1))
}

#[test]
fn inline_f64_within_2_ulp_up_to_its_bound() {
    let mut rng = Rng::new(13);
    let mut xs = Vec::new();
    for scale in [0.8, 3.2, 10.0, 100.0, INLINE_BOUND_F64] {
        for _ in 0..100_000 {
            xs.push((rng.uniform() - 0.5) * 2.0 * scale);
        }
    }
    for e in -300..0 {
        xs.push(1.37 * 10f64.powi(e));
        xs.push(-0.71 * 10f64.powi(e));
    }
    // Subnormals, the bound itself and its neighbours below.
    xs.extend([5e-324, -5e-324, 2.2e-308, -1.1e-310]);
    for d in 0..4u64 {
        let x = f64::from_bits(INLINE_BOUND_F64.to_bits() - d);
        xs.extend([x, -x]);
    }
    xs.resize(xs.len().div_ceil(8) * 8, 0.25);
    let (e, x) = worst_f64_by(&xs, inline_lanes);
    println!("inline f64 random: max error {e:.3} ulp at {x:e}");
    assert!(e <= 2.0, "{e} ulp at {x:e}");
    // Next to every k·π/2 below the bound (k ≤ 1024).
    let (e, x) = worst_f64_by(&near_multiples_f64(1 << 10, 1), inline_lanes);
    println!("inline f64 near k·π/2: max error {e:.3} ulp at {x:e}");
    assert!(e <= 2.0, "{e} ulp at {x:e}");
}

#[test]
fn inline_f64_is_its_own_routine() {
    // Not libm in disguise: the two round differently somewhere in 1000 angles.
    let differs = (0..1000).any(|k| {
        let x = k as f64 * 0.0137;
        sin_cos_inline_f64(x) != libm::sincos(x)
    });
    assert!(differs);
}

#[test]
fn inline_f64_beyond_its_bound_is_libm_and_nan_for_non_finite() {
    let above = f64::from_bits(INLINE_BOUND_F64.to_bits() + 1);
    for x in [above, -above, 1.7e6, -3.3e7, 1e22, -1e300, f64::MAX] {
        let (s, c) = sin_cos_inline_f64(x);
        let (ls, lc) = libm::sincos(x);
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (ls.to_bits(), lc.to_bits()),
            "{x}"
        );
    }
    for x in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos_inline_f64(x);
        assert!(s.is_nan() && c.is_nan(), "{x}");
    }
    let (s, c) = sin_cos_inline_f64(-0.0);
    assert_eq!((s.to_bits(), c), ((-0.0f64).to_bits(), 1.0));
    let (s, c) = sin_cos_inline_f64(0.0);
    assert_eq!((s.to_bits(), c), (0.0f64.to_bits(), 1.0));
    // sin x = x below 2^-27 (the kernel's first term), the sign of a subnormal kept.
    for x in [5e-324, -5e-324, 1e-20, -3e-9] {
        assert_eq!(sin_cos_inline_f64(x), (x, 1.0), "{x}");
    }
    let mut rng = Rng::new(17);
    for _ in 0..20_000 {
        let x = (rng.uniform() - 0.5) * 2.0 * INLINE_BOUND_F64;
        let (s, c) = sin_cos_inline_f64(x);
        assert!(s.abs() <= 1.0 && c.abs() <= 1.0, "{x}");
    }
}
