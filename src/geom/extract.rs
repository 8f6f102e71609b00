//! Quaternion → matrix (`matrix(q)`) and the two extractions matrix → quaternion.

use super::{GeomError, Mat, Quat};
use crate::scalar::Scalar;
use std::cmp::Ordering;

/// The lecture's 3×3 rotation matrix of a unit quaternion `q`:
///
/// ```text
/// [[1 - 2(q_y² + q_z²), 2(q_x q_y - q_w q_z), 2(q_x q_z + q_w q_y)],
///  [2(q_x q_y + q_w q_z), 1 - 2(q_x² + q_z²), 2(q_y q_z - q_w q_x)],
///  [2(q_x q_z - q_w q_y), 2(q_y q_z + q_w q_x), 1 - 2(q_x² + q_y²)]]
/// ```
///
/// The formula assumes `‖q‖ = 1` (it is the matrix of `v ↦ q v q*` only then) and is applied
/// as written to any `q`. Use [`homogeneous`](crate::geom::homogeneous) for the slide's 4×4 form.
pub fn matrix<T: Scalar>(q: &Quat<T>) -> Mat<T> {
    let (x, y, z, w) = (&q.x, &q.y, &q.z, &q.w);
    let one = T::one;
    let two = |a: T| a.scale(2);
    let p = |a: &T, b: &T| a.clone() * b.clone();
    Mat::from_rows3([
        [
            one() - two(sq_sum(y, z)),
            two(p(x, y) - p(w, z)),
            two(p(x, z) + p(w, y)),
        ],
        [
            two(p(x, y) + p(w, z)),
            one() - two(sq_sum(x, z)),
            two(p(y, z) - p(w, x)),
        ],
        [
            two(p(x, z) - p(w, y)),
            two(p(y, z) + p(w, x)),
            one() - two(sq_sum(x, y)),
        ],
    ])
}

/// `a² + b²`.
fn sq_sum<T: Scalar>(a: &T, b: &T) -> T {
    a.square() + b.square()
}

/// The upper-left 3×3 entries `m11 … m33` of a 3×3 or 4×4 matrix.
fn upper_left3<T: Scalar>(m: &Mat<T>, op: &'static str) -> Result<[[T; 3]; 3], GeomError> {
    let shape_error = || GeomError::WrongShape {
        op,
        expected: "a 3×3 matrix or a 4×4 homogeneous matrix",
        shape: m.shape(),
    };
    if !matches!(m.shape(), (3, 3) | (4, 4)) {
        return Err(shape_error());
    }
    let e = |r: usize, c: usize| m.get(r, c).cloned().ok_or_else(shape_error);
    Ok([
        [e(1, 1)?, e(1, 2)?, e(1, 3)?],
        [e(2, 1)?, e(2, 2)?, e(2, 3)?],
        [e(3, 1)?, e(3, 2)?, e(3, 3)?],
    ])
}

/// The result of the lecture's extraction: the quaternion and the value that it divided by.
#[derive(Clone, Debug, PartialEq)]
pub struct Extraction<T> {
    /// The extracted quaternion `(q_x, q_y, q_z, q_w)`.
    pub q: Quat<T>,
    /// The side condition of the extraction: `q_w`, which must be nonzero.
    pub side_condition: T,
}

/// The lecture's extraction of the quaternion of a rotation matrix.
///
/// For a 4×4 (homogeneous) `M` the slide sums all four diagonal entries,
/// `4 q_w² = m11 + m22 + m33 + m44`; for a 3×3 `M` the sum is `m11 + m22 + m33 + 1`. Then
/// `q_w = √(4 q_w²) / 2` (the principal root, so `q_w ≥ 0` for numbers) and
///
/// ```text
/// q_x = (m32 - m23) / (4 q_w),  q_y = (m13 - m31) / (4 q_w),  q_z = (m21 - m12) / (4 q_w).
/// ```
///
/// The side condition is `q_w ≠ 0`, returned in [`Extraction::side_condition`]. When `q_w` is
/// exactly zero (a half turn) nothing is divided and the result is [`GeomError::HalfTurn`]. Only
/// the upper-left 3×3 block and, for a 4×4, `m44` are read; the rest of a 4×4 is not checked.
pub fn quat_from_matrix<T: Scalar>(m: &Mat<T>) -> Result<Extraction<T>, GeomError> {
    let [[m11, m12, m13], [m21, m22, m23], [m31, m32, m33]] = upper_left3(m, "quat_from_matrix")?;
    let corner = if m.shape() == (4, 4) {
        m.get(4, 4).cloned().unwrap_or_else(T::one)
    } else {
        T::one()
    };
    let four_qw2 = m11 + m22 + m33 + corner;
    let qw = T::from_ratio(1, 2) * four_qw2.sqrt();
    if qw.zero_status() == Some(true) {
        return Err(GeomError::HalfTurn);
    }
    let d = qw.scale(4);
    let q = Quat::new(
        (m32 - m23).div(d.clone()),
        (m13 - m31).div(d.clone()),
        (m21 - m12).div(d),
        qw.clone(),
    );
    Ok(Extraction {
        q,
        side_condition: qw,
    })
}

/// A quaternion component, naming the branch of the robust extraction that computes it by a
/// square root.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Component {
    /// The branch on `4 q_w² = 1 + m11 + m22 + m33`.
    W,
    /// The branch on `4 q_x² = 1 + m11 - m22 - m33`.
    X,
    /// The branch on `4 q_y² = 1 - m11 + m22 - m33`.
    Y,
    /// The branch on `4 q_z² = 1 - m11 - m22 + m33`.
    Z,
}

impl Component {
    /// The four branches in the order of [`robust_branches`]: `W, X, Y, Z`.
    pub const ALL: [Component; 4] = [Component::W, Component::X, Component::Y, Component::Z];
}

/// One branch of the robust extraction.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch<T> {
    /// The component that this branch computes by a square root.
    pub largest: Component,
    /// The selector `4 q_c²` for that component `c`, a linear expression in the diagonal; the
    /// branch with the largest selector is the one to use.
    pub selector: T,
    /// The quantity the other three components are divided by, `4 q_c = 2 √(4 q_c²)`; its side
    /// condition is that it is nonzero.
    pub divisor: T,
    /// The quaternion that the branch computes.
    pub q: Quat<T>,
}

/// The selectors `[4 q_w², 4 q_x², 4 q_y², 4 q_z²]` of a rotation matrix, in the order of
/// [`Component::ALL`].
fn selectors<T: Scalar>(m: &[[T; 3]; 3]) -> [T; 4] {
    let [[m11, _, _], [_, m22, _], [_, _, m33]] = m;
    let one = T::one;
    [
        one() + m11.clone() + m22.clone() + m33.clone(),
        one() + m11.clone() - m22.clone() - m33.clone(),
        one() - m11.clone() + m22.clone() - m33.clone(),
        one() - m11.clone() - m22.clone() + m33.clone(),
    ]
}

/// The branch for component `c`, given its selector `4 q_c²`.
///
/// With `r = √(4 q_c²)`, the component is `q_c = r / 2` and the divisor is `4 q_c = 2 r`; the
/// other components come from the identities `m32 - m23 = 4 q_w q_x`, `m13 - m31 = 4 q_w q_y`,
/// `m21 - m12 = 4 q_w q_z`, `m12 + m21 = 4 q_x q_y`, `m13 + m31 = 4 q_x q_z` and
/// `m23 + m32 = 4 q_y q_z`.
fn branch<T: Scalar>(m: &[[T; 3]; 3], c: Component, selector: T) -> Branch<T> {
    let [[_, m12, m13], [m21, _, m23], [m31, m32, _]] = m;
    let r = selector.clone().sqrt();
    let big = T::from_ratio(1, 2) * r.clone();
    let d = r.scale(2);
    let f = |a: &T, b: &T, plus: bool| {
        let n = if plus {
            a.clone() + b.clone()
        } else {
            a.clone() - b.clone()
        };
        n.div(d.clone())
    };
    let q = match c {
        Component::W => Quat::new(
            f(m32, m23, false),
            f(m13, m31, false),
            f(m21, m12, false),
            big,
        ),
        Component::X => Quat::new(
            big,
            f(m12, m21, true),
            f(m13, m31, true),
            f(m32, m23, false),
        ),
        Component::Y => Quat::new(
            f(m12, m21, true),
            big,
            f(m23, m32, true),
            f(m13, m31, false),
        ),
        Component::Z => Quat::new(
            f(m13, m31, true),
            f(m23, m32, true),
            big,
            f(m21, m12, false),
        ),
    };
    Branch {
        largest: c,
        selector,
        divisor: d,
        q,
    }
}

/// All four branches of the robust extraction of a 3×3 (or 4×4 homogeneous, whose upper-left
/// block is used) rotation matrix, in the order `W, X, Y, Z`.
///
/// Each branch is valid under its own side condition `divisor ≠ 0`. For a rotation matrix the
/// selectors sum to 4, so the largest is at least 1 and its branch is always valid; that is the
/// branch [`quat_from_matrix_robust`] takes. On symbolic entries the evaluator checks every
/// branch under its side condition instead.
pub fn robust_branches<T: Scalar>(m: &Mat<T>) -> Result<[Branch<T>; 4], GeomError> {
    let m3 = upper_left3(m, "quat_from_matrix_robust")?;
    let [sw, sx, sy, sz] = selectors(&m3);
    Ok([
        branch(&m3, Component::W, sw),
        branch(&m3, Component::X, sx),
        branch(&m3, Component::Y, sy),
        branch(&m3, Component::Z, sz),
    ])
}

/// The branch that the robust extraction takes: the one with the largest selector, the first
/// of `W, X, Y, Z` on a tie, or [`GeomError::BranchUndecided`] when [`Scalar::compare`] cannot
/// order the selectors.
pub fn robust_choice<T: Scalar>(m: &Mat<T>) -> Result<Component, GeomError> {
    let m3 = upper_left3(m, "quat_from_matrix_robust")?;
    choose(&selectors(&m3))
}

/// The index of the largest selector (the first one on a tie).
fn choose<T: Scalar>(sel: &[T; 4]) -> Result<Component, GeomError> {
    let mut best = 0;
    for (i, s) in sel.iter().enumerate().skip(1) {
        let current = sel.get(best).ok_or(GeomError::BranchUndecided)?;
        match s.compare(current) {
            Some(Ordering::Greater) => best = i,
            Some(_) => {}
            None => return Err(GeomError::BranchUndecided),
        }
    }
    Component::ALL
        .get(best)
        .copied()
        .ok_or(GeomError::BranchUndecided)
}

/// The robust extraction of the quaternion of a rotation matrix, valid for every rotation,
/// half turns included.
///
/// It branches on the largest of `4 q_w² = 1 + m11 + m22 + m33`, `4 q_x² = 1 + m11 - m22 - m33`,
/// `4 q_y² = 1 - m11 + m22 - m33` and `4 q_z² = 1 - m11 - m22 + m33` (see [`robust_branches`]);
/// only the chosen branch is computed. The result is the quaternion up to sign (the sign that
/// makes the chosen component positive). When the selectors cannot be ordered (symbolic
/// entries) the result is [`GeomError::BranchUndecided`].
pub fn quat_from_matrix_robust<T: Scalar>(m: &Mat<T>) -> Result<Quat<T>, GeomError> {
    let m3 = upper_left3(m, "quat_from_matrix_robust")?;
    let sel = selectors(&m3);
    let c = choose(&sel)?;
    let [sw, sx, sy, sz] = sel;
    let s = match c {
        Component::W => sw,
        Component::X => sx,
        Component::Y => sy,
        Component::Z => sz,
    };
    Ok(branch(&m3, c, s).q)
}
