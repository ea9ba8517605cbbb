//! Where a mechanism has no passive joints, J̄ = J_ma and C = J_ca, and the
//! generated functions return `Err(Singular::non_finite())` instead of a
//! non-finite matrix. The generator replaces the test of every entry by a test
//! of the angles the sines and cosines take where it proves that equivalent
//! (`mechgen::ir::bounds`): this checks the equivalence on the generated code
//! itself, for every such mechanism, in `f64` and `f32`. The inputs mix
//! ordinary angles with NaN, ±∞ and huge finite values (whose sums overflow:
//! the planar arms' absolute angles), so both answers occur.
//!
//! For every mechanism, with or without passive joints, an `Ok` J̄ or C is
//! finite (`Mechanism::FINITE_JACOBIANS`, on which the control step relies
//! to skip its own tests of them).

use mechgen_runtime::{all_finite, Real};

/// Seeded values: an ordinary angle most of the time, else a special one.
struct Inputs(u64);

impl Inputs {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 11
    }

    fn value<T: Real>(&mut self) -> T {
        let special = [
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            f64::MAX,
            -f64::MAX,
            1e300,
            3.0e38,
            -3.0e38,
            1e30,
        ];
        let r = self.next();
        if r.is_multiple_of(4) {
            T::from_f64(special[(r / 4) as usize % special.len()])
        } else {
            T::from_f64((r % 100_000) as f64 * 1e-4 - 5.0)
        }
    }
}

macro_rules! finite_results {
    ($m:ident) => {
        mod $m {
            use super::*;
            use mechanisms::$m as g;

            fn check<T: Real>(seed: u64) -> (usize, usize) {
                let mut inputs = Inputs(seed);
                let (mut ok, mut err) = (0, 0);
                for _ in 0..4000 {
                    let q: [T; g::N] = core::array::from_fn(|_| inputs.value());
                    let p = g::partitions(&q);
                    let jbar = g::reduced_jacobian(&q);
                    let c = g::consistency(&q);
                    let fused = g::task_pose_and_reduced_jacobian(&q);
                    // J̄ = J_ma, C = J_ca: the result is an error exactly where
                    // they have a non-finite entry, and otherwise the matrix.
                    let jma_finite = all_finite(&p.jma);
                    assert_eq!(jbar.is_ok(), jma_finite, "J̄ at {q:?}");
                    assert_eq!(fused.is_ok(), jma_finite, "pose + J̄ at {q:?}");
                    assert_eq!(c.is_ok(), all_finite(&p.jca), "C at {q:?}");
                    if let (Ok(j), Ok((_, jf))) = (&jbar, &fused) {
                        assert_eq!(j, &p.jma);
                        assert_eq!(jf, &p.jma);
                        ok += 1;
                    } else {
                        err += 1;
                    }
                    if let Ok(c) = c {
                        assert_eq!(c, p.jca);
                    }
                }
                (ok, err)
            }

            /// (`Ok` results checked, `Err` results) over the four functions
            /// that return J̄ or C.
            fn ok_is_finite<T: Real>(seed: u64) -> (usize, usize) {
                use mechgen_runtime::Mechanism;
                let mut inputs = Inputs(seed);
                let (mut ok, mut err) = (0, 0);
                let mut count = |finite: Option<bool>, what: &str, q: &[T; g::N]| match finite {
                    Some(f) => {
                        assert!(f, "{what}: an Ok result with a non-finite entry at {q:?}");
                        ok += 1;
                    }
                    None => err += 1,
                };
                // Random inputs, then home with one joint at a time moved to
                // a value whose products overflow (a long prismatic joint's
                // lever arm: J finite, J̄ = J_ma − J_mp X not).
                let home = g::home::<T>();
                let big = [1e154, -1e154, 1e200, 1e300, 3.0e19, -3.0e19, 1e38];
                let moved = (0..g::N).flat_map(|i| big.iter().map(move |&b| (i, b)));
                for case in (0..2000).map(|_| None).chain(moved.map(Some)) {
                    let q: [T; g::N] = match case {
                        None => core::array::from_fn(|_| inputs.value()),
                        Some((i, b)) => {
                            core::array::from_fn(|k| if k == i { T::from_f64(b) } else { home[k] })
                        }
                    };
                    count(
                        g::reduced_jacobian(&q).ok().map(|j| all_finite(&j)),
                        "J̄",
                        &q,
                    );
                    count(g::consistency(&q).ok().map(|c| all_finite(&c)), "C", &q);
                    let fused = g::task_pose_and_reduced_jacobian(&q);
                    count(fused.ok().map(|(_, j)| all_finite(&j)), "pose + J̄", &q);
                    let with_c = g::Model.task_pose_reduced_jacobian_and_consistency(&q);
                    let finite = with_c.ok().map(|(_, j, c)| all_finite(&j) & all_finite(&c));
                    count(finite, "pose + J̄ + C", &q);
                }
                (ok, err)
            }

            #[test]
            fn ok_jacobians_are_finite() {
                use mechgen_runtime::Mechanism;
                assert!(
                    <g::Model as Mechanism<
                        f64,
                        { g::N },
                        { g::N_ACTIVE },
                        { g::N_PASSIVE },
                        { g::N_CONSTRAINTS },
                        { g::TWIST },
                        { g::N_TASK },
                    >>::FINITE_JACOBIANS
                );
                for seed in [4, 5] {
                    let (ok, err) = ok_is_finite::<f64>(seed);
                    assert!(ok > 100 && err > 100, "f64: {ok} Ok, {err} Err");
                    let (ok, err) = ok_is_finite::<f32>(seed);
                    assert!(ok > 100 && err > 100, "f32: {ok} Ok, {err} Err");
                }
            }

            #[test]
            fn non_finite_exactly_where_j_ma_or_j_ca_is() {
                if g::N_PASSIVE > 0 {
                    return; // J̄ comes from a solve: its errors are not J_ma's.
                }
                for seed in [1, 2, 3] {
                    let (ok, err) = check::<f64>(seed);
                    // Both answers occur: the test can tell them apart.
                    assert!(ok > 100 && err > 100, "f64: {ok} Ok, {err} Err");
                    let (ok, err) = check::<f32>(seed);
                    assert!(ok > 100 && err > 100, "f32: {ok} Ok, {err} Err");
                }
            }
        }
    };
}

mechanisms::for_each_mechanism!(finite_results);
