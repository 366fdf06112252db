//! Where keys sit in the TOML text: key path <-> byte span <-> line number.
//!
//! toml's span-preserving document tree ([`toml::de::DeTable`]) is flattened into one
//! entry per key and array element, named by the same dotted path the error messages
//! use (`spalls.events[1].kill[0].layer`).

use std::collections::HashMap;
use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// One key or array element of the document.
#[derive(Debug, Clone)]
struct Entry {
    path: String,
    /// Span of the key itself (None for array elements).
    key_span: Option<Range<usize>>,
    /// Span of the value (for a `[table]` only its header).
    value_span: Range<usize>,
}

/// Key paths of a parsed document with their spans.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpanIndex {
    entries: Vec<Entry>,
    by_path: HashMap<String, usize>,
}

impl SpanIndex {
    /// Index a parsed document.
    pub(crate) fn new(doc: &DeTable<'_>) -> Self {
        let mut index = SpanIndex::default();
        index.add_table("", doc);
        index
    }

    fn add_table(&mut self, prefix: &str, table: &DeTable<'_>) {
        for (key, value) in table.iter() {
            let path = if prefix.is_empty() {
                key.get_ref().to_string()
            } else {
                format!("{prefix}.{}", key.get_ref())
            };
            self.push(path.clone(), Some(key.span()), value.span());
            self.add_value(&path, value);
        }
    }

    fn add_value(&mut self, path: &str, value: &Spanned<DeValue<'_>>) {
        match value.get_ref() {
            DeValue::Table(t) => self.add_table(path, t),
            DeValue::Array(a) => {
                for (i, item) in a.iter().enumerate() {
                    let p = format!("{path}[{i}]");
                    self.push(p.clone(), None, item.span());
                    self.add_value(&p, item);
                }
            }
            _ => {}
        }
    }

    fn push(&mut self, path: String, key_span: Option<Range<usize>>, value_span: Range<usize>) {
        self.by_path.insert(path.clone(), self.entries.len());
        self.entries.push(Entry {
            path,
            key_span,
            value_span,
        });
    }

    /// Byte offset of the value at `path`, or of the nearest enclosing key that exists
    /// (a missing key is reported at its table's header).
    pub(crate) fn offset_of(&self, path: &str) -> Option<usize> {
        let mut p = path;
        loop {
            if let Some(&i) = self.by_path.get(p) {
                let e = &self.entries[i];
                return Some(e.value_span.start);
            }
            p = parent(p)?;
        }
    }

    /// The most specific key path whose key or value span holds byte `offset`.
    pub(crate) fn path_at(&self, offset: usize) -> Option<&str> {
        let mut best: Option<(usize, &str)> = None;
        for e in &self.entries {
            for span in e.key_span.iter().chain(std::iter::once(&e.value_span)) {
                if contains(span, offset) {
                    let width = span.end.saturating_sub(span.start);
                    if best.is_none_or(|(w, _)| width < w) {
                        best = Some((width, e.path.as_str()));
                    }
                }
            }
        }
        best.map(|(_, p)| p)
    }
}

fn contains(span: &Range<usize>, offset: usize) -> bool {
    if span.start == span.end {
        offset == span.start
    } else {
        span.start <= offset && offset < span.end
    }
}

/// The parent of a key path: `a.b[2]` -> `a.b`, `a.b` -> `a`, `a` -> None.
pub(crate) fn parent(path: &str) -> Option<&str> {
    if path.is_empty() {
        return None;
    }
    let cut = path.rfind(['.', '[']).unwrap_or(0);
    Some(&path[..cut])
}

/// 1-based line of byte `offset` in `text` (offsets past the end give the last line).
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "name = 'x'\n[a]\nx = 1\nc = [[0, 1], [2, 3]]\n\n[b]\nev = [{ t = 1, k = [{ set = 'M1' }] }]\n";

    fn index() -> SpanIndex {
        let doc = DeTable::parse(DOC).expect("valid toml");
        SpanIndex::new(doc.get_ref())
    }

    #[test]
    fn paths_map_to_their_lines() {
        let idx = index();
        let line = |p: &str| idx.offset_of(p).map(|o| line_of(DOC, o));
        assert_eq!(line("name"), Some(1));
        assert_eq!(line("a"), Some(2));
        assert_eq!(line("a.x"), Some(3));
        assert_eq!(line("a.c[1]"), Some(4));
        assert_eq!(line("b.ev[0].k[0].set"), Some(7));
        // A missing key is placed at its table header.
        assert_eq!(line("a.missing"), Some(2));
        assert_eq!(line("nothing.at.all"), None);
    }

    #[test]
    fn offsets_map_back_to_the_innermost_path() {
        let idx = index();
        let at = |needle: &str| idx.path_at(DOC.find(needle).expect("needle in doc"));
        assert_eq!(at("set"), Some("b.ev[0].k[0].set"));
        assert_eq!(at("'M1'"), Some("b.ev[0].k[0].set"));
        assert_eq!(at("[2, 3]"), Some("a.c[1]"));
        assert_eq!(at("x ="), Some("a.x"));
    }

    #[test]
    fn parents_and_lines() {
        assert_eq!(parent("a.b[2]"), Some("a.b"));
        assert_eq!(parent("a.b"), Some("a"));
        assert_eq!(parent("a"), Some(""));
        assert_eq!(parent(""), None);
        assert_eq!(line_of("a\nb\nc", 4), 3);
        assert_eq!(line_of("a\nb", 999), 2);
    }
}
