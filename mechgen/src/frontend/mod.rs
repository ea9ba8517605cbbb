//! The front end: a mechanism file (mechanism-format.md) read and checked into a
//! [`Mechanism`](crate::model::Mechanism), or every problem found, with
//! `file:line:column`, a snippet and a hint ([`diagnostic::Diagnostics`]).
//!
//! Stages: [`yaml::parse_yaml`] (the only YAML reader of mechgen) builds a tree
//! that keeps duplicate keys and positions; [`lower`] checks the fields and
//! builds the model, with [`params`], [`repeat`], [`joints`] and [`chains`];
//! numbers go through mechgen's own expression reader, [`expr`]. Before
//! lowering, [`imports`] merges the files (mechanism files or URDF robots)
//! named in `imports:` and applies `overrides:` (fields added to format 1,
//! `docs/urdf.md`).
//!
//! # Runtime parameters (a field added to format 1)
//!
//! A parameter may be written
//!
//! ```yaml
//! parameters:
//!   l1: 1.2                                # compile-time: a constant of the code (`consts::L1`)
//!   l2: { value: 1.4, runtime: true }      # runtime: a field of the generated `Params`
//! ```
//!
//! A runtime parameter stays symbolic: the generated code takes it in its
//! parameter struct (for calibration), with `value` as the default. Plain
//! `k: 1.2` (or `runtime: false`) is a compile-time parameter. A parameter
//! defined from a runtime one (`l3: l2 / 2`) follows it. Runtime parameters may
//! appear in chain elements (`translate`, `rotate`, `origin`); joint axes and
//! the values of `for` must be known when generating code, while `home` and
//! `limits` are computed at the defaults. List parameters cannot be runtime.
//!
//! Names of parameters, joints and chains are identifiers (letters, digits, `_`)
//! that are not Rust keywords, since generated code uses them.

pub(crate) mod chains;
pub(crate) mod diagnostic;
pub(crate) mod expr;
pub(crate) mod fields;
pub(crate) mod imports;
pub(crate) mod joints;
pub(crate) mod lower;
pub(crate) mod mimic;
pub(crate) mod params;
pub(crate) mod repeat;
pub(crate) mod suggest;
pub(crate) mod wheels;
pub(crate) mod yaml;

use diagnostic::{Diagnostic, Diagnostics, Span};

/// Read and check a mechanism file. `source` is the name to show in messages
/// (a relative path as the user gave it); `imports` are found beside it.
pub fn parse_mechanism(
    source: &str,
    text: &str,
) -> Result<crate::model::Mechanism, diagnostic::Diagnostics> {
    let dir = std::path::Path::new(source)
        .parent()
        .unwrap_or(std::path::Path::new(""));
    parse_mechanism_in(source, text, dir)
}

/// Same, with the folder that the file's `imports` are relative to.
pub fn parse_mechanism_in(
    source: &str,
    text: &str,
    dir: &std::path::Path,
) -> Result<crate::model::Mechanism, diagnostic::Diagnostics> {
    let root = read_tree(source, text, dir, 0)?;
    lower::lower(source, &root).map_err(|items| Diagnostics::from_items(source, text, items))
}

/// The YAML tree of a file with its imports merged in ([`imports`]).
fn read_tree(
    source: &str,
    text: &str,
    dir: &std::path::Path,
    depth: usize,
) -> Result<yaml::Node, diagnostic::Diagnostics> {
    let root = match yaml::parse_yaml(text) {
        Ok(root) => root,
        Err(errors) => {
            let items = errors
                .into_iter()
                .map(|e| Diagnostic {
                    file: source.to_string(),
                    span: e.span,
                    message: e.message,
                    hint: e.hint,
                })
                .collect();
            return Err(Diagnostics::from_items(source, text, items));
        }
    };
    imports::resolve(source, text, dir, root, depth)
}

/// Same, reading the file from disk (an unreadable file is one Diagnostic at 1:1).
pub fn load_mechanism(
    path: &std::path::Path,
) -> Result<crate::model::Mechanism, diagnostic::Diagnostics> {
    let source = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => parse_mechanism_in(
            &source,
            &text,
            path.parent().unwrap_or(std::path::Path::new("")),
        ),
        Err(e) => {
            let d = Diagnostic::new(
                source.clone(),
                Span::start(),
                format!("cannot read `{source}`: {e}"),
            )
            .with_hint("check the path; mechanism files are UTF-8 text");
            Err(Diagnostics {
                items: vec![d],
                sources: Vec::new(),
            })
        }
    }
}
