//! A small JSON writer with ordered keys (no serde: nothing else needs it).

use std::fmt::{self, Write};

#[derive(Clone, Debug, PartialEq)]
pub enum Json {
    Null,
    Bool(bool),
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(Vec<(String, Json)>),
}

impl Json {
    pub fn obj(pairs: Vec<(&str, Json)>) -> Json {
        Json::Obj(pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
    }

    pub fn str(s: impl Into<String>) -> Json {
        Json::Str(s.into())
    }

    pub fn nums(v: impl IntoIterator<Item = f64>) -> Json {
        Json::Arr(v.into_iter().map(Json::Num).collect())
    }

    pub fn strs<S: AsRef<str>>(v: impl IntoIterator<Item = S>) -> Json {
        Json::Arr(v.into_iter().map(|s| Json::str(s.as_ref())).collect())
    }
}

fn escape(s: &str, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    f.write_char('"')?;
    for c in s.chars() {
        match c {
            '"' => f.write_str("\\\"")?,
            '\\' => f.write_str("\\\\")?,
            '\n' => f.write_str("\\n")?,
            '\t' => f.write_str("\\t")?,
            '\r' => f.write_str("\\r")?,
            c if (c as u32) < 0x20 => write!(f, "\\u{:04x}", c as u32)?,
            c => f.write_char(c)?,
        }
    }
    f.write_char('"')
}

impl fmt::Display for Json {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Json::Null => f.write_str("null"),
            Json::Bool(b) => write!(f, "{b}"),
            // Non-finite numbers have no JSON form.
            Json::Num(v) if !v.is_finite() => f.write_str("null"),
            // −0 (an empty residual's norm, a rounded angle) is written 0.0
            Json::Num(v) if *v == 0.0 => f.write_str("0.0"),
            Json::Num(v) => write!(f, "{v:?}"),
            Json::Str(s) => escape(s, f),
            Json::Arr(items) => {
                f.write_char('[')?;
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{item}")?;
                }
                f.write_char(']')
            }
            Json::Obj(pairs) => {
                f.write_char('{')?;
                for (i, (k, v)) in pairs.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    escape(k, f)?;
                    write!(f, ": {v}")?;
                }
                f.write_char('}')
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_ordered_objects_and_escapes() {
        let j = Json::obj(vec![
            ("b", Json::Num(1.5)),
            ("a", Json::str("x\"y")),
            ("n", Json::Num(f64::NAN)),
            ("l", Json::nums([1.0, 2.0])),
            ("z", Json::Num(-0.0)),
        ]);
        assert_eq!(
            j.to_string(),
            r#"{"b": 1.5, "a": "x\"y", "n": null, "l": [1.0, 2.0], "z": 0.0}"#
        );
    }
}
