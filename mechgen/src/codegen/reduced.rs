//! The functions through the J_cp solve, emitted from the plan: J̄ with and
//! without the task pose (eq. 8), the consistency matrix C of the general
//! case, and the closure solve (eq. 2, 5, 7).

use super::emit::constant;
use super::emit::NonFiniteConstant;
use super::module::{count_of, flat, lit, pose_type, Function, Gen};
use super::plan::{JcpStrategy, ModulePlan, NewtonStrategy, Partitions, Sizes};
use crate::ir::bounds::finite_when_angles_are;
use crate::ir::{Graph, Id, Op};
use crate::model::JointKind;
use proc_macro2::TokenStream;
use quote::quote;

/// `task_pose_and_reduced_jacobian`, `reduced_jacobian`, `consistency` and
/// `solve_closure`, after the graph functions in `before`.
pub(crate) fn functions(
    gen: &Gen,
    plan: &ModulePlan,
    before: &[Function],
) -> Result<Vec<Function>, NonFiniteConstant> {
    let partitions = count_of(before, "partitions");
    let pose_extra = count_of(before, "task_pose_and_partitions").saturating_sub(partitions);
    let (count, note) = plan.jcp.reduced_count(plan.sizes, partitions);
    let fused_note = note.clone();
    // The strategy that solves for X (all but the per-leg J̄).
    let general = plan.jcp.general();
    let solve = Solve::of(&plan.jcp, &gen.inputs.kinematics.graph, &plan.partitions);
    let (pass, param_arg) = (&gen.param_pass, &gen.param_arg);
    let pose_ty = pose_type(gen.inputs.mechanism.space);
    let solve_fn = match general {
        JcpStrategy::Structured(e) => e.function.clone(),
        _ => quote! {},
    };
    let all = quote! { Partitions { jca, jcp, jma, jmp } };
    let (used, x, jbar, reduced_value, solve_fn) = match &plan.jcp {
        // The per-leg Schur complement of L-leg platforms (platform_schur.rs);
        // C (n_p < r) still needs X from solve_jcp.
        JcpStrategy::PerLeg { legs, .. } => {
            let x_fn = if plan.sizes.np < plan.sizes.r {
                solve_fn
            } else {
                quote! {}
            };
            let f = &legs.function;
            (
                all,
                quote! {},
                legs.jbar.clone(),
                // J̄ as the value of `reduced_jacobian`: the per-leg function's result as is.
                quote! { reduced_jacobian_by_legs(&jcp, &jca, &jma, &jmp) },
                quote! { #x_fn #f },
            )
        }
        _ => {
            // The partitions J̄ reads: J_ma alone without passive joints; with
            // J_mp structurally zero, J̄ = J_ma, but J_cp is still checked.
            let (used, x) = match general {
                JcpStrategy::NoPassive => (quote! { Partitions { jma, .. } }, solve.x.clone()),
                JcpStrategy::Structured(e) if !e.jbar_reads_x => (
                    quote! { Partitions { jca, jcp, jma, .. } },
                    quote! { solve_jcp(&jcp, &jca)?; },
                ),
                _ => (all, solve.x.clone()),
            };
            let jbar = &solve.jbar;
            (used, x, jbar.clone(), quote! { Ok(#jbar) }, solve_fn)
        }
    };
    let mut functions = vec![
        Function {
            name: "task_pose_and_reduced_jacobian".into(),
            count: count.plus(pose_extra),
            plus: note.clone(),
            tokens: quote! {
                /// The task-frame pose and J̄ together (eq. 1 and 8), sharing their
                /// terms: what a control step needs, for the price of little more
                /// than [`reduced_jacobian`].
                #[inline]
                pub fn task_pose_and_reduced_jacobian<T: Real>(q: &[T; N] #param_arg) -> Result<(#pose_ty, Matrix<T, TWIST, N_ACTIVE>), ::mechgen_runtime::Singular<T>> {
                    let (pose, #used) = task_pose_and_partitions(q #pass);
                    #x
                    Ok((pose, #jbar))
                }
            },
        },
        Function {
            name: "reduced_jacobian".into(),
            count,
            plus: note,
            tokens: quote! {
                #solve_fn
                /// The reduced Jacobian J̄ = J_ma − J_mp J_cp⁻¹ J_ca (eq. 8): task-frame
                /// twist per active joint rate; with n_p < r, J_cp⁺ in place of J_cp⁻¹
                /// (the general case). An error, with the pivot, where J_cp is singular
                /// (an actuator singularity), never a NaN.
                #[inline]
                pub fn reduced_jacobian<T: Real>(q: &[T; N] #param_arg) -> Result<Matrix<T, TWIST, N_ACTIVE>, ::mechgen_runtime::Singular<T>> {
                    let #used = partitions(q #pass);
                    #x
                    #reduced_value
                }
            },
        },
        consistency(gen, plan, &solve, partitions),
    ];
    functions.extend(pose_jbar_and_consistency(
        gen,
        plan,
        &solve,
        (count.plus(pose_extra), fused_note),
    ));
    let step = count_of(before, "residual_and_passive_jacobian");
    functions.extend(solve_closure(gen, plan, step)?);
    Ok(functions)
}

/// The tokens of one J_cp strategy: `let x = …;` and the values of J̄ and C
/// over `jca`, `jcp`, `jma`, `jmp` and `x`, and of the pair `(J̄, C)` (one
/// finiteness test for both where one suffices).
struct Solve {
    x: TokenStream,
    jbar: TokenStream,
    c: TokenStream,
    jbar_and_c: TokenStream,
}

impl Solve {
    fn of(strategy: &JcpStrategy, g: &Graph, p: &Partitions) -> Solve {
        let dense = |x| {
            Solve::pair(
                x,
                quote! { ::mechgen_runtime::mat_sub_mul(&jma, &jmp, &x) },
                quote! { ::mechgen_runtime::mat_sub_mul(&jca, &jcp, &x) },
            )
        };
        match strategy {
            JcpStrategy::Structured(e) => Solve::pair(
                quote! { let x = solve_jcp(&jcp, &jca)?; },
                finite(
                    quote! { let jbar: Matrix<T, TWIST, N_ACTIVE> = },
                    &e.jbar,
                    quote! { jbar },
                ),
                finite(
                    quote! { let c = },
                    &quote! { ::mechgen_runtime::mat_sub_mul(&jca, &jcp, &x) },
                    quote! { c },
                ),
            ),
            // Nothing to solve: J̄ = J_ma and C = J_ca, checked like the solves'
            // results so that a NaN input is an error here too; the pair by
            // one test (J_ma's angles are among J_ca's where both are tested
            // by angles).
            JcpStrategy::NoPassive => {
                let both = [flat(&p.jma), flat(&p.jca)].concat();
                Solve {
                    x: quote! {},
                    jbar: checked(&[quote! { jma }], g, &flat(&p.jma)),
                    c: checked(&[quote! { jca }], g, &flat(&p.jca)),
                    jbar_and_c: checked(&[quote! { jma }, quote! { jca }], g, &both),
                }
            }
            JcpStrategy::DenseLu { .. } => {
                dense(quote! { let x = ::mechgen_runtime::lu_solve(&jcp, &jca)?; })
            }
            JcpStrategy::LeastSquares { .. } => {
                dense(quote! { let x = ::mechgen_runtime::lstsq(&jcp, &jca)?; })
            }
            // X (for C) as the general strategy solves it.
            JcpStrategy::PerLeg { otherwise, .. } => Solve::of(otherwise, g, p),
        }
    }

    /// J̄ and C tested each on its own, the pair as the two.
    fn pair(x: TokenStream, jbar: TokenStream, c: TokenStream) -> Solve {
        let jbar_and_c = quote! { (#jbar, #c) };
        Solve {
            x,
            jbar,
            c,
            jbar_and_c,
        }
    }
}

/// `{ let v = value; if !all_finite(&v) { return Err(…) } v }`.
fn finite(bind: TokenStream, value: &TokenStream, v: TokenStream) -> TokenStream {
    quote! {{
        #bind #value;
        if !::mechgen_runtime::all_finite(&#v) {
            return Err(::mechgen_runtime::Singular::non_finite());
        }
        #v
    }}
}

/// `{ if !all_finite(&m) { return Err(…) } m }` for the matrices named
/// `names` (their entries `outputs`; the value is the matrix, or the tuple
/// of them), or the same test on the angles that decide whether they are
/// finite where the graph shows which ([`finite_when_angles_are`]): the same
/// answer from a few values.
fn checked(names: &[TokenStream], g: &Graph, outputs: &[Id]) -> TokenStream {
    let test = match finite_when_angles_are(g, outputs) {
        Some(angles) => {
            let angles = angles.iter().map(|&a| angle_sum(g, a));
            quote! { ::mechgen_runtime::all_finite_in([#(#angles),*]) }
        }
        None => quote! { #(::mechgen_runtime::all_finite(&#names))&* },
    };
    let m = match names {
        [one] => one.clone(),
        _ => quote! { (#(#names),*) },
    };
    quote! {{
        if !#test {
            return Err(::mechgen_runtime::Singular::non_finite());
        }
        #m
    }}
}

/// An angle of [`crate::ir::bounds::is_angle_sum`] written over `q`, as the body computes it
/// (the same operations in the same order, so the same value).
fn angle_sum(g: &Graph, id: Id) -> TokenStream {
    // The right operand of − and + and the operand of negation in parentheses
    // where it is itself a sum.
    let operand = |a: Id| {
        let e = angle_sum(g, a);
        match g.op(a) {
            Op::Add(..) | Op::Sub(..) => quote! { (#e) },
            _ => e,
        }
    };
    match g.op(id) {
        Op::Joint(i) => {
            let i = lit(i as usize);
            quote! { q[#i] }
        }
        Op::Const(bits) => constant(f64::from_bits(bits)),
        Op::Add(a, b) => {
            let (a, b) = (angle_sum(g, a), operand(b));
            quote! { #a + #b }
        }
        Op::Sub(a, b) => {
            let (a, b) = (angle_sum(g, a), operand(b));
            quote! { #a - #b }
        }
        Op::Neg(a) => {
            let a = operand(a);
            quote! { -#a }
        }
        op => unreachable!("{op:?} is not an angle sum (bounds::is_angle_sum)"),
    }
}

/// C = (I − J_cp J_cp⁺) J_ca; zero by construction when n_p = r.
fn consistency(
    gen: &Gen,
    plan: &ModulePlan,
    solve: &Solve,
    partitions: crate::ir::opcount::OpCount,
) -> Function {
    let Sizes { np, r, .. } = plan.sizes;
    let (count, note) = plan.jcp.consistency_count(plan.sizes, partitions);
    let (pass, param_arg) = (&gen.param_pass, &gen.param_arg);
    let Solve { x, c, .. } = solve;
    let used = match plan.jcp.general() {
        JcpStrategy::NoPassive => quote! { Partitions { jca, .. } },
        _ => quote! { Partitions { jca, jcp, .. } },
    };
    // I − J_cp J_cp⁻¹ = 0 when n_p = r (C has no rows at all when r = 0):
    // nothing to compute, nothing read.
    let zero = np == r;
    let (q, param_arg) = if zero {
        (quote! { _q }, gen.param_arg_unused.clone())
    } else {
        (quote! { q }, param_arg.clone())
    };
    let body = if zero {
        quote! { Ok([[T::ZERO; N_ACTIVE]; N_CONSTRAINTS]) }
    } else {
        quote! {
            let #used = partitions(q #pass);
            #x
            Ok(#c)
        }
    };
    Function {
        name: "consistency".into(),
        count,
        plus: note,
        tokens: quote! {
            /// The consistency matrix C = (I − J_cp J_cp⁺) J_ca of the general case:
            /// admissible active rates satisfy C θ̇_a = 0. Exactly zero when
            /// n_p = r (then J_cp J_cp⁻¹ = I).
            #[inline]
            pub fn consistency<T: Real>(#q: &[T; N] #param_arg) -> Result<Matrix<T, N_CONSTRAINTS, N_ACTIVE>, ::mechgen_runtime::Singular<T>> {
                #body
            }
        },
    }
}

/// The name of the function of [`pose_jbar_and_consistency`] (and of the
/// `Mechanism` method `Model` forwards to it).
pub(crate) const POSE_JBAR_AND_C: &str = "task_pose_reduced_jacobian_and_consistency";

/// The task pose, J̄ and C in one body (eq. 1, 8 and the general case's C),
/// where C is not zero by construction (n_p < r): one forward kinematics and
/// one J_cp solve for a control step with consistency rows. `None` for
/// n_p = r and for the per-leg platforms.
fn pose_jbar_and_consistency(
    gen: &Gen,
    plan: &ModulePlan,
    solve: &Solve,
    (pose_and_jbar, note): (crate::ir::opcount::OpCount, Option<String>),
) -> Option<Function> {
    let s = plan.sizes;
    if s.np >= s.r || matches!(plan.jcp, JcpStrategy::PerLeg { .. }) {
        return None;
    }
    let (pass, param_arg) = (&gen.param_pass, &gen.param_arg);
    let pose_ty = pose_type(gen.inputs.mechanism.space);
    let Solve { x, jbar_and_c, .. } = solve;
    // The partitions J̄ and C read (C: J_ca, and J_cp with X).
    let (used, c_count) = match &plan.jcp {
        JcpStrategy::NoPassive => (
            quote! { Partitions { jca, jma, .. } },
            crate::ir::opcount::OpCount::default(),
        ),
        JcpStrategy::Structured(e) if !e.jbar_reads_x => (
            quote! { Partitions { jca, jcp, jma, .. } },
            crate::ir::opcount::OpCount::sub_mul(s.r, s.np, s.na),
        ),
        _ => (
            quote! { Partitions { jca, jcp, jma, jmp } },
            crate::ir::opcount::OpCount::sub_mul(s.r, s.np, s.na),
        ),
    };
    Some(Function {
        name: POSE_JBAR_AND_C.into(),
        count: pose_and_jbar.plus(c_count),
        plus: note.map(|n| format!("{n}, J_ca − J_cp·X")),
        tokens: quote! {
            /// The task-frame pose, J̄ and the consistency matrix C together
            /// (eq. 1, 8 and the general case), sharing the forward kinematics
            /// and the J_cp solve: what a control step with consistency rows needs.
            #[inline]
            #[allow(clippy::type_complexity)]
            pub fn task_pose_reduced_jacobian_and_consistency<T: Real>(q: &[T; N] #param_arg) -> Result<(#pose_ty, Matrix<T, TWIST, N_ACTIVE>, Matrix<T, N_CONSTRAINTS, N_ACTIVE>), ::mechgen_runtime::Singular<T>> {
                let (pose, #used) = task_pose_and_partitions(q #pass);
                #x
                let (jbar, c) = #jbar_and_c;
                Ok((pose, jbar, c))
            }
        },
    })
}

/// `PASSIVE_JOINTS` and `solve_closure` (with `solve_newton` when structured),
/// after the closed form's branch guard where the loops have one
/// ([`super::closed_form::branch_guard`]).
fn solve_closure(
    gen: &Gen,
    plan: &ModulePlan,
    step: crate::ir::opcount::OpCount,
) -> Result<Vec<Function>, NonFiniteConstant> {
    let (m, k) = (gen.inputs.mechanism, gen.inputs.kinematics);
    let (pass, param_arg) = (&gen.param_pass, &gen.param_arg);
    let residual = quote! {
        |passive: &[T; N_PASSIVE]| residual_and_passive_jacobian(&joints(active, passive) #pass)
    };
    let (solver, newton_fn) = match &plan.newton {
        // L-leg platforms: the Newton step and the det J_cp sign by the legs.
        NewtonStrategy::PerLeg(legs) => (
            super::platform_newton::solver(&residual),
            legs.functions.clone(),
        ),
        NewtonStrategy::Structured(e) => (
            quote! {
                ::mechgen_runtime::solve_closure_with(
                    #residual,
                    |jcp: &Matrix<T, N_CONSTRAINTS, N_PASSIVE>, c: &[T; N_CONSTRAINTS]| {
                        solve_newton(jcp, &c.map(|v| [-v])).map(|x| x.map(|row| row[0]))
                    },
                    warm_start,
                    &PASSIVE_JOINTS,
                    options,
                )
            },
            e.function.clone(),
        ),
        NewtonStrategy::Dense => (
            quote! {
                ::mechgen_runtime::solve_closure(
                    #residual,
                    warm_start,
                    &PASSIVE_JOINTS,
                    options,
                )
            },
            quote! {},
        ),
    };
    let note = plan.newton.note(plan.sizes);
    let inputs = gen.inputs;
    let (solver, mut functions) =
        super::closed_form::branch_guard(m, inputs.home, inputs.trig, inputs.constants, solver)?;
    let passive = m.passive();
    let passive_revolute = passive
        .iter()
        .map(|&i| m.joints[i].kind == JointKind::Revolute);
    let (r, np) = (plan.sizes.r, plan.sizes.np);
    let (row_block, column_block) =
        super::blocks::of_passive(k, &passive).unwrap_or_else(|| (vec![0; r], vec![0; np]));
    let (row_block, column_block) = (
        row_block.into_iter().map(lit),
        column_block.into_iter().map(lit),
    );
    functions.push(Function {
        name: "solve_closure".into(),
        count: step,
        plus: Some(note),
        tokens: quote! {
            #newton_fn
            /// What [`solve_closure`] knows of the passive joints: which are
            /// angles (kept within π of the warm start), and the diagonal
            /// blocks of J_cp (loops solved in sequence), each of which keeps
            /// the sign of its determinant on one assembly mode.
            pub const PASSIVE_JOINTS: ::mechgen_runtime::PassiveJoints<N_PASSIVE, N_CONSTRAINTS> =
                ::mechgen_runtime::PassiveJoints {
                    revolute: [#(#passive_revolute),*],
                    column_block: [#(#column_block),*],
                    row_block: [#(#row_block),*],
                };
            /// The passive joints from the active ones: Newton's method on
            /// c(θ_a, θ_p) = 0 over θ_p from a warm start (eq. 2, 5, 7), bounded by
            /// `options`; the solution with its residual and iteration count, or
            /// a typed error. It stays on the warm start's assembly mode: steps of
            /// at most `options.max_step`, revolute joints within π of the warm
            /// start, and `SolveError::BranchChanged` when the sign of det J_cp
            /// (per block of [`PASSIVE_JOINTS`]; det(J_wᵀ J_cp) when n_p < r) differs
            /// between the warm start and the solution.
            #[inline]
            pub fn solve_closure<T: Real>(
                active: &[T; N_ACTIVE],
                warm_start: &[T; N_PASSIVE],
                options: &::mechgen_runtime::SolveOptions<T>
                #param_arg
            ) -> Result<::mechgen_runtime::ClosureSolution<T, N_PASSIVE>, ::mechgen_runtime::SolveError<T>> {
                #solver
            }
        },
    });
    Ok(functions)
}
