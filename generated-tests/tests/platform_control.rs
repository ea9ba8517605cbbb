//! The control step of the square platforms (3-RPR, 6-UPS) from their
//! closed-form inverse Jacobian (`Mechanism::inverse_jacobian`, the runtime's
//! `control::inverse`) against the law with J̄ (the same model with
//! `inverse_jacobian` hidden): the same rates (1e-12 relative) and status
//! away from singularities, J̄ not evaluated there; near them (a damping
//! threshold ε above σ_min) the law with J̄ is taken, with the same damping.
//! Cold and warm-started steps, f64 and f32.

use generated_tests::{configurations, interpreter, JbarLaw as Law};
use mechgen_runtime::control::{Controller, Output, SigmaWarm};
use mechgen_runtime::Mechanism;

fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// The rates and status of two outputs agree (`tol` relative).
fn same<const NA: usize, const NT: usize>(
    a: &Output<f64, NA, NT>,
    b: &Output<f64, NA, NT>,
    tol: f64,
) -> f64 {
    assert_eq!(a.status.damping, b.status.damping);
    assert_eq!(a.status.task_rank, b.status.task_rank);
    assert_eq!(a.error, b.error);
    let d = relative(&a.rates, &b.rates);
    assert!(d < tol, "{:?} vs {:?}", a.rates, b.rates);
    let s = (a.status.sigma_min - b.status.sigma_min).abs() / b.status.sigma_min;
    assert!(s < 1e-9, "{} vs {}", a.status.sigma_min, b.status.sigma_min);
    assert!(
        (a.status.lambda - b.status.lambda).abs() <= 1e-9 * b.status.lambda.max(1e-300),
        "{:?} {:?}",
        a.status,
        b.status
    );
    d
}

macro_rules! platform_control {
    ($name:ident) => {
        mod $name {
            use super::*;
            use mechanisms::$name as g;

            fn samples() -> Vec<[f64; g::N]> {
                let (m, ev) = interpreter(stringify!($name));
                configurations(&m, &ev, 30, 21)
                    .into_iter()
                    .map(|q| q.try_into().expect("N"))
                    .collect()
            }

            #[test]
            fn inverse_jacobian_step_equals_the_law_with_jbar() {
                let qs = samples();
                let (fast, law) = (Law::new(g::Model, false), Law::new(g::Model, true));
                let gains: [f64; g::N_TASK] = core::array::from_fn(|i| 1.0 + i as f64);
                let ctl = Controller::<f64, { g::N_TASK }>::new(gains);
                let ff: [f64; g::N_TASK] = core::array::from_fn(|i| 0.01 * i as f64);
                let (mut w_fast, mut w_law) = (SigmaWarm::default(), SigmaWarm::default());
                let mut worst = 0.0f64;
                for (i, q) in qs.iter().enumerate() {
                    let desired = g::task_pose(&qs[(i + 1) % qs.len()]);
                    let a = ctl.step(&fast, q, &desired, &ff, &[]).expect("regular");
                    let b = ctl.step(&law, q, &desired, &ff, &[]).expect("regular");
                    worst = worst.max(same(&a, &b, 1e-12));
                    let a = ctl
                        .step_warm(&mut w_fast, &fast, q, &desired, &ff, &[])
                        .expect("regular");
                    let b = ctl
                        .step_warm(&mut w_law, &law, q, &desired, &ff, &[])
                        .expect("regular");
                    worst = worst.max(same(&a, &b, 1e-12));
                    assert!(!a.status.damping);
                }
                // J̄ only at the first warm step (the law's full decomposition).
                assert_eq!(fast.jbar_calls.get(), 1);
                assert_eq!(law.jbar_calls.get(), 2 * qs.len());
                assert_eq!(w_fast.counts.estimates, w_law.counts.estimates);
                eprintln!(
                    "{}: inverse-Jacobian step against the law: {worst:e}",
                    stringify!($name)
                );
            }

            #[test]
            fn near_a_singularity_the_law_damps_as_before() {
                let qs = samples();
                let (fast, law) = (Law::new(g::Model, false), Law::new(g::Model, true));
                let mut ctl = Controller::<f64, { g::N_TASK }>::new([1.0; g::N_TASK]);
                // ε above every σ_min of the samples: damped everywhere.
                ctl.dls.epsilon = 1e3;
                ctl.dls.lambda_max = 0.5;
                let mut damped = 0;
                for (i, q) in qs.iter().enumerate() {
                    let desired = g::task_pose(&qs[(i + 1) % qs.len()]);
                    let a = ctl
                        .step(&fast, q, &desired, &[0.0; g::N_TASK], &[])
                        .expect("regular");
                    let b = ctl
                        .step(&law, q, &desired, &[0.0; g::N_TASK], &[])
                        .expect("regular");
                    assert_eq!(a, b);
                    damped += usize::from(a.status.damping);
                }
                assert_eq!(damped, qs.len());
                assert_eq!(fast.jbar_calls.get(), qs.len());
            }

            #[test]
            fn f32_step_equals_the_law_and_saturation_is_the_same() {
                let qs = samples();
                let (fast, law) = (Law::new(g::Model, false), Law::new(g::Model, true));
                let mut ctl = Controller::<f32, { g::N_TASK }>::new([2.0; g::N_TASK]);
                let mut ctl64 = Controller::<f64, { g::N_TASK }>::new([2.0; g::N_TASK]);
                ctl.dls.max_rate = 0.01;
                ctl64.dls.max_rate = 0.01;
                let mut saturated = 0;
                for (i, q) in qs.iter().enumerate() {
                    let q32 = q.map(|x| x as f32);
                    let desired = g::task_pose(&qs[(i + 1) % qs.len()].map(|x| x as f32));
                    let a = ctl
                        .step(&fast, &q32, &desired, &[0.0; g::N_TASK], &[])
                        .expect("regular");
                    let b = ctl
                        .step(&law, &q32, &desired, &[0.0; g::N_TASK], &[])
                        .expect("regular");
                    let d = relative(&a.rates.map(f64::from), &b.rates.map(f64::from));
                    assert!(d < 1e-4, "{d}");
                    assert_eq!(a.status.saturated, b.status.saturated);
                    let desired = g::task_pose(&qs[(i + 1) % qs.len()]);
                    let a = ctl64
                        .step(&fast, q, &desired, &[0.0; g::N_TASK], &[])
                        .expect("regular");
                    let b = ctl64
                        .step(&law, q, &desired, &[0.0; g::N_TASK], &[])
                        .expect("regular");
                    same(&a, &b, 1e-12);
                    assert_eq!(a.status.saturated, b.status.saturated);
                    assert!((a.status.scale - b.status.scale).abs() < 1e-12 * b.status.scale);
                    saturated += usize::from(a.status.saturated);
                }
                assert!(saturated > 0);
                assert_eq!(fast.jbar_calls.get(), 0);
            }
        }
    };
}

platform_control!(planar_gough_stewart);
platform_control!(stewart_gough_6ups);

/// Without a closed-form inverse Jacobian (the four-bar, the Delta robot)
/// the step evaluates J̄ as before.
#[test]
fn other_mechanisms_take_the_law_with_jbar() {
    use mechanisms::{delta, four_bar};
    let f = Law::new(four_bar::Model, false);
    let q = four_bar::home::<f64>();
    let pose = four_bar::task_pose(&q);
    assert!(Mechanism::<f64, 4, 1, 3, 3, 3, 1>::inverse_jacobian(&f, &pose).is_none());
    Controller::<f64, 1>::new([1.0])
        .step(&f, &q, &pose, &[0.0], &[])
        .expect("regular");
    assert_eq!(f.jbar_calls.get(), 1);
    let d = delta::Model;
    let pose = delta::task_pose(&delta::home::<f64>());
    assert!(Mechanism::<
        f64,
        { delta::N },
        3,
        { delta::N_PASSIVE },
        { delta::N_CONSTRAINTS },
        6,
        { delta::N_TASK },
    >::inverse_jacobian(&d, &pose)
    .is_none());
}
