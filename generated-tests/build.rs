//! Generates, for `generated_tests::platforms` (tests/platform_schur.rs and
//! the bench), the platforms whose J̄ the per-leg Schur complement computes
//! (the 3-RPR, the 6-UPS and the planar platform family of `bench-growth` at
//! L = 3, 4, 5, 8) twice: `per_leg` with the default settings and
//! `structured` with `Settings::per_leg_schur(false)` (the structured
//! elimination of J_cp).

#[path = "../mechgen/bench/src/families.rs"]
#[allow(dead_code)]
mod families;

use std::fmt::Write as _;

/// The family's sizes tested: the square case and three of n_p < r.
const LEGS: [usize; 4] = [3, 4, 5, 8];

fn main() {
    println!("cargo:rerun-if-changed=../mechgen/bench/src/families.rs");
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../mechanisms");
    let mut models = Vec::new();
    for name in ["planar_gough_stewart", "stewart_gough_6ups"] {
        let path = dir.join(format!("{name}.yaml"));
        println!("cargo:rerun-if-changed={}", path.display());
        let m = mechgen::load_mechanism(&path).unwrap_or_else(|d| panic!("{d}"));
        models.push((name.to_string(), m));
    }
    for l in LEGS {
        let name = format!("platform_{l}");
        let text = families::platform_yaml(l);
        let m = mechgen::parse_mechanism(&format!("growth/{name}.yaml"), &text)
            .unwrap_or_else(|d| panic!("{name}: {d}"));
        models.push((name, m));
    }
    let mut index = String::new();
    for (variant, on) in [("per_leg", true), ("structured", false)] {
        writeln!(index, "pub mod {variant} {{").unwrap();
        for (name, m) in &models {
            let settings = mechgen::Settings::new().per_leg_schur(on);
            let g = mechgen::generate_with(m, &settings).unwrap_or_else(|e| panic!("{name}: {e}"));
            let file = format!("{variant}_{name}.rs");
            std::fs::write(out.join(&file), g.source).expect("write");
            writeln!(index, "include!(concat!(env!(\"OUT_DIR\"), \"/{file}\"));").unwrap();
        }
        writeln!(index, "}}").unwrap();
    }
    std::fs::write(out.join("platforms.rs"), index).expect("write");
}
