//! Adding one element to one chain changes only what involves that chain:
//! for every mechanism with two chains or more, of `mechanisms/`
//! and of `fixtures/`, and for each of its first and last chains, two
//! translations that cancel (`+0.1` then `−0.1` along x) go in right after
//! the chain's first joint, and in another run after its last joint, the module is generated again, and both outputs
//! are parsed and compared item by item:
//!
//! - every function that reads none of that chain's joints (`q_<joint>`) is
//!   token-identical (but the loop solvers built from every chain of the
//!   closure, [`LOOP_FUNCTIONS`]), and so is every other item (constants, structs, the
//!   `Model` impl) but `HOME`, whose passive values the assembly polishes
//!   again; in `mod consts`, a constant that changes or goes is used only by
//!   functions that read that chain's joints (or by loop solvers), but
//!   those derived from `HOME` (`HOME_…`), and new ones may appear (the new
//!   element's own values);
//! - in a function that does read them, every `let` that depends (through
//!   other lets) on none of that chain's joints is still there, unchanged.
//!
//! The header's op-count lines are comments and not compared.

use mechgen::model::{Element, Expr, Mechanism};
use mechgen_test_support::{mechanisms_dir, yaml_path};
use quote::ToTokens;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

/// Functions of θ_a (or of the platform pose) built from the geometry of
/// every chain of their closures: they involve every chain, without reading
/// its joints.
const LOOP_FUNCTIONS: [&str; 6] = [
    "solve_closure_closed_form",
    "solve_closure_mixed",
    "closed_form_pose_and_reduced_jacobian",
    "branch_indicators",
    "inverse_kinematics",
    "inverse_kinematics_and_jacobian",
];

fn load(path: &std::path::Path, source: &str) -> Mechanism {
    let text = std::fs::read_to_string(path).expect("readable");
    let dir = path.parent().expect("a file in a folder");
    mechgen::parse_mechanism_in(source, &text, dir).unwrap_or_else(|d| panic!("{d}"))
}

/// The mechanisms of `mechanisms/` and `fixtures/` with two chains or more.
fn cases() -> Vec<(String, Mechanism)> {
    let mut cases = Vec::new();
    // The files written for mechgen (the top folder): the imported robots of
    // mjcf/, gepetto/ and onshape/ are regenerated from their models, not
    // edited element by element, and generating them five times each would
    // double this test's time.
    let top = mechanisms_dir();
    for &name in mechanisms::MECHANISMS {
        if yaml_path(name).parent() != Some(top.as_path()) {
            continue;
        }
        let source = format!("mechanisms/{name}.yaml");
        cases.push((name.to_string(), yaml_path(name), source));
    }
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&fixtures)
        .expect("fixtures/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    for path in files {
        let name = path
            .file_stem()
            .expect("stem")
            .to_string_lossy()
            .into_owned();
        let source = format!("generated-tests/fixtures/{name}.yaml");
        cases.push((format!("fixtures/{name}"), path, source));
    }
    cases
        .into_iter()
        .map(|(name, path, source)| {
            let m = load(&path, &source);
            (name, m)
        })
        .filter(|(_, m)| m.chains.len() >= 2)
        .collect()
}

/// `m` with `+0.1` and `−0.1` along x after the first joint of chain `k`,
/// or after its last (where a platform's leg keeps its shape: joints
/// between fixed frames).
fn with_element(m: &Mechanism, k: usize, after_last: bool) -> Mechanism {
    let mut m = m.clone();
    let elements = &mut m.chains[k].elements;
    let is_joint = |e: &Element| matches!(e, Element::Joint(_));
    let at = if after_last {
        elements.iter().rposition(is_joint)
    } else {
        elements.iter().position(is_joint)
    }
    .map_or(0, |i| i + 1);
    let shift = |x: f64| Element::Translate([Expr::Num(x), Expr::Num(0.0), Expr::Num(0.0)]);
    elements.insert(at, shift(-0.1));
    elements.insert(at, shift(0.1));
    m
}

/// The items of the generated module by kind and name.
fn items(source: &str) -> BTreeMap<String, syn::Item> {
    let file: syn::File = syn::parse_str(source).expect("generated code parses");
    let module = file
        .items
        .into_iter()
        .find_map(|i| match i {
            syn::Item::Mod(m) => Some(m),
            _ => None,
        })
        .expect("one module");
    let (_, items) = module.content.expect("inline module");
    let mut by_key = BTreeMap::new();
    for (i, mut item) in items.into_iter().enumerate() {
        // `Model::inverse_jacobian` calls a loop solver (the platform's
        // inverse kinematics) and comes and goes with it, as does the
        // `INVERSE_JACOBIAN` flag that says it is there.
        if let syn::Item::Impl(im) = &mut item {
            im.items.retain(|m| match m {
                syn::ImplItem::Fn(f) => f.sig.ident != "inverse_jacobian",
                syn::ImplItem::Const(c) => c.ident != "INVERSE_JACOBIAN",
                _ => true,
            });
        }
        let key = match &item {
            syn::Item::Fn(f) => format!("fn {}", f.sig.ident),
            syn::Item::Const(c) => format!("const {}", c.ident),
            syn::Item::Struct(s) => format!("struct {}", s.ident),
            syn::Item::Mod(m) => format!("mod {}", m.ident),
            syn::Item::Impl(im) => format!("impl for {}", tokens(&im.self_ty)),
            other => format!("item {i}: {}", kind(other)),
        };
        by_key.insert(key, item);
    }
    by_key
}

fn kind(item: &syn::Item) -> &'static str {
    match item {
        syn::Item::Use(_) => "use",
        _ => "other",
    }
}

fn tokens(t: &impl ToTokens) -> String {
    t.to_token_stream().to_string()
}

/// The identifiers of a token string (words).
fn words(s: &str) -> impl Iterator<Item = &str> {
    s.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
}

/// The top-level `let` statements of a function: (names bound, text).
fn lets(f: &syn::ItemFn) -> Vec<(Vec<String>, String)> {
    f.block
        .stmts
        .iter()
        .filter_map(|s| match s {
            syn::Stmt::Local(l) => {
                let bound = tokens(&l.pat);
                Some((words(&bound).map(String::from).collect(), tokens(s)))
            }
            _ => None,
        })
        .collect()
}

/// The lets of `f` that depend, through earlier lets, on one of `joints`
/// (as `q_<joint>`).
fn dependent(f: &syn::ItemFn, joints: &BTreeSet<String>) -> BTreeSet<String> {
    let mut tainted: BTreeSet<String> = joints.iter().map(|j| format!("q_{j}")).collect();
    let mut out = BTreeSet::new();
    for (bound, text) in lets(f) {
        let init = text.split_once('=').map_or("", |(_, r)| r);
        if words(init).any(|w| tainted.contains(w)) {
            tainted.extend(bound);
            out.insert(text);
        }
    }
    out
}

/// What differs between `before` and `after` that should not, for an
/// element added to the chain with `joints`.
fn non_local_changes(before: &str, after: &str, joints: &BTreeSet<String>) -> Vec<String> {
    let (old, new) = (items(before), items(after));
    let reads = |f: &syn::ItemFn| {
        let body = tokens(&f.block);
        joints
            .iter()
            .any(|j| words(&body).any(|w| w == format!("q_{j}")))
    };
    let mut problems = Vec::new();
    for (key, item) in &old {
        // A loop solver may also stop applying (a leg no longer of the
        // platform's shape).
        if key == "const HOME" || LOOP_FUNCTIONS.iter().any(|f| *key == format!("fn {f}")) {
            continue;
        }
        let Some(other) = new.get(key) else {
            problems.push(format!("{key} is gone"));
            continue;
        };
        match (item, other) {
            (syn::Item::Mod(a), syn::Item::Mod(b)) if a.ident == "consts" => {
                let consts = |m: &syn::ItemMod| -> BTreeMap<String, String> {
                    let items = m.content.as_ref().map_or(&[][..], |(_, i)| &i[..]);
                    items
                        .iter()
                        .filter_map(|i| match i {
                            syn::Item::Const(c) => Some((c.ident.to_string(), tokens(c))),
                            _ => None,
                        })
                        .collect()
                };
                let after = consts(b);
                // a constant gone or changed is one of that chain's own: only
                // functions that read its joints (or loop solvers) use it
                let foreign_users = |name: &str| -> Vec<String> {
                    old.iter()
                        .filter_map(|(k, i)| match i {
                            syn::Item::Fn(f)
                                if !reads(f)
                                    && !LOOP_FUNCTIONS.iter().any(|l| *k == format!("fn {l}"))
                                    && words(&tokens(&f.block)).any(|w| w == name) =>
                            {
                                Some(k.clone())
                            }
                            _ => None,
                        })
                        .collect()
                };
                for (name, text) in consts(a) {
                    if name.starts_with("HOME_") || after.get(&name) == Some(&text) {
                        continue;
                    }
                    let users = foreign_users(&name);
                    if !users.is_empty() {
                        problems.push(format!(
                            "consts::{name} changed or is gone, and {} use it",
                            users.join(", ")
                        ));
                    }
                }
            }
            (syn::Item::Fn(f), syn::Item::Fn(g)) if reads(f) => {
                let kept: BTreeSet<String> = lets(g).into_iter().map(|(_, t)| t).collect();
                let independent = lets(f)
                    .into_iter()
                    .map(|(_, t)| t)
                    .filter(|t| !dependent(f, joints).contains(t));
                for t in independent {
                    if !kept.contains(&t) {
                        problems.push(format!("{key}: `{t}` changed"));
                    }
                }
            }
            _ => {
                if tokens(item) != tokens(other) {
                    problems.push(format!("{key} changed"));
                }
            }
        }
    }
    problems
}

#[test]
fn adding_an_element_to_one_chain_changes_only_what_involves_it() {
    let cases = cases();
    assert!(
        cases.len() >= 8,
        "{} mechanisms with 2+ chains",
        cases.len()
    );
    let (mut failures, mut changed, mut edits) = (Vec::new(), 0, 0);
    for (name, m) in &cases {
        let before = mechgen::generate(m).expect("generates").source;
        let last = m.chains.len() - 1;
        for (k, after_last) in [(0, false), (last, false), (0, true), (last, true)] {
            let after = mechgen::generate(&with_element(m, k, after_last))
                .unwrap_or_else(|e| panic!("{name} with the element in chain {k}: {e}"))
                .source;
            // The element is there (it folds away where the frame before it
            // is constant, e.g. on a slider's axis).
            edits += 1;
            changed += usize::from(before != after);
            // the chain's joints of θ, and its coupled joints with their
            // masters (a coupled joint's value is read from its master)
            let joints: BTreeSet<String> = m.chains[k]
                .elements
                .iter()
                .flat_map(|e| match e {
                    Element::Joint(j) => vec![m.joints[*j].name.clone()],
                    Element::Coupled(c) => {
                        let c = &m.coupled[*c];
                        vec![c.name.clone(), m.joints[c.master].name.clone()]
                    }
                    _ => Vec::new(),
                })
                .collect();
            for p in non_local_changes(&before, &after, &joints) {
                let place = if after_last { "last" } else { "first" };
                failures.push(format!(
                    "{name}, chain {} after its {place} joint: {p}",
                    m.chains[k].name
                ));
            }
        }
    }
    assert!(
        changed * 4 >= edits * 3,
        "{changed} of {edits} edits changed the module"
    );
    assert!(
        failures.is_empty(),
        "{} non-local changes:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The comparison itself can fail: temporaries renumbered through the
/// module (as `t1…tN` in emission order were) are reported in a function
/// that does not read the chain.
#[test]
fn a_renamed_temporary_elsewhere_is_reported() {
    let m = load(&yaml_path("four_bar"), "mechanisms/four_bar.yaml");
    let before = mechgen::generate(&m).expect("generates").source;
    let joints: BTreeSet<String> = ["theta1", "theta3"].map(String::from).into();
    let body = &before[before.find("fn pose_chain2").expect("pose_chain2")..];
    let temp = words(body)
        .find(|w| w.starts_with("t_"))
        .expect("a temporary in pose_chain2");
    let after = before.replace(temp, "t2");
    let problems = non_local_changes(&before, &after, &joints);
    assert!(
        problems.iter().any(|p| p == "fn pose_chain2 changed"),
        "{problems:?}"
    );
    assert!(non_local_changes(&before, &before, &joints).is_empty());
}
