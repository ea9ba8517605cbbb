//! Analysis of a mobile robot (paper Sec. 5): whether A(θ) θ̇ = 0 integrates
//! (Frobenius: the distribution Δ spanned by the columns of Ã is involutive)
//! and the rank of the accessibility distribution (Δ closed under Lie
//! brackets, Chow–Rashevskii), and the degrees of mobility δ_m = 3 − rank C₁*(β_s)
//! and steerability δ_s = rank C₁s(β_s) of Campion, Bastin & d'Andréa-Novel (1996).
//!
//! Ranks are generic ranks: the largest numeric rank over seeded configurations.

use crate::ir::derivative::derivative;
use crate::ir::nonholonomic::{rank, samples, values, Construction, MobileModel};
use crate::ir::{Graph, Id};
use crate::model::mobile::MobileRobot;

/// What the Lie-bracket test found.
#[derive(Clone, Debug, PartialEq)]
pub struct Accessibility {
    /// Generic rank of Δ = span Ã.
    pub distribution: usize,
    /// Generic rank of Δ + [Δ, Δ]: equal to `distribution` iff Δ is involutive.
    pub with_brackets: usize,
    /// Generic rank of the accessibility distribution (all brackets).
    pub accessibility: usize,
    /// Longest bracket that added a direction (1: Δ itself).
    pub depth: usize,
    /// n: the dimension of the configuration space.
    pub n: usize,
}

impl Accessibility {
    /// Frobenius: the constraints integrate iff Δ is involutive.
    pub fn holonomic(&self) -> bool {
        self.with_brackets == self.distribution
    }

    /// The constraints that integrate (n − rank of the accessibility distribution).
    pub fn hidden_holonomic(&self) -> usize {
        self.n - self.accessibility
    }

    pub(crate) fn verdict(&self) -> &'static str {
        if self.holonomic() {
            "holonomic (Δ is involutive: the constraints integrate)"
        } else if self.accessibility == self.n {
            "nonholonomic (completely: the brackets span the configuration space)"
        } else {
            "nonholonomic (partly: some combinations of the constraints integrate)"
        }
    }
}

/// The whole report of `mechgen check` for a mobile robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Configuration variables n.
    pub n: usize,
    /// Inputs n_u (columns of Ã).
    pub n_inputs: usize,
    /// Rows of A and their generic rank.
    pub rows: usize,
    /// Generic rank of A.
    pub rank_a: usize,
    /// δ_m, δ_s and the maneuverability δ_M = δ_m + δ_s (wheels only).
    pub mobility: Option<usize>,
    /// The degree of steerability δ_s (wheels only).
    pub steerability: Option<usize>,
    /// The accessibility rank test (Lie brackets of the columns of Ã).
    pub accessibility: Accessibility,
    /// max |A Ã| over the sampled configurations.
    pub max_a_annihilator: f64,
    /// How Ã was built, in words.
    pub construction: String,
}

/// Columns of a node matrix as vector fields.
fn columns(m: &[Vec<Id>]) -> Vec<Vec<Id>> {
    let k = m.first().map_or(0, Vec::len);
    (0..k).map(|j| m.iter().map(|r| r[j]).collect()).collect()
}

/// [f, h] = (∂h/∂θ) f − (∂f/∂θ) h.
pub fn bracket(g: &mut Graph, f: &[Id], h: &[Id]) -> Vec<Id> {
    let n = f.len();
    (0..n)
        .map(|i| {
            let mut terms = Vec::new();
            for j in 0..n {
                let dh = derivative(g, h[i], j);
                let df = derivative(g, f[i], j);
                let a = g.mul(dh, f[j]);
                let b = g.mul(df, h[j]);
                terms.push(g.sub(a, b));
            }
            g.sum(&terms)
        })
        .collect()
}

fn generic_rank(g: &Graph, fields: &[Vec<Id>], qs: &[Vec<f64>]) -> usize {
    let flat: Vec<Id> = fields.iter().flatten().copied().collect();
    let n = fields.first().map_or(0, Vec::len);
    qs.iter()
        .map(|q| {
            let v = values(g, &flat, q);
            rank(
                &v.chunks(n.max(1)).map(<[f64]>::to_vec).collect::<Vec<_>>(),
                1e-8,
            )
        })
        .max()
        .unwrap_or(0)
}

/// The Lie-bracket test on the columns of Ã, at seeded configurations.
pub fn accessibility(model: &MobileModel, qs: &[Vec<f64>]) -> Accessibility {
    let mut g = model.graph.clone();
    let n = model.n();
    let base = columns(&model.annihilator);
    let distribution = generic_rank(&g, &base, qs);
    let mut all = base.clone();
    let mut last = base.clone();
    let mut rank_now = distribution;
    let mut with_brackets = distribution;
    let mut depth = 1;
    for level in 2..=n.max(2) {
        let mut fresh = Vec::new();
        for f in &base {
            for h in &last {
                let b = bracket(&mut g, f, h);
                let mut trial = all.clone();
                trial.push(b.clone());
                let r = generic_rank(&g, &trial, qs);
                if r > rank_now {
                    rank_now = r;
                    all = trial;
                    fresh.push(b);
                    depth = level;
                }
            }
        }
        if level == 2 {
            with_brackets = rank_now;
        }
        if fresh.is_empty() || rank_now == n {
            break;
        }
        last = fresh;
    }
    Accessibility {
        distribution,
        with_brackets,
        accessibility: rank_now,
        depth,
        n,
    }
}

/// max |A Ã| over configurations.
pub fn max_a_annihilator(model: &MobileModel, qs: &[Vec<f64>]) -> f64 {
    let a: Vec<Id> = model.pfaffian.iter().flatten().copied().collect();
    let at: Vec<Id> = model.annihilator.iter().flatten().copied().collect();
    let (n, nu) = (model.n(), model.n_inputs());
    let mut worst = 0.0f64;
    for q in qs {
        let av = values(&model.graph, &a, q);
        let atv = values(&model.graph, &at, q);
        for row in av.chunks(n) {
            for k in 0..nu {
                let s: f64 = (0..n).map(|j| row[j] * atv[j * nu + k]).sum();
                worst = worst.max(s.abs());
            }
        }
    }
    worst
}

/// Everything `mechgen check` says about a mobile robot.
pub fn report(robot: &MobileRobot, model: &MobileModel) -> Report {
    let qs = samples(robot, 12, 11);
    let n = model.n();
    let flat_a: Vec<Id> = model.pfaffian.iter().flatten().copied().collect();
    let rank_a = qs
        .iter()
        .map(|q| {
            let v = values(&model.graph, &flat_a, q);
            rank(&v.chunks(n).map(<[f64]>::to_vec).collect::<Vec<_>>(), 1e-9)
        })
        .max()
        .unwrap_or(0);
    let rows_rank = |rows: &[Vec<Id>]| {
        let flat: Vec<Id> = rows.iter().flatten().copied().collect();
        qs.iter()
            .map(|q| {
                let v = values(&model.graph, &flat, q);
                rank(&v.chunks(3).map(<[f64]>::to_vec).collect::<Vec<_>>(), 1e-9)
            })
            .max()
            .unwrap_or(0)
    };
    let (mobility, steerability) = if robot.wheels.is_empty() {
        (None, None)
    } else {
        let k = model.no_slip.len();
        let steered = &model.no_slip[k - model.steered_rows..];
        (
            Some(3 - rows_rank(&model.no_slip)),
            Some(rows_rank(steered)),
        )
    };
    let construction = match &model.construction {
        Construction::Wheels { rank } => format!(
            "closed form from the wheels (rank C1* = {rank}: {})",
            match rank {
                0 => "Σ = I",
                1 => "Σ = [c1, -c0, 0], [-c0 c2, -c1 c2, 1]",
                2 => "Σ = c_a × c_b",
                _ => "no body motion",
            }
        ),
        Construction::Elimination { pivots, .. } => {
            let names: Vec<&str> = pivots.iter().map(|&p| model.names[p].as_str()).collect();
            format!(
                "Gauss-Jordan on A, pivots {} chosen at home",
                names.join(", ")
            )
        }
    };
    Report {
        n,
        n_inputs: model.n_inputs(),
        rows: model.pfaffian.len(),
        rank_a,
        mobility,
        steerability,
        accessibility: accessibility(model, &qs),
        max_a_annihilator: max_a_annihilator(model, &qs),
        construction,
    }
}

impl Report {
    /// The text `mechgen check` prints under the file's line.
    pub fn text(&self, robot: &MobileRobot, model: &MobileModel) -> String {
        let mut s = String::new();
        let names = model.names.join(", ");
        s.push_str(&format!(
            "  counts    n = {} (θ = [{names}]), {} rows of A, rank A = {}, inputs n - rank A = {} (u = [{}])\n",
            self.n,
            self.rows,
            self.rank_a,
            self.n_inputs,
            model.inputs.join(", ")
        ));
        if let (Some(m), Some(st)) = (self.mobility, self.steerability) {
            let kinds: Vec<String> = robot
                .wheels
                .iter()
                .map(|w| format!("{} {}", w.kind.as_str(), w.name))
                .collect();
            s.push_str(&format!(
                "  wheels    {}\n  degrees   mobility δm = {m}, steerability δs = {st}, maneuverability δM = {} (type ({m},{st}), Campion et al. 1996)\n",
                kinds.join(", "),
                m + st
            ));
            if m == 0 {
                s.push_str("            no mobility: the wheels' no-slip rows have rank 3, the body cannot move\n");
            }
        }
        let a = &self.accessibility;
        s.push_str(&format!(
            "  Frobenius {}: rank Δ = {}, rank Δ + [Δ, Δ] = {}, accessibility rank {} of n = {} (brackets of depth {})\n",
            a.verdict(),
            a.distribution,
            a.with_brackets,
            a.accessibility,
            a.n,
            a.depth
        ));
        s.push_str(&format!(
            "  Ã(θ)      {}; max |A Ã| = {:.1e} over 12 configurations\n",
            self.construction, self.max_a_annihilator
        ));
        s
    }
}
