//! Rigorous real interval arithmetic of the audit's own: closed intervals with rational
//! endpoints, rounded outward to a grid of `2^-p` once their numbers grow long, and numbers
//! that are known exactly in the form `a + b π` (`a`, `b` rational) carried beside their
//! interval, so that a sign of an exact value (`cos 180° + 1 = 0`) is decided exactly.
//!
//! Nothing here uses the exact engine: π is Machin's formula with a bounded tail, square roots
//! are integer square roots rounded outward, `cos`/`sin` reduce by a rigorous enclosure of π/2
//! and sum Taylor series with a remainder bound, `atan` halves its argument twice and sums its
//! alternating series with the remainder bound.

use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cell::RefCell;
use std::cmp::Ordering;
use std::collections::HashMap;

/// A rational number.
pub type Q = BigRational;

fn q(n: i64) -> Q {
    Q::from_integer(BigInt::from(n))
}

fn pow2(p: u32) -> BigInt {
    BigInt::one() << p
}

/// `floor(x)` as an integer.
fn floor_q(x: &Q) -> BigInt {
    x.numer().div_floor(x.denom())
}

/// `ceil(x)` as an integer.
fn ceil_q(x: &Q) -> BigInt {
    -((-x.numer()).div_floor(x.denom()))
}

// Rational arithmetic on the reduced form. The interval ends are mostly dyadic (rounded to a
// grid `2^-p`), and `BigRational`'s own operations find their gcds by the binary algorithm,
// which costs a shift per bit when one side is a power of two; comparisons of different
// denominators go through continued fractions. The functions below give the same reduced
// numbers: dyadic operands are combined by shifts and reduced by their trailing zeros, other
// operands by `BigRational` itself, and comparisons cross-multiply.

/// `k` when the (positive) denominator `d` is `2^k`.
fn pow2_exp(d: &BigInt) -> Option<u64> {
    let k = d.trailing_zeros()?;
    (d.bits() == k + 1).then_some(k)
}

/// `n / 2^k`, reduced.
fn dyadic(n: BigInt, k: u64) -> Q {
    match n.trailing_zeros() {
        None => Q::zero(),
        Some(tz) => {
            let t = tz.min(k);
            Q::new_raw(n >> t, BigInt::one() << (k - t))
        }
    }
}

/// `a b`.
pub(super) fn qmul(a: &Q, b: &Q) -> Q {
    if a.is_zero() || b.is_zero() {
        return Q::zero();
    }
    match (pow2_exp(a.denom()), pow2_exp(b.denom())) {
        (Some(ka), Some(kb)) => dyadic(a.numer() * b.numer(), ka + kb),
        _ => a * b,
    }
}

/// `a + b`.
pub(super) fn qadd(a: &Q, b: &Q) -> Q {
    match (pow2_exp(a.denom()), pow2_exp(b.denom())) {
        (Some(ka), Some(kb)) => {
            let k = ka.max(kb);
            dyadic((a.numer() << (k - ka)) + (b.numer() << (k - kb)), k)
        }
        _ => a + b,
    }
}

/// `a - b`.
fn qsub(a: &Q, b: &Q) -> Q {
    match (pow2_exp(a.denom()), pow2_exp(b.denom())) {
        (Some(ka), Some(kb)) => {
            let k = ka.max(kb);
            dyadic((a.numer() << (k - ka)) - (b.numer() << (k - kb)), k)
        }
        _ => a - b,
    }
}

/// The order of `a` and `b`.
fn qcmp(a: &Q, b: &Q) -> Ordering {
    let (sa, sb) = (a.numer().sign(), b.numer().sign());
    if sa != sb {
        return sa.cmp(&sb);
    }
    if a.denom() == b.denom() {
        return a.numer().cmp(b.numer());
    }
    (a.numer() * b.denom()).cmp(&(b.numer() * a.denom()))
}

/// `a = b`.
fn qeq(a: &Q, b: &Q) -> bool {
    qcmp(a, b) == Ordering::Equal
}

/// The smaller of `a` and `b`.
fn qmin(a: Q, b: Q) -> Q {
    if qcmp(&b, &a) == Ordering::Less {
        b
    } else {
        a
    }
}

/// The larger of `a` and `b`.
fn qmax(a: Q, b: Q) -> Q {
    if qcmp(&b, &a) == Ordering::Greater {
        b
    } else {
        a
    }
}

/// `floor(x 2^p) / 2^p`. A dyadic `x` is shifted (a shift of a `BigInt` rounds towards
/// negative infinity, as `div_floor` does).
fn floor_grid(x: &Q, p: u32) -> Q {
    let p64 = u64::from(p);
    match pow2_exp(x.denom()) {
        Some(k) if k <= p64 => x.clone(),
        Some(k) => dyadic(x.numer() >> (k - p64), p64),
        None => dyadic((x.numer() << p).div_floor(x.denom()), p64),
    }
}

/// `ceil(x 2^p) / 2^p`.
fn ceil_grid(x: &Q, p: u32) -> Q {
    let p64 = u64::from(p);
    match pow2_exp(x.denom()) {
        Some(k) if k <= p64 => x.clone(),
        Some(k) => dyadic(-((-x.numer()) >> (k - p64)), p64),
        None => dyadic(-((-(x.numer() << p)).div_floor(x.denom())), p64),
    }
}

/// `floor(x 2^g / n) / 2^g` for an integer `n > 0`: one integer division, no gcd.
fn floor_grid_div(x: &Q, n: u64, g: u32) -> Q {
    let d = x.denom() * BigInt::from(n);
    dyadic((x.numer() << g).div_floor(&d), u64::from(g))
}

/// `ceil(x 2^g / n) / 2^g` for an integer `n > 0`.
fn ceil_grid_div(x: &Q, n: u64, g: u32) -> Q {
    let d = x.denom() * BigInt::from(n);
    dyadic(-((-(x.numer() << g)).div_floor(&d)), u64::from(g))
}

/// The guard bits of a quotient by an integer inside a series: its ends are rounded outward
/// to the grid `2^-(p + GUARD)`, finer than the `2^-p` that long ends are rounded to.
const GUARD: u32 = 16;

/// A closed interval `[lo, hi]` of reals.
#[derive(Clone, Debug, PartialEq)]
pub struct Iv {
    /// The lower end.
    pub lo: Q,
    /// The upper end.
    pub hi: Q,
}

/// The precision of a computation: the grid `2^-p` endpoints are rounded to.
#[derive(Clone, Copy, Debug)]
pub struct Prec(pub u32);

impl Iv {
    /// The point interval `[x, x]`.
    pub fn point(x: Q) -> Iv {
        Iv {
            lo: x.clone(),
            hi: x,
        }
    }

    /// `[lo, hi]`.
    pub fn new(lo: Q, hi: Q) -> Iv {
        Iv { lo, hi }
    }

    /// Whether the interval is one number.
    fn is_point(&self) -> bool {
        qeq(&self.lo, &self.hi)
    }

    /// The endpoints rounded outward to the grid `2^-p` when they have grown long (exact
    /// rationals of moderate size are kept as they are).
    pub fn round(self, p: Prec) -> Iv {
        let long = |x: &Q| x.numer().bits() + x.denom().bits() > u64::from(p.0) + 32;
        let lo = if long(&self.lo) {
            floor_grid(&self.lo, p.0)
        } else {
            self.lo
        };
        let hi = if long(&self.hi) {
            ceil_grid(&self.hi, p.0)
        } else {
            self.hi
        };
        Iv { lo, hi }
    }

    /// The sign when the interval decides it: `Some(1)` above 0, `Some(-1)` below, `Some(0)`
    /// for the point 0, `None` when it contains 0 and more.
    pub fn sign(&self) -> Option<i32> {
        if self.lo.is_positive() {
            Some(1)
        } else if self.hi.is_negative() {
            Some(-1)
        } else if self.lo.is_zero() && self.hi.is_zero() {
            Some(0)
        } else {
            None
        }
    }

    /// `-x`.
    pub fn neg(&self) -> Iv {
        Iv::new(-&self.hi, -&self.lo)
    }

    /// `x + y`.
    pub fn add(&self, o: &Iv, p: Prec) -> Iv {
        Iv::new(qadd(&self.lo, &o.lo), qadd(&self.hi, &o.hi)).round(p)
    }

    /// `x - y`.
    pub fn sub(&self, o: &Iv, p: Prec) -> Iv {
        Iv::new(qsub(&self.lo, &o.hi), qsub(&self.hi, &o.lo)).round(p)
    }

    /// `x y`.
    pub fn mul(&self, o: &Iv, p: Prec) -> Iv {
        // The ends by the signs, two products where the signs decide them (four otherwise).
        let nonneg = |x: &Iv| !x.lo.is_negative();
        let nonpos = |x: &Iv| !x.hi.is_positive();
        let (lo, hi) = if self.is_point() && o.is_point() {
            let v = qmul(&self.lo, &o.lo);
            (v.clone(), v)
        } else if nonneg(self) && nonneg(o) {
            (qmul(&self.lo, &o.lo), qmul(&self.hi, &o.hi))
        } else if nonpos(self) && nonpos(o) {
            (qmul(&self.hi, &o.hi), qmul(&self.lo, &o.lo))
        } else if nonneg(self) && nonpos(o) {
            (qmul(&self.hi, &o.lo), qmul(&self.lo, &o.hi))
        } else if nonpos(self) && nonneg(o) {
            (qmul(&self.lo, &o.hi), qmul(&self.hi, &o.lo))
        } else {
            return self.mul_by_corners(o, p);
        };
        Iv::new(lo, hi).round(p)
    }

    /// `x y` from the four products of the ends.
    fn mul_by_corners(&self, o: &Iv, p: Prec) -> Iv {
        let c = [
            qmul(&self.lo, &o.lo),
            qmul(&self.lo, &o.hi),
            qmul(&self.hi, &o.lo),
            qmul(&self.hi, &o.hi),
        ];
        let mut lo = c[0].clone();
        let mut hi = c[0].clone();
        for x in &c[1..] {
            if qcmp(x, &lo) == Ordering::Less {
                lo = x.clone();
            }
            if qcmp(x, &hi) == Ordering::Greater {
                hi = x.clone();
            }
        }
        Iv::new(lo, hi).round(p)
    }

    /// `1 / x`, when the interval excludes 0.
    pub fn recip(&self, p: Prec) -> Option<Iv> {
        if self.lo.is_positive() || self.hi.is_negative() {
            Some(Iv::new(self.hi.recip(), self.lo.recip()).round(p))
        } else {
            None
        }
    }

    /// `|x|`.
    pub fn abs(&self) -> Iv {
        if !self.lo.is_negative() {
            self.clone()
        } else if !self.hi.is_positive() {
            self.neg()
        } else {
            Iv::new(Q::zero(), qmax(self.hi.clone(), -&self.lo))
        }
    }

    /// The largest absolute value in the interval.
    pub fn mag(&self) -> Q {
        qmax(self.hi.abs(), self.lo.abs())
    }

    /// `x^n` for `n ≥ 0` (an even power of an interval around 0 starts at 0).
    pub fn powi(&self, n: u32, p: Prec) -> Iv {
        let base = if n.is_multiple_of(2) {
            self.abs()
        } else {
            self.clone()
        };
        let mut acc = Iv::point(Q::one());
        let mut b = base;
        let mut e = n;
        while e > 0 {
            if e & 1 == 1 {
                acc = acc.mul(&b, p);
            }
            e >>= 1;
            if e > 0 {
                b = b.mul(&b, p);
            }
        }
        acc
    }

    /// The intersection with `[-1, 1]` (for cosines and sines).
    fn clamp_unit(self) -> Iv {
        let one = Q::one();
        Iv::new(qmax(self.lo, -&one), qmin(self.hi, one))
    }

    /// The midpoint, as an `f64` (only to choose a reduction, never to decide). Halving is
    /// exact in `f64`, so this is the midpoint rounded once.
    pub fn mid_f64(&self) -> f64 {
        qadd(&self.lo, &self.hi)
            .to_f64()
            .map_or(f64::NAN, |s| s / 2.0)
    }

    /// `x / n` for an integer `n > 0`, the ends rounded outward to the grid `2^-(p + GUARD)`:
    /// the ends stay dyadic, so the series that divide by their term's index find no gcd.
    fn div_int(&self, n: u64, p: Prec) -> Iv {
        let g = p.0 + GUARD;
        Iv::new(
            floor_grid_div(&self.lo, n, g),
            ceil_grid_div(&self.hi, n, g),
        )
    }
}

/// `floor(sqrt(n))` for `n ≥ 0`.
fn isqrt(n: &BigInt) -> BigInt {
    if n.sign() == Sign::Minus {
        BigInt::zero()
    } else {
        n.sqrt()
    }
}

/// The exact square root of a non-negative rational, when it is one.
pub fn exact_sqrt(x: &Q) -> Option<Q> {
    if x.is_negative() {
        return None;
    }
    let (n, d) = (x.numer(), x.denom());
    let (rn, rd) = (isqrt(n), isqrt(d));
    (&rn * &rn == *n && &rd * &rd == *d).then(|| Q::new(rn, rd))
}

/// A lower bound of `sqrt(x)` on the grid `2^-p` (0 for `x ≤ 0`).
fn sqrt_lo(x: &Q, p: Prec) -> Q {
    if !x.is_positive() {
        return Q::zero();
    }
    if let Some(r) = exact_sqrt(x) {
        return r;
    }
    let scaled = floor_q(&(x * Q::from_integer(pow2(2 * p.0))));
    Q::new(isqrt(&scaled), pow2(p.0))
}

/// An upper bound of `sqrt(x)` on the grid `2^-p`.
fn sqrt_hi(x: &Q, p: Prec) -> Q {
    if !x.is_positive() {
        return Q::zero();
    }
    if let Some(r) = exact_sqrt(x) {
        return r;
    }
    let scaled = ceil_q(&(x * Q::from_integer(pow2(2 * p.0))));
    Q::new(isqrt(&scaled) + 1, pow2(p.0))
}

/// `sqrt(x)` of an interval: `None` when it is certainly negative; an interval whose lower end
/// is below 0 only by its enclosure is clamped at 0 (the square root of its non-negative part).
pub fn sqrt(x: &Iv, p: Prec) -> Option<Iv> {
    if x.hi.is_negative() {
        return None;
    }
    Some(Iv::new(sqrt_lo(&x.lo, p), sqrt_hi(&x.hi, p)))
}

/// `atan(1/n)` in fixed point `S = 2^bits`: `(value, error bound)` in units of `1/S`, from the
/// alternating series with each term floored (an error below 1 each) and the tail below the
/// first term that floors to 0.
fn atan_inv_fixed(n: u64, bits: u32) -> (BigInt, BigInt) {
    let s = pow2(bits);
    let n2 = BigInt::from(n * n);
    let mut power = s.div_floor(&BigInt::from(n)); // floor(S / n^(2k+1))
    let mut sum = BigInt::zero();
    let mut k: u64 = 0;
    let mut terms: u64 = 0;
    loop {
        let term = power.div_floor(&BigInt::from(2 * k + 1));
        if term.is_zero() {
            break;
        }
        if k.is_multiple_of(2) {
            sum += &term;
        } else {
            sum -= &term;
        }
        terms += 1;
        k += 1;
        power = power.div_floor(&n2);
    }
    (sum, BigInt::from(terms + 2))
}

thread_local! {
    static PI: RefCell<HashMap<u32, Iv>> = RefCell::new(HashMap::new());
    /// `cos_sin` of the intervals met so far: a matrix of one angle asks for the same cosine
    /// and sine entry after entry, and every precision of a judgement asks again.
    /// The key is the reduced form's integers: hashing a `BigRational` expands it as a
    /// continued fraction.
    static COS_SIN: RefCell<HashMap<CosSinKey, Iv>> = RefCell::new(HashMap::new());
}

/// The ends of an interval as numerators and denominators, which function and precision.
type CosSinKey = ([BigInt; 4], bool, u32);

/// How many `cos_sin` results the cache keeps before it starts afresh.
const COS_SIN_CACHE: usize = 4096;

/// A rigorous enclosure of π of width about `2^-p` (Machin: `π = 16 atan(1/5) - 4 atan(1/239)`).
pub fn pi(p: Prec) -> Iv {
    if let Some(v) = PI.with(|c| c.borrow().get(&p.0).cloned()) {
        return v;
    }
    let bits = p.0 + 32;
    let (a, ea) = atan_inv_fixed(5, bits);
    let (b, eb) = atan_inv_fixed(239, bits);
    let v = BigInt::from(16) * a - BigInt::from(4) * b;
    let e = BigInt::from(16) * ea + BigInt::from(4) * eb;
    let s = pow2(bits);
    let iv = Iv::new(Q::new(&v - &e, s.clone()), Q::new(&v + &e, s)).round(p);
    PI.with(|c| c.borrow_mut().insert(p.0, iv.clone()));
    iv
}

/// An upper bound of `x ≥ 0` on the grid `2^-20` (short, for remainder bounds).
fn dyadic_up(x: &Q) -> Q {
    ceil_grid(x, 20)
}

/// `sin r` or `cos r` for a small interval `r` (`|r| ≤ 2`): the Taylor polynomial evaluated in
/// interval arithmetic, widened by the remainder bound `|r|^(n)/n!` of the first omitted term.
fn taylor(r: &Iv, cos: bool, p: Prec) -> Iv {
    let m = dyadic_up(&r.mag());
    let target = Q::new(BigInt::one(), pow2(p.0 + 4));
    let mut acc = Iv::point(Q::zero());
    let mut k: u32 = if cos { 0 } else { 1 };
    let mut sign = 1;
    let r2 = r.powi(2, p);
    let mut mk = if cos { Q::one() } else { m.clone() };
    // r^k / k!, each from the one before (r^(k+2)/(k+2)! = r^k/k! · r²/((k+1)(k+2))).
    let mut term = if cos { Iv::point(Q::one()) } else { r.clone() };
    loop {
        if k > 1 {
            term = term.mul(&r2, p).div_int(u64::from(k) * u64::from(k - 1), p);
        }
        acc = if sign > 0 {
            acc.add(&term, p)
        } else {
            acc.sub(&term, p)
        };
        sign = -sign;
        k += 2;
        // m^k / k!, from the one before.
        mk = ceil_grid_div(
            &qmul(&qmul(&mk, &m), &m),
            u64::from(k) * u64::from(k - 1),
            p.0 + 40,
        );
        let bound = mk.clone();
        if qcmp(&bound, &target) == Ordering::Less || k > 4 * p.0 + 40 {
            return acc.add(&Iv::new(-&bound, bound.clone()), p);
        }
    }
}

/// `cos x` (`cos = true`) or `sin x` of an interval.
pub fn cos_sin(x: &Iv, cos: bool, p: Prec) -> Iv {
    let key = (
        [
            x.lo.numer().clone(),
            x.lo.denom().clone(),
            x.hi.numer().clone(),
            x.hi.denom().clone(),
        ],
        cos,
        p.0,
    );
    if let Some(v) = COS_SIN.with(|c| c.borrow().get(&key).cloned()) {
        return v;
    }
    let v = cos_sin_uncached(x, cos, p);
    COS_SIN.with(|c| {
        let mut c = c.borrow_mut();
        if c.len() >= COS_SIN_CACHE {
            c.clear();
        }
        c.insert(key, v.clone());
    });
    v
}

fn cos_sin_uncached(x: &Iv, cos: bool, p: Prec) -> Iv {
    let width = &x.hi - &x.lo;
    let m = x.mid_f64();
    if width > Q::one() || !m.is_finite() || m.abs() > 1e15 {
        return Iv::new(q(-1), q(1));
    }
    // x = r + k π/2 with |r| ≤ π/4 (and a little).
    let k = (m / std::f64::consts::FRAC_PI_2).round() as i64;
    let half_pi = pi(Prec(p.0 + 64)).mul(&Iv::point(Q::new(BigInt::one(), BigInt::from(2))), p);
    let r = x.sub(&half_pi.mul(&Iv::point(q(k)), p), p);
    let quadrant = k.rem_euclid(4);
    let v = match (cos, quadrant) {
        (true, 0) | (false, 1) => taylor(&r, true, p),
        (true, 1) | (false, 2) => taylor(&r, false, p).neg(),
        (true, 2) | (false, 3) => taylor(&r, true, p).neg(),
        _ => taylor(&r, false, p),
    };
    v.clamp_unit()
}

/// `atan t` for an interval `t` with `|t| ≤ 1`: `atan t = 2 atan(t / (1 + sqrt(1 + t²)))`
/// twice, then the alternating series with its remainder bound (atan is increasing, so the
/// interval evaluation encloses it).
fn atan_small(t: &Iv, p: Prec) -> Option<Iv> {
    let one = Iv::point(Q::one());
    let mut u = t.clone();
    for _ in 0..2 {
        let d = one.add(&sqrt(&one.add(&u.powi(2, p), p), p)?, p);
        u = u.mul(&d.recip(p)?, p);
    }
    let m = dyadic_up(&u.mag());
    let target = Q::new(BigInt::one(), pow2(p.0 + 4));
    let mut acc = Iv::point(Q::zero());
    let mut k: u32 = 1;
    let mut sign = 1;
    let u2 = u.powi(2, p);
    let mut power = u.clone();
    let mut mk = m.clone();
    let bound = loop {
        if k > 1 {
            power = power.mul(&u2, p);
        }
        let term = power.div_int(u64::from(k), p);
        acc = if sign > 0 {
            acc.add(&term, p)
        } else {
            acc.sub(&term, p)
        };
        sign = -sign;
        k += 2;
        mk = ceil_grid(&qmul(&qmul(&mk, &m), &m), p.0 + 40);
        let bound = ceil_grid_div(&mk, u64::from(k), p.0 + 40);
        if qcmp(&bound, &target) == Ordering::Less || k > 8 * p.0 + 40 {
            break bound;
        }
    };
    let v = acc.add(&Iv::new(-&bound, bound.clone()), p);
    Some(v.mul(&Iv::point(q(4)), p))
}

/// `atan2(y, x)` in `(-π, π]`, when the signs it needs are decided: `None` otherwise.
pub fn atan2(y: &Iv, x: &Iv, p: Prec) -> Option<Iv> {
    let pi_iv = pi(p);
    let half = Iv::point(Q::new(BigInt::one(), BigInt::from(2)));
    let (ys, xs) = (y.sign(), x.sign());
    // |x| ≥ |y| certainly: atan(y/x) plus the quadrant; |y| ≥ |x|: ±π/2 - atan(x/y).
    if x.abs().lo >= y.abs().hi && xs.is_some_and(|s| s != 0) {
        let t = y.mul(&x.recip(p)?, p);
        let a = atan_small(&t, p)?;
        return match xs {
            Some(1) => Some(a),
            _ => match ys {
                Some(s) if s >= 0 => Some(a.add(&pi_iv, p)),
                Some(_) => Some(a.sub(&pi_iv, p)),
                None => None,
            },
        };
    }
    if y.abs().lo >= x.abs().hi && ys.is_some_and(|s| s != 0) {
        let t = x.mul(&y.recip(p)?, p);
        let a = atan_small(&t, p)?;
        let hp = pi_iv.mul(&half, p);
        return match ys {
            Some(1) => Some(hp.sub(&a, p)),
            _ => Some(hp.neg().sub(&a, p)),
        };
    }
    // Neither dominates certainly: split by the larger magnitude at the midpoints.
    let (xm, ym) = (x.mid_f64().abs(), y.mid_f64().abs());
    if xm >= ym && xs.is_some_and(|s| s != 0) {
        // |y/x| may pass 1 a little: atan stays increasing, and the halvings keep it small.
        let t = y.mul(&x.recip(p)?, p);
        if t.mag() > q(2) {
            return None;
        }
        let a = atan_small(&t, p)?;
        return match (xs, ys) {
            (Some(1), _) => Some(a),
            (_, Some(s)) if s >= 0 => Some(a.add(&pi_iv, p)),
            (_, Some(_)) => Some(a.sub(&pi_iv, p)),
            _ => None,
        };
    }
    if ys.is_some_and(|s| s != 0) {
        let t = x.mul(&y.recip(p)?, p);
        if t.mag() > q(2) {
            return None;
        }
        let a = atan_small(&t, p)?;
        let hp = pi_iv.mul(&half, p);
        return match ys {
            Some(1) => Some(hp.sub(&a, p)),
            _ => Some(hp.neg().sub(&a, p)),
        };
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dec(s: &str) -> Q {
        // A decimal string as an exact rational.
        let (int, frac) = s.split_once('.').unwrap_or((s, ""));
        let neg = int.starts_with('-');
        let digits = format!("{}{}", int.trim_start_matches('-'), frac);
        let n: BigInt = digits.parse().unwrap_or_default();
        let d = BigInt::from(10).pow(frac.len() as u32);
        let v = Q::new(n, d);
        if neg {
            -v
        } else {
            v
        }
    }

    /// The grid roundings and the quotients by an integer are their definitions by integer
    /// division, for dyadic and other rationals of both signs, on and off the grid.
    #[test]
    fn grid_roundings_are_their_definitions() {
        let by_div = |x: &Q, p: u32, up: bool| {
            let n = x.numer() << p;
            let f = if up {
                -((-n).div_floor(x.denom()))
            } else {
                n.div_floor(x.denom())
            };
            Q::new(f, pow2(p))
        };
        let mut xs = Vec::new();
        for num in [-1_000_003_i64, -77, -5, -1, 0, 1, 3, 64, 1_000_003] {
            for den in [1_i64, 2, 3, 8, 1 << 20, 1 << 40, 7 << 30] {
                xs.push(Q::new(BigInt::from(num), BigInt::from(den)));
            }
        }
        for x in &xs {
            for p in [0, 1, 5, 20, 64] {
                assert_eq!(floor_grid(x, p), by_div(x, p, false), "floor {x} at {p}");
                assert_eq!(ceil_grid(x, p), by_div(x, p, true), "ceil {x} at {p}");
                for n in [1_u64, 3, 12, 1 << 10] {
                    let q = x / Q::from_integer(BigInt::from(n));
                    assert_eq!(floor_grid_div(x, n, p), by_div(&q, p, false));
                    assert_eq!(ceil_grid_div(x, n, p), by_div(&q, p, true));
                    let iv = Iv::new(x.clone(), x.clone()).div_int(n, Prec(p));
                    assert!(iv.lo <= q && q <= iv.hi);
                }
            }
        }
        let iv = Iv::new(q(-3), Q::new(BigInt::from(5), BigInt::from(3)));
        assert_eq!(iv.mid_f64(), -2.0 / 3.0);
    }

    /// `iv` contains the decimal `s` (given to 40 digits, so within 1e-39 of the truth) and is
    /// narrower than `2^-(p-8)`.
    fn encloses(iv: &Iv, s: &str, p: u32) {
        let v = dec(s);
        let eps = Q::new(BigInt::one(), BigInt::from(10).pow(39));
        assert!(iv.lo <= &v + &eps && &v - &eps <= iv.hi, "{iv:?} ∌ {s}");
        assert!(
            &iv.hi - &iv.lo < Q::new(BigInt::one(), pow2(p - 8)),
            "{iv:?} too wide"
        );
    }

    // The reference digits are mpmath's, computed once with mp.dps = 50.
    #[test]
    fn pi_is_enclosed() {
        for p in [64, 128] {
            encloses(
                &pi(Prec(p)),
                "3.1415926535897932384626433832795028841971",
                p,
            );
        }
        let wide = pi(Prec(1024));
        assert!(&wide.hi - &wide.lo < Q::new(BigInt::one(), pow2(1000)));
    }

    #[test]
    fn sqrt_is_enclosed() {
        let s = sqrt(&Iv::point(q(2)), Prec(128)).unwrap();
        encloses(&s, "1.4142135623730950488016887242096980785696", 128);
        assert_eq!(
            sqrt(&Iv::point(Q::new(9.into(), 4.into())), Prec(64)).unwrap(),
            Iv::point(Q::new(3.into(), 2.into()))
        );
        assert!(sqrt(&Iv::point(q(-1)), Prec(64)).is_none());
    }

    #[test]
    fn cos_sin_are_enclosed() {
        let p = Prec(128);
        // cos 1, sin 1, cos 10, sin(-7/3), cos 100
        encloses(
            &cos_sin(&Iv::point(q(1)), true, p),
            "0.5403023058681397174009366074429766037323",
            128,
        );
        encloses(
            &cos_sin(&Iv::point(q(1)), false, p),
            "0.8414709848078965066525023216302989996225",
            128,
        );
        encloses(
            &cos_sin(&Iv::point(q(10)), true, p),
            "-0.8390715290764524522588639478240648345199",
            128,
        );
        encloses(
            &cos_sin(&Iv::point(Q::new((-7).into(), 3.into())), false, p),
            "-0.7230858817383246167978879286163673263801",
            128,
        );
        encloses(
            &cos_sin(&Iv::point(q(100)), true, p),
            "0.8623188722876839341019385139508425355100",
            128,
        );
    }

    #[test]
    fn atan2_is_enclosed() {
        let p = Prec(128);
        let at = |y: i64, x: i64| atan2(&Iv::point(q(y)), &Iv::point(q(x)), p).unwrap();
        encloses(&at(1, 2), "0.4636476090008061162142562314612144020285", 128);
        encloses(&at(3, 1), "1.2490457723982544258299170772810901230778", 128);
        encloses(
            &at(1, -3),
            "2.8198420991931510450612387689208415651764",
            128,
        );
        encloses(
            &at(-4, -3),
            "-2.2142974355881810060341309203570740801400",
            128,
        );
        encloses(
            &at(-5, 7),
            "-0.6202494859828214713365325561759322670509",
            128,
        );
    }
}
