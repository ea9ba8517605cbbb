//! The nonholonomic model of a mobile robot in the graph (paper Sec. 5):
//! the Pfaffian A(θ) of A(θ) θ̇ = 0, a basis Ã(θ) of its null space
//! (eq. 63: θ̇ = Ã(θ) u), wheel speeds, the tracking point and the task frame
//! with their Jacobians through Ã.
//!
//! Ã is built in closed form for wheels (Campion, Bastin & d'Andréa-Novel
//! 1996): with C₁*(β_s) the no-slip rows of the fixed and steered wheels in the
//! body frame and ρ their generic rank, the body twist is Σ(β_s) η with Σ a
//! basis of ker C₁*: I₃ (ρ = 0); `[c₁, −c₀, 0]`, `[−c₀c₂, −c₁c₂, 1]` for one
//! row c (ρ = 1, valid since c₀² + c₁² = 1); `c_a × c_b` (ρ = 2); nothing
//! (ρ = 3). Steering rates and arm rates are further inputs, caster angles
//! follow from their no-slip rows. With explicit rows Ã comes from a symbolic
//! Gauss–Jordan elimination of A with the pivots chosen at home: smooth where
//! that pivot block stays invertible (its determinant is an output).

use super::derivative::{derivative, substitute_params};
use super::graph::{Graph, Id};
use super::interp::Tape;
use super::kinematics::NodeMatrix;
use super::lower::{lower_expr, LowerError};
use crate::model::mobile::{MobileRobot, PointFrame, WheelKind};
use crate::model::{Element, Expr, JointKind, Rotation};

/// How Ã was built.
#[derive(Clone, Debug, PartialEq)]
pub enum Construction {
    /// From the wheels; `rank` is the generic rank ρ of C₁*(β_s).
    Wheels {
        /// ρ.
        rank: usize,
    },
    /// Gauss–Jordan on A with these pivot columns (in θ); `det` is the product of the pivots.
    Elimination {
        /// The pivot columns.
        pivots: Vec<usize>,
        /// The product of the pivots.
        det: Id,
    },
}

/// Everything generated for a mobile robot, over one graph.
#[derive(Clone, Debug)]
pub struct MobileModel {
    /// The expression graph all nodes live in.
    pub graph: Graph,
    /// Names of θ and of u.
    pub names: Vec<String>,
    /// Names of the inputs u.
    pub inputs: Vec<String>,
    /// A(θ): rows × n.
    pub pfaffian: NodeMatrix,
    /// Ã(θ): n × n_u, with A Ã = 0.
    pub annihilator: NodeMatrix,
    /// C₁*(β_s): no-slip rows of the fixed then steered wheels, body frame (× 3).
    pub no_slip: NodeMatrix,
    /// How many rows of `no_slip` are steered wheels (the last ones).
    pub steered_rows: usize,
    /// Wheel spin rates per input: rows per wheel (declaration order) × n_u.
    pub wheel_speeds: NodeMatrix,
    /// The tracking point P, `[x, y]`.
    pub point: [Id; 2],
    /// ∂P/∂θ Ã: 2 × n_u.
    pub point_jacobian: NodeMatrix,
    /// `[x, y, phi]` of the task frame (the arm's end frame, or the body).
    pub task_pose: [Id; 3],
    /// ∂(task pose)/∂θ Ã: 3 × n_u.
    pub task_jacobian: NodeMatrix,
    /// How Ã was built.
    pub construction: Construction,
}

impl MobileModel {
    pub(crate) fn n(&self) -> usize {
        self.names.len()
    }

    /// The number of inputs n_u.
    pub fn n_inputs(&self) -> usize {
        self.inputs.len()
    }
}

/// Numbers of some nodes at `q` (the graph has no runtime parameters).
pub fn values(g: &Graph, nodes: &[Id], q: &[f64]) -> Vec<f64> {
    Tape::new(g, nodes).eval(q, &[])
}

/// Seeded configurations around home: the wheel angles and arm joints drawn
/// within their limits (±1 rad without), the posture within ±2 m and ±π.
pub fn samples(robot: &MobileRobot, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut state = seed.max(1);
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut out = vec![robot.home()];
    for _ in 1..count {
        out.push(
            robot
                .variables
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    let (lo, hi) = match (i, v.limits) {
                        (0 | 1, _) => (v.home - 2.0, v.home + 2.0),
                        (2, _) => (v.home - 3.1, v.home + 3.1),
                        (_, Some(l)) => l,
                        (_, None) => (v.home - 1.0, v.home + 1.0),
                    };
                    lo + (hi - lo) * next()
                })
                .collect(),
        );
    }
    out
}

/// Numeric rank by complete pivoting, relative tolerance `tol`.
pub fn rank(rows: &[Vec<f64>], tol: f64) -> usize {
    pivots(rows, tol).len()
}

/// Pivots `(row, column)` of complete-pivoting elimination, in order.
pub fn pivots(rows: &[Vec<f64>], tol: f64) -> Vec<(usize, usize)> {
    let mut m: Vec<Vec<f64>> = rows.to_vec();
    let cols = m.first().map_or(0, Vec::len);
    let scale = m
        .iter()
        .flatten()
        .fold(0.0f64, |a, v| a.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let mut used_r = vec![false; m.len()];
    let mut used_c = vec![false; cols];
    let mut out = Vec::new();
    loop {
        let mut best = (0.0, 0, 0);
        for (i, row) in m.iter().enumerate().filter(|(i, _)| !used_r[*i]) {
            for (j, v) in row.iter().enumerate().filter(|(j, _)| !used_c[*j]) {
                if v.abs() > best.0 {
                    best = (v.abs(), i, j);
                }
            }
        }
        if best.0 <= tol * scale {
            return out;
        }
        let (_, pi, pj) = best;
        used_r[pi] = true;
        used_c[pj] = true;
        out.push((pi, pj));
        let prow = m[pi].clone();
        for (i, row) in m.iter_mut().enumerate() {
            if !used_r[i] {
                let f = row[pj] / prow[pj];
                for (v, p) in row.iter_mut().zip(&prow) {
                    *v -= f * p;
                }
            }
        }
    }
}

struct Builder<'r> {
    robot: &'r MobileRobot,
    g: Graph,
}

impl Builder<'_> {
    fn expr(&mut self, e: &Expr) -> Result<Id, LowerError> {
        // mobile robots keep their compile-time parameters folded
        let id = lower_expr(&mut self.g, &e.folded())?;
        let values = self.robot.param_values.clone();
        Ok(substitute_params(
            &mut self.g,
            id,
            &|g, i| match values.get(i) {
                Some(v) => g.constant(*v),
                None => g.joint(i - values.len()),
            },
        ))
    }

    /// The angle of a wheel's rolling direction from the body x axis.
    fn angle(&mut self, w: usize) -> Id {
        let wheel = &self.robot.wheels[w];
        let o = self.g.constant(wheel.orientation);
        match wheel.variable {
            Some(v) => {
                let b = self.g.joint(v);
                self.g.add(o, b)
            }
            None => o,
        }
    }

    /// Body-frame no-slip row `[−sin γ, cos γ, p_x cos γ + p_y sin γ − d]`
    /// (d the caster offset, 0 otherwise) on `[v_x, v_y, ω]`.
    fn no_slip_row(&mut self, w: usize) -> Vec<Id> {
        let wheel = self.robot.wheels[w].clone();
        let a = self.angle(w);
        let (s, c) = (self.g.sin(a), self.g.cos(a));
        let (px, py) = (
            self.g.constant(wheel.position[0]),
            self.g.constant(wheel.position[1]),
        );
        let (t1, t2) = (self.g.mul(px, c), self.g.mul(py, s));
        let lever = self.g.add(t1, t2);
        let d = self.g.constant(wheel.offset);
        let lever = self.g.sub(lever, d);
        vec![self.g.neg(s), c, lever]
    }

    /// Body-frame rolling row `[cos γ, sin γ, p_x sin γ − p_y cos γ] / r`:
    /// the wheel's spin rate per body twist.
    fn rolling_row(&mut self, w: usize) -> Vec<Id> {
        let wheel = self.robot.wheels[w].clone();
        let a = self.angle(w);
        let (s, c) = (self.g.sin(a), self.g.cos(a));
        let (px, py) = (
            self.g.constant(wheel.position[0]),
            self.g.constant(wheel.position[1]),
        );
        let (t1, t2) = (self.g.mul(px, s), self.g.mul(py, c));
        let lever = self.g.sub(t1, t2);
        let r = self.g.constant(1.0 / wheel.radius);
        [c, s, lever].map(|v| self.g.mul(v, r)).to_vec()
    }

    /// A body-frame row on `[v_x, v_y, ω]` as a world row on `[ẋ, ẏ, φ̇]`.
    fn world_row(&mut self, b: &[Id]) -> Vec<Id> {
        let phi = self.g.joint(2);
        let (s, c) = (self.g.sin(phi), self.g.cos(phi));
        let (a0, a1) = (self.g.mul(b[0], c), self.g.mul(b[1], s));
        let (b0, b1) = (self.g.mul(b[0], s), self.g.mul(b[1], c));
        vec![self.g.sub(a0, a1), self.g.add(b0, b1), b[2]]
    }

    /// The body twist `[v_x, v_y, ω]` of an input column of Ã (rows x, y, phi).
    fn body_twist(&mut self, col: &[Id]) -> Vec<Id> {
        let phi = self.g.joint(2);
        let (s, c) = (self.g.sin(phi), self.g.cos(phi));
        let (a0, a1) = (self.g.mul(col[0], c), self.g.mul(col[1], s));
        let (b0, b1) = (self.g.mul(col[0], s), self.g.mul(col[1], c));
        let b0n = self.g.neg(b0);
        vec![self.g.add(a0, a1), self.g.add(b0n, b1), col[2]]
    }

    fn dot(&mut self, a: &[Id], b: &[Id]) -> Id {
        self.g.dot(a, b)
    }

    /// J · Ã for a list of nodes (∂/∂θ symbolically).
    fn through_annihilator(&mut self, outputs: &[Id], at: &NodeMatrix) -> NodeMatrix {
        let n = self.robot.dim();
        let nu = at.first().map_or(0, Vec::len);
        outputs
            .iter()
            .map(|&o| {
                let grad: Vec<Id> = (0..n).map(|j| derivative(&mut self.g, o, j)).collect();
                (0..nu)
                    .map(|k| {
                        let col: Vec<Id> = at.iter().map(|r| r[k]).collect();
                        self.dot(&grad, &col)
                    })
                    .collect()
            })
            .collect()
    }

    /// Planar pose `(x, y, phi)` moved by `[a, b]` in its own frame.
    fn translate(&mut self, pose: [Id; 3], a: Id, b: Id) -> [Id; 3] {
        let (s, c) = (self.g.sin(pose[2]), self.g.cos(pose[2]));
        let (t1, t2) = (self.g.mul(c, a), self.g.mul(s, b));
        let dx = self.g.sub(t1, t2);
        let (t3, t4) = (self.g.mul(s, a), self.g.mul(c, b));
        let dy = self.g.add(t3, t4);
        [self.g.add(pose[0], dx), self.g.add(pose[1], dy), pose[2]]
    }

    fn task_pose(&mut self) -> Result<[Id; 3], LowerError> {
        let body = [self.g.joint(0), self.g.joint(1), self.g.joint(2)];
        let Some(arm) = self.robot.arm.clone() else {
            return Ok(body);
        };
        let mut pose = body;
        for e in &arm.chains[arm.end_effector].elements {
            match e {
                Element::Translate(t) => {
                    let (a, b) = (self.expr(&t[0])?, self.expr(&t[1])?);
                    pose = self.translate(pose, a, b);
                }
                Element::Rotate(Rotation::Planar(angle)) => {
                    let a = self.expr(angle)?;
                    pose[2] = self.g.add(pose[2], a);
                }
                Element::Rotate(_) => {
                    return Err(LowerError(
                        "the arm of a mobile base rotates about z only (planar)".into(),
                    ))
                }
                Element::Coupled(_) => {
                    return Err(LowerError(
                        "the arm of a mobile base has no coupled joints (`mimic:`)".into(),
                    ))
                }
                Element::Joint(j) => {
                    let joint = &arm.joints[*j];
                    let q = self.g.joint(self.robot.arm_offset + j);
                    match joint.kind {
                        JointKind::Revolute => pose[2] = self.g.add(pose[2], q),
                        JointKind::Prismatic => {
                            let (ax, ay) = (
                                self.g.constant(joint.axis[0]),
                                self.g.constant(joint.axis[1]),
                            );
                            let (a, b) = (self.g.mul(q, ax), self.g.mul(q, ay));
                            pose = self.translate(pose, a, b);
                        }
                    }
                }
            }
        }
        Ok(pose)
    }

    fn point(&mut self) -> [Id; 2] {
        let tp = self.robot.tracking_point.clone();
        let body = [self.g.joint(0), self.g.joint(1), self.g.joint(2)];
        let mut frame = body;
        if let PointFrame::Wheel(w) = tp.frame {
            let p = self.robot.wheels[w].position;
            let (a, b) = (self.g.constant(p[0]), self.g.constant(p[1]));
            frame = self.translate(frame, a, b);
            let angle = self.angle(w);
            frame[2] = self.g.add(frame[2], angle);
        }
        let (a, b) = (
            self.g.constant(tp.position[0]),
            self.g.constant(tp.position[1]),
        );
        let p = self.translate(frame, a, b);
        [p[0], p[1]]
    }
}

/// A basis of the null space of `rows` (each a 3-vector) in closed form, for generic rank `rank`.
fn kernel_basis(g: &mut Graph, rows: &[Vec<Id>], rank: usize, pair: (usize, usize)) -> NodeMatrix {
    match rank {
        0 => {
            let (o, z) = (g.one(), g.zero());
            vec![vec![o, z, z], vec![z, o, z], vec![z, z, o]]
        }
        1 => {
            let c = &rows[0];
            let (o, z) = (g.one(), g.zero());
            let m0 = g.mul(c[0], c[2]);
            let m1 = g.mul(c[1], c[2]);
            let n0 = g.neg(c[0]);
            vec![vec![c[1], g.neg(m0)], vec![n0, g.neg(m1)], vec![z, o]]
        }
        2 => {
            let (a, b) = (&rows[pair.0], &rows[pair.1]);
            let mut cross = |i: usize, j: usize| {
                let (l, r) = (g.mul(a[i], b[j]), g.mul(a[j], b[i]));
                g.sub(l, r)
            };
            vec![vec![cross(1, 2)], vec![cross(2, 0)], vec![cross(0, 1)]]
        }
        _ => vec![vec![]; 3],
    }
}

/// Builds the model; `Err` for an arm element the plane has no meaning for.
pub fn build(robot: &MobileRobot) -> Result<MobileModel, LowerError> {
    let mut b = Builder {
        robot,
        g: Graph::new(),
    };
    let n = robot.dim();
    let wheels = &robot.wheels;
    let order: Vec<usize> = [WheelKind::Fixed, WheelKind::Steered]
        .iter()
        .flat_map(|k| (0..wheels.len()).filter(move |&i| wheels[i].kind == *k))
        .collect();
    let steered_rows = order
        .iter()
        .filter(|&&i| wheels[i].kind == WheelKind::Steered)
        .count();
    let no_slip: NodeMatrix = order.iter().map(|&w| b.no_slip_row(w)).collect();

    // A(θ): wheels (world frame), then the explicit rows
    let mut pfaffian = Vec::new();
    for (w, wheel) in wheels.iter().enumerate() {
        let body = b.no_slip_row(w);
        let world = b.world_row(&body);
        let z = b.g.zero();
        let mut row = vec![z; n];
        row[..3].copy_from_slice(&world);
        if let (WheelKind::Caster, Some(v)) = (wheel.kind, wheel.variable) {
            row[v] = b.g.constant(-wheel.offset);
        }
        pfaffian.push(row);
    }
    for r in &robot.rows {
        let row = r.iter().map(|e| b.expr(e)).collect::<Result<Vec<_>, _>>()?;
        pfaffian.push(row);
    }

    let samples = samples(robot, 12, 7);
    let (annihilator, inputs, construction) = if robot.rows.is_empty() {
        let flat: Vec<Id> = no_slip.iter().flatten().copied().collect();
        let evals: Vec<Vec<f64>> = samples.iter().map(|q| values(&b.g, &flat, q)).collect();
        let as_rows = |v: &[f64]| v.chunks(3).map(<[f64]>::to_vec).collect::<Vec<_>>();
        let rho = evals
            .iter()
            .map(|v| rank(&as_rows(v), 1e-9))
            .max()
            .unwrap_or(0);
        let pair = first_independent_pair(&evals);
        let sigma = kernel_basis(&mut b.g, &no_slip, rho, pair);
        let (at, names) = wheel_annihilator(&mut b, &sigma);
        (at, names, Construction::Wheels { rank: rho })
    } else {
        let flat: Vec<Id> = pfaffian.iter().flatten().copied().collect();
        let home = values(&b.g, &flat, &robot.home());
        let rows: Vec<Vec<f64>> = home.chunks(n).map(<[f64]>::to_vec).collect();
        let piv = pivots(&rows, 1e-9);
        let (at, det) = eliminate(&mut b.g, &pfaffian, &piv, n);
        let pcols: Vec<usize> = piv.iter().map(|p| p.1).collect();
        let names = (0..n)
            .filter(|j| !pcols.contains(j))
            .map(|j| format!("{}_rate", robot.variables[j].name))
            .collect();
        (at, names, Construction::Elimination { pivots: pcols, det })
    };

    let nu = inputs.len();
    let wheel_speeds = (0..wheels.len())
        .map(|w| {
            let roll = b.rolling_row(w);
            (0..nu)
                .map(|k| {
                    let col: Vec<Id> = (0..3).map(|i| annihilator[i][k]).collect();
                    let tw = b.body_twist(&col);
                    b.dot(&roll, &tw)
                })
                .collect()
        })
        .collect();
    let point = b.point();
    let point_jacobian = b.through_annihilator(&point, &annihilator);
    let task_pose = b.task_pose()?;
    let task_jacobian = b.through_annihilator(&task_pose, &annihilator);
    Ok(MobileModel {
        graph: b.g,
        names: robot.names(),
        inputs,
        pfaffian,
        annihilator,
        no_slip,
        steered_rows,
        wheel_speeds,
        point,
        point_jacobian,
        task_pose,
        task_jacobian,
        construction,
    })
}

/// The first pair of rows whose cross product is nonzero at every sample.
fn first_independent_pair(evals: &[Vec<f64>]) -> (usize, usize) {
    let k = evals.first().map_or(0, |v| v.len() / 3);
    for i in 0..k {
        for j in i + 1..k {
            let ok = evals.iter().all(|v| {
                let (a, b) = (&v[3 * i..3 * i + 3], &v[3 * j..3 * j + 3]);
                let c = [
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ];
                c.iter().map(|x| x * x).sum::<f64>() > 1e-12
            });
            if ok {
                return (i, j);
            }
        }
    }
    (0, 1)
}

/// Ã from the body-frame kernel Σ: posture rows R(φ) Σ, steering and arm
/// rates as inputs, caster angles from their no-slip rows.
fn wheel_annihilator(b: &mut Builder, sigma: &NodeMatrix) -> (NodeMatrix, Vec<String>) {
    let robot = b.robot;
    let n = robot.dim();
    let m = sigma[0].len();
    let mut names: Vec<String> = match m {
        3 => vec!["vx".into(), "vy".into(), "omega".into()],
        2 => vec!["v".into(), "omega".into()],
        1 => vec!["eta".into()],
        _ => Vec::new(),
    };
    let free: Vec<usize> = robot
        .wheels
        .iter()
        .filter(|w| w.kind == WheelKind::Steered)
        .filter_map(|w| w.variable)
        .chain(robot.arm_offset..n)
        .collect();
    names.extend(
        free.iter()
            .map(|&j| format!("{}_rate", robot.variables[j].name)),
    );
    let nu = names.len();
    let z = b.g.zero();
    let mut at = vec![vec![z; nu]; n];
    for k in 0..m {
        let body: Vec<Id> = (0..3).map(|i| sigma[i][k]).collect();
        // the posture rate R(φ) Σ_k
        let phi = b.g.joint(2);
        let (s, c) = (b.g.sin(phi), b.g.cos(phi));
        let (a0, a1) = (b.g.mul(c, body[0]), b.g.mul(s, body[1]));
        let (b0, b1) = (b.g.mul(s, body[0]), b.g.mul(c, body[1]));
        at[0][k] = b.g.sub(a0, a1);
        at[1][k] = b.g.add(b0, b1);
        at[2][k] = body[2];
        for (w, wheel) in robot.wheels.iter().enumerate() {
            if let (WheelKind::Caster, Some(v)) = (wheel.kind, wheel.variable) {
                let row = b.no_slip_row(w);
                let rate = b.dot(&row, &body);
                let d = b.g.constant(1.0 / wheel.offset);
                at[v][k] = b.g.mul(rate, d);
            }
        }
    }
    for (k, &j) in free.iter().enumerate() {
        at[j][m + k] = b.g.one();
    }
    (at, names)
}

/// Ã = [−A_P⁻¹ A_F; I] (rows in θ order) by Gauss–Jordan on the independent
/// rows with the pivot columns of `piv`; returns Ã and the pivots' product.
fn eliminate(g: &mut Graph, a: &NodeMatrix, piv: &[(usize, usize)], n: usize) -> (NodeMatrix, Id) {
    let pcols: Vec<usize> = piv.iter().map(|p| p.1).collect();
    let fcols: Vec<usize> = (0..n).filter(|j| !pcols.contains(j)).collect();
    let mut m: Vec<Vec<Id>> = piv.iter().map(|p| a[p.0].clone()).collect();
    let mut det = g.one();
    for k in 0..m.len() {
        let pc = pcols[k];
        let pivot = m[k][pc];
        det = g.mul(det, pivot);
        let row: Vec<Id> = m[k].iter().map(|&v| g.div(v, pivot)).collect();
        m[k].clone_from(&row);
        for (i, other) in m.iter_mut().enumerate() {
            if i != k {
                let f = other[pc];
                for (o, r) in other.iter_mut().zip(&row) {
                    let t = g.mul(f, *r);
                    *o = g.sub(*o, t);
                }
            }
        }
    }
    let z = g.zero();
    let mut at = vec![vec![z; fcols.len()]; n];
    for (k, &f) in fcols.iter().enumerate() {
        at[f][k] = g.one();
        for (r, &pc) in pcols.iter().enumerate() {
            at[pc][k] = g.neg(m[r][f]);
        }
    }
    (at, det)
}
