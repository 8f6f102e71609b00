//! A file's trace as protocol diagnostics: each step that is not verified at its own range,
//! with its verdict, witness and hints in the message and the lines it was checked against as
//! related information; syntax errors and warnings at their columns.

use super::actions::quick_fixes;
use super::document::{Doc, Encoding};
use crate::check::{
    elide_long_numbers as el, ContextKind, FileTrace, Item, Relation, Statement, StepTrace, Verdict,
};
use crate::lang::{ChainItem, StmtKind};
use lsp_types::{
    CodeAction, Diagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, Location,
    NumberOrString, Range, Uri,
};

/// The diagnostics of one check of a document, each with its quick fixes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Published {
    /// The diagnostics, in source order.
    pub diagnostics: Vec<Diagnostic>,
    /// The quick fixes, each naming its diagnostic.
    pub actions: Vec<CodeAction>,
}

/// The severity of a step's verdict: `None` for a verified step.
pub fn severity(v: Verdict) -> Option<DiagnosticSeverity> {
    match v {
        Verdict::Verified => None,
        Verdict::Refuted | Verdict::ErratumHolds | Verdict::Error => {
            Some(DiagnosticSeverity::ERROR)
        }
        Verdict::Erratum => Some(DiagnosticSeverity::INFORMATION),
    }
}

/// The diagnostics and quick fixes of `trace`, a check of `doc`.
pub fn of_trace(trace: &FileTrace, doc: &Doc, uri: &Uri, enc: Encoding) -> Published {
    let mut out = Published::default();
    for item in &trace.items {
        let Item::Step(t) = item else { continue };
        let Some(sev) = severity(t.verdict) else {
            continue;
        };
        let range = step_range(doc, t, enc);
        let d = Diagnostic {
            range,
            severity: Some(sev),
            code: Some(NumberOrString::String(code(t).to_string())),
            source: Some("quatlab".to_string()),
            message: step_message(t),
            related_information: related(trace, doc, t, uri, enc),
            ..Default::default()
        };
        out.actions.extend(quick_fixes(doc, t, &d, uri, enc));
        out.diagnostics.push(d);
    }
    for e in &trace.syntax_errors {
        let range = col_range(doc, e.line, e.column, e.rendered.carets, enc);
        out.diagnostics.push(Diagnostic {
            range,
            severity: Some(DiagnosticSeverity::ERROR),
            code: Some(NumberOrString::String("syntax".to_string())),
            source: Some("quatlab".to_string()),
            message: format!("syntax error: {}", e.message),
            ..Default::default()
        });
    }
    for w in &trace.warnings {
        let range = col_range(doc, w.line, w.column, w.rendered.carets, enc);
        out.diagnostics.push(Diagnostic {
            range,
            severity: Some(DiagnosticSeverity::WARNING),
            code: Some(NumberOrString::String("warning".to_string())),
            source: Some("quatlab".to_string()),
            message: w.message.to_string(),
            ..Default::default()
        });
    }
    out.diagnostics.sort_by_key(|d| {
        (
            d.range.start.line,
            d.range.start.character,
            d.range.end.line,
            d.range.end.character,
        )
    });
    out
}

/// The diagnostic's code: the verdict as the reports spell it (`mistake` for a confirmed
/// common mistake).
fn code(t: &StepTrace) -> &'static str {
    match t.verdict {
        Verdict::Erratum if t.mistake.is_some() => "mistake",
        v => v.as_str(),
    }
}

/// The message of a step that is not verified: its verdict and summary, the witness and the
/// hints, worded as the text report words them.
fn step_message(t: &StepTrace) -> String {
    let verdict = match t.verdict {
        Verdict::Erratum if t.mistake.is_some() => "mistake (refuted, as the file says)",
        Verdict::Erratum => "erratum (refuted, as the file says)",
        v => v.as_str(),
    };
    let mut lines = vec![format!("{verdict}: {}", el(&t.message))];
    if let Relation::Rel(r) = t.relation {
        lines.push(format!(
            "step: {} {} {}",
            el(&t.lhs),
            r.as_str(),
            el(&t.rhs)
        ));
    }
    if let Some(e) = &t.erratum {
        lines.push(format!("erratum: {e}"));
    }
    if let Some(e) = &t.mistake {
        lines.push(format!("mistake: {e}"));
    }
    if let Some(w) = &t.witness {
        let mut at: Vec<String> = w.angles.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        at.extend(w.point.iter().map(|(k, v)| format!("{k} = {}", el(v))));
        let at = if at.is_empty() {
            "(no free symbols)".to_string()
        } else {
            at.join(", ")
        };
        lines.push(format!("witness: {at}"));
        lines.push(format!("  lhs = {}", el(&w.lhs)));
        lines.push(format!("  rhs = {}", el(&w.rhs)));
        lines.push(format!("  lhs - rhs = {}", el(&w.residual)));
    }
    for c in &t.side_conditions {
        let tag = if c.assumed { " (assumed)" } else { "" };
        lines.push(format!("side condition: {}{tag}", el(&c.text)));
    }
    for h in &t.hints {
        lines.push(format!("hint: {}", el(&h.text())));
    }
    if let Some(r) = &t.recovery {
        lines.push(r.to_string());
    }
    if let Some(d) = &t.diagnostic {
        // `FILE:LINE:COL: message`, unless the message is already the summary.
        if !d.message.ends_with(t.message.as_str()) {
            lines.push(el(&d.head()).into_owned());
        }
    }
    lines.join("\n")
}

/// The range of `n` characters from the 1-based character column `col` of `line`.
fn col_range(doc: &Doc, line: usize, col: usize, n: usize, enc: Encoding) -> Range {
    let start = doc.offset_of_col(line, col);
    doc.range(start, doc.advance_chars(start, n), enc)
}

/// The range of a step: a chain step from its relation to its end, a one-line claim its
/// relation `A = B`; a statement that failed to evaluate at the expression the error names
/// (its diagnostic's column and carets); else the line.
fn step_range(doc: &Doc, t: &StepTrace, enc: Encoding) -> Range {
    if let Relation::Rel(_) = t.relation {
        if let Some((start, end)) = step_span(doc, t.line) {
            return doc.range(start, end, enc);
        }
    }
    if let Some(d) = &t.diagnostic {
        if d.at.line == t.line || t.relation != Relation::Failed(Statement::File) {
            return col_range(doc, d.at.line, d.at.col, d.carets, enc);
        }
    }
    doc.line_range(t.line, enc)
}

/// The byte span of the step on `line`: from its relation to its end, and for the step of a
/// one-line claim from the claim's first expression.
fn step_span(doc: &Doc, line: usize) -> Option<(usize, usize)> {
    for st in &doc.file.stmts {
        let StmtKind::Claim(c) = &st.kind else {
            continue;
        };
        for item in &c.items {
            if let ChainItem::Step(s) = item {
                if s.line == line {
                    let start = if s.line == st.line {
                        c.first.span.start
                    } else {
                        s.span.start
                    };
                    return Some((start, s.span.end));
                }
            }
        }
    }
    None
}

/// The lines a step involves: the line it is checked against, the refuted lines it was
/// checked across, and the assumptions in force (those of its section above it).
fn related(
    trace: &FileTrace,
    doc: &Doc,
    t: &StepTrace,
    uri: &Uri,
    enc: Encoding,
) -> Option<Vec<DiagnosticRelatedInformation>> {
    let at = |line: usize, message: String| DiagnosticRelatedInformation {
        location: Location {
            uri: uri.clone(),
            range: doc.line_range(line, enc),
        },
        message,
    };
    let mut out = Vec::new();
    if t.against_line != t.line {
        out.push(at(
            t.against_line,
            format!("the left side `{}`, checked against", el(&t.lhs)),
        ));
    }
    for l in &t.across {
        out.push(at(*l, "a failed line the step was checked across".into()));
    }
    let mut assumptions = Vec::new();
    for c in trace.context.iter().filter(|c| c.line < t.line) {
        match &c.kind {
            ContextKind::Section { .. } => assumptions.clear(),
            ContextKind::Assume { condition, .. } => {
                assumptions.push(at(c.line, format!("assumption in force: {condition}")))
            }
            _ => {}
        }
    }
    out.extend(assumptions);
    (!out.is_empty()).then_some(out)
}
