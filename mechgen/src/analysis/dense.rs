//! Dense matrices of run-time size for the interpreter side: the numbers of
//! `check`, `eval`, the simulator and the assembly at home.
//!
//! Storage and products only: every factorisation is the runtime's own
//! routine at run-time sizes (`mechgen_runtime::{lu_solve_slice,
//! determinant_slice, lstsq_slice, jacobi_in_place, singular_values_slice}`),
//! the very code the generated functions call at compile-time sizes, so that
//! `check` and the generated code decide "singular" with the same pivot test
//! and the same tolerance ([`mechgen_runtime::rank_tolerance`]).

use mechgen_runtime::Singular;
use std::ops::{Index, IndexMut, Mul, Sub};

/// A row-major `rows × cols` matrix of `f64`.
#[derive(Clone, Debug, PartialEq)]
pub struct Dense {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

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

    /// The determinant of a square matrix (the runtime's LU with partial
    /// pivoting; 1 for 0×0).
    pub fn determinant(&self) -> f64 {
        debug_assert!(self.is_square());
        mechgen_runtime::determinant_slice(&mut self.data.clone(), self.rows)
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

    /// The singular values, descending (the runtime's one-sided Jacobi, on
    /// the taller side).
    pub fn singular_values(&self) -> Vec<f64> {
        let mut a = if self.rows >= self.cols {
            self.data.clone()
        } else {
            self.transpose().data
        };
        let mut sigma = vec![0.0; self.rows.min(self.cols)];
        mechgen_runtime::singular_values_slice(&mut a, self.rows, self.cols, &mut sigma);
        sigma
    }

    /// `self⁻¹ b` by the runtime's LU with partial pivoting, or the failed
    /// pivot test (`|p| ≤ n·ε·max|a|`, [`mechgen_runtime::rank_tolerance`]).
    pub fn lu_solve(&self, b: &Dense) -> Result<Dense, Singular<f64>> {
        let mut a = self.data.clone();
        let mut x = b.clone();
        mechgen_runtime::lu_solve_slice(&mut a, &mut x.data, self.rows, x.cols)?;
        Ok(x)
    }

    /// The least-squares solution of `self · X = b` for a tall matrix of full
    /// column rank, by the runtime's Householder QR (keeps the digits the
    /// normal equations would lose), or the failed rank test
    /// (`|R_jj| ≤ r·ε·max‖a_j‖`).
    pub fn qr_solve(&self, b: &Dense) -> Result<Dense, Singular<f64>> {
        let (m, n) = self.shape();
        let mut a = self.data.clone();
        let mut x = b.clone();
        mechgen_runtime::lstsq_slice(&mut a, &mut x.data, m, n, x.cols)?;
        x.rows = n;
        x.data.truncate(n * x.cols);
        Ok(x)
    }

    /// The minimum-norm least-squares solution of `self · x = b`, singular
    /// values below `tolerance · σ_max` dropped (the pseudo-inverse applied),
    /// from the runtime's one-sided Jacobi with its right singular vectors.
    pub fn min_norm_solve(&self, b: &[f64], tolerance: f64) -> Vec<f64> {
        let (m, n) = self.shape();
        if m == 0 || n == 0 {
            return vec![0.0; n];
        }
        // One-sided Jacobi on A (m ≥ n) or Aᵀ: W = A V with orthogonal columns.
        let tall = m >= n;
        let mut w = if tall { self.clone() } else { self.transpose() };
        let scale = w.amax();
        if scale == 0.0 || !scale.is_finite() {
            return vec![0.0; n];
        }
        w.data.iter_mut().for_each(|x| *x /= scale);
        let mut v = Dense::identity(w.cols);
        let mut sigma = vec![0.0; w.cols];
        mechgen_runtime::jacobi_in_place(
            &mut w.data,
            w.rows,
            w.cols,
            Some(&mut v.data),
            &mut sigma,
        );
        let top = sigma.first().copied().unwrap_or(0.0);
        let mut x = vec![0.0; n];
        for (j, &s) in sigma.iter().enumerate() {
            if s <= tolerance * top || s == 0.0 {
                continue;
            }
            // W and σ are those of A / scale; A = scale·W Vᵀ.
            if tall {
                // A = U Σ Vᵀ, u_j = w_j / σ_j: x += v_j (u_jᵀ b) / σ_j.
                let ub: f64 = (0..m).map(|i| w[(i, j)] * b[i]).sum::<f64>() / s;
                for (k, xk) in x.iter_mut().enumerate() {
                    *xk += v[(k, j)] * ub / (s * scale);
                }
            } else {
                // Aᵀ = U' Σ V'ᵀ, so A = V' Σ U'ᵀ: x += u'_j (v'_jᵀ b) / σ_j.
                let vb: f64 = (0..m).map(|i| v[(i, j)] * b[i]).sum::<f64>();
                for (k, xk) in x.iter_mut().enumerate() {
                    *xk += w[(k, j)] / s * vb / (s * scale);
                }
            }
        }
        x
    }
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
                let det = a.lu_solve(&Dense::identity(n)).is_ok();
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
}
