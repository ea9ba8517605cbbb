//! The loops of a URDF robot cut open, in the two conventions of the field:
//!
//! - **Extended URDF** (Gepetto's `example-parallel-robots`): a YAML file
//!   beside the URDF with `closed_loop` (pairs of frame names), `type`
//!   (`3d`: the frames' origins meet, a point closure; `6d`: the whole poses
//!   meet), `name_mot` (the active joints; every other joint is passive).
//!   As in its loader (`completeRobotLoader`), a frame is a Pinocchio frame:
//!   a link name or a joint name, and a joint's frame is its child link's
//!   frame (the placement after the joint's motion), so `closedloop1_A`, a
//!   revolute joint of the 5-bar, is the frame of the link it carries.
//!   `joint_name`/`joint_type` replace URDF joints as the loader does:
//!   `SPHERICAL` → three revolutes about x, y, z of the joint's frame
//!   (`NAME_x`, `NAME_y`, `NAME_z`, mechgen's spherical joint), `UJOINT_ab`
//!   (a, b among X, Y, Z) → two revolutes about a then b (`NAME_a`,
//!   `NAME_b`, Pinocchio's names), `FIXED` → the joint held at 0 (only its
//!   origin stays).
//! - **onshape-to-robot**: frames (links, or the fixed joints that carry
//!   them) named `closing_<x>_1` and `closing_<x>_2` are a point closure
//!   each, found in the URDF itself.
//!
//! The YAML is read with mechgen's own reader, so every problem is
//! `file:line:column` in it, with a suggestion for a misspelt name.

use super::urdf::{JointType, Robot};
use crate::frontend::diagnostic::{Diagnostic, Span};
use crate::frontend::suggest;
use crate::frontend::yaml::{parse_yaml, Node};
use std::collections::BTreeMap;

/// What a closure constrains.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Meet {
    /// The frames' origins coincide (`3d`, onshape-to-robot's closing frames).
    Point,
    /// The frames coincide (`6d`).
    Pose,
}

/// One loop: two frames that meet.
#[derive(Clone, Debug, PartialEq)]
pub struct Cut {
    /// The frame names as written.
    pub frames: [String; 2],
    /// The links whose frames they are.
    pub links: [String; 2],
    /// Point or pose.
    pub meet: Meet,
    /// Where the pair is written (in the loops file, or the URDF's first frame).
    pub span: Span,
    /// Whether `span` is in the loops file (else in the URDF).
    pub in_loops_file: bool,
}

/// A URDF joint replaced by the loops file's `joint_type`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Replacement {
    /// Revolutes about these axes of the joint's frame, in order (`X`, `Y`, `Z`).
    Rotations(Vec<char>),
    /// Held at 0.
    Fixed,
}

impl Replacement {
    /// The rotations that replace the joint (none for `FIXED`).
    pub fn rotations(&self) -> &[char] {
        match self {
            Replacement::Rotations(r) => r,
            Replacement::Fixed => &[],
        }
    }
}

/// The unit axis named `X`, `Y` or `Z`.
pub fn unit_axis(name: char) -> [f64; 3] {
    match name {
        'X' => [1.0, 0.0, 0.0],
        'Y' => [0.0, 1.0, 0.0],
        _ => [0.0, 0.0, 1.0],
    }
}

/// The loops and, from a loops file, the active and the replaced joints.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Loops {
    /// The cuts, in order.
    pub cuts: Vec<Cut>,
    /// `name_mot`: the URDF names of the active joints (`None`: not given).
    pub active: Option<Vec<String>>,
    /// `joint_name`/`joint_type`: URDF joint name → its replacement.
    pub replaced: BTreeMap<String, Replacement>,
}

fn error(file: &str, span: Span, message: String, hint: impl Into<String>) -> Diagnostic {
    Diagnostic::new(file, span, message).with_hint(hint)
}

/// Frame name → link: the links themselves, and every joint's child link.
fn frames(robot: &Robot) -> BTreeMap<&str, &str> {
    let mut f: BTreeMap<&str, &str> = robot
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j.child.as_str()))
        .collect();
    for l in robot.links.keys() {
        f.insert(l, l);
    }
    f
}

/// The Extended-URDF loops file `text` (named `file` in messages) over `robot`.
pub fn read_loops(file: &str, text: &str, robot: &Robot) -> Result<Loops, Vec<Diagnostic>> {
    let root = parse_yaml(text).map_err(|errors| {
        errors
            .into_iter()
            .map(|e| {
                let d = Diagnostic::new(file, e.span, e.message);
                match e.hint {
                    Some(h) => d.with_hint(h),
                    None => d,
                }
            })
            .collect::<Vec<_>>()
    })?;
    let Some(entries) = root.as_map() else {
        return Err(vec![error(
            file,
            root.span,
            format!("a loops file is a mapping, got {}", root.describe()),
            "write `closed_loop: [[A, B]]`, `type: [6d]`, `name_mot: [JOINT, ...]`",
        )]);
    };
    let mut errors = Vec::new();
    let known = [
        "closed_loop",
        "type",
        "name_mot",
        "joint_name",
        "joint_type",
    ];
    let field = |name: &str| entries.iter().find(|(k, _)| k.text() == Some(name));
    for (k, _) in entries {
        let key = k.text().unwrap_or_default();
        if !known.contains(&key) {
            let hint = suggest::did_you_mean(key, known.iter().copied())
                .unwrap_or_else(|| format!("the fields are {}", suggest::one_of(&known)));
            errors.push(error(file, k.span, format!("unknown field `{key}`"), hint));
        }
    }
    let replaced = replacements(file, robot, &field, &mut errors);
    let names = frames(robot);
    let mut cuts = Vec::new();
    let pairs = field("closed_loop")
        .map(|(_, v)| items(v))
        .unwrap_or_default();
    let types = field("type").map(|(_, v)| items(v)).unwrap_or_default();
    if let Some((k, _)) = field("closed_loop") {
        if pairs.len() != types.len() {
            let span = field("type").map(|(k, _)| k.span).unwrap_or(k.span);
            errors.push(error(
                file,
                span,
                format!(
                    "{} pairs in `closed_loop` but {} entries in `type`",
                    pairs.len(),
                    types.len()
                ),
                "give one type (`3d` or `6d`) per pair, in the same order",
            ));
        }
    } else {
        errors.push(error(
            file,
            root.span,
            "the loops file has no `closed_loop`".to_string(),
            "write `closed_loop: [[FRAME_A, FRAME_B], ...]`",
        ));
    }
    for (pair, kind) in pairs.iter().zip(&types) {
        let meet = match kind.text().map(str::to_ascii_lowercase).as_deref() {
            Some("3d") => Meet::Point,
            Some("6d") => Meet::Pose,
            _ => {
                errors.push(error(
                    file,
                    kind.span,
                    format!("closure type `{}`", kind.text().unwrap_or("?")),
                    "a closure is `3d` (the frames' origins meet) or `6d` (the frames meet)",
                ));
                continue;
            }
        };
        let two = items(pair);
        let [a, b] = two.as_slice() else {
            errors.push(error(
                file,
                pair.span,
                format!("a loop is a pair of frames, got {} names", two.len()),
                "write `[FRAME_A, FRAME_B]`",
            ));
            continue;
        };
        let mut resolve = |n: &Node| {
            let name = n.text().unwrap_or_default();
            match names.get(name) {
                Some(link) => Some((name.to_string(), link.to_string())),
                None => {
                    let hint = suggest::did_you_mean(name, names.keys().copied())
                        .unwrap_or_else(|| "a frame is a link or a joint of the URDF".to_string());
                    errors.push(error(
                        file,
                        n.span,
                        format!("the robot has no frame (link or joint) `{name}`"),
                        hint,
                    ));
                    None
                }
            }
        };
        if let (Some(fa), Some(fb)) = (resolve(a), resolve(b)) {
            cuts.push(Cut {
                frames: [fa.0, fb.0],
                links: [fa.1, fb.1],
                meet,
                span: pair.span,
                in_loops_file: true,
            });
        }
    }
    let active = field("name_mot").map(|(_, v)| {
        items(v)
            .into_iter()
            .map(|n| {
                let name = n.text().unwrap_or_default();
                let movable = robot
                    .joints
                    .iter()
                    .any(|j| j.name == name && j.kind != JointType::Fixed);
                if !movable {
                    let joints = robot
                        .joints
                        .iter()
                        .filter(|j| j.kind != JointType::Fixed)
                        .map(|j| j.name.as_str());
                    let hint = suggest::did_you_mean(name, joints).unwrap_or_else(|| {
                        "`name_mot` lists moving joints of the URDF".to_string()
                    });
                    errors.push(error(
                        file,
                        n.span,
                        format!("`name_mot`: the robot has no moving joint `{name}`"),
                        hint,
                    ));
                }
                name.to_string()
            })
            .collect()
    });
    if errors.is_empty() {
        Ok(Loops {
            cuts,
            active,
            replaced,
        })
    } else {
        Err(errors)
    }
}

/// `joint_name` and `joint_type`: which revolute joints become spherical,
/// universal or fixed.
fn replacements<'n>(
    file: &str,
    robot: &Robot,
    field: &dyn Fn(&str) -> Option<&'n (Node, Node)>,
    errors: &mut Vec<Diagnostic>,
) -> BTreeMap<String, Replacement> {
    let mut replaced = BTreeMap::new();
    let names = field("joint_name")
        .map(|(_, v)| items(v))
        .unwrap_or_default();
    let types = field("joint_type")
        .map(|(_, v)| items(v))
        .unwrap_or_default();
    if names.len() != types.len() {
        let span = field("joint_type")
            .or_else(|| field("joint_name"))
            .map(|(k, _)| k.span)
            .unwrap_or_default();
        errors.push(error(
            file,
            span,
            format!(
                "{} names in `joint_name` but {} entries in `joint_type`",
                names.len(),
                types.len()
            ),
            "give one type (SPHERICAL, UJOINT_XY, …, FIXED) per joint, in the same order",
        ));
    }
    for (n, t) in names.iter().zip(&types) {
        let name = n.text().unwrap_or_default();
        let revolute = robot.joints.iter().any(|j| {
            j.name == name && matches!(j.kind, JointType::Revolute | JointType::Continuous)
        });
        if !revolute {
            let joints = robot
                .joints
                .iter()
                .filter(|j| matches!(j.kind, JointType::Revolute | JointType::Continuous))
                .map(|j| j.name.as_str());
            let hint = suggest::did_you_mean(name, joints)
                .unwrap_or_else(|| "`joint_name` lists revolute joints of the URDF".to_string());
            errors.push(error(
                file,
                n.span,
                format!("`joint_name`: the robot has no revolute joint `{name}`"),
                hint,
            ));
            continue;
        }
        let kind = t.text().unwrap_or_default();
        let replacement = match kind {
            "SPHERICAL" => Replacement::Rotations(vec!['X', 'Y', 'Z']),
            "FIXED" => Replacement::Fixed,
            _ => match kind
                .strip_prefix("UJOINT_")
                .map(|a| a.chars().collect::<Vec<_>>())
            {
                Some(axes)
                    if axes.len() == 2
                        && axes[0] != axes[1]
                        && axes.iter().all(|a| "XYZ".contains(*a)) =>
                {
                    Replacement::Rotations(axes)
                }
                _ => {
                    errors.push(error(
                        file,
                        t.span,
                        format!("joint type `{kind}`"),
                        "the joint types are SPHERICAL, UJOINT_ab (a, b two of X, Y, Z) and FIXED",
                    ));
                    continue;
                }
            },
        };
        replaced.insert(name.to_string(), replacement);
    }
    replaced
}

/// The items of a sequence (a scalar is one item).
fn items(node: &Node) -> Vec<&Node> {
    match node.as_seq() {
        Some(s) => s.iter().collect(),
        None => vec![node],
    }
}

/// onshape-to-robot's closing frames: `closing_<x>_1` with `closing_<x>_2`
/// (links or joints), a point closure each, in the order of `<x>`.
pub fn closing_frames(file: &str, robot: &Robot) -> Result<Vec<Cut>, Vec<Diagnostic>> {
    let names = frames(robot);
    let span_of = |name: &str| {
        robot
            .links
            .get(name)
            .copied()
            .or_else(|| robot.joints.iter().find(|j| j.name == name).map(|j| j.span))
            .unwrap_or(robot.span)
    };
    let mut pairs: BTreeMap<&str, [Option<&str>; 2]> = BTreeMap::new();
    for name in names.keys() {
        let Some(rest) = name.strip_prefix("closing_") else {
            continue;
        };
        if let Some(x) = rest.strip_suffix("_1") {
            pairs.entry(x).or_default()[0] = Some(name);
        } else if let Some(x) = rest.strip_suffix("_2") {
            pairs.entry(x).or_default()[1] = Some(name);
        }
    }
    let mut cuts = Vec::new();
    let mut errors = Vec::new();
    for (x, pair) in pairs {
        match pair {
            [Some(a), Some(b)] => cuts.push(Cut {
                frames: [a.to_string(), b.to_string()],
                links: [names[a].to_string(), names[b].to_string()],
                meet: Meet::Point,
                span: span_of(a),
                in_loops_file: false,
            }),
            [Some(one), None] | [None, Some(one)] => errors.push(error(
                file,
                span_of(one),
                format!(
                    "the closing frame `{one}` has no partner `closing_{x}_{}`",
                    if pair[0].is_some() { 2 } else { 1 }
                ),
                "onshape-to-robot closes a loop between `closing_<name>_1` and `closing_<name>_2`",
            )),
            [None, None] => {}
        }
    }
    if errors.is_empty() {
        Ok(cuts)
    } else {
        Err(errors)
    }
}
