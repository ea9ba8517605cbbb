//! `docs/format.md` is the user's reference of the format: every YAML block
//! in it is a complete mechanism file that the front end accepts, `check`
//! assembles (the prepare stage of `check`) and the generator compiles, its examples together use every
//! construct it documents (that it names every top-level key and function
//! is a unit test of the front end, `src/internal_tests.rs`).

use std::path::Path;

fn format_md() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/format.md");
    std::fs::read_to_string(path).expect("docs/format.md exists")
}

/// The ```yaml blocks: (line of the fence, text).
fn yaml_blocks(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut current: Option<(usize, String)> = None;
    for (i, line) in text.lines().enumerate() {
        match &mut current {
            None if line.trim() == "```yaml" => current = Some((i + 1, String::new())),
            Some(_) if line.trim() == "```" => out.extend(current.take()),
            Some((_, body)) => {
                body.push_str(line);
                body.push('\n');
            }
            None => {}
        }
    }
    out
}

#[test]
fn every_yaml_example_is_a_valid_mechanism() {
    let doc = format_md();
    let blocks = yaml_blocks(&doc);
    assert!(blocks.len() >= 7, "only {} examples", blocks.len());
    let mut names = Vec::new();
    for (line, text) in &blocks {
        let shown = format!("docs/format.md:{line}");
        let m = mechgen::parse_mechanism(&shown, text)
            .unwrap_or_else(|d| panic!("{shown}: the example is refused:\n{d}"));
        let prepared = mechgen::prepare(&m)
            .unwrap_or_else(|e| panic!("{shown}: check refuses the example: {e}"));
        assert!(
            prepared.assembly.residual_after < 1e-9,
            "{shown}: not assembled"
        );
        mechgen::generate(&m).unwrap_or_else(|e| panic!("{shown}: cannot generate: {e}"));
        names.push(m.name.clone());
    }
    let mut unique = names.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(
        unique.len(),
        names.len(),
        "two examples share a name: {names:?}"
    );
}

#[test]
fn the_examples_use_every_construct() {
    let doc = format_md();
    let all: String = yaml_blocks(&doc).into_iter().map(|(_, t)| t).collect();
    for construct in [
        "space: planar",
        "space: spatial",
        "- translate:",
        "- rotate: -pi",
        "rotate: { rpy:",
        "rotate: { axis:",
        "rotate: { z_along:",
        "- origin: { xyz:",
        "- include:",
        "repeat:",
        "for: { i: 1..3 }",
        "[i]",
        "type: universal",
        "type: spherical",
        "type: prismatic",
        "axis: [",
        "limits:",
        "constrain: position",
        "mimic: { joint:",
        "constrain: pose",
        "runtime: true",
        "end_effector:",
        "task:",
        "deg(",
        "atan2(",
        "sqrt(",
    ] {
        assert!(all.contains(construct), "no example uses `{construct}`");
    }
}

#[test]
fn the_first_example_is_the_four_bar_of_mechanisms() {
    let doc = format_md();
    let file = mechgen_test_support::yaml_source("four_bar");
    assert_eq!(
        yaml_blocks(&doc)[0].1,
        file,
        "docs/format.md quotes mechanisms/four_bar.yaml"
    );
}
