//! The warnings of `mechgen check` ([`warnings`](mechgen::analysis::warnings)),
//! printed with their snippets, or with `--deny-warnings` reported as errors.

use super::json::Json;
use mechgen::analysis;
use mechgen::model::Mechanism;
use mechgen::Diagnostics;
use std::path::Path;

/// The warnings of the valid mechanism `m`, read from `path`.
pub fn file_warnings(path: &Path, m: &Mechanism) -> Diagnostics {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let items = analysis::warnings(&m.source, &text, m);
    Diagnostics::from_items(&m.source, &text, items)
}

/// Prints the warnings `w` of the file of `m` on standard error; false when
/// `deny_warnings` turns them into errors.
pub fn print_warnings(w: &Diagnostics, m: &Mechanism, deny_warnings: bool) -> bool {
    if w.is_empty() {
        return true;
    }
    if deny_warnings {
        eprint!("{w}");
        eprintln!("error: {}: warnings are errors (--deny-warnings)", m.source);
        false
    } else {
        eprint!("{}", w.as_warnings());
        true
    }
}

/// The warnings as `check --json` reports them: one object per warning with
/// `file`, `line`, `column`, `message` and `hint` (null when there is none).
pub fn warnings_json(w: &Diagnostics) -> Json {
    Json::Arr(
        w.items
            .iter()
            .map(|d| {
                Json::obj(vec![
                    ("file", Json::str(&d.file)),
                    ("line", Json::Num(d.span.line as f64)),
                    ("column", Json::Num(d.span.col as f64)),
                    ("message", Json::str(&d.message)),
                    ("hint", d.hint.as_ref().map_or(Json::Null, Json::str)),
                ])
            })
            .collect(),
    )
}
