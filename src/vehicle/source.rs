//! The text being read, with `--set` overrides written into it, and the way
//! back from a byte position in that text to the file's own line or to the
//! override that wrote it.
//!
//! An override replaces the text of an existing value, or inserts a
//! `key = value` line right after its table's header (a dotted key at the top
//! of the file for a table that does not exist), or `key = value` inside an
//! inline table. Every edit keeps a per-line map to the original line
//! numbers and records the bytes it wrote, so the file's own lines stay right
//! and an error in written text names the `--set` key.

use super::{Location, Override, VehicleError};
use std::cell::OnceCell;
use std::collections::HashMap;
use std::ops::Range;
use toml_edit::{ImDocument, Item, Table, Value};

pub(crate) struct Source {
    pub text: String,
    origin: String,
    /// Per line of `text`: the 1-based line of the file it comes from.
    lines: Vec<Option<usize>>,
    /// Byte ranges of `text` written by an override, with its key.
    regions: Vec<(Range<usize>, String)>,
    /// The spans of `text` by TOML path, built on the first error that
    /// needs one: a file that reads without error never pays for it (a
    /// path string per value of a 10,000-point torque curve).
    index: OnceCell<Index>,
}

impl Source {
    pub fn new(text: String, origin: &str) -> Source {
        let n = text.bytes().filter(|&b| b == b'\n').count() + 1;
        Source {
            text,
            origin: origin.to_string(),
            lines: (1..=n).map(Some).collect(),
            regions: Vec::new(),
            index: OnceCell::new(),
        }
    }

    /// 0-based line index of byte `pos`.
    fn line_index(&self, pos: usize) -> usize {
        let pos = pos.min(self.text.len());
        self.text.as_bytes()[..pos]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
    }

    /// Where byte `pos` of `text` is, for messages; `None` = the file as a
    /// whole.
    pub fn location(&self, pos: Option<usize>) -> Location {
        let mut at = Location {
            origin: self.origin.clone(),
            line: None,
            set_key: None,
        };
        let Some(pos) = pos else { return at };
        let written = self
            .regions
            .iter()
            .filter(|(r, _)| r.start <= pos && pos < r.end)
            .min_by_key(|(r, _)| r.end - r.start);
        match written {
            Some((_, key)) => at.set_key = Some(key.clone()),
            None => at.line = self.lines.get(self.line_index(pos)).copied().flatten(),
        }
        at
    }

    /// The spans of `text` by TOML path (`text` must be TOML: it is parsed
    /// again, which only the error path does).
    pub fn index(&self) -> &Index {
        self.index
            .get_or_init(|| match ImDocument::parse(self.text.as_str()) {
                Ok(doc) => Index::build(&doc),
                Err(_) => Index::default(),
            })
    }

    /// Parses `text` as TOML, keeping the spans.
    pub fn document(&self) -> Result<ImDocument<String>, VehicleError> {
        ImDocument::parse(self.text.clone()).map_err(|e| VehicleError::NotToml {
            at: self.location(e.span().map(|s| s.start)),
            message: e.message().trim().trim_end_matches('.').to_string(),
        })
    }

    /// Replaces `range` of `text` by `new`, marking `new[written]` as written
    /// by the override `key`.
    fn splice(&mut self, range: Range<usize>, new: &str, written: Range<usize>, key: &str) {
        let (la, lb) = (self.line_index(range.start), self.line_index(range.end));
        let line_start = self.text[..range.start].rfind('\n').map_or(0, |i| i + 1);
        let n = new.bytes().filter(|&b| b == b'\n').count();
        let mut lines = self.lines[..la].to_vec();
        if n == 0 {
            // One line: the file's text before the edit, if any, names it.
            lines.push(if line_start < range.start {
                self.lines[la]
            } else {
                self.lines[lb]
            });
        } else {
            lines.push(self.lines[la]);
            lines.extend(std::iter::repeat_n(None, n - 1));
            lines.push(self.lines[lb]);
        }
        lines.extend_from_slice(&self.lines[lb + 1..]);
        self.lines = lines;

        let delta = new.len() as isize - range.len() as isize;
        let shift = |x: usize| (x as isize + delta) as usize;
        let mut regions = Vec::new();
        for (r, k) in self.regions.drain(..) {
            if r.start >= range.start
                && r.end <= range.end
                && !(range.is_empty() && r.start == range.start)
            {
                continue; // overwritten
            } else if r.start < range.start && range.end <= r.end {
                regions.push((r.start..shift(r.end), k)); // edited inside
            } else if r.end <= range.start {
                regions.push((r, k));
            } else if r.start >= range.end {
                regions.push((shift(r.start)..shift(r.end), k));
            }
        }
        regions.push((
            range.start + written.start..range.start + written.end,
            key.to_string(),
        ));
        self.regions = regions;
        self.text.replace_range(range, new);
        self.index = OnceCell::new();
    }

    /// Writes one override into `text`; `doc` is `text` parsed.
    pub fn apply(&mut self, ov: &Override, doc: &ImDocument<String>) -> Result<(), VehicleError> {
        let fail = |message: String| VehicleError::Invalid {
            at: Location {
                origin: self.origin.clone(),
                line: None,
                set_key: Some(ov.key.clone()),
            },
            path: ov.key.clone(),
            message,
        };
        let value = value_text(&ov.value);
        let segs: Vec<&str> = ov.key.split('.').collect();

        enum Node<'a> {
            Table(&'a Table),
            Value(&'a Value),
        }
        // The innermost table written with a `[header]` (or the root): new
        // keys go as dotted keys right after its header line.
        let mut anchor: (usize, Option<Range<usize>>) = (0, None);
        let mut node = Node::Table(doc.as_table());
        let mut edit: Option<(Range<usize>, String, Range<usize>)> = None;
        for (i, seg) in segs.iter().enumerate() {
            match node {
                Node::Table(t) => {
                    if i > 0 && !t.is_dotted() && !t.is_implicit() && t.span().is_some() {
                        anchor = (i, t.span());
                    }
                    match t.get(seg) {
                        Some(Item::Value(v)) => node = Node::Value(v),
                        Some(Item::Table(t2)) => node = Node::Table(t2),
                        Some(Item::ArrayOfTables(_)) => {
                            return Err(fail(format!(
                                "{} is an array of tables; no key in it can be set",
                                segs[..=i].join(".")
                            )))
                        }
                        Some(Item::None) | None => {
                            let line = format!("{} = {}", segs[anchor.0..].join("."), value);
                            let at = match &anchor.1 {
                                None => 0,
                                Some(header) => match self.text[header.start..].find('\n') {
                                    Some(nl) => header.start + nl + 1,
                                    None => self.text.len(),
                                },
                            };
                            let (new, written) =
                                if at == self.text.len() && !self.text.ends_with('\n') && at > 0 {
                                    (format!("\n{line}\n"), 1..1 + line.len())
                                } else {
                                    (format!("{line}\n"), 0..line.len())
                                };
                            edit = Some((at..at, new, written));
                            break;
                        }
                    }
                }
                Node::Value(Value::InlineTable(it)) => match it.get(seg) {
                    Some(v) => node = Node::Value(v),
                    None => {
                        let span = it
                            .span()
                            .ok_or_else(|| fail("cannot locate the inline table".into()))?;
                        let close = span.end.saturating_sub(1);
                        if self.text.as_bytes().get(close) != Some(&b'}') {
                            return Err(fail("cannot locate the end of the inline table".into()));
                        }
                        let pair = format!("{} = {}", segs[i..].join("."), value);
                        let (new, written) = if it.is_empty() {
                            (pair.clone(), 0..pair.len())
                        } else {
                            (format!(", {pair}"), 2..2 + pair.len())
                        };
                        edit = Some((close..close, new, written));
                        break;
                    }
                },
                Node::Value(v) => {
                    return Err(fail(format!(
                        "{} is {}, not a table, so it has no key {}",
                        segs[..i].join("."),
                        value_kind(v),
                        seg
                    )))
                }
            }
        }
        let (range, new, written) = match edit {
            Some(e) => e,
            None => match node {
                Node::Value(v) => {
                    let span = v
                        .span()
                        .ok_or_else(|| fail("cannot locate the value".into()))?;
                    (span, value.clone(), 0..value.len())
                }
                Node::Table(_) => {
                    return Err(fail(format!(
                        "{} is a table; set one of its keys, such as {}.KEY",
                        ov.key, ov.key
                    )))
                }
            },
        };
        self.splice(range, &new, written, &ov.key);
        Ok(())
    }
}

/// An override's value as TOML text: itself if it is a TOML value, else a
/// TOML string of it (`1650kg` → `"1650kg"`).
fn value_text(raw: &str) -> String {
    match raw.parse::<Value>() {
        Ok(v) => v.to_string().trim().to_string(),
        Err(_) => Value::from(raw).to_string().trim().to_string(),
    }
}

fn value_kind(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) | Value::Float(_) => "a number",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date-time",
        Value::Array(_) => "an array",
        Value::InlineTable(_) => "a table",
    }
}

/// The byte span of every key, value and table of a document by its TOML
/// path (`body.mass`, array elements as `engine.torque_curve[2]`).
#[derive(Default)]
pub(crate) struct Index {
    by_path: HashMap<String, Range<usize>>,
    all: Vec<(Range<usize>, String)>,
}

impl Index {
    fn build<S: AsRef<str>>(doc: &ImDocument<S>) -> Index {
        let mut ix = Index {
            by_path: HashMap::new(),
            all: Vec::new(),
        };
        ix.table(doc.as_table(), "");
        ix
    }

    fn record(&mut self, span: Option<Range<usize>>, path: &str) {
        if let Some(s) = span {
            self.by_path
                .entry(path.to_string())
                .or_insert_with(|| s.clone());
            self.all.push((s, path.to_string()));
        }
    }

    fn table(&mut self, t: &Table, prefix: &str) {
        for (k, item) in t.iter() {
            let path = join(prefix, k);
            let key_span = t.key(k).and_then(|key| key.span());
            match item {
                Item::Value(v) => self.value(v, &path),
                Item::Table(sub) => {
                    self.record(sub.span(), &path);
                    self.table(sub, &path);
                }
                Item::ArrayOfTables(a) => {
                    for (i, sub) in a.iter().enumerate() {
                        let p = format!("{path}[{i}]");
                        self.record(sub.span(), &p);
                        self.table(sub, &p);
                    }
                }
                Item::None => {}
            }
            self.record(key_span, &path);
        }
    }

    fn value(&mut self, v: &Value, path: &str) {
        self.record(v.span(), path);
        match v {
            Value::Array(a) => {
                for (i, e) in a.iter().enumerate() {
                    self.value(e, &format!("{path}[{i}]"));
                }
            }
            Value::InlineTable(it) => {
                for (k, e) in it.iter() {
                    let p = join(path, k);
                    self.value(e, &p);
                    self.record(it.key(k).and_then(|key| key.span()), &p);
                }
            }
            _ => {}
        }
    }

    /// Span of the value at `path`, or of the nearest enclosing one found.
    pub fn span(&self, path: &str) -> Option<Range<usize>> {
        let mut p = path;
        loop {
            if let Some(s) = self.by_path.get(p) {
                return Some(s.clone());
            }
            let cut = p.rfind(['.', '['])?;
            p = &p[..cut];
        }
    }

    /// The path of the smallest key, value or table around byte `pos`.
    pub fn path_at(&self, pos: usize) -> Option<&str> {
        self.all
            .iter()
            .filter(|(r, _)| r.start <= pos && pos < r.end.max(r.start + 1))
            .min_by_key(|(r, _)| r.end - r.start)
            .map(|(_, p)| p.as_str())
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}
