//! The controller's constant-size step (`control/fixed.rs`: what
//! `Controller::step` and `step_warm` take, with the projector on null C
//! instead of a QR) against the slice core `control::constrained_step` (the
//! interpreter's path: Gauss–Jordan or Cholesky over slices, the QR of Cᵀ, or
//! the eigen-decompositions) on the same J̄_task, C and right-hand side, for
//! every mechanism of `mechanisms/` at seeded configurations: rates to 1e-12
//! relative and the same σ_min and damping, undamped (the default ε) and
//! damped (ε = 10, above every σ_min: λ > 0 at every sample).

use generated_tests::configuration_arrays;
use mechgen_runtime::control::{constrained_step, scratch_len, Controller, SigmaWarm, Work};
use mechgen_runtime::{Mechanism, Posture};

const SAMPLES: usize = 30;

macro_rules! fixed_check {
    ($m:ident, seed = $seed:expr) => {{
        use mechanisms::$m as g;
        use mechgen_runtime::control::DlsParams;
        let qs: Vec<[f64; g::N]> = configuration_arrays(stringify!($m), SAMPLES, $seed);
        let model = g::Model;
        let gains: [f64; g::N_TASK] = core::array::from_fn(|i| 1.0 + i as f64);
        for epsilon in [DlsParams::<f64>::default().epsilon, 10.0] {
            let mut ctl = Controller::<f64, { g::N_TASK }>::new(gains);
            ctl.dls.epsilon = epsilon;
            let mut warm = SigmaWarm::default();
            let (mut checked, mut damped, mut worst) = (0usize, 0usize, 0.0f64);
            for (i, q) in qs.iter().enumerate() {
                let desired = g::task_pose(&qs[(i + 1) % qs.len()]);
                let ff = [0.0; g::N_TASK];
                let Ok(out) = ctl.step(&model, q, &desired, &ff, &[]) else {
                    continue;
                };
                let warm_out = ctl
                    .step_warm(&mut warm, &model, q, &desired, &ff, &[])
                    .expect("same inputs");
                let (nt, na, r) = (g::N_TASK, g::N_ACTIVE, g::N_CONSTRAINTS);
                let jbar = model.reduced_jacobian(q).expect("the step had one");
                let c = model.consistency(q).expect("the step had one");
                let e = model.task_pose(q).error_to(&desired);
                let jt: Vec<f64> = (0..nt).flat_map(|i| jbar[g::TASK[i]]).collect();
                let c_rank = r.saturating_sub(g::N_PASSIVE);
                let (cf, rc): (Vec<f64>, usize) = if c_rank > 0 {
                    (c.iter().flatten().copied().collect(), r)
                } else {
                    (Vec::new(), 0)
                };
                let rhs: Vec<f64> = (0..nt).map(|i| gains[i] * e[g::TASK[i]]).collect();
                let mut s = vec![0.0; scratch_len(na, nt)];
                let mut work = Work::split(&mut s, na, nt).expect("scratch");
                let mut u = vec![0.0; na];
                let st = constrained_step(
                    &jt,
                    nt,
                    na,
                    &cf,
                    rc,
                    c_rank,
                    &rhs,
                    &[],
                    &ctl.dls,
                    &mut work,
                    &mut u,
                );
                assert!(st.ok);
                let size = u.iter().fold(1.0f64, |a, x| a.max(x.abs()));
                for (k, uk) in u.iter().enumerate() {
                    let d = (out.rates[k] - uk)
                        .abs()
                        .max((warm_out.rates[k] - uk).abs());
                    worst = worst.max(d / size);
                    assert!(
                        d <= 1e-12 * size,
                        "{} sample {i} ε {epsilon}: rate {k} {d:e}",
                        stringify!($m)
                    );
                }
                assert_eq!(
                    out.status.damping,
                    st.damping,
                    "{} sample {i}",
                    stringify!($m)
                );
                assert!((out.status.lambda - st.lambda).abs() <= 1e-9 * st.lambda.max(1e-3));
                assert!(
                    (out.status.sigma_min - st.sigma_min).abs() <= 1e-9 * st.sigma_min.max(1.0)
                        || !st.damping
                );
                assert_eq!(out.status.constraint_rank, st.constraint_rank);
                checked += 1;
                damped += usize::from(st.damping);
            }
            println!(
                "{} ε {epsilon}: {checked} of {} samples, {damped} damped, worst {worst:e}, {:?}",
                stringify!($m),
                qs.len(),
                warm.counts
            );
            assert!(
                checked >= SAMPLES / 2,
                "{}: {checked} samples",
                stringify!($m)
            );
            if epsilon > 1.0 {
                assert_eq!(damped, checked, "{}: every sample damped", stringify!($m));
            }
        }
    }};
}

#[test]
fn the_constant_size_step_equals_the_slice_core() {
    fixed_check!(four_bar, seed = 61);
    fixed_check!(planar_gough_stewart, seed = 62);
    fixed_check!(coop_arms_rigid, seed = 63);
    fixed_check!(coop_arms_contacts, seed = 64);
    fixed_check!(stewart_gough_6ups, seed = 65);
    fixed_check!(panda, seed = 66);
    fixed_check!(five_bar, seed = 67);
    fixed_check!(slider_crank, seed = 68);
    fixed_check!(six_bar_watt, seed = 69);
    fixed_check!(delta, seed = 70);
}
