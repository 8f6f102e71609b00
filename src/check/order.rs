//! Order: order assumptions (`assume x ≥ 0`, `assume A > B`), inequality steps (`≤ < ≥ >`)
//! decided by exact certificates ([`crate::order::sos`]) or refuted at a witness point that
//! satisfies every assumption, and contradictory assumptions.

mod contradiction;
mod hyps;

use super::certify::{Outcome, MAX_CERT_DEGREE, STEP_WORK};
use super::fmt::show_components;
use super::ranges::{degrees_text, RangeSrc};
use super::scope::Checker;
use super::scope::OrderSrc;
use super::trace::*;
use super::witness::witness_samples;
use crate::exact::ctx::{split_scaled_angle, GenKind};
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::point::{Point, Sample};
use crate::exact::poly::Poly;
use crate::lang::ast::{BinOp, Bound, DeclKind, Expr, ExprKind, Ident, Rel, RelKind, Stmt};
use crate::lang::domain::ExactDomain;
use crate::lang::eval::{
    angle_coefficients, kind_name, Domain, DomainError, ErrorKind, EvalError, Value, PI_KEY,
};
use crate::lang::Message;
use crate::order::sos::{Budget, Hyp, Opts};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};
use std::cell::RefCell;

/// How many points of the assumption set are kept to refute certificate searches quickly.
const SAMPLE_POINTS: usize = 6;
/// How many samples with unit constraints from either pole open the search for those points.
const POLE_TRIES: u64 = 40;

/// Whether `e` is a literal zero (`0`, `-0`, `0°`).
fn is_zero_literal(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Number(q) => q.is_zero(),
        ExprKind::Neg(x) | ExprKind::Degrees(x) => is_zero_literal(x),
        _ => false,
    }
}

impl Checker<'_> {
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
            message: m.into(),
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
        let fail = |this: &mut Self, span, message: Message| {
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
                return fail(self, angle.span, msg.into());
            }
            None => {
                let msg = format!(
                    "{} is not declared; a range is for a declared angle (`angle {}`)",
                    angle.name, angle.name
                );
                return fail(self, angle.span, msg.into());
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
        // One bound alone is the window of a full turn that it opens or closes; the window's
        // other end is made up (`lo_unbounded`, `hi_unbounded`) and bounds nothing.
        let (lo_unbounded, hi_unbounded) = (lo.is_none(), hi.is_none());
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
            return fail(self, span, msg.into());
        }
        if &hi - &lo > turn {
            let msg = format!(
                "this range is {} wide; an angle is determined by its cosine and sine only up to a full turn, so a range is at most 360° wide",
                degrees_text(&(&hi - &lo))
            );
            return fail(self, span, msg.into());
        }
        let range = RangeSrc {
            angle: angle.name.clone(),
            lo,
            lo_strict,
            hi,
            hi_strict,
            lo_unbounded,
            hi_unbounded,
            line: st.line,
        };
        // The ranges of one angle hold together: as real numbers they must meet.
        if let Some(m) = self.range_meet(&angle.name) {
            if m.meet(&range).is_none() {
                let lines: Vec<usize> = self
                    .sec
                    .ranges
                    .iter()
                    .filter(|r| r.angle == angle.name)
                    .map(|r| r.line)
                    .collect();
                let msg = Message::text(format!(
                    "the assumptions contradict each other: no angle {} lies both in `{}` and in the range of ",
                    angle.name,
                    range.text(),
                ))
                .lines(&lines);
                return fail(self, span, msg);
            }
        }
        self.sec.ranges.push(range);
        self.refresh_order();
        if let Some(why) = self.assumptions_contradict(st.line) {
            self.sec.ranges.pop();
            self.refresh_order();
            fail(self, span, why);
        }
    }

    /// `num · den` of a scalar: it has the sign of the value wherever the value is defined.
    fn sign_poly_of(&mut self, e: &Expr) -> Result<Poly, EvalError> {
        let v = self.eval_exact(e)?;
        let v = self.number_of_angle(v).map_err(|er| er.at(e.span))?;
        let x = match v {
            Value::Scalar(x) => x,
            other => {
                return Err(EvalError {
                    span: e.span,
                    message: format!(
                        "type error: an order relation compares real numbers, not {}",
                        kind_name(&other)
                    )
                    .into(),
                    kind: ErrorKind::Type,
                })
            }
        };
        let arith = |m: String| EvalError {
            span: e.span,
            message: m.into(),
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
                // A number (π included) has its exact sign.
                let ctx = self.sec.ctx.clone();
                let number = match p.as_constant() {
                    Some(c) => Some(Ok(c.signum())),
                    None if ctx.is_pi_numeric(&p) => Some(with_ctx(&ctx, || ctx.sign_pi(&p))),
                    None => None,
                };
                if let Some(Err(er)) = number {
                    let e = DomainError::Exact(er).at(expr.span);
                    self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                    self.fail_names_of(expr, st.line);
                    return;
                }
                if let Some(Ok(c)) = number {
                    let ok = if strict { c > 0 } else { c >= 0 };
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
            names.push(super::scope::EVERY_NAME.to_string());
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
        let (range_hyps, range_failed) = self.range_hyps();
        self.sec.order_failed = range_failed
            .into_iter()
            .map(|(l, m)| (l, Message::text(m)))
            .collect();
        let (mut out, mut info): (Vec<Hyp>, Vec<(usize, String)>) = range_hyps.into_iter().unzip();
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
        self.sec.order = out;
        // The true facts of the numbers the assumptions use (θ as a number in its ranges, the
        // bounds of π, the ranges of scaled angles): the contradiction search and the sample
        // points see them, so assumptions that contradict them are found here.
        self.number_hyps();
        let out = self.sec.order.clone();
        // The exact engine splits square roots of products of factors known non-negative.
        self.sec
            .ctx
            .set_nonneg(out.iter().map(|h| h.poly.clone()).collect());
        // A few points of the assumption set, for the searches' quick refutations: drawn
        // when a search first asks for them, from a copy of the assumptions, ranges, side
        // conditions and angle bases as they are now. The statement's context is shared, not
        // copied: a point drawn later sees the generators the statement has added since, so
        // its values may differ from a point drawn now; every point is checked against the
        // assumptions, side conditions and ranges when it is drawn, and a point only spares a
        // search whose outcome it knows. No assumptions: no points (the default facts).
        if out.is_empty() {
            return;
        }
        let mut snapshot = Checker::new("", "");
        snapshot.dens = self.dens.clone();
        snapshot.sec.ctx = self.sec.ctx.clone();
        snapshot.sec.order = out.clone();
        snapshot.sec.ranges = self.sec.ranges.clone();
        snapshot.sec.nonzero = self.sec.nonzero.clone();
        // The points are drawn one after another from one stream of samples, each search
        // going on where the last point was found.
        let samples: RefCell<Box<dyn Iterator<Item = Sample>>> =
            RefCell::new(Box::new(order_samples()));
        self.sec.facts = crate::order::Facts::drawn_by(
            out,
            SAMPLE_POINTS,
            Box::new(move |k| snapshot.order_point(k, &mut **samples.borrow_mut())),
        );
    }

    /// The `k`-th of the points of the order assumptions in force (and of the side
    /// conditions) that the searches find among `samples`, and whether the next may be looked
    /// for; where the first search finds none, one of the natural candidates, and no other.
    fn order_point(
        &self,
        k: usize,
        samples: &mut dyn Iterator<Item = Sample>,
    ) -> Option<(Point, bool)> {
        let nonzero: Vec<Poly> = self.sec.nonzero.iter().map(|(_, p)| p.clone()).collect();
        if let Some(pt) = self.good_point_among(samples, &[], &nonzero, &|_| true) {
            return Some((pt, true));
        }
        // Narrow sets (`x > 5`, `0° < θ < 1°` seen by a base): the natural candidates.
        if k == 0 {
            return self
                .candidate_point(&nonzero, &|_| true)
                .map(|pt| (pt, false));
        }
        None
    }

    /// Decides `lhs REL rhs` for an order relation.
    pub(super) fn decide_order(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        line: usize,
    ) -> StepTrace {
        // The facts about numbers a step adds to the hypotheses are the step's own.
        let (n, m) = (self.sec.order.len(), self.sec.order_info.len());
        let tr = self.decide_order_in(lhs_e, rhs_e, rel, line);
        self.sec.order.truncate(n);
        self.sec.order_info.truncate(m);
        tr
    }

    fn decide_order_in(&mut self, lhs_e: &Expr, rhs_e: &Expr, rel: Rel, line: usize) -> StepTrace {
        if let Some(tr) = self.order_contradiction(lhs_e, rhs_e, rel, line) {
            return tr;
        }
        let tr = self.empty_trace(line, rel, lhs_e, rhs_e);
        self.last_eval = None;
        // An angle in an order relation is its number in radians (π, θ, `30°`, `2 π`).
        let sides = match (self.eval_exact(lhs_e), self.eval_exact(rhs_e)) {
            (Ok(a), Ok(b)) => match (self.number_of_angle(a), self.number_of_angle(b)) {
                (Ok(a), Ok(b)) => Ok((a, b)),
                (Err(e), _) | (_, Err(e)) => Err(e.at(rhs_e.span)),
            },
            (Err(e), _) | (_, Err(e)) => Err(e),
        };
        let (lv, rv) = match sides {
            Ok((Value::Scalar(a), Value::Scalar(b))) => (a, b),
            Err(e) => return self.fail(tr, &e),
            Ok((a, b)) => {
                let e = EvalError {
                    span: rhs_e.span,
                    message: format!(
                        "type error: an order relation compares real numbers, not {} and {}",
                        kind_name(&a),
                        kind_name(&b)
                    )
                    .into(),
                    kind: ErrorKind::Type,
                };
                return self.fail(tr, &e);
            }
        };
        let ctx = self.sec.ctx.clone();
        let (pos, neg) = if matches!(rel.kind(), RelKind::Order { greater: true, .. }) {
            (lv.clone(), rv.clone())
        } else {
            (rv.clone(), lv.clone())
        };
        let diff = with_ctx(&ctx, || pos.clone() - neg.clone());
        let arith = |m: String| EvalError {
            span: rhs_e.span,
            message: m.into(),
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
        let strict = matches!(rel.kind(), RelKind::Order { strict: true, .. });
        let mut tr = tr;
        // A difference that is a number (no free symbol) is decided by its exact sign: the
        // normal form's zero test and, when it is not zero, certified enclosures refined until
        // they exclude zero. A number that fails goes on to the witness search below, which
        // gives the refutation its point of the assumption set.
        let mut numeric_sign = None;
        if ctx.is_numeric(&f) || ctx.is_pi_numeric(&f) {
            match ctx.sign_pi(&f) {
                Ok(s) if s > 0 || (s == 0 && !strict) => {
                    tr.verdict = Verdict::Verified;
                    tr.message = format!(
                        "{} is a number {}: its exact sign, from the exact value (an exact zero test, then certified enclosures refined until they exclude zero)",
                        if matches!(rel.kind(), RelKind::Order { greater: true, .. }) {
                            "lhs - rhs"
                        } else {
                            "rhs - lhs"
                        },
                        if s > 0 { "> 0" } else { "= 0" }
                    ).into();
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
        let pos_e = if matches!(rel.kind(), RelKind::Order { greater: true, .. }) {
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
                            if matches!(rel.kind(), RelKind::Order { greater: true, .. }) { "lhs" } else { "rhs" },
                            if positive { "positive" } else { "non-negative" },
                            if matches!(rel.kind(), RelKind::Order { greater: true, .. }) { "rhs" } else { "lhs" },
                            if ns < 0 { "< 0" } else { "= 0" },
                        ).into();
                        tr.float = self.float_at(lhs_e, rhs_e, &[], rel, None);
                        return tr;
                    }
                }
            }
        }
        // θ used as a number is bounded by its ranges, and π by rational bounds: true facts,
        // added to the hypotheses (and so to the test of every witness point).
        self.number_hyps();
        // Unknown signs (`|x| = σ x`) are split into cases (`check/signs.rs`).
        let cases = match self.sign_cases(&ctx.signs_in(&f)) {
            Ok(c) => c,
            Err(e) => return self.fail(tr, &arith(e.to_string())),
        };
        let hyps = self.sec.order.clone();
        let mut nonzero: Vec<Poly> = self.sec.nonzero.iter().map(|(_, p)| p.clone()).collect();
        for c in lv.conds().iter().chain(rv.conds()) {
            if !nonzero.contains(c) {
                nonzero.push(c.clone());
            }
        }
        // `E² ≤ c²` from certificates of its two factors `c ∓ E` (`check/signs.rs`).
        if numeric_sign.is_none() {
            if let Some(how) = self.square_against_number(lhs_e, rhs_e, rel, (&f, &cases)) {
                tr.verdict = Verdict::Verified;
                tr.message = how.into();
                tr.float = self.float_at(lhs_e, rhs_e, &nonzero, rel, None);
                return tr;
            }
        }
        let (diff_name, opposite) = if matches!(rel.kind(), RelKind::Order { greater: true, .. }) {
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
            super::signs::prove_cases(&ctx, &f, &hyps, &cases, strict, deg, opts, names)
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
                tr.message =
                    format!("certificate: {diff_name} {what} is {}", cert.describe(&ctx)).into();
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
            Ok(Outcome::Cases(how, degree)) => {
                tr.verdict = Verdict::Verified;
                tr.message =
                    format!("certificates in each case of the signs of the square roots: {how}")
                        .into();
                if degree > 0 {
                    tr.message
                        .push_str(&format!(" (sums of squares of degree ≤ {degree})"));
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
            let sides = super::sides::Sides {
                lhs: vec![lv.clone()],
                rhs: vec![rv.clone()],
                shape: super::sides::Shape::Scalar,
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
            let lhs = show_components(&[l.display()], sides.shape);
            let rhs = show_components(&[r.display()], sides.shape);
            let residual = dv.display();
            tr.witness = Some(Witness {
                angles: super::witness::angles_of(&pt, &point, &self.sec.ranges),
                math: WitnessMath::of(&point, &lhs, &rhs, &residual),
                point,
                lhs,
                rhs,
                residual,
                exact_point: WitnessPoint::of(&pt),
            });
            tr.float = self.float_at_point(lhs_e, rhs_e, &pt, rel);
            tr.verdict = Verdict::Refuted;
            tr.message = if let Some(s) = numeric_sign {
                format!(
                    "the inequality fails: {diff_name} is a number {} (its exact sign)",
                    if s < 0 { "< 0" } else { "= 0" }
                )
                .into()
            } else if degree == 0 {
                "the inequality fails at the witness point, which satisfies every assumption (no cheap certificate)".into()
            } else {
                format!(
                    "the inequality fails at the witness point, which satisfies every assumption (no certificate up to degree {degree})"
                ).into()
            };
            return tr;
        }
        tr.verdict = Verdict::Error;
        if let Some(a) = self.mixed_angle(&f) {
            tr.message = format!(
                "undecided: this inequality mixes the angle {a} as a number (radians) with its trigonometry; no certificate was found treating {a}, its cosine and its sine as independent (with the ranges and rational bounds of π), and no point of one real angle (every angle a rational number of degrees, in its range) where it fails; no verdict is given without one"
            ).into();
            tr.float = self.float_at(lhs_e, rhs_e, &nonzero, rel, None);
            return tr;
        }
        let tried = match (degree, budget.exhausted()) {
            (0, false) => format!("the cheap certificates; Gram matrices of degree {first} and above exceed the largest size searched"),
            (0, true) => format!("the cheap certificates; at degree {first} the Gram search stopped at its work budget of {STEP_WORK} operations"),
            (d, false) => format!("sums of squares with the order assumptions, bases up to degree {d}"),
            (d, true) => format!("sums of squares with the order assumptions, bases up to degree {d}; at the next degree the search stopped at its work budget of {STEP_WORK} operations"),
        };
        tr.message = format!(
            "undecided: no certificate was found ({tried}) and no point satisfying every assumption where the inequality fails (the natural candidates — the bounds of the order assumptions, 0, 1, 1/2, -1, 2, …, quarter turns and other rational points of the angles, the axes of unit vectors and quaternions, in every combination up to {} points — then random and systematic rational points); no verdict is given without one",
            super::candidates::CANDIDATE_POINTS
        ).into();
        tr.float = self.float_at(lhs_e, rhs_e, &nonzero, rel, None);
        tr
    }

    /// An angle value as its number in radians (an order relation compares numbers); other
    /// values as they are.
    fn number_of_angle(&self, v: Value<Ex>) -> Result<Value<Ex>, DomainError> {
        match v {
            Value::Angle(a) => {
                let mut dom = ExactDomain::new(self.sec.ctx.clone(), self.dens.clone());
                let ctx = self.sec.ctx.clone();
                Ok(Value::Scalar(with_ctx(&ctx, || dom.angle_scalar(&a))?))
            }
            v => Ok(v),
        }
    }

    /// The angle that `f` uses both as a number and in its trigonometry (its cosine or sine,
    /// or a scaled angle of it), if any.
    fn mixed_angle(&self, f: &Poly) -> Option<String> {
        let ctx = &self.sec.ctx;
        let gens = ctx.gens();
        let mut numbers: Vec<String> = Vec::new();
        let mut trig: Vec<String> = Vec::new();
        for v in f.vars() {
            match gens.get(v as usize).map(|g| &g.kind) {
                Some(GenKind::AngleValue { angle }) => numbers.push(angle.clone()),
                Some(GenKind::Cos { angle, .. } | GenKind::Sin { angle, .. }) => {
                    match split_scaled_angle(angle) {
                        Some((_, th)) => {
                            trig.push(th.to_string());
                            trig.push(angle.clone());
                        }
                        None => trig.push(angle.clone()),
                    }
                }
                _ => {}
            }
        }
        numbers
            .into_iter()
            .find(|a| trig.contains(a))
            .or_else(|| trig.into_iter().find(|a| split_scaled_angle(a).is_some()))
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
}

/// The samples the points of an assumption set are drawn from, in order: random samples with
/// unit vectors and quaternions projected from either pole, then every sample a witness is
/// looked for among (so that an assumption set with a witness point has a drawn point), then
/// further random and finer samples; each point is drawn where the last one was found.
fn order_samples() -> impl Iterator<Item = Sample> {
    let poles = (0..POLE_TRIES).map(Sample::Poles);
    let later = (1..SAMPLE_POINTS as u64).flat_map(|k| {
        let start = 1000 * k;
        let random = (start..start + 80).map(Sample::Poles);
        let fine = (start..start + 40).map(Sample::Fine);
        random.chain(fine)
    });
    poles.chain(witness_samples(0)).chain(later)
}

#[cfg(test)]
mod tests {
    use crate::check::testing;
    use crate::check::Verdict;
    use crate::lang::ast::{Assume, StmtKind};

    /// Decides the first step of each claim of `src` after its order assumptions, each made
    /// through [`Checker::assume_order`](crate::check::scope::Checker) in its own context.
    fn decide_all(src: &str) -> Vec<crate::check::StepTrace> {
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        let mut out = Vec::new();
        let mut k = 0;
        for st in &file.stmts {
            match &st.kind {
                StmtKind::Assume(Assume::Order { expr, strict }) => {
                    testing::enter(&mut ck, st);
                    ck.assume_order(st, expr, *strict);
                }
                StmtKind::Claim(_) => {
                    let s = testing::claim(&file, k);
                    k += 1;
                    testing::enter(&mut ck, s.st);
                    out.push(ck.decide_order(s.lhs, s.rhs, s.rel, s.line));
                }
                _ => {}
            }
        }
        out
    }

    #[test]
    fn a_square_is_certified_non_negative_and_x_is_not() {
        let tr = decide_all("scalar x\nclaim x^2 ≥ 0\nclaim x ≥ 0\n");
        assert_eq!(tr[0].verdict, Verdict::Verified, "{}", tr[0].message);
        // Without an assumption `x ≥ 0` has no certificate: a negative `x` refutes it.
        assert_eq!(tr[1].verdict, Verdict::Refuted, "{}", tr[1].message);
        let w = tr[1].witness.as_ref().expect("a witness");
        let x = &w.point.iter().find(|(n, _)| n == "x").expect("x").1;
        assert!(x.starts_with('-'), "x = {x}");
    }

    #[test]
    fn an_order_assumption_is_a_hypothesis_of_the_certificate() {
        let tr = decide_all("scalar x\nassume x ≥ 1\nclaim x ≥ 0\nclaim x^2 ≥ x\nclaim x ≥ 2\n");
        assert_eq!(tr[0].verdict, Verdict::Verified, "{}", tr[0].message);
        assert_eq!(tr[1].verdict, Verdict::Verified, "{}", tr[1].message);
        // A witness of a refutation satisfies the assumption: `1 ≤ x < 2`.
        assert_eq!(tr[2].verdict, Verdict::Refuted, "{}", tr[2].message);
        let w = tr[2].witness.as_ref().expect("a witness");
        let x = &w.point.iter().find(|(n, _)| n == "x").expect("x").1;
        assert!(!x.starts_with('-') && x != "0", "x = {x}");
    }

    #[test]
    fn an_assumption_that_contradicts_the_others_is_not_used() {
        let src = "scalar x\nassume x ≥ 1\nassume x ≤ 0\n";
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        for st in &file.stmts[1..] {
            let StmtKind::Assume(Assume::Order { expr, strict }) = &st.kind else {
                panic!("an order assumption");
            };
            testing::enter(&mut ck, st);
            ck.assume_order(st, expr, *strict);
        }
        // The second is reported where it is made, naming the first, and is not in force.
        let [crate::check::Item::Step(tr)] = &ck.items[..] else {
            panic!("one error step: {:?}", ck.items);
        };
        assert_eq!((tr.line, tr.verdict), (3, Verdict::Error));
        assert!(
            tr.message.contains("contradict") && tr.message.contains("2"),
            "{}",
            tr.message
        );
        assert_eq!(ck.sec.order_src.len(), 1);
        assert!(ck.failed.iter().any(|f| f.name == "x" && f.line == 3));
    }
}
