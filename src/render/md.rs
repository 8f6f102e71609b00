//! The Markdown writer: text with `$…$` and `$$…$$` math (LaTeX inside), as GitHub and
//! pandoc render it, and the figures as SVG images: files beside the Markdown file
//! ([`write_with_files`]), or `data:` URLs when there is no file to put them beside.

use super::math::latex;
use crate::doc::{Block, Detail, Document, GroupKind, Inline, ListStyle, StepRow, Tone};
use std::fmt::Write;

/// Escapes the characters Markdown would read as markup in running text.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if matches!(
            c,
            '\\' | '`' | '*' | '_' | '[' | ']' | '<' | '>' | '#' | '$' | '|'
        ) {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// Inline code, with a fence longer than any run of backticks inside.
fn code(s: &str) -> String {
    let longest = s.split(|c| c != '`').map(str::len).max().unwrap_or(0);
    let fence = "`".repeat(longest + 1);
    format!("{fence} {s} {fence}")
}

/// The document as Markdown.
pub fn write(d: &Document) -> String {
    let mut out = format!("# {}\n\n", inlines(&d.heading));
    if !d.subtitle.is_empty() {
        let _ = writeln!(out, "{}\n", inlines(&d.subtitle));
    }
    blocks(&mut out, &d.blocks);
    out
}

fn inlines(content: &[Inline]) -> String {
    let mut out = String::new();
    for i in content {
        match i {
            Inline::Text(t) => out.push_str(&esc(t)),
            Inline::Math(n) => {
                let _ = write!(out, "${}$", latex(n));
            }
            Inline::Num(t) | Inline::Code(t) => out.push_str(&code(t)),
            Inline::Emph(c) => {
                let _ = write!(out, "*{}*", inlines(c));
            }
            Inline::Strong(c) => {
                let _ = write!(out, "**{}**", inlines(c));
            }
            // Anchors inside the document do not survive every Markdown renderer: the text
            // alone says where to look.
            Inline::Link { url, content } if url.starts_with('#') => {
                out.push_str(&inlines(content))
            }
            Inline::Link { url, content } => {
                let _ = write!(out, "[{}](<{url}>)", inlines(content));
            }
            Inline::Image { url, alt } => {
                let _ = write!(out, "![{}](<{url}>)", esc(alt));
            }
            Inline::Mark { tone, mark, words } => {
                if *tone == Tone::Ok {
                    out.push_str(mark);
                } else {
                    let _ = write!(out, "**{mark} {}**", esc(words));
                }
            }
            Inline::Break => out.push_str("\\\n"),
            Inline::Html(h) => out.push_str(h),
        }
    }
    out
}

/// `text` with every line after the first indented by `n` spaces.
fn hang(text: &str, n: usize) -> String {
    let pad = " ".repeat(n);
    let mut out = String::new();
    for (k, l) in text.trim_end().split('\n').enumerate() {
        if k > 0 {
            out.push('\n');
            if !l.is_empty() {
                out.push_str(&pad);
            }
        }
        out.push_str(l);
    }
    out
}

/// Blocks in order; consecutive steps are one aligned display.
fn blocks(out: &mut String, bs: &[Block]) {
    let mut i = 0;
    while i < bs.len() {
        let mut run = Vec::new();
        while let Some(Block::Step(s)) = bs.get(i) {
            run.push(s);
            i += 1;
        }
        if run.is_empty() {
            block(out, &bs[i]);
            i += 1;
        } else {
            chain(out, &run);
        }
    }
}

fn render(bs: &[Block]) -> String {
    let mut s = String::new();
    blocks(&mut s, bs);
    s
}

fn block(out: &mut String, b: &Block) {
    match b {
        Block::Heading { level, content } => {
            let _ = writeln!(
                out,
                "{} {}\n",
                "#".repeat(*level as usize),
                inlines(content)
            );
        }
        Block::Para(c) | Block::Note(c) => {
            let _ = writeln!(out, "{}\n", inlines(c));
        }
        Block::Display(n) => {
            let _ = writeln!(out, "$$ {} $$\n", latex(n));
        }
        Block::List { style, items } => {
            for (k, item) in items.iter().enumerate() {
                let marker = match style {
                    ListStyle::Bullet => "-".to_string(),
                    ListStyle::Numbered(n) => format!("{}.", n + k as u64),
                    ListStyle::Letters => format!("({})", (b'a' + (k % 26) as u8) as char),
                };
                let body = render(item);
                let _ = writeln!(out, "{marker} {}\n", hang(&body, marker.len() + 1));
            }
        }
        Block::Quote(bs) => {
            for l in render(bs).trim_end().split('\n') {
                let _ = writeln!(out, ">{}{l}", if l.is_empty() { "" } else { " " });
            }
            out.push('\n');
        }
        Block::Table { align, head, rows } => {
            let row = |cells: &[Vec<Inline>]| {
                let c: Vec<String> = cells.iter().map(|c| inlines(c)).collect();
                format!("| {} |\n", c.join(" | "))
            };
            out.push_str(&row(head));
            let rules: Vec<&str> = (0..head.len())
                .map(|k| match align.get(k) {
                    Some(crate::doc::Align::Left) => ":---",
                    Some(crate::doc::Align::Center) => ":---:",
                    Some(crate::doc::Align::Right) => "---:",
                    _ => "---",
                })
                .collect();
            let _ = writeln!(out, "| {} |", rules.join(" | "));
            for r in rows {
                out.push_str(&row(r));
            }
            out.push('\n');
        }
        Block::Code { text, .. } => {
            let longest = text.split(|c| c != '`').map(str::len).max().unwrap_or(0);
            let fence = "`".repeat(longest.max(2) + 1);
            let _ = writeln!(out, "{fence}text\n{}\n{fence}\n", text.trim_end());
        }
        Block::Html(h) => {
            let _ = writeln!(out, "{}\n", h.trim_end());
        }
        Block::Rule => out.push_str("---\n\n"),
        Block::Step(s) => chain(out, &[s]),
        // A common mistake stands apart, as a block quote.
        Block::Group {
            kind: GroupKind::Mistake,
            blocks: bs,
            ..
        } => block(out, &Block::Quote(bs.clone())),
        Block::Group {
            kind, blocks: bs, ..
        } => {
            if *kind == GroupKind::Key {
                out.push_str("<div style=\"page-break-before: always\"></div>\n\n");
            }
            blocks(out, bs);
        }
        Block::Figure { id, figure } => figure_block(out, id, figure),
        Block::Detail(d) => detail(out, d),
        Block::ProofSlot(_) => {}
    }
}

/// The name prefix of the SVG files and the files (name, contents) drawn so far.
type FigureFiles = Option<(String, Vec<(String, String)>)>;

thread_local! {
    /// While [`write_with_files`] runs: the name prefix of the SVG files and the files drawn so
    /// far. Otherwise `None`, and figures are embedded as `data:` URLs.
    static FIGURE_FILES: std::cell::RefCell<FigureFiles> =
        const { std::cell::RefCell::new(None) };
}

/// The document as Markdown with each figure in an SVG file of its own: returns the Markdown,
/// whose images point at `PREFIX-ID.svg` (a name relative to the Markdown file), and each
/// file's name and contents, to be written beside it.
pub fn write_with_files(d: &Document, prefix: &str) -> (String, Vec<(String, String)>) {
    FIGURE_FILES.with(|f| *f.borrow_mut() = Some((prefix.to_string(), Vec::new())));
    let text = write(d);
    let files = FIGURE_FILES
        .with(|f| f.borrow_mut().take())
        .map(|(_, files)| files)
        .unwrap_or_default();
    (text, files)
}

/// A figure: an image (an SVG file beside the Markdown, or a `data:` URL) and its caption.
fn figure_block(out: &mut String, id: &str, figure: &crate::figure::Figure) {
    let svg = match super::figures::svg(figure) {
        Ok(svg) => svg,
        Err(e) => {
            let _ = writeln!(out, "```text\n{e}\n```\n");
            return;
        }
    };
    let url = FIGURE_FILES.with(|f| match f.borrow_mut().as_mut() {
        Some((prefix, files)) => {
            let name = format!("{prefix}-{id}.svg");
            files.push((name.clone(), svg.clone()));
            name
        }
        None => format!("data:image/svg+xml;base64,{}", base64(svg.as_bytes())),
    });
    let _ = writeln!(
        out,
        "![{}](<{url}>)\n\n*{}*\n",
        esc(&figure.title),
        esc(&figure.caption)
    );
}

/// Text for LaTeX's `\text{…}` in a display: words escaped, formulas as `$…$`.
fn text_mode(content: &[Inline]) -> String {
    let mut out = String::new();
    for i in content {
        match i {
            Inline::Text(t) | Inline::Num(t) | Inline::Code(t) => {
                for c in t.chars() {
                    match c {
                        '\\' => out.push_str("\\backslash "),
                        '{' | '}' | '#' | '%' | '&' | '$' | '_' => {
                            out.push('\\');
                            out.push(c);
                        }
                        '^' | '~' => out.push(' '),
                        c => out.push(c),
                    }
                }
            }
            Inline::Math(n) => {
                let _ = write!(out, "${}$", latex(n));
            }
            Inline::Emph(c) | Inline::Strong(c) | Inline::Link { content: c, .. } => {
                out.push_str(&text_mode(c));
            }
            Inline::Mark { tone, mark, words } => {
                out.push_str(mark);
                if *tone != Tone::Ok {
                    out.push(' ');
                    out.push_str(&text_mode(&[Inline::Text(words.clone())]));
                }
            }
            Inline::Image { alt, .. } => out.push_str(&text_mode(&[Inline::Text(alt.clone())])),
            Inline::Break | Inline::Html(_) => out.push(' '),
        }
    }
    out
}

/// Steps as one `$$\begin{aligned}…\end{aligned}$$` display: the left side on the first row,
/// the relations aligned, the reason and the mark to the right of each row. A step with notes,
/// a diagnostic or instructor detail ends its display; its notes follow as a list.
fn chain(out: &mut String, run: &[&StepRow]) {
    let mut rows: Vec<String> = Vec::new();
    let end = |out: &mut String, rows: &mut Vec<String>| {
        if !rows.is_empty() {
            let _ = writeln!(
                out,
                "$$\n\\begin{{aligned}}\n{}\n\\end{{aligned}}\n$$\n",
                rows.join(" \\\\\n")
            );
            rows.clear();
        }
    };
    for s in run {
        let mut mark = format!("\\text{{{}}}", text_mode(&s.verdict));
        if let Some(l) = s.line {
            let _ = write!(mark, "\\quad\\text{{line {l}}}");
        }
        match &s.formula {
            Some(n) => {
                let lhs = s.lhs.as_ref().map(latex).unwrap_or_default();
                let mut row = format!("{lhs} &{}", latex(n));
                if !s.reason.is_empty() {
                    let _ = write!(row, " &&\\text{{{}}}", text_mode(&s.reason));
                }
                let _ = write!(row, " &&{mark}");
                rows.push(row);
            }
            None => {
                end(out, &mut rows);
                if let Some(c) = &s.code {
                    let _ = writeln!(out, "{}\n", code(c));
                }
                let line = s.line.map(|l| format!("line {l}: ")).unwrap_or_default();
                let _ = writeln!(out, "- {line}{}\n", inlines(&s.verdict));
            }
        }
        if s.notes.is_empty() && s.diagnostic.is_none() && s.detail.is_none() {
            continue;
        }
        end(out, &mut rows);
        for n in &s.notes {
            let _ = writeln!(out, "- {}", inlines(n));
        }
        if !s.notes.is_empty() {
            out.push('\n');
        }
        if let Some(d) = &s.diagnostic {
            let _ = writeln!(out, "```text\n{d}\n```\n");
        }
        if let Some(d) = &s.detail {
            detail(out, d);
        }
    }
    end(out, &mut rows);
}

fn detail(out: &mut String, d: &Detail) {
    let _ = writeln!(out, "- {}:", esc(&d.summary));
    for (label, value) in &d.rows {
        let _ = writeln!(out, "  - {}: {}", esc(label), inlines(value));
    }
    out.push('\n');
}

/// Standard base64 with padding.
pub(crate) fn base64(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (k, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            out.push(if k <= chunk.len() {
                T[(n >> shift) as usize & 63] as char
            } else {
                '='
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::base64;

    #[test]
    fn base64_is_the_rfc_4648_alphabet_with_padding() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foob"), "Zm9vYg==");
        assert_eq!(base64(b"fooba"), "Zm9vYmE=");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64(&[0xfb, 0xff]), "+/8=");
    }
}
