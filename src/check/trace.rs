//! The trace of a checked file: everything a renderer needs, with nothing left to compute.

mod hint;
mod phrase;

pub use hint::*;
pub use phrase::*;

use crate::lang::ast::{Expr, ExprKind, Formula, Rel};
use serde::{Serialize, Serializer};

/// The verdict on one step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// The relation holds.
    Verified,
    /// The relation does not hold.
    Refuted,
    /// Marked `erratum` and refuted, as the file expects.
    Erratum,
    /// Marked `erratum` but the relation holds.
    ErratumHolds,
    /// The step could not be decided: a type error, a sign ambiguity, a violated side condition.
    Error,
}

impl Verdict {
    /// The verdict as the reports spell it.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Verified => "verified",
            Verdict::Refuted => "refuted",
            Verdict::Erratum => "erratum",
            Verdict::ErratumHolds => "erratum-holds",
            Verdict::Error => "error",
        }
    }

    /// Whether the verdict makes `quatlab check` exit 1.
    pub fn is_failure(self) -> bool {
        matches!(
            self,
            Verdict::Refuted | Verdict::ErratumHolds | Verdict::Error
        )
    }
}

/// What a step trace is about: a relation between two sides, or a statement that could not be
/// used, by its keyword.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Relation {
    /// A step `lhs REL rhs` of a claim.
    Rel(Rel),
    /// A statement that failed to evaluate (or the file, when it has nothing to check).
    Failed(Statement),
}

/// The statements whose failure is a step of the trace.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Statement {
    /// A `claim` whose first expression fails to evaluate.
    Claim,
    /// A `let`.
    Let,
    /// An `assume`.
    Assume,
    /// A `with` line of a chain.
    With,
    /// A `show`.
    Show,
    /// A `figure` that cannot be computed.
    Figure,
    /// The file as a whole: it has nothing to check.
    File,
}

impl Statement {
    /// The keyword (`file` for the file as a whole).
    pub fn keyword(self) -> &'static str {
        match self {
            Statement::Claim => "claim",
            Statement::Let => "let",
            Statement::Assume => "assume",
            Statement::With => "with",
            Statement::Show => "show",
            Statement::Figure => "figure",
            Statement::File => "file",
        }
    }
}

impl Relation {
    /// The relation as the reports spell it (`=`, `≠`, `~`, `≤` …, or the statement's
    /// keyword): the `relation` of the JSON report and of the text report.
    pub fn name(self) -> &'static str {
        match self {
            Relation::Rel(r) => r.as_str(),
            Relation::Failed(s) => s.keyword(),
        }
    }

    /// The relation between the two sides, for a step of a claim.
    pub fn rel(self) -> Option<Rel> {
        match self {
            Relation::Rel(r) => Some(r),
            Relation::Failed(_) => None,
        }
    }
}

impl std::fmt::Display for Relation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Relation {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A value the exact engine printed as text (an exact value, a witness coordinate, a side
/// condition), with the syntax the handouts typeset: the text parsed once, where the trace is
/// built, so that no handout code parses text. `None` when the text is not a formula of the
/// language (a list of branches, `±` in a normal form); handouts then show the text as it is.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ValueMath(pub Option<Formula>);

impl ValueMath {
    /// The engine's text, parsed: an expression or a chain of relations (`q_w ≠ 0`).
    pub fn of(text: &str) -> ValueMath {
        match crate::lang::parse_formula(text, crate::lang::Span::new(0, text.len())) {
            (Some(f), d) if d.is_empty() => ValueMath(Some(f)),
            _ => ValueMath(None),
        }
    }
}

/// A side condition a step relies on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SideCondition {
    /// The condition, as `q_w ≠ 0`.
    pub text: String,
    /// Whether an `assume … ≠ 0` in force states it.
    pub assumed: bool,
    /// The condition's formula, for handouts (not reported): the whole text, or the part
    /// before the words that follow it (`…, in the branch where …`).
    #[serde(skip)]
    pub math: ValueMath,
    /// The words after the formula (`in the branch where …`), if any (not reported).
    #[serde(skip)]
    pub words: Option<String>,
}

impl SideCondition {
    /// The condition `text` (a formula, possibly followed by `, ` and words), typeset once.
    pub fn new(text: String, assumed: bool) -> SideCondition {
        let whole = ValueMath::of(&text);
        let (math, words) = match (&whole.0, text.split_once(", ")) {
            (None, Some((f, rest))) => (ValueMath::of(f), Some(rest.to_string())),
            _ => (whole, None),
        };
        SideCondition {
            text,
            assumed,
            math,
            words,
        }
    }
}

/// An exact point where the two sides differ (or, for `≠`, the point that shows it).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Witness {
    /// The values of the symbols, as `(name, value)`.
    pub point: Vec<(String, String)>,
    /// The left side's exact value there.
    pub lhs: String,
    /// The right side's exact value there.
    pub rhs: String,
    /// `lhs - rhs` there (for `~`, also `lhs + rhs`).
    pub residual: String,
    /// Each angle of the point as an angle, in degrees (`α`, `-134.76°…`): the angle whose
    /// exact cosine and sine the point gives. Rounded, for reading only.
    pub angles: Vec<(String, String)>,
    /// The whole point, for the audit (`crate::audit`); not reported.
    #[serde(skip)]
    pub exact_point: WitnessPoint,
    /// The point's coordinates and the values there, for handouts (not reported).
    #[serde(skip)]
    pub math: WitnessMath,
}

/// A witness's texts as the handouts typeset them ([`ValueMath`]), made once with the witness.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WitnessMath {
    /// Each coordinate of [`Witness::point`]: its name and its value.
    pub point: Vec<(ValueMath, ValueMath)>,
    /// [`Witness::lhs`].
    pub lhs: ValueMath,
    /// [`Witness::rhs`].
    pub rhs: ValueMath,
    /// [`Witness::residual`].
    pub residual: ValueMath,
}

impl WitnessMath {
    /// The texts of a witness, parsed.
    pub fn of(point: &[(String, String)], lhs: &str, rhs: &str, residual: &str) -> WitnessMath {
        WitnessMath {
            point: point
                .iter()
                .map(|(k, v)| (ValueMath::of(k), ValueMath::of(v)))
                .collect(),
            lhs: ValueMath::of(lhs),
            rhs: ValueMath::of(rhs),
            residual: ValueMath::of(residual),
        }
    }
}

/// The whole point of a witness as the audit reads it (not reported): every coordinate the
/// point assigns, as displayed, and the exact value in degrees of each angle of a point in
/// degrees.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WitnessPoint {
    /// `(name, displayed value)` of every assigned coordinate.
    pub shown: Vec<(String, String)>,
    /// `(angle, degrees)` at a point in degrees.
    pub degrees: Vec<(String, num_rational::BigRational)>,
}

impl WitnessPoint {
    /// The whole point of an exact point.
    pub(crate) fn of(pt: &crate::exact::point::Point) -> WitnessPoint {
        let mut degrees: Vec<(String, num_rational::BigRational)> = pt
            .degrees
            .iter()
            .map(|(a, d)| (a.clone(), d.clone()))
            .collect();
        degrees.sort();
        WitnessPoint {
            shown: pt.shown.clone(),
            degrees,
        }
    }
}

/// The point a step's `f64` evaluation was made at.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FloatPoint {
    /// The step's witness ([`StepTrace::witness`]).
    Witness,
    /// A sample point of the assumption set: the coordinates the step's values depend on, as
    /// `(name, value)` (none when they depend on none).
    Sample(Vec<(String, String)>),
}

impl FloatPoint {
    /// The point as the reports name it: `witness` or `sample`.
    pub fn name(&self) -> &'static str {
        match self {
            FloatPoint::Witness => "witness",
            FloatPoint::Sample(_) => "sample",
        }
    }

    /// The coordinates of a sample point (none for the witness, which the step states).
    pub fn coordinates(&self) -> &[(String, String)] {
        match self {
            FloatPoint::Witness => &[],
            FloatPoint::Sample(p) => p,
        }
    }
}

/// Both sides evaluated in `f64` at the same point as the exact check.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FloatEval {
    /// Which point.
    pub at: FloatPoint,
    /// The left side in `f64`.
    pub lhs: String,
    /// The right side in `f64`.
    pub rhs: String,
    /// The largest absolute difference of components (for `~`, the smaller of `lhs - rhs`
    /// and `lhs + rhs`).
    pub diff: f64,
}

/// The assumption `|q| = 1` for a quaternion `q`.
pub(crate) fn unit_assumption(q: &Expr) -> Formula {
    let one = num_rational::BigRational::from_integer(num_bigint::BigInt::from(1));
    Formula {
        first: Expr::new(
            ExprKind::Norm {
                arg: Box::new(q.clone()),
                style: crate::lang::NormStyle::Single,
            },
            q.span,
        ),
        rest: vec![(Rel::Eq, Expr::new(ExprKind::Number(one), q.span))],
    }
}

/// A warning: the mathematics is probably not what was meant, but nothing fails.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Warning {
    /// The 1-based line.
    pub line: usize,
    /// The 1-based column, in characters.
    pub column: usize,
    /// What is probably not meant.
    pub message: crate::lang::Message,
    /// The warning placed in the file, rendered as `FILE:LINE:COL: message` with the line and
    /// a caret.
    pub rendered: crate::lang::SourceDiagnostic,
}

/// A side of a step: its source text and the expression it parses to, grouping included, for
/// the handouts to typeset. Reported as its source; `None` for the expression of a statement
/// that failed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepSide {
    /// The source, trimmed.
    pub source: String,
    /// The expression as parsed.
    pub expr: Option<Expr>,
}

impl StepSide {
    /// A side known only by its text.
    pub fn text(source: String) -> StepSide {
        StepSide { source, expr: None }
    }

    /// The source.
    pub fn as_str(&self) -> &str {
        &self.source
    }

    /// A side's source and expression.
    pub fn parsed(source: String, expr: Expr) -> StepSide {
        StepSide {
            source,
            expr: Some(expr),
        }
    }
}

impl std::ops::Deref for StepSide {
    type Target = str;
    fn deref(&self) -> &str {
        &self.source
    }
}

impl std::fmt::Display for StepSide {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.source)
    }
}

impl Serialize for StepSide {
    /// As its source.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.source)
    }
}

/// One checked step (or a statement that failed to evaluate).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepTrace {
    /// The 1-based line.
    pub line: usize,
    /// The relation, or the statement for a failed statement.
    pub relation: Relation,
    /// The verdict.
    pub verdict: Verdict,
    /// A one-line summary.
    pub message: crate::lang::Message,
    /// The left side (the last step that held).
    pub lhs: StepSide,
    /// The right side.
    pub rhs: StepSide,
    /// The line of the left side.
    pub against_line: usize,
    /// Refuted lines between the left side and this step (the step was checked across them).
    pub across: Vec<usize>,
    /// `by "…"`.
    pub by: Option<String>,
    /// `erratum "…"`.
    pub erratum: Option<String>,
    /// `mistake "…"`: a common mistake shown to students, decided as an erratum is (its
    /// verdict is `erratum` or `erratum-holds`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mistake: Option<String>,
    /// Side conditions the step relies on.
    pub side_conditions: Vec<SideCondition>,
    /// For a refuted step (and a `≠` that holds): the exact witness.
    pub witness: Option<Witness>,
    /// The usual slips that would make a refuted step hold, each with its rewritten step.
    pub hints: Vec<Hint>,
    /// For a refuted step: whether the chain recovers after it.
    pub recovery: Option<crate::lang::Message>,
    /// The `f64` evaluation beside the exact verdict.
    pub float: Option<FloatEval>,
    /// For an error: the diagnostic, placed in the file (reported rendered, with the source
    /// line and a caret).
    pub diagnostic: Option<crate::lang::SourceDiagnostic>,
    /// Whether the step is an error because it reached the exact engine's work limit (not
    /// reported: the checker retries such a step at rational points and with the full budget).
    #[serde(skip)]
    pub work_limit: bool,
    /// The order of the cyclotomic field the step's failure asks for (not reported: the
    /// checker checks the statement again with that field adjoined first).
    #[serde(skip)]
    pub needs_field: Option<u64>,
    /// What the independent audit (`crate::audit`) concluded, for the steps it reviews.
    #[serde(skip)]
    pub audit: Option<crate::audit::Audit>,
    /// For a step decided by the laws of the algebra (`crate::laws`): the laws applied and how
    /// often; empty for every other step.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub laws: Vec<crate::laws::LawUse>,
    /// For a step decided branch by branch (`check/branches.rs`) and refuted: the conditions
    /// of the branch its witness lies in (`x ≤ 0 and x ≥ 0`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub branch: Option<String>,
}

impl StepTrace {
    /// The trace of a step on `line` not decided yet: an `error` with no message, judged
    /// against its own line, with nothing else filled in. Every step trace starts here.
    pub fn undecided(line: usize, relation: Relation, lhs: String, rhs: String) -> StepTrace {
        StepTrace {
            line,
            relation,
            verdict: Verdict::Error,
            message: crate::lang::Message::new(),
            lhs: StepSide::text(lhs),
            rhs: StepSide::text(rhs),
            against_line: line,
            across: Vec::new(),
            by: None,
            erratum: None,
            mistake: None,
            side_conditions: Vec::new(),
            witness: None,
            hints: Vec::new(),
            recovery: None,
            float: None,
            diagnostic: None,
            work_limit: false,
            needs_field: None,
            audit: None,
            laws: Vec::new(),
            branch: None,
        }
    }
}

/// The value of a `show` statement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShowTrace {
    /// The 1-based line.
    pub line: usize,
    /// The expression's source.
    pub expr: String,
    /// The expression as parsed, for the handouts to typeset (not reported).
    #[serde(skip)]
    pub parsed: Option<Expr>,
    /// The exact value (radical form, or a normal form for symbolic values).
    pub exact: String,
    /// The exact value, for handouts (not reported).
    #[serde(skip)]
    pub exact_math: ValueMath,
    /// The `f64` evaluation (at the sample point for symbolic values), when there is one.
    pub float: Option<String>,
    /// The `f64` evaluation minus the correctly rounded exact value, for numbers.
    pub float_error: Option<String>,
}

/// A syntax error.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SyntaxError {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// The message.
    pub message: String,
    /// The error placed in the file: `FILE:LINE:COL: message` with the source line and a caret.
    pub rendered: crate::lang::SourceDiagnostic,
}

/// An entry of a file's trace, in source order.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
#[allow(clippy::large_enum_variant)] // Steps dominate a trace; boxing them buys nothing.
pub enum Item {
    /// A `section:` heading.
    Section {
        /// The heading.
        title: String,
    },
    /// The first line of a claim.
    Claim {
        /// Its line.
        line: usize,
        /// The first expression's source.
        expr: String,
        /// The first expression as parsed, for the handouts to typeset (not reported).
        #[serde(skip)]
        parsed: Option<Expr>,
    },
    /// A checked step.
    Step(StepTrace),
    /// A `show`.
    Show(ShowTrace),
    /// A `figure`: its data, computed from the file's values (it decides nothing).
    Figure(crate::figure::Figure),
}

impl Item {
    /// The verdicts of the steps among `items`, in order.
    pub(crate) fn verdicts(items: &[Item]) -> Vec<Verdict> {
        items
            .iter()
            .filter_map(|it| match it {
                Item::Step(s) => Some(s.verdict),
                _ => None,
            })
            .collect()
    }
}

/// The trace of one file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FileTrace {
    /// The path as given.
    pub path: String,
    /// `title:`.
    pub title: Option<String>,
    /// `source:`.
    pub source: Option<String>,
    /// Syntax errors.
    pub syntax_errors: Vec<SyntaxError>,
    /// Whether the file could not be read.
    pub unreadable: Option<String>,
    /// The entries.
    pub items: Vec<Item>,
    /// The statements that set the scene (declarations, `let`s, assumptions, `with` lines,
    /// sections), in source order, for handouts to state in words. Not part of the JSON report.
    #[serde(skip)]
    pub context: Vec<Context>,
    /// Warnings, in source order: never failures.
    pub warnings: Vec<Warning>,
}

/// A statement that sets the scene for what follows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Context {
    /// Its 1-based line.
    pub line: usize,
    /// The index in [`FileTrace::items`] of the first entry after it.
    pub at: usize,
    /// What it says.
    pub kind: ContextKind,
}

/// What a scene-setting statement says: expressions as source text, and as parsed for the
/// handouts to typeset.
#[derive(Clone, Debug, PartialEq)]
pub enum ContextKind {
    /// `quaternion p, q`: the keyword and the names.
    Declare {
        /// `scalar`, `vector`, `quaternion`, `angle` or `matrix`.
        keyword: String,
        /// The declared names.
        names: Vec<String>,
    },
    /// `let name = value`.
    Let {
        /// The name.
        name: String,
        /// Its definition.
        value: String,
        /// `name = value`, as parsed.
        formula: Formula,
    },
    /// `assume …`, in force until the next section.
    Assume {
        /// The condition as written (`|q| = 1`, `q_w ≠ 0`, `a = 2`).
        condition: String,
        /// Which kind of assumption.
        what: AssumeKind,
        /// The condition as written, parsed (the syntax tree stores some conditions
        /// normalised, as `a - b ≠ 0` for `a ≠ b`); `None` if it does not parse alone.
        formula: Option<Formula>,
    },
    /// A `with` line of a chain, in force for the rest of the chain.
    With {
        /// The substitutions as written (`q_w = cos(θ/2)`).
        substitutions: Vec<String>,
        /// Each substitution `target = value`, as parsed.
        formulas: Vec<Formula>,
    },
    /// A `section:` line.
    Section {
        /// The heading.
        title: String,
    },
}

/// The kinds of assumption.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AssumeKind {
    /// `|x| = 1`.
    Unit,
    /// `x = value`.
    Subst,
    /// `e ≠ 0`.
    NonZero,
    /// `A ≥ B`, `A > B`, `A ≤ B`, `A < B`, and angle ranges `a ≤ θ ≤ b`.
    Order,
}

impl Context {
    /// The scene a statement sets, if it sets one; `src` is the text its spans point into and
    /// `at` the number of trace entries before it.
    pub fn of_stmt(st: &crate::lang::ast::Stmt, src: &str, at: usize) -> Option<Context> {
        use crate::lang::ast::{Assume, MetaKey, StmtKind};
        let text = |span: crate::lang::Span| src.get(span.start..span.end).unwrap_or("").trim();
        let kind = match &st.kind {
            StmtKind::Decl(d) => ContextKind::Declare {
                keyword: d.kind.keyword().to_string(),
                names: d.names.iter().map(|n| n.name.clone()).collect(),
            },
            StmtKind::Let(l) => ContextKind::Let {
                name: l.name.name.clone(),
                value: text(l.value.span).to_string(),
                formula: match &l.params {
                    Some(ps) => definition(&l.name, ps, &l.value),
                    None => equation(&l.name, &l.value),
                },
            },
            StmtKind::Assume(a) => {
                let what = match a {
                    Assume::Unit { .. } => AssumeKind::Unit,
                    Assume::Subst(_) => AssumeKind::Subst,
                    Assume::NonZero { .. } => AssumeKind::NonZero,
                    Assume::Order { .. } | Assume::Range { .. } => AssumeKind::Order,
                };
                let whole = text(st.span);
                let condition = whole.strip_prefix("assume").unwrap_or(whole).trim();
                let formula = match a {
                    Assume::Subst(s) => Some(equation(&s.target, &s.value)),
                    _ => match crate::lang::parse_formula(
                        condition,
                        crate::lang::Span::new(0, condition.len()),
                    ) {
                        (Some(f), d) if d.is_empty() => Some(f),
                        _ => None,
                    },
                };
                ContextKind::Assume {
                    condition: condition.to_string(),
                    what,
                    formula,
                }
            }
            StmtKind::Meta(m) if m.key == MetaKey::Section => ContextKind::Section {
                title: m.text.clone(),
            },
            _ => return None,
        };
        Some(Context {
            line: st.line,
            at,
            kind,
        })
    }

    /// The scene a `with` line sets.
    pub fn of_with(w: &crate::lang::ast::With, src: &str, at: usize) -> Context {
        let text = |span: crate::lang::Span| src.get(span.start..span.end).unwrap_or("").trim();
        Context {
            line: w.line,
            at,
            kind: ContextKind::With {
                substitutions: w.substs.iter().map(|s| text(s.span).to_string()).collect(),
                formulas: w
                    .substs
                    .iter()
                    .map(|s| equation(&s.target, &s.value))
                    .collect(),
            },
        }
    }
}

/// `name = value` as a formula.
fn equation(name: &crate::lang::ast::Ident, value: &Expr) -> Formula {
    use crate::lang::ast::ExprKind;
    Formula {
        first: Expr::new(ExprKind::Name(name.name.clone()), name.span),
        rest: vec![(Rel::Eq, value.clone())],
    }
}

/// `f(x, y) = body`: a function's definition as a formula, the left side a call of the
/// function on its parameters.
fn definition(
    name: &crate::lang::ast::Ident,
    params: &[crate::lang::ast::Ident],
    value: &Expr,
) -> Formula {
    use crate::lang::ast::ExprKind;
    let args = params
        .iter()
        .map(|p| Expr::new(ExprKind::Name(p.name.clone()), p.span))
        .collect();
    let span = params.last().map_or(name.span, |p| name.span.to(p.span));
    Formula {
        first: Expr::new(
            ExprKind::Apply {
                name: name.clone(),
                args,
                expansion: None,
            },
            span,
        ),
        rest: vec![(Rel::Eq, value.clone())],
    }
}

impl FileTrace {
    /// The steps, in order.
    pub fn steps(&self) -> impl Iterator<Item = &StepTrace> {
        self.items.iter().filter_map(|i| match i {
            Item::Step(s) => Some(s),
            _ => None,
        })
    }
}

/// Counts of verdicts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Summary {
    /// Verified steps.
    pub verified: usize,
    /// Refuted steps.
    pub refuted: usize,
    /// Errata refuted as expected.
    pub erratum: usize,
    /// Errata that hold.
    pub erratum_holds: usize,
    /// Errors.
    pub error: usize,
}

impl Summary {
    /// Counts the verdicts of some files.
    pub fn of(files: &[FileTrace]) -> Summary {
        let mut s = Summary::default();
        for f in files {
            for st in f.steps() {
                match st.verdict {
                    Verdict::Verified => s.verified += 1,
                    Verdict::Refuted => s.refuted += 1,
                    Verdict::Erratum => s.erratum += 1,
                    Verdict::ErratumHolds => s.erratum_holds += 1,
                    Verdict::Error => s.error += 1,
                }
            }
        }
        s
    }
}

/// The exit status of `quatlab check`: 2 when a file could not be read or parsed, else 1 when
/// any step is refuted, erratum-holds or error, else 0.
pub fn exit_code(files: &[FileTrace]) -> i32 {
    if files
        .iter()
        .any(|f| f.unreadable.is_some() || !f.syntax_errors.is_empty())
    {
        return 2;
    }
    if files
        .iter()
        .any(|f| f.steps().any(|s| s.verdict.is_failure()))
    {
        return 1;
    }
    0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_side_condition_keeps_its_words_apart_from_its_formula() {
        let c = SideCondition::new("q_w ≠ 0".into(), false);
        assert!(c.math.0.is_some() && c.words.is_none());
        let c = SideCondition::new("q_w ≠ 0, in the branch where σ₁ = 1".into(), true);
        assert!(c.math.0.is_some(), "{c:?}");
        assert_eq!(c.words.as_deref(), Some("in the branch where σ₁ = 1"));
        let v = ValueMath::of("(1, 2, 2, 0)/3 ± 1");
        assert!(v.0.is_none());
    }
}
