//! The slice core of the control laws: exactness, constraints, damping, limits.

use mechgen_runtime::control::law::{
    constrained_step, damping_squared, limit_scale, scratch_len, DlsParams, Work,
};
use mechgen_runtime::control::linalg::sym_eigen;
use mechgen_runtime::control::objective::{
    joint_limit_measure, manipulability_of, tangent_gradient,
};

#[allow(clippy::too_many_arguments)]
fn step(
    j: &[f64],
    nt: usize,
    na: usize,
    c: &[f64],
    rc: usize,
    c_rank: usize,
    rhs: &[f64],
    ubar: &[f64],
    p: &DlsParams<f64>,
) -> (Vec<f64>, mechgen_runtime::control::Status<f64>) {
    let mut s = vec![0.0; scratch_len(na, nt)];
    let mut w = Work::split(&mut s, na, nt).unwrap();
    let mut u = vec![0.0; na];
    let st = constrained_step(j, nt, na, c, rc, c_rank, rhs, ubar, p, &mut w, &mut u);
    (u, st)
}

fn mul(a: &[f64], m: usize, n: usize, x: &[f64]) -> Vec<f64> {
    (0..m)
        .map(|i| (0..n).map(|k| a[i * n + k] * x[k]).sum())
        .collect()
}

#[test]
fn eigen_reconstructs() {
    let a0 = [
        4.0, 1.0, -2.0, 0.5, 1.0, 3.0, 0.0, 1.0, -2.0, 0.0, 5.0, 2.0, 0.5, 1.0, 2.0, 1.0,
    ];
    let mut a = a0;
    let mut v = [0.0; 16];
    sym_eigen(&mut a, &mut v, 4, 4);
    for i in 0..4 {
        for j in 0..4 {
            let r: f64 = (0..4)
                .map(|k| v[i * 4 + k] * a[k * 4 + k] * v[j * 4 + k])
                .sum();
            assert!((r - a0[i * 4 + j]).abs() < 1e-12);
        }
    }
    assert!(a[0] >= a[5] && a[5] >= a[10] && a[10] >= a[15]);
}

#[test]
fn square_is_the_inverse() {
    let j = [2.0, 1.0, 0.0, 0.5, 3.0, 1.0, 0.0, -1.0, 1.5];
    let rhs = [1.0, -2.0, 0.5];
    let (u, st) = step(&j, 3, 3, &[], 0, 0, &rhs, &[], &DlsParams::default());
    assert!(st.ok && !st.damping && st.task_rank == 3);
    let back = mul(&j, 3, 3, &u);
    for i in 0..3 {
        assert!((back[i] - rhs[i]).abs() < 1e-12);
    }
}

#[test]
fn constraint_rows_and_null_space() {
    // n_a = 4, one task row, C of 3 rows with rank 1: G = [J; C] has rank 2.
    let j = [1.0, 2.0, 0.0, -1.0];
    let c = [1.0, 0.0, 1.0, 0.0, 2.0, 0.0, 2.0, 0.0, -1.0, 0.0, -1.0, 0.0];
    let rhs = [0.7];
    let ubar = [0.3, -0.2, 0.5, 1.0];
    let (u, st) = step(&j, 1, 4, &c, 3, 1, &rhs, &ubar, &DlsParams::default());
    assert!(st.ok && st.constraint_rank == 1);
    assert!((mul(&j, 1, 4, &u)[0] - 0.7).abs() < 1e-12);
    for v in mul(&c, 3, 4, &u) {
        assert!(v.abs() < 1e-12);
    }
    // Without ū: the minimum-norm solution, orthogonal to null C ∩ null J.
    let (u0, _) = step(&j, 1, 4, &c, 3, 1, &rhs, &[], &DlsParams::default());
    // u − u0 is the null-space term: in null J and null C, and u0 ⟂ it.
    let d: Vec<f64> = u.iter().zip(&u0).map(|(a, b)| a - b).collect();
    assert!(mul(&j, 1, 4, &d)[0].abs() < 1e-12);
    let dot: f64 = d.iter().zip(&u0).map(|(a, b)| a * b).sum();
    assert!(dot.abs() < 1e-12);
}

#[test]
fn damping_near_and_at_a_singularity() {
    let p: DlsParams<f64> = DlsParams {
        epsilon: 1e-2,
        lambda_max: 5e-2,
        ..DlsParams::default()
    };
    assert_eq!(damping_squared(0.02, &p), 0.0);
    assert!((damping_squared(0.0, &p) - 2.5e-3).abs() < 1e-15);
    for s in [1e-3, 1e-8, 0.0] {
        let j = [1.0, 0.0, 0.0, s];
        let (u, st) = step(&j, 2, 2, &[], 0, 0, &[1.0, 1.0], &[], &p);
        assert!(st.ok && st.damping, "{s}");
        assert!(u.iter().all(|v| v.is_finite()));
        // |u₂| ≤ max σ/(σ² + λ²) ≤ 1/(2λ) at the worst σ.
        assert!(u[1].abs() <= 1.0 / (2.0 * st.lambda) + 1e-9, "{s}: {u:?}");
    }
    // Plain pseudo-inverse (λ_max = 0) at an exact singularity: the rank drops,
    // nothing is divided by zero.
    let p0 = DlsParams {
        lambda_max: 0.0,
        ..DlsParams::default()
    };
    let (u, st) = step(
        &[1.0, 0.0, 0.0, 0.0],
        2,
        2,
        &[],
        0,
        0,
        &[1.0, 1.0],
        &[],
        &p0,
    );
    assert!(st.ok && st.task_rank == 1 && u == vec![1.0, 0.0]);
}

#[test]
fn saturation_and_bad_input() {
    let p = DlsParams {
        max_rate: 0.5,
        ..DlsParams::default()
    };
    let (u, st) = step(&[1.0, 0.0, 0.0, 1.0], 2, 2, &[], 0, 0, &[2.0, 1.0], &[], &p);
    assert!(
        st.saturated
            && (st.scale - 0.25).abs() < 1e-15
            && (u[0] - 0.5).abs() < 1e-15
            && (u[1] - 0.25).abs() < 1e-15
    );
    let (u, st) = step(
        &[f64::NAN, 0.0, 0.0, 1.0],
        2,
        2,
        &[],
        0,
        0,
        &[2.0, 1.0],
        &[],
        &p,
    );
    assert!(!st.ok && u == vec![0.0, 0.0]);
    let mut short = vec![0.0; 3];
    assert!(Work::split(&mut short, 2, 2).is_none());
}

#[test]
fn limits_scale_the_step() {
    let s: f64 = limit_scale(&[0.0, 1.0], &[1.0, 0.5], &[-1.0, 0.0], &[0.5, 10.0]);
    assert!((s - 0.5).abs() < 1e-15);
    assert_eq!(limit_scale(&[0.5], &[1.0], &[-1.0], &[0.5]), 0.0);
    assert_eq!(limit_scale(&[0.5], &[-1.0], &[-1.0], &[0.5]), 1.0);
    assert_eq!(
        limit_scale(&[0.0], &[5.0], &[f64::NEG_INFINITY], &[f64::INFINITY]),
        1.0
    );
}

#[test]
fn objectives() {
    let mut g = [0.0; 2];
    let f = joint_limit_measure(
        &[1.0, 5.0],
        &[0.0, f64::NEG_INFINITY],
        &[4.0, f64::INFINITY],
        &mut g,
    );
    // n = 1 limited joint: f = −½ ((1 − 2)/4)², ∂f = −(1 − 2)/16.
    assert!((f + 0.5 / 16.0).abs() < 1e-15 && (g[0] - 1.0 / 16.0).abs() < 1e-15 && g[1] == 0.0);
    let mut w = [0.0f64; 2 * 9 + 3];
    let m = manipulability_of(&[2.0, 0.0, 0.0, 0.0, 3.0, 0.0], 2, 3, &mut w);
    assert!((m - 6.0).abs() < 1e-12);
    // Central differences of x·y along the axes at (2, 3).
    let basis = [1.0, 0.0, 0.0, 1.0];
    let (mut buf, mut grad) = ([0.0f64; 2], [0.0f64; 2]);
    assert!(tangent_gradient(
        &[2.0f64, 3.0],
        &basis,
        2,
        2,
        1e-4,
        &mut buf,
        &mut grad,
        |x| Some(x[0] * x[1])
    ));
    assert!((grad[0] - 3.0).abs() < 1e-9 && (grad[1] - 2.0).abs() < 1e-9);
}

#[test]
fn f32_core() {
    let mut s = [0.0f32; scratch_len(2, 2)];
    let mut w = Work::split(&mut s, 2, 2).unwrap();
    let mut u = [0.0f32; 2];
    let st = constrained_step(
        &[2.0f32, 0.0, 0.0, 4.0],
        2,
        2,
        &[],
        0,
        0,
        &[1.0, 1.0],
        &[],
        &DlsParams::default(),
        &mut w,
        &mut u,
    );
    assert!(st.ok && (u[0] - 0.5).abs() < 1e-6 && (u[1] - 0.25).abs() < 1e-6);
}
