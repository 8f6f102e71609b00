//! The HTML handout and exercise sheet: one self-contained file, with every formula in native
//! MathML and the figures as inline SVG. There are no scripts and nothing is fetched.

use super::math::{
    formula, mathml, mathml_broken, node_or_text, relation, step_mathml, xml_escape,
};

/// The widths, in em of the math font, that formulas are broken to fit at a 1000 px window:
/// a step's formula column, and the full width of a claim, value or erratum.
const STEP_EM: f32 = 27.0;
const WIDE_EM: f32 = 40.0;
use crate::check::{fmt_diff, Item, ShowTrace, StepTrace, Verdict};
use crate::exercises::{Piece, Sheet};
use crate::handout::{
    anchor, file_anchor, is_relation, sentence, verdict_class, verdict_label, Handout,
};
use crate::render::figures::Figure;
use std::fmt::Write;

const STYLE: &str = r#"
:root { --ok: #17692b; --bad: #b3261e; --erratum: #8a4b00; --muted: #5f6368; --rule: #dadce0; }
body { font-family: "Charter", "Georgia", "DejaVu Serif", serif; line-height: 1.45; color: #202124;
       max-width: 62rem; margin: 2rem auto; padding: 0 1.25rem; }
h1 { font-size: 1.9rem; margin-bottom: .25rem; }
h2 { margin-top: 2.5rem; border-bottom: 1px solid var(--rule); padding-bottom: .2rem; }
h3 { margin-top: 1.6rem; color: #3c4043; }
math { font-size: 1.08em; }
.sub, .source, .meta { color: var(--muted); }
nav ol { columns: 2; }
.errata { background: #fff8e1; border: 1px solid #f2d28b; border-radius: 6px; padding: .5rem 1.25rem 1rem; }
.errata li { margin: .8rem 0; }
.errata li p { margin: .1rem 0; }
.claim { margin: 1rem 0 1.4rem; border-left: 3px solid var(--rule); padding-left: .9rem; }
.claim-head { margin: .2rem 0; }
.line { color: var(--muted); font-size: .8em; font-family: "DejaVu Sans Mono", monospace; margin-right: .5rem; }
.step { display: grid; grid-template-columns: minmax(0, 3fr) minmax(12rem, 2fr); gap: .2rem 1rem;
        padding: .35rem 0; border-top: 1px dotted var(--rule); }
.formula { overflow-x: auto; overflow-y: hidden; padding: .1rem 0; }
.float { font-family: "DejaVu Sans Mono", monospace; font-size: .78em; color: var(--muted); overflow-wrap: anywhere; }
.why { grid-column: 1 / -1; font-size: .95em; }
.why p { margin: .15rem 0; }
.verdict { font-weight: 600; }
.verdict.ok { color: var(--ok); }
.verdict.bad { color: var(--bad); }
.verdict.erratum { color: var(--erratum); }
.step.erratum, .step.bad { background: #fdf3f2; }
.witness { margin: .2rem 0 .2rem 1rem; border-collapse: collapse; }
.witness td { padding: .1rem .5rem; vertical-align: middle; }
.show { margin: .8rem 0; padding: .4rem .8rem; background: #f1f5fb; border-radius: 6px; }
pre.error { background: #fdf3f2; padding: .5rem; overflow-x: auto; }
figure { margin: 1.5rem 0; }
figure svg { max-width: 100%; height: auto; display: block; }
figcaption { color: var(--muted); font-size: .92em; }
ol.questions > li { margin: 1rem 0; }
ol.parts { list-style: lower-alpha; }
.key { break-before: page; page-break-before: always; margin-top: 3rem; }
.check { color: var(--muted); font-size: .85em; }
@media print { body { margin: 0; max-width: none; } .step { break-inside: avoid; } }
"#;

fn head(out: &mut String, title: &str) {
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<link rel=\"icon\" href=\"data:,\">\n<title>{}</title>\n<style>{STYLE}{}</style>\n</head>\n<body>\n",
        xml_escape(title),
        super::font::style()
    );
}

fn m(text: &str) -> String {
    mathml_broken(&node_or_text(text), WIDE_EM)
}

fn esc(s: &str) -> String {
    xml_escape(s)
}

/// The handout as one HTML document.
pub fn handout(h: &Handout) -> String {
    let mut out = String::new();
    head(&mut out, &h.title);
    let s = h.summary();
    let _ = writeln!(out, "<header>\n<h1>{}</h1>", esc(&h.title));
    let _ = writeln!(
        out,
        "<p class=\"sub\">Every step below was checked exactly by quatlab: {} steps verified, {} errata in the source confirmed{}. \
         Beside each step are both sides evaluated in f64 and their difference.</p>\n</header>",
        s.verified,
        s.erratum,
        if s.refuted + s.erratum_holds + s.error > 0 {
            format!(", {} steps failing", s.refuted + s.erratum_holds + s.error)
        } else {
            String::new()
        }
    );
    if h.files.len() > 1 {
        out.push_str("<nav>\n<h2>Contents</h2>\n<ol>\n");
        for (i, f) in h.files.iter().enumerate() {
            let _ = writeln!(
                out,
                "<li><a href=\"#{}\">{}</a></li>",
                file_anchor(i),
                esc(f.title.as_deref().unwrap_or(&f.path))
            );
        }
        out.push_str("</ol>\n</nav>\n");
    }
    if !h.errata.is_empty() {
        out.push_str("<section class=\"errata\">\n<h2>Errata found in the source</h2>\n<ol>\n");
        for e in &h.errata {
            let f = &h.files[e.file];
            let what = f.title.as_deref().unwrap_or(&f.path);
            let _ = write!(
                out,
                "<li><a href=\"#{}\">{}, line {}</a>",
                anchor(e.file, e.step.line),
                esc(what),
                e.step.line
            );
            let (mark, words) = verdict_label(e.step.verdict);
            let note = e.step.erratum.as_deref().unwrap_or(&e.step.message);
            let _ = write!(out, "<p>{}</p>", esc(&sentence(note)));
            if is_relation(&e.step) {
                let _ = write!(
                    out,
                    "<div class=\"formula\">As written: {} <span class=\"verdict {}\">{mark} {}</span></div>",
                    mathml_broken(&relation(&e.step.lhs, &e.step.relation, &e.step.rhs), WIDE_EM),
                    verdict_class(e.step.verdict),
                    esc(words)
                );
            }
            if let Some(c) = &e.correction {
                let _ = write!(
                    out,
                    "<div class=\"formula\">Corrected (line {}): {} <span class=\"verdict ok\">✓ verified</span></div>",
                    c.line,
                    mathml_broken(&relation(&c.lhs, &c.relation, &c.rhs), WIDE_EM)
                );
            }
            out.push_str("</li>\n");
        }
        out.push_str("</ol>\n</section>\n");
    }
    for (i, f) in h.files.iter().enumerate() {
        let _ = writeln!(out, "<article id=\"{}\">", file_anchor(i));
        let _ = writeln!(
            out,
            "<h2>{}</h2>",
            esc(f.title.as_deref().unwrap_or(&f.path))
        );
        let _ = write!(out, "<p class=\"source\">");
        if let Some(src) = &f.source {
            let _ = write!(out, "{} · ", esc(src));
        }
        let _ = writeln!(out, "<code>{}</code></p>", esc(&f.path));
        if let Some(u) = &f.unreadable {
            let _ = writeln!(out, "<pre class=\"error\">{}</pre>", esc(u));
        }
        for e in &f.syntax_errors {
            let _ = writeln!(
                out,
                "<pre class=\"error\">{}</pre>",
                esc(e.rendered.trim_end())
            );
        }
        let mut open_claim = false;
        for item in &f.items {
            match item {
                Item::Section { title } => {
                    close(&mut out, &mut open_claim);
                    let _ = writeln!(out, "<h3>{}</h3>", esc(title));
                }
                Item::Claim { line, expr } => {
                    close(&mut out, &mut open_claim);
                    open_claim = true;
                    let _ = writeln!(
                        out,
                        "<div class=\"claim\">\n<p class=\"claim-head\"><span class=\"line\">{line}</span>Claim: {}</p>",
                        mathml_broken(&node_or_text(expr), WIDE_EM)
                    );
                }
                Item::Step(s) => step(&mut out, i, s),
                Item::Show(s) => {
                    close(&mut out, &mut open_claim);
                    show(&mut out, s);
                }
            }
        }
        close(&mut out, &mut open_claim);
        for fig in h.figures_after(i) {
            figure(&mut out, fig);
        }
        out.push_str("</article>\n");
    }
    out.push_str("</body>\n</html>\n");
    out
}

fn close(out: &mut String, open: &mut bool) {
    if *open {
        out.push_str("</div>\n");
        *open = false;
    }
}

fn figure(out: &mut String, f: &Figure) {
    let _ = writeln!(
        out,
        "<figure id=\"{}\">\n{}\n<figcaption>{}</figcaption>\n</figure>",
        f.id,
        f.svg.trim(),
        esc(&f.caption)
    );
}

fn show(out: &mut String, s: &ShowTrace) {
    let _ = write!(
        out,
        "<div class=\"show\"><span class=\"line\">{}</span>Value: {}",
        s.line,
        mathml_broken(&relation(&s.expr, "=", &s.exact), WIDE_EM)
    );
    if !s.float.is_empty() {
        match &s.float_error {
            Some(e) => {
                let _ = write!(
                    out,
                    "<div class=\"float\">f64: {} (f64 − exact: {})</div>",
                    esc(&s.float),
                    esc(e)
                );
            }
            None => {
                let _ = write!(
                    out,
                    "<div class=\"float\">f64 at the sample point: {}</div>",
                    esc(&s.float)
                );
            }
        }
    }
    out.push_str("</div>\n");
}

fn step(out: &mut String, file: usize, s: &StepTrace) {
    let class = verdict_class(s.verdict);
    let _ = writeln!(
        out,
        "<div class=\"step {class}\" id=\"{}\">",
        anchor(file, s.line)
    );
    let formula = if is_relation(s) {
        step_mathml(&s.relation, &s.rhs, STEP_EM)
    } else {
        format!("<code>{} {}</code>", esc(&s.relation), esc(&s.lhs))
    };
    let _ = writeln!(
        out,
        "<div class=\"formula\"><span class=\"line\">{}</span>{formula}</div>",
        s.line
    );
    match &s.float {
        Some(f) => {
            let _ = writeln!(
                out,
                "<div class=\"float\">f64 at the {} point<br>lhs {}<br>rhs {}<br>|difference| {}</div>",
                esc(&f.at),
                esc(&f.lhs),
                esc(&f.rhs),
                esc(&fmt_diff(f.diff))
            );
        }
        None => out.push_str("<div class=\"float\"></div>\n"),
    }
    out.push_str("<div class=\"why\">");
    let (mark, words) = verdict_label(s.verdict);
    let _ = write!(
        out,
        "<p><span class=\"verdict {class}\">{mark} {}</span>",
        esc(words)
    );
    if let Some(b) = &s.by {
        let _ = write!(out, " — by {}", esc(b));
    }
    out.push_str("</p>");
    if let Some(e) = &s.erratum {
        let _ = write!(out, "<p>Erratum: {}</p>", esc(&sentence(e)));
    }
    if s.verdict != Verdict::Verified && !s.message.is_empty() {
        let _ = write!(out, "<p>{}</p>", esc(&sentence(&s.message)));
    }
    if !s.across.is_empty() {
        let lines: Vec<String> = s.across.iter().map(|l| l.to_string()).collect();
        let _ = write!(
            out,
            "<p class=\"meta\">Checked against line {}, across failed line {}.</p>",
            s.against_line,
            lines.join(", ")
        );
    }
    for c in &s.side_conditions {
        let tag = if c.assumed { " (assumed)" } else { "" };
        let _ = write!(out, "<p>Side condition: {}{tag}</p>", m(&c.text));
    }
    if let Some(w) = &s.witness {
        out.push_str("<p>Witness: ");
        if w.point.is_empty() {
            out.push_str("no free symbols");
        } else {
            let pts: Vec<String> = w
                .point
                .iter()
                .map(|(k, v)| mathml(&relation(k, "=", v), false))
                .collect();
            out.push_str(&pts.join(", "));
        }
        out.push_str("</p><table class=\"witness\">");
        for (label, v) in [
            ("left side", &w.lhs),
            ("right side", &w.rhs),
            ("left − right", &w.residual),
        ] {
            let _ = write!(out, "<tr><td>{label}</td><td>{}</td></tr>", m(v));
        }
        out.push_str("</table>");
    }
    for hint in &s.hints {
        let _ = write!(out, "<p>Hint: {}</p>", esc(&sentence(hint)));
    }
    if let Some(r) = &s.recovery {
        let _ = write!(out, "<p class=\"meta\">{}</p>", esc(&sentence(r)));
    }
    if let Some(d) = &s.diagnostic {
        let _ = write!(out, "<pre class=\"error\">{}</pre>", esc(d.trim_end()));
    }
    out.push_str("</div>\n</div>\n");
}

fn pieces(ps: &[Piece]) -> String {
    let mut out = String::new();
    for p in ps {
        match p {
            Piece::Text(t) => out.push_str(&esc(t)),
            Piece::Math(src) => out.push_str(&mathml(&formula(src), false)),
            Piece::Display(src) => out.push_str(&mathml(&formula(src), true)),
        }
    }
    out
}

/// An exercise sheet, with its answer key on a separate page.
pub fn sheet(s: &Sheet) -> String {
    let mut out = String::new();
    head(&mut out, &s.title);
    let _ = writeln!(
        out,
        "<header>\n<h1>{}</h1>\n<p class=\"sub\">{}</p>\n</header>",
        esc(&s.title),
        pieces(&s.preamble)
    );
    out.push_str("<ol class=\"questions\">\n");
    for q in &s.questions {
        let _ = write!(out, "<li><p>{}</p>", pieces(&q.intro));
        if q.parts.len() > 1 {
            out.push_str("<ol class=\"parts\">");
            for p in &q.parts {
                let _ = write!(out, "<li>{}</li>", pieces(&p.ask));
            }
            out.push_str("</ol>");
        } else if let Some(p) = q.parts.first() {
            let _ = write!(out, "<p>{}</p>", pieces(&p.ask));
        }
        out.push_str("</li>\n");
    }
    out.push_str("</ol>\n<section class=\"key\">\n<h2>Answer key</h2>\n<ol class=\"questions\">\n");
    for q in &s.questions {
        out.push_str("<li>");
        if q.parts.len() > 1 {
            out.push_str("<ol class=\"parts\">");
            for p in &q.parts {
                let _ = write!(out, "<li>{}</li>", pieces(&p.answer));
            }
            out.push_str("</ol>");
        } else if let Some(p) = q.parts.first() {
            let _ = write!(out, "<p>{}</p>", pieces(&p.answer));
        }
        let _ = write!(
            out,
            "<p class=\"check\">Checked exactly: {} claims verified.</p>",
            q.checked.len()
        );
        out.push_str("</li>\n");
    }
    out.push_str("</ol>\n</section>\n</body>\n</html>\n");
    out
}
