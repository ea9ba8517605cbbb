//! Which few values decide whether a result is finite.
//!
//! Generated functions return `Singular::non_finite()` instead of a matrix
//! with a NaN or ±∞ in it. Testing every entry of the result costs as much
//! as a seventh of a serial arm's forward kinematics and J (the Panda's 6×7
//! J̄: 42 tests at the end of the function's critical path, ≈ 10 ns of 73).
//! Where the graph shows that the result is finite exactly when the angles
//! its sines and cosines take are, the generated code tests those angles
//! instead (joints, or sums of joints and constants: a planar chain's
//! absolute angles): the same answer, from a handful of values known before
//! any trigonometry.
//!
//! The rules are the IEEE 754 facts the proof needs, for `f32` as well as
//! `f64` (one generic text serves both):
//! * `sin` and `cos` of a finite value lie in [−1, 1]; of ±∞ or NaN they are
//!   NaN.
//! * Sums and products of bounded values are bounded by the sums and products
//!   of the bounds, as long as the bound stays far below `f32::MAX`
//!   ([`LIMIT`]: rounding cannot carry such a value to ∞); `atan2` of bounded
//!   values lies in [−π, π].
//! * A NaN stays NaN through every operation allowed here. So a result is
//!   non-finite exactly when one of the tested angles it reads is.
//!
//! Anything else (a division, a square root, a joint outside a sine or
//! cosine, e.g. a prismatic one, a runtime parameter or a named constant in
//! an angle) gives no proof, and the generated code keeps the test of every
//! entry.

use super::graph::{Graph, Id, Op};

/// The largest bound kept: far below `f32::MAX` (3.4·10³⁸), so that rounding
/// cannot carry a value of this size to ∞.
const LIMIT: f64 = 1e30;

/// The bound of `|value|` when the tested angles are finite, or `None`.
type Bound = Option<f64>;

fn bounded(b: f64) -> Bound {
    (b <= LIMIT).then_some(b)
}

/// Whether `id` is an angle the generated code can test as written: joints
/// and literal constants under `+`, `−` and negation.
pub(crate) fn is_angle_sum(graph: &Graph, id: Id) -> bool {
    match graph.op(id) {
        Op::Joint(_) => true,
        Op::Const(bits) => f64::from_bits(bits).is_finite(),
        Op::Add(a, b) | Op::Sub(a, b) => is_angle_sum(graph, a) && is_angle_sum(graph, b),
        Op::Neg(a) => is_angle_sum(graph, a),
        _ => false,
    }
}

/// The angles (nodes for which [`is_angle_sum`] holds, ascending) whose
/// finiteness decides that of every node of `outputs`, or `None` where the
/// graph gives no such proof.
pub(crate) fn finite_when_angles_are(graph: &Graph, outputs: &[Id]) -> Option<Vec<Id>> {
    let reachable = graph.reachable(outputs);
    // Node ids are in topological order: operands come before their users.
    let mut bound: Vec<Bound> = vec![None; graph.len()];
    let mut tested = Vec::new();
    for &id in &reachable {
        let b = match graph.op(id) {
            Op::Const(_) | Op::Named(_) => match graph.const_value(id) {
                Some(v) if v.is_finite() => bounded(v.abs()),
                _ => None,
            },
            Op::Joint(_) | Op::Param(_) | Op::Div(..) | Op::Sqrt(_) => None,
            Op::Neg(a) => bound[a.index()],
            Op::Sin(a) | Op::Cos(a) => {
                if bound[a.index()].is_some() {
                    Some(1.0)
                } else if is_angle_sum(graph, a) {
                    tested.push(a);
                    Some(1.0)
                } else {
                    None
                }
            }
            Op::Add(a, b) | Op::Sub(a, b) => match (bound[a.index()], bound[b.index()]) {
                (Some(x), Some(y)) => bounded(x + y),
                _ => None,
            },
            Op::Mul(a, b) => match (bound[a.index()], bound[b.index()]) {
                (Some(x), Some(y)) => bounded(x * y),
                _ => None,
            },
            Op::Atan2(a, b) => match (bound[a.index()], bound[b.index()]) {
                (Some(_), Some(_)) => Some(core::f64::consts::PI),
                _ => None,
            },
        };
        bound[id.index()] = b;
    }
    if outputs.is_empty() || outputs.iter().any(|o| bound[o.index()].is_none()) {
        return None;
    }
    tested.sort_unstable();
    tested.dedup();
    Some(tested)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn revolute_terms_are_decided_by_their_angles() {
        let mut g = Graph::new();
        let (q0, q1) = (g.joint(0), g.joint(1));
        let offset = g.constant(0.25);
        let shifted = g.add(q1, offset);
        let absolute = g.add(q0, shifted);
        let (s0, c1, c01) = (g.sin(q0), g.cos(shifted), g.cos(absolute));
        let length = g.constant(0.3);
        let arm = g.mul(length, c1);
        let x = g.add(s0, arm);
        let product = g.mul(x, s0);
        let y = g.sub(c01, product);
        assert_eq!(
            finite_when_angles_are(&g, &[x, product, s0]),
            Some(vec![q0, shifted])
        );
        assert_eq!(
            finite_when_angles_are(&g, &[y]),
            Some(vec![q0, shifted, absolute])
        );
        // Only the angles the outputs read.
        assert_eq!(finite_when_angles_are(&g, &[s0]), Some(vec![q0]));
        let atan = g.atan2(s0, c1);
        assert_eq!(finite_when_angles_are(&g, &[atan]), Some(vec![q0, shifted]));
        // A constant output needs no test; an empty result gives no proof
        // (nothing to replace).
        assert_eq!(finite_when_angles_are(&g, &[length]), Some(vec![]));
        assert_eq!(finite_when_angles_are(&g, &[]), None);
    }

    #[test]
    fn no_proof_through_unbounded_operations() {
        let mut g = Graph::new();
        let (q0, q1) = (g.joint(0), g.joint(1));
        let (s0, c0) = (g.sin(q0), g.cos(q0));
        // A joint outside a sine or cosine (a prismatic joint): overflows for
        // a finite, huge value.
        let half = g.constant(0.5);
        let scaled = g.mul(q1, half);
        assert_eq!(finite_when_angles_are(&g, &[scaled]), None);
        assert_eq!(finite_when_angles_are(&g, &[q1]), None);
        // A division or a square root can make a NaN from finite values.
        let ratio = g.div(s0, c0);
        assert_eq!(finite_when_angles_are(&g, &[ratio]), None);
        let root = g.sqrt(s0);
        assert_eq!(finite_when_angles_are(&g, &[root]), None);
        // atan2(∞, 1) is finite: an unbounded argument gives no proof.
        let one = g.one();
        let angle = g.atan2(q0, one);
        assert_eq!(finite_when_angles_are(&g, &[angle]), None);
        // An angle the test cannot write out (a product) gives no proof.
        let sin_scaled = g.sin(scaled);
        assert_eq!(finite_when_angles_are(&g, &[sin_scaled]), None);
        // A runtime parameter is not among the tested values.
        let p = g.param(0);
        let sp = g.mul(p, s0);
        assert_eq!(finite_when_angles_are(&g, &[sp]), None);
        let sin_p = g.sin(p);
        assert_eq!(finite_when_angles_are(&g, &[sin_p]), None);
    }

    #[test]
    fn bounds_stay_far_from_overflow() {
        let mut g = Graph::new();
        let q = g.joint(0);
        let s = g.sin(q);
        let big = g.constant(1e20);
        let a = g.mul(big, s);
        assert_eq!(finite_when_angles_are(&g, &[a]), Some(vec![q]));
        // 1e40 · sin θ overflows in f32.
        let b = g.mul(a, big);
        assert_eq!(finite_when_angles_are(&g, &[b]), None);
    }
}
