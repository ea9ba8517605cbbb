//! The planar pose error's angle (`Posture::error_to` of `Pose2`): on the
//! circle in (−π, π], against `atan2(sin e, cos e)` (what it computed before
//! the trigonometry-free wrap), for f64 and f32.

use mechgen_runtime::{Pose2, Posture, Real};

fn phi_error<T: Real>(actual: T, desired: T) -> T {
    let p = Pose2 {
        x: T::ZERO,
        y: T::ZERO,
        phi: actual,
    };
    let d = Pose2 {
        x: T::ZERO,
        y: T::ZERO,
        phi: desired,
    };
    p.error_to(&d)[2]
}

#[test]
fn wrapped_angles_match_atan2_f64() {
    let pi = std::f64::consts::PI;
    let mut worst = 0.0f64;
    for i in -4000..=4000 {
        let e = i as f64 * 0.0137 + 1e-3 * (i as f64).sin();
        let w = phi_error(0.0, e);
        let reference = e.sin().atan2(e.cos());
        assert!(w > -pi && w <= pi, "{e}: {w}");
        // The same point of the circle (a result near ±π may sit on either side).
        let d = (w - reference).abs().min(2.0 * pi - (w - reference).abs());
        worst = worst.max(d / e.abs().max(1.0));
    }
    assert!(worst <= 1e-15, "worst relative {worst:e}");
    // Exact where no turn is taken off, and the ends of the interval.
    assert_eq!(phi_error(0.0, 0.25), 0.25);
    assert_eq!(phi_error(0.5, 0.25), -0.25);
    assert_eq!(phi_error(0.0, pi), pi);
    assert_eq!(phi_error(0.0, -pi), pi);
    assert!((phi_error(0.0, 3.0 * pi) - pi).abs() < 1e-14);
    // Huge and non-finite: the atan2 path.
    let big: f64 = 1e300;
    let libm_wrap = Real::atan2(Real::sin(big), Real::cos(big));
    assert_eq!(phi_error(0.0, big), libm_wrap);
    assert!(phi_error(0.0, f64::NAN).is_nan());
    assert!(phi_error(0.0, f64::INFINITY).is_nan());
}

#[test]
fn wrapped_angles_match_atan2_f32() {
    let pi = std::f32::consts::PI;
    for i in -2000..=2000 {
        let e = i as f32 * 0.0173;
        let w = phi_error(0.0f32, e);
        let r = (e as f64).sin().atan2((e as f64).cos());
        assert!(w > -pi && w <= pi, "{e}: {w}");
        let d = (w as f64 - r).abs();
        let d = d.min(2.0 * std::f64::consts::PI - d);
        assert!(
            d <= 4.0 * f32::EPSILON as f64 * e.abs().max(1.0) as f64,
            "{e}: {w} vs {r}"
        );
    }
    assert!(phi_error(0.0f32, f32::NAN).is_nan());
}
