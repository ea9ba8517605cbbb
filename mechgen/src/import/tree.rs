//! The kinematic tree of a URDF robot: the parent joint of every link, the
//! root, the path of joints from the base to each tip, and the links where the
//! paths to several tips part (the ends of their shared prefixes, also used
//! by the MJCF importer: [`chain_ends`]).

use super::urdf::{Joint, JointType, Robot};
use crate::frontend::diagnostic::{Diagnostic, Span};
use crate::frontend::suggest;
use std::collections::BTreeMap;

pub struct Tree<'r> {
    pub robot: &'r Robot,
    /// Child link → index of its joint in `robot.joints`.
    parent: BTreeMap<&'r str, usize>,
    pub base: String,
}

fn error(file: &str, span: Span, message: String, hint: &str) -> Diagnostic {
    Diagnostic::new(file, span, message).with_hint(hint)
}

impl<'r> Tree<'r> {
    /// Checks that the joints form a tree (one parent per link, no cycle) and picks the base.
    pub fn new(
        file: &str,
        robot: &'r Robot,
        base: Option<&str>,
    ) -> Result<Tree<'r>, Vec<Diagnostic>> {
        let mut errors = Vec::new();
        let mut parent: BTreeMap<&str, usize> = BTreeMap::new();
        for (i, j) in robot.joints.iter().enumerate() {
            if let Some(&first) = parent.get(j.child.as_str()) {
                let other = &robot.joints[first];
                errors.push(error(
                    file,
                    j.span,
                    format!(
                        "link `{}` is the child of two joints, `{}` (line {}) and `{}`",
                        j.child, other.name, other.span.line, j.name
                    ),
                    "a URDF is a tree: each link has one parent joint; write loops as mechgen closures",
                ));
            } else {
                parent.insert(j.child.as_str(), i);
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        let mut tree = Tree {
            robot,
            parent,
            base: String::new(),
        };
        if let Some(cycle) = tree.find_cycle() {
            let first = cycle
                .iter()
                .map(|&i| &robot.joints[i])
                .min_by_key(|j| j.span)
                .expect("a cycle has joints");
            let names: Vec<&str> = cycle
                .iter()
                .map(|&i| robot.joints[i].name.as_str())
                .collect();
            return Err(vec![error(
                file,
                first.span,
                format!(
                    "the joints {} form a cycle",
                    names
                        .iter()
                        .map(|n| format!("`{n}`"))
                        .collect::<Vec<_>>()
                        .join(" -> ")
                ),
                "a URDF is a tree from one root link; write loops as mechgen closures",
            )]);
        }
        let roots: Vec<&str> = robot
            .links
            .keys()
            .map(String::as_str)
            .filter(|l| !tree.parent.contains_key(l))
            .collect();
        tree.base = match base {
            Some(b) => {
                if !robot.links.contains_key(b) {
                    return Err(vec![missing_link(file, robot, b, "--base")]);
                }
                b.to_string()
            }
            None => match roots.as_slice() {
                [one] => one.to_string(),
                _ => {
                    return Err(vec![error(
                        file,
                        robot.span,
                        format!(
                            "the robot has {} root links ({})",
                            roots.len(),
                            roots.join(", ")
                        ),
                        "choose the base with --base LINK",
                    )])
                }
            },
        };
        Ok(tree)
    }

    /// The joints of one cycle of parent links, if there is one.
    fn find_cycle(&self) -> Option<Vec<usize>> {
        for start in self.robot.links.keys() {
            let mut seen: Vec<&str> = vec![start];
            let mut link = start.as_str();
            let mut joints = Vec::new();
            while let Some(&j) = self.parent.get(link) {
                joints.push(j);
                link = self.robot.joints[j].parent.as_str();
                if let Some(at) = seen.iter().position(|s| *s == link) {
                    let mut cycle: Vec<usize> = joints[at..].to_vec();
                    cycle.reverse();
                    return Some(cycle);
                }
                seen.push(link);
            }
        }
        None
    }

    /// The joints from the base down to `tip`, checked for importable types.
    pub fn path(&self, file: &str, tip: &str) -> Result<Vec<&'r Joint>, Diagnostic> {
        let robot = self.robot;
        if !robot.links.contains_key(tip) {
            return Err(missing_link(file, robot, tip, "--tip"));
        }
        let mut path = Vec::new();
        let mut link = tip;
        while link != self.base {
            let Some(&j) = self.parent.get(link) else {
                return Err(error(
                    file,
                    robot.links[tip],
                    format!("link `{tip}` is not below the base link `{}`", self.base),
                    "choose a tip in the base's subtree, or another --base",
                ));
            };
            path.push(&robot.joints[j]);
            link = robot.joints[j].parent.as_str();
        }
        if path.is_empty() {
            return Err(error(
                file,
                robot.links[tip],
                format!("the tip `{tip}` is the base link"),
                "choose a tip below the base",
            ));
        }
        path.reverse();
        for j in &path {
            if !matches!(j.kind, JointType::Floating | JointType::Planar) {
                continue;
            }
            return Err(error(
                file,
                j.span,
                format!(
                    "joint `{}` on the path to `{tip}` is a {} joint, which mechgen does not import",
                    j.name,
                    j.kind.name()
                ),
                "choose a tip whose path has only revolute, continuous, prismatic and fixed joints",
            ));
        }
        Ok(path)
    }
}

fn missing_link(file: &str, robot: &Robot, link: &str, option: &str) -> Diagnostic {
    let hint = suggest::did_you_mean(link, robot.links.keys().map(String::as_str))
        .unwrap_or_else(|| format!("{option} takes the name of a <link> of the robot"));
    error(
        file,
        robot.span,
        format!(
            "{option} `{link}`: the robot `{}` has no link of that name",
            robot.name
        ),
        &hint,
    )
}

/// The ends of the chains of a tree: the places where the paths to two tips
/// part, and the tips. Each path is the list of the links (URDF) or bodies
/// (MJCF) it reaches, from the base, and ends at its tip; where two paths
/// share a prefix, its last link ends a chain that the others include.
pub fn chain_ends<'a>(paths: &[(&'a str, Vec<&'a str>)]) -> Vec<&'a str> {
    let mut ends: Vec<&str> = Vec::new();
    for (i, (tip, p)) in paths.iter().enumerate() {
        for (_, q) in &paths[..i] {
            let shared = p.iter().zip(q).take_while(|(a, b)| a == b).count();
            if shared > 0 && (shared < p.len() || shared < q.len()) {
                let link = p[shared - 1];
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
