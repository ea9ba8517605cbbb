//! `atan_ratio(z) = atan(√z)/√z` on `[0, 1]` against an independent
//! reference: the alternating series `Σ (−z)ᵏ/(2k+1)` summed from its
//! smallest term for `z ≤ 1/16`, libm's `atan` and `sqrt` above (each within
//! an ulp); relative error within 3 ε in f64 (the fit's bound is 1.83 ε,
//! the reference's own error is in the 3) and 2 ε of f32 (against the f64
//! reference; the fit's bound is 1.40 ε), at both ends, on a dense grid and
//! at random points; NaN in, NaN out.

#![allow(clippy::needless_range_loop)] // (in the shared helpers)

mod common;

use common::Rng;
use mechgen_runtime::atan::atan_ratio;

/// `atan(√z)/√z` in f64, independently of the polynomial.
fn reference(z: f64) -> f64 {
    if z <= 1.0 / 16.0 {
        // (1/16)^k/(2k+1) < 1e-18 from k = 15 on.
        (0..16)
            .rev()
            .fold(0.0, |acc, k| 1.0 / (2 * k + 1) as f64 - z * acc)
    } else {
        let t = z.sqrt();
        libm::atan(t) / t
    }
}

/// Points of `[0, 1]`: the ends, tiny values, a grid and random points.
fn points() -> Vec<f64> {
    let mut rng = Rng::new(0x0a7a_2026);
    let mut pts = vec![0.0, f64::MIN_POSITIVE, 1e-300, 1e-17, 1e-9, 1.0 / 16.0, 1.0];
    pts.extend((0..=100_000).map(|k| k as f64 / 100_000.0));
    pts.extend((0..100_000).map(|_| rng.range(0.0, 1.0)));
    pts.extend((0..1_000).map(|_| 10f64.powf(rng.range(-30.0, 0.0))));
    pts
}

/// The largest relative error over [`points`] (rounded to the type by
/// `input`) of `f` against the reference, in units of `eps`.
fn worst(label: &str, eps: f64, input: impl Fn(f64) -> f64, f: impl Fn(f64) -> f64) -> f64 {
    let mut worst = (0.0, 0.0);
    for z in points().into_iter().map(input) {
        let want = reference(z);
        let e = (f(z) - want).abs() / want / eps;
        if e > worst.0 || e.is_nan() {
            worst = (e, z);
        }
    }
    println!("{label}: worst {:.3} ε at z = {:e}", worst.0, worst.1);
    worst.0
}

#[test]
fn f64_within_three_epsilon() {
    assert!(worst("f64", f64::EPSILON, |z| z, atan_ratio::<f64>) <= 3.0);
}

#[test]
fn f32_within_two_epsilon() {
    let e = worst(
        "f32",
        f32::EPSILON as f64,
        |z| z as f32 as f64,
        |z| atan_ratio(z as f32) as f64,
    );
    assert!(e <= 2.0);
}

#[test]
fn ends_and_nan() {
    assert_eq!(atan_ratio(0.0f64), 1.0);
    assert_eq!(atan_ratio(0.0f32), 1.0);
    let quarter = std::f64::consts::FRAC_PI_4;
    assert!((atan_ratio(1.0f64) - quarter).abs() <= 2.0 * f64::EPSILON * quarter);
    assert!(atan_ratio(f64::NAN).is_nan());
    assert!(atan_ratio(f32::NAN).is_nan());
}
