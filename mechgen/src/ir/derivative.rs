//! Symbolic differentiation and substitution over the graph, for the
//! nonholonomic model: ∂P/∂θ of a tracking point, and the Lie brackets
//! [f, g] = (∂g/∂θ) f − (∂f/∂θ) g of the Frobenius test; and the rates of a
//! closed form's passive angles (through their [`Polar`] form).

use super::graph::{Graph, Id, Op, Polar};
use std::collections::HashMap;

/// ∂node/∂θ_joint, memoised per call (the graph folds zeros away).
pub fn derivative(g: &mut Graph, node: Id, joint: usize) -> Id {
    let mut memo = HashMap::new();
    diff(g, node, joint, &mut memo)
}

fn diff(g: &mut Graph, id: Id, j: usize, memo: &mut HashMap<Id, Id>) -> Id {
    if let Some(&d) = memo.get(&id) {
        return d;
    }
    // θ = atan2(y, x) + offset with a known norm r: θ' = (x y' − y x')/r² + offset'.
    if let Some(Polar {
        y,
        x,
        offset,
        norm: Some(r),
    }) = g.polar(id)
    {
        let (dy, dx, doff) = (
            diff(g, y, j, memo),
            diff(g, x, j, memo),
            diff(g, offset, j, memo),
        );
        let (a, b) = (g.mul(x, dy), g.mul(y, dx));
        let n = g.sub(a, b);
        let r2 = g.mul(r, r);
        // A constant r² (link lengths): a multiplication by its reciprocal.
        let q = if g.const_value(r2).is_some() {
            let one = g.one();
            let inv = g.div(one, r2);
            g.mul(n, inv)
        } else {
            g.div(n, r2)
        };
        let d = g.add(q, doff);
        memo.insert(id, d);
        return d;
    }
    let d = match g.op(id) {
        Op::Const(_) | Op::Param(_) | Op::Named(_) => g.zero(),
        Op::Joint(i) => g.constant(if i as usize == j { 1.0 } else { 0.0 }),
        Op::Add(a, b) => {
            let (da, db) = (diff(g, a, j, memo), diff(g, b, j, memo));
            g.add(da, db)
        }
        Op::Sub(a, b) => {
            let (da, db) = (diff(g, a, j, memo), diff(g, b, j, memo));
            g.sub(da, db)
        }
        Op::Mul(a, b) => {
            let (da, db) = (diff(g, a, j, memo), diff(g, b, j, memo));
            let (l, r) = (g.mul(da, b), g.mul(a, db));
            g.add(l, r)
        }
        // (1/b)' = −(1/b)² b': no second division.
        Op::Div(a, b) if g.value(a) == Some(1.0) => {
            let db = diff(g, b, j, memo);
            let t = g.mul(id, id);
            let t = g.mul(t, db);
            g.neg(t)
        }
        Op::Div(a, b) => {
            // (a/b)' = (a' − (a/b) b') / b
            let (da, db) = (diff(g, a, j, memo), diff(g, b, j, memo));
            let t = g.mul(id, db);
            let n = g.sub(da, t);
            g.div(n, b)
        }
        Op::Neg(a) => {
            let da = diff(g, a, j, memo);
            g.neg(da)
        }
        Op::Sin(a) => {
            let da = diff(g, a, j, memo);
            let c = g.cos(a);
            g.mul(c, da)
        }
        Op::Cos(a) => {
            let da = diff(g, a, j, memo);
            let s = g.sin(a);
            let t = g.mul(s, da);
            g.neg(t)
        }
        Op::Sqrt(a) => {
            // (√a)' = a' / (2 √a)
            let da = diff(g, a, j, memo);
            let two = g.constant(2.0);
            let den = g.mul(two, id);
            g.div(da, den)
        }
        Op::Atan2(y, x) => {
            // d atan2(y, x) = (x y' − y x') / (x² + y²)
            let (dy, dx) = (diff(g, y, j, memo), diff(g, x, j, memo));
            let (a, b) = (g.mul(x, dy), g.mul(y, dx));
            let n = g.sub(a, b);
            let (xx, yy) = (g.mul(x, x), g.mul(y, y));
            let den = g.add(xx, yy);
            g.div(n, den)
        }
    };
    memo.insert(id, d);
    d
}

/// The node rebuilt with every `Param(i)` replaced by `with(i)`.
pub fn substitute_params(g: &mut Graph, node: Id, with: &dyn Fn(&mut Graph, usize) -> Id) -> Id {
    let mut memo = HashMap::new();
    subst(g, node, with, &mut memo)
}

fn subst(
    g: &mut Graph,
    id: Id,
    with: &dyn Fn(&mut Graph, usize) -> Id,
    memo: &mut HashMap<Id, Id>,
) -> Id {
    if let Some(&d) = memo.get(&id) {
        return d;
    }
    let mut s = |g: &mut Graph, a: Id| subst(g, a, with, memo);
    let out = match g.op(id) {
        Op::Const(_) | Op::Joint(_) | Op::Named(_) => id,
        Op::Param(i) => with(g, i as usize),
        Op::Add(a, b) => {
            let (a, b) = (s(g, a), s(g, b));
            g.add(a, b)
        }
        Op::Sub(a, b) => {
            let (a, b) = (s(g, a), s(g, b));
            g.sub(a, b)
        }
        Op::Mul(a, b) => {
            let (a, b) = (s(g, a), s(g, b));
            g.mul(a, b)
        }
        Op::Div(a, b) => {
            let (a, b) = (s(g, a), s(g, b));
            g.div(a, b)
        }
        Op::Atan2(a, b) => {
            let (a, b) = (s(g, a), s(g, b));
            g.atan2(a, b)
        }
        Op::Neg(a) => {
            let a = s(g, a);
            g.neg(a)
        }
        Op::Sin(a) => {
            let a = s(g, a);
            g.sin(a)
        }
        Op::Cos(a) => {
            let a = s(g, a);
            g.cos(a)
        }
        Op::Sqrt(a) => {
            let a = s(g, a);
            g.sqrt(a)
        }
    };
    memo.insert(id, out);
    out
}
