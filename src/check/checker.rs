//! The statement machine: sections, assumptions and substitutions, failed definitions and
//! what depends on them, claims and `show`s, each turned into trace items.

mod conditions;
mod show;

use super::decide::FIRST_TRY_WORK;
use super::scope::{overlaps, Checker, Kept, Scope, EVERY_NAME};
use super::trace::*;
use crate::exact::ctx::WORK_LIMIT;
use crate::exact::ex::Ex;
use crate::lang::ast::{
    Assume, BinOp, ChainItem, Claim, DeclKind, Expr, ExprKind, File, MetaKey, Rel, RelKind, Stmt,
    StmtKind,
};
use crate::lang::diag::{Message, Span};
use crate::lang::eval::{kind_name, EvalError, Value};
use crate::scalar::Scalar;
use std::rc::Rc;

impl Checker<'_> {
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
                        message: crate::budget::file_limit_message(limit).into(),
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
                let claim = matches!(st.kind, StmtKind::Claim(_)).then_some((st, before));
                let mut found = std::mem::take(&mut self.rotation_warnings);
                super::warnings::rotations(self, &Self::stmt_exprs(st), claim, &mut found);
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
            let message = Message::text(message);
            tr.diagnostic = Some(self.render(span, &message));
            tr.message = message;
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
                let message = Message::text(message);
                Warning {
                    line: lc.line,
                    column: lc.col,
                    rendered: self.render(span, &message),
                    message,
                }
            })
            .collect()
    }

    /// The numeric angles (in degrees) of a statement's trigonometric arguments, through the
    /// `let`s it refers to and the substitutions in force.
    fn constant_angles_for(&self, st: &Stmt) -> Vec<num_rational::BigRational> {
        let mut out = Vec::new();
        for e in self.reachable_exprs(st) {
            crate::lang::eval::scan_constant_angles(e, &self.env, &mut out);
        }
        out.iter()
            .map(crate::exact::trig::pi_multiple_to_degrees)
            .collect()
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
        let mark = self.mark(false);
        self.stmt_in_field(st, None);
        if !retryable {
            return;
        }
        let Some(n) = needed_field(&self.items[mark.items..]) else {
            return;
        };
        self.rollback(mark);
        self.stmt_in_field(st, Some(n));
    }

    /// Where the checker stands before a statement is checked, for [`Checker::rollback`]:
    /// with `scope`, the section's state too (the names bound, the denominators and the
    /// section's contexts), for a trial that changes them. A retry leaves it out: every
    /// statement starts from the section's context ([`Checker::stmt_in_field`]).
    fn mark(&self, scope: bool) -> Mark {
        // Every field is named, so that a field added to `Checker` is placed here: restored
        // by a rollback, or kept with the reason why a statement's check leaves it as it was.
        let Checker {
            // Fixed for the file.
            path: _,
            src: _,
            // Set only by statements that are never checked again (`title:`, `source:`).
            title: _,
            source: _,
            // Pushed and popped within the one statement that uses a substitution.
            subst_lines: _,
            // A cache: a rollback clears it.
            last_eval: _,
            env,
            dens,
            sec,
            items,
            rotation_warnings,
            failed,
            context,
            shown_kinds,
            sign_names,
        } = self;
        Mark {
            items: items.len(),
            failed: failed.clone(),
            context: context.len(),
            warnings: rotation_warnings.len(),
            shown_kinds: shown_kinds.len(),
            sign_names: sign_names.len(),
            scope: scope.then(|| (env.clone(), dens.clone(), sec.clone())),
        }
    }

    /// Drops what the statements checked since `mark` added: their items, failed names,
    /// context lines, warnings, shown kinds and sign names, the last evaluation kept for a
    /// chain, and with a mark of the scope, what they changed in the section.
    fn rollback(&mut self, mark: Mark) {
        let Mark {
            items,
            failed,
            context,
            warnings,
            shown_kinds,
            sign_names,
            scope,
        } = mark;
        self.items.truncate(items);
        self.failed = failed;
        self.context.truncate(context);
        self.rotation_warnings.truncate(warnings);
        self.shown_kinds.truncate(shown_kinds);
        self.sign_names.truncate(sign_names);
        self.last_eval = None;
        if let Some((env, dens, sec)) = scope {
            self.env = env;
            self.dens = dens;
            self.sec = sec;
        }
    }

    /// Imposes `|c| = 1` on the components `group` in the section's context and records it
    /// as `text`: `None` when a component cannot be named in it, `Some(false)` when the
    /// constraint cannot be imposed (a component already has one).
    fn impose_unit_group(&mut self, text: String, group: Vec<String>) -> Option<bool> {
        let vars: Option<Vec<_>> = group.iter().map(|g| self.sec.base.free(g).ok()).collect();
        let imposed = matches!(self.sec.base.impose_unit(&vars?), Ok(true));
        if imposed {
            self.sec.units.push((text, group));
        }
        Some(imposed)
    }

    /// Whether assuming `|n| = 1` for each of `names` in this section changes the verdicts of
    /// the claim `st`, just checked (its steps are the items from `before` on). The claim is
    /// checked once more in a copy of the section that has those unit constraints; everything
    /// the trial adds or changes is then dropped, so the report is what it would be without
    /// it. Names that are not declared vectors or quaternions (nothing to assume) are left
    /// out; with none left, or a constraint that cannot be imposed, it counts as a change.
    pub(super) fn unit_changes_verdicts(
        &mut self,
        st: &Stmt,
        names: &[String],
        before: usize,
    ) -> bool {
        let verdicts = Item::verdicts(self.items.get(before..).unwrap_or(&[]));
        let groups: Vec<(String, Vec<String>)> = names
            .iter()
            .filter(|n| {
                matches!(
                    self.env.decls.get(*n),
                    Some(DeclKind::Vector | DeclKind::Quaternion)
                )
            })
            .map(|n| (n.clone(), self.env.components(n)))
            .collect();
        if groups.is_empty() {
            return true;
        }
        let mark = self.mark(true);
        // The constraint goes into a copy of the section's context: `impose_unit` changes the
        // context it is given.
        self.sec.base = Rc::new(self.sec.base.child());
        let imposed = groups
            .into_iter()
            .all(|(name, group)| self.impose_unit_group(name, group) == Some(true));
        let changed = if imposed {
            self.stmt(st);
            Item::verdicts(self.items.get(mark.items..).unwrap_or(&[])) != verdicts
        } else {
            true
        };
        self.rollback(mark);
        changed
    }

    fn stmt_in_field(&mut self, st: &Stmt, wanted: Option<u64>) {
        self.dens = self.dens_for(st);
        // A chain's kept value lives within one statement (and one attempt at it).
        self.last_eval = None;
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
                    self.sec = Scope::new();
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
                        message: Message::text(format!("`{name}` is used by the assumption of "))
                            .line(other)
                            .and(", which is in force: redefining it on ")
                            .line(st.line)
                            .and(" would change what that assumption says; use a new name (or start a new `section:`)"),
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

    /// When a statement uses a name whose definition or assumption failed, reports each of its
    /// steps as an error that says so (rather than judging it without that line) and returns
    /// true.
    fn depends_on_failure(&mut self, st: &Stmt) -> bool {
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
            Message::text(format!("this is stated under the {} on ", f.what))
                .line(f.line)
                .and(", which could not be used; it is not judged without it")
        } else {
            Message::text(format!(
                "this depends on `{}`, whose {} on ",
                f.name, f.what
            ))
            .line(f.line)
            .and(" could not be used; it is not judged without it")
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
                match self.impose_unit_group(self.text(arg.span), group.clone()) {
                    None | Some(true) => {}
                    Some(false) => {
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
                                [] => Message::text("this side condition is false: the expression is identically zero"),
                                [_] => Message::text("the assumptions contradict each other: under the substitution of ").lines(&by).and(" this side condition is identically zero"),
                                _ => Message::text("the assumptions contradict each other: under the substitutions of ").lines(&by).and(" this side condition is identically zero"),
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
                        )
                        .into(),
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
            Some(Ok(value)) => {
                self.last_eval = Some(Kept {
                    expr: c.first.clone(),
                    substs: self.env.substs.len(),
                    gens: gens_before,
                    value,
                })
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
                        message: Message::text(format!(
                            "this step depends on the substitution for `{wn}` on "
                        ))
                        .line(wl)
                        .and(", which could not be used; it is not judged without it"),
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
                                Message::text(format!("marked {marked}, but the step holds: "))
                                    .then(&tr.message);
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
                    Some((l, _, _)) => Message::text("the chain recovers at ")
                        .line(*l)
                        .and(": the failure is local to this step"),
                    None => "the chain does not recover after this step".into(),
                });
            }
        }
    }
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

/// Whether an expression writes an angle (`°` or `π`): such bounds make a range of an angle.
fn mentions_angle(e: &Expr) -> bool {
    if matches!(e.kind, ExprKind::Degrees(_) | ExprKind::Pi) {
        return true;
    }
    let mut found = false;
    crate::lang::eval::for_each_child(e, &mut |c| found = found || mentions_angle(c));
    found
}

/// What a statement is checked from, to drop what it added (see [`Checker::rollback`]).
struct Mark {
    items: usize,
    failed: Vec<super::scope::Failed>,
    context: usize,
    warnings: usize,
    shown_kinds: usize,
    sign_names: usize,
    scope: Option<(
        crate::lang::eval::Env,
        std::collections::HashMap<String, u32>,
        Scope,
    )>,
}

#[cfg(test)]
mod tests {
    use crate::check::scope::Checker;
    use crate::check::testing;
    use crate::check::{Item, StepTrace, Verdict};

    /// Every statement of `src` through the statement machine, one at a time.
    fn run(src: &str) -> Checker<'_> {
        let file = testing::parse(src);
        let mut ck = Checker::new("unit.proof", src);
        for st in &file.stmts {
            ck.stmt(st);
        }
        ck
    }

    fn steps<'c>(ck: &'c Checker<'_>) -> Vec<&'c StepTrace> {
        ck.items
            .iter()
            .filter_map(|i| match i {
                Item::Step(t) => Some(t),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn a_let_is_committed_and_a_claim_on_a_failed_let_is_not_judged() {
        let ck = run("scalar x\nlet a = x + 1\nlet b = 1/0\nclaim a = x + 1\nclaim b = 0\n");
        assert!(ck.env.lets.contains_key("a"));
        assert!(ck.failed.iter().any(|f| f.name == "b" && f.line == 3));
        assert!(!ck.failed.iter().any(|f| f.name == "a"));
        let s = steps(&ck);
        // The failed `let`, the claim on `a`, and the claim on `b`.
        assert_eq!(s.len(), 3, "{s:?}");
        assert_eq!(s[0].verdict, Verdict::Error);
        assert_eq!((s[1].line, s[1].verdict), (4, Verdict::Verified));
        assert_eq!((s[2].line, s[2].verdict), (5, Verdict::Error));
        assert!(s[2].message.contains("depends on `b`"), "{}", s[2].message);
    }

    #[test]
    fn a_unit_trial_says_whether_the_constraint_changes_a_verdict_and_leaves_nothing_behind() {
        let src = "vector u\nangle θ\nclaim |axis_angle(u, θ)| = 1\nclaim axis_angle(u, θ + 360°) = axis_angle(u, θ)\n";
        let file = testing::parse(src);
        let mut ck = Checker::new("unit.proof", src);
        let names = vec!["u".to_string()];
        let mut changed = Vec::new();
        for st in &file.stmts {
            let before = ck.items.len();
            ck.stmt(st);
            if matches!(st.kind, crate::lang::ast::StmtKind::Claim(_)) {
                let items = ck.items.len();
                let units = ck.sec.units.len();
                changed.push(ck.unit_changes_verdicts(st, &names, before));
                // The trial's steps and constraint are gone.
                assert_eq!((ck.items.len(), ck.sec.units.len()), (items, units));
            }
        }
        // `|axis_angle(u, θ)| = 1` holds for a unit axis only; a full turn negates the
        // quaternion whatever the axis.
        assert_eq!(changed, [true, false]);
        let s = steps(&ck);
        assert_eq!(s[0].verdict, Verdict::Refuted, "{}", s[0].message);
        assert_eq!(s[1].verdict, Verdict::Refuted, "{}", s[1].message);
        // A name that is not a declared vector or quaternion has no constraint to try.
        let st = &file.stmts[3];
        assert!(ck.unit_changes_verdicts(st, &["θ".to_string()], 1));
    }

    #[test]
    fn a_section_ends_its_substitutions_and_keeps_its_lets() {
        let ck =
            run("scalar x\nlet a = x\nassume x = 2\nclaim a = 2\nsection: next\nclaim a = 2\n");
        let s = steps(&ck);
        assert_eq!(s.len(), 2, "{s:?}");
        assert_eq!(s[0].verdict, Verdict::Verified, "{}", s[0].message);
        assert_eq!(s[1].verdict, Verdict::Refuted, "{}", s[1].message);
        assert!(ck.env.substs.is_empty());
        assert!(ck.env.lets.contains_key("a"));
    }

    #[test]
    fn a_chain_continues_from_the_last_step_that_held() {
        let ck =
            run("scalar x\nclaim (x + 1)^2\n  = x^2 + 2 x + 1\n  = x^2 + 1\n  = x^2 + 2 x + 1\n");
        let s = steps(&ck);
        let got: Vec<(usize, Verdict, usize)> = s
            .iter()
            .map(|t| (t.line, t.verdict, t.against_line))
            .collect();
        // The refuted step on line 4 does not become the left side of the step on line 5.
        assert_eq!(
            got,
            [
                (3, Verdict::Verified, 2),
                (4, Verdict::Refuted, 3),
                (5, Verdict::Verified, 3)
            ]
        );
        assert_eq!(s[2].across, [4]);
    }
}
