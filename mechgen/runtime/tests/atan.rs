//! The branch-free `atan2_upper` against libm's `atan2`: within 2 ulp in
//! f64 (libm itself is within 1 ulp of the true angle) and within 2 ulp of
//! the true angle in f32 (libm's f64 `atan2` as the reference), on the
//! unit circle, at the ends of its ranges (`a/b` = 7/16, 11/16, 1), over
//! magnitudes from subnormal to huge, and at zeros and NaN.

#![allow(clippy::needless_range_loop)] // (in the shared helpers)

mod common;

use common::Rng;
use mechgen_runtime::atan::atan2_upper;

/// |y − reference| in ulp of the reference (`bits` significand bits).
fn ulp_error(y: f64, reference: f64, bits: i32) -> f64 {
    if reference == 0.0 {
        return if y == 0.0 { 0.0 } else { f64::INFINITY };
    }
    let exponent = reference.abs().log2().floor() as i32;
    let min_exponent = if bits == 24 { -126 } else { -1022 };
    let ulp = 2f64.powi(exponent.max(min_exponent) - (bits - 1));
    (y - reference).abs() / ulp
}

/// Points of the upper half plane: the unit circle, the range ends and
/// their neighbours, and random magnitudes over many decades.
fn points() -> Vec<(f64, f64)> {
    let mut rng = Rng::new(0x0a7a_2024);
    let mut pts = Vec::new();
    for k in 0..=200_000 {
        let theta = std::f64::consts::PI * k as f64 / 200_000.0;
        pts.push((theta.sin().abs(), theta.cos()));
    }
    for ratio in [7.0f64 / 16.0, 11.0 / 16.0, 1.0] {
        for k in -50i64..=50 {
            let t = f64::from_bits(ratio.to_bits().wrapping_add_signed(k));
            for b in [1.0, 3.7e-3, 2.9e5] {
                for sign in [1.0, -1.0] {
                    pts.push((t * b, sign * b));
                    pts.push((b, sign * t * b));
                }
            }
        }
    }
    for _ in 0..200_000 {
        let mag = |rng: &mut Rng| 10f64.powf(rng.range(-300.0, 300.0));
        let y = mag(&mut rng);
        let x = mag(&mut rng) * if rng.range(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
        pts.push((y, x));
    }
    pts
}

/// The largest ulp error over [`points`] of `error(y, x)` (`None`: skipped),
/// printed with its point.
fn worst(label: &str, error: impl Fn(f64, f64) -> Option<f64>) -> f64 {
    let mut worst = (0.0, 0.0, 0.0);
    for (y, x) in points() {
        if let Some(e) = error(y, x).filter(|&e| e > worst.0) {
            worst = (e, y, x);
        }
    }
    println!(
        "{label} worst {:.3} ulp at ({:e}, {:e})",
        worst.0, worst.1, worst.2
    );
    worst.0
}

#[test]
fn f64_within_2_ulp_of_libm() {
    let e = worst("f64", |y, x| {
        Some(ulp_error(atan2_upper(y, x), libm::atan2(y, x), 53))
    });
    assert!(e <= 2.0, "{e}");
}

#[test]
fn f32_within_2_ulp_of_the_true_angle() {
    let e = worst("f32", |y, x| {
        let (y, x) = (y as f32, x as f32);
        // Underflowed to (0, ±0): the origin, below (no signed zeros here).
        if !y.is_finite() || !x.is_finite() || (y == 0.0 && x == 0.0) {
            return None;
        }
        let reference = libm::atan2(y as f64, x as f64);
        Some(ulp_error(atan2_upper(y, x) as f64, reference, 24))
    });
    assert!(e <= 2.0, "{e}");
}

#[test]
fn zeros_axes_and_nan() {
    let pi = std::f64::consts::PI;
    assert_eq!(atan2_upper(0.0, 0.0), 0.0);
    assert_eq!(atan2_upper(0.0, -0.0), 0.0); // libm: π (the sign of zero)
    assert_eq!(atan2_upper(0.0, 1.0), 0.0);
    assert_eq!(atan2_upper(0.0, -1.0), pi);
    assert_eq!(atan2_upper(1.0, 0.0), pi / 2.0);
    assert_eq!(atan2_upper(2.0, 2.0), pi / 4.0);
    assert_eq!(atan2_upper(1.0, f64::INFINITY), 0.0);
    assert_eq!(atan2_upper(1.0, f64::NEG_INFINITY), pi);
    assert_eq!(atan2_upper(f64::INFINITY, 1.0), pi / 2.0);
    for (y, x) in [(f64::NAN, 1.0), (1.0, f64::NAN), (f64::NAN, f64::NAN)] {
        assert!(atan2_upper(y, x).is_nan(), "({y}, {x})");
        assert!(atan2_upper(y as f32, x as f32).is_nan(), "f32 ({y}, {x})");
    }
    assert!(atan2_upper(f64::INFINITY, f64::INFINITY).is_nan());
}
