//! Structural analysis: the joint partition, r, n_e = n − r, n_t, the class of
//! Definition 1 and the general case, and a Gruebler–Kutzbach count.

use super::{Constrain, Element, Mechanism, Space};

/// How the actuators compare with the effective degrees of freedom.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Actuation {
    /// n_a = n_e, n_p = r: Assumption 3, eq. (7)–(8) apply.
    Exact,
    /// n_a > n_e, n_p < r: the general case of paper-mechanisms.md
    /// (J_cp⁺ and the consistency condition C θ̇_a = 0).
    OverActuated,
    /// n_a < n_e, n_p > r: the active joints do not determine the passive ones.
    UnderActuated,
}

impl Actuation {
    pub(crate) fn as_str(self) -> &'static str {
        match self {
            Actuation::Exact => "exact",
            Actuation::OverActuated => "over-actuated",
            Actuation::UnderActuated => "under-actuated",
        }
    }
}

/// The counts of Sec. 2 and Definition 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mobility {
    /// Joints n.
    pub n: usize,
    /// Active joints n_a.
    pub n_active: usize,
    /// Passive joints n_p.
    pub n_passive: usize,
    /// Constraint equations r.
    pub r: usize,
    /// Effective degrees of freedom n_e = n − r (may be negative for an
    /// over-constrained description).
    pub n_e: isize,
    /// Task components n_t.
    pub n_t: usize,
    /// Exact, over- or under-actuated (Assumption 3).
    pub actuation: Actuation,
    /// Definition 1: redundant when n_e > n_t.
    pub redundant: bool,
    /// Degrees of redundancy left to the null-space term of eq. (59)–(60):
    /// n_a − n_t − (r − n_p) (0 for a square G).
    pub redundancy: isize,
    /// Gruebler–Kutzbach mobility λ(L − 1 − j) + Σ f over the bodies of the
    /// opened chains, with pose closures merging end bodies and position
    /// closures counted as joints with λ − e freedoms.
    pub gruebler: isize,
    /// Moving links L − 1 of the Gruebler count.
    pub links: usize,
}

impl Mobility {
    pub(crate) fn of(m: &Mechanism) -> Mobility {
        let n = m.joints.len();
        let n_active = m.active().len();
        let n_passive = n - n_active;
        let r = m.constraint_count();
        let n_e = n as isize - r as isize;
        let actuation = match n_active as isize - n_e {
            0 => Actuation::Exact,
            d if d > 0 => Actuation::OverActuated,
            _ => Actuation::UnderActuated,
        };
        let n_t = m.task.len();
        let (gruebler, links) = gruebler(m);
        Mobility {
            n,
            n_active,
            n_passive,
            r,
            n_e,
            n_t,
            actuation,
            redundant: n_e > n_t as isize,
            redundancy: n_active as isize - n_t as isize - (r as isize - n_passive as isize),
            gruebler,
            links,
        }
    }

    /// Assumption 3 (n_a = n_e).
    pub fn assumption3(&self) -> bool {
        self.actuation == Actuation::Exact
    }

    /// "non-redundant" or "redundant" (Definition 1), with the actuation.
    pub fn class(&self) -> String {
        let def1 = if self.redundant {
            "redundant"
        } else {
            "non-redundant"
        };
        format!("{def1}, {}", self.actuation.as_str())
    }
}

/// Bodies: the ground (0), the body after each joint of θ (j + 1) and after
/// each coupled joint (n + 1 + c); a chain ends on the body after its last
/// joint. Pose closures merge end bodies. A coupled joint is a joint with one
/// freedom and its coupling one constraint: no extra freedom.
fn gruebler(m: &Mechanism) -> (isize, usize) {
    let lambda: isize = match m.space {
        Space::Planar => 3,
        Space::Spatial => 6,
    };
    let n = m.joints.len();
    let bodies_after = n + m.coupled.len();
    let mut parent: Vec<usize> = (0..=bodies_after).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    let end_body = |c: usize| {
        let last = m.chains[c].elements.iter().rev().find_map(|e| match e {
            Element::Joint(j) => Some(j + 1),
            Element::Coupled(k) => Some(n + 1 + k),
            Element::Translate(_) | Element::Rotate(_) => None,
        });
        last.unwrap_or(0)
    };
    let mut joints = bodies_after as isize;
    let mut freedoms = n as isize;
    for closure in &m.closures {
        let first = end_body(closure.chains[0]);
        for &k in &closure.chains[1..] {
            match closure.constrain {
                Constrain::Pose => {
                    let (a, b) = (find(&mut parent, first), find(&mut parent, end_body(k)));
                    parent[a.max(b)] = a.min(b);
                }
                Constrain::Position => {
                    joints += 1;
                    freedoms += lambda - if m.space == Space::Planar { 2 } else { 3 };
                }
            }
        }
    }
    let bodies = (0..=bodies_after)
        .filter(|&b| find(&mut parent, b) == b)
        .count();
    let moving = bodies - 1;
    (lambda * (moving as isize - joints) + freedoms, moving)
}
