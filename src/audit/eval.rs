//! The audit's own evaluator over the parsed syntax tree: real numbers as [`Num`] (rigorous
//! intervals, exact `a + b π` where known), quaternions and vectors of them. Names are read
//! from the audit's point, through the substitutions and `let`s in force (expanded here from
//! their syntax trees). What it does not evaluate is [`Fail::Skip`], never a panic.

use super::interval::{Prec, Q};
use super::num::{Fail, Num};
use super::{AngleAt, AuditPoint, Input};
use crate::lang::ast::{BinOp, DeclKind, Expr, ExprKind, Func, QuatUnit};
use num_traits::{One, Zero};

/// A value of the audit.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // Values are short-lived; boxing a quaternion buys nothing.
pub enum Val {
    /// A real number (an angle used as a number is its value in radians).
    Real(Num),
    /// A quaternion `(x, y, z, w)`, scalar last.
    Quat([Num; 4]),
    /// A vector.
    Vector(Vec<Num>),
    /// A matrix, row by row (every row of the same, nonzero length).
    Mat(Vec<Vec<Num>>),
}

impl Val {
    /// The components, in order.
    pub fn components(&self) -> Vec<&Num> {
        match self {
            Val::Real(x) => vec![x],
            Val::Quat(q) => q.iter().collect(),
            Val::Vector(v) => v.iter().collect(),
            Val::Mat(m) => m.iter().flatten().collect(),
        }
    }
}

/// The matrix of the quaternion `(x, y, z, w)`: `1 - 2(y² + z²)`, `2(x y - w z)`, … (the
/// Hamilton convention of the lecture).
fn rotation_matrix(c: &[Num], p: Prec) -> Vec<Vec<Num>> {
    let m = |a: &Num, b: &Num| a.mul(b, p);
    let two = |a: Num| a.add(&a, p);
    let one = Num::rat(Q::one(), p);
    let (x, y, z, w) = (&c[0], &c[1], &c[2], &c[3]);
    vec![
        vec![
            one.sub(&two(m(y, y).add(&m(z, z), p)), p),
            two(m(x, y).sub(&m(w, z), p)),
            two(m(x, z).add(&m(w, y), p)),
        ],
        vec![
            two(m(x, y).add(&m(w, z), p)),
            one.sub(&two(m(x, x).add(&m(z, z), p)), p),
            two(m(y, z).sub(&m(w, x), p)),
        ],
        vec![
            two(m(x, z).sub(&m(w, y), p)),
            two(m(y, z).add(&m(w, x), p)),
            one.sub(&two(m(x, x).add(&m(y, y), p)), p),
        ],
    ]
}

fn skip<T>(why: &str) -> Result<T, Fail> {
    Err(Fail::Skip(why.to_string()))
}

/// The deepest expansion of `let`s and substitutions the audit follows.
const MAX_DEPTH: usize = 200;

/// One evaluation at one point and precision.
pub struct Ev<'a> {
    /// The step and its scope.
    pub input: &'a Input<'a>,
    /// The point.
    pub point: &'a AuditPoint,
    /// The precision.
    pub p: Prec,
    depth: usize,
    /// Inside the argument of `cos`, `sin` or `tan`: an angle known only through the cosine and
    /// sine of its base may be used there (its multiples are what the functions see).
    trig: usize,
    /// Substitutions being expanded (a substitution is not applied inside itself).
    blocked: Vec<String>,
    /// Evaluating a coordinate of the point: a number, with no names.
    numeric_only: bool,
    /// The angles whose values the evaluation used.
    pub used_angles: Vec<String>,
    /// The parameters of the user functions being applied, innermost call last: each bound
    /// to its argument's syntax tree, evaluated where the parameter is used, in the scope of
    /// the call (the frames below).
    locals: Vec<Vec<(String, Expr)>>,
}

impl<'a> Ev<'a> {
    /// An evaluation of `input`'s names at `point` with precision `p`.
    pub fn new(input: &'a Input<'a>, point: &'a AuditPoint, p: Prec) -> Ev<'a> {
        Ev {
            input,
            point,
            p,
            depth: 0,
            trig: 0,
            blocked: Vec::new(),
            numeric_only: false,
            used_angles: Vec::new(),
            locals: Vec::new(),
        }
    }

    /// A real-valued expression.
    pub fn real(&mut self, e: &Expr) -> Result<Num, Fail> {
        match self.eval(e)? {
            Val::Real(x) => Ok(x),
            _ => skip("a value that is not a real number where one is needed"),
        }
    }

    /// Any expression.
    pub fn eval(&mut self, e: &Expr) -> Result<Val, Fail> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            self.depth -= 1;
            return skip("nested too deeply");
        }
        let r = self.eval_inner(e);
        self.depth -= 1;
        r
    }

    /// A binary operation with the left-associated run of operations of its precedence below
    /// it (`q1 q2 … qn`): one level of nesting, its operands evaluated left to right.
    fn chain(&mut self, top: &Expr) -> Result<Val, Fail> {
        fn level(op: BinOp) -> u8 {
            match op {
                BinOp::Add | BinOp::Sub => 0,
                BinOp::Mul | BinOp::Div => 1,
                BinOp::Dot | BinOp::Cross => 2,
            }
        }
        let mut rest: Vec<(BinOp, &Expr)> = Vec::new();
        let mut cur = top;
        while let ExprKind::Binary { op, lhs, rhs } = &cur.kind {
            rest.push((*op, rhs));
            match &lhs.kind {
                ExprKind::Binary { op: inner, .. } if level(*inner) == level(*op) => cur = lhs,
                _ => {
                    cur = lhs;
                    break;
                }
            }
        }
        let mut acc = self.eval(cur)?;
        for (op, rhs) in rest.into_iter().rev() {
            let b = self.eval(rhs)?;
            acc = self.binary(op, acc, b)?;
        }
        Ok(acc)
    }

    fn eval_inner(&mut self, e: &Expr) -> Result<Val, Fail> {
        let p = self.p;
        let rat = |x: Q| Num::rat(x, p);
        match &e.kind {
            ExprKind::Number(x) => Ok(Val::Real(rat(x.clone()))),
            ExprKind::Pi => Ok(Val::Real(Num::pi(p))),
            ExprKind::Unit(u) => {
                let (z, o) = (rat(Q::zero()), rat(Q::one()));
                Ok(Val::Quat(match u {
                    QuatUnit::I => [o, z.clone(), z.clone(), z],
                    QuatUnit::J => [z.clone(), o, z.clone(), z],
                    QuatUnit::K => [z.clone(), z.clone(), o, z],
                }))
            }
            ExprKind::Name(n) => self.name(n),
            ExprKind::Neg(a) => Ok(map(&self.eval(a)?, |x| x.neg())),
            ExprKind::Binary { .. } => self.chain(e),
            ExprKind::Pow { base, exp } => match self.eval(base)? {
                Val::Real(x) => Ok(Val::Real(x.powi(*exp, p)?)),
                Val::Quat(q) if *exp >= 0 && *exp <= 64 => {
                    let mut acc = Val::Quat(one_quat(p));
                    for _ in 0..*exp {
                        acc = self.binary(BinOp::Mul, acc, Val::Quat(q.clone()))?;
                    }
                    Ok(acc)
                }
                Val::Quat(q) if *exp == -1 => Ok(Val::Quat(self.inverse(&q)?)),
                Val::Mat(m) if *exp >= 0 && *exp <= 64 && m.len() == m[0].len() => {
                    let mut acc = Val::Mat(identity(m.len(), p));
                    for _ in 0..*exp {
                        acc = self.binary(BinOp::Mul, acc, Val::Mat(m.clone()))?;
                    }
                    Ok(acc)
                }
                _ => skip("a power of a vector or a large power of a quaternion"),
            },
            ExprKind::Conj(a) => match self.eval(a)? {
                Val::Quat(q) => Ok(Val::Quat(conj(&q))),
                Val::Real(x) => Ok(Val::Real(x)),
                _ => skip("the conjugate of a vector or a matrix"),
            },
            ExprKind::Transpose(a) => match self.eval(a)? {
                Val::Mat(m) => Ok(Val::Mat(transpose(&m))),
                _ => skip("the transpose of something that is not a matrix"),
            },
            ExprKind::Matrix(rows) => {
                let mut out = Vec::with_capacity(rows.len());
                for r in rows {
                    let mut row = Vec::with_capacity(r.len());
                    for x in r {
                        row.push(self.real(x)?);
                    }
                    out.push(row);
                }
                if out.is_empty() || out.iter().any(|r| r.len() != out[0].len() || r.is_empty()) {
                    return skip("a matrix with rows of different lengths");
                }
                Ok(Val::Mat(out))
            }
            ExprKind::Degrees(a) => {
                let x = self.real(a)?;
                let k = Num::exact(Q::zero(), Q::new(1.into(), 180.into()), p);
                Ok(Val::Real(x.mul(&k, p)))
            }
            ExprKind::Norm { arg, .. } => match self.eval(arg)? {
                Val::Real(x) => Ok(Val::Real(x.abs())),
                v => {
                    let n2 = sum_squares(&v, p);
                    n2.sqrt(p)
                        .map(Val::Real)
                        .ok_or_else(|| Fail::Skip("a negative squared norm".into()))
                }
            },
            ExprKind::Call { func, args } => self.call(*func, args),
            ExprKind::Apply { name, args, .. } => self.apply(&name.name, args),
            ExprKind::Quat(parts) => {
                let mut c = Vec::with_capacity(4);
                for x in parts.iter() {
                    c.push(self.real(x)?);
                }
                Ok(Val::Quat([
                    c[0].clone(),
                    c[1].clone(),
                    c[2].clone(),
                    c[3].clone(),
                ]))
            }
            ExprKind::QuatParts { vector, scalar } => {
                let v = self.eval(vector)?;
                let w = self.real(scalar)?;
                match v {
                    Val::Vector(v) if v.len() == 3 => {
                        Ok(Val::Quat([v[0].clone(), v[1].clone(), v[2].clone(), w]))
                    }
                    _ => skip("a quaternion whose vector part is not a 3-vector"),
                }
            }
            ExprKind::Vector(items) => {
                let mut c = Vec::with_capacity(items.len());
                for x in items {
                    c.push(self.real(x)?);
                }
                Ok(Val::Vector(c))
            }
            ExprKind::Index { base, indices } => {
                let v = self.eval(base)?;
                if let ([i, j], Val::Mat(m)) = (indices.as_slice(), &v) {
                    let (ExprKind::Number(a), ExprKind::Number(b)) = (&i.kind, &j.kind) else {
                        return skip("an index that is not a number");
                    };
                    let at = |x: &Q| -> Option<usize> {
                        if !x.is_integer() {
                            return None;
                        }
                        let k: i64 = x.to_integer().try_into().ok()?;
                        usize::try_from(k - 1).ok()
                    };
                    return match (at(a), at(b)) {
                        (Some(r), Some(c)) => match m.get(r).and_then(|row| row.get(c)) {
                            Some(x) => Ok(Val::Real(x.clone())),
                            None => skip("an index out of range"),
                        },
                        _ => skip("an index out of range"),
                    };
                }
                let [i] = indices.as_slice() else {
                    return skip("a matrix entry");
                };
                let ExprKind::Number(k) = &i.kind else {
                    return skip("an index that is not a number");
                };
                match v {
                    Val::Vector(v) => {
                        let k = k.to_integer();
                        let idx: Option<usize> = (&k - 1u32).try_into().ok();
                        match idx.and_then(|i| v.get(i)) {
                            Some(x) if k.is_positive_int() => Ok(Val::Real(x.clone())),
                            _ => skip("an index out of range"),
                        }
                    }
                    _ => skip("an index of something that is not a vector"),
                }
            }
            ExprKind::If { cond, then, els } => self.if_value(cond, then, els),
            _ => skip("an expression the audit does not evaluate (a matrix, a string)"),
        }
    }

    fn binary(&mut self, op: BinOp, a: Val, b: Val) -> Result<Val, Fail> {
        let p = self.p;
        use Val::*;
        Ok(match (op, a, b) {
            (BinOp::Add, Real(x), Real(y)) => Real(x.add(&y, p)),
            (BinOp::Sub, Real(x), Real(y)) => Real(x.sub(&y, p)),
            (BinOp::Mul, Real(x), Real(y)) => Real(x.mul(&y, p)),
            (BinOp::Div, Real(x), Real(y)) => Real(x.div(&y, p)?),
            (BinOp::Add | BinOp::Sub, Quat(x), Quat(y)) => {
                let f = |i: usize| {
                    if op == BinOp::Add {
                        x[i].add(&y[i], p)
                    } else {
                        x[i].sub(&y[i], p)
                    }
                };
                Quat([f(0), f(1), f(2), f(3)])
            }
            (BinOp::Add | BinOp::Sub, Real(s), Quat(y)) => {
                let x = scalar_quat(s, p);
                return self.binary(op, Quat(x), Quat(y));
            }
            (BinOp::Add | BinOp::Sub, Quat(x), Real(s)) => {
                let y = scalar_quat(s, p);
                return self.binary(op, Quat(x), Quat(y));
            }
            (BinOp::Add | BinOp::Sub, Vector(x), Vector(y)) if x.len() == y.len() => Vector(
                x.iter()
                    .zip(&y)
                    .map(|(a, b)| {
                        if op == BinOp::Add {
                            a.add(b, p)
                        } else {
                            a.sub(b, p)
                        }
                    })
                    .collect(),
            ),
            (BinOp::Mul, Real(s), Quat(y)) | (BinOp::Mul, Quat(y), Real(s)) => {
                Quat(y.clone().map(|c| s.mul(&c, p)))
            }
            (BinOp::Mul, Real(s), Vector(y)) | (BinOp::Mul, Vector(y), Real(s)) => {
                Vector(y.iter().map(|c| s.mul(c, p)).collect())
            }
            (BinOp::Div, Quat(y), Real(s)) => {
                let mut out = Vec::with_capacity(4);
                for c in &y {
                    out.push(c.div(&s, p)?);
                }
                Quat([
                    out[0].clone(),
                    out[1].clone(),
                    out[2].clone(),
                    out[3].clone(),
                ])
            }
            (BinOp::Div, Vector(y), Real(s)) => {
                let mut out = Vec::with_capacity(y.len());
                for c in &y {
                    out.push(c.div(&s, p)?);
                }
                Vector(out)
            }
            (BinOp::Mul, Quat(a), Quat(b)) => Quat(hamilton(&a, &b, p)),
            (BinOp::Add | BinOp::Sub, Mat(a), Mat(b))
                if a.len() == b.len() && a[0].len() == b[0].len() =>
            {
                Mat(a
                    .iter()
                    .zip(&b)
                    .map(|(r, s)| {
                        r.iter()
                            .zip(s)
                            .map(|(x, y)| {
                                if op == BinOp::Add {
                                    x.add(y, p)
                                } else {
                                    x.sub(y, p)
                                }
                            })
                            .collect()
                    })
                    .collect())
            }
            (BinOp::Mul, Real(s), Mat(m)) | (BinOp::Mul, Mat(m), Real(s)) => Mat(m
                .iter()
                .map(|r| r.iter().map(|x| s.mul(x, p)).collect())
                .collect()),
            (BinOp::Div, Mat(m), Real(s)) => {
                let mut out = Vec::with_capacity(m.len());
                for r in &m {
                    let mut row = Vec::with_capacity(r.len());
                    for x in r {
                        row.push(x.div(&s, p)?);
                    }
                    out.push(row);
                }
                Mat(out)
            }
            (BinOp::Mul, Mat(a), Mat(b)) if a[0].len() == b.len() => {
                let t = transpose(&b);
                Mat(a
                    .iter()
                    .map(|r| t.iter().map(|c| dot(r, c, p)).collect())
                    .collect())
            }
            (BinOp::Mul, Mat(a), Vector(v)) if a[0].len() == v.len() => {
                Vector(a.iter().map(|r| dot(r, &v, p)).collect())
            }
            (BinOp::Dot, Quat(a), Quat(b)) => Real(dot(&a, &b, p)),
            (BinOp::Dot, Vector(a), Vector(b)) if a.len() == b.len() => Real(dot(&a, &b, p)),
            (BinOp::Dot, Real(x), Real(y)) => Real(x.mul(&y, p)),
            (BinOp::Cross, Vector(a), Vector(b)) if a.len() == 3 && b.len() == 3 => {
                Vector(cross(&a, &b, p))
            }
            _ => return skip("an operation the audit does not evaluate"),
        })
    }

    fn inverse(&mut self, q: &[Num; 4]) -> Result<[Num; 4], Fail> {
        let p = self.p;
        let n2 = dot(q, q, p);
        let c = conj(q);
        let mut out = Vec::with_capacity(4);
        for x in &c {
            out.push(x.div(&n2, p)?);
        }
        Ok([
            out[0].clone(),
            out[1].clone(),
            out[2].clone(),
            out[3].clone(),
        ])
    }

    fn call(&mut self, func: Func, args: &[Expr]) -> Result<Val, Fail> {
        if let Some(v) = self.piecewise(func, args) {
            return v;
        }
        let p = self.p;
        let one = |this: &mut Self| -> Result<Val, Fail> {
            match args {
                [a] => this.eval(a),
                _ => skip("a call with the wrong number of arguments"),
            }
        };
        match func {
            Func::Sin | Func::Cos | Func::Tan => {
                let [a] = args else {
                    return skip("a call with the wrong number of arguments");
                };
                self.trig += 1;
                let x = self.real(a);
                self.trig -= 1;
                let x = x?;
                Ok(Val::Real(match func {
                    Func::Cos => x.cos_sin(true, p),
                    Func::Sin => x.cos_sin(false, p),
                    _ => x.cos_sin(false, p).div(&x.cos_sin(true, p), p)?,
                }))
            }
            Func::Sqrt => match one(self)? {
                Val::Real(x) => x
                    .sqrt(p)
                    .map(Val::Real)
                    .ok_or_else(|| Fail::Skip("the square root of a negative number".into())),
                _ => skip("the square root of something that is not a number"),
            },
            Func::Conj => match one(self)? {
                Val::Quat(q) => Ok(Val::Quat(conj(&q))),
                _ => skip("the conjugate of something that is not a quaternion"),
            },
            Func::Inverse => match one(self)? {
                Val::Quat(q) => Ok(Val::Quat(self.inverse(&q)?)),
                _ => skip("the inverse of something that is not a quaternion"),
            },
            Func::Vector => match one(self)? {
                Val::Quat(q) => Ok(Val::Vector(vec![q[0].clone(), q[1].clone(), q[2].clone()])),
                _ => skip("the vector part of something that is not a quaternion"),
            },
            Func::Scalar => match one(self)? {
                Val::Quat(q) => Ok(Val::Real(q[3].clone())),
                _ => skip("the scalar part of something that is not a quaternion"),
            },
            Func::Norm => match one(self)? {
                Val::Real(x) => Ok(Val::Real(x.abs())),
                v => sum_squares(&v, p)
                    .sqrt(p)
                    .map(Val::Real)
                    .ok_or_else(|| Fail::Skip("a negative squared norm".into())),
            },
            Func::Dot | Func::Cross => {
                let [a, b] = args else {
                    return skip("a call with the wrong number of arguments");
                };
                let (a, b) = (self.eval(a)?, self.eval(b)?);
                let op = if func == Func::Dot {
                    BinOp::Dot
                } else {
                    BinOp::Cross
                };
                self.binary(op, a, b)
            }
            Func::AxisAngle => {
                let [u, t] = args else {
                    return skip("a call with the wrong number of arguments");
                };
                let u = self.eval(u)?;
                self.trig += 1;
                let t = self.real(t);
                self.trig -= 1;
                let h = t?.mul(&Num::rat(Q::new(1.into(), 2.into()), p), p);
                let (c, s) = (h.cos_sin(true, p), h.cos_sin(false, p));
                match u {
                    Val::Vector(u) if u.len() == 3 => Ok(Val::Quat([
                        s.mul(&u[0], p),
                        s.mul(&u[1], p),
                        s.mul(&u[2], p),
                        c,
                    ])),
                    _ => skip("an axis that is not a 3-vector"),
                }
            }
            Func::Lerp => {
                let [a, b, t] = args else {
                    return skip("a call with the wrong number of arguments");
                };
                let (a, b, t) = (self.eval(a)?, self.eval(b)?, self.real(t)?);
                let one_minus = Num::rat(Q::one(), p).sub(&t, p);
                let x = self.binary(BinOp::Mul, Val::Real(one_minus), a)?;
                let y = self.binary(BinOp::Mul, Val::Real(t), b)?;
                self.binary(BinOp::Add, x, y)
            }
            Func::Transpose => match one(self)? {
                Val::Mat(m) => Ok(Val::Mat(transpose(&m))),
                _ => skip("the transpose of something that is not a matrix"),
            },
            Func::Trace => match one(self)? {
                Val::Mat(m) if m.len() == m[0].len() => {
                    let mut acc = Num::rat(Q::zero(), p);
                    for (i, r) in m.iter().enumerate() {
                        acc = acc.add(&r[i], p);
                    }
                    Ok(Val::Real(acc))
                }
                _ => skip("the trace of something that is not a square matrix"),
            },
            Func::Det => match one(self)? {
                Val::Mat(m) if m.len() == m[0].len() && m.len() <= 4 => Ok(Val::Real(det(&m, p))),
                _ => skip("the determinant of something that is not a small square matrix"),
            },
            Func::RotX | Func::RotY | Func::RotZ => {
                let [a] = args else {
                    return skip("a call with the wrong number of arguments");
                };
                self.trig += 1;
                let t = self.real(a);
                self.trig -= 1;
                let t = t?;
                let (c, s) = (t.cos_sin(true, p), t.cos_sin(false, p));
                let (o, l) = (Num::rat(Q::zero(), p), Num::rat(Q::one(), p));
                let ns = s.neg();
                Ok(Val::Mat(match func {
                    Func::RotX => vec![
                        vec![l, o.clone(), o.clone()],
                        vec![o.clone(), c.clone(), ns],
                        vec![o, s, c],
                    ],
                    Func::RotY => vec![
                        vec![c.clone(), o.clone(), s],
                        vec![o.clone(), l, o.clone()],
                        vec![ns, o, c],
                    ],
                    _ => vec![
                        vec![c.clone(), ns, o.clone()],
                        vec![s, c, o.clone()],
                        vec![o.clone(), o, l],
                    ],
                }))
            }
            Func::Matrix => match one(self)? {
                Val::Quat(q) => Ok(Val::Mat(quat_matrix(&q, p))),
                _ => skip("the matrix of something that is not a quaternion"),
            },
            Func::Homogeneous => match one(self)? {
                Val::Mat(m) if m.len() == 3 && m[0].len() == 3 => {
                    let (o, l) = (Num::rat(Q::zero(), p), Num::rat(Q::one(), p));
                    let mut out: Vec<Vec<Num>> = m
                        .into_iter()
                        .map(|mut r| {
                            r.push(o.clone());
                            r
                        })
                        .collect();
                    out.push(vec![o.clone(), o.clone(), o, l]);
                    Ok(Val::Mat(out))
                }
                _ => skip("homogeneous of something that is not a 3×3 matrix"),
            },
            Func::Outer => {
                let [a, b] = args else {
                    return skip("a call with the wrong number of arguments");
                };
                match (self.eval(a)?, self.eval(b)?) {
                    (Val::Vector(a), Val::Vector(b)) => Ok(Val::Mat(
                        a.iter()
                            .map(|x| b.iter().map(|y| x.mul(y, p)).collect())
                            .collect(),
                    )),
                    _ => skip("the outer product of values that are not vectors"),
                }
            }
            Func::Skew => match one(self)? {
                Val::Vector(v) if v.len() == 3 => {
                    let o = Num::rat(Q::zero(), p);
                    Ok(Val::Mat(vec![
                        vec![o.clone(), v[2].neg(), v[1].clone()],
                        vec![v[2].clone(), o.clone(), v[0].neg()],
                        vec![v[1].neg(), v[0].clone(), o],
                    ]))
                }
                _ => skip("skew of something that is not a 3-vector"),
            },
            // The inverse functions through the audit's own atan2, in radians.
            Func::Atan2 | Func::Asin | Func::Acos | Func::Atan => {
                let xs: Vec<Num> = args
                    .iter()
                    .map(|a| self.real(a))
                    .collect::<Result<_, _>>()?;
                let root = |x: &Num| {
                    Num::rat(Q::one(), p)
                        .sub(&x.mul(x, p), p)
                        .sqrt(p)
                        .ok_or_else(|| {
                            Fail::Skip("an inverse sine or cosine outside [-1, 1]".into())
                        })
                };
                let (s, c) = match (func, &xs[..]) {
                    (Func::Atan2, [y, x]) => (y.clone(), x.clone()),
                    (Func::Asin, [x]) => (x.clone(), root(x)?),
                    (Func::Acos, [x]) => (root(x)?, x.clone()),
                    (Func::Atan, [x]) => (x.clone(), Num::rat(Q::one(), p)),
                    _ => return skip("a call with the wrong number of arguments"),
                };
                super::atan2_num(&s, &c, p)
                    .map(Val::Real)
                    .ok_or(Fail::Imprecise)
            }
            // exp(v) = (sin|v| v/|v|, cos|v|) of a pure quaternion v; exp(0) = 1.
            Func::Exp => {
                let v = match one(self)? {
                    Val::Vector(v) if v.len() == 3 => v,
                    Val::Quat(q) if q[3].sign() == Some(0) => q[..3].to_vec(),
                    Val::Real(x) if x.sign() == Some(0) => {
                        let o = Num::rat(Q::zero(), p);
                        return Ok(Val::Quat([o.clone(), o.clone(), o, Num::rat(Q::one(), p)]));
                    }
                    _ => return skip("exp of something that is not a pure quaternion"),
                };
                let n2 = v
                    .iter()
                    .fold(Num::rat(Q::zero(), p), |acc, x| acc.add(&x.mul(x, p), p));
                let n = n2.sqrt(p).ok_or(Fail::Imprecise)?;
                let k = n.cos_sin(false, p).div(&n, p)?;
                Ok(Val::Quat([
                    v[0].mul(&k, p),
                    v[1].mul(&k, p),
                    v[2].mul(&k, p),
                    n.cos_sin(true, p),
                ]))
            }
            // log(q) = atan2(|v|, w) v/|v| of a unit quaternion (v, w).
            Func::Log => {
                let q = match one(self)? {
                    Val::Quat(q) => q,
                    _ => return skip("log of something that is not a quaternion"),
                };
                let n2 = q[..3]
                    .iter()
                    .fold(Num::rat(Q::zero(), p), |acc, x| acc.add(&x.mul(x, p), p));
                let n = n2.sqrt(p).ok_or(Fail::Imprecise)?;
                let phi = super::atan2_num(&n, &q[3], p).ok_or(Fail::Imprecise)?;
                let k = phi.div(&n, p)?;
                Ok(Val::Quat([
                    q[0].mul(&k, p),
                    q[1].mul(&k, p),
                    q[2].mul(&k, p),
                    Num::rat(Q::zero(), p),
                ]))
            }
            _ => skip("a builtin the audit does not evaluate"),
        }
    }

    /// A name: a substitution in force, a declared symbol (or its component or vector part)
    /// at the point, or a `let` expanded from its syntax tree.
    fn name(&mut self, n: &str) -> Result<Val, Fail> {
        if self.numeric_only {
            return skip("a coordinate of the point that is not a number");
        }
        // A parameter of the innermost function applied: its argument, in the caller's scope.
        let bound = self
            .locals
            .last()
            .and_then(|f| f.iter().find(|(m, _)| m == n))
            .map(|(_, e)| e.clone());
        if let Some(arg) = bound {
            let frame = self.locals.pop();
            let v = self.eval(&arg);
            self.locals.extend(frame);
            return v;
        }
        if let Some(v) = self.subst(n) {
            return v;
        }
        let decls = &self.input.env.decls;
        if let Some(kind) = decls.get(n) {
            return match kind {
                DeclKind::Scalar => self.point_scalar(n).map(Val::Real),
                DeclKind::Angle => self.angle(n).map(Val::Real),
                DeclKind::Quaternion => {
                    let mut c = Vec::with_capacity(4);
                    for s in ["x", "y", "z", "w"] {
                        c.push(self.component(n, s)?);
                    }
                    Ok(Val::Quat([
                        c[0].clone(),
                        c[1].clone(),
                        c[2].clone(),
                        c[3].clone(),
                    ]))
                }
                DeclKind::Vector => {
                    let mut c = Vec::with_capacity(3);
                    for s in ["x", "y", "z"] {
                        c.push(self.component(n, s)?);
                    }
                    Ok(Val::Vector(c))
                }
                DeclKind::Matrix => skip("a matrix"),
                // A declared rotation: the matrix of the unit quaternion the point gives its
                // hidden components `R·x … R·w`, by the audit's own formula.
                DeclKind::Rotation => {
                    let mut c = Vec::with_capacity(4);
                    for s in ["x", "y", "z", "w"] {
                        c.push(self.point_scalar(&format!("{n}·{s}"))?);
                    }
                    Ok(Val::Mat(rotation_matrix(&c, self.p)))
                }
            };
        }
        if let Some((base, part)) = n.rsplit_once('_') {
            match (decls.get(base), part) {
                (Some(DeclKind::Quaternion), "x" | "y" | "z" | "w")
                | (Some(DeclKind::Vector), "x" | "y" | "z") => {
                    return self.component(base, part).map(Val::Real)
                }
                (Some(DeclKind::Quaternion), "v") => {
                    let mut c = Vec::with_capacity(3);
                    for s in ["x", "y", "z"] {
                        c.push(self.component(base, s)?);
                    }
                    return Ok(Val::Vector(c));
                }
                _ => {}
            }
        }
        if let Some(def) = self.input.env.lets.get(n) {
            return self.global(def);
        }
        if self.input.env.fns.contains_key(n) {
            return skip("a function's name without its arguments");
        }
        skip(&format!("the name `{n}` is not known to the audit"))
    }

    /// The latest substitution in force for `n`, evaluated (without itself).
    fn subst(&mut self, n: &str) -> Option<Result<Val, Fail>> {
        if self.blocked.iter().any(|b| b == n) {
            return None;
        }
        let e = self
            .input
            .env
            .substs
            .iter()
            .rev()
            .find(|(m, _)| m == n)
            .map(|(_, e)| e)?;
        self.blocked.push(n.to_string());
        let v = self.global(e);
        self.blocked.pop();
        Some(v)
    }

    /// A definition of the file's scope (a `let`, a substitution), where no parameter of a
    /// function being applied is visible.
    fn global(&mut self, e: &Expr) -> Result<Val, Fail> {
        let frames = std::mem::take(&mut self.locals);
        let v = self.eval(e);
        self.locals = frames;
        v
    }

    /// `f(args)` for a user function: its body with each parameter bound to its argument.
    fn apply(&mut self, f: &str, args: &[Expr]) -> Result<Val, Fail> {
        let Some(def) = self.input.env.fns.get(f) else {
            return skip(&format!("the function `{f}` is not known to the audit"));
        };
        if def.params.len() != args.len() {
            return skip("a call with the wrong number of arguments");
        }
        let frame = def
            .params
            .iter()
            .zip(args)
            .map(|(p, a)| (p.name.clone(), a.clone()))
            .collect();
        // The body sees its own parameters (only the innermost frame is searched) and the
        // file's names; a parameter's argument is evaluated with the frame popped, in the
        // caller's scope.
        self.locals.push(frame);
        let v = self.eval(&def.body);
        self.locals.pop();
        v
    }

    /// The component `part` of the quaternion or vector `base`: through a substitution for
    /// it, for the vector part, or for the whole symbol; else the point's value.
    fn component(&mut self, base: &str, part: &str) -> Result<Num, Fail> {
        let name = format!("{base}_{part}");
        if let Some(v) = self.subst(&name) {
            return real_of(v?);
        }
        let idx = match part {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => 3,
        };
        if idx < 3 && self.input.env.decls.get(base) == Some(&DeclKind::Quaternion) {
            if let Some(v) = self.subst(&format!("{base}_v")) {
                return match v? {
                    Val::Vector(v) if v.len() == 3 => Ok(v[idx].clone()),
                    _ => skip("a vector part that is not a 3-vector"),
                };
            }
        }
        if let Some(v) = self.subst(base) {
            return match v? {
                Val::Quat(q) => Ok(q[idx].clone()),
                Val::Vector(v) if v.len() == 3 && idx < 3 => Ok(v[idx].clone()),
                _ => skip("a substitution of another kind"),
            };
        }
        self.point_scalar(&name)
    }

    /// A coordinate of the point (a scalar or a component).
    fn point_scalar(&mut self, n: &str) -> Result<Num, Fail> {
        match self.point.scalars.get(n) {
            Some(e) => {
                let e = e.clone();
                self.numeric(&e)
            }
            None => skip(&format!("the point gives no value for `{n}`")),
        }
    }

    /// A value written as a number (π, square roots, fractions): no names.
    pub fn numeric(&mut self, e: &Expr) -> Result<Num, Fail> {
        let saved = self.numeric_only;
        self.numeric_only = true;
        let r = self.real(e);
        self.numeric_only = saved;
        r
    }

    /// The angle `n` in radians at the point.
    fn angle(&mut self, n: &str) -> Result<Num, Fail> {
        if !self.used_angles.iter().any(|a| a == n) {
            self.used_angles.push(n.to_string());
        }
        let at = self.point.angles.get(n).cloned();
        match at {
            Some(AngleAt::Degrees(d)) => Ok(Num::exact(
                Q::zero(),
                d / Q::from_integer(180.into()),
                self.p,
            )),
            Some(AngleAt::Radians(e)) => self.numeric(&e),
            Some(AngleAt::Base { cos, sin, den }) if self.trig > 0 => {
                let c = self.numeric(&cos)?;
                let s = self.numeric(&sin)?;
                let phi = super::atan2_num(&s, &c, self.p).ok_or(Fail::Imprecise)?;
                Ok(phi.mul(&Num::rat(Q::from_integer(den.into()), self.p), self.p))
            }
            Some(AngleAt::Base { .. }) => {
                skip("an angle known only by the cosine and sine of its base, used as a number")
            }
            None => skip(&format!("the point gives no value for the angle `{n}`")),
        }
    }
}

fn identity(n: usize, p: Prec) -> Vec<Vec<Num>> {
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| Num::rat(if i == j { Q::one() } else { Q::zero() }, p))
                .collect()
        })
        .collect()
}

fn transpose(m: &[Vec<Num>]) -> Vec<Vec<Num>> {
    (0..m[0].len())
        .map(|j| m.iter().map(|r| r[j].clone()).collect())
        .collect()
}

/// The determinant by cofactors along the first row (matrices up to 4×4).
fn det(m: &[Vec<Num>], p: Prec) -> Num {
    if m.len() == 1 {
        return m[0][0].clone();
    }
    let mut acc = Num::rat(Q::zero(), p);
    for j in 0..m.len() {
        let minor: Vec<Vec<Num>> = m[1..]
            .iter()
            .map(|r| {
                r.iter()
                    .enumerate()
                    .filter(|(k, _)| *k != j)
                    .map(|(_, x)| x.clone())
                    .collect()
            })
            .collect();
        let t = m[0][j].mul(&det(&minor, p), p);
        acc = if j % 2 == 0 {
            acc.add(&t, p)
        } else {
            acc.sub(&t, p)
        };
    }
    acc
}

/// The lecture's matrix of a quaternion, applied as written to any `q`:
/// `[[1 - 2(y² + z²), 2(x y - w z), 2(x z + w y)], …]`.
fn quat_matrix(q: &[Num; 4], p: Prec) -> Vec<Vec<Num>> {
    let (x, y, z, w) = (&q[0], &q[1], &q[2], &q[3]);
    let two = Num::rat(Q::from_integer(2.into()), p);
    let one = Num::rat(Q::one(), p);
    let m = |a: &Num, b: &Num| a.mul(b, p);
    let diag = |a: &Num, b: &Num| one.sub(&two.mul(&m(a, a).add(&m(b, b), p), p), p);
    let off =
        |a: Num, b: Num, plus: bool| two.mul(&if plus { a.add(&b, p) } else { a.sub(&b, p) }, p);
    vec![
        vec![
            diag(y, z),
            off(m(x, y), m(w, z), false),
            off(m(x, z), m(w, y), true),
        ],
        vec![
            off(m(x, y), m(w, z), true),
            diag(x, z),
            off(m(y, z), m(w, x), false),
        ],
        vec![
            off(m(x, z), m(w, y), false),
            off(m(y, z), m(w, x), true),
            diag(x, y),
        ],
    ]
}

fn real_of(v: Val) -> Result<Num, Fail> {
    match v {
        Val::Real(x) => Ok(x),
        _ => skip("a substitution of another kind"),
    }
}

fn map(v: &Val, f: impl Fn(&Num) -> Num) -> Val {
    match v {
        Val::Real(x) => Val::Real(f(x)),
        Val::Quat(q) => Val::Quat([f(&q[0]), f(&q[1]), f(&q[2]), f(&q[3])]),
        Val::Vector(v) => Val::Vector(v.iter().map(f).collect()),
        Val::Mat(m) => Val::Mat(m.iter().map(|r| r.iter().map(&f).collect()).collect()),
    }
}

fn scalar_quat(s: Num, p: Prec) -> [Num; 4] {
    let z = Num::rat(Q::zero(), p);
    [z.clone(), z.clone(), z, s]
}

fn one_quat(p: Prec) -> [Num; 4] {
    scalar_quat(Num::rat(Q::one(), p), p)
}

fn conj(q: &[Num; 4]) -> [Num; 4] {
    [q[0].neg(), q[1].neg(), q[2].neg(), q[3].clone()]
}

fn dot(a: &[Num], b: &[Num], p: Prec) -> Num {
    let mut acc = Num::rat(Q::zero(), p);
    for (x, y) in a.iter().zip(b) {
        acc = acc.add(&x.mul(y, p), p);
    }
    acc
}

fn sum_squares(v: &Val, p: Prec) -> Num {
    let c: Vec<Num> = v.components().into_iter().cloned().collect();
    dot(&c, &c, p)
}

fn cross(a: &[Num], b: &[Num], p: Prec) -> Vec<Num> {
    let m = |i: usize, j: usize| a[i].mul(&b[j], p).sub(&a[j].mul(&b[i], p), p);
    vec![m(1, 2), m(2, 0), m(0, 1)]
}

/// The Hamilton product, components `(x, y, z, w)`.
fn hamilton(a: &[Num; 4], b: &[Num; 4], p: Prec) -> [Num; 4] {
    let t = |i: usize, j: usize| a[i].mul(&b[j], p);
    let s = |xs: &[(i32, usize, usize)]| {
        let mut acc = Num::rat(Q::zero(), p);
        for &(sg, i, j) in xs {
            let v = t(i, j);
            acc = if sg > 0 {
                acc.add(&v, p)
            } else {
                acc.sub(&v, p)
            };
        }
        acc
    };
    let (x, y, z, w) = (0, 1, 2, 3);
    [
        s(&[(1, w, x), (1, x, w), (1, y, z), (-1, z, y)]),
        s(&[(1, w, y), (-1, x, z), (1, y, w), (1, z, x)]),
        s(&[(1, w, z), (1, x, y), (-1, y, x), (1, z, w)]),
        s(&[(1, w, w), (-1, x, x), (-1, y, y), (-1, z, z)]),
    ]
}

trait PositiveInt {
    fn is_positive_int(&self) -> bool;
}

impl PositiveInt for num_bigint::BigInt {
    fn is_positive_int(&self) -> bool {
        self.sign() == num_bigint::Sign::Plus
    }
}
