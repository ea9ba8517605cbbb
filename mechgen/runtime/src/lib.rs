//! The `no_std` runtime of mechgen-generated kinematics.
//!
//! Generated code (and the controllers that use it) call this crate for the scalar
//! type, fixed-size linear algebra and the loop-closure solver of the method in
//! `paper.md` (Kinematic control of constrained robotic systems):
//!
//! * [`Real`]: the scalar trait (`f32`, `f64`), transcendentals through `libm`;
//! * [`trig`]: batched, vectorisable `sin_cos` over `[T; K]` (f32 in f32 arithmetic);
//! * [`atan`]: `atan(√z)/√z` on `[0, 1]` by one polynomial (the rotation error's angle);
//! * [`matrix`]: `Matrix<T, R, C> = [[T; C]; R]` (row-major) and small helpers;
//! * [`lu_solve`]: `J_cp⁻¹ J_ca` for `n_p = r` (eq. 7–8);
//! * [`lstsq_with_null`]: `J_cp⁺ J_ca` and `C = Q₂ᵀ J_ca` for `n_p < r`;
//! * [`svd()`], [`singular_values`]: singularity analysis (Sec. 2, 4.5, eq. 62);
//! * [`solve_closure`]: Newton on the closure `c(θ_a, θ_p) = 0` (eq. 5/7), on the
//!   warm start's assembly mode ([`same_branch`]);
//! * [`reduced_jacobian`], [`reduced_jacobian_lstsq`]: `J̄` (eq. 8).
//!
//! No allocation, no `unsafe` but the square root's SSE intrinsics on x86 (`real.rs`,
//! under the statically enabled feature they need: they keep the encoding of AVX
//! builds, where libm's inline `sqrtsd` made them 3× slower), and no panic on any
//! input: every index comes from a
//! loop bounded by an array length, every division is guarded, every loop is bounded,
//! and NaN input gives an error (or, for the plain helpers, NaN), never a hang.
//! Size mismatches (`P > R` in QR, `K ≠ R − P`, `K ≠ min(R, C)` in the SVD,
//! `NP > R` in the solver) are compile-time errors, raised when the function is
//! instantiated (`cargo build`/`test`; `cargo check` does not report them).
//! `scripts/check-no-panic.sh [TARGET]` verifies in the optimised IR of
//! `examples/no_panic_probe.rs` that no panic path is left.
//!
//! # How generated code uses it
//!
//! ```
//! use mechgen_runtime::{solve_closure, Matrix, PassiveJoints, Real, SolveOptions};
//!
//! /// A 2-link loop: the tip of links 1.0 and 0.7 (passive angles q) meets `p`.
//! fn closure<T: Real>(p: [T; 2], q: &[T; 2]) -> ([T; 2], Matrix<T, 2, 2>) {
//!     let (l1, l2) = (T::ONE, T::from_f64(0.7));
//!     let (s1, c1) = q[0].sin_cos();
//!     let (s12, c12) = (q[0] + q[1]).sin_cos();
//!     let c = [l1 * c1 + l2 * c12 - p[0], l1 * s1 + l2 * s12 - p[1]];
//!     let j = [[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]];
//!     (c, j)
//! }
//!
//! // Both passive joints are angles: wrapped to within π of the warm start.
//! let revolute = PassiveJoints::revolute([true, true]);
//! let sol = solve_closure(|q| closure([1.2, 0.5], q), &[0.2, 1.0], &revolute, &SolveOptions::default())
//!     .expect("reachable");
//! assert!(sol.residual <= 1e-12);
//! // The same source in f32:
//! let sol32 = solve_closure(|q| closure([1.2f32, 0.5], q), &[0.2, 1.0], &revolute, &SolveOptions::default());
//! assert!(sol32.is_ok());
//! ```

#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]
// Index loops `for i in 0..N` over const-generic arrays are the point: the bounds are
// provable, and the code mirrors the equations.
#![allow(clippy::needless_range_loop)]

pub mod atan;
pub mod block;
pub mod closed_form;
pub mod control;
pub mod error;
pub mod lu;
pub mod matrix;
pub mod mechanism;
pub mod newton;
pub mod pose;
pub mod qr;
pub mod real;
pub mod reduced;
pub mod svd;
pub mod trig;

pub use closed_form::{on_branch, Branch, OutsideWorkspace};
pub use error::MechanismError;
pub use lu::{determinant, determinant_slice, lu_solve, lu_solve_slice, rank_tolerance, Singular};
pub use matrix::{
    all_finite, all_finite_in, all_finite_rows, column, dot, identity, mat_add, mat_mul, mat_scale,
    mat_sub, mat_sub_mul, mat_vec, max_abs, norm, transpose, vec_max_abs, zeros, Matrix,
};
pub use mechanism::{Mechanism, Posture};
pub use newton::{
    same_branch, same_branch_slice, solve_closure, solve_closure_slice, solve_closure_with,
    solve_closure_with_invariant, ClosureSolution, NewtonWork, PassiveJoints, PassiveSlices,
    Reference, SliceSolution, SolveError, SolveOptions, DEFAULT_MAX_STEP, MAX_BACKTRACKS,
};
pub use pose::{Pose2, Pose3, Space};
pub use qr::{left_null_space, lstsq, lstsq_slice, lstsq_with_null};
pub use real::Real;
pub use reduced::{reduced_jacobian, reduced_jacobian_lstsq, ReducedJacobianError};
pub use svd::{
    condition, condition_from_singular_values, jacobi_in_place, manipulability,
    manipulability_from_singular_values, singular_values, singular_values_slice, svd, Svd,
    MAX_SWEEPS,
};
