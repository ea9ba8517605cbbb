//! The generated modules as a reviewer sees them: an insta snapshot of every
//! mechanism's module (committed; CI runs with INSTA_UPDATE=no and fails on a
//! mismatch), and generation twice gives identical bytes.

use mechanisms::MECHANISMS;

/// Generate as `mechgen generate mechanisms/NAME.yaml` does, with the header
/// naming the file relative to the workspace.
fn generate(name: &str) -> String {
    let text = mechgen_test_support::yaml_source(name);
    let source = format!("mechanisms/{name}.yaml");
    let m = mechgen::parse_mechanism(&source, &text).unwrap_or_else(|d| panic!("{d}"));
    mechgen::generate(&m).expect("generates").source
}

#[test]
fn every_generated_module_matches_its_snapshot() {
    for &name in MECHANISMS {
        insta::assert_snapshot!(name, generate(name));
    }
}

#[test]
fn generation_is_deterministic() {
    for &name in MECHANISMS {
        assert_eq!(generate(name), generate(name), "{name}");
    }
}
