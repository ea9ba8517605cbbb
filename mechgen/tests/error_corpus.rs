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

use mechgen::analysis;
use mechgen::mobile::parse_file;
use mechgen::parse_mechanism;
use mechgen::Diagnostics;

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

    compare_with_stderr(path, &diags.to_string(), &mut problems);
    Outcome { name, problems }
}

/// The rendered output against the file's `.stderr` (written to `.stderr.new`
/// for review when it differs or is missing).
fn compare_with_stderr(path: &Path, rendered: &str, problems: &mut Vec<String>) {
    let stderr = path.with_extension("stderr");
    let new = path.with_extension("stderr.new");
    match fs::read_to_string(&stderr) {
        Ok(expected) if expected == rendered => {
            let _ = fs::remove_file(&new);
        }
        Ok(expected) => {
            fs::write(&new, rendered).unwrap();
            problems.push(format!(
                "output differs from {}; the actual output is in {}\n--- expected\n{expected}--- actual\n{rendered}",
                stderr.display(),
                new.display()
            ));
        }
        Err(_) => {
            fs::write(&new, rendered).unwrap();
            problems.push(format!(
                "no {}; review {} and rename it\n{rendered}",
                stderr.display(),
                new.display()
            ));
        }
    }
}

/// Files of the corpus: the broken ones, or the `lint_*` ones (valid files
/// that `check` warns about, and their `_clean` twins that it does not).
fn corpus_files(lints: bool) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = fs::read_dir(corpus_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("lint_")
                == lints
        })
        .collect();
    files.sort();
    files
}

#[test]
fn every_broken_file_gives_its_expected_diagnostics() {
    let files = corpus_files(false);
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
    let d = mechgen::load_mechanism(Path::new("tests/errors/does-not-exist.yaml")).unwrap_err();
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

/// The warnings of one `lint_*` file: where `# expect:` says, as its
/// `.stderr` shows them; none at all for a `_clean` file.
fn check_lints(path: &Path) -> Vec<String> {
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    let text = fs::read_to_string(path).unwrap();
    let source = format!("tests/errors/{name}");
    let m = match parse_mechanism(&source, &text) {
        Ok(m) => m,
        Err(d) => return vec![format!("refused, but it should be valid:\n{d}")],
    };
    let warnings = analysis::warnings(&source, &text, &m);
    let clean = name.ends_with("_clean.yaml");
    let mut problems = Vec::new();
    if clean {
        let d = Diagnostics::from_items(&source, &text, warnings);
        if !d.is_empty() {
            problems.push(format!("a clean file has warnings:\n{}", d.as_warnings()));
        }
        return problems;
    }
    let want = expected_positions(&text);
    let mut got: Vec<(usize, usize)> = warnings.iter().map(|d| (d.span.line, d.span.col)).collect();
    got.sort_unstable();
    if want.is_empty() || got != want {
        problems.push(format!("positions: expected {want:?}, got {got:?}"));
    }
    if warnings
        .iter()
        .any(|d| d.hint.as_deref().is_none_or(str::is_empty))
    {
        problems.push("a warning without a hint".to_string());
    }
    let d = Diagnostics::from_items(&source, &text, warnings);
    compare_with_stderr(path, &d.as_warnings().to_string(), &mut problems);
    problems
}

#[test]
fn every_lint_fires_on_its_file_and_not_on_its_clean_twin() {
    let files = corpus_files(true);
    let mut failures = Vec::new();
    let mut kinds = 0;
    for f in &files {
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        if !name.ends_with("_clean.yaml") {
            kinds += 1;
            let twin = f.with_file_name(name.replace(".yaml", "_clean.yaml"));
            assert!(twin.exists(), "{name} has no clean twin {}", twin.display());
        }
        let problems = check_lints(f);
        if !problems.is_empty() {
            failures.push(format!("{name}:\n  {}", problems.join("\n  ")));
        }
    }
    // degrees, lengths, shared joint, assembly mode
    assert!(kinds >= 4, "only {kinds} lint files");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_lints_are_quiet_on_the_project_mechanisms() {
    let dir = mechgen_test_support::mechanisms_dir();
    let mut files: Vec<PathBuf> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 6, "the mechanisms of mechanisms/");
    for f in files {
        let text = fs::read_to_string(&f).unwrap();
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        let m = parse_mechanism(&name, &text).unwrap_or_else(|d| panic!("{d}"));
        let w = Diagnostics::from_items(&name, &text, analysis::warnings(&name, &text, &m));
        assert!(w.is_empty(), "{}", w.as_warnings());
    }
}
