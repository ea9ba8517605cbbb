//! A structured solve of J_cp X = J_ca for n_p = r, using what the generator
//! knows: which entries of J_cp, J_ca and J_mp are structurally zero (constant
//! zero nodes of the graph). For a parallel platform, each leg's passive
//! joints appear only in that leg's constraint rows (plus the reference
//! chain's columns in every block), so J_cp is an arrowhead of blocks.
//!
//! The solve is Gaussian elimination with partial pivoting in a column order
//! fixed at generation time (greedy minimum degree: the column with the fewest
//! candidate rows first, so each leg's own columns go before the shared ones
//! and fill stays inside the blocks), emitted as straight-line code:
//!
//! - the pivot of each step is chosen at run time among the rows that can hold
//!   a nonzero in that column, by magnitude (conditional row swaps), so it is
//!   as stable as the runtime's dense `lu_solve` on the column-permuted matrix;
//! - every pivot is tested against `n_p·ε·max|J_cp|` before its reciprocal is
//!   taken, so no division by zero is possible: a failed test returns the
//!   typed [`Singular`](mechgen_runtime) error with the step and magnitude,
//!   non-finite input or output returns `Singular::non_finite()`, exactly the
//!   contract of `lu_solve`;
//! - no loop, no index, no allocation: the locals are the nonzero entries.
//!
//! Planning and emission are apart: `structure.rs` computes the
//! [`EliminationPlan`] (column order, pivots, fill, back substitution, the
//! J̄ products and their counts) as plain data from the structure only;
//! `emit.rs` turns it into the straight-line tokens.
//!
//! [`plan`] counts the operations of this solve and of the dense path
//! (`lu_solve::<n_p, n_a>` plus the dense J_mp·X), so that the generator can
//! pick the cheaper; both counts are written into the generated header.

mod emit;
mod structure;
#[cfg(test)]
mod tests;

use crate::ir::opcount::OpCount;
use crate::ir::{Graph, NodeMatrix};
use proc_macro2::TokenStream;
use quote::quote;
use structure::EliminationPlan;

/// Floating-point operations of a count (the selection criterion).
pub fn flops(c: OpCount) -> usize {
    c.add + c.mul + c.div + c.sqrt
}

/// The dense path: the runtime's `lu_solve` (`lstsq` when r > n) and the
/// dense J_mp·X (`tw`×`n`·`n`×`m`).
pub fn dense_count(r: usize, n: usize, m: usize, tw: usize) -> OpCount {
    let solve = if r == n {
        OpCount::lu_solve(n, m)
    } else {
        OpCount::lstsq(r, n, m)
    };
    solve.plus(OpCount::sub_mul(tw, n, m))
}

/// A structured solve, ready to emit.
pub struct Plan {
    /// The generated `solve_jcp` function.
    pub function: TokenStream,
    /// The value of J̄ = J_ma − J_mp X, using only the nonzero terms, as an
    /// expression over `jma`, `jmp` and `x`.
    pub jbar: TokenStream,
    /// The work of J̄: the elimination, the rows of X that J_mp needs, and
    /// the nonzero J_mp·X products.
    pub structured: OpCount,
    /// The work of `solve_jcp` alone.
    pub solve: OpCount,
    /// The work of the dense path.
    pub dense: OpCount,
    /// The selects of those swaps (one per exchanged pair of entries), work
    /// that `structured` does not count.
    pub selects: usize,
    /// Whether `jbar` reads `jmp` and `x` (not where J_mp is structurally 0).
    pub jbar_reads_x: bool,
}

/// Plan the structured solve for J_cp (r × n_p, r = n_p), J_ca (r × n_a) and
/// J_mp (tw × n_p); `None` if J_cp is structurally singular.
pub fn plan(g: &Graph, jcp: &NodeMatrix, jca: &NodeMatrix, jmp: &NodeMatrix) -> Option<Plan> {
    plan_named(g, jcp, jca, jmp, &Solve::jcp())
}

/// The generated function's name, doc and the constant naming its number of
/// right-hand sides.
pub struct Solve {
    pub name: &'static str,
    pub doc: &'static str,
    pub columns: TokenStream,
}

impl Solve {
    /// `solve_jcp`: X = J_cp⁻¹ J_ca, for J̄ and C.
    pub fn jcp() -> Solve {
        Solve {
            name: "solve_jcp",
            doc: " X = J_cp⁻¹ J_ca (eq. 7; J_cp⁺ J_ca when n_p < r)",
            columns: quote! { N_ACTIVE },
        }
    }

    /// `solve_newton`: J_cp Δ = b for one right-hand side, the Newton step of
    /// `solve_closure` (b = −c).
    pub fn newton() -> Solve {
        Solve {
            name: "solve_newton",
            doc:
                " Δ = J_cp⁻¹ b (J_cp⁺ b when n_p < r), one Newton step of [`solve_closure`] (eq. 5)",
            columns: quote! { 1 },
        }
    }
}

/// [`plan`] for the right-hand sides `jca` and the function described by
/// `solve`: the [`EliminationPlan`] from the structure, then its emission.
pub fn plan_named(
    g: &Graph,
    jcp: &NodeMatrix,
    jca: &NodeMatrix,
    jmp: &NodeMatrix,
    solve: &Solve,
) -> Option<Plan> {
    let plan = EliminationPlan::new(g, jcp, jca, jmp)?;
    let na = jca.first().map_or(0, |r| r.len());
    let n = jcp.first().map_or(0, |r| r.len());
    Some(Plan {
        function: emit::function(&plan, solve),
        jbar: emit::jbar(&plan),
        structured: plan.count.structured,
        solve: plan.count.solve,
        dense: dense_count(plan.rows, n, na, jmp.len()),
        selects: plan.count.selects,
        jbar_reads_x: plan.jbar_reads_x(),
    })
}
