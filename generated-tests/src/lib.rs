//! Support for the tests of the generated code: the interpreter of each
//! mechanism (the reference), seeded configurations over its workspace, and
//! poses as flat vectors.

use mechgen::analysis::{self, Evaluator};
use mechgen::model::{JointKind, Mechanism};
use mechgen_runtime::{Pose2, Pose3};
use std::path::PathBuf;

/// The YAML file of a mechanism of `mechanisms/`.
pub fn yaml_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../mechanisms")
        .join(format!("{name}.yaml"))
}

/// The names of every mechanism file of `mechanisms/`, sorted.
pub fn mechanism_names() -> Vec<String> {
    let dir = yaml_path("x").parent().expect("folder").to_path_buf();
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("mechanisms/")
        .filter_map(|e| {
            let p = e.ok()?.path();
            let ext = p.extension()?;
            if ext != "yaml" && ext != "yml" {
                return None;
            }
            Some(p.file_stem()?.to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    names
}

/// Fails, naming the file, when a mechanism of `mechanisms/` is missing from
/// `covered` (a test file's list of its per-mechanism tests).
pub fn assert_covers_every_mechanism(covered: &[&str], what: &str) {
    for name in mechanism_names() {
        assert!(
            covered.contains(&name.as_str()),
            "{name}.yaml has no {what} line here"
        );
    }
}

/// The checked model and its interpreter.
pub fn interpreter(name: &str) -> (Mechanism, Evaluator) {
    let path = yaml_path(name);
    let m = mechgen::frontend::load_mechanism(&path).unwrap_or_else(|d| panic!("{d}"));
    let ev = Evaluator::new(&m).expect("lowers");
    (m, ev)
}

/// xorshift64*: seeded, reproducible.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.max(1))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Assembled configurations spread over the workspace around home: the
/// active joints drawn within their limits (or ±0.3 rad / ±0.08 m of home),
/// then the loops closed by the interpreter, continuing from home in steps so
/// that the assembly mode of home is kept.
pub fn configurations(m: &Mechanism, ev: &Evaluator, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    let home = analysis::assemble(ev, &m.home(), &analysis::closure_of_rows(m))
        .expect("home assembles")
        .q;
    let mut out = Vec::with_capacity(count);
    let mut attempts = 0;
    while out.len() < count && attempts < count * 20 {
        attempts += 1;
        let mut target = home.clone();
        for &a in &ev.active {
            let j = &m.joints[a];
            let span = match j.kind {
                JointKind::Revolute => 0.3,
                JointKind::Prismatic => 0.08,
            };
            let (lo, hi) = match j.limits {
                Some((lo, hi)) => {
                    let margin = 0.05 * (hi - lo);
                    (
                        (lo + margin).max(home[a] - 3.0 * span),
                        (hi - margin).min(home[a] + 3.0 * span),
                    )
                }
                None => (home[a] - span, home[a] + span),
            };
            target[a] = rng.uniform(lo, hi);
        }
        if let Some(q) = continue_to(m, ev, &home, &target) {
            out.push(q);
        }
    }
    assert_eq!(out.len(), count, "could not sample {count} configurations");
    out
}

/// Move the active joints from `home` to those of `target`, closing the loops
/// on the way: by the CLI's continuation on home's assembly mode when
/// n_p = r, else in eight steps closed by the smallest change of all joints.
fn continue_to(m: &Mechanism, ev: &Evaluator, home: &[f64], target: &[f64]) -> Option<Vec<f64>> {
    if ev.passive.len() == ev.kinematics.residual.len() {
        let joints = analysis::continuation::Passive::of(m, ev);
        let active: Vec<f64> = ev.active.iter().map(|&a| target[a]).collect();
        return analysis::continuation::continue_to(ev, &joints, home, &active)
            .ok()
            .map(|r| r.q);
    }
    const STEPS: usize = 8;
    let mut q = home.to_vec();
    for s in 1..=STEPS {
        let t = s as f64 / STEPS as f64;
        for &a in &ev.active {
            q[a] = home[a] + t * (target[a] - home[a]);
        }
        q = analysis::close_all_joints(ev, &q).ok()?;
    }
    Some(q)
}

/// A pose as a flat list: planar `[x, y, phi]`, spatial `[p; rows of R]`.
pub trait FlatPose {
    fn flat(&self) -> Vec<f64>;
}

impl<T: mechgen_runtime::Real> FlatPose for Pose2<T> {
    fn flat(&self) -> Vec<f64> {
        vec![self.x.to_f64(), self.y.to_f64(), self.phi.to_f64()]
    }
}

impl<T: mechgen_runtime::Real> FlatPose for Pose3<T> {
    fn flat(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.position.iter().map(|x| x.to_f64()).collect();
        v.extend(self.rotation.iter().flatten().map(|x| x.to_f64()));
        v
    }
}

/// The twist that takes flat pose `a` to flat pose `b` over `dt`, to first
/// order: planar `[dx, dy, dphi]/dt`, spatial `[dp; vee(dR Rᵀ)]/dt` with the
/// rotation taken at the midpoint `mid`.
pub fn twist_between(a: &[f64], b: &[f64], mid: &[f64], dt: f64) -> Vec<f64> {
    if a.len() == 3 {
        return (0..3).map(|k| (b[k] - a[k]) / dt).collect();
    }
    let mut v: Vec<f64> = (0..3).map(|k| (b[k] - a[k]) / dt).collect();
    let r = |p: &[f64], i: usize, j: usize| p[3 + 3 * i + j];
    // W = (R_b − R_a) R_midᵀ / dt, ω = vee(W) (skew part).
    let mut w = [[0.0; 3]; 3];
    for (i, row) in w.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e = (0..3)
                .map(|k| (r(b, i, k) - r(a, i, k)) * r(mid, j, k))
                .sum::<f64>()
                / dt;
        }
    }
    v.push(0.5 * (w[2][1] - w[1][2]));
    v.push(0.5 * (w[0][2] - w[2][0]));
    v.push(0.5 * (w[1][0] - w[0][1]));
    v
}

/// Largest absolute difference of two equally long lists.
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "lengths differ");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// A row-major matrix as a flat list.
pub fn flat_matrix<T: mechgen_runtime::Real, const R: usize, const C: usize>(
    m: &[[T; C]; R],
) -> Vec<f64> {
    m.iter().flatten().map(|x| x.to_f64()).collect()
}
