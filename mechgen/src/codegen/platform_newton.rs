//! The Newton step and the branch invariant of `solve_closure` for an L-leg
//! platform with L = `TWIST` legs (n_p = r) in O(L), by the legs' structure
//! (`analysis::legs`), instead of an elimination of the whole J_cp.
//!
//! Leg k ≥ 2 owns `TWIST` rows of the closure; they involve only the
//! reference leg's passive columns (A_k, the reference leg's Jacobian J_1,p)
//! and its own (B_k = −J_k,p, `TWIST × (TWIST − 1)`). The Newton step
//! J_cp Δ = −c (eq. 5) is, per leg, A_k Δ_1 + B_k Δ_k = −c_k. The left null
//! vector w_k of B_k (exterior products, `platform_schur`) removes Δ_k:
//! w_kᵀ A_k Δ_1 = −w_kᵀ c_k, one row per leg, so Δ_1 solves the
//! `(TWIST − 1)`-square system M Δ_1 = g (M's rows w_kᵀ A_k), and then each
//! Δ_k the consistent system B_k Δ_k = −c_k − A_k Δ_1, by a straight-line
//! modified Gram–Schmidt QR of B_k (no pivoting; the typed error where B_k
//! is rank deficient, a leg singularity).
//!
//! The same reduction gives det J_cp = σ · det M exactly: multiplying leg
//! k's rows by [B_k | w_k]⁻¹ (det = 1/|w_k|² > 0, from det[B_k | x] = w_kᵀx)
//! leaves the identity on Δ_k's columns and the row w_kᵀ A_k / |w_k|²;
//! eliminating the identities and moving those rows first leaves
//! det M / Π|w_k|². σ = ±1 is structural: the parity of J_cp's columns
//! taken leg by leg, of that row move ((−1)^(n L'(L'+1)/2), n = `TWIST` − 1,
//! L' = L − 1) and of the column order each w_k is computed in. So the
//! branch invariant (the sign of det J_cp, `newton::same_branch`) needs one
//! `(TWIST − 1)`-square determinant, no dense one.

use super::module::lit;
use super::platform_schur::{input, reorder, sparsest_order, Cell, Code};
use crate::analysis::legs::Legs;
use crate::ir::opcount::OpCount;
use crate::ir::{Graph, NodeMatrix};
use proc_macro2::TokenStream;
use quote::quote;

/// The per-leg Newton step and determinant, ready to emit.
pub struct Plan {
    /// `reciprocal_screws_by_legs`, `newton_step_by_legs` and
    /// `passive_determinant_by_legs`.
    pub functions: TokenStream,
    /// The work of one Newton step.
    pub step: OpCount,
}

/// Leg k's blocks of J_cp and the reduction's row for it.
struct LegRows {
    /// Its rows of J_cp.
    rows: Vec<usize>,
    /// A_k: its rows in the reference leg's passive columns.
    a: Vec<Vec<Cell>>,
    /// B_k with its columns in `order` (its passive columns, permuted).
    b: Vec<Vec<Cell>>,
    /// Which of J_cp's columns each column of `b` is.
    order: Vec<usize>,
    /// Whether that order is an odd permutation of the leg's columns.
    odd: bool,
}

/// (−1)^(number of inversions of `p`).
fn parity(p: &[usize]) -> bool {
    let inversions: usize = (0..p.len())
        .map(|i| (i + 1..p.len()).filter(|&j| p[j] < p[i]).count())
        .sum();
    inversions % 2 == 1
}

/// The legs' blocks of `jcp`, `None` unless the platform is square (L = TWIST).
fn leg_rows(g: &Graph, legs: &Legs, jcp: &NodeMatrix, tw: usize) -> Option<Vec<LegRows>> {
    let np = jcp.first().map_or(0, Vec::len);
    let l = legs.legs.len();
    if l != tw || np != l * (tw - 1) || jcp.len() != np {
        return None;
    }
    let name = quote! { jcp };
    let (reference, others) = legs.legs.split_first()?;
    others
        .iter()
        .map(|leg| {
            let rows = leg.rows.clone()?;
            let cells = |cols: &[usize]| -> Vec<Vec<Cell>> {
                rows.iter()
                    .map(|&r| cols.iter().map(|&c| input(g, jcp, &name, r, c)).collect())
                    .collect()
            };
            let b = cells(&leg.passive);
            let order = sparsest_order(&b);
            Some(LegRows {
                a: cells(&reference.passive),
                b: reorder(&b, &order),
                order: order.iter().map(|&j| leg.passive[j]).collect(),
                odd: parity(&order),
                rows,
            })
        })
        .collect()
}

/// The rows [w_kᵀ A_k] of M, with every leg's w_k (statements in `code`).
fn reduced_rows(code: &mut Code, legs: &[LegRows]) -> (Vec<Vec<Cell>>, Vec<Vec<Cell>>) {
    legs.iter()
        .map(|leg| {
            let w = code.left_null_vector(&leg.b);
            let n = leg.a.first().map_or(0, Vec::len);
            let row = (0..n)
                .map(|j| {
                    let pairs: Vec<(Cell, Cell)> = w
                        .iter()
                        .zip(&leg.a)
                        .map(|(w, a)| (w.clone(), a[j].clone()))
                        .collect();
                    code.dot(&pairs, false)
                })
                .collect();
            (row, w)
        })
        .unzip()
}

fn cell(c: &Cell) -> TokenStream {
    c.clone().unwrap_or_else(|| quote! { T::ZERO })
}

fn matrix(rows: &[Vec<Cell>]) -> TokenStream {
    let rows = rows.iter().map(|r| {
        let r = r.iter().map(cell);
        quote! { [#(#r),*] }
    });
    quote! { [#(#rows),*] }
}

/// Δ with B Δ = `b` for a consistent `b` (B `TWIST × (TWIST − 1)` of full
/// rank) by modified Gram–Schmidt on [B | b], straight-line over the
/// structural nonzeros: B = Q R, then R Δ = Qᵀ b (backward stable for least
/// squares, no pivoting). The typed error for leg `leg` where a diagonal of
/// R is at most `TWIST`·ε·max|B| (B rank deficient: a leg singularity) or
/// not finite.
fn least_squares(
    code: &mut Code,
    b: &[Vec<Cell>],
    mut rhs: Vec<Cell>,
    leg: usize,
) -> Option<Vec<TokenStream>> {
    let (m, n) = (b.len(), b.first().map_or(0, Vec::len));
    let mut columns: Vec<Vec<Cell>> = (0..n)
        .map(|j| b.iter().map(|r| r[j].clone()).collect())
        .collect();
    let entries = b.iter().flatten().flatten();
    let (ml, legl) = (proc_macro2::Literal::f64_unsuffixed(m as f64), lit(leg));
    code.statements.push(quote! {
        let bound = T::from_f64(#ml) * T::EPSILON * (T::ZERO #(.max(#entries.abs()))*);
    });
    let (mut inverse, mut r): (Vec<TokenStream>, Vec<Vec<Cell>>) =
        (Vec::new(), vec![vec![None; n]; n]);
    let mut y: Vec<Cell> = Vec::new();
    for j in 0..n {
        let pairs: Vec<(Cell, Cell)> = columns[j].iter().map(|a| (a.clone(), a.clone())).collect();
        let norm2 = code.dot(&pairs, false)?;
        code.count.sqrt += 1;
        code.count.div += 1;
        let rjj = code.bind(quote! { #norm2.sqrt() });
        code.statements.push(quote! {
            if !(#rjj > bound) {
                return Err(::mechgen_runtime::Singular { pivot: #legl, magnitude: #rjj });
            }
        });
        let inv = code.bind(quote! { T::ONE / #rjj });
        let q: Vec<Cell> = columns[j]
            .iter()
            .map(|a| {
                let a = a.as_ref()?;
                code.count.mul += 1;
                Some(code.bind(quote! { #a * #inv }))
            })
            .collect();
        // Orthogonalise the later columns and b against q_j.
        // (b needs no update after the last column.)
        let last = j + 1 == n;
        let project = |code: &mut Code, v: &mut Vec<Cell>, update: bool| -> Cell {
            let pairs: Vec<(Cell, Cell)> = q
                .iter()
                .zip(v.iter())
                .map(|(q, a)| (q.clone(), a.clone()))
                .collect();
            let coefficient = code.dot(&pairs, false)?;
            if !update {
                return Some(coefficient);
            }
            for (a, q) in v.iter_mut().zip(&q) {
                let Some(q) = q else { continue };
                code.count.mul += 1;
                *a = Some(match a {
                    Some(a) => {
                        code.count.add += 1;
                        code.bind(quote! { #a - #coefficient * #q })
                    }
                    None => code.bind(quote! { -(#coefficient * #q) }),
                });
            }
            Some(coefficient)
        };
        for l in j + 1..n {
            r[j][l] = project(code, &mut columns[l], true);
        }
        y.push(project(code, &mut rhs, !last));
        inverse.push(inv);
    }
    // R Δ = y, from the last row up.
    let mut delta: Vec<TokenStream> = vec![quote! {}; n];
    for j in (0..n).rev() {
        let inv = &inverse[j];
        let yj = y[j].clone().unwrap_or_else(|| quote! { T::ZERO });
        let terms: Vec<TokenStream> = (j + 1..n)
            .filter_map(|l| {
                let rjl = r[j][l].as_ref()?;
                let d = &delta[l];
                Some(quote! { - #rjl * #d })
            })
            .collect();
        code.count.mul += terms.len() + 1;
        code.count.add += terms.len();
        delta[j] = code.bind(if terms.is_empty() {
            quote! { #yj * #inv }
        } else {
            quote! { (#yj #(#terms)*) * #inv }
        });
    }
    Some(delta)
}

/// Plan the per-leg Newton step for the platform `legs` with passive
/// Jacobian `jcp`; `None` unless it is square (L = `TWIST`) or a leg block
/// is structurally rank deficient.
pub fn plan(g: &Graph, legs: &Legs, jcp: &NodeMatrix, tw: usize) -> Option<Plan> {
    let rows = leg_rows(g, legs, jcp, tw)?;
    let n = tw - 1;
    let sign = {
        let columns: Vec<usize> = legs.legs.iter().flat_map(|l| l.passive.clone()).collect();
        let moved = n * (rows.len() * (rows.len() + 1) / 2) % 2 == 1;
        rows.iter().fold(parity(&columns) ^ moved, |s, r| s ^ r.odd)
    };
    let nl = lit(n);

    // w_k and M, for the step and the determinant.
    let mut screws = Code::default();
    let (m, ws) = reduced_rows(&mut screws, &rows);
    if m.iter().any(|r| r.iter().all(Option::is_none)) {
        return None;
    }
    let (m_tokens, w_tokens) = (matrix(&m), matrix(&ws));
    let (ll, twl) = (lit(rows.len()), lit(tw));

    // The step: g = −w_kᵀ c_k, Δ_1, then each Δ_k.
    let mut step = Code::default();
    step.count = screws.count;
    step.statements.push(quote! {
        let (m, w) = reciprocal_screws_by_legs(jcp);
    });
    let g_rows: Vec<TokenStream> = rows
        .iter()
        .zip(&ws)
        .enumerate()
        .map(|(k, (leg, w))| {
            let pairs: Vec<(Cell, Cell)> = w
                .iter()
                .zip(&leg.rows)
                .enumerate()
                .map(|(i, (w, &r))| {
                    let (r, i, k) = (lit(r), lit(i), lit(k));
                    (
                        w.as_ref().map(|_| quote! { w[#k][#i] }),
                        Some(quote! { c[#r] }),
                    )
                })
                .collect();
            let v = cell(&step.dot(&pairs, true));
            quote! { [#v] }
        })
        .collect();
    step.count = step.count.plus(OpCount::lu_solve(n, 1));
    step.statements.push(quote! {
        let x = ::mechgen_runtime::lu_solve(&m, &[#(#g_rows),*])?;
    });
    let mut delta: Vec<Option<TokenStream>> = vec![None; jcp.first().map_or(0, Vec::len)];
    for (j, &col) in legs.legs[0].passive.iter().enumerate() {
        let j = lit(j);
        delta[col] = Some(quote! { x[#j][0] });
    }
    for (k, leg) in rows.iter().enumerate() {
        // b_k = −c_k − A_k Δ_1 over A_k's nonzero entries.
        let b: Vec<Cell> = leg
            .rows
            .iter()
            .zip(&leg.a)
            .map(|(&r, a)| {
                let r = lit(r);
                let terms: Vec<TokenStream> = a
                    .iter()
                    .enumerate()
                    .filter_map(|(j, a)| {
                        let (a, j) = (a.as_ref()?, lit(j));
                        Some(quote! { + #a * x[#j][0] })
                    })
                    .collect();
                step.count.mul += terms.len();
                step.count.add += terms.len();
                Some(step.bind(quote! { -(c[#r] #(#terms)*) }))
            })
            .collect();
        let solution = least_squares(&mut step, &leg.b, b, k + 1)?;
        for (&col, v) in leg.order.iter().zip(solution) {
            delta[col] = Some(v);
        }
    }
    let delta: Option<Vec<TokenStream>> = delta.into_iter().collect();
    let delta = delta?;

    let signed = if sign {
        quote! { -::mechgen_runtime::determinant(&m) }
    } else {
        quote! { ::mechgen_runtime::determinant(&m) }
    };
    let (step_statements, screw_statements) = (&step.statements, &screws.statements);
    let functions = quote! {
        /// Each non-reference leg k's reciprocal screw w_k (row k of the
        /// second value: the left null vector of its passive block B_k, by
        /// exterior products) and the `TWIST − 1`-square system M of the
        /// reference leg's passive columns (rows w_kᵀ A_k) that
        /// [`newton_step_by_legs`] and [`passive_determinant_by_legs`] use.
        #[inline(always)]
        pub fn reciprocal_screws_by_legs<T: Real>(
            jcp: &Matrix<T, N_CONSTRAINTS, N_PASSIVE>,
        ) -> (Matrix<T, #nl, #nl>, Matrix<T, #ll, #twl>) {
            #(#screw_statements)*
            (#m_tokens, #w_tokens)
        }
        /// The Newton step J_cp Δ = −c (eq. 5) by the legs of this platform:
        /// each leg's reciprocal screw w_k (the left null vector of its
        /// passive block B_k) leaves one row w_kᵀ A_k Δ_1 = −w_kᵀ c_k on the
        /// reference leg's passive step Δ_1 (A_k: the leg's rows in its
        /// columns), one `TWIST − 1`-square solve for Δ_1, then per leg
        /// B_k Δ_k = −c_k − A_k Δ_1 by a Gram–Schmidt QR of B_k: O(L), the
        /// same Δ as the elimination of J_cp. The error, with the pivot (the
        /// leg, or the reduced system's column), where a leg's block or the
        /// reduced system is (numerically) singular (an actuator
        /// singularity), or for non-finite input.
        #[inline(always)]
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN fails the rank tests
        pub fn newton_step_by_legs<T: Real>(
            jcp: &Matrix<T, N_CONSTRAINTS, N_PASSIVE>,
            c: &[T; N_CONSTRAINTS],
        ) -> Result<[T; N_PASSIVE], ::mechgen_runtime::Singular<T>> {
            #(#step_statements)*
            Ok([#(#delta),*])
        }
        /// det J_cp by the legs of this platform, σ · det M (M the
        /// `TWIST − 1`-square system of [`newton_step_by_legs`], σ = ±1 from
        /// the structure): the branch invariant of [`solve_closure`] without
        /// a dense determinant.
        #[inline(always)]
        pub fn passive_determinant_by_legs<T: Real>(
            jcp: &Matrix<T, N_CONSTRAINTS, N_PASSIVE>,
        ) -> T {
            let (m, _) = reciprocal_screws_by_legs(jcp);
            #signed
        }
    };
    Some(Plan {
        functions,
        step: step.count,
    })
}

/// The Newton step by the legs of a platform, chosen by the module plan
/// ([`super::plan::NewtonStrategy::PerLeg`]): the generated functions and the
/// header's note; `None` where it does not apply.
pub fn choose(
    m: &crate::model::Mechanism,
    k: &crate::ir::Kinematics,
    jcp: &NodeMatrix,
) -> Option<LegsNewton> {
    let legs = crate::analysis::legs::recognise(m, k)?;
    let tw = m.space.twist_dim();
    let p = plan(&k.graph, &legs, jcp, tw)?;
    let note = format!(
        "per Newton step, plus newton_step_by_legs: {} ops ({} legs: one {n}×{n} lu_solve and {} Gram–Schmidt least squares {tw}×{n}; det J_cp for the branch invariant as ± one {n}×{n} determinant)",
        super::elimination::flops(p.step),
        legs.legs.len(),
        legs.legs.len() - 1,
        n = tw - 1,
    );
    Some(LegsNewton {
        functions: p.functions,
        note,
    })
}

/// [`choose`]'s result: what `solve_closure` emits by the legs.
pub struct LegsNewton {
    /// `reciprocal_screws_by_legs`, `newton_step_by_legs` and
    /// `passive_determinant_by_legs`.
    pub functions: TokenStream,
    /// The header's note on one Newton step.
    pub note: String,
}

/// The solver expression of `solve_closure` by the legs: the runtime's
/// Newton with [`LegsNewton`]'s step and, as the branch invariant, the sign
/// of det J_cp by the legs.
pub fn solver(residual: &TokenStream) -> TokenStream {
    quote! {
        ::mechgen_runtime::solve_closure_with_invariant(
            #residual,
            newton_step_by_legs,
            |start: &Matrix<T, N_CONSTRAINTS, N_PASSIVE>, end: &Matrix<T, N_CONSTRAINTS, N_PASSIVE>| {
                let (a, b) = (passive_determinant_by_legs(start), passive_determinant_by_legs(end));
                if (a > T::ZERO && b > T::ZERO) || (a < T::ZERO && b < T::ZERO) {
                    Ok(())
                } else {
                    Err((0, a, b))
                }
            },
            warm_start,
            &PASSIVE_JOINTS,
            options,
        )
    }
}
