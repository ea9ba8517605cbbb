//! `--set NAME=VALUE` of `eval` and `draw`: the value is an expression of the
//! format's language (`pi/2`, `deg(30)`, `l1 / 2` with the file's scalar
//! parameters), read by the front end's expression reader. A bad expression
//! is shown with a caret under the problem; a value outside the joint's
//! `limits` is accepted with a warning.

use mechgen::model::{Mechanism, Parameter};
use mechgen::{Diagnostic, Diagnostics, Span};

/// What `--set` can name: a joint (or a coordinate of a wheeled robot), with
/// its limits.
pub struct Coordinate<'a> {
    pub name: &'a str,
    pub limits: Option<(f64, f64)>,
}

/// One `--set`: the joint, its value, and a warning for the user if any.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    pub joint: usize,
    pub value: f64,
    pub warning: Option<String>,
}

/// Where the messages about a `--set` point: the argument, as a one-line
/// source named `--set`.
const SOURCE: &str = "--set";

fn positioned(arg: &str, col: usize, len: usize, message: String, hint: Option<String>) -> String {
    let mut d = Diagnostic::new(SOURCE, Span::new(1, col, len), message);
    d.hint = hint;
    let shown = Diagnostics::from_items(SOURCE, arg, vec![d]).to_string();
    // the caller prefixes `error: `; the count line says nothing for one value
    let shown = shown.strip_prefix("error: ").unwrap_or(&shown);
    shown
        .trim_end()
        .trim_end_matches("error: 1 problem in --set")
        .trim_end()
        .to_string()
}

/// Reads `NAME=VALUE` against the joints and the parameters of `m`.
pub fn read_setting(m: &Mechanism, arg: &str) -> Result<Setting, String> {
    if let Some((name, _)) = arg.split_once('=') {
        if let Some(c) = m.coupled.iter().find(|c| c.name == name.trim()) {
            return Err(format!(
                "--set {arg}: `{}` is a coupled joint (`mimic`); its value follows `{}`: set that one",
                c.name, m.joints[c.master].name
            ));
        }
    }
    let joints: Vec<Coordinate> = m
        .joints
        .iter()
        .map(|j| Coordinate {
            name: &j.name,
            limits: j.limits,
        })
        .collect();
    read_setting_over(&joints, "joint", &m.parameters, arg)
}

/// Reads `NAME=VALUE` against `coordinates` (called `what` in messages:
/// "joint", "coordinate") with the values over `parameters`.
pub fn read_setting_over(
    coordinates: &[Coordinate],
    what: &str,
    parameters: &[Parameter],
    arg: &str,
) -> Result<Setting, String> {
    let Some((name, value)) = arg.split_once('=') else {
        return Err(format!(
            "--set {arg}: expected NAME=VALUE (a {what} and a number or expression)"
        ));
    };
    let joint = coordinates
        .iter()
        .position(|j| j.name == name.trim())
        .ok_or_else(|| {
            let names: Vec<&str> = coordinates.iter().map(|j| j.name).collect();
            let near = mechgen::did_you_mean(name.trim(), names.iter().copied())
                .map(|h| format!(" ({h})"))
                .unwrap_or_default();
            format!(
                "--set {arg}: no {what} `{}`{near}; the {what}s are {}",
                name.trim(),
                names.join(", ")
            )
        })?;
    // columns in `arg`: the value starts after `NAME=` (and its blanks)
    let start =
        name.chars().count() + 1 + (value.chars().count() - value.trim_start().chars().count());
    let text = value.trim();
    let v = mechgen::read_value_over(parameters, text)
        .map_err(|e| positioned(arg, start + e.offset + 1, e.len, e.message, e.hint))?;
    if !v.is_finite() {
        return Err(positioned(
            arg,
            start + 1,
            text.chars().count(),
            format!("the value of `{}` must be finite, got {v}", name.trim()),
            None,
        ));
    }
    let j = &coordinates[joint];
    let warning = j.limits.and_then(|(lo, hi)| {
        (v < lo || v > hi).then(|| {
            format!(
                "--set {arg}: {v} is outside the limits [{lo}, {hi}] of `{}`; evaluated anyway",
                j.name
            )
        })
    });
    Ok(Setting {
        joint,
        value: v,
        warning,
    })
}

/// `(joint, value)` pairs of `written` renumbered to the joints of
/// `reduced` (the prepared mechanism, some joints locked), or the locked
/// joint that was set.
pub fn renumbered(
    written: &Mechanism,
    reduced: &Mechanism,
    sets: &[(usize, f64)],
) -> Result<Vec<(usize, f64)>, String> {
    sets.iter()
        .map(|&(i, v)| {
            let name = &written.joints[i].name;
            match reduced.joints.iter().position(|j| &j.name == name) {
                Some(k) => Ok((k, v)),
                None => Err(format!(
                    "joint `{name}` is locked at its home value: it only drives an idle motion (see `mechgen check`)"
                )),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn four_bar() -> Mechanism {
        let text = mechgen_test_support::yaml_source("four_bar");
        mechgen::parse_mechanism("four_bar.yaml", &text).unwrap()
    }

    #[test]
    fn expressions_of_the_format() {
        let m = four_bar();
        let v = |arg: &str| read_setting(&m, arg).unwrap().value;
        assert_eq!(v("theta1=1.25"), 1.25);
        assert!((v("theta1=pi/2") - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((v("theta1 = deg(90)") - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        // parameters of the file: l1 = 1.2, l3 = 0.6
        assert!((v("theta1=l1 + l3") - 1.8).abs() < 1e-15);
        assert_eq!(read_setting(&m, "theta2=2").unwrap().joint, 1);
    }

    #[test]
    fn a_bad_expression_is_shown_where_it_is_wrong() {
        let m = four_bar();
        let e = read_setting(&m, "theta1=pi/2x").unwrap_err();
        assert!(e.starts_with("a number followed by a name: `2x`"), "{e}");
        assert!(e.contains("--> --set:1:11"), "{e}");
        assert!(e.contains("1 | theta1=pi/2x\n  |           ^^"), "{e}");
        let e = read_setting(&m, "theta1=l9").unwrap_err();
        assert!(e.contains("--> --set:1:8"), "{e}");
        assert!(read_setting(&m, "theta1=1/0")
            .unwrap_err()
            .contains("finite"));
        let e = read_setting(&m, "theta=1").unwrap_err();
        assert!(e.contains("no joint `theta`"), "{e}");
    }

    #[test]
    fn outside_the_limits_is_a_warning() {
        let m = four_bar();
        // theta1 has limits [0.72, 2.27]
        let s = read_setting(&m, "theta1=deg(30)").unwrap();
        let w = s.warning.expect("a warning");
        assert!(
            w.contains("outside the limits [0.72, 2.27] of `theta1`"),
            "{w}"
        );
        assert_eq!(read_setting(&m, "theta1=1.5").unwrap().warning, None);
        // no limits, no warning
        assert_eq!(read_setting(&m, "theta2=100").unwrap().warning, None);
    }
}
