//! The `mechgen` command and its simulator: `check`, `generate`, `eval`,
//! `simulate`, `singularities`, `draw` and `paper` over the generator library
//! (`mechgen`) and the runtime's control laws (`mechgen-runtime`).
//!
//! The generator library itself stays lean (no CLI parser, plotting or
//! dynamic linear algebra): a controller's `build.rs` compiles only that.

pub mod cli;
pub mod sim;
