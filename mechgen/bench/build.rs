//! Generates the synthetic growth families (src/families.rs) into OUT_DIR,
//! so that `bench-growth` can time their evaluation, and the four-bar and the
//! Panda with libm trigonometry (src/trig_paths.rs).

#[path = "src/families.rs"]
mod families;

use std::fmt::Write as _;

fn main() {
    println!("cargo:rerun-if-changed=src/families.rs");
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    let mut index = String::new();
    let all = families::SERIAL
        .iter()
        .map(|&n| (format!("serial_{n}"), families::serial_yaml(n)))
        .chain(
            families::PLATFORM
                .iter()
                .map(|&l| (format!("platform_{l}"), families::platform_yaml(l))),
        );
    for (name, text) in all {
        let source = format!("growth/{name}.yaml");
        let m = mechgen::parse_mechanism(&source, &text).unwrap_or_else(|d| panic!("{name}: {d}"));
        let g = mechgen::generate(&m).unwrap_or_else(|e| panic!("{name}: {e}"));
        std::fs::write(out.join(format!("{name}.rs")), g.source).expect("write");
        writeln!(
            index,
            "include!(concat!(env!(\"OUT_DIR\"), \"/{name}.rs\"));"
        )
        .unwrap();
    }
    std::fs::write(out.join("growth.rs"), index).expect("write");
    libm_trig(&out);
}

/// The four-bar and the Panda generated with `Trig::Libm` (one `sin_cos` per
/// angle), for src/trig_paths.rs: the batched and the libm trigonometry side by side.
fn libm_trig(out: &std::path::Path) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../mechanisms");
    let mut index = String::new();
    for name in ["four_bar", "panda"] {
        let path = dir.join(format!("{name}.yaml"));
        println!("cargo:rerun-if-changed={}", path.display());
        let m = mechgen::load_mechanism(&path).unwrap_or_else(|d| panic!("{d}"));
        let g = mechgen::generate_with(&m, &mechgen::Settings::new().trig(mechgen::Trig::Libm))
            .expect("generates");
        std::fs::write(out.join(format!("libm_trig_{name}.rs")), g.source).expect("write");
        writeln!(
            index,
            "include!(concat!(env!(\"OUT_DIR\"), \"/libm_trig_{name}.rs\"));"
        )
        .unwrap();
    }
    std::fs::write(out.join("libm_trig.rs"), index).expect("write");
}
