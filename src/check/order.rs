//! Order: order assumptions (`assume x ≥ 0`, `assume A > B`), inequality steps (`≤ < ≥ >`)
//! decided by exact certificates ([`crate::order::sos`]) or refuted at a witness point that
//! satisfies every assumption, and contradictory assumptions.

use super::checker::Checker;
use super::fmt::show_components;
use super::trace::*;
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::point::Point;
use crate::exact::poly::{Poly, Var};
use crate::lang::ast::{BinOp, Bound, DeclKind, Expr, ExprKind, Ident, Rel, Stmt};
use crate::lang::domain::ExactDomain;
use crate::lang::eval::{
    angle_coefficients, kind_name, AngleVal, Domain, DomainError, ErrorKind, EvalError, Value,
    PI_KEY,
};
use crate::order::sos::{certify_with, Budget, Certificate, Hyp, Opts, Search};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::HashMap;
use std::rc::Rc;

/// The largest half degree of the monomial bases a certificate search tries.
pub(super) const MAX_CERT_DEGREE: u32 = 3;
/// How many points of the assumption set are kept to refute certificate searches quickly.
const SAMPLE_POINTS: u64 = 6;
/// The work budget of deciding one inequality step: every certificate search it makes (the
/// cheap ones, the Gram matrices of growing degree, the proof that a strict inequality is
/// never an equality) shares it, so a step ends in bounded time, the same on every machine.
pub(super) const STEP_WORK: u64 = 1_500_000_000;
/// The work budget of the search for a contradiction among the order assumptions.
pub(super) const CONTRADICTION_WORK: u64 = 1_000_000_000;

/// An order assumption: `expr > 0` (`strict`) or `expr ≥ 0`, its line and its source text.
#[derive(Clone, Debug)]
pub(super) struct OrderSrc {
    pub(super) expr: Expr,
    pub(super) strict: bool,
    pub(super) line: usize,
    pub(super) text: String,
}

/// An angle range `lo ≤ θ ≤ hi` in force, its bounds as multiples of π (`hi - lo ≤ 2`).
#[derive(Clone, Debug)]
pub(super) struct RangeSrc {
    pub(super) angle: String,
    pub(super) lo: BigRational,
    pub(super) lo_strict: bool,
    pub(super) hi: BigRational,
    pub(super) hi_strict: bool,
    /// The line of the range.
    pub(super) line: usize,
}

/// One sign condition of a range at a base `θ/d`: `sin(angle) ≥ 0`, or, for an arc wider than
/// a half turn, `cos(angle) - cos(minus_cos π) ≥ 0`.
struct RangeCond {
    angle: AngleVal,
    minus_cos: Option<BigRational>,
    strict: bool,
    label: String,
}

/// A multiple of π in degrees, as text (`45°`, `22.5°`, `100/3°`).
fn degrees_text(r: &BigRational) -> String {
    let d = r * BigRational::from_integer(BigInt::from(180));
    if d.is_integer() {
        return format!("{}°", d.numer());
    }
    // A terminating decimal with at most four digits after the point.
    for k in 1..=4u32 {
        let s = &d * BigRational::from_integer(BigInt::from(10u32.pow(k)));
        if s.is_integer() {
            let n = s.numer().abs();
            let p = 10u64.pow(k);
            let (i, f) = (&n / BigInt::from(p), &n % BigInt::from(p));
            let sign = if d.is_negative() { "-" } else { "" };
            return format!("{sign}{i}.{:0w$}°", f, w = k as usize);
        }
    }
    format!("{}/{}°", d.numer(), d.denom())
}

impl RangeSrc {
    /// The sign conditions on the base `φ = θ/d`: the range fixes `θ` within `[lo, hi]`
    /// modulo `360° · d` (the period of the statement's functions of `θ`), that is
    /// `φ ∈ [lo/d, hi/d]` modulo 360°. An arc of at most a half turn is the intersection of
    /// two half circles, `sin(φ - lo/d) ≥ 0` and `sin(hi/d - φ) ≥ 0`; a wider one (only at
    /// `d = 1`) is `cos(φ - m) ≥ cos(w/2)` about its midpoint `m`, `w` its width.
    fn conditions(&self, d: u32) -> Vec<RangeCond> {
        let dd = BigRational::from_integer(BigInt::from(d));
        let a = &self.lo / &dd;
        let b = &self.hi / &dd;
        let w = &b - &a;
        let coef = BigRational::one() / &dd;
        let base = if d == 1 {
            self.angle.clone()
        } else {
            format!("{}/{d}", self.angle)
        };
        let term = |k: BigRational| -> std::collections::BTreeMap<String, BigRational> {
            [(self.angle.clone(), k)].into_iter().collect()
        };
        let half = BigRational::new(1.into(), 2.into());
        if w <= BigRational::one() {
            let lo_label = if a.is_zero() {
                format!("sin({base})")
            } else if a == -half.clone() {
                format!("cos({base})")
            } else if a.is_negative() {
                format!("sin({base} + {})", degrees_text(&-a.clone()))
            } else {
                format!("sin({base} - {})", degrees_text(&a))
            };
            let hi_label = if b == half {
                format!("cos({base})")
            } else if b.is_zero() {
                format!("-sin({base})")
            } else {
                format!("sin({} - {base})", degrees_text(&b))
            };
            vec![
                RangeCond {
                    angle: AngleVal {
                        terms: term(coef.clone()),
                        pi: -a.clone(),
                    },
                    minus_cos: None,
                    strict: self.lo_strict,
                    label: lo_label,
                },
                RangeCond {
                    angle: AngleVal {
                        terms: term(-coef),
                        pi: b,
                    },
                    minus_cos: None,
                    strict: self.hi_strict,
                    label: hi_label,
                },
            ]
        } else {
            let m = (&a + &self.hi / &dd) * &half;
            let hw = &w * &half;
            let centre = if m.is_zero() {
                base.clone()
            } else if m.is_negative() {
                format!("{base} + {}", degrees_text(&-m.clone()))
            } else {
                format!("{base} - {}", degrees_text(&m))
            };
            vec![RangeCond {
                angle: AngleVal {
                    terms: term(coef),
                    pi: -m,
                },
                label: format!("cos({centre}) - cos({})", degrees_text(&hw)),
                minus_cos: Some(hw),
                strict: self.lo_strict && self.hi_strict,
            }]
        }
    }

    /// The constant angles (multiples of π) that [`RangeSrc::conditions`] uses at base `θ/d`.
    fn constants(&self, d: u32) -> Vec<BigRational> {
        self.conditions(d)
            .into_iter()
            .flat_map(|c| std::iter::once(c.angle.pi).chain(c.minus_cos))
            .collect()
    }
}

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

/// Whether `e` is a literal zero (`0`, `-0`, `0°`).
fn is_zero_literal(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Number(q) => q.is_zero(),
        ExprKind::Neg(x) | ExprKind::Degrees(x) => is_zero_literal(x),
        _ => false,
    }
}

impl Checker<'_> {
    /// The denominators of the constant angles of the ranges in force, at the bases in `out`
    /// (the statement's), joined into the statement's π key so that the cyclotomic field
    /// holding them is prepared.
    pub(super) fn range_constant_dens(&self, out: &mut HashMap<String, BigInt>) {
        for r in &self.sec.ranges {
            let Some(d) = out.get(&r.angle).and_then(|d| d.to_u32()) else {
                continue;
            };
            if d == 0 || d > 64 {
                continue;
            }
            for k in r.constants(d) {
                if k.is_zero() {
                    continue;
                }
                let e = out.entry(PI_KEY.to_string()).or_insert_with(BigInt::one);
                *e = num_integer::Integer::lcm(&*e, k.denom());
            }
        }
    }

    /// `assume θ > 0`, `assume θ ≥ a` or `assume θ ≤ b` for a declared angle `θ` and a
    /// constant `a`: the one-sided ranges, as `(angle, lower, upper)`.
    fn one_sided_range(
        &self,
        expr: &Expr,
        strict: bool,
    ) -> Option<(Ident, Option<Bound>, Option<Bound>)> {
        let angle = |e: &Expr| match &e.kind {
            ExprKind::Name(n) if self.env.decls.get(n) == Some(&DeclKind::Angle) => Some(Ident {
                name: n.clone(),
                span: e.span,
            }),
            _ => None,
        };
        let constant = |e: &Expr| {
            let mut names = Vec::new();
            crate::lang::eval::collect_names(e, &mut names);
            names.is_empty()
        };
        let bound = |e: &Expr| Bound {
            value: e.clone(),
            strict,
        };
        if let Some(a) = angle(expr) {
            let zero = Expr::new(ExprKind::Number(BigRational::zero()), expr.span);
            return Some((a, Some(bound(&zero)), None));
        }
        let ExprKind::Binary {
            op: BinOp::Sub,
            lhs,
            rhs,
        } = &expr.kind
        else {
            return None;
        };
        if let Some(a) = angle(lhs).filter(|_| constant(rhs)) {
            return Some((a, Some(bound(rhs)), None));
        }
        if let Some(a) = angle(rhs).filter(|_| constant(lhs)) {
            return Some((a, None, Some(bound(lhs))));
        }
        None
    }

    /// A bound of a range as a multiple of π.
    fn range_bound(&self, b: &Expr) -> Result<BigRational, EvalError> {
        let err = |m: String| EvalError {
            span: b.span,
            message: m,
            kind: ErrorKind::Type,
        };
        let not_exact = || {
            err("a bound of a range is an exact angle: degrees (`30°`) or a rational multiple of π (`π/6`)".into())
        };
        let m = angle_coefficients(b, &self.env, 0).ok_or_else(not_exact)?;
        if let Some(n) = m.keys().find(|k| k.as_str() != PI_KEY) {
            return Err(err(format!(
                "a bound of a range is a constant angle, not one that depends on the angle {n}"
            )));
        }
        match m.get(PI_KEY) {
            Some(k) => Ok(k.clone()),
            None if is_zero_literal(b) => Ok(BigRational::zero()),
            None => Err(not_exact()),
        }
    }

    /// `assume a ≤ θ ≤ b` (either bound strict, or only one of them): recorded for the
    /// section; each statement turns it into sign conditions on its base of `θ`.
    pub(super) fn assume_range(
        &mut self,
        st: &Stmt,
        angle: &Ident,
        lo: Option<&Bound>,
        hi: Option<&Bound>,
    ) {
        let span = match (lo, hi) {
            (Some(l), Some(h)) => l.value.span.to(h.value.span),
            (Some(b), None) | (None, Some(b)) => angle.span.to(b.value.span),
            (None, None) => angle.span,
        };
        let fail = |this: &mut Self, span, message: String| {
            let e = EvalError {
                span,
                message,
                kind: ErrorKind::Type,
            };
            this.error_item(st.line, Statement::Assume, &e, this.text(st.span));
            this.fail_name(&angle.name, st.line, "assume", true);
        };
        match self.env.decls.get(&angle.name) {
            Some(DeclKind::Angle) => {}
            Some(k) => {
                let msg = format!(
                    "a range is for a declared angle, but {} is declared as a {}; for a real number write two order assumptions (`assume {} ≥ …`)",
                    angle.name,
                    k.keyword(),
                    angle.name
                );
                return fail(self, angle.span, msg);
            }
            None => {
                let msg = format!(
                    "{} is not declared; a range is for a declared angle (`angle {}`)",
                    angle.name, angle.name
                );
                return fail(self, angle.span, msg);
            }
        }
        let value =
            |this: &Self, b: Option<&Bound>| -> Result<Option<(BigRational, bool)>, EvalError> {
                b.map(|b| this.range_bound(&b.value).map(|v| (v, b.strict)))
                    .transpose()
            };
        let (lo, hi) = match (value(self, lo), value(self, hi)) {
            (Ok(l), Ok(h)) => (l, h),
            (Err(e), _) | (_, Err(e)) => return fail(self, e.span, e.message),
        };
        let turn = BigRational::from_integer(BigInt::from(2));
        // One bound alone is the window of a full turn that it opens or closes.
        let ((lo, lo_strict), (hi, hi_strict)) = match (lo, hi) {
            (Some(l), Some(h)) => (l, h),
            (Some(l), None) => {
                let h = &l.0 + &turn;
                (l, (h, false))
            }
            (None, Some(h)) => {
                let l = &h.0 - &turn;
                ((l, false), h)
            }
            (None, None) => return,
        };
        if lo > hi || (lo == hi && (lo_strict || hi_strict)) {
            let msg = format!(
                "this range is empty: the lower bound {} is {} the upper bound {}",
                degrees_text(&lo),
                if lo == hi { "equal to" } else { "above" },
                degrees_text(&hi)
            );
            return fail(self, span, msg);
        }
        if &hi - &lo > turn {
            let msg = format!(
                "this range is {} wide; an angle is determined by its cosine and sine only up to a full turn, so a range is at most 360° wide",
                degrees_text(&(&hi - &lo))
            );
            return fail(self, span, msg);
        }
        self.sec.ranges.push(RangeSrc {
            angle: angle.name.clone(),
            lo,
            lo_strict,
            hi,
            hi_strict,
            line: st.line,
        });
        self.refresh_order();
        if let Some(why) = self.assumptions_contradict(st.line) {
            self.sec.ranges.pop();
            self.refresh_order();
            fail(self, span, why);
        }
    }

    /// The ranges in force as `(lo, hi)` per angle, multiples of π. Each range alone holds
    /// (modulo the period of the statement's functions of the angle), so of several for one
    /// angle the narrowest is a sound enclosure.
    pub(super) fn range_bounds(&self) -> HashMap<String, (BigRational, BigRational)> {
        let mut out: HashMap<String, (BigRational, BigRational)> = HashMap::new();
        for r in &self.sec.ranges {
            let narrower = out
                .get(&r.angle)
                .is_none_or(|(lo, hi)| &r.hi - &r.lo < hi - lo);
            if narrower {
                out.insert(r.angle.clone(), (r.lo.clone(), r.hi.clone()));
            }
        }
        out
    }

    /// The sign conditions of the ranges in force at the statement's bases, with the line of
    /// each range and how the condition reads.
    fn range_hyps(&self) -> Vec<(Hyp, (usize, String))> {
        let ctx = self.sec.ctx.clone();
        let mut out = Vec::new();
        for r in &self.sec.ranges {
            let Some(&d) = self.dens.get(&r.angle) else {
                continue;
            };
            for c in r.conditions(d) {
                let mut dom = ExactDomain::new(ctx.clone(), self.dens.clone());
                let value = with_ctx(&ctx, || -> Option<Ex> {
                    let (cos, sin) = dom.trig(&c.angle).ok()?;
                    Some(match &c.minus_cos {
                        None => sin,
                        Some(k) => {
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
                if let Some(p) = value.and_then(|v| crate::order::sign_poly(&ctx, &v)) {
                    let p = without_common_radical(&ctx, p);
                    let reads = format!("{} {} 0", c.label, if c.strict { ">" } else { "≥" });
                    out.push((
                        Hyp {
                            poly: p,
                            strict: c.strict,
                            label: c.label,
                        },
                        (r.line, reads),
                    ));
                }
            }
        }
        out
    }

    /// `num · den` of a scalar: it has the sign of the value wherever the value is defined.
    fn sign_poly_of(&mut self, e: &Expr) -> Result<Poly, EvalError> {
        let v = self.eval_exact(e)?;
        let x = match v {
            Value::Scalar(x) => x,
            other => {
                return Err(EvalError {
                    span: e.span,
                    message: format!(
                        "type error: an order relation compares real numbers, not {}",
                        kind_name(&other)
                    ),
                    kind: ErrorKind::Type,
                })
            }
        };
        let arith = |m: String| EvalError {
            span: e.span,
            message: m,
            kind: ErrorKind::Arithmetic,
        };
        if let Some(err) = x.err() {
            return Err(DomainError::Exact(err.clone()).at(e.span));
        }
        let (Some(n), Some(d)) = (x.num(), x.den()) else {
            return Err(arith("the value could not be evaluated".into()));
        };
        let ctx = self.sec.ctx.clone();
        let p = ctx
            .mul(n, d)
            .map_err(|er| DomainError::Exact(er).at(e.span))?;
        if !ctx.signs_in(&p).is_empty() {
            return Err(arith(
                "the sign of this value depends on the unknown sign of a square root; an order relation needs it decided".into(),
            ));
        }
        Ok(p)
    }

    /// `assume A > B` and the like: recorded for the section, evaluated for each statement.
    pub(super) fn assume_order(&mut self, st: &Stmt, expr: &Expr, strict: bool) {
        if let Some((angle, lo, hi)) = self.one_sided_range(expr, strict) {
            return self.assume_range(st, &angle, lo.as_ref(), hi.as_ref());
        }
        match self.sign_poly_of(expr) {
            Ok(p) => {
                if let Some(c) = p.as_constant() {
                    let ok = if strict {
                        c.signum() > 0
                    } else {
                        c.signum() >= 0
                    };
                    if !ok {
                        let e = EvalError {
                            span: expr.span,
                            message: "this order assumption is false: the expression is a constant of the wrong sign".into(),
                            kind: ErrorKind::Arithmetic,
                        };
                        self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                        self.fail_names_of(expr, st.line);
                        return;
                    }
                }
                let text = self.text(st.span);
                self.sec.order_src.push(OrderSrc {
                    expr: expr.clone(),
                    strict,
                    line: st.line,
                    text,
                });
                self.refresh_order();
                if let Some(why) = self.assumptions_contradict(st.line) {
                    // Not used: the statements that depend on it are errors naming this line,
                    // and the others are judged under the assumptions before it.
                    self.sec.order_src.pop();
                    self.refresh_order();
                    let e = EvalError {
                        span: expr.span,
                        message: why,
                        kind: ErrorKind::Arithmetic,
                    };
                    self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                    self.fail_names_of(expr, st.line);
                }
            }
            Err(e) => {
                self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                self.fail_names_of(expr, st.line);
            }
        }
    }

    /// Records the assumption of `line` as failed for every name `expr` mentions.
    fn fail_names_of(&mut self, expr: &Expr, line: usize) {
        let mut names = Vec::new();
        crate::lang::eval::collect_names(expr, &mut names);
        // An assumption about numbers alone (`assume 1 < 0`) concerns every later statement of
        // its section.
        if names.is_empty() {
            names.push(super::checker::EVERY_NAME.to_string());
        }
        for m in names {
            self.fail_name(&m, line, "assume", true);
        }
    }

    /// Evaluates the order assumptions in force in the current statement's context.
    pub(super) fn refresh_order(&mut self) {
        // Evaluated without the previous statement's values (another context's generators).
        self.sec.order = Vec::new();
        self.sec.order_info = Vec::new();
        self.sec.order_failed = Vec::new();
        self.sec.facts = std::rc::Rc::default();
        let src = self.sec.order_src.clone();
        let (mut out, mut info): (Vec<Hyp>, Vec<(usize, String)>) =
            self.range_hyps().into_iter().unzip();
        for o in src {
            let label = o.text.trim_start_matches("assume").trim().to_string();
            match self.sign_poly_of(&o.expr) {
                Ok(p) => {
                    info.push((o.line, label.clone()));
                    out.push(Hyp {
                        poly: p,
                        strict: o.strict,
                        label,
                    });
                }
                // Under the substitutions in force the assumption may not evaluate (a
                // division by zero): the statements are not judged without it.
                Err(e) => self.sec.order_failed.push((o.line, e.message)),
            }
        }
        self.sec.order_info = info;
        // The exact engine splits square roots of products of factors known non-negative.
        self.sec
            .ctx
            .set_nonneg(out.iter().map(|h| h.poly.clone()).collect());
        self.sec.order = out.clone();
        // A few points of the assumption set, for the searches' quick refutations.
        let mut points = Vec::new();
        if !out.is_empty() {
            let nonzero: Vec<Poly> = self.sec.nonzero.iter().map(|(_, p)| p.clone()).collect();
            for k in 0..SAMPLE_POINTS {
                match self.good_point(&[], &nonzero, 1000 * k, &|_| true) {
                    Some(pt) => points.push(pt),
                    None => break,
                }
            }
            // Narrow sets (`x > 5`, `0° < θ < 1°` seen by a base): the natural candidates.
            if points.is_empty() {
                points.extend(self.candidate_point(&nonzero, &|_| true));
            }
        }
        self.sec.facts = crate::order::Facts::new(out, points);
    }

    /// When the order assumptions in force contradict each other (and no point is known to
    /// satisfy them), why, naming the lines involved; `line` is the statement that meets them.
    pub(super) fn assumptions_contradict(&mut self, line: usize) -> Option<String> {
        self.contradiction_at(line, false)
    }

    /// [`Checker::assumptions_contradict`] for the statement of `line`; `subst` when it is a
    /// substitution (named beside the order assumptions).
    pub(super) fn contradiction_at(&mut self, line: usize, subst: bool) -> Option<String> {
        if !self.sec.order_failed.is_empty()
            || self.sec.order.is_empty()
            || !self.sec.facts.points.is_empty()
        {
            return None;
        }
        let ctx = self.sec.ctx.clone();
        // The same assumptions in the same generators: the search is made once.
        let key: (Vec<Poly>, Vec<String>) = (
            self.sec.order.iter().map(|h| h.poly.clone()).collect(),
            ctx.gens()
                .iter()
                .map(|g| format!("{} {:?}", g.name, g.kind))
                .collect(),
        );
        let cached = self
            .sec
            .contradictions
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, r)| r.clone());
        let found = match cached {
            Some(r) => r,
            None => {
                let budget = Budget::new(CONTRADICTION_WORK);
                let r = with_ctx(&ctx, || {
                    find_contradiction(&ctx, &self.sec.order, &self.sec.order_info, &budget)
                });
                self.sec.contradictions.push((key, r.clone()));
                r
            }
        };
        let (mut lines, why) = found?;
        if subst {
            lines.retain(|l| *l != line);
            return Some(format!(
                "the assumptions contradict each other: under the substitution of line {line}, no point satisfies the order assumptions of {} ({why})",
                super::fmt::lines_text(&lines)
            ));
        }
        if lines.is_empty() {
            lines.push(line);
        }
        Some(format!(
            "the assumptions contradict each other: no point satisfies the order assumptions of {} ({why})",
            super::fmt::lines_text(&lines)
        ))
    }

    /// Whether the order assumptions in force hold at a point (strict ones strictly).
    pub(super) fn order_holds_at(&self, pt: &Point) -> bool {
        let ctx = &self.sec.ctx;
        self.sec.order.iter().all(|h| {
            let v = with_ctx(ctx, || pt.eval(&Ex::poly(ctx, h.poly.clone())));
            match v.sign() {
                Ok(s) => s > 0 || (!h.strict && s == 0),
                Err(_) => false,
            }
        })
    }

    /// The error step for a statement that meets order assumptions which contradict each
    /// other (a certificate that one of them fails where the others hold, or of `-1 ≥ 0`), or
    /// an order assumption that cannot be evaluated in its context: no verdict is given from
    /// such a set.
    pub(super) fn order_contradiction(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        line: usize,
    ) -> Option<StepTrace> {
        let message = if let Some((l, why)) = self.sec.order_failed.first().cloned() {
            format!(
                "the order assumption of line {l} cannot be evaluated here ({why}); the step is not judged without it"
            )
        } else {
            self.assumptions_contradict(line)?
        };
        let tr = self.empty_trace(line, rel, lhs_e, rhs_e.span);
        let e = EvalError {
            span: rhs_e.span,
            message,
            kind: ErrorKind::Arithmetic,
        };
        Some(self.fail(tr, &e))
    }

    /// Decides `lhs REL rhs` for an order relation.
    pub(super) fn decide_order(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        line: usize,
    ) -> StepTrace {
        if let Some(tr) = self.order_contradiction(lhs_e, rhs_e, rel, line) {
            return tr;
        }
        let tr = self.empty_trace(line, rel, lhs_e, rhs_e.span);
        self.last_eval = None;
        let (lv, rv) = match (self.eval_exact(lhs_e), self.eval_exact(rhs_e)) {
            (Ok(Value::Scalar(a)), Ok(Value::Scalar(b))) => (a, b),
            (Err(e), _) | (_, Err(e)) => return self.fail(tr, &e),
            (Ok(a), Ok(b)) => {
                let e = EvalError {
                    span: rhs_e.span,
                    message: format!(
                        "type error: an order relation compares real numbers, not {} and {}",
                        kind_name(&a),
                        kind_name(&b)
                    ),
                    kind: ErrorKind::Type,
                };
                return self.fail(tr, &e);
            }
        };
        let ctx = self.sec.ctx.clone();
        let (pos, neg) = if matches!(rel, Rel::Ge | Rel::Gt) {
            (lv.clone(), rv.clone())
        } else {
            (rv.clone(), lv.clone())
        };
        let diff = with_ctx(&ctx, || pos.clone() - neg.clone());
        let arith = |m: String| EvalError {
            span: rhs_e.span,
            message: m,
            kind: ErrorKind::Arithmetic,
        };
        if let Some(err) = diff.err() {
            return self.fail(tr, &DomainError::Exact(err.clone()).at(rhs_e.span));
        }
        let (Some(n), Some(d)) = (diff.num(), diff.den()) else {
            return self.fail(tr, &arith("the difference could not be evaluated".into()));
        };
        let f = match ctx.mul(n, d) {
            Ok(p) => p,
            Err(e) => return self.fail(tr, &DomainError::Exact(e).at(rhs_e.span)),
        };
        if !ctx.signs_in(&f).is_empty() {
            return self.fail(tr, &arith("sign ambiguity: the difference depends on the unknown sign of a square root; state its sign as an order assumption or write the root's argument as a square of a known sign".into()));
        }
        let strict = matches!(rel, Rel::Lt | Rel::Gt);
        let mut tr = tr;
        // A difference that is a number (no free symbol) is decided by its exact sign: the
        // normal form's zero test and, when it is not zero, certified enclosures refined until
        // they exclude zero. A number that fails goes on to the witness search below, which
        // gives the refutation its point of the assumption set.
        let mut numeric_sign = None;
        if ctx.is_numeric(&f) {
            match ctx.sign(&f) {
                Ok(s) if s > 0 || (s == 0 && !strict) => {
                    tr.verdict = Verdict::Verified;
                    tr.message = format!(
                        "{} is a number {}: its exact sign, from the exact value (an exact zero test, then certified enclosures refined until they exclude zero)",
                        if matches!(rel, Rel::Ge | Rel::Gt) {
                            "lhs - rhs"
                        } else {
                            "rhs - lhs"
                        },
                        if s > 0 { "> 0" } else { "= 0" }
                    );
                    tr.float = self.float_at(lhs_e, rhs_e, &[], rel, None);
                    return tr;
                }
                Ok(s) => numeric_sign = Some(s),
                Err(e) => return self.fail(tr, &DomainError::Exact(e).at(rhs_e.span)),
            }
        }
        // A side that is visibly non-negative as written (squares of real numbers, norms,
        // principal square roots, their sums, products and quotients) against a number
        // that is not positive: true for every value of the symbols, whatever the relations
        // reduce the expanded form to.
        let pos_e = if matches!(rel, Rel::Ge | Rel::Gt) {
            lhs_e
        } else {
            rhs_e
        };
        if neg.is_numeric() {
            if let Some(positive) = self.visibly_nonnegative(pos_e) {
                let ns = neg.sign();
                if let Ok(ns) = ns {
                    if ns < 0 || (ns == 0 && (!strict || positive)) {
                        tr.verdict = Verdict::Verified;
                        tr.message = format!(
                            "{} is {} as written (squares of real numbers, norms and principal square roots, with their sums, products and quotients), and {} is a number {}",
                            if matches!(rel, Rel::Ge | Rel::Gt) { "lhs" } else { "rhs" },
                            if positive { "positive" } else { "non-negative" },
                            if matches!(rel, Rel::Ge | Rel::Gt) { "rhs" } else { "lhs" },
                            if ns < 0 { "< 0" } else { "= 0" },
                        );
                        tr.float = self.float_at(lhs_e, rhs_e, &[], rel, None);
                        return tr;
                    }
                }
            }
        }
        let hyps = self.sec.order.clone();
        let mut nonzero: Vec<Poly> = self.sec.nonzero.iter().map(|(_, p)| p.clone()).collect();
        for c in lv.conds().iter().chain(rv.conds()) {
            if !nonzero.contains(c) {
                nonzero.push(c.clone());
            }
        }
        let (diff_name, opposite) = if matches!(rel, Rel::Ge | Rel::Gt) {
            ("lhs - rhs", "rhs - lhs")
        } else {
            ("rhs - lhs", "lhs - rhs")
        };
        let names = (diff_name, opposite);
        // The cheapest certificates first, then the natural candidate points for a witness,
        // then Gram matrices of the least degree, random points, and larger Gram matrices;
        // every search within the step's work budget.
        let first = f.total_degree().div_ceil(2).max(1);
        let fails = |pt: &Point| -> bool {
            let v = with_ctx(&ctx, || pt.eval(&Ex::poly(&ctx, f.clone())));
            let s = match v.sign() {
                Ok(s) => s,
                Err(_) => return false,
            };
            (s < 0 || (strict && s == 0)) && self.order_holds_at(pt)
        };
        let budget = Budget::new(STEP_WORK);
        let cheap = Opts {
            gram: false,
            budget: &budget,
        };
        let gram = Opts {
            gram: true,
            budget: &budget,
        };
        let prove_at = |deg: u32, opts: Opts<'_>| {
            with_ctx(&ctx, || prove(&ctx, &f, &hyps, strict, deg, opts, names))
        };
        // A number of the wrong sign has no certificate: only its witness is wanted.
        let mut outcome = if numeric_sign.is_some() {
            Ok(Outcome::Undecided(0))
        } else {
            prove_at(first, cheap)
        };
        let mut witness = None;
        if numeric_sign.is_some() {
            witness = self.good_point(&[], &nonzero, 0, &fails);
        } else if matches!(outcome, Ok(Outcome::Undecided(_))) {
            witness = self.candidate_point(&nonzero, &fails);
            if witness.is_none() {
                outcome = prove_at(first, gram);
            }
            if witness.is_none() && matches!(outcome, Ok(Outcome::Undecided(_))) {
                witness = self.good_point(&[], &nonzero, 0, &fails);
                if witness.is_none() && first < MAX_CERT_DEGREE {
                    outcome = prove_at(MAX_CERT_DEGREE, gram);
                }
            }
        }
        let degree = match outcome {
            Ok(Outcome::Proved(cert, never_zero)) => {
                tr.verdict = Verdict::Verified;
                let what = if strict && never_zero.is_none() {
                    "> 0"
                } else {
                    "≥ 0"
                };
                tr.message = format!("certificate: {diff_name} {what} is {}", cert.describe(&ctx));
                if cert.degree > 0 {
                    tr.message
                        .push_str(&format!(" (sums of squares of degree ≤ {})", cert.degree));
                }
                if let Some(why) = never_zero {
                    tr.message.push_str(&format!(
                        "; and {diff_name} is never 0 where the assumptions hold: {why}"
                    ));
                }
                tr.float = self.float_at(lhs_e, rhs_e, &nonzero, rel, None);
                return tr;
            }
            Ok(Outcome::Undecided(degree)) => degree,
            Err(e) => return self.fail(tr, &DomainError::Exact(e).at(rhs_e.span)),
        };
        // A witness: a point of the assumption set (order assumptions included) where the
        // inequality fails.
        if let Some(pt) = witness {
            let (l, r) = with_ctx(&ctx, || (pt.eval(&lv), pt.eval(&rv)));
            let dv = with_ctx(&ctx, || l.clone() - r.clone());
            let sides = super::decide::Sides {
                lhs: vec![lv.clone()],
                rhs: vec![rv.clone()],
                shape: super::decide::Shape::Scalar,
            };
            // The symbols the values depend on, and those written in the step (which the
            // equations in force may reduce away: `|q|² - 2` for a unit `q`).
            let relevant = self.relevant_point(&pt, &sides);
            let mut written = Vec::new();
            crate::lang::eval::collect_names(lhs_e, &mut written);
            crate::lang::eval::collect_names(rhs_e, &mut written);
            let shown = |n: &str| {
                relevant.iter().any(|(m, _)| m == n)
                    || written.iter().any(|w| {
                        n == w
                            || n.strip_prefix(w.as_str())
                                .is_some_and(|r| r.starts_with('_'))
                    })
            };
            let mut point: Vec<(String, String)> =
                pt.shown.iter().filter(|(n, _)| shown(n)).cloned().collect();
            if point.len() < relevant.len() {
                point = relevant;
            }
            tr.witness = Some(Witness {
                angles: super::witness::angles_of(&pt, &point),
                point,
                lhs: show_components(&[l.display()], sides.shape),
                rhs: show_components(&[r.display()], sides.shape),
                residual: dv.display(),
                exact_point: WitnessPoint::of(&pt),
            });
            tr.float = self.float_at_point(lhs_e, rhs_e, &pt, rel);
            tr.verdict = Verdict::Refuted;
            tr.message = if let Some(s) = numeric_sign {
                format!(
                    "the inequality fails: {diff_name} is a number {} (its exact sign)",
                    if s < 0 { "< 0" } else { "= 0" }
                )
            } else if degree == 0 {
                "the inequality fails at the witness point, which satisfies every assumption (no cheap certificate)".to_string()
            } else {
                format!(
                    "the inequality fails at the witness point, which satisfies every assumption (no certificate up to degree {degree})"
                )
            };
            return tr;
        }
        tr.verdict = Verdict::Error;
        let tried = match (degree, budget.exhausted()) {
            (0, false) => format!("the cheap certificates; Gram matrices of degree {first} and above exceed the largest size searched"),
            (0, true) => format!("the cheap certificates; at degree {first} the Gram search stopped at its work budget of {STEP_WORK} operations"),
            (d, false) => format!("sums of squares with the order assumptions, bases up to degree {d}"),
            (d, true) => format!("sums of squares with the order assumptions, bases up to degree {d}; at the next degree the search stopped at its work budget of {STEP_WORK} operations"),
        };
        tr.message = format!(
            "undecided: no certificate was found ({tried}) and no point satisfying every assumption where the inequality fails (the natural candidates — the bounds of the order assumptions, 0, 1, 1/2, -1, 2, …, quarter turns and other rational points of the angles, the axes of unit vectors and quaternions, in every combination up to {} points — then random and systematic rational points); no verdict is given without one",
            super::candidates::CANDIDATE_POINTS
        );
        tr.float = self.float_at(lhs_e, rhs_e, &nonzero, rel, None);
        tr
    }

    /// `Some(positive)` when `e` is visibly non-negative as written, for every value of its
    /// symbols where it is defined: a non-negative literal or `π`, an even power of a real
    /// number, a norm or absolute value, a principal square root of a real number, an odd
    /// power of such a term, and sums, products and quotients of such terms. `positive` when
    /// it is visibly positive (a positive literal, `π`, sums with a positive term, products
    /// and quotients of positive terms). Bases and radicands are evaluated to make sure they
    /// are real numbers (an even power of the quaternion `i` is not a square of a real).
    fn visibly_nonnegative(&mut self, e: &Expr) -> Option<bool> {
        let is_real =
            |this: &mut Self, x: &Expr| matches!(this.eval_exact(x), Ok(Value::Scalar(_)));
        match &e.kind {
            ExprKind::Number(r) => (!r.is_negative()).then(|| r.is_positive()),
            ExprKind::Pi => Some(true),
            ExprKind::Norm { .. } => Some(false),
            ExprKind::Pow { base, exp } => {
                if *exp == 0 {
                    Some(true)
                } else if exp % 2 == 0 {
                    if let Some(p) = self.visibly_nonnegative(base) {
                        return Some(p);
                    }
                    is_real(self, base).then_some(false)
                } else {
                    self.visibly_nonnegative(base)
                }
            }
            ExprKind::Call {
                func: crate::lang::ast::Func::Sqrt,
                args,
            } => {
                let arg = args.first()?;
                is_real(self, arg).then_some(false)
            }
            ExprKind::Binary {
                op: BinOp::Add,
                lhs,
                rhs,
            } => {
                let a = self.visibly_nonnegative(lhs)?;
                let b = self.visibly_nonnegative(rhs)?;
                Some(a || b)
            }
            ExprKind::Binary {
                op: BinOp::Mul | BinOp::Div,
                lhs,
                rhs,
            } => {
                let a = self.visibly_nonnegative(lhs)?;
                let b = self.visibly_nonnegative(rhs)?;
                Some(a && b)
            }
            _ => None,
        }
    }

    /// The unknown signs among `signs` that the order assumptions in force decide: `σ = 1`
    /// where a certificate shows its root non-negative, `σ = -1` where non-positive.
    pub(super) fn decided_signs(&self, signs: &[Var]) -> Vec<(Var, i64)> {
        if self.sec.order.is_empty() {
            return Vec::new();
        }
        let ctx = self.sec.ctx.clone();
        let facts = self.sec.facts.clone();
        let mut out = Vec::new();
        for &v in signs {
            let Some((r, d)) = ctx.sign_root(v) else {
                continue;
            };
            let p = match d {
                Some(d) => match ctx.mul(&r, &d) {
                    Ok(p) => p,
                    Err(_) => continue,
                },
                None => r,
            };
            if !ctx.signs_in(&p).is_empty() {
                continue;
            }
            let proves = |q: &Poly| facts.proves_poly(&ctx, q, false, MAX_CERT_DEGREE);
            if proves(&p) {
                out.push((v, 1));
            } else if proves(&p.neg()) {
                out.push((v, -1));
            }
        }
        out
    }
}

/// The outcome of [`prove`]: a certificate (with, for a strict inequality proved from its
/// non-strict certificate, why the difference is never zero), or the largest degree tried.
enum Outcome {
    Proved(Certificate, Option<String>),
    Undecided(u32),
}

/// Proves `f ≥ 0` (`f > 0` when `strict`) from `hyps`. A strict inequality is proved by a
/// strict certificate, or by a certificate of `f ≥ 0` together with one that `f = 0` is
/// impossible where the assumptions hold ([`never_zero`]). `names` names `f` and `-f`.
fn prove(
    ctx: &Rc<crate::exact::ctx::Ctx>,
    f: &Poly,
    hyps: &[Hyp],
    strict: bool,
    degree: u32,
    opts: Opts<'_>,
    names: (&str, &str),
) -> crate::exact::ctx::XResult<Outcome> {
    let tried = match certify_with(ctx, f, hyps, strict, degree, opts)? {
        Search::Proved(c) => return Ok(Outcome::Proved(c, None)),
        Search::Undecided { degree } => degree,
    };
    if strict {
        if let Search::Proved(c) = certify_with(ctx, f, hyps, false, degree, opts)? {
            if let Some(why) = never_zero(ctx, f, hyps, degree, opts, names)? {
                return Ok(Outcome::Proved(c, Some(why)));
            }
        }
    }
    Ok(Outcome::Undecided(tried))
}

/// Why `f = 0` is impossible where `hyps` hold: with `f ≥ 0` and `-f ≥ 0` added (so `f`
/// times anything is available), a certificate that a strict assumption `g > 0` fails
/// (`-g ≥ 0`, or `-g² ≥ 0`), or of `-1 ≥ 0`.
fn never_zero(
    ctx: &Rc<crate::exact::ctx::Ctx>,
    f: &Poly,
    hyps: &[Hyp],
    degree: u32,
    opts: Opts<'_>,
    names: (&str, &str),
) -> crate::exact::ctx::XResult<Option<String>> {
    let mut with_zero = hyps.to_vec();
    with_zero.push(Hyp {
        poly: f.neg(),
        strict: false,
        label: names.1.to_string(),
    });
    with_zero.push(Hyp {
        poly: f.clone(),
        strict: false,
        label: names.0.to_string(),
    });
    let mut targets: Vec<(Poly, String)> = Vec::new();
    for h in hyps.iter().filter(|h| h.strict) {
        let shown = ctx.display(&h.poly);
        targets.push((h.poly.neg(), format!("against {shown} > 0")));
        let sq = ctx.mul(&h.poly, &h.poly)?;
        targets.push((sq.neg(), format!("against ({shown})² > 0")));
    }
    targets.push((Poly::int(-1), "which is false".to_string()));
    for (t, against) in targets {
        if opts.budget.exhausted() {
            break;
        }
        if let Search::Proved(c) = certify_with(ctx, &t, &with_zero, false, degree, opts)? {
            return Ok(Some(format!(
                "where {} = 0, {} = {} ≥ 0, {against}",
                names.0,
                ctx.display(&t),
                c.describe(ctx)
            )));
        }
    }
    Ok(None)
}

/// A contradiction among the order assumptions `hyps` (`info`: their lines and how they
/// read): a certificate that one of them fails wherever all of them hold (`-g ≥ 0` against
/// `g > 0`, `-g² ≥ 0` against `g > 0`, `-g > 0` against `g ≥ 0`), or of `-1 ≥ 0`; the cheap
/// certificates first, then Gram matrices, within `budget`. The lines involved and why.
fn find_contradiction(
    ctx: &Rc<crate::exact::ctx::Ctx>,
    hyps: &[Hyp],
    info: &[(usize, String)],
    budget: &Budget,
) -> Option<(Vec<usize>, String)> {
    // The latest assumptions first: the one just made is blamed when it is the culprit.
    let mut targets: Vec<(Poly, bool, Option<usize>)> = Vec::new();
    for (i, h) in hyps.iter().enumerate().rev() {
        targets.push((h.poly.neg(), !h.strict, Some(i)));
        if h.strict {
            if let Ok(sq) = ctx.mul(&h.poly, &h.poly) {
                targets.push((sq.neg(), false, Some(i)));
            }
        }
    }
    targets.push((Poly::int(-1), false, None));
    // The cheap certificates of every target, then Gram matrices of each degree for every
    // target before the next degree.
    let rounds = [(false, 1)]
        .into_iter()
        .chain((1..=MAX_CERT_DEGREE).map(|d| (true, d)));
    for (gram, degree) in rounds {
        for (t, strict, which) in &targets {
            if budget.exhausted() {
                return None;
            }
            let opts = Opts { gram, budget };
            let Ok(Search::Proved(cert)) = certify_with(ctx, t, hyps, *strict, degree, opts) else {
                continue;
            };
            let mut lines: Vec<usize> = cert
                .uses()
                .iter()
                .filter_map(|&u| info.get(u).map(|x| x.0))
                .collect();
            let rel = if *strict { ">" } else { "≥" };
            let proof = format!("{} = {} {rel} 0", ctx.display(t), cert.describe(ctx));
            let why = match which.and_then(|i| info.get(i).map(|x| (i, x))) {
                Some((i, (line, reads))) => {
                    lines.push(*line);
                    match hyps[i].poly.as_constant() {
                        // The substitutions in force make it a number of the wrong sign.
                        Some(_) => format!(
                            "`{reads}` becomes {} {} 0 under the substitutions in force",
                            ctx.display(&hyps[i].poly),
                            if hyps[i].strict { ">" } else { "≥" }
                        ),
                        None => format!("`{reads}` fails wherever the others hold: {proof}"),
                    }
                }
                None => proof,
            };
            return Some((lines, why));
        }
    }
    None
}
