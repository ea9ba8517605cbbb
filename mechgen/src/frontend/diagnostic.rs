//! Diagnostics: `file:line:column: message`, a highlighted snippet and a hint
//! (in the style of lalrpop), several per file.
//!
//! ```text
//! error: unknown field `axsi` in joint `theta1`
//!   --> mechanisms/four_bar.yaml:12:29
//!    |
//! 12 |   theta1: { type: revolute, axsi: z }
//!    |                             ^^^^
//!    = help: did you mean `axis`?
//! ```

use std::fmt;

/// A position in a source file, 1-based line and column.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Span {
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub col: usize,
    /// Length in characters of the highlighted text on that line (at least 1).
    pub len: usize,
}

impl Span {
    /// A span; `line`, `col` and `len` are raised to at least 1.
    pub fn new(line: usize, col: usize, len: usize) -> Span {
        Span {
            line: line.max(1),
            col: col.max(1),
            len: len.max(1),
        }
    }

    /// The first character of a file.
    pub fn start() -> Span {
        Span::new(1, 1, 1)
    }
}

/// One problem in one file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// The file as the user named it.
    pub file: String,
    /// Where in the file.
    pub span: Span,
    /// What is wrong.
    pub message: String,
    /// What to do about it.
    pub hint: Option<String>,
}

impl Diagnostic {
    /// A problem without a hint.
    pub fn new(file: impl Into<String>, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            file: file.into(),
            span,
            message: message.into(),
            hint: None,
        }
    }

    pub(crate) fn with_hint(mut self, hint: impl Into<String>) -> Diagnostic {
        self.hint = Some(hint.into());
        self
    }

    /// `file:line:col: error: message` (and `  = help: hint` on the next
    /// line): the compiler-style form for one problem without its snippet.
    pub fn located(&self) -> String {
        let mut s = format!(
            "{}:{}:{}: error: {}",
            self.file, self.span.line, self.span.col, self.message
        );
        if let Some(hint) = &self.hint {
            s.push_str("\n  = help: ");
            s.push_str(hint);
        }
        s
    }
}

/// `error: message` and ` --> file:line:col` (and the hint), without the snippet.
impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "error: {}", self.message)?;
        write!(
            f,
            "  --> {}:{}:{}",
            self.file, self.span.line, self.span.col
        )?;
        if let Some(hint) = &self.hint {
            write!(f, "\n  = help: {hint}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostic {}

/// All problems found in one or more files; displays them one after another.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Diagnostics {
    /// The problems, in the order [`Diagnostics::sort`] leaves them.
    pub items: Vec<Diagnostic>,
    /// Source text by file name, for the snippets.
    pub sources: Vec<(String, String)>,
}

impl Diagnostics {
    pub(crate) fn new() -> Diagnostics {
        Diagnostics::default()
    }

    /// Problems of one file, with its text for the snippets.
    pub fn from_items(file: &str, text: &str, items: Vec<Diagnostic>) -> Diagnostics {
        let mut d = Diagnostics {
            items,
            sources: vec![(file.to_string(), text.to_string())],
        };
        d.sort();
        d
    }

    /// Registers the text of `file` so that its problems show a snippet.
    pub fn add_source(&mut self, file: &str, text: &str) {
        if !self.sources.iter().any(|(f, _)| f == file) {
            self.sources.push((file.to_string(), text.to_string()));
        }
    }

    /// Appends the problems (and sources) of another set.
    pub fn extend(&mut self, other: Diagnostics) {
        for (f, t) in &other.sources {
            self.add_source(f, t);
        }
        self.items.extend(other.items);
    }

    /// No problem at all.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Orders the problems by file (in order of first appearance), line, column.
    pub fn sort(&mut self) {
        let order = self.file_order();
        let rank = |f: &str| order.iter().position(|o| o == f).unwrap_or(usize::MAX);
        self.items.sort_by(|a, b| {
            (rank(&a.file), a.span.line, a.span.col).cmp(&(rank(&b.file), b.span.line, b.span.col))
        });
    }

    fn file_order(&self) -> Vec<String> {
        let mut order: Vec<String> = Vec::new();
        for d in &self.items {
            if !order.contains(&d.file) {
                order.push(d.file.clone());
            }
        }
        order
    }

    fn source(&self, file: &str) -> Option<&str> {
        self.sources
            .iter()
            .find(|(f, _)| f == file)
            .map(|(_, t)| t.as_str())
    }
}

/// The lines of a text as YAML counts them (`\n`, `\r\n` and a lone `\r` end a
/// line), without their line breaks.
pub fn source_lines(text: &str) -> Vec<&str> {
    let mut lines = Vec::new();
    let mut start = 0;
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'\n' => {
                lines.push(&text[start..i]);
                start = i + 1;
            }
            b'\r' => {
                lines.push(&text[start..i]);
                if bytes.get(i + 1) == Some(&b'\n') {
                    i += 1;
                }
                start = i + 1;
            }
            _ => {}
        }
        i += 1;
    }
    lines.push(&text[start..]);
    lines
}

/// A source line made printable: tabs as four spaces, control characters as `?`.
/// Returns the text and, per character of the original, its display column.
fn printable(line: &str) -> (String, Vec<usize>) {
    let mut out = String::new();
    let mut cols = Vec::new();
    let mut width = 0;
    for c in line.chars() {
        cols.push(width);
        if c == '\t' {
            out.push_str("    ");
            width += 4;
        } else if c.is_control() {
            out.push('?');
            width += 1;
        } else {
            out.push(c);
            width += 1;
        }
    }
    cols.push(width);
    (out, cols)
}

fn render_one(
    f: &mut fmt::Formatter<'_>,
    d: &Diagnostic,
    source: Option<&str>,
    level: &str,
) -> fmt::Result {
    let line_no = d.span.line.to_string();
    let pad = " ".repeat(line_no.len());
    writeln!(f, "{level}: {}", d.message)?;
    writeln!(f, "{pad}--> {}:{}:{}", d.file, d.span.line, d.span.col)?;
    if let Some(text) = source {
        let lines = source_lines(text);
        let line = lines
            .get(d.span.line.saturating_sub(1))
            .copied()
            .unwrap_or("");
        let (shown, cols) = printable(line);
        let nchars = cols.len() - 1;
        let first = d.span.col.saturating_sub(1).min(nchars);
        let last = (first + d.span.len.max(1)).min(nchars);
        let start_col = cols[first];
        let width = if last > first {
            cols[last] - start_col
        } else {
            1
        };
        writeln!(f, "{pad} |")?;
        writeln!(f, "{line_no} | {}", shown.trim_end())?;
        writeln!(
            f,
            "{pad} | {}{}",
            " ".repeat(start_col),
            "^".repeat(width.max(1))
        )?;
    }
    if let Some(hint) = &d.hint {
        writeln!(f, "{pad} = help: {hint}")?;
    }
    Ok(())
}

impl Diagnostics {
    /// Every item with its snippet, in file/line/column order, then a count
    /// line per file, each headed `level` (`error`, `warning`).
    fn render(&self, f: &mut fmt::Formatter<'_>, level: &str, nouns: [&str; 2]) -> fmt::Result {
        let mut sorted = self.clone();
        sorted.sort();
        for d in &sorted.items {
            render_one(f, d, self.source(&d.file), level)?;
            writeln!(f)?;
        }
        for file in sorted.file_order() {
            let n = sorted.items.iter().filter(|d| d.file == file).count();
            let noun = nouns[usize::from(n != 1)];
            writeln!(f, "{level}: {n} {noun} in {file}")?;
        }
        Ok(())
    }

    /// The same items shown as warnings (`warning: …`, `warning: 2 warnings
    /// in FILE`), for `mechgen check`'s lints.
    pub fn as_warnings(&self) -> Warnings<'_> {
        Warnings(self)
    }
}

/// Every problem with its snippet, in file/line/column order, then a count line
/// per file (`error: 3 problems in mechanisms/four_bar.yaml`).
impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.render(f, "error", ["problem", "problems"])
    }
}

/// [`Diagnostics`] displayed as warnings ([`Diagnostics::as_warnings`]).
pub struct Warnings<'a>(&'a Diagnostics);

impl fmt::Display for Warnings<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.render(f, "warning", ["warning", "warnings"])
    }
}

impl std::error::Error for Diagnostics {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_like_lalrpop() {
        let text = "a: 1\n  theta1: { type: revolute, axsi: z }\n";
        let d = Diagnostic::new("m.yaml", Span::new(2, 29, 4), "unknown field `axsi`")
            .with_hint("did you mean `axis`?");
        let all = Diagnostics::from_items("m.yaml", text, vec![d]);
        let expected = "error: unknown field `axsi`\n \
                        --> m.yaml:2:29\n  \
                        |\n\
                        2 |   theta1: { type: revolute, axsi: z }\n  \
                        |                             ^^^^\n  \
                        = help: did you mean `axis`?\n\n\
                        error: 1 problem in m.yaml\n";
        assert_eq!(all.to_string(), expected);
    }

    #[test]
    fn sorts_and_counts() {
        let text = "x\ny\nz\n";
        let items = vec![
            Diagnostic::new("f", Span::new(3, 1, 1), "third"),
            Diagnostic::new("f", Span::new(1, 1, 1), "first"),
        ];
        let s = Diagnostics::from_items("f", text, items).to_string();
        assert!(s.find("first").unwrap() < s.find("third").unwrap());
        assert!(s.ends_with("error: 2 problems in f\n"));
    }

    #[test]
    fn lines_split_like_yaml() {
        assert_eq!(source_lines("a\r\nb\rc\nd"), vec!["a", "b", "c", "d"]);
        assert_eq!(source_lines(""), vec![""]);
    }

    #[test]
    fn tabs_keep_carets_aligned() {
        let text = "\tab: c";
        let d = Diagnostic::new("f", Span::new(1, 2, 2), "m");
        let s = Diagnostics::from_items("f", text, vec![d]).to_string();
        assert!(s.contains("1 |     ab: c\n  |     ^^\n"), "{s}");
    }
}
