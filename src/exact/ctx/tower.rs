//! Square roots in the tower: numeric radicals (denesting, inverses), square roots in the
//! current ring, symbolic radicals and the test that keeps them independent.

use super::*;
use crate::exact::poly::gcd_with;

impl Ctx {
    /// The inverse of a nonzero number in the tower.
    pub fn inv_numeric(&self, x: &Poly) -> XResult<Poly> {
        if self.has_fixed(x) {
            return Err(ExactError::Internal(InternalError::FixedInverse));
        }
        if let Some(c) = x.as_constant() {
            return c
                .inv()
                .map(Poly::constant)
                .ok_or(ExactError::DivisionByZero);
        }
        let Some(beta) = x.max_var() else {
            return Err(ExactError::DivisionByZero);
        };
        if let Some((cv, _, m)) = self.cyclo() {
            if cv == beta {
                let u = poly_to_upoly(x, cv).ok_or(ExactError::DivisionByZero)?;
                self.charge((m.len() * m.len()) as u64)?;
                let inv = upoly::uinv(&u, &m).ok_or(ExactError::DivisionByZero)?;
                return upoly_to_poly(&inv, cv);
            }
        }
        let b = self.rel_of(beta)?;
        let parts = x.split_var(beta);
        let u = parts.first().cloned().unwrap_or_default();
        let v = parts.get(1).cloned().unwrap_or_default();
        // (u + vβ)(u - vβ) = u² - b v², which lies lower in the tower.
        let n = self.reduce(&u.mul(&u)?.sub(&b.mul(&v.mul(&v)?)?))?;
        if n.is_zero() {
            return Err(ExactError::DivisionByZero);
        }
        let ninv = self.inv_numeric(&n)?;
        let conj = u.sub(&v.mul(&Poly::var(beta))?);
        self.mul(&conj, &ninv)
    }

    fn rel_of(&self, v: Var) -> XResult<Poly> {
        self.gen(v).and_then(|g| g.rel).ok_or(ExactError::Internal(
            InternalError::GeneratorWithoutRelation,
        ))
    }

    /// Exact quotient `u / b` in the ring, when it can be found.
    fn div_in_ring(&self, u: &Poly, b: &Poly) -> XResult<Option<Poly>> {
        if b.is_zero() {
            return Ok(None);
        }
        self.charge(mul_cost(u, b))?;
        if self.is_numeric(b) && !self.has_fixed(b) {
            let bi = self.inv_numeric(b)?;
            return Ok(Some(self.mul(u, &bi)?));
        }
        // A division stopped by a limit is an error, never "does not divide".
        match u.try_div_exact(b)? {
            Some(q) => Ok(Some(self.reduce(&q)?)),
            None => Ok(None),
        }
    }

    /// The eliminated generators (excluding signs) below `limit`, ascending.
    fn tower_levels(&self) -> Vec<(Var, Poly, bool)> {
        let d = self.data.borrow();
        d.gens
            .iter()
            .enumerate()
            .filter(|(i, _)| !d.retired.contains(&(*i as Var)))
            .filter_map(|(i, g)| match (&g.kind, &g.rel) {
                (
                    GenKind::Sign
                    | GenKind::Cyclo { .. }
                    | GenKind::FixedCos { .. }
                    | GenKind::FixedSin { .. },
                    _,
                ) => None,
                (k, Some(r)) => Some((i as Var, r.clone(), *k == GenKind::NumRadical)),
                _ => None,
            })
            .collect()
    }

    /// A square root of `x` (normal form) in the current ring, up to sign, if one exists.
    /// Every root returned has been verified by squaring.
    fn sqrt_in_ring(&self, x: &Poly) -> XResult<Option<Poly>> {
        // Deciding whether a large polynomial is a square costs about the square of its size;
        // beyond the limit the root is an error, never a guess (a missed square would make
        // zero tests unsound).
        if x.len() > MAX_SQRT_TERMS {
            return Err(ExactError::SqrtTooManyTerms(x.len()));
        }
        self.charge((x.len() as u64).saturating_mul(x.len() as u64))?;
        let numeric = self.is_numeric(x);
        let levels: Vec<(Var, Poly, bool)> = self
            .tower_levels()
            .into_iter()
            .filter(|(_, _, is_num)| !numeric || *is_num)
            .collect();
        let mut budget = SQRT_SEARCH_BUDGET;
        let r = self.sqrt_rec(x, &levels, &mut budget)?;
        if let Some(r) = &r {
            let sq = self.mul(r, r)?;
            if &sq != x {
                return Ok(None);
            }
        }
        Ok(r)
    }

    fn sqrt_rec(
        &self,
        x: &Poly,
        levels: &[(Var, Poly, bool)],
        budget: &mut usize,
    ) -> XResult<Option<Poly>> {
        // Each step squares, divides and takes polynomial roots of polynomials of this size.
        self.charge(
            (x.len() as u64)
                .saturating_mul(x.len() as u64)
                .saturating_mul(4)
                .max(1),
        )?;
        if *budget == 0 {
            // Giving up must not read as "not a square": that would let a new radical make the
            // ring a non-domain and zero tests unsound.
            return Err(ExactError::SqrtSearchLimit);
        }
        *budget -= 1;
        if x.is_zero() {
            return Ok(Some(Poly::zero()));
        }
        let Some(((beta, b, is_num), lower)) = levels.split_last() else {
            if self.cyclo().is_some() {
                return self.sqrt_over_cyclo(x);
            }
            return Ok(x.try_sqrt_exact()?);
        };
        let beta = *beta;
        if !x.contains(beta) {
            // A symbolic level that shares no variable with x cannot help.
            if !*is_num {
                let bv = b.vars();
                let relevant = x.vars().iter().any(|v| bv.contains(v));
                if !relevant {
                    return self.sqrt_rec(x, lower, budget);
                }
            }
            if let Some(r) = self.sqrt_rec(x, lower, budget)? {
                return Ok(Some(r));
            }
            if let Some(w) = self.div_in_ring(x, b)? {
                if let Some(r) = self.sqrt_rec(&w, lower, budget)? {
                    return Ok(Some(self.mul(&r, &Poly::var(beta))?));
                }
            }
            return Ok(None);
        }
        let parts = x.split_var(beta);
        let u = parts.first().cloned().unwrap_or_default();
        let v = parts.get(1).cloned().unwrap_or_default();
        let n2 = self.reduce(&u.mul(&u)?.sub(&b.mul(&v.mul(&v)?)?))?;
        let Some(n) = self.sqrt_rec(&n2, lower, budget)? else {
            return Ok(None);
        };
        let half = Q::ratio(1, 2);
        for sign in [1i64, -1] {
            let t = u.add(&n.scale(&Q::int(sign))).scale(&half);
            if t.is_zero() {
                continue;
            }
            if let Some(a1) = self.sqrt_rec(&t, lower, budget)? {
                if a1.is_zero() {
                    continue;
                }
                if let Some(a2) = self.div_in_ring(&v, &a1.scale(&Q::int(2)))? {
                    let cand = a1.add(&self.mul(&a2, &Poly::var(beta))?);
                    if self.mul(&cand, &cand)? == *x {
                        return Ok(Some(cand));
                    }
                }
            }
        }
        Ok(None)
    }

    /// A square root of `x` in `ℚ(c)[free symbols]`, `c` the cyclotomic generator, up to sign:
    /// exact for rationals (`√s` lies in `ℚ(cos 2π/N)` exactly when `√p` does for every prime
    /// `p` of the square-free part of `s`: `8 | N` for 2, `p | N` for odd `p`), for
    /// polynomials over ℚ (a monic polynomial over ℚ that is a square over the field is a
    /// square over ℚ, its root being fixed by every automorphism), and for numbers of the
    /// field: proven not a square when their norm is not a rational square, found when they
    /// are a rational multiple of the square of one cosine `cos(2πk/N)`. Anything else is an
    /// error rather than a guess.
    fn sqrt_over_cyclo(&self, x: &Poly) -> XResult<Option<Poly>> {
        let Some((cv, n, m)) = self.cyclo() else {
            return Ok(x.try_sqrt_exact()?);
        };
        if x.is_zero() {
            return Ok(Some(Poly::zero()));
        }
        if let Some(q) = x.as_constant() {
            return self.sqrt_rational_in_cyclo(&q, n);
        }
        if !x.contains(cv) {
            // x = l · m with m monic: a square over the field iff m is one over ℚ and l is a
            // square in the field.
            let Some(l) = x.leading().map(|t| t.coeff.clone()) else {
                return Ok(None);
            };
            let Some(inv) = l.inv() else {
                return Ok(None);
            };
            let Some(r) = x.scale(&inv).try_sqrt_exact()? else {
                return Ok(None);
            };
            let Some(sl) = self.sqrt_rational_in_cyclo(&l, n)? else {
                return Ok(None);
            };
            return Ok(Some(self.mul(&r, &sl)?));
        }
        if let Some(r) = x.try_sqrt_exact()? {
            let r = self.reduce(&r)?;
            if self.mul(&r, &r)? == *x {
                return Ok(Some(r));
            }
        }
        if let Some(u) = poly_to_upoly(x, cv) {
            // A number of the field.
            let norm = upoly::resultant(&m, &u);
            if norm.signum() < 0 || norm.sqrt_exact().is_none() {
                return Ok(None);
            }
            let half = n / 2;
            for k in 0..=half {
                let t = self.cyclo_cos(k as i64)?;
                if t.is_zero() {
                    continue;
                }
                let t2 = self.mul(&t, &t)?;
                // x = q t² for a rational q?
                let (Some(lx), Some(lt)) = (x.leading(), t2.leading()) else {
                    continue;
                };
                let Some(q) = lx.coeff.div(lt.coeff) else {
                    continue;
                };
                if t2.scale(&q) != *x {
                    continue;
                }
                if let Some(sq) = self.sqrt_rational_in_cyclo(&q, n)? {
                    return Ok(Some(self.mul(&sq, &t)?));
                }
            }
        }
        Err(ExactError::SqrtNotInField(Box::new(RootNotInField {
            radicand: self.display(x),
            field: n,
        })))
    }

    /// `√q` in `ℚ(cos 2π/n)`, if it lies there (up to sign).
    fn sqrt_rational_in_cyclo(&self, q: &Q, n: u64) -> XResult<Option<Poly>> {
        if q.signum() < 0 {
            return Ok(None);
        }
        if q.is_zero() {
            return Ok(Some(Poly::zero()));
        }
        // q = (num · den) / den².
        let s = q.numer() * q.denom();
        let Some((root, primes)) = cyclo::squarefree_primes(&s) else {
            return Ok(None);
        };
        if !primes.iter().all(|p| cyclo::prime_root_in_field(*p, n)) {
            return Ok(None);
        }
        let mut acc = Poly::constant(Q::from_big(num_rational::BigRational::new(root, q.denom())));
        for p in primes {
            let mut r = Poly::zero();
            for (w, k) in cyclo::prime_root_as_cosines(p, n) {
                r = r.add(&self.cyclo_cos(k as i64)?.scale(&w));
            }
            acc = self.mul(&acc, &r)?;
        }
        Ok(Some(acc))
    }

    /// The symbolic radicals in use (not retired into products of others), with their
    /// radicands.
    fn symbolic_radicals_in_use(&self) -> Vec<(Var, Poly)> {
        let d = self.data.borrow();
        d.gens
            .iter()
            .enumerate()
            .filter(|(i, g)| g.kind == GenKind::SymRadical && !d.retired.contains(&(*i as Var)))
            .filter_map(|(i, g)| g.rel.clone().map(|r| (i as Var, r)))
            .collect()
    }

    /// In a multiquadratic extension, `y` is a square exactly when `y` times the product of
    /// some of the symbolic radicands already adjoined is one. Such a `y` must not get a
    /// generator of its own (the ring would stop being a domain); that case is reported as an
    /// error instead of guessed. The subsets are tried one by one (at most 11 radicals in
    /// use), unless the radicands form a coprime base ([`Ctx::in_coprime_base`]), which
    /// proves every product of them a non-square at once.
    fn check_independent(&self, y: &Poly) -> XResult<()> {
        if self.point_mode && self.is_numeric(y) {
            return Ok(());
        }
        let existing = self.symbolic_radicals_in_use();
        if !existing.is_empty() && self.in_coprime_base(y, &existing)? {
            return Ok(());
        }
        if existing.len() > 10 {
            return Err(ExactError::TooManySymbolicRoots);
        }
        for mask in 1u32..(1 << existing.len()) {
            let mut p = y.clone();
            let mut names = Vec::new();
            for (k, (v, r)) in existing.iter().enumerate() {
                if mask >> k & 1 == 1 {
                    p = self.mul(&p, r)?;
                    names.push(self.display(&Poly::var(*v)));
                }
            }
            if self.sqrt_in_ring(&p)?.is_some() {
                let shown = self.display(y);
                let root = if shown.contains(' ') {
                    format!("√({shown})")
                } else {
                    format!("√{shown}")
                };
                return Err(ExactError::DependentRoot(Box::new(DependentRoot {
                    root,
                    roots: names,
                })));
            }
        }
        Ok(())
    }

    /// Whether `y` and the radicands in use form a **coprime base**: polynomials in the free
    /// symbols alone (declared components and angles used as numbers, no generator with a
    /// relation), each of positive degree and square-free, pairwise coprime, and coprime to
    /// the radicands of the unit constraints (`u_z² = 1 - u_x² - u_y²` is a square root
    /// of a polynomial in free symbols too, so it joins the base).
    ///
    /// Then no product of a nonempty subset is a square in the fraction field `F` of the
    /// ring, so adjoining `√y` keeps it a domain: such a product is a square-free polynomial
    /// of positive degree over ℚ, hence over every field of constants the tower holds
    /// (square-freeness is a gcd with the derivatives, which does not change with the
    /// field), so it is no square in `K(free symbols)`; the cosines and sines of angle bases
    /// are further variables on a rational curve (purely transcendental over it), and by
    /// Kummer theory the square roots of the base, unit radicands included, are independent.
    fn in_coprime_base(&self, y: &Poly, existing: &[(Var, Poly)]) -> XResult<bool> {
        let free_only = |p: &Poly| -> bool {
            let d = self.data.borrow();
            p.as_constant().is_none()
                && p.vars().iter().all(|v| {
                    matches!(
                        d.gens.get(*v as usize).map(|g| &g.kind),
                        Some(GenKind::Free | GenKind::AngleValue { .. })
                    )
                })
        };
        if !free_only(y) || !existing.iter().all(|(_, r)| free_only(r)) {
            return Ok(false);
        }
        let units: Vec<Poly> = {
            let d = self.data.borrow();
            d.gens
                .iter()
                .filter(|g| matches!(g.kind, GenKind::Unit { .. }))
                .filter_map(|g| g.rel.clone())
                .collect()
        };
        if !units.iter().all(free_only) {
            return Ok(false);
        }
        let mut base: Vec<&Poly> = existing.iter().map(|(_, r)| r).collect();
        base.extend(units.iter());
        base.push(y);
        let mut charge = |n: u64| self.charge(n);
        for (i, a) in base.iter().enumerate() {
            if !a.is_squarefree_with(&mut charge)? {
                return Ok(false);
            }
            for b in base.iter().skip(i + 1) {
                if !a.vars().iter().any(|v| b.contains(*v)) {
                    continue;
                }
                if gcd_with(a, b, &mut charge)?.as_constant().is_none() {
                    return Ok(false);
                }
            }
        }
        Ok(true)
    }

    /// A new radical generator `√r` (the caller has checked that `r` is not a square).
    fn new_radical(&self, r: Poly, numeric: bool) -> XResult<Var> {
        if let Some(v) = self.data.borrow().radicals.get(&r) {
            return Ok(*v);
        }
        self.check_independent(&r)?;
        if numeric {
            let count = self
                .data
                .borrow()
                .gens
                .iter()
                .filter(|g| g.kind == GenKind::NumRadical)
                .count();
            if count >= MAX_RADICALS {
                return Err(ExactError::TooManyGenerators);
            }
        }
        let shown = self.display(&r);
        let name = if r.as_constant().is_some_and(|c| c.is_integer()) {
            format!("√{shown}")
        } else {
            format!("√({shown})")
        };
        let kind = if numeric {
            GenKind::NumRadical
        } else {
            GenKind::SymRadical
        };
        let v = self.push(Gen {
            name,
            kind,
            rel: Some(r.clone()),
        })?;
        self.data.borrow_mut().radicals.insert(r, v);
        Ok(v)
    }

    /// The principal square root of a non-negative number, in radical form.
    pub fn sqrt_numeric(&self, x: &Poly) -> XResult<Poly> {
        if self.has_fixed(x) {
            return self.sqrt_fixed(x);
        }
        let s = self.sign(x)?;
        if s < 0 {
            return Err(ExactError::NegativeSqrt(self.display(x)));
        }
        if s == 0 {
            return Ok(Poly::zero());
        }
        if let Some(r) = self.sqrt_in_ring(x)? {
            return if self.sign(&r)? < 0 {
                Ok(r.neg())
            } else {
                Ok(r)
            };
        }
        // x = a² y with a rational and y a primitive radicand with square-free content.
        let (a, y) = self.split_square_content(x)?;
        if let Some(r) = self.sqrt_in_ring(&y)? {
            let r = if self.sign(&r)? < 0 { r.neg() } else { r };
            return Ok(r.scale(&a));
        }
        let g = self.new_radical(y, true)?;
        Ok(Poly::var(g).scale(&a))
    }

    /// The square root of a symbolic value: `Ok((root, exact_sign))` where `exact_sign` is
    /// false when the root is only known up to sign.
    pub fn sqrt_symbolic(&self, x: &Poly) -> XResult<(Poly, bool)> {
        if self.has_fixed(x) {
            // A radical over the fixed base angle would escape its zero test (`fixed.rs`).
            return Err(ExactError::UnsupportedAngle(format!(
                "the square root of {}, which mixes the cosine or sine of an angle beyond the cyclotomic fields with symbols, is not supported",
                self.display(x)
            )));
        }
        // The same radicand gives the same non-negative radical every time it is written (a
        // retired one its value, a product of non-negative roots).
        let (a, y) = self.split_square_content(x)?;
        let known = self.data.borrow().radicals.get(&y).copied();
        if let Some(g) = known {
            return Ok((self.reduce(&Poly::var(g))?.scale(&a), true));
        }
        // From here on the statement has `y ≥ 0` wherever its values are real, which the
        // refinement below may use (`Ctx::domain_nonneg`); forgotten if the root fails.
        let mark = self.mark_taken(&y);
        let root = self.sqrt_symbolic_taken(x, &a, &y);
        if root.is_err() {
            self.unmark_taken(mark);
        }
        root
    }

    /// [`Ctx::sqrt_symbolic`] of `x = a² y` once `y` is recorded as taken.
    fn sqrt_symbolic_taken(&self, x: &Poly, a: &Q, y: &Poly) -> XResult<(Poly, bool)> {
        let (a, y) = (a.clone(), y.clone());
        if let Some(r) = self.sqrt_in_ring(x)? {
            if self.is_numeric(&r) {
                let r = if self.sign(&r)? < 0 { r.neg() } else { r };
                return Ok((r, true));
            }
            // A root that is one term with even powers of the free symbols and any powers of
            // (non-negative) radicals has a known sign: x², √2 √(x² + 1).
            if let Some(sign) = self.monomial_sign(&r) {
                return Ok((if sign < 0 { r.neg() } else { r }, true));
            }
            // So has a root that is visibly non-negative up to sign: (y² + 1) √(x² + 1).
            if self.visibly_nonnegative(&r) {
                return Ok((r, true));
            }
            let n = r.neg();
            if self.visibly_nonnegative(&n) {
                return Ok((n, true));
            }
            return Ok((r, false));
        }
        if let Some(r) = self.sqrt_of_square_factor(&y)? {
            return Ok((r.scale(&a), true));
        }
        if let Some(r) = self.split_radical(&y)? {
            return Ok((r.scale(&a), true));
        }
        let g = self.new_radical(y, false)?;
        Ok((Poly::var(g).scale(&a), true))
    }

    /// `√(m² y₁) = m √y₁` up to the sign of `m`, for the even part `m²` of the monomial factor
    /// of `y` in real generators (free symbols, cosines and sines, unit components): so
    /// `√(x² |q|²)` is `σ x |q|` and `√(x y²)` is `σ y √x`, and a root of the other factor
    /// taken later (`|q|`, `√x`) is the same radical; the root is multiplied by the sign of
    /// `m` (`σ` for `x`), so it is the principal root. Where `m ≠ 0`, `y ≥ 0` exactly when `y₁ ≥ 0`, and where
    /// `m = 0` both sides are 0, so the value is the principal root. `None` when `y` has no
    /// such factor, or `y₁` is a negative number.
    fn sqrt_of_square_factor(&self, y: &Poly) -> XResult<Option<Poly>> {
        if self.point_mode || y.is_zero() {
            return Ok(None);
        }
        let mut half: Vec<(Var, u32)> = Vec::new();
        let mut square: Vec<(Var, u32)> = Vec::new();
        {
            let d = self.data.borrow();
            for v in y.vars() {
                let e = y.terms().map(|t| t.exp(v)).min().unwrap_or(0);
                let real = matches!(
                    d.gens.get(v as usize).map(|g| &g.kind),
                    Some(
                        GenKind::Free
                            | GenKind::Cos { .. }
                            | GenKind::Sin { .. }
                            | GenKind::Unit { .. }
                            | GenKind::AngleValue { .. }
                    )
                );
                if real && e >= 2 {
                    half.push((v, e / 2));
                    square.push((v, e / 2 * 2));
                }
            }
        }
        if half.is_empty() {
            return Ok(None);
        }
        let m2 = Poly::monomial(Q::ONE, &square)?;
        let Some(y1) = y.div_exact(&m2) else {
            return Ok(None);
        };
        let r1 = if self.is_numeric(&y1) {
            if self.sign(&y1)? < 0 {
                return Ok(None);
            }
            self.sqrt_numeric(&y1)?
        } else {
            let (r1, exact) = self.sqrt_symbolic(&y1)?;
            if exact {
                r1
            } else {
                let s = self.sign_poly(&r1)?;
                self.mul(&r1, &s)?
            }
        };
        let m = Poly::monomial(Q::ONE, &half)?;
        let s = self.sign_poly(&m)?;
        let m = self.mul(&m, &s)?;
        Ok(Some(self.mul(&m, &r1)?))
    }

    /// Norms multiply: `√(a b) = √a √b` where `a, b ≥ 0` are known ([`Ctx::known_nonneg`]:
    /// sums of squares, the order assumptions in force). The radicand `y` (not a square in the
    /// ring) is compared with the radicand `b` of each symbolic radical `β` in use:
    ///
    /// - `b | y`, `y = b y₁`: then `√y = β √y₁` when `b ≥ 0` and `y₁ ≥ 0` are known (`y₁` a
    ///   number, a square whose root has a known sign, or a radicand adjoined in turn);
    /// - `y | b`, `b = y b₁`: then `β` is retired: `√y` and `√b₁` are taken (with `β` left out
    ///   of the independence test), and `β` is rewritten as their product `√y √b₁` in every
    ///   normal form from then on. A radicand is thus refined against the ones in use into
    ///   factors, and a root never has two names: `|p q|` then `|p|` gives `|p q| = |p| |q|`.
    ///
    /// **Integral domain.** The ring `R` before the step is a domain (by induction). Retiring
    /// `β` replaces `R = R₀[β]/(β² - b)` by `R' = R₀[α, γ]/(α² - y, γ² - b₁)`, both new
    /// generators adjoined through [`Ctx::new_radical`] (or found in `R₀`), so `R'` is a
    /// domain by the independence test against every radicand still in use, exactly as for
    /// any radical. The map `β ↦ α γ` sends the basis `1, β` over `R₀` to part of the basis
    /// `1, α, γ, α γ` of `R'` (or, when one root lies in `R₀`, to `1` and a nonzero multiple
    /// of one new generator); it respects `β² = b` and is injective, so `R` is a subring of
    /// `R'`: every value computed before keeps its zero test, and normal forms stay unique
    /// because `β` never occurs in one. The value `α γ` is the principal root `√b` itself
    /// because `y, b₁ ≥ 0` are known. A radical whose radicand (or a sign's root) mentions `β`
    /// is left alone: its relation would no longer be over earlier generators.
    ///
    /// Every division and product is charged against the work budget; a refinement that fails
    /// (an independence error, a root of unknown sign) is undone and the radicand adjoined as
    /// before.
    fn split_radical(&self, y: &Poly) -> XResult<Option<Poly>> {
        if self.point_mode {
            return Ok(None);
        }
        let in_use = self.symbolic_radicals_in_use();
        let yv = y.vars();
        for (beta, b) in in_use {
            if !b.vars().iter().any(|v| yv.contains(v)) {
                continue;
            }
            self.charge(mul_cost(y, &b).saturating_mul(2))?;
            if let Some(y1) = y.try_div_exact(&b)? {
                if !self.domain_nonneg(&b) {
                    continue;
                }
                if let Some(r1) = self.nonneg_root(&y1)? {
                    return Ok(Some(self.mul(&Poly::var(beta), &r1)?));
                }
                continue;
            }
            let Some(b1) = b.try_div_exact(y)? else {
                if let Some(r) = self.split_common_factor(beta, &b, y)? {
                    return Ok(Some(r));
                }
                continue;
            };
            if !self.domain_nonneg(y)
                || !(self.domain_nonneg(&b1) || self.sqrt_in_ring(&b1)?.is_some())
                || self.is_mentioned(beta)
            {
                continue;
            }
            if let Some(r) = self.retire(beta, y, &b1)? {
                return Ok(Some(r));
            }
        }
        Ok(None)
    }

    /// The coprime refinement of `√y` against a radical `β = √b` in use when neither radicand
    /// divides the other: `g = gcd(y, b)` (up to sign), `b = g b₁`, `y = g y₁`. With
    /// `g ≥ 0`, `b₁ ≥ 0` and `y₁ ≥ 0` known (or `b₁`, `y₁` squares whose roots have a known
    /// sign), `β` is retired for `√g √b₁` as in [`Ctx::retire`] and `√y = √g √y₁` (the
    /// root of `y₁` refined in turn against the radicals then in use). The domain argument is
    /// the one of [`Ctx::split_radical`] with `g` for `y`. Signs not known: `None`, with the
    /// context as it was (`√(x y) √(x z) ≠ x √(y z)` at `x = y = z = -1`).
    fn split_common_factor(&self, beta: Var, b: &Poly, y: &Poly) -> XResult<Option<Poly>> {
        if self.is_mentioned(beta) {
            return Ok(None);
        }
        let g = gcd_with(y, b, &mut |n| self.charge(n))?;
        if g.as_constant().is_some() {
            return Ok(None);
        }
        for g in [g.clone(), g.neg()] {
            if !self.domain_nonneg(&g) {
                continue;
            }
            self.charge(mul_cost(y, &g).saturating_add(mul_cost(b, &g)))?;
            let (Some(b1), Some(y1)) = (b.try_div_exact(&g)?, y.try_div_exact(&g)?) else {
                return Err(ExactError::Internal(InternalError::GcdDoesNotDivide));
            };
            let signed = |p: &Poly| -> XResult<bool> {
                Ok(self.domain_nonneg(p) || self.sqrt_in_ring(p)?.is_some())
            };
            if !signed(&b1)? || !signed(&y1)? {
                continue;
            }
            let saved = self.data.borrow().clone();
            let root = (|| -> XResult<Option<Poly>> {
                let Some(rg) = self.retire(beta, &g, &b1)? else {
                    return Ok(None);
                };
                let Some(ry1) = self.nonneg_root(&y1)? else {
                    return Ok(None);
                };
                Ok(Some(self.mul(&rg, &ry1)?))
            })();
            match root {
                Ok(Some(r)) => return Ok(Some(r)),
                _ => *self.data.borrow_mut() = saved,
            }
        }
        Ok(None)
    }

    /// Retires the radical `β = √(y b₁)` for `√y √b₁` (see [`Ctx::split_radical`]), returning
    /// `√y`; `None`, with the context as it was, when a root cannot be taken with a known sign.
    fn retire(&self, beta: Var, y: &Poly, b1: &Poly) -> XResult<Option<Poly>> {
        let saved = self.data.borrow().clone();
        self.data.borrow_mut().retired.push(beta);
        let roots = (|| -> XResult<Option<(Poly, Poly)>> {
            let Some(ry) = self.nonneg_root(y)? else {
                return Ok(None);
            };
            let Some(rb) = self.nonneg_root(b1)? else {
                return Ok(None);
            };
            let value = self.mul(&ry, &rb)?;
            Ok(Some((ry, value)))
        })();
        match roots {
            Ok(Some((ry, value))) if !value.contains(beta) => {
                self.data.borrow_mut().rewrites.insert(beta, value);
                Ok(Some(ry))
            }
            _ => {
                *self.data.borrow_mut() = saved;
                Ok(None)
            }
        }
    }

    /// The non-negative square root of `p`, when `p ≥ 0` is known or `p` is a square whose
    /// root has a known sign; `None` otherwise.
    fn nonneg_root(&self, p: &Poly) -> XResult<Option<Poly>> {
        if self.is_numeric(p) {
            if self.sign(p)? < 0 {
                return Ok(None);
            }
            return Ok(Some(self.sqrt_numeric(p)?));
        }
        if let Some(r) = self.sqrt_in_ring(p)? {
            if self.domain_nonneg(&r) {
                return Ok(Some(r));
            }
            let n = r.neg();
            if self.domain_nonneg(&n) {
                return Ok(Some(n));
            }
            return Ok(self
                .monomial_sign(&r)
                .map(|s| if s < 0 { r.neg() } else { r }));
        }
        if !self.domain_nonneg(p) {
            return Ok(None);
        }
        let (root, exact) = self.sqrt_symbolic(p)?;
        Ok(exact.then_some(root))
    }

    /// Whether generator `v` occurs in another generator's relation or in the root of an
    /// unknown sign (then it cannot be retired: those must stay over earlier generators). The
    /// value of a radical retired before may mention it: values are substituted until none
    /// is left.
    fn is_mentioned(&self, v: Var) -> bool {
        let d = self.data.borrow();
        d.gens
            .iter()
            .enumerate()
            .any(|(i, g)| i as Var != v && g.rel.as_ref().is_some_and(|r| r.contains(v)))
            || d.sign_roots
                .values()
                .any(|(r, den)| r.contains(v) || den.as_ref().is_some_and(|x| x.contains(v)))
    }

    /// The sign of a one-term polynomial whose free symbols all have even exponents and whose
    /// other generators are non-negative radicals; `None` otherwise.
    fn monomial_sign(&self, r: &Poly) -> Option<i32> {
        if r.len() != 1 {
            return None;
        }
        let t = r.leading()?;
        let d = self.data.borrow();
        for (v, e) in t.vars() {
            match d.gens.get(v as usize).map(|g| &g.kind) {
                Some(GenKind::NumRadical | GenKind::SymRadical | GenKind::Cyclo { .. }) => {}
                Some(
                    GenKind::Free
                    | GenKind::Cos { .. }
                    | GenKind::Sin { .. }
                    | GenKind::Unit { .. }
                    | GenKind::AngleValue { .. },
                ) if e % 2 == 0 => {}
                _ => return None,
            }
        }
        Some(t.coeff.signum())
    }

    /// Writes `x = a² y` with `a` a positive rational and `y` having integer coefficients
    /// whose content is square-free (as far as trial division finds).
    /// (Public for display: `x = a² y`.)
    pub fn split_square_content(&self, x: &Poly) -> XResult<(Q, Poly)> {
        // Make the coefficients integers: x = y0 / D² with y0 = x D².
        let mut den = BigInt::one();
        for c in x.coeffs() {
            den = Q::lcm_denoms(&den, &c.denom());
        }
        let d2 = Q::from_big(num_rational::BigRational::from_integer(&den * &den));
        let y0 = x.scale(&d2);
        let mut g = BigInt::zero();
        for c in y0.coeffs() {
            g = num_integer::Integer::gcd(&g, &c.numer());
        }
        let g = g.abs();
        let (sq, _rest) = square_part(&g);
        // x = (sq / D)² · (y0 / sq²)
        let sq2 = Q::from_big(num_rational::BigRational::from_integer(&sq * &sq));
        let y = y0.scale(&sq2.inv().unwrap_or(Q::ONE));
        let a = Q::from_big(num_rational::BigRational::new(sq, den));
        Ok((a, y))
    }
}

/// The primes below this bound are the ones [`square_part`] divides out.
const SQUARE_PART_BOUND: u32 = 10_000;

/// The primes below [`SQUARE_PART_BOUND`] and their product, computed once.
fn small_primes() -> &'static (Vec<u32>, num_bigint::BigUint) {
    static PRIMES: std::sync::OnceLock<(Vec<u32>, num_bigint::BigUint)> =
        std::sync::OnceLock::new();
    PRIMES.get_or_init(|| {
        let n = SQUARE_PART_BOUND as usize;
        let mut composite = vec![false; n];
        let mut primes = Vec::new();
        for i in 2..n {
            if !composite[i] {
                primes.push(i as u32);
                for j in (i * i..n).step_by(i) {
                    composite[j] = true;
                }
            }
        }
        let product = primes
            .iter()
            .fold(num_bigint::BigUint::one(), |acc, p| acc * *p);
        (primes, product)
    })
}

/// `n mod m` for a small modulus, without allocating.
fn rem_small(n: &num_bigint::BigUint, m: u32) -> u32 {
    let m = u64::from(m);
    n.iter_u32_digits()
        .rev()
        .fold(0u64, |r, d| ((r << 32) | u64::from(d)) % m) as u32
}

/// The largest `s` with `s² | n` found by trial division up to 10⁴, and `n / s²`: `s` is the
/// product of `p^⌊v_p(n)/2⌋` over the primes `p < 10⁴` (for `n ≤ 0`, `s = 1`). The primes that
/// divide `n` are read off `gcd(n, ∏ p)`, so only they are tried.
pub(super) fn square_part(n: &BigInt) -> (BigInt, BigInt) {
    let mut s = BigInt::one();
    let mut rest = n.clone();
    if rest.sign() != num_bigint::Sign::Plus {
        return (s, rest);
    }
    let (primes, product) = small_primes();
    // The square-free product of the small primes dividing `n` (the product reduced modulo
    // `n` first: a gcd of two numbers of `n`'s size).
    let mut g = num_integer::Integer::gcd(n.magnitude(), &(product % n.magnitude()));
    for &p in primes {
        if g.is_one() {
            break;
        }
        if rem_small(&g, p) != 0 {
            continue;
        }
        g /= p;
        let pp = BigInt::from(u64::from(p) * u64::from(p));
        while (&rest % &pp).is_zero() {
            rest /= &pp;
            s *= p;
        }
    }
    (s, rest)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn num(ctx: &Ctx, n: i64) -> Poly {
        let _ = ctx;
        Poly::int(n)
    }

    /// The trial division `square_part` replaced, as the reference.
    fn square_part_by_trial(n: &BigInt) -> (BigInt, BigInt) {
        let mut s = BigInt::one();
        let mut rest = n.clone();
        if rest.is_zero() {
            return (s, rest);
        }
        let mut p = 2u32;
        while p < 10_000 {
            let pp = BigInt::from(p) * BigInt::from(p);
            if pp > rest {
                break;
            }
            while (&rest % &pp).is_zero() {
                rest /= &pp;
                s *= p;
            }
            p += if p == 2 { 1 } else { 2 };
        }
        (s, rest)
    }

    #[test]
    fn square_part_is_the_trial_division() {
        let mut cases: Vec<BigInt> = (-20i64..=2000).map(BigInt::from).collect();
        // Large numbers with repeated small and large prime factors, and with factors near and
        // above the bound.
        let mut x = BigInt::from(1u64 << 40) * BigInt::from(3u32).pow(7u32);
        for f in [
            9973u64, 9973, 10_007, 10_007, 7919, 2, 5, 5, 5, 99_991, 1_000_003,
        ] {
            x *= f;
            cases.push(x.clone());
            cases.push(&x + 1u32);
            cases.push(-x.clone());
        }
        let mut y = BigInt::from(0x9e37_79b9_7f4a_7c15u64);
        for k in 0..200u64 {
            y = (&y * &y + BigInt::from(k)) % (BigInt::one() << 250u32);
            cases.push(y.clone() * BigInt::from(k * k + 1));
        }
        let factorial: BigInt = (1..=300u32).map(BigInt::from).product();
        cases.push(factorial);
        for n in cases {
            assert_eq!(square_part(&n), square_part_by_trial(&n), "{n}");
        }
    }

    #[test]
    fn numeric_square_roots_denest() {
        let ctx = Ctx::new();
        let r8 = ctx.sqrt_numeric(&num(&ctx, 8)).unwrap();
        let r2 = ctx.sqrt_numeric(&num(&ctx, 2)).unwrap();
        assert_eq!(r8, r2.scale(&Q::int(2)));
        let r3 = ctx.sqrt_numeric(&num(&ctx, 3)).unwrap();
        let r6 = ctx.sqrt_numeric(&num(&ctx, 6)).unwrap();
        assert_eq!(ctx.mul(&r2, &r3).unwrap(), r6);
        // √(3 + 2√2) = 1 + √2
        let x = Poly::int(3).add(&r2.scale(&Q::int(2)));
        assert_eq!(ctx.sqrt_numeric(&x).unwrap(), Poly::one().add(&r2));
        // √(2 + √3) = (√6 + √2)/2
        let y = Poly::int(2).add(&r3);
        let expect = r6.add(&r2).scale(&Q::ratio(1, 2));
        assert_eq!(ctx.sqrt_numeric(&y).unwrap(), expect);
        assert_eq!(ctx.len(), 2, "no generator beyond √2 and √3");
    }

    #[test]
    fn nested_radical_found_in_tower() {
        let ctx = Ctx::new();
        let r2 = ctx.sqrt_numeric(&Poly::int(2)).unwrap();
        let a = ctx.sqrt_numeric(&Poly::int(2).add(&r2)).unwrap();
        let n = ctx.len();
        let b = ctx.sqrt_numeric(&Poly::int(2).sub(&r2)).unwrap();
        assert_eq!(ctx.len(), n, "√(2 - √2) lies in ℚ(√2, √(2 + √2))");
        // b² = 2 - √2 and b > 0
        assert_eq!(ctx.mul(&b, &b).unwrap(), Poly::int(2).sub(&r2));
        assert_eq!(ctx.sign(&b).unwrap(), 1);
        // a b = √2
        assert_eq!(ctx.mul(&a, &b).unwrap(), r2);
    }

    /// The number of symbolic radicals still in use (not retired).
    fn in_use(ctx: &Ctx) -> usize {
        (0..ctx.len() as Var)
            .filter(|v| {
                ctx.gen(*v).is_some_and(|g| g.kind == GenKind::SymRadical) && !ctx.is_retired(*v)
            })
            .count()
    }

    #[test]
    fn radicands_are_refined_into_a_coprime_base() {
        let ctx = Ctx::new();
        let x = Poly::var(ctx.free("x").unwrap());
        let y = Poly::var(ctx.free("y").unwrap());
        let a = x.mul(&x).unwrap().add(&Poly::one()); // x² + 1
        let b = y.mul(&y).unwrap().add(&Poly::one()); // y² + 1
        let ab = a.mul(&b).unwrap();
        // The product first: one radical, √((x² + 1)(y² + 1)).
        let (g, exact) = ctx.sqrt_symbolic(&ab).unwrap();
        assert!(exact);
        assert_eq!(in_use(&ctx), 1);
        let gv = g.max_var().unwrap();
        // Then a factor: the product's radical is retired for √(x² + 1) √(y² + 1).
        let (ra, exact) = ctx.sqrt_symbolic(&a).unwrap();
        assert!(exact);
        assert!(ctx.is_retired(gv));
        assert_eq!(in_use(&ctx), 2);
        let (rb, _) = ctx.sqrt_symbolic(&b).unwrap();
        let n = ctx.len();
        // The other factor is the radical just adjoined, not a new one.
        assert_eq!(ctx.sqrt_symbolic(&b).unwrap().0, rb);
        assert_eq!(ctx.len(), n);
        // The old generator reduces to the product, and the product's root is found again.
        let prod = ctx.mul(&ra, &rb).unwrap();
        assert_eq!(ctx.reduce(&g).unwrap(), prod);
        assert_eq!(ctx.sqrt_symbolic(&ab).unwrap().0, prod);
        assert!(!ctx.reduce(&g).unwrap().contains(gv));
        // Squares are what they were.
        assert_eq!(ctx.mul(&g, &g).unwrap(), ab);
        assert_eq!(ctx.mul(&ra, &ra).unwrap(), a);
        // A multiple by a square factor: √((x² + 1) (y² + 1)²) = (y² + 1) √(x² + 1).
        let abb = ab.mul(&b).unwrap();
        let (r, exact) = ctx.sqrt_symbolic(&abb).unwrap();
        assert!(exact);
        assert_eq!(r, ctx.mul(&ra, &b).unwrap());
        assert_eq!(in_use(&ctx), 2);
    }

    #[test]
    fn radicands_sharing_a_factor_are_refined_by_their_gcd() {
        let ctx = Ctx::new();
        let v = |n: &str| Poly::var(ctx.free(n).unwrap());
        let (x, y, z) = (v("x"), v("y"), v("z"));
        let sq1 = |p: &Poly| p.mul(p).unwrap().add(&Poly::one());
        let (a, b, c) = (sq1(&x), sq1(&y), sq1(&z));
        let ab = a.mul(&b).unwrap();
        let ac = a.mul(&c).unwrap();
        let (g, _) = ctx.sqrt_symbolic(&ab).unwrap();
        let gv = g.max_var().unwrap();
        // Neither radicand divides the other; their gcd x² + 1 splits both.
        let (h, exact) = ctx.sqrt_symbolic(&ac).unwrap();
        assert!(exact);
        assert!(ctx.is_retired(gv));
        assert_eq!(in_use(&ctx), 3);
        let (ra, _) = ctx.sqrt_symbolic(&a).unwrap();
        let (rb, _) = ctx.sqrt_symbolic(&b).unwrap();
        let (rc, _) = ctx.sqrt_symbolic(&c).unwrap();
        assert_eq!(
            in_use(&ctx),
            3,
            "the factors' roots are the ones the refinement made"
        );
        assert_eq!(ctx.reduce(&g).unwrap(), ctx.mul(&ra, &rb).unwrap());
        assert_eq!(h, ctx.mul(&ra, &rc).unwrap());
        assert_eq!(ctx.mul(&h, &h).unwrap(), ac);
        // √(ab) √(ac) = (x² + 1) √(bc), and √(bc) is found in the ring.
        let (rbc, exact) = ctx.sqrt_symbolic(&b.mul(&c).unwrap()).unwrap();
        assert!(exact);
        assert_eq!(in_use(&ctx), 3);
        let lhs = ctx.mul(&ctx.reduce(&g).unwrap(), &h).unwrap();
        assert_eq!(lhs, ctx.mul(&a, &rbc).unwrap());
    }

    #[test]
    fn a_shared_factor_of_unknown_sign_is_not_split() {
        let ctx = Ctx::new();
        let v = |n: &str| Poly::var(ctx.free(n).unwrap());
        let (x, y, z) = (v("x"), v("y"), v("z"));
        let (g, _) = ctx.sqrt_symbolic(&x.mul(&y).unwrap()).unwrap();
        let (h, _) = ctx.sqrt_symbolic(&x.mul(&z).unwrap()).unwrap();
        // √(x y) √(x z) ≠ x √(y z) at x = y = z = -1: nothing is retired, and √(y z) is
        // determined by the two roots in use, an error.
        assert!(!ctx.is_retired(g.max_var().unwrap()));
        assert_ne!(g.max_var(), h.max_var());
        let e = ctx.sqrt_symbolic(&y.mul(&z).unwrap()).unwrap_err();
        assert!(e.to_string().contains("√(y z) is determined by"), "{e}");
        // With the signs known the factor splits.
        let ctx = Ctx::new();
        let v = |n: &str| Poly::var(ctx.free(n).unwrap());
        let (x, y, z) = (v("x"), v("y"), v("z"));
        ctx.set_nonneg(vec![x.clone(), y.clone(), z.clone()]);
        let (g, _) = ctx.sqrt_symbolic(&x.mul(&y).unwrap()).unwrap();
        let (h, _) = ctx.sqrt_symbolic(&x.mul(&z).unwrap()).unwrap();
        let (k, _) = ctx.sqrt_symbolic(&y.mul(&z).unwrap()).unwrap();
        let lhs = ctx.mul(&ctx.reduce(&g).unwrap(), &h).unwrap();
        assert_eq!(lhs, ctx.mul(&x, &k).unwrap());
    }

    #[test]
    fn a_coprime_base_lifts_the_subset_limit() {
        let ctx = Ctx::new();
        let mut roots = Vec::new();
        let mut prod = Poly::one();
        for i in 0..16 {
            let x = Poly::var(ctx.free(&format!("x{i}")).unwrap());
            let r = x.mul(&x).unwrap().add(&Poly::int(i + 1));
            let (root, exact) = ctx.sqrt_symbolic(&r).unwrap();
            assert!(exact);
            roots.push(root);
            prod = prod.mul(&r).unwrap();
        }
        assert_eq!(in_use(&ctx), 16);
        let mut p = Poly::one();
        for r in &roots {
            p = ctx.mul(&p, r).unwrap();
        }
        assert_eq!(ctx.mul(&p, &p).unwrap(), prod);
        // A radicand outside the base (sharing a factor of unknown sign) still meets the limit.
        let x0 = Poly::var(ctx.free("x0").unwrap());
        let t = Poly::var(ctx.free("t").unwrap());
        let e = ctx
            .sqrt_symbolic(&x0.mul(&x0).unwrap().add(&Poly::one()).mul(&t).unwrap())
            .unwrap_err();
        assert!(e.to_string().contains("too many"), "{e}");
    }

    #[test]
    fn a_unit_radicand_is_not_an_independent_root() {
        // u_z² = 1 - u_x² - u_y²: after √((1 - u_x² - u_y²)(x² + 1)), the root √(x² + 1) is
        // that radical over u_z (whose sign is unknown), so it is reported, not adjoined.
        let ctx = Ctx::new();
        let u: Vec<Var> = ["u_x", "u_y", "u_z"]
            .iter()
            .map(|n| ctx.free(n).unwrap())
            .collect();
        assert!(ctx.impose_unit(&u).unwrap());
        let (ux, uy) = (Poly::var(u[0]), Poly::var(u[1]));
        let unit = Poly::one()
            .sub(&ux.mul(&ux).unwrap())
            .sub(&uy.mul(&uy).unwrap());
        let x = Poly::var(ctx.free("x").unwrap());
        let a = x.mul(&x).unwrap().add(&Poly::one());
        ctx.sqrt_symbolic(&unit.mul(&a).unwrap()).unwrap();
        let e = ctx.sqrt_symbolic(&a).unwrap_err();
        assert!(e.to_string().contains("determined by"), "{e}");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]

        /// Products of factors from a pool of sums of squares, rooted in any order: every root
        /// squares to its radicand, the same radicand gives the same root again, and the
        /// radicands left in use form a coprime base.
        #[test]
        fn roots_of_products_refine_into_a_coprime_base(
            subsets in proptest::collection::vec(1u32..32, 1..6)
        ) {
            let ctx = Ctx::new();
            let xs: Vec<Poly> = (0..5).map(|i| Poly::var(ctx.free(&format!("x{i}")).unwrap())).collect();
            let pool: Vec<Poly> = xs
                .iter()
                .enumerate()
                .map(|(i, x)| x.mul(x).unwrap().add(&Poly::int(i as i64 + 1)))
                .collect();
            let mut taken = Vec::new();
            for mask in &subsets {
                let mut r = Poly::one();
                for (k, f) in pool.iter().enumerate() {
                    if mask >> k & 1 == 1 {
                        r = r.mul(f).unwrap();
                    }
                }
                let (root, exact) = ctx.sqrt_symbolic(&r).unwrap();
                proptest::prop_assert!(exact);
                taken.push((r, root));
            }
            for (r, root) in &taken {
                let root = ctx.reduce(root).unwrap();
                proptest::prop_assert_eq!(&ctx.mul(&root, &root).unwrap(), r);
                proptest::prop_assert_eq!(ctx.sqrt_symbolic(r).unwrap().0, root);
            }
            let in_use = ctx.symbolic_radicals_in_use();
            for (i, (_, a)) in in_use.iter().enumerate() {
                for (_, b) in in_use.iter().skip(i + 1) {
                    proptest::prop_assert_eq!(a.gcd(b).unwrap(), Poly::one());
                }
            }
        }
    }

    #[test]
    fn a_root_and_its_rational_multiple_share_one_radical() {
        // √(2 y) = √2 √y wherever √y is real, so in every order the three roots satisfy it
        // (`√y` after `√(2 y)` retires that radical for `√2 √y`) and none is "determined by
        // the roots in use".
        for order in [[0, 1, 2], [2, 1, 0], [1, 0, 2]] {
            let ctx = Ctx::new();
            let y = Poly::var(ctx.free("y").unwrap());
            let rads = [y.scale(&Q::int(2)), y.clone(), Poly::int(2)];
            let mut roots: Vec<Option<Poly>> = vec![None; 3];
            for k in order {
                let r = &rads[k];
                let root = if k == 2 {
                    ctx.sqrt_numeric(r).unwrap()
                } else {
                    let (root, exact) = ctx.sqrt_symbolic(r).unwrap();
                    assert!(exact);
                    root
                };
                assert_eq!(ctx.mul(&root, &root).unwrap(), *r);
                roots[k] = Some(ctx.reduce(&root).unwrap());
            }
            let [Some(a), Some(b), Some(c)] = &roots[..] else {
                panic!("a root is missing");
            };
            assert_eq!(*a, ctx.mul(c, b).unwrap(), "order {order:?}");
        }
    }

    #[test]
    fn factors_of_unknown_sign_are_not_split() {
        let ctx = Ctx::new();
        let x = Poly::var(ctx.free("x").unwrap());
        let y = Poly::var(ctx.free("y").unwrap());
        let xy = x.mul(&y).unwrap();
        let (g, _) = ctx.sqrt_symbolic(&xy).unwrap();
        // √x is independent of √(x y) (x may be negative): adjoined beside it, nothing retired.
        let (rx, _) = ctx.sqrt_symbolic(&x).unwrap();
        assert!(!ctx.is_retired(g.max_var().unwrap()));
        assert_ne!(rx.max_var(), g.max_var());
        assert_eq!(in_use(&ctx), 2);
        // Taking √y as well makes x, y ≥ 0 wherever the values are real (√x and √y are real
        // only there), and there √(x y) = √x √y: it is retired for that product, as it is when
        // √x and √y come first.
        let (ry, _) = ctx.sqrt_symbolic(&y).unwrap();
        assert!(ctx.is_retired(g.max_var().unwrap()));
        assert_eq!(ctx.reduce(&g).unwrap(), ctx.mul(&rx, &ry).unwrap());
        let ctx2 = Ctx::new();
        let x2 = Poly::var(ctx2.free("x").unwrap());
        let y2 = Poly::var(ctx2.free("y").unwrap());
        let (rx2, _) = ctx2.sqrt_symbolic(&x2).unwrap();
        let (ry2, _) = ctx2.sqrt_symbolic(&y2).unwrap();
        let (g2, _) = ctx2.sqrt_symbolic(&x2.mul(&y2).unwrap()).unwrap();
        assert_eq!(g2, ctx2.mul(&rx2, &ry2).unwrap());
        // A radicand whose root failed is not taken: it proves nothing about the domain.
        let ctx3 = Ctx::new();
        let x3 = Poly::var(ctx3.free("x").unwrap());
        assert!(!ctx3.domain_nonneg(&x3));
        ctx3.sqrt_symbolic(&x3).unwrap();
        assert!(ctx3.domain_nonneg(&x3) && ctx3.domain_nonneg(&x3.scale(&Q::int(3))));
        assert!(!ctx3.domain_nonneg(&x3.neg()));
        // Once x, y ≥ 0 are known (the order assumptions), the roots split.
        let ctx = Ctx::new();
        let x = Poly::var(ctx.free("x").unwrap());
        let y = Poly::var(ctx.free("y").unwrap());
        ctx.set_nonneg(vec![x.clone(), y.clone()]);
        let (g, _) = ctx.sqrt_symbolic(&x.mul(&y).unwrap()).unwrap();
        let (rx, _) = ctx.sqrt_symbolic(&x).unwrap();
        let (ry, _) = ctx.sqrt_symbolic(&y).unwrap();
        assert_eq!(ctx.reduce(&g).unwrap(), ctx.mul(&rx, &ry).unwrap());
    }
}
