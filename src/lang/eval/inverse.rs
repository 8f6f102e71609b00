//! The inverse trigonometric functions `atan2`, `asin`, `acos`, `atan` and the quaternion
//! `exp` and `log`, over any domain: each inverse function forms the cosine and sine of its
//! angle from its arguments (`atan2(y, x)`: `x/√(x² + y²)`, `y/√(x² + y²)`; `acos(x)`: `x`,
//! `√(1 - x²)`; …), checks the domain where the arguments are numbers, and hands the pair to
//! [`Domain::inverse_angle`], which finds the angle: an exact number of degrees, an angle of the
//! statement moved into the principal range, or an angle known by its cosine and sine
//! (`crate::exact::inverse` names them). `exp` takes the forms it is exact for from the syntax:
//! `φ u` (an angle used as a number times a unit vector), `log(q)`, and zero; `log` is
//! `acos(w) v/sin(acos w)` for a unit quaternion `(v, w)`.

use super::{err, kind_name, Domain, ErrorKind, EvalError, Evaluator, Value};
use crate::exact::inverse::Rule;
use crate::geom::{Quat, Vec3};
use crate::lang::ast::{BinOp, Expr, ExprKind, Func};
use crate::lang::diag::Span;
use crate::scalar::Scalar;
use std::cmp::Ordering;

/// An inverse trigonometric function: its principal range and what its argument fixes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Inverse {
    /// `atan2(y, x)`: both the cosine and the sine.
    Atan2,
    /// `asin(x)`: the sine (the cosine is `√(1 - x²) ≥ 0`).
    Asin,
    /// `acos(x)`: the cosine (the sine is `√(1 - x²) ≥ 0`).
    Acos,
    /// `atan(x)`: both (the cosine is `1/√(1 + x²) > 0`).
    Atan,
}

/// What an inverse function's argument fixes of its angle, so the angle of the statement it
/// is compared with must share it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fixes {
    /// The cosine and the sine.
    Both,
    /// The cosine.
    Cos,
    /// The sine.
    Sin,
}

impl Inverse {
    /// The principal value rule.
    pub fn rule(self) -> Rule {
        match self {
            Inverse::Atan2 | Inverse::Atan => Rule::Atan2,
            Inverse::Asin => Rule::Asin,
            Inverse::Acos => Rule::Acos,
        }
    }

    /// What the argument fixes.
    pub fn fixes(self) -> Fixes {
        match self {
            Inverse::Atan2 | Inverse::Atan => Fixes::Both,
            Inverse::Asin => Fixes::Sin,
            Inverse::Acos => Fixes::Cos,
        }
    }

    /// The function's name.
    pub fn name(self) -> &'static str {
        match self {
            Inverse::Atan2 => "atan2",
            Inverse::Asin => "asin",
            Inverse::Acos => "acos",
            Inverse::Atan => "atan",
        }
    }
}

/// What `exp` is exact for, for its error.
const EXP_FORMS: &str = "`exp` is evaluated exactly for a pure quaternion `φ u`, an angle φ used as a number (in radians, such as `(θ/2)` or `30°`) times a unit vector u (`exp((θ/2) u) = axis_angle(u, θ)`), for `exp(log(q))` with q a unit quaternion, and for 0";

impl<D: Domain> Evaluator<'_, D> {
    /// `atan2`, `asin`, `acos`, `atan` of checked scalar arguments.
    pub(super) fn inverse_trig(
        &mut self,
        f: Func,
        args: &[D::S],
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let one = D::S::one;
        let (which, cos, sin) = match (f, args) {
            (Func::Atan2, [y, x]) => {
                // In f64 a point decides nothing: atan2(0, 0) is 0 there, as in libm.
                if x.zero_status() == Some(true)
                    && y.zero_status() == Some(true)
                    && !self.dom.approximate()
                {
                    return Err(err(
                        span,
                        ErrorKind::Arithmetic,
                        "atan2(0, 0) is not defined: the point (0, 0) has no direction",
                    ));
                }
                let r = (x.square() + y.square()).sqrt();
                let r = self.scalar_checked(r, span)?;
                (Inverse::Atan2, x.clone().div(r.clone()), y.clone().div(r))
            }
            (Func::Asin | Func::Acos, [x]) => {
                let name = if f == Func::Asin { "asin" } else { "acos" };
                let outside = match (x.compare(&one()), x.compare(&-one())) {
                    (Some(Ordering::Greater), _) => Some("greater than 1"),
                    (_, Some(Ordering::Less)) => Some("less than -1"),
                    _ => None,
                };
                if let Some(why) = outside {
                    return Err(err(
                        span,
                        ErrorKind::Arithmetic,
                        format!("{name} is defined for arguments from -1 to 1, and this argument is {why}"),
                    ));
                }
                let root = self.scalar_checked((one() - x.square()).sqrt(), span)?;
                if f == Func::Asin {
                    (Inverse::Asin, root, x.clone())
                } else {
                    (Inverse::Acos, x.clone(), root)
                }
            }
            (Func::Atan, [x]) => {
                let r = self.scalar_checked((one() + x.square()).sqrt(), span)?;
                (Inverse::Atan, one().div(r.clone()), x.clone().div(r))
            }
            _ => {
                return Err(err(
                    span,
                    ErrorKind::Type,
                    format!("`{}` is not an inverse trigonometric function", f.name()),
                ))
            }
        };
        let cos = self.scalar_checked(cos, span)?;
        let sin = self.scalar_checked(sin, span)?;
        let a = self
            .dom
            .inverse_angle(&cos, &sin, which)
            .map_err(|e| e.at(span))?;
        Ok(Value::Angle(a))
    }

    /// Whether `x` is 1 in this domain (exactly, or for `f64` up to rounding).
    fn is_one(&self, x: &D::S) -> bool {
        let d = x.clone() - D::S::one();
        d.zero_status() == Some(true) || (self.dom.approximate() && d.to_f64().abs() < 1e-9)
    }

    /// `log(q)` of a unit quaternion: `0` at `q = 1`, an error at `q = -1`, else
    /// `φ v/sin φ` with `φ = acos(w)` (`sin φ = |v|`).
    pub(super) fn quat_log(
        &mut self,
        q: &Quat<D::S>,
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let (v, phi, sin) = self.log_parts(q, span)?;
        let Some(phi) = phi else {
            return Ok(Value::Quat(Quat::new(
                D::S::zero(),
                D::S::zero(),
                D::S::zero(),
                D::S::zero(),
            )));
        };
        let x = self.dom.angle_scalar(&phi).map_err(|e| e.at(span))?;
        let k = self.scalar_checked(x.div(sin), span)?;
        Ok(Value::Quat(Quat::from_vector(v.scale(&k))))
    }

    /// The vector part `v` of a unit quaternion, the angle `φ = acos(w)` (`None` at `q = 1`)
    /// and `sin φ`.
    #[allow(clippy::type_complexity)]
    fn log_parts(
        &mut self,
        q: &Quat<D::S>,
        span: Span,
    ) -> Result<(Vec3<D::S>, Option<super::AngleVal>, D::S), EvalError> {
        let n2 = q.norm2();
        if !self.is_one(&n2) {
            return Err(err(
                span,
                ErrorKind::Arithmetic,
                "log is the logarithm of a unit quaternion, and this quaternion is not known to be unit (|q|² = 1 does not hold identically; state `assume |q| = 1`, or write it as `axis_angle(u, θ)` with a unit u)",
            ));
        }
        let v = Vec3::new(q.x.clone(), q.y.clone(), q.z.clone());
        let v2 = v.norm2();
        if v2.zero_status() == Some(true) {
            if q.w.compare(&D::S::zero()) == Some(Ordering::Less) {
                return Err(err(
                    span,
                    ErrorKind::Arithmetic,
                    "log(-1) is not defined: -1 is the half turn about every axis, so its logarithm has no direction",
                ));
            }
            return Ok((v, None, D::S::zero()));
        }
        let root = self.scalar_checked(v2.sqrt(), span)?;
        let phi = self
            .dom
            .inverse_angle(&q.w, &root, Inverse::Acos)
            .map_err(|e| e.at(span))?;
        let (_, sin) = self.dom.trig(&phi).map_err(|e| e.at(span))?;
        let sin = self.scalar_checked(sin, span)?;
        if sin.zero_status() == Some(true) {
            return Err(err(
                span,
                ErrorKind::Arithmetic,
                "log(-1) is not defined: -1 is the half turn about every axis, so its logarithm has no direction",
            ));
        }
        Ok((v, Some(phi), sin))
    }

    /// `exp` of the forms it is exact for, read from the syntax of its argument.
    pub(super) fn quat_exp(&mut self, arg: &Expr, span: Span) -> Result<Value<D::S>, EvalError> {
        // exp(log(q)) = cos φ + sin φ (v/sin φ) with φ = acos(w): q, where log(q) is defined.
        if let ExprKind::Call {
            func: Func::Log,
            args,
        } = &arg.kind
        {
            if let [inner] = &args[..] {
                let v = self.eval(inner)?;
                let q = match v {
                    Value::Quat(q) => q,
                    Value::Vector(v) => Quat::from_vector(v),
                    Value::Scalar(s) => Quat::from_scalar(s),
                    other => {
                        return Err(err(
                            inner.span,
                            ErrorKind::Type,
                            format!(
                                "type error: `log` needs a quaternion, not {}",
                                kind_name(&other)
                            ),
                        ))
                    }
                };
                let (v, phi, sin) = self.log_parts(&q, arg.span)?;
                let Some(phi) = phi else {
                    return Ok(Value::Quat(Quat::from_scalar(D::S::one())));
                };
                let (c, s) = self.dom.trig(&phi).map_err(|e| e.at(arg.span))?;
                let axis = v.map(|x| x.clone().div(sin.clone()));
                let out = Quat::from_vector(axis.scale(&s)) + Quat::from_scalar(c);
                return self.check_value(Value::Quat(out), span);
            }
        }
        // φ u, in either order.
        if let ExprKind::Binary {
            op: BinOp::Mul,
            lhs,
            rhs,
        } = &arg.kind
        {
            let (a, b) = (self.eval(lhs)?, self.eval(rhs)?);
            let (angle, u, uspan) = match (a, b) {
                (Value::Angle(x), Value::Vector(u)) => (x, u, rhs.span),
                (Value::Vector(u), Value::Angle(x)) => (x, u, lhs.span),
                _ => return Err(err(arg.span, ErrorKind::Type, EXP_FORMS)),
            };
            if !self.is_one(&u.norm2()) {
                return Err(err(
                    uspan,
                    ErrorKind::Arithmetic,
                    "exp(φ u) is evaluated for a unit vector u, and |u|² = 1 does not hold identically here (state `assume |u| = 1`)",
                ));
            }
            let (c, s) = self.dom.trig(&angle).map_err(|e| e.at(arg.span))?;
            let out = Quat::from_vector(u.scale(&s)) + Quat::from_scalar(c);
            return self.check_value(Value::Quat(out), span);
        }
        let v = self.eval(arg)?;
        let zero = match &v {
            Value::Scalar(s) => s.zero_status() == Some(true),
            Value::Vector(u) => u.norm2().zero_status() == Some(true),
            Value::Quat(q) => q.norm2().zero_status() == Some(true),
            _ => false,
        };
        if zero {
            return Ok(Value::Quat(Quat::from_scalar(D::S::one())));
        }
        Err(err(arg.span, ErrorKind::Type, EXP_FORMS))
    }
}
