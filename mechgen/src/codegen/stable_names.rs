//! Names of the temporaries of a generated body, from what they compute, so
//! that they are stable under edits elsewhere: `t_theta3_1a2b` is an
//! expression whose last joint (in θ order) is `theta3`, and `1a2b` a hash of
//! the expression itself — its operations, the names of its joints and
//! parameters, and whether each constant is 0, ±1 or another value. Adding an
//! element to one chain renames only the expressions that contain it;
//! changing a value renames nothing (values only break ties between
//! expressions that differ in nothing else, with a second hash).

use super::emit::Names;
use crate::ir::{Graph, Id, Op};

/// FNV-1a, 64 bits: deterministic across runs and platforms.
struct Fnv(u64);

impl Fnv {
    fn new(tag: u8) -> Fnv {
        let mut h = Fnv(0xcbf2_9ce4_8422_2325);
        h.bytes(&[tag]);
        h
    }

    fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    fn word(mut self, w: u64) -> Fnv {
        self.bytes(&w.to_le_bytes());
        self
    }
}

/// The two hashes of every node of `order`: blind to constant values, and
/// exact; and the index of the last joint each node reads.
struct Hashes {
    blind: Vec<u64>,
    exact: Vec<u64>,
    last_joint: Vec<Option<u32>>,
}

fn hashes(graph: &Graph, order: &[Id], names: &Names) -> Hashes {
    let mut h = Hashes {
        blind: vec![0; graph.len()],
        exact: vec![0; graph.len()],
        last_joint: vec![None; graph.len()],
    };
    for &id in order {
        let op = graph.op(id);
        let i = id.index();
        let (blind, exact) = match op {
            Op::Const(bits) => {
                let class = match f64::from_bits(bits) {
                    0.0 => 0,
                    1.0 => 1,
                    -1.0 => 2,
                    _ => 3,
                };
                let blind = Fnv::new(0).word(class);
                (blind.0, Fnv(blind.0).word(bits).0)
            }
            Op::Joint(j) => {
                let mut f = Fnv::new(1);
                f.bytes(names.joints[j as usize].as_bytes());
                h.last_joint[i] = Some(j);
                (f.0, f.0)
            }
            Op::Param(p) => {
                let mut f = Fnv::new(2);
                f.bytes(names.params[p as usize].as_bytes());
                (f.0, f.0)
            }
            // by its name, which a change of its value leaves alone
            Op::Named(k) => {
                let mut f = Fnv::new(12);
                f.bytes(names.constants.name(graph, k).as_bytes());
                (f.0, f.0)
            }
            _ => {
                let tag = tag(op);
                let (mut blind, mut exact) = (Fnv::new(tag), Fnv::new(tag));
                for o in op.operands() {
                    blind = blind.word(h.blind[o.index()]);
                    exact = exact.word(h.exact[o.index()]);
                    h.last_joint[i] = h.last_joint[i].max(h.last_joint[o.index()]);
                }
                (blind.0, exact.0)
            }
        };
        h.blind[i] = blind;
        h.exact[i] = exact;
    }
    h
}

/// A distinct tag per operation.
fn tag(op: Op) -> u8 {
    match op {
        Op::Const(_) => 0,
        Op::Joint(_) => 1,
        Op::Param(_) => 2,
        Op::Add(..) => 3,
        Op::Sub(..) => 4,
        Op::Mul(..) => 5,
        Op::Div(..) => 6,
        Op::Neg(_) => 7,
        Op::Sin(_) => 8,
        Op::Cos(_) => 9,
        Op::Sqrt(_) => 10,
        Op::Atan2(..) => 11,
        Op::Named(_) => 12,
    }
}

/// The stem of the name of each node in `named` (`theta3_1a2b`, the local
/// being `t_theta3_1a2b`, its sine `s_theta3_1a2b`); `None` for the others.
pub(crate) fn stems(
    graph: &Graph,
    order: &[Id],
    named: &[bool],
    names: &Names,
) -> Vec<Option<String>> {
    let h = hashes(graph, order, names);
    let first = |id: Id| {
        let i = id.index();
        let what = match h.last_joint[i] {
            Some(j) => names.joints[j as usize].as_str(),
            None => "k",
        };
        format!("{what}_{:04x}", h.blind[i] & 0xffff)
    };
    let mut count = std::collections::BTreeMap::<String, usize>::new();
    for &id in order.iter().filter(|id| named[id.index()]) {
        *count.entry(first(id)).or_default() += 1;
    }
    // Ties (same expression but for its values) take the exact hash, and
    // the order of first use after that.
    let mut stems = vec![None; graph.len()];
    let mut taken = std::collections::BTreeSet::new();
    for &id in order.iter().filter(|id| named[id.index()]) {
        let mut stem = first(id);
        if count[&stem] > 1 {
            stem = format!("{stem}_{:03x}", h.exact[id.index()] & 0xfff);
        }
        let mut candidate = stem.clone();
        let mut k = 1;
        while !taken.insert(candidate.clone()) {
            k += 1;
            candidate = format!("{stem}_{k}");
        }
        stems[id.index()] = Some(candidate);
    }
    stems
}
