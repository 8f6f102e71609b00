//! Numbers below both scalars: the correctly rounded conversion of rationals to `f64`, which
//! the `f64` scalar ([`crate::scalar`]) and the exact one ([`crate::exact`]) both use.

use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive, Zero};

/// The `f64` nearest to `n / d` (ties to even), for `d > 0`. Overflow gives ±∞, underflow
/// rounds into the subnormal range or to ±0.
pub fn ratio_to_f64(n: &BigInt, d: &BigInt) -> f64 {
    if d.is_zero() {
        return f64::NAN;
    }
    if n.is_zero() {
        return 0.0;
    }
    // Both below 2^53 in magnitude: each is an `f64` exactly, and IEEE division rounds their
    // exact quotient to the nearest `f64`, ties to even (the quotient lies between 2^-53 and
    // 2^53, far from overflow and the subnormal range).
    if n.bits() <= 53 && d.bits() <= 53 {
        if let (Some(a), Some(b)) = (n.to_i64(), d.to_i64()) {
            return a as f64 / b as f64;
        }
    }
    ratio_to_f64_wide(n, d)
}

/// [`ratio_to_f64`] by integer division: `n / d` scaled by a power of two to a quotient of 53
/// bits, rounded on the remainder. `n` and `d` are nonzero.
fn ratio_to_f64_wide(n: &BigInt, d: &BigInt) -> f64 {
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
        let (q, r) = num.div_rem(&den);
        (q, r, den)
    };
    // The first quotient has 53 or 54 bits (`2^52 < n / (d 2^e) < 2^54`); one of 54 bits is
    // taken again one power of two higher. Below the subnormal exponent it is final.
    let (mut q, r, den) = if e < -1074 {
        e = -1074;
        split(e)
    } else {
        let mut t = split(e);
        for _ in 0..4 {
            if t.0.bits() > 53 {
                e += 1;
            } else if t.0.bits() < 53 && e > -1074 {
                e -= 1;
            } else {
                break;
            }
            t = split(e);
        }
        t
    };
    // Round half to even on the remainder.
    let twice = &r << 1usize;
    if twice > den || (twice == den && q.bit(0)) {
        q += 1;
    }
    // `q` has at most 53 bits (2^53 after rounding up): exact as an `f64`; a wider one (no
    // convergence above) is rounded to nearest as its decimal digits would be.
    let qf = match q.to_u64() {
        Some(v) => v as f64,
        None => q.to_string().parse::<f64>().unwrap_or(f64::NAN),
    };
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
    fn the_division_of_small_integers_rounds_as_the_wide_conversion() {
        // Quotients of integers below 2^53 (the fast path) against the conversion by integer
        // division, bit for bit: ties, powers of two, the largest numerators and denominators.
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let edges: [i64; 8] = [
            1,
            3,
            (1 << 52) - 1,
            1 << 52,
            (1 << 52) + 1,
            (1 << 53) - 1,
            1 << 53 >> 1,
            10_000_000_000_000_000 >> 11,
        ];
        let mut pairs: Vec<(i64, i64)> = Vec::new();
        for &a in &edges {
            for &b in &edges {
                pairs.push((a, b));
                pairs.push((-a, b));
            }
        }
        for _ in 0..20_000 {
            let bits_a = next() % 54;
            let bits_b = next() % 54;
            let a = (next() >> (64 - bits_a.max(1))) as i64;
            let b = ((next() >> (64 - bits_b.max(1))) as i64).max(1);
            pairs.push((if next() % 2 == 0 { a } else { -a }, b));
        }
        for (a, b) in pairs {
            let (n, d) = (BigInt::from(a), BigInt::from(b));
            if a == 0 {
                continue;
            }
            assert_eq!(
                ratio_to_f64(&n, &d).to_bits(),
                ratio_to_f64_wide(&n, &d).to_bits(),
                "{a}/{b}"
            );
        }
    }

    /// Whether `f` is the `f64` nearest to `n / d` (ties to even), checked against both of its
    /// neighbours in exact rationals.
    fn nearest(n: &BigInt, d: &BigInt, f: f64) -> bool {
        let x = BigRational::new(n.clone(), d.clone());
        let Some(fx) = BigRational::from_float(f) else {
            return false;
        };
        let err = (&x - &fx).abs();
        [f.next_up(), f.next_down()].iter().all(|g| {
            let Some(gx) = BigRational::from_float(*g) else {
                return true;
            };
            let other = (&x - &gx).abs();
            err < other || (err == other && f.to_bits().is_multiple_of(2))
        })
    }

    #[test]
    fn wide_quotients_round_to_the_nearest() {
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut big = |words: u64| -> BigInt {
            let mut v = BigInt::from(0);
            for _ in 0..words {
                v = (v << 64usize) + BigInt::from(next());
            }
            v
        };
        for k in 0..2_000u64 {
            let n = big(1 + k % 5) >> (k % 61) as usize;
            let d = big(1 + (k / 5) % 5) >> (k % 37) as usize;
            if n.is_zero() || d.is_zero() {
                continue;
            }
            let f = ratio_to_f64(&n, &d);
            assert!(nearest(&n, &d, f), "{n}/{d} gave {f:e}");
            assert_eq!(ratio_to_f64(&-&n, &d).to_bits(), (-f).to_bits());
        }
        // An exact tie between two neighbours: (2^53 + 1) 2^70 / 2^70 goes to the even 2^53.
        let n = (BigInt::from((1u64 << 53) + 1)) << 70usize;
        let d = BigInt::from(1) << 70usize;
        assert_eq!(ratio_to_f64(&n, &d), 9007199254740992.0);
    }

    #[test]
    fn tiny_and_huge() {
        let tiny = BigRational::new(BigInt::from(1), BigInt::from(1) << 1074usize);
        assert_eq!(rational_to_f64(&tiny), f64::from_bits(1));
        let huge = BigRational::from_integer(BigInt::from(1) << 2000usize);
        assert!(rational_to_f64(&huge).is_infinite());
    }
}
