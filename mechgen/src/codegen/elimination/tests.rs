//! The elimination plan from structure alone, on small hand-checked
//! patterns (the emitted code is checked numerically by generated-tests).

use super::structure::{EliminationPlan, Pivot};
use crate::ir::{Graph, Id, NodeMatrix};

/// A matrix of joint variables (`Q(i)`: q_i, nonzero), constants and zeros.
enum E {
    Q(usize),
    C(f64),
}

fn matrix(g: &mut Graph, rows: &[&[E]]) -> NodeMatrix {
    rows.iter()
        .map(|r| {
            r.iter()
                .map(|e| match e {
                    E::Q(i) => g.joint(*i),
                    E::C(v) => g.constant(*v),
                })
                .collect::<Vec<Id>>()
        })
        .collect()
}

fn columns(plan: &EliminationPlan) -> Vec<usize> {
    plan.steps.iter().map(|s| s.column).collect()
}

#[test]
fn minimum_degree_order_fill_and_back_substitution() {
    use E::{C, Q};
    let mut g = Graph::new();
    // Two one-column blocks (rows 0 and 1) sharing column 2 with row 2.
    let jcp = matrix(
        &mut g,
        &[
            &[Q(0), C(0.0), Q(1)],
            &[C(0.0), Q(2), Q(3)],
            &[Q(4), Q(5), Q(6)],
        ],
    );
    let jca = matrix(&mut g, &[&[Q(7)], &[C(0.0)], &[C(0.0)]]);
    let jmp = matrix(&mut g, &[&[C(0.0), C(0.0), Q(8)]]);
    let plan = EliminationPlan::new(&g, &jcp, &jca, &jmp).expect("regular pattern");
    assert_eq!(columns(&plan), [0, 1, 2]);
    let s0 = &plan.steps[0];
    assert_eq!(s0.candidates, [0, 2]);
    assert!(matches!(s0.pivot, Pivot::Partial));
    // Row 0 may be swapped with row 2, so it holds column 1 too; row 2
    // holds the right-hand side of row 0.
    let fill: Vec<_> = s0
        .fill
        .iter()
        .map(|f| (f.row, f.jcp.clone(), f.jca.clone()))
        .collect();
    assert_eq!(fill, [(0, vec![1], vec![]), (2, vec![], vec![0])]);
    assert_eq!(s0.rest, [1, 2]);
    // Every row of X is reached from the one nonzero right-hand side.
    assert_eq!(plan.x, [[true], [true], [true]]);
    assert_eq!(
        plan.back.iter().map(|b| b.step).collect::<Vec<_>>(),
        [2, 1, 0]
    );
    assert_eq!(plan.jbar, [[vec![2]]]);
    assert!(plan.jbar_reads_x());
    // One division per step. J̄ needs X[2] only: the last step's right-hand
    // side times its reciprocal, then one product J_mp[0][2]·X[2][0].
    assert_eq!(plan.count.solve.div, 3);
    let (e, j) = (plan.count.elimination, plan.count.structured);
    assert_eq!((j.mul, j.add), (e.mul + 2, e.add + 1));
    assert!(plan.count.solve.mul > j.mul);
    assert!(plan.count.selects > 0);
}

#[test]
fn a_constant_row_pivots_without_a_test() {
    use E::{C, Q};
    let mut g = Graph::new();
    // The angular row of a planar loop: ±1.
    let jcp = matrix(&mut g, &[&[C(1.0), C(-1.0)], &[Q(0), Q(1)]]);
    let jca = matrix(&mut g, &[&[C(1.0)], &[Q(2)]]);
    let jmp = matrix(&mut g, &[&[C(0.0), C(0.0)]]);
    let plan = EliminationPlan::new(&g, &jcp, &jca, &jmp).expect("regular pattern");
    let s0 = &plan.steps[0];
    assert!(matches!(s0.pivot, Pivot::Constant(_)));
    assert_eq!((s0.column, s0.candidates.clone()), (0, vec![0, 1]));
    // The constant row loads its right-hand side only.
    assert!(s0.loads[0].jcp.is_empty() && s0.loads[0].jca == [0]);
    // ±1: no multiplication for the multiplier or the J_cp update, one for
    // the right-hand side; the second step's pivot is tested (one division).
    let e = plan.count.elimination;
    assert_eq!((e.mul, e.add, e.div), (1, 2, 1));
    assert_eq!(plan.count.selects, 0);
    assert!(!plan.jbar_reads_x());
}

#[test]
fn least_squares_rotates_and_singular_patterns_are_refused() {
    use E::{C, Q};
    let mut g = Graph::new();
    let tall = matrix(&mut g, &[&[Q(0), Q(1)], &[Q(2), C(0.0)], &[C(0.0), Q(3)]]);
    let jca = matrix(&mut g, &[&[Q(4)], &[Q(5)], &[Q(6)]]);
    let jmp = matrix(&mut g, &[&[Q(7), Q(8)]]);
    let plan = EliminationPlan::new(&g, &tall, &jca, &jmp).expect("full column rank");
    assert!(plan.steps.iter().all(|s| matches!(s.pivot, Pivot::Givens)));
    // One rotation per other candidate: row 1 in step 0, then the other
    // of rows 1 and 2 in step 1.
    assert_eq!(plan.count.solve.sqrt, 2);
    let empty_column = matrix(&mut g, &[&[Q(0), C(0.0)], &[Q(1), C(0.0)]]);
    let jca2 = matrix(&mut g, &[&[Q(4)], &[Q(5)]]);
    assert!(EliminationPlan::new(&g, &empty_column, &jca2, &jmp).is_none());
    let wide = matrix(&mut g, &[&[Q(0), Q(1)]]);
    assert!(EliminationPlan::new(&g, &wide, &jca2[..1].to_vec(), &jmp).is_none());
}
