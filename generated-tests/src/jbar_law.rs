//! A generated model with its closed-form inverse Jacobian hidden, so that
//! the control law takes J̄ (tests/platform_control.rs and the bench's
//! same-run comparison), counting the evaluations of J̄.

use core::cell::Cell;
use mechgen_runtime::{
    ClosureSolution, Matrix, Mechanism, Real, Singular, SolveError, SolveOptions,
};

/// `M` with `inverse_jacobian` hidden (`hide`) or passed through, counting
/// the evaluations of J̄.
pub struct JbarLaw<M> {
    /// The model.
    pub model: M,
    /// Whether `inverse_jacobian` is hidden (`None`).
    pub hide: bool,
    /// How many times J̄ was evaluated.
    pub jbar_calls: Cell<usize>,
}

impl<M> JbarLaw<M> {
    /// `model`, with `inverse_jacobian` hidden if `hide`.
    pub fn new(model: M, hide: bool) -> Self {
        JbarLaw {
            model,
            hide,
            jbar_calls: Cell::new(0),
        }
    }
}

impl<
        T: Real,
        M,
        const N: usize,
        const NA: usize,
        const NP: usize,
        const R: usize,
        const TW: usize,
        const NT: usize,
    > Mechanism<T, N, NA, NP, R, TW, NT> for JbarLaw<M>
where
    M: Mechanism<T, N, NA, NP, R, TW, NT>,
{
    type Pose = M::Pose;
    const NAME: &'static str = M::NAME;
    const SPACE: mechgen_runtime::Space = M::SPACE;
    const JOINT_NAMES: [&'static str; N] = M::JOINT_NAMES;
    const ACTIVE: [usize; NA] = M::ACTIVE;
    const PASSIVE: [usize; NP] = M::PASSIVE;
    const TASK: [usize; NT] = M::TASK;
    const LIMITS: [Option<(f64, f64)>; N] = M::LIMITS;
    // As the model's, so that the step takes the same path with `inverse_jacobian` hidden.
    const INVERSE_JACOBIAN: bool = M::INVERSE_JACOBIAN;
    // J̄ and C are the model's, unchanged.
    const FINITE_JACOBIANS: bool = M::FINITE_JACOBIANS;
    fn joints(&self, a: &[T; NA], p: &[T; NP]) -> [T; N] {
        self.model.joints(a, p)
    }
    fn split(&self, q: &[T; N]) -> ([T; NA], [T; NP]) {
        self.model.split(q)
    }
    fn home(&self) -> [T; N] {
        self.model.home()
    }
    fn task_pose(&self, q: &[T; N]) -> Self::Pose {
        self.model.task_pose(q)
    }
    fn constraint_residual(&self, q: &[T; N]) -> [T; R] {
        self.model.constraint_residual(q)
    }
    fn reduced_jacobian(&self, q: &[T; N]) -> Result<Matrix<T, TW, NA>, Singular<T>> {
        self.jbar_calls.set(self.jbar_calls.get() + 1);
        self.model.reduced_jacobian(q)
    }
    fn consistency(&self, q: &[T; N]) -> Result<Matrix<T, R, NA>, Singular<T>> {
        self.model.consistency(q)
    }
    fn passive_constraint_jacobian(&self, q: &[T; N]) -> Matrix<T, R, NP> {
        self.model.passive_constraint_jacobian(q)
    }
    fn inverse_jacobian(&self, pose: &Self::Pose) -> Option<Matrix<T, NA, TW>> {
        if self.hide {
            None
        } else {
            self.model.inverse_jacobian(pose)
        }
    }
    fn solve_closure(
        &self,
        active: &[T; NA],
        warm_start: &[T; NP],
        options: &SolveOptions<T>,
    ) -> Result<ClosureSolution<T, NP>, SolveError<T>> {
        self.model.solve_closure(active, warm_start, options)
    }
}
