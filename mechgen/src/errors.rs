//! Errors that compose: `Display` and [`std::error::Error`] for the plain
//! error types of the pipeline, and `From` where one error contains another,
//! so that a build script or a host tool can `?` any of them into
//! `Box<dyn Error>` or `anyhow::Error` (the user-facing ones, [`Diagnostics`],
//! [`BuildError`](crate::codegen::builder::BuildError) and
//! [`GenerateError`], implement it where they are defined).

use crate::analysis::{AssemblyError, SingularJcp};
use crate::codegen::builder::BuildError;
use crate::codegen::emit::NonFiniteConstant;
use crate::codegen::GenerateError;
use crate::frontend::diagnostic::Diagnostics;
use crate::ir::lower::LowerError;
use std::fmt;

impl fmt::Display for LowerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for LowerError {}

impl fmt::Display for AssemblyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the mechanism cannot be assembled near its home: `{}` misses by {:.3e} (residual {:.3e} before, {:.3e} after polishing)",
            self.worst_row, self.worst_value, self.residual_before, self.residual_after
        )
    }
}

impl std::error::Error for AssemblyError {}

impl fmt::Display for NonFiniteConstant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a constant of the kinematics is {}", self.0)
    }
}

impl std::error::Error for NonFiniteConstant {}

impl fmt::Display for SingularJcp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "J_cp is singular here (sigma_min = {:.3e}): an actuator singularity",
            self.sigma_min
        )
    }
}

impl std::error::Error for SingularJcp {}

impl From<LowerError> for GenerateError {
    fn from(e: LowerError) -> Self {
        GenerateError::Lower(e)
    }
}

impl From<AssemblyError> for GenerateError {
    fn from(e: AssemblyError) -> Self {
        GenerateError::Assembly(e)
    }
}

impl From<NonFiniteConstant> for GenerateError {
    fn from(e: NonFiniteConstant) -> Self {
        GenerateError::NonFinite(e.0)
    }
}

impl From<Diagnostics> for BuildError {
    fn from(d: Diagnostics) -> Self {
        BuildError::Invalid(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error;

    #[test]
    fn errors_convert_and_keep_their_source() {
        let assembly = AssemblyError {
            residual_before: 0.5,
            residual_after: 0.25,
            worst_row: "chain1-chain2.x".into(),
            worst_value: 0.2,
            closure: 0,
        };
        let g = GenerateError::from(assembly.clone());
        assert_eq!(g.to_string(), assembly.to_string());
        assert_eq!(
            g.source().map(|s| s.to_string()),
            Some(assembly.to_string())
        );
        let boxed: Box<dyn Error> = Box::new(BuildError::Generate {
            file: "a.yaml".into(),
            error: GenerateError::from(NonFiniteConstant(f64::NAN)),
        });
        assert_eq!(
            boxed.to_string(),
            "error: a.yaml: a constant of the kinematics is NaN"
        );
        assert!(boxed.source().is_some_and(|s| s.is::<GenerateError>()));
        let invalid = BuildError::from(Diagnostics::default());
        assert!(invalid.source().is_some_and(|s| s.is::<Diagnostics>()));
        assert!(GenerateError::UnderActuated { n_passive: 2, r: 1 }
            .source()
            .is_none());
    }
}
