//! The mechanism model: what a YAML file means once the front end has read and
//! checked it (paper.md Sec. 2: chains opened at their loops, plus closures).
//!
//! Everything here is resolved: names are indices, `universal` and `spherical`
//! joints are already expanded into revolutes, `include` and `repeat` are
//! flattened. Compile-time parameters are numbers that keep their name
//! ([`Expr::Named`]), so that the generated code refers to them as constants;
//! parameters marked `runtime: true` stay symbolic, as [`Expr::Param`].

pub(crate) mod expr;
pub(crate) mod mobile;
pub(crate) mod mobility;

pub use expr::{BinOp, Expr, Func};
pub use mobile::{MobileRobot, PointFrame, TrackingPoint, Variable, Wheel, WheelKind};
pub use mobility::{Actuation, Mobility};

use crate::frontend::diagnostic::Span;

/// `planar` (posture `[x, y, phi]`) or `spatial` (position and rotation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Space {
    /// `planar`: posture `[x, y, phi]`.
    Planar,
    /// `spatial`: position and rotation.
    Spatial,
}

impl Space {
    /// Rows of a twist: `[xdot, ydot, phidot]` (the paper's `S J`, eq. 15) or
    /// `[vx, vy, vz, wx, wy, wz]` (eq. 4).
    pub fn twist_dim(self) -> usize {
        match self {
            Space::Planar => 3,
            Space::Spatial => 6,
        }
    }

    /// Names of the twist rows, as `mechgen eval` labels them.
    pub fn twist_names(self) -> &'static [&'static str] {
        match self {
            Space::Planar => &["x", "y", "phi"],
            Space::Spatial => &["vx", "vy", "vz", "wx", "wy", "wz"],
        }
    }

    /// Names of the task components of the format (`task:`), by twist row.
    pub fn task_names(self) -> &'static [&'static str] {
        match self {
            Space::Planar => &["x", "y", "phi"],
            Space::Spatial => &["x", "y", "z", "rx", "ry", "rz"],
        }
    }

    /// `planar` or `spatial`, as in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            Space::Planar => "planar",
            Space::Spatial => "spatial",
        }
    }
}

/// A named constant of the file. Compile-time parameters (and every element
/// of a list parameter, named `b[1]`, `b[2]`, …) become named constants of the
/// generated module; runtime parameters become a field of the generated
/// parameter struct (for calibration) and keep `value` as their default.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// The parameter's name.
    pub name: String,
    /// Its value (the default, for a runtime parameter).
    pub value: f64,
    /// A runtime parameter (`runtime: true`).
    pub runtime: bool,
    /// Where it is defined.
    pub span: Span,
    /// The definition, resolved: `Num` for a number, otherwise in terms of
    /// the parameters above it ([`Expr::Named`]).
    pub definition: Expr,
}

impl Parameter {
    /// The compile-time parameters its definition names directly.
    pub fn depends_on(&self) -> Vec<usize> {
        let mut out = Vec::new();
        self.definition.named(&mut out);
        out
    }
}

/// The kind of a scalar joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// A rotation about the joint's axis by θ_i.
    Revolute,
    /// A translation along the joint's axis by θ_i.
    Prismatic,
}

/// One scalar joint variable θ_i (after `universal`/`spherical` expansion).
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The joint's name (after expansion: `name_1`, … for universal and spherical joints).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Active (actuated) or passive.
    pub actuated: bool,
    /// Unit axis in the joint's own frame.
    pub axis: [f64; 3],
    /// The axis as written, when it names a parameter (not normalised): the
    /// IR normalises it, so that its entries are named constants.
    pub axis_definition: Option<[Expr; 3]>,
    /// `limits`, if given.
    pub limits: Option<(f64, f64)>,
    /// Home value as written; for passive joints a seed that assembly polishes.
    pub home: f64,
    /// Where it is declared.
    pub span: Span,
}

/// A coupled joint (format.md, "Coupled joints"): a revolute or prismatic
/// joint of its own type and axis whose value is not a variable of θ but
/// θ_coupled = k θ_master + c, so that its Jacobian column, times k, adds
/// into the master's (a URDF `<mimic>`).
#[derive(Clone, Debug, PartialEq)]
pub struct CoupledJoint {
    /// The joint's name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the joint's own frame.
    pub axis: [f64; 3],
    /// The axis as written, when it names a parameter (see [`Joint`]).
    pub axis_definition: Option<[Expr; 3]>,
    /// `limits`, if given (checked against the master's range by `check`).
    pub limits: Option<(f64, f64)>,
    /// The master: a joint of θ (a chain of couplings is resolved to its
    /// end, with k and c composed).
    pub master: usize,
    /// k, compile-time (`multiplier`, default 1).
    pub multiplier: Expr,
    /// c, compile-time (`offset`, default 0).
    pub offset: Expr,
    /// Where it is declared.
    pub span: Span,
}

impl CoupledJoint {
    /// θ_coupled = k θ_master + c for the joint vector `q`.
    pub fn value(&self, q: &[f64]) -> f64 {
        self.multiplier.eval(&[]) * q[self.master] + self.offset.eval(&[])
    }
}

/// A rotation element of a chain, kept in the form the user wrote so that the
/// symbolic IR can keep the zero/one structure of principal-axis rotations.
#[derive(Clone, Debug, PartialEq)]
pub enum Rotation {
    /// Planar rotation about z by an angle.
    Planar(Expr),
    /// R = Rz(y) Ry(p) Rx(r), the URDF convention.
    Rpy([Expr; 3]),
    /// Rotation about a unit axis (already normalised when the axis is
    /// constant) by an angle.
    AxisAngle {
        /// The unit axis.
        axis: [Expr; 3],
        /// The angle.
        angle: Expr,
    },
    /// The smallest rotation taking the current z axis onto this direction.
    ZAlong([Expr; 3]),
}

/// One element of a chain; elements right-multiply the current transform.
#[derive(Clone, Debug, PartialEq)]
pub enum Element {
    /// `translate: [x, y]` (z = 0 in planar space) or `[x, y, z]`.
    Translate([Expr; 3]),
    /// A constant rotation.
    Rotate(Rotation),
    /// A rotation about, or translation along, the joint's axis by θ_i.
    Joint(usize),
    /// A coupled joint, by index into [`Mechanism::coupled`]: moved by
    /// k θ_master + c, not a column of its own.
    Coupled(usize),
}

/// A chain from the base frame to its end frame, `include`s flattened.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// The chain's name.
    pub name: String,
    /// Its elements, in order.
    pub elements: Vec<Element>,
    /// Where it is declared.
    pub span: Span,
}

impl Chain {
    /// The joints of θ this chain places itself, in element order (its
    /// coupled joints not included: the columns of `S J_i` are those of
    /// `ir::ChainKinematics::joints`, masters included).
    pub fn joints(&self) -> Vec<usize> {
        self.elements
            .iter()
            .filter_map(|e| match e {
                Element::Joint(j) => Some(*j),
                _ => None,
            })
            .collect()
    }
}

/// What a closure makes coincide.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Constrain {
    /// All posture components: 3 equations per extra chain (planar), 6 (spatial).
    Pose,
    /// The origin only: 2 per extra chain (planar), 3 (spatial).
    Position,
}

/// End frames of `chains` coincide; the first chain is the reference (A† = [I 0 …]).
#[derive(Clone, Debug, PartialEq)]
pub struct Closure {
    /// The chains whose end frames coincide, the reference first.
    pub chains: Vec<usize>,
    /// The whole pose or the origin only.
    pub constrain: Constrain,
    /// Where it is declared.
    pub span: Span,
    /// The independent rows, where some of the written ones are dependent
    /// (decided by [`crate::prepare`], docs/method.md "Dependent closure
    /// rows"); `None`: every row of [`Closure::rows`], in the base frame.
    pub selection: Option<RowSelection>,
}

/// The frame the rows of a closure are written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowFrame {
    /// The base frame: c = reference minus chain k, as eq. (24).
    Base,
    /// The reference chain's end frame: c_local = R_refᵀ c per 3-row block,
    /// J_c,local = R_refᵀ J_c (exact on the constraint manifold, where c = 0).
    /// Used where the dependent direction turns with the reference chain
    /// (the radial row of a spherical loop's position closure).
    Reference,
}

/// The rows of a closure that are kept, and why the others are dropped.
#[derive(Clone, Debug, PartialEq)]
pub struct RowSelection {
    /// The frame the kept rows are written in.
    pub frame: RowFrame,
    /// Per extra chain (the chains after the reference), the kept twist rows,
    /// ascending (indices into [`Space::twist_names`]).
    pub kept: Vec<Vec<usize>>,
    /// Why the other rows are dependent, for `check` and the module's doc.
    pub reason: String,
}

impl Closure {
    /// Number of constraint equations this closure contributes to r.
    pub fn equations(&self, space: Space) -> usize {
        (0..self.chains.len().saturating_sub(1))
            .map(|k| self.kept_rows(k, space).len())
            .sum()
    }

    /// Twist rows constrained per extra chain, as written.
    pub fn rows(&self, space: Space) -> Vec<usize> {
        match (self.constrain, space) {
            (Constrain::Pose, s) => (0..s.twist_dim()).collect(),
            (Constrain::Position, Space::Planar) => vec![0, 1],
            (Constrain::Position, Space::Spatial) => vec![0, 1, 2],
        }
    }

    /// The twist rows this closure contributes for its `k`-th extra chain
    /// (0 for the chain after the reference): the kept ones.
    pub fn kept_rows(&self, k: usize, space: Space) -> Vec<usize> {
        match &self.selection {
            Some(s) => s.kept.get(k).cloned().unwrap_or_default(),
            None => self.rows(space),
        }
    }

    /// The frame of this closure's rows.
    pub fn row_frame(&self) -> RowFrame {
        self.selection.as_ref().map_or(RowFrame::Base, |s| s.frame)
    }
}

/// A checked mechanism: the input of analysis and of the symbolic IR.
#[derive(Clone, Debug, PartialEq)]
pub struct Mechanism {
    /// The mechanism's name (the module's name).
    pub name: String,
    /// The file's `description`, if any.
    pub description: Option<String>,
    /// The file as the user named it (relative), for messages and headers.
    pub source: String,
    /// Planar or spatial.
    pub space: Space,
    /// The named constants of the file.
    pub parameters: Vec<Parameter>,
    /// In declaration order: the joint vector θ.
    pub joints: Vec<Joint>,
    /// The coupled joints (`mimic:`), in declaration order: not part of θ.
    pub coupled: Vec<CoupledJoint>,
    /// The chains, in declaration order.
    pub chains: Vec<Chain>,
    /// The loop closures, in declaration order.
    pub closures: Vec<Closure>,
    /// Index of the chain whose end frame is the task frame.
    pub end_effector: usize,
    /// Controlled twist rows (indices into [`Space::twist_names`]), ascending.
    pub task: Vec<usize>,
    /// Joints of the file held at their assembled home value to remove an
    /// idle motion (docs/method.md "Idle motions"); their chain element is a
    /// constant rotation or translation and they are not in `joints`.
    pub locked: Vec<LockedJoint>,
}

/// A joint of the file taken out of θ because it only drives an idle motion
/// (a rod's spin between two spherical pairs, a coaxial revolute pair).
#[derive(Clone, Debug, PartialEq)]
pub struct LockedJoint {
    /// The joint's name, as in the file (after expansion).
    pub name: String,
    /// The value it is held at: its assembled home value.
    pub value: f64,
    /// The idle motion it removes, in words.
    pub reason: String,
    /// Where the joint is declared.
    pub span: Span,
}

impl Mechanism {
    /// Indices of the active joints θ_a, in declaration order.
    pub fn active(&self) -> Vec<usize> {
        (0..self.joints.len())
            .filter(|&i| self.joints[i].actuated)
            .collect()
    }

    /// Indices of the passive joints θ_p, in declaration order.
    pub fn passive(&self) -> Vec<usize> {
        (0..self.joints.len())
            .filter(|&i| !self.joints[i].actuated)
            .collect()
    }

    /// r: the number of constraint equations c(θ) = 0 (eq. 2).
    pub fn constraint_count(&self) -> usize {
        self.closures.iter().map(|c| c.equations(self.space)).sum()
    }

    /// Runtime parameters, in declaration order (the generated `Params` struct).
    pub fn runtime_parameters(&self) -> Vec<&Parameter> {
        self.parameters.iter().filter(|p| p.runtime).collect()
    }

    /// Whether a chain passes through a coupled joint. The closed-form
    /// recognisers (analysis/assur.rs, paden_kahan.rs, platform.rs, legs.rs,
    /// revolute_legs.rs, mixed.rs) refuse a mechanism with one: its loops are
    /// solved by Newton.
    pub fn has_coupled(&self) -> bool {
        self.chains
            .iter()
            .flat_map(|c| &c.elements)
            .any(|e| matches!(e, Element::Coupled(_)))
    }

    /// The kind, unit axis and value at the joint vector `q` of the joint
    /// that element `e` places (a joint of θ or a coupled joint); None for a
    /// `translate` or `rotate`.
    pub fn moving(&self, e: &Element, q: &[f64]) -> Option<(JointKind, [f64; 3], f64)> {
        match e {
            Element::Joint(j) => Some((self.joints[*j].kind, self.joints[*j].axis, q[*j])),
            Element::Coupled(c) => {
                let c = &self.coupled[*c];
                Some((c.kind, c.axis, c.value(q)))
            }
            Element::Translate(_) | Element::Rotate(_) => None,
        }
    }

    /// The coupling of each coupled joint as text, `right = -1 * left + 0.01`,
    /// for `check` and the generated module's documentation.
    pub fn couplings(&self) -> Vec<String> {
        self.coupled
            .iter()
            .map(|c| {
                format!(
                    "{} = {} * {} + {}",
                    c.name,
                    c.multiplier.eval(&[]),
                    self.joints[c.master].name,
                    c.offset.eval(&[])
                )
            })
            .collect()
    }

    /// The label of row `t` (a twist row) of closure `ci` for its `k`-th
    /// extra chain, as the constraint rows are named: `chain1-chain2.vx`,
    /// with `@chain1` where the rows are in the reference chain's end frame.
    pub fn constraint_row_label(&self, ci: usize, k: usize, t: usize) -> String {
        let c = &self.closures[ci];
        let reference = &self.chains[c.chains[0]].name;
        let frame = match c.row_frame() {
            RowFrame::Base => String::new(),
            RowFrame::Reference => format!("@{reference}"),
        };
        format!(
            "{reference}-{}.{}{frame}",
            self.chains[c.chains[k + 1]].name,
            self.space.twist_names()[t]
        )
    }

    /// Home values of the joint vector, as written.
    pub fn home(&self) -> Vec<f64> {
        self.joints.iter().map(|j| j.home).collect()
    }
}
