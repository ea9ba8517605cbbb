//! "Did you mean …?": the nearest valid name to a misspelt one, and the checks
//! on names (identifiers, snake_case, Rust keywords).

/// Edit distance with adjacent transpositions (optimal string alignment),
/// on characters, case-sensitive.
pub fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let (n, m) = (a.len(), b.len());
    // rows i-2, i-1, i
    let mut prev2 = vec![0usize; m + 1];
    let mut prev: Vec<usize> = (0..=m).collect();
    let mut cur = vec![0usize; m + 1];
    for i in 1..=n {
        cur[0] = i;
        for j in 1..=m {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut d = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d = d.min(prev2[j - 2] + 1);
            }
            cur[j] = d;
        }
        std::mem::swap(&mut prev2, &mut prev);
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[m]
}

/// The candidate nearest to `word`, if near enough to be a likely misspelling:
/// the same up to case, or at most 1 edit for short words and 2 for longer ones.
pub fn nearest<'a, I>(word: &str, candidates: I) -> Option<&'a str>
where
    I: IntoIterator<Item = &'a str>,
{
    if word.chars().count() > 64 {
        return None;
    }
    let lower = word.to_lowercase();
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        if c == word {
            continue;
        }
        let d = if c.to_lowercase() == lower {
            0
        } else {
            distance(&lower, &c.to_lowercase())
        };
        let len = word.chars().count().min(c.chars().count());
        let limit = if len <= 3 { 1 } else { 2 };
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// `did you mean `x`?` for the nearest candidate.
pub fn did_you_mean<'a, I>(word: &str, candidates: I) -> Option<String>
where
    I: IntoIterator<Item = &'a str>,
{
    nearest(word, candidates).map(|c| format!("did you mean `{c}`?"))
}

/// The hint for a number written against a name (`60deg`, `2pi`, `3l1`): a
/// function is called on the number (`deg(60)`), anything else multiplied
/// (`2 * pi`).
pub fn number_then_name(number: &str, name: &str, is_function: bool) -> String {
    if is_function {
        format!("call the function on the number: `{name}({number})`")
    } else {
        format!("write the multiplication out: `{number} * {name}`")
    }
}

/// A list of names for a hint: `a`, `b` or `c`.
pub fn one_of(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.len() {
        0 => String::new(),
        1 => quoted[0].clone(),
        n => format!("{} or {}", quoted[..n - 1].join(", "), quoted[n - 1]),
    }
}

/// Rust's keywords (strict and reserved, all editions).
pub const RUST_KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "type",
    "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "union",
];

/// `[A-Za-z_][A-Za-z0-9_]*`, not `_` alone.
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    match chars.next() {
        Some(c) if c.is_ascii_alphabetic() || c == '_' => {}
        _ => return false,
    }
    s != "_" && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// `[a-z][a-z0-9_]*`.
pub fn is_snake_case(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

pub fn is_rust_keyword(s: &str) -> bool {
    RUST_KEYWORDS.contains(&s)
}

/// A snake_case spelling of `s` (`FourBar` → `four_bar`, `four-bar` → `four_bar`),
/// if one can be made.
pub fn to_snake_case(s: &str) -> Option<String> {
    let mut out = String::new();
    let mut prev_lower = false;
    for c in s.chars() {
        if c.is_ascii_uppercase() {
            if prev_lower && !out.ends_with('_') {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
            prev_lower = false;
        } else if c.is_ascii_lowercase() || c.is_ascii_digit() {
            out.push(c);
            prev_lower = true;
        } else if !out.is_empty() && !out.ends_with('_') {
            out.push('_');
            prev_lower = false;
        }
    }
    let out = out.trim_end_matches('_').to_string();
    if !is_snake_case(&out) {
        return None;
    }
    if is_rust_keyword(&out) {
        return Some(format!("{out}_mechanism"));
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(distance("axis", "axis"), 0);
        assert_eq!(distance("axsi", "axis"), 1);
        assert_eq!(distance("revolut", "revolute"), 1);
        assert_eq!(distance("kitten", "sitting"), 3);
        assert_eq!(distance("", "abc"), 3);
    }

    #[test]
    fn suggestions() {
        let fields = ["type", "actuated", "axis", "limits", "home"];
        assert_eq!(nearest("axsi", fields), Some("axis"));
        assert_eq!(nearest("Home", fields), Some("home"));
        assert_eq!(nearest("actuted", fields), Some("actuated"));
        assert_eq!(nearest("zzzzzz", fields), None);
        assert_eq!(nearest("q", ["x", "y"]), Some("x"));
    }

    #[test]
    fn names() {
        assert!(is_identifier("theta_1"));
        assert!(!is_identifier("1theta"));
        assert!(!is_identifier("a-b"));
        assert!(is_snake_case("four_bar"));
        assert!(!is_snake_case("FourBar"));
        assert_eq!(to_snake_case("FourBar").as_deref(), Some("four_bar"));
        assert_eq!(to_snake_case("four-bar").as_deref(), Some("four_bar"));
        assert_eq!(to_snake_case("type").as_deref(), Some("type_mechanism"));
        assert!(is_rust_keyword("fn"));
        assert_eq!(one_of(&["a", "b", "c"]), "`a`, `b` or `c`");
        assert!(number_then_name("60", "deg", true).ends_with("`deg(60)`"));
        assert!(number_then_name("2", "pi", false).ends_with("`2 * pi`"));
    }
}
