#![allow(clippy::needless_range_loop)]

use mechgen_runtime::{
    column, dot, identity, mat_add, mat_mul, mat_scale, mat_sub, mat_sub_mul, mat_vec, max_abs,
    norm, transpose, vec_max_abs, zeros, Matrix, Real,
};

#[test]
fn products_and_transpose() {
    let a = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
    let b = [[1.0, 0.0], [0.0, 1.0], [2.0, -1.0]];
    assert_eq!(mat_mul(&a, &b), [[7.0, -1.0], [16.0, -1.0]]);
    assert_eq!(transpose(&a), [[1.0, 4.0], [2.0, 5.0], [3.0, 6.0]]);
    assert_eq!(mat_vec(&a, &[1.0, 1.0, 1.0]), [6.0, 15.0]);
    assert_eq!(mat_mul(&identity::<f64, 2>(), &a), a);
    // a − b·c
    let c = [[1.0, 1.0, 1.0], [0.0, 1.0, 2.0]];
    let bb = [[1.0, 2.0], [3.0, 4.0]];
    assert_eq!(
        mat_sub_mul(&a, &bb, &c),
        [[0.0, -1.0, -2.0], [1.0, -2.0, -5.0]]
    );
    assert_eq!(mat_add(&a, &a), mat_scale(2.0, &a));
    assert_eq!(mat_sub(&a, &a), zeros::<f64, 2, 3>());
    assert_eq!(dot(&[1.0, 2.0], &[3.0, 4.0]), 11.0);
    assert_eq!(column(&[1.0, 2.0]), [[1.0], [2.0]]);
    let e: Matrix<f64, 0, 3> = [];
    assert_eq!(mat_mul(&e, &b), [] as Matrix<f64, 0, 2>);
    assert_eq!(max_abs(&e), 0.0);
}

#[test]
fn norms_and_max_abs() {
    assert_eq!(norm(&[3.0, 4.0]), 5.0);
    assert_eq!(norm::<f64, 0>(&[]), 0.0);
    assert!((norm(&[3e200, 4e200]) / 5e200 - 1.0).abs() < 1e-15);
    assert!((norm(&[3e-200, 4e-200]) / 5e-200 - 1.0).abs() < 1e-15);
    assert!(norm(&[1.0, f64::NAN]).is_nan());
    assert!(norm(&[f64::NAN, f64::INFINITY]).is_nan());
    assert_eq!(norm(&[1.0, f64::NEG_INFINITY]), f64::INFINITY);
    assert_eq!(max_abs(&[[1.0, -5.0], [2.0, 3.0]]), 5.0);
    // NaN anywhere, before or after a larger value, is reported.
    assert!(max_abs(&[[f64::NAN, 5.0], [2.0, 3.0]]).is_nan());
    assert!(max_abs(&[[1.0, 5.0], [f64::INFINITY, f64::NAN]]).is_nan());
    assert!(vec_max_abs(&[9.0, f64::NAN, 1.0]).is_nan());
    assert_eq!(vec_max_abs(&[9.0, f64::NEG_INFINITY, 1.0]), f64::INFINITY);
}

fn generic_pose<T: Real>(q: &[T; 2]) -> [T; 2] {
    let (s, c) = q[0].sin_cos();
    [c * T::from_f64(1.5) + q[1], s.atan2(c)]
}

#[test]
fn real_for_f32_and_f64() {
    fn check<T: Real>(eps: f64) {
        let close = |a: T, b: f64| (a.to_f64() - b).abs() <= eps * (1.0 + b.abs());
        let x = T::from_f64(0.3);
        assert!(close(x.sin(), 0.3f64.sin()));
        assert!(close(x.cos(), 0.3f64.cos()));
        let (s, c) = x.sin_cos();
        assert!(close(s, 0.3f64.sin()) && close(c, 0.3f64.cos()));
        assert!(close(x.tan(), 0.3f64.tan()));
        assert!(close(T::TWO.sqrt(), 2f64.sqrt()));
        assert!(close(T::ONE.atan2(-T::ONE), 0.75 * std::f64::consts::PI));
        assert!(close(x.asin(), 0.3f64.asin()));
        assert!(close(x.acos(), 0.3f64.acos()));
        assert!(close((-x).abs(), 0.3));
        assert!(close(T::from_f64(3.0).hypot(T::from_f64(4.0)), 5.0));
        assert!(close(T::ONE.copysign(-T::ZERO), -1.0));
        assert!(close(T::PI, std::f64::consts::PI));
        assert!(close(x.max(T::ONE), 1.0) && close(x.min(T::ONE), 0.3));
        assert!(close(T::NAN.max(T::ONE), 1.0));
        assert!(T::NAN.is_nan() && !T::NAN.is_finite() && !T::INFINITY.is_finite());
        assert!(T::ONE.is_finite() && (T::ONE + T::EPSILON) > T::ONE);
        assert!(T::from_f64(2.0).acos().is_nan());
        let p = generic_pose(&[T::from_f64(0.5), T::ONE]);
        assert!(close(p[0], 1.5 * 0.5f64.cos() + 1.0) && close(p[1], 0.5));
    }
    check::<f64>(1e-15);
    check::<f32>(1e-6);
    assert_eq!(f64::DEFAULT_TOLERANCE, 1e-12);
    assert_eq!(f32::DEFAULT_TOLERANCE, 1e-5);
    assert_eq!(<f32 as Real>::EPSILON, f32::EPSILON);
}
