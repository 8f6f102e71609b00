//! `Ex`, the exact scalar: a fraction of normal-form polynomials in a shared context, with the
//! side conditions it was built under.
//!
//! Errors (division by an exact zero, a limit exceeded) travel inside the value, the way NaN
//! does in `f64`, so `geom` can use plain operators. Constants carry no context; the first
//! operation with a contextual value adopts its context.

use super::coeff::Q;
use super::ctx::{Ctx, ExactError, GenKind, InternalError, XResult};
use super::poly::{Poly, Var};
use crate::scalar::Scalar;
use num_rational::BigRational;
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};
use std::rc::Rc;

/// An exact real value.
#[derive(Clone)]
pub struct Ex {
    ctx: Option<Rc<Ctx>>,
    val: Result<Frac, Rc<ExactError>>,
}

/// `num / den` with side conditions `conds ≠ 0`.
#[derive(Clone, Debug, PartialEq)]
struct Frac {
    num: Poly,
    /// One for every value whose denominator is a nonzero number; otherwise free of
    /// eliminated generators, with a positive leading coefficient.
    den: Poly,
    conds: Vec<Poly>,
}

fn merge_conds(a: &[Poly], b: &[Poly]) -> Vec<Poly> {
    let mut out = a.to_vec();
    for c in b {
        if !out.contains(c) {
            out.push(c.clone());
        }
    }
    out
}

impl Ex {
    /// `self / d` where the caller has proved `d ≠ 0` on the whole assumption set by an
    /// argument the normal forms do not see (an angle range, for `slerp`): no side condition
    /// is recorded. A divisor that is exactly zero is still a division by zero.
    pub fn div_nonzero(self, d: Ex) -> Ex {
        self.div_recording(d, false)
    }

    /// `(a/b) / (c/d) = (a d)/(b c)`, recording `c ≠ 0` when `record`.
    fn div_recording(self, d: Ex, record: bool) -> Ex {
        if let Some(e) = d.undecided_zero() {
            return Ex::error_in(Ex::pick_ctx(&self, &d), e);
        }
        match d.zero_status() {
            Some(true) => return Ex::error_in(Ex::pick_ctx(&self, &d), ExactError::DivisionByZero),
            None if d.err().is_none() => {
                if let Ok(ZeroDecision::Zero) = d.zero_decision() {
                    return Ex::error_in(Ex::pick_ctx(&self, &d), ExactError::DivisionByZero);
                }
            }
            _ => {}
        }
        self.binary(d, |ctx, a, b| {
            let mut conds = merge_conds(&a.conds, &b.conds);
            if record && !conds.contains(&b.num) {
                conds.push(b.num.clone());
            }
            Ok((
                Ex::mul_in(ctx, &a.num, &b.den)?,
                Ex::mul_in(ctx, &a.den, &b.num)?,
                conds,
            ))
        })
    }

    /// A constant.
    pub fn rational(q: Q) -> Ex {
        Ex {
            ctx: None,
            val: Ok(Frac {
                num: Poly::constant(q),
                den: Poly::one(),
                conds: Vec::new(),
            }),
        }
    }

    /// A polynomial value in a context (reduced to normal form).
    pub fn poly(ctx: &Rc<Ctx>, p: Poly) -> Ex {
        match ctx.reduce_owned(p) {
            Ok(num) => Ex {
                ctx: Some(ctx.clone()),
                val: Ok(Frac {
                    num,
                    den: Poly::one(),
                    conds: Vec::new(),
                }),
            },
            Err(e) => Ex::error_in(Some(ctx.clone()), e),
        }
    }

    /// The generator `v`.
    pub fn gen(ctx: &Rc<Ctx>, v: Var) -> Ex {
        Ex::poly(ctx, Poly::var(v))
    }

    /// An error value.
    pub fn error(e: ExactError) -> Ex {
        Ex {
            ctx: None,
            val: Err(Rc::new(e)),
        }
    }

    /// The value with its error, if it is one, replaced by `f` of it (a failure that turns out
    /// to have been for want of a larger field: [`Ctx::needing_field`]).
    pub fn map_error(self, f: impl FnOnce(ExactError) -> ExactError) -> Ex {
        match self.val {
            Err(e) => Ex {
                ctx: self.ctx,
                val: Err(Rc::new(f((*e).clone()))),
            },
            val => Ex { ctx: self.ctx, val },
        }
    }

    fn error_in(ctx: Option<Rc<Ctx>>, e: ExactError) -> Ex {
        Ex {
            ctx,
            val: Err(Rc::new(e)),
        }
    }

    /// The same value in another context that holds at least this value's generators (a
    /// [`Ctx::fork`] of its own).
    pub fn rehome(&self, ctx: &Rc<Ctx>) -> Ex {
        Ex {
            ctx: Some(ctx.clone()),
            val: self.val.clone(),
        }
    }

    /// The error this value carries, if any.
    pub fn err(&self) -> Option<&ExactError> {
        self.val.as_ref().err().map(|e| &**e)
    }

    /// The context, if the value has one.
    pub fn ctx(&self) -> Option<&Rc<Ctx>> {
        self.ctx.as_ref()
    }

    /// The numerator (normal form), if the value is not an error.
    pub fn num(&self) -> Option<&Poly> {
        self.val.as_ref().ok().map(|f| &f.num)
    }

    /// The denominator, if the value is not an error.
    pub fn den(&self) -> Option<&Poly> {
        self.val.as_ref().ok().map(|f| &f.den)
    }

    /// The side conditions `c ≠ 0` this value relies on.
    pub fn conds(&self) -> &[Poly] {
        match &self.val {
            Ok(f) => &f.conds,
            Err(_) => &[],
        }
    }

    /// Adds side conditions.
    pub fn with_conds(mut self, conds: &[Poly]) -> Ex {
        if let Ok(f) = &mut self.val {
            f.conds = merge_conds(&f.conds, conds);
        }
        self
    }

    /// The constant value, when the value is a rational number.
    pub fn as_rational(&self) -> Option<Q> {
        let f = self.val.as_ref().ok()?;
        let n = f.num.as_constant()?;
        let d = f.den.as_constant()?;
        n.div(&d)
    }

    fn pick_ctx(a: &Ex, b: &Ex) -> Option<Rc<Ctx>> {
        a.ctx.clone().or_else(|| b.ctx.clone())
    }

    fn same_ctx(a: &Ex, b: &Ex) -> bool {
        match (&a.ctx, &b.ctx) {
            (Some(x), Some(y)) => Rc::ptr_eq(x, y),
            _ => true,
        }
    }

    fn reduce_in(ctx: &Option<Rc<Ctx>>, p: Poly) -> XResult<Poly> {
        match ctx {
            Some(c) => c.reduce_owned(p),
            None => Ok(p),
        }
    }

    fn mul_in(ctx: &Option<Rc<Ctx>>, a: &Poly, b: &Poly) -> XResult<Poly> {
        match ctx {
            Some(c) => c.reduce_owned(c.product(a, b)?),
            None => Ok(a.mul(b)?),
        }
    }

    fn mul_owned_in(ctx: &Option<Rc<Ctx>>, a: Poly, b: Poly) -> XResult<Poly> {
        match ctx {
            Some(c) => c.reduce_owned(c.product_owned(a, b)?),
            None => Ok(a.mul_owned(b)?),
        }
    }

    /// Builds `num / den`, rationalising the denominator and cancelling what divides exactly.
    fn make(ctx: Option<Rc<Ctx>>, num: Poly, den: Poly, conds: Vec<Poly>) -> Ex {
        match Ex::normalize(&ctx, num, den) {
            Ok((num, den)) => Ex {
                ctx,
                val: Ok(Frac { num, den, conds }),
            },
            Err(e) => Ex::error_in(ctx, e),
        }
    }

    fn normalize(ctx: &Option<Rc<Ctx>>, mut num: Poly, mut den: Poly) -> XResult<(Poly, Poly)> {
        if den.is_zero() {
            return Err(ExactError::DivisionByZero);
        }
        if num.is_zero() {
            return Ok((Poly::zero(), Poly::one()));
        }
        if let Some(c) = ctx.as_ref().filter(|c| c.has_rewrites()) {
            // A value computed before a radical was retired may still mention it.
            num = c.reduce_owned(num)?;
            den = c.reduce_owned(den)?;
            if den.is_zero() {
                return Err(ExactError::DivisionByZero);
            }
            if num.is_zero() {
                return Ok((Poly::zero(), Poly::one()));
            }
        }
        if let Some(c) = ctx {
            // Multiply by conjugates until the denominator has no eliminated generator.
            let mut guard = 0;
            loop {
                guard += 1;
                if guard > 64 {
                    return Err(ExactError::DenominatorNotRationalised);
                }
                // The last such generator.
                let mut elim = None;
                den.any_var(|v| {
                    if c.gen(v).is_some_and(|g| g.rel.is_some()) {
                        elim = Some(v);
                    }
                    false
                });
                let Some(beta) = elim else { break };
                let Some(b) = c.gen(beta).and_then(|g| g.rel) else {
                    break;
                };
                if c.gen(beta)
                    .is_some_and(|g| matches!(g.kind, GenKind::Cyclo { .. }))
                {
                    // The cyclotomic generator has a relation of higher degree: a denominator
                    // in the field alone is inverted there.
                    if !c.is_numeric(&den) {
                        return Err(ExactError::CyclotomicDenominatorWithSymbols);
                    }
                    let inv = c.inv_numeric(&den)?;
                    num = c.mul(&num, &inv)?;
                    den = Poly::one();
                    break;
                }
                let parts = den.split_var(beta);
                let u = parts.first().cloned().unwrap_or_default();
                let v = parts.get(1).cloned().unwrap_or_default();
                let conj = u.sub(&v.mul(&Poly::var(beta))?);
                let nd = c.reduce(&u.mul(&u)?.sub(&b.mul(&v.mul(&v)?)?))?;
                if nd.is_zero() {
                    let is_sign = c.gen(beta).is_some_and(|g| g.kind == GenKind::Sign);
                    return Err(if is_sign {
                        ExactError::SignDependentDenominator
                    } else {
                        ExactError::DivisionByZero
                    });
                }
                num = c.mul(&num, &conj)?;
                den = nd;
            }
        }
        if let Some(c) = ctx
            .as_ref()
            .filter(|c| c.has_fixed(&den) && c.is_numeric(&den))
        {
            // A denominator in the fixed base angle (which has no inverse in the ring) stays,
            // proved nonzero and made positive, so that the sign of the value is its
            // numerator's.
            if c.numeric_is_zero(&den)? {
                return Err(ExactError::DivisionByZero);
            }
            if c.sign(&den)? < 0 {
                num = num.neg();
                den = den.neg();
            }
        }
        if let Some(k) = den.as_constant() {
            if k.is_one() {
                return Ok((num, den));
            }
            let inv = k.inv().ok_or(ExactError::DivisionByZero)?;
            return Ok((num.scale(&inv), Poly::one()));
        }
        if let Some(q) = num.div_exact(&den) {
            return Ok((Ex::reduce_in(ctx, q)?, Poly::one()));
        }
        // Make the denominator's leading coefficient one.
        if let Some(lc) = den.leading().map(|t| t.coeff.clone()) {
            if let Some(inv) = lc.inv() {
                num = num.scale(&inv);
                den = den.scale(&inv);
            }
        }
        Ok((num, den))
    }

    fn binary(
        self,
        o: Ex,
        f: impl FnOnce(&Option<Rc<Ctx>>, Frac, Frac) -> XResult<(Poly, Poly, Vec<Poly>)>,
    ) -> Ex {
        let ctx = Ex::pick_ctx(&self, &o);
        if !Ex::same_ctx(&self, &o) {
            return Ex::error_in(ctx, ExactError::Internal(InternalError::DifferentContexts));
        }
        match (self.val, o.val) {
            (Err(e), _) | (_, Err(e)) => Ex { ctx, val: Err(e) },
            (Ok(a), Ok(b)) => match f(&ctx, a, b) {
                Ok((n, d, conds)) => Ex::make(ctx, n, d, conds),
                Err(e) => Ex::error_in(ctx, e),
            },
        }
    }

    /// Whether the value is identically zero for every choice of unknown signs, with the
    /// sign assignments under which it is zero when that depends on them.
    pub fn zero_decision(&self) -> XResult<ZeroDecision> {
        let f = self.val.as_ref().map_err(|e| (**e).clone())?;
        if f.num.is_zero() {
            return Ok(ZeroDecision::Zero);
        }
        let Some(ctx) = &self.ctx else {
            return Ok(ZeroDecision::NonZero);
        };
        if ctx.has_fixed(&f.num) && ctx.signs_in(&f.num).is_empty() {
            // The cosine and sine of a fixed base angle: nonzero only by their zero test.
            return Ok(if ctx.fixed_is_zero(&f.num)? {
                ZeroDecision::Zero
            } else {
                ZeroDecision::NonZero
            });
        }
        let signs = ctx.signs_in(&f.num);
        if signs.is_empty() {
            return Ok(ZeroDecision::NonZero);
        }
        if signs.len() > 12 {
            return Err(ExactError::TooManySigns);
        }
        let mut zero_for = Vec::new();
        let mut nonzero_for = Vec::new();
        for mask in 0..(1u32 << signs.len()) {
            let assignment: Vec<(Var, i64)> = signs
                .iter()
                .enumerate()
                .map(|(i, v)| (*v, if mask >> i & 1 == 1 { -1 } else { 1 }))
                .collect();
            let p = ctx.assign_signs(&f.num, &assignment)?;
            if p.is_zero() || (ctx.has_fixed(&p) && ctx.fixed_is_zero(&p)?) {
                zero_for.push(assignment);
            } else {
                nonzero_for.push(assignment);
            }
        }
        Ok(if nonzero_for.is_empty() {
            ZeroDecision::Zero
        } else if zero_for.is_empty() {
            ZeroDecision::NonZero
        } else {
            ZeroDecision::SignDependent {
                zero_for,
                nonzero_for,
            }
        })
    }

    /// Whether the value is a number (no free symbols, signs or symbolic radicals).
    pub fn is_numeric(&self) -> bool {
        match (&self.val, &self.ctx) {
            (Ok(f), Some(c)) => c.is_numeric(&f.num) && c.is_numeric(&f.den),
            (Ok(f), None) => f.num.as_constant().is_some() && f.den.as_constant().is_some(),
            _ => false,
        }
    }

    /// For a number in the fixed base angle whose zero test is undecided, that error.
    fn undecided_zero(&self) -> Option<ExactError> {
        let f = self.val.as_ref().ok()?;
        let c = self.ctx.as_ref()?;
        if !c.has_fixed(&f.num) || !self.is_numeric() {
            return None;
        }
        c.numeric_is_zero(&f.num).err()
    }

    /// The sign of a number.
    pub fn sign(&self) -> XResult<i32> {
        let f = self.val.as_ref().map_err(|e| (**e).clone())?;
        // A real number in π and the numbers of the tower (a value at a point in degrees):
        // the signs of numerator and denominator, each exact (see `Ctx::sign_pi`).
        if let Some(c) = &self.ctx {
            if !self.is_numeric() && c.is_pi_numeric(&f.num) && c.is_pi_numeric(&f.den) {
                let n = c.sign_pi(&f.num)?;
                if n == 0 {
                    return Ok(0);
                }
                return Ok(n * c.sign_pi(&f.den)?);
            }
        }
        if !self.is_numeric() {
            return Err(ExactError::SymbolicSignUndecided);
        }
        let n = match &self.ctx {
            Some(c) => c.sign(&f.num)?,
            None => f.num.as_constant().map_or(0, |q| q.signum()),
        };
        // Numeric denominators are one, or positive (in the fixed base angle).
        Ok(n)
    }

    /// Substitutes polynomials for generators (the images must be in the same context) and
    /// renormalises.
    pub fn substitute(&self, img: &dyn Fn(Var) -> Option<Poly>) -> Ex {
        let f = match &self.val {
            Ok(f) => f,
            Err(_) => return self.clone(),
        };
        let run = || -> XResult<(Poly, Poly)> {
            if let Some(c) = &self.ctx {
                // Each term becomes a product of powers of the images.
                c.charge(16 * (f.num.len() + f.den.len()) as u64)?;
            }
            let n = Ex::reduce_in(&self.ctx, f.num.substitute(img)?)?;
            let d = Ex::reduce_in(&self.ctx, f.den.substitute(img)?)?;
            Ok((n, d))
        };
        match run() {
            Ok((n, d)) => {
                if d.is_zero() {
                    return Ex::error_in(self.ctx.clone(), ExactError::DivisionByZero);
                }
                Ex::make(self.ctx.clone(), n, d, f.conds.clone())
            }
            Err(e) => Ex::error_in(self.ctx.clone(), e),
        }
    }

    /// The value in radical or symbolic form, as a reader would write it.
    pub fn display(&self) -> String {
        let f = match &self.val {
            Ok(f) => f,
            Err(e) => return format!("error: {e}"),
        };
        let show = |p: &Poly| match &self.ctx {
            Some(c) => c.display(p),
            None => format!("{}", p.as_constant().unwrap_or(Q::ZERO)),
        };
        if let Some(shown) = self.display_as_root() {
            return shown;
        }
        if f.den.as_constant().is_some() {
            // A common denominator pulled out of the coefficients: (√6 + √2)/4.
            return match &self.ctx {
                Some(c) => c.display_over_denominator(&f.num),
                None => show(&f.num),
            };
        }
        let wrap = |s: String, p: &Poly| if p.len() > 1 { format!("({s})") } else { s };
        format!(
            "{}/{}",
            wrap(show(&f.num), &f.num),
            wrap(show(&f.den), &f.den)
        )
    }

    /// The minimal polynomial over ℚ of a number of a statement's cyclotomic field (see
    /// [`Ctx::minimal_polynomial`]); `None` for anything else.
    pub fn minimal_polynomial(&self) -> Option<String> {
        let f = self.val.as_ref().ok()?;
        let c = self.ctx.as_ref()?;
        let k = f.den.as_constant()?.inv()?;
        c.minimal_polynomial(&f.num.scale(&k))
    }

    /// The degree over ℚ of a number that is one cosine or sine of a multiple of a fixed
    /// base angle (whose field is too large for a minimal polynomial); see
    /// [`Ctx::fixed_value_degree`].
    pub fn algebraic_degree(&self) -> Option<u64> {
        let f = self.val.as_ref().ok()?;
        let c = self.ctx.as_ref()?;
        let k = f.den.as_constant()?.inv()?;
        c.fixed_value_degree(&f.num.scale(&k))
    }

    /// A number whose square needs fewer radicals is shown as the root of its square:
    /// `√(2 - √2)/2` rather than `(√2 √(2 + √2) - √(2 + √2))/2`.
    fn display_as_root(&self) -> Option<String> {
        let f = self.val.as_ref().ok()?;
        let c = self.ctx.as_ref()?;
        if f.num.len() < 2 || !self.is_numeric() {
            return None;
        }
        let sq = c.mul(&f.num, &f.num).ok()?;
        // Only nested radicals (radicands that are not rational) count as simplified away.
        let nested = |p: &Poly| {
            p.vars()
                .into_iter()
                .filter(|v| {
                    c.gen(*v)
                        .and_then(|g| g.rel)
                        .is_some_and(|r| r.as_constant().is_none())
                })
                .count()
        };
        if nested(&sq) >= nested(&f.num) || sq.len() > 3 {
            return None;
        }
        let sign = c.sign(&f.num).ok()?;
        let (a, y) = c.split_square_content(&sq).ok()?;
        let inner = c.display(&y);
        let root = if y.len() > 1 {
            format!("√({inner})")
        } else {
            format!("√{inner}")
        };
        let (n, d) = (a.numer(), a.denom());
        let mut out = if sign < 0 {
            "-".to_string()
        } else {
            String::new()
        };
        if n != num_bigint::BigInt::from(1) {
            out.push_str(&format!("{n} "));
        }
        out.push_str(&root);
        if d != num_bigint::BigInt::from(1) {
            out.push_str(&format!("/{d}"));
        }
        Some(out)
    }

    /// The square root: principal for numbers, `±` (a new sign generator) for symbolic perfect
    /// squares, and a new non-negative radical otherwise.
    fn sqrt_ex(self) -> Ex {
        let ctx = self.ctx.clone();
        let f = match self.val {
            Ok(f) => f,
            Err(e) => return Ex { ctx, val: Err(e) },
        };
        let run = || -> XResult<Ex> {
            let Some(c) = &ctx else {
                // A rational constant.
                let q = f.num.as_constant().unwrap_or(Q::ZERO);
                if q.signum() < 0 {
                    return Err(ExactError::NegativeSqrt(q.to_string()));
                }
                if let Some(r) = q.sqrt_exact() {
                    return Ok(Ex::rational(r));
                }
                let local = current_ctx();
                let r = local.sqrt_numeric(&f.num)?;
                return Ok(Ex {
                    ctx: Some(local),
                    val: Ok(Frac {
                        num: r,
                        den: Poly::one(),
                        conds: f.conds.clone(),
                    }),
                });
            };
            // √(n/d) = √(n d) / d up to the sign of d.
            let (radicand, den) = if f.den.as_constant().is_some() {
                (f.num.clone(), None)
            } else {
                (c.mul(&f.num, &f.den)?, Some(f.den.clone()))
            };
            let (root, exact) = if c.is_numeric(&radicand) {
                (c.sqrt_numeric(&radicand)?, true)
            } else {
                c.sqrt_symbolic(&radicand)?
            };
            // √(n/d) = |r| / |d| = sign(r) sign(d) r / d for the root r of n d.
            let mut root = root;
            if !exact {
                let s = c.sign_poly(&root)?;
                root = c.mul(&root, &s)?;
            }
            if let Some(d) = &den {
                let s = c.sign_poly(d)?;
                root = c.mul(&root, &s)?;
            }
            let out = Ex::make(
                ctx.clone(),
                root,
                den.unwrap_or_else(Poly::one),
                f.conds.clone(),
            );
            Ok(out)
        };
        match run() {
            Ok(x) => x,
            Err(e) => Ex::error_in(ctx, e),
        }
    }
}

thread_local! {
    static CURRENT: std::cell::RefCell<Vec<Rc<Ctx>>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Runs `f` with `ctx` as the context that constants adopt when an operation (a square root
/// of a rational that is not a square) needs one.
pub fn with_ctx<R>(ctx: &Rc<Ctx>, f: impl FnOnce() -> R) -> R {
    CURRENT.with(|c| c.borrow_mut().push(ctx.clone()));
    let r = f();
    CURRENT.with(|c| c.borrow_mut().pop());
    r
}

/// Runs `f` in a fresh context of its own: the radicals that the constants inside `f` adjoin
/// (`√2`, `√3`, …) go into that context and are gone when `f` returns, so a long-lived caller
/// never fills the thread's default context. Values built inside must not be mixed with values
/// from another context (the result would be an error value); convert them to what outlives
/// `f` (`f64`, text, a verdict) before returning.
///
/// ```
/// use quatlab::exact::ex::{with_fresh_ctx, Ex};
/// use quatlab::scalar::Scalar;
///
/// // Twenty distinct radicals, more than one context holds, each in a call of its own.
/// for n in [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71] {
///     let squared = with_fresh_ctx(|| {
///         let r = Ex::from_int(n).sqrt();
///         (r.clone() * r).as_rational()
///     });
///     assert_eq!(squared, Some(quatlab::exact::coeff::Q::int(n)));
/// }
/// ```
pub fn with_fresh_ctx<R>(f: impl FnOnce() -> R) -> R {
    with_ctx(&Rc::new(Ctx::new()), f)
}

/// The thread's default context: the one constants adopt outside [`with_ctx`].
pub fn default_ctx() -> Rc<Ctx> {
    DEFAULT.with(|d| d.borrow().clone())
}

/// Replaces the thread's default context with an empty one. The default context collects the
/// numeric radicals of every constant built outside [`with_ctx`] on this thread, and one
/// context holds a limited number of them (16): a long-lived caller that builds constants
/// outside `with_ctx` calls this between independent computations (or uses
/// [`with_fresh_ctx`]). Values built before the reset keep their context and stay valid among
/// themselves; combining one with a value built after it gives an error value, never a wrong
/// number.
pub fn reset_default_ctx() {
    DEFAULT.with(|d| *d.borrow_mut() = Rc::new(Ctx::new()));
}

/// The innermost context set by [`with_ctx`], or the thread's default context.
fn current_ctx() -> Rc<Ctx> {
    CURRENT
        .with(|c| c.borrow().last().cloned())
        .unwrap_or_else(default_ctx)
}

thread_local! {
    /// The context of numbers built without an explicit one, so that they share one tower.
    static DEFAULT: std::cell::RefCell<Rc<Ctx>> = std::cell::RefCell::new(Rc::new(Ctx::new()));
}

/// Whether a value is zero.
#[derive(Clone, Debug, PartialEq)]
pub enum ZeroDecision {
    /// Identically zero.
    Zero,
    /// Not identically zero.
    NonZero,
    /// Zero for some choices of the unknown signs and not for others.
    SignDependent {
        /// The sign assignments under which it is zero.
        zero_for: Vec<Vec<(Var, i64)>>,
        /// The sign assignments under which it is not.
        nonzero_for: Vec<Vec<(Var, i64)>>,
    },
}

impl fmt::Debug for Ex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.display())
    }
}

impl Ex {
    /// Whether `self` and `other` are, as they stand, one fraction of normal forms of one
    /// context (neither an error): then their difference is exactly zero, and comparing them
    /// needs no subtraction.
    pub fn same_as(&self, other: &Ex) -> bool {
        let one_ctx = match (&self.ctx, &other.ctx) {
            (Some(a), Some(b)) => Rc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        one_ctx
            && matches!((&self.val, &other.val), (Ok(a), Ok(b)) if a.num == b.num && a.den == b.den)
    }
}

impl PartialEq for Ex {
    fn eq(&self, other: &Self) -> bool {
        match (&self.val, &other.val) {
            (Ok(a), Ok(b)) => a.num == b.num && a.den == b.den,
            _ => false,
        }
    }
}

impl Add for Ex {
    type Output = Ex;
    /// `a/b + c/d = (a d + c b) / (b d)`, or `(a + c)/b` when `b = d`.
    fn add(self, o: Ex) -> Ex {
        self.binary(o, |ctx, a, b| {
            let conds = merge_conds(&a.conds, &b.conds);
            if a.den == b.den {
                return Ok((a.num.try_add(&b.num)?, a.den, conds));
            }
            let n = Ex::mul_in(ctx, &a.num, &b.den)?.try_add(&Ex::mul_in(ctx, &b.num, &a.den)?)?;
            Ok((n, Ex::mul_in(ctx, &a.den, &b.den)?, conds))
        })
    }
}

impl Sub for Ex {
    type Output = Ex;
    fn sub(self, o: Ex) -> Ex {
        self + (-o)
    }
}

impl Neg for Ex {
    type Output = Ex;
    fn neg(self) -> Ex {
        match self.val {
            Ok(f) => Ex {
                ctx: self.ctx,
                val: Ok(Frac {
                    num: f.num.negated(),
                    den: f.den,
                    conds: f.conds,
                }),
            },
            Err(e) => Ex {
                ctx: self.ctx,
                val: Err(e),
            },
        }
    }
}

impl Mul for Ex {
    type Output = Ex;
    /// `(a/b)(c/d) = (a c)/(b d)`.
    fn mul(self, o: Ex) -> Ex {
        self.binary(o, |ctx, a, b| {
            let conds = merge_conds(&a.conds, &b.conds);
            Ok((
                Ex::mul_owned_in(ctx, a.num, b.num)?,
                Ex::mul_owned_in(ctx, a.den, b.den)?,
                conds,
            ))
        })
    }
}

impl Ex {
    /// `Σ ± aᵢ bᵢ` with the products summed before the sum is reduced once, where every value
    /// is a polynomial (denominator one) of one context and none is an error: the reduction
    /// modulo the relations is linear, so this is the value the products and sums give one by
    /// one. The terms back where that does not apply.
    fn fused_sum_of_products(terms: Vec<(bool, Ex, Ex)>) -> Result<Ex, Vec<(bool, Ex, Ex)>> {
        // The one context of the values, if they are all polynomials of one context.
        let common = |terms: &[(bool, Ex, Ex)]| -> Option<Option<Rc<Ctx>>> {
            let mut ctx: Option<Rc<Ctx>> = None;
            for x in terms.iter().flat_map(|(_, a, b)| [a, b]) {
                match (&ctx, &x.ctx) {
                    (Some(c), Some(d)) if !Rc::ptr_eq(c, d) => return None,
                    (None, Some(d)) => ctx = Some(d.clone()),
                    _ => {}
                }
                let f = x.val.as_ref().ok()?;
                if !f.den.as_constant().is_some_and(|k| k.is_one()) {
                    return None;
                }
            }
            Some(ctx)
        };
        let Some(ctx) = common(&terms) else {
            return Err(terms);
        };
        let mut acc = Poly::zero();
        let mut conds: Vec<Poly> = Vec::new();
        for (minus, a, b) in terms {
            let (Ok(fa), Ok(fb)) = (a.val, b.val) else {
                continue;
            };
            conds = merge_conds(&merge_conds(&conds, &fa.conds), &fb.conds);
            // The product is not reduced: the sum is, once.
            let p = match &ctx {
                Some(c) => c.product_owned(fa.num, fb.num),
                None => fa.num.mul_owned(fb.num).map_err(ExactError::from),
            };
            let next = |p: Poly| {
                if minus {
                    acc.try_sub(&p)
                } else {
                    acc.try_add(&p)
                }
            };
            match p.and_then(|p| Ok(next(p)?)) {
                Ok(p) => acc = p,
                Err(e) => return Ok(Ex::error_in(ctx, e)),
            }
        }
        Ok(match Ex::reduce_in(&ctx, acc) {
            Ok(num) => Ex::make(ctx, num, Poly::one(), conds),
            Err(e) => Ex::error_in(ctx, e),
        })
    }
}

impl Scalar for Ex {
    fn sum_of_products(terms: Vec<(bool, Ex, Ex)>) -> Ex {
        Ex::fused_sum_of_products(terms).unwrap_or_else(crate::scalar::sum_of_products_in_order)
    }
    fn zero() -> Self {
        Ex::rational(Q::ZERO)
    }
    fn one() -> Self {
        Ex::rational(Q::ONE)
    }
    fn from_int(n: i64) -> Self {
        Ex::rational(Q::int(n))
    }
    fn from_ratio(num: i64, den: i64) -> Self {
        if den == 0 {
            return Ex::error(ExactError::DivisionByZero);
        }
        Ex::rational(Q::ratio(num, den))
    }
    fn from_rational(q: &BigRational) -> Self {
        Ex::rational(Q::from_big(q.clone()))
    }
    /// `(a/b) / (c/d) = (a d)/(b c)`, recording `c ≠ 0` unless `c` is a nonzero number.
    fn div(self, d: Self) -> Self {
        let record = d.zero_status().is_none();
        self.div_recording(d, record)
    }
    fn sqrt(self) -> Self {
        self.sqrt_ex()
    }
    fn zero_status(&self) -> Option<bool> {
        let f = self.val.as_ref().ok()?;
        if f.num.is_zero() {
            return Some(true);
        }
        if self.is_numeric() {
            // A number in the fixed base angle: its zero test (`None` when undecided).
            if let Some(c) = self.ctx.as_ref().filter(|c| c.has_fixed(&f.num)) {
                return c.numeric_is_zero(&f.num).ok();
            }
            return Some(false);
        }
        None
    }
    fn size_bits(&self) -> f64 {
        let Ok(f) = &self.val else {
            return 0.0;
        };
        if !self.is_numeric() {
            return 0.0;
        }
        // Each coefficient of the numerator and the denominator, numerator and denominator
        // bits together; a sum of terms adds at most the bits of their number.
        let bits = |p: &Poly| -> f64 {
            let widest = p
                .coeffs()
                .iter()
                .map(|c| {
                    let b = c.to_big();
                    (b.numer().bits() + b.denom().bits()) as f64
                })
                .fold(0.0, f64::max);
            widest + (p.len().max(1) as f64).log2()
        };
        bits(&f.num) + bits(&f.den)
    }
    fn compare(&self, other: &Self) -> Option<Ordering> {
        let d = self.clone() - other.clone();
        if !d.is_numeric() {
            return None;
        }
        match d.sign().ok()? {
            s if s < 0 => Some(Ordering::Less),
            0 => Some(Ordering::Equal),
            _ => Some(Ordering::Greater),
        }
    }
    fn to_f64(&self) -> f64 {
        let Ok(f) = &self.val else { return f64::NAN };
        if !self.is_numeric() {
            return f64::NAN;
        }
        match &self.ctx {
            Some(c) if f.den.as_constant().is_none() => c.to_f64_ratio(&f.num, &f.den),
            Some(c) => c.to_f64(&f.num),
            None => f
                .num
                .as_constant()
                .map_or(f64::NAN, |q| super::float::rational_to_f64(&q.to_big())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PRIMES: [i64; 24] = [
        2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89,
    ];

    #[test]
    fn a_sum_of_products_reduced_once_is_the_sum_formed_product_by_product() {
        let ctx = Rc::new(Ctx::new());
        let (c, s) = ctx.angle_base("θ", 1).unwrap();
        let x = Ex::poly(&ctx, Poly::var(ctx.free("x").unwrap()));
        let (c, s) = (Ex::gen(&ctx, c), Ex::gen(&ctx, s));
        let r2 = with_ctx(&ctx, || Ex::from_int(2).sqrt());
        let terms = vec![
            (false, c.clone(), c.clone() * x.clone()),
            (true, s.clone(), -s.clone()),
            (true, r2.clone(), r2.clone() * c.clone()),
            (false, x.clone() + Ex::from_int(3), s.clone()),
        ];
        let fused = Ex::sum_of_products(terms.clone());
        assert!(Ex::fused_sum_of_products(terms.clone()).is_ok());
        let in_order = crate::scalar::sum_of_products_in_order(terms);
        assert_eq!(fused.val, in_order.val);
        // c² x + s² - 2c + (x + 3) s, with s² = 1 - c²: the relation was used.
        let expected = c.clone() * c.clone() * x.clone() + Ex::from_int(1)
            - c.clone() * c.clone()
            - Ex::from_int(2) * c
            + (x + Ex::from_int(3)) * s;
        assert_eq!(fused.val, expected.val);
    }

    #[test]
    fn a_sum_of_products_with_a_fraction_is_formed_product_by_product() {
        let ctx = Rc::new(Ctx::new());
        let x = Ex::poly(&ctx, Poly::var(ctx.free("x").unwrap()));
        let inv = Ex::from_int(1).div(x.clone());
        let terms = vec![(false, inv.clone(), x.clone()), (false, x.clone(), x)];
        assert!(Ex::fused_sum_of_products(terms.clone()).is_err());
        let sum = Ex::sum_of_products(terms.clone());
        assert_eq!(sum.val, crate::scalar::sum_of_products_in_order(terms).val);
    }

    /// `√p · √p` built from constants, so in the current (here: default) context.
    fn root_squared(p: i64) -> Ex {
        let r = Ex::from_int(p).sqrt();
        r.clone() * r
    }

    #[test]
    fn the_default_context_fills_up_without_a_reset() {
        // A thread of its own, so that its default context is new.
        let errors = std::thread::spawn(|| {
            PRIMES
                .iter()
                .map(|&p| root_squared(p).err().map(|e| e.to_string()))
                .collect::<Vec<_>>()
        })
        .join()
        .unwrap_or_default();
        assert_eq!(errors.len(), PRIMES.len());
        // The first radicals fit; the context holds only so many independent ones (the
        // numeric-radical limit, or the square-root search before it), so the last fail.
        assert!(errors[..8].iter().all(Option::is_none), "{errors:?}");
        assert!(errors[PRIMES.len() - 1].is_some(), "{errors:?}");
    }

    #[test]
    fn many_radicals_across_calls_with_a_reset_or_a_fresh_context() {
        std::thread::spawn(|| {
            for round in 0..3 {
                for &p in &PRIMES {
                    reset_default_ctx();
                    let x = root_squared(p);
                    assert_eq!(x.as_rational(), Some(Q::int(p)), "round {round}: {x:?}");
                    let y = with_fresh_ctx(|| root_squared(p).as_rational());
                    assert_eq!(y, Some(Q::int(p)));
                }
            }
            // Values from before a reset keep their context; mixing them with later ones is
            // an error value, not a number read in the wrong tower.
            reset_default_ctx();
            let old = Ex::from_int(2).sqrt();
            reset_default_ctx();
            let new = Ex::from_int(3).sqrt();
            assert!((old.clone() * old.clone()).as_rational() == Some(Q::int(2)));
            assert!((old * new).err().is_some());
        })
        .join()
        .expect("the radicals fit when the context is reset");
    }

    #[test]
    fn fractions_and_side_conditions() {
        let ctx = Rc::new(Ctx::new());
        let w = Ex::gen(&ctx, ctx.free("q_w").unwrap());
        let z = Ex::gen(&ctx, ctx.free("q_z").unwrap());
        let four = Ex::from_int(4);
        let m = four.clone() * w.clone() * z.clone();
        let q = m.div(four * w.clone());
        assert_eq!(q, z);
        assert_eq!(q.conds().len(), 1);
        let bad = z.clone().div(w.clone() - w.clone());
        assert_eq!(bad.err(), Some(&ExactError::DivisionByZero));
        let half = Ex::from_int(1).div(Ex::from_int(2));
        assert!(half.conds().is_empty());
        assert_eq!(half.as_rational(), Some(Q::ratio(1, 2)));
    }

    #[test]
    fn sign_ambiguous_roots() {
        let ctx = Rc::new(Ctx::new());
        let w = Ex::gen(&ctx, ctx.free("q_w").unwrap());
        let r = (Ex::from_int(4) * w.clone() * w.clone()).sqrt();
        let d = r.clone() - Ex::from_int(2) * w.clone();
        assert!(matches!(
            d.zero_decision().unwrap(),
            ZeroDecision::SignDependent { .. }
        ));
        let sq = r.clone() * r - Ex::from_int(4) * w.clone() * w;
        assert_eq!(sq.zero_decision().unwrap(), ZeroDecision::Zero);
    }

    #[test]
    fn numeric_radicals_rationalise() {
        let two = Ex::from_int(2).sqrt();
        let ctx = two.ctx().cloned().unwrap();
        let inv = Ex::from_int(1).div(two.clone());
        assert_eq!(inv.clone() * Ex::from_int(2), two);
        assert_eq!(inv.display(), "√2/2");
        let three = Ex::poly(&ctx, Poly::int(3)).sqrt();
        let six = Ex::poly(&ctx, Poly::int(6)).sqrt();
        let x = (six + two).div(Ex::from_int(4));
        assert_eq!(x.display(), "(√6 + √2)/4");
        assert_eq!(three.to_f64(), 3f64.sqrt());
    }
}
