//! A structured target over the exact engine: the input is decoded (with `arbitrary`) into a
//! small program of operations on a stack of exact values in one fresh context, which holds
//! a few free symbols, optionally a unit constraint, and the cosine and sine bases of two
//! angles. After every operation the invariants that must hold are asserted:
//!
//! - nothing panics; failures (limits, division by zero) travel inside the values;
//! - `a - a`, `(a + b) - b - a`, `a b - b a`, `a (b + c) - a b - a c` and, for a nonzero `b`,
//!   `(a / b) b - a` are exactly zero;
//! - `(√x)² = x` whenever `√x` is not an error; for a number, `√x` is non-negative, zero only
//!   for zero, and an error for a negative `x`; `√` of a rational square is that rational;
//! - the sign of a number is -1, 0 or 1, 0 exactly when its normal form is zero, and agrees
//!   with `to_f64`; `compare` agrees with the signs of differences and with `to_f64`;
//! - `to_f64` of a number is correctly rounded: the exact value lies within half an ulp of
//!   the returned float on either side (decided by the engine's own exact comparisons), and
//!   for `n/d` with `|n|, |d| ≤ 2⁵³` it equals the IEEE quotient `n as f64 / d as f64`;
//! - exact `cos`/`sin` of special angles satisfy `cos² + sin² = 1` and match `f64::cos`;
//! - `display` never panics and is never empty.

#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use num_bigint::BigInt;
use num_rational::BigRational;
use quatlab::exact::coeff::Q;
use quatlab::exact::ctx::{Ctx, ExactError};
use quatlab::exact::ex::{with_ctx, Ex, ZeroDecision};
use quatlab::exact::trig::cos_sin_degrees;
use quatlab::scalar::Scalar;
use std::cmp::Ordering;
use std::rc::Rc;

/// The most values on the stack and the most operations run.
const MAX_STACK: usize = 16;
const MAX_OPS: usize = 40;

#[derive(Arbitrary, Debug)]
struct Program {
    /// Impose `u_x² + u_y² + u_z² = 1`.
    unit: bool,
    /// The base denominator of the angle θ (1 to 4).
    theta_den: u8,
    ops: Vec<Op>,
}

#[derive(Arbitrary, Debug)]
enum Op {
    /// `n / (d + 1)`.
    Small(i8, u8),
    /// `n / d` (skipped when `d = 0`).
    Ratio(i64, i64),
    /// `±(m · 2^(8 e)) / (d + 1)`: a rational beyond the inline form.
    Big(i64, u8, u16),
    /// A free symbol (`x`, `y`, `z`, `u_x`, `u_y`, `u_z`).
    Sym(u8),
    /// An angle base generator: `cos θ/d`, `sin θ/d`, `cos φ` or `sin φ`.
    Angle(u8),
    /// Exact `cos` and `sin` of `(3 k / 2^m)°`, for m = 0…6, or m = 9 with k odd.
    Trig(i16, u8),
    Add(u8, u8),
    Sub(u8, u8),
    Mul(u8, u8),
    Div(u8, u8),
    Neg(u8),
    Sqrt(u8),
    /// `a^(e % 6)` by repeated multiplication.
    Pow(u8, u8),
    /// Distributivity and comparison laws on three values.
    Laws(u8, u8, u8),
    /// Drops a value.
    Pop(u8),
}

struct Machine {
    ctx: Rc<Ctx>,
    syms: Vec<Ex>,
    angles: Vec<Ex>,
    stack: Vec<Ex>,
}

fn pick(stack: &[Ex], i: u8) -> Option<Ex> {
    if stack.is_empty() {
        None
    } else {
        stack.get(i as usize % stack.len()).cloned()
    }
}

fn ok(x: &Ex) -> bool {
    x.err().is_none()
}

/// `x` is exactly zero (when it is not an error).
fn assert_zero(x: &Ex, what: &str) {
    if ok(x) {
        assert_eq!(x.zero_status(), Some(true), "{what}: {}", x.display());
        assert_eq!(x.zero_decision(), Ok(ZeroDecision::Zero), "{what}");
    }
}

fn rat(n: i64, d: i64) -> Ex {
    Ex::rational(Q::ratio(n, d))
}

fn big(r: BigRational) -> Ex {
    Ex::from_rational(&r)
}

/// The exact rational value of a finite float.
fn float_rational(f: f64) -> Option<BigRational> {
    BigRational::from_float(f)
}

/// Invariants of one value on its own.
fn check_value(a: &Ex) {
    let shown = a.display();
    assert!(!shown.is_empty());
    if !ok(a) {
        return;
    }
    assert_zero(&(a.clone() - a.clone()), "a - a");
    let _ = a.zero_decision();
    if !a.is_numeric() {
        assert!(a.to_f64().is_nan(), "a symbolic value has no f64 value");
        return;
    }
    let is_zero = a.num().is_some_and(|n| n.is_zero());
    assert_eq!(a.zero_status(), Some(is_zero), "{shown}");
    let f = a.to_f64();
    match a.sign() {
        Ok(s) => {
            assert!((-1..=1).contains(&s), "sign {s}");
            assert_eq!(s == 0, is_zero, "sign {s} of {shown}");
            assert!(!f.is_nan(), "to_f64 of {shown} is NaN");
            match s {
                1 => assert!(f >= 0.0, "{shown} > 0 but to_f64 = {f}"),
                -1 => assert!(f <= 0.0, "{shown} < 0 but to_f64 = {f}"),
                _ => assert_eq!(f, 0.0, "{shown} = 0 but to_f64 = {f}"),
            }
            assert_eq!(
                a.compare(&Ex::zero()),
                Some(s.cmp(&0)),
                "compare with zero of {shown}"
            );
        }
        // A sign the interval refinement cannot decide is an error, never a wrong answer;
        // such a number has no reliable f64 either.
        Err(_) => return,
    }
    if let Some(q) = a.as_rational() {
        let r = q.to_big();
        if let (Ok(n), Ok(d)) = (i64::try_from(q.numer()), i64::try_from(q.denom())) {
            const EXACT: i64 = 1 << 53;
            if n.abs() <= EXACT && d <= EXACT {
                assert_eq!(f, n as f64 / d as f64, "to_f64({n}/{d})");
            }
        }
        assert_eq!(
            f,
            quatlab::exact::rational_to_f64(&r),
            "Ex::to_f64 and rational_to_f64 agree"
        );
    }
    correctly_rounded(a, f, &shown);
}

/// The exact value of `a` lies within half an ulp of `f` on both sides.
fn correctly_rounded(a: &Ex, f: f64, shown: &str) {
    if !f.is_finite() {
        // Beyond f64::MAX the nearest float is infinite (or MAX when just above).
        if let Some(o) = a.compare(&big(float_rational(f64::MAX).unwrap())) {
            if f > 0.0 {
                assert_eq!(o, Ordering::Greater, "{shown} rounds to {f}");
            }
        }
        if let Some(o) = a.compare(&big(float_rational(-f64::MAX).unwrap())) {
            if f < 0.0 {
                assert_eq!(o, Ordering::Less, "{shown} rounds to {f}");
            }
        }
        return;
    }
    let (Some(x), Some(up), Some(down)) = (
        float_rational(f),
        float_rational(f.next_up()),
        float_rational(f.next_down()),
    ) else {
        return;
    };
    let two = BigRational::from_integer(BigInt::from(2));
    let hi = (&x + &up) / &two;
    let lo = (&x + &down) / &two;
    if let Some(o) = a.compare(&big(hi)) {
        assert_ne!(
            o,
            Ordering::Greater,
            "{shown} is above {f} by more than half an ulp"
        );
    }
    if let Some(o) = a.compare(&big(lo)) {
        assert_ne!(
            o,
            Ordering::Less,
            "{shown} is below {f} by more than half an ulp"
        );
    }
}

/// Invariants of a binary sum and product.
fn check_sum_product(a: &Ex, b: &Ex) {
    let s = a.clone() + b.clone();
    if ok(&s) {
        assert_zero(&(s.clone() - b.clone() - a.clone()), "(a + b) - b - a");
        assert_zero(&(s.clone() - (b.clone() + a.clone())), "a + b - (b + a)");
    }
    let p = a.clone() * b.clone();
    if ok(&p) {
        assert_zero(&(p - b.clone() * a.clone()), "a b - b a");
    }
}

/// `compare` is consistent with the signs of differences and with `to_f64`.
fn check_order(a: &Ex, b: &Ex) {
    let Some(o) = a.compare(b) else { return };
    let d = a.clone() - b.clone();
    if let Ok(s) = d.sign() {
        assert_eq!(o, s.cmp(&0), "compare and sign of the difference");
    }
    let (fa, fb) = (a.to_f64(), b.to_f64());
    if !fa.is_nan() && !fb.is_nan() {
        // Correct rounding is monotone.
        match o {
            Ordering::Less => assert!(fa <= fb, "{fa} > {fb} but a < b"),
            Ordering::Greater => assert!(fa >= fb, "{fa} < {fb} but a > b"),
            Ordering::Equal => assert_eq!(fa, fb, "equal numbers, different floats"),
        }
    }
    assert_eq!(b.compare(a), Some(o.reverse()), "compare is antisymmetric");
}

fn check_sqrt(x: &Ex, r: &Ex) {
    let shown = x.display();
    if x.is_numeric() {
        match x.sign() {
            Ok(s) if s < 0 => {
                assert!(
                    !ok(r),
                    "√ of the negative number {shown} is {}",
                    r.display()
                );
                return;
            }
            Ok(s) => {
                if ok(r) {
                    assert!(r.is_numeric(), "√ of the number {shown} is symbolic");
                    if let Ok(t) = r.sign() {
                        assert!(t >= 0, "√{shown} is negative");
                        assert_eq!(t == 0, s == 0, "√{shown} is zero exactly for zero");
                    }
                    let (fx, fr) = (x.to_f64(), r.to_f64());
                    if fx.is_normal() && fr.is_normal() {
                        let rel = (fr - fx.sqrt()).abs() / fr;
                        assert!(
                            rel < 1e-14,
                            "to_f64(√{shown}) = {fr}, √{fx} = {}",
                            fx.sqrt()
                        );
                    }
                }
            }
            Err(_) => {}
        }
        if let (Some(q), true) = (x.as_rational(), ok(r)) {
            if let Some(e) = q.sqrt_exact() {
                assert_eq!(r.as_rational(), Some(e), "√ of the rational square {shown}");
            }
        }
    }
    if ok(r) {
        assert_zero(&(r.clone() * r.clone() - x.clone()), "(√x)² - x");
    }
}

impl Machine {
    fn new(p: &Program) -> Option<Machine> {
        let ctx = Rc::new(Ctx::new());
        let mut names = Vec::new();
        for n in ["x", "y", "z", "u_x", "u_y", "u_z"] {
            names.push(ctx.free(n).ok()?);
        }
        if p.unit {
            ctx.impose_unit(&names[3..6]).ok()?;
        }
        let den = 1 + u32::from(p.theta_den % 4);
        let (ct, st) = ctx.angle_base("θ", den).ok()?;
        let (cp, sp) = ctx.angle_base("φ", 1).ok()?;
        let syms = names.iter().map(|v| Ex::gen(&ctx, *v)).collect();
        let angles = [ct, st, cp, sp].iter().map(|v| Ex::gen(&ctx, *v)).collect();
        Some(Machine {
            ctx,
            syms,
            angles,
            stack: Vec::new(),
        })
    }

    fn push(&mut self, v: Ex) {
        check_value(&v);
        if self.stack.len() < MAX_STACK {
            self.stack.push(v);
        }
    }

    fn two(&self, i: u8, j: u8) -> Option<(Ex, Ex)> {
        Some((pick(&self.stack, i)?, pick(&self.stack, j)?))
    }

    fn run(&mut self, op: &Op) {
        match *op {
            Op::Small(n, d) => self.push(rat(i64::from(n), i64::from(d) + 1)),
            Op::Ratio(n, d) => {
                if d != 0 {
                    self.push(rat(n, d));
                }
            }
            Op::Big(m, e, d) => {
                let num = BigInt::from(m) << (8 * usize::from(e % 32));
                let r = BigRational::new(num, BigInt::from(u32::from(d) + 1));
                self.push(big(r));
            }
            Op::Sym(i) => {
                let v = self.syms[i as usize % self.syms.len()].clone();
                self.push(v);
            }
            Op::Angle(i) => {
                let v = self.angles[i as usize % self.angles.len()].clone();
                self.push(v);
            }
            Op::Trig(k, m) => {
                // Up to six halvings (each further halving multiplies the cost of the
                // square-root search), and an odd multiple of 3°/2⁹, which is unsupported.
                let (m, k) = match m % 8 {
                    7 => (9, 2 * i64::from(k) + 1),
                    m => (u32::from(m), i64::from(k)),
                };
                let deg = BigRational::new(BigInt::from(3 * k), BigInt::from(1u32) << m);
                let (c, s) = match cos_sin_degrees(&self.ctx, &deg) {
                    Ok(cs) => cs,
                    Err(ExactError::UnsupportedAngle(_)) => {
                        assert!(
                            m > quatlab::exact::trig::MAX_HALVINGS,
                            "{deg}° is supported"
                        );
                        return;
                    }
                    Err(_) => return,
                };
                let (c, s) = (Ex::poly(&self.ctx, c), Ex::poly(&self.ctx, s));
                if ok(&c) && ok(&s) {
                    let one = c.clone() * c.clone() + s.clone() * s.clone() - Ex::one();
                    assert_zero(&one, "cos² + sin² - 1");
                    let rad = 3.0 * k as f64 / f64::from(1u32 << m) * std::f64::consts::PI / 180.0;
                    let (fc, fs) = (c.to_f64(), s.to_f64());
                    assert!((fc - rad.cos()).abs() < 1e-12, "cos {deg}° = {fc}");
                    assert!((fs - rad.sin()).abs() < 1e-12, "sin {deg}° = {fs}");
                }
                self.push(c);
                self.push(s);
            }
            Op::Add(i, j) => {
                let Some((a, b)) = self.two(i, j) else { return };
                check_sum_product(&a, &b);
                self.push(a + b);
            }
            Op::Sub(i, j) => {
                let Some((a, b)) = self.two(i, j) else { return };
                check_order(&a, &b);
                self.push(a - b);
            }
            Op::Mul(i, j) => {
                let Some((a, b)) = self.two(i, j) else { return };
                check_sum_product(&a, &b);
                self.push(a * b);
            }
            Op::Div(i, j) => {
                let Some((a, b)) = self.two(i, j) else { return };
                let q = a.clone().div(b.clone());
                if ok(&b) && b.zero_decision() == Ok(ZeroDecision::Zero) {
                    assert!(!ok(&q), "division by an exact zero");
                }
                if ok(&q) && ok(&b) && b.zero_decision() == Ok(ZeroDecision::NonZero) {
                    assert_zero(&(q.clone() * b - a), "(a / b) b - a");
                }
                self.push(q);
            }
            Op::Neg(i) => {
                let Some(a) = pick(&self.stack, i) else {
                    return;
                };
                let n = -a.clone();
                assert_zero(&(n.clone() + a), "-a + a");
                self.push(n);
            }
            Op::Sqrt(i) => {
                let Some(x) = pick(&self.stack, i) else {
                    return;
                };
                let r = x.clone().sqrt();
                check_sqrt(&x, &r);
                self.push(r);
            }
            Op::Pow(i, e) => {
                let Some(a) = pick(&self.stack, i) else {
                    return;
                };
                let mut p = Ex::one();
                for _ in 0..e % 6 {
                    p = p * a.clone();
                }
                self.push(p);
            }
            Op::Laws(i, j, k) => {
                let Some((a, b)) = self.two(i, j) else { return };
                let Some(c) = pick(&self.stack, k) else {
                    return;
                };
                let lhs = a.clone() * (b.clone() + c.clone());
                let rhs = a.clone() * b.clone() + a.clone() * c.clone();
                assert_zero(&(lhs - rhs), "a (b + c) - (a b + a c)");
                check_order(&a, &b);
                check_order(&b, &c);
                if let (Some(x), Some(y), Some(z)) = (a.compare(&b), b.compare(&c), a.compare(&c)) {
                    if x == y {
                        assert_eq!(z, x, "compare is transitive");
                    }
                }
            }
            Op::Pop(i) => {
                if !self.stack.is_empty() {
                    let n = i as usize % self.stack.len();
                    self.stack.remove(n);
                }
            }
        }
    }
}

fuzz_target!(|p: Program| {
    let Some(mut m) = Machine::new(&p) else {
        panic!("a fresh context holds six symbols and two angles");
    };
    // QUATLAB_FUZZ_TRACE=1 prints each operation and its time (for triaging a finding).
    let trace = std::env::var_os("QUATLAB_FUZZ_TRACE").is_some();
    if trace {
        eprintln!("unit: {}, θ base: 1/{}", p.unit, 1 + p.theta_den % 4);
    }
    let ctx = m.ctx.clone();
    with_ctx(&ctx, || {
        for op in p.ops.iter().take(MAX_OPS) {
            let t = std::time::Instant::now();
            m.run(op);
            if trace {
                let top = m.stack.last().map(Ex::display).unwrap_or_default();
                let top: String = top.chars().take(200).collect();
                eprintln!("{op:?}: {:.3} s; top = {top}", t.elapsed().as_secs_f64());
            }
        }
    });
});
