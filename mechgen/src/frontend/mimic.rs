//! `mimic: { joint: MASTER, multiplier: k, offset: c }` on a joint (format.md,
//! "Coupled joints"): the joint is coupled, θ = k θ_master + c, and not a
//! variable of θ. The master is any scalar joint of θ (a part `wrist_x` of a
//! universal or spherical joint too); a master that is itself coupled is
//! followed to a joint of θ, k and c composed on the way.

use std::collections::HashSet;

use crate::model::{BinOp, Expr};

use super::diagnostic::Span;
use super::fields::{Ctx, Fields};
use super::joints::JointTable;
use super::suggest;
use super::yaml::Node;

const MIMIC_FIELDS: &[&str] = &["joint", "multiplier", "offset"];

/// A `mimic:` as written: the master's name, and k and c.
#[derive(Clone, Debug)]
pub struct Mimic {
    /// The master as named.
    pub master: String,
    /// Where it is named (errors about the master point there).
    pub span: Span,
    /// k (`multiplier`, 1 when absent).
    pub multiplier: Expr,
    /// c (`offset`, 0 when absent).
    pub offset: Expr,
}

/// Reads the `mimic:` of joint `joint` (`key` its key, `node` its value) and
/// checks the joint's other fields against it: a coupled joint is revolute or
/// prismatic and has neither `actuated` nor `home`. None when in error.
pub fn read(
    ctx: &mut Ctx,
    joint_fields: &Fields,
    key: &Node,
    node: &Node,
    joint: &str,
    type_name: &str,
) -> Option<Mimic> {
    let context = format!("the `mimic` of joint `{joint}`");
    let f = ctx.fields(node, MIMIC_FIELDS, &context)?;
    let mut ok = true;
    if type_name == "universal" || type_name == "spherical" {
        ctx.err(
            key.span,
            format!("a {type_name} joint cannot be coupled; joint `{joint}` has a `mimic`"),
            Some("couple a revolute or prismatic joint; its master may be a part of a universal or spherical joint (`NAME_x`)".to_string()),
        );
        ok = false;
    }
    for (field, why) in [
        ("actuated", "it is driven through its master"),
        ("home", "its value is k · master + c at every configuration"),
    ] {
        if let Some(k) = joint_fields.key(field) {
            ctx.err(
                k.span,
                format!("coupled joint `{joint}` has `{field}`"),
                Some(format!(
                    "remove `{field}`: a joint with `mimic` is not a joint of θ, {why}"
                )),
            );
            ok = false;
        }
    }
    let master = match f.get("joint") {
        // in a `repeat` copy, `{i}` in the name is the copy's value
        Some(n) => ctx
            .scalar_text(n, &format!("`joint` of {context}"), "a joint name")
            .map(|t| (super::fields::substitute(&t, ctx.copy.as_ref()), n.span)),
        None => {
            if !f.suggested.iter().any(|s| s == "joint") {
                ctx.err(
                    node.span,
                    format!("{context} names no `joint`"),
                    Some(
                        "write `mimic: { joint: MASTER }`, MASTER the joint it follows".to_string(),
                    ),
                );
            }
            None
        }
    };
    let mut number = |name: &str, default: f64| match f.get(name) {
        Some(n) => ctx.compile_time(n, &format!("the `{name}` of {context}")),
        None => Some(Expr::Num(default)),
    };
    let multiplier = number("multiplier", 1.0);
    let offset = number("offset", 0.0);
    let ((master, span), multiplier, offset) = (master?, multiplier?, offset?);
    if let (true, Some(k)) = (ok, f.get("multiplier")) {
        if multiplier.eval(&[]) == 0.0 {
            ctx.err(
                k.span,
                format!("the `multiplier` of {context} is 0"),
                Some("a coupled joint with k = 0 does not move: make it a `rotate`/`translate` by the offset".to_string()),
            );
            ok = false;
        }
    }
    ok.then_some(Mimic {
        master,
        span,
        multiplier,
        offset,
    })
}

/// Resolves every coupled joint's master to a joint of θ, following coupled
/// masters (k and c composed: θ = k₁(k₂ θ_m + c₂) + c₁); an unknown master, a
/// universal or spherical joint named whole, and a cycle are errors.
pub fn resolve(ctx: &mut Ctx, t: &mut JointTable) {
    for c in 0..t.coupled.len() {
        let mut at = c;
        let mut path = vec![t.coupled[c].name.clone()];
        let (mut k, mut offset) = (Expr::Num(1.0), Expr::Num(0.0));
        let master = loop {
            let mimic = &t.mimics[at];
            // θ_c = k (k_at θ_next + c_at) + offset
            offset = add(mul(k.clone(), mimic.offset.clone()), offset);
            k = mul(k, mimic.multiplier.clone());
            match lookup(ctx, t, at, path.len() == 1) {
                Lookup::Joint(j) => break Some(j),
                Lookup::Coupled(next) if next == c => {
                    path.push(t.coupled[c].name.clone());
                    ctx.err(
                        t.mimics[c].span,
                        format!("coupling cycle: {}", path.join(" -> ")),
                        Some("a chain of `mimic`s ends at a joint without `mimic`".to_string()),
                    );
                    break None;
                }
                // a cycle further on, reported from its own joints
                Lookup::Coupled(next) if path.contains(&t.coupled[next].name) => break None,
                Lookup::Coupled(next) => {
                    path.push(t.coupled[next].name.clone());
                    at = next;
                }
                Lookup::Failed => break None,
            }
        };
        if let Some(j) = master {
            let coupled = &mut t.coupled[c];
            coupled.master = j;
            coupled.multiplier = k;
            coupled.offset = offset;
        }
    }
}

/// What a `mimic` names.
enum Lookup {
    /// A joint of θ.
    Joint(usize),
    /// Another coupled joint, to follow.
    Coupled(usize),
    /// Nothing usable: reported (for the coupled joint that names it), or in
    /// error already.
    Failed,
}

/// The master named by coupled joint `at`'s `mimic`; errors are reported
/// when `own` (`at` is the joint being resolved, not one on its way), so
/// that each is reported once.
fn lookup(ctx: &mut Ctx, t: &JointTable, at: usize, own: bool) -> Lookup {
    let mimic = &t.mimics[at];
    let name = mimic.master.as_str();
    let coupled_name = &t.coupled[at].name;
    if name == coupled_name {
        if own {
            ctx.err(
                mimic.span,
                format!("joint `{name}` mimics itself"),
                Some("name another joint as its master".to_string()),
            );
        }
        return Lookup::Failed;
    }
    if let Some(&e) = t.by_name.get(name) {
        let entry = &t.entries[e];
        if let Some(next) = entry.coupled {
            return Lookup::Coupled(next);
        }
        return match entry.parts.as_slice() {
            [j] => Lookup::Joint(*j),
            [] => Lookup::Failed,
            parts => {
                if own {
                    let names: Vec<&str> =
                        parts.iter().map(|&p| t.joints[p].name.as_str()).collect();
                    ctx.err(
                        mimic.span,
                        format!(
                            "the master of `{coupled_name}` is {} joint `{name}`, which has {} parts",
                            entry.type_name,
                            parts.len()
                        ),
                        Some(format!("name one of its parts: {}", suggest::one_of(&names))),
                    );
                }
                Lookup::Failed
            }
        };
    }
    if t.part_of.contains_key(name) {
        if let Some(j) = t.joints.iter().position(|j| j.name == name) {
            return Lookup::Joint(j);
        }
        return Lookup::Failed;
    }
    if own {
        let hint = suggest::did_you_mean(name, t.names())
            .unwrap_or_else(|| "the master is a joint declared under `joints:`".to_string());
        ctx.err(
            mimic.span,
            format!("`{coupled_name}` mimics undefined joint `{name}`"),
            Some(hint),
        );
    }
    Lookup::Failed
}

/// The joint entries `used` by chains and, through the `mimic`s of the used
/// coupled joints, their masters (transitively): a master in no chain is
/// still used, it gives its coupled joints their values.
pub fn with_masters(t: &JointTable, used: &HashSet<usize>) -> HashSet<usize> {
    let mut out = used.clone();
    let mut todo: Vec<usize> = used.iter().copied().collect();
    while let Some(e) = todo.pop() {
        let Some(c) = t.entries.get(e).and_then(|x| x.coupled) else {
            continue;
        };
        let name = t.mimics[c].master.as_str();
        let master = t.by_name.get(name).or_else(|| t.part_of.get(name));
        if let Some(&m) = master {
            if out.insert(m) {
                todo.push(m);
            }
        }
    }
    out
}

/// a · b, folded when both are numbers (so that k stays a plain number).
fn mul(a: Expr, b: Expr) -> Expr {
    match (&a, &b) {
        (Expr::Num(x), Expr::Num(y)) => Expr::Num(x * y),
        (Expr::Num(x), _) if *x == 1.0 => b,
        (_, Expr::Num(y)) if *y == 1.0 => a,
        _ => Expr::Bin(BinOp::Mul, Box::new(a), Box::new(b)),
    }
}

/// a + b, folded when both are numbers.
fn add(a: Expr, b: Expr) -> Expr {
    match (&a, &b) {
        (Expr::Num(x), Expr::Num(y)) => Expr::Num(x + y),
        (Expr::Num(x), _) if *x == 0.0 => b,
        (_, Expr::Num(y)) if *y == 0.0 => a,
        _ => Expr::Bin(BinOp::Add, Box::new(a), Box::new(b)),
    }
}
