//! Straight-line Rust for a set of graph outputs: every node reachable from the
//! outputs is computed once (common subexpressions across all outputs of a
//! function are shared), dead nodes are never emitted, and `sin`/`cos` of one
//! argument become one `sin_cos`.

use super::Trig;
use crate::ir::{Graph, Id, Op};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

/// Names of the inputs, for readable locals: `q_theta1`, `p_l1`.
pub struct Names<'a> {
    pub joints: &'a [String],
    pub params: &'a [String],
    pub trig: Trig,
    /// The module's named constants (`consts::L1`).
    pub constants: &'a super::constants::Constants,
}

impl<'a> Names<'a> {
    /// Inputs named `joints` and no runtime parameters: the closed forms'
    /// and the platform IK's own graphs.
    pub fn of_inputs(
        joints: &'a [String],
        trig: Trig,
        constants: &'a super::constants::Constants,
    ) -> Names<'a> {
        Names {
            joints,
            params: &[],
            trig,
            constants,
        }
    }
}

/// The statements of a function body and the expressions of its outputs.
pub struct Body {
    pub statements: Vec<TokenStream>,
    pub outputs: Vec<TokenStream>,
}

// Operator precedence of an emitted expression, to parenthesise only where needed.
const ADD: u8 = 1;
const MUL: u8 = 2;
const UNARY: u8 = 3;
const ATOM: u8 = 4;

/// A non-finite constant reached the output (it would be a NaN in the code).
#[derive(Debug, Clone, PartialEq)]
pub struct NonFiniteConstant(pub f64);

pub fn emit(graph: &Graph, outputs: &[Id], names: &Names) -> Result<Body, NonFiniteConstant> {
    names.constants.note_folded(graph);
    let mut order = graph.reachable(outputs);
    // Batched: the arguments of each sin_cos batch, by depth.
    let batches = match names.trig {
        Trig::Batched => batch_by_depth(graph, &mut order),
        Trig::Libm => Vec::new(),
    };
    let mut batch_of = vec![usize::MAX; graph.len()];
    for (b, args) in batches.iter().enumerate() {
        for a in args {
            batch_of[a.index()] = b;
        }
    }
    let mut uses = vec![0usize; graph.len()];
    for &id in &order {
        for o in graph.op(id).operands() {
            uses[o.index()] += 1;
        }
    }
    for &o in outputs {
        uses[o.index()] += 1;
    }
    // sin and cos of the same argument, both needed: one sin_cos.
    let mut has_sin = vec![false; graph.len()];
    let mut has_cos = vec![false; graph.len()];
    for &id in &order {
        match graph.op(id) {
            Op::Sin(a) => has_sin[a.index()] = true,
            Op::Cos(a) => has_cos[a.index()] = true,
            _ => {}
        }
    }

    let bound = |id: Id| {
        let op = graph.op(id);
        !matches!(
            op,
            Op::Const(_) | Op::Named(_) | Op::Joint(_) | Op::Param(_) | Op::Sin(_) | Op::Cos(_)
        ) && (uses[id.index()] > 1 || matches!(op, Op::Sqrt(_) | Op::Atan2(..) | Op::Div(..)))
    };
    // Temporaries and the arguments of sines and cosines get stable names.
    let mut named = vec![false; graph.len()];
    for &id in &order {
        if bound(id) {
            named[id.index()] = true;
        }
        if let Op::Sin(a) | Op::Cos(a) = graph.op(id) {
            named[a.index()] = !matches!(graph.op(a), Op::Joint(_));
        }
    }
    let stems = super::stable_names::stems(graph, &order, &named, names);

    let mut exprs: Vec<Option<(TokenStream, u8)>> = vec![None; graph.len()];
    let mut statements = Vec::new();
    let mut trig_names: Vec<Option<(Ident, Ident)>> = vec![None; graph.len()];

    for &id in &order {
        let op = graph.op(id);
        let (expr, prec) = match op {
            Op::Const(bits) => {
                let v = f64::from_bits(bits);
                if !v.is_finite() {
                    return Err(NonFiniteConstant(v));
                }
                (constant(v), ATOM)
            }
            Op::Named(k) => (names.constants.reference(graph, k), ATOM),
            Op::Joint(i) => {
                let name = format_ident!("q_{}", names.joints[i as usize]);
                let index = Literal::usize_unsuffixed(i as usize);
                statements.push(quote! { let #name = q[#index]; });
                exprs[id.index()] = Some((quote! { #name }, ATOM));
                continue;
            }
            Op::Param(i) => {
                let field = Ident::new(&names.params[i as usize], Span::call_site());
                let name = format_ident!("p_{}", names.params[i as usize]);
                statements.push(quote! { let #name = p.#field; });
                exprs[id.index()] = Some((quote! { #name }, ATOM));
                continue;
            }
            Op::Sin(a) | Op::Cos(a) => {
                let paired = has_sin[a.index()] && has_cos[a.index()];
                if trig_names[a.index()].is_none() && batch_of[a.index()] != usize::MAX {
                    let args = &batches[batch_of[a.index()]];
                    let mut sines = Vec::new();
                    let mut cosines = Vec::new();
                    let mut angles = Vec::new();
                    for &arg in args {
                        let (s, c) = trig_idents(graph, arg, names, &stems);
                        sines.push(if has_sin[arg.index()] {
                            quote! { #s }
                        } else {
                            quote! { _ }
                        });
                        cosines.push(if has_cos[arg.index()] {
                            quote! { #c }
                        } else {
                            quote! { _ }
                        });
                        angles.push(operand(&exprs, arg, ADD));
                        trig_names[arg.index()] = Some((s, c));
                    }
                    statements.push(quote! {
                        let ([#(#sines),*], [#(#cosines),*]) = T::sin_cos_batch([#(#angles),*]);
                    });
                }
                let (s, c) = match &trig_names[a.index()] {
                    Some(pair) => pair.clone(),
                    None => {
                        let (s, c) = trig_idents(graph, a, names, &stems);
                        let arg = operand(&exprs, a, ATOM);
                        if paired {
                            statements.push(quote! { let (#s, #c) = #arg.sin_cos(); });
                        } else if matches!(op, Op::Sin(_)) {
                            statements.push(quote! { let #s = #arg.sin(); });
                        } else {
                            statements.push(quote! { let #c = #arg.cos(); });
                        }
                        trig_names[a.index()] = Some((s.clone(), c.clone()));
                        (s, c)
                    }
                };
                let name = if matches!(op, Op::Sin(_)) { s } else { c };
                exprs[id.index()] = Some((quote! { #name }, ATOM));
                continue;
            }
            Op::Add(a, b) => binary(&exprs, a, b, quote! { + }, ADD),
            Op::Sub(a, b) => binary(&exprs, a, b, quote! { - }, ADD),
            Op::Mul(a, b) => binary(&exprs, a, b, quote! { * }, MUL),
            Op::Div(a, b) => binary(&exprs, a, b, quote! { / }, MUL),
            Op::Neg(a) => {
                let x = operand(&exprs, a, UNARY);
                (quote! { -#x }, UNARY)
            }
            Op::Sqrt(a) => {
                let x = operand(&exprs, a, ATOM);
                (quote! { #x.sqrt() }, ATOM)
            }
            Op::Atan2(y, x) => {
                let y = operand(&exprs, y, ATOM);
                let x = &exprs[x.index()].as_ref().expect("operand before use").0;
                (quote! { #y.atan2(#x) }, ATOM)
            }
        };
        if bound(id) {
            let name = format_ident!("t_{}", stem(&stems, id));
            statements.push(quote! { let #name = #expr; });
            exprs[id.index()] = Some((quote! { #name }, ATOM));
        } else {
            exprs[id.index()] = Some((expr, prec));
        }
    }
    let outputs = outputs
        .iter()
        .map(|&o| {
            exprs[o.index()]
                .as_ref()
                .expect("outputs are reachable")
                .0
                .clone()
        })
        .collect();
    Ok(Body {
        statements,
        outputs,
    })
}

/// `s_theta1`/`c_theta1` for a joint angle, else `s_`/`c_` and the stable
/// name of the argument.
fn trig_idents(graph: &Graph, arg: Id, names: &Names, stems: &[Option<String>]) -> (Ident, Ident) {
    match graph.op(arg) {
        Op::Joint(j) => (
            format_ident!("s_{}", names.joints[j as usize]),
            format_ident!("c_{}", names.joints[j as usize]),
        ),
        _ => {
            let stem = stem(stems, arg);
            (format_ident!("s_{}", stem), format_ident!("c_{}", stem))
        }
    }
}

/// The stable name of a named node.
fn stem(stems: &[Option<String>], id: Id) -> &str {
    stems[id.index()]
        .as_deref()
        .expect("every temporary and trig argument is named")
}

/// Reorders `order` (topological) by trigonometric depth — a sin/cos node is one
/// deeper than its argument, any other node as deep as its deepest operand — with
/// the sin/cos nodes first within a depth. The result is still topological, and
/// every depth opens with all its sines and cosines. Returns the distinct
/// arguments of each depth's sin/cos nodes, in their first order of use.
fn batch_by_depth(graph: &Graph, order: &mut [Id]) -> Vec<Vec<Id>> {
    let mut depth = vec![0usize; graph.len()];
    for &id in order.iter() {
        let op = graph.op(id);
        depth[id.index()] = match op {
            Op::Sin(a) | Op::Cos(a) => depth[a.index()] + 1,
            _ => op.operands().map(|o| depth[o.index()]).max().unwrap_or(0),
        };
    }
    let is_trig = |id: &Id| matches!(graph.op(*id), Op::Sin(_) | Op::Cos(_));
    order.sort_by_key(|id| (depth[id.index()], !is_trig(id)));
    let mut batches: Vec<Vec<Id>> = Vec::new();
    let mut seen = vec![false; graph.len()];
    for &id in order.iter() {
        if let Op::Sin(a) | Op::Cos(a) = graph.op(id) {
            let level = depth[id.index()] - 1;
            if batches.len() <= level {
                batches.resize(level + 1, Vec::new());
            }
            if !std::mem::replace(&mut seen[a.index()], true) {
                batches[level].push(a);
            }
        }
    }
    batches.retain(|b| !b.is_empty());
    batches
}

/// `T::ZERO`, `T::ONE` or `T::from_f64(v)`.
pub(super) fn constant(v: f64) -> TokenStream {
    if v == 0.0 {
        quote! { T::ZERO }
    } else if v == 1.0 {
        quote! { T::ONE }
    } else if v == -1.0 {
        quote! { -T::ONE }
    } else {
        let abs = match NAMED.iter().find(|(c, _)| *c == v.abs()) {
            Some((_, name)) => {
                let name = format_ident!("{}", name);
                quote! { ::core::f64::consts::#name }
            }
            None => {
                let lit = Literal::f64_unsuffixed(v.abs());
                quote! { #lit }
            }
        };
        if v < 0.0 {
            quote! { T::from_f64(-#abs) }
        } else {
            quote! { T::from_f64(#abs) }
        }
    }
}

/// The constants of `core::f64::consts` that angles and unit vectors
/// produce, written by name (π reads as π, and is exact).
const NAMED: [(f64, &str); 10] = {
    use std::f64::consts::*;
    [
        (PI, "PI"),
        (TAU, "TAU"),
        (FRAC_PI_2, "FRAC_PI_2"),
        (FRAC_PI_3, "FRAC_PI_3"),
        (FRAC_PI_4, "FRAC_PI_4"),
        (FRAC_PI_6, "FRAC_PI_6"),
        (FRAC_PI_8, "FRAC_PI_8"),
        (FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
        (SQRT_2, "SQRT_2"),
        (FRAC_1_PI, "FRAC_1_PI"),
    ]
};

/// An operand, parenthesised when its precedence is below `min`.
fn operand(exprs: &[Option<(TokenStream, u8)>], id: Id, min: u8) -> TokenStream {
    let (e, p) = exprs[id.index()].as_ref().expect("operand before use");
    if *p >= min {
        e.clone()
    } else {
        quote! { (#e) }
    }
}

/// Left-associative binary operator: the right operand binds tighter, so the
/// emitted code evaluates in exactly the interpreter's order.
fn binary(
    exprs: &[Option<(TokenStream, u8)>],
    a: Id,
    b: Id,
    op: TokenStream,
    prec: u8,
) -> (TokenStream, u8) {
    let l = operand(exprs, a, prec);
    let r = operand(exprs, b, prec + 1);
    (quote! { #l #op #r }, prec)
}
