//! The interpreter back end of the control laws: the numbers of
//! [`mechgen::analysis`] (sizes known at run time) fed into the same slice core
//! as the generated code uses (`mechgen_runtime::control`).

use mechgen::analysis::Dense;
use mechgen::analysis::{self, Evaluator};
use mechgen::model::{Element, JointKind, Mechanism, Rotation, Space};
use mechgen_runtime::control::{constrained_step, objective, scratch_len, DlsParams, Status, Work};
use mechgen_runtime::{Pose2, Pose3, Posture};

/// A mechanism ready to simulate: the model, its interpreter and the assembled home.
pub struct SimModel {
    pub m: Mechanism,
    pub ev: Evaluator,
    pub home: Vec<f64>,
    /// Limits of the active joints (±∞ where none).
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
    /// Revolute joints and J_cp's blocks, for the branch-preserving solves.
    pub joints: analysis::Passive,
}

/// The local numbers the controller needs at one configuration.
#[derive(Clone, Debug)]
pub struct Local {
    /// J̄_task, n_t × n_a row-major.
    pub jtask: Vec<f64>,
    /// C, r × n_a row-major.
    pub c: Vec<f64>,
    /// J_cp⁺ J_ca (θ̇_p = −X θ̇_a), n_p × n_a row-major.
    pub passive_rate: Vec<f64>,
    pub jcp_sigma_min: Option<f64>,
    pub manipulability: f64,
    pub jbar_sigma_min: f64,
}

/// ū of eq. (61), weights K̄ (0: unused).
#[derive(Clone, Debug, Default)]
pub struct Objectives {
    pub manipulability: f64,
    pub joint_limits: f64,
    pub obstacles: f64,
    pub obstacle_points: Vec<[f64; 3]>,
}

/// Gains, damping and objectives.
#[derive(Clone, Debug)]
pub struct ControlConfig {
    /// Diagonal of K, one per task component.
    pub gains: Vec<f64>,
    pub dls: DlsParams<f64>,
    pub objectives: Objectives,
    /// Central-difference step of the gradients through the closure solve.
    pub fd_step: f64,
    /// Actuator-singularity guard of the simulator: a step (or RK4 stage)
    /// that would bring σ_min(J_cp) below this value, and lower than where it
    /// starts, is scaled down (halved) like a joint-limit step, so that J_cp
    /// is never inverted at a vanishing pivot and the solve stays on its
    /// assembly mode.
    pub actuator_guard: f64,
}

impl ControlConfig {
    pub fn new(gains: Vec<f64>) -> Self {
        ControlConfig {
            gains,
            dls: DlsParams::default(),
            objectives: Objectives::default(),
            fd_step: 1e-5,
            actuator_guard: 1e-3,
        }
    }
}

/// One control step's result.
#[derive(Clone, Debug)]
pub struct ControlOut {
    pub u: Vec<f64>,
    pub error: Vec<f64>,
    pub status: Status<f64>,
    pub local: Local,
}

impl SimModel {
    pub fn load(path: &std::path::Path) -> Result<SimModel, String> {
        let m = mechgen::load_mechanism(path).map_err(|d| d.to_string())?;
        SimModel::new(m)
    }

    pub fn new(m: Mechanism) -> Result<SimModel, String> {
        let prepared = mechgen::prepare(&m).map_err(|d| d.located())?;
        // θ of the prepared mechanism (joints locked for idle motions out).
        let m = prepared.mechanism;
        let home = prepared.assembly.q;
        let ev = prepared.evaluator;
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for &i in &ev.active {
            let (l, h) = m.joints[i]
                .limits
                .unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
            lo.push(l);
            hi.push(h);
        }
        let joints = analysis::Passive::of(&m, &ev);
        Ok(SimModel {
            m,
            ev,
            home,
            lo,
            hi,
            joints,
        })
    }

    pub fn na(&self) -> usize {
        self.ev.active.len()
    }
    pub fn np(&self) -> usize {
        self.ev.passive.len()
    }
    pub fn nt(&self) -> usize {
        self.m.task.len()
    }
    pub fn r(&self) -> usize {
        self.ev.kinematics.residual.len()
    }
    pub fn planar(&self) -> bool {
        self.m.space == Space::Planar
    }
    /// Structural rank of C, r − n_p.
    pub fn c_rank(&self) -> usize {
        self.r().saturating_sub(self.np())
    }
    pub fn task_names(&self) -> Vec<String> {
        let names = self.m.space.task_names();
        self.m.task.iter().map(|&i| names[i].to_string()).collect()
    }
    pub fn active_names(&self) -> Vec<String> {
        self.ev
            .active
            .iter()
            .map(|&i| self.m.joints[i].name.clone())
            .collect()
    }
    pub fn joint_names(&self) -> Vec<String> {
        self.m.joints.iter().map(|j| j.name.clone()).collect()
    }
    pub fn active_of(&self, q: &[f64]) -> Vec<f64> {
        self.ev.active.iter().map(|&i| q[i]).collect()
    }

    /// ‖c(θ)‖₂.
    pub fn residual(&self, q: &[f64]) -> f64 {
        self.ev.residual(q).norm()
    }

    /// Flat end-effector pose: planar `[x, y, φ]`, spatial `[p; R rows]`.
    pub fn pose(&self, q: &[f64]) -> Vec<f64> {
        let n = self.ev.at(q);
        n.poses[self.m.end_effector].clone()
    }

    /// θ for the active values `qa`, the passive ones by the closure solve from
    /// `warm` (a full θ). Over-actuated mechanisms (n_p < r) whose active values
    /// drifted off the constraint manifold are closed by the smallest change of
    /// all joints (the step's consistency drift, O(h⁵) for RK4).
    ///
    /// When n_p = r the passive joints are followed from `warm` (closed) by
    /// continuation on its assembly mode (`mechgen::analysis::continue_to`), so a
    /// large step in `qa` never lands on another mode; `Err` is then the
    /// residual where the path stopped.
    pub fn solve(&self, qa: &[f64], warm: &[f64]) -> Result<Vec<f64>, f64> {
        if self.c_rank() == 0 && self.residual(warm) <= analysis::ASSEMBLED {
            return analysis::continue_to(&self.ev, &self.joints, warm, qa)
                .map(|r| r.q)
                .map_err(|s| s.residual);
        }
        let mut q = warm.to_vec();
        for (k, &i) in self.ev.active.iter().enumerate() {
            q[i] = qa[k];
        }
        match analysis::solve_passive(&self.ev, &q) {
            Ok((q, res, _)) => {
                if self.c_rank() > 0 && res > 1e-12 {
                    if let Ok(closed) = analysis::close_all_joints(&self.ev, &q) {
                        if self.residual(&closed) < res {
                            return Ok(closed);
                        }
                    }
                }
                Ok(q)
            }
            Err(res) => {
                if self.c_rank() > 0 {
                    analysis::close_all_joints(&self.ev, &q)
                } else {
                    Err(res)
                }
            }
        }
    }

    /// σ_min(J_cp) at θ (+∞ without passive joints).
    pub fn jcp_sigma_min(&self, q: &[f64]) -> f64 {
        if self.np() == 0 {
            return f64::INFINITY;
        }
        let jc = self.ev.constraint_jacobian(q);
        let jcp = mechgen::analysis::columns(&jc, &self.ev.passive);
        if jcp.ncols() > jcp.nrows() {
            return 0.0;
        }
        analysis::singular_values(&jcp)
            .last()
            .copied()
            .unwrap_or(0.0)
    }

    /// J̄_task, C and the margins at θ; `Err(σ_min(J_cp))` at an actuator singularity.
    pub fn local(&self, q: &[f64]) -> Result<Local, f64> {
        let numbers = self.ev.at(q);
        let p = numbers.partitions(&self.ev.active, &self.ev.passive);
        let red = analysis::reduced_jacobian(&p).map_err(|s| s.sigma_min)?;
        let margins = analysis::margins(&numbers.constraint_jacobian, &p, Some(&red), &self.m.task);
        let jt = analysis::task_rows(&red.jbar, &self.m.task);
        Ok(Local {
            jtask: row_major(&jt),
            c: row_major(&red.consistency),
            passive_rate: row_major(&red.passive_rate),
            jcp_sigma_min: margins.jcp_sigma_min,
            manipulability: margins.manipulability,
            jbar_sigma_min: margins.jbar_singular_values.last().copied().unwrap_or(0.0),
        })
    }

    /// The error `desired ⊖ actual` (all twist rows) through the runtime's `Posture`.
    pub fn error(&self, actual: &[f64], desired: &[f64]) -> Vec<f64> {
        match self.m.space {
            Space::Planar => {
                let a = Pose2 {
                    x: actual[0],
                    y: actual[1],
                    phi: actual[2],
                };
                let d = Pose2 {
                    x: desired[0],
                    y: desired[1],
                    phi: desired[2],
                };
                a.error_to(&d).to_vec()
            }
            Space::Spatial => a3(actual).error_to(&a3(desired)).to_vec(),
        }
    }

    /// Points along the structure (joint origins and chain ends), for the
    /// obstacle distance and the drawings: planar mechanisms only (empty otherwise).
    pub fn structure_points(&self, q: &[f64]) -> Vec<Vec<[f64; 2]>> {
        if !self.planar() {
            return Vec::new();
        }
        self.m
            .chains
            .iter()
            .map(|ch| {
                let (mut x, mut y, mut phi) = (0.0f64, 0.0f64, 0.0f64);
                // From the first joint on: the base-frame origin is not part of
                // the mechanism (the ground link is drawn between first joints).
                let mut pts: Vec<[f64; 2]> = Vec::new();
                let params = &self.ev.params;
                for e in &ch.elements {
                    match e {
                        Element::Translate(v) => {
                            let (dx, dy) = (v[0].eval(params), v[1].eval(params));
                            x += phi.cos() * dx - phi.sin() * dy;
                            y += phi.sin() * dx + phi.cos() * dy;
                        }
                        Element::Rotate(Rotation::Planar(a)) => phi += a.eval(params),
                        Element::Rotate(_) => {}
                        Element::Joint(_) | Element::Coupled(_) => {
                            let Some((kind, axis, v)) = self.m.moving(e, q) else {
                                continue;
                            };
                            pts.push([x, y]);
                            match kind {
                                JointKind::Revolute => phi += v,
                                JointKind::Prismatic => {
                                    let (ax, ay) = (axis[0], axis[1]);
                                    x += (phi.cos() * ax - phi.sin() * ay) * v;
                                    y += (phi.sin() * ax + phi.cos() * ay) * v;
                                    pts.push([x, y]);
                                }
                            }
                        }
                    }
                }
                pts.push([x, y]);
                pts
            })
            .collect()
    }

    /// θ̇_a by the shared control core, for the desired flat pose and the
    /// feedforward `ẋ_d` (task components).
    pub fn control(
        &self,
        cfg: &ControlConfig,
        q: &[f64],
        desired: &[f64],
        feedforward: &[f64],
    ) -> Result<ControlOut, String> {
        let (na, nt, r) = (self.na(), self.nt(), self.r());
        let local = self
            .local(q)
            .map_err(|s| format!("actuator singularity: σ_min(J_cp) = {s:.3e}"))?;
        let e_full = self.error(&self.pose(q), desired);
        let error: Vec<f64> = self.m.task.iter().map(|&i| e_full[i]).collect();
        let rhs: Vec<f64> = (0..nt)
            .map(|i| feedforward[i] + cfg.gains[i] * error[i])
            .collect();
        let mut scratch = vec![0.0; scratch_len(na, nt)];
        let ubar = self.ubar(cfg, q, &local);
        let mut work = Work::split(&mut scratch, na, nt).ok_or("scratch")?;
        let mut u = vec![0.0; na];
        let status = constrained_step(
            &local.jtask,
            nt,
            na,
            &local.c,
            r,
            self.c_rank(),
            &rhs,
            &ubar,
            &cfg.dls,
            &mut work,
            &mut u,
        );
        if !status.ok {
            return Err("non-finite numbers in the controller".into());
        }
        Ok(ControlOut {
            u,
            error,
            status,
            local,
        })
    }

    /// The objective value of eq. (61) at θ with the weights of `o`.
    pub fn objective_value(&self, o: &Objectives, q: &[f64]) -> Option<f64> {
        let mut f = 0.0;
        if o.manipulability != 0.0 {
            f += o.manipulability * self.local(q).ok()?.manipulability;
        }
        if o.obstacles != 0.0 && !o.obstacle_points.is_empty() {
            let pts = self.obstacle_points(q);
            f += o.obstacles * objective::obstacle_distance(&pts, &o.obstacle_points);
        }
        Some(f)
    }

    fn obstacle_points(&self, q: &[f64]) -> Vec<[f64; 3]> {
        if self.planar() {
            self.structure_points(q)
                .iter()
                .flatten()
                .map(|p| [p[0], p[1], 0.0])
                .collect()
        } else {
            let n = self.ev.at(q);
            n.poses.iter().map(|p| [p[0], p[1], p[2]]).collect()
        }
    }

    /// ū = Σ K̄ ∇f of eq. (61) by the runtime's [`objective::ubar`] (the
    /// generated code's controller calls the same): the joint-limit gradient
    /// analytically, manipulability and obstacle distance by central
    /// differences through the closure solve, along the null space of C.
    fn ubar(&self, cfg: &ControlConfig, q: &[f64], local: &Local) -> Vec<f64> {
        let o = &cfg.objectives;
        let na = self.na();
        let qa = self.active_of(q);
        let terms = objective::UbarTerms {
            active: &qa,
            lo: &self.lo,
            hi: &self.hi,
            joint_limits: o.joint_limits,
            smooth: o.manipulability != 0.0
                || (o.obstacles != 0.0 && !o.obstacle_points.is_empty()),
            step: cfg.fd_step,
        };
        let others = Objectives {
            joint_limits: 0.0,
            ..o.clone()
        };
        let (mut basis, mut g, mut v) =
            (vec![0.0; na * na], vec![0.0; na * na], vec![0.0; na * na]);
        let (mut buf, mut grad) = (vec![0.0; na], vec![0.0; na]);
        let work = objective::UbarWork {
            basis: &mut basis,
            gram: &mut g,
            v: &mut v,
            buf: &mut buf,
            grad: &mut grad,
        };
        let mut ubar = vec![0.0; na];
        let used = objective::ubar(
            &terms,
            &local.c,
            self.r(),
            na,
            self.c_rank(),
            cfg.dls.rank_tolerance,
            work,
            |x| {
                let qq = self.solve(x, q).ok()?;
                self.objective_value(&others, &qq)
            },
            &mut ubar,
        );
        if used {
            ubar
        } else {
            Vec::new()
        }
    }
}

fn a3(p: &[f64]) -> Pose3<f64> {
    Pose3 {
        position: [p[0], p[1], p[2]],
        rotation: [[p[3], p[4], p[5]], [p[6], p[7], p[8]], [p[9], p[10], p[11]]],
    }
}

pub fn row_major(m: &Dense) -> Vec<f64> {
    m.as_slice().to_vec()
}
