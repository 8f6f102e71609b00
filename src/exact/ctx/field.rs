//! The cyclotomic field in a context: the generator `c = cos(2π/N)` adjoined with its minimal
//! polynomial, the requests for a larger field, the cosines `T_k(c)` and minimal polynomials of
//! its numbers, and the products whose degree in `c` would pass the exponent limit.
//!
//! A field of degree `D` up to 128 ([`cyclo::MAX_DEGREE`]) has reduced values of degree up to
//! 127 in `c`, so the product of two of them can reach 254, beyond the 7-bit exponents of
//! [`Poly`]. Such a product is never formed unreduced: every power `c^k` is replaced by its
//! remainder modulo the minimal polynomial as it arises (`cyclo::field_mul`, in integers over
//! a common denominator).

use super::*;
use crate::exact::poly::MAX_EXPONENT;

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
        if let (Some(ua), Some(ub)) = (poly_to_upoly(a, v), poly_to_upoly(b, v)) {
            self.charge((ua.len() * ub.len() + d * d) as u64)?;
            return Ok(Some(upoly_to_poly(&cyclo::field_mul(&ua, &ub, n, &m), v)?));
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
            let rp = upoly_to_poly(&cyclo::field_mul(&x, &[Q::ONE], n, &m), v)?;
            acc = acc.try_add(&self.product(&coeff, &rp)?)?;
        }
        Ok(Some(acc))
    }
}

impl Ctx {
    /// The cyclotomic generator `c = cos(2π/N)`, its `N` and the minimal polynomial of `c`,
    /// if the context has one.
    pub fn cyclo(&self) -> Option<(Var, u64, std::rc::Rc<UPoly>)> {
        self.data.borrow().cyclo.clone()
    }

    /// Adjoins `c = cos(2π/n)` (`4 | n`) with its minimal polynomial. A context has at most
    /// one such generator, and it must come before every numeric radical (a radical adjoined
    /// below it might lie in the field, which would give the ring zero divisors); otherwise
    /// this is an error.
    pub fn adjoin_cyclo(&self, n: u64) -> XResult<Var> {
        if let Some((v, m, _)) = self.cyclo() {
            if m == n {
                return Ok(v);
            }
            let e = ExactError::UnsupportedAngle(format!(
                "this statement's exact numbers lie in ℚ(cos(2π/{m})), which does not hold the cosines of the angles of one {n}-th of a turn; write every angle of the statement out in it"
            ));
            return Err(self.needing_field(e, num_integer::Integer::lcm(&m, &n)));
        }
        if n < 4 || !n.is_multiple_of(4) {
            return Err(InternalError::CyclotomicOrder(n).into());
        }
        let deg = cyclo::euler_phi(n) / 2;
        if deg > cyclo::MAX_DEGREE {
            return Err(ExactError::UnsupportedAngle(format!(
                "the angles of this statement need the field ℚ(cos(2π/{n})) of degree {deg}; at most degree {} is supported (φ(N)/2 for angles of 1/N of a turn)",
                cyclo::MAX_DEGREE
            )));
        }
        if self
            .data
            .borrow()
            .gens
            .iter()
            .any(|g| g.kind == GenKind::NumRadical)
        {
            let e = ExactError::UnsupportedAngle(
                "this angle needs the cyclotomic field, but square roots of numbers were taken before it in the statement; write the angle out in the statement".into(),
            );
            return Err(self.needing_field(e, n));
        }
        let m = cyclo::cos_min_poly(n);
        let d = m.len() - 1;
        let tmp_var = self.len() as Var;
        // c^d = -(m_0 + m_1 c + … + m_{d-1} c^{d-1}).
        let lower: Vec<Q> = m[..d].iter().map(|c| c.neg()).collect();
        let rel = upoly_to_poly(&lower, tmp_var)?;
        let turn = num_rational::BigRational::new(BigInt::from(360), BigInt::from(n));
        let v = self.push(Gen {
            name: format!("cos({})", show_turn(&turn, 1)),
            kind: GenKind::Cyclo { n, deg: d as u32 },
            rel: Some(rel),
        })?;
        self.data.borrow_mut().cyclo = Some((v, n, std::rc::Rc::new(m)));
        Ok(v)
    }

    /// `e` as a failure for want of the field `ℚ(cos 2π/n)` ([`ExactError::NeedsField`]):
    /// requests join (the least common multiple of their orders). A statement asks once: in a
    /// context whose field it asked for ([`Ctx::set_field_requested`]) the failure stays
    /// itself, and so does the work limit, which the checker answers with a larger budget,
    /// not a larger field.
    pub fn needing_field(&self, e: ExactError, n: u64) -> ExactError {
        if self.data.borrow().field_requested {
            return e;
        }
        match e {
            ExactError::NeedsField { field, error } => ExactError::NeedsField {
                field: num_integer::Integer::lcm(&field, &n),
                error,
            },
            ExactError::WorkLimit => ExactError::WorkLimit,
            e => ExactError::NeedsField {
                field: n,
                error: Box::new(e),
            },
        }
    }

    /// Marks the statement's cyclotomic field as the one its failures asked for: the check
    /// run in it is the last, so its failures ask for no other field.
    pub fn set_field_requested(&self) {
        self.data.borrow_mut().field_requested = true;
    }

    /// `cos(2πk/N)` in the cyclotomic field (`T_k(c)`).
    pub fn cyclo_cos(&self, k: i64) -> XResult<Poly> {
        let Some((v, n, m)) = self.cyclo() else {
            return Err(ExactError::Internal(InternalError::NoCyclotomicField));
        };
        let n = n as i64;
        let mut k = k.rem_euclid(n);
        if k > n / 2 {
            k = n - k;
        }
        self.charge(m.len() as u64 * k as u64)?;
        upoly_to_poly(&upoly::chebyshev(k as u64, &m), v)
    }

    /// The minimal polynomial over ℚ of a number of the cyclotomic field, written in `x`;
    /// `None` when `p` involves anything but the cyclotomic generator.
    pub fn minimal_polynomial(&self, p: &Poly) -> Option<String> {
        let (v, _, m) = self.cyclo()?;
        if !p.contains(v) {
            return None;
        }
        let u = poly_to_upoly(p, v)?;
        let mp = upoly::element_min_poly(&u, &m);
        if mp.is_empty() {
            return None;
        }
        // Integer coefficients: scale by the common denominator and the content.
        let mut den = BigInt::one();
        for c in &mp {
            den = Q::lcm_denoms(&den, &c.denom());
        }
        let k = Q::from_big(num_rational::BigRational::from_integer(den));
        let ints: Vec<Q> = mp.iter().map(|c| c.mul(&k)).collect();
        let mut g = BigInt::zero();
        for c in &ints {
            g = num_integer::Integer::gcd(&g, &c.numer());
        }
        let g = Q::from_big(num_rational::BigRational::from_integer(g));
        let x = self.len() as Var;
        let terms: Vec<(Q, String)> = ints
            .iter()
            .enumerate()
            .rev()
            .filter(|(_, c)| !c.is_zero())
            .map(|(e, c)| {
                let body = match e {
                    0 => String::new(),
                    1 => "x".to_string(),
                    2 => "x²".to_string(),
                    3 => "x³".to_string(),
                    _ => format!("x^{e}"),
                };
                (c.div(&g).unwrap_or_else(|| c.clone()), body)
            })
            .collect();
        let _ = x;
        Some(format_terms(&terms))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_product_is_reduced_as_it_is_formed() {
        // Degree 96 (half degrees): cos(0.5°)·cos(0.5°) = (1 + cos 1°)/2, formed without
        // degree 190.
        let n = 720;
        let ctx = Ctx::new();
        let v = ctx.adjoin_cyclo(n).unwrap();
        let c95 = ctx.cyclo_cos(95).unwrap();
        assert_eq!(c95.degree(v), 95);
        assert!(ctx.field_product(&c95, &c95).unwrap().is_some());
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
        // Below the exponent limit the ordinary product is formed.
        let c1 = ctx.cyclo_cos(1).unwrap();
        assert_eq!(ctx.field_product(&c1, &c95).unwrap(), None);
    }
}
