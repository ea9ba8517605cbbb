//! The YAML of an imported MJCF model: joints in file order, one chain per
//! end body (shared prefixes through `include`, as the URDF importer), one
//! per site tip and per closure side, then the closures.

use super::orient::{self, Frame};
use super::read::{EqualityKind, Joint, JointKind, Model};
use super::{path, Plan, Role, Side};
use crate::frontend::suggest;
use crate::import::{axis, identifier, list, num, tree, unique};
use std::collections::BTreeMap;
use std::fmt::Write;

/// `translate`/`rotate` elements placing `frame` (none for the identity).
fn frame_elements(out: &mut String, frame: &Frame, note: &str) {
    let mut note = format!("   # {note}");
    if frame.pos != [0.0; 3] {
        let _ = writeln!(out, "    - translate: {}{note}", list(&frame.pos));
        note.clear();
    }
    if let Some((a, angle)) = orient::to_axis_angle(frame.quat) {
        let _ = writeln!(
            out,
            "    - rotate: {{ axis: {}, angle: {} }}{note}",
            axis(a),
            num(angle)
        );
        note.clear();
    }
    if !note.is_empty() {
        let _ = writeln!(out, "    #{} (no offset)", &note[4..]);
    }
}

/// The elements of one joint of a body: a hinge turns by `qpos − ref` about
/// its axis through `pos`, a slide moves by `qpos − ref`, a ball turns about
/// `pos`; a held joint is its fixed motion at the held value.
fn joint_elements(out: &mut String, j: &Joint, role: &Role, id: &str) {
    let delta = match role {
        Role::Held(v, why) => {
            let _ = writeln!(out, "    # {} joint `{}`: {why}", j.kind.name(), j.name);
            v - j.reference
        }
        _ => 0.0,
    };
    let moving = !matches!(role, Role::Held(..));
    let pivot = matches!(j.kind, JointKind::Hinge | JointKind::Ball) && j.pos != [0.0; 3];
    let turns = j.kind == JointKind::Ball && moving
        || j.kind == JointKind::Hinge && (moving || delta != 0.0);
    if pivot && turns {
        let _ = writeln!(
            out,
            "    - translate: {}   # the axis of `{}`",
            list(&j.pos),
            j.name
        );
    }
    if moving {
        let _ = writeln!(out, "    - joint: {id}");
    }
    let shift = if moving { -j.reference } else { delta };
    if shift != 0.0 {
        match j.kind {
            JointKind::Hinge => {
                let why = if moving {
                    "qpos − ref"
                } else {
                    "the held value"
                };
                let _ = writeln!(
                    out,
                    "    - rotate: {{ axis: {}, angle: {} }}   # {why}",
                    axis(j.axis),
                    num(shift)
                );
            }
            JointKind::Slide => {
                let _ = writeln!(out, "    - translate: {}", list(&j.axis.map(|a| a * shift)));
            }
            JointKind::Ball | JointKind::Free => {}
        }
    }
    if pivot && turns {
        let _ = writeln!(out, "    - translate: {}", list(&j.pos.map(|x| -x)));
    }
}

/// The line declaring one imported joint.
fn joint_line(
    out: &mut String,
    j: &Joint,
    body: &str,
    role: &Role,
    ids: &BTreeMap<String, String>,
) {
    let id = &ids[&j.name];
    let renamed = if *id != j.name { ", renamed" } else { "" };
    let note = format!(
        "# MJCF {} joint `{}` of body `{body}`{renamed}",
        j.kind.name(),
        j.name
    );
    let kind = match j.kind {
        JointKind::Hinge => "revolute",
        JointKind::Slide => "prismatic",
        _ => "spherical",
    };
    let axis_text = if j.kind == JointKind::Ball {
        String::new()
    } else {
        format!(", axis: {}", axis(j.axis))
    };
    // a coupled joint takes its value from its master: no `actuated`, no `home`
    let (actuated, coupling) = match role {
        Role::Active => (", actuated: true", String::new()),
        Role::Mimic {
            master,
            multiplier,
            offset,
        } => (
            "",
            format!(
                ", mimic: {{ joint: {}, multiplier: {}, offset: {} }}",
                ids[master],
                num(*multiplier),
                num(*offset)
            ),
        ),
        _ => ("", String::new()),
    };
    let (home, limits, dropped) = if j.kind == JointKind::Ball {
        let cone = if j.range.is_some() {
            "; its cone range is not imported"
        } else {
            ""
        };
        ("[0, 0, 0]".to_string(), String::new(), cone.to_string())
    } else {
        let home = j.reference;
        match j.range {
            Some([lo, hi]) if lo <= home && home <= hi => (
                num(home),
                format!(", limits: {}", list(&[lo, hi])),
                String::new(),
            ),
            Some(r) => (
                num(home),
                String::new(),
                format!("; range {} not written: qpos0 is outside it", list(&r)),
            ),
            None => (num(home), String::new(), String::new()),
        }
    };
    if coupling.is_empty() {
        let _ = writeln!(
            out,
            "  {id}: {{ type: {kind}{actuated}{axis_text}{limits}, home: {home} }}   {note}{dropped}"
        );
    } else {
        let _ = writeln!(
            out,
            "  {id}: {{ type: {kind}{axis_text}{limits}{coupling} }}   {note}, coupled by <equality><joint>{dropped}"
        );
    }
}

/// The body chain of every chain end, named after the body, in file order
/// (so that a chain comes before the chains that include it).
fn body_chains(model: &Model, plan: &Plan, used: &mut Vec<String>) -> Vec<(usize, String)> {
    let keys: Vec<(&str, Vec<&str>)> = plan
        .ends
        .iter()
        .map(|&e| {
            let names = path(model, e)
                .into_iter()
                .map(|b| model.bodies[b].name.as_str());
            (model.bodies[e].name.as_str(), names.collect())
        })
        .collect();
    let mut ends: Vec<usize> = tree::chain_ends(&keys)
        .into_iter()
        .map(|name| model.body(name).expect("chain ends are bodies"))
        .collect();
    ends.sort_unstable();
    ends.into_iter()
        .map(|b| (b, unique(identifier(&model.bodies[b].name), used)))
        .collect()
}

/// The YAML text of the plan.
pub fn yaml(file: &str, model: &Model, plan: &Plan) -> String {
    let shown = std::path::Path::new(file)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.to_string());
    let mut used_joints = Vec::new();
    let mut ids: BTreeMap<String, String> = BTreeMap::new();
    for j in model.joint_names().filter(|j| plan.roles.contains_key(*j)) {
        ids.insert(j.to_string(), unique(identifier(j), &mut used_joints));
    }
    let mut used = Vec::new();
    let bodies = body_chains(model, plan, &mut used);
    let chain_of = |b: usize| {
        bodies
            .iter()
            .find(|(e, _)| *e == b)
            .map(|(_, n)| n.as_str())
    };

    let mut out = String::new();
    let tips: Vec<String> = plan.tips.iter().map(|t| format!("`{}`", t.name)).collect();
    let _ = writeln!(
        out,
        "# Imported by `mechgen import mjcf` from {shown} (model `{}`), tips {}.",
        model.name,
        tips.join(", ")
    );
    out.push_str("# Joint values are MuJoCo's qpos (radians, metres); home is qpos0. Re-import rather than edit.\n");
    out.push_str("format: 1\n");
    let name = suggest::to_snake_case(&model.name).unwrap_or_else(|| "imported_model".to_string());
    let _ = writeln!(out, "name: {name}");
    let _ = writeln!(
        out,
        "description: The MJCF model `{}` ({shown}), imported by mechgen",
        model.name
    );
    out.push_str("space: spatial\njoints:\n");
    for body in &model.bodies {
        for j in body.joints.iter() {
            match &plan.roles.get(&j.name) {
                Some(Role::Held(..)) | None => {}
                Some(role) => joint_line(&mut out, j, &body.name, role, &ids),
            }
        }
    }
    out.push_str("chains:\n");
    for (end, chain) in &bodies {
        let p = path(model, *end);
        let from = (0..p.len() - 1).rev().find(|&k| chain_of(p[k]).is_some());
        let start = from
            .map(|k| model.bodies[p[k]].name.as_str())
            .unwrap_or("world");
        let _ = writeln!(
            out,
            "  {chain}:   # MJCF body `{}`, from `{start}`",
            model.bodies[*end].name
        );
        if let Some(k) = from {
            let _ = writeln!(out, "    - include: {}", chain_of(p[k]).expect("an end"));
        }
        let mut elements = from.is_some();
        for &b in &p[from.map_or(0, |k| k + 1)..] {
            let body = &model.bodies[b];
            frame_elements(&mut out, &body.frame, &format!("body `{}`", body.name));
            elements |= body.frame != Frame::IDENTITY;
            for j in &body.joints {
                let role = &plan.roles[&j.name];
                joint_elements(
                    &mut out,
                    j,
                    role,
                    ids.get(&j.name).map_or("", String::as_str),
                );
                elements |= !matches!(role, Role::Held(..));
            }
        }
        if !elements {
            out.push_str("    - translate: [0, 0, 0]   # the body's frame is its parent's\n");
        }
    }
    // a chain that is a body chain and a frame in it (a site tip, a closure side)
    let mut attached = |out: &mut String, name: String, side: &Side, note: String| -> String {
        let chain = unique(identifier(&name), &mut used);
        let _ = writeln!(out, "  {chain}:   # {note}");
        if let Some(body) = chain_of(side.body) {
            let _ = writeln!(out, "    - include: {body}");
        }
        frame_elements(out, &side.offset, "in the body's frame");
        if chain_of(side.body).is_none() && side.offset == Frame::IDENTITY {
            out.push_str("    - translate: [0, 0, 0]   # the world frame\n");
        }
        chain
    };
    let mut end_effector = None;
    for t in &plan.tips {
        let chain = match t.site {
            Some(s) => {
                let site = &model.sites[s];
                let side = Side {
                    body: site.body,
                    offset: site.frame,
                };
                let note = format!(
                    "MJCF site `{}` of body `{}`",
                    site.name, model.bodies[site.body].name
                );
                attached(&mut out, site.name.clone(), &side, note)
            }
            None => chain_of(t.body).expect("tip bodies end chains").to_string(),
        };
        end_effector.get_or_insert(chain);
    }
    let mut closures = String::new();
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for c in &plan.closures {
        let eq = &model.equalities[c.equality];
        let kind = if c.pose { "weld" } else { "connect" };
        let n = counts.entry(kind).or_default();
        *n += 1;
        let base = eq.name.clone().unwrap_or_else(|| format!("{kind}{n}"));
        let mut names = Vec::new();
        for (k, side) in c.sides.iter().enumerate() {
            let body = &model.bodies[side.body].name;
            let role = if k == 0 { "body1" } else { "body2" };
            let note = format!(
                "<equality><{kind}> at line {}: its {role} `{body}`",
                eq.span.line
            );
            names.push(attached(&mut out, format!("{base}_on_{body}"), side, note));
        }
        let what = match &eq.kind {
            EqualityKind::Connect { .. } => {
                "position   # connect: the anchor of body1, on body2 (placed at qpos0)"
            }
            _ => "pose   # weld: body2 at relpose in body1",
        };
        let _ = writeln!(
            closures,
            "  - chains: [{}]\n    constrain: {what}",
            names.join(", ")
        );
    }
    if !closures.is_empty() {
        out.push_str("closures:\n");
        out.push_str(&closures);
    }
    let _ = writeln!(
        out,
        "end_effector: {}",
        end_effector.expect("at least one tip")
    );
    out
}
