//! The text report: what `quatlab check` prints, and the format the snapshots pin. It is meant
//! to be read by a student: each step with its verdict, its justification, the witness and the
//! hint when it fails, its side conditions, and the `f64` evaluation where it says something
//! the exact verdict does not (at a witness, or where it disagrees with the verdict).
//!
//! [`View::Failures`] keeps only what needs the reader's attention, [`View::Quiet`] only the
//! syntax errors and the summary.

use crate::check::{
    elide_long_numbers as el, fmt_diff, FileTrace, FloatEval, Item, Relation, Statement, StepTrace,
    Summary, Verdict,
};
use crate::lang::ast::Rel;
use std::fmt::Write;

/// How much of the text report to print.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum View {
    /// Every step (`quatlab check`).
    #[default]
    Full,
    /// Only what fails: the steps that are neither `verified` nor a confirmed `erratum`
    /// (with the section and the claim they belong to), unreadable files, syntax errors,
    /// warnings and the summaries (`quatlab check --failures`). A file with nothing of that is
    /// left out when several files are reported.
    Failures,
    /// Only unreadable files and syntax errors, one line each, and the summary: of the file,
    /// or the total of several (`quatlab check --quiet`).
    Quiet,
}

/// Whether a step needs the reader's attention: it is neither `verified` nor a confirmed
/// `erratum`.
pub fn is_failure(s: &StepTrace) -> bool {
    !matches!(s.verdict, Verdict::Verified | Verdict::Erratum)
}

/// The relative bound within which `f64` may differ from the exact verdict: `10⁻⁶` times the
/// largest magnitude of the components shown (at least 1).
pub const F64_RELATIVE_BOUND: f64 = 1e-6;

/// The largest magnitude of the numbers in a printed `f64` value.
fn magnitude(s: &str) -> f64 {
    s.split([',', '(', ')', '[', ']', ';'])
        .filter_map(|x| x.trim().parse::<f64>().ok())
        .filter(|x| x.is_finite())
        .fold(0.0, |m, x| m.max(x.abs()))
}

/// Whether the `f64` evaluation `f` of a step with the relation `rel` contradicts the verdict
/// `verified` beyond [`F64_RELATIVE_BOUND`]: the sides of a verified `=` or `~` differ, those
/// of a verified `≠` agree, a verified inequality fails in `f64`. A value that is not a number
/// (`NaN`, an infinity) always disagrees.
pub fn float_disagrees(rel: Option<Rel>, f: &FloatEval) -> bool {
    let tol = F64_RELATIVE_BOUND * 1f64.max(magnitude(&f.lhs)).max(magnitude(&f.rhs));
    if !f.diff.is_finite() {
        return true;
    }
    let beyond = f.diff > tol;
    match rel {
        Some(Rel::Eq | Rel::Sim) => beyond,
        Some(Rel::Ne) => !beyond,
        Some(r) => {
            let scalar = |x: &str| x.trim().parse::<f64>().ok();
            let (Some(l), Some(rr)) = (scalar(&f.lhs), scalar(&f.rhs)) else {
                // Not two numbers: nothing to compare beside the verdict.
                return false;
            };
            if !l.is_finite() || !rr.is_finite() {
                return true;
            }
            match r {
                Rel::Lt | Rel::Le => l > rr && beyond,
                _ => l < rr && beyond,
            }
        }
        // A statement without a relation: keep what it has.
        None => true,
    }
}

/// Whether the report shows a step's `f64` line: on every step that is not `verified` (at its
/// witness, when it has one), and on a verified step only where the `f64` evaluation disagrees
/// with the exact verdict ([`float_disagrees`]).
pub fn shows_float(s: &StepTrace) -> bool {
    match &s.float {
        None => false,
        Some(f) => s.verdict != Verdict::Verified || float_disagrees(s.relation.rel(), f),
    }
}

/// The report of one file.
pub fn text_file(f: &FileTrace) -> String {
    text_file_with(f, View::Full)
}

/// Whether a file has something to show in [`View::Failures`].
fn has_failures(f: &FileTrace) -> bool {
    f.unreadable.is_some()
        || !f.syntax_errors.is_empty()
        || !f.warnings.is_empty()
        || f.steps().any(is_failure)
}

/// The lines of [`View::Quiet`] before the summary: unreadable files and syntax errors,
/// `FILE:LINE:COLUMN: message`.
fn quiet_problems(out: &mut String, f: &FileTrace) {
    if let Some(u) = &f.unreadable {
        let _ = writeln!(out, "{}: {u}", f.path);
    }
    for e in &f.syntax_errors {
        let _ = writeln!(
            out,
            "{}:{}:{}: {}",
            f.path,
            e.line,
            e.column,
            el(&e.message)
        );
    }
}

/// The report of one file, in the view `view`.
pub fn text_file_with(f: &FileTrace, view: View) -> String {
    let mut out = String::new();
    if view == View::Quiet {
        quiet_problems(&mut out, f);
        let _ = writeln!(out, "{}", summary_line_of(std::slice::from_ref(f)));
        return out;
    }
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
        let _ = writeln!(
            out,
            "\nsyntax error:\n{}",
            e.rendered.to_string().trim_end()
        );
    }
    for w in &f.warnings {
        let _ = writeln!(out, "\nwarning: {}", w.rendered.to_string().trim_end());
    }
    if view == View::Failures {
        failures(&mut out, f);
    } else {
        items(&mut out, f);
    }
    let _ = writeln!(out, "\n{}", summary_line_of(std::slice::from_ref(f)));
    out
}

/// The failing steps of `f`, each after the section heading and the claim line it belongs to.
fn failures(out: &mut String, f: &FileTrace) {
    let mut section: Option<&str> = None;
    let mut claim: Option<(usize, &str)> = None;
    for item in &f.items {
        match item {
            Item::Section { title } => {
                section = Some(title);
                claim = None;
            }
            Item::Claim { line, expr, .. } => claim = Some((*line, expr)),
            Item::Show(_) | Item::Figure(_) => claim = None,
            Item::Step(s) => {
                let in_claim = matches!(
                    s.relation,
                    Relation::Rel(_)
                        | Relation::Failed(Statement::Claim)
                        | Relation::Failed(Statement::With)
                );
                if !in_claim {
                    claim = None;
                }
                if !is_failure(s) {
                    continue;
                }
                if let Some(t) = section.take() {
                    let _ = writeln!(out, "\n§ {t}");
                }
                if let Some((line, expr)) = claim.take() {
                    let _ = writeln!(out, "\n{line:>4} | claim {expr}");
                } else if !in_claim
                    && !matches!(
                        s.relation,
                        Relation::Failed(Statement::Show | Statement::File)
                    )
                {
                    out.push('\n');
                }
                step(out, s);
            }
        }
    }
}

/// Every entry of `f`, in source order.
fn items(out: &mut String, f: &FileTrace) {
    for item in &f.items {
        match item {
            Item::Section { title } => {
                let _ = writeln!(out, "\n§ {title}");
            }
            Item::Claim { line, expr, .. } => {
                let _ = writeln!(out, "\n{line:>4} | claim {expr}");
            }
            Item::Step(s) => step(out, s),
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
    for l in &s.laws {
        let _ = writeln!(out, "     |     law: {}", l.text());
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
        let _ = writeln!(out, "     |     hint: {}", el(&h.text()));
    }
    if let Some(r) = &s.recovery {
        let _ = writeln!(out, "     |     {r}");
    }
    if let Some(f) = s.float.as_ref().filter(|_| shows_float(s)) {
        // A side that is not a finite number has no difference (`diff` is `NaN`).
        let diff = if f.diff.is_nan() {
            String::new()
        } else {
            format!(", |difference| {}", fmt_diff(f.diff))
        };
        let _ = writeln!(
            out,
            "     |     f64 at the {} point: lhs {}, rhs {}{diff}",
            f.at.name(),
            f.lhs,
            f.rhs,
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
        for (i, l) in d.to_string().trim_end().lines().enumerate() {
            let l = if i == 0 { el(l) } else { l.into() };
            let _ = writeln!(out, "     |     {l}");
        }
    }
}

/// `summary: N verified, …`.
fn summary_line(s: &Summary) -> String {
    format!(
        "summary: {} verified, {} refuted, {} erratum, {} erratum-holds, {} error",
        s.verified, s.refuted, s.erratum, s.erratum_holds, s.error
    )
}

/// `1 syntax error`, `2 syntax errors`.
fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// The summary of `files`: `summary_line`, followed by the number of syntax errors and of
/// files that could not be checked (unreadable, or Markdown without a `quatlab` block) when
/// there are any (`…, 0 error, 1 syntax error`, `…, 0 error, 1 file not checked`); each makes
/// the exit status 2.
pub fn summary_line_of(files: &[FileTrace]) -> String {
    let mut line = summary_line(&Summary::of(files));
    let syntax: usize = files.iter().map(|f| f.syntax_errors.len()).sum();
    let unreadable = files.iter().filter(|f| f.unreadable.is_some()).count();
    if syntax > 0 {
        line.push_str(&format!(
            ", {}",
            count(syntax, "syntax error", "syntax errors")
        ));
    }
    if unreadable > 0 {
        line.push_str(&format!(
            ", {}",
            count(unreadable, "file not checked", "files not checked")
        ));
    }
    line
}

/// The report of several files.
pub fn text_report(files: &[FileTrace]) -> String {
    text_report_with(files, View::Full)
}

/// The report of several files, in the view `view`.
pub fn text_report_with(files: &[FileTrace], view: View) -> String {
    let mut out = String::new();
    if view == View::Quiet {
        if let [f] = files {
            return text_file_with(f, view);
        }
        for f in files {
            quiet_problems(&mut out, f);
        }
        out.push_str(&format!("total {}\n", summary_line_of(files)));
        return out;
    }
    for f in files {
        if view == View::Failures && files.len() > 1 && !has_failures(f) {
            continue;
        }
        out.push_str(&text_file_with(f, view));
        out.push('\n');
    }
    if files.len() > 1 {
        out.push_str(&format!("total {}\n", summary_line_of(files)));
    }
    out
}
