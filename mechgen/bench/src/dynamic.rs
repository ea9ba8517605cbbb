//! The paper's method as a user would write it by hand at run time, with
//! nalgebra's dynamic matrices: the model is read once into a list of fixed
//! transforms and joints per chain; each call walks the chains with
//! `Isometry3`, builds each chain's geometric Jacobian column by column in a
//! loop over its joints (reduced by S in the plane, eq. 14–15), stacks them
//! into J (eq. 22), forms J_c = Ã J and J_m = A† J as matrix products (eq. 24),
//! selects the active/passive columns (eq. 5–6) and solves J_cp X = J_ca by
//! nalgebra's general LU (QR when n_p < r), J̄ = J_ma − J_mp X (eq. 8).
//!
//! Honest, not tuned: the allocations are the ones this style needs (the
//! `DMatrix` results); the constant transforms are precomputed.

use mechgen::model::{Constrain, Element, JointKind, Mechanism, Rotation, Space};
use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3,
};

/// One step of a chain: a constant transform, or a joint.
#[derive(Clone, Debug)]
enum Step {
    Fixed(Isometry3<f64>),
    Joint {
        index: usize,
        kind: JointKind,
        axis: Unit<Vector3<f64>>,
    },
}

/// The hand-written runtime model.
#[derive(Clone, Debug)]
pub struct DynamicModel {
    pub planar: bool,
    pub tw: usize,
    pub n: usize,
    chains: Vec<Vec<Step>>,
    chain_joints: Vec<Vec<usize>>,
    chain_kinds: Vec<Vec<JointKind>>,
    pub active: Vec<usize>,
    pub passive: Vec<usize>,
    /// Ã (r × tw·chains) and A† (tw × tw·chains).
    annihilator: DMatrix<f64>,
    pseudo_inverse: DMatrix<f64>,
    /// Selection S (3×6) for planar mechanisms.
    selection: DMatrix<f64>,
    /// Per constraint row: (reference chain, other chain, twist row).
    rows: Vec<(usize, usize, usize)>,
}

/// A chain's frames after one walk: the end pose, and per joint its world
/// origin and axis.
pub struct Walk {
    pub end: Isometry3<f64>,
    pub origins: Vec<Vector3<f64>>,
    pub axes: Vec<Vector3<f64>>,
}

fn rotation(rot: &Rotation, params: &[f64]) -> Rotation3<f64> {
    match rot {
        Rotation::Planar(a) => Rotation3::from_axis_angle(&Vector3::z_axis(), a.eval(params)),
        Rotation::Rpy([r, p, y]) => {
            Rotation3::from_euler_angles(r.eval(params), p.eval(params), y.eval(params))
        }
        Rotation::AxisAngle { axis, angle } => {
            let a = Vector3::new(
                axis[0].eval(params),
                axis[1].eval(params),
                axis[2].eval(params),
            );
            Rotation3::from_axis_angle(&Unit::new_normalize(a), angle.eval(params))
        }
        Rotation::ZAlong(d) => {
            let d = Vector3::new(d[0].eval(params), d[1].eval(params), d[2].eval(params));
            let u = d.normalize();
            if u.z < -1.0 + 1e-12 {
                Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
            } else {
                Rotation3::rotation_between(&Vector3::z(), &u).unwrap_or_else(Rotation3::identity)
            }
        }
    }
}

impl DynamicModel {
    pub fn new(m: &Mechanism) -> DynamicModel {
        let params: Vec<f64> = m.parameters.iter().map(|p| p.value).collect();
        let planar = m.space == Space::Planar;
        let tw = m.space.twist_dim();
        let mut chains = Vec::new();
        let mut chain_joints = Vec::new();
        for chain in &m.chains {
            let mut steps = Vec::new();
            let mut fixed = Isometry3::identity();
            let mut pending = false;
            let mut joints = Vec::new();
            for e in &chain.elements {
                match e {
                    Element::Translate(t) => {
                        let v = Vector3::new(
                            t[0].eval(&params),
                            t[1].eval(&params),
                            t[2].eval(&params),
                        );
                        fixed *= Translation3::from(v);
                        pending = true;
                    }
                    Element::Rotate(r) => {
                        fixed *= UnitQuaternion::from_rotation_matrix(&rotation(r, &params));
                        pending = true;
                    }
                    Element::Joint(j) => {
                        if pending {
                            steps.push(Step::Fixed(fixed));
                            fixed = Isometry3::identity();
                            pending = false;
                        }
                        let a = m.joints[*j].axis;
                        steps.push(Step::Joint {
                            index: *j,
                            kind: m.joints[*j].kind,
                            axis: Unit::new_normalize(Vector3::new(a[0], a[1], a[2])),
                        });
                        joints.push(*j);
                    }
                    // the benchmarked mechanisms have none
                    Element::Coupled(_) => {
                        unimplemented!("the dynamic baseline has no coupled joints (`mimic:`)")
                    }
                }
            }
            if pending {
                steps.push(Step::Fixed(fixed));
            }
            chains.push(steps);
            chain_joints.push(joints);
        }
        let nch = m.chains.len();
        let mut rows = Vec::new();
        for c in &m.closures {
            let reference = c.chains[0];
            for &k in &c.chains[1..] {
                let twist_rows: Vec<usize> = match (c.constrain, m.space) {
                    (Constrain::Pose, s) => (0..s.twist_dim()).collect(),
                    (Constrain::Position, Space::Planar) => vec![0, 1],
                    (Constrain::Position, Space::Spatial) => vec![0, 1, 2],
                };
                for row in twist_rows {
                    rows.push((reference, k, row));
                }
            }
        }
        let r = rows.len();
        let mut annihilator = DMatrix::zeros(r, tw * nch);
        for (i, &(a, b, row)) in rows.iter().enumerate() {
            annihilator[(i, a * tw + row)] = 1.0;
            annihilator[(i, b * tw + row)] = -1.0;
        }
        let mut pseudo_inverse = DMatrix::zeros(tw, tw * nch);
        for row in 0..tw {
            pseudo_inverse[(row, m.end_effector * tw + row)] = 1.0;
        }
        let mut selection = DMatrix::zeros(3, 6);
        selection[(0, 0)] = 1.0;
        selection[(1, 1)] = 1.0;
        selection[(2, 5)] = 1.0;
        DynamicModel {
            planar,
            tw,
            n: m.joints.len(),
            chains,
            chain_kinds: chain_joints
                .iter()
                .map(|js| js.iter().map(|&j| m.joints[j].kind).collect())
                .collect(),
            chain_joints,
            active: m.active(),
            passive: m.passive(),
            annihilator,
            pseudo_inverse,
            selection,
            rows,
        }
    }

    pub fn constraint_count(&self) -> usize {
        self.rows.len()
    }

    /// Walk chain `c` at θ = `q`.
    pub fn walk(&self, c: usize, q: &[f64]) -> Walk {
        let mut t = Isometry3::identity();
        let mut origins = Vec::with_capacity(self.chain_joints[c].len());
        let mut axes = Vec::with_capacity(self.chain_joints[c].len());
        for step in &self.chains[c] {
            match step {
                Step::Fixed(f) => t *= f,
                Step::Joint { index, kind, axis } => {
                    origins.push(t.translation.vector);
                    axes.push(t.rotation * axis.into_inner());
                    match kind {
                        JointKind::Revolute => {
                            t *= UnitQuaternion::from_axis_angle(axis, q[*index]);
                        }
                        JointKind::Prismatic => {
                            t *= Translation3::from(axis.into_inner() * q[*index]);
                        }
                    }
                }
            }
        }
        Walk {
            end: t,
            origins,
            axes,
        }
    }

    /// The end pose of every chain (eq. 1).
    pub fn chain_poses(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        (0..self.chains.len())
            .map(|c| self.walk(c, q).end)
            .collect()
    }

    /// J (eq. 22): the chains' `S J_i` stacked, one column per joint of θ.
    pub fn stacked_jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        let tw = self.tw;
        let mut j = DMatrix::zeros(tw * self.chains.len(), self.n);
        for c in 0..self.chains.len() {
            self.place_chain_jacobian(&mut j, c, &self.walk(c, q));
        }
        j
    }

    /// Chain `c`'s `S J_c` into its rows of the stacked J (eq. 22).
    fn place_chain_jacobian(&self, j: &mut DMatrix<f64>, c: usize, w: &Walk) {
        let tw = self.tw;
        let jc = self.chain_jacobian_of(c, w);
        for (col, &joint) in self.chain_joints[c].iter().enumerate() {
            for row in 0..tw {
                j[(c * tw + row, joint)] = jc[(row, col)];
            }
        }
    }

    fn chain_jacobian_of(&self, c: usize, w: &Walk) -> DMatrix<f64> {
        let pe = w.end.translation.vector;
        let kinds = &self.chain_kinds[c];
        let mut j = DMatrix::zeros(6, w.axes.len());
        for (col, ((o, a), kind)) in w.origins.iter().zip(&w.axes).zip(kinds).enumerate() {
            let (lin, ang) = match kind {
                JointKind::Revolute => (a.cross(&(pe - o)), *a),
                JointKind::Prismatic => (*a, Vector3::zeros()),
            };
            j.fixed_view_mut::<3, 1>(0, col).copy_from(&lin);
            j.fixed_view_mut::<3, 1>(3, col).copy_from(&ang);
        }
        if self.planar {
            &self.selection * j
        } else {
            j
        }
    }

    /// J̄ = J_ma − J_mp J_cp⁻¹ J_ca (eq. 8; J_cp⁺ when n_p < r); `None` where
    /// J_cp is singular.
    pub fn reduced_jacobian(&self, q: &[f64]) -> Option<DMatrix<f64>> {
        let j = self.stacked_jacobian(q);
        let jc = &self.annihilator * &j;
        let jm = &self.pseudo_inverse * &j;
        let jca = jc.select_columns(&self.active);
        let jma = jm.select_columns(&self.active);
        if self.passive.is_empty() {
            return Some(jma);
        }
        let jcp = jc.select_columns(&self.passive);
        let jmp = jm.select_columns(&self.passive);
        crate::jbar::reduced_jacobian(&jca, jcp, jma, &jmp)
    }

    /// c(θ) (eq. 2) from the chains' end poses, in the generated row order:
    /// position differences, the planar angle wrapped, the spatial
    /// orientation as the vector of the skew part of R_ref R_kᵀ.
    fn residual_from(&self, ends: &[Isometry3<f64>]) -> DVector<f64> {
        let mut c = DVector::zeros(self.rows.len());
        for (i, &(a, b, row)) in self.rows.iter().enumerate() {
            let (ta, tb) = (&ends[a], &ends[b]);
            c[i] = if row < if self.planar { 2 } else { 3 } {
                ta.translation.vector[row] - tb.translation.vector[row]
            } else {
                let m: Matrix3<f64> = (ta.rotation * tb.rotation.inverse())
                    .to_rotation_matrix()
                    .into_inner();
                if self.planar {
                    m[(1, 0)].atan2(m[(0, 0)])
                } else {
                    match row {
                        3 => 0.5 * (m[(2, 1)] - m[(1, 2)]),
                        4 => 0.5 * (m[(0, 2)] - m[(2, 0)]),
                        _ => 0.5 * (m[(1, 0)] - m[(0, 1)]),
                    }
                }
            };
        }
        c
    }

    /// c(θ) and J_cp, one walk of the chains.
    pub fn residual_and_jcp(&self, q: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let tw = self.tw;
        let mut j = DMatrix::zeros(tw * self.chains.len(), self.n);
        let mut ends = Vec::with_capacity(self.chains.len());
        for c in 0..self.chains.len() {
            let w = self.walk(c, q);
            self.place_chain_jacobian(&mut j, c, &w);
            ends.push(w.end);
        }
        let jcp = (&self.annihilator * &j).select_columns(&self.passive);
        (self.residual_from(&ends), jcp)
    }

    pub fn residual(&self, q: &[f64]) -> DVector<f64> {
        self.residual_from(&self.chain_poses(q))
    }

    /// Newton on c(θ_a, θ_p) = 0 over θ_p from the passive values in `q`
    /// (LU steps; least squares when n_p < r); the solved θ and the
    /// iterations, or `None`.
    pub fn solve_closure(&self, q: &[f64], tol: f64, max_iter: usize) -> Option<(Vec<f64>, usize)> {
        let mut q = q.to_vec();
        for it in 0..max_iter {
            let (c, jcp) = self.residual_and_jcp(&q);
            if c.norm() <= tol {
                return Some((q, it));
            }
            let step = crate::jbar::newton_step(jcp, c)?;
            for (k, &p) in self.passive.iter().enumerate() {
                q[p] += step[k];
            }
        }
        None
    }
}
