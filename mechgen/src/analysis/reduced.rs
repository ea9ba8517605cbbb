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

/// J̄ (eq. 8; with n_p < r the least-squares X and the consistency rows C of
/// the general case), or [`SingularJcp`] when J_cp has rank below n_p.
///
/// "Singular" is decided as the generated `reduced_jacobian` decides it: by
/// the runtime's pivot test, LU for n_p = r and Householder QR for n_p < r,
/// with the one tolerance `r·ε·scale` of [`mechgen_runtime::rank_tolerance`]
/// (the generated structured elimination uses the same bound on its pivots).
pub fn reduced_jacobian(p: &Partitions) -> Result<Reduced, SingularJcp> {
    let (r, np) = p.jcp.shape();
    let x = if np == 0 {
        Dense::zeros(0, p.jca.ncols())
    } else {
        // more passive joints than equations (also r = 0: nothing to solve)
        if np > r {
            return Err(SingularJcp { sigma_min: 0.0 });
        }
        let solved = if np == r {
            p.jcp.lu_solve(&p.jca)
        } else {
            // Least squares through the normal equations would lose digits;
            // QR keeps them: J_cp = Q R, X = R⁻¹ Qᵀ J_ca.
            p.jcp.qr_solve(&p.jca)
        };
        solved.map_err(|_| SingularJcp {
            sigma_min: p.jcp.singular_values().last().copied().unwrap_or(0.0),
        })?
    };
    let jbar = &p.jma - &(&p.jmp * &x);
    let consistency = &p.jca - &(&p.jcp * &x);
    Ok(Reduced {
        jbar,
        consistency,
        passive_rate: x,
    })
}
