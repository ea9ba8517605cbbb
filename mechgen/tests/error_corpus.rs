//! The error corpus: `tests/errors/*.yaml`, one broken mechanism file per kind
//! of problem. Each file
//! - lists the positions it must be reported at, in comments
//!   `# expect: LINE:COL` (one per problem, written by hand);
//! - has its full expected message, as `mechgen` prints it, in a sibling
//!   `.stderr` file (reviewed by hand).
//!
//! A file without a `.stderr` fails the test. On a mismatch (or a missing
//! `.stderr`) the actual output is written to `NAME.stderr.new` for review;
//! nothing is ever accepted automatically.

use std::fs;
use std::path::{Path, PathBuf};

use mechgen::frontend::wheels::parse_file;

fn corpus_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/errors")
}

fn expected_positions(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("# expect: ") else {
            continue;
        };
        let (l, c) = rest
            .trim()
            .split_once(':')
            .unwrap_or_else(|| panic!("bad expectation line `{line}`"));
        out.push((
            l.parse().expect("line number"),
            c.parse().expect("column number"),
        ));
    }
    out.sort_unstable();
    out
}

struct Outcome {
    name: String,
    problems: Vec<String>,
}

fn check(path: &Path) -> Outcome {
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    let mut problems = Vec::new();
    let text = fs::read_to_string(path).unwrap();
    let source = format!("tests/errors/{name}");
    let diags = match parse_file(&source, &text) {
        Ok(_) => {
            return Outcome {
                name,
                problems: vec!["lowered without error".to_string()],
            }
        }
        Err(d) => d,
    };

    let want = expected_positions(&text);
    if want.is_empty() {
        problems.push("no `# expect: LINE:COL` comment".to_string());
    }
    let mut got: Vec<(usize, usize)> = diags
        .items
        .iter()
        .map(|d| (d.span.line, d.span.col))
        .collect();
    got.sort_unstable();
    if got != want {
        problems.push(format!("positions: expected {want:?}, got {got:?}"));
    }
    for d in &diags.items {
        if d.file != source {
            problems.push(format!("diagnostic names file `{}`", d.file));
        }
        if d.hint.as_deref().is_some_and(str::is_empty) || d.message.is_empty() {
            problems.push("empty message or hint".to_string());
        }
    }

    let rendered = diags.to_string();
    let stderr = path.with_extension("stderr");
    let new = path.with_extension("stderr.new");
    match fs::read_to_string(&stderr) {
        Ok(expected) if expected == rendered => {
            let _ = fs::remove_file(&new);
        }
        Ok(expected) => {
            fs::write(&new, &rendered).unwrap();
            problems.push(format!(
                "output differs from {}; the actual output is in {}\n--- expected\n{expected}--- actual\n{rendered}",
                stderr.display(),
                new.display()
            ));
        }
        Err(_) => {
            fs::write(&new, &rendered).unwrap();
            problems.push(format!(
                "no {}; review {} and rename it\n{rendered}",
                stderr.display(),
                new.display()
            ));
        }
    }
    Outcome { name, problems }
}

#[test]
fn every_broken_file_gives_its_expected_diagnostics() {
    let mut files: Vec<PathBuf> = fs::read_dir(corpus_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 25,
        "the corpus has only {} files",
        files.len()
    );

    let mut failures = Vec::new();
    let mut several = false;
    for f in &files {
        let o = check(f);
        let text = fs::read_to_string(f).unwrap();
        several |= expected_positions(&text).len() >= 3;
        if !o.problems.is_empty() {
            failures.push(format!("{}:\n  {}", o.name, o.problems.join("\n  ")));
        }
    }
    assert!(several, "no corpus file has several independent problems");
    assert!(
        failures.is_empty(),
        "{} of {} corpus files fail:\n\n{}",
        failures.len(),
        files.len(),
        failures.join("\n\n")
    );
}

#[test]
fn no_expectation_without_its_file() {
    for e in fs::read_dir(corpus_dir()).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "stderr") {
            assert!(
                p.with_extension("yaml").exists(),
                "{} has no .yaml",
                p.display()
            );
        }
    }
}

#[test]
fn an_unreadable_file_is_one_diagnostic_at_1_1() {
    let d = mechgen::frontend::load_mechanism(Path::new("tests/errors/does-not-exist.yaml"))
        .unwrap_err();
    assert_eq!(d.items.len(), 1);
    assert_eq!((d.items[0].span.line, d.items[0].span.col), (1, 1));
    let s = d.to_string();
    assert!(
        s.starts_with("error: cannot read `tests/errors/does-not-exist.yaml`"),
        "{s}"
    );
    assert!(
        s.ends_with("error: 1 problem in tests/errors/does-not-exist.yaml\n"),
        "{s}"
    );
}
