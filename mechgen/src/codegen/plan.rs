//! The plan of a generated module, decided before any code is written: the
//! sizes, the partitions of J_c and J_m (eq. 5–6), how J_cp is solved for J̄
//! and C (eq. 7–8) and for the Newton step of the closure solve (eq. 5), and
//! the operation counts of the header as data. The emitters (`module.rs`,
//! `reduced.rs`) only read it.
//!
//! Other strategies plug in as variants of [`JcpStrategy`] (chosen in
//! [`JcpStrategy::choose`] and, for L-leg platforms, `or_per_leg`; emitted
//! in `reduced.rs`).

use super::composite;
use super::elimination::{self, flops, Plan as Elimination, Solve};
use super::module::flat;
use super::platform_schur::{self, Chosen};
use super::Trig;
use crate::ir::opcount::OpCount;
use crate::ir::{Graph, Id, Kinematics, NodeMatrix};
use crate::model::Mechanism;

/// The dimensions of the module (n, n_a, n_p, r and the twist rows).
#[derive(Clone, Copy, Debug)]
pub struct Sizes {
    pub n: usize,
    pub na: usize,
    pub np: usize,
    pub r: usize,
    pub tw: usize,
}

/// The partitions of J_c and J_m as graph nodes (eq. 5–6).
pub struct Partitions {
    pub jca: NodeMatrix,
    pub jcp: NodeMatrix,
    pub jma: NodeMatrix,
    pub jmp: NodeMatrix,
}

/// How X = J_cp⁻¹ J_ca (J_cp⁺ J_ca when n_p < r) is computed (eq. 7).
pub enum JcpStrategy {
    /// n_p = 0: nothing to solve, J̄ = J_ma and C = J_ca.
    NoPassive,
    /// The structured elimination of `elimination.rs`, no more operations
    /// than the dense path.
    Structured(Box<Elimination>),
    /// The runtime's dense `lu_solve` (n_p = r), with the structured plan
    /// that lost, if there was one, for the header.
    DenseLu { rejected: Option<Elimination> },
    /// The runtime's `lstsq` (n_p < r), likewise.
    LeastSquares { rejected: Option<Elimination> },
    /// An L-leg platform (`analysis::legs`): J̄ by the per-leg Schur
    /// complement through the platform twist (`platform_schur.rs`), where it
    /// needs fewer operations than `otherwise`, which still gives X where C
    /// needs it (n_p < r).
    PerLeg {
        legs: Box<Chosen>,
        otherwise: Box<JcpStrategy>,
    },
}

/// How the Newton step of `solve_closure` solves J_cp Δ = −c.
pub enum NewtonStrategy {
    /// `solve_newton`, the structured elimination with one right-hand side.
    Structured(Box<Elimination>),
    /// The runtime's dense solve inside `solve_closure`.
    Dense,
    /// An L-leg platform's step and branch invariant by its legs
    /// (`platform_newton.rs`), where `Settings::per_leg_schur` allows it.
    PerLeg(Box<super::platform_newton::LegsNewton>),
}

/// How a function over several chains is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Composite {
    /// Calls of the per-chain functions: fusing would share no terms.
    Calls,
    /// One body: the chains share terms (a common prefix) that calls would
    /// compute twice.
    Fused,
}

/// The composites of the module (`composite.rs`).
pub struct Composites {
    pub chain_poses: Composite,
    pub stacked_jacobian: Composite,
    pub manipulator_jacobian: Composite,
}

/// Everything `module()` decides before emitting.
pub struct ModulePlan {
    pub sizes: Sizes,
    pub partitions: Partitions,
    pub jcp: JcpStrategy,
    pub newton: NewtonStrategy,
    pub composites: Composites,
}

/// One line of the header: a function, its operation count and what the
/// count leaves out or includes.
#[derive(Clone, Debug)]
pub struct CountLine {
    pub name: String,
    pub count: OpCount,
    pub note: Option<String>,
}

/// Rows of `m`, columns `cols`.
fn select_columns(m: &NodeMatrix, cols: &[usize]) -> NodeMatrix {
    m.iter()
        .map(|row| cols.iter().map(|&c| row[c]).collect())
        .collect()
}

impl ModulePlan {
    pub fn new(m: &Mechanism, k: &Kinematics, trig: Trig, per_leg_schur: bool) -> ModulePlan {
        let (active, passive) = (m.active(), m.passive());
        let sizes = Sizes {
            n: m.joints.len(),
            na: active.len(),
            np: passive.len(),
            r: k.residual.len(),
            tw: m.space.twist_dim(),
        };
        let partitions = Partitions {
            jca: select_columns(&k.constraint_jacobian, &active),
            jcp: select_columns(&k.constraint_jacobian, &passive),
            jma: select_columns(&k.manipulator_jacobian, &active),
            jmp: select_columns(&k.manipulator_jacobian, &passive),
        };
        let jcp = JcpStrategy::choose(&k.graph, &partitions, sizes);
        let jcp = if per_leg_schur {
            jcp.or_per_leg(m, k, &partitions, sizes)
        } else {
            jcp
        };
        let by_legs = per_leg_schur
            .then(|| super::platform_newton::choose(m, k, &partitions.jcp))
            .flatten();
        let newton = match by_legs {
            Some(legs) => NewtonStrategy::PerLeg(Box::new(legs)),
            None => NewtonStrategy::choose(k, &partitions, sizes),
        };
        ModulePlan {
            sizes,
            partitions,
            jcp,
            newton,
            composites: Composites::choose(k, trig),
        }
    }
}

impl Composites {
    /// Calls wherever the fused body costs as much as the per-chain ones
    /// together and computes the same nodes. With batched trigonometry, a
    /// fused body computes the sines and cosines of all chains in one batch
    /// (measured 1.2–1.5× faster for the four-bar's and the 6-UPS's poses),
    /// so it is kept where two chains or more need them.
    pub fn choose(k: &Kinematics, trig: Trig) -> Composites {
        let g = &k.graph;
        let all: Vec<usize> = (0..k.chains.len()).collect();
        let pays = |fused: &[Id], parts: &[Vec<Id>]| {
            let counts: Vec<OpCount> = parts.iter().map(|p| OpCount::of(g, p)).collect();
            let sum = counts.iter().fold(OpCount::default(), |c, p| c.plus(*p));
            let batches = counts.iter().filter(|c| c.sin_cos > 0).count();
            if flops(OpCount::of(g, fused)) < flops(sum) || (trig == Trig::Batched && batches > 1) {
                Composite::Fused
            } else {
                Composite::Calls
            }
        };
        let spread = |m: &NodeMatrix, chains: &[usize]| {
            let parts: Vec<Vec<Id>> = chains
                .iter()
                .map(|&c| flat(&k.chains[c].jacobian))
                .collect();
            if composite::is_spread(g, k, m, chains) {
                pays(&flat(m), &parts)
            } else {
                Composite::Fused
            }
        };
        let poses: Vec<Vec<Id>> = k.chains.iter().map(|c| c.pose.flat()).collect();
        Composites {
            chain_poses: pays(&poses.concat(), &poses),
            stacked_jacobian: spread(&k.stacked_jacobian, &all),
            manipulator_jacobian: spread(&k.manipulator_jacobian, &[k.end_effector]),
        }
    }
}

/// `lu_solve` when J_cp is square, else `lstsq`.
fn dense_name(s: Sizes) -> &'static str {
    if s.np == s.r {
        "lu_solve"
    } else {
        "lstsq"
    }
}

impl JcpStrategy {
    /// The structured elimination where it needs no more operations than the
    /// dense solve and J_mp·X, else the dense solve.
    pub fn choose(g: &Graph, p: &Partitions, s: Sizes) -> JcpStrategy {
        if s.np == 0 {
            return JcpStrategy::NoPassive;
        }
        let plan = if s.np <= s.r {
            elimination::plan(g, &p.jcp, &p.jca, &p.jmp)
        } else {
            None
        };
        match plan {
            Some(e) if flops(e.structured) <= flops(e.dense) => {
                JcpStrategy::Structured(Box::new(e))
            }
            rejected if s.np == s.r => JcpStrategy::DenseLu { rejected },
            rejected => JcpStrategy::LeastSquares { rejected },
        }
    }

    /// `self`, or the per-leg Schur complement where `m` is an L-leg
    /// platform and J̄ needs fewer operations that way
    /// ([`platform_schur::choose`], against J̄'s count by `self` after the
    /// partitions and the selects of its pivoting).
    fn or_per_leg(self, m: &Mechanism, k: &Kinematics, p: &Partitions, s: Sizes) -> JcpStrategy {
        let (current, note) = self.reduced_count(s, OpCount::default());
        let selects = match &self {
            JcpStrategy::Structured(e) => e.selects,
            _ => 0,
        };
        let jcp = [&p.jcp, &p.jca, &p.jma, &p.jmp];
        match platform_schur::choose(m, k, jcp, current, selects, &note) {
            Some(legs) => JcpStrategy::PerLeg {
                legs: Box::new(legs),
                otherwise: Box::new(self),
            },
            None => self,
        }
    }

    /// The strategy that solves for X: `otherwise` of the per-leg one.
    pub fn general(&self) -> &JcpStrategy {
        match self {
            JcpStrategy::PerLeg { otherwise, .. } => otherwise,
            _ => self,
        }
    }

    /// The operations of the solve alone (with J_mp·X for the structured one).
    pub fn solve_cost(&self, s: Sizes) -> OpCount {
        match self {
            JcpStrategy::PerLeg { otherwise, .. } => otherwise.solve_cost(s),
            JcpStrategy::NoPassive => OpCount::default(),
            JcpStrategy::Structured(e) => e.structured,
            JcpStrategy::DenseLu { .. } => OpCount::lu_solve(s.np, s.na),
            JcpStrategy::LeastSquares { .. } => OpCount::lstsq(s.r, s.np, s.na),
        }
    }

    /// What the header says of the solve, `None` without one.
    pub fn note(&self, s: Sizes) -> Option<String> {
        let Sizes { np, na, r, .. } = s;
        match self {
            JcpStrategy::NoPassive => None,
            JcpStrategy::PerLeg { otherwise, .. } => otherwise.note(s),
            JcpStrategy::Structured(e) => Some(format!(
                "solve_jcp, the structured elimination of J_cp {r}×{np} with {na} right-hand sides ({} ops with J_mp·X over its nonzero terms; the dense {} and J_mp·X: {} ops),",
                flops(e.structured),
                dense_name(s),
                flops(e.dense)
            )),
            JcpStrategy::DenseLu { rejected } => Some(match rejected {
                Some(e) => format!(
                    "lu_solve {np}×{np} with {na} right-hand sides ({} ops with J_mp·X; the structured elimination: {})",
                    flops(e.dense),
                    flops(e.structured)
                ),
                None => format!("lu_solve {np}×{np} with {na} right-hand sides"),
            }),
            JcpStrategy::LeastSquares { rejected } => Some(match rejected {
                Some(e) => format!(
                    "lstsq {r}×{np} with {na} right-hand sides (estimated; {} ops with J_mp·X; the structured elimination: {})",
                    flops(e.dense),
                    flops(e.structured)
                ),
                None => format!("lstsq {r}×{np} with {na} right-hand sides (estimated)"),
            }),
        }
    }

    /// The count and note of J̄ = J_ma − J_mp X (eq. 8), over `partitions`.
    pub fn reduced_count(&self, s: Sizes, partitions: OpCount) -> (OpCount, Option<String>) {
        if let JcpStrategy::PerLeg { legs, .. } = self {
            return (partitions.plus(legs.count), Some(legs.note.clone()));
        }
        let Some(note) = self.note(s) else {
            return (partitions, None);
        };
        let count = match self {
            // The structured count already holds the nonzero J_mp·X products.
            JcpStrategy::Structured(e) => partitions.plus(e.structured),
            _ => partitions
                .plus(self.solve_cost(s))
                .plus(OpCount::sub_mul(s.tw, s.np, s.na)),
        };
        (count, Some(format!("including {note} and J_ma − J_mp·X")))
    }

    /// The count and note of C = J_ca − J_cp X, over `partitions`.
    pub fn consistency_count(&self, s: Sizes, partitions: OpCount) -> (OpCount, Option<String>) {
        if let JcpStrategy::PerLeg { otherwise, .. } = self {
            return otherwise.consistency_count(s, partitions);
        }
        if s.r == 0 {
            return (
                OpCount::default(),
                Some("empty: no constraints".to_string()),
            );
        }
        if s.np == s.r {
            return (
                OpCount::default(),
                Some("zero by construction: n_p = r".to_string()),
            );
        }
        let Some(note) = self.note(s) else {
            return (partitions, None);
        };
        let solve = match self {
            JcpStrategy::Structured(e) => e.solve,
            _ => self.solve_cost(s),
        };
        let count = partitions
            .plus(solve)
            .plus(OpCount::sub_mul(s.r, s.np, s.na));
        (count, Some(format!("including {note} and J_ca − J_cp·X")))
    }
}

impl NewtonStrategy {
    /// The structured elimination with the residual as its one right-hand
    /// side, where that is cheaper than the runtime's dense solve.
    pub fn choose(k: &Kinematics, p: &Partitions, s: Sizes) -> NewtonStrategy {
        if s.np == 0 || s.np > s.r {
            return NewtonStrategy::Dense;
        }
        let residual_column: NodeMatrix = k.residual.iter().map(|&id| vec![id]).collect();
        match elimination::plan_named(
            &k.graph,
            &p.jcp,
            &residual_column,
            &Vec::new(),
            &Solve::newton(),
        ) {
            Some(e) if flops(e.solve) <= flops(e.dense) => NewtonStrategy::Structured(Box::new(e)),
            _ => NewtonStrategy::Dense,
        }
    }

    /// What the header says of one step of `solve_closure`.
    pub fn note(&self, s: Sizes) -> String {
        let dense = dense_name(s);
        match self {
            NewtonStrategy::Structured(e) => format!(
                "per Newton step, plus solve_newton: {} ops (the dense {dense}: {})",
                flops(e.solve),
                flops(e.dense)
            ),
            NewtonStrategy::Dense if s.np == 0 => {
                "once: nothing to solve without passive joints".to_string()
            }
            NewtonStrategy::Dense => format!("per Newton step, plus {dense} {}×{}", s.r, s.np),
            NewtonStrategy::PerLeg(legs) => legs.note.clone(),
        }
    }
}

/// The header of a generated module: provenance and one count line per
/// function.
pub fn header(first_line: &str, lines: &[CountLine]) -> String {
    let mut header = format!(
        "{first_line}\n\
         //\n\
         // Operation counts (add includes sub; negations and the constants of `consts`,\n\
         // computed when the code is generated, are free):\n"
    );
    for line in lines {
        header.push_str(&format!("//   {}: {}", line.name, line.count));
        if let Some(p) = &line.note {
            header.push_str(&format!(" ({p})"));
        }
        header.push('\n');
    }
    header.push('\n');
    header
}
