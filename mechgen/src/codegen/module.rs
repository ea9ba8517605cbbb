//! One Rust module per mechanism: constants, chain poses, Jacobians, the
//! constraint residual, the partitions, J̄ and the closure solve.

use super::emit::{emit, Body, Names, NonFiniteConstant};
use crate::ir::opcount::OpCount;
use crate::ir::{Id, Kinematics, NodeMatrix, Pose};
use crate::model::{Mechanism, Space};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

/// What the generator knows besides the model: the polished home.
pub struct Inputs<'a> {
    pub mechanism: &'a Mechanism,
    pub kinematics: &'a Kinematics,
    pub home: &'a [f64],
    /// How sines and cosines are computed.
    pub trig: super::Trig,
    /// Whether J̄ of a platform may use the per-leg Schur complement.
    pub per_leg_schur: bool,
}

/// A generated function: its items and the operation count for the header.
pub struct Function {
    pub name: String,
    pub count: OpCount,
    /// What the count leaves out (a runtime call), for the header.
    pub plus: Option<String>,
    pub tokens: TokenStream,
}

pub struct ModuleParts {
    pub module: TokenStream,
    pub functions: Vec<(String, OpCount, Option<String>)>,
}

pub(crate) fn lit(v: usize) -> Literal {
    Literal::usize_unsuffixed(v)
}

pub(crate) fn flat(m: &NodeMatrix) -> Vec<Id> {
    m.iter().flatten().copied().collect()
}

/// Rows of `m`, columns `cols`.
fn select_columns(m: &NodeMatrix, cols: &[usize]) -> NodeMatrix {
    m.iter()
        .map(|row| cols.iter().map(|&c| row[c]).collect())
        .collect()
}

/// `[[a, b], [c, d]]` from a flat list of expressions, row by row.
pub(crate) fn matrix_literal(exprs: &[TokenStream], rows: usize, cols: usize) -> TokenStream {
    if cols == 0 {
        let rows = lit(rows);
        return quote! { [[]; #rows] };
    }
    let rows: Vec<TokenStream> = exprs
        .chunks(cols)
        .map(|row| quote! { [#(#row),*] })
        .collect();
    quote! { [#(#rows),*] }
}

struct Gen<'a> {
    inputs: &'a Inputs<'a>,
    joint_names: Vec<String>,
    param_names: Vec<String>,
    /// `p: &Params<T>` when the mechanism has runtime parameters.
    param_arg: TokenStream,
    /// `, p` to pass them on.
    param_pass: TokenStream,
}

impl Gen<'_> {
    fn body(&self, outputs: &[Id]) -> Result<Body, NonFiniteConstant> {
        emit(
            &self.inputs.kinematics.graph,
            outputs,
            &Names {
                joints: &self.joint_names,
                params: &self.param_names,
                trig: self.inputs.trig,
            },
        )
    }

    fn count(&self, outputs: &[Id]) -> OpCount {
        OpCount::of(&self.inputs.kinematics.graph, outputs)
    }

    /// A function of θ returning a matrix of nodes.
    fn matrix_fn(
        &self,
        name: &str,
        doc: &str,
        m: &NodeMatrix,
        rows: TokenStream,
        cols: TokenStream,
        ncols: usize,
    ) -> Result<Function, NonFiniteConstant> {
        let outputs = flat(m);
        let Body {
            statements,
            outputs: exprs,
        } = self.body(&outputs)?;
        let value = matrix_literal(&exprs, m.len(), ncols);
        let ident = Ident::new(name, Span::call_site());
        let param_arg = &self.param_arg;
        let tokens = quote! {
            #[doc = #doc]
            #[inline]
            pub fn #ident<T: Real>(q: &[T; N] #param_arg) -> Matrix<T, #rows, #cols> {
                #(#statements)*
                #value
            }
        };
        Ok(Function {
            name: name.into(),
            count: self.count(&outputs),
            plus: None,
            tokens,
        })
    }

    fn pose_fn(&self, name: &str, doc: &str, pose: &Pose) -> Result<Function, NonFiniteConstant> {
        let outputs = pose.flat();
        let Body {
            statements,
            outputs: e,
        } = self.body(&outputs)?;
        let (ret, value) = pose_value(pose, &e);
        let ident = Ident::new(name, Span::call_site());
        let param_arg = &self.param_arg;
        Ok(Function {
            name: name.into(),
            count: self.count(&outputs),
            plus: None,
            tokens: quote! {
                #[doc = #doc]
                #[inline]
                pub fn #ident<T: Real>(q: &[T; N] #param_arg) -> #ret {
                    #(#statements)*
                    #value
                }
            },
        })
    }

    /// All chain poses at once, sharing their terms (for drawing and tests).
    fn chain_poses_fn(&self, poses: &[&Pose]) -> Result<Function, NonFiniteConstant> {
        let outputs: Vec<Id> = poses.iter().flat_map(|p| p.flat()).collect();
        let Body {
            statements,
            outputs: e,
        } = self.body(&outputs)?;
        let mut values = Vec::new();
        let mut ret = quote! {};
        let mut at = 0;
        for pose in poses {
            let len = pose.flat().len();
            let (r, v) = pose_value(pose, &e[at..at + len]);
            at += len;
            ret = r;
            values.push(v);
        }
        let param_arg = &self.param_arg;
        Ok(Function {
            name: "chain_poses".into(),
            count: self.count(&outputs),
            plus: None,
            tokens: quote! {
                /// The end-frame pose of every chain, in chain order (eq. 1).
                #[inline]
                pub fn chain_poses<T: Real>(q: &[T; N] #param_arg) -> [#ret; N_CHAINS] {
                    #(#statements)*
                    [#(#values),*]
                }
            },
        })
    }
}

/// The pose type and its constructor from the flat outputs.
fn pose_value(pose: &Pose, e: &[TokenStream]) -> (TokenStream, TokenStream) {
    match pose {
        Pose::Planar { .. } => {
            let (x, y, phi) = (&e[0], &e[1], &e[2]);
            (
                quote! { ::mechgen_runtime::Pose2<T> },
                quote! { ::mechgen_runtime::Pose2 { x: #x, y: #y, phi: #phi } },
            )
        }
        Pose::Spatial { .. } => {
            let (p, r) = (&e[..3], matrix_literal(&e[3..], 3, 3));
            (
                quote! { ::mechgen_runtime::Pose3<T> },
                quote! { ::mechgen_runtime::Pose3 { position: [#(#p),*], rotation: #r } },
            )
        }
    }
}

pub fn module(inputs: &Inputs) -> Result<ModuleParts, NonFiniteConstant> {
    let m = inputs.mechanism;
    let k = inputs.kinematics;
    let gen = Gen {
        inputs,
        joint_names: m.joints.iter().map(|j| j.name.clone()).collect(),
        param_names: m.parameters.iter().map(|p| p.name.clone()).collect(),
        param_arg: if m.runtime_parameters().is_empty() {
            quote! {}
        } else {
            quote! { , p: &Params<T> }
        },
        param_pass: if m.runtime_parameters().is_empty() {
            quote! {}
        } else {
            quote! { , p }
        },
    };
    let (active, passive) = (m.active(), m.passive());
    let (n, na, np, r) = (
        m.joints.len(),
        active.len(),
        passive.len(),
        k.residual.len(),
    );
    let tw = m.space.twist_dim();
    let mut functions: Vec<Function> = Vec::new();

    for chain in &k.chains {
        functions.push(gen.pose_fn(
            &format!("pose_{}", chain.name),
            &format!(
                " Pose of the end frame of chain `{}` in the base frame (eq. 1).",
                chain.name
            ),
            &chain.pose,
        )?);
    }
    {
        let poses: Vec<&Pose> = k.chains.iter().map(|c| &c.pose).collect();
        functions.push(gen.chain_poses_fn(&poses)?);
    }
    functions.push(gen.pose_fn(
        "task_pose",
        &format!(
            " Pose of the task frame: the end frame of chain `{}` (eq. 1).",
            k.chains[k.end_effector].name
        ),
        k.task_pose(),
    )?);
    {
        let outputs = k.residual.clone();
        let Body {
            statements,
            outputs: e,
        } = gen.body(&outputs)?;
        let param_arg = &gen.param_arg;
        functions.push(Function {
            name: "constraint_residual".into(),
            count: gen.count(&outputs),
            plus: None,
            tokens: quote! {
                /// The constraint residual c(θ) (eq. 2): per closure, the reference
                /// chain's end frame minus each other chain's, in the order of
                /// [`CONSTRAINT_ROWS`]; planar angles wrapped to (−π, π], spatial
                /// orientation as the vector of the skew part of R_ref R_kᵀ.
                #[inline]
                pub fn constraint_residual<T: Real>(q: &[T; N] #param_arg) -> [T; N_CONSTRAINTS] {
                    #(#statements)*
                    [#(#e),*]
                }
            },
        });
    }
    for chain in &k.chains {
        let cols = chain.joints.len();
        let c = lit(cols);
        functions.push(gen.matrix_fn(
            &format!("jacobian_{}", chain.name),
            &format!(
                " Jacobian `S J` of chain `{}` (eq. 16–17, 39–41): its end-frame twist per joint rate, columns {:?}.",
                chain.name,
                chain.joints.iter().map(|&j| m.joints[j].name.as_str()).collect::<Vec<_>>()
            ),
            &chain.jacobian,
            quote! { TWIST },
            quote! { #c },
            cols,
        )?);
    }
    let nch = lit(k.chains.len() * tw);
    functions.push(gen.matrix_fn(
        "stacked_jacobian",
        " The stacked Jacobian J (eq. 22, 42, 52): chain blocks of `TWIST` rows, one column per joint.",
        &k.stacked_jacobian,
        quote! { #nch },
        quote! { N },
        n,
    )?);
    functions.push(gen.matrix_fn(
        "constraint_jacobian",
        " The constraint Jacobian J_c = Ã J (eq. 3, 24), Ã = [I −I 0 …; I 0 −I …] per closure.",
        &k.constraint_jacobian,
        quote! { N_CONSTRAINTS },
        quote! { N },
        n,
    )?);
    functions.push(gen.matrix_fn(
        "manipulator_jacobian",
        " The manipulator Jacobian J_m = A† J (eq. 4, 24): the task-frame chain's rows.",
        &k.manipulator_jacobian,
        quote! { TWIST },
        quote! { N },
        n,
    )?);

    // Partitions (eq. 5–6), one body so that J_c and J_m share their terms.
    let jca = select_columns(&k.constraint_jacobian, &active);
    let jcp = select_columns(&k.constraint_jacobian, &passive);
    let jma = select_columns(&k.manipulator_jacobian, &active);
    let jmp = select_columns(&k.manipulator_jacobian, &passive);
    // `partitions`, and `task_pose_and_partitions` with the task pose in the
    // same body (for `task_pose_and_reduced_jacobian`).
    let mut pose_partitions_extra = OpCount::default();
    for with_pose in [false, true] {
        let pose = k.task_pose();
        let mut outputs = if with_pose { pose.flat() } else { Vec::new() };
        let at = outputs.len();
        outputs.extend(flat(&jca));
        outputs.extend(flat(&jcp));
        outputs.extend(flat(&jma));
        outputs.extend(flat(&jmp));
        let Body {
            statements,
            outputs: e,
        } = gen.body(&outputs)?;
        let (a, b, c) = (
            at + r * na,
            at + r * na + r * np,
            at + r * na + r * np + tw * na,
        );
        let vjca = matrix_literal(&e[at..a], r, na);
        let vjcp = matrix_literal(&e[a..b], r, np);
        let vjma = matrix_literal(&e[b..c], tw, na);
        let vjmp = matrix_literal(&e[c..], tw, np);
        let parts = quote! { Partitions { jca: #vjca, jcp: #vjcp, jma: #vjma, jmp: #vjmp } };
        let param_arg = &gen.param_arg;
        let count = gen.count(&outputs);
        if with_pose {
            let (ty, value) = pose_value(pose, &e[..at]);
            pose_partitions_extra = count.saturating_sub(count_of_partitions(&functions));
            functions.push(Function {
                name: "task_pose_and_partitions".into(),
                count,
                plus: None,
                tokens: quote! {
                    /// The task-frame pose and the partitions together, sharing their terms.
                    #[inline]
                    pub fn task_pose_and_partitions<T: Real>(q: &[T; N] #param_arg) -> (#ty, Partitions<T>) {
                        #(#statements)*
                        (#value, #parts)
                    }
                },
            });
        } else {
            functions.push(Function {
                name: "partitions".into(),
                count,
                plus: None,
                tokens: quote! {
                    /// The active/passive partitions of J_c and J_m (eq. 5–6).
                    #[inline]
                    pub fn partitions<T: Real>(q: &[T; N] #param_arg) -> Partitions<T> {
                        #(#statements)*
                        #parts
                    }
                },
            });
        }
    }
    {
        let mut outputs = k.residual.clone();
        outputs.extend(flat(&jcp));
        let Body {
            statements,
            outputs: e,
        } = gen.body(&outputs)?;
        let res = &e[..r];
        let vjcp = matrix_literal(&e[r..], r, np);
        let param_arg = &gen.param_arg;
        functions.push(Function {
            name: "residual_and_passive_jacobian".into(),
            count: gen.count(&outputs),
            plus: None,
            tokens: quote! {
                /// c(θ) and J_cp = ∂c/∂θ_p together, sharing their terms: one
                /// Newton step of [`solve_closure`] (eq. 2, 5).
                #[inline]
                pub fn residual_and_passive_jacobian<T: Real>(q: &[T; N] #param_arg) -> ([T; N_CONSTRAINTS], Matrix<T, N_CONSTRAINTS, N_PASSIVE>) {
                    #(#statements)*
                    ([#(#res),*], #vjcp)
                }
            },
        });
    }

    let count_of = |name: &str| {
        functions
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.count)
            .unwrap_or_default()
    };
    let partitions_count = count_of("partitions");
    let step_count = count_of("residual_and_passive_jacobian");
    let pass = &gen.param_pass;
    let param_arg = &gen.param_arg;
    // The structured elimination of J_cp (elimination.rs), where it needs no
    // more operations than the dense lu_solve and J_mp·X; both counts go into
    // the header.
    let plan = if np > 0 && np <= r {
        super::elimination::plan(&k.graph, &jcp, &jca, &jmp)
    } else {
        None
    };
    let structured = plan
        .as_ref()
        .filter(|p| super::elimination::flops(p.structured) <= super::elimination::flops(p.dense));
    let (solve_x, solve_cost, solve_note) = if let Some(p) = structured {
        (
            quote! { let x = solve_jcp(&jcp, &jca)?; },
            p.structured,
            Some(format!(
                "solve_jcp, the structured elimination of J_cp {r}×{np} with {na} right-hand sides ({} ops with J_mp·X over its nonzero terms; the dense {} and J_mp·X: {} ops),",
                super::elimination::flops(p.structured),
                if np == r { "lu_solve" } else { "lstsq" },
                super::elimination::flops(p.dense)
            )),
        )
    } else if np == 0 {
        (quote! {}, OpCount::default(), None)
    } else if np == r {
        (
            quote! { let x = ::mechgen_runtime::lu_solve(&jcp, &jca)?; },
            OpCount::lu_solve(np, na),
            Some(match &plan {
                Some(p) => format!(
                    "lu_solve {np}×{np} with {na} right-hand sides ({} ops with J_mp·X; the structured elimination: {})",
                    super::elimination::flops(p.dense),
                    super::elimination::flops(p.structured)
                ),
                None => format!("lu_solve {np}×{np} with {na} right-hand sides"),
            }),
        )
    } else {
        (
            quote! { let x = ::mechgen_runtime::lstsq(&jcp, &jca)?; },
            OpCount::lstsq(r, np, na),
            Some(match &plan {
                Some(p) => format!(
                    "lstsq {r}×{np} with {na} right-hand sides (estimated; {} ops with J_mp·X; the structured elimination: {})",
                    super::elimination::flops(p.dense),
                    super::elimination::flops(p.structured)
                ),
                None => format!("lstsq {r}×{np} with {na} right-hand sides (estimated)"),
            }),
        )
    };
    let (jbar_value, c_value) = if let Some(p) = structured {
        let jbar = &p.jbar;
        (
            quote! {{
                let jbar: Matrix<T, TWIST, N_ACTIVE> = #jbar;
                if !::mechgen_runtime::all_finite(&jbar) {
                    return Err(::mechgen_runtime::Singular::non_finite());
                }
                jbar
            }},
            quote! {{
                let c = ::mechgen_runtime::mat_sub_mul(&jca, &jcp, &x);
                if !::mechgen_runtime::all_finite(&c) {
                    return Err(::mechgen_runtime::Singular::non_finite());
                }
                c
            }},
        )
    } else if np == 0 {
        // Nothing to solve: J̄ = J_ma and C = J_ca, checked like the solves'
        // results so that a NaN input is an error here too.
        let checked = |m: TokenStream| {
            quote! {{
                if !::mechgen_runtime::all_finite(&#m) {
                    return Err(::mechgen_runtime::Singular::non_finite());
                }
                #m
            }}
        };
        (checked(quote! { jma }), checked(quote! { jca }))
    } else {
        (
            quote! { ::mechgen_runtime::mat_sub_mul(&jma, &jmp, &x) },
            quote! { ::mechgen_runtime::mat_sub_mul(&jca, &jcp, &x) },
        )
    };
    let with_solve = |rows: usize, what: &str| match &solve_note {
        Some(s) => (
            partitions_count
                .plus(solve_cost)
                .plus(OpCount::sub_mul(rows, np, na)),
            Some(format!("including {s} and {what}")),
        ),
        None => (partitions_count, None),
    };
    let (jbar_count, jbar_note) = match (structured, &solve_note) {
        // The structured count already holds the nonzero J_mp·X products.
        (Some(p), Some(s)) => (
            partitions_count.plus(p.structured),
            Some(format!("including {s} and J_ma − J_mp·X")),
        ),
        _ => with_solve(tw, "J_ma − J_mp·X"),
    };
    let (c_count, c_note) = match (structured, &solve_note) {
        (Some(p), Some(s)) => (
            partitions_count
                .plus(p.solve)
                .plus(OpCount::sub_mul(r, np, na)),
            Some(format!("including {s} and J_ca − J_cp·X")),
        ),
        _ => with_solve(r, "J_ca − J_cp·X"),
    };
    let solve_fn = structured.map(|p| p.function.clone()).unwrap_or_default();
    // The per-leg Schur complement of L-leg platforms (platform_schur.rs),
    // where it needs fewer operations than the strategy above.
    let chosen = inputs.per_leg_schur.then(|| {
        let current = jbar_count.saturating_sub(partitions_count);
        let selects = structured.map_or(0, |p| p.selects);
        super::platform_schur::choose(m, k, [&jcp, &jca, &jma, &jmp], current, selects, &jbar_note)
    });
    let (jbar_solve, jbar_value, jbar_count, jbar_note, solve_fn) = match chosen.flatten() {
        Some(p) => {
            // C (n_p < r) still needs X from solve_jcp.
            let (f, x_fn) = (
                p.function,
                if np < r {
                    solve_fn
                } else {
                    quote! {}
                },
            );
            (
                quote! {},
                p.jbar,
                partitions_count.plus(p.count),
                Some(p.note),
                quote! { #x_fn #f },
            )
        }
        None => (solve_x.clone(), jbar_value, jbar_count, jbar_note, solve_fn),
    };
    let pose_ty = match m.space {
        Space::Planar => quote! { ::mechgen_runtime::Pose2<T> },
        Space::Spatial => quote! { ::mechgen_runtime::Pose3<T> },
    };
    functions.push(Function {
        name: "task_pose_and_reduced_jacobian".into(),
        count: jbar_count.plus(pose_partitions_extra),
        plus: jbar_note.clone(),
        tokens: quote! {
            /// The task-frame pose and J̄ together (eq. 1 and 8), sharing their
            /// terms: what a control step needs, for the price of little more
            /// than [`reduced_jacobian`].
            #[inline]
            pub fn task_pose_and_reduced_jacobian<T: Real>(q: &[T; N] #param_arg) -> Result<(#pose_ty, Matrix<T, TWIST, N_ACTIVE>), ::mechgen_runtime::Singular<T>> {
                let (pose, Partitions { jca, jcp, jma, jmp }) = task_pose_and_partitions(q #pass);
                #jbar_solve
                Ok((pose, #jbar_value))
            }
        },
    });
    functions.push(Function {
        name: "reduced_jacobian".into(),
        count: jbar_count,
        plus: jbar_note,
        tokens: quote! {
            #solve_fn
            /// The reduced Jacobian J̄ = J_ma − J_mp J_cp⁻¹ J_ca (eq. 8): task-frame
            /// twist per active joint rate; with n_p < r, J_cp⁺ in place of J_cp⁻¹
            /// (the general case). An error, with the pivot, where J_cp is singular
            /// (an actuator singularity), never a NaN.
            #[inline]
            pub fn reduced_jacobian<T: Real>(q: &[T; N] #param_arg) -> Result<Matrix<T, TWIST, N_ACTIVE>, ::mechgen_runtime::Singular<T>> {
                let Partitions { jca, jcp, jma, jmp } = partitions(q #pass);
                #jbar_solve
                Ok(#jbar_value)
            }
        },
    });
    let (c_count, c_note, c_body) = if np == r && np > 0 {
        // I − J_cp J_cp⁻¹ = 0: nothing to compute.
        (
            OpCount::default(),
            Some("zero by construction: n_p = r".to_string()),
            quote! { Ok([[T::ZERO; N_ACTIVE]; N_CONSTRAINTS]) },
        )
    } else {
        (
            c_count,
            c_note,
            quote! {
                let Partitions { jca, jcp, jma, jmp } = partitions(q #pass);
                let _ = (jma, jmp);
                #solve_x
                Ok(#c_value)
            },
        )
    };
    functions.push(Function {
        name: "consistency".into(),
        count: c_count,
        plus: c_note,
        tokens: quote! {
            /// The consistency matrix C = (I − J_cp J_cp⁺) J_ca of the general case:
            /// admissible active rates satisfy C θ̇_a = 0. Exactly zero when
            /// n_p = r (then J_cp J_cp⁻¹ = I).
            #[inline]
            pub fn consistency<T: Real>(q: &[T; N] #param_arg) -> Result<Matrix<T, N_CONSTRAINTS, N_ACTIVE>, ::mechgen_runtime::Singular<T>> {
                #c_body
            }
        },
    });
    // The Newton step through the same structured elimination, with the
    // residual as its one right-hand side, where that is cheaper than the
    // runtime's dense solve.
    let residual_column: NodeMatrix = k.residual.iter().map(|&id| vec![id]).collect();
    let newton = if np > 0 && np <= r {
        super::elimination::plan_named(
            &k.graph,
            &jcp,
            &residual_column,
            &Vec::new(),
            &super::elimination::Solve::newton(),
        )
        .filter(|p| super::elimination::flops(p.solve) <= super::elimination::flops(p.dense))
    } else {
        None
    };
    let dense_step = if np == r { "lu_solve" } else { "lstsq" };
    let (solver, step_note, newton_fn) = match &newton {
        Some(p) => (
            quote! {
                ::mechgen_runtime::solve_closure_with(
                    |passive: &[T; N_PASSIVE]| residual_and_passive_jacobian(&joints(active, passive) #pass),
                    |jcp: &Matrix<T, N_CONSTRAINTS, N_PASSIVE>, c: &[T; N_CONSTRAINTS]| {
                        solve_newton(jcp, &c.map(|v| [-v])).map(|x| x.map(|row| row[0]))
                    },
                    warm_start,
                    &PASSIVE_JOINTS,
                    options,
                )
            },
            format!(
                "per Newton step, plus solve_newton: {} ops (the dense {dense_step}: {})",
                super::elimination::flops(p.solve),
                super::elimination::flops(p.dense)
            ),
            p.function.clone(),
        ),
        None => (
            quote! {
                ::mechgen_runtime::solve_closure(
                    |passive: &[T; N_PASSIVE]| residual_and_passive_jacobian(&joints(active, passive) #pass),
                    warm_start,
                    &PASSIVE_JOINTS,
                    options,
                )
            },
            match np {
                0 => "once: nothing to solve without passive joints".to_string(),
                _ => format!("per Newton step, plus {dense_step} {r}×{np}"),
            },
            quote! {},
        ),
    };
    let passive_revolute = m
        .passive()
        .into_iter()
        .map(|i| m.joints[i].kind == crate::model::JointKind::Revolute);
    let (row_block, column_block) =
        super::blocks::of_passive(k, &m.passive()).unwrap_or_else(|| (vec![0; r], vec![0; np]));
    let (row_block, column_block) = (
        row_block.into_iter().map(lit),
        column_block.into_iter().map(lit),
    );
    functions.push(Function {
        name: "solve_closure".into(),
        count: step_count,
        plus: Some(step_note),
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

    // The closed form of Remark 2 beside Newton, where every loop has one.
    functions.extend(super::closed_form::function(m, inputs.home, inputs.trig)?);
    // The closed-form inverse kinematics of a parallel platform.
    functions.extend(super::platform::functions(m, inputs.trig)?);

    let items = constants(m, k, inputs.home);
    let params = params_struct(m);
    let model = model_impl(m);
    let doc = m
        .description
        .clone()
        .unwrap_or_else(|| format!("The mechanism `{}`.", m.name));
    let doc = format!(" {doc}");
    let src_doc = format!(" Generated by mechgen from `{}`.", m.source);
    let name = Ident::new(&m.name, Span::call_site());
    let fns: Vec<&TokenStream> = functions.iter().map(|f| &f.tokens).collect();
    let module = quote! {
        #[doc = #doc]
        #[doc = ""]
        #[doc = #src_doc]
        #[allow(clippy::all, clippy::pedantic, unused_variables, unused_parens)]
        pub mod #name {
            use ::mechgen_runtime::{Matrix, Real};
            #items
            #params
            #(#fns)*
            #model
        }
    };
    Ok(ModuleParts {
        module,
        functions: functions
            .into_iter()
            .map(|f| (f.name, f.count, f.plus))
            .collect(),
    })
}

fn constants(m: &Mechanism, k: &Kinematics, home: &[f64]) -> TokenStream {
    let (active, passive) = (m.active(), m.passive());
    let (n, na, np, r) = (
        lit(m.joints.len()),
        lit(active.len()),
        lit(passive.len()),
        lit(k.residual.len()),
    );
    let tw = lit(m.space.twist_dim());
    let nt = lit(m.task.len());
    let nch = lit(k.chains.len());
    let names = m.joints.iter().map(|j| j.name.as_str());
    let upper: Vec<Ident> = m
        .joints
        .iter()
        .map(|j| format_ident!("{}", j.name.to_uppercase()))
        .collect();
    let indices = (0..m.joints.len()).map(lit);
    // Straight-line (un)packing of θ: constant indices, no bounds checks left.
    let assemble: Vec<TokenStream> = (0..m.joints.len())
        .map(|i| match active.iter().position(|&a| a == i) {
            Some(k) => {
                let k = lit(k);
                quote! { active[#k] }
            }
            None => {
                let k = lit(passive.iter().position(|&p| p == i).unwrap_or(0));
                quote! { passive[#k] }
            }
        })
        .collect();
    let act_idx: Vec<Literal> = active.iter().map(|&i| lit(i)).collect();
    let pas_idx: Vec<Literal> = passive.iter().map(|&i| lit(i)).collect();
    let act = active.iter().map(|&i| &upper[i]);
    let pas = passive.iter().map(|&i| &upper[i]);
    let home = home.iter().map(|&v| signed(v));
    let limits = m.joints.iter().map(|j| match j.limits {
        Some((lo, hi)) => {
            let (lo, hi) = (signed(lo), signed(hi));
            quote! { Some((#lo, #hi)) }
        }
        None => quote! { None },
    });
    let task = m.task.iter().map(|&t| lit(t));
    let task_names = m.task.iter().map(|&t| m.space.task_names()[t]);
    let rows = k.constraint_rows.iter();
    let chain_names = k.chains.iter().map(|c| c.name.as_str());
    let chain_joints: Vec<Vec<Literal>> = k
        .chains
        .iter()
        .map(|c| c.joints.iter().map(|&j| lit(j)).collect())
        .collect();
    let chain_joints = chain_joints.iter().map(|js| quote! { #(#js),* });
    let ee = lit(k.end_effector);
    let space = match m.space {
        Space::Planar => quote! { ::mechgen_runtime::Space::Planar },
        Space::Spatial => quote! { ::mechgen_runtime::Space::Spatial },
    };
    quote! {
        /// Planar or spatial.
        pub const SPACE: ::mechgen_runtime::Space = #space;
        /// Joints n: the length of θ.
        pub const N: usize = #n;
        /// Active joints n_a.
        pub const N_ACTIVE: usize = #na;
        /// Passive joints n_p.
        pub const N_PASSIVE: usize = #np;
        /// Constraint equations r.
        pub const N_CONSTRAINTS: usize = #r;
        /// Controlled task components n_t.
        pub const N_TASK: usize = #nt;
        /// Rows of a twist: 3 (planar `[xdot, ydot, phidot]`) or 6 (`[v; ω]`).
        pub const TWIST: usize = #tw;
        /// Chains.
        pub const N_CHAINS: usize = #nch;
        /// Joint names, in the order of θ.
        pub const JOINT_NAMES: [&str; N] = [#(#names),*];
        /// The index of each joint in θ.
        pub mod joint {
            #(pub const #upper: usize = #indices;)*
        }
        /// Indices of θ_a in θ.
        pub const ACTIVE: [usize; N_ACTIVE] = [#(joint::#act),*];
        /// Indices of θ_p in θ.
        pub const PASSIVE: [usize; N_PASSIVE] = [#(joint::#pas),*];
        /// The home configuration, assembled (the passive values polished).
        pub const HOME: [f64; N] = [#(#home),*];
        /// Joint limits `(lo, hi)`, where the file gives them.
        pub const LIMITS: [Option<(f64, f64)>; N] = [#(#limits),*];
        /// The controlled twist rows.
        pub const TASK: [usize; N_TASK] = [#(#task),*];
        /// Names of the controlled components.
        pub const TASK_NAMES: [&str; N_TASK] = [#(#task_names),*];
        /// Names of the chains, in order.
        pub const CHAIN_NAMES: [&str; N_CHAINS] = [#(#chain_names),*];
        /// The joints of each chain, in element order: the columns of its `S J_i`.
        pub const CHAIN_JOINTS: [&[usize]; N_CHAINS] = [#(&[#chain_joints]),*];
        /// The chain whose end frame is the task frame.
        pub const END_EFFECTOR: usize = #ee;
        /// Labels of the rows of c(θ) and J_c.
        pub const CONSTRAINT_ROWS: [&str; N_CONSTRAINTS] = [#(#rows),*];

        /// The active/passive partitions of J_c and J_m (eq. 5–6).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Partitions<T> {
            pub jca: Matrix<T, N_CONSTRAINTS, N_ACTIVE>,
            pub jcp: Matrix<T, N_CONSTRAINTS, N_PASSIVE>,
            pub jma: Matrix<T, TWIST, N_ACTIVE>,
            pub jmp: Matrix<T, TWIST, N_PASSIVE>,
        }

        /// θ from θ_a and θ_p.
        #[inline]
        pub fn joints<T: Real>(active: &[T; N_ACTIVE], passive: &[T; N_PASSIVE]) -> [T; N] {
            [#(#assemble),*]
        }

        /// θ_a and θ_p from θ.
        #[inline]
        pub fn split<T: Real>(q: &[T; N]) -> ([T; N_ACTIVE], [T; N_PASSIVE]) {
            ([#(q[#act_idx]),*], [#(q[#pas_idx]),*])
        }

        /// [`HOME`] in the scalar type.
        #[inline]
        pub fn home<T: Real>() -> [T; N] {
            HOME.map(T::from_f64)
        }
    }
}

/// `Model`: this module as a `mechgen_runtime::Mechanism`, so that control
/// laws and simulators are written once for every mechanism.
fn model_impl(m: &Mechanism) -> TokenStream {
    let has_params = !m.runtime_parameters().is_empty();
    let (def, ty, pass) = if has_params {
        (
            quote! {
                /// This mechanism as a [`::mechgen_runtime::Mechanism`], with its
                /// runtime parameters.
                #[derive(Clone, Copy, Debug, PartialEq)]
                pub struct Model<T> {
                    pub params: Params<T>,
                }
            },
            quote! { Model<T> },
            quote! { , &self.params },
        )
    } else {
        (
            quote! {
                /// This mechanism as a [`::mechgen_runtime::Mechanism`].
                #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
                pub struct Model;
            },
            quote! { Model },
            quote! {},
        )
    };
    let pose = match m.space {
        Space::Planar => quote! { ::mechgen_runtime::Pose2<T> },
        Space::Spatial => quote! { ::mechgen_runtime::Pose3<T> },
    };
    let name = &m.name;
    quote! {
        #def

        impl<T: Real> ::mechgen_runtime::Mechanism<T, N, N_ACTIVE, N_PASSIVE, N_CONSTRAINTS, TWIST, N_TASK> for #ty {
            type Pose = #pose;
            const NAME: &'static str = #name;
            const SPACE: ::mechgen_runtime::Space = SPACE;
            const JOINT_NAMES: [&'static str; N] = JOINT_NAMES;
            const ACTIVE: [usize; N_ACTIVE] = ACTIVE;
            const PASSIVE: [usize; N_PASSIVE] = PASSIVE;
            const TASK: [usize; N_TASK] = TASK;
            const LIMITS: [Option<(f64, f64)>; N] = LIMITS;

            fn joints(&self, active: &[T; N_ACTIVE], passive: &[T; N_PASSIVE]) -> [T; N] {
                joints(active, passive)
            }
            fn split(&self, q: &[T; N]) -> ([T; N_ACTIVE], [T; N_PASSIVE]) {
                split(q)
            }
            fn home(&self) -> [T; N] {
                home()
            }
            fn task_pose(&self, q: &[T; N]) -> Self::Pose {
                task_pose(q #pass)
            }
            fn constraint_residual(&self, q: &[T; N]) -> [T; N_CONSTRAINTS] {
                constraint_residual(q #pass)
            }
            fn reduced_jacobian(&self, q: &[T; N]) -> Result<Matrix<T, TWIST, N_ACTIVE>, ::mechgen_runtime::Singular<T>> {
                reduced_jacobian(q #pass)
            }
            fn consistency(&self, q: &[T; N]) -> Result<Matrix<T, N_CONSTRAINTS, N_ACTIVE>, ::mechgen_runtime::Singular<T>> {
                consistency(q #pass)
            }
            fn passive_constraint_jacobian(&self, q: &[T; N]) -> Matrix<T, N_CONSTRAINTS, N_PASSIVE> {
                residual_and_passive_jacobian(q #pass).1
            }
            fn solve_closure(
                &self,
                active: &[T; N_ACTIVE],
                warm_start: &[T; N_PASSIVE],
                options: &::mechgen_runtime::SolveOptions<T>,
            ) -> Result<::mechgen_runtime::ClosureSolution<T, N_PASSIVE>, ::mechgen_runtime::SolveError<T>> {
                solve_closure(active, warm_start, options #pass)
            }
        }
    }
}

fn count_of_partitions(functions: &[Function]) -> OpCount {
    functions
        .iter()
        .find(|f| f.name == "partitions")
        .map(|f| f.count)
        .unwrap_or_default()
}

pub(crate) fn signed(v: f64) -> TokenStream {
    let l = Literal::f64_unsuffixed(v.abs());
    if v < 0.0 {
        quote! { -#l }
    } else {
        quote! { #l }
    }
}

fn params_struct(m: &Mechanism) -> TokenStream {
    let ps = m.runtime_parameters();
    if ps.is_empty() {
        return quote! {};
    }
    let fields: Vec<Ident> = ps
        .iter()
        .map(|p| Ident::new(&p.name, Span::call_site()))
        .collect();
    let values = ps.iter().map(|p| signed(p.value));
    quote! {
        /// The runtime parameters (`runtime: true` in the file), for calibration.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params<T> {
            #(pub #fields: T,)*
        }

        impl<T: Real> Default for Params<T> {
            /// The values written in the file.
            fn default() -> Self {
                Params { #(#fields: T::from_f64(#values),)* }
            }
        }
    }
}
