//! Printing expressions: in source notation with minimal parentheses ([`to_source`]), and as
//! a fully parenthesised S-expression (the `Display` impl of [`Expr`], used by tests).
//!
//! [`to_source`] prints what the parser reads back as the same tree (spans aside): products
//! by juxtaposition, `q*`, `×`, `·`, `√2`, `sin θ`, `sin²(θ/2)`, superscript powers. It adds a
//! few parentheses beyond the minimum where the minimal form would mislead a reader: a
//! negated operand of `+`, `-`, `/`, `·` or `×` is parenthesised (`a × (-b)`), and a
//! function written without parentheses is not used before `/`, `·`, `×` or a postfix
//! operator (`sin(θ)/2`, not `sin θ/2`).

use super::ast::{BinOp, Cond, CondKind, Expr, ExprKind, Func, NormStyle};
use super::spec::Notation;
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use std::fmt;

/// The most fractional digits a number is printed with as a decimal; beyond that it is
/// printed as a fraction `n/d`.
const MAX_DECIMALS: usize = 30;

/// Where an expression may be printed as a function without parentheses (`sin θ`, `√2`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Bare {
    /// Neither form.
    No,
    /// Only `√x`.
    Sqrt,
    /// Both `√x` and `sin θ`.
    All,
}

#[derive(Clone, Copy, Debug)]
struct Ctx {
    /// The loosest precedence that needs no parentheses here.
    min: Prec,
    /// The innermost enclosing norm, whose bar a juxtaposed operand must not start with.
    bar: Option<NormStyle>,
    /// Which functions may be written without parentheses here.
    bare: Bare,
    /// Whether this is the operand of a postfix operator.
    postfix: bool,
}

const TOP: Ctx = Ctx {
    min: Prec::Top,
    bar: None,
    bare: Bare::All,
    postfix: false,
};

/// Prints an expression in source notation with minimal parentheses.
pub fn to_source(e: &Expr) -> String {
    go(e, TOP)
}

/// The decimal form of a rational with a terminating expansion (`0.25`), if it has one with
/// at most [`MAX_DECIMALS`] digits.
fn decimal(n: &BigRational) -> Option<String> {
    let mut den = n.denom().clone();
    let two = BigInt::from(2);
    let five = BigInt::from(5);
    let (mut twos, mut fives) = (0usize, 0usize);
    while den.is_even() && !den.is_zero() {
        den /= &two;
        twos += 1;
    }
    while (&den % &five).is_zero() && !den.is_zero() {
        den /= &five;
        fives += 1;
    }
    if !den.is_one() {
        return None;
    }
    let digits = twos.max(fives);
    if digits > MAX_DECIMALS {
        return None;
    }
    let mut scale = BigInt::one();
    for _ in 0..digits {
        scale *= 10;
    }
    let scaled = (n.numer().abs() * scale) / n.denom();
    let mut s = scaled.to_string();
    while s.len() <= digits {
        s.insert(0, '0');
    }
    let point = s.len() - digits;
    if digits > 0 {
        s.insert(point, '.');
    }
    if n.is_negative() {
        s.insert(0, '-');
    }
    Some(s)
}

/// A number as source text: an integer, a decimal, or `n/d`.
pub fn number_text(n: &BigRational) -> String {
    if n.is_integer() {
        return n.numer().to_string();
    }
    decimal(n).unwrap_or_else(|| format!("{}/{}", n.numer(), n.denom()))
}

fn superscript(n: i64) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            '9' => '⁹',
            other => other,
        })
        .collect()
}

/// How tightly the outermost form of an expression binds, loosest first: an operand that binds
/// more loosely than its place requires is parenthesised. The one table of the source printer
/// and of the typeset layout (`render::math`), which differ only in how a number or a quotient
/// is written (`1/3` in source, a fraction when typeset).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Prec {
    /// Any expression: the top, inside parentheses, an argument or an item of a list.
    Top,
    /// `a + b`, `a - b`.
    Sum,
    /// `a b`, `a / b`.
    Prod,
    /// `-a`, and a negative number.
    Neg,
    /// `a · b`, `a × b`.
    DotX,
    /// The postfix forms `a²`, `q*`, `Mᵀ`, `45°`, `M[r, c]`.
    Post,
    /// Names, numbers, calls, norms, brackets.
    Atom,
}

/// The precedence of the outermost form of `e` as the grammar binds it: a number literal is an
/// atom unless it is negative, and a quotient is a product.
pub(crate) fn precedence(e: &Expr) -> Prec {
    match &e.kind {
        ExprKind::Number(n) if n.is_negative() => Prec::Neg,
        ExprKind::Binary { op, .. } => match op {
            BinOp::Add | BinOp::Sub => Prec::Sum,
            BinOp::Mul | BinOp::Div => Prec::Prod,
            BinOp::Dot | BinOp::Cross => Prec::DotX,
        },
        ExprKind::Neg(_) => Prec::Neg,
        ExprKind::Pow { .. }
        | ExprKind::Conj(_)
        | ExprKind::Transpose(_)
        | ExprKind::Degrees(_)
        | ExprKind::Index { .. } => Prec::Post,
        ExprKind::If { .. } => Prec::Top,
        _ => Prec::Atom,
    }
}

/// The precedence of `e` in source form: a number that needs a fraction (`1/3`) is a product.
fn prec(e: &Expr) -> Prec {
    match &e.kind {
        ExprKind::Number(n) if !n.is_negative() && !n.is_integer() && decimal(n).is_none() => {
            Prec::Prod
        }
        _ => precedence(e),
    }
}

/// Whether a function argument is simple enough to write without parentheses.
fn simple(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Name(_) | ExprKind::Pi | ExprKind::Unit(_) => true,
        ExprKind::Number(_) => prec(e) == Prec::Atom,
        ExprKind::Degrees(inner) => {
            matches!(inner.kind, ExprKind::Number(_)) && prec(inner) == Prec::Atom
        }
        _ => false,
    }
}

fn list(items: &[Expr]) -> String {
    items
        .iter()
        .map(|e| go(e, TOP))
        .collect::<Vec<_>>()
        .join(", ")
}

fn bar_char(style: NormStyle) -> char {
    match style {
        NormStyle::Single => '|',
        NormStyle::Double => '‖',
    }
}

fn go(e: &Expr, ctx: Ctx) -> String {
    if prec(e) < ctx.min {
        return format!("({})", go(e, TOP));
    }
    let sub = |min: Prec, bare: Bare| Ctx {
        min,
        bar: ctx.bar,
        bare,
        postfix: false,
    };
    let post = Ctx {
        min: Prec::Post,
        bar: ctx.bar,
        bare: Bare::No,
        postfix: true,
    };
    match &e.kind {
        ExprKind::Number(n) => number_text(n),
        ExprKind::Pi => "π".to_string(),
        ExprKind::Unit(u) => u.as_str().to_string(),
        ExprKind::Name(n) => n.clone(),
        ExprKind::Neg(a) => format!("-{}", go(a, sub(Prec::DotX, ctx.bare))),
        ExprKind::Binary { op, lhs, rhs } => {
            let neg_min = |r: &Expr, min: Prec| {
                if prec(r) == Prec::Neg {
                    Prec::DotX
                } else {
                    min
                }
            };
            match op {
                BinOp::Add | BinOp::Sub => {
                    let l = go(lhs, sub(Prec::Sum, Bare::All));
                    let r = go(rhs, sub(neg_min(rhs, Prec::Prod), ctx.bare));
                    let sym = if *op == BinOp::Add { '+' } else { '-' };
                    format!("{l} {sym} {r}")
                }
                BinOp::Mul => {
                    // A `·` or `×` operand of juxtaposition is parenthesised for the reader,
                    // as the lecture writes `(u · p_v) u`, although `·` binds tighter.
                    let l_min = if prec(lhs) == Prec::DotX {
                        Prec::Post
                    } else {
                        Prec::Prod
                    };
                    let l = go(lhs, sub(l_min, Bare::All));
                    let mut r = go(rhs, sub(Prec::Post, ctx.bare));
                    if let Some(style) = ctx.bar {
                        if r.starts_with(bar_char(style)) {
                            r = format!("({r})");
                        }
                    }
                    format!("{l} {r}")
                }
                BinOp::Div => {
                    let l = go(lhs, sub(Prec::Prod, ctx.bare.min(Bare::Sqrt)));
                    let r = go(rhs, sub(Prec::DotX, ctx.bare));
                    format!("{l}/{r}")
                }
                BinOp::Dot | BinOp::Cross => {
                    let l = go(lhs, sub(Prec::DotX, Bare::Sqrt));
                    let r = go(rhs, sub(Prec::Post, Bare::Sqrt));
                    let sym = if *op == BinOp::Dot { '·' } else { '×' };
                    format!("{l} {sym} {r}")
                }
            }
        }
        ExprKind::Pow { base, exp } => {
            if let ExprKind::Call { func, args } = &base.kind {
                if let (true, true, [arg]) = (func.is_trig(), *exp > 0, args.as_slice()) {
                    let name = format!("{}{}", func.name(), superscript(*exp));
                    return if simple(arg) && ctx.bare == Bare::All && !ctx.postfix {
                        format!("{name}{}", go(arg, TOP))
                    } else {
                        format!("{name}({})", go(arg, TOP))
                    };
                }
            }
            let b = go(base, post);
            let b = if matches!(base.kind, ExprKind::Pow { .. }) {
                format!("({b})")
            } else {
                b
            };
            format!("{b}{}", superscript(*exp))
        }
        ExprKind::Conj(a) => format!("{}*", go(a, post)),
        ExprKind::Transpose(a) => format!("{}^T", go(a, post)),
        ExprKind::Degrees(a) => format!("{}°", go(a, post)),
        ExprKind::Index { base, indices } => {
            // `a*[1]` would read as an infix `*`, so a conjugate is parenthesised here.
            let b = go(base, post);
            let b = if b.ends_with('*') {
                format!("({b})")
            } else {
                b
            };
            format!("{b}[{}]", list(indices))
        }
        ExprKind::Norm { arg, style } => {
            let c = bar_char(*style);
            let inner = go(
                arg,
                Ctx {
                    min: Prec::Top,
                    bar: Some(*style),
                    bare: Bare::All,
                    postfix: false,
                },
            );
            if inner.starts_with(['|', '‖']) || inner.ends_with(['|', '‖']) {
                format!("{c} {inner} {c}")
            } else {
                format!("{c}{inner}{c}")
            }
        }
        ExprKind::Call { func, args } => call(*func, args, ctx),
        ExprKind::Quat(parts) => format!("({})", list(parts.as_slice())),
        ExprKind::QuatParts { vector, scalar } => {
            format!("({}, {})", go(vector, TOP), go(scalar, TOP))
        }
        ExprKind::Vector(items) => format!("[{}]", list(items)),
        ExprKind::Str(t) => format!("\"{}\"", t.replace('\\', "\\\\").replace('"', "\\\"")),
        ExprKind::Matrix(rows) => {
            let rows: Vec<String> = rows.iter().map(|r| format!("[{}]", list(r))).collect();
            format!("[{}]", rows.join(", "))
        }
        ExprKind::Apply { name, args, .. } => format!("{}({})", name.name, list(args)),
        ExprKind::If { cond, then, els } => format!(
            "if {} then {} else {}",
            cond_to_source(cond),
            go(then, TOP),
            go(els, TOP)
        ),
    }
}

/// Prints a condition of `if` in source notation: `not` binds tightest, then `and`, then `or`;
/// a side that is itself an `if` is parenthesised.
pub fn cond_to_source(c: &Cond) -> String {
    // 0: an `or`, 1: an `and`, 2: `not` or a relation.
    fn level(c: &Cond) -> u8 {
        match c.kind {
            CondKind::Or(..) => 0,
            CondKind::And(..) => 1,
            _ => 2,
        }
    }
    fn at(c: &Cond, min: u8) -> String {
        if level(c) < min {
            format!("({})", cond_to_source(c))
        } else {
            cond_to_source(c)
        }
    }
    let side = |e: &Expr| {
        if matches!(e.kind, ExprKind::If { .. }) {
            format!("({})", go(e, TOP))
        } else {
            go(e, TOP)
        }
    };
    match &c.kind {
        CondKind::Rel { rel, lhs, rhs } => format!("{} {} {}", side(lhs), rel.as_str(), side(rhs)),
        CondKind::And(a, b) => format!("{} and {}", at(a, 1), at(b, 2)),
        CondKind::Or(a, b) => format!("{} or {}", at(a, 0), at(b, 1)),
        CondKind::Not(a) => format!("not {}", at(a, 2)),
    }
}

fn call(func: Func, args: &[Expr], ctx: Ctx) -> String {
    let sqrt = func.spec().notation == Notation::Root;
    if let [arg] = args {
        if (sqrt || func.is_trig()) && simple(arg) {
            let bare = if sqrt {
                format!("√{}", go(arg, TOP))
            } else {
                format!("{} {}", func.name(), go(arg, TOP))
            };
            let needed = if sqrt { Bare::Sqrt } else { Bare::All };
            if ctx.bare >= needed && !ctx.postfix {
                return bare;
            }
            if ctx.postfix {
                return format!("({bare})");
            }
        }
    }
    let name = if sqrt { "√" } else { func.name() };
    format!("{name}({})", list(args))
}

impl fmt::Display for Expr {
    /// A fully parenthesised S-expression: `(* (cos θ) p_v)`, `(star q)`, `(^ x 2)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let join = |items: &[Expr]| {
            items
                .iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        };
        match &self.kind {
            ExprKind::Number(n) => {
                if n.is_integer() {
                    write!(f, "{}", n.numer())
                } else {
                    write!(f, "{}/{}", n.numer(), n.denom())
                }
            }
            ExprKind::Pi => write!(f, "π"),
            ExprKind::Unit(u) => write!(f, "{}", u.as_str()),
            ExprKind::Name(n) => write!(f, "{n}"),
            ExprKind::Neg(a) => write!(f, "(neg {a})"),
            ExprKind::Binary { op, lhs, rhs } => {
                let sym = match op {
                    BinOp::Add => "+",
                    BinOp::Sub => "-",
                    BinOp::Mul => "*",
                    BinOp::Div => "/",
                    BinOp::Dot => "·",
                    BinOp::Cross => "×",
                };
                write!(f, "({sym} {lhs} {rhs})")
            }
            ExprKind::Pow { base, exp } => write!(f, "(^ {base} {exp})"),
            ExprKind::Conj(a) => write!(f, "(star {a})"),
            ExprKind::Transpose(a) => write!(f, "(^T {a})"),
            ExprKind::Degrees(a) => write!(f, "(° {a})"),
            ExprKind::Index { base, indices } => write!(f, "(index {base} {})", join(indices)),
            ExprKind::Norm { arg, style } => match style {
                NormStyle::Single => write!(f, "(| {arg})"),
                NormStyle::Double => write!(f, "(‖ {arg})"),
            },
            ExprKind::Call { func, args } => write!(f, "({} {})", func.name(), join(args)),
            ExprKind::Quat(parts) => write!(f, "(quat {})", join(parts.as_slice())),
            ExprKind::QuatParts { vector, scalar } => write!(f, "(quat {vector} {scalar})"),
            ExprKind::Vector(items) => write!(f, "[{}]", join(items)),
            ExprKind::Str(t) => write!(f, "{t:?}"),
            ExprKind::Matrix(rows) => {
                let rows: Vec<String> = rows.iter().map(|r| format!("[{}]", join(r))).collect();
                write!(f, "[{}]", rows.join(" "))
            }
            ExprKind::Apply { name, args, .. } => write!(f, "(apply {} {})", name.name, join(args)),
            ExprKind::If { cond, then, els } => {
                write!(f, "(if {} {then} {els})", cond_sexpr(cond))
            }
        }
    }
}

/// A condition as a fully parenthesised S-expression: `(and (> x 0) (not (= y 1)))`.
fn cond_sexpr(c: &Cond) -> String {
    match &c.kind {
        CondKind::Rel { rel, lhs, rhs } => format!("({} {lhs} {rhs})", rel.as_str()),
        CondKind::And(a, b) => format!("(and {} {})", cond_sexpr(a), cond_sexpr(b)),
        CondKind::Or(a, b) => format!("(or {} {})", cond_sexpr(a), cond_sexpr(b)),
        CondKind::Not(a) => format!("(not {})", cond_sexpr(a)),
    }
}
