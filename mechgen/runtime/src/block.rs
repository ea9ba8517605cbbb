//! Helpers of the structured eliminations that mechgen generates for J_cp
//! (`solve_jcp` in a generated module): the generated code is straight-line
//! over the structurally nonzero entries and calls only these scalar
//! helpers, so it stays free of loops, indexing and panics.

use crate::Real;

/// The Givens rotation `(c, s, r)` with `[c s; −s c]·[a; b] = [r; 0]`,
/// `r = √(a² + b²) ≥ 0`. Never divides by zero: `a = b = 0` gives the
/// identity `(1, 0, 0)`. A NaN gives NaN (and ±∞ non-finite or zero
/// factors), which the generated code's pivot test turns into a `Singular`
/// error; the generated code rejects non-finite input before any rotation.
#[inline(always)]
pub fn givens<T: Real>(a: T, b: T) -> (T, T, T) {
    let r = (a * a + b * b).sqrt();
    if r > T::ZERO {
        let inv = T::ONE / r;
        (a * inv, b * inv, r)
    } else if r == T::ZERO {
        (T::ONE, T::ZERO, T::ZERO)
    } else {
        // NaN: passed on, so that the pivot test reports non-finite input.
        (r, r, r)
    }
}

#[cfg(test)]
mod tests {
    use super::givens;

    #[test]
    fn rotates_onto_the_first_axis() {
        let (c, s, r) = givens(3.0f64, -4.0);
        assert!((r - 5.0).abs() < 1e-15);
        assert!((c * 3.0 + s * -4.0 - r).abs() < 1e-15);
        assert!((-s * 3.0 + c * -4.0).abs() < 1e-15);
    }

    #[test]
    fn zero_is_the_identity() {
        assert_eq!(givens(0.0f64, 0.0), (1.0, 0.0, 0.0));
        assert_eq!(givens(0.0f32, -0.0), (1.0, 0.0, 0.0));
    }

    #[test]
    fn nan_stays_visible() {
        let (c, s, r) = givens(f64::NAN, 1.0);
        assert!(c.is_nan() && s.is_nan() && r.is_nan());
    }
}
