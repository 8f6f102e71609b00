//! Animation smoothing: higher-order interpolation of keyframes. `catmull_rom` is the uniform
//! Catmull–Rom segment between the middle two of four keyframes (any values that can be added
//! and scaled: positions, angles as numbers, quaternions, matrices); `squad` is Shoemake's
//! spherical quadrangle interpolation of unit quaternions, three slerps.

use super::{err, kind_name, Domain, DomainError, ErrorKind, EvalError, Evaluator, Value};
use crate::geom::Quat;
use crate::lang::ast::Expr;
use crate::lang::diag::Span;
use crate::scalar::Scalar;

impl<D: Domain> Evaluator<'_, D> {
    /// `catmull_rom(p0, p1, p2, p3, t)`: `p1` at `t = 0`, `p2` at `t = 1`, with the tangents
    /// `(p2 − p0)/2` and `(p3 − p1)/2` there: `Σ wᵢ(t) pᵢ` with
    /// `w0 = (−t + 2t² − t³)/2`, `w1 = (2 − 5t² + 3t³)/2`, `w2 = (t + 4t² − 3t³)/2`,
    /// `w3 = (−t² + t³)/2`.
    pub(super) fn catmull_rom(
        &mut self,
        args: &[Expr],
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let [p0, p1, p2, p3, te] = args else {
            return Err(err(
                span,
                ErrorKind::Type,
                "`catmull_rom` takes four keyframes and a parameter",
            ));
        };
        let tv = self.eval(te)?;
        let t = self.as_scalar(tv, te.span, "the parameter of catmull_rom")?;
        let (t2, t3) = (t.square(), t.square() * t.clone());
        let half = |x: D::S| x.div(D::S::from_int(2));
        let w = [
            half(-t.clone() + t2.scale(2) - t3.clone()),
            half(D::S::from_int(2) - t2.scale(5) + t3.scale(3)),
            half(t.clone() + t2.scale(4) - t3.scale(3)),
            half(-t2 + t3),
        ];
        let mut acc: Option<Value<D::S>> = None;
        for (p, wi) in [p0, p1, p2, p3].into_iter().zip(w) {
            let v = self.eval(p)?;
            let term = self.mul(Value::Scalar(wi), v, span, p.span, p.span)?;
            acc = Some(match acc {
                None => term,
                Some(a) => self.add_sub(false, a, term, span)?,
            });
        }
        acc.ok_or_else(|| err(span, ErrorKind::Type, "`catmull_rom` takes four keyframes"))
    }

    /// `squad(q1, q2, s1, s2, t)`: Shoemake's `slerp(slerp(q1, q2, t), slerp(s1, s2, t),
    /// 2t(1 − t))` with the inner control points `s1`, `s2` given. Exact where the three slerps
    /// are: for dyadic `t = k/2^m`, `2t(1 − t)` is dyadic too.
    pub(super) fn squad(&mut self, args: &[Expr], span: Span) -> Result<Value<D::S>, EvalError> {
        let [q1, q2, s1, s2, te] = args else {
            return Err(err(
                span,
                ErrorKind::Type,
                "`squad` takes two keyframes, two control points and a parameter",
            ));
        };
        let mut qs: Vec<Quat<D::S>> = Vec::with_capacity(4);
        for e in [q1, q2, s1, s2] {
            match self.eval(e)? {
                Value::Quat(q) => qs.push(q),
                Value::Scalar(s) => qs.push(Quat::from_scalar(s)),
                Value::Vector(v) => qs.push(Quat::from_vector(v)),
                other => {
                    return Err(err(
                        e.span,
                        ErrorKind::Type,
                        format!(
                            "type error: `squad` needs quaternions, not {}",
                            kind_name(&other)
                        ),
                    ))
                }
            }
        }
        let tv = self.eval(te)?;
        let t = self.as_scalar(tv, te.span, "the parameter of squad")?;
        let u = (t.clone() * (D::S::one() - t.clone())).scale(2);
        let fail = |e: DomainError| e.at(span);
        let (Some(a0), Some(a1), Some(b0), Some(b1)) =
            (qs.first(), qs.get(1), qs.get(2), qs.get(3))
        else {
            return Err(err(span, ErrorKind::Type, "`squad` takes four quaternions"));
        };
        let (a0, a1, b0, b1) = (a0.clone(), a1.clone(), b0.clone(), b1.clone());
        let a = self.dom.slerp(&a0, &a1, &t, false).map_err(fail)?;
        let b = self.dom.slerp(&b0, &b1, &t, false).map_err(fail)?;
        self.dom
            .slerp(&a, &b, &u, false)
            .map(Value::Quat)
            .map_err(fail)
    }
}
