//! The controller's warm-started σ_min (`Controller::step_warm`,
//! `mechgen_runtime::control::sigma`) over generated code, along trajectories
//! that approach a singularity: the Panda toward the elbow stretch (q4 → 0,
//! σ_min(J̄_task) → 0) and the four-bar toward its crank limit (θ1 → 0.7227,
//! where J_cp becomes singular). At every step σ_min is checked against the
//! runtime's SVD and the rates against an independent dense damped
//! least-squares solve (nalgebra, with λ from the SVD's σ_min and the damping
//! rule); the fallback to the full decomposition is counted: once, at the
//! first step.

use mechanisms::{four_bar, panda};
use mechgen_runtime::control::{damping_squared, Controller, SigmaWarm};
use mechgen_runtime::{singular_values, Posture};
use nalgebra::{DMatrix, DVector};

/// u = Jᵀ (J Jᵀ + λ² I)⁻¹ rhs, λ² from σ_min by the damping rule.
fn dense_dls(j: &DMatrix<f64>, rhs: &DVector<f64>, sigma_min: f64) -> DVector<f64> {
    let lambda2 = damping_squared(sigma_min, &Default::default());
    let m = j * j.transpose() + DMatrix::identity(j.nrows(), j.nrows()) * lambda2;
    j.transpose() * m.lu().solve(rhs).expect("regular")
}

#[test]
fn panda_toward_the_elbow_stretch() {
    let model = panda::Model;
    let ctl = Controller::<f64, 6>::new([1.0; 6]);
    let mut warm = SigmaWarm::default();
    let at = |q4: f64| {
        let mut q = panda::HOME;
        q[3] = q4;
        q
    };
    let sigma_min = |q: &[f64; 7]| -> f64 {
        let sv: [f64; 6] = singular_values(&panda::reduced_jacobian(q).unwrap());
        sv[5]
    };
    // The stretch: the q4 of the smallest σ_min (the elbow has offsets, so
    // it is not at q4 = 0), by a scan and a golden-section refinement.
    let (mut lo, mut hi) = (-2.356, 0.5);
    let best = (0..=400)
        .map(|i| lo + (hi - lo) * i as f64 / 400.0)
        .min_by(|a, b| sigma_min(&at(*a)).total_cmp(&sigma_min(&at(*b))))
        .unwrap();
    (lo, hi) = (best - 0.01, best + 0.01);
    for _ in 0..80 {
        let (a, b) = (hi - 0.618 * (hi - lo), lo + 0.618 * (hi - lo));
        if sigma_min(&at(a)) < sigma_min(&at(b)) {
            hi = b;
        } else {
            lo = a;
        }
    }
    let stretch = 0.5 * (lo + hi);
    assert!(
        sigma_min(&at(stretch)) < 1e-6,
        "{stretch}: {}",
        sigma_min(&at(stretch))
    );
    let steps = 300;
    let mut damped = 0;
    for k in 0..=steps {
        // q4 from home (−2.356) to 1e-5 from the stretch, geometrically.
        let s = k as f64 / steps as f64;
        let gap = (-2.356 - stretch) * (1e-5f64 / (2.356 + stretch).abs()).powf(s);
        let q = at(stretch + gap);
        let mut desired = panda::task_pose(&panda::HOME);
        desired.position[0] += 0.05;
        let out = ctl
            .step_warm(&mut warm, &model, &q, &desired, &[0.0; 6], &[])
            .expect("rates");
        let jbar = panda::reduced_jacobian(&q).expect("no passive joints");
        let sv: [f64; 6] = singular_values(&jbar);
        let truth = sv[5];
        let st = out.status;
        // Through J Jᵀ the rounding is about cond²·ε.
        let rounding = 10.0 * (sv[0] / truth).powi(2) * f64::EPSILON;
        if st.damping {
            damped += 1;
            let r = (st.sigma_min - truth).abs() / truth;
            assert!(
                r <= rounding.max(1e-12),
                "step {k}: σ {} vs {truth} ({r:e})",
                st.sigma_min
            );
        } else if k > 0 {
            assert!(st.sigma_min >= truth * (1.0 - rounding), "step {k}");
        }
        let e = panda::task_pose(&q).error_to(&desired);
        let j = DMatrix::from_fn(6, 7, |r, c| jbar[r][c]);
        let u_ref = dense_dls(&j, &DVector::from_column_slice(&e), truth);
        let size = u_ref.amax().max(1.0);
        let diff = (0..7)
            .map(|i| (out.rates[i] - u_ref[i]).abs())
            .fold(0.0, f64::max)
            / size;
        assert!(diff <= 1e-9, "step {k}: {diff:e} (damped {})", st.damping);
    }
    println!("{:?}, damped steps {damped}", warm.counts);
    assert!(damped >= 20, "the elbow stretch was approached ({damped})");
    assert_eq!(warm.counts.fallbacks, 1, "{:?}", warm.counts);
    assert_eq!(warm.counts.estimates, steps as u32);
    assert!(
        warm.counts.iterations <= 2 * steps as u32,
        "{:?}",
        warm.counts
    );
}

#[test]
fn four_bar_toward_the_crank_limit() {
    let model = four_bar::Model;
    let ctl = Controller::<f64, 1>::new([50.0]);
    let mut warm = SigmaWarm::default();
    let mut passive = four_bar::split(&four_bar::HOME).1;
    let desired = mechgen_runtime::Pose2 {
        x: 0.0,
        y: 0.0,
        phi: 6.7,
    };
    let steps = 200;
    for k in 0..=steps {
        let s = k as f64 / steps as f64;
        // θ1 from 1.5 to 1e-4 above the toggle at 0.722734.
        let theta1 = 0.722734 + 1e-4 + (1.5 - 0.722734 - 1e-4) * (1.0 - s).powi(3);
        let sol =
            four_bar::solve_closure(&[theta1], &passive, &Default::default()).expect("closes");
        passive = sol.passive;
        let q = four_bar::joints(&[theta1], &passive);
        let out = ctl
            .step_warm(&mut warm, &model, &q, &desired, &[0.0], &[])
            .expect("rates");
        let jt = four_bar::reduced_jacobian(&q).expect("off the toggle")[2][0];
        let e = four_bar::task_pose(&q).error_to(&desired)[2];
        // 1×1: σ_min = |J̄_task|, u = K e / J̄_task (undamped: σ grows here).
        assert!(
            (out.status.sigma_min - jt.abs()).abs() <= 1e-12 * jt.abs(),
            "step {k}"
        );
        assert!(!out.status.damping);
        assert!((out.rates[0] - 50.0 * e / jt).abs() <= 1e-12 * (50.0 * e / jt).abs().max(1.0));
    }
    assert_eq!(warm.counts.fallbacks, 1, "{:?}", warm.counts);
    assert_eq!(warm.counts.estimates, steps as u32);
    assert_eq!(
        warm.counts.iterations, steps as u32,
        "1×1: certified at once"
    );
}
