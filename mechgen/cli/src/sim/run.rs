//! Fixed-step simulation of θ̇_a = u (RK4, or Euler), the passive joints by
//! the closure solve at every stage, or (the paper's alternative) by
//! integrating eq. (7) with the drift of ‖c(θ)‖ reported.

use super::model::{ControlConfig, SimModel};
use super::reference::Reference;
use mechgen_runtime::control::limit_scale;
use mechgen_runtime::{Pose3, Posture};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Classical RK4 of θ̇_a = u, θ_p from the closure solve at each stage.
    Rk4,
    /// Explicit Euler of θ̇_a = u, θ_p from the closure solve.
    Euler,
    /// RK4 of [θ̇_a; θ̇_p] = [u; −J_cp⁺ J_ca u] (eq. 7): no closure solve; drifts.
    Eq7,
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "rk4" => Ok(Method::Rk4),
            "euler" => Ok(Method::Euler),
            "eq7" => Ok(Method::Eq7),
            _ => Err(format!("integrator `{s}`: expected rk4, euler or eq7")),
        }
    }
}

#[derive(Clone, Debug)]
pub struct SimConfig {
    pub dt: f64,
    pub duration: f64,
    pub method: Method,
    pub control: ControlConfig,
}

/// One recorded step.
#[derive(Clone, Debug)]
pub struct Sample {
    pub t: f64,
    /// Desired and actual task posture components (planar x, y, φ; spatial
    /// position and the rotation vector from home), and the error e.
    pub desired: Vec<f64>,
    pub actual: Vec<f64>,
    pub error: Vec<f64>,
    /// All joints θ and the active rates u.
    pub q: Vec<f64>,
    pub u: Vec<f64>,
    /// ‖c(θ)‖₂.
    pub residual: f64,
    pub sigma_min: f64,
    pub lambda: f64,
    pub damping: bool,
    pub saturated: bool,
    pub manipulability: f64,
    /// σ_min(J_cp), NaN without passive joints.
    pub jcp_sigma_min: f64,
}

#[derive(Clone, Debug)]
pub struct Run {
    pub name: String,
    pub planar: bool,
    pub task_names: Vec<String>,
    pub joint_names: Vec<String>,
    pub active_names: Vec<String>,
    pub samples: Vec<Sample>,
    /// Why the run stopped early.
    pub failure: Option<String>,
    pub method: Method,
    /// Largest ‖c(θ)‖ over the run (the drift, for `Method::Eq7`).
    pub max_residual: f64,
    /// Steps whose increment was scaled by the joint limits or the closure.
    pub scaled_steps: usize,
    pub damped_steps: usize,
    /// Where and how much the rates or the steps saturated.
    pub saturation: Saturation,
}

/// The saturation of a run: the rates scaled down to `max_rate` (the
/// runtime's rate saturation) and the steps shortened at a joint limit.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Saturation {
    /// Steps whose rates were scaled down to `max_rate`.
    pub rate_steps: usize,
    /// The largest requested peak rate over `max_rate` (≤ 1: never above).
    pub peak_ratio: f64,
    /// The active joints (indices into `active_names`) whose rate set the peak.
    pub rate_joints: std::collections::BTreeSet<usize>,
    /// The active joints found at a limit after a shortened step.
    pub limit_joints: std::collections::BTreeSet<usize>,
}

impl Saturation {
    /// Records the rates `u` of a step, scaled by `scale` (1: not scaled) to
    /// `max_rate`.
    fn rates(&mut self, u: &[f64], scale: f64, max_rate: f64) {
        if scale >= 1.0 || scale.is_nan() {
            return;
        }
        self.rate_steps += 1;
        self.peak_ratio = self.peak_ratio.max(1.0 / scale);
        let peak = u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let at_peak = u
            .iter()
            .enumerate()
            .filter(|(_, x)| x.abs() >= peak.min(max_rate) * (1.0 - 1e-9));
        self.rate_joints.extend(at_peak.map(|(i, _)| i));
    }

    /// Records the active joints of `qa` at a limit (`lo`, `hi`).
    fn limits(&mut self, qa: &[f64], lo: &[f64], hi: &[f64]) {
        let at = |v: f64, l: f64| (v - l).abs() <= 1e-9 * l.abs().max(1.0);
        self.limit_joints
            .extend((0..qa.len()).filter(|&i| at(qa[i], lo[i]) || at(qa[i], hi[i])));
    }
}

/// Largest jump of any passive joint accepted in one step (rad or m):
/// bigger means the solve jumped to another assembly mode.
const MAX_PASSIVE_JUMP: f64 = 0.5;

/// Halvings of a step (or stage) that does not close or enters the actuator
/// guard before it is held (scale 0).
const MAX_HALVINGS: usize = 12;

impl SimModel {
    /// Task components of a flat pose for display (spatial rotation as the
    /// rotation vector from `r0`).
    pub fn display(&self, pose: &[f64], r0: &[[f64; 3]; 3]) -> Vec<f64> {
        let full: Vec<f64> = if self.planar() {
            pose.to_vec()
        } else {
            let base = Pose3 {
                position: [0.0; 3],
                rotation: *r0,
            };
            let p = Pose3 {
                position: [0.0; 3],
                rotation: [
                    [pose[3], pose[4], pose[5]],
                    [pose[6], pose[7], pose[8]],
                    [pose[9], pose[10], pose[11]],
                ],
            };
            let rv = base.error_to(&p);
            vec![pose[0], pose[1], pose[2], rv[3], rv[4], rv[5]]
        };
        self.m.task.iter().map(|&i| full[i]).collect()
    }

    fn passive_jump(&self, a: &[f64], b: &[f64]) -> f64 {
        self.ev
            .passive
            .iter()
            .map(|&i| (a[i] - b[i]).abs())
            .fold(0.0, f64::max)
    }

    /// θ for active values `qa`, refusing a jump of assembly mode and (with
    /// `guard > 0`) a step into the actuator-singularity guard band.
    fn solve_continuous(&self, qa: &[f64], from: &[f64], guard: f64) -> Option<Vec<f64>> {
        let q = self.solve(qa, from).ok()?;
        if self.passive_jump(&q, from) > MAX_PASSIVE_JUMP {
            return None;
        }
        if guard > 0.0 && self.np() > 0 {
            let s = self.jcp_sigma_min(&q);
            if s < guard && s < self.jcp_sigma_min(from) {
                return None;
            }
        }
        Some(q)
    }
}

/// Simulate from `q0` (assembled) following `reference`.
pub fn simulate(model: &SimModel, reference: &Reference, cfg: &SimConfig, q0: &[f64]) -> Run {
    let na = model.na();
    let mut run = Run {
        name: model.m.name.clone(),
        planar: model.planar(),
        task_names: model.task_names(),
        joint_names: model.joint_names(),
        active_names: model.active_names(),
        samples: Vec::new(),
        failure: None,
        method: cfg.method,
        max_residual: 0.0,
        scaled_steps: 0,
        damped_steps: 0,
        saturation: Saturation::default(),
    };
    let steps = (cfg.duration / cfg.dt).round() as usize;
    let r0 = reference.base_rotation;
    let task: Vec<usize> = model.m.task.clone();
    let ff = |t: f64| -> (Vec<f64>, Vec<f64>) {
        let (pose, twist) = reference.at(t);
        (pose, task.iter().map(|&i| twist[i]).collect())
    };
    let mut q = q0.to_vec();
    let guard = cfg.control.actuator_guard;
    for k in 0..=steps {
        let t = k as f64 * cfg.dt;
        let (pd, vd) = ff(t);
        let out = match model.control(&cfg.control, &q, &pd, &vd) {
            Ok(o) => o,
            Err(e) => {
                run.failure = Some(format!("t = {t:.4}: {e}"));
                break;
            }
        };
        let residual = model.residual(&q);
        run.max_residual = run.max_residual.max(residual);
        if out.status.damping {
            run.damped_steps += 1;
        }
        run.saturation
            .rates(&out.u, out.status.scale, cfg.control.dls.max_rate);
        let desired = model.display(&pd, &r0);
        let mut actual = model.display(&model.pose(&q), &r0);
        if model.planar() {
            // φ is compared on the circle: show the actual angle on the
            // reference's turn (the chain's angle sum may differ by 2π).
            if let Some(c) = model.m.task.iter().position(|&i| i == 2) {
                let turns = ((actual[c] - desired[c]) / std::f64::consts::TAU).round();
                actual[c] -= turns * std::f64::consts::TAU;
            }
        }
        let mut sample = Sample {
            t,
            desired,
            actual,
            error: out.error.clone(),
            q: q.clone(),
            u: out.u.clone(),
            residual,
            sigma_min: out.status.sigma_min,
            lambda: out.status.lambda,
            damping: out.status.damping,
            saturated: out.status.saturated,
            manipulability: out.local.manipulability,
            jcp_sigma_min: out.local.jcp_sigma_min.unwrap_or(f64::NAN),
        };
        if k == steps {
            run.samples.push(sample);
            break;
        }
        let h = cfg.dt;
        let qa = model.active_of(&q);
        let rates = |t: f64, q: &[f64]| -> Result<Vec<f64>, String> {
            let (pd, vd) = ff(t);
            model.control(&cfg.control, q, &pd, &vd).map(|o| o.u)
        };
        let next = match cfg.method {
            Method::Eq7 => eq7_step(model, &cfg.control, reference, &task, t, h, &q, &out.u),
            Method::Euler | Method::Rk4 => {
                let delta: Result<Vec<f64>, String> = if cfg.method == Method::Euler {
                    Ok(out.u.iter().map(|u| u * h).collect())
                } else {
                    // A stage point is kept inside the joint limits and short of a
                    // fold of the closure the same way as the step (scaled).
                    let stage =
                        |from: &[f64], k: &[f64], c: f64, tt: f64| -> Result<Vec<f64>, String> {
                            let d: Vec<f64> = (0..na).map(|i| c * h * k[i]).collect();
                            let mut s = limit_scale(&qa, &d, &model.lo, &model.hi);
                            for _ in 0..MAX_HALVINGS {
                                let a: Vec<f64> = (0..na).map(|i| qa[i] + s * d[i]).collect();
                                if let Some(qq) = model.solve_continuous(&a, from, guard) {
                                    return rates(tt, &qq);
                                }
                                s *= 0.5;
                            }
                            // At the guard (or a limit): the stage does not move.
                            rates(tt, from)
                        };
                    (|| {
                        let k1 = out.u.clone();
                        let k2 = stage(&q, &k1, 0.5, t + 0.5 * h)?;
                        let k3 = stage(&q, &k2, 0.5, t + 0.5 * h)?;
                        let k4 = stage(&q, &k3, 1.0, t + h)?;
                        Ok((0..na)
                            .map(|i| h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
                            .collect())
                    })()
                };
                delta.map(|d| {
                    let s = limit_scale(&qa, &d, &model.lo, &model.hi);
                    // Scale further while the loop does not close (a fold of
                    // the closure ahead: the actuator singularity).
                    let mut s = s;
                    for _ in 0..MAX_HALVINGS {
                        let a: Vec<f64> = (0..na).map(|i| qa[i] + s * d[i]).collect();
                        if let Some(qq) = model.solve_continuous(&a, &q, guard) {
                            return (qq, s);
                        }
                        s *= 0.5;
                    }
                    // Against the guard: hold (a saturated step).
                    (q.clone(), 0.0)
                })
            }
        };
        match next {
            Ok((qq, s)) => {
                if s < 1.0 {
                    run.scaled_steps += 1;
                    sample.saturated = true;
                    run.saturation
                        .limits(&model.active_of(&qq), &model.lo, &model.hi);
                }
                q = qq;
            }
            Err(e) => {
                run.samples.push(sample);
                run.failure = Some(e);
                break;
            }
        }
        run.samples.push(sample);
    }
    run
}

/// One RK4 step of eq. (7) on all joints: no closure solve.
#[allow(clippy::too_many_arguments)]
fn eq7_step(
    model: &SimModel,
    cfg: &ControlConfig,
    reference: &Reference,
    task: &[usize],
    t: f64,
    h: f64,
    q: &[f64],
    u0: &[f64],
) -> Result<(Vec<f64>, f64), String> {
    let (na, np) = (model.na(), model.np());
    let deriv = |tt: f64, qq: &[f64], u: Option<&[f64]>| -> Result<Vec<f64>, String> {
        let u = match u {
            Some(u) => u.to_vec(),
            None => {
                let (pd, tw) = reference.at(tt);
                let vd: Vec<f64> = task.iter().map(|&i| tw[i]).collect();
                model.control(cfg, qq, &pd, &vd)?.u
            }
        };
        let local = model
            .local(qq)
            .map_err(|s| format!("σ_min(J_cp) = {s:.3e}"))?;
        let mut d = vec![0.0; qq.len()];
        for (k, &i) in model.ev.active.iter().enumerate() {
            d[i] = u[k];
        }
        for (k, &i) in model.ev.passive.iter().enumerate() {
            d[i] = -(0..na)
                .map(|j| local.passive_rate[k * na + j] * u[j])
                .sum::<f64>();
        }
        let _ = np;
        Ok(d)
    };
    let add = |a: &[f64], b: &[f64], c: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + c * y).collect()
    };
    let k1 = deriv(t, q, Some(u0))?;
    let k2 = deriv(t + h / 2.0, &add(q, &k1, h / 2.0), None)?;
    let k3 = deriv(t + h / 2.0, &add(q, &k2, h / 2.0), None)?;
    let k4 = deriv(t + h, &add(q, &k3, h), None)?;
    let d: Vec<f64> = (0..q.len())
        .map(|i| h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect();
    let qa = model.active_of(q);
    let da = model.active_of(&d);
    let s = limit_scale(&qa, &da, &model.lo, &model.hi);
    Ok((add(q, &d, s), s))
}

/// Fit the decay rate of |e|: the least-squares slope of ln|e(t)| over the
/// samples with `t ∈ [t0, t1]` and `|e| > floor`; returns −slope.
pub fn decay_rate(
    samples: &[Sample],
    component: usize,
    t0: f64,
    t1: f64,
    floor: f64,
) -> Option<f64> {
    let pts: Vec<(f64, f64)> = samples
        .iter()
        .filter(|s| s.t >= t0 && s.t <= t1 && s.error[component].abs() > floor)
        .map(|s| (s.t, s.error[component].abs().ln()))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let (mt, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mt) * (p.0 - mt)).sum();
    (sxx > 0.0).then(|| -sxy / sxx)
}
