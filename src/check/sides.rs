//! The two sides of a step as components: their flattened values with a shape for display,
//! bringing two values to one kind, and the outcome of comparing them. Every pass that
//! compares reads these; this file names no pass.

use crate::exact::ex::Ex;
use crate::exact::poly::Var;
use crate::geom::Quat;
use crate::lang::eval::{kind_name, Value};
use crate::scalar::Scalar;

/// The outcome of comparing two exact values.
pub(super) enum Outcome {
    Holds,
    Fails { signs: Vec<(Var, i64)> },
    SignAmbiguous,
}

/// A failing branch: its label, its sides and the sign assignment under which it fails.
pub(super) type Failing = (String, Sides, Vec<(Var, i64)>);

/// Both sides flattened to components, with their shape for display.
#[derive(Clone)]
pub(super) struct Sides {
    pub(super) lhs: Vec<Ex>,
    pub(super) rhs: Vec<Ex>,
    pub(super) shape: Shape,
}

impl Sides {
    /// The components of both sides, the left side's first.
    pub(super) fn values(&self) -> Vec<&Ex> {
        self.lhs.iter().chain(&self.rhs).collect()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Shape {
    Scalar,
    Vector,
    Quat,
    Matrix(usize, usize),
    /// A list of angles, flattened to the cosine and sine of each.
    Angles(usize),
}

pub(super) fn flatten<T: Scalar>(v: &Value<T>) -> Option<(Vec<T>, Shape)> {
    match v {
        Value::Scalar(s) => Some((vec![s.clone()], Shape::Scalar)),
        Value::Vector(v) => Some((vec![v.x.clone(), v.y.clone(), v.z.clone()], Shape::Vector)),
        Value::Quat(q) => Some((
            vec![q.x.clone(), q.y.clone(), q.z.clone(), q.w.clone()],
            Shape::Quat,
        )),
        Value::Matrix(m) => Some((m.entries().to_vec(), Shape::Matrix(m.rows(), m.cols()))),
        Value::Angles(l) => Some((
            l.iter()
                .flat_map(|a| [a.cos.clone(), a.sin.clone()])
                .collect(),
            Shape::Angles(l.len()),
        )),
        _ => None,
    }
}

/// Why two values cannot be the two sides of a relation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum AlignError {
    /// A side is an angle, which is exact only inside `sin`, `cos` and the rotations.
    Angle,
    /// A side is a value of this kind, which is no side of a relation.
    CannotCompare(String),
    /// The sides are of two kinds; `angles` when one of them is a list of angles.
    Kinds {
        /// The kind of the left side.
        lhs: String,
        /// The kind of the right side.
        rhs: String,
        /// Whether either side is a list of angles.
        angles: bool,
    },
}

impl std::fmt::Display for AlignError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AlignError::Angle => write!(f, "cannot compare angles as numbers: an angle is exact only inside `sin`, `cos` and `R_x`, `R_y`, `R_z`; compare the cosines and the sines of the two sides (`cos(A) = cos(B)` and `sin(A) = sin(B)`)"),
            AlignError::CannotCompare(kind) => write!(f, "cannot compare {kind}"),
            AlignError::Kinds { lhs, rhs, angles } => write!(
                f,
                "type error: the two sides are {lhs} and {rhs}{}",
                if *angles {
                    " (a bracket list is a list of angles when every entry is an angle and one of them is a constant such as `0°`; a list of declared angles only is a vector of numbers)"
                } else {
                    ""
                }
            ),
        }
    }
}

/// Brings two values to a common kind: a scalar or vector meeting a quaternion is embedded.
pub(super) fn align<T: Scalar>(
    a: Value<T>,
    b: Value<T>,
) -> Result<(Vec<T>, Vec<T>, Shape), AlignError> {
    let embed = |v: Value<T>| -> Value<T> {
        match v {
            Value::Scalar(s) => Value::Quat(Quat::from_scalar(s)),
            Value::Vector(x) => Value::Quat(Quat::from_vector(x)),
            o => o,
        }
    };
    let (a, b) = match (&a, &b) {
        (Value::Quat(_), Value::Scalar(_) | Value::Vector(_)) => (a, embed(b)),
        (Value::Scalar(_) | Value::Vector(_), Value::Quat(_)) => (embed(a), b),
        _ => (a, b),
    };
    let (x, sa) = flatten(&a).ok_or_else(|| cannot_compare(&a))?;
    let (y, sb) = flatten(&b).ok_or_else(|| cannot_compare(&b))?;
    if sa != sb {
        let angles = matches!(sa, Shape::Angles(_)) || matches!(sb, Shape::Angles(_));
        return Err(AlignError::Kinds {
            lhs: kind_name(&a),
            rhs: kind_name(&b),
            angles,
        });
    }
    Ok((x, y, sa))
}

/// Why a value cannot be one side of a relation.
fn cannot_compare<T: Scalar>(v: &Value<T>) -> AlignError {
    if matches!(v, Value::Angle(_)) {
        return AlignError::Angle;
    }
    AlignError::CannotCompare(kind_name(v))
}
