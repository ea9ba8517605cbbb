//! Shared test helpers: random matrices from the workspace's seeded test
//! generator (`mechgen/test-support/src/rng.rs`, included by path: the
//! runtime has no std dev-dependency) and matrix comparisons.
#![allow(dead_code)]

use mechgen_runtime::Matrix;

#[path = "../../../test-support/src/rng.rs"]
mod rng;
pub use rng::Rng;

/// Random matrices from the shared seeded generator.
pub trait RandomMatrices {
    /// Uniform in [-1, 1).
    fn uniform(&mut self) -> f64;
    fn matrix<const R: usize, const C: usize>(&mut self) -> Matrix<f64, R, C>;
    /// A well-conditioned square matrix: random plus `n` on the diagonal.
    fn well_conditioned<const N: usize>(&mut self) -> Matrix<f64, N, N>;
    /// A random orthogonal matrix: a product of Givens rotations.
    fn orthogonal<const N: usize>(&mut self) -> Matrix<f64, N, N>;
}

impl RandomMatrices for Rng {
    fn uniform(&mut self) -> f64 {
        self.range(-1.0, 1.0)
    }
    fn matrix<const R: usize, const C: usize>(&mut self) -> Matrix<f64, R, C> {
        let mut m = [[0.0; C]; R];
        for row in m.iter_mut() {
            for x in row.iter_mut() {
                *x = self.uniform();
            }
        }
        m
    }
    fn well_conditioned<const N: usize>(&mut self) -> Matrix<f64, N, N> {
        let mut m = self.matrix::<N, N>();
        for i in 0..N {
            m[i][i] += N as f64 + 1.0;
        }
        m
    }
    fn orthogonal<const N: usize>(&mut self) -> Matrix<f64, N, N> {
        let mut q = mechgen_runtime::identity::<f64, N>();
        for _ in 0..3 {
            for p in 0..N {
                for r in (p + 1)..N {
                    let a = self.uniform() * std::f64::consts::PI;
                    let (s, c) = a.sin_cos();
                    for row in q.iter_mut() {
                        let (x, y) = (row[p], row[r]);
                        row[p] = c * x - s * y;
                        row[r] = s * x + c * y;
                    }
                }
            }
        }
        q
    }
}

pub fn max_diff<const R: usize, const C: usize>(
    a: &Matrix<f64, R, C>,
    b: &Matrix<f64, R, C>,
) -> f64 {
    let mut m: f64 = 0.0;
    for i in 0..R {
        for j in 0..C {
            let d = (a[i][j] - b[i][j]).abs();
            // NaN must count as a difference (f64::max would drop it).
            m = if d.is_nan() { f64::INFINITY } else { m.max(d) };
        }
    }
    m
}

#[track_caller]
pub fn assert_mat_close<const R: usize, const C: usize>(
    a: &Matrix<f64, R, C>,
    b: &Matrix<f64, R, C>,
    tol: f64,
) {
    let d = max_diff(a, b);
    assert!(
        d <= tol,
        "matrices differ by {d:e} > {tol:e}:\n{a:?}\n{b:?}"
    );
}

pub fn diag<const R: usize, const C: usize, const K: usize>(s: &[f64; K]) -> Matrix<f64, R, C> {
    let mut m = [[0.0; C]; R];
    for (i, &x) in s.iter().enumerate() {
        m[i][i] = x;
    }
    m
}
