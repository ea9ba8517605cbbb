//! Compiles every `*.yaml` file of this folder and of `mobile/` into a module (mechgen's
//! build.rs facade), and an index that includes them all.

fn main() {
    let dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let result = mechgen::Builder::new()
        .mechanisms_in(&dir)
        .and_then(|b| b.mechanisms_in(format!("{dir}/mobile")))
        .and_then(|b| b.index("mechanisms.rs").compile());
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
