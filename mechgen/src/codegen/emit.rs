//! Straight-line Rust for a set of graph outputs: every node reachable from the
//! outputs is computed once (common subexpressions across all outputs of a
//! function are shared), dead nodes are never emitted, and `sin`/`cos` of one
//! argument become one `sin_cos`.

use crate::ir::{Graph, Id, Op};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

/// Names of the inputs, for readable locals: `q_theta1`, `p_l1`.
pub struct Names<'a> {
    pub joints: &'a [String],
    pub params: &'a [String],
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
    let order = graph.reachable(outputs);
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

    let mut exprs: Vec<Option<(TokenStream, u8)>> = vec![None; graph.len()];
    let mut statements = Vec::new();
    let mut temp = 0usize;
    let mut trig = 0usize;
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
                let (s, c) = match &trig_names[a.index()] {
                    Some(pair) => pair.clone(),
                    None => {
                        let (s, c) = match graph.op(a) {
                            Op::Joint(j) => (
                                format_ident!("s_{}", names.joints[j as usize]),
                                format_ident!("c_{}", names.joints[j as usize]),
                            ),
                            _ => {
                                trig += 1;
                                (format_ident!("s{}", trig), format_ident!("c{}", trig))
                            }
                        };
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
        let bind = !matches!(op, Op::Const(_))
            && (uses[id.index()] > 1 || matches!(op, Op::Sqrt(_) | Op::Atan2(..) | Op::Div(..)));
        if bind {
            temp += 1;
            let name = format_ident!("t{}", temp);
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

/// `T::ZERO`, `T::ONE` or `T::from_f64(v)`.
fn constant(v: f64) -> TokenStream {
    if v == 0.0 {
        quote! { T::ZERO }
    } else if v == 1.0 {
        quote! { T::ONE }
    } else if v == -1.0 {
        quote! { -T::ONE }
    } else {
        let lit = Literal::f64_unsuffixed(v.abs());
        if v < 0.0 {
            quote! { T::from_f64(-#lit) }
        } else {
            quote! { T::from_f64(#lit) }
        }
    }
}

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
