//! Parameters as named constants of the generated module (`pub mod consts`),
//! so that a reviewer can trace every number of a function body to the file
//! and a parameter change is a change of the constant lines only.
//!
//! - A compile-time parameter is `pub const L1: f64 = 1.2;` (its name in upper
//!   case; the elements of a list parameter `b` are `B_1`, `B_2`, …), with its
//!   definition as a comment when it is not a plain number.
//! - A value the IR derives from parameters (`l3 + l4`, `rb * cos(b[1])`, the
//!   normalised axis of a joint, the entries of a constant rotation) is one
//!   constant holding the computed literal, with its expression (or, when
//!   that is long, the parameters it depends on) as a comment. Its name is the
//!   parameters it depends on and 8 hex digits of a hash of its expression:
//!   `L3_L4_1C9E02A4`. Both depend on the expression and the parameter names
//!   only, so neither an edit elsewhere in the file nor a value change renames
//!   a constant.
//!
//! Only the derived constants that a function body refers to are emitted;
//! every compile-time parameter is.

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet, HashMap};

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use crate::ir::graph::{ConstDef, Graph, NamedConst};
use crate::ir::Op;
use crate::model::{Expr, Mechanism};

/// Longest expression written out in a comment; longer ones list their parameters.
const COMMENT_BUDGET: usize = 72;

/// Derived constants named by a function body so far, collected while the
/// module is emitted (name → value and comment).
#[derive(Debug, Default)]
pub struct Constants {
    /// Names of `Mechanism::parameters`, by index (`b[1]` for list elements).
    params: Vec<String>,
    /// Names of the joints, for the constants at `HOME` ([`ConstDef::Home`]).
    joints: Vec<String>,
    /// Names of the coupled joints' multipliers and offsets
    /// ([`ConstDef::Coupling`]): `RIGHT_MULTIPLIER`, `RIGHT_OFFSET`.
    coupled: Vec<[String; 2]>,
    /// The coupled joints' names, as in the file.
    coupled_names: Vec<String>,
    /// Which of them are runtime parameters (never constants).
    runtime: Vec<bool>,
    /// Which of them hold a joint locked at home (an idle motion), by joint name.
    locked: Vec<Option<String>>,
    /// The definitions of the parameters, as written (resolved).
    definitions: Vec<Expr>,
    values: Vec<f64>,
    used: RefCell<BTreeMap<String, (f64, String)>>,
    /// Values of parameters that are 0 or ±1 and were folded, as `expr = v`.
    folded: RefCell<BTreeSet<String>>,
}

impl Constants {
    pub fn new(m: &Mechanism) -> Constants {
        Constants {
            params: m.parameters.iter().map(|p| p.name.clone()).collect(),
            joints: m.joints.iter().map(|j| j.name.clone()).collect(),
            coupled: m
                .coupled
                .iter()
                .map(|c| ["MULTIPLIER", "OFFSET"].map(|w| format!("{}_{w}", ident_of(&c.name))))
                .collect(),
            coupled_names: m.coupled.iter().map(|c| c.name.clone()).collect(),
            runtime: m.parameters.iter().map(|p| p.runtime).collect(),
            locked: m
                .parameters
                .iter()
                .map(|p| {
                    m.locked
                        .iter()
                        .find(|l| crate::analysis::idle::locked_parameter(&l.name) == p.name)
                        .map(|l| l.name.clone())
                })
                .collect(),
            definitions: m.parameters.iter().map(|p| p.definition.clone()).collect(),
            values: m.parameters.iter().map(|p| p.value).collect(),
            used: RefCell::default(),
            folded: RefCell::default(),
        }
    }

    /// Records the parameter values `graph` folded as 0 or ±1, for the
    /// module's documentation.
    pub fn note_folded(&self, graph: &Graph) {
        for c in graph.folded() {
            let text = match c.def {
                ConstDef::Derived(op) => self.describe(graph, op, c),
                ConstDef::Param(i) => self.params[i as usize].clone(),
                ConstDef::Centre(d, k) => centre_ident(d, k),
                ConstDef::Home(j) => format!("HOME[{j}]"),
                ConstDef::Coupling(j, w) => self.coupled[j as usize][w as usize].clone(),
            };
            self.folded
                .borrow_mut()
                .insert(format!("`{text}` = {}", c.value.round()));
        }
    }

    /// The expression of `op`, or the parameters it depends on when long.
    fn describe(&self, graph: &Graph, op: Op, c: &NamedConst) -> String {
        match render(graph, &self.params, &self.coupled, op, COMMENT_BUDGET) {
            Some(text) => text,
            None => {
                let mut deps: Vec<&str> = c
                    .depends_on
                    .iter()
                    .map(|&i| self.params[i as usize].as_str())
                    .collect();
                if c.home {
                    deps.push("HOME");
                }
                format!("from {}", deps.join(", "))
            }
        }
    }

    /// The name of named constant `k` of `graph` in `consts`: stable under a
    /// change of its value and under edits elsewhere in the file.
    pub fn name(&self, graph: &Graph, k: u32) -> String {
        match graph.named_constants()[k as usize].def {
            ConstDef::Param(i) => self.param_ident(i as usize),
            ConstDef::Centre(d, k) => centre_ident(d, k),
            ConstDef::Home(j) => format!("HOME_{}", self.joints[j as usize].to_uppercase()),
            ConstDef::Coupling(j, w) => self.coupled[j as usize][w as usize].clone(),
            ConstDef::Derived(_) => self.derived_ident(graph, k),
        }
    }

    /// `T::from_f64(consts::NAME)` for named constant `k` of `graph`,
    /// recording its definition for [`Constants::block`].
    pub fn reference(&self, graph: &Graph, k: u32) -> TokenStream {
        let c = &graph.named_constants()[k as usize];
        let name = self.name(graph, k);
        let doc = match c.def {
            ConstDef::Param(_) => None,
            ConstDef::Centre(d, k) => Some(format!(
                "where the closed form centres variable {} of dyad {}: its value at HOME",
                k + 1,
                d + 1
            )),
            ConstDef::Home(j) => Some(format!(
                "{} at HOME, where the closed form centres it",
                self.joints[j as usize]
            )),
            ConstDef::Coupling(j, w) => Some(format!(
                "{} of coupled joint {1}: θ_{1} = k θ_master + c",
                ["k", "c"][w as usize],
                self.coupled_names[j as usize]
            )),
            ConstDef::Derived(_) => Some(self.describe(graph, Op::Named(k), c)),
        };
        if let Some(doc) = doc {
            self.used.borrow_mut().insert(name.clone(), (c.value, doc));
        }
        let name = Ident::new(&name, Span::call_site());
        quote! { T::from_f64(consts::#name) }
    }

    /// `L1` for `l1`, `B_2` for `b[2]`.
    fn param_ident(&self, i: usize) -> String {
        ident_of(&self.params[i])
    }

    fn derived_ident(&self, graph: &Graph, k: u32) -> String {
        let c = &graph.named_constants()[k as usize];
        let mut parts: Vec<String> = c.home.then(|| "HOME".to_string()).into_iter().collect();
        parts.extend(
            c.depends_on
                .iter()
                .take(3)
                .map(|&i| self.param_ident(i as usize)),
        );
        if c.depends_on.len() > 3 {
            parts.push("ETC".into());
        }
        let hash = structural_hash(graph, &self.params, Op::Named(k), &mut HashMap::new());
        format!("{}_{:08X}", parts.join("_"), hash as u32)
    }

    /// `pub mod consts { … }`: every compile-time parameter, then the derived
    /// constants the bodies refer to, by name.
    pub fn block(&self) -> TokenStream {
        let mut items = Vec::new();
        for (i, name) in self.params.iter().enumerate() {
            if self.runtime[i] || self.definitions[i].uses_runtime() {
                continue;
            }
            let ident = Ident::new(&self.param_ident(i), Span::call_site());
            let value = super::module::signed(self.values[i]);
            let doc = match (&self.definitions[i], &self.locked[i]) {
                (_, Some(joint)) => format!(
                    " `{name}`: joint `{joint}` locked at its assembled HOME value (an idle motion, docs/method.md)."
                ),
                (Expr::Num(_), None) => format!(" `{name}` of the file."),
                (e, None) => format!(" `{name}` of the file: `{}`.", render_expr(e, &self.params)),
            };
            items.push(quote! { #[doc = #doc] pub const #ident: f64 = #value; });
        }
        for (name, (value, comment)) in self.used.borrow().iter() {
            let ident = Ident::new(name, Span::call_site());
            let value = super::module::signed(*value);
            let doc = format!(" `{comment}`");
            items.push(quote! { #[doc = #doc] pub const #ident: f64 = #value; });
        }
        if items.is_empty() {
            return quote! {};
        }
        let folded = self.folded.borrow();
        let mut folded_doc = Vec::new();
        if !folded.is_empty() {
            folded_doc.push(String::new());
            folded_doc.push(" Folded as literals (0 and ±1 decide sparsity; a change across them changes the code's structure):".to_string());
            folded_doc.push(String::new());
            folded_doc.extend(folded.iter().map(|f| format!(" - {f}")));
        }
        quote! {
            /// The parameters of the file and the values derived from them
            /// (mechgen `docs/format.md`, "Parameters in the generated code").
            #(#[doc = #folded_doc])*
            #[allow(clippy::approx_constant)]
            pub mod consts {
                #(#items)*
            }
        }
    }
}

/// `HOME_DYAD1_X2`: the centre of variable 2 of dyad 1.
fn centre_ident(d: u32, k: u32) -> String {
    format!("HOME_DYAD{}_X{}", d + 1, k + 1)
}

/// A parameter name as a constant name: `l1` → `L1`, `b[2]` → `B_2`.
fn ident_of(name: &str) -> String {
    name.replace('[', "_").replace(']', "").to_uppercase()
}

/// FNV-1a of the expression of a node: parameters by name, literals by bits,
/// the operands of `+` and `·` in sorted order.
fn structural_hash(graph: &Graph, params: &[String], op: Op, memo: &mut HashMap<Op, u64>) -> u64 {
    if let Some(&h) = memo.get(&op) {
        return h;
    }
    let mut bytes: Vec<u8> = Vec::new();
    match op {
        Op::Const(bits) => {
            bytes.push(b'c');
            bytes.extend_from_slice(&bits.to_le_bytes());
        }
        Op::Named(k) => match graph.named_constants()[k as usize].def {
            ConstDef::Param(i) => {
                bytes.push(b'p');
                bytes.extend_from_slice(params[i as usize].as_bytes());
            }
            ConstDef::Centre(d, k) => {
                bytes.push(b'h');
                bytes.extend_from_slice(centre_ident(d, k).as_bytes());
            }
            ConstDef::Home(j) => {
                bytes.push(b'q');
                bytes.extend_from_slice(&j.to_le_bytes());
            }
            ConstDef::Coupling(j, w) => {
                bytes.push(b'k');
                bytes.extend_from_slice(&j.to_le_bytes());
                bytes.extend_from_slice(&w.to_le_bytes());
            }
            ConstDef::Derived(d) => return structural_hash(graph, params, d, memo),
        },
        _ => {
            let tag = op_tag(op);
            let mut children: Vec<u64> = op
                .operands()
                .map(|a| structural_hash(graph, params, graph.op(a), memo))
                .collect();
            if matches!(op, Op::Add(..) | Op::Mul(..)) {
                children.sort_unstable();
            }
            bytes.push(tag);
            for c in children {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    memo.insert(op, h);
    h
}

fn op_tag(op: Op) -> u8 {
    match op {
        Op::Add(..) => b'+',
        Op::Sub(..) => b'-',
        Op::Mul(..) => b'*',
        Op::Div(..) => b'/',
        Op::Neg(_) => b'~',
        Op::Sin(_) => b's',
        Op::Cos(_) => b'o',
        Op::Sqrt(_) => b'r',
        Op::Atan2(..) => b'a',
        Op::Const(_) => b'c',
        Op::Joint(_) => b'q',
        Op::Param(_) => b'P',
        Op::Named(_) => b'n',
    }
}

/// The expression of a constant node in the file's terms (`rb * cos(b[1])`),
/// or `None` when longer than `budget` characters.
fn render(
    graph: &Graph,
    params: &[String],
    coupled: &[[String; 2]],
    op: Op,
    budget: usize,
) -> Option<String> {
    let (text, _) = render_prec(graph, params, coupled, op, budget)?;
    (text.len() <= budget).then_some(text)
}

// precedence: 1 sums, 2 products, 3 unary minus, 4 atoms
fn render_prec(
    graph: &Graph,
    params: &[String],
    coupled: &[[String; 2]],
    op: Op,
    budget: usize,
) -> Option<(String, u8)> {
    let sub = |id, min: u8, budget| -> Option<String> {
        let (t, p) = render_prec(graph, params, coupled, graph.op(id), budget)?;
        Some(if p < min { format!("({t})") } else { t })
    };
    let out = match op {
        Op::Const(bits) => {
            let v = f64::from_bits(bits);
            (format!("{v:?}"), if v < 0.0 { 3 } else { 4 })
        }
        Op::Named(k) => match graph.named_constants()[k as usize].def {
            ConstDef::Param(i) => (params[i as usize].clone(), 4),
            ConstDef::Centre(d, k) => (centre_ident(d, k), 4),
            ConstDef::Home(j) => (format!("HOME[{j}]"), 4),
            ConstDef::Coupling(j, w) => (coupled[j as usize][w as usize].clone(), 4),
            ConstDef::Derived(d) => return render_prec(graph, params, coupled, d, budget),
        },
        Op::Add(a, b) => (
            format!("{} + {}", sub(a, 1, budget)?, sub(b, 2, budget)?),
            1,
        ),
        Op::Sub(a, b) => (
            format!("{} - {}", sub(a, 1, budget)?, sub(b, 2, budget)?),
            1,
        ),
        Op::Mul(a, b) => (
            format!("{} * {}", sub(a, 2, budget)?, sub(b, 3, budget)?),
            2,
        ),
        Op::Div(a, b) => (
            format!("{} / {}", sub(a, 2, budget)?, sub(b, 3, budget)?),
            2,
        ),
        Op::Neg(a) => (format!("-{}", sub(a, 3, budget)?), 3),
        Op::Sin(a) => (format!("sin({})", sub(a, 0, budget)?), 4),
        Op::Cos(a) => (format!("cos({})", sub(a, 0, budget)?), 4),
        Op::Sqrt(a) => (format!("sqrt({})", sub(a, 0, budget)?), 4),
        Op::Atan2(a, b) => (
            format!("atan2({}, {})", sub(a, 0, budget)?, sub(b, 0, budget)?),
            4,
        ),
        Op::Joint(_) | Op::Param(_) => return None,
    };
    (out.0.len() <= budget).then_some(out)
}

/// A parameter's definition in the file's terms, for its doc line.
fn render_expr(e: &Expr, params: &[String]) -> String {
    use crate::model::expr::BinOp;
    let prec = |e: &Expr| match e {
        Expr::Bin(BinOp::Add | BinOp::Sub, ..) => 1,
        Expr::Bin(BinOp::Mul | BinOp::Div, ..) => 2,
        Expr::Neg(_) => 3,
        Expr::Num(v) if *v < 0.0 => 3,
        Expr::Bin(BinOp::Pow, ..) => 4,
        _ => 5,
    };
    let sub = |e: &Expr, min| {
        let t = render_expr(e, params);
        if prec(e) < min {
            format!("({t})")
        } else {
            t
        }
    };
    match e {
        Expr::Num(v) => format!("{v:?}"),
        Expr::Named(i, _) | Expr::Param(i) => params[*i].clone(),
        Expr::Neg(a) => format!("-{}", sub(a, 3)),
        Expr::Bin(op, a, b) => {
            let (sym, l, r) = match op {
                BinOp::Add => ("+", 1, 2),
                BinOp::Sub => ("-", 1, 2),
                BinOp::Mul => ("*", 2, 3),
                BinOp::Div => ("/", 2, 3),
                BinOp::Pow => ("^", 5, 4),
            };
            format!("{} {sym} {}", sub(a, l), sub(b, r))
        }
        Expr::Call(f, args) => {
            let args: Vec<String> = args.iter().map(|a| render_expr(a, params)).collect();
            format!("{}({})", f.name(), args.join(", "))
        }
    }
}
