//! The reduced Jacobian J̄ = J_ma − J_mp J_cp⁻¹ J_ca (eq. 8), and the general
//! case n_p < r: J̄ = J_ma − J_mp J_cp⁺ J_ca with C = (I − J_cp J_cp⁺) J_ca
//! (paper-mechanisms.md), computed numerically as the interpreter's reference.

use super::dense::Dense;
use super::evaluate::Partitions;

/// J_cp is singular (or not of full column rank) here: an actuator singularity.
#[derive(Clone, Debug, PartialEq)]
pub struct SingularJcp {
    /// Smallest singular value of J_cp.
    pub sigma_min: f64,
}

/// The reduced Jacobian J̄ = J_ma − J_mp J_cp⁻¹ J_ca (eq. 8) and its by-products.
#[derive(Clone, Debug)]
pub struct Reduced {
    /// J̄, twist rows × active joints.
    pub jbar: Dense,
    /// C, r × n_a (zero when n_p = r).
    pub consistency: Dense,
    /// X = J_cp⁺ J_ca, so that θ̇_p = −X θ̇_a (eq. 7).
    pub passive_rate: Dense,
}

/// Relative tolerance below which σ_min(J_cp) counts as zero.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// J̄ (eq. 8; with n_p < r the least-squares X and the consistency rows C of the general case), or [`SingularJcp`] when J_cp has rank below n_p.
pub fn reduced_jacobian(p: &Partitions) -> Result<Reduced, SingularJcp> {
    let (r, np) = p.jcp.shape();
    let x = if np == 0 {
        Dense::zeros(0, p.jca.ncols())
    } else {
        // more passive joints than equations (also r = 0: no SVD of an empty J_cp)
        if np > r {
            return Err(SingularJcp { sigma_min: 0.0 });
        }
        let sv = p.jcp.singular_values();
        let smax = sv.first().copied().unwrap_or(0.0);
        // NaN input gives NaN singular values, sorted first by total_cmp.
        let smin = if sv.iter().any(|s| s.is_nan()) {
            f64::NAN
        } else {
            sv.last().copied().unwrap_or(0.0)
        };
        // NaN singular values fail the test too.
        if smin <= RANK_TOLERANCE * smax.max(1.0) || smin.is_nan() {
            return Err(SingularJcp { sigma_min: smin });
        }
        if np == r {
            p.jcp
                .lu_solve(&p.jca)
                .ok_or(SingularJcp { sigma_min: smin })?
        } else {
            // Least squares through the normal equations' Cholesky would lose
            // digits; QR keeps them: J_cp = Q R, X = R⁻¹ Qᵀ J_ca.
            p.jcp
                .qr_solve(&p.jca)
                .ok_or(SingularJcp { sigma_min: smin })?
        }
    };
    let jbar = &p.jma - &(&p.jmp * &x);
    let consistency = &p.jca - &(&p.jcp * &x);
    Ok(Reduced {
        jbar,
        consistency,
        passive_rate: x,
    })
}
