//! The trace of a checked file: everything a renderer needs, with nothing left to compute.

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

/// A usual slip that would make a refuted step hold: what the slip was, as data, and the
/// rewritten step that holds. The English the reports print is made from the kind
/// ([`HintKind::phrases`]); hints are compared by their kind, never by their wording.
#[derive(Clone, Debug, PartialEq)]
pub struct Hint {
    /// The slip, with the sub-expressions it names.
    pub kind: HintKind,
    /// The rewritten step, which the checker found to hold.
    pub rewrite: HintRewrite,
}

impl Hint {
    /// The hint `kind` with its rewritten step `lhs = rhs`, under `assume` when the hint names
    /// a missing assumption.
    pub fn new(kind: HintKind, assume: Option<Formula>, lhs: Expr, rhs: Expr) -> Hint {
        Hint {
            kind,
            rewrite: HintRewrite { assume, lhs, rhs },
        }
    }

    /// What the slip was, as the text and JSON reports say it.
    pub fn text(&self) -> String {
        self.kind.text()
    }

    /// The rewritten step in source form, as the JSON report gives it (`hint_steps`).
    pub fn step(&self) -> HintStep {
        HintStep {
            assume: self.rewrite.assume.as_ref().map(formula_source),
            lhs: crate::lang::to_source(&self.rewrite.lhs),
            rhs: crate::lang::to_source(&self.rewrite.rhs),
        }
    }
}

impl Serialize for Hint {
    /// As `{"text", "step"}`: the wording and the rewritten step in source form.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Hint", 2)?;
        st.serialize_field("text", &self.text())?;
        st.serialize_field("step", &self.step())?;
        st.end()
    }
}

/// The step a hint rewrites the refuted one into, which the checker found to hold: `lhs = rhs`,
/// under the assumption `assume` when the hint names a missing one.
#[derive(Clone, Debug, PartialEq)]
pub struct HintRewrite {
    /// An assumption the rewritten step needs (`|q| = 1`), if any.
    pub assume: Option<Formula>,
    /// The rewritten left side.
    pub lhs: Expr,
    /// The rewritten right side.
    pub rhs: Expr,
}

/// A hint's rewritten step in source form: the `hint_steps` entries of the JSON report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HintStep {
    /// An assumption the rewritten step needs (`|q| = 1`), if any.
    pub assume: Option<String>,
    /// The rewritten left side, in source form.
    pub lhs: String,
    /// The rewritten right side, in source form.
    pub rhs: String,
}

/// A formula in source form: its expressions joined by their relations.
fn formula_source(f: &Formula) -> String {
    let mut out = crate::lang::to_source(&f.first);
    for (r, e) in &f.rest {
        out.push_str(&format!(" {} {}", r.as_str(), crate::lang::to_source(e)));
    }
    out
}

/// A side of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The left side (the last step that held).
    Left,
    /// The right side (the new expression).
    Right,
}

impl Side {
    /// `left` or `right`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// Where the term of a sign slip is written: which of the equal terms of its side it is, and
/// the definition it is in when it is not in the step's own text.
#[derive(Clone, Debug, PartialEq)]
pub struct TermPlace {
    /// Its 1-based rank among the terms of the side written the same way (with the same sign),
    /// left to right.
    pub nth: usize,
    /// How many such terms the side has.
    pub of: usize,
    /// The `let` or function whose definition holds the term, when the step's text does not.
    pub within: Option<String>,
    /// The 1-based line of the term.
    pub line: usize,
    /// Its 1-based column, in characters.
    pub column: usize,
}

/// An ordinal in words: `first`, `second`, … (`11th` from eleven on).
fn ordinal(n: usize) -> String {
    const WORDS: [&str; 10] = [
        "first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth",
        "tenth",
    ];
    match n.checked_sub(1).and_then(|i| WORDS.get(i)) {
        Some(w) => (*w).to_string(),
        None => format!("{n}th"),
    }
}

/// How a sign slip was written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignSlip {
    /// `-x` where `x` was meant.
    Negation,
    /// `- x` (a difference) where `+ x` was meant.
    Minus,
    /// `+ x` (a sum) where `- x` was meant.
    Plus,
}

/// The kinds of slip a hint names, each with the sub-expressions it names ("written" as in
/// the step, "meant" as in the rewritten step that holds). Expressions carry no position
/// (their spans are zero), so two hints that name the same expressions are equal.
#[derive(Clone, Debug, PartialEq)]
pub enum HintKind {
    /// One side is the transpose of the other: a matrix written in the row-vector convention.
    /// `source` is the side as written in the file.
    Transpose {
        /// The side that is transposed in the rewritten step.
        written: Expr,
        /// Its source text, as written.
        source: String,
        /// Which side deviates from the textbook form, when one does: the side that is not a
        /// builtin rotation (`R_z(θ)`, `matrix(q)`, `euler(…)`) where the other is. `None` when
        /// both or neither are, and the hint is said of the two sides alike.
        blamed: Option<Side>,
    },
    /// The step holds with the right side conjugated.
    ConjugatedSide,
    /// The step holds with the right side negated.
    NegatedSide,
    /// The factors `a b` of a product in the other order, `b a`.
    ProductOrder {
        /// The first factor as written.
        a: Expr,
        /// The second factor as written.
        b: Expr,
        /// The side the product is on.
        side: Side,
    },
    /// A negated angle in a rotation or a trigonometric function.
    NegatedAngle {
        /// The call as written.
        written: Expr,
        /// The call with the angle negated.
        meant: Expr,
        /// Whether the remark on the row-vector convention applies (a rotation matrix, when
        /// the transpose explains the step too).
        convention: bool,
    },
    /// A flipped sign of one term of a side (the right side, or the left side when only the
    /// right side is a builtin rotation).
    Sign {
        /// The term.
        term: Expr,
        /// How it was written.
        written: SignSlip,
        /// The side the term is on.
        side: Side,
        /// Where the term is, when the wording needs it: when the same term is written with
        /// the same sign more than once in the side, or in a definition the step uses.
        place: Option<TermPlace>,
    },
    /// One occurrence of a symbol written for another symbol of the step.
    VariableSlip {
        /// The name as written.
        written: Expr,
        /// The name that makes the step hold.
        meant: Expr,
        /// The 1-based line of the occurrence.
        line: usize,
        /// Its 1-based column, in characters.
        column: usize,
    },
    /// The forgotten half angle: the whole angle where its half belongs.
    ForgottenHalfAngle {
        /// As written.
        written: Expr,
        /// With the angle doubled (in `axis_angle`) or halved (in the right side's
        /// trigonometry).
        meant: Expr,
        /// For an `axis_angle` call, the other side of the step (which has the cosine and
        /// sine of the whole angle); `None` when every angle of the right side is halved.
        whole_angle: Option<Side>,
    },
    /// The half angle taken twice.
    HalfAngleTwice {
        /// As written.
        written: Expr,
        /// With the angle halved (in `axis_angle`) or doubled (in the right side's
        /// trigonometry).
        meant: Expr,
        /// Whether it is an `axis_angle` call (else every angle of the right side doubled).
        axis_angle: bool,
    },
    /// The conjugate on the wrong side of a rotation: `q* p q` for `q p q*`.
    ConjugateSide {
        /// The product as written.
        written: Expr,
        /// With its ends exchanged.
        meant: Expr,
    },
    /// The conjugate missing from a sandwich: `q p q` for `q p q*` (or `q* p q`, the inverse
    /// rotation).
    MissingConjugate {
        /// The product as written.
        written: Expr,
        /// With one end conjugated.
        meant: Expr,
        /// Whether the first factor is the one conjugated (the inverse rotation `q* p q`).
        inverse: bool,
    },
    /// The sum of two angles written for their difference, or the difference for the sum.
    AngleSum {
        /// The call as written.
        written: Expr,
        /// The call with the other operation.
        meant: Expr,
        /// Whether the meant angle is the sum (a difference was written).
        sum: bool,
    },
    /// A dropped factor 2 in a double-angle step (`sin θ cos θ` for `2 sin θ cos θ`).
    DoubleAngleFactor {
        /// The right side as written.
        written: Expr,
        /// With the factor 2.
        meant: Expr,
    },
    /// An extra factor 2 in a double-angle step.
    ExtraDoubleAngleFactor {
        /// The right side as written.
        written: Expr,
        /// Divided by 2.
        meant: Expr,
    },
    /// `inverse(q) = q*` without `assume |q| = 1`.
    InverseOfUnit {
        /// The quaternion (a name).
        quaternion: Expr,
    },
    /// A plain number in a trigonometric function, which is in radians, where degrees were
    /// meant: each call as written with the call in degrees.
    DegreesForRadians {
        /// `(written, meant)` for each call.
        calls: Vec<(Expr, Expr)>,
    },
    /// An Euler sequence in the other frame (intrinsic for extrinsic, or back).
    OtherFrame {
        /// The sequence as written.
        written: crate::geom::EulerSeq,
        /// The sequence that makes the step hold.
        meant: crate::geom::EulerSeq,
        /// The side it is on.
        side: Side,
    },
    /// Another axis order of an Euler sequence, in the same frame.
    AxisOrder {
        /// The sequence as written.
        written: crate::geom::EulerSeq,
        /// The sequence that makes the step hold.
        meant: crate::geom::EulerSeq,
        /// The side it is on.
        side: Side,
    },
    /// Another axis order of an Euler sequence, in the other frame.
    AxisOrderOtherFrame {
        /// The sequence as written.
        written: crate::geom::EulerSeq,
        /// The sequence that makes the step hold.
        meant: crate::geom::EulerSeq,
        /// The side it is on.
        side: Side,
    },
    /// Passive for active: the inverse rotation (the frame turned, not the vector).
    PassiveForActive {
        /// The inverse rotation that makes the step hold.
        inverse: Expr,
        /// The side it is on.
        side: Side,
    },
    /// A product of rotations in the reverse order.
    RotationOrder {
        /// The product with its factors reversed.
        reversed: Expr,
        /// The side it is on.
        side: Side,
    },
    /// A quaternion written scalar first, `(w, x, y, z)`.
    ComponentOrder {
        /// The quaternion read vector first.
        meant: Expr,
        /// The side it is on.
        side: Side,
    },
}

/// A piece of a hint's wording: words, or mathematics that the text reports quote as source
/// and the handouts typeset.
#[derive(Clone, Debug, PartialEq)]
pub enum Phrase {
    /// Words.
    Words(String),
    /// An expression of the step (or rewritten from one): `source` in backticks in the text
    /// reports, `expr` typeset in handouts.
    Expr {
        /// The expression.
        expr: Expr,
        /// How the text reports quote it.
        source: String,
    },
    /// A term with its sign, as `+ x`.
    Term {
        /// `+` or `-`.
        sign: &'static str,
        /// The term.
        term: Expr,
    },
    /// A formula of the explanation itself (`(sin(θ/2) u, cos(θ/2))`): `text` as it stands
    /// in the text reports, `formula` typeset in handouts.
    Formula {
        /// The text reports' form.
        text: &'static str,
        /// The formula.
        formula: Formula,
    },
    /// An assumption the rewritten step needs, as the statement `assume |q| = 1`.
    Assume(Formula),
    /// An Euler sequence, in double quotes.
    Sequence(crate::geom::EulerSeq),
    /// Where in the file, ` (line 3, column 14)`: for the text reports and the instructor.
    Location {
        /// The 1-based line.
        line: usize,
        /// The 1-based column.
        column: usize,
    },
}

/// Words of a hint.
fn w(s: impl Into<String>) -> Phrase {
    Phrase::Words(s.into())
}

impl Phrase {
    fn expr(e: &Expr) -> Phrase {
        Phrase::Expr {
            expr: e.clone(),
            source: crate::lang::to_source(e),
        }
    }

    /// The phrase as the text reports print it.
    pub fn text(&self) -> String {
        match self {
            Phrase::Words(w) => w.clone(),
            Phrase::Expr { source, .. } => format!("`{source}`"),
            Phrase::Term { sign, term } => format!("`{sign} {}`", crate::lang::to_source(term)),
            Phrase::Formula { text, .. } => (*text).to_string(),
            Phrase::Assume(f) => format!("`assume {}`", formula_source(f)),
            Phrase::Sequence(s) => format!("\"{s}\""),
            Phrase::Location { line, column } => format!(" (line {line}, column {column})"),
        }
    }
}

/// The formulas a hint's explanation names, built from their syntax.
mod fixed {
    use crate::lang::ast::{BinOp, Expr, ExprKind, Formula, Func, Rel};
    use crate::lang::Span;

    fn e(kind: ExprKind) -> Expr {
        Expr::new(kind, Span::point(0))
    }
    fn name(n: &str) -> Expr {
        e(ExprKind::Name(n.to_string()))
    }
    fn num(n: i64) -> Expr {
        e(ExprKind::Number(num_rational::BigRational::from_integer(
            num_bigint::BigInt::from(n),
        )))
    }
    fn bin(op: BinOp, a: Expr, b: Expr) -> Expr {
        e(ExprKind::Binary {
            op,
            lhs: Box::new(a),
            rhs: Box::new(b),
        })
    }
    fn call(func: Func, arg: Expr) -> Expr {
        e(ExprKind::Call {
            func,
            args: vec![arg],
        })
    }
    fn half_theta() -> Expr {
        bin(BinOp::Div, name("θ"), num(2))
    }
    fn one(x: Expr) -> Formula {
        Formula {
            first: x,
            rest: Vec::new(),
        }
    }

    /// `θ`.
    pub(super) fn theta() -> Formula {
        one(name("θ"))
    }
    /// `cos(θ/2)`.
    pub(super) fn cos_half() -> Formula {
        one(call(Func::Cos, half_theta()))
    }
    /// `sin(θ/2)`.
    pub(super) fn sin_half() -> Formula {
        one(call(Func::Sin, half_theta()))
    }
    /// `(sin(θ/2) u, cos(θ/2))`.
    pub(super) fn rotation_quaternion() -> Formula {
        one(e(ExprKind::QuatParts {
            vector: Box::new(bin(BinOp::Mul, sin_half().first, name("u"))),
            scalar: Box::new(cos_half().first),
        }))
    }
    /// `sin 2θ = 2 sin θ cos θ`.
    pub(super) fn double_angle() -> Formula {
        let two_theta = bin(BinOp::Mul, num(2), name("θ"));
        Formula {
            first: call(Func::Sin, two_theta),
            rest: vec![(
                Rel::Eq,
                bin(
                    BinOp::Mul,
                    bin(BinOp::Mul, num(2), call(Func::Sin, name("θ"))),
                    call(Func::Cos, name("θ")),
                ),
            )],
        }
    }
    /// `q p q*`.
    pub(super) fn rotation() -> Formula {
        let conj = e(ExprKind::Conj(Box::new(name("q"))));
        one(bin(BinOp::Mul, bin(BinOp::Mul, name("q"), name("p")), conj))
    }
    /// `q* p q`.
    pub(super) fn inverse_rotation() -> Formula {
        let conj = e(ExprKind::Conj(Box::new(name("q"))));
        one(bin(BinOp::Mul, bin(BinOp::Mul, conj, name("p")), name("q")))
    }
    /// A quaternion of four names, `(w, x, y, z)`.
    pub(super) fn components(names: [&str; 4]) -> Formula {
        let [a, b, c, d] = names.map(name);
        one(e(ExprKind::Quat(Box::new([a, b, c, d]))))
    }
}

/// The remark on a negated angle in a rotation matrix.
const CONVENTION: &str = " (a matrix in the row-vector convention is the rotation by the negated angle in the column-vector one)";

impl HintKind {
    /// The wording of the hint, piece by piece: the one source of its English.
    pub fn phrases(&self) -> Vec<Phrase> {
        use Phrase as P;
        let x = P::expr;
        let formula = |text: &'static str, formula: Formula| P::Formula { text, formula };
        let frame = |s: &crate::geom::EulerSeq| {
            if s.intrinsic {
                "intrinsic, about the moving axes"
            } else {
                "extrinsic, about the fixed axes"
            }
        };
        let on = |side: &Side| w(format!(" on the {} side", side.name()));
        match self {
            HintKind::Transpose {
                written,
                source,
                blamed: Some(side),
            } => {
                let other = match side {
                    Side::Left => Side::Right,
                    Side::Right => Side::Left,
                };
                vec![
                    w(format!(
                        "the {} side is the transpose of the {} side: ",
                        side.name(),
                        other.name()
                    )),
                    P::Expr {
                        expr: written.clone(),
                        source: source.clone(),
                    },
                    w(" is written in the row-vector convention (transpose it)"),
                ]
            }
            HintKind::Transpose {
                written,
                source,
                blamed: None,
            } => vec![
                w("the two sides differ by a transpose: the step holds with the right side "),
                P::Expr {
                    expr: written.clone(),
                    source: source.clone(),
                },
                w(" transposed (one of the two sides is in the row-vector convention)"),
            ],
            HintKind::ConjugatedSide => vec![w("the step holds with the right side conjugated")],
            HintKind::NegatedSide => vec![w(
                "the step holds with the opposite sign: the right side is negated",
            )],
            HintKind::ProductOrder { a, b, side } => {
                let src = crate::lang::to_source;
                let product = |l: &Expr, r: &Expr| P::Expr {
                    expr: Expr::new(
                        ExprKind::Binary {
                            op: crate::lang::ast::BinOp::Mul,
                            lhs: Box::new(l.clone()),
                            rhs: Box::new(r.clone()),
                        },
                        l.span,
                    ),
                    source: format!("{} {}", src(l), src(r)),
                };
                vec![
                    w("the factors of a product in the other order: the step holds with "),
                    product(b, a),
                    w(" in place of "),
                    product(a, b),
                    on(side),
                ]
            }
            HintKind::NegatedAngle {
                written,
                meant,
                convention,
            } => {
                let mut out = vec![
                    w("a negated angle: the step holds with "),
                    x(meant),
                    w(" in place of "),
                    x(written),
                ];
                if *convention {
                    out.push(w(CONVENTION));
                }
                out
            }
            HintKind::Sign {
                term,
                written,
                side,
                place,
            } => {
                let (meant, was) = match written {
                    SignSlip::Negation => (
                        x(term),
                        P::Expr {
                            expr: Expr::new(ExprKind::Neg(Box::new(term.clone())), term.span),
                            source: format!("-{}", crate::lang::to_source(term)),
                        },
                    ),
                    SignSlip::Minus => (
                        P::Term {
                            sign: "+",
                            term: term.clone(),
                        },
                        P::Term {
                            sign: "-",
                            term: term.clone(),
                        },
                    ),
                    SignSlip::Plus => (
                        P::Term {
                            sign: "-",
                            term: term.clone(),
                        },
                        P::Term {
                            sign: "+",
                            term: term.clone(),
                        },
                    ),
                };
                let mut out = vec![w("a sign slip: the step holds with "), meant, w(" in place of ")];
                if let Some(p) = place.as_ref().filter(|p| p.of > 1) {
                    out.push(w(format!("the {} ", ordinal(p.nth))));
                }
                out.push(was);
                if *side == Side::Left {
                    out.push(on(side));
                }
                if let Some(p) = place {
                    if let Some(def) = &p.within {
                        out.push(w(format!(", in the definition of `{def}`")));
                    }
                    out.push(P::Location {
                        line: p.line,
                        column: p.column,
                    });
                }
                out
            }
            HintKind::VariableSlip {
                written,
                meant,
                line,
                column,
            } => vec![
                w("a variable slip: the step holds with "),
                x(meant),
                w(" in place of "),
                x(written),
                P::Location {
                    line: *line,
                    column: *column,
                },
            ],
            HintKind::ForgottenHalfAngle {
                written,
                meant,
                whole_angle: Some(other),
            } => vec![
                w("the forgotten half angle: the step holds with "),
                x(meant),
                w(" in place of "),
                x(written),
                w(format!(
                    "; the {} side has the cosine and sine of the whole angle, but the quaternion of a rotation by ",
                    other.name()
                )),
                formula("θ", fixed::theta()),
                w(" is "),
                formula("(sin(θ/2) u, cos(θ/2))", fixed::rotation_quaternion()),
            ],
            HintKind::ForgottenHalfAngle {
                written,
                meant,
                whole_angle: None,
            } => vec![
                w("the forgotten half angle: the step holds with "),
                x(meant),
                w(" in place of "),
                x(written),
                w(" (every angle of the right side halved; a rotation by "),
                formula("θ", fixed::theta()),
                w(" has "),
                formula("cos(θ/2)", fixed::cos_half()),
                w(" and "),
                formula("sin(θ/2)", fixed::sin_half()),
                w(" in its quaternion)"),
            ],
            HintKind::HalfAngleTwice {
                written,
                meant,
                axis_angle: true,
            } => vec![
                w("the half angle taken twice: the step holds with "),
                x(meant),
                w(" in place of "),
                x(written),
                w("; the quaternion of a rotation by "),
                formula("θ", fixed::theta()),
                w(" is "),
                formula("(sin(θ/2) u, cos(θ/2))", fixed::rotation_quaternion()),
                w(", halved once"),
            ],
            HintKind::HalfAngleTwice {
                written,
                meant,
                axis_angle: false,
            } => vec![
                w("the half angle taken twice: the step holds with "),
                x(meant),
                w(" in place of "),
                x(written),
                w(" (every angle of the right side doubled)"),
            ],
            HintKind::ConjugateSide { written, meant } => vec![
                w("the conjugate on the wrong side: the step holds with "),
                x(meant),
                w(" in place of "),
                x(written),
                w(" (a rotation is "),
                formula("`q p q*`", fixed::rotation()),
                w("; "),
                formula("`q* p q`", fixed::inverse_rotation()),
                w(" is the inverse rotation)"),
            ],
            HintKind::MissingConjugate {
                written,
                meant,
                inverse,
            } => {
                let mut out = vec![
                    w("the conjugate is missing from the sandwich: the step holds with "),
                    x(meant),
                    w(" in place of "),
                    x(written),
                    w(" (a rotation is "),
                    formula("`q p q*`", fixed::rotation()),
                ];
                if *inverse {
                    out.push(w("; "));
                    out.push(formula("`q* p q`", fixed::inverse_rotation()));
                    out.push(w(" is the inverse rotation"));
                }
                out.push(w(")"));
                out
            }
            HintKind::AngleSum {
                written,
                meant,
                sum,
            } => {
                let (was, now) = if *sum {
                    ("difference", "sum")
                } else {
                    ("sum", "difference")
                };
                vec![
                    w(format!(
                        "the {was} of the angles written for their {now}: the step holds with "
                    )),
                    x(meant),
                    w(" in place of "),
                    x(written),
                ]
            }
            HintKind::DoubleAngleFactor { written, meant } => vec![
                w("a dropped factor 2 in the double angle: the step holds with "),
                x(meant),
                w(" in place of "),
                x(written),
                w(" ("),
                formula("sin 2θ = 2 sin θ cos θ", fixed::double_angle()),
                w(")"),
            ],
            HintKind::ExtraDoubleAngleFactor { written, meant } => vec![
                w("an extra factor 2 in the double angle: the step holds with "),
                x(meant),
                w(" in place of "),
                x(written),
            ],
            HintKind::InverseOfUnit { quaternion } => vec![
                w("the inverse is the conjugate only for a unit quaternion: the step holds with "),
                P::Assume(unit_assumption(quaternion)),
            ],
            HintKind::DegreesForRadians { calls } => {
                let mut out = vec![w(
                    "degrees for radians: a plain number in a trigonometric function is in radians; the step holds with ",
                )];
                for (n, (written, meant)) in calls.iter().enumerate() {
                    if n > 0 {
                        out.push(w(", "));
                    }
                    out.extend([x(meant), w(" in place of "), x(written)]);
                }
                out
            }
            HintKind::OtherFrame {
                written,
                meant,
                side,
            } => vec![
                w("the sequence in the other frame: the step holds with "),
                P::Sequence(*meant),
                w(format!(" ({}) in place of ", frame(meant))),
                P::Sequence(*written),
                w(format!(" ({})", frame(written))),
                on(side),
            ],
            HintKind::AxisOrder {
                written,
                meant,
                side,
            } => vec![
                w("another axis order: the step holds with "),
                P::Sequence(*meant),
                w(" in place of "),
                P::Sequence(*written),
                on(side),
            ],
            HintKind::AxisOrderOtherFrame {
                written,
                meant,
                side,
            } => vec![
                w("another axis order in the other frame: the step holds with "),
                P::Sequence(*meant),
                w(format!(" ({}) in place of ", frame(meant))),
                P::Sequence(*written),
                w(format!(" ({})", frame(written))),
                on(side),
            ],
            HintKind::PassiveForActive { inverse, side } => vec![
                w("passive for active: the step holds with the inverse rotation "),
                x(inverse),
                on(side),
                w(" (the rotation of the frame, not of the vector)"),
            ],
            HintKind::RotationOrder { reversed, side } => vec![
                w("the order of rotation: the step holds with the factors reversed, "),
                x(reversed),
                on(side),
                w(" (rotations about the moving axes compose in the opposite order to rotations about the fixed axes)"),
            ],
            HintKind::ComponentOrder { meant, side } => vec![
                w("component order: the step holds with "),
                x(meant),
                on(side),
                w(": the quaternion was written scalar first, "),
                formula("(w, x, y, z)", fixed::components(["w", "x", "y", "z"])),
                w(", and quatlab reads "),
                formula("(x, y, z, w)", fixed::components(["x", "y", "z", "w"])),
                w(", vector first"),
            ],
        }
    }

    /// The hint as the text and JSON reports say it.
    pub fn text(&self) -> String {
        self.phrases().iter().map(Phrase::text).collect()
    }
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
    pub message: String,
    /// The warning rendered as `FILE:LINE:COL: message` with the line and a caret.
    pub rendered: String,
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
    pub message: String,
    /// The left side's source (the last step that held).
    pub lhs: String,
    /// The right side's source.
    pub rhs: String,
    /// The left side as parsed, grouping included, for the handouts to typeset (not
    /// reported; `None` for a statement that failed).
    #[serde(skip)]
    pub lhs_expr: Option<Expr>,
    /// The right side as parsed (not reported).
    #[serde(skip)]
    pub rhs_expr: Option<Expr>,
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
    pub recovery: Option<String>,
    /// The `f64` evaluation beside the exact verdict.
    pub float: Option<FloatEval>,
    /// For an error: the diagnostic, rendered with the source line and a caret.
    pub diagnostic: Option<String>,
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
            message: String::new(),
            lhs,
            rhs,
            lhs_expr: None,
            rhs_expr: None,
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
    /// `FILE:LINE:COL: message` with the source line and a caret.
    pub rendered: String,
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

    /// The formulas of a hint's explanation are built from syntax; each is the formula its
    /// text reports print (read back by the parser, the same tree).
    #[test]
    fn the_fixed_formulas_are_the_text_they_stand_for() {
        let all = [
            fixed::theta(),
            fixed::cos_half(),
            fixed::sin_half(),
            fixed::rotation_quaternion(),
            fixed::double_angle(),
            fixed::rotation(),
            fixed::inverse_rotation(),
            fixed::components(["w", "x", "y", "z"]),
        ];
        let texts = [
            "θ",
            "cos(θ/2)",
            "sin(θ/2)",
            "(sin(θ/2) u, cos(θ/2))",
            "sin 2θ = 2 sin θ cos θ",
            "`q p q*`",
            "`q* p q`",
            "(w, x, y, z)",
        ];
        for (f, t) in all.iter().zip(texts) {
            let t = t.trim_matches('`');
            // The text reports write `sin 2θ` as mathematicians do; the language reads
            // `sin 2θ` as `(sin 2) θ`, so the argument is written out for the parser.
            let t = if t.starts_with("sin 2θ") {
                "sin(2θ) = 2 sin θ cos θ"
            } else {
                t
            };
            let (parsed, d) = crate::lang::parse_formula(t, crate::lang::Span::new(0, t.len()));
            let parsed = parsed.unwrap_or_else(|| panic!("{t}: {d:?}"));
            assert_eq!(formula_source(f), formula_source(&parsed), "{t}");
        }
        // And the phrases that carry them print exactly those texts.
        let aa = HintKind::HalfAngleTwice {
            written: fixed::theta().first,
            meant: fixed::theta().first,
            axis_angle: true,
        };
        assert!(aa
            .text()
            .ends_with("the quaternion of a rotation by θ is (sin(θ/2) u, cos(θ/2)), halved once"));
    }

    #[test]
    fn a_hint_is_its_kind_whatever_the_places_it_names() {
        let at = |start: usize| {
            Expr::new(
                ExprKind::Name("q".into()),
                crate::lang::Span::new(start, start + 1),
            )
        };
        let text = |k: &HintKind| k.text();
        let a = HintKind::InverseOfUnit { quaternion: at(0) };
        assert_eq!(
            text(&a),
            "the inverse is the conjugate only for a unit quaternion: the step holds with `assume |q| = 1`"
        );
        let h = Hint::new(a, Some(unit_assumption(&at(0))), at(0), at(0));
        assert_eq!(h.step().assume.as_deref(), Some("|q| = 1"));
        let s = HintKind::Sign {
            term: at(0),
            written: SignSlip::Minus,
            side: Side::Right,
            place: None,
        };
        assert_eq!(
            text(&s),
            "a sign slip: the step holds with `+ q` in place of `- q`"
        );
        // One of two equal terms, in a definition, on the left side: the wording says which.
        let s = HintKind::Sign {
            term: at(0),
            written: SignSlip::Plus,
            side: Side::Left,
            place: Some(TermPlace {
                nth: 2,
                of: 2,
                within: Some("M".into()),
                line: 4,
                column: 17,
            }),
        };
        assert_eq!(
            text(&s),
            "a sign slip: the step holds with `- q` in place of the second `+ q` on the left side, in the definition of `M` (line 4, column 17)"
        );
    }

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
