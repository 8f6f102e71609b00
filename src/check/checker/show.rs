//! `show`: a value evaluated exactly and in `f64` beside it, its unknown signs `σ` shown as the
//! values the order assumptions decide or named by their roots once for the file
//! (`Checker::sign_names`), long polynomials abbreviated.

use crate::check::fmt::{fmt_diff, fmt_f64, show_components};
use crate::check::scope::Checker;
use crate::check::sides::flatten;
use crate::check::trace::*;
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::poly::Var;
use crate::lang::ast::{Expr, Stmt};
use crate::lang::eval::{kind_name, EvalError, Value};
use crate::scalar::Scalar;
use num_bigint::BigInt;

/// `n` in subscript digits: `12` is `₁₂`.
fn subscript(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| {
            c.to_digit(10)
                .and_then(|d| char::from_u32('₀' as u32 + d))
                .unwrap_or(c)
        })
        .collect()
}

/// `text` with each sign name `σₖ` (σ and its whole run of subscript digits) renamed by
/// `names` (from, to); other names are kept.
fn rename_signs(text: &str, names: &[(String, String)]) -> String {
    if names.iter().all(|(a, b)| a == b) {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c != 'σ' {
            out.push(c);
            continue;
        }
        let mut name = String::from(c);
        while let Some(&d) = chars.peek() {
            if !('₀'..='₉').contains(&d) {
                break;
            }
            name.push(d);
            chars.next();
        }
        match names.iter().find(|(from, _)| *from == name) {
            Some((_, to)) => out.push_str(to),
            None => out.push_str(&name),
        }
    }
    out
}

/// A long polynomial shown by its degree, its first terms and its last ones (the minimal
/// polynomial of `cos(1°)` has degree 48 and 25 coefficients of up to 18 digits).
fn abbreviate_polynomial(p: &str) -> String {
    const MAX: usize = 160;
    if p.chars().count() <= MAX {
        return p.to_string();
    }
    // Term boundaries are the spaces before `+` and `-`.
    let bounds: Vec<usize> = p
        .match_indices(" + ")
        .chain(p.match_indices(" - "))
        .map(|(i, _)| i)
        .collect();
    let head_end = bounds.iter().copied().filter(|&i| i >= 40).min();
    let tail_start = bounds.iter().copied().filter(|&i| p.len() - i >= 30).max();
    let degree = p
        .split_whitespace()
        .find_map(|t| t.split("x^").nth(1).and_then(|d| d.parse::<u32>().ok()));
    match (head_end, tail_start, degree) {
        (Some(h), Some(t), Some(d)) if h < t => {
            format!("{} … {} (degree {d})", &p[..h], p[t..].trim_start())
        }
        _ => p.to_string(),
    }
}

impl Checker<'_> {
    pub(super) fn show(&mut self, st: &Stmt, e: &Expr) {
        let v = match self.eval_exact(e) {
            Ok(v) => v,
            Err(err) => {
                self.error_item(st.line, Statement::Show, &err, self.text(e.span));
                return;
            }
        };
        self.shown_kinds
            .push((st.line, crate::lang::eval::kind_name(&v)));
        let (vals, shape) = match &v {
            Value::Angle(a) => {
                let a = crate::lang::domain::fold_exact(a);
                let deg = &a.pi * num_rational::BigRational::from_integer(BigInt::from(180));
                let txt = if a.terms.is_empty() {
                    format!("{}°", deg)
                } else {
                    self.text(e.span)
                };
                self.items.push(Item::Show(ShowTrace {
                    line: st.line,
                    expr: self.text(e.span),
                    parsed: Some(e.clone()),
                    exact_math: ValueMath::of(&txt),
                    exact: txt,
                    float: None,
                    float_error: None,
                }));
                return;
            }
            Value::Angles(l) => {
                // Angles are shown in degrees where they are recognised exactly, else by their
                // cosine and sine; the f64 column is each angle's atan2 in degrees.
                let exact = with_ctx(&self.sec.ctx, || {
                    let parts: Vec<String> = l
                        .iter()
                        .map(|a| match a.degrees {
                            Some(_) => crate::lang::eval::angle_text(a),
                            None => format!("∠(cos {}, sin {})", a.cos.display(), a.sin.display()),
                        })
                        .collect();
                    format!("[{}]", parts.join(", "))
                });
                let float = l
                    .iter()
                    .map(|a| {
                        let d = with_ctx(&self.sec.ctx, || a.sin.to_f64().atan2(a.cos.to_f64()));
                        format!("{}°", fmt_f64(d.to_degrees()))
                    })
                    .collect::<Vec<_>>();
                self.items.push(Item::Show(ShowTrace {
                    line: st.line,
                    expr: self.text(e.span),
                    parsed: Some(e.clone()),
                    exact_math: ValueMath::of(&exact),
                    exact,
                    float: Some(format!("[{}]", float.join(", "))),
                    float_error: None,
                }));
                return;
            }
            Value::Branches(bs) => {
                // A case split is shown branch by branch, each under its own side condition.
                let parts: Vec<String> = bs
                    .iter()
                    .filter_map(|(label, b)| {
                        let (vals, shape) = flatten(b)?;
                        let shown = with_ctx(&self.sec.ctx, || {
                            show_components(
                                &vals.iter().map(|x| x.display()).collect::<Vec<_>>(),
                                shape,
                            )
                        });
                        Some(format!("{label}: {shown}"))
                    })
                    .collect();
                self.items.push(Item::Show(ShowTrace {
                    line: st.line,
                    expr: self.text(e.span),
                    parsed: Some(e.clone()),
                    exact_math: ValueMath(None),
                    exact: parts.join("; "),
                    float: None,
                    float_error: None,
                }));
                return;
            }
            other => match flatten(other) {
                Some(t) => t,
                None => {
                    let err = EvalError {
                        span: e.span,
                        message: format!("cannot show {}", kind_name(other)).into(),
                        kind: crate::lang::eval::ErrorKind::Type,
                    };
                    self.error_item(st.line, Statement::Show, &err, self.text(e.span));
                    return;
                }
            },
        };
        // The unknown signs that the order assumptions decide are replaced by their values
        // (`assume x ≥ 0`: `√(x²)` is `x`), and the others named once for the file.
        let vals = self.resolve_signs(vals);
        let names = self.file_sign_names(&vals);
        let mut exact = with_ctx(&self.sec.ctx, || {
            show_components(&vals.iter().map(|x| x.display()).collect::<Vec<_>>(), shape)
        });
        exact = rename_signs(&exact, &names);
        let numeric = vals.iter().all(|x| x.is_numeric());
        let mut conds = Vec::new();
        for x in &vals {
            conds.extend(x.conds().iter().cloned());
        }
        let pt = self.good_point(&[], &conds, 0, &|_| true);
        let fl = pt
            .as_ref()
            .and_then(|p| self.eval_f64(e, p).ok())
            .and_then(|fv| flatten(&fv));
        let (float, float_error) = match fl {
            Some((fs, _)) => {
                let f = show_components(&fs.iter().map(|v| fmt_f64(*v)).collect::<Vec<_>>(), shape);
                // A value that is not a finite number (`NaN`, an infinity) has no rounding
                // error to report.
                let err = if numeric && fs.iter().all(|v| v.is_finite()) {
                    // f64 − exact, computed exactly (the f64 value is a rational) and then
                    // rounded: the signed rounding error of the largest magnitude.
                    let mut worst = 0.0f64;
                    for (a, b) in fs.iter().zip(&vals) {
                        let Some(fa) = num_rational::BigRational::from_float(*a) else {
                            continue;
                        };
                        let d = with_ctx(&self.sec.ctx, || {
                            (Ex::from_rational(&fa) - b.clone()).to_f64()
                        });
                        if d.abs() > worst.abs() {
                            worst = d;
                        }
                    }
                    Some(fmt_diff(worst))
                } else {
                    None
                };
                (Some(f), err)
            }
            None => (None, None),
        };
        // A number of a cyclotomic field is also given by its minimal polynomial. It is computed
        // after the f64 value and its rounding error, which are cheap: a minimal polynomial of
        // high degree takes seconds, and what is computed after it would meet the statement's
        // time limit on a loaded machine, so the report would depend on the load.
        if let [x] = vals.as_slice() {
            if let Some(mp) = x.minimal_polynomial() {
                exact = format!("{exact}, a root of {}", abbreviate_polynomial(&mp));
            } else if let Some(d) = x.algebraic_degree() {
                // Beyond the cyclotomic fields: the degree of the minimal polynomial.
                exact = format!("{exact}, an algebraic number of degree {d}");
            }
        }
        self.items.push(Item::Show(ShowTrace {
            line: st.line,
            expr: self.text(e.span),
            parsed: Some(e.clone()),
            exact_math: ValueMath::of(&exact),
            exact,
            float,
            float_error,
        }));
    }

    /// The unknown signs of `vals` (numerators and denominators) in the statement's context.
    fn signs_of(&self, vals: &[Ex]) -> Vec<Var> {
        let mut signs: Vec<Var> = Vec::new();
        for x in vals {
            for p in [x.num(), x.den()].into_iter().flatten() {
                for v in self.sec.ctx.signs_in(p) {
                    if !signs.contains(&v) {
                        signs.push(v);
                    }
                }
            }
        }
        signs
    }

    /// `vals` with each unknown sign `σ` that the order assumptions in force decide (a
    /// certificate of `r ≥ 0` or of `-r ≥ 0` for its root `r`) replaced by that sign; a value
    /// whose signs none decides, or that cannot be rewritten, is kept as it is.
    fn resolve_signs(&self, vals: Vec<Ex>) -> Vec<Ex> {
        let signs = self.signs_of(&vals);
        if signs.is_empty() {
            return vals;
        }
        let decided = self.decided_signs(&signs);
        if decided.is_empty() {
            return vals;
        }
        let ctx = self.sec.ctx.clone();
        vals.into_iter()
            .map(|x| {
                let (Some(n), Some(d)) = (x.num(), x.den()) else {
                    return x;
                };
                let (Ok(n), Ok(d)) = (ctx.assign_signs(n, &decided), ctx.assign_signs(d, &decided))
                else {
                    return x;
                };
                // The denominator was one already: its condition is among `x`'s.
                let y = with_ctx(&ctx, || Ex::poly(&ctx, n).div_nonzero(Ex::poly(&ctx, d)));
                if y.err().is_some() {
                    return x;
                }
                y.with_conds(x.conds())
            })
            .collect()
    }

    /// The file's names of the unknown signs of `vals`, as pairs (the statement's name, the
    /// file's): a sign is named by its root, so the same root's sign is the same `σₖ` in every
    /// `show` of the file, numbered in the order of first appearance.
    fn file_sign_names(&mut self, vals: &[Ex]) -> Vec<(String, String)> {
        let ctx = self.sec.ctx.clone();
        let gens = ctx.gens();
        let mut out = Vec::new();
        for v in self.signs_of(vals) {
            let (Some(g), Some((r, d))) = (gens.get(v as usize), ctx.sign_root(v)) else {
                continue;
            };
            let key = match d {
                Some(d) => format!("{} / {}", ctx.display(&r), ctx.display(&d)),
                None => ctx.display(&r),
            };
            let at = match self.sign_names.iter().position(|k| *k == key) {
                Some(i) => i,
                None => {
                    self.sign_names.push(key);
                    self.sign_names.len() - 1
                }
            };
            out.push((g.name.clone(), format!("σ{}", subscript(at + 1))));
        }
        out
    }
}
