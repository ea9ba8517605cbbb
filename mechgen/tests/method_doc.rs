//! `docs/method.md` explains every equation that the code, the generated
//! headers and the README cite: each number after `eq.` in those files is an
//! equation that method.md names.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The equation numbers cited after `eq.`/`Eq.` (`eq. 5–8`, `eq. (7)-(8)`,
/// `eq. 9, 26, 46`, `eq. 5/7`), ranges expanded.
fn cited(text: &str) -> BTreeSet<u32> {
    let mut out = BTreeSet::new();
    for (i, _) in text.match_indices("q. ") {
        if !matches!(text[..i].chars().last(), Some('e' | 'E')) {
            continue;
        }
        let rest = &text[i + 3..];
        // `eq. (61) (0: not used)`: a second parenthesis is not a citation
        let mut prev = ' ';
        let span: String = rest
            .chars()
            .take_while(|&c| {
                let ok =
                    (c.is_ascii_digit() || " ,()/–-".contains(c)) && !(c == '(' && prev == ')');
                if c != ' ' {
                    prev = c;
                }
                ok
            })
            .collect();
        let mut last: Option<u32> = None;
        let mut range = false;
        for token in span.split(|c: char| !c.is_ascii_digit() && c != '–' && c != '-') {
            for (k, part) in token.split(['–', '-']).enumerate() {
                if k > 0 {
                    range = true;
                }
                let Ok(n) = part.parse::<u32>() else { continue };
                match (range, last) {
                    (true, Some(a)) if a < n && n - a < 20 => out.extend(a..=n),
                    _ => {
                        out.insert(n);
                    }
                }
                range = false;
                last = Some(n);
            }
            if token.ends_with(['–', '-']) {
                range = true;
            }
        }
    }
    out
}

fn files(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, ext, out);
        } else if p.extension().is_some_and(|x| x == ext) {
            out.push(p);
        }
    }
}

#[test]
fn every_cited_equation_is_in_method_md() {
    let method = std::fs::read_to_string(root().join("docs/method.md")).unwrap();
    let mut explained = cited(&method);
    // `**Eq. (n)**` and `(n)` headings of method.md
    for (i, _) in method.match_indices("**Eq. (") {
        let n: String = method[i + 7..]
            .chars()
            .take_while(char::is_ascii_digit)
            .collect();
        explained.extend(n.parse::<u32>().ok());
    }
    let mut sources = Vec::new();
    for dir in [
        "mechgen/src",
        "mechgen/cli/src",
        "mechgen/runtime/src",
        "generated-tests/snapshots",
    ] {
        files(&root().join(dir), "rs", &mut sources);
    }
    sources.push(root().join("README.md"));
    let mut missing = Vec::new();
    for f in &sources {
        let text = std::fs::read_to_string(f).unwrap();
        for n in cited(&text) {
            if !explained.contains(&n) {
                missing.push(format!(
                    "eq. {n} ({})",
                    f.strip_prefix(root()).unwrap().display()
                ));
            }
        }
    }
    missing.sort();
    missing.dedup();
    assert!(
        missing.is_empty(),
        "cited but not in docs/method.md: {missing:?}"
    );
    for n in [1, 4, 5, 6, 7, 8, 22, 23, 24, 26, 42, 46, 52, 59, 60, 61, 62] {
        assert!(explained.contains(&n), "eq. {n}");
    }
    assert!(method.contains("Remark 2") && method.contains("n_p < r"));
}

#[test]
fn citations_are_read_with_their_ranges() {
    let c = cited("J̄ (eq. 5–8), the law (eq. (7)-(8)), eq. 9, 26, 46, 59–60, eq. 5/7. Eq. 62, eq. (61) (0: off)");
    let c = c
        .into_iter()
        .filter(|&n| n != 61)
        .collect::<BTreeSet<u32>>();
    let expected: BTreeSet<u32> = [5, 6, 7, 8, 9, 26, 46, 59, 60, 62].into_iter().collect();
    assert_eq!(c, expected);
}
