//! The control law over a generated module (`no_std`, no heap, static sizes):
//! a thin wrapper that takes the numbers from a [`Mechanism`] and calls the
//! slice core [`constrained_step`] with stack storage.

use super::fixed::direct_step as direct_fixed;
use super::law::{constrained_step_warm, limit_scale, saturate, DlsParams, Status, Work, VECTORS};
use super::objective::{obstacle_distance, ubar as ubar_eq61, UbarTerms, UbarWork};
use super::sigma::SigmaWarm;
use crate::matrix::all_finite_rows;
use crate::mechanism::{Mechanism, Posture};
use crate::newton::SolveOptions;
use crate::pose::{Pose2, Pose3};
use crate::real::Real;

/// The task-frame origin of a pose (for the obstacle distance).
pub trait Origin<T> {
    /// `[x, y, z]` of the origin (`z = 0` in the plane).
    fn origin(&self) -> [T; 3];
}

impl<T: Real> Origin<T> for Pose2<T> {
    fn origin(&self) -> [T; 3] {
        [self.x, self.y, T::ZERO]
    }
}

impl<T: Real> Origin<T> for Pose3<T> {
    fn origin(&self) -> [T; 3] {
        self.position
    }
}

/// Weights `K̄` of the objectives of eq. (61) (0: not used).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Objectives<T> {
    /// Manipulability `√det(J̄_task J̄_taskᵀ)`.
    pub manipulability: T,
    /// The joint-limit measure.
    pub joint_limits: T,
    /// Distance of the task-frame origin from the obstacle points.
    pub obstacles: T,
    /// Central-difference step for the gradients through the closure solve.
    pub step: T,
}

impl<T: Real> Default for Objectives<T> {
    fn default() -> Self {
        Objectives {
            manipulability: T::ZERO,
            joint_limits: T::ZERO,
            obstacles: T::ZERO,
            step: T::from_f64(1e-5).max(T::EPSILON.sqrt() * T::from_f64(4.0)),
        }
    }
}

/// A controller for task size `NT`: `u = G⁺[ẋ_d + K e; 0] + (I − G⁺G) ū`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controller<T, const NT: usize> {
    /// The diagonal of K (s⁻¹).
    pub gains: [T; NT],
    /// Damping and saturation.
    pub dls: DlsParams<T>,
    /// ū of eq. (61).
    pub objectives: Objectives<T>,
    /// Options of the closure solves of the gradients.
    pub solve: SolveOptions<T>,
}

/// Why the controller gave no rates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControlError<T> {
    /// J_cp is singular here (actuator singularity): J̄ does not exist.
    ActuatorSingular {
        /// The pivot (or σ) that vanished.
        pivot: T,
    },
    /// Non-finite numbers reached the controller.
    NotFinite,
}

/// One step's output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output<T, const NA: usize, const NT: usize> {
    /// θ̇_a.
    pub rates: [T; NA],
    /// The task error e (task components of `desired ⊖ actual`).
    pub error: [T; NT],
    /// Damping / saturation / rank.
    pub status: Status<T>,
}

impl<T: Real, const NT: usize> Controller<T, NT> {
    /// Proportional plus feedforward with gains `k` (eq. 9, 26, 46, 60).
    pub fn new(gains: [T; NT]) -> Self {
        Controller {
            gains,
            dls: DlsParams::default(),
            objectives: Objectives::default(),
            solve: SolveOptions::default(),
        }
    }

    /// θ̇_a at `q` (an assembled configuration) for the desired pose and its
    /// task-velocity feedforward `ẋ_d` (task components). `obstacles` are
    /// used when `objectives.obstacles > 0`. σ_min starts cold every call;
    /// [`Controller::step_warm`] keeps it between steps.
    #[allow(clippy::type_complexity)]
    pub fn step<
        M,
        const N: usize,
        const NA: usize,
        const NP: usize,
        const R: usize,
        const TW: usize,
    >(
        &self,
        m: &M,
        q: &[T; N],
        desired: &M::Pose,
        feedforward: &[T; NT],
        obstacles: &[[T; 3]],
    ) -> Result<Output<T, NA, NT>, ControlError<T>>
    where
        M: Mechanism<T, N, NA, NP, R, TW, NT>,
        M::Pose: Origin<T>,
    {
        self.step_with(None, m, q, desired, feedforward, obstacles)
    }

    /// [`Controller::step`] with σ_min warm-started from the previous step's
    /// singular vector, kept in `warm` (`SigmaWarm::default()` before the
    /// first step, which takes the full decomposition; see
    /// [`super::sigma`]).
    #[allow(clippy::type_complexity)]
    pub fn step_warm<
        M,
        const N: usize,
        const NA: usize,
        const NP: usize,
        const R: usize,
        const TW: usize,
    >(
        &self,
        warm: &mut SigmaWarm<T, NT>,
        m: &M,
        q: &[T; N],
        desired: &M::Pose,
        feedforward: &[T; NT],
        obstacles: &[[T; 3]],
    ) -> Result<Output<T, NA, NT>, ControlError<T>>
    where
        M: Mechanism<T, N, NA, NP, R, TW, NT>,
        M::Pose: Origin<T>,
    {
        self.step_with(Some(warm), m, q, desired, feedforward, obstacles)
    }

    #[allow(clippy::type_complexity)]
    fn step_with<
        M,
        const N: usize,
        const NA: usize,
        const NP: usize,
        const R: usize,
        const TW: usize,
    >(
        &self,
        mut warm: Option<&mut SigmaWarm<T, NT>>,
        m: &M,
        q: &[T; N],
        desired: &M::Pose,
        feedforward: &[T; NT],
        obstacles: &[[T; 3]],
    ) -> Result<Output<T, NA, NT>, ControlError<T>>
    where
        M: Mechanism<T, N, NA, NP, R, TW, NT>,
        M::Pose: Origin<T>,
    {
        // The pose alone where a closed-form J̄⁻¹ may make J̄ unnecessary,
        // else the pose and J̄ together (sharing their terms); with
        // consistency rows (n_p < r), C from the same body. The results are
        // borrowed where they were returned (no copy of J̄ or the pose).
        if M::INVERSE_JACOBIAN {
            let pose = m.task_pose(q);
            let (error, rhs) = self.task_error(&pose, desired, feedforward, &M::TASK);
            // A square parallel robot with a closed-form J̄⁻¹: no J̄ where undamped.
            if let Some((rates, status)) =
                super::inverse::step(m, &pose, &rhs, &self.dls, warm.as_deref_mut())
            {
                return Ok(Output {
                    rates,
                    error,
                    status,
                });
            }
            let jbar = m.reduced_jacobian(q)?;
            let c = if R > NP {
                Some(m.consistency(q)?)
            } else {
                None
            };
            return self.law(warm, m, q, &jbar, c.as_ref(), error, rhs, obstacles);
        }
        if R > NP {
            let fused = m.task_pose_reduced_jacobian_and_consistency(q);
            let (pose, jbar, c) = match &fused {
                Ok(k) => k,
                Err(e) => return Err((*e).into()),
            };
            let (error, rhs) = self.task_error(pose, desired, feedforward, &M::TASK);
            self.law(warm, m, q, jbar, Some(c), error, rhs, obstacles)
        } else {
            let fused = m.task_pose_and_reduced_jacobian(q);
            let (pose, jbar) = match &fused {
                Ok(k) => k,
                Err(e) => return Err((*e).into()),
            };
            let (error, rhs) = self.task_error(pose, desired, feedforward, &M::TASK);
            self.law(warm, m, q, jbar, None, error, rhs, obstacles)
        }
    }

    /// The task error `e` (task components of `desired ⊖ pose`) and the
    /// right-hand side `ẋ_d + K e`.
    #[inline(always)]
    fn task_error<P: Posture<T, TW>, const TW: usize>(
        &self,
        pose: &P,
        desired: &P,
        feedforward: &[T; NT],
        rows: &[usize; NT],
    ) -> ([T; NT], [T; NT]) {
        let e_full = pose.error_to(desired);
        let mut error = [T::ZERO; NT];
        let mut rhs = [T::ZERO; NT];
        for i in 0..NT {
            let row = rows[i];
            error[i] = if row < TW { e_full[row] } else { T::ZERO };
            rhs[i] = feedforward[i] + self.gains[i] * error[i];
        }
        (error, rhs)
    }

    /// The law (eq. 9, 26, 46, 61) at `q` with its J̄ and C (`None` when
    /// `n_p = r`), borrowed from where the generated functions returned them.
    #[allow(clippy::type_complexity, clippy::too_many_arguments)]
    #[inline(always)]
    fn law<M, const N: usize, const NA: usize, const NP: usize, const R: usize, const TW: usize>(
        &self,
        mut warm: Option<&mut SigmaWarm<T, NT>>,
        m: &M,
        q: &[T; N],
        jbar: &[[T; NA]; TW],
        c: Option<&[[T; NA]; R]>,
        error: [T; NT],
        rhs: [T; NT],
        obstacles: &[[T; 3]],
    ) -> Result<Output<T, NA, NT>, ControlError<T>>
    where
        M: Mechanism<T, N, NA, NP, R, TW, NT>,
        M::Pose: Origin<T>,
    {
        // C is structurally zero when n_p = r: not evaluated, not passed.
        let c_rank = R.saturating_sub(NP);
        let c = if c_rank > 0 { c } else { None };
        let (c_flat, rc): (&[T], usize) = match c {
            Some(c) => (c.as_flattened(), R),
            None => (&[], 0),
        };
        // J̄_task: J̄ itself where the task rows are all the twist rows in
        // order, else its task rows copied.
        let identity = NT == TW && (0..NT).all(|i| M::TASK[i] == i);
        let copied: [[T; NA]; NT];
        let jt: &[[T; NA]; NT] = match <&[[T; NA]; NT]>::try_from(&jbar[..]) {
            Ok(j) if identity => j,
            _ => {
                copied = core::array::from_fn(|i| {
                    let row = M::TASK[i];
                    if row < TW {
                        jbar[row]
                    } else {
                        [T::ZERO; NA]
                    }
                });
                &copied
            }
        };
        // ū of eq. (61) only where an objective is on (none of its set-up
        // on the path of a plain step).
        let o = &self.objectives;
        let use_obstacles = o.obstacles != T::ZERO && !obstacles.is_empty();
        let mut ubar = [T::ZERO; NA];
        let use_ubar = (o.joint_limits != T::ZERO || o.manipulability != T::ZERO || use_obstacles)
            && self.nullspace_term(m, q, (c_flat, rc, c_rank), obstacles, &mut ubar);

        // n_t + rank C ≤ n_a: the direct step with constant sizes (no
        // decomposition, σ_min warm-started; C = 0 when n_p = r); else, or
        // where it says "take the full decomposition", the slice core.
        let first = warm.as_ref().is_some_and(|w| !w.valid);
        // J̄ and C only where the mechanism does not promise them finite.
        let kinematics_finite =
            M::FINITE_JACOBIANS || (all_finite_rows(jt) & c.is_none_or(|c| all_finite_rows(c)));
        let finite =
            kinematics_finite & all_finite_rows(&[rhs]) & (!use_ubar || all_finite_rows(&[ubar]));
        if NT > 0 && NT + c_rank <= NA && !first && finite {
            let ub = if use_ubar { Some(&ubar) } else { None };
            let vector = warm.as_mut().map(|w| &mut w.vector);
            let rows = c.map(|c| (c, c_rank));
            if let Some((mut rates, status, used)) =
                direct_fixed(jt, rows, &rhs, ub, &self.dls, vector)
            {
                if let Some(w) = warm {
                    w.counts.estimates = w.counts.estimates.wrapping_add(1);
                    w.counts.iterations = w.counts.iterations.wrapping_add(used as u32);
                }
                let status = saturate(&mut rates, NA, &self.dls, status);
                return Ok(Output {
                    rates,
                    error,
                    status,
                });
            }
        }

        let (rates, status) = full_decomposition_step(
            jt,
            (c_flat, rc, c_rank),
            &rhs,
            if use_ubar { &ubar[..] } else { &[] },
            &self.dls,
            warm,
        );
        if !status.ok {
            return Err(ControlError::NotFinite);
        }
        Ok(Output {
            rates,
            error,
            status,
        })
    }

    /// ū of eq. (61) into `ubar` at `q` (`c`: C row-major with its `rc` rows,
    /// empty when `C = 0`, and its rank): `false` where no objective gives
    /// one.
    #[allow(clippy::type_complexity)]
    fn nullspace_term<
        M,
        const N: usize,
        const NA: usize,
        const NP: usize,
        const R: usize,
        const TW: usize,
    >(
        &self,
        m: &M,
        q: &[T; N],
        (c_flat, rc, c_rank): (&[T], usize, usize),
        obstacles: &[[T; 3]],
        ubar: &mut [T; NA],
    ) -> bool
    where
        M: Mechanism<T, N, NA, NP, R, TW, NT>,
        M::Pose: Origin<T>,
    {
        let (qa, qp) = m.split(q);
        let o = &self.objectives;
        let mut lo = [T::NAN; NA];
        let mut hi = [T::NAN; NA];
        for i in 0..NA {
            if let Some((l, h)) = M::LIMITS[M::ACTIVE[i] % N] {
                lo[i] = T::from_f64(l);
                hi[i] = T::from_f64(h);
            }
        }
        let use_obstacles = o.obstacles != T::ZERO && !obstacles.is_empty();
        let terms = UbarTerms {
            active: &qa,
            lo: &lo,
            hi: &hi,
            joint_limits: o.joint_limits,
            smooth: o.manipulability != T::ZERO || use_obstacles,
            step: o.step,
        };
        // A perturbation along null(C) leaves the manifold by O(h²) when
        // n_p < r: the closure is solved to 100 h² there (the error this
        // brings into f is O(h²), into the central difference O(h)).
        let grad_opts = SolveOptions {
            tolerance: self
                .solve
                .tolerance
                .max(T::from_f64(100.0) * o.step * o.step),
            ..self.solve
        };
        // The weighted smooth objectives at the active joints `x` (NA values).
        let smooth = |x: &[T]| -> Option<T> {
            let act = <[T; NA]>::try_from(x).ok()?;
            let sol = m.solve_closure(&act, &qp, &grad_opts).ok()?;
            let qq = m.joints(&act, &sol.passive);
            let mut f = T::ZERO;
            if o.manipulability != T::ZERO {
                let jb = m.reduced_jacobian(&qq).ok()?;
                let mut jtt = [[T::ZERO; NA]; NT];
                for i in 0..NT {
                    if M::TASK[i] < TW {
                        jtt[i] = jb[M::TASK[i]];
                    }
                }
                let mut work = [[T::ZERO; NA]; NA];
                let mut work2 = [[T::ZERO; NA]; NA];
                let mut sv = [T::ZERO; NA];
                f += o.manipulability * manipulability_slices(&jtt, &mut sv, &mut work, &mut work2);
            }
            if use_obstacles {
                f += o.obstacles * obstacle_distance(&[m.task_pose(&qq).origin()], obstacles);
            }
            Some(f)
        };
        (terms.joint_limits != T::ZERO || terms.smooth) && {
            let mut basis = [[T::ZERO; NA]; NA];
            let mut g = [[T::ZERO; NA]; NA];
            let mut v = [[T::ZERO; NA]; NA];
            let (mut buf, mut grad) = ([T::ZERO; NA], [T::ZERO; NA]);
            let ubar_work = UbarWork {
                basis: basis.as_flattened_mut(),
                gram: g.as_flattened_mut(),
                v: v.as_flattened_mut(),
                buf: &mut buf,
                grad: &mut grad,
            };
            ubar_eq61(
                &terms,
                c_flat,
                rc,
                NA,
                c_rank,
                self.dls.rank_tolerance,
                ubar_work,
                smooth,
                ubar,
            )
        }
    }
}

fn manipulability_slices<T: Real, const NA: usize, const NT: usize>(
    j: &[[T; NA]; NT],
    sv: &mut [T; NA],
    g: &mut [[T; NA]; NA],
    v: &mut [[T; NA]; NA],
) -> T {
    use super::linalg::{gram, sym_eigen};
    gram(j.as_flattened(), NT, NA, NA, g.as_flattened_mut(), NA);
    sym_eigen(g.as_flattened_mut(), v.as_flattened_mut(), NA, NA);
    let k = NT.min(NA);
    let mut p = T::ONE;
    for i in 0..k {
        sv[i] = g[i][i].max(T::ZERO).sqrt();
        p *= sv[i];
    }
    p
}

/// One explicit Euler step of `θ̇_a = u` for a generated mechanism with the
/// joint-limit handling of the simulator (the increment is scaled so that
/// every limited active joint stays inside its limits) and the passive
/// joints from the closure solve: the new θ and the scale applied.
pub fn euler_step<
    T: Real,
    M,
    const N: usize,
    const NA: usize,
    const NP: usize,
    const R: usize,
    const TW: usize,
    const NT: usize,
>(
    m: &M,
    q: &[T; N],
    rates: &[T; NA],
    dt: T,
    solve: &SolveOptions<T>,
) -> Option<([T; N], T)>
where
    M: Mechanism<T, N, NA, NP, R, TW, NT>,
{
    let (qa, qp) = m.split(q);
    let mut lo = [-T::INFINITY; NA];
    let mut hi = [T::INFINITY; NA];
    let mut dq = [T::ZERO; NA];
    for i in 0..NA {
        if let Some((l, h)) = M::LIMITS[M::ACTIVE[i] % N] {
            lo[i] = T::from_f64(l);
            hi[i] = T::from_f64(h);
        }
        dq[i] = rates[i] * dt;
    }
    let s = limit_scale(&qa, &dq, &lo, &hi);
    let mut next = qa;
    for i in 0..NA {
        next[i] += s * dq[i];
    }
    let sol = m.solve_closure(&next, &qp, solve).ok()?;
    Some((m.joints(&next, &sol.passive), s))
}

/// The slice core with the full decomposition ([`constrained_step_warm`]):
/// where the direct step does not apply or asks for it. Out of line and
/// cold: its work matrices (four `n_a`×`n_a`) and code stay off the
/// frame and the instruction stream of the direct step.
#[cold]
#[inline(never)]
fn full_decomposition_step<T: Real, const NT: usize, const NA: usize>(
    jt: &[[T; NA]; NT],
    (c_flat, rc, c_rank): (&[T], usize, usize),
    rhs: &[T; NT],
    ubar: &[T],
    dls: &DlsParams<T>,
    warm: Option<&mut SigmaWarm<T, NT>>,
) -> ([T; NA], Status<T>) {
    let mut basis = [[T::ZERO; NA]; NA];
    let mut g = [[T::ZERO; NA]; NA];
    let mut v = [[T::ZERO; NA]; NA];
    let mut w = [[T::ZERO; NA]; NA];
    let mut a = [[T::ZERO; NA]; NT];
    let mut vecs = [[T::ZERO; NA]; VECTORS];
    let mut work = Work {
        basis: basis.as_flattened_mut(),
        gram: g.as_flattened_mut(),
        v: v.as_flattened_mut(),
        w: w.as_flattened_mut(),
        a: a.as_flattened_mut(),
        vecs: vecs.as_flattened_mut(),
    };
    let mut rates = [T::ZERO; NA];
    let status = constrained_step_warm(
        jt.as_flattened(),
        NT,
        NA,
        c_flat,
        rc,
        c_rank,
        rhs,
        ubar,
        dls,
        &mut work,
        warm.map(SigmaWarm::as_slices),
        &mut rates,
    );
    (rates, status)
}
