//! Numeric analysis through the IR interpreter: evaluation at a configuration,
//! the reduced Jacobian, assembly at home and singularity margins.

pub mod assembly;
pub mod assur;
pub mod continuation;
pub mod dense;
pub mod evaluate;
pub mod legs;
pub mod lints;
pub mod nonholonomic;
pub mod platform;
pub mod reduced;
pub mod singularity;

pub use assembly::{assemble, close_all_joints, solve_passive, Assembly, AssemblyError};
pub use dense::Dense;
pub use evaluate::{Evaluator, Numbers, Partitions};
pub use reduced::{reduced_jacobian, Reduced, SingularJcp};
pub use singularity::{margins, Margins};

use crate::model::Mechanism;

/// Everything known about a mechanism at one configuration.
#[derive(Clone, Debug)]
pub struct Configuration {
    pub numbers: Numbers,
    pub partitions: Partitions,
    pub reduced: Result<Reduced, SingularJcp>,
    pub margins: Margins,
}

pub fn configuration(ev: &Evaluator, m: &Mechanism, q: &[f64]) -> Configuration {
    let numbers = ev.at(q);
    let partitions = numbers.partitions(&ev.active, &ev.passive);
    let reduced = reduced_jacobian(&partitions);
    let margins = margins(
        &numbers.constraint_jacobian,
        &partitions,
        reduced.as_ref().ok(),
        &m.task,
    );
    Configuration {
        numbers,
        partitions,
        reduced,
        margins,
    }
}

/// For each constraint row, the index of its closure.
pub fn closure_of_rows(m: &Mechanism) -> Vec<usize> {
    m.closures
        .iter()
        .enumerate()
        .flat_map(|(i, c)| std::iter::repeat_n(i, c.equations(m.space)))
        .collect()
}
