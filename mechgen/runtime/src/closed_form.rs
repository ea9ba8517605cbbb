//! Types of the closed-form loop closures (paper Remark 2): the branch of a
//! dyad (the sign of its square root, one assembly mode) and the typed error
//! outside the workspace.

use crate::newton::{ClosureSolution, SolveError};
use crate::Real;

/// The branch of a dyad: the sign taken for the square root of its circle–circle
/// or circle–line intersection (elbow up or down, one of the two assembly modes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Branch {
    /// `+√margin`.
    Plus,
    /// `−√margin`.
    Minus,
}

impl Branch {
    /// +1 or −1.
    #[inline]
    pub fn sign<T: Real>(self) -> T {
        match self {
            Branch::Plus => T::ONE,
            Branch::Minus => -T::ONE,
        }
    }

    /// The branch a configuration is on, from its branch indicator (σ·√margin):
    /// `None` on the boundary (0, where both branches meet) or for NaN.
    #[inline]
    pub fn of<T: Real>(indicator: T) -> Option<Branch> {
        if indicator > T::ZERO {
            Some(Branch::Plus)
        } else if indicator < T::ZERO {
            Some(Branch::Minus)
        } else {
            None
        }
    }

    /// The other assembly mode of the same dyad.
    #[inline]
    pub fn other(self) -> Branch {
        match self {
            Branch::Plus => Branch::Minus,
            Branch::Minus => Branch::Plus,
        }
    }
}

/// The active joints put a dyad outside its workspace: the argument of its
/// square root is negative (or NaN for a NaN input), so the two circles (or the
/// circle and the line) do not meet. Nothing is returned for the other dyads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutsideWorkspace<T> {
    /// The dyad, in solving order (the generated `DYADS`).
    pub dyad: usize,
    /// The argument of its square root: negative outside the workspace (a
    /// line–line dyad, which has no square root: the squared determinant of
    /// its lines' directions, zero when they are parallel).
    pub margin: T,
}

/// The branch guard of a Newton solve where the loops have a closed form:
/// `solution` is returned when every dyad's branch indicator (σ·√margin at
/// the solution, the generated `branch_indicators`) has the sign of the
/// requested `branch` (zero, the boundary where both branches meet, is on
/// both), else [`SolveError::BranchChanged`] with `block` the first dyad that
/// differs, `at_start` the requested sign (±1) and `at_solution` its
/// indicator. Unlike the sign of det J_cp, which compares the solution with
/// the warm start, this sees a warm start that was already on the other mode.
#[inline]
pub fn on_branch<T: Real, const NP: usize, const ND: usize>(
    solution: ClosureSolution<T, NP>,
    indicators: &[T; ND],
    branch: &[Branch; ND],
) -> Result<ClosureSolution<T, NP>, SolveError<T>> {
    for (dyad, (&h, &b)) in indicators.iter().zip(branch.iter()).enumerate() {
        if h * b.sign::<T>() < T::ZERO {
            return Err(SolveError::BranchChanged {
                residual: solution.residual,
                iterations: solution.iterations,
                block: dyad,
                at_start: b.sign(),
                at_solution: h,
            });
        }
    }
    Ok(solution)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solution() -> ClosureSolution<f64, 1> {
        ClosureSolution {
            passive: [0.5],
            residual: 1e-14,
            iterations: 3,
        }
    }

    #[test]
    fn the_guard_passes_the_requested_branch_and_the_boundary() {
        assert_eq!(
            Ok(solution()),
            on_branch(solution(), &[0.3, -0.2], &[Branch::Plus, Branch::Minus])
        );
        assert_eq!(
            Ok(solution()),
            on_branch(solution(), &[0.0], &[Branch::Minus])
        );
        assert_eq!(Branch::of(0.0), None);
        assert_eq!(Branch::of(-2.0), Some(Branch::Minus));
    }

    #[test]
    fn the_guard_names_the_first_dyad_on_the_other_branch() {
        let e = on_branch(
            solution(),
            &[0.3, 0.2, -0.1],
            &[Branch::Plus, Branch::Minus, Branch::Plus],
        );
        assert_eq!(
            e,
            Err(SolveError::BranchChanged {
                residual: 1e-14,
                iterations: 3,
                block: 1,
                at_start: -1.0,
                at_solution: 0.2,
            })
        );
    }
}
