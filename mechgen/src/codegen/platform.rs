//! The closed-form inverse kinematics of a parallel platform
//! ([`crate::analysis::platform`]) as generated functions of the task pose.

use super::emit::{emit, Names, NonFiniteConstant};
use super::module::Function;
use crate::analysis::{platform, revolute_legs};
use crate::ir::opcount::OpCount;
use crate::model::{Mechanism, Space};
use proc_macro2::Literal;
use proc_macro2::TokenStream;
use quote::quote;

/// `inverse_kinematics` and `inverse_kinematics_and_jacobian`, when `m` is a
/// platform of legs with one active prismatic joint each, or of legs with one
/// active revolute each ([`revolute_legs`], with the assembled `home`).
pub fn functions(
    m: &Mechanism,
    home: &[f64],
    trig: super::Trig,
    constants: &super::constants::Constants,
) -> Result<Vec<Function>, NonFiniteConstant> {
    let Some(ik) = platform::recognise(m) else {
        return match revolute_legs::recognise(m, home) {
            Some(ik) => revolute_functions(&ik, trig, constants),
            None => Ok(Vec::new()),
        };
    };
    let (names, entries, pose_ty) = pose_inputs(m.space);
    let inputs = quote! { [#(#entries),*] };
    let names = Names::of_inputs(&names, trig, constants);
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

/// The names of the pose's entries (the graph's inputs), their expressions
/// from `pose`, and the pose's type.
fn pose_inputs(space: Space) -> (Vec<String>, Vec<TokenStream>, TokenStream) {
    match space {
        Space::Planar => (
            vec!["x".to_string(), "y".into(), "phi".into()],
            vec![quote! { pose.x }, quote! { pose.y }, quote! { pose.phi }],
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
            (names, entries, quote! { ::mechgen_runtime::Pose3<T> })
        }
    }
}

/// The closed-form inverse kinematics of a platform with one active revolute
/// per leg (a Delta robot): `IK_BRANCH`, `inverse_kinematics` and
/// `inverse_kinematics_and_jacobian` on the given branches, with the typed
/// error when a forearm cannot reach.
fn revolute_functions(
    ik: &revolute_legs::RevoluteLegsIk,
    trig: super::Trig,
    constants: &super::constants::Constants,
) -> Result<Vec<Function>, NonFiniteConstant> {
    let (mut names, pose, _) = pose_inputs(Space::Spatial);
    let na = ik.angles.len();
    names.extend((1..=na).map(|k| format!("branch{k}")));
    let names = Names::of_inputs(&names, trig, constants);
    let signs = (0..na).map(|k| {
        let k = Literal::usize_unsuffixed(k);
        quote! { branch[#k].sign::<T>() }
    });
    let inputs = quote! { [#(#pose,)* #(#signs),*] };
    let checks = |margins: &[TokenStream]| -> Vec<TokenStream> {
        margins
            .iter()
            .enumerate()
            .map(|(k, e)| {
                let k = Literal::usize_unsuffixed(k);
                quote! {
                    let margin = #e;
                    if !(margin >= T::ZERO) {
                        return Err(::mechgen_runtime::OutsideWorkspace { dyad: #k, margin });
                    }
                }
            })
            .collect()
    };
    let mut first = ik.margins.clone();
    first.extend(&ik.angles);
    let angles = emit(&ik.graph, &first, &names)?;
    let (m1, a1) = angles.outputs.split_at(na);
    let (st1, c1) = (&angles.statements, checks(m1));
    let mut both = first.clone();
    both.extend(ik.inverse_jacobian.iter().flatten());
    let body = emit(&ik.graph, &both, &names)?;
    let (m2, rest) = body.outputs.split_at(na);
    let (a2, rows) = rest.split_at(na);
    let rows = rows.chunks(6).map(|r| quote! { [#(#r),*] });
    let (st2, c2) = (&body.statements, checks(m2));
    let branches = ik.home_plus.iter().map(|&p| {
        if p {
            quote! { ::mechgen_runtime::Branch::Plus }
        } else {
            quote! { ::mechgen_runtime::Branch::Minus }
        }
    });
    let nal = Literal::usize_unsuffixed(na);
    let result = quote! { Result<[T; #nal], ::mechgen_runtime::OutsideWorkspace<T>> };
    Ok(vec![
        Function {
            name: "inverse_kinematics".into(),
            count: OpCount::of(&ik.graph, &first),
            plus: None,
            tokens: quote! {
                /// The branch of each leg's closed-form inverse kinematics that home
                /// is on (the sign of its square root: the elbow's side).
                pub const IK_BRANCH: [::mechgen_runtime::Branch; N_ACTIVE] = [#(#branches),*];
                /// The active angles from the platform pose, in closed form: per leg
                /// the rotation about its active axis that puts the elbow E at the
                /// forearm's length from the platform point P = p + R a (Paden–Kahan
                /// subproblem 3) on the given branch ([`IK_BRANCH`] for home's),
                /// within π of home. When a forearm cannot reach, the first such leg
                /// and the negative argument of its square root. The forward
                /// direction has no closed form here: [`solve_closure`] (Newton).
                #[inline]
                #[allow(clippy::neg_cmp_op_on_partial_ord)]
                pub fn inverse_kinematics<T: Real>(
                    pose: &::mechgen_runtime::Pose3<T>,
                    branch: &[::mechgen_runtime::Branch; N_ACTIVE],
                ) -> #result {
                    let q = #inputs;
                    #(#st1)*
                    #(#c1)*
                    Ok([#(#a1),*])
                }
            },
        },
        Function {
            name: "inverse_kinematics_and_jacobian".into(),
            count: OpCount::of(&ik.graph, &both),
            plus: None,
            tokens: quote! {
                /// The active angles and the inverse Jacobian from the platform pose:
                /// row i is [f_iᵀ, ((R a_i) × f_i)ᵀ] / (f_i · E_i') with f_i = P_i − E_i
                /// the forearm and E_i' = ω_i × (E_i − r_i) the elbow's velocity per
                /// unit angle, so that θ̇_a = J⁻¹ [v; ω]; the inverse of J̄ (eq. 8)
                /// with no elimination of J_cp.
                #[inline]
                #[allow(clippy::neg_cmp_op_on_partial_ord)]
                pub fn inverse_kinematics_and_jacobian<T: Real>(
                    pose: &::mechgen_runtime::Pose3<T>,
                    branch: &[::mechgen_runtime::Branch; N_ACTIVE],
                ) -> Result<([T; N_ACTIVE], Matrix<T, N_ACTIVE, TWIST>), ::mechgen_runtime::OutsideWorkspace<T>> {
                    let q = #inputs;
                    #(#st2)*
                    #(#c2)*
                    Ok(([#(#a2),*], [#(#rows),*]))
                }
            },
        },
    ])
}
