//! Shared test helpers: a seeded xorshift generator and matrix comparisons.
#![allow(dead_code)]

use mechgen_runtime::Matrix;

/// xorshift64* with a fixed seed: reproducible "random" matrices.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.max(1))
    }
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    pub fn matrix<const R: usize, const C: usize>(&mut self) -> Matrix<f64, R, C> {
        let mut m = [[0.0; C]; R];
        for row in m.iter_mut() {
            for x in row.iter_mut() {
                *x = self.uniform();
            }
        }
        m
    }
    /// A well-conditioned square matrix: random plus `n` on the diagonal.
    pub fn well_conditioned<const N: usize>(&mut self) -> Matrix<f64, N, N> {
        let mut m = self.matrix::<N, N>();
        for i in 0..N {
            m[i][i] += N as f64 + 1.0;
        }
        m
    }
    /// A random orthogonal matrix: a product of Givens rotations.
    pub fn orthogonal<const N: usize>(&mut self) -> Matrix<f64, N, N> {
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
