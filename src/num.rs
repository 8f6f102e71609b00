//! Numbers below both scalars: the correctly rounded conversion of rationals to `f64`, which
//! the `f64` scalar ([`crate::scalar`]) and the exact one ([`crate::exact`]) both use; and
//! the greatest common divisor of big integers with the products and sums of rationals built
//! on it ([`gcd`], [`rat_mul`], [`rat_add`]).

use num_bigint::{BigInt, BigUint, Sign};
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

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

// ----- greatest common divisors -----

/// The greatest common divisor of two `u128`s (Euclid's); `gcd(0, b) = b`.
pub(crate) fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// The greatest common divisor of `a` and `b` (non-negative; `gcd(0, 0) = 0`), by Lehmer's
/// algorithm (Knuth, TAOCP 4.5.2, Algorithm L): Euclid's quotients are found from the leading
/// 63 bits of both numbers, as long as both ends of the interval that the full quotient lies
/// in give the same one, and applied to the full numbers at once, a few multiplications by
/// single words in place of a long division each; below 128 bits it finishes in `u128`.
/// `num-bigint`'s own gcd (binary, a shift of the whole number per step) is the reference in
/// the tests.
pub fn gcd(a: &BigInt, b: &BigInt) -> BigInt {
    BigInt::from(gcd_uint(a.magnitude().clone(), b.magnitude().clone()))
}

fn gcd_uint(mut u: BigUint, mut v: BigUint) -> BigUint {
    if u < v {
        std::mem::swap(&mut u, &mut v);
    }
    loop {
        if v.is_zero() {
            return u;
        }
        if u.bits() <= 128 {
            let (x, y) = (u.to_u128().unwrap_or(0), v.to_u128().unwrap_or(0));
            return BigUint::from(gcd_u128(x, y));
        }
        let k = u.bits() - 63;
        let uh = (&u >> k).to_i128().unwrap_or(0);
        let vh = (&v >> k).to_i128().unwrap_or(0);
        let (a, b, c, d) = lehmer_cofactors(uh, vh);
        if b == 0 {
            let r = &u % &v;
            u = v;
            v = r;
            continue;
        }
        // (u, v) ← (a u + b v, c u + d v): two consecutive remainders of Euclid's sequence,
        // by the Lehmer condition; the matrix is unimodular, so the gcd is kept whatever.
        let (bu, bv) = (BigInt::from(u.clone()), BigInt::from(v.clone()));
        let nu = &bu * a + &bv * b;
        let nv = &bu * c + &bv * d;
        match (nu.to_biguint(), nv.to_biguint()) {
            (Some(x), Some(y)) if x > y && x < u => {
                u = x;
                v = y;
            }
            // Never for the true quotients; a division step instead.
            _ => {
                let r = &u % &v;
                u = v;
                v = r;
            }
        }
    }
}

/// The cofactors `(a, b, c, d)` of as many Euclid steps on the leading parts `uh ≥ vh` (below
/// 2^63) as are certainly the steps on the full numbers: each quotient is taken only where
/// `(uh + a) / (vh + c)` and `(uh + b) / (vh + d)`, between which the full quotient lies, agree.
/// `b = 0` when no step was certain.
fn lehmer_cofactors(mut uh: i128, mut vh: i128) -> (i128, i128, i128, i128) {
    let (mut a, mut b, mut c, mut d) = (1i128, 0i128, 0i128, 1i128);
    loop {
        let (n1, d1, n2, d2) = (uh + a, vh + c, uh + b, vh + d);
        if d1 <= 0 || d2 <= 0 || n1 < 0 || n2 < 0 {
            break;
        }
        let q = n1 / d1;
        if q != n2 / d2 {
            break;
        }
        let (Some(qc), Some(qd), Some(qv)) =
            (q.checked_mul(c), q.checked_mul(d), q.checked_mul(vh))
        else {
            break;
        };
        (a, c) = (c, a - qc);
        (b, d) = (d, b - qd);
        (uh, vh) = (vh, uh - qv);
    }
    (a, b, c, d)
}

/// `x / y` for `y > 0` and `x` a multiple of `y` (`x` itself when `y` is one).
fn div_exact(x: &BigInt, y: &BigInt) -> BigInt {
    if y.is_one() {
        x.clone()
    } else {
        x / y
    }
}

/// `x · y` of two rationals in lowest terms, in lowest terms: each numerator is divided by
/// its gcd with the other's denominator first (Knuth 4.5.1), so the product needs no gcd of
/// its own.
pub fn rat_mul(x: &BigRational, y: &BigRational) -> BigRational {
    if x.is_zero() || y.is_zero() {
        return BigRational::zero();
    }
    let (a, b, c, d) = (x.numer(), x.denom(), y.numer(), y.denom());
    let g1 = gcd(a, d);
    let g2 = gcd(c, b);
    let num = div_exact(a, &g1) * div_exact(c, &g2);
    let den = div_exact(b, &g2) * div_exact(d, &g1);
    BigRational::new_raw(num, den)
}

/// `x + y` of two rationals in lowest terms, in lowest terms (Knuth 4.5.1): with
/// `g = gcd(b, d)`, the sum `(a (d/g) + c (b/g)) / ((b/g) d)` shares with its denominator
/// only factors of `g`.
pub fn rat_add(x: &BigRational, y: &BigRational) -> BigRational {
    let (a, b, c, d) = (x.numer(), x.denom(), y.numer(), y.denom());
    if b.is_one() && d.is_one() {
        return BigRational::from_integer(a + c);
    }
    let g = gcd(b, d);
    if g.is_one() {
        return BigRational::new_raw(a * d + c * b, b * d);
    }
    let (bg, dg) = (b / &g, d / &g);
    let t = a * &dg + c * &bg;
    if t.is_zero() {
        return BigRational::zero();
    }
    let g2 = gcd(&t, &g);
    BigRational::new_raw(div_exact(&t, &g2), bg * div_exact(d, &g2))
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

    /// A xorshift stream of `u64`s from the seed `x`: the tests' fixed random inputs.
    fn xorshift(mut x: u64) -> impl FnMut() -> u64 {
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        }
    }

    #[test]
    fn the_division_of_small_integers_rounds_as_the_wide_conversion() {
        // Quotients of integers below 2^53 (the fast path) against the conversion by integer
        // division, bit for bit: ties, powers of two, the largest numerators and denominators.
        let mut next = xorshift(0x9E37_79B9_7F4A_7C15);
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
            pairs.push((if next().is_multiple_of(2) { a } else { -a }, b));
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
        let mut next = xorshift(0x2545_F491_4F6C_DD1D);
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

    /// A random big integer of up to `words` 64-bit words, from a xorshift stream.
    fn big(next: &mut impl FnMut() -> u64, words: usize) -> BigInt {
        let n = (next() as usize) % (words + 1);
        let digits: Vec<u64> = (0..n).map(|_| next()).collect();
        let mut x = BigInt::from(BigUint::new(
            digits
                .iter()
                .flat_map(|d| [*d as u32, (*d >> 32) as u32])
                .collect(),
        ));
        // Some short numbers, and some with few bits set.
        if next().is_multiple_of(4) {
            x >>= (next() % 200) as usize;
        }
        if next().is_multiple_of(2) {
            -x
        } else {
            x
        }
    }

    /// Lehmer's gcd against `num-bigint`'s on random numbers of up to 640 bits, with common
    /// factors of up to 320 bits and powers of two, and on the edge cases; the products and
    /// sums of rationals against `BigRational`'s.
    #[test]
    fn gcd_and_rational_arithmetic_agree_with_num_bigint() {
        let mut next = xorshift(0x2545_F491_4F6C_DD1D);
        let edge = [
            BigInt::zero(),
            BigInt::one(),
            BigInt::from(u64::MAX),
            BigInt::one() << 127,
            (BigInt::one() << 128) - 1,
            BigInt::one() << 200,
        ];
        for a in &edge {
            for b in &edge {
                assert_eq!(gcd(a, b), a.gcd(b), "gcd({a}, {b})");
            }
        }
        for _ in 0..3000 {
            let g = big(&mut next, 5);
            let a = big(&mut next, 5) * &g;
            let b = (big(&mut next, 5) * &g) << ((next() % 70) as usize);
            assert_eq!(gcd(&a, &b), a.gcd(&b), "gcd({a}, {b})");
            assert_eq!(gcd(&b, &a), a.gcd(&b));
            let d1 = big(&mut next, 3).abs() + 1;
            let d2 = (big(&mut next, 3).abs() + 1) * &g.abs().max(BigInt::one());
            let r1 = BigRational::new(a.clone(), d1);
            let r2 = BigRational::new(b.clone(), d2);
            assert_eq!(rat_mul(&r1, &r2), &r1 * &r2);
            assert_eq!(rat_add(&r1, &r2), &r1 + &r2);
            assert_eq!(rat_add(&r1, &-&r1), BigRational::zero());
            assert_eq!(rat_add(&r1, &r1), &r1 + &r1);
        }
    }
}
