//! Deciding one step exactly: the first attempt with a small budget, refutation at rational
//! points before expansion, the comparison of normal forms and the side conditions of a verdict.

use super::fmt::show_components;
use super::hints;
use super::scope::{overlaps, Checker};
use super::sides::{align, flatten, Failing, Outcome, Sides};
use super::trace::*;
use crate::exact::ctx::GenKind;
use crate::exact::ctx::WORK_LIMIT;
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::poly::{Poly, Var};
use crate::lang::ast::{DeclKind, Expr, ExprKind, Rel, RelKind};
use crate::lang::diag::Span;
use crate::lang::domain::{ExactDomain, PointDomain};
use crate::lang::eval::{DomainError, EvalError, Evaluator, Value};
use crate::scalar::Scalar;

/// The work budget of the first attempt at a step; a step that needs more is first evaluated
/// at rational points (see `Checker::decide`).
pub(super) const FIRST_TRY_WORK: u64 = 1_000_000;
/// How many rational points are tried before a large step is expanded.
const POINT_TRIES: u64 = 6;

/// The message of a step whose sides differ as normal forms but for which no point of the
/// assumption set separating them was found: it is not refuted without a witness.
pub(super) const NO_WITNESS: &str = "undecided: the two sides differ as normal forms, but no point satisfying every assumption where they differ was found (small integers, halves and random rationals were tried); no verdict is given without a witness";

impl Checker<'_> {
    /// Decides `lhs REL rhs` without branches: first with a small work budget; a step that
    /// needs more is first evaluated at rational points of the assumption set, so that a false
    /// claim is refuted there without expanding it, and only a claim that agrees at the points
    /// is expanded with the full budget.
    pub(super) fn decide_plain(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        line: usize,
    ) -> StepTrace {
        if rel.is_order() {
            return self.decide_order(lhs_e, rhs_e, rel, line);
        }
        if let Some(tr) = self.order_contradiction(lhs_e, rhs_e, rel, line) {
            return tr;
        }
        self.read_lists_as_angles(lhs_e, rhs_e);
        // The laws of the algebra first: equal normal forms verify the step; sides the laws
        // bring to different normal forms and whose expansion would be large are tried at
        // points before they are expanded (the first attempt could not expand them).
        match self.decide_by_laws(lhs_e, rhs_e, rel, line) {
            LawsOutcome::Verified(tr) => return *tr,
            LawsOutcome::Large => {
                self.last_eval = None;
                if let Some(tr) = self.refute_at_points(lhs_e, rhs_e, rel, line) {
                    return tr;
                }
                return self.decide_expanded(lhs_e, rhs_e, rel, line);
            }
            LawsOutcome::Nothing => {}
        }
        let ctx = self.sec.ctx.clone();
        let used = ctx.work_used();
        let start = used.max(WORK_LIMIT.saturating_sub(FIRST_TRY_WORK));
        ctx.set_work_used(start);
        let tr = self.decide_expanded(lhs_e, rhs_e, rel, line);
        // The work limit was reached: the error says so, or one that the limit caused (a
        // value that carried it into another message; every later charge fails too).
        let limited = tr.work_limit || ctx.work_used() > WORK_LIMIT;
        if !(tr.verdict == Verdict::Error && limited) {
            // The statement is charged what the first attempt spent.
            ctx.set_work_used(used.saturating_add(ctx.work_used().saturating_sub(start)));
            return tr;
        }
        ctx.set_work_used(used);
        self.last_eval = None;
        if let Some(tr) = self.refute_at_points(lhs_e, rhs_e, rel, line) {
            return tr;
        }
        self.decide_expanded(lhs_e, rhs_e, rel, line)
    }

    /// A bracket list of declared angles only (`[a, b, c]`) is a vector of numbers, except
    /// where it is compared with an angle list (`to_euler(…) = [a, b, c]`): then it is read as
    /// the angle list it was meant to be, in every evaluation of the step.
    fn read_lists_as_angles(&mut self, lhs_e: &Expr, rhs_e: &Expr) {
        for (list, other) in [(rhs_e, lhs_e), (lhs_e, rhs_e)] {
            let ExprKind::Vector(items) = &list.kind else {
                continue;
            };
            if self.env.angle_lists.contains(&list.span) {
                continue;
            }
            let all_angles = items
                .iter()
                .all(|e| matches!(self.eval_exact(e), Ok(Value::Angle(_))));
            if all_angles && matches!(self.eval_exact(other), Ok(Value::Angles(_))) {
                self.env.angle_lists.insert(list.span);
                self.last_eval = None;
            }
        }
    }

    /// Looks for a rational point of the assumption set where the two sides differ, evaluating
    /// them there without normal forms. A refuted `=` or `~` (or a verified `≠`) with that point
    /// as its witness, or `None`. A `=` whose sides take square roots is left to the normal
    /// forms, which tell a sign ambiguity from a refutation.
    fn refute_at_points(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        line: usize,
    ) -> Option<StepTrace> {
        if rel.kind() == RelKind::Equation && self.takes_roots(&[lhs_e, rhs_e]) {
            return None;
        }
        let units: Vec<Vec<String>> = self.sec.units.iter().map(|(_, g)| g.clone()).collect();
        for sample in 0..POINT_TRIES {
            let mut dom = PointDomain::new(self.dens.clone(), units.clone(), sample);
            dom.angle_numbers = false;
            let pctx = dom.ctx.clone();
            let env = &self.env;
            let conds_hold = self.sec.nonzero_src.iter().all(|(e, _)| {
                with_ctx(&pctx, || match Evaluator::new(env, &mut dom).eval(e) {
                    Ok(Value::Scalar(x)) => x.zero_status() == Some(false),
                    _ => false,
                })
            });
            if !conds_hold {
                continue;
            }
            let sides = with_ctx(&pctx, || {
                let l = Evaluator::new(env, &mut dom).eval(lhs_e);
                let r = Evaluator::new(env, &mut dom).eval(rhs_e);
                (l, r)
            });
            let (Ok(l), Ok(r)) = sides else {
                continue;
            };
            if matches!(l, Value::Branches(_)) || matches!(r, Value::Branches(_)) {
                return None;
            }
            // Whether a vector may stand for a pure quaternion is decided exactly.
            if matches!(
                (&l, &r),
                (Value::Vector(_), Value::Quat(_)) | (Value::Quat(_), Value::Vector(_))
            ) {
                return None;
            }
            let Ok((x, y, shape)) = align(l, r) else {
                return None;
            };
            let verdict = with_ctx(&pctx, || {
                let nonzero = |v: Ex| v.zero_status();
                let d: Vec<Option<bool>> = x
                    .iter()
                    .zip(&y)
                    .map(|(a, b)| nonzero(a.clone() - b.clone()))
                    .collect();
                let p: Vec<Option<bool>> = x
                    .iter()
                    .zip(&y)
                    .map(|(a, b)| nonzero(a.clone() + b.clone()))
                    .collect();
                if d.iter().chain(p.iter()).any(|z| z.is_none()) {
                    return None;
                }
                let differs = d.contains(&Some(false));
                let opposite = p.iter().all(|z| *z == Some(true));
                Some(match rel.kind() {
                    RelKind::UpToSign => differs && !opposite,
                    _ => differs,
                })
            });
            match verdict {
                None => return None,
                Some(false) => continue,
                Some(true) => {}
            }
            let mut tr = self.empty_trace(line, rel, lhs_e, rhs_e);
            let w = with_ctx(&pctx, || {
                let show = |v: &[Ex]| {
                    show_components(&v.iter().map(|x| x.display()).collect::<Vec<_>>(), shape)
                };
                let d: Vec<Ex> = x
                    .iter()
                    .zip(&y)
                    .map(|(a, b)| a.clone() - b.clone())
                    .collect();
                let mut residual = show(&d);
                if rel.kind() == RelKind::UpToSign {
                    let p: Vec<Ex> = x
                        .iter()
                        .zip(&y)
                        .map(|(a, b)| a.clone() + b.clone())
                        .collect();
                    residual = format!("{residual}; lhs + rhs = {}", show(&p));
                }
                let (point, lhs, rhs) = (dom.shown(), show(&x), show(&y));
                Witness {
                    angles: Vec::new(),
                    math: WitnessMath::of(&point, &lhs, &rhs, &residual),
                    point,
                    lhs,
                    rhs,
                    residual,
                    exact_point: WitnessPoint {
                        shown: dom.shown(),
                        degrees: Vec::new(),
                    },
                }
            });
            tr.float = self.float_in(lhs_e, rhs_e, dom.f64_domain(), rel);
            tr.witness = Some(w);
            // Order relations are decided in `check/order.rs` and never reach here.
            tr.verdict = verdict_of(rel, false);
            tr.message = match rel.kind() {
                RelKind::UpToSign => "not equal up to sign: the sides differ at the witness point, also after negating one (found before expanding them)".into(),
                _ => "the two sides differ at the witness point (found before expanding them)"
                    .into(),
            };
            return Some(tr);
        }
        None
    }

    /// Whether the expressions (through their `let`s and the substitutions in force) take a
    /// square root of something that is not a number.
    pub(super) fn takes_roots(&self, exprs: &[&Expr]) -> bool {
        let mut all: Vec<Expr> = exprs.iter().map(|e| (*e).clone()).collect();
        for n in self.reachable_names(exprs) {
            if let Some(e) = self.env.lets.get(&n) {
                all.push(e.clone());
            }
            for (t, v) in &self.env.substs {
                if overlaps(t, &n) {
                    all.push(v.clone());
                }
            }
        }
        fn roots(e: &Expr) -> bool {
            // An even power of a norm is a polynomial: `|q|²`.
            if let ExprKind::Pow { base, exp } = &e.kind {
                if let ExprKind::Norm { arg, .. } = &base.kind {
                    if exp % 2 == 0 {
                        return roots(arg);
                    }
                }
            }
            let own = match &e.kind {
                ExprKind::Call { func, .. } => func.spec().takes_roots(),
                ExprKind::Norm { .. } => true,
                _ => false,
            };
            let mut child = false;
            crate::lang::eval::for_each_child(e, &mut |c| child = child || roots(c));
            own || child
        }
        all.iter().any(roots)
    }

    /// Decides `lhs REL rhs` by normal forms.
    fn decide_expanded(&mut self, lhs_e: &Expr, rhs_e: &Expr, rel: Rel, line: usize) -> StepTrace {
        let mut tr = self.empty_trace(line, rel, lhs_e, rhs_e);
        if let Some(m) = self.unit_conflict() {
            let e = EvalError {
                span: rhs_e.span,
                message: m.into(),
                kind: crate::lang::eval::ErrorKind::Type,
            };
            return self.fail(tr, &e);
        }
        // The left side is the previous expression of the chain: reuse its value when nothing
        // it depends on has changed since.
        let cached = match self.last_eval.take() {
            Some(k) if self.still_valid(&k, lhs_e) => Some(k.value),
            _ => None,
        };
        let lv = match cached {
            Some(v) => v,
            None => match self.eval_exact(lhs_e) {
                Ok(v) => v,
                Err(e) => return self.fail_with_hints(tr, &e, lhs_e, rhs_e, rel),
            },
        };
        let kept = match self.eval_kept(rhs_e) {
            Ok(k) => k,
            Err(e) => return self.fail_with_hints(tr, &e, lhs_e, rhs_e, rel),
        };
        let rv = kept.value.clone();
        self.last_eval = Some(kept);
        // A case split holds when every branch does.
        let pairs = branch_pairs(lv, rv);
        let mut all_conds: Vec<Poly> = Vec::new();
        let mut labelled: Vec<(String, Poly)> = Vec::new();
        let mut failing: Option<Failing> = None;
        let mut ambiguous = false;
        let mut ambiguous_sides: Option<(String, Sides)> = None;
        let mut ambiguous_all: Vec<Sides> = Vec::new();
        let mut split_how: Option<String> = None;
        let mut sides_for_float: Option<Sides> = None;
        for (label, a, b) in pairs {
            let (a, b) = match self.angle_as_number(a, b) {
                Ok(p) => p,
                Err(e) => {
                    let e = EvalError {
                        span: rhs_e.span,
                        message: e.to_string().into(),
                        kind: crate::lang::eval::ErrorKind::Arithmetic,
                    };
                    return self.fail(tr, &e);
                }
            };
            if let Some(m) = vector_against_quaternion(&a, &b) {
                let e = EvalError {
                    span: rhs_e.span,
                    message: m.into(),
                    kind: crate::lang::eval::ErrorKind::Type,
                };
                return self.fail(tr, &e);
            }
            let (x, y, shape) = match align(a, b) {
                Ok(t) => t,
                Err(m) => {
                    let e = EvalError {
                        span: rhs_e.span,
                        message: m.to_string().into(),
                        kind: crate::lang::eval::ErrorKind::Type,
                    };
                    return self.fail(tr, &e);
                }
            };
            let sides = Sides {
                lhs: x,
                rhs: y,
                shape,
            };
            for v in sides.lhs.iter().chain(sides.rhs.iter()) {
                if let Some(e) = v.err() {
                    return self.fail(tr, &DomainError::Exact(e.clone()).at(rhs_e.span));
                }
                for c in v.conds() {
                    if !all_conds.contains(c) {
                        all_conds.push(c.clone());
                    }
                    if !labelled.iter().any(|(l, p)| *l == label && p == c) {
                        labelled.push((label.clone(), c.clone()));
                    }
                }
            }
            match self.compare(&sides, rel) {
                Ok(Outcome::Holds) => {
                    if sides_for_float.is_none() {
                        sides_for_float = Some(sides);
                    }
                }
                Ok(Outcome::SignAmbiguous) => {
                    ambiguous = true;
                    ambiguous_all.push(sides.clone());
                    if ambiguous_sides.is_none() {
                        ambiguous_sides = Some((label, sides));
                    }
                }
                Ok(Outcome::Fails { signs }) => {
                    if failing.is_none() {
                        failing = Some((label, sides, signs));
                    }
                }
                Err(e) => return self.fail(tr, &e.at(rhs_e.span)),
            }
        }
        tr.side_conditions = self.side_conditions(&labelled);
        let nonzero: Vec<Poly> = all_conds
            .iter()
            .cloned()
            .chain(self.sec.nonzero.iter().map(|(_, p)| p.clone()))
            .collect();
        // With a `±` root, `≠` and `~` are still decided by a point where the principal roots
        // make the sides differ: there the sides are not equal (and not opposite) whatever the
        // sign stands for.
        // So is `=`: a point where the principal roots make the sides differ refutes it, and
        // otherwise the step is split on the signs (`check/signs.rs`).
        if ambiguous && failing.is_none() && !rel.is_order() {
            if let Some((label, sides)) = ambiguous_sides.take() {
                if self.witness(&sides, &[], &nonzero, rel).is_some() {
                    failing = Some((label, sides, Vec::new()));
                    ambiguous = false;
                } else if rel.kind() == RelKind::Equation {
                    split_how = self.equal_by_sign_cases(&ambiguous_all);
                    if split_how.is_some() {
                        ambiguous = false;
                        if sides_for_float.is_none() {
                            sides_for_float = Some(sides);
                        }
                    }
                }
            }
        }
        if ambiguous && failing.is_none() {
            tr.verdict = Verdict::Error;
            tr.message = match rel.kind() {
                RelKind::Equation => "sign ambiguity: the two sides agree only for one choice of the sign of a square root; write `~` to compare up to sign".into(),
                _ => "sign ambiguity: the relation depends on the sign of a square root of a symbolic value".into(),
            };
            let span = rhs_e.span;
            tr.diagnostic = Some(self.render(span, &tr.message));
            return tr;
        }
        match failing {
            None => {
                tr.verdict = verdict_of(rel, true);
                tr.message = match (rel.kind(), split_how) {
                    (RelKind::Disequation, _) => "the two sides are identically equal".into(),
                    (RelKind::UpToSign, _) => "equal up to sign, identically".into(),
                    (_, Some(how)) => how.into(),
                    _ => "identically equal".into(),
                };
                if let Some(s) = &sides_for_float {
                    tr.float = self.float_at(lhs_e, rhs_e, &nonzero, rel, Some(&s.values()));
                }
            }
            Some((label, sides, signs)) => {
                let w = self.witness(&sides, &signs, &nonzero, rel);
                tr.verdict = if w.is_some() {
                    verdict_of(rel, false)
                } else {
                    Verdict::Error
                };
                tr.message = match (&w, rel.kind()) {
                    (Some(_), RelKind::UpToSign) => "not equal up to sign: the sides differ at the witness point, also after negating one".into(),
                    (Some(_), _) => "the two sides differ at the witness point".into(),
                    (None, _) => NO_WITNESS.into(),
                };
                if !label.is_empty() {
                    tr.message.push_str(&format!(" ({label})"));
                }
                let pt = w.map(|(w, pt)| {
                    tr.float = self.float_at_point(lhs_e, rhs_e, &pt, rel);
                    tr.witness = Some(w);
                    pt
                });
                if rel.kind() == RelKind::Equation && tr.verdict == Verdict::Refuted {
                    set_hints(&mut tr, hints::find(self, lhs_e, rhs_e, pt.as_ref()));
                }
            }
        }
        tr
    }

    /// An error step; for an angle that is not exact (`cos(60)`, 60 radians), with the hints
    /// that make the step hold (`cos(60°)`).
    fn fail_with_hints(
        &mut self,
        tr: StepTrace,
        e: &EvalError,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
    ) -> StepTrace {
        let mut tr = self.fail(tr, e);
        if rel.kind() == RelKind::Equation
            && e.kind == crate::lang::eval::ErrorKind::UnsupportedAngle
        {
            let found = hints::find_for_error(self, lhs_e, rhs_e);
            set_hints(&mut tr, found);
        }
        tr
    }

    pub(super) fn side_conditions(&self, conds: &[(String, Poly)]) -> Vec<SideCondition> {
        let mut out: Vec<SideCondition> = conds
            .iter()
            .filter(|(_, c)| !self.never_zero(c))
            .map(|(label, c)| {
                let c = self.simplify_condition(c);
                let assumed = self.sec.nonzero.iter().any(|(_, p)| {
                    let p = self.simplify_condition(p);
                    c.div_exact(&p).is_some_and(|q| q.as_constant().is_some())
                });
                // In a case split, each branch has its own condition.
                let within = if label.is_empty() {
                    String::new()
                } else {
                    format!(", in {label}")
                };
                SideCondition::new(format!("{} ≠ 0{within}", self.sec.ctx.display(&c)), assumed)
            })
            .collect();
        out.dedup();
        out
    }

    /// A substitution that replaces some but not all components of a unit-constrained symbol
    /// would leave the others constrained by a relation that mentions the replaced one, which
    /// the normal form cannot see; such a step is an error rather than a wrong verdict.
    fn unit_conflict(&mut self) -> Option<String> {
        let units = self.sec.units.clone();
        let active = |n: &str| self.env.substs.iter().any(|(k, _)| k == n);
        let mut full: Vec<(String, Vec<String>)> = Vec::new();
        for (shown, comps) in &units {
            let covered = comps
                .iter()
                .filter(|c| {
                    active(c)
                        || c.rsplit_once('_').is_some_and(|(b, k)| {
                            active(b)
                                || (k != "w"
                                    && self.env.decls.get(b) == Some(&DeclKind::Quaternion)
                                    && active(&format!("{b}_v")))
                        })
                })
                .count();
            if covered > 0 && covered < comps.len() {
                return Some(format!(
                    "the unit constraint |{shown}| = 1 and a substitution for only some of its components cannot be combined; substitute all of its components, or state the constraint on the remaining ones"
                ));
            }
            if covered == comps.len() {
                full.push((shown.clone(), comps.clone()));
            }
        }
        // When every component is substituted, the substituted values must themselves satisfy
        // the constraint, or the claim would be decided off the assumption set.
        for (shown, comps) in full {
            let mut sum = Ex::zero();
            for c in &comps {
                let e = Expr::new(ExprKind::Name(c.clone()), Span::new(0, 0));
                match self.eval_exact(&e) {
                    Ok(Value::Scalar(x)) => sum = sum + x.clone() * x,
                    _ => {
                        return Some(format!(
                            "the substitution for the components of {shown} cannot be evaluated"
                        ))
                    }
                }
            }
            let d = sum.clone() - Ex::one();
            if !matches!(d.zero_decision(), Ok(crate::exact::ex::ZeroDecision::Zero)) {
                return Some(format!(
                    "the substitution for {shown} does not keep the unit constraint |{shown}| = 1 (under it |{shown}|² = {}); the step would be decided off the assumptions",
                    sum.display()
                ));
            }
        }
        None
    }

    /// Whether `c` is visibly positive for every real value: a positive constant plus terms
    /// with positive coefficients and even powers only (`1 + a²`). Such a condition is not a
    /// condition and is not reported.
    pub(super) fn never_zero(&self, c: &Poly) -> bool {
        let c = self.simplify_condition(c);
        let gens = self.sec.ctx.gens();
        let real = |v: Var| {
            matches!(
                gens.get(v as usize).map(|g| &g.kind),
                Some(
                    GenKind::Free
                        | GenKind::Cos { .. }
                        | GenKind::Sin { .. }
                        | GenKind::Unit { .. }
                        | GenKind::AngleValue { .. }
                )
            )
        };
        c.constant_term().signum() > 0
            && c.terms().all(|t| {
                t.coeff.signum() > 0 && t.vars().iter().all(|(v, e)| e % 2 == 0 && real(*v))
            })
    }

    /// A side condition `c ≠ 0` without the factors that never vanish: unknown signs (`σ = ±1`)
    /// and the constant content, so `4 q_w σ₁ ≠ 0` reads `q_w ≠ 0`.
    pub(super) fn simplify_condition(&self, c: &Poly) -> Poly {
        let mut c = c.clone();
        for v in self.sec.ctx.signs_in(&c) {
            if c.terms().all(|t| t.exp(v) == 1) {
                if let Some(q) = c.div_exact(&Poly::var(v)) {
                    c = q;
                }
            }
        }
        if let Some(lc) = c.leading().map(|t| t.coeff.clone()) {
            if let Some(inv) = lc.inv() {
                c = c.scale(&inv);
            }
        }
        c
    }
}

/// Pairs up the branches of a case split (or the single values).
fn branch_pairs(a: Value<Ex>, b: Value<Ex>) -> Vec<(String, Value<Ex>, Value<Ex>)> {
    match (a, b) {
        (Value::Branches(xs), Value::Branches(ys)) if xs.len() == ys.len() => xs
            .into_iter()
            .zip(ys)
            .map(|((l, x), (_, y))| (l, x, y))
            .collect(),
        (Value::Branches(xs), y) => xs.into_iter().map(|(l, x)| (l, x, y.clone())).collect(),
        (x, Value::Branches(ys)) => ys.into_iter().map(|(l, y)| (l, x.clone(), y)).collect(),
        (x, y) => vec![(String::new(), x, y)],
    }
}

impl Checker<'_> {
    /// An angle on one side of a relation whose other side is a number (or a vector, a
    /// quaternion, a matrix) is that number in radians: `diff(θ², θ) = 2 θ`. Two angles stay
    /// angles, which a relation does not compare.
    pub(super) fn angle_as_number(
        &self,
        a: Value<Ex>,
        b: Value<Ex>,
    ) -> Result<(Value<Ex>, Value<Ex>), crate::lang::eval::DomainError> {
        use crate::lang::eval::Domain;
        let mut dom = ExactDomain::new(self.sec.ctx.clone(), self.dens.clone());
        let ctx = self.sec.ctx.clone();
        let scaled = |a: &crate::lang::eval::AngleVal| {
            a.terms
                .keys()
                .any(|k| crate::exact::ctx::split_scaled_angle(k).is_some())
                || a.terms
                    .keys()
                    .any(|k| crate::exact::inverse::is_inverse_name(k))
        };
        match (a, b) {
            // Two angles are compared as numbers where one is scaled by a scalar (`t θ` was
            // always a number in radians) or is the value of an inverse function.
            (Value::Angle(x), Value::Angle(y)) if scaled(&x) || scaled(&y) => {
                let s = with_ctx(&ctx, || dom.angle_scalar(&x))?;
                let r = with_ctx(&ctx, || dom.angle_scalar(&y))?;
                Ok((Value::Scalar(s), Value::Scalar(r)))
            }
            (Value::Angle(x), y) if !matches!(y, Value::Angle(_) | Value::Angles(_)) => {
                let s = with_ctx(&ctx, || dom.angle_scalar(&x))?;
                Ok((Value::Scalar(s), y))
            }
            (x, Value::Angle(y)) if !matches!(x, Value::Angle(_) | Value::Angles(_)) => {
                let s = with_ctx(&ctx, || dom.angle_scalar(&y))?;
                Ok((x, Value::Scalar(s)))
            }
            p => Ok(p),
        }
    }
}

/// Records the hints of a step with their rewritten steps.
pub(super) fn set_hints(tr: &mut StepTrace, found: Vec<Hint>) {
    tr.hints.extend(found);
}

/// A vector against a quaternion whose scalar part is not exactly zero: different kinds, an
/// error that names both (a vector is the pure quaternion `(v, 0)` only where the other side
/// is one).
fn vector_against_quaternion(a: &Value<Ex>, b: &Value<Ex>) -> Option<String> {
    let (q, first) = match (a, b) {
        (Value::Quat(q), Value::Vector(_)) => (q, "a quaternion and a vector"),
        (Value::Vector(_), Value::Quat(q)) => (q, "a vector and a quaternion"),
        _ => return None,
    };
    if q.w.zero_status() == Some(true) {
        return None;
    }
    Some(format!("type error: the two sides are {first}: a vector is the pure quaternion `(v, 0)`, but the scalar part of the quaternion side is not zero; compare the vector part (`vector(…)` or `q_v`) or write the quaternion as `(v, w)`"))
}

/// The verdict on a step of relation `rel` whose decision found that the sides agree (`agree`:
/// identically equal; for `~`, equal or opposite; for an order relation, the inequality
/// certified) or found a point where they do not: what the relation means, for every kind of
/// relation. The steps decided here (`=`, `≠`, `~`) take their verdict from it; `check/order.rs`
/// verifies order relations by certificates and refutes them by witnesses.
fn verdict_of(rel: Rel, agree: bool) -> Verdict {
    match (rel.kind(), agree) {
        (RelKind::Equation | RelKind::UpToSign | RelKind::Order { .. }, true) => Verdict::Verified,
        (RelKind::Equation | RelKind::UpToSign | RelKind::Order { .. }, false) => Verdict::Refuted,
        (RelKind::Disequation, true) => Verdict::Refuted,
        (RelKind::Disequation, false) => Verdict::Verified,
    }
}

/// What the structural pass (`crate::laws`) decided about a step.
enum LawsOutcome {
    /// Verified by the laws.
    Verified(Box<StepTrace>),
    /// Not decided; expanding the sides would form products of more than [`LAWS_LARGE`] terms.
    Large,
    /// Not decided.
    Nothing,
}

/// The estimated largest product of an expansion (term operations) from which a step the laws
/// do not decide is tried at points before it is expanded: a product of eight quaternions.
const LAWS_LARGE: u64 = 1 << 16;

/// The estimated largest product from which equal normal forms decide a step: the conjugate
/// of a product of four quaternions, the squared norm of a product of three (2⁸ term
/// operations). From it on the laws decide without expanding, with the same `f64` sample, at a
/// fraction of the expansion's cost; below it (products of at most three quaternions, the
/// squared norm of a product of two, most scalar identities, whose normal form is their
/// expansion) the expansion takes a few microseconds and decides the step as it always has.
const LAWS_EXPANSIVE: u64 = 1 << 8;

impl Checker<'_> {
    /// Whether the laws of the algebra bring `e` to a normal form without opaque atoms and
    /// with little nesting: then its names and types are resolved and it evaluates.
    pub(super) fn laws_model(&self, e: &Expr) -> bool {
        let units: Vec<Vec<String>> = self.sec.units.iter().map(|(_, g)| g.clone()).collect();
        let scope = crate::laws::Scope {
            env: &self.env,
            units: &units,
        };
        crate::laws::models(&scope, e).is_some_and(|n| n >= LAWS_EXPANSIVE)
    }

    /// The structural decision of an `=` step by the laws of the algebra (`crate::laws`).
    fn decide_by_laws(&mut self, lhs_e: &Expr, rhs_e: &Expr, rel: Rel, line: usize) -> LawsOutcome {
        if rel != Rel::Eq || self.unit_conflict().is_some() {
            return LawsOutcome::Nothing;
        }
        let units: Vec<Vec<String>> = self.sec.units.iter().map(|(_, g)| g.clone()).collect();
        let scope = crate::laws::Scope {
            env: &self.env,
            units: &units,
        };
        let (laws, divided, divided_norm, reads, atoms) =
            match crate::laws::decide(&scope, lhs_e, rhs_e) {
                crate::laws::Outcome::Equal {
                    laws,
                    divided,
                    divided_norm,
                    reads,
                    atoms,
                    expansion,
                } if expansion >= LAWS_EXPANSIVE => (laws, divided, divided_norm, reads, atoms),
                crate::laws::Outcome::Differ { expansion } if expansion >= LAWS_LARGE => {
                    return LawsOutcome::Large
                }
                _ => return LawsOutcome::Nothing,
            };
        // Each opaque atom must be a scalar that needs no side condition.
        for a in &atoms {
            match self.eval_exact(a) {
                Ok(Value::Scalar(x)) if x.err().is_none() && x.conds().is_empty() => {}
                _ => return LawsOutcome::Nothing,
            }
        }
        // Each letter divided by is a side condition, as the expansion states it: `|x|² ≠ 0`
        // for its squared norm (`q⁻¹`), `|x| ≠ 0` for its norm (`p / |p|`).
        let mut conds: Vec<(String, Poly)> = Vec::new();
        let divisors = divided
            .iter()
            .map(|n| (n, true))
            .chain(divided_norm.iter().map(|n| (n, false)));
        for (n, squared) in divisors {
            let name = Expr::new(ExprKind::Name(n.clone()), Span::new(0, 0));
            let mut norm = Expr::new(
                ExprKind::Norm {
                    arg: Box::new(name),
                    style: crate::lang::ast::NormStyle::Single,
                },
                Span::new(0, 0),
            );
            if squared {
                norm = Expr::new(
                    ExprKind::Pow {
                        base: Box::new(norm),
                        exp: 2,
                    },
                    Span::new(0, 0),
                );
            }
            match self.eval_exact(&norm) {
                Ok(Value::Scalar(x)) => match x.num() {
                    Some(p) if x.err().is_none() && !p.is_zero() => {
                        conds.push((String::new(), p.clone()))
                    }
                    _ => return LawsOutcome::Nothing,
                },
                _ => return LawsOutcome::Nothing,
            }
        }
        self.last_eval = None;
        let mut tr = self.empty_trace(line, rel, lhs_e, rhs_e);
        tr.verdict = Verdict::Verified;
        tr.message = "identically equal, by the laws of the algebra (without expanding)".into();
        tr.side_conditions = self.side_conditions(&conds);
        tr.laws = laws;
        tr.float = self.laws_float(lhs_e, rhs_e, rel, &reads, &conds);
        LawsOutcome::Verified(Box::new(tr))
    }

    /// The `f64` sample of a step the laws verified, as an expanded step's (`float_at`): both
    /// sides in `f64` at the first point of the assumption set where the side conditions hold,
    /// shown on the coordinates of `reads`, what the normal form reads (as an expanded step's
    /// are those of its exact sides). The symbols the sides read (through their `let`s and
    /// substitutions) are evaluated exactly first, which is cheap and gives their components
    /// the generators the expansion would, so that the point is the expansion's.
    fn laws_float(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        reads: &[Expr],
        conds: &[(String, Poly)],
    ) -> Option<FloatEval> {
        for n in self.reachable_names(&[lhs_e, rhs_e]) {
            // A definition or a substituted symbol is read through what it names.
            let declared = self.env.decls.contains_key(&n)
                || n.rsplit_once('_')
                    .is_some_and(|(b, _)| self.env.decls.contains_key(b));
            let through = self.env.lets.contains_key(&n)
                || self.env.substs.iter().any(|(t, _)| overlaps(t, &n));
            if declared && !through {
                let _ = self.eval_exact(&Expr::new(ExprKind::Name(n), Span::new(0, 0)));
            }
        }
        let mut on: Vec<Ex> = Vec::new();
        for e in reads {
            if let Some((xs, _)) = self.eval_exact(e).ok().as_ref().and_then(flatten) {
                on.extend(xs);
            }
        }
        let nonzero: Vec<Poly> = conds
            .iter()
            .map(|(_, p)| p.clone())
            .chain(self.sec.nonzero.iter().map(|(_, p)| p.clone()))
            .collect();
        let on: Vec<&Ex> = on.iter().collect();
        self.float_at(lhs_e, rhs_e, &nonzero, rel, Some(&on))
    }
}

#[cfg(test)]
mod tests {
    use super::verdict_of;
    use crate::check::testing;
    use crate::check::Verdict;
    use crate::lang::ast::{Rel, RelKind};

    #[test]
    fn a_decided_outcome_turns_into_the_verdict_the_relation_means() {
        let all = [
            Rel::Eq,
            Rel::Ne,
            Rel::Sim,
            Rel::Lt,
            Rel::Le,
            Rel::Gt,
            Rel::Ge,
        ];
        for rel in all {
            let (agree, differ) = (verdict_of(rel, true), verdict_of(rel, false));
            assert_ne!(agree, differ, "{}", rel.as_str());
            // Only `≠` holds where the sides differ.
            let ne = rel.kind() == RelKind::Disequation;
            assert_eq!(differ == Verdict::Verified, ne, "{}", rel.as_str());
            assert_eq!(agree == Verdict::Refuted, ne, "{}", rel.as_str());
        }
    }

    /// Decides the first step of the `k`-th claim of `src` in its own statement context.
    fn decide_claim(src: &str, k: usize) -> crate::check::StepTrace {
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        let s = testing::claim(&file, k);
        testing::enter(&mut ck, s.st);
        ck.decide_plain(s.lhs, s.rhs, s.rel, s.line)
    }

    #[test]
    fn the_conjugate_of_a_product_is_the_product_of_the_conjugates_reversed() {
        let tr = decide_claim("quaternion p, q\nclaim (p q)* = q* p*\n", 0);
        assert_eq!(tr.verdict, Verdict::Verified, "{}", tr.message);
        assert!(tr.witness.is_none());
    }

    #[test]
    fn quaternions_do_not_commute_and_the_witness_shows_it() {
        let tr = decide_claim("quaternion p, q\nclaim p q = q p\n", 0);
        assert_eq!(tr.verdict, Verdict::Refuted, "{}", tr.message);
        let w = tr.witness.expect("a refutation has a witness");
        // The point names components of both quaternions, and the residual is not zero.
        assert!(
            w.point.iter().any(|(n, _)| n.starts_with("p_")),
            "{:?}",
            w.point
        );
        assert!(
            w.point.iter().any(|(n, _)| n.starts_with("q_")),
            "{:?}",
            w.point
        );
        assert_ne!(w.residual.trim_matches(|c| "()0, ".contains(c)), "");
    }

    #[test]
    fn a_disequation_holds_where_the_sides_differ_and_fails_where_they_agree() {
        let tr = decide_claim("scalar x\nclaim x^2 ≠ x\n", 0);
        assert_eq!(tr.verdict, Verdict::Verified, "{}", tr.message);
        let tr = decide_claim("scalar x\nclaim (x + 1)^2 ≠ x^2 + 2 x + 1\n", 0);
        assert_eq!(tr.verdict, Verdict::Refuted, "{}", tr.message);
    }

    #[test]
    fn a_division_states_its_side_condition() {
        let tr = decide_claim("scalar x\nclaim x / x = 1\n", 0);
        assert_eq!(tr.verdict, Verdict::Verified, "{}", tr.message);
        let conds: Vec<&str> = tr.side_conditions.iter().map(|c| c.text.as_str()).collect();
        assert_eq!(conds, ["x ≠ 0"]);
    }
}
