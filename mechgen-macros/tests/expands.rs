//! The macro expands a valid file into a module usable like the build.rs one.

mechgen_macros::mechanism!("../../mechanisms/four_bar.yaml");

#[test]
fn expands_to_the_four_bar_module() {
    let q = four_bar::home::<f64>();
    let jbar = four_bar::reduced_jacobian(&q).expect("regular at home");
    assert_eq!(four_bar::N, 4);
    assert!((jbar[2][0] + 0.6182723977810187).abs() < 1e-12);
}
