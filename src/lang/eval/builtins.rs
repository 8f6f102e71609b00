//! The builtin functions: `call` checks a call against the builtin's spec
//! ([`Func::spec`](crate::lang::ast::Func::spec): the number of arguments, then each argument's
//! kind as it is evaluated, in order, with one message per kind) and hands the checked
//! arguments to the builtin's arm, which computes `sin`, `cos`, `sqrt`, the quaternion and
//! matrix functions, `lerp`, `slerp` and the rest; `matrix_fn` the functions of one matrix
//! (`trace`, `det`, `transpose`, `homogeneous`).

use super::{err, geom_err, kind_name, AngleVal, Domain, ErrorKind, EvalError, Evaluator, Value};
use crate::geom::{self, EulerSeq, GeomError, Mat, Quat, Vec3};
use crate::lang::ast::{BinOp, Expr, ExprKind, Func};
use crate::lang::diag::Span;
use crate::lang::spec::ArgKind;
use crate::lang::value::map_branches;
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_rational::BigRational;

/// An argument of a builtin, checked against its [`ArgKind`].
enum Arg<'e, T> {
    /// An [`ArgKind::Operand`], as evaluated.
    Value(Value<T>),
    /// A scalar (an angle as its number of radians).
    Scalar(T),
    /// An angle, already halved where the builtin halves its angles.
    Angle(AngleVal),
    /// A quaternion (a vector or a scalar promoted where the kind allows it).
    Quat(Quat<T>),
    /// A 3-vector.
    Vector(Vec3<T>),
    /// A matrix (a vector as its column where the kind allows it).
    Matrix(Mat<T>),
    /// The branches of a case split, where the kind allows one; the builtin checks each.
    Cases(Vec<(String, Value<T>)>),
    /// An Euler sequence.
    Sequence(EulerSeq),
    /// An expression the builtin evaluates itself.
    Syntax(&'e Expr),
}

/// The error of an evaluation arm that meets arguments its spec does not give it: the table
/// and the arm disagree (a test calls every builtin, so this is never reached).
fn spec_mismatch(f: Func, span: Span) -> EvalError {
    err(
        span,
        ErrorKind::Type,
        format!(
            "the arguments of `{}` do not have the kinds its specification gives",
            f.name()
        ),
    )
}

impl<D: Domain> Evaluator<'_, D> {
    /// The arguments of a call of `f`, checked against its spec: their number, then each
    /// argument evaluated (except [`ArgKind::Syntax`]) and checked in order.
    fn checked_args<'e>(
        &mut self,
        f: Func,
        args: &'e [Expr],
        span: Span,
    ) -> Result<Vec<Arg<'e, D::S>>, EvalError> {
        let spec = f.spec();
        if !spec.arity.accepts(args.len()) {
            return Err(err(
                span,
                ErrorKind::Type,
                format!(
                    "`{}` takes {} {}, not {}",
                    spec.name,
                    spec.arity.count_text(),
                    spec.arity.noun(),
                    args.len()
                ),
            ));
        }
        let mut order: Vec<usize> = (0..args.len()).collect();
        if spec.parameter_first {
            order.sort_by_key(|&i| spec.arg(i) != Some(ArgKind::Parameter));
        }
        let mut out: Vec<Option<Arg<'e, D::S>>> = (0..args.len()).map(|_| None).collect();
        for i in order {
            let (a, kind) = (&args[i], spec.arg(i).unwrap_or(ArgKind::Operand));
            out[i] = Some(match kind {
                ArgKind::Syntax => Arg::Syntax(a),
                ArgKind::Sequence => Arg::Sequence(sequence(a)?),
                _ => {
                    let v = self.eval(a)?;
                    self.check_arg(f, kind, v, a.span)?
                }
            });
        }
        Ok(out.into_iter().flatten().collect())
    }

    /// The value `v` of an argument of `f` at `span`, checked against `kind`.
    fn check_arg(
        &mut self,
        f: Func,
        kind: ArgKind,
        v: Value<D::S>,
        span: Span,
    ) -> Result<Arg<'static, D::S>, EvalError> {
        let spec = f.spec();
        let name = spec.name;
        let wrong = |what: String, v: &Value<D::S>| {
            err(
                span,
                ErrorKind::Type,
                format!("type error: {what}, not {}", kind_name(v)),
            )
        };
        Ok(match (kind, v) {
            (ArgKind::Operand, v) => Arg::Value(v),
            (ArgKind::Scalar, v) => {
                Arg::Scalar(self.as_scalar(v, span, &format!("the argument of {name}"))?)
            }
            (ArgKind::Parameter, v) => {
                Arg::Scalar(self.as_scalar(v, span, &format!("the parameter of {name}"))?)
            }
            (ArgKind::Angle, v) => {
                let a = self.as_angle(v, span, name)?;
                Arg::Angle(if spec.halves_angles {
                    a.scale(&BigRational::new(BigInt::from(1), BigInt::from(2)))
                } else {
                    a
                })
            }
            (ArgKind::QuatLike | ArgKind::Quat, Value::Quat(q)) => Arg::Quat(q),
            (ArgKind::QuatLike, Value::Vector(v)) => Arg::Quat(Quat::from_vector(v)),
            (ArgKind::QuatLike, Value::Scalar(s)) => Arg::Quat(Quat::from_scalar(s)),
            (ArgKind::Quat | ArgKind::MatrixCases, Value::Branches(bs)) => Arg::Cases(bs),
            (ArgKind::QuatLike | ArgKind::Quat, v) => {
                return Err(wrong(format!("`{name}` needs a quaternion"), &v))
            }
            (ArgKind::Vector | ArgKind::Axis, Value::Vector(v)) => Arg::Vector(v),
            (ArgKind::Vector, v) => return Err(wrong(format!("`{name}` needs a vector"), &v)),
            (ArgKind::Axis, v) => {
                return Err(wrong(format!("the axis of `{name}` must be a vector"), &v))
            }
            (
                ArgKind::Matrix
                | ArgKind::MatrixCases
                | ArgKind::MatrixOrVector
                | ArgKind::Rotation
                | ArgKind::Invertible,
                Value::Matrix(m),
            ) => Arg::Matrix(m),
            (ArgKind::MatrixOrVector, Value::Vector(v)) => Arg::Matrix(Mat::column(&v)),
            (ArgKind::Matrix | ArgKind::MatrixCases | ArgKind::MatrixOrVector, v) => {
                return Err(wrong(format!("`{name}` needs a matrix"), &v))
            }
            (ArgKind::Rotation | ArgKind::Invertible, Value::Quat(q)) => Arg::Quat(q),
            (ArgKind::Rotation, v) => {
                return Err(wrong(
                    format!("`{name}` needs a rotation matrix or a unit quaternion"),
                    &v,
                ))
            }
            (ArgKind::Invertible, Value::Scalar(s)) => Arg::Scalar(s),
            (ArgKind::Invertible, v) => {
                return Err(err(
                    span,
                    ErrorKind::Type,
                    format!("type error: `{name}` of {} is not defined", kind_name(&v)),
                ))
            }
            // Read from the syntax by `checked_args`, never evaluated.
            (ArgKind::Sequence | ArgKind::Syntax, _) => return Err(spec_mismatch(f, span)),
        })
    }

    pub(super) fn call(
        &mut self,
        f: Func,
        args: &[Expr],
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let vals = self
            .checked_args(f, args, span)
            .map_err(|e| bare_number_hint(f, args, span, e))?;
        let mismatch = || spec_mismatch(f, span);
        // Where each argument is written (for the errors of the arms).
        let at = |i: usize| args.get(i).map_or(span, |a| a.span);
        match f {
            Func::Sin | Func::Cos | Func::Tan => {
                let [Arg::Angle(ang)] = &vals[..] else {
                    return Err(mismatch());
                };
                let (c, s) = self.dom.trig(ang).map_err(|e| e.at(at(0)))?;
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
                let [Arg::Scalar(s)] = &vals[..] else {
                    return Err(mismatch());
                };
                Ok(Value::Scalar(self.scalar_checked(s.clone().sqrt(), span)?))
            }
            Func::Conj => {
                let [Arg::Value(v)] = &vals[..] else {
                    return Err(mismatch());
                };
                self.conj(v.clone(), span)
            }
            Func::Dot | Func::Cross => {
                let [Arg::Value(a), Arg::Value(b)] = &vals[..] else {
                    return Err(mismatch());
                };
                let op = if f == Func::Dot {
                    BinOp::Dot
                } else {
                    BinOp::Cross
                };
                self.binary(op, a.clone(), b.clone(), span, at(0), at(1))
            }
            Func::Vector | Func::Scalar => {
                let [Arg::Quat(q)] = &vals[..] else {
                    return Err(mismatch());
                };
                Ok(if f == Func::Vector {
                    Value::Vector(q.vector())
                } else {
                    Value::Scalar(q.scalar())
                })
            }
            Func::Trace | Func::Det | Func::Transpose | Func::Homogeneous => match &vals[..] {
                [Arg::Matrix(m)] => self.matrix_fn(f, Value::Matrix(m.clone()), span),
                [Arg::Cases(bs)] => map_branches(bs.clone(), |v| self.matrix_fn(f, v, span)),
                _ => Err(mismatch()),
            },
            Func::Skew => {
                let [Arg::Vector(v)] = &vals[..] else {
                    return Err(mismatch());
                };
                let v = v.clone();
                let z = || D::S::zero();
                Ok(Value::Matrix(Mat::from_rows3([
                    [z(), -v.z.clone(), v.y.clone()],
                    [v.z.clone(), z(), -v.x.clone()],
                    [-v.y, v.x, z()],
                ])))
            }
            Func::Outer => {
                let [Arg::Vector(a), Arg::Vector(b)] = &vals[..] else {
                    return Err(mismatch());
                };
                let (a, b) = (
                    [a.x.clone(), a.y.clone(), a.z.clone()],
                    [b.x.clone(), b.y.clone(), b.z.clone()],
                );
                Ok(Value::Matrix(Mat::from_rows3(
                    a.map(|ai| b.clone().map(|bj| ai.clone() * bj)),
                )))
            }
            Func::Sign
            | Func::Copysign
            | Func::Abs
            | Func::Min
            | Func::Max
            | Func::Argmax
            | Func::Clamp => {
                let mut xs = Vec::with_capacity(vals.len());
                for v in vals {
                    let Arg::Scalar(x) = v else {
                        return Err(mismatch());
                    };
                    xs.push(x);
                }
                match super::piecewise::piecewise_value(f, &xs) {
                    Some(x) => Ok(Value::Scalar(self.scalar_checked(x, span)?)),
                    None => Err(err(
                        span,
                        ErrorKind::SideCondition,
                        super::piecewise::undecided(&format!(
                            "which case of `{}` applies",
                            f.name()
                        )),
                    )),
                }
            }
            Func::Euler | Func::EulerQuat => {
                let [Arg::Sequence(seq), Arg::Angle(a), Arg::Angle(b), Arg::Angle(c)] = &vals[..]
                else {
                    return Err(mismatch());
                };
                self.euler_angles(f, *seq, [a, b, c], [at(1), at(2), at(3)])
            }
            Func::ToEuler => match &vals[..] {
                [Arg::Sequence(seq), Arg::Matrix(m)] => {
                    let r = geom::to_euler(*seq, m);
                    self.euler_of(r, at(1), span)
                }
                [Arg::Sequence(seq), Arg::Quat(q)] => {
                    let r = geom::to_euler_quat(*seq, q);
                    self.euler_of(r, at(1), span)
                }
                _ => Err(mismatch()),
            },
            Func::CatmullRom => {
                let [Arg::Value(p0), Arg::Value(p1), Arg::Value(p2), Arg::Value(p3), Arg::Scalar(t)] =
                    &vals[..]
                else {
                    return Err(mismatch());
                };
                let keys = [p0, p1, p2, p3].map(Clone::clone);
                self.catmull_rom(keys, [at(0), at(1), at(2), at(3)], t.clone(), span)
            }
            Func::Squad => {
                let [Arg::Quat(q1), Arg::Quat(q2), Arg::Quat(s1), Arg::Quat(s2), Arg::Scalar(t)] =
                    &vals[..]
                else {
                    return Err(mismatch());
                };
                self.squad([q1, q2, s1, s2], t, span)
            }
            Func::RotX | Func::RotY | Func::RotZ => {
                let [Arg::Angle(ang)] = &vals[..] else {
                    return Err(mismatch());
                };
                let (c, s) = self.dom.trig(ang).map_err(|e| e.at(at(0)))?;
                Ok(Value::Matrix(match f {
                    Func::RotX => geom::rot_x(c, s),
                    Func::RotY => geom::rot_y(c, s),
                    _ => geom::rot_z(c, s),
                }))
            }
            Func::AxisAngle => {
                // The angle is halved by the argument check (the spec's `halves_angles`).
                let [Arg::Vector(u), Arg::Angle(half)] = &vals[..] else {
                    return Err(mismatch());
                };
                let (c, s) = self.dom.trig(half).map_err(|e| e.at(at(1)))?;
                Ok(Value::Quat(geom::axis_angle(u, c, s)))
            }
            Func::Matrix => match &vals[..] {
                [Arg::Quat(q)] => Ok(Value::Matrix(geom::matrix(q))),
                [Arg::Cases(bs)] => map_branches(bs.clone(), |v| match v {
                    Value::Quat(q) => Ok(Value::Matrix(geom::matrix(&q))),
                    other => Err(err(
                        at(0),
                        ErrorKind::Type,
                        format!(
                            "type error: `matrix` needs a quaternion, not {}",
                            kind_name(&other)
                        ),
                    )),
                }),
                _ => Err(mismatch()),
            },
            Func::QuatFromMatrix => {
                let [Arg::Matrix(m)] = &vals[..] else {
                    return Err(mismatch());
                };
                match geom::quat_from_matrix(m) {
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
                let [Arg::Matrix(m)] = &vals[..] else {
                    return Err(mismatch());
                };
                self.dom.robust(m).map_err(|g| geom_err(g, span))
            }
            Func::Lerp => {
                let [Arg::Value(a), Arg::Value(b), Arg::Scalar(t)] = &vals[..] else {
                    return Err(mismatch());
                };
                // (1 - t) a + t b, through the same operations as the source would use.
                let one_minus = Value::Scalar(D::S::one() - t.clone());
                let l = self.mul(one_minus, a.clone(), span, at(0), at(0))?;
                let r = self.mul(Value::Scalar(t.clone()), b.clone(), span, at(1), at(1))?;
                self.add_sub(false, l, r, span)
            }
            Func::Slerp | Func::SlerpShortest => {
                let [Arg::Quat(p), Arg::Quat(q), Arg::Scalar(t)] = &vals[..] else {
                    return Err(mismatch());
                };
                self.dom
                    .slerp(p, q, t, f == Func::SlerpShortest)
                    .map(Value::Quat)
                    .map_err(|e| e.at(span))
            }
            Func::Inverse => match &vals[..] {
                [Arg::Quat(q)] => Ok(Value::Quat(q.inverse())),
                [Arg::Scalar(s)] => Ok(Value::Scalar(D::S::one().div(s.clone()))),
                [Arg::Matrix(m)] => m
                    .inverse()
                    .map(Value::Matrix)
                    .map_err(|g| geom_err(g, span)),
                _ => Err(mismatch()),
            },
            Func::Diff => {
                let [Arg::Syntax(body), Arg::Syntax(var)] = &vals[..] else {
                    return Err(mismatch());
                };
                self.diff_call(body, var, span)
            }
            Func::Jacobian => {
                let [Arg::Syntax(body), Arg::Syntax(vars)] = &vals[..] else {
                    return Err(mismatch());
                };
                self.jacobian_call(body, vars, span)
            }
            Func::Rank => {
                let [Arg::Matrix(m)] = &vals[..] else {
                    return Err(mismatch());
                };
                let r = self.dom.rank(m).map_err(|e| e.at(span))?;
                Ok(Value::Scalar(r))
            }
            Func::Norm => {
                let [Arg::Value(v)] = &vals[..] else {
                    return Err(mismatch());
                };
                let n2 = self.norm2(v.clone(), at(0))?;
                Ok(Value::Scalar(self.scalar_checked(n2.sqrt(), span)?))
            }
            Func::Atan2 | Func::Asin | Func::Acos | Func::Atan => {
                let mut xs = Vec::new();
                for v in &vals {
                    let Arg::Scalar(x) = v else {
                        return Err(mismatch());
                    };
                    xs.push(x.clone());
                }
                self.inverse_trig(f, &xs, span)
            }
            Func::Exp => {
                let [Arg::Syntax(a)] = &vals[..] else {
                    return Err(mismatch());
                };
                self.quat_exp(a, span)
            }
            Func::Log => {
                let [Arg::Quat(q)] = &vals[..] else {
                    return Err(mismatch());
                };
                self.quat_log(q, span)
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

/// The Euler sequence written as argument `a` (the parser has checked it; a sequence built
/// another way is still checked here).
fn sequence(a: &Expr) -> Result<EulerSeq, EvalError> {
    match &a.kind {
        ExprKind::Str(s) => EulerSeq::parse(s).map_err(|m| err(a.span, ErrorKind::Type, m.to_string())),
        _ => Err(err(
            a.span,
            ErrorKind::Type,
            "the first argument is the Euler sequence, a string such as \"ZYX\" (intrinsic) or \"zyx\" (extrinsic)",
        )),
    }
}

/// `sin 2 θ` is `(sin 2) θ`: a bare number after a function of an angle is a number of
/// radians, which has no exact sine. The error says what the author most likely meant.
fn bare_number_hint(f: Func, args: &[Expr], span: Span, mut e: EvalError) -> EvalError {
    if let [arg] = args {
        let bare = arg.span.end == span.end;
        if let (true, ExprKind::Number(n), ErrorKind::UnsupportedAngle) = (bare, &arg.kind, e.kind)
        {
            let name = f.spec().name;
            e.message.push_str(&format!(
                "; `{name} {n} θ` is `({name} {n}) θ`: for the {name} of {n} times an angle write `{name}({n}θ)`, or `{name} {n}θ` without the space"
            ));
        }
    }
    e
}
