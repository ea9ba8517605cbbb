//! The checking context shared by the lowering passes, and the readers of field
//! values: mappings with known fields, names, booleans, numbers and vectors.

use std::collections::HashSet;

use crate::model::{Expr, Space};

use super::diagnostic::{Diagnostic, Span};
use super::expr::{self, Env, ExprError, ParamSlot};
use super::suggest;
use super::yaml::{Node, NodeKind};

/// Where a copy of a `repeat` block is being read: the variable and its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Copy {
    pub var: String,
    pub value: f64,
}

impl Copy {
    /// The value as it appears in names (`{i}` → `3`).
    pub fn text(&self) -> String {
        format_number(self.value)
    }
}

/// Integers without a fraction, others as Rust prints them.
pub fn format_number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

/// Problems found so far, and what expressions can refer to.
pub struct Ctx<'a> {
    pub file: &'a str,
    pub diags: Vec<Diagnostic>,
    pub space: Option<Space>,
    pub params: Vec<ParamSlot>,
    pub deps: Vec<Vec<usize>>,
    /// Values of `Mechanism::parameters` (the defaults of runtime ones).
    pub defaults: Vec<f64>,
    /// The `repeat` copy being read, if any.
    pub copy: Option<Copy>,
    /// Positions already reported from a repeat copy: the same mistake in the
    /// other copies is not repeated.
    copy_spans: HashSet<(usize, usize)>,
}

impl<'a> Ctx<'a> {
    pub fn new(file: &'a str) -> Ctx<'a> {
        Ctx {
            file,
            diags: Vec::new(),
            space: None,
            params: Vec::new(),
            deps: Vec::new(),
            defaults: Vec::new(),
            copy: None,
            copy_spans: HashSet::new(),
        }
    }

    pub fn err(&mut self, span: Span, message: impl Into<String>, hint: Option<String>) {
        let mut message = message.into();
        if let Some(c) = &self.copy {
            if !self.copy_spans.insert((span.line, span.col)) {
                return;
            }
            message = format!(
                "{message} (in the repeat copy with {} = {})",
                c.var,
                c.text()
            );
        }
        let d = Diagnostic {
            file: self.file.to_string(),
            span,
            message,
            hint,
        };
        if !self.diags.contains(&d) {
            self.diags.push(d);
        }
    }

    pub fn has_errors(&self) -> bool {
        !self.diags.is_empty()
    }

    /// The environment for an expression outside the parameter list.
    pub fn env(&self) -> Env<'_> {
        Env {
            params: &self.params,
            visible: self.params.len(),
            deps: &self.deps,
            var: self.copy.as_ref().map(|c| (c.var.as_str(), c.value)),
            defaults: &self.defaults,
        }
    }

    /// Reports expression errors, placed inside the scalar's text.
    pub fn expr_errors(&mut self, node: &Node, errors: Vec<ExprError>) {
        for e in errors {
            let span = expr_span(node, e.offset, e.len);
            self.err(span, e.message, e.hint);
        }
    }

    /// An expression (a YAML number is one too). `what` names the field for the
    /// message when the node is not a scalar.
    pub fn expr(&mut self, node: &Node, what: &str) -> Option<Expr> {
        let text = self.scalar_text(node, what, "a number or an expression")?;
        let r = expr::read(&text, &self.env());
        match r {
            Ok(e) => Some(e),
            Err(errs) => {
                self.expr_errors(node, errs);
                None
            }
        }
    }

    /// A number known at compile time. With `allow_runtime`, an expression of
    /// runtime parameters is taken at their default values.
    pub fn number(&mut self, node: &Node, what: &str, allow_runtime: bool) -> Option<f64> {
        if !allow_runtime {
            return self.compile_time(node, what).map(|e| e.eval(&[]));
        }
        self.expr(node, what).map(|e| e.eval(&self.defaults))
    }

    /// An expression known at compile time, compile-time parameters still
    /// named ([`Expr::Named`]).
    pub fn compile_time(&mut self, node: &Node, what: &str) -> Option<Expr> {
        let e = self.expr(node, what)?;
        match e.uses_runtime() {
            false => Some(e),
            true => {
                self.err(
                    node.span,
                    format!("{what} must be a number known when generating code; it uses a runtime parameter"),
                    Some("runtime parameters (`runtime: true`) may appear in chain elements only".to_string()),
                );
                None
            }
        }
    }

    /// The text of a scalar, or an error naming what was expected.
    pub fn scalar_text(&mut self, node: &Node, what: &str, expected: &str) -> Option<String> {
        match &node.kind {
            NodeKind::Scalar(s) if !s.quoted && s.text.is_empty() => {
                self.err(
                    node.span,
                    format!("{what} has no value"),
                    Some(format!("write {expected} after the `:`")),
                );
                None
            }
            NodeKind::Scalar(s) => Some(s.text.clone()),
            _ => {
                self.err(
                    node.span,
                    format!("expected {expected} for {what}, got {}", node.describe()),
                    if expected.contains("number") {
                        Some(
                            "write one number or expression, such as `1.5` or `l1 / 2`".to_string(),
                        )
                    } else {
                        None
                    },
                );
                None
            }
        }
    }

    /// A list of exactly `n` expressions (`[x, y]`).
    pub fn vector(&mut self, node: &Node, n: usize, what: &str, form: &str) -> Option<Vec<Expr>> {
        let items = match node.as_seq() {
            Some(items) => items,
            None => {
                let got = if node.is_empty_value() {
                    "nothing".to_string()
                } else {
                    node.describe()
                };
                self.err(
                    node.span,
                    format!("expected a list of {n} numbers {form} for {what}, got {got}"),
                    Some(format!("write a list in brackets: `{form}`")),
                );
                return None;
            }
        };
        if items.len() != n {
            self.err(
                node.span,
                format!(
                    "expected a list of {n} numbers {form} for {what}, got {} {}",
                    items.len(),
                    plural(items.len(), "number")
                ),
                Some(format!("write {n} numbers: `{form}`")),
            );
            return None;
        }
        let mut out = Vec::new();
        let mut ok = true;
        for it in items {
            match self.expr(it, what) {
                Some(e) => out.push(e),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// `true` or `false`.
    pub fn boolean(&mut self, node: &Node, what: &str) -> Option<bool> {
        match &node.kind {
            NodeKind::Scalar(s) if !s.quoted && s.text == "true" => Some(true),
            NodeKind::Scalar(s) if !s.quoted && s.text == "false" => Some(false),
            NodeKind::Scalar(s) if s.quoted && (s.text == "true" || s.text == "false") => {
                self.err(
                    node.span,
                    format!(
                        "expected `true` or `false` for {what}, got the quoted text `\"{}\"`",
                        s.text
                    ),
                    Some(format!("write {} without quotes", s.text)),
                );
                None
            }
            _ => {
                let hint = match node.text().map(str::to_lowercase).as_deref() {
                    Some("yes" | "on" | "y" | "1" | "true") => Some("write `true`".to_string()),
                    Some("no" | "off" | "n" | "0" | "false") => Some("write `false`".to_string()),
                    _ => Some("booleans are written `true` or `false`".to_string()),
                };
                self.err(
                    node.span,
                    format!(
                        "expected `true` or `false` for {what}, got {}",
                        node.describe()
                    ),
                    hint,
                );
                None
            }
        }
    }

    /// One of a few keywords (`planar`, `spatial`).
    pub fn keyword<'k>(&mut self, node: &Node, what: &str, options: &[&'k str]) -> Option<&'k str> {
        let expected = format!("one of {}", suggest::one_of(options));
        let text = self.scalar_text(node, what, &expected)?;
        if let Some(k) = options.iter().find(|o| **o == text) {
            return Some(k);
        }
        let hint = suggest::did_you_mean(&text, options.iter().copied())
            .unwrap_or_else(|| format!("{what} is {expected}"));
        self.err(node.span, format!("unknown {what}: `{text}`"), Some(hint));
        None
    }

    /// The entries of a mapping whose keys must be among `allowed`: unknown and
    /// duplicate keys are reported (with the nearest valid name), and the first of
    /// each known key is returned.
    pub fn fields<'n>(
        &mut self,
        node: &'n Node,
        allowed: &[&str],
        context: &str,
    ) -> Option<Fields<'n>> {
        let Some(entries) = node.as_map() else {
            let got = if node.is_empty_value() {
                "nothing".to_string()
            } else {
                node.describe()
            };
            self.err(
                node.span,
                format!("expected a mapping for {context}, got {got}"),
                None,
            );
            return None;
        };
        let mut out = Fields {
            entries: Vec::new(),
            suggested: Vec::new(),
        };
        for (k, v) in entries {
            let Some(name) = self.key_text(k, context) else {
                continue;
            };
            if let Some((_, first, _)) = out.entries.iter().find(|(n, _, _)| *n == name) {
                let line = first.span.line;
                self.err(
                    k.span,
                    format!("duplicate field `{name}` in {context}"),
                    Some(format!(
                        "`{name}` is already given at line {line}; keep one of them"
                    )),
                );
                continue;
            }
            if !allowed.contains(&name.as_str()) {
                let near = suggest::nearest(&name, allowed.iter().copied());
                if let Some(n) = near {
                    out.suggested.push(n.to_string());
                }
                let hint = near
                    .map(|n| format!("did you mean `{n}`?"))
                    .unwrap_or_else(|| format!("the fields are {}", suggest::one_of(allowed)));
                self.err(
                    k.span,
                    format!("unknown field `{name}` in {context}"),
                    Some(hint),
                );
                continue;
            }
            out.entries.push((name, k, v));
        }
        Some(out)
    }

    /// A mapping key that must be a plain name.
    pub fn key_text(&mut self, k: &Node, context: &str) -> Option<String> {
        match &k.kind {
            NodeKind::Scalar(s) if !s.text.is_empty() => Some(s.text.clone()),
            _ => {
                self.err(
                    k.span,
                    format!(
                        "expected a name as a key in {context}, got {}",
                        k.describe()
                    ),
                    None,
                );
                None
            }
        }
    }

    /// Name entries of a mapping (`joints:`, `chains:`), with duplicates reported;
    /// the key text is returned raw (placeholders not yet substituted).
    pub fn named_entries<'n>(
        &mut self,
        node: &'n Node,
        context: &str,
    ) -> Vec<(String, &'n Node, &'n Node)> {
        let Some(entries) = node.as_map() else {
            let got = if node.is_empty_value() {
                "nothing".to_string()
            } else {
                node.describe()
            };
            self.err(
                node.span,
                format!("expected a mapping of names for {context}, got {got}"),
                None,
            );
            return Vec::new();
        };
        let mut out = Vec::new();
        for (k, v) in entries {
            if let Some(name) = self.key_text(k, context) {
                out.push((name, k, v));
            }
        }
        out
    }
}

/// Known fields of a mapping, first occurrence of each.
pub struct Fields<'n> {
    pub entries: Vec<(String, &'n Node, &'n Node)>,
    /// Valid names suggested for unknown keys (not reported again as missing).
    pub suggested: Vec<String>,
}

impl<'n> Fields<'n> {
    pub fn get(&self, name: &str) -> Option<&'n Node> {
        self.entries
            .iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, _, v)| *v)
    }

    pub fn key(&self, name: &str) -> Option<&'n Node> {
        self.entries
            .iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, k, _)| *k)
    }

    pub fn has(&self, name: &str) -> bool {
        self.get(name).is_some()
    }
}

/// `1 number`, `2 numbers`.
pub fn plural(n: usize, word: &str) -> String {
    if n == 1 {
        word.to_string()
    } else {
        format!("{word}s")
    }
}

/// The position of characters `offset..offset+len` of a scalar's text.
pub fn expr_span(node: &Node, offset: usize, len: usize) -> Span {
    match node.as_scalar().and_then(|s| s.text_col) {
        Some(col) => Span::new(node.span.line, col + offset, len),
        None => node.span,
    }
}

/// Checks a user-given name (joint, chain, parameter): an identifier that Rust
/// accepts, so that generated code can use it. Returns false (and reports) if not.
pub fn check_name(ctx: &mut Ctx, name: &str, span: Span, what: &str) -> bool {
    if name.contains('{') || name.contains('}') {
        let hint = match &ctx.copy {
            Some(c) => format!(
                "this repeat block's variable is `{}`: write `{{{}}}`",
                c.var, c.var
            ),
            None => "`{i}` in a name is replaced only inside a `repeat` block".to_string(),
        };
        ctx.err(
            span,
            format!("{what} name `{name}` has a placeholder that is not replaced"),
            Some(hint),
        );
        return false;
    }
    if !suggest::is_identifier(name) {
        ctx.err(
            span,
            format!("{what} name `{name}` is not a valid identifier"),
            Some(
                "names are letters, digits and `_`, starting with a letter or `_`, as in `theta1`"
                    .to_string(),
            ),
        );
        return false;
    }
    if suggest::is_rust_keyword(name) {
        ctx.err(
            span,
            format!("{what} name `{name}` is a Rust keyword"),
            Some(format!(
                "names become Rust identifiers in generated code; try `{name}_`"
            )),
        );
        return false;
    }
    true
}

/// `{var}` in a name replaced by the copy's value; other `{...}` are left for
/// [`check_name`] to report.
pub fn substitute(name: &str, copy: Option<&Copy>) -> String {
    match copy {
        Some(c) => name.replace(&format!("{{{}}}", c.var), &c.text()),
        None => name.to_string(),
    }
}

/// Checks that a name in a repeat block carries the block's variable (`{i}`)
/// and no other placeholder; reports and returns false if not.
pub fn placeholder_ok(ctx: &mut Ctx, key: &Node, copy: &Copy, what: &str) -> bool {
    let raw = key.text().unwrap_or("");
    let want = format!("{{{}}}", copy.var);
    let mut rest = raw;
    while let Some(open) = rest.find('{') {
        let after = &rest[open + 1..];
        let Some(close) = after.find('}') else { break };
        let ph = &after[..close];
        if ph != copy.var {
            ctx.err(
                key.span,
                format!("unknown placeholder `{{{ph}}}` in {what} name `{raw}`"),
                Some(format!(
                    "this repeat block's variable is `{}`: write `{want}`",
                    copy.var
                )),
            );
            return false;
        }
        rest = &after[close + 1..];
    }
    if !raw.contains(&want) {
        ctx.err(
            key.span,
            format!("{what} `{raw}` in a repeat block has no `{want}` in its name"),
            Some(format!(
                "every copy would declare `{raw}`: write `{raw}{want}`"
            )),
        );
        return false;
    }
    true
}
