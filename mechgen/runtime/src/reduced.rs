//! The reduced Jacobian `J̄` of a constrained mechanism (paper eq. 8 and its general
//! form in paper-mechanisms.md).
//!
//! With `J_c = [J_ca J_cp]` (constraints, `r` rows) and `J_m = [J_ma J_mp]` (task,
//! `m` rows) split into active and passive columns, `v = J̄ θ̇_a` with
//! `J̄ = J_ma − J_mp X`, where `X` maps the active rates to minus the passive rates
//! (`θ̇_p = −X θ̇_a`): `X = J_cp⁻¹ J_ca` when `n_p = r` (eq. 7), `X = J_cp⁺ J_ca` when
//! `n_p < r`, together with the consistency matrix `C = Q₂ᵀ J_ca` (`C θ̇_a = 0`).

use crate::lu::{lu_solve, Singular};
use crate::matrix::{mat_sub_mul, Matrix};
use crate::qr::lstsq_with_null;
use crate::Real;

/// The error of the reduced-Jacobian functions: `J_cp` (numerically) rank deficient,
/// an actuator singularity, or a non-finite entry.
pub type ReducedJacobianError<T> = Singular<T>;

/// `J̄ = J_ma − J_mp J_cp⁻¹ J_ca` (eq. 8) for `n_p = r`: `NA` active joints, `NP`
/// passive joints and constraints, `M` task rows.
pub fn reduced_jacobian<T: Real, const M: usize, const NA: usize, const NP: usize>(
    j_ca: &Matrix<T, NP, NA>,
    j_cp: &Matrix<T, NP, NP>,
    j_ma: &Matrix<T, M, NA>,
    j_mp: &Matrix<T, M, NP>,
) -> Result<Matrix<T, M, NA>, ReducedJacobianError<T>> {
    let x = lu_solve(j_cp, j_ca)?;
    Ok(mat_sub_mul(j_ma, j_mp, &x))
}

/// The general case `n_p ≤ r`: returns `(J̄, C)` with `J̄ = J_ma − J_mp J_cp⁺ J_ca`
/// (`M`×`NA`) and `C = Q₂ᵀ J_ca` (`K`×`NA`, `K = R − NP`, checked at compile time).
/// For the rigid grasp (`NP = 0`) this is `(J_ma, J_ca)`.
#[allow(clippy::type_complexity)]
pub fn reduced_jacobian_lstsq<
    T: Real,
    const M: usize,
    const NA: usize,
    const NP: usize,
    const R: usize,
    const K: usize,
>(
    j_ca: &Matrix<T, R, NA>,
    j_cp: &Matrix<T, R, NP>,
    j_ma: &Matrix<T, M, NA>,
    j_mp: &Matrix<T, M, NP>,
) -> Result<(Matrix<T, M, NA>, Matrix<T, K, NA>), ReducedJacobianError<T>> {
    let (x, c) = lstsq_with_null::<T, R, NP, NA, K>(j_cp, j_ca)?;
    Ok((mat_sub_mul(j_ma, j_mp, &x), c))
}
