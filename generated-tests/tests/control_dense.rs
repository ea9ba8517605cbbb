//! The runtime's control law (`mechgen_runtime::control::Controller`, behind
//! the firmware's exported step) against an independent dense computation
//! with nalgebra, for every mechanism of `mechanisms/` at seeded
//! configurations: `u = G⁺ [K e; 0]` with `G = [J̄_task; C]` by nalgebra's SVD
//! pseudo-inverse (eq. 9, 26, 46 and the general case), where the step is
//! undamped (σ_min(J̄_task N) ≥ ε, checked by the SVD of `J̄_task N` with `N`
//! from nalgebra's SVD of `C`). Rates to 1e-9 relative, `C u = 0`, and the
//! warm-started step (`step_warm`, along the samples) equal to the cold one.

use generated_tests::{configurations, interpreter};
use mechgen_runtime::control::{Controller, SigmaWarm};
use mechgen_runtime::{Mechanism, Posture};
use nalgebra::DMatrix;

const SAMPLES: usize = 40;

macro_rules! dense_check {
    ($m:ident, seed = $seed:expr) => {{
        use mechanisms::$m as g;
        let (m, ev) = interpreter(stringify!($m));
        let qs: Vec<[f64; g::N]> = configurations(&m, &ev, SAMPLES, $seed)
            .into_iter()
            .map(|q| q.try_into().expect("N joints"))
            .collect();
        let model = g::Model;
        let gains: [f64; g::N_TASK] = core::array::from_fn(|i| 1.0 + i as f64);
        let ctl = Controller::<f64, { g::N_TASK }>::new(gains);
        let mut warm = SigmaWarm::default();
        let (mut checked, mut worst) = (0usize, 0.0f64);
        for (i, q) in qs.iter().enumerate() {
            let desired = g::task_pose(&qs[(i + 1) % qs.len()]);
            let Ok(out) = ctl.step(&model, q, &desired, &[0.0; g::N_TASK], &[]) else {
                continue;
            };
            let warm_out = ctl
                .step_warm(&mut warm, &model, q, &desired, &[0.0; g::N_TASK], &[])
                .expect("same inputs");
            let jbar = model.reduced_jacobian(q).expect("the step had one");
            let c = model.consistency(q).expect("the step had one");
            let e = model.task_pose(q).error_to(&desired);
            let (nt, na, r) = (g::N_TASK, g::N_ACTIVE, g::N_CONSTRAINTS);
            let jt = DMatrix::from_fn(nt, na, |i, k| jbar[g::TASK[i]][k]);
            let cm = DMatrix::from_fn(r, na, |i, k| c[i][k]);
            // N: the right singular vectors of C beyond its structural rank.
            let c_rank = g::N_CONSTRAINTS.saturating_sub(g::N_PASSIVE);
            let n = if c_rank == 0 {
                DMatrix::identity(na, na)
            } else {
                // C padded with zero rows to n_a × n_a, so that Vᵀ is complete.
                let padded = cm.clone().insert_rows(r, na.saturating_sub(r), 0.0);
                let svd = nalgebra::linalg::SVD::new(padded, false, true);
                let vt = svd.v_t.expect("V");
                let mut idx: Vec<usize> = (0..svd.singular_values.len()).collect();
                idx.sort_by(|a, b| svd.singular_values[*b].total_cmp(&svd.singular_values[*a]));
                DMatrix::from_fn(na, na - c_rank, |row, col| vt[(idx[c_rank + col], row)])
            };
            let a = &jt * &n;
            let sa = a.clone().svd(false, false).singular_values;
            let sigma_min = sa.iter().copied().fold(f64::INFINITY, f64::min);
            if sigma_min.is_nan() || sigma_min < ctl.dls.epsilon * 1.01 {
                continue; // the damped region: not this test's
            }
            let mut g_mat = jt.clone().insert_rows(nt, r, 0.0);
            for i in 0..r {
                for k in 0..na {
                    g_mat[(nt + i, k)] = cm[(i, k)];
                }
            }
            let mut b = nalgebra::DVector::zeros(nt + r);
            for i in 0..nt {
                b[i] = gains[i] * e[g::TASK[i]];
            }
            let u_ref = g_mat.pseudo_inverse(1e-9).expect("SVD") * b;
            let size = u_ref.amax().max(1.0);
            let diff = (0..na)
                .map(|k| (out.rates[k] - u_ref[k]).abs())
                .fold(0.0, f64::max)
                / size;
            worst = worst.max(diff);
            assert!(diff <= 1e-9, "{} sample {i}: {diff:e}", stringify!($m));
            let cu = &cm * nalgebra::DVector::from_column_slice(&out.rates);
            assert!(
                cu.amax() <= 1e-10 * size,
                "{}: C u = {:e}",
                stringify!($m),
                cu.amax()
            );
            let dw = (0..na)
                .map(|k| (out.rates[k] - warm_out.rates[k]).abs())
                .fold(0.0, f64::max);
            assert!(dw <= 1e-10 * size, "{} warm {dw:e}", stringify!($m));
            checked += 1;
        }
        println!(
            "{}: {checked} of {} samples checked, worst {worst:e}, {:?}",
            stringify!($m),
            qs.len(),
            warm.counts
        );
        assert!(
            checked >= SAMPLES / 2,
            "{}: {checked} undamped samples",
            stringify!($m)
        );
    }};
}

#[test]
fn the_control_law_against_a_dense_pseudo_inverse() {
    dense_check!(four_bar, seed = 41);
    dense_check!(planar_gough_stewart, seed = 42);
    dense_check!(coop_arms_rigid, seed = 43);
    dense_check!(coop_arms_contacts, seed = 44);
    dense_check!(stewart_gough_6ups, seed = 45);
    dense_check!(panda, seed = 46);
    dense_check!(five_bar, seed = 47);
    dense_check!(slider_crank, seed = 48);
    dense_check!(six_bar_watt, seed = 49);
    dense_check!(delta, seed = 50);
}
