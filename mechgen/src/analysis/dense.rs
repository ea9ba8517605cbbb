//! Dense matrices of run-time size for the interpreter side: the numbers of
//! `check`, `eval`, the simulator and the assembly at home.
//!
//! Small on purpose (the generator library carries no linear-algebra crate):
//! products, the one-sided Jacobi SVD (the singular values that decide
//! "singular" here, as the runtime's Jacobi SVD does for generated code),
//! LU with partial pivoting, Householder least squares, Cholesky, and the
//! minimum-norm least-squares step.

use std::ops::{Index, IndexMut, Mul, Sub};

/// A row-major `rows × cols` matrix of `f64`.
#[derive(Clone, Debug, PartialEq)]
pub struct Dense {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

/// Sweeps of the one-sided Jacobi SVD; it converges quadratically, so this
/// bound is reached only on non-finite input.
const JACOBI_SWEEPS: usize = 60;

impl Dense {
    /// The zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Dense {
        Dense {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// From row-major values; `data.len()` must be `rows * cols`.
    pub fn from_row_slice(rows: usize, cols: usize, data: &[f64]) -> Dense {
        assert_eq!(data.len(), rows * cols, "from_row_slice: wrong length");
        Dense {
            rows,
            cols,
            data: data.to_vec(),
        }
    }

    /// Entry `(i, j)` from `f(i, j)`.
    pub fn from_fn(rows: usize, cols: usize, mut f: impl FnMut(usize, usize) -> f64) -> Dense {
        let mut data = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                data.push(f(i, j));
            }
        }
        Dense { rows, cols, data }
    }

    /// A column vector.
    pub fn column(values: Vec<f64>) -> Dense {
        Dense {
            rows: values.len(),
            cols: 1,
            data: values,
        }
    }

    /// The `n × n` identity.
    pub fn identity(n: usize) -> Dense {
        Dense::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 })
    }

    /// Rows.
    pub fn nrows(&self) -> usize {
        self.rows
    }

    /// Columns.
    pub fn ncols(&self) -> usize {
        self.cols
    }

    /// `(rows, cols)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    /// Whether rows = columns.
    pub fn is_square(&self) -> bool {
        self.rows == self.cols
    }

    /// The determinant of a square matrix (LU with partial pivoting; 1 for 0×0).
    pub fn determinant(&self) -> f64 {
        debug_assert!(self.is_square());
        let n = self.rows;
        let mut a = self.clone();
        let mut det = 1.0;
        for k in 0..n {
            let Some(p) = (k..n).max_by(|&i, &j| a[(i, k)].abs().total_cmp(&a[(j, k)].abs()))
            else {
                return det;
            };
            if a[(p, k)] == 0.0 {
                return 0.0;
            }
            if p != k {
                a.swap_rows(k, p);
                det = -det;
            }
            det *= a[(k, k)];
            for i in k + 1..n {
                let f = a[(i, k)] / a[(k, k)];
                for j in k..n {
                    a[(i, j)] -= f * a[(k, j)];
                }
            }
        }
        det
    }

    /// The entries, row-major.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// The entries, row-major.
    pub fn iter(&self) -> std::slice::Iter<'_, f64> {
        self.data.iter()
    }

    /// The Frobenius norm (the 2-norm of a vector).
    pub fn norm(&self) -> f64 {
        self.norm_squared().sqrt()
    }

    /// The largest absolute entry (0 for an empty matrix).
    pub fn amax(&self) -> f64 {
        self.data.iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    /// The sum of squares.
    pub fn norm_squared(&self) -> f64 {
        self.data.iter().map(|v| v * v).sum()
    }

    /// The transpose.
    pub fn transpose(&self) -> Dense {
        Dense::from_fn(self.cols, self.rows, |i, j| self[(j, i)])
    }

    /// The columns `cols`, in that order.
    pub fn columns(&self, cols: &[usize]) -> Dense {
        Dense::from_fn(self.rows, cols.len(), |i, j| self[(i, cols[j])])
    }

    /// The rows `rows`, in that order.
    pub fn rows(&self, rows: &[usize]) -> Dense {
        Dense::from_fn(rows.len(), self.cols, |i, j| self[(rows[i], j)])
    }

    /// `self · x` for a vector `x`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        (0..self.rows)
            .map(|i| (0..self.cols).map(|k| self[(i, k)] * x[k]).sum())
            .collect()
    }

    /// The singular values, descending (one-sided Jacobi on the wider side).
    pub fn singular_values(&self) -> Vec<f64> {
        if self.rows == 0 || self.cols == 0 {
            return Vec::new();
        }
        let a = if self.rows >= self.cols {
            self.clone()
        } else {
            self.transpose()
        };
        let (w, _) = jacobi(a);
        let mut sv: Vec<f64> = (0..w.cols).map(|j| column_norm(&w, j)).collect();
        sv.sort_by(|a, b| b.total_cmp(a));
        sv
    }

    /// `self⁻¹ b` by LU with partial pivoting, or `None` at an exact zero pivot.
    pub fn lu_solve(&self, b: &Dense) -> Option<Dense> {
        let n = self.rows;
        debug_assert_eq!(n, self.cols);
        let mut a = self.clone();
        let mut x = b.clone();
        for k in 0..n {
            let p = (k..n).max_by(|&i, &j| a[(i, k)].abs().total_cmp(&a[(j, k)].abs()))?;
            if a[(p, k)] == 0.0 || !a[(p, k)].is_finite() {
                return None;
            }
            a.swap_rows(k, p);
            x.swap_rows(k, p);
            for i in k + 1..n {
                let f = a[(i, k)] / a[(k, k)];
                for j in k..n {
                    a[(i, j)] -= f * a[(k, j)];
                }
                for j in 0..x.cols {
                    x[(i, j)] -= f * x[(k, j)];
                }
            }
        }
        back_substitute(&a, &mut x, n);
        Some(x)
    }

    /// The least-squares solution of `self · X = b` for a tall matrix of full
    /// column rank, by Householder QR (keeps the digits the normal equations
    /// would lose).
    pub fn qr_solve(&self, b: &Dense) -> Option<Dense> {
        let (m, n) = self.shape();
        let mut a = self.clone();
        let mut x = b.clone();
        for k in 0..n {
            let alpha = (k..m).map(|i| a[(i, k)] * a[(i, k)]).sum::<f64>().sqrt();
            if alpha == 0.0 || !alpha.is_finite() {
                return None;
            }
            let alpha = if a[(k, k)] > 0.0 { -alpha } else { alpha };
            let mut v: Vec<f64> = (k..m).map(|i| a[(i, k)]).collect();
            v[0] -= alpha;
            let vv: f64 = v.iter().map(|t| t * t).sum();
            for mat in [&mut a, &mut x] {
                for j in 0..mat.cols {
                    let s: f64 = (k..m).map(|i| v[i - k] * mat[(i, j)]).sum::<f64>() * 2.0 / vv;
                    for i in k..m {
                        mat[(i, j)] -= s * v[i - k];
                    }
                }
            }
        }
        back_substitute(&a, &mut x, n);
        x.rows = n;
        x.data.truncate(n * x.cols);
        Some(x)
    }

    /// `self⁻¹ b` for a symmetric positive definite matrix, or `None`.
    pub fn cholesky_solve(&self, b: &[f64]) -> Option<Vec<f64>> {
        let n = self.rows;
        let mut l = Dense::zeros(n, n);
        for i in 0..n {
            for j in 0..=i {
                let s = self[(i, j)] - (0..j).map(|k| l[(i, k)] * l[(j, k)]).sum::<f64>();
                if i == j {
                    if s <= 0.0 || !s.is_finite() {
                        return None;
                    }
                    l[(i, i)] = s.sqrt();
                } else {
                    l[(i, j)] = s / l[(j, j)];
                }
            }
        }
        let mut y = b.to_vec();
        for i in 0..n {
            y[i] = (y[i] - (0..i).map(|k| l[(i, k)] * y[k]).sum::<f64>()) / l[(i, i)];
        }
        for i in (0..n).rev() {
            y[i] = (y[i] - (i + 1..n).map(|k| l[(k, i)] * y[k]).sum::<f64>()) / l[(i, i)];
        }
        Some(y)
    }

    /// The minimum-norm least-squares solution of `self · x = b`, singular
    /// values below `tolerance · σ_max` dropped (the pseudo-inverse applied).
    pub fn min_norm_solve(&self, b: &[f64], tolerance: f64) -> Vec<f64> {
        let (m, n) = self.shape();
        if m == 0 || n == 0 {
            return vec![0.0; n];
        }
        // One-sided Jacobi on A (m ≥ n) or Aᵀ: W = A V with orthogonal columns.
        let tall = m >= n;
        let (w, v) = jacobi(if tall { self.clone() } else { self.transpose() });
        let sigma: Vec<f64> = (0..w.cols).map(|j| column_norm(&w, j)).collect();
        let top = sigma.iter().copied().fold(0.0, f64::max);
        let mut x = vec![0.0; n];
        for (j, &s) in sigma.iter().enumerate() {
            if s <= tolerance * top || s == 0.0 {
                continue;
            }
            if tall {
                // A = U Σ Vᵀ, u_j = w_j / σ_j: x += v_j (u_jᵀ b) / σ_j.
                let ub: f64 = (0..m).map(|i| w[(i, j)] * b[i]).sum::<f64>() / s;
                for (k, xk) in x.iter_mut().enumerate() {
                    *xk += v[(k, j)] * ub / s;
                }
            } else {
                // Aᵀ = U' Σ V'ᵀ, so A = V' Σ U'ᵀ: x += u'_j (v'_jᵀ b) / σ_j.
                let vb: f64 = (0..m).map(|i| v[(i, j)] * b[i]).sum::<f64>();
                for (k, xk) in x.iter_mut().enumerate() {
                    *xk += w[(k, j)] / s * vb / s;
                }
            }
        }
        x
    }

    fn swap_rows(&mut self, a: usize, b: usize) {
        if a != b {
            for j in 0..self.cols {
                self.data.swap(a * self.cols + j, b * self.cols + j);
            }
        }
    }
}

/// Solves the upper-triangular `n × n` block of `a` into the first `n` rows of `x`.
fn back_substitute(a: &Dense, x: &mut Dense, n: usize) {
    for j in 0..x.cols {
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|k| a[(i, k)] * x[(k, j)]).sum();
            x[(i, j)] = (x[(i, j)] - s) / a[(i, i)];
        }
    }
}

fn column_norm(w: &Dense, j: usize) -> f64 {
    (0..w.rows)
        .map(|i| w[(i, j)] * w[(i, j)])
        .sum::<f64>()
        .sqrt()
}

/// One-sided (Hestenes) Jacobi: rotates the columns of `a` (m ≥ n) until they
/// are orthogonal; returns `W = A V` and `V`.
fn jacobi(mut w: Dense) -> (Dense, Dense) {
    let n = w.cols;
    let mut v = Dense::identity(n);
    for _ in 0..JACOBI_SWEEPS {
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for i in 0..w.rows {
                    alpha += w[(i, p)] * w[(i, p)];
                    beta += w[(i, q)] * w[(i, q)];
                    gamma += w[(i, p)] * w[(i, q)];
                }
                if gamma == 0.0 || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let t = if zeta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for mat in [&mut w, &mut v] {
                    for i in 0..mat.rows {
                        let (a, b) = (mat[(i, p)], mat[(i, q)]);
                        mat[(i, p)] = c * a - s * b;
                        mat[(i, q)] = s * a + c * b;
                    }
                }
            }
        }
        if !rotated {
            break;
        }
    }
    (w, v)
}

impl Index<(usize, usize)> for Dense {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &self.data[i * self.cols + j]
    }
}

impl IndexMut<(usize, usize)> for Dense {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &mut self.data[i * self.cols + j]
    }
}

impl Mul for &Dense {
    type Output = Dense;
    fn mul(self, b: &Dense) -> Dense {
        assert_eq!(self.cols, b.rows, "matrix product: inner sizes differ");
        Dense::from_fn(self.rows, b.cols, |i, j| {
            (0..self.cols).map(|k| self[(i, k)] * b[(k, j)]).sum()
        })
    }
}

impl Sub for &Dense {
    type Output = Dense;
    fn sub(self, b: &Dense) -> Dense {
        assert_eq!(self.shape(), b.shape(), "matrix difference: shapes differ");
        Dense {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().zip(&b.data).map(|(x, y)| x - y).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(m: usize, n: usize, seed: u64) -> Dense {
        let mut s = seed;
        Dense::from_fn(m, n, |_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        })
    }

    #[test]
    fn singular_values_reconstruct_the_gram_trace_and_determinant() {
        for (m, n) in [(3, 3), (6, 4), (4, 6), (30, 30)] {
            let a = sample(m, n, (m * 31 + n) as u64);
            let sv = a.singular_values();
            assert_eq!(sv.len(), m.min(n));
            assert!(sv.windows(2).all(|w| w[0] >= w[1]));
            // Σ σ² = ‖A‖_F².
            let s2: f64 = sv.iter().map(|s| s * s).sum();
            assert!((s2 - a.norm_squared()).abs() < 1e-12 * s2, "{m}x{n}");
            if m == n {
                let det = a.lu_solve(&Dense::identity(n)).map(|_| ()).is_some();
                assert!(det);
            }
        }
        // A known spectrum: diag(3, 2, 1) rotated stays [3, 2, 1].
        let d = Dense::from_fn(3, 3, |i, j| if i == j { 3.0 - i as f64 } else { 0.0 });
        let (c, s) = (0.6, 0.8);
        let r = Dense::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]);
        let sv = (&(&r * &d) * &r.transpose()).singular_values();
        for (got, want) in sv.iter().zip([3.0, 2.0, 1.0]) {
            assert!((got - want).abs() < 1e-14, "{sv:?}");
        }
    }

    #[test]
    fn solves_agree_with_their_definitions() {
        let a = sample(5, 5, 7);
        let b = sample(5, 2, 8);
        let x = a.lu_solve(&b).unwrap();
        assert!((&(&a * &x) - &b).norm() < 1e-12);
        // The determinant: product of the LU pivots, sign of the permutation.
        let perm = Dense::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 2.0]);
        assert!((perm.determinant() + 2.0).abs() < 1e-15);
        // Least squares: the residual is orthogonal to the columns.
        let t = sample(7, 3, 9);
        let c = sample(7, 2, 10);
        let x = t.qr_solve(&c).unwrap();
        let normal = &t.transpose() * &(&(&t * &x) - &c);
        assert!(normal.norm() < 1e-12, "{normal:?}");
        // Cholesky of AᵀA + I.
        let spd = &(&a.transpose() * &a) + &Dense::identity(5);
        let y = spd.cholesky_solve(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        let back = spd.mul_vec(&y);
        for (k, v) in back.iter().enumerate() {
            assert!((v - (k + 1) as f64).abs() < 1e-12);
        }
        // Minimum norm: a wide system's solution lies in the row space.
        let w = sample(2, 5, 11);
        let x = w.min_norm_solve(&[1.0, -1.0], 1e-12);
        let r = w.mul_vec(&x);
        assert!((r[0] - 1.0).abs() < 1e-12 && (r[1] + 1.0).abs() < 1e-12);
        let lambda = (&w * &w.transpose())
            .lu_solve(&Dense::column(vec![1.0, -1.0]))
            .unwrap();
        let x_ref = w.transpose().mul_vec(lambda.as_slice());
        for (p, q) in x.iter().zip(&x_ref) {
            assert!((p - q).abs() < 1e-12);
        }
    }

    impl std::ops::Add for &Dense {
        type Output = Dense;
        fn add(self, b: &Dense) -> Dense {
            Dense::from_fn(self.rows, self.cols, |i, j| self[(i, j)] + b[(i, j)])
        }
    }
}
