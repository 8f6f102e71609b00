//! Piecewise values: `if C then A else B` and the builtins defined by cases, `sign`,
//! `copysign`, `abs`, `min`, `max`, `argmax` and `clamp`.
//!
//! Each piecewise builtin is, by definition, an `if` chain over its arguments ([`expand`]): the
//! checker splits a step on those chains, branch by branch (`check/branches.rs`). The evaluator
//! itself takes a branch only where its condition is decided by the values (numbers, a rational
//! point, `f64`); a condition that depends on free symbols is an error that says the step
//! decides it.

use super::{err, Domain, ErrorKind, EvalError, Evaluator, Value};
use crate::lang::ast::{Cond, CondKind, Expr, ExprKind, Func, Rel};
use crate::lang::diag::Span;
use crate::lang::print::cond_to_source;
use crate::scalar::Scalar;
use num_rational::BigRational;
use std::cmp::Ordering;

/// Whether `f` is defined by cases ([`expand`] gives its `if` chain).
pub fn is_piecewise(f: Func) -> bool {
    matches!(
        f,
        Func::Sign
            | Func::Copysign
            | Func::Abs
            | Func::Min
            | Func::Max
            | Func::Argmax
            | Func::Clamp
    )
}

/// Whether `e` contains an `if` or a call of a piecewise builtin.
pub fn has_piecewise(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::If { .. } => true,
        ExprKind::Call { func, .. } if is_piecewise(*func) => true,
        _ => {
            let mut found = false;
            crate::lang::ast::for_each_child(e, &mut |c| found = found || has_piecewise(c));
            found
        }
    }
}

fn num(n: i64, span: Span) -> Expr {
    let e = Expr::new(
        ExprKind::Number(BigRational::from_integer(n.abs().into())),
        span,
    );
    if n < 0 {
        Expr::new(ExprKind::Neg(Box::new(e)), span)
    } else {
        e
    }
}

fn rel(rel: Rel, lhs: &Expr, rhs: Expr, span: Span) -> Cond {
    Cond {
        kind: CondKind::Rel {
            rel,
            lhs: lhs.clone(),
            rhs,
        },
        span,
    }
}

fn all(conds: Vec<Cond>) -> Option<Cond> {
    conds.into_iter().reduce(|a, b| {
        let span = a.span.to(b.span);
        Cond {
            kind: CondKind::And(Box::new(a), Box::new(b)),
            span,
        }
    })
}

fn if_expr(cond: Cond, then: Expr, els: Expr, span: Span) -> Expr {
    Expr::new(
        ExprKind::If {
            cond: Box::new(cond),
            then: Box::new(then),
            els: Box::new(els),
        },
        span,
    )
}

/// The `if` chain that defines a piecewise builtin applied to `args` (`None` for any other
/// builtin, or a wrong number of arguments):
///
/// - `sign(x)` is `if x > 0 then 1 else if x < 0 then -1 else 0`;
/// - `abs(x)` is `if x ≥ 0 then x else -x`;
/// - `copysign(a, b)` is `if b ≥ 0 then abs(a) else -abs(a)`;
/// - `min(a, b, …)` is `if a ≤ b and a ≤ … then a else min(b, …)`, `max` with `≥`;
/// - `argmax(a, b, …)` is `if a ≥ b and a ≥ … then 0 else 1 + argmax(b, …)` (the first index
///   on ties), written with the indices as numbers;
/// - `clamp(x, lo, hi)` is `if lo ≤ x and x ≤ hi then x else if x < lo and lo ≤ hi then lo else
///   hi`, which is `min(max(x, lo), hi)` case by case, so `hi` wherever `lo > hi`.
///
/// The synthesised nodes carry the call's span.
pub fn expand(f: Func, args: &[Expr], span: Span) -> Option<Expr> {
    let zero = || num(0, span);
    match (f, args) {
        (Func::Sign, [x]) => Some(if_expr(
            rel(Rel::Gt, x, zero(), span),
            num(1, span),
            if_expr(rel(Rel::Lt, x, zero(), span), num(-1, span), zero(), span),
            span,
        )),
        (Func::Abs, [x]) => Some(if_expr(
            rel(Rel::Ge, x, zero(), span),
            x.clone(),
            Expr::new(ExprKind::Neg(Box::new(x.clone())), span),
            span,
        )),
        (Func::Copysign, [a, b]) => {
            let abs = Expr::new(
                ExprKind::Call {
                    func: Func::Abs,
                    args: vec![a.clone()],
                },
                span,
            );
            Some(if_expr(
                rel(Rel::Ge, b, zero(), span),
                abs.clone(),
                Expr::new(ExprKind::Neg(Box::new(abs)), span),
                span,
            ))
        }
        (Func::Min | Func::Max | Func::Argmax, [_, ..]) => {
            let op = if f == Func::Min { Rel::Le } else { Rel::Ge };
            // From the last argument back: the chain's tail first.
            let n = args.len();
            let last = if f == Func::Argmax {
                num(n as i64 - 1, span)
            } else {
                args[n - 1].clone()
            };
            let mut out = last;
            for i in (0..n - 1).rev() {
                let a = &args[i];
                let conds: Vec<Cond> = args[i + 1..]
                    .iter()
                    .map(|b| rel(op, a, b.clone(), span))
                    .collect();
                let value = if f == Func::Argmax {
                    num(i as i64, span)
                } else {
                    a.clone()
                };
                out = if_expr(all(conds)?, value, out, span);
            }
            Some(out)
        }
        (Func::Clamp, [x, lo, hi]) => {
            let both = |a: Cond, b: Cond| all(vec![a, b]);
            let inside = both(
                rel(Rel::Le, lo, x.clone(), span),
                rel(Rel::Le, x, hi.clone(), span),
            )?;
            let below = both(
                rel(Rel::Lt, x, lo.clone(), span),
                rel(Rel::Le, lo, hi.clone(), span),
            )?;
            Some(if_expr(
                inside,
                x.clone(),
                if_expr(below, lo.clone(), hi.clone(), span),
                span,
            ))
        }
        _ => None,
    }
}

/// The order of two scalars where their values decide it.
fn order<S: Scalar>(a: &S, b: &S) -> Option<Ordering> {
    a.compare(b)
}

/// Whether `a REL b` holds, where the values decide it.
fn rel_holds<S: Scalar>(r: Rel, a: &S, b: &S) -> Option<bool> {
    let o = order(a, b)?;
    Some(match r {
        Rel::Lt => o == Ordering::Less,
        Rel::Le => o != Ordering::Greater,
        Rel::Gt => o == Ordering::Greater,
        Rel::Ge => o != Ordering::Less,
        Rel::Eq => o == Ordering::Equal,
        Rel::Ne | Rel::Sim => o != Ordering::Equal,
    })
}

/// The value of a piecewise builtin at scalar arguments whose order is decided (numbers, a
/// point); `None` where a comparison is not.
pub(super) fn piecewise_value<S: Scalar>(f: Func, xs: &[S]) -> Option<S> {
    let zero = S::zero();
    match (f, xs) {
        (Func::Sign, [x]) => Some(S::from_int(match order(x, &zero)? {
            Ordering::Greater => 1,
            Ordering::Less => -1,
            Ordering::Equal => 0,
        })),
        (Func::Abs, [x]) => Some(if rel_holds(Rel::Ge, x, &zero)? {
            x.clone()
        } else {
            -x.clone()
        }),
        (Func::Copysign, [a, b]) => {
            let abs = piecewise_value(Func::Abs, std::slice::from_ref(a))?;
            Some(if rel_holds(Rel::Ge, b, &zero)? {
                abs
            } else {
                -abs
            })
        }
        (Func::Min | Func::Max | Func::Argmax, [first, rest @ ..]) => {
            let better = if f == Func::Min { Rel::Lt } else { Rel::Gt };
            let (mut best, mut at) = (first.clone(), 0usize);
            for (i, x) in rest.iter().enumerate() {
                // Strictly better replaces: the first of equal values stays (argmax's rule).
                if rel_holds(better, x, &best)? {
                    best = x.clone();
                    at = i + 1;
                }
            }
            if f == Func::Argmax {
                i64::try_from(at).ok().map(S::from_int)
            } else {
                Some(best)
            }
        }
        (Func::Clamp, [x, lo, hi]) => {
            let at_least_lo = piecewise_value(Func::Max, &[x.clone(), lo.clone()])?;
            piecewise_value(Func::Min, &[at_least_lo, hi.clone()])
        }
        _ => None,
    }
}

/// The message of a piecewise value whose branch the values here do not decide.
pub(super) fn undecided(what: &str) -> String {
    format!("{what} depends on the values of the free symbols here; a step decides it branch by branch (each branch under its condition as an order assumption), but a `let` value, `show` or a claim's first expression on its own takes one branch only where the values decide it")
}

impl<D: Domain> Evaluator<'_, D> {
    /// `if C then A else B`: the branch whose condition the values decide.
    pub(super) fn eval_if(
        &mut self,
        cond: &Cond,
        then: &Expr,
        els: &Expr,
    ) -> Result<Value<D::S>, EvalError> {
        match self.holds(cond)? {
            Some(true) => self.eval(then),
            Some(false) => self.eval(els),
            None => Err(err(
                cond.span,
                ErrorKind::SideCondition,
                undecided(&format!("the condition `{}`", cond_to_source(cond))),
            )),
        }
    }

    /// Whether a condition holds, where the values decide it (`None` where they do not).
    fn holds(&mut self, c: &Cond) -> Result<Option<bool>, EvalError> {
        Ok(match &c.kind {
            CondKind::Rel { rel, lhs, rhs } => {
                let a = self.eval(lhs)?;
                let a = self.as_scalar(a, lhs.span, "a side of a condition")?;
                let b = self.eval(rhs)?;
                let b = self.as_scalar(b, rhs.span, "a side of a condition")?;
                if *rel == Rel::Sim {
                    return Err(err(
                        c.span,
                        ErrorKind::Type,
                        "`~` is not a condition: a condition compares real numbers",
                    ));
                }
                rel_holds(*rel, &a, &b)
            }
            CondKind::Not(a) => self.holds(a)?.map(|x| !x),
            CondKind::And(a, b) => match self.holds(a)? {
                Some(false) => Some(false),
                Some(true) => self.holds(b)?,
                None => match self.holds(b)? {
                    Some(false) => Some(false),
                    _ => None,
                },
            },
            CondKind::Or(a, b) => match self.holds(a)? {
                Some(true) => Some(true),
                Some(false) => self.holds(b)?,
                None => match self.holds(b)? {
                    Some(true) => Some(true),
                    _ => None,
                },
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::{parse_expr, to_source};

    fn call(src: &str) -> (Func, Vec<Expr>, Span) {
        let (e, diags) = parse_expr(src);
        assert!(diags.is_empty(), "{diags:?}");
        match e.map(|e| (e.kind, e.span)) {
            Some((ExprKind::Call { func, args }, span)) => (func, args, span),
            other => panic!("{other:?}"),
        }
    }

    fn expanded(src: &str) -> String {
        let (f, args, span) = call(src);
        to_source(&expand(f, &args, span).expect("piecewise"))
    }

    #[test]
    fn each_piecewise_builtin_is_its_if_chain() {
        assert_eq!(
            expanded("sign(x)"),
            "if x > 0 then 1 else if x < 0 then -1 else 0"
        );
        assert_eq!(expanded("abs(x)"), "if x ≥ 0 then x else -x");
        assert_eq!(
            expanded("copysign(a, b)"),
            "if b ≥ 0 then abs(a) else -abs(a)"
        );
        assert_eq!(expanded("min(a)"), "a");
        assert_eq!(
            expanded("max(a, b, c)"),
            "if a ≥ b and a ≥ c then a else if b ≥ c then b else c"
        );
        assert_eq!(
            expanded("argmax(a, b, c)"),
            "if a ≥ b and a ≥ c then 0 else if b ≥ c then 1 else 2"
        );
        assert_eq!(
            expanded("clamp(x, a, b)"),
            "if a ≤ x and x ≤ b then x else if x < a and a ≤ b then a else b"
        );
        assert!(expand(Func::Sin, &call("sin(x)").1, Span::point(0)).is_none());
        assert!(is_piecewise(Func::Argmax) && !is_piecewise(Func::Sqrt));
    }

    #[test]
    fn the_values_at_numbers_follow_the_definitions_ties_included() {
        let v = |f: Func, xs: &[f64]| piecewise_value(f, xs);
        assert_eq!(v(Func::Sign, &[0.0]), Some(0.0));
        assert_eq!(v(Func::Sign, &[-2.5]), Some(-1.0));
        assert_eq!(v(Func::Abs, &[-2.5]), Some(2.5));
        assert_eq!(v(Func::Copysign, &[-3.0, 0.0]), Some(3.0));
        assert_eq!(v(Func::Copysign, &[3.0, -1.0]), Some(-3.0));
        assert_eq!(v(Func::Min, &[3.0, 1.0, 2.0]), Some(1.0));
        assert_eq!(v(Func::Max, &[1.0, 3.0, 3.0]), Some(3.0));
        // numpy's rule: the first of equal largest values.
        assert_eq!(v(Func::Argmax, &[1.0, 3.0, 3.0]), Some(1.0));
        assert_eq!(v(Func::Argmax, &[2.0, 2.0]), Some(0.0));
        assert_eq!(v(Func::Clamp, &[2.0, -1.0, 1.0]), Some(1.0));
        assert_eq!(v(Func::Clamp, &[-2.0, -1.0, 1.0]), Some(-1.0));
        assert_eq!(v(Func::Clamp, &[0.5, -1.0, 1.0]), Some(0.5));
        // `min(max(x, lo), hi)` where the bounds are the wrong way round: `hi`.
        assert_eq!(v(Func::Clamp, &[0.0, 1.0, -1.0]), Some(-1.0));
        assert_eq!(v(Func::Clamp, &[5.0, 1.0, -1.0]), Some(-1.0));
        // An undecided comparison (NaN) decides nothing.
        assert_eq!(v(Func::Sign, &[f64::NAN]), None);
        assert_eq!(v(Func::Max, &[1.0, f64::NAN]), None);
        assert_eq!(v(Func::Clamp, &[f64::NAN, -1.0, 1.0]), None);
    }

    #[test]
    fn conditions_parse_with_not_tightest_and_or_loosest_and_print_back() {
        for (src, want) in [
            (
                "if x > 0 and not y = 1 or x < -1 then 1 else 0",
                "(if (or (and (> x 0) (not (= y 1))) (< x (neg 1))) 1 0)",
            ),
            (
                "if (x + 1) > 0 and (x > 0 or x < -5) then 1 else 2",
                "(if (and (> (+ x 1) 0) (or (> x 0) (< x (neg 5)))) 1 2)",
            ),
            (
                "if 0 < x ≤ 1 then x else if x ≠ 2 then 0 else 1",
                "(if (and (< 0 x) (≤ x 1)) x (if (≠ x 2) 0 1))",
            ),
            ("if x > 0 then 1 else x + 1", "(if (> x 0) 1 (+ x 1))"),
        ] {
            let (e, diags) = parse_expr(src);
            assert!(diags.is_empty(), "{src}: {diags:?}");
            let e = e.expect("parsed");
            assert_eq!(e.to_string(), want, "{src}");
            // The source printer reads back as the same tree.
            let printed = to_source(&e);
            let (again, _) = parse_expr(&printed);
            assert_eq!(
                again.map(|a| a.to_string()),
                Some(want.to_string()),
                "{printed}"
            );
        }
        // Inside a larger expression an `if` is parenthesised.
        let (e, _) = parse_expr("2 (if x > 0 then x else 0) + 1");
        assert_eq!(
            e.map(|e| to_source(&e)),
            Some("2 (if x > 0 then x else 0) + 1".to_string())
        );
    }

    #[test]
    fn a_wrong_if_is_a_syntax_error_that_says_what_is_missing() {
        for (src, want) in [
            ("if x > 0 then 1", "expected `else` after the `then` branch"),
            (
                "if x > 0 else 1",
                "expected `then` after the condition of `if`",
            ),
            ("if x then 1 else 0", "expected a relation"),
            ("if x ~ 1 then 1 else 0", "`~` is not a condition"),
        ] {
            let (_, diags) = parse_expr(src);
            let m = diags.first().map(|d| d.message.clone()).unwrap_or_default();
            assert!(m.starts_with(want), "{src}: {m}");
        }
    }
}
