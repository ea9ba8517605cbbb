//! The build.rs of the README's "Getting started": one mechanism file,
//! compiled into `OUT_DIR/four_bar.rs` (written only when it changed).

// build.rs
fn main() {
    let result = mechgen::Builder::new()
        .mechanism("../four_bar.yaml")
        .compile();
    if let Err(e) = result {
        eprintln!("{e}"); // every problem, as file:line:column
        std::process::exit(1);
    }
}
