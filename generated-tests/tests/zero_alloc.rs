//! Zero allocation, proven: a counting `#[global_allocator]` wraps the system
//! allocator, and every generated function of every mechanism of
//! `mechanisms/` (FK, every Jacobian, `reduced_jacobian`, `consistency`,
//! `solve_closure`, the `Model` trait methods) and a control step (the
//! example's `u = J̄_task⁻¹ K e` and the runtime's `Controller::step`) run, in
//! `f32` and `f64`, with the allocation count asserted to be zero. The
//! counter is per thread (the test harness allocates on its own threads), and
//! a positive control proves that it does count.

use generated_tests::{configurations, interpreter};
use mechgen_firmware_example::control::control_step;
use mechgen_runtime::{Mechanism, Real, SolveOptions};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    // `try_with`: no panic while the thread is being torn down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The allocations (on this thread) made by `f`; its result is dropped after
/// counting.
fn allocations_in<R>(f: impl FnOnce() -> R) -> usize {
    let before = ALLOCATIONS.with(|c| c.get());
    let r = black_box(f());
    let n = ALLOCATIONS.with(|c| c.get()) - before;
    drop(r);
    n
}

#[test]
fn the_counter_counts() {
    assert_eq!(allocations_in(|| black_box(1.0f64).sin()), 0);
    assert!(allocations_in(|| vec![1u8; 16]) >= 1, "a Vec is counted");
    assert!(
        allocations_in(|| Box::new(black_box(3u64))) >= 1,
        "a Box is counted"
    );
    assert!(
        allocations_in(|| format!("{}", black_box(42))) >= 1,
        "a String is counted"
    );
    let mut v: Vec<u8> = Vec::with_capacity(1);
    assert!(
        allocations_in(|| v.extend_from_slice(&[0; 64])) >= 1,
        "a realloc is counted"
    );
}

macro_rules! zero_alloc {
    ($m:ident, seed = $seed:expr, poses = [$($pose:ident),* $(,)?], chains = [$($jac:ident),* $(,)?]) => {
        mod $m {
            use super::*;
            use mechanisms::$m as g;

            /// Every generated function at `q`, the closure solve from a
            /// perturbed warm start and a control step toward the task pose
            /// at `other`.
            fn exercise<T: Real>(q: &[T; g::N], other: &[T; g::N]) {
                black_box(g::chain_poses(q));
                black_box(g::task_pose(q));
                $(black_box(g::$pose(q));)*
                black_box(g::constraint_residual(q));
                $(black_box(g::$jac(q));)*
                black_box(g::stacked_jacobian(q));
                black_box(g::constraint_jacobian(q));
                black_box(g::manipulator_jacobian(q));
                black_box(g::partitions(q));
                black_box(g::residual_and_passive_jacobian(q));
                assert!(black_box(g::reduced_jacobian(q)).is_ok());
                assert!(black_box(g::consistency(q)).is_ok());
                let (a, p) = g::split(q);
                black_box(g::joints(&a, &p));
                black_box(g::home::<T>());
                let mut warm = p;
                for (k, w) in warm.iter_mut().enumerate() {
                    *w += T::from_f64(1e-3 * ((k % 3) as f64 - 1.0));
                }
                let options = SolveOptions::default();
                let sol = black_box(g::solve_closure(&a, &warm, &options));
                assert!(sol.is_ok(), "{sol:?}");
                // The trait methods, through the trait.
                let model = g::Model;
                black_box(model.task_pose(q));
                black_box(model.constraint_residual(q));
                black_box(model.passive_constraint_jacobian(q));
                black_box(model.reduced_jacobian(q).is_ok());
                black_box(model.consistency(q).is_ok());
                black_box(model.solve_closure(&a, &warm, &options).is_ok());
                // A control step: closure solve, J̄, the runtime's control law
                // (mechgen_runtime::control::Controller).
                let desired = g::task_pose(other);
                let gains = [T::ONE; g::N_TASK];
                let step = black_box(control_step(&model, &a, &warm, &desired, &gains, &options));
                assert!(step.is_ok(), "{step:?}");
            }

            #[test]
            fn no_allocation() {
                // Sampling allocates: outside the counted region.
                let (m, ev) = interpreter(stringify!($m));
                let qs: Vec<[f64; g::N]> = configurations(&m, &ev, 4, $seed)
                    .into_iter()
                    .map(|q| q.try_into().expect("N joints"))
                    .collect();
                let q32: Vec<[f32; g::N]> = qs.iter().map(|q| q.map(|x| x as f32)).collect();
                let n = allocations_in(|| {
                    for i in 0..qs.len() {
                        let j = (i + 1) % qs.len();
                        exercise::<f64>(&qs[i], &qs[j]);
                        exercise::<f32>(&q32[i], &q32[j]);
                    }
                });
                assert_eq!(n, 0, "{} allocated {n} times", stringify!($m));
            }
        }
    };
}

zero_alloc!(
    four_bar,
    seed = 11,
    poses = [pose_chain1, pose_chain2],
    chains = [jacobian_chain1, jacobian_chain2]
);
zero_alloc!(
    planar_gough_stewart,
    seed = 12,
    poses = [pose_leg1, pose_leg2, pose_leg3],
    chains = [jacobian_leg1, jacobian_leg2, jacobian_leg3]
);
zero_alloc!(
    coop_arms_rigid,
    seed = 13,
    poses = [pose_arm1, pose_arm2],
    chains = [jacobian_arm1, jacobian_arm2]
);
zero_alloc!(
    coop_arms_contacts,
    seed = 14,
    poses = [pose_arm1, pose_arm2],
    chains = [jacobian_arm1, jacobian_arm2]
);
zero_alloc!(
    stewart_gough_6ups,
    seed = 15,
    poses = [pose_leg1, pose_leg2, pose_leg3, pose_leg4, pose_leg5, pose_leg6],
    chains = [
        jacobian_leg1,
        jacobian_leg2,
        jacobian_leg3,
        jacobian_leg4,
        jacobian_leg5,
        jacobian_leg6
    ]
);
zero_alloc!(
    five_bar,
    seed = 17,
    poses = [pose_left, pose_right],
    chains = [jacobian_left, jacobian_right]
);
zero_alloc!(
    cassie_leg,
    seed = 51,
    poses = [
        pose_left_hip_pitch,
        pose_left_achilles_rod,
        pose_left_tarsus,
        pose_left_heel_spring,
        pose_left_plantar_rod,
        pose_left_foot,
        pose_connect1_on_left_plantar_rod,
        pose_connect1_on_left_foot,
        pose_connect2_on_left_achilles_rod,
        pose_connect2_on_left_heel_spring
    ],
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
zero_alloc!(
    robotiq_2f85,
    seed = 52,
    poses = [
        pose_base,
        pose_right_driver,
        pose_right_coupler,
        pose_right_follower,
        pose_right_pad,
        pose_left_driver,
        pose_left_coupler,
        pose_left_follower,
        pose_left_pad,
        pose_connect1_on_right_follower,
        pose_connect1_on_right_coupler,
        pose_connect2_on_left_follower,
        pose_connect2_on_left_coupler
    ],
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
zero_alloc!(
    five_bar_gepetto,
    seed = 53,
    poses = [pose_effector, pose_sphere, pose_end_rod, pose_sphere_2],
    chains = [
        jacobian_effector,
        jacobian_sphere,
        jacobian_end_rod,
        jacobian_sphere_2
    ]
);
zero_alloc!(
    delta_gepetto,
    seed = 54,
    poses = [
        pose_eff,
        pose_sphere_6,
        pose_sphere_3,
        pose_effector,
        pose_sphere_2,
        pose_connecting_rod2,
        pose_sphere_4,
        pose_transmission,
        pose_sphere_5,
        pose_sphere
    ],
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
zero_alloc!(
    cassie_gepetto,
    seed = 55,
    poses = [
        pose_foot,
        pose_foot_2,
        pose_closedloop1_B,
        pose_tarsus,
        pose_closedloop1_A,
        pose_closedloop2_A,
        pose_tigh,
        pose_closedloop2_B
    ],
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
zero_alloc!(
    four_bar_onshape,
    seed = 56,
    poses = [
        pose_tool,
        pose_coupler_link,
        pose_closing_pin_1,
        pose_closing_pin_2
    ],
    chains = [
        jacobian_tool,
        jacobian_coupler_link,
        jacobian_closing_pin_1,
        jacobian_closing_pin_2
    ]
);
zero_alloc!(
    geared_five_bar,
    seed = 21,
    poses = [pose_left, pose_right],
    chains = [jacobian_left, jacobian_right]
);
zero_alloc!(
    slider_crank,
    seed = 18,
    poses = [pose_crank, pose_slider],
    chains = [jacobian_crank, jacobian_slider]
);
zero_alloc!(
    six_bar_watt,
    seed = 19,
    poses = [pose_crank, pose_rocker, pose_ternary, pose_output],
    chains = [
        jacobian_crank,
        jacobian_rocker,
        jacobian_ternary,
        jacobian_output
    ]
);
zero_alloc!(
    delta,
    seed = 20,
    poses = [pose_leg1, pose_leg2, pose_leg3],
    chains = [jacobian_leg1, jacobian_leg2, jacobian_leg3]
);
zero_alloc!(
    panda,
    seed = 16,
    poses = [pose_arm],
    chains = [jacobian_arm]
);

// Every mechanism of `mechanisms/` has its `zero_alloc!` line above (else the
// build fails naming it).
mechanisms::for_each_mechanism!(generated_tests::covered);

/// The closed-form closures and the platforms' closed-form inverse
/// kinematics allocate nothing either, f32 and f64.
#[test]
fn closed_forms_allocate_nothing() {
    use mechanisms::{
        five_bar, four_bar, planar_gough_stewart, six_bar_watt, slider_crank, stewart_gough_6ups,
    };
    let rpr_pose = planar_gough_stewart::task_pose(&planar_gough_stewart::home::<f64>());
    let ups_pose = stewart_gough_6ups::task_pose(&stewart_gough_6ups::home::<f64>());
    let n = allocations_in(|| {
        std::hint::black_box(four_bar::solve_closure_closed_form(
            &[1.2],
            &four_bar::BRANCH,
        ))
        .ok();
        std::hint::black_box(four_bar::solve_closure_closed_form(
            &[1.2f32],
            &four_bar::BRANCH,
        ))
        .ok();
        std::hint::black_box(four_bar::solve_closure_closed_form(
            &[0.1],
            &four_bar::BRANCH,
        ))
        .err();
        std::hint::black_box(five_bar::solve_closure_closed_form(
            &[2.0, 1.1],
            &five_bar::BRANCH,
        ))
        .ok();
        std::hint::black_box(four_bar::closed_form_pose_and_reduced_jacobian(
            &[1.2],
            &four_bar::BRANCH,
        ))
        .ok();
        std::hint::black_box(four_bar::closed_form_pose_and_reduced_jacobian(
            &[1.2f32],
            &four_bar::BRANCH,
        ))
        .ok();
        std::hint::black_box(four_bar::closed_form_pose_and_reduced_jacobian(
            &[0.1],
            &four_bar::BRANCH,
        ))
        .err();
        std::hint::black_box(six_bar_watt::closed_form_pose_and_reduced_jacobian(
            &[1.2],
            &six_bar_watt::BRANCH,
        ))
        .ok();
        std::hint::black_box(slider_crank::solve_closure_closed_form(
            &[0.3],
            &slider_crank::BRANCH,
        ))
        .ok();
        std::hint::black_box(six_bar_watt::solve_closure_closed_form(
            &[0.3],
            &six_bar_watt::BRANCH,
        ))
        .ok();
        std::hint::black_box(planar_gough_stewart::inverse_kinematics_and_jacobian(
            &rpr_pose,
        ));
        std::hint::black_box(stewart_gough_6ups::inverse_kinematics_and_jacobian(
            &ups_pose,
        ));
    });
    assert_eq!(n, 0, "allocated {n} times");
}

/// The wheeled robots of `mechanisms/mobile/` (paper Sec. 5): every generated
/// function and a tracking step of the runtime allocate nothing, in f32 and
/// f64.
macro_rules! mobile_zero_alloc {
    ($m:ident) => {
        #[test]
        fn $m() {
            use mechanisms::$m as g;
            fn run<T: Real>() -> usize {
                let q = g::home::<T>();
                let u = [T::from_f64(0.3); g::N_INPUTS];
                allocations_in(|| {
                    let a = g::pfaffian(black_box(&q));
                    let at = g::annihilator(black_box(&q));
                    let v = g::velocity(black_box(&q), &u);
                    let w = g::wheel_speeds(black_box(&q), &u);
                    let s = g::wheel_speed_matrix(black_box(&q));
                    let p = g::tracking_point(black_box(&q));
                    let d = g::tracking_jacobian(black_box(&q));
                    let x = g::task_pose(black_box(&q));
                    let j = g::task_jacobian(black_box(&q));
                    let pd = [p[0] + T::from_f64(0.1), p[1]];
                    let step = mechgen_runtime::control::tracking::point_tracking(
                        &d,
                        &p,
                        &pd,
                        &[T::ZERO, T::ZERO],
                        &[T::ONE, T::ONE],
                    );
                    black_box((a, at, v, w, s, x, j, step.is_ok()))
                })
            }
            assert_eq!(run::<f64>(), 0, "f64");
            assert_eq!(run::<f32>(), 0, "f32");
        }
    };
}

mod mobile_robots_allocate_nothing {
    use super::*;
    mechanisms::for_each_mobile_robot!(mobile_zero_alloc);
}
