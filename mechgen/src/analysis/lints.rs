//! Warnings of `mechgen check`: a valid file that is probably not what its
//! author meant. Each warning is a [`Diagnostic`] with `file:line:column`, a
//! snippet and a hint, and `--deny-warnings` (or [`Builder::deny_warnings`])
//! makes them errors.
//!
//! - **degrees**: an angle (`rotate`, `rpy`, `angle`, a revolute `home` or
//!   `limits`, or a parameter used there) with |value| > 2π that mentions
//!   neither `pi` nor `deg(…)`;
//! - **lengths**: the translations of one mechanism spanning more than a factor
//!   [`LENGTH_SPAN`] (millimetres next to metres);
//! - **shared joint**: a joint in two chains that is not in a common prefix of
//!   both (the same variable in two unrelated places);
//! - **assembly mode**: the polished home (paper Sec. 2, c(θ) = 0 solved for
//!   θ_p) more than [`HOME_MOVE`] from the written home: the loop may have
//!   closed in another assembly mode;
//! - **singular home**: the task rows of J̄ rank-deficient at the assembled
//!   home, or more task components than the mechanism can move
//!   ([`home_singularity`]), blamed at the `home` of the joint that best
//!   restores the rank, else at `task:`.
//!
//! The positions come from the file's YAML tree, read again; values through
//! the front end's own expression reader, in every `repeat` copy.
//!
//! [`Builder::deny_warnings`]: crate::Builder::deny_warnings

use std::f64::consts::{PI, TAU};

use crate::frontend::diagnostic::{Diagnostic, Span};
use crate::frontend::expr::{self, Ast, AstKind, ParamValue};
use crate::frontend::fields::{substitute, Copy, Ctx};
use crate::frontend::params::read_parameters;
use crate::frontend::repeat::read_repeat;
use crate::frontend::yaml::{parse_yaml, Node};
use crate::model::{Element, JointKind, Mechanism};

use super::singular_home::{home_singularity, HomeSingularity, TRIAL_STEP};
use super::{assemble, closure_of_rows, Evaluator};

/// Largest ratio of the longest to the shortest non-zero translation.
pub const LENGTH_SPAN: f64 = 100.0;
/// How far (radians; for prismatic joints, times the longest translation)
/// the assembled home may be from the written one.
pub const HOME_MOVE: f64 = 0.05;

/// Every warning for a valid mechanism `m` read from `text` (named `source`
/// in the messages), in line order. Assembles the home for the last lint;
/// when it cannot be assembled, that lint is left to `check`'s error.
pub fn warnings(source: &str, text: &str, m: &Mechanism) -> Vec<Diagnostic> {
    let assembled = Evaluator::new(m)
        .ok()
        .and_then(|ev| assemble(&ev, &m.home(), &closure_of_rows(m)).ok())
        .map(|a| a.q);
    lints(source, text, m, assembled.as_deref())
}

/// The warnings, given the polished home (from [`assemble`]) if there is one:
/// a configuration of `m` as written, one value per joint of `m.joints`
/// (not [`Prepared::assembly`](crate::Prepared::assembly), which is over the
/// prepared mechanism's joints, without those locked for idle motions).
pub fn lints(
    source: &str,
    text: &str,
    m: &Mechanism,
    assembled: Option<&[f64]>,
) -> Vec<Diagnostic> {
    let Ok(root) = parse_yaml(text) else {
        return Vec::new();
    };
    let file = FileView::read(source, &root, m);
    let mut out = Vec::new();
    file.degrees(&mut out);
    file.lengths(&mut out);
    file.shared_joints(&mut out);
    file.coupled_limits(&mut out);
    if let Some(q) = assembled {
        debug_assert_eq!(
            q.len(),
            m.joints.len(),
            "a home over other joints than `m`'s"
        );
        file.assembly_mode(q, &mut out);
        if let Ok(ev) = Evaluator::new(m) {
            file.singular_home(&ev, q, &mut out);
        }
    }
    out.sort_by_key(|d| (d.span.line, d.span.col));
    out
}

/// Where an angle or a translation was written, and what it is.
struct Value<'n> {
    node: &'n Node,
    what: String,
    value: f64,
}

/// A place where joints and chains are written: the top level or one copy of
/// a `repeat` block.
struct Scope<'n> {
    joints: Option<&'n Node>,
    chains: Option<&'n Node>,
    copy: Option<Copy>,
}

/// The file seen by the lints: values with their nodes.
struct FileView<'a, 'n> {
    source: &'a str,
    m: &'a Mechanism,
    /// Parameter name, value nodes (one per list item) and values.
    params: Vec<(String, Vec<&'n Node>, Vec<f64>)>,
    /// Parameters whose definition mentions `pi` or `deg` (perhaps through
    /// another parameter): written in radians.
    in_radians: Vec<bool>,
    angles: Vec<Value<'n>>,
    translations: Vec<Value<'n>>,
    scopes: Vec<Scope<'n>>,
    /// The file's `overrides:` mapping (frontend/imports.rs): where an
    /// imported joint's `home` is written in this file, if anywhere.
    overrides: Option<&'n Node>,
    /// The file's `imports:` list: where a joint or chain declared in an
    /// imported file, and not overridden here, is blamed.
    imports: Option<&'n Node>,
    /// The file's `task:` list and `end_effector:` value.
    task: Option<&'n Node>,
    end_effector: Option<&'n Node>,
}

fn field<'n>(node: &'n Node, name: &str) -> Option<&'n Node> {
    node.as_map()?
        .iter()
        .find(|(k, _)| k.text() == Some(name))
        .map(|(_, v)| v)
}

/// A scalar, or the items of a list.
fn items(node: &Node) -> Vec<&Node> {
    match node.as_seq() {
        Some(v) => v.iter().collect(),
        None => vec![node],
    }
}

impl<'a, 'n> FileView<'a, 'n> {
    fn read(source: &'a str, root: &'n Node, m: &'a Mechanism) -> FileView<'a, 'n> {
        let mut ctx = Ctx::new(source);
        ctx.space = Some(m.space);
        read_parameters(&mut ctx, field(root, "parameters"));
        let mut params = Vec::new();
        if let Some(entries) = field(root, "parameters").and_then(Node::as_map) {
            for ((k, v), slot) in entries.iter().zip(&ctx.params) {
                let nodes = match field(v, "value") {
                    Some(value) => vec![value],
                    None => items(v),
                };
                let values = match &slot.value {
                    Some(ParamValue::List(l)) => l.iter().map(|e| e.eval(&ctx.defaults)).collect(),
                    Some(ParamValue::Scalar(e)) => vec![e.eval(&ctx.defaults)],
                    None => Vec::new(),
                };
                params.push((k.text().unwrap_or("").to_string(), nodes, values));
            }
        }
        let mut scopes = vec![Scope {
            joints: field(root, "joints"),
            chains: field(root, "chains"),
            copy: None,
        }];
        for b in read_repeat(&mut ctx, field(root, "repeat")) {
            for &value in &b.values {
                scopes.push(Scope {
                    joints: b.joints,
                    chains: b.chains,
                    copy: Some(Copy {
                        var: b.var.clone(),
                        value,
                    }),
                });
            }
        }
        let mut view = FileView {
            source,
            m,
            in_radians: Vec::new(),
            params,
            angles: Vec::new(),
            translations: Vec::new(),
            scopes: Vec::new(),
            overrides: field(root, "overrides"),
            imports: field(root, "imports"),
            task: field(root, "task"),
            end_effector: field(root, "end_effector"),
        };
        // a parameter refers only to those above it: one pass in order
        for i in 0..view.params.len() {
            let earlier = |p: &str| view.param(p).is_some_and(|j| j < i && view.in_radians[j]);
            let own = view.params[i]
                .1
                .iter()
                .any(|n| mentions_radians(n, &earlier));
            view.in_radians.push(own);
        }
        for s in &scopes {
            ctx.copy = s.copy.clone();
            view.collect(&mut ctx, s);
        }
        view.scopes = scopes;
        view
    }

    fn param(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|(n, _, _)| n == name)
    }

    /// The expression is written in radians: it mentions `pi`, `deg(…)` or
    /// a parameter that does.
    fn in_radians(&self, node: &Node) -> bool {
        mentions_radians(node, &|p| self.param(p).is_some_and(|j| self.in_radians[j]))
    }

    fn number(ctx: &mut Ctx, node: &Node) -> Option<f64> {
        ctx.number(node, "a value", true).filter(|v| v.is_finite())
    }

    fn push_angle(&mut self, ctx: &mut Ctx, node: &'n Node, what: String) {
        if let Some(value) = Self::number(ctx, node) {
            self.angles.push(Value { node, what, value });
        }
    }

    fn push_translation(&mut self, ctx: &mut Ctx, node: &'n Node, what: &str) {
        let values: Option<Vec<f64>> = items(node).iter().map(|n| Self::number(ctx, n)).collect();
        if let Some(v) = values {
            let value = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            self.translations.push(Value {
                node,
                what: what.to_string(),
                value,
            });
        }
    }

    /// The angles and translations of one scope.
    fn collect(&mut self, ctx: &mut Ctx, s: &Scope<'n>) {
        for (k, v) in s.joints.and_then(Node::as_map).unwrap_or(&[]) {
            let name = substitute(k.text().unwrap_or(""), s.copy.as_ref());
            let ty = field(v, "type").and_then(Node::text).unwrap_or("revolute");
            if ty == "prismatic" {
                continue;
            }
            for f in ["home", "limits"] {
                for item in field(v, f).map(items).unwrap_or_default() {
                    self.push_angle(ctx, item, format!("`{f}` of joint `{name}`"));
                }
            }
        }
        for (_, chain) in s.chains.and_then(Node::as_map).unwrap_or(&[]) {
            for el in chain.as_seq().unwrap_or(&[]) {
                if let Some(r) = field(el, "rotate") {
                    let parts = [
                        ("rpy", "the `rpy` of a `rotate`"),
                        ("angle", "the `angle` of a `rotate`"),
                    ];
                    if r.as_map().is_none() {
                        self.push_angle(ctx, r, "a `rotate` angle".into());
                    }
                    for (f, what) in parts {
                        for item in field(r, f).map(items).unwrap_or_default() {
                            self.push_angle(ctx, item, what.into());
                        }
                    }
                }
                if let Some(o) = field(el, "origin") {
                    for item in field(o, "rpy").map(items).unwrap_or_default() {
                        self.push_angle(ctx, item, "the `rpy` of an `origin`".into());
                    }
                    if let Some(xyz) = field(o, "xyz") {
                        self.push_translation(ctx, xyz, "the `xyz` of an `origin`");
                    }
                }
                if let Some(t) = field(el, "translate") {
                    self.push_translation(ctx, t, "a `translate`");
                }
            }
        }
    }

    fn warn(&self, span: Span, message: String, hint: String) -> Diagnostic {
        Diagnostic::new(self.source, span, message).with_hint(hint)
    }

    /// Angles that look like degrees.
    fn degrees(&self, out: &mut Vec<Diagnostic>) {
        let mut blamed: Vec<Span> = Vec::new();
        for a in &self.angles {
            if a.value.abs() <= TAU + 1e-9 || self.in_radians(a.node) {
                continue;
            }
            // a parameter written in degrees is blamed where it is defined
            let culprit = names(a.node).into_iter().find_map(|p| {
                let (name, nodes, values) = &self.params[self.param(&p)?];
                let k = values.iter().position(|v| v.abs() > TAU + 1e-9)?;
                Some((name.clone(), *nodes.get(k).or(nodes.first())?, values[k]))
            });
            let (span, message, hint) = match culprit {
                Some((name, node, v)) => (
                    node.span,
                    format!(
                        "parameter `{name}` = {v} is used as an angle ({} at line {}) and looks like degrees (|{v}| > 2π)",
                        a.what, a.node.span.line
                    ),
                    format!("angles are in radians: write `deg({v})` if it is in degrees"),
                ),
                None => (
                    a.node.span,
                    format!(
                        "{} is {}: that looks like degrees (|{}| > 2π), but angles are in radians",
                        a.what, a.value, a.value
                    ),
                    match a.node.text().map(str::trim) {
                        Some(t) if t.parse::<f64>().is_ok() => {
                            format!("write `deg({t})` for {t} degrees, or the value in radians")
                        }
                        _ => "convert degrees with `deg(...)`, or write the value in radians".into(),
                    },
                ),
            };
            if !blamed.contains(&span) {
                blamed.push(span);
                out.push(self.warn(span, message, hint));
            }
        }
    }

    /// The longest translation, or 1 when there is none.
    fn scale(&self) -> f64 {
        let l = self
            .translations
            .iter()
            .map(|t| t.value)
            .fold(0.0, f64::max);
        if l > 0.0 {
            l
        } else {
            1.0
        }
    }

    /// Translations spanning more than [`LENGTH_SPAN`]: the one farthest from
    /// the median (in ratio) is reported.
    fn lengths(&self, out: &mut Vec<Diagnostic>) {
        let longest = self.scale();
        let mut t: Vec<&Value> = self
            .translations
            .iter()
            .filter(|t| t.value > 1e-9 * longest)
            .collect();
        if t.len() < 2 {
            return;
        }
        t.sort_by(|a, b| a.value.total_cmp(&b.value));
        let (short, long) = (t[0], t[t.len() - 1]);
        let ratio = long.value / short.value;
        if ratio <= LENGTH_SPAN {
            return;
        }
        let median = t[t.len() / 2].value;
        let (odd, other) = if median / short.value > long.value / median {
            (short, long)
        } else {
            (long, short)
        };
        out.push(self.warn(
            odd.node.span,
            format!(
                "the lengths of this mechanism span a factor of {ratio:.0}: {} is {} long, {} at line {} is {}",
                odd.what,
                sig(odd.value),
                other.what,
                other.node.span.line,
                sig(other.value)
            ),
            "lengths are in metres: are some of them in millimetres? (12 mm is `0.012`)".into(),
        ));
    }

    /// The key of chain `c`'s YAML node, and the node itself.
    fn chain_node(&self, c: usize) -> Option<(&'n Node, Option<&Copy>)> {
        let span = self.m.chains[c].span;
        self.scopes.iter().find_map(|s| {
            let (_, v) = s.chains?.as_map()?.iter().find(|(k, _)| {
                k.span == span
                    && substitute(k.text().unwrap_or(""), s.copy.as_ref()) == self.m.chains[c].name
            })?;
            Some((v, s.copy.as_ref()))
        })
    }

    /// The key and the YAML node of joint `j`'s declaration in this file,
    /// or of its entry under `overrides:`. A joint declared in an imported
    /// file has a span in that file, so the key must also name the joint.
    fn joint_node(&self, j: usize) -> Option<(Span, &'n Node)> {
        let joint = &self.m.joints[j];
        self.declaration(joint.span, &joint.name)
    }

    /// The key and the YAML node of the joint (of θ or coupled) `name`
    /// declared at `span`, or of its entry under `overrides:`.
    fn declaration(&self, span: Span, name: &str) -> Option<(Span, &'n Node)> {
        let declared = self.scopes.iter().find_map(|s| {
            s.joints?.as_map()?.iter().find(|(k, _)| {
                k.span == span
                    && names_joint(&substitute(k.text().unwrap_or(""), s.copy.as_ref()), name)
            })
        });
        let overridden = || {
            self.overrides?
                .as_map()?
                .iter()
                .find(|(k, _)| k.text().is_some_and(|k| names_joint(k, name)))
        };
        declared.or_else(overridden).map(|(k, v)| (k.span, v))
    }

    /// Where to blame something declared in another file and not written
    /// here: the `imports:` list (the span `fallback` otherwise).
    fn imported(&self, fallback: Span) -> Span {
        self.imports.map_or(fallback, |n| n.span)
    }

    /// Coupled joints whose `limits` the master's range maps outside of:
    /// k [lo, hi] + c of the master's limits (format.md, "Coupled joints").
    fn coupled_limits(&self, out: &mut Vec<Diagnostic>) {
        for c in &self.m.coupled {
            let master = &self.m.joints[c.master];
            let (Some((lo, hi)), Some((mlo, mhi))) = (c.limits, master.limits) else {
                continue;
            };
            let (k, offset) = (c.multiplier.eval(&[]), c.offset.eval(&[]));
            let (a, b) = (k * mlo + offset, k * mhi + offset);
            let (from, to) = (a.min(b), a.max(b));
            let slack = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
            if from >= lo - slack && to <= hi + slack {
                continue;
            }
            let span = self
                .declaration(c.span, &c.name)
                .and_then(|(_, d)| field(d, "limits"))
                .map_or(c.span, |n| n.span);
            out.push(self.warn(
                span,
                format!(
                    "coupled joint `{}` moves over [{}, {}] as `{}` moves over its limits [{}, {}], outside its own limits [{}, {}]",
                    c.name,
                    sig(from),
                    sig(to),
                    master.name,
                    sig(mlo),
                    sig(mhi),
                    sig(lo),
                    sig(hi)
                ),
                format!(
                    "narrow the limits of `{}`, or widen those of `{}`, or check `multiplier` and `offset`",
                    master.name, c.name
                ),
            ));
        }
    }

    /// Joints in two chains, not in a common prefix of both.
    fn shared_joints(&self, out: &mut Vec<Diagnostic>) {
        let chains = &self.m.chains;
        let mut reported: Vec<usize> = Vec::new();
        for b in 0..chains.len() {
            for a in 0..b {
                for j in chains[b].joints() {
                    let at = |c: usize| {
                        chains[c]
                            .elements
                            .iter()
                            .position(|e| *e == Element::Joint(j))
                    };
                    let (Some(pa), Some(pb)) = (at(a), at(b)) else {
                        continue;
                    };
                    if pa == pb && chains[a].elements[..=pa] == chains[b].elements[..=pb] {
                        continue;
                    }
                    if reported.contains(&j) {
                        continue;
                    }
                    reported.push(j);
                    let name = &self.m.joints[j].name;
                    let span =
                        self.joint_element(b, name)
                            .unwrap_or_else(|| match self.chain_node(b) {
                                Some(_) => chains[b].span,
                                None => self.imported(chains[b].span),
                            });
                    out.push(self.warn(
                        span,
                        format!(
                            "joint `{name}` is in chains `{}` and `{}` but not in a common prefix of both: the chains differ before it, yet it is one variable",
                            chains[a].name, chains[b].name
                        ),
                        format!(
                            "to share the start of a chain, `include: {}` it; otherwise give each chain its own joint",
                            chains[a].name
                        ),
                    ));
                }
            }
        }
    }

    /// The `joint: name` element of chain `c` (a universal or spherical
    /// joint is written once for its `_x`, `_y`, `_z`).
    fn joint_element(&self, c: usize, name: &str) -> Option<Span> {
        let (chain, copy) = self.chain_node(c)?;
        chain.as_seq()?.iter().find_map(|el| {
            let j = field(el, "joint")?;
            let written = substitute(j.text()?, copy);
            names_joint(&written, name).then_some(j.span)
        })
    }

    /// Where the home of joint `j` is written: its `home` value (the
    /// element of a universal or spherical joint's list), its declaration or
    /// override, or the `imports:` that brought it.
    fn home_span(&self, j: usize) -> Span {
        let joint = &self.m.joints[j];
        let decl = self.joint_node(j);
        let home = decl.and_then(|(_, d)| field(d, "home"));
        let index = ["_x", "_y", "_z"]
            .iter()
            .position(|s| joint.name.ends_with(s))
            .unwrap_or(0);
        home.and_then(|h| h.as_seq().map_or(Some(h), |v| v.get(index)))
            .map(|n| n.span)
            .or(decl.map(|(key, _)| key))
            .unwrap_or_else(|| self.imported(joint.span))
    }

    /// A home where the task rows of J̄ lose rank, or a task the mechanism
    /// cannot follow in every component.
    fn singular_home(&self, ev: &Evaluator, q: &[f64], out: &mut Vec<Diagnostic>) {
        let m = self.m;
        let Some(found) = home_singularity(ev, m, q, self.scale()) else {
            return;
        };
        let names = m.space.task_names();
        let task: Vec<String> = m.task.iter().map(|&r| format!("`{}`", names[r])).collect();
        // the `task:` list, else (all components, by default) the end
        // effector, else the first joint's home
        let at_task = match self.task.or(self.end_effector) {
            Some(t) => t.span,
            None if !m.joints.is_empty() => self.home_span(0),
            None => self.imported(Span::start()),
        };
        let n_t = m.task.len();
        let (span, message, hint) = match found {
            // the default task (every component) of a smaller mechanism is no
            // mistake of the file's: only a written `task:` is warned
            HomeSingularity::TooManyComponents { .. } if self.task.is_none() => return,
            HomeSingularity::TooManyComponents { dof } => (
                at_task,
                format!(
                    "the task has {n_t} components ({}) but the mechanism moves in only {dof} independent {} at home: not every task component can be reached",
                    task.join(", "),
                    if dof == 1 { "way" } else { "ways" }
                ),
                format!(
                    "keep at most {dof} component{} in `task:`, or give the mechanism more joints",
                    if dof == 1 { "" } else { "s" }
                ),
            ),
            HomeSingularity::Singular {
                rank,
                sigma_min,
                sigma_max,
                frozen,
                remedy,
            } => {
                let frozen: Vec<&str> = frozen.iter().map(|&k| task[k].as_str()).collect();
                let still = match frozen.len() {
                    0 => String::new(),
                    1 => format!("; {} does not move at all", frozen[0]),
                    _ => format!("; {} do not move at all", frozen.join(", ")),
                };
                let message = format!(
                    "the home is singular for the task: the task rows of J_bar have rank {rank} of {n_t} (sigma_min {}, sigma_max {}){still}, so the control law cannot move the end effector in every task direction there",
                    sig(sigma_min),
                    sig(sigma_max)
                );
                match remedy {
                    Some((joints, s)) => (
                        self.home_span(joints[0]),
                        message,
                        format!(
                            "move the home of {} (by {TRIAL_STEP} {} sigma_min {}), or start from a regular configuration",
                            quoted(joints.iter().map(|&j| m.joints[j].name.as_str())),
                            if joints.len() == 1 { "it gives" } else { "each, they give" },
                            sig(s)
                        ),
                    ),
                    None => (
                        at_task,
                        message,
                        "choose a home away from the singularity, or fewer task components".into(),
                    ),
                }
            }
        };
        out.push(self.warn(span, message, hint));
    }

    /// Homes that assembly moved far: another assembly mode, perhaps.
    fn assembly_mode(&self, q: &[f64], out: &mut Vec<Diagnostic>) {
        for (i, joint) in self.m.joints.iter().enumerate() {
            let Some(&to) = q.get(i) else { continue };
            let moved = to - joint.home;
            let (distance, tolerance) = match joint.kind {
                JointKind::Revolute => ((moved + PI).rem_euclid(TAU) - PI, HOME_MOVE),
                JointKind::Prismatic => (moved, HOME_MOVE * self.scale()),
            };
            if distance.abs() <= tolerance || !distance.is_finite() {
                continue;
            }
            let span = self.home_span(i);
            out.push(self.warn(
                span,
                format!(
                    "the assembled home of `{}` is {}, {} from the written {}: the loops closed elsewhere, perhaps in another assembly mode",
                    joint.name,
                    sig(to),
                    sig(distance.abs()),
                    joint.home
                ),
                format!(
                    "if that is the mode you mean, write `home: {}`; otherwise correct the `home` values to pick the mode",
                    sig(to)
                ),
            ));
        }
    }
}

/// `a`, `a` and `b`, `a`, `b` and `c`: names in backquotes.
fn quoted<'s>(names: impl Iterator<Item = &'s str>) -> String {
    let names: Vec<String> = names.map(|n| format!("`{n}`")).collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => names.concat(),
    }
}

/// The joint written `written` is the joint `name`: the same, or one axis
/// (`_x`, `_y`, `_z`) of a universal or spherical joint written once.
fn names_joint(written: &str, name: &str) -> bool {
    written == name
        || name
            .strip_prefix(written)
            .is_some_and(|r| ["_x", "_y", "_z"].contains(&r))
}

/// The parameter names an expression uses.
fn names(node: &Node) -> Vec<String> {
    node.text()
        .and_then(|t| expr::parse_expr(t).ok())
        .map(|a| {
            a.names()
                .into_iter()
                .map(|(n, _, _)| n.to_string())
                .collect()
        })
        .unwrap_or_default()
}

/// `pi`, `deg(…)`, or a name for which `radians` holds, in the expression.
fn mentions_radians(node: &Node, radians: &dyn Fn(&str) -> bool) -> bool {
    fn walk(a: &Ast, radians: &dyn Fn(&str) -> bool) -> bool {
        match &a.kind {
            AstKind::Num(_) => false,
            AstKind::Name(n) => n == "pi" || radians(n),
            AstKind::Index(n, i) => radians(n) || walk(i, radians),
            AstKind::Neg(x) => walk(x, radians),
            AstKind::Bin(_, x, y) => walk(x, radians) || walk(y, radians),
            AstKind::Call(name, args) => name == "deg" || args.iter().any(|x| walk(x, radians)),
        }
    }
    node.text()
        .and_then(|t| expr::parse_expr(t).ok())
        .is_some_and(|a| walk(&a, radians))
}

/// A number for a message: six decimals without trailing zeros, or in
/// scientific notation when tiny or huge.
fn sig(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e6).contains(&v.abs()) {
        return format!("{v:.3e}");
    }
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
