//! The vocabulary of hints: counting and rewriting the nodes of an expression that match,
//! a copy without positions, and whether a rewritten step holds. Both the slips
//! (`hints.rs`) and the convention detector (`convention.rs`) use it.

use super::scope::{Checker, Kept};
use super::sides::{align, Outcome, Sides};
use crate::exact::ex::Ex;
use crate::exact::point::Point;
use crate::lang::ast::{Expr, ExprKind, Rel};
use crate::lang::domain::F64Domain;
use crate::lang::eval::{Evaluator, Value};

/// The relative difference of two `f64` components above which the screen of [`Evaluated`]
/// takes them for different numbers: far above the rounding of an evaluation at a point of
/// moderate size (about 1e-15), so that a rewritten step that holds is not rejected.
const SCREEN_TOLERANCE: f64 = 1e-6;

pub(super) fn holds(ck: &mut Checker<'_>, l: &Expr, r: &Expr) -> bool {
    holds_in(ck, l, r, &mut Evaluated::default())
}

/// The sides [`holds_in`] has evaluated in one statement's context, each with the number of
/// substitutions in force and of generators before it was evaluated: a side asked for again is
/// not evaluated again when that would give the same value, as the chain's left side is reused
/// in `decide.rs` (the same substitutions, and no generator but free symbols created since).
///
/// With a witness point of the refuted step ([`Evaluated::with_witness`]), the sides are also
/// evaluated there in `f64` first: every assumption in force holds at the witness, so a
/// rewritten step that holds has sides equal there, and one whose sides clearly differ there
/// (every component finite, every symbol valued, a difference above [`SCREEN_TOLERANCE`]
/// relative) is rejected without its exact decision. The screen only spares work: a step it
/// lets through is decided exactly, and it never accepts one.
#[derive(Default)]
pub(super) struct Evaluated {
    kept: Vec<Kept>,
    screen: Option<Screen>,
}

/// The `f64` domain at a witness point, and the sides evaluated there so far (`None` where a
/// side does not evaluate, reads a symbol without a value at the point, or is not numbers).
struct Screen {
    dom: F64Domain,
    sides: Vec<(Expr, Option<Value<f64>>)>,
}

impl Evaluated {
    /// A memo that starts with the value the statement machine keeps for the chain
    /// (`Checker::last_eval`, the last step's right side), under the same rule of reuse.
    pub(super) fn with_last(ck: &Checker<'_>) -> Evaluated {
        Evaluated {
            kept: ck.last_eval.iter().cloned().collect(),
            screen: None,
        }
    }

    /// [`Evaluated::with_last`], screened at the witness point `pt` of the refuted step.
    pub(super) fn with_witness(ck: &Checker<'_>, pt: &Point) -> Evaluated {
        let mut dom = F64Domain::at(&ck.sec.ctx, pt);
        dom.dens = ck.dens.clone();
        Evaluated {
            screen: Some(Screen {
                dom,
                sides: Vec::new(),
            }),
            ..Evaluated::with_last(ck)
        }
    }
}

fn eval_side(ck: &mut Checker<'_>, e: &Expr, memo: &mut Evaluated) -> Option<Value<Ex>> {
    if let Some(k) = memo.kept.iter().find(|k| ck.still_valid(k, e)) {
        return Some(k.value.clone());
    }
    let k = ck.eval_kept(e).ok()?;
    let v = k.value.clone();
    memo.kept.push(k);
    Some(v)
}

impl Screen {
    fn side(&mut self, ck: &Checker<'_>, e: &Expr) -> Option<Value<f64>> {
        if let Some((_, v)) = self.sides.iter().find(|(x, _)| x == e) {
            return v.clone();
        }
        let mut dom = self.dom.clone();
        let v = Evaluator::new(&ck.env, &mut dom)
            .eval(e)
            .ok()
            .filter(|_| !dom.read_a_missing_value())
            .filter(|v| !matches!(v, Value::Angle(_) | Value::Angles(_) | Value::Branches(_)));
        self.sides.push((e.clone(), v.clone()));
        v
    }

    /// Whether the sides clearly differ at the point.
    fn differ(&mut self, ck: &Checker<'_>, l: &Expr, r: &Expr) -> bool {
        let (Some(a), Some(b)) = (self.side(ck, l), self.side(ck, r)) else {
            return false;
        };
        let Ok((x, y, _)) = align(a, b) else {
            return false;
        };
        x.iter().chain(&y).all(|v| v.is_finite())
            && x.iter()
                .zip(&y)
                .any(|(a, b)| (a - b).abs() > SCREEN_TOLERANCE * (1.0 + a.abs().max(b.abs())))
    }
}

/// [`holds`], with the sides evaluated so far in `memo`.
pub(super) fn holds_in(ck: &mut Checker<'_>, l: &Expr, r: &Expr, memo: &mut Evaluated) -> bool {
    if let Some(s) = memo.screen.as_mut() {
        if s.differ(ck, l, r) {
            return false;
        }
    }
    let a = eval_side(ck, l, memo);
    let b = eval_side(ck, r, memo);
    let (Some(a), Some(b)) = (a, b) else {
        return false;
    };
    if matches!(a, Value::Branches(_)) || matches!(b, Value::Branches(_)) {
        return false;
    }
    let Ok((x, y, shape)) = align(a, b) else {
        return false;
    };
    if x.iter().chain(y.iter()).any(|v| v.err().is_some()) {
        return false;
    }
    matches!(
        ck.compare(
            &Sides {
                lhs: x,
                rhs: y,
                shape
            },
            Rel::Eq
        ),
        Ok(Outcome::Holds)
    )
}

pub(super) fn count(e: &Expr, pred: &dyn Fn(&Expr) -> bool) -> usize {
    let mut n = usize::from(pred(e));
    crate::lang::eval::for_each_child(e, &mut |c| n += count(c, pred));
    n
}

/// A copy of `e` with the `k`-th node (in preorder) that satisfies `pred` replaced by `f(node)`.
pub(super) fn rewrite_nth(
    e: &Expr,
    k: usize,
    pred: &dyn Fn(&Expr) -> bool,
    f: &mut dyn FnMut(&Expr) -> Expr,
) -> Expr {
    let mut seen = 0usize;
    rewrite(e, k, &mut seen, pred, f)
}

fn rewrite(
    e: &Expr,
    k: usize,
    seen: &mut usize,
    pred: &dyn Fn(&Expr) -> bool,
    f: &mut dyn FnMut(&Expr) -> Expr,
) -> Expr {
    if pred(e) {
        if *seen == k {
            *seen += 1;
            return f(e);
        }
        *seen += 1;
    }
    let kind = map_children(e, &mut |x| rewrite(x, k, seen, pred, f));
    // The author's parentheses stay: the handouts typeset the rewritten step.
    Expr {
        kind,
        span: e.span,
        grouped: e.grouped,
    }
}

/// A copy of `e` with no position (every span zero), as a hint names it: two hints that name
/// the same expression at two places are the same hint.
pub(super) fn placeless(e: &Expr) -> Expr {
    Expr {
        kind: map_children(e, &mut placeless),
        span: crate::lang::Span::point(0),
        grouped: e.grouped,
    }
}

/// The kind of `e` with each child `c` replaced by `go(c)`, children in preorder.
pub(super) fn map_children(e: &Expr, go: &mut dyn FnMut(&Expr) -> Expr) -> ExprKind {
    let mut go = |x: &Expr| Box::new(go(x));
    match &e.kind {
        ExprKind::Neg(x) => ExprKind::Neg(go(x)),
        ExprKind::Conj(x) => ExprKind::Conj(go(x)),
        ExprKind::Transpose(x) => ExprKind::Transpose(go(x)),
        ExprKind::Degrees(x) => ExprKind::Degrees(go(x)),
        ExprKind::Pow { base, exp } => ExprKind::Pow {
            base: go(base),
            exp: *exp,
        },
        ExprKind::Norm { arg, style } => ExprKind::Norm {
            arg: go(arg),
            style: *style,
        },
        ExprKind::Binary { op, lhs, rhs } => {
            let l = go(lhs);
            let r = go(rhs);
            ExprKind::Binary {
                op: *op,
                lhs: l,
                rhs: r,
            }
        }
        ExprKind::Index { base, indices } => {
            let b = go(base);
            ExprKind::Index {
                base: b,
                indices: indices.iter().map(|i| *go(i)).collect(),
            }
        }
        ExprKind::Call { func, args } => ExprKind::Call {
            func: *func,
            args: args.iter().map(|a| *go(a)).collect(),
        },
        ExprKind::Quat(parts) => {
            let [a, b, c, d] = &**parts;
            ExprKind::Quat(Box::new([*go(a), *go(b), *go(c), *go(d)]))
        }
        ExprKind::QuatParts { vector, scalar } => {
            let v = go(vector);
            let s = go(scalar);
            ExprKind::QuatParts {
                vector: v,
                scalar: s,
            }
        }
        ExprKind::Vector(items) => ExprKind::Vector(items.iter().map(|i| *go(i)).collect()),
        ExprKind::Matrix(rows) => ExprKind::Matrix(
            rows.iter()
                .map(|r| r.iter().map(|i| *go(i)).collect())
                .collect(),
        ),
        other => other.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::{count, placeless, rewrite_nth};
    use crate::lang::ast::{Expr, ExprKind};

    fn expr(src: &str) -> Expr {
        crate::lang::parse_expr(src).0.expect("an expression")
    }

    fn is_a(e: &Expr) -> bool {
        matches!(&e.kind, ExprKind::Name(n) if n == "a")
    }

    #[test]
    fn the_kth_match_in_preorder_is_rewritten_and_no_other() {
        let e = expr("a + b a + a^2");
        assert_eq!(count(&e, &is_a), 3);
        let b = |x: &Expr| Expr::new(ExprKind::Name("c".into()), x.span);
        let r = rewrite_nth(&e, 1, &is_a, &mut b.clone());
        assert_eq!(crate::lang::to_source(&r), "a + b c + a²");
        assert_eq!(count(&r, &is_a), 2);
        // Past the last match nothing changes.
        let r = rewrite_nth(&e, 3, &is_a, &mut b.clone());
        assert_eq!(placeless(&r), placeless(&e));
    }

    #[test]
    fn a_placeless_copy_forgets_only_positions() {
        let (x, y) = (expr("p q*"), expr("   p   q*"));
        assert_ne!(x, y);
        assert_eq!(placeless(&x), placeless(&y));
        assert_ne!(placeless(&x), placeless(&expr("q p*")));
    }
}
