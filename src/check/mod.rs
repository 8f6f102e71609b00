//! The checker: decides every step of a proof file exactly, finds witnesses, tries the usual
//! slips, evaluates in `f64` beside the exact verdict, and builds the [`FileTrace`].

mod audited;
mod branches;
mod candidates;
mod certify;
mod checker;
mod compare;
mod convention;
mod decide;
mod figure;
mod fmt;
mod hints;
mod order;
mod ranges;
mod rewrite;
mod rotation;
mod scope;
mod sides;
mod signs;
mod substs;
#[cfg(test)]
mod testing;
mod trace;
mod user_fns;
mod warnings;
mod witness;

use crate::lang::diag::{SourceDiagnostic, SourceMap};
pub(crate) use fmt::{elide_long_numbers, fmt_diff};
use scope::Checker;
pub use trace::*;

/// Checks the source of one proof file.
pub fn check_source(path: &str, src: &str) -> FileTrace {
    check_source_with_sections(path, src, &[])
}

/// Checks proof text in which `headings` also start sections: each `(line, title)` is a
/// `section: title` on that (otherwise blank) line, as the Markdown headings of a literate
/// document are. A heading followed by a `section:` line before any other statement starts no
/// section of its own: the `section:` line starts it.
pub fn check_source_with_sections(
    path: &str,
    src: &str,
    headings: &[(usize, String)],
) -> FileTrace {
    run_checker(path, src, headings).0
}

/// The value of the last `show` of `src` (checked as [`check_source_with_sections`] checks
/// it) with the kind of that value (`a scalar`, `a quaternion`, `a 3×3 matrix`): how an editor
/// evaluates an expression in the context of the statements above it, by writing it as a
/// `show` there. `None` if there is no `show`; a `show` that fails to evaluate gives its
/// error step instead.
pub fn show_last(
    path: &str,
    src: &str,
    headings: &[(usize, String)],
) -> Option<Result<(ShowTrace, String), StepTrace>> {
    let (trace, kinds) = run_checker(path, src, headings);
    match trace.items.into_iter().last()? {
        Item::Show(s) => {
            let kind = kinds
                .into_iter()
                .rev()
                .find(|(l, _)| *l == s.line)
                .map(|(_, k)| k)
                .unwrap_or_default();
            Some(Ok((s, kind)))
        }
        Item::Step(t) if t.relation == Relation::Failed(Statement::Show) => Some(Err(t)),
        _ => None,
    }
}

/// Checks proof text as [`check_source_with_sections`] does, also giving the kind of each
/// value a `show` evaluated, with its line.
fn run_checker(
    path: &str,
    src: &str,
    headings: &[(usize, String)],
) -> (FileTrace, Vec<(usize, String)>) {
    // A byte-order mark is not part of the text.
    let src = src.strip_prefix('\u{feff}').unwrap_or(src);
    let (mut file, diags) = crate::lang::parse(src);
    insert_heading_sections(&mut file, src, headings);
    let map = SourceMap::new(src);
    let syntax_errors = diags
        .iter()
        .map(|d| {
            let lc = map.line_col(d.span.start);
            SyntaxError {
                line: lc.line,
                column: lc.col,
                message: d.message.clone(),
                rendered: SourceDiagnostic::new(path, src, d),
            }
        })
        .collect();
    let broken = unreadable_assumptions(src, &diags, &map);
    let mut ck = Checker::new(path, src);
    ck.run(&file, diags.is_empty(), &broken);
    ck.show_rotations();
    let warnings = ck.warnings(&file, &map);
    let trace = FileTrace {
        path: path.to_string(),
        title: ck.title,
        source: ck.source,
        syntax_errors,
        unreadable: None,
        items: ck.items,
        context: ck.context,
        warnings,
    };
    (trace, ck.shown_kinds)
}

/// Puts a `section:` statement for each heading among the statements, in line order.
fn insert_heading_sections(
    file: &mut crate::lang::ast::File,
    src: &str,
    headings: &[(usize, String)],
) {
    use crate::lang::ast::{Meta, MetaKey, Stmt, StmtKind};
    if headings.is_empty() {
        return;
    }
    let line_starts: Vec<usize> = std::iter::once(0)
        .chain(src.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let is_section = |st: &Stmt| matches!(&st.kind, StmtKind::Meta(m) if m.key == MetaKey::Section);
    let mut out = Vec::with_capacity(file.stmts.len() + headings.len());
    let mut rest = std::mem::take(&mut file.stmts).into_iter().peekable();
    for (line, title) in headings {
        while let Some(st) = rest.next_if(|st| st.line < *line) {
            out.push(st);
        }
        if rest.peek().is_some_and(&is_section) {
            // The block's own `section:` line starts this section.
            continue;
        }
        let at = line_starts
            .get(line.saturating_sub(1))
            .copied()
            .unwrap_or(src.len());
        out.push(Stmt {
            kind: StmtKind::Meta(Meta {
                key: MetaKey::Section,
                text: title.clone(),
            }),
            span: crate::lang::Span::new(at, at),
            line: *line,
        });
    }
    out.extend(rest);
    file.stmts = out;
}

/// The `assume` lines that did not parse, each with the names written on it, in line order.
/// The statements after such a line in its section that use one of those names are not judged
/// without it (as after an assumption that could not be used): the assumption was meant to
/// hold for them, and a verdict on the rest of the assumption set would be about another
/// question.
fn unreadable_assumptions(
    src: &str,
    diags: &[crate::lang::diag::Diagnostic],
    map: &SourceMap,
) -> Vec<(usize, Vec<String>)> {
    let lines: Vec<&str> = src.lines().collect();
    let mut out: Vec<(usize, Vec<String>)> = Vec::new();
    for d in diags {
        let line = map.line_col(d.span.start).line;
        if out.iter().any(|(l, _)| *l == line) {
            continue;
        }
        let Some(text) = line.checked_sub(1).and_then(|i| lines.get(i)) else {
            continue;
        };
        let rest = text.trim_start();
        let is_assume = rest
            .strip_prefix("assume")
            .is_some_and(|r| r.is_empty() || r.starts_with(char::is_whitespace));
        if !is_assume {
            continue;
        }
        let mut names: Vec<String> = Vec::new();
        for t in crate::lang::lexer::lex(text) {
            if let crate::lang::lexer::TokenKind::Name(n) = t.kind {
                if !names.contains(&n) {
                    names.push(n);
                }
            }
        }
        if names.is_empty() {
            names.push(scope::EVERY_NAME.to_string());
        }
        out.push((line, names));
    }
    out.sort_by_key(|(l, _)| *l);
    out
}
