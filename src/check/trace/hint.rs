//! The hints of a trace as data: each usual slip found as a typed [`HintKind`] with the
//! sub-expressions it names (the side it is on, where a sign slip's term is written), and the
//! rewritten step that holds.

use crate::lang::ast::{Expr, Formula};
use serde::{Serialize, Serializer};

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
pub(super) fn formula_source(f: &Formula) -> String {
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
