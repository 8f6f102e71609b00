//! The hook of the independent audit (`crate::audit`): hands it a decided step with what it
//! needs (the sides' syntax trees, the names and the assumptions in force) and lets it take
//! away a verdict it finds wrong. Nothing of the decision is shared with it.

use super::scope::Checker;
use super::trace::StepTrace;
use crate::audit::{Input, Range, Scope};
use crate::lang::ast::{Expr, Rel};

impl Checker<'_> {
    /// Reviews the step `lhs REL rhs` just decided into `tr`.
    pub(super) fn audit_step(&self, lhs: &Expr, rhs: &Expr, rel: Rel, tr: &mut StepTrace) {
        crate::audit::testing::apply(tr);
        let input = Input {
            lhs,
            rhs,
            rel,
            env: Scope {
                decls: &self.env.decls,
                lets: &self.env.lets,
                substs: &self.env.substs,
                fns: &self.env.fns,
            },
            orders: self
                .sec
                .order_src
                .iter()
                .map(|o| (&o.expr, o.strict, o.line))
                .collect(),
            ranges: self
                .sec
                .ranges
                .iter()
                .map(|r| Range {
                    angle: r.angle.clone(),
                    lo: r.lo.clone(),
                    lo_strict: r.lo_strict,
                    hi: r.hi.clone(),
                    hi_strict: r.hi_strict,
                    lo_unbounded: r.lo_unbounded,
                    hi_unbounded: r.hi_unbounded,
                    line: r.line,
                })
                .collect(),
            units: self.sec.units.iter().map(|(_, c)| c.clone()).collect(),
            nonzero: self.sec.nonzero_src.iter().map(|(e, l)| (e, *l)).collect(),
        };
        crate::audit::review(&input, tr);
    }
}
