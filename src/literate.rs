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
//! - the **prose** ([`Document::blocks`]): the document model the writers read
//!   ([`crate::doc::Block`]s and [`crate::doc::Inline`]s, prose math typeset), with each
//!   `quatlab` block in its place as a [`Block::ProofSlot`] that indexes
//!   [`Document::proof_blocks`] (where the block stands in the `.md`), so a handout can
//!   interleave the prose with the checked steps of each block;
//! - the **title** (the first top-level `# heading`) and the **source** (a paragraph right
//!   after it that starts with `source:`);
//! - the **syntax errors of prose math** ([`Document::errors`]): every `$EXPR$` and
//!   `$$EXPR$$` is parsed as an expression (or a chain of relations such as `|u| = 1`) of the
//!   proof language with [`crate::lang::parse_formula`], once, and typeset with
//!   [`crate::doc::formula`]; names need not be declared and nothing is checked. Math that
//!   does not parse is shown as written.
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
//! use quatlab::doc::Block;
//! use quatlab::literate::Document;
//!
//! let md = "# Conjugates\n\nThe conjugate reverses $p q$:\n\n```quatlab\nquaternion p, q\nclaim (p q)* = q* p*\n```\n";
//! let doc = Document::parse(md);
//! assert_eq!(doc.title.as_ref().map(|t| t.text.as_str()), Some("Conjugates"));
//! assert_eq!(doc.proof.lines().nth(5), Some("quaternion p, q"));
//! assert!(doc.proof.lines().nth(4).is_some_and(|l| l.trim().is_empty()));
//! assert!(matches!(doc.blocks.last(), Some(Block::ProofSlot(0))));
//! assert_eq!(doc.proof_blocks()[0].start_line, 5);
//! assert!(doc.errors.is_empty());
//! ```

use crate::doc::formula::{formula_node, Node};
use crate::doc::{Align, Block, Inline, ListStyle};
use crate::lang::{parse_formula, Diagnostic, Formula, Span};
use pulldown_cmark::{Alignment, CodeBlockKind, CowStr, Event, HeadingLevel, Options, Parser, Tag};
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

/// Reads a Markdown text into its proof text and its prose: [`Document::parse`]. The reader
/// checks nothing: the driver hands the proof text to the checker.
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
    /// The prose in order, without the title heading and its `source:` line, with each
    /// `quatlab` block in its place as a [`Block::ProofSlot`]. Headings keep their Markdown
    /// level; the layout moves them under the handout's own.
    pub blocks: Vec<Block>,
    /// The `quatlab` blocks in order, which the slots of `blocks` index.
    proofs: Vec<ProofBlock>,
    /// The syntax errors of prose math, in order; spans are byte offsets into the `.md`.
    pub errors: Vec<Diagnostic>,
    /// The headings that start sections, as `(line, plain text)`: the top-level headings of
    /// the outermost level used after the title (deeper headings are parts of a section).
    pub sections: Vec<(usize, String)>,
}

/// The document's title: the first top-level `# heading`.
#[derive(Clone, Debug, PartialEq)]
pub struct Title {
    /// The heading's content, its math typeset.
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

/// An inline being read, with what only the reader needs of it: its plain text (math as
/// written, without dollars; breaks as spaces; HTML left out), and its kind.
struct Piece {
    inline: Inline,
    plain: String,
    kind: Kind,
}

/// What a [`Piece`] is to the reader.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Anything else.
    Other,
    /// A line break, where a `source:` line ends.
    Break,
    /// `$$…$$`, which a paragraph sets apart as displayed math.
    Display,
}

impl Piece {
    fn new(inline: Inline, plain: impl Into<String>) -> Piece {
        Piece {
            inline,
            plain: plain.into(),
            kind: Kind::Other,
        }
    }

    fn text(t: &str) -> Piece {
        Piece::new(Inline::Text(t.to_string()), t)
    }

    fn line_break(inline: Inline) -> Piece {
        Piece {
            kind: Kind::Break,
            ..Piece::new(inline, " ")
        }
    }

    /// A blank piece: a line break, or text of white space only.
    fn is_blank(&self) -> bool {
        self.kind == Kind::Break || matches!(&self.inline, Inline::Text(t) if t.trim().is_empty())
    }
}

/// The model's inlines of some pieces.
fn inlines(run: Vec<Piece>) -> Vec<Inline> {
    run.into_iter().map(|p| p.inline).collect()
}

/// The plain text of some pieces.
fn plain(run: &[Piece]) -> String {
    run.iter().map(|p| p.plain.as_str()).collect()
}

/// A container being built.
enum Frame {
    /// The whole document.
    Root(Vec<Block>),
    Heading(u8, Vec<Piece>, usize),
    Paragraph(Vec<Piece>),
    List {
        start: Option<u64>,
        items: Vec<Vec<Block>>,
    },
    /// A list item: blocks, and the inline run not yet closed into a paragraph (tight items
    /// hold text directly).
    Item(Vec<Block>, Vec<Piece>),
    Quote(Vec<Block>),
    Table {
        align: Vec<Align>,
        head: Vec<Vec<Inline>>,
        rows: Vec<Vec<Vec<Inline>>>,
    },
    Head(Vec<Vec<Inline>>),
    Row(Vec<Vec<Inline>>),
    Cell(Vec<Piece>),
    Code {
        proof: bool,
        text: String,
        first: Option<usize>,
        last: usize,
        line: usize,
    },
    Html(String),
    Emphasis(Vec<Piece>),
    Strong(Vec<Piece>),
    Link(String, Vec<Piece>),
    Image(String, Vec<Piece>),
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
    /// The proof text, as bytes.
    proof: Vec<u8>,
    proof_blocks: usize,
    proofs: Vec<ProofBlock>,
    /// The math text: like the proof text, but keeping the inside of prose math instead.
    math: Option<String>,
    errors: Vec<Diagnostic>,
    title: Option<Title>,
    /// Whether the title is the last block of the document read so far (so a paragraph now
    /// may be its `source:` line).
    after_title: bool,
    source: Option<String>,
    /// The top-level headings after the title, as `(level, line, plain text)`.
    headings: Vec<(u8, usize, String)>,
    /// The plain text of the last paragraph.
    last_plain: String,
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
    fn inline(&mut self, p: Piece) {
        match self.top() {
            Some(
                Frame::Heading(_, c, _)
                | Frame::Paragraph(c)
                | Frame::Item(_, c)
                | Frame::Cell(c)
                | Frame::Emphasis(c)
                | Frame::Strong(c)
                | Frame::Link(_, c)
                | Frame::Image(_, c),
            ) => c.push(p),
            Some(Frame::Root(_) | Frame::Quote(..) | Frame::List { .. }) => {
                self.last_plain = p.plain;
                self.block(Block::Para(vec![p.inline]));
            }
            _ => {}
        }
    }

    /// A paragraph of `content`, without the line breaks at its ends; nothing when it is
    /// empty. Right after the title, a paragraph whose first line starts with `source:` gives
    /// the source, and only the lines after it stay.
    fn text_block(&mut self, mut content: Vec<Piece>) {
        while content.first().is_some_and(Piece::is_blank) {
            content.remove(0);
        }
        while content.last().is_some_and(Piece::is_blank) {
            content.pop();
        }
        if let Some(Piece {
            inline: Inline::Text(t),
            plain,
            ..
        }) = content.first_mut()
        {
            *t = t.trim_start().to_string();
            plain.clone_from(t);
        }
        if let Some(Piece {
            inline: Inline::Text(t),
            plain,
            ..
        }) = content.last_mut()
        {
            *t = t.trim_end().to_string();
            plain.clone_from(t);
        }
        if content.is_empty() {
            return;
        }
        if self.after_title && matches!(self.top(), Some(Frame::Root(_))) {
            self.after_title = false;
            let cut = content
                .iter()
                .position(|p| p.kind == Kind::Break)
                .unwrap_or(content.len());
            let first = plain(content.get(..cut).unwrap_or(&[]));
            if let Some(rest) = first.trim_start().strip_prefix("source:") {
                self.source = Some(rest.trim().to_string()).filter(|s| !s.is_empty());
                content = content.into_iter().skip(cut + 1).collect();
                if content.is_empty() {
                    return;
                }
            }
        }
        self.last_plain = plain(&content);
        self.block(Block::Para(inlines(content)));
    }

    /// Adds a block to the innermost frame kept. A block inside inline content (which
    /// CommonMark does not produce) is dropped.
    fn block(&mut self, b: Block) {
        match self.top() {
            Some(Frame::Root(v)) => {
                v.push(b);
                self.after_title = false;
            }
            Some(Frame::Quote(v)) => v.push(b),
            Some(Frame::Item(v, run)) => {
                if !run.is_empty() {
                    v.push(Block::Para(inlines(std::mem::take(run))));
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
                let proof = matches!(&kind, CodeBlockKind::Fenced(info) if is_quatlab_info(info));
                if proof {
                    self.proof_blocks += 1;
                }
                Frame::Code {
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
            Tag::Paragraph => Frame::Paragraph(Vec::new()),
            Tag::Heading { level, .. } => Frame::Heading(level_of(level), Vec::new(), line),
            Tag::BlockQuote(_) => Frame::Quote(Vec::new()),
            Tag::HtmlBlock => Frame::Html(String::new()),
            Tag::List(start) => Frame::List {
                start,
                items: Vec::new(),
            },
            Tag::Item => Frame::Item(Vec::new(), Vec::new()),
            Tag::Table(aligns) => Frame::Table {
                align: aligns.into_iter().map(align_of).collect(),
                head: Vec::new(),
                rows: Vec::new(),
            },
            Tag::TableHead => Frame::Head(Vec::new()),
            Tag::TableRow => Frame::Row(Vec::new()),
            Tag::TableCell => Frame::Cell(Vec::new()),
            Tag::Emphasis => Frame::Emphasis(Vec::new()),
            Tag::Strong => Frame::Strong(Vec::new()),
            Tag::Link { dest_url, .. } => Frame::Link(dest_url.to_string(), Vec::new()),
            Tag::Image { dest_url, .. } => Frame::Image(dest_url.to_string(), Vec::new()),
            _ => Frame::Transparent,
        };
        if matches!(frame, Frame::Transparent) {
            self.transparent += 1;
        }
        self.stack.push(frame);
    }

    fn end(&mut self, range: &Range<usize>) {
        if self.stack.len() <= 1 {
            return;
        }
        let Some(frame) = self.stack.pop() else {
            return;
        };
        match frame {
            Frame::Root(_) => {}
            Frame::Transparent => self.transparent = self.transparent.saturating_sub(1),
            Frame::Heading(level, run, line) => {
                let text = plain(&run).trim().to_string();
                let content = inlines(run);
                if matches!(self.top(), Some(Frame::Root(_))) {
                    if level == 1 && self.title.is_none() {
                        self.title = Some(Title {
                            content,
                            text,
                            line,
                        });
                        self.after_title = true;
                        return;
                    }
                    self.headings.push((level, line, text));
                }
                self.block(Block::Heading { level, content });
            }
            Frame::Paragraph(content) => {
                // `$$…$$` is displayed wherever it stands, as in TeX: a paragraph that holds one
                // is the text before it, the display, and the text after it.
                let mut run: Vec<Piece> = Vec::new();
                for p in content {
                    match p {
                        Piece {
                            inline: Inline::Math(m),
                            kind: Kind::Display,
                            ..
                        } => {
                            let text = std::mem::take(&mut run);
                            self.text_block(text);
                            self.block(Block::Display(m));
                        }
                        other => run.push(other),
                    }
                }
                self.text_block(run);
            }
            Frame::List { start, items } => self.block(Block::List {
                style: start.map_or(ListStyle::Bullet, ListStyle::Numbered),
                items,
            }),
            Frame::Item(mut blocks, run) => {
                if !run.is_empty() {
                    blocks.push(Block::Para(inlines(run)));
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
            Frame::Quote(blocks) => self.block(Block::Quote(blocks)),
            Frame::Table { align, head, rows } => self.block(Block::Table { align, head, rows }),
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
                Some(Frame::Head(cells) | Frame::Row(cells)) => cells.push(inlines(content)),
                _ => {
                    for p in content {
                        self.inline(p);
                    }
                }
            },
            Frame::Code {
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
                    self.proofs.push(ProofBlock {
                        start_line: line,
                        end_line: end_line.max(line),
                        lines,
                        text,
                    });
                    Block::ProofSlot(self.proofs.len() - 1)
                } else {
                    Block::Code { text, error: false }
                };
                self.block(b);
            }
            Frame::Html(html) => self.block(Block::Html(html)),
            Frame::Emphasis(c) => {
                let text = plain(&c);
                self.inline(Piece::new(Inline::Emph(inlines(c)), text));
            }
            Frame::Strong(c) => {
                let text = plain(&c);
                self.inline(Piece::new(Inline::Strong(inlines(c)), text));
            }
            Frame::Link(url, c) => {
                let text = plain(&c);
                let content = inlines(c);
                self.inline(Piece::new(Inline::Link { url, content }, text));
            }
            Frame::Image(url, c) => {
                let alt = plain(&c);
                self.inline(Piece::new(
                    Inline::Image {
                        url,
                        alt: alt.clone(),
                    },
                    alt,
                ));
            }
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
    /// block quote blanked on continuation lines), where it is parsed and typeset; what does
    /// not parse is an error of the document and is shown as written.
    fn math(&mut self, text: CowStr<'s>, display: bool, range: &Range<usize>) {
        let delim = if display { 2 } else { 1 };
        let whole = self.src.get(range.clone()).unwrap_or("");
        let d = "$".repeat(delim);
        let inner = if whole.len() >= 2 * delim && whole.starts_with(&d) && whole.ends_with(&d) {
            range.start + delim..range.end - delim
        } else {
            range.clone()
        };
        let src = self.src;
        let buf = self
            .math
            .get_or_insert_with(|| String::from_utf8(blank(src)).unwrap_or_default());
        let inner_src = src.get(inner.clone()).unwrap_or("");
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
            // The blanked text is spaces where the math goes, so both ends are characters'.
            if let Some(s) = src.get(from..to) {
                if buf.is_char_boundary(from) && buf.is_char_boundary(to) && to <= buf.len() {
                    buf.replace_range(from..to, s);
                }
            }
            offset += src_line.len() + 1;
        }
        let span = if range.len() >= 2 * delim {
            Span::new(range.start + delim, range.end - delim)
        } else {
            Span::new(range.start, range.end)
        };
        let (f, arrows, mut diags) = parse_with_arrows(buf.as_str(), span);
        self.errors.append(&mut diags);
        let node = math_node(f, &arrows, &text);
        self.inline(Piece {
            kind: if display { Kind::Display } else { Kind::Other },
            ..Piece::new(Inline::Math(node), text.trim())
        });
    }
}

/// Prose math typeset: the parsed formula (its arrows between the formulas they join), or
/// the text as written when it did not parse.
fn math_node(f: Option<Formula>, arrows: &Arrows, text: &str) -> Node {
    match f {
        Some(f) if arrows.is_empty() => formula_node(&f),
        Some(f) => {
            let mut row = vec![formula_node(&f)];
            for (arrow, g) in arrows {
                row.push(Node::Op((*arrow).to_string()));
                row.push(formula_node(g));
            }
            Node::Row(row)
        }
        None => Node::Tex(text.to_string()),
    }
}

impl Document {
    /// Reads a Markdown text (see the module documentation). Never fails: a text without a
    /// `quatlab` block is a document with [`Document::proof_blocks`] zero.
    pub fn parse(src: &str) -> Document {
        read(src).0
    }

    /// The `quatlab` blocks in order (also those inside lists and block quotes); the
    /// [`Block::ProofSlot`]s of [`Document::blocks`] index them.
    pub fn proof_blocks(&self) -> &[ProofBlock] {
        &self.proofs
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
        let mut out = Document {
            proof: src.to_string(),
            proof_blocks: 0,
            title: None,
            source: None,
            blocks: Vec::new(),
            proofs: Vec::new(),
            errors: Vec::new(),
            sections: Vec::new(),
        };
        let mut para: Vec<&str> = Vec::new();
        let mut proof: Option<(usize, usize)> = None;
        let flush_para = |para: &mut Vec<&str>, out: &mut Document| {
            if para.is_empty() {
                return;
            }
            let text = para.join("\n");
            para.clear();
            let mut d = Document::parse(&text);
            renumber_slots(&mut d.blocks, out.proofs.len());
            out.blocks.append(&mut d.blocks);
            out.proofs.append(&mut d.proofs);
        };
        let flush_proof = |proof: &mut Option<(usize, usize)>, out: &mut Document| {
            if let Some((a, b)) = proof.take() {
                out.blocks.push(Block::ProofSlot(out.proofs.len()));
                out.proofs.push(ProofBlock {
                    start_line: a,
                    end_line: b,
                    lines: a..b + 1,
                    text: lines[a - 1..b].join("\n"),
                });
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
                        flush_para(&mut para, &mut out);
                        continue;
                    }
                    flush_proof(&mut proof, &mut out);
                    para.push(t);
                }
                _ if l.trim().is_empty() => flush_para(&mut para, &mut out),
                _ => {
                    flush_para(&mut para, &mut out);
                    proof = Some(proof.map_or((n, n), |(a, _)| (a, n)));
                }
            }
        }
        flush_para(&mut para, &mut out);
        flush_proof(&mut proof, &mut out);
        out.proof_blocks = out.proofs.len();
        out
    }
}

/// Adds `by` to the index of every proof slot in `blocks` (in lists and quotes too).
fn renumber_slots(blocks: &mut [Block], by: usize) {
    let mut todo: Vec<&mut Block> = blocks.iter_mut().collect();
    while let Some(b) = todo.pop() {
        match b {
            Block::ProofSlot(n) => *n += by,
            Block::Quote(bs) => todo.extend(bs.iter_mut()),
            Block::List { items, .. } => todo.extend(items.iter_mut().flatten()),
            _ => {}
        }
    }
}

/// Reads a Markdown text: the document, and the plain text of its last paragraph.
fn read(src: &str) -> (Document, String) {
    let mut b = Builder {
        src,
        line_starts: std::iter::once(0)
            .chain(src.match_indices('\n').map(|(i, _)| i + 1))
            .collect(),
        stack: vec![Frame::Root(Vec::new())],
        transparent: 0,
        proof: blank(src),
        proof_blocks: 0,
        proofs: Vec::new(),
        math: None,
        errors: Vec::new(),
        title: None,
        after_title: false,
        source: None,
        headings: Vec::new(),
        last_plain: String::new(),
    };
    for (ev, range) in Parser::new_ext(src, markdown_options()).into_offset_iter() {
        match ev {
            Event::Start(tag) => b.start(tag, &range),
            Event::End(_) => b.end(&range),
            Event::Text(t) => {
                if !b.code_text(&t, &range) {
                    if let Some(Frame::Html(h)) = b.stack.last_mut() {
                        h.push_str(&t);
                    } else {
                        b.inline(Piece::text(&t));
                    }
                }
            }
            Event::Code(t) => b.inline(Piece::new(Inline::Code(t.to_string()), t.as_ref())),
            Event::InlineMath(t) => b.math(t, false, &range),
            Event::DisplayMath(t) => b.math(t, true, &range),
            Event::Html(h) => match b.stack.last_mut() {
                Some(Frame::Html(s)) => s.push_str(&h),
                _ => b.block(Block::Html(h.to_string())),
            },
            Event::InlineHtml(h) => b.inline(Piece::new(Inline::Html(h.to_string()), "")),
            Event::SoftBreak => b.inline(Piece::line_break(Inline::Text(" ".to_string()))),
            Event::HardBreak => b.inline(Piece::line_break(Inline::Break)),
            Event::Rule => b.block(Block::Rule),
            Event::FootnoteReference(_) | Event::TaskListMarker(_) => {}
        }
    }
    // Close anything left open (pulldown-cmark closes every container, so this is only a
    // safeguard).
    while b.stack.len() > 1 {
        b.end(&(src.len()..src.len()));
    }
    let blocks = match b.stack.pop() {
        Some(Frame::Root(v)) => v,
        _ => Vec::new(),
    };
    let mut errors = b.errors;
    errors.sort_by_key(|d| (d.span.start, d.span.end));
    let level = b.headings.iter().map(|(l, _, _)| *l).min();
    let sections = b
        .headings
        .into_iter()
        .filter(|(l, _, _)| Some(*l) == level)
        .map(|(_, line, text)| (line, text))
        .collect();
    let proof = String::from_utf8(b.proof).unwrap_or_else(|e| {
        // Only whole characters are copied, so this cannot happen; blank the text rather
        // than fail.
        String::from_utf8_lossy(e.as_bytes()).into_owned()
    });
    let doc = Document {
        proof,
        proof_blocks: b.proof_blocks,
        title: b.title,
        source: b.source,
        blocks,
        proofs: b.proofs,
        errors,
        sections,
    };
    (doc, b.last_plain)
}

/// A one-line text of a plain proof file (a `title:`, a `section:`) as inline content, and as
/// plain text (math as written, markup left out): a text with `$…$` is read as CommonMark, so
/// its math is typeset; any other text stays as it is.
pub fn inline_markup(s: &str) -> (Vec<Inline>, String) {
    if s.contains('$') {
        let (d, plain) = read(s);
        if let [Block::Para(content)] = &d.blocks[..] {
            return (content.clone(), plain);
        }
    }
    (vec![Inline::Text(s.to_string())], s.to_string())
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
                        out.push(Inline::Math(formula_node(&f)))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doc::formula::formula;
    use crate::lang::SourceMap;

    /// The math of some inline content (not inside emphasis or links).
    fn maths(content: &[Inline]) -> Vec<&Node> {
        content
            .iter()
            .filter_map(|i| match i {
                Inline::Math(m) => Some(m),
                _ => None,
            })
            .collect()
    }

    /// The text of some inline content without math or markup.
    fn text_of(content: &[Inline]) -> String {
        content
            .iter()
            .filter_map(|i| match i {
                Inline::Text(t) => Some(t.as_str()),
                _ => None,
            })
            .collect()
    }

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
        assert!(matches!(&d.blocks[0], Block::Para(_)));
        assert!(matches!(&d.blocks[1], Block::Heading { level: 2, .. }));
        assert!(matches!(&d.blocks[2], Block::Heading { level: 1, .. }));
        assert_eq!(d.sections, [(8, "Not the title".to_string())]);
        // The title's math is parsed and typeset.
        let math: Vec<&Node> = d.title.iter().flat_map(|t| maths(&t.content)).collect();
        assert_eq!(math, [&formula("q*")]);
    }

    #[test]
    fn source_line_with_more_prose_after_it() {
        let d = Document::parse("# T\nsource: S\nmore prose\n");
        assert_eq!(d.source.as_deref(), Some("S"));
        assert_eq!(
            d.blocks,
            [Block::Para(vec![Inline::Text("more prose".into())])]
        );
        // The source line may hold markup; its plain text is the source.
        let d = Document::parse("# T\nsource: *Lecture* $q$\n\nText.\n");
        assert_eq!(d.source.as_deref(), Some("Lecture q"));
        assert_eq!(d.blocks.len(), 1);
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
                Block::Para(_) => "p",
                Block::Display(_) => "display",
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
                Block::Para(content) => Some(text_of(content)),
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
        assert_eq!(d.blocks[1], Block::Display(formula("|p q|² = |p|² |q|²")));
        let Block::Para(content) = &d.blocks[0] else {
            panic!()
        };
        let want = [
            formula("q p q*"),
            formula("|u| = 1"),
            formula("(p q)* = q* p*"),
        ];
        assert_eq!(maths(content), want.iter().collect::<Vec<_>>());
        // The one that does not parse is shown as written.
        let Block::Para(content) = &d.blocks[2] else {
            panic!()
        };
        assert_eq!(maths(content), [&Node::Tex("(a + b".into())]);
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
            style: ListStyle::Bullet,
            items,
        } = &d.blocks[0]
        else {
            panic!("{:?}", d.blocks[0])
        };
        assert_eq!(items.len(), 2);
        assert!(matches!(
            &items[1][..],
            [Block::Para(c)] if matches!(&c[..], [Inline::Strong(_), Inline::Text(_), Inline::Emph(_)])
        ));
        assert!(matches!(
            &d.blocks[1],
            Block::List {
                style: ListStyle::Numbered(1),
                ..
            }
        ));
        let Block::Table { align, head, rows } = &d.blocks[2] else {
            panic!("{:?}", d.blocks[2])
        };
        assert_eq!(align, &[Align::Left, Align::Right]);
        assert_eq!(head.len(), 2);
        assert_eq!(rows[0][0], [Inline::Math(formula("x"))]);
        assert!(matches!(&d.blocks[3], Block::Para(content)
            if matches!(content.as_slice(), [Inline::Link { url, .. }] if url == "http://example.org")));
        assert!(matches!(&d.blocks[4], Block::Rule));
    }

    #[test]
    fn a_proof_files_comments_are_prose_between_its_blocks() {
        let src = "# The $q q*$ product.\n# Second line.\n\nquaternion q\n# ----\n# Now a claim:\nclaim q** = q\n# within the chain\n  = q\n# ```quatlab\n# claim 1 = 1\n# ```\nclaim 1 = 1\n";
        let d = Document::of_proof(src);
        let slots: Vec<Option<usize>> = d
            .blocks
            .iter()
            .map(|b| match b {
                Block::ProofSlot(n) => Some(*n),
                _ => None,
            })
            .collect();
        // A fence written in comments is a block of its own, numbered after the ones before.
        assert_eq!(slots, [None, Some(0), None, Some(1), Some(2), Some(3)]);
        assert_eq!(d.proof_blocks, 4);
        let at: Vec<(usize, usize)> = d
            .proof_blocks()
            .iter()
            .map(|b| (b.start_line, b.end_line))
            .collect();
        assert_eq!(at[..2], [(4, 4), (7, 9)]);
        assert_eq!(at[3], (13, 13));
        assert_eq!(d.proof_blocks()[2].text, "claim 1 = 1");
        let Block::Para(first) = &d.blocks[0] else {
            panic!("{:?}", d.blocks)
        };
        assert_eq!(maths(first), [&formula("q q*")]);
        assert_eq!(text_of(first), "The  product. Second line.");
    }

    #[test]
    fn one_line_markup_is_inlines_and_plain_text() {
        let (content, plain) = inline_markup("The *conjugate* $q*$");
        assert_eq!(plain, "The conjugate q*");
        assert_eq!(maths(&content), [&formula("q*")]);
        let (content, plain) = inline_markup("No *math* here");
        assert_eq!(content, [Inline::Text("No *math* here".into())]);
        assert_eq!(plain, "No *math* here");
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
