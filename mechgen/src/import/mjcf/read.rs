//! MJCF read into bodies, joints, sites, equality constraints and actuated
//! joints, each with its position in the file (over `roxmltree`, as the URDF
//! reader). `<compiler angle eulerseq autolimits>`, `<default>` classes (nested,
//! with `class` and `childclass`) and every orientation form are resolved
//! here, so that the importer sees frames in metres and radians. Geoms,
//! meshes, inertias, sensors, contacts and visuals are skipped; elements that
//! change the kinematics and that mechgen does not import are errors.

use super::orient::{self, Frame, Quat};
use crate::frontend::diagnostic::{Diagnostic, Span};
use crate::frontend::suggest;
use std::collections::BTreeMap;

/// The kinds of MJCF joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// `hinge`: a rotation about `axis` through `pos`.
    Hinge,
    /// `slide`: a translation along `axis`.
    Slide,
    /// `ball`: a rotation about `pos` (quaternion `qpos`).
    Ball,
    /// `free` (or `<freejoint>`): a floating body.
    Free,
}

impl JointKind {
    pub const NAMES: [&'static str; 4] = ["hinge", "slide", "ball", "free"];

    fn parse(s: &str) -> Option<JointKind> {
        Some(match s {
            "hinge" => JointKind::Hinge,
            "slide" => JointKind::Slide,
            "ball" => JointKind::Ball,
            "free" => JointKind::Free,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// One `<joint>`, in its body's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub pos: [f64; 3],
    /// Unit vector (hinge, slide).
    pub axis: [f64; 3],
    /// `ref` in radians or metres: MuJoCo's `qpos0` of a hinge or slide.
    pub reference: f64,
    /// `range` in radians or metres, when the joint is limited.
    pub range: Option<[f64; 2]>,
    pub span: Span,
}

/// One `<body>` (index 0 is the world).
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub name: String,
    pub parent: Option<usize>,
    /// Its frame in the parent's (`pos` and the orientation).
    pub frame: Frame,
    pub joints: Vec<Joint>,
    pub span: Span,
}

/// One `<site>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Site {
    pub name: String,
    pub body: usize,
    pub frame: Frame,
    pub span: Span,
}

/// The kinds of `<equality>` constraints that are imported.
#[derive(Clone, Debug, PartialEq)]
pub enum EqualityKind {
    /// `connect`: `anchor` of body1 (in body1's frame) on body2.
    Connect {
        body1: usize,
        body2: usize,
        anchor: [f64; 3],
    },
    /// `weld`: body2 at `relpose` in body1's frame (`None`: as at `qpos0`).
    Weld {
        body1: usize,
        body2: usize,
        relpose: Option<Frame>,
    },
    /// `joint`: joint1 − joint1₀ = Σ cᵢ (joint2 − joint2₀)ⁱ, linear here.
    Joint {
        joint1: String,
        joint2: Option<String>,
        /// c₀ and c₁ (higher terms are refused when read).
        polycoef: [f64; 2],
    },
}

/// One active `<equality>` element.
#[derive(Clone, Debug, PartialEq)]
pub struct Equality {
    pub name: Option<String>,
    pub kind: EqualityKind,
    pub span: Span,
}

/// The kinematic content of an MJCF file.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub name: String,
    pub span: Span,
    pub bodies: Vec<Body>,
    pub sites: Vec<Site>,
    pub equalities: Vec<Equality>,
    /// The joints that actuators drive (through `joint`, or a fixed tendon's first joint), in file order.
    pub actuated: Vec<String>,
}

impl Model {
    /// The body and index of the joint named `name`.
    pub fn joint(&self, name: &str) -> Option<(usize, &Joint)> {
        self.bodies
            .iter()
            .enumerate()
            .find_map(|(b, body)| body.joints.iter().find(|j| j.name == name).map(|j| (b, j)))
    }

    /// The body named `name` (`world` is body 0).
    pub fn body(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Every joint name, in file order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.bodies
            .iter()
            .flat_map(|b| b.joints.iter().map(|j| j.name.as_str()))
    }
}

/// One `<default>` class: its parent class and its element templates.
struct Class {
    parent: Option<String>,
    /// Element tag → attribute → value.
    templates: BTreeMap<String, BTreeMap<String, String>>,
}

/// Elements that change the kinematics and are not imported.
const UNSUPPORTED: [(&str, &str); 8] = [
    (
        "include",
        "merge the included file into this one (mechgen reads one file)",
    ),
    (
        "frame",
        "write the frame's pos and orientation into its bodies",
    ),
    ("replicate", "write the replicated bodies out"),
    ("attach", "write the attached model's bodies out"),
    ("composite", "composite objects are not imported"),
    ("flexcomp", "flexible bodies are not imported"),
    ("deformable", "flexible bodies and skins are not imported"),
    ("flex", "flexible bodies are not imported"),
];

struct Reader<'a> {
    file: &'a str,
    doc: &'a roxmltree::Document<'a>,
    errors: Vec<Diagnostic>,
    degrees: bool,
    eulerseq: String,
    autolimits: bool,
    classes: BTreeMap<String, Class>,
    bodies: Vec<Body>,
    sites: Vec<Site>,
}

impl<'a> Reader<'a> {
    fn span(&self, node: roxmltree::Node) -> Span {
        crate::import::element_span(self.doc, node)
    }

    fn err(&mut self, node: roxmltree::Node, message: String, hint: &str) {
        let span = self.span(node);
        self.errors
            .push(Diagnostic::new(self.file, span, message).with_hint(hint));
    }

    /// `attr` of `node`, else of its class's template for its tag, else of the parent classes'.
    fn get(&self, node: roxmltree::Node<'a, 'a>, class: &str, attr: &str) -> Option<String> {
        self.get_as(node, node.tag_name().name(), class, attr)
    }

    /// [`Reader::get`] with the template of `tag` (an equality's is `<equality>`).
    fn get_as(&self, node: roxmltree::Node, tag: &str, class: &str, attr: &str) -> Option<String> {
        if let Some(v) = node.attribute(attr) {
            return Some(v.to_string());
        }
        let mut at = Some(class.to_string());
        while let Some(c) = at {
            let class = self.classes.get(&c)?;
            if let Some(v) = class.templates.get(tag).and_then(|t| t.get(attr)) {
                return Some(v.clone());
            }
            at = class.parent.clone();
        }
        None
    }

    /// `N` finite numbers in `text`, or an error naming the element.
    fn parse_numbers<const N: usize>(
        &mut self,
        node: roxmltree::Node,
        attr: &str,
        text: &str,
    ) -> Option<[f64; N]> {
        let parsed: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse).collect();
        match parsed {
            Ok(v) if v.len() == N && v.iter().all(|x: &f64| x.is_finite()) => {
                let mut out = [0.0; N];
                out.copy_from_slice(&v);
                Some(out)
            }
            _ => {
                let what = describe(node);
                self.err(
                    node,
                    format!("{what}: `{attr}=\"{text}\"` is not {N} finite numbers"),
                    &format!("write {N} numbers separated by spaces"),
                );
                None
            }
        }
    }

    /// The numbers of `attr` (own or defaulted), `None` when absent or malformed.
    fn numbers<const N: usize>(
        &mut self,
        node: roxmltree::Node<'a, 'a>,
        class: &str,
        attr: &str,
    ) -> Option<[f64; N]> {
        let text = self.get(node, class, attr)?;
        self.parse_numbers(node, attr, &text)
    }

    fn angle(&self, a: f64) -> f64 {
        if self.degrees {
            a.to_radians()
        } else {
            a
        }
    }

    /// The frame of a body or site: `pos` and at most one orientation form.
    fn frame(&mut self, node: roxmltree::Node<'a, 'a>, class: &str) -> Frame {
        let pos = self.numbers::<3>(node, class, "pos").unwrap_or([0.0; 3]);
        let forms = ["quat", "axisangle", "euler", "xyaxes", "zaxis"];
        let given: Vec<&str> = forms
            .iter()
            .copied()
            .filter(|f| self.get(node, class, f).is_some())
            .collect();
        if given.len() > 1 {
            self.err(
                node,
                format!(
                    "{} has {} orientations ({})",
                    describe(node),
                    given.len(),
                    given.join(", ")
                ),
                "give one of quat, axisangle, euler, xyaxes, zaxis",
            );
        }
        let quat = match given.first().copied() {
            None => Some(orient::IDENTITY),
            Some("quat") => self
                .numbers::<4>(node, class, "quat")
                .and_then(orient::normalized),
            Some("axisangle") => self.numbers::<4>(node, class, "axisangle").and_then(|v| {
                orient::unit([v[0], v[1], v[2]]).map(|a| orient::axis_angle(a, self.angle(v[3])))
            }),
            Some("euler") => self.numbers::<3>(node, class, "euler").map(|v| {
                let seq = self.eulerseq.clone();
                orient::euler(v.map(|a| self.angle(a)), &seq)
            }),
            Some("xyaxes") => self
                .numbers::<6>(node, class, "xyaxes")
                .and_then(|v| orient::xy_axes([v[0], v[1], v[2]], [v[3], v[4], v[5]])),
            Some(_) => self
                .numbers::<3>(node, class, "zaxis")
                .and_then(orient::z_axis),
        };
        let quat: Quat = quat.unwrap_or_else(|| {
            if let Some(form) = given.first() {
                self.err(
                    node,
                    format!("{}: the `{form}` is degenerate", describe(node)),
                    "give a non-zero quaternion or axis, and two axes that are not parallel",
                );
            }
            orient::IDENTITY
        });
        Frame { pos, quat }
    }

    fn compiler(&mut self, node: roxmltree::Node) {
        if let Some(a) = node.attribute("angle") {
            match a {
                "degree" => self.degrees = true,
                "radian" => self.degrees = false,
                _ => self.err(
                    node,
                    format!("<compiler angle=\"{a}\">: the unit is `degree` or `radian`"),
                    "write angle=\"radian\" or angle=\"degree\" (MuJoCo's default)",
                ),
            }
        }
        if let Some(seq) = node.attribute("eulerseq") {
            let ok = seq.len() == 3 && seq.chars().all(|c| "xyzXYZ".contains(c));
            if ok {
                self.eulerseq = seq.to_string();
            } else {
                self.err(
                    node,
                    format!("<compiler eulerseq=\"{seq}\">: three of x, y, z, X, Y, Z"),
                    "lower case: rotating axes; upper case: fixed axes (e.g. `xyz`, `zyx`, `XYZ`)",
                );
            }
        }
        if let Some(a) = node.attribute("autolimits") {
            self.autolimits = a == "true";
        }
    }

    /// A `<default>` element and its nested classes.
    fn default(&mut self, node: roxmltree::Node, parent: Option<&str>) {
        let name = node
            .attribute("class")
            .unwrap_or(if parent.is_none() { "main" } else { "" })
            .to_string();
        let mut templates: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
        for c in node.children().filter(|c| c.is_element()) {
            if c.tag_name().name() == "default" {
                self.default(c, Some(&name));
            } else {
                let t = templates
                    .entry(c.tag_name().name().to_string())
                    .or_default();
                for a in c.attributes() {
                    t.insert(a.name().to_string(), a.value().to_string());
                }
            }
        }
        self.classes.insert(
            name,
            Class {
                parent: parent.map(str::to_string),
                templates,
            },
        );
    }

    fn class_of(&self, node: roxmltree::Node, inherited: &str) -> String {
        node.attribute("class").unwrap_or(inherited).to_string()
    }

    /// A `<body>` and everything in it (a `<worldbody>`: its content, in body 0);
    /// `class` is the childclass in force.
    fn body(&mut self, node: roxmltree::Node<'a, 'a>, parent: Option<usize>, class: &str) {
        let is_world = parent.is_none();
        let index = if is_world { 0 } else { self.bodies.len() };
        if let Some(parent) = parent {
            let name = match node.attribute("name") {
                Some(n) => n.to_string(),
                None => format!("body{index}"),
            };
            let frame = self.frame(node, class);
            let span = self.span(node);
            self.bodies.push(Body {
                name,
                parent: Some(parent),
                frame,
                joints: Vec::new(),
                span,
            });
        }
        let class = node.attribute("childclass").unwrap_or(class).to_string();
        for c in node.children().filter(|c| c.is_element()) {
            match c.tag_name().name() {
                "body" => self.body(c, Some(index), &class),
                "joint" | "freejoint" if is_world => self.err(
                    c,
                    "a joint in <worldbody> itself".to_string(),
                    "put joints in the <body> they move",
                ),
                "joint" | "freejoint" => {
                    if let Some(j) = self.joint(c, &class, index) {
                        if self
                            .bodies
                            .iter()
                            .any(|b| b.joints.iter().any(|o| o.name == j.name))
                        {
                            self.err(
                                c,
                                format!("joint `{}` is defined twice", j.name),
                                "joint names are unique",
                            );
                        }
                        self.bodies[index].joints.push(j);
                    }
                }
                "site" => {
                    let cls = self.class_of(c, &class);
                    let frame = self.frame(c, &cls);
                    let name = c
                        .attribute("name")
                        .map(str::to_string)
                        .unwrap_or_else(|| format!("site{}", self.sites.len()));
                    let span = self.span(c);
                    self.sites.push(Site {
                        name,
                        body: index,
                        frame,
                        span,
                    });
                }
                tag => self.unsupported(c, tag),
            }
        }
    }

    /// An error for an element of [`UNSUPPORTED`].
    fn unsupported(&mut self, node: roxmltree::Node, tag: &str) {
        if let Some((_, hint)) = UNSUPPORTED.iter().find(|(t, _)| *t == tag) {
            self.err(
                node,
                format!("<{tag}> changes the kinematics and is not imported by mechgen"),
                hint,
            );
        }
    }

    fn joint(&mut self, node: roxmltree::Node<'a, 'a>, class: &str, body: usize) -> Option<Joint> {
        let class = self.class_of(node, class);
        let count = self.bodies[body].joints.len();
        let name = node
            .attribute("name")
            .map(str::to_string)
            .unwrap_or_else(|| {
                let b = &self.bodies[body].name;
                if count == 0 {
                    format!("{b}_joint")
                } else {
                    format!("{b}_joint{}", count + 1)
                }
            });
        let kind = if node.tag_name().name() == "freejoint" {
            JointKind::Free
        } else {
            let text = self
                .get(node, &class, "type")
                .unwrap_or_else(|| "hinge".to_string());
            let Some(kind) = JointKind::parse(&text) else {
                let hint = suggest::did_you_mean(&text, JointKind::NAMES.iter().copied())
                    .unwrap_or_else(|| {
                        format!(
                            "MJCF joint types are {}",
                            suggest::one_of(&JointKind::NAMES)
                        )
                    });
                self.err(
                    node,
                    format!("joint `{name}` has an unknown type `{text}`"),
                    &hint,
                );
                return None;
            };
            kind
        };
        let pos = self.numbers::<3>(node, &class, "pos").unwrap_or([0.0; 3]);
        let axis_raw = self
            .numbers::<3>(node, &class, "axis")
            .unwrap_or([0.0, 0.0, 1.0]);
        let axis = match orient::unit(axis_raw) {
            Some(a) => a,
            None => {
                if matches!(kind, JointKind::Hinge | JointKind::Slide) {
                    self.err(
                        node,
                        format!("joint `{name}` has a zero axis"),
                        "write axis=\"0 0 1\"",
                    );
                }
                [0.0, 0.0, 1.0]
            }
        };
        let angular = kind == JointKind::Hinge;
        let scale = |r: &Reader, x: f64| if angular { r.angle(x) } else { x };
        let reference = self
            .numbers::<1>(node, &class, "ref")
            .map(|[r]| scale(self, r))
            .unwrap_or(0.0);
        let range_given = self.get(node, &class, "range").is_some();
        let range = self.numbers::<2>(node, &class, "range");
        let limited = match self.get(node, &class, "limited").as_deref() {
            Some("true") => true,
            Some("false") => false,
            _ => range_given && self.autolimits,
        };
        let range = range
            .filter(|r| limited && (r[0] != 0.0 || r[1] != 0.0))
            .map(|r| {
                r.map(|x| {
                    if kind == JointKind::Ball {
                        self.angle(x)
                    } else {
                        scale(self, x)
                    }
                })
            });
        Some(Joint {
            name,
            kind,
            pos,
            axis,
            reference,
            range,
            span: self.span(node),
        })
    }

    fn body_ref(&mut self, node: roxmltree::Node, attr: &str, required: bool) -> Option<usize> {
        match node.attribute(attr) {
            None if required => {
                self.err(
                    node,
                    format!("{} has no `{attr}`", describe(node)),
                    &format!("write `{attr}=\"BODY\"`"),
                );
                None
            }
            None => Some(0),
            Some(name) => match self.bodies.iter().position(|b| b.name == name) {
                Some(i) => Some(i),
                None => {
                    let hint =
                        suggest::did_you_mean(name, self.bodies.iter().map(|b| b.name.as_str()))
                            .unwrap_or_else(|| "name a <body> of the model".to_string());
                    self.err(
                        node,
                        format!(
                            "{} names a missing body `{name}` as its {attr}",
                            describe(node)
                        ),
                        &hint,
                    );
                    None
                }
            },
        }
    }

    fn equality(&mut self, node: roxmltree::Node<'a, 'a>) -> Option<Equality> {
        let tag = node.tag_name().name();
        let class = self.class_of(node, "main");
        if self.get_as(node, "equality", &class, "active").as_deref() == Some("false") {
            return None;
        }
        if (tag == "connect" || tag == "weld")
            && (node.attribute("site1").is_some() || node.attribute("site2").is_some())
        {
            self.err(
                node,
                format!("<{tag}> between sites is not imported"),
                "write it between bodies: body1, body2 and the anchor in body1's frame",
            );
            return None;
        }
        let kind = match tag {
            "connect" => {
                let body1 = self.body_ref(node, "body1", true);
                let body2 = self.body_ref(node, "body2", false);
                let anchor = self
                    .numbers::<3>(node, &class, "anchor")
                    .unwrap_or([0.0; 3]);
                EqualityKind::Connect {
                    body1: body1?,
                    body2: body2?,
                    anchor,
                }
            }
            "weld" => {
                let body1 = self.body_ref(node, "body1", true);
                let body2 = self.body_ref(node, "body2", false);
                // MuJoCo: a relpose whose quaternion is zero (the default) means "as at qpos0"
                let relpose = self.numbers::<7>(node, &class, "relpose").and_then(|v| {
                    orient::normalized([v[3], v[4], v[5], v[6]]).map(|quat| Frame {
                        pos: [v[0], v[1], v[2]],
                        quat,
                    })
                });
                EqualityKind::Weld {
                    body1: body1?,
                    body2: body2?,
                    relpose,
                }
            }
            "joint" => {
                let joint1 = node.attribute("joint1").map(str::to_string);
                if joint1.is_none() {
                    self.err(
                        node,
                        "a joint equality has no `joint1`".to_string(),
                        "write `joint1=\"JOINT\"`",
                    );
                }
                let joint2 = node.attribute("joint2").map(str::to_string);
                let c = self
                    .numbers::<5>(node, &class, "polycoef")
                    .unwrap_or([0.0, 1.0, 0.0, 0.0, 0.0]);
                if c[2..].iter().any(|&x| x != 0.0) {
                    self.err(
                        node,
                        format!(
                            "the coupling of `{}` has higher-order terms (polycoef \"{} {} {} {} {}\")",
                            joint1.as_deref().unwrap_or("?"),
                            c[0],
                            c[1],
                            c[2],
                            c[3],
                            c[4]
                        ),
                        "mechgen imports linear couplings (polycoef \"c0 c1 0 0 0\"): a mimic joint θ1 = c1 θ2 + offset",
                    );
                    return None;
                }
                EqualityKind::Joint {
                    joint1: joint1?,
                    joint2,
                    polycoef: [c[0], c[1]],
                }
            }
            "flex" | "tendon" | "distance" => {
                self.err(
                    node,
                    format!("<equality><{tag}> is not imported by mechgen"),
                    "mechgen imports connect, weld and joint equalities",
                );
                return None;
            }
            _ => return None,
        };
        Some(Equality {
            name: node.attribute("name").map(str::to_string),
            kind,
            span: self.span(node),
        })
    }
}

/// `<tag name="…">` for messages.
fn describe(node: roxmltree::Node) -> String {
    match node.attribute("name") {
        Some(n) => format!("<{} name=\"{n}\">", node.tag_name().name()),
        None => format!("<{}>", node.tag_name().name()),
    }
}

/// Reads the MJCF text; `file` is the name used in messages.
pub fn read_model(file: &str, text: &str) -> Result<Model, Vec<Diagnostic>> {
    let doc = crate::import::xml_document(file, text, "MJCF", "mujoco", "<mujoco model=\"...\">")?;
    let mut r = Reader {
        file,
        doc: &doc,
        errors: Vec::new(),
        degrees: true,
        eulerseq: "xyz".to_string(),
        autolimits: true,
        classes: BTreeMap::new(),
        bodies: Vec::new(),
        sites: Vec::new(),
    };
    let root = doc.root_element();
    let span = r.span(root);
    let elements: Vec<roxmltree::Node> = root.children().filter(|c| c.is_element()).collect();
    // the compiler settings and the classes apply to the whole file, wherever they stand
    for &c in &elements {
        match c.tag_name().name() {
            "compiler" => r.compiler(c),
            "default" => r.default(c, None),
            _ => {}
        }
    }
    r.classes.entry("main".to_string()).or_insert(Class {
        parent: None,
        templates: BTreeMap::new(),
    });
    r.bodies.push(Body {
        name: "world".to_string(),
        parent: None,
        frame: Frame::IDENTITY,
        joints: Vec::new(),
        span,
    });
    for &c in &elements {
        if c.tag_name().name() == "worldbody" {
            r.body(c, None, "main");
        }
    }
    let mut fixed_tendons: BTreeMap<String, String> = BTreeMap::new();
    let mut spatial_tendons: Vec<String> = Vec::new();
    let mut equalities = Vec::new();
    let mut actuator_nodes = Vec::new();
    for &c in &elements {
        match c.tag_name().name() {
            "tendon" => {
                for t in c.children().filter(|t| t.is_element()) {
                    let name = t.attribute("name").unwrap_or_default().to_string();
                    if t.tag_name().name() == "fixed" {
                        let first = t
                            .children()
                            .find(|j| j.is_element() && j.tag_name().name() == "joint")
                            .and_then(|j| j.attribute("joint"));
                        if let Some(first) = first {
                            fixed_tendons.insert(name, first.to_string());
                        }
                    } else {
                        spatial_tendons.push(name);
                    }
                }
            }
            "equality" => {
                for e in c.children().filter(|e| e.is_element()) {
                    if let Some(eq) = r.equality(e) {
                        equalities.push(eq);
                    }
                }
            }
            "actuator" => actuator_nodes.extend(c.children().filter(|a| a.is_element())),
            tag => r.unsupported(c, tag),
        }
    }
    let mut actuated = Vec::new();
    for a in actuator_nodes {
        let joint = if let Some(j) = a.attribute("joint").or(a.attribute("jointinparent")) {
            Some(j.to_string())
        } else if let Some(t) = a.attribute("tendon") {
            match fixed_tendons.get(t) {
                Some(first) => Some(first.clone()),
                None if spatial_tendons.iter().any(|s| s == t) => {
                    r.err(
                        a,
                        format!(
                            "{} drives the spatial tendon `{t}`, which mechgen does not import",
                            describe(a)
                        ),
                        "name the joint it drives with --active JOINT",
                    );
                    None
                }
                None => {
                    r.err(
                        a,
                        format!("{} names a missing tendon `{t}`", describe(a)),
                        "name a <tendon> of the model",
                    );
                    None
                }
            }
        } else {
            None // site, body or slider-crank transmissions choose no joint
        };
        if let Some(j) = joint {
            let known = r
                .bodies
                .iter()
                .any(|b| b.joints.iter().any(|o| o.name == j));
            if !known {
                let names: Vec<&str> = r
                    .bodies
                    .iter()
                    .flat_map(|b| b.joints.iter().map(|o| o.name.as_str()))
                    .collect();
                let hint = suggest::did_you_mean(&j, names.iter().copied())
                    .unwrap_or_else(|| "name a <joint> of the model".to_string());
                r.err(
                    a,
                    format!("{} drives a missing joint `{j}`", describe(a)),
                    &hint,
                );
            } else if !actuated.contains(&j) {
                actuated.push(j);
            }
        }
    }
    if !r.errors.is_empty() {
        return Err(r.errors);
    }
    Ok(Model {
        name: root.attribute("model").unwrap_or("mjcf_model").to_string(),
        span,
        bodies: r.bodies,
        sites: r.sites,
        equalities,
        actuated,
    })
}
