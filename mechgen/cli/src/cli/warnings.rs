//! The warnings of `mechgen check` ([`warnings`](mechgen::analysis::warnings)),
//! printed with their snippets, or with `--deny-warnings` reported as errors.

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

/// Prints the warnings of a file on standard error; false when
/// `deny_warnings` turns them into errors.
pub fn print_warnings(path: &Path, m: &Mechanism, deny_warnings: bool) -> bool {
    let w = file_warnings(path, m);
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
