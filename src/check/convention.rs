//! The convention detector: for a refuted `=` step about a rotation, the conventions under which
//! it would hold. Users of every rotation library trip over the same ones:
//!
//! - the other frame: an intrinsic sequence (`"ZYX"`, about the moving axes) for the extrinsic
//!   one (`"zyx"`, about the fixed axes), or the other way round;
//! - another axis order (`"XYZ"` for `"ZYX"`), among the 12 sequences;
//! - a product of `R_x`, `R_y`, `R_z` in the reverse order (the rotations composed about the
//!   moving axes where the fixed ones were meant);
//! - passive for active: the inverse (transposed, conjugated) rotation, which turns the frame
//!   rather than the vector;
//! - a quaternion written scalar first, `(w, x, y, z)`, where quatlab reads `(x, y, z, w)`.
//!
//! Each candidate is decided exactly like the step itself; a hint is given only when the step
//! holds under it.

use super::rewrite::{count, holds_in, placeless, rewrite_nth, Evaluated};
use super::scope::Checker;
use super::trace::{Hint, HintKind, Side};
use crate::geom::EulerSeq;
use crate::lang::ast::{BinOp, Expr, ExprKind, Func};
use crate::lang::to_source;

/// The most Euler calls rewritten in one side.
const MAX_CALLS: usize = 2;
/// The most "another axis order" hints for one step (at special angles many orders agree).
const MAX_ORDER_HINTS: usize = 2;

fn is_euler(e: &Expr) -> bool {
    matches!(
        &e.kind,
        ExprKind::Call {
            func: Func::Euler | Func::EulerQuat,
            ..
        }
    )
}

fn is_quat_literal(e: &Expr) -> bool {
    matches!(e.kind, ExprKind::Quat(_))
}

fn is_rotation(e: &Expr) -> bool {
    matches!(
        &e.kind,
        ExprKind::Call {
            func: Func::RotX | Func::RotY | Func::RotZ,
            ..
        }
    )
}

/// The factors of a product of rotations `R_*(…) R_*(…) …` (two or more), left to right.
fn rotation_factors(e: &Expr) -> Option<Vec<&Expr>> {
    fn walk<'e>(e: &'e Expr, out: &mut Vec<&'e Expr>) -> bool {
        match &e.kind {
            ExprKind::Binary {
                op: BinOp::Mul,
                lhs,
                rhs,
            } => walk(lhs, out) && walk(rhs, out),
            _ if is_rotation(e) => {
                out.push(e);
                true
            }
            _ => false,
        }
    }
    let mut out = Vec::new();
    (walk(e, &mut out) && out.len() >= 2).then_some(out)
}

fn product(fs: &[Expr], like: &Expr) -> Option<Expr> {
    let mut it = fs.iter().cloned();
    let first = it.next()?;
    Some(it.fold(first, |acc, f| {
        Expr::new(
            ExprKind::Binary {
                op: BinOp::Mul,
                lhs: Box::new(acc),
                rhs: Box::new(f),
            },
            like.span,
        )
    }))
}

/// Hints for a refuted `lhs = rhs`: each convention under which it holds. Each candidate
/// rewrites one side; the sides already evaluated (the other side, once) are in `memo`.
pub(super) fn hints(
    ck: &mut Checker<'_>,
    lhs: &Expr,
    rhs: &Expr,
    memo: &mut Evaluated,
) -> Vec<Hint> {
    // (the rewritten side, whether it is the left side, the hint)
    let mut cands: Vec<(Expr, bool, HintKind)> = Vec::new();
    for (side, on_left) in [(rhs, false), (lhs, true)] {
        let which = if on_left { Side::Left } else { Side::Right };
        // Euler sequences read in another convention.
        for k in 0..count(side, &is_euler).min(MAX_CALLS) {
            let mut calls: Vec<(EulerSeq, Expr)> = Vec::new();
            let mut original = None;
            let _ = rewrite_nth(side, k, &is_euler, &mut |e| {
                if let ExprKind::Call { func, args } = &e.kind {
                    if let Some(ExprKind::Str(s)) = args.first().map(|a| &a.kind) {
                        if let Ok(seq) = EulerSeq::parse(s) {
                            original = Some((seq, e.clone()));
                            for other in EulerSeq::all() {
                                if other == seq {
                                    continue;
                                }
                                let mut a = args.clone();
                                if let Some(first) = a.first_mut() {
                                    first.kind = ExprKind::Str(other.to_string());
                                }
                                calls.push((
                                    other,
                                    Expr::new(
                                        ExprKind::Call {
                                            func: *func,
                                            args: a,
                                        },
                                        e.span,
                                    ),
                                ));
                            }
                        }
                    }
                }
                e.clone()
            });
            let Some((seq, orig)) = original else {
                continue;
            };
            // The other frame first, then the same frame's other orders, then the rest.
            calls.sort_by_key(|(o, _)| (*o != seq.other_frame(), o.intrinsic != seq.intrinsic));
            for (other, call) in calls {
                let (written, meant) = (seq, other);
                let what = if other == seq.other_frame() {
                    HintKind::OtherFrame {
                        written,
                        meant,
                        side: which,
                    }
                } else if other.intrinsic == seq.intrinsic {
                    HintKind::AxisOrder {
                        written,
                        meant,
                        side: which,
                    }
                } else {
                    HintKind::AxisOrderOtherFrame {
                        written,
                        meant,
                        side: which,
                    }
                };
                let mut done = false;
                let e = rewrite_nth(side, k, &is_euler, &mut |e| {
                    if done {
                        return e.clone();
                    }
                    done = true;
                    call.clone()
                });
                cands.push((e, on_left, what));
            }
            // Passive for active: the inverse rotation.
            let func = match &orig.kind {
                ExprKind::Call { func, .. } => *func,
                _ => Func::Euler,
            };
            let inv = if func == Func::EulerQuat {
                Expr::new(ExprKind::Conj(Box::new(orig.clone())), orig.span)
            } else {
                Expr::new(
                    ExprKind::Call {
                        func: Func::Transpose,
                        args: vec![orig.clone()],
                    },
                    orig.span,
                )
            };
            let e = rewrite_nth(side, k, &is_euler, &mut |_| inv.clone());
            cands.push((
                e,
                on_left,
                HintKind::PassiveForActive {
                    inverse: placeless(&inv),
                    side: which,
                },
            ));
        }
        // A product of rotations in the reverse order.
        if let Some(fs) = rotation_factors(side) {
            let rev: Vec<Expr> = fs.iter().rev().map(|f| (*f).clone()).collect();
            if let Some(e) = product(&rev, side) {
                let reversed = placeless(&e);
                cands.push((
                    e,
                    on_left,
                    HintKind::RotationOrder {
                        reversed,
                        side: which,
                    },
                ));
            }
        }
        // A quaternion written scalar first.
        for k in 0..count(side, &is_quat_literal).min(MAX_CALLS) {
            let mut shown = None;
            let e = rewrite_nth(side, k, &is_quat_literal, &mut |e| {
                if let ExprKind::Quat(parts) = &e.kind {
                    // (w, x, y, z) as written is (x, y, z, w) with the first entry moved last.
                    let mut p = (**parts).clone();
                    p.rotate_left(1);
                    let q = Expr::new(ExprKind::Quat(Box::new(p)), e.span);
                    shown = Some(placeless(&q));
                    return q;
                }
                e.clone()
            });
            if let Some(meant) = shown {
                cands.push((e, on_left, HintKind::ComponentOrder { meant, side: which }));
            }
        }
    }
    let mut out = Vec::new();
    let mut orders = 0usize;
    for (e, on_left, hint) in cands {
        let order = matches!(
            hint,
            HintKind::AxisOrder { .. } | HintKind::AxisOrderOtherFrame { .. }
        );
        if order && orders >= MAX_ORDER_HINTS {
            continue;
        }
        // A sequence rewritten into the other side verbatim says nothing new (the reversed
        // product does: it is the lecture's point about the order of rotation).
        let other = if on_left { rhs } else { lhs };
        if !matches!(hint, HintKind::RotationOrder { .. }) && to_source(&e) == to_source(other) {
            continue;
        }
        let ok = if on_left {
            holds_in(ck, &e, rhs, memo)
        } else {
            holds_in(ck, lhs, &e, memo)
        };
        if ok && !out.iter().any(|h: &Hint| h.kind == hint) {
            orders += usize::from(order);
            let (l, r) = if on_left {
                (e, rhs.clone())
            } else {
                (lhs.clone(), e)
            };
            out.push(Hint::new(hint, None, l, r));
        }
    }
    out
}
