//! The documentation the binary points to: `mechgen format` and
//! `mechgen help format` print the summary and where the reference is, the
//! summary's example is a valid file, and `docs/eval-json.md` documents
//! every key `mechgen eval` prints, in the order it prints them.

use serde_json::Value;

mod common;
use common::{mechgen, root, table_keys};

#[test]
fn format_and_help_format_point_to_the_reference() {
    let (ok, text, _) = mechgen(&["format"]);
    assert!(ok);
    assert_eq!(text, mechgen_cli::cli::format_help::SUMMARY);
    for doc in ["docs/format.md", "docs/method.md", "docs/eval-json.md"] {
        assert!(text.contains(doc), "{doc}");
        assert!(root().join(doc).is_file(), "{doc} exists");
    }
    assert!(text.lines().count() <= 45, "one screen");
    let (ok, help, _) = mechgen(&["help", "format"]);
    assert!(ok);
    assert!(help.contains(text.lines().next().unwrap()));
    assert!(help.contains("docs/format.md"));
}

#[test]
fn the_summary_example_is_a_valid_file() {
    let example: String = mechgen_cli::cli::format_help::SUMMARY
        .lines()
        .skip_while(|l| !l.starts_with("  format: 1"))
        .take_while(|l| !l.is_empty())
        .map(|l| format!("{}\n", &l[2..]))
        .collect();
    assert!(example.starts_with("format: 1 "), "{example}");
    let m = mechgen::parse_mechanism("summary", &example).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!((m.name.as_str(), m.joints.len()), ("two_link", 2));
}

/// The keys of the table of `docs/eval-json.md` (first column), in order.
fn documented_keys() -> Vec<String> {
    table_keys(&std::fs::read_to_string(root().join("docs/eval-json.md")).unwrap())
}

/// The keys of the outermost object of a JSON text, in the printed order
/// (serde_json's map sorts them).
fn printed_keys(json: &str) -> Vec<String> {
    let (mut depth, mut in_string, mut escaped) = (0usize, false, false);
    let (mut current, mut last_string, mut keys) = (String::new(), None, Vec::new());
    for c in json.chars() {
        if in_string {
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => {
                    in_string = false;
                    last_string = Some(std::mem::take(&mut current));
                    continue;
                }
                _ => {}
            }
            current.push(c);
            continue;
        }
        match c {
            '"' => in_string = true,
            '{' | '[' => depth += 1,
            '}' | ']' => depth -= 1,
            ':' if depth == 1 => keys.extend(last_string.take()),
            _ => {}
        }
        if !c.is_whitespace() && c != '"' && c != ':' {
            last_string = None;
        }
    }
    keys
}

#[test]
fn eval_json_documents_every_key_in_order() {
    let documented = documented_keys();
    assert!(documented.len() >= 15, "{documented:?}");
    let (ok, solved, _) = mechgen(&["eval", "mechanisms/four_bar.yaml", "--set", "theta1=1.2"]);
    assert!(ok);
    let (ok, failed, _) = mechgen(&["eval", "mechanisms/four_bar.yaml", "--set", "theta1=0"]);
    assert!(!ok, "theta1 = 0 cannot be assembled");
    // with a coupled joint: the `coupled` key, theta2 = -theta1 + 3.1
    let (ok, geared, err) = mechgen(&[
        "eval",
        "mechanisms/geared_five_bar.yaml",
        "--set",
        "theta1=1.8",
    ]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&geared).unwrap();
    assert!((v["coupled"]["theta2"].as_f64().unwrap() - 1.3).abs() < 1e-15);
    for out in [solved, failed, geared] {
        let v: Value = serde_json::from_str(&out).unwrap();
        let printed = printed_keys(&out);
        assert_eq!(printed.len(), v.as_object().unwrap().len(), "{printed:?}");
        let positions: Vec<usize> = printed
            .iter()
            .map(|k| {
                documented
                    .iter()
                    .position(|d| d == k)
                    .unwrap_or_else(|| panic!("`{k}` is printed but not documented"))
            })
            .collect();
        assert!(
            positions.windows(2).all(|w| w[0] < w[1]),
            "order: {printed:?}"
        );
        let doc = std::fs::read_to_string(root().join("docs/eval-json.md")).unwrap();
        for k in v["singularity"].as_object().unwrap().keys() {
            assert!(doc.contains(&format!("`{k}`")), "singularity.{k}");
        }
    }
}
