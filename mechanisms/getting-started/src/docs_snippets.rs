//! The Rust snippets of `docs/` that are not part of a build (wheeled robots,
//! a URDF build script), compiled here as doctests so they cannot rot
//! (`tests/snippets.rs` finds each of them, line for line).
//!
//! `docs/nonholonomic.md`, the generated API of a wheeled robot:
//!
//! ```
//! use mechanisms::car_like as car;
//! let q = car::home::<f64>();
//! let a = car::pfaffian(&q);              // A(θ), N_ROWS × N
//! let at = car::annihilator(&q);          // Ã(θ), N × N_INPUTS, A Ã = 0
//! let qdot = car::velocity(&q, &[1.0, 0.1]);     // θ̇ = Ã(θ) u (eq. 63)
//! let psi = car::wheel_speeds(&q, &[1.0, 0.1]);  // wheel spin rates
//! let p = car::tracking_point(&q);
//! let d = car::tracking_jacobian(&q);     // ∂P/∂θ Ã, 2 × N_INPUTS
//! let x = car::task_pose(&q);             // [x, y, phi] of the task frame
//! let jt = car::task_jacobian(&q);        // ∂(task pose)/∂θ Ã, 3 × N_INPUTS
//! # let a_at = mechgen_runtime::mat_mul(&a, &at);
//! # assert!(a_at.iter().flatten().all(|v| v.abs() < 1e-12));
//! # assert_eq!(qdot, mechgen_runtime::mat_vec(&at, &[1.0, 0.1]));
//! # let _ = (psi, p, d, x, jt);
//! ```
//!
//! `docs/urdf.md`, generating from a URDF in `build.rs` (compiled, not run:
//! it needs a build script's `OUT_DIR` and the robot files):
//!
//! ```no_run
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use mechgen::UrdfOptions;
//! let options = UrdfOptions { tips: vec!["tool0".into()], ..Default::default() };
//! mechgen::Builder::new()
//!     .urdf("robots/ur5_robot.urdf", options)        // module `ur5`, named after the robot
//!     .mechanism("robots/baxter_grasp.yaml")         // a file importing a URDF, with closures
//!     .compile()?;
//! # Ok(())
//! # }
//! ```
