//! The real cyclotomic field `ℚ(c)`, `c = cos(2π/N)`.
//!
//! Every rational multiple of π has its cosine and sine in `ℚ(cos 2π/N)` for a suitable `N`
//! (with `4 | N`, `sin(2πk/N) = cos(2π(N/4 - k)/N)`), and `cos(2πk/N) = T_k(c)` (Chebyshev).
//! The minimal polynomial `Ψ_N` of `c` has degree `φ(N)/2` and is irreducible, so `ℚ(c)` is a
//! field and reducing modulo `Ψ_N` is an exact zero test. `Ψ_N` comes from the cyclotomic
//! polynomial: `Φ_N(z) = z^{φ(N)/2} Ψ(z + 1/z)` up to the scaling `z + 1/z = 2c`.
//!
//! This module holds the field itself over the univariate arithmetic of `exact::upoly`: the
//! minimal polynomial, the product of two numbers of the field reduced as it is formed
//! (`field_mul`, which `Ctx::field_product` uses), the cosines of the field in the Chebyshev
//! basis used for display, and the square roots of rationals that lie in the field.

use super::coeff::Q;
use super::upoly::{to_chebyshev, trim, uadd, udivrem, umul, urem, uscale, UPoly};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, Zero};
use std::cell::RefCell;
use std::collections::HashMap;

/// The largest degree `D = φ(N)/2` of a field that is used: a reduced value has degree
/// `D - 1` in `c`, which must fit the polynomial exponent limit of 127. A product of two
/// reduced values of degree `2·(D - 1)` above that limit is never formed as a polynomial: it is
/// reduced modulo the minimal polynomial as it is multiplied (`Ctx::field_product`).
pub const MAX_DEGREE: u64 = 128;

/// Euler's totient.
pub fn euler_phi(n: u64) -> u64 {
    let mut m = n;
    let mut out = n;
    let mut p = 2;
    while p * p <= m {
        if m.is_multiple_of(p) {
            while m.is_multiple_of(p) {
                m /= p;
            }
            out -= out / p;
        }
        p += 1;
    }
    if m > 1 {
        out -= out / m;
    }
    out
}

fn mobius(n: u64) -> i32 {
    let mut m = n;
    let mut k = 0;
    let mut p = 2;
    while p * p <= m {
        if m.is_multiple_of(p) {
            m /= p;
            if m.is_multiple_of(p) {
                return 0;
            }
            k += 1;
        }
        p += 1;
    }
    if m > 1 {
        k += 1;
    }
    if k % 2 == 0 {
        1
    } else {
        -1
    }
}

/// The cyclotomic polynomial `Φ_n` (integer coefficients), as `Π_{d|n} (z^d - 1)^{μ(n/d)}`.
fn cyclotomic(n: u64) -> UPoly {
    let mut num: UPoly = vec![Q::ONE];
    let mut den: UPoly = vec![Q::ONE];
    for d in 1..=n {
        if !n.is_multiple_of(d) {
            continue;
        }
        let mut f = vec![Q::ZERO; d as usize + 1];
        f[0] = Q::int(-1);
        f[d as usize] = Q::ONE;
        match mobius(n / d) {
            1 => num = umul(&num, &f),
            -1 => den = umul(&den, &f),
            _ => {}
        }
    }
    udivrem(&num, &den).0
}

/// The monic minimal polynomial of `cos(2π/n)` (`n ≥ 3`), of degree `φ(n)/2`.
pub fn cos_min_poly(n: u64) -> UPoly {
    let phi = cyclotomic(n);
    let m = (phi.len() - 1) / 2;
    // Φ(z) = Σ b_k z^m (z + 1/z)^k: peel off the highest power of (z + 1/z) at a time.
    let mut rest = phi;
    let mut b = vec![Q::ZERO; m + 1];
    for k in (0..=m).rev() {
        let bk = rest.get(m + k).cloned().unwrap_or(Q::ZERO);
        if bk.is_zero() {
            continue;
        }
        // z^{m-k} (z² + 1)^k = Σ_j C(k, j) z^{m-k+2j}.
        let mut binom = BigInt::one();
        for j in 0..=k {
            let idx = m - k + 2 * j;
            let c = Q::from_big(num_rational::BigRational::from_integer(binom.clone()));
            if let Some(slot) = rest.get_mut(idx) {
                *slot = slot.sub(&bk.mul(&c));
            }
            binom = binom * BigInt::from(k - j) / BigInt::from(j + 1);
        }
        b[k] = bk;
    }
    // x = 2c: Ψ(2c) = Σ b_k 2^k c^k, made monic.
    let top = Q::int(2).pow(m as u32);
    let inv = top.inv().unwrap_or(Q::ONE);
    b.iter()
        .enumerate()
        .map(|(k, bk)| bk.mul(&Q::int(2).pow(k as u32)).mul(&inv))
        .collect()
}

/// `c^k mod m` for `k = 0 … 2(D - 1)` (`D = deg m`), the powers a product of two reduced values
/// can reach, as integer vectors over one common denominator.
struct PowerTable {
    rows: Vec<Vec<BigInt>>,
    den: BigInt,
}

thread_local! {
    static POWER_TABLES: RefCell<HashMap<u64, std::rc::Rc<PowerTable>>> = RefCell::new(HashMap::new());
}

/// The [`PowerTable`] of the field `n` with minimal polynomial `m`, remembered per `n`.
fn power_table(n: u64, m: &[Q]) -> std::rc::Rc<PowerTable> {
    if let Some(t) = POWER_TABLES.with(|c| c.borrow().get(&n).cloned()) {
        return t;
    }
    let d = m.len().saturating_sub(1);
    let mut rats: Vec<UPoly> = Vec::with_capacity(2 * d);
    let mut cur: UPoly = urem(&[Q::ONE], m);
    for _ in 0..(2 * d).max(1) {
        rats.push(cur.clone());
        let mut next = vec![Q::ZERO];
        next.extend(cur.iter().cloned());
        cur = urem(&next, m);
    }
    let mut den = BigInt::one();
    for r in &rats {
        for c in r {
            den = Q::lcm_denoms(&den, &c.denom());
        }
    }
    let rows = rats
        .iter()
        .map(|r| {
            let mut row = vec![BigInt::zero(); d];
            for (i, c) in r.iter().enumerate() {
                if let Some(slot) = row.get_mut(i) {
                    *slot = c.numer() * (&den / c.denom());
                }
            }
            row
        })
        .collect();
    let t = std::rc::Rc::new(PowerTable { rows, den });
    POWER_TABLES.with(|c| {
        c.borrow_mut().insert(n, t.clone());
    });
    t
}

/// `u` as integers over a common denominator.
fn to_integers(u: &[Q]) -> (Vec<BigInt>, BigInt) {
    let mut den = BigInt::one();
    for c in u {
        den = Q::lcm_denoms(&den, &c.denom());
    }
    let ints = u.iter().map(|c| c.numer() * (&den / c.denom())).collect();
    (ints, den)
}

/// `a · b mod m` for reduced `a`, `b` of the field `n`: the convolution and the reduction by
/// the power table in integers, one division per coefficient at the end (rational arithmetic
/// throughout would spend its time in the gcds of every partial sum).
pub(super) fn field_mul(a: &[Q], b: &[Q], n: u64, m: &[Q]) -> UPoly {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let d = m.len().saturating_sub(1);
    let (ia, da) = to_integers(a);
    let (ib, db) = to_integers(b);
    let mut conv = vec![BigInt::zero(); ia.len() + ib.len() - 1];
    for (i, x) in ia.iter().enumerate() {
        if x.is_zero() {
            continue;
        }
        for (j, y) in ib.iter().enumerate() {
            if !y.is_zero() {
                conv[i + j] += x * y;
            }
        }
    }
    let table = power_table(n, m);
    let mut out = vec![BigInt::zero(); d];
    for (k, x) in conv.iter().enumerate() {
        if x.is_zero() {
            continue;
        }
        if k < d {
            out[k] += x * &table.den;
            continue;
        }
        let row = match table.rows.get(k) {
            Some(r) => std::borrow::Cow::Borrowed(r),
            None => {
                // Beyond the table (operands not reduced): the remainder of c^k.
                let mut xk = vec![Q::ZERO; k];
                xk.push(Q::ONE);
                let r = urem(&xk, m);
                std::borrow::Cow::Owned(
                    (0..d)
                        .map(|i| {
                            r.get(i)
                                .map_or_else(BigInt::zero, |c| c.numer() * (&table.den / c.denom()))
                        })
                        .collect::<Vec<BigInt>>(),
                )
            }
        };
        for (o, t) in out.iter_mut().zip(row.iter()) {
            if !t.is_zero() {
                *o += x * t;
            }
        }
    }
    let den = da * db * &table.den;
    trim(
        out.into_iter()
            .map(|x| Q::from_big(num_rational::BigRational::new(x, den.clone())))
            .collect(),
    )
}

thread_local! {
    static COS_TABLES: RefCell<HashMap<u64, std::rc::Rc<Vec<UPoly>>>> = RefCell::new(HashMap::new());
}

/// `cos(2πk/n)` for `k = 0 … n/2` in the Chebyshev basis of `ℚ(cos 2π/n)` (`m` the minimal
/// polynomial), remembered per `n`.
pub fn cos_table(n: u64, m: &[Q]) -> std::rc::Rc<Vec<UPoly>> {
    if let Some(t) = COS_TABLES.with(|c| c.borrow().get(&n).cloned()) {
        return t;
    }
    let mut out = Vec::new();
    let mut t0: UPoly = vec![Q::ONE];
    let mut t1: UPoly = urem(&[Q::ZERO, Q::ONE], m);
    out.push(to_chebyshev(&urem(&t0, m)));
    for _ in 1..=n / 2 {
        out.push(to_chebyshev(&t1));
        let t2 = urem(
            &uadd(&umul(&[Q::ZERO, Q::int(2)], &t1), &uscale(&t0, &Q::int(-1))),
            m,
        );
        t0 = t1;
        t1 = t2;
    }
    let t = std::rc::Rc::new(out);
    COS_TABLES.with(|c| {
        c.borrow_mut().insert(n, t.clone());
    });
    t
}

// ----- square roots of rationals in the field -----

/// For a positive integer `s`, its square-free part's prime factors and the integer `r` with
/// `s = r² · Π p`; `None` if a cofactor could not be factored (and is not a square).
pub fn squarefree_primes(s: &BigInt) -> Option<(BigInt, Vec<u64>)> {
    let mut rest = s.abs();
    let mut root = BigInt::one();
    let mut primes = Vec::new();
    let mut p: u64 = 2;
    while p < 100_000 {
        let bp = BigInt::from(p);
        if &bp * &bp > rest {
            break;
        }
        let mut e = 0;
        while (&rest % &bp).is_zero() {
            rest /= &bp;
            e += 1;
        }
        for _ in 0..e / 2 {
            root *= &bp;
        }
        if e % 2 == 1 {
            primes.push(p);
        }
        p += if p == 2 { 1 } else { 2 };
    }
    if rest.is_one() {
        return Some((root, primes));
    }
    let bp = BigInt::from(p);
    if &bp * &bp > rest {
        // What is left is a prime.
        let q = num_traits::ToPrimitive::to_u64(&rest)?;
        primes.push(q);
        return Some((root, primes));
    }
    let r = rest.sqrt();
    if &r * &r == rest {
        // A square of unfactored primes (all of them above 10⁵).
        return Some((root * r, primes));
    }
    // Some prime above 10⁵ occurs to an odd power.
    Some((root, vec![u64::MAX]))
}

/// Whether `√p` (p prime) lies in `ℚ(cos 2π/n)` for `4 | n`.
pub fn prime_root_in_field(p: u64, n: u64) -> bool {
    if p == 2 {
        n.is_multiple_of(8)
    } else {
        p != u64::MAX && n.is_multiple_of(p)
    }
}

/// The Legendre symbol `(a/p)` for an odd prime `p`.
fn legendre(a: u64, p: u64) -> i64 {
    let a = a % p;
    if a == 0 {
        return 0;
    }
    // Euler's criterion.
    let mut r: u128 = 1;
    let mut b = a as u128;
    let mut e = (p - 1) / 2;
    let m = p as u128;
    while e > 0 {
        if e & 1 == 1 {
            r = r * b % m;
        }
        b = b * b % m;
        e >>= 1;
    }
    if r == 1 {
        1
    } else {
        -1
    }
}

/// `√p` for a prime `p` with [`prime_root_in_field`], as a combination `Σ w_k cos(2πk/n)`:
/// `√2 = 2 cos(π/4)`; for odd `p` the Gauss sum `Σ (a/p) ζ_p^a`, which is `√p` when
/// `p ≡ 1 (mod 4)` (a sum of cosines) and `i√p` when `p ≡ 3 (mod 4)` (then `√p` is the sum of
/// the sines, `sin x = cos(2π(n/4)/n - x)`).
pub fn prime_root_as_cosines(p: u64, n: u64) -> Vec<(Q, u64)> {
    if p == 2 {
        return vec![(Q::int(2), n / 8)];
    }
    let step = n / p;
    let quarter = n / 4;
    let mut out = Vec::new();
    for a in 1..p {
        let l = legendre(a, p);
        if p % 4 == 1 {
            out.push((Q::int(l), a * step));
        } else {
            // sin(2π a/p) = cos(2π (n/4 - a n/p)/n), an index taken modulo n.
            let k = (quarter + n - (a * step) % n) % n;
            out.push((Q::int(l), k));
        }
    }
    out
}

/// `N` for the field holding every angle whose fractions of a turn have denominator dividing
/// `m`: the least multiple of 4 and `m`.
pub fn field_for(m: u64) -> u64 {
    m.lcm(&4)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimal_polynomials() {
        // cos(2π/9) = cos 40°: 8c³ - 6c + 1 = 0.
        let m = cos_min_poly(9);
        assert_eq!(
            m,
            vec![Q::ratio(1, 8), Q::ratio(-3, 4), Q::ZERO, Q::ONE],
            "{m:?}"
        );
        // cos(2π/8) = √2/2: c² = 1/2.
        assert_eq!(cos_min_poly(8), vec![Q::ratio(-1, 2), Q::ZERO, Q::ONE]);
        for n in [5u64, 7, 12, 36, 360, 28] {
            assert_eq!(
                cos_min_poly(n).len() as u64 - 1,
                euler_phi(n) / 2,
                "n = {n}"
            );
        }
    }

    #[test]
    fn field_mul_is_the_product_modulo_the_minimal_polynomial() {
        // Degree 96 (half degrees): a product of reduced values reaches degree 190.
        let n = 720;
        let m = cos_min_poly(n);
        assert_eq!(m.len() - 1, 96);
        let mut seed: u64 = 7;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) as i64 % 19 - 9
        };
        for len in [1usize, 2, 50, 96] {
            let a: UPoly = trim(
                (0..len)
                    .map(|_| Q::ratio(next(), 1 + next().abs()))
                    .collect(),
            );
            let b: UPoly = trim((0..96).map(|_| Q::ratio(next(), 3)).collect());
            assert_eq!(
                field_mul(&a, &b, n, &m),
                urem(&umul(&a, &b), &m),
                "len {len}"
            );
        }
    }

    #[test]
    fn square_roots_of_primes_in_the_field() {
        // √2 = 2 cos(π/4) needs 8 | N; √3 = 2 cos(π/6) lies in ℚ(cos 2π/12).
        assert!(prime_root_in_field(2, 8) && !prime_root_in_field(2, 12));
        assert!(prime_root_in_field(3, 12) && !prime_root_in_field(3, 8));
        assert_eq!(prime_root_as_cosines(2, 24), vec![(Q::int(2), 3)]);
        // 12 = 2² · 3; 45 = 3² · 5.
        let (r, ps) = squarefree_primes(&BigInt::from(12)).unwrap();
        assert_eq!((r, ps), (BigInt::from(2), vec![3]));
        let (r, ps) = squarefree_primes(&BigInt::from(45)).unwrap();
        assert_eq!((r, ps), (BigInt::from(3), vec![5]));
        assert_eq!(field_for(9), 36);
        assert_eq!(field_for(8), 8);
    }
}
