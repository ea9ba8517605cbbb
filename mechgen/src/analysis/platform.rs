//! Closed-form inverse kinematics of parallel platforms: given the platform
//! pose, each leg's length and the inverse Jacobian, row by row.
//!
//! A platform here is one pose closure of one leg per active joint (`TWIST`
//! of them for a 3-RPR or 6-UPS, three for a 3-RPS), one of them the task
//! chain, each leg a fixed base part, joints only (passive revolutes, one
//! active prismatic joint, passive revolutes: R-P-R, U-P-S, …) and a fixed
//! platform part. Then the joints before and after the prismatic one sit at
//! the base point B_i and at the platform point A_i = p + R a_i, and the leg's
//! active value is its length d_i = |A_i − B_i|. With u_i = (A_i − B_i)/d_i,
//! ḋ_i = u_i · (v + ω × R a_i): the inverse Jacobian's row i is
//! [u_iᵀ, ((R a_i) × u_i)ᵀ] (planar [u_x, u_y, (R a_i × u_i)_z]), the inverse
//! of J̄ (eq. 8) away from singularities. The forward direction (lengths to
//! pose) has no closed form in general and stays with Newton.
//!
//! The graph's inputs are the pose: planar `[x, y, phi]`, spatial
//! `[p; rows of R]` (`Joint(k)` is entry k).

use crate::ir::frames::{Frame, Orientation, Vec3};
use crate::ir::graph::{Graph, Id};
use crate::model::{Constrain, Element, JointKind, Mechanism, Space};

/// The closed-form inverse kinematics of a platform.
#[derive(Clone, Debug)]
pub struct PlatformIk {
    /// Inputs: the entries of the task pose.
    pub graph: Graph,
    /// d_i, in the order of [`Mechanism::active`].
    pub lengths: Vec<Id>,
    /// The inverse Jacobian, N_ACTIVE × TWIST, rows in the order of the active joints.
    pub inverse_jacobian: Vec<Vec<Id>>,
}

/// The inverse kinematics of `m` when it is such a platform.
pub fn recognise(m: &Mechanism) -> Option<PlatformIk> {
    if m.closures.len() != 1 || !m.runtime_parameters().is_empty() || m.has_coupled() {
        return None;
    }
    let closure = &m.closures[0];
    let tw = m.space.twist_dim();
    let active = m.active();
    // One leg per active joint; fewer legs than the twist's dimension (a
    // 3-RPS: three legs, six pose components of which three are dependent)
    // give fewer rows, J⁻¹ J̄ = I still.
    if closure.constrain != Constrain::Pose
        || closure.selection.is_some()
        || closure.chains.len() != active.len()
        || active.len() > tw
        || active.len() < 2
        || !closure.chains.contains(&m.end_effector)
    {
        return None;
    }
    let planar = m.space == Space::Planar;
    let mut g = Graph::new();
    let pose: Vec<Id> = (0..if planar { 3 } else { 12 })
        .map(|k| g.joint(k))
        .collect();
    let (p, r): (Vec3, [[Id; 3]; 3]) = if planar {
        let (c, s) = (g.cos(pose[2]), g.sin(pose[2]));
        let (z, one, ns) = (g.zero(), g.one(), g.neg(s));
        ([pose[0], pose[1], z], [[c, ns, z], [s, c, z], [z, z, one]])
    } else {
        (
            [pose[0], pose[1], pose[2]],
            [
                [pose[3], pose[4], pose[5]],
                [pose[6], pose[7], pose[8]],
                [pose[9], pose[10], pose[11]],
            ],
        )
    };
    let mut legs: Vec<(usize, Id, Vec<Id>)> = Vec::new();
    for &ci in &closure.chains {
        let (prismatic, base, a) = leg(&mut g, m, ci)?;
        // A_i = p + R a_i, the leg B_i → A_i.
        let ra: Vec3 = [0, 1, 2].map(|i| g.dot(&r[i], &a));
        let leg: Vec3 = [0, 1, 2].map(|i| {
            let ai = g.add(p[i], ra[i]);
            g.sub(ai, base[i])
        });
        let squared = g.dot(&leg, &leg);
        let length = g.sqrt(squared);
        let one = g.one();
        let inverse = g.div(one, length);
        let u: Vec3 = leg.map(|x| g.mul(x, inverse));
        let w = crate::ir::frames::cross(&mut g, ra, u);
        let row = if planar {
            vec![u[0], u[1], w[2]]
        } else {
            u.into_iter().chain(w).collect()
        };
        // The sign of the prismatic joint's value at home.
        let d = if m.joints[prismatic].home < 0.0 {
            g.neg(length)
        } else {
            length
        };
        let row = if m.joints[prismatic].home < 0.0 {
            row.into_iter().map(|x| g.neg(x)).collect()
        } else {
            row
        };
        legs.push((prismatic, d, row));
    }
    let mut lengths = Vec::new();
    let mut inverse_jacobian = Vec::new();
    for a in active {
        let (_, d, row) = legs.iter().find(|(j, _, _)| *j == a)?;
        lengths.push(*d);
        inverse_jacobian.push(row.clone());
    }
    Some(PlatformIk {
        graph: g,
        lengths,
        inverse_jacobian,
    })
}

/// One leg: its active prismatic joint, the base point B_i and the platform
/// point a_i in the platform frame; None when the chain is not such a leg.
fn leg(g: &mut Graph, m: &Mechanism, ci: usize) -> Option<(usize, Vec3, Vec3)> {
    let elements = &m.chains[ci].elements;
    let is_joint = |e: &Element| matches!(e, Element::Joint(_));
    let first = elements.iter().position(is_joint)?;
    let last = elements.iter().rposition(is_joint)?;
    let middle = &elements[first..=last];
    let joints: Vec<usize> = middle
        .iter()
        .map(|e| match e {
            Element::Joint(j) => Some(*j),
            _ => None,
        })
        .collect::<Option<_>>()?;
    let prismatic: Vec<usize> = joints
        .iter()
        .copied()
        .filter(|&j| m.joints[j].kind == JointKind::Prismatic)
        .collect();
    let [d] = prismatic[..] else { return None };
    if !m.joints[d].actuated || joints.iter().any(|&j| j != d && m.joints[j].actuated) {
        return None;
    }
    let planar = m.space == Space::Planar;
    let fixed = |g: &mut Graph, part: &[Element]| -> Option<Frame> {
        let mut f = Frame::identity(g, planar);
        for e in part {
            f.apply(g, e, m, &mut Vec::new()).ok()?;
        }
        Some(f)
    };
    let pre = fixed(g, &elements[..first])?;
    let post = fixed(g, &elements[last + 1..])?;
    let base = pre.suffix_sums(g)[0];
    // a_i = −R_postᵀ t_post: the platform point in the platform frame.
    let t = post.suffix_sums(g)[0];
    let rt: [[Id; 3]; 3] = match &post.orientation {
        Orientation::Planar(angle) => {
            let a = angle.node(g);
            let (c, s) = (g.cos(a), g.sin(a));
            let (z, one, ns) = (g.zero(), g.one(), g.neg(s));
            [[c, s, z], [ns, c, z], [z, z, one]]
        }
        Orientation::Spatial(r) => [0, 1, 2].map(|i| [0, 1, 2].map(|j| r[j][i])),
    };
    let a = [0, 1, 2].map(|i| {
        let v = g.dot(&rt[i], &t);
        g.neg(v)
    });
    Some((d, base, a))
}
