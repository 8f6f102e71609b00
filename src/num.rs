//! Numbers below both scalars: the correctly rounded conversion of rationals to `f64`, which
//! the `f64` scalar ([`crate::scalar`]) and the exact one ([`crate::exact`]) both use.

use num_bigint::{BigInt, Sign};
use num_rational::BigRational;
use num_traits::{Signed, Zero};

/// The `f64` nearest to `n / d` (ties to even), for `d > 0`. Overflow gives ±∞, underflow
/// rounds into the subnormal range or to ±0.
pub fn ratio_to_f64(n: &BigInt, d: &BigInt) -> f64 {
    if d.is_zero() {
        return f64::NAN;
    }
    if n.is_zero() {
        return 0.0;
    }
    let neg = (n.sign() == Sign::Minus) != (d.sign() == Sign::Minus);
    let n = n.abs();
    let d = d.abs();
    // Find e with 2^52 <= floor(n / (d 2^e)) < 2^53, clamped at the subnormal exponent -1074.
    let mut e = n.bits() as i64 - d.bits() as i64 - 53;
    let split = |e: i64| -> (BigInt, BigInt, BigInt) {
        let (num, den) = if e >= 0 {
            (n.clone(), &d << (e as usize))
        } else {
            (&n << ((-e) as usize), d.clone())
        };
        let q = &num / &den;
        let r = &num - &q * &den;
        (q, r, den)
    };
    let (mut q, mut r, mut den) = split(e.max(-1074));
    for _ in 0..4 {
        if e < -1074 {
            e = -1074;
            let t = split(e);
            q = t.0;
            r = t.1;
            den = t.2;
            break;
        }
        let t = split(e);
        if t.0.bits() > 53 {
            e += 1;
        } else if t.0.bits() < 53 && e > -1074 {
            e -= 1;
        } else {
            q = t.0;
            r = t.1;
            den = t.2;
            break;
        }
    }
    // Round half to even on the remainder.
    let twice = &r << 1usize;
    if twice > den || (twice == den && q.bit(0)) {
        q += 1;
    }
    let qf = q.to_string().parse::<f64>().unwrap_or(f64::NAN);
    let v = scale_pow2(qf, e);
    if neg {
        -v
    } else {
        v
    }
}

fn scale_pow2(x: f64, e: i64) -> f64 {
    let mut x = x;
    let mut e = e;
    while e > 1000 {
        x *= 2f64.powi(1000);
        e -= 1000;
        if x.is_infinite() {
            return x;
        }
    }
    while e < -1000 {
        // Exact as long as the result stays normal; the last step rounds at most once because
        // q was already rounded to the final precision.
        x *= 2f64.powi(-1000);
        e += 1000;
    }
    x * 2f64.powi(e as i32)
}

/// The `f64` nearest to a rational.
pub fn rational_to_f64(q: &BigRational) -> f64 {
    ratio_to_f64(q.numer(), q.denom())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i64, d: i64) -> f64 {
        ratio_to_f64(&BigInt::from(n), &BigInt::from(d))
    }

    #[test]
    fn simple_values_round_correctly() {
        assert_eq!(r(1, 3), 1.0 / 3.0);
        assert_eq!(r(-2, 3), -2.0 / 3.0);
        assert_eq!(r(1, 10), 0.1);
        assert_eq!(r(7, 1), 7.0);
        assert_eq!(r(0, 5), 0.0);
        assert_eq!(r(i64::MAX, 1), i64::MAX as f64);
        assert_eq!(r(1, 1 << 62), 2f64.powi(-62));
        // 2^53 + 1 is a tie between 2^53 and 2^53 + 2: ties to even gives 2^53.
        assert_eq!(r((1 << 53) + 1, 1), 9007199254740992.0);
        assert_eq!(r((1 << 53) + 3, 1), 9007199254740996.0);
    }

    #[test]
    fn tiny_and_huge() {
        let tiny = BigRational::new(BigInt::from(1), BigInt::from(1) << 1074usize);
        assert_eq!(rational_to_f64(&tiny), f64::from_bits(1));
        let huge = BigRational::from_integer(BigInt::from(1) << 2000usize);
        assert!(rational_to_f64(&huge).is_infinite());
    }
}
