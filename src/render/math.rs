//! Formulas written out: the layout tree of [`crate::doc::formula`] to presentation MathML,
//! to LaTeX, and to Markdown's `$…$` math, with the estimates of width and the line breaks
//! the writers need. Nothing here decides how an expression is typeset (its parentheses, its
//! notation): that is the tree's, built once in `doc::formula`.

use crate::doc::formula::Node;
use crate::lang::letters;

mod latex;

use latex::tex_em;
pub use latex::{latex, latex_broken, tex_escape, tex_passes_through};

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

/// A letter as its mathematical italic form (U+1D434…, U+1D6FC…): MathML Core draws a
/// one-letter `<mi>` so by itself, and a name of several letters is set in the same letters.
fn math_italic(c: char) -> char {
    let shifted = match c {
        'h' => Some(0x210E),
        'A'..='Z' => Some(0x1D434 + (c as u32 - 'A' as u32)),
        'a'..='z' => Some(0x1D44E + (c as u32 - 'a' as u32)),
        'Α'..='Ω' if c != '\u{3A2}' => Some(0x1D6E2 + (c as u32 - 'Α' as u32)),
        'α'..='ω' => Some(0x1D6FC + (c as u32 - 'α' as u32)),
        _ => None,
    };
    shifted.and_then(char::from_u32).unwrap_or(c)
}

fn mml_ident(base: &str, out: &mut String) {
    if base.chars().count() > 1 {
        // One identifier, in italic letters (MathML Core sets a name of several letters
        // upright and has no `mathvariant="italic"`).
        let italic: String = base.chars().map(math_italic).collect();
        out.push_str(&format!("<mi>{}</mi>", xml_escape(&italic)));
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

/// Whether the formula is much taller than a line of text: it has a matrix or a fraction of
/// fractions. (A fraction in running math has its parts at script size, and one-line fences
/// cover most of it; Chromium sets a stretchy fence as wide as its widest variant, which
/// would leave wide gaps around it.)
fn tall(n: &Node) -> bool {
    match n {
        Node::Matrix(_) | Node::Cases(_) => true,
        Node::Frac(a, b) => tall(a) || tall(b) || has_frac(a) || has_frac(b),
        Node::Sqrt(a) | Node::Sup(a, _) | Node::Sub(a, _) => tall(a),
        Node::Fenced { inner, .. } => tall(inner),
        Node::Apply { head, arg } => tall(head) || tall(arg),
        Node::Row(items) => items.iter().any(tall),
        Node::Ident { .. }
        | Node::Num(_)
        | Node::Op(_)
        | Node::Rel(_)
        | Node::Func(_)
        | Node::Text(_)
        | Node::Tex(_)
        | Node::Times => false,
    }
}

fn has_frac(n: &Node) -> bool {
    match n {
        Node::Frac(..) => true,
        Node::Sqrt(a) | Node::Sup(a, _) | Node::Sub(a, _) => has_frac(a),
        Node::Fenced { inner, .. } => has_frac(inner),
        Node::Apply { head, arg } => has_frac(head) || has_frac(arg),
        Node::Row(items) => items.iter().any(has_frac),
        _ => false,
    }
}

/// Whether the formula ends in a sub- or superscript (`q_z`, `x²`, `sin α` ending in `α` does
/// not): a factor after it is set a thin space apart, so that `q_z q_x` does not run together.
fn ends_scripted(n: &Node) -> bool {
    match n {
        Node::Ident { sub, .. } => sub.is_some(),
        Node::Sup(..) | Node::Sub(..) => true,
        Node::Row(items) => items.last().is_some_and(ends_scripted),
        Node::Apply { arg, .. } => ends_scripted(arg),
        _ => false,
    }
}

/// Whether the formula starts with a letter, a number or a function (not a fence, an operator
/// or a fraction).
fn starts_letter(n: &Node) -> bool {
    match n {
        Node::Ident { .. } | Node::Num(_) | Node::Func(_) | Node::Apply { .. } => true,
        Node::Sup(a, _) | Node::Sub(a, _) => starts_letter(a),
        Node::Row(items) => items.first().is_some_and(starts_letter),
        _ => false,
    }
}

/// Whether the formula starts with a named function (`sin`, `cos`, `trace`): as in TeX, a
/// thin space separates it from the factor before.
fn starts_function(n: &Node) -> bool {
    match n {
        Node::Func(_) => true,
        Node::Apply { head, .. } => starts_function(head),
        Node::Sup(a, _) => starts_function(a),
        Node::Row(items) => items.first().is_some_and(starts_function),
        _ => false,
    }
}

/// Whether the formula ends in a function applied to a bare argument (`cos θ`).
fn ends_bare_apply(n: &Node) -> bool {
    match n {
        Node::Apply { arg, .. } => !matches!(arg.as_ref(), Node::Fenced { .. }),
        Node::Row(items) => items.last().is_some_and(ends_bare_apply),
        _ => false,
    }
}

/// Whether juxtaposed `left right` are set a thin space apart: before a function (`2 sin θ`),
/// after a function of a bare argument (`cos θ p_v`, which would otherwise read as
/// `cos(θ p_v)`), and between a scripted factor and a letter (`q_z q_x`).
fn spaced_product(left: &Node, right: &Node) -> bool {
    starts_function(right) || ends_bare_apply(left) || (ends_scripted(left) && starts_letter(right))
}

/// The thin space (a sixth of an em) of TeX's `\,`.
const THIN: &str = "0.1667em";

fn mml_row(items: &[Node], out: &mut String) {
    for (i, item) in items.iter().enumerate() {
        if *item == Node::Times {
            let spaced = match (
                i.checked_sub(1).and_then(|j| items.get(j)),
                items.get(i + 1),
            ) {
                (Some(l), Some(r)) => spaced_product(l, r),
                _ => false,
            };
            if spaced {
                out.push_str(&format!("<mo rspace=\"{THIN}\">&#x2062;</mo>"));
            } else {
                out.push_str("<mo>&#x2062;</mo>");
            }
        } else {
            mml(item, out);
        }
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
            } else if matches!(s.as_str(), "(" | ")") {
                // A parenthesis of a formula broken over lines: one line high.
                out.push_str(&format!("<mo stretchy=\"false\">{s}</mo>"));
            } else if s == "°" {
                out.push_str("<mo lspace=\"0\" rspace=\"0\">°</mo>");
            } else {
                out.push_str(&format!("<mo>{}</mo>", xml_escape(s)));
            }
        }
        Node::Rel(r) => out.push_str(&format!("<mo>{}</mo>", xml_escape(r.glyph()))),
        Node::Func(s) => out.push_str(&format!("<mi>{}</mi>", xml_escape(s))),
        Node::Apply { head, arg } => {
            out.push_str("<mrow>");
            mml(head, out);
            if matches!(arg.as_ref(), Node::Fenced { .. }) {
                out.push_str("<mo>&#x2061;</mo>");
            } else {
                out.push_str(&format!("<mo rspace=\"{THIN}\">&#x2061;</mo>"));
            }
            mml(arg, out);
            out.push_str("</mrow>");
        }
        Node::Text(s) | Node::Tex(s) => {
            out.push_str(&format!("<mtext>{}</mtext>", xml_escape(s)));
        }
        Node::Times => out.push_str("<mo>&#x2062;</mo>"),
        Node::Row(items) => {
            out.push_str("<mrow>");
            mml_row(items, out);
            out.push_str("</mrow>");
        }
        Node::Fenced { open, close, inner } => {
            // Fences grow with content much taller than a line (a matrix, a fraction of
            // fractions), as TeX's `\left( … \right)`; around one line they keep their size.
            let attrs = if tall(inner) {
                "fence=\"true\""
            } else {
                "fence=\"true\" stretchy=\"false\""
            };
            out.push_str(&format!("<mrow><mo {attrs}>{open}</mo>"));
            mml(inner, out);
            out.push_str(&format!("<mo {attrs}>{close}</mo></mrow>"));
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
        Node::Sup(a, b) => match a.as_ref() {
            // `q_y²`: the exponent above the subscript, not after it.
            Node::Ident {
                base,
                sub: Some(sub),
            } => {
                out.push_str("<msubsup>");
                mml_ident(base, out);
                mml_sub_text(sub, out);
                mml(b, out);
                out.push_str("</msubsup>");
            }
            _ => {
                out.push_str("<msup>");
                mml(a, out);
                mml(b, out);
                out.push_str("</msup>");
            }
        },
        Node::Sub(a, b) => {
            out.push_str("<msub>");
            mml(a, out);
            mml(b, out);
            out.push_str("</msub>");
        }
        Node::Matrix(rows) => {
            // The brackets stretch to the table (symmetrically about the math axis) with the
            // embedded math font's glyph variants and assemblies.
            out.push_str(
                "<mrow><mo fence=\"true\" stretchy=\"true\" symmetric=\"true\">[</mo><mtable>",
            );
            mml_rows(rows, out);
            out.push_str(
                "</mtable><mo fence=\"true\" stretchy=\"true\" symmetric=\"true\">]</mo></mrow>",
            );
        }
        Node::Cases(rows) => {
            out.push_str("<mrow><mo fence=\"true\" stretchy=\"true\" symmetric=\"true\">{</mo><mtable columnalign=\"left left\">");
            mml_rows(rows, out);
            out.push_str("</mtable></mrow>");
        }
    }
}

/// The rows of a table (a matrix or the branches of `cases`) as MathML `mtr`s.
fn mml_rows(rows: &[Vec<Node>], out: &mut String) {
    for r in rows {
        out.push_str("<mtr>");
        for c in r {
            out.push_str("<mtd>");
            mml(c, out);
            out.push_str("</mtd>");
        }
        out.push_str("</mtr>");
    }
}

// ---------------------------------------------------------------------------------------------
// Long formulas, broken over lines.

/// The scale of sub- and superscripts and of inline fractions' parts.
const SCRIPT: f32 = 0.71;

fn char_em(c: char) -> f32 {
    match c {
        'i' | 'j' | 'l' | '.' | ',' | ':' | ';' | '\'' | '!' | '|' => 0.3,
        'f' | 't' | 'r' | '(' | ')' | '[' | ']' => 0.4,
        'm' | 'w' | 'M' | 'W' => 0.85,
        'A'..='Z' => 0.72,
        '0'..='9' => 0.5,
        'α'..='ω' => 0.58,
        'Α'..='Ω' => 0.72,
        c if c.is_ascii() => 0.52,
        _ => 0.78,
    }
}

fn text_em(s: &str) -> f32 {
    s.chars().map(char_em).sum()
}

/// How a chain of display steps fits a line `line_em` wide with a reason column
/// `reason_em` wide (when a step has a reason): whether its left side takes a row of its own
/// (it is longer than `lhs_em_max` and the rows would not fit beside it), the width of a row
/// beside the reasons, and the width left there for the right sides, in em.
/// `width` estimates a formula's width as the writer sets it ([`width_em`], or
/// [`display_width_em`] where the rows are in display style).
pub(crate) fn chain_fit(
    run: &[&crate::doc::StepRow],
    line_em: f32,
    reason_em: f32,
    lhs_em_max: f32,
    width: fn(&Node) -> f32,
) -> (bool, f32, f32) {
    let widest = |f: fn(&crate::doc::StepRow) -> Option<&Node>| {
        run.iter()
            .filter_map(|s| f(s))
            .map(width)
            .fold(0.0, f32::max)
    };
    let lhs_em = widest(|s| s.lhs.as_ref());
    let rhs_max = widest(|s| s.formula.as_ref());
    let reasons = run.iter().any(|s| !s.reason.is_empty());
    let row_em = line_em - if reasons { reason_em } else { 0.0 };
    let wide = lhs_em > lhs_em_max && lhs_em + rhs_max > row_em;
    let rhs_em = (row_em - if wide { 0.0 } else { lhs_em }).max(12.0);
    (wide, row_em, rhs_em)
}

/// Whether a step's reason can stand beside its row, in a column `em` wide: no formula in it
/// is wider than the column (a formula does not break across lines there, so a wider one goes
/// under the row instead).
pub(crate) fn reason_fits(reason: &[crate::doc::Inline], em: f32) -> bool {
    reason.iter().all(|i| match i {
        crate::doc::Inline::Math(n) => width_em(n) <= em,
        _ => true,
    })
}

/// An estimate of the width of a formula in em of its font, from the widths of Latin Modern
/// Math's glyphs (letters about half an em, operators 0.78 em) and MathML Core's operator
/// spacing (a binary operator 2 × 0.22 em, a relation 2 × 0.28 em); fractions in running math
/// set their parts at script size.
pub fn width_em(n: &Node) -> f32 {
    match n {
        Node::Ident { base, sub } => {
            text_em(base) + sub.as_deref().map_or(0.0, |s| SCRIPT * text_em(s) + 0.05)
        }
        Node::Num(s) => text_em(s),
        Node::Rel(_) => 0.78 + 0.56,
        Node::Op(s) => match s.as_str() {
            "+" | "−" | "·" | "×" | "±" | "∓" => 0.78 + 0.44,
            "," => 0.28 + 0.17,
            "*" | "°" => 0.5,
            other => text_em(other),
        },
        Node::Func(s) => s.chars().count() as f32 * 0.5,
        Node::Apply { head, arg } => {
            width_em(head)
                + width_em(arg)
                + if matches!(arg.as_ref(), Node::Fenced { .. }) {
                    0.0
                } else {
                    0.17
                }
        }
        Node::Text(s) => text_em(s),
        Node::Tex(s) => tex_em(s),
        Node::Times => 0.17,
        Node::Row(items) => items.iter().map(width_em).sum(),
        Node::Fenced { inner, .. } => width_em(inner) + 0.8,
        Node::Frac(a, b) => SCRIPT * width_em(a).max(width_em(b)) + 0.3,
        Node::Sqrt(a) => width_em(a) + 0.9,
        Node::Sup(a, b) | Node::Sub(a, b) => width_em(a) + SCRIPT * width_em(b) + 0.05,
        Node::Matrix(rows) => {
            let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
            (0..cols).map(|j| column_em(rows, j) + 0.8).sum::<f32>() + 1.0
        }
        Node::Cases(rows) => column_em(rows, 0) + column_em(rows, 1) + 1.6,
    }
}

/// The width of column `j` of a table: its widest entry ([`width_em`]).
fn column_em(rows: &[Vec<Node>], j: usize) -> f32 {
    rows.iter()
        .filter_map(|r| r.get(j))
        .map(width_em)
        .fold(0.0f32, f32::max)
}

/// An estimate of the width of a formula set in display style, as the rows of LaTeX's
/// `align*` are: a fraction at the top level (or inside parentheses, roots and applications)
/// has its parts at full size, their own fractions as [`width_em`] has them; scripts, matrix
/// entries and everything else as [`width_em`].
pub(crate) fn display_width_em(n: &Node) -> f32 {
    match n {
        Node::Frac(a, b) => width_em(a).max(width_em(b)) + 0.3,
        Node::Row(items) => items.iter().map(display_width_em).sum(),
        Node::Fenced { inner, .. } => display_width_em(inner) + 0.8,
        Node::Apply { head, arg } => {
            display_width_em(head)
                + display_width_em(arg)
                + if matches!(arg.as_ref(), Node::Fenced { .. }) {
                    0.0
                } else {
                    0.17
                }
        }
        Node::Sqrt(a) => display_width_em(a) + 0.9,
        Node::Sup(a, b) | Node::Sub(a, b) => display_width_em(a) + SCRIPT * width_em(b) + 0.05,
        other => width_em(other),
    }
}

/// One piece of a formula that is laid out on one line.
#[derive(Clone, Debug)]
struct Piece {
    node: Node,
    width: f32,
    /// The penalty of a line break before this piece, if one is allowed (lower is better).
    brk: Option<u32>,
    /// How deep inside opened parentheses the piece is.
    depth: u32,
}

fn is_relation_op(n: &Node) -> bool {
    matches!(n, Node::Rel(_))
}

fn flatten_row(n: &Node, out: &mut Vec<Node>) {
    match n {
        Node::Row(items) => items.iter().for_each(|i| flatten_row(i, out)),
        other => out.push(other.clone()),
    }
}

/// The pieces of `n`: its items at the top level, with the places where a line may break
/// (before a relation, before a `+` or `−`, before `·` or `×`, after a comma, between factors,
/// in that order of preference); parentheses wider than `open_at` em are opened, and their
/// contents broken one level deeper.
fn pieces(n: &Node, depth: u32, open_at: f32, out: &mut Vec<Piece>) {
    let mut items = Vec::new();
    flatten_row(n, &mut items);
    let mut pending: Option<u32> = None;
    for item in items {
        let level = depth * 10;
        let prev_is_op = out
            .last()
            .is_none_or(|p: &Piece| matches!(p.node, Node::Op(_) | Node::Rel(_) | Node::Times));
        let here = match &item {
            _ if is_relation_op(&item) => Some(level),
            Node::Op(s) if (s == "+" || s == "−") && !prev_is_op => Some(level + 1),
            Node::Op(s) if s == "·" || s == "×" => Some(level + 2),
            _ => pending,
        };
        pending = None;
        match &item {
            Node::Op(s) if s == "," => pending = Some(level + 1),
            Node::Times => pending = Some(level + 3),
            _ => {}
        }
        match &item {
            Node::Fenced { open, close, inner } if width_em(&item) > open_at && *open == "(" => {
                let o = Node::Op((*open).to_string());
                out.push(Piece {
                    width: 0.4,
                    node: o,
                    brk: here,
                    depth,
                });
                pieces(inner, depth + 1, open_at, out);
                out.push(Piece {
                    width: 0.4,
                    node: Node::Op((*close).to_string()),
                    brk: None,
                    depth,
                });
            }
            _ => out.push(Piece {
                width: width_em(&item),
                node: item,
                brk: here,
                depth,
            }),
        }
    }
}

/// The indent of a continuation line, in em.
fn indent_em(first: &Piece) -> f32 {
    if is_relation_op(&first.node) && first.depth == 0 {
        0.0
    } else {
        1.5 + 0.75 * first.depth as f32
    }
}

/// `n` broken into lines no wider than `max_em` (as far as its break points allow): the first
/// line, then continuation lines, each beginning with its relation, operator or factor.
/// A formula that fits is one line.
pub fn break_lines(n: &Node, max_em: f32) -> Vec<Node> {
    if width_em(n) <= max_em {
        return vec![n.clone()];
    }
    let mut ps = Vec::new();
    pieces(n, 0, max_em * 0.6, &mut ps);
    // The width from each piece to the end, so that a break never leaves a stub of a last line.
    let mut tail = vec![0.0f32; ps.len() + 1];
    for (i, p) in ps.iter().enumerate().rev() {
        tail[i] = tail[i + 1] + p.width;
    }
    let mut lines: Vec<Vec<Piece>> = Vec::new();
    let mut cur: Vec<Piece> = Vec::new();
    for (k, p) in ps.into_iter().enumerate() {
        let limit = match (lines.is_empty(), cur.first()) {
            (false, Some(f)) => max_em - indent_em(f),
            _ => max_em,
        };
        let w: f32 = cur.iter().map(|q| q.width).sum();
        if !cur.is_empty() && w + p.width > limit {
            // The best place to break: the lowest penalty among the places that leave the line
            // at least half full (else among all), the latest of equals.
            let mut candidates: Vec<(usize, u32, f32)> = Vec::new();
            let mut acc = 0.0;
            let start = k - cur.len();
            let stub = |j: usize, b: u32| {
                if tail[start + j] < 0.25 * max_em {
                    b + 5
                } else {
                    b
                }
            };
            for (j, q) in cur.iter().enumerate() {
                if let (true, Some(b)) = (j > 0, q.brk) {
                    candidates.push((j, stub(j, b), acc));
                }
                acc += q.width;
            }
            if let Some(b) = p.brk {
                candidates.push((cur.len(), stub(cur.len(), b), acc));
            }
            let full: Vec<_> = candidates
                .iter()
                .filter(|c| c.2 >= limit * 0.5)
                .copied()
                .collect();
            let pool = if full.is_empty() { &candidates } else { &full };
            let best = pool
                .iter()
                .min_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
                .map(|c| c.0);
            if let Some(j) = best {
                let rest = cur.split_off(j);
                lines.push(std::mem::replace(&mut cur, rest));
            }
        }
        cur.push(p);
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
        .into_iter()
        .map(|l| Node::Row(l.into_iter().map(|p| p.node).collect()))
        .collect()
}

fn line_indent(line: &Node) -> f32 {
    let first = match line {
        Node::Row(items) => items.first(),
        other => Some(other),
    };
    match first {
        Some(n) if is_relation_op(n) => 0.0,
        _ => 1.5,
    }
}

/// A formula as an inline `<math>` element no wider than `max_em` where its break points allow:
/// a formula that fits is [`mathml`]'s; a longer one is a left-aligned table of lines broken at
/// relations, then at `+` and `−`, then between factors (inside wide parentheses if need be),
/// continuation lines indented. The HTML writer calls it with the width of the formula's box.
pub fn mathml_broken(n: &Node, max_em: f32) -> String {
    let lines = break_lines(n, max_em);
    if lines.len() < 2 {
        return mathml(n, false);
    }
    let mut out = String::from(
        "<math style=\"vertical-align: top\"><mtable columnalign=\"left\" rowspacing=\"0.3em\">",
    );
    for (i, line) in lines.iter().enumerate() {
        out.push_str(
            "<mtr><mtd columnalign=\"left\" style=\"text-align: left; padding: 0.1em 0\">",
        );
        if i > 0 && line_indent(line) > 0.0 {
            out.push_str(&format!(
                "<mspace width=\"{}em\"></mspace>",
                line_indent(line)
            ));
        }
        match line {
            // A continuation line's leading `+` keeps the spacing of a binary operator.
            Node::Row(items) if i > 0 => {
                out.push_str("<mrow>");
                match items.split_first() {
                    Some((Node::Op(op), rest)) if matches!(op.as_str(), "+" | "−" | "·" | "×") =>
                    {
                        out.push_str(&format!("<mo form=\"infix\">{op}</mo>"));
                        mml_row(rest, &mut out);
                    }
                    _ => mml_row(items, &mut out),
                }
                out.push_str("</mrow>");
            }
            other => mml(other, &mut out),
        }
        out.push_str("</mtd></mtr>");
    }
    out.push_str("</mtable></math>");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doc::formula::*;
    use crate::lang::ast::Rel;

    fn tex_of(s: &str) -> String {
        latex(&node_or_text(s))
    }

    #[test]
    fn products_conjugates_and_fractions() {
        assert_eq!(tex_of("q p q*"), "q p {q}^{*}");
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

    /// The characters a reader sees: the text of the MathML without its tags.
    fn visible(mathml: &str) -> String {
        let mut out = String::new();
        let mut in_tag = false;
        for c in mathml.chars() {
            match c {
                '<' => in_tag = true,
                '>' => in_tag = false,
                c if !in_tag && !c.is_whitespace() => out.push(c),
                _ => {}
            }
        }
        out.replace("&#x2061;", "").replace("&#x2062;", "")
    }

    #[test]
    fn functions_are_applied_and_factors_spaced() {
        let m = mathml(&node_or_text("sin α cos β"), false);
        // sin, U+2061 with a thin space before the bare argument, then a thin space before cos.
        assert!(
            m.contains("<mi>sin</mi><mo rspace=\"0.1667em\">&#x2061;</mo><mi>α</mi>"),
            "{m}"
        );
        assert!(
            m.contains("</mrow><mo rspace=\"0.1667em\">&#x2062;</mo><mrow><mi>cos</mi>"),
            "{m}"
        );
        let m = mathml(&node_or_text("q_z q_x"), false);
        assert!(
            m.contains("</msub><mo rspace=\"0.1667em\">&#x2062;</mo><msub>"),
            "{m}"
        );
        // Plain letters are juxtaposed without a space, as in print.
        let m = mathml(&node_or_text("q p"), false);
        assert!(m.contains("<mi>q</mi><mo>&#x2062;</mo><mi>p</mi>"), "{m}");
        // A parenthesised argument: U+2061 without a space; `R_x` is applied too.
        let m = mathml(&node_or_text("R_x(θ)"), false);
        assert!(m.contains("</msub><mo>&#x2061;</mo><mrow><mo fence"), "{m}");
        // A power of a function: the exponent on the name, U+2061 outside the msup.
        let m = mathml(&node_or_text("sin²(θ/2)"), false);
        assert!(
            m.contains("<msup><mi>sin</mi><mn>2</mn></msup><mo>&#x2061;</mo>"),
            "{m}"
        );
        assert_eq!(tex_of("sin α cos β"), "\\sin \\alpha \\cos \\beta");
        assert_eq!(tex_of("q_z q_x"), "q_{z}\\,q_{x}");
        // After a function of a bare argument, a thin space ends the argument.
        assert_eq!(tex_of("cos θ p_v"), "\\cos \\theta\\,p_{v}");
    }

    #[test]
    fn names_of_several_letters_are_one_italic_identifier() {
        let m = mathml(&node_or_text("speed"), false);
        assert_eq!(m, "<math><mi>𝑠𝑝𝑒𝑒𝑑</mi></math>");
        assert_eq!(tex_of("speed"), "\\mathit{speed}");
    }

    #[test]
    fn subscripted_powers_stack() {
        let m = mathml(&node_or_text("q_y²"), false);
        assert_eq!(
            m,
            "<math><msubsup><mi>q</mi><mi>y</mi><mn>2</mn></msubsup></math>"
        );
        assert_eq!(tex_of("q_y²"), "q_{y}^{2}");
    }

    #[test]
    fn fences_stretch_only_around_tall_content() {
        let m = mathml(&node_or_text("(a + b) c"), false);
        assert!(
            m.contains("<mo fence=\"true\" stretchy=\"false\">(</mo>"),
            "{m}"
        );
        let m = mathml(&node_or_text("(a/2 + b) c"), false);
        assert!(
            m.contains("<mo fence=\"true\" stretchy=\"false\">(</mo>"),
            "{m}"
        );
        let m = mathml(&node_or_text("((1/2)/3 + b) c"), false);
        assert!(m.contains("<mo fence=\"true\">(</mo>"), "{m}");
        let m = mathml(
            &node_or_text("2 ([[1, 0], [0, 1]] + [[1, 0], [0, 1]])"),
            false,
        );
        assert!(m.contains("<mo fence=\"true\">(</mo>"), "{m}");
        let m = mathml(&node_or_text("[[1, 0], [0, 1]]"), false);
        assert!(
            m.contains("<mo fence=\"true\" stretchy=\"true\" symmetric=\"true\">[</mo><mtable>"),
            "{m}"
        );
    }

    const LONG: [&str; 4] = [
        "(q_w p_w - q_x p_x - q_y p_y - q_z p_z)² + (q_w p_x + q_x p_w + q_y p_z - q_z p_y)² + (q_w p_y - q_x p_z + q_y p_w + q_z p_x)²",
        "(p_x q_w + p_y q_z - p_z q_y + p_w q_x) i + (-p_x q_z + p_y q_w + p_z q_x + p_w q_y) j + (p_x q_y - p_y q_x + p_z q_w + p_w q_z) k",
        "((q_v × p_v + q_w p_v) × (-q_v) + q_w (q_v × p_v + q_w p_v) + (-q_v · p_v) (-q_v), (-q_v · p_v) q_w - (q_v × p_v + q_w p_v) · (-q_v))",
        "[[1, 0, 0], [0, 1, 0], [0, 0, 1]] [[cos α, -sin α, 0], [sin α, cos α, 0], [0, 0, 1]] [[cos β, -sin β, 0], [sin β, cos β, 0], [0, 0, 1]]",
    ];

    #[test]
    fn long_formulas_break_into_lines_that_fit() {
        for src in LONG {
            let n = node_or_text(src);
            assert!(!matches!(n, Node::Text(_)), "{src}");
            let max = 24.0;
            assert!(width_em(&n) > max, "{src} is long");
            let lines = break_lines(&n, max);
            assert!(lines.len() >= 2, "{src}: {lines:?}");
            for l in &lines {
                assert!(width_em(l) <= max, "{src}: a line of {} em", width_em(l));
            }
            // Nothing is lost or reordered: the broken formula shows the same characters.
            let broken = mathml_broken(&n, max);
            assert!(
                broken.starts_with("<math style=\"vertical-align: top\"><mtable"),
                "{broken}"
            );
            assert_eq!(visible(&broken), visible(&mathml(&n, false)), "{src}");
            let tex = latex_broken(&n, max);
            assert!(
                tex.starts_with("\\begin{aligned}") && tex.contains(" \\\\ "),
                "{tex}"
            );
        }
        // A formula that fits is left alone.
        let n = node_or_text("q p q*");
        assert_eq!(mathml_broken(&n, 24.0), mathml(&n, false));
        assert_eq!(latex_broken(&n, 24.0), latex(&n));
    }

    #[test]
    fn a_chain_breaks_before_its_relations_and_sums_before_their_signs() {
        let lines = break_lines(
            &formula("a + b + c + d = e + f + g + h = x y z w + x y z w + x y z w"),
            18.0,
        );
        let texts: Vec<String> = lines.iter().map(latex).collect();
        assert!(
            texts
                .iter()
                .skip(1)
                .all(|t| t.starts_with('=') || t.starts_with('+')),
            "{texts:?}"
        );
        // The second line starts at the relation (the lowest penalty), not at a nearer `+`.
        assert_eq!(texts.len(), 2, "{texts:?}");
        assert!(texts[1].starts_with("= x y z w"), "{texts:?}");
        // The step form `= rhs`: the leading relation is never a line by itself.
        let m = mathml_broken(&step_node(Rel::Eq, LONG[1]), 24.0);
        assert!(!m.contains("<mtd columnalign=\"left\" style=\"text-align: left; padding: 0.1em 0\"><mrow><mo>=</mo></mrow></mtd>"), "{m}");
        assert!(m.contains("<mo form=\"infix\">+</mo>"), "{m}");
    }

    #[test]
    fn the_symbols_the_engine_prints_have_latex_forms() {
        // An Euler angle list at a witness, and a figure's caption with a power of ten.
        for s in [
            "[∠(cos 1/2, sin √3/2), ∠(cos -√2/2, sin √2/2)]",
            "10⁻¹⁸, 10⁰ … 10⁹ and 10⁴⁵⁶⁷",
        ] {
            let e = tex_escape(s);
            assert!(!e.contains("[U+"), "{s}: {e}");
        }
        assert!(tex_escape("∠(cos 0, sin 1)").contains("\\angle"));
    }

    #[test]
    fn latex_quotes_open_and_close() {
        assert_eq!(
            tex_escape("see \"2D rotation\" and 'q p q*' (\"here\")"),
            "see ``2D rotation'' and `q p q*' (``here'')"
        );
        assert_eq!(tex_escape("don't"), "don't");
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

#[cfg(test)]
mod grouping_tests {
    use super::*;
    use crate::doc::formula::*;

    fn tex_of(s: &str) -> String {
        latex(&node_or_text(s))
    }

    #[test]
    fn groupings_are_drawn_as_written() {
        // The author's parentheses are kept, even where the algebra makes them redundant.
        assert_eq!(tex_of("(p q) r"), "\\left(p q\\right) r");
        assert_eq!(tex_of("p (q r)"), "p \\left(q r\\right)");
        assert_eq!(tex_of("p q r"), "p q r");
        assert_eq!(tex_of("(a + b) + c"), "\\left(a + b\\right) + c");
        assert_eq!(
            tex_of("(-q) v (-q)*"),
            "\\left( - q\\right) v {\\left( - q\\right)}^{*}"
        );
        assert_eq!(tex_of("-q v q*"), "- q v {q}^{*}");
        assert_eq!(tex_of("(q_w)^2"), "{\\left(q_{w}\\right)}^{2}");
        assert_eq!(tex_of("(sin θ)^2"), "{\\left(\\sin \\theta\\right)}^{2}");
        // Where precedence needs them too, one pair; a doubled pair is drawn once.
        assert_eq!(tex_of("a - (b + c)"), "a - \\left(b + c\\right)");
        assert_eq!(tex_of("a + (-b)"), "a + \\left( - b\\right)");
        assert_eq!(tex_of("((p q)) r"), "\\left(p q\\right) r");
        // A function's argument keeps its usual single pair; a tuple is not a grouping.
        assert_eq!(
            tex_of("sin(θ/2)"),
            "\\sin \\left(\\frac{\\theta}{2}\\right)"
        );
        assert_eq!(
            tex_of("sin((θ/2))"),
            "\\sin \\left(\\frac{\\theta}{2}\\right)"
        );
        assert_eq!(tex_of("sin(θ)^2"), "\\sin^{2} \\theta");
        assert_eq!(tex_of("(1, 2, 2, 0)/3"), "\\left(1, 2, 2, 0\\right)/3");
        assert_eq!(tex_of("((1, 2, 2, 0))"), "\\left(1, 2, 2, 0\\right)");
        // The fraction bar groups a quotient's parts.
        assert_eq!(tex_of("(a + b)/2"), "\\frac{a + b}{2}");
        assert_eq!(tex_of("(-a)/b"), "- \\frac{a}{b}");
        // MathML: the group is one fenced row.
        let m = mathml(&node_or_text("(p q) r"), false);
        assert!(
            m.starts_with("<math><mrow><mrow><mo fence=\"true\" stretchy=\"false\">(</mo><mrow><mi>p</mi><mo>&#x2062;</mo><mi>q</mi></mrow><mo fence=\"true\" stretchy=\"false\">)</mo></mrow>"),
            "{m}"
        );
        let m = mathml(&node_or_text("p (q r)"), false);
        assert!(m.starts_with("<math><mrow><mi>p</mi>"), "{m}");
    }

    #[test]
    fn the_authors_tex_passes_through_where_it_is_safe() {
        for safe in [
            "\\mathbb{R}^3",
            "\\|v\\|",
            "\\operatorname{SO}(3)",
            "a \\, b",
        ] {
            assert!(tex_passes_through(safe), "{safe}");
            assert_eq!(latex(&Node::Tex(safe.into())), format!("{{{safe}}}"));
            // HTML has no TeX: the text as written.
            assert!(
                mathml(&Node::Tex(safe.into()), false).contains("<mtext>"),
                "{safe}"
            );
        }
        // What could break the document, or reach outside the formula, is set as text.
        for unsafe_ in [
            "\\input{x}",
            "\\def\\a{b}",
            "a}{",
            "{a",
            "a & b",
            "50%",
            "#1",
            "a \\\\ b",
            "$x$",
            "\\end{document}",
        ] {
            assert!(!tex_passes_through(unsafe_), "{unsafe_}");
            assert!(
                latex(&Node::Tex(unsafe_.into())).starts_with("\\text{"),
                "{unsafe_}"
            );
        }
    }
}
