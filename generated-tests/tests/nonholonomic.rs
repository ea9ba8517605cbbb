//! The generated modules of `mechanisms/mobile/` (paper Sec. 5): A Ã = 0 to
//! 1e-12, every function against the interpreter (1e-12), the model θ̇ = Ã u
//! against finite differences of a simulated motion, a control step of the
//! runtime's tracking law in f32 and f64 (their snapshots: tests/generated_source.rs).

use mechgen::mobile::{build, samples, values};
use mechgen::mobile::{parse_file, Parsed};
use mechgen::model::MobileRobot;
use mechgen_cli::sim::mobile::{simulate_mobile, MobileCase, MobileSim, PathShape};
use mechgen_runtime::control::tracking::point_tracking;

fn robot(name: &str) -> MobileRobot {
    let text = mechgen_test_support::yaml_source(&format!("mobile/{name}"));
    match parse_file(&format!("mechanisms/mobile/{name}.yaml"), &text)
        .unwrap_or_else(|d| panic!("{d}"))
    {
        Parsed::Mobile(r) => *r,
        Parsed::Mechanism(_) => panic!("{name}: not mobile"),
    }
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Runs `$body` with `g` the generated module of each robot.
macro_rules! each_robot {
    ($g:ident, $name:ident, $body:block) => {{
        {
            use mechanisms::car_like as $g;
            let $name = "car_like";
            $body
        }
        {
            use mechanisms::differential_drive as $g;
            let $name = "differential_drive";
            $body
        }
        {
            use mechanisms::mobile_manipulator as $g;
            let $name = "mobile_manipulator";
            $body
        }
        {
            use mechanisms::unicycle as $g;
            let $name = "unicycle";
            $body
        }
    }};
}

#[test]
fn generated_a_times_annihilator_vanishes() {
    each_robot!(g, name, {
        for q in samples(&robot(name), 300, 21) {
            let q: [f64; g::N] = q.try_into().unwrap();
            let a = g::pfaffian(&q);
            let at = g::annihilator(&q);
            let prod = mechgen_runtime::mat_mul(&a, &at);
            let worst = mechgen_runtime::max_abs(&prod);
            assert!(worst < 1e-12, "{name}: |A Ã| = {worst:e}");
        }
    });
}

#[test]
fn generated_functions_match_the_interpreter() {
    each_robot!(g, name, {
        let r = robot(name);
        let model = build(&r).expect("builds");
        let flat = |m: &[Vec<mechgen::ir::Id>]| m.iter().flatten().copied().collect::<Vec<_>>();
        for q in samples(&r, 50, 4) {
            let qa: [f64; g::N] = q.clone().try_into().unwrap();
            let cases: [(Vec<f64>, Vec<mechgen::ir::Id>); 7] = [
                (g::pfaffian(&qa).concat(), flat(&model.pfaffian)),
                (g::annihilator(&qa).concat(), flat(&model.annihilator)),
                (
                    g::wheel_speed_matrix(&qa).concat(),
                    flat(&model.wheel_speeds),
                ),
                (g::tracking_point(&qa).to_vec(), model.point.to_vec()),
                (
                    g::tracking_jacobian(&qa).concat(),
                    flat(&model.point_jacobian),
                ),
                (g::task_pose(&qa).to_vec(), model.task_pose.to_vec()),
                (g::task_jacobian(&qa).concat(), flat(&model.task_jacobian)),
            ];
            for (k, (gen, nodes)) in cases.iter().enumerate() {
                let want = values(&model.graph, nodes, &q);
                let d = max_diff(gen, &want);
                assert!(d < 1e-12, "{name}: output {k}: {d:e}");
            }
        }
        assert_eq!(g::N_INPUTS, model.n_inputs(), "{name}");
        assert_eq!(g::NAMES.to_vec(), r.names(), "{name}");
    });
}

#[test]
fn the_generated_model_agrees_with_finite_differences_of_simulated_motion() {
    // the interpreter's RK4 run of the tracking law; (θ(t+h) − θ(t−h)) / 2h
    // against the generated velocity(θ(t), u(t)) at the recorded samples
    each_robot!(g, name, {
        let sim = MobileSim::new(robot(name)).expect("model");
        let case = MobileCase {
            path: PathShape::FigureEight {
                size: 1.0,
                omega: 0.4,
            },
            gain: 1.0,
            offset: [-0.2, 0.1],
            duration: 1.0,
            dt: 2e-4,
        };
        let run = simulate_mobile(&sim, &case);
        assert!(run.failure.is_none(), "{name}: {:?}", run.failure);
        let h = case.dt;
        let mut worst = 0.0f64;
        for w in run.samples.windows(3).step_by(100) {
            let q: [f64; g::N] = w[1].q.clone().try_into().unwrap();
            let u: [f64; g::N_INPUTS] = w[1].u.clone().try_into().unwrap();
            let v = g::velocity(&q, &u);
            for (i, vi) in v.iter().enumerate() {
                let fd = (w[2].q[i] - w[0].q[i]) / (2.0 * h);
                worst = worst.max((fd - vi).abs() / (1.0 + vi.abs()));
            }
        }
        assert!(worst < 1e-5, "{name}: finite differences off by {worst:e}");
    });
}

#[test]
fn a_control_step_in_f32_and_f64() {
    // u = D⁺(ṗ_d + K e) with the generated D, then θ̇ = Ã u moves the point as asked
    each_robot!(g, name, {
        let q64 = g::home::<f64>();
        let d = g::tracking_jacobian(&q64);
        let p = g::tracking_point(&q64);
        let pd = [p[0] + 0.1, p[1] - 0.05];
        let u = point_tracking(&d, &p, &pd, &[0.2, 0.0], &[2.0, 2.0]).expect("D has rank 2");
        let pdot = mechgen_runtime::mat_vec(&d, &u);
        let want = [0.2 + 2.0 * 0.1, 2.0 * -0.05];
        assert!(max_diff(&pdot, &want) < 1e-12, "{name}: {pdot:?}");
        let q32 = g::home::<f32>();
        let u32 = point_tracking(
            &g::tracking_jacobian(&q32),
            &g::tracking_point(&q32),
            &[pd[0] as f32, pd[1] as f32],
            &[0.2, 0.0],
            &[2.0, 2.0],
        )
        .expect("f32");
        let u32: Vec<f64> = u32.iter().map(|&v| v as f64).collect();
        assert!(
            max_diff(&u32, &u) < 1e-5 * (1.0 + u.iter().fold(0.0, |a: f64, v| a.max(v.abs()))),
            "{name}"
        );
        let v32 = g::velocity(&q32, &[1.0f32; g::N_INPUTS]);
        let v64 = g::velocity(&q64, &[1.0f64; g::N_INPUTS]);
        let v32: Vec<f64> = v32.iter().map(|&v| v as f64).collect();
        assert!(max_diff(&v32, &v64) < 1e-6, "{name}: f32 velocity");
    });
}
