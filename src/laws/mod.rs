//! Decisions by the laws of the algebra: both sides of an `=` step are brought to a normal form
//! with the laws of [`law::Law`] (flat products, conjugation and inversion reversing them,
//! norms multiplicative, `q q* = |q|²`, the rotation matrix of a product of unit quaternions,
//! scalars commuting, the unit constraints in force) and compared, without expanding anything
//! into components.
//!
//! Names are resolved as the evaluator resolves them: a `let` and a substitution in force are
//! inlined, a free quaternion or vector is a letter, a free scalar (or a component) an atom;
//! anything the pass cannot resolve (an angle, an undeclared name, a partial substitution, a
//! definition that mentions itself) makes it decline. Types follow the evaluator's (a vector
//! times a vector is a quaternion, the conjugate of a vector is a quaternion). `sin`, `cos`,
//! `tan` and `√` are opaque scalar atoms, equal when they are written alike; the checker
//! confirms that each evaluates to a scalar without side conditions before it accepts the
//! verdict.
//!
//! Equal normal forms mean the step holds (every rewrite is an identity, proven by expansion in
//! `tests/laws.rs`); different ones decide nothing, and the rewriter never refutes. The pass is
//! budgeted ([`FUEL`]), so that it is cheap when it fails.

pub mod law;
pub(crate) mod normal;

use crate::lang::ast::{BinOp, DeclKind, Expr, ExprKind, Func};
use crate::lang::eval::Env;
use law::Law;
use normal::{Atom, Decline, Letter, Poly, Rewriter};
use num_traits::{One, Zero};
use serde::Serialize;
use std::cell::Cell;

/// The work units one step's structural pass may spend (nodes visited and terms formed).
pub const FUEL: u64 = 200_000;

/// The deepest nesting of expressions and definitions the pass follows.
const MAX_DEPTH: usize = 512;

/// A law and how often a step's decision applied it (in [`crate::check::StepTrace::laws`]).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct LawUse {
    /// The law in words.
    pub law: String,
    /// How many times it was applied.
    pub applied: u64,
}

impl LawUse {
    /// `conjugation reverses products, applied 15 times`.
    pub fn text(&self) -> String {
        match self.applied {
            1 => format!("{}, applied once", self.law),
            n => format!("{}, applied {n} times", self.law),
        }
    }
}

thread_local! {
    static ENABLED: Cell<bool> = const { Cell::new(true) };
}

/// Runs `f` with the structural pass switched off on this thread, so that every step is
/// decided by expansion (the tests that prove the laws use it).
pub fn without_laws<R>(f: impl FnOnce() -> R) -> R {
    let old = ENABLED.with(|e| e.replace(false));
    let r = f();
    ENABLED.with(|e| e.set(old));
    r
}

/// Whether the structural pass runs on this thread.
fn enabled() -> bool {
    ENABLED.with(|e| e.get())
}

/// The type of a value, as the evaluator's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A scalar.
    Scalar,
    /// A 3-vector (the pure quaternion `(v, 0)` in products).
    Vector,
    /// A quaternion.
    Quat,
    /// A 3×3 matrix.
    Matrix,
}

/// A normal form with its type and estimates of expanding the expression into components.
#[derive(Clone, Debug)]
struct Nf {
    kind: Kind,
    poly: Poly,
    /// The terms of its components, estimated.
    expansion: u64,
    /// The largest product the expansion would form, estimated (term operations).
    cost: u64,
}

/// What the pass concluded about `lhs = rhs`.
pub enum Outcome {
    /// Equal normal forms: the step holds, under the side conditions of `divided`, once each
    /// of `atoms` is confirmed to be a scalar.
    Equal {
        /// The laws applied, with their counts, in the order of [`Law::ALL`].
        laws: Vec<LawUse>,
        /// The letters whose squared norm was divided by: `|x|² ≠ 0` for each is a side
        /// condition.
        divided: Vec<String>,
        /// The letters whose norm was divided by (an odd power of it): `|x| ≠ 0` for each is a
        /// side condition.
        divided_norm: Vec<String>,
        /// What the normal form reads: the names of its symbols and letters, and its opaque
        /// atoms (the value of the step depends on these alone).
        reads: Vec<Expr>,
        /// The opaque scalar atoms, one expression for each.
        atoms: Vec<Expr>,
        /// The largest product expanding the sides would form, estimated (term operations).
        expansion: u64,
    },
    /// Both sides have normal forms, and they differ: nothing is decided. `expansion`
    /// estimates the largest product expanding the sides would form (term operations).
    Differ {
        /// The estimate.
        expansion: u64,
    },
    /// The pass could not bring a side to a normal form.
    Declined,
}

/// Where names are resolved: the environment and the unit constraints in force (each the
/// components it constrains).
pub struct Scope<'a> {
    /// Declarations, `let`s and substitutions.
    pub env: &'a Env,
    /// The component groups of the unit constraints in force.
    pub units: &'a [Vec<String>],
}

use crate::lang::overlaps;

struct Pass<'a> {
    scope: &'a Scope<'a>,
    rw: Rewriter,
    /// The `let`s and substitutions being inlined (the evaluator blocks them there).
    stack: Vec<String>,
    atoms: Vec<(String, Expr)>,
    depth: usize,
}

/// Normalises both sides of `lhs = rhs` and compares them.
pub fn decide(scope: &Scope<'_>, lhs: &Expr, rhs: &Expr) -> Outcome {
    if !enabled() {
        return Outcome::Declined;
    }
    let units = unit_letters(scope);
    let mut pass = Pass {
        scope,
        rw: Rewriter::new(units, FUEL),
        stack: Vec::new(),
        atoms: Vec::new(),
        depth: 0,
    };
    let (Ok(a), Ok(b)) = (pass.nf(lhs), pass.nf(rhs)) else {
        return Outcome::Declined;
    };
    // The kinds the comparison accepts as they are: a scalar or a vector beside a quaternion
    // is embedded, but a vector against a quaternion is decided by its scalar part.
    let comparable = a.kind == b.kind
        || matches!(
            (a.kind, b.kind),
            (Kind::Scalar, Kind::Quat) | (Kind::Quat, Kind::Scalar)
        );
    if !comparable {
        return Outcome::Declined;
    }
    if a.poly != b.poly {
        return Outcome::Differ {
            expansion: a.cost.max(b.cost),
        };
    }
    let laws = Law::ALL
        .iter()
        .filter_map(|l| {
            pass.rw.tally.0.get(l).map(|n| LawUse {
                law: l.name().to_string(),
                applied: *n,
            })
        })
        .collect();
    let (names, opaque) = a.poly.reads();
    let mut reads: Vec<Expr> = names
        .into_iter()
        .map(|n| Expr::new(ExprKind::Name(n), lhs.span))
        .collect();
    reads.extend(
        pass.atoms
            .iter()
            .filter(|(k, _)| opaque.contains(k))
            .map(|(_, e)| e.clone()),
    );
    Outcome::Equal {
        laws,
        divided: pass.rw.divided,
        divided_norm: pass.rw.divided_norm,
        reads,
        atoms: pass.atoms.into_iter().map(|(_, e)| e).collect(),
        expansion: a.cost.max(b.cost),
    }
}

/// Whether the pass brings `e` to a normal form without opaque atoms: its names and types are
/// then resolved as the evaluator resolves them. The estimated largest product of its
/// expansion, if so.
pub fn models(scope: &Scope<'_>, e: &Expr) -> Option<u64> {
    if !enabled() {
        return None;
    }
    let mut pass = Pass {
        scope,
        rw: Rewriter::new(unit_letters(scope), FUEL),
        stack: Vec::new(),
        atoms: Vec::new(),
        depth: 0,
    };
    let nf = pass.nf(e).ok()?;
    pass.atoms.is_empty().then_some(nf.cost)
}

/// The letters with a unit constraint in force: a vector or quaternion whose components are
/// all constrained, or a quaternion's vector part (`q_v`).
fn unit_letters(scope: &Scope<'_>) -> Vec<String> {
    let env = scope.env;
    let mut out = Vec::new();
    for g in scope.units {
        let Some((base, _)) = g.first().and_then(|c| c.rsplit_once('_')) else {
            continue;
        };
        let comps = env.components(base);
        match env.decls.get(base) {
            Some(DeclKind::Vector | DeclKind::Quaternion) if comps == *g => {
                out.push(base.to_string())
            }
            Some(DeclKind::Quaternion) if comps[..3] == g[..] => out.push(format!("{base}_v")),
            _ => {}
        }
    }
    out
}

fn sat_mul(a: u64, b: u64) -> u64 {
    a.saturating_mul(b)
}

impl Pass<'_> {
    fn nf(&mut self, e: &Expr) -> Result<Nf, Decline> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(Decline);
        }
        self.rw.spend(1)?;
        let r = self.nf_inner(e);
        self.depth -= 1;
        r
    }

    fn scalar(poly: Poly) -> Nf {
        Nf {
            kind: Kind::Scalar,
            poly,
            expansion: 1,
            cost: 1,
        }
    }

    fn nf_inner(&mut self, e: &Expr) -> Result<Nf, Decline> {
        match &e.kind {
            ExprKind::Number(q) => Ok(Self::scalar(Poly::constant(q.clone()))),
            ExprKind::Name(n) => self.name(n),
            ExprKind::Neg(x) => {
                let mut a = self.nf(x)?;
                let mut p = Poly::default();
                p.add_scaled(&a.poly, &-num_rational::BigRational::one());
                a.poly = p;
                Ok(a)
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let a = self.nf(lhs)?;
                let b = self.nf(rhs)?;
                match op {
                    BinOp::Add | BinOp::Sub => self.add(a, b, *op == BinOp::Sub),
                    BinOp::Mul => self.mul(a, b),
                    BinOp::Div => self.div(a, b),
                    BinOp::Dot | BinOp::Cross => Err(Decline),
                }
            }
            ExprKind::Pow { base, exp } => {
                if let ExprKind::Norm { arg, .. } = &base.kind {
                    if *exp == 2 {
                        let a = self.nf(arg)?;
                        return self.norm(a, true);
                    }
                }
                let a = self.nf(base)?;
                self.pow(a, *exp)
            }
            ExprKind::Conj(x) => {
                let a = self.nf(x)?;
                self.conj(a)
            }
            ExprKind::Transpose(x) => {
                let a = self.nf(x)?;
                self.transpose(a)
            }
            ExprKind::Norm { arg, .. } => {
                let a = self.nf(arg)?;
                self.norm(a, false)
            }
            ExprKind::Call { func, args } => self.call(e, *func, args),
            // A user function is inlined as the checker expanded it.
            ExprKind::Apply {
                expansion: Some(body),
                ..
            } => self.nf(body),
            _ => Err(Decline),
        }
    }

    fn call(&mut self, e: &Expr, func: Func, args: &[Expr]) -> Result<Nf, Decline> {
        let [a0] = args else {
            return Err(Decline);
        };
        match func {
            Func::Sin | Func::Cos | Func::Tan | Func::Sqrt => self.opaque(e),
            Func::Conj => {
                let a = self.nf(a0)?;
                self.conj(a)
            }
            Func::Norm => {
                let a = self.nf(a0)?;
                self.norm(a, false)
            }
            Func::Transpose => {
                let a = self.nf(a0)?;
                self.transpose(a)
            }
            Func::Inverse => {
                let a = self.nf(a0)?;
                match a.kind {
                    Kind::Quat | Kind::Scalar => self.pow(a, -1),
                    _ => Err(Decline),
                }
            }
            Func::Matrix => {
                let a = self.nf(a0)?;
                if a.kind != Kind::Quat {
                    return Err(Decline);
                }
                let poly = self.rw.matrix(&a.poly)?;
                Ok(Nf {
                    kind: Kind::Matrix,
                    poly,
                    expansion: sat_mul(a.expansion, a.expansion),
                    cost: a.cost.max(sat_mul(a.expansion, a.expansion)),
                })
            }
            _ => Err(Decline),
        }
    }

    /// A scalar-valued call taken whole, keyed by its source form. Its names must not reach a
    /// definition being inlined (where the evaluator would read them otherwise).
    fn opaque(&mut self, e: &Expr) -> Result<Nf, Decline> {
        let mut names = Vec::new();
        crate::lang::eval::collect_names(e, &mut names);
        let mut i = 0;
        while i < names.len() {
            if names.len() > 1000 {
                return Err(Decline);
            }
            let n = names[i].clone();
            if self.stack.contains(&n) {
                return Err(Decline);
            }
            let env = self.scope.env;
            let mut more = Vec::new();
            if let Some(le) = env.lets.get(&n) {
                crate::lang::eval::collect_names(le, &mut more);
            }
            for (t, v) in &env.substs {
                if overlaps(t, &n) {
                    crate::lang::eval::collect_names(v, &mut more);
                }
            }
            for m in more {
                if !names.contains(&m) {
                    names.push(m);
                }
            }
            i += 1;
        }
        let key = crate::lang::to_source(e);
        if !self.atoms.iter().any(|(k, _)| *k == key) {
            self.atoms.push((key.clone(), e.clone()));
        }
        Ok(Self::scalar(Poly::atom(Atom::Opaque(key))))
    }

    fn inline(&mut self, n: &str, body: &Expr) -> Result<Nf, Decline> {
        if self.stack.iter().any(|s| s == n) {
            return Err(Decline);
        }
        self.stack.push(n.to_string());
        let r = self.nf(body);
        self.stack.pop();
        r
    }

    /// A name, resolved as the evaluator resolves it.
    fn name(&mut self, n: &str) -> Result<Nf, Decline> {
        let env = self.scope.env;
        if self.stack.iter().any(|s| s == n) {
            return Err(Decline);
        }
        if let Some(body) = env.lets.get(n) {
            return self.inline(n, body);
        }
        let subst = |t: &str| {
            env.substs
                .iter()
                .rev()
                .find(|(k, _)| k == t)
                .map(|(_, v)| v)
        };
        let touched = |t: &str| env.substs.iter().any(|(k, _)| overlaps(k, t));
        if let Some(kind) = env.decls.get(n).copied() {
            if let Some(v) = subst(n) {
                let a = self.inline(n, v)?;
                let ok = matches!(
                    (kind, a.kind),
                    (DeclKind::Scalar, Kind::Scalar)
                        | (DeclKind::Vector, Kind::Vector)
                        | (
                            DeclKind::Quaternion,
                            Kind::Quat | Kind::Scalar | Kind::Vector
                        )
                );
                return if ok { Ok(a) } else { Err(Decline) };
            }
            if touched(n) {
                return Err(Decline);
            }
            return match kind {
                DeclKind::Scalar => Ok(Self::scalar(Poly::atom(Atom::Sym(n.to_string())))),
                DeclKind::Quaternion => Ok(Nf {
                    kind: Kind::Quat,
                    poly: Poly::letter(Letter::Quat {
                        name: n.to_string(),
                        conj: false,
                    }),
                    expansion: 4,
                    cost: 4,
                }),
                DeclKind::Vector => Ok(self.vector_letter(n)),
                DeclKind::Angle | DeclKind::Matrix | DeclKind::Rotation => Err(Decline),
            };
        }
        if n == "I" {
            return Ok(Nf {
                kind: Kind::Matrix,
                poly: Poly::constant(num_rational::BigRational::one()),
                expansion: 9,
                cost: 9,
            });
        }
        let Some((base, comp)) = n.rsplit_once('_') else {
            return Err(Decline);
        };
        if touched(n) {
            return Err(Decline);
        }
        match (env.decls.get(base).copied(), comp) {
            (Some(DeclKind::Quaternion), "v") => Ok(self.vector_letter(n)),
            (Some(DeclKind::Quaternion), "x" | "y" | "z" | "w")
            | (Some(DeclKind::Vector), "x" | "y" | "z") => {
                Ok(Self::scalar(Poly::atom(Atom::Sym(n.to_string()))))
            }
            _ => Err(Decline),
        }
    }

    fn vector_letter(&self, n: &str) -> Nf {
        Nf {
            kind: Kind::Vector,
            poly: Poly::letter(Letter::Vector {
                name: n.to_string(),
            }),
            expansion: 3,
            cost: 3,
        }
    }

    fn add(&mut self, a: Nf, b: Nf, sub: bool) -> Result<Nf, Decline> {
        use Kind::*;
        let kind = match (a.kind, b.kind) {
            (Scalar, Scalar) => Scalar,
            (Vector, Vector) => Vector,
            (Matrix, Matrix) => Matrix,
            (Quat, Scalar | Vector | Quat) | (Scalar | Vector, Quat) => Quat,
            _ => return Err(Decline),
        };
        self.rw.spend(b.poly.terms.len() as u64)?;
        let mut poly = a.poly;
        let k = if sub {
            -num_rational::BigRational::one()
        } else {
            num_rational::BigRational::one()
        };
        poly.add_scaled(&b.poly, &k);
        Ok(Nf {
            kind,
            poly,
            expansion: a.expansion.saturating_add(b.expansion),
            cost: a
                .cost
                .max(b.cost)
                .max(a.expansion.saturating_add(b.expansion)),
        })
    }

    fn mul(&mut self, a: Nf, b: Nf) -> Result<Nf, Decline> {
        use Kind::*;
        let kind = match (a.kind, b.kind) {
            (Scalar, k) | (k, Scalar) => k,
            (Vector | Quat, Vector | Quat) => Quat,
            (Matrix, Matrix) => Matrix,
            _ => return Err(Decline),
        };
        let poly = self.rw.mul(&a.poly, &b.poly)?;
        Ok(Nf {
            kind,
            poly,
            expansion: sat_mul(a.expansion, b.expansion),
            cost: a.cost.max(b.cost).max(sat_mul(a.expansion, b.expansion)),
        })
    }

    fn div(&mut self, a: Nf, b: Nf) -> Result<Nf, Decline> {
        if b.kind != Kind::Scalar || a.kind == Kind::Matrix {
            return Err(Decline);
        }
        let inv = self.rw.inverse(&b.poly)?;
        let poly = self.rw.mul(&a.poly, &inv)?;
        Ok(Nf {
            kind: a.kind,
            poly,
            expansion: sat_mul(a.expansion, b.expansion),
            cost: a.cost.max(b.cost).max(sat_mul(a.expansion, b.expansion)),
        })
    }

    fn pow(&mut self, a: Nf, n: i64) -> Result<Nf, Decline> {
        if n.unsigned_abs() > 64 {
            return Err(Decline);
        }
        let kind = match a.kind {
            Kind::Vector => Kind::Quat,
            k => k,
        };
        if kind == Kind::Matrix && n <= 0 {
            return Err(Decline);
        }
        let base = if n < 0 {
            self.rw.inverse(&a.poly)?
        } else {
            a.poly
        };
        let mut acc = Poly::constant(num_rational::BigRational::one());
        for _ in 0..n.unsigned_abs() {
            acc = self.rw.mul(&acc, &base)?;
        }
        let e = u32::try_from(n.unsigned_abs()).map_err(|_| Decline)?;
        Ok(Nf {
            kind,
            poly: acc,
            expansion: a.expansion.saturating_pow(e.max(1)),
            cost: a.cost.max(a.expansion.saturating_pow(e.max(1))),
        })
    }

    fn conj(&mut self, a: Nf) -> Result<Nf, Decline> {
        let kind = match a.kind {
            Kind::Scalar => Kind::Scalar,
            Kind::Vector | Kind::Quat => Kind::Quat,
            Kind::Matrix => return Err(Decline),
        };
        let poly = self.rw.conj(&a.poly)?;
        Ok(Nf {
            kind,
            poly,
            expansion: a.expansion,
            cost: a.cost,
        })
    }

    fn transpose(&mut self, a: Nf) -> Result<Nf, Decline> {
        if a.kind != Kind::Matrix {
            return Err(Decline);
        }
        let poly = self.rw.transpose(&a.poly)?;
        Ok(Nf {
            kind: Kind::Matrix,
            poly,
            expansion: a.expansion,
            cost: a.cost,
        })
    }

    fn norm(&mut self, a: Nf, squared: bool) -> Result<Nf, Decline> {
        if a.kind == Kind::Matrix {
            return Err(Decline);
        }
        if a.poly.terms.is_empty() {
            return Ok(Self::scalar(Poly::constant(
                num_rational::BigRational::zero(),
            )));
        }
        let poly = self.rw.norm(&a.poly, squared)?;
        Ok(Nf {
            kind: Kind::Scalar,
            poly,
            expansion: a.expansion,
            cost: a.cost.max(sat_mul(a.expansion, a.expansion) / 4),
        })
    }
}
