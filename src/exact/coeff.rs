//! Rational coefficients with a small-integer fast path.
//!
//! `Q` is a rational number in lowest terms. Values whose numerator and denominator fit in
//! `i64` are always stored inline (`Small`); anything larger is a boxed `BigRational`. The
//! representation is canonical, so `Eq` and `Hash` are structural.

use crate::num::gcd_u128;
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive};
use std::cmp::Ordering;
use std::fmt;

/// An exact rational number in canonical form.
#[derive(Clone, PartialEq, Eq, Hash)]
pub enum Q {
    /// `num / den` with `den > 0` and `gcd(num, den) = 1`.
    Small(i64, i64),
    /// A rational that does not fit the small form.
    Big(Box<BigRational>),
}

impl Q {
    /// Zero.
    pub const ZERO: Q = Q::Small(0, 1);
    /// One.
    pub const ONE: Q = Q::Small(1, 1);

    /// The integer `n`.
    pub fn int(n: i64) -> Q {
        Q::Small(n, 1)
    }

    /// `num / den` reduced; `den` must be nonzero (a zero denominator gives zero).
    pub fn ratio(num: i64, den: i64) -> Q {
        Q::from_i128(num as i128, den as i128)
    }

    /// Builds the canonical form of `num / den` from 128-bit parts.
    pub(crate) fn from_i128(num: i128, den: i128) -> Q {
        if den == 0 {
            return Q::ZERO;
        }
        let (mut n, mut d) = if den < 0 { (-num, -den) } else { (num, den) };
        let g = gcd_u128(n.unsigned_abs(), d.unsigned_abs());
        if g > 1 {
            n /= g as i128;
            d /= g as i128;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Q::Small(n, d),
            _ => Q::Big(Box::new(BigRational::new_raw(
                BigInt::from(n),
                BigInt::from(d),
            ))),
        }
    }

    /// Converts from a `BigRational` (which must already be in lowest terms, as
    /// `BigRational` arithmetic keeps it).
    pub fn from_big(r: BigRational) -> Q {
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(n), Some(d)) if d > 0 => Q::Small(n, d),
            _ => Q::Big(Box::new(r)),
        }
    }

    /// The value as a `BigRational`.
    pub fn to_big(&self) -> BigRational {
        match self {
            Q::Small(n, d) => BigRational::new_raw(BigInt::from(*n), BigInt::from(*d)),
            Q::Big(b) => (**b).clone(),
        }
    }

    /// The value as a `BigRational`, borrowed where it is one.
    fn big(&self) -> std::borrow::Cow<'_, BigRational> {
        match self {
            Q::Small(..) => std::borrow::Cow::Owned(self.to_big()),
            Q::Big(b) => std::borrow::Cow::Borrowed(b),
        }
    }

    /// Whether the value is zero.
    pub fn is_zero(&self) -> bool {
        matches!(self, Q::Small(0, _))
    }

    /// Whether the value is one.
    pub fn is_one(&self) -> bool {
        matches!(self, Q::Small(1, 1))
    }

    /// Whether the value is an integer.
    pub fn is_integer(&self) -> bool {
        match self {
            Q::Small(_, d) => *d == 1,
            Q::Big(b) => b.is_integer(),
        }
    }

    /// The sign: -1, 0 or 1.
    pub fn signum(&self) -> i32 {
        match self {
            Q::Small(n, _) => n.signum() as i32,
            Q::Big(b) => {
                if b.is_positive() {
                    1
                } else if b.is_negative() {
                    -1
                } else {
                    0
                }
            }
        }
    }

    /// The sum.
    pub fn add(&self, o: &Q) -> Q {
        match (self, o) {
            (Q::Small(a, 1), Q::Small(b, 1)) => match a.checked_add(*b) {
                Some(s) => Q::Small(s, 1),
                None => Q::from_i128(*a as i128 + *b as i128, 1),
            },
            (Q::Small(a, b), Q::Small(c, d)) => {
                let (a, b, c, d) = (*a as i128, *b as i128, *c as i128, *d as i128);
                match (a * d).checked_add(c * b) {
                    Some(n) => Q::from_i128(n, b * d),
                    None => Q::from_big(crate::num::rat_add(&self.big(), &o.big())),
                }
            }
            // Integers need no greatest common divisor (which `BigRational` would compute).
            _ if self.is_integer() && o.is_integer() => {
                Q::from_big(BigRational::from_integer(self.numer() + o.numer()))
            }
            _ => Q::from_big(crate::num::rat_add(&self.big(), &o.big())),
        }
    }

    /// The difference.
    pub fn sub(&self, o: &Q) -> Q {
        self.add(&o.neg())
    }

    /// The negation.
    pub fn neg(&self) -> Q {
        match self {
            Q::Small(n, d) => match n.checked_neg() {
                Some(m) => Q::Small(m, *d),
                None => Q::from_big(-self.to_big()),
            },
            Q::Big(b) => Q::from_big(-(**b).clone()),
        }
    }

    /// The product.
    pub fn mul(&self, o: &Q) -> Q {
        match (self, o) {
            (Q::Small(a, 1), Q::Small(b, 1)) => match a.checked_mul(*b) {
                Some(p) => Q::Small(p, 1),
                None => Q::from_i128(*a as i128 * *b as i128, 1),
            },
            (Q::Small(a, b), Q::Small(c, d)) => {
                // Cross-cancel first so that the 128-bit products cannot overflow.
                let g1 = gcd_u128(a.unsigned_abs() as u128, d.unsigned_abs() as u128).max(1);
                let g2 = gcd_u128(c.unsigned_abs() as u128, b.unsigned_abs() as u128).max(1);
                let (a, d) = (*a as i128 / g1 as i128, *d as i128 / g1 as i128);
                let (c, b) = (*c as i128 / g2 as i128, *b as i128 / g2 as i128);
                Q::from_i128(a * c, b * d)
            }
            _ if self.is_integer() && o.is_integer() => {
                Q::from_big(BigRational::from_integer(self.numer() * o.numer()))
            }
            _ => Q::from_big(crate::num::rat_mul(&self.big(), &o.big())),
        }
    }

    /// The reciprocal, or `None` for zero.
    pub fn inv(&self) -> Option<Q> {
        if self.is_zero() {
            return None;
        }
        Some(match self {
            Q::Small(n, d) => Q::from_i128(*d as i128, *n as i128),
            Q::Big(b) => Q::from_big(b.recip()),
        })
    }

    /// The quotient, or `None` when dividing by zero.
    pub fn div(&self, o: &Q) -> Option<Q> {
        o.inv().map(|i| self.mul(&i))
    }

    /// The numerator as a `BigInt`.
    pub fn numer(&self) -> BigInt {
        match self {
            Q::Small(n, _) => BigInt::from(*n),
            Q::Big(b) => b.numer().clone(),
        }
    }

    /// The binary digits of the numerator and the denominator together: the size that the
    /// cost of arithmetic with the value grows with (work budgets weigh operations by it).
    pub fn bits(&self) -> u64 {
        match self {
            Q::Small(n, d) => {
                (64 - n.unsigned_abs().leading_zeros() as u64)
                    + (64 - d.unsigned_abs().leading_zeros() as u64)
            }
            Q::Big(b) => b.numer().bits() + b.denom().bits(),
        }
    }

    /// The denominator as a `BigInt` (positive).
    pub fn denom(&self) -> BigInt {
        match self {
            Q::Small(_, d) => BigInt::from(*d),
            Q::Big(b) => b.denom().clone(),
        }
    }

    /// The exact square root when the value is the square of a rational.
    pub fn sqrt_exact(&self) -> Option<Q> {
        if self.signum() < 0 {
            return None;
        }
        let n = self.numer();
        let d = self.denom();
        let rn = n.sqrt();
        let rd = d.sqrt();
        if &rn * &rn == n && &rd * &rd == d {
            Some(Q::from_big(BigRational::new(rn, rd)))
        } else {
            None
        }
    }

    /// `self^e` for a non-negative exponent.
    pub fn pow(&self, e: u32) -> Q {
        let mut acc = Q::ONE;
        let mut base = self.clone();
        let mut e = e;
        while e > 0 {
            if e & 1 == 1 {
                acc = acc.mul(&base);
            }
            e >>= 1;
            if e > 0 {
                base = base.mul(&base);
            }
        }
        acc
    }

    /// The least common multiple of two positive denominators, as a rational integer.
    pub fn lcm_denoms(a: &BigInt, b: &BigInt) -> BigInt {
        a.lcm(b)
    }
}

impl PartialOrd for Q {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Q {
    fn cmp(&self, other: &Self) -> Ordering {
        match (self, other) {
            (Q::Small(a, b), Q::Small(c, d)) => {
                (*a as i128 * *d as i128).cmp(&(*c as i128 * *b as i128))
            }
            _ => self.big().cmp(&other.big()),
        }
    }
}

impl fmt::Display for Q {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Q::Small(n, 1) => write!(f, "{n}"),
            Q::Small(n, d) => write!(f, "{n}/{d}"),
            Q::Big(b) => {
                if b.is_integer() {
                    write!(f, "{}", b.numer())
                } else {
                    write!(f, "{}/{}", b.numer(), b.denom())
                }
            }
        }
    }
}

impl fmt::Debug for Q {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl Default for Q {
    fn default() -> Self {
        Q::ZERO
    }
}
