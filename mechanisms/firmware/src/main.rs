//! The firmware image: on a bare-metal target (`target_os = "none"`, e.g.
//! `thumbv7em-none-eabihf`) a `#![no_main]` program whose entry `_start` runs
//! one `f32` control step of each mechanism forever; on the host a small
//! program that runs the same steps once and prints them.
//!
//! There is no board support here (no vector table or linker script): the
//! image exists to prove that the code links for a Cortex-M4F without std,
//! and to measure and check (for panic paths) what the control loop pulls in.
#![no_std]
#![cfg_attr(target_os = "none", no_main)]

use core::hint::black_box;
use mechgen_firmware_example as fw;

/// Runs one control step of each mechanism, with inputs and outputs hidden
/// from the optimiser (so nothing is folded away), through function pointers
/// (so every exported function is kept as its own symbol). Returns the
/// status codes.
fn control_loop_once() -> [i32; 5] {
    let mut status = [0; 5];

    let (a, mut p, d, k) = black_box(fw::demo::four_bar_inputs());
    let mut u = [0.0f32; 1];
    let step = black_box(fw::mg_four_bar_control_step_f32 as extern "C" fn(_, _, _, _, _) -> _);
    status[0] = step(&a, &mut p, &d, &k, &mut u);
    black_box((p, u));

    let (a, mut p, d, k) = black_box(fw::demo::planar_gough_stewart_inputs());
    let mut u = [0.0f32; 3];
    let step = black_box(
        fw::mg_planar_gough_stewart_control_step_f32 as extern "C" fn(_, _, _, _, _) -> _,
    );
    status[1] = step(&a, &mut p, &d, &k, &mut u);
    black_box((p, u));

    let (a, mut p, d, k) = black_box(fw::demo::stewart_gough_6ups_inputs());
    let mut u = [0.0f32; 6];
    let step =
        black_box(fw::mg_stewart_gough_6ups_control_step_f32 as extern "C" fn(_, _, _, _, _) -> _);
    status[2] = step(&a, &mut p, &d, &k, &mut u);
    black_box((p, u));

    let (a, mut p, d, k) = black_box(fw::demo::panda_inputs());
    let mut u = [0.0f32; 7];
    let step = black_box(fw::mg_panda_control_step_f32 as extern "C" fn(_, _, _, _, _) -> _);
    status[3] = step(&a, &mut p, &d, &k, &mut u);
    black_box((p, u));

    let (a, mut p, d, k) = black_box(fw::demo::cassie_leg_inputs());
    let mut u = [0.0f32; fw::cassie_leg::N_ACTIVE];
    let step = black_box(fw::mg_cassie_leg_control_step_f32 as extern "C" fn(_, _, _, _, _) -> _);
    status[4] = step(&a, &mut p, &d, &k, &mut u);
    black_box((p, u));

    keep_the_other_exports();
    status
}

/// The other exported functions (FK, residual, every Jacobian, J̄, C, the
/// closure solve), each called once through a pointer so that they are
/// linked as symbols.
fn keep_the_other_exports() {
    macro_rules! keep {
        ($m:ident, $w:expr, $tp:ident, $cr:ident, $sj:ident, $rj:ident, $sc:ident,
         $cp:ident, $cj:ident, $mj:ident, $rp:ident, $cc:ident) => {{
            use fw::$m as g;
            let home = black_box(g::home::<f32>());
            let mut pose = [0.0f32; $w];
            black_box(fw::$tp as extern "C" fn(_, _))(&home, &mut pose);
            let mut c = [0.0f32; g::N_CONSTRAINTS];
            black_box(fw::$cr as extern "C" fn(_, _))(&home, &mut c);
            let mut j = [[0.0f32; g::N]; g::TWIST * g::N_CHAINS];
            black_box(fw::$sj as extern "C" fn(_, _))(&home, &mut j);
            let mut jbar = [[0.0f32; g::N_ACTIVE]; g::TWIST];
            let s = black_box(fw::$rj as extern "C" fn(_, _) -> _)(&home, &mut jbar);
            let (a, mut p) = g::split(&home);
            let t = black_box(fw::$sc as extern "C" fn(_, _) -> _)(&a, &mut p);
            black_box((pose, c, j, jbar, s, p, t));
            let mut poses = [[0.0f32; $w]; g::N_CHAINS];
            black_box(fw::$cp as extern "C" fn(_, _))(&home, &mut poses);
            let mut jc = [[0.0f32; g::N]; g::N_CONSTRAINTS];
            black_box(fw::$cj as extern "C" fn(_, _))(&home, &mut jc);
            let mut jm = [[0.0f32; g::N]; g::TWIST];
            black_box(fw::$mj as extern "C" fn(_, _))(&home, &mut jm);
            let mut jcp = [[0.0f32; g::N_PASSIVE]; g::N_CONSTRAINTS];
            black_box(fw::$rp as extern "C" fn(_, _, _))(&home, &mut c, &mut jcp);
            let mut cm = [[0.0f32; g::N_ACTIVE]; g::N_CONSTRAINTS];
            let s = black_box(fw::$cc as extern "C" fn(_, _) -> _)(&home, &mut cm);
            black_box((poses, jc, jm, c, jcp, cm, s));
        }};
    }
    keep!(
        four_bar,
        3,
        mg_four_bar_task_pose_f32,
        mg_four_bar_constraint_residual_f32,
        mg_four_bar_stacked_jacobian_f32,
        mg_four_bar_reduced_jacobian_f32,
        mg_four_bar_solve_closure_f32,
        mg_four_bar_chain_poses_f32,
        mg_four_bar_constraint_jacobian_f32,
        mg_four_bar_manipulator_jacobian_f32,
        mg_four_bar_residual_and_passive_jacobian_f32,
        mg_four_bar_consistency_f32
    );
    keep!(
        planar_gough_stewart,
        3,
        mg_planar_gough_stewart_task_pose_f32,
        mg_planar_gough_stewart_constraint_residual_f32,
        mg_planar_gough_stewart_stacked_jacobian_f32,
        mg_planar_gough_stewart_reduced_jacobian_f32,
        mg_planar_gough_stewart_solve_closure_f32,
        mg_planar_gough_stewart_chain_poses_f32,
        mg_planar_gough_stewart_constraint_jacobian_f32,
        mg_planar_gough_stewart_manipulator_jacobian_f32,
        mg_planar_gough_stewart_residual_and_passive_jacobian_f32,
        mg_planar_gough_stewart_consistency_f32
    );
    keep!(
        stewart_gough_6ups,
        12,
        mg_stewart_gough_6ups_task_pose_f32,
        mg_stewart_gough_6ups_constraint_residual_f32,
        mg_stewart_gough_6ups_stacked_jacobian_f32,
        mg_stewart_gough_6ups_reduced_jacobian_f32,
        mg_stewart_gough_6ups_solve_closure_f32,
        mg_stewart_gough_6ups_chain_poses_f32,
        mg_stewart_gough_6ups_constraint_jacobian_f32,
        mg_stewart_gough_6ups_manipulator_jacobian_f32,
        mg_stewart_gough_6ups_residual_and_passive_jacobian_f32,
        mg_stewart_gough_6ups_consistency_f32
    );
    keep!(
        panda,
        12,
        mg_panda_task_pose_f32,
        mg_panda_constraint_residual_f32,
        mg_panda_stacked_jacobian_f32,
        mg_panda_reduced_jacobian_f32,
        mg_panda_solve_closure_f32,
        mg_panda_chain_poses_f32,
        mg_panda_constraint_jacobian_f32,
        mg_panda_manipulator_jacobian_f32,
        mg_panda_residual_and_passive_jacobian_f32,
        mg_panda_consistency_f32
    );
    keep!(
        cassie_leg,
        12,
        mg_cassie_leg_task_pose_f32,
        mg_cassie_leg_constraint_residual_f32,
        mg_cassie_leg_stacked_jacobian_f32,
        mg_cassie_leg_reduced_jacobian_f32,
        mg_cassie_leg_solve_closure_f32,
        mg_cassie_leg_chain_poses_f32,
        mg_cassie_leg_constraint_jacobian_f32,
        mg_cassie_leg_manipulator_jacobian_f32,
        mg_cassie_leg_residual_and_passive_jacobian_f32,
        mg_cassie_leg_consistency_f32
    );
    #[cfg(feature = "inject-panic")]
    black_box(black_box(
        fw::mg_injected_panic_f32 as extern "C" fn(_, _) -> _,
    )(&[0.0f32; 4], black_box(5usize)));
}

/// The bare-metal entry point.
#[cfg(target_os = "none")]
#[no_mangle]
pub extern "C" fn _start() -> ! {
    loop {
        black_box(control_loop_once());
    }
}

/// No unwinding and nothing to report to on bare metal. The no-panic check
/// (`scripts/check-no-panic.sh`) proves this is never linked in.
#[cfg(target_os = "none")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[cfg(not(target_os = "none"))]
extern crate std;

#[cfg(not(target_os = "none"))]
fn main() {
    let status = control_loop_once();
    std::println!(
        "control step status (four_bar, planar_gough_stewart, stewart_gough_6ups, panda, cassie_leg): {status:?}"
    );
    if status != [0; 5] {
        std::process::exit(1);
    }
}
