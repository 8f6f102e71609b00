//! Substitutions in force: the check of a target, pushing a substitution (of the target's
//! kind, not an equation, one per symbol, no side condition made zero), and the side
//! conditions and order assumptions evaluated again under them.

use super::scope::{overlaps, Checker};
use crate::lang::ast::{DeclKind, Expr, ExprKind, Subst};
use crate::lang::eval::{kind_name, EvalError, Value};

impl Checker<'_> {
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
    fn vanishing_condition(&mut self) -> Option<(String, usize)> {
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

    fn check_target(&self, s: &Subst) -> Result<(), EvalError> {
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
                message: format!("`{n}` is not a declared symbol or part of one; only declared scalars, components and vector parts can be substituted").into(),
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
                message: crate::lang::Message::text("a second substitution: ")
                    .line(other)
                    .and(format!(" already substitutes {same}; assumptions hold together, so one symbol has one substitution (start a new `section:` for another)")),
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
                ).into(),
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
                )
                .into(),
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
                message: crate::lang::Message::text(format!(
                    "the assumptions contradict each other: with this substitution the side condition `{cond} ≠ 0` of "
                ))
                .line(cline)
                .and(" is identically zero"),
                kind: crate::lang::eval::ErrorKind::Arithmetic,
            });
        }
        self.refresh_nonzero();
        Ok(())
    }
}
