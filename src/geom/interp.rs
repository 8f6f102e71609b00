//! Linear and spherical interpolation.
//!
//! `lerp` is one formula for every kind of value. `slerp` needs `sin` and `acos`, which the exact
//! scalar does not have, so the generic [`slerp`] works for dyadic parameters `t = k / 2^m` by
//! repeated halving of the arc, and [`slerp_f64`] is the usual sine formula in floating point.

use super::{GeomError, Mat, Quat, Vec3};
use crate::scalar::Scalar;
use std::cmp::Ordering;

/// The largest `m` accepted by the exact [`slerp`] for `t = k / 2^m`: each halving takes one
/// square root, so `m` bounds the depth of the nested radicals.
pub const MAX_SLERP_HALVINGS: u32 = 16;

/// Values that can be combined linearly, `a·x + b·y` with scalar weights `a` and `b`.
pub trait Linear<T>: Sized {
    /// The combination `a·self + b·other`; an error when the shapes do not fit.
    fn combine(&self, a: &T, other: &Self, b: &T) -> Result<Self, GeomError>;
}

impl<T: Scalar> Linear<T> for Vec3<T> {
    fn combine(&self, a: &T, other: &Self, b: &T) -> Result<Self, GeomError> {
        Ok(self.scale(a) + other.scale(b))
    }
}

impl<T: Scalar> Linear<T> for Quat<T> {
    fn combine(&self, a: &T, other: &Self, b: &T) -> Result<Self, GeomError> {
        Ok(self.scale(a) + other.scale(b))
    }
}

impl<T: Scalar> Linear<T> for Mat<T> {
    fn combine(&self, a: &T, other: &Self, b: &T) -> Result<Self, GeomError> {
        self.scale(a).add(&other.scale(b))
    }
}

/// A scalar as a [`Linear`] value, so that [`lerp`] also interpolates scalars (angles, as in
/// the lecture's `θ(t) = (1 - t) θ0 + t θ1`).
#[derive(Clone, Debug, PartialEq)]
pub struct Scal<T>(pub T);

impl<T: Scalar> Linear<T> for Scal<T> {
    fn combine(&self, a: &T, other: &Self, b: &T) -> Result<Self, GeomError> {
        Ok(Scal(
            a.clone() * self.0.clone() + b.clone() * other.0.clone(),
        ))
    }
}

/// The lecture's linear interpolation `(1 - t) a + t b` of scalars (through [`Scal`]), vectors,
/// quaternions or matrices of the same shape.
pub fn lerp<T: Scalar, V: Linear<T>>(a: &V, b: &V, t: &T) -> Result<V, GeomError> {
    a.combine(&(T::one() - t.clone()), b, t)
}

/// The scalar linear interpolation `(1 - t) a + t b`.
pub fn lerp_scalar<T: Scalar>(a: T, b: T, t: T) -> T {
    (T::one() - t.clone()) * a + t * b
}

/// The point halfway along the shorter great arc from `a` to `b` (unit quaternions with
/// `a · b ≥ 0`): `(a + b) / ‖a + b‖`, which is `slerp(a, b, 1/2)`.
fn midpoint<T: Scalar>(a: &Quat<T>, b: &Quat<T>) -> Quat<T> {
    let s = a + b;
    let n = s.norm();
    s.map(|c| c.clone().div(n.clone()))
}

/// `q1`, or `-q1` when `q0 · q1 < 0`, so that the arc from `q0` is the shorter one (the
/// shortest-path convention, which nalgebra's `slerp` also follows).
fn shortest_end<T: Scalar>(q0: &Quat<T>, q1: &Quat<T>) -> Result<Quat<T>, GeomError> {
    match q0.dot(q1).compare(&T::zero()) {
        Some(Ordering::Less) => Ok(-q1),
        Some(_) => Ok(q1.clone()),
        None => Err(GeomError::SlerpSignUndecided),
    }
}

/// Spherical interpolation of unit quaternions at the dyadic parameter `t = k / 2^m`, exactly.
///
/// If `q0 · q1 < 0` the end `q1` is replaced by `-q1` (the shortest path, which represents the
/// same rotation); when that sign is not decided the result is [`GeomError::SlerpSignUndecided`].
/// Then the arc is halved `m` times at most: the midpoint of an arc from `a` to `b` with
/// `a · b ≥ 0` is `(a + b) / ‖a + b‖`, which needs one square root and never divides by zero
/// for unit ends (`‖a + b‖² = 2 + 2 a · b ≥ 2`). So `slerp_dyadic(q0, q1, 1, 1)` is
/// `(q0 + q1) / ‖q0 + q1‖`, and `t = 0` and `t = 1` give `q0` and the chosen end.
///
/// The ends must be unit quaternions; for other ends the halving still gives unit results on
/// the arc between their directions, which is not the slerp of the sine formula. `k > 2^m` or
/// `m > MAX_SLERP_HALVINGS` is [`GeomError::SlerpParameter`].
pub fn slerp_dyadic<T: Scalar>(
    q0: &Quat<T>,
    q1: &Quat<T>,
    k: u64,
    m: u32,
) -> Result<Quat<T>, GeomError> {
    let den: u128 = 1u128 << m.min(MAX_SLERP_HALVINGS);
    let k = u128::from(k);
    if m > MAX_SLERP_HALVINGS || k > den {
        return Err(GeomError::SlerpParameter {
            t: k as f64 / 2f64.powi(m.min(1023) as i32),
        });
    }
    let end = shortest_end(q0, q1)?;
    if k == 0 {
        return Ok(q0.clone());
    }
    if k == den {
        return Ok(end);
    }
    // Binary search on the arc, in units of 1/2^m: the parameter of `a` is `lo` and that of
    // `b` is `hi`, and the target `k` stays strictly between them until it is a midpoint.
    let (mut lo, mut hi) = (0u128, den);
    let (mut a, mut b) = (q0.clone(), end);
    loop {
        let mid = (lo + hi) / 2;
        let q = midpoint(&a, &b);
        match k.cmp(&mid) {
            Ordering::Equal => return Ok(q),
            Ordering::Less => {
                hi = mid;
                b = q;
            }
            Ordering::Greater => {
                lo = mid;
                a = q;
            }
        }
    }
}

/// Spherical interpolation of unit quaternions at a parameter `t` given as a scalar, exactly.
///
/// `t` must be a dyadic rational `k / 2^m` in `[0, 1]` with `m ≤ MAX_SLERP_HALVINGS` (such as
/// `1/2`, `1/4`, `3/8`); the dyadic form is read off `t.to_f64()` and confirmed exactly with
/// [`Scalar::compare`], so a `t` such as `1/3` is [`GeomError::SlerpParameter`] rather than a
/// silent approximation. See [`slerp_dyadic`] for the method and the shortest-path convention,
/// and [`slerp_f64`] for any `t` in floating point.
pub fn slerp<T: Scalar>(q0: &Quat<T>, q1: &Quat<T>, t: &T) -> Result<Quat<T>, GeomError> {
    let tf = t.to_f64();
    let bad = GeomError::SlerpParameter { t: tf };
    if !(0.0..=1.0).contains(&tf) {
        return Err(bad);
    }
    for m in 0..=MAX_SLERP_HALVINGS {
        // The scaling by a power of two is exact, and `scaled ≤ 2^16` fits every integer type.
        let scaled = tf * f64::from(1u32 << m);
        if scaled.fract() == 0.0 {
            let k = scaled as u64;
            let exact = T::from_ratio(k as i64, 1i64 << m);
            return match t.compare(&exact) {
                Some(Ordering::Equal) => slerp_dyadic(q0, q1, k, m),
                _ => Err(bad),
            };
        }
    }
    Err(bad)
}

/// Spherical interpolation of unit quaternions in `f64` with the sine formula
/// `slerp(q0, q1, t) = (sin((1 - t) Ω) q0 + sin(t Ω) q1) / sin Ω`, `cos Ω = q0 · q1`.
///
/// It takes the shortest path (`q1` is negated when `q0 · q1 < 0`), computes the angle as
/// `Ω = 2 atan2(‖q0 - q1‖, ‖q0 + q1‖)`, which is accurate also for nearly equal ends, and
/// returns `q0` when `Ω = 0`. Unlike nalgebra's `slerp` it never panics.
pub fn slerp_f64(q0: &Quat<f64>, q1: &Quat<f64>, t: f64) -> Quat<f64> {
    let q1 = if q0.dot(q1) < 0.0 { -q1 } else { q1.clone() };
    let omega = 2.0 * (q0 - &q1).norm().atan2((q0 + &q1).norm());
    let s = omega.sin();
    if s == 0.0 {
        return q0.clone();
    }
    let a = ((1.0 - t) * omega).sin() / s;
    let b = (t * omega).sin() / s;
    q0.scale(&a) + q1.scale(&b)
}
