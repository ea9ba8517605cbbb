//! One definition of "singular": `mechgen check` (the interpreter's
//! `analysis::configuration`, whose J̄ exists or not) and the generated
//! `reduced_jacobian` give the same verdict at a configuration exactly at an
//! actuator singularity (det J_cp changes sign between two adjacent doubles;
//! σ_min(J_cp) is then below the rank tolerance) and just off it (1e-6 rad
//! away), where both find J_cp regular and give the same J̄.

use generated_tests::{flat_matrix, interpreter, max_diff};
use mechgen::analysis::{self, Evaluator};
use mechgen::model::Mechanism;

/// det J_cp at `q` with joint `j` set to `t`.
fn det_jcp(ev: &Evaluator, q: &[f64], j: usize, t: f64) -> f64 {
    let mut q = q.to_vec();
    q[j] = t;
    let n = ev.at(&q);
    n.partitions(&ev.active, &ev.passive).jcp.determinant()
}

/// A configuration exactly at an actuator singularity: from the assembled
/// home, passive joint `j` scanned over ±π until det J_cp changes sign, then
/// bisected until the bracket is two adjacent doubles.
fn singular_configuration(m: &Mechanism, ev: &Evaluator, j: usize) -> Vec<f64> {
    let home = mechgen::prepare(m).expect("prepares").assembly.q;
    let f = |t: f64| det_jcp(ev, &home, j, t);
    let steps = 720;
    let step = 2.0 * std::f64::consts::PI / steps as f64;
    let (mut lo, mut hi) = (0..steps)
        .map(|k| home[j] - std::f64::consts::PI + k as f64 * step)
        .map(|t| (t, t + step))
        .find(|&(a, b)| f(a).signum() != f(b).signum())
        .expect("det J_cp changes sign along the scan");
    loop {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if f(mid).signum() == f(lo).signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t = if f(lo).abs() <= f(hi).abs() { lo } else { hi };
    let mut q = home.clone();
    q[j] = t;
    q
}

macro_rules! agreement {
    ($name:ident, passive_joint = $j:expr) => {
        #[test]
        fn $name() {
            use mechanisms::$name as g;
            let (m, ev) = interpreter(stringify!($name));
            let j = ev.passive[$j];
            let at = singular_configuration(&m, &ev, j);
            let check_at = analysis::configuration(&ev, &m, &at);
            let q: [f64; g::N] = at.clone().try_into().expect("N joints");
            // The same verdict: both by the pivot test with r·ε·max|J_cp|.
            assert_eq!(
                check_at.reduced.is_err(),
                g::reduced_jacobian(&q).is_err(),
                "check and the generated reduced_jacobian disagree at the singularity"
            );
            // And the margins see the singularity: σ_min(J_cp) is below the
            // one rank tolerance there.
            let sv = check_at.partitions.jcp.singular_values();
            let tol = mechgen_runtime::rank_tolerance(sv.len(), sv[0]);
            assert!(
                check_at.margins.jcp_sigma_min.expect("passive joints") <= tol,
                "sigma_min(J_cp) = {:?} above the tolerance {tol:e} at the singularity",
                check_at.margins.jcp_sigma_min
            );

            let mut off = at;
            off[j] += 1e-6;
            let check_off = analysis::configuration(&ev, &m, &off);
            let q: [f64; g::N] = off.try_into().expect("N joints");
            let jbar_check = check_off
                .reduced
                .expect("check finds J_cp regular 1e-6 off the singularity")
                .jbar;
            let jbar_generated =
                flat_matrix(&g::reduced_jacobian(&q).expect("generated J_cp regular 1e-6 off"));
            let scale = jbar_check.amax().max(1.0);
            assert!(
                max_diff(jbar_check.as_slice(), &jbar_generated) <= 1e-6 * scale,
                "J̄ differs 1e-6 off the singularity"
            );
        }
    };
}

agreement!(four_bar, passive_joint = 0);
agreement!(planar_gough_stewart, passive_joint = 0);
agreement!(six_bar_watt, passive_joint = 1);
