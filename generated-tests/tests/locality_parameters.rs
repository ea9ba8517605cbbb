//! A parameter change is a local diff: for every mechanism of
//! `mechanisms/` and every fixture of `generated-tests/fixtures/`, each
//! compile-time parameter (and each element of a list parameter) is changed
//! in the YAML text (×1.01, or +0.01 when it is 0: small enough that the
//! mechanism still assembles near its home), the module is generated
//! again and compared line by line with the original. Every changed line must
//! be
//! - a constant of `pub mod consts` that depends on that parameter: its doc
//!   line names parameters (`l3 + l4`, `from rb, b[1], h`), and the front end's
//!   dependencies of the parameters (`Parameter::depends_on`, transitively)
//!   say whether one of them depends on the changed one;
//! - a line of the polished `HOME`, which legitimately moves, or a constant
//!   derived from it (`HOME_DYAD1_X2`, the centres of the closed forms);
//!
//! and the parameter's own constant line must change. Parameters that the
//! module lists as folded to 0 or ±1 (they decide sparsity, so a change
//! across them changes the structure) are out of scope and skipped; the test
//! asserts that each mechanism with parameters has at least one in scope. A
//! changed file that no longer assembles at its home is reported and skipped.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use mechgen::model::Mechanism;

fn files() -> Vec<(String, PathBuf)> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for (dir, shown) in [
        (root.join("../mechanisms"), "mechanisms"),
        (root.join("fixtures"), "generated-tests/fixtures"),
    ] {
        let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
            .expect("folder")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        names.sort();
        for p in names {
            let file = p.file_name().unwrap().to_string_lossy().into_owned();
            out.push((format!("{shown}/{file}"), p));
        }
    }
    out
}

fn generate(source: &str, text: &str) -> (Mechanism, String) {
    let m = mechgen::parse_mechanism(source, text).unwrap_or_else(|d| panic!("{d}"));
    let code = mechgen::generate(&m)
        .unwrap_or_else(|e| panic!("{source}: {e:?}"))
        .source;
    (m, code)
}

/// The names of parameters in a doc line: `b[1]`, `l3`, `HOME_DYAD1_X2`, …
fn names_in(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        if chars[i].is_ascii_alphabetic() || chars[i] == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            // an index `[k]`
            if i < chars.len() && chars[i] == '[' {
                if let Some(close) = chars[i..].iter().position(|&c| c == ']') {
                    let inner: String = chars[i + 1..i + close].iter().collect();
                    if !inner.is_empty() && inner.chars().all(|c| c.is_ascii_digit()) {
                        i += close + 1;
                    }
                }
            }
            out.push(chars[start..i].iter().collect());
        } else {
            i += 1;
        }
    }
    out
}

/// `deps[i]`: the parameters parameter `i` depends on, itself included.
fn dependency_closure(m: &Mechanism) -> Vec<BTreeSet<usize>> {
    let mut deps: Vec<BTreeSet<usize>> = Vec::new();
    for (i, p) in m.parameters.iter().enumerate() {
        let mut set = BTreeSet::from([i]);
        for d in p.depends_on() {
            set.extend(deps[d].iter().copied());
        }
        deps.push(set);
    }
    deps
}

/// What a doc line depends on: parameters (transitively) and whether `HOME`.
fn doc_dependencies(m: &Mechanism, deps: &[BTreeSet<usize>], doc: &str) -> (BTreeSet<usize>, bool) {
    let mut set = BTreeSet::new();
    let mut home = false;
    for n in names_in(doc) {
        if n.starts_with("HOME") {
            home = true;
        } else if let Some(i) = m.parameters.iter().position(|p| p.name == n) {
            set.extend(deps[i].iter().copied());
        }
    }
    (set, home)
}

/// The lines of the module by role.
struct Layout {
    /// Line index of each constant of `pub mod consts`, with its doc line.
    consts: Vec<(usize, String)>,
    /// Lines of `pub const HOME`.
    home: BTreeSet<usize>,
    /// The folded `expr = v` entries of the `consts` doc.
    folded: Vec<String>,
}

fn layout(code: &str) -> Layout {
    let lines: Vec<&str> = code.lines().collect();
    let mut consts = Vec::new();
    let mut home = BTreeSet::new();
    let mut folded = Vec::new();
    let mut in_consts = false;
    let mut in_home = false;
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim();
        if t.starts_with("/// - `") {
            folded.push(t.to_string());
        }
        if t == "pub mod consts {" {
            in_consts = true;
        } else if in_consts && t == "}" {
            in_consts = false;
        } else if in_consts && t.starts_with("pub const ") {
            let doc = lines[i - 1].trim();
            assert!(doc.starts_with("///"), "constant without a doc line: {t}");
            consts.push((i, doc.to_string()));
        }
        if t.starts_with("pub const HOME:") {
            in_home = true;
        }
        if in_home {
            home.insert(i);
            if t.ends_with("];") {
                in_home = false;
            }
        }
    }
    Layout {
        consts,
        home,
        folded,
    }
}

/// The YAML text with the value of parameter `name` (`b[2]`: the second
/// element of `b`) changed by ×1.01, or +0.01 when it is 0.
fn changed_text(text: &str, m: &Mechanism, index: usize) -> String {
    let p = &m.parameters[index];
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let line = &lines[p.span.line - 1];
    let chars: Vec<char> = line.chars().collect();
    // where the value starts: after `key:` for a scalar, at the element's
    // span for a list element
    let start = if p.name.ends_with(']') {
        p.span.col - 1
    } else {
        let key_end = p.span.col - 1 + p.span.len;
        let colon = key_end
            + chars[key_end..]
                .iter()
                .position(|&c| c == ':')
                .expect("colon");
        let mut s = colon + 1;
        while chars[s] == ' ' {
            s += 1;
        }
        s
    };
    let (start, quoted) = if chars[start] == '"' || chars[start] == '\'' {
        (start + 1, Some(chars[start]))
    } else {
        (start, None)
    };
    let mut end = start;
    let mut depth = 0i32;
    while end < chars.len() {
        let c = chars[end];
        match quoted {
            Some(q) if c == q => break,
            Some(_) => {}
            None => {
                if c == '(' {
                    depth += 1;
                } else if c == ')' {
                    depth -= 1;
                } else if depth == 0 && (c == ',' || c == ']' || c == '#') {
                    break;
                }
            }
        }
        end += 1;
    }
    let value: String = chars[start..end]
        .iter()
        .collect::<String>()
        .trim_end()
        .to_string();
    let end = start + value.chars().count();
    let change = if p.value == 0.0 { "+ 0.01" } else { "* 1.01" };
    let new: String = chars[..start].iter().collect::<String>()
        + &format!("({value}) {change}")
        + &chars[end..].iter().collect::<String>();
    lines[p.span.line - 1] = new;
    lines.join("\n") + "\n"
}

/// `code` with the item `pub const HOME` joined onto one line.
fn home_on_one_line(code: &str) -> String {
    let mut out = String::new();
    let mut in_home = false;
    for l in code.lines() {
        let t = l.trim();
        if t.starts_with("pub const HOME:") {
            in_home = true;
        }
        if in_home {
            out.push_str(t);
            if t.ends_with("];") {
                in_home = false;
                out.push('\n');
            }
        } else {
            out.push_str(l);
            out.push('\n');
        }
    }
    out
}

/// The lines that differ (the modules must have as many lines: a value change
/// never adds or removes code).
fn changed_lines(a: &str, b: &str, what: &str) -> Vec<usize> {
    let (a, b): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    assert_eq!(
        a.len(),
        b.len(),
        "{what}: the module has another number of lines"
    );
    (0..a.len()).filter(|&i| a[i] != b[i]).collect()
}

/// Checks one parameter; `Err` when it is out of scope (folded as 0 or ±1,
/// or the changed file does not assemble).
fn check_parameter(
    source: &str,
    text: &str,
    m: &Mechanism,
    base: &str,
    index: usize,
) -> Result<(), &'static str> {
    let deps = dependency_closure(m);
    let lay = layout(base);
    let crossing = lay
        .folded
        .iter()
        .any(|f| doc_dependencies(m, &deps, f).0.contains(&index));
    if crossing {
        return Err("0 or ±1");
    }
    let what = format!("{source}: parameter `{}`", m.parameters[index].name);
    let new_text = changed_text(text, m, index);
    assert_ne!(new_text, text, "{what}: the YAML text did not change");
    let m2 = mechgen::parse_mechanism(source, &new_text).unwrap_or_else(|d| panic!("{d}"));
    let changed = match mechgen::generate(&m2) {
        Ok(g) => g.source,
        Err(mechgen::GenerateError::Prepare(_)) => return Err("does not assemble"),
        Err(e) => panic!("{what}: {e:?}"),
    };
    if let Err(e) = check_diff(m, index, base, &changed) {
        panic!("{what}: {e}");
    }
    Ok(())
}

/// Every changed line is HOME or a constant depending on parameter `index`
/// (or on HOME, when HOME changed), and the parameter's own line changed.
fn check_diff(m: &Mechanism, index: usize, base: &str, changed: &str) -> Result<(), String> {
    // HOME legitimately moves, and a longer value may wrap it onto more lines
    let (base, changed) = (&home_on_one_line(base), &home_on_one_line(changed));
    let deps = dependency_closure(m);
    let lay = layout(base);
    let name = &m.parameters[index].name;
    let diff = changed_lines(base, changed, name);
    let lines: Vec<&str> = base.lines().collect();
    let new_lines: Vec<&str> = changed.lines().collect();
    let home_changed = diff.iter().any(|i| lay.home.contains(i));
    let mut own_line_changed = false;
    for &i in &diff {
        if lay.home.contains(&i) {
            continue;
        }
        // the doc line of its own constant shows the edited definition
        let own_doc = format!("/// `{name}` of the file: ");
        if lines[i].trim().starts_with(&own_doc) && lay.consts.iter().any(|(l, _)| *l == i + 1) {
            continue;
        }
        let shown = format!("\n- {}\n+ {}", lines[i].trim(), new_lines[i].trim());
        let Some((_, doc)) = lay.consts.iter().find(|(l, _)| *l == i) else {
            return Err(format!(
                "line {} changed outside the constants and HOME:{shown}",
                i + 1
            ));
        };
        let (on, home) = doc_dependencies(m, &deps, doc);
        if !(on.contains(&index) || home && home_changed) {
            return Err(format!(
                "constant line {} changed but does not depend on it ({doc}):{shown}",
                i + 1
            ));
        }
        if doc.starts_with(&format!("/// `{name}` of the file")) {
            own_line_changed = true;
        }
    }
    if !own_line_changed {
        return Err("its own constant line did not change".into());
    }
    Ok(())
}

/// The files where no compile-time parameter can be changed within the scope
/// of the test: every length of the five-bar and `l0` of the calibrated
/// four-bar are 1 (folded: they decide sparsity). (The two cooperating arms,
/// n_p < r and n_p = 0, are tested: where their passive joints cannot close
/// the changed home, `prepare` mounts it with every joint free,
/// `mechgen/src/analysis/mounting.rs`, and only constants and home change.)
const NONE_IN_SCOPE: [&str; 2] = ["five_bar", "four_bar_calibrated"];

#[test]
fn a_parameter_change_changes_only_its_constants_and_home() {
    let mut report = Vec::new();
    let mut total = 0;
    for (source, path) in files() {
        let text = std::fs::read_to_string(&path).expect("readable");
        let (m, base) = generate(&source, &text);
        let mut tested = 0;
        let mut skipped = Vec::new();
        for (i, p) in m.parameters.iter().enumerate() {
            if p.runtime || p.definition.uses_runtime() {
                continue;
            }
            match check_parameter(&source, &text, &m, &base, i) {
                Ok(()) => tested += 1,
                Err(why) => skipped.push(format!("{} ({why})", p.name)),
            }
        }
        let compile_time = m.parameters.iter().filter(|p| !p.runtime).count();
        assert_eq!(
            compile_time > 0 && tested == 0,
            NONE_IN_SCOPE.iter().any(|n| source.ends_with(&format!("/{n}.yaml"))),
            "{source}: {tested} parameters tested (skipped {skipped:?}); NONE_IN_SCOPE lists the files with none"
        );
        total += tested;
        report.push(format!("{source}: {tested} tested, skipped {skipped:?}"));
    }
    println!("{}", report.join("\n"));
    assert!(
        total >= 70,
        "only {total} parameters tested (75 when written)"
    );
}

/// The check fails on a body line that moves with a parameter (as a folded
/// literal did before parameters were named), and on a constant line that
/// does not depend on it; the YAML rewriting changes the right text.
#[test]
fn the_check_catches_non_local_changes() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../mechanisms/four_bar.yaml");
    let text = std::fs::read_to_string(path).expect("readable");
    let (m, base) = generate("mechanisms/four_bar.yaml", &text);
    let l1 = m.parameters.iter().position(|p| p.name == "l1").unwrap();
    let changed_yaml = changed_text(&text, &m, l1);
    assert!(
        changed_yaml.contains("  l1: (1.2) * 1.01\n"),
        "{changed_yaml}"
    );
    let (_, good) = generate("mechanisms/four_bar.yaml", &changed_yaml);
    assert_eq!(check_diff(&m, l1, &base, &good), Ok(()));
    let edit = |code: &str, from: &str, to: &str, nth: usize| -> String {
        let mut seen = 0;
        code.lines()
            .map(|l| {
                if l.contains(from) {
                    seen += 1;
                    if seen == nth + 1 {
                        return l.replacen(from, to, 1);
                    }
                }
                l.to_string()
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    // a body literal that moved with l1
    let folded = edit(
        &good,
        "T::from_f64(consts::L1) * c_theta1",
        "T::from_f64(1.32) * c_theta1",
        0,
    );
    let e = check_diff(&m, l1, &base, &folded).unwrap_err();
    assert!(e.contains("outside the constants and HOME"), "{e}");
    // a constant of another parameter that moved
    let other = edit(
        &good,
        "pub const L2: f64 = 1.4;",
        "pub const L2: f64 = 1.5;",
        0,
    );
    let e = check_diff(&m, l1, &base, &other).unwrap_err();
    assert!(e.contains("does not depend on it"), "{e}");
    // the parameter's own line must move
    let l2 = m.parameters.iter().position(|p| p.name == "l2").unwrap();
    let e = check_diff(&m, l2, &base, &base).unwrap_err();
    assert!(e.contains("own constant line"), "{e}");

    let text_b = "format: 1\nname: t\nspace: planar\nparameters:\n  b: [0, \"deg(15)\", 2]  # c\njoints:\n  a: { type: revolute, actuated: true }\nchains:\n  c: [{ translate: [\"b[2]\", \"b[1]\"] }, { joint: a }]\n";
    let b = mechgen::parse_mechanism("x.yaml", text_b).unwrap_or_else(|d| panic!("{d}"));
    assert!(changed_text(text_b, &b, 0).contains("b: [(0) + 0.01, \"deg(15)\", 2]"));
    assert!(changed_text(text_b, &b, 1).contains("b: [0, \"(deg(15)) * 1.01\", 2]"));
    assert!(changed_text(text_b, &b, 2).contains("b: [0, \"deg(15)\", (2) * 1.01]  # c"));
}
