//! The mechgen interpreter on the same IR: one [`Tape`] per function over the
//! outputs the generated function returns (built from the `Evaluator`'s
//! kinematics), evaluated with reused scratch buffers, and nalgebra for the
//! solves (LU when n_p = r, QR when n_p < r), as `mechgen eval` does.

use mechgen::analysis::Evaluator;
use mechgen::ir::{Id, NodeMatrix, Tape};
use mechgen::model::Mechanism;
use nalgebra::{DMatrix, DVector};

pub struct Interpreter {
    pub ev: Evaluator,
    params: Vec<f64>,
    poses: Tape,
    stacked: Tape,
    partitions: Tape,
    step: Tape,
    pub n: usize,
    pub na: usize,
    pub np: usize,
    pub r: usize,
    pub tw: usize,
    scratch: Vec<f64>,
    out: Vec<f64>,
}

fn flat(m: &NodeMatrix) -> Vec<Id> {
    m.iter().flatten().copied().collect()
}

fn cols(m: &NodeMatrix, c: &[usize]) -> Vec<Id> {
    m.iter().flat_map(|row| c.iter().map(|&j| row[j])).collect()
}

impl Interpreter {
    pub fn new(m: &Mechanism) -> Interpreter {
        let ev = Evaluator::new(m).expect("lowers");
        let k = &ev.kinematics;
        let g = &k.graph;
        let (active, passive) = (m.active(), m.passive());
        let poses: Vec<Id> = k.chains.iter().flat_map(|c| c.pose.flat()).collect();
        let mut parts = cols(&k.constraint_jacobian, &active);
        parts.extend(cols(&k.constraint_jacobian, &passive));
        parts.extend(cols(&k.manipulator_jacobian, &active));
        parts.extend(cols(&k.manipulator_jacobian, &passive));
        let mut step = k.residual.clone();
        step.extend(cols(&k.constraint_jacobian, &passive));
        Interpreter {
            params: m.parameters.iter().map(|p| p.value).collect(),
            poses: Tape::new(g, &poses),
            stacked: Tape::new(g, &flat(&k.stacked_jacobian)),
            partitions: Tape::new(g, &parts),
            step: Tape::new(g, &step),
            n: m.joints.len(),
            na: active.len(),
            np: passive.len(),
            r: k.residual.len(),
            tw: m.space.twist_dim(),
            scratch: Vec::new(),
            out: Vec::new(),
            ev,
        }
    }

    /// All chain poses, flat (`[x, y, phi]` or `[p; rows of R]` per chain).
    pub fn chain_poses(&mut self, q: &[f64]) -> &[f64] {
        self.poses
            .eval_into(q, &self.params, &mut self.scratch, &mut self.out);
        &self.out
    }

    /// The stacked Jacobian, row-major.
    pub fn stacked_jacobian(&mut self, q: &[f64]) -> &[f64] {
        self.stacked
            .eval_into(q, &self.params, &mut self.scratch, &mut self.out);
        &self.out
    }

    /// J̄ (eq. 8, or the general case), `None` where J_cp is singular.
    pub fn reduced_jacobian(&mut self, q: &[f64]) -> Option<DMatrix<f64>> {
        self.partitions
            .eval_into(q, &self.params, &mut self.scratch, &mut self.out);
        let (na, np, r, tw) = (self.na, self.np, self.r, self.tw);
        let o = &self.out;
        let (a, b, c) = (r * na, r * na + r * np, r * na + r * np + tw * na);
        let jma = DMatrix::from_row_slice(tw, na, &o[b..c]);
        if np == 0 {
            return Some(jma);
        }
        let jca = DMatrix::from_row_slice(r, na, &o[..a]);
        let jcp = DMatrix::from_row_slice(r, np, &o[a..b]);
        let jmp = DMatrix::from_row_slice(tw, np, &o[c..]);
        crate::jbar::reduced_jacobian(&jca, jcp, jma, &jmp)
    }

    /// Newton on the closure from the passive values of `q` (the step tape:
    /// c and J_cp together), LU steps (QR when n_p < r).
    pub fn solve_closure(
        &mut self,
        q: &[f64],
        tol: f64,
        max_iter: usize,
    ) -> Option<(Vec<f64>, usize)> {
        let mut q = q.to_vec();
        let passive = self.ev.passive.clone();
        let (r, np) = (self.r, self.np);
        for it in 0..max_iter {
            self.step
                .eval_into(&q, &self.params, &mut self.scratch, &mut self.out);
            let c = DVector::from_column_slice(&self.out[..r]);
            if c.norm() <= tol {
                return Some((q, it));
            }
            let jcp = DMatrix::from_row_slice(r, np, &self.out[r..]);
            let step = crate::jbar::newton_step(jcp, c)?;
            for (k, &p) in passive.iter().enumerate() {
                q[p] += step[k];
            }
        }
        None
    }
}
