//! Expressions as formulas: the one typesetting of a proof-language expression (or of text
//! the engine prints, such as an exact value in radical form) as a small layout tree
//! ([`Node`]), which every writer in `render` only writes out (MathML, LaTeX, Markdown's
//! `$…$` math).
//!
//! The tree decides the parentheses once: those the author wrote ([`Expr::grouped`]), and
//! those the precedences of [`to_source`](crate::lang::to_source) need. The notation is the
//! source's: products by juxtaposition, `q*` as a superscript star, `×` and `·`, `sin²θ`,
//! matrices as matrices, and quotients as fractions. Text that does not parse (a float
//! column, `±` in a normal form) is upright text, so every string has a formula.

use crate::lang::ast::{BinOp, Cond, CondKind, Expr, ExprKind, Formula, Func, NormStyle, Rel};
use crate::lang::{number_text, parse_expr, precedence, Prec};
use num_traits::Signed;

/// A layout tree for one formula.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    /// An italic identifier, possibly with a subscript (`p_w`, `q0`).
    Ident {
        /// The letter or name.
        base: String,
        /// The subscript, if any.
        sub: Option<String>,
    },
    /// A number.
    Num(String),
    /// An operator or separator (`+`, `−`, `·`, `×`, `,`).
    Op(String),
    /// A relation (`=`, `≠`, `∼`, `≤` …), drawn with [`Rel::glyph`] and [`Rel::latex`].
    Rel(Rel),
    /// An upright function name (`sin`, `trace`, `axis_angle`).
    Func(String),
    /// A function applied to its argument: `sin θ`, `sin²(θ/2)`, `R_x(α)`, `matrix(q)`. The
    /// head is a [`Node::Func`], a power of one, or an identifier; MathML marks the application
    /// with U+2061 and sets a thin space before a bare argument.
    Apply {
        /// The function.
        head: Box<Node>,
        /// Its argument (parenthesised unless it is a name or a number).
        arg: Box<Node>,
    },
    /// Upright text.
    Text(String),
    /// Juxtaposition of two factors (an invisible product).
    Times,
    /// A sequence.
    Row(Vec<Node>),
    /// Content between two fences (parentheses, bars, brackets).
    Fenced {
        /// The opening fence.
        open: &'static str,
        /// The closing fence.
        close: &'static str,
        /// What is inside.
        inner: Box<Node>,
    },
    /// A fraction.
    Frac(Box<Node>, Box<Node>),
    /// A square root.
    Sqrt(Box<Node>),
    /// A superscript.
    Sup(Box<Node>, Box<Node>),
    /// A subscript.
    Sub(Box<Node>, Box<Node>),
    /// A matrix, row by row, in square brackets.
    Matrix(Vec<Vec<Node>>),
    /// The author's own TeX that quatlab does not read (prose math such as `\mathbb{R}^3`):
    /// LaTeX and Markdown set it as written where it is safe to
    /// ([`crate::render::math::tex_passes_through`]), MathML and elsewhere as upright text.
    Tex(String),
    /// Cases, one row per branch of an `if`: the value, then its condition (`if x > 0`) or
    /// `otherwise`; a brace on the left.
    Cases(Vec<Vec<Node>>),
}

/// The layout of `text` if it parses as one expression.
pub fn parse_node(text: &str) -> Option<Node> {
    match parse_expr(text.trim()) {
        (Some(e), diags) if diags.is_empty() => Some(node(&e)),
        _ => None,
    }
}

/// The layout of `text`, or upright text when it does not parse.
pub fn node_or_text(text: &str) -> Node {
    parse_node(text).unwrap_or_else(|| Node::Text(text.to_string()))
}

/// A relation `lhs REL rhs` between two sides given as source text.
pub fn relation(lhs: &str, rel: Rel, rhs: &str) -> Node {
    Node::Row(vec![node_or_text(lhs), Node::Rel(rel), node_or_text(rhs)])
}

/// A step of a chain, `REL rhs`, as a formula (the left side is the line before).
pub fn step_node(rel: Rel, rhs: &str) -> Node {
    Node::Row(vec![Node::Rel(rel), node_or_text(rhs)])
}

/// A formula given as source text: an expression, or a chain of expressions joined by ` = `
/// or ` ≠ ` (as in `q = (1, 2, 2, 0)/3`); a side that does not parse is upright text.
pub fn formula(text: &str) -> Node {
    let mut row = Vec::new();
    let mut rest = text;
    loop {
        let next = [Rel::Eq, Rel::Ne]
            .iter()
            .filter_map(|&r| {
                let sep = format!(" {} ", r.as_str());
                rest.find(&sep).map(|i| (i, sep.len(), r))
            })
            .min_by_key(|&(i, _, _)| i);
        match next {
            Some((i, len, r)) => {
                row.push(node_or_text(&rest[..i]));
                row.push(Node::Rel(r));
                rest = &rest[i + len..];
            }
            None => {
                row.push(node_or_text(rest));
                break;
            }
        }
    }
    if row.len() == 1 {
        row.remove(0)
    } else {
        Node::Row(row)
    }
}

/// The layout of an expression.
pub fn node(e: &Expr) -> Node {
    go(e, Prec::Top)
}

/// The layout of a formula: an expression, or a chain of relations (`|u| = 1`).
pub fn formula_node(f: &Formula) -> Node {
    if f.rest.is_empty() {
        return node(&f.first);
    }
    let mut row = vec![node(&f.first)];
    for (r, e) in &f.rest {
        row.push(Node::Rel(*r));
        row.push(node(e));
    }
    Node::Row(row)
}

/// The precedence of `e` as drawn: the grammar's ([`precedence`]), except that an expression
/// the author grouped is drawn in its parentheses, a quotient drawn as a fraction groups
/// itself, a negative numerator is drawn in front of its fraction, and a tuple over a number
/// is `(…)/n`.
fn prec(e: &Expr) -> Prec {
    if e.grouped {
        return Prec::Atom;
    }
    match &e.kind {
        ExprKind::Binary { op: BinOp::Div, .. } => match div_form(e) {
            DivForm::Frac => Prec::Atom,
            DivForm::NegFrac => Prec::Neg,
            DivForm::Slash => Prec::Prod,
        },
        _ => precedence(e),
    }
}

/// How a quotient is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum DivForm {
    /// `\frac{a}{b}`.
    Frac,
    /// `-\frac{a}{b}` for `(-a)/b`.
    NegFrac,
    /// `(x, y, z, w)/n`.
    Slash,
}

fn div_form(e: &Expr) -> DivForm {
    let ExprKind::Binary {
        op: BinOp::Div,
        lhs,
        ..
    } = &e.kind
    else {
        return DivForm::Frac;
    };
    match &lhs.kind {
        ExprKind::Neg(_) => DivForm::NegFrac,
        ExprKind::Number(n) if n.is_negative() => DivForm::NegFrac,
        ExprKind::Quat(_)
        | ExprKind::QuatParts { .. }
        | ExprKind::Vector(_)
        | ExprKind::Matrix(_) => DivForm::Slash,
        _ => DivForm::Frac,
    }
}

fn paren(n: Node) -> Node {
    Node::Fenced {
        open: "(",
        close: ")",
        inner: Box::new(n),
    }
}

fn bx(n: Node) -> Box<Node> {
    Box::new(n)
}

/// A name split into its base and subscript: `p_w` → (`p`, `w`), `q0` → (`q`, `0`).
fn ident(name: &str) -> Node {
    if let Some((base, sub)) = name.split_once('_') {
        if !base.is_empty() && !sub.is_empty() {
            return Node::Ident {
                base: base.to_string(),
                sub: Some(sub.to_string()),
            };
        }
    }
    let digits = name
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_digit())
        .count();
    let letters = name.chars().count() - digits;
    if digits > 0 && letters > 0 {
        let base: String = name.chars().take(letters).collect();
        let sub: String = name.chars().skip(letters).collect();
        return Node::Ident {
            base,
            sub: Some(sub),
        };
    }
    Node::Ident {
        base: name.to_string(),
        sub: None,
    }
}

/// Whether the expression is drawn in the parentheses the author wrote around it. A tuple
/// `(x, y, z, w)` or `(v, w)` is drawn in its own parentheses, which also show a grouping.
fn fenced_as_written(e: &Expr) -> bool {
    e.grouped && !matches!(e.kind, ExprKind::Quat(_) | ExprKind::QuatParts { .. })
}

/// The layout of `e` where an operand of precedence at least `min` goes bare: in parentheses
/// when its precedence is lower or when the author wrote them (one pair either way).
fn go(e: &Expr, min: Prec) -> Node {
    let n = build(e);
    if fenced_as_written(e) || prec(e) < min {
        paren(n)
    } else {
        n
    }
}

/// `e` in parentheses: the author's own, or one pair added.
fn in_parens(e: &Expr) -> Node {
    if fenced_as_written(e) {
        go(e, Prec::Top)
    } else {
        paren(go(e, Prec::Top))
    }
}

/// A part of a fraction: the fraction bar groups it, so the parentheses a linear quotient
/// needs (`(a + b)/2`) are not drawn.
fn frac_part(e: &Expr) -> Node {
    build(e)
}

/// Whether the expression is written starting with a minus sign.
fn starts_negative(e: &Expr) -> bool {
    if fenced_as_written(e) {
        return false;
    }
    match &e.kind {
        ExprKind::Neg(_) => true,
        ExprKind::Number(n) => n.is_negative(),
        ExprKind::Binary { op, lhs, .. } => match op {
            BinOp::Add | BinOp::Sub => false,
            BinOp::Div => {
                div_form(e) == DivForm::NegFrac
                    || (div_form(e) == DivForm::Slash && starts_negative(lhs))
            }
            // These are the left operands that `build` does not parenthesise.
            BinOp::Mul => match &lhs.kind {
                ExprKind::Neg(a) => prec(a) >= Prec::Post,
                _ => prec(lhs) >= Prec::Prod && prec(lhs) != Prec::DotX && starts_negative(lhs),
            },
            BinOp::Dot | BinOp::Cross => prec(lhs) >= Prec::DotX && starts_negative(lhs),
        },
        ExprKind::Pow { base, .. }
        | ExprKind::Conj(base)
        | ExprKind::Transpose(base)
        | ExprKind::Degrees(base)
        | ExprKind::Index { base, .. } => prec(base) >= Prec::Post && starts_negative(base),
        _ => false,
    }
}

fn list(items: &[Expr]) -> Node {
    let mut row = Vec::new();
    for (i, e) in items.iter().enumerate() {
        if i > 0 {
            row.push(Node::Op(",".to_string()));
        }
        row.push(go(e, Prec::Top));
    }
    Node::Row(row)
}

fn build(e: &Expr) -> Node {
    match &e.kind {
        ExprKind::Number(n) => {
            if n.is_negative() {
                Node::Row(vec![Node::Op("−".to_string()), build_number(&-n.clone())])
            } else {
                build_number(n)
            }
        }
        ExprKind::Pi => Node::Ident {
            base: "π".to_string(),
            sub: None,
        },
        ExprKind::Unit(u) => Node::Ident {
            base: u.as_str().to_string(),
            sub: None,
        },
        ExprKind::Name(n) => ident(n),
        ExprKind::Neg(a) => Node::Row(vec![Node::Op("−".to_string()), go(a, Prec::DotX)]),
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
                    let sym = if *op == BinOp::Add { "+" } else { "−" };
                    // A right operand that starts with a minus sign is parenthesised, so that
                    // `a + (−b) c` never reads as `a + −b c`.
                    let r = if starts_negative(rhs) {
                        in_parens(rhs)
                    } else {
                        go(rhs, neg_min(rhs, Prec::Prod))
                    };
                    Node::Row(vec![go(lhs, Prec::Sum), Node::Op(sym.to_string()), r])
                }
                BinOp::Mul => {
                    // A negated compound factor keeps its parentheses, as the lecture writes
                    // `(−q_v · p_v)(−q_v)`: without them it would read as `−q_v · (p_v (−q_v))`.
                    let l_min = match &lhs.kind {
                        _ if prec(lhs) == Prec::DotX => Prec::Post,
                        ExprKind::Neg(a) if prec(a) < Prec::Post => Prec::Post,
                        _ => Prec::Prod,
                    };
                    Node::Row(vec![go(lhs, l_min), Node::Times, go(rhs, Prec::Post)])
                }
                BinOp::Div => match div_form(e) {
                    DivForm::Slash => Node::Row(vec![
                        go(lhs, Prec::Post),
                        Node::Op("/".to_string()),
                        go(rhs, Prec::Post),
                    ]),
                    DivForm::NegFrac => {
                        let num = match &lhs.kind {
                            ExprKind::Neg(a) => frac_part(a),
                            _ => build(lhs),
                        };
                        // A negative number literal builds as `−n`; drop that minus here.
                        let num = match num {
                            Node::Row(mut v)
                                if v.len() == 2 && v[0] == Node::Op("−".to_string()) =>
                            {
                                v.remove(1)
                            }
                            other => other,
                        };
                        Node::Row(vec![
                            Node::Op("−".to_string()),
                            Node::Frac(bx(num), bx(frac_part(rhs))),
                        ])
                    }
                    DivForm::Frac => Node::Frac(bx(frac_part(lhs)), bx(frac_part(rhs))),
                },
                BinOp::Dot | BinOp::Cross => {
                    let sym = if *op == BinOp::Dot { "·" } else { "×" };
                    Node::Row(vec![
                        go(lhs, Prec::DotX),
                        Node::Op(sym.to_string()),
                        go(rhs, Prec::Post),
                    ])
                }
            }
        }
        ExprKind::Pow { base, exp } => {
            let sup = if *exp < 0 {
                Node::Row(vec![
                    Node::Op("−".to_string()),
                    Node::Num(exp.unsigned_abs().to_string()),
                ])
            } else {
                Node::Num(exp.to_string())
            };
            if let (ExprKind::Call { func, args }, false) = (&base.kind, base.grouped) {
                if let (true, true, [arg]) = (func.is_trig(), *exp > 0, args.as_slice()) {
                    let head = Node::Sup(bx(Node::Func(func.name().to_string())), bx(sup));
                    return apply(head, trig_arg(arg));
                }
            }
            Node::Sup(bx(go(base, Prec::Atom)), bx(sup))
        }
        ExprKind::Conj(a) => Node::Sup(bx(go(a, Prec::Atom)), bx(Node::Op("*".to_string()))),
        ExprKind::Transpose(a) => Node::Sup(bx(go(a, Prec::Atom)), bx(Node::Text("T".to_string()))),
        ExprKind::Degrees(a) => Node::Row(vec![go(a, Prec::Post), Node::Op("°".to_string())]),
        ExprKind::Index { base, indices } => Node::Sub(bx(go(base, Prec::Atom)), bx(list(indices))),
        ExprKind::Norm { arg, style } => {
            let (open, close) = match style {
                NormStyle::Single => ("|", "|"),
                NormStyle::Double => ("‖", "‖"),
            };
            Node::Fenced {
                open,
                close,
                inner: bx(go(arg, Prec::Top)),
            }
        }
        ExprKind::Call { func, args } => call(*func, args),
        ExprKind::Quat(parts) => paren(list(parts.as_slice())),
        ExprKind::QuatParts { vector, scalar } => paren(Node::Row(vec![
            go(vector, Prec::Top),
            Node::Op(",".to_string()),
            go(scalar, Prec::Top),
        ])),
        ExprKind::Vector(items) => Node::Fenced {
            open: "[",
            close: "]",
            inner: bx(list(items)),
        },
        ExprKind::Matrix(rows) => Node::Matrix(
            rows.iter()
                .map(|r| r.iter().map(|x| go(x, Prec::Top)).collect())
                .collect(),
        ),
        ExprKind::Str(t) => Node::Text(format!("\"{t}\"")),
        ExprKind::Apply { name, args, .. } => {
            // A user function as written: `f(x, y)` with an italic one-letter name (or a
            // subscripted one), an upright name of several letters as the builtins are.
            let n = &name.name;
            let head = if n.chars().count() > 1 && !n.contains('_') {
                Node::Func(n.clone())
            } else {
                ident(n)
            };
            apply(head, paren(list(args)))
        }
        ExprKind::If { .. } => cases(e),
    }
}

/// `if C then A else B` (and its `else if` chain) as cases: one row per branch, its value and
/// `if C`, the last `otherwise`. An `if` the author parenthesised inside an `else` stays one
/// row of its own.
fn cases(e: &Expr) -> Node {
    let mut rows = Vec::new();
    let mut at = e;
    while let ExprKind::If { cond, then, els } = &at.kind {
        rows.push(vec![
            go(then, Prec::Top),
            Node::Row(vec![Node::Text("if ".to_string()), condition(cond)]),
        ]);
        at = els;
        if at.grouped {
            break;
        }
    }
    rows.push(vec![go(at, Prec::Top), Node::Text("otherwise".to_string())]);
    Node::Cases(rows)
}

/// A condition of `if`: its relations typeset, `and`, `or` and `not` as words, parentheses
/// where `not` binds tighter than `and`, and `and` than `or`.
fn condition(c: &Cond) -> Node {
    fn level(c: &Cond) -> u8 {
        match c.kind {
            CondKind::Or(..) => 0,
            CondKind::And(..) => 1,
            _ => 2,
        }
    }
    let at = |c: &Cond, min: u8| {
        if level(c) < min {
            paren(condition(c))
        } else {
            condition(c)
        }
    };
    let word = |w: &str| Node::Text(format!(" {w} "));
    match &c.kind {
        CondKind::Rel { rel, lhs, rhs } => Node::Row(vec![
            go(lhs, Prec::Sum),
            Node::Rel(*rel),
            go(rhs, Prec::Sum),
        ]),
        CondKind::And(a, b) => Node::Row(vec![at(a, 1), word("and"), at(b, 2)]),
        CondKind::Or(a, b) => Node::Row(vec![at(a, 0), word("or"), at(b, 1)]),
        // `not (x = 0)`: a negated relation keeps parentheses, for the reader.
        CondKind::Not(a) => {
            let inner = match a.kind {
                CondKind::Not(_) => condition(a),
                _ => paren(condition(a)),
            };
            Node::Row(vec![Node::Text("not ".to_string()), inner])
        }
    }
}

fn build_number(n: &num_rational::BigRational) -> Node {
    let text = number_text(n);
    match text.split_once('/') {
        Some((a, b)) => Node::Frac(bx(Node::Num(a.to_string())), bx(Node::Num(b.to_string()))),
        None => Node::Num(text),
    }
}

/// The argument of `sin`, `cos`, `tan`: bare when it is a name or a number, else parenthesised.
fn trig_arg(arg: &Expr) -> Node {
    let simple = match &arg.kind {
        ExprKind::Name(_) | ExprKind::Pi => true,
        ExprKind::Number(n) => !n.is_negative() && n.is_integer(),
        ExprKind::Degrees(inner) => matches!(&inner.kind, ExprKind::Number(n) if !n.is_negative()),
        _ => false,
    };
    if simple && !arg.grouped {
        go(arg, Prec::Top)
    } else {
        in_parens(arg)
    }
}

fn call(func: Func, args: &[Expr]) -> Node {
    match (func, args) {
        (Func::Sqrt, [a]) => Node::Sqrt(bx(go(a, Prec::Top))),
        (f, [a]) if f.is_trig() => apply(Node::Func(f.name().to_string()), trig_arg(a)),
        (Func::RotX | Func::RotY | Func::RotZ, _) => {
            let axis = match func {
                Func::RotX => "x",
                Func::RotY => "y",
                _ => "z",
            };
            let head = Node::Ident {
                base: "R".to_string(),
                sub: Some(axis.to_string()),
            };
            apply(head, paren(list(args)))
        }
        _ => apply(Node::Func(func.name().to_string()), paren(list(args))),
    }
}

fn apply(head: Node, arg: Node) -> Node {
    Node::Apply {
        head: bx(head),
        arg: bx(arg),
    }
}

#[cfg(test)]
mod branch_tests {
    use super::*;

    #[test]
    fn an_if_chain_is_typeset_as_cases_with_its_conditions() {
        let (e, diags) = parse_expr("if x > 0 then 1 else if not (x = 0) then -1 else 0");
        assert!(diags.is_empty(), "{diags:?}");
        let Node::Cases(rows) = build(&e.expect("parsed")) else {
            panic!("not cases");
        };
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[2][1], Node::Text("otherwise".to_string()));
        let Node::Row(first) = &rows[0][1] else {
            panic!("{:?}", rows[0][1]);
        };
        assert_eq!(first[0], Node::Text("if ".to_string()));
        assert!(matches!(&first[1], Node::Row(r) if r.contains(&Node::Rel(Rel::Gt))));
        // The negated relation keeps its parentheses.
        let Node::Row(second) = &rows[1][1] else {
            panic!("{:?}", rows[1][1]);
        };
        assert!(matches!(&second[1], Node::Row(r) if r.contains(&Node::Text("not ".to_string()))));
    }
}
