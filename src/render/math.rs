//! Expressions as mathematics: a proof-language expression (or an exact value in radical form)
//! to presentation MathML, to LaTeX, and to Markdown's `$…$` math.
//!
//! The expression is first turned into a small layout tree ([`Node`]) that decides the
//! parentheses once, with the precedences of [`to_source`](crate::lang::to_source); the tree is
//! then written out as MathML or as LaTeX. The notation is the source's: products by
//! juxtaposition, `q*` as a superscript star, `×` and `·`, `sin²θ`, matrices as matrices, and
//! quotients as fractions. Text that does not parse (a float column, `±` in a normal form) is
//! rendered as upright text, so every string renders.

use crate::lang::ast::{BinOp, Expr, ExprKind, Func, NormStyle};
use crate::lang::{number_text, parse_expr};
use num_traits::Signed;

const SUM: u8 = 1;
const PROD: u8 = 2;
const NEG: u8 = 3;
const DOTX: u8 = 4;
const POST: u8 = 5;
const ATOM: u8 = 6;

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
    /// An operator or separator (`+`, `−`, `·`, `×`, `=`, `,`).
    Op(String),
    /// An upright function name (`sin`, `trace`, `axis_angle`).
    Func(String),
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
pub fn relation(lhs: &str, rel: &str, rhs: &str) -> Node {
    let op = match rel {
        "~" => "∼",
        other => other,
    };
    Node::Row(vec![
        node_or_text(lhs),
        Node::Op(op.to_string()),
        node_or_text(rhs),
    ])
}

/// A formula given as source text: an expression, or a chain of expressions joined by ` = `
/// or ` ≠ ` (as in `q = (1, 2, 2, 0)/3`); a side that does not parse is upright text.
pub fn formula(text: &str) -> Node {
    let mut row = Vec::new();
    let mut rest = text;
    loop {
        let next = [" = ", " ≠ "]
            .iter()
            .filter_map(|r| rest.find(r).map(|i| (i, *r)))
            .min();
        match next {
            Some((i, r)) => {
                row.push(node_or_text(&rest[..i]));
                row.push(Node::Op(r.trim().to_string()));
                rest = &rest[i + r.len()..];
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
    go(e, 0)
}

fn prec(e: &Expr) -> u8 {
    match &e.kind {
        ExprKind::Number(n) => {
            if n.is_negative() {
                NEG
            } else {
                ATOM
            }
        }
        ExprKind::Binary { op, .. } => match op {
            BinOp::Add | BinOp::Sub => SUM,
            // A fraction is drawn as a fraction, which groups itself; a negative numerator is
            // drawn in front of it, and a tuple over a number as `(…)/n`.
            BinOp::Div => match div_form(e) {
                DivForm::Frac => ATOM,
                DivForm::NegFrac => NEG,
                DivForm::Slash => PROD,
            },
            BinOp::Mul => PROD,
            BinOp::Dot | BinOp::Cross => DOTX,
        },
        ExprKind::Neg(_) => NEG,
        ExprKind::Pow { .. }
        | ExprKind::Conj(_)
        | ExprKind::Transpose(_)
        | ExprKind::Degrees(_)
        | ExprKind::Index { .. } => POST,
        _ => ATOM,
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

fn go(e: &Expr, min: u8) -> Node {
    let n = build(e);
    if prec(e) < min {
        paren(n)
    } else {
        n
    }
}

/// Whether the expression is written starting with a minus sign.
fn starts_negative(e: &Expr) -> bool {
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
                ExprKind::Neg(a) => prec(a) >= POST,
                _ => prec(lhs) >= PROD && prec(lhs) != DOTX && starts_negative(lhs),
            },
            BinOp::Dot | BinOp::Cross => prec(lhs) >= DOTX && starts_negative(lhs),
        },
        ExprKind::Pow { base, .. }
        | ExprKind::Conj(base)
        | ExprKind::Transpose(base)
        | ExprKind::Degrees(base)
        | ExprKind::Index { base, .. } => prec(base) >= POST && starts_negative(base),
        _ => false,
    }
}

fn list(items: &[Expr]) -> Node {
    let mut row = Vec::new();
    for (i, e) in items.iter().enumerate() {
        if i > 0 {
            row.push(Node::Op(",".to_string()));
        }
        row.push(go(e, 0));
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
        ExprKind::Neg(a) => Node::Row(vec![Node::Op("−".to_string()), go(a, DOTX)]),
        ExprKind::Binary { op, lhs, rhs } => {
            let neg_min = |r: &Expr, min: u8| if prec(r) == NEG { DOTX } else { min };
            match op {
                BinOp::Add | BinOp::Sub => {
                    let sym = if *op == BinOp::Add { "+" } else { "−" };
                    // A right operand that starts with a minus sign is parenthesised, so that
                    // `a + (−b) c` never reads as `a + −b c`.
                    let r = if starts_negative(rhs) {
                        paren(go(rhs, 0))
                    } else {
                        go(rhs, neg_min(rhs, PROD))
                    };
                    Node::Row(vec![go(lhs, SUM), Node::Op(sym.to_string()), r])
                }
                BinOp::Mul => {
                    // A negated compound factor keeps its parentheses, as the lecture writes
                    // `(−q_v · p_v)(−q_v)`: without them it would read as `−q_v · (p_v (−q_v))`.
                    let l_min = match &lhs.kind {
                        _ if prec(lhs) == DOTX => POST,
                        ExprKind::Neg(a) if prec(a) < POST => POST,
                        _ => PROD,
                    };
                    Node::Row(vec![go(lhs, l_min), Node::Times, go(rhs, POST)])
                }
                BinOp::Div => match div_form(e) {
                    DivForm::Slash => Node::Row(vec![
                        go(lhs, POST),
                        Node::Op("/".to_string()),
                        go(rhs, POST),
                    ]),
                    DivForm::NegFrac => {
                        let num = match &lhs.kind {
                            ExprKind::Neg(a) => go(a, 0),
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
                            Node::Frac(bx(num), bx(go(rhs, 0))),
                        ])
                    }
                    DivForm::Frac => Node::Frac(bx(go(lhs, 0)), bx(go(rhs, 0))),
                },
                BinOp::Dot | BinOp::Cross => {
                    let sym = if *op == BinOp::Dot { "·" } else { "×" };
                    Node::Row(vec![
                        go(lhs, DOTX),
                        Node::Op(sym.to_string()),
                        go(rhs, POST),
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
            if let ExprKind::Call { func, args } = &base.kind {
                if let (true, true, [arg]) = (func.is_trig(), *exp > 0, args.as_slice()) {
                    let head = Node::Sup(bx(Node::Func(func.name().to_string())), bx(sup));
                    return Node::Row(vec![head, trig_arg(arg)]);
                }
            }
            Node::Sup(bx(go(base, ATOM)), bx(sup))
        }
        ExprKind::Conj(a) => Node::Sup(bx(go(a, ATOM)), bx(Node::Op("*".to_string()))),
        ExprKind::Transpose(a) => Node::Sup(bx(go(a, ATOM)), bx(Node::Text("T".to_string()))),
        ExprKind::Degrees(a) => Node::Row(vec![go(a, POST), Node::Op("°".to_string())]),
        ExprKind::Index { base, indices } => Node::Sub(bx(go(base, ATOM)), bx(list(indices))),
        ExprKind::Norm { arg, style } => {
            let (open, close) = match style {
                NormStyle::Single => ("|", "|"),
                NormStyle::Double => ("‖", "‖"),
            };
            Node::Fenced {
                open,
                close,
                inner: bx(go(arg, 0)),
            }
        }
        ExprKind::Call { func, args } => call(*func, args),
        ExprKind::Quat(parts) => paren(list(parts.as_slice())),
        ExprKind::QuatParts { vector, scalar } => paren(Node::Row(vec![
            go(vector, 0),
            Node::Op(",".to_string()),
            go(scalar, 0),
        ])),
        ExprKind::Vector(items) => Node::Fenced {
            open: "[",
            close: "]",
            inner: bx(list(items)),
        },
        ExprKind::Matrix(rows) => Node::Matrix(
            rows.iter()
                .map(|r| r.iter().map(|x| go(x, 0)).collect())
                .collect(),
        ),
        ExprKind::Str(t) => Node::Text(format!("\"{t}\"")),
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
    if simple {
        go(arg, 0)
    } else {
        paren(go(arg, 0))
    }
}

fn call(func: Func, args: &[Expr]) -> Node {
    match (func, args) {
        (Func::Sqrt, [a]) => Node::Sqrt(bx(go(a, 0))),
        (f, [a]) if f.is_trig() => Node::Row(vec![Node::Func(f.name().to_string()), trig_arg(a)]),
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
            Node::Row(vec![head, paren(list(args))])
        }
        _ => Node::Row(vec![Node::Func(func.name().to_string()), paren(list(args))]),
    }
}

// ---------------------------------------------------------------------------------------------
// MathML.

/// Escapes text for XML.
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A formula as a `<math>` element (`display="block"` when `block`).
pub fn mathml(n: &Node, block: bool) -> String {
    let mut out = String::new();
    if block {
        out.push_str("<math display=\"block\">");
    } else {
        out.push_str("<math>");
    }
    mml(n, &mut out);
    out.push_str("</math>");
    out
}

fn mml_ident(base: &str, out: &mut String) {
    if base.chars().count() > 1 {
        out.push_str(&format!(
            "<mi mathvariant=\"italic\">{}</mi>",
            xml_escape(base)
        ));
    } else {
        out.push_str(&format!("<mi>{}</mi>", xml_escape(base)));
    }
}

fn mml_sub_text(s: &str, out: &mut String) {
    if s.chars().all(|c| c.is_ascii_digit()) {
        out.push_str(&format!("<mn>{s}</mn>"));
    } else {
        mml_ident(s, out);
    }
}

fn mml(n: &Node, out: &mut String) {
    match n {
        Node::Ident { base, sub } => match sub {
            Some(s) => {
                out.push_str("<msub>");
                mml_ident(base, out);
                mml_sub_text(s, out);
                out.push_str("</msub>");
            }
            None => mml_ident(base, out),
        },
        Node::Num(s) => out.push_str(&format!("<mn>{}</mn>", xml_escape(s))),
        Node::Op(s) => {
            if s == "*" {
                out.push_str("<mo>∗</mo>");
            } else if s == "°" {
                out.push_str("<mo lspace=\"0\" rspace=\"0\">°</mo>");
            } else {
                out.push_str(&format!("<mo>{}</mo>", xml_escape(s)));
            }
        }
        Node::Func(s) => out.push_str(&format!(
            "<mi mathvariant=\"normal\">{}</mi><mo>&#x2061;</mo>",
            xml_escape(s)
        )),
        Node::Text(s) => out.push_str(&format!("<mtext>{}</mtext>", xml_escape(s))),
        Node::Times => out.push_str("<mo>&#x2062;</mo>"),
        Node::Row(items) => {
            out.push_str("<mrow>");
            for i in items {
                mml(i, out);
            }
            out.push_str("</mrow>");
        }
        Node::Fenced { open, close, inner } => {
            out.push_str(&format!("<mrow><mo fence=\"true\">{open}</mo>"));
            mml(inner, out);
            out.push_str(&format!("<mo fence=\"true\">{close}</mo></mrow>"));
        }
        Node::Frac(a, b) => {
            out.push_str("<mfrac>");
            mml(a, out);
            mml(b, out);
            out.push_str("</mfrac>");
        }
        Node::Sqrt(a) => {
            out.push_str("<msqrt>");
            mml(a, out);
            out.push_str("</msqrt>");
        }
        Node::Sup(a, b) => {
            out.push_str("<msup>");
            mml(a, out);
            mml(b, out);
            out.push_str("</msup>");
        }
        Node::Sub(a, b) => {
            out.push_str("<msub>");
            mml(a, out);
            mml(b, out);
            out.push_str("</msub>");
        }
        Node::Matrix(rows) => {
            out.push_str("<mrow><mo fence=\"true\">[</mo><mtable>");
            for r in rows {
                out.push_str("<mtr>");
                for c in r {
                    out.push_str("<mtd>");
                    mml(c, out);
                    out.push_str("</mtd>");
                }
                out.push_str("</mtr>");
            }
            out.push_str("</mtable><mo fence=\"true\">]</mo></mrow>");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// LaTeX.

/// Escapes text for LaTeX's text mode in the default OT1 encoding (which has no `|`, `<`, `>`
/// or straight quotes, so those are set in math mode or as closing quotes); non-ASCII symbols
/// the reports use become their math-mode forms, and any other becomes `[U+XXXX]`.
pub fn tex_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\ensuremath{\\backslash}"),
            '{' | '}' | '$' | '&' | '#' | '%' | '_' => {
                out.push('\\');
                out.push(c);
            }
            '^' => out.push_str("\\^{}"),
            '~' => out.push_str("\\ensuremath{\\sim}"),
            '<' => out.push_str("\\ensuremath{<}"),
            '>' => out.push_str("\\ensuremath{>}"),
            '|' => out.push_str("\\ensuremath{|}"),
            '"' => out.push_str("''"),
            c if c.is_ascii() => out.push(c),
            c => match tex_symbol(c) {
                Some(m) => {
                    out.push_str("\\ensuremath{");
                    out.push_str(m);
                    out.push('}');
                }
                None => match c {
                    '—' => out.push_str("---"),
                    '–' => out.push_str("--"),
                    '‘' | '’' => out.push('\''),
                    '“' => out.push_str("``"),
                    '”' => out.push_str("''"),
                    'é' => out.push_str("\\'e"),
                    'è' => out.push_str("\\`e"),
                    'ü' => out.push_str("\\\"u"),
                    'ö' => out.push_str("\\\"o"),
                    _ => out.push_str(&format!("[U+{:04X}]", c as u32)),
                },
            },
        }
    }
    out
}

/// The math-mode LaTeX of the non-ASCII symbols the proof language and the reports use.
fn tex_symbol(c: char) -> Option<&'static str> {
    Some(match c {
        'α' => "\\alpha",
        'β' => "\\beta",
        'γ' => "\\gamma",
        'δ' => "\\delta",
        'ε' => "\\varepsilon",
        'θ' => "\\theta",
        'λ' => "\\lambda",
        'μ' => "\\mu",
        'π' => "\\pi",
        'σ' => "\\sigma",
        'φ' => "\\varphi",
        'ψ' => "\\psi",
        'ω' => "\\omega",
        'Θ' => "\\Theta",
        'Φ' => "\\Phi",
        'Ψ' => "\\Psi",
        'Ω' => "\\Omega",
        '√' => "\\surd",
        '×' => "\\times",
        '·' => "\\cdot",
        '≠' => "\\neq",
        '≤' => "\\leq",
        '≥' => "\\geq",
        '±' => "\\pm",
        '∓' => "\\mp",
        '−' => "-",
        '→' => "\\to",
        '↦' => "\\mapsto",
        '⇒' => "\\Rightarrow",
        '∼' => "\\sim",
        '≈' => "\\approx",
        '°' => "^\\circ",
        '‖' => "\\|",
        '∈' => "\\in",
        '∘' => "\\circ",
        '✓' => "\\checkmark",
        '✗' => "\\times",
        '§' => "\\S",
        '…' => "\\ldots",
        '²' => "^2",
        '³' => "^3",
        '⁻' => "^-",
        '¹' => "^1",
        'ᵀ' => "^{\\mathsf{T}}",
        '⁰' => "^0",
        '⁴' => "^4",
        '⁵' => "^5",
        'ℝ' => "\\mathbb{R}",
        _ => return None,
    })
}

/// A name in math mode: Greek letters as commands, longer names upright-italic as a unit.
fn tex_name(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        match tex_symbol(c) {
            Some(m) => {
                out.push_str(m);
                out.push(' ');
            }
            None if c == '_' => out.push_str("\\_"),
            None if c.is_ascii() => out.push(c),
            None => out.push('?'),
        }
    }
    let out = out.trim_end().to_string();
    if s.chars().count() > 1 && s.chars().all(|c| c.is_ascii_alphabetic()) {
        format!("\\mathit{{{out}}}")
    } else {
        out
    }
}

/// A formula in LaTeX math mode (without the delimiters).
pub fn latex(n: &Node) -> String {
    let mut out = String::new();
    tex(n, &mut out);
    out.trim().to_string()
}

fn tex(n: &Node, out: &mut String) {
    match n {
        Node::Ident { base, sub } => {
            out.push_str(&tex_name(base));
            if let Some(s) = sub {
                out.push_str(&format!("_{{{}}}", tex_name(s)));
            }
        }
        Node::Num(s) => out.push_str(s),
        Node::Op(s) => out.push_str(match s.as_str() {
            "+" => " + ",
            "−" => " - ",
            "·" => " \\cdot ",
            "×" => " \\times ",
            "=" => " = ",
            "≠" => " \\neq ",
            "∼" => " \\sim ",
            "," => ", ",
            "*" => "*",
            "°" => "^{\\circ}",
            other => other,
        }),
        Node::Func(s) => {
            if matches!(s.as_str(), "sin" | "cos" | "tan" | "det") {
                out.push_str(&format!("\\{s} "));
            } else {
                out.push_str(&format!("\\operatorname{{{}}}", s.replace('_', "\\_")));
            }
        }
        Node::Text(s) => out.push_str(&format!("\\text{{{}}}", tex_escape(s))),
        Node::Times => out.push_str("\\,"),
        Node::Row(items) => {
            for i in items {
                tex(i, out);
            }
        }
        Node::Fenced { open, close, inner } => {
            let (o, c) = match (*open, *close) {
                ("|", "|") => ("\\left\\lvert ", "\\right\\rvert "),
                ("‖", "‖") => ("\\left\\lVert ", "\\right\\rVert "),
                ("[", "]") => ("\\left[", "\\right]"),
                _ => ("\\left(", "\\right)"),
            };
            out.push_str(o);
            tex(inner, out);
            out.push_str(c);
        }
        Node::Frac(a, b) => {
            out.push_str("\\frac{");
            tex(a, out);
            out.push_str("}{");
            tex(b, out);
            out.push('}');
        }
        Node::Sqrt(a) => {
            out.push_str("\\sqrt{");
            tex(a, out);
            out.push('}');
        }
        Node::Sup(a, b) => {
            if let Node::Func(_) = a.as_ref() {
                tex(a, out);
                let t = out.trim_end().len();
                out.truncate(t);
                out.push_str("^{");
            } else {
                out.push('{');
                tex(a, out);
                out.push_str("}^{");
            }
            match b.as_ref() {
                Node::Text(t) if t == "T" => out.push_str("\\mathsf{T}"),
                other => tex(other, out),
            }
            out.push('}');
        }
        Node::Sub(a, b) => {
            out.push('{');
            tex(a, out);
            out.push_str("}_{");
            tex(b, out);
            out.push('}');
        }
        Node::Matrix(rows) => {
            out.push_str("\\begin{bmatrix}");
            for (i, r) in rows.iter().enumerate() {
                if i > 0 {
                    out.push_str(" \\\\ ");
                }
                for (j, c) in r.iter().enumerate() {
                    if j > 0 {
                        out.push_str(" & ");
                    }
                    tex(c, out);
                }
            }
            out.push_str("\\end{bmatrix}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tex_of(s: &str) -> String {
        latex(&node_or_text(s))
    }

    #[test]
    fn products_conjugates_and_fractions() {
        assert_eq!(tex_of("q p q*"), "q\\,p\\,{q}^{*}");
        assert_eq!(tex_of("(√6 + √2)/4"), "\\frac{\\sqrt{6} + \\sqrt{2}}{4}");
        assert_eq!(tex_of("-7/25"), "- \\frac{7}{25}");
        assert_eq!(tex_of("(1, 2, 2, 0)/3"), "\\left(1, 2, 2, 0\\right)/3");
        assert_eq!(
            tex_of("sin²(θ/2)"),
            "\\sin^{2}\\left(\\frac{\\theta}{2}\\right)"
        );
        assert_eq!(tex_of("p_v × q_v"), "p_{v} \\times q_{v}");
        assert_eq!(tex_of("q⁻¹"), "{q}^{ - 1}");
    }

    #[test]
    fn matrices_are_matrices() {
        let m = mathml(&node_or_text("[[1, 0], [0, 1]]"), false);
        assert!(m.contains("<mtable><mtr><mtd><mn>1</mn></mtd>"), "{m}");
        assert!(tex_of("[[1, 0], [0, 1]]").starts_with("\\begin{bmatrix}1 & 0 \\\\ 0 & 1"));
    }

    #[test]
    fn text_that_does_not_parse_is_text() {
        assert_eq!(node_or_text("(1, 2e-3"), Node::Text("(1, 2e-3".to_string()));
        assert_eq!(
            mathml(&Node::Text("a<b".into()), false),
            "<math><mtext>a&lt;b</mtext></math>"
        );
    }
}
