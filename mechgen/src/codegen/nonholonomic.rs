//! The module of a mobile robot (paper Sec. 5): A(θ), Ã(θ) with A Ã = 0, the
//! model θ̇ = Ã(θ) u (eq. 63), wheel speeds, the tracking point and the task
//! frame with their Jacobians through Ã. Same guarantees as the holonomic
//! modules: generic over `T: Real`, static sizes, no heap, no panic.

use super::emit::{emit, Body, Names, NonFiniteConstant};
use super::module::{flat, lit, matrix_literal, signed};
use super::{GenerateError, Generated, GENERATOR_VERSION};
use crate::ir::nonholonomic::{build, Construction, MobileModel};
use crate::ir::opcount::OpCount;
use crate::ir::{Id, NodeMatrix};
use crate::model::mobile::MobileRobot;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

struct Gen<'a> {
    model: &'a MobileModel,
    /// Names of the counted functions and their counts, for the header.
    counts: Vec<(String, OpCount)>,
}

impl Gen<'_> {
    fn body(&self, outputs: &[Id]) -> Result<Body, NonFiniteConstant> {
        emit(
            &self.model.graph,
            outputs,
            &Names {
                joints: &self.model.names,
                params: &[],
                trig: super::Trig::default(),
            },
        )
    }

    /// `pub fn name<T: Real>(q: &[T; N]) -> Matrix<T, rows, cols>`.
    fn matrix_fn(
        &mut self,
        name: &str,
        doc: &str,
        m: &NodeMatrix,
        rows: TokenStream,
        cols: TokenStream,
        ncols: usize,
    ) -> Result<TokenStream, NonFiniteConstant> {
        let outputs = flat(m);
        let Body {
            statements,
            outputs: exprs,
        } = self.body(&outputs)?;
        self.counts
            .push((name.to_string(), OpCount::of(&self.model.graph, &outputs)));
        let value = matrix_literal(&exprs, m.len(), ncols);
        let ident = Ident::new(name, Span::call_site());
        Ok(quote! {
            #[doc = #doc]
            #[inline]
            pub fn #ident<T: Real>(q: &[T; N]) -> Matrix<T, #rows, #cols> {
                #(#statements)*
                #value
            }
        })
    }

    /// `pub fn name<T: Real>(q: &[T; N]) -> [T; K]`.
    fn vector_fn(
        &mut self,
        name: &str,
        doc: &str,
        v: &[Id],
    ) -> Result<TokenStream, NonFiniteConstant> {
        let Body {
            statements,
            outputs: exprs,
        } = self.body(v)?;
        self.counts
            .push((name.to_string(), OpCount::of(&self.model.graph, v)));
        let ident = Ident::new(name, Span::call_site());
        let k = lit(v.len());
        Ok(quote! {
            #[doc = #doc]
            #[inline]
            pub fn #ident<T: Real>(q: &[T; N]) -> [T; #k] {
                #(#statements)*
                [#(#exprs),*]
            }
        })
    }
}

/// Generate the module of a mobile robot.
pub fn generate_mobile(robot: &MobileRobot) -> Result<Generated, GenerateError> {
    let model = build(robot).map_err(|e| {
        GenerateError::Prepare(crate::frontend::diagnostic::Diagnostic::new(
            &robot.source,
            crate::frontend::diagnostic::Span::start(),
            e.0,
        ))
    })?;
    let mut gen = Gen {
        model: &model,
        counts: Vec::new(),
    };
    let nf = |e: NonFiniteConstant| GenerateError::NonFinite(e.0);
    let (n, nu, rows) = (model.n(), model.n_inputs(), model.pfaffian.len());
    let pfaffian = gen
        .matrix_fn(
            "pfaffian",
            " A(θ): the velocity constraints A(θ) θ̇ = 0 (Sec. 5), one row per wheel (no-slip) then the file's rows.",
            &model.pfaffian,
            quote! { N_ROWS },
            quote! { N },
            n,
        )
        .map_err(nf)?;
    let annihilator = gen
        .matrix_fn(
            "annihilator",
            " Ã(θ): a basis of the null space of A(θ), A Ã = 0 (eq. 63); column k is the velocity of input k.",
            &model.annihilator,
            quote! { N },
            quote! { N_INPUTS },
            nu,
        )
        .map_err(nf)?;
    let wheels = gen
        .matrix_fn(
            "wheel_speed_matrix",
            " Spin rate of each wheel (rad/s, rolling without slipping) per input: ψ̇ = W(θ) u.",
            &model.wheel_speeds,
            quote! { N_WHEELS },
            quote! { N_INPUTS },
            nu,
        )
        .map_err(nf)?;
    let point = gen
        .vector_fn(
            "tracking_point",
            " Position of the tracking point in the world frame.",
            &model.point,
        )
        .map_err(nf)?;
    let point_jacobian = gen
        .matrix_fn(
            "tracking_jacobian",
            " ∂P/∂θ Ã(θ): the velocity of the tracking point per input (the decoupling matrix of input-output linearisation).",
            &model.point_jacobian,
            quote! { 2 },
            quote! { N_INPUTS },
            nu,
        )
        .map_err(nf)?;
    let task_pose = gen
        .vector_fn(
            "task_pose",
            " `[x, y, phi]` of the task frame: the arm's end frame, or the body.",
            &model.task_pose,
        )
        .map_err(nf)?;
    let task_jacobian = gen
        .matrix_fn(
            "task_jacobian",
            " The task Jacobian through Ã: ∂(task pose)/∂θ Ã(θ), rows `[x, y, phi]` per input.",
            &model.task_jacobian,
            quote! { 3 },
            quote! { N_INPUTS },
            nu,
        )
        .map_err(nf)?;
    let determinant = match &model.construction {
        Construction::Elimination { det, .. } => gen
            .vector_fn(
                "pivot_determinant",
                " The product of the pivots of the elimination that gives Ã: Ã is valid where it is away from 0.",
                &[det.to_owned()],
            )
            .map_err(nf)?,
        Construction::Wheels { .. } => quote! {},
    };

    let n_lit = lit(n);
    let nu_lit = lit(nu);
    let rows_lit = lit(rows);
    let nw = lit(robot.wheels.len());
    let names = model.names.iter().map(String::as_str);
    let inputs = model.inputs.iter().map(String::as_str);
    let wheel_names = robot.wheels.iter().map(|w| w.name.as_str());
    let radii = robot.wheels.iter().map(|w| signed(w.radius));
    let home = robot.home().into_iter().map(signed);
    let limits = robot.variables.iter().map(|v| match v.limits {
        Some((lo, hi)) => {
            let (lo, hi) = (signed(lo), signed(hi));
            quote! { Some((#lo, #hi)) }
        }
        None => quote! { None },
    });
    let task: Vec<usize> = robot.arm.as_ref().map_or(vec![0, 1, 2], |a| a.task.clone());
    let nt = lit(task.len());
    let task = task.into_iter().map(lit);
    let module_name = Ident::new(&robot.name, Span::call_site());
    let doc = format!(" {}", robot.description.as_deref().unwrap_or(&robot.name));
    let origin = format!(
        " Generated by mechgen from `{}`: a nonholonomic system (Sec. 5).",
        robot.source
    );
    let module = quote! {
        #[doc = #doc]
        #[doc = ""]
        #[doc = #origin]
        #[allow(clippy::all, clippy::pedantic, unused_variables, unused_parens)]
        pub mod #module_name {
            use ::mechgen_runtime::{Matrix, Real};
            /// Coordinates n of θ: `x`, `y`, `phi`, wheel angles, arm joints.
            pub const N: usize = #n_lit;
            /// Inputs n − rank A: the columns of Ã.
            pub const N_INPUTS: usize = #nu_lit;
            /// Rows of A(θ).
            pub const N_ROWS: usize = #rows_lit;
            /// Wheels.
            pub const N_WHEELS: usize = #nw;
            /// Controlled components of the task pose.
            pub const N_TASK: usize = #nt;
            /// Names of the coordinates of θ.
            pub const NAMES: [&str; N] = [#(#names),*];
            /// Names of the inputs u.
            pub const INPUT_NAMES: [&str; N_INPUTS] = [#(#inputs),*];
            /// Names of the wheels, in file order.
            pub const WHEEL_NAMES: [&str; N_WHEELS] = [#(#wheel_names),*];
            /// Wheel radii, in file order.
            pub const WHEEL_RADII: [f64; N_WHEELS] = [#(#radii),*];
            /// The home configuration.
            pub const HOME: [f64; N] = [#(#home),*];
            /// Limits `(lo, hi)` of the coordinates, where the file gives them.
            pub const LIMITS: [Option<(f64, f64)>; N] = [#(#limits),*];
            /// The controlled rows of the task pose `[x, y, phi]`.
            pub const TASK: [usize; N_TASK] = [#(#task),*];
            /// [`HOME`] in the scalar type.
            #[inline]
            pub fn home<T: Real>() -> [T; N] {
                HOME.map(T::from_f64)
            }
            #pfaffian
            #annihilator
            /// The kinematic model θ̇ = Ã(θ) u (eq. 63).
            #[inline]
            pub fn velocity<T: Real>(q: &[T; N], u: &[T; N_INPUTS]) -> [T; N] {
                ::mechgen_runtime::mat_vec(&annihilator(q), u)
            }
            #wheels
            /// Wheel spin rates for inputs u.
            #[inline]
            pub fn wheel_speeds<T: Real>(q: &[T; N], u: &[T; N_INPUTS]) -> [T; N_WHEELS] {
                ::mechgen_runtime::mat_vec(&wheel_speed_matrix(q), u)
            }
            #point
            #point_jacobian
            #task_pose
            #task_jacobian
            #determinant
        }
    };
    let file: syn::File = syn::parse2(module)
        .map_err(|e| GenerateError::Internal(format!("generated code does not parse: {e}")))?;
    let mut header = format!(
        "// @generated by mechgen {GENERATOR_VERSION} from {} (format 1, mobile_base). Do not edit.\n\
         //\n\
         // Operation counts (add includes sub; negations are free):\n",
        robot.source
    );
    for (name, count) in &gen.counts {
        header.push_str(&format!("//   {name}: {count}\n"));
    }
    header.push('\n');
    Ok(Generated {
        name: robot.name.clone(),
        source: header + &prettyplease::unparse(&file),
    })
}
