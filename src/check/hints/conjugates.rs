//! The slips of sandwiches `q p q*`: the conjugate missing (`q p q` for `q p q*` or `q* p q`)
//! or on the wrong side (`q* p q` for `q p q*`), found by the factors of the products as written.

use super::{factors, wrap, Rewrite, Variant};
use crate::check::rewrite::{count, placeless, rewrite_nth};
use crate::check::trace::HintKind;
use crate::lang::ast::{BinOp, Expr, ExprKind, Func};

/// Whether `a` is `b*`, `b⁻¹` or `inverse(b)` (as written).
fn is_conj_of(a: &Expr, b: &Expr) -> bool {
    let same = |x: &Expr| crate::lang::to_source(x) == crate::lang::to_source(b);
    match &a.kind {
        ExprKind::Conj(x) => same(x),
        ExprKind::Pow { base, exp } => *exp == -1 && same(base),
        ExprKind::Call {
            func: Func::Inverse,
            args,
        } => args.len() == 1 && args.first().is_some_and(same),
        _ => false,
    }
}

/// Whether `e` is written as a conjugate or an inverse (`q*`, `q⁻¹`, `inverse(q)`).
fn is_conj_like(e: &Expr) -> bool {
    matches!(
        &e.kind,
        ExprKind::Conj(_)
            | ExprKind::Pow { exp: -1, .. }
            | ExprKind::Call {
                func: Func::Inverse,
                ..
            }
    )
}

/// A product of at least three factors from `fs`, left to right, at the place of `like`.
fn product_of(fs: Vec<Expr>, like: &Expr) -> Option<Expr> {
    let mut it = fs.into_iter();
    let mut acc = it.next()?;
    for f in it {
        acc = wrap(
            ExprKind::Binary {
                op: BinOp::Mul,
                lhs: Box::new(acc),
                rhs: Box::new(f),
            },
            like,
        );
    }
    Some(Expr {
        kind: acc.kind,
        span: like.span,
        grouped: like.grouped,
    })
}

/// A product `q … q` whose ends are the same factor, written plainly (no conjugate, no
/// inverse): a sandwich with its conjugate missing.
fn bare_sandwich(e: &Expr) -> bool {
    if !matches!(e.kind, ExprKind::Binary { op: BinOp::Mul, .. }) {
        return false;
    }
    let mut fs = Vec::new();
    factors(e, &mut fs);
    match (fs.first(), fs.last()) {
        (Some(a), Some(b)) if fs.len() >= 3 => {
            !is_conj_like(a)
                && !matches!(a.kind, ExprKind::Number(_))
                && crate::lang::to_source(a) == crate::lang::to_source(b)
        }
        _ => false,
    }
}

/// The conjugate missing from a sandwich: `q p q` for `q p q*` (the rotation), and for
/// `q* p q` (the inverse rotation), on either side, the right side first.
pub(super) fn missing_conjugate(lhs: &Expr, rhs: &Expr) -> Vec<Rewrite> {
    let mut out = Vec::new();
    for (side, on_left) in [(rhs, false), (lhs, true)] {
        let n = count(side, &bare_sandwich);
        for k in 0..n.min(4) {
            for inverse in [false, true] {
                let mut desc = None;
                let e = rewrite_nth(side, k, &bare_sandwich, &mut |e| {
                    let mut fs = Vec::new();
                    factors(e, &mut fs);
                    let mut fs: Vec<Expr> = fs.into_iter().cloned().collect();
                    let at = if inverse { 0 } else { fs.len() - 1 };
                    if let Some(f) = fs.get_mut(at) {
                        *f = wrap(ExprKind::Conj(Box::new(f.clone())), f);
                    }
                    let Some(meant) = product_of(fs, e) else {
                        return e.clone();
                    };
                    desc = Some(HintKind::MissingConjugate {
                        written: placeless(e),
                        meant: placeless(&meant),
                        inverse,
                    });
                    meant
                });
                if let Some(hint) = desc {
                    out.push(
                        Variant {
                            expr: e,
                            on_left,
                            hint,
                        }
                        .sides(lhs, rhs),
                    );
                }
            }
        }
    }
    out
}

/// A product `q* p q` with its ends exchanged: `q p q*`.
fn swap_ends(e: &Expr) -> Option<Expr> {
    let mut fs = Vec::new();
    factors(e, &mut fs);
    if fs.len() < 3 {
        return None;
    }
    let (first, last) = (fs.first()?, fs.last()?);
    if !(is_conj_of(first, last) || is_conj_of(last, first)) {
        return None;
    }
    let mut fs: Vec<Expr> = fs.into_iter().cloned().collect();
    let n = fs.len();
    fs.swap(0, n - 1);
    product_of(fs, e).map(|p| Expr::new(p.kind, e.span))
}

/// The conjugate on the wrong side of a rotation: `q* p q` for `q p q*`.
pub(super) fn conjugate_side(lhs: &Expr, rhs: &Expr) -> Vec<Rewrite> {
    let is_sandwich = |e: &Expr| {
        matches!(e.kind, ExprKind::Binary { op: BinOp::Mul, .. }) && swap_ends(e).is_some()
    };
    let mut out = Vec::new();
    // The left side is rewritten only when the right side has no such product: one hint, on
    // the side that was probably written last.
    let sides: &[(&Expr, bool)] = if count(rhs, &is_sandwich) > 0 {
        &[(rhs, false)]
    } else {
        &[(lhs, true)]
    };
    for &(side, on_left) in sides {
        let n = count(side, &is_sandwich);
        for k in 0..n.min(4) {
            let mut desc = None;
            let e = rewrite_nth(side, k, &is_sandwich, &mut |e| {
                let s = swap_ends(e).unwrap_or_else(|| e.clone());
                desc = Some(HintKind::ConjugateSide {
                    written: placeless(e),
                    meant: placeless(&s),
                });
                s
            });
            if let Some(hint) = desc {
                out.push(Variant {
                    expr: e,
                    on_left,
                    hint,
                });
            }
        }
    }
    out.into_iter().map(|v| v.sides(lhs, rhs)).collect()
}
