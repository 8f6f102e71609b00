//! The evaluator's Euler-angle functions: `euler`, `euler_quat`, `to_euler`, and bracket lists
//! of angles. Each is a thin call into [`crate::geom`]'s Euler module; this file only turns
//! arguments into cosines and sines and results into values and messages.

use super::{err, AngleVal, Domain, ErrorKind, EvalError, Evaluator, ListAngle, Value};
use crate::geom::{self, Angle, EulerError, EulerSeq, GimbalLock};
use crate::lang::ast::{Expr, Func};
use crate::lang::diag::Span;
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{ToPrimitive, Zero};

/// The gimbal-lock message: the lost degree of freedom and the family of solutions.
fn lock_message<T: Scalar>(g: &GimbalLock<T>, middle: &str, first: &str) -> String {
    let (fix, free) = (g.fixed(), g.free());
    let sign = if g.sum { "−" } else { "+" };
    let why = if g.seq.is_proper() {
        "the first and third axes coincide"
    } else {
        "the first and third axes are aligned"
    };
    format!(
        "gimbal lock: in \"{seq}\" the middle angle is {middle}, so {why} and one degree of freedom is lost: only {fix} = {first} is determined and {free} is free; the angles are [{first} {sign} t, {middle}, t] for every angle t",
        seq = g.seq
    )
}

impl<D: Domain> Evaluator<'_, D> {
    /// `euler(SEQ, a, b, c)` and `euler_quat(SEQ, a, b, c)` of the checked angles (halved
    /// already for `euler_quat`), written at `spans`.
    pub(super) fn euler_angles(
        &mut self,
        f: Func,
        seq: EulerSeq,
        angles: [&AngleVal; 3],
        spans: [Span; 3],
    ) -> Result<Value<D::S>, EvalError> {
        let mut one = |ang: &AngleVal, sp: Span| -> Result<Angle<D::S>, EvalError> {
            let (cos, sin) = self.dom.trig(ang).map_err(|e| e.at(sp))?;
            Ok(Angle { cos, sin })
        };
        let ([a, b, c], [sa, sb, sc]) = (angles, spans);
        let t = [one(a, sa)?, one(b, sb)?, one(c, sc)?];
        Ok(if f == Func::EulerQuat {
            Value::Quat(geom::euler_quat(seq, &t))
        } else {
            Value::Matrix(geom::euler(seq, &t))
        })
    }

    /// The value of `to_euler(SEQ, R)` from the extraction's result `r`, with the rotation
    /// written at `arg` and the call at `span`.
    pub(super) fn euler_of(
        &mut self,
        r: Result<[Angle<D::S>; 3], EulerError<D::S>>,
        arg: Span,
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        match r {
            Ok(t) => Ok(Value::Angles(t.into_iter().map(|x| self.label(x)).collect())),
            Err(EulerError::Shape((r, c))) => Err(err(
                arg,
                ErrorKind::Type,
                format!("type error: `to_euler` needs a 3×3 rotation matrix, not a {r}×{c} matrix"),
            )),
            Err(EulerError::NotRotation) => Err(err(
                arg,
                ErrorKind::SideCondition,
                "`to_euler` needs a rotation: this is not a rotation matrix (M Mᵀ ≠ I or det M ≠ 1) or not a unit quaternion",
            )),
            Err(EulerError::GimbalLock(g)) => {
                let middle = self.label(g.middle.clone());
                let first = self.label(g.first.clone());
                Err(err(
                    span,
                    ErrorKind::SideCondition,
                    lock_message(&g, &angle_text(&middle), &angle_text(&first)),
                ))
            }
        }
    }

    /// A bracket list whose entries are all angles, at least one of them constant (`[60°, 30°,
    /// 45°]`) or the list compared with an angle list (`Env::angle_lists`), is an angle list;
    /// anything else is `None` and stays a vector or matrix.
    pub(super) fn angle_list(
        &mut self,
        vals: &[Value<D::S>],
        items: &[Expr],
        span: Span,
    ) -> Result<Option<Value<D::S>>, EvalError> {
        let angles: Option<Vec<&AngleVal>> = vals
            .iter()
            .map(|v| match v {
                Value::Angle(a) => Some(a),
                _ => None,
            })
            .collect();
        let Some(angles) = angles else {
            return Ok(None);
        };
        if !angles.iter().any(|a| a.is_constant()) && !self.env.angle_lists.contains(&span) {
            return Ok(None);
        }
        let mut out = Vec::with_capacity(angles.len());
        for (a, e) in angles.into_iter().zip(items) {
            let (cos, sin) = self.dom.trig(a).map_err(|x| x.at(e.span))?;
            let degrees = a
                .is_constant()
                .then(|| &a.pi * BigRational::from_integer(BigInt::from(180)));
            out.push(ListAngle { cos, sin, degrees });
        }
        Ok(Some(Value::Angles(out)))
    }

    /// The angle with its exact number of degrees when it is a multiple of 0.75° whose cosine
    /// and sine are exactly the given ones (decided by the domain; a label only).
    fn label(&mut self, a: Angle<D::S>) -> ListAngle<D::S> {
        let f = a.sin.to_f64().atan2(a.cos.to_f64()).to_degrees();
        let mut degrees = None;
        if f.is_finite() {
            // Quarters of 3° (the multiples of 3° and their halvings and quarterings), then
            // every fraction of a degree with a small denominator (20°, 10.5°, 1/3°) that the
            // f64 value is within rounding of; each candidate is confirmed exactly.
            let mut cands: Vec<BigRational> = Vec::new();
            for (num, den) in [(3i64, 4i64), (1, 1), (1, 2), (1, 3), (1, 4), (1, 5), (1, 6)] {
                let k = (f * den as f64 / num as f64).round();
                let Some(k) = k.to_i64() else { continue };
                let deg = BigRational::new(BigInt::from(num * k), BigInt::from(den));
                let close = (deg.to_f64().unwrap_or(f64::NAN) - f).abs() < 1e-9;
                if close && !cands.contains(&deg) {
                    cands.push(deg);
                }
            }
            for deg in cands {
                let pi = &deg / BigRational::from_integer(BigInt::from(180));
                let cand = AngleVal {
                    terms: Default::default(),
                    pi,
                };
                if let Ok((c, s)) = self.dom.trig(&cand) {
                    let same = (a.cos.clone() - c).zero_status() == Some(true)
                        && (a.sin.clone() - s).zero_status() == Some(true);
                    if same {
                        degrees = Some(deg);
                        break;
                    }
                }
            }
        }
        ListAngle {
            cos: a.cos,
            sin: a.sin,
            degrees,
        }
    }
}

/// An angle of a list for messages: `60°`, or its cosine and sine in `f64`.
pub fn angle_text<T: Scalar>(a: &ListAngle<T>) -> String {
    match &a.degrees {
        Some(d) if d.is_zero() => "0°".into(),
        Some(d) => {
            // Halves, quarters and fifths of a degree are written as decimals (22.5°, 0.75°,
            // 0.2°), other fractions in parentheses, as they are typed: (1/3)°.
            let den = d.denom().to_i64().unwrap_or(0);
            match (d.numer().to_i64(), den) {
                (Some(n), 2 | 4 | 5) => format!("{}°", n as f64 / den as f64),
                _ if d.is_integer() => format!("{d}°"),
                _ => format!("({d})°"),
            }
        }
        None => {
            let f = a.sin.to_f64().atan2(a.cos.to_f64()).to_degrees();
            if f.is_finite() {
                format!("{f:.6}° (approximately)")
            } else {
                "the angle with the cosine and sine found".into()
            }
        }
    }
}
