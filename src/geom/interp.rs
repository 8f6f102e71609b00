//! Linear and spherical interpolation.
//!
//! `lerp` is one formula for every kind of value. `slerp` is Shoemake's `q0 (q0* q1)^t`, the
//! point at the fraction `t` of the great arc from `q0` to `q1`; it needs `sin` and `acos`, which
//! the exact scalar does not have, so the generic [`slerp`] works for dyadic parameters
//! `t = k / 2^m` by repeated halving of the arc, and [`slerp_f64`] is the usual sine formula in
//! floating point. [`slerp_shortest`] and [`slerp_shortest_f64`] are the shortest-arc variant of
//! animation, which first replaces `q1` by `-q1` when `q0 · q1 < 0`.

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

/// Whether `q1 = -q0` exactly, so that no arc joins the ends: `‖q0 + q1‖²` is certainly zero.
/// A sum whose zero test depends on free symbols is not antipodal here; the division by its
/// norm then carries the side condition.
fn antipodal<T: Scalar>(q0: &Quat<T>, q1: &Quat<T>) -> bool {
    (q0 + q1).norm2().zero_status() == Some(true)
}

/// `q1`, or `-q1` when `q0 · q1 < 0`, so that the arc from `q0` is the shorter one (the
/// shortest-arc convention of animation, which nalgebra's `slerp` also follows). `q1` is kept
/// when the dot product is zero. When the sign is not decided the result is
/// [`GeomError::SlerpSignUndecided`].
pub fn shortest_end<T: Scalar>(q0: &Quat<T>, q1: &Quat<T>) -> Result<Quat<T>, GeomError> {
    match q0.dot(q1).compare(&T::zero()) {
        Some(Ordering::Less) => Ok(-q1),
        Some(_) => Ok(q1.clone()),
        None => Err(GeomError::SlerpSignUndecided),
    }
}

/// Shoemake's spherical interpolation `q0 (q0* q1)^t` of unit quaternions at the dyadic
/// parameter `t = k / 2^m`, exactly.
///
/// With `r = q0* q1 = cos Ω + sin Ω n` and `Ω` in `[0, π]` (so `cos Ω = q0 · q1`), the value is
/// `q0 (cos(tΩ) + sin(tΩ) n)`: the point at the fraction `t` of the great arc from `q0` to
/// `q1`. `t = 0` gives `q0` and `t = 1` gives `q1`, always; no end is ever negated (see
/// [`slerp_shortest`] for the shortest-arc variant). Where `q1 = -q0` no arc is defined and
/// every `0 < t < 1` is [`GeomError::SlerpAntipodal`]; the ends themselves are still `q0` and
/// `q1` (the integer powers of `r = -1` are defined).
///
/// Between the ends the arc is halved `m` times at most: the midpoint of the arc from `a` to
/// `b` is `(a + b) / ‖a + b‖`. Every point is kept as a combination `α q0 + β q1`, and the
/// norms are known without computing them: an arc of angle `Ω / 2^j` has `‖a + b‖ =
/// 2 cos(Ω / 2^(j+1)) = y_(j+1)`, where `y_1 = ‖q0 + q1‖` and `y_(j+1) = √(2 + y_j)` (the
/// half-angle formula, with non-negative roots because `Ω / 2^j ≤ π`). So each halving takes
/// one square root of a small scalar, and only `y_1` can vanish (at antipodal ends); for
/// symbolic ends the exact division records `‖q0 + q1‖ ≠ 0` as a side condition.
///
/// The ends must be unit quaternions (the formulas assume it). `k > 2^m` or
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
    if k == 0 {
        return Ok(q0.clone());
    }
    if k == den {
        return Ok(q1.clone());
    }
    if antipodal(q0, q1) {
        return Err(GeomError::SlerpAntipodal);
    }
    // Binary search on the arc, in units of 1/2^m: the parameter of `a` is `lo` and that of
    // `b` is `hi`, and the target `k` stays strictly between them until it is a midpoint.
    // A point found at depth d of the search is (α q0 + β q1) / (y_1 ⋯ y_d) with α and β free
    // of division, kept as (α, β, d); `ys[i]` is y_(i+1). Dividing once at the end keeps the
    // exact values small.
    let mut ys: Vec<T> = vec![(q0 + q1).norm()];
    let (mut lo, mut hi) = (0u128, den);
    let (mut a, mut b) = ((T::one(), T::zero(), 0usize), (T::zero(), T::one(), 0usize));
    let mut depth = 0usize;
    loop {
        depth += 1;
        if ys.len() < depth {
            let last = ys.last().cloned().unwrap_or_else(T::zero);
            ys.push((T::from_int(2) + last).sqrt());
        }
        // Both ends over the common denominator y_1 ⋯ y_(depth - 1).
        let lift = |p: &(T, T, usize)| {
            let f = ys[p.2..depth - 1]
                .iter()
                .fold(T::one(), |acc, y| acc * y.clone());
            (p.0.clone() * f.clone(), p.1.clone() * f)
        };
        let (a0, a1) = lift(&a);
        let (b0, b1) = lift(&b);
        let c = (a0 + b0, a1 + b1, depth);
        let mid = (lo + hi) / 2;
        match k.cmp(&mid) {
            Ordering::Equal => {
                let d = ys.iter().fold(T::one(), |acc, y| acc * y.clone());
                let (alpha, beta) = (c.0.div(d.clone()), c.1.div(d));
                return Ok(q0.scale(&alpha) + q1.scale(&beta));
            }
            Ordering::Less => {
                hi = mid;
                b = c;
            }
            Ordering::Greater => {
                lo = mid;
                a = c;
            }
        }
    }
}

/// The dyadic form `k / 2^m` of a parameter in `[0, 1]`, read off `t.to_f64()` and confirmed
/// exactly with [`Scalar::compare`]; anything else is [`GeomError::SlerpParameter`].
fn dyadic<T: Scalar>(t: &T) -> Result<(u64, u32), GeomError> {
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
                Some(Ordering::Equal) => Ok((k, m)),
                _ => Err(bad),
            };
        }
    }
    Err(bad)
}

/// Shoemake's spherical interpolation `q0 (q0* q1)^t` of unit quaternions at a parameter `t`
/// given as a scalar, exactly.
///
/// `t` must be a dyadic rational `k / 2^m` in `[0, 1]` with `m ≤ MAX_SLERP_HALVINGS` (such as
/// `1/2`, `1/4`, `3/8`), so a `t` such as `1/3` is [`GeomError::SlerpParameter`] rather than a
/// silent approximation, and so is an extrapolation outside `[0, 1]`. See [`slerp_dyadic`] for
/// the definition and the method, [`slerp_shortest`] for the shortest-arc variant and
/// [`slerp_f64`] for any `t` in floating point.
pub fn slerp<T: Scalar>(q0: &Quat<T>, q1: &Quat<T>, t: &T) -> Result<Quat<T>, GeomError> {
    let (k, m) = dyadic(t)?;
    slerp_dyadic(q0, q1, k, m)
}

/// The shortest-arc interpolation of animation: [`slerp`] from `q0` to `±q1`, with the sign
/// that makes `q0 · (±q1) ≥ 0` (`q1` is kept when the dot product is zero). Both ends stand
/// for the same rotation, and the arc is then at most a quarter of the great circle, so the
/// ends are never antipodal. When the sign of `q0 · q1` is not decided (symbolic ends) the
/// result is [`GeomError::SlerpSignUndecided`]; at `t = 1` the value is the chosen end.
pub fn slerp_shortest<T: Scalar>(q0: &Quat<T>, q1: &Quat<T>, t: &T) -> Result<Quat<T>, GeomError> {
    let (k, m) = dyadic(t)?;
    let end = shortest_end(q0, q1)?;
    slerp_dyadic(q0, &end, k, m)
}

/// Shoemake's spherical interpolation of unit quaternions in `f64` with the sine formula
/// `slerp(q0, q1, t) = (sin((1 - t) Ω) q0 + sin(t Ω) q1) / sin Ω`, `cos Ω = q0 · q1`, the same
/// definition as the exact [`slerp`]: no end is negated.
///
/// The angle `Ω` in `[0, π]` is computed as `Ω = 2 atan2(‖q0 - q1‖, ‖q0 + q1‖)`, which is
/// accurate also for nearly equal ends. `t = 0` and `t = 1` give `q0` and `q1` exactly; equal
/// ends (`Ω = 0`) give `q0`; where `q1 = -q0` exactly (`q0 + q1 = 0`) no arc is defined and
/// every other `t` gives NaN components. Any `t` is accepted, also outside `[0, 1]`, where the
/// formula extrapolates along the great circle. Unlike nalgebra's `slerp` it never panics.
pub fn slerp_f64(q0: &Quat<f64>, q1: &Quat<f64>, t: f64) -> Quat<f64> {
    if t == 0.0 {
        return q0.clone();
    }
    if t == 1.0 {
        return q1.clone();
    }
    let sum = (q0 + q1).norm();
    if sum == 0.0 {
        return Quat::new(f64::NAN, f64::NAN, f64::NAN, f64::NAN);
    }
    let omega = 2.0 * (q0 - q1).norm().atan2(sum);
    let s = omega.sin();
    if s == 0.0 {
        return q0.clone();
    }
    let a = ((1.0 - t) * omega).sin() / s;
    let b = (t * omega).sin() / s;
    q0.scale(&a) + q1.scale(&b)
}

/// The shortest-arc interpolation in `f64`: [`slerp_f64`] from `q0` to `-q1` when
/// `q0 · q1 < 0`, else to `q1`, the same rule as the exact [`slerp_shortest`]. This is the
/// convention of nalgebra's `slerp`.
pub fn slerp_shortest_f64(q0: &Quat<f64>, q1: &Quat<f64>, t: f64) -> Quat<f64> {
    let end = if q0.dot(q1) < 0.0 { -q1 } else { q1.clone() };
    slerp_f64(q0, &end, t)
}
