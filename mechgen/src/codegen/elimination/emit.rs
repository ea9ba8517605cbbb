//! The emitter of an [`EliminationPlan`]: straight-line tokens for the
//! structured `solve_jcp`/`solve_newton` (eq. 7, eq. 5) and the value of
//! J̄ = J_ma − J_mp X (eq. 8) over the nonzero products. It decides nothing:
//! every entry, pivot and term comes from the plan.

use super::structure::{EliminationPlan, Pivot, RowEntries, Step};
use super::Solve;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

fn lit(v: usize) -> Literal {
    Literal::usize_unsuffixed(v)
}

/// Entry (i, j) of the eliminated J_cp.
fn a(i: usize, j: usize) -> Ident {
    format_ident!("a{}_{}", i, j)
}

/// Entry (i, m) of the eliminated J_ca.
fn b(i: usize, m: usize) -> Ident {
    format_ident!("b{}_{}", i, m)
}

/// Entry (j, m) of X.
fn x(j: usize, m: usize) -> Ident {
    format_ident!("x{}_{}", j, m)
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

/// The finiteness test of the inputs and the tolerance `n_p·ε·max|J_cp|`
/// (r·ε·max|J_cp| when n_p < r), over the nonzero entries.
fn prologue(plan: &EliminationPlan) -> TokenStream {
    let mut finite = Vec::new();
    let mut scale = Vec::new();
    for (i, (ra, rb)) in plan.jcp.iter().zip(&plan.jca).enumerate() {
        let li = lit(i);
        for &j in ra {
            let lj = lit(j);
            finite.push(quote! { jcp[#li][#lj].is_finite() });
            scale.push(quote! { jcp[#li][#lj].abs() });
        }
        for &m in rb {
            let lm = lit(m);
            finite.push(quote! { jca[#li][#lm].is_finite() });
        }
    }
    let finite = if finite.is_empty() {
        quote! { true }
    } else {
        quote! { #(#finite)&* }
    };
    let scale = max_tree(scale);
    let nl = Literal::f64_unsuffixed(plan.rows as f64);
    quote! {
        if !(#finite) {
            return Err(::mechgen_runtime::Singular::non_finite());
        }
        let scale = #scale;
        let tol = T::from_f64(#nl) * T::EPSILON * scale;
    }
}

/// The loads of the rows a step reaches first, then its zero fill.
fn loads_and_fill(s: &Step) -> TokenStream {
    let load = s.loads.iter().map(|RowEntries { row, jcp, jca }| {
        let li = lit(*row);
        let la = jcp.iter().map(|&j| {
            let (v, lj) = (a(*row, j), lit(j));
            quote! { let mut #v = jcp[#li][#lj]; }
        });
        let lb = jca.iter().map(|&m| {
            let (v, lm) = (b(*row, m), lit(m));
            quote! { let mut #v = jca[#li][#lm]; }
        });
        quote! { #(#la)* #(#lb)* }
    });
    let fill = s.fill.iter().map(|RowEntries { row, jcp, jca }| {
        let va = jcp.iter().map(|&j| a(*row, j));
        let vb = jca.iter().map(|&m| b(*row, m));
        quote! { #(let mut #va = T::ZERO;)* #(let mut #vb = T::ZERO;)* }
    });
    quote! { #(#load)* #(#fill)* }
}

/// The pivot test against `tol` (a typed `Singular` error with the step and
/// magnitude) and the reciprocal `inv_k`.
fn check(k: usize, pc: &Ident) -> TokenStream {
    let (kl, inv) = (lit(k), format_ident!("inv{}", k));
    quote! {
        let m = #pc.abs();
        if !(m > tol) {
            return Err(if m.is_finite() {
                ::mechgen_runtime::Singular { pivot: #kl, magnitude: m }
            } else {
                ::mechgen_runtime::Singular::non_finite()
            });
        }
        let #inv = T::ONE / #pc;
    }
}

/// `t = t − l·s` for the entries `rest` of A and `union_b` of B of row `i`
/// against the pivot row `p`.
fn update(s: &Step, i: usize, l: &Ident) -> TokenStream {
    let p = s.pivot_row();
    let ua = s.rest.iter().map(|&j| (a(i, j), a(p, j)));
    let ub = s.union_b.iter().map(|&m| (b(i, m), b(p, m)));
    let u = ua.chain(ub).map(|(t, v)| quote! { #t = #t - #l * #v; });
    quote! { #(#u)* }
}

/// A step on a constant pivot row: literal entries, an exact reciprocal,
/// multipliers and updates that skip the zeros and ±1 of the row.
fn constant_step(
    k: usize,
    s: &Step,
    values: &std::collections::BTreeMap<usize, f64>,
) -> TokenStream {
    let (p, col) = (s.pivot_row(), s.column);
    let value = |j: usize| Step::constant(values, j);
    let inv = format_ident!("inv{}", k);
    let row = s.rest.iter().map(|&j| {
        let (v, w) = (a(p, j), Literal::f64_unsuffixed(value(j)));
        quote! { let #v = T::from_f64(#w); }
    });
    let w = Literal::f64_unsuffixed(1.0 / value(col));
    let mut out = quote! { #(#row)* let #inv = T::from_f64(#w); };
    for &i in &s.candidates[1..] {
        let l = format_ident!("l{}_{}", k, i);
        let ic = a(i, col);
        out.extend(match 1.0 / value(col) {
            1.0 => quote! { let #l = #ic; },
            -1.0 => quote! { let #l = -#ic; },
            _ => quote! { let #l = #ic * #inv; },
        });
        for &j in &s.rest {
            let (t, sv) = (a(i, j), a(p, j));
            out.extend(match value(j) {
                0.0 => continue,
                1.0 => quote! { #t = #t - #l; },
                -1.0 => quote! { #t = #t + #l; },
                _ => quote! { #t = #t - #l * #sv; },
            });
        }
        for &m in &s.union_b {
            let (t, sv) = (b(i, m), b(p, m));
            out.extend(quote! { #t = #t - #l * #sv; });
        }
    }
    out
}

/// A step with partial pivoting: conditional exchanges (as selects) bring
/// the largest candidate to the pivot slot, then the test and the updates.
fn partial_step(k: usize, s: &Step) -> TokenStream {
    let (p, col) = (s.pivot_row(), s.column);
    let pc = a(p, col);
    let mut out = TokenStream::new();
    for &c in &s.candidates[1..] {
        let cc = a(c, col);
        let pa = s.union.iter().map(|&j| (a(p, j), a(c, j)));
        let pb = s.union_b.iter().map(|&m| (b(p, m), b(c, m)));
        let sw = pa.chain(pb).map(|(u, v)| {
            quote! { let (mut #u, mut #v) = if swap { (#v, #u) } else { (#u, #v) }; }
        });
        out.extend(quote! {
            let swap = #cc.abs() > #pc.abs();
            #(#sw)*
        });
    }
    out.extend(check(k, &pc));
    let inv = format_ident!("inv{}", k);
    for &i in &s.candidates[1..] {
        let l = format_ident!("l{}_{}", k, i);
        let ic = a(i, col);
        out.extend(quote! { let #l = #ic * #inv; });
        out.extend(update(s, i, &l));
    }
    out
}

/// A least-squares step (n_p < r): Givens rotations of the pivot row with
/// each other candidate zero the column; orthogonal, so the remaining rows
/// carry the residual and X = J_cp⁺ J_ca.
fn givens_step(k: usize, s: &Step) -> TokenStream {
    let (p, col) = (s.pivot_row(), s.column);
    let pc = a(p, col);
    let mut out = TokenStream::new();
    for &i in &s.candidates[1..] {
        let ic = a(i, col);
        let (c, sn) = (format_ident!("c{}_{}", k, i), format_ident!("s{}_{}", k, i));
        out.extend(quote! {
            let (#c, #sn, rr) = ::mechgen_runtime::block::givens(#pc, #ic);
            #pc = rr;
        });
        let pa = s.rest.iter().map(|&j| (a(p, j), a(i, j)));
        let pb = s.union_b.iter().map(|&m| (b(p, m), b(i, m)));
        for (u, v) in pa.chain(pb) {
            out.extend(quote! {
                let t = #u;
                #u = #c * t + #sn * #v;
                #v = #c * #v - #sn * t;
            });
        }
    }
    out.extend(check(k, &pc));
    out
}

/// The back substitution: each nonzero entry of X from its right-hand side
/// and the nonzero terms, times the pivot's reciprocal.
fn back_substitution(plan: &EliminationPlan) -> TokenStream {
    let stmts = plan.back.iter().map(|sub| {
        let s = &plan.steps[sub.step];
        let (p, m) = (s.pivot_row(), sub.m);
        let mut e = sub.has_b.then(|| {
            let v = b(p, m);
            quote! { #v }
        });
        for &j in &sub.terms {
            let (u, v) = (a(p, j), x(j, m));
            e = Some(match e {
                Some(e) => quote! { #e - #u * #v },
                None => quote! { -(#u * #v) },
            });
        }
        let e = e.unwrap_or_default();
        // A sum is parenthesised; a lone entry or product is not.
        let e = if sub.terms.len() > usize::from(!sub.has_b) {
            quote! { (#e) }
        } else {
            e
        };
        let (xv, inv) = (x(s.column, m), format_ident!("inv{}", sub.step));
        quote! { let #xv = #e * #inv; }
    });
    quote! { #(#stmts)* }
}

/// The body of the solve: prologue, the steps, the back substitution, X.
fn body(plan: &EliminationPlan) -> TokenStream {
    let mut out = prologue(plan);
    for (k, s) in plan.steps.iter().enumerate() {
        out.extend(loads_and_fill(s));
        out.extend(match &s.pivot {
            Pivot::Constant(values) => constant_step(k, s, values),
            Pivot::Partial => partial_step(k, s),
            Pivot::Givens => givens_step(k, s),
        });
    }
    out.extend(back_substitution(plan));
    let rows_x = plan.x.iter().enumerate().map(|(j, xr)| {
        let row = xr.iter().enumerate().map(|(m, &nz)| {
            if nz {
                let v = x(j, m);
                quote! { #v }
            } else {
                quote! { T::ZERO }
            }
        });
        quote! { [#(#row),*] }
    });
    out.extend(quote! { Ok([#(#rows_x),*]) });
    out
}

/// The generated solve function described by `solve`.
pub(super) fn function(plan: &EliminationPlan, solve: &Solve) -> TokenStream {
    let name = format_ident!("{}", solve.name);
    let columns = &solve.columns;
    let doc = format!("{} by the structured", solve.doc);
    let body = body(plan);
    quote! {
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
            #body
        }
    }
}

/// J̄ = J_ma − J_mp X over the nonzero products, as an expression over
/// `jma`, `jmp` and `x`.
pub(super) fn jbar(plan: &EliminationPlan) -> TokenStream {
    let rows = plan.jbar.iter().enumerate().map(|(i, row)| {
        let li = lit(i);
        let row = row.iter().enumerate().map(|(m, terms)| {
            let lm = lit(m);
            let mut e = quote! { jma[#li][#lm] };
            for &j in terms {
                let lj = lit(j);
                e = quote! { #e - jmp[#li][#lj] * x[#lj][#lm] };
            }
            e
        });
        quote! { [#(#row),*] }
    });
    quote! { [#(#rows),*] }
}
