//! The control step's direct path (`C = 0`, square `J̄_task`: one inverse instead of
//! the eigen-decomposition) against the general path on the same inputs (forced
//! by a zero `C` of structural rank 1, which the general path must detect as
//! rank 0): away from singularities the fast rates solve `J̄ u = rhs` to 1e-13
//! and agree with the general path to its own accuracy (it squares the condition
//! number through `AᵀA`: ≤ 1e-11 relative here); near them the same damping; the
//! σ_min estimate an upper bound (exact where it damps: `control_sigma.rs`).

#![allow(clippy::needless_range_loop)]

mod common;

use common::{RandomMatrices, Rng};
use mechgen_runtime::control::law::{constrained_step, scratch_len, DlsParams, Work};
use mechgen_runtime::control::Status;
use mechgen_runtime::singular_values;

fn step(j: &[f64], n: usize, general: bool, rhs: &[f64], ubar: &[f64]) -> (Vec<f64>, Status<f64>) {
    let mut s = vec![0.0; scratch_len(n, n)];
    let mut w = Work::split(&mut s, n, n).unwrap();
    let mut u = vec![0.0; n];
    let zeros = vec![0.0; n];
    let (c, rc, c_rank) = if general {
        (&zeros[..], 1, 1)
    } else {
        (&[][..], 0, 0)
    };
    let p = DlsParams::default();
    let st = constrained_step(j, n, n, c, rc, c_rank, rhs, ubar, &p, &mut w, &mut u);
    (u, st)
}

fn sigma_min<const N: usize>(j: &[f64]) -> f64 {
    let m: [[f64; N]; N] = core::array::from_fn(|i| core::array::from_fn(|k| j[i * N + k]));
    let s: [f64; N] = singular_values(&m);
    s[N - 1]
}

fn compare<const N: usize>(rng: &mut Rng, scale_last_row: f64) -> (f64, bool) {
    let mut j: Vec<f64> = (0..N * N).map(|_| rng.uniform() * 2.0 - 1.0).collect();
    for i in 0..N {
        j[i * N + i] += 2.0; // away from singular unless scaled below
        j[(N - 1) * N + i] *= scale_last_row;
    }
    let rhs: Vec<f64> = (0..N).map(|_| rng.uniform() - 0.5).collect();
    let ubar: Vec<f64> = (0..N).map(|_| rng.uniform() - 0.5).collect();
    let (fast, sf) = step(&j, N, false, &rhs, &ubar);
    let (full, sg) = step(&j, N, true, &rhs, &ubar);
    assert!(sf.ok && sg.ok);
    assert_eq!(sg.constraint_rank, 0, "the zero C is rank 0");
    assert_eq!((sf.damping, sf.task_rank), (sg.damping, sg.task_rank));
    assert!(
        (sf.lambda - sg.lambda).abs() <= 1e-12,
        "{} {}",
        sf.lambda,
        sg.lambda
    );
    let truth = sigma_min::<N>(&j);
    // Through AᵀA: an absolute error of about sqrt(ε)·σ_max.
    assert!((sg.sigma_min - truth).abs() <= 1e-7);
    if !sf.damping {
        // Undamped (certified by 1/‖J̄⁻¹‖_F ≥ ε) the cold estimate is only
        // reported: an upper bound (two products from the all-ones vector).
        assert!(
            sf.sigma_min >= truth * (1.0 - 1e-12),
            "{} < {truth}",
            sf.sigma_min
        );
    }
    if !sf.damping {
        // Undamped: the fast path solves J u = rhs to rounding.
        let residual = (0..N)
            .map(|i| ((0..N).map(|k| j[i * N + k] * fast[k]).sum::<f64>() - rhs[i]).abs())
            .fold(0.0, f64::max);
        assert!(residual <= 1e-13, "{residual:e}");
    }
    let diff = fast
        .iter()
        .zip(&full)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let size = full.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    (diff / size, sf.damping)
}

#[test]
fn the_fast_path_matches_the_general_one_away_from_singularities() {
    let mut rng = Rng::new(21);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        worst = worst.max(compare::<3>(&mut rng, 1.0).0);
        worst = worst.max(compare::<4>(&mut rng, 1.0).0);
        worst = worst.max(compare::<6>(&mut rng, 1.0).0);
    }
    // The general path solves through AᵀA (its error grows with cond²): 1e-12
    // relative to the rates at these conditions (≤ 10), residual above.
    println!("largest relative difference: {worst:e}");
    assert!(worst <= 1e-11, "{worst:e}");
}

#[test]
fn near_a_singularity_both_damp_alike() {
    let mut rng = Rng::new(4);
    let mut damped = 0;
    for _ in 0..100 {
        for scale in [1e-3, 3e-3, 1e-5] {
            let (diff, d) = compare::<5>(&mut rng, scale);
            // Both damp through the decomposition (the fast path declines).
            assert!(diff <= 1e-9, "{diff:e}");
            damped += d as usize;
        }
    }
    assert!(damped > 200, "the damped region was reached ({damped})");
}
