//! Singularity measures at one configuration (Sec. 2, 3.1, 4.5): the rank of
//! J_c, the actuator-singularity margin σ_min(J_cp), the singular values of the
//! task rows of J̄ (end-effector singularity), manipulability √det(J̄ J̄ᵀ) and
//! the condition number.

use super::dense::Dense;
use super::evaluate::Partitions;
use super::reduced::Reduced;

/// The singularity margins at one configuration: actuator singularity (σ_min(J_cp)) and end-effector singularity (the singular values of J̄_task).
#[derive(Clone, Debug, PartialEq)]
pub struct Margins {
    /// Numerical rank of J_c.
    pub constraint_rank: usize,
    /// σ_min(J_cp); `None` when there are no passive joints.
    pub jcp_sigma_min: Option<f64>,
    /// Singular values of J̄_task, descending; empty when J̄ does not exist.
    pub jbar_singular_values: Vec<f64>,
    /// Π σ_i = √det(J̄_task J̄_taskᵀ).
    pub manipulability: f64,
    /// σ_max / σ_min of J̄_task; infinite at a singularity.
    pub condition: f64,
}

/// The singular values, descending.
pub fn singular_values(m: &Dense) -> Vec<f64> {
    m.singular_values()
}

/// The numerical rank: the singular values above the one rank tolerance,
/// `max(rows, cols)·ε·σ_max` ([`mechgen_runtime::rank_tolerance`], as the
/// runtime's `Svd::rank`).
pub(crate) fn rank(m: &Dense) -> usize {
    let sv = singular_values(m);
    let top = sv.first().copied().unwrap_or(0.0);
    let tol = mechgen_runtime::rank_tolerance(m.nrows().max(m.ncols()), top);
    sv.iter().filter(|&&s| s > tol).count()
}

/// The task rows of J̄.
pub fn task_rows(jbar: &Dense, task: &[usize]) -> Dense {
    jbar.rows(task)
}

/// The margins from J_c, the partitions and J̄ (if it exists), for the task rows `task`.
pub fn margins(jc: &Dense, p: &Partitions, reduced: Option<&Reduced>, task: &[usize]) -> Margins {
    let jcp_sigma_min = (p.jcp.ncols() > 0).then(|| {
        if p.jcp.ncols() > p.jcp.nrows() {
            0.0
        } else {
            singular_values(&p.jcp).last().copied().unwrap_or(0.0)
        }
    });
    let sv = reduced
        .map(|r| singular_values(&task_rows(&r.jbar, task)))
        .unwrap_or_default();
    // A wide J̄_task (redundant) has n_t singular values; a tall one has n_a,
    // and then J̄ J̄ᵀ is rank deficient: manipulability is Π σ_i either way.
    let manipulability = if sv.is_empty() {
        0.0
    } else {
        sv.iter().product()
    };
    let condition = match (sv.first(), sv.last()) {
        (Some(&max), Some(&min)) if min > 0.0 => max / min,
        _ => f64::INFINITY,
    };
    Margins {
        constraint_rank: rank(jc),
        jcp_sigma_min,
        jbar_singular_values: sv,
        manipulability,
        condition,
    }
}
