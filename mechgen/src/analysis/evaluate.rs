//! Numbers at one configuration, through the IR interpreter: the poses, c(θ),
//! J, J_c, J_m and their active/passive partitions (eq. 2–6, 22–24).

use super::dense::Dense;
use crate::ir::lower::LowerError;
use crate::ir::{Id, Kinematics, NodeMatrix, Tape};
use crate::model::Mechanism;

/// The interpreter of one mechanism: its kinematics and one tape per quantity.
#[derive(Clone, Debug)]
pub struct Evaluator {
    /// The IR of the kinematics (graph, poses and Jacobians as nodes).
    pub kinematics: Kinematics,
    /// Indices of the active joints θ_a in θ.
    pub active: Vec<usize>,
    /// Indices of the passive joints θ_p in θ.
    pub passive: Vec<usize>,
    /// Default values of the runtime parameters, by parameter index.
    pub params: Vec<f64>,
    poses: Vec<Tape>,
    residual: Tape,
    stacked: Tape,
    constraint: Tape,
    manipulator: Tape,
    coupled: Tape,
}

/// The kinematic quantities at one θ.
#[derive(Clone, Debug)]
pub struct Numbers {
    /// The joint values θ.
    pub q: Vec<f64>,
    /// Flat pose of every chain (see [`crate::ir::Pose::flat`]).
    pub poses: Vec<Vec<f64>>,
    /// c(θ), r × 1 (eq. 5).
    pub residual: Dense,
    /// The stacked Jacobian of the chains, (twist rows · chains) × n (eq. 2).
    pub stacked_jacobian: Dense,
    /// J_c = ∂c/∂θ, r × n (eq. 5).
    pub constraint_jacobian: Dense,
    /// J_m, the task frame's Jacobian, twist rows × n (eq. 3).
    pub manipulator_jacobian: Dense,
}

impl Evaluator {
    /// The interpreter of `m`, or why its kinematics cannot be built.
    pub fn new(m: &Mechanism) -> Result<Evaluator, LowerError> {
        let kinematics = Kinematics::build(m)?;
        let g = &kinematics.graph;
        let flat = |mat: &NodeMatrix| -> Vec<Id> { mat.iter().flatten().copied().collect() };
        Ok(Evaluator {
            active: m.active(),
            passive: m.passive(),
            params: m.parameters.iter().map(|p| p.value).collect(),
            poses: kinematics
                .chains
                .iter()
                .map(|c| Tape::new(g, &c.pose.flat()))
                .collect(),
            residual: Tape::new(g, &kinematics.residual),
            stacked: Tape::new(g, &flat(&kinematics.stacked_jacobian)),
            constraint: Tape::new(g, &flat(&kinematics.constraint_jacobian)),
            manipulator: Tape::new(g, &flat(&kinematics.manipulator_jacobian)),
            coupled: Tape::new(g, &kinematics.coupled),
            kinematics,
        })
    }

    pub(crate) fn joint_count(&self) -> usize {
        self.active.len() + self.passive.len()
    }

    /// c(θ) (eq. 5), with the default runtime parameters.
    pub fn residual(&self, q: &[f64]) -> Dense {
        Dense::column(self.residual.eval(q, &self.params))
    }

    /// J_c(θ), r × n (eq. 5).
    pub fn constraint_jacobian(&self, q: &[f64]) -> Dense {
        let r = self.kinematics.residual.len();
        Dense::from_row_slice(
            r,
            self.joint_count(),
            &self.constraint.eval(q, &self.params),
        )
    }

    /// The values of the coupled joints (`mimic:`) at θ = `q`, in the order
    /// of `Mechanism::coupled`.
    pub fn coupled(&self, q: &[f64]) -> Vec<f64> {
        self.coupled.eval(q, &self.params)
    }

    /// Every quantity at θ = `q`.
    pub fn at(&self, q: &[f64]) -> Numbers {
        let n = self.joint_count();
        let tw = self.kinematics.space.twist_dim();
        let rows = |t: &Tape, r: usize| Dense::from_row_slice(r, n, &t.eval(q, &self.params));
        Numbers {
            q: q.to_vec(),
            poses: self.poses.iter().map(|t| t.eval(q, &self.params)).collect(),
            residual: self.residual(q),
            stacked_jacobian: rows(&self.stacked, tw * self.kinematics.chains.len()),
            constraint_jacobian: self.constraint_jacobian(q),
            manipulator_jacobian: rows(&self.manipulator, tw),
        }
    }
}

/// The columns `cols` of `m`.
pub fn columns(m: &Dense, cols: &[usize]) -> Dense {
    m.columns(cols)
}

impl Numbers {
    /// J_ca, J_cp, J_ma, J_mp (eq. 5–6).
    pub fn partitions(&self, active: &[usize], passive: &[usize]) -> Partitions {
        Partitions {
            jca: columns(&self.constraint_jacobian, active),
            jcp: columns(&self.constraint_jacobian, passive),
            jma: columns(&self.manipulator_jacobian, active),
            jmp: columns(&self.manipulator_jacobian, passive),
        }
    }
}

/// The active/passive partitions of J_c and J_m (eq. 5–6).
#[derive(Clone, Debug)]
pub struct Partitions {
    /// J_ca, r × n_a.
    pub jca: Dense,
    /// J_cp, r × n_p.
    pub jcp: Dense,
    /// J_ma, twist rows × n_a.
    pub jma: Dense,
    /// J_mp, twist rows × n_p.
    pub jmp: Dense,
}
