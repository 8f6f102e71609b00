//! The HTML writer: one self-contained file, with every formula in native MathML and the
//! figures as inline SVG. There are no scripts and nothing is fetched. The instructor detail
//! of a step sits in a collapsed `<details>`.

use super::math::{chain_fit, mathml_broken, reason_fits, width_em, xml_escape as esc};
use crate::doc::layout::capitalise;
use crate::doc::{Block, Detail, Document, GroupKind, Inline, ListStyle, StepRow, Tone};
use std::fmt::Write;

/// The style sheet (`handout.css`), the one place for the document's CSS; the embedded math
/// font's `@font-face` follows it.
const STYLE: &str = include_str!("handout.css");

/// The width (in em) of a chain's rows at a 1000 px window: left side, relation and right
/// side, reason and mark; a right side breaks where the row would be wider.
const ROW_EM: f32 = 37.0;
/// The width (in em) the reasons of a chain take from its rows.
const REASON_EM: f32 = 10.0;
/// A left side wider than this (in em) has a row of its own, the chain below it.
const LHS_EM: f32 = 13.0;
/// The width (in em) of a displayed formula's box.
const WIDE_EM: f32 = 30.0;

/// A displayed formula: display style (full-size fractions), broken to `max_em`.
fn display_math(n: &crate::doc::formula::Node, max_em: f32) -> String {
    mathml_broken(n, max_em).replacen("<math", "<math displaystyle=\"true\"", 1)
}

/// The document as one HTML file.
pub fn write(d: &Document) -> String {
    let mut out = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<link rel=\"icon\" href=\"data:,\">\n<title>{}</title>\n<style>{STYLE}{}</style>\n</head>\n<body>\n",
        esc(&d.title),
        super::font::style()
    );
    let _ = writeln!(
        out,
        "<header>\n<h1>{}</h1>\n<p class=\"sub\">{}</p>\n</header>",
        inlines(&d.heading),
        inlines(&d.subtitle)
    );
    blocks(&mut out, &d.blocks);
    out.push_str("</body>\n</html>\n");
    out
}

fn inlines(content: &[Inline]) -> String {
    let mut out = String::new();
    for i in content {
        match i {
            Inline::Text(t) => out.push_str(&esc(t)),
            Inline::Math(n) => out.push_str(&mathml_broken(n, WIDE_EM)),
            Inline::Num(t) => {
                let _ = write!(out, "<span class=\"num\">{}</span>", esc(t));
            }
            Inline::Code(t) => {
                let _ = write!(out, "<code>{}</code>", esc(t));
            }
            Inline::Emph(c) => {
                let _ = write!(out, "<em>{}</em>", inlines(c));
            }
            Inline::Strong(c) => {
                let _ = write!(out, "<strong>{}</strong>", inlines(c));
            }
            Inline::Link { url, content } => {
                let _ = write!(out, "<a href=\"{}\">{}</a>", esc(url), inlines(content));
            }
            Inline::Image { url, alt } => {
                let _ = write!(out, "<img src=\"{}\" alt=\"{}\">", esc(url), esc(alt));
            }
            Inline::Mark { tone, mark, words } => {
                let _ = write!(
                    out,
                    "<span class=\"mark {}\" title=\"{}\">{}</span>",
                    tone.class(),
                    esc(words),
                    esc(mark)
                );
                if *tone != Tone::Ok {
                    let _ = write!(out, " {}", esc(words));
                }
            }
            Inline::Break => out.push_str("<br>"),
            Inline::Html(h) => out.push_str(h),
        }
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

fn block(out: &mut String, b: &Block) {
    match b {
        Block::Heading { level, content } => {
            let _ = writeln!(out, "<h{level}>{}</h{level}>", inlines(content));
        }
        Block::Para(c) => {
            let _ = writeln!(out, "<p>{}</p>", inlines(c));
        }
        Block::Note(c) => {
            let _ = writeln!(out, "<p class=\"note\">{}</p>", inlines(c));
        }
        Block::Display(n) => {
            let _ = writeln!(
                out,
                "<div class=\"formula\">{}</div>",
                display_math(n, WIDE_EM)
            );
        }
        Block::List { style, items } => {
            let open = match style {
                ListStyle::Bullet => "<ul>".to_string(),
                ListStyle::Numbered(1) => "<ol>".to_string(),
                ListStyle::Numbered(n) => format!("<ol start=\"{n}\">"),
                ListStyle::Letters => "<ol class=\"parts\">".to_string(),
            };
            out.push_str(&open);
            out.push('\n');
            for item in items {
                out.push_str("<li>");
                match item.as_slice() {
                    [Block::Para(c)] => out.push_str(&inlines(c)),
                    _ => blocks(out, item),
                }
                out.push_str("</li>\n");
            }
            out.push_str(if *style == ListStyle::Bullet {
                "</ul>\n"
            } else {
                "</ol>\n"
            });
        }
        Block::Quote(bs) => {
            out.push_str("<blockquote>\n");
            blocks(out, bs);
            out.push_str("</blockquote>\n");
        }
        Block::Table { head, rows, .. } => {
            out.push_str("<table class=\"prose\">\n<tr>");
            for c in head {
                let _ = write!(out, "<th>{}</th>", inlines(c));
            }
            out.push_str("</tr>\n");
            for r in rows {
                out.push_str("<tr>");
                for c in r {
                    let _ = write!(out, "<td>{}</td>", inlines(c));
                }
                out.push_str("</tr>\n");
            }
            out.push_str("</table>\n");
        }
        Block::Code { text, error } => {
            let class = if *error { " class=\"error\"" } else { "" };
            let _ = writeln!(out, "<pre{class}>{}</pre>", esc(text));
        }
        Block::Html(h) => out.push_str(h),
        Block::Rule => out.push_str("<hr>\n"),
        Block::Step(s) => chain(out, &[s]),
        Block::Group {
            kind,
            id,
            blocks: bs,
        } => {
            let (tag, class) = match kind {
                GroupKind::Errata => ("section", "errata"),
                GroupKind::Article => ("article", ""),
                GroupKind::Claim => ("div", "claim"),
                GroupKind::Show => ("div", "show"),
                GroupKind::Context => ("div", "context"),
                GroupKind::Mistake => ("div", "common-mistake"),
                GroupKind::Key => ("section", "key"),
            };
            out.push('<');
            out.push_str(tag);
            if let Some(id) = id {
                let _ = write!(out, " id=\"{}\"", esc(id));
            }
            if !class.is_empty() {
                let _ = write!(out, " class=\"{class}\"");
            }
            out.push_str(">\n");
            blocks(out, bs);
            let _ = writeln!(out, "</{tag}>");
        }
        Block::Figure { id, figure } => {
            let drawing = match super::figures::svg(figure) {
                Ok(svg) => svg.trim().to_string(),
                Err(e) => format!("<pre class=\"error\">{}</pre>", esc(&e.to_string())),
            };
            let _ = writeln!(
                out,
                "<figure id=\"{}\">\n{drawing}\n<figcaption>{}</figcaption>\n</figure>",
                esc(id),
                esc(&figure.caption)
            );
        }
        Block::Detail(d) => detail(out, d),
        Block::ProofSlot(_) => {}
    }
}

/// Steps as one aligned display, a grid of rows: the left side (on the first row), the
/// relation and right side, the reason, and the mark at the margin; notes and instructor
/// detail under their row.
fn chain(out: &mut String, run: &[&StepRow]) {
    // A long left side has a row of its own when the rows would not fit beside it.
    let (wide, row_em, rhs_em) = chain_fit(run, ROW_EM, REASON_EM, LHS_EM, width_em);
    out.push_str(if wide {
        "<div class=\"chain wide\">\n"
    } else {
        "<div class=\"chain\">\n"
    });
    for s in run {
        let tone = s.tone.class();
        let lhs = s
            .lhs
            .as_ref()
            .map(|n| display_math(n, row_em))
            .unwrap_or_default();
        let _ = write!(
            out,
            "<div class=\"step {tone}{}\" id=\"{}\">{lhs}</div>",
            if wide && s.lhs.is_some() { " wide" } else { "" },
            esc(&s.id)
        );
        let _ = write!(out, "<div class=\"rhs {tone}\">");
        match (&s.formula, &s.code) {
            (Some(n), _) => out.push_str(&display_math(n, rhs_em)),
            (None, Some(c)) => {
                let _ = write!(out, "<code>{}</code>", esc(c));
            }
            (None, None) => {}
        }
        // The mark stays at the margin; what a long mark means is said under its row.
        let mut verdict = Vec::new();
        let mut said = Vec::new();
        for i in &s.verdict {
            match i {
                Inline::Mark { tone, mark, words } if *tone != Tone::Ok && words.len() > 12 => {
                    verdict.push(Inline::Html(format!(
                        "<span class=\"mark {}\" title=\"{}\">{}</span>",
                        tone.class(),
                        esc(words),
                        esc(mark)
                    )));
                    said.push(words.clone());
                }
                other => verdict.push(other.clone()),
            }
        }
        // A reason with a formula wider than its column is said under the row.
        let beside = reason_fits(&s.reason, REASON_EM);
        let _ = write!(
            out,
            "</div><div class=\"why {tone}\">{}</div><p class=\"verdict {tone}\">{}",
            if beside {
                inlines(&s.reason)
            } else {
                String::new()
            },
            inlines(&verdict)
        );
        if let Some(l) = s.line {
            let _ = write!(out, " <span class=\"line num\">{l}</span>");
        }
        out.push_str("</p>\n");
        let below = !beside
            || !said.is_empty()
            || !s.notes.is_empty()
            || s.diagnostic.is_some()
            || s.detail.is_some();
        if below {
            let _ = write!(out, "<div class=\"below {tone}\">");
            if !beside {
                let _ = writeln!(out, "<p class=\"why\">{}</p>", inlines(&s.reason));
            }
            for w in &said {
                let _ = writeln!(out, "<p class=\"said\">{}</p>", esc(&capitalise(w)));
            }
            for n in &s.notes {
                let _ = writeln!(out, "<p>{}</p>", inlines(n));
            }
            if let Some(d) = &s.diagnostic {
                let _ = writeln!(out, "<pre class=\"error\">{}</pre>", esc(d));
            }
            if let Some(d) = &s.detail {
                detail(out, d);
            }
            out.push_str("</div>\n");
        }
    }
    out.push_str("</div>\n");
}

fn detail(out: &mut String, d: &Detail) {
    let _ = write!(
        out,
        "<details class=\"detail\"><summary>{}</summary><div><table>",
        esc(&d.summary)
    );
    for (label, value) in &d.rows {
        let _ = write!(
            out,
            "<tr><th>{}</th><td>{}</td></tr>",
            esc(label),
            inlines(value)
        );
    }
    out.push_str("</table></div></details>\n");
}
