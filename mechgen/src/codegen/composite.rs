//! Composite functions that call the per-chain ones — `chain_poses`,
//! `task_pose`, `stacked_jacobian`, `manipulator_jacobian` — where one fused
//! body would save nothing: no shared terms, and no more than one chain's
//! sines and cosines to batch (the plan decides, `plan::Composites`). The
//! per-chain code is then written once, and an edit of one chain changes
//! one function.

use super::module::{count_of, lit, Function, Gen};
use crate::ir::opcount::OpCount;
use crate::ir::{Graph, Kinematics, NodeMatrix};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// A function whose body is calls of functions emitted before it.
pub(crate) struct CallsFn {
    pub name: String,
    /// Doc lines, each with its leading space.
    pub doc: Vec<String>,
    pub ret: TokenStream,
    /// The functions it calls, for its count.
    pub callees: Vec<String>,
    /// The body.
    pub body: TokenStream,
}

/// `callee(q)` (with the runtime parameters when there are some).
fn call(callee: &str, pass: &TokenStream) -> TokenStream {
    let callee = format_ident!("{}", callee);
    quote! { #callee(q #pass) }
}

impl CallsFn {
    /// `name` returning `callee(q)`.
    pub fn single(
        name: &str,
        doc: &[String],
        ret: TokenStream,
        callee: &str,
        pass: &TokenStream,
    ) -> CallsFn {
        CallsFn {
            name: name.into(),
            doc: doc.to_vec(),
            ret,
            callees: vec![callee.into()],
            body: call(callee, pass),
        }
    }

    /// `name` returning `[callee(q), …]`.
    pub fn array(
        name: &str,
        doc: &[String],
        ret: TokenStream,
        callees: &[String],
        pass: &TokenStream,
    ) -> CallsFn {
        let calls = callees.iter().map(|c| call(c, pass));
        CallsFn {
            name: name.into(),
            doc: doc.to_vec(),
            ret,
            callees: callees.to_vec(),
            body: quote! { [#(#calls),*] },
        }
    }

    /// A matrix of chain blocks: block `b` is chain `chains[b]`'s Jacobian
    /// spread over the columns of θ (zero for the other joints).
    pub fn spread(
        name: &str,
        doc: &[String],
        ret: TokenStream,
        k: &Kinematics,
        chains: &[usize],
        pass: &TokenStream,
    ) -> CallsFn {
        let n = k.stacked_jacobian.first().map_or(0, Vec::len);
        let mut callees = Vec::new();
        let mut lets = Vec::new();
        let mut rows = Vec::new();
        for &c in chains {
            let chain = &k.chains[c];
            let local = format_ident!("j_{}", chain.name);
            // A chain without joints has no columns: nothing to call.
            if !chain.joints.is_empty() {
                let callee = format!("jacobian_{}", chain.name);
                let value = call(&callee, pass);
                lets.push(quote! { let #local = #value; });
                callees.push(callee);
            }
            for row in 0..chain.jacobian.len() {
                let entries = (0..n).map(|j| match chain.joints.iter().position(|&cj| cj == j) {
                    Some(col) => {
                        let (row, col) = (lit(row), lit(col));
                        quote! { #local[#row][#col] }
                    }
                    None => quote! { T::ZERO },
                });
                rows.push(quote! { [#(#entries),*] });
            }
        }
        CallsFn {
            name: name.into(),
            doc: doc.to_vec(),
            ret,
            callees,
            body: quote! { #(#lets)* [#(#rows),*] },
        }
    }
}

/// Whether `m` is the Jacobians of `chains` spread over θ, node for node
/// (then the calls compute exactly the fused body's values).
pub(crate) fn is_spread(g: &Graph, k: &Kinematics, m: &NodeMatrix, chains: &[usize]) -> bool {
    let mut rows = m.iter();
    chains.iter().all(|&c| {
        let chain = &k.chains[c];
        chain.jacobian.iter().all(|jrow| {
            rows.next().is_some_and(|row| {
                row.iter().enumerate().all(|(j, &id)| {
                    match chain.joints.iter().position(|&cj| cj == j) {
                        Some(col) => jrow[col] == id,
                        None => g.value(id) == Some(0.0),
                    }
                })
            })
        })
    }) && rows.next().is_none()
}

/// The calls as a function, its count the sum of its callees'.
pub(crate) fn emit(gen: &Gen, f: &CallsFn, before: &[Function]) -> Function {
    let count = f.callees.iter().fold(OpCount::default(), |c, callee| {
        c.plus(count_of(before, callee))
    });
    let (ident, doc, ret, body) = (format_ident!("{}", f.name), &f.doc, &f.ret, &f.body);
    let param_arg = &gen.param_arg;
    Function {
        name: f.name.clone(),
        count,
        plus: Some(format!("calls {}", f.callees.join(", "))),
        tokens: quote! {
            #(#[doc = #doc])*
            #[inline]
            pub fn #ident<T: Real>(q: &[T; N] #param_arg) -> #ret {
                #body
            }
        },
    }
}
