//! Univariate arithmetic over ℚ: dense polynomials in one variable (the cyclotomic
//! generator `c`), remainders, inverses modulo an irreducible polynomial and resultants,
//! Chebyshev forms (`T_k(c)` and the change to the basis `T_0, T_1, …`), minimal polynomials
//! of elements of `ℚ[c]/(m)`, and certified enclosures of π, `cos` and `sin` (Machin's formula
//! and the Taylor series in integer fixed point, each with a bound on its error).
//!
//! Nothing here knows about contexts or fields: [`super::cyclo`] builds the cyclotomic field on
//! it, and [`super::ctx`] reduces normal forms with it.

use super::coeff::Q;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Zero};
use std::cell::RefCell;
use std::collections::HashMap;

/// A dense univariate polynomial over ℚ: `p[k]` is the coefficient of `c^k`.
pub type UPoly = Vec<Q>;

/// Drops trailing zero coefficients.
pub fn trim(mut p: UPoly) -> UPoly {
    while p.last().is_some_and(|c| c.is_zero()) {
        p.pop();
    }
    p
}

pub(super) fn uadd(a: &[Q], b: &[Q]) -> UPoly {
    let n = a.len().max(b.len());
    let z = Q::ZERO;
    trim(
        (0..n)
            .map(|i| a.get(i).unwrap_or(&z).add(b.get(i).unwrap_or(&z)))
            .collect(),
    )
}

pub(super) fn uscale(a: &[Q], k: &Q) -> UPoly {
    trim(a.iter().map(|c| c.mul(k)).collect())
}

pub(super) fn umul(a: &[Q], b: &[Q]) -> UPoly {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let mut out = vec![Q::ZERO; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        if x.is_zero() {
            continue;
        }
        for (j, y) in b.iter().enumerate() {
            out[i + j] = out[i + j].add(&x.mul(y));
        }
    }
    trim(out)
}

/// `a mod b` and the quotient (b nonzero).
pub(super) fn udivrem(a: &[Q], b: &[Q]) -> (UPoly, UPoly) {
    let b = trim(b.to_vec());
    let mut r = trim(a.to_vec());
    let Some(lb) = b.last().cloned() else {
        return (Vec::new(), r);
    };
    let inv = lb.inv().unwrap_or(Q::ONE);
    if r.len() < b.len() {
        return (Vec::new(), r);
    }
    let mut q = vec![Q::ZERO; r.len() - b.len() + 1];
    while r.len() >= b.len() && !r.is_empty() {
        let shift = r.len() - b.len();
        let f = r.last().cloned().unwrap_or(Q::ZERO).mul(&inv);
        for (i, c) in b.iter().enumerate() {
            r[shift + i] = r[shift + i].sub(&c.mul(&f));
        }
        q[shift] = f;
        r = trim(r);
    }
    (trim(q), r)
}

/// `p mod m`.
pub fn urem(p: &[Q], m: &[Q]) -> UPoly {
    udivrem(p, m).1
}

/// The inverse of `a` modulo the irreducible `m`, if `a ≠ 0`.
pub fn uinv(a: &[Q], m: &[Q]) -> Option<UPoly> {
    // Extended Euclid: s·a ≡ r (mod m).
    let (mut r0, mut r1) = (m.to_vec(), urem(a, m));
    let (mut s0, mut s1): (UPoly, UPoly) = (Vec::new(), vec![Q::ONE]);
    if r1.is_empty() {
        return None;
    }
    while r1.len() > 1 {
        let (q, r) = udivrem(&r0, &r1);
        let s = uadd(&s0, &uscale(&umul(&q, &s1), &Q::int(-1)));
        r0 = r1;
        r1 = r;
        s0 = s1;
        s1 = s;
        if r1.is_empty() {
            // A common factor: m is not irreducible or a is zero modulo m.
            return None;
        }
    }
    let k = r1.first()?.inv()?;
    Some(urem(&uscale(&s1, &k), m))
}

/// `Res(a, b) = lc(a)^deg b · Π_{a(α)=0} b(α)`, by the Euclidean algorithm.
pub fn resultant(a: &[Q], b: &[Q]) -> Q {
    let a = trim(a.to_vec());
    let b = trim(b.to_vec());
    if a.is_empty() || b.is_empty() {
        return Q::ZERO;
    }
    let (n, m) = (a.len() - 1, b.len() - 1);
    if m == 0 {
        return b[0].pow(n as u32);
    }
    if n == 0 {
        return a[0].pow(m as u32);
    }
    if n < m {
        let r = resultant(&b, &a);
        return if (n * m) % 2 == 1 { r.neg() } else { r };
    }
    // Res(a, b) = (-1)^{nm} Res(b, a) = (-1)^{nm} lc(b)^{n - deg r} Res(b, r), r = a mod b.
    let r = urem(&a, &b);
    if r.is_empty() {
        return Q::ZERO;
    }
    let dr = r.len() - 1;
    let lb = b[m].clone();
    let sub = resultant(&b, &r);
    let v = lb.pow((n - dr) as u32).mul(&sub);
    if (n * m) % 2 == 1 {
        v.neg()
    } else {
        v
    }
}

/// `T_k(c)` reduced modulo `m` (`k ≥ 0`).
pub fn chebyshev(k: u64, m: &[Q]) -> UPoly {
    let mut t0: UPoly = vec![Q::ONE];
    if k == 0 {
        return urem(&t0, m);
    }
    let mut t1: UPoly = urem(&[Q::ZERO, Q::ONE], m);
    for _ in 1..k {
        let t2 = urem(
            &uadd(&umul(&[Q::ZERO, Q::int(2)], &t1), &uscale(&t0, &Q::int(-1))),
            m,
        );
        t0 = t1;
        t1 = t2;
    }
    t1
}

/// `p` (power basis, degree < D) in the Chebyshev basis: `p = Σ b_k T_k(c)`.
pub fn to_chebyshev(p: &[Q]) -> UPoly {
    // c^e in the T basis, by c T_k = (T_{k+1} + T_{|k-1|}) / 2.
    let mut out: UPoly = Vec::new();
    let mut pow: UPoly = vec![Q::ONE];
    let half = Q::ratio(1, 2);
    for (e, a) in p.iter().enumerate() {
        if e > 0 {
            let mut next = vec![Q::ZERO; pow.len() + 1];
            for (k, b) in pow.iter().enumerate() {
                let h = b.mul(&half);
                next[k + 1] = next[k + 1].add(&h);
                let lo = if k == 0 { 1 } else { k - 1 };
                next[lo] = next[lo].add(&h);
            }
            pow = next;
        }
        if !a.is_zero() {
            out = uadd(&out, &uscale(&pow, a));
        }
    }
    out
}

/// The minimal polynomial over ℚ of `a` in `ℚ[c]/(m)` (monic, lowest degree first): the first
/// linear dependency among `1, a, a², …`.
pub fn element_min_poly(a: &[Q], m: &[Q]) -> UPoly {
    let d = m.len().saturating_sub(1).max(1);
    // Rows: the powers of a as vectors, reduced by Gaussian elimination; each row remembers
    // the combination of powers it is.
    let mut basis: Vec<(UPoly, UPoly)> = Vec::new();
    let mut pow: UPoly = vec![Q::ONE];
    for k in 0..=d {
        let mut v = urem(&pow, m);
        v.resize(d, Q::ZERO);
        let mut comb = vec![Q::ZERO; k + 1];
        comb[k] = Q::ONE;
        for (row, rc) in &basis {
            let Some(piv) = row.iter().position(|c| !c.is_zero()) else {
                continue;
            };
            if v[piv].is_zero() {
                continue;
            }
            let f = v[piv].div(&row[piv]).unwrap_or(Q::ZERO);
            for i in 0..d {
                v[i] = v[i].sub(&row[i].mul(&f));
            }
            let rc = rc.clone();
            comb.resize(comb.len().max(rc.len()), Q::ZERO);
            for (i, c) in rc.iter().enumerate() {
                comb[i] = comb[i].sub(&c.mul(&f));
            }
        }
        if v.iter().all(|c| c.is_zero()) {
            return trim(comb);
        }
        basis.push((v, comb));
        pow = urem(&umul(&pow, a), m);
    }
    Vec::new()
}

// ----- certified enclosures -----

/// `atan(1/x) · 2^p` in fixed point with its error bound in units of `2^-p`.
fn atan_inv(x: u64, p: u32) -> (BigInt, BigInt) {
    let x2 = BigInt::from(x) * BigInt::from(x);
    let mut s = (BigInt::one() << (p as usize)) / BigInt::from(x);
    let mut sum = BigInt::zero();
    let mut k: u64 = 0;
    while !s.is_zero() {
        let u = &s / BigInt::from(2 * k + 1);
        if k.is_multiple_of(2) {
            sum += u;
        } else {
            sum -= u;
        }
        s = &s / &x2;
        k += 1;
    }
    // Each of the k terms is off by less than 3 units, the tail by less than 2.
    (sum, BigInt::from(3 * k + 3))
}

/// An enclosure `[lo, hi] · 2^-p` of π.
pub(crate) fn pi_interval(p: u32) -> (BigInt, BigInt) {
    let (a, ea) = atan_inv(5, p);
    let (b, eb) = atan_inv(239, p);
    let v = a * 16 - b * 4;
    let e = ea * 16 + eb * 4;
    (&v - &e, &v + &e)
}

/// `cos(x)` for `x = xf · 2^-p` with `0 ≤ x ≤ 2`, as `(value · 2^p, error bound)`.
fn cos_fixed(xf: &BigInt, p: u32) -> (BigInt, BigInt) {
    let one = BigInt::one() << (p as usize);
    let x2 = (xf * xf) >> (p as usize);
    let mut t = one.clone();
    let mut sum = one;
    let mut k: u64 = 1;
    loop {
        t = ((&t * &x2) >> (p as usize)) / BigInt::from((2 * k - 1) * (2 * k));
        if t.is_zero() {
            break;
        }
        if k % 2 == 1 {
            sum -= &t;
        } else {
            sum += &t;
        }
        k += 1;
    }
    // x² is off by at most one unit and each term by less than 4 (the recurrence damps the
    // errors of the earlier ones); the alternating tail is below one unit.
    (sum, BigInt::from(4 * k + 8))
}

thread_local! {
    static COS_CACHE: RefCell<HashMap<(u64, u32), (BigInt, BigInt)>> = RefCell::new(HashMap::new());
}

/// An enclosure `[lo, hi] · 2^-prec` of `cos(2π/n)` for `n ≥ 4`.
pub fn cos_interval(n: u64, prec: u32) -> (BigInt, BigInt) {
    if let Some(v) = COS_CACHE.with(|c| c.borrow().get(&(n, prec)).cloned()) {
        return v;
    }
    let guard = 32 + 2 * (64 - n.leading_zeros());
    let p = prec + guard;
    let (pl, ph) = pi_interval(p);
    let nn = BigInt::from(n);
    // x ∈ [2 π_lo / n, 2 π_hi / n] ⊂ [0, π/2]; cos decreases there.
    let two = BigInt::from(2);
    let x_lo = Integer::div_floor(&(&pl * &two), &nn);
    let x_hi = -Integer::div_floor(&(-(&ph * &two)), &nn);
    let (c_hi_v, e1) = cos_fixed(&x_lo.max(BigInt::zero()), p);
    let (c_lo_v, e2) = cos_fixed(&x_hi, p);
    let lo = (c_lo_v - e2) >> (guard as usize);
    let hi = -((-(c_hi_v + e1)) >> (guard as usize));
    let out = (lo, hi);
    COS_CACHE.with(|c| {
        let mut c = c.borrow_mut();
        if c.len() > 4096 {
            c.clear();
        }
        c.insert((n, prec), out.clone());
    });
    out
}

/// `sin(x)` for `x = xf · 2^-p` with `0 ≤ x ≤ 2`, as `(value · 2^p, error bound)`.
fn sin_fixed(xf: &BigInt, p: u32) -> (BigInt, BigInt) {
    let x2 = (xf * xf) >> (p as usize);
    let mut t = xf.clone();
    let mut sum = xf.clone();
    let mut k: u64 = 1;
    loop {
        t = ((&t * &x2) >> (p as usize)) / BigInt::from((2 * k) * (2 * k + 1));
        if t.is_zero() {
            break;
        }
        if k % 2 == 1 {
            sum -= &t;
        } else {
            sum += &t;
        }
        k += 1;
    }
    // As for the cosine: x² off by one unit, each term by less than 4, the tail below one.
    (sum, BigInt::from(4 * k + 8))
}

thread_local! {
    static TURN_CACHE: RefCell<HashMap<(u64, u64, u32), TurnEnclosure>> = RefCell::new(HashMap::new());
}

/// Enclosures `[lo, hi] · 2^-prec` of `cos x` and `sin x`.
type TurnEnclosure = ((BigInt, BigInt), (BigInt, BigInt));

/// Enclosures `[lo, hi] · 2^-prec` of `cos(2πj/m)` and `sin(2πj/m)` for an angle in
/// `[0, π/4]` (`0 ≤ 8j ≤ m`): π by Machin's formula, then both Taylor series, each with its
/// error bound; `cos` decreases and `sin` increases there, so the ends of the enclosure of
/// the angle give the ends of theirs.
pub fn cos_sin_turn_interval(j: u64, m: u64, prec: u32) -> TurnEnclosure {
    if let Some(v) = TURN_CACHE.with(|c| c.borrow().get(&(j, m, prec)).cloned()) {
        return v;
    }
    let guard = 32 + 2 * (64 - m.leading_zeros());
    let p = prec + guard;
    let (pl, ph) = pi_interval(p);
    let mm = BigInt::from(m);
    let twoj = BigInt::from(2 * j);
    let x_lo = Integer::div_floor(&(&pl * &twoj), &mm).max(BigInt::zero());
    let x_hi = -Integer::div_floor(&(-(&ph * &twoj)), &mm);
    let (c_hi_v, e1) = cos_fixed(&x_lo, p);
    let (c_lo_v, e2) = cos_fixed(&x_hi, p);
    let (s_lo_v, e3) = sin_fixed(&x_lo, p);
    let (s_hi_v, e4) = sin_fixed(&x_hi, p);
    let down = |v: BigInt| v >> (guard as usize);
    let up = |v: BigInt| -((-v) >> (guard as usize));
    let out = (
        (down(c_lo_v - e2), up(c_hi_v + e1)),
        (down(s_lo_v - e3), up(s_hi_v + e4)),
    );
    TURN_CACHE.with(|c| {
        let mut c = c.borrow_mut();
        if c.len() > 4096 {
            c.clear();
        }
        c.insert((j, m, prec), out.clone());
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn qv(v: &[i64]) -> UPoly {
        v.iter().map(|x| Q::int(*x)).collect()
    }

    /// The minimal polynomial of `cos 40°`: `c³ - (3/4) c + 1/8`.
    fn m40() -> UPoly {
        vec![Q::ratio(1, 8), Q::ratio(-3, 4), Q::ZERO, Q::ONE]
    }

    #[test]
    fn enclosures_contain_the_cosine() {
        for n in [4u64, 5, 7, 36, 360, 1000] {
            let (lo, hi) = cos_interval(n, 60);
            let s = (1u64 << 60) as f64;
            let l = num_traits::ToPrimitive::to_f64(&lo).unwrap_or(0.0) / s;
            let h = num_traits::ToPrimitive::to_f64(&hi).unwrap_or(0.0) / s;
            let c = (2.0 * std::f64::consts::PI / n as f64).cos();
            assert!(l <= c + 1e-15 && c <= h + 1e-15 && h - l < 1e-15, "n = {n}");
        }
    }

    #[test]
    fn enclosures_of_a_turn_contain_cosine_and_sine() {
        for (j, m) in [(0u64, 8u64), (1, 8), (1, 360), (1, 2520), (3, 100)] {
            let ((cl, ch), (sl, sh)) = cos_sin_turn_interval(j, m, 60);
            let s = (1u64 << 60) as f64;
            let f = |x: &BigInt| num_traits::ToPrimitive::to_f64(x).unwrap_or(f64::NAN) / s;
            let x = 2.0 * std::f64::consts::PI * j as f64 / m as f64;
            assert!(
                f(&cl) <= x.cos() + 1e-15 && x.cos() <= f(&ch) + 1e-15,
                "{j}/{m}"
            );
            assert!(
                f(&sl) <= x.sin() + 1e-15 && x.sin() <= f(&sh) + 1e-15,
                "{j}/{m}"
            );
        }
    }

    #[test]
    fn inverse_and_resultant() {
        let m = m40();
        let a = qv(&[1, 2, 3]);
        let i = uinv(&a, &m).unwrap();
        assert_eq!(urem(&umul(&a, &i), &m), vec![Q::ONE]);
        // No inverse of zero, nor of a multiple of the modulus.
        assert_eq!(uinv(&[], &m), None);
        assert_eq!(uinv(&umul(&m, &qv(&[2, 1])), &m), None);
        // Res(x² - 2, x) = -2.
        assert_eq!(resultant(&qv(&[-2, 0, 1]), &qv(&[0, 1])), Q::int(-2));
        let mp = element_min_poly(&qv(&[0, 1]), &m);
        assert_eq!(mp, m);
        let mp2 = element_min_poly(&chebyshev(3, &m), &m);
        // cos(120°) = -1/2.
        assert_eq!(mp2, vec![Q::ratio(1, 2), Q::ONE]);
    }

    #[test]
    fn chebyshev_forms() {
        // T_2 = 2c² - 1, T_3 = 4c³ - 3c, far from the modulus.
        let m = qv(&[0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]);
        assert_eq!(chebyshev(2, &m), qv(&[-1, 0, 2]));
        assert_eq!(chebyshev(3, &m), qv(&[0, -3, 0, 4]));
        // c² = (T_0 + T_2)/2 and back.
        assert_eq!(
            to_chebyshev(&qv(&[0, 0, 1])),
            vec![Q::ratio(1, 2), Q::ZERO, Q::ratio(1, 2)]
        );
        assert_eq!(to_chebyshev(&chebyshev(3, &m)), qv(&[0, 0, 0, 1]));
    }
}
