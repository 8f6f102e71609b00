//! The statement machine: sections, assumptions and substitutions, failed definitions and
//! what depends on them, claims and `show`s, each turned into trace items.

use super::decide::{flatten, FIRST_TRY_WORK};
use super::fmt::{fmt_diff, fmt_f64, show_components};
use super::trace::*;
use crate::exact::ctx::WORK_LIMIT;
use crate::exact::ctx::{Ctx, GenKind};
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::point::Point;
use crate::exact::poly::{Poly, Var};
use crate::lang::ast::{
    Assume, BinOp, ChainItem, Claim, DeclKind, Expr, ExprKind, File, MetaKey, Rel, RelKind, Stmt,
    StmtKind, Subst,
};
use crate::lang::diag::{render_diagnostic, Diagnostic, Span};
use crate::lang::domain::{ExactDomain, F64Domain};
use crate::lang::eval::{kind_name, scan_angle_denominators, Env, EvalError, Evaluator, Value};
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_traits::ToPrimitive;
use std::collections::HashMap;
use std::rc::Rc;

/// The state of one section: its context and assumptions.
pub(super) struct Section {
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
    pub(super) order_src: Vec<super::order::OrderSrc>,
    /// The order assumptions as known non-negative values in the current statement's context.
    pub(super) order: Vec<crate::order::sos::Hyp>,
    /// For each of `order`: the line it comes from and how it reads (`cos θ < 0`,
    /// `sin(θ) ≥ 0` for a range).
    pub(super) order_info: Vec<(usize, String)>,
    /// The order assumptions that could not be evaluated in the current statement's context,
    /// with their lines and why: a statement that meets them is not judged without them.
    pub(super) order_failed: Vec<(usize, String)>,
    /// The outcomes of the searches for a contradiction among the order assumptions, keyed
    /// by their polynomials and the generators they are written in.
    #[allow(clippy::type_complexity)]
    pub(super) contradictions: Vec<((Vec<Poly>, Vec<String>), Option<(Vec<usize>, String)>)>,
    /// The angle ranges of this section (see `check/order.rs`).
    pub(super) ranges: Vec<super::order::RangeSrc>,
    /// `order` with the outcomes of the certificate searches made in the current statement.
    pub(super) facts: Rc<crate::order::Facts>,
}

impl Section {
    pub(super) fn new() -> Section {
        let base = Rc::new(Ctx::new());
        Section {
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

pub(super) struct Checker<'a> {
    pub(super) path: &'a str,
    pub(super) src: &'a str,
    pub(super) env: Env,
    pub(super) dens: HashMap<String, u32>,
    pub(super) sec: Section,
    pub(super) title: Option<String>,
    pub(super) source: Option<String>,
    pub(super) items: Vec<Item>,
    /// Within one claim: the last expression of the chain that was evaluated (the first
    /// expression, then each step's right side), the number of substitutions in force and the
    /// number of generators before it was evaluated, and its value, so that the next step's
    /// left side is not evaluated again when that would give the same value.
    pub(super) last_eval: Option<(Expr, usize, usize, Value<Ex>)>,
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
            sec: Section::new(),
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

    pub(super) fn render(&self, span: Span, message: &str) -> String {
        render_diagnostic(self.path, self.src, &Diagnostic::new(span, message))
    }

    /// Checks every statement; `complete` says whether the file parsed without errors (a file
    /// whose statements were all lost to syntax errors already fails); `broken` lists the `assume` lines that did not parse
    /// with the names on them (see `unreadable_assumptions` in `check/mod.rs`), which fail
    /// those names for the rest of their section.
    pub(super) fn run(&mut self, file: &File, complete: bool, broken: &[(usize, Vec<String>)]) {
        let mut pending = broken.iter().peekable();
        let clock = crate::budget::FileClock::start();
        for st in &file.stmts {
            while let Some((line, names)) = pending.next_if(|(l, _)| *l < st.line) {
                for n in names {
                    self.fail_name(n, *line, "assume", true);
                }
            }
            // Once the file's time limit has passed, every statement that would be checked is
            // an error that names the limit (it still appears in the report, with its line).
            if let Some(limit) = clock.exceeded() {
                let statement = match &st.kind {
                    StmtKind::Claim(_) => Some(Statement::Claim),
                    StmtKind::Show(_) => Some(Statement::Show),
                    StmtKind::Let(_) => Some(Statement::Let),
                    StmtKind::Assume(_) => Some(Statement::Assume),
                    StmtKind::Figure(_) => Some(Statement::Figure),
                    StmtKind::Meta(_) | StmtKind::Decl(_) => None,
                };
                if let Some(statement) = statement {
                    let e = EvalError {
                        span: st.span,
                        message: crate::budget::file_limit_message(limit),
                        kind: crate::lang::eval::ErrorKind::Arithmetic,
                    };
                    self.error_item(st.line, statement, &e, self.text(st.span));
                    continue;
                }
            }
            let before = self.items.len();
            let expanded = self.expand_stmt(st);
            let st = expanded.as_ref().unwrap_or(st);
            self.stmt(st);
            if matches!(st.kind, StmtKind::Claim(_)) {
                self.author_conditions(before);
            }
            // A `let` is judged where it is used, under the assumptions in force there.
            if matches!(
                st.kind,
                StmtKind::Claim(_) | StmtKind::Show(_) | StmtKind::Figure(_)
            ) {
                let holds = matches!(st.kind, StmtKind::Claim(_))
                    && super::warnings::all_verified(self.items.get(before..).unwrap_or(&[]));
                let mut found = std::mem::take(&mut self.rotation_warnings);
                super::warnings::rotations(self, &Self::stmt_exprs(st), holds, &mut found);
                self.rotation_warnings = found;
            }
        }
        // A file with nothing to check must not pass: an emptied file is an error.
        let checked = file
            .stmts
            .iter()
            .any(|st| matches!(st.kind, StmtKind::Claim(_) | StmtKind::Show(_)));
        if !checked && complete {
            let message = "nothing to check: the file has no `claim` and no `show`";
            let line = file.stmts.first().map_or(1, |st| st.line);
            let span = file.stmts.first().map_or(Span::point(0), |st| st.span);
            let file = Relation::Failed(Statement::File);
            let mut tr = StepTrace::undecided(line, file, String::new(), String::new());
            tr.diagnostic = Some(self.render(span, message));
            tr.message = message.into();
            self.items.push(Item::Step(tr));
        }
    }

    /// The warnings of the file, in source order: rotations whose axis or quaternion is not
    /// unit, assumptions that no later statement uses, and note math that does not parse.
    pub(super) fn warnings(&self, file: &File, map: &crate::lang::SourceMap<'_>) -> Vec<Warning> {
        let mut all = self.rotation_warnings.clone();
        all.extend(super::warnings::unused_assumptions(file));
        all.extend(super::warnings::note_math(file, self.src));
        all.sort_by_key(|(s, _)| (s.start, s.end));
        all.dedup();
        all.into_iter()
            .map(|(span, message)| {
                let lc = map.line_col(span.start);
                Warning {
                    line: lc.line,
                    column: lc.col,
                    rendered: self.render(span, &message),
                    message,
                }
            })
            .collect()
    }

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

    /// The numeric angles (in degrees) of a statement's trigonometric arguments, through the
    /// `let`s it refers to and the substitutions in force.
    pub(super) fn constant_angles_for(&self, st: &Stmt) -> Vec<num_rational::BigRational> {
        let mut out = Vec::new();
        for e in self.reachable_exprs(st) {
            crate::lang::eval::scan_constant_angles(e, &self.env, &mut out);
        }
        out.iter()
            .map(crate::exact::trig::pi_multiple_to_degrees)
            .collect()
    }

    /// A statement's expressions, the substitutions in force and the `let`s they reach.
    fn reachable_exprs<'e>(&'e self, st: &'e Stmt) -> Vec<&'e Expr> {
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

    /// Checks one statement. A claim, `show` or `let` whose failures ask for a cyclotomic field
    /// that could not be adjoined where the need arose (an angle computed along the way, such
    /// as slerp's `t Ω`, after square roots of numbers were taken: `ExactError::NeedsField`,
    /// carried to the step as its `needs_field`) is checked once more from the start, with
    /// that field adjoined before anything else.
    pub(super) fn stmt(&mut self, st: &Stmt) {
        let retryable = matches!(
            st.kind,
            StmtKind::Claim(_) | StmtKind::Show(_) | StmtKind::Let(_)
        );
        let items = self.items.len();
        let failed = self.failed.clone();
        let context = self.context.len();
        let warnings = self.rotation_warnings.len();
        self.stmt_in_field(st, None);
        if !retryable {
            return;
        }
        let Some(n) = needed_field(&self.items[items..]) else {
            return;
        };
        self.items.truncate(items);
        self.failed = failed;
        self.context.truncate(context);
        self.rotation_warnings.truncate(warnings);
        self.last_eval = None;
        self.stmt_in_field(st, Some(n));
    }

    fn stmt_in_field(&mut self, st: &Stmt, wanted: Option<u64>) {
        self.dens = self.dens_for(st);
        // Every statement starts from the section's context alone.
        self.sec.ctx = Rc::new(self.sec.base.child());
        self.sec.ctx.reset_work();
        // Angles that are not multiples of 3° (nor halvings of one) put the statement's
        // numbers into one cyclotomic field, adjoined before anything else.
        let den = self
            .dens
            .get(crate::lang::eval::PI_KEY)
            .map_or(0, |d| u64::from(*d));
        match wanted {
            None if den != 0 => {
                let angles = self.constant_angles_for(st);
                crate::exact::trig::prepare_field(&self.sec.ctx, den, &angles);
            }
            None => {}
            Some(n) => crate::exact::trig::prepare_field_containing(&self.sec.ctx, den, n),
        }
        self.refresh_nonzero();
        self.context
            .extend(Context::of_stmt(st, self.src, self.items.len()));
        if self.depends_on_failure(st) {
            return;
        }
        match &st.kind {
            StmtKind::Meta(m) => match m.key {
                MetaKey::Title => self.title = Some(m.text.clone()),
                MetaKey::Source => self.source = Some(m.text.clone()),
                MetaKey::Section => {
                    self.env.substs.clear();
                    self.subst_lines.clear();
                    self.failed.retain(|f| !f.scoped);
                    self.sec = Section::new();
                    self.constrain_rotations();
                    self.items.push(Item::Section {
                        title: m.text.clone(),
                    });
                }
            },
            StmtKind::Decl(d) => {
                for n in &d.names {
                    self.env.declare(&n.name, d.kind);
                    self.env.fns.remove(&n.name);
                    if d.kind == DeclKind::Rotation {
                        self.constrain_rotation(&n.name);
                    }
                }
            }
            StmtKind::Let(l) if l.params.is_some() => {
                let ps = l.params.clone().unwrap_or_default();
                self.define_fn(st.line, l, &ps, self.text(st.span));
            }
            StmtKind::Let(l) => {
                let name = l.name.name.clone();
                self.env.fns.remove(&name);
                if let Some(other) = self.assumption_using(&name) {
                    // An assumption keeps the meaning it had at its line: the name it uses is
                    // not given another value while it is in force.
                    let e = EvalError {
                        span: l.name.span,
                        message: format!(
                            "`{name}` is used by the assumption of line {other}, which is in force: redefining it on line {} would change what that assumption says; use a new name (or start a new `section:`)",
                            st.line
                        ),
                        kind: crate::lang::eval::ErrorKind::Type,
                    };
                    self.error_item(st.line, Statement::Let, &e, self.text(st.span));
                    self.fail_name(&name, st.line, "let", false);
                    return;
                }
                self.env.lets.insert(name.clone(), l.value.clone());
                self.failed.retain(|f| f.name != name);
                // A value with branches is decided where it is used, branch by branch.
                let branches = self.has_branches(&[&l.value]);
                if let Err(e) = self.eval_exact(&l.value).or_else(|e| match branches {
                    true if e.kind == crate::lang::eval::ErrorKind::SideCondition => {
                        Ok(Value::Scalar(Ex::zero()))
                    }
                    _ => Err(e),
                }) {
                    self.error_item(st.line, Statement::Let, &e, self.text(st.span));
                    self.fail_name(&name, st.line, "let", false);
                }
            }
            StmtKind::Assume(a) => self.assume(st, a),
            StmtKind::Claim(c) => self.claim(st, c),
            StmtKind::Show(e) => self.show(st, e),
            StmtKind::Figure(f) => self.figure(st, f),
        }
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

    /// When a statement uses a name whose definition or assumption failed, reports each of its
    /// steps as an error that says so (rather than judging it without that line) and returns
    /// true.
    pub(super) fn depends_on_failure(&mut self, st: &Stmt) -> bool {
        if self.failed.is_empty() {
            return false;
        }
        let mut exprs = Self::stmt_exprs(st);
        let target;
        if let StmtKind::Assume(Assume::Subst(s)) = &st.kind {
            target = Expr::new(ExprKind::Name(s.target.name.clone()), s.target.span);
            exprs.push(&target);
        }
        if exprs.is_empty() {
            return false;
        }
        let names = self.reachable_names(&exprs);
        let Some(f) = self
            .failed
            .iter()
            .find(|f| f.name == EVERY_NAME || names.iter().any(|n| overlaps(n, &f.name)))
        else {
            return false;
        };
        let message = if f.name == EVERY_NAME {
            format!(
                "this is stated under the {} on line {}, which could not be used; it is not judged without it",
                f.what, f.line
            )
        } else {
            format!(
                "this depends on `{}`, whose {} on line {} could not be used; it is not judged without it",
                f.name, f.what, f.line
            )
        };
        let span = exprs.first().map_or(st.span, |e| e.span);
        let e = EvalError {
            span,
            message,
            kind: crate::lang::eval::ErrorKind::Undeclared,
        };
        match &st.kind {
            StmtKind::Claim(c) => {
                self.items.push(Item::Claim {
                    line: st.line,
                    expr: self.text(c.first.span),
                    parsed: Some(c.first.clone()),
                });
                let steps: Vec<(usize, Rel, &Expr)> = c
                    .items
                    .iter()
                    .filter_map(|it| match it {
                        ChainItem::Step(s) => Some((s.line, s.rel, &s.expr)),
                        _ => None,
                    })
                    .collect();
                for (line, rel, sp) in steps {
                    let mut tr = self.empty_trace(line, rel, &c.first, sp);
                    tr.against_line = st.line;
                    let tr = self.fail(tr, &e);
                    self.items.push(Item::Step(tr));
                }
            }
            StmtKind::Let(l) => {
                self.error_item(st.line, Statement::Let, &e, self.text(st.span));
                let name = l.name.name.clone();
                if l.params.is_some() {
                    self.env.fns.remove(&name);
                } else {
                    self.env.lets.insert(name.clone(), l.value.clone());
                }
                self.fail_name(&name, st.line, "let", false);
            }
            StmtKind::Assume(a) => {
                self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                if let Assume::Subst(s) = a {
                    self.fail_name(&s.target.name.clone(), st.line, "assume", true);
                }
            }
            StmtKind::Show(x) => self.error_item(st.line, Statement::Show, &e, self.text(x.span)),
            StmtKind::Figure(_) => {
                self.error_item(st.line, Statement::Figure, &e, self.text(st.span))
            }
            _ => {}
        }
        true
    }

    /// A trace for a step that has not been decided yet.
    pub(super) fn empty_trace(&self, line: usize, rel: Rel, lhs: &Expr, rhs: &Expr) -> StepTrace {
        let mut tr = StepTrace::undecided(
            line,
            Relation::Rel(rel),
            self.text(lhs.span),
            self.text(rhs.span),
        );
        tr.lhs_expr = Some(lhs.clone());
        tr.rhs_expr = Some(rhs.clone());
        tr
    }

    /// Evaluates the side conditions in force in the current statement's context (after the
    /// substitutions in force).
    pub(super) fn refresh_nonzero(&mut self) {
        let src = self.sec.nonzero_src.clone();
        let mut out = Vec::new();
        for (e, _) in src {
            if let Ok(Value::Scalar(x)) = self.eval_exact(&e) {
                if let Some(n) = x.num() {
                    if !n.is_zero() {
                        out.push((e.clone(), n.clone()));
                    }
                }
            }
        }
        self.sec.nonzero = out;
        self.refresh_order();
    }

    /// A side condition in force that the substitutions in force make identically zero.
    pub(super) fn vanishing_condition(&mut self) -> Option<(String, usize)> {
        let src = self.sec.nonzero_src.clone();
        for (e, line) in src {
            if let Ok(Value::Scalar(x)) = self.eval_exact(&e) {
                if x.num().is_some_and(|n| n.is_zero()) {
                    return Some((self.text(e.span), line));
                }
            }
        }
        None
    }

    pub(super) fn check_target(&self, s: &Subst) -> Result<(), EvalError> {
        let n = &s.target.name;
        let declared = self.env.decls.contains_key(n)
            || n.rsplit_once('_')
                .is_some_and(|(b, c)| match self.env.decls.get(b) {
                    Some(DeclKind::Quaternion) => matches!(c, "x" | "y" | "z" | "w" | "v"),
                    Some(DeclKind::Vector) => matches!(c, "x" | "y" | "z"),
                    _ => false,
                });
        if !declared {
            return Err(EvalError {
                span: s.target.span,
                message: format!("`{n}` is not a declared symbol or part of one; only declared scalars, components and vector parts can be substituted"),
                kind: crate::lang::eval::ErrorKind::Undeclared,
            });
        }
        Ok(())
    }

    /// Pushes a substitution after checking that its value has the kind of its target, that it
    /// is a substitution at all (its right side does not mention its own symbol), that no
    /// substitution for the same symbol is in force, and that it does not make a side condition
    /// in force identically zero.
    pub(super) fn push_subst(&mut self, s: &Subst, line: usize) -> Result<(), EvalError> {
        self.check_target(s)?;
        let n = s.target.name.clone();
        if let Some(i) = self.env.substs.iter().rposition(|(t, _)| overlaps(t, &n)) {
            let (t, _) = &self.env.substs[i];
            let other = self.subst_lines.get(i).copied().unwrap_or(line);
            let same = if *t == n {
                format!("`{n}`")
            } else {
                format!("`{t}`, which overlaps `{n}`")
            };
            return Err(EvalError {
                span: s.target.span,
                message: format!(
                    "a second substitution: line {other} already substitutes {same}; assumptions hold together, so one symbol has one substitution (start a new `section:` for another)"
                ),
                kind: crate::lang::eval::ErrorKind::Type,
            });
        }
        let mut direct = Vec::new();
        crate::lang::eval::collect_names(&s.value, &mut direct);
        let through = |me: &Self, d: &str| {
            let e = Expr::new(ExprKind::Name(d.to_string()), s.value.span);
            me.reachable_names(&[&e]).iter().any(|m| overlaps(m, &n))
        };
        if let Some(m) = direct.iter().find(|m| through(self, m)) {
            let via = if overlaps(m, &n) {
                String::new()
            } else {
                format!(" (through `{m}`)")
            };
            return Err(EvalError {
                span: s.value.span,
                message: format!(
                    "the right side mentions `{n}` itself{via}: this is an equation, not a substitution; solve it for `{n}` and substitute the solution"
                ),
                kind: crate::lang::eval::ErrorKind::Type,
            });
        }
        // The target's kind without the substitution, and the value's kind.
        let target_expr = Expr::new(ExprKind::Name(s.target.name.clone()), s.target.span);
        let before = self.eval_exact(&target_expr)?;
        let value = self.eval_exact(&s.value)?;
        let fits = matches!(
            (&before, &value),
            (Value::Scalar(_), Value::Scalar(_))
                | (Value::Vector(_), Value::Vector(_))
                | (
                    Value::Quat(_),
                    Value::Quat(_) | Value::Vector(_) | Value::Scalar(_)
                )
                | (Value::Angle(_), Value::Angle(_) | Value::Scalar(_))
                | (Value::Matrix(_), Value::Matrix(_))
        );
        if !fits {
            return Err(EvalError {
                span: s.value.span,
                message: format!(
                    "type error: `{}` is {}, but `{}` is {}",
                    s.target.name,
                    kind_name(&before),
                    self.text(s.value.span),
                    kind_name(&value)
                ),
                kind: crate::lang::eval::ErrorKind::Type,
            });
        }
        self.env
            .substs
            .push((s.target.name.clone(), s.value.clone()));
        self.subst_lines.push(line);
        if let Some((cond, cline)) = self.vanishing_condition() {
            self.env.substs.pop();
            self.subst_lines.pop();
            return Err(EvalError {
                span: s.span,
                message: format!(
                    "the assumptions contradict each other: with this substitution the side condition `{cond} ≠ 0` of line {cline} is identically zero"
                ),
                kind: crate::lang::eval::ErrorKind::Arithmetic,
            });
        }
        self.refresh_nonzero();
        Ok(())
    }

    pub(super) fn assume(&mut self, st: &Stmt, a: &Assume) {
        match a {
            Assume::Subst(s) => {
                if let Err(e) = self.push_subst(s, st.line) {
                    self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                    self.fail_name(&s.target.name, st.line, "assume", true);
                } else if let Some(why) = self.contradiction_at(st.line, true) {
                    // The substitution makes the order assumptions contradict each other: it
                    // is not used, and what depends on it is not judged.
                    self.env.substs.pop();
                    self.subst_lines.pop();
                    self.refresh_nonzero();
                    let e = EvalError {
                        span: s.span,
                        message: why,
                        kind: crate::lang::eval::ErrorKind::Arithmetic,
                    };
                    self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                    self.fail_name(&s.target.name, st.line, "assume", true);
                }
            }
            Assume::Unit { arg } => {
                let group = match &arg.kind {
                    ExprKind::Name(n) => match self.env.decls.get(n) {
                        Some(DeclKind::Vector | DeclKind::Quaternion) => {
                            Some(self.env.components(n))
                        }
                        _ => n
                            .strip_suffix("_v")
                            .filter(|b| self.env.decls.get(*b) == Some(&DeclKind::Quaternion))
                            .map(|b| {
                                let mut c = self.env.components(b);
                                c.pop();
                                c
                            }),
                    },
                    _ => None,
                };
                let Some(group) = group else {
                    let e = EvalError {
                        span: arg.span,
                        message: "a unit constraint names a declared vector or quaternion (or a vector part), as in `assume |u| = 1`".into(),
                        kind: crate::lang::eval::ErrorKind::Type,
                    };
                    self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                    return;
                };
                let mut vars = Vec::new();
                for g in &group {
                    match self.sec.base.free(g) {
                        Ok(v) => vars.push(v),
                        Err(_) => return,
                    }
                }
                match self.sec.base.impose_unit(&vars) {
                    Ok(true) => {
                        self.sec.units.push((self.text(arg.span), group.clone()));
                    }
                    _ => {
                        let e = EvalError {
                            span: arg.span,
                            message: "this unit constraint cannot be imposed: a component already has a constraint".into(),
                            kind: crate::lang::eval::ErrorKind::Type,
                        };
                        self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                        for g in &group {
                            self.fail_name(g, st.line, "assume", true);
                        }
                    }
                }
            }
            Assume::Order { expr, strict } => self.assume_order(st, expr, *strict),
            Assume::Range { angle, lo, hi }
                if matches!(self.env.decls.get(&angle.name), Some(DeclKind::Scalar))
                    && !mentions_angle(&lo.value)
                    && !mentions_angle(&hi.value) =>
            {
                // A range `a ≤ t ≤ b` of a real number is its two order assumptions, each
                // reported with its own part of the line (`a ≤ t`, `t ≤ b`).
                let t = Expr::new(ExprKind::Name(angle.name.clone()), angle.span);
                let minus = |a: &Expr, b: &Expr, span: Span| {
                    Expr::new(
                        ExprKind::Binary {
                            op: BinOp::Sub,
                            lhs: Box::new(a.clone()),
                            rhs: Box::new(b.clone()),
                        },
                        span,
                    )
                };
                for (expr, strict, span) in [
                    (
                        minus(&t, &lo.value, lo.value.span.to(angle.span)),
                        lo.strict,
                        lo.value.span.to(angle.span),
                    ),
                    (
                        minus(&hi.value, &t, angle.span.to(hi.value.span)),
                        hi.strict,
                        angle.span.to(hi.value.span),
                    ),
                ] {
                    let part = Stmt { span, ..st.clone() };
                    self.assume_order(&part, &expr, strict);
                }
            }
            Assume::Range { angle, lo, hi } => {
                self.assume_range(st, angle, Some(lo), Some(hi));
            }
            Assume::NonZero { expr } => match self.eval_exact(expr) {
                Ok(Value::Scalar(x)) => match x.num() {
                    Some(n) if n.is_zero() => {
                        let mut names = Vec::new();
                        crate::lang::eval::collect_names(expr, &mut names);
                        let by: Vec<usize> = self
                            .env
                            .substs
                            .iter()
                            .zip(&self.subst_lines)
                            .filter(|((t, _), _)| names.iter().any(|m| overlaps(m, t)))
                            .map(|(_, l)| *l)
                            .collect();
                        let message = match by.as_slice() {
                                [] => "this side condition is false: the expression is identically zero".to_string(),
                                [_] => format!("the assumptions contradict each other: under the substitution of {} this side condition is identically zero", super::fmt::lines_text(&by)),
                                _ => format!("the assumptions contradict each other: under the substitutions of {} this side condition is identically zero", super::fmt::lines_text(&by)),
                            };
                        let e = EvalError {
                            span: expr.span,
                            message,
                            kind: crate::lang::eval::ErrorKind::Arithmetic,
                        };
                        self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                        for m in names {
                            self.fail_name(&m, st.line, "assume", true);
                        }
                    }
                    Some(n) => {
                        self.sec.nonzero_src.push((expr.clone(), st.line));
                        self.sec.nonzero.push((expr.clone(), n.clone()));
                    }
                    None => {}
                },
                Ok(other) => {
                    let e = EvalError {
                        span: expr.span,
                        message: format!(
                            "type error: a side condition is a scalar, not {}",
                            kind_name(&other)
                        ),
                        kind: crate::lang::eval::ErrorKind::Type,
                    };
                    self.error_item(st.line, Statement::Assume, &e, self.text(st.span));
                }
                Err(e) => self.error_item(st.line, Statement::Assume, &e, self.text(st.span)),
            },
        }
    }

    pub(super) fn claim(&mut self, st: &Stmt, c: &Claim) {
        self.items.push(Item::Claim {
            line: st.line,
            expr: self.text(c.first.span),
            parsed: Some(c.first.clone()),
        });
        let saved = self.env.substs.len();
        let mut base: (Expr, usize) = (c.first.clone(), st.line);
        let mut across: Vec<usize> = Vec::new();
        let first_index = self.items.len();
        // The first expression must evaluate (with the small budget of a first attempt: one
        // too large to expand is left to the steps, which evaluate it at points first).
        let gens_before = self.sec.ctx.len();
        let used = self.sec.ctx.work_used();
        self.sec
            .ctx
            .set_work_used(used.max(WORK_LIMIT.saturating_sub(FIRST_TRY_WORK)));
        // One that the laws of the algebra model (its names and types resolved) is left to the
        // steps, which do not expand what the laws decide.
        // One with branches is evaluated branch by branch, in its steps.
        // A bracket list of angles (`[c, b, a]`) is left to its steps too: a step that compares
        // it with an angle list reads it as one (`check/decide.rs`), and evaluated first as a
        // vector of numbers it would adjoin its angles as numbers to the statement's context,
        // whose witnesses would then be points in degrees one way round and not the other.
        let angle_list = matches!(&c.first.kind, ExprKind::Vector(items)
            if !items.is_empty()
                && items.iter().all(|e| matches!(self.eval_exact(e), Ok(Value::Angle(_)))));
        let first = (!self.laws_model(&c.first) && !self.has_branches(&[&c.first]) && !angle_list)
            .then(|| self.eval_exact(&c.first));
        // The limit was reached: the error says so, or carries an error the limit caused.
        let limited = self.sec.ctx.work_used() > WORK_LIMIT;
        self.sec.ctx.set_work_used(used);
        match first {
            None => self.last_eval = None,
            Some(Ok(v)) => {
                self.last_eval = Some((c.first.clone(), self.env.substs.len(), gens_before, v))
            }
            Some(Err(e)) if e.kind == crate::lang::eval::ErrorKind::WorkLimit || limited => {
                self.last_eval = None
            }
            Some(Err(e)) => {
                self.error_item(st.line, Statement::Claim, &e, self.text(c.first.span));
                // `cos(60)` for `cos(60°)`: the hints that make the first step hold.
                let first_step = c.items.iter().find_map(|i| match i {
                    ChainItem::Step(s) => Some(s),
                    _ => None,
                });
                if let Some(s) = first_step.filter(|s| {
                    s.rel.kind() == RelKind::Equation
                        && e.kind == crate::lang::eval::ErrorKind::UnsupportedAngle
                }) {
                    let found = super::hints::find_for_error(self, &c.first, &s.expr);
                    if let Some(Item::Step(tr)) = self.items.last_mut() {
                        super::decide::set_hints(tr, found);
                    }
                }
                self.env.substs.truncate(saved);
                self.subst_lines.truncate(saved);
                return;
            }
        }
        // A `with` that could not be used: the steps after it depend on it.
        let mut failed_with: Option<(usize, String)> = None;
        for item in &c.items {
            match item {
                ChainItem::With(w) => {
                    let at = self.items.len();
                    self.context.push(Context::of_with(w, self.src, at));
                    for s in &w.substs {
                        if let Err(e) = self.push_subst(s, w.line) {
                            self.error_item(w.line, Statement::With, &e, self.text(w.span));
                            if failed_with.is_none() {
                                failed_with = Some((w.line, s.target.name.clone()));
                            }
                        }
                    }
                    self.refresh_nonzero();
                }
                ChainItem::Invalid { line, .. } => across.push(*line),
                ChainItem::Step(step) if failed_with.is_some() => {
                    let (wl, wn) = failed_with.clone().unwrap_or_default();
                    let mut tr = self.empty_trace(step.line, step.rel, &base.0, &step.expr);
                    tr.against_line = base.1;
                    let e = EvalError {
                        span: step.expr.span,
                        message: format!("this step depends on the substitution for `{wn}` on line {wl}, which could not be used; it is not judged without it"),
                        kind: crate::lang::eval::ErrorKind::Undeclared,
                    };
                    let tr = self.fail(tr, &e);
                    across.push(step.line);
                    self.items.push(Item::Step(tr));
                }
                ChainItem::Step(step) => {
                    let mut tr = self.decide(&base.0, &step.expr, step.rel, step.line);
                    // The independent audit (src/audit): a verdict it finds wrong is an error.
                    self.audit_step(&base.0, &step.expr, step.rel, &mut tr);
                    tr.against_line = base.1;
                    tr.across = across.clone();
                    tr.by = step.by.as_ref().map(|n| n.text.clone());
                    tr.erratum = step.erratum.as_ref().map(|n| n.text.clone());
                    tr.mistake = step.mistake.as_ref().map(|n| n.text.clone());
                    // A common mistake is decided as an erratum is: it must not hold.
                    if step.erratum.is_some() || step.mistake.is_some() {
                        tr.verdict = match tr.verdict {
                            Verdict::Verified => Verdict::ErratumHolds,
                            Verdict::Refuted => Verdict::Erratum,
                            v => v,
                        };
                        if tr.verdict == Verdict::ErratumHolds {
                            let marked = if step.mistake.is_some() {
                                "mistake"
                            } else {
                                "erratum"
                            };
                            tr.message =
                                format!("marked {marked}, but the step holds: {}", tr.message);
                        }
                    }
                    let holds = tr.verdict == Verdict::Verified;
                    if holds && step.rel.kind() != RelKind::Disequation {
                        base = (step.expr.clone(), step.line);
                        across.clear();
                    } else if !holds {
                        across.push(step.line);
                    }
                    self.items.push(Item::Step(tr));
                }
            }
        }
        self.last_eval = None;
        self.env.substs.truncate(saved);
        self.subst_lines.truncate(saved);
        self.refresh_nonzero();
        // Whether the chain recovers after each refuted step.
        let steps: Vec<(usize, Verdict, Vec<usize>)> = self.items[first_index..]
            .iter()
            .filter_map(|i| match i {
                Item::Step(s) => Some((s.line, s.verdict, s.across.clone())),
                _ => None,
            })
            .collect();
        for it in self.items[first_index..].iter_mut() {
            if let Item::Step(s) = it {
                if !matches!(s.verdict, Verdict::Refuted | Verdict::Erratum) {
                    continue;
                }
                let later: Vec<&(usize, Verdict, Vec<usize>)> =
                    steps.iter().filter(|(l, _, _)| *l > s.line).collect();
                if later.is_empty() {
                    continue;
                }
                let rec = later
                    .iter()
                    .find(|(_, v, acr)| *v == Verdict::Verified && acr.contains(&s.line));
                s.recovery = Some(match rec {
                    Some((l, _, _)) => {
                        format!("the chain recovers at line {l}: the failure is local to this step")
                    }
                    None => "the chain does not recover after this step".into(),
                });
            }
        }
    }

    pub(super) fn show(&mut self, st: &Stmt, e: &Expr) {
        let v = match self.eval_exact(e) {
            Ok(v) => v,
            Err(err) => {
                self.error_item(st.line, Statement::Show, &err, self.text(e.span));
                return;
            }
        };
        self.shown_kinds
            .push((st.line, crate::lang::eval::kind_name(&v)));
        let (vals, shape) = match &v {
            Value::Angle(a) => {
                let a = crate::lang::domain::fold_exact(a);
                let deg = &a.pi * num_rational::BigRational::from_integer(BigInt::from(180));
                let txt = if a.terms.is_empty() {
                    format!("{}°", deg)
                } else {
                    self.text(e.span)
                };
                self.items.push(Item::Show(ShowTrace {
                    line: st.line,
                    expr: self.text(e.span),
                    parsed: Some(e.clone()),
                    exact_math: ValueMath::of(&txt),
                    exact: txt,
                    float: None,
                    float_error: None,
                }));
                return;
            }
            Value::Angles(l) => {
                // Angles are shown in degrees where they are recognised exactly, else by their
                // cosine and sine; the f64 column is each angle's atan2 in degrees.
                let exact = with_ctx(&self.sec.ctx, || {
                    let parts: Vec<String> = l
                        .iter()
                        .map(|a| match a.degrees {
                            Some(_) => crate::lang::eval::angle_text(a),
                            None => format!("∠(cos {}, sin {})", a.cos.display(), a.sin.display()),
                        })
                        .collect();
                    format!("[{}]", parts.join(", "))
                });
                let float = l
                    .iter()
                    .map(|a| {
                        let d = with_ctx(&self.sec.ctx, || a.sin.to_f64().atan2(a.cos.to_f64()));
                        format!("{}°", fmt_f64(d.to_degrees()))
                    })
                    .collect::<Vec<_>>();
                self.items.push(Item::Show(ShowTrace {
                    line: st.line,
                    expr: self.text(e.span),
                    parsed: Some(e.clone()),
                    exact_math: ValueMath::of(&exact),
                    exact,
                    float: Some(format!("[{}]", float.join(", "))),
                    float_error: None,
                }));
                return;
            }
            Value::Branches(bs) => {
                // A case split is shown branch by branch, each under its own side condition.
                let parts: Vec<String> = bs
                    .iter()
                    .filter_map(|(label, b)| {
                        let (vals, shape) = flatten(b)?;
                        let shown = with_ctx(&self.sec.ctx, || {
                            show_components(
                                &vals.iter().map(|x| x.display()).collect::<Vec<_>>(),
                                shape,
                            )
                        });
                        Some(format!("{label}: {shown}"))
                    })
                    .collect();
                self.items.push(Item::Show(ShowTrace {
                    line: st.line,
                    expr: self.text(e.span),
                    parsed: Some(e.clone()),
                    exact_math: ValueMath(None),
                    exact: parts.join("; "),
                    float: None,
                    float_error: None,
                }));
                return;
            }
            other => match flatten(other) {
                Some(t) => t,
                None => {
                    let err = EvalError {
                        span: e.span,
                        message: format!("cannot show {}", kind_name(other)),
                        kind: crate::lang::eval::ErrorKind::Type,
                    };
                    self.error_item(st.line, Statement::Show, &err, self.text(e.span));
                    return;
                }
            },
        };
        // The unknown signs that the order assumptions decide are replaced by their values
        // (`assume x ≥ 0`: `√(x²)` is `x`), and the others named once for the file.
        let vals = self.resolve_signs(vals);
        let names = self.file_sign_names(&vals);
        let mut exact = with_ctx(&self.sec.ctx, || {
            show_components(&vals.iter().map(|x| x.display()).collect::<Vec<_>>(), shape)
        });
        exact = rename_signs(&exact, &names);
        let numeric = vals.iter().all(|x| x.is_numeric());
        let mut conds = Vec::new();
        for x in &vals {
            conds.extend(x.conds().iter().cloned());
        }
        let pt = self.good_point(&[], &conds, 0, &|_| true);
        let fl = pt
            .as_ref()
            .and_then(|p| self.eval_f64(e, p).ok())
            .and_then(|fv| flatten(&fv));
        let (float, float_error) = match fl {
            Some((fs, _)) => {
                let f = show_components(&fs.iter().map(|v| fmt_f64(*v)).collect::<Vec<_>>(), shape);
                // A value that is not a finite number (`NaN`, an infinity) has no rounding
                // error to report.
                let err = if numeric && fs.iter().all(|v| v.is_finite()) {
                    // f64 − exact, computed exactly (the f64 value is a rational) and then
                    // rounded: the signed rounding error of the largest magnitude.
                    let mut worst = 0.0f64;
                    for (a, b) in fs.iter().zip(&vals) {
                        let Some(fa) = num_rational::BigRational::from_float(*a) else {
                            continue;
                        };
                        let d = with_ctx(&self.sec.ctx, || {
                            (Ex::from_rational(&fa) - b.clone()).to_f64()
                        });
                        if d.abs() > worst.abs() {
                            worst = d;
                        }
                    }
                    Some(fmt_diff(worst))
                } else {
                    None
                };
                (Some(f), err)
            }
            None => (None, None),
        };
        // A number of a cyclotomic field is also given by its minimal polynomial. It is computed
        // after the f64 value and its rounding error, which are cheap: a minimal polynomial of
        // high degree takes seconds, and what is computed after it would meet the statement's
        // time limit on a loaded machine, so the report would depend on the load.
        if let [x] = vals.as_slice() {
            if let Some(mp) = x.minimal_polynomial() {
                exact = format!("{exact}, a root of {}", abbreviate_polynomial(&mp));
            } else if let Some(d) = x.algebraic_degree() {
                // Beyond the cyclotomic fields: the degree of the minimal polynomial.
                exact = format!("{exact}, an algebraic number of degree {d}");
            }
        }
        self.items.push(Item::Show(ShowTrace {
            line: st.line,
            expr: self.text(e.span),
            parsed: Some(e.clone()),
            exact_math: ValueMath::of(&exact),
            exact,
            float,
            float_error,
        }));
    }
}

impl Checker<'_> {
    /// The assumed side conditions of the steps from `items[from..]` written as the author
    /// wrote them: a condition that an `assume E ≠ 0` in force states is shown as `E ≠ 0`
    /// (`χ ≠ 0`, `‖p‖ ≠ 0`), not as the normal form of `E` (`√(p_x² + …) ≠ 0`). A condition
    /// that is only a multiple of the assumed one keeps its normal form.
    fn author_conditions(&mut self, from: usize) {
        self.derived_conditions(from);
        if self.sec.nonzero.is_empty() {
            return;
        }
        let written: Vec<(String, String)> = self
            .sec
            .nonzero
            .iter()
            .map(|(e, p)| {
                let normal = self.sec.ctx.display(&self.simplify_condition(p));
                // `assume a ≠ b` is kept as the relation (its expression `a - b` spans it).
                let text = self.text(e.span);
                let author = if text.contains('≠') || text.contains("!=") {
                    text
                } else {
                    format!("{text} ≠ 0")
                };
                (format!("{normal} ≠ 0"), author)
            })
            .collect();
        for it in self.items.iter_mut().skip(from) {
            let Item::Step(tr) = it else {
                continue;
            };
            for c in tr.side_conditions.iter_mut().filter(|c| c.assumed) {
                let found = written.iter().find_map(|(normal, author)| {
                    let rest = c.text.strip_prefix(normal.as_str())?;
                    (rest.is_empty() || rest.starts_with(", ")).then(|| format!("{author}{rest}"))
                });
                if let Some(text) = found {
                    *c = SideCondition::new(text, true);
                }
            }
        }
    }

    /// The side conditions nobody assumed of the steps from `items[from..]` written as the
    /// author wrote the divisor that produced them: a division `a / D` (or `D⁻¹`) by a scalar
    /// requires `D ≠ 0`, and a condition whose normal form is that of `D` is shown as `D ≠ 0`
    /// as written, with the `let` names the author used (`x/d` gives `d ≠ 0`, not
    /// `x² + y² ≠ 0`; `v/|v|` gives `|v| ≠ 0`, not `√(v_x² + …) ≠ 0`). The divisors are those
    /// of the steps' sides and of the `let`s they use, each evaluated in the statement's
    /// context after its steps are decided (a divisor that evaluates otherwise, as under a
    /// `with`, matches nothing and the condition keeps its normal form). Conditions that no
    /// divisor written produced (a builtin's own, such as `slerp`'s) keep their normal form.
    fn derived_conditions(&mut self, from: usize) {
        /// The most divisors evaluated for one statement.
        const MAX_DIVISORS: usize = 32;
        let mut roots: Vec<Expr> = Vec::new();
        for it in self.items.iter().skip(from) {
            let Item::Step(tr) = it else {
                continue;
            };
            if tr.side_conditions.iter().all(|c| c.assumed) {
                continue;
            }
            roots.extend(tr.lhs_expr.iter().chain(tr.rhs_expr.iter()).cloned());
        }
        if roots.is_empty() {
            return;
        }
        // The divisors in the order they are written, through the `let`s the sides use.
        fn divisors(
            e: &Expr,
            lets: &HashMap<String, Expr>,
            seen: &mut Vec<String>,
            out: &mut Vec<Expr>,
        ) {
            match &e.kind {
                ExprKind::Binary {
                    op: BinOp::Div,
                    rhs,
                    ..
                } => out.push((**rhs).clone()),
                ExprKind::Pow { base, exp: -1 } => out.push((**base).clone()),
                ExprKind::Name(n) if !seen.contains(n) => {
                    seen.push(n.clone());
                    if let Some(v) = lets.get(n) {
                        divisors(v, lets, seen, out);
                    }
                }
                _ => {}
            }
            crate::lang::ast::for_each_child(e, &mut |c| divisors(c, lets, seen, out));
        }
        let mut found: Vec<Expr> = Vec::new();
        let mut seen: Vec<String> = Vec::new();
        for r in &roots {
            divisors(r, &self.env.lets, &mut seen, &mut found);
        }
        let mut written: Vec<(String, String)> = Vec::new();
        for d in found {
            if written.len() >= MAX_DIVISORS {
                break;
            }
            let mut author = self.text(d.span);
            // `x/(x² + y²)`: the divisor without the parentheses that group it.
            if author.starts_with('(') && author.ends_with(')') {
                let inner = &author[1..author.len() - 1];
                let mut depth = 0i32;
                let balanced = inner.chars().all(|ch| {
                    match ch {
                        '(' => depth += 1,
                        ')' => depth -= 1,
                        _ => {}
                    }
                    depth >= 0
                }) && depth == 0;
                if balanced {
                    author = inner.trim().to_string();
                }
            }
            if author.is_empty() || written.iter().any(|(_, a)| *a == author) {
                continue;
            }
            let Ok(Value::Scalar(x)) = self.eval_exact(&d) else {
                continue;
            };
            let Some(num) = x.num().filter(|_| x.err().is_none()) else {
                continue;
            };
            if num.is_zero() || num.as_constant().is_some() {
                continue;
            }
            let normal = self.sec.ctx.display(&self.simplify_condition(num));
            written.push((format!("{normal} ≠ 0"), format!("{author} ≠ 0")));
        }
        if written.is_empty() {
            return;
        }
        for it in self.items.iter_mut().skip(from) {
            let Item::Step(tr) = it else {
                continue;
            };
            for c in tr.side_conditions.iter_mut().filter(|c| !c.assumed) {
                let found = written.iter().find_map(|(normal, author)| {
                    let rest = c.text.strip_prefix(normal.as_str())?;
                    (rest.is_empty() || rest.starts_with(", ")).then(|| format!("{author}{rest}"))
                });
                if let Some(text) = found {
                    *c = SideCondition::new(text, false);
                }
            }
        }
    }

    /// The unknown signs of `vals` (numerators and denominators) in the statement's context.
    fn signs_of(&self, vals: &[Ex]) -> Vec<Var> {
        let mut signs: Vec<Var> = Vec::new();
        for x in vals {
            for p in [x.num(), x.den()].into_iter().flatten() {
                for v in self.sec.ctx.signs_in(p) {
                    if !signs.contains(&v) {
                        signs.push(v);
                    }
                }
            }
        }
        signs
    }

    /// `vals` with each unknown sign `σ` that the order assumptions in force decide (a
    /// certificate of `r ≥ 0` or of `-r ≥ 0` for its root `r`) replaced by that sign; a value
    /// whose signs none decides, or that cannot be rewritten, is kept as it is.
    fn resolve_signs(&self, vals: Vec<Ex>) -> Vec<Ex> {
        let signs = self.signs_of(&vals);
        if signs.is_empty() {
            return vals;
        }
        let decided = self.decided_signs(&signs);
        if decided.is_empty() {
            return vals;
        }
        let ctx = self.sec.ctx.clone();
        vals.into_iter()
            .map(|x| {
                let (Some(n), Some(d)) = (x.num(), x.den()) else {
                    return x;
                };
                let (Ok(n), Ok(d)) = (ctx.assign_signs(n, &decided), ctx.assign_signs(d, &decided))
                else {
                    return x;
                };
                // The denominator was one already: its condition is among `x`'s.
                let y = with_ctx(&ctx, || Ex::poly(&ctx, n).div_nonzero(Ex::poly(&ctx, d)));
                if y.err().is_some() {
                    return x;
                }
                y.with_conds(x.conds())
            })
            .collect()
    }

    /// The file's names of the unknown signs of `vals`, as pairs (the statement's name, the
    /// file's): a sign is named by its root, so the same root's sign is the same `σₖ` in every
    /// `show` of the file, numbered in the order of first appearance.
    fn file_sign_names(&mut self, vals: &[Ex]) -> Vec<(String, String)> {
        let ctx = self.sec.ctx.clone();
        let gens = ctx.gens();
        let mut out = Vec::new();
        for v in self.signs_of(vals) {
            let (Some(g), Some((r, d))) = (gens.get(v as usize), ctx.sign_root(v)) else {
                continue;
            };
            let key = match d {
                Some(d) => format!("{} / {}", ctx.display(&r), ctx.display(&d)),
                None => ctx.display(&r),
            };
            let at = match self.sign_names.iter().position(|k| *k == key) {
                Some(i) => i,
                None => {
                    self.sign_names.push(key);
                    self.sign_names.len() - 1
                }
            };
            out.push((g.name.clone(), format!("σ{}", subscript(at + 1))));
        }
        out
    }
}

/// `n` in subscript digits: `12` is `₁₂`.
fn subscript(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| {
            c.to_digit(10)
                .and_then(|d| char::from_u32('₀' as u32 + d))
                .unwrap_or(c)
        })
        .collect()
}

/// `text` with each sign name `σₖ` (σ and its whole run of subscript digits) renamed by
/// `names` (from, to); other names are kept.
fn rename_signs(text: &str, names: &[(String, String)]) -> String {
    if names.iter().all(|(a, b)| a == b) {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c != 'σ' {
            out.push(c);
            continue;
        }
        let mut name = String::from(c);
        while let Some(&d) = chars.peek() {
            if !('₀'..='₉').contains(&d) {
                break;
            }
            name.push(d);
            chars.next();
        }
        match names.iter().find(|(from, _)| *from == name) {
            Some((_, to)) => out.push_str(to),
            None => out.push_str(&name),
        }
    }
    out
}

/// The cyclotomic field that the failed steps among `items` ask for: the least common multiple
/// of their orders, if any asks.
fn needed_field(items: &[Item]) -> Option<u64> {
    items
        .iter()
        .filter_map(|it| match it {
            Item::Step(t) if t.verdict == Verdict::Error => t.needs_field,
            _ => None,
        })
        .reduce(num_integer::lcm)
}

/// A long polynomial shown by its degree, its first terms and its last ones (the minimal
/// polynomial of `cos(1°)` has degree 48 and 25 coefficients of up to 18 digits).
fn abbreviate_polynomial(p: &str) -> String {
    const MAX: usize = 160;
    if p.chars().count() <= MAX {
        return p.to_string();
    }
    // Term boundaries are the spaces before `+` and `-`.
    let bounds: Vec<usize> = p
        .match_indices(" + ")
        .chain(p.match_indices(" - "))
        .map(|(i, _)| i)
        .collect();
    let head_end = bounds.iter().copied().filter(|&i| i >= 40).min();
    let tail_start = bounds.iter().copied().filter(|&i| p.len() - i >= 30).max();
    let degree = p
        .split_whitespace()
        .find_map(|t| t.split("x^").nth(1).and_then(|d| d.parse::<u32>().ok()));
    match (head_end, tail_start, degree) {
        (Some(h), Some(t), Some(d)) if h < t => {
            format!("{} … {} (degree {d})", &p[..h], p[t..].trim_start())
        }
        _ => p.to_string(),
    }
}

/// Whether an expression writes an angle (`°` or `π`): such bounds make a range of an angle.
fn mentions_angle(e: &Expr) -> bool {
    if matches!(e.kind, ExprKind::Degrees(_) | ExprKind::Pi) {
        return true;
    }
    let mut found = false;
    crate::lang::eval::for_each_child(e, &mut |c| found = found || mentions_angle(c));
    found
}
