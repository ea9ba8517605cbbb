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
//! Loops: with `loops` (an Extended-URDF YAML, [`loops`]) or
//! onshape-to-robot's `closing_<x>_1`/`_2` frames in the URDF, each frame of
//! a cut becomes a chain's end (shared prefixes by `include` as for tips),
//! each cut a closure (`3d` → `constrain: position`, `6d` → pose), the
//! `name_mot` joints active and every other joint passive; where the
//! neutral configuration does not close the loops, the mounted one
//! ([`crate::analysis::mount`]) is written as `home`, each line saying the
//! neutral value. Limits with |limit| ≥ [`NO_LIMIT`] and `lower = upper = 0`
//! are imported as none, and a robot name that is not an identifier is made
//! one, each with a note (in the file's header and [`Imported::notes`]).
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

pub(crate) mod loops;
pub(crate) mod mjcf;
pub(crate) mod tree;
pub(crate) mod urdf;

use crate::frontend::diagnostic::{Diagnostic, Diagnostics, Span};
use crate::frontend::suggest;
use loops::{Cut, Loops, Meet};
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::PathBuf;
use urdf::{Joint, JointType};

pub use mjcf::{import_mjcf, MjcfOptions};
/// A limit this large (in magnitude) is no limit: exporters write ±1e16 for "none".
pub const NO_LIMIT: f64 = 1e6;

/// What to import.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UrdfOptions {
    /// The end links, one chain each (at least one).
    pub tips: Vec<String>,
    /// The base link (default: the root of the URDF tree).
    pub base: Option<String>,
    /// `home` of joints by URDF (or imported) name.
    pub home: Vec<(String, f64)>,
    /// An Extended-URDF loops file (`closed_loop`, `type`, `name_mot`), as a
    /// path the importer reads (relative to the current folder).
    pub loops: Option<PathBuf>,
}

/// An imported robot: the mechanism file, and what the import decided that
/// the user should know (also in the file's header comments).
#[derive(Clone, Debug, PartialEq)]
pub struct Imported {
    /// The format-1 mechanism file.
    pub yaml: String,
    /// Notes: renamed robot, limits read as none, mounting's branch and moves.
    pub notes: Vec<String>,
}

/// Imports a URDF text; `file` is the name used in messages and in the
/// header comment (give a relative path or a file name).
pub fn import_urdf(file: &str, text: &str, options: &UrdfOptions) -> Result<String, Diagnostics> {
    import_urdf_with_notes(file, text, options).map(|i| i.yaml)
}

/// [`import_urdf`], with the notes of what the import decided.
pub fn import_urdf_with_notes(
    file: &str,
    text: &str,
    options: &UrdfOptions,
) -> Result<Imported, Diagnostics> {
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
    let (loops, loops_source) = read_loops(file, text, &robot, options)?;
    let mut tips: Vec<&str> = options.tips.iter().map(String::as_str).collect();
    for cut in &loops.cuts {
        for link in &cut.links {
            if !tips.contains(&link.as_str()) {
                tips.push(link);
            }
        }
    }
    let mut paths = Vec::new();
    let mut errors = Vec::new();
    for tip in &tips {
        match tree.path(file, tip) {
            Ok(p) => paths.push((*tip, p)),
            Err(e) => errors.push(e),
        }
    }
    if !errors.is_empty() {
        return Err(fail(errors));
    }
    if paths
        .iter()
        .all(|(_, p)| p.iter().all(|j| j.kind == JointType::Fixed))
    {
        let tip = tips[0];
        return Err(fail(vec![Diagnostic::new(
            file,
            robot.links[tip],
            format!(
                "the path from `{}` to `{tip}` has no movable joint (only fixed joints)",
                tree.base
            ),
        )
        .with_hint(
            "choose a tip below a revolute, continuous or prismatic joint",
        )]));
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
    let mut notes = Vec::new();
    let name = robot_name(&robot.name, &mut notes);
    let mut lines = joint_lines(&paths, &masters, &names, options, &loops, &mut notes);
    let write = |lines: &[JointLine], notes: &[String]| {
        write_yaml(
            file,
            &robot.name,
            &name,
            &tree.base,
            &paths,
            &names,
            lines,
            notes,
            &loops.cuts,
        )
    };
    if !loops.cuts.is_empty() {
        let yaml = write(&lines, &notes);
        mount_home(file, &yaml, &mut lines, &mut notes).map_err(|(cut, message)| {
            cut_error(file, text, &loops.cuts[cut], &loops_source, message)
        })?;
    }
    Ok(Imported {
        yaml: write(&lines, &notes),
        notes,
    })
}

/// The loops of the robot: from the loops file when given (its problems
/// reported in it), else onshape-to-robot's closing frames; with the loops
/// file's name and text, for errors at its cuts.
fn read_loops(
    file: &str,
    text: &str,
    robot: &urdf::Robot,
    options: &UrdfOptions,
) -> Result<(Loops, Option<(String, String)>), Diagnostics> {
    let Some(path) = &options.loops else {
        let cuts = loops::closing_frames(file, robot)
            .map_err(|e| Diagnostics::from_items(file, text, e))?;
        return Ok((
            Loops {
                cuts,
                ..Default::default()
            },
            None,
        ));
    };
    let shown = path.display().to_string();
    let source = std::fs::read_to_string(path).map_err(|e| {
        Diagnostics::from_items(
            file,
            text,
            vec![Diagnostic::new(
                file,
                robot.span,
                format!("cannot read the loops file `{shown}`: {e}"),
            )
            .with_hint("give the Extended-URDF YAML (closed_loop, type, name_mot) of this robot")],
        )
    })?;
    let loops = loops::read_loops(&shown, &source, robot)
        .map_err(|e| Diagnostics::from_items(&shown, &source, e))?;
    Ok((loops, Some((shown, source))))
}

/// The error of a cut that cannot be closed, at the cut.
fn cut_error(
    file: &str,
    text: &str,
    cut: &Cut,
    loops_source: &Option<(String, String)>,
    message: String,
) -> Diagnostics {
    let hint = "check the frame names of the pair and the joint limits; give --home values near a closed configuration";
    match loops_source {
        Some((name, source)) if cut.in_loops_file => Diagnostics::from_items(
            name,
            source,
            vec![Diagnostic::new(name, cut.span, message).with_hint(hint)],
        ),
        _ => Diagnostics::from_items(
            file,
            text,
            vec![Diagnostic::new(file, cut.span, message).with_hint(hint)],
        ),
    }
}

/// Where the written homes do not close the loops, the mounted ones
/// replace them (each line keeping the neutral value); the failure names
/// the cut (its index) that does not close.
fn mount_home(
    file: &str,
    yaml: &str,
    lines: &mut [JointLine],
    notes: &mut Vec<String>,
) -> Result<(), (usize, String)> {
    let internal = |e: String| {
        (
            0,
            format!("the imported loops do not make a valid mechanism: {e}"),
        )
    };
    let m = crate::parse_mechanism(file, yaml).map_err(|d| internal(d.to_string()))?;
    let ev = crate::analysis::Evaluator::new(&m).map_err(|e| internal(e.0))?;
    if ev.residual(&m.home()).amax() <= crate::analysis::ASSEMBLED {
        return Ok(());
    }
    let mounted = crate::analysis::mount(&ev, &m, &m.home()).map_err(|e| {
        let cut = crate::analysis::closure_of_rows(&m)
            .get(e.row)
            .copied()
            .unwrap_or(0);
        (
            cut,
            format!(
                "the loops cannot be closed within the joint limits: the best of {} starts misses in `{}` (max |c| = {:.3e})",
                crate::analysis::mounting::STARTS,
                e.worst_row,
                e.residual
            ),
        )
    })?;
    for line in lines.iter_mut() {
        if let Some(j) = m.joints.iter().position(|j| j.name == line.id) {
            if mounted.q[j] != line.home {
                line.neutral = Some(line.home);
                line.home = mounted.q[j];
            }
        }
    }
    notes.push(mounted.report(&m));
    Ok(())
}

/// A snake-case identifier for the robot's name (`2dof_planar` → `robot_2dof_planar`, with a note).
fn robot_name(robot: &str, notes: &mut Vec<String>) -> String {
    if let Some(n) = suggest::to_snake_case(robot) {
        return n;
    }
    let made = suggest::to_snake_case(&format!("robot_{robot}"))
        .unwrap_or_else(|| "imported_robot".to_string());
    notes.push(format!(
        "the robot name `{robot}` is not an identifier: the mechanism is named `{made}`"
    ));
    made
}

/// One imported joint: its identifier, URDF joint, axis, flags and home.
struct JointLine<'j> {
    id: String,
    joint: &'j Joint,
    /// The URDF axis, or one rotation of a spherical or universal joint that replaces it.
    axis: [f64; 3],
    actuated: bool,
    limits: Option<[f64; 2]>,
    home: f64,
    /// The neutral value, where mounting moved `home` from it.
    neutral: Option<f64>,
    /// Declared only as the master of a `<mimic>`: on no path to a tip.
    off_path: bool,
}

/// The moving joints on the paths, in order of first appearance, with their
/// limits decided (notes for those read as none) and their homes.
fn joint_lines<'j>(
    paths: &[(&str, Vec<&'j Joint>)],
    masters: &[&'j Joint],
    names: &Names,
    options: &UrdfOptions,
    loops: &Loops,
    notes: &mut Vec<String>,
) -> Vec<JointLine<'j>> {
    let mut lines: Vec<JointLine> = Vec::new();
    let (mut huge, mut zero) = (Vec::new(), Vec::new());
    let mut seen: Vec<&str> = Vec::new();
    let on_paths = paths
        .iter()
        .flat_map(|(_, p)| p.iter().map(|&j| (j, false)));
    let off_paths = masters.iter().map(|&j| (j, true));
    {
        for (j, off_path) in on_paths.chain(off_paths) {
            if j.kind == JointType::Fixed || seen.contains(&j.name.as_str()) {
                continue;
            }
            seen.push(&j.name);
            let id = names.joints[&j.name].clone();
            if let Some(replacement) = loops.replaced.get(&j.name) {
                let actuated = loops.active.as_ref().is_none_or(|a| a.contains(&j.name));
                for &rotation in replacement.rotations() {
                    lines.push(JointLine {
                        id: format!("{id}_{}", rotation.to_ascii_lowercase()),
                        joint: j,
                        axis: loops::unit_axis(rotation),
                        actuated,
                        limits: None,
                        home: 0.0,
                        neutral: None,
                        off_path,
                    });
                }
                continue;
            }
            let limits = match j.limits.filter(|_| j.kind != JointType::Continuous) {
                Some([lo, hi]) if lo.abs() >= NO_LIMIT || hi.abs() >= NO_LIMIT => {
                    huge.push(format!("`{}` [{}, {}]", j.name, num(lo), num(hi)));
                    None
                }
                Some([lo, hi]) if lo == 0.0 && hi == 0.0 => {
                    zero.push(format!("`{}`", j.name));
                    None
                }
                l => l,
            };
            let home = options
                .home
                .iter()
                .find(|(n, _)| n == &j.name || *n == id)
                .map(|(_, v)| *v)
                .or(limits.map(|[lo, hi]| 0.5 * (lo + hi)))
                .unwrap_or(0.0);
            let actuated = loops.active.as_ref().is_none_or(|a| a.contains(&j.name));
            lines.push(JointLine {
                id,
                joint: j,
                axis: j.axis,
                actuated,
                limits,
                home,
                neutral: None,
                off_path,
            });
        }
    }
    if !huge.is_empty() {
        notes.push(format!(
            "limits of magnitude {} or more are read as no limits: {}",
            num(NO_LIMIT),
            huge.join(", ")
        ));
    }
    if !zero.is_empty() {
        notes.push(format!(
            "`<limit lower=\"0\" upper=\"0\">` is read as no limits (URDF's defaults, as exporters write for an unset range; a joint that must not move is a `fixed` joint): {}",
            zero.join(", ")
        ));
    }
    if loops.active.is_none() && !loops.cuts.is_empty() {
        notes.push("the URDF's closing frames say nothing of actuation: every joint is written `actuated: true`; make the passive ones `actuated: false` with `overrides:` in a file that imports this one".to_string());
    }
    lines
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

/// The shorter of the shortest round-trip decimal and exponent forms
/// (`6.187604470370445e-78`, not 80 digits), without `-0`: at most 24
/// characters, and it reads back to the same `f64`.
fn num(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    let (plain, exponent) = (format!("{x}"), format!("{x:e}"));
    if exponent.len() < plain.len() {
        exponent
    } else {
        plain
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

#[allow(clippy::too_many_arguments)]
fn write_yaml(
    file: &str,
    robot: &str,
    name: &str,
    base: &str,
    paths: &[(&str, Vec<&Joint>)],
    names: &Names,
    lines: &[JointLine],
    notes: &[String],
    cuts: &[Cut],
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
    let mut ids: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for l in lines {
        ids.entry(l.joint.name.as_str()).or_default().push(&l.id);
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Imported by `mechgen import urdf` from {shown} (robot `{robot}`), base link `{base}`, tips {}.",
        tips.iter().map(|t| format!("`{t}`")).collect::<Vec<_>>().join(", ")
    );
    out.push_str("# Re-import rather than edit; add closures and overrides in a file that imports this one.\n");
    for note in notes {
        let _ = writeln!(out, "# Note: {note}");
    }
    out.push_str("format: 1\n");
    let _ = writeln!(out, "name: {name}");
    let _ = writeln!(
        out,
        "description: The URDF robot `{robot}` ({shown}), imported by mechgen"
    );
    out.push_str("space: spatial\njoints:\n");
    for l in lines {
        let j = l.joint;
        let kind = if j.kind == JointType::Prismatic {
            "prismatic"
        } else {
            "revolute"
        };
        let limits_text = l
            .limits
            .map(|l| format!(", limits: {}", list(&l)))
            .unwrap_or_default();
        let renamed = if l.id != j.name { ", renamed" } else { "" };
        let neutral = l
            .neutral
            .map(|v| format!("; home mounted (neutral: {})", num(v)))
            .unwrap_or_default();
        if let Some(m) = &j.mimic {
            let _ = writeln!(
                out,
                "  {}: {{ type: {kind}, axis: {}{limits_text}, mimic: {{ joint: {}, multiplier: {}, offset: {} }} }}   # URDF {} joint `{}`{renamed}, mimics `{}`",
                l.id,
                axis(l.axis),
                names.joints[&m.joint],
                num(m.multiplier),
                num(m.offset),
                j.kind.name(),
                j.name,
                m.joint
            );
            continue;
        }
        let why = if l.off_path {
            ": not on the paths to the tips, declared as the master of a <mimic>"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "  {}: {{ type: {kind}, actuated: {}, axis: {}{limits_text}, home: {} }}   # URDF {} joint `{}`{renamed}{why}{neutral}",
            l.id,
            l.actuated,
            axis(l.axis),
            num(l.home),
            j.kind.name(),
            j.name
        );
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
            // a joint made FIXED by the loops file has no lines: held at 0, only its origin
            for id in ids.get(j.name.as_str()).into_iter().flatten() {
                let _ = writeln!(out, "    - joint: {id}");
                elements += 1;
            }
        }
        if elements == 0 {
            out.push_str("    - translate: [0, 0, 0]   # the tip frame is the base frame\n");
        }
    }
    if !cuts.is_empty() {
        out.push_str("closures:\n");
        for cut in cuts {
            let [a, b] = &cut.links;
            let (constrain, kind) = match cut.meet {
                Meet::Point => ("position", "3d"),
                Meet::Pose => ("pose", "6d"),
            };
            let _ = writeln!(
                out,
                "  - chains: [{}, {}]   # frames `{}` and `{}` ({kind})\n    constrain: {constrain}",
                chain_names[a.as_str()],
                chain_names[b.as_str()],
                cut.frames[0],
                cut.frames[1]
            );
        }
    }
    let _ = writeln!(out, "end_effector: {}", chain_names[tips[0]]);
    out
}
