//! Static analysis of expressions: the angle coefficients of a trigonometric argument, the
//! denominators that fix each angle's base, and the names an expression mentions.

use super::ast::{for_each_child, BinOp, DeclKind, Expr, ExprKind};
use super::env::Env;
use super::spec::{ArgKind, Roots};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use std::collections::{BTreeMap, HashMap};

/// The key under which [`angle_coefficients`] (and so the statement's angle scan) records
/// the coefficient of π of an angle's constant part; no name can be written so.
pub const PI_KEY: &str = "π";

/// Syntactic scan of an angle expression: the coefficient of each angle name when the
/// expression is a rational combination of names, numbers and π (`θ/2`, `α + γ`, `2θ`).
pub fn angle_coefficients(
    e: &Expr,
    env: &Env,
    depth: usize,
) -> Option<BTreeMap<String, BigRational>> {
    coefficients(e, env, depth, false)
}

/// `a + b t` for an expression affine in one scalar `t` that `is_free` accepts (`t`, `2 t`,
/// `1 - t`, `(1 - t)/2`), with `b ≠ 0`: `(t, a, b)`.
pub fn affine_in_scalar(
    e: &Expr,
    is_free: &dyn Fn(&str) -> bool,
) -> Option<(String, BigRational, BigRational)> {
    fn go(
        e: &Expr,
        is_free: &dyn Fn(&str) -> bool,
        depth: usize,
    ) -> Option<(Option<String>, BigRational, BigRational)> {
        if depth > 16 {
            return None;
        }
        let combine = |x: (Option<String>, BigRational, BigRational),
                       y: (Option<String>, BigRational, BigRational),
                       sign: i64| {
            let t = match (x.0, y.0) {
                (Some(a), Some(b)) if a != b => return None,
                (a, b) => a.or(b),
            };
            let k = BigRational::from_integer(sign.into());
            Some((t, x.1 + &k * y.1, x.2 + k * y.2))
        };
        match &e.kind {
            ExprKind::Number(q) => Some((None, q.clone(), BigRational::zero())),
            ExprKind::Name(n) if is_free(n) => {
                Some((Some(n.clone()), BigRational::zero(), BigRational::one()))
            }
            ExprKind::Neg(x) => {
                let (t, a, b) = go(x, is_free, depth + 1)?;
                Some((t, -a, -b))
            }
            ExprKind::Binary {
                op: op @ (BinOp::Add | BinOp::Sub),
                lhs,
                rhs,
            } => {
                let x = go(lhs, is_free, depth + 1)?;
                let y = go(rhs, is_free, depth + 1)?;
                combine(x, y, if *op == BinOp::Add { 1 } else { -1 })
            }
            ExprKind::Binary {
                op: BinOp::Mul,
                lhs,
                rhs,
            } => {
                let x = go(lhs, is_free, depth + 1)?;
                let y = go(rhs, is_free, depth + 1)?;
                match (&x.0, &y.0) {
                    (Some(_), Some(_)) => None,
                    (None, _) => Some((y.0, &x.1 * y.1, x.1 * y.2)),
                    (_, None) => Some((x.0, &y.1 * x.1, y.1 * x.2)),
                }
            }
            ExprKind::Binary {
                op: BinOp::Div,
                lhs,
                rhs,
            } => {
                let k = rational_literal(rhs)?;
                if k.is_zero() {
                    return None;
                }
                let (t, a, b) = go(lhs, is_free, depth + 1)?;
                Some((t, a / &k, b / k))
            }
            _ => None,
        }
    }
    let (t, a, b) = go(e, is_free, 0)?;
    let t = t?;
    (!b.is_zero()).then_some((t, a, b))
}

/// The coefficients of `t A` for a declared scalar `t` (a name with no `let`; with
/// `ignore_subst` also one that a substitution replaces, as inside `diff(…, t)`, where it is
/// free) and an angle expression `A`: each angle `θ` of `A` becomes `t·θ` and π becomes `t·π`.
fn scaled_coefficients(
    t: &Expr,
    a: &Expr,
    env: &Env,
    depth: usize,
    ignore_subst: bool,
) -> Option<BTreeMap<String, BigRational>> {
    let is_free = |n: &str| {
        env.decls.get(n) == Some(&DeclKind::Scalar)
            && !env.lets.contains_key(n)
            && (ignore_subst || !env.substs.iter().any(|(k, _)| k == n))
    };
    let (n, ka, kb) = affine_in_scalar(t, &is_free)?;
    let m = coefficients(a, env, depth + 1, ignore_subst)?;
    if m.is_empty() || m.keys().any(|k| k.contains('·')) {
        return None;
    }
    // (a + b t) A = a A + b (t A).
    let mut out: BTreeMap<String, BigRational> = BTreeMap::new();
    for (k, v) in m {
        if !ka.is_zero() {
            *out.entry(k.clone()).or_insert_with(BigRational::zero) += &ka * &v;
        }
        out.insert(crate::exact::ctx::scaled_angle_name(&n, &k), &kb * v);
    }
    out.retain(|_, v| !v.is_zero());
    Some(out)
}

fn coefficients(
    e: &Expr,
    env: &Env,
    depth: usize,
    ignore_subst: bool,
) -> Option<BTreeMap<String, BigRational>> {
    let angle_coefficients =
        |e: &Expr, env: &Env, depth: usize| coefficients(e, env, depth, ignore_subst);
    if depth > 16 {
        return None;
    }
    let num = |e: &Expr| -> Option<BigRational> {
        match &e.kind {
            ExprKind::Number(q) => Some(q.clone()),
            ExprKind::Neg(x) => match &x.kind {
                ExprKind::Number(q) => Some(-q.clone()),
                _ => None,
            },
            _ => None,
        }
    };
    match &e.kind {
        ExprKind::Name(n) => {
            if let Some(l) = env.lets.get(n) {
                return angle_coefficients(l, env, depth + 1);
            }
            if let Some((_, s)) = env.substs.iter().rev().find(|(k, _)| k == n) {
                return angle_coefficients(s, env, depth + 1);
            }
            if env.decls.get(n) == Some(&DeclKind::Angle) {
                return Some([(n.clone(), BigRational::one())].into_iter().collect());
            }
            Some(BTreeMap::new())
        }
        // The constant part is recorded under [`PI_KEY`] as its coefficient of π, so that the
        // scan also sees the denominators of numeric angles.
        ExprKind::Pi => Some(
            [(PI_KEY.to_string(), BigRational::one())]
                .into_iter()
                .collect(),
        ),
        ExprKind::Degrees(x) => Some(match rational_literal(x) {
            Some(q) if !q.is_zero() => [(
                PI_KEY.to_string(),
                q / BigRational::from_integer(BigInt::from(180)),
            )]
            .into_iter()
            .collect(),
            _ => BTreeMap::new(),
        }),
        ExprKind::Number(_) => Some(BTreeMap::new()),
        ExprKind::Neg(x) => angle_coefficients(x, env, depth + 1)
            .map(|m| m.into_iter().map(|(k, v)| (k, -v)).collect()),
        ExprKind::Binary {
            op: BinOp::Add | BinOp::Sub,
            lhs,
            rhs,
        } => {
            let mut a = angle_coefficients(lhs, env, depth + 1)?;
            let b = angle_coefficients(rhs, env, depth + 1)?;
            let sub = matches!(e.kind, ExprKind::Binary { op: BinOp::Sub, .. });
            for (k, v) in b {
                let x = a.entry(k).or_insert_with(BigRational::zero);
                if sub {
                    *x -= v;
                } else {
                    *x += v;
                }
            }
            Some(a)
        }
        ExprKind::Binary {
            op: BinOp::Mul,
            lhs,
            rhs,
        } => {
            if let Some(m) = scaled_coefficients(lhs, rhs, env, depth, ignore_subst)
                .or_else(|| scaled_coefficients(rhs, lhs, env, depth, ignore_subst))
            {
                return Some(m);
            }
            if let Some(k) = num(lhs) {
                return angle_coefficients(rhs, env, depth + 1)
                    .map(|m| m.into_iter().map(|(n, v)| (n, v * &k)).collect());
            }
            if let Some(k) = num(rhs) {
                return angle_coefficients(lhs, env, depth + 1)
                    .map(|m| m.into_iter().map(|(n, v)| (n, v * &k)).collect());
            }
            // A product of two rationals or a numeric ratio such as (1/2) θ.
            let a = angle_coefficients(lhs, env, depth + 1)?;
            let b = angle_coefficients(rhs, env, depth + 1)?;
            if a.is_empty() {
                let k = rational_literal(lhs)?;
                return Some(b.into_iter().map(|(n, v)| (n, v * &k)).collect());
            }
            if b.is_empty() {
                let k = rational_literal(rhs)?;
                return Some(a.into_iter().map(|(n, v)| (n, v * &k)).collect());
            }
            None
        }
        ExprKind::Binary {
            op: BinOp::Div,
            lhs,
            rhs,
        } => {
            let k = rational_literal(rhs)?;
            if k.is_zero() {
                return None;
            }
            angle_coefficients(lhs, env, depth + 1)
                .map(|m| m.into_iter().map(|(n, v)| (n, v / &k)).collect())
        }
        // A user function's value is its body after substitution.
        ExprKind::Apply {
            expansion: Some(body),
            ..
        } => angle_coefficients(body, env, depth + 1),
        _ => None,
    }
}

fn rational_literal(e: &Expr) -> Option<BigRational> {
    match &e.kind {
        ExprKind::Number(q) => Some(q.clone()),
        ExprKind::Neg(x) => rational_literal(x).map(|q| -q),
        ExprKind::Binary {
            op: BinOp::Div,
            lhs,
            rhs,
        } => {
            let a = rational_literal(lhs)?;
            let b = rational_literal(rhs)?;
            (!b.is_zero()).then(|| a / b)
        }
        ExprKind::Binary {
            op: BinOp::Mul,
            lhs,
            rhs,
        } => Some(rational_literal(lhs)? * rational_literal(rhs)?),
        _ => None,
    }
}

/// Collects, for every angle, the least common multiple of the denominators of its
/// coefficients in trigonometric arguments (halved inside `axis_angle`).
pub fn scan_angle_denominators(e: &Expr, env: &Env, out: &mut HashMap<String, BigInt>) {
    scan_dens(
        e,
        env,
        &mut |n, c| {
            let d = c.denom().abs();
            let e = out.entry(n.to_string()).or_insert_with(BigInt::one);
            *e = num_integer::Integer::lcm(&*e, &d);
        },
        false,
        0,
    );
}

/// Collects the constant parts (coefficients of π) of the trigonometric arguments the same
/// scan sees, halved where it halves them: the numeric angles a statement writes out.
pub fn scan_constant_angles(e: &Expr, env: &Env, out: &mut Vec<BigRational>) {
    scan_dens(
        e,
        env,
        &mut |n, c| {
            if n == PI_KEY && !out.contains(c) {
                out.push(c.clone());
            }
        },
        false,
        0,
    );
}

/// The scan, `half` inside a square root or an extraction from a matrix (whose square roots of
/// `1 + cos θ`-like values are exact only with the half angle as base), following `let`s there;
/// `rec` receives each name (or [`PI_KEY`]) with its coefficient.
fn scan_dens(e: &Expr, env: &Env, out: &mut dyn FnMut(&str, &BigRational), half: bool, depth: u32) {
    // `depth` counts the `let`s followed, so a definition in terms of itself ends.
    if depth > 16 {
        return;
    }
    let mut record = |m: &BTreeMap<String, BigRational>, halve: bool| {
        for (n, c) in m {
            let c = if halve {
                c / BigRational::from_integer(BigInt::from(2))
            } else {
                c.clone()
            };
            out(n, &c);
        }
    };
    match &e.kind {
        ExprKind::Call { func, args } => {
            let spec = func.spec();
            // The angles the function takes the cosine and sine of, halved where it halves
            // them. A scalar that a substitution replaces is free inside `diff(…, t)`: the
            // angle `t θ` is recorded too.
            let halve = half || spec.halves_angles;
            for (a, kind) in args.iter().zip(spec.args) {
                if *kind != ArgKind::Angle {
                    continue;
                }
                if let Some(m) = angle_coefficients(a, env, 0) {
                    record(&m, halve);
                }
                if let Some(m) = coefficients(a, env, 0, true) {
                    record(&m, halve);
                }
            }
            // `exp(φ u)` takes the cosine and sine of the angle factor φ.
            if *func == super::ast::Func::Exp {
                if let Some(ExprKind::Binary {
                    op: super::ast::BinOp::Mul,
                    lhs,
                    rhs,
                }) = args.first().map(|a| &a.kind)
                {
                    for f in [lhs, rhs] {
                        if let Some(m) = angle_coefficients(f, env, 0) {
                            record(&m, halve);
                        }
                    }
                }
            }
            // A slerp at a parameter t = p/q that the halving of the arc does not reach turns
            // by t times the relative angle of its ends, a multiple of the ends' bases: their
            // angles with q times the denominator.
            if spec.turns_arc {
                if let (Some(q), [q0, q1, ..]) =
                    (slerp_turn_denominator(args.get(2), env), &args[..])
                {
                    let ends = end_denominators([q0, q1], env, half, depth);
                    // Numeric ends are turned by a numeric angle, which the statement names.
                    let symbolic = ends.keys().any(|k| k != PI_KEY);
                    for (n, d) in ends.into_iter().filter(|_| symbolic) {
                        let c = BigRational::new(BigInt::one(), d * &q);
                        out(&n, &c);
                    }
                }
            }
            // A slerp at a declared scalar t turns by t ψ, ψ the half angle of its ends'
            // relative rotation, a combination of the ends' angles (and π) with their
            // denominators: the angles `t·θ` and `t·π` with those denominators.
            if spec.turns_arc {
                if let (Some(ExprKind::Name(t)), [q0, q1, ..]) =
                    (args.get(2).map(|a| &a.kind), &args[..])
                {
                    if env.decls.get(t) == Some(&DeclKind::Scalar) && !env.lets.contains_key(t) {
                        let ends = end_denominators([q0, q1], env, half, depth);
                        for (n, d) in ends {
                            if n.contains('·') {
                                continue;
                            }
                            let name = crate::exact::ctx::scaled_angle_name(t, &n);
                            out(&name, &BigRational::new(BigInt::one(), d));
                        }
                    }
                }
            }
            let inner_half = half || spec.roots == Roots::OfArguments;
            for a in args {
                scan_dens(a, env, out, inner_half, depth);
            }
        }
        ExprKind::Norm { arg, .. } => scan_dens(arg, env, out, true, depth),
        ExprKind::Name(n) if half => {
            if let Some(l) = env.lets.get(n) {
                scan_dens(l, env, out, true, depth + 1);
            }
        }
        _ => for_each_child(e, &mut |c| scan_dens(c, env, out, half, depth)),
    }
}

/// The denominator `q` of a constant slerp parameter `t = p/q` that the halving of the arc
/// does not reach (not dyadic, or outside `[0, 1]`), following `let`s.
fn slerp_turn_denominator(t: Option<&Expr>, env: &Env) -> Option<BigInt> {
    let mut t = t?;
    for _ in 0..16 {
        match &t.kind {
            ExprKind::Name(n) => t = env.lets.get(n)?,
            _ => break,
        }
    }
    let v = rational_literal(t)?;
    let q = v.denom().clone();
    let dyadic = (&q & (&q - BigInt::one())).is_zero();
    let inside = !v.is_negative() && v <= BigRational::one();
    (!(dyadic && inside) && q > BigInt::one()).then_some(q)
}

/// The denominators of the angles that the ends of a slerp write (directly and through their
/// `let`s), each angle with the least common multiple of its denominators.
fn end_denominators(
    ends: [&Expr; 2],
    env: &Env,
    half: bool,
    depth: u32,
) -> HashMap<String, BigInt> {
    let mut out: HashMap<String, BigInt> = HashMap::new();
    let mut rec = |n: &str, c: &BigRational| {
        let d = c.denom().abs();
        let e = out.entry(n.to_string()).or_insert_with(BigInt::one);
        *e = num_integer::Integer::lcm(&*e, &d);
    };
    for a in ends {
        scan_dens(a, env, &mut rec, half, depth);
        scan_let_dens(a, env, &mut rec, half, depth);
    }
    out
}

/// The denominators of the `let`s an expression names (and of those they name), as
/// trigonometric arguments would record them; each `let` once.
fn scan_let_dens(
    e: &Expr,
    env: &Env,
    out: &mut dyn FnMut(&str, &BigRational),
    half: bool,
    depth: u32,
) {
    let mut names = Vec::new();
    collect_names(e, &mut names);
    let mut i = 0;
    while i < names.len() && i < 256 {
        if let Some(l) = env.lets.get(&names[i]) {
            scan_dens(l, env, out, half, depth + 1);
            collect_names(l, &mut names);
        }
        i += 1;
    }
}

/// The distinct names (symbols, parts, `let` names) of an expression, in order.
pub fn collect_names(e: &Expr, out: &mut Vec<String>) {
    if let ExprKind::Name(n) = &e.kind {
        if !out.contains(n) {
            out.push(n.clone());
        }
    }
    // A call names its function (so a statement depends on its definition) and is walked as
    // its expansion.
    if let ExprKind::Apply { name, .. } = &e.kind {
        if !out.contains(&name.name) {
            out.push(name.name.clone());
        }
    }
    for_each_child(e, &mut |c| collect_names(c, out));
}
