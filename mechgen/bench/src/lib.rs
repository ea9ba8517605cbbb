//! Benchmarks of mechgen's generated kinematics (the `mechanisms` crate)
//! against the other ways a user would compute the same numbers: the mechgen
//! interpreter on the same IR ([`interp`]), a hand-written runtime
//! implementation of the paper's method with nalgebra dynamic matrices
//! ([`dynamic`]), for the Panda the `k` crate from URDF ([`panda_k`]), and
//! hand-written baselines of the four-bar and the Panda ([`hand_written`]).
//!
//! Every comparison first checks that the methods give the same numbers
//! (1e-9) at 16 assembled configurations, then times them: [`all_jobs`] does
//! the checks (and panics on a mismatch) and returns the timed closures, which
//! `bench-summary` (median of batches) and `benches/kinematics.rs`
//! (criterion) run. Nothing here is timed under `cargo test`.

pub mod branch_check;
pub mod closed_form;
pub mod compare;
pub mod dynamic;
pub mod families;
pub mod growth;
pub mod hand_written;
pub mod interp;
pub mod jbar;
pub mod panda_k;
pub mod platform_paths;
pub mod timing;
pub mod trig_paths;

use mechgen_runtime::{Pose2, Pose3};
use nalgebra::{DMatrix, Isometry3};

/// Agreement required between methods.
pub const TOLERANCE: f64 = 1e-9;
/// Configurations cycled through by every timed loop.
pub const CONFIGS: usize = 16;
/// The mechanisms timed by their generated code alone (no interpreter or
/// dynamic rows; `generated_only!`): the closed-loop robots as published.
pub const GENERATED_ONLY: &[&str] = &["cassie_leg"];

/// One timed closure: runs the function `iters` times, cycling inputs.
pub struct Job {
    pub mechanism: String,
    pub function: String,
    pub method: &'static str,
    pub run: Box<dyn FnMut(u64)>,
}

fn job(
    mechanism: &str,
    function: &str,
    method: &'static str,
    run: impl FnMut(u64) + 'static,
) -> Job {
    Job {
        mechanism: mechanism.into(),
        function: function.into(),
        method,
        run: Box::new(run),
    }
}

/// Largest absolute difference; angle entries (indices in `angles`) on the circle.
pub fn max_diff_wrapped(a: &[f64], b: &[f64], angles: &[usize]) -> f64 {
    assert_eq!(a.len(), b.len(), "lengths differ");
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(i, (x, y))| {
            let d = x - y;
            if angles.contains(&i) {
                d.sin().atan2(d.cos()).abs()
            } else {
                d.abs()
            }
        })
        .fold(0.0, f64::max)
}

/// Row-major entries of a dynamic matrix.
pub fn dflat(m: &DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

/// A chain end pose as the generated code flattens it.
pub fn iso_flat(t: &Isometry3<f64>, planar: bool) -> Vec<f64> {
    let p = t.translation.vector;
    let r = t.rotation.to_rotation_matrix();
    let m = r.matrix();
    if planar {
        vec![p[0], p[1], m[(1, 0)].atan2(m[(0, 0)])]
    } else {
        let mut v = vec![p[0], p[1], p[2]];
        for i in 0..3 {
            for j in 0..3 {
                v.push(m[(i, j)]);
            }
        }
        v
    }
}

/// A flat pose as the runtime's pose type, for the shared error formula.
pub fn pose2(f: &[f64]) -> Pose2<f64> {
    Pose2 {
        x: f[0],
        y: f[1],
        phi: f[2],
    }
}

pub fn pose3(f: &[f64]) -> Pose3<f64> {
    Pose3 {
        position: [f[0], f[1], f[2]],
        rotation: [[f[3], f[4], f[5]], [f[6], f[7], f[8]], [f[9], f[10], f[11]]],
    }
}

fn check(what: &str, err: f64) {
    assert!(
        err <= TOLERANCE,
        "{what}: methods disagree by {err:e} (> {TOLERANCE:e})"
    );
}

/// Angle indices of a flat list of chain poses (planar: every third).
fn pose_angles(planar: bool, chains: usize) -> Vec<usize> {
    if planar {
        (0..chains).map(|c| 3 * c + 2).collect()
    } else {
        Vec::new()
    }
}

/// The warm start of the `solve_closure` rows: the solution's passive joints
/// moved by ±1e-3 (alternating).
pub fn warm_start<const NP: usize>(passive: &[f64; NP]) -> [f64; NP] {
    core::array::from_fn(|k| passive[k] + if k % 2 == 0 { 1e-3 } else { -1e-3 })
}

/// The jobs of one generated module `$m`: checks first, then the closures.
macro_rules! dense_solve {
    (lu, $p:expr) => {
        ::mechgen_runtime::lu_solve(&$p.jcp, &$p.jca)
    };
    (lstsq, $p:expr) => {
        ::mechgen_runtime::lstsq(&$p.jcp, &$p.jca)
    };
}

macro_rules! suite {
    ($jobs:ident, $m:ident, $pose:ident $(, $dense:ident)?) => {{
        use mechanisms::$m as g;
        use std::hint::black_box as bb;
        let name = stringify!($m);
        let (mech, ev) = generated_tests::interpreter(name);
        let configs = generated_tests::configurations(&mech, &ev, CONFIGS, 7);
        let planar = g::SPACE == mechgen_runtime::Space::Planar;
        let qs: Vec<[f64; g::N]> = configs
            .iter()
            .map(|q| core::array::from_fn(|i| q[i]))
            .collect();
        let qs32: Vec<[f32; g::N]> = qs.iter().map(|q| q.map(|v| v as f32)).collect();
        let dm = dynamic::DynamicModel::new(&mech);
        let mut it = interp::Interpreter::new(&mech);
        let model = g::Model;
        let angles = pose_angles(planar, g::N_CHAINS);
        let warm: Vec<[f64; g::N_PASSIVE]> =
            qs.iter().map(|q| warm_start(&g::split(q).1)).collect();
        let targets: Vec<_> = (0..CONFIGS).map(|i| g::task_pose(&qs[(i + 1) % CONFIGS])).collect();

        // --- agreement, 1e-9 ---
        for (i, q) in qs.iter().enumerate() {
            let gen_poses: Vec<f64> = g::chain_poses(q).iter().flat_map(|p| generated_tests::FlatPose::flat(p)).collect();
            check(&format!("{name} chain_poses interpreter"), max_diff_wrapped(&gen_poses, it.chain_poses(q), &angles));
            let dyn_poses: Vec<f64> = dm.chain_poses(q).iter().flat_map(|t| iso_flat(t, planar)).collect();
            check(&format!("{name} chain_poses dynamic"), max_diff_wrapped(&gen_poses, &dyn_poses, &angles));

            let gen_j = generated_tests::flat_matrix(&g::stacked_jacobian(q));
            check(&format!("{name} stacked_jacobian interpreter"), generated_tests::max_diff(&gen_j, it.stacked_jacobian(q)));
            check(&format!("{name} stacked_jacobian dynamic"), generated_tests::max_diff(&gen_j, &dflat(&dm.stacked_jacobian(q))));

            let gen_jbar = generated_tests::flat_matrix(&g::reduced_jacobian(q).expect("regular"));
            let it_jbar = it.reduced_jacobian(q).expect("regular");
            check(&format!("{name} reduced_jacobian interpreter"), generated_tests::max_diff(&gen_jbar, &dflat(&it_jbar)));
            let dyn_jbar = dm.reduced_jacobian(q).expect("regular");
            check(&format!("{name} reduced_jacobian dynamic"), generated_tests::max_diff(&gen_jbar, &dflat(&dyn_jbar)));

            if g::N_PASSIVE > 0 {
                let (a, _) = g::split(q);
                let sol = g::solve_closure(&a, &warm[i], &Default::default()).expect("converges");
                let (_, p) = g::split(q);
                check(&format!("{name} solve_closure generated"), generated_tests::max_diff(&sol.passive, &p));
                let start = g::joints(&a, &warm[i]);
                let (qi, _) = it.solve_closure(&start, 1e-12, 50).expect("interpreter converges");
                check(&format!("{name} solve_closure interpreter"), generated_tests::max_diff(&qi, q));
                let (qd, _) = dm.solve_closure(&start, 1e-12, 50).expect("dynamic converges");
                check(&format!("{name} solve_closure dynamic"), generated_tests::max_diff(&qd, q));
            }
        }

        // --- timed closures ---
        let n = CONFIGS as u64;
        {
            let qs = qs.clone();
            $jobs.push(job(name, "chain_poses", "generated", move |iters| {
                for k in 0..iters { bb(&g::chain_poses(bb(&qs[(k % n) as usize]))); }
            }));
            let qs = qs32.clone();
            $jobs.push(job(name, "chain_poses_f32", "generated", move |iters| {
                for k in 0..iters { bb(&g::chain_poses(bb(&qs[(k % n) as usize]))); }
            }));
            let (qs, mut it) = (qs_clone(&configs), interp::Interpreter::new(&mech));
            $jobs.push(job(name, "chain_poses", "interpreter", move |iters| {
                for k in 0..iters { bb(&it.chain_poses(bb(&qs[(k % n) as usize]))); }
            }));
            let (qs, dm) = (qs_clone(&configs), dm.clone());
            $jobs.push(job(name, "chain_poses", "dynamic", move |iters| {
                for k in 0..iters { bb(&dm.chain_poses(bb(&qs[(k % n) as usize]))); }
            }));
        }
        {
            let qs = qs.clone();
            $jobs.push(job(name, "stacked_jacobian", "generated", move |iters| {
                for k in 0..iters { bb(&g::stacked_jacobian(bb(&qs[(k % n) as usize]))); }
            }));
            let qs = qs32.clone();
            $jobs.push(job(name, "stacked_jacobian_f32", "generated", move |iters| {
                for k in 0..iters { bb(&g::stacked_jacobian(bb(&qs[(k % n) as usize]))); }
            }));
            let (qs, mut it) = (qs_clone(&configs), interp::Interpreter::new(&mech));
            $jobs.push(job(name, "stacked_jacobian", "interpreter", move |iters| {
                for k in 0..iters { bb(&it.stacked_jacobian(bb(&qs[(k % n) as usize]))); }
            }));
            let (qs, dm) = (qs_clone(&configs), dm.clone());
            $jobs.push(job(name, "stacked_jacobian", "dynamic", move |iters| {
                for k in 0..iters { bb(&dm.stacked_jacobian(bb(&qs[(k % n) as usize]))); }
            }));
        }
        {
            let qs = qs.clone();
            $jobs.push(job(name, "reduced_jacobian", "generated", move |iters| {
                for k in 0..iters { let _ = bb(&g::reduced_jacobian(bb(&qs[(k % n) as usize]))); }
            }));
            let qs = qs32.clone();
            $jobs.push(job(name, "reduced_jacobian_f32", "generated", move |iters| {
                for k in 0..iters { let _ = bb(&g::reduced_jacobian(bb(&qs[(k % n) as usize]))); }
            }));
            let (qs, mut it) = (qs_clone(&configs), interp::Interpreter::new(&mech));
            $jobs.push(job(name, "reduced_jacobian", "interpreter", move |iters| {
                for k in 0..iters { bb(&it.reduced_jacobian(bb(&qs[(k % n) as usize]))); }
            }));
            let (qs, dm) = (qs_clone(&configs), dm.clone());
            $jobs.push(job(name, "reduced_jacobian", "dynamic", move |iters| {
                for k in 0..iters { bb(&dm.reduced_jacobian(bb(&qs[(k % n) as usize]))); }
            }));
        }
        {
            let qs = qs.clone();
            $jobs.push(job(name, "partitions", "generated", move |iters| {
                for k in 0..iters { bb(&g::partitions(bb(&qs[(k % n) as usize]))); }
            }));
        }
        $(
        {
            // The dense path kept for comparison: the same partitions, the
            // runtime's dense solve (lu_solve, or lstsq when n_p < r) and J_mp·X.
            for q in &qs {
                let p = g::partitions(q);
                let x = dense_solve!($dense, p).expect("regular");
                let jbar = ::mechgen_runtime::mat_sub_mul(&p.jma, &p.jmp, &x);
                check(
                    &format!("{name} reduced_jacobian dense path"),
                    generated_tests::max_diff(
                        &generated_tests::flat_matrix(&jbar),
                        &generated_tests::flat_matrix(&g::reduced_jacobian(q).expect("regular")),
                    ),
                );
            }
            let qs = qs.clone();
            $jobs.push(job(name, "reduced_jacobian(dense path)", "generated", move |iters| {
                for k in 0..iters {
                    let p = g::partitions(bb(&qs[(k % n) as usize]));
                    if let Ok(x) = dense_solve!($dense, p) {
                        bb(&::mechgen_runtime::mat_sub_mul(&p.jma, &p.jmp, &x));
                    }
                }
            }));
        }
        )?
        {
            if g::N_CONSTRAINTS > g::N_PASSIVE {
                // What the control step takes where n_p < r: C from the
                // same body (the step's ratio is reported against both).
                let qs = qs.clone();
                $jobs.push(job(name, "task_pose+reduced_jacobian+consistency", "generated", move |iters| {
                    use mechgen_runtime::Mechanism;
                    for k in 0..iters {
                        let q = bb(&qs[(k % n) as usize]);
                        let _ = bb(&model.task_pose_reduced_jacobian_and_consistency(q));
                    }
                }));
            }
            let qs = qs.clone();
            $jobs.push(job(name, "task_pose+reduced_jacobian", "generated", move |iters| {
                for k in 0..iters {
                    let q = bb(&qs[(k % n) as usize]);
                    let _ = bb(&g::task_pose_and_reduced_jacobian(q));
                }
            }));
            let qs = qs32.clone();
            $jobs.push(job(name, "task_pose+reduced_jacobian_f32", "generated", move |iters| {
                for k in 0..iters {
                    let q = bb(&qs[(k % n) as usize]);
                    let _ = bb(&g::task_pose_and_reduced_jacobian(q));
                }
            }));
            let (qs, dm) = (qs_clone(&configs), dm.clone());
            $jobs.push(job(name, "task_pose+reduced_jacobian", "dynamic", move |iters| {
                for k in 0..iters {
                    let q = bb(&qs[(k % n) as usize]);
                    bb(&dm.walk(g::END_EFFECTOR, q).end);
                    bb(&dm.reduced_jacobian(q));
                }
            }));
        }
        if g::N_PASSIVE > 0 {
            let (qg, warm_g) = (qs.clone(), warm.clone());
            let opts = mechgen_runtime::SolveOptions::<f64>::default();
            $jobs.push(job(name, "solve_closure", "generated", move |iters| {
                for k in 0..iters {
                    let i = (k % n) as usize;
                    let (a, _) = g::split(&qg[i]);
                    let _ = bb(&g::solve_closure(bb(&a), bb(&warm_g[i]), &opts));
                }
            }));
            let qs32c = qs32.clone();
            let warm32: Vec<[f32; g::N_PASSIVE]> = warm.iter().map(|w| w.map(|v| v as f32)).collect();
            let opts32 = mechgen_runtime::SolveOptions::<f32>::default();
            $jobs.push(job(name, "solve_closure_f32", "generated", move |iters| {
                for k in 0..iters {
                    let i = (k % n) as usize;
                    let (a, _) = g::split(&qs32c[i]);
                    let _ = bb(&g::solve_closure(bb(&a), bb(&warm32[i]), &opts32));
                }
            }));
            let starts: Vec<Vec<f64>> = qs
                .iter()
                .zip(&warm)
                .map(|(q, w)| g::joints(&g::split(q).0, w).to_vec())
                .collect();
            let (st, mut it) = (starts.clone(), interp::Interpreter::new(&mech));
            $jobs.push(job(name, "solve_closure", "interpreter", move |iters| {
                for k in 0..iters { bb(&it.solve_closure(bb(&st[(k % n) as usize]), 1e-12, 50)); }
            }));
            let (st, dm) = (starts, dm.clone());
            $jobs.push(job(name, "solve_closure", "dynamic", move |iters| {
                for k in 0..iters { bb(&dm.solve_closure(bb(&st[(k % n) as usize]), 1e-12, 50)); }
            }));
        }
        {
            // The runtime's controller (mechgen_runtime::control): one full step
            // (DLS, consistency rows, no objectives), generated code only (its
            // dense check: generated-tests/tests/control_dense.rs).
            let (qc, tg) = (qs.clone(), targets.clone());
            let ctl = mechgen_runtime::control::Controller::<f64, { g::N_TASK }>::new([1.0; g::N_TASK]);
            let ff = [0.0; g::N_TASK];
            for i in 0..CONFIGS {
                ctl.step(&model, &qc[i], &tg[i], &ff, &[]).expect("control step");
            }
            $jobs.push(job(name, "control_step", "generated", move |iters| {
                for k in 0..iters {
                    let i = (k % n) as usize;
                    let _ = bb(&ctl.step(&model, bb(&qc[i]), &tg[i], &ff, &[]));
                }
            }));
            // The same with σ_min warm-started from the previous call's vector
            // (the state a controller keeps; here from another sample).
            let (qc, tg) = (qs.clone(), targets.clone());
            let mut warm = mechgen_runtime::control::SigmaWarm::default();
            $jobs.push(job(name, "control_step(warm)", "generated", move |iters| {
                for k in 0..iters {
                    let i = (k % n) as usize;
                    let _ = bb(&ctl.step_warm(&mut warm, &model, bb(&qc[i]), &tg[i], &ff, &[]));
                }
            }));
            // Tracking: the desired pose 1e-3 rad (or m) per joint away, as
            // a controller following a trajectory sees it (the rows above
            // jump between samples: rotation errors of up to π).
            let (qc, mut warm) = (qs.clone(), mechgen_runtime::control::SigmaWarm::default());
            let near: Vec<_> = qc
                .iter()
                .map(|q| g::task_pose(&core::array::from_fn(|i| q[i] + if i % 2 == 0 { 1e-3 } else { -1e-3 })))
                .collect();
            $jobs.push(job(name, "control_step(warm, tracking)", "generated", move |iters| {
                for k in 0..iters {
                    let i = (k % n) as usize;
                    let _ = bb(&ctl.step_warm(&mut warm, &model, bb(&qc[i]), &near[i], &ff, &[]));
                }
            }));
            let q32 = qs32.clone();
            let t32: Vec<_> = (0..CONFIGS).map(|i| g::task_pose(&q32[(i + 1) % CONFIGS])).collect();
            let ctl32 = mechgen_runtime::control::Controller::<f32, { g::N_TASK }>::new([1.0; g::N_TASK]);
            let ff32 = [0.0f32; g::N_TASK];
            $jobs.push(job(name, "control_step_f32", "generated", move |iters| {
                for k in 0..iters {
                    let i = (k % n) as usize;
                    let _ = bb(&ctl32.step(&model, bb(&q32[i]), &t32[i], &ff32, &[]));
                }
            }));
        }
        let _ = &mut it;
    }};
}

/// The generated code alone of a closed-loop robot as published:
/// the passive solve from a warm start, the task pose with J̄, J̄ alone and
/// the control step, f64 and f32. No interpreter or dynamic rows: the
/// importer's reductions (a planar loop's dropped row, an idle lock) are in
/// the prepared model the generated code is checked against under
/// generated-tests, which the nalgebra baseline does not model. Checked
/// before timing: the solve returns the sample's passive joints (1e-9), J̄
/// is regular, the control step succeeds at every sample.
macro_rules! generated_only {
    ($jobs:ident, $m:ident) => {{
        use mechanisms::$m as g;
        use std::hint::black_box as bb;
        let name = stringify!($m);
        let (mech, ev) = generated_tests::interpreter(name);
        let configs = generated_tests::configurations(&mech, &ev, CONFIGS, 7);
        assert_eq!(configs.len(), CONFIGS, "{name}: assembled samples");
        let qs: Vec<[f64; g::N]> = configs
            .iter()
            .map(|q| core::array::from_fn(|i| q[i]))
            .collect();
        let qs32: Vec<[f32; g::N]> = qs.iter().map(|q| q.map(|v| v as f32)).collect();
        let model = g::Model;
        let warm: Vec<[f64; g::N_PASSIVE]> =
            qs.iter().map(|q| warm_start(&g::split(q).1)).collect();
        let targets: Vec<_> = (0..CONFIGS)
            .map(|i| g::task_pose(&qs[(i + 1) % CONFIGS]))
            .collect();
        for (i, q) in qs.iter().enumerate() {
            let (a, p) = g::split(q);
            let sol = g::solve_closure(&a, &warm[i], &Default::default()).expect("converges");
            check(
                &format!("{name} solve_closure generated"),
                generated_tests::max_diff(&sol.passive, &p),
            );
            g::reduced_jacobian(q).expect("regular");
        }
        let n = CONFIGS as u64;
        let qc = qs.clone();
        $jobs.push(job(name, "reduced_jacobian", "generated", move |iters| {
            for k in 0..iters {
                let _ = bb(&g::reduced_jacobian(bb(&qc[(k % n) as usize])));
            }
        }));
        let qc = qs32.clone();
        $jobs.push(job(
            name,
            "reduced_jacobian_f32",
            "generated",
            move |iters| {
                for k in 0..iters {
                    let _ = bb(&g::reduced_jacobian(bb(&qc[(k % n) as usize])));
                }
            },
        ));
        let qc = qs.clone();
        $jobs.push(job(
            name,
            "task_pose+reduced_jacobian",
            "generated",
            move |iters| {
                for k in 0..iters {
                    let _ = bb(&g::task_pose_and_reduced_jacobian(
                        bb(&qc[(k % n) as usize]),
                    ));
                }
            },
        ));
        let qc = qs32.clone();
        $jobs.push(job(
            name,
            "task_pose+reduced_jacobian_f32",
            "generated",
            move |iters| {
                for k in 0..iters {
                    let _ = bb(&g::task_pose_and_reduced_jacobian(
                        bb(&qc[(k % n) as usize]),
                    ));
                }
            },
        ));
        let (qg, warm_g) = (qs.clone(), warm.clone());
        let opts = mechgen_runtime::SolveOptions::<f64>::default();
        $jobs.push(job(name, "solve_closure", "generated", move |iters| {
            for k in 0..iters {
                let i = (k % n) as usize;
                let (a, _) = g::split(&qg[i]);
                let _ = bb(&g::solve_closure(bb(&a), bb(&warm_g[i]), &opts));
            }
        }));
        let qs32c = qs32.clone();
        let warm32: Vec<[f32; g::N_PASSIVE]> = warm.iter().map(|w| w.map(|v| v as f32)).collect();
        let opts32 = mechgen_runtime::SolveOptions::<f32>::default();
        $jobs.push(job(name, "solve_closure_f32", "generated", move |iters| {
            for k in 0..iters {
                let i = (k % n) as usize;
                let (a, _) = g::split(&qs32c[i]);
                let _ = bb(&g::solve_closure(bb(&a), bb(&warm32[i]), &opts32));
            }
        }));
        let (qc, tg) = (qs.clone(), targets.clone());
        let ctl = mechgen_runtime::control::Controller::<f64, { g::N_TASK }>::new([1.0; g::N_TASK]);
        let ff = [0.0; g::N_TASK];
        for i in 0..CONFIGS {
            ctl.step(&model, &qc[i], &tg[i], &ff, &[])
                .expect("control step");
        }
        $jobs.push(job(name, "control_step", "generated", move |iters| {
            for k in 0..iters {
                let i = (k % n) as usize;
                let _ = bb(&ctl.step(&model, bb(&qc[i]), &tg[i], &ff, &[]));
            }
        }));
        let (qc, tg) = (qs.clone(), targets.clone());
        let mut sw = mechgen_runtime::control::SigmaWarm::default();
        $jobs.push(job(name, "control_step(warm)", "generated", move |iters| {
            for k in 0..iters {
                let i = (k % n) as usize;
                let _ = bb(&ctl.step_warm(&mut sw, &model, bb(&qc[i]), &tg[i], &ff, &[]));
            }
        }));
        // Tracking: the desired pose 1e-3 rad per joint away (the rows above
        // jump between samples).
        let (qc, mut sw) = (qs.clone(), mechgen_runtime::control::SigmaWarm::default());
        let near: Vec<_> = qc
            .iter()
            .map(|q| {
                g::task_pose(&core::array::from_fn(|i| {
                    q[i] + if i % 2 == 0 { 1e-3 } else { -1e-3 }
                }))
            })
            .collect();
        $jobs.push(job(
            name,
            "control_step(warm, tracking)",
            "generated",
            move |iters| {
                for k in 0..iters {
                    let i = (k % n) as usize;
                    let _ = bb(&ctl.step_warm(&mut sw, &model, bb(&qc[i]), &near[i], &ff, &[]));
                }
            },
        ));
        let q32 = qs32.clone();
        let t32: Vec<_> = (0..CONFIGS)
            .map(|i| g::task_pose(&q32[(i + 1) % CONFIGS]))
            .collect();
        let ctl32 =
            mechgen_runtime::control::Controller::<f32, { g::N_TASK }>::new([1.0; g::N_TASK]);
        let ff32 = [0.0f32; g::N_TASK];
        $jobs.push(job(name, "control_step_f32", "generated", move |iters| {
            for k in 0..iters {
                let i = (k % n) as usize;
                let _ = bb(&ctl32.step(&model, bb(&q32[i]), &t32[i], &ff32, &[]));
            }
        }));
    }};
}

fn qs_clone(configs: &[Vec<f64>]) -> Vec<Vec<f64>> {
    configs.to_vec()
}

/// The Panda against `k`: forward kinematics plus the 6×7 Jacobian.
fn panda_k_jobs(jobs: &mut Vec<Job>) {
    use mechanisms::panda as g;
    use std::hint::black_box as bb;
    let (mech, ev) = generated_tests::interpreter("panda");
    let configs = generated_tests::configurations(&mech, &ev, CONFIGS, 7);
    let qs: Vec<[f64; 7]> = configs
        .iter()
        .map(|q| core::array::from_fn(|i| q[i]))
        .collect();
    let pk = match panda_k::PandaK::load() {
        Ok(pk) => pk,
        Err(e) => {
            eprintln!("bench: k comparison skipped: {e}");
            return;
        }
    };
    for q in &qs {
        let pose = g::task_pose(q);
        let j = g::stacked_jacobian(q);
        let (p, r, jk) = pk.fk_and_jacobian(q);
        let mut err = generated_tests::max_diff(&pose.position, &p);
        err = err.max(generated_tests::max_diff(
            &generated_tests::flat_matrix(&pose.rotation),
            &generated_tests::flat_matrix(&r),
        ));
        err = err.max(generated_tests::max_diff(
            &generated_tests::flat_matrix(&j),
            &generated_tests::flat_matrix(&jk),
        ));
        check("panda fk+jacobian k", err);
    }
    let n = CONFIGS as u64;
    let q1 = qs.clone();
    jobs.push(job("panda", "fk+jacobian", "generated", move |iters| {
        for k in 0..iters {
            let q = bb(&q1[(k % n) as usize]);
            // One body: the pose and J̄ = J_m share the arm's trigonometry.
            let _ = bb(&g::task_pose_and_reduced_jacobian(q));
        }
    }));
    let q2: Vec<[f32; 7]> = qs.iter().map(|q| q.map(|v| v as f32)).collect();
    jobs.push(job("panda", "fk+jacobian_f32", "generated", move |iters| {
        for k in 0..iters {
            let q = bb(&q2[(k % n) as usize]);
            // One body: the pose and J̄ = J_m share the arm's trigonometry.
            let _ = bb(&g::task_pose_and_reduced_jacobian(q));
        }
    }));
    let q3 = qs.clone();
    jobs.push(job("panda", "fk+jacobian", "k", move |iters| {
        for k in 0..iters {
            bb(&pk.fk_and_jacobian(bb(&q3[(k % n) as usize])));
        }
    }));
    let dm = dynamic::DynamicModel::new(&mech);
    let q4 = configs.clone();
    jobs.push(job("panda", "fk+jacobian", "dynamic", move |iters| {
        for k in 0..iters {
            let q = bb(&q4[(k % n) as usize]);
            bb(&dm.walk(0, q).end);
            bb(&dm.stacked_jacobian(q));
        }
    }));
    let mut it = interp::Interpreter::new(&mech);
    let q5 = configs;
    jobs.push(job("panda", "fk+jacobian", "interpreter", move |iters| {
        for k in 0..iters {
            let q = bb(&q5[(k % n) as usize]);
            bb(&it.chain_poses(q)[0]);
            bb(&it.stacked_jacobian(q)[0]);
        }
    }));
}

/// Every job, after checking that all methods agree to [`TOLERANCE`]
/// (panics otherwise). Building the list runs no timing.
pub fn all_jobs() -> Vec<Job> {
    let mut jobs = Vec::new();
    suite!(jobs, four_bar, pose2, lu);
    suite!(jobs, planar_gough_stewart, pose2, lu);
    suite!(jobs, coop_arms_rigid, pose2);
    suite!(jobs, coop_arms_contacts, pose2, lstsq);
    suite!(jobs, stewart_gough_6ups, pose3, lu);
    suite!(jobs, panda, pose3);
    generated_only!(jobs, cassie_leg);
    panda_k_jobs(&mut jobs);
    trig_paths::jobs(&mut jobs);
    platform_paths::jobs(&mut jobs);
    closed_form::jobs(&mut jobs);
    hand_written::jobs(&mut jobs);
    branch_check::jobs(&mut jobs);
    jobs
}
