//! Animation smoothing: higher-order interpolation of keyframes. `catmull_rom` is the uniform
//! Catmull–Rom segment between the middle two of four keyframes (any values that can be added
//! and scaled: positions, angles as numbers, quaternions, matrices); `squad` is Shoemake's
//! spherical quadrangle interpolation of unit quaternions, three slerps.

use super::{Domain, DomainError, EvalError, Evaluator, Value};
use crate::geom::Quat;
use crate::lang::diag::Span;
use crate::scalar::Scalar;

impl<D: Domain> Evaluator<'_, D> {
    /// `catmull_rom(p0, p1, p2, p3, t)`: `p1` at `t = 0`, `p2` at `t = 1`, with the tangents
    /// `(p2 − p0)/2` and `(p3 − p1)/2` there: `Σ wᵢ(t) pᵢ` with
    /// `w0 = (−t + 2t² − t³)/2`, `w1 = (2 − 5t² + 3t³)/2`, `w2 = (t + 4t² − 3t³)/2`,
    /// `w3 = (−t² + t³)/2`.
    pub(super) fn catmull_rom(
        &mut self,
        keys: [Value<D::S>; 4],
        spans: [Span; 4],
        t: D::S,
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let (t2, t3) = (t.square(), t.square() * t.clone());
        let half = |x: D::S| x.div(D::S::from_int(2));
        let w = [
            half(-t.clone() + t2.scale(2) - t3.clone()),
            half(D::S::from_int(2) - t2.scale(5) + t3.scale(3)),
            half(t.clone() + t2.scale(4) - t3.scale(3)),
            half(-t2 + t3),
        ];
        let ([k0, k1, k2, k3], [s0, s1, s2, s3], [w0, w1, w2, w3]) = (keys, spans, w);
        let mut acc = self.mul(Value::Scalar(w0), k0, span, s0, s0)?;
        for ((v, sp), wi) in [k1, k2, k3].into_iter().zip([s1, s2, s3]).zip([w1, w2, w3]) {
            let term = self.mul(Value::Scalar(wi), v, span, sp, sp)?;
            acc = self.add_sub(false, acc, term, span)?;
        }
        Ok(acc)
    }

    /// `squad(q1, q2, s1, s2, t)`: Shoemake's `slerp(slerp(q1, q2, t), slerp(s1, s2, t),
    /// 2t(1 − t))` with the inner control points `s1`, `s2` given. Exact where the three slerps
    /// are: for dyadic `t = k/2^m`, `2t(1 − t)` is dyadic too.
    pub(super) fn squad(
        &mut self,
        [a0, a1, b0, b1]: [&Quat<D::S>; 4],
        t: &D::S,
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let u = (t.clone() * (D::S::one() - t.clone())).scale(2);
        let fail = |e: DomainError| e.at(span);
        let a = self.dom.slerp(a0, a1, t, false).map_err(fail)?;
        let b = self.dom.slerp(b0, b1, t, false).map_err(fail)?;
        self.dom
            .slerp(&a, &b, &u, false)
            .map(Value::Quat)
            .map_err(fail)
    }
}
