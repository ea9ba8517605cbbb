//! The closed-form inverse kinematics of a parallel platform
//! ([`crate::analysis::platform`]) as generated functions of the task pose.

use super::emit::{emit, Names, NonFiniteConstant};
use super::module::Function;
use crate::analysis::platform;
use crate::ir::opcount::OpCount;
use crate::model::{Mechanism, Space};
use proc_macro2::Literal;
use quote::quote;

/// `inverse_kinematics` and `inverse_kinematics_and_jacobian`, when `m` is a
/// platform of legs with one active prismatic joint each.
pub fn functions(
    m: &Mechanism,
    trig: super::Trig,
    constants: &super::constants::Constants,
) -> Result<Vec<Function>, NonFiniteConstant> {
    let Some(ik) = platform::recognise(m) else {
        return Ok(Vec::new());
    };
    let (names, inputs, pose_ty) = match m.space {
        Space::Planar => (
            vec!["x".to_string(), "y".into(), "phi".into()],
            quote! { [pose.x, pose.y, pose.phi] },
            quote! { ::mechgen_runtime::Pose2<T> },
        ),
        Space::Spatial => {
            let mut names: Vec<String> = ["px", "py", "pz"].map(String::from).to_vec();
            let mut entries = vec![
                quote! { pose.position[0] },
                quote! { pose.position[1] },
                quote! { pose.position[2] },
            ];
            for i in 0..3 {
                for j in 0..3 {
                    names.push(format!("r{}{}", i + 1, j + 1));
                    let (i, j) = (Literal::usize_unsuffixed(i), Literal::usize_unsuffixed(j));
                    entries.push(quote! { pose.rotation[#i][#j] });
                }
            }
            (
                names,
                quote! { [#(#entries),*] },
                quote! { ::mechgen_runtime::Pose3<T> },
            )
        }
    };
    let names = Names {
        joints: &names,
        params: &[],
        trig,
        constants,
    };
    let lengths = emit(&ik.graph, &ik.lengths, &names)?;
    let (st, d) = (&lengths.statements, &lengths.outputs);
    let mut both = ik.lengths.clone();
    both.extend(ik.inverse_jacobian.iter().flatten());
    let body = emit(&ik.graph, &both, &names)?;
    let na = ik.lengths.len();
    let (d2, rows) = body.outputs.split_at(na);
    let tw = m.space.twist_dim();
    let rows = rows.chunks(tw).map(|r| quote! { [#(#r),*] });
    let st2 = &body.statements;
    Ok(vec![
        Function {
            name: "inverse_kinematics".into(),
            count: OpCount::of(&ik.graph, &ik.lengths),
            plus: None,
            tokens: quote! {
                /// The active joints (leg lengths d_i = |A_i − B_i|, A_i = p + R a_i)
                /// from the platform pose, in closed form. The forward direction
                /// has no closed form in general: [`solve_closure`] (Newton).
                #[inline]
                pub fn inverse_kinematics<T: Real>(pose: &#pose_ty) -> [T; N_ACTIVE] {
                    let q = #inputs;
                    #(#st)*
                    [#(#d),*]
                }
            },
        },
        Function {
            name: "inverse_kinematics_and_jacobian".into(),
            count: OpCount::of(&ik.graph, &both),
            plus: None,
            tokens: quote! {
                /// The leg lengths and the inverse Jacobian from the platform pose:
                /// row i is [u_iᵀ, ((R a_i) × u_i)ᵀ] with u_i = (A_i − B_i)/d_i
                /// (planar: [u_x, u_y, (R a_i × u_i)_z]), so that θ̇_a = J⁻¹ [v; ω];
                /// the inverse of J̄ (eq. 8) with no elimination of J_cp.
                #[inline]
                pub fn inverse_kinematics_and_jacobian<T: Real>(pose: &#pose_ty) -> ([T; N_ACTIVE], Matrix<T, N_ACTIVE, TWIST>) {
                    let q = #inputs;
                    #(#st2)*
                    ([#(#d2),*], [#(#rows),*])
                }
            },
        },
    ])
}
