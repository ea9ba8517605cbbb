//! Mounting: the closed configuration nearest a reference that does not close
//!. A robot exported with its loops cut open (a URDF's
//! neutral configuration, an Extended-URDF's zero angles) has its cut frames
//! apart — 4 mm to 0.9 m and up to π rad for the Gepetto robots — so the
//! passive-only polish of [`super::assemble`] cannot close it: every joint,
//! active ones included, has to move.
//!
//! The search is globalised by multi-start and deterministic: from the
//! reference and from [`STARTS`] − 1 fixed pseudo-random starts around it
//! (spread growing from 0.3 to π rad, 0.3 × … for prismatic joints in
//! metres, each inside the joint's limits), a bounded Levenberg–Marquardt
//! over all joints drives max |c(θ)| down; the [`REFINED`] nearest closed
//! results are then moved to the nearest point of the constraint manifold,
//! θ ← θ + α d − J_c⁺(c + α J_c d) with d = θ_ref − θ (the minimum-norm step
//! that keeps c = 0 to first order and goes towards the reference, α halved
//! until it is accepted), each step closed again by θ ← θ − J_c⁺ c. Of the
//! distinct configurations so reached the nearest (Euclidean in θ, a
//! revolute joint without limits measured modulo 2π) is the mounted one; the
//! branch report says how many others were found and how far the next is.

use super::assembly::{clamp, gauss_newton_min_norm, levenberg_marquardt, worst_row, ASSEMBLED};
use super::evaluate::Evaluator;
use crate::model::{JointKind, Mechanism};
use std::f64::consts::PI;

/// Starts of the multi-start search (the reference is the first).
pub const STARTS: usize = 24;
/// Two closed configurations closer than this (max |Δθ|) are the same one.
const SAME: f64 = 1e-4;
/// Steps of the move towards the reference along the constraint manifold.
const NEAREST_STEPS: usize = 50;
/// Singular values below this fraction of σ_max are dropped from J_c⁺.
const CUTOFF: f64 = 1e-10;
/// The closed results of the starts, nearest first, that are moved to the nearest point.
const REFINED: usize = 4;
/// The move towards the reference stops when a step gains less than this
/// (relative): the mounted home must close exactly, not be the nearest to
/// the last digit.
const NEAR_ENOUGH: f64 = 1e-9;
/// Halvings of a step towards the reference before giving up.
const HALVINGS: usize = 12;

/// A mounted (closed) configuration near the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Mounted {
    /// The closed configuration θ.
    pub q: Vec<f64>,
    /// max |c(θ)| there.
    pub residual: f64,
    /// max |c| at the reference.
    pub residual_before: f64,
    /// Starts from which the loops closed.
    pub closed_starts: usize,
    /// Distinct configurations the nearest [`REFINED`] of those reached
    /// when moved to the nearest point (the branches compared).
    pub branches: usize,
    /// ‖θ − θ_ref‖ of the mounted configuration.
    pub distance: f64,
    /// ‖θ − θ_ref‖ of the next nearest one found, if any.
    pub next_distance: Option<f64>,
    /// Per joint: (index, reference value, mounted value), every joint.
    pub moves: Vec<(usize, f64, f64)>,
}

/// No closed configuration was found.
#[derive(Clone, Debug, PartialEq)]
pub struct MountError {
    /// The smallest max |c| reached from any start.
    pub residual: f64,
    /// The constraint row that missed most there, as `chain1-chain2.x`.
    pub worst_row: String,
    /// Its index among the constraint rows.
    pub row: usize,
}

impl Mounted {
    /// What mounting did, for a note or a warning: the branch and the joints that moved most.
    pub fn report(&self, m: &Mechanism) -> String {
        let mut moved: Vec<&(usize, f64, f64)> = self
            .moves
            .iter()
            .filter(|(_, a, b)| (a - b).abs() > 1e-12)
            .collect();
        moved.sort_by(|a, b| (b.2 - b.1).abs().total_cmp(&(a.2 - a.1).abs()));
        let list: Vec<String> = moved
            .iter()
            .map(|(j, a, b)| {
                format!(
                    "`{}` {:+.4} ({} -> {})",
                    m.joints[*j].name,
                    b - a,
                    short(*a),
                    short(*b)
                )
            })
            .collect();
        let branch = match self.next_distance {
            Some(d) => format!(
                "the nearest of {} distinct closed configurations (from the {} of {STARTS} starts that closed; the next is {d:.3} away)",
                self.branches, self.closed_starts
            ),
            None => format!(
                "the only closed configuration (from the {} of {STARTS} starts that closed)",
                self.closed_starts
            ),
        };
        format!(
            "the reference configuration does not close the loops (max |c| = {:.3e}); mounted at {branch}, {:.3} from the reference, residual {:.1e}; moved: {}",
            self.residual_before,
            self.distance,
            self.residual,
            if list.is_empty() { "none".to_string() } else { list.join(", ") }
        )
    }
}

fn short(x: f64) -> String {
    format!("{x:.6}")
}

/// The closed configuration nearest `reference` within the joints' limits, or the best residual reached.
pub fn mount(ev: &Evaluator, m: &Mechanism, reference: &[f64]) -> Result<Mounted, MountError> {
    let limits: Vec<Option<(f64, f64)>> = m.joints.iter().map(|j| j.limits).collect();
    let all: Vec<usize> = (0..reference.len()).collect();
    let residual_before = ev.residual(reference).amax();
    let mut found: Vec<(f64, Vec<f64>)> = Vec::new();
    let mut best: Option<(f64, Vec<f64>)> = None;
    for k in 0..STARTS {
        let mut q = start(m, reference, k, &limits);
        levenberg_marquardt(ev, &mut q, &all, &limits);
        let reached = ev.residual(&q).amax();
        if best.as_ref().is_none_or(|(r, _)| reached < *r) {
            best = Some((reached, q.clone()));
        }
        if reached <= ASSEMBLED {
            unwrap_near(m, &mut q, reference);
            found.push((distance(m, &q, reference), q));
        }
    }
    // the nearest few move on to the nearest point of their part of the manifold
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    let closed_starts = found.len();
    found.truncate(REFINED);
    let mut refined: Vec<(f64, Vec<f64>)> = Vec::new();
    for (_, mut q) in found {
        toward(ev, m, &mut q, reference, &limits);
        gauss_newton_min_norm(ev, &mut q, &all);
        unwrap_near(m, &mut q, reference);
        if ev.residual(&q).amax() > ASSEMBLED || !inside(&q, &limits) {
            continue;
        }
        if !refined.iter().any(|(_, o)| same(o, &q)) {
            refined.push((distance(m, &q, reference), q));
        }
    }
    let mut found = refined;
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    let Some((distance, q)) = found.first().cloned() else {
        let (residual, q) = best.expect("at least one start");
        let (row, _, worst_row) = worst_row(ev, &q);
        return Err(MountError {
            residual,
            worst_row,
            row,
        });
    };
    Ok(Mounted {
        residual: ev.residual(&q).amax(),
        residual_before,
        closed_starts,
        branches: found.len(),
        distance,
        next_distance: found.get(1).map(|f| f.0),
        moves: (0..q.len()).map(|j| (j, reference[j], q[j])).collect(),
        q,
    })
}

/// Start `k`: the reference, then fixed pseudo-random offsets (a 64-bit LCG
/// seeded by `k`) of a spread growing with `k`, clamped to the limits.
fn start(m: &Mechanism, reference: &[f64], k: usize, limits: &[Option<(f64, f64)>]) -> Vec<f64> {
    let mut q = reference.to_vec();
    if k == 0 {
        return q;
    }
    let spread = 0.3 + (PI - 0.3) * (k - 1) as f64 / (STARTS - 2).max(1) as f64;
    let mut state = 0x9e37_79b9_7f4a_7c15_u64 ^ (k as u64).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    for (v, j) in q.iter_mut().zip(&m.joints) {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let unit = (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
        let scale = match j.kind {
            JointKind::Revolute => spread,
            JointKind::Prismatic => 0.1 * spread,
        };
        *v += unit * scale;
    }
    clamp(&mut q, limits);
    q
}

/// Moves a closed `q` towards `reference` along the constraint manifold:
/// the step α d − J_c⁺(c + α J_c d), closed again by θ ← θ − J_c⁺ c, is
/// taken where it still closes and is nearer; α starts at twice the last
/// accepted one (at most 1) and is halved until then.
fn toward(
    ev: &Evaluator,
    m: &Mechanism,
    q: &mut [f64],
    reference: &[f64],
    limits: &[Option<(f64, f64)>],
) {
    let all: Vec<usize> = (0..q.len()).collect();
    let mut alpha: f64 = 1.0;
    for _ in 0..NEAREST_STEPS {
        let d: Vec<f64> = (0..q.len())
            .map(|j| wrapped(m, j, reference[j] - q[j]))
            .collect();
        let j = ev.constraint_jacobian(q);
        let c = ev.residual(q);
        let now = distance(m, q, reference);
        let mut accepted = None;
        for _ in 0..HALVINGS {
            let ad: Vec<f64> = d.iter().map(|v| alpha * v).collect();
            let jd = j.mul_vec(&ad);
            let rhs: Vec<f64> = c.iter().zip(&jd).map(|(c, jd)| -c - jd).collect();
            let correction = j.min_norm_solve(&rhs, CUTOFF);
            let mut trial: Vec<f64> = (0..q.len()).map(|i| q[i] + ad[i] + correction[i]).collect();
            clamp(&mut trial, limits);
            gauss_newton_min_norm(ev, &mut trial, &all);
            let nearer = distance(m, &trial, reference);
            if ev.residual(&trial).amax() <= ASSEMBLED && inside(&trial, limits) && nearer < now {
                accepted = Some((trial, nearer));
                break;
            }
            alpha *= 0.5;
        }
        let Some((trial, nearer)) = accepted else {
            return;
        };
        q.copy_from_slice(&trial);
        if now - nearer < NEAR_ENOUGH * now.max(1.0) {
            return;
        }
        alpha = (2.0 * alpha).min(1.0);
    }
}

/// Each revolute joint without limits taken to within π of the reference.
fn unwrap_near(m: &Mechanism, q: &mut [f64], reference: &[f64]) {
    for j in 0..q.len() {
        q[j] = reference[j] + wrapped(m, j, q[j] - reference[j]);
    }
}

/// A revolute joint without limits: the difference taken modulo 2π into (−π, π].
fn wrapped(m: &Mechanism, j: usize, delta: f64) -> f64 {
    let joint = &m.joints[j];
    if joint.kind == JointKind::Revolute && joint.limits.is_none() {
        let w = delta.rem_euclid(2.0 * PI);
        if w > PI {
            w - 2.0 * PI
        } else {
            w
        }
    } else {
        delta
    }
}

fn distance(m: &Mechanism, q: &[f64], reference: &[f64]) -> f64 {
    (0..q.len())
        .map(|j| wrapped(m, j, q[j] - reference[j]).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn same(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < SAME)
}

fn inside(q: &[f64], limits: &[Option<(f64, f64)>]) -> bool {
    q.iter()
        .zip(limits)
        .all(|(v, l)| l.is_none_or(|(lo, hi)| (lo..=hi).contains(v)))
}
