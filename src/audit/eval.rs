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
pub enum Val {
    /// A real number (an angle used as a number is its value in radians).
    Real(Num),
    /// A quaternion `(x, y, z, w)`, scalar last.
    Quat([Num; 4]),
    /// A vector.
    Vector(Vec<Num>),
}

impl Val {
    /// The components, in order.
    pub fn components(&self) -> Vec<&Num> {
        match self {
            Val::Real(x) => vec![x],
            Val::Quat(q) => q.iter().collect(),
            Val::Vector(v) => v.iter().collect(),
        }
    }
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
            ExprKind::Binary { op, lhs, rhs } => {
                let a = self.eval(lhs)?;
                let b = self.eval(rhs)?;
                self.binary(*op, a, b)
            }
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
                _ => skip("a power of a vector or a large power of a quaternion"),
            },
            ExprKind::Conj(a) => match self.eval(a)? {
                Val::Quat(q) => Ok(Val::Quat(conj(&q))),
                Val::Real(x) => Ok(Val::Real(x)),
                Val::Vector(_) => skip("the conjugate of a vector"),
            },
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
            _ => skip("a builtin the audit does not evaluate"),
        }
    }

    /// A name: a substitution in force, a declared symbol (or its component or vector part)
    /// at the point, or a `let` expanded from its syntax tree.
    fn name(&mut self, n: &str) -> Result<Val, Fail> {
        if self.numeric_only {
            return skip("a coordinate of the point that is not a number");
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
            return self.eval(def);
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
        let v = self.eval(e);
        self.blocked.pop();
        Some(v)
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
