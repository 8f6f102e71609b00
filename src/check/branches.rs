//! Steps with branches: `if C then A else B` and the piecewise builtins (`sign`, `copysign`,
//! `abs`, `min`, `max`, `argmax`, each its `if` chain, `lang::eval::expand_piecewise`).
//!
//! A step whose sides contain piecewise values is split into the combinations of their
//! branches. Each combination is a conjunction of relations (`not` pushed inward, so that
//! `not (x > 0)` is `x ≤ 0`; `or` and `≠` split further), and is decided as its own step with
//! its relations as order assumptions in force: ties (the points where a strict condition
//! fails) are decided exactly, on the tie. A combination whose relations are false as numbers,
//! or contradict the assumptions (with a certificate, as `check/order.rs` finds
//! contradictions), is skipped; a user-written branch skipped in every combination it is part
//! of is never taken, and warned. The step is verified when every reachable combination is;
//! refuted when one is, naming the branch its witness lies in; otherwise an error that says
//! what was not decided.

use super::scope::Checker;
use super::scope::OrderSrc;
use super::trace::*;
use crate::exact::ex::Ex;
use crate::lang::ast::{for_each_child, BinOp, Cond, CondKind, Expr, ExprKind, Rel};
use crate::lang::diag::{Message, Span};
use crate::lang::eval::{expand_piecewise, is_piecewise, Value};
use crate::lang::to_source;
use crate::scalar::Scalar;
use std::cmp::Ordering;

/// The most combinations of branches a step is split into.
const MAX_COMBINATIONS: usize = 64;

/// How deep `let`s are inlined to find the branches they hold.
const MAX_INLINE: usize = 32;

/// One relation of a combination: `lhs REL rhs`, REL one of `<`, `≤`, `>`, `≥`, `=`.
#[derive(Clone, Debug)]
struct Atom {
    lhs: Expr,
    rel: Rel,
    rhs: Expr,
}

impl Atom {
    fn text(&self) -> String {
        let side = |e: &Expr| {
            if matches!(e.kind, ExprKind::If { .. }) {
                format!("({})", to_source(e))
            } else {
                to_source(e)
            }
        };
        format!(
            "{} {} {}",
            side(&self.lhs),
            self.rel.as_str(),
            side(&self.rhs)
        )
    }

    /// The order assumptions it stands for: `(expr, strict)` with `expr > 0` (or `≥ 0`).
    fn orders(&self) -> Vec<(Expr, bool)> {
        let diff = |a: &Expr, b: &Expr| {
            let span = a.span.to(b.span);
            Expr::new(
                ExprKind::Binary {
                    op: BinOp::Sub,
                    lhs: Box::new(a.clone()),
                    rhs: Box::new(b.clone()),
                },
                span,
            )
        };
        match self.rel {
            Rel::Gt => vec![(diff(&self.lhs, &self.rhs), true)],
            Rel::Ge => vec![(diff(&self.lhs, &self.rhs), false)],
            Rel::Lt => vec![(diff(&self.rhs, &self.lhs), true)],
            Rel::Le => vec![(diff(&self.rhs, &self.lhs), false)],
            _ => vec![
                (diff(&self.lhs, &self.rhs), false),
                (diff(&self.rhs, &self.lhs), false),
            ],
        }
    }
}

/// One combination of branches: its relations, the user-written branches it takes (the
/// `if`'s span, 0 for `then` and 1 for `else`) and the expression in it.
#[derive(Clone, Debug)]
struct Alt {
    atoms: Vec<Atom>,
    taken: Vec<(Span, usize)>,
    value: Expr,
}

/// A condition in disjunctive normal form: the conjunctions of relations, any of which holds.
type Dnf = Vec<Vec<Atom>>;

/// Why the branches of a step are not split into their combinations.
#[derive(Clone, Debug, PartialEq, Eq)]
enum SplitError {
    /// More than [`MAX_COMBINATIONS`] combinations, more than are decided one by one.
    TooManyCombinations,
    /// An argument of a piecewise builtin that is not a real number.
    NotAScalar {
        /// The builtin.
        func: &'static str,
        /// The kind of the argument's value (`a quaternion`).
        kind: String,
    },
}

impl std::fmt::Display for SplitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SplitError::TooManyCombinations => write!(
                f,
                "the step has more than {MAX_COMBINATIONS} combinations of branches, more than are decided one by one; split it into steps (or state the order of the values as assumptions)"
            ),
            SplitError::NotAScalar { func, kind } => write!(
                f,
                "type error: the argument of {func} must be a scalar, not {kind}"
            ),
        }
    }
}

fn product<T: Clone>(a: &[Vec<T>], b: &[Vec<T>]) -> Result<Vec<Vec<T>>, SplitError> {
    if a.len().saturating_mul(b.len()) > MAX_COMBINATIONS {
        return Err(SplitError::TooManyCombinations);
    }
    let mut out = Vec::new();
    for x in a {
        for y in b {
            let mut v = x.clone();
            v.extend(y.iter().cloned());
            out.push(v);
        }
    }
    Ok(out)
}

/// `c` (or `not c` where `positive` is false) in disjunctive normal form.
fn dnf(c: &Cond, positive: bool) -> Result<Dnf, SplitError> {
    let atom = |lhs: &Expr, rel: Rel, rhs: &Expr| Atom {
        lhs: lhs.clone(),
        rel,
        rhs: rhs.clone(),
    };
    let out = match (&c.kind, positive) {
        (CondKind::Rel { rel, lhs, rhs }, _) => {
            let (eq, ne) = (Rel::Eq, Rel::Ne);
            let r = match (*rel, positive) {
                (r, true) => r,
                (Rel::Lt, false) => Rel::Ge,
                (Rel::Le, false) => Rel::Gt,
                (Rel::Gt, false) => Rel::Le,
                (Rel::Ge, false) => Rel::Lt,
                (r, false) if r == eq => ne,
                (_, false) => eq,
            };
            match r {
                Rel::Ne | Rel::Sim => {
                    vec![vec![atom(lhs, Rel::Lt, rhs)], vec![atom(lhs, Rel::Gt, rhs)]]
                }
                r => vec![vec![atom(lhs, r, rhs)]],
            }
        }
        (CondKind::Not(a), p) => dnf(a, !p)?,
        (CondKind::And(a, b), true) | (CondKind::Or(a, b), false) => {
            product(&dnf(a, positive)?, &dnf(b, positive)?)?
        }
        (CondKind::Or(a, b), true) | (CondKind::And(a, b), false) => {
            let mut v = dnf(a, positive)?;
            v.extend(dnf(b, positive)?);
            v
        }
    };
    if out.len() > MAX_COMBINATIONS {
        return Err(SplitError::TooManyCombinations);
    }
    Ok(out)
}

/// `e` with its direct subexpressions replaced by `new`, in the order of
/// [`for_each_child`].
fn with_children(e: &Expr, new: Vec<Expr>) -> Expr {
    let mut it = new.into_iter();
    let mut next = |old: &Expr| it.next().unwrap_or_else(|| old.clone());
    let b = |x: Expr| Box::new(x);
    let kind = match &e.kind {
        ExprKind::Neg(x) => ExprKind::Neg(b(next(x))),
        ExprKind::Conj(x) => ExprKind::Conj(b(next(x))),
        ExprKind::Transpose(x) => ExprKind::Transpose(b(next(x))),
        ExprKind::Degrees(x) => ExprKind::Degrees(b(next(x))),
        ExprKind::Pow { base, exp } => ExprKind::Pow {
            base: b(next(base)),
            exp: *exp,
        },
        ExprKind::Norm { arg, style } => ExprKind::Norm {
            arg: b(next(arg)),
            style: *style,
        },
        ExprKind::Binary { op, lhs, rhs } => {
            let l = next(lhs);
            let r = next(rhs);
            ExprKind::Binary {
                op: *op,
                lhs: b(l),
                rhs: b(r),
            }
        }
        ExprKind::Index { base, indices } => {
            let base = next(base);
            let indices = indices.iter().map(&mut next).collect();
            ExprKind::Index {
                base: b(base),
                indices,
            }
        }
        ExprKind::Call { func, args } => ExprKind::Call {
            func: *func,
            args: args.iter().map(&mut next).collect(),
        },
        ExprKind::Quat(parts) => {
            let [x, y, z, w] = parts.as_ref();
            let (x, y, z, w) = (next(x), next(y), next(z), next(w));
            ExprKind::Quat(Box::new([x, y, z, w]))
        }
        ExprKind::QuatParts { vector, scalar } => {
            let v = next(vector);
            let s = next(scalar);
            ExprKind::QuatParts {
                vector: b(v),
                scalar: b(s),
            }
        }
        ExprKind::Vector(items) => ExprKind::Vector(items.iter().map(&mut next).collect()),
        ExprKind::Matrix(rows) => ExprKind::Matrix(
            rows.iter()
                .map(|r| r.iter().map(&mut next).collect())
                .collect(),
        ),
        other => other.clone(),
    };
    Expr {
        kind,
        span: e.span,
        grouped: e.grouped,
    }
}

/// What the splitting of one step gives.
struct Splitting<'c, 'a> {
    checker: &'c mut Checker<'a>,
    /// The user-written `if`s met, for the warnings.
    ifs: Vec<Span>,
    /// Whether each `let` holds branches, found once (a chain of doublings is walked once).
    lets_split: std::collections::HashMap<String, bool>,
    /// Each relation between numbers met, by its text, and whether it holds.
    numeric: std::collections::HashMap<String, Option<bool>>,
}

impl Splitting<'_, '_> {
    /// Whether a combination's relations may hold together: none false between numbers, none
    /// contradicting another as written. A combination that may not is never enumerated (it is
    /// unreachable, as [`Checker::open_atoms`] would find), so relations between numbers never
    /// count towards the limit of combinations.
    fn feasible(&mut self, atoms: &[Atom]) -> bool {
        let mut open: Vec<&Atom> = Vec::new();
        for a in atoms {
            let t = a.text();
            let holds = match self.numeric.get(&t) {
                Some(h) => *h,
                None => {
                    let h = self.checker.numeric_holds(a);
                    self.numeric.insert(t, h);
                    h
                }
            };
            match holds {
                Some(false) => return false,
                Some(true) => {}
                None => open.push(a),
            }
        }
        !visibly_contradictory(&open)
    }

    /// The definition of a `let` name that holds branches, where the evaluator would use it.
    fn let_body(&self, n: &str, blocked: &[String]) -> Option<&Expr> {
        if blocked.iter().any(|b| b == n) {
            return None;
        }
        self.checker.env.lets.get(n)
    }

    /// Whether `e` (through its `let`s) holds anything to split.
    fn splits(&mut self, e: &Expr, blocked: &mut Vec<String>) -> bool {
        match &e.kind {
            ExprKind::If { .. } => return true,
            ExprKind::Call { func, .. } if is_piecewise(*func) => return true,
            ExprKind::Name(n) if blocked.len() < MAX_INLINE => {
                if let Some(body) = self.let_body(n, blocked).cloned() {
                    if let Some(found) = self.lets_split.get(n) {
                        return *found;
                    }
                    blocked.push(n.clone());
                    let found = self.splits(&body, blocked);
                    blocked.pop();
                    self.lets_split.insert(n.clone(), found);
                    return found;
                }
            }
            _ => {}
        }
        let mut found = false;
        for_each_child(e, &mut |c| found = found || self.splits(c, blocked));
        found
    }

    /// The combinations of branches of `e`.
    fn alts(&mut self, e: &Expr, blocked: &mut Vec<String>) -> Result<Vec<Alt>, SplitError> {
        if !self.splits(e, blocked) {
            return Ok(vec![Alt {
                atoms: Vec::new(),
                taken: Vec::new(),
                value: e.clone(),
            }]);
        }
        match &e.kind {
            ExprKind::If { cond, then, els } => {
                let user = self
                    .checker
                    .text(e.span)
                    .trim_start_matches(|c: char| c == '(' || c.is_whitespace())
                    .starts_with("if");
                if user && !self.ifs.contains(&e.span) {
                    self.ifs.push(e.span);
                }
                let mut out = Vec::new();
                for (branch, (positive, value)) in [(true, then), (false, els)].iter().enumerate() {
                    let conds = self.split_conds(&dnf(cond, *positive)?, blocked)?;
                    let values = self.alts(value, blocked)?;
                    for c in &conds {
                        for v in &values {
                            let mut atoms = c.atoms.clone();
                            atoms.extend(v.atoms.iter().cloned());
                            if !self.feasible(&atoms) {
                                continue;
                            }
                            if out.len() >= MAX_COMBINATIONS {
                                return Err(SplitError::TooManyCombinations);
                            }
                            let mut taken = c.taken.clone();
                            if user {
                                taken.push((e.span, branch));
                            }
                            taken.extend(v.taken.iter().cloned());
                            out.push(Alt {
                                atoms,
                                taken,
                                value: v.value.clone(),
                            });
                        }
                    }
                }
                Ok(out)
            }
            ExprKind::Call { func, args } if is_piecewise(*func) => {
                // The arguments are real numbers (what the evaluator's check would say).
                for a in args {
                    match self.checker.eval_exact(a) {
                        Ok(Value::Scalar(_) | Value::Angle(_)) | Err(_) => {}
                        Ok(v) => {
                            return Err(SplitError::NotAScalar {
                                func: func.name(),
                                kind: crate::lang::eval::kind_name(&v),
                            })
                        }
                    }
                }
                match expand_piecewise(*func, args, e.span) {
                    Some(x) => self.alts(&x, blocked),
                    None => Ok(vec![Alt {
                        atoms: Vec::new(),
                        taken: Vec::new(),
                        value: e.clone(),
                    }]),
                }
            }
            ExprKind::Name(n) => match self.let_body(n, blocked).cloned() {
                Some(body) => {
                    blocked.push(n.clone());
                    let r = self.alts(&body, blocked);
                    blocked.pop();
                    let mut r = r?;
                    for a in &mut r {
                        a.value.grouped = true;
                    }
                    Ok(r)
                }
                None => Ok(vec![Alt {
                    atoms: Vec::new(),
                    taken: Vec::new(),
                    value: e.clone(),
                }]),
            },
            // A call of a user function splits as its body after substitution, which stands
            // where the call stood.
            ExprKind::Apply {
                expansion: Some(body),
                ..
            } => {
                let mut r = self.alts(body, blocked)?;
                for a in &mut r {
                    a.value.grouped = true;
                }
                Ok(r)
            }
            _ => {
                let mut kids: Vec<Expr> = Vec::new();
                for_each_child(e, &mut |c| kids.push(c.clone()));
                // The combinations of the children, as lists of their values.
                let mut acc: Vec<Alt> = vec![Alt {
                    atoms: Vec::new(),
                    taken: Vec::new(),
                    value: e.clone(),
                }];
                let mut lists: Vec<Vec<Expr>> = vec![Vec::new()];
                for k in &kids {
                    let ks = self.alts(k, blocked)?;
                    let mut next_acc = Vec::new();
                    let mut next_lists = Vec::new();
                    for (a, l) in acc.iter().zip(&lists) {
                        for x in &ks {
                            let mut atoms = a.atoms.clone();
                            atoms.extend(x.atoms.iter().cloned());
                            if !self.feasible(&atoms) {
                                continue;
                            }
                            if next_acc.len() >= MAX_COMBINATIONS {
                                return Err(SplitError::TooManyCombinations);
                            }
                            let mut taken = a.taken.clone();
                            taken.extend(x.taken.iter().cloned());
                            next_acc.push(Alt {
                                atoms,
                                taken,
                                value: e.clone(),
                            });
                            let mut l = l.clone();
                            l.push(x.value.clone());
                            next_lists.push(l);
                        }
                    }
                    acc = next_acc;
                    lists = next_lists;
                }
                for (a, l) in acc.iter_mut().zip(lists) {
                    a.value = with_children(e, l);
                }
                Ok(acc)
            }
        }
    }

    /// The conjunctions of a condition with the branches of their own sides split.
    fn split_conds(&mut self, d: &Dnf, blocked: &mut Vec<String>) -> Result<Vec<Alt>, SplitError> {
        let unit = Alt {
            atoms: Vec::new(),
            taken: Vec::new(),
            value: Expr::new(ExprKind::Pi, Span::point(0)),
        };
        let mut out = Vec::new();
        for conj in d {
            let mut acc = vec![unit.clone()];
            for atom in conj {
                let ls = self.alts(&atom.lhs, blocked)?;
                let rs = self.alts(&atom.rhs, blocked)?;
                let mut next = Vec::new();
                for a in &acc {
                    for l in &ls {
                        for r in &rs {
                            let mut atoms = a.atoms.clone();
                            atoms.extend(l.atoms.iter().cloned());
                            atoms.extend(r.atoms.iter().cloned());
                            atoms.push(Atom {
                                lhs: l.value.clone(),
                                rel: atom.rel,
                                rhs: r.value.clone(),
                            });
                            if !self.feasible(&atoms) {
                                continue;
                            }
                            let mut taken = a.taken.clone();
                            taken.extend(l.taken.iter().cloned());
                            taken.extend(r.taken.iter().cloned());
                            next.push(Alt {
                                atoms,
                                taken,
                                value: unit.value.clone(),
                            });
                        }
                    }
                    if next.len() > MAX_COMBINATIONS {
                        return Err(SplitError::TooManyCombinations);
                    }
                }
                acc = next;
            }
            out.extend(acc);
            if out.len() > MAX_COMBINATIONS {
                return Err(SplitError::TooManyCombinations);
            }
        }
        Ok(out)
    }
}

/// Whether relations contradict each other as written: `P > Q` (or `P ≥ Q`) beside `Q > P`
/// (or `Q ≥ P`), one of them strict.
fn visibly_contradictory(atoms: &[&Atom]) -> bool {
    // Each relation as `(P, Q, strict)` for `P > Q` or `P ≥ Q`.
    let mut ge: Vec<(String, String, bool)> = Vec::new();
    for a in atoms {
        let (l, r) = (to_source(&a.lhs), to_source(&a.rhs));
        match a.rel {
            Rel::Gt => ge.push((l, r, true)),
            Rel::Ge => ge.push((l, r, false)),
            Rel::Lt => ge.push((r, l, true)),
            Rel::Le => ge.push((r, l, false)),
            _ => {
                ge.push((l.clone(), r.clone(), false));
                ge.push((r, l, false));
            }
        }
    }
    ge.iter().any(|(p, q, s)| {
        (p == q && *s)
            || ge
                .iter()
                .any(|(p2, q2, s2)| p2 == q && q2 == p && (*s || *s2))
    })
}

/// One combination of both sides.
struct Combination {
    atoms: Vec<Atom>,
    taken: Vec<(Span, usize)>,
    lhs: Expr,
    rhs: Expr,
}

/// What became of one combination.
enum Reached {
    /// Its relations cannot hold together (as numbers, or given the assumptions).
    Never,
    /// Decided, with the conditions that were left as assumptions.
    Decided(Box<StepTrace>, String),
}

impl Checker<'_> {
    /// Decides `lhs REL rhs`: a step with branches branch by branch (`check/branches.rs`),
    /// every other step as [`Checker::decide_plain`] does.
    pub(super) fn decide(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        line: usize,
    ) -> StepTrace {
        if let Some(tr) = self.decide_branches(lhs_e, rhs_e, rel, line) {
            return tr;
        }
        self.decide_plain(lhs_e, rhs_e, rel, line)
    }

    /// Whether a step's sides hold anything to split.
    pub(super) fn has_branches(&mut self, exprs: &[&Expr]) -> bool {
        let mut s = Splitting {
            checker: self,
            ifs: Vec::new(),
            lets_split: std::collections::HashMap::new(),
            numeric: std::collections::HashMap::new(),
        };
        exprs.iter().any(|e| s.splits(e, &mut Vec::new()))
    }

    /// Decides `lhs REL rhs` branch by branch, or `None` when there are no branches to split.
    fn decide_branches(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        line: usize,
    ) -> Option<StepTrace> {
        if !self.has_branches(&[lhs_e, rhs_e]) {
            return None;
        }
        let mut base = self.empty_trace(line, rel, lhs_e, rhs_e);
        let (combos, ifs) = match self.combinations(lhs_e, rhs_e) {
            Ok(c) => c,
            Err(e) => {
                let message = Message::text(e.to_string());
                base.message = message.clone();
                base.diagnostic = Some(self.render(lhs_e.span.to(rhs_e.span), &message));
                return Some(base);
            }
        };
        if rel == Rel::Sim {
            let message = Message::text("`~` is not decided branch by branch (the sides could be equal in one branch and opposite in another): compare them with `=`, or with `=` against the negated side");
            base.diagnostic = Some(self.render(lhs_e.span.to(rhs_e.span), &message));
            base.message = message;
            return Some(base);
        }
        if !ifs.is_empty() {
            if let Some(message) = self.mixed_kinds(&combos).map(Message::text) {
                base.diagnostic = Some(self.render(lhs_e.span.to(rhs_e.span), &message));
                base.message = message;
                return Some(base);
            }
        }
        let mut verified: Vec<(StepTrace, String)> = Vec::new();
        let mut refuted: Vec<(StepTrace, String)> = Vec::new();
        let mut errors: Vec<(StepTrace, String)> = Vec::new();
        let mut reached_branches: Vec<(Span, usize)> = Vec::new();
        let mut reachable = 0usize;
        let mut dirty = false;
        // Every combination's relations are first read in the step's own context.
        let mut prepared: Vec<(&Combination, Vec<&Atom>)> = Vec::new();
        for c in &combos {
            if let Some(open) = self.open_atoms(c) {
                prepared.push((c, open));
            }
        }
        for (c, open) in &prepared {
            match self.decide_combination(c, open, rel, line, &mut dirty) {
                Reached::Never => {}
                Reached::Decided(tr, label) => {
                    reachable += 1;
                    for t in &c.taken {
                        if !reached_branches.contains(t) {
                            reached_branches.push(*t);
                        }
                    }
                    match tr.verdict {
                        Verdict::Verified => verified.push((*tr, label)),
                        Verdict::Refuted => refuted.push((*tr, label)),
                        _ => errors.push((*tr, label)),
                    }
                    // `=` and the orders: one refutation decides; `≠`: one witness does.
                    let done = match rel {
                        Rel::Ne => !verified.is_empty(),
                        _ => !refuted.is_empty(),
                    };
                    if done {
                        break;
                    }
                }
            }
        }
        self.last_eval = None;
        if dirty {
            self.refresh_nonzero();
            self.refresh_order();
        }
        let done_early = match rel {
            Rel::Ne => !verified.is_empty(),
            _ => !refuted.is_empty(),
        };
        // A user-written branch that no combination reached is never taken (only known when
        // every combination was looked at). Only an `if` written in the step itself is warned
        // about: one in a `let` or a function the step uses is a definition, which other uses
        // (other arguments, other assumptions) may take either way, so that a branch not taken
        // at this use is nothing to act on.
        let own = lhs_e.span.to(rhs_e.span);
        if !done_early {
            for span in ifs
                .iter()
                .filter(|s| s.start >= own.start && s.end <= own.end)
            {
                for branch in [0usize, 1] {
                    if !reached_branches.contains(&(*span, branch)) {
                        let which = if branch == 0 { "`then`" } else { "`else`" };
                        let message = format!("the {which} branch of this `if` is never taken: its condition contradicts the assumptions in force (or the other conditions it is combined with)");
                        self.rotation_warnings.push((*span, message));
                    }
                }
            }
        }
        let finish = |mut tr: StepTrace, base: &StepTrace| {
            tr.lhs = base.lhs.clone();
            tr.rhs = base.rhs.clone();
            tr
        };
        // The decisive combination: a refutation (for `≠`, a witness that the sides differ).
        let decisive = match rel {
            Rel::Ne => verified.first().cloned(),
            _ => refuted.first().cloned(),
        };
        if let Some((tr, label)) = decisive {
            let mut tr = finish(tr, &base);
            if !label.is_empty() {
                tr.message
                    .push_str(&format!(" (in the branch where {label})"));
                tr.branch = Some(label);
            }
            return Some(tr);
        }
        if let Some((tr, label)) = errors.into_iter().next() {
            let mut tr = finish(tr, &base);
            if !label.is_empty() {
                tr.message = Message::text(format!("undecided in the branch where {label}: "))
                    .then(&tr.message);
                tr.branch = Some(label);
            }
            return Some(tr);
        }
        if reachable == 0 {
            let message = Message::text("no combination of the branches can be taken: every one contradicts the assumptions in force");
            base.diagnostic = Some(self.render(lhs_e.span.to(rhs_e.span), &message));
            base.message = message;
            return Some(base);
        }
        // Every reachable combination verified (for `≠`, every one refuted: the sides are
        // equal everywhere).
        let all = match rel {
            Rel::Ne => refuted,
            _ => verified,
        };
        let (first, _) = all.first().cloned()?;
        let mut tr = finish(first, &base);
        let mut conds: Vec<SideCondition> = Vec::new();
        for (t, _) in &all {
            for s in &t.side_conditions {
                if !conds.contains(s) {
                    conds.push(s.clone());
                }
            }
        }
        tr.side_conditions = conds;
        tr.witness = None;
        tr.hints = Vec::new();
        tr.laws = Vec::new();
        let n = all.len();
        let branches = if n == 1 {
            "in the one branch that can be taken".to_string()
        } else {
            format!("in each of the {n} combinations of branches that can be taken")
        };
        tr.message.push_str(&format!(" ({branches})"));
        if rel != Rel::Ne {
            let nonzero: Vec<crate::exact::poly::Poly> =
                self.sec.nonzero.iter().map(|(_, p)| p.clone()).collect();
            tr.float = self.float_at(lhs_e, rhs_e, &nonzero, rel, None);
        }
        Some(tr)
    }

    /// Every combination of the branches of both sides, and the user-written `if`s met.
    fn combinations(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
    ) -> Result<(Vec<Combination>, Vec<Span>), SplitError> {
        let mut s = Splitting {
            checker: self,
            ifs: Vec::new(),
            lets_split: std::collections::HashMap::new(),
            numeric: std::collections::HashMap::new(),
        };
        let ls = s.alts(lhs_e, &mut Vec::new())?;
        let rs = s.alts(rhs_e, &mut Vec::new())?;
        let mut out = Vec::new();
        for l in &ls {
            for r in &rs {
                let mut atoms = l.atoms.clone();
                atoms.extend(r.atoms.iter().cloned());
                if !s.feasible(&atoms) {
                    continue;
                }
                if out.len() >= MAX_COMBINATIONS {
                    return Err(SplitError::TooManyCombinations);
                }
                let mut taken = l.taken.clone();
                taken.extend(r.taken.iter().cloned());
                out.push(Combination {
                    atoms,
                    taken,
                    lhs: l.value.clone(),
                    rhs: r.value.clone(),
                });
            }
        }
        Ok((out, s.ifs))
    }

    /// Where the branches of a side have values of different kinds (a quaternion in one, a
    /// scalar in another), the error that says so.
    fn mixed_kinds(&mut self, combos: &[Combination]) -> Option<String> {
        for left in [true, false] {
            let mut seen: Option<(String, String)> = None;
            for c in combos {
                let e = if left { &c.lhs } else { &c.rhs };
                let Ok(v) = self.eval_exact(e) else {
                    continue;
                };
                let kind = crate::lang::eval::kind_name(&v);
                let label = c
                    .atoms
                    .iter()
                    .map(Atom::text)
                    .collect::<Vec<_>>()
                    .join(" and ");
                match &seen {
                    None => seen = Some((kind, label)),
                    Some((k, l)) if *k != kind => {
                        self.last_eval = None;
                        return Some(format!(
                            "type error: the branches of an `if` must all have the same kind, but the {} side is {k} in the branch where {l} and {kind} in the branch where {label}",
                            if left { "left" } else { "right" }
                        ));
                    }
                    Some(_) => {}
                }
            }
        }
        self.last_eval = None;
        None
    }

    /// Whether a relation between numbers holds (`None` where a side is not a number).
    fn numeric_holds(&mut self, a: &Atom) -> Option<bool> {
        let o = self.numeric_order(a);
        self.last_eval = None;
        Some(match a.rel {
            Rel::Lt => o? == Ordering::Less,
            Rel::Le => o? != Ordering::Greater,
            Rel::Gt => o? == Ordering::Greater,
            Rel::Ge => o? != Ordering::Less,
            _ => o? == Ordering::Equal,
        })
    }

    /// The sign of `lhs - rhs` where it is a number.
    fn numeric_order(&mut self, a: &Atom) -> Option<Ordering> {
        let (l, r) = (self.eval_exact(&a.lhs).ok()?, self.eval_exact(&a.rhs).ok()?);
        let (Value::Scalar(l), Value::Scalar(r)) = (l, r) else {
            return None;
        };
        crate::exact::ex::with_ctx(&self.sec.ctx, || {
            let d: Ex = l - r;
            d.compare(&Ex::zero())
        })
    }

    /// The relations of a combination that are left as assumptions, in the step's own
    /// context: relations between numbers are decided here (a false one makes the combination
    /// unreachable, a true one is no assumption), and relations that contradict each other as
    /// written make it unreachable (`None`).
    fn open_atoms<'c>(&mut self, c: &'c Combination) -> Option<Vec<&'c Atom>> {
        let mut open: Vec<&Atom> = Vec::new();
        for a in &c.atoms {
            match self.numeric_order(a) {
                Some(o) => {
                    let holds = match a.rel {
                        Rel::Lt => o == Ordering::Less,
                        Rel::Le => o != Ordering::Greater,
                        Rel::Gt => o == Ordering::Greater,
                        Rel::Ge => o != Ordering::Less,
                        _ => o == Ordering::Equal,
                    };
                    if !holds {
                        return None;
                    }
                }
                None => {
                    if !open.iter().any(|b| b.text() == a.text()) {
                        open.push(a);
                    }
                }
            }
        }
        self.last_eval = None;
        (!visibly_contradictory(&open)).then_some(open)
    }

    /// Decides one combination under its relations `open` (from [`Checker::open_atoms`]).
    /// Each combination is decided in a copy of the step's context, so that what it adjoins
    /// under its conditions (a square root split where a factor is known non-negative) never
    /// reaches another; `dirty` says that the assumptions in force must be evaluated again in
    /// the step's context before it is used.
    fn decide_combination(
        &mut self,
        c: &Combination,
        open: &[&Atom],
        rel: Rel,
        line: usize,
        dirty: &mut bool,
    ) -> Reached {
        let label = open
            .iter()
            .map(|a| a.text())
            .collect::<Vec<_>>()
            .join(" and ");
        if open.is_empty() {
            if *dirty {
                self.refresh_nonzero();
                self.refresh_order();
                *dirty = false;
            }
            let tr = self.decide_plain(&c.lhs, &c.rhs, rel, line);
            return Reached::Decided(Box::new(tr), label);
        }
        let parent = self.sec.ctx.clone();
        self.sec.ctx = std::rc::Rc::new(parent.child());
        *dirty = true;
        let saved = self.sec.order_src.len();
        for a in open {
            for (expr, strict) in a.orders() {
                self.sec.order_src.push(OrderSrc {
                    expr,
                    strict,
                    line,
                    text: a.text(),
                });
            }
        }
        // A tie `P = Q` (an equation, or `P ≤ Q` beside `P ≥ Q`) whose side is a declared
        // scalar is substituted, so the branch is decided on the tie itself.
        let substs_before = self.env.substs.len();
        let ties = self.tie_substitutions(open, line);
        self.refresh_nonzero();
        self.refresh_order();
        let restore = |me: &mut Self| {
            me.env.substs.truncate(substs_before);
            me.subst_lines.truncate(substs_before);
            me.sec.order_src.truncate(saved);
            me.sec.ctx = parent.clone();
            me.last_eval = None;
        };
        let failed = self
            .sec
            .order_failed
            .iter()
            .find(|(l, _)| *l == line)
            .map(|(_, m)| m.clone());
        if let Some(why) = failed {
            restore(self);
            let mut tr = self.empty_trace(line, rel, &c.lhs, &c.rhs);
            tr.message = Message::text(format!(
                "a condition of the branch where {label} could not be used: "
            ))
            .then(&why);
            tr.diagnostic = Some(self.render(c.lhs.span.to(c.rhs.span), &tr.message));
            return Reached::Decided(Box::new(tr), String::new());
        }
        if self.contradiction_at(line, false).is_some() {
            restore(self);
            return Reached::Never;
        }
        self.last_eval = None;
        let mut tr = self.decide_plain(&c.lhs, &c.rhs, rel, line);
        self.last_eval = None;
        // Sides that differ as polynomials may still agree wherever the branch's conditions
        // hold (`x y ≥ 0, x ≥ 0, y < 0` leaves `x = 0`): certificates of `d ≥ 0` and `d ≤ 0`.
        if rel == Rel::Eq && tr.verdict == Verdict::Error && tr.message == super::decide::NO_WITNESS
        {
            if let Some(how) = self.equal_on_branch(&c.lhs, &c.rhs) {
                tr.verdict = Verdict::Verified;
                tr.message = how.into();
                tr.diagnostic = None;
            }
        }
        if let Some(w) = tr.witness.as_mut() {
            self.complete_witness(w, open, &ties);
        }
        restore(self);
        Reached::Decided(Box::new(tr), label)
    }

    /// Whether the sides are equal wherever the order assumptions in force hold, by
    /// certificates that each component of their difference is both `≥ 0` and `≤ 0`.
    fn equal_on_branch(&mut self, lhs: &Expr, rhs: &Expr) -> Option<String> {
        let l = self.eval_exact(lhs).ok()?;
        let r = self.eval_exact(rhs).ok()?;
        self.last_eval = None;
        let (x, y, _) = super::sides::align(l, r).ok()?;
        let ctx = self.sec.ctx.clone();
        let hyps = self.sec.order.clone();
        let budget = crate::order::sos::Budget::new(super::certify::STEP_WORK);
        for (a, b) in x.iter().zip(&y) {
            let d: Ex = crate::exact::ex::with_ctx(&ctx, || a.clone() - b.clone());
            d.err().is_none().then_some(())?;
            let n = d.num()?.clone();
            if n.is_zero() {
                continue;
            }
            if !ctx.signs_in(&n).is_empty() || ctx.has_fixed(&n) {
                return None;
            }
            for q in [n.clone(), n.neg()] {
                if !super::signs::certify_zero_side(&ctx, &q, &hyps, &budget).ok()? {
                    return None;
                }
            }
        }
        Some("equal wherever the branch's conditions hold: certificates show that the difference is both ≥ 0 and ≤ 0 there".to_string())
    }

    /// The ties among a combination's relations that are substituted: `x = Q` for a declared
    /// scalar `x` not in `Q` (`x ≤ 0 and x ≥ 0` gives `x = 0`), each pushed as a substitution
    /// in force; returns them as `(x, Q)`.
    fn tie_substitutions(&mut self, open: &[&Atom], line: usize) -> Vec<(String, Expr)> {
        // Each non-strict relation as `P ≥ Q`.
        let ge: Vec<(String, String, &Expr, &Expr)> = open
            .iter()
            .filter_map(|a| match a.rel {
                Rel::Ge => Some((to_source(&a.lhs), to_source(&a.rhs), &a.lhs, &a.rhs)),
                Rel::Le => Some((to_source(&a.rhs), to_source(&a.lhs), &a.rhs, &a.lhs)),
                _ => None,
            })
            .collect();
        let mut eqs: Vec<(&Expr, &Expr)> = open
            .iter()
            .filter(|a| a.rel == Rel::Eq)
            .map(|a| (&a.lhs, &a.rhs))
            .collect();
        for (i, (p, q, pe, qe)) in ge.iter().enumerate() {
            if ge[..i].iter().any(|(p2, q2, _, _)| p2 == q && q2 == p) {
                eqs.push((pe, qe));
            }
        }
        let mut out = Vec::new();
        for (p, q) in eqs {
            for (x, v) in [(p, q), (q, p)] {
                let ExprKind::Name(n) = &x.kind else {
                    continue;
                };
                if self.env.decls.get(n) != Some(&crate::lang::ast::DeclKind::Scalar)
                    || self.env.lets.contains_key(n)
                    || out.iter().any(|(m, _): &(String, Expr)| m == n)
                {
                    continue;
                }
                let mut names = Vec::new();
                crate::lang::eval::collect_names(v, &mut names);
                if names.iter().any(|m| m == n) {
                    continue;
                }
                let sub = crate::lang::ast::Subst {
                    target: crate::lang::ast::Ident {
                        name: n.clone(),
                        span: x.span,
                    },
                    value: v.clone(),
                    span: x.span.to(v.span),
                };
                if self.push_subst(&sub, line).is_ok() {
                    out.push((n.clone(), v.clone()));
                    break;
                }
            }
        }
        out
    }

    /// Adds to a witness the coordinates its branch's conditions name (a tie `x = 0` is part
    /// of the witness even where the sides no longer mention `x`).
    fn complete_witness(&self, w: &mut Witness, atoms: &[&Atom], ties: &[(String, Expr)]) {
        let mut names: Vec<String> = Vec::new();
        for a in atoms {
            crate::lang::eval::collect_names(&a.lhs, &mut names);
            crate::lang::eval::collect_names(&a.rhs, &mut names);
        }
        let mut added = false;
        for (n, v) in &w.exact_point.shown {
            let named = names.iter().any(|m| {
                m == n
                    || n.strip_prefix(m.as_str())
                        .is_some_and(|rest| rest.starts_with('_'))
            });
            let tied = ties.iter().any(|(m, _)| m == n);
            if named && !tied && !w.point.iter().any(|(m, _)| m == n) {
                w.point.push((n.clone(), v.clone()));
                added = true;
            }
        }
        // A substituted tie: its value where it is a number or a coordinate of the point.
        for (n, value) in ties {
            if w.point.iter().any(|(m, _)| m == n) {
                continue;
            }
            let shown = match &value.kind {
                ExprKind::Name(m) => w
                    .exact_point
                    .shown
                    .iter()
                    .find(|(k, _)| k == m)
                    .map(|(_, v)| v.clone()),
                _ => {
                    let mut inner = Vec::new();
                    crate::lang::eval::collect_names(value, &mut inner);
                    inner.is_empty().then(|| to_source(value))
                }
            };
            // The whole point (the audit's) holds the tie's value too, not the value the
            // substituted symbol's generator had before the substitution.
            w.exact_point.shown.retain(|(m, _)| m != n);
            if let Some(v) = shown {
                w.exact_point.shown.push((n.clone(), v.clone()));
                w.point.push((n.clone(), v));
                added = true;
            }
        }
        if added {
            let order: Vec<&String> = w.exact_point.shown.iter().map(|(n, _)| n).collect();
            w.point
                .sort_by_key(|(n, _)| order.iter().position(|m| *m == n).unwrap_or(usize::MAX));
            w.math = WitnessMath::of(&w.point, &w.lhs, &w.rhs, &w.residual);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::parse_expr;

    fn cond_of(src: &str) -> Cond {
        let (e, diags) = parse_expr(&format!("if {src} then 1 else 0"));
        assert!(diags.is_empty(), "{diags:?}");
        match e.map(|e| e.kind) {
            Some(ExprKind::If { cond, .. }) => *cond,
            other => panic!("{other:?}"),
        }
    }

    fn texts(d: &Dnf) -> Vec<String> {
        d.iter()
            .map(|c| c.iter().map(Atom::text).collect::<Vec<_>>().join(" and "))
            .collect()
    }

    #[test]
    fn not_is_pushed_inward_and_or_splits() {
        assert_eq!(texts(&dnf(&cond_of("x > 0"), false).unwrap()), ["x ≤ 0"]);
        assert_eq!(
            texts(&dnf(&cond_of("not (x > 0 and y ≤ 1)"), true).unwrap()),
            ["x ≤ 0", "y > 1"]
        );
        assert_eq!(
            texts(&dnf(&cond_of("x ≠ 0"), true).unwrap()),
            ["x < 0", "x > 0"]
        );
        assert_eq!(texts(&dnf(&cond_of("x ≠ 0"), false).unwrap()), ["x = 0"]);
        assert_eq!(
            texts(&dnf(&cond_of("(x < 0 or x > 1) and y = 2"), true).unwrap()),
            ["x < 0 and y = 2", "x > 1 and y = 2"]
        );
        assert_eq!(
            texts(&dnf(&cond_of("0 < x ≤ 1"), false).unwrap()),
            ["0 ≥ x", "x > 1"]
        );
    }

    #[test]
    fn an_equation_is_two_order_assumptions() {
        let d = dnf(&cond_of("x = y"), true).unwrap();
        let orders = d[0][0].orders();
        let shown: Vec<(String, bool)> = orders.iter().map(|(e, s)| (to_source(e), *s)).collect();
        assert_eq!(
            shown,
            [("x - y".to_string(), false), ("y - x".to_string(), false)]
        );
    }

    #[test]
    fn too_many_combinations_are_an_error() {
        let mut src = String::from("x0 > 0");
        for i in 1..8 {
            src.push_str(&format!(" or x{i} > 0"));
        }
        // `not (a or b or …)` is one conjunction; the `or` itself eight.
        assert_eq!(dnf(&cond_of(&src), true).unwrap().len(), 8);
        assert_eq!(dnf(&cond_of(&src), false).unwrap().len(), 1);
        let wide = format!("({src}) and ({src}) and ({src})");
        assert_eq!(
            dnf(&cond_of(&wide), true).map(|d| d.len()),
            Err(SplitError::TooManyCombinations)
        );
    }
}
