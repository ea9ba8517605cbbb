//! Kinematic control of constrained mechanisms (paper Sec. 2–4, eq. 9, 26,
//! 46, 59–62), written once:
//!
//! * [`law`]: the numeric core over slices with caller-provided storage and
//!   sizes as arguments (no allocation): the damped, constrained least-squares
//!   step `θ̇_a = G⁺[ẋ_d + K e; 0] + (I − G⁺G) ū` (which is `J̄⁻¹(K e + ẋ_d)`
//!   for a square task Jacobian), its damping rule and rate saturation, and the
//!   joint-limit step scaling;
//! * [`objective`]: the objectives of eq. (61) and their gradients;
//! * [`generic`]: the const-generic wrapper over any generated
//!   [`Mechanism`](crate::Mechanism) (embedded use, `f32` or `f64`);
//! * [`linalg`]: the slice linear algebra (symmetric Jacobi eigen-solver);
//! * `direct`, `projected`: the step without eigen-decompositions (`C = 0`;
//!   `C ≠ 0` through a QR of `Cᵀ`); `fixed`: both with const-generic sizes
//!   and the projector on `null C` instead of a QR (what [`Controller`] takes);
//!   `inverse`: a square parallel robot's step from its closed-form inverse
//!   Jacobian;
//! * [`sigma`]: σ_min by warm-started inverse iteration, and the state kept
//!   between steps ([`SigmaWarm`]);
//! * [`tracking`]: nonholonomic robots (Sec. 5): input–output linearisation
//!   of a point off the axle (De Luca, Oriolo & Samson 1998).
//!
//! The `mechgen simulate` command feeds the interpreter's numbers into the
//! same [`law::constrained_step`].

mod direct;
mod fixed;
pub mod generic;
mod inverse;
pub mod law;
pub mod linalg;
pub mod objective;
mod projected;
pub mod sigma;
pub mod tracking;

pub use generic::{euler_step, ControlError, Controller, Objectives, Origin, Output};
pub use law::{
    constrained_step, constrained_step_warm, damping_squared, limit_scale, null_basis, scratch_len,
    DlsParams, Status, Work,
};
pub use sigma::{SigmaCounts, SigmaWarm, WarmSlices};
