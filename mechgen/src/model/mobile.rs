//! Wheeled mobile robots and other nonholonomic systems (paper Sec. 5): a
//! planar body with wheels that roll without slipping, explicit Pfaffian rows
//! A(θ) θ̇ = 0, and optionally an arm carried by the body.
//!
//! The configuration θ is `[x, y, phi]` of the body, then the angle of every
//! steered and caster wheel (declaration order), then the arm's joints.

use super::{Expr, Mechanism};
use crate::frontend::diagnostic::Span;

/// The wheel models of Campion, Bastin & d'Andréa-Novel (1996).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WheelKind {
    /// Fixed standard wheel: its plane is fixed on the body.
    Fixed,
    /// Steered standard wheel: its plane turns about a vertical axis through its centre.
    Steered,
    /// Castor (off-centred orientable) wheel: the contact point trails the steering axis by `offset`.
    Caster,
}

impl WheelKind {
    pub(crate) const NAMES: [&'static str; 3] = ["fixed", "steered", "caster"];

    pub(crate) fn as_str(self) -> &'static str {
        match self {
            WheelKind::Fixed => "fixed",
            WheelKind::Steered => "steered",
            WheelKind::Caster => "caster",
        }
    }
}

/// One wheel, with its geometry on the body (compile-time numbers).
#[derive(Clone, Debug, PartialEq)]
pub struct Wheel {
    /// The wheel's name.
    pub name: String,
    /// Fixed, steered or caster.
    pub kind: WheelKind,
    /// Centre (fixed, steered) or steering axis (caster) in the body frame.
    pub position: [f64; 2],
    /// Angle of the rolling direction from the body x axis (fixed), or the
    /// offset added to the wheel's angle variable (steered, caster).
    pub orientation: f64,
    /// Wheel radius.
    pub radius: f64,
    /// Caster only: distance from the steering axis back to the contact point.
    pub offset: f64,
    /// Index in θ of the wheel's angle (steered, caster).
    pub variable: Option<usize>,
    /// Where the wheel is declared.
    pub span: Span,
}

/// One coordinate of θ.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// The variable's name.
    pub name: String,
    /// Its home value.
    pub home: f64,
    /// Its limits, if any.
    pub limits: Option<(f64, f64)>,
}

/// The frame a tracking point is attached to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointFrame {
    /// The body frame.
    Body,
    /// A steered wheel's frame (it turns with the wheel), by wheel index.
    Wheel(usize),
}

/// The point whose position is tracked by input–output linearisation.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackingPoint {
    /// The frame the point is fixed in.
    pub frame: PointFrame,
    /// Its coordinates in that frame.
    pub position: [f64; 2],
}

/// A checked mobile robot: the input of the nonholonomic IR.
#[derive(Clone, Debug, PartialEq)]
pub struct MobileRobot {
    /// The robot's name (the module's name).
    pub name: String,
    /// The file's `description`, if any.
    pub description: Option<String>,
    /// The file as the user named it.
    pub source: String,
    /// θ, in order: `x`, `y`, `phi`, wheel angles, arm joints.
    pub variables: Vec<Variable>,
    /// The wheels, in declaration order.
    pub wheels: Vec<Wheel>,
    /// Explicit Pfaffian rows, each of length θ.len(); `Expr::Param(i)` is the
    /// file's parameter `i` for `i < param_values.len()`, else θ[i − param_values.len()].
    pub rows: Vec<Vec<Expr>>,
    /// Values of the file's parameters (runtime ones at their defaults).
    pub param_values: Vec<f64>,
    /// The arm on the body: its chain starts at the body frame.
    pub arm: Option<Mechanism>,
    /// Index in θ of the arm's first joint.
    pub arm_offset: usize,
    /// The point the tracking law follows.
    pub tracking_point: TrackingPoint,
}

impl MobileRobot {
    /// The dimension n of θ.
    pub fn dim(&self) -> usize {
        self.variables.len()
    }

    /// θ at home.
    pub fn home(&self) -> Vec<f64> {
        self.variables.iter().map(|v| v.home).collect()
    }

    /// The names of θ, in order.
    pub fn names(&self) -> Vec<String> {
        self.variables.iter().map(|v| v.name.clone()).collect()
    }
}
