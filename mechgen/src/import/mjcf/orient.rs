//! Rigid transforms of MJCF frames: unit quaternions `[w, x, y, z]` (MuJoCo's
//! convention) from every orientation form of an element (`quat`,
//! `axisangle`, `euler` with `<compiler eulerseq>`, `xyaxes`, `zaxis`), and the
//! products needed to place anchors at `qpos0`.

/// A unit quaternion `[w, x, y, z]`.
pub type Quat = [f64; 4];

/// The identity rotation.
pub const IDENTITY: Quat = [1.0, 0.0, 0.0, 0.0];

/// `q` scaled to unit norm (`None` for a zero quaternion).
pub fn normalized(q: [f64; 4]) -> Option<Quat> {
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    (n > 1e-15).then(|| q.map(|x| x / n))
}

/// `v / |v|` (`None` for a zero vector).
pub fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(v, v).sqrt();
    (n > 1e-15).then(|| v.map(|x| x / n))
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The rotation by `angle` (radians) about the unit vector `axis`.
pub fn axis_angle(axis: [f64; 3], angle: f64) -> Quat {
    let (s, c) = (0.5 * angle).sin_cos();
    [c, axis[0] * s, axis[1] * s, axis[2] * s]
}

/// The Hamilton product `a b` (rotate by `b`, then by `a`, in `a`'s frame).
pub fn mul(a: Quat, b: Quat) -> Quat {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// The inverse rotation.
pub fn conj(q: Quat) -> Quat {
    [q[0], -q[1], -q[2], -q[3]]
}

/// `v` rotated by `q`.
pub fn rotate(q: Quat, v: [f64; 3]) -> [f64; 3] {
    let u = [q[1], q[2], q[3]];
    let t = cross(u, v).map(|x| 2.0 * x);
    let ut = cross(u, t);
    [
        v[0] + q[0] * t[0] + ut[0],
        v[1] + q[0] * t[1] + ut[1],
        v[2] + q[0] * t[2] + ut[2],
    ]
}

/// Euler angles (radians) about the axes named by `seq` (three of `xyzXYZ`):
/// lower case about the rotating axes (intrinsic, post-multiplied), upper
/// case about the fixed ones (extrinsic, pre-multiplied), as MuJoCo's
/// `<compiler eulerseq>`.
pub fn euler(angles: [f64; 3], seq: &str) -> Quat {
    let mut q = IDENTITY;
    for (c, a) in seq.chars().zip(angles) {
        let axis = match c.to_ascii_lowercase() {
            'x' => [1.0, 0.0, 0.0],
            'y' => [0.0, 1.0, 0.0],
            _ => [0.0, 0.0, 1.0],
        };
        let r = axis_angle(axis, a);
        q = if c.is_ascii_lowercase() {
            mul(q, r)
        } else {
            mul(r, q)
        };
    }
    q
}

/// The rotation whose frame has x along `x` and y along `y` made orthogonal
/// to it (`xyaxes`); `None` when they are zero or parallel.
pub fn xy_axes(x: [f64; 3], y: [f64; 3]) -> Option<Quat> {
    let x = unit(x)?;
    let d = dot(x, y);
    let y = unit([y[0] - d * x[0], y[1] - d * x[1], y[2] - d * x[2]])?;
    Some(from_columns(x, y, cross(x, y)))
}

/// The smallest rotation that turns the z axis onto `z` (`zaxis`); a half
/// turn about x for `-z`, as MuJoCo.
pub fn z_axis(z: [f64; 3]) -> Option<Quat> {
    let z = unit(z)?;
    let axis = cross([0.0, 0.0, 1.0], z);
    let s = dot(axis, axis).sqrt();
    let angle = s.atan2(z[2]);
    let axis = if s < 1e-10 {
        [1.0, 0.0, 0.0]
    } else {
        axis.map(|a| a / s)
    };
    Some(axis_angle(axis, angle))
}

/// The quaternion of the rotation matrix with columns `x`, `y`, `z`.
fn from_columns(x: [f64; 3], y: [f64; 3], z: [f64; 3]) -> Quat {
    let (m00, m11, m22) = (x[0], y[1], z[2]);
    let trace = m00 + m11 + m22;
    let q = if trace > 0.0 {
        let s = 2.0 * (1.0 + trace).sqrt();
        [
            0.25 * s,
            (y[2] - z[1]) / s,
            (z[0] - x[2]) / s,
            (x[1] - y[0]) / s,
        ]
    } else if m00 > m11 && m00 > m22 {
        let s = 2.0 * (1.0 + m00 - m11 - m22).sqrt();
        [
            (y[2] - z[1]) / s,
            0.25 * s,
            (y[0] + x[1]) / s,
            (z[0] + x[2]) / s,
        ]
    } else if m11 > m22 {
        let s = 2.0 * (1.0 + m11 - m00 - m22).sqrt();
        [
            (z[0] - x[2]) / s,
            (y[0] + x[1]) / s,
            0.25 * s,
            (z[1] + y[2]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + m22 - m00 - m11).sqrt();
        [
            (x[1] - y[0]) / s,
            (z[0] + x[2]) / s,
            (z[1] + y[2]) / s,
            0.25 * s,
        ]
    };
    normalized(q).unwrap_or(IDENTITY)
}

/// The axis and angle (radians, in [0, π]) of `q`; `None` for the identity.
pub fn to_axis_angle(q: Quat) -> Option<([f64; 3], f64)> {
    let q = if q[0] < 0.0 { q.map(|x| -x) } else { q };
    let v = [q[1], q[2], q[3]];
    let s = dot(v, v).sqrt();
    if s == 0.0 {
        return None;
    }
    Some((v.map(|x| x / s), 2.0 * s.atan2(q[0])))
}

/// A rigid transform: position, then rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The origin, in the parent frame.
    pub pos: [f64; 3],
    /// The orientation relative to the parent frame.
    pub quat: Quat,
}

impl Frame {
    /// The parent frame itself.
    pub const IDENTITY: Frame = Frame {
        pos: [0.0; 3],
        quat: IDENTITY,
    };

    /// `self · child`: the child frame placed in this frame.
    pub fn then(&self, child: &Frame) -> Frame {
        let r = rotate(self.quat, child.pos);
        Frame {
            pos: [self.pos[0] + r[0], self.pos[1] + r[1], self.pos[2] + r[2]],
            quat: mul(self.quat, child.quat),
        }
    }

    /// `self⁻¹`.
    pub fn inverse(&self) -> Frame {
        let q = conj(self.quat);
        Frame {
            pos: rotate(q, self.pos).map(|x| -x),
            quat: q,
        }
    }

    /// The point `p` of this frame, in the parent frame.
    pub fn point(&self, p: [f64; 3]) -> [f64; 3] {
        self.then(&Frame {
            pos: p,
            quat: IDENTITY,
        })
        .pos
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rotation matrices written out, as a direct computation to compare with.
    fn rx(a: f64) -> [[f64; 3]; 3] {
        let (s, c) = a.sin_cos();
        [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
    }
    fn ry(a: f64) -> [[f64; 3]; 3] {
        let (s, c) = a.sin_cos();
        [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    }
    fn rz(a: f64) -> [[f64; 3]; 3] {
        let (s, c) = a.sin_cos();
        [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    }
    fn matmul(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        m
    }
    /// The matrix of `q`, column j = q e_j q*.
    fn matrix(q: Quat) -> [[f64; 3]; 3] {
        let mut m = [[0.0; 3]; 3];
        for j in 0..3 {
            let mut e = [0.0; 3];
            e[j] = 1.0;
            let c = rotate(q, e);
            for i in 0..3 {
                m[i][j] = c[i];
            }
        }
        m
    }
    fn assert_close(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) {
        for i in 0..3 {
            for j in 0..3 {
                assert!((a[i][j] - b[i][j]).abs() < 1e-14, "{a:?} != {b:?}");
            }
        }
    }

    #[test]
    fn intrinsic_and_extrinsic_euler_sequences_are_the_matrix_products() {
        let (a, b, c) = (0.3, -1.1, 2.4);
        let intrinsic = matmul(matmul(rx(a), ry(b)), rz(c));
        assert_close(matrix(euler([a, b, c], "xyz")), intrinsic);
        let extrinsic = matmul(matmul(rz(c), ry(b)), rx(a));
        assert_close(matrix(euler([a, b, c], "XYZ")), extrinsic);
        // Cassie's `zyx`
        assert_close(
            matrix(euler([a, b, c], "zyx")),
            matmul(matmul(rz(a), ry(b)), rx(c)),
        );
    }

    #[test]
    fn axis_angle_is_rodrigues() {
        let k = unit([1.0, -2.0, 0.5]).unwrap();
        let t = 0.7_f64;
        let kx = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
        let kk = matmul(kx, kx);
        let mut r = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let id = if i == j { 1.0 } else { 0.0 };
                r[i][j] = id + t.sin() * kx[i][j] + (1.0 - t.cos()) * kk[i][j];
            }
        }
        assert_close(matrix(axis_angle(k, t)), r);
        let (axis, angle) = to_axis_angle(axis_angle(k, t)).unwrap();
        assert!((angle - t).abs() < 1e-15 && (dot(axis, k) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn xyaxes_are_the_columns_and_zaxis_turns_z_onto_the_vector() {
        // y not orthogonal to x: made so; z = x × y
        let q = xy_axes([0.0, 0.0, -1.0], [0.3, 1.0, 0.0]).unwrap();
        let m = matrix(q);
        let y = unit([0.3, 1.0, 0.0]).unwrap();
        assert_close(m, [[0.0, y[0], y[1]], [0.0, y[1], -y[0]], [-1.0, 0.0, 0.0]]);
        for z in [[1.0, 2.0, -0.5], [0.0, 0.0, -3.0], [0.0, 0.0, 2.0]] {
            let q = z_axis(z).unwrap();
            let u = unit(z).unwrap();
            let got = rotate(q, [0.0, 0.0, 1.0]);
            assert!((0..3).all(|i| (got[i] - u[i]).abs() < 1e-15), "{got:?}");
            // the smallest rotation: its axis is perpendicular to z and to the target
            if let Some((axis, _)) = to_axis_angle(q) {
                assert!(axis[2].abs() < 1e-15 && dot(axis, u).abs() < 1e-15);
            }
        }
        assert!(xy_axes([1.0, 0.0, 0.0], [2.0, 0.0, 0.0]).is_none());
    }

    #[test]
    fn frames_compose_and_invert() {
        let a = Frame {
            pos: [0.1, -0.2, 0.3],
            quat: euler([0.4, 0.5, -0.6], "xyz"),
        };
        let b = Frame {
            pos: [1.0, 2.0, -1.0],
            quat: axis_angle([0.0, 1.0, 0.0], 1.2),
        };
        let back = a.then(&b).then(&b.inverse());
        assert!((0..3).all(|i| (back.pos[i] - a.pos[i]).abs() < 1e-15));
        assert_close(matrix(back.quat), matrix(a.quat));
        let p = a.point([0.0, 0.0, 1.0]);
        let m = matrix(a.quat);
        assert!((0..3).all(|i| (p[i] - a.pos[i] - m[i][2]).abs() < 1e-15));
    }
}
