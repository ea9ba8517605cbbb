//! `mechgen_runtime::include_mechanism!` with a name that `mechgen::Builder`
//! did not write (the file name, a typo) is a compile error that lists the
//! modules it did write, not a missing file in `OUT_DIR`.
//!
//! The builder declares the modules with `cargo:` lines from build.rs (unit
//! test in `mechgen/src/codegen/declare.rs`; the accepting side is every crate
//! of the workspace that includes a module, e.g. `mechanisms/firmware`). Here
//! the test crate has no build script, so no module is declared and the list
//! comes from the environment, as cargo passes it after the build script.

#[test]
fn unknown_names_list_the_written_modules() {
    // SAFETY of the test: set before trybuild spawns cargo, in the only test
    // of this binary (no other thread reads the environment).
    std::env::set_var("MECHGEN_MODULES", "four_bar, stewart_gough_6ups");
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/include_mechanism/*.rs");
}
