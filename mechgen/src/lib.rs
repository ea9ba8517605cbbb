//! mechgen: a compiler for constrained robot mechanisms.
//!
//! A mechanism file (YAML: chains of revolute and prismatic joints, active or
//! passive, and the loop closures where chains meet) is read by
//! [`parse_mechanism`] or [`load_mechanism`] into a checked
//! [`model::Mechanism`]; [`prepare`] computes what every back end needs
//! (mobility, the IR and its interpreter, the home assembled, the singularity
//! margins there); [`generate`] writes the monomorphized, allocation-free,
//! `no_std` Rust module of it, and [`Builder`] does all of this from a
//! `build.rs`. URDF robots come in through [`import_urdf`] (or
//! [`Builder::urdf`]), wheeled robots through [`mobile`].
//!
//! Public modules:
//! - [`model`]: the mechanism as the front end read it (read-only types);
//! - [`analysis`]: the numeric analysis through the IR interpreter
//!   (evaluation, J̄ of eq. 8, assembly, branch continuation, margins, lints),
//!   used by `mechgen check`, `eval` and `simulate`;
//! - [`ir`]: the few IR types the interpreter's users hold (node ids, tapes);
//! - [`mobile`]: wheeled mobile robots (Pfaffian constraints, eq. 33–36).
//!
//! Every problem in a file is a [`Diagnostic`] with `file:line:column`, a
//! snippet and a hint; [`Diagnostics`] collects several.
//!
//! The code that runs on a controller lives apart, in `mechgen-runtime`.
#![deny(missing_docs)]

pub mod analysis;
mod codegen;
mod errors;
mod frontend;
mod import;
#[cfg(test)]
mod internal_tests;
pub mod ir;
pub mod mobile;
pub mod model;
mod prepare;
mod value;

pub use codegen::builder::{write_if_changed, BuildError};
pub use codegen::{
    generate, generate_tokens, generate_with, Builder, GenerateError, Generated, Settings,
    SettingsError, Trig,
};
pub use frontend::diagnostic::{source_lines, Diagnostic, Diagnostics, Span, Warnings};
pub use frontend::{load_mechanism, parse_mechanism, parse_mechanism_in};
pub use import::{
    import_mjcf, import_urdf, import_urdf_with_notes, Imported, MjcfOptions, UrdfOptions,
};
pub use prepare::{prepare, Prepared};
pub use value::{did_you_mean, read_value, read_value_over, ValueError};
