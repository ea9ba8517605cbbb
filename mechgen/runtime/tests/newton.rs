#![allow(clippy::needless_range_loop)]

use std::cell::RefCell;
use std::f64::consts::PI;

use mechgen_runtime::{
    reduced_jacobian, reduced_jacobian_lstsq, solve_closure, ClosureSolution, Matrix,
    PassiveJoints, SolveError, SolveOptions, MAX_BACKTRACKS,
};

/// Every passive joint of these closures is an angle; J_cp is one block.
fn all_revolute<const N: usize, const R: usize>() -> PassiveJoints<N, R> {
    PassiveJoints::revolute([true; N])
}

const L1: f64 = 1.0;
const L2: f64 = 0.7;

/// A 2-link planar closure: the tip of links L1, L2 (joint angles q) must meet the
/// point p: the intersection of the circles |x| = L1 and |x − p| = L2.
fn two_link(p: [f64; 2]) -> impl Fn(&[f64; 2]) -> ([f64; 2], Matrix<f64, 2, 2>) {
    move |q: &[f64; 2]| {
        let (s1, c1) = q[0].sin_cos();
        let (s12, c12) = (q[0] + q[1]).sin_cos();
        let c = [L1 * c1 + L2 * c12 - p[0], L1 * s1 + L2 * s12 - p[1]];
        let j = [
            [-L1 * s1 - L2 * s12, -L2 * s12],
            [L1 * c1 + L2 * c12, L2 * c12],
        ];
        (c, j)
    }
}

#[test]
fn two_link_converges_quadratically() {
    let p = [1.2, 0.5];
    let f = two_link(p);
    let history = RefCell::new(Vec::new());
    let sol = solve_closure(
        |q: &[f64; 2]| {
            let (c, j) = f(q);
            history
                .borrow_mut()
                .push((c[0] * c[0] + c[1] * c[1]).sqrt());
            (c, j)
        },
        &[0.2, 1.0],
        &all_revolute(),
        &SolveOptions::default(),
    )
    .unwrap();
    assert!(sol.residual <= 1e-12);
    let (c, _) = f(&sol.passive);
    assert!(c[0].abs() < 1e-12 && c[1].abs() < 1e-12);
    // Close to the solution, each full step squares the error.
    let h = history.borrow();
    assert!(sol.iterations >= 2 && sol.iterations <= 8, "{h:?}");
    let mut checked = 0;
    for w in h.windows(2) {
        if w[0] < 1e-2 && w[1] > 1e-14 {
            assert!(w[1] <= 10.0 * w[0] * w[0], "not quadratic: {h:?}");
            checked += 1;
        }
    }
    assert!(checked >= 1, "{h:?}");
    // The elbow angle has the law-of-cosines value.
    let d2 = p[0] * p[0] + p[1] * p[1];
    let cos_q2 = (d2 - L1 * L1 - L2 * L2) / (2.0 * L1 * L2);
    assert!((sol.passive[1].cos() - cos_q2).abs() < 1e-12);
}

#[test]
fn exact_warm_start_takes_no_step() {
    let q: [f64; 2] = [0.3, 0.9];
    let p = [
        L1 * q[0].cos() + L2 * (q[0] + q[1]).cos(),
        L1 * q[0].sin() + L2 * (q[0] + q[1]).sin(),
    ];
    let sol = solve_closure(two_link(p), &q, &all_revolute(), &SolveOptions::default()).unwrap();
    assert_eq!(sol.iterations, 0);
    assert_eq!(sol.passive, q);
}

#[test]
fn poor_warm_starts_do_not_diverge() {
    let p = [0.9, -0.8];
    let mut ok = 0;
    let mut total = 0;
    for i in 0..12 {
        for k in 0..12 {
            let q0 = [-PI + i as f64 * 0.5, -PI + k as f64 * 0.5 + 0.01];
            total += 1;
            // det J = L1 L2 sin q1 picks the elbow (the branch).
            let elbow = q0[1].sin().signum();
            match solve_closure(two_link(p), &q0, &all_revolute(), &SolveOptions::default()) {
                Ok(s) => {
                    assert!(s.residual <= 1e-12 && s.passive.iter().all(|v| v.is_finite()));
                    assert_eq!(s.passive[1].sin().signum(), elbow, "{q0:?} -> {s:?}");
                    for k in 0..2 {
                        assert!((s.passive[k] - q0[k]).abs() <= PI, "{q0:?} -> {s:?}");
                    }
                    ok += 1;
                }
                Err(SolveError::BranchChanged {
                    residual,
                    at_start,
                    at_solution,
                    ..
                }) => {
                    assert!(residual <= 1e-12);
                    assert!(at_start * at_solution <= 0.0);
                    assert_eq!(at_start.signum(), elbow);
                    ok += 1;
                }
                Err(SolveError::NonFinite) => panic!("finite problem gave NonFinite"),
                Err(_) => {}
            }
        }
    }
    assert!(ok * 10 >= total * 9, "only {ok} of {total} converged");
}

#[test]
fn the_other_elbow_is_reported_not_returned() {
    // The two solutions of the 2-link closure for p = (1.2, 0.5) are mirror
    // images about the line to p: q1 = ±acos((|p|² − L1² − L2²) / 2 L1 L2).
    let p = [1.2, 0.5];
    let d2 = p[0] * p[0] + p[1] * p[1];
    let q1 = ((d2 - L1 * L1 - L2 * L2) / (2.0 * L1 * L2)).acos();
    let q0 = |e: f64| p[1].atan2(p[0]) - (L2 * (e * q1).sin()).atan2(L1 + L2 * q1.cos());
    let up = [q0(1.0), q1];
    let down = [q0(-1.0), -q1];
    let solve =
        |w: &[f64; 2]| solve_closure(two_link(p), w, &all_revolute(), &SolveOptions::default());
    // Warm starts near each mode converge to it.
    let s = solve(&[up[0] + 0.1, up[1] - 0.1]).unwrap();
    assert!((s.passive[0] - up[0]).abs() < 1e-10 && (s.passive[1] - up[1]).abs() < 1e-10);
    let s = solve(&[down[0] - 0.1, down[1] + 0.1]).unwrap();
    assert!((s.passive[0] - down[0]).abs() < 1e-10 && (s.passive[1] - down[1]).abs() < 1e-10);
    // Warm starts over the whole torus: every success keeps the warm start's
    // elbow (the sign of det J = L1 L2 sin q1), and some Newton paths end on
    // the other elbow, which must be reported.
    let mut reported = 0;
    for i in 0..30 {
        for k in 0..30 {
            let w = [-PI + 0.21 * i as f64, -PI + 0.21 * k as f64 + 0.005];
            match solve(&w) {
                Ok(s) => assert_eq!(
                    s.passive[1].sin().signum(),
                    w[1].sin().signum(),
                    "{w:?} -> {s:?}"
                ),
                Err(SolveError::BranchChanged {
                    at_start,
                    at_solution,
                    ..
                }) => {
                    assert_eq!(at_start.signum(), w[1].sin().signum());
                    assert!(at_start * at_solution < 0.0);
                    reported += 1;
                }
                Err(_) => {}
            }
        }
    }
    println!("{reported} of 900 warm starts crossed");
    assert!(reported > 0, "no warm start crossed the singularity");
}

#[test]
fn steps_are_clamped_and_angles_stay_within_pi() {
    // c(q) = sin(q) − 0.5 near q = 0.2 is nearly flat where cos q ≈ 0: the plain
    // Newton step from q = 1.5 is 28 rad (several turns). With the clamp every
    // evaluated point is within max_step · iterations and the result within π.
    let seen = RefCell::new(Vec::new());
    let f = |q: &[f64; 1]| {
        seen.borrow_mut().push(q[0]);
        ([q[0].sin() - 0.5], [[q[0].cos()]])
    };
    let opts = SolveOptions::default();
    let s = solve_closure(f, &[1.5], &PassiveJoints::revolute([true]), &opts).unwrap();
    assert!((s.passive[0] - PI / 6.0).abs() < 1e-12, "{s:?}");
    let seen = seen.borrow();
    for w in seen.windows(2) {
        assert!((w[1] - w[0]).abs() <= opts.max_step + 1e-15, "{seen:?}");
    }
    // Without the clamp the first step goes far; the result is still wrapped
    // to within π of the warm start, and for a prismatic joint it is not.
    let free = SolveOptions {
        max_step: f64::INFINITY,
        ..opts
    };
    let r = solve_closure(
        |q: &[f64; 1]| ([q[0].sin() - 0.5], [[q[0].cos()]]),
        &[1.5],
        &PassiveJoints::revolute([true]),
        &free,
    );
    if let Ok(s) = r {
        assert!((s.passive[0] - 1.5).abs() <= PI, "{s:?}");
    }
    let lin = solve_closure(
        |q: &[f64; 1]| ([q[0] - 10.0], [[1.0]]),
        &[0.0],
        &PassiveJoints::revolute([false]),
        &free,
    )
    .unwrap();
    assert_eq!(lin.passive[0], 10.0);
    let lin = solve_closure(
        |q: &[f64; 1]| ([q[0] - 10.0], [[1.0]]),
        &[0.0],
        &PassiveJoints::revolute([false]),
        &opts,
    )
    .unwrap();
    assert!(
        (lin.passive[0] - 10.0).abs() < 1e-12 && lin.iterations == 20,
        "{lin:?}"
    );
}

#[test]
fn four_bar_mirror_warm_start_is_reported() {
    // The four-bar at θ1 = 1.5: home's mode (exact values below) and its mirror
    // about the line B1 B2... reached from a warm start on the other side of the
    // actuator singularity: det J_cp has the other sign there.
    let t1 = 1.5;
    let f = |p: &[f64; 3]| {
        let (c, _, j) = four_bar_jacobians(t1, p);
        (c, j)
    };
    let home = [1.8141419408849881, 5.056159829956427, 4.742017889071439];
    let (_, _, j_home) = four_bar_jacobians(t1, &home);
    let mut found_other = 0;
    for i in 0..24 {
        for k in 0..24 {
            let w = [i as f64 * PI / 12.0, k as f64 * PI / 12.0, home[2]];
            let (_, _, jw) = four_bar_jacobians(t1, &w);
            let same_start = mechgen_runtime::same_branch(&j_home, &jw, &all_revolute()).is_ok();
            match solve_closure(f, &w, &all_revolute(), &SolveOptions::default()) {
                Ok(s) => {
                    let (_, _, js) = four_bar_jacobians(t1, &s.passive);
                    assert!(
                        mechgen_runtime::same_branch(&jw, &js, &all_revolute()).is_ok(),
                        "{w:?} -> {s:?}"
                    );
                    let home_mode = (0..3).all(|k| (wrap(s.passive[k]) - home[k]).abs() < 1e-9);
                    assert_eq!(home_mode, same_start, "{w:?} -> {s:?}");
                    if !home_mode {
                        found_other += 1;
                    }
                }
                Err(SolveError::BranchChanged {
                    at_start,
                    at_solution,
                    ..
                }) => {
                    assert!(at_start * at_solution < 0.0)
                }
                Err(_) => {}
            }
        }
    }
    // Warm starts on the mirror side converge to the mirror mode, never to home's.
    assert!(found_other > 0);
}

#[test]
fn nan_warm_start_is_non_finite() {
    let r = solve_closure(
        two_link([1.0, 0.5]),
        &[f64::NAN, 0.0],
        &all_revolute(),
        &SolveOptions::default(),
    );
    assert_eq!(r, Err(SolveError::NonFinite));
    let r = solve_closure(
        two_link([1.0, 0.5]),
        &[0.0, f64::INFINITY],
        &all_revolute(),
        &SolveOptions::default(),
    );
    assert_eq!(r, Err(SolveError::NonFinite));
    // A residual that is NaN (e.g. a NaN active joint inside the closure).
    let r = solve_closure(
        |_: &[f64; 2]| ([f64::NAN, 0.0], [[1.0, 0.0], [0.0, 1.0]]),
        &[0.0, 0.0],
        &all_revolute(),
        &SolveOptions::default(),
    );
    assert_eq!(r, Err(SolveError::NonFinite));
    // A NaN Jacobian.
    let r = solve_closure(
        |q: &[f64; 2]| ([q[0] - 1.0, q[1]], [[f64::NAN, 0.0], [0.0, 1.0]]),
        &[0.0, 0.0],
        &all_revolute(),
        &SolveOptions::default(),
    );
    assert_eq!(r, Err(SolveError::NonFinite));
}

#[test]
fn unreachable_target_fails_in_bounded_time() {
    // |p| = 3 > L1 + L2: the circles do not meet.
    let f = two_link([3.0, 0.0]);
    let calls = RefCell::new(0u32);
    let opts = SolveOptions::default();
    let r = solve_closure(
        |q: &[f64; 2]| {
            *calls.borrow_mut() += 1;
            f(q)
        },
        &[0.4, 0.4],
        &all_revolute(),
        &opts,
    );
    match r {
        Err(SolveError::NoConvergence { residual, .. }) => {
            // Never below the true minimum distance |p| − L1 − L2.
            assert!(
                (3.0 - L1 - L2 - 1e-12..2.0).contains(&residual),
                "{residual}"
            )
        }
        Err(SolveError::Singular { .. }) => {}
        other => panic!("expected failure, got {other:?}"),
    }
    assert!(*calls.borrow() <= opts.max_iterations * (MAX_BACKTRACKS + 1) + 1);
}

#[test]
fn singular_jacobian_is_reported() {
    // c(q) = [q0² + q1² + 1, 0]: never zero, and J is rank 1 everywhere.
    let r = solve_closure(
        |q: &[f64; 2]| {
            (
                [q[0] * q[0] + q[1] * q[1] + 1.0, 0.0],
                [[2.0 * q[0], 2.0 * q[1]], [0.0, 0.0]],
            )
        },
        &[0.5, 0.5],
        &all_revolute(),
        &SolveOptions::default(),
    );
    assert!(
        matches!(
            r,
            Err(SolveError::Singular {
                iteration: 0,
                pivot: 1,
                ..
            })
        ),
        "{r:?}"
    );
}

#[test]
fn iteration_limit() {
    let opts = SolveOptions {
        max_iterations: 0,
        tolerance: 1e-12,
        ..Default::default()
    };
    let r = solve_closure(two_link([1.2, 0.5]), &[0.2, 1.0], &all_revolute(), &opts);
    assert!(matches!(
        r,
        Err(SolveError::NoConvergence { iterations: 0, .. })
    ));
    let opts = SolveOptions {
        max_iterations: 2,
        tolerance: 1e-12,
        ..Default::default()
    };
    let r = solve_closure(two_link([1.2, 0.5]), &[0.2, 1.0], &all_revolute(), &opts);
    assert!(
        matches!(r, Err(SolveError::NoConvergence { iterations: 2, .. })),
        "{r:?}"
    );
    // NaN tolerance: never satisfied, still bounded.
    let opts = SolveOptions {
        max_iterations: 5,
        tolerance: f64::NAN,
        ..Default::default()
    };
    assert!(solve_closure(two_link([1.2, 0.5]), &[0.2, 1.0], &all_revolute(), &opts).is_err());
}

#[test]
fn gauss_newton_consistent_and_inconsistent() {
    // Three residuals in two unknowns: the 2-link closure plus the (redundant) law of
    // cosines; consistent, so Gauss–Newton converges quadratically to c = 0.
    let p = [1.2, 0.5];
    let d2 = p[0] * p[0] + p[1] * p[1];
    let g = move |q: &[f64; 2], extra: f64| {
        let (c2, j2) = two_link(p)(q);
        let c = [
            c2[0],
            c2[1],
            L1 * L2 * 2.0 * q[1].cos() + L1 * L1 + L2 * L2 - d2 + extra,
        ];
        let j = [j2[0], j2[1], [0.0, -2.0 * L1 * L2 * q[1].sin()]];
        (c, j)
    };
    let sol: ClosureSolution<f64, 2> = solve_closure(
        |q: &[f64; 2]| g(q, 0.0),
        &[0.2, 1.0],
        &all_revolute(),
        &SolveOptions::default(),
    )
    .unwrap();
    assert!(sol.residual <= 1e-12 && sol.iterations <= 10);
    // Inconsistent (the third equation is off by 0.1): stops at the least-squares
    // point with NoConvergence, long before the iteration limit.
    let r = solve_closure(
        |q: &[f64; 2]| g(q, 0.1),
        &[0.2, 1.0],
        &all_revolute(),
        &SolveOptions::default(),
    );
    match r {
        Err(SolveError::NoConvergence { residual, .. }) => assert!(residual > 1e-3),
        other => panic!("{other:?}"),
    }
}

#[test]
fn no_passive_joints_only_evaluates() {
    let r = solve_closure(
        |_: &[f64; 0]| ([0.0, 0.0, 0.0], [[]; 3]),
        &[],
        &all_revolute(),
        &SolveOptions::default(),
    );
    assert_eq!(
        r,
        Ok(ClosureSolution {
            passive: [],
            residual: 0.0,
            iterations: 0
        })
    );
    let r = solve_closure(
        |_: &[f64; 0]| ([3.0, 4.0], [[]; 2]),
        &[],
        &all_revolute(),
        &SolveOptions::default(),
    );
    assert_eq!(
        r,
        Err(SolveError::NoConvergence {
            residual: 5.0,
            iterations: 0
        })
    );
}

#[test]
fn f32_two_link() {
    let p = [1.2f32, 0.5];
    let f = |q: &[f32; 2]| {
        let (s1, c1) = q[0].sin_cos();
        let (s12, c12) = (q[0] + q[1]).sin_cos();
        let (l1, l2) = (L1 as f32, L2 as f32);
        (
            [l1 * c1 + l2 * c12 - p[0], l1 * s1 + l2 * s12 - p[1]],
            [
                [-l1 * s1 - l2 * s12, -l2 * s12],
                [l1 * c1 + l2 * c12, l2 * c12],
            ],
        )
    };
    let sol = solve_closure(f, &[0.2f32, 1.0], &all_revolute(), &SolveOptions::default()).unwrap();
    assert!(sol.residual <= 1e-5);
    assert_eq!(SolveOptions::<f32>::default().tolerance, 1e-5);
    assert_eq!(SolveOptions::<f64>::default().max_iterations, 50);
}

// The four-bar linkage of paper-mechanisms.md §1: θ1 active, θ2, θ3, θ4 passive,
// closure = full pose at E (r = 3).
const FB: (f64, f64, f64, f64, f64) = (1.0, 1.2, 1.4, 0.6, 1.4);

fn four_bar_jacobians(t1: f64, p: &[f64; 3]) -> ([f64; 3], Matrix<f64, 3, 1>, Matrix<f64, 3, 3>) {
    let (l0, l1, l2, l3, l4) = FB;
    let (t2, t3, t4) = (p[0], p[1], p[2]);
    let (s1, c1) = t1.sin_cos();
    let (s13, c13) = (t1 + t3).sin_cos();
    let (s2, c2) = t2.sin_cos();
    let (s24, c24) = (t2 + t4).sin_cos();
    let e1 = [
        -l0 / 2.0 + l1 * c1 + (l3 + l4) * c13,
        l1 * s1 + (l3 + l4) * s13,
    ];
    let e2 = [l0 / 2.0 + l2 * c2 + l4 * c24, l2 * s2 + l4 * s24];
    let c = [e1[0] - e2[0], e1[1] - e2[1], (t1 + t3) - (t2 + t4)];
    let j_ca = [
        [-l1 * s1 - (l3 + l4) * s13],
        [l1 * c1 + (l3 + l4) * c13],
        [1.0],
    ];
    let j_cp = [
        [l2 * s2 + l4 * s24, -(l3 + l4) * s13, l4 * s24],
        [-l2 * c2 - l4 * c24, (l3 + l4) * c13, -l4 * c24],
        [-1.0, 1.0, -1.0],
    ];
    (c, j_ca, j_cp)
}

fn wrap(a: f64) -> f64 {
    a.rem_euclid(2.0 * PI)
}

#[test]
fn four_bar_matches_the_spec() {
    let t1 = 1.5;
    let sol = solve_closure(
        |p: &[f64; 3]| {
            let (c, _, j) = four_bar_jacobians(t1, p);
            (c, j)
        },
        &[1.7, 5.0, 4.8],
        &all_revolute(),
        &SolveOptions::default(),
    )
    .unwrap();
    // The spec's 5-digit values (θ2 = 1.81408, θ3 = 5.05617, θ4 = 4.74197,
    // φ = 6.55617) are off by up to 6e-5; the values below come from an independent
    // computation (bisection on |J4 − B2| = l2 over φ, in Python), and agree with
    // the spec's to 1e-4.
    let spec = [1.81408, 5.05617, 4.74197];
    let exact = [1.8141419408849881, 5.056159829956427, 4.742017889071439];
    for k in 0..3 {
        assert!(
            (wrap(sol.passive[k]) - exact[k]).abs() < 1e-12,
            "{:?}",
            sol.passive
        );
        assert!(
            (wrap(sol.passive[k]) - spec[k]).abs() < 1e-4,
            "{:?}",
            sol.passive
        );
    }
    assert!((t1 + wrap(sol.passive[1]) - 6.556159829956427).abs() < 1e-12);

    // J̄ = dφ/dθ1 (eq. 8) against a central difference of the solved closure.
    let (_, j_ca, j_cp) = four_bar_jacobians(t1, &sol.passive);
    let j_ma = [[1.0]];
    let j_mp = [[0.0, 1.0, 0.0]];
    let jbar = reduced_jacobian(&j_ca, &j_cp, &j_ma, &j_mp).unwrap();
    let phi = |t: f64| {
        let s = solve_closure(
            |p: &[f64; 3]| {
                let (c, _, j) = four_bar_jacobians(t, p);
                (c, j)
            },
            &sol.passive,
            &all_revolute(),
            &SolveOptions::default(),
        )
        .unwrap();
        t + s.passive[1]
    };
    let h = 1e-6;
    let fd = (phi(t1 + h) - phi(t1 - h)) / (2.0 * h);
    assert!((jbar[0][0] - fd).abs() < 1e-7, "{} vs {fd}", jbar[0][0]);

    // The general form agrees when n_p = r (K = 0).
    let (jbar2, c) =
        reduced_jacobian_lstsq::<f64, 1, 1, 3, 3, 0>(&j_ca, &j_cp, &j_ma, &j_mp).unwrap();
    assert!((jbar2[0][0] - jbar[0][0]).abs() < 1e-12);
    assert_eq!(c.len(), 0);
}

#[test]
fn four_bar_toggle_is_singular() {
    // At the toggle θ1 = 0.722734 J_cp loses rank; slightly beyond it the closure has
    // no solution. The solver must fail cleanly (no hang, no NaN).
    let r = solve_closure(
        |p: &[f64; 3]| {
            let (c, _, j) = four_bar_jacobians(0.6, p);
            (c, j)
        },
        &[1.8, 5.0, 4.7],
        &all_revolute(),
        &SolveOptions::default(),
    );
    assert!(
        matches!(
            r,
            Err(SolveError::NoConvergence { .. }) | Err(SolveError::Singular { .. })
        ),
        "{r:?}"
    );
}

#[test]
fn rigid_grasp_reduced_jacobian_is_identity_map() {
    // n_p = 0: J̄ = J_ma and C = J_ca (paper-mechanisms.md, rigid grasp).
    let j_ca = [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]];
    let j_ma = [[7.0, 8.0]];
    let j_cp: Matrix<f64, 3, 0> = [[], [], []];
    let j_mp: Matrix<f64, 1, 0> = [[]];
    let (jbar, c) =
        reduced_jacobian_lstsq::<f64, 1, 2, 0, 3, 3>(&j_ca, &j_cp, &j_ma, &j_mp).unwrap();
    assert_eq!(jbar, j_ma);
    assert_eq!(c, j_ca);
}

#[test]
fn two_loops_flipping_together_are_seen_per_block() {
    // Two independent 2-link loops (rows 0-1: joints 0-1, rows 2-3: joints 2-3).
    // Both elbows flipped: det J_cp = det J1 det J2 keeps its sign, but each
    // block's changes.
    let j = |e: f64| -> Matrix<f64, 2, 2> { two_link([1.2, 0.5])(&[0.3, e]).1 };
    let stack = |a: Matrix<f64, 2, 2>, b: Matrix<f64, 2, 2>| -> Matrix<f64, 4, 4> {
        let mut m = [[0.0; 4]; 4];
        for i in 0..2 {
            for k in 0..2 {
                m[i][k] = a[i][k];
                m[i + 2][k + 2] = b[i][k];
            }
        }
        m
    };
    let (up, down) = (stack(j(1.0), j(1.0)), stack(j(-1.0), j(-1.0)));
    let one = PassiveJoints::<4, 4>::revolute([true; 4]);
    assert!(mechgen_runtime::same_branch(&up, &down, &one).is_ok());
    let two = PassiveJoints {
        revolute: [true; 4],
        column_block: [0, 0, 1, 1],
        row_block: [0, 0, 1, 1],
    };
    match mechgen_runtime::same_branch(&up, &down, &two) {
        Err((0, a, b)) => assert!(a * b < 0.0),
        other => panic!("{other:?}"),
    }
    assert!(mechgen_runtime::same_branch(&up, &up, &two).is_ok());
    // Only the second loop flipped: block 1.
    let half = stack(j(1.0), j(-1.0));
    assert!(matches!(
        mechgen_runtime::same_branch(&up, &half, &two),
        Err((1, ..))
    ));
}

/// The slice core on the 2-link closure of `p`: `theta` in, the result and
/// `theta` (solution or best iterate) out, with a dense LU step.
fn two_link_by_slices(
    p: [f64; 2],
    theta: &mut [f64],
    reference: mechgen_runtime::Reference<'_, f64>,
) -> Result<mechgen_runtime::SliceSolution<f64>, SolveError<f64>> {
    let f = two_link(p);
    let evaluate = |q: &[f64], c: &mut [f64], j: &mut [f64]| {
        let (ci, ji) = f(&[q[0], q[1]]);
        c.copy_from_slice(&ci);
        j.copy_from_slice(ji.as_flattened());
    };
    let step = |j: &[f64], c: &[f64], delta: &mut [f64]| {
        let mut a = j.to_vec();
        for (d, &ci) in delta.iter_mut().zip(c) {
            *d = -ci;
        }
        mechgen_runtime::lu_solve_slice(&mut a, delta, 2, 1)
    };
    let [mut c, mut tc, mut trial, mut delta, mut warm] = [[0.0; 2]; 5];
    let [mut j, mut jr, mut tj, mut square] = [[0.0; 4]; 4];
    let passive = all_revolute::<2, 2>();
    mechgen_runtime::solve_closure_slice(
        evaluate,
        step,
        theta,
        2,
        2,
        passive.slices(),
        reference,
        &SolveOptions::default(),
        mechgen_runtime::NewtonWork {
            residual: &mut c,
            jacobian: &mut j,
            reference: &mut jr,
            trial: &mut trial,
            trial_residual: &mut tc,
            trial_jacobian: &mut tj,
            step: &mut delta,
            warm_start: &mut warm,
            square: &mut square,
        },
    )
}

#[test]
fn slice_core_is_the_const_generic_solver() {
    // The same iterates, bit for bit, from warm starts over the torus: the
    // const-generic solve is the slice core at fixed sizes.
    let p = [1.2, 0.5];
    let mut compared = [0; 2];
    for i in 0..12 {
        for k in 0..12 {
            let w = [-PI + 0.52 * i as f64, -PI + 0.52 * k as f64 + 0.005];
            let by_arrays = solve_closure(two_link(p), &w, &all_revolute(), &Default::default());
            let mut theta = w;
            let by_slices =
                two_link_by_slices(p, &mut theta, mechgen_runtime::Reference::WarmStart);
            match (by_arrays, by_slices) {
                (Ok(a), Ok(s)) => {
                    assert_eq!(a.passive, theta, "{w:?}");
                    assert_eq!((a.residual, a.iterations), (s.residual, s.iterations));
                    compared[0] += 1;
                }
                (Err(a), Err(s)) => {
                    assert_eq!(a, s, "{w:?}");
                    compared[1] += 1;
                }
                (a, s) => panic!("{w:?}: arrays {a:?}, slices {s:?}"),
            }
        }
    }
    assert!(compared[0] > 0 && compared[1] > 0, "{compared:?}");
}

#[test]
fn given_reference_is_checked_without_a_step() {
    // Warm start exactly on the elbow-up solution: no step is taken, yet a
    // given reference J_cp on the elbow-down mode is another mode.
    let q: [f64; 2] = [0.3, 0.9];
    let p = [
        L1 * q[0].cos() + L2 * (q[0] + q[1]).cos(),
        L1 * q[0].sin() + L2 * (q[0] + q[1]).sin(),
    ];
    let mut theta = q;
    let own = two_link_by_slices(p, &mut theta, mechgen_runtime::Reference::WarmStart);
    assert_eq!(own.map(|s| s.iterations), Ok(0));
    let (_, mirror) = two_link(p)(&[0.3, -0.9]);
    let mirror = mirror.as_flattened();
    match two_link_by_slices(p, &mut theta, mechgen_runtime::Reference::Given(mirror)) {
        Err(SolveError::BranchChanged {
            iterations,
            at_start,
            at_solution,
            ..
        }) => {
            assert_eq!(iterations, 0);
            assert!(at_start * at_solution < 0.0, "{at_start} {at_solution}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(theta, q);
}

#[test]
fn slice_core_refuses_wrong_lengths() {
    let mut short = [0.3];
    assert_eq!(
        two_link_by_slices(
            [1.2, 0.5],
            &mut short,
            mechgen_runtime::Reference::WarmStart
        ),
        Err(SolveError::NonFinite)
    );
    let mut theta = [0.3, 0.9];
    assert_eq!(
        two_link_by_slices(
            [1.2, 0.5],
            &mut theta,
            mechgen_runtime::Reference::Given(&[1.0])
        ),
        Err(SolveError::NonFinite)
    );
}

#[test]
fn block_invariants_are_the_determinants_of_the_gathered_blocks() {
    // J_cp of two interleaved loops (block 0: rows 0, 2, 4 and columns 1, 3, 4;
    // block 1: rows 1, 3 and columns 0, 2), block lower triangular after the
    // permutation: entries outside the blocks (row 1, column 4) do not count.
    let start: Matrix<f64, 5, 5> = [
        [0.0, 2.0, 0.0, -1.0, 0.5],
        [3.0, 0.0, 1.0, 0.0, 7.0],
        [0.0, 1.0, 0.0, 4.0, -2.0],
        [-1.0, 0.0, 2.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 1.0, 3.0],
    ];
    let mut end = start;
    end[1][0] = -3.0; // block 1's det 7 -> -5: only block 1 changes sign
    let passive = PassiveJoints {
        revolute: [false; 5],
        column_block: [1, 0, 1, 0, 0],
        row_block: [0, 1, 0, 1, 0],
    };
    let det3 = |m: &Matrix<f64, 5, 5>| {
        let b = [
            [m[0][1], m[0][3], m[0][4]],
            [m[2][1], m[2][3], m[2][4]],
            [m[4][1], m[4][3], m[4][4]],
        ];
        mechgen_runtime::determinant(&b)
    };
    let det2 = |m: &Matrix<f64, 5, 5>| m[1][0] * m[3][2] - m[1][2] * m[3][0];
    assert_eq!(det2(&start), 7.0);
    assert_eq!(det2(&end), -5.0);
    assert!(det3(&start) > 0.0 && det3(&end) == det3(&start));
    match mechgen_runtime::same_branch(&start, &end, &passive) {
        Err((1, a, b)) => {
            assert!((a - det2(&start)).abs() < 1e-12, "{a}");
            assert!((b - det2(&end)).abs() < 1e-12, "{b}");
        }
        other => panic!("{other:?}"),
    }
    let mut flipped = start;
    flipped[0][1] = -flipped[0][1];
    flipped[2][1] = -flipped[2][1];
    flipped[4][1] = -flipped[4][1];
    match mechgen_runtime::same_branch(&start, &flipped, &passive) {
        Err((0, a, b)) => {
            assert_eq!(a, det3(&start));
            assert_eq!(b, det3(&flipped));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_finite_matrices_fail_the_branch_test() {
    // A NaN where elimination by sparsity would not look (row 1 has a zero in
    // the pivot column): the public test still sees it.
    let good: Matrix<f64, 2, 2> = [[2.0, 0.0], [0.0, 1.0]];
    let bad: Matrix<f64, 2, 2> = [[2.0, f64::NAN], [0.0, 1.0]];
    let one = PassiveJoints::<2, 2>::revolute([true; 2]);
    assert!(mechgen_runtime::same_branch(&good, &good, &one).is_ok());
    match mechgen_runtime::same_branch(&good, &bad, &one) {
        Err((0, a, b)) => assert!(a == 2.0 && b.is_nan(), "{a} {b}"),
        other => panic!("{other:?}"),
    }
    let bad_below: Matrix<f64, 2, 2> = [[2.0, 1.0], [0.0, f64::NAN]];
    assert!(mechgen_runtime::same_branch(&bad_below, &good, &one).is_err());
}
