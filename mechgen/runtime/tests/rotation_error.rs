//! The spatial pose error's orientation part (`Posture::error_to` of
//! `Pose3`): the rotation vector θ·n of R_d Rᵀ, against R_d = Rot(n, θ)·R
//! built in closed form (Rodrigues), over θ from 1e-9 to 3.1 (the small-angle
//! series below sin θ = 0.1 and the `tan²(θ/2)` polynomial above), and
//! against the libm `atan2` formula both replaced, over the whole range
//! (1e-12), and beyond the series to π − 2e-6 within 8 ε.

#![allow(clippy::needless_range_loop)]

mod common;

use common::{RandomMatrices, Rng};
use mechgen_runtime::{Pose3, Posture};

type M3 = [[f64; 3]; 3];

fn mul(a: &M3, b: &M3) -> M3 {
    core::array::from_fn(|i| core::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// Rot(n, θ) for a unit n (Rodrigues).
fn rot(n: [f64; 3], theta: f64) -> M3 {
    let (s, c) = theta.sin_cos();
    let k: M3 = [[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]];
    let k2 = mul(&k, &k);
    core::array::from_fn(|i| {
        core::array::from_fn(|j| f64::from(u8::from(i == j)) + s * k[i][j] + (1.0 - c) * k2[i][j])
    })
}

fn unit(rng: &mut Rng) -> [f64; 3] {
    let v = [
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
    ];
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / n)
}

fn pose(rotation: M3) -> Pose3<f64> {
    Pose3 {
        position: [0.1, -0.2, 0.3],
        rotation,
    }
}

/// The formula before the series: θ = atan2(sin θ, cos θ), θ/(2 sin θ) · vee(M − Mᵀ).
fn by_atan2(actual: &M3, desired: &M3) -> [f64; 3] {
    let m: M3 = core::array::from_fn(|i| {
        core::array::from_fn(|j| (0..3).map(|k| desired[i][k] * actual[j][k]).sum())
    });
    let v = [m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]];
    let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() / 2.0;
    let c = (m[0][0] + m[1][1] + m[2][2] - 1.0) / 2.0;
    let k = if s > 1e-6 {
        s.atan2(c) / (2.0 * s)
    } else {
        0.5
    };
    v.map(|x| k * x)
}

#[test]
fn rotation_vector_of_known_rotations() {
    let mut rng = Rng::new(23);
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..20_000 {
        // log-uniform θ in [1e-9, 3.1].
        let theta = 1e-9 * (3.1e9f64).powf(rng.range(0.0, 1.0));
        let theta = if i % 7 == 0 {
            0.1 * (1.0 + rng.range(-0.01, 0.01))
        } else {
            theta
        };
        let n = unit(&mut rng);
        let r = rot(unit(&mut rng), rng.range(0.0, 4.0));
        let rd = mul(&rot(n, theta), &r);
        let e = pose(r).error_to(&pose(rd));
        assert_eq!(&e[..3], &[0.0; 3]);
        let err = (0..3)
            .map(|k| (e[3 + k] - theta * n[k]).abs())
            .fold(0.0, f64::max);
        // The rotation matrices themselves are rounded: ~1e-16 absolute in θ·n.
        let rel = err / theta.max(1e-3);
        assert!(rel < 1e-12, "θ = {theta:e}: error {err:e}");
        let reference = by_atan2(&r, &rd);
        let d = (0..3)
            .map(|k| (e[3 + k] - reference[k]).abs())
            .fold(0.0, f64::max);
        let d_rel = d / theta;
        if d_rel > worst.0 {
            worst = (d_rel, theta);
        }
    }
    println!(
        "against the atan2 formula: worst relative {:e} at θ = {:e}",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-12, "{worst:?}");
}

#[test]
fn identity_gives_zero_and_random_rotations_stay_finite() {
    let mut rng = Rng::new(29);
    let r: M3 = rng.orthogonal::<3>();
    let e = pose(r).error_to(&pose(r));
    assert!(e.iter().all(|x| x.abs() < 1e-15), "{e:?}");
    for _ in 0..1000 {
        let (a, b): (M3, M3) = (rng.orthogonal::<3>(), rng.orthogonal::<3>());
        let e = pose(a).error_to(&pose(b));
        let norm = (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]).sqrt();
        assert!(
            norm.is_finite() && norm <= std::f64::consts::PI + 1e-12,
            "{e:?}"
        );
    }
}

#[test]
fn beyond_the_series_the_angle_agrees_with_libm_atan2() {
    // θ from asin 0.1 to π − 2e-6 (above the θ ≈ π path's sin θ ≤ 1e-6),
    // half of them above 3.1 (sin θ ≪ |cos θ|, cos θ < 0): θ/(2 sin θ) from
    // tan² of θ/2 or (π − θ)/2 against atan2(sin θ, cos θ)/(2 sin θ). Both
    // take the same vee(M − Mᵀ); only that factor can differ.
    let mut rng = Rng::new(31);
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..40_000 {
        let low = if i % 2 == 0 { 0.1002 } else { 3.1 };
        let theta = rng.range(low, std::f64::consts::PI - 2e-6);
        let r = rot(unit(&mut rng), rng.range(0.0, 4.0));
        let rd = mul(&rot(unit(&mut rng), theta), &r);
        let e = pose(r).error_to(&pose(rd));
        let reference = by_atan2(&r, &rd);
        let norm = reference.iter().map(|x| x * x).sum::<f64>().sqrt();
        for k in 0..3 {
            let d = (e[3 + k] - reference[k]).abs() / norm / f64::EPSILON;
            if d > worst.0 {
                worst = (d, theta);
            }
        }
    }
    println!("worst {:.2} ε (of |θ n|) at θ = {}", worst.0, worst.1);
    assert!(worst.0 <= 8.0, "{worst:?}");
}
