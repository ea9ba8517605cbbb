//! The symbolic IR: an expression graph over the joint variables and runtime
//! parameters ([`graph`]), the kinematics built in it ([`kinematics`]), and its
//! numeric interpreter ([`interp`]).

pub mod derivative;
pub mod frames;
pub mod graph;
pub mod interp;
pub mod kinematics;
pub mod lower;
pub mod nonholonomic;
pub mod opcount;

pub use graph::{Graph, Id, Op};
pub use interp::Tape;
pub use kinematics::{Kinematics, NodeMatrix, Pose};
