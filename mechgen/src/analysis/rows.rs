//! Dependent closure rows (docs/method.md "Dependent closure rows"): which of
//! the rows a closure writes are independent, decided on a generic set of
//! *closed* configurations, not from one numerical rank at home.
//!
//! 1. Samples: home (assembled) and [`SAMPLES`] closed configurations near
//!    it, each a seeded random step of length [`STEP`] in the null space of
//!    J_c (d − J_c⁺ J_c d) closed again by the assembly's solves
//!    ([`super::close_all_joints`]).
//! 2. The generic rank ρ = max over the samples of the numerical rank of
//!    J_c, singular values above [`RANK_TOLERANCE`] · σ_max: a home residual
//!    of 1e-14 or 2e-16 gives the same ρ.
//! 3. Rows are kept greedily in canonical order (closure by closure, extra
//!    chain by extra chain, twist row by twist row; for a spherical loop's
//!    pose closure the rotation rows first) when the kept rows stay
//!    independent at *every* sample. Where that keeps fewer than ρ rows (the
//!    dependent direction turns with the configuration: the radial row of a
//!    spherical loop's position closure), the rows of those closures are
//!    written in the reference chain's end frame ([`RowFrame::Reference`])
//!    and selected there; if neither reaches ρ, the better selection is kept
//!    with a warning.
//! 4. The reason is named from the structure where one applies
//!    ([`LoopShape`]): a planar loop, a spherical loop, or "dependent on the
//!    constraint manifold".

use super::dense::Dense;
use super::evaluate::{Evaluator, Numbers};
use crate::model::{Constrain, JointKind, Mechanism, RowFrame, RowSelection, Space};

/// Closed configurations sampled besides home.
pub const SAMPLES: usize = 10;
/// The length of the null-space step of a sample (radians or metres).
pub const STEP: f64 = 0.1;
/// Singular values below this fraction of σ_max(J_c) count as zero.
pub const RANK_TOLERANCE: f64 = 1e-8;
/// Geometric tests (parallel axes, a common point) to this relative accuracy.
const GEOMETRY_TOLERANCE: f64 = 1e-9;

/// Closed configurations near `home` (home first), seeded and deterministic.
pub(crate) fn closed_samples(ev: &Evaluator, home: &[f64]) -> Vec<Vec<f64>> {
    let mut samples = vec![home.to_vec()];
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let jc = ev.constraint_jacobian(home);
    for _ in 0..SAMPLES {
        let d: Vec<f64> = home.iter().map(|_| next()).collect();
        let jd = jc.mul_vec(&d);
        let back = jc.min_norm_solve(&jd, 1e-12);
        let null: Vec<f64> = d.iter().zip(&back).map(|(a, b)| a - b).collect();
        let norm = null.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm < 1e-12 {
            continue;
        }
        let start: Vec<f64> = home
            .iter()
            .zip(&null)
            .map(|(h, v)| h + STEP * v / norm)
            .collect();
        if let Ok(q) = super::close_all_joints(ev, &start) {
            samples.push(q);
        }
    }
    samples
}

/// The numerical rank of `m` with singular values above `floor`.
pub(crate) fn rank_above(m: &Dense, floor: f64) -> usize {
    m.singular_values().iter().filter(|&&s| s > floor).count()
}

/// The rank floor of a sample: [`RANK_TOLERANCE`] · σ_max(J_c).
pub(crate) fn floor_of(jc: &Dense) -> f64 {
    RANK_TOLERANCE * jc.singular_values().first().copied().unwrap_or(0.0)
}

/// What the structure of a closure's loop says about its rows.
#[derive(Clone, Debug, PartialEq)]
pub enum LoopShape {
    /// Every revolute axis parallel to `normal`, every prismatic axis
    /// perpendicular to it.
    Planar {
        /// The common direction of the revolute axes.
        normal: [f64; 3],
    },
    /// Every joint a revolute whose axis passes through `centre`.
    Spherical {
        /// The common point of the axes.
        centre: [f64; 3],
    },
    /// Neither.
    General,
}

/// One written row of a closure: (closure, extra chain, twist row).
type RowId = (usize, usize, usize);

/// The rows of every closure, the reason for each dropped set, and the
/// generic rank: the report of [`select`].
#[derive(Clone, Debug, PartialEq)]
pub struct RowReport {
    /// ρ: the generic rank of J_c over the samples.
    pub generic_rank: usize,
    /// The rows as written (the sum of the closures' [`crate::model::Closure::rows`]).
    pub written: usize,
    /// The closed configurations the decision was made on (home included).
    pub samples: usize,
    /// Set where no selection of ρ rows is independent at every sample.
    pub warning: Option<String>,
}

/// Select the independent rows of `m` (evaluated by `ev`, every row
/// written, in the base frame) over `samples`: `m` with its closures'
/// selections set, and the report.
pub(crate) fn select(
    ev: &Evaluator,
    m: &Mechanism,
    samples: &[Vec<f64>],
) -> (Mechanism, RowReport) {
    let numbers: Vec<Numbers> = samples.iter().map(|q| ev.at(q)).collect();
    let floors: Vec<f64> = numbers
        .iter()
        .map(|n| floor_of(&n.constraint_jacobian))
        .collect();
    let generic_rank = numbers
        .iter()
        .zip(&floors)
        .map(|(n, &f)| rank_above(&n.constraint_jacobian, f))
        .max()
        .unwrap_or(0);
    let written = ev.kinematics.residual.len();
    let mut report = RowReport {
        generic_rank,
        written,
        samples: samples.len(),
        warning: None,
    };
    if generic_rank == written {
        return (m.clone(), report);
    }
    let shapes: Vec<LoopShape> = (0..m.closures.len())
        .map(|ci| loop_shape(m, &numbers[0], ci))
        .collect();
    let mut frames: Vec<RowFrame> = m
        .closures
        .iter()
        .zip(&shapes)
        .map(|(c, s)| match (s, c.constrain) {
            (LoopShape::Spherical { .. }, Constrain::Position) => RowFrame::Reference,
            _ => RowFrame::Base,
        })
        .collect();
    let mut kept = greedy(m, &numbers, &floors, &shapes, &frames);
    if kept.len() < generic_rank && m.space == Space::Spatial {
        let dropping: Vec<usize> = (0..m.closures.len())
            .filter(|&ci| dropped_any(m, &kept, ci))
            .collect();
        let mut local = frames.clone();
        for &ci in &dropping {
            local[ci] = RowFrame::Reference;
        }
        let in_local = greedy(m, &numbers, &floors, &shapes, &local);
        if in_local.len() > kept.len() {
            kept = in_local;
            frames = local;
        }
    }
    if kept.len() < generic_rank {
        report.warning = Some(format!(
            "no choice of {generic_rank} closure rows is independent at every one of {} closed configurations near home; {} rows kept",
            samples.len(),
            kept.len()
        ));
    }
    let mut out = m.clone();
    for (ci, closure) in out.closures.iter_mut().enumerate() {
        // Every row kept: the base frame's rows span the same space.
        if !dropped_any(m, &kept, ci) {
            continue;
        }
        let extra = closure.chains.len() - 1;
        let rows: Vec<Vec<usize>> = (0..extra)
            .map(|k| {
                let mut r: Vec<usize> = kept
                    .iter()
                    .filter(|&&(c, kk, _)| c == ci && kk == k)
                    .map(|&(_, _, t)| t)
                    .collect();
                r.sort_unstable();
                r
            })
            .collect();
        closure.selection = Some(RowSelection {
            frame: frames[ci],
            kept: rows,
            reason: reason(&shapes[ci], closure.constrain, generic_rank, samples.len()),
        });
    }
    (out, report)
}

fn dropped_any(m: &Mechanism, kept: &[RowId], ci: usize) -> bool {
    let c = &m.closures[ci];
    let written = c.rows(m.space).len() * (c.chains.len() - 1);
    kept.iter().filter(|r| r.0 == ci).count() < written
}

/// The rows in the order the greedy selection tries them.
fn canonical_order(m: &Mechanism, shapes: &[LoopShape]) -> Vec<RowId> {
    let mut order = Vec::new();
    for (ci, c) in m.closures.iter().enumerate() {
        let mut rows = c.rows(m.space);
        if matches!(shapes[ci], LoopShape::Spherical { .. }) && c.constrain == Constrain::Pose {
            rows.rotate_left(3);
        }
        for k in 0..c.chains.len() - 1 {
            order.extend(rows.iter().map(|&t| (ci, k, t)));
        }
    }
    order
}

/// Keep each row, in canonical order, when the kept rows stay independent at every sample.
fn greedy(
    m: &Mechanism,
    numbers: &[Numbers],
    floors: &[f64],
    shapes: &[LoopShape],
    frames: &[RowFrame],
) -> Vec<RowId> {
    let rows_at: Vec<Vec<(RowId, Vec<f64>)>> =
        numbers.iter().map(|n| framed_rows(m, n, frames)).collect();
    let mut kept: Vec<RowId> = Vec::new();
    for row in canonical_order(m, shapes) {
        let mut trial = kept.clone();
        trial.push(row);
        let independent = rows_at.iter().zip(floors).all(|(rows, &floor)| {
            let picked: Vec<&Vec<f64>> = trial
                .iter()
                .filter_map(|t| rows.iter().find(|(id, _)| id == t).map(|(_, r)| r))
                .collect();
            let cols = picked.first().map_or(0, |r| r.len());
            let mat = Dense::from_fn(picked.len(), cols, |i, j| picked[i][j]);
            rank_above(&mat, floor) == trial.len()
        });
        if independent {
            kept = trial;
        }
    }
    kept
}

/// Every written row of J_c at one sample, in the frame chosen per closure
/// (the reference chain's end frame: R_refᵀ applied per 3-row block).
fn framed_rows(m: &Mechanism, n: &Numbers, frames: &[RowFrame]) -> Vec<(RowId, Vec<f64>)> {
    let jc = &n.constraint_jacobian;
    let cols = jc.ncols();
    let mut out = Vec::new();
    let mut offset = 0;
    for (ci, c) in m.closures.iter().enumerate() {
        let rows = c.rows(m.space);
        let pose = &n.poses[c.chains[0]];
        for k in 0..c.chains.len() - 1 {
            for (i, &t) in rows.iter().enumerate() {
                let row: Vec<f64> = match (frames[ci], m.space) {
                    (RowFrame::Reference, Space::Spatial) => {
                        let (block, within) = (i / 3 * 3, i % 3);
                        (0..cols)
                            .map(|col| {
                                (0..3)
                                    .map(|j| {
                                        pose[3 + 3 * j + within] * jc[(offset + block + j, col)]
                                    })
                                    .sum()
                            })
                            .collect()
                    }
                    _ => (0..cols).map(|col| jc[(offset + i, col)]).collect(),
                };
                out.push(((ci, k, t), row));
            }
            offset += rows.len();
        }
    }
    out
}

/// The joints of closure `ci`'s loop: in some but not all of its chains.
pub(crate) fn loop_joints(m: &Mechanism, ci: usize) -> Vec<usize> {
    let chains: Vec<Vec<usize>> = m.closures[ci]
        .chains
        .iter()
        .map(|&c| m.chains[c].joints())
        .collect();
    let mut out: Vec<usize> = chains.iter().flatten().copied().collect();
    out.sort_unstable();
    out.dedup();
    out.retain(|j| !chains.iter().all(|c| c.contains(j)));
    out
}

/// A joint's axis in the base frame at one configuration: its direction
/// and, for a revolute, a point on it (from the chain Jacobian's column
/// [ω × (p_E − p_j); ω]: p_j + ω(ω·d) = p_E + ω × v).
pub(crate) fn joint_axis(m: &Mechanism, n: &Numbers, j: usize) -> ([f64; 3], Option<[f64; 3]>) {
    let chain = m
        .chains
        .iter()
        .position(|c| c.joints().contains(&j))
        .unwrap_or(0);
    let col = |row: usize| n.stacked_jacobian[(6 * chain + row, j)];
    let p_end = &n.poses[chain];
    match m.joints[j].kind {
        JointKind::Prismatic => ([col(0), col(1), col(2)], None),
        JointKind::Revolute => {
            let (w, v) = ([col(3), col(4), col(5)], [col(0), col(1), col(2)]);
            let wxv = cross(w, v);
            (
                w,
                Some([p_end[0] + wxv[0], p_end[1] + wxv[1], p_end[2] + wxv[2]]),
            )
        }
    }
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// The distance of point `p` from the line through `q` along unit `w`.
pub(crate) fn off_line(p: [f64; 3], q: [f64; 3], w: [f64; 3]) -> f64 {
    norm(cross(w, [p[0] - q[0], p[1] - q[1], p[2] - q[2]]))
}

/// The shape of closure `ci`'s loop at one (closed) configuration.
fn loop_shape(m: &Mechanism, n: &Numbers, ci: usize) -> LoopShape {
    if m.space != Space::Spatial {
        return LoopShape::General;
    }
    let axes: Vec<(JointKind, [f64; 3], Option<[f64; 3]>)> = loop_joints(m, ci)
        .into_iter()
        .map(|j| {
            let (w, p) = joint_axis(m, n, j);
            (m.joints[j].kind, w, p)
        })
        .collect();
    let revolutes: Vec<([f64; 3], [f64; 3])> = axes
        .iter()
        .filter_map(|&(_, w, p)| p.map(|p| (w, p)))
        .collect();
    let Some(&(w0, _)) = revolutes.first() else {
        return LoopShape::General;
    };
    let parallel = revolutes
        .iter()
        .all(|(w, _)| norm(cross(*w, w0)) < GEOMETRY_TOLERANCE);
    let perpendicular = axes.iter().all(|&(kind, u, _)| {
        kind == JointKind::Revolute
            || (u[0] * w0[0] + u[1] * w0[1] + u[2] * w0[2]).abs() < GEOMETRY_TOLERANCE
    });
    if parallel && perpendicular {
        return LoopShape::Planar { normal: w0 };
    }
    if revolutes.len() < axes.len() || parallel {
        return LoopShape::General;
    }
    // The point nearest every axis: Σ (I − w wᵀ) C = Σ (I − w wᵀ) p.
    let mut a = Dense::zeros(3, 3);
    let mut b = vec![0.0; 3];
    for (w, p) in &revolutes {
        for i in 0..3 {
            for j in 0..3 {
                let proj = f64::from(u8::from(i == j)) - w[i] * w[j];
                a[(i, j)] += proj;
                b[i] += proj * p[j];
            }
        }
    }
    let Ok(c) = a.lu_solve(&Dense::column(b)) else {
        return LoopShape::General;
    };
    let centre = [c.as_slice()[0], c.as_slice()[1], c.as_slice()[2]];
    let scale = revolutes.iter().map(|(_, p)| norm(*p)).fold(1.0, f64::max);
    if revolutes
        .iter()
        .all(|(w, p)| off_line(centre, *p, *w) < GEOMETRY_TOLERANCE * scale)
    {
        LoopShape::Spherical { centre }
    } else {
        LoopShape::General
    }
}

fn vector(v: [f64; 3]) -> String {
    let clean = |x: f64| if x.abs() < 1e-12 { 0.0 } else { x };
    format!(
        "[{:.6}, {:.6}, {:.6}]",
        clean(v[0]),
        clean(v[1]),
        clean(v[2])
    )
}

/// Why the dropped rows of a closure are dependent, in words.
fn reason(shape: &LoopShape, constrain: Constrain, rank: usize, samples: usize) -> String {
    match (shape, constrain) {
        (LoopShape::Planar { normal }, Constrain::Pose) => format!(
            "planar loop (every revolute axis along {}, every prismatic axis perpendicular to it): the translation along that axis and the rotations about the two perpendicular ones vanish",
            vector(*normal)
        ),
        (LoopShape::Planar { normal }, Constrain::Position) => format!(
            "planar loop (every revolute axis along {}, every prismatic axis perpendicular to it): the translation along that axis vanishes",
            vector(*normal)
        ),
        (LoopShape::Spherical { centre }, Constrain::Pose) => format!(
            "spherical loop (every axis through {}): the position rows follow from the rotation rows",
            vector(*centre)
        ),
        (LoopShape::Spherical { centre }, Constrain::Position) => format!(
            "spherical loop (every axis through {}): both points stay on one sphere about it, so the radial row vanishes; the rows are written in the reference chain's end frame, where the radial direction is constant",
            vector(*centre)
        ),
        (LoopShape::General, _) => format!(
            "dependent on the constraint manifold (generic rank {rank} of J_c over {samples} closed configurations near home)"
        ),
    }
}

/// One closure's rows as `check` reports them.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosureRows {
    /// The closure's chains joined by `-` (the prefix of its row labels).
    pub chains: String,
    /// The kept rows, labelled as the IR's constraint rows.
    pub kept: Vec<String>,
    /// The dropped rows, labelled alike.
    pub dropped: Vec<String>,
    /// Why the dropped rows are dependent (`None`: every row kept).
    pub reason: Option<String>,
}

/// Per closure of `m`, its kept and dropped rows and the reason.
pub fn closure_rows(m: &Mechanism) -> Vec<ClosureRows> {
    m.closures
        .iter()
        .enumerate()
        .map(|(ci, c)| {
            let (mut kept, mut dropped) = (Vec::new(), Vec::new());
            for k in 0..c.chains.len() - 1 {
                let keep = c.kept_rows(k, m.space);
                for t in c.rows(m.space) {
                    let label = m.constraint_row_label(ci, k, t);
                    if keep.contains(&t) {
                        kept.push(label);
                    } else {
                        dropped.push(label);
                    }
                }
            }
            let names: Vec<&str> = c
                .chains
                .iter()
                .map(|&i| m.chains[i].name.as_str())
                .collect();
            ClosureRows {
                chains: names.join("-"),
                kept,
                dropped,
                reason: c.selection.as_ref().map(|s| s.reason.clone()),
            }
        })
        .collect()
}
