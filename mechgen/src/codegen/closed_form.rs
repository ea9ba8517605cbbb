//! The closed-form loop closure (paper Remark 2) as a generated function: the
//! dyads of [`crate::analysis::assur`] in solving order, straight-line, with
//! the branch of each as a constant chosen from home.

use super::emit::{emit, Names, NonFiniteConstant};
use super::module::Function;
use crate::analysis::assur::{self, ClosedForm};
use crate::ir::opcount::OpCount;
use crate::model::Mechanism;
use proc_macro2::Literal;
use quote::quote;

/// `DYADS`, `BRANCH` and `solve_closure_closed_form`, when every loop of `m`
/// has a closed form (with the assembled `home`).
pub fn function(
    m: &Mechanism,
    home: &[f64],
    trig: super::Trig,
) -> Result<Option<Function>, NonFiniteConstant> {
    let Some(cf) = assur::recognise(m, home).closed_form else {
        return Ok(None);
    };
    Ok(Some(tokens(m, &cf, trig)?))
}

fn tokens(
    m: &Mechanism,
    cf: &ClosedForm,
    trig: super::Trig,
) -> Result<Function, NonFiniteConstant> {
    let active = m.active();
    let nd = cf.dyads.len();
    let mut names: Vec<String> = active.iter().map(|&a| m.joints[a].name.clone()).collect();
    names.extend((1..=nd).map(|k| format!("branch{k}")));
    let mut outputs = cf.margins.clone();
    outputs.extend(&cf.passive);
    let body = emit(
        &cf.graph,
        &outputs,
        &Names {
            joints: &names,
            params: &[],
            trig,
        },
    )?;
    let statements = &body.statements;
    let (margins, passive) = body.outputs.split_at(nd);
    let inputs = (0..active.len())
        .map(|k| {
            let k = Literal::usize_unsuffixed(k);
            quote! { active[#k] }
        })
        .chain((0..nd).map(|k| {
            let k = Literal::usize_unsuffixed(k);
            quote! { branch[#k].sign::<T>() }
        }));
    let checks = margins.iter().enumerate().map(|(k, e)| {
        let k = Literal::usize_unsuffixed(k);
        quote! {
            let margin = #e;
            if !(margin >= T::ZERO) {
                return Err(::mechgen_runtime::OutsideWorkspace { dyad: #k, margin });
            }
        }
    });
    let ndl = Literal::usize_unsuffixed(nd);
    let labels = cf.dyads.iter().map(|d| {
        let chains = &m.closures[d.closure].chains;
        let joints: Vec<&str> = d
            .joints
            .iter()
            .map(|&j| m.joints[j].name.as_str())
            .collect();
        format!(
            "{}-{}: {} ({})",
            m.chains[chains[0]].name,
            m.chains[chains[1]].name,
            d.kind.describe(),
            joints.join(", ")
        )
    });
    let branches = cf.dyads.iter().map(|d| {
        if d.home_plus {
            quote! { ::mechgen_runtime::Branch::Plus }
        } else {
            quote! { ::mechgen_runtime::Branch::Minus }
        }
    });
    let tokens = quote! {
        /// Dyads of the closed-form closure (Remark 2), in solving order.
        pub const N_DYADS: usize = #ndl;
        /// Each dyad: its loop, kind and the passive joints it gives.
        pub const DYADS: [&str; N_DYADS] = [#(#labels),*];
        /// The branch (sign of the square root) of each dyad that home is on:
        /// its assembly mode.
        pub const BRANCH: [::mechgen_runtime::Branch; N_DYADS] = [#(#branches),*];

        /// The passive joints from the active ones in closed form (Remark 2):
        /// the dyads of [`DYADS`] solved in order by circle–circle and
        /// circle–line intersections on the given branches ([`BRANCH`] for
        /// home's assembly mode), revolute angles within π of home. Outside the
        /// workspace, the first dyad whose square root has a negative (or NaN)
        /// argument, with that argument.
        #[inline]
        // `!(margin >= 0)` on purpose: a NaN margin is outside the workspace too.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        pub fn solve_closure_closed_form<T: Real>(
            active: &[T; N_ACTIVE],
            branch: &[::mechgen_runtime::Branch; N_DYADS],
        ) -> Result<[T; N_PASSIVE], ::mechgen_runtime::OutsideWorkspace<T>> {
            let q = [#(#inputs),*];
            #(#statements)*
            #(#checks)*
            Ok([#(#passive),*])
        }
    };
    Ok(Function {
        name: "solve_closure_closed_form".into(),
        count: OpCount::of(&cf.graph, &outputs),
        plus: None,
        tokens,
    })
}
