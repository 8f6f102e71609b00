//! Byte spans, diagnostics and their `file:line:col` rendering.
//!
//! Spans are byte offsets into the source text. Lines are 1-based; columns are 1-based and
//! counted in characters (not bytes), so a caret lands under the right character of a line
//! that contains `θ` or `×`.

use std::fmt;

/// A half-open range of byte offsets `start..end` into the source text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Span {
    /// The offset of the first byte.
    pub start: usize,
    /// The offset one past the last byte.
    pub end: usize,
}

impl Span {
    /// The span `start..end`.
    pub fn new(start: usize, end: usize) -> Span {
        Span { start, end }
    }

    /// The empty span at `offset`, used for "something is missing here".
    pub fn point(offset: usize) -> Span {
        Span {
            start: offset,
            end: offset,
        }
    }

    /// The smallest span that covers both `self` and `other`.
    pub fn to(self, other: Span) -> Span {
        Span {
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }

    /// The length in bytes.
    pub fn len(self) -> usize {
        self.end.saturating_sub(self.start)
    }

    /// Whether the span covers no bytes.
    pub fn is_empty(self) -> bool {
        self.len() == 0
    }
}

impl fmt::Display for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}..{}", self.start, self.end)
    }
}

/// A message about a span of the source: a syntax error or, later in the pipeline, a type
/// error. Messages are lowercase and have no final period.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// The offending text.
    pub span: Span,
    /// What is wrong, and where possible how to fix it.
    pub message: String,
}

impl Diagnostic {
    /// A diagnostic with the given span and message.
    pub fn new(span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            span,
            message: message.into(),
        }
    }
}

/// A 1-based line and a 1-based column counted in characters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LineCol {
    /// The line number, starting at 1.
    pub line: usize,
    /// The column, starting at 1, counted in characters.
    pub col: usize,
}

/// Turns byte offsets of one source text into lines and columns.
#[derive(Clone, Debug)]
pub struct SourceMap<'a> {
    src: &'a str,
    line_starts: Vec<usize>,
}

impl<'a> SourceMap<'a> {
    /// Indexes the line starts of `src`.
    pub fn new(src: &'a str) -> SourceMap<'a> {
        let mut line_starts = vec![0];
        for (i, b) in src.bytes().enumerate() {
            if b == b'\n' {
                line_starts.push(i + 1);
            }
        }
        SourceMap { src, line_starts }
    }

    /// The source text.
    pub fn src(&self) -> &'a str {
        self.src
    }

    /// The number of lines (a text without a final newline still has its last line).
    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }

    /// Clamps `offset` into the text and down to a character boundary.
    fn clamp(&self, offset: usize) -> usize {
        let mut o = offset.min(self.src.len());
        while o > 0 && !self.src.is_char_boundary(o) {
            o -= 1;
        }
        o
    }

    /// The 0-based index of the line that contains `offset`.
    fn line_index(&self, offset: usize) -> usize {
        match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        }
    }

    /// The line and column of a byte offset (offsets past the end map to the end).
    pub fn line_col(&self, offset: usize) -> LineCol {
        let o = self.clamp(offset);
        let li = self.line_index(o);
        let start = self.line_starts.get(li).copied().unwrap_or(0);
        let col = self.src.get(start..o).map_or(0, |s| s.chars().count()) + 1;
        LineCol { line: li + 1, col }
    }

    /// The byte range of a 1-based line, without its line terminator (`\n` or `\r\n`).
    pub fn line_span(&self, line: usize) -> Span {
        let li = line.saturating_sub(1);
        let Some(&start) = self.line_starts.get(li) else {
            return Span::point(self.src.len());
        };
        let mut end = self
            .line_starts
            .get(li + 1)
            .map_or(self.src.len(), |&next| next.saturating_sub(1));
        if end > start && self.src.as_bytes().get(end - 1) == Some(&b'\r') {
            end -= 1;
        }
        Span::new(start, end)
    }

    /// The text of a 1-based line, without its line terminator.
    pub fn line_text(&self, line: usize) -> &'a str {
        let s = self.line_span(line);
        self.src.get(s.start..s.end).unwrap_or("")
    }
}

/// A part of a [`Message`]: words, or a reference to lines of the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Part {
    /// Words (which may quote the file in backticks).
    Text(String),
    /// A line: `line 12`.
    Line(usize),
    /// Lines, ascending and each once: `line 16`, `lines 14 and 16`, `lines 3, 5 and 9`
    /// (`no line` when there are none).
    Lines(Vec<usize>),
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Part::Text(t) => f.write_str(t),
            Part::Line(l) => write!(f, "line {l}"),
            Part::Lines(ls) => match ls.as_slice() {
                [] => f.write_str("no line"),
                [one] => write!(f, "line {one}"),
                [init @ .., last] => {
                    f.write_str("lines ")?;
                    for (i, l) in init.iter().enumerate() {
                        if i > 0 {
                            f.write_str(", ")?;
                        }
                        write!(f, "{l}")?;
                    }
                    write!(f, " and {last}")
                }
            },
        }
    }
}

/// A message of the checker whose references to lines are data: a sequence of [`Part`]s, and
/// the text they make (its `Display`, which the reports print). A message's lines can be
/// moved ([`Message::map_lines`]) without reading its words.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Message {
    parts: Vec<Part>,
    text: String,
}

impl Message {
    /// The empty message.
    pub fn new() -> Message {
        Message::default()
    }

    /// The message of words `t`, which cite no line.
    pub fn text(t: impl Into<String>) -> Message {
        Message::new().and(t.into())
    }

    /// The message followed by the words `t`.
    pub fn and(mut self, t: impl AsRef<str>) -> Message {
        self.push_str(t.as_ref());
        self
    }

    /// The message followed by a reference to `line`.
    pub fn line(self, line: usize) -> Message {
        self.part(Part::Line(line))
    }

    /// The message followed by a reference to `lines` (sorted, each once).
    pub fn lines(self, lines: &[usize]) -> Message {
        let mut ls = lines.to_vec();
        ls.sort_unstable();
        ls.dedup();
        self.part(Part::Lines(ls))
    }

    /// The message followed by the message `m`.
    pub fn then(mut self, m: &Message) -> Message {
        for p in &m.parts {
            self = self.part(p.clone());
        }
        self
    }

    /// The words `t` appended.
    pub fn push_str(&mut self, t: &str) {
        if t.is_empty() {
            return;
        }
        self.text.push_str(t);
        match self.parts.last_mut() {
            Some(Part::Text(last)) => last.push_str(t),
            _ => self.parts.push(Part::Text(t.to_string())),
        }
    }

    fn part(mut self, p: Part) -> Message {
        match p {
            Part::Text(t) => self.push_str(&t),
            p => {
                self.text.push_str(&p.to_string());
                self.parts.push(p);
            }
        }
        self
    }

    /// The parts.
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    /// The text.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The message with every line it cites sent through `f`; `None` if `f` gives `None`
    /// for one.
    pub fn map_lines(&self, mut f: impl FnMut(usize) -> Option<usize>) -> Option<Message> {
        let mut out = Message::new();
        for p in &self.parts {
            out = match p {
                Part::Text(t) => out.and(t),
                Part::Line(l) => out.line(f(*l)?),
                Part::Lines(ls) => {
                    let ls: Option<Vec<usize>> = ls.iter().map(|&l| f(l)).collect();
                    out.lines(&ls?)
                }
            };
        }
        Some(out)
    }
}

impl std::ops::Deref for Message {
    type Target = str;
    fn deref(&self) -> &str {
        &self.text
    }
}

impl fmt::Display for Message {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl From<String> for Message {
    fn from(t: String) -> Message {
        Message::text(t)
    }
}

impl From<&str> for Message {
    fn from(t: &str) -> Message {
        Message::text(t)
    }
}

impl PartialEq<str> for Message {
    fn eq(&self, other: &str) -> bool {
        self.text == other
    }
}

impl PartialEq<&str> for Message {
    fn eq(&self, other: &&str) -> bool {
        self.text == *other
    }
}

impl PartialEq<String> for Message {
    fn eq(&self, other: &String) -> bool {
        self.text == *other
    }
}

impl PartialEq<Message> for str {
    fn eq(&self, other: &Message) -> bool {
        self == other.text
    }
}

impl PartialEq<Message> for &str {
    fn eq(&self, other: &Message) -> bool {
        *self == other.text
    }
}

impl PartialEq<Message> for String {
    fn eq(&self, other: &Message) -> bool {
        *self == other.text
    }
}

impl serde::Serialize for Message {
    /// As its text.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.text)
    }
}

/// A diagnostic placed in its file, as the reports show it: the path, the line and column where
/// its span starts, the source line and the carets under the span. It is data; rendering it
/// (its [`Display`](fmt::Display)) gives three lines (no final newline):
///
/// ```text
/// FILE:LINE:COL: message
///   <the source line>
///   <spaces>^^^
/// ```
///
/// The carets cover the part of the span that lies on its first line, at least one caret.
/// Tabs before the span are kept as tabs so the caret stays aligned.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceDiagnostic {
    /// The path as given.
    pub path: String,
    /// Where the span starts.
    pub at: LineCol,
    /// What is wrong.
    pub message: Message,
    /// The text of the line [`SourceDiagnostic::at`] is on, without its line terminator.
    pub source: String,
    /// What stands before the carets: a space for each character of the line before the
    /// span, a tab for a tab.
    pub indent: String,
    /// How many carets: the characters of the span on its first line, at least 1.
    pub carets: usize,
}

impl SourceDiagnostic {
    /// The diagnostic `d` of the text `src` of the file `path`, placed.
    pub fn new(path: &str, src: &str, d: &Diagnostic) -> SourceDiagnostic {
        SourceDiagnostic::at(path, src, d.span, Message::text(d.message.clone()))
    }

    /// The diagnostic `message` at `span` of the text `src` of the file `path`, placed.
    pub fn at(path: &str, src: &str, span: Span, message: Message) -> SourceDiagnostic {
        let d = Diagnostic {
            span,
            message: String::new(),
        };
        let map = SourceMap::new(src);
        let lc = map.line_col(d.span.start);
        let line_span = map.line_span(lc.line);
        let start = map.clamp(d.span.start).max(line_span.start);
        let end = map.clamp(d.span.end).min(line_span.end).max(start);
        let before = src.get(line_span.start..start).unwrap_or("");
        let under = src.get(start..end).unwrap_or("");
        SourceDiagnostic {
            path: path.to_string(),
            at: lc,
            message,
            source: map.line_text(lc.line).to_string(),
            indent: before
                .chars()
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect(),
            carets: under.chars().count().max(1),
        }
    }

    /// The head line, `FILE:LINE:COL: message`.
    pub fn head(&self) -> String {
        format!(
            "{}:{}:{}: {}",
            self.path, self.at.line, self.at.col, self.message
        )
    }
}

impl fmt::Display for SourceDiagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}\n  {}\n  {}{}",
            self.head(),
            self.source,
            self.indent,
            "^".repeat(self.carets)
        )
    }
}

impl serde::Serialize for SourceDiagnostic {
    /// As its rendering.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Renders a diagnostic as [`SourceDiagnostic`] shows it.
pub fn render_diagnostic(path: &str, src: &str, d: &Diagnostic) -> String {
    SourceDiagnostic::new(path, src, d).to_string()
}
