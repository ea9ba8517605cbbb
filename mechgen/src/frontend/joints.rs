//! `joints:`: revolute and prismatic joints, and the `universal` (two revolutes
//! about x then y) and `spherical` (three about x, y, z) shorthands, expanded into
//! `NAME_x`, `NAME_y`, `NAME_z`; and coupled joints (`mimic:`, format.md
//! "Coupled joints"), which are not joints of θ (see [`super::mimic`]).

use std::collections::HashMap;

use crate::model::{CoupledJoint, Expr, Joint, JointKind, Space};

use super::diagnostic::Span;
use super::fields::{check_name, format_number, placeholder_ok, Copy, Ctx};
use super::suggest;
use super::yaml::Node;

const JOINT_FIELDS: &[&str] = &["type", "actuated", "axis", "limits", "home", "mimic"];
const JOINT_TYPES: &[&str] = &["revolute", "prismatic", "universal", "spherical"];

/// A joint as declared (possibly several model joints).
#[derive(Clone, Debug)]
pub struct JointEntry {
    pub name: String,
    pub type_name: &'static str,
    /// Indices into the model's joints; empty when the declaration was in
    /// error or the joint is coupled.
    pub parts: Vec<usize>,
    /// A coupled joint (`mimic:`): its index into [`JointTable::coupled`].
    pub coupled: Option<usize>,
    pub span: Span,
}

/// One declaration: `name: { ... }`, with the repeat copy it belongs to.
pub struct Decl<'n> {
    pub name: String,
    pub key: &'n Node,
    pub value: &'n Node,
    pub copy: Option<Copy>,
}

#[derive(Default)]
pub struct JointTable {
    pub joints: Vec<Joint>,
    pub entries: Vec<JointEntry>,
    /// Name of a declared joint → its entry.
    pub by_name: HashMap<String, usize>,
    /// Name of an expanded part (`u1_x`) → the entry of its universal/spherical joint.
    pub part_of: HashMap<String, usize>,
    /// The coupled joints; their masters are resolved once every joint is
    /// read ([`super::mimic::resolve`]).
    pub coupled: Vec<CoupledJoint>,
    /// Per coupled joint, its `mimic:` as written.
    pub mimics: Vec<super::mimic::Mimic>,
}

impl JointTable {
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|e| e.name.as_str())
    }
}

fn fmt_list(v: &[f64]) -> String {
    let parts: Vec<String> = v
        .iter()
        .map(|x| {
            if x.fract() == 0.0 {
                format_number(*x)
            } else {
                let s = format!("{x:.4}");
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            }
        })
        .collect();
    format!("[{}]", parts.join(", "))
}

/// A unit axis, and its definition when it names a parameter (unnormalised;
/// the IR normalises it so that its entries stay named constants).
type Axis = ([f64; 3], Option<[Expr; 3]>);

fn read_axis(ctx: &mut Ctx, node: &Node, joint: &str) -> Option<Axis> {
    let what = format!("the axis of joint `{joint}`");
    if let Some(t) = node.text() {
        return match t {
            "x" => Some(([1.0, 0.0, 0.0], None)),
            "y" => Some(([0.0, 1.0, 0.0], None)),
            "z" => Some(([0.0, 0.0, 1.0], None)),
            _ => {
                let hint = suggest::did_you_mean(t, ["x", "y", "z"]).unwrap_or_else(|| {
                    "write `x`, `y`, `z` or a vector `[ax, ay, az]`".to_string()
                });
                if node.is_empty_value() {
                    ctx.err(node.span, format!("{what} has no value"), Some(hint));
                } else {
                    ctx.err(
                        node.span,
                        format!("unknown axis `{t}` for joint `{joint}`"),
                        Some(hint),
                    );
                }
                None
            }
        };
    }
    let Some(items) = node.as_seq() else {
        ctx.err(
            node.span,
            format!(
                "expected `x`, `y`, `z` or `[ax, ay, az]` for {what}, got {}",
                node.describe()
            ),
            None,
        );
        return None;
    };
    if items.len() != 3 {
        ctx.err(
            node.span,
            format!(
                "expected a list of 3 numbers [ax, ay, az] for {what}, got {} {}",
                items.len(),
                super::fields::plural(items.len(), "number")
            ),
            None,
        );
        return None;
    }
    let mut v = [0.0; 3];
    let mut exprs = [Expr::Num(0.0), Expr::Num(0.0), Expr::Num(0.0)];
    let mut ok = true;
    for (k, it) in items.iter().enumerate() {
        match ctx.compile_time(it, &what) {
            Some(x) => {
                v[k] = x.eval(&[]);
                exprs[k] = x;
            }
            None => ok = false,
        }
    }
    if !ok {
        return None;
    }
    let named = exprs.iter().any(|e| !matches!(e, Expr::Num(_)));
    let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if norm < 1e-12 || !norm.is_finite() {
        ctx.err(
            node.span,
            format!("{what} is the zero vector"),
            Some("an axis needs a direction: give a non-zero vector".to_string()),
        );
        return None;
    }
    Some((
        [v[0] / norm, v[1] / norm, v[2] / norm],
        named.then_some(exprs),
    ))
}

fn in_limits(v: f64, limits: Option<(f64, f64)>) -> bool {
    limits.is_none_or(|(lo, hi)| v >= lo && v <= hi)
}

/// Reads every declaration; names are checked for duplicates across the
/// declarations and the names their expansion makes.
pub fn read_joints(ctx: &mut Ctx, decls: Vec<Decl>) -> JointTable {
    let mut t = JointTable::default();
    // every model joint name and the line of its declaration
    let mut taken: HashMap<String, (usize, String)> = HashMap::new();
    for d in decls {
        ctx.copy = d.copy.clone();
        read_one(ctx, &d, &mut t, &mut taken);
    }
    ctx.copy = None;
    super::mimic::resolve(ctx, &mut t);
    t
}

fn read_one(
    ctx: &mut Ctx,
    d: &Decl,
    t: &mut JointTable,
    taken: &mut HashMap<String, (usize, String)>,
) {
    let name = d.name.clone();
    let span = d.key.span;
    if let Some(c) = &d.copy {
        if !placeholder_ok(ctx, d.key, c, "joint") && t.by_name.contains_key(&name) {
            // reported for the first copy, which declared it
            return;
        }
    }
    if let Some(&e) = t.by_name.get(&name) {
        let line = t.entries.get(e).map_or(0, |x| x.span.line);
        ctx.err(
            span,
            format!("duplicate joint `{name}`"),
            Some(format!("`{name}` is already declared at line {line}")),
        );
        return;
    }
    // a joint in error is still known by name, so that its uses are not
    // reported as undefined
    let register = |t: &mut JointTable| {
        let entry = t.entries.len();
        t.entries.push(JointEntry {
            name: name.clone(),
            type_name: "",
            parts: Vec::new(),
            coupled: None,
            span,
        });
        t.by_name.insert(name.clone(), entry);
        entry
    };
    if !check_name(ctx, &name, span, "joint") {
        register(t);
        return;
    }
    if let Some((line, what)) = taken.get(&name) {
        ctx.err(
            span,
            format!("joint `{name}` collides with {what} (line {line})"),
            Some("rename one of them".to_string()),
        );
        t.part_of.remove(&name);
        register(t);
        return;
    }
    let entry = register(t);
    taken.insert(name.clone(), (span.line, format!("joint `{name}`")));

    let ctxname = format!("joint `{name}`");
    let Some(f) = ctx.fields(d.value, JOINT_FIELDS, &ctxname) else {
        if let Some(text) = d.value.text() {
            if JOINT_TYPES.contains(&text) {
                if let Some(last) = ctx.diags.last_mut() {
                    last.hint = Some(format!("write `{name}: {{ type: {text} }}`"));
                }
            }
        }
        return;
    };
    let Some(type_node) = f.get("type") else {
        if f.suggested.iter().any(|s| s == "type") {
            return;
        }
        ctx.err(
            span,
            format!("joint `{name}` has no `type`"),
            Some("add `type: revolute` (or `prismatic`, `universal`, `spherical`)".to_string()),
        );
        return;
    };
    let Some(type_name) = ctx.keyword(type_node, &format!("type for joint `{name}`"), JOINT_TYPES)
    else {
        return;
    };
    if let Some(e) = t.entries.get_mut(entry) {
        e.type_name = type_name;
    }
    let mimic = match f.get("mimic") {
        Some(node) => {
            let key = f.key("mimic").unwrap_or(node);
            match super::mimic::read(ctx, &f, key, node, &name, type_name) {
                Some(m) => Some(m),
                None => return,
            }
        }
        None => None,
    };
    let actuated = match f.get("actuated") {
        Some(n) => ctx
            .boolean(n, &format!("`actuated` of joint `{name}`"))
            .unwrap_or(false),
        None => false,
    };
    let (kind, count) = match type_name {
        "revolute" => (JointKind::Revolute, 1),
        "prismatic" => (JointKind::Prismatic, 1),
        "universal" => (JointKind::Revolute, 2),
        _ => (JointKind::Revolute, 3),
    };
    let mut ok = true;

    // axis
    let mut axis = if kind == JointKind::Prismatic {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let mut axis_definition = None;
    if let Some(a) = f.get("axis") {
        if count > 1 {
            ctx.err(
                f.key("axis").map_or(a.span, |k| k.span),
                format!("a {type_name} joint has no `axis`"),
                Some(format!(
                    "its parts turn about {} of the joint's frame; orient the frame with a `rotate` before it",
                    if count == 2 { "x then y" } else { "x, y, then z" }
                )),
            );
            ok = false;
        } else {
            match read_axis(ctx, a, &name) {
                Some((v, definition)) => {
                    axis = v;
                    axis_definition = definition;
                    if ctx.space == Some(Space::Planar) {
                        if kind == JointKind::Revolute && (v[0].abs() > 1e-9 || v[1].abs() > 1e-9) {
                            ctx.err(
                                a.span,
                                format!("in planar space a revolute axis must be z; joint `{name}` turns about {}", fmt_list(&v)),
                                Some("planar joints turn about z: remove `axis`, or write `axis: z`".to_string()),
                            );
                            ok = false;
                        }
                        if kind == JointKind::Prismatic && v[2].abs() > 1e-9 {
                            ctx.err(
                                a.span,
                                format!("in planar space a prismatic axis must lie in the xy-plane; joint `{name}` slides along {}", fmt_list(&v)),
                                Some("give an axis with no z component, such as `x`, `y` or `[1, 1, 0]`".to_string()),
                            );
                            ok = false;
                        }
                    }
                }
                None => ok = false,
            }
        }
    }

    // limits
    let mut limits = None;
    if let Some(l) = f.get("limits") {
        match ctx.vector(l, 2, &format!("the limits of joint `{name}`"), "[lo, hi]") {
            Some(v) => {
                let lo = v[0].as_const().unwrap_or_else(|| v[0].eval(&ctx.defaults));
                let hi = v[1].as_const().unwrap_or_else(|| v[1].eval(&ctx.defaults));
                if lo >= hi {
                    ctx.err(
                        l.span,
                        format!("the limits of joint `{name}` are empty: lower {} is not below upper {}", format_number(lo), format_number(hi)),
                        Some("write `limits: [lo, hi]` with lo < hi".to_string()),
                    );
                    ok = false;
                } else {
                    limits = Some((lo, hi));
                }
            }
            None => ok = false,
        }
    }

    // home
    let mut home = vec![0.0; count];
    match f.get("home") {
        // a coupled joint has no home of its own ([`super::mimic::read`])
        _ if mimic.is_some() => {}
        // misspelt: reported as an unknown field already
        None if f.suggested.iter().any(|s| s == "home") => ok = false,
        None => {
            if !actuated {
                ctx.err(
                    span,
                    format!("passive joint `{name}` has no `home`"),
                    Some(if count == 1 {
                        "a passive joint needs `home:`, its value in an assembled configuration (it picks the assembly mode and seeds the closure solver)".to_string()
                    } else {
                        format!("a passive {type_name} joint needs `home: [{}]`, its angles in an assembled configuration", vec!["0"; count].join(", "))
                    }),
                );
                ok = false;
            } else if !in_limits(0.0, limits) {
                let (lo, hi) = limits.unwrap_or((0.0, 0.0));
                ctx.err(
                    span,
                    format!(
                        "joint `{name}` has no `home`, and the default 0 is outside its limits [{}, {}]",
                        format_number(lo),
                        format_number(hi)
                    ),
                    Some("give a `home` within the limits".to_string()),
                );
                ok = false;
            }
        }
        Some(h) => {
            let what = format!("the home of joint `{name}`");
            if count == 1 {
                match ctx.number(h, &what, true) {
                    Some(v) => {
                        home[0] = v;
                        if !in_limits(v, limits) {
                            let (lo, hi) = limits.unwrap_or((0.0, 0.0));
                            ctx.err(
                                h.span,
                                format!(
                                    "the home {} of joint `{name}` is outside its limits [{}, {}]",
                                    format_number(v),
                                    format_number(lo),
                                    format_number(hi)
                                ),
                                Some(
                                    "move `home` inside the limits, or widen `limits`".to_string(),
                                ),
                            );
                            ok = false;
                        }
                    }
                    None => ok = false,
                }
            } else {
                let form = if count == 2 {
                    "[about x, about y]"
                } else {
                    "[about x, about y, about z]"
                };
                match h.as_seq() {
                    Some(items) if items.len() == count => {
                        for (k, it) in items.iter().enumerate() {
                            match ctx.number(it, &what, true) {
                                Some(v) => {
                                    home[k] = v;
                                    if !in_limits(v, limits) {
                                        ctx.err(
                                            it.span,
                                            format!("the home {} of joint `{name}` is outside its limits", format_number(v)),
                                            Some("move `home` inside the limits, or widen `limits`".to_string()),
                                        );
                                        ok = false;
                                    }
                                }
                                None => ok = false,
                            }
                        }
                    }
                    _ => {
                        let got = match h.as_seq() {
                            Some(items) => format!(
                                "{} {}",
                                items.len(),
                                super::fields::plural(items.len(), "number")
                            ),
                            None => h.describe(),
                        };
                        ctx.err(
                            h.span,
                            format!("expected a list of {count} numbers {form} for the home of {type_name} joint `{name}`, got {got}"),
                            Some(format!("write `home: [{}]`", vec!["0"; count].join(", "))),
                        );
                        ok = false;
                    }
                }
            }
        }
    }

    // names of the parts
    let part_names: Vec<String> = match count {
        1 => vec![name.clone()],
        _ => ["x", "y", "z"][..count]
            .iter()
            .map(|s| format!("{name}_{s}"))
            .collect(),
    };
    if count > 1 {
        for p in &part_names {
            if let Some((line, what)) = taken.get(p) {
                ctx.err(
                    span,
                    format!("{type_name} joint `{name}` makes a joint `{p}`, which collides with {what} (line {line})"),
                    Some(format!("rename one of them; `{name}` expands into {}", suggest::one_of(&part_names.iter().map(String::as_str).collect::<Vec<_>>()).replace(" or ", " and "))),
                );
                ok = false;
            }
        }
        for p in &part_names {
            taken.insert(
                p.clone(),
                (
                    span.line,
                    format!("`{p}`, a part of {type_name} joint `{name}`"),
                ),
            );
            t.part_of.insert(p.clone(), entry);
        }
    }
    if !ok {
        return;
    }
    if let Some(mimic) = mimic {
        if let Some(e) = t.entries.get_mut(entry) {
            e.coupled = Some(t.coupled.len());
        }
        t.coupled.push(CoupledJoint {
            name,
            kind,
            axis,
            axis_definition,
            limits,
            master: 0,
            multiplier: mimic.multiplier.clone(),
            offset: mimic.offset.clone(),
            span,
        });
        t.mimics.push(mimic);
        return;
    }
    let unit = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut parts = Vec::new();
    for (k, pname) in part_names.into_iter().enumerate() {
        parts.push(t.joints.len());
        t.joints.push(Joint {
            name: pname,
            kind,
            actuated,
            axis: if count == 1 { axis } else { unit[k] },
            axis_definition: if count == 1 {
                axis_definition.clone()
            } else {
                None
            },
            limits,
            home: home[k],
            span,
        });
    }
    if let Some(e) = t.entries.get_mut(entry) {
        e.parts = parts;
    }
}
