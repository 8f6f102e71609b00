//! Greatest common divisors of multivariate polynomials over ℚ.
//!
//! The gcd is computed by recursion on a main variable `v`: each operand is written as its
//! content in `v` (the gcd of its coefficients, polynomials in fewer variables, found
//! recursively) times its primitive part; the gcd is the gcd of the contents times the gcd of
//! the primitive parts, and the latter is the last nonzero term of a *primitive*
//! pseudo-remainder sequence in `v` (every remainder replaced by its primitive part, so the
//! coefficients stay as small as the gcd itself allows). Every quotient is an exact division
//! that is checked, and every product is charged to the caller's work account, so a blow-up
//! is an error (the caller's work limit), never a hang and never a wrong answer.
//!
//! Over ℚ the gcd is unique up to a nonzero rational; the one returned has integer
//! coefficients with no common factor and a positive leading coefficient (in the polynomials'
//! term order), and the gcd of two zero polynomials is zero.

use super::{Poly, PolyError, Var};
use crate::budget;
use crate::exact::coeff::Q;
use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};

/// The work a gcd without a caller's account may do, in term operations.
pub const GCD_WORK_LIMIT: u64 = 50_000_000;

/// A work account: called with the cost of each product (in term operations) before it is
/// formed; an error stops the gcd.
type Charge<'a, E> = &'a mut dyn FnMut(u64) -> Result<(), E>;

fn cost(a: &Poly, b: &Poly) -> u64 {
    (a.len() as u64).saturating_mul(b.len() as u64).max(1)
}

/// `p` scaled by a nonzero rational to integer coefficients without a common factor and a
/// positive leading coefficient (zero stays zero).
fn integer_primitive(p: &Poly) -> Poly {
    if p.is_zero() {
        return Poly::zero();
    }
    let mut den = BigInt::one();
    for c in p.coeffs() {
        den = Q::lcm_denoms(&den, &c.denom());
    }
    // Integer coefficients first, then their common factor divided out.
    let scaled = p.scale(&Q::from_big(num_rational::BigRational::from_integer(den)));
    let mut g = BigInt::zero();
    for c in scaled.coeffs() {
        g = num_integer::Integer::gcd(&g, &c.numer());
    }
    let g = g.abs();
    let mut out = if g.is_zero() || g.is_one() {
        scaled
    } else {
        scaled.scale(&Q::from_big(num_rational::BigRational::new(
            BigInt::one(),
            g,
        )))
    };
    if out.leading().is_some_and(|t| t.coeff.signum() < 0) {
        out = out.neg();
    }
    out
}

impl Poly {
    /// The partial derivative in `v`.
    pub fn derivative(&self, v: Var) -> Poly {
        let parts = self.split_var(v);
        let mut out = Poly::zero();
        for (k, c) in parts.iter().enumerate().skip(1) {
            if c.is_zero() {
                continue;
            }
            let term = if k > 1 {
                // k - 1 ≤ 126: the exponent of an existing term, so the monomial packs.
                match c.mul_monomial(&[(v, (k - 1) as u32)]) {
                    Ok(t) => t,
                    Err(_) => continue,
                }
            } else {
                c.clone()
            };
            out = out.add(&term.scale(&Q::int(k as i64)));
        }
        out
    }

    /// The greatest common divisor over ℚ (see the module documentation for its
    /// normalisation), within [`GCD_WORK_LIMIT`] and the statement's memory and time limits.
    pub fn gcd(&self, o: &Poly) -> Result<Poly, PolyError> {
        let mut used = 0u64;
        let mut charge = |n: u64| -> Result<(), PolyError> {
            used = used.saturating_add(n);
            if used > GCD_WORK_LIMIT {
                return Err(PolyError::WorkLimit(GCD_WORK_LIMIT));
            }
            budget::check()?;
            Ok(())
        };
        gcd_with(self, o, &mut charge)
    }

    /// Whether `self` has no repeated factor of positive degree: the gcd of `self` and all
    /// its partial derivatives is a constant (in characteristic 0, a repeated irreducible
    /// factor divides every partial derivative, and a factor that is not repeated does not
    /// divide the derivative in a variable it contains). Constants are square-free.
    pub fn is_squarefree_with<E: From<PolyError>>(&self, charge: Charge<'_, E>) -> Result<bool, E> {
        if self.as_constant().is_some() {
            return Ok(true);
        }
        let mut g = self.clone();
        for v in self.vars() {
            g = gcd_with(&g, &self.derivative(v), charge)?;
            if g.as_constant().is_some() {
                return Ok(true);
            }
        }
        Ok(false)
    }
}

/// The gcd of `a` and `b` over ℚ, charging each product to `charge`.
pub fn gcd_with<E: From<PolyError>>(a: &Poly, b: &Poly, charge: Charge<'_, E>) -> Result<Poly, E> {
    if a.is_zero() {
        return Ok(integer_primitive(b));
    }
    if b.is_zero() {
        return Ok(integer_primitive(a));
    }
    if a.as_constant().is_some() || b.as_constant().is_some() {
        return Ok(Poly::one());
    }
    // A variable of one operand only: the gcd divides the other's content in it.
    let av = a.vars();
    let bv = b.vars();
    if let Some(v) = av.iter().find(|v| !bv.contains(v)) {
        let ca = content_with(a, *v, charge)?;
        return gcd_with(&ca, b, charge);
    }
    if let Some(v) = bv.iter().find(|v| !av.contains(v)) {
        let cb = content_with(b, *v, charge)?;
        return gcd_with(a, &cb, charge);
    }
    // Same variables: recurse on the one of least degree (the shortest sequence).
    let Some(v) = av
        .iter()
        .copied()
        .min_by_key(|v| a.degree(*v).min(b.degree(*v)))
    else {
        return Ok(Poly::one());
    };
    let ca = content_with(a, v, charge)?;
    let cb = content_with(b, v, charge)?;
    let pa = exact_quotient(a, &ca, charge)?;
    let pb = exact_quotient(b, &cb, charge)?;
    let c = gcd_with(&ca, &cb, charge)?;
    let g = primitive_gcd(&pa, &pb, v, charge)?;
    charge(cost(&c, &g))?;
    Ok(integer_primitive(&c.mul(&g)?))
}

/// The content of `p` in `v`: the gcd of its coefficients as a polynomial in `v`.
fn content_with<E: From<PolyError>>(p: &Poly, v: Var, charge: Charge<'_, E>) -> Result<Poly, E> {
    let mut parts: Vec<Poly> = p
        .split_var(v)
        .into_iter()
        .filter(|c| !c.is_zero())
        .collect();
    // Short ones first: the gcd is found sooner, and a constant ends the search.
    parts.sort_by_key(|c| c.len());
    let mut g = Poly::zero();
    for c in &parts {
        g = gcd_with(&g, c, charge)?;
        if g.as_constant().is_some() {
            return Ok(Poly::one());
        }
    }
    Ok(g)
}

/// `p / d`, which must be exact; anything else is an internal error.
fn exact_quotient<E: From<PolyError>>(
    p: &Poly,
    d: &Poly,
    charge: Charge<'_, E>,
) -> Result<Poly, E> {
    charge(cost(p, d).saturating_mul(2))?;
    match p.try_div_exact(d)? {
        Some(q) => Ok(q),
        None => Err(PolyError::Internal("a polynomial gcd does not divide").into()),
    }
}

/// The primitive part of `p` in `v`, scaled to integer coefficients.
fn primitive_part<E: From<PolyError>>(p: &Poly, v: Var, charge: Charge<'_, E>) -> Result<Poly, E> {
    let c = content_with(p, v, charge)?;
    let q = if c.as_constant().is_some() {
        p.clone()
    } else {
        exact_quotient(p, &c, charge)?
    };
    Ok(integer_primitive(&q))
}

/// The leading coefficient in `v`.
fn lead_in(p: &Poly, v: Var) -> Poly {
    p.split_var(v).pop().unwrap_or_default()
}

/// The pseudo-remainder of `a` by `b` in `v`: `r = l^k a - q b` with `l` the leading
/// coefficient of `b` in `v` and `deg_v r < deg_v b` (one factor `l` per reduction step).
fn pseudo_remainder<E: From<PolyError>>(
    a: &Poly,
    b: &Poly,
    v: Var,
    charge: Charge<'_, E>,
) -> Result<Poly, E> {
    let n = b.degree(v);
    let lb = lead_in(b, v);
    let mut r = a.clone();
    while !r.is_zero() && r.degree(v) >= n {
        let k = r.degree(v) - n;
        let lr = lead_in(&r, v);
        charge(cost(&lb, &r).saturating_add(cost(&lr, b)))?;
        let shifted = if k > 0 {
            lr.mul_monomial(&[(v, k)])?
        } else {
            lr
        };
        let next = lb.mul(&r)?.try_sub(&shifted.mul(b)?)?;
        // The leading coefficients cancel, so the degree in v drops.
        if !next.is_zero() && next.degree(v) >= r.degree(v) {
            return Err(PolyError::Internal("a pseudo-remainder does not lower the degree").into());
        }
        r = next;
    }
    Ok(r)
}

/// The gcd of `a` and `b`, both primitive in `v` and of positive degree in it.
fn primitive_gcd<E: From<PolyError>>(
    a: &Poly,
    b: &Poly,
    v: Var,
    charge: Charge<'_, E>,
) -> Result<Poly, E> {
    let (mut a, mut b) = (integer_primitive(a), integer_primitive(b));
    if a.degree(v) < b.degree(v) {
        std::mem::swap(&mut a, &mut b);
    }
    loop {
        if b.degree(v) == 0 {
            // b is primitive in v and free of it, so a unit: no common factor of
            // positive degree in v (and a, b primitive have none of degree 0).
            return Ok(Poly::one());
        }
        let r = pseudo_remainder(&a, &b, v, charge)?;
        if r.is_zero() {
            return Ok(integer_primitive(&b));
        }
        if r.degree(v) == 0 {
            return Ok(Poly::one());
        }
        a = b;
        b = primitive_part(&r, v, charge)?;
        budget::tick().map_err(PolyError::from)?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn x(v: Var) -> Poly {
        Poly::var(v)
    }

    fn p(terms: &[(i64, &[(Var, u32)])]) -> Poly {
        Poly::from_terms(
            terms
                .iter()
                .map(|(c, m)| (m.to_vec(), Q::int(*c)))
                .collect(),
        )
        .unwrap()
    }

    /// Whether `a = c b` for a nonzero rational `c`.
    fn associate(a: &Poly, b: &Poly) -> bool {
        integer_primitive(a) == integer_primitive(b)
    }

    #[test]
    fn gcd_of_products_of_sums_of_squares() {
        let one = Poly::one();
        let sq = |v: Var| x(v).mul(&x(v)).unwrap().add(&one);
        let (a, b, c) = (sq(0), sq(1), sq(2));
        let ab = a.mul(&b).unwrap();
        let bc = b.mul(&c).unwrap();
        assert_eq!(ab.gcd(&bc).unwrap(), b);
        assert_eq!(bc.gcd(&ab).unwrap(), b);
        assert_eq!(ab.gcd(&c).unwrap(), Poly::one());
        assert_eq!(ab.gcd(&ab.mul(&c).unwrap()).unwrap(), ab);
        // Across words of the packed monomials (variables 3 and 20).
        let d = x(3).add(&x(20));
        let e = d.mul(&x(3).sub(&x(20))).unwrap();
        let f = d.mul(&d).unwrap();
        assert_eq!(e.gcd(&f).unwrap(), d);
    }

    #[test]
    fn gcd_normalisation_and_zero() {
        let a = p(&[(-6, &[(0, 1)]), (4, &[])]); // -6x + 4
        let b = p(&[(9, &[(0, 2)]), (-4, &[])]); // 9x² - 4
        assert_eq!(a.gcd(&b).unwrap(), p(&[(3, &[(0, 1)]), (-2, &[])]));
        assert_eq!(
            Poly::zero().gcd(&a).unwrap(),
            p(&[(3, &[(0, 1)]), (-2, &[])])
        );
        assert_eq!(Poly::zero().gcd(&Poly::zero()).unwrap(), Poly::zero());
        assert_eq!(a.gcd(&Poly::int(5)).unwrap(), Poly::one());
        let half = a.scale(&Q::ratio(1, 7));
        assert_eq!(half.gcd(&b).unwrap(), p(&[(3, &[(0, 1)]), (-2, &[])]));
    }

    #[test]
    fn content_in_a_variable() {
        // (y + 1) x² + (y² - 1) x: content (y + 1) x... in x the coefficients are y + 1 and
        // y² - 1, so the content is y + 1.
        let y1 = x(1).add(&Poly::one());
        let q = y1
            .mul_monomial(&[(0, 2)])
            .unwrap()
            .add(&y1.mul(&x(1).sub(&Poly::one())).unwrap().mul(&x(0)).unwrap());
        let mut charge = |_n: u64| -> Result<(), PolyError> { Ok(()) };
        assert_eq!(content_with(&q, 0, &mut charge).unwrap(), y1);
    }

    #[test]
    fn square_free_test() {
        let mut charge = |_n: u64| -> Result<(), PolyError> { Ok(()) };
        let a = x(0).mul(&x(0)).unwrap().add(&x(1)); // x² + y
        let b = x(1).sub(&Poly::one()); // y - 1
        assert!(a.is_squarefree_with(&mut charge).unwrap());
        assert!(a.mul(&b).unwrap().is_squarefree_with(&mut charge).unwrap());
        let sq = a.mul(&a).unwrap().mul(&b).unwrap();
        assert!(!sq.is_squarefree_with(&mut charge).unwrap());
        // A square in a variable the derivative in another misses: y² (x + 1).
        let c = x(1)
            .mul(&x(1))
            .unwrap()
            .mul(&x(0).add(&Poly::one()))
            .unwrap();
        assert!(!c.is_squarefree_with(&mut charge).unwrap());
        assert!(Poly::int(4).is_squarefree_with(&mut charge).unwrap());
    }

    #[test]
    fn derivative_of_a_product() {
        // d/dx (x³ y + 2x) = 3x² y + 2
        let q = p(&[(1, &[(0, 3), (1, 1)]), (2, &[(0, 1)])]);
        assert_eq!(q.derivative(0), p(&[(3, &[(0, 2), (1, 1)]), (2, &[])]));
        assert_eq!(q.derivative(1), p(&[(1, &[(0, 3)])]));
        assert_eq!(q.derivative(5), Poly::zero());
    }

    #[test]
    fn a_blow_up_is_an_error() {
        let mut left = 10u64;
        let mut charge = |n: u64| -> Result<(), PolyError> {
            if n > left {
                return Err(PolyError::WorkLimit(10));
            }
            left -= n;
            Ok(())
        };
        let a = x(0).add(&x(1)).pow(6).unwrap();
        let b = x(0).sub(&x(1)).pow(6).unwrap().add(&Poly::one());
        assert_eq!(gcd_with(&a, &b, &mut charge), Err(PolyError::WorkLimit(10)));
    }

    /// A random polynomial in variables 0, 1, 2 (and 9, in a second word) with small
    /// coefficients and degrees.
    fn arb_poly(max_terms: usize) -> impl Strategy<Value = Poly> {
        proptest::collection::vec(
            (-5i64..=5, 0u32..3, 0u32..3, 0u32..2, 0u32..2),
            1..=max_terms,
        )
        .prop_map(|ts| {
            Poly::from_terms(
                ts.into_iter()
                    .map(|(c, a, b, e, f)| (vec![(0, a), (1, b), (2, e), (9, f)], Q::int(c)))
                    .collect(),
            )
            .unwrap_or_default()
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// gcd(a g, b g) is a multiple of g dividing both; it is g itself up to a unit when
        /// gcd(a, b) = 1, and gcd(a g, b g) = gcd(a, b) g in any case.
        #[test]
        fn gcd_of_common_multiples(a in arb_poly(4), b in arb_poly(4), g in arb_poly(3)) {
            prop_assume!(!a.is_zero() && !b.is_zero() && !g.is_zero());
            let ag = a.mul(&g).unwrap();
            let bg = b.mul(&g).unwrap();
            let h = ag.gcd(&bg).unwrap();
            prop_assert!(ag.try_div_exact(&h).unwrap().is_some(), "{h:?} ∤ {ag:?}");
            prop_assert!(bg.try_div_exact(&h).unwrap().is_some(), "{h:?} ∤ {bg:?}");
            prop_assert!(h.try_div_exact(&g).unwrap().is_some(), "{g:?} ∤ {h:?}");
            let ab = a.gcd(&b).unwrap();
            prop_assert!(associate(&h, &ab.mul(&g).unwrap()), "{h:?} vs {ab:?} · {g:?}");
            if ab.as_constant().is_some() {
                prop_assert!(associate(&h, &g));
            }
            // Symmetric, and the same for associates of the operands.
            prop_assert_eq!(&bg.gcd(&ag).unwrap(), &h);
            prop_assert_eq!(&ag.scale(&Q::ratio(-3, 2)).gcd(&bg).unwrap(), &h);
        }

        /// The quotients by the gcd have no common factor left.
        #[test]
        fn cofactors_are_coprime(a in arb_poly(5), b in arb_poly(5)) {
            prop_assume!(!a.is_zero() && !b.is_zero());
            let h = a.gcd(&b).unwrap();
            let a1 = a.try_div_exact(&h).unwrap().unwrap();
            let b1 = b.try_div_exact(&h).unwrap().unwrap();
            prop_assert_eq!(a1.gcd(&b1).unwrap(), Poly::one());
        }
    }
}
