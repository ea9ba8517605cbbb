//! `chains:`: lists of elements (`translate`, `rotate` in its four forms,
//! `origin`, `joint`, `include`), with `include`s flattened.

use std::collections::{HashMap, HashSet};

use crate::model::{Chain, Element, Expr, Rotation, Space};

use super::diagnostic::Span;
use super::fields::{check_name, placeholder_ok, Copy, Ctx};
use super::joints::JointTable;
use super::suggest;
use super::yaml::Node;

/// Most elements a chain may have once its `include`s are expanded.
pub const MAX_CHAIN_ELEMENTS: usize = 10_000;

const ELEMENT_KINDS: &[&str] = &["translate", "rotate", "origin", "joint", "include"];

/// One declaration: `name: [elements]`, with the repeat copy it belongs to.
pub struct ChainDecl<'n> {
    pub name: String,
    pub key: &'n Node,
    pub value: &'n Node,
    pub copy: Option<Copy>,
}

enum Raw {
    Elem(Element, Span),
    /// A joint reference: the model joints (several for universal/spherical).
    Joints(Vec<usize>, Span),
    Include(usize, Span),
}

pub struct ChainTable {
    pub chains: Vec<Chain>,
    pub by_name: HashMap<String, usize>,
    /// Joint entries referenced by some chain.
    pub used: HashSet<usize>,
    /// Chains whose declaration was in error (not reported again).
    pub broken: HashSet<usize>,
}

impl ChainTable {
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.chains.iter().map(|c| c.name.as_str())
    }
}

pub fn read_chains(ctx: &mut Ctx, decls: Vec<ChainDecl>, joints: &JointTable) -> ChainTable {
    let mut t = ChainTable {
        chains: Vec::new(),
        by_name: HashMap::new(),
        used: HashSet::new(),
        broken: HashSet::new(),
    };
    // names first: includes may refer to chains further down
    let mut accepted: Vec<&ChainDecl> = Vec::new();
    // duplicates: their elements are still read (for their own problems, and so
    // that their joints count as used)
    let mut rejected: Vec<&ChainDecl> = Vec::new();
    for d in &decls {
        ctx.copy = d.copy.clone();
        let span = d.key.span;
        if let Some(c) = &d.copy {
            if !placeholder_ok(ctx, d.key, c, "chain") && t.by_name.contains_key(&d.name) {
                // reported for the first copy, which defined it
                rejected.push(d);
                continue;
            }
        }
        if let Some(&i) = t.by_name.get(&d.name) {
            let line = t.chains.get(i).map_or(0, |c| c.span.line);
            ctx.err(
                span,
                format!("duplicate chain `{}`", d.name),
                Some(format!("`{}` is already defined at line {line}", d.name)),
            );
            rejected.push(d);
            continue;
        }
        if !check_name(ctx, &d.name, span, "chain") {
            // still known by name: uses of it are not reported as undefined
            t.broken.insert(t.chains.len());
        }
        t.by_name.insert(d.name.clone(), t.chains.len());
        t.chains.push(Chain {
            name: d.name.clone(),
            elements: Vec::new(),
            span,
        });
        accepted.push(d);
    }

    let mut raws: Vec<Vec<Raw>> = Vec::new();
    for (ci, d) in accepted.iter().enumerate() {
        ctx.copy = d.copy.clone();
        let before = ctx.diags.len();
        let r = read_elements(ctx, d, joints, &mut t);
        if ctx.diags.len() > before {
            t.broken.insert(ci);
        }
        raws.push(r);
    }
    for d in rejected {
        ctx.copy = d.copy.clone();
        read_elements(ctx, d, joints, &mut t);
    }
    ctx.copy = None;
    flatten(ctx, &mut t, &raws, &accepted, joints);
    t
}

fn read_elements(
    ctx: &mut Ctx,
    d: &ChainDecl,
    joints: &JointTable,
    t: &mut ChainTable,
) -> Vec<Raw> {
    let name = &d.name;
    let mut out = Vec::new();
    let items = match d.value.as_seq() {
        Some(items) => items,
        None => {
            let got = if d.value.is_empty_value() {
                "nothing".to_string()
            } else {
                d.value.describe()
            };
            ctx.err(
                d.value.span,
                format!("expected a list of elements for chain `{name}`, got {got}"),
                Some(
                    "write the elements one a line: `- translate: [1, 0]`, `- joint: theta1`"
                        .to_string(),
                ),
            );
            return out;
        }
    };
    if items.is_empty() {
        ctx.err(
            d.value.span,
            format!("chain `{name}` has no elements"),
            Some("a chain goes from the base frame through joints to its end frame".to_string()),
        );
    }
    for item in items {
        read_element(ctx, item, d, joints, t, &mut out);
    }
    out
}

fn space_name(ctx: &Ctx) -> &'static str {
    ctx.space.map_or("this", Space::as_str)
}

fn read_element(
    ctx: &mut Ctx,
    item: &Node,
    d: &ChainDecl,
    joints: &JointTable,
    t: &mut ChainTable,
    out: &mut Vec<Raw>,
) {
    let chain = &d.name;
    let Some(entries) = item.as_map() else {
        let hint = match item.text() {
            Some(s) if joints.by_name.contains_key(s) => format!("write `- joint: {s}`"),
            Some(s) if t.by_name.contains_key(s) => format!("write `- include: {s}`"),
            _ => "elements are `translate`, `rotate`, `origin`, `joint` and `include`, as in `- joint: theta1`".to_string(),
        };
        ctx.err(
            item.span,
            format!(
                "expected a chain element such as `joint: theta1` in chain `{chain}`, got {}",
                item.describe()
            ),
            Some(hint),
        );
        return;
    };
    if entries.is_empty() {
        ctx.err(item.span, format!("empty element in chain `{chain}`"), None);
        return;
    }
    if entries.len() > 1 {
        let keys: Vec<&str> = entries.iter().filter_map(|(k, _)| k.text()).collect();
        let (k2, _) = &entries[1];
        ctx.err(
            k2.span,
            format!(
                "a chain element has one key; this one has {}",
                suggest::one_of(&keys).replace(" or ", " and ")
            ),
            Some(
                "write each as its own list item: `- translate: ...` then `- joint: ...`"
                    .to_string(),
            ),
        );
    }
    // every key is still read: its own problems, and the joints it uses
    for (k, v) in entries {
        read_entry(ctx, k, v, d, joints, t, out);
    }
}

fn read_entry(
    ctx: &mut Ctx,
    k: &Node,
    v: &Node,
    d: &ChainDecl,
    joints: &JointTable,
    t: &mut ChainTable,
    out: &mut Vec<Raw>,
) {
    let chain = &d.name;
    let Some(kind) = ctx.key_text(k, &format!("chain `{chain}`")) else {
        return;
    };
    let span = k.span;
    match kind.as_str() {
        "translate" => {
            let n = match ctx.space {
                Some(Space::Planar) => 2,
                Some(Space::Spatial) => 3,
                None => v.as_seq().map_or(3, <[Node]>::len).clamp(2, 3),
            };
            if let Some(items) = v.as_seq() {
                if items.len() != n {
                    let hint = if n == 2 {
                        "planar chains move in the xy-plane: write `translate: [x, y]`"
                    } else {
                        "spatial chains move in 3D: write `translate: [x, y, z]`"
                    };
                    ctx.err(
                        v.span,
                        format!(
                            "`translate` takes {n} numbers in {} space, got {}",
                            space_name(ctx),
                            items.len()
                        ),
                        Some(hint.to_string()),
                    );
                    return;
                }
            }
            let form = if n == 2 { "[x, y]" } else { "[x, y, z]" };
            if let Some(mut xs) = ctx.vector(v, n, "`translate`", form) {
                if xs.len() == 2 {
                    xs.push(Expr::Num(0.0));
                }
                if let Ok(a) = <[Expr; 3]>::try_from(xs) {
                    out.push(Raw::Elem(Element::Translate(a), span));
                }
            }
        }
        "rotate" => {
            if let Some(r) = read_rotation(ctx, v) {
                out.push(Raw::Elem(Element::Rotate(r), span));
            }
        }
        "origin" => {
            if ctx.space == Some(Space::Planar) {
                ctx.err(
                    span,
                    "`origin` is a spatial element; this mechanism is planar",
                    Some(
                        "in planar space write `translate: [x, y]` and `rotate: angle`".to_string(),
                    ),
                );
                return;
            }
            let Some(f) = ctx.fields(v, &["xyz", "rpy"], "`origin`") else {
                return;
            };
            if !f.has("xyz") && !f.has("rpy") {
                ctx.err(
                    v.span,
                    "`origin` needs `xyz`, `rpy` or both",
                    Some("write `origin: { xyz: [x, y, z], rpy: [r, p, y] }`".to_string()),
                );
                return;
            }
            let xyz = f
                .get("xyz")
                .map(|n| ctx.vector(n, 3, "`xyz` of `origin`", "[x, y, z]"));
            let rpy = f
                .get("rpy")
                .map(|n| ctx.vector(n, 3, "`rpy` of `origin`", "[roll, pitch, yaw]"));
            if matches!(xyz, Some(None)) || matches!(rpy, Some(None)) {
                return;
            }
            if let Some(Some(x)) = xyz {
                if let Ok(a) = <[Expr; 3]>::try_from(x) {
                    out.push(Raw::Elem(Element::Translate(a), span));
                }
            }
            if let Some(Some(r)) = rpy {
                if let Ok(a) = <[Expr; 3]>::try_from(r) {
                    out.push(Raw::Elem(Element::Rotate(Rotation::Rpy(a)), span));
                }
            }
        }
        "joint" => {
            let Some(raw) =
                ctx.scalar_text(v, &format!("`joint` in chain `{chain}`"), "a joint name")
            else {
                return;
            };
            let name = super::fields::substitute(&raw, d.copy.as_ref());
            if let Some(&e) = joints.by_name.get(&name) {
                t.used.insert(e);
                if let Some(c) = joints.entries.get(e).and_then(|x| x.coupled) {
                    out.push(Raw::Elem(Element::Coupled(c), v.span));
                    return;
                }
                let parts = joints
                    .entries
                    .get(e)
                    .map(|x| x.parts.clone())
                    .unwrap_or_default();
                out.push(Raw::Joints(parts, v.span));
            } else if let Some(&e) = joints.part_of.get(&name) {
                let owner = joints.entries.get(e).map_or("", |x| x.name.as_str());
                let ty = joints.entries.get(e).map_or("", |x| x.type_name);
                ctx.err(
                    v.span,
                    format!("`{name}` is a part of {ty} joint `{owner}`, not a joint to place on its own"),
                    Some(format!("write `joint: {owner}`: it places all its parts")),
                );
            } else {
                let hint = suggest::did_you_mean(&name, joints.names())
                    .unwrap_or_else(|| "declare it under `joints:`".to_string());
                ctx.err(
                    v.span,
                    format!("undefined joint `{name}` in chain `{chain}`"),
                    Some(hint),
                );
            }
        }
        "include" => {
            let Some(raw) =
                ctx.scalar_text(v, &format!("`include` in chain `{chain}`"), "a chain name")
            else {
                return;
            };
            let name = super::fields::substitute(&raw, d.copy.as_ref());
            match t.by_name.get(&name) {
                Some(&c) => out.push(Raw::Include(c, v.span)),
                None => {
                    let hint = suggest::did_you_mean(&name, t.names())
                        .unwrap_or_else(|| "`include` takes the name of another chain".to_string());
                    ctx.err(
                        v.span,
                        format!("`include` of an undefined chain `{name}`"),
                        Some(hint),
                    );
                }
            }
        }
        other => {
            let hint = suggest::did_you_mean(other, ELEMENT_KINDS.iter().copied())
                .unwrap_or_else(|| format!("elements are {}", suggest::one_of(ELEMENT_KINDS)));
            ctx.err(
                span,
                format!("unknown chain element `{other}` in chain `{chain}`"),
                Some(hint),
            );
        }
    }
}

fn norm_default(ctx: &Ctx, v: &[Expr]) -> f64 {
    v.iter()
        .map(|e| e.eval(&ctx.defaults).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn read_rotation(ctx: &mut Ctx, v: &Node) -> Option<Rotation> {
    let planar = ctx.space == Some(Space::Planar);
    if v.as_scalar().is_some() {
        if ctx.space == Some(Space::Spatial) {
            ctx.err(
                v.span,
                "`rotate: angle` is a planar rotation; this mechanism is spatial",
                Some("in spatial space write `rotate: { axis: z, angle: a }`, `rotate: { rpy: [r, p, y] }` or `rotate: { z_along: [dx, dy, dz] }`".to_string()),
            );
            return None;
        }
        return ctx.expr(v, "`rotate`").map(Rotation::Planar);
    }
    if v.as_seq().is_some() {
        ctx.err(
            v.span,
            "expected an angle or a mapping for `rotate`, got a list",
            Some(if planar {
                "in planar space write `rotate: angle`".to_string()
            } else {
                "write `rotate: { rpy: [r, p, y] }`, `{ axis: z, angle: a }` or `{ z_along: [dx, dy, dz] }`".to_string()
            }),
        );
        return None;
    }
    let f = ctx.fields(v, &["rpy", "axis", "angle", "z_along"], "`rotate`")?;
    if planar {
        ctx.err(
            v.span,
            "`rotate` with `rpy`, `axis` or `z_along` is a spatial rotation; this mechanism is planar",
            Some("in planar space write `rotate: angle` (about z)".to_string()),
        );
        return None;
    }
    let forms = [
        f.has("rpy"),
        f.has("axis") || f.has("angle"),
        f.has("z_along"),
    ];
    if forms.iter().filter(|b| **b).count() != 1 {
        ctx.err(
            v.span,
            "`rotate` takes one of `rpy`, `axis` with `angle`, or `z_along`",
            Some("write `{ rpy: [r, p, y] }`, `{ axis: z, angle: a }` or `{ z_along: [dx, dy, dz] }`; one rotation per element".to_string()),
        );
        return None;
    }
    if let Some(n) = f.get("rpy") {
        let x = ctx.vector(n, 3, "`rpy`", "[roll, pitch, yaw]")?;
        return <[Expr; 3]>::try_from(x).ok().map(Rotation::Rpy);
    }
    if let Some(n) = f.get("z_along") {
        let x = ctx.vector(n, 3, "`z_along`", "[dx, dy, dz]")?;
        if norm_default(ctx, &x) < 1e-12 {
            ctx.err(
                n.span,
                "`z_along` is the zero vector",
                Some("give the direction the z axis should point along".to_string()),
            );
            return None;
        }
        return <[Expr; 3]>::try_from(x).ok().map(Rotation::ZAlong);
    }
    let (Some(axis_node), Some(angle_node)) = (f.get("axis"), f.get("angle")) else {
        let missing = if f.has("axis") { "angle" } else { "axis" };
        ctx.err(
            v.span,
            format!(
                "`rotate` with `{}` needs `{missing}` too",
                if missing == "angle" { "axis" } else { "angle" }
            ),
            Some("write `rotate: { axis: z, angle: a }`".to_string()),
        );
        return None;
    };
    let axis = match axis_node.text() {
        Some("x") => Some(vec![Expr::Num(1.0), Expr::Num(0.0), Expr::Num(0.0)]),
        Some("y") => Some(vec![Expr::Num(0.0), Expr::Num(1.0), Expr::Num(0.0)]),
        Some("z") => Some(vec![Expr::Num(0.0), Expr::Num(0.0), Expr::Num(1.0)]),
        Some(t) => {
            let hint = suggest::did_you_mean(t, ["x", "y", "z"])
                .unwrap_or_else(|| "write `x`, `y`, `z` or `[ax, ay, az]`".to_string());
            ctx.err(
                axis_node.span,
                format!("unknown axis `{t}` for `rotate`"),
                Some(hint),
            );
            None
        }
        None => ctx.vector(axis_node, 3, "the `axis` of `rotate`", "[ax, ay, az]"),
    };
    let angle = ctx.expr(angle_node, "the `angle` of `rotate`");
    let (mut axis, angle) = (axis?, angle?);
    let n = norm_default(ctx, &axis);
    if n < 1e-12 {
        ctx.err(
            axis_node.span,
            "the `axis` of `rotate` is the zero vector",
            Some("an axis needs a direction: give a non-zero vector".to_string()),
        );
        return None;
    }
    // literal axes are normalised here; one naming a parameter is normalised
    // in the IR, so that its entries stay named constants
    if axis.iter().all(|e| matches!(e, Expr::Num(_))) {
        axis = axis
            .iter()
            .map(|e| Expr::Num(e.as_const().unwrap_or(0.0) / n))
            .collect();
    }
    let axis = <[Expr; 3]>::try_from(axis).ok()?;
    Some(Rotation::AxisAngle { axis, angle })
}

/// Expands includes (depth first, without recursion), reports include cycles,
/// and checks that no joint appears twice in one chain.
fn flatten(
    ctx: &mut Ctx,
    t: &mut ChainTable,
    raws: &[Vec<Raw>],
    decls: &[&ChainDecl],
    joints: &JointTable,
) {
    let n = raws.len();
    // 0: not started, 1: in progress, 2: done
    let mut state = vec![0u8; n];
    let mut done: Vec<Vec<(Element, Span)>> = vec![Vec::new(); n];
    let mut cut: HashSet<(usize, usize)> = HashSet::new();
    for root in 0..n {
        if state[root] != 0 {
            continue;
        }
        let mut stack = vec![root];
        state[root] = 1;
        while let Some(&c) = stack.last() {
            let mut pushed = false;
            for (ri, r) in raws[c].iter().enumerate() {
                let Raw::Include(target, span) = r else {
                    continue;
                };
                if cut.contains(&(c, ri)) {
                    continue;
                }
                match state.get(*target) {
                    Some(0) => {
                        state[*target] = 1;
                        stack.push(*target);
                        pushed = true;
                        break;
                    }
                    Some(1) => {
                        cut.insert((c, ri));
                        t.broken.insert(c);
                        let names =
                            |i: usize| t.chains.get(i).map_or("?", |x| x.name.as_str()).to_string();
                        ctx.copy = decls.get(c).and_then(|d| d.copy.clone());
                        if *target == c {
                            ctx.err(
                                *span,
                                format!("chain `{}` includes itself", names(c)),
                                Some(
                                    "`include` takes another chain, whose elements come first"
                                        .to_string(),
                                ),
                            );
                        } else {
                            let from = stack.iter().position(|&s| s == *target).unwrap_or(0);
                            let mut path: Vec<String> =
                                stack[from..].iter().map(|&s| names(s)).collect();
                            path.push(names(*target));
                            ctx.err(
                                *span,
                                format!("include cycle: {}", path.join(" -> ")),
                                Some("a chain cannot include itself, directly or through other chains".to_string()),
                            );
                        }
                        ctx.copy = None;
                    }
                    _ => {}
                }
            }
            if pushed {
                continue;
            }
            let mut elems: Vec<(Element, Span)> = Vec::new();
            let mut too_long = false;
            for (ri, r) in raws[c].iter().enumerate() {
                match r {
                    Raw::Elem(e, s) => elems.push((e.clone(), *s)),
                    Raw::Joints(parts, s) => {
                        elems.extend(parts.iter().map(|&j| (Element::Joint(j), *s)))
                    }
                    Raw::Include(target, s) => {
                        if cut.contains(&(c, ri)) {
                            continue;
                        }
                        if t.broken.contains(target) {
                            t.broken.insert(c);
                        }
                        let inc = done.get(*target).map_or(&[][..], Vec::as_slice);
                        if elems.len() + inc.len() > MAX_CHAIN_ELEMENTS {
                            too_long = true;
                            break;
                        }
                        elems.extend(inc.iter().map(|(e, _)| (e.clone(), *s)));
                    }
                }
                if elems.len() > MAX_CHAIN_ELEMENTS {
                    too_long = true;
                    break;
                }
            }
            if too_long {
                let span = t.chains.get(c).map_or(Span::start(), |x| x.span);
                let name = t.chains.get(c).map_or("", |x| x.name.as_str()).to_string();
                ctx.err(span, format!("chain `{name}` has more than {MAX_CHAIN_ELEMENTS} elements once its includes are expanded"), None);
                t.broken.insert(c);
                elems.truncate(MAX_CHAIN_ELEMENTS);
            }
            done[c] = elems;
            state[c] = 2;
            stack.pop();
        }
    }

    // a joint appears at most once per chain; joints keyed as (coupled?, index)
    let owner: HashMap<(bool, usize), &str> = joints
        .entries
        .iter()
        .flat_map(|e| {
            let coupled = e.coupled.map(|c| ((true, c), e.name.as_str()));
            e.parts
                .iter()
                .map(move |&p| ((false, p), e.name.as_str()))
                .chain(coupled)
        })
        .collect();
    for (c, elems) in done.iter().enumerate() {
        let mut first: HashMap<(bool, usize), Span> = HashMap::new();
        for (e, s) in elems {
            let key = match e {
                Element::Joint(j) => (false, *j),
                Element::Coupled(j) => (true, *j),
                _ => continue,
            };
            match first.get(&key) {
                Some(f) if f != s => {
                    let jn = owner.get(&key).copied().unwrap_or("?");
                    let cn = t.chains.get(c).map_or("", |x| x.name.as_str()).to_string();
                    ctx.copy = decls.get(c).and_then(|d| d.copy.clone());
                    ctx.err(
                        *s,
                        format!("joint `{jn}` appears twice in chain `{cn}`"),
                        Some(format!("it is already in the chain at line {}; a chain passes through each joint once", f.line)),
                    );
                    ctx.copy = None;
                    t.broken.insert(c);
                }
                Some(_) => {}
                None => {
                    first.insert(key, *s);
                }
            }
        }
    }
    for (c, elems) in done.into_iter().enumerate() {
        if let Some(ch) = t.chains.get_mut(c) {
            ch.elements = elems.into_iter().map(|(e, _)| e).collect();
        }
    }
}
