//! Frames propagated along a chain (paper Sec. 2: "propagate the kinematics
//! along the branches"), planar and spatial, as graph nodes.

use super::graph::{Graph, Id};
use super::lower::{lower_expr, LowerError};
use crate::model::{Element, Expr, JointKind, Mechanism, Rotation};

pub type Vec3 = [Id; 3];
pub type Mat3 = [[Id; 3]; 3];

/// A planar angle as a sum of symbolic terms plus a constant (literal and
/// named parts), so that a chain of rotations is one angle sum and one
/// `sin_cos` (R(a) R(b) = R(a + b)).
#[derive(Clone, Debug, Default)]
pub struct Angle {
    terms: Vec<Id>,
    named: Vec<Id>,
    offset: f64,
}

impl Angle {
    fn add_term(&mut self, g: &Graph, id: Id) {
        match (g.value(id), g.const_value(id)) {
            (Some(v), _) => self.offset += v,
            (None, Some(_)) => {
                self.named.push(id);
                self.named.sort();
            }
            (None, None) => {
                self.terms.push(id);
                self.terms.sort();
            }
        }
    }

    pub fn node(&self, g: &mut Graph) -> Id {
        let sum = g.sum(&self.terms);
        let named = g.sum(&self.named);
        let offset = g.constant(self.offset);
        let constant = g.add(named, offset);
        g.add(sum, constant)
    }
}

/// Where a joint sits, recorded while its chain is propagated: the geometric
/// Jacobian's column for it needs p_E − p_j and its axis in the base frame.
/// A coupled joint is recorded under its master, with its multiplier k: its
/// column times k adds into the master's.
#[derive(Clone, Debug)]
pub struct JointFrame {
    /// The joint of θ whose column this is (the master of a coupled joint).
    pub joint: usize,
    /// ∂θ_here/∂θ_joint: `None` for the joint itself, k for a coupled joint.
    pub multiplier: Option<Id>,
    pub kind: JointKind,
    /// How many translation steps of the chain come before the joint, so that
    /// p_E − p_j is the sum of the steps after it (a suffix sum, shared by
    /// all joints and by the end-frame position).
    pub step: usize,
    /// Unit axis in the base frame (rotation axis, or direction of translation).
    pub axis: Vec3,
}

/// The orientation of a frame in the base frame.
#[derive(Clone, Debug)]
pub enum Orientation {
    Planar(Angle),
    Spatial(Mat3),
}

/// A frame in the base frame: its orientation, and its origin as the list of
/// translation steps R_k t_k taken so far (z = 0 in the plane).
#[derive(Clone, Debug)]
pub struct Frame {
    pub orientation: Orientation,
    pub steps: Vec<Vec3>,
}

impl Frame {
    pub fn identity(g: &mut Graph, planar: bool) -> Frame {
        let orientation = if planar {
            Orientation::Planar(Angle::default())
        } else {
            let (zero, one) = (g.zero(), g.one());
            let mut r = [[zero; 3]; 3];
            for (i, row) in r.iter_mut().enumerate() {
                row[i] = one;
            }
            Orientation::Spatial(r)
        };
        Frame {
            orientation,
            steps: Vec::new(),
        }
    }

    /// Σ_{i ≥ k} steps_i for every k (and the zero vector at the end): entry 0
    /// is the origin, entry k the vector from the point after step k−1 to it.
    pub fn suffix_sums(&self, g: &mut Graph) -> Vec<Vec3> {
        let zero = g.zero();
        let mut sums = vec![[zero; 3]; self.steps.len() + 1];
        for i in (0..self.steps.len()).rev() {
            let next = sums[i + 1];
            sums[i] = [0, 1, 2].map(|k| g.add(self.steps[i][k], next[k]));
        }
        sums
    }

    /// A vector of this frame expressed in the base frame: R v.
    pub fn rotate(&self, g: &mut Graph, v: Vec3) -> Vec3 {
        match &self.orientation {
            Orientation::Planar(angle) => {
                let a = angle.node(g);
                let (c, s) = (g.cos(a), g.sin(a));
                let (cx, sy) = (g.mul(c, v[0]), g.mul(s, v[1]));
                let (sx, cy) = (g.mul(s, v[0]), g.mul(c, v[1]));
                [g.sub(cx, sy), g.add(sx, cy), v[2]]
            }
            Orientation::Spatial(rotation) => mat_vec(g, rotation, v),
        }
    }

    fn translate(&mut self, g: &mut Graph, t: Vec3) {
        let d = self.rotate(g, t);
        if d.iter().any(|&x| g.value(x) != Some(0.0)) {
            self.steps.push(d);
        }
    }

    /// Apply one chain element of `m`; joints are recorded in `joint_frames`.
    pub fn apply(
        &mut self,
        g: &mut Graph,
        element: &Element,
        m: &Mechanism,
        joint_frames: &mut Vec<JointFrame>,
    ) -> Result<(), LowerError> {
        match element {
            Element::Translate(t) => {
                let t = lower3(g, t)?;
                self.translate(g, t);
            }
            Element::Rotate(rot) => match (&mut self.orientation, rot) {
                (Orientation::Planar(angle), Rotation::Planar(a)) => {
                    let a = lower_expr(g, a)?;
                    angle.add_term(g, a);
                }
                (Orientation::Spatial(r), rot) => {
                    let e = spatial_rotation(g, rot)?;
                    *r = mat_mul(g, r, &e);
                }
                (Orientation::Planar(_), _) => {
                    return Err(LowerError(
                        "a spatial rotation in a planar mechanism".into(),
                    ))
                }
            },
            Element::Joint(j) => {
                let joint = &m.joints[*j];
                let q = g.joint(*j);
                let axis = JointAxis {
                    kind: joint.kind,
                    axis: joint.axis,
                    definition: joint.axis_definition.as_ref(),
                };
                self.move_joint(g, &axis, q, (*j, None), joint_frames)?;
            }
            Element::Coupled(c) => {
                let coupled = &m.coupled[*c];
                let (k, q) = coupled_value(g, m, *c)?;
                let axis = JointAxis {
                    kind: coupled.kind,
                    axis: coupled.axis,
                    definition: coupled.axis_definition.as_ref(),
                };
                self.move_joint(g, &axis, q, (coupled.master, Some(k)), joint_frames)?;
            }
        }
        Ok(())
    }

    /// Moves the frame by the joint value `q` about or along `joint`'s axis,
    /// recording the joint's place for the Jacobian column of `column`
    /// (the joint of θ, and the multiplier of a coupled joint).
    fn move_joint(
        &mut self,
        g: &mut Graph,
        joint: &JointAxis,
        q: Id,
        (column, multiplier): (usize, Option<Id>),
        joint_frames: &mut Vec<JointFrame>,
    ) -> Result<(), LowerError> {
        let local: Vec3 = match joint.definition {
            Some(d) => {
                let d = lower3(g, d)?;
                normalise(g, d)
            }
            None => joint.axis.map(|a| g.rotation_entry(a)),
        };
        let axis = self.rotate(g, local);
        joint_frames.push(JointFrame {
            joint: column,
            multiplier,
            kind: joint.kind,
            step: self.steps.len(),
            axis,
        });
        match joint.kind {
            JointKind::Prismatic => {
                let t = local.map(|a| g.mul(a, q));
                self.translate(g, t);
            }
            JointKind::Revolute => match &mut self.orientation {
                Orientation::Planar(angle) => angle.add_term(g, q),
                Orientation::Spatial(r) => {
                    let e = match joint.definition {
                        Some(_) => rodrigues(g, local, q),
                        None => axis_rotation(g, joint.axis, q),
                    };
                    *r = mat_mul(g, r, &e);
                }
            },
        }
        Ok(())
    }
}

/// What moving a frame needs of a joint, of θ or coupled.
struct JointAxis<'a> {
    kind: JointKind,
    axis: [f64; 3],
    definition: Option<&'a [Expr; 3]>,
}

/// The multiplier k and the value k θ_master + c of coupled joint `c` of `m`
/// as nodes. k and c written as numbers are named constants of the generated
/// code (`RIGHT_MULTIPLIER`, folded when 0 or ±1); expressions of parameters
/// are lowered as written.
pub fn coupled_value(g: &mut Graph, m: &Mechanism, c: usize) -> Result<(Id, Id), LowerError> {
    let coupled = &m.coupled[c];
    let mut node = |which: u32, e: &Expr| match e {
        Expr::Num(v) => Ok(g.coupling(c, which, *v)),
        e => lower_expr(g, e),
    };
    let k = node(0, &coupled.multiplier)?;
    let offset = node(1, &coupled.offset)?;
    let master = g.joint(coupled.master);
    let scaled = g.mul(k, master);
    Ok((k, g.add(scaled, offset)))
}

fn lower3(g: &mut Graph, v: &[Expr; 3]) -> Result<Vec3, LowerError> {
    Ok([
        lower_expr(g, &v[0])?,
        lower_expr(g, &v[1])?,
        lower_expr(g, &v[2])?,
    ])
}

pub fn mat_vec(g: &mut Graph, m: &Mat3, v: Vec3) -> Vec3 {
    [g.dot(&m[0], &v), g.dot(&m[1], &v), g.dot(&m[2], &v)]
}

pub fn mat_mul(g: &mut Graph, a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = *a;
    for (i, row) in out.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let col = [b[0][j], b[1][j], b[2][j]];
            *entry = g.dot(&a[i], &col);
        }
    }
    out
}

pub fn cross(g: &mut Graph, a: Vec3, b: Vec3) -> Vec3 {
    let mut out = a;
    for (k, o) in out.iter_mut().enumerate() {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let p = g.mul(a[i], b[j]);
        let q = g.mul(a[j], b[i]);
        *o = g.sub(p, q);
    }
    out
}

/// Rotation about a principal axis `k` (0 = x, 1 = y, 2 = z) by an angle node.
fn principal(g: &mut Graph, k: usize, angle: Id) -> Mat3 {
    let (c, s) = (g.cos(angle), g.sin(angle));
    let ns = g.neg(s);
    let (zero, one) = (g.zero(), g.one());
    let mut r = [[zero; 3]; 3];
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    r[k][k] = one;
    r[i][i] = c;
    r[j][j] = c;
    r[i][j] = ns;
    r[j][i] = s;
    r
}

/// Rotation by `angle` about a constant unit axis: an elementary rotation when
/// the axis is a (signed) principal axis, Rodrigues' formula otherwise.
pub(crate) fn axis_rotation(g: &mut Graph, axis: [f64; 3], angle: Id) -> Mat3 {
    for k in 0..3 {
        let others_zero = (0..3).filter(|&i| i != k).all(|i| axis[i] == 0.0);
        if others_zero && axis[k].abs() == 1.0 {
            let a = if axis[k] < 0.0 { g.neg(angle) } else { angle };
            return principal(g, k, a);
        }
    }
    let a = axis.map(|v| g.constant(v));
    rodrigues(g, a, angle)
}

/// R = c I + s [a]× + (1 − c) a aᵀ.
fn rodrigues(g: &mut Graph, a: Vec3, angle: Id) -> Mat3 {
    let (c, s) = (g.cos(angle), g.sin(angle));
    let one = g.one();
    let v = g.sub(one, c);
    let mut r = [[c; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let aa = g.mul(a[i], a[j]);
            let outer = g.mul(v, aa);
            let diag = if i == j { c } else { g.zero() };
            // [a]× entry (i, j): −ε_ijk a_k.
            let skew = match (i, j) {
                (0, 1) => g.neg(a[2]),
                (0, 2) => a[1],
                (1, 0) => a[2],
                (1, 2) => g.neg(a[0]),
                (2, 0) => g.neg(a[1]),
                (2, 1) => a[0],
                _ => g.zero(),
            };
            let sk = g.mul(s, skew);
            let t = g.add(diag, sk);
            *entry = g.add(t, outer);
        }
    }
    r
}

fn spatial_rotation(g: &mut Graph, rot: &Rotation) -> Result<Mat3, LowerError> {
    Ok(match rot {
        Rotation::Planar(a) => {
            let a = lower_expr(g, a)?;
            principal(g, 2, a)
        }
        Rotation::Rpy(rpy) => {
            let [r, p, y] = lower3(g, rpy)?;
            let (rz, ry, rx) = (principal(g, 2, y), principal(g, 1, p), principal(g, 0, r));
            let zy = mat_mul(g, &rz, &ry);
            mat_mul(g, &zy, &rx)
        }
        Rotation::AxisAngle { axis, angle } => {
            let axis = lower3(g, axis)?;
            let angle = lower_expr(g, angle)?;
            match axis.map(|a| g.value(a)) {
                [Some(x), Some(y), Some(z)] => axis_rotation(g, [x, y, z], angle),
                _ => {
                    let n = normalise(g, axis);
                    rodrigues(g, n, angle)
                }
            }
        }
        Rotation::ZAlong(d) => {
            let d = lower3(g, d)?;
            z_along(g, d)
        }
    })
}

fn normalise(g: &mut Graph, v: Vec3) -> Vec3 {
    let n2 = g.dot(&v, &v);
    let n = g.sqrt(n2);
    v.map(|x| g.div(x, n))
}

/// The smallest rotation taking z onto the direction d: with u = d/|d|,
/// v = z × u and c = u_z, R = I + [v]× + [v]×² / (1 + c). For d along −z
/// (no smallest rotation) the constant case turns by π about x.
fn z_along(g: &mut Graph, d: Vec3) -> Mat3 {
    if let [Some(x), Some(y), Some(z)] = d.map(|a| g.value(a)) {
        let n = (x * x + y * y + z * z).sqrt();
        let (ux, uy, uz) = (x / n, y / n, z / n);
        if uz < -1.0 + 1e-12 {
            let pi = g.constant(std::f64::consts::PI);
            return principal(g, 0, pi);
        }
        let k = 1.0 / (1.0 + uz);
        // v = (−u_y, u_x, 0)
        let (vx, vy) = (-uy, ux);
        let m = [
            [1.0 - k * vy * vy, k * vx * vy, vy],
            [k * vx * vy, 1.0 - k * vx * vx, -vx],
            [-vy, vx, 1.0 - k * (vx * vx + vy * vy)],
        ];
        return m.map(|row| row.map(|v| g.rotation_entry(v)));
    }
    let u = normalise(g, d);
    let one = g.one();
    let (vx, vy) = (g.neg(u[1]), u[0]);
    let den = g.add(one, u[2]);
    let k = g.div(one, den);
    let vxx = g.mul(vx, vx);
    let vyy = g.mul(vy, vy);
    let vxy = g.mul(vx, vy);
    let kvxy = g.mul(k, vxy);
    let kvyy = g.mul(k, vyy);
    let kvxx = g.mul(k, vxx);
    let both = g.add(vxx, vyy);
    let kboth = g.mul(k, both);
    let nvx = g.neg(vx);
    let nvy = g.neg(vy);
    [
        [g.sub(one, kvyy), kvxy, vy],
        [kvxy, g.sub(one, kvxx), nvx],
        [nvy, vx, g.sub(one, kboth)],
    ]
}
