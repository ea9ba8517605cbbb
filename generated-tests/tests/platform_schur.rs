//! J̄ of L-leg platforms by the per-leg Schur complement
//! (`mechgen/src/codegen/platform_schur.rs`, `reduced_jacobian_by_legs`)
//! against three independent references at random assembled configurations:
//! the structured elimination of J_cp (the same mechanism generated with
//! `Settings::per_leg_schur(false)`, build.rs), the runtime's dense
//! least-squares solve of the generated partitions, and the interpreter
//! (nalgebra on the IR's numbers). For the 3-RPR, the 6-UPS and the planar
//! platform family of `bench-growth` at L = 3 (square, W J̄ = D) and
//! L = 4, 5, 8 (n_p < r: the constrained least-squares form). Also f32, and
//! the typed `Singular` error at a singular leg block, a singular W (or KKT
//! system) and non-finite input. Zero allocation of the 3-RPR's and the
//! 6-UPS's `reduced_jacobian` (which now take this path) is proven by
//! tests/zero_alloc.rs.

use generated_tests::{configurations, flat_matrix, interpreter, max_diff};
use mechgen::analysis::{platform_legs, Evaluator};
use mechgen::model::Mechanism;
use mechgen_runtime::{lstsq, mat_sub_mul};

use generated_tests::platforms;

#[path = "../../mechgen/bench/src/families.rs"]
#[allow(dead_code)]
mod families;

/// The checked model of a mechanism of `mechanisms/` or of the family.
fn model(name: &str) -> (Mechanism, Evaluator) {
    match name.strip_prefix("platform_") {
        Some(l) => {
            let text = families::platform_yaml(l.parse().expect("L"));
            let m = mechgen::parse_mechanism(&format!("growth/{name}.yaml"), &text)
                .unwrap_or_else(|d| panic!("{d}"));
            let ev = Evaluator::new(&m).expect("lowers");
            (m, ev)
        }
        None => interpreter(name),
    }
}

/// Largest difference relative to the larger of 1 and the reference's largest entry.
fn relative(a: &[f64], reference: &[f64]) -> f64 {
    max_diff(a, reference) / reference.iter().fold(1.0f64, |m, x| m.max(x.abs()))
}

macro_rules! platform_tests {
    ($($name:ident),*) => { $(
        mod $name {
            use super::*;
            use super::platforms::per_leg::$name as legs_mod;
            use super::platforms::structured::$name as structured;

            #[test]
            fn jbar_equals_the_structured_elimination_the_dense_path_and_the_interpreter() {
                let (m, ev) = model(stringify!($name));
                let mut worst = [0.0f64; 3];
                for q in configurations(&m, &ev, 25, 14) {
                    let qa: [f64; legs_mod::N] = q.clone().try_into().expect("N joints");
                    let ours = flat_matrix(&legs_mod::reduced_jacobian(&qa).expect("regular"));
                    let theirs = flat_matrix(&structured::reduced_jacobian(&qa).expect("regular"));
                    let p = legs_mod::partitions(&qa);
                    // The per-leg path is what reduced_jacobian takes here.
                    let direct = legs_mod::reduced_jacobian_by_legs(&p.jcp, &p.jca, &p.jma, &p.jmp)
                        .expect("regular");
                    assert_eq!(flat_matrix(&direct), ours);
                    let x = lstsq(&p.jcp, &p.jca).expect("regular");
                    let dense = flat_matrix(&mat_sub_mul(&p.jma, &p.jmp, &x));
                    let numbers = ev.at(&q).partitions(&ev.active, &ev.passive);
                    let interp = mechgen::analysis::reduced_jacobian(&numbers).expect("regular").jbar;
                    let interp: Vec<f64> = (0..legs_mod::TWIST)
                        .flat_map(|i| (0..legs_mod::N_ACTIVE).map(move |j| (i, j)))
                        .map(|ij| interp[ij])
                        .collect();
                    for (w, r) in worst.iter_mut().zip([&theirs, &dense, &interp]) {
                        *w = w.max(relative(&ours, r));
                    }
                }
                eprintln!("{}: per-leg J̄ against structured, dense, interpreter: {worst:?}", stringify!($name));
                assert!(worst.iter().all(|&w| w < 1e-12), "{worst:?}");
            }

            #[test]
            fn f32_is_within_its_tolerance() {
                let (m, ev) = model(stringify!($name));
                for q in configurations(&m, &ev, 10, 15) {
                    let qa: [f64; legs_mod::N] = q.clone().try_into().expect("N joints");
                    let q32 = qa.map(|v| v as f32);
                    let a = flat_matrix(&legs_mod::reduced_jacobian(&qa).expect("regular"));
                    let b = flat_matrix(&legs_mod::reduced_jacobian(&q32).expect("regular"));
                    let rel = relative(&b, &a);
                    assert!(rel < 2e-4, "f32 relative error {rel:e}");
                }
            }

            #[test]
            fn singular_leg_blocks_and_systems_are_typed_errors() {
                let (m, ev) = model(stringify!($name));
                let platform = platform_legs(&m, &ev.kinematics).expect("a platform");
                let q: [f64; legs_mod::N] = configurations(&m, &ev, 1, 16)[0].clone().try_into().expect("N");
                let p = legs_mod::partitions(&q);
                let solve = |jcp: &_, jca: &_| legs_mod::reduced_jacobian_by_legs(jcp, jca, &p.jma, &p.jmp);
                let (leg2, rows2) = (&platform.legs[1], platform.legs[1].rows.clone().expect("rows"));

                // Leg 2's passive block with two equal columns (two with the
                // same nonzero pattern, which the generated code reads in full):
                // rank deficient.
                let pattern = |c: usize| rows2.iter().map(|&r| p.jcp[r][c] != 0.0).collect::<Vec<_>>();
                let (a, b) = leg2
                    .passive
                    .iter()
                    .flat_map(|&a| leg2.passive.iter().map(move |&b| (a, b)))
                    .find(|&(a, b)| a < b && pattern(a) == pattern(b))
                    .expect("two columns of one pattern");
                let mut jcp = p.jcp;
                for &r in &rows2 {
                    jcp[r][b] = jcp[r][a];
                }
                let e = solve(&jcp, &p.jca).expect_err("leg block singular");
                assert!(e.magnitude.is_finite() && !e.is_non_finite(), "{e:?}");
                // Independently: the structured elimination finds J_cp singular too.
                assert!(structured::solve_jcp(&jcp, &p.jca).is_err());

                // Every other leg a copy of leg 2: W (or the KKT system) is singular.
                let (mut jcp, mut jca) = (p.jcp, p.jca);
                for leg in &platform.legs[2..] {
                    let rows = leg.rows.as_ref().expect("rows");
                    for (&r, &r2) in rows.iter().zip(&rows2) {
                        for (&c, &c2) in leg.passive.iter().zip(&leg2.passive) {
                            jcp[r][c] = jcp[r2][c2];
                        }
                        for &c in &platform.legs[0].passive {
                            jcp[r][c] = jcp[r2][c];
                        }
                        for (&c, &c2) in leg.active.iter().zip(&leg2.active) {
                            jca[r][c] = jca[r2][c2];
                        }
                    }
                }
                let e = solve(&jcp, &jca).expect_err("W singular");
                assert!(e.magnitude.is_finite() && !e.is_non_finite(), "{e:?}");
                assert!(structured::solve_jcp(&jcp, &jca).is_err());

                // Non-finite input (in an entry that is not structurally zero).
                let mut jcp = p.jcp;
                let c = leg2.passive.iter().find(|&&c| jcp[rows2[0]][c] != 0.0).expect("an entry");
                jcp[rows2[0]][*c] = f64::NAN;
                assert!(solve(&jcp, &p.jca).expect_err("NaN").is_non_finite());
            }
        }
    )* };
}

platform_tests!(
    planar_gough_stewart,
    stewart_gough_6ups,
    platform_3,
    platform_4,
    platform_5,
    platform_8
);

/// The Newton step and the branch invariant of `solve_closure` by the legs
/// (`mechgen/src/codegen/platform_newton.rs`, square platforms: L = TWIST)
/// against the structured elimination of J_cp and the runtime's dense LU
/// and determinant.
macro_rules! newton_tests {
    ($($name:ident),*) => { $(
        mod $name {
            use super::*;
            use super::platforms::per_leg::$name as legs_mod;
            use super::platforms::structured::$name as structured;
            use mechgen_runtime::{determinant, lu_solve, SolveError, SolveOptions};
            use mechgen_test_support::Rng;

            const NP: usize = legs_mod::N_PASSIVE;

            fn assembled() -> Vec<[f64; legs_mod::N]> {
                let (m, ev) = model(stringify!($name));
                configurations(&m, &ev, 20, 31)
                    .into_iter()
                    .map(|q| q.try_into().expect("N joints"))
                    .collect()
            }

            /// J_cp with its structural nonzeros scaled by factors in
            /// [−2, 2] (the same sparsity: what the per-leg formulas rely
            /// on), so that both signs of det J_cp occur.
            fn scrambled(jcp: &[[f64; NP]; legs_mod::N_CONSTRAINTS], rng: &mut Rng) -> [[f64; NP]; legs_mod::N_CONSTRAINTS] {
                jcp.map(|row| row.map(|v| if v == 0.0 { 0.0 } else { v * rng.range(-2.0, 2.0) }))
            }

            #[test]
            fn newton_step_equals_the_dense_lu_and_the_structured_elimination() {
                let mut rng = Rng::new(5);
                let mut worst = [0.0f64; 2];
                for q in assembled() {
                    let (active, passive) = legs_mod::split(&q);
                    for trial in 0..5 {
                        let warm = passive.map(|p| p + rng.range(-0.1, 0.1));
                        let (c, jcp) = legs_mod::residual_and_passive_jacobian(&legs_mod::joints(&active, &warm));
                        let jcp = if trial == 0 { jcp } else { scrambled(&jcp, &mut rng) };
                        let ours = legs_mod::newton_step_by_legs(&jcp, &c).expect("regular");
                        let dense = lu_solve(&jcp, &c.map(|v| [-v])).expect("regular").map(|r| r[0]);
                        let elim = structured::solve_newton(&jcp, &c.map(|v| [-v])).expect("regular").map(|r| r[0]);
                        for (w, r) in worst.iter_mut().zip([&dense, &elim]) {
                            *w = w.max(relative(&ours, r));
                        }
                    }
                }
                eprintln!("{}: per-leg Newton step against dense LU, structured: {worst:?}", stringify!($name));
                assert!(worst.iter().all(|&w| w < 1e-12), "{worst:?}");
            }

            #[test]
            fn determinant_by_legs_is_det_jcp_with_both_signs() {
                let mut rng = Rng::new(9);
                let (mut worst, mut signs) = (0.0f64, [0usize; 2]);
                for q in assembled() {
                    let jcp = legs_mod::partitions(&q).jcp;
                    for trial in 0..20 {
                        let j = if trial == 0 { jcp } else { scrambled(&jcp, &mut rng) };
                        let (ours, dense) = (legs_mod::passive_determinant_by_legs(&j), determinant(&j));
                        assert_eq!(ours > 0.0, dense > 0.0, "{ours} vs {dense}");
                        signs[usize::from(dense > 0.0)] += 1;
                        worst = worst.max((ours - dense).abs() / dense.abs());
                    }
                }
                eprintln!("{}: det by legs against dense: {worst:e}, signs (−, +) {signs:?}", stringify!($name));
                assert!(worst < 1e-10, "{worst}");
                assert!(signs.iter().all(|&n| n > 20), "{signs:?}");
                // A singular leg block: the determinant is 0, the step an error.
                let mut j = legs_mod::partitions(&assembled()[0]).jcp;
                let last = legs_mod::TWIST * (legs_mod::TWIST - 1) - 1;
                for row in j.iter_mut() {
                    row[last] = row[last - 1];
                }
                assert_eq!(legs_mod::passive_determinant_by_legs(&j).abs() < 1e-12, true);
                assert!(legs_mod::newton_step_by_legs(&j, &[0.1; legs_mod::N_CONSTRAINTS]).is_err());
            }

            /// solve_closure by the legs and by the structured elimination
            /// from many warm starts: the same outcome, the same solution,
            /// including `BranchChanged` from warm starts on other modes.
            #[test]
            fn solve_closure_equals_the_structured_newton_and_reports_branch_changes() {
                let qs = assembled();
                let mut rng = Rng::new(12);
                let (mut worst, mut solved, mut changed) = (0.0f64, 0, 0);
                let far = SolveOptions { max_step: f64::INFINITY, ..SolveOptions::default() };
                for (i, q) in qs.iter().enumerate() {
                    let (active, passive) = legs_mod::split(q);
                    for trial in 0..12 {
                        let (warm, options) = match trial {
                            0..4 => (passive.map(|p| p + rng.range(-0.05, 0.05)), SolveOptions::default()),
                            4..8 => (passive.map(|p| p + rng.range(-1.5, 1.5)), far),
                            _ => (legs_mod::split(&qs[(i + trial) % qs.len()]).1.map(|p| -p), far),
                        };
                        let ours = legs_mod::solve_closure(&active, &warm, &options);
                        let theirs = structured::solve_closure(&active, &warm, &options);
                        match (ours, theirs) {
                            (Ok(a), Ok(b)) => {
                                // From far, rounding may take one more step.
                                assert!(a.iterations.abs_diff(b.iterations) <= u32::from(trial >= 4), "{a:?} vs {b:?}");
                                worst = worst.max(relative(&a.passive, &b.passive));
                                solved += 1;
                            }
                            (Err(SolveError::BranchChanged { at_start: a0, at_solution: a1, .. }),
                             Err(SolveError::BranchChanged { at_start: b0, at_solution: b1, .. })) => {
                                assert!((a0 - b0).abs() <= 1e-9 * b0.abs() && (a1 - b1).abs() <= 1e-9 * b1.abs().max(1e-300), "{a0} {a1} vs {b0} {b1}");
                                changed += 1;
                            }
                            (a, b) => assert_eq!(
                                core::mem::discriminant(&a),
                                core::mem::discriminant(&b),
                                "{a:?} vs {b:?}"
                            ),
                        }
                    }
                }
                eprintln!("{}: solve_closure by legs against structured: {worst:e} over {solved} solves, {changed} branch changes", stringify!($name));
                assert!(worst < 1e-12, "{worst}");
                assert!(solved >= qs.len() * 4 && changed > 0, "{solved} {changed}");
            }
        }
    )* };
}

mod newton {
    use super::*;
    newton_tests!(planar_gough_stewart, stewart_gough_6ups, platform_3);
}
