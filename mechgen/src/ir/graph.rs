//! The expression graph: hash-consed, so equal subexpressions are one node.
//!
//! Nodes are created through the smart constructors of [`Graph`], which fold
//! constants and apply the algebraic identities (x·0, x·1, x+0, −(−x), …)
//! before a node is interned. Operands always have smaller ids than the node
//! that uses them, so id order is a topological order: emitting nodes in id
//! order is correct and deterministic (no hash order ever reaches the output).
//!
//! Compile-time parameters are [`Op::Named`] leaves, and an operation whose
//! operands are all constants, one of them named, is a named constant too
//! ([`ConstDef::Derived`]): its value is computed here, but it stays one leaf
//! with its own name, so the generated code refers to it instead of a folded
//! literal and a parameter change is a change of the constants only. Literal
//! constants still fold, and 0 and ±1 decide sparsity: a named constant whose
//! value is 0 or ±1 (`sin`/`cos` within rounding of them, as
//! [`Graph::rotation_entry`]) is that literal instead, and is recorded in
//! [`Graph::folded`] (a change of its parameters across 0 or ±1 changes the
//! structure of the code).

use std::collections::HashMap;

/// A node of the graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Id(pub u32);

impl Id {
    pub(crate) fn index(self) -> usize {
        self.0 as usize
    }
}

/// An operation. Constants are stored by their bits so that `Op` can be hashed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    Const(u64),
    /// Joint variable θ_i.
    Joint(u32),
    /// Runtime parameter, by index into `Mechanism::parameters`.
    Param(u32),
    /// A named constant, by index into [`Graph::named_constants`].
    Named(u32),
    Add(Id, Id),
    Sub(Id, Id),
    Mul(Id, Id),
    Div(Id, Id),
    Neg(Id),
    Sin(Id),
    Cos(Id),
    Sqrt(Id),
    Atan2(Id, Id),
}

impl Op {
    /// The operands, in order.
    pub fn operands(&self) -> impl Iterator<Item = Id> {
        let (a, b) = match *self {
            Op::Const(_) | Op::Joint(_) | Op::Param(_) | Op::Named(_) => (None, None),
            Op::Neg(a) | Op::Sin(a) | Op::Cos(a) | Op::Sqrt(a) => (Some(a), None),
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) | Op::Atan2(a, b) => {
                (Some(a), Some(b))
            }
        };
        a.into_iter().chain(b)
    }
}

/// Constants this close to 0 or ±1 are snapped to them: rotations by ±π/2 then
/// keep their zero/one structure instead of carrying 6e-17 through the code.
const SNAP: f64 = 1e-15;

/// What a named constant stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ConstDef {
    /// A compile-time parameter, by index into `Mechanism::parameters`.
    Param(u32),
    /// Where the closed form of dyad `.0` centres its variable `.1` (its value
    /// at the assembled home, which a parameter change moves with `HOME`).
    Centre(u32, u32),
    /// The assembled home value of joint `.0` (`HOME[.0]`), where a closed
    /// form of a platform centres that joint's angle.
    Home(u32),
    /// The multiplier k (`.1` = 0) or offset c (`.1` = 1) of coupled joint
    /// `.0` (`Mechanism::coupled`), written as a number.
    Coupling(u32, u32),
    /// An operation on constants, at least one of them named.
    Derived(Op),
}

/// A named constant: its definition, its value and the compile-time
/// parameters it depends on (ascending, indices into `Mechanism::parameters`).
#[derive(Clone, Debug, PartialEq)]
pub struct NamedConst {
    pub def: ConstDef,
    pub value: f64,
    pub depends_on: Vec<u32>,
    /// It depends on the assembled home ([`ConstDef::Centre`]).
    pub home: bool,
}

/// The hash-consed expression graph over the joint variables and runtime parameters: each node is an operation on earlier nodes, built once.
#[derive(Default, Clone, Debug)]
pub struct Graph {
    nodes: Vec<Op>,
    index: HashMap<Op, Id>,
    named: Vec<NamedConst>,
    named_index: HashMap<ConstDef, u32>,
    folded: Vec<NamedConst>,
    /// Angles known as atan2(y, x) + offset ([`Polar`]).
    polar: HashMap<Id, Polar>,
}

/// What the builder of an angle θ knows: θ = atan2(y, x) + offset (mod 2π),
/// and √(x² + y²) = `norm` when it has it without a square root (a closed
/// form's intersection, by construction). Then sin θ and cos θ are (y, x)/norm
/// rotated by the offset, without a `sin_cos` of θ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polar {
    pub y: Id,
    pub x: Id,
    pub offset: Id,
    pub norm: Option<Id>,
}

impl Graph {
    pub(crate) fn new() -> Self {
        Self::default()
    }

    pub(crate) fn op(&self, id: Id) -> Op {
        self.nodes[id.index()]
    }

    pub(crate) fn len(&self) -> usize {
        self.nodes.len()
    }

    fn intern(&mut self, op: Op) -> Id {
        if let Some(&id) = self.index.get(&op) {
            return id;
        }
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(op);
        self.index.insert(op, id);
        id
    }

    /// The literal value of a node, if it is a literal constant (named
    /// constants are not: nothing structural may depend on their value).
    pub fn value(&self, id: Id) -> Option<f64> {
        match self.op(id) {
            Op::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// The value of a literal or named constant.
    pub fn const_value(&self, id: Id) -> Option<f64> {
        match self.op(id) {
            Op::Const(bits) => Some(f64::from_bits(bits)),
            Op::Named(k) => Some(self.named[k as usize].value),
            _ => None,
        }
    }

    /// The named constants, by [`Op::Named`] index.
    pub fn named_constants(&self) -> &[NamedConst] {
        &self.named
    }

    /// The named constants that were 0 or ±1, and are that literal instead.
    pub fn folded(&self) -> &[NamedConst] {
        &self.folded
    }

    /// A named constant, or its literal when it is 0 or ±1 (`snap`: within
    /// rounding of them).
    fn named_or_trivial(&mut self, c: NamedConst, snap: bool) -> Id {
        let v = c.value;
        let trivial = [0.0, 1.0, -1.0]
            .into_iter()
            .find(|t| v == *t || snap && (v - t).abs() < SNAP);
        match trivial {
            Some(t) => {
                if !self.folded.contains(&c) {
                    self.folded.push(c);
                }
                self.constant(t)
            }
            None => self.intern_named(c.def, c.value, c.depends_on, c.home),
        }
    }

    fn intern_named(&mut self, def: ConstDef, value: f64, depends_on: Vec<u32>, home: bool) -> Id {
        let k = match self.named_index.get(&def) {
            Some(&k) => k,
            None => {
                let k = self.named.len() as u32;
                self.named.push(NamedConst {
                    def,
                    value,
                    depends_on,
                    home,
                });
                self.named_index.insert(def, k);
                k
            }
        };
        self.intern(Op::Named(k))
    }

    /// Compile-time parameter `i` (of `Mechanism::parameters`) with value `v`.
    pub fn named_param(&mut self, i: usize, v: f64) -> Id {
        let c = NamedConst {
            def: ConstDef::Param(i as u32),
            value: v,
            depends_on: vec![i as u32],
            home: false,
        };
        self.named_or_trivial(c, false)
    }

    /// The assembled home value `v` of joint `joint`, as a named constant.
    pub fn home_value(&mut self, joint: usize, v: f64) -> Id {
        self.intern_named(ConstDef::Home(joint as u32), v, Vec::new(), true)
    }

    /// The multiplier (`which` = 0) or offset (1) `v` of coupled joint `c`:
    /// a named constant, or its literal when it is 0 or ±1.
    pub fn coupling(&mut self, c: usize, which: u32, v: f64) -> Id {
        let c = NamedConst {
            def: ConstDef::Coupling(c as u32, which),
            value: v,
            depends_on: Vec::new(),
            home: false,
        };
        self.named_or_trivial(c, false)
    }

    /// The centre `v` of variable `k` of closed-form dyad `dyad`.
    pub fn centre(&mut self, dyad: usize, k: usize, v: f64) -> Id {
        self.intern_named(ConstDef::Centre(dyad as u32, k as u32), v, Vec::new(), true)
    }

    /// `op` as a named constant when its operands are all constants and one
    /// is named; `sin` and `cos` within rounding of 0 or ±1 become literals.
    fn derived(&mut self, op: Op) -> Option<Id> {
        let mut depends_on = Vec::new();
        let mut home = false;
        let mut args = Vec::new();
        for a in op.operands() {
            match self.op(a) {
                Op::Const(bits) => args.push(f64::from_bits(bits)),
                Op::Named(k) => {
                    let c = &self.named[k as usize];
                    args.push(c.value);
                    home |= c.home;
                    depends_on.extend_from_slice(&c.depends_on);
                }
                _ => return None,
            }
        }
        if depends_on.is_empty() && !home {
            return None;
        }
        depends_on.sort_unstable();
        depends_on.dedup();
        let x = args[0];
        let y = args.get(1).copied().unwrap_or(0.0);
        // the angle of a vector along an axis depends on a sign only (0 or π
        // for a link along x): a literal, as the signs of `mul` are
        if let Op::Atan2(a, b) = op {
            if self.value(a) == Some(0.0) || self.value(b) == Some(0.0) {
                return Some(self.constant(x.atan2(y)));
            }
        }
        let value = match op {
            Op::Add(..) => x + y,
            Op::Sub(..) => x - y,
            Op::Mul(..) => x * y,
            Op::Div(..) => x / y,
            Op::Atan2(..) => x.atan2(y),
            Op::Neg(_) => -x,
            Op::Sqrt(_) => x.sqrt(),
            Op::Sin(_) => x.sin(),
            Op::Cos(_) => x.cos(),
            Op::Const(_) | Op::Joint(_) | Op::Param(_) | Op::Named(_) => return None,
        };
        let c = NamedConst {
            def: ConstDef::Derived(op),
            value,
            depends_on,
            home,
        };
        Some(self.named_or_trivial(c, matches!(op, Op::Sin(_) | Op::Cos(_))))
    }

    pub(crate) fn constant(&mut self, v: f64) -> Id {
        // -0.0 and 0.0 are one constant.
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Op::Const(v.to_bits()))
    }

    /// A constant entry of a rotation matrix, snapped to 0 or ±1 when within
    /// rounding of them.
    pub fn rotation_entry(&mut self, v: f64) -> Id {
        let snapped = if v.abs() < SNAP {
            0.0
        } else if (v - 1.0).abs() < SNAP {
            1.0
        } else if (v + 1.0).abs() < SNAP {
            -1.0
        } else {
            v
        };
        self.constant(snapped)
    }

    pub(crate) fn zero(&mut self) -> Id {
        self.constant(0.0)
    }

    pub(crate) fn one(&mut self) -> Id {
        self.constant(1.0)
    }

    pub(crate) fn joint(&mut self, i: usize) -> Id {
        self.intern(Op::Joint(i as u32))
    }

    pub(crate) fn param(&mut self, i: usize) -> Id {
        self.intern(Op::Param(i as u32))
    }

    pub(crate) fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), None) => return b,
            (None, Some(0.0)) => return a,
            _ => {}
        }
        if let Some(d) = self.derived(Op::Add(a.min(b), a.max(b))) {
            return d;
        }
        // a + (−b) = a − b; (−a) + b = b − a.
        if let Op::Neg(nb) = self.op(b) {
            return self.sub(a, nb);
        }
        if let Op::Neg(na) = self.op(a) {
            return self.sub(b, na);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Op::Add(a, b))
    }

    pub(crate) fn sub(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return self.zero();
        }
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (None, Some(0.0)) => return a,
            (Some(0.0), None) => return self.neg(b),
            _ => {}
        }
        if let Some(d) = self.derived(Op::Sub(a, b)) {
            return d;
        }
        if let Op::Neg(nb) = self.op(b) {
            return self.add(a, nb);
        }
        self.intern(Op::Sub(a, b))
    }

    pub(crate) fn mul(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(x), _) | (_, Some(x)) if x == 0.0 => return self.zero(),
            (Some(1.0), None) => return b,
            (None, Some(1.0)) => return a,
            (Some(-1.0), None) => return self.neg(b),
            (None, Some(-1.0)) => return self.neg(a),
            _ => {}
        }
        if let Some(d) = self.derived(Op::Mul(a.min(b), a.max(b))) {
            return d;
        }
        // Signs move outwards, so that −(a·b) is shared with a·b and a
        // negative factor becomes a subtraction: a − 0.3·b, not a + −0.3·b.
        match (self.value(a), self.value(b)) {
            (Some(x), None) if x < 0.0 => {
                let k = self.constant(-x);
                let m = self.mul(k, b);
                return self.neg(m);
            }
            (None, Some(y)) if y < 0.0 => {
                let k = self.constant(-y);
                let m = self.mul(a, k);
                return self.neg(m);
            }
            _ => {}
        }
        match (self.op(a), self.op(b)) {
            (Op::Neg(x), Op::Neg(y)) => return self.mul(x, y),
            (Op::Neg(x), _) => {
                let m = self.mul(x, b);
                return self.neg(m);
            }
            (_, Op::Neg(y)) => {
                let m = self.mul(a, y);
                return self.neg(m);
            }
            _ => {}
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Op::Mul(a, b))
    }

    pub(crate) fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) if y != 0.0 => return self.constant(x / y),
            (Some(0.0), None) => return self.zero(),
            (None, Some(1.0)) => return a,
            (None, Some(y)) if y != 0.0 => {
                let inv = self.constant(1.0 / y);
                return self.mul(a, inv);
            }
            _ => {}
        }
        if let Some(d) = self.derived(Op::Div(a, b)) {
            return d;
        }
        self.intern(Op::Div(a, b))
    }

    pub(crate) fn neg(&mut self, a: Id) -> Id {
        if let Some(x) = self.value(a) {
            return self.constant(-x);
        }
        if let Op::Named(k) = self.op(a) {
            if let ConstDef::Derived(Op::Neg(x)) = self.named[k as usize].def {
                return x;
            }
        }
        if let Some(d) = self.derived(Op::Neg(a)) {
            return d;
        }
        match self.op(a) {
            Op::Neg(x) => x,
            Op::Sub(x, y) => self.sub(y, x),
            _ => self.intern(Op::Neg(a)),
        }
    }

    pub(crate) fn sin(&mut self, a: Id) -> Id {
        if let Some(x) = self.value(a) {
            return self.rotation_entry(x.sin());
        }
        if let Some(d) = self.derived(Op::Sin(a)) {
            return d;
        }
        if let Op::Neg(x) = self.op(a) {
            let s = self.sin(x);
            return self.neg(s);
        }
        self.intern(Op::Sin(a))
    }

    pub(crate) fn cos(&mut self, a: Id) -> Id {
        if let Some(x) = self.value(a) {
            return self.rotation_entry(x.cos());
        }
        if let Some(d) = self.derived(Op::Cos(a)) {
            return d;
        }
        if let Op::Neg(x) = self.op(a) {
            return self.cos(x);
        }
        self.intern(Op::Cos(a))
    }

    pub(crate) fn sqrt(&mut self, a: Id) -> Id {
        if let Some(x) = self.value(a) {
            return self.constant(x.sqrt());
        }
        if let Some(d) = self.derived(Op::Sqrt(a)) {
            return d;
        }
        self.intern(Op::Sqrt(a))
    }

    /// Records what the builder of `angle` knows of it ([`Polar`]).
    pub(crate) fn note_polar(&mut self, angle: Id, polar: Polar) {
        self.polar.insert(angle, polar);
    }

    /// What [`Graph::note_polar`] recorded of `angle`.
    pub(crate) fn polar(&self, angle: Id) -> Option<Polar> {
        self.polar.get(&angle).copied()
    }

    pub(crate) fn atan2(&mut self, y: Id, x: Id) -> Id {
        if let (Some(y), Some(x)) = (self.value(y), self.value(x)) {
            return self.constant(y.atan2(x));
        }
        if let Some(d) = self.derived(Op::Atan2(y, x)) {
            return d;
        }
        self.intern(Op::Atan2(y, x))
    }

    /// Σ terms, folded left in the order given.
    pub fn sum(&mut self, terms: &[Id]) -> Id {
        let mut acc = self.zero();
        for &t in terms {
            acc = self.add(acc, t);
        }
        acc
    }

    /// Σ a_i b_i.
    pub fn dot(&mut self, a: &[Id], b: &[Id]) -> Id {
        let products: Vec<Id> = a.iter().zip(b).map(|(&x, &y)| self.mul(x, y)).collect();
        self.sum(&products)
    }

    /// The nodes reachable from `outputs`, in id (topological) order.
    pub fn reachable(&self, outputs: &[Id]) -> Vec<Id> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = outputs.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            stack.extend(self.op(id).operands());
        }
        (0..self.nodes.len())
            .filter(|&i| seen[i])
            .map(|i| Id(i as u32))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identities_fold() {
        let mut g = Graph::new();
        let x = g.joint(0);
        let zero = g.zero();
        let one = g.one();
        assert_eq!(g.mul(x, zero), zero);
        assert_eq!(g.mul(one, x), x);
        assert_eq!(g.add(x, zero), x);
        let nx = g.neg(x);
        assert_eq!(g.neg(nx), x);
        assert_eq!(g.sub(x, x), zero);
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let six = g.mul(two, three);
        assert_eq!(g.value(six), Some(6.0));
    }

    #[test]
    fn equal_subexpressions_are_one_node() {
        let mut g = Graph::new();
        let (x, y) = (g.joint(0), g.joint(1));
        let a = g.add(x, y);
        let b = g.add(y, x);
        assert_eq!(a, b);
        let s1 = g.sin(a);
        let s2 = g.sin(b);
        assert_eq!(s1, s2);
        let before = g.len();
        let m1 = g.mul(s1, x);
        let m2 = g.mul(x, s2);
        assert_eq!(m1, m2);
        assert_eq!(g.len(), before + 1);
    }

    #[test]
    fn rotation_entries_snap() {
        let mut g = Graph::new();
        let c = g.rotation_entry((std::f64::consts::FRAC_PI_2).cos());
        assert_eq!(g.value(c), Some(0.0));
        let half = g.constant(std::f64::consts::FRAC_PI_2);
        let s = g.sin(half);
        assert_eq!(g.value(s), Some(1.0));
    }

    #[test]
    fn reachable_is_topological_and_drops_dead_nodes() {
        let mut g = Graph::new();
        let (x, y) = (g.joint(0), g.joint(1));
        let dead = g.mul(x, y);
        let live = g.add(x, y);
        let out = g.sin(live);
        let r = g.reachable(&[out]);
        assert!(!r.contains(&dead));
        assert_eq!(r, vec![x, y, live, out]);
    }
}
