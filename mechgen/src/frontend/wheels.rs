//! `mobile_base:` (a field added to format 1, docs/nonholonomic.md): wheels
//! that roll without slipping, explicit Pfaffian rows A(θ) and a tracking
//! point, read into a [`MobileRobot`]. A file with a `mobile_base` may carry an
//! arm: its `joints` and `chains` are read as a serial mechanism whose base
//! frame is the body.

use crate::model::mobile::{MobileRobot, PointFrame, TrackingPoint, Variable, Wheel, WheelKind};
use crate::model::{Expr, Mechanism};

use super::diagnostic::{Diagnostic, Diagnostics, Span};
use super::expr::{self, Env, ParamSlot, ParamValue};
use super::fields::{check_name, Ctx};
use super::lower::{lower, read_format, read_name};
use super::params::read_parameters;
use super::suggest;
use super::yaml::{Node, NodeKind};

const TOP_FIELDS: &[&str] = &[
    "format",
    "name",
    "description",
    "space",
    "parameters",
    "mobile_base",
    "joints",
    "chains",
    "end_effector",
    "task",
];
const BASE_FIELDS: &[&str] = &["home", "wheels", "constraints", "tracking_point"];
const WHEEL_FIELDS: &[&str] = &[
    "kind",
    "position",
    "orientation",
    "radius",
    "offset",
    "home",
    "limits",
];

/// A mechanism file read either way.
// Read once per file and taken apart at once: boxing the mechanism would
// only change every importer's `map(Parsed::Mechanism)`.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Parsed {
    /// Holonomic: chains and closures.
    Mechanism(Box<Mechanism>),
    /// With a `mobile_base`.
    Mobile(Box<MobileRobot>),
}

/// Whether the file's top level has a `mobile_base` field.
pub fn is_mobile(root: &Node) -> bool {
    root.as_map()
        .is_some_and(|m| m.iter().any(|(k, _)| k.text() == Some("mobile_base")))
}

/// Read and check a file of either kind.
pub fn parse_file(source: &str, text: &str) -> Result<Parsed, Diagnostics> {
    parse_file_in(source, text, std::path::Path::new(""))
}

/// [`parse_file`] with the folder that a mechanism's `imports:` are relative to.
pub fn parse_file_in(
    source: &str,
    text: &str,
    dir: &std::path::Path,
) -> Result<Parsed, Diagnostics> {
    match super::yaml::parse_yaml(text) {
        Ok(root) if is_mobile(&root) => lower_mobile(source, &root)
            .map(|r| Parsed::Mobile(Box::new(r)))
            .map_err(|items| Diagnostics::from_items(source, text, items)),
        _ => super::parse_mechanism_in(source, text, dir).map(|m| Parsed::Mechanism(Box::new(m))),
    }
}

/// Checks a file with a `mobile_base`; every problem found is returned.
pub fn lower_mobile(file: &str, root: &Node) -> Result<MobileRobot, Vec<Diagnostic>> {
    let mut ctx = Ctx::new(file);
    let robot = read_robot(&mut ctx, root);
    match robot {
        Some(r) if !ctx.has_errors() => Ok(r),
        _ => {
            if ctx.diags.is_empty() {
                ctx.err(Span::start(), "the mobile robot could not be read", None);
            }
            Err(ctx.diags)
        }
    }
}

fn read_robot(ctx: &mut Ctx, root: &Node) -> Option<MobileRobot> {
    let f = ctx.fields(root, TOP_FIELDS, "a mobile robot")?;
    let has_arm = f.has("joints") || f.has("chains");
    let mut arm = None;
    let mut name = String::new();
    if has_arm {
        // the arm is an ordinary serial mechanism: read by the holonomic front end
        let mut rest = root.clone();
        if let NodeKind::Map(entries) = &mut rest.kind {
            entries.retain(|(k, _)| k.text() != Some("mobile_base"));
        }
        match lower(ctx.file, &rest) {
            Ok(m) => {
                name.clone_from(&m.name);
                arm = Some(m);
            }
            Err(d) => ctx.diags.extend(d),
        }
    } else {
        for required in ["format", "name", "space"] {
            if !f.has(required) && !f.suggested.iter().any(|s| s == required) {
                ctx.err(
                    Span::new(root.span.line, root.span.col, 1),
                    format!("missing required field `{required}`"),
                    Some(
                        "a mobile robot file has `format`, `name`, `space: planar` and `mobile_base`"
                            .to_string(),
                    ),
                );
            }
        }
        if let Some(n) = f.get("format") {
            read_format(ctx, n);
        }
        name = f.get("name").map(|n| read_name(ctx, n)).unwrap_or_default();
    }
    if let Some(n) = f.get("space") {
        if ctx.keyword(n, "space", &["planar", "spatial"]) == Some("spatial") {
            ctx.err(
                n.span,
                "a mobile base moves in the plane",
                Some("write `space: planar`".to_string()),
            );
        }
    }
    let description = f
        .get("description")
        .and_then(|n| ctx.scalar_text(n, "`description`", "a text"));
    // the parameters again, for the expressions of the base (errors in them
    // were reported by the arm's reading already)
    let before = ctx.diags.len();
    read_parameters(ctx, f.get("parameters"));
    if has_arm {
        ctx.diags.truncate(before);
    }
    let base = f.get("mobile_base")?;
    read_base(ctx, base, name, description, arm)
}

fn read_base(
    ctx: &mut Ctx,
    node: &Node,
    name: String,
    description: Option<String>,
    arm: Option<Mechanism>,
) -> Option<MobileRobot> {
    let f = ctx.fields(node, BASE_FIELDS, "`mobile_base`")?;
    let home = match f.get("home") {
        Some(n) => numbers(ctx, n, 3, "`home` of the base", "[x, y, phi]")?,
        None => vec![0.0; 3],
    };
    let mut variables: Vec<Variable> = ["x", "y", "phi"]
        .iter()
        .zip(&home)
        .map(|(n, h)| Variable {
            name: n.to_string(),
            home: *h,
            limits: None,
        })
        .collect();
    let mut wheels = Vec::new();
    if let Some(w) = f.get("wheels") {
        for (wname, key, value) in ctx.named_entries(w, "`wheels`") {
            if let Some(wheel) = read_wheel(ctx, &wname, key, value, &mut variables) {
                wheels.push(wheel);
            }
        }
    }
    let arm_offset = variables.len();
    if let Some(m) = &arm {
        for j in &m.joints {
            if variables.iter().any(|v| v.name == j.name) {
                ctx.err(
                    j.span,
                    format!("joint `{}` has the name of a coordinate of the base", j.name),
                    Some("`x`, `y`, `phi` and the steered and caster wheels name coordinates of θ: rename the joint".to_string()),
                );
            }
            variables.push(Variable {
                name: j.name.clone(),
                home: j.home,
                limits: j.limits,
            });
        }
    }
    let rows = match f.get("constraints") {
        Some(n) => read_rows(ctx, n, &variables),
        None => Vec::new(),
    };
    if wheels.is_empty() && rows.is_empty() && !ctx.has_errors() {
        ctx.err(
            node.span,
            "`mobile_base` has no wheels and no constraints",
            Some(
                "declare `wheels:` (rolling without slipping) or `constraints:` (rows of A(θ))"
                    .to_string(),
            ),
        );
    }
    let tracking_point = match f.get("tracking_point") {
        Some(n) => read_point(ctx, n, &wheels)?,
        None => TrackingPoint {
            frame: PointFrame::Body,
            position: [0.5, 0.0],
        },
    };
    Some(MobileRobot {
        name,
        description,
        source: ctx.file.to_string(),
        variables,
        wheels,
        rows,
        param_values: ctx.defaults.clone(),
        arm,
        arm_offset,
        tracking_point,
    })
}

/// A list of `n` numbers known when generating code.
fn numbers(ctx: &mut Ctx, node: &Node, n: usize, what: &str, form: &str) -> Option<Vec<f64>> {
    let items = ctx.vector(node, n, what, form)?;
    let defaults = ctx.defaults.clone();
    Some(items.iter().map(|e| e.eval(&defaults)).collect())
}

fn read_wheel(
    ctx: &mut Ctx,
    name: &str,
    key: &Node,
    value: &Node,
    variables: &mut Vec<Variable>,
) -> Option<Wheel> {
    if !check_name(ctx, name, key.span, "wheel") {
        return None;
    }
    let context = format!("wheel `{name}`");
    let f = ctx.fields(value, WHEEL_FIELDS, &context)?;
    let Some(kn) = f.get("kind") else {
        ctx.err(
            value.span,
            format!("wheel `{name}` has no `kind`"),
            Some(format!(
                "write `kind:` {}",
                suggest::one_of(&WheelKind::NAMES)
            )),
        );
        return None;
    };
    let kind = match ctx.keyword(kn, "wheel kind", &WheelKind::NAMES)? {
        "fixed" => WheelKind::Fixed,
        "steered" => WheelKind::Steered,
        _ => WheelKind::Caster,
    };
    let position = match f.get("position") {
        Some(n) => numbers(ctx, n, 2, &format!("`position` of {context}"), "[x, y]")?,
        None => {
            ctx.err(
                value.span,
                format!("wheel `{name}` has no `position`"),
                Some("write its centre on the body: `position: [x, y]`".to_string()),
            );
            return None;
        }
    };
    let orientation = match f.get("orientation") {
        Some(n) => ctx.number(n, "`orientation`", true)?,
        None => 0.0,
    };
    let radius = match f.get("radius") {
        Some(n) => {
            let r = ctx.number(n, "`radius`", true)?;
            if r.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                ctx.err(
                    n.span,
                    format!("the radius of wheel `{name}` is {r}: a wheel has a positive radius"),
                    Some("write the radius in metres, such as `radius: 0.05`".to_string()),
                );
                return None;
            }
            r
        }
        None => {
            ctx.err(
                value.span,
                format!("wheel `{name}` has no `radius`"),
                Some("write its radius in metres: `radius: 0.05`".to_string()),
            );
            return None;
        }
    };
    let offset = match (kind, f.get("offset")) {
        (WheelKind::Caster, Some(n)) => {
            let d = ctx.number(n, "`offset`", true)?;
            if d.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                ctx.err(
                    n.span,
                    format!("the offset of caster `{name}` is {d}: a caster trails its steering axis"),
                    Some("write a positive offset, or `kind: steered` for a wheel turned about its centre".to_string()),
                );
                return None;
            }
            d
        }
        (WheelKind::Caster, None) => {
            ctx.err(
                value.span,
                format!("caster `{name}` has no `offset`"),
                Some("write the distance from its steering axis back to the contact point: `offset: 0.03`".to_string()),
            );
            return None;
        }
        (_, Some(n)) => {
            ctx.err(
                f.key("offset").map_or(n.span, |k| k.span),
                format!(
                    "`offset` is for caster wheels; wheel `{name}` is {}",
                    kind.as_str()
                ),
                Some("remove `offset`, or write `kind: caster`".to_string()),
            );
            return None;
        }
        (_, None) => 0.0,
    };
    if kind == WheelKind::Fixed {
        for field in ["home", "limits"] {
            if let Some(k) = f.key(field) {
                ctx.err(
                    k.span,
                    format!(
                        "a fixed wheel has no angle: `{field}` is for steered and caster wheels"
                    ),
                    Some(format!("remove `{field}`, or write `kind: steered`")),
                );
            }
        }
    }
    let variable = if kind == WheelKind::Fixed {
        None
    } else {
        if variables.iter().any(|v| v.name == name) {
            ctx.err(
                key.span,
                format!("wheel `{name}` has the name of a coordinate of the base"),
                Some("its angle is a coordinate of θ named after it: rename the wheel".to_string()),
            );
            return None;
        }
        let home = match f.get("home") {
            Some(n) => ctx.number(n, "`home`", true)?,
            None => 0.0,
        };
        let limits = match f.get("limits") {
            Some(n) => {
                let l = numbers(ctx, n, 2, "`limits`", "[lo, hi]")?;
                Some((l[0], l[1]))
            }
            None => None,
        };
        variables.push(Variable {
            name: name.to_string(),
            home,
            limits,
        });
        Some(variables.len() - 1)
    };
    Some(Wheel {
        name: name.to_string(),
        kind,
        position: [position[0], position[1]],
        orientation,
        radius,
        offset,
        variable,
        span: key.span,
    })
}

/// Rows of A(θ): expressions of the parameters and the coordinates of θ.
fn read_rows(ctx: &mut Ctx, node: &Node, variables: &[Variable]) -> Vec<Vec<Expr>> {
    let Some(items) = node.as_seq() else {
        ctx.err(
            node.span,
            format!(
                "expected a list of rows for `constraints`, got {}",
                node.describe()
            ),
            Some(
                "write `constraints:` then one row per line: `- [-sin(phi), cos(phi), 0]`"
                    .to_string(),
            ),
        );
        return Vec::new();
    };
    let base = ctx.defaults.len();
    let mut slots: Vec<ParamSlot> = ctx.params.clone();
    let mut defaults = ctx.defaults.clone();
    for (k, v) in variables.iter().enumerate() {
        slots.push(ParamSlot {
            name: v.name.clone(),
            value: Some(ParamValue::Scalar(Expr::Param(base + k))),
            line: 0,
        });
        defaults.push(v.home);
    }
    let names: Vec<&str> = variables.iter().map(|v| v.name.as_str()).collect();
    let mut rows = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let Some(entries) = item.as_seq() else {
            ctx.err(
                item.span,
                format!(
                    "expected a list for constraint row {}, got {}",
                    i + 1,
                    item.describe()
                ),
                Some(format!(
                    "write one coefficient per coordinate: `[{}]`",
                    names.join(", ")
                )),
            );
            continue;
        };
        if entries.len() != variables.len() {
            ctx.err(
                item.span,
                format!(
                    "constraint row {} has {} entries, but θ has {} coordinates",
                    i + 1,
                    entries.len(),
                    variables.len()
                ),
                Some(format!(
                    "write one coefficient per coordinate of θ, in order: [{}]",
                    names.join(", ")
                )),
            );
            continue;
        }
        let texts: Vec<Option<String>> = entries
            .iter()
            .map(|e| ctx.scalar_text(e, "a coefficient of A(θ)", "a number or an expression"))
            .collect();
        let deps = ctx.deps.clone();
        let env = Env {
            params: &slots,
            visible: slots.len(),
            deps: &deps,
            var: None,
            defaults: &defaults,
        };
        let mut row = Vec::new();
        let mut errors = Vec::new();
        for (e, text) in entries.iter().zip(texts) {
            let Some(text) = text else {
                errors.push((e, Vec::new()));
                continue;
            };
            match expr::read(&text, &env) {
                Ok(x) => row.push(x),
                Err(errs) => errors.push((e, errs)),
            }
        }
        let ok = errors.is_empty();
        for (e, errs) in errors {
            ctx.expr_errors(e, errs);
        }
        if ok {
            rows.push(row);
        }
    }
    rows
}

fn read_point(ctx: &mut Ctx, node: &Node, wheels: &[Wheel]) -> Option<TrackingPoint> {
    let f = ctx.fields(node, &["frame", "position"], "`tracking_point`")?;
    let frame = match f.get("frame") {
        None => PointFrame::Body,
        Some(n) => {
            let t = ctx.scalar_text(n, "`frame`", "`body` or a steered wheel's name")?;
            if t == "body" {
                PointFrame::Body
            } else {
                match wheels
                    .iter()
                    .position(|w| w.name == t && w.kind == WheelKind::Steered)
                {
                    Some(i) => PointFrame::Wheel(i),
                    None => {
                        let steered: Vec<&str> = wheels
                            .iter()
                            .filter(|w| w.kind == WheelKind::Steered)
                            .map(|w| w.name.as_str())
                            .chain(["body"])
                            .collect();
                        ctx.err(
                            n.span,
                            format!("`{t}` is not `body` or a steered wheel"),
                            Some(format!("the frames are {}", suggest::one_of(&steered))),
                        );
                        return None;
                    }
                }
            }
        }
    };
    let position = match f.get("position") {
        Some(n) => numbers(ctx, n, 2, "`position` of the tracking point", "[x, y]")?,
        None => vec![0.5, 0.0],
    };
    Some(TrackingPoint {
        frame,
        position: [position[0], position[1]],
    })
}
