//! `mechgen import mjcf`: a MuJoCo MJCF model written as a format-1
//! mechanism file (docs/mjcf.md).
//!
//! Each `--tip` body or site gets a chain from the world, as MuJoCo places it
//! (tip poses are world poses, `xpos`/`xquat`, `site_xpos`); every
//! `<equality>` `connect` or `weld` whose loop shares a joint with the
//! imported ones is a closure between two more chains (point or full pose),
//! and its bodies are imported too (repeated until nothing changes); a
//! `<equality><joint>` between imported joints is a coupled (`mimic`) joint.
//! Joint values are MuJoCo's `qpos` (radians, metres): a hinge turns by
//! `qpos − ref` about its axis through its `pos`, so `home` is `qpos0`. The
//! output depends only on the text and the options.

mod orient;
mod read;
mod write;

use crate::frontend::diagnostic::{Diagnostic, Diagnostics, Span};
use crate::frontend::suggest;
use orient::Frame;
use read::{EqualityKind, JointKind, Model};
use std::collections::BTreeMap;

/// What to import from an MJCF file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MjcfOptions {
    /// The end bodies or sites, one chain each (at least one).
    pub tips: Vec<String>,
    /// When not empty: exactly these joints are active (the actuators' choice is replaced).
    pub active: Vec<String>,
    /// Joints made passive even where an actuator drives them.
    pub passive: Vec<String>,
    /// Joints held at `qpos0` (e.g. stiff springs).
    pub lock: Vec<String>,
}

/// Imports an MJCF text; `file` is the name used in messages and in the
/// header comment (give a relative path or a file name).
pub fn import_mjcf(file: &str, text: &str, options: &MjcfOptions) -> Result<String, Diagnostics> {
    let fail = |items: Vec<Diagnostic>| Diagnostics::from_items(file, text, items);
    let model = read::read_model(file, text).map_err(fail)?;
    let plan = Plan::new(file, &model, options).map_err(fail)?;
    Ok(write::yaml(file, &model, &plan))
}

/// What becomes of one imported joint.
#[derive(Clone, Debug, PartialEq)]
enum Role {
    /// Driven (`actuated: true`).
    Active,
    /// Solved from the closures.
    Passive,
    /// Not a variable: held at this `qpos` (locked, a floating root, or fixed by an equality).
    Held(f64, &'static str),
    /// θ = multiplier · θ_master + offset.
    Mimic {
        master: String,
        multiplier: f64,
        offset: f64,
    },
}

/// One end of a closure: a body and a frame in it.
#[derive(Clone, Debug, PartialEq)]
struct Side {
    body: usize,
    offset: Frame,
}

/// A `connect` (point) or `weld` (pose) imported as a closure.
#[derive(Clone, Debug, PartialEq)]
struct Closure {
    /// Index into `model.equalities`.
    equality: usize,
    sides: [Side; 2],
    pose: bool,
}

/// A tip: a body, or a site of a body.
#[derive(Clone, Debug, PartialEq)]
struct Tip {
    name: String,
    body: usize,
    site: Option<usize>,
}

/// Everything decided before writing.
struct Plan {
    tips: Vec<Tip>,
    /// The bodies whose chains are needed (tips' bodies, closures' bodies), in order.
    ends: Vec<usize>,
    /// Imported joint name → its role.
    roles: BTreeMap<String, Role>,
    closures: Vec<Closure>,
}

/// The bodies from below the world down to `body`.
fn path(model: &Model, body: usize) -> Vec<usize> {
    let mut p = Vec::new();
    let mut b = body;
    while let Some(parent) = model.bodies[b].parent {
        p.push(b);
        b = parent;
    }
    p.reverse();
    p
}

/// The world frame of `body` at `qpos0`, where every joint is at its zero motion.
fn world_at_qpos0(model: &Model, body: usize) -> Frame {
    path(model, body)
        .iter()
        .fold(Frame::IDENTITY, |f, &b| f.then(&model.bodies[b].frame))
}

fn error(file: &str, span: Span, message: String, hint: String) -> Diagnostic {
    Diagnostic::new(file, span, message).with_hint(hint)
}

impl Plan {
    fn new(file: &str, model: &Model, options: &MjcfOptions) -> Result<Plan, Vec<Diagnostic>> {
        if options.tips.is_empty() {
            return Err(vec![error(
                file,
                model.span,
                "no tip body or site given".to_string(),
                "name the end body (or site) of each chain with --tip BODY".to_string(),
            )]);
        }
        let mut errors = Vec::new();
        let mut tips = Vec::new();
        for t in &options.tips {
            if let Some(body) = model.body(t).filter(|&b| b > 0) {
                tips.push(Tip {
                    name: t.clone(),
                    body,
                    site: None,
                });
            } else if let Some(s) = model.sites.iter().position(|s| &s.name == t) {
                tips.push(Tip {
                    name: t.clone(),
                    body: model.sites[s].body,
                    site: Some(s),
                });
            } else {
                let names = model.bodies[1..]
                    .iter()
                    .map(|b| b.name.as_str())
                    .chain(model.sites.iter().map(|s| s.name.as_str()));
                let hint = suggest::did_you_mean(t, names)
                    .unwrap_or_else(|| "--tip takes the name of a <body> or <site>".to_string());
                errors.push(error(
                    file,
                    model.span,
                    format!("--tip `{t}`: the model has no body or site of that name"),
                    hint,
                ));
            }
        }
        for (flag, names) in [
            ("--active", &options.active),
            ("--passive", &options.passive),
            ("--lock", &options.lock),
        ] {
            for n in names {
                if model.joint(n).is_none() {
                    let hint = suggest::did_you_mean(n, model.joint_names())
                        .unwrap_or_else(|| format!("{flag} takes the name of a <joint>"));
                    errors.push(error(
                        file,
                        model.span,
                        format!("{flag} `{n}`: the model has no joint of that name"),
                        hint,
                    ));
                }
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        let mut ends: Vec<usize> = Vec::new();
        for t in tips.iter().filter(|t| t.body > 0) {
            if !ends.contains(&t.body) {
                ends.push(t.body);
            }
        }
        let included = Self::close_loops(file, model, &mut ends)?;
        let imported: Vec<usize> = {
            let mut b: Vec<usize> = ends.iter().flat_map(|&e| path(model, e)).collect();
            b.sort_unstable();
            b.dedup();
            b
        };
        let mut roles = BTreeMap::new();
        for &b in &imported {
            let body = &model.bodies[b];
            let floating = model.bodies[b].parent == Some(0)
                && (body.joints.iter().any(|j| j.kind == JointKind::Free)
                    || (body.joints.iter().any(|j| j.kind == JointKind::Ball)
                        && body.joints.iter().any(|j| j.kind == JointKind::Slide)
                        && body.joints.iter().all(|j| j.kind != JointKind::Hinge)));
            for j in &body.joints {
                if j.kind == JointKind::Free && !floating {
                    errors.push(error(
                        file,
                        j.span,
                        format!("the free joint `{}` is not on a body of the world", j.name),
                        "MuJoCo allows free joints only on top-level bodies".to_string(),
                    ));
                }
                let name = &j.name;
                let role = if floating {
                    Role::Held(j.reference, "the floating root, held at its qpos0 pose")
                } else if options.lock.contains(name) {
                    Role::Held(j.reference, "locked (--lock)")
                } else if options.passive.contains(name) {
                    Role::Passive
                } else if options.active.contains(name)
                    || (options.active.is_empty() && model.actuated.contains(name))
                {
                    Role::Active
                } else {
                    Role::Passive
                };
                roles.insert(name.clone(), role);
            }
        }
        for flag in [&options.active, &options.passive, &options.lock] {
            for n in flag.iter().filter(|n| !roles.contains_key(*n)) {
                errors.push(error(
                    file,
                    model.span,
                    format!("joint `{n}` is not on the paths to the tips or the loops that close on them"),
                    "name an imported joint, or add a --tip below it".to_string(),
                ));
            }
        }
        let mut closures = Vec::new();
        for &e in &included {
            let eq = &model.equalities[e];
            match &eq.kind {
                EqualityKind::Connect {
                    body1,
                    body2,
                    anchor,
                } => {
                    let world = world_at_qpos0(model, *body1).point(*anchor);
                    let local = world_at_qpos0(model, *body2).inverse().point(world);
                    let at = |body: usize, pos: [f64; 3]| Side {
                        body,
                        offset: Frame {
                            pos,
                            quat: orient::IDENTITY,
                        },
                    };
                    closures.push(Closure {
                        equality: e,
                        sides: [at(*body1, *anchor), at(*body2, local)],
                        pose: false,
                    });
                }
                EqualityKind::Weld {
                    body1,
                    body2,
                    relpose,
                } => {
                    let offset = relpose.unwrap_or_else(|| {
                        world_at_qpos0(model, *body1)
                            .inverse()
                            .then(&world_at_qpos0(model, *body2))
                    });
                    closures.push(Closure {
                        equality: e,
                        sides: [
                            Side {
                                body: *body1,
                                offset,
                            },
                            Side {
                                body: *body2,
                                offset: Frame::IDENTITY,
                            },
                        ],
                        pose: true,
                    });
                }
                EqualityKind::Joint { .. } => {
                    if let Err(d) = couple(file, model, eq, &mut roles) {
                        errors.push(d);
                    }
                }
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        Ok(Plan {
            tips,
            ends,
            roles,
            closures,
        })
    }

    /// Adds to `ends` the bodies of every equality whose loop (or coupled
    /// joint) touches an imported joint, until nothing changes; returns those
    /// equalities in file order.
    fn close_loops(
        file: &str,
        model: &Model,
        ends: &mut Vec<usize>,
    ) -> Result<Vec<usize>, Vec<Diagnostic>> {
        let mut included: Vec<usize> = Vec::new();
        loop {
            let imported: Vec<usize> = ends.iter().flat_map(|&e| path(model, e)).collect();
            let has_joint = |b: &usize| !model.bodies[*b].joints.is_empty();
            let mut added = false;
            for (i, eq) in model.equalities.iter().enumerate() {
                if included.contains(&i) {
                    continue;
                }
                let bodies = match &eq.kind {
                    EqualityKind::Connect { body1, body2, .. }
                    | EqualityKind::Weld { body1, body2, .. } => {
                        let (p1, p2) = (path(model, *body1), path(model, *body2));
                        let in_loop = p1
                            .iter()
                            .filter(|b| !p2.contains(b))
                            .chain(p2.iter().filter(|b| !p1.contains(b)));
                        let touches = in_loop
                            .filter(|b| has_joint(b))
                            .any(|b| imported.contains(b));
                        if !touches {
                            continue;
                        }
                        vec![*body1, *body2]
                    }
                    EqualityKind::Joint { joint1, joint2, .. } => {
                        let mut bodies = Vec::new();
                        for j in std::iter::once(joint1).chain(joint2) {
                            match model.joint(j) {
                                Some((b, _)) => bodies.push(b),
                                None => {
                                    let hint = suggest::did_you_mean(j, model.joint_names())
                                        .unwrap_or_else(|| {
                                            "name a <joint> of the model".to_string()
                                        });
                                    return Err(vec![error(
                                        file,
                                        eq.span,
                                        format!("the joint equality names a missing joint `{j}`"),
                                        hint,
                                    )]);
                                }
                            }
                        }
                        if !bodies.iter().any(|b| imported.contains(b)) {
                            continue;
                        }
                        bodies
                    }
                };
                included.push(i);
                for b in bodies.into_iter().filter(|&b| b > 0) {
                    if !ends.contains(&b) {
                        ends.push(b);
                    }
                }
                added = true;
            }
            if !added {
                included.sort_unstable();
                return Ok(included);
            }
        }
    }
}

/// The role of the joints of a `<equality><joint>`: joint1 − ref1 = c0 + c1
/// (joint2 − ref2), i.e. joint1 = c1 joint2 + (ref1 + c0 − c1 ref2); inverted
/// when joint1 is the active one; without joint2, joint1 is held at ref1 + c0.
fn couple(
    file: &str,
    model: &Model,
    eq: &read::Equality,
    roles: &mut BTreeMap<String, Role>,
) -> Result<(), Diagnostic> {
    let EqualityKind::Joint {
        joint1,
        joint2,
        polycoef: [c0, c1],
    } = &eq.kind
    else {
        return Ok(());
    };
    let refused = |message: String, hint: &str| error(file, eq.span, message, hint.to_string());
    let (_, j1) = model
        .joint(joint1)
        .expect("checked when the loops were closed");
    let Some(joint2) = joint2 else {
        roles.insert(
            joint1.clone(),
            Role::Held(j1.reference + c0, "fixed by a joint equality"),
        );
        return Ok(());
    };
    let (_, j2) = model
        .joint(joint2)
        .expect("checked when the loops were closed");
    for j in [j1, j2] {
        if !matches!(j.kind, JointKind::Hinge | JointKind::Slide) {
            return Err(refused(
                format!(
                    "the coupled joint `{}` is a {} joint",
                    j.name,
                    j.kind.name()
                ),
                "mechgen couples hinge and slide joints",
            ));
        }
    }
    let offset = j1.reference + c0 - c1 * j2.reference;
    // the follower is joint1, unless joint1 is fixed (active or held) and joint2 is not
    let fixed = |r: &Role| matches!(r, Role::Active | Role::Held(..));
    let (slave, master, multiplier, offset) = match (fixed(&roles[joint1]), fixed(&roles[joint2])) {
        (true, true) => return Err(refused(
            format!("`{joint1}` and `{joint2}` are coupled and both active (or locked)"),
            "make one of them passive (--passive JOINT) and not locked: it then follows the other",
        )),
        (true, false) if *c1 == 0.0 => {
            return Err(refused(
                format!("`{joint2}` cannot follow `{joint1}`: the coupling's slope is 0"),
                "make the other joint the active one",
            ))
        }
        (true, false) => (joint2, joint1, 1.0 / c1, -offset / c1),
        (false, _) => (joint1, joint2, *c1, offset),
    };
    // a master that is itself coupled is followed by the format (docs/format.md)
    match (&roles[slave], &roles[master]) {
        (Role::Mimic { .. }, _) => Err(refused(
            format!("`{slave}` would follow both `{master}` and another joint"),
            "a joint follows one other joint: check the joint equalities",
        )),
        (_, Role::Held(v, _)) => {
            let value = multiplier * v + offset;
            roles.insert(slave.clone(), Role::Held(value, "coupled to a held joint"));
            Ok(())
        }
        _ => {
            roles.insert(
                slave.clone(),
                Role::Mimic {
                    master: master.clone(),
                    multiplier,
                    offset,
                },
            );
            Ok(())
        }
    }
}
