//! ū of eq. (61) for the obstacle distance and the joint-limit measure, on the
//! redundant contacts variant of the cooperating arms (two degrees of
//! redundancy): the null-space motion improves the objective, the task is kept.

use mechgen_cli::sim::{simulate, ControlConfig, Method, Reference, SimConfig, SimModel};

fn load(text: &str, tag: &str) -> SimModel {
    let dir = std::env::temp_dir().join(format!("mechgen-objectives-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("coop.yaml");
    std::fs::write(&p, text).unwrap();
    SimModel::load(&p).unwrap()
}

fn coop_text() -> String {
    mechgen_test_support::yaml_source("coop_arms_contacts")
}

fn run(m: &SimModel, cfg: &SimConfig) -> mechgen_cli::sim::Run {
    let r = Reference::hold(true, &m.pose(&m.home));
    let run = simulate(m, &r, cfg, &m.home);
    assert!(run.failure.is_none(), "{:?}", run.failure);
    run
}

#[test]
fn obstacle_distance_gradient_moves_away() {
    let m = load(&coop_text(), "obstacle");
    // An obstacle point near arm 1's elbow at home.
    let elbow = m.structure_points(&m.home)[0][1];
    let obstacle = [elbow[0] + 0.15, elbow[1] - 0.1, 0.0];
    let mut cfg = SimConfig {
        dt: 5e-3,
        duration: 1.0,
        method: Method::Rk4,
        control: ControlConfig::new(vec![50.0, 50.0, 1.0]),
    };
    cfg.control.objectives.obstacle_points = vec![obstacle];
    let dist = |q: &[f64]| -> f64 {
        m.structure_points(q)
            .iter()
            .flatten()
            .map(|p| ((p[0] - obstacle[0]).powi(2) + (p[1] - obstacle[1]).powi(2)).sqrt())
            .fold(f64::INFINITY, f64::min)
    };
    let d0 = dist(&m.home);
    cfg.control.objectives.obstacles = 10.0;
    let r = run(&m, &cfg);
    let d1 = dist(&r.samples.last().unwrap().q);
    println!("distance to the obstacle: start {d0}, after 1 s with ū = ∇d: {d1}");
    assert!(d1 > d0 + 0.01, "{d1} vs {d0}");
    let e = r
        .samples
        .last()
        .unwrap()
        .error
        .iter()
        .fold(0.0f64, |a, e| a.max(e.abs()));
    assert!(e < 1e-6, "the task must be held: {e}");
    assert!(r.max_residual < 1e-10);
}

#[test]
fn joint_limit_gradient_centres_the_joints() {
    // The same file with limits on q12 and q22, home off-centre.
    let text = coop_text()
        .replace(
            "q12: { type: revolute, actuated: true, home: -1.7877726 }",
            "q12: { type: revolute, actuated: true, home: -1.7877726, limits: [-2.0, 0.0] }",
        )
        .replace(
            "q22: { type: revolute, actuated: true, home: 1.4404273 }",
            "q22: { type: revolute, actuated: true, home: 1.4404273, limits: [0.0, 2.0] }",
        );
    let m = load(&text, "limits");
    assert!(m.lo.iter().any(|l| l.is_finite()));
    let measure = |q: &[f64]| -> f64 {
        let qa = m.active_of(q);
        let mut g = vec![0.0; qa.len()];
        mechgen_runtime::control::objective::joint_limit_measure(&qa, &m.lo, &m.hi, &mut g)
    };
    let mut cfg = SimConfig {
        dt: 5e-3,
        duration: 1.0,
        method: Method::Rk4,
        control: ControlConfig::new(vec![50.0, 50.0, 1.0]),
    };
    cfg.control.objectives.joint_limits = 20.0;
    let r = run(&m, &cfg);
    let (f0, f1) = (measure(&m.home), measure(&r.samples.last().unwrap().q));
    println!("joint-limit measure: start {f0}, after 1 s: {f1}");
    assert!(f1 > f0, "{f1} vs {f0}");
    for s in &r.samples {
        for (k, &i) in m.ev.active.iter().enumerate() {
            assert!(s.q[i] >= m.lo[k] - 1e-12 && s.q[i] <= m.hi[k] + 1e-12);
        }
    }
    let e = r
        .samples
        .last()
        .unwrap()
        .error
        .iter()
        .fold(0.0f64, |a, e| a.max(e.abs()));
    assert!(e < 1e-6, "{e}");
}
