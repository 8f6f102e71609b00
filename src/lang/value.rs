//! The value model of the language: scalars, vectors, quaternions, matrices, symbolic angles
//! and case splits, over any scalar type, and the structural operations on them (negation,
//! transposition, indexing, mapping over branches).

use super::diag::Span;
use super::eval::error::{err, ErrorKind, EvalError};
use crate::geom::{Mat, Quat, Vec3};
use crate::scalar::Scalar;
use num_rational::BigRational;
use num_traits::{One, Zero};
use std::collections::BTreeMap;

/// A value of the language.
#[derive(Clone, Debug)]
pub enum Value<T> {
    /// A real scalar.
    Scalar(T),
    /// A 3-vector.
    Vector(Vec3<T>),
    /// A quaternion.
    Quat(Quat<T>),
    /// An m×n matrix.
    Matrix(Mat<T>),
    /// An angle: a rational combination of declared angles and π, kept symbolic so that its
    /// sine and cosine are exact.
    Angle(AngleVal),
    /// The branches of a case split (the robust extraction on a symbolic matrix), each with a
    /// label; a relation holds when it holds on every branch.
    Branches(Vec<(String, Value<T>)>),
    /// A list of angles, each by its cosine and sine: the value of `to_euler`, or a bracket
    /// list of angles such as `[60°, 30°, 45°]`. Two lists are equal when their cosines and
    /// sines are.
    Angles(Vec<ListAngle<T>>),
}

/// One angle of an angle list: its cosine and sine, and the exact number of degrees when it is
/// recognised (for display only; angles compare by cosine and sine).
#[derive(Clone, Debug)]
pub struct ListAngle<T> {
    /// `cos θ`.
    pub cos: T,
    /// `sin θ`.
    pub sin: T,
    /// `θ` in degrees, when known exactly.
    pub degrees: Option<BigRational>,
}

/// `Σ cᵢ θᵢ + r π`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct AngleVal {
    /// The coefficient of each declared angle.
    pub terms: BTreeMap<String, BigRational>,
    /// The multiple of π.
    pub pi: BigRational,
}

impl AngleVal {
    pub(super) fn scale(&self, k: &BigRational) -> AngleVal {
        AngleVal {
            terms: self
                .terms
                .iter()
                .map(|(n, c)| (n.clone(), c * k))
                .filter(|(_, c)| !c.is_zero())
                .collect(),
            pi: &self.pi * k,
        }
    }

    pub(super) fn add(&self, o: &AngleVal) -> AngleVal {
        let mut terms = self.terms.clone();
        for (n, c) in &o.terms {
            let e = terms.entry(n.clone()).or_insert_with(BigRational::zero);
            *e += c;
        }
        terms.retain(|_, c| !c.is_zero());
        AngleVal {
            terms,
            pi: &self.pi + &o.pi,
        }
    }

    /// Whether the angle is a constant multiple of π.
    pub fn is_constant(&self) -> bool {
        self.terms.is_empty()
    }
}

/// The kind of a value, for messages.
pub fn kind_name<T>(v: &Value<T>) -> String {
    match v {
        Value::Scalar(_) => "a scalar".into(),
        Value::Vector(_) => "a vector".into(),
        Value::Quat(_) => "a quaternion".into(),
        Value::Matrix(m) => format!("a {}×{} matrix", m.rows(), m.cols()),
        Value::Angle(_) => "an angle".into(),
        Value::Branches(_) => "a case split".into(),
        Value::Angles(a) => format!("a list of {} angles", a.len()),
    }
}

/// Calls `f` on every scalar inside a value.
pub fn visit_scalars<T>(v: &Value<T>, f: &mut dyn FnMut(&T)) {
    match v {
        Value::Scalar(s) => f(s),
        Value::Vector(v) => {
            f(&v.x);
            f(&v.y);
            f(&v.z);
        }
        Value::Quat(q) => {
            f(&q.x);
            f(&q.y);
            f(&q.z);
            f(&q.w);
        }
        Value::Matrix(m) => m.entries().iter().for_each(f),
        Value::Angle(_) => {}
        Value::Branches(bs) => bs.iter().for_each(|(_, v)| visit_scalars(v, f)),
        Value::Angles(a) => a.iter().for_each(|x| {
            f(&x.cos);
            f(&x.sin);
        }),
    }
}

pub(super) fn map_branches<T, F>(
    bs: Vec<(String, Value<T>)>,
    mut f: F,
) -> Result<Value<T>, EvalError>
where
    F: FnMut(Value<T>) -> Result<Value<T>, EvalError>,
{
    let mut out = Vec::new();
    for (l, v) in bs {
        out.push((l, f(v)?));
    }
    Ok(Value::Branches(out))
}

pub(super) fn to_quat<T: Scalar>(v: Value<T>) -> Option<Quat<T>> {
    match v {
        Value::Quat(q) => Some(q),
        Value::Scalar(s) => Some(Quat::from_scalar(s)),
        Value::Vector(v) => Some(Quat::from_vector(v)),
        _ => None,
    }
}

pub(super) fn neg<T: Scalar>(v: Value<T>) -> Result<Value<T>, EvalError> {
    Ok(match v {
        Value::Scalar(s) => Value::Scalar(-s),
        Value::Vector(v) => Value::Vector(-v),
        Value::Quat(q) => Value::Quat(-q),
        Value::Matrix(m) => Value::Matrix(m.neg()),
        Value::Angle(a) => Value::Angle(a.scale(&-BigRational::one())),
        Value::Branches(bs) => return map_branches(bs, neg),
        Value::Angles(l) => Value::Angles(
            l.into_iter()
                .map(|a| ListAngle {
                    cos: a.cos,
                    sin: -a.sin,
                    degrees: a.degrees.map(|d| -d),
                })
                .collect(),
        ),
    })
}

pub(super) fn transpose<T: Scalar>(v: Value<T>, span: Span) -> Result<Value<T>, EvalError> {
    match v {
        Value::Matrix(m) => Ok(Value::Matrix(m.transpose())),
        Value::Scalar(s) => Ok(Value::Scalar(s)),
        Value::Branches(bs) => map_branches(bs, |v| transpose(v, span)),
        Value::Vector(_) => Err(err(
            span,
            ErrorKind::Type,
            "type error: the transpose of a vector is not defined (a vector is not a matrix); write `outer(u, v)` for u vᵀ and `u · v` for uᵀ v",
        )),
        other => Err(err(
            span,
            ErrorKind::Type,
            format!(
                "type error: the transpose of {} is not defined",
                kind_name(&other)
            ),
        )),
    }
}

pub(super) fn index<T: Scalar>(
    v: Value<T>,
    idx: &[usize],
    span: Span,
) -> Result<Value<T>, EvalError> {
    let bad = |what: String| err(span, ErrorKind::Type, what);
    match (v, idx) {
        (Value::Matrix(m), [r, c]) => m.get(*r, *c).cloned().map(Value::Scalar).ok_or_else(|| {
            bad(format!(
                "index [{r}, {c}] is outside a {}×{} matrix",
                m.rows(),
                m.cols()
            ))
        }),
        (Value::Matrix(m), [r]) if m.cols() == 1 => m
            .get(*r, 1)
            .cloned()
            .map(Value::Scalar)
            .ok_or_else(|| bad(format!("index [{r}] is outside the column"))),
        (Value::Vector(v), [i]) => match i {
            1 => Ok(Value::Scalar(v.x)),
            2 => Ok(Value::Scalar(v.y)),
            3 => Ok(Value::Scalar(v.z)),
            _ => Err(bad(format!("index [{i}] is outside a 3-vector"))),
        },
        (other, _) => Err(bad(format!(
            "type error: cannot index {} this way",
            kind_name(&other)
        ))),
    }
}
