//! How generated code computes sines and cosines: a generator setting, given to
//! [`crate::codegen::generate_with`] or [`crate::Builder::trig`] (issue 10 folds it
//! into the generator's settings).

/// The trigonometry of generated functions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Trig {
    /// Every angle a function needs is computed first, then all their sines and
    /// cosines in one `T::sin_cos_batch([..])` call per dependency level; the
    /// runtime's `Real` picks the routine per scalar type and target (libm per
    /// lane for `f64` and hosted `f32`, the `f32`-native kernel of
    /// `mechgen_runtime::trig` on bare metal; measured in BENCHMARKS.md).
    #[default]
    Batched,
    /// One `Real::sin_cos` (or `sin`, `cos`) per angle, where it is first needed:
    /// `libm` for `f64` (`f32` uses the runtime's `f32`-native scalar kernel).
    Libm,
}
