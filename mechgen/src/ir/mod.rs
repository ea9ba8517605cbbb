//! The symbolic IR: an expression graph over the joint variables and runtime
//! parameters ([`Graph`], node ids [`Id`]), the kinematics built in it
//! ([`Kinematics`]), and its numeric interpreter ([`Tape`]). Public are the
//! types the interpreter's users hold; building and lowering stay inside.

pub(crate) mod bounds;
pub(crate) mod derivative;
pub(crate) mod frames;
pub(crate) mod graph;
pub(crate) mod interp;
pub(crate) mod kinematics;
pub(crate) mod lower;
pub(crate) mod nonholonomic;
pub(crate) mod opcount;
pub(crate) mod rebuild;

pub(crate) use graph::Op;
pub use graph::{Graph, Id};
pub use interp::Tape;
pub use kinematics::{ChainKinematics, Kinematics, NodeMatrix, Pose};
