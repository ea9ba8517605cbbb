//! Nodes of one graph rebuilt in another, with the joints replaced, and the
//! sines and cosines of angles that a closed form gives as atan2(y, x) +
//! offset taken from y and x (sin = y/r, cos = x/r rotated by the offset, r
//! the norm its builder knows, [`Polar`]) and the angle-sum formulas,
//! instead of computed again: the closed-form pose and J̄ reuse the vectors of
//! the closed form's intersections.

use super::graph::{ConstDef, Graph, Id, Op, Polar};
use std::collections::HashMap;

/// Rebuilds nodes of `src` in `dst`: `Joint(j)` becomes `joint(dst, j)`,
/// named constants keep their definitions, the rest is built again through
/// the folding constructors (sin and cos by [`sin_cos`]). One memo per source
/// graph, so that every node is rebuilt once.
pub struct Rebuild<'a> {
    src: &'a Graph,
    joint: &'a dyn Fn(&mut Graph, usize) -> Id,
    memo: HashMap<Id, Id>,
    trig: HashMap<Id, (Id, Id)>,
}

impl<'a> Rebuild<'a> {
    pub fn new(src: &'a Graph, joint: &'a dyn Fn(&mut Graph, usize) -> Id) -> Self {
        Rebuild {
            src,
            joint,
            memo: HashMap::new(),
            trig: HashMap::new(),
        }
    }

    /// `id` of the source graph, in `dst`.
    pub fn node(&mut self, dst: &mut Graph, id: Id) -> Id {
        if let Some(&d) = self.memo.get(&id) {
            return d;
        }
        let out = match self.src.op(id) {
            Op::Const(bits) => dst.constant(f64::from_bits(bits)),
            Op::Joint(j) => (self.joint)(dst, j as usize),
            Op::Param(i) => dst.param(i as usize),
            Op::Named(k) => self.named(dst, k),
            Op::Add(a, b) => {
                let (a, b) = (self.node(dst, a), self.node(dst, b));
                dst.add(a, b)
            }
            Op::Sub(a, b) => {
                let (a, b) = (self.node(dst, a), self.node(dst, b));
                dst.sub(a, b)
            }
            Op::Mul(a, b) => {
                let (a, b) = (self.node(dst, a), self.node(dst, b));
                dst.mul(a, b)
            }
            Op::Div(a, b) => {
                let (a, b) = (self.node(dst, a), self.node(dst, b));
                dst.div(a, b)
            }
            Op::Neg(a) => {
                let a = self.node(dst, a);
                dst.neg(a)
            }
            Op::Sqrt(a) => {
                let a = self.node(dst, a);
                dst.sqrt(a)
            }
            Op::Atan2(y, x) => {
                let (y, x) = (self.node(dst, y), self.node(dst, x));
                dst.atan2(y, x)
            }
            Op::Sin(a) => {
                let a = self.node(dst, a);
                self.sin_cos(dst, a).0
            }
            Op::Cos(a) => {
                let a = self.node(dst, a);
                self.sin_cos(dst, a).1
            }
        };
        if let Some(p) = self.src.polar(id) {
            let polar = Polar {
                y: self.node(dst, p.y),
                x: self.node(dst, p.x),
                offset: self.node(dst, p.offset),
                norm: p.norm.map(|r| self.node(dst, r)),
            };
            dst.note_polar(out, polar);
        }
        self.memo.insert(id, out);
        out
    }

    /// A named constant of the source graph, defined again in `dst` (a
    /// derived one from its rebuilt operands, which folds it again).
    fn named(&mut self, dst: &mut Graph, k: u32) -> Id {
        let c = &self.src.named_constants()[k as usize];
        match c.def {
            ConstDef::Param(i) => dst.named_param(i as usize, c.value),
            ConstDef::Centre(d, v) => dst.centre(d as usize, v as usize, c.value),
            ConstDef::Home(j) => dst.home_value(j as usize, c.value),
            ConstDef::Coupling(j, which) => dst.coupling(j as usize, which, c.value),
            ConstDef::Derived(op) => {
                let (a, b) = {
                    let mut it = op.operands();
                    (it.next(), it.next())
                };
                let a = a.map(|a| self.node(dst, a));
                let b = b.map(|b| self.node(dst, b));
                let (a, b) = (
                    a.unwrap_or_else(|| dst.zero()),
                    b.unwrap_or_else(|| dst.zero()),
                );
                match op {
                    Op::Add(..) => dst.add(a, b),
                    Op::Sub(..) => dst.sub(a, b),
                    Op::Mul(..) => dst.mul(a, b),
                    Op::Div(..) => dst.div(a, b),
                    Op::Atan2(..) => dst.atan2(a, b),
                    Op::Neg(_) => dst.neg(a),
                    Op::Sqrt(_) => dst.sqrt(a),
                    Op::Sin(_) => dst.sin(a),
                    Op::Cos(_) => dst.cos(a),
                    Op::Const(_) | Op::Joint(_) | Op::Param(_) | Op::Named(_) => {
                        unreachable!("a derived constant is an operation")
                    }
                }
            }
        }
    }

    /// (sin a, cos a) of a node of `dst`: from its atan2 terms where it is a
    /// sum of them and other angles, else `sin`/`cos` of it.
    pub fn sin_cos(&mut self, dst: &mut Graph, a: Id) -> (Id, Id) {
        if let Some(&sc) = self.trig.get(&a) {
            return sc;
        }
        let sc = if let Some(p) = dst.polar(a) {
            // (y, x)/r, then rotated by the offset.
            let r = p.norm.unwrap_or_else(|| {
                let n = dst.dot(&[p.x, p.y], &[p.x, p.y]);
                dst.sqrt(n)
            });
            let one = dst.one();
            let inv = dst.div(one, r);
            let (s0, c0) = (dst.mul(p.y, inv), dst.mul(p.x, inv));
            if dst.value(p.offset) == Some(0.0) {
                (s0, c0)
            } else {
                let (so, co) = self.sin_cos(dst, p.offset);
                let (a, b) = (dst.mul(s0, co), dst.mul(c0, so));
                let (c, d) = (dst.mul(c0, co), dst.mul(s0, so));
                (dst.add(a, b), dst.sub(c, d))
            }
        } else if has_atan2(dst, a) {
            match dst.op(a) {
                // sin(x ± y) = sx cy ± cx sy, cos(x ± y) = cx cy ∓ sx sy
                Op::Add(x, y) | Op::Sub(x, y) => {
                    let minus = matches!(dst.op(a), Op::Sub(..));
                    let ((sx, cx), (sy, cy)) = (self.sin_cos(dst, x), self.sin_cos(dst, y));
                    let (p, q) = (dst.mul(sx, cy), dst.mul(cx, sy));
                    let (u, v) = (dst.mul(cx, cy), dst.mul(sx, sy));
                    if minus {
                        (dst.sub(p, q), dst.add(u, v))
                    } else {
                        (dst.add(p, q), dst.sub(u, v))
                    }
                }
                Op::Neg(x) => {
                    let (s, c) = self.sin_cos(dst, x);
                    (dst.neg(s), c)
                }
                Op::Atan2(y, x) => {
                    let n = dst.dot(&[x, y], &[x, y]);
                    let r = dst.sqrt(n);
                    let one = dst.one();
                    let inv = dst.div(one, r);
                    (dst.mul(y, inv), dst.mul(x, inv))
                }
                _ => unreachable!("has_atan2 follows sums and negations only"),
            }
        } else {
            (dst.sin(a), dst.cos(a))
        };
        self.trig.insert(a, sc);
        sc
    }
}

/// Whether `a` is a sum (differences, negations) with an atan2 term or an
/// angle of known [`Polar`] form.
fn has_atan2(g: &Graph, a: Id) -> bool {
    if g.polar(a).is_some() {
        return true;
    }
    match g.op(a) {
        Op::Atan2(..) => true,
        Op::Add(x, y) | Op::Sub(x, y) => has_atan2(g, x) || has_atan2(g, y),
        Op::Neg(x) => has_atan2(g, x),
        _ => false,
    }
}
