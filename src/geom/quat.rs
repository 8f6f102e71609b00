//! Quaternions over any [`Scalar`], stored vector first and scalar last as in the lecture.

use super::vec3::{forward_ref_binop, Vec3};
use crate::scalar::Scalar;
use std::ops::{Add, Mul, Neg, Sub};

/// The quaternion `q = (q_x, q_y, q_z, q_w) = q_x i + q_y j + q_z k + q_w`.
///
/// The order of the fields is the lecture's: the vector part first, the scalar part last.
/// (nalgebra's `Quaternion::new(w, i, j, k)` takes the scalar first; see
/// [`Quat::to_nalgebra`].)
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Quat<T> {
    /// The coefficient of `i`.
    pub x: T,
    /// The coefficient of `j`.
    pub y: T,
    /// The coefficient of `k`.
    pub z: T,
    /// The scalar (real) part.
    pub w: T,
}

impl<T> Quat<T> {
    /// The quaternion `x i + y j + z k + w`.
    pub const fn new(x: T, y: T, z: T, w: T) -> Self {
        Quat { x, y, z, w }
    }

    /// The quaternion `(v, w)` with vector part `v` and scalar part `w`.
    pub fn from_parts(v: Vec3<T>, w: T) -> Self {
        Quat::new(v.x, v.y, v.z, w)
    }

    /// Applies `f` to each component, for example to take the `f64` image of an exact quaternion.
    pub fn map<U>(&self, mut f: impl FnMut(&T) -> U) -> Quat<U> {
        Quat::new(f(&self.x), f(&self.y), f(&self.z), f(&self.w))
    }

    /// The components in the lecture's order, `[x, y, z, w]`.
    pub fn to_array(&self) -> [T; 4]
    where
        T: Clone,
    {
        [
            self.x.clone(),
            self.y.clone(),
            self.z.clone(),
            self.w.clone(),
        ]
    }
}

impl<T: Scalar> Quat<T> {
    /// The scalar `s` as the quaternion `(0, 0, 0, s)`.
    pub fn from_scalar(s: T) -> Self {
        Quat::new(T::zero(), T::zero(), T::zero(), s)
    }

    /// The vector `v` as the pure quaternion `(v, 0)`.
    pub fn from_vector(v: Vec3<T>) -> Self {
        Quat::from_parts(v, T::zero())
    }

    /// The zero quaternion.
    pub fn zero() -> Self {
        Quat::from_scalar(T::zero())
    }

    /// The identity quaternion `(0, 0, 0, 1)`.
    pub fn one() -> Self {
        Quat::from_scalar(T::one())
    }

    /// The vector (imaginary) part `q_v = (q_x, q_y, q_z)`.
    pub fn vector(&self) -> Vec3<T> {
        Vec3::new(self.x.clone(), self.y.clone(), self.z.clone())
    }

    /// The scalar (real) part `q_w`.
    pub fn scalar(&self) -> T {
        self.w.clone()
    }

    /// The scalar multiple `t q`.
    pub fn scale(&self, t: &T) -> Self {
        self.map(|c| t.clone() * c.clone())
    }

    /// The four-dimensional dot product `p_x q_x + p_y q_y + p_z q_z + p_w q_w`.
    pub fn dot(&self, q: &Self) -> T {
        self.x.clone() * q.x.clone()
            + self.y.clone() * q.y.clone()
            + self.z.clone() * q.z.clone()
            + self.w.clone() * q.w.clone()
    }

    /// The conjugate `q* = (-q_v, q_w)`.
    pub fn conj(&self) -> Self {
        Quat::new(
            -self.x.clone(),
            -self.y.clone(),
            -self.z.clone(),
            self.w.clone(),
        )
    }

    /// The squared norm `q q* = q_x² + q_y² + q_z² + q_w²`, a polynomial in the components.
    pub fn norm2(&self) -> T {
        self.dot(self)
    }

    /// The norm `‖q‖ = √(q q*)`, through [`Scalar::sqrt`].
    pub fn norm(&self) -> T {
        self.norm2().sqrt()
    }

    /// The inverse `q* / ‖q‖²`.
    ///
    /// The division goes through [`Scalar::div`], so for the exact scalar it records the side
    /// condition `‖q‖² ≠ 0`, and the zero quaternion gives the scalar's error value (NaN for
    /// `f64`).
    pub fn inverse(&self) -> Self {
        let n = self.norm2();
        self.conj().map(|c| c.clone().div(n.clone()))
    }

    /// The rotation `q p q*` of the quaternion `p` (the lecture's formula; for a unit `q` and a
    /// pure `p` the result is pure and its vector part is the rotated vector).
    pub fn rotate(&self, p: &Self) -> Self {
        self.clone() * p.clone() * self.conj()
    }

    /// The vector part of `q (v, 0) q*`: the vector `v` rotated by the unit quaternion `q`.
    pub fn rotate_vector(&self, v: &Vec3<T>) -> Vec3<T> {
        self.rotate(&Quat::from_vector(v.clone())).vector()
    }

    /// The integer power `qⁿ`, by repeated squaring; `q⁰ = 1`, and a negative `n` gives
    /// `(q⁻¹)^|n|` with [`Quat::inverse`].
    pub fn pow(&self, n: i64) -> Self {
        let base = if n < 0 { self.inverse() } else { self.clone() };
        power(base, n.unsigned_abs(), Quat::one(), |a, b| a * b)
    }
}

/// `base^e` by repeated squaring with the associative product `mul` and the identity `one`.
pub(crate) fn power<Q: Clone>(base: Q, mut e: u64, one: Q, mul: impl Fn(Q, Q) -> Q) -> Q {
    let mut acc: Option<Q> = None;
    let mut sq = base;
    while e > 0 {
        if e & 1 == 1 {
            acc = Some(match acc {
                None => sq.clone(),
                Some(a) => mul(a, sq.clone()),
            });
        }
        e >>= 1;
        if e > 0 {
            sq = mul(sq.clone(), sq);
        }
    }
    acc.unwrap_or(one)
}

// The Hamilton product, with exactly the lecture's formula:
// pq = (p_x q_w + p_y q_z - p_z q_y + p_w q_x) i + (-p_x q_z + p_y q_w + p_z q_x + p_w q_y) j
//    + (p_x q_y - p_y q_x + p_z q_w + p_w q_z) k + (-p_x q_x - p_y q_y - p_z q_z + p_w q_w).
impl<T: Scalar> Mul for Quat<T> {
    type Output = Quat<T>;
    fn mul(self, q: Quat<T>) -> Quat<T> {
        let p = self;
        let (px, py, pz, pw) = (p.x, p.y, p.z, p.w);
        let (qx, qy, qz, qw) = (q.x, q.y, q.z, q.w);
        // Each component a signed sum of four products, in the order written out.
        let (sub, add) = (true, false);
        let x = T::sum_of_products(vec![
            (add, px.clone(), qw.clone()),
            (add, py.clone(), qz.clone()),
            (sub, pz.clone(), qy.clone()),
            (add, pw.clone(), qx.clone()),
        ]);
        let y = T::sum_of_products(vec![
            (sub, px.clone(), qz.clone()),
            (add, py.clone(), qw.clone()),
            (add, pz.clone(), qx.clone()),
            (add, pw.clone(), qy.clone()),
        ]);
        let z = T::sum_of_products(vec![
            (add, px.clone(), qy.clone()),
            (sub, py.clone(), qx.clone()),
            (add, pz.clone(), qw.clone()),
            (add, pw.clone(), qz.clone()),
        ]);
        let w = T::sum_of_products(vec![
            (sub, px, qx),
            (sub, py, qy),
            (sub, pz, qz),
            (add, pw, qw),
        ]);
        Quat::new(x, y, z, w)
    }
}

// The sum is taken componentwise.
impl<T: Scalar> Add for Quat<T> {
    type Output = Quat<T>;
    fn add(self, q: Quat<T>) -> Quat<T> {
        Quat::new(self.x + q.x, self.y + q.y, self.z + q.z, self.w + q.w)
    }
}

// The difference is taken componentwise.
impl<T: Scalar> Sub for Quat<T> {
    type Output = Quat<T>;
    fn sub(self, q: Quat<T>) -> Quat<T> {
        Quat::new(self.x - q.x, self.y - q.y, self.z - q.z, self.w - q.w)
    }
}

// The negation is taken componentwise: `-q = (-q_v, -q_w)`.
impl<T: Scalar> Neg for Quat<T> {
    type Output = Quat<T>;
    fn neg(self) -> Quat<T> {
        Quat::new(-self.x, -self.y, -self.z, -self.w)
    }
}

forward_ref_binop!(Add, add, Quat);
forward_ref_binop!(Sub, sub, Quat);
forward_ref_binop!(Mul, mul, Quat);

impl<T: Scalar> Neg for &Quat<T> {
    type Output = Quat<T>;
    fn neg(self) -> Quat<T> {
        -self.clone()
    }
}

/// The lecture's unit quaternion `(sin(θ/2) u, cos(θ/2))` of the rotation by `θ` about the unit
/// axis `u`, from `half_cos = cos(θ/2)` and `half_sin = sin(θ/2)` (the evaluator computes the
/// trigonometry exactly elsewhere).
pub fn axis_angle<T: Scalar>(u: &Vec3<T>, half_cos: T, half_sin: T) -> Quat<T> {
    Quat::from_parts(u.scale(&half_sin), half_cos)
}

/// The axis and half-angle of a unit quaternion: `(u, cos(θ/2), sin(θ/2))` with
/// `sin(θ/2) = ‖q_v‖ ≥ 0`, `cos(θ/2) = q_w` and `u = q_v / ‖q_v‖`, so that
/// `axis_angle(u, cos(θ/2), sin(θ/2)) = q`.
///
/// The axis of the identity (a zero vector part) is not defined, which is reported as
/// [`GeomError::NoAxis`](crate::geom::GeomError::NoAxis) when the vector part is exactly zero.
pub fn axis_angle_from_quat<T: Scalar>(
    q: &Quat<T>,
) -> Result<(Vec3<T>, T, T), crate::geom::GeomError> {
    let v = q.vector();
    let n2 = v.norm2();
    if n2.zero_status() == Some(true) {
        return Err(crate::geom::GeomError::NoAxis);
    }
    let s = n2.sqrt();
    let u = v.map(|c| c.clone().div(s.clone()));
    Ok((u, q.scalar(), s))
}
