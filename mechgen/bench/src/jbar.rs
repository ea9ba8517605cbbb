//! J̄ and the J_cp solve with nalgebra's dynamic matrices, shared by the
//! hand-written model ([`crate::dynamic`]) and the interpreter's
//! ([`crate::interp`]): LU when J_cp is square, least squares by QR when
//! n_p < r (the general case).

use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DVector, DefaultAllocator, Dim, Dyn, OMatrix};

/// X = J_cp⁻¹ B (J_cp⁺ B when J_cp has more rows than columns), B a matrix
/// or a vector; `None` where J_cp is singular.
#[inline]
pub fn solve_jcp<C: Dim>(
    jcp: DMatrix<f64>,
    b: &OMatrix<f64, Dyn, C>,
) -> Option<OMatrix<f64, Dyn, C>>
where
    DefaultAllocator: Allocator<Dyn, C>,
{
    if jcp.nrows() == jcp.ncols() {
        jcp.lu().solve(b)
    } else {
        let qr = jcp.qr();
        let qtb = qr.q().transpose() * b;
        qr.r().solve_upper_triangular(&qtb)
    }
}

/// J̄ = J_ma − J_mp J_cp⁻¹ J_ca (eq. 8); `None` where J_cp is singular.
#[inline]
pub fn reduced_jacobian(
    jca: &DMatrix<f64>,
    jcp: DMatrix<f64>,
    jma: DMatrix<f64>,
    jmp: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    Some(jma - jmp * solve_jcp(jcp, jca)?)
}

/// The Newton step Δθ_p = −J_cp⁻¹ c (least squares when n_p < r).
#[inline]
pub fn newton_step(jcp: DMatrix<f64>, c: DVector<f64>) -> Option<DVector<f64>> {
    solve_jcp(jcp, &(-c))
}
