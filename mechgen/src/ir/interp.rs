//! The interpreter: evaluates graph nodes numerically in f64. `mechgen check`,
//! `mechgen eval` and the tests use it as the reference for the generated code
//! — one definition of the kinematics, two back ends.

use super::graph::{Graph, Id, Op};

/// A compiled list of outputs: the reachable nodes in topological order, with
/// operands renumbered to slots of a scratch buffer.
#[derive(Clone, Debug)]
pub struct Tape {
    ops: Vec<Op>,
    outputs: Vec<u32>,
}

impl Tape {
    /// A tape evaluating the nodes `outputs` of `graph` (and what they need), in graph order.
    pub fn new(graph: &Graph, outputs: &[Id]) -> Tape {
        let order = graph.reachable(outputs);
        let mut slot = vec![u32::MAX; graph.len()];
        for (k, id) in order.iter().enumerate() {
            slot[id.index()] = k as u32;
        }
        let s = |id: Id| Id(slot[id.index()]);
        let ops = order
            .iter()
            .map(|&id| match graph.op(id) {
                op @ (Op::Const(_) | Op::Joint(_) | Op::Param(_)) => op,
                Op::Named(_) => Op::Const(graph.const_value(id).unwrap_or(f64::NAN).to_bits()),
                Op::Add(a, b) => Op::Add(s(a), s(b)),
                Op::Sub(a, b) => Op::Sub(s(a), s(b)),
                Op::Mul(a, b) => Op::Mul(s(a), s(b)),
                Op::Div(a, b) => Op::Div(s(a), s(b)),
                Op::Atan2(a, b) => Op::Atan2(s(a), s(b)),
                Op::Neg(a) => Op::Neg(s(a)),
                Op::Sin(a) => Op::Sin(s(a)),
                Op::Cos(a) => Op::Cos(s(a)),
                Op::Sqrt(a) => Op::Sqrt(s(a)),
            })
            .collect();
        let outputs = outputs.iter().map(|&id| slot[id.index()]).collect();
        Tape { ops, outputs }
    }

    /// Evaluate at joint values `q` and runtime parameters `params`; the
    /// outputs are written to `out` (cleared first). `scratch` is reused.
    pub fn eval_into(&self, q: &[f64], params: &[f64], scratch: &mut Vec<f64>, out: &mut Vec<f64>) {
        scratch.clear();
        for op in &self.ops {
            let v = |id: Id| scratch[id.index()];
            let value = match *op {
                Op::Const(bits) => f64::from_bits(bits),
                // `Tape::new` turns named constants into literals
                Op::Named(_) => f64::NAN,
                Op::Joint(i) => q[i as usize],
                Op::Param(i) => params[i as usize],
                Op::Add(a, b) => v(a) + v(b),
                Op::Sub(a, b) => v(a) - v(b),
                Op::Mul(a, b) => v(a) * v(b),
                Op::Div(a, b) => v(a) / v(b),
                Op::Atan2(a, b) => v(a).atan2(v(b)),
                Op::Neg(a) => -v(a),
                Op::Sin(a) => v(a).sin(),
                Op::Cos(a) => v(a).cos(),
                Op::Sqrt(a) => v(a).sqrt(),
            };
            scratch.push(value);
        }
        out.clear();
        out.extend(self.outputs.iter().map(|&k| scratch[k as usize]));
    }

    /// The outputs at joint values `q` and runtime parameters `params`.
    pub fn eval(&self, q: &[f64], params: &[f64]) -> Vec<f64> {
        let mut scratch = Vec::with_capacity(self.ops.len());
        let mut out = Vec::with_capacity(self.outputs.len());
        self.eval_into(q, params, &mut scratch, &mut out);
        out
    }
}
