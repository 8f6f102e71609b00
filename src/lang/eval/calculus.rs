//! `diff`, `jacobian` and `rank` in the evaluator.
//!
//! A derivative is taken of the expression with the variable free: when the variable is
//! substituted (`with β = 90°`), the expression is evaluated with the substitution blocked,
//! differentiated, and the substitution is applied to the derivative, so that
//! `diff(E, β) with β = 90°` is the derivative at 90°, not the derivative of a constant. The
//! exact domain differentiates exactly (a derivation of the tower); the `f64` domain reports a
//! central difference with Richardson extrapolation beside the verdict; the point domain
//! declines, so such steps are decided by normal forms.

use super::super::ast::{DeclKind, Expr, ExprKind};
use super::super::diag::Span;
use super::super::value::Value;
use super::{err, Domain, ErrorKind, EvalError, Evaluator};
use crate::geom::{Mat, Quat, Vec3};
use crate::scalar::Scalar;

/// How a domain takes derivatives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DiffMode {
    /// Exactly, through [`Domain::diff`].
    Exact,
    /// Numerically, by moving the variable's value ([`Domain::var_value`]).
    Numeric,
    /// Not at all (the point domain): the step is decided by normal forms.
    Unsupported,
}

/// A variable of differentiation.
#[derive(Clone, Debug)]
pub struct DiffVar {
    /// Its name.
    pub name: String,
    /// Whether it is an angle (differentiated in radians).
    pub angle: bool,
}

/// Applies `f` to every scalar of a value (angles are not differentiable values).
fn map_scalars<T: Clone, F>(v: Value<T>, span: Span, f: &mut F) -> Result<Value<T>, EvalError>
where
    F: FnMut(&T) -> Result<T, EvalError>,
{
    let mut go = |x: &T| f(x);
    Ok(match v {
        Value::Scalar(s) => Value::Scalar(go(&s)?),
        Value::Vector(v) => Value::Vector(Vec3::new(go(&v.x)?, go(&v.y)?, go(&v.z)?)),
        Value::Quat(q) => Value::Quat(Quat::new(go(&q.x)?, go(&q.y)?, go(&q.z)?, go(&q.w)?)),
        Value::Matrix(m) => {
            let mut data = Vec::with_capacity(m.entries().len());
            for x in m.entries() {
                data.push(go(x)?);
            }
            Value::Matrix(
                Mat::new(m.rows(), m.cols(), data)
                    .map_err(|e| err(span, ErrorKind::Type, e.to_string()))?,
            )
        }
        Value::Angle(_) => {
            return Err(err(
                span,
                ErrorKind::Type,
                "type error: `diff` of an angle: differentiate its cosine or sine, or use the angle as a number",
            ))
        }
        Value::Angles(_) => {
            return Err(err(
                span,
                ErrorKind::Type,
                "type error: `diff` of a list of angles: differentiate the cosines or sines of its angles",
            ))
        }
        Value::Branches(bs) => {
            let mut out = Vec::new();
            for (l, b) in bs {
                out.push((l, map_scalars(b, span, f)?));
            }
            Value::Branches(out)
        }
    })
}

/// The scalars of a value in order (a scalar, a vector's x y z, a quaternion's x y z w).
fn components<T: Clone>(v: &Value<T>) -> Option<Vec<T>> {
    match v {
        Value::Scalar(s) => Some(vec![s.clone()]),
        Value::Vector(v) => Some(vec![v.x.clone(), v.y.clone(), v.z.clone()]),
        Value::Quat(q) => Some(vec![q.x.clone(), q.y.clone(), q.z.clone(), q.w.clone()]),
        _ => None,
    }
}

/// The scalars of a value that `jacobian` differentiates: those of [`components`], and the
/// entries of a list of any other length than 3 (a column, `[f, g]`) or of a row.
fn list_components<T: Clone>(v: &Value<T>) -> Option<Vec<T>> {
    match v {
        Value::Matrix(m) if m.cols() == 1 || m.rows() == 1 => Some(m.entries().to_vec()),
        other => components(other),
    }
}

/// Combines central differences with steps `h` and `h/2` by Richardson extrapolation:
/// `(4 D(h/2) - D(h)) / 3`.
fn richardson<T: Scalar>(vals: [Value<T>; 4], h: &T, span: Span) -> Result<Value<T>, EvalError> {
    let [plus, minus, plus2, minus2] = vals;
    let (Some(p), Some(m), Some(p2), Some(m2)) =
        (flat(&plus), flat(&minus), flat(&plus2), flat(&minus2))
    else {
        return Err(err(
            span,
            ErrorKind::Type,
            "type error: `diff` needs a scalar, vector, quaternion or matrix",
        ));
    };
    let mut out = Vec::with_capacity(p.len());
    for i in 0..p.len().min(m.len()).min(p2.len()).min(m2.len()) {
        let d1 = (p[i].clone() - m[i].clone()).div(T::from_int(2) * h.clone());
        let d2 = (p2[i].clone() - m2[i].clone()).div(h.clone());
        out.push((T::from_int(4) * d2 - d1).div(T::from_int(3)));
    }
    let mut it = out.into_iter();
    let mut next = |x: &T| -> Result<T, EvalError> { Ok(it.next().unwrap_or_else(|| x.clone())) };
    map_scalars(plus, span, &mut next)
}

fn flat<T: Clone>(v: &Value<T>) -> Option<Vec<T>> {
    match v {
        Value::Matrix(m) => Some(m.entries().to_vec()),
        other => components(other),
    }
}

impl<D: Domain> Evaluator<'_, D> {
    /// The variable named by a `diff` or `jacobian` argument.
    fn diff_var(&self, e: &Expr) -> Result<DiffVar, EvalError> {
        let ExprKind::Name(n) = &e.kind else {
            return Err(err(
                e.span,
                ErrorKind::Type,
                "differentiate with respect to a declared scalar or angle, written by its name",
            ));
        };
        match self.env.decls.get(n) {
            Some(DeclKind::Scalar) => Ok(DiffVar {
                name: n.clone(),
                angle: false,
            }),
            Some(DeclKind::Angle) => Ok(DiffVar {
                name: n.clone(),
                angle: true,
            }),
            Some(k) => Err(err(
                e.span,
                ErrorKind::Type,
                format!(
                    "type error: `{n}` is a {}; differentiate with respect to a declared scalar or angle",
                    k.keyword()
                ),
            )),
            None if self.env.lets.contains_key(n) => Err(err(
                e.span,
                ErrorKind::Type,
                format!("type error: `{n}` is a definition (`let`), not a variable; differentiate with respect to a declared scalar or angle"),
            )),
            None => match self.env.known_names().iter().find(|k| *k == n) {
                Some(_) => Err(err(
                    e.span,
                    ErrorKind::Type,
                    format!("type error: `{n}` is a part of a declared vector or quaternion, not a variable; differentiate with respect to a declared scalar or angle (declare `scalar a` and write the expression in `a`)"),
                )),
                None => Err(err(
                    e.span,
                    ErrorKind::Undeclared,
                    format!("undeclared name `{n}`: differentiate with respect to a declared scalar or angle"),
                )),
            },
        }
    }

    /// `diff(E, x)`.
    pub(super) fn diff_call(
        &mut self,
        body: &Expr,
        var: &Expr,
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let x = self.diff_var(var)?;
        self.derivative(body, &x, span)
    }

    fn derivative(
        &mut self,
        body: &Expr,
        x: &DiffVar,
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let substituted = self.env.subst(&x.name, &self.blocked).cloned();
        match self.dom.diff_mode() {
            DiffMode::Unsupported => Err(err(
                span,
                ErrorKind::Arithmetic,
                "derivatives are not evaluated at sample points",
            )),
            DiffMode::Exact => {
                // The variable free, whatever is substituted for it.
                let saved = std::mem::take(&mut self.lets_seen);
                let v = self.with_blocked(&x.name, |me| me.eval(body));
                let v = v.and_then(|v| self.angle_as_number(v, span));
                let v = v.and_then(|v| {
                    map_scalars(v, span, &mut |s| {
                        self.dom.diff(s, x).map_err(|e| e.at(span))
                    })
                });
                self.lets_seen = saved;
                let d = v?;
                match substituted {
                    None => Ok(d),
                    Some(e) => {
                        let img = self.eval(&e)?;
                        map_scalars(d, span, &mut |s| {
                            self.dom.subst_var(s, x, &img).map_err(|e| e.at(span))
                        })
                    }
                }
            }
            DiffMode::Numeric => {
                let x0 = match &substituted {
                    Some(e) => {
                        let v = self.eval(e)?;
                        match v {
                            Value::Scalar(s) => s.to_f64(),
                            Value::Angle(a) => self
                                .dom
                                .angle_scalar(&a)
                                .map(|s| s.to_f64())
                                .map_err(|e| e.at(span))?,
                            _ => f64::NAN,
                        }
                    }
                    None => self.dom.var_value(x).unwrap_or(0.0),
                };
                let old = self.dom.var_value(x);
                let h = 1.0 / 1024.0;
                let at = |me: &mut Self, t: f64| {
                    me.dom.set_var_value(x, t);
                    me.lets_seen.clear();
                    let v = me.with_blocked(&x.name, |me| me.eval(body))?;
                    me.angle_as_number(v, span)
                };
                let r = (|| {
                    let plus = at(self, x0 + h)?;
                    let minus = at(self, x0 - h)?;
                    let plus2 = at(self, x0 + h / 2.0)?;
                    let minus2 = at(self, x0 - h / 2.0)?;
                    richardson(
                        [plus, minus, plus2, minus2],
                        &D::S::from_ratio(1, 1024),
                        span,
                    )
                })();
                match old {
                    Some(v) => self.dom.set_var_value(x, v),
                    None => self.dom.set_var_value(x, f64::NAN),
                }
                self.lets_seen.clear();
                r
            }
        }
    }

    /// An angle differentiated as a number (radians); other values unchanged.
    fn angle_as_number(&mut self, v: Value<D::S>, span: Span) -> Result<Value<D::S>, EvalError> {
        match v {
            Value::Angle(a) => self
                .dom
                .angle_scalar(&a)
                .map(Value::Scalar)
                .map_err(|e| e.at(span)),
            other => Ok(other),
        }
    }

    /// `jacobian(V, [x1, …, xn])`: the matrix of `∂V_i/∂x_j`.
    pub(super) fn jacobian_call(
        &mut self,
        body: &Expr,
        vars: &Expr,
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let names: Vec<&Expr> = match &vars.kind {
            ExprKind::Vector(items) => items.iter().collect(),
            ExprKind::Name(_) => vec![vars],
            _ => return Err(err(
                vars.span,
                ErrorKind::Type,
                "the variables of `jacobian` are a list of declared scalars or angles: `[a, b, c]`",
            )),
        };
        let xs: Vec<DiffVar> = names
            .iter()
            .map(|e| self.diff_var(e))
            .collect::<Result<_, _>>()?;
        let mut cols: Vec<Vec<D::S>> = Vec::new();
        for x in &xs {
            let d = self.derivative(body, x, span)?;
            let Some(c) = list_components(&d) else {
                return Err(err(
                    body.span,
                    ErrorKind::Type,
                    "type error: `jacobian` needs a scalar, a vector, a quaternion or a list (a column or a row)",
                ));
            };
            cols.push(c);
        }
        let m = cols.first().map_or(0, Vec::len);
        let mut rows = Vec::with_capacity(m);
        for i in 0..m {
            rows.push(cols.iter().filter_map(|c| c.get(i).cloned()).collect());
        }
        Mat::from_rows(rows)
            .map(Value::Matrix)
            .map_err(|e| err(span, ErrorKind::Type, e.to_string()))
    }
}
