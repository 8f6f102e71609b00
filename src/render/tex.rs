//! The LaTeX writer: a standalone `article` that compiles with `pdflatex` (packages from TeX
//! Live's `latex-base`, `latex-recommended` and `pictures` collections), with the figures as
//! TikZ pictures drawn by the same code as the SVG ones.

use super::math::{
    chain_fit, display_width_em, latex, latex_broken, reason_fits, tex_escape, width_em,
};

/// The width (in em) at which a displayed formula breaks into aligned lines.
const TEX_EM: f32 = 34.0;
/// The width (in em) a chain's reasons take from its rows.
const REASON_EM: f32 = 11.0;
/// A left side wider than this (in em) has a row of its own, the chain below it.
const LHS_EM: f32 = 14.0;
use crate::doc::formula::Node;
use crate::doc::{Block, Detail, Document, GroupKind, Inline, ListStyle, StepRow, Tone};
use std::fmt::Write;

/// The preamble (`preamble.tex`): packages, colours and the few macros the writer uses.
const PREAMBLE: &str = include_str!("preamble.tex");

/// Running text: [`t`], with a line break allowed after an underscore that a word of three or
/// more letters follows, so that a long identifier (`quat_from_matrix_robust`) cannot overflow
/// the line while a subscript (`q_w`, `R_x`) never breaks.
fn prose(s: &str) -> String {
    let escaped = t(s);
    let mut out = String::with_capacity(escaped.len());
    let mut rest = escaped.as_str();
    while let Some(at) = rest.find("\\_") {
        let (before, after) = rest.split_at(at + 2);
        out.push_str(before);
        if after
            .chars()
            .take(3)
            .filter(char::is_ascii_alphanumeric)
            .count()
            == 3
        {
            out.push_str("\\allowbreak{}");
        }
        rest = after;
    }
    out.push_str(rest);
    out
}

/// The width of a table column (in em of the text font) above which the table's columns wrap.
const TABLE_EM: f32 = 40.0;

/// A rough width (in em) of inline content set on one line: letters about half an em.
fn inlines_em(content: &[Inline]) -> f32 {
    content
        .iter()
        .map(|i| match i {
            Inline::Text(s) | Inline::Num(s) | Inline::Code(s) => 0.5 * s.chars().count() as f32,
            Inline::Math(n) => width_em(n),
            Inline::Emph(c) | Inline::Strong(c) | Inline::Link { content: c, .. } => inlines_em(c),
            Inline::Mark { mark, .. } => 0.5 * mark.chars().count() as f32,
            Inline::Image { alt, .. } => 0.5 * alt.chars().count() as f32,
            Inline::Break | Inline::Html(_) => 0.0,
        })
        .sum()
}

/// Text, with straight double quotes as opening and closing quotes.
fn t(s: &str) -> String {
    let mut out = String::new();
    for (k, part) in s.split('"').enumerate() {
        if k > 0 {
            out.push_str(if k % 2 == 1 { "``" } else { "''" });
        }
        out.push_str(&tex_escape(part));
    }
    out
}

/// Text for a PDF string (the title in the PDF's metadata): hyperref reads UTF-8 there, so
/// every letter and symbol is itself, a Greek letter written as its LaTeX command (`\\tau`, as
/// a literate document's title may have it) is the letter, and only TeX's special characters
/// are escaped.
fn pdf_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(c) = rest.chars().next() {
        rest = &rest[c.len_utf8()..];
        match c {
            '\\' => {
                let end = rest
                    .find(|c: char| !c.is_ascii_alphabetic())
                    .unwrap_or(rest.len());
                let cmd = &rest[..end];
                let letter = match cmd {
                    "pi" => Some('π'),
                    _ => crate::lang::letters::from_latex(cmd),
                };
                match letter {
                    Some(l) => {
                        out.push(l);
                        rest = &rest[end..];
                    }
                    None => out.push_str("\\textbackslash{}"),
                }
            }
            '{' | '}' | '$' | '&' | '#' | '%' | '_' => {
                out.push('\\');
                out.push(c);
            }
            '^' => out.push_str("\\textasciicircum{}"),
            '~' => out.push_str("\\textasciitilde{}"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// The document as a standalone LaTeX file.
pub fn write(d: &Document) -> String {
    let mut out = String::from(PREAMBLE);
    let _ = writeln!(
        out,
        "\\hypersetup{{pdftitle={{{}}}}}\n\\title{{{}}}\n\\author{{}}\n\\date{{}}\n\\begin{{document}}\n\\maketitle",
        pdf_string(&d.title),
        inlines(&d.heading)
    );
    let _ = writeln!(out, "{}\\par\\medskip\n", inlines(&d.subtitle));
    blocks(&mut out, &d.blocks, 0);
    out.push_str("\n\\end{document}\n");
    out
}

fn inlines(content: &[Inline]) -> String {
    let mut out = String::new();
    for i in content {
        match i {
            Inline::Text(s) => out.push_str(&prose(s)),
            Inline::Math(n) => {
                let _ = write!(out, "${}$", latex(n));
            }
            // A number never breaks (a list of numbers, as an f64 matrix, only after its
            // commas); code breaks at its spaces and after its underscores.
            Inline::Num(s) => {
                let parts: Vec<&str> = s.split(", ").collect();
                for (k, p) in parts.iter().enumerate() {
                    let comma = if k + 1 < parts.len() { "," } else { "" };
                    let space = if k > 0 { " " } else { "" };
                    let _ = write!(out, "{space}\\mbox{{\\texttt{{{}{comma}}}}}", t(p));
                }
            }
            Inline::Code(s) if !s.contains(' ') && s.chars().count() <= 24 => {
                let _ = write!(out, "\\mbox{{\\texttt{{{}}}}}", t(s));
            }
            Inline::Code(s) => {
                let _ = write!(out, "\\texttt{{{}}}", prose(s));
            }
            Inline::Emph(c) => {
                let _ = write!(out, "\\emph{{{}}}", inlines(c));
            }
            Inline::Strong(c) => {
                let _ = write!(out, "\\textbf{{{}}}", inlines(c));
            }
            Inline::Link { url, content } => match url.strip_prefix('#') {
                Some(a) => {
                    let _ = write!(out, "\\hyperref[{a}]{{{}}}", inlines(content));
                }
                None => {
                    let url: String = url
                        .chars()
                        .filter(|c| !c.is_control() && !"{}\\".contains(*c))
                        .flat_map(|c| match c {
                            '#' | '%' => vec!['\\', c],
                            c => vec![c],
                        })
                        .collect();
                    let _ = write!(out, "\\href{{{url}}}{{{}}}", inlines(content));
                }
            },
            Inline::Image { alt, .. } => {
                let _ = write!(out, "[{}]", t(alt));
            }
            Inline::Mark { tone, mark, words } => {
                let what = if *tone == Tone::Ok {
                    t(mark)
                } else {
                    format!("{} {}", t(mark), t(words))
                };
                // A common mistake has the colour of an erratum.
                let colour = match tone {
                    Tone::Mistake => Tone::Erratum.class(),
                    _ => tone.class(),
                };
                let _ = write!(out, "\\textcolor{{{colour}}}{{\\textbf{{{what}}}}}");
            }
            Inline::Break => out.push_str("\\newline "),
            Inline::Html(_) => {}
        }
    }
    out
}

/// Blocks in order; consecutive steps are one aligned display.
fn blocks(out: &mut String, bs: &[Block], depth: usize) {
    let mut i = 0;
    while i < bs.len() {
        let mut run = Vec::new();
        while let Some(Block::Step(s)) = bs.get(i) {
            run.push(s);
            i += 1;
        }
        if run.is_empty() {
            block(out, &bs[i], depth);
            i += 1;
        } else {
            chain(out, &run);
        }
    }
}

/// `depth` counts the enclosing lists and quotes; LaTeX nests at most four lists, so deeper
/// ones are written as labelled paragraphs.
fn block(out: &mut String, b: &Block, depth: usize) {
    match b {
        Block::Heading { level, content } => {
            let cmd = match level {
                0..=2 => "section*",
                3 => "subsection*",
                4 => "subsubsection*",
                _ => "paragraph*",
            };
            let _ = writeln!(out, "\n\\{cmd}{{{}}}", inlines(content));
        }
        Block::Para(c) => {
            let _ = writeln!(out, "{}\\par", inlines(c));
        }
        Block::Note(c) => {
            let _ = writeln!(out, "{{\\small\\color{{muted}}{}}}\\par", inlines(c));
        }
        Block::Display(n) => {
            let _ = writeln!(out, "\\fitmath{{{}}}", latex_broken(n, TEX_EM));
        }
        Block::List { style, items } => {
            let label = |k: usize| match style {
                ListStyle::Bullet => "\\textbullet".to_string(),
                ListStyle::Numbered(n) => format!("{}.", n + k as u64),
                ListStyle::Letters => format!("({})", (b'a' + (k % 26) as u8) as char),
            };
            if depth >= 3 {
                for (k, item) in items.iter().enumerate() {
                    let _ = write!(out, "\\par\\hspace*{{1em}}{}~", label(k));
                    blocks(out, item, depth);
                }
                return;
            }
            out.push_str("\\begin{itemize}\n");
            for (k, item) in items.iter().enumerate() {
                let _ = write!(out, "\\item[{}] ", label(k));
                blocks(out, item, depth + 1);
            }
            out.push_str("\\end{itemize}\n");
        }
        Block::Quote(bs) if depth < 3 => {
            out.push_str("\\begin{quote}\n");
            blocks(out, bs, depth + 1);
            out.push_str("\\end{quote}\n");
        }
        Block::Quote(bs) => blocks(out, bs, depth),
        Block::Table { align, head, rows } => {
            // Each column's natural width; a table wider than the line wraps its columns, each
            // given a share of the line in proportion to its natural width.
            let natural: Vec<f32> = (0..head.len())
                .map(|k| {
                    std::iter::once(head)
                        .chain(rows.iter())
                        .filter_map(|r| r.get(k))
                        .map(|c| inlines_em(c))
                        .fold(1.0, f32::max)
                })
                .collect();
            let total: f32 = natural.iter().sum();
            let cols: String = (0..head.len())
                .map(|k| {
                    if total > TABLE_EM {
                        let share = 0.95 * natural.get(k).copied().unwrap_or(1.0) / total;
                        let wrap = match align.get(k) {
                            Some(crate::doc::Align::Center) => "\\centering",
                            Some(crate::doc::Align::Right) => "\\raggedleft",
                            _ => "\\raggedright",
                        };
                        format!(
                            ">{{{wrap}\\arraybackslash}}p{{\\dimexpr{share:.3}\\linewidth-2\\tabcolsep\\relax}}"
                        )
                    } else {
                        match align.get(k) {
                            Some(crate::doc::Align::Center) => "c",
                            Some(crate::doc::Align::Right) => "r",
                            _ => "l",
                        }
                        .to_string()
                    }
                })
                .collect();
            let row = |cells: &[Vec<Inline>]| {
                let c: Vec<String> = cells.iter().map(|c| inlines(c)).collect();
                format!("{} \\\\\n", c.join(" & "))
            };
            let _ = write!(
                out,
                "\\par\\begin{{tabular}}{{{cols}}}\n\\hline\n{}\\hline\n",
                row(head)
            );
            for r in rows {
                out.push_str(&row(r));
            }
            out.push_str("\\hline\n\\end{tabular}\\par\n");
        }
        Block::Code { text, error } => {
            let color = if *error { "bad" } else { "black" };
            let _ = writeln!(out, "{{\\small\\ttfamily\\color{{{color}}}");
            for l in text.trim_end().lines() {
                // Spaces are kept (a caret stays under its column).
                let _ = writeln!(out, "\\mbox{{}}{}\\\\", t(l).replace(' ', "~"));
            }
            out.push_str("}\\par\n");
        }
        Block::Html(_) => {}
        Block::Rule => out.push_str("\\par\\noindent\\rule{\\linewidth}{0.4pt}\\par\n"),
        Block::Step(s) => chain(out, &[s]),
        // A common mistake stands apart, indented as a quotation.
        Block::Group {
            kind: GroupKind::Mistake,
            blocks: bs,
            ..
        } if depth < 3 => {
            out.push_str("\\medskip\n\\begin{quote}\n");
            blocks(out, bs, depth + 1);
            out.push_str("\\end{quote}\n");
        }
        Block::Group {
            kind, blocks: bs, ..
        } => {
            match kind {
                GroupKind::Key => out.push_str("\\newpage\n"),
                GroupKind::Claim | GroupKind::Show => out.push_str("\\medskip\n"),
                _ => {}
            }
            blocks(out, bs, depth);
        }
        Block::Figure { id, figure } => match super::figures::tikz(figure) {
            Ok(tikz) => {
                let _ = writeln!(
                    out,
                    "\\phantomsection\\label{{{id}}}\n\\begin{{center}}\n\\resizebox{{\\linewidth}}{{!}}{{%\n{tikz}}}\n\\end{{center}}\n{{\\small {}}}\\par\\medskip",
                    prose(&figure.caption)
                );
            }
            Err(e) => block(
                out,
                &Block::Code {
                    text: e.to_string(),
                    error: true,
                },
                depth,
            ),
        },
        Block::Detail(d) => detail(out, d),
        Block::ProofSlot(_) => {}
    }
}

/// Steps as `align*` displays: the left side on the first row, the relations aligned, the
/// reason to the right of its row and the mark as the row's tag at the margin. A step with
/// notes, a diagnostic or instructor detail ends its display; the notes follow it, and the
/// next step opens a new one.
fn chain(out: &mut String, run: &[&StepRow]) {
    // A long left side has a row of its own when the rows would not fit beside it; the rows of
    // `align*` are in display style, so their fractions are measured at full size.
    let (wide, row_em, rhs_em) = chain_fit(run, TEX_EM, REASON_EM, LHS_EM, display_width_em);
    let mut rows: Vec<String> = Vec::new();
    let end = |out: &mut String, rows: &mut Vec<String>| {
        if !rows.is_empty() {
            let _ = writeln!(
                out,
                "\\begin{{align*}}\n{}\n\\end{{align*}}",
                rows.join(" \\\\\n")
            );
            rows.clear();
        }
    };
    for s in run {
        let _ = writeln!(out, "\\phantomsection\\label{{{}}}", s.id);
    }
    for s in run {
        let mut mark = inlines(&s.verdict);
        if let Some(l) = s.line {
            mark = format!("{mark}~\\lineno{{{l}}}");
        }
        match &s.formula {
            Some(n) => {
                let mut row = String::new();
                match &s.lhs {
                    Some(l) if wide => {
                        let _ = write!(row, "&{} \\\\\n&\\quad ", latex_broken(l, row_em));
                    }
                    Some(l) => {
                        let _ = write!(row, "{} &", latex_broken(l, row_em));
                    }
                    None if wide => row.push_str("&\\quad "),
                    None => row.push('&'),
                }
                row.push_str(&latex_broken(n, rhs_em));
                if !s.reason.is_empty() && reason_fits(&s.reason, REASON_EM) {
                    let _ = write!(
                        row,
                        " &&\\parbox[t]{{{REASON_EM}em}}{{\\raggedright\\small\\color{{muted}}{}}}",
                        inlines(&s.reason)
                    );
                }
                let _ = write!(row, "\\tag*{{{mark}}}");
                rows.push(row);
            }
            None => {
                end(out, &mut rows);
                if let Some(c) = &s.code {
                    let _ = writeln!(out, "\\texttt{{{}}}\\par", t(c));
                }
                let _ = writeln!(out, "\\hspace*{{1em}}{mark}\\par");
            }
        }
        // A reason with a formula wider than its column is said under the row.
        let under = s.formula.is_some() && !reason_fits(&s.reason, REASON_EM);
        if under || !s.notes.is_empty() || s.diagnostic.is_some() || s.detail.is_some() {
            end(out, &mut rows);
        }
        if under {
            let _ = writeln!(
                out,
                "\\stepnote{{\\small\\color{{muted}}{}}}",
                inlines(&s.reason)
            );
        }
        for n in &s.notes {
            let _ = writeln!(out, "\\stepnote{{{}}}", inlines(n));
        }
        if let Some(d) = &s.diagnostic {
            block(
                out,
                &Block::Code {
                    text: d.clone(),
                    error: true,
                },
                0,
            );
        }
        if let Some(d) = &s.detail {
            detail(out, d);
        }
    }
    end(out, &mut rows);
}

/// The instructor's detail of a step: a table of labels and values as wide as the line, the
/// values wrapping in their column (a witness after the commas between its coordinates, a list
/// of numbers after its commas), so that a long value never runs into the margin.
fn detail(out: &mut String, d: &Detail) {
    let _ = writeln!(
        out,
        "{{\\small\\color{{muted}}\\hspace*{{2em}}{}:\\par\n\\hspace*{{2em}}\\begin{{tabularx}}{{\\dimexpr\\linewidth-2em\\relax}}{{@{{}}l>{{\\raggedright\\arraybackslash}}X@{{}}}}",
        t(&d.summary)
    );
    for (label, value) in &d.rows {
        let _ = writeln!(out, "{} & {} \\\\", t(label), detail_value(value));
    }
    out.push_str("\\end{tabularx}}\\par\n");
}

/// The width (in em) at which a formula in the instructor's detail breaks into lines.
const DETAIL_EM: f32 = 26.0;

/// A value of the instructor's detail: text the engine printed that is not a formula (an
/// angle list `[∠(cos c, sin s), …]`) as running text, which breaks at its spaces; a formula
/// wider than the column broken into aligned lines; anything else as [`inlines`] has it.
fn detail_value(value: &[Inline]) -> String {
    let mut out = String::new();
    for i in value {
        match i {
            Inline::Math(Node::Text(s)) => out.push_str(&prose(s)),
            Inline::Math(n) if width_em(n) > DETAIL_EM => {
                let _ = write!(out, "${}$", latex_broken(n, DETAIL_EM));
            }
            other => out.push_str(&inlines(std::slice::from_ref(other))),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::pdf_string;

    #[test]
    fn a_pdf_string_has_the_letters_and_escapes_the_rest() {
        assert_eq!(pdf_string("ϑ, τ and Γ"), "ϑ, τ and Γ");
        assert_eq!(pdf_string("$\\tau + \\pi$"), "\\$τ + π\\$");
        assert_eq!(
            pdf_string("\\frac 50% a_b"),
            "\\textbackslash{}frac 50\\% a\\_b"
        );
        assert_eq!(
            pdf_string("x^2 ~ {y}"),
            "x\\textasciicircum{}2 \\textasciitilde{} \\{y\\}"
        );
    }

    #[test]
    fn long_identifiers_break_after_their_underscores_and_subscripts_never() {
        assert_eq!(
            super::prose("quat_from_matrix and q_w"),
            "quat\\_\\allowbreak{}from\\_\\allowbreak{}matrix and q\\_w"
        );
    }

    #[test]
    fn a_table_wider_than_the_line_wraps_its_columns() {
        use crate::doc::{Align, Block, Inline};
        let cell = |s: &str| vec![Inline::Text(s.to_string())];
        let table = |width: usize| Block::Table {
            align: vec![Align::Left, Align::Left],
            head: vec![cell("slip"), cell("why")],
            rows: vec![vec![cell("a"), cell(&"word ".repeat(width))]],
        };
        let mut narrow = String::new();
        super::blocks(&mut narrow, &[table(2)], 0);
        assert!(narrow.contains("\\begin{tabular}{ll}"), "{narrow}");
        let mut wide = String::new();
        super::blocks(&mut wide, &[table(40)], 0);
        assert!(wide.contains("p{\\dimexpr0."), "{wide}");
        assert!(!wide.contains("{tabular}{ll}"), "{wide}");
    }
}
