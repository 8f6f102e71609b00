//! Contradictory order assumptions: the search for a certificate that the order assumptions in
//! force have no common point (one of them fails wherever the others hold, or `-1 ≥ 0`), made once
//! for each set of assumptions in the same generators, and the error step of a statement that
//! meets such a set or an order assumption that cannot be evaluated in its context.

use crate::check::certify::MAX_CERT_DEGREE;
use crate::check::scope::Checker;
use crate::check::trace::*;
use crate::exact::ex::with_ctx;
use crate::exact::poly::Poly;
use crate::lang::ast::{Expr, Rel};
use crate::lang::eval::{ErrorKind, EvalError};
use crate::lang::Message;
use crate::order::sos::{certify_with, Budget, Hyp, Opts, Search};
use std::rc::Rc;

/// The work budget of the search for a contradiction among the order assumptions.
const CONTRADICTION_WORK: u64 = 1_000_000_000;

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
        // A true fact of numbers (line 0: the bounds of π) is never the one blamed.
        if info.get(i).is_some_and(|x| x.0 == 0) {
            continue;
        }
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
                .filter(|&l| l != 0)
                .collect();
            let rel = if *strict { ">" } else { "≥" };
            let proof = format!("{} = {} {rel} 0", ctx.display(t), cert.describe(ctx));
            let why = match which.and_then(|i| info.get(i).map(|x| (i, x))) {
                Some((i, (line, reads))) => {
                    if *line != 0 {
                        lines.push(*line);
                    }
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

impl Checker<'_> {
    /// When the order assumptions in force contradict each other (and no point is known to
    /// satisfy them), why, naming the lines involved; `line` is the statement that meets them.
    pub(super) fn assumptions_contradict(&mut self, line: usize) -> Option<Message> {
        self.contradiction_at(line, false)
    }

    /// [`Checker::assumptions_contradict`] for the statement of `line`; `subst` when it is a
    /// substitution (named beside the order assumptions).
    pub(in crate::check) fn contradiction_at(
        &mut self,
        line: usize,
        subst: bool,
    ) -> Option<Message> {
        if !self.sec.order_failed.is_empty()
            || self.sec.order.is_empty()
            || self.sec.facts.has_point()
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
            return Some(
                Message::text("the assumptions contradict each other: under the substitution of ")
                    .line(line)
                    .and(", no point satisfies the order assumptions of ")
                    .lines(&lines)
                    .and(format!(" ({why})")),
            );
        }
        if lines.is_empty() {
            lines.push(line);
        }
        Some(
            Message::text(
                "the assumptions contradict each other: no point satisfies the order assumptions of ",
            )
            .lines(&lines)
            .and(format!(" ({why})")),
        )
    }

    /// The error step for a statement that meets order assumptions which contradict each
    /// other (a certificate that one of them fails where the others hold, or of `-1 ≥ 0`), or
    /// an order assumption that cannot be evaluated in its context: no verdict is given from
    /// such a set.
    pub(in crate::check) fn order_contradiction(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        line: usize,
    ) -> Option<StepTrace> {
        let message = if let Some((l, why)) = self.sec.order_failed.first().cloned() {
            Message::text("the order assumption of ")
                .line(l)
                .and(" cannot be evaluated here (")
                .then(&why)
                .and("); the step is not judged without it")
        } else {
            self.assumptions_contradict(line)?
        };
        let tr = self.empty_trace(line, rel, lhs_e, rhs_e);
        let e = EvalError {
            span: rhs_e.span,
            message,
            kind: ErrorKind::Arithmetic,
        };
        Some(self.fail(tr, &e))
    }
}
