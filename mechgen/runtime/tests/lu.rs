#![allow(clippy::needless_range_loop)]

mod common;

use common::{assert_mat_close, RandomMatrices, Rng};
use mechgen_runtime::{determinant, lu_solve, mat_mul, Matrix, Singular};

#[test]
fn known_solution_3x3() {
    let a = [[2.0, 1.0, 1.0], [1.0, 3.0, 2.0], [1.0, 0.0, 0.0]];
    // x = [1, 2, 3] and [-1, 0.5, 4]
    let b = [[7.0, 2.5], [13.0, 8.5], [1.0, -1.0]];
    let x = lu_solve(&a, &b).unwrap();
    assert_mat_close(&x, &[[1.0, -1.0], [2.0, 0.5], [3.0, 4.0]], 1e-14);
}

#[test]
fn needs_pivoting() {
    // A zero leading entry: elimination without row exchange would divide by 0.
    let a = [[0.0, 1.0], [1.0, 0.0]];
    let x = lu_solve(&a, &[[2.0], [3.0]]).unwrap();
    assert_eq!(x, [[3.0], [2.0]]);
    // A tiny leading entry: without pivoting the answer loses all digits.
    let a = [[1e-20, 1.0], [1.0, 1.0]];
    let x = lu_solve(&a, &[[1.0], [2.0]]).unwrap();
    assert_mat_close(&x, &[[1.0], [1.0]], 1e-15);
}

fn random_systems<const N: usize, const M: usize>(rng: &mut Rng, trials: usize) {
    for _ in 0..trials {
        let a: Matrix<f64, N, N> = rng.well_conditioned();
        let b: Matrix<f64, N, M> = rng.matrix();
        let x = lu_solve(&a, &b).unwrap();
        assert_mat_close(&mat_mul(&a, &x), &b, 1e-12);
    }
}

#[test]
fn random_well_conditioned_systems() {
    let mut rng = Rng::new(0x5eed_1234);
    random_systems::<1, 1>(&mut rng, 50);
    random_systems::<2, 3>(&mut rng, 50);
    random_systems::<3, 1>(&mut rng, 50);
    random_systems::<6, 3>(&mut rng, 100);
    random_systems::<10, 4>(&mut rng, 50);
    random_systems::<30, 6>(&mut rng, 10);
}

#[test]
fn random_general_systems_need_pivoting() {
    // Plain random matrices (no diagonal boost), checked by the relative residual.
    let mut rng = Rng::new(99);
    for _ in 0..200 {
        let a: Matrix<f64, 5, 5> = rng.matrix();
        let b: Matrix<f64, 5, 2> = rng.matrix();
        if let Ok(x) = lu_solve(&a, &b) {
            let ax = mat_mul(&a, &x);
            let xmax = x.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
            assert_mat_close(&ax, &b, 1e-12 * xmax);
        }
    }
}

#[test]
fn scale_invariant() {
    let mut rng = Rng::new(7);
    let a: Matrix<f64, 4, 4> = rng.well_conditioned();
    let b: Matrix<f64, 4, 1> = rng.matrix();
    let x = lu_solve(&a, &b).unwrap();
    for s in [1e-200, 1e-100, 1e100, 1e200] {
        let a_s = a.map(|r| r.map(|v| v * s));
        let b_s = b.map(|r| r.map(|v| v * s));
        let x_s = lu_solve(&a_s, &b_s).unwrap();
        assert_mat_close(&x_s, &x, 1e-13);
    }
}

#[test]
fn singular_inputs_are_errors() {
    let e = lu_solve(&[[1.0, 2.0], [2.0, 4.0]], &[[1.0], [1.0]]).unwrap_err();
    assert_eq!(e.pivot, 1);
    assert!(e.magnitude <= 1e-15 && !e.is_non_finite());

    let e = lu_solve(&[[0.0; 3]; 3], &[[1.0]; 3]).unwrap_err();
    assert_eq!(
        e,
        Singular {
            pivot: 0,
            magnitude: 0.0
        }
    );

    // Rank 2 of 3, exactly representable.
    let a = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [5.0, 7.0, 9.0]];
    let e = lu_solve(&a, &[[1.0], [2.0], [3.0]]).unwrap_err();
    assert_eq!(e.pivot, 2);

    // A pivot just above the tolerance N·ε·max|a| is accepted, just below rejected.
    let tol = 2.0 * f64::EPSILON;
    assert!(lu_solve(&[[1.0, 0.0], [0.0, tol * 1.5]], &[[1.0], [1.0]]).is_ok());
    assert!(lu_solve(&[[1.0, 0.0], [0.0, tol * 0.9]], &[[1.0], [1.0]]).is_err());
}

#[test]
fn non_finite_inputs_are_errors_not_nan() {
    let good = [[2.0, 1.0], [1.0, 3.0]];
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut a = good;
        a[1][0] = bad;
        let e = lu_solve(&a, &[[1.0], [1.0]]).unwrap_err();
        assert!(e.is_non_finite());
        let e = lu_solve(&good, &[[1.0], [bad]]).unwrap_err();
        assert!(e.is_non_finite());
    }
    // All-NaN matrix.
    assert!(lu_solve(&[[f64::NAN; 4]; 4], &[[1.0]; 4]).is_err());
}

#[test]
fn overflowing_result_is_an_error() {
    let e = lu_solve(&[[1e-300]], &[[1e300]]).unwrap_err();
    assert!(e.is_non_finite());
}

#[test]
fn empty_system() {
    let a: Matrix<f64, 0, 0> = [];
    let b: Matrix<f64, 0, 3> = [];
    assert_eq!(lu_solve(&a, &b), Ok([]));
    assert_eq!(determinant(&a), 1.0);
    // N = 0 with M = 0 too.
    let b0: Matrix<f64, 0, 0> = [];
    assert_eq!(lu_solve(&a, &b0), Ok([]));
    // N > 0, M = 0: the (empty) solution still needs a regular matrix.
    let b1: Matrix<f64, 2, 0> = [[], []];
    assert!(lu_solve(&[[1.0, 0.0], [0.0, 1.0]], &b1).is_ok());
    assert!(lu_solve(&[[1.0, 1.0], [1.0, 1.0]], &b1).is_err());
}

#[test]
fn f32_instantiation() {
    let a: Matrix<f32, 3, 3> = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.25], [0.5, 0.25, 2.0]];
    let b: Matrix<f32, 3, 1> = [[1.0], [2.0], [3.0]];
    let x = lu_solve(&a, &b).unwrap();
    let ax = mat_mul(&a, &x);
    for i in 0..3 {
        assert!((ax[i][0] - b[i][0]).abs() < 1e-5, "{ax:?}");
    }
    assert!(lu_solve(&[[1.0f32, 2.0], [2.0, 4.0]], &[[1.0], [1.0]]).is_err());
    assert!(lu_solve(&[[f32::NAN, 0.0], [0.0, 1.0]], &[[1.0], [1.0]]).is_err());
}

#[test]
fn determinant_known_values() {
    assert_eq!(determinant(&[[0.0, 1.0], [1.0, 0.0]]), -1.0);
    let a: Matrix<f64, 3, 3> = [[2.0, 1.0, 1.0], [1.0, 3.0, 2.0], [1.0, 0.0, 0.0]];
    assert!((determinant(&a) - (-1.0)).abs() < 1e-14);
    assert_eq!(determinant(&[[1.0, 2.0], [2.0, 4.0]]), 0.0);
    assert!(determinant(&[[f64::NAN, 1.0], [1.0, 1.0]]).is_nan());
}
