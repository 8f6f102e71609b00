//! User functions in the checker: a definition `let f(x, y) = …` is checked and kept (it is
//! evaluated only where it is called), and every statement's calls are expanded with the
//! functions in force before it is checked (`lang::user_fn`).

use super::scope::Checker;
use super::trace::Statement;
use crate::lang::ast::{Assume, ChainItem, Expr, FigureArg, Ident, Let, Stmt, StmtKind};
use crate::lang::eval::Env;
use crate::lang::eval::{ErrorKind, EvalError};
use crate::lang::user_fn::{check_definition, expand_calls, has_call, UserFn};

impl Checker<'_> {
    /// `st` with the calls of every expression expanded with the functions in force; `None`
    /// when it calls none.
    pub(super) fn expand_stmt(&self, st: &Stmt) -> Option<Stmt> {
        expand_stmt(&self.env, st)
    }
}

fn expand_stmt(env: &Env, st: &Stmt) -> Option<Stmt> {
    if env.fns.is_empty() || !Checker::stmt_exprs(st).into_iter().any(has_call) {
        return None;
    }
    let x = |e: &Expr| expand_calls(env, e);
    let mut out = st.clone();
    match &mut out.kind {
        StmtKind::Let(l) => l.value = x(&l.value),
        StmtKind::Assume(a) => match a {
            Assume::Subst(s) => s.value = x(&s.value),
            Assume::Unit { arg } => *arg = x(arg),
            Assume::Order { expr, .. } | Assume::NonZero { expr } => *expr = x(expr),
            Assume::Range { lo, hi, .. } => {
                lo.value = x(&lo.value);
                hi.value = x(&hi.value);
            }
        },
        StmtKind::Claim(c) => {
            c.first = x(&c.first);
            for it in &mut c.items {
                match it {
                    ChainItem::Step(s) => s.expr = x(&s.expr),
                    ChainItem::With(w) => w.substs.iter_mut().for_each(|s| s.value = x(&s.value)),
                    ChainItem::Invalid { .. } => {}
                }
            }
        }
        StmtKind::Show(e) => *e = x(e),
        StmtKind::Figure(f) => {
            for a in &mut f.args {
                match a {
                    FigureArg::Expr(e) => *e = x(e),
                    FigureArg::Range(r) => {
                        r.from = x(&r.from);
                        r.to = x(&r.to);
                    }
                    FigureArg::Str(..) => {}
                }
            }
        }
        StmtKind::Meta(_) | StmtKind::Decl(_) => {}
    }
    Some(out)
}

impl Checker<'_> {
    /// `let f(x, y) = body` on line `line`: checked against the definitions before it
    /// (parameters, recursion, names defined before it, an assumption in force that uses the
    /// name), then kept; the `let`s that call functions are expanded again, since a call means
    /// the function in force.
    pub(super) fn define_fn(&mut self, line: usize, l: &Let, params: &[Ident], text: String) {
        let name = l.name.name.clone();
        let fail = |me: &mut Self, span, message: crate::lang::Message| {
            let e = EvalError {
                span,
                message,
                kind: ErrorKind::Type,
            };
            me.error_item(line, Statement::Let, &e, text.clone());
            me.env.fns.remove(&name);
            me.fail_name(&name, line, "let", false);
        };
        if let Some(other) = self.assumption_using(&name) {
            let message = crate::lang::Message::text(format!("`{name}` is used by the assumption of "))
                .line(other)
                .and(", which is in force: redefining it on ")
                .line(line)
                .and(" would change what that assumption says; use a new name (or start a new `section:`)");
            fail(self, l.name.span, message);
            return;
        }
        if let Err((span, message)) = check_definition(&self.env, &l.name, params, &l.value) {
            fail(self, span, message.into());
            return;
        }
        self.env.lets.remove(&name);
        self.env.fns.insert(
            name.clone(),
            UserFn {
                params: params.to_vec(),
                body: l.value.clone(),
                line,
            },
        );
        self.failed.retain(|f| f.name != name);
        let env = self.env.clone();
        for v in self.env.lets.values_mut() {
            if has_call(v) {
                *v = expand_calls(&env, v);
            }
        }
    }
}
