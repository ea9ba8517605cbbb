//! Numbers at one configuration, through the IR interpreter: the poses, c(θ),
//! J, J_c, J_m and their active/passive partitions (eq. 2–6, 22–24).

use super::dense::Dense;
use crate::ir::lower::LowerError;
use crate::ir::{Id, Kinematics, NodeMatrix, Tape};
use crate::model::Mechanism;

/// The interpreter of one mechanism: its kinematics and one tape per quantity.
#[derive(Clone, Debug)]
pub struct Evaluator {
    pub kinematics: Kinematics,
    pub active: Vec<usize>,
    pub passive: Vec<usize>,
    /// Default values of the runtime parameters, by parameter index.
    pub params: Vec<f64>,
    poses: Vec<Tape>,
    residual: Tape,
    stacked: Tape,
    constraint: Tape,
    manipulator: Tape,
}

/// The kinematic quantities at one θ.
#[derive(Clone, Debug)]
pub struct Numbers {
    pub q: Vec<f64>,
    /// Flat pose of every chain (see [`crate::ir::Pose::flat`]).
    pub poses: Vec<Vec<f64>>,
    pub residual: Dense,
    pub stacked_jacobian: Dense,
    pub constraint_jacobian: Dense,
    pub manipulator_jacobian: Dense,
}

impl Evaluator {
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
            kinematics,
        })
    }

    pub fn joint_count(&self) -> usize {
        self.active.len() + self.passive.len()
    }

    pub fn residual(&self, q: &[f64]) -> Dense {
        Dense::column(self.residual.eval(q, &self.params))
    }

    pub fn constraint_jacobian(&self, q: &[f64]) -> Dense {
        let r = self.kinematics.residual.len();
        Dense::from_row_slice(
            r,
            self.joint_count(),
            &self.constraint.eval(q, &self.params),
        )
    }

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

#[derive(Clone, Debug)]
pub struct Partitions {
    pub jca: Dense,
    pub jcp: Dense,
    pub jma: Dense,
    pub jmp: Dense,
}
