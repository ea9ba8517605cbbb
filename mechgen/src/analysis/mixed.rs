//! The closed form of part of a mechanism (paper Remark 2 where only some
//! loops have one): the dyads that the recogniser solves in sequence from the
//! active joints, and the loops and passive joints left to Newton.
//!
//! A dyad's loop has only the active joints and earlier dyads' joints besides
//! its own, so the rows of the closed-form loops do not depend on the joints
//! left to Newton: ordered [closed form; Newton], J_cp is block lower
//! triangular, det J_cp = det J_cp,cf · det J_cp,N, and the Newton block is
//! a square system of its own once the dyads' joints are substituted.

use super::assur::{ClosedForm, LoopMethod, Recognition};
use crate::model::Mechanism;

/// The partial closed form and what is left to Newton.
#[derive(Clone, Debug)]
pub struct Mixed {
    /// The dyads' closed form: `closed_form.passive[k]` is joint `solved[k]`.
    pub closed_form: ClosedForm,
    /// The passive joints the dyads give, in the order of [`Mechanism::passive`].
    pub solved: Vec<usize>,
    /// The passive joints left to Newton, in the same order.
    pub newton: Vec<usize>,
    /// The constraint rows of the loops left to Newton, ascending.
    pub rows: Vec<usize>,
}

/// The split, when some dyads have a closed form and the loops left to Newton
/// have as many rows as unknown joints (else the whole closure keeps Newton).
pub(super) fn split(
    m: &Mechanism,
    loops: &[LoopMethod],
    solved: Vec<usize>,
    closed_form: ClosedForm,
) -> Option<Mixed> {
    if closed_form.dyads.is_empty() {
        return None;
    }
    let newton: Vec<usize> = m
        .passive()
        .into_iter()
        .filter(|p| !solved.contains(p))
        .collect();
    let rows: Vec<usize> = super::closure_of_rows(m)
        .into_iter()
        .enumerate()
        .filter(|&(_, ci)| matches!(loops[ci], LoopMethod::Newton(_)))
        .map(|(row, _)| row)
        .collect();
    (!newton.is_empty() && rows.len() == newton.len()).then_some(Mixed {
        closed_form,
        solved,
        newton,
        rows,
    })
}

/// Why a mechanism with some closed-form loops keeps Newton for all of them,
/// or None when it does not (every loop in closed form, none, or [`split`]).
pub fn why_not(m: &Mechanism, r: &Recognition) -> Option<String> {
    let loops = &r.loops;
    let some = loops.iter().any(|l| matches!(l, LoopMethod::ClosedForm(_)));
    (some && r.closed_form.is_none() && r.mixed.is_none()).then(|| {
        let rows = super::closure_of_rows(m)
            .into_iter()
            .filter(|&ci| matches!(loops[ci], LoopMethod::Newton(_)))
            .count();
        format!("the loops left to Newton have {rows} rows, not one per joint left: the closed form is not split off")
    })
}

#[cfg(test)]
mod tests {
    use super::super::assur::recognise;
    use super::*;

    fn load(path: &std::path::Path) -> (Mechanism, Vec<f64>) {
        let m = crate::frontend::load_mechanism(path).unwrap_or_else(|d| panic!("{d}"));
        let ev = crate::analysis::Evaluator::new(&m).unwrap();
        let rows = crate::analysis::closure_of_rows(&m);
        let home = crate::analysis::assemble(&ev, &m.home(), &rows).unwrap().q;
        (m, home)
    }

    #[test]
    fn a_four_bar_driving_a_triad_splits_into_its_dyad_and_newton() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../generated-tests/fixtures/four_bar_triad.yaml");
        let (m, home) = load(&path);
        let r = recognise(&m, &home);
        assert!(r.closed_form.is_none());
        assert!(matches!(r.loops[0], LoopMethod::ClosedForm(0)));
        assert!(matches!(r.loops[1], LoopMethod::Newton(_)));
        assert!(matches!(r.loops[2], LoopMethod::Newton(_)));
        let mixed = r.mixed.clone().expect("split");
        let name = |js: &[usize]| -> Vec<String> {
            js.iter().map(|&j| m.joints[j].name.clone()).collect()
        };
        assert_eq!(name(&mixed.solved), ["tb", "t2"]);
        assert_eq!(name(&mixed.newton), ["te", "tg1", "jt", "tg2"]);
        assert_eq!(mixed.rows, [2, 3, 4, 5]);
        // The partial closed form gives home's tb, t2 on home's branch.
        let cf = &mixed.closed_form;
        let p = cf.eval(&[home[0]], &cf.home_branch()).expect("inside");
        for (k, &j) in mixed.solved.iter().enumerate() {
            assert!((p[k] - home[j]).abs() < 1e-12, "{} {}", p[k], home[j]);
        }
        assert_eq!(why_not(&m, &r), None);
    }

    #[test]
    fn whole_closed_forms_and_platforms_do_not_split() {
        for name in ["four_bar", "six_bar_watt", "planar_gough_stewart"] {
            let (m, home) = load(&mechgen_test_support::yaml_path(name));
            let r = recognise(&m, &home);
            assert!(r.mixed.is_none(), "{name}");
            assert_eq!(why_not(&m, &r), None, "{name}");
        }
    }

    /// A dyad driven by the triad (Newton first, then a loop that would be a
    /// dyad) keeps Newton, and the loops line says why; the split still holds.
    #[test]
    fn a_dyad_after_newton_is_named_and_keeps_newton() {
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated-tests/fixtures");
        let text = std::fs::read_to_string(dir.join("four_bar_triad.yaml")).unwrap();
        let text = text
            .replace(
                "chains:\n",
                "  tx: { type: revolute, home: 0.5 }\n  ty: { type: revolute, home: 2.0 }\nchains:\n",
            )
            .replace(
                "closures:\n",
                "  out1:\n    - translate: [g1x, g1y]\n    - joint: tg1\n    - translate: [l2, 0]\n    - joint: jt\n    - translate: [hx, hy]\n    - joint: tx\n    - translate: [1.0, 0]\n  out2:\n    - translate: [5.5, 3.0]\n    - joint: ty\n    - translate: [1.0, 0]\nclosures:\n  - chains: [out1, out2]\n    constrain: position\n",
            );
        let m = crate::frontend::parse_mechanism("triad_and_dyad.yaml", &text)
            .unwrap_or_else(|d| panic!("{d}"));
        let r = recognise(&m, &m.home());
        let after = "it would have 3 if the other loops left to Newton were solved first";
        match &r.loops[0] {
            LoopMethod::Newton(why) => assert!(why.contains(after), "{why}"),
            l => panic!("{l:?}"),
        }
        for l in &r.loops[2..] {
            assert!(
                matches!(l, LoopMethod::Newton(w) if !w.contains(after)),
                "{l:?}"
            );
        }
        assert!(matches!(r.loops[1], LoopMethod::ClosedForm(0)));
        assert_eq!(r.mixed.expect("split").newton.len(), 6);
    }
}
