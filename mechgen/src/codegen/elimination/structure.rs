//! The elimination plan as plain data, computed from the structure of J_cp,
//! J_ca and J_mp only (which entries are constant zeros, and the constant
//! rows of J_cp): the column order, each step's pivot candidates, the
//! entries it loads and fills, how its pivot is found, the back substitution
//! over the nonzero entries of X and the nonzero products of J̄ = J_ma −
//! J_mp X (eq. 7–8), with their operation counts. `emit.rs` writes it out.

use crate::ir::opcount::OpCount;
use crate::ir::{Graph, Id, NodeMatrix};
use std::collections::{BTreeMap, BTreeSet};

/// The structurally nonzero columns of each row of a matrix.
pub(super) type Pattern = Vec<BTreeSet<usize>>;

/// How a step finds its pivot.
pub(super) enum Pivot {
    /// A constant row of J_cp (its values by column): literal entries, an
    /// exact reciprocal, no test and no swap.
    Constant(BTreeMap<usize, f64>),
    /// Partial pivoting (n_p = r): the largest candidate moves to the pivot
    /// slot by conditional row exchanges.
    Partial,
    /// Givens rotations of the pivot row with each other candidate (n_p < r).
    Givens,
}

/// The entries of one row, of J_cp and of J_ca, by column.
pub(super) struct RowEntries {
    pub row: usize,
    pub jcp: Vec<usize>,
    pub jca: Vec<usize>,
}

/// One step of the elimination: column `column` is eliminated from the
/// candidate rows other than the pivot slot `candidates[0]`.
pub(super) struct Step {
    pub column: usize,
    /// The rows that can hold a nonzero in `column`, the pivot slot first.
    pub candidates: Vec<usize>,
    /// The rows the elimination reaches first here, loaded from the inputs
    /// (a constant pivot row loads its right-hand sides only).
    pub loads: Vec<RowEntries>,
    /// The fill: entries of the candidate rows, zero so far, that the union
    /// pattern of the candidates makes nonzero (rows may be swapped).
    pub fill: Vec<RowEntries>,
    /// The union pattern of the candidates in J_cp and in J_ca.
    pub union: Vec<usize>,
    pub union_b: Vec<usize>,
    /// `union` without `column`: the entries each update touches.
    pub rest: Vec<usize>,
    pub pivot: Pivot,
}

impl Step {
    /// The row in the pivot slot.
    pub fn pivot_row(&self) -> usize {
        self.candidates[0]
    }

    /// The value of a constant pivot row in column `j` (0 where it has none).
    pub fn constant(values: &BTreeMap<usize, f64>, j: usize) -> f64 {
        values.get(&j).copied().unwrap_or(0.0)
    }
}

/// One entry of the back substitution, X[column][m] = (B[p][m] − Σ_j
/// A[p][j] X[j][m]) / A[p][column], over the nonzero terms `terms` (j) and
/// the right-hand side where `has_b`.
pub(super) struct Substitution {
    pub step: usize,
    pub m: usize,
    pub has_b: bool,
    pub terms: Vec<usize>,
}

/// The operation counts of a plan.
#[derive(Clone, Copy, Default)]
pub(super) struct Counts {
    /// The elimination of `solve_jcp` (without back substitution).
    pub elimination: OpCount,
    /// All of `solve_jcp`.
    pub solve: OpCount,
    /// J̄: the elimination, the rows of X that J_mp needs, the products.
    pub structured: OpCount,
    /// The selects of the row exchanges, which the counts do not hold.
    pub selects: usize,
}

/// The whole structured solve of J_cp X = J_ca and the J̄ products.
pub(super) struct EliminationPlan {
    pub rows: usize,
    /// The nonzero patterns of J_cp and J_ca as read from the inputs.
    pub jcp: Pattern,
    pub jca: Pattern,
    pub steps: Vec<Step>,
    /// The back substitution, last step first.
    pub back: Vec<Substitution>,
    /// The structurally nonzero entries of X (n_p × n_a).
    pub x: Vec<Vec<bool>>,
    /// For each entry (i, m) of J̄, the j of its nonzero J_mp[i][j] X[j][m].
    pub jbar: Vec<Vec<Vec<usize>>>,
    pub count: Counts,
}

fn is_zero(g: &Graph, id: Id) -> bool {
    g.value(id) == Some(0.0)
}

fn pattern(g: &Graph, m: &NodeMatrix) -> Pattern {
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
) -> Option<(usize, usize, BTreeMap<usize, f64>)> {
    (0..a_pat.len())
        .filter(|&i| !pivoted[i] && !touched[i] && !a_pat[i].is_empty())
        .find_map(|i| {
            let values: BTreeMap<usize, f64> = a_pat[i]
                .iter()
                .map(|&j| g.value(jcp[i][j]).map(|v| (j, v)))
                .collect::<Option<_>>()?;
            let (&col, _) = values
                .iter()
                .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()).then(y.0.cmp(x.0)))?;
            Some((i, col, values))
        })
}

/// A constant pivot row of J_cp and its values by column.
type ConstantRow = (usize, BTreeMap<usize, f64>);

/// The state of the elimination while it is planned: the current patterns
/// of A (J_cp) and B (J_ca), and which rows and columns are done.
struct Planner<'a> {
    g: &'a Graph,
    jcp: &'a NodeMatrix,
    square: bool,
    a: Pattern,
    b: Pattern,
    pivoted: Vec<bool>,
    /// Rows updated by an earlier step (no longer their constants).
    touched: Vec<bool>,
    done: Vec<bool>,
    loaded: Vec<bool>,
}

impl Planner<'_> {
    /// The rows not yet pivoted that can hold a nonzero in `col`.
    fn candidates(&self, col: usize) -> Vec<usize> {
        (0..self.a.len())
            .filter(|&i| !self.pivoted[i] && self.a[i].contains(&col))
            .collect()
    }

    fn union(pat: &Pattern, rows: &[usize]) -> BTreeSet<usize> {
        rows.iter().flat_map(|&i| pat[i].iter().copied()).collect()
    }

    /// Greedy minimum degree: fewest candidate rows, then least fill.
    fn key(&self, c: usize) -> (bool, usize, usize, usize) {
        let cand = self.candidates(c);
        let union = Self::union(&self.a, &cand);
        (cand.is_empty(), cand.len(), union.len(), c)
    }

    /// The next column and, where it costs no more fill than the
    /// minimum-degree column (square systems only), a constant pivot row
    /// with its values.
    fn choose(&self) -> Option<(usize, Option<ConstantRow>)> {
        let n = self.done.len();
        let col = (0..n)
            .filter(|&c| !self.done[c])
            .min_by_key(|&c| self.key(c))?;
        let constant = self
            .square
            .then(|| constant_pivot(self.g, self.jcp, &self.a, &self.pivoted, &self.touched))
            .flatten()
            .filter(|&(_, c, _)| {
                let (kc, km) = (self.key(c), self.key(col));
                (kc.0, kc.1, kc.2) <= (km.0, km.1, km.2)
            });
        Some(match constant {
            Some((r, c, values)) => (c, Some((r, values))),
            None => (col, None),
        })
    }

    /// Plan the next step and update the patterns; `None` if no row can
    /// pivot (J_cp structurally singular).
    fn step(&mut self) -> Option<Step> {
        let (column, constant) = self.choose()?;
        let mut candidates = self.candidates(column);
        if candidates.is_empty() {
            return None;
        }
        let constant_row = constant.as_ref().map(|(r, _)| *r);
        if let Some(r) = constant_row {
            candidates.retain(|&i| i != r);
            candidates.insert(0, r);
        }
        let union = Self::union(&self.a, &candidates);
        let union_b = Self::union(&self.b, &candidates);
        let loads = self.loads(&candidates, constant_row);
        let fill = candidates
            .iter()
            .map(|&i| RowEntries {
                row: i,
                jcp: if constant_row == Some(i) {
                    Vec::new()
                } else {
                    union.difference(&self.a[i]).copied().collect()
                },
                jca: union_b.difference(&self.b[i]).copied().collect(),
            })
            .collect();
        let pivot = match constant {
            Some((_, values)) => Pivot::Constant(values),
            None if self.square => Pivot::Partial,
            None => Pivot::Givens,
        };
        self.eliminate(&candidates, column, &union, &union_b, &pivot);
        Some(Step {
            column,
            rest: union.iter().copied().filter(|&j| j != column).collect(),
            union: union.into_iter().collect(),
            union_b: union_b.into_iter().collect(),
            candidates,
            loads,
            fill,
            pivot,
        })
    }

    /// The candidate rows not loaded yet, with their current entries.
    fn loads(&mut self, candidates: &[usize], constant_row: Option<usize>) -> Vec<RowEntries> {
        let mut loads = Vec::new();
        for &i in candidates {
            if self.loaded[i] {
                continue;
            }
            let jcp = if constant_row == Some(i) {
                Vec::new()
            } else {
                self.a[i].iter().copied().collect()
            };
            let jca = self.b[i].iter().copied().collect();
            loads.push(RowEntries { row: i, jcp, jca });
            self.loaded[i] = true;
        }
        loads
    }

    /// The patterns after a step: every candidate holds the union, the
    /// others lose `column`, the pivot row and the column are done.
    fn eliminate(
        &mut self,
        candidates: &[usize],
        column: usize,
        union: &BTreeSet<usize>,
        union_b: &BTreeSet<usize>,
        pivot: &Pivot,
    ) {
        for &i in candidates {
            self.a[i] = union.clone();
            self.b[i] = union_b.clone();
        }
        for &i in &candidates[1..] {
            self.a[i].remove(&column);
            if !matches!(pivot, Pivot::Givens) {
                self.touched[i] = true;
            }
        }
        self.pivoted[candidates[0]] = true;
        self.done[column] = true;
    }
}

/// The work of one elimination step, and its selects.
fn step_count(s: &Step) -> (OpCount, usize) {
    let mut c = OpCount::default();
    let others = s.candidates.len() - 1;
    let (rest, rest_b) = (s.rest.len(), s.union_b.len());
    match &s.pivot {
        Pivot::Constant(values) => {
            let inv = 1.0 / Step::constant(values, s.column);
            let (mut mul, mut add) = (usize::from(inv != 1.0 && inv != -1.0), rest_b);
            mul += rest_b;
            for &j in &s.rest {
                let v = Step::constant(values, j);
                add += usize::from(v != 0.0);
                mul += usize::from(v != 0.0 && v != 1.0 && v != -1.0);
            }
            c.mul = others * mul;
            c.add = others * add;
            (c, 0)
        }
        Pivot::Partial => {
            c.div = 1;
            c.mul = others * (1 + rest + rest_b);
            c.add = others * (rest + rest_b);
            (c, others * (s.union.len() + rest_b))
        }
        Pivot::Givens => {
            c.sqrt = others;
            c.div = others + 1;
            c.mul = others * (4 + 4 * (rest + rest_b));
            c.add = others * (1 + 2 * (rest + rest_b));
            (c, 0)
        }
    }
}

/// The back substitution, last step first, over the nonzero entries of X,
/// with the cost of each row of X (by column of J_cp) and the pattern of X.
// The right-hand-side column m indexes the rows of X, as in the elimination.
#[allow(clippy::needless_range_loop)]
fn back_substitution(
    steps: &[Step],
    na: usize,
) -> (Vec<Substitution>, Vec<OpCount>, Vec<Vec<bool>>) {
    let n = steps.len();
    let mut back = Vec::new();
    let mut row_cost = vec![OpCount::default(); n];
    let mut x = vec![vec![false; na]; n];
    for (k, s) in steps.iter().enumerate().rev() {
        for m in 0..na {
            let terms: Vec<usize> = s.rest.iter().copied().filter(|&j| x[j][m]).collect();
            let has_b = s.union_b.contains(&m);
            if terms.is_empty() && !has_b {
                continue;
            }
            let cost = &mut row_cost[s.column];
            cost.mul += terms.len() + 1;
            cost.add += terms.len() - usize::from(!has_b);
            x[s.column][m] = true;
            back.push(Substitution {
                step: k,
                m,
                has_b,
                terms,
            });
        }
    }
    (back, row_cost, x)
}

/// The rows of X that J̄ needs: those J_mp multiplies, and the rows those
/// depend on through the back substitution.
fn needed_rows(steps: &[Step], jmp: &Pattern) -> Vec<bool> {
    let mut needed: Vec<bool> = (0..steps.len())
        .map(|j| jmp.iter().any(|r| r.contains(&j)))
        .collect();
    for s in steps {
        if needed[s.column] {
            for &j in &s.rest {
                needed[j] = true;
            }
        }
    }
    needed
}

impl EliminationPlan {
    /// Plan the structured solve for J_cp (r × n_p, r ≥ n_p), J_ca (r × n_a)
    /// and J_mp (tw × n_p); `None` if J_cp is structurally singular.
    pub fn new(
        g: &Graph,
        jcp: &NodeMatrix,
        jca: &NodeMatrix,
        jmp: &NodeMatrix,
    ) -> Option<EliminationPlan> {
        let rows = jcp.len();
        let n = jcp.first().map_or(0, |r| r.len());
        let na = jca.first().map_or(0, |r| r.len());
        if n == 0 || rows < n || jcp.iter().any(|r| r.len() != n) {
            return None;
        }
        let (a, b) = (pattern(g, jcp), pattern(g, jca));
        let mut planner = Planner {
            g,
            jcp,
            square: rows == n,
            a: a.clone(),
            b: b.clone(),
            pivoted: vec![false; rows],
            touched: vec![false; rows],
            done: vec![false; n],
            loaded: vec![false; rows],
        };
        let steps = (0..n).map(|_| planner.step()).collect::<Option<Vec<_>>>()?;
        let jmp = pattern(g, jmp);
        let (back, row_cost, x) = back_substitution(&steps, na);
        let jbar = jmp
            .iter()
            .map(|jp| {
                (0..na)
                    .map(|m| jp.iter().copied().filter(|&j| x[j][m]).collect())
                    .collect()
            })
            .collect();
        let mut plan = EliminationPlan {
            rows,
            jcp: a,
            jca: b,
            steps,
            back,
            x,
            jbar,
            count: Counts::default(),
        };
        plan.count = plan.counts(&row_cost, &needed_rows(&plan.steps, &jmp));
        Some(plan)
    }

    /// The counts of the solve and of J̄ (with only the `needed` rows of X).
    fn counts(&self, row_cost: &[OpCount], needed: &[bool]) -> Counts {
        let mut count = Counts::default();
        for s in &self.steps {
            let (c, selects) = step_count(s);
            count.elimination = count.elimination.plus(c);
            count.selects += selects;
        }
        count.solve = count.elimination;
        count.structured = count.elimination;
        for (c, &need) in row_cost.iter().zip(needed) {
            count.solve = count.solve.plus(*c);
            if need {
                count.structured = count.structured.plus(*c);
            }
        }
        let products: usize = self.jbar.iter().flatten().map(Vec::len).sum();
        count.structured.mul += products;
        count.structured.add += products;
        count
    }

    /// Whether J̄ reads J_mp and X (not where J_mp X is structurally 0).
    pub fn jbar_reads_x(&self) -> bool {
        self.jbar.iter().flatten().any(|terms| !terms.is_empty())
    }
}
