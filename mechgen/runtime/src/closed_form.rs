//! Types of the closed-form loop closures (paper Remark 2): the branch of a
//! dyad (the sign of its square root, one assembly mode) and the typed error
//! outside the workspace.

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
    /// The argument of its square root: negative outside the workspace.
    pub margin: T,
}
