//! The JSON report of `quatlab check --format json`.
//!
//! The shape is a contract: `{"files": [{"path", "title", "steps": [{"line", "relation",
//! "verdict", "message", …}]}], "summary": {"verified", "refuted", "erratum",
//! "erratum_holds", "error"}}`. Fields beyond those are additions (witnesses, hints and their
//! rewritten steps, floats, side conditions, syntax errors, shows, warnings, figures, and the independent audit's
//! outcome `audit`: `confirmed`, `probed`, `not-audited` with its `audit_note`, or
//! `disagreement`, which makes the step an `error`).
//!
//! The contract is the view structs of this module ([`Report`] and what it holds), and
//! nothing else: each borrows the trace and names every field it writes, so a field added to
//! a trace type (a [`Hint`], a [`SideCondition`], a [`StepTrace`]) stays
//! out of the report until a view here names it. The trace types' own `Serialize` is not the
//! report. Fields are declared in the order of their names, the order in which
//! [`json_report`]'s map keeps them, so the views serialize to the same text either way.

use crate::audit::Audit;
use crate::check::{
    FileTrace, FloatEval, Hint, HintStep, Item, ShowTrace, SideCondition, StepTrace, Summary,
    SyntaxError, Warning, Witness,
};
use crate::figure::Figure;
use serde::Serialize;
use serde_json::Value;
use std::collections::BTreeMap;

/// The whole report as one JSON value.
pub fn json_report(files: &[FileTrace]) -> Value {
    // The views hold strings, numbers, lists and maps with string keys, which always
    // convert; `Null` is never reached.
    serde_json::to_value(Report::of(files)).unwrap_or(Value::Null)
}

/// `(name, value)` pairs as a JSON object: keys in order, a repeated name's last value.
type Pairs<'a> = BTreeMap<&'a str, &'a str>;

fn pairs(p: &[(String, String)]) -> Pairs<'_> {
    p.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect()
}

/// The report: every file, then the summary of them all.
#[derive(Serialize)]
pub struct Report<'a> {
    /// One entry per file, in the order checked.
    pub files: Vec<FileView<'a>>,
    /// The counts of verdicts over all files.
    pub summary: SummaryView,
}

impl<'a> Report<'a> {
    /// The report of these files.
    pub fn of(files: &'a [FileTrace]) -> Report<'a> {
        Report {
            files: files.iter().map(FileView::of).collect(),
            summary: SummaryView::of(&Summary::of(files)),
        }
    }
}

/// The counts of verdicts.
#[derive(Serialize)]
pub struct SummaryView {
    /// Steps with the verdict `erratum` (a marked erratum that is indeed wrong).
    pub erratum: usize,
    /// Marked errata that hold after all.
    pub erratum_holds: usize,
    /// Steps that could not be decided or used.
    pub error: usize,
    /// Refuted steps.
    pub refuted: usize,
    /// Verified steps.
    pub verified: usize,
}

impl SummaryView {
    /// The view of a summary.
    pub fn of(s: &Summary) -> SummaryView {
        SummaryView {
            erratum: s.erratum,
            erratum_holds: s.erratum_holds,
            error: s.error,
            refuted: s.refuted,
            verified: s.verified,
        }
    }
}

/// One file of the report.
#[derive(Serialize)]
pub struct FileView<'a> {
    /// The figures (`figure` statements), when there are any.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub figures: Vec<FigureView<'a>>,
    /// The path as given.
    pub path: &'a str,
    /// The values of `show` statements, when there are any.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub shows: Vec<ShowView<'a>>,
    /// The file's source, when it names one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<&'a str>,
    /// Every checked step, in order.
    pub steps: Vec<StepView<'a>>,
    /// The syntax errors, when there are any.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub syntax_errors: Vec<PlaceView<'a>>,
    /// The file's title (`null` when it has none).
    pub title: Option<&'a str>,
    /// Why the file could not be checked at all.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unreadable: Option<&'a str>,
    /// The warnings, when there are any.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<PlaceView<'a>>,
}

impl<'a> FileView<'a> {
    /// The view of a file's trace.
    pub fn of(f: &'a FileTrace) -> FileView<'a> {
        FileView {
            figures: f
                .items
                .iter()
                .filter_map(|i| match i {
                    Item::Figure(g) => Some(FigureView::of(g)),
                    _ => None,
                })
                .collect(),
            path: &f.path,
            shows: f
                .items
                .iter()
                .filter_map(|i| match i {
                    Item::Show(s) => Some(ShowView::of(s)),
                    _ => None,
                })
                .collect(),
            source: f.source.as_deref(),
            steps: f.steps().map(StepView::of).collect(),
            syntax_errors: f.syntax_errors.iter().map(PlaceView::syntax).collect(),
            title: f.title.as_deref(),
            unreadable: f.unreadable.as_deref(),
            warnings: f.warnings.iter().map(PlaceView::warning).collect(),
        }
    }
}

/// A syntax error or a warning: where, and what (its rendering with the source line is the
/// text report's).
#[derive(Serialize)]
pub struct PlaceView<'a> {
    /// The 1-based column, in characters.
    pub column: usize,
    /// The 1-based line.
    pub line: usize,
    /// The message.
    pub message: &'a str,
}

impl<'a> PlaceView<'a> {
    /// The view of a syntax error.
    pub fn syntax(e: &'a SyntaxError) -> PlaceView<'a> {
        PlaceView {
            column: e.column,
            line: e.line,
            message: &e.message,
        }
    }

    /// The view of a warning.
    pub fn warning(w: &'a Warning) -> PlaceView<'a> {
        PlaceView {
            column: w.column,
            line: w.line,
            message: &w.message,
        }
    }
}

/// A `show` statement's value.
#[derive(Serialize)]
pub struct ShowView<'a> {
    /// The expression as written.
    pub exact: &'a str,
    /// The expression's source.
    pub expr: &'a str,
    /// The value in `f64` (empty when there is none).
    #[serde(rename = "f64")]
    pub float: &'a str,
    /// Why there is no `f64` value (`null` when there is one).
    #[serde(rename = "f64_error")]
    pub float_error: Option<&'a str>,
    /// The line.
    pub line: usize,
}

impl<'a> ShowView<'a> {
    /// The view of a `show`.
    pub fn of(s: &'a ShowTrace) -> ShowView<'a> {
        ShowView {
            exact: &s.exact,
            expr: &s.expr,
            float: s.float.as_deref().unwrap_or(""),
            float_error: s.float_error.as_deref(),
            line: s.line,
        }
    }
}

/// A figure, by its size only (its data is for the handouts).
#[derive(Serialize)]
pub struct FigureView<'a> {
    /// What it draws.
    pub kind: &'a str,
    /// The line.
    pub line: usize,
    /// The number of points over all its series.
    pub points: usize,
    /// The number of series.
    pub series: usize,
    /// The title.
    pub title: &'a str,
}

impl<'a> FigureView<'a> {
    /// The view of a figure.
    pub fn of(g: &'a Figure) -> FigureView<'a> {
        FigureView {
            kind: &g.kind,
            line: g.line,
            points: g.points(),
            series: g.series(),
            title: &g.title,
        }
    }
}

/// One checked step.
#[derive(Serialize)]
pub struct StepView<'a> {
    /// The lines of the chain it spans, beyond its own, when there are any.
    #[serde(skip_serializing_if = "<[usize]>::is_empty")]
    pub across: &'a [usize],
    /// The line of the left side.
    pub against_line: usize,
    /// The independent audit's outcome.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub audit: Option<&'static str>,
    /// Why the audit left the step unaudited.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub audit_note: Option<&'a str>,
    /// For a step decided branch by branch and refuted: the conditions of the branch its
    /// witness lies in (`x ≤ 0 and x ≥ 0`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub branch: Option<&'a str>,
    /// The step's `by` justification.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub by: Option<&'a str>,
    /// The diagnostic of an error.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diagnostic: Option<String>,
    /// The step's `erratum` note.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub erratum: Option<&'a str>,
    /// Both sides in `f64`.
    #[serde(rename = "f64", skip_serializing_if = "Option::is_none")]
    pub float: Option<FloatView<'a>>,
    /// The rewritten steps of the hints in source form, in the order of `hints`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub hint_steps: Vec<HintStepView>,
    /// The hints' wording.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub hints: Vec<String>,
    /// The laws of the algebra that decided the step, when it was decided by them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub laws: Vec<LawView<'a>>,
    /// The left side, in source form.
    pub lhs: &'a str,
    /// The line.
    pub line: usize,
    /// What the report says of the step.
    pub message: &'a str,
    /// The step's `mistake` note.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mistake: Option<&'a str>,
    /// How the chain went on after the step failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recovery: Option<&'a str>,
    /// The relation (`=`, `≤` …) or the keyword of the statement that failed.
    pub relation: &'static str,
    /// The right side, in source form.
    pub rhs: &'a str,
    /// The side conditions the step relies on.
    pub side_conditions: Vec<SideConditionView<'a>>,
    /// The verdict.
    pub verdict: &'static str,
    /// The point that shows a refutation (or a `≠`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub witness: Option<WitnessView<'a>>,
}

impl<'a> StepView<'a> {
    /// The view of a step.
    pub fn of(s: &'a StepTrace) -> StepView<'a> {
        StepView {
            across: &s.across,
            against_line: s.against_line,
            audit: s.audit.as_ref().map(Audit::name),
            audit_note: match &s.audit {
                Some(Audit::NotAudited(why)) => Some(why.as_str()),
                _ => None,
            },
            branch: s.branch.as_deref(),
            by: s.by.as_deref(),
            diagnostic: s.diagnostic.as_ref().map(ToString::to_string),
            erratum: s.erratum.as_deref(),
            float: s.float.as_ref().map(FloatView::of),
            hint_steps: s.hints.iter().map(|h| HintStepView::of(h.step())).collect(),
            hints: s.hints.iter().map(Hint::text).collect(),
            laws: s.laws.iter().map(LawView::of).collect(),
            lhs: &s.lhs,
            line: s.line,
            message: &s.message,
            mistake: s.mistake.as_deref(),
            recovery: s.recovery.as_deref(),
            relation: s.relation.name(),
            rhs: &s.rhs,
            side_conditions: s
                .side_conditions
                .iter()
                .map(SideConditionView::of)
                .collect(),
            verdict: s.verdict.as_str(),
            witness: s.witness.as_ref().map(WitnessView::of),
        }
    }
}

/// A law of the algebra a step's decision applied, and how often.
#[derive(Serialize)]
pub struct LawView<'a> {
    /// How many times it was applied.
    pub applied: u64,
    /// The law in words.
    pub law: &'a str,
}

impl<'a> LawView<'a> {
    /// The view of a law's use.
    pub fn of(l: &'a crate::laws::LawUse) -> LawView<'a> {
        LawView {
            applied: l.applied,
            law: &l.law,
        }
    }
}

/// A side condition: its text, and whether an assumption states it.
#[derive(Serialize)]
pub struct SideConditionView<'a> {
    /// Whether an `assume … ≠ 0` in force states it.
    pub assumed: bool,
    /// The condition, as `q_w ≠ 0`.
    pub text: &'a str,
}

impl<'a> SideConditionView<'a> {
    /// The view of a side condition.
    pub fn of(c: &'a SideCondition) -> SideConditionView<'a> {
        SideConditionView {
            assumed: c.assumed,
            text: &c.text,
        }
    }
}

/// The step a hint rewrites a refuted one into, in source form (a hint carries it as
/// syntax, so the view owns its text).
#[derive(Serialize)]
pub struct HintStepView {
    /// The assumption the rewritten step needs (`null` when none).
    pub assume: Option<String>,
    /// The rewritten left side.
    pub lhs: String,
    /// The rewritten right side.
    pub rhs: String,
}

impl HintStepView {
    /// The view of a hint's step.
    pub fn of(h: HintStep) -> HintStepView {
        HintStepView {
            assume: h.assume,
            lhs: h.lhs,
            rhs: h.rhs,
        }
    }
}

/// A witness point and both sides there.
#[derive(Serialize)]
pub struct WitnessView<'a> {
    /// The angles of the point in degrees, when it has any.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub angles: Pairs<'a>,
    /// The left side at the point.
    pub lhs: &'a str,
    /// The values of the symbols.
    pub point: Pairs<'a>,
    /// The difference of the sides.
    pub residual: &'a str,
    /// The right side at the point.
    pub rhs: &'a str,
}

impl<'a> WitnessView<'a> {
    /// The view of a witness.
    pub fn of(w: &'a Witness) -> WitnessView<'a> {
        WitnessView {
            angles: pairs(&w.angles),
            lhs: &w.lhs,
            point: pairs(&w.point),
            residual: &w.residual,
            rhs: &w.rhs,
        }
    }
}

/// Both sides of a step in `f64`, and where.
#[derive(Serialize)]
pub struct FloatView<'a> {
    /// `witness` or `sample`.
    pub at: &'static str,
    /// The largest absolute difference of components.
    pub diff: f64,
    /// The left side.
    pub lhs: &'a str,
    /// The coordinates of a sample point, when it has any.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub point: Pairs<'a>,
    /// The right side.
    pub rhs: &'a str,
}

impl<'a> FloatView<'a> {
    /// The view of an `f64` evaluation.
    pub fn of(f: &'a FloatEval) -> FloatView<'a> {
        FloatView {
            at: f.at.name(),
            diff: f.diff,
            lhs: &f.lhs,
            point: pairs(f.at.coordinates()),
            rhs: &f.rhs,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The views name fields in the order of their names, so writing them directly gives the
    /// text of the map-backed value.
    #[test]
    fn the_views_write_the_text_of_the_value() {
        let src = "quaternion p, q\nassume q_w ≠ 0\nshow (1, 2, 2, 0)/3\nclaim (p q)* = q* p*\nclaim p q = q p\nclaim q/q_w = q  by \"$x +$\"\nclaim |q|² = 1\n";
        let files = [crate::check::check_source("v.proof", src)];
        let direct = serde_json::to_string(&Report::of(&files)).unwrap_or_default();
        assert_eq!(direct, json_report(&files).to_string());
        for key in [
            "witness",
            "f64",
            "side_conditions",
            "shows",
            "warnings",
            "hints",
        ] {
            assert!(direct.contains(&format!("\"{key}\"")), "{key} in {direct}");
        }
    }
}
