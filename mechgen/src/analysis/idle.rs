//! Idle motions (docs/method.md "Idle motions"): after the dependent rows
//! are dropped, a direction k of the passive joints with J_cp k = 0 and
//! J_m,task k = 0 at every sample moves nothing the user asked for. Two
//! patterns are recognised:
//! - a rod's spin: a run of passive revolutes with intersecting axes (a
//!   `spherical` joint, or three revolutes with only rotations between
//!   them), then only constant elements with a translation to the end of a
//!   chain of a `position` closure (the second spherical pair): the rod
//!   between the two spins about its axis;
//! - a coaxial pair: two passive revolutes on one axis line (one at each
//!   side of a cut with a pose closure, say): they turn together.
//!
//! A candidate counts only if the kernel of [J_c; J_m,task] restricted to
//! its joints is not empty at every sample. Each idle motion is removed by
//! locking one joint of its support at its assembled home value (its chain
//! element becomes a constant rotation or translation, the joint leaves θ):
//! among the joints that move along the idle direction, the one whose
//! removal keeps min over the samples of σ_min(J_cp) largest (for a ball:
//! the revolute most aligned with the rod, so the ball becomes a universal
//! joint; for a coaxial pair: either, equal scores going to the joint
//! declared last). Anything else in the kernel of J_cp
//! stays a real under-actuation, reported by [`free_motion`].

use super::dense::Dense;
use super::evaluate::{Evaluator, Numbers};
use super::rows::{closed_samples, floor_of, joint_axis, norm, off_line, rank_above};
use crate::model::{BinOp, Expr, Parameter, Space};
use crate::model::{Constrain, Element, JointKind, LockedJoint, Mechanism, Rotation};

/// Scores of two candidate locks this close (relatively) are equal.
const TIE: f64 = 1e-6;

/// An idle motion found: its joints and what it is, in words.
struct Idle {
    support: Vec<usize>,
    what: String,
}

/// Remove the idle motions of `m` (rows already selected; `ev` its
/// evaluator, `home` its assembled home, `samples` closed configurations
/// near it): the reduced mechanism and its home, or `None` where there is
/// none. After each lock the samples are drawn again, of the locked model.
pub(crate) fn remove(
    ev: &Evaluator,
    m: &Mechanism,
    home: &[f64],
    samples: &[Vec<f64>],
) -> Option<(Mechanism, Vec<f64>)> {
    let mut current: Option<(Mechanism, Evaluator, Vec<f64>)> = None;
    loop {
        let (mm, ee, q, drawn) = match &current {
            Some((mm, ee, q)) => (mm, ee, q.as_slice(), closed_samples(ee, q)),
            None => (m, ev, home, samples.to_vec()),
        };
        let samples: Vec<Numbers> = drawn.iter().map(|s| ee.at(s)).collect();
        if jcp_full_rank(ee, &samples) {
            break;
        }
        let Some((idle, lock)) = candidates(mm)
            .into_iter()
            .filter(|c| is_idle(mm, &samples, &c.support))
            .find_map(|c| best_lock(mm, &samples, &c.support).map(|j| (c, j)))
        else {
            break;
        };
        // A home value within 1e-12 of 0 is held at 0, so that rounding
        // noise of the assembly does not decide the code's sparsity.
        let value = if q[lock].abs() < 1e-12 { 0.0 } else { q[lock] };
        let next = locked(mm, lock, value, &idle.what);
        let next_home: Vec<f64> = q
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != lock)
            .map(|(_, &v)| v)
            .collect();
        let Ok(next_ev) = Evaluator::new(&next) else {
            break;
        };
        current = Some((next, next_ev, next_home));
    }
    current.map(|(mm, _, q)| (mm, q))
}

/// rank J_cp = n_p at some sample.
fn jcp_full_rank(ev: &Evaluator, samples: &[Numbers]) -> bool {
    samples.iter().any(|n| {
        let jcp = n.constraint_jacobian.columns(&ev.passive);
        rank_above(&jcp, floor_of(&n.constraint_jacobian)) == ev.passive.len()
    })
}

/// The candidate supports of idle motions, by pattern.
fn candidates(m: &Mechanism) -> Vec<Idle> {
    let mut out = Vec::new();
    if m.space != Space::Spatial {
        return out;
    }
    for closure in m
        .closures
        .iter()
        .filter(|c| c.constrain == Constrain::Position)
    {
        for &c in &closure.chains {
            if let Some(run) = spherical_run_before_rod(m, c) {
                let names: Vec<&str> = run.iter().map(|&j| m.joints[j].name.as_str()).collect();
                out.push(Idle {
                    what: format!(
                        "the rod of chain `{}` between the spherical pair ({}) and the position closure spins about its own axis",
                        m.chains[c].name,
                        names.join(", ")
                    ),
                    support: run,
                });
            }
        }
    }
    let revolutes: Vec<usize> = (0..m.joints.len())
        .filter(|&j| !m.joints[j].actuated && m.joints[j].kind == JointKind::Revolute)
        .collect();
    for (a, &i) in revolutes.iter().enumerate() {
        for &j in &revolutes[a + 1..] {
            out.push(Idle {
                what: format!(
                    "`{}` and `{}` are coaxial: they turn together",
                    m.joints[i].name, m.joints[j].name
                ),
                support: vec![i, j],
            });
        }
    }
    out
}

/// The trailing run of passive revolutes of chain `c` with only rotations
/// between them (a spherical pair), followed by constant elements with at
/// least one translation (the rod) to the chain's end.
fn spherical_run_before_rod(m: &Mechanism, c: usize) -> Option<Vec<usize>> {
    let elements = &m.chains[c].elements;
    let last_joint = elements
        .iter()
        .rposition(|e| matches!(e, Element::Joint(_)))?;
    let rod = elements[last_joint + 1..]
        .iter()
        .any(|e| matches!(e, Element::Translate(t) if t.iter().any(|x| x.eval(&[]) != 0.0)));
    if !rod {
        return None;
    }
    let mut run = Vec::new();
    for e in elements[..=last_joint].iter().rev() {
        match e {
            Element::Joint(j)
                if !m.joints[*j].actuated && m.joints[*j].kind == JointKind::Revolute =>
            {
                run.push(*j)
            }
            Element::Rotate(_) => {}
            _ => break,
        }
    }
    run.reverse();
    (run.len() >= 2).then_some(run)
}

/// Rows of [J_c; J_m,task] at one sample, columns `support`.
fn restricted(m: &Mechanism, n: &Numbers, support: &[usize]) -> Dense {
    let jc = n.constraint_jacobian.columns(support);
    let jm = n.manipulator_jacobian.rows(&m.task).columns(support);
    Dense::from_fn(jc.nrows() + jm.nrows(), support.len(), |i, j| {
        if i < jc.nrows() {
            jc[(i, j)]
        } else {
            jm[(i - jc.nrows(), j)]
        }
    })
}

/// The support moves nothing at every sample along some direction, and
/// for a coaxial pair the axes coincide.
fn is_idle(m: &Mechanism, samples: &[Numbers], support: &[usize]) -> bool {
    samples.iter().all(|n| {
        if let [i, j] = support {
            let ((wi, pi), (wj, pj)) = (joint_axis(m, n, *i), joint_axis(m, n, *j));
            let (Some(pi), Some(pj)) = (pi, pj) else {
                return false;
            };
            let scale = norm(pi).max(norm(pj)).max(1.0);
            if norm(super::rows::cross(wi, wj)) > 1e-9 || off_line(pj, pi, wi) > 1e-9 * scale {
                return false;
            }
        }
        let floor = floor_of(&n.constraint_jacobian);
        rank_above(&restricted(m, n, support), floor) < support.len()
    })
}

/// The joint of `support` to lock: one that moves along the idle direction
/// at every sample, keeping the smallest singular value of the support's
/// other columns (of [J_c; J_m,task]) over the samples largest.
fn best_lock(m: &Mechanism, samples: &[Numbers], support: &[usize]) -> Option<usize> {
    let moves = |j: usize| {
        samples.iter().all(|n| {
            let floor = floor_of(&n.constraint_jacobian);
            let rest: Vec<usize> = support.iter().copied().filter(|&s| s != j).collect();
            // Without j the support's restricted matrix has full column rank:
            // j is needed for the idle direction.
            rank_above(&restricted(m, n, &rest), floor) == rest.len()
        })
    };
    // The support's own columns without j, [J_c; J_m,task] (what the idle
    // motion's joints still move): a loop elsewhere whose σ_min(J_cp) is
    // smaller must not make every choice a tie (Cassie's achilles ball:
    // locking the revolute nearest the rod's axis leaves a well-conditioned
    // universal joint; the plantar loop's margin is the same either way).
    let score = |j: usize| {
        let rest: Vec<usize> = support.iter().copied().filter(|&s| s != j).collect();
        samples
            .iter()
            .map(|n| {
                let sv = restricted(m, n, &rest).singular_values();
                sv.last().copied().unwrap_or(0.0)
            })
            .fold(f64::INFINITY, f64::min)
    };
    support
        .iter()
        .copied()
        // a coupled joint's master stays in θ: its value is the coupling's
        .filter(|&j| !m.coupled.iter().any(|c| c.master == j))
        .filter(|&j| moves(j))
        .map(|j| (j, score(j)))
        // Equal scores (a coaxial pair is symmetric) within TIE go to the
        // joint declared last: the choice must not follow rounding.
        .fold(None, |best: Option<(usize, f64)>, (j, s)| match best {
            Some((_, b)) if s < b * (1.0 - TIE) => best,
            _ => Some((j, s)),
        })
        .map(|(j, _)| j)
}

/// `m` with joint `j` held at `value`: its element a constant rotation or
/// translation along its axis, the joint out of θ and named in `locked`.
/// The value is a compile-time parameter `HOME_<joint>` ([`locked_parameter`]),
/// so that the generated code names it and a change of home changes only
/// constants.
pub(crate) fn locked(m: &Mechanism, j: usize, value: f64, why: &str) -> Mechanism {
    let mut out = m.clone();
    let joint = out.joints.remove(j);
    let axis = joint.axis;
    out.parameters.push(Parameter {
        name: locked_parameter(&joint.name),
        value,
        runtime: false,
        span: joint.span,
        definition: Expr::Num(value),
    });
    let held = Expr::Named(out.parameters.len() - 1, value);
    let constant = match (joint.kind, m.space) {
        (JointKind::Revolute, Space::Planar) => Element::Rotate(Rotation::Planar(held)),
        (JointKind::Revolute, Space::Spatial) => Element::Rotate(Rotation::AxisAngle {
            axis: axis.map(Expr::Num),
            angle: held,
        }),
        (JointKind::Prismatic, _) => Element::Translate(
            axis.map(|a| Expr::Bin(BinOp::Mul, Box::new(Expr::Num(a)), Box::new(held.clone()))),
        ),
    };
    for chain in &mut out.chains {
        for e in &mut chain.elements {
            if let Element::Joint(i) = e {
                if *i == j {
                    *e = constant.clone();
                } else if *i > j {
                    *i -= 1;
                }
            }
        }
    }
    for c in &mut out.coupled {
        if c.master > j {
            c.master -= 1;
        }
    }
    out.locked.push(LockedJoint {
        name: joint.name,
        value,
        reason: why.to_string(),
        span: joint.span,
    });
    out
}

/// The name of the compile-time parameter holding locked joint `joint`.
pub(crate) fn locked_parameter(joint: &str) -> String {
    format!("HOME_{joint}")
}

/// The joints that move in the kernel of J_cp at `q` (a real
/// under-actuation: what the active joints leave free), by name.
pub(crate) fn free_motion(ev: &Evaluator, m: &Mechanism, q: &[f64]) -> Vec<String> {
    let jcp = ev.constraint_jacobian(q).columns(&ev.passive);
    let mut moving = vec![false; ev.passive.len()];
    for k in 0..ev.passive.len() {
        // e_k minus its row-space part: the kernel's component along e_k.
        let mut e = vec![0.0; ev.passive.len()];
        e[k] = 1.0;
        let back = jcp.min_norm_solve(&jcp.mul_vec(&e), 1e-10);
        let null: Vec<f64> = e.iter().zip(&back).map(|(a, b)| a - b).collect();
        for (i, v) in null.iter().enumerate() {
            if v.abs() > 1e-6 {
                moving[i] = true;
            }
        }
    }
    ev.passive
        .iter()
        .zip(moving)
        .filter(|&(_, mv)| mv)
        .map(|(&p, _)| m.joints[p].name.clone())
        .collect()
}
