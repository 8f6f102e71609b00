//! The text report: what `quatlab check` prints, and the format the snapshots pin. It is meant
//! to be read by a student: each step with its verdict, its justification, the witness and the
//! hint when it fails, its side conditions, and the `f64` evaluation beside the exact verdict.

use crate::check::{
    elide_long_numbers as el, fmt_diff, FileTrace, Item, Relation, Statement, StepTrace, Summary,
    Verdict,
};
use std::fmt::Write;

/// The report of one file.
pub fn text_file(f: &FileTrace) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "file: {}", f.path);
    if let Some(t) = &f.title {
        let _ = writeln!(out, "title: {t}");
    }
    if let Some(s) = &f.source {
        let _ = writeln!(out, "source: {s}");
    }
    if let Some(u) = &f.unreadable {
        let _ = writeln!(out, "error: {u}");
    }
    for e in &f.syntax_errors {
        let _ = writeln!(out, "\nsyntax error:\n{}", e.rendered.trim_end());
    }
    for w in &f.warnings {
        let _ = writeln!(out, "\nwarning: {}", w.rendered.trim_end());
    }
    for item in &f.items {
        match item {
            Item::Section { title } => {
                let _ = writeln!(out, "\n§ {title}");
            }
            Item::Claim { line, expr } => {
                let _ = writeln!(out, "\n{line:>4} | claim {expr}");
            }
            Item::Step(s) => step(&mut out, s),
            Item::Figure(f) => {
                let _ = writeln!(out, "\n{:>4} | figure {}", f.line, f.source);
                let _ = writeln!(out, "     |   {}", f.summary());
            }
            Item::Show(s) => {
                let _ = writeln!(out, "\n{:>4} | show {}", s.line, s.expr);
                let _ = writeln!(out, "     |   exact: {}", el(&s.exact));
                if let Some(f) = &s.float {
                    match &s.float_error {
                        Some(e) => {
                            let _ = writeln!(out, "     |   f64:   {f}   (f64 - exact: {e})");
                        }
                        None => {
                            let _ = writeln!(out, "     |   f64 at the sample point: {f}");
                        }
                    }
                }
            }
        }
    }
    let s = Summary::of(std::slice::from_ref(f));
    let _ = writeln!(out, "\n{}", summary_line(&s));
    out
}

fn step(out: &mut String, s: &StepTrace) {
    match s.relation {
        Relation::Rel(_) => {
            let _ = writeln!(out, "{:>4} |   {} {}", s.line, s.relation, s.rhs);
        }
        Relation::Failed(Statement::Show) => {
            let _ = writeln!(out, "\n{:>4} | show {}", s.line, s.lhs);
        }
        // The claim's first line is already printed.
        Relation::Failed(Statement::Claim) => {}
        // The file as a whole (it has nothing to check).
        Relation::Failed(Statement::File) => {
            let _ = writeln!(out, "\n{:>4} | (the file)", s.line);
        }
        _ => {
            let _ = writeln!(out, "{:>4} | {}", s.line, s.lhs);
        }
    }
    let mark = match s.verdict {
        Verdict::Verified => "✓ verified",
        Verdict::Refuted => "✗ refuted",
        Verdict::Erratum if s.mistake.is_some() => "✗ mistake (refuted, as the file says)",
        Verdict::Erratum => "✗ erratum (refuted, as the file says)",
        Verdict::ErratumHolds => "! erratum-holds",
        Verdict::Error => "! error",
    };
    let _ = writeln!(out, "     |     {mark}: {}", el(&s.message));
    if let Some(b) = &s.by {
        let _ = writeln!(out, "     |     by: {b}");
    }
    if let Some(e) = &s.erratum {
        let _ = writeln!(out, "     |     erratum: {e}");
    }
    if let Some(e) = &s.mistake {
        let _ = writeln!(out, "     |     mistake: {e}");
    }
    if !s.across.is_empty() {
        let lines: Vec<String> = s.across.iter().map(|l| l.to_string()).collect();
        let _ = writeln!(
            out,
            "     |     checked against line {} (across failed line {})",
            s.against_line,
            lines.join(", ")
        );
    }
    for c in &s.side_conditions {
        let tag = if c.assumed { " (assumed)" } else { "" };
        let _ = writeln!(out, "     |     side condition: {}{tag}", el(&c.text));
    }
    if let Some(w) = &s.witness {
        let pt: Vec<String> = w
            .point
            .iter()
            .map(|(k, v)| format!("{k} = {}", el(v)))
            .collect();
        let at = if pt.is_empty() {
            "(no free symbols)".to_string()
        } else {
            pt.join(", ")
        };
        let at = if w.angles.is_empty() {
            at
        } else {
            let ang: Vec<String> = w.angles.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            format!("{}, with {at}", ang.join(", "))
        };
        let _ = writeln!(out, "     |     witness: {at}");
        let _ = writeln!(out, "     |       lhs = {}", el(&w.lhs));
        let _ = writeln!(out, "     |       rhs = {}", el(&w.rhs));
        let _ = writeln!(out, "     |       lhs - rhs = {}", el(&w.residual));
    }
    for h in &s.hints {
        let _ = writeln!(out, "     |     hint: {}", el(&h.text));
    }
    if let Some(r) = &s.recovery {
        let _ = writeln!(out, "     |     {r}");
    }
    if let Some(f) = &s.float {
        let _ = writeln!(
            out,
            "     |     f64 at the {} point: lhs {}, rhs {}, |difference| {}",
            f.at.name(),
            f.lhs,
            f.rhs,
            fmt_diff(f.diff)
        );
        if !f.at.coordinates().is_empty() {
            let pt: Vec<String> =
                f.at.coordinates()
                    .iter()
                    .map(|(k, v)| format!("{k} = {v}"))
                    .collect();
            let _ = writeln!(out, "     |       at {}", pt.join(", "));
        }
    }
    if let Some(d) = &s.diagnostic {
        // The first line is `FILE:LINE:COL: message`; the source line and the caret below it
        // stay as written, so that the caret stays under its column.
        for (i, l) in d.trim_end().lines().enumerate() {
            let l = if i == 0 { el(l) } else { l.into() };
            let _ = writeln!(out, "     |     {l}");
        }
    }
}

/// `summary: N verified, …`.
pub fn summary_line(s: &Summary) -> String {
    format!(
        "summary: {} verified, {} refuted, {} erratum, {} erratum-holds, {} error",
        s.verified, s.refuted, s.erratum, s.erratum_holds, s.error
    )
}

/// The report of several files.
pub fn text_report(files: &[FileTrace]) -> String {
    let mut out = String::new();
    for f in files {
        out.push_str(&text_file(f));
        out.push('\n');
    }
    if files.len() > 1 {
        out.push_str(&format!("total {}\n", summary_line(&Summary::of(files))));
    }
    out
}
