//! The slips of angles: the forgotten or doubled half angle of a rotation, the sum of two angles
//! written for their difference (and back), and a dropped or extra factor 2 in a double-angle
//! step, each a rewrite of the angles of the sines, cosines and rotations of a side.

use super::{factors, number, rewrite_all, two, wrap, Rewrite, Variant};
use crate::check::rewrite::{count, placeless, rewrite_nth};
use crate::check::trace::{HintKind, Side};
use crate::lang::ast::{BinOp, Expr, ExprKind, Func};

/// The angle argument of `sin`, `cos`, `tan`, `R_x`, `R_y`, `R_z` (not `axis_angle`).
pub(super) fn trig_arg(e: &Expr) -> Option<&Expr> {
    match &e.kind {
        ExprKind::Call {
            func: Func::Sin | Func::Cos | Func::Tan | Func::RotX | Func::RotY | Func::RotZ,
            args,
        } => args.first(),
        _ => None,
    }
}

/// `e` (a call that [`trig_arg`] accepts, or `axis_angle`) with its angle replaced by
/// `f(angle)`.
pub(super) fn map_trig_arg(e: &Expr, f: impl FnOnce(&Expr) -> Expr) -> Expr {
    if let ExprKind::Call { func, args } = &e.kind {
        let idx = usize::from(*func == Func::AxisAngle);
        let mut args = args.clone();
        if let Some(a) = args.get_mut(idx) {
            *a = f(a);
        }
        return wrap(ExprKind::Call { func: *func, args }, e);
    }
    e.clone()
}

/// `a/2`, folded for numbers, degrees and `2 x`.
fn halve(a: &Expr) -> Expr {
    match &a.kind {
        ExprKind::Number(n) => number(n / two(), a),
        ExprKind::Degrees(x) => wrap(ExprKind::Degrees(Box::new(halve(x))), a),
        ExprKind::Binary {
            op: BinOp::Mul,
            lhs,
            rhs,
        } if matches!(&lhs.kind, ExprKind::Number(n) if *n == two()) => (**rhs).clone(),
        _ => wrap(
            ExprKind::Binary {
                op: BinOp::Div,
                lhs: Box::new(a.clone()),
                rhs: Box::new(number(two(), a)),
            },
            a,
        ),
    }
}

/// `2 a`, folded for numbers, degrees and `x/2`.
fn double(a: &Expr) -> Expr {
    match &a.kind {
        ExprKind::Number(n) => number(n * two(), a),
        ExprKind::Degrees(x) => wrap(ExprKind::Degrees(Box::new(double(x))), a),
        ExprKind::Binary {
            op: BinOp::Div,
            lhs,
            rhs,
        } if matches!(&rhs.kind, ExprKind::Number(n) if *n == two()) => (**lhs).clone(),
        _ => wrap(
            ExprKind::Binary {
                op: BinOp::Mul,
                lhs: Box::new(number(two(), a)),
                rhs: Box::new(a.clone()),
            },
            a,
        ),
    }
}

/// The forgotten or doubled half angle. A rotation by θ about `u` is the quaternion
/// `(sin(θ/2) u, cos(θ/2))`: a right side written with the whole angle matches `axis_angle`
/// of twice the angle (and the other way round); in Rodrigues' form or in matrices, the right
/// side's trigonometry with every angle halved (or doubled) matches.
pub(super) fn half_angle(lhs: &Expr, rhs: &Expr) -> Vec<Rewrite> {
    let mut out = Vec::new();
    let is_aa = |e: &Expr| {
        matches!(
            &e.kind,
            ExprKind::Call {
                func: Func::AxisAngle,
                ..
            }
        )
    };
    for (side, on_left) in [(lhs, true), (rhs, false)] {
        let n = count(side, &is_aa);
        for k in 0..n.min(4) {
            for doubled in [true, false] {
                let mut desc = None;
                let e = rewrite_nth(side, k, &is_aa, &mut |e| {
                    let call = map_trig_arg(e, |a| if doubled { double(a) } else { halve(a) });
                    desc = Some((placeless(e), placeless(&call)));
                    call
                });
                let other = if on_left { Side::Right } else { Side::Left };
                let Some((written, meant)) = desc else {
                    continue;
                };
                let hint = if doubled {
                    HintKind::ForgottenHalfAngle {
                        written,
                        meant,
                        whole_angle: Some(other),
                    }
                } else {
                    HintKind::HalfAngleTwice {
                        written,
                        meant,
                        axis_angle: true,
                    }
                };
                out.push(Variant {
                    expr: e,
                    on_left,
                    hint,
                });
            }
        }
    }
    let is_trig = |e: &Expr| trig_arg(e).is_some();
    if count(rhs, &is_trig) > 0 {
        for doubled in [false, true] {
            let e = rewrite_all(rhs, &is_trig, &mut |e| {
                map_trig_arg(e, |a| if doubled { double(a) } else { halve(a) })
            });
            let (written, meant) = (placeless(rhs), placeless(&e));
            let hint = if doubled {
                HintKind::HalfAngleTwice {
                    written,
                    meant,
                    axis_angle: false,
                }
            } else {
                HintKind::ForgottenHalfAngle {
                    written,
                    meant,
                    whole_angle: None,
                }
            };
            out.push(Variant {
                expr: e,
                on_left: false,
                hint,
            });
        }
    }
    out.into_iter().map(|v| v.sides(lhs, rhs)).collect()
}

/// The sum of two angles for their difference (and back) inside a rotation or a
/// trigonometric function of the right side: `R_z(α - γ)` for `R_z(α + γ)`.
pub(super) fn angle_sum(rhs: &Expr) -> Vec<Variant> {
    let is_sum = |e: &Expr| {
        trig_arg(e).is_some_and(|a| {
            matches!(
                a.kind,
                ExprKind::Binary {
                    op: BinOp::Add | BinOp::Sub,
                    ..
                }
            )
        })
    };
    let n = count(rhs, &is_sum);
    let mut out = Vec::new();
    for k in 0..n.min(8) {
        let mut desc = None;
        let e = rewrite_nth(rhs, k, &is_sum, &mut |e| {
            let call = map_trig_arg(e, |a| match &a.kind {
                ExprKind::Binary { op, lhs, rhs } => {
                    let op = if *op == BinOp::Add {
                        BinOp::Sub
                    } else {
                        BinOp::Add
                    };
                    wrap(
                        ExprKind::Binary {
                            op,
                            lhs: lhs.clone(),
                            rhs: rhs.clone(),
                        },
                        a,
                    )
                }
                _ => a.clone(),
            });
            let sum = matches!(
                trig_arg(&call).map(|a| &a.kind),
                Some(ExprKind::Binary { op: BinOp::Add, .. })
            );
            desc = Some(HintKind::AngleSum {
                written: placeless(e),
                meant: placeless(&call),
                sum,
            });
            call
        });
        if let Some(hint) = desc {
            out.push(Variant {
                expr: e,
                on_left: false,
                hint,
            });
        }
    }
    out
}

/// A dropped (or an extra) factor 2 in a double-angle step: `sin 2θ = sin θ cos θ` for
/// `2 sin θ cos θ`. Tried when a trigonometric function of the step has an argument `2 x`.
pub(super) fn double_angle_factor(lhs: &Expr, rhs: &Expr) -> Vec<Variant> {
    let doubled = |e: &Expr| {
        trig_arg(e).is_some_and(|a| {
            matches!(&a.kind, ExprKind::Binary { op: BinOp::Mul, lhs, .. }
                if matches!(&lhs.kind, ExprKind::Number(n) if *n == two()))
        })
    };
    if count(lhs, &doubled) + count(rhs, &doubled) == 0 {
        return Vec::new();
    }
    // `2 sin θ cos θ`, not `2 (sin θ cos θ)`: the factor joins the product.
    let mut fs = Vec::new();
    factors(rhs, &mut fs);
    let mut times = number(two(), rhs);
    for f in fs {
        times = wrap(
            ExprKind::Binary {
                op: BinOp::Mul,
                lhs: Box::new(times),
                rhs: Box::new(f.clone()),
            },
            rhs,
        );
    }
    let over = wrap(
        ExprKind::Binary {
            op: BinOp::Div,
            lhs: Box::new(rhs.clone()),
            rhs: Box::new(number(two(), rhs)),
        },
        rhs,
    );
    vec![
        Variant {
            hint: HintKind::DoubleAngleFactor {
                written: placeless(rhs),
                meant: placeless(&times),
            },
            expr: times,
            on_left: false,
        },
        Variant {
            hint: HintKind::ExtraDoubleAngleFactor {
                written: placeless(rhs),
                meant: placeless(&over),
            },
            expr: over,
            on_left: false,
        },
    ]
}
