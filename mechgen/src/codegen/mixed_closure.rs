//! `solve_closure_mixed`: where only some loops have a closed form (Remark 2),
//! the dyads' passive joints in closed form, then Newton (eq. 2, 5) over the
//! joints left, on the rows of the loops left, with the dyads' joints
//! substituted ([`crate::analysis::mixed`]).

use super::blocks::blocks;
use super::emit::NonFiniteConstant;
use super::module::{graph_fn, lit, Function, Gen, GraphFn, Shape};
use crate::analysis::assur;
use crate::analysis::mixed::Mixed;
use crate::ir::{Id, Tape};
use crate::model::{JointKind, Mechanism};
use proc_macro2::TokenStream;
use quote::quote;
use std::collections::BTreeSet;

/// The dyads' constants, the Newton block's residual and Jacobian, its
/// constants and `solve_closure_mixed`, when the recogniser splits the
/// mechanism ([`Mixed`]).
pub(crate) fn functions(gen: &Gen) -> Result<Vec<Function>, NonFiniteConstant> {
    let inputs = gen.inputs;
    let (m, k) = (inputs.mechanism, inputs.kinematics);
    let Some(mixed) = assur::recognise(m, inputs.home).mixed else {
        return Ok(Vec::new());
    };
    let (residual, closed_count) = newton_block(gen, &mixed)?;
    let (prelude, closed) =
        super::closed_form::body(m, &mixed.closed_form, inputs.trig, inputs.constants, true)?;
    let dyad_constants = super::closed_form::dyad_constants(m, &mixed.closed_form.dyads);
    let passive = m.passive();
    let newton_index: Vec<usize> = mixed
        .newton
        .iter()
        .filter_map(|j| passive.iter().position(|p| p == j))
        .collect();
    // θ_p from the closed form's values and Newton's, straight-line.
    let assemble = passive.iter().map(|j| {
        match (
            mixed.solved.iter().position(|s| s == j),
            mixed.newton.iter().position(|s| s == j),
        ) {
            (Some(c), _) => {
                let c = lit(c);
                quote! { closed[#c] }
            }
            (None, n) => {
                let n = lit(n.unwrap_or(0));
                quote! { newton[#n] }
            }
        }
    });
    let warm = newton_index.iter().map(|&i| {
        let i = lit(i);
        quote! { warm_start[#i] }
    });
    let (nn, rows) = (lit(mixed.newton.len()), mixed.rows.iter().map(|&r| lit(r)));
    let newton_passive = newton_index.iter().map(|&i| lit(i));
    let revolute = mixed
        .newton
        .iter()
        .map(|&j| m.joints[j].kind == JointKind::Revolute);
    let (row_block, column_block) = sub_blocks(k, &mixed)
        .unwrap_or_else(|| (vec![0; mixed.rows.len()], vec![0; mixed.newton.len()]));
    let (row_block, column_block) = (
        row_block.into_iter().map(lit),
        column_block.into_iter().map(lit),
    );
    let home_branch = if det_at_home(k, inputs.home, &mixed) > 0.0 {
        quote! { ::mechgen_runtime::Branch::Plus }
    } else {
        quote! { ::mechgen_runtime::Branch::Minus }
    };
    let doc = doc(m, &mixed);
    let tokens = quote! {
        #dyad_constants
        /// The passive joints left to Newton by [`solve_closure_mixed`].
        pub const N_NEWTON: usize = #nn;
        /// Their indices in θ_p ([`PASSIVE`] order).
        pub const NEWTON_PASSIVE: [usize; N_NEWTON] = [#(#newton_passive),*];
        /// The rows of c(θ) of the loops left to Newton.
        pub const NEWTON_ROWS: [usize; N_NEWTON] = [#(#rows),*];
        /// What the Newton of [`solve_closure_mixed`] knows of its joints.
        pub const NEWTON_PASSIVE_JOINTS: ::mechgen_runtime::PassiveJoints<N_NEWTON, N_NEWTON> =
            ::mechgen_runtime::PassiveJoints {
                revolute: [#(#revolute),*],
                column_block: [#(#column_block),*],
                row_block: [#(#row_block),*],
            };
        /// The sign of det J_cp restricted to [`NEWTON_ROWS`] and
        /// [`NEWTON_PASSIVE`] at home: the Newton block's assembly mode (it
        /// changes only through an actuator singularity of these loops).
        pub const NEWTON_BRANCH: ::mechgen_runtime::Branch = #home_branch;
        #(#doc)*
        #[inline]
        // `!(margin >= 0)`, `!(det · sign > 0)` on purpose: NaN fails them too.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        pub fn solve_closure_mixed<T: Real>(
            active: &[T; N_ACTIVE],
            warm_start: &[T; N_PASSIVE],
            branch: &[::mechgen_runtime::Branch; N_DYADS],
            newton_branch: ::mechgen_runtime::Branch,
            options: &::mechgen_runtime::SolveOptions<T>,
        ) -> Result<::mechgen_runtime::ClosureSolution<T, N_PASSIVE>, ::mechgen_runtime::MechanismError<T>> {
            #prelude
            let closed = [#(#closed),*];
            let passive = |newton: &[T; N_NEWTON]| -> [T; N_PASSIVE] { [#(#assemble),*] };
            let block = |newton: &[T; N_NEWTON]| {
                newton_residual_and_jacobian(&joints(active, &passive(newton)))
            };
            let solution = ::mechgen_runtime::solve_closure(
                block,
                &[#(#warm),*],
                &NEWTON_PASSIVE_JOINTS,
                options,
            )?;
            let det = ::mechgen_runtime::determinant(&block(&solution.passive).1);
            if !(det * newton_branch.sign::<T>() > T::ZERO) {
                return Err(::mechgen_runtime::SolveError::BranchChanged {
                    residual: solution.residual,
                    iterations: solution.iterations,
                    block: N_DYADS,
                    at_start: newton_branch.sign(),
                    at_solution: det,
                }
                .into());
            }
            Ok(::mechgen_runtime::ClosureSolution {
                passive: passive(&solution.passive),
                residual: solution.residual,
                iterations: solution.iterations,
            })
        }
    };
    Ok(vec![
        residual,
        Function {
            name: "solve_closure_mixed".into(),
            count: closed_count,
            plus: Some("plus the Newton solve of the loops left".into()),
            tokens,
        },
    ])
}

/// `newton_residual_and_jacobian`: the rows of c(θ) of the loops left to
/// Newton and their J_cp columns of the joints left (eq. 2, 5), and the count
/// of the closed form's body for the header.
fn newton_block(
    gen: &Gen,
    mixed: &Mixed,
) -> Result<(Function, crate::ir::opcount::OpCount), NonFiniteConstant> {
    let inputs = gen.inputs;
    let (m, k) = (inputs.mechanism, inputs.kinematics);
    let outputs = block_ids(k, mixed, true);
    let n = mixed.newton.len();
    let f = GraphFn::new(
        "newton_residual_and_jacobian",
        &[
            " The rows of c(θ) of the loops that [`solve_closure_mixed`] leaves to",
            " Newton ([`NEWTON_ROWS`]) and their J_cp columns of the joints left",
            " ([`NEWTON_PASSIVE`]) together: one of its Newton steps (eq. 2, 5).",
        ],
        outputs,
        Shape::Tuple(vec![
            Shape::Vector {
                len: n,
                len_ty: quote! { N_NEWTON },
            },
            Shape::matrix(n, n, quote! { N_NEWTON }, quote! { N_NEWTON }),
        ]),
    );
    let names: Vec<String> = m.joints.iter().map(|j| j.name.clone()).collect();
    let names = super::emit::Names::of_inputs(&names, inputs.trig, inputs.constants);
    let function = graph_fn(&k.graph, &names, &f, &TokenStream::new())?;
    let cf = &mixed.closed_form;
    let body: Vec<Id> = cf.margins.iter().chain(&cf.passive).copied().collect();
    Ok((function, crate::ir::opcount::OpCount::of(&cf.graph, &body)))
}

/// The block's nodes in the kinematics graph: its residual rows (when
/// `residual`), then its Jacobian row-major.
fn block_ids(k: &crate::ir::Kinematics, mixed: &Mixed, residual: bool) -> Vec<Id> {
    let rows = mixed.rows.iter();
    let c = rows.clone().filter(|_| residual).map(|&r| k.residual[r]);
    let jac = rows.flat_map(|&r| {
        mixed
            .newton
            .iter()
            .map(move |&j| k.constraint_jacobian[r][j])
    });
    c.chain(jac).collect()
}

/// det J_cp of the block at the assembled home.
fn det_at_home(k: &crate::ir::Kinematics, home: &[f64], mixed: &Mixed) -> f64 {
    let mut values = Tape::new(&k.graph, &block_ids(k, mixed, false)).eval(home, &[]);
    mechgen_runtime::determinant_slice(&mut values, mixed.newton.len())
}

/// The diagonal blocks of the Newton block (loops of it solved in sequence).
fn sub_blocks(k: &crate::ir::Kinematics, mixed: &Mixed) -> Option<(Vec<usize>, Vec<usize>)> {
    let pattern: Vec<BTreeSet<usize>> = mixed
        .rows
        .iter()
        .map(|&r| {
            (0..mixed.newton.len())
                .filter(|&c| k.graph.value(k.constraint_jacobian[r][mixed.newton[c]]) != Some(0.0))
                .collect()
        })
        .collect();
    blocks(&pattern, mixed.newton.len())
}

/// The doc comment of `solve_closure_mixed`: which joints come in closed
/// form, which by Newton, and why.
fn doc(m: &Mechanism, mixed: &Mixed) -> Vec<TokenStream> {
    let names = |js: &[usize]| {
        let v: Vec<&str> = js.iter().map(|&j| m.joints[j].name.as_str()).collect();
        v.join(", ")
    };
    let lines = [
        " The passive joints from the active ones, part in closed form and part by".to_string(),
        " Newton (Remark 2 where only some loops have a closed form; eq. 2, 5, 7):".to_string(),
        format!(
            " {} in closed form by the dyads of [`DYADS`] on `branch`",
            names(&mixed.solved)
        ),
        " ([`BRANCH`] for home's mode; revolute angles within π of home), then".to_string(),
        format!(
            " {} by Newton from their `warm_start` values on the rows",
            names(&mixed.newton)
        ),
        " of the other loops, which no dyad closes ([`newton_residual_and_jacobian`],".to_string(),
        " the closed form's joints substituted). Errors: `OutsideWorkspace` of the".to_string(),
        " first dyad whose square root has a negative (or NaN) argument; Newton's".to_string(),
        " `SolveError` (steps of at most `options.max_step`, angles within π of".to_string(),
        " the warm start, det of the block's J_cp of one sign from the warm start to".to_string(),
        " the solution); `BranchChanged` with `block` = [`N_DYADS`] when that det at".to_string(),
        " the solution has not the sign of `newton_branch` ([`NEWTON_BRANCH`] for".to_string(),
        " home's mode). `residual` is Newton's (the dyads' rows close to rounding).".to_string(),
    ];
    lines.iter().map(|l| quote! { #[doc = #l] }).collect()
}
