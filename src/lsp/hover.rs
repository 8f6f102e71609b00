//! Hover: the exact value of the innermost expression under the cursor, in its statement's
//! context, with its `f64` value at the sample point and its kind.
//!
//! The expression is evaluated as a `show` is, by [`crate::check::show_last`]: the lines that
//! set the scene above the statement (declarations, `let`s, assumptions, sections; the claims,
//! `show`s and figures above are left out, as they change nothing), the substitutions of the
//! claim's `with` lines above the cursor as assumptions, and `show` of the expression's text.

use super::document::{Doc, Encoding};
use crate::lang::ast::for_each_child;
use crate::lang::{Assume, ChainItem, Expr, Span, Stmt, StmtKind};
use lsp_types::{Hover, HoverContents, MarkupContent, MarkupKind, Position};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The hover at `pos`, if an expression is there.
pub fn hover(doc: &Doc, pos: Position, enc: Encoding) -> Option<Hover> {
    if !doc.has_proof {
        return None;
    }
    let off = doc.offset(pos, enc);
    let st = doc
        .file
        .stmts
        .iter()
        .find(|st| st.span.start <= off && off <= st.span.end)?;
    // The expression under the character at the cursor; at the end of one (the cursor after
    // its last character), that one.
    let mut best: Option<Span> = None;
    for e in stmt_exprs(st) {
        innermost(e, off, false, &mut best);
    }
    if best.is_none() {
        for e in stmt_exprs(st) {
            innermost(e, off, true, &mut best);
        }
    }
    let span = best?;
    let text = doc.proof.get(span.start..span.end)?.trim();
    let src = hover_source(doc, st, off, text);
    let heads: Vec<(usize, String)> = doc
        .headings
        .iter()
        .filter(|(l, _)| *l < st.line)
        .cloned()
        .collect();
    let shown = catch_unwind(AssertUnwindSafe(|| {
        crate::check::show_last(&doc.path, &src, &heads)
    }))
    .ok()??;
    let value = match shown {
        Ok((s, kind)) => {
            let mut md = format!("**{}** `{}`\n\n", kind_label(&kind), s.expr);
            md.push_str("exact:\n```text\n");
            md.push_str(&layout(&s.exact, &kind));
            md.push_str("\n```\n");
            if let Some(f) = &s.float {
                let at = if s.float_error.is_some() {
                    "f64"
                } else {
                    "f64 at the sample point"
                };
                md.push_str(&format!("{at}:\n```text\n{}\n```\n", layout(f, &kind)));
                if let Some(err) = &s.float_error {
                    md.push_str(&format!("f64 − exact: `{err}`\n"));
                }
            }
            md
        }
        Err(t) => format!("`{text}`: cannot be evaluated here: {}", t.message),
    };
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value,
        }),
        range: Some(doc.range(span.start, span.end, enc)),
    })
}

/// The kind as a label: `a quaternion` → `quaternion`.
fn kind_label(kind: &str) -> &str {
    kind.strip_prefix("an ")
        .or_else(|| kind.strip_prefix("a "))
        .unwrap_or(kind)
}

/// The proof text that evaluates `expr` in the context of statement `st` at offset `off`.
fn hover_source(doc: &Doc, st: &Stmt, off: usize, expr: &str) -> String {
    // The lines of the statements that are checked (not scene-setting) are left empty.
    let mut skip = vec![false; doc.line_count() + 2];
    for s in &doc.file.stmts {
        if matches!(
            s.kind,
            StmtKind::Claim(_) | StmtKind::Show(_) | StmtKind::Figure(_)
        ) {
            let last = doc.line_of(s.span.end.saturating_sub(1).max(s.span.start));
            for slot in skip.iter_mut().take(last + 1).skip(s.line) {
                *slot = true;
            }
        }
    }
    let mut src = String::new();
    for line in 1..st.line {
        if !skip.get(line).copied().unwrap_or(false) {
            src.push_str(doc.line_text(line));
        }
        src.push('\n');
    }
    if let StmtKind::Claim(c) = &st.kind {
        for item in &c.items {
            if let ChainItem::With(w) = item {
                if w.span.end <= off {
                    for s in &w.substs {
                        if let Some(t) = doc.proof.get(s.span.start..s.span.end) {
                            src.push_str(&format!("assume {}\n", t.trim()));
                        }
                    }
                }
            }
        }
    }
    // A statement that is itself scene-setting (a `let`, an assumption) is evaluated before it
    // takes effect: the value of its expression, not of what it defines.
    src.push_str("show ");
    src.push_str(expr);
    src.push('\n');
    src
}

/// The expressions of a statement, for the search of the one under the cursor.
fn stmt_exprs(st: &Stmt) -> Vec<&Expr> {
    match &st.kind {
        StmtKind::Claim(c) => {
            let mut out = vec![&c.first];
            for i in &c.items {
                match i {
                    ChainItem::Step(s) => out.push(&s.expr),
                    ChainItem::With(w) => out.extend(w.substs.iter().map(|s| &s.value)),
                    ChainItem::Invalid { .. } => {}
                }
            }
            out
        }
        StmtKind::Show(e) => vec![e],
        StmtKind::Let(l) => vec![&l.value],
        StmtKind::Assume(a) => match a {
            Assume::Subst(s) => vec![&s.value],
            Assume::Unit { arg } => vec![arg],
            Assume::Order { expr, .. } | Assume::NonZero { expr } => vec![expr],
            Assume::Range { lo, hi, .. } => vec![&lo.value, &hi.value],
        },
        StmtKind::Figure(f) => f.exprs(),
        StmtKind::Meta(_) | StmtKind::Decl(_) => Vec::new(),
    }
}

/// The innermost expression of `e` whose span holds the character at `off` (with `at_end`,
/// also one that ends at `off`).
fn innermost(e: &Expr, off: usize, at_end: bool, best: &mut Option<Span>) {
    let holds = e.span.start <= off && (off < e.span.end || (at_end && off == e.span.end));
    if !holds || e.span.start == e.span.end {
        return;
    }
    let better = best.is_none_or(|b| e.span.end - e.span.start <= b.end - b.start);
    if better {
        *best = Some(e.span);
    }
    for_each_child(e, &mut |c| innermost(c, off, at_end, best));
}

/// A value laid out for the hover: a matrix one row a line with its columns aligned; anything
/// else as it is.
fn layout(value: &str, kind: &str) -> String {
    if !kind.contains("matrix") {
        return value.to_string();
    }
    let Some(inner) = value
        .trim()
        .strip_prefix('[')
        .and_then(|v| v.strip_suffix(']'))
    else {
        return value.to_string();
    };
    let rows: Vec<Vec<String>> = split_top(inner)
        .iter()
        .map(|r| {
            let r = r.trim();
            let r = r
                .strip_prefix('[')
                .and_then(|v| v.strip_suffix(']'))
                .unwrap_or(r);
            split_top(r).iter().map(|c| c.trim().to_string()).collect()
        })
        .collect();
    let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols)
        .map(|j| {
            rows.iter()
                .filter_map(|r| r.get(j))
                .map(|c| c.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    rows.iter()
        .map(|r| {
            let cells: Vec<String> = r
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    let pad = widths.get(j).copied().unwrap_or(0) - c.chars().count();
                    format!("{}{c}", " ".repeat(pad))
                })
                .collect();
            format!("[ {} ]", cells.join("  "))
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Splits at the commas outside brackets and parentheses.
fn split_top(s: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    for (i, c) in s.char_indices() {
        match c {
            '[' | '(' => depth += 1,
            ']' | ')' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&s[start..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_matrix_is_laid_out_row_by_row() {
        let m = layout("[[1, 0], [0, -1/2]]", "a 2×2 matrix");
        assert_eq!(m, "[ 1     0 ]\n[ 0  -1/2 ]");
        assert_eq!(layout("(1, 2, 3, 4)", "a quaternion"), "(1, 2, 3, 4)");
    }
}
