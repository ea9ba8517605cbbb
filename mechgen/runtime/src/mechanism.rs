//! The interface every generated module implements (through its `Model`
//! type), so that control laws, simulators and benchmarks are written once,
//! generic over the mechanism, instead of copied per mechanism.

use crate::lu::Singular;
use crate::matrix::Matrix;
use crate::newton::{ClosureSolution, SolveError, SolveOptions};
use crate::pose::{Pose2, Pose3, Space};
use crate::real::Real;

/// A task-frame posture whose error against a desired one is a twist-shaped
/// vector of `TW` components (3 planar, 6 spatial).
pub trait Posture<T: Real, const TW: usize>: Copy {
    /// The error `desired ⊖ self`, component by twist row: planar
    /// `[x_d − x, y_d − y, wrap(φ_d − φ)]` (the angle on the circle, in
    /// (−π, π]); spatial `[p_d − p; rotation vector of R_d Rᵀ]` (the
    /// orientation error of Sec. 2 as a rotation log).
    fn error_to(&self, desired: &Self) -> [T; TW];
}

impl<T: Real> Posture<T, 3> for Pose2<T> {
    fn error_to(&self, d: &Self) -> [T; 3] {
        [d.x - self.x, d.y - self.y, wrap_angle(d.phi - self.phi)]
    }
}

/// `e` on the circle, in (−π, π]: `e − 2π·round(e/2π)` (the round exact by
/// the shift 1.5/ε, no trigonometry); for `|e/2π| ≥ 0.375/ε` (where that
/// shift no longer rounds to an integer) and NaN, `atan2(sin e, cos e)`.
#[inline]
fn wrap_angle<T: Real>(e: T) -> T {
    let tau = T::PI + T::PI;
    let shift = T::from_f64(1.5) / T::EPSILON;
    let turns = e / tau;
    if turns.abs().partial_cmp(&(shift * T::from_f64(0.25))) != Some(core::cmp::Ordering::Less) {
        return e.sin().atan2(e.cos());
    }
    let w = e - ((turns + shift) - shift) * tau;
    if w > T::PI {
        w - tau
    } else if w <= -T::PI {
        w + tau
    } else {
        w
    }
}

impl<T: Real> Posture<T, 6> for Pose3<T> {
    // Inlined into the control step (measured: Panda step −4 ns; the rare
    // θ ≈ π path stays out of line).
    #[inline(always)]
    fn error_to(&self, d: &Self) -> [T; 6] {
        // M = R_d Rᵀ; log(M) = θ/(2 sin θ) vee(M − Mᵀ), θ = acos((tr M − 1)/2).
        let mut m = [[T::ZERO; 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                for k in 0..3 {
                    *e += d.rotation[i][k] * self.rotation[j][k];
                }
            }
        }
        let v = [m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]];
        // sin² θ and cos θ.
        let s2 = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / T::from_f64(4.0);
        let c = (m[0][0] + m[1][1] + m[2][2] - T::ONE) / T::TWO;
        // θ ≤ asin 0.1 (a tracking error): θ/(2 sin θ) = asin(s)/(2s) by its
        // series in s², no square root, atan2 or division.
        if c > T::ZERO && s2 <= T::from_f64(0.01) {
            let k = half_asin_ratio(s2);
            return [
                d.position[0] - self.position[0],
                d.position[1] - self.position[1],
                d.position[2] - self.position[2],
                k * v[0],
                k * v[1],
                k * v[2],
            ];
        }
        // θ/(2 sin θ) from z = tan²(θ/2) = sin²θ/(1 + cos θ)² for c ≥ 0, and
        // z = tan²((π − θ)/2) = sin²θ/(1 − cos θ)² for c < 0, both in [0, 1]
        // (clamped: a matrix that is not a rotation gives a finite number):
        // with a = atan(√z)/√z, k = a/(1 + c), or π/(2 sin θ) − a/(1 − c).
        // No atan2, one division on the chain, and the square root only for
        // the second, beside it.
        let s = s2.sqrt();
        let r = T::ONE / (T::ONE + c.abs());
        let z = s2 * r * r;
        let ar = crate::atan::atan_ratio(if z > T::ONE { T::ONE } else { z }) * r;
        // θ / (2 sin θ) → 1/2 as θ → 0; near π the axis comes from M + I.
        let k = if s > T::from_f64(1e-6) {
            if c >= T::ZERO {
                ar
            } else {
                T::PI / (s + s) - ar
            }
        } else if c > T::ZERO {
            T::from_f64(0.5)
        } else {
            return near_pi(&m, s, c, self, d);
        };
        [
            d.position[0] - self.position[0],
            d.position[1] - self.position[1],
            d.position[2] - self.position[2],
            k * v[0],
            k * v[1],
            k * v[2],
        ]
    }
}

/// `asin(s)/(2s)` from `u = s²`, `u ≤ 0.01`: the Maclaurin series
/// `Σ (2k)!/(4ᵏ (k!)² (2k+1)) uᵏ` to `u⁶`, halved (the rest is below
/// `2·10⁻¹⁶` relative at `u = 0.01`).
#[inline]
fn half_asin_ratio<T: Real>(u: T) -> T {
    const A: [f64; 7] = [
        0.5,
        1.0 / 12.0,
        3.0 / 80.0,
        5.0 / 224.0,
        35.0 / 2304.0,
        63.0 / 5632.0,
        231.0 / 26624.0,
    ];
    // Estrin's scheme: three levels of independent products instead of a
    // chain of six (the error is on the control step's critical path).
    let a = |i: usize| T::from_f64(A[i]);
    let u2 = u * u;
    let u4 = u2 * u2;
    let low = (a(0) + a(1) * u) + u2 * (a(2) + a(3) * u);
    let high = (a(4) + a(5) * u) + u2 * a(6);
    low + u4 * high
}

/// The rotation vector of M (θ ≈ π): the axis is the largest column of M + I.
#[cold]
#[inline(never)]
fn near_pi<T: Real>(m: &Matrix<T, 3, 3>, s: T, c: T, p: &Pose3<T>, d: &Pose3<T>) -> [T; 6] {
    let theta = s.atan2(c);
    let mut best = 0;
    for i in 1..3 {
        if m[i][i] > m[best][best] {
            best = i;
        }
    }
    let mut axis = [T::ZERO; 3];
    for (i, a) in axis.iter_mut().enumerate() {
        *a = m[i][best] + if i == best { T::ONE } else { T::ZERO };
    }
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let n = if n > T::ZERO { n } else { T::ONE };
    [
        d.position[0] - p.position[0],
        d.position[1] - p.position[1],
        d.position[2] - p.position[2],
        theta * axis[0] / n,
        theta * axis[1] / n,
        theta * axis[2] / n,
    ]
}

/// A generated mechanism: θ (N joints), θ_a (NA), θ_p (NP), r (R constraint
/// equations), twists of TW rows and NT task components. Implemented by the
/// `Model` type of every generated module.
pub trait Mechanism<
    T: Real,
    const N: usize,
    const NA: usize,
    const NP: usize,
    const R: usize,
    const TW: usize,
    const NT: usize,
>
{
    /// The task-frame posture: [`Pose2`] or [`Pose3`].
    type Pose: Posture<T, TW>;
    /// The module's name.
    const NAME: &'static str;
    /// Planar or spatial.
    const SPACE: Space;
    /// Joint names, in the order of θ.
    const JOINT_NAMES: [&'static str; N];
    /// Indices of θ_a in θ.
    const ACTIVE: [usize; NA];
    /// Indices of θ_p in θ.
    const PASSIVE: [usize; NP];
    /// The controlled twist rows.
    const TASK: [usize; NT];
    /// Joint limits, where the file gives them.
    const LIMITS: [Option<(f64, f64)>; N];
    /// Whether [`Self::inverse_jacobian`] is provided (a closed-form J̄⁻¹
    /// from the task pose): the control step then evaluates the pose alone
    /// first and J̄ only if it needs it.
    const INVERSE_JACOBIAN: bool = false;
    /// Whether every J̄ and C this implementation returns in `Ok`
    /// ([`Self::reduced_jacobian`], [`Self::consistency`] and the fused
    /// functions) has only finite entries, a non-finite one being
    /// `Err(Singular::non_finite())` instead: true of the generated code
    /// (generated-tests/tests/finite_results.rs). The control step then does
    /// not test them again; `false` (the default) makes it test them.
    const FINITE_JACOBIANS: bool = false;

    /// θ from θ_a and θ_p.
    fn joints(&self, active: &[T; NA], passive: &[T; NP]) -> [T; N];
    /// θ_a and θ_p from θ.
    fn split(&self, q: &[T; N]) -> ([T; NA], [T; NP]);
    /// The assembled home configuration.
    fn home(&self) -> [T; N];
    /// The task-frame pose (eq. 1).
    fn task_pose(&self, q: &[T; N]) -> Self::Pose;
    /// c(θ) (eq. 2).
    fn constraint_residual(&self, q: &[T; N]) -> [T; R];
    /// J̄ (eq. 8, or the general case).
    fn reduced_jacobian(&self, q: &[T; N]) -> Result<Matrix<T, TW, NA>, Singular<T>>;
    /// The task pose and J̄ together (eq. 1 and 8), sharing their terms: what
    /// a control step needs. The default calls the two functions.
    #[allow(clippy::type_complexity)]
    fn task_pose_and_reduced_jacobian(
        &self,
        q: &[T; N],
    ) -> Result<(Self::Pose, Matrix<T, TW, NA>), Singular<T>> {
        Ok((self.task_pose(q), self.reduced_jacobian(q)?))
    }
    /// C = (I − J_cp J_cp⁺) J_ca (zero when n_p = r).
    fn consistency(&self, q: &[T; N]) -> Result<Matrix<T, R, NA>, Singular<T>>;
    /// The task pose, J̄ and C together (eq. 1, 8 and the general case),
    /// sharing the forward kinematics and the J_cp solve: what a control
    /// step with consistency rows needs (generated where n_p < r). The
    /// default calls [`Self::task_pose_and_reduced_jacobian`] and
    /// [`Self::consistency`].
    #[allow(clippy::type_complexity)]
    fn task_pose_reduced_jacobian_and_consistency(
        &self,
        q: &[T; N],
    ) -> Result<(Self::Pose, Matrix<T, TW, NA>, Matrix<T, R, NA>), Singular<T>> {
        let (pose, jbar) = self.task_pose_and_reduced_jacobian(q)?;
        Ok((pose, jbar, self.consistency(q)?))
    }
    /// J_cp (for the actuator-singularity margin).
    fn passive_constraint_jacobian(&self, q: &[T; N]) -> Matrix<T, R, NP>;
    /// The actuator rates per platform twist (`NA`×`TW`; J̄⁻¹ when square)
    /// from the task pose in closed form, where the generated module has it
    /// (a parallel platform with one prismatic actuator per leg: rows
    /// `[u_iᵀ, ((R a_i) × u_i)ᵀ]`); `None` otherwise. The control law uses
    /// it instead of J̄ for a square platform ([`Self::INVERSE_JACOBIAN`]
    /// says whether it is provided).
    fn inverse_jacobian(&self, pose: &Self::Pose) -> Option<Matrix<T, NA, TW>> {
        let _ = pose;
        None
    }
    /// The passive joints from the active ones (eq. 2, 5, 7).
    fn solve_closure(
        &self,
        active: &[T; NA],
        warm_start: &[T; NP],
        options: &SolveOptions<T>,
    ) -> Result<ClosureSolution<T, NP>, SolveError<T>>;
}
