//! Where a mechanism has no passive joints, J̄ = J_ma and C = J_ca, and the
//! generated functions return `Err(Singular::non_finite())` instead of a
//! non-finite matrix. The generator replaces the test of every entry by a test
//! of the angles the sines and cosines take where it proves that equivalent
//! (`mechgen::ir::bounds`): this checks the equivalence on the generated code
//! itself, for every such mechanism, in `f64` and `f32`. The inputs mix
//! ordinary angles with NaN, ±∞ and huge finite values (whose sums overflow:
//! the planar arms' absolute angles), so both answers occur.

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
