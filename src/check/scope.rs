//! The checker's state and the read-only questions every pass asks of it: a section's
//! [`Scope`] (its context, assumptions, side conditions, ranges), the [`Checker`] that holds
//! it with the declarations, `let`s and substitutions in force and the items reported so far,
//! and its small helpers (the text of a span, evaluation in the statement's context, the
//! names a statement reaches, the ranges in force). It names no pass: the statement machine
//! (`checker.rs`) changes the state, the passes read it.

use super::ranges::RangeSrc;
use super::trace::*;
use crate::exact::ctx::{Ctx, GenKind};
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::point::Point;
use crate::exact::poly::{Poly, Var};
use crate::lang::ast::{Assume, ChainItem, Expr, Rel, Stmt, StmtKind};
use crate::lang::diag::{Message, SourceDiagnostic, Span};
use crate::lang::domain::{ExactDomain, F64Domain};
use crate::lang::eval::{scan_angle_denominators, Env, EvalError, Evaluator, Value, PI_KEY};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, ToPrimitive, Zero};
use std::collections::HashMap;
use std::rc::Rc;

/// The state of one section: its context and assumptions.
#[derive(Clone)]
pub(super) struct Scope {
    /// The section's context: the unit constraints in force and nothing else.
    pub(super) base: Rc<Ctx>,
    /// The context of the statement being checked, a [`Ctx::child`] of `base`: the radicals,
    /// signs and angle bases one statement adjoins are gone before the next one, so that every
    /// statement is decided as if it were alone in its section.
    pub(super) ctx: Rc<Ctx>,
    /// The side conditions `e ≠ 0` assumed in this section, with their lines.
    pub(super) nonzero_src: Vec<(Expr, usize)>,
    /// The side conditions as polynomials in the current statement's context.
    pub(super) nonzero: Vec<(Expr, Poly)>,
    /// Unit constraints in force: the constrained symbol and its components.
    pub(super) units: Vec<(String, Vec<String>)>,
    /// The order assumptions of this section and their lines (see `check/order.rs`).
    pub(super) order_src: Vec<OrderSrc>,
    /// The order assumptions as known non-negative values in the current statement's context.
    pub(super) order: Vec<crate::order::sos::Hyp>,
    /// For each of `order`: the line it comes from and how it reads (`cos θ < 0`,
    /// `sin(θ) ≥ 0` for a range).
    pub(super) order_info: Vec<(usize, String)>,
    /// The order assumptions that could not be evaluated in the current statement's context,
    /// with their lines and why: a statement that meets them is not judged without them.
    pub(super) order_failed: Vec<(usize, Message)>,
    /// The outcomes of the searches for a contradiction among the order assumptions, keyed
    /// by their polynomials and the generators they are written in.
    #[allow(clippy::type_complexity)]
    pub(super) contradictions: Vec<((Vec<Poly>, Vec<String>), Option<(Vec<usize>, String)>)>,
    /// The angle ranges of this section (see `check/order.rs`).
    pub(super) ranges: Vec<RangeSrc>,
    /// `order` with the outcomes of the certificate searches made in the current statement.
    pub(super) facts: Rc<crate::order::Facts>,
}

impl Scope {
    pub(super) fn new() -> Scope {
        let base = Rc::new(Ctx::new());
        Scope {
            ctx: Rc::new(base.child()),
            base,
            nonzero_src: Vec::new(),
            nonzero: Vec::new(),
            units: Vec::new(),
            order_src: Vec::new(),
            order: Vec::new(),
            order_info: Vec::new(),
            order_failed: Vec::new(),
            contradictions: Vec::new(),
            ranges: Vec::new(),
            facts: Rc::default(),
        }
    }
}

/// A definition or assumption that could not be used: the statements after it that depend on
/// `name` are not judged as if it were absent, but reported as depending on it.
#[derive(Clone)]
pub(super) struct Failed {
    /// The name it defines or substitutes.
    pub(super) name: String,
    /// Its line.
    pub(super) line: usize,
    /// What it was (`let`, `assume`, `with`).
    pub(super) what: &'static str,
    /// Whether it ends with the section (assumptions) or persists (definitions).
    pub(super) scoped: bool,
}

/// The name a failed assumption about numbers alone is recorded under: every statement after
/// it in its section depends on it.
pub(super) const EVERY_NAME: &str = "*";

pub(super) use crate::lang::overlaps;

/// An order assumption: `expr > 0` (`strict`) or `expr ≥ 0`, its line and its source text.
#[derive(Clone, Debug)]
pub(super) struct OrderSrc {
    pub(super) expr: Expr,
    pub(super) strict: bool,
    pub(super) line: usize,
    pub(super) text: String,
}

/// A value kept for reuse within one statement: the expression, the number of substitutions
/// in force and of generators before it was evaluated, and its value.
#[derive(Clone)]
pub(super) struct Kept {
    pub(super) expr: Expr,
    pub(super) substs: usize,
    pub(super) gens: usize,
    pub(super) value: Value<Ex>,
}

pub(super) struct Checker<'a> {
    pub(super) path: &'a str,
    pub(super) src: &'a str,
    pub(super) env: Env,
    pub(super) dens: HashMap<String, u32>,
    pub(super) sec: Scope,
    pub(super) title: Option<String>,
    pub(super) source: Option<String>,
    pub(super) items: Vec<Item>,
    /// Within one claim: the last expression of the chain that was evaluated (the first
    /// expression, then each step's right side), kept so that the next step's left side is
    /// not evaluated again when that would give the same value.
    pub(super) last_eval: Option<Kept>,
    /// Warnings about rotations (a non-unit axis or quaternion), with their spans.
    pub(super) rotation_warnings: Vec<(Span, String)>,
    /// The line of each substitution in `env.substs`.
    pub(super) subst_lines: Vec<usize>,
    /// Definitions and assumptions that failed.
    pub(super) failed: Vec<Failed>,
    /// The scene-setting statements, for handouts.
    pub(super) context: Vec<Context>,
    /// The kind of each value a `show` evaluated (`a quaternion`, `a 3×3 matrix`), with its
    /// line: what [`super::show_last`] tells an editor beside the value.
    pub(super) shown_kinds: Vec<(usize, String)>,
    /// The roots of the unknown signs the file's `show`s have printed, in order: the sign of
    /// the `k`-th is `σₖ` in every `show`.
    pub(super) sign_names: Vec<String>,
}

impl<'a> Checker<'a> {
    pub(super) fn new(path: &'a str, src: &'a str) -> Self {
        Checker {
            path,
            src,
            env: Env::default(),
            dens: HashMap::new(),
            sec: Scope::new(),
            title: None,
            source: None,
            items: Vec::new(),
            last_eval: None,
            rotation_warnings: Vec::new(),
            subst_lines: Vec::new(),
            failed: Vec::new(),
            context: Vec::new(),
            shown_kinds: Vec::new(),
            sign_names: Vec::new(),
        }
    }

    pub(super) fn text(&self, span: Span) -> String {
        self.src
            .get(span.start..span.end)
            .unwrap_or("")
            .trim()
            .to_string()
    }

    pub(super) fn render(&self, span: Span, message: &Message) -> SourceDiagnostic {
        SourceDiagnostic::at(self.path, self.src, span, message.clone())
    }
}

impl Checker<'_> {
    pub(super) fn error_item(
        &mut self,
        st_line: usize,
        statement: Statement,
        e: &EvalError,
        lhs: String,
    ) {
        let mut tr = StepTrace::undecided(st_line, Relation::Failed(statement), lhs, String::new());
        tr.message = e.message.clone();
        tr.diagnostic = Some(self.render(e.span, &e.message));
        tr.needs_field = e.kind.needed_field();
        self.items.push(Item::Step(tr));
    }

    pub(super) fn eval_exact(&mut self, e: &Expr) -> Result<Value<Ex>, EvalError> {
        let mut dom = ExactDomain::new(self.sec.ctx.clone(), self.dens.clone());
        dom.order = Some(self.sec.facts.clone());
        dom.ranges = self.range_bounds();
        dom.range_open = self.range_open(&dom.ranges);
        let env = &self.env;
        with_ctx(&self.sec.ctx, || Evaluator::new(env, &mut dom).eval(e))
    }

    /// Whether every generator created after the first `n` is a free symbol.
    pub(super) fn only_free_since(&self, n: usize) -> bool {
        let ctx = &self.sec.ctx;
        (n..ctx.len()).all(|v| ctx.gen(v as Var).is_some_and(|g| g.kind == GenKind::Free))
    }

    /// `e` evaluated exactly, kept with what its reuse depends on ([`Checker::still_valid`]).
    pub(super) fn eval_kept(&mut self, e: &Expr) -> Result<Kept, EvalError> {
        let gens = self.sec.ctx.len();
        let value = self.eval_exact(e)?;
        Ok(Kept {
            expr: e.clone(),
            substs: self.env.substs.len(),
            gens,
            value,
        })
    }

    /// Whether the kept value is still the value of `e`: the same expression, the same
    /// substitutions, and no generator but free symbols created since (a new radical or sign
    /// would change what a square root gives).
    pub(super) fn still_valid(&self, kept: &Kept, e: &Expr) -> bool {
        kept.expr == *e && kept.substs == self.env.substs.len() && self.only_free_since(kept.gens)
    }

    pub(super) fn eval_f64(&self, e: &Expr, pt: &Point) -> Result<Value<f64>, EvalError> {
        let mut dom = F64Domain::at(&self.sec.ctx, pt);
        dom.dens = self.dens.clone();
        Evaluator::new(&self.env, &mut dom).eval(e)
    }

    /// The base denominator of every angle for one statement: the least common multiple of
    /// the denominators its trigonometric arguments use, through the `let`s it refers to and
    /// the substitutions in force. Each statement is decided on its own, so one statement's
    /// `θ/64` does not make another's `cos θ` a polynomial of degree 64.
    pub(super) fn dens_for(&self, st: &Stmt) -> HashMap<String, u32> {
        let exprs = self.reachable_exprs(st);
        let mut out: HashMap<String, BigInt> = HashMap::new();
        for e in exprs {
            scan_angle_denominators(e, &self.env, &mut out);
        }
        // The order assumptions in force are evaluated in every statement: their angles'
        // denominators too (`assume cos(θ/2) > 0` beside `claim cos θ ≤ 1`).
        for o in &self.sec.order_src {
            scan_angle_denominators(&o.expr, &self.env, &mut out);
        }
        // The constant angles of the ranges in force, at the bases the statement uses.
        self.range_constant_dens(&mut out);
        out.into_iter()
            .map(|(k, v)| (k, v.to_u32().unwrap_or(u32::MAX).max(1)))
            .collect()
    }

    /// A statement's expressions, the substitutions in force and the `let`s they reach.
    pub(super) fn reachable_exprs<'e>(&'e self, st: &'e Stmt) -> Vec<&'e Expr> {
        let mut exprs = Self::stmt_exprs(st);
        exprs.extend(self.env.substs.iter().map(|(_, e)| e));
        // The `let`s reachable from these expressions.
        let mut seen: Vec<String> = Vec::new();
        let mut i = 0;
        while i < exprs.len() {
            let mut names = Vec::new();
            crate::lang::eval::collect_names(exprs[i], &mut names);
            for n in names {
                if !seen.contains(&n) {
                    if let Some(e) = self.env.lets.get(&n) {
                        exprs.push(e);
                    }
                    seen.push(n);
                }
            }
            i += 1;
        }
        exprs
    }

    /// The line of an assumption in force (an order assumption, a side condition or a
    /// substitution) that uses the `let` named `name`, directly or through other `let`s.
    pub(super) fn assumption_using(&self, name: &str) -> Option<usize> {
        if !self.env.lets.contains_key(name) && !self.env.fns.contains_key(name) {
            return None;
        }
        let uses = |e: &Expr| self.reachable_names(&[e]).iter().any(|n| n == name);
        let mut lines: Vec<usize> = Vec::new();
        lines.extend(
            self.sec
                .order_src
                .iter()
                .filter(|o| uses(&o.expr))
                .map(|o| o.line),
        );
        lines.extend(
            self.sec
                .nonzero_src
                .iter()
                .filter(|(e, _)| uses(e))
                .map(|(_, l)| *l),
        );
        lines.extend(
            self.env
                .substs
                .iter()
                .zip(&self.subst_lines)
                .filter(|((_, v), _)| uses(v))
                .map(|(_, l)| *l),
        );
        lines.into_iter().min()
    }

    pub(super) fn fail_name(&mut self, name: &str, line: usize, what: &'static str, scoped: bool) {
        self.failed.push(Failed {
            name: name.to_string(),
            line,
            what,
            scoped,
        });
    }

    /// Every name `e` refers to, directly or through the `let`s and substitutions in force.
    pub(super) fn reachable_names(&self, exprs: &[&Expr]) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for e in exprs {
            crate::lang::eval::collect_names(e, &mut names);
        }
        let mut i = 0;
        while i < names.len() && names.len() < 10_000 {
            let n = names[i].clone();
            let mut more = Vec::new();
            if let Some(le) = self.env.lets.get(&n) {
                crate::lang::eval::collect_names(le, &mut more);
            }
            for (t, v) in &self.env.substs {
                if overlaps(t, &n) {
                    crate::lang::eval::collect_names(v, &mut more);
                }
            }
            for m in more {
                if !names.contains(&m) {
                    names.push(m);
                }
            }
            i += 1;
        }
        names
    }

    /// The expressions a statement evaluates.
    pub(super) fn stmt_exprs(st: &Stmt) -> Vec<&Expr> {
        let mut exprs: Vec<&Expr> = Vec::new();
        match &st.kind {
            StmtKind::Let(l) => exprs.push(&l.value),
            StmtKind::Assume(Assume::Subst(s)) => exprs.push(&s.value),
            StmtKind::Assume(Assume::NonZero { expr }) => exprs.push(expr),
            StmtKind::Assume(Assume::Order { expr, .. }) => exprs.push(expr),
            StmtKind::Assume(Assume::Unit { arg }) => exprs.push(arg),
            StmtKind::Assume(Assume::Range { lo, hi, .. }) => {
                exprs.push(&lo.value);
                exprs.push(&hi.value);
            }
            StmtKind::Show(e) => exprs.push(e),
            StmtKind::Figure(f) => exprs.extend(f.exprs()),
            StmtKind::Claim(c) => {
                exprs.push(&c.first);
                for it in &c.items {
                    match it {
                        ChainItem::Step(s) => exprs.push(&s.expr),
                        ChainItem::With(w) => exprs.extend(w.substs.iter().map(|s| &s.value)),
                        ChainItem::Invalid { .. } => {}
                    }
                }
            }
            _ => {}
        }
        exprs
    }

    /// A trace for a step that has not been decided yet.
    pub(super) fn empty_trace(&self, line: usize, rel: Rel, lhs: &Expr, rhs: &Expr) -> StepTrace {
        let mut tr = StepTrace::undecided(line, Relation::Rel(rel), String::new(), String::new());
        tr.lhs = StepSide::parsed(self.text(lhs.span), lhs.clone());
        tr.rhs = StepSide::parsed(self.text(rhs.span), rhs.clone());
        tr
    }

    pub(super) fn fail(&self, mut tr: StepTrace, e: &EvalError) -> StepTrace {
        tr.verdict = Verdict::Error;
        tr.message = e.message.clone();
        tr.diagnostic = Some(self.render(e.span, &e.message));
        tr.work_limit = e.kind == crate::lang::eval::ErrorKind::WorkLimit;
        tr.needs_field = e.kind.needed_field();
        tr
    }

    /// The denominators of the constant angles of the ranges in force, at the bases in `out`
    /// (the statement's), joined into the statement's π key so that the cyclotomic field
    /// holding them is prepared.
    fn range_constant_dens(&self, out: &mut HashMap<String, BigInt>) {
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

    /// The ranges in force as `(lo, hi)` per angle, multiples of π. Each range alone holds
    /// (modulo the period of the statement's functions of the angle), so of several for one
    /// angle the narrowest is a sound enclosure. A one-sided range (`θ > 0°`) encloses no
    /// turn of the angle and is left out.
    /// Which ends of the bounds `bounds` ([`Self::range_bounds`]) a range in force makes strict.
    pub(super) fn range_open(
        &self,
        bounds: &HashMap<String, (BigRational, BigRational)>,
    ) -> HashMap<String, (bool, bool)> {
        let mut out = HashMap::new();
        for (a, (lo, hi)) in bounds {
            let of = |r: &&RangeSrc| &r.angle == a;
            let lo_open = self
                .sec
                .ranges
                .iter()
                .filter(of)
                .any(|r| r.lo_strict && &r.lo == lo);
            let hi_open = self
                .sec
                .ranges
                .iter()
                .filter(of)
                .any(|r| r.hi_strict && &r.hi == hi);
            out.insert(a.clone(), (lo_open, hi_open));
        }
        out
    }

    pub(super) fn range_bounds(&self) -> HashMap<String, (BigRational, BigRational)> {
        let mut out: HashMap<String, (BigRational, BigRational)> = HashMap::new();
        for r in self
            .sec
            .ranges
            .iter()
            .filter(|r| !r.lo_unbounded && !r.hi_unbounded)
        {
            let narrower = out
                .get(&r.angle)
                .is_none_or(|(lo, hi)| &r.hi - &r.lo < hi - lo);
            if narrower {
                out.insert(r.angle.clone(), (r.lo.clone(), r.hi.clone()));
            }
        }
        // Where the ranges of an angle together are narrower still, their common part.
        for (a, b) in out.iter_mut() {
            if let Some(m) = self.range_meet(a) {
                if !m.lo_unbounded && !m.hi_unbounded && &m.hi - &m.lo < &b.1 - &b.0 {
                    *b = (m.lo, m.hi);
                }
            }
        }
        out
    }

    /// All the ranges of `angle` in force together ([`RangeSrc::meet`]); `None` when it has
    /// none (or, which [`Checker::assume_range`] does not let happen, they do not meet).
    pub(super) fn range_meet(&self, angle: &str) -> Option<RangeSrc> {
        let mut it = self.sec.ranges.iter().filter(|r| r.angle == angle);
        let first = it.next()?.clone();
        it.try_fold(first, |acc, r| acc.meet(r))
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
}
