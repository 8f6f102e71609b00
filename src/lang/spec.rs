//! The table of builtin functions: [`Func::spec`] gives, for every builtin, what the rest of
//! the crate needs to know about it — its name, how many arguments it takes and of which kinds,
//! where it takes square roots (which decides whether a step may be refuted at a rational
//! point, and which angles the static scan halves), whether it takes the cosine and sine of half
//! its angles, and how it is written. The parser, the evaluator's argument check, the static
//! angle scan, the checker's choice of point refutation and the suggestions read this table
//! rather than lists of their own. A new builtin is a variant in the list below, its spec in
//! [`Func::spec`] (and its example in this file's tests), its evaluation arm
//! (`eval/builtins.rs`) and its entry in `docs/reference.md`.

/// Declares [`Func`] and [`Func::ALL`] from one list, so that a builtin cannot be left out
/// of `ALL` (and so unparseable and undocumented); [`Func::spec`] matches every variant, so a
/// new one does not build without its spec.
macro_rules! builtin_functions {
    ($($(#[$doc:meta])* $variant:ident,)*) => {
        /// The builtin functions. Their names are reserved; what each takes and does is its
        /// [`BuiltinSpec`] ([`Func::spec`]).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Func {
            $($(#[$doc])* $variant,)*
        }

        impl Func {
            /// Every builtin function, in declaration order.
            pub const ALL: [Func; 0 $(+ { let _ = Func::$variant; 1 })*] = [$(Func::$variant,)*];
        }
    };
}

builtin_functions! {
    /// `sin`.
    Sin,
    /// `cos`.
    Cos,
    /// `tan`.
    Tan,
    /// `sqrt` or `√`.
    Sqrt,
    /// `conj`.
    Conj,
    /// `dot(a, b)`.
    Dot,
    /// `cross(a, b)`.
    Cross,
    /// `vector(q)`: the vector part.
    Vector,
    /// `scalar(q)`: the scalar part.
    Scalar,
    /// `trace(M)`.
    Trace,
    /// `det(M)`.
    Det,
    /// `transpose(M)`.
    Transpose,
    /// `R_x(θ)`.
    RotX,
    /// `R_y(θ)`.
    RotY,
    /// `R_z(θ)`.
    RotZ,
    /// `homogeneous(M)`.
    Homogeneous,
    /// `axis_angle(u, θ)`.
    AxisAngle,
    /// `matrix(q)`.
    Matrix,
    /// `quat_from_matrix(M)`.
    QuatFromMatrix,
    /// `quat_from_matrix_robust(M)`.
    QuatFromMatrixRobust,
    /// `lerp(a, b, t)`.
    Lerp,
    /// `slerp(q0, q1, t)`: Shoemake's `q0 (q0* q1)^t`.
    Slerp,
    /// `slerp_shortest(q0, q1, t)`: `slerp` to `±q1`, with the sign that makes the dot product
    /// with `q0` non-negative.
    SlerpShortest,
    /// `inverse(q)`.
    Inverse,
    /// `norm(x)`.
    Norm,
    /// `diff(E, x)`: the derivative with respect to a declared scalar or angle (radians).
    Diff,
    /// `jacobian(V, [x1, …])`: the matrix of partial derivatives.
    Jacobian,
    /// `rank(M)`: the rank of a matrix on the assumption set.
    Rank,
    /// `euler("ZYX", a, b, c)`: the rotation matrix of an Euler sequence.
    Euler,
    /// `euler_quat("ZYX", a, b, c)`: the unit quaternion of an Euler sequence.
    EulerQuat,
    /// `to_euler("ZYX", M)` or `to_euler("ZYX", q)`: the Euler angles of a rotation.
    ToEuler,
    /// `catmull_rom(p0, p1, p2, p3, t)`: the Catmull–Rom segment from `p1` to `p2`.
    CatmullRom,
    /// `squad(q1, q2, s1, s2, t)`: Shoemake's spherical quadrangle interpolation.
    Squad,
    /// `skew(v)`: the cross-product matrix `[v]×`, with `skew(v) w = v × w`.
    Skew,
    /// `outer(a, b)`: the outer product `a bᵀ` of two vectors.
    Outer,
    /// `atan2(y, x)`: the angle of `(x, y)`, in `(-180°, 180°]`.
    Atan2,
    /// `asin(x)`: in `[-90°, 90°]`.
    Asin,
    /// `acos(x)`: in `[0°, 180°]`.
    Acos,
    /// `atan(x)`: in `(-90°, 90°)`.
    Atan,
    /// `exp(q)`: the quaternion exponential of a pure quaternion `φ u` (`φ` an angle used as a
    /// number, `u` a unit vector).
    Exp,
    /// `log(q)`: the principal logarithm of a unit quaternion.
    Log,
    /// `sign(x)`: −1, 0 or 1, a piecewise value (`lang/eval/piecewise.rs`).
    Sign,
    /// `copysign(a, b)`: `|a|` where `b ≥ 0`, `-|a|` where `b < 0`.
    Copysign,
    /// `abs(x)`: `|x|` of a real number, a piecewise value.
    Abs,
    /// `min(a, b, …)`: the least argument.
    Min,
    /// `max(a, b, …)`: the largest argument.
    Max,
    /// `argmax(a, b, …)`: the index of the largest argument from 0, the first on ties.
    Argmax,
    /// `clamp(x, lo, hi)`: `min(max(x, lo), hi)`, so `hi` wherever `lo > hi`.
    Clamp,
}

/// The most arguments of `min`, `max` and `argmax`.
const MAX_PIECEWISE_ARGS: usize = 16;

/// The argument kinds of `min`, `max` and `argmax`: scalars, as many as they take.
const PIECEWISE_ARGS: [ArgKind; MAX_PIECEWISE_ARGS] = [ArgKind::Scalar; MAX_PIECEWISE_ARGS];

/// A builtin of `1` to [`MAX_PIECEWISE_ARGS`] scalar arguments, written as a call.
const fn variadic(name: &'static str) -> BuiltinSpec {
    BuiltinSpec {
        arity: Arity {
            min: 1,
            max: MAX_PIECEWISE_ARGS,
        },
        ..plain(name, &PIECEWISE_ARGS)
    }
}

/// Everything that is known about one builtin function, except how it computes its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BuiltinSpec {
    /// The name as written in source (`sqrt`, `R_x`, `quat_from_matrix`).
    pub name: &'static str,
    /// How many arguments it takes.
    pub arity: Arity,
    /// The kind of each argument, in order (as many as [`Arity::max`]).
    pub args: &'static [ArgKind],
    /// Where it takes square roots.
    pub roots: Roots,
    /// Whether it takes the cosine and sine of half of each [`ArgKind::Angle`] argument
    /// (`axis_angle(u, θ)` is `(sin(θ/2) u, cos(θ/2))`), so the angle's base is halved.
    pub halves_angles: bool,
    /// Whether it turns its first two arguments' relative rotation by its parameter (`slerp`):
    /// at a parameter the halving of the arc does not reach, the static scan records the turned
    /// angles (`t·θ`, or the ends' angles with the parameter's denominator).
    pub turns_arc: bool,
    /// Whether its [`ArgKind::Parameter`] is evaluated before the other arguments (the order
    /// in which arguments are evaluated is the order in which their symbols become generators,
    /// and so fixes the sample points of the `f64` column).
    pub parameter_first: bool,
    /// How the function is written in formulas.
    pub notation: Notation,
}

impl BuiltinSpec {
    /// Whether the function takes a square root of something that need not be a number (then a
    /// step that uses it is not refuted at a rational point, where the root's sign is a choice).
    pub fn takes_roots(&self) -> bool {
        self.roots != Roots::None
    }

    /// The kind of argument `i` (0-based), if the function takes that many.
    pub fn arg(&self, i: usize) -> Option<ArgKind> {
        self.args.get(i).copied()
    }
}

/// How many arguments a builtin takes: from `min` to `max`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Arity {
    /// The least number of arguments.
    pub min: usize,
    /// The largest number of arguments.
    pub max: usize,
}

impl Arity {
    /// Exactly `n` arguments.
    pub const fn fixed(n: usize) -> Arity {
        Arity { min: n, max: n }
    }

    /// Whether `n` arguments are accepted.
    pub fn accepts(self, n: usize) -> bool {
        (self.min..=self.max).contains(&n)
    }

    /// Whether the function takes exactly one argument (it may then be applied to the next
    /// atom without parentheses: `sin θ`).
    pub fn is_one(self) -> bool {
        self == Arity::fixed(1)
    }

    /// The number of arguments for messages: `1`, `2`, `2 to 3`.
    pub fn count_text(self) -> String {
        if self.min == self.max {
            self.min.to_string()
        } else {
            format!("{} to {}", self.min, self.max)
        }
    }

    /// `argument` or `arguments`, as the count needs.
    pub fn noun(self) -> &'static str {
        if self.max == 1 {
            "argument"
        } else {
            "arguments"
        }
    }
}

/// The kind of value a builtin accepts as one argument, as the evaluator checks it before the
/// builtin sees it (`eval/builtins.rs`, one message per kind).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArgKind {
    /// An operand of the operation the builtin writes as a call (`dot` is `·`, `conj` is `*`,
    /// `norm` is `|x|`, the keyframes of `lerp` and `catmull_rom` are added and scaled): any
    /// value, and the operation's own checks apply.
    Operand,
    /// A scalar; an angle counts as its number of radians.
    Scalar,
    /// The interpolation parameter `t`: a scalar, as [`ArgKind::Scalar`].
    Parameter,
    /// An angle: a rational combination of declared angles, degrees and π, or a declared scalar
    /// times one; the scalar zero is the zero angle.
    Angle,
    /// A quaternion; a vector or a scalar stands for the quaternion it is (pure, real).
    QuatLike,
    /// A quaternion, also on every branch of a case split (`matrix(q)` of the robust extraction).
    Quat,
    /// A 3-vector.
    Vector,
    /// The axis of a rotation: a 3-vector.
    Axis,
    /// A matrix.
    Matrix,
    /// A matrix, also on every branch of a case split.
    MatrixCases,
    /// A matrix, or a vector as its column.
    MatrixOrVector,
    /// A rotation: a rotation matrix or a unit quaternion.
    Rotation,
    /// A value with an inverse: a quaternion, a scalar or a matrix.
    Invertible,
    /// An Euler sequence, a string such as `"ZYX"` (intrinsic) or `"zyx"` (extrinsic).
    Sequence,
    /// An expression the builtin evaluates itself (the body and the variables of `diff` and
    /// `jacobian`, which are differentiated with the variable free).
    Syntax,
}

/// Where a builtin takes square roots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Roots {
    /// Nowhere: its value is a rational function of its arguments (and of the cosines and sines
    /// of its angles).
    None,
    /// Of values its arguments give (`√x`, `|x|`, the extraction's `√(1 + trace)`): the angles
    /// inside its arguments are scanned at half, since `√(1 + cos θ)` is exact only over the
    /// base `θ/2`.
    OfArguments,
    /// In its own computation (the halvings of `slerp`, the angles that `to_euler` extracts).
    Internal,
}

/// How a builtin is written in formulas.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Notation {
    /// `name(a, b)`.
    Call,
    /// `sin θ`, `sin²θ`: the name before a simple argument, a power after the name.
    Trig,
    /// `√x`.
    Root,
}

use ArgKind::*;

/// A builtin of fixed arity with these argument kinds, no square roots, no halving, written as
/// a call.
const fn plain(name: &'static str, args: &'static [ArgKind]) -> BuiltinSpec {
    BuiltinSpec {
        name,
        arity: Arity::fixed(args.len()),
        args,
        roots: Roots::None,
        halves_angles: false,
        turns_arc: false,
        parameter_first: false,
        notation: Notation::Call,
    }
}

impl BuiltinSpec {
    const fn roots(self, roots: Roots) -> BuiltinSpec {
        BuiltinSpec { roots, ..self }
    }

    const fn halving(self) -> BuiltinSpec {
        BuiltinSpec {
            halves_angles: true,
            ..self
        }
    }

    const fn turning(self) -> BuiltinSpec {
        BuiltinSpec {
            turns_arc: true,
            ..self
        }
    }

    const fn parameter_first(self) -> BuiltinSpec {
        BuiltinSpec {
            parameter_first: true,
            ..self
        }
    }

    const fn written(self, notation: Notation) -> BuiltinSpec {
        BuiltinSpec { notation, ..self }
    }
}

impl Func {
    /// What the builtin takes and how it behaves (see [`BuiltinSpec`]).
    pub const fn spec(self) -> BuiltinSpec {
        match self {
            Func::Sin => plain("sin", &[Angle]).written(Notation::Trig),
            Func::Cos => plain("cos", &[Angle]).written(Notation::Trig),
            Func::Tan => plain("tan", &[Angle]).written(Notation::Trig),
            Func::Sqrt => plain("sqrt", &[Scalar])
                .roots(Roots::OfArguments)
                .written(Notation::Root),
            Func::Conj => plain("conj", &[Operand]),
            Func::Dot => plain("dot", &[Operand, Operand]),
            Func::Cross => plain("cross", &[Operand, Operand]),
            Func::Vector => plain("vector", &[QuatLike]),
            Func::Scalar => plain("scalar", &[QuatLike]),
            Func::Trace => plain("trace", &[MatrixCases]),
            Func::Det => plain("det", &[MatrixCases]),
            Func::Transpose => plain("transpose", &[MatrixCases]),
            Func::RotX => plain("R_x", &[Angle]),
            Func::RotY => plain("R_y", &[Angle]),
            Func::RotZ => plain("R_z", &[Angle]),
            Func::Homogeneous => plain("homogeneous", &[MatrixCases]),
            Func::AxisAngle => plain("axis_angle", &[Axis, Angle]).halving(),
            Func::Matrix => plain("matrix", &[Quat]),
            Func::QuatFromMatrix => plain("quat_from_matrix", &[Matrix]).roots(Roots::OfArguments),
            Func::QuatFromMatrixRobust => {
                plain("quat_from_matrix_robust", &[Matrix]).roots(Roots::OfArguments)
            }
            Func::Lerp => plain("lerp", &[Operand, Operand, Parameter]),
            Func::Slerp => plain("slerp", &[QuatLike, QuatLike, Parameter])
                .roots(Roots::Internal)
                .turning(),
            Func::SlerpShortest => plain("slerp_shortest", &[QuatLike, QuatLike, Parameter])
                .roots(Roots::Internal)
                .turning(),
            Func::Inverse => plain("inverse", &[Invertible]),
            Func::Norm => plain("norm", &[Operand]).roots(Roots::OfArguments),
            Func::Diff => plain("diff", &[Syntax, Syntax]),
            Func::Jacobian => plain("jacobian", &[Syntax, Syntax]),
            Func::Rank => plain("rank", &[MatrixOrVector]),
            Func::Euler => plain("euler", &[Sequence, Angle, Angle, Angle]),
            Func::EulerQuat => plain("euler_quat", &[Sequence, Angle, Angle, Angle]).halving(),
            Func::ToEuler => plain("to_euler", &[Sequence, Rotation]).roots(Roots::Internal),
            Func::CatmullRom => plain(
                "catmull_rom",
                &[Operand, Operand, Operand, Operand, Parameter],
            )
            .parameter_first(),
            Func::Squad => plain(
                "squad",
                &[QuatLike, QuatLike, QuatLike, QuatLike, Parameter],
            )
            .roots(Roots::Internal),
            Func::Skew => plain("skew", &[Vector]),
            Func::Outer => plain("outer", &[Vector, Vector]),
            Func::Atan2 => plain("atan2", &[Scalar, Scalar]).roots(Roots::Internal),
            Func::Asin => plain("asin", &[Scalar]).roots(Roots::Internal),
            Func::Acos => plain("acos", &[Scalar]).roots(Roots::Internal),
            Func::Atan => plain("atan", &[Scalar]).roots(Roots::Internal),
            Func::Exp => plain("exp", &[Syntax]),
            Func::Log => plain("log", &[QuatLike]).roots(Roots::Internal),
            Func::Sign => plain("sign", &[Scalar]),
            Func::Copysign => plain("copysign", &[Scalar, Scalar]),
            Func::Abs => plain("abs", &[Scalar]),
            Func::Min => variadic("min"),
            Func::Max => variadic("max"),
            Func::Argmax => variadic("argmax"),
            Func::Clamp => plain("clamp", &[Scalar, Scalar, Scalar]),
        }
    }

    /// The function's name as written in source.
    pub fn name(self) -> &'static str {
        self.spec().name
    }

    /// The builtin function called `name`, if any.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The numbers of arguments the function takes.
    pub fn arity(self) -> Arity {
        self.spec().arity
    }

    /// Whether the function's first argument is an Euler sequence, a string such as `"ZYX"`.
    pub fn takes_sequence(self) -> bool {
        self.spec().arg(0) == Some(Sequence)
    }

    /// Whether the function is written as a trigonometric function (`sin θ`, `sin²θ`).
    pub fn is_trig(self) -> bool {
        self.spec().notation == Notation::Trig
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::ctx::{Ctx, GenKind};
    use crate::exact::ex::with_ctx;
    use crate::lang::ast::{DeclKind, Expr, ExprKind};
    use crate::lang::diag::Span;
    use crate::lang::domain::{ExactDomain, F64Domain};
    use crate::lang::eval::{scan_angle_denominators, Env, EvalError, Evaluator};
    use crate::lang::parse_expr;
    use num_bigint::BigInt;
    use num_rational::BigRational;
    use std::collections::HashMap;
    use std::rc::Rc;

    /// The declarations every example below may use.
    fn env() -> Env {
        let mut env = Env::default();
        let decls = [
            ("x", DeclKind::Scalar),
            ("y", DeclKind::Scalar),
            ("t", DeclKind::Scalar),
            ("u", DeclKind::Vector),
            ("v", DeclKind::Vector),
            ("p", DeclKind::Quaternion),
            ("q", DeclKind::Quaternion),
            ("θ", DeclKind::Angle),
            ("α", DeclKind::Angle),
            ("β", DeclKind::Angle),
            ("γ", DeclKind::Angle),
        ];
        for (n, k) in decls {
            env.decls.insert(n.to_string(), k);
            env.order.push(n.to_string());
        }
        env
    }

    fn expr(src: &str) -> Expr {
        let (e, diags) = parse_expr(src);
        assert!(diags.is_empty(), "{src}: {diags:?}");
        e.unwrap_or_else(|| panic!("{src}: no expression"))
    }

    /// A call of `func` on a symbolic example, written for every builtin (so a new builtin
    /// does not build without one).
    fn example(func: Func) -> &'static str {
        match func {
            Func::Sin => "sin(θ)",
            Func::Cos => "cos(θ)",
            Func::Tan => "tan(θ)",
            Func::Sqrt => "sqrt(x)",
            Func::Conj => "conj(q)",
            Func::Dot => "dot(u, v)",
            Func::Cross => "cross(u, v)",
            Func::Vector => "vector(q)",
            Func::Scalar => "scalar(q)",
            Func::Trace => "trace([[x, y], [y, x]])",
            Func::Det => "det([[x, y], [y, x]])",
            Func::Transpose => "transpose([[x, y], [t, x]])",
            Func::RotX => "R_x(θ)",
            Func::RotY => "R_y(θ)",
            Func::RotZ => "R_z(θ)",
            Func::Homogeneous => "homogeneous(R_z(θ))",
            Func::AxisAngle => "axis_angle(u, θ)",
            Func::Matrix => "matrix(q)",
            Func::QuatFromMatrix => "quat_from_matrix(R_z(θ))",
            Func::QuatFromMatrixRobust => "quat_from_matrix_robust(R_x(α) R_y(β))",
            Func::Lerp => "lerp(p, q, t)",
            Func::Slerp => "slerp(1, axis_angle([0, 0, 1], θ), 1/2)",
            Func::SlerpShortest => "slerp_shortest(1, axis_angle([0, 0, 1], θ), 1/2)",
            Func::Inverse => "inverse(q)",
            Func::Norm => "norm(u)",
            Func::Diff => "diff(x² y, x)",
            Func::Jacobian => "jacobian([x y, x], [x, y])",
            Func::Rank => "rank([[x, 0], [0, 1]])",
            Func::Euler => "euler(\"ZYX\", α, β, γ)",
            Func::EulerQuat => "euler_quat(\"ZYX\", α, β, γ)",
            Func::ToEuler => "to_euler(\"ZYX\", R_z(α) R_y(β) R_x(γ))",
            Func::CatmullRom => "catmull_rom(x, y, t, x, 1/2)",
            Func::Squad => "squad(1, axis_angle([0, 0, 1], θ), 1, axis_angle([0, 0, 1], θ), 1/2)",
            Func::Skew => "skew(u)",
            Func::Outer => "outer(u, v)",
            Func::Atan2 => "atan2(y, x)",
            Func::Asin => "asin(x)",
            Func::Acos => "acos(x)",
            Func::Atan => "atan(x)",
            Func::Exp => "exp((θ/2) [0, 0, 1])",
            Func::Log => "log(axis_angle([0, 0, 1], θ))",
            Func::Sign => "sign(-2)",
            Func::Copysign => "copysign(3, -1/2)",
            Func::Abs => "abs(-2)",
            Func::Min => "min(3, 1, 2)",
            Func::Max => "max(1, 3)",
            Func::Argmax => "argmax(1, 3, 3)",
            Func::Clamp => "clamp(2, -1, 1)",
        }
    }

    /// Evaluates `e` exactly with the base denominators `dens` (and every angle in `[0°, 90°]`),
    /// returning whether it succeeded and how many generators of each kind it created.
    fn exact(e: &Expr, dens: HashMap<String, u32>) -> (Result<(), EvalError>, Vec<GenKind>) {
        let env = env();
        let ctx = Rc::new(Ctx::new());
        let mut dom = ExactDomain::new(ctx.clone(), dens);
        let quarter = (
            BigRational::from_integer(0.into()),
            BigRational::new(1.into(), 2.into()),
        );
        for a in ["θ", "α", "β", "γ"] {
            dom.ranges.insert(a.to_string(), quarter.clone());
        }
        let r = with_ctx(&ctx, || Evaluator::new(&env, &mut dom).eval(e).map(|_| ()));
        (r, ctx.gens().into_iter().map(|g| g.kind).collect())
    }

    /// The base denominators the static scan gives `e`.
    fn scanned(e: &Expr) -> HashMap<String, u32> {
        let mut dens: HashMap<String, BigInt> = HashMap::new();
        scan_angle_denominators(e, &env(), &mut dens);
        dens.into_iter()
            .map(|(n, d)| (n, u32::try_from(d).unwrap_or(u32::MAX)))
            .collect()
    }

    /// The error of evaluating `e` in `f64` (the argument checks come before any value).
    fn f64_error(e: &Expr) -> (String, Span) {
        let env = env();
        let mut dom = F64Domain::new(HashMap::new(), HashMap::new(), HashMap::new());
        match Evaluator::new(&env, &mut dom).eval(e) {
            Ok(_) => panic!("{e} evaluated"),
            Err(err) => (err.message.to_string(), err.span),
        }
    }

    #[test]
    fn every_builtin_round_trips_through_its_name_and_its_spec_is_consistent() {
        for (i, f) in Func::ALL.into_iter().enumerate() {
            let spec = f.spec();
            assert_eq!(Func::from_name(spec.name), Some(f), "{}", spec.name);
            assert!(
                Func::ALL[..i].iter().all(|g| g.name() != spec.name),
                "{} twice",
                spec.name
            );
            assert_eq!(spec.args.len(), spec.arity.max, "{}", spec.name);
            assert!(spec.arity.min <= spec.arity.max, "{}", spec.name);
            // A sequence is read from the syntax, so it can only come first.
            assert!(
                spec.args.iter().skip(1).all(|k| *k != ArgKind::Sequence),
                "{}",
                spec.name
            );
            // Halving applies to angle arguments; turning an arc to a slerp's ends.
            assert!(!spec.halves_angles || spec.args.contains(&ArgKind::Angle));
            assert!(!spec.turns_arc || spec.takes_roots());
            assert!(!spec.parameter_first || spec.args.contains(&ArgKind::Parameter));
            // Its example parses as a call of it.
            let e = expr(example(f));
            assert!(
                matches!(&e.kind, ExprKind::Call { func, args } if *func == f && spec.arity.accepts(args.len())),
                "{}",
                example(f)
            );
        }
    }

    #[test]
    fn every_example_evaluates_exactly_and_in_f64() {
        for f in Func::ALL {
            let e = expr(example(f));
            let (r, _) = exact(&e, scanned(&e));
            assert!(r.is_ok(), "{}: {r:?}", example(f));
            let env = env();
            let mut dom = F64Domain::new(HashMap::new(), HashMap::new(), scanned(&e));
            let r = Evaluator::new(&env, &mut dom).eval(&e);
            assert!(r.is_ok(), "{} in f64: {:?}", example(f), r.err());
        }
    }

    #[test]
    fn the_arity_is_checked_before_the_arm_sees_the_arguments() {
        // The parser rejects these; a call built otherwise is checked by the evaluator.
        let sp = Span::new(0, 1);
        let x = Expr::new(ExprKind::Name("x".into()), sp);
        let cases = [
            (Func::Sin, 2, "`sin` takes 1 argument, not 2"),
            (Func::Dot, 1, "`dot` takes 2 arguments, not 1"),
            (Func::Euler, 2, "`euler` takes 4 arguments, not 2"),
            (Func::Squad, 0, "`squad` takes 5 arguments, not 0"),
        ];
        for (func, n, want) in cases {
            let call = Expr::new(
                ExprKind::Call {
                    func,
                    args: vec![x.clone(); n],
                },
                sp,
            );
            assert_eq!(f64_error(&call).0, want);
        }
    }

    #[test]
    fn each_kind_rejects_a_wrong_argument_with_its_message_at_the_argument() {
        let cases = [
            (
                "sqrt([1, 2, 3])",
                "[1, 2, 3]",
                "type error: the argument of sqrt must be a scalar, not a vector",
            ),
            (
                "lerp(1, 2, [1, 0, 0])",
                "[1, 0, 0]",
                "type error: the parameter of lerp must be a scalar, not a vector",
            ),
            (
                "sin([1, 0, 0])",
                "[1, 0, 0]",
                "type error: sin needs an angle, not a vector",
            ),
            (
                "vector([[1, 0], [0, 1]])",
                "[[1, 0], [0, 1]]",
                "type error: `vector` needs a quaternion, not a 2×2 matrix",
            ),
            (
                "matrix([1, 0, 0])",
                "[1, 0, 0]",
                "type error: `matrix` needs a quaternion, not a vector",
            ),
            (
                "trace([1, 2, 3])",
                "[1, 2, 3]",
                "type error: `trace` needs a matrix, not a vector",
            ),
            (
                "quat_from_matrix((0, 0, 0, 1))",
                "(0, 0, 0, 1)",
                "type error: `quat_from_matrix` needs a matrix, not a quaternion",
            ),
            (
                "rank(2)",
                "2",
                "type error: `rank` needs a matrix, not a scalar",
            ),
            (
                "skew(1)",
                "1",
                "type error: `skew` needs a vector, not a scalar",
            ),
            (
                "outer([1, 0, 0], 1)",
                "1",
                "type error: `outer` needs a vector, not a scalar",
            ),
            (
                "axis_angle(1, 90°)",
                "1",
                "type error: the axis of `axis_angle` must be a vector, not a scalar",
            ),
            (
                "to_euler(\"ZYX\", [1, 2, 3])",
                "[1, 2, 3]",
                "type error: `to_euler` needs a rotation matrix or a unit quaternion, not a vector",
            ),
            (
                "inverse([1, 2, 3])",
                "[1, 2, 3]",
                "type error: `inverse` of a vector is not defined",
            ),
            (
                "slerp([[1]], (0, 0, 0, 1), 1/2)",
                "[[1]]",
                "type error: `slerp` needs a quaternion, not a 1×1 matrix",
            ),
            (
                "squad(1, 1, 1, [[1]], 1/2)",
                "[[1]]",
                "type error: `squad` needs a quaternion, not a 1×1 matrix",
            ),
        ];
        for (src, arg, want) in cases {
            let e = expr(src);
            let (message, span) = f64_error(&e);
            assert_eq!(message, want, "{src}");
            assert_eq!(&src[span.start..span.end], arg, "{src}");
        }
        // The arguments are checked in order: the first wrong one is reported.
        let (message, _) = f64_error(&expr("outer(1, [[1]])"));
        assert_eq!(message, "type error: `outer` needs a vector, not a scalar");
    }

    #[test]
    fn takes_roots_agrees_with_the_evaluator_on_every_example() {
        for f in Func::ALL {
            let e = expr(example(f));
            let (r, gens) = exact(&e, scanned(&e));
            assert!(r.is_ok(), "{}: {r:?}", example(f));
            let roots = gens
                .iter()
                .any(|g| matches!(g, GenKind::SymRadical | GenKind::Sign));
            assert_eq!(
                roots,
                f.spec().takes_roots(),
                "{}: square roots of symbolic values {roots}, generators {gens:?}",
                example(f)
            );
        }
    }

    #[test]
    fn halves_angles_agrees_with_the_evaluator_and_the_scan() {
        for f in Func::ALL {
            let spec = f.spec();
            if !spec.args.contains(&ArgKind::Angle) {
                continue;
            }
            let e = expr(example(f));
            let dens = scanned(&e);
            let half = spec.halves_angles;
            assert!(
                dens.values().all(|d| (*d == 2) == half) && !dens.is_empty(),
                "{}: scanned {dens:?}",
                example(f)
            );
            // With every angle at base θ/1, the evaluator asks for θ/2 exactly when it halves.
            let whole: HashMap<String, u32> = dens.keys().map(|k| (k.clone(), 1)).collect();
            let (r, _) = exact(&e, whole);
            assert_eq!(r.is_err(), half, "{}: {r:?}", example(f));
            if let Err(err) = r {
                assert!(err.message.contains("did not see"), "{}", err.message);
            }
        }
        // A function that takes roots of its arguments halves the angles inside them.
        let inner = expr("sqrt(1 + cos θ)");
        assert_eq!(scanned(&inner).get("θ"), Some(&2));
        assert_eq!(Func::Sqrt.spec().roots, Roots::OfArguments);
        assert_eq!(scanned(&expr("1 + cos θ")).get("θ"), Some(&1));
    }

    #[test]
    fn the_parser_reads_the_arity_from_the_spec() {
        let (_, diags) = parse_expr("dot u");
        assert_eq!(
            diags.first().map(|d| d.message.as_str()),
            Some("`dot` takes 2 arguments: write `dot(a, b)`")
        );
        let (_, diags) = parse_expr("outer(u)");
        assert_eq!(
            diags.first().map(|d| d.message.as_str()),
            Some("`outer` takes 2 arguments, found 1")
        );
    }
}
