//! Inputs for the passes' unit tests, built directly rather than by checking a file: a
//! checker with the declarations of a small source made, that source's statements parsed,
//! and a statement's context prepared as the statement machine prepares it.

use super::scope::Checker;
use super::sides::{align, Sides};
use crate::lang::ast::{ChainItem, Expr, File, Rel, Stmt, StmtKind};
use crate::lang::eval::Value;
use std::rc::Rc;

/// `src` parsed; it must parse without errors.
pub(super) fn parse(src: &str) -> File {
    let (file, diags) = crate::lang::parse(src);
    assert!(diags.is_empty(), "{src}: {diags:?}");
    file
}

/// A checker of `src` with the declarations of `file` made, and nothing else.
pub(super) fn declared<'a>(src: &'a str, file: &File) -> Checker<'a> {
    let mut ck = Checker::new("unit.proof", src);
    for st in &file.stmts {
        if let StmtKind::Decl(d) = &st.kind {
            for n in &d.names {
                ck.env.declare(&n.name, d.kind);
            }
        }
    }
    ck
}

/// Prepares the context of `st` as the statement machine does before it checks a statement:
/// the statement's angle bases, a fresh child of the section's context, and the side
/// conditions and order assumptions in force evaluated in it.
pub(super) fn enter(ck: &mut Checker<'_>, st: &Stmt) {
    ck.dens = ck.dens_for(st);
    ck.sec.ctx = Rc::new(ck.sec.base.child());
    ck.sec.ctx.reset_work();
    ck.refresh_nonzero();
}

/// A claim's first step: its statement, its first expression, the relation, the step's
/// expression and the step's line.
pub(super) struct FirstStep<'f> {
    pub(super) st: &'f Stmt,
    pub(super) lhs: &'f Expr,
    pub(super) rel: Rel,
    pub(super) rhs: &'f Expr,
    pub(super) line: usize,
}

/// The first step of the `k`-th claim of `file`.
pub(super) fn claim(file: &File, k: usize) -> FirstStep<'_> {
    let (st, c) = file
        .stmts
        .iter()
        .filter_map(|st| match &st.kind {
            StmtKind::Claim(c) => Some((st, c)),
            _ => None,
        })
        .nth(k)
        .unwrap_or_else(|| panic!("no claim {k}"));
    let step = c
        .items
        .iter()
        .find_map(|i| match i {
            ChainItem::Step(s) => Some(s),
            _ => None,
        })
        .expect("a claim has a step");
    FirstStep {
        st,
        lhs: &c.first,
        rel: step.rel,
        rhs: &step.expr,
        line: step.line,
    }
}

/// The two sides of a step evaluated exactly in the current statement's context and flattened.
pub(super) fn sides(ck: &mut Checker<'_>, lhs: &Expr, rhs: &Expr) -> Sides {
    let (Ok(a), Ok(b)) = (ck.eval_exact(lhs), ck.eval_exact(rhs)) else {
        panic!("the sides evaluate");
    };
    assert!(!matches!(a, Value::Branches(_)) && !matches!(b, Value::Branches(_)));
    let (lhs, rhs, shape) = align(a, b).expect("the sides have one kind");
    Sides { lhs, rhs, shape }
}
