//! The syntax tree of a proof file.
//!
//! Every statement records its span and its 1-based line; every expression node records its
//! span. Names are stored normalised: the ASCII spellings of the Greek letters (`theta`, `phi`,
//! `alpha`, `beta`, `gamma`, `psi`) are stored as the letters themselves (`θ`, `φ`, …), so
//! `theta_1` and `θ_1` are the same symbol. Parentheses used for grouping leave no node: they
//! set [`Expr::grouped`] on the grouped expression, whose span then includes them.

use super::diag::Span;
pub use super::spec::Func;
use num_rational::BigRational;

/// A parsed proof file: its statements in source order.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct File {
    /// The statements that parsed, in source order (lines with syntax errors are left out).
    pub stmts: Vec<Stmt>,
}

/// One statement, with the span of its text (for a claim: from `claim` to its last step) and
/// the 1-based line on which it starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Stmt {
    /// What the statement says.
    pub kind: StmtKind,
    /// The statement's text, without comments.
    pub span: Span,
    /// The 1-based line on which the statement starts.
    pub line: usize,
}

/// The kinds of statement.
#[derive(Clone, Debug, PartialEq)]
pub enum StmtKind {
    /// `title: TEXT`, `source: TEXT` or `section: TEXT`.
    Meta(Meta),
    /// `scalar a, b`, `vector u`, `quaternion p, q`, `angle θ`, `matrix M`.
    Decl(Decl),
    /// `let NAME = EXPR`.
    Let(Let),
    /// `assume …` in one of its three forms.
    Assume(Assume),
    /// `claim EXPR` and its steps.
    Claim(Claim),
    /// `show EXPR`.
    Show(Expr),
    /// `figure KIND(ARGS)`: a figure of the document's own values in the handout.
    Figure(FigureStmt),
}

/// `figure KIND(ARG, …)`: a figure computed from the file's values. It is evaluated like a
/// `show` (with the declarations, `let`s and substitutions in force) but decides nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureStmt {
    /// Which figure.
    pub kind: FigureKind,
    /// The kind's name as written.
    pub name: Ident,
    /// The arguments, in order.
    pub args: Vec<FigureArg>,
}

impl FigureStmt {
    /// Every expression the figure evaluates, in order (the range's ends included).
    pub fn exprs(&self) -> Vec<&Expr> {
        let mut out = Vec::new();
        for a in &self.args {
            match a {
                FigureArg::Expr(e) => out.push(e),
                FigureArg::Range(r) => {
                    out.push(&r.from);
                    out.push(&r.to);
                }
                FigureArg::Str(..) => {}
            }
        }
        out
    }
}

/// The kinds of figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FigureKind {
    /// `extraction_error(PATH, θ from A to B)`: the `f64` error of the lecture's and the
    /// robust extraction along a path of rotations.
    ExtractionError,
    /// `interpolation(K0, K1[, "SEQ"][, POINT])`: Euler-angle lerp against slerp between two
    /// keyframes.
    Interpolation,
    /// `rotation(q, v)`: a vector, its image `q v q*`, the axis and the arc, in 3D.
    Rotation,
}

impl FigureKind {
    /// Every kind of figure.
    pub const ALL: [FigureKind; 3] = [
        FigureKind::ExtractionError,
        FigureKind::Interpolation,
        FigureKind::Rotation,
    ];

    /// The kind's name as written after `figure`.
    pub fn name(self) -> &'static str {
        match self {
            FigureKind::ExtractionError => "extraction_error",
            FigureKind::Interpolation => "interpolation",
            FigureKind::Rotation => "rotation",
        }
    }

    /// The kind called `name`, if any.
    pub fn from_name(name: &str) -> Option<FigureKind> {
        FigureKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// How the statement is written, for messages.
    pub fn usage(self) -> &'static str {
        match self {
            FigureKind::ExtractionError => {
                "figure extraction_error(PATH, θ from A to B), where PATH is a unit quaternion written with θ"
            }
            FigureKind::Interpolation => {
                "figure interpolation(K0, K1, \"ZYX\", POINT), with two keyframes (quaternions, matrices or `euler(…)`), the Euler sequence to lerp in and an optional point"
            }
            FigureKind::Rotation => "figure rotation(q, v), with a unit quaternion q and a vector v",
        }
    }
}

/// An argument of a `figure`.
#[derive(Clone, Debug, PartialEq)]
pub enum FigureArg {
    /// An expression.
    Expr(Expr),
    /// A string (an Euler sequence such as `"ZYX"`), with its span.
    Str(String, Span),
    /// A parameter and its range: `θ from 90° to 180°`, `θ from 90° towards 180°`,
    /// optionally `in N steps`.
    Range(FigureRange),
}

impl FigureArg {
    /// Where the argument is written.
    pub fn span(&self) -> Span {
        match self {
            FigureArg::Expr(e) => e.span,
            FigureArg::Str(_, s) => *s,
            FigureArg::Range(r) => r.span,
        }
    }
}

/// `NAME from A to B [in N steps]` or `NAME from A towards B [in N steps]`.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureRange {
    /// The parameter.
    pub param: Ident,
    /// The first value.
    pub from: Expr,
    /// The last value.
    pub to: Expr,
    /// `towards`: the samples approach `to` geometrically (the distance to it halves every two
    /// samples) and the horizontal axis is that distance, on a log scale.
    pub towards: bool,
    /// `in N steps`: the number of intervals (samples minus one), if given.
    pub steps: Option<(u32, Span)>,
    /// The whole range.
    pub span: Span,
}

/// A metadata line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Meta {
    /// Which key.
    pub key: MetaKey,
    /// The text after the colon, trimmed, with a trailing comment removed; a text written as
    /// one quoted string is unquoted.
    pub text: String,
}

/// The metadata keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MetaKey {
    /// `title:`.
    Title,
    /// `source:`.
    Source,
    /// `section:` (a heading; assumptions made after it end at the next `section:`).
    Section,
}

impl MetaKey {
    /// The key as written, without the colon.
    pub fn as_str(self) -> &'static str {
        match self {
            MetaKey::Title => "title",
            MetaKey::Source => "source",
            MetaKey::Section => "section",
        }
    }
}

/// A declaration of free symbols.
#[derive(Clone, Debug, PartialEq)]
pub struct Decl {
    /// The kind of every declared symbol.
    pub kind: DeclKind,
    /// The declared names, in order.
    pub names: Vec<Ident>,
}

/// The kinds of free symbol.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DeclKind {
    /// `scalar`.
    Scalar,
    /// `vector` (a 3-vector).
    Vector,
    /// `quaternion`.
    Quaternion,
    /// `angle`.
    Angle,
    /// `matrix` (an extension: a free matrix; its size is for the evaluator to decide).
    Matrix,
    /// `rotation`: a symbolic rotation matrix (`Rᵀ R = I`, `det R = 1`), every rotation of
    /// SO(3); modelled as the matrix of a hidden unit quaternion (see `Env::components`).
    Rotation,
}

impl DeclKind {
    /// The keyword that declares this kind.
    pub fn keyword(self) -> &'static str {
        match self {
            DeclKind::Scalar => "scalar",
            DeclKind::Vector => "vector",
            DeclKind::Quaternion => "quaternion",
            DeclKind::Angle => "angle",
            DeclKind::Matrix => "matrix",
            DeclKind::Rotation => "rotation",
        }
    }

    /// The kind declared by `keyword`, if it is a declaration keyword.
    pub fn from_keyword(keyword: &str) -> Option<DeclKind> {
        Some(match keyword {
            "scalar" => DeclKind::Scalar,
            "vector" => DeclKind::Vector,
            "quaternion" => DeclKind::Quaternion,
            "angle" => DeclKind::Angle,
            "matrix" => DeclKind::Matrix,
            "rotation" => DeclKind::Rotation,
            _ => return None,
        })
    }
}

/// A name with its span (normalised as described in the module documentation).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Ident {
    /// The normalised name.
    pub name: String,
    /// Where it is written.
    pub span: Span,
}

/// `let NAME = EXPR`, or `let NAME(X, Y) = EXPR` (a function).
#[derive(Clone, Debug, PartialEq)]
pub struct Let {
    /// The defined name.
    pub name: Ident,
    /// Its definition.
    pub value: Expr,
    /// The parameters of a function (`let f(x, y) = …`), in order; `None` for a plain `let`.
    pub params: Option<Vec<Ident>>,
}

/// The three forms of `assume`.
#[derive(Clone, Debug, PartialEq)]
pub enum Assume {
    /// `assume SYM = EXPR`: replace a declared scalar, component or vector part by `EXPR`.
    Subst(Subst),
    /// `assume |x| = 1` or `assume ‖x‖ = 1` (also `|x|² = 1`): `arg` is the `x` inside the bars.
    Unit {
        /// The expression whose norm is 1.
        arg: Expr,
    },
    /// `assume A > B` (`≥`, `<`, `≤`): an order assumption, stored as `expr > 0` (or `≥ 0`)
    /// with `expr = A - B` (or `B - A`; a synthesised subtraction spanning the condition).
    Order {
        /// The expression that is positive (non-negative).
        expr: Expr,
        /// Whether the relation is strict.
        strict: bool,
    },
    /// `assume a ≤ θ ≤ b` (each bound `<` or `≤`, also written `b ≥ θ ≥ a`): a range for a
    /// declared angle, its bounds exact angles. The one-sided forms `assume θ ≥ a` and
    /// `assume θ ≤ b` are parsed as [`Assume::Order`] and read as ranges by the checker when
    /// `θ` is a declared angle.
    Range {
        /// The angle.
        angle: Ident,
        /// The lower bound.
        lo: Bound,
        /// The upper bound.
        hi: Bound,
    },
    /// `assume EXPR ≠ 0`: a side condition that allows division by `expr`. `assume a ≠ b` is
    /// stored as `expr = a - b` (a synthesised subtraction spanning the whole condition).
    NonZero {
        /// The expression that is not zero.
        expr: Expr,
    },
}

/// One bound of an angle range.
#[derive(Clone, Debug, PartialEq)]
pub struct Bound {
    /// The bound, an exact angle (`0°`, `-π/2`).
    pub value: Expr,
    /// Whether the bound is excluded (`<`).
    pub strict: bool,
}

/// A substitution `TARGET = EXPR`, in `assume` and in `with` lines.
#[derive(Clone, Debug, PartialEq)]
pub struct Subst {
    /// The replaced symbol (`p_w`, `q_v`, `a`, `θ`).
    pub target: Ident,
    /// What replaces it.
    pub value: Expr,
    /// The whole `TARGET = EXPR`.
    pub span: Span,
}

/// A relation between two sides of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Rel {
    /// `=`: identically equal.
    Eq,
    /// `≠` or `!=`: not identically equal.
    Ne,
    /// `~`: equal up to sign.
    Sim,
    /// `<`: less, everywhere on the assumption set.
    Lt,
    /// `≤` or `<=`.
    Le,
    /// `>`.
    Gt,
    /// `≥` or `>=`.
    Ge,
}

impl Rel {
    /// The relation as the report prints it.
    pub fn as_str(self) -> &'static str {
        match self {
            Rel::Eq => "=",
            Rel::Ne => "≠",
            Rel::Sim => "~",
            Rel::Lt => "<",
            Rel::Le => "≤",
            Rel::Gt => ">",
            Rel::Ge => "≥",
        }
    }

    /// The relation as a mathematical symbol (`∼` for `~`), for MathML and typeset formulas.
    pub fn glyph(self) -> &'static str {
        match self {
            Rel::Sim => "∼",
            other => other.as_str(),
        }
    }

    /// The relation in LaTeX's math mode (`\neq`, `\sim`, `\leq` …).
    pub fn latex(self) -> &'static str {
        match self {
            Rel::Eq => "=",
            Rel::Ne => "\\neq",
            Rel::Sim => "\\sim",
            Rel::Lt => "<",
            Rel::Le => "\\leq",
            Rel::Gt => ">",
            Rel::Ge => "\\geq",
        }
    }

    /// What the relation asserts about its two sides.
    pub fn kind(self) -> RelKind {
        match self {
            Rel::Eq => RelKind::Equation,
            Rel::Ne => RelKind::Disequation,
            Rel::Sim => RelKind::UpToSign,
            Rel::Lt => RelKind::Order {
                strict: true,
                greater: false,
            },
            Rel::Le => RelKind::Order {
                strict: false,
                greater: false,
            },
            Rel::Gt => RelKind::Order {
                strict: true,
                greater: true,
            },
            Rel::Ge => RelKind::Order {
                strict: false,
                greater: true,
            },
        }
    }

    /// Whether this is an order relation (`<`, `≤`, `>`, `≥`).
    pub fn is_order(self) -> bool {
        matches!(self.kind(), RelKind::Order { .. })
    }
}

/// What a relation asserts about the two sides of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RelKind {
    /// `=`: the sides are identically equal.
    Equation,
    /// `≠`: the sides are not identically equal (they differ at some point).
    Disequation,
    /// `~`: the sides are identically equal, or identically opposite.
    UpToSign,
    /// `<`, `≤`, `>`, `≥`: an inequality between real numbers, everywhere on the assumption
    /// set.
    Order {
        /// `<` or `>`.
        strict: bool,
        /// `>` or `≥`: the left side is the larger.
        greater: bool,
    },
}

/// A claim: a first expression followed by steps and `with` lines, in source order.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// The expression after `claim`.
    pub first: Expr,
    /// The steps and `with` lines (a one-line `claim A = B` has the single step `= B`).
    pub items: Vec<ChainItem>,
}

/// One line of a chain after its first expression.
// A step is most of a chain's lines, so it is kept inline rather than boxed.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum ChainItem {
    /// `REL EXPR [by "…"] [erratum "…" | mistake "…"]`.
    Step(Step),
    /// `with SUBST, SUBST…`.
    With(With),
    /// A step or `with` line that had a syntax error (reported as a diagnostic). It is kept
    /// so that the checker knows a step is missing and does not compare across it silently.
    Invalid {
        /// The text of the line.
        span: Span,
        /// Its 1-based line number.
        line: usize,
    },
}

/// A step of a chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The relation to the last step that held.
    pub rel: Rel,
    /// Where the relation is written.
    pub rel_span: Span,
    /// The new expression.
    pub expr: Expr,
    /// `by "JUSTIFICATION"`.
    pub by: Option<Note>,
    /// `erratum "NOTE"`: the step is expected not to hold.
    pub erratum: Option<Note>,
    /// `mistake "EXPLANATION"`: the step is a common mistake shown to students; it is expected
    /// not to hold, as an erratum is. A step has at most one of `erratum` and `mistake`.
    pub mistake: Option<Note>,
    /// From the relation to the end of the step's text.
    pub span: Span,
    /// The 1-based line of the step.
    pub line: usize,
}

/// The text of a `by`, `erratum` or `mistake` string, unquoted, with the span of the string literal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Note {
    /// The unquoted text.
    pub text: String,
    /// The string literal, quotes included.
    pub span: Span,
}

/// `with SUBST, SUBST…` inside a chain.
#[derive(Clone, Debug, PartialEq)]
pub struct With {
    /// The substitutions, in order.
    pub substs: Vec<Subst>,
    /// The whole line.
    pub span: Span,
    /// Its 1-based line number.
    pub line: usize,
}

/// A formula of prose math: one expression, or a chain of relations `A = B ~ C`.
#[derive(Clone, Debug, PartialEq)]
pub struct Formula {
    /// The first (or only) expression.
    pub first: Expr,
    /// Each further relation with the expression after it, in order.
    pub rest: Vec<(Rel, Expr)>,
}

/// An expression with its span.
#[derive(Clone, Debug)]
pub struct Expr {
    /// What the expression is.
    pub kind: ExprKind,
    /// Its text (for a grouped expression, including the parentheses).
    pub span: Span,
    /// Whether the author wrote parentheses around it (`(p q)` in `(p q) r`). Only the
    /// handouts read it, to typeset the expression as grouped; it takes no part in equality,
    /// so no verdict depends on it.
    pub grouped: bool,
}

impl Expr {
    /// An expression node (not grouped).
    pub fn new(kind: ExprKind, span: Span) -> Expr {
        Expr {
            kind,
            span,
            grouped: false,
        }
    }
}

impl PartialEq for Expr {
    /// Equal kinds and spans; [`Expr::grouped`] is left out.
    fn eq(&self, other: &Expr) -> bool {
        self.kind == other.kind && self.span == other.span
    }
}

/// Calls `f` on each direct subexpression of `e`, in source order: the one generic walk of the
/// syntax tree that the static analyses and the checker build on.
pub fn for_each_child(e: &Expr, f: &mut dyn FnMut(&Expr)) {
    match &e.kind {
        ExprKind::Number(_) | ExprKind::Pi | ExprKind::Unit(_) | ExprKind::Name(_) => {}
        ExprKind::Neg(x) | ExprKind::Conj(x) | ExprKind::Transpose(x) | ExprKind::Degrees(x) => {
            f(x)
        }
        ExprKind::Pow { base, .. } => f(base),
        ExprKind::Norm { arg, .. } => f(arg),
        ExprKind::Binary { lhs, rhs, .. } => {
            f(lhs);
            f(rhs);
        }
        ExprKind::Index { base, indices } => {
            f(base);
            indices.iter().for_each(f);
        }
        ExprKind::Call { args, .. } => args.iter().for_each(f),
        ExprKind::Quat(parts) => parts.iter().for_each(f),
        ExprKind::QuatParts { vector, scalar } => {
            f(vector);
            f(scalar);
        }
        ExprKind::Vector(items) => items.iter().for_each(f),
        ExprKind::Matrix(rows) => rows.iter().flatten().for_each(f),
        ExprKind::Str(_) => {}
        // A call of a user function is walked as its body after substitution, once the
        // checker has expanded it (see `lang::user_fn`); before that, as its arguments.
        ExprKind::Apply {
            args, expansion, ..
        } => match expansion {
            Some(body) => f(body),
            None => args.iter().for_each(f),
        },
        ExprKind::If { cond, then, els } => {
            cond.for_each_expr(f);
            f(then);
            f(els);
        }
    }
}

/// The kinds of expression.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// An exact non-negative rational literal: `3`, `0.25` (a leading `-` is [`ExprKind::Neg`]).
    Number(BigRational),
    /// `π` or `pi`.
    Pi,
    /// A quaternion unit `i`, `j` or `k`.
    Unit(QuatUnit),
    /// A name: a declared symbol, a component or part (`p_w`, `q_v`, `u_x`) or a `let` name.
    Name(String),
    /// Unary minus.
    Neg(Box<Expr>),
    /// A binary operation; [`BinOp::Mul`] is juxtaposition.
    Binary {
        /// The operator.
        op: BinOp,
        /// The left operand.
        lhs: Box<Expr>,
        /// The right operand.
        rhs: Box<Expr>,
    },
    /// `x^n`, `x²`, `x³`, `x⁻¹`: an integer power (possibly negative or zero).
    Pow {
        /// The base.
        base: Box<Expr>,
        /// The exponent.
        exp: i64,
    },
    /// The postfix conjugate `q*`.
    Conj(Box<Expr>),
    /// The postfix transpose `M^T` (or `Mᵀ`).
    Transpose(Box<Expr>),
    /// A value in degrees: `45°`, `45deg`.
    Degrees(Box<Expr>),
    /// `M[r, c]` (a matrix entry) or `v[i]` (a vector component), 1-based.
    Index {
        /// The indexed value.
        base: Box<Expr>,
        /// One or two indices.
        indices: Vec<Expr>,
    },
    /// `|x|` or `‖x‖` (also `||x||`): the norm, or the absolute value of a scalar.
    Norm {
        /// The expression between the bars.
        arg: Box<Expr>,
        /// How the bars were written.
        style: NormStyle,
    },
    /// A builtin function applied to its arguments (`√x` is `Call { func: Sqrt, .. }`).
    Call {
        /// The function.
        func: Func,
        /// Its arguments; their number is the function's arity.
        args: Vec<Expr>,
    },
    /// `(x, y, z, w)`: a quaternion from its components, vector first and scalar last.
    Quat(Box<[Expr; 4]>),
    /// `(v, w)`: a quaternion from a vector part and a scalar part.
    QuatParts {
        /// The vector part.
        vector: Box<Expr>,
        /// The scalar part.
        scalar: Box<Expr>,
    },
    /// `[a, b, c]`: a vector (the parser accepts any length of at least one).
    Vector(Vec<Expr>),
    /// `[[a, b], [c, d]]`: a matrix, row by row; every row has the same, nonzero length.
    Matrix(Vec<Vec<Expr>>),
    /// `"ZYX"`: a string, only as the Euler sequence of `euler`, `euler_quat` and `to_euler`
    /// (the parser accepts it nowhere else and checks the sequence).
    Str(String),
    /// `f(a, b)`: a function defined with `let f(x, y) = …`, applied to its arguments (their
    /// number is the function's arity, checked by the parser).
    Apply {
        /// The function's name, where it is written.
        name: Ident,
        /// The arguments, in order.
        args: Vec<Expr>,
        /// The body with the parameters replaced by the arguments, as the checker expands it
        /// with the functions in force (`lang::user_fn::expand_calls`); `None` until then.
        expansion: Option<Box<Expr>>,
    },
    /// `if C then A else B`: the value of `A` where the condition holds, of `B` elsewhere (an
    /// `else if` chain is an `If` in `els`).
    If {
        /// The condition.
        cond: Box<Cond>,
        /// The value where it holds.
        then: Box<Expr>,
        /// The value elsewhere.
        els: Box<Expr>,
    },
}

/// The condition of an `if`: relations between real expressions combined with `and`, `or`,
/// `not` and parentheses.
#[derive(Clone, Debug, PartialEq)]
pub struct Cond {
    /// What the condition is.
    pub kind: CondKind,
    /// Its text (for a parenthesised condition, including the parentheses).
    pub span: Span,
}

/// The kinds of condition.
#[derive(Clone, Debug, PartialEq)]
pub enum CondKind {
    /// `A REL B`, REL one of `<`, `≤`, `>`, `≥`, `=`, `≠`.
    Rel {
        /// The relation.
        rel: Rel,
        /// The left side.
        lhs: Expr,
        /// The right side.
        rhs: Expr,
    },
    /// `C and D`.
    And(Box<Cond>, Box<Cond>),
    /// `C or D`.
    Or(Box<Cond>, Box<Cond>),
    /// `not C`.
    Not(Box<Cond>),
}

impl Cond {
    /// Calls `f` on each expression of the condition's relations, in source order.
    fn for_each_expr(&self, f: &mut dyn FnMut(&Expr)) {
        match &self.kind {
            CondKind::Rel { lhs, rhs, .. } => {
                f(lhs);
                f(rhs);
            }
            CondKind::And(a, b) | CondKind::Or(a, b) => {
                a.for_each_expr(f);
                b.for_each_expr(f);
            }
            CondKind::Not(a) => a.for_each_expr(f),
        }
    }
}

/// The quaternion units.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum QuatUnit {
    /// `i`.
    I,
    /// `j`.
    J,
    /// `k`.
    K,
}

impl QuatUnit {
    /// The unit's name.
    pub fn as_str(self) -> &'static str {
        match self {
            QuatUnit::I => "i",
            QuatUnit::J => "j",
            QuatUnit::K => "k",
        }
    }
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// Juxtaposition: the product of the context (scalar, Hamilton, matrix).
    Mul,
    /// `/` (by a scalar).
    Div,
    /// `·` or infix `dot`.
    Dot,
    /// `×` or infix `cross`.
    Cross,
}

/// How a norm's bars were written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NormStyle {
    /// `|x|`.
    Single,
    /// `‖x‖` or `||x||`.
    Double,
}
