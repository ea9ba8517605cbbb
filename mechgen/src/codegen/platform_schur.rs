//! J̄ of an L-leg platform in O(L): the per-leg Schur complement of J_cp
//! through the platform twist (the structure of `analysis::legs`).
//!
//! Leg k's rows of the closure are J_k,p θ̇_k,p + J_k,a θ̇_k,a = t (eq. 22–24,
//! t the platform twist, J_1 = J_m for the reference leg). Its passive block
//! J_k,p is `TWIST × (TWIST − 1)`; its left null vector w_k (the leg's
//! reciprocal screw) removes the leg's passive rates: w_kᵀ t = w_kᵀ J_k,a θ̇_a.
//! Stacking the L = `TWIST` rows gives W t = D θ̇_a, so J̄ = W⁻¹ D (eq. 8)
//! with one `TWIST × TWIST` solve, D having one nonzero block per leg. With
//! L > `TWIST` legs (n_p < r, J_cp⁺ in eq. 8) J̄ is the least-squares
//! solution of the other legs' rows subject to the reference leg's row
//! exactly (what J_cp⁺ minimises, see `constrained_least_squares`): one
//! `(TWIST + 1)`-square KKT solve after O(L) sums.
//!
//! Emitted as straight-line code over the structurally nonzero entries:
//! w_k by exterior products of the columns of J_k,p (its maximal minors: no
//! division, no pivoting, no select; w_k = 0 exactly where the leg's block is
//! rank deficient), then [W | D] written out and solved by the runtime's
//! `lu_solve` (partial pivoting, its rank tolerance `n·ε·max|W|`): the typed
//! `Singular` error at a leg singularity (a zero row of W) or a singular W
//! (both are actuator singularities: det J_cp = 0), `Singular::non_finite()`
//! for non-finite input or result.

use super::module::lit;
use crate::analysis::legs::Legs;
use crate::ir::opcount::OpCount;
use crate::ir::{Graph, NodeMatrix};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use std::collections::BTreeMap;

/// The per-leg solve, ready to emit.
pub struct Plan {
    /// The generated `reduced_jacobian_by_legs` function.
    pub function: TokenStream,
    /// J̄ from the partitions `jcp`, `jca`, `jma`, `jmp` (an expression
    /// that returns on `Singular`).
    pub jbar: TokenStream,
    /// The work of the function.
    pub count: OpCount,
}

/// An entry: `None` where it is structurally zero.
pub(super) type Cell = Option<TokenStream>;

/// A leg's block of a partition, rows × columns.
type Block = Vec<Vec<Cell>>;

/// Straight-line code over structurally sparse values.
#[derive(Default)]
pub(super) struct Code {
    pub(super) statements: Vec<TokenStream>,
    pub(super) count: OpCount,
    fresh: usize,
}

impl Code {
    pub(super) fn bind(&mut self, value: TokenStream) -> TokenStream {
        let v = format_ident!("v{}", self.fresh);
        self.fresh += 1;
        self.statements.push(quote! { let #v = #value; });
        quote! { #v }
    }

    /// Σ ±aᵢ·bᵢ over the terms whose factors are both nonzero.
    fn signed_sum(&mut self, terms: &[(bool, &Cell, &Cell)]) -> Cell {
        let mut e: Option<TokenStream> = None;
        for (positive, a, b) in terms {
            let (Some(a), Some(b)) = (a, b) else { continue };
            self.count.mul += 1;
            e = Some(match (e, positive) {
                (None, true) => quote! { #a * #b },
                (None, false) => quote! { -(#a * #b) },
                (Some(e), true) => {
                    self.count.add += 1;
                    quote! { #e + #a * #b }
                }
                (Some(e), false) => {
                    self.count.add += 1;
                    quote! { #e - #a * #b }
                }
            });
        }
        e.map(|e| self.bind(e))
    }

    /// The left null vector of `b` (`n` × `n − 1`), w_i = (−1)^(i+n−1)
    /// det(b without row i) (so that det[b | x] = wᵀx and wᵀb = 0), by
    /// exterior products of its columns: the minors on the first k columns
    /// for every set of k rows, by Laplace expansion along column k. No
    /// division, no pivoting; zero exactly where b is rank deficient.
    // k is both the column and the size of the row sets.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn left_null_vector(&mut self, b: &[Vec<Cell>]) -> Vec<Cell> {
        let n = b.len();
        let rows_of = |mask: u32| (0..n).filter(move |&i| mask & (1 << i) != 0);
        // Minors over the first column: the entries.
        let mut minors: BTreeMap<u32, Cell> =
            (0..n).map(|i| (1u32 << i, b[i][0].clone())).collect();
        for k in 1..n - 1 {
            let mut next = BTreeMap::new();
            for mask in (0u32..1 << n).filter(|m| m.count_ones() as usize == k + 1) {
                let terms: Vec<(bool, &Cell, &Cell)> = rows_of(mask)
                    .enumerate()
                    .map(|(r, i)| {
                        (
                            (r + k).is_multiple_of(2),
                            &b[i][k],
                            &minors[&(mask & !(1 << i))],
                        )
                    })
                    .collect();
                let v = self.signed_sum(&terms);
                next.insert(mask, v);
            }
            minors = next;
        }
        let all = (1u32 << n) - 1;
        (0..n)
            .map(|i| {
                let m = minors[&(all & !(1 << i))].clone();
                match (m, (i + n - 1).is_multiple_of(2)) {
                    (Some(m), false) => Some(self.bind(quote! { -#m })),
                    (m, _) => m,
                }
            })
            .collect()
    }

    /// Σ aᵢ·bᵢ over the pairs where both are nonzero (negated if `negate`).
    pub(super) fn dot(&mut self, pairs: &[(Cell, Cell)], negate: bool) -> Cell {
        let terms: Vec<TokenStream> = pairs
            .iter()
            .filter_map(|(a, b)| Some((a.as_ref()?, b.as_ref()?)))
            .map(|(a, b)| quote! { #a * #b })
            .collect();
        if terms.is_empty() {
            return None;
        }
        self.count.mul += terms.len();
        self.count.add += terms.len() - 1;
        Some(if negate {
            self.bind(quote! { -(#(#terms)+*) })
        } else {
            self.bind(quote! { #(#terms)+* })
        })
    }

    /// The KKT system of J̄ when there are more legs than `TWIST` (n_p < r,
    /// J_cp⁺ in eq. 8): J̄ minimises Σ_k≥2 (w_kᵀ J̄ − d_k)² / |w_k|² (the
    /// residual of leg k's rows after an orthogonal elimination of its
    /// passive columns, which is what J_cp⁺ minimises) subject to the
    /// reference leg's row w_1ᵀ J̄ = d_1 exactly (J̄ = J_ma − J_mp X):
    /// [Σ u_k w_kᵀ, w_1; w_1ᵀ, 0] [J̄; λ] = [Σ u_k d_k; d_1], u_k = w_k / |w_k|².
    /// `rows` are [w_kᵀ | d_k], the reference leg first.
    fn constrained_least_squares(
        &mut self,
        rows: &[Vec<Cell>],
        blocks: &[Vec<Vec<Cell>>],
        tw: usize,
        na: usize,
    ) -> Option<Vec<Vec<Cell>>> {
        let (reference, others) = rows.split_first()?;
        let mut u: Vec<Vec<Cell>> = Vec::new();
        for (k, (r, b)) in others.iter().zip(&blocks[1..]).enumerate() {
            let pairs: Vec<(Cell, Cell)> = r[..tw].iter().map(|w| (w.clone(), w.clone())).collect();
            let norm = self.dot(&pairs, false)?;
            self.leg_check(k, &norm, b, tw);
            self.count.div += 1;
            let inverse = self.bind(quote! { T::ONE / #norm });
            u.push(
                r[..tw]
                    .iter()
                    .map(|w| {
                        let w = w.as_ref()?;
                        self.count.mul += 1;
                        Some(self.bind(quote! { #w * #inverse }))
                    })
                    .collect(),
            );
        }
        let mut kkt: Vec<Vec<Cell>> = vec![vec![None; tw + 1 + na]; tw + 1];
        for i in 0..tw {
            for j in i..tw {
                let pairs: Vec<(Cell, Cell)> = u
                    .iter()
                    .zip(others)
                    .map(|(u, r)| (u[i].clone(), r[j].clone()))
                    .collect();
                let v = self.dot(&pairs, false);
                kkt[i][j] = v.clone();
                kkt[j][i] = v;
            }
            kkt[i][tw] = reference[i].clone();
            kkt[tw][i] = reference[i].clone();
            for m in 0..na {
                let pairs: Vec<(Cell, Cell)> = u
                    .iter()
                    .zip(others)
                    .map(|(u, r)| (u[i].clone(), r[tw + m].clone()))
                    .collect();
                kkt[i][tw + 1 + m] = self.dot(&pairs, false);
            }
        }
        for m in 0..na {
            kkt[tw][tw + 1 + m] = reference[tw + m].clone();
        }
        Some(kkt)
    }

    /// The typed error where leg `k + 1`'s block `b` is (numerically) rank
    /// deficient: |w|² = `norm` at most (n·ε·max|b|^(n−1))², the rounding
    /// of its minors (n = `tw`), so that the least-squares form never divides
    /// by a vanishing |w|². (In the square form W's zero row does this.)
    fn leg_check(&mut self, k: usize, norm: &TokenStream, b: &[Vec<Cell>], tw: usize) {
        let entries = b.iter().flatten().flatten();
        let scale = quote! { T::ZERO #(.max(#entries.abs()))* };
        let power = (1..tw - 1).fold(quote! { s }, |e, _| quote! { #e * s });
        let (twl, step) = (proc_macro2::Literal::f64_unsuffixed(tw as f64), lit(k + 1));
        self.statements.push(quote! {
            let s = #scale;
            let bound = T::from_f64(#twl) * T::EPSILON * #power;
            if !(#norm > bound * bound) {
                let magnitude = #norm.sqrt();
                return Err(if magnitude.is_finite() {
                    ::mechgen_runtime::Singular { pivot: #step, magnitude }
                } else {
                    ::mechgen_runtime::Singular::non_finite()
                });
            }
        });
    }
}

/// `b` with its columns in the order whose exterior products need the
/// fewest operations (tried exhaustively: at most 5! orders; w only changes
/// sign with the order, which W J̄ = D does not see).
fn sparsest_column_order(b: &[Vec<Cell>]) -> Vec<Vec<Cell>> {
    reorder(b, &sparsest_order(b))
}

/// `b` with its columns in `order`.
pub(super) fn reorder(b: &[Vec<Cell>], order: &[usize]) -> Vec<Vec<Cell>> {
    b.iter()
        .map(|row| order.iter().map(|&j| row[j].clone()).collect())
        .collect()
}

/// The order of [`sparsest_column_order`].
pub(super) fn sparsest_order(b: &[Vec<Cell>]) -> Vec<usize> {
    let columns = b.first().map_or(0, Vec::len);
    let cost = |order: &[usize]| {
        let mut trial = Code::default();
        trial.left_null_vector(&reorder(b, order));
        super::elimination::flops(trial.count)
    };
    let mut best: Vec<usize> = (0..columns).collect();
    let mut best_cost = cost(&best);
    let mut order = best.clone();
    // Heap's algorithm over the orders.
    let mut c = vec![0; columns];
    let mut i = 0;
    while i < columns {
        if c[i] < i {
            order.swap(if i % 2 == 0 { 0 } else { c[i] }, i);
            let k = cost(&order);
            if k < best_cost {
                (best, best_cost) = (order.clone(), k);
            }
            c[i] += 1;
            i = 0;
        } else {
            c[i] = 0;
            i += 1;
        }
    }
    best
}

/// The entry of a node matrix as an input expression, `None` if it folds to 0.
pub(super) fn input(g: &Graph, m: &NodeMatrix, name: &TokenStream, i: usize, j: usize) -> Cell {
    let (li, lj) = (lit(i), lit(j));
    (g.value(m[i][j]) != Some(0.0)).then(|| quote! { #name[#li][#lj] })
}

/// Plan the per-leg solve of J̄ for the partitions `jcp`, `jca`, `jma`,
/// `jmp` of a platform with `legs`; `None` if a block is structurally
/// singular.
pub fn plan(
    g: &Graph,
    legs: &Legs,
    jcp: &NodeMatrix,
    jca: &NodeMatrix,
    jma: &NodeMatrix,
    jmp: &NodeMatrix,
) -> Option<Plan> {
    let tw = jmp.len();
    let np = jcp.first().map_or(0, Vec::len);
    let na = jma.first().map_or(0, Vec::len);
    let l = legs.legs.len();
    if l < tw || np != l * (tw - 1) || jcp.len() != tw * (l - 1) {
        return None;
    }
    let (ncp, nca, nma, nmp) = (
        quote! { jcp },
        quote! { jca },
        quote! { jma },
        quote! { jmp },
    );
    let mut code = Code::default();
    // Leg k's passive block J_k,p (up to its sign, which w_k does not see)
    // and its active columns, from J_cp and J_ca (rows J_1 − J_k) or, for the
    // reference leg, from J_mp and J_ma.
    let blocks: Vec<(Block, Block)> = legs
        .legs
        .iter()
        .map(|leg| {
            let cells = |m: &NodeMatrix, name: &TokenStream, cols: &[usize]| -> Vec<Vec<Cell>> {
                (0..tw)
                    .map(|i| {
                        let row = leg.rows.as_ref().map_or(i, |r| r[i]);
                        cols.iter().map(|&c| input(g, m, name, row, c)).collect()
                    })
                    .collect()
            };
            match leg.rows {
                None => (
                    cells(jmp, &nmp, &leg.passive),
                    cells(jma, &nma, &leg.active),
                ),
                Some(_) => (
                    cells(jcp, &ncp, &leg.passive),
                    cells(jca, &nca, &leg.active),
                ),
            }
        })
        .collect();
    // The reciprocal screws w_k and the rows [w_kᵀ | w_kᵀ J_k,a] of [W | D].
    let mut system: Vec<Vec<Cell>> = Vec::new();
    for (leg, (passive, active)) in legs.legs.iter().zip(&blocks) {
        let w = code.left_null_vector(&sparsest_column_order(passive));
        // J_c's rows are J_1 − J_k: the leg's own active block is −J_k,a.
        let negate = leg.rows.is_some();
        let mut row = w.clone();
        row.extend(vec![None; na]);
        for (a, &col) in leg.active.iter().enumerate() {
            let pairs: Vec<(Cell, Cell)> = (0..tw)
                .map(|i| (w[i].clone(), active[i][a].clone()))
                .collect();
            row[tw + col] = code.dot(&pairs, negate);
        }
        system.push(row);
    }

    // W J̄ = D (L = TWIST), or its least-squares form (L > TWIST), by the
    // runtime's LU with partial pivoting (and its rank tolerance).
    if l > tw {
        let passive: Vec<Vec<Vec<Cell>>> = blocks.iter().map(|(p, _)| p.clone()).collect();
        system = code.constrained_least_squares(&system, &passive, tw, na)?;
    }
    let n = system.len();
    code.count = code.count.plus(OpCount::lu_solve(n, na));
    let literal = |cells: &[Cell]| {
        let cells = cells
            .iter()
            .map(|c| c.clone().unwrap_or_else(|| quote! { T::ZERO }));
        quote! { [#(#cells),*] }
    };
    let (lhs, rhs): (Vec<_>, Vec<_>) = system
        .iter()
        .map(|r| (literal(&r[..n]), literal(&r[n..])))
        .unzip();
    let (nl, rows) = (lit(n), (0..tw).map(lit));
    code.statements.push(quote! {
        let a: Matrix<T, #nl, #nl> = [#(#lhs),*];
        let b: Matrix<T, #nl, N_ACTIVE> = [#(#rhs),*];
        let x = ::mechgen_runtime::lu_solve(&a, &b)?;
        let jbar: Matrix<T, TWIST, N_ACTIVE> = [#(x[#rows]),*];
    });
    let statements = &code.statements;
    let function = quote! {
        /// J̄ = W⁻¹ D (eq. 8) by the legs of this platform: each leg's
        /// reciprocal screw w_k (the left null vector of its passive block,
        /// by exterior products) gives one row w_kᵀ t = w_kᵀ J_k,a θ̇_a of the
        /// platform twist t, so J̄ needs O(1) work per leg and one
        /// `TWIST × TWIST` solve (with more legs than `TWIST`, the
        /// least-squares form of J_cp⁺: one `(TWIST + 1)`-square KKT solve):
        /// O(L) in the number of legs, the same J̄ as J_ma − J_mp J_cp⁻¹ J_ca.
        /// The error, with the pivot, where a leg's block or W is
        /// (numerically) singular (an actuator singularity), or for non-finite
        /// input.
        #[inline(always)]
        pub fn reduced_jacobian_by_legs<T: Real>(
            jcp: &Matrix<T, N_CONSTRAINTS, N_PASSIVE>,
            jca: &Matrix<T, N_CONSTRAINTS, N_ACTIVE>,
            jma: &Matrix<T, TWIST, N_ACTIVE>,
            jmp: &Matrix<T, TWIST, N_PASSIVE>,
        ) -> Result<Matrix<T, TWIST, N_ACTIVE>, ::mechgen_runtime::Singular<T>> {
            #(#statements)*
            if !::mechgen_runtime::all_finite(&jbar) {
                return Err(::mechgen_runtime::Singular::non_finite());
            }
            Ok(jbar)
        }
    };
    Some(Plan {
        function,
        jbar: quote! { reduced_jacobian_by_legs(&jcp, &jca, &jma, &jmp)? },
        count: code.count,
    })
}

/// The per-leg solve chosen for J̄, with the note for the header.
pub struct Chosen {
    pub function: TokenStream,
    pub jbar: TokenStream,
    pub count: OpCount,
    pub note: String,
}

/// The per-leg solve for `m` when it is a platform (`analysis::legs`) and
/// needs less work than the current strategy of J̄: `current` operations
/// after the partitions and `selects` conditional exchanges of entries
/// (the structured elimination's pivoting, which its count leaves out; the
/// per-leg path has none: its legs need no pivoting and `lu_solve` swaps
/// rows in memory), described by `note`.
pub fn choose(
    m: &crate::model::Mechanism,
    k: &crate::ir::Kinematics,
    [jcp, jca, jma, jmp]: [&NodeMatrix; 4],
    current: OpCount,
    selects: usize,
    note: &Option<String>,
) -> Option<Chosen> {
    let legs = crate::analysis::legs::recognise(m, k)?;
    let p = plan(&k.graph, &legs, jcp, jca, jma, jmp)?;
    let (ours, theirs) = (
        super::elimination::flops(p.count),
        super::elimination::flops(current),
    );
    (ours < theirs + selects).then(|| Chosen {
        note: format!(
            "including reduced_jacobian_by_legs, the per-leg Schur complement of J_cp through the platform twist ({} legs, one {n}×{n} lu_solve: {ours} ops; otherwise {theirs} ops and {selects} selects, {})",
            legs.legs.len(),
            note.as_deref().unwrap_or("").trim_start_matches("including "),
            n = jmp.len() + usize::from(legs.legs.len() > jmp.len()),
        ),
        function: p.function,
        jbar: p.jbar,
        count: p.count,
    })
}
