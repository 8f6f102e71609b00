//! Warnings: where the mathematics is likely not what was meant, though nothing fails. A
//! rotation about an axis that is not a unit vector (`axis_angle([1, 1, 1], 120°)` is not a
//! unit quaternion), the matrix of a quaternion that is not known to be unit (`matrix(q)` is
//! a rotation only for `|q| = 1`), an assumption that no later statement of its section
//! uses, and `$…$` mathematics in a note (`by`, `erratum`, `mistake`) that does not parse (a
//! handout shows it as written). The first two are decided exactly, in the statement's own
//! context.

use super::scope::Checker;
use super::{Item, Verdict};
use crate::lang::ast::{
    Assume, BinOp, ChainItem, Expr, ExprKind, File, Func, MetaKey, NormStyle, StmtKind,
};
use crate::lang::eval::{collect_names, for_each_child, Value};
use crate::lang::Span;
use crate::scalar::Scalar;
use std::collections::HashMap;

/// What the exact check says about `|x|² = 1`.
enum Unit {
    Yes,
    No,
    Unknown,
}

// `Unknown` is an evaluation that failed: the statement's own report says why.

/// Whether `|e|² - 1` is exactly zero where `e` is evaluated.
fn is_unit(ck: &mut Checker<'_>, e: &Expr) -> Unit {
    let sq = Expr::new(
        ExprKind::Binary {
            op: BinOp::Sub,
            lhs: Box::new(Expr::new(
                ExprKind::Pow {
                    base: Box::new(Expr::new(
                        ExprKind::Norm {
                            arg: Box::new(e.clone()),
                            style: NormStyle::Single,
                        },
                        e.span,
                    )),
                    exp: 2,
                },
                e.span,
            )),
            rhs: Box::new(Expr::new(
                ExprKind::Number(num_rational::BigRational::from_integer(
                    num_bigint::BigInt::from(1),
                )),
                e.span,
            )),
        },
        e.span,
    );
    match ck.eval_exact(&sq) {
        // Normal forms are unique: a difference that is not the zero normal form is not
        // identically zero.
        Ok(Value::Scalar(x)) if x.err().is_none() => match x.zero_status() {
            Some(true) => Unit::Yes,
            _ => Unit::No,
        },
        _ => Unit::Unknown,
    }
}

/// Whether the steps a statement added (`items`) are all verified, and there is one.
fn all_verified(items: &[Item]) -> bool {
    let verdicts = Item::verdicts(items);
    !verdicts.is_empty() && verdicts.iter().all(|v| *v == Verdict::Verified)
}

/// Warnings about the rotations in the expressions `es` of one statement (and in the `let`s
/// they use, judged under the assumptions in force here): an `axis_angle` whose axis is not a
/// unit vector, a `matrix(q)` whose quaternion is not a unit quaternion. Each is
/// `(span, message)`.
///
/// A warning must be one the author can act on. So where the quaternion or axis is symbolic
/// ("not known to be unit") and every step of the claim (`claim`: the statement and the index
/// of its first item) was verified, there is none: the identity holds for every value, unit or
/// not (`matrix(-q) = matrix(q)`), and no assumption would change its verdict. Where a step
/// failed, the claim is checked once more with `assume |u| = 1` in force for the declared
/// vectors and quaternions the call names, and the warning stays only if that changes a
/// verdict: a refutation that
/// holds for unit values too (`axis_angle(u, θ + 2π) = axis_angle(u, θ)` is off by a sign
/// whatever `u` is) is not about the unit constraint. A statement gets at most one warning that a
/// symbolic quaternion is not known to be unit (`matrix(-q) = matrix(q)` names `q` once, at a
/// call whose argument is a name where there is one, since that is where `assume |q| = 1`
/// can be written). A numeric axis or quaternion that is not unit is always a warning: it is
/// a slip in the numbers whatever the verdict.
pub(super) fn rotations(
    ck: &mut Checker<'_>,
    es: &[&Expr],
    claim: Option<(&crate::lang::ast::Stmt, usize)>,
    out: &mut Vec<(Span, String)>,
) {
    let holds =
        claim.is_some_and(|(_, before)| all_verified(ck.items.get(before..).unwrap_or(&[])));
    let mut calls: Vec<(Func, Expr)> = Vec::new();
    let mut seen = Vec::new();
    for e in es {
        collect_calls(e, &ck.env.lets, &mut seen, &mut calls);
    }
    // The one symbolic `matrix` warning is written at a name's call where there is one.
    calls.sort_by_key(|(f, a)| {
        *f == Func::Matrix && has_names(a) && !matches!(a.kind, ExprKind::Name(_))
    });
    // One warning a statement for each quaternion or axis, at its first call.
    let mut warned: Vec<(Func, String)> = Vec::new();
    let mut symbolic_matrix = false;
    // The names whose unit constraint would change no verdict of the claim.
    let mut quiet: Vec<Vec<String>> = Vec::new();
    for (func, arg) in calls {
        if out.iter().any(|(s, _)| *s == arg.span) {
            continue;
        }
        let shown = crate::lang::to_source(&arg);
        let symbolic = has_names(&arg);
        if (symbolic && holds)
            || warned.contains(&(func, shown.clone()))
            || (symbolic && func == Func::Matrix && symbolic_matrix)
        {
            continue;
        }
        let unit = is_unit(ck, &arg);
        if let (Some((st, before)), true, Unit::No) = (claim, symbolic, &unit) {
            let mut names = Vec::new();
            collect_names(&arg, &mut names);
            names.sort();
            names.dedup();
            if quiet.contains(&names) || !ck.unit_changes_verdicts(st, &names, before) {
                quiet.push(names);
                continue;
            }
        }
        warned.push((func, shown.clone()));
        // Only a declared name can be assumed to be unit.
        let assume = if matches!(arg.kind, ExprKind::Name(_)) {
            format!(": add `assume |{shown}| = 1`")
        } else {
            String::new()
        };
        match (func, unit) {
            (Func::AxisAngle, Unit::No) if symbolic => out.push((
                arg.span,
                format!("the axis `{shown}` is not known to be a unit vector, so `axis_angle` may not build a unit quaternion{assume}"),
            )),
            (Func::AxisAngle, Unit::No) => out.push((
                arg.span,
                format!("the axis `{shown}` is not a unit vector, so `axis_angle` does not build a unit quaternion (the rotation by θ about it is `axis_angle({shown}/|{shown}|, θ)`)"),
            )),
            (Func::Matrix, Unit::No) if symbolic => {
                symbolic_matrix = true;
                out.push((
                    arg.span,
                    format!("`matrix({shown})` is a rotation matrix only for a unit quaternion, and `{shown}` is not known to be one{assume}"),
                ))
            }
            (Func::Matrix, Unit::No) => out.push((
                arg.span,
                format!("`{shown}` is not a unit quaternion, so `matrix({shown})` is not a rotation matrix"),
            )),
            _ => {}
        }
    }
}

fn has_names(e: &Expr) -> bool {
    let mut names = Vec::new();
    collect_names(e, &mut names);
    !names.is_empty()
}

/// The arguments of the `axis_angle` (the axis) and `matrix` calls in `e`, outermost first,
/// and in the bodies of the `lets` it names (each body once: `seen`).
fn collect_calls(
    e: &Expr,
    lets: &HashMap<String, Expr>,
    seen: &mut Vec<String>,
    out: &mut Vec<(Func, Expr)>,
) {
    match &e.kind {
        ExprKind::Call { func, args } => {
            if let (Func::AxisAngle | Func::Matrix, Some(a)) = (func, args.first()) {
                out.push((*func, a.clone()));
            }
        }
        ExprKind::Name(n) if !seen.contains(n) => {
            if let Some(body) = lets.get(n) {
                seen.push(n.clone());
                collect_calls(body, lets, seen, out);
            }
        }
        _ => {}
    }
    for_each_child(e, &mut |c| collect_calls(c, lets, seen, out));
}

/// Whether a name written in a statement concerns the symbol (or part) `target`: the same
/// name, a part of it (`q_w` for `q`), the whole of a part (`q` for `q_w`), or an overlapping
/// part (`q_x` and `q_v`).
fn touches(name: &str, target: &str) -> bool {
    super::scope::overlaps(name, target)
}

/// The expressions a statement uses.
fn stmt_exprs(kind: &StmtKind) -> Vec<&Expr> {
    match kind {
        StmtKind::Claim(c) => {
            let mut v = vec![&c.first];
            for it in &c.items {
                match it {
                    ChainItem::Step(s) => v.push(&s.expr),
                    ChainItem::With(w) => v.extend(w.substs.iter().map(|s| &s.value)),
                    ChainItem::Invalid { .. } => {}
                }
            }
            v
        }
        StmtKind::Show(e) => vec![e],
        StmtKind::Figure(f) => f.exprs(),
        _ => Vec::new(),
    }
}

/// The names an assumption is about.
fn assumed_names(a: &Assume) -> Vec<String> {
    let mut names = Vec::new();
    match a {
        Assume::Subst(s) => names.push(s.target.name.clone()),
        Assume::Unit { arg } => collect_names(arg, &mut names),
        Assume::NonZero { expr } => collect_names(expr, &mut names),
        Assume::Order { expr, .. } => collect_names(expr, &mut names),
        Assume::Range { angle, .. } => names.push(angle.name.clone()),
    }
    names
}

/// Assumptions that no later claim or `show` of their section uses, directly or through the
/// `let`s and substitutions it uses: `(span, message)`.
pub(super) fn unused_assumptions(file: &File) -> Vec<(Span, String)> {
    let mut lets: HashMap<String, Expr> = HashMap::new();
    for st in &file.stmts {
        if let StmtKind::Let(l) = &st.kind {
            lets.entry(l.name.name.clone())
                .or_insert_with(|| l.value.clone());
        }
    }
    // The statements of each section, by index.
    let mut sections: Vec<Vec<usize>> = vec![Vec::new()];
    for (i, st) in file.stmts.iter().enumerate() {
        if matches!(&st.kind, StmtKind::Meta(m) if m.key == MetaKey::Section) {
            sections.push(Vec::new());
        }
        if let Some(s) = sections.last_mut() {
            s.push(i);
        }
    }
    let mut out = Vec::new();
    for sec in sections {
        // The substitutions of the section: a use of the target is a use of the value's names.
        let mut substs: Vec<(String, Expr)> = Vec::new();
        for &i in &sec {
            if let Some(StmtKind::Assume(Assume::Subst(s))) = file.stmts.get(i).map(|s| &s.kind) {
                substs.push((s.target.name.clone(), s.value.clone()));
            }
        }
        // The order assumptions of the section with the names they relate (through `let`s).
        let mut orders: Vec<(usize, Vec<String>)> = Vec::new();
        for &i in &sec {
            if let Some(StmtKind::Assume(a @ (Assume::Order { .. } | Assume::Range { .. }))) =
                file.stmts.get(i).map(|s| &s.kind)
            {
                let mut names = assumed_names(a);
                let mut k = 0;
                while k < names.len() && names.len() < 10_000 {
                    let n = names.get(k).cloned().unwrap_or_default();
                    if let Some(body) = lets.get(&n) {
                        collect_names(body, &mut names);
                    }
                    k += 1;
                }
                orders.push((i, names));
            }
        }
        for (pos, &i) in sec.iter().enumerate() {
            let Some(st) = file.stmts.get(i) else {
                continue;
            };
            let StmtKind::Assume(a) = &st.kind else {
                continue;
            };
            let about = assumed_names(a);
            if about.is_empty() {
                continue;
            }
            // What the assumption is about, through the `let`s it names: `assume u > 0` with
            // `let u = 2 t`, `let t = x + 1` is about `x`, which `claim x > -1` uses (and its
            // certificate cites the assumption).
            let mut reach = about.clone();
            let mut k = 0;
            while k < reach.len() && reach.len() < 10_000 {
                let n = reach.get(k).cloned().unwrap_or_default();
                if let Some(body) = lets.get(&n) {
                    collect_names(body, &mut reach);
                }
                k += 1;
            }
            let mut used: Vec<String> = Vec::new();
            for &j in sec.iter().skip(pos + 1) {
                if let Some(later) = file.stmts.get(j) {
                    for e in stmt_exprs(&later.kind) {
                        collect_names(e, &mut used);
                    }
                }
            }
            // Through `let`s, substitutions and the section's other order assumptions, to a
            // fixed point: an order assumption about a name a statement uses brings in the
            // names it relates it to (`assume x > y`, `assume y > 1`: a certificate of
            // `x > 1` cites both).
            let mut k = 0;
            while k < used.len() && used.len() < 10_000 {
                let n = used.get(k).cloned().unwrap_or_default();
                if let Some(body) = lets.get(&n) {
                    collect_names(body, &mut used);
                }
                for (t, v) in &substs {
                    if touches(&n, t) {
                        collect_names(v, &mut used);
                    }
                }
                for (j, other) in &orders {
                    if *j != i && other.iter().any(|o| touches(&n, o)) {
                        for o in other {
                            if !used.contains(o) {
                                used.push(o.clone());
                            }
                        }
                    }
                }
                k += 1;
            }
            let mentioned = reach.iter().any(|a| used.iter().any(|u| touches(u, a)));
            if !mentioned {
                let list: Vec<String> = about.iter().map(|n| format!("`{n}`")).collect();
                out.push((
                    st.span,
                    format!(
                        "this assumption is not used: no later claim or `show` of its section mentions {}",
                        list.join(" or ")
                    ),
                ));
            }
        }
    }
    out
}

/// `$…$` mathematics in the notes of steps (`by "…"`, `erratum "…"`, `mistake "…"`) that does
/// not parse: a handout shows it as written, so it is a warning, never a failure. Each is
/// `(span, message)`, the span in `src` (the whole string literal where escapes inside it
/// make the note's text differ from its source).
pub(super) fn note_math(file: &File, src: &str) -> Vec<(Span, String)> {
    let mut out = Vec::new();
    for st in &file.stmts {
        let StmtKind::Claim(c) = &st.kind else {
            continue;
        };
        for it in &c.items {
            let ChainItem::Step(step) = it else {
                continue;
            };
            let notes = [
                ("by", &step.by),
                ("erratum", &step.erratum),
                ("mistake", &step.mistake),
            ];
            for (kw, note) in notes {
                let Some(note) = note else { continue };
                let (_, diags) = crate::literate::note_inlines(&note.text);
                if diags.is_empty() {
                    continue;
                }
                // The inside of the literal, between its quotes.
                let raw = src.get(note.span.start..note.span.end).unwrap_or("");
                let open = raw.chars().next().map_or(0, char::len_utf8);
                let close = raw.chars().next_back().map_or(0, char::len_utf8);
                let inner = raw.get(open..raw.len().saturating_sub(close));
                let exact = inner == Some(note.text.as_str());
                for d in diags {
                    let shown = note.text.get(d.span.start..d.span.end).unwrap_or("");
                    let span = if exact {
                        let at = note.span.start + open;
                        // An empty span covers the character it points at.
                        let end = if d.span.end > d.span.start {
                            d.span.end
                        } else {
                            let next = note.text.get(d.span.start..).and_then(|r| r.chars().next());
                            d.span.start + next.map_or(0, char::len_utf8)
                        };
                        Span::new(at + d.span.start, at + end)
                    } else {
                        note.span
                    };
                    out.push((
                        span,
                        format!(
                            "the mathematics `{shown}` in this `{kw}` note does not parse ({}): a handout shows it as written",
                            d.message
                        ),
                    ));
                }
            }
        }
    }
    out
}
