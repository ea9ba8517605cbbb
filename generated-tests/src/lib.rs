//! Support for the tests of the generated code: the interpreter of each
//! mechanism (the reference), seeded configurations over its workspace, and
//! poses as flat vectors.

use mechgen::analysis::{self, Evaluator};
use mechgen::model::{JointKind, Mechanism};
use mechgen_runtime::{Pose2, Pose3};
use mechgen_test_support::{yaml_path, Rng};
use std::collections::BTreeMap;
use std::sync::Mutex;

mod jbar_law;
pub use jbar_law::JbarLaw;

/// `mechanisms::for_each_mechanism!(generated_tests::covered)` at the root
/// of a test file whose per-mechanism macro writes `mod NAME { … }`: a
/// compile error ("unresolved import `self::NAME`") names the mechanism of
/// `mechanisms/` that has no line in that file.
#[macro_export]
macro_rules! covered {
    ($m:ident) => {
        #[allow(unused_imports)]
        use self::$m as _;
    };
}

/// The 3-RPR, the 6-UPS and the platform family at L = 3, 4, 5, 8 generated
/// with both J̄ strategies (build.rs): `platforms::per_leg::NAME` (the
/// default, the per-leg Schur complement) and `platforms::structured::NAME`
/// (`Settings::per_leg_schur(false)`), for tests/platform_schur.rs and the
/// bench's same-run comparison.
#[allow(clippy::all, dead_code, unused_imports)]
pub mod platforms {
    include!(concat!(env!("OUT_DIR"), "/platforms.rs"));
}

/// The prepared model (dependent closure rows dropped and idle motions
/// locked, as the generated code has them: docs/method.md) and its
/// interpreter, prepared once per test binary.
pub fn interpreter(name: &str) -> (Mechanism, Evaluator) {
    static PREPARED: Mutex<BTreeMap<String, (Mechanism, Evaluator)>> = Mutex::new(BTreeMap::new());
    let mut prepared = PREPARED.lock().unwrap_or_else(|e| e.into_inner());
    prepared
        .entry(name.to_string())
        .or_insert_with(|| {
            let path = yaml_path(name);
            let m = mechgen::load_mechanism(&path).unwrap_or_else(|d| panic!("{d}"));
            let p = mechgen::prepare(&m).unwrap_or_else(|d| panic!("{d}"));
            (p.mechanism, p.evaluator)
        })
        .clone()
}

/// [`configurations`] of the mechanism `name` of `mechanisms/`, as arrays of
/// its `N` joints (what the generated functions take).
pub fn configuration_arrays<const N: usize>(name: &str, count: usize, seed: u64) -> Vec<[f64; N]> {
    let (m, ev) = interpreter(name);
    configurations(&m, &ev, count, seed)
        .iter()
        .map(|q| core::array::from_fn(|i| q[i]))
        .collect()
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
            target[a] = rng.range(lo, hi);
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
        let joints = analysis::Passive::of(m, ev);
        let active: Vec<f64> = ev.active.iter().map(|&a| target[a]).collect();
        return analysis::continue_to(ev, &joints, home, &active)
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
