//! The closed-form loop closure (paper Remark 2) as a generated function: the
//! dyads of [`crate::analysis::assur`] in solving order, straight-line, with
//! the branch of each as a constant chosen from home.

use super::constants::Constants;
use super::emit::{emit, Names, NonFiniteConstant};
use super::module::Function;
use crate::analysis::assur::{self, ClosedForm, Dyad};
use crate::ir::opcount::OpCount;
use crate::ir::Op;
use crate::model::Mechanism;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// `DYADS`, `BRANCH` and `solve_closure_closed_form`, when every loop of `m`
/// has a closed form (with the assembled `home`).
pub fn function(
    m: &Mechanism,
    home: &[f64],
    trig: super::Trig,
    constants: &Constants,
) -> Result<Option<Function>, NonFiniteConstant> {
    let Some(cf) = assur::recognise(m, home).closed_form else {
        return Ok(None);
    };
    Ok(Some(tokens(m, &cf, trig, constants)?))
}

/// The branch guard of the Newton `solve_closure` where every loop has a
/// closed form: `branch_indicators` and `solve_closure_on_branch` (Newton,
/// then each dyad's branch at the solution compared with the requested one),
/// and the body of `solve_closure`, which asks for [`BRANCH`]; elsewhere the
/// Newton `solver` unchanged and no functions.
pub fn branch_guard(
    m: &Mechanism,
    home: &[f64],
    trig: super::Trig,
    constants: &Constants,
    solver: TokenStream,
) -> Result<(TokenStream, Vec<Function>), NonFiniteConstant> {
    let Some(cf) = assur::recognise(m, home).closed_form else {
        return Ok((solver, Vec::new()));
    };
    let names: Vec<String> = m.joints.iter().map(|j| j.name.clone()).collect();
    let body = emit(
        &cf.branch_graph,
        &cf.indicators,
        &Names::of_inputs(&names, trig, constants),
    )?;
    let (statements, indicators) = (&body.statements, &body.outputs);
    // line-line dyads only: one solution, indicators that read no joint
    let g = &cf.branch_graph;
    let reads_q = g
        .reachable(&cf.indicators)
        .iter()
        .any(|&id| matches!(g.op(id), Op::Joint(_)));
    let q = if reads_q {
        quote! { q }
    } else {
        quote! { _q }
    };
    let indicators_fn = quote! {
        /// Each dyad's branch indicator at a configuration, a positive multiple
        /// of σ·√margin: the signed height of its triangle of joints (RRR), the
        /// slider's signed offset from the foot of the circle's centre on its
        /// line (RRP), 1 (RPP: one solution), ω·((B − r) × (C − r)) (rotation
        /// to a distance), (ω₁ × ω₂)·e^{ω₂θ₂} e (two intersecting axes). Its
        /// sign is the branch the configuration is on (`Branch::of`), read off
        /// the joints.
        #[inline]
        pub fn branch_indicators<T: Real>(#q: &[T; N]) -> [T; N_DYADS] {
            #(#statements)*
            [#(#indicators),*]
        }
    };
    let on_branch_fn = quote! {
        /// [`solve_closure`] on the requested assembly mode: Newton from the
        /// warm start (with its det J_cp test), then every dyad's branch at the
        /// solution ([`branch_indicators`]) compared with `branch`, so that a
        /// warm start already on another mode gives `SolveError::BranchChanged`
        /// (`block`: the dyad) instead of a converged, wrong configuration.
        #[inline]
        pub fn solve_closure_on_branch<T: Real>(
            active: &[T; N_ACTIVE],
            warm_start: &[T; N_PASSIVE],
            branch: &[::mechgen_runtime::Branch; N_DYADS],
            options: &::mechgen_runtime::SolveOptions<T>,
        ) -> Result<::mechgen_runtime::ClosureSolution<T, N_PASSIVE>, ::mechgen_runtime::SolveError<T>> {
            let solution = #solver?;
            ::mechgen_runtime::on_branch(
                solution,
                &branch_indicators(&joints(active, &solution.passive)),
                branch,
            )
        }
    };
    let functions = vec![
        Function {
            name: "branch_indicators".into(),
            count: OpCount::of(&cf.branch_graph, &cf.indicators),
            plus: None,
            tokens: indicators_fn,
        },
        Function {
            name: "solve_closure_on_branch".into(),
            count: OpCount::of(&cf.branch_graph, &cf.indicators),
            plus: Some("plus the Newton solve".into()),
            tokens: on_branch_fn,
        },
    ];
    Ok((
        quote! { solve_closure_on_branch(active, warm_start, &BRANCH, options) },
        functions,
    ))
}

fn tokens(
    m: &Mechanism,
    cf: &ClosedForm,
    trig: super::Trig,
    constants: &Constants,
) -> Result<Function, NonFiniteConstant> {
    let (prelude, passive) = body(m, cf, trig, constants, false)?;
    let dyad_constants = dyad_constants(m, &cf.dyads);
    let tokens = quote! {
        #dyad_constants

        /// The passive joints from the active ones in closed form (Remark 2):
        /// the dyads of [`DYADS`] solved in order by circle–circle,
        /// circle–line and line–line intersections on the given branches
        /// ([`BRANCH`] for home's assembly mode; a line–line dyad has one
        /// solution and ignores its branch), revolute angles within π of home.
        /// Outside the workspace, the first dyad whose square root has a
        /// negative argument, with that argument (a line–line dyad: its
        /// squared determinant, zero for parallel lines); a NaN argument counts as
        /// outside.
        #[inline]
        // `!(margin >= 0)` on purpose: a NaN margin is outside the workspace too.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        pub fn solve_closure_closed_form<T: Real>(
            active: &[T; N_ACTIVE],
            branch: &[::mechgen_runtime::Branch; N_DYADS],
        ) -> Result<[T; N_PASSIVE], ::mechgen_runtime::OutsideWorkspace<T>> {
            #prelude
            Ok([#(#passive),*])
        }
    };
    Ok(Function {
        name: "solve_closure_closed_form".into(),
        count: OpCount::of(
            &cf.graph,
            &cf.margins
                .iter()
                .chain(&cf.passive)
                .copied()
                .collect::<Vec<_>>(),
        ),
        plus: None,
        tokens,
    })
}

/// `N_DYADS`, `DYADS` (each dyad's loop, kind and joints) and `BRANCH` (the
/// branch home is on) of a closed form's dyads.
pub(super) fn dyad_constants(m: &Mechanism, dyads: &[Dyad]) -> TokenStream {
    let ndl = Literal::usize_unsuffixed(dyads.len());
    let labels = dyads.iter().map(|d| {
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
    let branches = dyads.iter().map(|d| {
        if d.home_plus {
            quote! { ::mechgen_runtime::Branch::Plus }
        } else {
            quote! { ::mechgen_runtime::Branch::Minus }
        }
    });
    quote! {
        /// Dyads of the closed-form closure (Remark 2), in solving order.
        pub const N_DYADS: usize = #ndl;
        /// Each dyad: its loop, kind and the passive joints it gives.
        pub const DYADS: [&str; N_DYADS] = [#(#labels),*];
        /// The branch (sign of the square root) of each dyad that home is on:
        /// its assembly mode.
        pub const BRANCH: [::mechgen_runtime::Branch; N_DYADS] = [#(#branches),*];
    }
}

/// The body of a closed form over `active` and `branch`: the statements up
/// to the `OutsideWorkspace` checks (`into`: converted into the function's
/// error type), and the expressions of `cf.passive`.
pub(super) fn body(
    m: &Mechanism,
    cf: &ClosedForm,
    trig: super::Trig,
    constants: &Constants,
    into: bool,
) -> Result<(TokenStream, Vec<TokenStream>), NonFiniteConstant> {
    let active = m.active();
    let nd = cf.dyads.len();
    let mut names: Vec<String> = active.iter().map(|&a| m.joints[a].name.clone()).collect();
    names.extend((1..=nd).map(|k| format!("branch{k}")));
    let mut outputs = cf.margins.clone();
    outputs.extend(&cf.passive);
    let body = emit(
        &cf.graph,
        &outputs,
        &Names::of_inputs(&names, trig, constants),
    )?;
    let statements = &body.statements;
    let (margins, passive) = body.outputs.split_at(nd);
    let (inputs, checks) = inputs_and_checks(active.len(), &cf.dyads, margins, into);
    let prelude = quote! {
        let q = [#(#inputs),*];
        #(#statements)*
        #(#checks)*
    };
    Ok((prelude, passive.to_vec()))
}

/// The inputs `q = [θ_a…, σ…]` of a closed form's body (the active joints,
/// then each dyad's branch sign) and, per dyad, the return of
/// `OutsideWorkspace` when its margin (the expression in `margins`) is
/// negative (not positive for a line–line dyad) or NaN; `into` converts it
/// into the function's error type.
pub(super) fn inputs_and_checks(
    n_active: usize,
    dyads: &[Dyad],
    margins: &[TokenStream],
    into: bool,
) -> (Vec<TokenStream>, Vec<TokenStream>) {
    let inputs = (0..n_active)
        .map(|k| {
            let k = Literal::usize_unsuffixed(k);
            quote! { active[#k] }
        })
        .chain((0..dyads.len()).map(|k| {
            let k = Literal::usize_unsuffixed(k);
            quote! { branch[#k].sign::<T>() }
        }))
        .collect();
    let into = if into {
        quote! { .into() }
    } else {
        quote! {}
    };
    let checks = margins
        .iter()
        .zip(dyads)
        .enumerate()
        .map(|(k, (e, d))| {
            let k = Literal::usize_unsuffixed(k);
            let outside = if d.kind.has_branch() {
                quote! { !(margin >= T::ZERO) }
            } else {
                quote! { !(margin > T::ZERO) }
            };
            quote! {
                let margin = #e;
                if #outside {
                    return Err(::mechgen_runtime::OutsideWorkspace { dyad: #k, margin } #into);
                }
            }
        })
        .collect();
    (inputs, checks)
}
