//! The slice-based LU and determinant against the textbook elimination
//! written with indices (the fixed-size code before the one slice core):
//! equal bit for bit, errors included, on sparse and dense random matrices,
//! so that the core's row-slice loops change the speed and nothing else.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{RandomMatrices, Rng};
use mechgen_runtime::{
    determinant, determinant_slice, lu_solve, lu_solve_slice, max_abs, rank_tolerance, Matrix,
    Singular,
};

/// LU with partial pivoting, indices only (the reference).
fn reference_solve<const N: usize, const M: usize>(
    a: &Matrix<f64, N, N>,
    b: &Matrix<f64, N, M>,
) -> Result<Matrix<f64, N, M>, Singular<f64>> {
    let scale = max_abs(a);
    if !scale.is_finite() || !max_abs(b).is_finite() {
        return Err(Singular::non_finite());
    }
    let tol = rank_tolerance(N, scale);
    let (mut a, mut x) = (*a, *b);
    for k in 0..N {
        let mut p = k;
        let mut best = a[k][k].abs();
        for i in (k + 1)..N {
            if a[i][k].abs() > best {
                best = a[i][k].abs();
                p = i;
            }
        }
        if best <= tol {
            return Err(Singular {
                pivot: k,
                magnitude: best,
            });
        }
        a.swap(k, p);
        x.swap(k, p);
        let inv = 1.0 / a[k][k];
        for i in (k + 1)..N {
            let l = a[i][k] * inv;
            if l == 0.0 {
                continue;
            }
            a[i][k] = l;
            for j in (k + 1)..N {
                a[i][j] -= l * a[k][j];
            }
            for j in 0..M {
                x[i][j] -= l * x[k][j];
            }
        }
    }
    for k in (0..N).rev() {
        for i in (k + 1)..N {
            for j in 0..M {
                x[k][j] -= a[k][i] * x[i][j];
            }
        }
        for j in 0..M {
            x[k][j] /= a[k][k];
        }
    }
    if max_abs(&x).is_finite() {
        Ok(x)
    } else {
        Err(Singular::non_finite())
    }
}

/// The determinant by the same elimination, indices only (the reference).
fn reference_determinant<const N: usize>(a: &Matrix<f64, N, N>) -> f64 {
    let mut a = *a;
    let mut det = 1.0;
    for k in 0..N {
        let mut p = k;
        let mut best = a[k][k].abs();
        for i in (k + 1)..N {
            let v = a[i][k].abs();
            if v > best || v.is_nan() {
                best = v;
                p = i;
            }
        }
        if best.is_nan() || best == 0.0 {
            return if best.is_nan() { best } else { 0.0 };
        }
        if p != k {
            a.swap(k, p);
            det = -det;
        }
        det *= a[k][k];
        for i in (k + 1)..N {
            let l = a[i][k] / a[k][k];
            for j in (k + 1)..N {
                a[i][j] -= l * a[k][j];
            }
        }
    }
    det
}

/// A random matrix with about `zeros` of its entries exactly zero.
fn sparse<const R: usize, const C: usize>(rng: &mut Rng, zeros: f64) -> Matrix<f64, R, C> {
    let mut m: Matrix<f64, R, C> = rng.matrix();
    for v in m.iter_mut().flatten() {
        if rng.unit() < zeros {
            *v = 0.0;
        }
    }
    m
}

fn same_bits<const N: usize, const M: usize>(rng: &mut Rng, trials: usize) {
    for t in 0..trials {
        let zeros = [0.0, 0.5, 0.8][t % 3];
        let a: Matrix<f64, N, N> = sparse(rng, zeros);
        let b: Matrix<f64, N, M> = sparse(rng, zeros);
        let expected = reference_solve(&a, &b);
        assert_eq!(lu_solve(&a, &b), expected, "lu_solve {N}x{N}, trial {t}");
        let (mut af, mut x) = (a, b);
        let got = lu_solve_slice(af.as_flattened_mut(), x.as_flattened_mut(), N, M).map(|()| x);
        assert_eq!(got, expected, "lu_solve_slice {N}x{N}, trial {t}");
        let d = reference_determinant(&a);
        assert_eq!(determinant(&a).to_bits(), d.to_bits(), "det {N}, trial {t}");
        let mut af = a;
        let ds = determinant_slice(af.as_flattened_mut(), N);
        assert_eq!(ds.to_bits(), d.to_bits(), "det slice {N}, trial {t}");
    }
}

#[test]
fn slice_core_equals_the_textbook_elimination_bit_for_bit() {
    let mut rng = Rng::new(0x10_c0de);
    same_bits::<1, 1>(&mut rng, 30);
    same_bits::<2, 3>(&mut rng, 60);
    same_bits::<3, 0>(&mut rng, 30);
    same_bits::<5, 1>(&mut rng, 120);
    same_bits::<6, 6>(&mut rng, 120);
    same_bits::<13, 2>(&mut rng, 30);
    same_bits::<30, 6>(&mut rng, 12);
}

#[test]
fn singular_and_non_finite_cases_match_the_reference() {
    let cases: [Matrix<f64, 3, 3>; 5] = [
        [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]],
        [[0.0; 3]; 3],
        [[1.0, f64::NAN, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        [[1.0, 0.0, 0.0], [0.0, f64::INFINITY, 0.0], [0.0, 0.0, 1.0]],
        [[1e300, 1e300, 0.0], [1e-300, 1.0, 0.0], [0.0, 0.0, 1e-300]],
    ];
    let b = [[1.0, -1.0], [2.0, 0.5], [3.0, 4.0]];
    for (i, a) in cases.iter().enumerate() {
        assert_eq!(lu_solve(a, &b), reference_solve(a, &b), "case {i}");
        let (d, r) = (determinant(a), reference_determinant(a));
        assert!(
            d.to_bits() == r.to_bits() || (d.is_nan() && r.is_nan()),
            "case {i}"
        );
    }
}

#[test]
fn largest_entry_and_non_finite_detection_at_every_length() {
    // max|a| sets the tolerance and a non-finite entry must be seen wherever
    // it is (the scan runs four maxima and a tail): lengths 1..=11, the
    // largest entry and a NaN or ∞ at every position.
    for n in 1..=11usize {
        for at in 0..n {
            let mut a = vec![0.5f64; n * n];
            for (i, v) in a.iter_mut().enumerate() {
                *v = if i % (n + 1) == 0 { 2.0 } else { 0.25 };
            }
            let mut b = vec![1.0f64; n];
            let k = at * n + (at + 1) % n;
            if k % (n + 1) != 0 {
                a[k] = -1.5;
            }
            let mut x = b.clone();
            assert!(
                lu_solve_slice(&mut a.clone(), &mut x, n, 1).is_ok(),
                "n {n}"
            );
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut ab = a.clone();
                ab[k] = bad;
                let mut x = b.clone();
                assert_eq!(
                    lu_solve_slice(&mut ab, &mut x, n, 1),
                    Err(Singular::non_finite()),
                    "n {n}, entry {k} = {bad}"
                );
                b[at] = bad;
                let mut x = b.clone();
                assert_eq!(
                    lu_solve_slice(&mut a.clone(), &mut x, n, 1),
                    Err(Singular::non_finite()),
                    "n {n}, b[{at}] = {bad}"
                );
                b[at] = 1.0;
            }
        }
    }
}
