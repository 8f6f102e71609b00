//! Order: order assumptions (`assume x ≥ 0`, `assume A > B`), inequality steps (`≤ < ≥ >`)
//! decided by exact certificates ([`crate::order::sos`]) or refuted at a witness point that
//! satisfies every assumption, and contradictory assumptions.

use super::checker::Checker;
use super::fmt::show_components;
use super::trace::*;
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::point::Point;
use crate::exact::poly::{Poly, Var};
use crate::lang::ast::{Expr, Rel, Stmt};
use crate::lang::eval::{kind_name, DomainError, ErrorKind, EvalError, Value};
use crate::order::sos::{certify, Hyp, Search};

/// The largest half degree of the monomial bases a certificate search tries.
pub(super) const MAX_CERT_DEGREE: u32 = 3;

/// An order assumption: `expr > 0` (`strict`) or `expr ≥ 0`, its line and its source text.
#[derive(Clone, Debug)]
pub(super) struct OrderSrc {
    pub(super) expr: Expr,
    pub(super) strict: bool,
    pub(super) line: usize,
    pub(super) text: String,
}

impl Checker<'_> {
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
            }
            Err(e) => {
                self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                let mut names = Vec::new();
                crate::lang::eval::collect_names(expr, &mut names);
                for m in names {
                    self.fail_name(&m, st.line, "assume", true);
                }
            }
        }
    }

    /// Evaluates the order assumptions in force in the current statement's context.
    pub(super) fn refresh_order(&mut self) {
        let src = self.sec.order_src.clone();
        let mut out = Vec::new();
        for o in src {
            if let Ok(p) = self.sign_poly_of(&o.expr) {
                let label = o.text.trim_start_matches("assume").trim().to_string();
                out.push(Hyp {
                    poly: p,
                    strict: o.strict,
                    label,
                });
            }
        }
        // The exact engine splits square roots of products of factors known non-negative.
        self.sec
            .ctx
            .set_nonneg(out.iter().map(|h| h.poly.clone()).collect());
        self.sec.order = out;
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

    /// When the order assumptions in force contradict each other (a certificate of
    /// `-1 ≥ 0`), the error step for the statement that meets them.
    pub(super) fn order_contradiction(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        line: usize,
    ) -> Option<StepTrace> {
        if self.sec.order.is_empty() {
            return None;
        }
        let ctx = self.sec.ctx.clone();
        let hyps = self.sec.order.clone();
        let search = with_ctx(&ctx, || {
            certify(&ctx, &Poly::int(-1), &hyps, false, MAX_CERT_DEGREE)
        });
        let Ok(Search::Proved(cert)) = search else {
            return None;
        };
        let lines: Vec<String> = self
            .sec
            .order_src
            .iter()
            .map(|o| o.line.to_string())
            .collect();
        let mut tr = self.empty_trace(line, rel, lhs_e, rhs_e.span);
        let e = EvalError {
            span: rhs_e.span,
            message: format!(
                "the assumptions contradict each other: the order assumptions of lines {} give -1 = {} ≥ 0",
                lines.join(", "),
                cert.describe(&ctx)
            ),
            kind: ErrorKind::Arithmetic,
        };
        tr = self.fail(tr, &e);
        Some(tr)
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
        let hyps = self.sec.order.clone();
        let mut tr = tr;
        let mut nonzero: Vec<Poly> = self.sec.nonzero.iter().map(|(_, p)| p.clone()).collect();
        for c in lv.conds().iter().chain(rv.conds()) {
            if !nonzero.contains(c) {
                nonzero.push(c.clone());
            }
        }
        // The cheapest certificates first, then a witness, then larger certificates.
        let first = f.total_degree().div_ceil(2).max(1);
        let fails = |pt: &Point| -> bool {
            let v = with_ctx(&ctx, || pt.eval(&Ex::poly(&ctx, f.clone())));
            let s = match v.sign() {
                Ok(s) => s,
                Err(_) => return false,
            };
            (s < 0 || (strict && s == 0)) && self.order_holds_at(pt)
        };
        let mut search = with_ctx(&ctx, || certify(&ctx, &f, &hyps, strict, first));
        let mut early_witness = None;
        if matches!(search, Ok(Search::Undecided { .. })) {
            early_witness = self.good_point(&[], &nonzero, 0, &fails);
            if early_witness.is_none() && first < MAX_CERT_DEGREE {
                search = with_ctx(&ctx, || certify(&ctx, &f, &hyps, strict, MAX_CERT_DEGREE));
            }
        }
        let degree = match search {
            Ok(Search::Proved(cert)) => {
                tr.verdict = Verdict::Verified;
                let what = if strict { "> 0" } else { "≥ 0" };
                tr.message = format!(
                    "certificate: {} {what} is {}",
                    if matches!(rel, Rel::Ge | Rel::Gt) {
                        "lhs - rhs"
                    } else {
                        "rhs - lhs"
                    },
                    cert.describe(&ctx)
                );
                if cert.degree > 0 {
                    tr.message
                        .push_str(&format!(" (sums of squares of degree ≤ {})", cert.degree));
                }
                tr.float = self.float_at(lhs_e, rhs_e, &nonzero, rel, None);
                return tr;
            }
            Ok(Search::Undecided { degree }) => degree,
            Err(e) => return self.fail(tr, &DomainError::Exact(e).at(rhs_e.span)),
        };
        // A witness: a point of the assumption set (order assumptions included) where the
        // inequality fails.
        if let Some(pt) = early_witness.or_else(|| self.good_point(&[], &nonzero, 0, &fails)) {
            let (l, r) = with_ctx(&ctx, || (pt.eval(&lv), pt.eval(&rv)));
            let dv = with_ctx(&ctx, || l.clone() - r.clone());
            let sides = super::decide::Sides {
                lhs: vec![lv.clone()],
                rhs: vec![rv.clone()],
                shape: super::decide::Shape::Scalar,
            };
            let point = self.relevant_point(&pt, &sides);
            tr.witness = Some(Witness {
                angles: super::witness::angles_of(&pt, &point),
                point,
                lhs: show_components(&[l.display()], sides.shape),
                rhs: show_components(&[r.display()], sides.shape),
                residual: dv.display(),
            });
            tr.float = self.float_at_point(lhs_e, rhs_e, &pt, rel);
            tr.verdict = Verdict::Refuted;
            tr.message = format!(
                "the inequality fails at the witness point, which satisfies every assumption (no certificate up to degree {degree})"
            );
            return tr;
        }
        tr.verdict = Verdict::Error;
        tr.message = format!(
            "undecided: no certificate was found (sums of squares with the order assumptions, bases up to degree {degree}) and no point satisfying every assumption where the inequality fails; no verdict is given without one"
        );
        tr.float = self.float_at(lhs_e, rhs_e, &nonzero, rel, None);
        tr
    }

    /// The unknown signs among `signs` that the order assumptions in force decide: `σ = 1`
    /// where a certificate shows its root non-negative, `σ = -1` where non-positive.
    pub(super) fn decided_signs(&self, signs: &[Var]) -> Vec<(Var, i64)> {
        if self.sec.order.is_empty() {
            return Vec::new();
        }
        let ctx = self.sec.ctx.clone();
        let hyps = self.sec.order.clone();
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
            let proves = |q: &Poly| {
                matches!(
                    with_ctx(&ctx, || certify(&ctx, q, &hyps, false, MAX_CERT_DEGREE)),
                    Ok(Search::Proved(_))
                )
            };
            if proves(&p) {
                out.push((v, 1));
            } else if proves(&p.neg()) {
                out.push((v, -1));
            }
        }
        out
    }
}
