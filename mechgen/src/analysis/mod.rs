//! Numeric analysis through the IR interpreter: evaluation at a configuration,
//! the reduced Jacobian, assembly at home and singularity margins.

pub(crate) mod assembly;
pub(crate) mod assur;
pub(crate) mod continuation;
pub(crate) mod dense;
pub(crate) mod evaluate;
pub(crate) mod idle;
pub(crate) mod legs;
pub(crate) mod lints;
pub(crate) mod loops;
pub(crate) mod mixed;
pub(crate) mod mounting;
pub(crate) mod nonholonomic;
pub(crate) mod over_actuated;
pub(crate) mod paden_kahan;
pub(crate) mod platform;
pub(crate) mod reduced;
pub(crate) mod revolute_legs;
pub(crate) mod rows;
pub(crate) mod singular_home;
pub(crate) mod singularity;
pub(crate) mod structure;

pub use assembly::{assemble, close_all_joints, solve_passive, Assembly, AssemblyError, ASSEMBLED};
pub use continuation::{
    continue_to, home_moved, passive_jacobian, solve_on_branch, Failure, Passive, Reached, Stopped,
    MAX_ITERATIONS as BRANCH_MAX_ITERATIONS,
};
pub use dense::Dense;
pub use evaluate::{columns, Evaluator, Numbers, Partitions};
pub use legs::{recognise as platform_legs, Leg, Legs};
pub use lints::{lints, warnings};
pub use loops::loops_text;
pub use mounting::{mount, MountError, Mounted};
pub use over_actuated::joints_to_free;
pub use reduced::{reduced_jacobian, Reduced, SingularJcp};
pub use rows::{closure_rows, ClosureRows, LoopShape, RowReport};
pub use singular_home::{home_singularity, HomeSingularity, SINGULAR_HOME};
pub use singularity::{margins, singular_values, task_rows, Margins};

use crate::model::Mechanism;

/// Everything known about a mechanism at one configuration.
#[derive(Clone, Debug)]
pub struct Configuration {
    /// Poses, c(θ) and the Jacobians.
    pub numbers: Numbers,
    /// J_ca, J_cp, J_ma, J_mp.
    pub partitions: Partitions,
    /// J̄ (eq. 8), or σ_min(J_cp) where J_cp is singular.
    pub reduced: Result<Reduced, SingularJcp>,
    /// The singularity margins.
    pub margins: Margins,
}

/// Everything about `m` at θ = `q`.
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
