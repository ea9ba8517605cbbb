//! URDF read into links and joints, each with its position in the file.
//!
//! mechgen reads the XML itself over `roxmltree` (maintained, no unsafe, and it
//! keeps the text position of every element) rather than through `urdf-rs`,
//! whose serde deserialisation loses line numbers: every problem here names the
//! element and its line. Only the kinematic part of URDF is read (`link`
//! names; `joint` type, parent, child, origin, axis, limit, mimic); visuals,
//! collisions, inertias and everything else are skipped.

use crate::frontend::diagnostic::{Diagnostic, Span};
use crate::frontend::suggest;
use std::collections::BTreeMap;

/// The kinds of URDF joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

impl JointType {
    fn parse(s: &str) -> Option<JointType> {
        Some(match s {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => JointType::Floating,
            "planar" => JointType::Planar,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Fixed => "fixed",
            JointType::Floating => "floating",
            JointType::Planar => "planar",
        }
    }
}

/// `<mimic joint=".." multiplier=".." offset=".."/>`: this joint's value is
/// `multiplier · joint + offset` (defaults 1 and 0, URDF).
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    pub joint: String,
    pub multiplier: f64,
    pub offset: f64,
    /// The `<mimic>` element.
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointType,
    pub parent: String,
    pub child: String,
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
    /// Default `1 0 0` (URDF).
    pub axis: [f64; 3],
    /// `<limit lower upper>` as written, when either is given (a missing one
    /// is 0, URDF's default); what is imported is decided in `mod.rs`.
    pub limits: Option<[f64; 2]>,
    pub mimic: Option<Mimic>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: String,
    pub span: Span,
    /// Link name → its `<link>` element's position.
    pub links: BTreeMap<String, Span>,
    /// In file order.
    pub joints: Vec<Joint>,
}

struct Reader<'a> {
    file: &'a str,
    doc: &'a roxmltree::Document<'a>,
    errors: Vec<Diagnostic>,
}

impl Reader<'_> {
    fn span(&self, node: roxmltree::Node) -> Span {
        super::element_span(self.doc, node)
    }

    fn err(&mut self, span: Span, message: String, hint: &str) {
        self.errors
            .push(Diagnostic::new(self.file, span, message).with_hint(hint));
    }

    /// A required attribute, or an error naming the element.
    fn attr(&mut self, node: roxmltree::Node, what: &str, attr: &str) -> Option<String> {
        match node.attribute(attr) {
            Some(v) => Some(v.to_string()),
            None => {
                let span = self.span(node);
                self.err(
                    span,
                    format!("{what} has no `{attr}` attribute"),
                    &format!("write `<{} {attr}=\"...\">`", node.tag_name().name()),
                );
                None
            }
        }
    }

    /// `n` numbers separated by spaces, in the attribute `attr` of `node` (default when absent).
    fn numbers<const N: usize>(
        &mut self,
        node: roxmltree::Node,
        attr: &str,
        default: [f64; N],
        what: &str,
    ) -> [f64; N] {
        let Some(text) = node.attribute(attr) else {
            return default;
        };
        let parsed: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse).collect();
        match parsed {
            Ok(v) if v.len() == N && v.iter().all(|x: &f64| x.is_finite()) => {
                let mut out = default;
                out.copy_from_slice(&v);
                out
            }
            _ => {
                let span = self.span(node);
                self.err(
                    span,
                    format!("{what}: `{attr}=\"{text}\"` is not {N} finite numbers"),
                    &format!("write {N} numbers separated by spaces"),
                );
                default
            }
        }
    }

    fn number(&mut self, node: roxmltree::Node, attr: &str, what: &str) -> Option<f64> {
        node.attribute(attr)?;
        Some(self.numbers::<1>(node, attr, [0.0], what)[0])
    }

    fn joint(&mut self, node: roxmltree::Node) -> Option<Joint> {
        let name = self.attr(node, "a <joint>", "name")?;
        let what = format!("joint `{name}`");
        let type_text = self.attr(node, &what, "type")?;
        let span = self.span(node);
        let Some(kind) = JointType::parse(&type_text) else {
            let names = [
                "revolute",
                "continuous",
                "prismatic",
                "fixed",
                "floating",
                "planar",
            ];
            let hint = suggest::did_you_mean(&type_text, names.iter().copied())
                .unwrap_or_else(|| format!("URDF joint types are {}", suggest::one_of(&names)));
            self.err(
                span,
                format!("joint `{name}` has an unknown type `{type_text}`"),
                &hint,
            );
            return None;
        };
        let mut parent = None;
        let mut child = None;
        let mut xyz = [0.0; 3];
        let mut rpy = [0.0; 3];
        let mut axis = [1.0, 0.0, 0.0];
        let mut limits = None;
        let mut mimic = None;
        for c in node.children().filter(|c| c.is_element()) {
            match c.tag_name().name() {
                "parent" => parent = self.attr(c, &format!("the <parent> of {what}"), "link"),
                "child" => child = self.attr(c, &format!("the <child> of {what}"), "link"),
                "origin" => {
                    xyz = self.numbers(c, "xyz", [0.0; 3], &format!("the origin of {what}"));
                    rpy = self.numbers(c, "rpy", [0.0; 3], &format!("the origin of {what}"));
                }
                "axis" => axis = self.numbers(c, "xyz", axis, &format!("the axis of {what}")),
                "limit" => {
                    let lo = self.number(c, "lower", &format!("the limit of {what}"));
                    let hi = self.number(c, "upper", &format!("the limit of {what}"));
                    if lo.is_some() || hi.is_some() {
                        limits = Some([lo.unwrap_or(0.0), hi.unwrap_or(0.0)]);
                    }
                }
                "mimic" => {
                    let of = format!("the <mimic> of {what}");
                    mimic = self.attr(c, &of, "joint").map(|joint| Mimic {
                        joint,
                        multiplier: self.number(c, "multiplier", &of).unwrap_or(1.0),
                        offset: self.number(c, "offset", &of).unwrap_or(0.0),
                        span: self.span(c),
                    })
                }
                _ => {}
            }
        }
        let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
        if matches!(
            kind,
            JointType::Revolute | JointType::Continuous | JointType::Prismatic
        ) && norm < 1e-12
        {
            self.err(
                span,
                format!("joint `{name}` has a zero axis"),
                "write `<axis xyz=\"0 0 1\"/>`",
            );
        }
        let mut missing = |what_el: &str| {
            self.err(
                span,
                format!("joint `{name}` has no <{what_el}>"),
                &format!("write `<{what_el} link=\"...\"/>` inside the joint"),
            );
        };
        let parent = parent.or_else(|| {
            missing("parent");
            None
        });
        let child = child.or_else(|| {
            missing("child");
            None
        });
        Some(Joint {
            name,
            kind,
            parent: parent?,
            child: child?,
            xyz,
            rpy,
            axis,
            limits,
            mimic,
            span,
        })
    }
}

/// Reads the URDF text; `file` is the name used in messages.
pub fn read_robot(file: &str, text: &str) -> Result<Robot, Vec<Diagnostic>> {
    let doc = super::xml_document(file, text, "URDF", "robot", "<robot name=\"...\">")?;
    let mut r = Reader {
        file,
        doc: &doc,
        errors: Vec::new(),
    };
    let root = doc.root_element();
    let root_span = r.span(root);
    let name = r.attr(root, "the <robot>", "name").unwrap_or_default();
    let mut links = BTreeMap::new();
    let mut joints: Vec<Joint> = Vec::new();
    for c in root.children().filter(|c| c.is_element()) {
        match c.tag_name().name() {
            "link" => {
                let span = r.span(c);
                if let Some(n) = r.attr(c, "a <link>", "name") {
                    if links.insert(n.clone(), span).is_some() {
                        r.err(
                            span,
                            format!("link `{n}` is defined twice"),
                            "link names are unique",
                        );
                    }
                }
            }
            "joint" => {
                if let Some(j) = r.joint(c) {
                    if joints.iter().any(|o| o.name == j.name) {
                        r.err(
                            j.span,
                            format!("joint `{}` is defined twice", j.name),
                            "joint names are unique",
                        );
                    }
                    joints.push(j);
                }
            }
            _ => {}
        }
    }
    for j in &joints {
        for (role, link) in [("parent", &j.parent), ("child", &j.child)] {
            if !links.contains_key(link) {
                let hint = suggest::did_you_mean(link, links.keys().map(String::as_str))
                    .unwrap_or_else(|| format!("add `<link name=\"{link}\"/>`"));
                r.err(
                    j.span,
                    format!(
                        "joint `{}` names a missing link `{link}` as its {role}",
                        j.name
                    ),
                    &hint,
                );
            }
        }
    }
    if r.errors.is_empty() {
        Ok(Robot {
            name,
            span: root_span,
            links,
            joints,
        })
    } else {
        Err(r.errors)
    }
}
