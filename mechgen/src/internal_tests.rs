//! Tests of internals that the public API does not reach: the format
//! reference (`docs/format.md`) against the front end's own tables, and the
//! expression reader under random input.

use mechgen_test_support::Rng;

#[test]
fn the_reference_names_every_key_and_function() {
    let doc = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/format.md"),
    )
    .expect("docs/format.md exists");
    for key in crate::frontend::lower::TOP_FIELDS {
        assert!(
            doc.contains(&format!("| `{key}` |")),
            "top-level key `{key}` is not in the table"
        );
    }
    for f in crate::frontend::expr::FUNCTIONS {
        assert!(
            doc.contains(&format!("`{}(", f.name())),
            "function `{}` is not documented",
            f.name()
        );
    }
    for element in ["translate", "rotate", "origin", "joint", "include"] {
        assert!(
            doc.contains(&format!("| `{element}` |")),
            "element `{element}`"
        );
    }
    for field in ["type", "actuated", "axis", "limits", "home"] {
        assert!(
            doc.contains(&format!("| `{field}` |")),
            "joint field `{field}`"
        );
    }
}

#[test]
fn the_expression_reader_never_panics() {
    use crate::frontend::expr::{read, Env, ParamSlot, ParamValue};
    use crate::model::Expr;
    use std::panic;
    const PIECES: &[&str] = &[
        "1", "0", "2.5", ".5", "1e3", "1e-3", "1e", "9e999", "pi", "i", "k", "b", "b[", "]", "l",
        "(", ")", "+", "-", "*", "/", "^", ",", " ", "sqrt(", "sin(", "cos(", "tan(", "asin(",
        "acos(", "atan2(", "deg(", "foo(", "{i}", "=", "é", "**", "..",
    ];
    let params = vec![
        ParamSlot {
            name: "l".into(),
            value: Some(ParamValue::Scalar(Expr::Num(1.5))),
            line: 1,
        },
        ParamSlot {
            name: "b".into(),
            value: Some(ParamValue::List(vec![
                Expr::Named(1, 1.0),
                Expr::Named(2, 2.0),
                Expr::Named(3, 3.0),
            ])),
            line: 2,
        },
        ParamSlot {
            name: "k".into(),
            value: Some(ParamValue::Scalar(Expr::Param(0))),
            line: 3,
        },
    ];
    let deps = vec![Vec::new(); 3];
    let defaults = [0.5];
    let env = Env {
        params: &params,
        visible: 3,
        deps: &deps,
        var: Some(("i", 2.0)),
        defaults: &defaults,
    };
    let mut rng = Rng::new(0x0123_4567_89ab_cdef);
    let mut ok = 0;
    for _ in 0..20_000 {
        let n = 1 + rng.below(12);
        let text: String = (0..n).map(|_| *rng.pick(PIECES)).collect();
        let len = text.chars().count();
        let r = panic::catch_unwind(|| read(&text, &env));
        match r {
            Err(_) => panic!("the expression reader panicked on {text:?}"),
            Ok(Ok(e)) => {
                ok += 1;
                assert!(
                    e.eval(&defaults).is_finite(),
                    "{text:?} gave a non-finite value"
                );
            }
            Ok(Err(errs)) => {
                assert!(!errs.is_empty(), "{text:?}: an error without a message");
                for e in errs {
                    assert!(
                        e.offset <= len && e.len >= 1,
                        "{text:?}: error at {}+{} outside the text",
                        e.offset,
                        e.len
                    );
                }
            }
        }
    }
    assert!(ok > 100, "only {ok} random expressions were valid");
}
