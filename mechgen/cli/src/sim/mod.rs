//! Simulation of the kinematic control laws through the interpreter (any
//! YAML file): references, the integrator, CSV output, plots, drawings, the
//! singularity scan and the paper's Section 6.
//!
//! The control law itself is `mechgen_runtime::control` (the same code the
//! generated modules use); [`model`] only feeds it the interpreter's numbers.

pub mod csv;
pub mod draw;
pub mod mobile;
pub mod model;
pub mod paper;
pub mod plot;
pub mod reference;
pub mod run;
pub mod scan;
pub mod spatial_draw;

pub use model::{ControlConfig, Objectives, SimModel};
pub use reference::{Reference, Signal};
pub use run::{decay_rate, simulate, Method, Run, Sample, SimConfig};
