//! The README's "The control law from your crate": the runtime's
//! [`Controller::step`] over the generated `four_bar::Model` (which
//! implements `mechgen_runtime::Mechanism`), in a loop that closes the
//! passive joints each period and integrates the active rates. `no_std`, no
//! heap; `tests/controller.rs` checks that the error decays at the gain.

use crate::four_bar;
use mechgen_runtime::control::Controller;
use mechgen_runtime::MechanismError;

/// Drives the coupler angle φ of the four-bar from home to `phi_d` with the
/// gain `gain` (s⁻¹) for `steps` periods of `dt` s; returns every joint θ.
pub fn drive_coupler(
    phi_d: f64,
    gain: f64,
    dt: f64,
    steps: usize,
) -> Result<[f64; four_bar::N], MechanismError<f64>> {
    // K = diag(gain), one gain per task component (`task: [phi]`); the
    // fields `dls` (damping, rate limit), `objectives` (eq. 61) and `solve`
    // keep their defaults
    let controller = Controller::new([gain; four_bar::N_TASK]);
    let home = four_bar::home::<f64>();
    let (mut active, mut passive) = four_bar::split(&home);
    let mut desired = four_bar::task_pose(&home); // a Pose2 {x, y, phi}: only TASK counts
    desired.phi = phi_d;
    for _ in 0..steps {
        let sol = four_bar::solve_closure(&active, &passive, &Default::default())?; // eq. (5)
        passive = sol.passive; // the next period's warm start
        let q = four_bar::joints(&active, &passive);
        let feedforward = [0.0; four_bar::N_TASK]; // ẋ_d of the task components
        let out = controller.step(&four_bar::Model, &q, &desired, &feedforward, &[])?;
        // out.rates: θ̇_a = J̄_task⁻¹ (ẋ_d + K e) (eq. 9; damped near a singularity),
        // out.error: e, out.status: sigma_min, damping, saturation, ranks
        for (a, rate) in active.iter_mut().zip(out.rates) {
            *a += dt * rate;
        }
    }
    let sol = four_bar::solve_closure(&active, &passive, &Default::default())?;
    Ok(four_bar::joints(&active, &sol.passive))
}
