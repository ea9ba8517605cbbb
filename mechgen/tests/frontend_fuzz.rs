//! A seeded fuzz test of the front end, without external crates: the project's
//! mechanism files (and the error corpus) mutated in many ways, plus random
//! text. `parse_mechanism` must never panic, every error must come with at
//! least one diagnostic, and every diagnostic must point inside the input.
//!
//! `MECHGEN_FUZZ_SEED` and `MECHGEN_FUZZ_CASES` change the run.

use std::fs;
use std::panic;
use std::path::PathBuf;

use mechgen::parse_mechanism;
use mechgen::source_lines;

use mechgen_test_support::Rng;

const TOKENS: &[&str] = &[
    "[",
    "]",
    "{",
    "}",
    ":",
    ": ",
    "-",
    "- ",
    ",",
    "#",
    "'",
    "\"",
    "|",
    ">",
    "?",
    "&a ",
    "*a",
    "!!str ",
    "!t ",
    "---\n",
    "...\n",
    "%YAML 1.2\n",
    "{i}",
    "{j}",
    "(",
    ")",
    "^",
    "*",
    "/",
    "1e999",
    "0/0",
    "1/0",
    "b[9]",
    "b[0]",
    "b[i]",
    "i",
    "pi",
    "deg(",
    "sqrt(-1)",
    "acos(2)",
    "atan2(1)",
    "\n",
    "  ",
    "\t",
    "true",
    "false",
    "yes",
    "null",
    "~",
    "revolute",
    "prismatic",
    "universal",
    "spherical",
    "include: chain1",
    "joint: theta1",
    "joint: u{i}",
    "rotate: { rpy: [0, 0, 1] }",
    "z_along: [0, 0, 0]",
    "translate: [1, 2, 3]",
    "runtime: true",
    "value:",
    "for: { i: 1..1000000 }",
    "for: { i: 6..1 }",
    "closures: []",
    "task: [z]",
    "end_effector: nowhere",
    "\u{feff}",
    "\u{0}",
    "\r",
    "\r\n",
    "é",
    "𝕏",
    "\u{2028}",
    "9999999999999999999999",
    "-.",
    ".e5",
    "1e",
    "--",
    "+-+-1",
];

const CHARS: &[char] = &[
    'a', 'b', 'x', 'z', 'i', '0', '1', '9', '.', '-', '+', '*', '/', '^', '(', ')', '[', ']', '{',
    '}', ':', ',', '#', '&', '!', '|', '>', '?', '%', '@', '`', '\'', '"', '\\', ' ', ' ', ' ',
    '\t', '\n', '\n', '\r', '\u{0}', '\u{7f}', 'é', '中', '🦀', '\u{feff}', '\u{85}',
];

fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.split('\n').map(str::to_string).collect();
    let n = 1 + rng.below(4);
    for _ in 0..n {
        let nl = lines.len().max(1);
        match rng.below(12) {
            0 => {
                if lines.len() > 1 {
                    let i = rng.below(lines.len());
                    lines.remove(i);
                }
            }
            1 => {
                let i = rng.below(nl).min(lines.len().saturating_sub(1));
                if let Some(l) = lines.get(i).cloned() {
                    lines.insert(i, l);
                }
            }
            2 => {
                if lines.len() > 1 {
                    let (a, b) = (rng.below(lines.len()), rng.below(lines.len()));
                    lines.swap(a, b);
                }
            }
            3 => {
                // replace one character
                let i = rng.below(nl).min(lines.len().saturating_sub(1));
                if let Some(l) = lines.get_mut(i) {
                    let mut cs: Vec<char> = l.chars().collect();
                    if !cs.is_empty() {
                        let k = rng.below(cs.len());
                        cs[k] = *rng.pick(CHARS);
                        *l = cs.into_iter().collect();
                    }
                }
            }
            4 => {
                // insert random characters
                let i = rng.below(nl).min(lines.len().saturating_sub(1));
                if let Some(l) = lines.get_mut(i) {
                    let mut cs: Vec<char> = l.chars().collect();
                    let at = rng.below(cs.len() + 1);
                    for _ in 0..1 + rng.below(6) {
                        cs.insert(at, *rng.pick(CHARS));
                    }
                    *l = cs.into_iter().collect();
                }
            }
            5 => {
                // change the indentation
                let i = rng.below(nl).min(lines.len().saturating_sub(1));
                if let Some(l) = lines.get_mut(i) {
                    if rng.below(2) == 0 {
                        let pad = if rng.below(4) == 0 { "\t" } else { " " };
                        *l = format!("{}{l}", pad.repeat(1 + rng.below(5)));
                    } else {
                        *l = l.trim_start().to_string();
                    }
                }
            }
            6 => {
                // truncate
                let joined = lines.join("\n");
                let cs: Vec<char> = joined.chars().collect();
                let at = rng.below(cs.len() + 1);
                let t: String = cs[..at].iter().collect();
                lines = t.split('\n').map(str::to_string).collect();
            }
            7 | 8 => {
                // a random token somewhere
                let i = rng.below(nl).min(lines.len().saturating_sub(1));
                let tok = *rng.pick(TOKENS);
                if let Some(l) = lines.get_mut(i) {
                    let mut cs: Vec<char> = l.chars().collect();
                    let at = rng.below(cs.len() + 1);
                    for (k, c) in tok.chars().enumerate() {
                        cs.insert(at + k, c);
                    }
                    *l = cs.into_iter().collect();
                }
            }
            9 => {
                // replace a value with a token
                let i = rng.below(nl).min(lines.len().saturating_sub(1));
                let tok = *rng.pick(TOKENS);
                if let Some(l) = lines.get_mut(i) {
                    if let Some(p) = l.find(": ") {
                        *l = format!("{}{tok}", &l[..p + 2]);
                    }
                }
            }
            10 => {
                // deep nesting, in YAML or in an expression
                let depth = 1 + rng.below(400);
                let i = rng.below(nl).min(lines.len().saturating_sub(1));
                let deep = match rng.below(4) {
                    0 => format!("x: {}{}", "[".repeat(depth), "]".repeat(depth)),
                    1 => format!("x: {}1{}", "{a: ".repeat(depth), "}".repeat(depth)),
                    2 => format!("  l9: \"{}1{}\"", "(".repeat(depth), ")".repeat(depth)),
                    _ => format!("  l9: {}1", "-".repeat(depth)),
                };
                lines.insert(i, deep);
            }
            _ => {
                // duplicate a block of lines
                if !lines.is_empty() {
                    let a = rng.below(lines.len());
                    let b = (a + 1 + rng.below(6)).min(lines.len());
                    let block: Vec<String> = lines[a..b].to_vec();
                    let at = rng.below(lines.len() + 1);
                    for (k, l) in block.into_iter().enumerate() {
                        lines.insert(at + k, l);
                    }
                }
            }
        }
    }
    lines.join("\n")
}

fn random_text(rng: &mut Rng) -> String {
    let len = rng.below(300);
    let mut s = String::new();
    for _ in 0..len {
        if rng.below(5) == 0 {
            let t: &str = rng.pick::<&str>(TOKENS);
            s.push_str(t);
        } else {
            s.push(*rng.pick(CHARS));
        }
    }
    s
}

fn seeds() -> Vec<String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for dir in [
        mechgen_test_support::mechanisms_dir(),
        root.join("tests/errors"),
    ] {
        let Ok(rd) = fs::read_dir(&dir) else { continue };
        let mut paths: Vec<PathBuf> = rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
            .collect();
        paths.sort();
        for p in paths {
            if let Ok(t) = fs::read_to_string(&p) {
                out.push(t);
            }
        }
    }
    out
}

/// Runs the front end on one input; `Err` describes what went wrong.
fn check_one(text: &str) -> Result<bool, String> {
    let result = panic::catch_unwind(|| {
        let r = parse_mechanism("fuzz.yaml", text);
        let rendered = r.as_ref().err().map(ToString::to_string);
        (r, rendered)
    });
    let (r, rendered) = match result {
        Ok(v) => v,
        Err(_) => return Err("the front end panicked".to_string()),
    };
    let d = match r {
        Ok(m) => return check_back_end(&m).map(|()| false),
        Err(d) => d,
    };
    if d.items.is_empty() {
        return Err("an error without any diagnostic".to_string());
    }
    let lines = source_lines(text);
    for item in &d.items {
        let s = item.span;
        if s.line < 1 || s.col < 1 || s.len < 1 {
            return Err(format!("span {s:?} is not 1-based: {}", item.message));
        }
        if s.line > lines.len() + 1 {
            return Err(format!(
                "line {} past the end ({} lines): {}",
                s.line,
                lines.len(),
                item.message
            ));
        }
        if let Some(l) = lines.get(s.line - 1) {
            let n = l.chars().count();
            if s.col > n + 1 {
                return Err(format!(
                    "column {} past the end of line {} ({n} characters): {}",
                    s.col, s.line, item.message
                ));
            }
        }
        if item.file != "fuzz.yaml" || item.message.is_empty() {
            return Err(format!("bad diagnostic {item:?}"));
        }
    }
    let rendered = rendered.unwrap_or_default();
    if !rendered.contains("fuzz.yaml:") {
        return Err("rendering lost the location".to_string());
    }
    Ok(true)
}

/// How many accepted inputs go on through analysis and code generation (they
/// cost far more than a rejection; the first ones are enough to find panics).
const BACK_END_BUDGET: usize = 150;

static BACK_END_RUNS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// A file the front end accepts must not make `check` or `generate` panic.
fn check_back_end(m: &mechgen::model::Mechanism) -> Result<(), String> {
    use std::sync::atomic::Ordering;
    if BACK_END_RUNS.fetch_add(1, Ordering::Relaxed) >= BACK_END_BUDGET {
        return Ok(());
    }
    panic::catch_unwind(panic::AssertUnwindSafe(|| {
        let _ = mechgen::prepare(m);
        let _ = mechgen::generate(m);
    }))
    .map_err(|_| "check or generate panicked on a file the front end accepted".to_string())
}

#[test]
fn the_front_end_never_panics_and_always_points_inside_the_input() {
    let seed: u64 = std::env::var("MECHGEN_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x6d65_6368_6765_6e31);
    let cases: usize = std::env::var("MECHGEN_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(8000);
    let seeds = seeds();
    assert!(seeds.len() >= 6, "the mechanism files were not found");
    let mut rng = Rng::new(seed);
    let mut failures: Vec<(String, String)> = Vec::new();
    let mut errors = 0usize;
    for case in 0..cases {
        let text = if case % 8 == 7 {
            random_text(&mut rng)
        } else {
            let base = rng.pick(&seeds).clone();
            mutate(&mut rng, &base)
        };
        match check_one(&text) {
            Ok(rejected) => errors += usize::from(rejected),
            Err(why) => {
                failures.push((why, text));
                if failures.len() >= 5 {
                    break;
                }
            }
        }
    }
    if !failures.is_empty() {
        let mut msg = format!("{} failing inputs (seed {seed}):\n", failures.len());
        for (why, text) in &failures {
            msg.push_str(&format!(
                "\n--- {why}; input ({} chars):\n{text:?}\n",
                text.len()
            ));
        }
        panic!("{msg}");
    }
    let accepted = BACK_END_RUNS.load(std::sync::atomic::Ordering::Relaxed);
    assert!(
        accepted >= 20,
        "only {accepted} accepted inputs reached the back end"
    );
    // the mutations must mostly break the files, or the test tests little
    assert!(
        errors * 2 > cases,
        "only {errors} of {cases} inputs were rejected"
    );
}

#[test]
fn edge_inputs() {
    let big = "a: ".to_string() + &"x".repeat(100_000);
    let deep_map = "a:\n".to_string()
        + &(1..200)
            .map(|i| format!("{}b:\n", " ".repeat(i)))
            .collect::<String>();
    let many_chains = (0..2000)
        .map(|i| format!("  c{i}: [{{ include: c{} }}]\n", i + 1))
        .collect::<String>();
    let includes = format!(
        "format: 1\nname: x\nspace: planar\njoints:\n  q: {{ type: revolute, actuated: true }}\nchains:\n  c2000: [{{ joint: q }}]\n{many_chains}end_effector: c0\n"
    );
    let doubling = (0..40)
        .map(|i| format!("  d{}: [{{ include: d{i} }}, {{ include: d{i} }}]\n", i + 1))
        .collect::<String>();
    let doubling = format!(
        "format: 1\nname: x\nspace: planar\njoints:\n  q: {{ type: revolute, actuated: true }}\nchains:\n  d0: [{{ translate: [1, 0] }}]\n{doubling}  e: [{{ joint: q }}]\nend_effector: e\n"
    );
    let huge_repeat = "format: 1\nname: x\nspace: planar\nrepeat:\n  - for: { i: 1..100000000 }\n    joints:\n      q{i}: { type: revolute, actuated: true }\n    chains:\n      c{i}: [{ joint: q{i} }]\n";
    let blowup = (1..40)
        .map(|i| format!("  p{i}: p{} * p{} + 1\n", i - 1, i - 1))
        .collect::<String>();
    let blowup = format!(
        "format: 1\nname: x\nspace: planar\nparameters:\n  p0: {{ value: 1.0, runtime: true }}\n{blowup}joints:\n  q: {{ type: revolute, actuated: true }}\nchains:\n  c: [{{ translate: [p39, 0] }}, {{ joint: q }}]\n"
    );
    let long_sum = format!(
        "format: 1\nname: x\nspace: planar\nparameters:\n  a: {}1\njoints:\n  q: {{ type: revolute, actuated: true }}\nchains:\n  c: [{{ joint: q }}]\n",
        "1 + ".repeat(800)
    );
    for text in [
        blowup.as_str(),
        long_sum.as_str(),
        "",
        "\n",
        "\u{feff}",
        "---",
        "...",
        "[",
        "{",
        "- - - -",
        "a",
        ":",
        "? a\n: b",
        "format: 1\nname: x\nspace: planar\njoints: {}\nchains: {}\n",
        big.as_str(),
        deep_map.as_str(),
        includes.as_str(),
        doubling.as_str(),
        huge_repeat,
        "\r\r\r:\r",
        "a: \"\\u12\"",
        "a: |\n  text\n b",
    ] {
        if let Err(why) = check_one(text) {
            panic!("{why}; input: {:?}", &text[..text.len().min(200)]);
        }
    }
    let e = parse_mechanism("x.yaml", &blowup).unwrap_err().to_string();
    assert!(e.contains("grows past 2000 terms"), "{e}");
    let e = parse_mechanism("x.yaml", &long_sum)
        .unwrap_err()
        .to_string();
    assert!(e.contains("more than 256 operators"), "{e}");
    // a long include chain is fine (no recursion), the doubling one is capped
    assert!(
        parse_mechanism("x.yaml", &includes).is_ok(),
        "{}",
        parse_mechanism("x.yaml", &includes).unwrap_err()
    );
    let e = parse_mechanism("x.yaml", &doubling)
        .unwrap_err()
        .to_string();
    assert!(e.contains("more than 10000 elements"), "{e}");
}
