//! The leg structure of an L-leg platform, for the per-leg Schur complement
//! of J̄ (`codegen/platform_schur.rs`).
//!
//! A platform here is one pose closure of L ≥ 3 chains (the legs) whose
//! reference chain is the task chain, every joint in exactly one leg, and
//! every leg with `TWIST − 1` passive joints, so that n_p = r. Then the
//! closure "every leg's end frame = the reference leg's end frame" reads, with
//! the platform twist t, J_k,p θ̇_k,p + J_k,a θ̇_k,a = t for every leg k
//! (eq. 22–24: the rows of J_c for leg k are J_1 − J_k), and each leg's
//! passive block J_k,p (TWIST × TWIST − 1) has a one-dimensional left null
//! space: its reciprocal screw w_k, with w_kᵀ t = w_kᵀ J_k,a θ̇_k,a.

use crate::ir::Kinematics;
use crate::model::{Constrain, Mechanism};

/// One leg: where its blocks are in the partitions.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Leg {
    /// Its rows of J_c (J_1 − J_k), or `None` for the reference (task) leg,
    /// whose Jacobian is J_m.
    pub rows: Option<Vec<usize>>,
    /// Its passive joints, as columns of J_cp and J_mp.
    pub passive: Vec<usize>,
    /// Its active joints, as columns of J_ca and J_ma.
    pub active: Vec<usize>,
}

/// The legs of a platform, the reference (task) leg first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Legs {
    /// The legs, the reference (task) leg first.
    pub legs: Vec<Leg>,
}

/// The legs of `m` when it is an L-leg platform whose J̄ the per-leg Schur
/// complement can compute (one pose closure, every joint in one leg).
pub fn recognise(m: &Mechanism, k: &Kinematics) -> Option<Legs> {
    let tw = m.space.twist_dim();
    let [closure] = m.closures.as_slice() else {
        return None;
    };
    if m.has_coupled() {
        return None;
    }
    if closure.constrain != Constrain::Pose
        || closure.chains.len() < 3
        || closure.chains.len() != m.chains.len()
        || closure.chains[0] != m.end_effector
        || k.constraint_jacobian.len() != tw * (closure.chains.len() - 1)
    {
        return None;
    }
    let (active, passive) = (m.active(), m.passive());
    let mut owner = vec![None; m.joints.len()];
    let mut legs = Vec::new();
    for (i, &chain) in closure.chains.iter().enumerate() {
        let joints = &k.chains[chain].joints;
        for &j in joints {
            if owner[j].replace(chain).is_some_and(|o| o != chain) {
                return None;
            }
        }
        let columns = |set: &[usize]| -> Vec<usize> {
            set.iter()
                .enumerate()
                .filter(|(_, j)| joints.contains(j))
                .map(|(c, _)| c)
                .collect()
        };
        let leg = Leg {
            rows: (i > 0).then(|| ((i - 1) * tw..i * tw).collect()),
            passive: columns(&passive),
            active: columns(&active),
        };
        if leg.passive.len() + 1 != tw {
            return None;
        }
        legs.push(leg);
    }
    owner.iter().all(Option::is_some).then_some(Legs { legs })
}
