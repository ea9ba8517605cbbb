//! Trajectory tracking for nonholonomic robots (paper Sec. 5, θ̇ = Ã(θ) u) by
//! input–output linearisation of a point off the wheel axle: De Luca, Oriolo
//! & Samson, *Feedback control of a nonholonomic car-like robot* (1998,
//! Sec. 4.1), and Oriolo, De Luca & Vendittelli, *WMR control via dynamic
//! feedback linearization* (IEEE TCST 10(6), 2002, Sec. III).
//!
//! With P(θ) the tracked point and D(θ) = ∂P/∂θ Ã(θ) its velocity per input
//! (the generated `tracking_jacobian`, or two rows of `task_jacobian`), the law
//!
//! ```text
//! u = D⁺ (ṗ_d + K (p_d − P)),    D⁺ = Dᵀ (D Dᵀ)⁻¹
//! ```
//!
//! gives Ṗ = D u = ṗ_d + K e, so the error e = p_d − P obeys ė = −K e: each
//! component decays exactly as e_i(0) exp(−k_i t), as long as D has rank 2
//! (for the unicycle and the differential drive: the point is off the axle,
//! det D = b; for the kinematic bicycle with the point ahead of the front
//! wheel along it, det D = b L). With more than two inputs D⁺ gives the
//! least-norm u (a mobile manipulator's task point).

use crate::lu::Singular;
use crate::matrix::Matrix;
use crate::Real;

/// u = D⁺ (ṗ_d + K (p_d − p)) for a point of the plane; `Err` when D D ᵀ is
/// singular (relative to the size of D) or not finite.
pub fn point_tracking<T: Real, const M: usize>(
    d: &Matrix<T, 2, M>,
    p: &[T; 2],
    p_d: &[T; 2],
    p_d_dot: &[T; 2],
    gains: &[T; 2],
) -> Result<[T; M], Singular<T>> {
    // w = ṗ_d + K e: the velocity the point must have
    let w = [
        p_d_dot[0] + gains[0] * (p_d[0] - p[0]),
        p_d_dot[1] + gains[1] * (p_d[1] - p[1]),
    ];
    // G = D Dᵀ (2 × 2, symmetric)
    let mut g = [[T::ZERO; 2]; 2];
    let mut scale = T::ZERO;
    for (i, gi) in g.iter_mut().enumerate() {
        for (j, gij) in gi.iter_mut().enumerate() {
            for k in 0..M {
                *gij += d[i][k] * d[j][k];
            }
        }
        scale += gi[i];
    }
    let det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
    if !det.is_finite() || !scale.is_finite() {
        return Err(Singular::non_finite());
    }
    if det.abs() <= T::EPSILON * T::from_f64(16.0) * scale * scale {
        return Err(Singular {
            pivot: 1,
            magnitude: det.abs(),
        });
    }
    // z = G⁻¹ w, u = Dᵀ z
    let z = [
        (g[1][1] * w[0] - g[0][1] * w[1]) / det,
        (g[0][0] * w[1] - g[1][0] * w[0]) / det,
    ];
    let mut u = [T::ZERO; M];
    for (k, uk) in u.iter_mut().enumerate() {
        *uk = d[0][k] * z[0] + d[1][k] * z[1];
    }
    if u.iter().all(|v| v.is_finite()) {
        Ok(u)
    } else {
        Err(Singular::non_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unicycle_point_ahead_gets_the_commanded_velocity() {
        // unicycle at phi = 0.4, point b = 0.5 ahead: D = [[c, -b s], [s, b c]]
        let (s, c, b) = (0.4f64.sin(), 0.4f64.cos(), 0.5);
        let d = [[c, -b * s], [s, b * c]];
        let u = point_tracking(&d, &[1.0, 2.0], &[1.5, 1.0], &[0.1, -0.2], &[2.0, 3.0]).unwrap();
        // ṗ_d + K (p_d − p) = [0.1 + 2 · 0.5, −0.2 + 3 · (−1)]
        let want = [1.1, -3.2];
        for i in 0..2 {
            let got = d[i][0] * u[0] + d[i][1] * u[1];
            assert!((got - want[i]).abs() < 1e-12, "{got} vs {}", want[i]);
        }
    }

    #[test]
    fn a_point_on_the_axle_is_singular() {
        // b = 0: D = [[c, 0], [s, 0]] has rank 1
        let d = [[0.3f64.cos(), 0.0], [0.3f64.sin(), 0.0]];
        assert!(point_tracking(&d, &[0.0; 2], &[1.0, 0.0], &[0.0; 2], &[1.0; 2]).is_err());
        let nan = [[f64::NAN, 0.0], [0.0, 1.0]];
        assert!(
            point_tracking(&nan, &[0.0; 2], &[1.0, 0.0], &[0.0; 2], &[1.0; 2])
                .unwrap_err()
                .is_non_finite()
        );
    }
}
