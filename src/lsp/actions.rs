//! Quick fixes: each hint of a refuted step rewrites the step into one the checker found to
//! hold (`Hint.rewrite`); the fix makes that edit, replacing the side or sides that changed
//! with the rewrite printed by [`crate::lang::to_source`], and adding the assumption a hint
//! names above the claim.

use super::document::{Doc, Encoding};
use crate::check::StepTrace;
use crate::lang::{to_source, ChainItem, Expr, Span, StmtKind};
use lsp_types::{CodeAction, CodeActionKind, Diagnostic, Position, Range, TextEdit, Uri};
use std::collections::HashMap;

/// The quick fixes of the step `t`, each attached to its diagnostic `d`.
// `WorkspaceEdit::changes` is keyed by `Uri`, which clippy counts as a mutable key type.
#[allow(clippy::mutable_key_type)]
pub fn quick_fixes(
    doc: &Doc,
    t: &StepTrace,
    d: &Diagnostic,
    uri: &Uri,
    enc: Encoding,
) -> Vec<CodeAction> {
    let mut out = Vec::new();
    for (i, h) in t.hints.iter().enumerate() {
        let Some(edits) = hint_edits(doc, t, h, enc) else {
            continue;
        };
        let step = h.step();
        let rel = t.relation.rel().map_or("=", |r| r.as_str());
        let title = match &step.assume {
            Some(a) => format!("quatlab: assume {a} (the step holds under it)"),
            None => format!(
                "quatlab: rewrite the step as `{} {rel} {}`",
                step.lhs, step.rhs
            ),
        };
        let mut changes = HashMap::new();
        changes.insert(uri.clone(), edits);
        out.push(CodeAction {
            title,
            kind: Some(CodeActionKind::QUICKFIX),
            diagnostics: Some(vec![d.clone()]),
            edit: Some(lsp_types::WorkspaceEdit {
                changes: Some(changes),
                ..Default::default()
            }),
            is_preferred: Some(i == 0),
            ..Default::default()
        });
    }
    out
}

/// The edits that turn the step `t` into a hint's rewrite: the right side (the step's
/// expression) and the left side (the expression of the line it is checked against) where
/// they changed, and an `assume` line above the claim for a hint that names one. `None` when
/// the step is not found or nothing would change.
fn hint_edits(
    doc: &Doc,
    t: &StepTrace,
    h: &crate::check::Hint,
    enc: Encoding,
) -> Option<Vec<TextEdit>> {
    let (claim_line, first, steps) = doc.file.stmts.iter().find_map(|st| {
        let StmtKind::Claim(c) = &st.kind else {
            return None;
        };
        let steps: Vec<(usize, &Expr)> = c
            .items
            .iter()
            .filter_map(|i| match i {
                ChainItem::Step(s) => Some((s.line, &s.expr)),
                _ => None,
            })
            .collect();
        steps
            .iter()
            .any(|(l, _)| *l == t.line)
            .then_some((st.line, &c.first, steps))
    })?;
    let expr_on = |line: usize| -> Option<&Expr> {
        if line == t.line {
            return steps.iter().find(|(l, _)| *l == line).map(|(_, e)| *e);
        }
        if line == claim_line {
            return Some(first);
        }
        steps.iter().find(|(l, _)| *l == line).map(|(_, e)| *e)
    };
    let rhs = expr_on(t.line)?;
    let lhs = if t.against_line == t.line {
        first
    } else {
        expr_on(t.against_line)?
    };
    let mut edits = Vec::new();
    let replace = |e: &Expr, by: &Expr, edits: &mut Vec<TextEdit>| {
        let new = to_source(by);
        if new != to_source(e) {
            edits.push(TextEdit {
                range: span_range(doc, e.span, enc),
                new_text: new,
            });
        }
    };
    replace(lhs, &h.rewrite.lhs, &mut edits);
    replace(rhs, &h.rewrite.rhs, &mut edits);
    if let Some(a) = h.step().assume {
        let line_text = doc.line_text(claim_line);
        let indent: String = line_text
            .chars()
            .take_while(|c| c.is_whitespace())
            .collect();
        let at = doc.position(doc.line_span(claim_line).0, enc);
        edits.push(TextEdit {
            range: Range::new(at, at),
            new_text: format!("{indent}assume {a}\n"),
        });
    }
    if edits.is_empty() {
        return None;
    }
    edits.sort_by_key(|e| std::cmp::Reverse((e.range.start.line, e.range.start.character)));
    Some(edits)
}

/// The protocol range of an expression's span.
fn span_range(doc: &Doc, s: Span, enc: Encoding) -> Range {
    doc.range(s.start, s.end, enc)
}

/// Applies text edits (the quick fixes' own, non-overlapping) to `text`, as an editor does.
pub fn apply_edits(text: &str, edits: &[TextEdit], enc: Encoding) -> String {
    let doc = Doc::new("", text, crate::driver::FileKind::Proof);
    let offset = |p: Position| doc.offset(p, enc) + doc.base;
    let mut spans: Vec<(usize, usize, &str)> = edits
        .iter()
        .map(|e| {
            (
                offset(e.range.start),
                offset(e.range.end),
                e.new_text.as_str(),
            )
        })
        .collect();
    spans.sort_by_key(|(s, _, _)| std::cmp::Reverse(*s));
    let mut out = text.to_string();
    for (s, e, new) in spans {
        if s <= e && e <= out.len() && out.is_char_boundary(s) && out.is_char_boundary(e) {
            out.replace_range(s..e, new);
        }
    }
    out
}
