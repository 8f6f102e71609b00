//! The operators on values: `+`, `-`, products (Hamilton's, scalar multiples, matrix
//! products), division, conjugation, squared norms and integer powers, each distributed over
//! the branches of a case split.

use super::*;

/// Refuses a power of numbers whose exact value would have more than [`MAX_POWER_BITS`]
/// binary digits (one product of numbers cannot be interrupted by the time limit): `sizes` are
/// the exact sizes of the base's entries in binary digits ([`Scalar::size_bits`]: numerator
/// and denominator, so a huge numerator over a huge denominator counts; 0 for symbolic
/// entries, which the degree and work limits bound), `dim` bounds the growth a product of the
/// entries adds (the size of a matrix).
fn power_size(
    sizes: impl Iterator<Item = f64>,
    dim: u64,
    e: u64,
    span: Span,
) -> Result<(), EvalError> {
    if e <= 64 {
        return Ok(());
    }
    let bits = sizes.fold(0.0, f64::max);
    let bits = (bits + (dim as f64).log2()) * e as f64;
    if bits > MAX_POWER_BITS {
        return Err(err(
            span,
            ErrorKind::Arithmetic,
            format!("the value of this power is too large to write down exactly: numbers of more than {MAX_POWER_BITS} binary digits"),
        ));
    }
    Ok(())
}

impl<D: Domain> Evaluator<'_, D> {
    pub(super) fn norm2(&mut self, v: Value<D::S>, span: Span) -> Result<D::S, EvalError> {
        match v {
            Value::Scalar(s) => Ok(s.square()),
            Value::Vector(v) => Ok(v.norm2()),
            Value::Quat(q) => Ok(q.norm2()),
            Value::Angle(a) => {
                let s = self.dom.angle_scalar(&a).map_err(|e| e.at(span))?;
                Ok(s.square())
            }
            other => Err(err(
                span,
                ErrorKind::Type,
                format!(
                    "type error: the norm of {} is not defined",
                    kind_name(&other)
                ),
            )),
        }
    }

    pub(super) fn conj(&mut self, v: Value<D::S>, span: Span) -> Result<Value<D::S>, EvalError> {
        match v {
            Value::Quat(q) => Ok(Value::Quat(q.conj())),
            Value::Vector(v) => Ok(Value::Quat(Quat::from_vector(v).conj())),
            Value::Scalar(s) => Ok(Value::Scalar(s)),
            Value::Branches(bs) => map_branches(bs, |v| self.conj(v, span)),
            other => Err(err(span, ErrorKind::Type, format!("type error: the conjugate of {} is not defined (for a matrix, use `transpose`)", kind_name(&other)))),
        }
    }

    pub(super) fn pow(
        &mut self,
        v: Value<D::S>,
        n: i64,
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        if n.unsigned_abs() > MAX_POWER {
            return Err(err(
                span,
                ErrorKind::Arithmetic,
                format!("the exponent {n} is too large: powers are supported up to exponent {MAX_POWER} in absolute value"),
            ));
        }
        match v {
            Value::Scalar(s) => {
                // Repeated squaring: about 2 log₂ n products, so `R_z(1°)^360` and `q^100` cost
                // a few products; a symbolic blow-up (`(x + y)^1000`) ends at the degree or
                // work limit inside the value.
                let mut e = n.unsigned_abs();
                let s_is_symbolic = s.to_f64().is_nan();
                power_size(std::iter::once(s.size_bits()), 1, e, span)?;
                let mut acc = D::S::one();
                let mut sq = s;
                let in_time = || {
                    crate::budget::check_time()
                        .map_err(|x| err(span, ErrorKind::Arithmetic, x.to_string()))
                };
                if e <= 64 && s_is_symbolic {
                    // A symbolic base: one factor at a time, so that a blow-up is stopped by
                    // the limits between products of growing size instead of inside one
                    // product of two huge polynomials.
                    for _ in 0..e {
                        in_time()?;
                        acc = acc * sq.clone();
                    }
                    e = 0;
                }
                while e > 0 {
                    if e & 1 == 1 {
                        in_time()?;
                        acc = acc * sq.clone();
                    }
                    e >>= 1;
                    if e > 0 {
                        in_time()?;
                        sq = sq.clone() * sq;
                    }
                }
                if n < 0 {
                    acc = D::S::one().div(acc);
                }
                Ok(Value::Scalar(acc))
            }
            Value::Angle(a) => {
                let s = self.dom.angle_scalar(&a).map_err(|e| e.at(span))?;
                self.pow(Value::Scalar(s), n, span)
            }
            Value::Quat(q) => {
                let c = [&q.x, &q.y, &q.z, &q.w].map(|c| c.size_bits());
                power_size(c.into_iter(), 2, n.unsigned_abs(), span)?;
                Ok(Value::Quat(q.pow(n)))
            }
            Value::Vector(v) => self.pow(Value::Quat(Quat::from_vector(v)), n, span),
            Value::Matrix(m) => {
                let c = m.entries().iter().map(|c| c.size_bits());
                power_size(c, m.rows().max(1) as u64, n.unsigned_abs(), span)?;
                m.pow(n).map(Value::Matrix).map_err(|g| geom_err(g, span))
            }
            Value::Branches(bs) => map_branches(bs, |v| self.pow(v, n, span)),
            Value::Angles(_) => Err(err(
                span,
                ErrorKind::Type,
                "type error: a list of angles has no powers",
            )),
        }
    }

    pub(super) fn binary(
        &mut self,
        op: BinOp,
        a: Value<D::S>,
        b: Value<D::S>,
        span: Span,
        ls: Span,
        rs: Span,
    ) -> Result<Value<D::S>, EvalError> {
        if let Value::Branches(bs) = a {
            return map_branches(bs, |x| self.binary(op, x, b.clone(), span, ls, rs));
        }
        if let Value::Branches(bs) = b {
            return map_branches(bs, |y| self.binary(op, a.clone(), y, span, ls, rs));
        }
        match op {
            BinOp::Add | BinOp::Sub => self.add_sub(op == BinOp::Sub, a, b, span),
            BinOp::Mul => self.mul(a, b, span, ls, rs),
            BinOp::Div => self.div(a, b, span, rs),
            BinOp::Dot => match (a, b) {
                (Value::Vector(x), Value::Vector(y)) => Ok(Value::Scalar(x.dot(&y))),
                (Value::Quat(x), Value::Quat(y)) => Ok(Value::Scalar(x.dot(&y))),
                (x, y) => Err(err(
                    span,
                    ErrorKind::Type,
                    format!(
                        "type error: the dot product needs two vectors, not {} and {}",
                        kind_name(&x),
                        kind_name(&y)
                    ),
                )),
            },
            BinOp::Cross => match (a, b) {
                (Value::Vector(x), Value::Vector(y)) => Ok(Value::Vector(x.cross(&y))),
                (x, y) => Err(err(
                    span,
                    ErrorKind::Type,
                    format!(
                        "type error: the cross product needs two vectors, not {} and {}",
                        kind_name(&x),
                        kind_name(&y)
                    ),
                )),
            },
        }
    }

    pub(super) fn add_sub(
        &mut self,
        sub: bool,
        a: Value<D::S>,
        b: Value<D::S>,
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let b = if sub { neg(b)? } else { b };
        match (a, b) {
            (Value::Angle(x), Value::Angle(y)) => Ok(Value::Angle(x.add(&y))),
            (Value::Angle(x), Value::Scalar(s)) | (Value::Scalar(s), Value::Angle(x)) => {
                if s.zero_status() == Some(true) {
                    return Ok(Value::Angle(x));
                }
                let xs = self.dom.angle_scalar(&x).map_err(|e| e.at(span))?;
                Ok(Value::Scalar(xs + s))
            }
            (Value::Angle(x), other) | (other, Value::Angle(x)) => {
                let xs = self.dom.angle_scalar(&x).map_err(|e| e.at(span))?;
                self.add_sub(false, Value::Scalar(xs), other, span)
            }
            (Value::Scalar(x), Value::Scalar(y)) => Ok(Value::Scalar(x + y)),
            (Value::Vector(x), Value::Vector(y)) => Ok(Value::Vector(x + y)),
            (Value::Matrix(x), Value::Matrix(y)) => {
                x.add(&y).map(Value::Matrix).map_err(|g| geom_err(g, span))
            }
            (
                x @ (Value::Quat(_) | Value::Scalar(_) | Value::Vector(_)),
                y @ (Value::Quat(_) | Value::Scalar(_) | Value::Vector(_)),
            ) => {
                // Mixed with a quaternion, a scalar is (0, s) and a vector is (v, 0).
                let has_quat = matches!(x, Value::Quat(_)) || matches!(y, Value::Quat(_));
                if !has_quat {
                    return Err(err(
                        span,
                        ErrorKind::Type,
                        format!(
                            "type error: cannot add {} and {}",
                            kind_name(&x),
                            kind_name(&y)
                        ),
                    ));
                }
                match (to_quat(x), to_quat(y)) {
                    (Some(p), Some(q)) => Ok(Value::Quat(p + q)),
                    _ => Err(err(span, ErrorKind::Type, "type error: cannot add these")),
                }
            }
            (x, y) => Err(err(
                span,
                ErrorKind::Type,
                format!(
                    "type error: cannot add {} and {}",
                    kind_name(&x),
                    kind_name(&y)
                ),
            )),
        }
    }

    pub(super) fn mul(
        &mut self,
        a: Value<D::S>,
        b: Value<D::S>,
        span: Span,
        ls: Span,
        rs: Span,
    ) -> Result<Value<D::S>, EvalError> {
        match (a, b) {
            (Value::Angle(x), Value::Angle(y)) => {
                let xs = self.dom.angle_scalar(&x).map_err(|e| e.at(ls))?;
                let ys = self.dom.angle_scalar(&y).map_err(|e| e.at(rs))?;
                Ok(Value::Scalar(xs * ys))
            }
            (Value::Angle(x), Value::Scalar(s)) | (Value::Scalar(s), Value::Angle(x)) => {
                if let Some(k) = self.rational_const(&Value::Scalar(s.clone())) {
                    return Ok(Value::Angle(x.scale(&k)));
                }
                let xs = self.dom.angle_scalar(&x).map_err(|e| e.at(span))?;
                Ok(Value::Scalar(xs * s))
            }
            (Value::Angle(x), other) => {
                let xs = self.dom.angle_scalar(&x).map_err(|e| e.at(ls))?;
                self.mul(Value::Scalar(xs), other, span, ls, rs)
            }
            (other, Value::Angle(x)) => {
                let xs = self.dom.angle_scalar(&x).map_err(|e| e.at(rs))?;
                self.mul(other, Value::Scalar(xs), span, ls, rs)
            }
            (Value::Scalar(x), Value::Scalar(y)) => Ok(Value::Scalar(x * y)),
            (Value::Scalar(s), Value::Vector(v)) | (Value::Vector(v), Value::Scalar(s)) => {
                Ok(Value::Vector(v.scale(&s)))
            }
            (Value::Scalar(s), Value::Quat(q)) | (Value::Quat(q), Value::Scalar(s)) => {
                Ok(Value::Quat(q.scale(&s)))
            }
            (Value::Scalar(s), Value::Matrix(m)) | (Value::Matrix(m), Value::Scalar(s)) => {
                Ok(Value::Matrix(m.scale(&s)))
            }
            (Value::Matrix(m), Value::Vector(v)) => {
                if m.cols() == 3 && m.rows() == 3 {
                    m.mul_vec3(&v)
                        .map(Value::Vector)
                        .map_err(|g| geom_err(g, span))
                } else {
                    m.mul(&Mat::column(&v))
                        .map(Value::Matrix)
                        .map_err(|g| geom_err(g, span))
                }
            }
            (Value::Matrix(x), Value::Matrix(y)) => {
                let r = x.mul(&y).map_err(|g| geom_err(g, span))?;
                Ok(Value::Matrix(r))
            }
            (x @ (Value::Quat(_) | Value::Vector(_)), y @ (Value::Quat(_) | Value::Vector(_))) => {
                match (to_quat(x), to_quat(y)) {
                    (Some(p), Some(q)) => Ok(Value::Quat(p * q)),
                    _ => Err(err(
                        span,
                        ErrorKind::Type,
                        "type error: cannot multiply these",
                    )),
                }
            }
            (x, y) => Err(err(
                span,
                ErrorKind::Type,
                format!(
                    "type error: cannot multiply {} by {}",
                    kind_name(&x),
                    kind_name(&y)
                ),
            )),
        }
    }

    pub(super) fn div(
        &mut self,
        a: Value<D::S>,
        b: Value<D::S>,
        span: Span,
        rs: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let d = match b {
            Value::Scalar(s) => s,
            Value::Angle(x) => {
                if let Value::Angle(y) = &a {
                    // θ/θ and similar: as plain numbers.
                    let ys = self.dom.angle_scalar(y).map_err(|e| e.at(span))?;
                    let xs = self.dom.angle_scalar(&x).map_err(|e| e.at(span))?;
                    return Ok(Value::Scalar(self.scalar_checked(ys.div(xs), span)?));
                }
                self.dom.angle_scalar(&x).map_err(|e| e.at(rs))?
            }
            other => {
                return Err(err(
                    rs,
                    ErrorKind::Type,
                    format!(
                        "type error: division is by a scalar only, not by {}",
                        kind_name(&other)
                    ),
                ))
            }
        };
        if d.zero_status() == Some(true) {
            return Err(err(rs, ErrorKind::Arithmetic, "division by zero"));
        }
        match a {
            Value::Angle(x) => {
                if let Some(k) = self.rational_const(&Value::Scalar(d.clone())) {
                    if !k.is_zero() {
                        return Ok(Value::Angle(x.scale(&k.recip())));
                    }
                }
                let xs = self.dom.angle_scalar(&x).map_err(|e| e.at(span))?;
                Ok(Value::Scalar(xs.div(d)))
            }
            Value::Scalar(x) => Ok(Value::Scalar(x.div(d))),
            Value::Vector(v) => Ok(Value::Vector(v.map(|x| x.clone().div(d.clone())))),
            Value::Quat(q) => Ok(Value::Quat(q.map(|x| x.clone().div(d.clone())))),
            Value::Matrix(m) => Ok(Value::Matrix(m.map(|x| x.clone().div(d.clone())))),
            Value::Branches(bs) => {
                map_branches(bs, |v| self.div(v, Value::Scalar(d.clone()), span, rs))
            }
            Value::Angles(_) => Err(err(
                span,
                ErrorKind::Type,
                "type error: a list of angles cannot be divided",
            )),
        }
    }
}
