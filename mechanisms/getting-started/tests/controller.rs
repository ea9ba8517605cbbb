//! A controller on the host: `?` on `solve_closure` and `reduced_jacobian`
//! into `Box<dyn core::error::Error>` (the README's snippet), checked against
//! the law it implements and against perturb-and-resolve.

use core::error::Error;
use mechgen_getting_started::four_bar;

/// One step of a host controller: the crank rate that drives phi toward
/// `phi_d` at rate `k` (eq. 9: θ̇_a = J̄_task⁻¹ k e), and the solved passive
/// joints as the next warm start.
fn crank_rate(
    theta1: f64,
    warm: &[f64; 3],
    phi_d: f64,
    k: f64,
) -> Result<(f64, [f64; 3]), Box<dyn Error>> {
    let sol = four_bar::solve_closure(&[theta1], warm, &Default::default())?; // eq. (5): Err(SolveError)
    let q = four_bar::joints(&[theta1], &sol.passive);
    let jbar = four_bar::reduced_jacobian(&q)?; // eq. (8): Err(Singular) at an actuator singularity
    let phi = four_bar::task_pose(&q).phi;
    Ok((k * (phi_d - phi) / jbar[2][0], sol.passive))
}

#[test]
fn the_error_decays_at_the_gain() {
    let (k, dt) = (5.0, 1e-3);
    let home = four_bar::home::<f64>();
    let (active, mut warm) = four_bar::split(&home);
    let phi_d = four_bar::task_pose(&home).phi + 0.05;
    let mut theta1 = active[0];
    let error = |theta1: f64, warm: &[f64; 3]| {
        let sol = four_bar::solve_closure(&[theta1], warm, &Default::default()).unwrap();
        phi_d - four_bar::task_pose(&four_bar::joints(&[theta1], &sol.passive)).phi
    };
    let e0 = error(theta1, &warm);
    for _ in 0..200 {
        let (rate, passive) = crank_rate(theta1, &warm, phi_d, k).expect("regular here");
        theta1 += dt * rate;
        warm = passive;
    }
    // Explicit Euler on ė = −k e: e_n = e_0 (1 − k dt)^n, to O(dt²) per step.
    let expected = e0 * (1.0 - k * dt).powi(200);
    let e = error(theta1, &warm);
    assert!(
        (e - expected).abs() < 1e-3 * e0.abs(),
        "{e} against {expected}"
    );
}

#[test]
fn errors_reach_the_caller_typed() {
    // theta1 = 0 cannot be assembled (the toggles are at 0.7227 and 2.2784).
    let (_, warm) = four_bar::split(&four_bar::home::<f64>());
    let e = crank_rate(0.0, &warm, 0.0, 1.0).expect_err("unreachable");
    assert!(
        e.downcast_ref::<mechgen_runtime::SolveError<f64>>()
            .is_some(),
        "{e}"
    );
    // The same in no_std form, and the same numbers when it succeeds.
    let no_std = mechgen_getting_started::crank_jacobian(0.0f64).expect_err("unreachable");
    assert!(matches!(
        no_std,
        mechgen_runtime::MechanismError::Closure(_)
    ));
}

#[test]
fn the_reduced_jacobian_matches_perturb_and_resolve() {
    let phi = |theta1: f64| {
        let (_, warm) = four_bar::split(&four_bar::home::<f64>());
        let sol = four_bar::solve_closure(&[theta1], &warm, &Default::default()).unwrap();
        four_bar::task_pose(&four_bar::joints(&[theta1], &sol.passive)).phi
    };
    for theta1 in [1.0, 1.5, 2.0] {
        let jbar = mechgen_getting_started::crank_jacobian(theta1).unwrap();
        let h = 1e-6;
        let fd = (phi(theta1 + h) - phi(theta1 - h)) / (2.0 * h);
        assert!(
            (jbar[2][0] - fd).abs() < 1e-6,
            "{theta1}: {} vs {fd}",
            jbar[2][0]
        );
        let jbar32 = mechgen_getting_started::crank_jacobian(theta1 as f32).unwrap();
        assert!((f64::from(jbar32[2][0]) - fd).abs() < 1e-3 * fd.abs().max(1.0));
    }
}

#[test]
fn the_proc_macro_form_is_the_same_module() {
    use mechgen_getting_started::proc_macro_form::four_bar as by_macro;
    assert_eq!(by_macro::HOME, four_bar::HOME);
    let q = four_bar::home::<f64>();
    assert_eq!(
        by_macro::reduced_jacobian(&q),
        four_bar::reduced_jacobian(&q)
    );
}

#[test]
fn the_runtime_controller_drives_the_coupler_at_its_gain() {
    // the README's `Controller::step` loop (src/control_loop.rs)
    let (k, dt, steps) = (5.0, 1e-3, 200);
    let home = four_bar::home::<f64>();
    let phi0 = four_bar::task_pose(&home).phi;
    let phi_d = phi0 + 0.05;
    let q = mechgen_getting_started::control_loop::drive_coupler(phi_d, k, dt, steps)
        .expect("regular on the way");
    let e = phi_d - four_bar::task_pose(&q).phi;
    // Explicit Euler on ė = −k e, as the hand-written step above
    let expected = 0.05 * (1.0_f64 - k * dt).powi(steps as i32);
    assert!((e - expected).abs() < 1e-3 * 0.05, "{e} against {expected}");
    // the loops are closed at the end, and the error went down by e^-1 or so
    assert!(e > 0.0 && e < 0.05 * 0.4, "{e}");
}
