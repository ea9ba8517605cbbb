//! Every ```rust and ```toml snippet of the README and of `docs/` is compiled
//! in CI: each is, line for line (indentation aside), part of a file of an
//! example crate that the workspace builds and tests, this one
//! (`mechanisms/getting-started`) or `mechanisms/firmware`.
//!
//! A snippet may hold several files, each after a header line naming it:
//! `// build.rs`, `// src/lib.rs`, `# Cargo.toml`, optionally with the crate
//! in parentheses (`// build.rs (mechanisms/firmware/build.rs)`). Without a
//! header, a Rust snippet may be in any `.rs` file of the example crates,
//! or in one of their doctests (a fenced block of `//!` or `///` comments
//! that rustdoc compiles: not `ignore` or `text`).

use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const EXAMPLE_CRATES: [&str; 2] = ["mechanisms/getting-started", "mechanisms/firmware"];

/// The files of the example crates: (path from the repository root, lines).
fn example_files() -> Vec<(String, Vec<String>)> {
    fn walk(dir: &Path, rel: &str, out: &mut Vec<(String, Vec<String>)>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().collect();
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            let name = e.file_name().to_string_lossy().into_owned();
            let path = format!("{rel}/{name}");
            if e.path().is_dir() {
                walk(&e.path(), &path, out);
            } else if name.ends_with(".rs") || name.ends_with(".toml") {
                let text = std::fs::read_to_string(e.path()).unwrap();
                for (i, doctest) in doctests(&text).into_iter().enumerate() {
                    out.push((format!("{path}#doctest{i}.rs"), doctest));
                }
                out.push((path, normalized(&text)));
            }
        }
    }
    let mut out = Vec::new();
    for c in EXAMPLE_CRATES {
        walk(&repo().join(c), c, &mut out);
    }
    out
}

/// Lines without indentation and trailing space, blank lines dropped.
fn normalized(text: &str) -> Vec<String> {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(str::to_string)
        .collect()
}

/// The doctests of a Rust file: its `//!` and `///` fenced blocks that
/// rustdoc compiles, normalized, hidden lines (`# `) included.
fn doctests(text: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    // Some(None): inside a block that rustdoc does not compile.
    let mut current: Option<Option<Vec<String>>> = None;
    for line in text.lines() {
        let t = line.trim_start();
        let Some(doc) = t.strip_prefix("//!").or_else(|| t.strip_prefix("///")) else {
            continue;
        };
        let doc = doc.strip_prefix(' ').unwrap_or(doc);
        match (&mut current, doc.trim().strip_prefix("```")) {
            (None, Some(info)) => {
                let compiled = !info
                    .split(',')
                    .any(|w| matches!(w.trim(), "ignore" | "text"));
                current = Some(compiled.then(Vec::new));
            }
            (Some(_), Some("")) => out.extend(current.take().flatten()),
            (Some(Some(block)), _) => {
                let code = doc.strip_prefix("# ").unwrap_or(doc);
                block.extend(normalized(code));
            }
            (Some(None), _) | (None, None) => {}
        }
    }
    out
}

/// The fenced blocks of `lang` in a Markdown text: (line of the fence, body).
fn blocks(text: &str, lang: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut current: Option<(usize, String)> = None;
    for (i, line) in text.lines().enumerate() {
        let fence = line.trim_start();
        match &mut current {
            None if fence.strip_prefix("```") == Some(lang) => {
                current = Some((i + 1, String::new()))
            }
            Some(_) if fence == "```" => out.push(current.take().unwrap()),
            Some((_, body)) => {
                body.push_str(line);
                body.push('\n');
            }
            None => {}
        }
    }
    out
}

/// A header line: the file it names and, if given, its full path.
fn header(line: &str, comment: &str) -> Option<(String, Option<String>)> {
    let rest = line.trim().strip_prefix(comment)?.trim();
    let (file, full) = match rest.split_once(" (") {
        Some((f, p)) => (f, Some(p.strip_suffix(')')?.to_string())),
        None => (rest, None),
    };
    let looks_like_file = file == "Cargo.toml" || file == "build.rs" || file.starts_with("src/");
    looks_like_file.then(|| (file.to_string(), full))
}

/// A snippet split at its header lines: (file, full path, lines).
type Section = (Option<String>, Option<String>, Vec<String>);

fn sections(body: &str, comment: &str) -> Vec<Section> {
    let mut out: Vec<Section> = vec![(None, None, Vec::new())];
    for line in body.lines() {
        match header(line, comment) {
            Some((file, full)) => out.push((Some(file), full, Vec::new())),
            None => out.last_mut().unwrap().2.extend(normalized(line)),
        }
    }
    out.retain(|s| !s.2.is_empty());
    out
}

fn contains(haystack: &[String], needle: &[String]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

fn unmatched_snippets() -> (usize, Vec<String>) {
    let files = example_files();
    let mut docs = vec![repo().join("README.md")];
    let mut more: Vec<PathBuf> = std::fs::read_dir(repo().join("docs"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    more.sort();
    docs.extend(more);
    let (mut checked, mut missing) = (0, Vec::new());
    for doc in &docs {
        let text = std::fs::read_to_string(doc).unwrap();
        let shown = doc
            .strip_prefix(repo())
            .unwrap_or(doc)
            .display()
            .to_string();
        for (lang, comment, ext) in [("rust", "//", ".rs"), ("toml", "#", ".toml")] {
            for (line, body) in blocks(&text, lang) {
                for (file, full, lines) in sections(&body, comment) {
                    checked += 1;
                    let found = files.iter().any(|(path, text)| {
                        let file_ok = match (&full, &file) {
                            (Some(full), _) => path == full,
                            (None, Some(f)) => path.ends_with(&format!("/{f}")),
                            (None, None) => path.ends_with(ext),
                        };
                        file_ok && contains(text, &lines)
                    });
                    if !found {
                        missing.push(format!(
                            "{shown}:{line}: ```{lang} snippet ({}) is not in an example crate:\n{}",
                            file.as_deref().unwrap_or("no header"),
                            lines.join("\n")
                        ));
                    }
                }
            }
        }
    }
    (checked, missing)
}

#[test]
fn every_snippet_of_the_docs_is_in_an_example_crate() {
    let (checked, missing) = unmatched_snippets();
    assert!(missing.is_empty(), "{}", missing.join("\n\n"));
    // The README alone has the Cargo.toml, build.rs + lib.rs, proc-macro and
    // controller snippets.
    assert!(checked >= 5, "only {checked} snippets found");
}

#[test]
fn the_check_finds_a_snippet_that_is_not_in_a_crate() {
    let files = example_files();
    let build_rs = &files
        .iter()
        .find(|(p, _)| p == "mechanisms/getting-started/build.rs")
        .unwrap()
        .1;
    let snippet = "// build.rs\nfn main() {\n    let result = mechgen::Builder::new()\n        .mechanism(\"four_bar.yaml\")\n";
    let s = sections(snippet, "//");
    assert_eq!(s.len(), 1);
    assert_eq!(s[0].0.as_deref(), Some("build.rs"));
    assert!(
        !contains(build_rs, &s[0].2),
        "a changed path must not match"
    );
    let right = snippet.replace("\"four_bar.yaml\"", "\"../four_bar.yaml\"");
    assert!(contains(build_rs, &sections(&right, "//")[0].2));
    assert_eq!(
        blocks("x\n```rust\na\n```\n```toml\nb\n```\n", "rust"),
        vec![(2, "a\n".to_string())]
    );
    let doc = "//! ```ignore\n//! not_compiled();\n//! ```\n//! ```\n//! # hidden();\n//! shown();\n//! ```\n";
    assert_eq!(
        doctests(doc),
        vec![vec!["hidden();".to_string(), "shown();".to_string()]]
    );
}
