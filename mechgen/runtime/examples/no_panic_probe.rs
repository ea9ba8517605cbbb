//! Not a usage example: a probe that instantiates every solver at concrete sizes so
//! that `scripts/check-no-panic.sh` can verify, in the optimised LLVM IR, that no
//! panic path survives (no bounds check, unwrap or overflow check left).
#![no_std]
#![allow(missing_docs, clippy::type_complexity)]

use mechgen_runtime::*;

#[inline(never)]
pub fn lu6(
    a: &Matrix<f64, 6, 6>,
    b: &Matrix<f64, 6, 3>,
) -> Result<Matrix<f64, 6, 3>, Singular<f64>> {
    lu_solve(a, b)
}
#[inline(never)]
pub fn lu3f(
    a: &Matrix<f32, 3, 3>,
    b: &Matrix<f32, 3, 1>,
) -> Result<Matrix<f32, 3, 1>, Singular<f32>> {
    lu_solve(a, b)
}
#[inline(never)]
pub fn lu0(
    a: &Matrix<f64, 0, 0>,
    b: &Matrix<f64, 0, 2>,
) -> Result<Matrix<f64, 0, 2>, Singular<f64>> {
    lu_solve(a, b)
}
#[inline(never)]
pub fn det4(a: &Matrix<f64, 4, 4>) -> f64 {
    determinant(a)
}
#[inline(never)]
pub fn qr53(
    a: &Matrix<f64, 5, 3>,
    b: &Matrix<f64, 5, 6>,
) -> Result<(Matrix<f64, 3, 6>, Matrix<f64, 2, 6>), Singular<f64>> {
    lstsq_with_null::<f64, 5, 3, 6, 2>(a, b)
}
#[inline(never)]
pub fn qr30(
    a: &Matrix<f64, 3, 0>,
    b: &Matrix<f64, 3, 6>,
) -> Result<(Matrix<f64, 0, 6>, Matrix<f64, 3, 6>), Singular<f64>> {
    lstsq_with_null::<f64, 3, 0, 6, 3>(a, b)
}
#[inline(never)]
pub fn ls32f(
    a: &Matrix<f32, 3, 2>,
    b: &Matrix<f32, 3, 1>,
) -> Result<Matrix<f32, 2, 1>, Singular<f32>> {
    lstsq(a, b)
}
#[inline(never)]
pub fn nul(a: &Matrix<f64, 6, 2>) -> Result<Matrix<f64, 4, 6>, Singular<f64>> {
    left_null_space::<f64, 6, 2, 4>(a)
}
#[inline(never)]
pub fn sv36(a: &Matrix<f64, 3, 6>) -> [f64; 3] {
    singular_values(a)
}
#[inline(never)]
pub fn sv63f(a: &Matrix<f32, 6, 3>) -> [f32; 3] {
    singular_values(a)
}
#[inline(never)]
pub fn svd36(a: &Matrix<f64, 3, 6>) -> Option<Svd<f64, 3, 6, 3>> {
    svd(a)
}
#[inline(never)]
pub fn svd52(a: &Matrix<f64, 5, 2>) -> Option<Svd<f64, 5, 2, 2>> {
    svd(a)
}
#[inline(never)]
pub fn svd44f(a: &Matrix<f32, 4, 4>) -> Option<Svd<f32, 4, 4, 4>> {
    svd(a)
}
#[inline(never)]
pub fn cond(a: &Matrix<f64, 3, 6>) -> (f64, Option<f64>) {
    (
        manipulability::<f64, 3, 6, 3>(a),
        condition::<f64, 3, 6, 3>(a),
    )
}
#[inline(never)]
pub fn rj(
    ca: &Matrix<f64, 3, 1>,
    cp: &Matrix<f64, 3, 3>,
    ma: &Matrix<f64, 1, 1>,
    mp: &Matrix<f64, 1, 3>,
) -> Result<Matrix<f64, 1, 1>, Singular<f64>> {
    reduced_jacobian(ca, cp, ma, mp)
}
#[inline(never)]
pub fn rjl(
    ca: &Matrix<f64, 3, 6>,
    cp: &Matrix<f64, 3, 2>,
    ma: &Matrix<f64, 3, 6>,
    mp: &Matrix<f64, 3, 2>,
) -> Result<(Matrix<f64, 3, 6>, Matrix<f64, 1, 6>), Singular<f64>> {
    reduced_jacobian_lstsq::<f64, 3, 6, 2, 3, 1>(ca, cp, ma, mp)
}
#[inline(never)]
pub fn misc(
    a: &Matrix<f64, 3, 4>,
    b: &Matrix<f64, 4, 2>,
    v: &[f64; 4],
) -> (Matrix<f64, 3, 2>, [f64; 3], f64, Matrix<f64, 4, 3>) {
    (
        mat_mul(a, b),
        mat_vec(a, v),
        norm(v) + max_abs(a),
        transpose(a),
    )
}

fn fourbar<T: Real>(t1: T, p: &[T; 3]) -> ([T; 3], Matrix<T, 3, 3>) {
    let (l0, l1, l2, l3, l4) = (
        T::ONE,
        T::from_f64(1.2),
        T::from_f64(1.4),
        T::from_f64(0.6),
        T::from_f64(1.4),
    );
    let (s1, c1) = t1.sin_cos();
    let (s13, c13) = (t1 + p[1]).sin_cos();
    let (s2, c2) = p[0].sin_cos();
    let (s24, c24) = (p[0] + p[2]).sin_cos();
    let c = [
        -l0 / T::TWO + l1 * c1 + (l3 + l4) * c13 - (l0 / T::TWO + l2 * c2 + l4 * c24),
        l1 * s1 + (l3 + l4) * s13 - (l2 * s2 + l4 * s24),
        t1 + p[1] - p[0] - p[2],
    ];
    let j = [
        [l2 * s2 + l4 * s24, -(l3 + l4) * s13, l4 * s24],
        [-l2 * c2 - l4 * c24, (l3 + l4) * c13, -l4 * c24],
        [-T::ONE, T::ONE, -T::ONE],
    ];
    (c, j)
}
#[inline(never)]
pub fn closure(t1: f64, w: &[f64; 3]) -> Result<ClosureSolution<f64, 3>, SolveError<f64>> {
    solve_closure(
        |p: &[f64; 3]| fourbar(t1, p),
        w,
        &PassiveJoints::revolute([true; 3]),
        &SolveOptions::default(),
    )
}
#[inline(never)]
pub fn closuref(t1: f32, w: &[f32; 3]) -> Result<ClosureSolution<f32, 3>, SolveError<f32>> {
    solve_closure(
        |p: &[f32; 3]| fourbar(t1, p),
        w,
        &PassiveJoints::revolute([true; 3]),
        &SolveOptions::default(),
    )
}
#[inline(never)]
pub fn closure_gn(w: &[f64; 2]) -> Result<ClosureSolution<f64, 2>, SolveError<f64>> {
    solve_closure(
        |p: &[f64; 2]| {
            let (c, j) = fourbar(1.5, &[p[0], p[1], 4.7]);
            (
                c,
                [[j[0][0], j[0][1]], [j[1][0], j[1][1]], [j[2][0], j[2][1]]],
            )
        },
        w,
        &PassiveJoints::revolute([true; 2]),
        &SolveOptions::default(),
    )
}
#[inline(never)]
pub fn closure0() -> Result<ClosureSolution<f64, 0>, SolveError<f64>> {
    solve_closure(
        |_: &[f64; 0]| ([1.0, 2.0], [[], []]),
        &[],
        &PassiveJoints::revolute([]),
        &SolveOptions::default(),
    )
}
