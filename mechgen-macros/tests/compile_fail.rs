//! Front-end errors become compile errors that name the file, line and column.
//! The expected messages are pinned in `tests/compile_fail/*.stderr`.

#[test]
fn errors_are_compile_errors_with_positions() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/compile_fail/*.rs");
}
