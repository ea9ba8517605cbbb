#![allow(clippy::needless_range_loop)]

mod common;

use common::{assert_mat_close, diag, RandomMatrices, Rng};
use mechgen_runtime::{
    condition, determinant, identity, manipulability, mat_mul, singular_values, svd, transpose,
    Matrix, Svd,
};

/// Eigenvalues of a symmetric matrix by the classic two-sided Jacobi method: an
/// independent reference for σ² = eig(AᵀA).
fn sym_eigenvalues<const N: usize>(a: &Matrix<f64, N, N>) -> [f64; N] {
    let mut a = *a;
    for _ in 0..100 {
        let mut off = 0.0;
        for p in 0..N {
            for q in (p + 1)..N {
                off += a[p][q] * a[p][q];
            }
        }
        if off < 1e-30 {
            break;
        }
        for p in 0..N {
            for q in (p + 1)..N {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..N {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..N {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut e = [0.0; N];
    for i in 0..N {
        e[i] = a[i][i];
    }
    e.sort_by(|x, y| y.partial_cmp(x).unwrap());
    e
}

fn reconstruct<const R: usize, const C: usize, const K: usize>(
    s: &Svd<f64, R, C, K>,
) -> Matrix<f64, R, C> {
    let sigma: Matrix<f64, R, C> = diag(&s.sigma);
    mat_mul(&mat_mul(&s.u, &sigma), &transpose(&s.v))
}

#[track_caller]
fn check_svd<const R: usize, const C: usize, const K: usize>(a: &Matrix<f64, R, C>, tol: f64) {
    let s: Svd<f64, R, C, K> = svd(a).unwrap();
    let scale = a
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-300);
    assert_mat_close(&reconstruct(&s), a, tol * scale);
    assert_mat_close(&mat_mul(&transpose(&s.u), &s.u), &identity::<f64, R>(), tol);
    assert_mat_close(&mat_mul(&transpose(&s.v), &s.v), &identity::<f64, C>(), tol);
    for w in s.sigma.windows(2) {
        assert!(w[0] >= w[1], "not descending: {:?}", s.sigma);
    }
    assert!(s.sigma.iter().all(|&x| x >= 0.0));
    let sv: [f64; K] = singular_values(a);
    for k in 0..K {
        assert!(
            (sv[k] - s.sigma[k]).abs() <= tol * scale,
            "{sv:?} vs {:?}",
            s.sigma
        );
    }
}

#[test]
fn diagonal_matrices() {
    let sv: [f64; 3] = singular_values(&[[3.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 2.0]]);
    assert_eq!(sv, [3.0, 2.0, 1.0]);
    let sv: [f64; 2] = singular_values(&[[0.0, 0.0, 0.5], [4.0, 0.0, 0.0]]);
    assert_eq!(sv, [4.0, 0.5]);
    let sv: [f64; 2] = singular_values(&[[0.0, 0.0], [0.0, -7.0], [0.0, 0.0]]);
    assert_eq!(sv, [7.0, 0.0]);
}

#[test]
fn rotated_diagonal_matrices() {
    let mut rng = Rng::new(21);
    for _ in 0..50 {
        let u: Matrix<f64, 4, 4> = rng.orthogonal();
        let v: Matrix<f64, 3, 3> = rng.orthogonal();
        let sigma = [5.0, 2.0, 1e-3];
        let a = mat_mul(&mat_mul(&u, &diag::<4, 3, 3>(&sigma)), &transpose(&v));
        let sv: [f64; 3] = singular_values(&a);
        for k in 0..3 {
            assert!((sv[k] - sigma[k]).abs() < 1e-13, "{sv:?}");
        }
        // Wide: the transpose has the same singular values.
        let sv_t: [f64; 3] = singular_values(&transpose(&a));
        for k in 0..3 {
            assert!((sv_t[k] - sigma[k]).abs() < 1e-13, "{sv_t:?}");
        }
    }
}

#[test]
fn against_eigenvalues_of_ata() {
    let mut rng = Rng::new(22);
    for _ in 0..100 {
        let a: Matrix<f64, 5, 3> = rng.matrix();
        let sv: [f64; 3] = singular_values(&a);
        let eig = sym_eigenvalues(&mat_mul(&transpose(&a), &a));
        for k in 0..3 {
            assert!((sv[k] * sv[k] - eig[k]).abs() < 1e-12, "{sv:?} {eig:?}");
        }
        // And of AAᵀ for the wide transpose (two extra zero eigenvalues).
        let at = transpose(&a);
        let sv_w: [f64; 3] = singular_values(&at);
        let eig_w = sym_eigenvalues(&mat_mul(&a, &at));
        for k in 0..3 {
            assert!((sv_w[k] * sv_w[k] - eig_w[k]).abs() < 1e-12);
        }
        assert!(eig_w[3].abs() < 1e-12 && eig_w[4].abs() < 1e-12);
    }
}

#[test]
fn reconstruction_and_orthogonality() {
    let mut rng = Rng::new(23);
    for _ in 0..50 {
        check_svd::<5, 3, 3>(&rng.matrix(), 1e-13);
        check_svd::<3, 5, 3>(&rng.matrix(), 1e-13);
        check_svd::<4, 4, 4>(&rng.matrix(), 1e-13);
        check_svd::<6, 6, 6>(&rng.matrix(), 1e-13);
        check_svd::<1, 4, 1>(&rng.matrix(), 1e-13);
        check_svd::<4, 1, 1>(&rng.matrix(), 1e-13);
        check_svd::<3, 6, 3>(&rng.matrix(), 1e-13);
    }
    check_svd::<3, 3, 3>(&[[0.0; 3]; 3], 0.0);
    check_svd::<2, 3, 2>(&[[0.0; 3]; 2], 0.0);
    let e: Matrix<f64, 0, 0> = [];
    let s: Svd<f64, 0, 0, 0> = svd(&e).unwrap();
    assert_eq!(s.sigma.len(), 0);
    let z: Matrix<f64, 3, 0> = [[], [], []];
    let s: Svd<f64, 3, 0, 0> = svd(&z).unwrap();
    assert_eq!(s.u, identity::<f64, 3>());
}

#[test]
fn rank_deficient_range_and_null_space() {
    let mut rng = Rng::new(24);
    for _ in 0..50 {
        // Rank 1: an outer product, 4×3.
        let x: Matrix<f64, 4, 1> = rng.matrix();
        let y: Matrix<f64, 1, 3> = rng.matrix();
        let a = mat_mul(&x, &y);
        check_svd::<4, 3, 3>(&a, 1e-13);
        let s: Svd<f64, 4, 3, 3> = svd(&a).unwrap();
        assert_eq!(s.rank(), 1, "{:?}", s.sigma);
        // Null space: A v_j = 0 for the last C − rank columns of V (eq. 62).
        let av = mat_mul(&a, &s.v);
        for j in 1..3 {
            for i in 0..4 {
                assert!(av[i][j].abs() < 1e-13);
            }
        }
        // Range: A = u₀ σ₀ v₀ᵀ.
        for i in 0..4 {
            for j in 0..3 {
                assert!((s.u[i][0] * s.sigma[0] * s.v[j][0] - a[i][j]).abs() < 1e-13);
            }
        }
        assert!(condition::<f64, 4, 3, 3>(&a).is_none_or(|c| c > 1e12));
    }
}

#[test]
fn scaled_inputs() {
    let a = [[3.0, 1.0], [1.0, 3.0], [0.0, 1.0]];
    let sv: [f64; 2] = singular_values(&a);
    for s in [1e-300, 1e-150, 1e150, 1e300] {
        let a_s = a.map(|r| r.map(|v| v * s));
        let sv_s: [f64; 2] = singular_values(&a_s);
        for k in 0..2 {
            assert!((sv_s[k] / s - sv[k]).abs() < 1e-13 * sv[k], "{s}: {sv_s:?}");
        }
        assert!(svd::<f64, 3, 2, 2>(&a_s).is_some());
    }
}

#[test]
fn non_finite_input() {
    let a = [[1.0, f64::NAN], [0.0, 1.0]];
    let sv: [f64; 2] = singular_values(&a);
    assert!(sv.iter().all(|x| x.is_nan()));
    assert!(svd::<f64, 2, 2, 2>(&a).is_none());
    assert!(svd::<f64, 2, 2, 2>(&[[f64::INFINITY, 0.0], [0.0, 1.0]]).is_none());
    assert!(condition::<f64, 2, 2, 2>(&a).is_none());
    assert!(manipulability::<f64, 2, 2, 2>(&a).is_nan());
}

#[test]
fn manipulability_and_condition() {
    let mut rng = Rng::new(25);
    for _ in 0..50 {
        // A task Jacobian with fewer rows than columns: √det(J Jᵀ).
        let j: Matrix<f64, 2, 4> = rng.matrix();
        let w = manipulability::<f64, 2, 4, 2>(&j);
        let d = determinant(&mat_mul(&j, &transpose(&j)));
        assert!((w - d.sqrt()).abs() < 1e-13, "{w} vs {}", d.sqrt());
        let sv: [f64; 2] = singular_values(&j);
        assert_eq!(condition::<f64, 2, 4, 2>(&j), Some(sv[0] / sv[1]));
    }
    assert_eq!(condition::<f64, 3, 3, 3>(&identity()), Some(1.0));
    assert_eq!(manipulability::<f64, 3, 3, 3>(&identity()), 1.0);
    assert_eq!(condition::<f64, 2, 2, 2>(&[[1.0, 1.0], [1.0, 1.0]]), None);
    assert_eq!(
        manipulability::<f64, 2, 2, 2>(&[[1.0, 1.0], [1.0, 1.0]]),
        0.0
    );
    // Exactly diagonal with a zero: condition None.
    assert_eq!(condition::<f64, 2, 2, 2>(&[[2.0, 0.0], [0.0, 0.0]]), None);
    let e: Matrix<f64, 0, 2> = [];
    assert_eq!(condition::<f64, 0, 2, 0>(&e), Some(1.0));
}

#[test]
fn f32_instantiation() {
    let a: Matrix<f32, 2, 3> = [[3.0, 0.0, 0.0], [0.0, 0.0, 4.0]];
    let sv: [f32; 2] = singular_values(&a);
    assert_eq!(sv, [4.0, 3.0]);
    let a: Matrix<f32, 3, 3> = [[2.0, 1.0, 0.0], [1.0, 2.0, 1.0], [0.0, 1.0, 2.0]];
    let s: Svd<f32, 3, 3, 3> = svd(&a).unwrap();
    // Symmetric positive definite: singular values = eigenvalues 2 + √2, 2, 2 − √2.
    let r2 = 2.0f32.sqrt();
    let expected = [2.0 + r2, 2.0, 2.0 - r2];
    for k in 0..3 {
        assert!((s.sigma[k] - expected[k]).abs() < 1e-5, "{:?}", s.sigma);
    }
    assert!(s.condition().unwrap() > 5.0);
}
