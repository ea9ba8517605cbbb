//! `Real::sqrt` (the SSE intrinsics on x86, libm elsewhere) against libm's
//! `sqrt`/`sqrtf`: both are IEEE square roots, correctly rounded, so the
//! bits agree, over ordinary, tiny, subnormal and huge values, zeros of both
//! signs, infinities, negative numbers and NaN (NaN in, NaN out).

#![allow(clippy::needless_range_loop)] // (in the shared helpers)

mod common;

use common::Rng;
use mechgen_runtime::Real;

fn values() -> Vec<f64> {
    let mut rng = Rng::new(0x5a47);
    let mut v: Vec<f64> = (0..100_000)
        .map(|_| 10f64.powf(rng.range(-320.0, 308.0)))
        .collect();
    v.extend((0..10_000).map(|_| rng.range(0.0, 4.0)));
    v.extend([
        0.0,
        -0.0,
        1.0,
        2.0,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -1.0,
        -5e-324,
        f64::NAN,
    ]);
    v
}

#[test]
fn f64_bits_agree_with_libm() {
    for x in values() {
        let (got, want) = (Real::sqrt(x), libm::sqrt(x));
        assert!(
            got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
            "sqrt({x:e}) = {got:e}, libm {want:e}"
        );
    }
}

#[test]
fn f32_bits_agree_with_libm() {
    for x in values().into_iter().map(|x| x as f32) {
        let (got, want) = (Real::sqrt(x), libm::sqrtf(x));
        assert!(
            got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
            "sqrt({x:e}) = {got:e}, libm {want:e}"
        );
    }
}
