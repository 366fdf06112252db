//! Scenario errors: one line each, naming the source, the line, the key path and the fix.

use std::fmt;

/// What class of problem a [`ScenarioError`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The scenario file could not be read.
    Io,
    /// The text is not valid TOML (bad syntax, duplicate key, ...).
    Syntax,
    /// A key that the schema does not know (a typo, or a key of another table).
    UnknownKey,
    /// A required key or table is absent.
    MissingKey,
    /// A value of the wrong TOML type (a string where a number is expected, ...).
    WrongType,
    /// A value of the right type that is out of range, non-physical or inconsistent.
    InvalidValue,
}

/// A scenario that cannot be used, as one line:
/// `<source> line <n>: <key> = <value>: <what is expected>`.
///
/// `key` is the dotted key path with array indices (`spalls.events[1].kill[0].layer`);
/// it is empty only for syntax and I/O errors that concern no particular key.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// The file name (or other label) the scenario text came from.
    pub source_name: String,
    /// 1-based line of the offending key or value, when known.
    pub line: Option<usize>,
    /// Dotted key path of the offending key (empty when none applies).
    pub key: String,
    /// The offending value as written (numbers formatted compactly), when it helps.
    pub value: Option<String>,
    /// Class of the problem.
    pub kind: ErrorKind,
    /// What is wrong and what to change; a single line.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", one_line(&self.source_name))?;
        if let Some(line) = self.line {
            write!(f, " line {line}")?;
        }
        write!(f, ": ")?;
        if !self.key.is_empty() {
            write!(f, "{}", one_line(&self.key))?;
            if let Some(v) = &self.value {
                write!(f, " = {}", one_line(v))?;
            }
            write!(f, ": ")?;
        }
        write!(f, "{}", one_line(&self.message))
    }
}

impl std::error::Error for ScenarioError {}

/// Collapse any line breaks so a message always stays on one line.
pub(crate) fn one_line(s: &str) -> String {
    if s.contains(['\n', '\r']) {
        s.split(['\n', '\r'])
            .map(str::trim)
            .filter(|p| !p.is_empty())
            .collect::<Vec<_>>()
            .join(" ")
    } else {
        s.to_string()
    }
}

/// Format a number compactly for messages: `-900`, `0.04`, `9e9`, `2.5e-6`.
pub(crate) fn fmt_num(x: f64) -> String {
    if x.is_nan() {
        return "nan".to_string();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Format a list of numbers as a TOML array: `[1, 0, 0]`.
pub(crate) fn fmt_list(xs: &[f64]) -> String {
    let parts: Vec<String> = xs.iter().map(|&x| fmt_num(x)).collect();
    format!("[{}]", parts.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_is_one_line_with_key_value_and_line() {
        let e = ScenarioError {
            source_name: "scenarios/x.toml".into(),
            line: Some(12),
            key: "ice_material.density".into(),
            value: Some(fmt_num(-900.0)),
            kind: ErrorKind::InvalidValue,
            message: "must be > 0 (kg/m3)\nsecond line".into(),
        };
        let s = e.to_string();
        assert_eq!(
            s,
            "scenarios/x.toml line 12: ice_material.density = -900: must be > 0 (kg/m3) second line"
        );
    }

    #[test]
    fn numbers_are_compact() {
        assert_eq!(fmt_num(9.0e9), "9e9");
        assert_eq!(fmt_num(0.04), "0.04");
        assert_eq!(fmt_num(-900.0), "-900");
        assert_eq!(fmt_num(2.5e-6), "2.5e-6");
        assert_eq!(fmt_num(f64::NAN), "nan");
        assert_eq!(fmt_list(&[-1.0, 0.0, 0.0]), "[-1, 0, 0]");
    }
}
