//! Evaluation of expressions, written once over a [`Domain`]: the exact domain (generators in a
//! context) and the `f64` domain (values at a point) run the same code.

pub(crate) use super::angles::{
    angle_coefficients, collect_names, scan_angle_denominators, scan_constant_angles, PI_KEY,
};
pub use super::ast::for_each_child;
use super::ast::{BinOp, DeclKind, Expr, ExprKind, NormStyle, QuatUnit};
use super::diag::Span;
pub use calculus::{DiffMode, DiffVar};

mod builtins;
mod calculus;
mod inverse;
mod operators;
mod rotation;
mod user_fn_eval;
pub use super::env::Env;
use super::value::{index, map_branches, neg, to_quat, transpose};
pub use super::value::{kind_name, visit_scalars, AngleVal, ListAngle, Value};
use crate::exact::ctx::ExactError;
use crate::geom::{self, GeomError, Mat, Quat, Vec3};
use crate::scalar::Scalar;
pub use inverse::{Fixes, Inverse};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, ToPrimitive, Zero};
use std::collections::{BTreeMap, HashMap};

/// The value of an expression made of number literals with `+`, `-`, products, `/` and integer
/// powers, computed exactly while every part stays below 2¹⁰²⁴ (a power below 2⁴⁰⁹⁶); `None` for
/// anything else.
fn literal_rational(e: &Expr) -> Option<BigRational> {
    let small = |q: &BigRational| q.numer().bits() < 1024 && q.denom().bits() < 1024;
    let q = match &e.kind {
        ExprKind::Number(q) => q.clone(),
        ExprKind::Neg(x) => -literal_rational(x)?,
        ExprKind::Binary { op, lhs, rhs } => {
            let (a, b) = (literal_rational(lhs)?, literal_rational(rhs)?);
            match op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div if !b.is_zero() => a / b,
                _ => return None,
            }
        }
        ExprKind::Pow { base, exp } => {
            let b = literal_rational(base)?;
            let bits = b.numer().bits().max(b.denom().bits());
            if (b.is_zero() && *exp < 0) || bits.saturating_mul(exp.unsigned_abs()) > 4096 {
                return None;
            }
            let p = num_traits::pow::pow(b, exp.unsigned_abs() as usize);
            if *exp < 0 {
                p.recip()
            } else {
                p
            }
        }
        _ => return None,
    };
    small(&q).then_some(q)
}

/// The largest denominator a numeric scalar is recognised with where a rational is needed (the
/// factor of an angle, `(1/7)°`, an index): enough for every fraction a lecturer writes, small
/// enough that the candidates proposed by the `f64` value are few.
const RATIONAL_CONST_MAX_DEN: i64 = 1_000_000;

pub(super) mod error;
mod euler;
mod piecewise;
mod smooth;
pub(super) use error::err;
pub use error::{DomainError, ErrorKind, EvalError};
pub use euler::angle_text;
pub use piecewise::{expand as expand_piecewise, has_piecewise, is_piecewise};

/// Where values of symbols come from.
pub trait Domain {
    /// The scalar type.
    type S: Scalar;
    /// The value of a free scalar generator, such as `q_x` or `a`. `group` gives every
    /// component of the same declared symbol, in order, so they can be created together
    /// (asked only where they are created).
    fn component(
        &mut self,
        name: &str,
        group: &dyn Fn() -> Vec<String>,
    ) -> Result<Self::S, DomainError>;
    /// `(cos a, sin a)`.
    fn trig(&mut self, a: &AngleVal) -> Result<(Self::S, Self::S), DomainError>;
    /// An angle used as a plain real number.
    fn angle_scalar(&mut self, a: &AngleVal) -> Result<Self::S, DomainError>;
    /// A failure carried inside a scalar, if any.
    fn failure(&self, x: &Self::S) -> Option<ExactError>;
    /// Spherical interpolation: Shoemake's `q0 (q0* q1)^t`, or with `shortest` the
    /// shortest-arc variant that interpolates to `-q1` when `q0 · q1 < 0`.
    fn slerp(
        &mut self,
        q0: &Quat<Self::S>,
        q1: &Quat<Self::S>,
        t: &Self::S,
        shortest: bool,
    ) -> Result<Quat<Self::S>, DomainError>;
    /// Whether the robust extraction must split into its four branches (symbolic matrices).
    fn robust(&mut self, m: &Mat<Self::S>) -> Result<Value<Self::S>, GeomError> {
        geom::quat_from_matrix_robust(m).map(Value::Quat)
    }
    /// How this domain takes derivatives.
    fn diff_mode(&self) -> DiffMode {
        DiffMode::Unsupported
    }
    /// The exact derivative of `x` with respect to `var` ([`DiffMode::Exact`]).
    fn diff(&mut self, _x: &Self::S, _var: &DiffVar) -> Result<Self::S, DomainError> {
        Err(DomainError::Unsupported(
            "derivatives are not taken in this domain",
        ))
    }
    /// `x` with `var` replaced by `img`, after differentiation ([`DiffMode::Exact`]).
    fn subst_var(
        &mut self,
        _x: &Self::S,
        _var: &DiffVar,
        _img: &Value<Self::S>,
    ) -> Result<Self::S, DomainError> {
        Err(DomainError::Unsupported(
            "derivatives are not taken in this domain",
        ))
    }
    /// The value of a variable at the point ([`DiffMode::Numeric`]).
    fn var_value(&self, _var: &DiffVar) -> Option<f64> {
        None
    }
    /// Moves a variable to another value ([`DiffMode::Numeric`]).
    fn set_var_value(&mut self, _var: &DiffVar, _v: f64) {}
    /// The rank of a matrix, carrying the conditions under which it holds.
    fn rank(&mut self, _m: &Mat<Self::S>) -> Result<Self::S, DomainError> {
        Err(DomainError::Unsupported(
            "the rank is not computed in this domain",
        ))
    }
    /// The angle an inverse trigonometric function gives, from its cosine and sine
    /// (`cos² + sin² = 1`): an exact number of degrees, an angle of the statement in the
    /// principal range, or an angle known by the pair (`crate::exact::inverse`).
    fn inverse_angle(
        &mut self,
        _cos: &Self::S,
        _sin: &Self::S,
        _f: Inverse,
    ) -> Result<AngleVal, DomainError> {
        Err(DomainError::Unsupported(
            "inverse trigonometric functions are not evaluated in this domain",
        ))
    }
    /// Whether values are approximations (`f64`): a unit check then allows rounding.
    fn approximate(&self) -> bool {
        false
    }
}

/// A `let` name and the names blocked where it is evaluated.
type LetKey = (String, Vec<String>);

/// The evaluator of one expression in one domain.
pub struct Evaluator<'a, D: Domain> {
    env: &'a Env,
    dom: &'a mut D,
    blocked: Vec<String>,
    depth: usize,
    /// The values of the `let`s evaluated so far, keyed by the name and the names blocked
    /// where it was evaluated: a definition used twice (`let a1 = a0 a0`) is evaluated once,
    /// so a chain of doublings costs its length, not two to its length.
    lets_seen: HashMap<LetKey, Result<Value<D::S>, EvalError>>,
}

const MAX_DEPTH: usize = 64;

/// The largest exponent of a power, in absolute value. Powers are taken by repeated squaring,
/// so the work grows with the size of the result, which the statement's work and degree limits
/// bound.
pub const MAX_POWER: u64 = 10_000;

/// The largest number of binary digits of a numeric power with an exponent above 64.
const MAX_POWER_BITS: f64 = 4_194_304.0;

/// Whether two operators are of one precedence level (`+ -`, juxtaposition and `/`, `· ×`):
/// a left-associated run of them is a chain, evaluated as one level of nesting.
fn same_precedence(a: BinOp, b: BinOp) -> bool {
    use BinOp::*;
    matches!(
        (a, b),
        (Add | Sub, Add | Sub) | (Mul | Div, Mul | Div) | (Dot | Cross, Dot | Cross)
    )
}

pub(super) fn rat(n: i64) -> BigRational {
    BigRational::from_integer(BigInt::from(n))
}

impl<'a, D: Domain> Evaluator<'a, D> {
    /// An evaluator over `env` in domain `dom`.
    pub fn new(env: &'a Env, dom: &'a mut D) -> Self {
        Evaluator {
            env,
            dom,
            blocked: Vec::new(),
            depth: 0,
            lets_seen: HashMap::new(),
        }
    }

    fn scalar_checked(&self, x: D::S, span: Span) -> Result<D::S, EvalError> {
        match self.dom.failure(&x) {
            Some(e) => Err(DomainError::Exact(e).at(span)),
            None => Ok(x),
        }
    }

    fn check_value(&self, v: Value<D::S>, span: Span) -> Result<Value<D::S>, EvalError> {
        let mut first: Option<ExactError> = None;
        visit_scalars(&v, &mut |x| {
            if first.is_none() {
                first = self.dom.failure(x);
            }
        });
        match first {
            Some(e) => Err(DomainError::Exact(e).at(span)),
            None => Ok(v),
        }
    }

    /// Evaluates an expression.
    pub fn eval(&mut self, e: &Expr) -> Result<Value<D::S>, EvalError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            self.depth -= 1;
            return Err(err(e.span, ErrorKind::Type, "the expression nests too deeply: more than 64 levels of nested operations, calls and definitions (a chain such as `q1 q2 … qn` or `a + b + … + z` is one level)"));
        }
        let r = self.eval_inner(e).and_then(|v| self.check_value(v, e.span));
        self.depth -= 1;
        r
    }

    /// A binary operation and the left-associated chain of operations of its precedence below
    /// it (`q1 q2 … qn`, `a + b - c`): one level of nesting, however long the chain. The
    /// operands are evaluated one after another at the chain's depth, in the order and with
    /// the checks of the nested evaluation (each node's reading as a scaled angle first, each
    /// inner node's value checked at its span), so only real nesting (parentheses, calls,
    /// definitions) counts against [`MAX_DEPTH`] and the stack stays shallow.
    fn chain(&mut self, top: &Expr) -> Result<Value<D::S>, EvalError> {
        let mut nodes: Vec<&Expr> = Vec::new();
        let mut cur = top;
        let mut acc = loop {
            let ExprKind::Binary { op, lhs, rhs } = &cur.kind else {
                return Err(err(cur.span, ErrorKind::Type, "not an operation"));
            };
            if *op == BinOp::Mul {
                if let Some(v) = self.scaled_angle(lhs, rhs, cur.span)? {
                    break if std::ptr::eq(cur, top) {
                        v
                    } else {
                        self.check_value(v, cur.span)?
                    };
                }
            }
            nodes.push(cur);
            match &lhs.kind {
                ExprKind::Binary { op: inner, .. } if same_precedence(*inner, *op) => cur = lhs,
                _ => break self.eval(lhs)?,
            }
        };
        for node in nodes.into_iter().rev() {
            let ExprKind::Binary { op, lhs, rhs } = &node.kind else {
                continue;
            };
            let b = self.eval(rhs)?;
            acc = self.binary(*op, acc, b, node.span, lhs.span, rhs.span)?;
            if !std::ptr::eq(node, top) {
                acc = self.check_value(acc, node.span)?;
            }
        }
        Ok(acc)
    }

    fn as_scalar(&mut self, v: Value<D::S>, span: Span, what: &str) -> Result<D::S, EvalError> {
        match v {
            Value::Scalar(s) => Ok(s),
            Value::Angle(a) => self.dom.angle_scalar(&a).map_err(|e| e.at(span)),
            other => Err(err(
                span,
                ErrorKind::Type,
                format!(
                    "type error: {what} must be a scalar, not {}",
                    kind_name(&other)
                ),
            )),
        }
    }

    /// A declared scalar `t` (free: no substitution in force) times an angle `A`, in either
    /// order: the angle `t A`, each angle `θ` of `A` replaced by the angle `t·θ` and its
    /// multiple of π by `t·π` (see [`crate::exact::ctx::scaled_angle_name`]). `None` when
    /// the product is not of that form (it is then evaluated as a product of values).
    fn scaled_angle(
        &mut self,
        lhs: &Expr,
        rhs: &Expr,
        span: Span,
    ) -> Result<Option<Value<D::S>>, EvalError> {
        let free_scalar = |me: &Self, e: &Expr| {
            let is_free = |n: &str| {
                me.env.decls.get(n) == Some(&DeclKind::Scalar)
                    && !me.env.lets.contains_key(n)
                    && me.env.subst(n, &me.blocked).is_none()
            };
            crate::lang::angles::affine_in_scalar(e, &is_free)
        };
        let ((t, ka, kb), other) = match (free_scalar(self, lhs), free_scalar(self, rhs)) {
            (Some(t), None) => (t, rhs),
            (None, Some(t)) => (t, lhs),
            _ => return Ok(None),
        };
        // Only an expression that may be an angle is evaluated here (it is evaluated again as
        // a factor otherwise, which `let` memoisation keeps cheap).
        if crate::lang::angles::angle_coefficients(other, self.env, 0).is_none_or(|m| m.is_empty())
        {
            return Ok(None);
        }
        let v = self.eval(other)?;
        let Value::Angle(a) = v else {
            return Ok(None);
        };
        if a.terms
            .keys()
            .any(|k| crate::exact::ctx::split_scaled_angle(k).is_some())
        {
            return Ok(None);
        }
        // The scalar's own generator, so that derivatives and points see it.
        self.name(&t, span)?;
        // (ka + kb t) A = ka A + kb (t A).
        let mut terms = BTreeMap::new();
        for (n, c) in &a.terms {
            terms.insert(crate::exact::ctx::scaled_angle_name(&t, n), c * &kb);
        }
        if !a.pi.is_zero() {
            terms.insert(
                crate::exact::ctx::scaled_angle_name(&t, crate::exact::ctx::PI_NAME),
                &a.pi * &kb,
            );
        }
        let scaled = AngleVal {
            terms,
            pi: BigRational::zero(),
        };
        Ok(Some(Value::Angle(scaled.add(&a.scale(&ka)))))
    }

    fn as_angle(&mut self, v: Value<D::S>, span: Span, f: &str) -> Result<AngleVal, EvalError> {
        match v {
            Value::Angle(a) => Ok(a),
            Value::Scalar(s) if s.zero_status() == Some(true) => Ok(AngleVal::default()),
            Value::Scalar(_) => Err(err(
                span,
                ErrorKind::UnsupportedAngle,
                format!("{f} needs an angle: a rational combination of declared angles, degrees and π, or a declared scalar times one (t θ) (a plain number such as 1 is 1 radian, whose sine and cosine are not exact)"),
            )),
            other => Err(err(span, ErrorKind::Type, format!("type error: {f} needs an angle, not {}", kind_name(&other)))),
        }
    }

    fn rational_const(&self, v: &Value<D::S>) -> Option<BigRational> {
        // The f64 value only proposes candidates: the convergents of its continued fraction
        // (every rational with a small denominator close to it is one of them), each accepted
        // only when `compare` finds it exactly equal to the value.
        let Value::Scalar(s) = v else { return None };
        let f = s.to_f64();
        if !f.is_finite() || f.abs() > 1e12 {
            return None;
        }
        let (mut p0, mut q0, mut p1, mut q1) = (0i64, 1i64, 1i64, 0i64);
        let mut x = f;
        for _ in 0..40 {
            let a = x.floor();
            if a.abs() > 1e12 {
                break;
            }
            let a = a as i64;
            let (Some(p), Some(q)) = (
                a.checked_mul(p1).and_then(|t| t.checked_add(p0)),
                a.checked_mul(q1).and_then(|t| t.checked_add(q0)),
            ) else {
                break;
            };
            if q > RATIONAL_CONST_MAX_DEN {
                break;
            }
            if s.compare(&D::S::from_ratio(p, q)) == Some(std::cmp::Ordering::Equal) {
                return Some(BigRational::new(BigInt::from(p), BigInt::from(q)));
            }
            (p0, q0, p1, q1) = (p1, q1, p, q);
            let frac = x - a as f64;
            if frac <= 0.0 {
                break;
            }
            x = 1.0 / frac;
        }
        None
    }

    fn eval_inner(&mut self, e: &Expr) -> Result<Value<D::S>, EvalError> {
        let span = e.span;
        match &e.kind {
            ExprKind::Number(q) => Ok(Value::Scalar(D::S::from_rational(q))),
            ExprKind::Pi => Ok(Value::Angle(AngleVal {
                terms: BTreeMap::new(),
                pi: BigRational::one(),
            })),
            ExprKind::Unit(u) => {
                let (o, z) = (D::S::one, D::S::zero);
                Ok(Value::Quat(match u {
                    QuatUnit::I => Quat::new(o(), z(), z(), z()),
                    QuatUnit::J => Quat::new(z(), o(), z(), z()),
                    QuatUnit::K => Quat::new(z(), z(), o(), z()),
                }))
            }
            ExprKind::Name(n) => self.name(n, span),
            ExprKind::Neg(x) => {
                let v = self.eval(x)?;
                neg(v)
            }
            ExprKind::Binary { .. } => self.chain(e),
            ExprKind::Pow { base, exp } => {
                // |x|² is the squared norm, a polynomial, not the square of a square root.
                if *exp == 2 {
                    if let ExprKind::Norm { arg, .. } = &base.kind {
                        let v = self.eval(arg)?;
                        return self.norm2(v, arg.span).map(Value::Scalar);
                    }
                }
                let v = self.eval(base)?;
                self.pow(v, *exp, span)
            }
            ExprKind::Conj(x) => {
                let v = self.eval(x)?;
                self.conj(v, span)
            }
            ExprKind::Transpose(x) => {
                let v = self.eval(x)?;
                transpose(v, span)
            }
            ExprKind::Degrees(x) => {
                // A number written out (`0.1234567°`, `(10^20)°`, `(1/7)°`) is taken as written;
                // any other value must be recognised as a rational.
                if let Some(q) = literal_rational(x) {
                    return Ok(Value::Angle(AngleVal {
                        terms: BTreeMap::new(),
                        pi: q / rat(180),
                    }));
                }
                let v = self.eval(x)?;
                match self.rational_const(&v) {
                    Some(q) => Ok(Value::Angle(AngleVal {
                        terms: BTreeMap::new(),
                        pi: q / rat(180),
                    })),
                    None => Err(err(
                        span,
                        ErrorKind::Type,
                        "degrees apply to a number, as in `45°`",
                    )),
                }
            }
            ExprKind::Index { base, indices } => {
                let v = self.eval(base)?;
                let mut idx = Vec::new();
                for i in indices {
                    let iv = self.eval(i)?;
                    match self
                        .rational_const(&iv)
                        .and_then(|q| q.is_integer().then(|| q.to_integer()))
                        .and_then(|z| z.to_usize())
                    {
                        Some(k) => idx.push(k),
                        None => {
                            return Err(err(
                                i.span,
                                ErrorKind::Type,
                                "an index must be a positive integer",
                            ))
                        }
                    }
                }
                index(v, &idx, span)
            }
            ExprKind::Norm { arg, style } => {
                let _ = style == &NormStyle::Double;
                let v = self.eval(arg)?;
                let n2 = self.norm2(v, arg.span)?;
                Ok(Value::Scalar(self.scalar_checked(n2.sqrt(), span)?))
            }
            ExprKind::Call { func, args } => self.call(*func, args, span),
            ExprKind::Quat(parts) => {
                let mut c = Vec::new();
                for p in parts.iter() {
                    let v = self.eval(p)?;
                    c.push(self.as_scalar(v, p.span, "a quaternion component")?);
                }
                let mut it = c.into_iter();
                match (it.next(), it.next(), it.next(), it.next()) {
                    (Some(x), Some(y), Some(z), Some(w)) => Ok(Value::Quat(Quat::new(x, y, z, w))),
                    _ => Err(err(
                        span,
                        ErrorKind::Type,
                        "a quaternion has four components",
                    )),
                }
            }
            ExprKind::QuatParts { vector, scalar } => {
                let v = self.eval(vector)?;
                let w = self.eval(scalar)?;
                let v = match v {
                    Value::Vector(v) => v,
                    Value::Scalar(s) if s.zero_status() == Some(true) => Vec3::zero(),
                    other => {
                        return Err(err(
                            vector.span,
                            ErrorKind::Type,
                            format!(
                                "type error: the vector part of `(v, w)` must be a vector, not {}",
                                kind_name(&other)
                            ),
                        ))
                    }
                };
                let w = match w {
                    Value::Scalar(s) => s,
                    Value::Angle(a) => self.dom.angle_scalar(&a).map_err(|e| e.at(scalar.span))?,
                    other => {
                        return Err(err(
                            scalar.span,
                            ErrorKind::Type,
                            format!(
                                "type error: the scalar part of `(v, w)` must be a scalar, not {}",
                                kind_name(&other)
                            ),
                        ))
                    }
                };
                Ok(Value::Quat(Quat::from_parts(v, w)))
            }
            ExprKind::Vector(items) => {
                let mut vals = Vec::with_capacity(items.len());
                for p in items {
                    vals.push(self.eval(p)?);
                }
                if let Some(list) = self.angle_list(&vals, items, span)? {
                    return Ok(list);
                }
                let mut c = Vec::new();
                for (p, v) in items.iter().zip(vals) {
                    c.push(self.as_scalar(v, p.span, "a vector component")?);
                }
                if c.len() == 3 {
                    let mut it = c.into_iter();
                    if let (Some(x), Some(y), Some(z)) = (it.next(), it.next(), it.next()) {
                        return Ok(Value::Vector(Vec3::new(x, y, z)));
                    }
                    return Err(err(span, ErrorKind::Type, "internal: vector"));
                }
                let n = c.len();
                Mat::new(n, 1, c)
                    .map(Value::Matrix)
                    .map_err(|g| geom_err(g, span))
            }
            ExprKind::Matrix(rows) => {
                let mut out = Vec::new();
                for r in rows {
                    let mut row = Vec::new();
                    for x in r {
                        let v = self.eval(x)?;
                        row.push(self.as_scalar(v, x.span, "a matrix entry")?);
                    }
                    out.push(row);
                }
                Mat::from_rows(out)
                    .map(Value::Matrix)
                    .map_err(|g| geom_err(g, span))
            }
            ExprKind::Str(_) => Err(err(
                span,
                ErrorKind::Type,
                "a string is only the Euler sequence of `euler`, `euler_quat` and `to_euler`",
            )),
            ExprKind::Apply {
                name,
                args,
                expansion,
            } => self.apply(name, args, expansion.as_deref(), span),
            ExprKind::If { cond, then, els } => self.eval_if(cond, then, els),
        }
    }

    fn with_blocked<R>(&mut self, name: &str, f: impl FnOnce(&mut Self) -> R) -> R {
        self.blocked.push(name.to_string());
        let r = f(self);
        self.blocked.pop();
        r
    }

    fn subst_value(&mut self, name: &str, span: Span) -> Option<Result<Value<D::S>, EvalError>> {
        let env = self.env;
        let e = env.subst(name, &self.blocked)?;
        // Errors keep the span inside the substituted expression: that is the offending text.
        let _ = span;
        Some(self.with_blocked(name, |me| me.eval(e)))
    }

    /// Whether a substitution in force may replace `base` or one of its parts (`base_x`,
    /// `base_v`): some substitution's name begins with it.
    fn may_be_substituted(&self, base: &str) -> bool {
        self.env.substs.iter().any(|(n, _)| n.starts_with(base))
    }

    fn scalar_component(&mut self, base: &str, comp: &str, span: Span) -> Result<D::S, EvalError> {
        let mut full = String::with_capacity(base.len() + 1 + comp.len());
        full.push_str(base);
        full.push('_');
        full.push_str(comp);
        if self.may_be_substituted(base) {
            if let Some(v) = self.substituted_component(base, comp, &full, span)? {
                return Ok(v);
            }
        }
        let env = self.env;
        self.dom
            .component(&full, &|| env.components(base))
            .map_err(|e| e.at(span))
    }

    /// The component `full` (`base_comp`) where a substitution replaces it, its vector part
    /// or `base` itself.
    fn substituted_component(
        &mut self,
        base: &str,
        comp: &str,
        full: &str,
        span: Span,
    ) -> Result<Option<D::S>, EvalError> {
        if let Some(v) = self.subst_value(full, span) {
            return match v? {
                Value::Scalar(s) => Ok(Some(s)),
                other => Err(err(
                    span,
                    ErrorKind::Type,
                    format!(
                        "type error: `{full}` is a scalar, but it is replaced by {}",
                        kind_name(&other)
                    ),
                )),
            };
        }
        let kind = self.env.decls.get(base).copied();
        if kind == Some(DeclKind::Quaternion) && comp != "w" {
            let vname = format!("{base}_v");
            if let Some(v) = self.subst_value(&vname, span) {
                return match v? {
                    Value::Vector(v) => Ok(Some(match comp {
                        "x" => v.x,
                        "y" => v.y,
                        _ => v.z,
                    })),
                    other => Err(err(
                        span,
                        ErrorKind::Type,
                        format!(
                            "type error: `{vname}` is a vector, but it is replaced by {}",
                            kind_name(&other)
                        ),
                    )),
                };
            }
        }
        if let Some(v) = self.subst_value(base, span) {
            let v = v?;
            let got = match (&v, comp) {
                (Value::Quat(q), "x") => Some(q.x.clone()),
                (Value::Quat(q), "y") => Some(q.y.clone()),
                (Value::Quat(q), "z") => Some(q.z.clone()),
                (Value::Quat(q), "w") => Some(q.w.clone()),
                (Value::Vector(q), "x") => Some(q.x.clone()),
                (Value::Vector(q), "y") => Some(q.y.clone()),
                (Value::Vector(q), "z") => Some(q.z.clone()),
                _ => None,
            };
            return got.map(Some).ok_or_else(|| {
                err(
                    span,
                    ErrorKind::Type,
                    format!("type error: `{base}` is replaced by {}", kind_name(&v)),
                )
            });
        }
        Ok(None)
    }

    fn name(&mut self, n: &str, span: Span) -> Result<Value<D::S>, EvalError> {
        if let Some(f) = self.env.fns.get(n) {
            if !self.env.lets.contains_key(n) {
                return Err(err(
                    span,
                    ErrorKind::Type,
                    user_fn_eval::used_without_arguments(n, f),
                ));
            }
        }
        let env = self.env;
        if let Some(e) = env.lets.get(n) {
            if !self.blocked.iter().any(|b| b == n) {
                let key = (n.to_string(), self.blocked.clone());
                if let Some(v) = self.lets_seen.get(&key) {
                    return v.clone();
                }
                let v = self.with_blocked(n, |me| me.eval(e));
                self.lets_seen.insert(key, v.clone());
                return v;
            }
        }
        if self.env.decls.get(n) == Some(&DeclKind::Rotation) {
            return self.rotation(n, span);
        }
        if let Some(kind) = self.env.decls.get(n).copied() {
            if let Some(v) = self.subst_value(n, span) {
                let v = v?;
                let ok = matches!(
                    (kind, &v),
                    (DeclKind::Scalar, Value::Scalar(_))
                        | (DeclKind::Vector, Value::Vector(_))
                        | (
                            DeclKind::Quaternion,
                            Value::Quat(_) | Value::Scalar(_) | Value::Vector(_)
                        )
                        | (DeclKind::Angle, Value::Angle(_) | Value::Scalar(_))
                        | (DeclKind::Matrix, Value::Matrix(_))
                );
                if !ok {
                    return Err(err(
                        span,
                        ErrorKind::Type,
                        format!(
                            "type error: `{n}` is a {}, but it is replaced by {}",
                            kind.keyword(),
                            kind_name(&v)
                        ),
                    ));
                }
                return Ok(v);
            }
            return match kind {
                DeclKind::Scalar => {
                    let g = || vec![n.to_string()];
                    self.dom
                        .component(n, &g)
                        .map(Value::Scalar)
                        .map_err(|e| e.at(span))
                }
                DeclKind::Angle => Ok(Value::Angle(AngleVal {
                    terms: [(n.to_string(), BigRational::one())].into_iter().collect(),
                    pi: BigRational::zero(),
                })),
                DeclKind::Vector => {
                    let x = self.scalar_component(n, "x", span)?;
                    let y = self.scalar_component(n, "y", span)?;
                    let z = self.scalar_component(n, "z", span)?;
                    Ok(Value::Vector(Vec3::new(x, y, z)))
                }
                DeclKind::Quaternion => {
                    let v = self.vector_part(n, span)?;
                    let w = self.scalar_component(n, "w", span)?;
                    Ok(Value::Quat(Quat::from_parts(v, w)))
                }
                DeclKind::Rotation => self.rotation(n, span),
                DeclKind::Matrix => {
                    let mut rows = Vec::new();
                    for r in 1..=3 {
                        let mut row = Vec::new();
                        for c in 1..=3 {
                            row.push(self.scalar_component(n, &format!("{r}{c}"), span)?);
                        }
                        rows.push(row);
                    }
                    Mat::from_rows(rows)
                        .map(Value::Matrix)
                        .map_err(|g| geom_err(g, span))
                }
            };
        }
        // `I`, the 3×3 identity matrix, wherever no symbol or definition of that name exists.
        if n == "I" {
            return Mat::identity(3)
                .map(Value::Matrix)
                .map_err(|g| geom_err(g, span));
        }
        // A part of a declared symbol: `q_v`, `q_w`, `u_x`.
        if let Some((base, comp)) = n.rsplit_once('_') {
            match (self.env.decls.get(base).copied(), comp) {
                (Some(DeclKind::Quaternion), "v") => {
                    return self.vector_part(base, span).map(Value::Vector)
                }
                (Some(DeclKind::Quaternion), "x" | "y" | "z" | "w")
                | (Some(DeclKind::Vector), "x" | "y" | "z") => {
                    return self.scalar_component(base, comp, span).map(Value::Scalar)
                }
                _ => {}
            }
        }
        let known = self.env.known_names();
        let refs: Vec<&str> = known.iter().map(|s| s.as_str()).collect();
        let hint = match super::suggest_split(n, &refs) {
            Some(s) => format!("; write a product with a space: `{s}`"),
            None => {
                let mut lets: Vec<&str> = self.env.lets.keys().map(|s| s.as_str()).collect();
                // Functions are suggested as definitions are.
                lets.extend(self.env.fns.keys().map(|s| s.as_str()));
                lets.sort_unstable();
                super::suggest::undeclared_hint(n, &self.env.decls, &self.env.order, &lets)
            }
        };
        Err(err(
            span,
            ErrorKind::Undeclared,
            format!("undeclared name `{n}`{hint}"),
        ))
    }

    fn vector_part(&mut self, base: &str, span: Span) -> Result<Vec3<D::S>, EvalError> {
        if self.may_be_substituted(base) {
            let vname = format!("{base}_v");
            if let Some(v) = self.subst_value(&vname, span) {
                return match v? {
                    Value::Vector(v) => Ok(v),
                    Value::Scalar(s) if s.zero_status() == Some(true) => Ok(Vec3::zero()),
                    other => Err(err(
                        span,
                        ErrorKind::Type,
                        format!(
                            "type error: `{vname}` is a vector, but it is replaced by {}",
                            kind_name(&other)
                        ),
                    )),
                };
            }
        }
        let x = self.scalar_component(base, "x", span)?;
        let y = self.scalar_component(base, "y", span)?;
        let z = self.scalar_component(base, "z", span)?;
        Ok(Vec3::new(x, y, z))
    }
}

fn geom_err(g: GeomError, span: Span) -> EvalError {
    DomainError::Geom(g).at(span)
}
