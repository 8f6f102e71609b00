//! The evaluation domains: [`ExactDomain`] (generators of a context, `exact.rs`, with its
//! `slerp` through the statement's angles in `slerp.rs`), [`PointDomain`] (exact values at one
//! rational point of the assumption set, `point.rs`) and [`F64Domain`] (`f64` values at a
//! point, `float.rs`). This file holds what the two exact domains share: the cosine and sine
//! of an angle from its bases.

use super::eval::{AngleVal, DomainError};
use crate::exact::ctx::Ctx;
use crate::exact::ex::Ex;
use crate::exact::trig;
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{ToPrimitive, Zero};
use std::collections::HashMap;
use std::rc::Rc;

mod exact;
mod float;
mod inverse;
mod point;
mod slerp;

pub use exact::ExactDomain;
pub use float::F64Domain;
pub(crate) use inverse::fold_exact;
pub use point::PointDomain;

fn cmul(a: (Ex, Ex), b: (Ex, Ex)) -> (Ex, Ex) {
    let re = a.0.clone() * b.0.clone() - a.1.clone() * b.1.clone();
    let im = a.0 * b.1 + a.1 * b.0;
    (re, im)
}

/// The cosine and sine of an angle's base `θ/d`.
type BaseOf<'a> = dyn FnMut(&str, u32) -> Result<(Ex, Ex), DomainError> + 'a;

/// `(cos, sin)` of an angle `Σ cᵢ θᵢ + r π` exactly: each declared angle through its base
/// `θ/d` (`base(θ, d)` gives the base's cosine and sine), `cos(kθ/d) + i sin(kθ/d) = (c + i s)^k`,
/// and the constant part through the exact special values in `ctx`.
pub(super) fn trig_of(
    a: &AngleVal,
    dens: &HashMap<String, u32>,
    ctx: &Rc<Ctx>,
    base: &mut BaseOf<'_>,
) -> Result<(Ex, Ex), DomainError> {
    let mut z = (Ex::one(), Ex::zero());
    for (name, c) in &a.terms {
        let d = dens.get(name).copied().unwrap_or(1);
        if d > 64 {
            return Err(DomainError::Angle(format!(
                "the angle {name} appears with denominators whose least common multiple is {d}; at most 64 is supported in one statement"
            )));
        }
        let k = c * BigRational::from_integer(BigInt::from(d));
        if !k.is_integer() {
            return Err(DomainError::Angle(format!(
                "the angle {name} is used with a denominator that the statement's scan did not see (its base is {name}/{d}); write that angle out in the statement"
            )));
        }
        let k = k
            .to_integer()
            .to_i64()
            .ok_or_else(|| DomainError::Angle("an angle multiple is too large".into()))?;
        if k.unsigned_abs() > 64 {
            return Err(DomainError::Angle(
                "an angle multiple above 64 is not supported".into(),
            ));
        }
        let (cb, sb) = base(name, d)?;
        let b = (cb, if k < 0 { -sb } else { sb });
        for _ in 0..k.unsigned_abs() {
            z = cmul(z, b.clone());
        }
    }
    if !a.pi.is_zero() {
        let deg = trig::pi_multiple_to_degrees(&a.pi);
        let (c, s) = trig::cos_sin_degrees(ctx, &deg)?;
        z = cmul(z, (Ex::poly(ctx, c), Ex::poly(ctx, s)));
    }
    Ok(z)
}
