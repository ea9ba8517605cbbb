//! Closed-form inverse kinematics of spatial platforms with one active
//! revolute per leg, the Delta robot's kind: given the platform pose, each
//! leg's active angle, and the inverse Jacobian row by row.
//!
//! A leg is a fixed base part, the active revolute, a fixed upper arm, a group
//! of adjacent passive revolutes (a universal joint: the elbow E), a fixed
//! forearm of length δ, and either the chain's end (a position closure: the
//! legs meet at the platform point P = p) or a second group of adjacent
//! passive revolutes at P = p + R a followed by a fixed platform part (a pose
//! closure). Then |P − E(θ)| = δ with E turning about the active axis ω
//! through r: Paden–Kahan subproblem 3 ([`super::paden_kahan::rotation_to_distance`]),
//! two solutions per leg (the elbow out or in), the branch chosen from home.
//! Differentiating |P − E|² = δ² with f = P − E and E' = ω × (E − r):
//! θ̇ = f·(v + ω_p × R a) / (f·E'), the inverse Jacobian's row
//! [fᵀ, ((R a) × f)ᵀ] / (f·E'). The forward direction (angles to pose) is a
//! three-sphere intersection and stays with Newton.
//!
//! The graph's inputs are the pose `[p; rows of R]` (`Joint(k)`, k < 12), then
//! one branch sign σ_i = ±1 per leg.

use super::paden_kahan::{
    add3, chain_part, constant3, dot3, rotate_about, rotation_to_distance, scale3, sub3,
    transpose_mul,
};
use crate::ir::frames::{cross, mat_vec, Vec3};
use crate::ir::graph::{Graph, Id};
use crate::ir::Tape;
use crate::model::{Constrain, Element, JointKind, Mechanism, Space};

/// The closed-form inverse kinematics of a platform of revolute-actuated legs.
#[derive(Clone, Debug)]
pub struct RevoluteLegsIk {
    /// Inputs: the 12 entries of the pose, then one sign per leg.
    pub graph: Graph,
    /// θ_a, in the order of [`Mechanism::active`].
    pub angles: Vec<Id>,
    /// Per leg: the argument of its square root, ≥ 0 when the forearm reaches.
    pub margins: Vec<Id>,
    /// N_ACTIVE × 6, rows in the order of the active joints.
    pub inverse_jacobian: Vec<Vec<Id>>,
    /// Per leg: the branch (sign σ_i) home is on.
    pub home_plus: Vec<bool>,
}

/// A leg's elements split at its joints.
struct Leg {
    active: usize,
    /// Element indices: the active joint, the elbow group, the forearm part
    /// and the platform group (if any).
    at_active: usize,
    elbow: (usize, usize),
    platform: Option<(usize, usize)>,
}

/// Runs of adjacent joint elements: (start, end exclusive).
fn joint_runs(elements: &[Element]) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut i = 0;
    while i < elements.len() {
        if matches!(elements[i], Element::Joint(_)) {
            let start = i;
            while i < elements.len() && matches!(elements[i], Element::Joint(_)) {
                i += 1;
            }
            runs.push((start, i));
        } else {
            i += 1;
        }
    }
    runs
}

fn leg(m: &Mechanism, ci: usize) -> Option<Leg> {
    let el = &m.chains[ci].elements;
    let joint = |i: usize| match el[i] {
        Element::Joint(j) => Some(j),
        _ => None,
    };
    let runs = joint_runs(el);
    let (first, rest) = runs.split_first()?;
    // The active revolute alone, then the elbow, then maybe the platform group.
    if first.1 - first.0 != 1 {
        return None;
    }
    let a = joint(first.0)?;
    if !m.joints[a].actuated || m.joints[a].kind != JointKind::Revolute {
        return None;
    }
    let passive_revolutes = |&(s, e): &(usize, usize)| {
        (s..e).all(|i| {
            joint(i)
                .is_some_and(|j| !m.joints[j].actuated && m.joints[j].kind == JointKind::Revolute)
        })
    };
    match rest {
        [elbow] if passive_revolutes(elbow) => Some(Leg {
            active: a,
            at_active: first.0,
            elbow: *elbow,
            platform: None,
        }),
        [elbow, platform] if passive_revolutes(elbow) && passive_revolutes(platform) => Some(Leg {
            active: a,
            at_active: first.0,
            elbow: *elbow,
            platform: Some(*platform),
        }),
        _ => None,
    }
}

/// The inverse kinematics of `m` when it is such a platform, with the
/// assembled `home`.
pub fn recognise(m: &Mechanism, home: &[f64]) -> Option<RevoluteLegsIk> {
    if m.space != Space::Spatial
        || m.closures.len() != 1
        || !m.runtime_parameters().is_empty()
        || m.has_coupled()
    {
        return None;
    }
    let closure = &m.closures[0];
    let active = m.active();
    if closure.chains.len() != active.len()
        || closure.selection.is_some()
        || closure.chains.len() < 2
        || !closure.chains.contains(&m.end_effector)
    {
        return None;
    }
    let legs: Vec<(usize, Leg)> = closure
        .chains
        .iter()
        .map(|&ci| leg(m, ci).map(|l| (ci, l)))
        .collect::<Option<_>>()?;
    // A platform group needs a pose closure (the legs' ends are one frame);
    // without one the legs meet at a point.
    let with_platform = legs.iter().filter(|(_, l)| l.platform.is_some()).count();
    match (closure.constrain, with_platform) {
        (Constrain::Pose, n) if n == legs.len() => {}
        (Constrain::Position, 0) => {}
        _ => return None,
    }
    let mut g = Graph::new();
    let pose: Vec<Id> = (0..12).map(|k| g.joint(k)).collect();
    let p: Vec3 = [pose[0], pose[1], pose[2]];
    let r = [
        [pose[3], pose[4], pose[5]],
        [pose[6], pose[7], pose[8]],
        [pose[9], pose[10], pose[11]],
    ];
    let none: Vec<Option<Id>> = vec![None; m.joints.len()];
    let home_inputs = home_pose(m, home)?;
    let mut out = RevoluteLegsIk {
        graph: Graph::new(),
        angles: Vec::new(),
        margins: Vec::new(),
        inverse_jacobian: Vec::new(),
        home_plus: Vec::new(),
    };
    for (k, &a) in active.iter().enumerate() {
        let (ci, l) = legs.iter().find(|(_, l)| l.active == a)?;
        let el = &m.chains[*ci].elements;
        let pre = chain_part(&mut g, m, &el[..l.at_active], &none)?;
        let arm = chain_part(&mut g, m, &el[l.at_active + 1..l.elbow.0], &none)?;
        let forearm_end = l.platform.map_or(el.len(), |(s, _)| s);
        let forearm = chain_part(&mut g, m, &el[l.elbow.1..forearm_end], &none)?;
        let axis = constant3(&mut g, m.joints[a].axis);
        let omega = mat_vec(&mut g, &pre.r, axis);
        let origin = pre.t;
        let u = mat_vec(&mut g, &pre.r, arm.t);
        let delta2 = dot3(&mut g, forearm.t, forearm.t);
        // P = p + R a, a = −R_postᵀ t_post (0 without a platform group).
        let ra = match l.platform {
            Some((_, e)) => {
                let post = chain_part(&mut g, m, &el[e..], &none)?;
                let local = transpose_mul(&mut g, &post.r, post.t);
                let local = local.map(|x| g.neg(x));
                mat_vec(&mut g, &r, local)
            }
            None => {
                let z = g.zero();
                [z; 3]
            }
        };
        let pp = add3(&mut g, p, ra);
        let v = sub3(&mut g, pp, origin);
        let sigma = g.joint(12 + k);
        let centre = g.home_value(a, home[a]);
        let raw = rotation_to_distance(&mut g, omega, u, v, delta2, sigma, Some(centre));
        // The branch home is on, then the leg solved with it.
        let at = |g: &Graph, s: f64, id: Id| {
            let mut x = home_inputs.clone();
            x.extend((0..active.len()).map(|i| if i == k { s } else { 1.0 }));
            Tape::new(g, &[id]).eval(&x, &[])[0]
        };
        let near = |x: f64| {
            let d = (x - home[a]).rem_euclid(std::f64::consts::TAU);
            d.min(std::f64::consts::TAU - d)
        };
        let margin = at(&g, 1.0, raw.margin);
        if margin.is_nan() || margin <= 0.0 {
            return None;
        }
        out.home_plus
            .push(near(at(&g, 1.0, raw.angle)) <= near(at(&g, -1.0, raw.angle)));
        let ru = rotate_about(&mut g, omega, u, raw.cos, raw.sin);
        let e = add3(&mut g, origin, ru);
        let f = sub3(&mut g, pp, e);
        let de = cross(&mut g, omega, ru);
        let den = dot3(&mut g, f, de);
        let one = g.one();
        let inv = g.div(one, den);
        let w = cross(&mut g, ra, f);
        let row: Vec<Id> = scale3(&mut g, inv, f)
            .into_iter()
            .chain(scale3(&mut g, inv, w))
            .collect();
        out.angles.push(raw.angle);
        out.margins.push(raw.margin);
        out.inverse_jacobian.push(row);
    }
    out.graph = g;
    Some(out)
}

/// The end effector's pose at home as the graph's first 12 inputs.
fn home_pose(m: &Mechanism, home: &[f64]) -> Option<Vec<f64>> {
    let mut g = Graph::new();
    let known: Vec<Option<Id>> = home.iter().map(|&x| Some(g.constant(x))).collect();
    let end = chain_part(&mut g, m, &m.chains[m.end_effector].elements, &known)?;
    let ids: Vec<Id> = end
        .t
        .into_iter()
        .chain(end.r.into_iter().flatten())
        .collect();
    Some(Tape::new(&g, &ids).eval(&[], &[]))
}
