//! The trigonometry setting of the generator (`Trig`): batched code computes every
//! angle of a depth before one `T::sin_cos_batch` call and never calls the scalar
//! functions; the libm setting calls `sin_cos`/`sin`/`cos` per angle and no batch.
//! (That both compute the same numbers is checked by `mechgen-bench`'s agreement
//! test, which compiles the four-bar and the Panda both ways.)

use mechgen::{generate_with, Settings, Trig};

fn load(name: &str) -> mechgen::model::Mechanism {
    mechgen::load_mechanism(&mechgen_test_support::yaml_path(name))
        .unwrap_or_else(|d| panic!("{d}"))
}

/// Every mechanism of `mechanisms/`.
use mechanisms::MECHANISMS as ALL;

/// The bodies of the generated `pub fn`s, one string each.
fn functions(source: &str) -> Vec<String> {
    source
        .split("pub fn ")
        .skip(1)
        .map(|f| f.to_string())
        .collect()
}

#[test]
fn batched_code_has_one_batch_per_depth_and_no_scalar_trig() {
    for name in ALL {
        let source = generate_with(&load(name), &Settings::new().trig(Trig::Batched))
            .unwrap()
            .source;
        assert!(!source.contains(".sin_cos()"), "{name}");
        assert!(
            !source.contains(".sin()") && !source.contains(".cos()"),
            "{name}"
        );
        for f in functions(&source) {
            let Some(at) = f.find("T::sin_cos_batch") else {
                continue;
            };
            // Every angle is bound before the batch: no sine or cosine is used
            // before it (`s_`/`c_` names appear first in the batch's pattern).
            let before = &f[..at];
            let pattern_start = before.rfind("let (").expect("the batch's pattern");
            let head = &before[..pattern_start];
            assert!(
                !head.contains(" s_") && !head.contains(" c_") && !head.contains("(s1"),
                "{name}: a sine is used before the batch in\n{f}"
            );
        }
    }
}

#[test]
fn the_libm_setting_calls_the_scalar_functions() {
    for name in ALL {
        let batched = generate_with(&load(name), &Settings::new().trig(Trig::Batched))
            .unwrap()
            .source;
        let libm = generate_with(&load(name), &Settings::new().trig(Trig::Libm))
            .unwrap()
            .source;
        assert!(!libm.contains("sin_cos_batch"), "{name}");
        assert!(libm.contains(".sin_cos()"), "{name}");
        // The same functions; each per-chain function with as many angles
        // (composites may call those instead of fusing their bodies, since
        // fusing saves nothing without batches).
        let (fb, fl) = (functions(&batched), functions(&libm));
        assert_eq!(fb.len(), fl.len(), "{name}");
        let count = |s: &str| s.matches("q_").count();
        for (b, l) in fb.iter().zip(&fl) {
            if b.starts_with("pose_") || b.starts_with("jacobian_") {
                assert_eq!(
                    count(b),
                    count(l),
                    "{name}: {}",
                    &b[..b.find('<').unwrap_or(0)]
                );
            }
        }
    }
}

#[test]
fn the_default_is_batched() {
    let m = load("four_bar");
    assert_eq!(
        mechgen::generate(&m).unwrap().source,
        generate_with(&m, &Settings::new().trig(Trig::Batched))
            .unwrap()
            .source
    );
}
