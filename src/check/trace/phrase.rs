//! The English of the hints: [`HintKind::phrases`], the one source of a hint's wording, as
//! [`Phrase`]s of words and mathematics (quoted as source in the text reports, typeset in the
//! handouts), with the fixed formulas the explanations name.

use super::hint::{formula_source, HintKind, Side, SignSlip};
use super::unit_assumption;
use crate::lang::ast::{Expr, ExprKind, Formula};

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::trace::{Hint, TermPlace};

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
}
