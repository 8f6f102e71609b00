//! The usual slips: for a refuted `=` step, rewritten forms of the new expression that would
//! make the step hold (factors in the other order, a transposed matrix, a conjugated or negated
//! side, a negated angle, a flipped sign).

use super::checker::Checker;
use super::decide::{align, Outcome, Sides};
use crate::lang::ast::{BinOp, Expr, ExprKind, Func, Rel};
use crate::lang::eval::Value;

/// The most rewritten forms tried for one step.
const MAX_VARIANTS: usize = 40;
/// The most variable-slip variants tried for one step.
const MAX_SLIP_VARIANTS: usize = 48;

/// What a rewrite did, for the hint's wording.
struct Variant {
    expr: Expr,
    /// Applied to the left side (the last step that held) instead of the right.
    on_left: bool,
    hint: String,
}

/// Hints for a refuted `lhs = rhs`.
pub(super) fn find(ck: &mut Checker<'_>, lhs: &Expr, rhs: &Expr) -> Vec<String> {
    let mut variants: Vec<Variant> = Vec::new();
    let src = |e: &Expr| ck.text(e.span);
    // The right side as a whole.
    variants.push(Variant { expr: wrap(ExprKind::Call { func: Func::Transpose, args: vec![rhs.clone()] }, rhs), on_left: false, hint: format!("the right side is the transpose of the left side: `{}` is written in the row-vector convention (transpose it)", src(rhs)) });
    variants.push(Variant {
        expr: wrap(ExprKind::Conj(Box::new(rhs.clone())), rhs),
        on_left: false,
        hint: "the step holds with the right side conjugated".into(),
    });
    variants.push(Variant {
        expr: wrap(ExprKind::Neg(Box::new(rhs.clone())), rhs),
        on_left: false,
        hint: "the step holds with the opposite sign: the right side is negated".into(),
    });
    // Products in the other order, in either side.
    for (side, on_left) in [(rhs, false), (lhs, true)] {
        let n = count(side, &|e| {
            matches!(e.kind, ExprKind::Binary { op: BinOp::Mul, .. })
        });
        for k in 0..n.min(12) {
            let mut desc = String::new();
            let e = rewrite_nth(
                side,
                k,
                &|e| matches!(e.kind, ExprKind::Binary { op: BinOp::Mul, .. }),
                &mut |e| {
                    if let ExprKind::Binary {
                        op: BinOp::Mul,
                        lhs: a,
                        rhs: b,
                    } = &e.kind
                    {
                        desc = format!(
                            "`{} {}` in place of `{} {}`",
                            crate::lang::to_source(b),
                            crate::lang::to_source(a),
                            crate::lang::to_source(a),
                            crate::lang::to_source(b)
                        );
                        return wrap(
                            ExprKind::Binary {
                                op: BinOp::Mul,
                                lhs: b.clone(),
                                rhs: a.clone(),
                            },
                            e,
                        );
                    }
                    e.clone()
                },
            );
            let which = if on_left { "left" } else { "right" };
            variants.push(Variant { expr: e, on_left, hint: format!("the factors of a product in the other order: the step holds with {desc} on the {which} side") });
        }
        // Negated angles in rotations and trigonometry.
        let is_angle_call = |e: &Expr| {
            matches!(
                &e.kind,
                ExprKind::Call {
                    func: Func::RotX
                        | Func::RotY
                        | Func::RotZ
                        | Func::Sin
                        | Func::Cos
                        | Func::AxisAngle,
                    ..
                }
            )
        };
        let n = count(side, &is_angle_call);
        for k in 0..n.min(8) {
            let mut desc = String::new();
            let e = rewrite_nth(side, k, &is_angle_call, &mut |e| {
                if let ExprKind::Call { func, args } = &e.kind {
                    let mut args = args.clone();
                    let idx = if *func == Func::AxisAngle { 1 } else { 0 };
                    if let Some(a) = args.get_mut(idx) {
                        *a = match &a.kind {
                            ExprKind::Neg(inner) => (**inner).clone(),
                            _ => wrap(ExprKind::Neg(Box::new(a.clone())), a),
                        };
                    }
                    let call = wrap(ExprKind::Call { func: *func, args }, e);
                    let conv = if matches!(func, Func::RotX | Func::RotY | Func::RotZ) {
                        " (a matrix in the row-vector convention is the rotation by the negated angle in the column-vector one)"
                    } else {
                        ""
                    };
                    desc = format!(
                        "`{}` in place of `{}`{conv}",
                        crate::lang::to_source(&call),
                        crate::lang::to_source(e)
                    );
                    return call;
                }
                e.clone()
            });
            variants.push(Variant {
                expr: e,
                on_left,
                hint: format!("a negated angle: the step holds with {desc}"),
            });
        }
    }
    // A flipped sign of one term of the right side.
    let is_sign = |e: &Expr| {
        matches!(
            &e.kind,
            ExprKind::Neg(_)
                | ExprKind::Binary {
                    op: BinOp::Sub | BinOp::Add,
                    ..
                }
        )
    };
    let n = count(rhs, &is_sign);
    for k in 0..n.min(16) {
        let mut desc = String::new();
        let e = rewrite_nth(rhs, k, &is_sign, &mut |e| match &e.kind {
            ExprKind::Neg(x) => {
                desc = format!(
                    "`{}` in place of `-{}`",
                    crate::lang::to_source(x),
                    crate::lang::to_source(x)
                );
                (**x).clone()
            }
            ExprKind::Binary { op, lhs: a, rhs: b } => {
                let flipped = if *op == BinOp::Sub {
                    BinOp::Add
                } else {
                    BinOp::Sub
                };
                let (o, f) = if *op == BinOp::Sub {
                    ("-", "+")
                } else {
                    ("+", "-")
                };
                desc = format!(
                    "`{f} {}` in place of `{o} {}`",
                    crate::lang::to_source(b),
                    crate::lang::to_source(b)
                );
                wrap(
                    ExprKind::Binary {
                        op: flipped,
                        lhs: a.clone(),
                        rhs: b.clone(),
                    },
                    e,
                )
            }
            _ => e.clone(),
        });
        variants.push(Variant {
            expr: e,
            on_left: false,
            hint: format!("a sign slip: the step holds with {desc}"),
        });
    }
    variants.truncate(MAX_VARIANTS);
    // A variable slip: one occurrence of a symbol in the right side written for another
    // symbol of the step (`(q_v · p_v) p_v` for `(q_v · q_v) p_v`). Tried only when no other
    // slip explains the step, since it has the most variants.
    let mut slips: Vec<Variant> = Vec::new();
    let mut names: Vec<String> = Vec::new();
    crate::lang::eval::collect_names(lhs, &mut names);
    crate::lang::eval::collect_names(rhs, &mut names);
    let is_name = |e: &Expr| matches!(e.kind, ExprKind::Name(_));
    let map = crate::lang::SourceMap::new(ck.src);
    let n = count(rhs, &is_name);
    'outer: for k in 0..n.min(16) {
        for other in &names {
            let mut desc = String::new();
            let e = rewrite_nth(rhs, k, &is_name, &mut |e| match &e.kind {
                ExprKind::Name(old) if old != other => {
                    let lc = map.line_col(e.span.start);
                    desc = format!(
                        "`{other}` in place of `{old}` (line {}, column {})",
                        lc.line, lc.col
                    );
                    wrap(ExprKind::Name(other.clone()), e)
                }
                _ => e.clone(),
            });
            if desc.is_empty() {
                continue;
            }
            slips.push(Variant {
                expr: e,
                on_left: false,
                hint: format!("a variable slip: the step holds with {desc}"),
            });
            if slips.len() >= MAX_SLIP_VARIANTS {
                break 'outer;
            }
        }
    }
    let mut out: Vec<String> = Vec::new();
    for v in variants {
        let (l, r) = if v.on_left {
            (&v.expr, rhs)
        } else {
            (lhs, &v.expr)
        };
        if holds(ck, l, r) && !out.contains(&v.hint) {
            out.push(v.hint);
        }
    }
    if out.is_empty() {
        for v in slips {
            if holds(ck, lhs, &v.expr) && !out.contains(&v.hint) {
                out.push(v.hint);
            }
        }
    }
    out
}

fn holds(ck: &mut Checker<'_>, l: &Expr, r: &Expr) -> bool {
    let (Ok(a), Ok(b)) = (ck.eval_exact(l), ck.eval_exact(r)) else {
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

fn wrap(kind: ExprKind, like: &Expr) -> Expr {
    Expr::new(kind, like.span)
}

fn count(e: &Expr, pred: &dyn Fn(&Expr) -> bool) -> usize {
    let mut n = usize::from(pred(e));
    crate::lang::eval::for_each_child(e, &mut |c| n += count(c, pred));
    n
}

/// A copy of `e` with the `k`-th node (in preorder) that satisfies `pred` replaced by `f(node)`.
fn rewrite_nth(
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
    let mut go = |x: &Expr| Box::new(rewrite(x, k, seen, pred, f));
    let kind = match &e.kind {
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
    };
    Expr::new(kind, e.span)
}
