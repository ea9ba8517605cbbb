//! The direct path of the control step (`C = 0`, `n_t ≤ n_a`: one inverse or a
//! Cholesky factor of `J Jᵀ + λ²I` instead of the eigen-decomposition) and its
//! warm-started σ_min (inverse iteration, `control::sigma`), against the
//! general path on the same inputs (forced by a zero `C` of structural rank 1)
//! and against the SVD: square and redundant task Jacobians, with and without
//! ū, away from and near a singularity; a trajectory approaching a
//! singularity (σ_min to the rounding of J Jᵀ, 10·cond²·ε relative, of the SVD, one fallback: the first
//! step); clustered small singular values (estimate not certified: the
//! fallback is taken and counted, and the rates are the general path's).

#![allow(clippy::needless_range_loop)]

mod common;

use common::{RandomMatrices, Rng};
use mechgen_runtime::control::law::{
    constrained_step, constrained_step_warm, scratch_len, DlsParams, Work,
};
use mechgen_runtime::control::{SigmaCounts, Status, WarmSlices};

/// `(u, status)` of one step; `general` forces the eigen-decomposition path.
#[allow(clippy::too_many_arguments)]
fn step(
    j: &[f64],
    nt: usize,
    na: usize,
    general: bool,
    rhs: &[f64],
    ubar: &[f64],
    warm: Option<(&mut Vec<f64>, &mut bool, &mut SigmaCounts)>,
) -> (Vec<f64>, Status<f64>) {
    let mut s = vec![0.0; scratch_len(na, nt)];
    let mut w = Work::split(&mut s, na, nt).unwrap();
    let mut u = vec![0.0; na];
    let zeros = vec![0.0; na];
    let (c, rc, c_rank) = if general {
        (&zeros[..], 1, 1)
    } else {
        (&[][..], 0, 0)
    };
    let p = DlsParams::default();
    let st = match warm {
        None => constrained_step(j, nt, na, c, rc, c_rank, rhs, ubar, &p, &mut w, &mut u),
        Some((vector, valid, counts)) => {
            let warm = WarmSlices {
                vector,
                valid,
                counts,
            };
            constrained_step_warm(
                j,
                nt,
                na,
                c,
                rc,
                c_rank,
                rhs,
                ubar,
                &p,
                &mut w,
                Some(warm),
                &mut u,
            )
        }
    };
    (u, st)
}

/// σ_min of `J` (`nt`×`na`, `nt ≤ na`) from the runtime's SVD (one-sided
/// Jacobi on the transpose: independent of the control step's code).
fn svd_sigma_min(j: &[f64], nt: usize, na: usize) -> f64 {
    // Singular values of Jᵀ (na × nt) by one-sided Jacobi, written out here.
    let mut a: Vec<Vec<f64>> = (0..nt).map(|i| j[i * na..(i + 1) * na].to_vec()).collect();
    for _ in 0..60 {
        let mut off: f64 = 0.0;
        for p in 0..nt {
            for q in p + 1..nt {
                let alpha: f64 = a[p].iter().map(|x| x * x).sum();
                let beta: f64 = a[q].iter().map(|x| x * x).sum();
                let gamma: f64 = a[p].iter().zip(&a[q]).map(|(x, y)| x * y).sum();
                off = off.max(gamma.abs() / (alpha * beta).sqrt());
                if gamma == 0.0 {
                    continue;
                }
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum().max(1.0) / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let t = if zeta < 0.0 { -t.abs() } else { t };
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for k in 0..na {
                    let (x, y) = (a[p][k], a[q][k]);
                    a[p][k] = c * x - s * y;
                    a[q][k] = s * x + c * y;
                }
            }
        }
        if off < 1e-15 {
            break;
        }
    }
    a.iter()
        .map(|r| r.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(f64::INFINITY, f64::min)
}

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let size = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / size
}

fn random(rng: &mut Rng, nt: usize, na: usize, last_row: f64) -> Vec<f64> {
    let mut j: Vec<f64> = (0..nt * na).map(|_| rng.uniform()).collect();
    for i in 0..nt {
        j[i * na + i] += 2.0;
    }
    for k in 0..na {
        j[(nt - 1) * na + k] *= last_row;
    }
    j
}

#[test]
fn the_svd_of_this_file_is_right() {
    // diag(3, 2, 0.5) in a 3×4 with a zero column: σ_min = 0.5.
    let j = [3.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0];
    assert!((svd_sigma_min(&j, 3, 4) - 0.5).abs() < 1e-15);
}

#[test]
fn direct_and_general_agree_square_and_redundant() {
    let mut rng = Rng::new(7);
    let mut worst: f64 = 0.0;
    let mut damped = 0;
    for _ in 0..100 {
        for (nt, na) in [(1, 1), (2, 2), (3, 3), (6, 6), (1, 3), (3, 5), (6, 7)] {
            for scale in [1.0, 3e-3, 1e-4] {
                let j = random(&mut rng, nt, na, scale);
                let rhs: Vec<f64> = (0..nt).map(|_| rng.uniform()).collect();
                let ubar: Vec<f64> = (0..na).map(|_| rng.uniform()).collect();
                for ub in [&[][..], &ubar[..]] {
                    let (fast, sf) = step(&j, nt, na, false, &rhs, ub, None);
                    let (full, sg) = step(&j, nt, na, true, &rhs, ub, None);
                    assert!(sf.ok && sg.ok);
                    assert_eq!((sf.damping, sf.task_rank), (sg.damping, sg.task_rank));
                    assert!((sf.lambda - sg.lambda).abs() <= 1e-12);
                    let truth = svd_sigma_min(&j, nt, na);
                    // The estimate is an upper bound (a Rayleigh quotient)...
                    assert!(
                        sf.sigma_min >= truth * (1.0 - 1e-12),
                        "{} < {truth}",
                        sf.sigma_min
                    );
                    // ... and exact where it sets the damping.
                    if sf.damping {
                        damped += 1;
                        let r = (sf.sigma_min - truth).abs() / truth;
                        assert!(r <= 1e-12, "{nt}x{na}: {r:e}");
                    }
                    // The general path squares the condition number (AᵀA).
                    let d = rel_diff(&fast, &full);
                    let allowed = if scale < 1.0 { 1e-8 } else { 1e-11 };
                    assert!(d <= allowed, "{nt}x{na} scale {scale}: {d:e}");
                    if scale == 1.0 {
                        worst = worst.max(d);
                    }
                }
            }
        }
    }
    println!("largest relative difference away from singularities: {worst:e}; damped {damped}");
    assert!(damped > 500, "the damped region was reached ({damped})");
}

/// `J(s)`: a fixed 3×5 with singular values (2, 1, σ(s)) and singular vectors
/// that turn with `s`.
fn along(s: f64) -> (Vec<f64>, f64) {
    let sigma = 0.2 * (1.0 - s) + 1e-4 * s;
    let (c, sn) = (0.7 * s).sin_cos();
    let (c2, s2) = (0.3 * s + 0.2).sin_cos();
    // U: a rotation about axis 0 then axis 2; V: rows of a rotation in 5-D.
    let u = [[c, -sn, 0.0], [sn * c2, c * c2, -s2], [sn * s2, c * s2, c2]];
    let v = [
        [c2, 0.0, s2, 0.0, 0.0],
        [0.0, c, 0.0, -sn, 0.0],
        [-s2 * 0.6, 0.0, c2 * 0.6, 0.0, 0.8],
    ];
    let sv = [2.0, 1.0, sigma];
    let mut j = vec![0.0; 15];
    for i in 0..3 {
        for k in 0..5 {
            j[i * 5 + k] = (0..3).map(|l| u[i][l] * sv[l] * v[l][k]).sum();
        }
    }
    (j, sigma)
}

#[test]
fn warm_sigma_along_a_path_to_a_singularity() {
    let mut vector = vec![0.0; 3];
    let mut valid = false;
    let mut counts = SigmaCounts::default();
    let rhs = [0.3, -0.2, 0.5];
    let steps = 400;
    let mut damped = 0;
    for k in 0..=steps {
        let s = k as f64 / steps as f64;
        let (j, sigma) = along(s);
        let truth = svd_sigma_min(&j, 3, 5);
        assert!((truth - sigma).abs() < 1e-12);
        let rounding = 10.0 * (2.0 / truth).powi(2) * f64::EPSILON;
        let (u, st) = step(
            &j,
            3,
            5,
            false,
            &rhs,
            &[],
            Some((&mut vector, &mut valid, &mut counts)),
        );
        let (full, sg) = step(&j, 3, 5, true, &rhs, &[], None);
        assert!(st.ok);
        if st.damping {
            damped += 1;
        }
        if k == 0 {
            // The first step decomposes AᵀA: σ_min to about √ε·σ_max.
            assert!(
                (st.sigma_min - truth).abs() <= 1e-7,
                "{} vs {truth}",
                st.sigma_min
            );
        } else {
            // An upper bound, to the rounding of J Jᵀ (10·cond²·ε).
            assert!(
                st.sigma_min >= truth * (1.0 - rounding),
                "step {k}: {} < {truth}",
                st.sigma_min
            );
        }
        if sg.damping {
            let r = (st.sigma_min - truth).abs() / truth;
            assert!(r <= rounding, "step {k}: {r:e} > {rounding:e}");
        }
        assert_eq!(st.damping, sg.damping, "step {k}");
        let d = rel_diff(&u, &full);
        assert!(d <= 1e-9, "step {k}: {d:e}");
    }
    println!("{counts:?}, damped {damped}");
    assert!(damped > 10, "the path reached the damped region ({damped})");
    assert_eq!(
        counts.fallbacks, 1,
        "only the first step decomposes: {counts:?}"
    );
    assert_eq!(counts.estimates, steps as u32);
    // Warm: about one product per step.
    assert!(counts.iterations <= 3 * steps as u32, "{counts:?}");
}

#[test]
fn clustered_small_singular_values_fall_back() {
    // σ = (1, 5e-3, 5e-3): damped, and the estimate cannot be certified
    // (two eigenvalues of (J Jᵀ)⁻¹ equal the largest).
    let j = [1.0, 0.0, 0.0, 0.0, 0.0, 5e-3, 0.0, 0.0, 0.0, 0.0, 5e-3, 0.0];
    let rhs = [0.1, 0.2, -0.3];
    let mut vector = vec![1.0, 0.5, 0.25];
    let mut valid = true;
    let mut counts = SigmaCounts::default();
    let (u, st) = step(
        &j,
        3,
        4,
        false,
        &rhs,
        &[],
        Some((&mut vector, &mut valid, &mut counts)),
    );
    let (full, sg) = step(&j, 3, 4, true, &rhs, &[], None);
    assert_eq!(counts.fallbacks, 1, "{counts:?}");
    assert_eq!(counts.estimates, 0);
    assert!(st.damping && sg.damping);
    assert!(rel_diff(&u, &full) <= 1e-12);
    // A rank-deficient J̄ (zero row) also falls back, to the general path's rank 2.
    let j = [1.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let (u, st) = step(
        &j,
        3,
        4,
        false,
        &rhs,
        &[],
        Some((&mut vector, &mut valid, &mut counts)),
    );
    let (full, sg) = step(&j, 3, 4, true, &rhs, &[], None);
    assert_eq!(counts.fallbacks, 2, "{counts:?}");
    assert_eq!((st.task_rank, sg.task_rank), (2, 2));
    assert!(rel_diff(&u, &full) <= 1e-12);
}

/// Two steps with consistency rows `c` (`rc`×`na`, structural rank
/// `c_rank`) on the same inputs: the first takes the decomposition (a first
/// warm step) and leaves its singular vector, the second the QR path.
#[allow(clippy::too_many_arguments)]
fn steps_c(
    j: &[f64],
    nt: usize,
    na: usize,
    c: &[f64],
    rc: usize,
    c_rank: usize,
    rhs: &[f64],
    ubar: &[f64],
) -> [(Vec<f64>, Status<f64>, SigmaCounts); 2] {
    let mut s = vec![0.0; scratch_len(na, nt)];
    let mut vector = vec![0.0; nt];
    let mut valid = false;
    let mut counts = SigmaCounts::default();
    let p = DlsParams::default();
    core::array::from_fn(|_| {
        let mut w = Work::split(&mut s, na, nt).unwrap();
        let mut u = vec![0.0; na];
        let warm = WarmSlices {
            vector: &mut vector,
            valid: &mut valid,
            counts: &mut counts,
        };
        let st = constrained_step_warm(
            j,
            nt,
            na,
            c,
            rc,
            c_rank,
            rhs,
            ubar,
            &p,
            &mut w,
            Some(warm),
            &mut u,
        );
        (u, st, counts)
    })
}

#[test]
fn consistency_rows_by_qr_match_the_decomposition() {
    let mut rng = Rng::new(11);
    let mut damped = 0;
    // (nt, na, rc, c_rank): the rigid grasp (3, 6, 3, 3), point contacts
    // (3 rows of rank 1), and others.
    for (nt, na, rc, c_rank) in [
        (3, 6, 3, 3),
        (3, 6, 3, 1),
        (2, 5, 2, 2),
        (1, 4, 2, 2),
        (3, 5, 3, 2),
    ] {
        for _ in 0..60 {
            for scale in [1.0, 3e-3] {
                let j = random(&mut rng, nt, na, scale);
                // C = B M with B rc×c_rank, M c_rank×na: rank c_rank.
                let b: Vec<f64> = (0..rc * c_rank).map(|_| rng.uniform()).collect();
                let m: Vec<f64> = (0..c_rank * na).map(|_| rng.uniform()).collect();
                let c: Vec<f64> = (0..rc * na)
                    .map(|e| {
                        (0..c_rank)
                            .map(|l| b[(e / na) * c_rank + l] * m[l * na + e % na])
                            .sum()
                    })
                    .collect();
                let rhs: Vec<f64> = (0..nt).map(|_| rng.uniform()).collect();
                let ubar: Vec<f64> = (0..na).map(|_| rng.uniform()).collect();
                for ub in [&[][..], &ubar[..]] {
                    let [(full, sg, cg), (fast, sf, cf)] =
                        steps_c(&j, nt, na, &c, rc, c_rank, &rhs, ub);
                    assert_eq!((cg.estimates, cg.fallbacks), (0, 1));
                    assert_eq!(
                        (cf.estimates, cf.fallbacks),
                        (1, 1),
                        "the QR path was taken"
                    );
                    assert!(sf.ok && sg.ok);
                    assert_eq!(
                        (sf.damping, sf.task_rank, sf.constraint_rank),
                        (sg.damping, sg.task_rank, sg.constraint_rank)
                    );
                    assert!(
                        (sf.lambda - sg.lambda).abs() <= 1e-10,
                        "{} {}",
                        sf.lambda,
                        sg.lambda
                    );
                    damped += sf.damping as usize;
                    let d = rel_diff(&fast, &full);
                    let allowed = if scale < 1.0 { 1e-8 } else { 1e-10 };
                    assert!(d <= allowed, "{nt} {na} {rc} {c_rank} {scale}: {d:e}");
                    // C u = 0.
                    for r in 0..rc {
                        let cu: f64 = (0..na).map(|k| c[r * na + k] * fast[k]).sum();
                        assert!(
                            cu.abs() <= 1e-12 * (1.0 + rel_diff(&fast, &vec![0.0; na])),
                            "{cu:e}"
                        );
                    }
                }
            }
        }
    }
    assert!(damped > 100, "{damped}");
}
