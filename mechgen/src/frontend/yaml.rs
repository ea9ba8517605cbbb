//! The one YAML reader of mechgen: saphyr-parser's event stream made into a small
//! tree that keeps every key in order (so that duplicate keys are reported, never
//! merged) and the position of every node.
//!
//! Anchors, aliases, tags and multi-document streams are not part of the format
//! and are rejected with a message.

use saphyr_parser::{Event, Marker, Parser, ScalarStyle};

use super::diagnostic::Span;

/// Deepest nesting of lists and mappings accepted.
pub const MAX_DEPTH: usize = 64;

/// A scalar: its text, as YAML reads it.
#[derive(Clone, Debug, PartialEq)]
pub struct Scalar {
    pub text: String,
    /// Written in quotes (or as a `|`/`>` block): a string, never `true`/`false`.
    pub quoted: bool,
    /// Source column (1-based) of the first character of `text`, when the text
    /// is the source characters one for one (a one-line scalar without escapes);
    /// messages about a part of the text point inside it.
    pub text_col: Option<usize>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum NodeKind {
    Scalar(Scalar),
    Seq(Vec<Node>),
    /// Entries in file order, duplicates kept.
    Map(Vec<(Node, Node)>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub kind: NodeKind,
    pub span: Span,
}

impl Node {
    pub fn as_scalar(&self) -> Option<&Scalar> {
        match &self.kind {
            NodeKind::Scalar(s) => Some(s),
            _ => None,
        }
    }

    pub fn as_seq(&self) -> Option<&[Node]> {
        match &self.kind {
            NodeKind::Seq(v) => Some(v),
            _ => None,
        }
    }

    pub fn as_map(&self) -> Option<&[(Node, Node)]> {
        match &self.kind {
            NodeKind::Map(v) => Some(v),
            _ => None,
        }
    }

    /// The text of a scalar node.
    pub fn text(&self) -> Option<&str> {
        self.as_scalar().map(|s| s.text.as_str())
    }

    /// An empty plain scalar: `key:` with nothing after it.
    pub fn is_empty_value(&self) -> bool {
        matches!(&self.kind, NodeKind::Scalar(s) if !s.quoted && s.text.is_empty())
    }

    /// "a list", "a mapping", "the text `abc`": for messages.
    pub fn describe(&self) -> String {
        match &self.kind {
            NodeKind::Seq(_) => "a list".to_string(),
            NodeKind::Map(_) => "a mapping".to_string(),
            NodeKind::Scalar(s) if s.text.is_empty() && !s.quoted => "nothing".to_string(),
            NodeKind::Scalar(s) => {
                let short: String = s.text.chars().take(40).collect();
                let more = if s.text.chars().count() > 40 {
                    "…"
                } else {
                    ""
                };
                format!("`{short}{more}`")
            }
        }
    }
}

/// A problem found while reading the YAML itself.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct YamlError {
    pub span: Span,
    pub message: String,
    pub hint: Option<String>,
}

impl YamlError {
    fn new(span: Span, message: impl Into<String>, hint: Option<&str>) -> YamlError {
        YamlError {
            span,
            message: message.into(),
            hint: hint.map(str::to_string),
        }
    }
}

enum Frame {
    Seq {
        start: Marker,
        items: Vec<Node>,
    },
    Map {
        start: Marker,
        entries: Vec<(Node, Node)>,
        key: Option<Node>,
    },
}

struct Builder<'t> {
    chars: Vec<char>,
    lines: Vec<&'t str>,
    errors: Vec<YamlError>,
}

impl Builder<'_> {
    fn line_len(&self, line: usize) -> usize {
        self.lines
            .get(line.saturating_sub(1))
            .map_or(0, |l| l.chars().count())
    }

    /// Span from `start` to `end` on `start`'s line (to the end of that line when
    /// `end` is on a later one).
    fn span(&self, start: Marker, end: Marker) -> Span {
        let len = if end.line() == start.line() {
            end.col().saturating_sub(start.col())
        } else {
            self.line_len(start.line()).saturating_sub(start.col())
        };
        Span::new(start.line(), start.col() + 1, len)
    }

    /// The position of the `&` or `!` before a node: where the unsupported
    /// feature is written.
    fn find_back(&self, before: Marker, what: char) -> Span {
        let idx = before.index().min(self.chars.len());
        let mut i = idx;
        let mut col = before.col();
        // a node's span may start at its anchor or tag already
        if self.chars.get(i) == Some(&what) {
            return Span::new(before.line(), col + 1, self.word_len(i));
        }
        while i > 0 && col > 0 {
            i -= 1;
            col -= 1;
            if self.chars.get(i) == Some(&what) {
                return Span::new(before.line(), col + 1, self.word_len(i));
            }
        }
        // scan forward on the same line (a node that starts at its tag/anchor)
        let mut j = idx;
        let mut c = before.col();
        while let Some(&ch) = self.chars.get(j) {
            if ch == '\n' || ch == '\r' {
                break;
            }
            if ch == what {
                return Span::new(before.line(), c + 1, self.word_len(j));
            }
            j += 1;
            c += 1;
        }
        Span::new(before.line(), before.col() + 1, 1)
    }

    fn word_len(&self, i: usize) -> usize {
        let mut n = 0;
        while let Some(&c) = self.chars.get(i + n) {
            if c.is_whitespace() || (n > 0 && matches!(c, ',' | ']' | '}' | '[' | '{')) {
                break;
            }
            n += 1;
        }
        n.max(1)
    }

    fn scalar(&self, text: String, style: ScalarStyle, start: Marker, end: Marker) -> Node {
        let quoted = !matches!(style, ScalarStyle::Plain);
        let offset = match style {
            ScalarStyle::Plain => Some(0),
            ScalarStyle::SingleQuoted | ScalarStyle::DoubleQuoted => Some(1),
            ScalarStyle::Literal | ScalarStyle::Folded => None,
        };
        let text_col = offset.and_then(|off| {
            let first = start.index() + off;
            let n = text.chars().count();
            let same = self.chars.get(first..first + n).is_some_and(|src| {
                src.iter().copied().eq(text.chars()) && !src.contains(&'\n') && !src.contains(&'\r')
            });
            same.then_some(start.col() + 1 + off)
        });
        Node {
            span: self.span(start, end),
            kind: NodeKind::Scalar(Scalar {
                text,
                quoted,
                text_col,
            }),
        }
    }

    fn unsupported(&mut self, anchor: usize, tag: Option<String>, at: Marker) {
        if anchor != 0 {
            let span = self.find_back(at, '&');
            self.errors.push(YamlError::new(
                span,
                "YAML anchors (`&name`) are not supported in mechanism files",
                Some("write the value out; a chain can share another chain's elements with `include: chain`"),
            ));
        }
        if let Some(tag) = tag {
            let span = self.find_back(at, '!');
            self.errors.push(YamlError::new(
                span,
                format!("YAML tags (`{tag}`) are not supported in mechanism files"),
                Some("remove the tag; quote the value if it must be read as text"),
            ));
        }
    }
}

fn tag_name(tag: &saphyr_parser::Tag) -> String {
    if tag.is_yaml_core_schema() {
        format!("!!{}", tag.suffix)
    } else if tag.handle == "!" {
        format!("!{}", tag.suffix)
    } else {
        format!("{}{}", tag.handle, tag.suffix)
    }
}

fn syntax_hint(info: &str) -> Option<&'static str> {
    if info.contains("mapping values are not allowed") {
        Some("a `: ` inside a plain value starts a mapping: quote the value, or check the indentation of this line")
    } else if info.contains("expected ',' or ']'") || info.contains("expected ',' or '}'") {
        Some("check the brackets; in `[...]` and `{...}` a comma separates items, so an expression with a comma must be quoted: `[\"atan2(y, x)\", 0]`")
    } else if info.contains("tab") {
        Some("indent with spaces; YAML does not allow tabs for indentation")
    } else if info.contains("did not find expected key")
        || info.contains("invalid indentation")
        || info.contains("did not find expected '-' indicator")
    {
        Some("check the indentation: entries of one mapping or list start in the same column")
    } else if info.contains("recursion limit") {
        Some("the file nests lists or mappings too deeply")
    } else if info.contains("unexpected end of stream") || info.contains("unexpected eof") {
        Some("the file ends inside a quoted value or an open bracket")
    } else if info.contains("cannot start any token") || info.contains("unexpected character") {
        Some("quote the value if it contains special characters such as `@`, `` ` `` or `%`")
    } else {
        None
    }
}

/// Reads YAML text into a [`Node`] tree: one document, whose root is returned.
///
/// Errors: a YAML syntax error (one, where the parser stopped), or every use of
/// an anchor, alias or tag, a second document, or nesting deeper than
/// [`MAX_DEPTH`].
pub fn parse_yaml(text: &str) -> Result<Node, Vec<YamlError>> {
    let mut b = Builder {
        chars: text.chars().collect(),
        lines: super::diagnostic::source_lines(text),
        errors: Vec::new(),
    };
    let mut parser = Parser::new_from_str(text);
    let mut stack: Vec<Frame> = Vec::new();
    let mut root: Option<Node> = None;
    let mut documents = 0usize;

    loop {
        let (event, span) = match parser.next_event() {
            None => break,
            Some(Ok(e)) => e,
            Some(Err(e)) => {
                let m = e.marker();
                let line = m.line().max(1);
                let col = m.col() + 1;
                let span = Span::new(line, col.min(b.line_len(line) + 1), 1);
                let info = e.info();
                b.errors.push(YamlError::new(
                    span,
                    format!("invalid YAML: {info}"),
                    syntax_hint(info),
                ));
                return Err(b.errors);
            }
        };
        let node = match event {
            Event::StreamEnd => break,
            Event::StreamStart | Event::Nothing | Event::DocumentEnd => continue,
            Event::DocumentStart(_) => {
                documents += 1;
                if documents > 1 {
                    b.errors.push(YamlError::new(
                        b.span(span.start, span.end),
                        "a mechanism file holds one YAML document; this starts a second one",
                        Some("remove the `---` line and what follows, or put the second mechanism in a file of its own"),
                    ));
                    return Err(b.errors);
                }
                continue;
            }
            Event::Alias(_) => {
                let at = b.find_back(span.start, '*');
                b.errors.push(YamlError::new(
                    at,
                    "YAML aliases (`*name`) are not supported in mechanism files",
                    Some("write the value out; a chain can share another chain's elements with `include: chain`"),
                ));
                b.scalar(String::new(), ScalarStyle::Plain, span.start, span.end)
            }
            Event::Scalar(value, style, anchor, tag) => {
                b.unsupported(anchor, tag.map(|t| tag_name(&t)), span.start);
                b.scalar(value.into_owned(), style, span.start, span.end)
            }
            Event::SequenceStart(anchor, ref tag) | Event::MappingStart(anchor, ref tag) => {
                let is_seq = matches!(event, Event::SequenceStart(..));
                let tag = tag.as_ref().map(|t| tag_name(t));
                b.unsupported(anchor, tag, span.start);
                if stack.len() >= MAX_DEPTH {
                    b.errors.push(YamlError::new(
                        b.span(span.start, span.end),
                        format!("lists and mappings nested deeper than {MAX_DEPTH} levels"),
                        Some("a mechanism file needs only a few levels; check the brackets"),
                    ));
                    return Err(b.errors);
                }
                stack.push(if is_seq {
                    Frame::Seq {
                        start: span.start,
                        items: Vec::new(),
                    }
                } else {
                    Frame::Map {
                        start: span.start,
                        entries: Vec::new(),
                        key: None,
                    }
                });
                continue;
            }
            Event::SequenceEnd | Event::MappingEnd => match stack.pop() {
                Some(Frame::Seq { start, items }) => Node {
                    span: b.span(start, span.end),
                    kind: NodeKind::Seq(items),
                },
                Some(Frame::Map {
                    start,
                    mut entries,
                    key,
                }) => {
                    if let Some(k) = key {
                        // cannot happen with a well-formed event stream; keep the key
                        let empty = b.scalar(String::new(), ScalarStyle::Plain, span.end, span.end);
                        entries.push((k, empty));
                    }
                    Node {
                        span: b.span(start, span.end),
                        kind: NodeKind::Map(entries),
                    }
                }
                None => continue,
            },
        };
        // attach the finished node to its parent
        match stack.last_mut() {
            Some(Frame::Seq { items, .. }) => items.push(node),
            Some(Frame::Map { entries, key, .. }) => match key.take() {
                None => *key = Some(node),
                Some(k) => entries.push((k, node)),
            },
            None => {
                if root.is_none() {
                    root = Some(node);
                }
            }
        }
    }

    if !b.errors.is_empty() {
        return Err(b.errors);
    }
    match root {
        Some(r) => Ok(r),
        None => Err(vec![YamlError::new(
            Span::start(),
            "the file is empty",
            Some("a mechanism file is a mapping that starts with `format: 1`; see docs/format.md or `mechgen help format`"),
        )]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(n: &Node) -> Vec<&str> {
        n.as_map()
            .unwrap()
            .iter()
            .map(|(k, _)| k.text().unwrap())
            .collect()
    }

    #[test]
    fn keeps_duplicate_keys_in_order() {
        let n = parse_yaml("b: 1\na: 2\nb: 3\n").unwrap();
        assert_eq!(keys(&n), vec!["b", "a", "b"]);
        let m = n.as_map().unwrap();
        assert_eq!(m[2].0.span, Span::new(3, 1, 1));
        assert_eq!(m[2].1.span, Span::new(3, 4, 1));
    }

    #[test]
    fn scalar_positions_account_for_quotes() {
        let n = parse_yaml("k: [1, 'a b', \"c\\td\"]\n").unwrap();
        let v = n.as_map().unwrap()[0].1.as_seq().unwrap();
        let s0 = v[0].as_scalar().unwrap();
        assert!(!s0.quoted);
        assert_eq!(s0.text_col, Some(5));
        let s1 = v[1].as_scalar().unwrap();
        assert!(s1.quoted);
        assert_eq!(s1.text_col, Some(9));
        assert_eq!(v[1].span, Span::new(1, 8, 5));
        // an escape: the text is no longer the source characters
        assert_eq!(v[2].as_scalar().unwrap().text_col, None);
    }

    #[test]
    fn flow_collection_span_covers_it() {
        let n = parse_yaml("k: {a: 1, b: 2}\n").unwrap();
        let v = &n.as_map().unwrap()[0].1;
        assert_eq!(v.span.col, 4);
        assert!(v.as_map().is_some());
    }

    #[test]
    fn rejects_anchor_alias_tag() {
        let e = parse_yaml("a: &x 1\nb: *x\nc: !!str 2\n").unwrap_err();
        assert_eq!(e.len(), 3);
        assert_eq!(e[0].span, Span::new(1, 4, 2));
        assert_eq!(e[1].span, Span::new(2, 4, 2));
        assert_eq!(e[2].span, Span::new(3, 4, 5));
        assert!(e[2].message.contains("!!str") || e[2].message.contains("tag"));
    }

    #[test]
    fn syntax_error_has_position() {
        let e = parse_yaml("a: [1, 2\nb: 3\n").unwrap_err();
        assert_eq!(e.len(), 1);
        assert!(e[0].message.starts_with("invalid YAML"));
        assert!(e[0].span.line >= 1);
    }

    #[test]
    fn depth_is_capped() {
        let text = format!("a: {}{}", "[".repeat(200), "]".repeat(200));
        let e = parse_yaml(&text).unwrap_err();
        assert_eq!(e.len(), 1);
    }

    #[test]
    fn empty_and_multi_document() {
        assert!(parse_yaml("").is_err());
        assert!(parse_yaml("# only a comment\n").is_err());
        let e = parse_yaml("a: 1\n---\nb: 2\n").unwrap_err();
        assert_eq!(e[0].span.line, 2);
    }
}
