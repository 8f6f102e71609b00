//! Conversions between the `f64` geometry types and nalgebra, the float reference.
//!
//! nalgebra's `Quaternion::new(w, i, j, k)` takes the scalar part **first**, while [`Quat::new`]
//! takes it last, as in the lecture; these functions are the one place where the orders meet.

use super::{GeomError, Mat, Quat, Vec3};
use nalgebra::{DMatrix, Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

impl Quat<f64> {
    /// The nalgebra quaternion with the same components (`Quaternion::new(w, x, y, z)`).
    pub fn to_nalgebra(&self) -> Quaternion<f64> {
        Quaternion::new(self.w, self.x, self.y, self.z)
    }

    /// The quaternion with the same components as a nalgebra quaternion.
    pub fn from_nalgebra(q: &Quaternion<f64>) -> Self {
        Quat::new(q.i, q.j, q.k, q.w)
    }

    /// The nalgebra unit quaternion of this quaternion after normalisation.
    pub fn to_unit_quaternion(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::new_normalize(self.to_nalgebra())
    }

    /// The quaternion with the same components as a nalgebra unit quaternion.
    pub fn from_unit_quaternion(q: &UnitQuaternion<f64>) -> Self {
        Quat::from_nalgebra(q.quaternion())
    }
}

impl Vec3<f64> {
    /// The nalgebra vector with the same components.
    pub fn to_nalgebra(&self) -> Vector3<f64> {
        Vector3::new(self.x, self.y, self.z)
    }

    /// The vector with the same components as a nalgebra vector.
    pub fn from_nalgebra(v: &Vector3<f64>) -> Self {
        Vec3::new(v.x, v.y, v.z)
    }
}

impl Mat<f64> {
    /// The nalgebra 3×3 matrix with the same entries, for a 3×3 matrix.
    pub fn to_matrix3(&self) -> Result<Matrix3<f64>, GeomError> {
        if self.shape() != (3, 3) {
            return Err(GeomError::WrongShape {
                op: "to_matrix3",
                expected: "a 3×3 matrix",
                shape: self.shape(),
            });
        }
        Ok(Matrix3::from_row_slice(self.entries()))
    }

    /// The matrix with the same entries as a nalgebra 3×3 matrix.
    pub fn from_matrix3(m: &Matrix3<f64>) -> Self {
        let e = |r: usize, c: usize| m.get((r, c)).copied().unwrap_or(f64::NAN);
        Mat::from_rows3([
            [e(0, 0), e(0, 1), e(0, 2)],
            [e(1, 0), e(1, 1), e(1, 2)],
            [e(2, 0), e(2, 1), e(2, 2)],
        ])
    }

    /// The nalgebra rotation with this 3×3 matrix, taken as it is (not re-orthogonalised).
    pub fn to_rotation3(&self) -> Result<Rotation3<f64>, GeomError> {
        Ok(Rotation3::from_matrix_unchecked(self.to_matrix3()?))
    }

    /// The nalgebra dynamically sized matrix with the same shape and entries.
    pub fn to_nalgebra(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(self.rows(), self.cols(), self.entries())
    }

    /// The matrix with the same shape and entries as a nalgebra dynamically sized matrix; an
    /// empty one is [`GeomError::EmptyMatrix`].
    pub fn from_nalgebra(m: &DMatrix<f64>) -> Result<Self, GeomError> {
        Mat::new(m.nrows(), m.ncols(), m.transpose().as_slice().to_vec())
    }
}
