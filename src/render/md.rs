//! The Markdown handout and exercise sheet: text with `$…$` and `$$…$$` math (LaTeX inside),
//! as GitHub and pandoc render it, and the figures as SVG images in `data:` URLs.

use super::math::{formula, latex, node_or_text, relation};
use crate::check::{fmt_diff, Item, ShowTrace, StepTrace, Verdict};
use crate::exercises::{Piece, Sheet};
use crate::handout::{is_relation, sentence, verdict_label, Handout};
use crate::render::figures::Figure;
use std::fmt::Write;

fn m(text: &str) -> String {
    format!("${}$", latex(&node_or_text(text)))
}

fn rel(lhs: &str, r: &str, rhs: &str) -> String {
    format!("${}$", latex(&relation(lhs, r, rhs)))
}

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

/// The handout as Markdown.
pub fn handout(h: &Handout) -> String {
    let mut out = String::new();
    let s = h.summary();
    let _ = writeln!(out, "# {}\n", esc(&h.title));
    let _ = writeln!(
        out,
        "Every step below was checked exactly by quatlab: {} steps verified, {} errata in the source confirmed. \
         Beside each step are both sides evaluated in f64 and their difference.\n",
        s.verified, s.erratum
    );
    if !h.errata.is_empty() {
        out.push_str("## Errata found in the source\n\n");
        for (n, e) in h.errata.iter().enumerate() {
            let f = &h.files[e.file];
            let what = f.title.as_deref().unwrap_or(&f.path);
            let _ = write!(out, "{}. {}, line {}: ", n + 1, esc(what), e.step.line);
            if is_relation(&e.step) {
                let _ = write!(out, "{} ", rel(&e.step.lhs, &e.step.relation, &e.step.rhs));
            }
            let (mark, words) = verdict_label(e.step.verdict);
            let _ = write!(
                out,
                "({mark} {words}). {}",
                esc(&sentence(
                    e.step.erratum.as_deref().unwrap_or(&e.step.message)
                ))
            );
            if let Some(c) = &e.correction {
                let _ = write!(
                    out,
                    " Corrected (line {}): {}",
                    c.line,
                    rel(&c.lhs, &c.relation, &c.rhs)
                );
            }
            out.push('\n');
        }
        out.push('\n');
    }
    for (i, f) in h.files.iter().enumerate() {
        let _ = writeln!(out, "## {}\n", esc(f.title.as_deref().unwrap_or(&f.path)));
        match &f.source {
            Some(src) => {
                let _ = writeln!(out, "*{}* · {}\n", esc(src), code(&f.path));
            }
            None => {
                let _ = writeln!(out, "{}\n", code(&f.path));
            }
        }
        if let Some(u) = &f.unreadable {
            let _ = writeln!(out, "**Error:** {}\n", esc(u));
        }
        for e in &f.syntax_errors {
            let _ = writeln!(out, "```text\n{}\n```\n", e.rendered.trim_end());
        }
        for item in &f.items {
            match item {
                Item::Section { title } => {
                    let _ = writeln!(out, "### {}\n", esc(title));
                }
                Item::Claim { line, expr } => {
                    let _ = writeln!(out, "**Claim** (line {line}): {}\n", m(expr));
                }
                Item::Step(s) => step(&mut out, s),
                Item::Show(s) => show(&mut out, s),
            }
        }
        for fig in h.figures_after(i) {
            figure(&mut out, fig);
        }
    }
    out
}

fn figure(out: &mut String, f: &Figure) {
    let _ = writeln!(
        out,
        "![{}](data:image/svg+xml;base64,{})\n\n*{}*\n",
        esc(f.id),
        base64(f.svg.as_bytes()),
        esc(&f.caption)
    );
}

fn show(out: &mut String, s: &ShowTrace) {
    let _ = writeln!(
        out,
        "**Value** (line {}): {}\n",
        s.line,
        rel(&s.expr, "=", &s.exact)
    );
    if !s.float.is_empty() {
        match &s.float_error {
            Some(e) => {
                let _ = writeln!(
                    out,
                    "- f64: {} (f64 − exact: {})\n",
                    code(&s.float),
                    code(e)
                );
            }
            None => {
                let _ = writeln!(out, "- f64 at the sample point: {}\n", code(&s.float));
            }
        }
    }
}

fn step(out: &mut String, s: &StepTrace) {
    let (mark, words) = verdict_label(s.verdict);
    if is_relation(s) {
        let r = if s.relation == "~" {
            "\\sim"
        } else if s.relation == "≠" {
            "\\neq"
        } else {
            "="
        };
        let _ = writeln!(out, "$$ {r} {} $$\n", latex(&node_or_text(&s.rhs)));
    } else {
        let _ = writeln!(out, "{}\n", code(&format!("{} {}", s.relation, s.lhs)));
    }
    let _ = write!(out, "- line {}: **{mark} {words}**", s.line);
    if let Some(b) = &s.by {
        let _ = write!(out, ", by {}", esc(b));
    }
    out.push('\n');
    if let Some(e) = &s.erratum {
        let _ = writeln!(out, "- erratum: {}", esc(e));
    }
    if s.verdict != Verdict::Verified && !s.message.is_empty() {
        let _ = writeln!(out, "- {}", esc(&sentence(&s.message)));
    }
    if !s.across.is_empty() {
        let lines: Vec<String> = s.across.iter().map(|l| l.to_string()).collect();
        let _ = writeln!(
            out,
            "- checked against line {}, across failed line {}",
            s.against_line,
            lines.join(", ")
        );
    }
    for c in &s.side_conditions {
        let tag = if c.assumed { " (assumed)" } else { "" };
        let _ = writeln!(out, "- side condition: {}{tag}", m(&c.text));
    }
    if let Some(w) = &s.witness {
        let pts: Vec<String> = w.point.iter().map(|(k, v)| rel(k, "=", v)).collect();
        let at = if pts.is_empty() {
            "no free symbols".to_string()
        } else {
            pts.join(", ")
        };
        let _ = writeln!(out, "- witness: {at}");
        let _ = writeln!(out, "  - left side {}", m(&w.lhs));
        let _ = writeln!(out, "  - right side {}", m(&w.rhs));
        let _ = writeln!(out, "  - left − right {}", m(&w.residual));
    }
    for h in &s.hints {
        let _ = writeln!(out, "- hint: {}", esc(h));
    }
    if let Some(r) = &s.recovery {
        let _ = writeln!(out, "- {}", esc(r));
    }
    if let Some(f) = &s.float {
        let _ = writeln!(
            out,
            "- f64 at the {} point: lhs {}, rhs {}, |difference| {}",
            f.at,
            code(&f.lhs),
            code(&f.rhs),
            code(&fmt_diff(f.diff))
        );
    }
    if let Some(d) = &s.diagnostic {
        let _ = writeln!(out, "\n```text\n{}\n```", d.trim_end());
    }
    out.push('\n');
}

fn pieces(ps: &[Piece]) -> String {
    let mut out = String::new();
    for p in ps {
        match p {
            Piece::Text(t) => out.push_str(&esc(t)),
            Piece::Math(src) => out.push_str(&format!("${}$", latex(&formula(src)))),
            Piece::Display(src) => {
                let _ = write!(out, "\n\n$$ {} $$\n\n", latex(&formula(src)));
            }
        }
    }
    out
}

fn indent(s: &str) -> String {
    s.lines()
        .map(|l| {
            if l.is_empty() {
                String::new()
            } else {
                format!("   {l}")
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// An exercise sheet, with its answer key after a page break.
pub fn sheet(s: &Sheet) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# {}\n\n{}\n", esc(&s.title), pieces(&s.preamble));
    for (n, q) in s.questions.iter().enumerate() {
        let intro = pieces(&q.intro);
        let (first, rest) = intro.trim().split_once('\n').unwrap_or((intro.trim(), ""));
        let _ = writeln!(out, "{}. {}", n + 1, first.trim_end());
        if !rest.is_empty() {
            let _ = writeln!(out, "{}", indent(rest));
        }
        out.push('\n');
        for (k, p) in q.parts.iter().enumerate() {
            let label = if q.parts.len() > 1 {
                format!("({}) ", (b'a' + k as u8) as char)
            } else {
                String::new()
            };
            let _ = writeln!(
                out,
                "{}\n",
                indent(&format!("{label}{}", pieces(&p.ask).trim()))
            );
        }
    }
    out.push_str("<div style=\"page-break-before: always\"></div>\n\n## Answer key\n\n");
    for (n, q) in s.questions.iter().enumerate() {
        let _ = writeln!(
            out,
            "{}. Checked exactly: {} claims verified.\n",
            n + 1,
            q.checked.len()
        );
        for (k, p) in q.parts.iter().enumerate() {
            let label = if q.parts.len() > 1 {
                format!("({}) ", (b'a' + k as u8) as char)
            } else {
                String::new()
            };
            let _ = writeln!(
                out,
                "{}\n",
                indent(&format!("{label}{}", pieces(&p.answer).trim()))
            );
        }
    }
    out
}

/// Standard base64 with padding.
pub fn base64(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        out.push(T[(n >> 18) as usize & 63] as char);
        out.push(T[(n >> 12) as usize & 63] as char);
        out.push(if chunk.len() > 1 {
            T[(n >> 6) as usize & 63] as char
        } else {
            '='
        });
        out.push(if chunk.len() > 2 {
            T[n as usize & 63] as char
        } else {
            '='
        });
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_matches_the_rfc_examples() {
        assert_eq!(super::base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(super::base64(b"fooba"), "Zm9vYmE=");
        assert_eq!(super::base64(b"foob"), "Zm9vYg==");
    }
}
