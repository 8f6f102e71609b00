//! Small dense row-major matrices over any [`Scalar`], with checked shapes.

use super::quat::power;
use super::vec3::Vec3;
use super::GeomError;
use crate::scalar::Scalar;

/// A dense `rows × cols` matrix stored row by row.
///
/// **Invariant:** `rows ≥ 1`, `cols ≥ 1` and `data.len() == rows * cols`. The fields are private
/// and every constructor checks the invariant, so no operation can index out of bounds; shape
/// errors are [`GeomError`] values, never panics.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Mat<T> {
    rows: usize,
    cols: usize,
    data: Vec<T>,
}

/// The sum of the items, or zero for no items (the first item starts the sum, so a one-term sum
/// is that term itself).
fn sum<T: Scalar>(items: impl Iterator<Item = T>) -> T {
    items.reduce(|a, b| a + b).unwrap_or_else(T::zero)
}

/// The dot product of two equally long rows.
fn dot<T: Scalar>(a: &[T], b: &[T]) -> T {
    T::sum_of_products(
        a.iter()
            .zip(b)
            .map(|(x, y)| (false, x.clone(), y.clone()))
            .collect(),
    )
}

impl<T> Mat<T> {
    /// The matrix with the given shape and row-major entries.
    pub fn new(rows: usize, cols: usize, data: Vec<T>) -> Result<Self, GeomError> {
        if rows == 0 || cols == 0 {
            return Err(GeomError::EmptyMatrix);
        }
        if rows.checked_mul(cols) != Some(data.len()) {
            return Err(GeomError::WrongEntryCount {
                rows,
                cols,
                len: data.len(),
            });
        }
        Ok(Mat { rows, cols, data })
    }

    /// The matrix with the given rows, which must all have the same nonzero length.
    pub fn from_rows(rows: Vec<Vec<T>>) -> Result<Self, GeomError> {
        let n = rows.len();
        let m = rows.first().map_or(0, Vec::len);
        if rows.iter().any(|r| r.len() != m) {
            return Err(GeomError::RaggedRows);
        }
        Mat::new(n, m, rows.into_iter().flatten().collect())
    }

    /// A 3×3 matrix from its rows; always valid.
    pub fn from_rows3(rows: [[T; 3]; 3]) -> Self {
        Mat {
            rows: 3,
            cols: 3,
            data: rows.into_iter().flatten().collect(),
        }
    }

    /// The number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The shape `(rows, cols)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    /// Whether the matrix is square.
    fn is_square(&self) -> bool {
        self.rows == self.cols
    }

    /// The entries row by row.
    pub fn entries(&self) -> &[T] {
        &self.data
    }

    /// The entry `m_rc` in the lecture's 1-based numbering (`get(2, 1)` is `m21`), or `None`
    /// outside the matrix.
    pub fn get(&self, r: usize, c: usize) -> Option<&T> {
        if r == 0 || c == 0 || r > self.rows || c > self.cols {
            return None;
        }
        self.data.get((r - 1) * self.cols + (c - 1))
    }

    /// Row `r` (1-based), or `None` outside the matrix.
    pub fn row(&self, r: usize) -> Option<&[T]> {
        self.row_slices().nth(r.checked_sub(1)?)
    }

    /// The rows as slices.
    pub fn row_slices(&self) -> std::slice::Chunks<'_, T> {
        // The invariant makes `cols ≥ 1`; `max(1)` only keeps `chunks` total.
        self.data.chunks(self.cols.max(1))
    }

    /// Applies `f` to each entry, for example to take the `f64` image of an exact matrix.
    pub fn map<U>(&self, f: impl FnMut(&T) -> U) -> Mat<U> {
        Mat {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(f).collect(),
        }
    }

    /// The entries combined pairwise with `f`, when the shapes agree.
    fn zip_with(
        &self,
        other: &Self,
        op: &'static str,
        mut f: impl FnMut(&T, &T) -> T,
    ) -> Result<Self, GeomError> {
        if self.shape() != other.shape() {
            return Err(GeomError::ShapeMismatch {
                op,
                left: self.shape(),
                right: other.shape(),
            });
        }
        Ok(Mat {
            rows: self.rows,
            cols: self.cols,
            data: self
                .data
                .iter()
                .zip(&other.data)
                .map(|(a, b)| f(a, b))
                .collect(),
        })
    }

    /// The transpose `Mᵀ`, with `(Mᵀ)_rc = m_cr`.
    pub fn transpose(&self) -> Self
    where
        T: Clone,
    {
        let cols = self.cols.max(1);
        let data = (0..self.cols)
            .flat_map(|j| self.data.iter().skip(j).step_by(cols).cloned())
            .collect();
        Mat {
            rows: self.cols,
            cols: self.rows,
            data,
        }
    }
}

impl<T: Scalar> Mat<T> {
    /// The `rows × cols` zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Result<Self, GeomError> {
        let len =
            rows.checked_mul(cols)
                .ok_or(GeomError::WrongEntryCount { rows, cols, len: 0 })?;
        Mat::new(rows, cols, vec![T::zero(); len])
    }

    /// The `n × n` identity matrix.
    pub fn identity(n: usize) -> Result<Self, GeomError> {
        if n == 0 {
            return Err(GeomError::EmptyMatrix);
        }
        Ok(Mat::identity_nonempty(n))
    }

    /// The identity for an `n ≥ 1` already known.
    fn identity_nonempty(n: usize) -> Self {
        let data = (0..n)
            .flat_map(|r| (0..n).map(move |c| if r == c { T::one() } else { T::zero() }))
            .collect();
        Mat {
            rows: n,
            cols: n,
            data,
        }
    }

    /// The vector `v` as a 3×1 column.
    pub fn column(v: &Vec3<T>) -> Self {
        Mat {
            rows: 3,
            cols: 1,
            data: v.to_array().into(),
        }
    }

    /// The 3-vector of a 3×1 column (or of a 1×3 row).
    pub fn to_vec3(&self) -> Result<Vec3<T>, GeomError> {
        match (self.shape(), self.data.as_slice()) {
            ((3, 1) | (1, 3), [x, y, z]) => Ok(Vec3::new(x.clone(), y.clone(), z.clone())),
            _ => Err(GeomError::WrongShape {
                op: "a vector",
                expected: "a 3×1 column",
                shape: self.shape(),
            }),
        }
    }

    /// The sum `A + B` of two matrices of the same shape.
    pub fn add(&self, other: &Self) -> Result<Self, GeomError> {
        self.zip_with(other, "add", |a, b| a.clone() + b.clone())
    }

    /// The difference `A - B` of two matrices of the same shape.
    pub fn sub(&self, other: &Self) -> Result<Self, GeomError> {
        self.zip_with(other, "subtract", |a, b| a.clone() - b.clone())
    }

    /// The negation `-A`.
    pub fn neg(&self) -> Self {
        self.map(|a| -a.clone())
    }

    /// The scalar multiple `t A`.
    pub fn scale(&self, t: &T) -> Self {
        self.map(|a| t.clone() * a.clone())
    }

    /// The product `A B` of an `m × n` and an `n × p` matrix (a matrix times a vector is the
    /// case `p = 1`, see [`Mat::column`]): `(AB)_ij = Σ_k a_ik b_kj`.
    pub fn mul(&self, other: &Self) -> Result<Self, GeomError> {
        if self.cols != other.rows {
            return Err(GeomError::ShapeMismatch {
                op: "multiply",
                left: self.shape(),
                right: other.shape(),
            });
        }
        Ok(self.product(other))
    }

    /// The product of a matrix with a 3-vector, `M v`, for a matrix with three columns.
    pub fn mul_vec3(&self, v: &Vec3<T>) -> Result<Vec3<T>, GeomError> {
        self.mul(&Mat::column(v))?.to_vec3()
    }

    /// The product, for shapes already checked (`self.cols == other.rows`).
    fn product(&self, other: &Self) -> Self {
        let bt = other.transpose();
        let data = self
            .row_slices()
            .flat_map(|a| bt.row_slices().map(move |b| dot(a, b)))
            .collect();
        Mat {
            rows: self.rows,
            cols: other.cols,
            data,
        }
    }

    /// The error unless the matrix is square.
    fn check_square(&self, op: &'static str) -> Result<(), GeomError> {
        if self.is_square() {
            Ok(())
        } else {
            Err(GeomError::NotSquare {
                op,
                shape: self.shape(),
            })
        }
    }

    /// The trace `m11 + m22 + … + mnn` of a square matrix.
    pub fn trace(&self) -> Result<T, GeomError> {
        self.check_square("trace")?;
        Ok(sum(self.data.iter().step_by(self.cols + 1).cloned()))
    }

    /// The rows as owned vectors, the form the determinant algorithms work on.
    fn to_row_vecs(&self) -> Vec<Vec<T>> {
        self.row_slices().map(<[T]>::to_vec).collect()
    }

    /// The determinant of a square matrix, computed without division so that it is exact and
    /// needs no side condition: by cofactor expansion along the first row up to 4×4 (the usual
    /// textbook formula), and by the Samuelson–Berkowitz algorithm (O(n⁴) ring operations)
    /// beyond.
    pub fn det(&self) -> Result<T, GeomError> {
        self.check_square("det")?;
        let rows = self.to_row_vecs();
        Ok(if self.rows <= 4 {
            laplace(&rows)
        } else {
            berkowitz_det(&rows)
        })
    }

    /// The inverse `adj(A) / det(A)` of a square matrix.
    ///
    /// A determinant that is exactly zero is [`GeomError::Singular`]; otherwise each entry is
    /// divided by the determinant with [`Scalar::div`], which for the exact scalar records the
    /// side condition `det(A) ≠ 0` when it depends on free symbols.
    pub fn inverse(&self) -> Result<Self, GeomError> {
        let d = self.det()?;
        if d.zero_status() == Some(true) {
            return Err(GeomError::Singular);
        }
        let n = self.rows;
        let rows = self.to_row_vecs();
        // The adjugate is the transpose of the cofactor matrix: adj(A)_ij = (-1)^(i+j) det(A with
        // row j and column i removed).
        let data = (0..n)
            .flat_map(|i| {
                let rows = &rows;
                let d = d.clone();
                (0..n).map(move |j| {
                    let minor_det = if n == 1 {
                        T::one()
                    } else {
                        let m = minor(rows, j, i);
                        if n - 1 <= 4 {
                            laplace(&m)
                        } else {
                            berkowitz_det(&m)
                        }
                    };
                    let cof = if (i + j) % 2 == 0 {
                        minor_det
                    } else {
                        -minor_det
                    };
                    cof.div(d.clone())
                })
            })
            .collect();
        Ok(Mat {
            rows: n,
            cols: n,
            data,
        })
    }

    /// The integer power `Aⁿ` of a square matrix by repeated squaring: `A⁰ = I`, and a negative
    /// `n` gives `(A⁻¹)^|n|` with [`Mat::inverse`].
    pub fn pow(&self, n: i64) -> Result<Self, GeomError> {
        self.check_square("a matrix power")?;
        let base = if n < 0 { self.inverse()? } else { self.clone() };
        let one = Mat::identity_nonempty(self.rows);
        Ok(power(base, n.unsigned_abs(), one, |a, b| a.product(&b)))
    }
}

/// The rows with row `r` and column `c` (0-based) removed.
fn minor<T: Clone>(rows: &[Vec<T>], r: usize, c: usize) -> Vec<Vec<T>> {
    rows.iter()
        .enumerate()
        .filter(|(i, _)| *i != r)
        .map(|(_, row)| {
            row.iter()
                .enumerate()
                .filter(|(k, _)| *k != c)
                .map(|(_, x)| x.clone())
                .collect()
        })
        .collect()
}

/// The determinant by cofactor expansion along the first row:
/// `det A = Σ_j (-1)^(1+j) a_1j det(A without row 1 and column j)`; `det` of a 1×1 matrix is its
/// entry.
fn laplace<T: Scalar>(rows: &[Vec<T>]) -> T {
    let Some(first) = rows.first() else {
        return T::one();
    };
    if rows.len() == 1 {
        return first.first().cloned().unwrap_or_else(T::zero);
    }
    first
        .iter()
        .enumerate()
        .map(|(j, a)| (j, a.clone() * laplace(&minor(rows, 0, j))))
        .fold(None, |acc: Option<T>, (j, t)| {
            Some(match (acc, j % 2 == 0) {
                (None, true) => t,
                (None, false) => -t,
                (Some(s), true) => s + t,
                (Some(s), false) => s - t,
            })
        })
        .unwrap_or_else(T::zero)
}

/// The determinant by the Samuelson–Berkowitz algorithm, which uses only `+`, `-` and `·`.
///
/// With `A_r` the leading `r × r` block, written `A_r = [[A_{r-1}, S], [R, a_rr]]`, the
/// coefficients `c_r` of `det(x I - A_r)` (highest degree first) are `T_r c_{r-1}`, where `T_r`
/// is the lower-triangular Toeplitz matrix with first column
/// `(1, -a_rr, -R S, -R A_{r-1} S, …, -R A_{r-1}^{r-2} S)`. Then `det A = (-1)^n c_n[n]`.
fn berkowitz_det<T: Scalar>(rows: &[Vec<T>]) -> T {
    let n = rows.len();
    let mut c: Vec<T> = vec![T::one()];
    for r in 1..=n {
        let block: Vec<&[T]> = rows
            .iter()
            .take(r - 1)
            .map(|row| row.get(..r - 1).unwrap_or(&[]))
            .collect();
        let s: Vec<T> = rows
            .iter()
            .take(r - 1)
            .filter_map(|row| row.get(r - 1).cloned())
            .collect();
        let last = rows.get(r - 1).map_or(&[][..], Vec::as_slice);
        let rr: &[T] = last.get(..r - 1).unwrap_or(&[]);
        let a_rr = last.get(r - 1).cloned().unwrap_or_else(T::zero);
        // The first column of the Toeplitz matrix.
        let mut t = vec![T::one(), -a_rr];
        let mut v = s;
        for _ in 2..=r {
            t.push(-dot(rr, &v));
            v = block.iter().map(|row| dot(row, &v)).collect();
        }
        c = (0..=r)
            .map(|i| {
                sum(c
                    .iter()
                    .enumerate()
                    .take(i + 1)
                    .filter_map(|(j, cj)| t.get(i - j).map(|tij| tij.clone() * cj.clone())))
            })
            .collect();
    }
    let top = c.last().cloned().unwrap_or_else(T::one);
    if n.is_multiple_of(2) {
        top
    } else {
        -top
    }
}

/// The rotation by an angle with cosine `c` and sine `s` about the x axis, in the column-vector
/// convention: `R_x = [[1, 0, 0], [0, c, -s], [0, s, c]]`.
pub fn rot_x<T: Scalar>(c: T, s: T) -> Mat<T> {
    let (o, l) = (T::zero(), T::one());
    Mat::from_rows3([
        [l, o.clone(), o.clone()],
        [o.clone(), c.clone(), -s.clone()],
        [o, s, c],
    ])
}

/// The rotation by an angle with cosine `c` and sine `s` about the y axis, in the column-vector
/// convention: `R_y = [[c, 0, s], [0, 1, 0], [-s, 0, c]]`.
pub fn rot_y<T: Scalar>(c: T, s: T) -> Mat<T> {
    let (o, l) = (T::zero(), T::one());
    Mat::from_rows3([
        [c.clone(), o.clone(), s.clone()],
        [o.clone(), l, o.clone()],
        [-s, o, c],
    ])
}

/// The rotation by an angle with cosine `c` and sine `s` about the z axis, in the column-vector
/// convention: `R_z = [[c, -s, 0], [s, c, 0], [0, 0, 1]]`.
pub fn rot_z<T: Scalar>(c: T, s: T) -> Mat<T> {
    let (o, l) = (T::zero(), T::one());
    Mat::from_rows3([
        [c.clone(), -s.clone(), o.clone()],
        [s, c, o.clone()],
        [o.clone(), o, l],
    ])
}

/// The 4×4 homogeneous matrix `[[M, 0], [0, 1]]` of a 3×3 matrix `M`.
pub fn homogeneous<T: Scalar>(m: &Mat<T>) -> Result<Mat<T>, GeomError> {
    if m.shape() != (3, 3) {
        return Err(GeomError::WrongShape {
            op: "homogeneous",
            expected: "a 3×3 matrix",
            shape: m.shape(),
        });
    }
    let data = m
        .row_slices()
        .flat_map(|row| row.iter().cloned().chain([T::zero()]))
        .chain([T::zero(), T::zero(), T::zero(), T::one()])
        .collect();
    Ok(Mat {
        rows: 4,
        cols: 4,
        data,
    })
}
