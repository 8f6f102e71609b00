//! The error type of the geometry layer.

use std::fmt;

/// Everything that can go wrong in `geom`: a shape mismatch, an uncovered case of an extraction,
/// an undecided branch or an interpolation parameter that cannot be handled exactly.
///
/// Messages are lowercase without a final period, as everywhere in `quatlab`.
#[derive(Clone, Debug, PartialEq)]
pub enum GeomError {
    /// A matrix was given with zero rows or zero columns.
    EmptyMatrix,
    /// The number of entries does not match `rows × cols`.
    WrongEntryCount {
        /// The number of rows asked for.
        rows: usize,
        /// The number of columns asked for.
        cols: usize,
        /// The number of entries given.
        len: usize,
    },
    /// The rows given to [`Mat::from_rows`](crate::geom::Mat::from_rows) differ in length.
    RaggedRows,
    /// Two matrices whose shapes do not fit the operation.
    ShapeMismatch {
        /// The operation, as a verb phrase such as `"multiply"`.
        op: &'static str,
        /// The shape (rows, columns) of the left operand.
        left: (usize, usize),
        /// The shape (rows, columns) of the right operand.
        right: (usize, usize),
    },
    /// An operation that needs a square matrix was given another shape.
    NotSquare {
        /// The operation, such as `"trace"`.
        op: &'static str,
        /// The shape (rows, columns) that was given.
        shape: (usize, usize),
    },
    /// An operation that needs a particular shape (a 3×3 rotation, a 3×1 column) got another.
    WrongShape {
        /// The operation, such as `"quat_from_matrix"`.
        op: &'static str,
        /// The shapes it accepts, in words.
        expected: &'static str,
        /// The shape (rows, columns) that was given.
        shape: (usize, usize),
    },
    /// A matrix whose determinant is exactly zero was inverted.
    Singular,
    /// The lecture's extraction divides by `4 q_w`, and `q_w = 0` (a rotation by 180°).
    HalfTurn,
    /// The robust extraction cannot tell which of `q_w², q_x², q_y², q_z²` is largest, because
    /// the comparison depends on free symbols.
    BranchUndecided,
    /// The sign of `q0 · q1`, which decides which end `slerp_shortest` interpolates to, is not
    /// decided.
    SlerpSignUndecided,
    /// `slerp` between antipodal ends `q1 = -q0` at a parameter other than 0 and 1: no arc
    /// joins them.
    SlerpAntipodal,
    /// The exact `slerp` needs a dyadic parameter `t = k / 2^m` in `[0, 1]` with a bounded `m`.
    SlerpParameter {
        /// The nearest `f64` of the parameter that was given.
        t: f64,
    },
    /// The axis of a rotation whose vector part is exactly zero is not defined.
    NoAxis,
}

impl fmt::Display for GeomError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeomError::EmptyMatrix => write!(f, "a matrix needs at least one row and one column"),
            GeomError::WrongEntryCount { rows, cols, len } => write!(
                f,
                "a {rows}×{cols} matrix needs {} entries, but {len} were given",
                rows * cols
            ),
            GeomError::RaggedRows => write!(f, "the rows of a matrix must all have the same length"),
            GeomError::ShapeMismatch { op, left, right } => write!(
                f,
                "cannot {op} a {}×{} matrix and a {}×{} matrix",
                left.0, left.1, right.0, right.1
            ),
            GeomError::NotSquare { op, shape } => write!(
                f,
                "{op} needs a square matrix, but this one is {}×{}",
                shape.0, shape.1
            ),
            GeomError::WrongShape {
                op,
                expected,
                shape,
            } => write!(
                f,
                "{op} needs {expected}, but this matrix is {}×{}",
                shape.0, shape.1
            ),
            GeomError::Singular => write!(f, "the matrix is singular (its determinant is zero)"),
            GeomError::HalfTurn => write!(
                f,
                "the lecture's extraction does not cover a half turn: q_w = 0, so it would divide by 4 q_w = 0 (use quat_from_matrix_robust)"
            ),
            GeomError::BranchUndecided => write!(
                f,
                "the largest of q_w², q_x², q_y², q_z² is not decided for these entries, so each of the four branches must be checked under its own side condition"
            ),
            GeomError::SlerpSignUndecided => write!(
                f,
                "the sign of q0 · q1 is not decided, so slerp_shortest cannot choose between q1 and -q1"
            ),
            GeomError::SlerpAntipodal => write!(
                f,
                "slerp is not defined between antipodal ends q1 = -q0: no great arc joins them; only t = 0 and t = 1 are defined"
            ),
            GeomError::SlerpParameter { t } => write!(
                f,
                "exact slerp needs a parameter t = k/2^m in [0, 1] with m ≤ {}, but t ≈ {t}",
                crate::geom::MAX_SLERP_HALVINGS
            ),
            GeomError::NoAxis => write!(
                f,
                "the rotation axis is not defined when the vector part of the quaternion is zero"
            ),
        }
    }
}

impl std::error::Error for GeomError {}
