//! STAND-IN for one control step (`mechgen_runtime::control` did not exist
//! when this was written): the proportional law of eq. (9)/(26)/(46)/(60)
//! without feed-forward and null-space term, u = J̄_t⁺ K e with J̄_t the task
//! rows of J̄ and J̄_t⁺ = J̄_tᵀ (J̄_t J̄_tᵀ)⁻¹ (J̄_t⁻¹ when square). It ignores
//! the consistency rows C θ̇_a = 0 of the general case; it measures the cost of
//! "pose, error, J̄, one small solve", which is what a full step adds up to.

use mechgen_runtime::{lu_solve, Matrix, Mechanism, Posture, Real, Singular};
use nalgebra::DMatrix;

/// u = J̄_t⁺ K e at θ = `q` towards `desired`, with gains `gain` (generated code).
#[allow(clippy::type_complexity, clippy::needless_range_loop)]
pub fn control_step<
    T: Real,
    M: Mechanism<T, N, NA, NP, R, TW, NT>,
    const N: usize,
    const NA: usize,
    const NP: usize,
    const R: usize,
    const TW: usize,
    const NT: usize,
>(
    model: &M,
    q: &[T; N],
    desired: &M::Pose,
    gain: &[T; NT],
) -> Result<[T; NA], Singular<T>> {
    let e = model.task_pose(q).error_to(desired);
    let jbar = model.reduced_jacobian(q)?;
    let mut jt: Matrix<T, NT, NA> = [[T::ZERO; NA]; NT];
    let mut v: Matrix<T, NT, 1> = [[T::ZERO; 1]; NT];
    for i in 0..NT {
        jt[i] = jbar[M::TASK[i]];
        v[i][0] = gain[i] * e[M::TASK[i]];
    }
    // A = J_t J_tᵀ (NT × NT), y = A⁻¹ v, u = J_tᵀ y.
    let mut a: Matrix<T, NT, NT> = [[T::ZERO; NT]; NT];
    for i in 0..NT {
        for j in 0..NT {
            let mut s = T::ZERO;
            for k in 0..NA {
                s += jt[i][k] * jt[j][k];
            }
            a[i][j] = s;
        }
    }
    let y = lu_solve(&a, &v)?;
    let mut u = [T::ZERO; NA];
    for (k, uk) in u.iter_mut().enumerate() {
        let mut s = T::ZERO;
        for i in 0..NT {
            s += jt[i][k] * y[i][0];
        }
        *uk = s;
    }
    Ok(u)
}

/// The same step with nalgebra dynamic matrices from J̄ and the error.
pub fn control_step_dynamic(
    jbar: &DMatrix<f64>,
    e: &[f64],
    task: &[usize],
    gain: &[f64],
) -> Option<Vec<f64>> {
    let jt = jbar.select_rows(task);
    let v = nalgebra::DVector::from_iterator(
        task.len(),
        task.iter().zip(gain).map(|(&t, &g)| g * e[t]),
    );
    let a = &jt * jt.transpose();
    let y = a.lu().solve(&v)?;
    Some((jt.transpose() * y).iter().copied().collect())
}
