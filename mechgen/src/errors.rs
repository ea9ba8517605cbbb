//! Errors that compose: `Display` and [`std::error::Error`] for the plain
//! error types of the pipeline, and `From` where one error contains another,
//! so that a build script or a host tool can `?` any of them into
//! `Box<dyn Error>` or `anyhow::Error` (the user-facing ones, [`Diagnostics`],
//! [`BuildError`](crate::codegen::builder::BuildError) and
//! [`GenerateError`], implement it where they are defined).

use crate::analysis::{AssemblyError, SingularJcp};
use crate::codegen::builder::BuildError;
use crate::codegen::emit::NonFiniteConstant;
use crate::codegen::{GenerateError, SettingsError};
use crate::frontend::diagnostic::{Diagnostic, Diagnostics};
use crate::frontend::expr::ExprError;
use crate::frontend::yaml::YamlError;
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

/// `hint` after the message, as the diagnostics print it.
fn with_hint(f: &mut fmt::Formatter<'_>, hint: &Option<String>) -> fmt::Result {
    match hint {
        Some(h) => write!(f, " (help: {h})"),
        None => Ok(()),
    }
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "character {}: {}", self.offset + 1, self.message)?;
        with_hint(f, &self.hint)
    }
}

impl std::error::Error for ExprError {}

impl fmt::Display for YamlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.span.line, self.span.col, self.message)?;
        with_hint(f, &self.hint)
    }
}

impl std::error::Error for YamlError {}

impl From<Diagnostic> for GenerateError {
    fn from(d: Diagnostic) -> Self {
        GenerateError::Prepare(d)
    }
}

impl From<SettingsError> for GenerateError {
    fn from(e: SettingsError) -> Self {
        GenerateError::Settings(e)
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

    /// What `Box<dyn Error + Send + Sync>` and `anyhow::Error` require.
    fn host_error<E: Error + Send + Sync + 'static>() {}

    #[test]
    fn every_error_is_a_host_error() {
        host_error::<BuildError>();
        host_error::<GenerateError>();
        host_error::<Diagnostics>();
        host_error::<Diagnostic>();
        host_error::<SettingsError>();
        host_error::<LowerError>();
        host_error::<AssemblyError>();
        host_error::<NonFiniteConstant>();
        host_error::<SingularJcp>();
        host_error::<ExprError>();
        host_error::<YamlError>();
        let e = crate::frontend::expr::parse_expr("1 +").unwrap_err();
        assert!(e.to_string().starts_with("character "), "{e}");
        let y = crate::frontend::yaml::parse_yaml("a: [1").unwrap_err();
        assert!(y[0].to_string().contains(": invalid YAML"), "{}", y[0]);
    }

    #[test]
    fn errors_convert_and_keep_their_source() {
        let assembly = AssemblyError {
            residual_before: 0.5,
            residual_after: 0.25,
            worst_row: "chain1-chain2.x".into(),
            worst_value: 0.2,
            closure: 0,
        };
        assert!(assembly
            .to_string()
            .contains("`chain1-chain2.x` misses by 2.000e-1"));
        let settings = SettingsError("`crate::` is not a path".into());
        let g = GenerateError::from(settings.clone());
        assert_eq!(g.to_string(), settings.to_string());
        assert_eq!(
            g.source().map(|s| s.to_string()),
            Some(settings.to_string())
        );
        let refused = Diagnostic::new(
            "a.yaml",
            crate::frontend::diagnostic::Span::new(3, 5, 1),
            "the mechanism cannot be assembled near its home",
        );
        let g = GenerateError::from(refused.clone());
        assert_eq!(g.to_string(), refused.located());
        assert!(g.to_string().starts_with("a.yaml:3:5: error: "), "{g}");
        assert_eq!(g.source().map(|s| s.to_string()), Some(refused.to_string()));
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
        assert!(GenerateError::Internal("x".into()).source().is_none());
    }
}
