//! The LaTeX handout and exercise sheet: a standalone `article` that compiles with `pdflatex`
//! (packages from TeX Live's `latex-base`, `latex-recommended` and `pictures` collections), with
//! the figures as TikZ pictures drawn by the same code as the SVG ones.

use super::math::{formula, latex, latex_broken, node_or_text, relation, step_latex, tex_escape};

/// The width, in em, that display formulas are broken to fit (the text width at 11 pt).
const TEX_EM: f32 = 34.0;
use crate::check::{fmt_diff, Item, ShowTrace, StepTrace, Verdict};
use crate::exercises::{Piece, Sheet};
use crate::handout::{anchor, is_relation, sentence, verdict_label, Handout};
use crate::render::figures::Figure;
use std::fmt::Write;

const PREAMBLE: &str = r"\documentclass[11pt,a4paper]{article}
\usepackage[utf8]{inputenc}
\usepackage[margin=2.2cm]{geometry}
\usepackage{amsmath,amssymb}
\usepackage{graphicx}
\usepackage{xcolor}
\usepackage{tikz}
\usepackage[hidelinks]{hyperref}
\definecolor{ok}{RGB}{23,105,43}
\definecolor{bad}{RGB}{179,38,30}
\definecolor{erratum}{RGB}{138,75,0}
\definecolor{muted}{RGB}{95,99,104}
\setlength{\parindent}{0pt}
\setlength{\parskip}{3pt}
\newsavebox{\qlbox}
% A display formula, shrunk to the line width when it is wider.
\newcommand{\fitmath}[1]{\par\noindent\hspace*{1em}\sbox{\qlbox}{$\displaystyle #1$}%
  \ifdim\wd\qlbox>\dimexpr\linewidth-1em\relax\resizebox{\dimexpr\linewidth-1em\relax}{!}{\usebox{\qlbox}}\else\usebox{\qlbox}\fi\par}
\newcommand{\floatcol}[1]{{\small\color{muted}\ttfamily #1\par}}
\newcommand{\lineno}[1]{{\small\color{muted}\ttfamily #1}\enspace}
";

fn m(text: &str) -> String {
    format!("${}$", latex(&node_or_text(text)))
}

fn rel(lhs: &str, r: &str, rhs: &str) -> String {
    format!("${}$", latex(&relation(lhs, r, rhs)))
}

fn t(s: &str) -> String {
    tex_escape(s)
}

/// The handout as a standalone LaTeX document.
pub fn handout(h: &Handout) -> String {
    let mut out = String::from(PREAMBLE);
    let _ = writeln!(
        out,
        "\\title{{{}}}\n\\author{{}}\n\\date{{}}\n\\begin{{document}}\n\\maketitle",
        t(&h.title)
    );
    let s = h.summary();
    let _ = writeln!(
        out,
        "Every step below was checked exactly by quatlab: {} steps verified, {} errata in the source confirmed. \
         Beside each step are both sides evaluated in f64 and their difference.\n",
        s.verified, s.erratum
    );
    if !h.errata.is_empty() {
        out.push_str("\\section*{Errata found in the source}\n\\begin{enumerate}\n");
        for e in &h.errata {
            let f = &h.files[e.file];
            let what = f.title.as_deref().unwrap_or(&f.path);
            let _ = write!(
                out,
                "\\item \\hyperref[{}]{{{}, line {}}}: ",
                anchor(e.file, e.step.line),
                t(what),
                e.step.line
            );
            if is_relation(&e.step) {
                let _ = write!(out, "{} ", rel(&e.step.lhs, &e.step.relation, &e.step.rhs));
            }
            let (mark, words) = verdict_label(e.step.verdict);
            let _ = write!(
                out,
                "({} {}). {}",
                t(mark),
                t(words),
                t(&sentence(
                    e.step.erratum.as_deref().unwrap_or(&e.step.message)
                ))
            );
            if let Some(c) = &e.correction {
                let _ = write!(
                    out,
                    "\\\\ Corrected (line {}): {}",
                    c.line,
                    rel(&c.lhs, &c.relation, &c.rhs)
                );
            }
            out.push('\n');
        }
        out.push_str("\\end{enumerate}\n");
    }
    for (i, f) in h.files.iter().enumerate() {
        let _ = writeln!(
            out,
            "\n\\section{{{}}}",
            t(f.title.as_deref().unwrap_or(&f.path))
        );
        if let Some(src) = &f.source {
            let _ = writeln!(out, "{{\\color{{muted}}{}}}\\par", t(src));
        }
        let _ = writeln!(
            out,
            "{{\\color{{muted}}\\small\\texttt{{{}}}}}\\par\\medskip",
            t(&f.path)
        );
        if let Some(u) = &f.unreadable {
            let _ = writeln!(out, "\\textbf{{Error:}} {}\\par", t(u));
        }
        for e in &f.syntax_errors {
            let _ = writeln!(
                out,
                "\\textbf{{Syntax error}} (line {}): {}\\par",
                e.line,
                t(&e.message)
            );
        }
        for item in &f.items {
            match item {
                Item::Section { title } => {
                    let _ = writeln!(out, "\\subsection*{{{}}}", t(title));
                }
                Item::Claim { line, expr } => {
                    let _ = writeln!(
                        out,
                        "\\bigskip\\lineno{{{line}}}\\textbf{{Claim:}} {}\\par",
                        m(expr)
                    );
                }
                Item::Step(s) => step(&mut out, i, s),
                Item::Show(s) => show(&mut out, s),
            }
        }
        for fig in h.figures_after(i) {
            figure(&mut out, fig);
        }
    }
    out.push_str("\n\\end{document}\n");
    out
}

fn figure(out: &mut String, f: &Figure) {
    let _ = writeln!(
        out,
        "\\begin{{center}}\n\\resizebox{{\\linewidth}}{{!}}{{%\n{}}}\n\\end{{center}}\n{{\\small {}}}\\par\\medskip",
        f.tikz,
        t(&f.caption)
    );
}

fn show(out: &mut String, s: &ShowTrace) {
    let _ = writeln!(out, "\\medskip\\lineno{{{}}}\\textbf{{Value:}}", s.line);
    let _ = writeln!(
        out,
        "\\fitmath{{{}}}",
        latex_broken(&relation(&s.expr, "=", &s.exact), TEX_EM)
    );
    if !s.float.is_empty() {
        match &s.float_error {
            Some(e) => {
                let _ = writeln!(
                    out,
                    "\\floatcol{{f64: {} (f64 - exact: {})}}",
                    t(&s.float),
                    t(e)
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "\\floatcol{{f64 at the sample point: {}}}",
                    t(&s.float)
                );
            }
        }
    }
}

fn step(out: &mut String, file: usize, s: &StepTrace) {
    let _ = writeln!(out, "\\phantomsection\\label{{{}}}", anchor(file, s.line));
    if is_relation(s) {
        let _ = writeln!(
            out,
            "\\fitmath{{{}}}",
            step_latex(&s.relation, &s.rhs, TEX_EM)
        );
    } else {
        let _ = writeln!(out, "\\texttt{{{} {}}}\\par", t(&s.relation), t(&s.lhs));
    }
    let (mark, words) = verdict_label(s.verdict);
    let color = match s.verdict {
        Verdict::Verified => "ok",
        Verdict::Erratum => "erratum",
        _ => "bad",
    };
    let _ = write!(
        out,
        "\\hspace*{{1em}}\\lineno{{{}}}\\textcolor{{{color}}}{{\\textbf{{{} {}}}}}",
        s.line,
        t(mark),
        t(words)
    );
    if let Some(b) = &s.by {
        let _ = write!(out, " --- by {}", t(b));
    }
    out.push_str("\\par\n");
    let line = |out: &mut String, text: String| {
        let _ = writeln!(
            out,
            "\\hspace*{{2em}}\\parbox[t]{{\\dimexpr\\linewidth-2em\\relax}}{{{text}}}\\par"
        );
    };
    if let Some(e) = &s.erratum {
        line(out, format!("Erratum: {}", t(e)));
    }
    if s.verdict != Verdict::Verified && !s.message.is_empty() {
        line(out, t(&sentence(&s.message)));
    }
    if !s.across.is_empty() {
        let lines: Vec<String> = s.across.iter().map(|l| l.to_string()).collect();
        line(
            out,
            format!(
                "Checked against line {}, across failed line {}.",
                s.against_line,
                lines.join(", ")
            ),
        );
    }
    for c in &s.side_conditions {
        let tag = if c.assumed { " (assumed)" } else { "" };
        line(out, format!("Side condition: {}{tag}", m(&c.text)));
    }
    if let Some(w) = &s.witness {
        let pts: Vec<String> = w.point.iter().map(|(k, v)| rel(k, "=", v)).collect();
        let at = if pts.is_empty() {
            "no free symbols".to_string()
        } else {
            pts.join(", ")
        };
        line(out, format!("Witness: {at}"));
        for (label, v) in [
            ("left side", &w.lhs),
            ("right side", &w.rhs),
            ("left $-$ right", &w.residual),
        ] {
            let _ = writeln!(
                out,
                "\\hspace*{{3em}}{label}: \\fitmath{{{}}}",
                latex(&node_or_text(v))
            );
        }
    }
    for h in &s.hints {
        line(out, format!("Hint: {}", t(h)));
    }
    if let Some(r) = &s.recovery {
        line(out, t(r));
    }
    if let Some(f) = &s.float {
        let _ = writeln!(
            out,
            "\\hspace*{{2em}}\\parbox[t]{{\\dimexpr\\linewidth-2em\\relax}}{{\\floatcol{{f64 at the {} point: lhs {}, rhs {}, $|$difference$|$ {}}}}}\\par",
            t(&f.at),
            t(&f.lhs),
            t(&f.rhs),
            t(&fmt_diff(f.diff))
        );
    }
    if let Some(d) = &s.diagnostic {
        for l in d.trim_end().lines() {
            let _ = writeln!(out, "\\hspace*{{2em}}\\texttt{{{}}}\\par", t(l));
        }
    }
}

fn pieces(ps: &[Piece]) -> String {
    let mut out = String::new();
    for p in ps {
        match p {
            Piece::Text(s) => out.push_str(&t(s)),
            Piece::Math(src) => out.push_str(&format!("${}$", latex(&formula(src)))),
            Piece::Display(src) => {
                let _ = write!(out, "\n\\fitmath{{{}}}\n", latex(&formula(src)));
            }
        }
    }
    out
}

/// An exercise sheet, with its answer key on a new page.
pub fn sheet(s: &Sheet) -> String {
    let mut out = String::from(PREAMBLE);
    let _ = writeln!(
        out,
        "\\title{{{}}}\n\\author{{}}\n\\date{{}}\n\\begin{{document}}\n\\maketitle",
        t(&s.title)
    );
    let _ = writeln!(
        out,
        "{}\\par\\medskip\n\\begin{{enumerate}}",
        pieces(&s.preamble)
    );
    for q in &s.questions {
        let _ = writeln!(out, "\\item {}", pieces(&q.intro));
        parts(&mut out, q.parts.iter().map(|p| pieces(&p.ask)).collect());
    }
    out.push_str("\\end{enumerate}\n\\newpage\n\\section*{Answer key}\n\\begin{enumerate}\n");
    for q in &s.questions {
        let _ = writeln!(
            out,
            "\\item {{\\color{{muted}}\\small Checked exactly: {} claims verified.}}",
            q.checked.len()
        );
        parts(
            &mut out,
            q.parts.iter().map(|p| pieces(&p.answer)).collect(),
        );
    }
    out.push_str("\\end{enumerate}\n\\end{document}\n");
    out
}

fn parts(out: &mut String, items: Vec<String>) {
    if items.len() > 1 {
        out.push_str("\\begin{enumerate}\\renewcommand{\\theenumii}{\\alph{enumii}}\n");
        for i in items {
            let _ = writeln!(out, "\\item {i}");
        }
        out.push_str("\\end{enumerate}\n");
    } else if let Some(i) = items.into_iter().next() {
        let _ = writeln!(out, "\\par {i}");
    }
}
