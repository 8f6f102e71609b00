//! Products in the cyclotomic field whose degree in `c` would pass the exponent limit.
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
