//! The exact arithmetic of a figure's samples: rational points of the unit circle near an
//! angle (formed in integers where the angle's half-tangent is dyadic), the errors of the two
//! quaternion extractions against the exact one, and quaternions with one common denominator.

use crate::exact::coeff::Q;
use crate::exact::ex::Ex;
use crate::geom::{self, Mat, Quat};
use crate::num::ratio_to_f64;
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};
use std::f64::consts::PI;

/// A rational point of the unit circle near the angle `phi` (radians): `((1 − t²)/(1 + t²),
/// 2t/(1 + t²))` with `t` the `f64` value of `tan(ψ/2)` for the angle `ψ` within a quarter
/// turn of 0 that shares `phi`'s sine, so that `|t| ≤ 1`.
pub(super) fn circle_point(phi: f64) -> (Q, Q) {
    let mut a = phi.rem_euclid(2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    }
    let (psi, flip) = if a > PI / 2.0 {
        (PI - a, true)
    } else if a < -PI / 2.0 {
        (-PI - a, true)
    } else {
        (a, false)
    };
    let t = BigRational::from_float((psi / 2.0).tan()).unwrap_or_else(BigRational::zero);
    let (c, s) = circle_of_dyadic(&t).unwrap_or_else(|| {
        let t = Q::from_big(t);
        let t2 = t.mul(&t);
        let d = Q::ONE.add(&t2);
        let c = Q::ONE.sub(&t2).div(&d).unwrap_or(Q::ONE);
        let s = Q::int(2).mul(&t).div(&d).unwrap_or(Q::ZERO);
        (c, s)
    });
    if flip {
        (c.neg(), s)
    } else {
        (c, s)
    }
}

/// `((1 − t²)/(1 + t²), 2t/(1 + t²))` in lowest terms, formed in integers, for `t = p/2^k` with
/// `k ≥ 1` (`p` odd, as an `f64` is in lowest terms): with `D = 2^k`, the point is
/// `((D² − p²)/(D² + p²), 2pD/(D² + p²))`, and `D² + p²` is odd and shares no prime with `p` or
/// `D`, so neither fraction can be reduced. `None` for an integer `t`.
pub(super) fn circle_of_dyadic(t: &BigRational) -> Option<(Q, Q)> {
    let (p, d) = (t.numer(), t.denom());
    if d.is_one() || d.trailing_zeros() != Some(d.bits() - 1) {
        return None;
    }
    let (p2, d2) = (p * p, d * d);
    let den = &d2 + &p2;
    let c = BigRational::new_raw(&d2 - &p2, den.clone());
    let s = BigRational::new_raw(BigInt::from(2) * p * d, den);
    Some((Q::from_big(c), Q::from_big(s)))
}

/// The errors of the lecture's and of the robust extraction given the exact `matrix(q)`
/// correctly rounded to `f64` (`None` where an extraction gives no number), in the current
/// context.
pub(super) fn extraction_errors(q: &Quat<Ex>) -> (Option<f64>, Option<f64>) {
    let m: Mat<f64> = geom::matrix(q).map(|e| e.to_f64());
    let exact = [q.x.clone(), q.y.clone(), q.z.clone(), q.w.clone()];
    let lec = geom::quat_from_matrix(&m)
        .ok()
        .and_then(|x| component_error(&x.q, &exact));
    let rob = geom::quat_from_matrix_robust(&m)
        .ok()
        .and_then(|x| component_error(&x, &exact));
    (lec, rob)
}

/// The largest component error `max_i |a_i − q_i|` of an `f64` quaternion against the exact
/// one, minimised over the sign of `q`: computed exactly and rounded to the nearest `f64`.
pub(super) fn component_error(a: &Quat<f64>, q: &[Ex; 4]) -> Option<f64> {
    let got: Vec<Ex> = a
        .to_array()
        .iter()
        .map(|x| BigRational::from_float(*x).map(|r| Ex::rational(Q::from_big(r))))
        .collect::<Option<_>>()?;
    let worst = |sign: i64| {
        got.iter()
            .zip(q)
            .map(|(g, e)| (g.clone() - e.scale(sign)).to_f64().abs())
            .fold(0.0, f64::max)
    };
    Some(worst(1).min(worst(-1)))
}

/// A quaternion with rational components, written `(X, Y, Z, W) / D` with integers and
/// `D > 0`: the extraction figure's exact arithmetic at a sample without rationals' gcds.
pub(super) struct RationalQuat {
    /// `X, Y, Z, W`.
    num: [BigInt; 4],
    /// `D`.
    den: BigInt,
}

impl RationalQuat {
    /// The quaternion's components as integers over their common denominator, when each is a
    /// rational number.
    pub(super) fn of(q: &Quat<Ex>) -> Option<RationalQuat> {
        let parts: Vec<BigRational> = q
            .to_array()
            .iter()
            .map(|c| c.as_rational().map(|r| r.to_big()))
            .collect::<Option<_>>()?;
        let den = parts.iter().fold(BigInt::one(), |d, r| {
            num_integer::Integer::lcm(&d, r.denom())
        });
        let num = std::array::from_fn(|i| parts[i].numer() * (&den / parts[i].denom()));
        Some(RationalQuat { num, den })
    }

    /// The errors of the two extractions given `matrix(q)` correctly rounded to `f64`, as the
    /// general path computes them; `None` when `q` is not a unit quaternion.
    pub(super) fn errors(&self) -> Option<(Option<f64>, Option<f64>)> {
        let [x, y, z, w] = &self.num;
        let d2 = &self.den * &self.den;
        if x * x + y * y + z * z + w * w != d2 {
            return None;
        }
        // `geom::matrix` as written, every entry times `D²`.
        let two = |a: BigInt| a * 2u32;
        let m2 = [
            [
                &d2 - two(y * y + z * z),
                two(x * y - w * z),
                two(x * z + w * y),
            ],
            [
                two(x * y + w * z),
                &d2 - two(x * x + z * z),
                two(y * z - w * x),
            ],
            [
                two(x * z - w * y),
                two(y * z + w * x),
                &d2 - two(x * x + y * y),
            ],
        ];
        let m: Mat<f64> = Mat::from_rows3(m2.map(|row| row.map(|e| ratio_to_f64(&e, &d2))));
        let lec = geom::quat_from_matrix(&m)
            .ok()
            .and_then(|a| self.component_error(&a.q));
        let rob = geom::quat_from_matrix_robust(&m)
            .ok()
            .and_then(|a| self.component_error(&a));
        Some((lec, rob))
    }

    /// [`component_error`] against this quaternion.
    pub(super) fn component_error(&self, a: &Quat<f64>) -> Option<f64> {
        let got: Vec<BigRational> = a
            .to_array()
            .iter()
            .map(|x| BigRational::from_float(*x))
            .collect::<Option<_>>()?;
        let worst = |sign: i32| {
            got.iter()
                .zip(&self.num)
                .map(|(g, e)| {
                    // g − sign·e/D = (g_n D − sign·e g_d) / (g_d D)
                    let n = g.numer() * &self.den - e * g.denom() * sign;
                    ratio_to_f64(&n, &(g.denom() * &self.den)).abs()
                })
                .fold(0.0, f64::max)
        };
        Some(worst(1).min(worst(-1)))
    }
}

/// The angle of the rotation from `a` to `b`, in radians, in `[0, π]`.
pub(super) fn rotation_angle(a: &Quat<f64>, b: &Quat<f64>) -> f64 {
    let r = a.conj() * b.clone();
    let s = r.vector().norm2().sqrt();
    2.0 * s.atan2(r.w.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_points_in_integers_are_those_of_rational_arithmetic() {
        let general = |t: &BigRational| {
            let t = Q::from_big(t.clone());
            let t2 = t.mul(&t);
            let d = Q::ONE.add(&t2);
            (
                Q::ONE.sub(&t2).div(&d).unwrap_or(Q::ONE),
                Q::int(2).mul(&t).div(&d).unwrap_or(Q::ZERO),
            )
        };
        let mut compared = 0;
        for k in -400..=400 {
            let x = (f64::from(k) * 0.0039).tan().clamp(-1.0, 1.0);
            for x in [x, x / 3.0, x * 1e-9] {
                let t = BigRational::from_float(x).unwrap_or_else(BigRational::zero);
                if let Some(fast) = circle_of_dyadic(&t) {
                    assert_eq!(fast, general(&t), "{x}");
                    compared += 1;
                }
            }
        }
        // Integers (0 and ±1) take the general path.
        for x in [0.0, 1.0, -1.0] {
            let t = BigRational::from_float(x).unwrap_or_else(BigRational::zero);
            assert!(circle_of_dyadic(&t).is_none());
        }
        assert!(compared > 2000, "{compared}");
    }

    #[test]
    fn circle_points_are_on_the_circle_and_near_the_angle() {
        for k in -20..=20 {
            let phi = f64::from(k) * 0.37;
            let (c, s) = circle_point(phi);
            assert!(c.mul(&c).add(&s.mul(&s)).is_one());
            let f = |x: &Q| crate::num::rational_to_f64(&x.to_big());
            let got = f(&s).atan2(f(&c));
            let d = (got - phi).rem_euclid(2.0 * PI);
            assert!(d.min(2.0 * PI - d) < 1e-12, "{phi} {got}");
        }
    }

    /// The unit quaternion `(sin(φ/2) u, cos(φ/2))` at the rational point `(c, s)` of the
    /// circle for `φ/2`, `u` a rational unit vector.
    fn rational_rotation(phi: f64, u: [i64; 4]) -> Quat<Ex> {
        let (c, s) = circle_point(phi / 2.0);
        let n = Q::int(u[3]);
        let part = |k: usize| Ex::rational(s.mul(&Q::int(u[k])).div(&n).unwrap_or(Q::ZERO));
        Quat::new(part(0), part(1), part(2), Ex::rational(c))
    }

    #[test]
    fn integer_extraction_errors_are_the_exact_ones() {
        // The lecture's path towards a half turn (the lecture's extraction refuses near the
        // end), a path about a coordinate axis, and one through the identity.
        let (mut compared, mut refused) = (0, 0);
        for (u, from, to) in [
            ([2, 3, 6, 7], 90.0, 180.0),
            ([0, 0, 1, 1], -180.0, 180.0),
            ([1, 4, 8, 9], 0.0, 360.0),
        ] {
            for k in 0..=64 {
                let phi = (from + (to - from) * f64::from(k) / 64.0f64).to_radians();
                let q = rational_rotation(phi, u);
                let fast = RationalQuat::of(&q).and_then(|r| r.errors());
                assert_eq!(fast, Some(extraction_errors(&q)), "{u:?} at {phi}");
                compared += 1;
                refused += usize::from(fast.is_some_and(|e| e.0.is_none()));
            }
        }
        assert_eq!(compared, 195);
        assert!(refused > 0, "some sample near a half turn is refused");
        // Not a unit quaternion: the general path reports it.
        let half = Ex::rational(Q::ratio(1, 2));
        let q = Quat::new(
            half.clone(),
            half.clone(),
            half.clone(),
            half.clone() + Ex::one(),
        );
        assert!(RationalQuat::of(&q).is_some_and(|r| r.errors().is_none()));
    }

    #[test]
    fn the_rotation_angle_is_twice_the_half_angle() {
        let q = Quat::new(0.0, 0.0, (0.3f64).sin(), (0.3f64).cos());
        assert!((rotation_angle(&Quat::one(), &q) - 0.6).abs() < 1e-12);
        let neg = Quat::new(-q.x, -q.y, -q.z, -q.w);
        assert!((rotation_angle(&Quat::one(), &neg) - 0.6).abs() < 1e-12);
    }
}
