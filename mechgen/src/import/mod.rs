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
//! Refused, naming the joint and its line: `floating` and `planar` joints and
//! `mimic` joints on the path to a tip (a mimic joint is a coupling
//! `multiplier · other + offset` that format 1 does not express; write the
//! coupled joint by hand or choose another tip). The output depends only on
//! the URDF text and the options, so importing twice gives the same bytes.

pub(crate) mod mjcf;
pub(crate) mod tree;
pub(crate) mod urdf;

use crate::frontend::diagnostic::{Diagnostic, Diagnostics, Span};
use crate::frontend::suggest;
use std::collections::BTreeMap;
use std::fmt::Write;
use urdf::{Joint, JointType};

pub use mjcf::{import_mjcf, MjcfOptions};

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
    let names = Names::new(&paths);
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
        &names,
        options,
    ))
}

/// The identifiers of the imported joints and chains.
struct Names {
    /// URDF joint name → identifier, for moving joints.
    joints: BTreeMap<String, String>,
}

impl Names {
    fn new(paths: &[(&str, Vec<&Joint>)]) -> Names {
        let mut joints = BTreeMap::new();
        let mut used = Vec::new();
        for (_, p) in paths {
            for j in p.iter().filter(|j| j.kind != JointType::Fixed) {
                if !joints.contains_key(&j.name) {
                    joints.insert(j.name.clone(), unique(identifier(&j.name), &mut used));
                }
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

/// The XML document of a URDF or MJCF file (`format`) whose root element is
/// `<root …>` (`example` shows it), or the position where the XML reader
/// stopped, or the root element.
fn xml_document<'t>(
    file: &str,
    text: &'t str,
    format: &str,
    root: &str,
    example: &str,
) -> Result<roxmltree::Document<'t>, Vec<Diagnostic>> {
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let pos = e.pos();
        let span = Span::new(pos.row as usize, pos.col as usize, 1);
        vec![
            Diagnostic::new(file, span, format!("malformed XML: {e}")).with_hint(format!(
                "{format} files are XML: check the tags around this position"
            )),
        ]
    })?;
    let found = doc.root_element();
    if found.tag_name().name() != root {
        let span = element_span(&doc, found);
        let message = format!(
            "the root element is <{}>, not <{root}>",
            found.tag_name().name()
        );
        return Err(vec![Diagnostic::new(file, span, message)
            .with_hint(format!("a {format} file is one {example} element"))]);
    }
    Ok(doc)
}

/// The position of an element's tag (`<name`).
fn element_span(doc: &roxmltree::Document, node: roxmltree::Node) -> Span {
    let pos = doc.text_pos_at(node.range().start);
    let len = node.tag_name().name().chars().count() + 1;
    Span::new(pos.row as usize, pos.col as usize, len)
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

/// Shortest round-trip decimal, without `-0`; in exponent form below 1e-4
/// and from 1e15 on (`1.5e-7`, not `0.00000015`), so at most 24 characters.
fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if x.abs() < 1e-4 || x.abs() >= 1e15 {
        format!("{x:e}")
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

fn write_yaml(
    file: &str,
    robot: &str,
    base: &str,
    paths: &[(&str, Vec<&Joint>)],
    names: &Names,
    options: &UrdfOptions,
) -> String {
    let shown = std::path::Path::new(file)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.to_string());
    let keys: Vec<(&str, Vec<&str>)> = paths
        .iter()
        .map(|(tip, p)| (*tip, p.iter().map(|j| j.child.as_str()).collect()))
        .collect();
    let ends = tree::chain_ends(&keys);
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
    for (_, p) in paths {
        for j in p.iter().filter(|j| j.kind != JointType::Fixed) {
            if declared.contains(&j.name.as_str()) {
                continue;
            }
            declared.push(&j.name);
            let id = &names.joints[&j.name];
            let kind = if j.kind == JointType::Prismatic {
                "prismatic"
            } else {
                "revolute"
            };
            let limits = j.limits.filter(|_| j.kind != JointType::Continuous);
            let home = options
                .home
                .iter()
                .find(|(n, _)| n == &j.name || n == id)
                .map(|(_, v)| *v)
                .or(limits.map(|[lo, hi]| 0.5 * (lo + hi)))
                .unwrap_or(0.0);
            let limits_text = limits
                .map(|l| format!(", limits: {}", list(&l)))
                .unwrap_or_default();
            let renamed = if *id != j.name { ", renamed" } else { "" };
            let _ = writeln!(
                out,
                "  {id}: {{ type: {kind}, actuated: true, axis: {}{limits_text}, home: {} }}   # URDF {} joint `{}`{renamed}",
                axis(j.axis),
                num(home),
                j.kind.name(),
                j.name
            );
        }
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
            let note = format!(
                "# {} joint `{}`: `{}` -> `{}`",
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
