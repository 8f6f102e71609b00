//! The usual slips: for a refuted `=` step, rewritten forms of the new expression that would
//! make the step hold (factors in the other order, a transposed matrix, a conjugated or negated
//! side, a negated angle, a flipped sign).

mod angles;
mod conjugates;

use angles::{angle_sum, double_angle_factor, half_angle, map_trig_arg, trig_arg};
use conjugates::{conjugate_side, missing_conjugate};

use super::rewrite::{count, holds, holds_in, map_children, placeless, rewrite_nth, Evaluated};
use super::scope::Checker;
pub(super) use super::trace::Hint;
use super::trace::{HintKind, Side, SignSlip, TermPlace};
use crate::lang::ast::{BinOp, Expr, ExprKind, Formula, Func};

/// The most rewritten forms tried for one step.
const MAX_VARIANTS: usize = 40;
/// The most variable-slip variants tried for one step.
const MAX_SLIP_VARIANTS: usize = 48;
/// The most sign flips tried for one step (a 3×3 matrix written out has some thirty terms).
const MAX_SIGN_VARIANTS: usize = 48;
/// How deep `let`s and user functions are inlined for the sign slips (definitions are
/// acyclic; this bounds the size of what is searched).
const MAX_INLINE_DEPTH: usize = 16;

/// What a rewrite did, for the hint's wording.
struct Variant {
    expr: Expr,
    /// Applied to the left side (the last step that held) instead of the right.
    on_left: bool,
    hint: HintKind,
}

/// A rewrite of both sides, with the assumption it stands for.
struct Rewrite {
    lhs: Expr,
    rhs: Expr,
    assume: Option<Formula>,
    hint: HintKind,
}

impl Variant {
    fn sides(self, lhs: &Expr, rhs: &Expr) -> Rewrite {
        let (l, r) = if self.on_left {
            (self.expr, rhs.clone())
        } else {
            (lhs.clone(), self.expr)
        };
        Rewrite {
            lhs: l,
            rhs: r,
            assume: None,
            hint: self.hint,
        }
    }
}

/// Hints for a refuted `lhs = rhs`, with their rewritten steps.
///
/// `witness` is the point the step was refuted at: rewritten steps whose sides clearly differ
/// there in `f64` are not decided (see [`Evaluated`]).
pub(super) fn find(
    ck: &mut Checker<'_>,
    lhs: &Expr,
    rhs: &Expr,
    witness: Option<&crate::exact::point::Point>,
) -> Vec<Hint> {
    let mut variants: Vec<Variant> = Vec::new();
    let src = |e: &Expr| ck.text(e.span);
    // Which side deviates from the textbook: the one that is not a builtin rotation where the
    // other is (`claim <a library's formula> = R_z(θ)` blames the left side).
    let (lt, rt) = (textbook(ck, lhs, 0), textbook(ck, rhs, 0));
    let blamed = match (lt, rt) {
        (false, true) => Some(Side::Left),
        (true, false) => Some(Side::Right),
        _ => None,
    };
    // A side as a whole transposed: the one blamed, else the right side.
    let (t_side, t_left) = if blamed == Some(Side::Left) {
        (lhs, true)
    } else {
        (rhs, false)
    };
    variants.push(Variant {
        expr: wrap(
            ExprKind::Call {
                func: Func::Transpose,
                args: vec![t_side.clone()],
            },
            t_side,
        ),
        on_left: t_left,
        hint: HintKind::Transpose {
            written: placeless(t_side),
            source: src(t_side),
            blamed,
        },
    });
    variants.push(Variant {
        expr: wrap(ExprKind::Conj(Box::new(rhs.clone())), rhs),
        on_left: false,
        hint: HintKind::ConjugatedSide,
    });
    variants.push(Variant {
        expr: wrap(ExprKind::Neg(Box::new(rhs.clone())), rhs),
        on_left: false,
        hint: HintKind::NegatedSide,
    });
    // Products in the other order, in either side.
    for (side, on_left) in [(rhs, false), (lhs, true)] {
        let n = count(side, &|e| {
            matches!(e.kind, ExprKind::Binary { op: BinOp::Mul, .. })
        });
        for k in 0..n.min(12) {
            let mut desc = None;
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
                        desc = Some((placeless(a), placeless(b)));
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
            let side = if on_left { Side::Left } else { Side::Right };
            if let Some((a, b)) = desc {
                variants.push(Variant {
                    expr: e,
                    on_left,
                    hint: HintKind::ProductOrder { a, b, side },
                });
            }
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
            let mut desc = None;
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
                    desc = Some(HintKind::NegatedAngle {
                        written: placeless(e),
                        meant: placeless(&call),
                        convention: matches!(func, Func::RotX | Func::RotY | Func::RotZ),
                    });
                    return call;
                }
                e.clone()
            });
            if let Some(hint) = desc {
                variants.push(Variant {
                    expr: e,
                    on_left,
                    hint,
                });
            }
        }
    }
    variants.truncate(MAX_VARIANTS);
    // A flipped sign of one term: of the right side, or of the left side when the right side
    // is the textbook form and the left side is not.
    let signs = if blamed == Some(Side::Left) {
        sign_slips(ck, lhs, Side::Left)
    } else {
        sign_slips(ck, rhs, Side::Right)
    };
    variants.extend(signs);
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
            let mut desc = None;
            let e = rewrite_nth(rhs, k, &is_name, &mut |e| match &e.kind {
                ExprKind::Name(old) if old != other => {
                    let lc = map.line_col(e.span.start);
                    let meant = wrap(ExprKind::Name(other.clone()), e);
                    desc = Some(HintKind::VariableSlip {
                        written: placeless(e),
                        meant: placeless(&meant),
                        line: lc.line,
                        column: lc.col,
                    });
                    meant
                }
                _ => e.clone(),
            });
            let Some(hint) = desc else {
                continue;
            };
            slips.push(Variant {
                expr: e,
                on_left: false,
                hint,
            });
            if slips.len() >= MAX_SLIP_VARIANTS {
                break 'outer;
            }
        }
    }
    let mut tried: Vec<Rewrite> = Vec::new();
    // The slips with rotations come first: when one of them explains the step, it is the hint
    // a teaching assistant would give, and a generic sign slip that is the same rewrite is not
    // repeated.
    tried.extend(half_angle(lhs, rhs));
    tried.extend(missing_conjugate(lhs, rhs));
    tried.extend(conjugate_side(lhs, rhs));
    tried.extend(angle_sum(rhs).into_iter().map(|v| v.sides(lhs, rhs)));
    tried.extend(
        double_angle_factor(lhs, rhs)
            .into_iter()
            .map(|v| v.sides(lhs, rhs)),
    );
    tried.extend(variants.into_iter().map(|v| v.sides(lhs, rhs)));
    // One memo for every rewrite tried here and by the convention detector: most rewrites keep
    // one side of the step as written, which is then evaluated once (the right side not at
    // all when it is the value the step was just decided with).
    let mut memo = match witness {
        Some(pt) => Evaluated::with_witness(ck, pt),
        None => Evaluated::with_last(ck),
    };
    let mut out = accept(ck, tried, &mut memo);
    // A negated angle in a product of rotations (`R_z(α) R_x(0) R_z(-γ)`) is not a matrix
    // written in the other convention: the remark stays only when the transpose explains the
    // step too.
    let transposed = out
        .iter()
        .any(|h| matches!(h.kind, HintKind::Transpose { .. }));
    if !transposed {
        for h in &mut out {
            if let HintKind::NegatedAngle { convention, .. } = &mut h.kind {
                *convention = false;
            }
        }
    }
    // A negated angle in the textbook side, when the other side is the one in the row-vector
    // convention, blames the side that is right: the transpose of the other side says it.
    if blamed == Some(Side::Left) && transposed {
        out.retain(|h| {
            !matches!(
                h.kind,
                HintKind::NegatedAngle {
                    convention: true,
                    ..
                }
            )
        });
    }
    out.extend(inverse_unit(ck, lhs, rhs));
    // The convention detector: the step under another rotation convention.
    for h in super::convention::hints(ck, lhs, rhs, &mut memo) {
        if !out.iter().any(|x| x.kind == h.kind) {
            out.push(h);
        }
    }
    // A sandwich `q p q*` repaired is the slip: the factors in another order, a quaternion
    // read scalar first, a conjugated or negated side that also make the step hold do so by the
    // coincidence of special numbers (`c c (1, 0, 0, 0)` for `c (1, 0, 0, 0) c` where
    // `c (1, 0, 0, 0) c*` was meant).
    if out.iter().any(|h| {
        matches!(
            h.kind,
            HintKind::MissingConjugate { .. } | HintKind::ConjugateSide { .. }
        )
    }) {
        out.retain(|h| {
            !matches!(
                h.kind,
                HintKind::ProductOrder { .. }
                    | HintKind::ComponentOrder { .. }
                    | HintKind::ConjugatedSide
                    | HintKind::NegatedSide
            )
        });
    }
    // A named slip (the factors of a product in the other order, a negated angle) comes
    // before a whole side conjugated or negated that also makes the step hold: `j i = k` is
    // `i j = k` with its factors swapped, and that is the hint a teacher gives first.
    out.sort_by_key(|h| matches!(h.kind, HintKind::ConjugatedSide | HintKind::NegatedSide));
    if out.is_empty() {
        // Nothing in the right side explains the step: a sign of the left side (the first
        // expression of a claim, `2 x y + 2 x y = 0`), then a variable slip.
        let mut last: Vec<Rewrite> = Vec::new();
        // Only where the left side is written on the step's line: a left side on an earlier
        // line is a step of the chain that held, not the slip.
        let map = crate::lang::SourceMap::new(ck.src);
        let same_line = map.line_col(lhs.span.start).line == map.line_col(rhs.span.start).line;
        if blamed != Some(Side::Left) && same_line {
            last.extend(
                sign_slips(ck, lhs, Side::Left)
                    .into_iter()
                    .map(|v| v.sides(lhs, rhs)),
            );
        }
        out = accept(ck, last, &mut memo);
    }
    if out.is_empty() {
        let slips: Vec<Rewrite> = slips.into_iter().map(|v| v.sides(lhs, rhs)).collect();
        out = accept(ck, slips, &mut memo);
    }
    out
}

/// The rewrites that make the step hold, each hint once and each rewritten step once; the
/// sides evaluated so far are in `memo`.
fn accept(ck: &mut Checker<'_>, tried: Vec<Rewrite>, memo: &mut Evaluated) -> Vec<Hint> {
    let mut out: Vec<Hint> = Vec::new();
    let src = crate::lang::to_source;
    for r in tried {
        // The same slip, or the same rewritten step (compared as source, spans aside).
        if out.iter().any(|h| {
            h.kind == r.hint
                || (src(&h.rewrite.lhs) == src(&r.lhs)
                    && src(&h.rewrite.rhs) == src(&r.rhs)
                    && h.rewrite.assume == r.assume)
        }) {
            continue;
        }
        if holds_in(ck, &r.lhs, &r.rhs, memo) {
            out.push(Hint::new(r.hint, r.assume, r.lhs, r.rhs));
        }
    }
    out
}

/// Hints for a step that is an error because a trigonometric argument is a plain number
/// (`cos(60)`, which is 60 radians): the step with degrees, when it holds.
pub(super) fn find_for_error(ck: &mut Checker<'_>, lhs: &Expr, rhs: &Expr) -> Vec<Hint> {
    let plain = |e: &Expr| {
        trig_arg(e).is_some_and(|a| match &a.kind {
            ExprKind::Number(n) => !num_traits::Zero::is_zero(n),
            _ => false,
        })
    };
    let to_degrees = |side: &Expr| -> (Expr, Vec<(Expr, Expr)>) {
        let mut changed = Vec::new();
        let e = rewrite_all(side, &plain, &mut |e| {
            let call = map_trig_arg(e, |a| wrap(ExprKind::Degrees(Box::new(a.clone())), a));
            changed.push((placeless(e), placeless(&call)));
            call
        });
        (e, changed)
    };
    let (l, mut dl) = to_degrees(lhs);
    let (r, dr) = to_degrees(rhs);
    for d in dr {
        if !dl.contains(&d) {
            dl.push(d);
        }
    }
    // A step whose two sides become the same text holds whatever the angle: no hint.
    if dl.is_empty() || crate::lang::to_source(&l) == crate::lang::to_source(&r) {
        return Vec::new();
    }
    let hint = HintKind::DegreesForRadians { calls: dl };
    accept(
        ck,
        vec![Rewrite {
            lhs: l,
            rhs: r,
            assume: None,
            hint,
        }],
        &mut Evaluated::default(),
    )
}

fn int(n: i64) -> num_rational::BigRational {
    num_rational::BigRational::from_integer(num_bigint::BigInt::from(n))
}

fn two() -> num_rational::BigRational {
    int(2)
}

fn number(n: num_rational::BigRational, like: &Expr) -> Expr {
    wrap(ExprKind::Number(n), like)
}

/// The factors of a product, left to right, through nested products.
fn factors<'e>(e: &'e Expr, out: &mut Vec<&'e Expr>) {
    match &e.kind {
        ExprKind::Binary {
            op: BinOp::Mul,
            lhs,
            rhs,
        } => {
            factors(lhs, out);
            factors(rhs, out);
        }
        _ => out.push(e),
    }
}

/// Whether `e` is a textbook form of a rotation: a builtin rotation (`R_x`, `R_y`, `R_z`,
/// `matrix`, `euler`, `euler_quat`, `axis_angle`, `slerp`, `quat_from_matrix`, `homogeneous`
/// of one), a declared
/// `rotation`, a product, transpose, conjugate or inverse of such, or a `let` that is one.
fn textbook(ck: &Checker<'_>, e: &Expr, depth: usize) -> bool {
    if depth > MAX_INLINE_DEPTH {
        return false;
    }
    let go = |x: &Expr| textbook(ck, x, depth + 1);
    match &e.kind {
        ExprKind::Call { func, args } => match func {
            Func::RotX
            | Func::RotY
            | Func::RotZ
            | Func::Matrix
            | Func::Euler
            | Func::EulerQuat
            | Func::AxisAngle
            | Func::Slerp
            | Func::SlerpShortest
            | Func::QuatFromMatrix
            | Func::QuatFromMatrixRobust => true,
            Func::Homogeneous | Func::Transpose | Func::Conj | Func::Inverse => {
                args.first().is_some_and(go)
            }
            _ => false,
        },
        ExprKind::Binary {
            op: BinOp::Mul,
            lhs,
            rhs,
        } => go(lhs) && go(rhs),
        ExprKind::Conj(x) | ExprKind::Transpose(x) => go(x),
        ExprKind::Pow { base, exp } => *exp == -1 && go(base),
        ExprKind::Name(n) => {
            ck.env.decls.get(n) == Some(&crate::lang::DeclKind::Rotation)
                || ck.env.lets.get(n).is_some_and(go)
        }
        _ => false,
    }
}

/// `e` with every `let` it names and every user function it calls replaced by its definition
/// (grouped, as written), to the depth [`MAX_INLINE_DEPTH`]: a slip inside a definition is a
/// slip of the step.
fn inline(ck: &Checker<'_>, e: &Expr, depth: usize) -> Expr {
    if depth > MAX_INLINE_DEPTH {
        return e.clone();
    }
    let grouped = |x: Expr| Expr {
        kind: x.kind,
        span: x.span,
        grouped: true,
    };
    match &e.kind {
        ExprKind::Name(n) if !ck.env.decls.contains_key(n) => match ck.env.lets.get(n) {
            Some(def) => grouped(inline(ck, def, depth + 1)),
            None => e.clone(),
        },
        ExprKind::Apply {
            expansion: Some(body),
            ..
        } => grouped(inline(ck, body, depth + 1)),
        _ => Expr {
            kind: map_children(e, &mut |x| inline(ck, x, depth)),
            span: e.span,
            grouped: e.grouped,
        },
    }
}

/// The node of `e` at `span`, if any.
fn find_span(e: &Expr, span: crate::lang::Span) -> Option<Expr> {
    if e.span == span {
        return Some(e.clone());
    }
    let mut found = None;
    crate::lang::eval::for_each_child(e, &mut |c| {
        if found.is_none() && c.span.start <= span.start && span.end <= c.span.end {
            found = find_span(c, span);
        }
    });
    found
}

/// The sign flips of one term of `side` (with its `let`s and user functions inlined), each
/// naming the term's place when the side has it more than once or a definition holds it.
fn sign_slips(ck: &Checker<'_>, side: &Expr, which: Side) -> Vec<Variant> {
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
    let inlined = inline(ck, side, 0);
    // Every sign-carrying term of the side: (how it is written, its source, its span).
    let mut terms: Vec<(SignSlip, String, crate::lang::Span)> = Vec::new();
    visit(&inlined, &mut |e| match &e.kind {
        ExprKind::Neg(x) => terms.push((SignSlip::Negation, crate::lang::to_source(x), x.span)),
        ExprKind::Binary { op, rhs: b, .. } if matches!(op, BinOp::Add | BinOp::Sub) => {
            let how = if *op == BinOp::Sub {
                SignSlip::Minus
            } else {
                SignSlip::Plus
            };
            terms.push((how, crate::lang::to_source(b), b.span));
        }
        _ => {}
    });
    let map = crate::lang::SourceMap::new(ck.src);
    let within = |at: crate::lang::Span| -> Option<String> {
        if at.start >= side.span.start && at.end <= side.span.end {
            return None;
        }
        let mut best: Option<(usize, String)> = None;
        let lets = ck.env.lets.iter().map(|(n, d)| (n, d.span));
        let fns = ck.env.fns.iter().map(|(n, f)| (n, f.body.span));
        for (name, span) in lets.chain(fns) {
            let len = span.end.saturating_sub(span.start);
            if span.start <= at.start
                && at.end <= span.end
                && best.as_ref().is_none_or(|b| len < b.0)
            {
                best = Some((len, name.clone()));
            }
        }
        best.map(|b| b.1)
    };
    let mut out = Vec::new();
    let n = count(&inlined, &is_sign);
    for k in 0..n.min(MAX_SIGN_VARIANTS) {
        let mut desc = None;
        let e = rewrite_nth(&inlined, k, &is_sign, &mut |e| {
            let (term, how, flipped) = match &e.kind {
                ExprKind::Neg(x) => (&**x, SignSlip::Negation, (**x).clone()),
                ExprKind::Binary { op, lhs: a, rhs: b } => {
                    let (how, other) = if *op == BinOp::Sub {
                        (SignSlip::Minus, BinOp::Add)
                    } else {
                        (SignSlip::Plus, BinOp::Sub)
                    };
                    let f = wrap(
                        ExprKind::Binary {
                            op: other,
                            lhs: a.clone(),
                            rhs: b.clone(),
                        },
                        e,
                    );
                    (&**b, how, f)
                }
                _ => return e.clone(),
            };
            let text = crate::lang::to_source(term);
            // A term that a substitution copied (a function's argument used twice) is written
            // once: flipping one copy is no slip an author can make.
            if terms.iter().filter(|(_, _, s)| *s == term.span).count() > 1 {
                return e.clone();
            }
            let mut same: Vec<crate::lang::Span> = terms
                .iter()
                .filter(|(h, t, _)| *h == how && *t == text)
                .map(|(_, _, s)| *s)
                .collect();
            same.sort_by_key(|s| (s.start, s.end));
            let nth = same
                .iter()
                .position(|s| *s == term.span)
                .map_or(1, |i| i + 1);
            let def = within(term.span);
            // In a function's body, the term as written there (its parameters, not the
            // arguments of this call).
            let shown = def
                .as_ref()
                .and_then(|d| ck.env.fns.get(d))
                .and_then(|f| find_span(&f.body, term.span))
                .unwrap_or_else(|| term.clone());
            let place = (same.len() > 1 || def.is_some()).then(|| {
                let lc = map.line_col(term.span.start);
                TermPlace {
                    nth,
                    of: same.len(),
                    within: def,
                    line: lc.line,
                    column: lc.col,
                }
            });
            desc = Some(HintKind::Sign {
                term: placeless(&shown),
                written: how,
                side: which,
                place,
            });
            flipped
        });
        if let Some(hint) = desc {
            out.push(Variant {
                expr: e,
                on_left: which == Side::Left,
                hint,
            });
        }
    }
    out
}

/// `inverse(q) = q*` (or `q⁻¹`) without `assume |q| = 1`: the step is re-checked with `q`
/// replaced by `q/|q|` everywhere (its components by those of `q/|q|`), which holds for every
/// `q ≠ 0` exactly when the step holds for every unit `q`. The hint names the assumption.
fn inverse_unit(ck: &mut Checker<'_>, lhs: &Expr, rhs: &Expr) -> Vec<Hint> {
    let mut inverted: Vec<String> = Vec::new();
    let mut names: Vec<Expr> = Vec::new();
    let mut find_inv = |e: &Expr| {
        let arg = match &e.kind {
            ExprKind::Call {
                func: Func::Inverse,
                args,
            } => args.first(),
            ExprKind::Pow { base, exp } if *exp < 0 => Some(&**base),
            _ => None,
        };
        if let Some(
            a @ Expr {
                kind: ExprKind::Name(n),
                ..
            },
        ) = arg
        {
            if !inverted.contains(n) {
                inverted.push(n.clone());
                names.push(placeless(a));
            }
        }
    };
    visit(lhs, &mut find_inv);
    visit(rhs, &mut find_inv);
    let mut out = Vec::new();
    for (q, name) in inverted.into_iter().zip(names) {
        if ck.env.decls.get(&q) != Some(&crate::lang::DeclKind::Quaternion)
            || ck.sec.units.iter().any(|(shown, _)| *shown == q)
        {
            continue;
        }
        let l = normalize(lhs, &q);
        let r = normalize(rhs, &q);
        if holds(ck, &l, &r) {
            out.push(Hint::new(
                HintKind::InverseOfUnit {
                    quaternion: name.clone(),
                },
                Some(super::trace::unit_assumption(&name)),
                lhs.clone(),
                rhs.clone(),
            ));
        }
    }
    out
}

/// `e` with the quaternion `q` replaced by `q/|q|`, and `q_v`, `q_w`, `q_x`… by its parts.
fn normalize(e: &Expr, q: &str) -> Expr {
    let mentions = |e: &Expr| match &e.kind {
        ExprKind::Name(n) => n == q || n.strip_prefix(q).is_some_and(|r| r.starts_with('_')),
        _ => false,
    };
    rewrite_all(e, &mentions, &mut |e| {
        let name = |n: &str| wrap(ExprKind::Name(n.to_string()), e);
        let unit = wrap(
            ExprKind::Binary {
                op: BinOp::Div,
                lhs: Box::new(name(q)),
                rhs: Box::new(wrap(
                    ExprKind::Norm {
                        arg: Box::new(name(q)),
                        style: crate::lang::NormStyle::Single,
                    },
                    e,
                )),
            },
            e,
        );
        let call = |func: Func, args: Vec<Expr>| wrap(ExprKind::Call { func, args }, e);
        let axis = |i: usize| {
            let mut items = vec![number(int(0), e), number(int(0), e), number(int(0), e)];
            if let Some(x) = items.get_mut(i) {
                *x = number(int(1), e);
            }
            wrap(ExprKind::Vector(items), e)
        };
        let ExprKind::Name(n) = &e.kind else {
            return e.clone();
        };
        match n.strip_prefix(q).and_then(|r| r.strip_prefix('_')) {
            None => unit,
            Some("w") => call(Func::Scalar, vec![unit]),
            Some("v") => call(Func::Vector, vec![unit]),
            Some(c @ ("x" | "y" | "z")) => {
                let i = match c {
                    "x" => 0,
                    "y" => 1,
                    _ => 2,
                };
                call(Func::Dot, vec![call(Func::Vector, vec![unit]), axis(i)])
            }
            Some(_) => e.clone(),
        }
    })
}

/// Calls `f` on every node of `e`, in preorder.
fn visit(e: &Expr, f: &mut dyn FnMut(&Expr)) {
    f(e);
    crate::lang::eval::for_each_child(e, &mut |c| visit(c, f));
}

/// A copy of `e` with every node that satisfies `pred` (outermost first, not inside one
/// another) replaced by `f(node)`.
fn rewrite_all(e: &Expr, pred: &dyn Fn(&Expr) -> bool, f: &mut dyn FnMut(&Expr) -> Expr) -> Expr {
    let n = count(e, pred);
    let mut out = e.clone();
    // Rewriting the last match first keeps the preorder numbers of the earlier ones.
    for k in (0..n).rev() {
        out = rewrite_nth(&out, k, pred, f);
    }
    out
}

fn wrap(kind: ExprKind, like: &Expr) -> Expr {
    Expr::new(kind, like.span)
}

#[cfg(test)]
mod tests {
    use super::{find, holds};
    use crate::check::testing;
    use crate::check::trace::{HintKind, Side};

    #[test]
    fn a_product_in_the_other_order_is_found_and_its_rewrite_holds() {
        let src = "quaternion p, q\nclaim (p q)* = p* q*\n";
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        let s = testing::claim(&file, 0);
        testing::enter(&mut ck, s.st);
        assert!(!holds(&mut ck, s.lhs, s.rhs));
        let found = find(&mut ck, s.lhs, s.rhs, None);
        let h = found
            .iter()
            .find(|h| matches!(h.kind, HintKind::ProductOrder { .. }))
            .unwrap_or_else(|| panic!("no product-order hint among {found:?}"));
        let HintKind::ProductOrder { a, b, side } = &h.kind else {
            unreachable!()
        };
        assert_eq!(*side, Side::Right);
        assert_eq!(
            (crate::lang::to_source(a), crate::lang::to_source(b)),
            ("p*".to_string(), "q*".to_string())
        );
        assert_eq!(crate::lang::to_source(&h.rewrite.rhs), "q* p*");
        assert!(holds(&mut ck, &h.rewrite.lhs, &h.rewrite.rhs));
    }

    #[test]
    fn every_hint_found_is_a_step_that_holds() {
        let src = "quaternion q\nvector v\nangle θ\nclaim q v q* = q* v q\nclaim R_z(θ) = R_z(-θ)\nclaim sin(2 θ) = sin(θ) cos(θ)\nclaim cos(θ/2)^2 = (1 - cos(θ))/2\n";
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        for k in 0..4 {
            let s = testing::claim(&file, k);
            testing::enter(&mut ck, s.st);
            let found = find(&mut ck, s.lhs, s.rhs, None);
            assert!(!found.is_empty(), "no hint for claim {k}");
            for h in &found {
                if h.rewrite.assume.is_none() {
                    assert!(holds(&mut ck, &h.rewrite.lhs, &h.rewrite.rhs), "{h:?}");
                }
            }
        }
    }

    #[test]
    fn no_hint_is_made_up_for_an_unrelated_claim() {
        let src = "scalar x, y\nclaim x + y = 3 x y + 7\n";
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        let s = testing::claim(&file, 0);
        testing::enter(&mut ck, s.st);
        assert_eq!(find(&mut ck, s.lhs, s.rhs, None), []);
    }
}
