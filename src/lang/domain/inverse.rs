//! The angles of the inverse trigonometric functions in the exact domains: recognising an
//! exact number of degrees from a numeric cosine and sine, finding the angle of the statement
//! whose cosine and sine (or the one the function reads) the arguments give, and moving it into
//! the principal range where the ranges in force allow (`atan2(sin θ, cos θ) = θ` for
//! `-180° < θ ≤ 180°`), else naming the principal value at that angle (a generator whose value
//! at a point in degrees follows from the angle's) or, where no angle of the statement fits,
//! an angle known only by its cosine and sine. The names are `crate::exact::inverse`'s.

use super::{cmul, ExactDomain};
use crate::exact::ex::{Ex, ZeroDecision};
use crate::exact::inverse::{self as inv, Named, Rule};
use crate::exact::trig;
use crate::lang::eval::{AngleVal, DomainError, Fixes, Inverse};
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::BTreeMap;

fn int(k: i64) -> BigRational {
    BigRational::from_integer(BigInt::from(k))
}

/// `a` with every exact inverse-function term (`∠=d`) moved into its multiple of π.
pub(crate) fn fold_exact(a: &AngleVal) -> AngleVal {
    let mut out = AngleVal {
        terms: BTreeMap::new(),
        pi: a.pi.clone(),
    };
    for (n, c) in &a.terms {
        match inv::parse_name(n) {
            Some(Named::Exact(d)) => out.pi += c * d / int(180),
            _ => {
                out.terms.insert(n.clone(), c.clone());
            }
        }
    }
    out
}

/// `a` as its part in declared angles and π, and its other inverse-function terms.
pub(super) fn split(a: &AngleVal) -> (AngleVal, Vec<(String, BigRational)>) {
    let mut plain = fold_exact(a);
    let extra: Vec<(String, BigRational)> = plain
        .terms
        .iter()
        .filter(|(n, _)| inv::is_inverse_name(n))
        .map(|(n, c)| (n.clone(), c.clone()))
        .collect();
    plain.terms.retain(|n, _| !inv::is_inverse_name(n));
    (plain, extra)
}

/// The angle of the statement a wrapped `atan2` name stands for modulo whole turns (its cosine
/// and sine are that angle's); `None` for other names.
pub(super) fn expansion(name: &str) -> Option<AngleVal> {
    match inv::parse_name(name)? {
        Named::Wrapped {
            rule: Rule::Atan2,
            coef,
            offset,
            angle,
        } => Some(AngleVal {
            terms: [(angle, coef)].into_iter().collect(),
            pi: offset,
        }),
        _ => None,
    }
}

/// `z · (c + i s)^k` for an integer `k` of at most 64.
pub(super) fn times_power(
    z: (Ex, Ex),
    base: (Ex, Ex),
    k: &BigRational,
) -> Result<(Ex, Ex), DomainError> {
    let n = k
        .is_integer()
        .then(|| k.to_integer().to_i64())
        .flatten()
        .filter(|n| n.unsigned_abs() <= 64)
        .ok_or_else(|| {
            DomainError::Angle(
                "an angle given by an inverse trigonometric function is exact inside `sin` and `cos` only in whole multiples up to 64 (its half has no cosine written in its arguments)".into(),
            )
        })?;
    let b = (base.0, if n < 0 { -base.1 } else { base.1 });
    let mut z = z;
    for _ in 0..n.unsigned_abs() {
        z = cmul(z, b.clone());
    }
    Ok(z)
}

/// The message for an inverse-function angle used where only its cosine and sine are known.
pub(super) const NOT_A_NUMBER: &str = "an angle given by an inverse trigonometric function is used as a number, but its value in radians is not known here: it is exact where it is a rational number of degrees, or where its arguments are the cosine and sine of an angle of the statement (atan2(sin θ, cos θ)); compare cosines and sines instead";

/// An angle of exactly `deg` degrees, as an inverse function's value.
fn exact_angle(deg: &BigRational) -> AngleVal {
    AngleVal {
        terms: [(inv::exact_name(deg), BigRational::one())]
            .into_iter()
            .collect(),
        pi: BigRational::zero(),
    }
}

fn is_zero(x: &Ex) -> bool {
    matches!(x.zero_decision(), Ok(ZeroDecision::Zero))
}

/// The number of degrees in `(-180°, 180°]` whose exact cosine and sine are `cos` and `sin`
/// (numbers), among the multiples of 3° halved up to four times and the whole degrees: the
/// `f64` angle proposes each candidate, the exact zero test accepts it.
fn recognise(ctx: &std::rc::Rc<crate::exact::ctx::Ctx>, cos: &Ex, sin: &Ex) -> Option<BigRational> {
    let mut f = sin.to_f64().atan2(cos.to_f64()).to_degrees();
    if !f.is_finite() {
        return None;
    }
    if f <= -180.0 {
        f += 360.0;
    }
    let mut cands: Vec<BigRational> = Vec::new();
    for den in [1i64, 2, 4, 8, 16] {
        let step = BigRational::new(BigInt::from(3), BigInt::from(den));
        let k = (f * den as f64 / 3.0).round();
        cands.push(step * BigRational::from_integer(BigInt::from(k as i64)));
    }
    cands.push(int(f.round() as i64));
    let mut seen: Vec<BigRational> = Vec::new();
    for d in cands {
        if seen.contains(&d) || (d.to_f64().unwrap_or(f64::NAN) - f).abs() > 1e-6 {
            continue;
        }
        seen.push(d.clone());
        let d = if d <= int(-180) { d + int(360) } else { d };
        let Ok((c, s)) = trig::cos_sin_degrees(ctx, &d) else {
            continue;
        };
        if is_zero(&(Ex::poly(ctx, c) - cos.clone())) && is_zero(&(Ex::poly(ctx, s) - sin.clone()))
        {
            return Some(d);
        }
    }
    None
}

/// `a` with the marker term of an inverse function's value (`∠=0`, zero degrees): an angle
/// compared with another is compared as a number where either carries one.
fn marked(mut a: AngleVal) -> AngleVal {
    a.terms
        .insert(inv::exact_name(&BigRational::zero()), BigRational::one());
    a
}

impl ExactDomain {
    /// [`crate::lang::eval::Domain::inverse_angle`] in the exact domain.
    pub(super) fn inverse_exact(
        &mut self,
        cos: &Ex,
        sin: &Ex,
        f: Inverse,
    ) -> Result<AngleVal, DomainError> {
        if let Some(e) = cos.err().or(sin.err()) {
            return Err(e.clone().into());
        }
        if cos.is_numeric() && sin.is_numeric() {
            if let Some(d) = recognise(&self.ctx, cos, sin) {
                return Ok(exact_angle(&d));
            }
        } else if let Some(a) = self.statement_angle(cos, sin, f)? {
            return Ok(a);
        }
        let name = inv::symbolic_name(self.derived.len());
        self.derived
            .push((name.clone(), (cos.clone(), sin.clone())));
        Ok(AngleVal {
            terms: [(name, BigRational::one())].into_iter().collect(),
            pi: BigRational::zero(),
        })
    }

    /// An angle `A = c θ + o π` of the statement (θ a declared angle of its trigonometry,
    /// `c = ±1, ±1/2`, `o` a multiple of a quarter turn) whose cosine and sine (or the
    /// one the function reads) are `cos` and `sin`: the value moved into the principal range
    /// where θ's range keeps it in one piece of the rule, else the principal value at `A`.
    fn statement_angle(
        &mut self,
        cos: &Ex,
        sin: &Ex,
        f: Inverse,
    ) -> Result<Option<AngleVal>, DomainError> {
        let mut names: Vec<String> = self
            .dens
            .keys()
            .filter(|n| !n.contains('·') && !inv::is_inverse_name(n))
            .cloned()
            .collect();
        names.sort();
        names.dedup();
        let half = BigRational::new(BigInt::one(), BigInt::from(2));
        let coefs = [int(1), int(-1), half.clone(), -half.clone()];
        let offsets = [int(0), half.clone(), -half, int(1)];
        for theta in &names {
            for c in &coefs {
                for o in &offsets {
                    let a = AngleVal {
                        terms: [(theta.clone(), c.clone())].into_iter().collect(),
                        pi: o.clone(),
                    };
                    let Ok((ca, sa)) = crate::lang::eval::Domain::trig(self, &a) else {
                        continue;
                    };
                    let same = match f.fixes() {
                        Fixes::Both => is_zero(
                            &(cos.clone() * ca.clone() + sin.clone() * sa.clone() - Ex::one()),
                        ),
                        Fixes::Cos => is_zero(&(cos.clone() - ca.clone())),
                        Fixes::Sin => is_zero(&(sin.clone() - sa.clone())),
                    };
                    if !same {
                        continue;
                    }
                    return Ok(Some(self.principal_at(theta, c, o, f, (cos, sin))));
                }
            }
        }
        Ok(None)
    }

    /// The principal value of `f` at `c θ + o π`: a multiple of θ plus a constant where θ's
    /// range pins the piece of the rule, else the wrapped name (with the cosine and sine of
    /// the value recorded for `sin` and `cos`).
    fn principal_at(
        &mut self,
        theta: &str,
        c: &BigRational,
        o: &BigRational,
        f: Inverse,
        (cos, sin): (&Ex, &Ex),
    ) -> AngleVal {
        let rule = f.rule();
        if let Some((lo, hi)) = self.ranges.get(theta) {
            let (lo_open, hi_open) = self
                .range_open
                .get(theta)
                .copied()
                .unwrap_or((false, false));
            let deg = int(180);
            let (mut l, mut h) = (c * lo * &deg + o * &deg, c * hi * &deg + o * &deg);
            let (mut lo_o, mut hi_o) = (lo_open, hi_open);
            if c.is_negative() {
                std::mem::swap(&mut l, &mut h);
                std::mem::swap(&mut lo_o, &mut hi_o);
            }
            if let Some((sign, shift)) = rule.pinned(&l, lo_o, &h, hi_o) {
                let s = int(sign);
                return marked(AngleVal {
                    terms: [(theta.to_string(), &s * c)].into_iter().collect(),
                    pi: &s * o + shift / deg,
                });
            }
        }
        let name = inv::wrapped_name(rule, c, o, theta);
        self.derived
            .push((name.clone(), (cos.clone(), sin.clone())));
        AngleVal {
            terms: [(name, BigRational::one())].into_iter().collect(),
            pi: BigRational::zero(),
        }
    }
}

/// [`crate::lang::eval::Domain::inverse_angle`] in `f64`: the angle of the pair, in radians.
pub(super) fn inverse_f64(cos: f64, sin: f64) -> AngleVal {
    let mut phi = sin.atan2(cos);
    if phi <= -std::f64::consts::PI {
        phi += 2.0 * std::f64::consts::PI;
    }
    let pi = BigRational::from_float(phi / std::f64::consts::PI).unwrap_or_default();
    marked(AngleVal {
        terms: BTreeMap::new(),
        pi,
    })
}

/// [`crate::lang::eval::Domain::inverse_angle`] at a rational point: exact where the value is
/// a rational number of degrees.
pub(super) fn inverse_at_point(
    ctx: &std::rc::Rc<crate::exact::ctx::Ctx>,
    cos: &Ex,
    sin: &Ex,
) -> Result<AngleVal, DomainError> {
    match recognise(ctx, cos, sin) {
        Some(d) => Ok(exact_angle(&d)),
        None => Err(DomainError::Unsupported(
            "an inverse trigonometric function whose value is not a rational number of degrees is not evaluated at rational points",
        )),
    }
}
