//! The fixed base angle: exact angles whose field is too large for the cyclotomic generator.
//!
//! A statement whose angles need `ℚ(cos 2π/N)` of degree above [`cyclo::MAX_DEGREE`] (`1/7°`,
//! `1°/3`, `17/359°`) writes them as multiples `kγ` of one **base angle** `γ = 360° j/m`
//! (`0 < γ ≤ 45°`, after the symmetries `cos(180° - x) = -cos x`, `cos(90° - x) = sin x`, …),
//! with two generators `c = cos γ`, `s = sin γ` and only the relation `s² = 1 - c²`:
//! `cos kγ + i sin kγ = (c + i s)^k`, that is `T_k(c)` and `s U_{k-1}(c)`. The generators are
//! numbers (never sampled at a point, never free), but `c` has no relation of its own: its
//! minimal polynomial has degree `D = φ(m)/2`, far too large to reduce by.
//!
//! **Zero test.** A normal form `P = A(c) + s B(c)` that is zero is the number zero. The
//! converse holds under a degree bound (Bezout and Galois): let `K` be the numeric tower the
//! coefficients of `P` lie in (its numeric radicals), so `[K : ℚ] ≤ 2^r` for `r` radicals. If
//! `P(cos γ, sin γ) = 0`, every embedding of `K(cos γ, sin γ)` that fixes `K` maps the point
//! `(cos γ, sin γ)` to another common zero of `P` and of the circle `c² + s² = 1`; there are
//! at least `[K(cos γ) : K] ≥ D / [K : ℚ]` distinct such points. A nonzero normal form is not
//! divisible by the (irreducible) circle, so by Bezout the two curves meet in at most
//! `2 deg P` points. Hence **if `2 · deg_{c,s} P · [K : ℚ] < D`, a nonzero normal form is a
//! nonzero number**. Otherwise a certified enclosure that excludes zero still proves it
//! nonzero; failing both, the zero test is undecided, which is an error, never a verdict.
//! Signs of nonzero values come from interval refinement with certified enclosures of
//! `cos γ` and `sin γ` (`upoly::cos_sin_turn_interval`), which ends because the value is
//! nonzero.
//!
//! Square roots of values that involve `c` and `s` are taken only when the radicand is a
//! square in the ring (`√(1 - cos²γ) = sin γ`); an adjoined radical over them would break the
//! degree bound, so anything else is an error that says so.

use super::*;
use crate::exact::poly::VarPowers;

/// The largest multiple `k` of the base angle that an angle of a statement may be: the
/// values are polynomials of degree `k` in `c`, and products of two of them must stay within
/// the exponent limit of 127.
pub const MAX_FIXED_MULTIPLE: u64 = 63;

/// The highest precision (bits) of the enclosure that may prove a value nonzero when the
/// degree bound does not.
const ZERO_TEST_PRECISION: u32 = 2048;

/// The fixed base angle of a context.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FixedBase {
    /// The generator `c = cos γ`.
    pub cos: Var,
    /// The generator `s = sin γ`.
    pub sin: Var,
    /// `γ = 360° j/m`.
    pub j: u64,
    /// `γ = 360° j/m`, `gcd(j, m) = 1`.
    pub m: u64,
    /// `D = [ℚ(cos γ) : ℚ] = φ(m)/2`.
    pub field_degree: u64,
}

impl FixedBase {
    /// `γ` in degrees.
    pub fn degrees(&self) -> num_rational::BigRational {
        num_rational::BigRational::new(BigInt::from(360 * self.j), BigInt::from(self.m))
    }
}

/// What the zero test of a number decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FixedZero {
    /// The normal form is zero.
    Zero,
    /// A nonzero normal form within the degree bound.
    NonzeroByDegree,
    /// A nonzero normal form whose certified enclosure excludes zero.
    NonzeroByEnclosure,
}

impl Ctx {
    /// The fixed base angle, if the context has one.
    pub fn fixed_base(&self) -> Option<FixedBase> {
        let d = self.data.borrow();
        let (c, s) = d.fixed?;
        match d.gens.get(c as usize).map(|g| &g.kind) {
            Some(GenKind::FixedCos { j, m, field_degree }) => Some(FixedBase {
                cos: c,
                sin: s,
                j: *j,
                m: *m,
                field_degree: *field_degree,
            }),
            _ => None,
        }
    }

    /// Adjoins `c = cos γ`, `s = sin γ` for `γ = 360° j/m` (`0 < 8j ≤ m`, reduced). A context
    /// has at most one fixed base and never beside a cyclotomic generator; asking for another
    /// is an error.
    pub fn adjoin_fixed(&self, j: u64, m: u64) -> XResult<FixedBase> {
        let g = num_integer::Integer::gcd(&j, &m);
        let (j, m) = if g > 1 { (j / g, m / g) } else { (j, m) };
        if j == 0 || 8 * j > m {
            return Err(InternalError::FixedBaseAngle { j, m }.into());
        }
        let gamma = num_rational::BigRational::new(BigInt::from(360 * j), BigInt::from(m));
        if let Some(b) = self.fixed_base() {
            if b.j == j && b.m == m {
                return Ok(b);
            }
            return Err(ExactError::UnsupportedAngle(format!(
                "this statement's angles are exact as multiples of its base angle {}, and {} is not one",
                show_turn(&b.degrees(), 1),
                show_turn(&gamma, 1)
            )));
        }
        if self.cyclo().is_some() {
            return Err(ExactError::UnsupportedAngle(
                "this statement's exact numbers lie in a cyclotomic field that does not hold this angle; write every angle of the statement out in it".into(),
            ));
        }
        let field_degree = cyclo::euler_phi(m) / 2;
        let name = show_turn(&gamma, 1);
        let c = self.push(Gen {
            name: format!("cos({name})"),
            kind: GenKind::FixedCos { j, m, field_degree },
            rel: None,
        })?;
        let rel = Poly::one().sub(&Poly::var(c).pow(2)?);
        let s = self.push(Gen {
            name: format!("sin({name})"),
            kind: GenKind::FixedSin { cos: c },
            rel: Some(rel),
        })?;
        self.data.borrow_mut().fixed = Some((c, s));
        Ok(FixedBase {
            cos: c,
            sin: s,
            j,
            m,
            field_degree,
        })
    }

    /// Whether `p` mentions the cosine or sine of the fixed base angle.
    pub fn has_fixed(&self, p: &Poly) -> bool {
        let Some((c, s)) = self.data.borrow().fixed else {
            return false;
        };
        p.contains(c) || p.contains(s)
    }

    /// `(cos kγ, sin kγ) = (T_k(c), s U_{k-1}(c))` of the fixed base angle, in normal form.
    pub fn fixed_cos_sin(&self, k: u64) -> XResult<(Poly, Poly)> {
        let Some(b) = self.fixed_base() else {
            return Err(ExactError::Internal(InternalError::NoFixedBase));
        };
        if k > MAX_FIXED_MULTIPLE {
            return Err(ExactError::UnsupportedAngle(format!(
                "the angle {} is {k} times this statement's base angle {}; at most {MAX_FIXED_MULTIPLE} times is supported (angles that are not multiples of 3° and need a field of degree above {} are written as multiples of one base angle)",
                show_turn(&b.degrees(), k as i64),
                show_turn(&b.degrees(), 1),
                cyclo::MAX_DEGREE
            )));
        }
        let c = Poly::var(b.cos);
        let two_c = c.scale(&Q::int(2));
        // T_0 = 1, T_1 = c; U_0 = 1, U_1 = 2c; X_{n+1} = 2c X_n - X_{n-1}.
        let (mut t0, mut t1) = (Poly::one(), c.clone());
        let (mut u0, mut u1) = (Poly::zero(), Poly::one());
        self.charge(k * k)?;
        for _ in 1..k.max(1) {
            let t2 = two_c.mul(&t1)?.sub(&t0);
            let u2 = two_c.mul(&u1)?.sub(&u0);
            (t0, t1) = (t1, t2);
            (u0, u1) = (u1, u2);
        }
        if k == 0 {
            return Ok((Poly::one(), Poly::zero()));
        }
        // Now t1 = T_k and u1 = U_{k-1}.
        let sin = u1.mul(&Poly::var(b.sin))?;
        Ok((t1, sin))
    }

    /// An upper bound for `[K : ℚ]`, `K` the numeric tower that the coefficients of `p` lie
    /// in: `2^r` for the `r` numeric radicals `p` reaches (through their radicands), times
    /// the degree of the cyclotomic generator if it is reached.
    fn tower_degree_bound(&self, p: &Poly) -> Option<u64> {
        let d = self.data.borrow();
        let mut seen: Vec<Var> = Vec::new();
        let mut todo: Vec<Var> = p.vars();
        let mut bound: u64 = 1;
        while let Some(v) = todo.pop() {
            if seen.contains(&v) {
                continue;
            }
            seen.push(v);
            let g = d.gens.get(v as usize)?;
            match g.kind {
                GenKind::NumRadical => {
                    bound = bound.checked_mul(2)?;
                    if let Some(r) = &g.rel {
                        todo.extend(r.vars());
                    }
                }
                GenKind::Cyclo { deg, .. } => bound = bound.checked_mul(u64::from(deg))?,
                GenKind::FixedCos { .. } | GenKind::FixedSin { .. } => {}
                _ => return None,
            }
        }
        Some(bound)
    }

    /// Whether a nonzero normal form `p` (a number) is a nonzero number by the degree bound
    /// `2 · deg_{c,s} p · [K : ℚ] < D`.
    fn fixed_degree_bound_holds(&self, p: &Poly) -> bool {
        let Some(b) = self.fixed_base() else {
            return true;
        };
        let deg = p
            .terms()
            .map(|t| u64::from(t.exp(b.cos)) + u64::from(t.exp(b.sin)))
            .max()
            .unwrap_or(0);
        let Some(k) = self.tower_degree_bound(p) else {
            return false;
        };
        2u64.saturating_mul(deg).saturating_mul(k) < b.field_degree
    }

    /// The zero test of a number `p` (normal form) that may mention the fixed base angle:
    /// zero, nonzero (by the degree bound or by an enclosure), or an error when it cannot be
    /// decided.
    pub fn fixed_zero_test(&self, p: &Poly) -> XResult<FixedZero> {
        if p.is_zero() {
            return Ok(FixedZero::Zero);
        }
        if !self.has_fixed(p) || self.fixed_degree_bound_holds(p) {
            return Ok(FixedZero::NonzeroByDegree);
        }
        let mut prec = 64u32;
        while prec <= ZERO_TEST_PRECISION {
            budget::check()?;
            let iv = self.interval_of(p, prec)?;
            if iv.0 > BigInt::zero() || iv.1 < BigInt::zero() {
                return Ok(FixedZero::NonzeroByEnclosure);
            }
            prec *= 2;
        }
        let b = self.fixed_base();
        let k = self.tower_degree_bound(p).unwrap_or(u64::MAX).max(1);
        Err(ExactError::FixedZeroUndecided(Box::new(UndecidedZero {
            degree: p
                .terms()
                .map(|t| b.as_ref().map_or(0, |b| t.exp(b.cos) + t.exp(b.sin)))
                .max()
                .unwrap_or(0),
            base: b
                .as_ref()
                .map_or_else(String::new, |b| show_turn(&b.degrees(), 1)),
            below: b.as_ref().map_or(0, |b| b.field_degree.div_ceil(2 * k)),
            field_degree: b.as_ref().map_or(0, |b| b.field_degree),
            radical_degree: k,
            precision: ZERO_TEST_PRECISION,
        })))
    }

    /// Whether a number `p` (normal form) is zero; an error when that cannot be decided.
    pub fn numeric_is_zero(&self, p: &Poly) -> XResult<bool> {
        Ok(self.fixed_zero_test(p)? == FixedZero::Zero)
    }

    /// Whether a normal form `p` that mentions the fixed base angle is zero as a function of
    /// its other generators: its normal-form monomials in those are independent over the
    /// numbers, so it is zero exactly when the number coefficient of each is; nonzero when one
    /// coefficient's zero test says so, an error when none can be decided.
    pub fn fixed_is_zero(&self, p: &Poly) -> XResult<bool> {
        if p.is_zero() {
            return Ok(true);
        }
        if self.is_numeric(p) {
            return self.numeric_is_zero(p);
        }
        let number: Vec<bool> = {
            let d = self.data.borrow();
            d.gens.iter().map(|g| g.kind.is_number()).collect()
        };
        let is_number = |v: Var| number.get(v as usize).copied().unwrap_or(false);
        // Group the terms by their monomial in the other generators.
        let mut groups: Vec<(VarPowers, Vec<(VarPowers, Q)>)> = Vec::new();
        for t in p.terms() {
            let (num, rest): (VarPowers, VarPowers) =
                t.vars().into_iter().partition(|(v, _)| is_number(*v));
            match groups.iter_mut().find(|(r, _)| *r == rest) {
                Some((_, ts)) => ts.push((num, t.coeff.clone())),
                None => groups.push((rest, vec![(num, t.coeff.clone())])),
            }
        }
        let mut first_err = None;
        for (_, ts) in groups {
            let c = Poly::from_terms(ts)?;
            match self.numeric_is_zero(&c) {
                Ok(false) => return Ok(false),
                Ok(true) => {}
                Err(e) => {
                    first_err.get_or_insert(e);
                }
            }
        }
        match first_err {
            Some(e) => Err(e),
            None => Ok(true),
        }
    }

    /// The principal square root of a number that mentions the fixed base angle, when the
    /// radicand is a square in the ring: `A(c)` a square, or `(1 - c²)` times one, up to a
    /// rational or numeric factor. Anything else is an error (a radical adjoined over `c` and
    /// `s` would escape the degree bound of the zero test).
    pub fn sqrt_fixed(&self, x: &Poly) -> XResult<Poly> {
        let Some(b) = self.fixed_base() else {
            return Err(ExactError::Internal(InternalError::NoFixedBase));
        };
        let sg = self.sign(x)?;
        if sg < 0 {
            return Err(ExactError::NegativeSqrt(self.display(x)));
        }
        if sg == 0 {
            return Ok(Poly::zero());
        }
        let not_square = || {
            ExactError::UnsupportedAngle(format!(
                "the square root of {} is not a polynomial in cos and sin of the base angle {}; square roots of such values are exact only when they are squares (as √(1 - cos²x) = sin x)",
                self.display(x),
                show_turn(&b.degrees(), 1)
            ))
        };
        let mut root: Option<Poly> = None;
        if !x.contains(b.sin) {
            let one_minus = Poly::one().sub(&Poly::var(b.cos).pow(2)?);
            root = self.poly_root(x)?;
            if root.is_none() {
                if let Some(q) = x.try_div_exact(&one_minus)? {
                    if let Some(r) = self.poly_root(&q)? {
                        root = Some(self.mul(&r, &Poly::var(b.sin))?);
                    }
                }
            }
        }
        let Some(r) = root else {
            return Err(not_square());
        };
        if &self.mul(&r, &r)? != x {
            return Err(not_square());
        }
        Ok(if self.sign(&r)? < 0 { r.neg() } else { r })
    }

    /// The degree over ℚ of a number that is one cosine or sine of a multiple of the fixed
    /// base angle, up to a rational factor and a rational summand (`cos kγ` has degree
    /// `φ(m')/2` for `kγ = 360° j'/m'` reduced, `m' ≥ 3`, and `sin x = cos(90° - x)`);
    /// `None` for anything else (its degree is not computed).
    pub fn fixed_value_degree(&self, p: &Poly) -> Option<u64> {
        let b = self.fixed_base()?;
        if p.vars().iter().any(|v| *v != b.cos && *v != b.sin) || !self.has_fixed(p) {
            return None;
        }
        let parts = p.split_var(b.sin);
        if parts.len() > 2 {
            return None;
        }
        let a = poly_to_upoly(parts.first()?, b.cos)?;
        let bs = match parts.get(1) {
            Some(q) => poly_to_upoly(q, b.cos)?,
            None => Vec::new(),
        };
        let ca = upoly::to_chebyshev(&a);
        let cb = display::to_chebyshev_u(&bs);
        let nonconst: Vec<(bool, usize)> = ca
            .iter()
            .enumerate()
            .skip(1)
            .filter(|(_, x)| !x.is_zero())
            .map(|(k, _)| (false, k))
            .chain(
                cb.iter()
                    .enumerate()
                    .filter(|(_, x)| !x.is_zero())
                    .map(|(k, _)| (true, k + 1)),
            )
            .collect();
        let [(is_sin, k)] = nonconst.as_slice() else {
            return None;
        };
        // The angle as a fraction of a turn: kγ, or a quarter turn minus it for a sine.
        let turn = num_rational::BigRational::new(BigInt::from(b.j * *k as u64), BigInt::from(b.m));
        let turn = if *is_sin {
            num_rational::BigRational::new(BigInt::from(1), BigInt::from(4)) - turn
        } else {
            turn
        };
        let m: u64 = num_traits::ToPrimitive::to_u64(turn.denom())?;
        Some(if m <= 2 { 1 } else { cyclo::euler_phi(m) / 2 })
    }

    /// A square root of `y` as a polynomial (over ℚ, or a numeric root of its content times
    /// one), if it is one.
    fn poly_root(&self, y: &Poly) -> XResult<Option<Poly>> {
        if let Some(r) = y.try_sqrt_exact()? {
            return Ok(Some(r));
        }
        let (a, z) = self.split_square_content(y)?;
        if let Some(r) = z.try_sqrt_exact()? {
            return Ok(Some(r.scale(&a)));
        }
        // z = k w with k the (square-free) integer content.
        let mut k = BigInt::zero();
        for c in z.coeffs() {
            if !c.is_integer() {
                return Ok(None);
            }
            k = num_integer::Integer::gcd(&k, &c.numer());
        }
        if k.is_zero() || k.is_one() {
            return Ok(None);
        }
        let kq = Q::from_big(num_rational::BigRational::from_integer(k));
        let Some(inv) = kq.inv() else {
            return Ok(None);
        };
        let w = z.scale(&inv);
        let sign = if w.leading().is_some_and(|t| t.coeff.signum() < 0) {
            -1
        } else {
            1
        };
        let w = if sign < 0 { w.neg() } else { w };
        let Some(r) = w.try_sqrt_exact()? else {
            return Ok(None);
        };
        let kk = if sign < 0 { kq.neg() } else { kq };
        if kk.signum() < 0 {
            return Ok(None);
        }
        let rk = self.sqrt_numeric(&Poly::constant(kk))?;
        Ok(Some(self.mul(&r.scale(&a), &rk)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// γ = 1/7° = 1/2520 of a turn, D = φ(2520)/2 = 288.
    fn seventh() -> (Ctx, FixedBase) {
        let ctx = Ctx::new();
        let b = ctx.adjoin_fixed(1, 2520).unwrap();
        assert_eq!(b.field_degree, 288);
        (ctx, b)
    }

    #[test]
    fn the_degree_bound_decides_below_half_the_field_degree() {
        // γ = 1/3° = 1/1080 of a turn: D = φ(1080)/2 = 144.
        let ctx = Ctx::new();
        let b = ctx.adjoin_fixed(1, 1080).unwrap();
        assert_eq!(b.field_degree, 144);
        let c = Poly::var(b.cos);
        // 2·71·1 < 144: c^71 - 1/2 is a nonzero number.
        let p = c.pow(71).unwrap().sub(&Poly::constant(Q::ratio(1, 2)));
        assert!(ctx.fixed_degree_bound_holds(&p));
        assert_eq!(ctx.fixed_zero_test(&p).unwrap(), FixedZero::NonzeroByDegree);
        // 2·72·1 = 144: the bound no longer decides (an enclosure does).
        let q = c.pow(72).unwrap().sub(&Poly::constant(Q::ratio(1, 2)));
        assert!(!ctx.fixed_degree_bound_holds(&q));
        assert_eq!(
            ctx.fixed_zero_test(&q).unwrap(),
            FixedZero::NonzeroByEnclosure
        );
        // A numeric radical doubles [K : ℚ]: degree 35 is the limit with √2.
        let r2 = ctx.sqrt_numeric(&Poly::int(2)).unwrap();
        let p35 = c.pow(35).unwrap().sub(&r2);
        let p36 = c.pow(36).unwrap().sub(&r2);
        assert!(ctx.fixed_degree_bound_holds(&p35));
        assert!(!ctx.fixed_degree_bound_holds(&p36));
        // The sine counts towards the degree.
        let s = Poly::var(b.sin);
        let ps = ctx.mul(&s, &c.pow(35).unwrap()).unwrap().sub(&r2);
        assert!(!ctx.fixed_degree_bound_holds(&ps));
        // Numbers without the base angle are decided by their normal form alone.
        assert!(ctx.fixed_degree_bound_holds(&r2));
    }

    #[test]
    fn a_true_relation_beyond_the_bound_is_undecided_never_refuted() {
        // cos(90°) = 0 with 90° = 630 γ is out of reach; take γ = 1/4° (m = 1440, D = 192):
        // cos 45° = √2/2 and 45° = 180γ. T_180 is too large, but its square root relation
        // holds in a smaller form: 2 cos²(45°) - 1 = 0 is cos 90°. Use instead cos(60γ) =
        // cos 15° for γ = 1/4°: T_60(c) - (√6 + √2)/4 is zero, of degree 60, and
        // 2·60·4 ≥ 192, so the test must not call it nonzero.
        let ctx = Ctx::new();
        let b = ctx.adjoin_fixed(1, 1440).unwrap();
        assert_eq!(b.field_degree, 192);
        let (c60, _) = ctx.fixed_cos_sin(60).unwrap();
        let r6 = ctx.sqrt_numeric(&Poly::int(6)).unwrap();
        let r2 = ctx.sqrt_numeric(&Poly::int(2)).unwrap();
        let cos15 = r6.add(&r2).scale(&Q::ratio(1, 4));
        let z = ctx.reduce(&c60.sub(&cos15)).unwrap();
        assert!(!z.is_zero());
        assert!(!ctx.fixed_degree_bound_holds(&z));
        assert!(ctx.fixed_zero_test(&z).is_err());
        assert!(ctx.sign(&z).is_err());
        // Beside a free symbol: x z is undecided too, x z + x c is not zero.
        let x = Poly::var(ctx.free("x").unwrap());
        let xz = ctx.mul(&x, &z).unwrap();
        assert!(ctx.fixed_is_zero(&xz).is_err());
        let xc = ctx.mul(&x, &Poly::var(b.cos)).unwrap();
        assert!(!ctx.fixed_is_zero(&xz.add(&xc)).unwrap());
        // The same value plus 2^-20 is decided by its enclosure.
        let w = z.add(&Poly::constant(Q::ratio(1, 1 << 20)));
        assert_eq!(ctx.sign(&w).unwrap(), 1);
    }

    #[test]
    fn multiples_of_the_base_angle() {
        let (ctx, _) = seventh();
        let (c1, s1) = ctx.fixed_cos_sin(1).unwrap();
        let (c2, s2) = ctx.fixed_cos_sin(2).unwrap();
        // cos 2γ = 2 cos²γ - 1, sin 2γ = 2 sin γ cos γ, cos² + sin² = 1.
        let dc = c2
            .sub(&ctx.mul(&c1, &c1).unwrap().scale(&Q::int(2)))
            .add(&Poly::one());
        assert!(ctx.reduce(&dc).unwrap().is_zero());
        let ds = s2.sub(&ctx.mul(&s1, &c1).unwrap().scale(&Q::int(2)));
        assert!(ctx.reduce(&ds).unwrap().is_zero());
        let (c5, s5) = ctx.fixed_cos_sin(5).unwrap();
        let one = ctx.mul(&c5, &c5).unwrap().add(&ctx.mul(&s5, &s5).unwrap());
        assert_eq!(ctx.reduce(&one).unwrap(), Poly::one());
        // Correctly rounded (50-digit references).
        assert_eq!(ctx.to_f64(&c1), 0.999996891660592);
        assert_eq!(ctx.to_f64(&s5), 0.012466314595415034);
        // √(1 - cos²γ) = sin γ; √(cos γ) is not in the ring.
        let om = Poly::one().sub(&ctx.mul(&c1, &c1).unwrap());
        assert_eq!(ctx.sqrt_fixed(&om).unwrap(), s1);
        assert!(ctx.sqrt_fixed(&c1).is_err());
        // Another base in the same context is an error.
        assert!(ctx.adjoin_fixed(1, 1080).is_err());
        assert!(ctx.fixed_cos_sin(MAX_FIXED_MULTIPLE + 1).is_err());
    }
}
