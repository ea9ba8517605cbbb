//! Spatial closed-form loop closures (paper Remark 2) by the Paden–Kahan
//! subproblems, in the symbolic IR:
//!
//! 1. [`rotation_taking`]: the rotation about an axis ω taking p to q,
//!    θ = atan2(ω·(u × v), u·v − (ω·u)(ω·v)) (one solution);
//! 2. [`intersecting_axes`]: rotations about two intersecting axes ω₁, ω₂ with
//!    e^{ω₁θ₁} e^{ω₂θ₂} p = q, through the point z = αω₁ + βω₂ + γ ω₁×ω₂ (the
//!    sign of γ, a square root, is the branch);
//! 3. [`rotation_to_distance`]: the rotation about ω taking p to the distance δ
//!    of q, θ = θ₀ ± φ by the law of cosines in the plane normal to ω (the sign
//!    of φ is the branch).
//!
//! The loops recognised are position closures of two chains whose unknown
//! joints, once the active joints and the loops solved before are substituted,
//! are one revolute in one chain and two adjacent revolutes (a universal joint:
//! intersecting axes) in the other, each followed by known elements only: the
//! RSSR linkage's loop. The revolute's point C(θ) must be at the distance
//! |e| of the universal joint's centre B (e: the chain's end in the joint's
//! frame): subproblem 3 gives θ; then the universal joint's two angles take e
//! onto C − B: subproblem 2. Each square root is one entry of the closed form's
//! dyads, with its branch chosen from home.

use super::assur::{
    angle_or_length_distance, atan2_near, inside, ClosedForm, Dyad, DyadKind, LoopMethod,
    Recognition,
};
use crate::ir::frames::{axis_rotation, cross, mat_vec, Frame, Mat3, Orientation, Vec3};
use crate::ir::graph::{Graph, Id};
use crate::ir::lower::lower_expr;
use crate::ir::Tape;
use crate::model::{Constrain, Element, JointKind, Mechanism};

/// A rigid transform x ↦ R x + t of graph nodes.
#[derive(Clone, Copy, Debug)]
pub(super) struct Tf3 {
    pub(super) r: Mat3,
    pub(super) t: Vec3,
}

pub(super) fn add3(g: &mut Graph, a: Vec3, b: Vec3) -> Vec3 {
    [0, 1, 2].map(|i| g.add(a[i], b[i]))
}

pub(super) fn sub3(g: &mut Graph, a: Vec3, b: Vec3) -> Vec3 {
    [0, 1, 2].map(|i| g.sub(a[i], b[i]))
}

pub(super) fn scale3(g: &mut Graph, k: Id, a: Vec3) -> Vec3 {
    a.map(|x| g.mul(k, x))
}

pub(super) fn dot3(g: &mut Graph, a: Vec3, b: Vec3) -> Id {
    g.dot(&a, &b)
}

pub(super) fn constant3(g: &mut Graph, v: [f64; 3]) -> Vec3 {
    v.map(|x| g.constant(x))
}

/// Rᵀ v.
pub(super) fn transpose_mul(g: &mut Graph, r: &Mat3, v: Vec3) -> Vec3 {
    [0, 1, 2].map(|j| {
        let col = [r[0][j], r[1][j], r[2][j]];
        g.dot(&col, &v)
    })
}

/// R_v(θ) u = u c + (ω × u) s + ω (ω·u)(1 − c) for a unit ω, from c = cos θ
/// and s = sin θ.
pub(super) fn rotate_about(g: &mut Graph, omega: Vec3, u: Vec3, c: Id, s: Id) -> Vec3 {
    let wu = cross(g, omega, u);
    let k = dot3(g, omega, u);
    let one = g.one();
    let v = g.sub(one, c);
    let kv = g.mul(k, v);
    let a = scale3(g, c, u);
    let b = scale3(g, s, wu);
    let w = scale3(g, kv, omega);
    let ab = add3(g, a, b);
    add3(g, ab, w)
}

impl Tf3 {
    fn identity(g: &mut Graph) -> Tf3 {
        let (z, one) = (g.zero(), g.one());
        let mut r = [[z; 3]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            row[i] = one;
        }
        Tf3 { r, t: [z; 3] }
    }

    fn then(self, g: &mut Graph, b: Tf3) -> Tf3 {
        let rt = mat_vec(g, &self.r, b.t);
        Tf3 {
            r: crate::ir::frames::mat_mul(g, &self.r, &b.r),
            t: add3(g, self.t, rt),
        }
    }
}

/// One chain element as a transform, its joint's value from `known`; None for
/// an unknown joint or a rotation that is not constant.
fn element(g: &mut Graph, m: &Mechanism, e: &Element, known: &[Option<Id>]) -> Option<Tf3> {
    let mut tf = Tf3::identity(g);
    match e {
        Element::Translate(t) => {
            for (dst, x) in tf.t.iter_mut().zip(t) {
                *dst = lower_expr(g, x).ok()?;
            }
        }
        Element::Rotate(_) => {
            // The constant rotation, through the frames of the IR (its entries
            // literals or named constants of the file's parameters).
            let mut f = Frame::identity(g, false);
            f.apply(g, e, m, &mut Vec::new()).ok()?;
            let Orientation::Spatial(r) = f.orientation else {
                return None;
            };
            if r.iter().flatten().any(|&x| g.const_value(x).is_none()) {
                return None;
            }
            tf.r = r;
        }
        Element::Joint(j) => {
            let q = known[*j]?;
            let joint = &m.joints[*j];
            match joint.kind {
                JointKind::Revolute => tf.r = axis_rotation(g, joint.axis, q),
                JointKind::Prismatic => {
                    let a = constant3(g, joint.axis);
                    tf.t = scale3(g, q, a);
                }
            }
        }
        // refused before: `Mechanism::has_coupled`
        Element::Coupled(_) => return None,
    }
    Some(tf)
}

/// The transform of known elements.
pub(super) fn chain_part(
    g: &mut Graph,
    m: &Mechanism,
    part: &[Element],
    known: &[Option<Id>],
) -> Option<Tf3> {
    let mut tf = Tf3::identity(g);
    for e in part {
        let b = element(g, m, e, known)?;
        tf = tf.then(g, b);
    }
    Some(tf)
}

/// Subproblem 1: the angle θ of the rotation about the unit axis ω (through
/// the origin) taking u to v (|u| = |v| and ω·u = ω·v for a solution),
/// θ = atan2(ω·(u × v), u·v − (ω·u)(ω·v)), within π of `centre`.
pub fn rotation_taking(g: &mut Graph, omega: Vec3, u: Vec3, v: Vec3, centre: Option<Id>) -> Id {
    let uv = cross(g, u, v);
    let y = dot3(g, omega, uv);
    let d = dot3(g, u, v);
    let (wu, wv) = (dot3(g, omega, u), dot3(g, omega, v));
    let p = g.mul(wu, wv);
    let x = g.sub(d, p);
    atan2_near(g, y, x, centre)
}

/// Subproblem 3 solved: the angle, cos θ and sin θ, and the margin.
pub struct ToDistance {
    pub angle: Id,
    pub cos: Id,
    pub sin: Id,
    /// 4|u'|²|v'|² − (|u'|² + |v'|² − δ'²)², ≥ 0 when the distance is reached.
    pub margin: Id,
}

/// Subproblem 3: the rotation θ about the unit axis ω (through the origin)
/// after which u is at the distance δ (`delta_squared` = δ²) from v. With u',
/// v' the projections normal to ω and δ'² = δ² − (ω·(u − v))², the law of
/// cosines gives cos φ = A / (2|u'||v'|), A = |u'|² + |v'|² − δ'², and
/// θ = θ₀ + σφ, θ₀ the angle from u' to v' (subproblem 1): as one atan2 of
/// (cos θ₀, sin θ₀)·(cos σφ, sin σφ) = (C₀A − S₀σ√m, S₀A + C₀σ√m) with
/// C₀ = u'·v', S₀ = ω·(u × v), m the margin. The branch σ = sign of
/// sin(θ − θ₀), i.e. of ω·(v × R(θ)u).
pub fn rotation_to_distance(
    g: &mut Graph,
    omega: Vec3,
    u: Vec3,
    v: Vec3,
    delta_squared: Id,
    sigma: Id,
    centre: Option<Id>,
) -> ToDistance {
    let (wu, wv) = (dot3(g, omega, u), dot3(g, omega, v));
    let uu = dot3(g, u, u);
    let vv = dot3(g, v, v);
    let wu2 = g.mul(wu, wu);
    let wv2 = g.mul(wv, wv);
    let up2 = g.sub(uu, wu2);
    let vp2 = g.sub(vv, wv2);
    let dw = g.sub(wu, wv);
    let dw2 = g.mul(dw, dw);
    let dp2 = g.sub(delta_squared, dw2);
    let s1 = g.add(up2, vp2);
    let a = g.sub(s1, dp2);
    let four = g.constant(4.0);
    let uv2 = g.mul(up2, vp2);
    let b2 = g.mul(four, uv2);
    let aa = g.mul(a, a);
    let margin = g.sub(b2, aa);
    let uvc = cross(g, u, v);
    let s0 = dot3(g, omega, uvc);
    let d = dot3(g, u, v);
    let ww = g.mul(wu, wv);
    let c0 = g.sub(d, ww);
    let root = g.sqrt(margin);
    let h = g.mul(sigma, root);
    let (c0a, s0h) = (g.mul(c0, a), g.mul(s0, h));
    let (s0a, c0h) = (g.mul(s0, a), g.mul(c0, h));
    let x = g.sub(c0a, s0h);
    let y = g.add(s0a, c0h);
    let angle = atan2_near(g, y, x, centre);
    let (xx, yy) = (g.mul(x, x), g.mul(y, y));
    let n2 = g.add(xx, yy);
    let n = g.sqrt(n2);
    ToDistance {
        angle,
        cos: g.div(x, n),
        sin: g.div(y, n),
        margin,
    }
}

/// Subproblem 2 solved: θ₁, θ₂ and the margin.
pub struct TwoAxes {
    pub first: Id,
    pub second: Id,
    /// |p|² − α² − β² − 2αβ ω₁·ω₂ (= γ²|ω₁ × ω₂|²), ≥ 0 when q is reached.
    pub margin: Id,
}

/// Subproblem 2: e^{ω₁θ₁} e^{ω₂θ₂} p = q for constant unit axes ω₁, ω₂ through
/// the origin, not parallel. z = e^{ω₂θ₂} p = e^{−ω₁θ₁} q has ω₂·z = ω₂·p,
/// ω₁·z = ω₁·q and |z| = |p|: z = αω₁ + βω₂ + γ ω₁×ω₂ with
/// α = (k ω₂·p − ω₁·q)/(k² − 1), β = (k ω₁·q − ω₂·p)/(k² − 1), k = ω₁·ω₂,
/// γ = σ√margin / |ω₁ × ω₂|; then θ₂ takes p to z and θ₁ takes z to q
/// (subproblem 1). The branch σ = sign of (ω₁ × ω₂)·e^{ω₂θ₂} p.
pub fn intersecting_axes(
    g: &mut Graph,
    axes: [[f64; 3]; 2],
    p: Vec3,
    q: Vec3,
    sigma: Id,
    centres: [Option<Id>; 2],
) -> TwoAxes {
    let [o1, o2] = axes;
    let k = o1[0] * o2[0] + o1[1] * o2[1] + o1[2] * o2[2];
    let w = [
        o1[1] * o2[2] - o1[2] * o2[1],
        o1[2] * o2[0] - o1[0] * o2[2],
        o1[0] * o2[1] - o1[1] * o2[0],
    ];
    let wn = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    let (w1, w2) = (constant3(g, o1), constant3(g, o2));
    let (o2p, o1q) = (dot3(g, w2, p), dot3(g, w1, q));
    let (kk, inv) = (g.constant(k), g.constant(1.0 / (k * k - 1.0)));
    let (k2p, k1q) = (g.mul(kk, o2p), g.mul(kk, o1q));
    let an = g.sub(k2p, o1q);
    let bn = g.sub(k1q, o2p);
    let alpha = g.mul(an, inv);
    let beta = g.mul(bn, inv);
    let pp = dot3(g, p, p);
    let (a2, b2, ab) = (g.mul(alpha, alpha), g.mul(beta, beta), g.mul(alpha, beta));
    let two_k = g.constant(2.0 * k);
    let kab = g.mul(two_k, ab);
    let sq = g.sum(&[a2, b2, kab]);
    let margin = g.sub(pp, sq);
    let root = g.sqrt(margin);
    let over = g.constant(1.0 / wn);
    let r = g.mul(root, over);
    let gamma = g.mul(sigma, r);
    let wv = constant3(g, w);
    let za = scale3(g, alpha, w1);
    let zb = scale3(g, beta, w2);
    let zc = scale3(g, gamma, wv);
    let zab = add3(g, za, zb);
    let z = add3(g, zab, zc);
    TwoAxes {
        second: rotation_taking(g, w2, p, z, centres[1]),
        first: rotation_taking(g, w1, z, q, centres[0]),
        margin,
    }
}

/// A loop of the RSSR kind: the chain and element of the single revolute,
/// the chain and first element of the two adjacent revolutes.
#[derive(Clone, Copy, Debug)]
struct RssrLoop {
    revolute: (usize, usize),
    pair: (usize, usize),
}

/// The two chains of closure `ci` past their common prefix, and where the
/// unknown joints are in them.
fn rssr_loop(m: &Mechanism, ci: usize, known: &[Option<Id>]) -> Result<RssrLoop, String> {
    let closure = &m.closures[ci];
    if closure.chains.len() != 2 {
        return Err(format!("a closure of {} chains", closure.chains.len()));
    }
    if closure.selection.is_some() {
        return Err(
            "some of its rows are dependent (dropped): the closed forms solve every written row"
                .into(),
        );
    }
    let (a, b) = (closure.chains[0], closure.chains[1]);
    let (ea, eb) = (&m.chains[a].elements, &m.chains[b].elements);
    let common = ea.iter().zip(eb).take_while(|(x, y)| x == y).count();
    let spherical = [a, b]
        .iter()
        .any(|&c| spherical_in(m, &m.chains[c].elements[common..], known));
    let spherical = if spherical { SPHERICAL } else { "" };
    if closure.constrain != Constrain::Position {
        return Err(format!("a pose closure: spatial closed forms are recognised for position closures (two points pinned together){spherical}"));
    }
    let unknown = |c: usize| -> Vec<usize> {
        m.chains[c].elements[common..]
            .iter()
            .enumerate()
            .filter_map(|(i, e)| match e {
                Element::Joint(j) if known[*j].is_none() => Some(i + common),
                _ => None,
            })
            .collect()
    };
    let (ua, ub) = (unknown(a), unknown(b));
    let revolute = |c: usize, i: usize| match m.chains[c].elements[i] {
        Element::Joint(j) => m.joints[j].kind == JointKind::Revolute,
        _ => false,
    };
    for ((x, ux), (y, uy)) in [((a, &ua), (b, &ub)), ((b, &ub), (a, &ua))] {
        if let ([r], [p1, p2]) = (&ux[..], &uy[..]) {
            if *p2 == p1 + 1 && revolute(x, *r) && revolute(y, *p1) && revolute(y, *p2) {
                return Ok(RssrLoop {
                    revolute: (x, *r),
                    pair: (y, *p1),
                });
            }
        }
    }
    Err(format!(
        "{} + {} unknown joints once the others are solved (the spatial closed form needs one revolute in one chain and a universal joint, two adjacent revolutes, in the other){spherical}",
        ua.len(),
        ub.len()
    ))
}

/// Why a spherical joint in a loop keeps Newton.
const SPHERICAL: &str = "; a spherical joint (three unknown revolutes with intersecting axes) is not solved in closed form: its three angles would follow from the coupler's orientation in a pose closure, which is not generated, and in the RSSR's position closure an S-S coupler's spin about its own axis is idle (more passive joints than constraints, refused), so write one end of the coupler as a universal joint, as the RSSR fixtures do";

/// Whether `elements` have three adjacent unknown revolutes (a spherical
/// joint as the format expands it: axes x, y, z through one point).
fn spherical_in(m: &Mechanism, elements: &[Element], known: &[Option<Id>]) -> bool {
    let unknown_revolute = |e: &Element| match e {
        Element::Joint(j) => known[*j].is_none() && m.joints[*j].kind == JointKind::Revolute,
        _ => false,
    };
    elements.windows(3).any(|w| w.iter().all(unknown_revolute))
}

fn joint_at(m: &Mechanism, chain: usize, i: usize) -> usize {
    match m.chains[chain].elements[i] {
        Element::Joint(j) => j,
        _ => usize::MAX,
    }
}

/// The geometry of an RSSR loop from the known joints: the revolute's axis ω
/// through r with its point u = C(0) − r, the universal joint's frame R_A at
/// B, and e, the chain's end in the frame after the universal joint.
struct Geometry {
    omega: Vec3,
    r: Vec3,
    u: Vec3,
    ra: Mat3,
    b: Vec3,
    e: Vec3,
}

fn geometry(g: &mut Graph, m: &Mechanism, l: RssrLoop, known: &[Option<Id>]) -> Option<Geometry> {
    let (xc, xi) = l.revolute;
    let (yc, yi) = l.pair;
    let xe = &m.chains[xc].elements;
    let ye = &m.chains[yc].elements;
    let pre_x = chain_part(g, m, &xe[..xi], known)?;
    let post_x = chain_part(g, m, &xe[xi + 1..], known)?;
    let pre_y = chain_part(g, m, &ye[..yi], known)?;
    let post_y = chain_part(g, m, &ye[yi + 2..], known)?;
    let axis = constant3(g, m.joints[joint_at(m, xc, xi)].axis);
    Some(Geometry {
        omega: mat_vec(g, &pre_x.r, axis),
        r: pre_x.t,
        u: mat_vec(g, &pre_x.r, post_x.t),
        ra: pre_y.r,
        b: pre_y.t,
        e: post_y.t,
    })
}

/// The two steps of an RSSR loop solved: subproblem 3 for the revolute, then
/// subproblem 2 for the universal joint.
struct Solved {
    revolute: Id,
    pair: [Id; 2],
    margins: [Id; 2],
}

fn solve(
    g: &mut Graph,
    m: &Mechanism,
    l: RssrLoop,
    geo: &Geometry,
    sigma: [Id; 2],
    centres: [Option<Id>; 3],
) -> Solved {
    let v = sub3(g, geo.b, geo.r);
    let d2 = dot3(g, geo.e, geo.e);
    let t = rotation_to_distance(g, geo.omega, geo.u, v, d2, sigma[0], centres[0]);
    let ru = rotate_about(g, geo.omega, geo.u, t.cos, t.sin);
    let c = add3(g, geo.r, ru);
    let cb = sub3(g, c, geo.b);
    let q = transpose_mul(g, &geo.ra, cb);
    let (yc, yi) = l.pair;
    let axes = [
        m.joints[joint_at(m, yc, yi)].axis,
        m.joints[joint_at(m, yc, yi + 1)].axis,
    ];
    let two = intersecting_axes(g, axes, geo.e, q, sigma[1], [centres[1], centres[2]]);
    Solved {
        revolute: t.angle,
        pair: [two.first, two.second],
        margins: [t.margin, two.margin],
    }
}

/// The branch indicators of an RSSR loop over the whole joint vector:
/// ω·((B − r) × (C − r)) for subproblem 3 (C the revolute's chain end) and
/// (ω₁ × ω₂)·R(ω₂, θ₂) e for subproblem 2.
fn indicators(g: &mut Graph, m: &Mechanism, l: RssrLoop) -> Option<[Id; 2]> {
    let known: Vec<Option<Id>> = (0..m.joints.len()).map(|j| Some(g.joint(j))).collect();
    let mut unknown = known.clone();
    let (xc, xi) = l.revolute;
    let (yc, yi) = l.pair;
    let (jr, j1, j2) = (
        joint_at(m, xc, xi),
        joint_at(m, yc, yi),
        joint_at(m, yc, yi + 1),
    );
    for j in [jr, j1, j2] {
        unknown[j] = None;
    }
    let geo = geometry(g, m, l, &unknown)?;
    let end = chain_part(g, m, &m.chains[xc].elements, &known)?;
    let v = sub3(g, geo.b, geo.r);
    let cr = sub3(g, end.t, geo.r);
    let vc = cross(g, v, cr);
    let h3 = dot3(g, geo.omega, vc);
    let (a1, a2) = (m.joints[j1].axis, m.joints[j2].axis);
    let w = [
        a1[1] * a2[2] - a1[2] * a2[1],
        a1[2] * a2[0] - a1[0] * a2[2],
        a1[0] * a2[1] - a1[1] * a2[0],
    ];
    let w = constant3(g, w);
    let r2 = axis_rotation(g, a2, known[j2]?);
    let z = mat_vec(g, &r2, geo.e);
    Some([h3, dot3(g, w, z)])
}

/// The spatial counterpart of [`super::assur::recognise`]: loops of the RSSR
/// kind solved in sequence, every other loop kept with Newton and why.
pub fn recognise(m: &Mechanism, home: &[f64]) -> Recognition {
    let (active, passive) = (m.active(), m.passive());
    let mut g = Graph::new();
    let mut bg = Graph::new();
    let mut known: Vec<Option<Id>> = vec![None; m.joints.len()];
    for (k, &a) in active.iter().enumerate() {
        known[a] = Some(g.joint(k));
    }
    let home_active: Vec<f64> = active.iter().map(|&a| home[a]).collect();
    let mut loops: Vec<Option<LoopMethod>> = vec![None; m.closures.len()];
    let (mut dyads, mut margins, mut indicator_ids, mut plus) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::<bool>::new());
    let mut progress = true;
    while progress {
        progress = false;
        for (ci, method) in loops.iter_mut().enumerate() {
            if method.is_some() {
                continue;
            }
            let Ok(l) = rssr_loop(m, ci, &known) else {
                continue;
            };
            let Some(geo) = geometry(&mut g, m, l, &known) else {
                continue;
            };
            let (jr, j1, j2) = (
                joint_at(m, l.revolute.0, l.revolute.1),
                joint_at(m, l.pair.0, l.pair.1),
                joint_at(m, l.pair.0, l.pair.1 + 1),
            );
            let n = active.len() + dyads.len();
            let sigma = [g.joint(n), g.joint(n + 1)];
            // The branch of each step from home: subproblem 3 first, then 2.
            let centres = [jr, j1, j2].map(|j| Some(g.home_value(j, home[j])));
            let raw = solve(&mut g, m, l, &geo, sigma, centres);
            let at = |g: &Graph, s3: bool, s2: bool, ids: &[Id]| {
                let mut p = plus.clone();
                p.extend([s3, s2]);
                let signs = p.iter().map(|&b| if b { 1.0 } else { -1.0 });
                let inputs: Vec<f64> = home_active.iter().copied().chain(signs).collect();
                Tape::new(g, ids).eval(&inputs, &[])
            };
            let d3 = |s3: bool| {
                angle_or_length_distance(m, jr, at(&g, s3, true, &[raw.revolute])[0], home[jr])
            };
            let s3 = d3(true) <= d3(false);
            let d2 = |s2: bool| {
                let v = at(&g, s3, s2, &raw.pair);
                angle_or_length_distance(m, j1, v[0], home[j1])
                    + angle_or_length_distance(m, j2, v[1], home[j2])
            };
            let s2 = d2(true) <= d2(false);
            let margin_ok = at(&g, s3, s2, &raw.margins);
            if !inside(DyadKind::RotationToDistance, margin_ok[0])
                || !inside(DyadKind::IntersectingAxes, margin_ok[1])
            {
                continue;
            }
            let Some(ind) = indicators(&mut bg, m, l) else {
                continue;
            };
            known[jr] = Some(raw.revolute);
            known[j1] = Some(raw.pair[0]);
            known[j2] = Some(raw.pair[1]);
            *method = Some(LoopMethod::ClosedForm(dyads.len()));
            dyads.push(Dyad {
                closure: ci,
                kind: DyadKind::RotationToDistance,
                joints: vec![jr],
                home_plus: s3,
            });
            dyads.push(Dyad {
                closure: ci,
                kind: DyadKind::IntersectingAxes,
                joints: vec![j1, j2],
                home_plus: s2,
            });
            margins.extend(raw.margins);
            indicator_ids.extend(ind);
            plus.extend([s3, s2]);
            progress = true;
        }
    }
    let loops: Vec<LoopMethod> = loops
        .into_iter()
        .enumerate()
        .map(|(ci, l)| {
            l.unwrap_or_else(|| {
                LoopMethod::Newton(
                    super::assur::platform_reason(m, m.closures[ci].chains.len()).unwrap_or_else(
                        || match rssr_loop(m, ci, &known) {
                            Err(why) => format!("spatial loop: {why}"),
                            Ok(_) => "spatial loop: degenerate at home (the distance or the universal joint's direction not reached)".into(),
                        },
                    ),
                )
            })
        })
        .collect();
    let all = !dyads.is_empty()
        && passive.iter().all(|&p| known[p].is_some())
        && loops.iter().all(|l| matches!(l, LoopMethod::ClosedForm(_)));
    let closed_form = all.then(|| ClosedForm {
        passive: passive.iter().filter_map(|&p| known[p]).collect(),
        graph: g,
        dyads,
        margins,
        branch_graph: bg,
        indicators: indicator_ids,
    });
    Recognition {
        loops,
        closed_form,
        mixed: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(g: &Graph, ids: &[Id], inputs: &[f64]) -> Vec<f64> {
        Tape::new(g, ids).eval(inputs, &[])
    }

    fn rot(a: [f64; 3], t: f64, v: [f64; 3]) -> [f64; 3] {
        let (c, s) = (t.cos(), t.sin());
        let k = a[0] * v[0] + a[1] * v[1] + a[2] * v[2];
        let x = [
            a[1] * v[2] - a[2] * v[1],
            a[2] * v[0] - a[0] * v[2],
            a[0] * v[1] - a[1] * v[0],
        ];
        [0, 1, 2].map(|i| v[i] * c + x[i] * s + a[i] * k * (1.0 - c))
    }

    fn unit(v: [f64; 3]) -> [f64; 3] {
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|x| x / n)
    }

    fn inputs3(g: &mut Graph, base: usize) -> Vec3 {
        [0, 1, 2].map(|k| g.joint(base + k))
    }

    #[test]
    fn a_spherical_joint_keeps_newton_and_says_why() {
        // An R-S-U-R loop: a real spherical joint at the crank, a universal
        // joint at the rocker, a pose closure (7 joints, 6 constraints).
        let text = "format: 1\nname: rsur\nspace: spatial\njoints:\n  t1: { type: revolute, actuated: true, home: 0.5 }\n  s: { type: spherical, home: [0, 0, 0] }\n  t2: { type: revolute, home: 0 }\n  u: { type: universal, home: [0, 0] }\nchains:\n  input:\n    - joint: t1\n    - translate: [0.4, 0, 0]\n    - joint: s\n    - translate: [0, 0, 1.3]\n  output:\n    - translate: [0.3, 0.2, 1.2]\n    - joint: t2\n    - translate: [0.7, 0, 0]\n    - joint: u\nclosures:\n  - chains: [input, output]\nend_effector: output\ntask: [y]\n";
        let m =
            crate::frontend::parse_mechanism("rsur.yaml", text).unwrap_or_else(|d| panic!("{d}"));
        let r = super::super::assur::recognise(&m, &m.home());
        assert!(r.closed_form.is_none());
        match &r.loops[0] {
            LoopMethod::Newton(why) => {
                assert!(why.contains("a pose closure"), "{why}");
                assert!(why.contains("spherical joint"), "{why}");
            }
            other => panic!("{other:?}"),
        }
        // The universal joint (two adjacent revolutes) is not one.
        let known = vec![None; m.joints.len()];
        assert!(spherical_in(&m, &m.chains[0].elements, &known));
        assert!(!spherical_in(&m, &m.chains[1].elements, &known));
    }

    #[test]
    fn subproblem_1_rotates_p_onto_q() {
        let mut g = Graph::new();
        let (w, u) = (unit([0.3, -0.5, 0.8]), [0.4, 1.1, -0.2]);
        let (wi, ui, vi) = (inputs3(&mut g, 0), inputs3(&mut g, 3), inputs3(&mut g, 6));
        let t = rotation_taking(&mut g, wi, ui, vi, None);
        for theta in [-2.9, -1.0, 0.3, 2.5] {
            let v = rot(w, theta, u);
            let x: Vec<f64> = w.iter().chain(&u).chain(&v).copied().collect();
            let got = eval(&g, &[t], &x)[0];
            assert!((got - theta).abs() < 1e-12, "{got} {theta}");
        }
    }

    #[test]
    fn subproblem_3_reaches_the_distance_on_both_branches() {
        let mut g = Graph::new();
        let (w, u, v) = (unit([0.2, 0.1, 1.0]), [0.7, 0.1, 0.3], [1.2, 0.9, -0.4]);
        let (wi, ui, vi) = (inputs3(&mut g, 0), inputs3(&mut g, 3), inputs3(&mut g, 6));
        let (d2, s) = (g.joint(9), g.joint(10));
        let t = rotation_to_distance(&mut g, wi, ui, vi, d2, s, None);
        let dist = |a: [f64; 3], b: [f64; 3]| {
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
        };
        let mut roots = Vec::new();
        for sign in [1.0, -1.0] {
            let delta: f64 = 1.5;
            let x: Vec<f64> = w
                .iter()
                .chain(&u)
                .chain(&v)
                .copied()
                .chain([delta * delta, sign])
                .collect();
            let out = eval(&g, &[t.angle, t.cos, t.sin, t.margin], &x);
            assert!(out[3] > 0.0);
            assert!((dist(rot(w, out[0], u), v) - delta).abs() < 1e-12);
            assert!((out[1] - out[0].cos()).abs() < 1e-12 && (out[2] - out[0].sin()).abs() < 1e-12);
            roots.push(out[0]);
        }
        assert!((roots[0] - roots[1]).abs() > 1e-3, "two roots {roots:?}");
        // Too far: the margin is negative.
        let x: Vec<f64> = w
            .iter()
            .chain(&u)
            .chain(&v)
            .copied()
            .chain([25.0, 1.0])
            .collect();
        assert!(eval(&g, &[t.margin], &x)[0] < 0.0);
    }

    #[test]
    fn subproblem_2_takes_p_onto_q_on_both_branches() {
        let axes = [[1.0, 0.0, 0.0], unit([0.2, 1.0, 0.1])];
        let mut g = Graph::new();
        let (pi, qi, s) = (inputs3(&mut g, 0), inputs3(&mut g, 3), g.joint(6));
        let two = intersecting_axes(&mut g, axes, pi, qi, s, [None, None]);
        let p = [0.1, 0.2, 1.3];
        let q = rot(axes[0], 0.7, rot(axes[1], -0.4, p));
        let mut sols = Vec::new();
        for sign in [1.0, -1.0] {
            let x: Vec<f64> = p.iter().chain(&q).copied().chain([sign]).collect();
            let out = eval(&g, &[two.first, two.second, two.margin], &x);
            assert!(out[2] > 0.0);
            let got = rot(axes[0], out[0], rot(axes[1], out[1], p));
            for k in 0..3 {
                assert!((got[k] - q[k]).abs() < 1e-12, "{got:?} {q:?}");
            }
            sols.push((out[0], out[1]));
        }
        assert!(sols
            .iter()
            .any(|&(a, b)| (a - 0.7).abs() < 1e-12 && (b + 0.4).abs() < 1e-12));
        assert!((sols[0].0 - sols[1].0).abs() > 1e-3);
    }
}
