//! `mechgen import urdf`: a URDF robot written as a format-1 mechanism file.
//!
//! Each `--tip` link becomes a chain from the base link; fixed joints become
//! `origin` elements, `revolute`, `continuous` and `prismatic` joints become
//! active joints with their axis, limits and a `home` (given, else the middle
//! of the limits, else 0), each URDF joint's `<origin>` an `origin` element
//! (translate then rpy, as in URDF). Several tips share their common prefix:
//! where the paths part, the shared part is a chain of its own, named after
//! the link where they part, that the others `include` (so that the shared
//! joints are the same joints). Comments carry the URDF names; a name that is
//! not a valid identifier is made one, and says so.
//!
//! A moving joint with `<mimic joint= multiplier= offset=>` becomes a coupled
//! joint (`mimic:`, docs/format.md "Coupled joints"): not a joint of θ, its
//! value `multiplier · master + offset`. A master that is not on the paths to
//! the tips is declared anyway, as an active joint of θ in no chain (so that
//! the coupled joint has a value), with a comment saying so; a mimicked
//! master that mimics another is followed. A `fixed` joint carrying a stray
//! `<mimic>` stays fixed (its mimic is noted in a comment and ignored).
//!
//! Refused, naming the joint and its line: `floating` and `planar` joints on
//! the path to a tip, and a `<mimic>` naming no moving joint of the robot.
//! The output depends only on the URDF text and the options, so importing
//! twice gives the same bytes.

pub(crate) mod tree;
pub(crate) mod urdf;

use crate::frontend::diagnostic::{Diagnostic, Diagnostics};
use crate::frontend::suggest;
use std::collections::BTreeMap;
use std::fmt::Write;
use urdf::{Joint, JointType};

/// What to import.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UrdfOptions {
    /// The end links, one chain each (at least one).
    pub tips: Vec<String>,
    /// The base link (default: the root of the URDF tree).
    pub base: Option<String>,
    /// `home` of joints by URDF (or imported) name.
    pub home: Vec<(String, f64)>,
}

/// Imports a URDF text; `file` is the name used in messages and in the
/// header comment (give a relative path or a file name).
pub fn import_urdf(file: &str, text: &str, options: &UrdfOptions) -> Result<String, Diagnostics> {
    let fail = |items: Vec<Diagnostic>| Diagnostics::from_items(file, text, items);
    let robot = urdf::read_robot(file, text).map_err(fail)?;
    let tree = tree::Tree::new(file, &robot, options.base.as_deref()).map_err(fail)?;
    if options.tips.is_empty() {
        return Err(fail(vec![Diagnostic::new(
            file,
            robot.span,
            "no tip link given",
        )
        .with_hint("name the end link of each chain with --tip LINK")]));
    }
    let mut paths = Vec::new();
    let mut errors = Vec::new();
    for tip in &options.tips {
        match tree.path(file, tip) {
            Ok(p) => paths.push((tip.as_str(), p)),
            Err(e) => errors.push(e),
        }
    }
    if !errors.is_empty() {
        return Err(fail(errors));
    }
    let masters = masters(file, &robot, &paths).map_err(|e| fail(vec![e]))?;
    let names = Names::new(&paths, &masters);
    for (name, _) in &options.home {
        if names.joint(name).is_none() {
            let known: Vec<&str> = names.joints.keys().map(String::as_str).collect();
            let hint = suggest::did_you_mean(name, known.iter().copied())
                .unwrap_or_else(|| format!("the imported joints are {}", known.join(", ")));
            return Err(fail(vec![Diagnostic::new(
                file,
                robot.span,
                format!("--home `{name}`: no moving joint of that name on the paths to the tips"),
            )
            .with_hint(hint)]));
        }
    }
    Ok(write_yaml(
        file,
        &robot.name,
        &tree.base,
        &paths,
        &masters,
        &names,
        options,
    ))
}

/// The joints that moving joints on `paths` mimic, directly or through other
/// mimicked joints, and that are not on the paths themselves (in the order
/// met); a `<mimic>` naming a joint that is missing or does not move is an
/// error at the `<mimic>`.
fn masters<'r>(
    file: &str,
    robot: &'r urdf::Robot,
    paths: &[(&str, Vec<&'r Joint>)],
) -> Result<Vec<&'r Joint>, Diagnostic> {
    let on_paths = |name: &str| paths.iter().any(|(_, p)| p.iter().any(|j| j.name == name));
    let mut out: Vec<&Joint> = Vec::new();
    let mut todo: Vec<&Joint> = paths.iter().flat_map(|(_, p)| p.iter().copied()).collect();
    while let Some(j) = todo.first().copied() {
        todo.remove(0);
        let Some(m) = j.mimic.as_ref().filter(|_| j.kind != JointType::Fixed) else {
            continue;
        };
        let master = robot.joints.iter().find(|x| x.name == m.joint);
        let Some(master) = master.filter(|x| moves(x.kind)) else {
            let what = match master {
                Some(x) => format!("a {} joint", x.kind.name()),
                None => "not a joint of the robot".to_string(),
            };
            return Err(Diagnostic::new(
                file,
                m.span,
                format!("joint `{}` mimics `{}`, which is {what}", j.name, m.joint),
            )
            .with_hint("a <mimic> names a revolute, continuous or prismatic joint of the robot"));
        };
        if !on_paths(&master.name) && !out.iter().any(|x| x.name == master.name) {
            out.push(master);
            todo.push(master);
        }
    }
    Ok(out)
}

/// Revolute, continuous and prismatic joints (the ones imported as joints).
fn moves(kind: JointType) -> bool {
    matches!(
        kind,
        JointType::Revolute | JointType::Continuous | JointType::Prismatic
    )
}

/// The identifiers of the imported joints and chains.
struct Names {
    /// URDF joint name → identifier, for moving joints.
    joints: BTreeMap<String, String>,
}

impl Names {
    fn new(paths: &[(&str, Vec<&Joint>)], masters: &[&Joint]) -> Names {
        let mut joints = BTreeMap::new();
        let mut used = Vec::new();
        let on_paths = paths.iter().flat_map(|(_, p)| p.iter());
        for j in on_paths
            .chain(masters)
            .filter(|j| j.kind != JointType::Fixed)
        {
            if !joints.contains_key(&j.name) {
                joints.insert(j.name.clone(), unique(identifier(&j.name), &mut used));
            }
        }
        Names { joints }
    }

    fn joint(&self, name: &str) -> Option<&str> {
        self.joints
            .get(name)
            .or_else(|| self.joints.values().find(|v| *v == name))
            .map(String::as_str)
    }
}

/// A valid, non-keyword identifier from a URDF name (`left-s0` → `left_s0`, `1a` → `j_1a`).
fn identifier(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') || s == "_" {
        s = format!("j_{s}");
    }
    if suggest::is_rust_keyword(&s) {
        s.push('_');
    }
    s
}

/// `name`, or `name_2`, `name_3`… if taken (compared in upper case, as the generated constants are).
fn unique(name: String, used: &mut Vec<String>) -> String {
    let mut candidate = name.clone();
    let mut k = 2;
    while used.iter().any(|u| u.eq_ignore_ascii_case(&candidate)) {
        candidate = format!("{name}_{k}");
        k += 1;
    }
    used.push(candidate.clone());
    candidate
}

/// Shortest round-trip decimal, without `-0`.
fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else {
        format!("{x}")
    }
}

fn list(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", ")
    )
}

fn axis(a: [f64; 3]) -> String {
    match a {
        [1.0, 0.0, 0.0] => "x".to_string(),
        [0.0, 1.0, 0.0] => "y".to_string(),
        [0.0, 0.0, 1.0] => "z".to_string(),
        _ => list(&a),
    }
}

/// The links where the paths to two tips part, and the tips: each ends a chain.
fn chain_ends<'a>(paths: &'a [(&'a str, Vec<&'a Joint>)]) -> Vec<&'a str> {
    let mut ends: Vec<&str> = Vec::new();
    for (i, (tip, p)) in paths.iter().enumerate() {
        for (_, q) in &paths[..i] {
            let shared = p
                .iter()
                .zip(q)
                .take_while(|(a, b)| a.name == b.name)
                .count();
            if shared > 0 && (shared < p.len() || shared < q.len()) {
                let link = p[shared - 1].child.as_str();
                if !ends.contains(&link) {
                    ends.push(link);
                }
            }
        }
        if !ends.contains(tip) {
            ends.push(tip);
        }
    }
    ends
}

/// One line of `joints:`: a joint of θ, or a coupled joint for a `<mimic>`
/// (no `actuated`, no `home`: its value follows its master). `off_path`: a
/// master declared only because it is mimicked.
fn write_joint(out: &mut String, j: &Joint, off_path: bool, names: &Names, options: &UrdfOptions) {
    let id = &names.joints[&j.name];
    let kind = if j.kind == JointType::Prismatic {
        "prismatic"
    } else {
        "revolute"
    };
    let limits = j.limits.filter(|_| j.kind != JointType::Continuous);
    let limits_text = limits
        .map(|l| format!(", limits: {}", list(&l)))
        .unwrap_or_default();
    let renamed = if *id != j.name { ", renamed" } else { "" };
    let note = format!("# URDF {} joint `{}`{renamed}", j.kind.name(), j.name);
    let axis = axis(j.axis);
    if let Some(m) = &j.mimic {
        let _ = writeln!(
            out,
            "  {id}: {{ type: {kind}, axis: {axis}{limits_text}, mimic: {{ joint: {}, multiplier: {}, offset: {} }} }}   {note}, mimics `{}`",
            names.joints[&m.joint],
            num(m.multiplier),
            num(m.offset),
            m.joint
        );
        return;
    }
    let home = options
        .home
        .iter()
        .find(|(n, _)| n == &j.name || n == id)
        .map(|(_, v)| *v)
        .or(limits.map(|[lo, hi]| 0.5 * (lo + hi)))
        .unwrap_or(0.0);
    let why = if off_path {
        ": not on the paths to the tips, declared as the master of a <mimic>"
    } else {
        ""
    };
    let _ = writeln!(
        out,
        "  {id}: {{ type: {kind}, actuated: true, axis: {axis}{limits_text}, home: {} }}   {note}{why}",
        num(home),
    );
}

fn write_yaml(
    file: &str,
    robot: &str,
    base: &str,
    paths: &[(&str, Vec<&Joint>)],
    masters: &[&Joint],
    names: &Names,
    options: &UrdfOptions,
) -> String {
    let shown = std::path::Path::new(file)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.to_string());
    let ends = chain_ends(paths);
    let mut used = Vec::new();
    let chain_names: BTreeMap<&str, String> = ends
        .iter()
        .map(|l| (*l, unique(identifier(l), &mut used)))
        .collect();
    let tips: Vec<&str> = paths.iter().map(|(t, _)| *t).collect();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Imported by `mechgen import urdf` from {shown} (robot `{robot}`), base link `{base}`, tips {}.",
        tips.iter().map(|t| format!("`{t}`")).collect::<Vec<_>>().join(", ")
    );
    out.push_str("# Re-import rather than edit; add closures and overrides in a file that imports this one.\n");
    out.push_str("format: 1\n");
    let name = suggest::to_snake_case(robot).unwrap_or_else(|| "imported_robot".to_string());
    let _ = writeln!(out, "name: {name}");
    let _ = writeln!(
        out,
        "description: The URDF robot `{robot}` ({shown}), imported by mechgen"
    );
    out.push_str("space: spatial\njoints:\n");
    let mut declared: Vec<&str> = Vec::new();
    let on_paths = paths
        .iter()
        .flat_map(|(_, p)| p.iter().map(|j| (*j, false)));
    let off_paths = masters.iter().map(|j| (*j, true));
    for (j, off_path) in on_paths.chain(off_paths) {
        if j.kind == JointType::Fixed || declared.contains(&j.name.as_str()) {
            continue;
        }
        declared.push(&j.name);
        write_joint(&mut out, j, off_path, names, options);
    }
    out.push_str("chains:\n");
    for end in &ends {
        let (_, p) = paths
            .iter()
            .find(|(_, p)| p.iter().any(|j| j.child == *end))
            .expect("every chain end is on a path");
        let upto = p.iter().position(|j| j.child == *end).expect("on the path") + 1;
        let from = (0..upto - 1)
            .rev()
            .find(|&k| chain_names.contains_key(p[k].child.as_str()))
            .map(|k| k + 1);
        let start_link = from.map(|k| p[k - 1].child.as_str()).unwrap_or(base);
        let _ = writeln!(
            out,
            "  {}:   # URDF link `{end}`, from `{start_link}`",
            chain_names[end]
        );
        let mut elements = 0;
        if let Some(k) = from {
            let _ = writeln!(
                out,
                "    - include: {}",
                chain_names[p[k - 1].child.as_str()]
            );
            elements += 1;
        }
        for j in &p[from.unwrap_or(0)..upto] {
            let stray = match (&j.mimic, j.kind) {
                (Some(m), JointType::Fixed) => format!(
                    "; its <mimic> of `{}` is ignored: a fixed joint does not move",
                    m.joint
                ),
                _ => String::new(),
            };
            let note = format!(
                "# {} joint `{}`: `{}` -> `{}`{stray}",
                j.kind.name(),
                j.name,
                j.parent,
                j.child
            );
            if j.xyz != [0.0; 3] || j.rpy != [0.0; 3] {
                let _ = writeln!(
                    out,
                    "    - origin: {{ xyz: {}, rpy: {} }}   {note}",
                    list(&j.xyz),
                    list(&j.rpy)
                );
                elements += 1;
            } else if j.kind == JointType::Fixed {
                let _ = writeln!(out, "    {note} (no offset)");
            }
            if j.kind != JointType::Fixed {
                let _ = writeln!(out, "    - joint: {}", names.joints[&j.name]);
                elements += 1;
            }
        }
        if elements == 0 {
            out.push_str("    - translate: [0, 0, 0]   # the tip frame is the base frame\n");
        }
    }
    let _ = writeln!(out, "end_effector: {}", chain_names[tips[0]]);
    out
}
