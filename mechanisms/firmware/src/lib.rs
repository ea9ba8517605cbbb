//! A firmware-style use of mechgen: `build.rs` compiles three mechanism files
//! with `mechgen::Builder`, `include_mechanism!` brings the generated modules
//! in, and each mechanism gets one `f32` control step (closure solve, `J̄`,
//! control law; see [`control`]).
//!
//! Every function below is `#[no_mangle] extern "C"` so that it is kept in the
//! optimised binary, can be called from C firmware, and can be measured
//! (`llvm-nm --size-sort`) and checked for panic paths
//! (`scripts/check-no-panic.sh`). They take arrays by pointer and return a
//! status code ([`status`]); on an error the outputs are left unchanged.
//!
//! ```
//! use mechgen_firmware_example::{control::control_step, four_bar};
//! let home = four_bar::home::<f32>();
//! let (active, warm) = four_bar::split(&home); // measured θ_a, last θ_p
//! let mut desired = four_bar::task_pose(&home);
//! desired.phi += 0.05;
//! let step = control_step(&four_bar::Model, &active, &warm, &desired, &[2.0], &Default::default())
//!     .expect("assembled, regular");
//! // θ̇_a = J̄_task⁻¹ K e: the crank turns the coupler angle at 2 × 0.05 rad/s.
//! let jbar = four_bar::reduced_jacobian(&four_bar::joints(&active, &step.closure.passive)).unwrap();
//! assert!((jbar[2][0] * step.rates[0] - 0.1).abs() < 1e-4);
//! ```
// No `unsafe` block anywhere; `#[no_mangle]` (which the `unsafe_code` lint flags) is the only
// unsafe-adjacent attribute, needed to export the functions.
#![no_std]

mechgen_runtime::include_mechanism!("four_bar");
mechgen_runtime::include_mechanism!("planar_gough_stewart");
mechgen_runtime::include_mechanism!("stewart_gough_6ups");
mechgen_runtime::include_mechanism!("panda");
mechgen_runtime::include_mechanism!("cassie_leg");

pub mod control;

use control::StepError;

/// The control step behind the exported `mg_*_control_step_f32`: the
/// runtime's law (`mechgen_runtime::control::Controller`, damped near
/// singularities, `C u = 0` enforced), proven panic-free on this target by
/// `scripts/check-no-panic.sh`.
use control::control_step as exported_step;
use mechgen_runtime::control::ControlError;
use mechgen_runtime::{Pose2, Pose3, SolveError, SolveOptions};

/// The status codes of the exported functions.
pub mod status {
    /// Success; the outputs are written.
    pub const OK: i32 = 0;
    /// The closure solve met NaN or ±∞ (input, residual or Jacobian).
    pub const CLOSURE_NON_FINITE: i32 = 1;
    /// `J_cp` singular during the closure solve (near an actuator singularity).
    pub const CLOSURE_SINGULAR: i32 = 2;
    /// The closure did not converge (e.g. a configuration that cannot be assembled).
    pub const CLOSURE_NO_CONVERGENCE: i32 = 3;
    /// `J̄` could not be formed: `J_cp` singular.
    pub const JBAR_SINGULAR: i32 = 4;
    /// A non-finite entry in `J̄`, the task error or the gains.
    pub const NON_FINITE: i32 = 5;
    /// (6 was "task rows of `J̄` singular" of the plain step, which is gone:
    /// the damped law gives rates there.)
    /// The closure converged on another assembly mode than the warm start's.
    pub const CLOSURE_BRANCH_CHANGED: i32 = 7;
}

/// The status code of a closure error.
pub fn closure_status(e: &SolveError<f32>) -> i32 {
    match e {
        SolveError::NonFinite => status::CLOSURE_NON_FINITE,
        SolveError::Singular { .. } => status::CLOSURE_SINGULAR,
        SolveError::NoConvergence { .. } => status::CLOSURE_NO_CONVERGENCE,
        SolveError::BranchChanged { .. } => status::CLOSURE_BRANCH_CHANGED,
    }
}

/// The status code of a control-step error.
pub fn step_status(e: &StepError<f32>) -> i32 {
    match e {
        StepError::Closure(c) => closure_status(c),
        StepError::Control(ControlError::ActuatorSingular { .. }) => status::JBAR_SINGULAR,
        StepError::Control(ControlError::NotFinite) => status::NON_FINITE,
    }
}

/// A planar pose from `[x, y, phi]`.
pub fn pose2(p: &[f32; 3]) -> Pose2<f32> {
    Pose2 {
        x: p[0],
        y: p[1],
        phi: p[2],
    }
}

/// A planar pose as `[x, y, phi]`.
pub fn flat2(p: &Pose2<f32>) -> [f32; 3] {
    [p.x, p.y, p.phi]
}

/// A spatial pose from `[p; rows of R]` (12 numbers).
pub fn pose3(p: &[f32; 12]) -> Pose3<f32> {
    Pose3 {
        position: [p[0], p[1], p[2]],
        rotation: [[p[3], p[4], p[5]], [p[6], p[7], p[8]], [p[9], p[10], p[11]]],
    }
}

/// A spatial pose as `[p; rows of R]`.
pub fn flat3(p: &Pose3<f32>) -> [f32; 12] {
    let r = &p.rotation;
    [
        p.position[0],
        p.position[1],
        p.position[2],
        r[0][0],
        r[0][1],
        r[0][2],
        r[1][0],
        r[1][1],
        r[1][2],
        r[2][0],
        r[2][1],
        r[2][2],
    ]
}

/// The exported `f32` functions of one generated module.
macro_rules! exports {
    (
        $m:ident, flat = $flat:ident, unflat = $unflat:ident, width = $w:expr,
        task_pose = $tp:ident,
        constraint_residual = $cr:ident,
        stacked_jacobian = $sj:ident,
        reduced_jacobian = $rj:ident,
        solve_closure = $sc:ident,
        control_step = $cs:ident,
        chain_poses = $cp:ident,
        constraint_jacobian = $cj:ident,
        manipulator_jacobian = $mj:ident,
        residual_and_passive_jacobian = $rp:ident,
        consistency = $cc:ident $(,)?
    ) => {
        /// Every chain's end-frame pose, flat, in chain order.
        #[no_mangle]
        pub extern "C" fn $cp(q: &[f32; $m::N], out: &mut [[f32; $w]; $m::N_CHAINS]) {
            for (o, p) in out.iter_mut().zip($m::chain_poses(q).iter()) {
                *o = $flat(p);
            }
        }

        /// The constraint Jacobian J_c (eq. 3).
        #[no_mangle]
        pub extern "C" fn $cj(q: &[f32; $m::N], out: &mut [[f32; $m::N]; $m::N_CONSTRAINTS]) {
            *out = $m::constraint_jacobian(q);
        }

        /// The manipulator Jacobian J_m (eq. 4).
        #[no_mangle]
        pub extern "C" fn $mj(q: &[f32; $m::N], out: &mut [[f32; $m::N]; $m::TWIST]) {
            *out = $m::manipulator_jacobian(q);
        }

        /// c(θ) and J_cp together (one Newton step's numbers).
        #[no_mangle]
        pub extern "C" fn $rp(
            q: &[f32; $m::N],
            c: &mut [f32; $m::N_CONSTRAINTS],
            jcp: &mut [[f32; $m::N_PASSIVE]; $m::N_CONSTRAINTS],
        ) {
            (*c, *jcp) = $m::residual_and_passive_jacobian(q);
        }

        /// The consistency matrix C (zero when n_p = r).
        #[no_mangle]
        pub extern "C" fn $cc(
            q: &[f32; $m::N],
            out: &mut [[f32; $m::N_ACTIVE]; $m::N_CONSTRAINTS],
        ) -> i32 {
            match $m::consistency(q) {
                Ok(c) => {
                    *out = c;
                    status::OK
                }
                Err(e) if e.is_non_finite() => status::NON_FINITE,
                Err(_) => status::JBAR_SINGULAR,
            }
        }

        /// Forward kinematics: the task-frame pose at `q` (eq. 1), flat.
        #[no_mangle]
        pub extern "C" fn $tp(q: &[f32; $m::N], out: &mut [f32; $w]) {
            *out = $flat(&$m::task_pose(q));
        }

        /// The closure residual c(θ) (eq. 2).
        #[no_mangle]
        pub extern "C" fn $cr(q: &[f32; $m::N], out: &mut [f32; $m::N_CONSTRAINTS]) {
            *out = $m::constraint_residual(q);
        }

        /// The stacked Jacobian J (every chain's `S J_i`).
        #[no_mangle]
        pub extern "C" fn $sj(
            q: &[f32; $m::N],
            out: &mut [[f32; $m::N]; $m::TWIST * $m::N_CHAINS],
        ) {
            *out = $m::stacked_jacobian(q);
        }

        /// The reduced Jacobian J̄ (eq. 8).
        #[no_mangle]
        pub extern "C" fn $rj(q: &[f32; $m::N], out: &mut [[f32; $m::N_ACTIVE]; $m::TWIST]) -> i32 {
            match $m::reduced_jacobian(q) {
                Ok(j) => {
                    *out = j;
                    status::OK
                }
                Err(e) if e.is_non_finite() => status::NON_FINITE,
                Err(_) => status::JBAR_SINGULAR,
            }
        }

        /// The passive joints from the active ones; `passive` is the warm start
        /// on entry and the solution on success.
        #[no_mangle]
        pub extern "C" fn $sc(
            active: &[f32; $m::N_ACTIVE],
            passive: &mut [f32; $m::N_PASSIVE],
        ) -> i32 {
            match $m::solve_closure(active, passive, &SolveOptions::default()) {
                Ok(sol) => {
                    *passive = sol.passive;
                    status::OK
                }
                Err(e) => closure_status(&e),
            }
        }

        /// One control step: close the loops from the warm start `passive`
        /// (updated on success), then `rates = G⁺ K (desired ⊖ pose)`, the
        /// runtime's law ([`control::control_step`]; `= J̄_task⁻¹ K e` when
        /// `J̄_task` is square and regular).
        #[no_mangle]
        pub extern "C" fn $cs(
            active: &[f32; $m::N_ACTIVE],
            passive: &mut [f32; $m::N_PASSIVE],
            desired: &[f32; $w],
            gains: &[f32; $m::N_TASK],
            rates: &mut [f32; $m::N_ACTIVE],
        ) -> i32 {
            let step = exported_step(
                &$m::Model,
                active,
                passive,
                &$unflat(desired),
                gains,
                &SolveOptions::default(),
            );
            match step {
                Ok(s) => {
                    *passive = s.closure.passive;
                    *rates = s.rates;
                    status::OK
                }
                Err(e) => step_status(&e),
            }
        }
    };
}

exports!(
    four_bar,
    flat = flat2,
    unflat = pose2,
    width = 3,
    task_pose = mg_four_bar_task_pose_f32,
    constraint_residual = mg_four_bar_constraint_residual_f32,
    stacked_jacobian = mg_four_bar_stacked_jacobian_f32,
    reduced_jacobian = mg_four_bar_reduced_jacobian_f32,
    solve_closure = mg_four_bar_solve_closure_f32,
    control_step = mg_four_bar_control_step_f32,
    chain_poses = mg_four_bar_chain_poses_f32,
    constraint_jacobian = mg_four_bar_constraint_jacobian_f32,
    manipulator_jacobian = mg_four_bar_manipulator_jacobian_f32,
    residual_and_passive_jacobian = mg_four_bar_residual_and_passive_jacobian_f32,
    consistency = mg_four_bar_consistency_f32,
);
exports!(
    planar_gough_stewart,
    flat = flat2,
    unflat = pose2,
    width = 3,
    task_pose = mg_planar_gough_stewart_task_pose_f32,
    constraint_residual = mg_planar_gough_stewart_constraint_residual_f32,
    stacked_jacobian = mg_planar_gough_stewart_stacked_jacobian_f32,
    reduced_jacobian = mg_planar_gough_stewart_reduced_jacobian_f32,
    solve_closure = mg_planar_gough_stewart_solve_closure_f32,
    control_step = mg_planar_gough_stewart_control_step_f32,
    chain_poses = mg_planar_gough_stewart_chain_poses_f32,
    constraint_jacobian = mg_planar_gough_stewart_constraint_jacobian_f32,
    manipulator_jacobian = mg_planar_gough_stewart_manipulator_jacobian_f32,
    residual_and_passive_jacobian = mg_planar_gough_stewart_residual_and_passive_jacobian_f32,
    consistency = mg_planar_gough_stewart_consistency_f32,
);
exports!(
    stewart_gough_6ups,
    flat = flat3,
    unflat = pose3,
    width = 12,
    task_pose = mg_stewart_gough_6ups_task_pose_f32,
    constraint_residual = mg_stewart_gough_6ups_constraint_residual_f32,
    stacked_jacobian = mg_stewart_gough_6ups_stacked_jacobian_f32,
    reduced_jacobian = mg_stewart_gough_6ups_reduced_jacobian_f32,
    solve_closure = mg_stewart_gough_6ups_solve_closure_f32,
    control_step = mg_stewart_gough_6ups_control_step_f32,
    chain_poses = mg_stewart_gough_6ups_chain_poses_f32,
    constraint_jacobian = mg_stewart_gough_6ups_constraint_jacobian_f32,
    manipulator_jacobian = mg_stewart_gough_6ups_manipulator_jacobian_f32,
    residual_and_passive_jacobian = mg_stewart_gough_6ups_residual_and_passive_jacobian_f32,
    consistency = mg_stewart_gough_6ups_consistency_f32,
);
exports!(
    panda,
    flat = flat3,
    unflat = pose3,
    width = 12,
    task_pose = mg_panda_task_pose_f32,
    constraint_residual = mg_panda_constraint_residual_f32,
    stacked_jacobian = mg_panda_stacked_jacobian_f32,
    reduced_jacobian = mg_panda_reduced_jacobian_f32,
    solve_closure = mg_panda_solve_closure_f32,
    control_step = mg_panda_control_step_f32,
    chain_poses = mg_panda_chain_poses_f32,
    constraint_jacobian = mg_panda_constraint_jacobian_f32,
    manipulator_jacobian = mg_panda_manipulator_jacobian_f32,
    residual_and_passive_jacobian = mg_panda_residual_and_passive_jacobian_f32,
    consistency = mg_panda_consistency_f32,
);

exports!(
    cassie_leg,
    flat = flat3,
    unflat = pose3,
    width = 12,
    task_pose = mg_cassie_leg_task_pose_f32,
    constraint_residual = mg_cassie_leg_constraint_residual_f32,
    stacked_jacobian = mg_cassie_leg_stacked_jacobian_f32,
    reduced_jacobian = mg_cassie_leg_reduced_jacobian_f32,
    solve_closure = mg_cassie_leg_solve_closure_f32,
    control_step = mg_cassie_leg_control_step_f32,
    chain_poses = mg_cassie_leg_chain_poses_f32,
    constraint_jacobian = mg_cassie_leg_constraint_jacobian_f32,
    manipulator_jacobian = mg_cassie_leg_manipulator_jacobian_f32,
    residual_and_passive_jacobian = mg_cassie_leg_residual_and_passive_jacobian_f32,
    consistency = mg_cassie_leg_consistency_f32,
);

/// The negative control of `scripts/check-no-panic.sh`: an indexing panic path
/// (`panic_bounds_check`), which the check must find. Never built by default.
#[cfg(feature = "inject-panic")]
#[no_mangle]
pub extern "C" fn mg_injected_panic_f32(q: &[f32; four_bar::N], i: usize) -> f32 {
    q[i]
}

/// The demo inputs of one mechanism at its home configuration: active joints,
/// passive warm start, a desired pose a little off the home pose, and gains.
pub mod demo {
    use super::*;

    /// Four-bar: `(active, passive, desired, gains)`.
    pub fn four_bar_inputs() -> ([f32; 1], [f32; 3], [f32; 3], [f32; 1]) {
        let (a, p) = four_bar::split(&four_bar::home::<f32>());
        let mut d = flat2(&four_bar::task_pose(&four_bar::home::<f32>()));
        d[2] += 0.05;
        (a, p, d, [2.0])
    }

    /// 3-RPR platform: `(active, passive, desired, gains)`.
    pub fn planar_gough_stewart_inputs() -> ([f32; 3], [f32; 6], [f32; 3], [f32; 3]) {
        let home = planar_gough_stewart::home::<f32>();
        let (a, p) = planar_gough_stewart::split(&home);
        let mut d = flat2(&planar_gough_stewart::task_pose(&home));
        d[0] += 0.01;
        d[2] += 0.02;
        (a, p, d, [2.0; 3])
    }

    /// 6-UPS platform: `(active, passive, desired, gains)`.
    pub fn stewart_gough_6ups_inputs() -> ([f32; 6], [f32; 30], [f32; 12], [f32; 6]) {
        let home = stewart_gough_6ups::home::<f32>();
        let (a, p) = stewart_gough_6ups::split(&home);
        let mut d = flat3(&stewart_gough_6ups::task_pose(&home));
        d[2] += 0.01;
        (a, p, d, [2.0; 6])
    }

    /// Cassie leg (MuJoCo Menagerie; 5 motors, the achilles and plantar rod
    /// loops): `(active, passive, desired, gains)`, the foot 1 cm up.
    pub fn cassie_leg_inputs() -> (
        [f32; cassie_leg::N_ACTIVE],
        [f32; cassie_leg::N_PASSIVE],
        [f32; 12],
        [f32; cassie_leg::N_TASK],
    ) {
        let home = cassie_leg::home::<f32>();
        let (a, p) = cassie_leg::split(&home);
        let mut d = flat3(&cassie_leg::task_pose(&home));
        d[2] += 0.01;
        (a, p, d, [2.0; cassie_leg::N_TASK])
    }

    /// Panda (serial, no passive joints): `(active, passive, desired, gains)`.
    pub fn panda_inputs() -> ([f32; 7], [f32; 0], [f32; 12], [f32; 6]) {
        let home = panda::home::<f32>();
        let (a, p) = panda::split(&home);
        let mut d = flat3(&panda::task_pose(&home));
        d[2] += 0.01;
        (a, p, d, [2.0; 6])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_control_step_each() {
        let (a, mut p, d, k) = demo::four_bar_inputs();
        let mut u = [0.0; 1];
        assert_eq!(
            mg_four_bar_control_step_f32(&a, &mut p, &d, &k, &mut u),
            status::OK
        );
        // φ is driven up by 0.05 rad with gain 2: φ̇ = J̄_φ u = 0.1.
        let j = four_bar::reduced_jacobian(&four_bar::joints(&a, &p)).unwrap();
        assert!((j[2][0] * u[0] - 0.1).abs() < 1e-4, "{}", j[2][0] * u[0]);

        let (a, mut p, d, k) = demo::planar_gough_stewart_inputs();
        let mut u = [0.0; 3];
        assert_eq!(
            mg_planar_gough_stewart_control_step_f32(&a, &mut p, &d, &k, &mut u),
            status::OK
        );
        let j =
            planar_gough_stewart::reduced_jacobian(&planar_gough_stewart::joints(&a, &p)).unwrap();
        let v = mechgen_runtime::mat_vec(&j, &u);
        assert!((v[0] - 0.02).abs() < 1e-4 && v[1].abs() < 1e-4 && (v[2] - 0.04).abs() < 1e-4);

        let (a, mut p, d, k) = demo::stewart_gough_6ups_inputs();
        let mut u = [0.0; 6];
        assert_eq!(
            mg_stewart_gough_6ups_control_step_f32(&a, &mut p, &d, &k, &mut u),
            status::OK
        );
        let j = stewart_gough_6ups::reduced_jacobian(&stewart_gough_6ups::joints(&a, &p)).unwrap();
        let v = mechgen_runtime::mat_vec(&j, &u);
        assert!((v[2] - 0.02).abs() < 1e-4, "{v:?}");
        for (i, x) in v.iter().enumerate() {
            if i != 2 {
                assert!(x.abs() < 1e-4, "{v:?}");
            }
        }
    }

    #[test]
    fn nan_gives_a_status_not_a_panic() {
        let (_, mut p, d, k) = demo::four_bar_inputs();
        let mut u = [7.0; 1];
        let s = mg_four_bar_control_step_f32(&[f32::NAN], &mut p, &d, &k, &mut u);
        assert_eq!(s, status::CLOSURE_NON_FINITE);
        assert_eq!(u, [7.0]);
    }
}
