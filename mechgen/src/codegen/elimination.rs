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
//! [`plan`] counts the operations of this solve and of the dense path
//! (`lu_solve::<n_p, n_a>` plus the dense J_mp·X), so that the generator can
//! pick the cheaper; both counts are written into the generated header.

use crate::ir::opcount::OpCount;
use crate::ir::{Graph, Id, NodeMatrix};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeSet;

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

fn is_zero(g: &Graph, id: Id) -> bool {
    g.value(id) == Some(0.0)
}

fn pattern(g: &Graph, m: &NodeMatrix) -> Vec<BTreeSet<usize>> {
    m.iter()
        .map(|row| {
            row.iter()
                .enumerate()
                .filter(|(_, &id)| !is_zero(g, id))
                .map(|(j, _)| j)
                .collect()
        })
        .collect()
}

/// A pivot that needs no run-time choice: an untouched, not yet pivoted row
/// of J_cp whose nonzero entries are all constants (e.g. the angular row of
/// a planar loop of revolute joints, ±1), pivoting on its largest entry, so
/// that every ratio `a_rj / a_rk` is at most 1 in magnitude (the growth bound
/// of partial pivoting, by columns within the row). The row, the column and
/// the row's values.
fn constant_pivot(
    g: &Graph,
    jcp: &NodeMatrix,
    a_pat: &[BTreeSet<usize>],
    pivoted: &[bool],
    touched: &[bool],
) -> Option<(usize, usize, std::collections::BTreeMap<usize, f64>)> {
    (0..a_pat.len())
        .filter(|&i| !pivoted[i] && !touched[i] && !a_pat[i].is_empty())
        .find_map(|i| {
            let values: std::collections::BTreeMap<usize, f64> = a_pat[i]
                .iter()
                .map(|&j| g.value(jcp[i][j]).map(|v| (j, v)))
                .collect::<Option<_>>()?;
            let (&col, _) = values
                .iter()
                .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()).then(y.0.cmp(x.0)))?;
            Some((i, col, values))
        })
}

/// The largest of `terms` as a balanced tree of `max` (depth log₂ of their
/// number, not one long dependency chain); zero for none.
fn max_tree(mut terms: Vec<TokenStream>) -> TokenStream {
    if terms.is_empty() {
        return quote! { T::ZERO };
    }
    while terms.len() > 1 {
        let mut next = Vec::with_capacity(terms.len().div_ceil(2));
        let mut it = terms.into_iter();
        while let Some(a) = it.next() {
            next.push(match it.next() {
                Some(b) => quote! { (#a).max(#b) },
                None => a,
            });
        }
        terms = next;
    }
    terms.pop().unwrap_or_default()
}

fn lit(v: usize) -> Literal {
    Literal::usize_unsuffixed(v)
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

/// [`plan`] for the right-hand sides `jca` and the function described by `solve`.
// Index loops over rows and right-hand-side columns mirror the elimination.
#[allow(clippy::needless_range_loop)]
pub fn plan_named(
    g: &Graph,
    jcp: &NodeMatrix,
    jca: &NodeMatrix,
    jmp: &NodeMatrix,
    solve: &Solve,
) -> Option<Plan> {
    let rows = jcp.len();
    let n = jcp.first().map_or(0, |r| r.len());
    let na = jca.first().map_or(0, |r| r.len());
    let tw = jmp.len();
    let square = rows == n;
    if n == 0 || rows < n || jcp.iter().any(|r| r.len() != n) {
        return None;
    }
    let mut a_pat = pattern(g, jcp);
    let mut b_pat = pattern(g, jca);
    let jmp_pat = pattern(g, jmp);

    let a = |i: usize, j: usize| format_ident!("a{}_{}", i, j);
    let b = |i: usize, m: usize| format_ident!("b{}_{}", i, m);
    let x = |j: usize, m: usize| format_ident!("x{}_{}", j, m);

    let mut stmts: Vec<TokenStream> = Vec::new();
    let mut count = OpCount::default();
    let mut selects = 0usize;

    // Finiteness and scale, read from the inputs; each row's nonzero entries
    // are loaded into locals only when the elimination first reaches the row,
    // so that the locals live one block at a time.
    let mut finite = Vec::new();
    let mut scale = Vec::new();
    for i in 0..rows {
        let li = lit(i);
        for &j in &a_pat[i] {
            let lj = lit(j);
            finite.push(quote! { jcp[#li][#lj].is_finite() });
            scale.push(quote! { jcp[#li][#lj].abs() });
        }
        for &m in &b_pat[i] {
            let lm = lit(m);
            finite.push(quote! { jca[#li][#lm].is_finite() });
        }
    }
    let mut loaded = vec![false; rows];
    // (A constant pivot row loads its right-hand sides only: its entries
    // become literals.)
    let load = |i: usize, a_pat: &[BTreeSet<usize>], b_pat: &[BTreeSet<usize>], constant: bool| {
        let li = lit(i);
        let la = a_pat[i].iter().filter(|_| !constant).map(|&j| {
            let (v, lj) = (a(i, j), lit(j));
            quote! { let mut #v = jcp[#li][#lj]; }
        });
        let lb = b_pat[i].iter().map(|&m| {
            let (v, lm) = (b(i, m), lit(m));
            quote! { let mut #v = jca[#li][#lm]; }
        });
        quote! { #(#la)* #(#lb)* }
    };
    let finite = if finite.is_empty() {
        quote! { true }
    } else {
        quote! { #(#finite)&* }
    };
    stmts.push(quote! {
        if !(#finite) {
            return Err(::mechgen_runtime::Singular::non_finite());
        }
    });
    let scale = max_tree(scale);
    stmts.push(quote! { let scale = #scale; });
    let nl = Literal::f64_unsuffixed(rows as f64);
    stmts.push(quote! { let tol = T::from_f64(#nl) * T::EPSILON * scale; });

    // Elimination, in a fixed column order.
    let mut pivoted = vec![false; rows];
    // Rows updated by an earlier step (no longer their constants).
    let mut touched = vec![false; rows];
    let mut done = vec![false; n];
    // (pivot slot, column, step, the pivot row's remaining columns, its rhs columns)
    let mut steps: Vec<(usize, usize, Vec<usize>, Vec<usize>)> = Vec::new();
    for k in 0..n {
        let candidates = |col: usize, a_pat: &[BTreeSet<usize>]| -> Vec<usize> {
            (0..rows)
                .filter(|&i| !pivoted[i] && a_pat[i].contains(&col))
                .collect()
        };
        let key = |c: usize| {
            let cand = candidates(c, &a_pat);
            let union: BTreeSet<usize> = cand
                .iter()
                .flat_map(|&i| a_pat[i].iter().copied())
                .collect();
            (cand.is_empty(), cand.len(), union.len(), c)
        };
        let col = (0..n).filter(|&c| !done[c]).min_by_key(|&c| key(c))?;
        // A constant pivot row where it costs no more fill than the
        // minimum-degree column (square systems only).
        let constant = square
            .then(|| constant_pivot(g, jcp, &a_pat, &pivoted, &touched))
            .flatten()
            .filter(|&(_, c, _)| {
                let (kc, km) = (key(c), key(col));
                (kc.0, kc.1, kc.2) <= (km.0, km.1, km.2)
            });
        let col = constant.as_ref().map_or(col, |&(_, c, _)| c);
        let mut cand = candidates(col, &a_pat);
        if cand.is_empty() {
            return None;
        }
        if let Some((r, _, _)) = &constant {
            cand.retain(|i| i != r);
            cand.insert(0, *r);
        }
        let union: BTreeSet<usize> = cand
            .iter()
            .flat_map(|&i| a_pat[i].iter().copied())
            .collect();
        let union_b: BTreeSet<usize> = cand
            .iter()
            .flat_map(|&i| b_pat[i].iter().copied())
            .collect();
        for &i in &cand {
            if !loaded[i] {
                let is_pivot = constant.as_ref().is_some_and(|&(r, _, _)| r == i);
                stmts.push(load(i, &a_pat, &b_pat, is_pivot));
                loaded[i] = true;
            }
        }
        // Every candidate row holds the union pattern (rows may be swapped).
        for &i in &cand {
            for &j in &union {
                if !a_pat[i].contains(&j) && constant.as_ref().is_none_or(|&(r, _, _)| r != i) {
                    let v = a(i, j);
                    stmts.push(quote! { let mut #v = T::ZERO; });
                }
            }
            for &m in &union_b {
                if !b_pat[i].contains(&m) {
                    let v = b(i, m);
                    stmts.push(quote! { let mut #v = T::ZERO; });
                }
            }
            a_pat[i] = union.clone();
            b_pat[i] = union_b.clone();
        }
        let p = cand[0];
        let pc = a(p, col);
        let inv = format_ident!("inv{}", k);
        let kl = lit(k);
        let rest: Vec<usize> = union.iter().copied().filter(|&j| j != col).collect();
        let rest_b: Vec<usize> = union_b.iter().copied().collect();
        let check = quote! {
            let m = #pc.abs();
            if !(m > tol) {
                return Err(if m.is_finite() {
                    ::mechgen_runtime::Singular { pivot: #kl, magnitude: m }
                } else {
                    ::mechgen_runtime::Singular::non_finite()
                });
            }
            let #inv = T::ONE / #pc;
        };
        if let Some((_, _, values)) = &constant {
            // The pivot row is constant: its entries are literals, the
            // reciprocal is exact, no test and no swap are needed.
            let value = |j: usize| values.get(&j).copied().unwrap_or(0.0);
            for &j in &rest {
                let (v, w) = (a(p, j), Literal::f64_unsuffixed(value(j)));
                stmts.push(quote! { let #v = T::from_f64(#w); });
            }
            let w = Literal::f64_unsuffixed(1.0 / value(col));
            stmts.push(quote! { let #inv = T::from_f64(#w); });
            for &i in &cand[1..] {
                let l = format_ident!("l{}_{}", k, i);
                let ic = a(i, col);
                stmts.push(match 1.0 / value(col) {
                    1.0 => quote! { let #l = #ic; },
                    -1.0 => quote! { let #l = -#ic; },
                    _ => {
                        count.mul += 1;
                        quote! { let #l = #ic * #inv; }
                    }
                });
                for &j in &rest {
                    let (t, sv) = (a(i, j), a(p, j));
                    match value(j) {
                        0.0 => continue,
                        1.0 => stmts.push(quote! { #t = #t - #l; }),
                        -1.0 => stmts.push(quote! { #t = #t + #l; }),
                        _ => {
                            count.mul += 1;
                            stmts.push(quote! { #t = #t - #l * #sv; });
                        }
                    }
                    count.add += 1;
                }
                for &m in &rest_b {
                    let (t, sv) = (b(i, m), b(p, m));
                    stmts.push(quote! { #t = #t - #l * #sv; });
                    count.mul += 1;
                    count.add += 1;
                }
                a_pat[i].remove(&col);
                touched[i] = true;
            }
        } else if square {
            // Partial pivoting: the largest candidate moves to the pivot slot.
            for &c in &cand[1..] {
                let cc = a(c, col);
                // A conditional exchange of the two rows, as selects.
                let pairs: Vec<_> = union
                    .iter()
                    .map(|&j| (a(p, j), a(c, j)))
                    .chain(union_b.iter().map(|&m| (b(p, m), b(c, m))))
                    .collect();
                let sw = pairs.iter().map(|(u, v)| {
                    quote! { let (mut #u, mut #v) = if swap { (#v, #u) } else { (#u, #v) }; }
                });
                stmts.push(quote! {
                    let swap = #cc.abs() > #pc.abs();
                    #(#sw)*
                });
                selects += pairs.len();
            }
            stmts.push(check);
            count.div += 1;
            for &i in &cand[1..] {
                let l = format_ident!("l{}_{}", k, i);
                let ic = a(i, col);
                stmts.push(quote! { let #l = #ic * #inv; });
                count.mul += 1;
                for &j in &rest {
                    let (t, s) = (a(i, j), a(p, j));
                    stmts.push(quote! { #t = #t - #l * #s; });
                    count.mul += 1;
                    count.add += 1;
                }
                for &m in &rest_b {
                    let (t, s) = (b(i, m), b(p, m));
                    stmts.push(quote! { #t = #t - #l * #s; });
                    count.mul += 1;
                    count.add += 1;
                }
                a_pat[i].remove(&col);
                touched[i] = true;
            }
        } else {
            // Least squares (n_p < r): Givens rotations of the pivot row with
            // each other candidate zero the column; orthogonal, so the
            // remaining rows carry the residual and X = J_cp⁺ J_ca.
            for &i in &cand[1..] {
                let ic = a(i, col);
                let (c, sn) = (format_ident!("c{}_{}", k, i), format_ident!("s{}_{}", k, i));
                stmts.push(quote! {
                    let (#c, #sn, rr) = ::mechgen_runtime::block::givens(#pc, #ic);
                    #pc = rr;
                });
                count.sqrt += 1;
                count.div += 1;
                count.mul += 4;
                count.add += 1;
                let pairs = rest
                    .iter()
                    .map(|&j| (a(p, j), a(i, j)))
                    .chain(rest_b.iter().map(|&m| (b(p, m), b(i, m))));
                for (u, v) in pairs {
                    stmts.push(quote! {
                        let t = #u;
                        #u = #c * t + #sn * #v;
                        #v = #c * #v - #sn * t;
                    });
                    count.mul += 4;
                    count.add += 2;
                }
                a_pat[i].remove(&col);
            }
            stmts.push(check);
            count.div += 1;
        }
        pivoted[p] = true;
        done[col] = true;
        steps.push((p, col, rest, rest_b));
    }

    // Back substitution, last step first; the cost of each row of X kept
    // apart, for the count of the J̄ path (which needs only the rows of X
    // that J_mp multiplies, and the rows those depend on).
    let elimination = count;
    let mut row_cost = vec![OpCount::default(); n];
    let mut x_pat = vec![vec![false; na]; n];
    for (k, (p, col, rest, rest_b)) in steps.iter().enumerate().rev() {
        let inv = format_ident!("inv{}", k);
        let before = count;
        for m in 0..na {
            let terms: Vec<usize> = rest.iter().copied().filter(|&j| x_pat[j][m]).collect();
            let has_b = rest_b.contains(&m);
            if terms.is_empty() && !has_b {
                continue;
            }
            let mut e = if has_b {
                let v = b(*p, m);
                Some(quote! { #v })
            } else {
                None
            };
            for &j in &terms {
                let (u, v) = (a(*p, j), x(j, m));
                e = Some(match e {
                    Some(e) => {
                        count.add += 1;
                        quote! { #e - #u * #v }
                    }
                    None => quote! { -(#u * #v) },
                });
                count.mul += 1;
            }
            let e = e.expect("a term or the right side");
            // A sum is parenthesised; a lone entry or product is not.
            let e = if terms.len() > usize::from(!has_b) {
                quote! { (#e) }
            } else {
                e
            };
            let xv = x(*col, m);
            stmts.push(quote! { let #xv = #e * #inv; });
            count.mul += 1;
            x_pat[*col][m] = true;
        }
        row_cost[*col] = OpCount {
            add: count.add - before.add,
            mul: count.mul - before.mul,
            ..Default::default()
        };
    }
    let mut needed: Vec<bool> = (0..n)
        .map(|j| jmp_pat.iter().any(|r| r.contains(&j)))
        .collect();
    for (_, col, rest, _) in &steps {
        if needed[*col] {
            for &j in rest {
                needed[j] = true;
            }
        }
    }
    let mut jbar_count = elimination;
    for (j, c) in row_cost.iter().enumerate() {
        if needed[j] {
            jbar_count = jbar_count.plus(*c);
        }
    }
    let mut rows_x = Vec::new();
    for (j, xr) in x_pat.iter().enumerate() {
        let mut row = Vec::new();
        for (m, &nz) in xr.iter().enumerate() {
            if nz {
                let v = x(j, m);
                row.push(quote! { #v });
            } else {
                row.push(quote! { T::ZERO });
            }
        }
        rows_x.push(quote! { [#(#row),*] });
    }
    let name = format_ident!("{}", solve.name);
    let columns = &solve.columns;
    let doc = format!("{} by the structured", solve.doc);
    let function = quote! {
        #[doc = #doc]
        /// elimination of this mechanism: over the structurally nonzero
        /// entries only, in a fixed column order, straight-line (partial
        /// pivoting when n_p = r, Givens rotations when n_p < r). The error, with
        /// the step and its pivot, where J_cp is (numerically) rank deficient
        /// (an actuator singularity), or for non-finite input. The callers
        /// check their results for overflow; unused entries of X are dead code
        /// once this is inlined.
        #[inline(always)]
        // Every loaded entry is `let mut` and updated by the pattern of the
        // step; a swap may leave an entry unread afterwards. `!(m > tol)` on
        // purpose: a NaN pivot is an error too. `a = a - l * b` rather than
        // `-=`: the 6-UPS's J̄ measured 1.5x slower with the helper and `-=`.
        #[allow(
            unused_mut,
            unused_assignments,
            clippy::neg_cmp_op_on_partial_ord,
            clippy::assign_op_pattern
        )]
        pub fn #name<T: Real>(
            jcp: &Matrix<T, N_CONSTRAINTS, N_PASSIVE>,
            jca: &Matrix<T, N_CONSTRAINTS, #columns>,
        ) -> Result<Matrix<T, N_PASSIVE, #columns>, ::mechgen_runtime::Singular<T>> {
            #(#stmts)*
            Ok([#(#rows_x),*])
        }
    };

    let solve = count;
    let mut count = jbar_count;
    // J̄ = J_ma − J_mp X over the nonzero products.
    let mut jrows = Vec::new();
    for (i, jp) in jmp_pat.iter().enumerate().take(tw) {
        let li = lit(i);
        let mut row = Vec::new();
        for m in 0..na {
            let lm = lit(m);
            let mut e = quote! { jma[#li][#lm] };
            for &j in jp {
                if x_pat[j][m] {
                    let lj = lit(j);
                    e = quote! { #e - jmp[#li][#lj] * x[#lj][#lm] };
                    count.mul += 1;
                    count.add += 1;
                }
            }
            row.push(e);
        }
        jrows.push(quote! { [#(#row),*] });
    }
    let jbar = quote! { [#(#jrows),*] };
    let jbar_reads_x = count != jbar_count;
    Some(Plan {
        function,
        jbar,
        structured: count,
        solve,
        dense: dense_count(rows, n, na, tw),
        selects,
        jbar_reads_x,
    })
}
