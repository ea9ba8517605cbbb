//! The build.rs integration exactly as a user writes it: name the mechanism
//! files, and `mechgen::Builder` writes one module per file to `OUT_DIR`
//! (included with `mechgen_runtime::include_mechanism!`).

fn main() {
    let result = mechgen::Builder::new()
        .mechanism("../four_bar.yaml")
        .mechanism("../planar_gough_stewart.yaml")
        .mechanism("../stewart_gough_6ups.yaml")
        .mechanism("../panda.yaml")
        .mechanism("../mjcf/cassie_leg.yaml")
        .compile();
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
