//! Errors that compose: every error of the runtime implements
//! [`core::error::Error`] (stable in `core` since Rust 1.81, so also in
//! `#![no_std]`), and [`MechanismError`] gathers them so that one function can
//! `?` on `reduced_jacobian` (eq. 8, [`Singular`]), `solve_closure` (eq. 5/7,
//! [`SolveError`]) and the control law ([`ControlError`]).
//!
//! On a host, `?` also converts each of them into `Box<dyn core::error::Error>`
//! or `anyhow::Error` (for `T = f32` or `f64`):
//!
//! ```
//! use mechgen_runtime::{lu_solve, MechanismError, Singular};
//!
//! fn host() -> Result<(), Box<dyn core::error::Error>> {
//!     let _x = lu_solve(&[[2.0, 0.0], [0.0, 0.0]], &[[1.0], [1.0]])?;
//!     Ok(())
//! }
//! fn embedded() -> Result<(), MechanismError<f32>> {
//!     let _x = lu_solve(&[[0.0f32]], &[[1.0]])?;
//!     Ok(())
//! }
//! let e = host().unwrap_err();
//! assert!(e.downcast_ref::<Singular<f64>>().is_some());
//! assert!(matches!(embedded(), Err(MechanismError::Singular(_))));
//! ```

use crate::control::ControlError;
use crate::{OutsideWorkspace, Real, Singular, SolveError};
use core::error::Error;
use core::fmt;

impl<T: Real> Error for Singular<T> {}

impl<T: Real> Error for SolveError<T> {}

impl<T: Real> fmt::Display for OutsideWorkspace<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "outside the workspace: dyad {} of the closed form does not close (margin {:?})",
            self.dyad, self.margin
        )
    }
}

impl<T: Real> Error for OutsideWorkspace<T> {}

impl<T: Real> fmt::Display for ControlError<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::ActuatorSingular { pivot } => write!(
                f,
                "actuator singularity: J_cp is singular (pivot magnitude {pivot:?}), J_bar does not exist"
            ),
            ControlError::NotFinite => write!(f, "non-finite numbers reached the controller"),
        }
    }
}

impl<T: Real> Error for ControlError<T> {}

/// `J_cp` singular where the controller needs `J̄` (eq. 8) or `C`: an actuator
/// singularity, with the rejected pivot's magnitude.
impl<T: Real> From<Singular<T>> for ControlError<T> {
    fn from(s: Singular<T>) -> Self {
        ControlError::ActuatorSingular { pivot: s.magnitude }
    }
}

/// Any error of the runtime, for controllers that call several of its
/// functions (or a generated module's) and return one error type with `?`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MechanismError<T> {
    /// A linear solve (`J_cp⁻¹ J_ca` of eq. 8, a task Jacobian) met a singular
    /// or non-finite matrix.
    Singular(Singular<T>),
    /// The loop-closure solve (eq. 5/7) failed.
    Closure(SolveError<T>),
    /// The control law gave no rates.
    Control(ControlError<T>),
    /// A closed-form loop closure (Remark 2) met no real solution.
    OutsideWorkspace(OutsideWorkspace<T>),
}

impl<T: Real> fmt::Display for MechanismError<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MechanismError::Singular(e) => write!(f, "{e}"),
            MechanismError::Closure(e) => write!(f, "{e}"),
            MechanismError::Control(e) => write!(f, "{e}"),
            MechanismError::OutsideWorkspace(e) => write!(f, "{e}"),
        }
    }
}

impl<T: Real + 'static> Error for MechanismError<T> {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        Some(match self {
            MechanismError::Singular(e) => e,
            MechanismError::Closure(e) => e,
            MechanismError::Control(e) => e,
            MechanismError::OutsideWorkspace(e) => e,
        })
    }
}

impl<T> From<Singular<T>> for MechanismError<T> {
    fn from(e: Singular<T>) -> Self {
        MechanismError::Singular(e)
    }
}

impl<T> From<SolveError<T>> for MechanismError<T> {
    fn from(e: SolveError<T>) -> Self {
        MechanismError::Closure(e)
    }
}

impl<T> From<OutsideWorkspace<T>> for MechanismError<T> {
    fn from(e: OutsideWorkspace<T>) -> Self {
        MechanismError::OutsideWorkspace(e)
    }
}

impl<T> From<ControlError<T>> for MechanismError<T> {
    fn from(e: ControlError<T>) -> Self {
        MechanismError::Control(e)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::string::ToString;

    /// What `Box<dyn Error + Send + Sync>` and `anyhow::Error` require.
    fn host_error<E: Error + Send + Sync + 'static>() {}

    #[test]
    fn every_error_is_a_host_error_in_f32_and_f64() {
        host_error::<Singular<f32>>();
        host_error::<Singular<f64>>();
        host_error::<crate::ReducedJacobianError<f64>>();
        host_error::<SolveError<f32>>();
        host_error::<SolveError<f64>>();
        host_error::<ControlError<f64>>();
        host_error::<MechanismError<f32>>();
        host_error::<MechanismError<f64>>();
    }

    #[test]
    fn each_error_converts_and_keeps_its_source() {
        let s = Singular {
            pivot: 2,
            magnitude: 1e-20,
        };
        let c = ControlError::from(s);
        assert_eq!(c, ControlError::ActuatorSingular { pivot: 1e-20 });
        let m = MechanismError::from(c);
        let source = m.source().expect("the control error is the source");
        assert!(source.to_string().starts_with("actuator singularity"));
        let closure = MechanismError::from(SolveError::<f64>::NonFinite);
        assert_eq!(
            closure.to_string(),
            SolveError::<f64>::NonFinite.to_string()
        );
        assert_eq!(MechanismError::from(s), MechanismError::Singular(s));
    }
}
