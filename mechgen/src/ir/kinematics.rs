//! The kinematics of a mechanism as graph nodes: chain poses, per-chain and
//! stacked Jacobians, the constraint residual and the constraint and
//! manipulator Jacobians (paper eq. 1–4, 16–24, 39–44, 52–56).

use super::frames::{coupled_value, cross, Frame, JointFrame, Mat3, Orientation, Vec3};
use super::graph::{Graph, Id};
use super::lower::LowerError;
use crate::model::{Constrain, JointKind, Mechanism, RowFrame, Space};

/// A matrix of nodes, as a list of rows.
pub type NodeMatrix = Vec<Vec<Id>>;

/// The pose of a chain's end frame.
#[derive(Clone, Debug)]
pub enum Pose {
    /// `[x, y, phi]`, with phi the angle sum of the chain (not wrapped).
    Planar {
        /// x of the end frame.
        x: Id,
        /// y of the end frame.
        y: Id,
        /// The angle of the end frame.
        phi: Id,
    },
    /// Position and rotation matrix of the end frame.
    Spatial {
        /// The origin, in base coordinates.
        position: Vec3,
        /// The rotation R, rows.
        rotation: Mat3,
    },
}

impl Pose {
    /// The pose as a flat list: planar `[x, y, phi]`, spatial `[p; rows of R]`.
    pub fn flat(&self) -> Vec<Id> {
        match self {
            Pose::Planar { x, y, phi } => vec![*x, *y, *phi],
            Pose::Spatial { position, rotation } => {
                let mut v = position.to_vec();
                v.extend(rotation.iter().flatten());
                v
            }
        }
    }
}

/// One chain: its end-frame pose (eq. 1) and its Jacobian `S J_i` (eq. 16–17),
/// columns for the chain's joints in element order.
#[derive(Clone, Debug)]
pub struct ChainKinematics {
    /// The chain's name.
    pub name: String,
    /// The joints of θ it depends on, in element order of first appearance
    /// (a coupled joint's master among them).
    pub joints: Vec<usize>,
    /// The pose of its end frame.
    pub pose: Pose,
    /// Its Jacobian S J_i, twist rows × n (eq. 2).
    pub jacobian: NodeMatrix,
}

/// Everything the generator and the interpreter evaluate, over one graph.
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// The expression graph all nodes live in.
    pub graph: Graph,
    /// Planar or spatial.
    pub space: Space,
    /// Per chain: pose and Jacobian.
    pub chains: Vec<ChainKinematics>,
    /// The chain whose end frame is the task frame.
    pub end_effector: usize,
    /// c(θ) (eq. 2): per closure, per extra chain k, reference chain minus chain k.
    pub residual: Vec<Id>,
    /// Labels of the residual rows, also the rows of J_c: `chain1-chain2.x`.
    pub constraint_rows: Vec<String>,
    /// J (eq. 22): chain blocks of rows, one column per joint of θ.
    pub stacked_jacobian: NodeMatrix,
    /// J_c = Ã J (eq. 24), Ã = [I −I 0 …; I 0 −I …] per closure.
    pub constraint_jacobian: NodeMatrix,
    /// J_m = A† J (eq. 24): the end-effector chain's rows.
    pub manipulator_jacobian: NodeMatrix,
    /// The values k θ_master + c of the coupled joints (`Mechanism::coupled`).
    pub coupled: Vec<Id>,
}

impl Kinematics {
    pub(crate) fn build(m: &Mechanism) -> Result<Self, LowerError> {
        let mut g = Graph::new();
        let planar = m.space == Space::Planar;
        let tw = m.space.twist_dim();
        let n = m.joints.len();
        let mut chains = Vec::with_capacity(m.chains.len());
        let mut ends = Vec::with_capacity(m.chains.len());
        for chain in &m.chains {
            let mut frame = Frame::identity(&mut g, planar);
            let mut joint_frames = Vec::new();
            for element in &chain.elements {
                frame.apply(&mut g, element, m, &mut joint_frames)?;
            }
            let suffix = frame.suffix_sums(&mut g);
            let (chain_joints, jacobian) = chain_jacobian(&mut g, &suffix, &joint_frames, planar);
            let position = suffix[0];
            let pose = match &frame.orientation {
                Orientation::Planar(angle) => Pose::Planar {
                    x: position[0],
                    y: position[1],
                    phi: angle.node(&mut g),
                },
                Orientation::Spatial(rotation) => Pose::Spatial {
                    position,
                    rotation: *rotation,
                },
            };
            ends.push(End {
                orientation: frame.orientation,
                position,
            });
            chains.push(ChainKinematics {
                name: chain.name.clone(),
                joints: chain_joints,
                pose,
                jacobian,
            });
        }

        let zero = g.zero();
        let mut stacked = vec![vec![zero; n]; tw * chains.len()];
        for (ci, chain) in chains.iter().enumerate() {
            for (col, &j) in chain.joints.iter().enumerate() {
                for row in 0..tw {
                    stacked[ci * tw + row][j] = chain.jacobian[row][col];
                }
            }
        }

        let mut residual = Vec::new();
        let mut constraint_rows = Vec::new();
        let mut constraint_jacobian = Vec::new();
        for (ci, closure) in m.closures.iter().enumerate() {
            let reference = closure.chains[0];
            let local = closure.row_frame() == RowFrame::Reference;
            for (ki, &k) in closure.chains[1..].iter().enumerate() {
                let rows = closure.rows(m.space);
                let mut c = closure_residual(&mut g, &ends[reference], &ends[k], closure.constrain);
                let mut jc: NodeMatrix = rows
                    .iter()
                    .map(|&row| {
                        (0..n)
                            .map(|j| {
                                let a = stacked[reference * tw + row][j];
                                let b = stacked[k * tw + row][j];
                                g.sub(a, b)
                            })
                            .collect()
                    })
                    .collect();
                if let (true, Orientation::Spatial(r)) = (local, &ends[reference].orientation) {
                    let column: NodeMatrix = c.iter().map(|&v| vec![v]).collect();
                    c = in_frame(&mut g, r, &column).into_iter().flatten().collect();
                    jc = in_frame(&mut g, r, &jc);
                }
                let kept = closure.kept_rows(ki, m.space);
                for (i, &row) in rows.iter().enumerate() {
                    if !kept.contains(&row) {
                        continue;
                    }
                    residual.push(c[i]);
                    constraint_rows.push(m.constraint_row_label(ci, ki, row));
                    constraint_jacobian.push(jc[i].clone());
                }
            }
        }
        let ee = m.end_effector;
        let manipulator_jacobian = stacked[ee * tw..(ee + 1) * tw].to_vec();
        let coupled = (0..m.coupled.len())
            .map(|c| coupled_value(&mut g, m, c).map(|(_, q)| q))
            .collect::<Result<_, _>>()?;
        Ok(Kinematics {
            graph: g,
            space: m.space,
            chains,
            end_effector: ee,
            residual,
            constraint_rows,
            stacked_jacobian: stacked,
            constraint_jacobian,
            manipulator_jacobian,
            coupled,
        })
    }

    /// The task-frame pose: the end-effector chain's end frame.
    pub fn task_pose(&self) -> &Pose {
        &self.chains[self.end_effector].pose
    }
}

/// Rows of a closure (blocks of three: position, then rotation) written in the
/// frame with rotation `r`: row i of each block becomes Σ_j R_ji row_j
/// (R_refᵀ applied, [`RowFrame::Reference`]).
fn in_frame(g: &mut Graph, r: &Mat3, rows: &NodeMatrix) -> NodeMatrix {
    let mut out = Vec::with_capacity(rows.len());
    // Column i of R: the weights of row i of the block in the new frame.
    let columns: [Vec3; 3] = std::array::from_fn(|i| [r[0][i], r[1][i], r[2][i]]);
    for block in rows.chunks(3) {
        for weights in &columns[..block.len()] {
            let row = (0..block[0].len())
                .map(|col| {
                    let terms: Vec<Id> = weights
                        .iter()
                        .zip(block)
                        .map(|(&w, row)| g.mul(w, row[col]))
                        .collect();
                    terms
                        .into_iter()
                        .reduce(|a, b| g.add(a, b))
                        .unwrap_or(g.zero())
                })
                .collect();
            out.push(row);
        }
    }
    out
}

/// The end frame of a chain, for the closure residual.
struct End {
    orientation: Orientation,
    position: Vec3,
}

/// Columns of the geometric Jacobian: revolute `[ω × (p_E − p_j); ω]`,
/// prismatic `[u; 0]` (eq. 16–17, 39–41), reduced by S (eq. 15) in the plane.
/// p_E − p_j is the suffix sum of the chain's steps after the joint. A
/// coupled joint's column, times its multiplier k, adds into its master's
/// (the chain rule through θ_coupled = k θ_master + c): the columns are
/// those of the distinct joints of θ, returned in order of first appearance.
fn chain_jacobian(
    g: &mut Graph,
    suffix: &[Vec3],
    joints: &[JointFrame],
    planar: bool,
) -> (Vec<usize>, NodeMatrix) {
    let tw = if planar { 3 } else { 6 };
    let zero = g.zero();
    let one = g.one();
    let mut order: Vec<usize> = Vec::new();
    for jf in joints {
        if !order.contains(&jf.joint) {
            order.push(jf.joint);
        }
    }
    let mut jac = vec![vec![zero; order.len()]; tw];
    for jf in joints {
        let col = order.iter().position(|&j| j == jf.joint).unwrap_or(0);
        let d = suffix[jf.step];
        let column: Vec<Id> = match jf.kind {
            JointKind::Revolute => {
                if planar {
                    vec![g.neg(d[1]), d[0], one]
                } else {
                    let lin = cross(g, jf.axis, d);
                    lin.into_iter().chain(jf.axis).collect()
                }
            }
            JointKind::Prismatic => {
                if planar {
                    vec![jf.axis[0], jf.axis[1], zero]
                } else {
                    jf.axis.into_iter().chain([zero; 3]).collect()
                }
            }
        };
        for (row, v) in column.into_iter().enumerate() {
            let v = match jf.multiplier {
                Some(k) => g.mul(k, v),
                None => v,
            };
            jac[row][col] = g.add(jac[row][col], v);
        }
    }
    (order, jac)
}

/// Reference frame minus frame k: position differences, and for a pose the
/// orientation error, planar wrapped to (−π, π] by atan2 of the sine and
/// cosine of the difference (from the angle sums' own sin and cos), spatial
/// the vector of the skew part of R_ref R_kᵀ (whose derivative at a closed
/// loop is ω_ref − ω_k, so that ∂c/∂θ is exactly the J_c rows of eq. 24).
fn closure_residual(g: &mut Graph, a: &End, b: &End, constrain: Constrain) -> Vec<Id> {
    let (pa, pb) = (a.position, b.position);
    match (&a.orientation, &b.orientation) {
        (Orientation::Planar(fa), Orientation::Planar(fb)) => {
            let mut c = vec![g.sub(pa[0], pb[0]), g.sub(pa[1], pb[1])];
            if constrain == Constrain::Pose {
                let (na, nb) = (fa.node(g), fb.node(g));
                let (sa, ca, sb, cb) = (g.sin(na), g.cos(na), g.sin(nb), g.cos(nb));
                // sin(a − b) = s_a c_b − c_a s_b, cos(a − b) = c_a c_b + s_a s_b.
                let (sacb, casb) = (g.mul(sa, cb), g.mul(ca, sb));
                let (cacb, sasb) = (g.mul(ca, cb), g.mul(sa, sb));
                let s = g.sub(sacb, casb);
                let co = g.add(cacb, sasb);
                c.push(g.atan2(s, co));
            }
            c
        }
        (Orientation::Spatial(ra), Orientation::Spatial(rb)) => {
            let mut c: Vec<Id> = (0..3).map(|k| g.sub(pa[k], pb[k])).collect();
            if constrain == Constrain::Pose {
                // M = R_a R_bᵀ: M_ij = row_i(R_a) · row_j(R_b).
                let mut mm = [[g.zero(); 3]; 3];
                for (i, row) in mm.iter_mut().enumerate() {
                    for (j, e) in row.iter_mut().enumerate() {
                        *e = g.dot(&ra[i], &rb[j]);
                    }
                }
                let half = g.constant(0.5);
                for (i, j) in [(2, 1), (0, 2), (1, 0)] {
                    let d = g.sub(mm[i][j], mm[j][i]);
                    c.push(g.mul(half, d));
                }
            }
            c
        }
        _ => unreachable!("one mechanism has one space"),
    }
}
