//! Generator settings: the runtime path, the module's visibility and the
//! selection of functions change the output as documented, and a bad value
//! is refused with a message that lists what would be valid.

use mechgen::Settings;

fn four_bar() -> mechgen::model::Mechanism {
    mechgen::load_mechanism(&mechgen_test_support::yaml_path("four_bar"))
        .unwrap_or_else(|d| panic!("{d}"))
}

/// The code lines (doc comments and the header are prose).
fn code(source: &str) -> String {
    source
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

fn source(settings: &Settings) -> String {
    mechgen::generate_with(&four_bar(), settings)
        .expect("generates")
        .source
}

#[test]
fn default_settings_are_what_generate_writes() {
    assert_eq!(
        source(&Settings::default()),
        mechgen::generate(&four_bar()).unwrap().source
    );
}

#[test]
fn runtime_path_rewrites_every_runtime_reference() {
    let default = code(&source(&Settings::default()));
    let moved = code(&source(&Settings::new().runtime_path("crate::rt")));
    let uses = default.matches("::mechgen_runtime::").count();
    assert!(uses > 10, "the four-bar uses the runtime ({uses} times)");
    assert_eq!(moved.matches("::mechgen_runtime").count(), 0, "{moved}");
    assert_eq!(moved.matches("crate::rt::").count(), uses);
    let err = mechgen::generate_with(&four_bar(), &Settings::new().runtime_path("not a path"))
        .err()
        .expect("refused");
    assert!(
        err.to_string().contains("runtime_path `not a path`"),
        "{err}"
    );
}

#[test]
fn visibility_applies_to_the_module() {
    assert!(source(&Settings::default()).contains("\npub mod four_bar {"));
    assert!(
        source(&Settings::new().visibility("pub(crate)")).contains("\npub(crate) mod four_bar {")
    );
    assert!(source(&Settings::new().visibility("")).contains("\nmod four_bar {"));
}

#[test]
fn functions_keep_what_they_call_and_drop_the_rest() {
    let all = source(&Settings::default());
    let some = source(&Settings::new().functions(["reduced_jacobian"]));
    assert!(all.contains("pub fn solve_closure<"));
    assert!(some.contains("pub fn reduced_jacobian<"));
    assert!(
        !some.contains("pub fn solve_closure<"),
        "not called by reduced_jacobian"
    );
    assert!(all.contains("::mechgen_runtime::Mechanism<"));
    assert!(
        !some.contains("::mechgen_runtime::Mechanism<"),
        "Model calls dropped functions"
    );
    assert!(!some.contains("pub struct Model"));
    // The constants and joint indices stay.
    assert!(some.contains("pub const HOME"));
    assert!(some.contains("pub mod joint"));
    assert!(some.len() < all.len());
    let err = mechgen::generate_with(&four_bar(), &Settings::new().functions(["jacobian"]))
        .err()
        .expect("refused");
    let text = err.to_string();
    assert!(text.contains("no generated function `jacobian`"), "{text}");
    assert!(
        text.contains("reduced_jacobian"),
        "lists the functions: {text}"
    );
}
