//! Every mechanism of `mechanisms/`, at seeded configurations over its
//! workspace: the generated Jacobians against central finite differences of
//! the generated poses, J̄ against perturb-and-resolve, every output against
//! the interpreter, the closure solve, and f32 against f64.

use generated_tests::{
    configurations, flat_matrix, interpreter, max_diff, twist_between, FlatPose,
};
use mechgen::analysis;
use mechgen_runtime::{Mechanism, SolveOptions};
use nalgebra::DMatrix;

/// Numbers of the interpreter as a flat row-major list.
fn flat_dm(m: &analysis::Dense) -> Vec<f64> {
    m.as_slice().to_vec()
}

macro_rules! mechanism_tests {
    ($m:ident, seed = $seed:expr, chains = [$($jac:ident),* $(,)?]) => {
        mod $m {
            use super::*;
            use mechanisms::$m as g;

            const SAMPLES: usize = 10;

            fn setup() -> (mechgen::model::Mechanism, analysis::Evaluator, Vec<[f64; g::N]>) {
                let (m, ev) = interpreter(stringify!($m));
                let qs = configurations(&m, &ev, SAMPLES, $seed)
                    .into_iter()
                    .map(|q| q.try_into().expect("N joints"))
                    .collect();
                (m, ev, qs)
            }

            #[test]
            fn generated_matches_interpreter() {
                let (_, ev, qs) = setup();
                for q in &qs {
                    let n = ev.at(q);
                    let poses = g::chain_poses(q);
                    for (c, pose) in poses.iter().enumerate() {
                        assert!(max_diff(&pose.flat(), &n.poses[c]) < 1e-12, "pose of chain {c}");
                    }
                    assert!(max_diff(&g::task_pose(q).flat(), &n.poses[g::END_EFFECTOR]) < 1e-12);
                    let res = g::constraint_residual(q);
                    assert!(max_diff(&res, n.residual.as_slice()) < 1e-12, "residual");
                    assert!(max_diff(&flat_matrix(&g::stacked_jacobian(q)), &flat_dm(&n.stacked_jacobian)) < 1e-12);
                    assert!(max_diff(&flat_matrix(&g::constraint_jacobian(q)), &flat_dm(&n.constraint_jacobian)) < 1e-12);
                    assert!(max_diff(&flat_matrix(&g::manipulator_jacobian(q)), &flat_dm(&n.manipulator_jacobian)) < 1e-12);
                    let p = g::partitions(q);
                    let pn = n.partitions(&ev.active, &ev.passive);
                    assert!(max_diff(&flat_matrix(&p.jca), &flat_dm(&pn.jca)) < 1e-12);
                    assert!(max_diff(&flat_matrix(&p.jcp), &flat_dm(&pn.jcp)) < 1e-12);
                    assert!(max_diff(&flat_matrix(&p.jma), &flat_dm(&pn.jma)) < 1e-12);
                    assert!(max_diff(&flat_matrix(&p.jmp), &flat_dm(&pn.jmp)) < 1e-12);
                    let (r, jcp) = g::residual_and_passive_jacobian(q);
                    assert!(max_diff(&r, &res) < 1e-12);
                    assert!(max_diff(&flat_matrix(&jcp), &flat_dm(&pn.jcp)) < 1e-12);
                    let reduced = analysis::reduced_jacobian(&pn).expect("J_cp regular on the samples");
                    let jbar = g::reduced_jacobian(q).expect("J_cp regular on the samples");
                    let scale = reduced.jbar.amax().max(1.0);
                    assert!(max_diff(&flat_matrix(&jbar), &flat_dm(&reduced.jbar)) < 1e-12 * scale, "J_bar");
                    let (pose, jbar2) = g::task_pose_and_reduced_jacobian(q).expect("regular");
                    assert_eq!(pose, g::task_pose(q));
                    assert_eq!(jbar2, jbar, "the fused function computes the same J_bar");
                    let c = g::consistency(q).expect("regular");
                    assert!(max_diff(&flat_matrix(&c), &flat_dm(&reduced.consistency)) < 1e-12 * scale, "C");
                    // Pose, J̄ and C in one body (generated where n_p < r, else the
                    // trait's default): the same values.
                    let (pose3, jbar3, c3) =
                        g::Model.task_pose_reduced_jacobian_and_consistency(q).expect("regular");
                    assert_eq!(pose3, pose);
                    assert_eq!(jbar3, jbar, "the fused function computes the same J_bar");
                    assert!(max_diff(&flat_matrix(&c3), &flat_matrix(&c)) < 1e-12 * scale, "fused C");
                    assert!(max_diff(&flat_matrix(&c3), &flat_dm(&reduced.consistency)) < 1e-12 * scale);
                }
            }

            #[test]
            fn jacobians_match_finite_differences() {
                let (_, _, qs) = setup();
                let h = 1e-6;
                for q in &qs {
                    let j = g::stacked_jacobian(q);
                    let mid = g::chain_poses(q);
                    for col in 0..g::N {
                        let (mut qp, mut qm) = (*q, *q);
                        qp[col] += h;
                        qm[col] -= h;
                        let (pp, pm) = (g::chain_poses(&qp), g::chain_poses(&qm));
                        for c in 0..g::N_CHAINS {
                            let fd = twist_between(&pm[c].flat(), &pp[c].flat(), &mid[c].flat(), 2.0 * h);
                            for row in 0..g::TWIST {
                                let exact = j[c * g::TWIST + row][col];
                                assert!(
                                    (fd[row] - exact).abs() < 1e-7,
                                    "chain {c} row {row} joint {col}: FD {} vs J {exact}",
                                    fd[row]
                                );
                            }
                        }
                    }
                    // Each chain's own Jacobian is its block of J.
                    let mut chain = 0;
                    $(
                        let jc = g::$jac(q);
                        for (k, &joint) in g::CHAIN_JOINTS[chain].iter().enumerate() {
                            for row in 0..g::TWIST {
                                assert_eq!(jc[row][k], j[chain * g::TWIST + row][joint]);
                            }
                        }
                        chain += 1;
                    )*
                    assert_eq!(chain, g::N_CHAINS, "every chain's Jacobian is listed");
                }
            }

            #[test]
            fn reduced_jacobian_matches_perturb_and_resolve() {
                let (_, _, qs) = setup();
                let h = 1e-4;
                // With n_p < r, a move along null(C) keeps the loops closed to
                // first order only: the O(h²) rest (≈1e-9) is what the least-
                // squares re-solve leaves, and the central difference cancels it.
                let tolerance = if g::N_PASSIVE == g::N_CONSTRAINTS { 1e-13 } else { 1e-7 };
                let options = SolveOptions { max_iterations: 50, tolerance, ..Default::default() };
                for q in &qs {
                    let jbar = g::reduced_jacobian(q).expect("regular");
                    let (a, p) = g::split(q);
                    // Admissible active directions: the null space of C (all of
                    // them when n_p = r).
                    let c = DMatrix::from_row_slice(g::N_CONSTRAINTS, g::N_ACTIVE, &flat_matrix(&g::consistency(q).unwrap()));
                    let directions: Vec<Vec<f64>> = if g::N_PASSIVE == g::N_CONSTRAINTS {
                        (0..g::N_ACTIVE).map(|k| (0..g::N_ACTIVE).map(|i| if i == k { 1.0 } else { 0.0 }).collect()).collect()
                    } else {
                        // Eigenvectors of CᵀC with eigenvalue 0 span null(C).
                        let eig = (c.transpose() * &c).symmetric_eigen();
                        (0..g::N_ACTIVE)
                            .filter(|&k| eig.eigenvalues[k].abs() < 1e-12)
                            .map(|k| eig.eigenvectors.column(k).iter().copied().collect())
                            .collect()
                    };
                    assert!(!directions.is_empty());
                    let mid = g::task_pose(q).flat();
                    for d in &directions {
                        let moved = |sign: f64| {
                            let mut am = a;
                            for k in 0..g::N_ACTIVE {
                                am[k] += sign * h * d[k];
                            }
                            let sol = g::solve_closure(&am, &p, &options).expect("re-solves");
                            g::task_pose(&g::joints(&am, &sol.passive)).flat()
                        };
                        // Central differences at h and h/2, extrapolated
                        // (Richardson: the O(h²) terms cancel), so that an
                        // ill-conditioned loop (σ_min(J_cp) ≈ 1e-3 in the
                        // Gepetto robots: large higher derivatives) is
                        // checked as tightly as a well-conditioned one.
                        let wide = twist_between(&moved(-1.0), &moved(1.0), &mid, 2.0 * h);
                        let narrow = twist_between(&moved(-0.5), &moved(0.5), &mid, h);
                        let v: Vec<f64> = wide.iter().zip(&narrow).map(|(w, n)| (4.0 * n - w) / 3.0).collect();
                        for row in 0..g::TWIST {
                            let predicted: f64 = (0..g::N_ACTIVE).map(|k| jbar[row][k] * d[k]).sum();
                            assert!(
                                (predicted - v[row]).abs() < 1e-6,
                                "row {row}: J_bar d = {predicted}, perturb-and-resolve {}",
                                v[row]
                            );
                        }
                    }
                }
            }

            #[test]
            fn solve_closure_converges_from_a_warm_start() {
                let (_, _, qs) = setup();
                let options = SolveOptions::default();
                for (i, q) in qs.iter().enumerate() {
                    let (a, p) = g::split(q);
                    let mut warm = p;
                    for (k, w) in warm.iter_mut().enumerate() {
                        *w += 1e-3 * (((i * 7 + k * 3) % 5) as f64 - 2.0);
                    }
                    let sol = g::solve_closure(&a, &warm, &options).expect("converges");
                    assert!(sol.residual < 1e-12, "residual {}", sol.residual);
                    assert!(sol.iterations <= 6, "{} iterations", sol.iterations);
                    assert!(max_diff(&sol.passive, &p) < 1e-9, "same assembly");
                    let r = g::constraint_residual(&g::joints(&a, &sol.passive));
                    assert!(r.iter().all(|x| x.abs() < 1e-12));
                }
            }

            #[test]
            fn the_model_is_the_module() {
                use mechgen_runtime::Mechanism;
                let (_, _, qs) = setup();
                let model = g::Model;
                assert_eq!(<g::Model as Mechanism<f64, { g::N }, { g::N_ACTIVE }, { g::N_PASSIVE }, { g::N_CONSTRAINTS }, { g::TWIST }, { g::N_TASK }>>::NAME, stringify!($m));
                for q in &qs {
                    assert_eq!(model.task_pose(q), g::task_pose(q));
                    assert_eq!(model.reduced_jacobian(q), g::reduced_jacobian(q));
                    assert_eq!(model.passive_constraint_jacobian(q), g::partitions(q).jcp);
                    let (a, p) = model.split(q);
                    assert_eq!(&model.joints(&a, &p), q);
                }
            }

            #[test]
            fn f32_matches_f64() {
                let (_, _, qs) = setup();
                for q in &qs {
                    let q32: [f32; g::N] = q.map(|x| x as f32);
                    let rel = |a: Vec<f64>, b: Vec<f64>| {
                        let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                        max_diff(&a, &b) / scale
                    };
                    assert!(rel(g::task_pose(&q32).flat(), g::task_pose(q).flat()) < 1e-4);
                    assert!(rel(flat_matrix(&g::stacked_jacobian(&q32)), flat_matrix(&g::stacked_jacobian(q))) < 1e-4);
                    let (j32, j64) = (g::reduced_jacobian(&q32).expect("f32"), g::reduced_jacobian(q).expect("f64"));
                    assert!(rel(flat_matrix(&j32), flat_matrix(&j64)) < 1e-4, "J_bar f32");
                }
            }
        }
    };
}

mechanism_tests!(
    four_bar,
    seed = 1,
    chains = [jacobian_chain1, jacobian_chain2]
);
mechanism_tests!(
    planar_gough_stewart,
    seed = 2,
    chains = [jacobian_leg1, jacobian_leg2, jacobian_leg3]
);
mechanism_tests!(
    coop_arms_rigid,
    seed = 3,
    chains = [jacobian_arm1, jacobian_arm2]
);
mechanism_tests!(
    coop_arms_contacts,
    seed = 4,
    chains = [jacobian_arm1, jacobian_arm2]
);
mechanism_tests!(
    stewart_gough_6ups,
    seed = 5,
    chains = [
        jacobian_leg1,
        jacobian_leg2,
        jacobian_leg3,
        jacobian_leg4,
        jacobian_leg5,
        jacobian_leg6
    ]
);
mechanism_tests!(panda, seed = 6, chains = [jacobian_arm]);
mechanism_tests!(five_bar, seed = 7, chains = [jacobian_left, jacobian_right]);
mechanism_tests!(
    geared_five_bar,
    seed = 11,
    chains = [jacobian_left, jacobian_right]
);
mechanism_tests!(
    slider_crank,
    seed = 8,
    chains = [jacobian_crank, jacobian_slider]
);
mechanism_tests!(
    six_bar_watt,
    seed = 9,
    chains = [
        jacobian_crank,
        jacobian_rocker,
        jacobian_ternary,
        jacobian_output
    ]
);
mechanism_tests!(
    delta,
    seed = 10,
    chains = [jacobian_leg1, jacobian_leg2, jacobian_leg3]
);

mechanism_tests!(
    cassie_leg,
    seed = 31,
    chains = [
        jacobian_left_hip_pitch,
        jacobian_left_achilles_rod,
        jacobian_left_tarsus,
        jacobian_left_heel_spring,
        jacobian_left_plantar_rod,
        jacobian_left_foot,
        jacobian_connect1_on_left_plantar_rod,
        jacobian_connect1_on_left_foot,
        jacobian_connect2_on_left_achilles_rod,
        jacobian_connect2_on_left_heel_spring
    ]
);
mechanism_tests!(
    robotiq_2f85,
    seed = 32,
    chains = [
        jacobian_base,
        jacobian_right_driver,
        jacobian_right_coupler,
        jacobian_right_follower,
        jacobian_right_pad,
        jacobian_left_driver,
        jacobian_left_coupler,
        jacobian_left_follower,
        jacobian_left_pad,
        jacobian_connect1_on_right_follower,
        jacobian_connect1_on_right_coupler,
        jacobian_connect2_on_left_follower,
        jacobian_connect2_on_left_coupler
    ]
);
mechanism_tests!(
    five_bar_gepetto,
    seed = 33,
    chains = [
        jacobian_effector,
        jacobian_sphere,
        jacobian_end_rod,
        jacobian_sphere_2
    ]
);
mechanism_tests!(
    delta_gepetto,
    seed = 34,
    chains = [
        jacobian_eff,
        jacobian_sphere_6,
        jacobian_sphere_3,
        jacobian_effector,
        jacobian_sphere_2,
        jacobian_connecting_rod2,
        jacobian_sphere_4,
        jacobian_transmission,
        jacobian_sphere_5,
        jacobian_sphere
    ]
);
mechanism_tests!(
    cassie_gepetto,
    seed = 35,
    chains = [
        jacobian_foot,
        jacobian_foot_2,
        jacobian_closedloop1_B,
        jacobian_tarsus,
        jacobian_closedloop1_A,
        jacobian_closedloop2_A,
        jacobian_tigh,
        jacobian_closedloop2_B
    ]
);
mechanism_tests!(
    four_bar_onshape,
    seed = 36,
    chains = [
        jacobian_tool,
        jacobian_coupler_link,
        jacobian_closing_pin_1,
        jacobian_closing_pin_2
    ]
);

// Every mechanism of `mechanisms/` has its `mechanism_tests!` line above
// (else the build fails naming it).
mechanisms::for_each_mechanism!(generated_tests::covered);
