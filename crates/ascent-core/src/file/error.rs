//! A bad vehicle file, and where in the text it is.

use crate::check::truncate;
use std::fmt;

/// A bad vehicle file: where, and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoadError {
    /// 1-based line of the offending value, when known.
    pub line: Option<usize>,
    /// 1-based column of the offending value, when known.
    pub column: Option<usize>,
    /// The file key path of the offending value as the user wrote it
    /// (`stage[1].engines[0].isp_vac_s`, `aero.diameter_m`; 0-based indices), when known.
    pub field: Option<String>,
    /// The offending value as text (as written, cut by [`echo`]), when known.
    pub value: Option<String>,
    /// What is wrong, naming the table, field and value.
    pub message: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, "line {l}, column {c}: {}", self.message),
            _ => write!(f, "{}", self.message),
        }
    }
}

impl std::error::Error for LoadError {}

/// 1-based line and column (in characters) of byte offset `pos` in `text`.
pub fn line_col(text: &str, pos: usize) -> (usize, usize) {
    let mut pos = pos.min(text.len());
    while !text.is_char_boundary(pos) {
        pos -= 1;
    }
    let before = &text[..pos];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The parser's message, with the `key = value` it concerns when the line
/// has one (and that key and value, for [`LoadError`]). Echoed keys and
/// values are cut ([`echo`]).
pub(super) fn parse_message(text: &str, e: &toml::de::Error) -> (String, Option<String>, Option<String>) {
    let msg = e
        .message()
        .trim()
        .replace("expected f64", "expected a number")
        .replace("expected i64", "expected a whole number");
    // The parser quotes names in backticks (`unknown field `…``): cut long ones.
    let msg: String = msg
        .split('`')
        .enumerate()
        .map(|(i, part)| if i % 2 == 1 { truncate(part) } else { part.to_string() })
        .collect::<Vec<_>>()
        .join("`");
    let Some(span) = e.span() else {
        return (msg, None, None);
    };
    let mut pos = span.start.min(text.len());
    while !text.is_char_boundary(pos) {
        pos -= 1;
    }
    let start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line = text[start..end].trim();
    match line.split_once('=') {
        Some((key, value)) if !key.trim().is_empty() && !key.contains('[') && !key.contains('{') => {
            let key = truncate(key.trim());
            let value = truncate(value.trim());
            (format!("{key} = {value}: {msg}"), Some(key), Some(value))
        }
        _ => (msg, None, None),
    }
}
