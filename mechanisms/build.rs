//! Compiles every `*.yaml` file of this folder and of `mobile/`, `mjcf/`,
//! `gepetto/` and `onshape/` into a module (mechgen's
//! build.rs facade), and an index that includes them all.

fn main() {
    let dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let result = mechgen::Builder::new()
        .mechanisms_in(&dir)
        .and_then(|b| b.mechanisms_in(format!("{dir}/mobile")))
        // closed-loop robots as the field publishes them: MJCF
        // (MuJoCo Menagerie), Extended URDF (Gepetto), onshape-to-robot
        .and_then(|b| b.mechanisms_in(format!("{dir}/mjcf")))
        .and_then(|b| b.mechanisms_in(format!("{dir}/gepetto")))
        .and_then(|b| b.mechanisms_in(format!("{dir}/onshape")))
        .and_then(|b| b.index("mechanisms.rs").compile());
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
