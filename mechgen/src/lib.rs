//! mechgen: a compiler for constrained robot mechanisms.
//!
//! The pipeline, one folder a stage:
//! - [`frontend`]: the YAML format read into a checked [`model::Mechanism`], with
//!   `file:line:column` diagnostics;
//! - [`model`]: the mechanism model and its analysis (mobility, class, assembly
//!   at home, singularity margins);
//! - [`ir`]: the symbolic IR of the kinematics (hash-consed expression graph) and
//!   its interpreter;
//! - [`import`]: URDF robots written as mechanism files;
//! - [`codegen`]: Rust source from the IR, and the `build.rs` facade.
//!
//! The code that runs on a controller lives apart, in `mechgen-runtime`.

pub mod analysis;
pub mod codegen;
pub mod errors;
pub mod frontend;
pub mod import;
pub mod ir;
pub mod model;
pub mod prepare;

pub use codegen::{generate, generate_with, Builder, Settings, Trig};
pub use prepare::{prepare, Prepared};
