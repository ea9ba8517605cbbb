//! The expression reader: numbers of the format (`l0 / 2`, `deg(15)`, `b[i]`,
//! `"atan2(y, x)"`), hand-written recursive descent, then resolved against the
//! parameters into a [`model::Expr`](crate::model::Expr).
//!
//! Grammar (`^` is right-associative and binds tighter than unary minus, so
//! `-2^2` is −4 and `2^-1` is 0.5):
//!
//! ```text
//! expr  := term (("+" | "-") term)*
//! term  := unary (("*" | "/") unary)*
//! unary := ("-" | "+") unary | power
//! power := atom ("^" unary)?
//! atom  := number | name | name "(" expr ("," expr)* ")" | name "[" expr "]" | "(" expr ")"
//! ```
//!
//! Positions are character offsets into the scalar's text; the caller turns them
//! into columns.

use crate::model::expr::BinOp;
use crate::model::{Expr, Func};

use super::suggest;

/// Deepest nesting of parentheses, calls and unary operators accepted.
pub const MAX_EXPR_DEPTH: usize = 64;

/// Most binary operators in one expression.
pub const MAX_OPERATORS: usize = 256;

/// Most nodes of a resolved expression (runtime parameters are substituted,
/// so expressions can grow).
pub const MAX_NODES: usize = 2_000;

/// Longest expression text accepted, in characters.
pub const MAX_EXPR_LEN: usize = 4096;

pub const FUNCTIONS: &[Func] = &[
    Func::Sqrt,
    Func::Sin,
    Func::Cos,
    Func::Tan,
    Func::Asin,
    Func::Acos,
    Func::Atan2,
    Func::Deg,
];

/// Names that cannot be parameters: the constant and the functions.
pub fn is_reserved(name: &str) -> bool {
    name == "pi" || FUNCTIONS.iter().any(|f| f.name() == name)
}

/// A problem in an expression, at `offset` (characters) into its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExprError {
    pub offset: usize,
    pub len: usize,
    pub message: String,
    pub hint: Option<String>,
    /// For a cycle among parameters: its members (indices into the parameters,
    /// sorted), so that the cycle is reported once.
    pub cycle: Vec<usize>,
}

impl ExprError {
    pub fn new(offset: usize, len: usize, message: impl Into<String>) -> ExprError {
        ExprError {
            offset,
            len: len.max(1),
            message: message.into(),
            hint: None,
            cycle: Vec::new(),
        }
    }

    fn hint(mut self, hint: impl Into<String>) -> ExprError {
        self.hint = Some(hint.into());
        self
    }
}

/// A parsed, not yet resolved, expression.
#[derive(Clone, Debug, PartialEq)]
pub struct Ast {
    pub kind: AstKind,
    pub offset: usize,
    pub len: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub enum AstKind {
    Num(f64),
    Name(String),
    /// `b[i]`: the list's name (at the node's offset) and the index.
    Index(String, Box<Ast>),
    Neg(Box<Ast>),
    Bin(BinOp, Box<Ast>, Box<Ast>),
    /// `f(args)`: the function's name (at the node's offset) and the arguments.
    Call(String, Vec<Ast>),
}

impl Ast {
    /// Every name used (parameters, `pi`, loop variables), with its position.
    pub fn names(&self) -> Vec<(&str, usize, usize)> {
        let mut out = Vec::new();
        self.collect_names(&mut out);
        out
    }

    fn collect_names<'a>(&'a self, out: &mut Vec<(&'a str, usize, usize)>) {
        match &self.kind {
            AstKind::Num(_) => {}
            AstKind::Name(n) => out.push((n, self.offset, self.len)),
            AstKind::Index(n, i) => {
                out.push((n, self.offset, n.chars().count()));
                i.collect_names(out);
            }
            AstKind::Neg(a) => a.collect_names(out),
            AstKind::Bin(_, a, b) => {
                a.collect_names(out);
                b.collect_names(out);
            }
            AstKind::Call(_, args) => args.iter().for_each(|a| a.collect_names(out)),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Sym(char),
}

#[derive(Clone, Debug)]
struct Token {
    tok: Tok,
    offset: usize,
    len: usize,
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(v) => format!("the number `{v}`"),
        Tok::Name(n) => format!("`{n}`"),
        Tok::Sym(c) => format!("`{c}`"),
    }
}

fn lex(text: &str) -> Result<Vec<Token>, ExprError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        if c.is_ascii_digit() || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            if i < chars.len() && chars[i] == '.' {
                i += 1;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    while j < chars.len() && chars[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                } else {
                    return Err(ExprError::new(
                        start,
                        j - start,
                        "malformed number: the exponent has no digits",
                    )
                    .hint("write the exponent in full, as in `1e-3`"));
                }
            }
            let s: String = chars[start..i].iter().collect();
            let v: f64 = match s.parse() {
                Ok(v) => v,
                Err(_) => {
                    return Err(ExprError::new(
                        start,
                        i - start,
                        format!("malformed number `{s}`"),
                    ))
                }
            };
            if !v.is_finite() {
                return Err(ExprError::new(
                    start,
                    i - start,
                    format!("the number `{s}` is too large"),
                ));
            }
            if i < chars.len() && (chars[i].is_ascii_alphabetic() || chars[i] == '_') {
                let mut j = i;
                while j < chars.len() && (chars[j].is_ascii_alphanumeric() || chars[j] == '_') {
                    j += 1;
                }
                let name: String = chars[i..j].iter().collect();
                return Err(ExprError::new(
                    start,
                    j - start,
                    format!("a number followed by a name: `{s}{name}`"),
                )
                .hint(suggest::number_then_name(
                    &s,
                    &name,
                    FUNCTIONS.iter().any(|f| f.name() == name),
                )));
            }
            out.push(Token {
                tok: Tok::Num(v),
                offset: start,
                len: i - start,
            });
        } else if c.is_ascii_alphabetic() || c == '_' {
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            let s: String = chars[start..i].iter().collect();
            out.push(Token {
                tok: Tok::Name(s),
                offset: start,
                len: i - start,
            });
        } else if "+-*/^()[],".contains(c) {
            if c == '*' && chars.get(i + 1) == Some(&'*') {
                return Err(ExprError::new(i, 2, "`**` is not an operator")
                    .hint("write powers with `^`: `x^2`"));
            }
            out.push(Token {
                tok: Tok::Sym(c),
                offset: i,
                len: 1,
            });
            i += 1;
        } else {
            let e = ExprError::new(i, 1, format!("unexpected character `{c}` in an expression"));
            let e = match c {
                '{' | '}' => e.hint("inside an expression the repeat variable is written plainly: `b[i]`, `2 * i`; `{i}` is for names"),
                '=' | '<' | '>' | '!' | '&' | '|' => e.hint("expressions are numbers: `+ - * / ^`, parentheses, functions and parameters"),
                _ => e.hint("expressions use `+ - * / ^`, parentheses, `pi`, functions like `sin(x)` and parameters"),
            };
            return Err(e);
        }
    }
    Ok(out)
}

struct ExprParser {
    toks: Vec<Token>,
    pos: usize,
    /// Length of the text in characters: the position of "the end".
    end: usize,
    /// Binary operators so far (they nest the tree too).
    ops: usize,
}

impl ExprParser {
    fn count_op(&mut self) -> Result<(), ExprError> {
        self.ops += 1;
        if self.ops > MAX_OPERATORS {
            let at = self
                .toks
                .get(self.pos.saturating_sub(1))
                .map_or(0, |t| t.offset);
            return Err(ExprError::new(
                at,
                1,
                format!("expression with more than {MAX_OPERATORS} operators"),
            )
            .hint("split it into parameters"));
        }
        Ok(())
    }

    fn peek(&self) -> Option<&Token> {
        self.toks.get(self.pos)
    }

    fn peek_sym(&self, c: char) -> bool {
        matches!(self.peek(), Some(Token { tok: Tok::Sym(s), .. }) if *s == c)
    }

    fn bump(&mut self) -> Option<Token> {
        let t = self.toks.get(self.pos).cloned();
        if t.is_some() {
            self.pos += 1;
        }
        t
    }

    fn too_deep(&self, at: usize) -> ExprError {
        ExprError::new(
            at,
            1,
            format!("expression nested more than {MAX_EXPR_DEPTH} levels deep"),
        )
        .hint("simplify the expression, or split it into parameters")
    }

    fn expr(&mut self, depth: usize) -> Result<Ast, ExprError> {
        let mut lhs = self.term(depth)?;
        while let Some(op) = self.peek().and_then(|t| match t.tok {
            Tok::Sym('+') => Some(BinOp::Add),
            Tok::Sym('-') => Some(BinOp::Sub),
            _ => None,
        }) {
            self.bump();
            self.count_op()?;
            let rhs = self.term(depth)?;
            lhs = join(op, lhs, rhs);
        }
        Ok(lhs)
    }

    fn term(&mut self, depth: usize) -> Result<Ast, ExprError> {
        let mut lhs = self.unary(depth)?;
        while let Some(op) = self.peek().and_then(|t| match t.tok {
            Tok::Sym('*') => Some(BinOp::Mul),
            Tok::Sym('/') => Some(BinOp::Div),
            _ => None,
        }) {
            self.bump();
            self.count_op()?;
            let rhs = self.unary(depth)?;
            lhs = join(op, lhs, rhs);
        }
        Ok(lhs)
    }

    fn unary(&mut self, depth: usize) -> Result<Ast, ExprError> {
        let at = self.peek().map_or(self.end, |t| t.offset);
        if depth >= MAX_EXPR_DEPTH {
            return Err(self.too_deep(at));
        }
        if self.peek_sym('-') || self.peek_sym('+') {
            let t = self.bump();
            let neg = matches!(
                t,
                Some(Token {
                    tok: Tok::Sym('-'),
                    ..
                })
            );
            let inner = self.unary(depth + 1)?;
            if !neg {
                return Ok(inner);
            }
            let len = (inner.offset + inner.len).saturating_sub(at);
            return Ok(Ast {
                kind: AstKind::Neg(Box::new(inner)),
                offset: at,
                len,
            });
        }
        self.power(depth)
    }

    fn power(&mut self, depth: usize) -> Result<Ast, ExprError> {
        let base = self.atom(depth)?;
        if self.peek_sym('^') {
            self.bump();
            self.count_op()?;
            let exp = self.unary(depth + 1)?;
            return Ok(join(BinOp::Pow, base, exp));
        }
        Ok(base)
    }

    fn expect_close(
        &mut self,
        close: char,
        open_at: usize,
        what: &str,
    ) -> Result<usize, ExprError> {
        match self.bump() {
            Some(Token {
                tok: Tok::Sym(c),
                offset,
                ..
            }) if c == close => Ok(offset),
            Some(t) => Err(ExprError::new(
                t.offset,
                t.len,
                format!(
                    "expected `{close}` to close the {what}, found {}",
                    describe(&t.tok)
                ),
            )),
            None => Err(
                ExprError::new(open_at, 1, format!("this {what} is never closed"))
                    .hint(format!("add a `{close}`")),
            ),
        }
    }

    fn atom(&mut self, depth: usize) -> Result<Ast, ExprError> {
        let Some(t) = self.bump() else {
            return Err(ExprError::new(
                self.end,
                1,
                "the expression ends where a number or a name is expected",
            ));
        };
        match t.tok {
            Tok::Num(v) => Ok(Ast {
                kind: AstKind::Num(v),
                offset: t.offset,
                len: t.len,
            }),
            Tok::Sym('(') => {
                if depth + 1 >= MAX_EXPR_DEPTH {
                    return Err(self.too_deep(t.offset));
                }
                let inner = self.expr(depth + 1)?;
                let close = self.expect_close(')', t.offset, "parenthesis")?;
                Ok(Ast {
                    kind: inner.kind,
                    offset: t.offset,
                    len: close + 1 - t.offset,
                })
            }
            Tok::Name(name) => {
                if self.peek_sym('(') {
                    let open = self.bump().map_or(t.offset, |o| o.offset);
                    if depth + 1 >= MAX_EXPR_DEPTH {
                        return Err(self.too_deep(open));
                    }
                    let mut args = Vec::new();
                    if self.peek_sym(')') {
                        let close = self.bump().map_or(open, |c| c.offset);
                        return Ok(Ast {
                            kind: AstKind::Call(name, args),
                            offset: t.offset,
                            len: close + 1 - t.offset,
                        });
                    }
                    loop {
                        args.push(self.expr(depth + 1)?);
                        if self.peek_sym(',') {
                            self.bump();
                            if args.len() > 8 {
                                return Err(ExprError::new(
                                    t.offset,
                                    t.len,
                                    format!("too many arguments to `{name}`"),
                                ));
                            }
                            continue;
                        }
                        break;
                    }
                    let close = self.expect_close(')', open, "argument list")?;
                    Ok(Ast {
                        kind: AstKind::Call(name, args),
                        offset: t.offset,
                        len: close + 1 - t.offset,
                    })
                } else if self.peek_sym('[') {
                    let open = self.bump().map_or(t.offset, |o| o.offset);
                    if depth + 1 >= MAX_EXPR_DEPTH {
                        return Err(self.too_deep(open));
                    }
                    let index = self.expr(depth + 1)?;
                    let close = self.expect_close(']', open, "index")?;
                    Ok(Ast {
                        kind: AstKind::Index(name, Box::new(index)),
                        offset: t.offset,
                        len: close + 1 - t.offset,
                    })
                } else {
                    Ok(Ast {
                        kind: AstKind::Name(name),
                        offset: t.offset,
                        len: t.len,
                    })
                }
            }
            Tok::Sym(c) => {
                let e = ExprError::new(
                    t.offset,
                    1,
                    format!("expected a number, a name or `(`, found `{c}`"),
                );
                Err(match c {
                    ',' => e.hint("a comma only separates function arguments: `atan2(y, x)`"),
                    ')' | ']' => e.hint("something is missing before it"),
                    '*' | '/' | '^' => {
                        e.hint("a number or a name is missing between the two operators")
                    }
                    _ => e,
                })
            }
        }
    }
}

fn join(op: BinOp, a: Ast, b: Ast) -> Ast {
    let offset = a.offset;
    let len = (b.offset + b.len).saturating_sub(offset);
    Ast {
        kind: AstKind::Bin(op, Box::new(a), Box::new(b)),
        offset,
        len,
    }
}

/// Parses an expression (the whole text).
pub fn parse_expr(text: &str) -> Result<Ast, ExprError> {
    let end = text.chars().count();
    if end > MAX_EXPR_LEN {
        return Err(ExprError::new(
            0,
            1,
            format!("expression longer than {MAX_EXPR_LEN} characters"),
        ));
    }
    let toks = lex(text)?;
    if toks.is_empty() {
        return Err(ExprError::new(
            0,
            1,
            "expected a number or an expression, found nothing",
        ));
    }
    let mut p = ExprParser {
        toks,
        pos: 0,
        end,
        ops: 0,
    };
    let ast = p.expr(0)?;
    if let Some(t) = p.peek() {
        let e = ExprError::new(
            t.offset,
            t.len,
            format!(
                "unexpected {} after a complete expression",
                describe(&t.tok)
            ),
        );
        return Err(match t.tok {
            Tok::Sym(')') | Tok::Sym(']') => e.hint("there is no matching opening bracket"),
            Tok::Sym(',') => e.hint(
                "in a YAML list, quote an expression that contains a comma: `[\"atan2(y, x)\", 0]`",
            ),
            _ => e.hint("an operator is missing here, e.g. `*`"),
        });
    }
    Ok(ast)
}

// ---------------------------------------------------------------------------
// Resolution

/// The value a parameter name stands for.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// A compile-time parameter ([`Expr::Named`]), or a formula of runtime
    /// parameters.
    Scalar(Expr),
    /// A list parameter, read as `b[i]` counting from 1: one [`Expr::Named`]
    /// per element.
    List(Vec<Expr>),
}

/// A parameter as the resolver sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamSlot {
    pub name: String,
    /// `None` while undefined, or when its own definition was in error (uses of it
    /// are then not reported again).
    pub value: Option<ParamValue>,
    pub line: usize,
}

/// What names mean where an expression is read.
pub struct Env<'a> {
    /// Every parameter of the file, in file order.
    pub params: &'a [ParamSlot],
    /// `params[..visible]` are defined above this expression.
    pub visible: usize,
    /// Names each parameter's definition uses (indices into `params`), for the
    /// cycle message.
    pub deps: &'a [Vec<usize>],
    /// The loop variable of a `repeat` block and its value.
    pub var: Option<(&'a str, f64)>,
    /// Default values of the runtime parameters, by `Expr::Param` index.
    pub defaults: &'a [f64],
}

impl Env<'_> {
    fn find(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    fn candidates(&self) -> Vec<&str> {
        let mut c: Vec<&str> = self.params[..self.visible.min(self.params.len())]
            .iter()
            .map(|p| p.name.as_str())
            .collect();
        c.push("pi");
        if let Some((v, _)) = self.var {
            c.push(v);
        }
        c
    }

    /// `a -> b -> a` when `from` reaches `to` through the definitions.
    fn path(&self, from: usize, to: usize) -> Option<Vec<usize>> {
        let mut seen = vec![false; self.params.len()];
        let mut stack = vec![(from, vec![from])];
        while let Some((at, path)) = stack.pop() {
            if at == to {
                return Some(path);
            }
            if seen.get(at).copied().unwrap_or(true) {
                continue;
            }
            seen[at] = true;
            for &n in self.deps.get(at).map_or(&[][..], |v| v.as_slice()) {
                let mut p = path.clone();
                p.push(n);
                stack.push((n, p));
            }
        }
        None
    }

    fn later_error(&self, name: &str, idx: usize, offset: usize, len: usize) -> ExprError {
        let here = self.visible;
        let Some(cur) = self.params.get(here) else {
            return ExprError::new(offset, len, format!("undefined parameter `{name}`"));
        };
        if idx == here {
            return ExprError::new(offset, len, format!("parameter `{name}` refers to itself"))
                .hint("a parameter is defined by numbers and the parameters above it");
        }
        if let Some(path) = self.path(idx, here) {
            let mut names: Vec<&str> = vec![cur.name.as_str()];
            names.extend(
                path.iter()
                    .filter_map(|&i| self.params.get(i).map(|p| p.name.as_str())),
            );
            let mut members: Vec<usize> = path.clone();
            members.push(here);
            members.sort_unstable();
            members.dedup();
            let mut e = ExprError::new(
                offset,
                len,
                format!("cycle among parameters: {}", names.join(" -> ")),
            )
            .hint("a parameter is defined by numbers and the parameters above it; break the cycle");
            e.cycle = members;
            return e;
        }
        let line = self.params.get(idx).map_or(0, |p| p.line);
        ExprError::new(
            offset,
            len,
            format!(
                "parameter `{}` refers to `{name}`, defined later (line {line})",
                cur.name
            ),
        )
        .hint(format!("move `{name}` above `{}`", cur.name))
    }
}

/// Result of resolving: the expression, or the errors found (all of them; none
/// when the expression uses a parameter whose own definition was in error).
pub fn resolve(ast: &Ast, env: &Env) -> Result<Expr, Vec<ExprError>> {
    let mut errors = Vec::new();
    let e = resolve_node(ast, env, &mut errors);
    match e {
        Some(e) if errors.is_empty() => {
            if e.as_const().is_none() && too_big(&e, &mut 0, 0) {
                return Err(vec![ExprError::new(
                    ast.offset,
                    ast.len,
                    format!("this expression grows past {MAX_NODES} terms once runtime parameters are substituted"),
                )
                .hint("define fewer parameters in terms of runtime parameters, or make some of them compile-time")]);
            }
            if e.as_const().is_none() {
                let v = e.eval(env.defaults);
                if !v.is_finite() {
                    return Err(vec![ExprError::new(
                        ast.offset,
                        ast.len,
                        format!("with the runtime parameters at their default values this is not a finite number ({v})"),
                    )]);
                }
            }
            Ok(e)
        }
        // no errors: a parameter used here was itself in error, and reported
        _ => Err(errors),
    }
}

/// Parse and resolve in one go.
pub fn read(text: &str, env: &Env) -> Result<Expr, Vec<ExprError>> {
    let ast = parse_expr(text).map_err(|e| vec![e])?;
    resolve(&ast, env)
}

/// More than [`MAX_NODES`] nodes, or deeper than twice [`MAX_OPERATORS`]: the walk
/// stops as soon as either is exceeded.
fn too_big(e: &Expr, count: &mut usize, depth: usize) -> bool {
    *count += 1;
    if *count > MAX_NODES || depth > 2 * MAX_OPERATORS {
        return true;
    }
    match e {
        Expr::Num(_) | Expr::Param(_) | Expr::Named(..) => false,
        Expr::Neg(a) => too_big(a, count, depth + 1),
        Expr::Bin(_, a, b) => too_big(a, count, depth + 1) || too_big(b, count, depth + 1),
        Expr::Call(_, args) => args.iter().any(|a| too_big(a, count, depth + 1)),
    }
}

fn not_finite(ast: &Ast, why: String) -> ExprError {
    ExprError::new(
        ast.offset,
        ast.len,
        format!("this does not evaluate to a finite number: {why}"),
    )
    .hint("every number of a mechanism file must be finite; check the operands")
}

fn resolve_node(ast: &Ast, env: &Env, errors: &mut Vec<ExprError>) -> Option<Expr> {
    match &ast.kind {
        AstKind::Num(v) => Some(Expr::Num(*v)),
        AstKind::Name(name) => resolve_name(name, ast, env, errors),
        AstKind::Index(name, index) => {
            let idx = resolve_node(index, env, errors);
            let slot = lookup(name, ast.offset, name.chars().count(), env, errors)?;
            let values = match slot {
                ParamValue::List(v) => v,
                ParamValue::Scalar(_) => {
                    errors.push(
                        ExprError::new(
                            ast.offset,
                            name.chars().count(),
                            format!("`{name}` is a single number, not a list"),
                        )
                        .hint(format!("write `{name}` without an index")),
                    );
                    return None;
                }
            };
            let Some(k) = idx.as_ref().and_then(Expr::as_const) else {
                if idx.is_some() {
                    errors.push(ExprError::new(
                        index.offset,
                        index.len,
                        "a list index must not depend on runtime parameters",
                    ));
                }
                return None;
            };
            if k.fract() != 0.0 || k < 1.0 || k > values.len() as f64 {
                let msg = if k.fract() != 0.0 {
                    format!("list index {k} is not a whole number")
                } else {
                    format!(
                        "list index {k} is out of range: `{name}` has {} elements, counted from 1",
                        values.len()
                    )
                };
                errors.push(
                    ExprError::new(index.offset, index.len, msg)
                        .hint(format!("`{name}[1]` to `{name}[{}]` exist", values.len())),
                );
                return None;
            }
            values.get(k as usize - 1).cloned()
        }
        AstKind::Neg(a) => {
            let a = resolve_node(a, env, errors)?;
            Some(match a {
                Expr::Num(v) => Expr::Num(-v),
                other => Expr::Neg(Box::new(other)),
            })
        }
        AstKind::Bin(op, a, b) => {
            let ra = resolve_node(a, env, errors);
            let rb = resolve_node(b, env, errors);
            let (ra, rb) = (ra?, rb?);
            match (ra.as_const(), rb.as_const()) {
                (Some(x), Some(y)) => {
                    let v = op.apply(x, y);
                    if !v.is_finite() {
                        let why = match op {
                            BinOp::Div if y == 0.0 => "division by zero".to_string(),
                            BinOp::Pow if x < 0.0 && y.fract() != 0.0 => {
                                format!("a negative number ({x}) to a fractional power ({y})")
                            }
                            BinOp::Pow if x == 0.0 && y < 0.0 => {
                                "zero to a negative power".to_string()
                            }
                            _ => format!("the result overflows ({v})"),
                        };
                        errors.push(not_finite(ast, why));
                        return None;
                    }
                    // literals fold; a compile-time parameter stays named
                    match (&ra, &rb) {
                        (Expr::Num(_), Expr::Num(_)) => Some(Expr::Num(v)),
                        _ => Some(Expr::Bin(*op, Box::new(ra), Box::new(rb))),
                    }
                }
                _ => Some(Expr::Bin(*op, Box::new(ra), Box::new(rb))),
            }
        }
        AstKind::Call(name, args) => {
            let name_len = name.chars().count();
            let Some(f) = FUNCTIONS.iter().copied().find(|f| f.name() == name) else {
                let mut e =
                    ExprError::new(ast.offset, name_len, format!("unknown function `{name}`"));
                if name == "pi"
                    || env.find(name).is_some()
                    || env.var.is_some_and(|(v, _)| v == name)
                {
                    e.message = format!("`{name}` is a number, not a function");
                    e.hint = Some(format!("write `{name} * (...)` to multiply"));
                } else if let Some(h) =
                    suggest::did_you_mean(name, FUNCTIONS.iter().map(|f| f.name()))
                {
                    e.hint = Some(h);
                } else {
                    e.hint = Some(format!(
                        "the functions are {}",
                        suggest::one_of(&FUNCTIONS.iter().map(|f| f.name()).collect::<Vec<_>>())
                    ));
                }
                errors.push(e);
                args.iter().for_each(|a| {
                    resolve_node(a, env, errors);
                });
                return None;
            };
            if args.len() != f.arity() {
                let form = if f == Func::Atan2 {
                    "`atan2(y, x)`".to_string()
                } else {
                    format!("`{}(x)`", f.name())
                };
                errors.push(
                    ExprError::new(
                        ast.offset,
                        ast.len,
                        format!(
                            "`{}` takes {} argument{}, got {}",
                            f.name(),
                            f.arity(),
                            if f.arity() == 1 { "" } else { "s" },
                            args.len()
                        ),
                    )
                    .hint(format!("write {form}")),
                );
                return None;
            }
            let mut vals = Vec::new();
            let mut ok = true;
            for a in args {
                match resolve_node(a, env, errors) {
                    Some(e) => vals.push(e),
                    None => ok = false,
                }
            }
            if !ok {
                return None;
            }
            let consts: Option<Vec<f64>> = vals.iter().map(Expr::as_const).collect();
            match consts {
                Some(c) => {
                    let v = f.apply(&c);
                    if !v.is_finite() {
                        let x = c.first().copied().unwrap_or(0.0);
                        let why = match f {
                            Func::Sqrt if x < 0.0 => format!("`sqrt` of a negative number ({x})"),
                            Func::Asin | Func::Acos if x.abs() > 1.0 => {
                                format!("`{}` of {x}, outside [-1, 1]", f.name())
                            }
                            _ => format!("`{}` gives {v}", f.name()),
                        };
                        errors.push(not_finite(ast, why));
                        return None;
                    }
                    if vals.iter().all(|e| matches!(e, Expr::Num(_))) {
                        Some(Expr::Num(v))
                    } else {
                        Some(Expr::Call(f, vals))
                    }
                }
                None => Some(Expr::Call(f, vals)),
            }
        }
    }
}

fn lookup<'e>(
    name: &str,
    offset: usize,
    len: usize,
    env: &'e Env,
    errors: &mut Vec<ExprError>,
) -> Option<&'e ParamValue> {
    match env.find(name) {
        Some(i) if i < env.visible => match env.params.get(i).and_then(|p| p.value.as_ref()) {
            Some(v) => Some(v),
            // its definition was in error: already reported
            None => None,
        },
        Some(i) => {
            errors.push(env.later_error(name, i, offset, len));
            None
        }
        None => {
            let mut e = ExprError::new(offset, len, format!("undefined parameter `{name}`"));
            if let Some(h) = suggest::did_you_mean(name, env.candidates()) {
                e.hint = Some(h);
            } else if env.var.is_none() && name.len() == 1 {
                e.hint = Some(
                    "a loop variable such as `i` exists only inside a `repeat` block".to_string(),
                );
            } else {
                e.hint = Some("define it under `parameters:`, above its first use".to_string());
            }
            errors.push(e);
            None
        }
    }
}

fn resolve_name(name: &str, ast: &Ast, env: &Env, errors: &mut Vec<ExprError>) -> Option<Expr> {
    if let Some((v, value)) = env.var {
        if v == name {
            return Some(Expr::Num(value));
        }
    }
    if name == "pi" {
        return Some(Expr::Num(std::f64::consts::PI));
    }
    if FUNCTIONS.iter().any(|f| f.name() == name) {
        errors.push(
            ExprError::new(
                ast.offset,
                ast.len,
                format!("`{name}` is a function; call it with an argument"),
            )
            .hint(format!("write `{name}(x)`")),
        );
        return None;
    }
    match lookup(name, ast.offset, ast.len, env, errors)? {
        ParamValue::Scalar(e) => Some(e.clone()),
        ParamValue::List(v) => {
            errors.push(
                ExprError::new(
                    ast.offset,
                    ast.len,
                    format!(
                        "`{name}` is a list of {} numbers; pick one with an index",
                        v.len()
                    ),
                )
                .hint(format!(
                    "write `{name}[i]` inside a repeat block, or `{name}[1]`"
                )),
            );
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env_eval(
        text: &str,
        params: &[ParamSlot],
        var: Option<(&str, f64)>,
    ) -> Result<Expr, Vec<ExprError>> {
        let deps = vec![Vec::new(); params.len()];
        let env = Env {
            params,
            visible: params.len(),
            deps: &deps,
            var,
            defaults: &[],
        };
        read(text, &env)
    }

    fn val(text: &str) -> f64 {
        match env_eval(text, &[], None) {
            Ok(Expr::Num(v)) => v,
            other => panic!("{text}: {other:?}"),
        }
    }

    fn err(text: &str) -> ExprError {
        match env_eval(text, &[], None) {
            Err(mut e) => e.remove(0),
            Ok(v) => panic!("{text} gave {v:?}"),
        }
    }

    #[test]
    fn numbers() {
        assert_eq!(val("1"), 1.0);
        assert_eq!(val("1.5"), 1.5);
        assert_eq!(val("1e-3"), 1e-3);
        assert_eq!(val(".5"), 0.5);
        assert_eq!(val("2.5E2"), 250.0);
        assert_eq!(val("  7  "), 7.0);
    }

    #[test]
    fn precedence_and_associativity() {
        assert_eq!(val("1 + 2 * 3"), 7.0);
        assert_eq!(val("(1 + 2) * 3"), 9.0);
        assert_eq!(val("-2^2"), -4.0);
        assert_eq!(val("2^-1"), 0.5);
        assert_eq!(val("2^3^2"), 512.0);
        assert_eq!(val("8 / 2 / 2"), 2.0);
        assert_eq!(val("1 - 2 - 3"), -4.0);
        assert_eq!(val("--3"), 3.0);
        assert_eq!(val("+3"), 3.0);
        assert_eq!(val("2 * -3"), -6.0);
    }

    #[test]
    fn functions_and_pi() {
        assert!((val("pi") - std::f64::consts::PI).abs() < 1e-15);
        assert!((val("deg(180)") - std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(val("sqrt(16)"), 4.0);
        assert!((val("atan2(1, 1)") - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert!((val("cos(0) + sin(0) + tan(0) + asin(0) + acos(1)") - 1.0).abs() < 1e-15);
    }

    #[test]
    fn parameters_lists_and_loop_variable() {
        let params = vec![
            ParamSlot {
                name: "l1".into(),
                value: Some(ParamValue::Scalar(Expr::Named(0, 1.2))),
                line: 1,
            },
            ParamSlot {
                name: "b".into(),
                value: Some(ParamValue::List(
                    [10.0, 20.0, 30.0]
                        .iter()
                        .enumerate()
                        .map(|(k, &v)| Expr::Named(1 + k, v))
                        .collect(),
                )),
                line: 2,
            },
        ];
        let value = |text: &str, var| env_eval(text, &params, var).map(|e| e.as_const());
        // compile-time parameters stay named, with their value
        assert_eq!(
            env_eval("l1 * 2", &params, None),
            Ok(Expr::Bin(
                BinOp::Mul,
                Box::new(Expr::Named(0, 1.2)),
                Box::new(Expr::Num(2.0))
            ))
        );
        assert_eq!(value("l1 * 2", None), Ok(Some(2.4)));
        assert_eq!(value("b[i] + i", Some(("i", 2.0))), Ok(Some(22.0)));
        assert_eq!(env_eval("b[1]", &params, None), Ok(Expr::Named(1, 10.0)));
        let e = env_eval("b[4]", &params, None).unwrap_err();
        assert!(e[0].message.contains("out of range"), "{e:?}");
        assert_eq!((e[0].offset, e[0].len), (2, 1));
        let e = env_eval("b", &params, None).unwrap_err();
        assert!(e[0].message.contains("list"));
        let e = env_eval("l1[1]", &params, None).unwrap_err();
        assert!(e[0].message.contains("not a list"));
        let e = env_eval("l2 + l1", &params, None).unwrap_err();
        assert_eq!(e[0].message, "undefined parameter `l2`");
        assert_eq!(e[0].hint.as_deref(), Some("did you mean `l1`?"));
    }

    #[test]
    fn runtime_parameters_stay_symbolic() {
        let params = vec![ParamSlot {
            name: "k".into(),
            value: Some(ParamValue::Scalar(Expr::Param(0))),
            line: 1,
        }];
        let deps = vec![Vec::new()];
        let env = Env {
            params: &params,
            visible: 1,
            deps: &deps,
            var: None,
            defaults: &[2.0],
        };
        let e = read("k * (1 + 1)", &env).unwrap();
        assert_eq!(
            e,
            Expr::Bin(
                BinOp::Mul,
                Box::new(Expr::Param(0)),
                Box::new(Expr::Num(2.0))
            )
        );
        assert_eq!(e.eval(&[3.0]), 6.0);
        let e = read("1 / (k - 2)", &env).unwrap_err();
        assert!(e[0].message.contains("default values"));
    }

    #[test]
    fn errors_point_inside_the_text() {
        let e = err("1 + * 2");
        assert_eq!((e.offset, e.len), (4, 1));
        let e = err("(1 + 2");
        assert_eq!(e.offset, 0);
        assert!(e.message.contains("never closed"));
        let e = err("1 2");
        assert_eq!(e.offset, 2);
        let e = err("2pi");
        assert!(e.hint.unwrap().contains("2 * pi"));
        let e = err("sine(1)");
        assert_eq!(e.hint.as_deref(), Some("did you mean `sin`?"));
        let e = err("atan2(1)");
        assert!(e.message.contains("takes 2 arguments"));
        let e = err("1e");
        assert!(e.message.contains("exponent"));
        let e = err("");
        assert!(e.message.contains("nothing"));
        let e = err("2 ** 3");
        assert_eq!(e.offset, 2);
        let e = err("b[{i}]");
        assert_eq!(e.offset, 2);
        let e = err("x = 1");
        assert_eq!(e.offset, 2);
    }

    #[test]
    fn non_finite_values_are_errors() {
        let e = err("1 + 1/0");
        assert_eq!((e.offset, e.len), (4, 3));
        assert!(e.message.contains("division by zero"));
        assert!(err("sqrt(-1)").message.contains("negative"));
        assert!(err("acos(2)").message.contains("outside [-1, 1]"));
        assert!(err("10^400").message.contains("overflows"));
        assert!(err("1e400").message.contains("too large"));
    }

    #[test]
    fn nesting_is_capped() {
        let deep = format!("{}1{}", "(".repeat(1000), ")".repeat(1000));
        assert!(err(&deep).message.contains("nested"));
        let deep = "-".repeat(1000) + "1";
        assert!(err(&deep).message.contains("nested"));
        let deep = "2^".repeat(1000) + "1";
        assert!(err(&deep).message.contains("nested"));
        assert_eq!(val(&format!("{}1{}", "(".repeat(40), ")".repeat(40))), 1.0);
    }

    #[test]
    fn cycles_and_later_definitions() {
        let params = vec![
            ParamSlot {
                name: "a".into(),
                value: None,
                line: 1,
            },
            ParamSlot {
                name: "b".into(),
                value: None,
                line: 2,
            },
            ParamSlot {
                name: "c".into(),
                value: None,
                line: 3,
            },
        ];
        // a: b + 1, b: a, c: 1
        let deps = vec![vec![1], vec![0], vec![]];
        let env = Env {
            params: &params,
            visible: 0,
            deps: &deps,
            var: None,
            defaults: &[],
        };
        let e = read("b + 1", &env).unwrap_err();
        assert_eq!(e[0].message, "cycle among parameters: a -> b -> a");
        // a: c
        let deps = vec![vec![2], vec![], vec![]];
        let env = Env {
            params: &params,
            visible: 0,
            deps: &deps,
            var: None,
            defaults: &[],
        };
        let e = read("c", &env).unwrap_err();
        assert_eq!(
            e[0].message,
            "parameter `a` refers to `c`, defined later (line 3)"
        );
        let e = read("a", &env).unwrap_err();
        assert_eq!(e[0].message, "parameter `a` refers to itself");
    }
}
