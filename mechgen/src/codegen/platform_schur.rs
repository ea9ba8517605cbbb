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
//! Emitted as straight-line code like the structured elimination: w_k by
//! Gaussian elimination of [J_k,p | I] with partial pivoting (conditional row
//! exchanges) over the structurally nonzero entries, then W J̄ = D the same
//! way with back substitution. Every pivot is tested against `n_p·ε·max|J_cp|`
//! (the legs) or `TWIST·ε·max|w|` (W) before its reciprocal: the typed
//! `Singular` error at a leg singularity or a singular W (both are actuator
//! singularities: det J_cp = 0), `Singular::non_finite()` for a non-finite
//! result.

use super::module::lit;
use crate::analysis::legs::Legs;
use crate::ir::opcount::OpCount;
use crate::ir::{Graph, NodeMatrix};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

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
type Cell = Option<TokenStream>;

/// One elimination step: the pivot's slot, column and reciprocal, the
/// conditional row exchanges before it and the multipliers after it.
struct Step {
    slot: usize,
    column: usize,
    inverse: TokenStream,
    /// (exchange flag, pivot slot, other slot), in order.
    swaps: Vec<(TokenStream, usize, usize)>,
    /// (row slot, multiplier): row −= multiplier · pivot row.
    multipliers: Vec<(usize, TokenStream)>,
}

/// Straight-line code over structurally sparse values.
#[derive(Default)]
struct Code {
    statements: Vec<TokenStream>,
    count: OpCount,
    fresh: usize,
    steps: usize,
}

impl Code {
    fn bind(&mut self, value: TokenStream) -> TokenStream {
        self.bind_as("v", value)
    }

    /// `let PREFIXn = value;` (`swap`, `inv`, `l` for the elimination's
    /// exchange flags, reciprocals and multipliers; `v` otherwise).
    fn bind_as(&mut self, prefix: &str, value: TokenStream) -> TokenStream {
        let v = format_ident!("{}{}", prefix, self.fresh);
        self.fresh += 1;
        self.statements.push(quote! { let #v = #value; });
        quote! { #v }
    }

    /// a − l·b, skipping structural zeros.
    fn sub_mul(&mut self, a: &Cell, l: &TokenStream, b: &Cell) -> Cell {
        let b = b.as_ref()?;
        self.count.mul += 1;
        Some(match a {
            Some(a) => {
                self.count.add += 1;
                self.bind(quote! { #a - #l * #b })
            }
            None => self.bind(quote! { -(#l * #b) }),
        })
    }

    /// Σ aᵢ·bᵢ over the pairs where both are nonzero (negated if `negate`).
    fn dot(&mut self, pairs: &[(Cell, Cell)], negate: bool) -> Cell {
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

    /// The running maximum of |cells| (not counted: comparisons).
    fn scale(&mut self, name: &TokenStream, cells: impl Iterator<Item = TokenStream>) {
        self.statements.push(quote! { let #name = T::ZERO; });
        for c in cells {
            self.statements
                .push(quote! { let #name = #name.max(#c.abs()); });
        }
    }

    /// Gaussian elimination with partial pivoting of `rows` in `columns`, in
    /// order, among the rows not yet `done` (rows keep their slots; the pivot
    /// rows end as the rows of U). `None` when a column has no candidate
    /// (structurally singular).
    fn eliminate(
        &mut self,
        rows: &mut [Vec<Cell>],
        done: &mut [bool],
        columns: &[usize],
        tol: &TokenStream,
    ) -> Option<Vec<Step>> {
        let mut steps = Vec::new();
        for &col in columns {
            let cand: Vec<usize> = (0..rows.len())
                .filter(|&i| !done[i] && rows[i][col].is_some())
                .collect();
            let &p = cand.first()?;
            let mut swaps = Vec::new();
            for &c in &cand[1..] {
                let (pc, cc) = (rows[p][col].clone()?, rows[c][col].clone()?);
                let flag = self.bind_as("swap", quote! { #cc.abs() > #pc.abs() });
                for j in 0..rows[p].len() {
                    let (u, v) = (rows[p][j].clone(), rows[c][j].clone());
                    if let Some((u, v)) = self.select(&flag, u, v) {
                        rows[p][j] = Some(u);
                        rows[c][j] = Some(v);
                    }
                }
                swaps.push((flag, p, c));
            }
            let pc = rows[p][col].clone()?;
            let step = lit(self.steps);
            self.steps += 1;
            self.statements.push(quote! {
                let magnitude = #pc.abs();
                if !(magnitude > #tol) {
                    return Err(if magnitude.is_finite() {
                        ::mechgen_runtime::Singular { pivot: #step, magnitude }
                    } else {
                        ::mechgen_runtime::Singular::non_finite()
                    });
                }
            });
            self.count.div += 1;
            let inverse = self.bind_as("inv", quote! { T::ONE / #pc });
            done[p] = true;
            let pivot = rows[p].clone();
            let mut multipliers = Vec::new();
            for (i, row) in rows.iter_mut().enumerate() {
                if done[i] {
                    continue;
                }
                let Some(a) = row[col].take() else { continue };
                self.count.mul += 1;
                let l = self.bind_as("l", quote! { #a * #inverse });
                for j in 0..row.len() {
                    if j != col {
                        row[j] = self.sub_mul(&row[j], &l, &pivot[j]);
                    }
                }
                multipliers.push((i, l));
            }
            steps.push(Step {
                slot: p,
                column: col,
                inverse,
                swaps,
                multipliers,
            });
        }
        Some(steps)
    }

    /// `if flag { (v, u) } else { (u, v) }`, `None` when both are zero.
    fn select(
        &mut self,
        flag: &TokenStream,
        u: Cell,
        v: Cell,
    ) -> Option<(TokenStream, TokenStream)> {
        if u.is_none() && v.is_none() {
            return None;
        }
        let zero = || quote! { T::ZERO };
        let (u, v) = (u.unwrap_or_else(zero), v.unwrap_or_else(zero));
        let (nu, nv) = (
            format_ident!("v{}", self.fresh),
            format_ident!("v{}", self.fresh + 1),
        );
        self.fresh += 2;
        self.statements
            .push(quote! { let (#nu, #nv) = if #flag { (#v, #u) } else { (#u, #v) }; });
        Some((quote! { #nu }, quote! { #nv }))
    }

    /// The left null vector of the eliminated matrix, in its original row
    /// order: row `free` of the accumulated row operations E (E A = [U; 0]),
    /// eᵀ_free E, by undoing the steps from the last (y_p −= Σ y_i l_i, then
    /// the row exchanges in reverse).
    fn left_null_vector(&mut self, steps: &[Step], n: usize, free: usize) -> Vec<Cell> {
        let mut y: Vec<Cell> = vec![None; n];
        // y[unit] is exactly 1, not yet materialised.
        let mut unit = Some(free);
        for step in steps.iter().rev() {
            let mut e = y[step.slot].clone();
            for (i, l) in &step.multipliers {
                let term = if unit == Some(*i) {
                    l.clone()
                } else if let Some(yi) = &y[*i] {
                    self.count.mul += 1;
                    quote! { #yi * #l }
                } else {
                    continue;
                };
                e = Some(match e {
                    Some(e) => {
                        self.count.add += 1;
                        quote! { #e - #term }
                    }
                    None => quote! { -(#term) },
                });
            }
            if let Some(e) = e {
                y[step.slot] = Some(self.bind(e));
            }
            for (flag, p, c) in step.swaps.iter().rev() {
                let one = |k: usize, y: &[Cell]| {
                    if unit == Some(k) {
                        Some(quote! { T::ONE })
                    } else {
                        y[k].clone()
                    }
                };
                let (u, v) = (one(*p, &y), one(*c, &y));
                if let Some((u, v)) = self.select(flag, u, v) {
                    y[*p] = Some(u);
                    y[*c] = Some(v);
                    if unit == Some(*p) || unit == Some(*c) {
                        unit = None;
                    }
                }
            }
        }
        if let Some(k) = unit {
            y[k] = Some(quote! { T::ONE });
        }
        y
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
        tw: usize,
        na: usize,
    ) -> Vec<Vec<Cell>> {
        let (reference, others) = rows.split_first().expect("legs");
        let u: Vec<Vec<Cell>> = others
            .iter()
            .map(|r| {
                let pairs: Vec<(Cell, Cell)> =
                    r[..tw].iter().map(|w| (w.clone(), w.clone())).collect();
                let norm = self.dot(&pairs, false).expect("w_k has a unit entry");
                self.count.div += 1;
                let inverse = self.bind(quote! { T::ONE / #norm });
                r[..tw]
                    .iter()
                    .map(|w| {
                        let w = w.as_ref()?;
                        self.count.mul += 1;
                        Some(self.bind(quote! { #w * #inverse }))
                    })
                    .collect()
            })
            .collect();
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
        kkt
    }

    /// Back substitution through `steps` (all `n` unknowns) of `rows`: the
    /// solution for the right-hand sides in columns `n..`.
    fn back_substitute(
        &mut self,
        rows: &[Vec<Cell>],
        steps: &[Step],
        n: usize,
        rhs: usize,
    ) -> Vec<Vec<Cell>> {
        let mut x: Vec<Vec<Cell>> = vec![vec![None; rhs]; n];
        for step in steps.iter().rev() {
            let row = &rows[step.slot];
            for m in 0..rhs {
                let mut e = row[n + m].clone();
                for (j, xj) in x.iter().enumerate() {
                    if j == step.column {
                        continue;
                    }
                    if let (Some(a), Some(xv)) = (&row[j], &xj[m]) {
                        let prod = quote! { (#a * #xv) };
                        self.count.mul += 1;
                        e = Some(match e {
                            Some(e) => {
                                self.count.add += 1;
                                quote! { #e - #prod }
                            }
                            None => quote! { -#prod },
                        });
                    }
                }
                if let Some(e) = e {
                    let inv = &step.inverse;
                    self.count.mul += 1;
                    x[step.column][m] = Some(self.bind(quote! { (#e) * #inv }));
                }
            }
        }
        x
    }
}

/// The entry of a node matrix as an input expression, `None` if it folds to 0.
fn input(g: &Graph, m: &NodeMatrix, name: &TokenStream, i: usize, j: usize) -> Cell {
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
    let blocks: Vec<(Vec<Vec<Cell>>, Vec<Vec<Cell>>)> = legs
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
    let (scale, tol) = (quote! { scale }, quote! { tol });
    code.scale(
        &scale,
        blocks
            .iter()
            .flat_map(|(p, _)| p.iter().flatten().flatten().cloned()),
    );
    let npl = proc_macro2::Literal::f64_unsuffixed(np as f64);
    code.statements
        .push(quote! { let #tol = T::from_f64(#npl) * T::EPSILON * #scale; });

    // The reciprocal screws w_k and the rows [w_kᵀ | w_kᵀ J_k,a] of [W | D].
    let mut system: Vec<Vec<Cell>> = Vec::new();
    for (leg, (passive, active)) in legs.legs.iter().zip(&blocks) {
        let p = leg.passive.len();
        let mut rows = passive.clone();
        let mut done = vec![false; tw];
        let steps = code.eliminate(&mut rows, &mut done, &(0..p).collect::<Vec<_>>(), &tol)?;
        let free = done.iter().position(|d| !d)?;
        let w = code.left_null_vector(&steps, tw, free);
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

    // W J̄ = D (L = TWIST), or its least-squares form (L > TWIST).
    if l > tw {
        system = code.constrained_least_squares(&system, tw, na);
    }
    let n = system.len();
    let (scale_w, tol_w) = (quote! { scale_w }, quote! { tol_w });
    code.scale(
        &scale_w,
        system.iter().flat_map(|r| r[..n].iter().flatten().cloned()),
    );
    let nl = proc_macro2::Literal::f64_unsuffixed(n as f64);
    code.statements
        .push(quote! { let #tol_w = T::from_f64(#nl) * T::EPSILON * #scale_w; });
    let mut done = vec![false; n];
    let steps = code.eliminate(&mut system, &mut done, &(0..n).collect::<Vec<_>>(), &tol_w)?;
    let mut x = code.back_substitute(&system, &steps, n, na);
    x.truncate(tw);
    let rows = x.iter().map(|row| {
        let cells = row
            .iter()
            .map(|c| c.clone().unwrap_or_else(|| quote! { T::ZERO }));
        quote! { [#(#cells),*] }
    });
    let statements = &code.statements;
    let function = quote! {
        /// J̄ = W⁻¹ D (eq. 8) by the legs of this platform: each leg's
        /// reciprocal screw w_k (the left null vector of its passive block)
        /// gives one row w_kᵀ t = w_kᵀ J_k,a θ̇_a of the platform twist t,
        /// so J̄ needs one small elimination per leg and one `TWIST × TWIST`
        /// solve (with more legs than `TWIST`, the least-squares form of
        /// J_cp⁺: one `(TWIST + 1)`-square KKT solve): O(L) in the number of
        /// legs, the same J̄ as J_ma − J_mp J_cp⁻¹ J_ca.
        /// The error, with the step and its pivot, where a leg's block or W is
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
            let jbar = [#(#rows),*];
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
/// needs fewer operations than the current strategy of J̄ (`current`
/// operations after the partitions, described by `note`).
pub fn choose(
    m: &crate::model::Mechanism,
    k: &crate::ir::Kinematics,
    [jcp, jca, jma, jmp]: [&NodeMatrix; 4],
    current: OpCount,
    note: &Option<String>,
) -> Option<Chosen> {
    let legs = crate::analysis::legs::recognise(m, k)?;
    let p = plan(&k.graph, &legs, jcp, jca, jma, jmp)?;
    let (ours, theirs) = (
        super::elimination::flops(p.count),
        super::elimination::flops(current),
    );
    (ours < theirs).then(|| Chosen {
        note: format!(
            "including reduced_jacobian_by_legs, the per-leg Schur complement of J_cp through the platform twist ({} legs, one {tw}×{tw} solve: {ours} ops; otherwise {theirs} ops, {})",
            legs.legs.len(),
            note.as_deref().unwrap_or("").trim_start_matches("including "),
            tw = jmp.len(),
        ),
        function: p.function,
        jbar: p.jbar,
        count: p.count,
    })
}
