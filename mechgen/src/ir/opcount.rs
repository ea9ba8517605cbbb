//! Operation counts of a set of outputs, as printed in generated headers.

use super::graph::{Graph, Id, Op};
use std::fmt;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    pub add: usize,
    pub mul: usize,
    pub div: usize,
    /// sin/cos pairs of one argument count once, as one `sin_cos`.
    pub sin_cos: usize,
    pub sqrt: usize,
    pub atan2: usize,
}

impl OpCount {
    /// Count the operations needed for `outputs` (negations are free: they
    /// fold into the adds and multiplies that use them).
    pub fn of(graph: &Graph, outputs: &[Id]) -> OpCount {
        let mut c = OpCount::default();
        let nodes = graph.reachable(outputs);
        let mut trig_args: Vec<Id> = Vec::new();
        for id in nodes {
            match graph.op(id) {
                Op::Add(..) | Op::Sub(..) => c.add += 1,
                Op::Mul(..) => c.mul += 1,
                Op::Div(..) => c.div += 1,
                Op::Sqrt(_) => c.sqrt += 1,
                Op::Atan2(..) => c.atan2 += 1,
                Op::Sin(a) | Op::Cos(a) => trig_args.push(a),
                Op::Const(_) | Op::Joint(_) | Op::Param(_) | Op::Named(_) | Op::Neg(_) => {}
            }
        }
        trig_args.sort();
        trig_args.dedup();
        c.sin_cos = trig_args.len();
        c
    }

    /// The runtime's `lu_solve` of an n×n system with m right sides, dense
    /// (partial pivoting; comparisons not counted).
    pub fn lu_solve(n: usize, m: usize) -> OpCount {
        let s1 = n * n.saturating_sub(1) / 2; // Σ (n − k − 1)
        let s2 = n.saturating_sub(1) * n * (2 * n).saturating_sub(1) / 6; // Σ (n − k − 1)²
        OpCount {
            add: s2 + 2 * m * s1,
            mul: s1 + s2 + 2 * m * s1,
            div: n + n * m,
            ..Default::default()
        }
    }

    /// a − b·c with b r×k and c k×n (the J_ma − J_mp X step).
    pub fn sub_mul(r: usize, k: usize, n: usize) -> OpCount {
        OpCount {
            add: r * k * n,
            mul: r * k * n,
            ..Default::default()
        }
    }

    /// The runtime's Householder least squares of an r×p system with m right
    /// sides (an estimate: reflections applied to the remaining columns).
    pub fn lstsq(r: usize, p: usize, m: usize) -> OpCount {
        let mut c = OpCount::default();
        for k in 0..p {
            let len = r - k;
            let cols = p - k - 1 + m;
            c.add += len + 2 * len * cols;
            c.mul += len + 2 * len * cols;
            c.sqrt += 1;
            c.div += 1;
        }
        // back substitution
        c.add += m * p * p.saturating_sub(1) / 2;
        c.mul += m * p * p.saturating_sub(1) / 2;
        c.div += m * p;
        c
    }

    /// What `self` needs beyond `o`, entry by entry.
    pub fn saturating_sub(self, o: OpCount) -> OpCount {
        OpCount {
            add: self.add.saturating_sub(o.add),
            mul: self.mul.saturating_sub(o.mul),
            div: self.div.saturating_sub(o.div),
            sin_cos: self.sin_cos.saturating_sub(o.sin_cos),
            sqrt: self.sqrt.saturating_sub(o.sqrt),
            atan2: self.atan2.saturating_sub(o.atan2),
        }
    }

    pub fn plus(self, o: OpCount) -> OpCount {
        OpCount {
            add: self.add + o.add,
            mul: self.mul + o.mul,
            div: self.div + o.div,
            sin_cos: self.sin_cos + o.sin_cos,
            sqrt: self.sqrt + o.sqrt,
            atan2: self.atan2 + o.atan2,
        }
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} add, {} mul, {} div, {} sin_cos, {} sqrt, {} atan2",
            self.add, self.mul, self.div, self.sin_cos, self.sqrt, self.atan2
        )
    }
}
