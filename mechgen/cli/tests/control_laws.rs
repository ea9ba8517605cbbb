//! The control laws through the interpreter back end: decay rates, tracking,
//! closure residual, joint limits, redundancy, damping near the toggles.

use mechgen_cli::sim::paper::{cases, fit_rate, settled_after, tracking};
use mechgen_cli::sim::{decay_rate, simulate, ControlConfig, Method, Reference, Signal, SimConfig};

mod common;
use common::model;

#[test]
fn four_bar_sine_decays_at_k_phi() {
    let m = model("four_bar");
    let home_pose = m.pose(&m.home);
    let mut r = Reference::hold(true, &home_pose);
    r.angle = Signal::Sine {
        offset: 6.8,
        amp: 0.6,
        omega: 0.5,
        phase: 0.0,
    };
    let cfg = SimConfig {
        dt: 1e-3,
        duration: 1.0,
        method: Method::Rk4,
        control: ControlConfig::new(vec![50.0]),
    };
    let run = simulate(&m, &r, &cfg, &m.home);
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let rate = decay_rate(&run.samples, 0, 0.0, 0.5, 1e-8).unwrap();
    let last = run.samples.last().unwrap();
    println!(
        "rate {rate} final error {:e} max residual {:e}",
        last.error[0], run.max_residual
    );
    assert!((rate - 50.0).abs() < 1.0);
}

/// The paper's runs (shortened where the slowest gain allows): every error
/// component decays at its gain (fitted log-slope within 2 %), tracks below
/// 1e-6 after the transient, and the closure residual stays below 1e-10.
fn check_case(key: &str, duration: f64, dt: f64) {
    let case = cases().into_iter().find(|c| c.key == key).unwrap();
    let m = model(case.mechanism);
    let r = Reference::parse(case.reference, m.planar(), &m.pose(&m.home)).unwrap();
    let cfg = SimConfig {
        dt,
        duration,
        method: Method::Rk4,
        control: ControlConfig::new(case.gains.clone()),
    };
    let run = simulate(&m, &r, &cfg, &m.home);
    assert!(run.failure.is_none(), "{key}: {:?}", run.failure);
    for (c, k) in case.gains.iter().enumerate() {
        let rate = fit_rate(&run.samples, c)
            .unwrap_or_else(|| panic!("{key}: component {c} has no initial error"));
        println!("{key}: component {c}: fitted rate {rate:.5} (gain {k})");
        assert!(
            (rate - k).abs() <= 0.02 * k,
            "{key}: component {c}: rate {rate} vs gain {k}"
        );
    }
    let after = settled_after(&case.gains, duration);
    let tr = tracking(&run.samples, after, case.gains.len());
    println!(
        "{key}: max |e| after {after} s: {tr:?}; max residual {:e}",
        run.max_residual
    );
    assert!(tr.iter().all(|e| *e < 1e-6), "{key}: {tr:?}");
    assert!(
        run.max_residual < 1e-10,
        "{key}: residual {}",
        run.max_residual
    );
    assert!(run.samples.iter().all(|s| s.residual < 1e-10));
}

#[test]
fn fig4_sine_rate_and_tracking() {
    check_case("fig4_sine", 4.0, 2e-3);
}

#[test]
fn fig5_3rpr_rates_and_tracking() {
    check_case("fig5_3rpr", 17.0, 1e-2);
}

#[test]
fn fig6_contacts_rates_and_tracking() {
    check_case("fig6_contacts", 17.0, 1e-2);
}

#[test]
fn fig6_rigid_rates_and_tracking() {
    check_case("fig6_rigid", 17.0, 1e-2);
}

#[test]
fn ups6_rates_and_tracking() {
    check_case("ups6_spatial", 0.5, 5e-3);
}

/// Joint limits: a reference beyond the upper limit θ1 ≤ 2.27 stops the crank at
/// the limit (the step is scaled), never past it.
#[test]
fn four_bar_joint_limits_respected() {
    let m = model("four_bar");
    let mut r = Reference::hold(true, &m.pose(&m.home));
    r.angle = Signal::Sine {
        offset: 6.8,
        amp: 1.5,
        omega: 1.0,
        phase: 0.0,
    };
    let cfg = SimConfig {
        dt: 5e-3,
        duration: 6.0,
        method: Method::Rk4,
        control: ControlConfig::new(vec![50.0]),
    };
    let run = simulate(&m, &r, &cfg, &m.home);
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let (lo, hi) = (m.lo[0], m.hi[0]);
    let (mn, mx) = run
        .samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
            (a.min(s.q[0]), b.max(s.q[0]))
        });
    println!(
        "theta1 in [{mn}, {mx}], limits [{lo}, {hi}], scaled steps {}",
        run.scaled_steps
    );
    assert!(mn >= lo - 1e-12 && mx <= hi + 1e-12);
    assert!(
        run.scaled_steps > 0,
        "the reference must push against a limit"
    );
    assert!((mx - hi).abs() < 1e-3 || (mn - lo).abs() < 1e-3);
}

/// Through the toggle neighbourhood: without joint limits (the lower toggle is
/// at 0.722734, inside the file's limit 0.72), a reference that asks for φ
/// beyond the reachable range drives the crank into the toggle. The damped
/// controller with step scaling at the fold stays finite with bounded rates
/// and the loop closed.
#[test]
fn four_bar_through_toggle_neighbourhood() {
    let mut m = model("four_bar");
    m.lo = vec![f64::NEG_INFINITY];
    m.hi = vec![f64::INFINITY];
    let mut r = Reference::hold(true, &m.pose(&m.home));
    r.angle = Signal::Sine {
        offset: 6.6,
        amp: 1.3,
        omega: 1.0,
        phase: 0.0,
    };
    let cfg = SimConfig {
        dt: 5e-3,
        duration: 7.0,
        method: Method::Rk4,
        control: ControlConfig::new(vec![50.0]),
    };
    let run = simulate(&m, &r, &cfg, &m.home);
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let min_sigma = run
        .samples
        .iter()
        .map(|s| s.jcp_sigma_min)
        .fold(f64::INFINITY, f64::min);
    let max_rate = run.samples.iter().map(|s| s.u[0].abs()).fold(0.0, f64::max);
    let near = run
        .samples
        .iter()
        .map(|s| {
            (s.q[0] - 0.75f64.acos())
                .abs()
                .min((s.q[0] - (-0.65f64).acos()).abs())
        })
        .fold(f64::INFINITY, f64::min);
    println!(
        "closest to a toggle {near:e}, min σ(J_cp) {min_sigma:e}, max |u| {max_rate}, scaled {}",
        run.scaled_steps
    );
    assert!(near < 1e-3, "the run must reach the toggle neighbourhood");
    assert!(run.samples.iter().all(|s| s
        .q
        .iter()
        .chain(&s.u)
        .chain(&s.error)
        .all(|v| v.is_finite())));
    assert!(max_rate < 100.0, "unbounded joint rate {max_rate}");
    assert!(run.max_residual < 1e-10);
    // It leaves the neighbourhood again and tracks once the reference returns.
    let last = run.samples.last().unwrap();
    assert!(last.error[0].abs() < 1e-3, "{}", last.error[0]);
}

/// Redundancy (eq. 59–61): the contacts variant has two degrees of redundancy;
/// ū from the manipulability gradient ends with a higher manipulability than
/// ū = 0, with the same task tracking.
#[test]
fn coop_contacts_manipulability_gradient_helps() {
    let m = model("coop_arms_contacts");
    let r = Reference::parse("circle(0.1,0.5,0.7853981633974483)", true, &m.pose(&m.home)).unwrap();
    let mut plain = SimConfig {
        dt: 5e-3,
        duration: 2.0,
        method: Method::Rk4,
        control: ControlConfig::new(vec![50.0, 50.0, 1.0]),
    };
    let base = simulate(&m, &r, &plain, &m.home);
    plain.control.objectives.manipulability = 2.0;
    let opt = simulate(&m, &r, &plain, &m.home);
    assert!(base.failure.is_none() && opt.failure.is_none());
    let (w0, w1) = (
        base.samples.last().unwrap().manipulability,
        opt.samples.last().unwrap().manipulability,
    );
    let start = base.samples[0].manipulability;
    println!("manipulability: start {start}, ū = 0: {w0}, ū = ∇w: {w1}");
    assert!(w1 > w0 * 1.01, "{w1} vs {w0}");
    let e1 = opt
        .samples
        .last()
        .unwrap()
        .error
        .iter()
        .fold(0.0f64, |a, e| a.max(e.abs()));
    assert!(
        e1 < 1e-3,
        "the null-space motion must not disturb the task: {e1}"
    );
    assert!(opt.max_residual < 1e-10);
}

/// The paper's alternative: integrating eq. (7) with no closure solve drifts
/// off the constraint manifold; the drift is reported and small for RK4.
#[test]
fn eq7_drift_is_reported() {
    let m = model("planar_gough_stewart");
    let r = Reference::parse("circle(0.2,0.5)", true, &m.pose(&m.home)).unwrap();
    let mut cfg = SimConfig {
        dt: 5e-3,
        duration: 2.0,
        method: Method::Eq7,
        control: ControlConfig::new(vec![50.0, 50.0, 1.0]),
    };
    let run = simulate(&m, &r, &cfg, &m.home);
    assert!(run.failure.is_none(), "{:?}", run.failure);
    println!("eq. 7 drift: max residual {:e}", run.max_residual);
    assert!(run.max_residual > 1e-14 && run.max_residual < 1e-4);
    cfg.method = Method::Euler;
    let euler = simulate(&m, &r, &cfg, &m.home);
    assert!(euler.failure.is_none());
    assert!(euler.max_residual < 1e-10);
    assert!(euler
        .samples
        .last()
        .unwrap()
        .error
        .iter()
        .all(|e| e.abs() < 1e-2));
}

#[test]
fn decay_rate_of_exact_exponential() {
    let samples: Vec<mechgen_cli::sim::Sample> = (0..100)
        .map(|i| {
            let t = i as f64 * 0.01;
            mechgen_cli::sim::Sample {
                t,
                desired: vec![0.0],
                actual: vec![0.0],
                error: vec![0.3 * (-7.0 * t).exp()],
                q: vec![],
                u: vec![],
                residual: 0.0,
                sigma_min: 1.0,
                lambda: 0.0,
                damping: false,
                saturated: false,
                manipulability: 1.0,
                jcp_sigma_min: 1.0,
            }
        })
        .collect();
    assert!((decay_rate(&samples, 0, 0.0, 1.0, 0.0).unwrap() - 7.0).abs() < 1e-9);
}
