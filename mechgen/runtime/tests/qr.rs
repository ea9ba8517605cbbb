#![allow(clippy::needless_range_loop)]

mod common;

use common::{assert_mat_close, RandomMatrices, Rng};
use mechgen_runtime::{
    identity, left_null_space, lstsq, lstsq_with_null, lu_solve, mat_mul, mat_sub, transpose,
    Matrix,
};

/// The normal-equation solution (AᵀA)⁻¹AᵀB, an independent reference.
fn normal_equations<const R: usize, const P: usize, const M: usize>(
    a: &Matrix<f64, R, P>,
    b: &Matrix<f64, R, M>,
) -> Matrix<f64, P, M> {
    let at = transpose(a);
    lu_solve(&mat_mul(&at, a), &mat_mul(&at, b)).unwrap()
}

#[test]
fn overdetermined_consistent() {
    let mut rng = Rng::new(11);
    for _ in 0..100 {
        let a: Matrix<f64, 5, 3> = rng.matrix();
        let x_true: Matrix<f64, 3, 2> = rng.matrix();
        let b = mat_mul(&a, &x_true);
        let (x, c) = lstsq_with_null::<f64, 5, 3, 2, 2>(&a, &b).unwrap();
        assert_mat_close(&x, &x_true, 1e-11);
        assert_mat_close(&c, &[[0.0; 2]; 2], 1e-13);
        assert_mat_close(&lstsq(&a, &b).unwrap(), &x, 0.0);
    }
}

#[test]
fn overdetermined_inconsistent_matches_normal_equations() {
    let mut rng = Rng::new(12);
    for _ in 0..100 {
        let a: Matrix<f64, 6, 3> = rng.matrix();
        let b: Matrix<f64, 6, 2> = rng.matrix();
        let (x, c) = lstsq_with_null::<f64, 6, 3, 2, 3>(&a, &b).unwrap();
        assert_mat_close(&x, &normal_equations(&a, &b), 1e-9);
        // ‖Q₂ᵀb‖ is the least-squares residual, column by column.
        let r = mat_sub(&mat_mul(&a, &x), &b);
        for j in 0..2 {
            let rn: f64 = (0..6).map(|i| r[i][j] * r[i][j]).sum::<f64>().sqrt();
            let cn: f64 = (0..3).map(|i| c[i][j] * c[i][j]).sum::<f64>().sqrt();
            assert!((rn - cn).abs() < 1e-12, "{rn} vs {cn}");
            assert!(rn > 1e-3, "random right side should be inconsistent");
        }
        // The residual is orthogonal to the range of A.
        assert_mat_close(&mat_mul(&transpose(&a), &r), &[[0.0; 2]; 3], 1e-12);
    }
}

#[test]
fn null_space_basis_is_orthonormal_and_annihilates_a() {
    let mut rng = Rng::new(13);
    for _ in 0..50 {
        let a: Matrix<f64, 5, 3> = rng.matrix();
        let q2t = left_null_space::<f64, 5, 3, 2>(&a).unwrap();
        assert_mat_close(&mat_mul(&q2t, &a), &[[0.0; 3]; 2], 1e-14);
        assert_mat_close(
            &mat_mul(&q2t, &transpose(&q2t)),
            &identity::<f64, 2>(),
            1e-14,
        );

        // C = Q₂ᵀB is the projection (I − A A⁺) B expressed in the basis Q₂.
        let b: Matrix<f64, 5, 4> = rng.matrix();
        let (x, c) = lstsq_with_null::<f64, 5, 3, 4, 2>(&a, &b).unwrap();
        let projected = mat_sub(&b, &mat_mul(&a, &x));
        assert_mat_close(&mat_mul(&transpose(&q2t), &c), &projected, 1e-13);
    }
}

#[test]
fn square_matches_lu() {
    let mut rng = Rng::new(14);
    for _ in 0..50 {
        let a: Matrix<f64, 4, 4> = rng.well_conditioned();
        let b: Matrix<f64, 4, 2> = rng.matrix();
        let (x, c) = lstsq_with_null::<f64, 4, 4, 2, 0>(&a, &b).unwrap();
        assert_mat_close(&x, &lu_solve(&a, &b).unwrap(), 1e-13);
        assert_eq!(c.len(), 0);
    }
}

#[test]
fn no_columns_gives_identity_null_space() {
    let a: Matrix<f64, 3, 0> = [[], [], []];
    let b = [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]];
    let (x, c) = lstsq_with_null::<f64, 3, 0, 2, 3>(&a, &b).unwrap();
    assert_eq!(x.len(), 0);
    assert_eq!(c, b);
    assert_eq!(
        left_null_space::<f64, 3, 0, 3>(&a).unwrap(),
        identity::<f64, 3>()
    );
    // Fully empty.
    let e: Matrix<f64, 0, 0> = [];
    assert!(lstsq_with_null::<f64, 0, 0, 0, 0>(&e, &e).is_ok());
}

#[test]
fn rank_deficiency_is_an_error() {
    // Second column = 2 × first.
    let a = [[1.0, 2.0], [3.0, 6.0], [-1.0, -2.0], [0.5, 1.0]];
    let e = lstsq_with_null::<f64, 4, 2, 1, 2>(&a, &[[1.0]; 4]).unwrap_err();
    assert_eq!(e.pivot, 1);
    assert!(!e.is_non_finite());
    // Random dependent columns (not exactly representable).
    let mut rng = Rng::new(15);
    for _ in 0..100 {
        let mut a: Matrix<f64, 5, 3> = rng.matrix();
        let (s, t) = (rng.uniform(), rng.uniform());
        for row in a.iter_mut() {
            row[2] = s * row[0] + t * row[1];
        }
        assert!(lstsq(&a, &[[1.0]; 5]).is_err(), "{a:?}");
    }
    // Zero column, zero matrix.
    assert!(lstsq(&[[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]], &[[1.0]; 3]).is_err());
    let e = lstsq(&[[0.0; 2]; 3], &[[1.0]; 3]).unwrap_err();
    assert_eq!((e.pivot, e.magnitude), (0, 0.0));
}

#[test]
fn non_finite_is_an_error() {
    let mut a = [[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
    a[2][1] = f64::NAN;
    assert!(lstsq(&a, &[[1.0]; 3]).unwrap_err().is_non_finite());
    let a = [[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
    assert!(lstsq(&a, &[[1.0], [f64::INFINITY], [0.0]])
        .unwrap_err()
        .is_non_finite());
}

#[test]
fn scale_invariant() {
    let mut rng = Rng::new(16);
    let a: Matrix<f64, 4, 2> = rng.matrix();
    let b: Matrix<f64, 4, 1> = rng.matrix();
    let x = lstsq(&a, &b).unwrap();
    for s in [1e-250, 1e-150, 1e150, 1e250] {
        let a_s = a.map(|r| r.map(|v| v * s));
        let x_s = lstsq(&a_s, &b).unwrap();
        let x_back = x_s.map(|r| r.map(|v| v * s));
        assert_mat_close(&x_back, &x, 1e-13);
    }
}

#[test]
fn f32_instantiation() {
    let a: Matrix<f32, 3, 2> = [[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
    let b: Matrix<f32, 3, 1> = [[1.0], [2.0], [3.0]];
    let (x, c) = lstsq_with_null::<f32, 3, 2, 1, 1>(&a, &b).unwrap();
    assert!(
        (x[0][0] - 1.0).abs() < 1e-6 && (x[1][0] - 2.0).abs() < 1e-6,
        "{x:?}"
    );
    assert!(c[0][0].abs() < 1e-6);
}
