//! The builtin functions: `call` checks a call's arity and evaluates `sin`, `cos`, `sqrt`,
//! the quaternion and matrix functions, `lerp`, `slerp` and the rest; `matrix_fn` the
//! functions of one matrix (`trace`, `det`, `transpose`, `homogeneous`).

use super::{err, geom_err, kind_name, Domain, ErrorKind, EvalError, Evaluator, Value};
use crate::geom::{self, GeomError, Mat, Quat};
use crate::lang::ast::{BinOp, Expr, Func};
use crate::lang::diag::Span;
use crate::lang::value::{map_branches, to_quat};
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_rational::BigRational;

impl<D: Domain> Evaluator<'_, D> {
    pub(super) fn call(
        &mut self,
        f: Func,
        args: &[Expr],
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        if args.len() != f.arity() {
            return Err(err(
                span,
                ErrorKind::Type,
                format!(
                    "`{}` takes {} argument{}, not {}",
                    f.name(),
                    f.arity(),
                    if f.arity() == 1 { "" } else { "s" },
                    args.len()
                ),
            ));
        }
        let a0 = &args[0];
        match f {
            Func::Sin | Func::Cos | Func::Tan => {
                let v = self.eval(a0)?;
                let ang = self.as_angle(v, a0.span, f.name())?;
                let (c, s) = self.dom.trig(&ang).map_err(|e| e.at(a0.span))?;
                let out = match f {
                    Func::Sin => s,
                    Func::Cos => c,
                    _ => {
                        if c.zero_status() == Some(true) {
                            return Err(err(
                                span,
                                ErrorKind::Arithmetic,
                                "tan is undefined here: the cosine is zero",
                            ));
                        }
                        s.div(c)
                    }
                };
                Ok(Value::Scalar(self.scalar_checked(out, span)?))
            }
            Func::Sqrt => {
                let v = self.eval(a0)?;
                let s = self.as_scalar(v, a0.span, "the argument of sqrt")?;
                Ok(Value::Scalar(self.scalar_checked(s.sqrt(), span)?))
            }
            Func::Conj => {
                let v = self.eval(a0)?;
                self.conj(v, span)
            }
            Func::Dot | Func::Cross => {
                let a = self.eval(a0)?;
                let b = self.eval(&args[1])?;
                let op = if f == Func::Dot {
                    BinOp::Dot
                } else {
                    BinOp::Cross
                };
                self.binary(op, a, b, span, a0.span, args[1].span)
            }
            Func::Vector | Func::Scalar => {
                let v = self.eval(a0)?;
                let q = match v {
                    Value::Quat(q) => q,
                    Value::Vector(v) => Quat::from_vector(v),
                    Value::Scalar(s) => Quat::from_scalar(s),
                    other => {
                        return Err(err(
                            a0.span,
                            ErrorKind::Type,
                            format!(
                                "type error: `{}` needs a quaternion, not {}",
                                f.name(),
                                kind_name(&other)
                            ),
                        ))
                    }
                };
                Ok(if f == Func::Vector {
                    Value::Vector(q.vector())
                } else {
                    Value::Scalar(q.scalar())
                })
            }
            Func::Trace | Func::Det | Func::Transpose | Func::Homogeneous => {
                let v = self.eval(a0)?;
                let m = match v {
                    Value::Matrix(m) => m,
                    Value::Branches(bs) => return map_branches(bs, |v| self.matrix_fn(f, v, span)),
                    other => {
                        return Err(err(
                            a0.span,
                            ErrorKind::Type,
                            format!(
                                "type error: `{}` needs a matrix, not {}",
                                f.name(),
                                kind_name(&other)
                            ),
                        ))
                    }
                };
                self.matrix_fn(f, Value::Matrix(m), span)
            }
            Func::Skew => {
                let v = self.vector_arg(f, a0)?;
                let z = || D::S::zero();
                Ok(Value::Matrix(Mat::from_rows3([
                    [z(), -v.z.clone(), v.y.clone()],
                    [v.z.clone(), z(), -v.x.clone()],
                    [-v.y, v.x, z()],
                ])))
            }
            Func::Outer => {
                let a = self.vector_arg(f, a0)?;
                let b = self.vector_arg(f, &args[1])?;
                let (a, b) = ([a.x, a.y, a.z], [b.x, b.y, b.z]);
                Ok(Value::Matrix(Mat::from_rows3(
                    a.map(|ai| b.clone().map(|bj| ai.clone() * bj)),
                )))
            }
            Func::Euler | Func::EulerQuat | Func::ToEuler => self.euler_call(f, args, span),
            Func::CatmullRom => self.catmull_rom(args, span),
            Func::Squad => self.squad(args, span),
            Func::RotX | Func::RotY | Func::RotZ => {
                let v = self.eval(a0)?;
                let ang = self.as_angle(v, a0.span, f.name())?;
                let (c, s) = self.dom.trig(&ang).map_err(|e| e.at(a0.span))?;
                Ok(Value::Matrix(match f {
                    Func::RotX => geom::rot_x(c, s),
                    Func::RotY => geom::rot_y(c, s),
                    _ => geom::rot_z(c, s),
                }))
            }
            Func::AxisAngle => {
                let u = self.eval(a0)?;
                let u = match u {
                    Value::Vector(u) => u,
                    other => {
                        return Err(err(
                            a0.span,
                            ErrorKind::Type,
                            format!(
                                "type error: the axis of `axis_angle` must be a vector, not {}",
                                kind_name(&other)
                            ),
                        ))
                    }
                };
                let t = self.eval(&args[1])?;
                let ang = self.as_angle(t, args[1].span, "axis_angle")?;
                let half = ang.scale(&BigRational::new(BigInt::from(1), BigInt::from(2)));
                let (c, s) = self.dom.trig(&half).map_err(|e| e.at(args[1].span))?;
                Ok(Value::Quat(geom::axis_angle(&u, c, s)))
            }
            Func::Matrix => {
                let v = self.eval(a0)?;
                match v {
                    Value::Quat(q) => Ok(Value::Matrix(geom::matrix(&q))),
                    Value::Branches(bs) => map_branches(bs, |v| match v {
                        Value::Quat(q) => Ok(Value::Matrix(geom::matrix(&q))),
                        other => Err(err(
                            a0.span,
                            ErrorKind::Type,
                            format!(
                                "type error: `matrix` needs a quaternion, not {}",
                                kind_name(&other)
                            ),
                        )),
                    }),
                    other => Err(err(
                        a0.span,
                        ErrorKind::Type,
                        format!(
                            "type error: `matrix` needs a quaternion, not {}",
                            kind_name(&other)
                        ),
                    )),
                }
            }
            Func::QuatFromMatrix => {
                let v = self.eval(a0)?;
                let Value::Matrix(m) = v else {
                    return Err(err(
                        a0.span,
                        ErrorKind::Type,
                        format!(
                            "type error: `quat_from_matrix` needs a matrix, not {}",
                            kind_name(&v)
                        ),
                    ));
                };
                match geom::quat_from_matrix(&m) {
                    Ok(x) => Ok(Value::Quat(x.q)),
                    Err(GeomError::HalfTurn) => Err(err(
                        span,
                        ErrorKind::SideCondition,
                        "side condition q_w ≠ 0 violated: the lecture's extraction divides by 4 q_w, and q_w = 0 for this matrix (a half turn); use quat_from_matrix_robust",
                    )),
                    Err(g) => Err(geom_err(g, span)),
                }
            }
            Func::QuatFromMatrixRobust => {
                let v = self.eval(a0)?;
                let Value::Matrix(m) = v else {
                    return Err(err(
                        a0.span,
                        ErrorKind::Type,
                        format!(
                            "type error: `quat_from_matrix_robust` needs a matrix, not {}",
                            kind_name(&v)
                        ),
                    ));
                };
                self.dom.robust(&m).map_err(|g| geom_err(g, span))
            }
            Func::Lerp => {
                let a = self.eval(a0)?;
                let b = self.eval(&args[1])?;
                let tv = self.eval(&args[2])?;
                let t = self.as_scalar(tv, args[2].span, "the parameter of lerp")?;
                // (1 - t) a + t b, through the same operations as the source would use.
                let one_minus = Value::Scalar(D::S::one() - t.clone());
                let l = self.mul(one_minus, a, span, a0.span, a0.span)?;
                let r = self.mul(Value::Scalar(t), b, span, args[1].span, args[1].span)?;
                self.add_sub(false, l, r, span)
            }
            Func::Slerp | Func::SlerpShortest => {
                let shortest = f == Func::SlerpShortest;
                let name = f.name();
                let a = self.eval(a0)?;
                let b = self.eval(&args[1])?;
                let tv = self.eval(&args[2])?;
                let t = self.as_scalar(tv, args[2].span, &format!("the parameter of {name}"))?;
                // A scalar or a vector meets slerp as a quaternion, as everywhere.
                let promote = |v: Value<D::S>| match v {
                    v @ (Value::Scalar(_) | Value::Vector(_)) => to_quat(v)
                        .map(Value::Quat)
                        .unwrap_or(Value::Scalar(D::S::zero())),
                    v => v,
                };
                match (promote(a), promote(b)) {
                    (Value::Quat(p), Value::Quat(q)) => self
                        .dom
                        .slerp(&p, &q, &t, shortest)
                        .map(Value::Quat)
                        .map_err(|e| e.at(span)),
                    (x, y) => Err(err(
                        span,
                        ErrorKind::Type,
                        format!(
                            "type error: `{name}` needs two quaternions, not {} and {}",
                            kind_name(&x),
                            kind_name(&y)
                        ),
                    )),
                }
            }
            Func::Inverse => {
                let v = self.eval(a0)?;
                match v {
                    Value::Quat(q) => Ok(Value::Quat(q.inverse())),
                    Value::Scalar(s) => Ok(Value::Scalar(D::S::one().div(s))),
                    Value::Matrix(m) => m
                        .inverse()
                        .map(Value::Matrix)
                        .map_err(|g| geom_err(g, span)),
                    other => Err(err(
                        a0.span,
                        ErrorKind::Type,
                        format!(
                            "type error: `inverse` of {} is not defined",
                            kind_name(&other)
                        ),
                    )),
                }
            }
            Func::Diff => self.diff_call(a0, &args[1], span),
            Func::Jacobian => self.jacobian_call(a0, &args[1], span),
            Func::Rank => self.rank_call(a0, span),
            Func::Norm => {
                let v = self.eval(a0)?;
                let n2 = self.norm2(v, a0.span)?;
                Ok(Value::Scalar(self.scalar_checked(n2.sqrt(), span)?))
            }
        }
    }

    fn matrix_fn(&mut self, f: Func, v: Value<D::S>, span: Span) -> Result<Value<D::S>, EvalError> {
        let Value::Matrix(m) = v else {
            return Err(err(
                span,
                ErrorKind::Type,
                format!(
                    "type error: `{}` needs a matrix, not {}",
                    f.name(),
                    kind_name(&v)
                ),
            ));
        };
        match f {
            Func::Trace => m.trace().map(Value::Scalar).map_err(|g| geom_err(g, span)),
            Func::Det => m.det().map(Value::Scalar).map_err(|g| geom_err(g, span)),
            Func::Transpose => Ok(Value::Matrix(m.transpose())),
            _ => geom::homogeneous(&m)
                .map(Value::Matrix)
                .map_err(|g| geom_err(g, span)),
        }
    }
}

impl<D: Domain> Evaluator<'_, D> {
    /// The value of `a`, which `f` needs to be a 3-vector.
    fn vector_arg(&mut self, f: Func, a: &Expr) -> Result<geom::Vec3<D::S>, EvalError> {
        match self.eval(a)? {
            Value::Vector(v) => Ok(v),
            other => Err(err(
                a.span,
                ErrorKind::Type,
                format!(
                    "type error: `{}` needs a vector, not {}",
                    f.name(),
                    kind_name(&other)
                ),
            )),
        }
    }
}
