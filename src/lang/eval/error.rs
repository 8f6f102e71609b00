//! The evaluator's errors: an [`EvalError`] at a place in the source with its [`ErrorKind`],
//! and the typed [`DomainError`] of a [`Domain`](super::Domain), so the evaluator can tell an
//! exact limit from an angle outside the exact fields; every domain error's kind maps onto an
//! [`ErrorKind`].

use crate::exact::ctx::ExactError;
use crate::geom::GeomError;
use crate::lang::diag::Span;
use std::fmt;

/// An evaluation error at a place in the source.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalError {
    /// Where.
    pub span: Span,
    /// What (lowercase, no final period).
    pub message: crate::lang::diag::Message,
    /// What kind of failure.
    pub kind: ErrorKind,
}

/// The kinds of evaluation failure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// A type error: kinds that do not fit.
    Type,
    /// An undeclared name.
    Undeclared,
    /// An angle whose sine and cosine are not exact.
    UnsupportedAngle,
    /// A case an operation does not cover (the lecture's extraction on a half turn).
    SideCondition,
    /// An exact-arithmetic failure (division by zero, a limit).
    Arithmetic,
    /// The deterministic work limit of the exact engine: a step that reaches it within a
    /// small first budget is tried again at rational points and with the full budget.
    WorkLimit,
    /// A failure for want of the cyclotomic field `ℚ(cos 2π/N)` of this order, which could not
    /// be adjoined where the need arose: the checker checks the statement again with it.
    NeedsField(u64),
}

pub(in crate::lang) fn err(
    span: Span,
    kind: ErrorKind,
    message: impl Into<crate::lang::diag::Message>,
) -> EvalError {
    EvalError {
        span,
        message: message.into(),
        kind,
    }
}

/// Why a domain gives no value.
#[derive(Clone, Debug, PartialEq)]
pub enum DomainError {
    /// A failure of exact arithmetic: a limit, a division by an exact zero, an angle whose
    /// sine and cosine lie outside the exact fields.
    Exact(ExactError),
    /// A geometric operation that does not apply to these values (antipodal `slerp` ends, a
    /// parameter that is not dyadic).
    Geom(GeomError),
    /// An angle the domain cannot evaluate: π or degrees used as a plain number, a base
    /// denominator above 64, a multiple beyond the supported range.
    Angle(String),
    /// Arguments an operation does not accept here (`slerp` between ends that are not unit,
    /// a parameter that is not numeric, a rank that depends on an unknown sign).
    Argument(String),
    /// An operation this domain does not perform (derivatives at a sample point).
    Unsupported(&'static str),
}

impl DomainError {
    /// The kind of evaluation failure this is.
    pub fn kind(&self) -> ErrorKind {
        match self {
            DomainError::Exact(e) => ErrorKind::of_exact(e),
            DomainError::Geom(g) => ErrorKind::of_geom(g),
            DomainError::Angle(_) => ErrorKind::UnsupportedAngle,
            DomainError::Argument(_) | DomainError::Unsupported(_) => ErrorKind::Arithmetic,
        }
    }

    /// The order of the cyclotomic field this failure asks for
    /// ([`ExactError::NeedsField`]), if it asks for one.
    pub fn needed_field(&self) -> Option<u64> {
        match self {
            DomainError::Exact(e) => e.needed_field(),
            _ => None,
        }
    }

    /// The evaluation error at `span`: this error's message and kind.
    pub fn at(self, span: Span) -> EvalError {
        EvalError {
            span,
            kind: self.kind(),
            message: self.to_string().into(),
        }
    }
}

impl ErrorKind {
    /// The order of the cyclotomic field a [`ErrorKind::NeedsField`] failure asks for.
    pub fn needed_field(self) -> Option<u64> {
        match self {
            ErrorKind::NeedsField(n) => Some(n),
            _ => None,
        }
    }

    /// The kind of an exact-arithmetic failure: an angle outside the exact fields is an
    /// unsupported angle, the work limit its own kind, a failure that asks for a larger field
    /// its own, every other failure (the other limits included) arithmetic.
    pub fn of_exact(e: &ExactError) -> ErrorKind {
        match e {
            ExactError::UnsupportedAngle(_) => ErrorKind::UnsupportedAngle,
            ExactError::WorkLimit => ErrorKind::WorkLimit,
            ExactError::NeedsField { field, .. } => ErrorKind::NeedsField(*field),
            _ => ErrorKind::Arithmetic,
        }
    }

    /// The kind of a geometric failure: a case an operation does not cover (a half turn for
    /// the lecture's extraction, antipodal `slerp` ends, the axis of the identity) is a side
    /// condition; an undecided sign, a singular matrix or a parameter the exact `slerp` cannot
    /// reach is arithmetic; a shape that does not fit is a type error.
    fn of_geom(g: &GeomError) -> ErrorKind {
        match g {
            GeomError::HalfTurn | GeomError::SlerpAntipodal | GeomError::NoAxis => {
                ErrorKind::SideCondition
            }
            GeomError::Singular
            | GeomError::BranchUndecided
            | GeomError::SlerpSignUndecided
            | GeomError::SlerpParameter { .. } => ErrorKind::Arithmetic,
            GeomError::EmptyMatrix
            | GeomError::WrongEntryCount { .. }
            | GeomError::RaggedRows
            | GeomError::ShapeMismatch { .. }
            | GeomError::NotSquare { .. }
            | GeomError::WrongShape { .. } => ErrorKind::Type,
        }
    }
}

impl fmt::Display for DomainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DomainError::Exact(e) => write!(f, "{e}"),
            DomainError::Geom(g) => write!(f, "{g}"),
            DomainError::Angle(m) | DomainError::Argument(m) => f.write_str(m),
            DomainError::Unsupported(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for DomainError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            DomainError::Geom(g) => Some(g),
            _ => None,
        }
    }
}

impl From<ExactError> for DomainError {
    fn from(e: ExactError) -> Self {
        DomainError::Exact(e)
    }
}

impl From<GeomError> for DomainError {
    fn from(g: GeomError) -> Self {
        DomainError::Geom(g)
    }
}
