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
