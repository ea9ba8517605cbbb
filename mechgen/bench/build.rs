//! Generates the synthetic growth families (src/families.rs) into OUT_DIR,
//! so that `bench-growth` can time their evaluation.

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
        let m = mechgen::frontend::parse_mechanism(&source, &text)
            .unwrap_or_else(|d| panic!("{name}: {d}"));
        let g = mechgen::generate(&m).unwrap_or_else(|e| panic!("{name}: {e}"));
        std::fs::write(out.join(format!("{name}.rs")), g.source).expect("write");
        writeln!(
            index,
            "include!(concat!(env!(\"OUT_DIR\"), \"/{name}.rs\"));"
        )
        .unwrap();
    }
    std::fs::write(out.join("growth.rs"), index).expect("write");
}
