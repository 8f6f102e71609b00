//! The real cyclotomic field `ℚ(c)`, `c = cos(2π/N)`.
//!
//! Every rational multiple of π has its cosine and sine in `ℚ(cos 2π/N)` for a suitable `N`
//! (with `4 | N`, `sin(2πk/N) = cos(2π(N/4 - k)/N)`), and `cos(2πk/N) = T_k(c)` (Chebyshev).
//! The minimal polynomial `Ψ_N` of `c` has degree `φ(N)/2` and is irreducible, so `ℚ(c)` is a
//! field and reducing modulo `Ψ_N` is an exact zero test. `Ψ_N` comes from the cyclotomic
//! polynomial: `Φ_N(z) = z^{φ(N)/2} Ψ(z + 1/z)` up to the scaling `z + 1/z = 2c`.
//!
//! This module holds the univariate arithmetic (dense polynomials in `c` over ℚ), the minimal
//! polynomial, certified enclosures of `c` (π by Machin's formula and the cosine's Taylor
//! series in integer fixed point, each with a bound on its error), the Chebyshev basis used
//! for display, and the square roots of rationals that lie in the field.

use super::coeff::Q;
use super::ctx::{upoly_to_poly, Ctx, XResult};
use super::poly::{Poly, Var, MAX_EXPONENT};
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

/// A dense univariate polynomial over ℚ: `p[k]` is the coefficient of `c^k`.
pub type UPoly = Vec<Q>;

/// Drops trailing zero coefficients.
pub fn trim(mut p: UPoly) -> UPoly {
    while p.last().is_some_and(|c| c.is_zero()) {
        p.pop();
    }
    p
}

fn uadd(a: &[Q], b: &[Q]) -> UPoly {
    let n = a.len().max(b.len());
    let z = Q::ZERO;
    trim(
        (0..n)
            .map(|i| a.get(i).unwrap_or(&z).add(b.get(i).unwrap_or(&z)))
            .collect(),
    )
}

fn uscale(a: &[Q], k: &Q) -> UPoly {
    trim(a.iter().map(|c| c.mul(k)).collect())
}

fn umul(a: &[Q], b: &[Q]) -> UPoly {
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
fn udivrem(a: &[Q], b: &[Q]) -> (UPoly, UPoly) {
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
fn field_mul(a: &[Q], b: &[Q], n: u64, m: &[Q]) -> UPoly {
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

impl Ctx {
    /// `a · b` when both contain the cyclotomic generator `c` and their degrees in `c` add up
    /// to more than the polynomial exponent limit, with every power `c^k` of the product
    /// replaced by its remainder modulo the minimal polynomial as it is formed (so the result
    /// has degree below `D` in `c`); `None` otherwise (the ordinary product is formed and
    /// reduced afterwards). The result is equal to `a · b` modulo the field's relation, which is
    /// all a product's callers rely on, since they reduce it.
    pub(crate) fn field_product(&self, a: &Poly, b: &Poly) -> XResult<Option<Poly>> {
        let Some((v, n, m)) = self.cyclo() else {
            return Ok(None);
        };
        let (da, db) = (a.degree(v), b.degree(v));
        if da + db <= MAX_EXPONENT {
            return Ok(None);
        }
        let d = m.len().saturating_sub(1);
        // A number of the field: dense arithmetic.
        if let (Some(ua), Some(ub)) = (poly_to_upoly_only(a, v), poly_to_upoly_only(b, v)) {
            self.charge((ua.len() * ub.len() + d * d) as u64)?;
            return Ok(Some(upoly_to_poly(&field_mul(&ua, &ub, n, &m), v)?));
        }
        // Coefficients in the other generators: Σ_k (Σ_{i+j=k} a_i b_j) (c^k mod m).
        let pa = a.split_var(v);
        let pb = b.split_var(v);
        let mut by_power: Vec<Poly> = vec![Poly::zero(); pa.len() + pb.len()];
        for (i, x) in pa.iter().enumerate() {
            if x.is_zero() {
                continue;
            }
            for (j, y) in pb.iter().enumerate() {
                if y.is_zero() {
                    continue;
                }
                let xy = self.product(x, y)?;
                if let Some(slot) = by_power.get_mut(i + j) {
                    *slot = slot.try_add(&xy)?;
                }
            }
        }
        let mut acc = Poly::zero();
        for (k, coeff) in by_power.into_iter().enumerate() {
            if coeff.is_zero() {
                continue;
            }
            let mut x = vec![Q::ZERO; k];
            x.push(Q::ONE);
            let rp = upoly_to_poly(&field_mul(&x, &[Q::ONE], n, &m), v)?;
            acc = acc.try_add(&self.product(&coeff, &rp)?)?;
        }
        Ok(Some(acc))
    }
}

/// `p` as a dense polynomial in `v`, if `v` is its only variable.
fn poly_to_upoly_only(p: &Poly, v: Var) -> Option<UPoly> {
    let mut out: UPoly = Vec::new();
    for t in p.terms() {
        if t.vars().iter().any(|(w, _)| *w != v) {
            return None;
        }
        let e = t.exp(v) as usize;
        if out.len() <= e {
            out.resize(e + 1, Q::ZERO);
        }
        out[e] = out[e].add(t.coeff);
    }
    Some(trim(out))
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

    fn qv(v: &[i64]) -> UPoly {
        v.iter().map(|x| Q::int(*x)).collect()
    }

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
    fn the_field_product_is_the_product_modulo_the_minimal_polynomial() {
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
        // In a context: cos(0.5°)·cos(0.5°) = (1 + cos 1°)/2, formed without degree 190.
        let ctx = Ctx::new();
        let v = ctx.adjoin_cyclo(n).unwrap();
        let c95 = ctx.cyclo_cos(95).unwrap();
        assert_eq!(c95.degree(v), 95);
        let sq = ctx.mul(&c95, &c95).unwrap();
        let want = Poly::one()
            .add(&ctx.cyclo_cos(190).unwrap())
            .scale(&Q::ratio(1, 2));
        assert_eq!(sq, want);
        // With a free symbol beside the field's generator.
        let x = Poly::var(ctx.free("x").unwrap());
        let xc = ctx.mul(&x, &c95).unwrap();
        let p = ctx.mul(&xc, &xc).unwrap();
        assert_eq!(p, ctx.mul(&ctx.mul(&x, &x).unwrap(), &want).unwrap());
        assert!(p.degree(v) < 96);
    }

    #[test]
    fn inverse_and_resultant() {
        let m = cos_min_poly(9);
        let a = qv(&[1, 2, 3]);
        let i = uinv(&a, &m).unwrap();
        assert_eq!(urem(&umul(&a, &i), &m), vec![Q::ONE]);
        // Res(x² - 2, x) = -2.
        assert_eq!(resultant(&qv(&[-2, 0, 1]), &qv(&[0, 1])), Q::int(-2));
        let mp = element_min_poly(&qv(&[0, 1]), &m);
        assert_eq!(mp, m);
        let mp2 = element_min_poly(&chebyshev(3, &m), &m);
        // cos(120°) = -1/2.
        assert_eq!(mp2, vec![Q::ratio(1, 2), Q::ONE]);
    }
}
