//! Hand-written baselines, timed in `bench-summary` next to the generated
//! code (method `"hand-written"`) after agreeing with it to 1e-12 at every
//! configuration the bench cycles through:
//!
//! * [`four_bar_pose_and_jbar`]: the four-bar's task pose and J̄ with all four
//!   angles given, in the vector form of the paper's Sec. 3.2 (eq. 16–24),
//!   one `sin_cos` per absolute angle and the 3×3 solve by substitution;
//! * [`four_bar_closed_form`]: from θ1 alone, the passive angles by the
//!   circle–circle intersection (Remark 2), then the pose and J̄ reusing the
//!   intersection's vectors;
//! * [`panda_fk_and_jacobian`]: the Panda's flange pose and 6×7 geometric
//!   Jacobian, the URDF's joint origins (each a rotation of ±π/2 about x, a
//!   permutation of the frame's axes) and the columns `[z_i × (p_e − p_i); z_i]`.

use super::{job, Job, CONFIGS};
use std::hint::black_box as bb;

/// Agreement required between a hand-written baseline and the generated code.
pub const TOLERANCE: f64 = 1e-12;

/// The four-bar's links (mechanisms/four_bar.yaml): ground l0, crank l1,
/// rocker l2, coupler to the rocker's pin l3, pin to the task frame l4.
const L0: f64 = 1.0;
const L1: f64 = 1.2;
const L2: f64 = 1.4;
const L3: f64 = 0.6;
const L4: f64 = 1.4;

/// z × v for a planar vector (eq. 16–17).
fn perp(v: [f64; 2]) -> [f64; 2] {
    [-v[1], v[0]]
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// Task pose `[x, y, phi]` (eq. 11–12) and J̄ (3×1, eq. 8) of the four-bar at
/// `q = [θ1, θ2, θ3, θ4]`; `None` at an actuator singularity (det J_cp = 0).
///
/// The chains' vectors p_1E, p_3E, p_2E, p_4E of eq. 18–21; the constraint
/// rows of eq. 22–24 (A = [I −I]) with θ̇1 = 1 are
/// `p_1E + p_3E θ̇3 = p_2E θ̇2 + p_4E θ̇4` (after z×, which is invertible) and
/// `1 + θ̇3 = θ̇2 + θ̇4`; the angular row gives θ̇4, Cramer's rule the rest.
pub fn four_bar_pose_and_jbar(q: &[f64; 4]) -> Option<([f64; 3], [f64; 3])> {
    let phi = q[0] + q[2];
    let (s1, c1) = q[0].sin_cos();
    let (s13, c13) = phi.sin_cos();
    let (s2, c2) = q[1].sin_cos();
    let (s24, c24) = (q[1] + q[3]).sin_cos();
    let p3e = [(L3 + L4) * c13, (L3 + L4) * s13];
    let p1e = [L1 * c1 + p3e[0], L1 * s1 + p3e[1]];
    let p4e = [L4 * c24, L4 * s24];
    let p2e = [L2 * c2 + p4e[0], L2 * s2 + p4e[1]];
    // (p_1E − p_4E) + (p_3E − p_4E) θ̇3 − (p_2E − p_4E) θ̇2 = 0.
    let g = sub(p4e, p1e);
    let w = sub(p3e, p4e);
    let r = sub(p2e, p4e);
    let det = r[0] * w[1] - w[0] * r[1];
    if !det.is_finite() || det.abs() <= 1e-12 {
        return None;
    }
    let t3 = (r[0] * g[1] - g[0] * r[1]) / det;
    let v = perp([p1e[0] + p3e[0] * t3, p1e[1] + p3e[1] * t3]);
    let pose = [-0.5 * L0 + p1e[0], p1e[1], phi];
    Some((pose, [v[0], v[1], 1.0 + t3]))
}

/// The passive angles `[θ2, θ3, θ4]`, the task pose and J̄ of the four-bar
/// from θ1 alone, on the branch `sigma` (±1) of the circle–circle
/// intersection: the rocker's pin P is L3 from the crank tip a and L2 from
/// the pivot b; the coupler's rate from v_P = v_a + ω z×(P − a) ⟂ P − b.
pub fn four_bar_closed_form(t1: f64, sigma: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let (s, c) = t1.sin_cos();
    let a = [-0.5 * L0 + L1 * c, L1 * s];
    let b = [0.5 * L0, 0.0];
    let d = sub(b, a);
    let d2 = d[0] * d[0] + d[1] * d[1];
    let k = 0.5 * (L3 * L3 - L2 * L2 + d2);
    let h = sigma * (L3 * L3 * d2 - k * k).sqrt();
    let r = [(k * d[0] - h * d[1]) / d2, (k * d[1] + h * d[0]) / d2];
    let p = [a[0] + r[0], a[1] + r[1]];
    let n = sub(p, b);
    let u = r[1].atan2(r[0]);
    let t2 = n[1].atan2(n[0]);
    let passive = [t2, u - t1, u - t2];
    // The task frame: L3 + L4 along the coupler from a.
    let e = [
        a[0] + r[0] * ((L3 + L4) / L3),
        a[1] + r[1] * ((L3 + L4) / L3),
    ];
    let va = [-L1 * s, L1 * c];
    let omega = -(va[0] * n[0] + va[1] * n[1]) / (-r[1] * n[0] + r[0] * n[1]);
    let ve = [va[0] - omega * (e[1] - a[1]), va[1] + omega * (e[0] - a[0])];
    (passive, [e[0], e[1], u], [ve[0], ve[1], omega])
}

type Vec3 = [f64; 3];

fn axpy(p: &mut Vec3, k: f64, v: &Vec3) {
    for i in 0..3 {
        p[i] += k * v[i];
    }
}

fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A frame's axes (columns of R) and origin, walked along the arm.
struct Frame {
    x: Vec3,
    y: Vec3,
    z: Vec3,
    p: Vec3,
}

impl Frame {
    /// R ← R·Rx(±π/2): the axes permute, no arithmetic.
    fn rot_x_half_pi(&mut self, positive: bool) {
        let (y, z) = (self.y, self.z);
        (self.y, self.z) = if positive {
            (z, y.map(|v| -v))
        } else {
            (z.map(|v| -v), y)
        };
    }

    /// R ← R·Rz(q) from (sin q, cos q).
    fn rot_z(&mut self, s: f64, c: f64) {
        let (x, y) = (self.x, self.y);
        self.x = core::array::from_fn(|i| c * x[i] + s * y[i]);
        self.y = core::array::from_fn(|i| c * y[i] - s * x[i]);
    }
}

/// The Panda's flange position, rotation (rows) and 6×7 Jacobian `[v; ω]`
/// (rows) at `q`, by the walk along its URDF joint origins.
pub fn panda_fk_and_jacobian(q: &[f64; 7]) -> (Vec3, [Vec3; 3], [[f64; 7]; 6]) {
    let sc: [(f64, f64); 7] = core::array::from_fn(|i| q[i].sin_cos());
    let mut f = Frame {
        x: [1.0, 0.0, 0.0],
        y: [0.0, 1.0, 0.0],
        z: [0.0, 0.0, 1.0],
        p: [0.0, 0.0, 0.333],
    };
    let mut axes = [[0.0; 3]; 7];
    let mut origins = [[0.0; 3]; 7];
    for (i, &(s, c)) in sc.iter().enumerate() {
        // The origin of joint i (translate in the previous frame, then rpy).
        match i {
            0 => {}
            1 => f.rot_x_half_pi(false),
            2 => {
                let y = f.y;
                axpy(&mut f.p, -0.316, &y);
                f.rot_x_half_pi(true);
            }
            3 => {
                let x = f.x;
                axpy(&mut f.p, 0.0825, &x);
                f.rot_x_half_pi(true);
            }
            4 => {
                let (x, y) = (f.x, f.y);
                axpy(&mut f.p, -0.0825, &x);
                axpy(&mut f.p, 0.384, &y);
                f.rot_x_half_pi(false);
            }
            5 => f.rot_x_half_pi(true),
            _ => {
                let x = f.x;
                axpy(&mut f.p, 0.088, &x);
                f.rot_x_half_pi(true);
            }
        }
        axes[i] = f.z;
        origins[i] = f.p;
        f.rot_z(s, c);
    }
    let z = f.z;
    axpy(&mut f.p, 0.107, &z);
    let mut j = [[0.0; 7]; 6];
    for i in 0..7 {
        let d = core::array::from_fn(|k| f.p[k] - origins[i][k]);
        let v = cross(&axes[i], &d);
        for k in 0..3 {
            j[k][i] = v[k];
            j[3 + k][i] = axes[i][k];
        }
    }
    let rotation = core::array::from_fn(|r| [f.x[r], f.y[r], f.z[r]]);
    (f.p, rotation, j)
}

fn agree(what: &str, a: &[f64], b: &[f64]) {
    let err = generated_tests::max_diff(a, b);
    assert!(
        err <= TOLERANCE,
        "{what}: hand-written and generated differ by {err:e} (> {TOLERANCE:e})"
    );
}

/// The configurations of `name` the bench cycles through, as arrays.
fn configs<const N: usize>(name: &str) -> Vec<[f64; N]> {
    generated_tests::configuration_arrays(name, CONFIGS, 7)
}

/// The four-bar and Panda baselines, after agreeing with the generated code.
pub fn jobs(jobs: &mut Vec<Job>) {
    use mechanisms::{four_bar as fb, panda};
    let n = CONFIGS;
    let qs: Vec<[f64; 4]> = configs("four_bar");
    for q in &qs {
        let (pose, jbar) = four_bar_pose_and_jbar(q).expect("regular");
        let (gp, gj) = fb::task_pose_and_reduced_jacobian(q).expect("regular");
        let g: Vec<f64> = [gp.x, gp.y, gp.phi]
            .into_iter()
            .chain(gj.iter().map(|r| r[0]))
            .collect();
        agree("four_bar pose + J_bar", &[pose, jbar].concat(), &g);
    }
    jobs.push(job(
        "four_bar",
        "task_pose+reduced_jacobian",
        "hand-written",
        move |iters| {
            for k in 0..iters as usize {
                bb(&four_bar_pose_and_jbar(bb(&qs[k % n])));
            }
        },
    ));

    let qs: Vec<[f64; 7]> = configs("panda");
    for q in &qs {
        let (p, r, j) = panda_fk_and_jacobian(q);
        let pose = panda::task_pose(q);
        let jg = panda::stacked_jacobian(q);
        agree("panda position", &p, &pose.position);
        agree(
            "panda rotation",
            r.as_flattened(),
            pose.rotation.as_flattened(),
        );
        agree("panda jacobian", j.as_flattened(), jg.as_flattened());
    }
    jobs.push(job("panda", "fk+jacobian", "hand-written", move |iters| {
        for k in 0..iters as usize {
            bb(&panda_fk_and_jacobian(bb(&qs[k % n])));
        }
    }));
}
