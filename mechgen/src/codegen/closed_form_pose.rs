//! `closed_form_pose_and_reduced_jacobian`: where every loop has a closed
//! form (Remark 2), the passive joints, the task pose (eq. 1) and J̄ (eq. 8)
//! from the active joints in one straight-line body. The pose and J_ma, J_mp
//! are the kinematics' with θ_p replaced by the closed form, the sines and
//! cosines of the passive angles read off the intersections' vectors
//! (`ir::rebuild`: no `sin_cos` of a passive angle), and
//! J̄ = J_ma + J_mp ∂θ_p/∂θ_a with the closed form's own rates
//! (`ir::derivative`: no J_cp elimination).

use super::emit::{emit, Names, NonFiniteConstant};
use super::module::{pose_type, Function, Gen, Shape};
use super::plan::ModulePlan;
use crate::analysis::assur;
use crate::ir::derivative::derivative;
use crate::ir::opcount::OpCount;
use crate::ir::rebuild::Rebuild;
use crate::ir::{Graph, Id};
use quote::quote;

/// The function, when every loop of the mechanism has a closed form.
pub(crate) fn function(
    gen: &Gen,
    plan: &ModulePlan,
) -> Result<Option<Function>, NonFiniteConstant> {
    let inputs = gen.inputs;
    let (m, k) = (inputs.mechanism, inputs.kinematics);
    let Some(cf) = assur::recognise(m, inputs.home).closed_form else {
        return Ok(None);
    };
    let mut g = Graph::new();
    // The closed form again (inputs [θ_a, σ] as in `solve_closure_closed_form`),
    // its own sines and cosines of earlier dyads' angles from their vectors.
    let same = |g: &mut Graph, j: usize| g.joint(j);
    let mut own = Rebuild::new(&cf.graph, &same);
    let margins: Vec<Id> = cf.margins.iter().map(|&id| own.node(&mut g, id)).collect();
    let passive: Vec<Id> = cf.passive.iter().map(|&id| own.node(&mut g, id)).collect();
    // θ of the kinematics: the active inputs and the closed form's θ_p.
    let mut theta = vec![g.zero(); m.joints.len()];
    for (i, &a) in m.active().iter().enumerate() {
        theta[a] = g.joint(i);
    }
    for (&p, &id) in m.passive().iter().zip(&passive) {
        theta[p] = id;
    }
    let joint = move |_: &mut Graph, j: usize| theta[j];
    let mut kin = Rebuild::new(&k.graph, &joint);
    let mut kin_node = |g: &mut Graph, id: Id| kin.node(g, id);
    let pose: Vec<Id> = k
        .task_pose()
        .flat()
        .into_iter()
        .map(|id| kin_node(&mut g, id))
        .collect();
    // J̄ = J_ma + J_mp ∂θ_p/∂θ_a (eq. 8 with the closed form's rates: the
    // derivative of the closed form, each angle's through its Polar form).
    let p = &plan.partitions;
    let (na, np) = (m.active().len(), passive.len());
    let rates: Vec<Vec<Id>> = passive
        .iter()
        .map(|&th| (0..na).map(|a| derivative(&mut g, th, a)).collect())
        .collect();
    let mut jbar = Vec::new();
    for (ma, mp) in p.jma.iter().zip(&p.jmp) {
        for a in 0..na {
            let mut terms = vec![kin_node(&mut g, ma[a])];
            for i in 0..np {
                let e = kin_node(&mut g, mp[i]);
                terms.push(g.mul(e, rates[i][a]));
            }
            jbar.push(g.sum(&terms));
        }
    }
    let rest: Vec<Id> = pose.into_iter().chain(jbar).collect();
    let outputs: Vec<Id> = margins
        .iter()
        .chain(&passive)
        .chain(&rest)
        .copied()
        .collect();
    let nd = cf.dyads.len();
    let mut names: Vec<String> = m
        .active()
        .iter()
        .map(|&a| m.joints[a].name.clone())
        .collect();
    names.extend((1..=nd).map(|k| format!("branch{k}")));
    let body = emit(
        &g,
        &outputs,
        &Names::of_inputs(&names, inputs.trig, inputs.constants),
    )?;
    let statements = &body.statements;
    let (margin_values, values) = body.outputs.split_at(nd);
    let (q, checks) =
        super::closed_form::inputs_and_checks(m.active().len(), &cf.dyads, margin_values, true);
    let s = plan.sizes;
    let shape = Shape::Tuple(vec![
        Shape::Vector {
            len: s.np,
            len_ty: quote! { N_PASSIVE },
        },
        Shape::Pose(m.space),
        Shape::matrix(s.tw, s.na, quote! { TWIST }, quote! { N_ACTIVE }),
    ]);
    let value = shape.value(values);
    let pose_ty = pose_type(m.space);
    let count = OpCount::of(&g, &outputs);
    let tokens = quote! {
        /// What [`closed_form_pose_and_reduced_jacobian`] returns.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct ClosedFormPoseAndJacobian<T> {
            /// θ_p, in the order of [`PASSIVE`], revolute angles within π of home.
            pub passive: [T; N_PASSIVE],
            /// The task-frame pose (eq. 1).
            pub pose: #pose_ty,
            /// J̄ = J_ma − J_mp J_cp⁻¹ J_ca (eq. 8).
            pub jbar: Matrix<T, TWIST, N_ACTIVE>,
        }
        /// The passive joints, the task-frame pose and J̄ from the active
        /// joints on the given branches (Remark 2, eq. 1, 8): the closed form
        /// of [`solve_closure_closed_form`], then the pose at that
        /// configuration sharing its terms (sin and cos of a passive angle
        /// θ = atan2(y, x) + c are (y, x)/r rotated by c, r the product of
        /// link lengths the intersection knows), and J̄ = J_ma + J_mp ∂θ_p/∂θ_a
        /// with the rates of the closed form itself (θ' = (x y' − y x')/r² +
        /// c'). Equal to [`solve_closure_closed_form`] followed by
        /// [`task_pose_and_reduced_jacobian`], for fewer operations.
        /// Outside the workspace the first dyad's `OutsideWorkspace`; at an
        /// actuator singularity (a dyad's margin 0) `Singular`.
        #[inline]
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        pub fn closed_form_pose_and_reduced_jacobian<T: Real>(
            active: &[T; N_ACTIVE],
            branch: &[::mechgen_runtime::Branch; N_DYADS],
        ) -> Result<ClosedFormPoseAndJacobian<T>, ::mechgen_runtime::MechanismError<T>> {
            let q = [#(#q),*];
            #(#statements)*
            #(#checks)*
            let (passive, pose, jbar) = #value;
            if !::mechgen_runtime::all_finite(&jbar) {
                return Err(::mechgen_runtime::Singular::non_finite().into());
            }
            Ok(ClosedFormPoseAndJacobian { passive, pose, jbar })
        }
    };
    Ok(Some(Function {
        name: "closed_form_pose_and_reduced_jacobian".into(),
        count,
        plus: None,
        tokens,
    }))
}
