//! The generated modules as a reviewer sees them: an insta snapshot of every
//! mechanism's module (committed; CI runs with INSTA_UPDATE=no and fails on a
//! mismatch), and generation twice gives identical bytes.

use generated_tests::yaml_path;

const MECHANISMS: [&str; 10] = [
    "four_bar",
    "planar_gough_stewart",
    "coop_arms_rigid",
    "coop_arms_contacts",
    "stewart_gough_6ups",
    "panda",
    "five_bar",
    "slider_crank",
    "six_bar_watt",
    "delta",
];

/// Generate as `mechgen generate mechanisms/NAME.yaml` does, with the header
/// naming the file relative to the workspace.
fn generate(name: &str) -> String {
    let text = std::fs::read_to_string(yaml_path(name)).expect("readable");
    let source = format!("mechanisms/{name}.yaml");
    let m = mechgen::parse_mechanism(&source, &text).unwrap_or_else(|d| panic!("{d}"));
    mechgen::generate(&m).expect("generates").source
}

#[test]
fn every_generated_module_matches_its_snapshot() {
    for name in MECHANISMS {
        insta::assert_snapshot!(name, generate(name));
    }
}

#[test]
fn generation_is_deterministic() {
    for name in MECHANISMS {
        assert_eq!(generate(name), generate(name), "{name}");
    }
}

#[test]
fn the_list_covers_every_file_of_the_folder() {
    generated_tests::assert_covers_every_mechanism(&MECHANISMS, "MECHANISMS");
}
