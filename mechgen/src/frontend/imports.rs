//! File-level imports and joint overrides (fields added to format 1), resolved
//! on the YAML tree before it is lowered:
//!
//! ```yaml
//! imports:
//!   - file: arms.yaml                      # a mechanism file: its parameters, joints, chains, repeats
//!   - urdf: ../urdf/baxter.urdf            # or a URDF robot, imported as by `mechgen import urdf`
//!     tips: [left_gripper, right_gripper]  # required for `urdf`
//!     base: torso                          # optional
//!     home: { left_s0: 0.3 }               # optional
//!     loops: robot.yaml                    # optional: an Extended-URDF loops file
//!   - mjcf: ../mjcf/cassie.xml             # or a MuJoCo model, imported as by `mechgen import mjcf`
//!     tips: [left-foot]                    # required for `mjcf`: bodies or sites
//!     lock: [left-shin]                    # optional, as are `active` and `passive`
//! overrides:                               # per imported (or own) joint: actuated, home, limits
//!   right_w2: { actuated: false, home: 0.1 }
//! ```
//!
//! Paths are relative to the importing file. Each imported file is checked on
//! its own first (its problems are reported in it); its `parameters`,
//! `joints`, `chains` and `repeat` then come before the importing file's own,
//! in import order, so that the importing file's chains can `include` the
//! imported chains and its closures can name them. Its `name`, `space` (which
//! must match), `end_effector` and `task` are not taken, nor its `closures`,
//! except from a model: an `mjcf` import's loops (`<equality>`) and a `urdf`
//! import's loops (`loops:` or onshape-to-robot closing frames) are part of
//! its kinematics, and come before the file's own closures.

use super::diagnostic::{Diagnostic, Diagnostics, Span};
use super::suggest;
use super::yaml::{Node, NodeKind};
use crate::import::{import_mjcf, import_urdf, MjcfOptions, UrdfOptions};
use std::path::Path;

/// Imports nested deeper than this are refused (a cycle of imports ends here).
const MAX_DEPTH: usize = 8;

/// The merged tree of `root`, or every problem (in this file or an imported one).
pub fn resolve(
    file: &str,
    text: &str,
    dir: &Path,
    root: Node,
    depth: usize,
) -> Result<Node, Diagnostics> {
    let Some(entries) = root.as_map() else {
        return Ok(root);
    };
    let imports = entries.iter().find(|(k, _)| k.text() == Some("imports"));
    let overrides = entries.iter().find(|(k, _)| k.text() == Some("overrides"));
    if imports.is_none() && overrides.is_none() {
        return Ok(root);
    }
    let fail = |items: Vec<Diagnostic>| Diagnostics::from_items(file, text, items);
    let err = |span: Span, message: String, hint: &str| {
        fail(vec![Diagnostic::new(file, span, message).with_hint(hint)])
    };
    if depth >= MAX_DEPTH {
        return Err(err(
            root.span,
            format!("imports nested deeper than {MAX_DEPTH} files"),
            "check for a file that imports itself",
        ));
    }
    let own_space = field(entries, "space")
        .and_then(Node::text)
        .map(str::to_string);
    let mut merged: Vec<(Node, Node)> = Vec::new();
    let mut problems = Diagnostics::new();
    for item in imports.map(|(_, v)| list(v)).unwrap_or_default() {
        match import_one(file, text, dir, item, depth) {
            Ok((imported, loops)) => {
                if let (Some(theirs), Some(ours)) =
                    (field(&imported, "space").and_then(Node::text), &own_space)
                {
                    if theirs != ours {
                        problems.extend(err(
                            item.span,
                            format!("this import is a {theirs} mechanism, the file is {ours}"),
                            "import mechanisms of the same space",
                        ));
                        continue;
                    }
                }
                let closures = loops.then_some("closures");
                let sections = ["parameters", "joints", "chains", "repeat"];
                for section in sections.into_iter().chain(closures) {
                    if let Some(v) = field(&imported, section) {
                        merge_section(&mut merged, section, v);
                    }
                }
            }
            Err(d) => problems.extend(d),
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let mut out: Vec<(Node, Node)> = Vec::new();
    for (k, v) in entries {
        match k.text() {
            Some("imports" | "overrides") => {}
            Some(s @ ("parameters" | "joints" | "chains" | "repeat" | "closures")) => {
                merge_section(&mut merged, s, v)
            }
            _ => out.push((k.clone(), v.clone())),
        }
    }
    if let Some((_, o)) = overrides {
        apply_overrides(file, &mut merged, o).map_err(fail)?;
    }
    // merged sections take the place of the file's own, after `space`
    let at = out
        .iter()
        .position(|(k, _)| k.text() == Some("space"))
        .map(|i| i + 1)
        .unwrap_or(out.len());
    for (i, entry) in merged.into_iter().enumerate() {
        out.insert(at + i, entry);
    }
    Ok(Node {
        kind: NodeKind::Map(out),
        span: root.span,
    })
}

fn field<'n>(entries: &'n [(Node, Node)], name: &str) -> Option<&'n Node> {
    entries
        .iter()
        .find(|(k, _)| k.text() == Some(name))
        .map(|(_, v)| v)
}

fn list(node: &Node) -> Vec<&Node> {
    match node.as_seq() {
        Some(items) => items.iter().collect(),
        None => vec![node],
    }
}

/// Appends the entries of `value` (a mapping or a list) to the section `name` of `merged`.
fn merge_section(merged: &mut Vec<(Node, Node)>, name: &str, value: &Node) {
    let slot = match merged.iter().position(|(k, _)| k.text() == Some(name)) {
        Some(i) => i,
        None => {
            let key = Node {
                kind: NodeKind::Scalar(super::yaml::Scalar {
                    text: name.to_string(),
                    quoted: false,
                    text_col: None,
                }),
                span: value.span,
            };
            let empty = match value.kind {
                NodeKind::Seq(_) => NodeKind::Seq(Vec::new()),
                _ => NodeKind::Map(Vec::new()),
            };
            merged.push((
                key,
                Node {
                    kind: empty,
                    span: value.span,
                },
            ));
            merged.len() - 1
        }
    };
    match (&mut merged[slot].1.kind, &value.kind) {
        (NodeKind::Map(into), NodeKind::Map(from)) => into.extend(from.iter().cloned()),
        (NodeKind::Seq(into), NodeKind::Seq(from)) => into.extend(from.iter().cloned()),
        // a section of the wrong shape: keep the file's own, for the lowering to report
        (into, from) => *into = from.clone(),
    }
}

/// Reads, checks and resolves one `imports` entry; returns its top-level
/// entries, and whether its closures are taken (a model's loops are: MJCF
/// `<equality>`, URDF `loops:` and closing frames).
fn import_one(
    file: &str,
    text: &str,
    dir: &Path,
    item: &Node,
    depth: usize,
) -> Result<(Vec<(Node, Node)>, bool), Diagnostics> {
    let fail = |span: Span, message: String, hint: &str| {
        Diagnostics::from_items(
            file,
            text,
            vec![Diagnostic::new(file, span, message).with_hint(hint)],
        )
    };
    let Some(entries) = item.as_map() else {
        return Err(fail(
            item.span,
            format!("an import is a mapping, got {}", item.describe()),
            "write `- file: arms.yaml` or `- urdf: robot.urdf` with `tips: [LINK]`",
        ));
    };
    let known = [
        "file", "urdf", "mjcf", "tips", "base", "home", "loops", "active", "passive", "lock",
    ];
    for (k, _) in entries {
        let key = k.text().unwrap_or_default();
        if !known.contains(&key) {
            let hint = suggest::did_you_mean(key, known.iter().copied())
                .unwrap_or_else(|| format!("an import has {}", suggest::one_of(&known)));
            return Err(fail(
                k.span,
                format!("unknown field `{key}` in an import"),
                &hint,
            ));
        }
    }
    let sources = ["file", "urdf", "mjcf"];
    let given: Vec<(&str, &Node)> = sources
        .iter()
        .filter_map(|&s| field(entries, s).map(|p| (s, p)))
        .collect();
    let [(kind, path_node)] = given[..] else {
        return Err(fail(
            item.span,
            "an import names one `file`, one `urdf` or one `mjcf`".to_string(),
            "write `- file: arms.yaml`, `- urdf: robot.urdf` or `- mjcf: model.xml`",
        ));
    };
    let rel = path_node.text().unwrap_or_default();
    let path = dir.join(rel);
    let shown = shown_path(file, rel);
    let source = std::fs::read_to_string(&path).map_err(|e| {
        fail(
            path_node.span,
            format!("cannot read the import `{rel}`: {e}"),
            "paths are relative to the importing file",
        )
    })?;
    let texts = |key: &str| {
        field(entries, key)
            .map(list)
            .unwrap_or_default()
            .into_iter()
            .filter_map(Node::text)
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    if kind != "file" && texts("tips").is_empty() {
        return Err(fail(
            item.span,
            format!("the {} import `{rel}` has no `tips`", kind.to_uppercase()),
            "write `tips: [NAME, ...]`: one chain per tip",
        ));
    }
    let (shown, source) = match kind {
        "urdf" => {
            let mut options = UrdfOptions {
                tips: texts("tips"),
                base: texts("base").into_iter().next(),
                loops: texts("loops").into_iter().next().map(|l| dir.join(l)),
                ..Default::default()
            };
            for (k, v) in field(entries, "home")
                .and_then(Node::as_map)
                .unwrap_or_default()
            {
                let value = v.text().and_then(|t| t.parse::<f64>().ok());
                match (k.text(), value) {
                    (Some(name), Some(value)) => options.home.push((name.to_string(), value)),
                    _ => {
                        return Err(fail(
                            v.span,
                            "a `home` of an import is a number".to_string(),
                            "write `home: { joint: 0.5 }`",
                        ))
                    }
                }
            }
            let yaml = import_urdf(&shown, &source, &options)?;
            (format!("{shown} (imported)"), yaml)
        }
        "mjcf" => {
            let options = MjcfOptions {
                tips: texts("tips"),
                active: texts("active"),
                passive: texts("passive"),
                lock: texts("lock"),
            };
            let yaml = import_mjcf(&shown, &source, &options)?;
            (format!("{shown} (imported)"), yaml)
        }
        _ => (shown, source),
    };
    let sub = path.parent().unwrap_or(dir);
    let root = super::read_tree(&shown, &source, sub, depth + 1)?;
    // checked on its own, so that its problems are reported in it
    super::lower::lower(&shown, &root)
        .map_err(|items| Diagnostics::from_items(&shown, &source, items))?;
    let entries = root.as_map().map(<[_]>::to_vec).unwrap_or_default();
    Ok((entries, kind != "file"))
}

/// The import's path as messages show it: beside the importing file's name.
fn shown_path(file: &str, rel: &str) -> String {
    let joined = Path::new(file)
        .parent()
        .map(|p| p.join(rel))
        .unwrap_or_else(|| rel.into());
    joined.to_string_lossy().replace('\\', "/")
}

/// `overrides: { joint: { actuated, home, limits } }`: replaces those fields of the joints.
fn apply_overrides(
    file: &str,
    merged: &mut [(Node, Node)],
    overrides: &Node,
) -> Result<(), Vec<Diagnostic>> {
    let bad = |span: Span, message: String, hint: String| {
        vec![Diagnostic::new(file, span, message).with_hint(hint)]
    };
    let Some(entries) = overrides.as_map() else {
        return Err(bad(
            overrides.span,
            format!(
                "`overrides` is a mapping of joint names, got {}",
                overrides.describe()
            ),
            "write `overrides: { q1: { actuated: false } }`".to_string(),
        ));
    };
    let joints = merged
        .iter_mut()
        .find(|(k, _)| k.text() == Some("joints"))
        .and_then(|(_, v)| match &mut v.kind {
            NodeKind::Map(m) => Some(m),
            _ => None,
        });
    let Some(joints) = joints else {
        return Err(bad(
            overrides.span,
            "`overrides` without joints to override".to_string(),
            "import a file with joints first".to_string(),
        ));
    };
    for (name_node, fields) in entries {
        let name = name_node.text().unwrap_or_default();
        let names: Vec<String> = joints
            .iter()
            .filter_map(|(k, _)| k.text().map(str::to_string))
            .collect();
        let Some((key, joint)) = joints.iter_mut().find(|(k, _)| k.text() == Some(name)) else {
            let hint = suggest::did_you_mean(name, names.iter().map(String::as_str))
                .unwrap_or_else(|| {
                    "overrides name joints of the file or of its imports".to_string()
                });
            return Err(bad(
                name_node.span,
                format!("override of an unknown joint `{name}`"),
                hint,
            ));
        };
        let (Some(new), NodeKind::Map(old)) = (fields.as_map(), &mut joint.kind) else {
            return Err(bad(
                fields.span,
                format!("the override of `{name}` is a mapping"),
                "write `{ actuated: false, home: 0.3 }`".to_string(),
            ));
        };
        // the joint is now located at its override, in this file: later
        // messages about it (lints, the prepare stage) point there, not at a
        // line of the imported file shown against this one
        key.span = name_node.span;
        for (k, v) in new {
            let key = k.text().unwrap_or_default();
            if !["actuated", "home", "limits"].contains(&key) {
                return Err(bad(
                    k.span,
                    format!("`{key}` cannot be overridden"),
                    "an override sets `actuated`, `home` or `limits`".to_string(),
                ));
            }
            match old.iter_mut().find(|(ok, _)| ok.text() == Some(key)) {
                Some((_, ov)) => *ov = v.clone(),
                None => old.push((k.clone(), v.clone())),
            }
        }
    }
    Ok(())
}

/// The files that the mechanism file `text` (in the folder `dir`) imports,
/// directly or through other imports, for `cargo:rerun-if-changed`. Files
/// that cannot be read or parsed are listed but not followed: reading the
/// mechanism reports them.
pub fn dependencies(text: &str, dir: &Path) -> Vec<std::path::PathBuf> {
    let mut found = Vec::new();
    collect_dependencies(text, dir, 0, &mut found);
    found
}

fn collect_dependencies(text: &str, dir: &Path, depth: usize, found: &mut Vec<std::path::PathBuf>) {
    let Ok(root) = super::yaml::parse_yaml(text) else {
        return;
    };
    let Some(imports) = root.as_map().and_then(|e| field(e, "imports")) else {
        return;
    };
    for item in list(imports) {
        let Some(entries) = item.as_map() else {
            continue;
        };
        let (rel, is_model) = match field(entries, "file") {
            Some(p) => (p, false),
            None => match field(entries, "urdf").or(field(entries, "mjcf")) {
                Some(p) => (p, true),
                None => continue,
            },
        };
        let Some(rel) = rel.text() else {
            continue;
        };
        // a cycle of imports (refused when reading) ends at a file seen before
        let path = dir.join(rel);
        let path = std::fs::canonicalize(&path).unwrap_or(path);
        if found.contains(&path) {
            continue;
        }
        found.push(path.clone());
        if let Some(loops) = field(entries, "loops").and_then(Node::text) {
            let loops = dir.join(loops);
            found.push(std::fs::canonicalize(&loops).unwrap_or(loops));
        }
        if !is_model && depth + 1 < MAX_DEPTH {
            if let Ok(text) = std::fs::read_to_string(&path) {
                let inner = path.parent().unwrap_or(Path::new(""));
                collect_dependencies(&text, inner, depth + 1, found);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::dependencies;

    #[test]
    fn dependencies_follow_nested_imports_once() {
        let dir = std::env::temp_dir().join(format!("mechgen-deps-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let dir = std::fs::canonicalize(dir).unwrap();
        std::fs::write(
            dir.join("sub/arms.yaml"),
            "imports:\n  - urdf: robot.urdf\n    tips: [tool]\n  - file: ../top.yaml\n",
        )
        .unwrap();
        std::fs::write(dir.join("sub/robot.urdf"), "<robot/>").unwrap();
        let top = "imports:\n  - file: sub/arms.yaml\n  - urdf: other.urdf\n";
        std::fs::write(dir.join("top.yaml"), top).unwrap();
        let found = dependencies(top, &dir);
        let expected = [
            dir.join("sub/arms.yaml"),
            dir.join("sub/robot.urdf"),
            dir.join("top.yaml"),
            dir.join("other.urdf"),
        ];
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(found, expected);
    }

    #[test]
    fn a_urdf_import_with_loops_depends_on_its_loops_file() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../mechanisms/gepetto");
        let text = std::fs::read_to_string(dir.join("five_bar_gepetto.yaml")).unwrap();
        let robots = std::fs::canonicalize(dir.join("robots")).unwrap();
        assert_eq!(
            dependencies(&text, &dir),
            [
                robots.join("5bar_linkage.urdf"),
                robots.join("5bar_linkage.yaml")
            ]
        );
    }

    #[test]
    fn the_vendored_grasp_depends_on_its_urdf() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../mechanisms/urdf");
        let text = std::fs::read_to_string(dir.join("baxter_grasp.yaml")).unwrap();
        let urdf = std::fs::canonicalize(dir.join("baxter.urdf")).unwrap();
        assert_eq!(dependencies(&text, &dir), [urdf]);
    }
}
