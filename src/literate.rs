//! Literate proof documents: Markdown files whose ```` ```quatlab ```` blocks are a proof.
//!
//! A Markdown file is a proof document when it has at least one fenced code block whose info
//! string starts with the word `quatlab` ([`is_proof_document`]). [`parse`] reads
//! one with `pulldown-cmark` (CommonMark with tables and `$…$` math) and produces:
//!
//! - the **proof text** ([`Document::proof`]): the `.md` byte for byte, with every byte that
//!   is not the content of a `quatlab` block replaced by a space (line breaks are kept). The
//!   fence lines, the prose and the markers of an enclosing block quote or list are blanked,
//!   so the blocks in order read as one proof file whose lines, columns and byte offsets are
//!   those of the `.md` file;
//! - the **document model** ([`Document::blocks`]): the prose as a small owned tree of
//!   [`Block`]s and [`Inline`]s, with each `quatlab` block in its place as a
//!   [`Block::Proof`] (its line range), so a handout can interleave the prose with the
//!   checked steps of each block;
//! - the **title** (the first top-level `# heading`) and the **source** (a paragraph right
//!   after it that starts with `source:`);
//! - the **syntax errors of prose math** ([`Document::errors`]): every `$EXPR$` and
//!   `$$EXPR$$` is parsed as an expression (or a chain of relations such as `|u| = 1`) of the
//!   proof language with [`crate::lang::parse_formula`]; names need not be declared and
//!   nothing is checked.
//!
//! Choices where Markdown allows several readings:
//!
//! - A fence may be written with backticks or tildes, indented by up to three spaces, and may
//!   stand inside a block quote or a list item; such a block counts, and its content lines are
//!   the lines CommonMark gives it (the quote markers and the indentation are blanked). A code
//!   block indented by four spaces has no info string and is prose. A fence that is never
//!   closed runs to the end of its container, as in CommonMark. A block inside an HTML comment
//!   is not a block.
//! - The info string's first word must be exactly `quatlab` (```` ```quatlab {.numbered} ````
//!   counts; ```` ```Quatlab ```` and ```` ```quatlab-example ```` do not).
//! - The blocks read as one file even across the prose between them, so a claim's chain may
//!   go on in the next block.
//! - A Markdown heading starts a section (the headings of the outermost level after the
//!   title; deeper headings are parts of it), and so does `section:` in a block; a `section:`
//!   line that comes before any other statement after a heading starts that heading's section.
//! - Math follows `pulldown-cmark`: a `$` opens math only before a non-space and closes it
//!   only after one (so `$5 and $6` is text: the second `$` follows a space); a literal
//!   dollar is written `\$`. A `#` inside math is an error rather than the start of a comment.
//! - Headings, lists and block quotes nested more than [`MAX_NESTING`] deep are flattened into
//!   the deepest container kept, so no input can exhaust the stack.
//!
//! ```
//! use quatlab::literate::{Block, Document};
//!
//! let md = "# Conjugates\n\nThe conjugate reverses $p q$:\n\n```quatlab\nquaternion p, q\nclaim (p q)* = q* p*\n```\n";
//! let doc = Document::parse(md);
//! assert_eq!(doc.title.as_ref().map(|t| t.text.as_str()), Some("Conjugates"));
//! assert_eq!(doc.proof.lines().nth(5), Some("quaternion p, q"));
//! assert!(doc.proof.lines().nth(4).is_some_and(|l| l.trim().is_empty()));
//! assert!(matches!(doc.blocks.last(), Some(Block::Proof(b)) if b.start_line == 5));
//! assert!(doc.errors.is_empty());
//! ```

use crate::lang::{parse_formula, Diagnostic, Formula, Span};
use pulldown_cmark::{
    Alignment, CodeBlockKind, CowStr, Event, HeadingLevel, Options, Parser, Tag, TagEnd,
};
use std::ops::Range;

/// The info string (its first word) that marks a block of proof.
pub const INFO: &str = "quatlab";

/// The deepest nesting of containers (block quotes, lists, emphasis, links…) kept in the
/// document model; deeper containers are flattened into the deepest one kept.
pub const MAX_NESTING: usize = 64;

/// The Markdown extensions a proof document is read with: tables and math.
fn markdown_options() -> Options {
    Options::ENABLE_TABLES | Options::ENABLE_MATH
}

/// Whether an info string marks a block of proof.
fn is_quatlab_info(info: &str) -> bool {
    info.split_whitespace().next() == Some(INFO)
}

/// Whether a Markdown text is a proof document: it has at least one fenced code block whose
/// info string starts with `quatlab`. A text without the word `quatlab` is rejected without
/// being parsed, so that a directory full of other Markdown costs almost nothing.
pub fn is_proof_document(src: &str) -> bool {
    if !src.contains(INFO) {
        return false;
    }
    Parser::new_ext(src, markdown_options()).any(|ev| {
        matches!(ev, Event::Start(Tag::CodeBlock(CodeBlockKind::Fenced(info))) if is_quatlab_info(&info))
    })
}

/// Whether a file on disk is a proof document (an unreadable or non-UTF-8 file is not).
pub fn is_proof_document_file(path: &std::path::Path) -> bool {
    std::fs::read(path)
        .ok()
        .and_then(|bytes| String::from_utf8(bytes).ok())
        .is_some_and(|s| is_proof_document(&s))
}

/// Whether a path names a Markdown file (by its `.md` extension).
pub fn is_markdown_path(path: &std::path::Path) -> bool {
    path.extension().is_some_and(|e| e == "md")
}

/// Reads a Markdown text into its proof text and its prose model: [`Document::parse`]. The
/// reader checks nothing: the driver hands the proof text to the checker.
pub fn parse(src: &str) -> Document {
    Document::parse(src)
}

/// A parsed literate document.
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    /// The proof text: the `.md` with everything but the content of `quatlab` blocks blanked
    /// to spaces, byte for byte, so lines, columns and offsets are the `.md` file's.
    pub proof: String,
    /// The number of `quatlab` blocks.
    pub proof_blocks: usize,
    /// The first top-level `# heading`.
    pub title: Option<Title>,
    /// The text of a `source:` line right after the title (without `source:`).
    pub source: Option<String>,
    /// The document's blocks in order, without the title heading and its `source:` line.
    pub blocks: Vec<Block>,
    /// The syntax errors of prose math, in order; spans are byte offsets into the `.md`.
    pub errors: Vec<Diagnostic>,
    /// The headings that start sections, as `(line, plain text)`: the top-level headings of
    /// the outermost level used after the title (deeper headings are parts of a section).
    pub sections: Vec<(usize, String)>,
}

/// The document's title: the first top-level `# heading`.
#[derive(Clone, Debug, PartialEq)]
pub struct Title {
    /// The heading's content, which may hold math.
    pub content: Vec<Inline>,
    /// The content as plain text (math as written, without the dollars).
    pub text: String,
    /// The heading's line.
    pub line: usize,
}

/// A `quatlab` block: where it stands in the `.md`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProofBlock {
    /// The line of the opening fence.
    pub start_line: usize,
    /// The line of the closing fence (for a fence never closed, the last line of the block).
    pub end_line: usize,
    /// The lines of its content, first to last (empty for an empty block).
    pub lines: Range<usize>,
    /// The content as CommonMark gives it (quote markers and fence indentation removed).
    pub text: String,
}

impl ProofBlock {
    /// Whether a line of the `.md` lies in this block (fences included), for example the
    /// line of a checked step.
    pub fn contains_line(&self, line: usize) -> bool {
        (self.start_line..=self.end_line).contains(&line)
    }
}

/// The alignment of a table column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// No alignment given.
    None,
    /// `:---`.
    Left,
    /// `:---:`.
    Center,
    /// `---:`.
    Right,
}

/// A block of the document.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// A heading of level 1 to 6.
    Heading {
        /// 1 for `#`, 2 for `##`, …
        level: u8,
        /// Its content.
        content: Vec<Inline>,
        /// Its line.
        line: usize,
    },
    /// A paragraph (also the text of a tight list item).
    Paragraph {
        /// Its content.
        content: Vec<Inline>,
        /// Its first line.
        line: usize,
    },
    /// A paragraph that is a single `$$EXPR$$`: displayed math.
    DisplayMath(Math),
    /// A bulleted or numbered list.
    List {
        /// The first number of a numbered list; `None` for a bulleted one.
        start: Option<u64>,
        /// Whether no item holds a paragraph of its own (items are single lines of text).
        tight: bool,
        /// Each item's blocks.
        items: Vec<Vec<Block>>,
        /// Its first line.
        line: usize,
    },
    /// A block quote.
    Quote {
        /// Its blocks.
        blocks: Vec<Block>,
        /// Its first line.
        line: usize,
    },
    /// A table.
    Table {
        /// Each column's alignment.
        align: Vec<Align>,
        /// The header cells.
        head: Vec<Vec<Inline>>,
        /// The body rows' cells.
        rows: Vec<Vec<Vec<Inline>>>,
        /// Its first line.
        line: usize,
    },
    /// A code block that is not proof.
    Code {
        /// Its info string (empty for an indented block).
        info: String,
        /// Its text.
        text: String,
        /// Its first line.
        line: usize,
    },
    /// Raw HTML (an HTML block, a comment).
    Html {
        /// The HTML.
        html: String,
        /// Its first line.
        line: usize,
    },
    /// A thematic break (`---`).
    Rule {
        /// Its line.
        line: usize,
    },
    /// A `quatlab` block.
    Proof(ProofBlock),
}

/// Inline content of a block.
#[derive(Clone, Debug, PartialEq)]
pub enum Inline {
    /// Text.
    Text(String),
    /// A code span.
    Code(String),
    /// `*emphasis*`.
    Emphasis(Vec<Inline>),
    /// `**strong**`.
    Strong(Vec<Inline>),
    /// A link.
    Link {
        /// Where it points.
        url: String,
        /// Its title (often empty).
        title: String,
        /// Its text.
        content: Vec<Inline>,
    },
    /// An image.
    Image {
        /// Its address.
        url: String,
        /// Its title (often empty).
        title: String,
        /// Its alternative text.
        alt: Vec<Inline>,
    },
    /// `$EXPR$`, or a `$$EXPR$$` within a line of text.
    Math(Math),
    /// A line break within a paragraph.
    SoftBreak,
    /// A hard line break (two spaces or `\` at the end of a line).
    HardBreak,
    /// Inline HTML.
    Html(String),
}

/// Prose math: `$EXPR$` or `$$EXPR$$`.
#[derive(Clone, Debug, PartialEq)]
pub struct Math {
    /// The text between the dollars, as CommonMark gives it.
    pub text: String,
    /// Whether it was written `$$…$$`.
    pub display: bool,
    /// The whole `$…$` in the `.md`, in bytes.
    pub span: Span,
    /// The line it starts on.
    pub line: usize,
    /// The parsed formula; `None` when it has a syntax error (in [`Document::errors`]).
    pub formula: Option<Formula>,
    /// The formulas after arrows (`x → y → z`), each with its arrow as it is typeset (`→`,
    /// `↦`, `⇒`); the formula before the first arrow is `formula`.
    pub arrows: Vec<(&'static str, Formula)>,
}

/// The plain text of some inline content: math as written (without dollars), breaks as
/// spaces, HTML left out.
pub fn plain_text(content: &[Inline]) -> String {
    let mut out = String::new();
    push_plain(content, &mut out);
    out
}

fn push_plain(content: &[Inline], out: &mut String) {
    for i in content {
        match i {
            Inline::Text(t) | Inline::Code(t) => out.push_str(t),
            Inline::Math(m) => out.push_str(m.text.trim()),
            Inline::Emphasis(c) | Inline::Strong(c) => push_plain(c, out),
            Inline::Link { content, .. } => push_plain(content, out),
            Inline::Image { alt, .. } => push_plain(alt, out),
            Inline::SoftBreak | Inline::HardBreak => out.push(' '),
            Inline::Html(_) => {}
        }
    }
}

/// A container being built.
enum Frame {
    /// The whole document.
    Root(Vec<Block>),
    Heading(u8, Vec<Inline>, usize),
    Paragraph(Vec<Inline>, usize),
    List {
        start: Option<u64>,
        items: Vec<Vec<Block>>,
        loose: bool,
        line: usize,
    },
    /// A list item: blocks, and the inline run not yet closed into a paragraph (tight items
    /// hold text directly).
    Item(Vec<Block>, Vec<Inline>, usize),
    Quote(Vec<Block>, usize),
    Table {
        align: Vec<Align>,
        head: Vec<Vec<Inline>>,
        rows: Vec<Vec<Vec<Inline>>>,
        line: usize,
    },
    Head(Vec<Vec<Inline>>),
    Row(Vec<Vec<Inline>>),
    Cell(Vec<Inline>),
    Code {
        info: String,
        proof: bool,
        text: String,
        first: Option<usize>,
        last: usize,
        line: usize,
    },
    Html(String, usize),
    Emphasis(Vec<Inline>),
    Strong(Vec<Inline>),
    Link(String, String, Vec<Inline>),
    Image(String, String, Vec<Inline>),
    /// A container this model does not keep (or one past the nesting limit): its content goes
    /// to the enclosing frame.
    Transparent,
}

fn align_of(a: Alignment) -> Align {
    match a {
        Alignment::None => Align::None,
        Alignment::Left => Align::Left,
        Alignment::Center => Align::Center,
        Alignment::Right => Align::Right,
    }
}

fn level_of(l: HeadingLevel) -> u8 {
    match l {
        HeadingLevel::H1 => 1,
        HeadingLevel::H2 => 2,
        HeadingLevel::H3 => 3,
        HeadingLevel::H4 => 4,
        HeadingLevel::H5 => 5,
        HeadingLevel::H6 => 6,
    }
}

/// Builds the document tree from the events, iteratively.
struct Builder<'s> {
    src: &'s str,
    /// The byte offset where each line starts.
    line_starts: Vec<usize>,
    stack: Vec<Frame>,
    /// How many frames of the stack are transparent.
    transparent: usize,
    /// Where the current event starts.
    offset: usize,
    /// The proof text, as bytes.
    proof: Vec<u8>,
    proof_blocks: usize,
    /// The math text: like the proof text, but keeping the inside of prose math instead.
    math: Option<Vec<u8>>,
    /// Prose math waiting to be parsed once the math text is complete.
    pending: Vec<Math>,
}

/// The 1-based line of a byte offset, given the offsets where lines start (a binary search:
/// no column is counted, so a very long line costs nothing more).
fn line_of(line_starts: &[usize], offset: usize) -> usize {
    match line_starts.binary_search(&offset) {
        Ok(i) => i + 1,
        Err(i) => i.max(1),
    }
}

/// `src` with every byte but line breaks replaced by a space.
fn blank(src: &str) -> Vec<u8> {
    src.bytes()
        .map(|b| if b == b'\n' || b == b'\r' { b } else { b' ' })
        .collect()
}

impl<'s> Builder<'s> {
    fn line(&self, offset: usize) -> usize {
        line_of(&self.line_starts, offset)
    }

    /// The innermost frame that is not transparent.
    fn top(&mut self) -> Option<&mut Frame> {
        self.stack
            .iter_mut()
            .rev()
            .find(|f| !matches!(f, Frame::Transparent))
    }

    /// Adds an inline to the innermost frame kept. Inline content directly in a block
    /// container (which happens only past the nesting limit) becomes a paragraph of its own;
    /// inline content elsewhere (inside an HTML block) is dropped.
    fn inline(&mut self, i: Inline) {
        match self.top() {
            Some(
                Frame::Heading(_, c, _)
                | Frame::Paragraph(c, _)
                | Frame::Item(_, c, _)
                | Frame::Cell(c)
                | Frame::Emphasis(c)
                | Frame::Strong(c)
                | Frame::Link(_, _, c)
                | Frame::Image(_, _, c),
            ) => c.push(i),
            Some(Frame::Root(_) | Frame::Quote(..) | Frame::List { .. }) => {
                let line = self.line(self.offset);
                self.block(Block::Paragraph {
                    content: vec![i],
                    line,
                });
            }
            _ => {}
        }
    }

    /// Adds a block to the innermost frame kept. A block inside inline content (which
    /// CommonMark does not produce) is dropped.
    /// A paragraph of `content`, without the line breaks at its ends; nothing when it is empty.
    fn text_block(&mut self, mut content: Vec<Inline>, line: usize) {
        let blank = |i: &Inline| match i {
            Inline::SoftBreak | Inline::HardBreak => true,
            Inline::Text(t) => t.trim().is_empty(),
            _ => false,
        };
        while content.first().is_some_and(blank) {
            content.remove(0);
        }
        while content.last().is_some_and(blank) {
            content.pop();
        }
        if let Some(Inline::Text(t)) = content.first_mut() {
            *t = t.trim_start().to_string();
        }
        if let Some(Inline::Text(t)) = content.last_mut() {
            *t = t.trim_end().to_string();
        }
        if !content.is_empty() {
            self.block(Block::Paragraph { content, line });
        }
    }

    fn block(&mut self, b: Block) {
        match self.top() {
            Some(Frame::Root(v) | Frame::Quote(v, _)) => v.push(b),
            Some(Frame::Item(v, run, line)) => {
                if !run.is_empty() {
                    let content = std::mem::take(run);
                    v.push(Block::Paragraph {
                        content,
                        line: *line,
                    });
                }
                v.push(b);
            }
            Some(Frame::List { items, .. }) => items.push(vec![b]),
            _ => {}
        }
    }

    fn start(&mut self, tag: Tag<'s>, range: &Range<usize>) {
        let line = self.line(range.start);
        let frame = match tag {
            Tag::CodeBlock(kind) => {
                let (info, proof) = match &kind {
                    CodeBlockKind::Fenced(info) => (info.to_string(), is_quatlab_info(info)),
                    CodeBlockKind::Indented => (String::new(), false),
                };
                if proof {
                    self.proof_blocks += 1;
                }
                Frame::Code {
                    info,
                    proof,
                    text: String::new(),
                    first: None,
                    last: line,
                    line,
                }
            }
            Tag::BlockQuote(_)
            | Tag::List(_)
            | Tag::Item
            | Tag::Emphasis
            | Tag::Strong
            | Tag::Link { .. }
            | Tag::Image { .. }
                if self.stack.len() - self.transparent > MAX_NESTING =>
            {
                Frame::Transparent
            }
            Tag::Paragraph => Frame::Paragraph(Vec::new(), line),
            Tag::Heading { level, .. } => Frame::Heading(level_of(level), Vec::new(), line),
            Tag::BlockQuote(_) => Frame::Quote(Vec::new(), line),
            Tag::HtmlBlock => Frame::Html(String::new(), line),
            Tag::List(start) => Frame::List {
                start,
                items: Vec::new(),
                loose: false,
                line,
            },
            Tag::Item => Frame::Item(Vec::new(), Vec::new(), line),
            Tag::Table(aligns) => Frame::Table {
                align: aligns.into_iter().map(align_of).collect(),
                head: Vec::new(),
                rows: Vec::new(),
                line,
            },
            Tag::TableHead => Frame::Head(Vec::new()),
            Tag::TableRow => Frame::Row(Vec::new()),
            Tag::TableCell => Frame::Cell(Vec::new()),
            Tag::Emphasis => Frame::Emphasis(Vec::new()),
            Tag::Strong => Frame::Strong(Vec::new()),
            Tag::Link {
                dest_url, title, ..
            } => Frame::Link(dest_url.to_string(), title.to_string(), Vec::new()),
            Tag::Image {
                dest_url, title, ..
            } => Frame::Image(dest_url.to_string(), title.to_string(), Vec::new()),
            _ => Frame::Transparent,
        };
        if matches!(frame, Frame::Transparent) {
            self.transparent += 1;
        }
        self.stack.push(frame);
    }

    fn end(&mut self, _tag: TagEnd, range: &Range<usize>) {
        if self.stack.len() <= 1 {
            return;
        }
        let Some(frame) = self.stack.pop() else {
            return;
        };
        match frame {
            Frame::Root(_) => {}
            Frame::Transparent => self.transparent = self.transparent.saturating_sub(1),
            Frame::Heading(level, content, line) => self.block(Block::Heading {
                level,
                content,
                line,
            }),
            Frame::Paragraph(content, line) => {
                if let Some(Frame::Item(..)) = self.stack.last() {
                    if let Some(Frame::List { loose, .. }) = self.stack.iter_mut().rev().nth(1) {
                        *loose = true;
                    }
                }
                // `$$…$$` is displayed wherever it stands, as in TeX: a paragraph that holds one
                // is the text before it, the display, and the text after it.
                let mut run: Vec<Inline> = Vec::new();
                for inline in content {
                    match inline {
                        Inline::Math(m) if m.display => {
                            let text = std::mem::take(&mut run);
                            self.text_block(text, line);
                            self.block(Block::DisplayMath(m));
                        }
                        other => run.push(other),
                    }
                }
                self.text_block(run, line);
            }
            Frame::List {
                start,
                items,
                loose,
                line,
            } => self.block(Block::List {
                start,
                tight: !loose,
                items,
                line,
            }),
            Frame::Item(mut blocks, run, line) => {
                if !run.is_empty() {
                    blocks.push(Block::Paragraph { content: run, line });
                }
                match self.stack.last_mut() {
                    Some(Frame::List { items, .. }) => items.push(blocks),
                    _ => {
                        for b in blocks {
                            self.block(b);
                        }
                    }
                }
            }
            Frame::Quote(blocks, line) => self.block(Block::Quote { blocks, line }),
            Frame::Table {
                align,
                head,
                rows,
                line,
            } => self.block(Block::Table {
                align,
                head,
                rows,
                line,
            }),
            Frame::Head(cells) => {
                if let Some(Frame::Table { head, .. }) = self.stack.last_mut() {
                    *head = cells;
                }
            }
            Frame::Row(cells) => {
                if let Some(Frame::Table { rows, .. }) = self.stack.last_mut() {
                    rows.push(cells);
                }
            }
            Frame::Cell(content) => match self.stack.last_mut() {
                Some(Frame::Head(cells) | Frame::Row(cells)) => cells.push(content),
                _ => {
                    for i in content {
                        self.inline(i);
                    }
                }
            },
            Frame::Code {
                info,
                proof,
                text,
                first,
                last,
                line,
            } => {
                let b = if proof {
                    let end_line = self.line(range.end.saturating_sub(1).max(range.start));
                    let lines = match first {
                        Some(f) => f..last + 1,
                        None => line + 1..line + 1,
                    };
                    Block::Proof(ProofBlock {
                        start_line: line,
                        end_line: end_line.max(line),
                        lines,
                        text,
                    })
                } else {
                    Block::Code { info, text, line }
                };
                self.block(b);
            }
            Frame::Html(html, line) => self.block(Block::Html { html, line }),
            Frame::Emphasis(c) => self.inline(Inline::Emphasis(c)),
            Frame::Strong(c) => self.inline(Inline::Strong(c)),
            Frame::Link(url, title, content) => self.inline(Inline::Link {
                url,
                title,
                content,
            }),
            Frame::Image(url, title, alt) => self.inline(Inline::Image { url, title, alt }),
        }
    }

    /// Text inside a code block: kept in the proof text when the block is proof.
    fn code_text(&mut self, text: &str, range: &Range<usize>) -> bool {
        let Some(Frame::Code {
            proof,
            text: t,
            first,
            last,
            ..
        }) = self.stack.last_mut()
        else {
            return false;
        };
        t.push_str(text);
        if *proof && range.start < range.end {
            if let (Some(dst), Some(bytes)) = (
                self.proof.get_mut(range.clone()),
                self.src.as_bytes().get(range.clone()),
            ) {
                dst.copy_from_slice(bytes);
            }
            let s = self.src.get(range.clone()).unwrap_or("");
            let body = s.trim();
            if !body.is_empty() {
                let a = range.start + (s.len() - s.trim_start().len());
                let b = a + body.len() - 1;
                let (la, lb) = (line_of(&self.line_starts, a), line_of(&self.line_starts, b));
                first.get_or_insert(la);
                *last = lb;
            }
        }
        true
    }

    /// Prose math: its inside is copied to the math text (with the markers of an enclosing
    /// block quote blanked on continuation lines), and it is parsed at the end.
    fn math(&mut self, text: CowStr<'s>, display: bool, range: &Range<usize>) {
        let delim = if display { 2 } else { 1 };
        let whole = self.src.get(range.clone()).unwrap_or("");
        let d = "$".repeat(delim);
        let inner = if whole.len() >= 2 * delim && whole.starts_with(&d) && whole.ends_with(&d) {
            range.start + delim..range.end - delim
        } else {
            range.clone()
        };
        let buf = self.math.get_or_insert_with(|| blank(self.src));
        let inner_src = self.src.get(inner.clone()).unwrap_or("");
        let mut offset = inner.start;
        let mut text_lines = text.split('\n');
        for (k, src_line) in inner_src.split('\n').enumerate() {
            let src_trim = src_line.strip_suffix('\r').unwrap_or(src_line);
            let text_line = text_lines.next().unwrap_or("");
            let text_line = text_line.strip_suffix('\r').unwrap_or(text_line);
            // On a continuation line, keep only the part CommonMark keeps.
            let keep_from = if k > 0 && src_trim.ends_with(text_line) {
                src_trim.len() - text_line.len()
            } else {
                0
            };
            let from = offset + keep_from;
            let to = offset + src_trim.len();
            if let (Some(dst), Some(bytes)) =
                (buf.get_mut(from..to), self.src.as_bytes().get(from..to))
            {
                dst.copy_from_slice(bytes);
            }
            offset += src_line.len() + 1;
        }
        let m = Math {
            text: text.to_string(),
            display,
            span: Span::new(range.start, range.end),
            line: self.line(range.start),
            formula: None,
            arrows: Vec::new(),
        };
        self.pending.push(m.clone());
        self.inline(Inline::Math(m));
    }
}

impl Document {
    /// Reads a Markdown text (see the module documentation). Never fails: a text without a
    /// `quatlab` block is a document with [`Document::proof_blocks`] zero.
    pub fn parse(src: &str) -> Document {
        let mut b = Builder {
            src,
            line_starts: std::iter::once(0)
                .chain(src.match_indices('\n').map(|(i, _)| i + 1))
                .collect(),
            stack: vec![Frame::Root(Vec::new())],
            transparent: 0,
            offset: 0,
            proof: blank(src),
            proof_blocks: 0,
            math: None,
            pending: Vec::new(),
        };
        for (ev, range) in Parser::new_ext(src, markdown_options()).into_offset_iter() {
            b.offset = range.start;
            match ev {
                Event::Start(tag) => b.start(tag, &range),
                Event::End(tag) => b.end(tag, &range),
                Event::Text(t) => {
                    if !b.code_text(&t, &range) {
                        if let Some(Frame::Html(h, _)) = b.stack.last_mut() {
                            h.push_str(&t);
                        } else {
                            b.inline(Inline::Text(t.to_string()));
                        }
                    }
                }
                Event::Code(t) => b.inline(Inline::Code(t.to_string())),
                Event::InlineMath(t) => b.math(t, false, &range),
                Event::DisplayMath(t) => b.math(t, true, &range),
                Event::Html(h) => match b.stack.last_mut() {
                    Some(Frame::Html(s, _)) => s.push_str(&h),
                    _ => {
                        let line = b.line(range.start);
                        b.block(Block::Html {
                            html: h.to_string(),
                            line,
                        });
                    }
                },
                Event::InlineHtml(h) => b.inline(Inline::Html(h.to_string())),
                Event::SoftBreak => b.inline(Inline::SoftBreak),
                Event::HardBreak => b.inline(Inline::HardBreak),
                Event::Rule => {
                    let line = b.line(range.start);
                    b.block(Block::Rule { line });
                }
                Event::FootnoteReference(_) | Event::TaskListMarker(_) => {}
            }
        }
        // Close anything left open (pulldown-cmark closes every container, so this is only a
        // safeguard).
        while b.stack.len() > 1 {
            b.end(TagEnd::Paragraph, &(src.len()..src.len()));
        }
        let mut blocks = match b.stack.pop() {
            Some(Frame::Root(v)) => v,
            _ => Vec::new(),
        };

        // Parse the prose math against the math text.
        let math_src = b
            .math
            .take()
            .map(|v| String::from_utf8(v).unwrap_or_default())
            .unwrap_or_default();
        let mut errors = Vec::new();
        let mut formulas = Vec::with_capacity(b.pending.len());
        for m in &b.pending {
            let inner = if m.display { 2 } else { 1 };
            let span = if m.span.len() >= 2 * inner {
                Span::new(m.span.start + inner, m.span.end - inner)
            } else {
                m.span
            };
            let (f, arrows, mut diags) = parse_with_arrows(&math_src, span);
            errors.append(&mut diags);
            formulas.push((m.span, f, arrows));
        }
        errors.sort_by_key(|d| (d.span.start, d.span.end));
        fill_formulas(&mut blocks, &formulas);

        // The title: the first top-level level-1 heading, and a `source:` line right after it.
        let mut title = None;
        let mut source = None;
        if let Some(i) = blocks
            .iter()
            .position(|bl| matches!(bl, Block::Heading { level: 1, .. }))
        {
            if let Block::Heading { content, line, .. } = blocks.remove(i) {
                let text = plain_text(&content).trim().to_string();
                title = Some(Title {
                    content,
                    text,
                    line,
                });
            }
            if let Some(Block::Paragraph { content, line }) = blocks.get_mut(i) {
                let cut = content
                    .iter()
                    .position(|x| matches!(x, Inline::SoftBreak | Inline::HardBreak))
                    .unwrap_or(content.len());
                let first = plain_text(content.get(..cut).unwrap_or(&[]));
                if let Some(rest) = first.trim_start().strip_prefix("source:") {
                    source = Some(rest.trim().to_string()).filter(|s| !s.is_empty());
                    let remainder: Vec<Inline> = content.drain(..).skip(cut + 1).collect();
                    if remainder.is_empty() {
                        blocks.remove(i);
                    } else {
                        *content = remainder;
                        *line += 1;
                    }
                }
            }
        }

        let level = blocks
            .iter()
            .filter_map(|bl| match bl {
                Block::Heading { level, .. } => Some(*level),
                _ => None,
            })
            .min();
        let sections = blocks
            .iter()
            .filter_map(|bl| match bl {
                Block::Heading {
                    level: l,
                    content,
                    line,
                } if Some(*l) == level => Some((*line, plain_text(content).trim().to_string())),
                _ => None,
            })
            .collect();

        let proof = String::from_utf8(b.proof).unwrap_or_else(|e| {
            // Only whole characters are copied, so this cannot happen; blank the text rather
            // than fail.
            String::from_utf8_lossy(e.as_bytes()).into_owned()
        });
        Document {
            proof,
            proof_blocks: b.proof_blocks,
            title,
            source,
            blocks,
            errors,
            sections,
        }
    }

    /// The document a plain `.proof` file makes for a handout: its full-line comments as
    /// prose, in their place, between proof blocks that hold the statements. A run of comment
    /// lines is one paragraph (a comment line with no text, or a blank line, ends it); the
    /// text after the `#` signs is CommonMark, so `$…$` is math as in Markdown prose. Comments
    /// within a chain (before a step or `with` line) and at the end of a statement stay out of
    /// the handout, and so do lines of only punctuation (`# ----`).
    pub fn of_proof(src: &str) -> Document {
        let lines: Vec<&str> = src.lines().collect();
        let continues_chain = |from: usize| {
            lines[from..]
                .iter()
                .map(|l| l.trim())
                .find(|l| !l.is_empty() && !l.starts_with('#'))
                .is_some_and(|l| {
                    l.starts_with("with ")
                        || ["=", "≠", "~", "≤", "<", "≥", ">", "!="]
                            .iter()
                            .any(|r| l.starts_with(r))
                })
        };
        let mut blocks = Vec::new();
        let mut para: Vec<&str> = Vec::new();
        let mut para_line = 0;
        let mut proof: Option<(usize, usize)> = None;
        let flush_para = |para: &mut Vec<&str>, line: usize, blocks: &mut Vec<Block>| {
            if para.is_empty() {
                return;
            }
            let text = para.join("\n");
            para.clear();
            for b in Document::parse(&text).blocks {
                blocks.push(match b {
                    Block::Paragraph { content, .. } => Block::Paragraph { content, line },
                    other => other,
                });
            }
        };
        let flush_proof = |proof: &mut Option<(usize, usize)>, blocks: &mut Vec<Block>| {
            if let Some((a, b)) = proof.take() {
                blocks.push(Block::Proof(ProofBlock {
                    start_line: a,
                    end_line: b,
                    lines: a..b + 1,
                    text: lines[a - 1..b].join("\n"),
                }));
            }
        };
        for (k, l) in lines.iter().enumerate() {
            let n = k + 1;
            let comment = l
                .trim_start()
                .strip_prefix('#')
                .map(|t| t.trim_start_matches('#').trim());
            match comment {
                Some(t) if !continues_chain(k + 1) => {
                    let text_like = t.chars().any(char::is_alphanumeric);
                    if !text_like {
                        flush_para(&mut para, para_line, &mut blocks);
                        continue;
                    }
                    flush_proof(&mut proof, &mut blocks);
                    if para.is_empty() {
                        para_line = n;
                    }
                    para.push(t);
                }
                _ if l.trim().is_empty() => flush_para(&mut para, para_line, &mut blocks),
                _ => {
                    flush_para(&mut para, para_line, &mut blocks);
                    proof = Some(proof.map_or((n, n), |(a, _)| (a, n)));
                }
            }
        }
        flush_para(&mut para, para_line, &mut blocks);
        flush_proof(&mut proof, &mut blocks);
        let proof_blocks = blocks
            .iter()
            .filter(|b| matches!(b, Block::Proof(_)))
            .count();
        Document {
            proof: src.to_string(),
            proof_blocks,
            title: None,
            source: None,
            blocks,
            errors: Vec::new(),
            sections: Vec::new(),
        }
    }

    /// Every `quatlab` block, in order (also those inside lists and block quotes).
    pub fn proof_blocks(&self) -> Vec<&ProofBlock> {
        let mut out = Vec::new();
        let mut todo: Vec<&Block> = self.blocks.iter().rev().collect();
        while let Some(b) = todo.pop() {
            match b {
                Block::Proof(p) => out.push(p),
                Block::Quote { blocks, .. } => todo.extend(blocks.iter().rev()),
                Block::List { items, .. } => {
                    todo.extend(items.iter().rev().flat_map(|i| i.iter().rev()));
                }
                _ => {}
            }
        }
        out
    }
}

/// A one-line text of a plain proof file (a `title:`, a `section:`) as inline content: a text
/// with `$…$` is read as CommonMark, so its math is typeset; any other text stays as it is.
pub fn inline_markup(s: &str) -> Vec<Inline> {
    if s.contains('$') {
        if let [Block::Paragraph { content, .. }] = &Document::parse(s).blocks[..] {
            return content.clone();
        }
    }
    vec![Inline::Text(s.to_string())]
}

/// The text of a note (a justification `by "…"`, an `erratum "…"`, a `mistake "…"`) as inline
/// content: prose, and each `$EXPR$` (or `$$EXPR$$`) as math, parsed like prose math (names
/// need not be declared). As in prose, a `$` opens math only before a non-space and closes it
/// only after one, and `\$` is a literal dollar. A formula that does not parse stays text, as
/// written with its dollars; its diagnostic is returned, spanning the whole `$…$` (in bytes of
/// `note`). A note without a `$` is one text, unchanged.
pub fn note_inlines(note: &str) -> (Vec<Inline>, Vec<Diagnostic>) {
    let mut out = Vec::new();
    let mut diags = Vec::new();
    if !note.contains('$') {
        if !note.is_empty() {
            out.push(Inline::Text(note.to_string()));
        }
        return (out, diags);
    }
    let mut buf = String::new();
    let mut i = 0;
    while let Some(c) = note.get(i..).and_then(|r| r.chars().next()) {
        let rest = note.get(i..).unwrap_or("");
        if rest.starts_with("\\$") {
            buf.push('$');
            i += 2;
            continue;
        }
        if c == '$' {
            if let Some((inner, end)) = math_run(note, i) {
                let whole = note.get(i..end).unwrap_or("");
                let (f, mut d) = parse_formula(note, inner);
                match f {
                    Some(f) if d.is_empty() => {
                        if !buf.is_empty() {
                            out.push(Inline::Text(std::mem::take(&mut buf)));
                        }
                        out.push(Inline::Math(Math {
                            text: note.get(inner.start..inner.end).unwrap_or("").to_string(),
                            display: false,
                            span: Span::new(i, end),
                            line: 0,
                            formula: Some(f),
                            arrows: Vec::new(),
                        }))
                    }
                    _ => {
                        // The whole `$…$` is what stays text.
                        let message = d
                            .drain(..)
                            .next()
                            .map_or_else(|| "expected an expression".to_string(), |d| d.message);
                        diags.push(Diagnostic::new(Span::new(i, end), message));
                        buf.push_str(whole);
                    }
                }
                i = end;
                continue;
            }
        }
        buf.push(c);
        i += c.len_utf8();
    }
    if !buf.is_empty() {
        out.push(Inline::Text(buf));
    }
    (out, diags)
}

/// The math that a `$` (or `$$`) at byte `at` of `s` opens: the span of its inside and the
/// offset just past its closing dollars; `None` when the dollar is text.
fn math_run(s: &str, at: usize) -> Option<(Span, usize)> {
    let delim = if s.get(at..)?.starts_with("$$") { 2 } else { 1 };
    let open_end = at + delim;
    let first = s.get(open_end..)?.chars().next()?;
    if first.is_whitespace() || first == '$' {
        return None;
    }
    let d = &"$$"[..delim];
    let mut j = open_end + first.len_utf8();
    while j < s.len() {
        let rest = s.get(j..)?;
        if rest.starts_with(d) {
            let before = s.get(..j)?.chars().next_back()?;
            if !before.is_whitespace() && before != '\\' {
                return Some((Span::new(open_end, j), j + delim));
            }
        }
        j += rest.chars().next()?.len_utf8();
    }
    None
}

/// The formulas after a prose formula's arrows, each with its arrow.
type Arrows = Vec<(&'static str, Formula)>;

/// A parsed prose formula: the formula, the formulas after its arrows, the syntax errors.
type ProseFormula = (Option<Formula>, Arrows, Vec<Diagnostic>);

/// The arrows prose math may chain formulas with, as written and as typeset.
const ARROWS: [(&str, &str); 11] = [
    ("\\longrightarrow", "→"),
    ("\\rightarrow", "→"),
    ("\\to", "→"),
    ("\\mapsto", "↦"),
    ("\\Rightarrow", "⇒"),
    ("\\implies", "⇒"),
    ("\\iff", "⇔"),
    ("→", "→"),
    ("↦", "↦"),
    ("⇒", "⇒"),
    ("⇔", "⇔"),
];

/// Parses prose math at `span` of `src`: a formula, or formulas joined by arrows
/// (`x → y → z → x`, `θ \\mapsto R_z(θ)`), which the language has no relation for but which
/// prose writes.
fn parse_with_arrows(src: &str, span: Span) -> ProseFormula {
    let text = src.get(span.start..span.end).unwrap_or("");
    // The arrows, in order, as (offset in `text`, length, glyph); a LaTeX arrow is one only
    // when no letter follows it (`\\top` is not `\\to`).
    let mut cuts: Vec<(usize, usize, &'static str)> = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let rest = &text[i..];
        let hit = ARROWS.iter().find(|(w, _)| {
            rest.starts_with(w)
                && !(w.starts_with('\\')
                    && rest[w.len()..]
                        .chars()
                        .next()
                        .is_some_and(|c| c.is_ascii_alphabetic()))
        });
        match hit {
            Some((w, glyph)) => {
                cuts.push((i, w.len(), glyph));
                i += w.len();
            }
            None => i += rest.chars().next().map_or(1, char::len_utf8),
        }
    }
    if cuts.is_empty() {
        let (f, d) = parse_formula(src, span);
        return (f, Vec::new(), d);
    }
    let mut pieces = Vec::new();
    let mut from = 0;
    for &(at, len, glyph) in &cuts {
        pieces.push((Span::new(span.start + from, span.start + at), glyph));
        from = at + len;
    }
    let last = Span::new(span.start + from, span.end);
    let mut diags = Vec::new();
    let mut parsed = Vec::new();
    for p in pieces.iter().map(|(s, _)| *s).chain(std::iter::once(last)) {
        let (f, mut d) = parse_formula(src, p);
        diags.append(&mut d);
        parsed.push(f);
    }
    if !diags.is_empty() || parsed.iter().any(Option::is_none) {
        return (None, Vec::new(), diags);
    }
    let mut it = parsed.into_iter().flatten();
    let first = it.next();
    let arrows = pieces.iter().map(|(_, g)| *g).zip(it).collect();
    (first, arrows, Vec::new())
}

/// Puts each parsed formula into its [`Math`] node (matched by span).
fn fill_formulas(blocks: &mut [Block], formulas: &[(Span, Option<Formula>, Arrows)]) {
    let find = |span: Span| {
        formulas
            .binary_search_by_key(&span.start, |(s, _, _)| s.start)
            .ok()
            .and_then(|i| formulas.get(i))
            .map(|(_, f, a)| (f.clone(), a.clone()))
            .unwrap_or_default()
    };
    let mut inl: Vec<&mut Inline> = Vec::new();
    let mut todo: Vec<&mut Block> = blocks.iter_mut().collect();
    while let Some(b) = todo.pop() {
        match b {
            Block::Heading { content, .. } | Block::Paragraph { content, .. } => {
                inl.extend(content.iter_mut());
            }
            Block::DisplayMath(m) => (m.formula, m.arrows) = find(m.span),
            Block::List { items, .. } => todo.extend(items.iter_mut().flat_map(|i| i.iter_mut())),
            Block::Quote { blocks, .. } => todo.extend(blocks.iter_mut()),
            Block::Table { head, rows, .. } => {
                for c in head
                    .iter_mut()
                    .chain(rows.iter_mut().flat_map(|r| r.iter_mut()))
                {
                    inl.extend(c.iter_mut());
                }
            }
            _ => {}
        }
    }
    while let Some(i) = inl.pop() {
        match i {
            Inline::Math(m) => (m.formula, m.arrows) = find(m.span),
            Inline::Emphasis(c) | Inline::Strong(c) => inl.extend(c.iter_mut()),
            Inline::Link { content, .. } => inl.extend(content.iter_mut()),
            Inline::Image { alt, .. } => inl.extend(alt.iter_mut()),
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::SourceMap;

    fn lines(s: &str) -> Vec<&str> {
        s.split('\n').collect()
    }

    #[test]
    fn proof_text_keeps_only_block_content() {
        let md =
            "# T\n\nProse $p$.\n\n```quatlab\nquaternion p\n```\n\n~~~ quatlab\nclaim p = p\n~~~\n";
        let d = Document::parse(md);
        assert_eq!(d.proof.len(), md.len());
        let l = lines(&d.proof);
        assert_eq!(l.len(), lines(md).len());
        for (i, line) in l.iter().enumerate() {
            match i + 1 {
                6 => assert_eq!(*line, "quaternion p"),
                10 => assert_eq!(*line, "claim p = p"),
                _ => assert!(line.trim().is_empty(), "line {}: {line:?}", i + 1),
            }
        }
        assert_eq!(d.proof_blocks, 2);
        let blocks = d.proof_blocks();
        assert_eq!(blocks.len(), 2);
        assert_eq!((blocks[0].start_line, blocks[0].end_line), (5, 7));
        assert_eq!(blocks[0].lines, 6..7);
        assert_eq!((blocks[1].start_line, blocks[1].end_line), (9, 11));
    }

    #[test]
    fn fences_in_quotes_lists_and_indented() {
        let md = "> ```quatlab\n> quaternion p\n>\n> claim p = p\n> ```\n\n- item\n  ```quatlab\n  claim p* * = p\n  ```\n\nText.\n\n   ```quatlab\n   show 1\n   ```\n\n    ```quatlab\n    indented code, not a fence\n";
        let d = Document::parse(md);
        let l = lines(&d.proof);
        assert_eq!(l[1], "  quaternion p");
        assert_eq!(l[3], "  claim p = p");
        assert!(l[0].trim().is_empty() && l[4].trim().is_empty());
        assert_eq!(l[8], "  claim p* * = p");
        assert_eq!(l[14], "   show 1");
        assert!(l[18].trim().is_empty());
        assert_eq!(d.proof_blocks, 3);
        let pb = d.proof_blocks();
        assert_eq!(pb.len(), 3);
        assert_eq!(pb[0].lines, 2..5);
        assert_eq!(pb[0].text, "quaternion p\n\nclaim p = p\n");
    }

    #[test]
    fn other_info_strings_are_prose() {
        for md in [
            "```Quatlab\nx\n```\n",
            "```quatlab-example\nx\n```\n",
            "```text\nquatlab\n```\n",
            "<!--\n```quatlab\nx\n```\n-->\n",
            "no blocks at all\n",
        ] {
            assert!(!is_proof_document(md), "{md}");
            assert!(Document::parse(md).proof.trim().is_empty(), "{md}");
        }
        assert!(is_proof_document("```quatlab {.numbered}\nx\n```\n"));
        assert!(is_proof_document("~~~quatlab\nx\n"));
    }

    #[test]
    fn title_and_source() {
        let md = "Intro.\n\n# The conjugate $q*$ reverses products\nsource: Lecture 10, \"Conjugation\"\n\n## Later\n\n# Not the title\n";
        let d = Document::parse(md);
        let t = d.title.as_ref().map(|t| (t.text.as_str(), t.line));
        assert_eq!(t, Some(("The conjugate q* reverses products", 3)));
        assert_eq!(d.source.as_deref(), Some("Lecture 10, \"Conjugation\""));
        assert!(matches!(&d.blocks[0], Block::Paragraph { line: 1, .. }));
        assert!(matches!(&d.blocks[1], Block::Heading { level: 2, .. }));
        assert!(matches!(&d.blocks[2], Block::Heading { level: 1, .. }));
        // The title's math is parsed.
        let has_formula = d.title.as_ref().is_some_and(|t| {
            t.content
                .iter()
                .any(|i| matches!(i, Inline::Math(m) if m.formula.is_some()))
        });
        assert!(has_formula);
    }

    #[test]
    fn source_line_with_more_prose_after_it() {
        let d = Document::parse("# T\nsource: S\nmore prose\n");
        assert_eq!(d.source.as_deref(), Some("S"));
        let [Block::Paragraph { content, line }] = d.blocks.as_slice() else {
            panic!("{:?}", d.blocks)
        };
        assert_eq!(*line, 3);
        assert_eq!(plain_text(content), "more prose");
    }

    #[test]
    fn display_math_inside_a_paragraph_is_displayed() {
        // On its own line within a paragraph, and in the middle of a line: displayed, as in TeX.
        let md = "# T\n\nThe norm\n$$\n|p q|² = |p|² |q|²\n$$\nis multiplicative, and $$q q* = |q|²$$ too.\n";
        let d = Document::parse(md);
        let kinds: Vec<&str> = d
            .blocks
            .iter()
            .map(|b| match b {
                Block::Paragraph { .. } => "p",
                Block::DisplayMath(_) => "display",
                _ => "other",
            })
            .collect();
        assert_eq!(
            kinds,
            ["p", "display", "p", "display", "p"],
            "{:?}",
            d.blocks
        );
        let texts: Vec<String> = d
            .blocks
            .iter()
            .filter_map(|b| match b {
                Block::Paragraph { content, .. } => Some(plain_text(content)),
                _ => None,
            })
            .collect();
        assert_eq!(texts, ["The norm", "is multiplicative, and", "too."]);
        assert!(d.errors.is_empty(), "{:?}", d.errors);
    }

    #[test]
    fn prose_math_is_parsed_with_md_positions() {
        let md = "Some $q p q*$ and $|u| = 1$ and $(p q)* = q* p*$.\n\n$$|p q|² = |p|² |q|²$$\n\nBad $(a + b$ here.\n";
        let d = Document::parse(md);
        assert_eq!(d.errors.len(), 1, "{:?}", d.errors);
        let map = SourceMap::new(md);
        let lc = map.line_col(d.errors[0].span.start);
        assert_eq!((lc.line, lc.col), (5, 6));
        assert!(
            matches!(&d.blocks[1], Block::DisplayMath(m) if m.formula.as_ref().is_some_and(|f| f.rest.len() == 1))
        );
        let Block::Paragraph { content, .. } = &d.blocks[0] else {
            panic!()
        };
        let maths: Vec<&Math> = content
            .iter()
            .filter_map(|i| match i {
                Inline::Math(m) => Some(m),
                _ => None,
            })
            .collect();
        assert_eq!(maths.len(), 3);
        assert!(maths.iter().all(|m| m.formula.is_some()));
        assert_eq!(maths[1].formula.as_ref().map(|f| f.rest.len()), Some(1));
        assert_eq!(&md[maths[0].span.start..maths[0].span.end], "$q p q*$");
    }

    #[test]
    fn math_over_lines_in_a_quote() {
        let md = "> quote $a +\n> b$ end and $x *\n> y$\n";
        let d = Document::parse(md);
        // `x * y` has an infix `*` (line 2, column 17); the quote marker before `y` on line
        // 3 is not read as part of the math.
        assert_eq!(d.errors.len(), 1, "{:?}", d.errors);
        let map = SourceMap::new(md);
        let lc = map.line_col(d.errors[0].span.start);
        assert_eq!((lc.line, lc.col), (2, 17));
        assert!(d.errors[0].message.contains("juxtaposition"));
    }

    #[test]
    fn lists_tables_and_inline_markup() {
        let md = "- one $a$\n- **two** and *three*\n\n1. x\n\n2. y\n\n| a | b |\n|:--|--:|\n| $x$ | `y` |\n\n[link $p$](http://example.org)\n\n---\n";
        let d = Document::parse(md);
        let Block::List {
            start: None,
            tight: true,
            items,
            ..
        } = &d.blocks[0]
        else {
            panic!("{:?}", d.blocks[0])
        };
        assert_eq!(items.len(), 2);
        assert!(matches!(
            &d.blocks[1],
            Block::List {
                start: Some(1),
                tight: false,
                ..
            }
        ));
        let Block::Table {
            align, head, rows, ..
        } = &d.blocks[2]
        else {
            panic!("{:?}", d.blocks[2])
        };
        assert_eq!(align, &[Align::Left, Align::Right]);
        assert_eq!(head.len(), 2);
        assert!(matches!(rows[0][0].as_slice(), [Inline::Math(m)] if m.formula.is_some()));
        assert!(matches!(&d.blocks[3], Block::Paragraph { content, .. }
            if matches!(content.as_slice(), [Inline::Link { url, .. }] if url == "http://example.org")));
        assert!(matches!(&d.blocks[4], Block::Rule { .. }));
    }

    #[test]
    fn deep_nesting_does_not_overflow() {
        let md = format!(
            "{} x\n\n{}y\n\n{}z{}\n",
            ">".repeat(20000),
            "- ".repeat(5000),
            "*".repeat(5000),
            "*".repeat(5000)
        );
        let d = Document::parse(&md);
        assert!(d.errors.is_empty());
        assert_eq!(d.proof_blocks, 0);
    }

    #[test]
    fn a_hash_in_prose_math_is_an_error() {
        let md = "A $a # b$ c.\n";
        let d = Document::parse(md);
        assert_eq!(d.errors.len(), 1);
        assert_eq!(&md[d.errors[0].span.start..d.errors[0].span.end], "#");
    }

    #[test]
    fn dollars_that_are_not_math() {
        let d = Document::parse(
            "It costs $5 and $6.\n\nA code span `$x + $` is not math, nor is \\$6, `$y$`.\n",
        );
        assert!(d.errors.is_empty(), "{:?}", d.errors);
    }

    #[test]
    fn empty_math_is_an_error_where_it_stands() {
        let md = "a\n\n$$ $$\n";
        let d = Document::parse(md);
        let map = SourceMap::new(md);
        let lcs: Vec<usize> = d
            .errors
            .iter()
            .map(|e| map.line_col(e.span.start).line)
            .collect();
        assert!(lcs.iter().all(|&l| l == 3), "{:?}", d.errors);
    }
}
