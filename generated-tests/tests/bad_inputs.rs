//! NaN, ±∞, huge values and configurations that cannot be assembled, as inputs
//! to the generated functions of every mechanism of `mechanisms/`, in `f64`
//! and `f32`: each call returns (a watchdog fails the test if one does not
//! within seconds), with a typed error or the documented result:
//!
//! * FK, residual and Jacobians are straight-line code: they return, and a
//!   non-finite joint gives non-finite entries (where that joint enters);
//! * `reduced_jacobian`: `Err(Singular)` with `is_non_finite()` for NaN/±∞
//!   input (or overflow), never a NaN in `Ok`; `consistency` likewise, except
//!   where n_p = r, where C is exactly zero whatever the input;
//! * `solve_closure`: `Err(NonFinite)` for a non-finite active value or warm
//!   start (with `r = 0`, a serial arm: `Ok`, there is nothing to solve); a configuration that cannot be assembled gives
//!   `Err(NoConvergence)` (or `Err(Singular)`), after at most
//!   `max_iterations` steps; `Ok` always means `residual <= tolerance`;
//! * the control step (the exported step, the runtime's law): its typed
//!   `StepError`, or finite rates.

use mechgen_firmware_example::control::{control_step, StepError};
use mechgen_runtime::control::ControlError;
use mechgen_runtime::{Real, SolveError, SolveOptions};
use std::sync::mpsc;
use std::time::Duration;

/// Runs `f` on its own thread and fails if it does not finish within `secs`
/// (a hang or an unbounded loop), or if it panics.
fn within(secs: u64, what: &str, f: impl FnOnce() + Send + 'static) {
    let (tx, rx) = mpsc::channel();
    let handle = std::thread::spawn(move || {
        f();
        let _ = tx.send(());
    });
    match rx.recv_timeout(Duration::from_secs(secs)) {
        Ok(()) => handle.join().expect("no panic"),
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            panic!("{what}: panicked: {:?}", handle.join().err())
        }
        Err(mpsc::RecvTimeoutError::Timeout) => panic!("{what}: no answer within {secs} s (hang?)"),
    }
}

fn all_finite<T: Real>(xs: impl IntoIterator<Item = T>) -> bool {
    xs.into_iter().all(|x| x.is_finite())
}

/// The invariants of a closure solve on any input.
fn check_solve<T: Real, const NP: usize>(
    r: &Result<mechgen_runtime::ClosureSolution<T, NP>, SolveError<T>>,
    options: &SolveOptions<T>,
) {
    match r {
        Ok(sol) => {
            assert!(
                sol.residual <= options.tolerance,
                "Ok with residual {:?}",
                sol.residual
            );
            assert!(sol.iterations <= options.max_iterations);
            assert!(all_finite(sol.passive), "Ok with non-finite passive joints");
        }
        Err(SolveError::NoConvergence {
            residual,
            iterations,
        }) => {
            assert!(*iterations <= options.max_iterations);
            // Not converged means the best residual is above the tolerance.
            assert!(*residual > options.tolerance || options.tolerance.is_nan());
        }
        Err(SolveError::Singular { iteration, .. }) => {
            assert!(*iteration <= options.max_iterations)
        }
        Err(SolveError::NonFinite) => {}
        Err(SolveError::BranchChanged {
            residual,
            iterations,
            at_start,
            at_solution,
            ..
        }) => {
            assert!(*iterations <= options.max_iterations);
            assert!(*residual <= options.tolerance);
            // Reported only when the invariant's sign really differs.
            assert!(
                *at_start * *at_solution <= T::ZERO || (*at_start * *at_solution).is_nan(),
                "{at_start:?} {at_solution:?}"
            );
        }
    }
}

/// The runtime's control law on any input: a typed error or finite rates.
fn check_runtime_step<T: Real, const NA: usize, const NP: usize>(
    r: &Result<mechgen_firmware_example::control::Step<T, NA, NP>, StepError<T>>,
) {
    if let Ok(s) = r {
        assert!(
            all_finite(s.rates),
            "runtime control law: Ok with rates {:?}",
            s.rates
        );
    }
}

macro_rules! bad_inputs {
    ($m:ident, unassemblable = $unassemblable:expr) => {
        mod $m {
            use super::*;
            use mechanisms::$m as g;

            fn home<T: Real>() -> [T; g::N] {
                g::home::<T>()
            }

            /// Every generated function at `q`; returns whether J̄ was `Ok`.
            fn everything<T: Real>(q: &[T; g::N]) {
                std::hint::black_box((
                    g::chain_poses(q),
                    g::task_pose(q),
                    g::constraint_residual(q),
                    g::stacked_jacobian(q),
                    g::constraint_jacobian(q),
                    g::manipulator_jacobian(q),
                    g::partitions(q),
                    g::residual_and_passive_jacobian(q),
                ));
                let jbar = g::reduced_jacobian(q);
                let c = g::consistency(q);
                for r in [
                    jbar.map(|j| j.iter().flatten().copied().collect::<Vec<T>>()),
                    c.map(|j| j.iter().flatten().copied().collect()),
                ] {
                    if let Ok(v) = r {
                        assert!(all_finite(v), "J̄ or C Ok with a non-finite entry at {q:?}");
                    }
                }
            }

            fn non_finite<T: Real>() {
                let options = SolveOptions::<T>::default();
                for bad in [T::NAN, T::INFINITY, -T::INFINITY] {
                    for k in 0..g::N {
                        let mut q = home::<T>();
                        q[k] = bad;
                        // J̄ may be Ok where the joint does not enter it (the Panda's
                        // q7, the other arm's joints of a rigid grasp), but never
                        // with a non-finite entry (checked in `everything`).
                        everything(&q);
                        if let Err(e) = g::reduced_jacobian(&q) {
                            assert!(e.is_non_finite(), "joint {k} = {bad:?}: {e:?}");
                        }
                        let (a, p) = g::split(&q);
                        let r = g::solve_closure(&a, &p, &options);
                        check_solve(&r, &options);
                        let desired = g::task_pose(&home::<T>());
                        let step = control_step(
                            &g::Model,
                            &a,
                            &p,
                            &desired,
                            &[T::ONE; g::N_TASK],
                            &options,
                        );
                        check_runtime_step(&step);
                        if g::N_CONSTRAINTS > 0 {
                            // Every joint enters the residual: the solve reports it.
                            assert_eq!(r.err(), Some(SolveError::NonFinite), "joint {k} = {bad:?}");
                            assert_eq!(step.err(), Some(StepError::Closure(SolveError::NonFinite)));
                        } else {
                            // No closure (a serial arm): nothing to solve, `Ok` with
                            // residual 0; the control law stops at J̄, or at the
                            // non-finite task error where the joint enters only the
                            // pose (q7).
                            assert!(r.is_ok());
                            assert!(matches!(step, Err(StepError::Control(_))), "{step:?}");
                        }
                    }
                    // A non-finite desired pose or gain: a typed error, never NaN rates.
                    let (a, p) = g::split(&home::<T>());
                    let mut desired = g::task_pose(&home::<T>());
                    let good = desired;
                    set_first(&mut desired, bad);
                    let not_finite = Err(StepError::Control(ControlError::NotFinite));
                    let step =
                        control_step(&g::Model, &a, &p, &desired, &[T::ONE; g::N_TASK], &options);
                    check_runtime_step(&step);
                    assert!(step == not_finite || step.is_ok(), "{step:?}");
                    let step = control_step(&g::Model, &a, &p, &good, &[bad; g::N_TASK], &options);
                    check_runtime_step(&step);
                    assert!(step == not_finite || step.is_ok(), "{step:?}");
                }
            }

            fn huge<T: Real>(values: &[f64]) {
                let options = SolveOptions::<T>::default();
                for &v in values {
                    for sign in [1.0, -1.0] {
                        for k in 0..g::N {
                            let mut q = home::<T>();
                            q[k] = T::from_f64(sign * v);
                            everything(&q);
                            let (a, p) = g::split(&q);
                            check_solve(&g::solve_closure(&a, &p, &options), &options);
                            let desired = g::task_pose(&home::<T>());
                            check_runtime_step(&control_step(
                                &g::Model,
                                &a,
                                &p,
                                &desired,
                                &[T::ONE; g::N_TASK],
                                &options,
                            ));
                        }
                    }
                }
            }

            fn cannot_be_assembled<T: Real>() {
                let (mut a, p) = g::split(&home::<T>());
                let f: fn(&mut [f64; g::N_ACTIVE]) -> bool = $unassemblable;
                let mut a64 = a.map(|x| x.to_f64());
                let expect_error = f(&mut a64);
                a = a64.map(T::from_f64);
                for options in [
                    SolveOptions::<T>::default(),
                    SolveOptions {
                        max_iterations: 1000,
                        tolerance: T::ZERO,
                        ..Default::default()
                    },
                    SolveOptions {
                        max_iterations: u32::MAX,
                        tolerance: -T::ONE,
                        ..Default::default()
                    },
                    SolveOptions {
                        max_iterations: u32::MAX,
                        tolerance: T::NAN,
                        ..Default::default()
                    },
                ] {
                    let r = g::solve_closure(&a, &p, &options);
                    check_solve(&r, &options);
                    if expect_error {
                        assert!(
                            matches!(
                                r,
                                Err(SolveError::NoConvergence { .. } | SolveError::Singular { .. })
                            ),
                            "{r:?}"
                        );
                        let desired = g::task_pose(&home::<T>());
                        let step = control_step(
                            &g::Model,
                            &a,
                            &p,
                            &desired,
                            &[T::ONE; g::N_TASK],
                            &options,
                        );
                        check_runtime_step(&step);
                        assert!(matches!(step, Err(StepError::Closure(_))), "{step:?}");
                    }
                }
                // An unusable option set on an assembled configuration: still bounded.
                let (a, p) = g::split(&home::<T>());
                let options = SolveOptions {
                    max_iterations: u32::MAX,
                    tolerance: T::NAN,
                    ..Default::default()
                };
                check_solve(&g::solve_closure(&a, &p, &options), &options);
            }

            #[test]
            fn nan_and_infinity() {
                within(
                    60,
                    concat!(stringify!($m), " NaN/inf f64"),
                    non_finite::<f64>,
                );
                within(
                    60,
                    concat!(stringify!($m), " NaN/inf f32"),
                    non_finite::<f32>,
                );
            }

            #[test]
            fn huge_values() {
                within(60, concat!(stringify!($m), " huge f64"), || {
                    huge::<f64>(&[1e6, 1e30, 1e300, f64::MAX])
                });
                within(60, concat!(stringify!($m), " huge f32"), || {
                    huge::<f32>(&[1e6, 1e30, f32::MAX as f64])
                });
            }

            #[test]
            fn configurations_that_cannot_be_assembled() {
                within(
                    60,
                    concat!(stringify!($m), " unassemblable f64"),
                    cannot_be_assembled::<f64>,
                );
                within(
                    60,
                    concat!(stringify!($m), " unassemblable f32"),
                    cannot_be_assembled::<f32>,
                );
            }
        }
    };
}

/// Put `v` into the first component of a pose.
fn set_first<P: FirstComponent>(p: &mut P, v: P::T) {
    p.set_first(v)
}

trait FirstComponent {
    type T;
    fn set_first(&mut self, v: Self::T);
}

impl<T> FirstComponent for mechgen_runtime::Pose2<T> {
    type T = T;
    fn set_first(&mut self, v: T) {
        self.x = v;
    }
}

impl<T> FirstComponent for mechgen_runtime::Pose3<T> {
    type T = T;
    fn set_first(&mut self, v: T) {
        self.position[0] = v;
    }
}

// Each: move the active joints to where the loops cannot close, and say
// whether that is certain (then an error is required).
bad_inputs!(
    four_bar,
    unassemblable = |a| {
        // Crank along the ground: its tip is 0.2 from the right pivot, closer
        // than |2.0 − 1.4| = 0.6 allows.
        a[0] = 0.0;
        true
    }
);
bad_inputs!(
    planar_gough_stewart,
    unassemblable = |a| {
        // One leg ten times longer than the others.
        a[0] *= 10.0;
        true
    }
);
bad_inputs!(
    stewart_gough_6ups,
    unassemblable = |a| {
        a[0] *= 10.0;
        true
    }
);
bad_inputs!(
    coop_arms_contacts,
    unassemblable = |a| {
        // The first arm folded back: the grasp cannot be closed.
        a[0] += 3.0;
        a[1] += 2.0;
        true
    }
);
bad_inputs!(
    coop_arms_rigid,
    unassemblable = |a| {
        // No passive joints: any move of one arm alone opens the rigid grasp.
        a[0] += 0.5;
        true
    }
);
bad_inputs!(
    five_bar,
    unassemblable = |a| {
        // Cranks splayed apart: their tips are 2.99 apart, more than 1.4 + 1.4.
        a[0] = 3.0;
        a[1] = 0.1;
        true
    }
);
bad_inputs!(
    cassie_leg,
    unassemblable = |_| {
        // An imported robot: no active values known to leave its workspace
        // (the NaN, infinite and huge inputs are tested all the same).
        false
    }
);
bad_inputs!(
    robotiq_2f85,
    unassemblable = |_| {
        // An imported robot: no active values known to leave its workspace
        // (the NaN, infinite and huge inputs are tested all the same).
        false
    }
);
bad_inputs!(
    five_bar_gepetto,
    unassemblable = |_| {
        // An imported robot: no active values known to leave its workspace
        // (the NaN, infinite and huge inputs are tested all the same).
        false
    }
);
bad_inputs!(
    delta_gepetto,
    unassemblable = |_| {
        // An imported robot: no active values known to leave its workspace
        // (the NaN, infinite and huge inputs are tested all the same).
        false
    }
);
bad_inputs!(
    cassie_gepetto,
    unassemblable = |_| {
        // An imported robot: no active values known to leave its workspace
        // (the NaN, infinite and huge inputs are tested all the same).
        false
    }
);
bad_inputs!(
    four_bar_onshape,
    unassemblable = |_| {
        // An imported robot: no active values known to leave its workspace
        // (the NaN, infinite and huge inputs are tested all the same).
        false
    }
);
bad_inputs!(
    geared_five_bar,
    unassemblable = |_| {
        // With theta2 = 3.1 - theta1 the crank tips are 0.145 to 2.8 apart
        // (sampled over a turn), the distal links reach 0.1 to 2.9: every
        // crank angle is assembled.
        false
    }
);
bad_inputs!(
    slider_crank,
    unassemblable = |_| {
        // r + e < l: the crank turns fully, every angle is assembled.
        false
    }
);
bad_inputs!(
    six_bar_watt,
    unassemblable = |_| {
        // Both loops are Grashof for every crank angle.
        false
    }
);
bad_inputs!(
    delta,
    unassemblable = |_| {
        // The forearms reach every pair of elbow positions within the limits
        // tried here: no move is certain to be unassemblable.
        false
    }
);
bad_inputs!(
    panda,
    unassemblable = |_| {
        // A serial arm: every configuration is assembled.
        false
    }
);

// Every mechanism of `mechanisms/` has its `bad_inputs!` line above (else the
// build fails naming it).
mechanisms::for_each_mechanism!(generated_tests::covered);
