//! `solve_closure_mixed` on the held-out `four_bar_triad` (a four-bar whose
//! rocker drives a class-III triad: one loop with a closed form, two
//! without): the dyad's joints in closed form, Newton on the triad's rows.
//! Checked against the full Newton `solve_closure` (to 1e-12, from warm
//! starts near home and along a continuation sweep of the crank), against an
//! independent circle–circle intersection written here (the four-bar part),
//! against the whole residual c(θ) (every row, the dyad's too), and for its
//! errors: `OutsideWorkspace` past the crank's limit |B − D| = b + c with the
//! margin's sign, `BranchChanged` when the triad's det J_cp has not the
//! requested sign (asked for the other one, or a warm start on another
//! mode). f32 compiles and agrees.

use four_bar_triad as g;
use mechgen_runtime::{MechanismError, SolveError, SolveOptions};
use std::f64::consts::PI;

mechgen_macros::mechanism!("../fixtures/four_bar_triad.yaml");

/// The fixture's four-bar: crank a from A = (0, 0), coupler b, rocker c
/// from D = (dx, 0).
const A: f64 = 0.6;
const B: f64 = 1.2;
const C: f64 = 1.0;
const DX: f64 = 2.0;

fn options() -> SolveOptions<f64> {
    SolveOptions {
        tolerance: 1e-14,
        ..SolveOptions::default()
    }
}

fn wrapped(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

fn max_wrapped(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| wrapped(x, y))
        .fold(0.0, f64::max)
}

/// The crank angle where |B − D| = b + c (law of cosines): the dyad's
/// workspace is |t1| ≤ this.
fn crank_limit() -> f64 {
    ((A * A + DX * DX - (B + C) * (B + C)) / (2.0 * A * DX)).acos()
}

/// (tb, t2) of the four-bar by the circle–circle intersection of |P − B| = b
/// and |P − D| = c, P to the left of B → D (home's mode).
fn four_bar(t1: f64) -> [f64; 2] {
    let (bx, by) = (A * t1.cos(), A * t1.sin());
    let (ux, uy) = (DX - bx, -by);
    let d = ux.hypot(uy);
    let (ux, uy) = (ux / d, uy / d);
    let k = (B * B - C * C + d * d) / (2.0 * d);
    let h = (B * B - k * k).sqrt();
    let (px, py) = (bx + k * ux - h * uy, by + k * uy + h * ux);
    [(py - by).atan2(px - bx) - t1, py.atan2(px - DX)]
}

fn mixed(
    active: f64,
    warm: &[f64; g::N_PASSIVE],
) -> Result<[f64; g::N_PASSIVE], MechanismError<f64>> {
    g::solve_closure_mixed(&[active], warm, &g::BRANCH, g::NEWTON_BRANCH, &options())
        .map(|s| s.passive)
}

/// ‖c(θ)‖∞ over every row.
fn residual(active: f64, passive: &[f64; g::N_PASSIVE]) -> f64 {
    g::constraint_residual(&g::joints(&[active], passive))
        .iter()
        .fold(0.0, |m, v| m.max(v.abs()))
}

#[test]
fn the_newton_block_is_the_triads_rows_and_columns_of_the_residual() {
    let home = g::home::<f64>();
    for s in 0..5 {
        let q: [f64; g::N] = core::array::from_fn(|j| home[j] + 0.1 * ((s * 7 + j * 3) % 5) as f64);
        let (c, jcp) = g::residual_and_passive_jacobian(&q);
        let (cn, jn) = g::newton_residual_and_jacobian(&q);
        for (i, &r) in g::NEWTON_ROWS.iter().enumerate() {
            assert_eq!(cn[i], c[r]);
            for (k, &p) in g::NEWTON_PASSIVE.iter().enumerate() {
                assert_eq!(jn[i][k], jcp[r][p]);
            }
        }
    }
    // The dyad's joints are tb and t2 (PASSIVE 0, 1), its rows 0 and 1.
    assert_eq!(g::NEWTON_PASSIVE, [2, 3, 4, 5]);
    assert_eq!(g::NEWTON_ROWS, [2, 3, 4, 5]);
}

#[test]
fn mixed_equals_newton_from_warm_starts_near_home() {
    let home = g::home::<f64>();
    let (active, home_passive) = g::split(&home);
    for s in 0..8 {
        let warm: [f64; g::N_PASSIVE] = core::array::from_fn(|i| {
            let sign = if (s >> (i % 3)) & 1 == 1 { 1.0 } else { -1.0 };
            home_passive[i] + sign * 0.02 * (1 + i) as f64
        });
        let m = mixed(active[0], &warm).unwrap_or_else(|e| panic!("{warm:?}: {e:?}"));
        let n = g::solve_closure(&active, &warm, &options())
            .expect("Newton")
            .passive;
        assert!(max_wrapped(&m, &n) < 1e-12, "mixed {m:?}, Newton {n:?}");
        assert!(max_wrapped(&m, &home_passive) < 1e-12, "{m:?} is not home");
        assert!(residual(active[0], &m) < 1e-13);
    }
}

/// From home to both ends of the crank's range in steps of 0.01, each solve
/// warm-started at the one before: the mixed solve equals the full Newton
/// from the same warm start and the circle–circle intersection, closes every
/// row, moves each joint continuously (no jump by 2π) and stays on home's
/// branch (the dyad's by its sign, the triad's det by NEWTON_BRANCH, else an
/// error).
#[test]
fn mixed_equals_newton_along_a_continuation_sweep() {
    let home = g::home::<f64>();
    let (active, home_passive) = g::split(&home);
    let limit = crank_limit();
    let mut steps = 0;
    for direction in [1.0, -1.0] {
        let mut warm = home_passive;
        let mut t1 = active[0];
        while (t1 + 0.01 * direction).abs() < limit - 1e-3 {
            t1 += 0.01 * direction;
            let m = mixed(t1, &warm).unwrap_or_else(|e| panic!("t1 = {t1}: {e:?}"));
            let n = g::solve_closure(&[t1], &warm, &options())
                .unwrap_or_else(|e| panic!("t1 = {t1}: {e:?}"))
                .passive;
            assert!(
                max_wrapped(&m, &n) < 1e-12,
                "t1 = {t1}: mixed {m:?}, Newton {n:?}"
            );
            assert!(
                max_wrapped(&m[..2], &four_bar(t1)) < 1e-12,
                "t1 = {t1}: {m:?}"
            );
            assert!(residual(t1, &m) < 1e-13, "t1 = {t1}");
            let jump = m
                .iter()
                .zip(&warm)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(jump < 0.1, "t1 = {t1}: {warm:?} -> {m:?}");
            warm = m;
            steps += 1;
        }
    }
    assert!(steps > 300, "{steps} steps");
}

#[test]
fn past_the_crank_limit_the_dyad_is_outside_its_workspace() {
    let limit = crank_limit();
    let home = g::home::<f64>();
    let (_, warm) = g::split(&home);
    for side in [1.0, -1.0] {
        let mut margins = Vec::new();
        for eps in [1e-3, 1e-2, 1e-1] {
            match mixed(side * (limit + eps), &warm) {
                Err(MechanismError::OutsideWorkspace(o)) => {
                    assert_eq!(o.dyad, 0);
                    assert!(o.margin < 0.0, "{o:?}");
                    margins.push(o.margin);
                }
                other => panic!("t1 = {}: {other:?}", side * (limit + eps)),
            }
        }
        // The margin grows with the distance past the limit (it is 0 there).
        assert!(
            margins[0] > margins[1] && margins[1] > margins[2],
            "{margins:?}"
        );
        // About linearly: 1e-3 past it gives about 1/100 of 1e-1 past it.
        assert!(margins[0] / margins[2] < 0.05, "{margins:?}");
    }
    match mixed(f64::NAN, &warm) {
        Err(MechanismError::OutsideWorkspace(o)) => assert!(o.margin.is_nan()),
        other => panic!("NaN crank: {other:?}"),
    }
}

#[test]
fn the_other_sign_of_the_triads_det_is_a_branch_change() {
    let home = g::home::<f64>();
    let (active, warm) = g::split(&home);
    let other = g::NEWTON_BRANCH.other();
    match g::solve_closure_mixed(&active, &warm, &g::BRANCH, other, &options()) {
        Err(MechanismError::Closure(SolveError::BranchChanged {
            block,
            at_start,
            at_solution,
            ..
        })) => {
            assert_eq!(block, g::N_DYADS);
            assert_eq!(at_start, other.sign::<f64>());
            assert!(at_solution * at_start < 0.0);
        }
        r => panic!("{r:?}"),
    }
}

/// Another assembly mode of the triad (found from a grid of warm starts by
/// asking for the other sign of its det): from there, asked for home's mode,
/// the mixed solve reports `BranchChanged`, never a converged other mode.
#[test]
fn a_warm_start_on_another_mode_of_the_triad_is_reported() {
    let home = g::home::<f64>();
    let (active, home_passive) = g::split(&home);
    let other = g::NEWTON_BRANCH.other();
    let wide = SolveOptions {
        max_iterations: 200,
        ..options()
    };
    let found = (0..81).find_map(|s| {
        let warm: [f64; g::N_PASSIVE] = core::array::from_fn(|i| match i {
            0 | 1 => home_passive[i],
            _ => home_passive[i] + PI * (((s / 3usize.pow(i as u32 - 2)) % 3) as f64 - 1.0) * 0.6,
        });
        g::solve_closure_mixed(&active, &warm, &g::BRANCH, other, &wide)
            .ok()
            .map(|s| s.passive)
    });
    let on_other = found.expect("the triad has a mode with the other sign of det J_cp");
    assert!(residual(active[0], &on_other) < 1e-13);
    assert!(max_wrapped(&on_other, &home_passive) > 1e-3);
    match g::solve_closure_mixed(&active, &on_other, &g::BRANCH, g::NEWTON_BRANCH, &options()) {
        Err(MechanismError::Closure(SolveError::BranchChanged { block, .. })) => {
            assert_eq!(block, g::N_DYADS)
        }
        r => panic!("{r:?}"),
    }
}

#[test]
fn f32_agrees_with_f64() {
    let home = g::home::<f64>();
    let (active, warm) = g::split(&home);
    for t1 in [active[0], active[0] + 0.05, active[0] - 0.05] {
        let m64 = mixed(t1, &warm).expect("f64");
        let warm32 = warm.map(|v| v as f32);
        let m32 = g::solve_closure_mixed::<f32>(
            &[t1 as f32],
            &warm32,
            &g::BRANCH,
            g::NEWTON_BRANCH,
            &SolveOptions::default(),
        )
        .expect("f32")
        .passive;
        let d = m32
            .iter()
            .zip(&m64)
            .map(|(&a, &b)| (a as f64 - b).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-4, "t1 = {t1}: f32 {m32:?}, f64 {m64:?}");
    }
}
