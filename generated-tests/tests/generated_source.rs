//! The generated modules as a reviewer sees them: one committed `.rs` file
//! per module under `generated-tests/snapshots/` (`mechanisms/`, `fixtures/`,
//! `mobile/`), which this crate also compiles (`tests/snapshots_compile.rs`), so that
//! `cargo test` and `cargo clippy` build and lint exactly what is committed.
//! The test regenerates every module and fails on a difference, naming the
//! first differing line and the command that accepts the new output after
//! review: `MECHGEN_BLESS=1 cargo test -p generated-tests --test
//! generated_source` (refused when `CI` is set: CI never accepts a
//! snapshot). Generation twice gives identical bytes.

use mechanisms::{MECHANISMS, MOBILE_ROBOTS as ROBOTS};
use mechgen_test_support::{mechanisms_dir, yaml_path};
use std::path::{Path, PathBuf};

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Generate as `mechgen generate FILE` does, with the header naming the
/// file relative to the workspace.
fn generate_file(path: &Path, source: &str) -> String {
    let text = std::fs::read_to_string(path).expect("readable");
    let dir = path.parent().expect("a file in a folder");
    let m = mechgen::parse_mechanism_in(source, &text, dir).unwrap_or_else(|d| panic!("{d}"));
    mechgen::generate(&m).expect("generates").source
}

fn generate(name: &str) -> String {
    let path = yaml_path(name);
    let relative = path
        .strip_prefix(mechanisms_dir())
        .expect("in mechanisms/")
        .display()
        .to_string();
    generate_file(&path, &format!("mechanisms/{relative}"))
}

/// The YAML files of `fixtures/`, by stem, sorted.
fn fixtures() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(crate_dir().join("fixtures"))
        .expect("fixtures/")
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "yaml")
                .then(|| p.file_stem().map(|s| s.to_string_lossy().into_owned()))?
        })
        .collect();
    names.sort();
    names
}

fn generate_fixture(name: &str) -> String {
    generate_file(
        &crate_dir().join(format!("fixtures/{name}.yaml")),
        &format!("generated-tests/fixtures/{name}.yaml"),
    )
}

fn generate_mobile(name: &str) -> String {
    let source = format!("mechanisms/mobile/{name}.yaml");
    let text = std::fs::read_to_string(crate_dir().join("..").join(&source)).expect("readable");
    match mechgen::mobile::parse_file(&source, &text).unwrap_or_else(|d| panic!("{d}")) {
        mechgen::mobile::Parsed::Mobile(r) => {
            mechgen::mobile::generate_mobile(&r)
                .expect("generates")
                .source
        }
        mechgen::mobile::Parsed::Mechanism(_) => panic!("{name}: not mobile"),
    }
}

/// Every snapshot: its file and the module generated now.
fn every_module() -> Vec<(PathBuf, String)> {
    let dir = crate_dir().join("snapshots");
    let mut all = Vec::new();
    for &name in MECHANISMS {
        all.push((dir.join(format!("mechanisms/{name}.rs")), generate(name)));
    }
    for name in fixtures() {
        all.push((
            dir.join(format!("fixtures/{name}.rs")),
            generate_fixture(&name),
        ));
    }
    for &name in ROBOTS {
        all.push((dir.join(format!("mobile/{name}.rs")), generate_mobile(name)));
    }
    all
}

/// The first differing line of two texts, with a little context.
fn first_difference(old: &str, new: &str) -> String {
    let (a, b): (Vec<&str>, Vec<&str>) = (old.lines().collect(), new.lines().collect());
    let at = a
        .iter()
        .zip(&b)
        .position(|(x, y)| x != y)
        .unwrap_or(a.len().min(b.len()));
    let show = |lines: &[&str]| -> String {
        lines
            .iter()
            .skip(at)
            .take(3)
            .map(|l| format!("\n      {l}"))
            .collect()
    };
    format!(
        "line {}: committed ({} lines){}\n    generated ({} lines){}",
        at + 1,
        a.len(),
        show(&a),
        b.len(),
        show(&b)
    )
}

#[test]
fn every_generated_module_matches_its_snapshot() {
    let bless = std::env::var_os("MECHGEN_BLESS").is_some_and(|v| v == "1");
    assert!(
        !(bless && std::env::var_os("CI").is_some()),
        "MECHGEN_BLESS with CI set: CI never accepts a snapshot"
    );
    let mut failures = Vec::new();
    for (path, generated) in every_module() {
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed == generated {
            continue;
        }
        if bless {
            std::fs::create_dir_all(path.parent().expect("a folder")).expect("writable");
            std::fs::write(&path, &generated).expect("writable");
        } else {
            failures.push(format!(
                "{}: {}",
                path.display(),
                first_difference(&committed, &generated)
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} snapshot(s) differ from the generated code:\n{}\n\nRead the change \
         (MECHGEN_BLESS=1 writes the files; then `git diff generated-tests/snapshots`), \
         and accept it with\n    MECHGEN_BLESS=1 cargo test -p generated-tests --test generated_source",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn generation_is_deterministic() {
    for &name in MECHANISMS {
        assert_eq!(generate(name), generate(name), "{name}");
    }
    for &name in ROBOTS {
        assert_eq!(generate_mobile(name), generate_mobile(name), "{name}");
    }
}

/// Every file of `snapshots/` is regenerated by this test (and compiled by
/// `tests/snapshots_compile.rs`).
#[test]
fn every_snapshot_file_is_regenerated() {
    let listed = |dir: &str| -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(crate_dir().join("snapshots").join(dir))
            .expect("snapshots/")
            .filter_map(|e| {
                let p = e.ok()?.path();
                (p.extension()? == "rs")
                    .then(|| p.file_stem().map(|s| s.to_string_lossy().into_owned()))?
            })
            .collect();
        names.sort();
        names
    };
    let sorted = |v: &[&str]| {
        let mut v: Vec<String> = v.iter().map(|s| s.to_string()).collect();
        v.sort();
        v
    };
    assert_eq!(
        listed("mechanisms"),
        sorted(MECHANISMS),
        "snapshots/mechanisms"
    );
    assert_eq!(listed("fixtures"), fixtures(), "snapshots/fixtures");
    assert_eq!(listed("mobile"), sorted(ROBOTS), "snapshots/mobile");
}
