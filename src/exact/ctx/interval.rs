//! Signs of numbers in the tower by interval arithmetic, and correctly rounded `f64` values.

use super::*;

impl Ctx {
    /// The sign (-1, 0, 1) of a number in the tower.
    pub fn sign(&self, x: &Poly) -> XResult<i32> {
        if let Some(c) = x.as_constant() {
            return Ok(c.signum());
        }
        if !self.is_numeric(x) {
            return Err(ExactError::Internal(InternalError::SymbolicSign));
        }
        // A number in the cosine and sine of the fixed base angle is first shown to be
        // nonzero (or zero) by the zero test, so that the refinement below ends.
        if self.has_fixed(x) && self.fixed_zero_test(x)? == fixed::FixedZero::Zero {
            return Ok(0);
        }
        let mut prec = 64u32;
        while prec <= 1 << 15 {
            budget::check()?;
            let iv = self.interval(x, prec)?;
            if iv.lo > BigInt::zero() {
                return Ok(1);
            }
            if iv.hi < BigInt::zero() {
                return Ok(-1);
            }
            prec *= 2;
        }
        Err(ExactError::SignUndecided)
    }

    /// Whether `x` is a real number built from the numbers of the tower and π: every generator
    /// a number ([`GenKind::is_number`]), the π generator, or a non-negative square root whose
    /// radicand is such a number (`√π`).
    pub fn is_pi_numeric(&self, x: &Poly) -> bool {
        let d = self.data.borrow();
        fn ok(gens: &[Gen], v: Var, depth: u32) -> bool {
            let Some(g) = gens.get(v as usize) else {
                return false;
            };
            match &g.kind {
                k if k.is_number() => true,
                GenKind::AngleValue { angle } => angle == PI_NAME,
                GenKind::SymRadical if depth < 16 => g
                    .rel
                    .as_ref()
                    .is_some_and(|r| r.vars().into_iter().all(|w| ok(gens, w, depth + 1))),
                _ => false,
            }
        }
        x.vars().into_iter().all(|v| ok(&d.gens, v, 0))
    }

    /// Whether `x` involves the π generator (directly or through a radicand).
    fn mentions_pi(&self, x: &Poly) -> bool {
        let d = self.data.borrow();
        fn has(gens: &[Gen], v: Var, depth: u32) -> bool {
            let Some(g) = gens.get(v as usize) else {
                return false;
            };
            match &g.kind {
                GenKind::AngleValue { angle } => angle == PI_NAME,
                GenKind::SymRadical if depth < 16 => g
                    .rel
                    .as_ref()
                    .is_some_and(|r| r.vars().into_iter().any(|w| has(gens, w, depth + 1))),
                _ => false,
            }
        }
        x.vars().into_iter().any(|v| has(&d.gens, v, 0))
    }

    /// The sign of a real number in the tower and π ([`Ctx::is_pi_numeric`]): a number without
    /// π is [`Ctx::sign`]; one with π is zero only as the zero polynomial (π is transcendental,
    /// so a normal form in π and the algebraic numbers of the tower that is not the zero
    /// polynomial is not zero), and otherwise has the sign of a certified enclosure (π by
    /// Machin's formula, radicals by integer square roots), refined until it excludes zero. A
    /// number whose enclosures do not exclude zero within the refinements is an error.
    pub fn sign_pi(&self, x: &Poly) -> XResult<i32> {
        if !self.mentions_pi(x) {
            return self.sign(x);
        }
        if !self.is_pi_numeric(x) {
            return Err(ExactError::Internal(InternalError::SymbolicSign));
        }
        if x.is_zero() {
            return Ok(0);
        }
        let mut prec = 64u32;
        while prec <= 1 << 14 {
            budget::check()?;
            let iv = self.interval(x, prec)?;
            if iv.lo > BigInt::zero() {
                return Ok(1);
            }
            if iv.hi < BigInt::zero() {
                return Ok(-1);
            }
            prec *= 2;
        }
        Err(ExactError::SignUndecided)
    }

    /// The correctly rounded `f64` value of a number in the tower (π included).
    pub fn to_f64(&self, x: &Poly) -> f64 {
        if let Some(c) = x.as_constant() {
            return crate::exact::float::rational_to_f64(&c.to_big());
        }
        if !self.is_pi_numeric(x) {
            return f64::NAN;
        }
        let mut prec = 64u32;
        while prec <= 1 << 14 {
            if budget::check().is_err() {
                return f64::NAN;
            }
            let Ok(iv) = self.interval(x, prec) else {
                return f64::NAN;
            };
            let scale = BigInt::one() << (prec as usize);
            let lo = crate::exact::float::ratio_to_f64(&iv.lo, &scale);
            let hi = crate::exact::float::ratio_to_f64(&iv.hi, &scale);
            if lo == hi {
                return lo;
            }
            prec *= 2;
        }
        f64::NAN
    }

    /// The correctly rounded `f64` value of `num / den`, for numbers with `den > 0`.
    pub fn to_f64_ratio(&self, num: &Poly, den: &Poly) -> f64 {
        if let Some(c) = den.as_constant() {
            return match c.inv() {
                Some(k) => self.to_f64(&num.scale(&k)),
                None => f64::NAN,
            };
        }
        if !self.is_numeric(num) || !self.is_numeric(den) {
            return f64::NAN;
        }
        let mut prec = 64u32;
        while prec <= 1 << 14 {
            if budget::check().is_err() {
                return f64::NAN;
            }
            let (Ok(n), Ok(d)) = (self.interval(num, prec), self.interval(den, prec)) else {
                return f64::NAN;
            };
            if d.lo > BigInt::zero() {
                let r = |a: &BigInt, b: &BigInt| crate::exact::float::ratio_to_f64(a, b);
                let qs = [
                    r(&n.lo, &d.lo),
                    r(&n.lo, &d.hi),
                    r(&n.hi, &d.lo),
                    r(&n.hi, &d.hi),
                ];
                let lo = qs.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = qs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                if lo == hi {
                    return lo;
                }
            }
            prec *= 2;
        }
        f64::NAN
    }

    /// An enclosure `[lo, hi] · 2^-prec` of a numeric polynomial.
    pub(super) fn interval_of(&self, x: &Poly, prec: u32) -> XResult<(BigInt, BigInt)> {
        let iv = self.interval(x, prec)?;
        Ok((iv.lo, iv.hi))
    }

    /// An enclosing interval of a numeric polynomial, with endpoints scaled by `2^prec`.
    fn interval(&self, x: &Poly, prec: u32) -> XResult<Interval> {
        let d = self.data.borrow();
        let mut cache: HashMap<(Var, u32), Interval> = HashMap::new();
        for v in x.vars() {
            radical_interval(&d.gens, v, prec, &mut cache)?;
        }
        Ok(poly_interval(x, prec, &cache))
    }
}

/// A closed interval `[lo, hi] / 2^prec`.
#[derive(Clone, Debug)]
struct Interval {
    lo: BigInt,
    hi: BigInt,
}

fn floor_div_pow2(x: &BigInt, k: u32) -> BigInt {
    // Arithmetic shift right floors for negative numbers in num-bigint.
    x >> (k as usize)
}

fn ceil_div_pow2(x: &BigInt, k: u32) -> BigInt {
    -((-x) >> (k as usize))
}

fn iv_mul(a: &Interval, b: &Interval, prec: u32) -> Interval {
    let ps = [&a.lo * &b.lo, &a.lo * &b.hi, &a.hi * &b.lo, &a.hi * &b.hi];
    let mut lo = ps[0].clone();
    let mut hi = ps[0].clone();
    for p in &ps[1..] {
        if *p < lo {
            lo = p.clone();
        }
        if *p > hi {
            hi = p.clone();
        }
    }
    Interval {
        lo: floor_div_pow2(&lo, prec),
        hi: ceil_div_pow2(&hi, prec),
    }
}

fn q_interval(c: &Q, prec: u32) -> Interval {
    let n = c.numer() << (prec as usize);
    let d = c.denom();
    let fl = num_integer::Integer::div_floor(&n, &d);
    let ce = -num_integer::Integer::div_floor(&(-&n), &d);
    Interval { lo: fl, hi: ce }
}

fn poly_interval(x: &Poly, prec: u32, vals: &HashMap<(Var, u32), Interval>) -> Interval {
    let mut lo = BigInt::zero();
    let mut hi = BigInt::zero();
    for t in x.terms() {
        let mut acc = q_interval(t.coeff, prec);
        for (v, e) in t.vars() {
            if let Some(iv) = vals.get(&(v, prec)) {
                for _ in 0..e {
                    acc = iv_mul(&acc, iv, prec);
                }
            }
        }
        lo += acc.lo;
        hi += acc.hi;
    }
    Interval { lo, hi }
}

fn radical_interval(
    gens: &[Gen],
    v: Var,
    prec: u32,
    cache: &mut HashMap<(Var, u32), Interval>,
) -> XResult<()> {
    if cache.contains_key(&(v, prec)) {
        return Ok(());
    }
    let Some(g) = gens.get(v as usize) else {
        return Err(ExactError::Internal(InternalError::UnknownGenerator));
    };
    if let GenKind::FixedCos { j, m, .. } = g.kind {
        let ((lo, hi), _) = upoly::cos_sin_turn_interval(j, m, prec);
        cache.insert((v, prec), Interval { lo, hi });
        return Ok(());
    }
    if let GenKind::FixedSin { cos } = g.kind {
        if let Some(GenKind::FixedCos { j, m, .. }) = gens.get(cos as usize).map(|g| &g.kind) {
            let (_, (lo, hi)) = upoly::cos_sin_turn_interval(*j, *m, prec);
            cache.insert((v, prec), Interval { lo, hi });
            return Ok(());
        }
        return Err(ExactError::Internal(InternalError::SineWithoutCosine));
    }
    if let GenKind::Cyclo { n, .. } = g.kind {
        let (lo, hi) = upoly::cos_interval(n, prec);
        cache.insert((v, prec), Interval { lo, hi });
        return Ok(());
    }
    if matches!(&g.kind, GenKind::AngleValue { angle } if angle == PI_NAME) {
        let (lo, hi) = upoly::pi_interval(prec);
        cache.insert((v, prec), Interval { lo, hi });
        return Ok(());
    }
    let Some(rel) = &g.rel else {
        return Err(ExactError::Internal(InternalError::RadicalWithoutRadicand));
    };
    // Evaluate the radicand a little more precisely, then take integer square roots. The
    // cache is keyed by precision too, so a radical shared by several radicands is computed
    // once per precision.
    for w in rel.vars() {
        radical_interval(gens, w, prec + 8, cache)?;
    }
    let r = poly_interval(rel, prec + 8, cache);
    // value·2^prec = sqrt(r/2^(prec+8)) · 2^prec = sqrt(r · 2^(prec-8)).
    let lo_r = if r.lo.is_negative() {
        BigInt::zero()
    } else {
        r.lo.clone()
    };
    let hi_r = if r.hi.is_negative() {
        BigInt::zero()
    } else {
        r.hi.clone()
    };
    let shift = prec as i64 - 8;
    let (lo_s, hi_s) = if shift >= 0 {
        (&lo_r << (shift as usize), &hi_r << (shift as usize))
    } else {
        (
            floor_div_pow2(&lo_r, (-shift) as u32),
            ceil_div_pow2(&hi_r, (-shift) as u32),
        )
    };
    let lo = lo_s.sqrt();
    let hi_root = hi_s.sqrt();
    let hi = if &hi_root * &hi_root == hi_s {
        hi_root
    } else {
        hi_root + 1
    };
    cache.insert((v, prec), Interval { lo, hi });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_are_correctly_rounded() {
        let ctx = Ctx::new();
        let r2 = ctx.sqrt_numeric(&Poly::int(2)).unwrap();
        assert_eq!(ctx.to_f64(&r2), std::f64::consts::SQRT_2);
        let x = r2.scale(&Q::ratio(1, 2));
        assert_eq!(ctx.to_f64(&x), std::f64::consts::FRAC_1_SQRT_2);
        assert_eq!(
            ctx.sign(&r2.sub(&Poly::constant(Q::ratio(14142, 10000))))
                .unwrap(),
            1
        );
        assert!(ctx.sqrt_numeric(&Poly::int(-1)).is_err());
    }

    #[test]
    fn signs_with_pi() {
        let ctx = Ctx::new();
        let pi = Poly::var(ctx.angle_value(PI_NAME).unwrap());
        let c = |n: i64, d: i64| Poly::constant(Q::ratio(n, d));
        // π² - 9 > 0, π - 355/113 < 0 (π = 3.14159265…, 355/113 = 3.14159292…).
        let p2 = pi.mul(&pi).unwrap().sub(&c(9, 1));
        assert_eq!(ctx.sign_pi(&p2).unwrap(), 1);
        assert_eq!(ctx.sign_pi(&pi.sub(&c(355, 113))).unwrap(), -1);
        assert_eq!(ctx.sign_pi(&pi.sub(&c(333, 106))).unwrap(), 1);
        let r2 = ctx.sqrt_numeric(&Poly::int(2)).unwrap();
        let r3 = ctx.sqrt_numeric(&Poly::int(3)).unwrap();
        // π - √2 - √3 = -0.0047… < 0.
        assert_eq!(ctx.sign_pi(&pi.sub(&r2).sub(&r3)).unwrap(), -1);
        assert_eq!(ctx.sign_pi(&Poly::zero()).unwrap(), 0);
        assert!((ctx.to_f64(&pi) - std::f64::consts::PI).abs() < 1e-15);
    }
}
