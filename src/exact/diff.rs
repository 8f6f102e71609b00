//! Derivatives of exact values.
//!
//! Differentiation with respect to a free symbol or an angle is a derivation `D` of the tower:
//! it is fixed by its values on the generators, and it is well defined on the quotient ring
//! because it maps every relation `g² = r` into the ideal (`D(g² - r) = 2 g D(g) - D(r)`, which
//! vanishes for the values below). For an angle θ with base `c = cos(θ/d)`, `s = sin(θ/d)`:
//! `D(c) = -s/d`, `D(s) = c/d`, and the angle used as a plain number has `D = 1`. A symbolic
//! radical `g = √r` has `D(g) = D(r) / (2 g)` (with the side condition `r ≠ 0` the division
//! records), the last component of a unit vector `x_n` has `D(x_n) = -Σ x_i D(x_i) / x_n`, and
//! numeric radicals and unknown signs are constants. The angle `t θ` of a scalar times an angle
//! has `D_t cos(tθ/d) = -θ sin(tθ/d)/d` (θ in radians, an angle value; π for `t π`) and
//! `D_θ cos(tθ/d) = -t sin(tθ/d)/d`, and likewise for its sine; the relation `s² = 1 - c²` maps
//! into the ideal as for every base.

use super::coeff::Q;
use super::ctx::{split_scaled_angle, Ctx, ExactError, GenKind, InternalError};
use super::ex::Ex;
use super::poly::{Poly, Var};
use crate::scalar::Scalar;
use std::collections::HashMap;
use std::rc::Rc;

/// What a derivative is taken with respect to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wrt<'a> {
    /// A free real symbol (the name of a declared scalar).
    Symbol(&'a str),
    /// A declared angle (in radians).
    Angle(&'a str),
}

/// The derivation on one context, with the derivatives of generators memoised.
struct Derivation<'a> {
    ctx: Rc<Ctx>,
    wrt: Wrt<'a>,
    memo: HashMap<Var, Ex>,
}

impl Derivation<'_> {
    /// `D(g)` for the generator `v`.
    fn gen(&mut self, v: Var) -> Ex {
        if let Some(d) = self.memo.get(&v) {
            return d.clone();
        }
        let d = self.gen_uncached(v);
        self.memo.insert(v, d.clone());
        d
    }

    fn gen_uncached(&mut self, v: Var) -> Ex {
        let Some(g) = self.ctx.gen(v) else {
            return Ex::zero();
        };
        match (&g.kind, self.wrt) {
            (GenKind::AngleValue { angle }, _) if crate::exact::inverse::is_inverse_name(angle) => {
                Ex::error(ExactError::UnsupportedAngle(
                    "the derivative of an inverse trigonometric function used as a number is not taken".into(),
                ))
            }
            (GenKind::Free, Wrt::Symbol(x)) if g.name == x => Ex::one(),
            (GenKind::AngleValue { angle }, Wrt::Angle(a)) if angle == a => Ex::one(),
            // The angle `t θ` (or `t π`): `D cos(tθ/d) = -D(tθ)/d sin(tθ/d)` with
            // `D_t(tθ) = θ` (in radians, or π) and `D_θ(tθ) = t`.
            (GenKind::Cos { angle, den }, _) if scaled_inner(angle, self.wrt).is_some() => {
                let (Some(inner), Ok((_, s))) = (
                    scaled_inner(angle, self.wrt),
                    self.ctx.angle_base(angle, *den),
                ) else {
                    return Ex::error(ExactError::Internal(InternalError::ScaledAngleWithoutBase));
                };
                match inner(&self.ctx) {
                    Ok(k) => -(k * Ex::gen(&self.ctx, s)).div(Ex::from_int(i64::from(*den))),
                    Err(e) => Ex::error(e),
                }
            }
            (GenKind::Sin { angle, den, cos }, _) if scaled_inner(angle, self.wrt).is_some() => {
                let Some(inner) = scaled_inner(angle, self.wrt) else {
                    return Ex::zero();
                };
                match inner(&self.ctx) {
                    Ok(k) => (k * Ex::gen(&self.ctx, *cos)).div(Ex::from_int(i64::from(*den))),
                    Err(e) => Ex::error(e),
                }
            }
            (GenKind::Cos { angle, den }, Wrt::Angle(a)) if angle == a => {
                match self.ctx.angle_base(angle, *den) {
                    Ok((_, s)) => -(Ex::gen(&self.ctx, s).div(Ex::from_int(i64::from(*den)))),
                    Err(e) => Ex::error(e),
                }
            }
            (GenKind::Sin { angle, den, cos }, Wrt::Angle(a)) if angle == a => {
                Ex::gen(&self.ctx, *cos).div(Ex::from_int(i64::from(*den)))
            }
            (GenKind::Unit { others }, _) => {
                let others = others.clone();
                let mut acc = Ex::zero();
                for o in others {
                    let d = self.gen(o);
                    if d.num().is_some_and(Poly::is_zero) {
                        continue;
                    }
                    acc = acc + Ex::gen(&self.ctx, o) * d;
                }
                if acc.num().is_some_and(Poly::is_zero) {
                    acc
                } else {
                    -(acc.div(Ex::gen(&self.ctx, v)))
                }
            }
            (GenKind::SymRadical, _) => match &g.rel {
                Some(r) => {
                    let dr = self.poly(r);
                    if dr.num().is_some_and(Poly::is_zero) {
                        dr
                    } else {
                        dr.div(Ex::from_int(2) * Ex::gen(&self.ctx, v))
                    }
                }
                None => Ex::error(ExactError::UndifferentiableRoot),
            },
            _ => Ex::zero(),
        }
    }

    /// `D(p)` for a polynomial over the context's generators: `Σ_v ∂p/∂v · D(v)`.
    fn poly(&mut self, p: &Poly) -> Ex {
        let mut acc = Ex::zero();
        for v in p.vars() {
            let dv = self.gen(v);
            if dv.num().is_some_and(Poly::is_zero) {
                continue;
            }
            let part = match partial(p, v) {
                Ok(q) => q,
                Err(e) => return Ex::error(e),
            };
            acc = acc + Ex::poly(&self.ctx, part) * dv;
        }
        acc
    }
}

/// The derivative of `t θ` (the angle named `angle`, see [`scaled_angle_name`]) with respect to
/// `wrt`, when it depends on it: `θ` as a radian number (the π generator for `t π`) for
/// `wrt = t`, the symbol `t` for `wrt = θ`.
///
/// [`scaled_angle_name`]: super::ctx::scaled_angle_name
#[allow(clippy::type_complexity)]
fn scaled_inner(
    angle: &str,
    wrt: Wrt<'_>,
) -> Option<Box<dyn Fn(&Rc<Ctx>) -> Result<Ex, ExactError>>> {
    let (t, theta) = split_scaled_angle(angle)?;
    let (t, theta) = (t.to_string(), theta.to_string());
    match wrt {
        Wrt::Symbol(x) if x == t => Some(Box::new(move |ctx: &Rc<Ctx>| {
            let v = ctx.angle_value(&theta)?;
            Ok(Ex::gen(ctx, v))
        })),
        Wrt::Angle(a) if a == theta => Some(Box::new(move |ctx: &Rc<Ctx>| {
            let v = ctx.free(&t)?;
            Ok(Ex::gen(ctx, v))
        })),
        _ => None,
    }
}

/// The formal partial derivative `∂p/∂v`.
fn partial(p: &Poly, v: Var) -> Result<Poly, ExactError> {
    let mut terms = Vec::new();
    for t in p.terms() {
        let e = t.exp(v);
        if e == 0 {
            continue;
        }
        let vars: Vec<(Var, u32)> = t
            .vars()
            .into_iter()
            .map(|(w, k)| if w == v { (w, k - 1) } else { (w, k) })
            .filter(|&(_, k)| k > 0)
            .collect();
        terms.push((vars, t.coeff.mul(&Q::int(i64::from(e)))));
    }
    Poly::from_terms(terms).map_err(ExactError::Limit)
}

/// The derivative of `x` with respect to `wrt`, with `x`'s side conditions.
pub fn derivative(x: &Ex, wrt: Wrt<'_>) -> Ex {
    if let Some(e) = x.err() {
        return Ex::error(e.clone());
    }
    let Some(ctx) = x.ctx().cloned() else {
        // A constant.
        return Ex::zero();
    };
    let (Some(num), Some(den)) = (x.num().cloned(), x.den().cloned()) else {
        return Ex::zero();
    };
    let mut d = Derivation {
        ctx: ctx.clone(),
        wrt,
        memo: HashMap::new(),
    };
    let dn = d.poly(&num);
    let out = if den.as_constant().is_some() {
        match den.as_constant() {
            Some(c) if c.is_one() => dn,
            _ => dn.div(Ex::poly(&ctx, den)),
        }
    } else {
        let dd = d.poly(&den);
        let n = Ex::poly(&ctx, num);
        let de = Ex::poly(&ctx, den);
        (dn * de.clone() - n * dd).div(de.clone() * de)
    };
    out.with_conds(x.conds())
}
