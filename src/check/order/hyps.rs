//! The hypotheses a certificate search is given besides the order assumptions as written: the
//! sign conditions of the angle ranges in force at the statement's base of each angle (and of
//! their common parts), and the true facts of the numbers the context uses (an angle as a number
//! within its ranges, the bounds of π, the range of a scaled angle `t·θ`).

use crate::check::ranges::{CondKind, RangeSrc};
use crate::check::scope::Checker;
use crate::exact::ctx::{split_scaled_angle, GenKind, PI_NAME};
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::poly::{Poly, Var};
use crate::lang::ast::{Expr, ExprKind};
use crate::lang::domain::ExactDomain;
use crate::lang::eval::{AngleVal, Domain, Value};
use crate::order::sos::Hyp;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

/// `p` times a positive numeric radical `r` that every term of `p` has to the first power
/// (`(√2/2)(cos φ - sin φ)` becomes `cos φ - sin φ`): the same sign, and a certificate no
/// longer needs the radical as a coefficient.
fn without_common_radical(ctx: &crate::exact::ctx::Ctx, p: Poly) -> Poly {
    for v in p.vars() {
        let radical = ctx
            .gen(v)
            .is_some_and(|g| g.kind == crate::exact::ctx::GenKind::NumRadical);
        if radical && p.terms().all(|t| t.exp(v) == 1) {
            if let Ok(q) = ctx.mul(&p, &Poly::var(v)) {
                return q;
            }
        }
    }
    p
}

/// A multiple of π as text (`π/2`, `π`, `2π/3`, `0`).
fn pi_text(r: &BigRational) -> String {
    if r.is_zero() {
        return "0".into();
    }
    let (n, d) = (r.numer(), r.denom());
    let num = if n.is_one() {
        "π".to_string()
    } else if *n == -BigInt::one() {
        "-π".to_string()
    } else {
        format!("{n}π")
    };
    if d.is_one() {
        num
    } else {
        format!("{num}/{d}")
    }
}

impl Checker<'_> {
    /// The sign conditions of the ranges in force at the statement's bases, with the line of
    /// each range and how the condition reads; and the ranges that cannot be evaluated in the
    /// statement (their line and why). Under a substitution for the angle, a constant angle is
    /// compared with the range's bounds as a number (the condition `1 ≥ 0` inside, `-1 ≥ 0`
    /// outside), and an angle expression is put into the conditions.
    #[allow(clippy::type_complexity)]
    pub(super) fn range_hyps(&mut self) -> (Vec<(Hyp, (usize, String))>, Vec<(usize, String)>) {
        let mut out = Vec::new();
        let mut failed = Vec::new();
        // Each range, and where an angle has several, all of them together: on the circle
        // of a base their arcs may meet in more than the angles that lie in all of them
        // (`0° ≤ θ ≤ 270°` and `180° ≤ θ ≤ 450°` both hold at the base of 45° only for
        // different θ), so their common part is a condition too.
        let mut ranges = self.sec.ranges.clone();
        let mut angles: Vec<String> = ranges.iter().map(|r| r.angle.clone()).collect();
        angles.sort();
        angles.dedup();
        for a in angles {
            if self.sec.ranges.iter().filter(|r| r.angle == a).count() > 1 {
                ranges.extend(self.range_meet(&a));
            }
        }
        for r in ranges {
            let (o, f) = self.hyps_of_range(&r);
            out.extend(o);
            failed.extend(f);
        }
        (out, failed)
    }

    /// The sign conditions of one range at the statement's base of its angle (as
    /// [`Checker::range_hyps`]), and why it cannot be evaluated where it cannot.
    #[allow(clippy::type_complexity)]
    fn hyps_of_range(
        &mut self,
        r: &RangeSrc,
    ) -> (Vec<(Hyp, (usize, String))>, Vec<(usize, String)>) {
        let ctx = self.sec.ctx.clone();
        let mut out = Vec::new();
        let mut failed = Vec::new();
        {
            let substituted = self.env.substs.iter().any(|(t, _)| *t == r.angle);
            // The angle's value under the substitutions in force.
            let image = if substituted {
                let e = Expr::new(
                    ExprKind::Name(r.angle.clone()),
                    crate::lang::diag::Span::default(),
                );
                match self.eval_exact(&e) {
                    Ok(Value::Angle(a)) => Some(a),
                    _ => {
                        failed.push((
                            r.line,
                            format!(
                                "the range `{}` does not evaluate under the substitution for {}, which is not an angle there",
                                r.text(),
                                r.angle
                            ),
                        ));
                        return (out, failed);
                    }
                }
            } else {
                None
            };
            if let Some(a) = image.as_ref().filter(|a| a.terms.is_empty()) {
                let inside = r.contains(&a.pi);
                let label = r.text();
                out.push((
                    Hyp {
                        poly: Poly::int(if inside { 1 } else { -1 }),
                        strict: false,
                        label: label.clone(),
                    },
                    (r.line, label),
                ));
                return (out, failed);
            }
            let d = match self.dens.get(&r.angle) {
                Some(&d) => d,
                None if substituted => 1,
                None => return (out, failed),
            };
            for c in r.conditions(d) {
                // The condition's angle `k θ + c π`, with θ's image put in.
                let angle = match &image {
                    None => c.angle.clone(),
                    Some(v) => {
                        let k = c.angle.terms.get(&r.angle).cloned().unwrap_or_default();
                        let mut terms = std::collections::BTreeMap::new();
                        for (n, x) in &v.terms {
                            let e = terms.entry(n.clone()).or_insert_with(BigRational::zero);
                            *e += x * &k;
                        }
                        terms.retain(|_, x: &mut BigRational| !x.is_zero());
                        AngleVal {
                            terms,
                            pi: &c.angle.pi + &v.pi * &k,
                        }
                    }
                };
                let mut dom = ExactDomain::new(ctx.clone(), self.dens.clone());
                let value = with_ctx(&ctx, || -> Option<Ex> {
                    let (cos, sin) = dom.trig(&angle).ok()?;
                    Some(match &c.kind {
                        CondKind::Sin => sin,
                        CondKind::OneMinusCos => <Ex as crate::scalar::Scalar>::one() - cos,
                        CondKind::CosAbove(k) => {
                            let (ck, _) = dom
                                .trig(&AngleVal {
                                    terms: Default::default(),
                                    pi: k.clone(),
                                })
                                .ok()?;
                            cos - ck
                        }
                    })
                });
                // Under a substitution the condition is named with it.
                let label = match &image {
                    None => c.label.clone(),
                    Some(_) => {
                        let value = self
                            .env
                            .substs
                            .iter()
                            .rev()
                            .find(|(t, _)| *t == r.angle)
                            .map(|(_, v)| crate::lang::to_source(v))
                            .unwrap_or_default();
                        format!("{} with {} = {value}", c.label, r.angle)
                    }
                };
                match value.and_then(|v| crate::order::sign_poly(&ctx, &v)) {
                    Some(p) => {
                        let p = without_common_radical(&ctx, p);
                        let reads = format!("{label} {} 0", if c.strict { ">" } else { "≥" });
                        out.push((
                            Hyp {
                                poly: p,
                                strict: c.strict,
                                label,
                            },
                            (r.line, reads),
                        ));
                    }
                    // A condition left out would let a point outside the range refute a step.
                    None => failed.push((
                        r.line,
                        format!(
                            "the condition {label} of the range `{}` does not evaluate here",
                            r.text()
                        ),
                    )),
                }
            }
        }
        (out, failed)
    }

    /// Adds to the order hypotheses of the statement the true facts about numbers that its
    /// context uses: for each angle θ used as a number (its `AngleValue` generator) and each
    /// range in force for it, `θ - lo·π ≥ 0` and `hi·π - θ ≥ 0` (strict where the end is, a
    /// side that was not written left out); and where π is used as a number (directly, by an
    /// angle as a number or a bound), `π - 333/106 > 0` and `355/113 - π > 0`.
    pub(super) fn number_hyps(&mut self) {
        let ctx = self.sec.ctx.clone();
        let gens = ctx.gens();
        let used: Vec<(Var, String)> = gens
            .iter()
            .enumerate()
            .filter_map(|(i, g)| match &g.kind {
                GenKind::AngleValue { angle } if angle != PI_NAME => {
                    Some((i as Var, angle.clone()))
                }
                _ => None,
            })
            .collect();
        let mut new: Vec<(Hyp, (usize, String))> = Vec::new();
        for (v, a) in &used {
            for r in self.sec.ranges.iter().filter(|r| &r.angle == a) {
                let Ok(pi) = ctx.angle_value(PI_NAME) else {
                    continue;
                };
                let pi = Poly::var(pi);
                let th = Poly::var(*v);
                let q = |k: &BigRational| crate::exact::coeff::Q::from_big(k.clone());
                let mut push = |poly: Poly, strict: bool, label: String| {
                    let reads = format!("{label} {} 0", if strict { ">" } else { "≥" });
                    new.push((
                        Hyp {
                            poly,
                            strict,
                            label,
                        },
                        (r.line, reads),
                    ));
                };
                if !r.lo_unbounded {
                    let label = if r.lo.is_zero() {
                        a.clone()
                    } else if r.lo.is_negative() {
                        format!("{a} + {}", pi_text(&-r.lo.clone()))
                    } else {
                        format!("{a} - {}", pi_text(&r.lo))
                    };
                    push(th.sub(&pi.scale(&q(&r.lo))), r.lo_strict, label);
                }
                if !r.hi_unbounded {
                    let label = format!("{} - {a}", pi_text(&r.hi));
                    push(pi.scale(&q(&r.hi)).sub(&th), r.hi_strict, label);
                }
            }
        }
        // A scaled angle `t·θ` whose scalar is bounded by the order assumptions (linear in
        // `t` alone) and whose angle is π or has a range with both ends: `t·θ` lies between
        // the products of the bounds, a range of its own (at most a full turn wide), whose
        // sign conditions on the base of `t·θ` are true facts.
        let scaled: Vec<String> = gens
            .iter()
            .filter_map(|g| match &g.kind {
                GenKind::Cos { angle, .. } if split_scaled_angle(angle).is_some() => {
                    Some(angle.clone())
                }
                _ => None,
            })
            .collect();
        for name in scaled {
            if let Some(r) = self.scaled_range(&name) {
                new.extend(self.hyps_of_range(&r).0);
            }
        }
        if let Some(pi) = ctx.lookup(PI_NAME) {
            let pi = Poly::var(pi);
            let c = |n: i64, d: i64| Poly::constant(crate::exact::coeff::Q::ratio(n, d));
            new.push((
                Hyp {
                    poly: pi.sub(&c(333, 106)),
                    strict: true,
                    label: "π - 333/106".into(),
                },
                (0, "π > 333/106".into()),
            ));
            new.push((
                Hyp {
                    poly: c(355, 113).sub(&pi),
                    strict: true,
                    label: "355/113 - π".into(),
                },
                (0, "π < 355/113".into()),
            ));
        }
        for (h, info) in new {
            if !self.sec.order.iter().any(|o| o.poly == h.poly) {
                self.sec.order.push(h);
                self.sec.order_info.push(info);
            }
        }
    }

    /// The range of a scaled angle `t·θ` that the bounds of `t` and the range of `θ` give.
    fn scaled_range(&self, name: &str) -> Option<RangeSrc> {
        let (t, th) = split_scaled_angle(name)?;
        let ctx = &self.sec.ctx;
        let tv = ctx.lookup(t)?;
        // The bounds of t from the order assumptions linear in t alone.
        let mut lo: Option<(BigRational, bool, usize)> = None;
        let mut hi: Option<(BigRational, bool, usize)> = None;
        for (h, info) in self.sec.order.iter().zip(&self.sec.order_info) {
            if h.poly.vars() != vec![tv] || h.poly.total_degree() != 1 {
                continue;
            }
            let (mut a, mut b) = (BigRational::zero(), BigRational::zero());
            for term in h.poly.terms() {
                if term.is_constant() {
                    b = term.coeff.to_big();
                } else {
                    a = term.coeff.to_big();
                }
            }
            if a.is_zero() {
                continue;
            }
            // a t + b ≥ 0: t ≥ -b/a for a > 0, t ≤ -b/a for a < 0.
            let root = -b / &a;
            let entry = (root.clone(), h.strict, info.0);
            if a.is_positive() {
                if lo.as_ref().is_none_or(|(l, _, _)| root > *l) {
                    lo = Some(entry);
                }
            } else if hi.as_ref().is_none_or(|(u, _, _)| root < *u) {
                hi = Some(entry);
            }
        }
        let ((tl, _, line), (th_, _, _)) = (lo?, hi?);
        let (al, ah) = if th == PI_NAME {
            (BigRational::one(), BigRational::one())
        } else {
            let r = self
                .sec
                .ranges
                .iter()
                .filter(|r| r.angle == th && !r.lo_unbounded && !r.hi_unbounded)
                .min_by(|a, b| (&a.hi - &a.lo).cmp(&(&b.hi - &b.lo)))?;
            (r.lo.clone(), r.hi.clone())
        };
        // The extremes of t·θ over the closed box: closed ends (the closure of the set, so the
        // facts hold whether or not the ends of t and θ are strict).
        let corners = [&tl * &al, &tl * &ah, &th_ * &al, &th_ * &ah];
        let min = corners.iter().min()?.clone();
        let max = corners.iter().max()?.clone();
        let (lo_strict, hi_strict) = (false, false);
        if &max - &min > BigRational::from_integer(BigInt::from(2)) || max == min {
            return None;
        }
        Some(RangeSrc {
            angle: name.to_string(),
            lo: min,
            lo_strict,
            hi: max,
            hi_strict,
            lo_unbounded: false,
            hi_unbounded: false,
            line,
        })
    }
}
