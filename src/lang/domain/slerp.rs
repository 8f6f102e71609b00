//! The exact domain's `slerp` where the halving of the arc does not reach the parameter: the
//! arc angle found among the statement's angles (a rational number of degrees between numeric
//! ends, a combination of the declared angles under the ranges in force between symbolic
//! ones), and `r^t` written with that angle.

use super::ExactDomain;
use crate::exact::coeff::Q;
use crate::exact::ctx::{scaled_angle_name, split_scaled_angle, PI_NAME};
use crate::exact::ex::Ex;
use crate::exact::poly::{Poly, Var};
use crate::geom::{GeomError, Quat};
use crate::lang::eval::{AngleVal, Domain, DomainError};
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

impl ExactDomain {
    /// `q0 (q0* q1)^t` for numeric unit ends whose relative rotation `q0* q1 = (sin(Ω/2) û,
    /// cos(Ω/2))` has an angle that is a rational multiple of π, at any rational `t`: the
    /// result is `q0 (sin(tΩ/2) û, cos(tΩ/2))`. The angle is guessed from the cosine in `f64`
    /// (a rational multiple of π with a small denominator) and accepted only when its exact
    /// cosine equals the exact scalar part.
    pub(super) fn slerp_exact_angle(
        &mut self,
        q0: &Quat<Ex>,
        q1: &Quat<Ex>,
        t: &Ex,
        fname: &str,
    ) -> Result<Quat<Ex>, DomainError> {
        let not_exact = || {
            DomainError::Argument(format!(
                "exact {fname} at a parameter t that is not k/2^m needs numeric ends whose relative angle is a rational number of degrees"
            ))
        };
        let Some(tq) = t.as_rational() else {
            return Err(not_exact());
        };
        let r = q0.conj() * q1.clone();
        let w = r.w.clone();
        if !w.is_numeric() || !r.x.is_numeric() || !r.y.is_numeric() || !r.z.is_numeric() {
            return self.slerp_symbolic(q0, &r, &tq, fname);
        }
        let Some(a) = self.pi_multiple_of_cos(&w) else {
            return Err(not_exact());
        };
        let ang = AngleVal {
            terms: Default::default(),
            pi: a,
        };
        let (_, s) = self.trig(&ang)?;
        match s.zero_status() {
            Some(false) => {}
            // q0* q1 = 1: equal ends.
            _ if matches!((w.clone() - Ex::one()).zero_status(), Some(true)) => {
                return Ok(q0.clone())
            }
            _ => return Err(GeomError::SlerpAntipodal.into()),
        }
        let part = AngleVal {
            terms: Default::default(),
            pi: ang.pi.clone() * tq.to_big(),
        };
        let (ct, st) = self.trig(&part)?;
        let k = st.div(s);
        let turn = Quat::new(
            r.x.clone() * k.clone(),
            r.y.clone() * k.clone(),
            r.z.clone() * k,
            ct,
        );
        Ok(q0.clone() * turn)
    }
}

/// The arc angle `ψ = φ - 2nπ` of a relative rotation whose scalar part is `cos φ`, for the
/// one `n` that the bounds `enc` of `φ` (from the ranges in force) keep within `[-π, π]`, and
/// whether they keep it strictly inside (away from the antipodal ends). `r^t` is the same for
/// `ψ` and `-ψ`, so its sign does not matter. The errors begin with `lead` (what needs the
/// angle, named `sym`); `tail` ends the one for a range that is not assumed.
fn arc_angle(
    phi: &AngleVal,
    enc: Enclosure,
    lead: &str,
    sym: &str,
    tail: &str,
) -> Result<(AngleVal, bool), DomainError> {
    let phi_text = angle_text(phi);
    let (lo, hi) = enc.map_err(|NoRange { angle: name }| {
        DomainError::Argument(format!(
            "{lead} {sym} ∈ [0°, 180°] of q0* q1, whose cosine is q0 · q1 = cos({phi_text}): {sym} = |{phi_text} - n·360°| for the n that puts it in [0°, 180°], and that depends on the range of {name}, which is not assumed; state it (for example `assume 0° ≤ {name} ≤ 180°`){tail}"
        ))
    })?;
    let one = BigRational::one();
    let two = BigRational::from_integer(2.into());
    // The least n with 2n + 1 ≥ H.
    let n = ((&hi - &one) / &two).ceil();
    if &n * &two - &one > lo {
        return Err(DomainError::Argument(format!(
            "{lead} {sym} ∈ [0°, 180°] of q0* q1, whose cosine is q0 · q1 = cos({phi_text}); under the ranges in force {phi_text} runs from {} to {}, across {}, where the arc from q0 to q1 is a half turn and {sym} turns back, so t {sym} is not one expression in the angles; split the range there",
            pi_text(&lo),
            pi_text(&hi),
            pi_text(&(&n * &two - &one)),
        )));
    }
    let strictly_inside = lo > &n * &two - &one && hi < &n * &two + &one;
    let psi = AngleVal {
        terms: phi.terms.clone(),
        pi: &phi.pi - &n * &two,
    };
    Ok((psi, strictly_inside))
}

/// `U_m(c)`, the Chebyshev polynomial of the second kind (`sin((m + 1) x) = sin x U_m(cos x)`),
/// for `m ≥ -1` (`U_{-1} = 0`).
fn chebyshev_u(c: &Ex, m: i64) -> Ex {
    let (mut prev, mut cur) = (Ex::zero(), Ex::one());
    if m < 0 {
        return prev;
    }
    let two_c = Ex::from_int(2) * c.clone();
    for _ in 0..m {
        let next = two_c.clone() * cur.clone() - prev;
        prev = cur;
        cur = next;
    }
    cur
}

/// An angle `Σ cᵢ θᵢ + r π` as text: `θ/2`, `(β - α)/2` is written `β/2 - α/2`, `θ/2 - 10°`.
fn angle_text(a: &AngleVal) -> String {
    let mut out = String::new();
    for (name, c) in &a.terms {
        let (neg, n, d) = (c < &BigRational::zero(), c.numer().abs(), c.denom().clone());
        let sign = match (out.is_empty(), neg) {
            (true, true) => "-",
            (true, false) => "",
            (false, true) => " - ",
            (false, false) => " + ",
        };
        out.push_str(sign);
        if n != BigInt::from(1) {
            out.push_str(&n.to_string());
        }
        out.push_str(name);
        if d != BigInt::from(1) {
            out.push_str(&format!("/{d}"));
        }
    }
    if !a.pi.is_zero() || out.is_empty() {
        let deg = &a.pi * BigRational::from_integer(BigInt::from(180));
        let (neg, mag) = (deg < BigRational::zero(), deg.abs());
        let num = if mag.is_integer() {
            mag.numer().to_string()
        } else {
            format!("{}/{}", mag.numer(), mag.denom())
        };
        let sign = match (out.is_empty(), neg) {
            (true, true) => "-",
            (true, false) => "",
            (false, true) => " - ",
            (false, false) => " + ",
        };
        out.push_str(&format!("{sign}{num}°"));
    }
    out
}

/// The interval `[L, H]` (multiples of π) that the ranges in force give an angle, or the first
/// angle in it that has no range.
type Enclosure = Result<(BigRational, BigRational), NoRange>;

/// A declared angle that an enclosure needs and no range in force bounds.
#[derive(Clone, Debug, PartialEq, Eq)]
struct NoRange {
    /// The angle's name.
    angle: String,
}

/// A multiple of π in degrees, as text.
fn pi_text(k: &BigRational) -> String {
    angle_text(&AngleVal {
        terms: Default::default(),
        pi: k.clone(),
    })
}

impl ExactDomain {
    /// The multiple `a π`, `a ∈ [0, 1]`, whose cosine is the number `w` exactly: guessed in
    /// `f64` among the rationals with a denominator of at most 720 (quarter degrees), nearest
    /// first, and accepted only when its exact cosine is `w`.
    fn pi_multiple_of_cos(&mut self, w: &Ex) -> Option<BigRational> {
        let wf = w.to_f64();
        if !wf.is_finite() {
            return None;
        }
        let a = wf.clamp(-1.0, 1.0).acos() / std::f64::consts::PI;
        for den in 1..=720i64 {
            let num = (a * den as f64).round() as i64;
            if ((num as f64) / (den as f64) - a).abs() > 1e-9 {
                continue;
            }
            let k = BigRational::new(num.into(), den.into());
            let ang = AngleVal {
                terms: Default::default(),
                pi: k.clone(),
            };
            let Ok((c, _)) = self.trig(&ang) else {
                continue;
            };
            if matches!((c - w.clone()).zero_status(), Some(true)) {
                return Some(k);
            }
        }
        None
    }

    /// An angle `φ = Σ kᵢ θᵢ/dᵢ + a π` of the statement's angle bases `θᵢ/dᵢ` with
    /// `cos φ = w` exactly, when there is one. Each `|kᵢ|` is the total degree of `w` in the
    /// cosine and sine of `θᵢ/dᵢ` (the degree of `cos(kβ + a)` in `cos β`, `sin β` is `|k|`),
    /// `cos a` is `w` at `β = 0`, and the signs of the `kᵢ` and of `a` are tried in turn; the
    /// candidate is accepted only when its exact cosine is `w`.
    fn angle_of_cos(&mut self, w: &Ex) -> Option<AngleVal> {
        use crate::exact::ctx::GenKind;
        let num = w.num()?;
        w.den()?.as_constant()?;
        // (angle, den) → (cos var, sin var, degree)
        let mut groups: Vec<(String, u32, Vec<Var>, u32)> = Vec::new();
        for v in num.vars() {
            let g = self.ctx.gen(v)?;
            let (angle, den) = match &g.kind {
                GenKind::Cos { angle, den } | GenKind::Sin { angle, den, .. } => {
                    (angle.clone(), *den)
                }
                GenKind::NumRadical | GenKind::Cyclo { .. } => continue,
                _ => return None,
            };
            match groups
                .iter_mut()
                .find(|(a, d, ..)| *a == angle && *d == den)
            {
                Some(gr) => gr.2.push(v),
                None => groups.push((angle, den, vec![v], 0)),
            }
        }
        if groups.len() > 4 {
            return None;
        }
        for gr in &mut groups {
            gr.3 = num
                .terms()
                .map(|t| gr.2.iter().map(|v| t.exp(*v)).sum::<u32>())
                .max()
                .unwrap_or(0);
        }
        // cos a: w where every base is 0 (cos = 1, sin = 0).
        let at_zero = {
            let ctx = self.ctx.clone();
            let image = |v: Var| -> Option<Poly> {
                match ctx.gen(v).map(|g| g.kind) {
                    Some(GenKind::Cos { .. }) if groups.iter().any(|g| g.2.contains(&v)) => {
                        Some(Poly::one())
                    }
                    Some(GenKind::Sin { .. }) if groups.iter().any(|g| g.2.contains(&v)) => {
                        Some(Poly::zero())
                    }
                    _ => None,
                }
            };
            w.substitute(&image)
        };
        if at_zero.err().is_some() || !at_zero.is_numeric() {
            return None;
        }
        let a = self.pi_multiple_of_cos(&at_zero)?;
        let mut consts = vec![a.clone()];
        if !a.is_zero() && !a.is_one() {
            consts.push(-a);
        }
        let free_signs = groups.len().saturating_sub(1);
        for mask in 0..(1u32 << free_signs) {
            for c in &consts {
                let mut terms: std::collections::BTreeMap<String, BigRational> = Default::default();
                for (i, (angle, den, _, k)) in groups.iter().enumerate() {
                    let neg = i > 0 && mask & (1 << (i - 1)) != 0;
                    let k = BigRational::new(BigInt::from(*k), BigInt::from(*den));
                    let e = terms.entry(angle.clone()).or_insert_with(BigRational::zero);
                    *e += if neg { -k } else { k };
                }
                terms.retain(|_, c| !c.is_zero());
                let phi = AngleVal {
                    terms,
                    pi: c.clone(),
                };
                let Ok((cos, _)) = self.trig(&phi) else {
                    continue;
                };
                if matches!((cos - w.clone()).zero_status(), Some(true)) {
                    return Some(phi);
                }
            }
        }
        None
    }

    /// The interval `[L, H]` (multiples of π) that the ranges in force give the angle `φ`, or
    /// the first angle of `φ` that has no range.
    fn enclosure(&self, phi: &AngleVal) -> Enclosure {
        let (mut lo, mut hi) = (phi.pi.clone(), phi.pi.clone());
        for (name, c) in &phi.terms {
            let (a, b) = self.ranges.get(name).ok_or_else(|| NoRange {
                angle: name.clone(),
            })?;
            let (x, y) = (a * c, b * c);
            if x <= y {
                lo += x;
                hi += y;
            } else {
                lo += y;
                hi += x;
            }
        }
        Ok((lo, hi))
    }

    /// The relative angle `φ` of `q0* q1` (`cos φ = q0 · q1`) with the interval the ranges in
    /// force give it.
    fn relative_angle(&mut self, r: &Quat<Ex>) -> Option<(AngleVal, Enclosure)> {
        let phi = self.angle_of_cos(&r.w)?;
        let enc = self.enclosure(&phi);
        Some((phi, enc))
    }

    /// The end `slerp_shortest` interpolates to when the ranges in force decide the sign of
    /// `q0 · q1 = cos φ`: `q1` where `φ` stays within a quarter turn of a multiple of 360°,
    /// `-q1` where it stays strictly between 90° and 270° of one.
    pub(super) fn shortest_end_by_range(
        &mut self,
        q0: &Quat<Ex>,
        q1: &Quat<Ex>,
    ) -> Option<Quat<Ex>> {
        let r = q0.conj() * q1.clone();
        let (_, Ok((lo, hi))) = self.relative_angle(&r)? else {
            return None;
        };
        let half = BigRational::new(1.into(), 2.into());
        let two = BigRational::from_integer(2.into());
        // The multiple 2n of π nearest to the interval's middle.
        let mid = (&lo + &hi) / &two;
        let n = (&mid / &two).round();
        let centre = &n * &two;
        if lo >= &centre - &half && hi <= &centre + &half {
            return Some(q1.clone());
        }
        let centre = if mid >= centre {
            &centre + BigRational::one()
        } else {
            &centre - BigRational::one()
        };
        if lo > &centre - &half && hi < &centre + &half {
            return Some(-q1.clone());
        }
        None
    }

    /// `q0 r^t`, `r = q0* q1`, for ends whose relative rotation is symbolic, at a rational `t`
    /// that is not dyadic. Shoemake's `r^t = (sin(tΩ)/sin Ω r_v, cos tΩ)` with `Ω ∈ [0°, 180°]`,
    /// `cos Ω = r_w`. The scalar part is written `cos φ` for an angle `φ` of the statement
    /// ([`ExactDomain::angle_of_cos`]); the ranges in force put `φ` in `[L, H]`, and when
    /// that lies in `[2nπ - π, 2nπ + π]`, `Ω = |ψ|` with `ψ = φ - 2nπ` (the ranges hold modulo
    /// the period of the statement's bases, where `ψ` changes by multiples of 2π). With
    /// `t = p/q` and `x = ψ/q`, `sin(tψ)/sin ψ = U_{p-1}(cos x)/U_{q-1}(cos x)`, whose
    /// denominator `sin(qx)/sin x` is positive for `|x| < π/q`: when `[L, H]` stays strictly
    /// inside, no side condition is needed; otherwise the ends are antipodal where it
    /// vanishes, and that is the side condition.
    fn slerp_symbolic(
        &mut self,
        q0: &Quat<Ex>,
        r: &Quat<Ex>,
        t: &Q,
        fname: &str,
    ) -> Result<Quat<Ex>, DomainError> {
        let Some((phi, enc)) = self.relative_angle(r) else {
            return Err(DomainError::Argument(format!(
                "exact {fname} at t = {} between these ends needs the angle Ω ∈ [0°, 180°] of q0* q1 (cos Ω = q0 · q1 = {}), which is not an exact angle: where the ends are symbolic, t Ω depends on the range of their angles (for slerp(1, axis_angle(u, θ), t), on whether θ lies in [-360°, 360°]); use a dyadic t = k/2^m, which needs no angle, or numeric ends",
                t,
                r.w.display()
            )));
        };
        let (psi, strictly_inside) = arc_angle(
            &phi,
            enc,
            &format!("exact {fname} at t = {t} between these ends needs the angle"),
            "Ω",
            ", or use a dyadic t = k/2^m, which needs no angle",
        )?;
        let tb = t.to_big();
        let (Some(p), Some(q)) = (tb.numer().to_i64(), tb.denom().to_i64()) else {
            return Err(DomainError::Argument(format!(
                "exact {fname} at t = {t}: the parameter's numerator and denominator are too large"
            )));
        };
        if p.unsigned_abs() > 4096 || q > 4096 {
            return Err(DomainError::Argument(format!(
                "exact {fname} at t = {t} between symbolic ends takes a numerator and denominator of t up to 4096"
            )));
        }
        let x = psi.scale(&BigRational::new(1.into(), q.into()));
        let (cx, _) = self.trig(&x)?;
        let (ctx_, _) = self.trig(&psi.scale(&tb))?;
        let num = if p < 0 {
            -chebyshev_u(&cx, -p - 1)
        } else {
            chebyshev_u(&cx, p - 1)
        };
        let den = chebyshev_u(&cx, q - 1);
        let k = if strictly_inside {
            num.div_nonzero(den)
        } else {
            num.div(den)
        };
        if let Some(e) = k.err() {
            return Err(e.clone().into());
        }
        let turn = Quat::new(
            r.x.clone() * k.clone(),
            r.y.clone() * k.clone(),
            r.z.clone() * k,
            ctx_,
        );
        Ok(q0.clone() * turn)
    }
}

impl ExactDomain {
    /// `q0 r^t`, `r = q0* q1`, at a declared scalar `t`: with `r = (sin ψ n, cos ψ)` and
    /// `ψ ∈ [0°, 180°]` an angle of the statement (a rational number of degrees between
    /// numeric ends, `|φ - n·360°|` under ranges between symbolic ones, as at a rational `t`),
    /// `r^t = (sin(tψ)/sin ψ r_v, cos(tψ))`, where `tψ` is a combination of the angles `t·θ`
    /// and `t·π`. The division by `sin ψ` is exact where `sin ψ` is a nonzero number, and
    /// otherwise records `sin ψ ≠ 0` (equal or antipodal ends) as a side condition.
    pub(super) fn slerp_at_symbol(
        &mut self,
        q0: &Quat<Ex>,
        q1: &Quat<Ex>,
        t: &Ex,
        fname: &str,
    ) -> Result<Quat<Ex>, DomainError> {
        use crate::exact::ctx::GenKind;
        let name = t
            .num()
            .filter(|_| {
                t.den()
                    .is_some_and(|d| d.as_constant().is_some_and(|c| c.is_one()))
            })
            .and_then(|n| {
                let vars = n.vars();
                let [v] = vars[..] else { return None };
                (n == &Poly::var(v)).then_some(v)
            })
            .filter(|v| {
                // A declared scalar: free, and not a component under a unit constraint.
                !self
                    .ctx
                    .gens()
                    .iter()
                    .any(|g| matches!(&g.kind, GenKind::Unit { others } if others.contains(v)))
            })
            .and_then(|v| self.ctx.gen(v))
            .filter(|g| g.kind == GenKind::Free)
            .map(|g| g.name);
        let Some(tname) = name else {
            return Err(DomainError::Argument(format!(
                "exact {fname} at a symbolic parameter needs a declared scalar t on its own (slerp(q0, q1, t)), not {}",
                t.display()
            )));
        };
        let r = q0.conj() * q1.clone();
        let numeric = [&r.x, &r.y, &r.z, &r.w].iter().all(|c| c.is_numeric());
        let psi = if numeric {
            let w = r.w.clone();
            if matches!((w.clone() - Ex::one()).zero_status(), Some(true)) {
                // Equal ends.
                return Ok(q0.clone());
            }
            match self.pi_multiple_of_cos(&w) {
                Some(a) => AngleVal {
                    terms: Default::default(),
                    pi: a,
                },
                None => {
                    return Err(DomainError::Argument(format!(
                        "exact {fname} at the symbolic parameter {tname} needs the arc angle ψ = arccos(q0 · q1) as an angle of the statement, and q0 · q1 = {} is not the cosine of a rational number of degrees (with a denominator up to 720)",
                        w.display()
                    )))
                }
            }
        } else {
            let Some((phi, enc)) = self.relative_angle(&r) else {
                return Err(DomainError::Argument(format!(
                    "exact {fname} at the symbolic parameter {tname} needs the arc angle ψ = arccos(q0 · q1) as an angle of the statement, and q0 · q1 = {} is not the cosine of a combination of the statement's angles (t ψ is then not an angle quatlab can write)",
                    r.w.display()
                )));
            };
            arc_angle(
                &phi,
                enc,
                &format!("exact {fname} at the symbolic parameter {tname} needs the arc angle"),
                "ψ",
                "",
            )?
            .0
        };
        let (_, s) = self.trig(&psi)?;
        // t ψ: each angle θ of ψ becomes t·θ, π becomes t·π.
        let mut terms = std::collections::BTreeMap::new();
        for (n, c) in &psi.terms {
            if split_scaled_angle(n).is_some() {
                return Err(DomainError::Argument(format!(
                    "exact {fname} at the symbolic parameter {tname} between ends that already depend on a scaled angle is not supported"
                )));
            }
            terms.insert(scaled_angle_name(&tname, n), c.clone());
        }
        if !psi.pi.is_zero() {
            terms.insert(scaled_angle_name(&tname, PI_NAME), psi.pi.clone());
        }
        let tpsi = AngleVal {
            terms,
            pi: BigRational::zero(),
        };
        for (n, c) in &tpsi.terms {
            let d = self.dens.get(n).copied().unwrap_or(1);
            if !(c * BigRational::from_integer(BigInt::from(d))).is_integer() {
                return Err(DomainError::Argument(format!(
                    "exact {fname} at the symbolic parameter {tname} turns by {tname} ψ with ψ = {}, but the statement writes no angle {n} with the denominator that needs (its base is {n}/{d}): write the ends with their angles (axis_angle(u, …)) or the turn itself (such as axis_angle(u, {tname} 120°))",
                    angle_text(&psi)
                )));
            }
        }
        let (ct, st) = self.trig(&tpsi)?;
        let k = match s.zero_status() {
            Some(false) => st.div_nonzero(s),
            Some(true) => return Err(GeomError::SlerpAntipodal.into()),
            None => st.div(s),
        };
        if let Some(e) = k.err() {
            return Err(e.clone().into());
        }
        let turn = Quat::new(
            r.x.clone() * k.clone(),
            r.y.clone() * k.clone(),
            r.z.clone() * k,
            ct,
        );
        Ok(q0.clone() * turn)
    }
}
