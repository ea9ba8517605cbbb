//! The const-generic control step over generated code (`mechanisms`), in f32
//! and f64: the embedded back end of the same slice core.

use mechanisms::four_bar::Model as FourBar;
use mechgen_runtime::control::{euler_step, Controller};
use mechgen_runtime::{Mechanism, Pose2, SolveOptions};

#[test]
fn four_bar_f32_generic_step_runs() {
    let m = FourBar;
    let mut q: [f32; 4] = <FourBar as Mechanism<f32, 4, 1, 3, 3, 3, 1>>::home(&m);
    let c = Controller::<f32, 1>::new([50.0]);
    let desired = Pose2 {
        x: 0.0f32,
        y: 0.0,
        phi: 6.7,
    };
    let opts = SolveOptions::default();
    let e0 = {
        let out = c.step(&m, &q, &desired, &[0.0], &[]).expect("rates");
        out.error[0]
    };
    let dt = 1e-3f32;
    for _ in 0..100 {
        let out = c.step(&m, &q, &desired, &[0.0], &[]).expect("rates");
        assert!(out.rates[0].is_finite() && out.status.ok);
        let (next, _) = euler_step(&m, &q, &out.rates, dt, &opts).expect("closes");
        q = next;
    }
    let e = c.step(&m, &q, &desired, &[0.0], &[]).unwrap().error[0];
    // Euler of ė = −50 e: (1 − 0.05)^100 ≈ 5.9e-3.
    let ratio = e / e0;
    println!("f32: e0 {e0}, e(0.1 s) {e}, ratio {ratio}");
    assert!((ratio - 0.95f32.powi(100)).abs() < 2e-3, "{ratio}");
}

#[test]
fn four_bar_f64_generic_matches_interpreter() {
    let m = FourBar;
    let q: [f64; 4] = <FourBar as Mechanism<f64, 4, 1, 3, 3, 3, 1>>::home(&m);
    let c = Controller::<f64, 1>::new([50.0]);
    let desired = Pose2 {
        x: 0.0,
        y: 0.0,
        phi: 6.7,
    };
    let out = c.step(&m, &q, &desired, &[0.1], &[]).unwrap();
    // The interpreter back end, same law, same numbers.
    let path = mechgen_test_support::yaml_path("four_bar");
    let sim = mechgen_cli::sim::SimModel::load(&path).unwrap();
    let cfg = mechgen_cli::sim::ControlConfig::new(vec![50.0]);
    let o = sim.control(&cfg, &q, &[0.0, 0.0, 6.7], &[0.1]).unwrap();
    println!("generated {} interpreter {}", out.rates[0], o.u[0]);
    assert!((out.rates[0] - o.u[0]).abs() < 1e-9 * o.u[0].abs().max(1.0));
}

#[test]
fn coop_contacts_generic_redundant_step() {
    use mechanisms::coop_arms_contacts::Model as Coop;
    let m = Coop;
    let q: [f64; 8] = <Coop as Mechanism<f64, 8, 6, 2, 3, 3, 3>>::home(&m);
    let mut c = Controller::<f64, 3>::new([50.0, 50.0, 1.0]);
    c.objectives.manipulability = 1.0;
    let p = <Coop as Mechanism<f64, 8, 6, 2, 3, 3, 3>>::task_pose(&m, &q);
    let desired = Pose2 {
        x: p.x + 0.01,
        y: p.y,
        phi: p.phi,
    };
    let out = c.step(&m, &q, &desired, &[0.0; 3], &[]).unwrap();
    assert_eq!(out.status.constraint_rank, 1);
    // C u = 0 and J̄ u = K e.
    let cm = <Coop as Mechanism<f64, 8, 6, 2, 3, 3, 3>>::consistency(&m, &q).unwrap();
    let jb = <Coop as Mechanism<f64, 8, 6, 2, 3, 3, 3>>::reduced_jacobian(&m, &q).unwrap();
    for row in &cm {
        let v: f64 = row.iter().zip(&out.rates).map(|(a, b)| a * b).sum();
        assert!(v.abs() < 1e-10, "C u = {v}");
    }
    let vx: f64 = jb[0].iter().zip(&out.rates).map(|(a, b)| a * b).sum();
    assert!((vx - 50.0 * 0.01).abs() < 1e-9, "{vx}");
    // The manipulability gradient (central differences through the generated
    // closure solve) moves the null space: the rates differ from ū = 0.
    c.objectives.manipulability = 0.0;
    let plain = c.step(&m, &q, &desired, &[0.0; 3], &[]).unwrap();
    let diff: f64 = plain
        .rates
        .iter()
        .zip(&out.rates)
        .map(|(a, b)| (a - b).abs())
        .sum();
    println!("null-space contribution |Δu|₁ = {diff:e}");
    assert!(diff > 1e-6);
    // The interpreter back end computes the same ū (to the finite-difference error).
    let path = mechgen_test_support::yaml_path("coop_arms_contacts");
    let sim = mechgen_cli::sim::SimModel::load(&path).unwrap();
    let mut cfg = mechgen_cli::sim::ControlConfig::new(vec![50.0, 50.0, 1.0]);
    cfg.objectives.manipulability = 1.0;
    let o = sim
        .control(&cfg, &q, &[desired.x, desired.y, desired.phi], &[0.0; 3])
        .unwrap();
    let gap: f64 =
        o.u.iter()
            .zip(&out.rates)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
    println!("generated vs interpreter, with ū: max |Δu| = {gap:e}");
    assert!(gap < 1e-4, "{gap}");
}
