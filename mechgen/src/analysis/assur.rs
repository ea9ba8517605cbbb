//! Closed-form loop closures (paper Remark 2): planar loops solved in sequence
//! as Assur groups of class II, i.e. dyads.
//!
//! A loop of two chains is the cyclic product T_ref · T_k⁻¹ = I (a position
//! closure adds a free revolute where the end points meet). Once the active
//! joints and the loops solved before are substituted, a loop with exactly
//! three unknown joints is a dyad: three revolutes (RRR) meet as a
//! circle–circle intersection, two revolutes and a prismatic joint (RRP, RPR,
//! PRR: cyclic rotations of one another) as a circle–line intersection. Each
//! has two solutions, the sign of one square root; the sign home is on is the
//! dyad's branch. Loops that never come down to three unknowns (a platform's
//! three-chain closure, a triad) keep Newton.
//!
//! The expressions are built in the symbolic IR over the inputs
//! `[θ_a…, σ_1…]`: the active joints, then one branch sign σ_k = ±1 per dyad.

use crate::ir::graph::{Graph, Id, Op, Polar};
use crate::ir::lower::lower_expr;
use crate::ir::Tape;
use crate::model::{Constrain, Element, JointKind, Mechanism, Rotation, Space};
use std::f64::consts::PI;

/// The kind of a dyad, by the joints of its loop in cyclic order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DyadKind {
    /// Three revolutes: circle–circle intersection.
    Rrr,
    /// Two revolutes and a prismatic joint: circle–line intersection.
    Rrp,
    /// A revolute and two prismatic joints (RPP, PRP, PPR: cyclic rotations of
    /// one another): the angle from the loop's angle equation, the slides from
    /// a line–line intersection; one solution, no square root.
    Rpp,
    /// Spatial: a revolute whose point must reach a distance (Paden–Kahan
    /// subproblem 3, [`super::paden_kahan`]), the output of an RSSR loop.
    RotationToDistance,
    /// Spatial: two intersecting revolute axes (a universal joint) taking a
    /// point onto a direction (Paden–Kahan subproblem 2).
    IntersectingAxes,
}

impl DyadKind {
    pub fn describe(self) -> &'static str {
        match self {
            DyadKind::Rrr => "RRR dyad, circle-circle intersection",
            DyadKind::Rrp => "RRP dyad, circle-line intersection",
            DyadKind::Rpp => "RPP dyad, line-line intersection",
            DyadKind::RotationToDistance => {
                "RSSR output, rotation to a distance (Paden-Kahan subproblem 3)"
            }
            DyadKind::IntersectingAxes => {
                "universal joint, two intersecting axes (Paden-Kahan subproblem 2)"
            }
        }
    }

    /// Whether the dyad has two solutions (a square root, a branch).
    pub fn has_branch(self) -> bool {
        self != DyadKind::Rpp
    }
}

/// One dyad of the closed form, in solving order.
#[derive(Clone, Debug, PartialEq)]
pub struct Dyad {
    /// The closure (loop) it closes.
    pub closure: usize,
    pub kind: DyadKind,
    /// The passive joints it gives, in cyclic order (a position closure's free
    /// angle is not one of them).
    pub joints: Vec<usize>,
    /// The sign of the square root at home: true for `+`.
    pub home_plus: bool,
}

/// How the generated code closes one loop.
#[derive(Clone, Debug, PartialEq)]
pub enum LoopMethod {
    /// Closed form: the index of its dyad.
    ClosedForm(usize),
    /// Newton, and why there is no closed form.
    Newton(String),
}

/// The closed form of every passive joint.
#[derive(Clone, Debug)]
pub struct ClosedForm {
    /// Inputs: `Joint(k)` is θ_a[k] for k < n_a, the sign σ of dyad k − n_a after.
    pub graph: Graph,
    pub dyads: Vec<Dyad>,
    /// θ_p, in the order of [`Mechanism::passive`].
    pub passive: Vec<Id>,
    /// Per dyad: the argument of its square root, ≥ 0 inside the workspace
    /// (a line–line dyad: the squared determinant of its two lines' directions,
    /// > 0 unless they are parallel).
    pub margins: Vec<Id>,
    /// Inputs: `Joint(j)` is θ_j of the whole joint vector.
    pub branch_graph: Graph,
    /// Per dyad, in `branch_graph`: the branch indicator of a configuration,
    /// σ·√margin (the signed height of the dyad's triangle, or the signed
    /// offset along the slider from the line's foot): its sign is the branch.
    pub indicators: Vec<Id>,
}

/// The closed form evaluated numerically, for the tests against Newton.
#[cfg(test)]
impl ClosedForm {
    /// Evaluate at the active joints with the given branch signs: θ_p, or the
    /// first dyad whose margin is negative with that margin.
    pub fn eval(&self, active: &[f64], plus: &[bool]) -> Result<Vec<f64>, (usize, f64)> {
        let inputs = inputs(active, plus);
        let margins = Tape::new(&self.graph, &self.margins).eval(&inputs, &[]);
        if let Some((k, &mk)) = margins
            .iter()
            .enumerate()
            .find(|&(k, m)| !inside(self.dyads[k].kind, *m))
        {
            return Err((k, mk));
        }
        Ok(Tape::new(&self.graph, &self.passive).eval(&inputs, &[]))
    }

    /// The branch signs home is on.
    pub fn home_branch(&self) -> Vec<bool> {
        self.dyads.iter().map(|d| d.home_plus).collect()
    }
}

/// What the recogniser found: a method per loop, and the closed form when every
/// loop has one, or the part of it that the dyads give when only some have.
#[derive(Clone, Debug)]
pub struct Recognition {
    pub loops: Vec<LoopMethod>,
    pub closed_form: Option<ClosedForm>,
    pub mixed: Option<super::mixed::Mixed>,
}

/// Whether a dyad's margin is inside the workspace: ≥ 0 (> 0 for a line–line
/// dyad, whose margin is zero when its lines are parallel); false for NaN.
pub fn inside(kind: DyadKind, margin: f64) -> bool {
    match kind {
        DyadKind::Rpp => margin > 0.0,
        _ => margin >= 0.0,
    }
}

fn inputs(active: &[f64], plus: &[bool]) -> Vec<f64> {
    let signs = plus.iter().map(|&p| if p { 1.0 } else { -1.0 });
    active.iter().copied().chain(signs).collect()
}

/// A planar transform x ↦ R(angle) x + t.
#[derive(Clone, Copy, Debug)]
struct Tf {
    angle: Id,
    t: [Id; 2],
}

fn rot(g: &mut Graph, angle: Id, v: [Id; 2]) -> [Id; 2] {
    if g.value(angle) == Some(0.0) {
        return v;
    }
    let (c, s) = (g.cos(angle), g.sin(angle));
    let (cx, sy, sx, cy) = (
        g.mul(c, v[0]),
        g.mul(s, v[1]),
        g.mul(s, v[0]),
        g.mul(c, v[1]),
    );
    [g.sub(cx, sy), g.add(sx, cy)]
}

fn neg2(g: &mut Graph, v: [Id; 2]) -> [Id; 2] {
    [g.neg(v[0]), g.neg(v[1])]
}

fn dot2(g: &mut Graph, a: [Id; 2], b: [Id; 2]) -> Id {
    g.dot(&a, &b)
}

/// a × b (the z component).
fn cross2(g: &mut Graph, a: [Id; 2], b: [Id; 2]) -> Id {
    let (p, q) = (g.mul(a[0], b[1]), g.mul(a[1], b[0]));
    g.sub(p, q)
}

impl Tf {
    fn identity(g: &mut Graph) -> Tf {
        let z = g.zero();
        Tf {
            angle: z,
            t: [z, z],
        }
    }

    fn then(self, g: &mut Graph, b: Tf) -> Tf {
        let r = rot(g, self.angle, b.t);
        Tf {
            angle: add_folded(g, self.angle, b.angle),
            t: [
                add_folded(g, self.t[0], r[0]),
                add_folded(g, self.t[1], r[1]),
            ],
        }
    }

    fn inverse(self, g: &mut Graph) -> Tf {
        let angle = g.neg(self.angle);
        let r = rot(g, angle, self.t);
        Tf {
            angle,
            t: neg2(g, r),
        }
    }
}

/// a + b, with a constant a folded into the constant term of b = c + x.
fn add_folded(g: &mut Graph, a: Id, b: Id) -> Id {
    if let (Some(k), (Some(x), c)) = (g.value(a), split_constant(g, b)) {
        if c != 0.0 {
            let kc = g.constant((k + c).abs());
            return if k + c < 0.0 {
                g.sub(x, kc)
            } else {
                g.add(kc, x)
            };
        }
    }
    g.add(a, b)
}

/// An unknown joint of a loop: x = sign·θ_joint is its variable in the cycle.
#[derive(Clone, Copy, Debug)]
struct Unknown {
    /// None: the free angle of a position closure.
    joint: Option<usize>,
    /// The unit axis (local) of a prismatic joint.
    prismatic: Option<[Id; 2]>,
    sign: f64,
}

/// The loop as unknowns, each followed by the known transform up to the next
/// (cyclically: the last one wraps round to the first).
struct Cycle {
    links: Vec<(Unknown, Tf)>,
}

enum Item {
    Fixed(Tf),
    Unknown(Unknown),
}

pub fn recognise(m: &Mechanism, home: &[f64]) -> Recognition {
    let newton = |why: &str| Recognition {
        loops: m
            .closures
            .iter()
            .map(|c| LoopMethod::Newton(platform_reason(m, c.chains.len()).unwrap_or(why.into())))
            .collect(),
        closed_form: None,
        mixed: None,
    };
    if !m.runtime_parameters().is_empty() {
        return newton("runtime parameters: the closed form is generated for constant geometry");
    }
    if m.has_coupled() {
        return newton(
            "a chain has a coupled joint (`mimic:`): the closed forms take joints of θ only",
        );
    }
    if m.space != Space::Planar {
        return super::paden_kahan::recognise(m, home);
    }
    let (active, passive) = (m.active(), m.passive());
    let mut g = Graph::new();
    let mut bg = Graph::new();
    let mut indicators = Vec::new();
    // The value of each joint as a node, once known.
    let mut known: Vec<Option<Id>> = vec![None; m.joints.len()];
    for (k, &a) in active.iter().enumerate() {
        known[a] = Some(g.joint(k));
    }
    let home_active: Vec<f64> = active.iter().map(|&a| home[a]).collect();
    let mut loops: Vec<Option<LoopMethod>> = vec![None; m.closures.len()];
    let mut dyads = Vec::new();
    let mut margins = Vec::new();
    let mut plus = Vec::new();
    let mut progress = true;
    while progress {
        progress = false;
        for (ci, closure) in m.closures.iter().enumerate() {
            // A closure with dependent rows dropped keeps Newton: the dyad
            // forms solve every written row.
            if loops[ci].is_some() || closure.chains.len() != 2 || closure.selection.is_some() {
                continue;
            }
            let Some(cycle) = cycle(&mut g, m, ci, &known) else {
                continue;
            };
            if cycle.links.len() != 3 {
                continue;
            }
            let sigma = g.joint(active.len() + dyads.len());
            // First pass: the raw solution, to see which branch home is on.
            let Some(raw) = solve_dyad(&mut g, &cycle, sigma, None) else {
                continue;
            };
            let at_home = |g: &Graph, sign: bool, ids: &[Id]| {
                let mut p = plus.clone();
                p.push(sign);
                let inputs = inputs(&home_active, &p);
                (Tape::new(g, ids).eval(&inputs, &[]), inputs)
            };
            let ids: Vec<Id> = raw.values.iter().map(|&(_, id)| id).collect();
            let distance = |sign: bool| {
                at_home(&g, sign, &ids)
                    .0
                    .iter()
                    .zip(&raw.values)
                    .map(|(&x, &(j, _))| angle_or_length_distance(m, j, x, home[j]))
                    .sum::<f64>()
            };
            let home_plus = distance(true) <= distance(false);
            // Second pass: every variable of the loop put near its value at home
            // on home's branch.
            let (x, inputs) = at_home(&g, home_plus, &raw.x);
            // A joint's variable is centred on its home; the free angle of a
            // position closure on its value there.
            let x = [0, 1, 2].map(|k| match raw.units[k].joint {
                Some(j) => raw.units[k].sign * home[j],
                None => x[k],
            });
            let centre = Centre {
                x,
                inputs,
                dyad: dyads.len(),
            };
            let Some(solved) = solve_dyad(&mut g, &cycle, sigma, Some(&centre)) else {
                continue;
            };
            let own: Vec<usize> = solved.values.iter().map(|&(j, _)| j).collect();
            let Some(indicator) = branch_indicator(&mut bg, m, ci, &own, solved.kind) else {
                continue;
            };
            indicators.push(indicator);
            plus.push(home_plus);
            let values = solved.values;
            for &(j, id) in &values {
                known[j] = Some(id);
            }
            loops[ci] = Some(LoopMethod::ClosedForm(dyads.len()));
            dyads.push(Dyad {
                closure: ci,
                kind: solved.kind,
                joints: values.iter().map(|&(j, _)| j).collect(),
                home_plus,
            });
            margins.push(solved.margin);
            progress = true;
        }
    }
    let unsolved: Vec<usize> = (0..loops.len()).filter(|&ci| loops[ci].is_none()).collect();
    let loops: Vec<LoopMethod> = loops
        .into_iter()
        .enumerate()
        .map(|(ci, l)| {
            l.unwrap_or_else(|| {
                let why = newton_reason(&mut g, m, ci, &known);
                LoopMethod::Newton(match dyad_after_newton(m, ci, &known, &unsolved) {
                    true => format!("{why}; it would have 3 if the other loops left to Newton were solved first, but a closed form fed by Newton's joints is not generated"),
                    false => why,
                })
            })
        })
        .collect();
    let solved: Vec<usize> = passive
        .iter()
        .copied()
        .filter(|&p| known[p].is_some())
        .collect();
    let all = solved.len() == passive.len()
        && loops.iter().all(|l| matches!(l, LoopMethod::ClosedForm(_)));
    let cf = ClosedForm {
        passive: solved.iter().filter_map(|&p| known[p]).collect(),
        graph: g,
        dyads,
        margins,
        branch_graph: bg,
        indicators,
    };
    let (closed_form, mixed) = if all {
        (Some(cf), None)
    } else {
        (None, super::mixed::split(m, &loops, solved, cf))
    };
    Recognition {
        loops,
        closed_form,
        mixed,
    }
}

/// The distance of x from h: on the circle for a revolute joint.
pub(super) fn angle_or_length_distance(m: &Mechanism, j: usize, x: f64, h: f64) -> f64 {
    match m.joints[j].kind {
        JointKind::Revolute => {
            let d = (x - h).rem_euclid(2.0 * PI);
            d.min(2.0 * PI - d)
        }
        JointKind::Prismatic => (x - h).abs(),
    }
}

/// Why a closure of more than two chains (a parallel platform) keeps Newton.
pub(super) fn platform_reason(m: &Mechanism, chains: usize) -> Option<String> {
    let modes = match (m.space, chains) {
        (Space::Spatial, 6) => " (up to 40 real assembly modes for a 6-6 Gough-Stewart platform)",
        (Space::Planar, 3) => " (up to 6 real assembly modes for a 3-RPR platform)",
        (Space::Spatial, 3) => " (a Delta robot's is a three-sphere intersection, whose closed form is not generated; a 3-RPS has up to 16 assembly modes)",
        _ => "",
    };
    (chains > 2).then(|| {
        format!("a closure of {chains} chains (a parallel platform): the forward direction, legs to pose, has no closed form in general{modes}")
    })
}

fn newton_reason(g: &mut Graph, m: &Mechanism, ci: usize, known: &[Option<Id>]) -> String {
    if let Some(why) = platform_reason(m, m.closures[ci].chains.len()) {
        return why;
    }
    match cycle(g, m, ci, known) {
        None => "a passive joint appears twice in the loop".into(),
        Some(c) if c.links.is_empty() => "no passive joints in the loop: nothing to solve".into(),
        Some(c) if c.links.len() != 3 => format!(
            "{} unknown joints in the loop once the others are solved (a dyad has 3)",
            c.links.len()
        ),
        Some(_) => "degenerate dyad at home (coincident joints or three sliders)".into(),
    }
}

/// Whether loop `ci` of two chains, which no dyad closes, would be one once
/// the joints of the other loops left to Newton (`unsolved`) were known.
fn dyad_after_newton(m: &Mechanism, ci: usize, known: &[Option<Id>], unsolved: &[usize]) -> bool {
    // A scratch graph: only the count of unknowns is wanted.
    let mut g = Graph::new();
    let mut after: Vec<Option<Id>> = (0..known.len())
        .map(|j| known[j].map(|_| g.joint(j)))
        .collect();
    for &other in unsolved.iter().filter(|&&o| o != ci) {
        let Some(c) = cycle(&mut g, m, other, &after.clone()) else {
            continue;
        };
        for (u, _) in c.links {
            if let Some(j) = u.joint {
                after[j] = Some(g.joint(j));
            }
        }
    }
    m.closures[ci].chains.len() == 2
        && cycle(&mut g, m, ci, &after).is_some_and(|c| c.links.len() == 3)
}

/// The loop of closure `ci` (two chains, their common prefix dropped) as a
/// cycle of unknowns and known transforms; None when an unknown repeats.
fn cycle(g: &mut Graph, m: &Mechanism, ci: usize, known: &[Option<Id>]) -> Option<Cycle> {
    let closure = &m.closures[ci];
    let (a, b) = (
        &m.chains[closure.chains[0]].elements,
        &m.chains[closure.chains[1]].elements,
    );
    let common = a.iter().zip(b).take_while(|(x, y)| x == y).count();
    let mut items = Vec::new();
    for e in &a[common..] {
        items.push(item(g, m, e, known, false)?);
    }
    if closure.constrain == Constrain::Position {
        items.push(Item::Unknown(Unknown {
            joint: None,
            prismatic: None,
            sign: 1.0,
        }));
    }
    for e in b[common..].iter().rev() {
        items.push(item(g, m, e, known, true)?);
    }
    let mut seen = Vec::new();
    for it in &items {
        if let Item::Unknown(Unknown { joint: Some(j), .. }) = it {
            if seen.contains(j) {
                return None;
            }
            seen.push(*j);
        }
    }
    // Fold the known transforms between unknowns; the leading ones wrap round
    // to the end.
    let mut lead = Tf::identity(g);
    let mut links: Vec<(Unknown, Tf)> = Vec::new();
    for it in items {
        match it {
            Item::Fixed(t) => match links.last_mut() {
                Some((_, after)) => *after = after.then(g, t),
                None => lead = lead.then(g, t),
            },
            Item::Unknown(u) => {
                let id = Tf::identity(g);
                links.push((u, id));
            }
        }
    }
    if let Some((_, after)) = links.last_mut() {
        *after = after.then(g, lead);
    }
    Some(Cycle { links })
}

/// One element of a chain as a known transform or an unknown joint; `inverse`
/// for the second chain, walked backwards.
fn item(
    g: &mut Graph,
    m: &Mechanism,
    e: &Element,
    known: &[Option<Id>],
    inverse: bool,
) -> Option<Item> {
    let z = g.zero();
    let tf = match e {
        Element::Translate(t) => Tf {
            angle: z,
            t: [lower_expr(g, &t[0]).ok()?, lower_expr(g, &t[1]).ok()?],
        },
        Element::Rotate(Rotation::Planar(a)) => Tf {
            angle: lower_expr(g, a).ok()?,
            t: [z, z],
        },
        // refused before: `Mechanism::has_coupled`
        Element::Rotate(_) | Element::Coupled(_) => return None,
        Element::Joint(j) => {
            let joint = &m.joints[*j];
            let axis = [g.constant(joint.axis[0]), g.constant(joint.axis[1])];
            match known[*j] {
                Some(q) => match joint.kind {
                    JointKind::Revolute => Tf {
                        angle: q,
                        t: [z, z],
                    },
                    JointKind::Prismatic => Tf {
                        angle: z,
                        t: [g.mul(axis[0], q), g.mul(axis[1], q)],
                    },
                },
                None => {
                    return Some(Item::Unknown(Unknown {
                        joint: Some(*j),
                        prismatic: (joint.kind == JointKind::Prismatic).then_some(axis),
                        sign: if inverse { -1.0 } else { 1.0 },
                    }))
                }
            }
        }
    };
    Some(Item::Fixed(if inverse { tf.inverse(g) } else { tf }))
}

/// The branch indicator of the dyad of closure `ci` giving the joints `own`,
/// over the whole joint vector (every other joint known): the sign that
/// selects its branch, read off a configuration.
///
/// RRR: h = σ√margin is the orientation of the triangle of the three joints,
/// (P₃ − P₁) × (P₂ − P₁), the same for each cyclic start; from the unknown k
/// that is a joint (x_k = ±θ_k) and the link before it,
/// h = −(R(−β_{k−1}) t_{k−1}) × (R(x_k) t_k). RRP: y + c₀·w = σ√margin
/// (the slider's offset from the foot of the circle's centre on its line).
/// RPP has one solution: 1, always the branch `+`.
fn branch_indicator(
    g: &mut Graph,
    m: &Mechanism,
    ci: usize,
    own: &[usize],
    kind: DyadKind,
) -> Option<Id> {
    let known: Vec<Option<Id>> = (0..m.joints.len())
        .map(|j| (!own.contains(&j)).then(|| g.joint(j)))
        .collect();
    let c = cycle(g, m, ci, &known)?;
    if c.links.len() != 3 {
        return None;
    }
    let variable = |g: &mut Graph, u: Unknown| {
        u.joint.map(|j| {
            let q = g.joint(j);
            signed(g, q, u.sign)
        })
    };
    match kind {
        DyadKind::Rrr => {
            let k = (0..3).find(|&k| c.links[k].0.joint.is_some())?;
            let (uk, bk) = c.links[k];
            let (_, prev) = c.links[(k + 2) % 3];
            let xk = variable(g, uk)?;
            let nb = g.neg(prev.angle);
            let a = rot(g, nb, prev.t);
            let b = rot(g, xk, bk.t);
            let h = cross2(g, a, b);
            Some(g.neg(h))
        }
        DyadKind::Rrp => {
            let p = (0..3).find(|&k| c.links[k].0.prismatic.is_some())?;
            let s = (p + 1) % 3;
            let line = slider_line(g, &c, s);
            let y = variable(g, c.links[p].0)?;
            Some(g.add(y, line.cw))
        }
        DyadKind::Rpp => Some(g.one()),
        // Spatial loops have their own indicators (paden_kahan).
        DyadKind::RotationToDistance | DyadKind::IntersectingAxes => None,
    }
}

/// A dyad solved: its margin, the loop's variables x (in the order of the
/// rotated cycle) and the real joints' values θ = sign · x.
struct Solved {
    kind: DyadKind,
    margin: Id,
    x: [Id; 3],
    /// The unknowns of `x`.
    units: [Unknown; 3],
    /// (joint, θ_joint), in cyclic order.
    values: Vec<(usize, Id)>,
}

/// The values of the loop's variables at home on home's branch, and the
/// inputs there: where the second pass puts each variable.
struct Centre {
    x: [f64; 3],
    inputs: Vec<f64>,
    /// The index of the dyad, which names the centres in the generated code.
    dyad: usize,
}

fn solve_dyad(g: &mut Graph, c: &Cycle, sigma: Id, centre: Option<&Centre>) -> Option<Solved> {
    let prismatic: Vec<usize> = (0..3)
        .filter(|&i| c.links[i].0.prismatic.is_some())
        .collect();
    // Lengths are checked at home (any branch: the links do not depend on it).
    let at_home = |g: &Graph, id: Id| match centre {
        Some(ct) => Tape::new(g, &[id]).eval(&ct.inputs, &[])[0],
        None => 1.0,
    };
    let nonzero = |g: &mut Graph, t: [Id; 2]| {
        let l = dot2(g, t, t);
        g.value(l) != Some(0.0) && at_home(g, l) > 1e-18
    };
    match prismatic.len() {
        0 => {
            // Start where both links are known constants when possible.
            let starts: Vec<usize> = (0..3)
                .filter(|&s| {
                    let (b1, b2) = (c.links[s].1, c.links[(s + 1) % 3].1);
                    nonzero(g, b1.t) && nonzero(g, b2.t)
                })
                .collect();
            let s = starts
                .iter()
                .copied()
                .find(|&s| {
                    let (b1, b2) = (c.links[s].1, c.links[(s + 1) % 3].1);
                    b1.t.iter().chain(&b2.t).all(|&v| g.value(v).is_some())
                })
                .or(starts.first().copied())?;
            Some(rrr(g, c, s, sigma, centre))
        }
        1 => {
            // R(x1) B1 R(x2) B2 P(y) B3: start after the prismatic joint.
            let s = (prismatic[0] + 1) % 3;
            nonzero(g, c.links[s].1.t).then(|| rrp(g, c, s, sigma, centre))
        }
        2 => {
            // R(x1) B1 P(y2) B2 P(y3) B3: start at the revolute.
            let s = (0..3).find(|&k| c.links[k].0.prismatic.is_none())?;
            rpp(g, c, s, centre)
        }
        _ => None,
    }
}

/// atan2(y, x), within π of `centre` when there is one.
pub(super) fn atan2_near(g: &mut Graph, y: Id, x: Id, centre: Option<Id>) -> Id {
    let zero = g.zero();
    atan2_var(g, y, x, zero, centre, None)
}

/// x = atan2(y, x) + offset. Near a centre c: c + atan2 of (x, y) rotated by
/// (offset − c), whose cut lies opposite c, so that x is within π of c and
/// continuous around it. The constant part of the offset is folded into the
/// rotation; a variable part (a known angle) rotates by its own sin and cos,
/// shared with the loop's other terms. What is known of x (the offset plus
/// atan2(y, x), and `norm` = √(x² + y²) where the dyad has it without a
/// square root: the product of two link lengths) is noted on it for the
/// closed-form pose ([`Graph::note_polar`]).
fn atan2_var(g: &mut Graph, y: Id, x: Id, offset: Id, centre: Option<Id>, norm: Option<Id>) -> Id {
    let angle = match centre {
        None => {
            let at = g.atan2(y, x);
            g.add(at, offset)
        }
        Some(cc) => {
            let (variable, constant) = split_constant(g, offset);
            let constant = g.constant(constant);
            let delta = g.sub(constant, cc);
            let [xr, yr] = rot(g, delta, [x, y]);
            let [xr, yr] = match variable {
                Some(v) => rot(g, v, [xr, yr]),
                None => [xr, yr],
            };
            let at = g.atan2(yr, xr);
            g.add(cc, at)
        }
    };
    let polar = Polar { y, x, offset, norm };
    // (atan2(0, 1) + offset is the offset itself: nothing to note.)
    if angle != offset {
        g.note_polar(angle, polar);
    }
    angle
}

/// An angle as its variable part and its constant part.
fn split_constant(g: &mut Graph, id: Id) -> (Option<Id>, f64) {
    if let Some(v) = g.value(id) {
        return (None, v);
    }
    match g.op(id) {
        Op::Add(a, b) => match (g.value(a), g.value(b)) {
            (Some(k), None) => (Some(b), k),
            (None, Some(k)) => (Some(a), k),
            _ => (Some(id), 0.0),
        },
        Op::Sub(a, b) => match (g.value(a), g.value(b)) {
            (None, Some(k)) => (Some(a), -k),
            (Some(k), None) => (Some(g.neg(b)), k),
            _ => (Some(id), 0.0),
        },
        _ => (Some(id), 0.0),
    }
}

/// The centre of variable `k`: a named constant (it moves with `HOME`).
fn centre_of(g: &mut Graph, centre: Option<&Centre>, k: usize) -> Option<Id> {
    centre.map(|c| g.centre(c.dyad, k, c.x[k]))
}

/// R(x1) B1 R(x2) B2 R(x3) C = I in the frame of joint 1: P2 = R(x1) t1 on the
/// circle |P2| = |t1| and the circle |P3 − P2| = |t2| about P3 = t(C⁻¹).
fn rrr(g: &mut Graph, c: &Cycle, s: usize, sigma: Id, centre: Option<&Centre>) -> Solved {
    let (u1, b1) = c.links[s];
    let (u2, b2) = c.links[(s + 1) % 3];
    let (u3, cc) = c.links[(s + 2) % 3];
    let (t1, t2) = (b1.t, b2.t);
    let ng = g.neg(cc.angle);
    let r = rot(g, ng, cc.t);
    let p3 = neg2(g, r);
    let l1s = dot2(g, t1, t1);
    let l2s = dot2(g, t2, t2);
    let d2 = dot2(g, p3, p3);
    // k = (L1² − L2² + D²)/2, margin = L1² D² − k² (= h² D²).
    let half = g.constant(0.5);
    let diff = g.sub(l1s, l2s);
    let sum = g.add(diff, d2);
    let k = g.mul(sum, half);
    let (a, kk) = (g.mul(l1s, d2), g.mul(k, k));
    let margin = g.sub(a, kk);
    let root = g.sqrt(margin);
    let h = g.mul(sigma, root);
    // P2 = (k P3 + h perp(P3)) / D², perp(P3) = (−P3y, P3x).
    let (kx, hy, ky, hx) = (
        g.mul(k, p3[0]),
        g.mul(h, p3[1]),
        g.mul(k, p3[1]),
        g.mul(h, p3[0]),
    );
    let (nx, ny) = (g.sub(kx, hy), g.add(ky, hx));
    // One division: 1/D², shared by both coordinates (and their rates).
    let one = g.one();
    let inv = g.div(one, d2);
    let p2 = [g.mul(nx, inv), g.mul(ny, inv)];
    let d = [g.sub(p3[0], p2[0]), g.sub(p3[1], p2[1])];
    // x1: the angle from t1 to P2; x2 = ∠(P2, d) + ∠t1 − ∠t2 − β1.
    let zero = g.zero();
    let (y1, c1) = (cross2(g, t1, p2), dot2(g, t1, p2));
    let at = centre_of(g, centre, 0);
    // |t1| |P2| = L1², |P2| |d| = L1 L2, |t2| |d| = L2²: the circles'.
    let x1 = atan2_var(g, y1, c1, zero, at, Some(l1s));
    let (y2, c2) = (cross2(g, p2, d), dot2(g, p2, d));
    let a1 = g.atan2(t1[1], t1[0]);
    let a2 = g.atan2(t2[1], t2[0]);
    let o = g.sub(a1, a2);
    let offset2 = g.sub(o, b1.angle);
    let at = centre_of(g, centre, 1);
    let l12 = g.mul(l1s, l2s);
    let l12 = g.sqrt(l12);
    let x2 = atan2_var(g, y2, c2, offset2, at, Some(l12));
    // x3 = −(ψ + β2 + γ) from the loop's angle equation, ψ = x1 + β1 + x2
    // the angle from t2 to d.
    let (y3, c3) = (cross2(g, t2, d), dot2(g, t2, d));
    let ny3 = g.neg(y3);
    let s3 = g.add(b2.angle, cc.angle);
    let offset3 = g.neg(s3);
    let at = centre_of(g, centre, 2);
    let x3 = atan2_var(g, ny3, c3, offset3, at, Some(l2s));
    collect(g, DyadKind::Rrr, margin, [(u1, x1), (u2, x2), (u3, x3)])
}

/// The line of an RRP dyad's slider in the frame of joint 1: P2 = c0 + y w,
/// with φ = x1 + β1 + x2 from the angle equation and cw = c0·w.
struct SliderLine {
    phi: Id,
    c0: [Id; 2],
    w: [Id; 2],
    cw: Id,
}

/// R(x1) B1 R(x2) B2 P(y) B3 = I, started at s (after the prismatic joint).
fn slider_line(g: &mut Graph, c: &Cycle, s: usize) -> SliderLine {
    let (_, b2) = c.links[(s + 1) % 3];
    let (up, b3) = c.links[(s + 2) % 3];
    let zero = g.zero();
    let axis = up.prismatic.unwrap_or([zero, zero]);
    let s23 = g.add(b2.angle, b3.angle);
    let phi = g.neg(s23);
    let nb3 = g.neg(b3.angle);
    let rt2 = rot(g, phi, b2.t);
    let rt3 = rot(g, nb3, b3.t);
    let c0 = [g.add(rt2[0], rt3[0]), g.add(rt2[1], rt3[1])];
    let c0 = neg2(g, c0);
    let ra = rot(g, nb3, axis);
    let w = neg2(g, ra);
    let cw = dot2(g, c0, w);
    SliderLine { phi, c0, w, cw }
}

/// R(x1) B1 R(x2) B2 P(y) B3 = I: the angle equation gives φ = x1 + β1 + x2
/// = −(β2 + β3); then P2 = R(x1) t1 = c0 + y w is a line meeting the circle
/// |P2| = |t1|.
fn rrp(g: &mut Graph, c: &Cycle, s: usize, sigma: Id, centre: Option<&Centre>) -> Solved {
    let (u1, b1) = c.links[s];
    let (u2, _) = c.links[(s + 1) % 3];
    let (up, _) = c.links[(s + 2) % 3];
    let t1 = b1.t;
    let SliderLine { phi, c0, w, cw } = slider_line(g, c, s);
    // y² + 2 y (c0·w) + |c0|² − L1² = 0.
    let c2 = dot2(g, c0, c0);
    let l1s = dot2(g, t1, t1);
    let cw2 = g.mul(cw, cw);
    let e = g.sub(cw2, c2);
    let margin = g.add(e, l1s);
    let root = g.sqrt(margin);
    let h = g.mul(sigma, root);
    let y = g.sub(h, cw);
    let (wx, wy) = (g.mul(y, w[0]), g.mul(y, w[1]));
    let p2 = [g.add(c0[0], wx), g.add(c0[1], wy)];
    let zero = g.zero();
    let (y1, c1) = (cross2(g, t1, p2), dot2(g, t1, p2));
    let at = centre_of(g, centre, 0);
    // |t1| |P2| = L1² (P2 on the circle, w a unit axis).
    let x1 = atan2_var(g, y1, c1, zero, at, Some(l1s));
    // x2 = φ − β1 − x1.
    let ny1 = g.neg(y1);
    let offset2 = g.sub(phi, b1.angle);
    let at = centre_of(g, centre, 1);
    let x2 = atan2_var(g, ny1, c1, offset2, at, Some(l1s));
    collect(g, DyadKind::Rrp, margin, [(u1, x1), (u2, x2), (up, y)])
}

/// R(x1) B1 P(y2) B2 P(y3) B3 = I: the angle equation gives
/// x1 = −(β1 + β2 + β3); the translation, y2 A + y3 B = −c with
/// A = R(β1) a2, B = R(β1 + β2) a3, c = t1 + R(β1) t2 + R(β1 + β2) t3, is
/// the intersection of two lines, by Cramer's rule with det = A × B:
/// y2 = (B × c)/det, y3 = (c × A)/det. The margin is det², zero for parallel
/// lines (at home it must not be). None when the axes are not known constants
/// or are parallel at home.
fn rpp(g: &mut Graph, c: &Cycle, s: usize, centre: Option<&Centre>) -> Option<Solved> {
    let (ur, b1) = c.links[s];
    let (u2, b2) = c.links[(s + 1) % 3];
    let (u3, b3) = c.links[(s + 2) % 3];
    let (a2, a3) = (u2.prismatic?, u3.prismatic?);
    let b12 = g.add(b1.angle, b2.angle);
    let a = rot(g, b1.angle, a2);
    let b = rot(g, b12, a3);
    let rt2 = rot(g, b1.angle, b2.t);
    let rt3 = rot(g, b12, b3.t);
    let cv = [
        g.sum(&[b1.t[0], rt2[0], rt3[0]]),
        g.sum(&[b1.t[1], rt2[1], rt3[1]]),
    ];
    let det = cross2(g, a, b);
    let margin = g.mul(det, det);
    let at_home = match centre {
        Some(ct) => Tape::new(g, &[margin]).eval(&ct.inputs, &[])[0],
        None => g.value(margin).unwrap_or(1.0),
    };
    if at_home.is_nan() || at_home <= 1e-18 {
        return None;
    }
    let (n2, n3) = (cross2(g, b, cv), cross2(g, cv, a));
    let y2 = g.div(n2, det);
    let y3 = g.div(n3, det);
    let b123 = g.add(b12, b3.angle);
    let phi = g.neg(b123);
    let (zero, one) = (g.zero(), g.one());
    let at = centre_of(g, centre, 0);
    let x1 = atan2_var(g, zero, one, phi, at, Some(one));
    Some(collect(
        g,
        DyadKind::Rpp,
        margin,
        [(ur, x1), (u2, y2), (u3, y3)],
    ))
}

fn signed(g: &mut Graph, v: Id, sign: f64) -> Id {
    if sign < 0.0 {
        g.neg(v)
    } else {
        v
    }
}

fn collect(g: &mut Graph, kind: DyadKind, margin: Id, parts: [(Unknown, Id); 3]) -> Solved {
    let values = parts
        .iter()
        .filter_map(|&(u, x)| u.joint.map(|j| (j, signed(g, x, u.sign))))
        .collect();
    Solved {
        kind,
        margin,
        x: parts.map(|(_, x)| x),
        units: parts.map(|(u, _)| u),
        values,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(name: &str) -> Mechanism {
        crate::frontend::load_mechanism(&mechgen_test_support::yaml_path(name))
            .unwrap_or_else(|d| panic!("{d}"))
    }

    fn assembled(m: &Mechanism) -> Vec<f64> {
        let ev = crate::analysis::Evaluator::new(m).unwrap();
        crate::analysis::assemble(&ev, &m.home(), &crate::analysis::closure_of_rows(m))
            .unwrap()
            .q
    }

    #[test]
    fn the_four_bar_is_one_rrr_dyad_and_closes_at_home() {
        let m = load("four_bar");
        let home = assembled(&m);
        let r = recognise(&m, &home);
        assert_eq!(r.loops, vec![LoopMethod::ClosedForm(0)]);
        let cf = r.closed_form.expect("closed form");
        assert_eq!(cf.dyads[0].kind, DyadKind::Rrr);
        let p = cf.eval(&[home[0]], &cf.home_branch()).unwrap();
        for (k, &j) in m.passive().iter().enumerate() {
            assert!((p[k] - home[j]).abs() < 1e-12, "{} {}", p[k], home[j]);
        }
    }

    #[test]
    fn platforms_keep_newton_with_a_reason() {
        for name in ["planar_gough_stewart", "stewart_gough_6ups"] {
            let m = load(name);
            let r = recognise(&m, &m.home());
            assert!(r.closed_form.is_none());
            assert!(matches!(&r.loops[0], LoopMethod::Newton(w) if !w.is_empty()));
        }
    }
}
