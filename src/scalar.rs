//! The scalar interface that `geom` is written against, implemented by `f64` and by the exact
//! scalar `exact::Ex`.
//!
//! Arithmetic never panics. The exact scalar carries failures (division by an exact zero, a
//! limit exceeded) inside the value, the way `f64` carries NaN, so that every formula in `geom`
//! can be written once with plain operators.

use num_rational::BigRational;
use std::cmp::Ordering;
use std::fmt::Debug;
use std::ops::{Add, Mul, Neg, Sub};

/// A commutative ring with division and square roots, as much as the domain supports.
pub trait Scalar:
    Clone + Debug + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// The additive identity.
    fn zero() -> Self;
    /// The multiplicative identity.
    fn one() -> Self;
    /// The integer `n`.
    fn from_int(n: i64) -> Self;
    /// The rational `num / den`; `den` must be nonzero (a zero `den` gives the error value).
    fn from_ratio(num: i64, den: i64) -> Self;
    /// An arbitrary exact rational.
    fn from_rational(q: &BigRational) -> Self;
    /// Division. The exact scalar records `d ≠ 0` as a side condition when `d` may vanish and
    /// yields an error value when `d` is exactly zero.
    fn div(self, d: Self) -> Self;
    /// Square root: principal (non-negative) for numbers; for a symbolic perfect square the
    /// exact scalar returns the root with an unknown sign (`±`).
    fn sqrt(self) -> Self;
    /// `Some(true)` if the value is certainly zero, `Some(false)` if certainly nonzero, `None`
    /// when that depends on free symbols.
    fn zero_status(&self) -> Option<bool>;
    /// The order of two values when it is decided (always for `f64` and exact numbers; `None`
    /// for symbolic values).
    fn compare(&self, other: &Self) -> Option<Ordering>;
    /// The nearest `f64` (correctly rounded for exact numbers; NaN for symbolic values).
    fn to_f64(&self) -> f64;

    /// The binary digits it takes to write the value down exactly, as far as the size guard of
    /// large numeric powers needs it: for exact numbers the bits of the numerators and
    /// denominators of their coefficients (so `(2^1000 + 1)/2^1000`, close to 1, counts about
    /// 2000); by default the binary magnitude `|log₂ |x||` of the `f64` value; 0 for symbolic
    /// values, whose powers the degree and work limits bound.
    fn size_bits(&self) -> f64 {
        let f = self.to_f64();
        if f.is_infinite() {
            f64::INFINITY
        } else if f != 0.0 && !f.is_nan() {
            f.abs().log2().abs()
        } else {
            0.0
        }
    }

    /// `± a₀ b₀ ± a₁ b₁ ± …` (`true`: the product is subtracted), summed in that order
    /// (`((±a₀ b₀ ± a₁ b₁) ± a₂ b₂) ± …`, so that `f64` rounds as the sum written out does);
    /// zero for no terms. The exact scalar forms the sum of the products before reducing it
    /// once.
    fn sum_of_products(terms: Vec<(bool, Self, Self)>) -> Self {
        sum_of_products_in_order(terms)
    }
    /// `self²`.
    fn square(&self) -> Self {
        self.clone() * self.clone()
    }
    /// `n · self` for a small integer `n`.
    fn scale(&self, n: i64) -> Self {
        Self::from_int(n) * self.clone()
    }
}

/// `± a₀ b₀ ± a₁ b₁ ± …`, each product formed and added or subtracted in turn:
/// [`Scalar::sum_of_products`] as its operations compute it.
pub fn sum_of_products_in_order<T: Scalar>(terms: Vec<(bool, T, T)>) -> T {
    let mut acc: Option<T> = None;
    for (minus, a, b) in terms {
        let p = a * b;
        acc = Some(match (acc, minus) {
            (None, false) => p,
            (None, true) => -p,
            (Some(s), false) => s + p,
            (Some(s), true) => s - p,
        });
    }
    acc.unwrap_or_else(T::zero)
}

impl Scalar for f64 {
    fn zero() -> Self {
        0.0
    }
    fn one() -> Self {
        1.0
    }
    fn from_int(n: i64) -> Self {
        n as f64
    }
    fn from_ratio(num: i64, den: i64) -> Self {
        num as f64 / den as f64
    }
    fn from_rational(q: &BigRational) -> Self {
        crate::num::rational_to_f64(q)
    }
    fn div(self, d: Self) -> Self {
        self / d
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn zero_status(&self) -> Option<bool> {
        Some(*self == 0.0)
    }
    fn compare(&self, other: &Self) -> Option<Ordering> {
        self.partial_cmp(other)
    }
    fn to_f64(&self) -> f64 {
        *self
    }
}
