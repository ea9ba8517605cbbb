//! One Rust module per mechanism: constants, chain poses, Jacobians, the
//! constraint residual, the partitions, J̄ and the closure solve.

use super::composite::CallsFn;
use super::emit::{emit, Body, Names, NonFiniteConstant};
use super::plan::{Composite, CountLine, ModulePlan, Sizes};
use crate::ir::opcount::OpCount;
use crate::ir::{Graph, Id, Kinematics, NodeMatrix, Op};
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
    /// The named constants, collected while the bodies are emitted.
    pub constants: &'a super::constants::Constants,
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
    pub functions: Vec<CountLine>,
}

pub(crate) fn lit(v: usize) -> Literal {
    Literal::usize_unsuffixed(v)
}

pub(crate) fn flat(m: &NodeMatrix) -> Vec<Id> {
    m.iter().flatten().copied().collect()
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

/// How the graph outputs of a function become its return value.
pub(crate) enum Shape {
    /// A pose: planar `[x, y, phi]`, spatial `[p; rows of R]`.
    Pose(Space),
    /// `[T; len]`, the length named by `len_ty`.
    Vector { len: usize, len_ty: TokenStream },
    /// `Matrix<T, rows_ty, cols_ty>`, `rows` × `cols`.
    Matrix {
        rows: usize,
        cols: usize,
        rows_ty: TokenStream,
        cols_ty: TokenStream,
    },
    /// `[S; len_ty]`, one value of shape `S` per entry.
    Array { of: Vec<Shape>, len_ty: TokenStream },
    /// `(A, B, …)`.
    Tuple(Vec<Shape>),
    /// `Partitions { jca, jcp, jma, jmp }` (eq. 5–6).
    Partitions(Sizes),
}

impl Shape {
    pub fn matrix(rows: usize, cols: usize, rows_ty: TokenStream, cols_ty: TokenStream) -> Shape {
        Shape::Matrix {
            rows,
            cols,
            rows_ty,
            cols_ty,
        }
    }

    /// The number of graph outputs it takes.
    fn len(&self) -> usize {
        match self {
            Shape::Pose(Space::Planar) => 3,
            Shape::Pose(Space::Spatial) => 12,
            Shape::Vector { len, .. } => *len,
            Shape::Matrix { rows, cols, .. } => rows * cols,
            Shape::Array { of, .. } | Shape::Tuple(of) => of.iter().map(Shape::len).sum(),
            Shape::Partitions(s) => (s.r + s.tw) * (s.na + s.np),
        }
    }

    fn ty(&self) -> TokenStream {
        match self {
            Shape::Pose(space) => pose_type(*space),
            Shape::Vector { len_ty, .. } => quote! { [T; #len_ty] },
            Shape::Matrix {
                rows_ty, cols_ty, ..
            } => quote! { Matrix<T, #rows_ty, #cols_ty> },
            Shape::Array { of, len_ty } => {
                let one = of.first().map(Shape::ty).unwrap_or_default();
                quote! { [#one; #len_ty] }
            }
            Shape::Tuple(of) => {
                let tys = of.iter().map(Shape::ty);
                quote! { (#(#tys),*) }
            }
            Shape::Partitions(_) => quote! { Partitions<T> },
        }
    }

    /// The value from the expressions of its outputs, in order.
    pub(crate) fn value(&self, e: &[TokenStream]) -> TokenStream {
        match self {
            Shape::Pose(Space::Planar) => {
                let (x, y, phi) = (&e[0], &e[1], &e[2]);
                quote! { ::mechgen_runtime::Pose2 { x: #x, y: #y, phi: #phi } }
            }
            Shape::Pose(Space::Spatial) => {
                let (p, r) = (&e[..3], matrix_literal(&e[3..], 3, 3));
                quote! { ::mechgen_runtime::Pose3 { position: [#(#p),*], rotation: #r } }
            }
            Shape::Vector { .. } => quote! { [#(#e),*] },
            Shape::Matrix { rows, cols, .. } => matrix_literal(e, *rows, *cols),
            Shape::Array { of, .. } => {
                let values = split_values(of, e);
                quote! { [#(#values),*] }
            }
            Shape::Tuple(of) => {
                let values = split_values(of, e);
                quote! { (#(#values),*) }
            }
            Shape::Partitions(s) => {
                let parts = [(s.r, s.na), (s.r, s.np), (s.tw, s.na), (s.tw, s.np)]
                    .map(|(rows, cols)| Shape::matrix(rows, cols, quote! {}, quote! {}));
                let [jca, jcp, jma, jmp] = split_values(&parts, e)
                    .try_into()
                    .unwrap_or_else(|_| unreachable!("four partitions"));
                quote! { Partitions { jca: #jca, jcp: #jcp, jma: #jma, jmp: #jmp } }
            }
        }
    }
}

/// The values of consecutive shapes over one list of expressions.
fn split_values(shapes: &[Shape], e: &[TokenStream]) -> Vec<TokenStream> {
    let mut at = 0;
    shapes
        .iter()
        .map(|s| {
            let v = s.value(&e[at..at + s.len()]);
            at += s.len();
            v
        })
        .collect()
}

/// `Pose2<T>` or `Pose3<T>`.
pub(crate) fn pose_type(space: Space) -> TokenStream {
    match space {
        Space::Planar => quote! { ::mechgen_runtime::Pose2<T> },
        Space::Spatial => quote! { ::mechgen_runtime::Pose3<T> },
    }
}

/// A function of θ computing graph outputs in one straight-line body.
pub(crate) struct GraphFn {
    pub name: String,
    /// Doc lines, each with its leading space.
    pub doc: Vec<String>,
    pub outputs: Vec<Id>,
    pub shape: Shape,
}

impl GraphFn {
    pub fn new(name: impl Into<String>, doc: &[&str], outputs: Vec<Id>, shape: Shape) -> GraphFn {
        GraphFn {
            name: name.into(),
            doc: doc.iter().map(|d| d.to_string()).collect(),
            outputs,
            shape,
        }
    }
}

/// What every emitter of this module reads.
pub(crate) struct Gen<'a> {
    pub inputs: &'a Inputs<'a>,
    joint_names: Vec<String>,
    param_names: Vec<String>,
    /// `p: &Params<T>` when the mechanism has runtime parameters.
    pub param_arg: TokenStream,
    /// `, _p: &Params<T>` for a function that does not read them.
    pub param_arg_unused: TokenStream,
    /// `, p` to pass them on.
    pub param_pass: TokenStream,
}

impl<'a> Gen<'a> {
    fn new(inputs: &'a Inputs<'a>) -> Gen<'a> {
        let m = inputs.mechanism;
        let has_params = !m.runtime_parameters().is_empty();
        Gen {
            inputs,
            joint_names: m.joints.iter().map(|j| j.name.clone()).collect(),
            param_names: m.parameters.iter().map(|p| p.name.clone()).collect(),
            param_arg: if has_params {
                quote! { , p: &Params<T> }
            } else {
                quote! {}
            },
            param_arg_unused: if has_params {
                quote! { , _p: &Params<T> }
            } else {
                quote! {}
            },
            param_pass: if has_params {
                quote! { , p }
            } else {
                quote! {}
            },
        }
    }

    fn graph_fn(&self, f: &GraphFn) -> Result<Function, NonFiniteConstant> {
        let names = Names {
            joints: &self.joint_names,
            params: &self.param_names,
            trig: self.inputs.trig,
            constants: self.inputs.constants,
        };
        let graph = &self.inputs.kinematics.graph;
        let reads_params = graph
            .reachable(&f.outputs)
            .iter()
            .any(|&id| matches!(graph.op(id), Op::Param(_)));
        let param_arg = if reads_params {
            &self.param_arg
        } else {
            &self.param_arg_unused
        };
        graph_fn(graph, &names, f, param_arg)
    }
}

/// `pub fn name<T: Real>(q: &[T; N] [, p]) -> Shape`, one straight-line body
/// over `graph` (also the emitter of the mobile robots' functions).
pub(crate) fn graph_fn(
    graph: &Graph,
    names: &Names,
    f: &GraphFn,
    param_arg: &TokenStream,
) -> Result<Function, NonFiniteConstant> {
    let Body {
        statements,
        outputs,
    } = emit(graph, &f.outputs, names)?;
    let (ret, value) = (f.shape.ty(), f.shape.value(&outputs));
    let ident = Ident::new(&f.name, Span::call_site());
    let doc = &f.doc;
    let reads_q = graph
        .reachable(&f.outputs)
        .iter()
        .any(|&id| matches!(graph.op(id), Op::Joint(_)));
    let q = if reads_q {
        quote! { q }
    } else {
        quote! { _q }
    };
    Ok(Function {
        name: f.name.clone(),
        count: OpCount::of(graph, &f.outputs),
        plus: None,
        tokens: quote! {
            #(#[doc = #doc])*
            #[inline]
            pub fn #ident<T: Real>(#q: &[T; N] #param_arg) -> #ret {
                #(#statements)*
                #value
            }
        },
    })
}

/// A function of the module before emission: one straight-line body over
/// the graph, or calls of functions before it.
pub(crate) enum Planned {
    Graph(GraphFn),
    Calls(CallsFn),
}

/// The chain poses and the task pose (eq. 1).
fn pose_functions(gen: &Gen, plan: &ModulePlan) -> Vec<Planned> {
    let (m, k) = (gen.inputs.mechanism, gen.inputs.kinematics);
    let mut fns: Vec<Planned> = k
        .chains
        .iter()
        .map(|chain| {
            let doc = format!(
                " Pose of the end frame of chain `{}` in the base frame (eq. 1).",
                chain.name
            );
            Planned::Graph(GraphFn::new(
                format!("pose_{}", chain.name),
                &[&doc],
                chain.pose.flat(),
                Shape::Pose(m.space),
            ))
        })
        .collect();
    let doc = " The end-frame pose of every chain, in chain order (eq. 1).".to_string();
    let shape = Shape::Array {
        of: k.chains.iter().map(|_| Shape::Pose(m.space)).collect(),
        len_ty: quote! { N_CHAINS },
    };
    fns.push(match plan.composites.chain_poses {
        Composite::Calls => {
            let callees: Vec<String> = k
                .chains
                .iter()
                .map(|c| format!("pose_{}", c.name))
                .collect();
            Planned::Calls(CallsFn::array(
                "chain_poses",
                &[doc],
                shape.ty(),
                &callees,
                &gen.param_pass,
            ))
        }
        Composite::Fused => Planned::Graph(GraphFn::new(
            "chain_poses",
            &[&doc, FUSED],
            k.chains.iter().flat_map(|c| c.pose.flat()).collect(),
            shape,
        )),
    });
    let ee = &k.chains[k.end_effector].name;
    let doc = format!(" Pose of the task frame: the end frame of chain `{ee}` (eq. 1).");
    fns.push(Planned::Calls(CallsFn::single(
        "task_pose",
        &[doc],
        Shape::Pose(m.space).ty(),
        &format!("pose_{ee}"),
        &gen.param_pass,
    )));
    fns
}

/// `coupled_joints(q)`: the values k θ_master + c of the coupled joints
/// (format.md, "Coupled joints"), when there are any.
fn coupled_function(gen: &Gen) -> Option<GraphFn> {
    let (m, k) = (gen.inputs.mechanism, gen.inputs.kinematics);
    if k.coupled.is_empty() {
        return None;
    }
    let list = m.couplings().join(", ");
    let doc = format!(" The coupled joints (`mimic`), in the order of `COUPLED_NAMES`: {list}.");
    Some(GraphFn::new(
        "coupled_joints",
        &[&doc],
        k.coupled.clone(),
        Shape::Vector {
            len: k.coupled.len(),
            len_ty: quote! { N_COUPLED },
        },
    ))
}

/// The doc line of a composite kept in one body.
const FUSED: &str = " One body for all chains: their sines and cosines in one batch, and the terms they share computed once.";

/// `stacked_jacobian` or `manipulator_jacobian`: a graph body or calls.
fn spread_jacobian(gen: &Gen, how: Composite, f: GraphFn, chains: &[usize]) -> Planned {
    match how {
        Composite::Calls => Planned::Calls(CallsFn::spread(
            &f.name,
            &f.doc,
            f.shape.ty(),
            gen.inputs.kinematics,
            chains,
            &gen.param_pass,
        )),
        Composite::Fused => {
            let mut f = f;
            f.doc.push(FUSED.to_string());
            Planned::Graph(f)
        }
    }
}

/// The residual, the Jacobians and the partitions (eq. 2–6, 16–24).
fn jacobian_functions(gen: &Gen, plan: &ModulePlan) -> Vec<Planned> {
    let (m, k) = (gen.inputs.mechanism, gen.inputs.kinematics);
    let s = plan.sizes;
    let residual = || Shape::Vector {
        len: s.r,
        len_ty: quote! { N_CONSTRAINTS },
    };
    let mut fns = vec![Planned::Graph(GraphFn::new(
        "constraint_residual",
        &[
            " The constraint residual c(θ) (eq. 2): per closure, the reference",
            " chain's end frame minus each other chain's, in the order of",
            " [`CONSTRAINT_ROWS`]; planar angles wrapped to (−π, π], spatial",
            " orientation as the vector of the skew part of R_ref R_kᵀ.",
            " One body over the chains: the rows come from their end frames directly.",
        ],
        k.residual.clone(),
        residual(),
    ))];
    for chain in &k.chains {
        let cols = chain.joints.len();
        let names: Vec<&str> = chain
            .joints
            .iter()
            .map(|&j| m.joints[j].name.as_str())
            .collect();
        let doc = format!(
            " Jacobian `S J` of chain `{}` (eq. 16–17, 39–41): its end-frame twist per joint rate, columns {names:?}.",
            chain.name
        );
        let c = lit(cols);
        fns.push(Planned::Graph(GraphFn::new(
            format!("jacobian_{}", chain.name),
            &[&doc],
            flat(&chain.jacobian),
            Shape::matrix(s.tw, cols, quote! { TWIST }, quote! { #c }),
        )));
    }
    let nch = lit(k.chains.len() * s.tw);
    let n_cols =
        |rows: usize, rows_ty: TokenStream| Shape::matrix(rows, s.n, rows_ty, quote! { N });
    let all: Vec<usize> = (0..k.chains.len()).collect();
    fns.push(spread_jacobian(
        gen,
        plan.composites.stacked_jacobian,
        GraphFn::new(
            "stacked_jacobian",
            &[" The stacked Jacobian J (eq. 22, 42, 52): chain blocks of `TWIST` rows, one column per joint."],
            flat(&k.stacked_jacobian),
            n_cols(k.chains.len() * s.tw, quote! { #nch }),
        ),
        &all,
    ));
    fns.push(Planned::Graph(GraphFn::new(
        "constraint_jacobian",
        &[
            " The constraint Jacobian J_c = Ã J (eq. 3, 24), Ã = [I −I 0 …; I 0 −I …] per closure.",
            " One body over the chains: each row is a difference of their columns.",
        ],
        flat(&k.constraint_jacobian),
        n_cols(s.r, quote! { N_CONSTRAINTS }),
    )));
    fns.push(spread_jacobian(
        gen,
        plan.composites.manipulator_jacobian,
        GraphFn::new(
            "manipulator_jacobian",
            &[" The manipulator Jacobian J_m = A† J (eq. 4, 24): the task-frame chain's rows."],
            flat(&k.manipulator_jacobian),
            n_cols(s.tw, quote! { TWIST }),
        ),
        &[k.end_effector],
    ));
    fns
}

/// The partitions (eq. 5–6), one body so that J_c and J_m share their terms,
/// again with the task pose (for `task_pose_and_reduced_jacobian`) and the
/// residual with J_cp (a Newton step): fused, because they share terms.
fn partition_functions(gen: &Gen, plan: &ModulePlan) -> Vec<GraphFn> {
    let (m, k) = (gen.inputs.mechanism, gen.inputs.kinematics);
    let s = plan.sizes;
    let mut fns = Vec::new();
    let p = &plan.partitions;
    let parts: Vec<Id> = [&p.jca, &p.jcp, &p.jma, &p.jmp]
        .into_iter()
        .flat_map(flat)
        .collect();
    fns.push(GraphFn::new(
        "partitions",
        &[" The active/passive partitions of J_c and J_m (eq. 5–6)."],
        parts.clone(),
        Shape::Partitions(s),
    ));
    fns.push(GraphFn::new(
        "task_pose_and_partitions",
        &[" The task-frame pose and the partitions together, sharing their terms."],
        k.task_pose().flat().into_iter().chain(parts).collect(),
        Shape::Tuple(vec![Shape::Pose(m.space), Shape::Partitions(s)]),
    ));
    fns.push(GraphFn::new(
        "residual_and_passive_jacobian",
        &[
            " c(θ) and J_cp = ∂c/∂θ_p together, sharing their terms: one",
            " Newton step of [`solve_closure`] (eq. 2, 5).",
        ],
        k.residual.iter().copied().chain(flat(&p.jcp)).collect(),
        Shape::Tuple(vec![
            Shape::Vector {
                len: s.r,
                len_ty: quote! { N_CONSTRAINTS },
            },
            Shape::matrix(s.r, s.np, quote! { N_CONSTRAINTS }, quote! { N_PASSIVE }),
        ]),
    ));
    fns
}

/// The count of the function named `name` among `functions`.
pub(crate) fn count_of(functions: &[Function], name: &str) -> OpCount {
    functions
        .iter()
        .find(|f| f.name == name)
        .map(|f| f.count)
        .unwrap_or_default()
}

pub fn module(inputs: &Inputs) -> Result<ModuleParts, NonFiniteConstant> {
    let (m, k) = (inputs.mechanism, inputs.kinematics);
    let gen = Gen::new(inputs);
    let plan = ModulePlan::new(m, k, inputs.trig, inputs.per_leg_schur);
    let mut functions = Vec::new();
    for f in pose_functions(&gen, &plan)
        .into_iter()
        .chain(coupled_function(&gen).map(Planned::Graph))
        .chain(jacobian_functions(&gen, &plan))
        .chain(
            partition_functions(&gen, &plan)
                .into_iter()
                .map(Planned::Graph),
        )
    {
        let f = match f {
            Planned::Graph(f) => gen.graph_fn(&f)?,
            Planned::Calls(f) => super::composite::emit(&gen, &f, &functions),
        };
        functions.push(f);
    }
    functions.extend(super::reduced::functions(&gen, &plan, &functions)?);
    // The closed form of Remark 2 beside Newton, where every loop has one.
    functions.extend(super::closed_form::function(
        m,
        inputs.home,
        inputs.trig,
        inputs.constants,
    )?);
    // Its passive joints, pose and J̄ in one body (closed_form_pose.rs).
    functions.extend(super::closed_form_pose::function(&gen, &plan)?);
    // Where only some loops have one: closed form, then Newton (mixed_closure.rs).
    functions.extend(super::mixed_closure::functions(&gen)?);
    // The closed-form inverse kinematics of a parallel platform.
    functions.extend(super::platform::functions(
        m,
        inputs.home,
        inputs.trig,
        inputs.constants,
    )?);
    Ok(ModuleParts {
        module: module_tokens(m, k, inputs.home, &functions, inputs.constants.block()),
        functions: functions
            .into_iter()
            .map(|f| CountLine {
                name: f.name,
                count: f.count,
                note: f.plus,
            })
            .collect(),
    })
}

/// `pub mod name { … }` around the constants and the functions.
fn module_tokens(
    m: &Mechanism,
    k: &Kinematics,
    home: &[f64],
    functions: &[Function],
    consts: TokenStream,
) -> TokenStream {
    let items = constants(m, k, home);
    let params = params_struct(m);
    let model = model_impl(m, functions);
    let doc = m
        .description
        .clone()
        .unwrap_or_else(|| format!("The mechanism `{}`.", m.name));
    let doc = format!(" {doc}");
    let src_doc = format!(" Generated by mechgen from `{}`.", m.source);
    let coupled_doc = (!m.coupled.is_empty()).then(|| {
        format!(
            " Coupled joints (`mimic`, not in θ; their columns add into their masters'): {}.",
            m.couplings().join(", ")
        )
    });
    let coupled_doc = coupled_doc.iter();
    let structure = structure_doc(m, k);
    // functions and locals are named after the chains and joints as written
    // (`pose_<chain>`, `q_<joint>`; an imported frame or joint such as
    // Gepetto's `closedloop1_B`): such names keep their case
    let names = m.chains.iter().map(|c| &c.name);
    let mut names = names
        .chain(m.joints.iter().map(|j| &j.name))
        .chain(m.coupled.iter().map(|c| &c.name));
    let mixed_case = names.any(|n| n.chars().any(|ch| ch.is_ascii_uppercase()));
    let allow = mixed_case.then(|| quote! { #[allow(non_snake_case)] });
    let name = Ident::new(&m.name, Span::call_site());
    let fns = functions.iter().map(|f| &f.tokens);
    quote! {
        #[doc = #doc]
        #[doc = ""]
        #[doc = #src_doc]
        #(#[doc = ""] #[doc = #coupled_doc])*
        #(#[doc = #structure])*
        #allow
        pub mod #name {
            use ::mechgen_runtime::{Matrix, Real};
            #items
            #consts
            #params
            #(#fns)*
            #model
        }
    }
}

/// The module doc's lines on the constraint structure (docs/method.md): the
/// closure rows kept where some were dependent, and the joints locked to
/// remove idle motions. None for a mechanism with neither.
fn structure_doc(m: &Mechanism, k: &Kinematics) -> Vec<String> {
    let mut lines = Vec::new();
    let mut row = 0;
    for c in &m.closures {
        let count = c.equations(m.space);
        if let Some(sel) = &c.selection {
            let kept = k.constraint_rows[row..row + count].join(", ");
            lines.push(format!(" Closure rows kept: {kept} ({}).", sel.reason));
        }
        row += count;
    }
    for l in &m.locked {
        let constant = crate::analysis::idle::locked_parameter(&l.name).to_uppercase();
        lines.push(format!(
            " Joint `{}` is locked at its assembled home value, `consts::{constant}` (not in θ): {}.",
            l.name, l.reason
        ));
    }
    if !lines.is_empty() {
        lines.insert(0, String::new());
    }
    lines
}

/// The constants and helpers at the top of a module: sizes, joints, home and
/// limits, task and chains, the partitions' type, and the packing of θ.
fn constants(m: &Mechanism, k: &Kinematics, home: &[f64]) -> TokenStream {
    let items = [
        size_constants(m, k),
        joint_constants(m),
        coupled_constants(m),
        configuration_constants(m, home),
        task_constants(m, k),
        partitions_type(),
        packing_functions(m),
    ];
    quote! { #(#items)* }
}

/// `SPACE` and the sizes n, n_a, n_p, r, n_t, the twist rows and the chains.
fn size_constants(m: &Mechanism, k: &Kinematics) -> TokenStream {
    let (n, na, np, r) = (
        lit(m.joints.len()),
        lit(m.active().len()),
        lit(m.passive().len()),
        lit(k.residual.len()),
    );
    let tw = lit(m.space.twist_dim());
    let nt = lit(m.task.len());
    let nch = lit(k.chains.len());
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
    }
}

/// The joints' constant names (`joint::NAME`), upper-cased.
fn joint_idents(m: &Mechanism) -> Vec<Ident> {
    m.joints
        .iter()
        .map(|j| format_ident!("{}", j.name.to_uppercase()))
        .collect()
}

/// `JOINT_NAMES`, the index of each joint (`joint::NAME`), `ACTIVE` and `PASSIVE`.
fn joint_constants(m: &Mechanism) -> TokenStream {
    let names = m.joints.iter().map(|j| j.name.as_str());
    let upper = joint_idents(m);
    let indices = (0..m.joints.len()).map(lit);
    let act = m.active().into_iter().map(|i| &upper[i]);
    let pas = m.passive().into_iter().map(|i| &upper[i]);
    quote! {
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
    }
}

/// `N_COUPLED` and `COUPLED_NAMES`, when there are coupled joints.
fn coupled_constants(m: &Mechanism) -> TokenStream {
    if m.coupled.is_empty() {
        return quote! {};
    }
    let n = lit(m.coupled.len());
    let names = m.coupled.iter().map(|c| c.name.as_str());
    quote! {
        /// Coupled joints (`mimic`): not in θ, see `coupled_joints`.
        pub const N_COUPLED: usize = #n;
        /// Their names, in the order of `coupled_joints`.
        pub const COUPLED_NAMES: [&str; N_COUPLED] = [#(#names),*];
    }
}

/// `HOME` (assembled) and `LIMITS`.
fn configuration_constants(m: &Mechanism, home: &[f64]) -> TokenStream {
    let home = home.iter().map(|&v| signed(v));
    let limits = m.joints.iter().map(|j| match j.limits {
        Some((lo, hi)) => {
            let (lo, hi) = (signed(lo), signed(hi));
            quote! { Some((#lo, #hi)) }
        }
        None => quote! { None },
    });
    quote! {
        /// The home configuration, assembled (the passive values polished;
        /// the active ones as written, so a rounded π/2 stays rounded).
        #[allow(clippy::approx_constant)]
        pub const HOME: [f64; N] = [#(#home),*];
        /// Joint limits `(lo, hi)`, where the file gives them (as written: a
        /// rounded π stays rounded).
        #[allow(clippy::approx_constant)]
        pub const LIMITS: [Option<(f64, f64)>; N] = [#(#limits),*];
    }
}

/// The task rows and names, the chains and their joints, the end effector
/// and the labels of the constraint rows.
fn task_constants(m: &Mechanism, k: &Kinematics) -> TokenStream {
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
    quote! {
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
    }
}

/// The type of the partitions of J_c and J_m.
fn partitions_type() -> TokenStream {
    quote! {
        /// The active/passive partitions of J_c and J_m (eq. 5–6).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Partitions<T> {
            pub jca: Matrix<T, N_CONSTRAINTS, N_ACTIVE>,
            pub jcp: Matrix<T, N_CONSTRAINTS, N_PASSIVE>,
            pub jma: Matrix<T, TWIST, N_ACTIVE>,
            pub jmp: Matrix<T, TWIST, N_PASSIVE>,
        }
    }
}

/// `joints` (θ from θ_a and θ_p), `split` and `home`.
fn packing_functions(m: &Mechanism) -> TokenStream {
    let (active, passive) = (m.active(), m.passive());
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
    let unused = |name: &str, empty: bool| format_ident!("{}{name}", if empty { "_" } else { "" });
    let (active_arg, passive_arg) = (
        unused("active", active.is_empty()),
        unused("passive", passive.is_empty()),
    );
    let act_idx: Vec<Literal> = active.iter().map(|&i| lit(i)).collect();
    let pas_idx: Vec<Literal> = passive.iter().map(|&i| lit(i)).collect();
    quote! {
        /// θ from θ_a and θ_p.
        #[inline]
        pub fn joints<T: Real>(#active_arg: &[T; N_ACTIVE], #passive_arg: &[T; N_PASSIVE]) -> [T; N] {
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
fn model_impl(m: &Mechanism, functions: &[Function]) -> TokenStream {
    let (def, ty, pass) = model_type(m);
    let pose_jbar_and_c = functions
        .iter()
        .any(|f| f.name == super::reduced::POSE_JBAR_AND_C)
        .then(|| {
            quote! {
                fn task_pose_reduced_jacobian_and_consistency(&self, q: &[T; N]) -> Result<(Self::Pose, Matrix<T, TWIST, N_ACTIVE>, Matrix<T, N_CONSTRAINTS, N_ACTIVE>), ::mechgen_runtime::Singular<T>> {
                    task_pose_reduced_jacobian_and_consistency(q #pass)
                }
            }
        });
    let pose = match m.space {
        Space::Planar => quote! { ::mechgen_runtime::Pose2<T> },
        Space::Spatial => quote! { ::mechgen_runtime::Pose3<T> },
    };
    let name = &m.name;
    let methods = model_methods(&pass);
    // A platform's closed-form J̄⁻¹ (codegen/platform.rs) for the control law.
    let has_params = !m.runtime_parameters().is_empty();
    let inverse = (!has_params && crate::analysis::platform::recognise(m).is_some()).then(|| {
        quote! {
            const INVERSE_JACOBIAN: bool = true;
            fn inverse_jacobian(&self, pose: &Self::Pose) -> Option<Matrix<T, N_ACTIVE, TWIST>> {
                Some(inverse_kinematics_and_jacobian(pose).1)
            }
        }
    });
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
            const FINITE_JACOBIANS: bool = true;

            #methods
            #pose_jbar_and_c
            #inverse
        }
    }
}

/// The definition of `Model` (with the runtime parameters, if any), its
/// type and the argument that passes them on (`, &self.params`).
fn model_type(m: &Mechanism) -> (TokenStream, TokenStream, TokenStream) {
    if m.runtime_parameters().is_empty() {
        return (
            quote! {
                /// This mechanism as a [`::mechgen_runtime::Mechanism`].
                #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
                pub struct Model;
            },
            quote! { Model },
            quote! {},
        );
    }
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
}

/// The methods of `Model`'s `Mechanism` impl: calls of the module's
/// functions, with `pass` after their arguments.
fn model_methods(pass: &TokenStream) -> TokenStream {
    quote! {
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
        fn task_pose_and_reduced_jacobian(&self, q: &[T; N]) -> Result<(Self::Pose, Matrix<T, TWIST, N_ACTIVE>), ::mechgen_runtime::Singular<T>> {
            task_pose_and_reduced_jacobian(q #pass)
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
