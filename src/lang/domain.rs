//! The two evaluation domains: exact (generators of a context) and `f64` (values at a point).

use super::eval::{AngleVal, DiffMode, DiffVar, Domain, DomainError, Value};
use crate::exact::coeff::Q;
use crate::exact::ctx::{scaled_angle_name, split_scaled_angle, Ctx, ExactError, PI_NAME};
use crate::exact::ex::Ex;
use crate::exact::point::Point;
use crate::exact::poly::{Poly, Var};
use crate::exact::trig;
use crate::geom::{self, GeomError, Mat, Quat};
use crate::order::Facts;
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::HashMap;
use std::rc::Rc;

/// Exact evaluation in a context.
pub struct ExactDomain {
    /// The context that generators live in.
    pub ctx: Rc<Ctx>,
    /// The base denominator of each angle: `cos(θ/d)` and `sin(θ/d)` are its generators.
    pub dens: HashMap<String, u32>,
    /// The order assumptions in force, as known non-negative values of `ctx`: they decide the
    /// end of `slerp_shortest` and the branch of the robust extraction on symbolic values.
    pub order: Option<Rc<Facts>>,
    /// The angle ranges in force, `lo ≤ θ ≤ hi` with the bounds as multiples of π: they fix
    /// the arc angle of `slerp` between ends with a symbolic relative angle.
    pub ranges: HashMap<String, (BigRational, BigRational)>,
}

impl ExactDomain {
    /// A domain over `ctx`.
    pub fn new(ctx: Rc<Ctx>, dens: HashMap<String, u32>) -> Self {
        ExactDomain {
            ctx,
            dens,
            order: None,
            ranges: HashMap::new(),
        }
    }

    /// Whether the order assumptions prove `x ≥ 0` (`x > 0` when `strict`).
    fn order_proves(&self, x: &Ex, strict: bool) -> bool {
        self.order.as_ref().is_some_and(|f| {
            !f.hyps.is_empty() && f.proves(&self.ctx, x, strict, crate::order::BRANCH_DEGREE)
        })
    }

    /// The end `slerp_shortest` interpolates to when the order assumptions decide the sign of
    /// `q0 · q1`: `q1` where `q0 · q1 ≥ 0`, `-q1` where `q0 · q1 < 0`.
    fn shortest_end_by_order(&self, q0: &Quat<Ex>, q1: &Quat<Ex>) -> Option<Quat<Ex>> {
        let dot = q0.dot(q1);
        if self.order_proves(&dot, false) {
            Some(q1.clone())
        } else if self.order_proves(&-dot, true) {
            Some(-q1.clone())
        } else {
            None
        }
    }

    /// Whether the order assumptions show that the robust extraction never takes branch `k`:
    /// another selector is provably larger, or provably at least as large and earlier in
    /// `W, X, Y, Z` (the order that breaks ties).
    fn branch_excluded(&self, branches: &[geom::Branch<Ex>], k: usize) -> bool {
        let Some(bk) = branches.get(k) else {
            return false;
        };
        branches.iter().enumerate().any(|(j, bj)| {
            j != k && {
                let d = bj.selector.clone() - bk.selector.clone();
                (j < k && self.order_proves(&d, false)) || self.order_proves(&d, true)
            }
        })
    }
}

fn cmul(a: (Ex, Ex), b: (Ex, Ex)) -> (Ex, Ex) {
    let re = a.0.clone() * b.0.clone() - a.1.clone() * b.1.clone();
    let im = a.0 * b.1 + a.1 * b.0;
    (re, im)
}

/// Why π and degrees cannot be used as plain numbers in exact arithmetic.
const ANGLE_AS_NUMBER: &str =
    "π and degrees are not evaluated as plain numbers at rational sample points";

/// The cosine and sine of an angle's base `θ/d`.
type BaseOf<'a> = dyn FnMut(&str, u32) -> Result<(Ex, Ex), DomainError> + 'a;

/// `(cos, sin)` of an angle `Σ cᵢ θᵢ + r π` exactly: each declared angle through its base
/// `θ/d` (`base(θ, d)` gives the base's cosine and sine), `cos(kθ/d) + i sin(kθ/d) = (c + i s)^k`,
/// and the constant part through the exact special values in `ctx`.
fn trig_of(
    a: &AngleVal,
    dens: &HashMap<String, u32>,
    ctx: &Rc<Ctx>,
    base: &mut BaseOf<'_>,
) -> Result<(Ex, Ex), DomainError> {
    let mut z = (Ex::one(), Ex::zero());
    for (name, c) in &a.terms {
        let d = dens.get(name).copied().unwrap_or(1);
        if d > 64 {
            return Err(DomainError::Angle(format!(
                "the angle {name} appears with denominators whose least common multiple is {d}; at most 64 is supported in one statement"
            )));
        }
        let k = c * BigRational::from_integer(BigInt::from(d));
        if !k.is_integer() {
            return Err(DomainError::Angle(format!(
                "the angle {name} is used with a denominator that the statement's scan did not see (its base is {name}/{d}); write that angle out in the statement"
            )));
        }
        let k = k
            .to_integer()
            .to_i64()
            .ok_or_else(|| DomainError::Angle("an angle multiple is too large".into()))?;
        if k.unsigned_abs() > 64 {
            return Err(DomainError::Angle(
                "an angle multiple above 64 is not supported".into(),
            ));
        }
        let (cb, sb) = base(name, d)?;
        let b = (cb, if k < 0 { -sb } else { sb });
        for _ in 0..k.unsigned_abs() {
            z = cmul(z, b.clone());
        }
    }
    if !a.pi.is_zero() {
        let deg = trig::pi_multiple_to_degrees(&a.pi);
        let (c, s) = trig::cos_sin_degrees(ctx, &deg)?;
        z = cmul(z, (Ex::poly(ctx, c), Ex::poly(ctx, s)));
    }
    Ok(z)
}

impl ExactDomain {
    /// `q0 (q0* q1)^t` for numeric unit ends whose relative rotation `q0* q1 = (sin(Ω/2) û,
    /// cos(Ω/2))` has an angle that is a rational multiple of π, at any rational `t`: the
    /// result is `q0 (sin(tΩ/2) û, cos(tΩ/2))`. The angle is guessed from the cosine in `f64`
    /// (a rational multiple of π with a small denominator) and accepted only when its exact
    /// cosine equals the exact scalar part.
    fn slerp_exact_angle(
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
    let (lo, hi) = enc.map_err(|name| {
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
type Enclosure = Result<(BigRational, BigRational), String>;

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
            let (a, b) = self.ranges.get(name).ok_or_else(|| name.clone())?;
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
    fn shortest_end_by_range(&mut self, q0: &Quat<Ex>, q1: &Quat<Ex>) -> Option<Quat<Ex>> {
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
    fn slerp_at_symbol(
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

impl Domain for ExactDomain {
    type S = Ex;

    fn diff_mode(&self) -> DiffMode {
        DiffMode::Exact
    }

    fn diff(&mut self, x: &Ex, var: &DiffVar) -> Result<Ex, DomainError> {
        let wrt = if var.angle {
            crate::exact::diff::Wrt::Angle(&var.name)
        } else {
            crate::exact::diff::Wrt::Symbol(&var.name)
        };
        let d = crate::exact::diff::derivative(x, wrt);
        match d.err() {
            Some(e) => Err(e.clone().into()),
            None => Ok(d),
        }
    }

    fn subst_var(&mut self, x: &Ex, var: &DiffVar, img: &Value<Ex>) -> Result<Ex, DomainError> {
        use crate::exact::ctx::GenKind;
        let as_poly = |e: &Ex| -> Result<crate::exact::poly::Poly, DomainError> {
            if let Some(m) = e.err() {
                return Err(m.clone().into());
            }
            let (Some(n), Some(d)) = (e.num(), e.den()) else {
                return Err(DomainError::Argument("no value".into()));
            };
            match d.as_constant().and_then(|c| c.inv()) {
                Some(ic) => Ok(n.scale(&ic)),
                None => Err(DomainError::Argument(format!(
                    "the value substituted for {} after differentiating is not a polynomial",
                    var.name
                ))),
            }
        };
        let mut images = HashMap::new();
        for (i, g) in self.ctx.gens().iter().enumerate() {
            let v = i as crate::exact::poly::Var;
            // The angle t·θ depends on t and on θ: its cosine and sine at t = r are those of
            // r θ, at θ = A those of t A.
            let scaled = match &g.kind {
                GenKind::Cos { angle, den } | GenKind::Sin { angle, den, .. } => {
                    split_scaled_angle(angle)
                        .filter(|(t, th)| {
                            (!var.angle && *t == var.name) || (var.angle && *th == var.name)
                        })
                        .map(|(t, th)| (t.to_string(), th.to_string(), *den))
                }
                _ => None,
            };
            if let Some((t, th, den)) = scaled {
                let inv = BigRational::new(1.into(), BigInt::from(den));
                let part = match img {
                    Value::Scalar(x) if !var.angle => match x.as_rational() {
                        Some(r) => {
                            let k = r.to_big() * &inv;
                            if th == PI_NAME {
                                AngleVal {
                                    terms: Default::default(),
                                    pi: k,
                                }
                            } else {
                                AngleVal {
                                    terms: [(th.clone(), k)].into_iter().collect(),
                                    pi: BigRational::zero(),
                                }
                            }
                        }
                        None => {
                            return Err(DomainError::Argument(format!(
                                "{} is replaced by {} after differentiating, but the angle {t} {th} needs a rational value of {t}",
                                var.name,
                                x.display()
                            )))
                        }
                    },
                    Value::Angle(a) if var.angle => {
                        let mut terms = std::collections::BTreeMap::new();
                        for (n, c) in &a.terms {
                            terms.insert(scaled_angle_name(&t, n), c * &inv);
                        }
                        if !a.pi.is_zero() {
                            terms.insert(scaled_angle_name(&t, PI_NAME), &a.pi * &inv);
                        }
                        AngleVal {
                            terms,
                            pi: BigRational::zero(),
                        }
                    }
                    _ => {
                        return Err(DomainError::Argument(format!(
                            "{} is replaced by a value of another kind; it cannot be substituted after differentiating",
                            var.name
                        )))
                    }
                };
                let (c, sn) = self.trig(&part)?;
                let image = if matches!(g.kind, GenKind::Cos { .. }) {
                    as_poly(&c)?
                } else {
                    as_poly(&sn)?
                };
                images.insert(v, image);
                continue;
            }
            let image = match (&g.kind, img) {
                (GenKind::Free, Value::Scalar(s)) if !var.angle && g.name == var.name => {
                    as_poly(s)?
                }
                (GenKind::Cos { angle, den }, Value::Angle(a)) if var.angle && *angle == var.name => {
                    let part = a.scale(&BigRational::new(1.into(), BigInt::from(*den)));
                    as_poly(&self.trig(&part)?.0)?
                }
                (GenKind::Sin { angle, den, .. }, Value::Angle(a))
                    if var.angle && *angle == var.name =>
                {
                    let part = a.scale(&BigRational::new(1.into(), BigInt::from(*den)));
                    as_poly(&self.trig(&part)?.1)?
                }
                (GenKind::AngleValue { angle }, Value::Angle(a)) if var.angle && *angle == var.name => {
                    as_poly(&self.angle_scalar(a)?)?
                }
                (GenKind::Free | GenKind::Cos { .. } | GenKind::Sin { .. } | GenKind::AngleValue { .. }, _)
                    if g.name == var.name
                        || matches!(&g.kind, GenKind::Cos { angle, .. } | GenKind::Sin { angle, .. } | GenKind::AngleValue { angle } if *angle == var.name) =>
                {
                    return Err(DomainError::Argument(format!(
                        "{} is replaced by a value of another kind; it cannot be substituted after differentiating",
                        var.name
                    )))
                }
                _ => continue,
            };
            images.insert(v, image);
        }
        let out = x.substitute(&|v| images.get(&v).cloned());
        match out.err() {
            Some(e) => Err(e.clone().into()),
            None => Ok(out),
        }
    }

    fn rank(&mut self, m: &Mat<Ex>) -> Result<Ex, DomainError> {
        use crate::exact::ex::ZeroDecision;
        let (rows, cols) = m.shape();
        let mut a: Vec<Vec<Ex>> = m.row_slices().map(<[Ex]>::to_vec).collect();
        let mut rank = 0usize;
        let mut conds: Vec<crate::exact::poly::Poly> = Vec::new();
        for col in 0..cols {
            let mut pivot = None;
            for (r, row) in a.iter().enumerate().skip(rank) {
                match row[col].zero_decision() {
                    Ok(ZeroDecision::Zero) => {}
                    Ok(ZeroDecision::NonZero) => {
                        pivot = Some(r);
                        break;
                    }
                    Ok(ZeroDecision::SignDependent { .. }) => {
                        return Err(DomainError::Argument(
                            "the rank depends on the sign of a square root".into(),
                        ))
                    }
                    Err(e) => return Err(e.into()),
                }
            }
            let Some(p) = pivot else { continue };
            a.swap(rank, p);
            let pv = a[rank][col].clone();
            if !pv.is_numeric() {
                if let Some(n) = pv.num() {
                    if !conds.contains(n) {
                        conds.push(n.clone());
                    }
                }
                for c in pv.conds() {
                    if !conds.contains(c) {
                        conds.push(c.clone());
                    }
                }
            }
            let prow = a[rank].clone();
            for row in a.iter_mut().take(rows).skip(rank + 1) {
                let f = row[col].clone().div(pv.clone());
                for (x, p) in row.iter_mut().zip(&prow).skip(col) {
                    *x = x.clone() - f.clone() * p.clone();
                }
            }
            rank += 1;
        }
        // The rank is `rank` exactly where some `rank`-minor is nonzero, that is where the sum
        // of the squares of the minors is; a single nonzero minor is the condition itself, and
        // a nonzero numeric minor means the rank holds everywhere. Large matrices keep the
        // pivots as the (sufficient) condition.
        let mc = minor_condition(m, rank);
        if let Some(minor_cond) = mc {
            conds = minor_cond;
        }
        for x in m.entries() {
            for c in x.conds() {
                if !conds.contains(c) {
                    conds.push(c.clone());
                }
            }
        }
        let r = Ex::poly(&self.ctx, crate::exact::poly::Poly::int(rank as i64));
        Ok(r.with_conds(&conds))
    }

    fn component(&mut self, name: &str, group: &[String]) -> Result<Ex, DomainError> {
        for g in group {
            self.ctx.free(g)?;
        }
        let v = self.ctx.free(name)?;
        Ok(Ex::gen(&self.ctx, v))
    }

    fn trig(&mut self, a: &AngleVal) -> Result<(Ex, Ex), DomainError> {
        let ctx = self.ctx.clone();
        trig_of(a, &self.dens, &ctx, &mut |name, d| {
            let (cv, sv) = ctx.angle_base(name, d)?;
            Ok((Ex::gen(&ctx, cv), Ex::gen(&ctx, sv)))
        })
    }

    fn angle_scalar(&mut self, a: &AngleVal) -> Result<Ex, DomainError> {
        // In radians: each angle θ is a real number independent of its cosine and sine, π is
        // the π generator (transcendental, so an indeterminate for zero tests), and the angle
        // `t·θ` is the product of the two.
        let mut acc = Ex::zero();
        if !a.pi.is_zero() {
            let v = self.ctx.angle_value(PI_NAME)?;
            acc = acc + Ex::rational(Q::from_big(a.pi.clone())) * Ex::gen(&self.ctx, v);
        }
        for (name, c) in &a.terms {
            let x = match split_scaled_angle(name) {
                Some((t, theta)) => {
                    let tv = self.ctx.free(t)?;
                    let av = self.ctx.angle_value(theta)?;
                    Ex::gen(&self.ctx, tv) * Ex::gen(&self.ctx, av)
                }
                None => Ex::gen(&self.ctx, self.ctx.angle_value(name)?),
            };
            acc = acc + Ex::rational(Q::from_big(c.clone())) * x;
        }
        Ok(acc)
    }

    fn failure(&self, x: &Ex) -> Option<ExactError> {
        x.err().cloned()
    }

    fn slerp(
        &mut self,
        q0: &Quat<Ex>,
        q1: &Quat<Ex>,
        t: &Ex,
        shortest: bool,
    ) -> Result<Quat<Ex>, DomainError> {
        use crate::exact::ex::ZeroDecision;
        let fname = if shortest { "slerp_shortest" } else { "slerp" };
        // Between symbolic ends the order assumptions may decide the sign of q0 · q1, and so
        // the end: slerp_shortest is then slerp to that end.
        if shortest && q0.dot(q1).compare(&Ex::zero()).is_none() {
            if let Some(end) = self.shortest_end_by_order(q0, q1) {
                return self.slerp(q0, &end, t, false);
            }
            if let Some(end) = self.shortest_end_by_range(q0, q1) {
                return self.slerp(q0, &end, t, false);
            }
        }
        for (name, q) in [("first", q0), ("second", q1)] {
            let n2 = q.norm2();
            if let Some(e) = n2.err() {
                return Err(e.clone().into());
            }
            if !matches!(
                (n2.clone() - Ex::one()).zero_decision(),
                Ok(ZeroDecision::Zero)
            ) {
                return Err(DomainError::Argument(format!(
                    "{fname} interpolates unit quaternions, but the {name} end has |q|² = {}",
                    n2.display()
                )));
            }
        }
        if !t.is_numeric() {
            let end = if shortest {
                match q0.dot(q1).compare(&Ex::zero()) {
                    Some(std::cmp::Ordering::Less) => -q1.clone(),
                    Some(_) => q1.clone(),
                    None => {
                        return Err(DomainError::Argument(format!(
                            "the sign of q0 · q1 = {} is not decided, so slerp_shortest cannot choose between q1 and -q1 (state it as an order assumption, `assume q0 · q1 ≥ 0` or `< 0`, or as ranges of the angles, or use slerp for the arc from q0 to q1 itself)",
                            q0.dot(q1).display()
                        )))
                    }
                }
            } else {
                q1.clone()
            };
            return self.slerp_at_symbol(q0, &end, t, fname);
        }
        let interior = !matches!(t.zero_status(), Some(true))
            && !matches!((t.clone() - Ex::one()).zero_status(), Some(true));
        if shortest {
            if q0.dot(q1).compare(&Ex::zero()).is_none() {
                return Err(DomainError::Argument(format!(
                    "the sign of q0 · q1 = {} is not decided, so slerp_shortest cannot choose between q1 and -q1 (state it as an order assumption, `assume q0 · q1 ≥ 0` or `< 0`, or as ranges of the angles, or use slerp for the arc from q0 to q1 itself)",
                    q0.dot(q1).display()
                )));
            }
        } else if interior {
            // Antipodal ends have no arc between them. Where q0 + q1 vanishes only on part of
            // the assumption set, the division by |q0 + q1| in the halving records the side
            // condition |q0 + q1| ≠ 0 instead.
            match (q0 + q1).norm2().zero_decision() {
                Ok(ZeroDecision::Zero) => return Err(GeomError::SlerpAntipodal.into()),
                Ok(ZeroDecision::SignDependent { .. }) => {
                    return Err(DomainError::Argument(
                        "slerp is not defined between antipodal ends q1 = -q0, and these ends are antipodal for some choices of the unknown signs ±".into(),
                    ))
                }
                Ok(ZeroDecision::NonZero) => {}
                Err(e) => return Err(e.into()),
            }
        }
        // At a t of more than one halving (1/4, 3/8), repeated halving takes square roots:
        // of symbolic values whose signs only the ranges know, or of numbers that need a
        // larger field than the statement's (the halves of 15° beside 20°). Where the arc's
        // angle is an angle of the statement, t times that angle gives the value with no
        // square root at all, so that is tried first.
        let several_halvings = t
            .as_rational()
            .is_some_and(|r| r.denom() > num_bigint::BigInt::from(2));
        // An attempt that fails for want of a larger field passes the request on to what the
        // halving gives (`ExactError::NeedsField`), so the statement is checked again in it.
        let mut asked = None;
        if interior && several_halvings {
            let end =
                if shortest && q0.dot(q1).compare(&Ex::zero()) == Some(std::cmp::Ordering::Less) {
                    -q1.clone()
                } else {
                    q1.clone()
                };
            match self.slerp_exact_angle(q0, &end, t, fname) {
                Ok(v) => return Ok(v),
                Err(e) => asked = e.needed_field(),
            }
        }
        let r = if shortest {
            geom::slerp_shortest(q0, q1, t)
        } else {
            geom::slerp(q0, q1, t)
        };
        let out = match r {
            // Not a dyadic t: between numeric ends whose relative angle is an exact angle, the
            // arc is turned by t times that angle.
            Err(GeomError::SlerpParameter { .. }) if interior => {
                let end = if shortest
                    && q0.dot(q1).compare(&Ex::zero()) == Some(std::cmp::Ordering::Less)
                {
                    -q1.clone()
                } else {
                    q1.clone()
                };
                self.slerp_exact_angle(q0, &end, t, fname)
            }
            r => r.map_err(DomainError::Geom),
        };
        let Some(n) = asked else {
            return out;
        };
        let ctx = self.ctx.clone();
        match out {
            Ok(q) => Ok(q.map(|x| x.clone().map_error(|e| ctx.needing_field(e, n)))),
            Err(DomainError::Exact(e)) => Err(DomainError::Exact(ctx.needing_field(e, n))),
            Err(e) => Err(e),
        }
    }

    fn robust(&mut self, m: &Mat<Ex>) -> Result<Value<Ex>, GeomError> {
        match geom::quat_from_matrix_robust(m) {
            Ok(q) => Ok(Value::Quat(q)),
            Err(GeomError::BranchUndecided) => {
                let branches = geom::robust_branches(m)?;
                // A branch whose selector 4 q_c² is identically zero is never the largest (the
                // four selectors add up to 4), so it is not part of the case split; nor is one
                // that the order assumptions show is never taken.
                let live = |b: &geom::Branch<Ex>| {
                    !matches!(
                        b.selector.zero_decision(),
                        Ok(crate::exact::ex::ZeroDecision::Zero)
                    )
                };
                let mut left: Vec<geom::Branch<Ex>> = branches.into_iter().filter(live).collect();
                let taken: Vec<bool> = (0..left.len())
                    .map(|k| !self.branch_excluded(&left, k))
                    .collect();
                // Assumptions that exclude every branch contradict each other; that is
                // reported where it is detected, and the case split stays.
                if taken.iter().any(|t| *t) {
                    left = left
                        .into_iter()
                        .zip(taken)
                        .filter(|(_, t)| *t)
                        .map(|(b, _)| b)
                        .collect();
                }
                if left.len() == 1 {
                    if let Some(b) = left.pop() {
                        return Ok(Value::Quat(b.q));
                    }
                }
                Ok(Value::Branches(
                    left.into_iter()
                        .map(|b| {
                            (
                                format!(
                                    "the branch where q_{}² is largest",
                                    format!("{:?}", b.largest).to_lowercase()
                                ),
                                Value::Quat(b.q),
                            )
                        })
                        .collect(),
                ))
            }
            Err(e) => Err(e),
        }
    }
}

/// The index sets of size `k` of `0..n`, in order.
fn subsets(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    fn go(start: usize, n: usize, k: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == k {
            out.push(cur.clone());
            return;
        }
        for i in start..n {
            cur.push(i);
            go(i + 1, n, k, cur, out);
            cur.pop();
        }
    }
    go(0, n, k, &mut cur, &mut out);
    out
}

/// The determinant of the submatrix of `m` on `rows` × `cols` (0-based), by [`Mat::det`].
fn minor(m: &Mat<Ex>, rows: &[usize], cols: &[usize]) -> Option<Ex> {
    let sub: Vec<Vec<Ex>> = rows
        .iter()
        .map(|&r| {
            cols.iter()
                .map(|&c| m.get(r + 1, c + 1).cloned().unwrap_or_else(Ex::zero))
                .collect()
        })
        .collect();
    Mat::from_rows(sub).and_then(|s| s.det()).ok()
}

/// The exact condition under which a matrix of generic rank `rank` has that rank (`None` when
/// there are too many minors to list, or a minor cannot be computed).
fn minor_condition(m: &Mat<Ex>, rank: usize) -> Option<Vec<crate::exact::poly::Poly>> {
    use crate::exact::ex::ZeroDecision;
    if rank == 0 {
        return Some(Vec::new());
    }
    let (rows, cols) = m.shape();
    let rs = subsets(rows, rank);
    let cs = subsets(cols, rank);
    if rank > 4 || rs.len() * cs.len() > 400 {
        return None;
    }
    let mut nonzero = Vec::new();
    for r in &rs {
        for c in &cs {
            let d = minor(m, r, c)?;
            match d.zero_decision() {
                Ok(ZeroDecision::Zero) => {}
                Ok(ZeroDecision::NonZero) => {
                    if d.is_numeric() {
                        return Some(Vec::new());
                    }
                    nonzero.push(d);
                }
                _ => return None,
            }
        }
    }
    let cond = match nonzero.len() {
        0 => return None,
        1 => nonzero.pop()?,
        _ => nonzero
            .iter()
            .fold(Ex::zero(), |acc, d| acc + d.clone() * d.clone()),
    };
    if cond.is_numeric() {
        return Some(Vec::new());
    }
    Some(cond.num().cloned().into_iter().collect())
}

/// `f64` evaluation at a point.
pub struct F64Domain {
    /// Component values by generator name.
    pub values: HashMap<String, f64>,
    /// Each angle's value in radians, consistent with its exact cosine and sine at the point.
    pub angles: HashMap<(String, u32), f64>,
    /// The base denominator of each angle in the statement being evaluated.
    pub dens: HashMap<String, u32>,
}

impl F64Domain {
    /// The domain at an exact point of `ctx`.
    pub fn at(ctx: &Ctx, pt: &Point) -> F64Domain {
        // The point's images live in its own scratch context when it has one.
        let ctx: &Ctx = pt.ctx.as_deref().unwrap_or(ctx);
        let mut values = HashMap::new();
        for (i, g) in ctx.gens().iter().enumerate() {
            if let Some(p) = pt.images.get(&(i as u32)) {
                let x = ctx.to_f64(p);
                // An angle in radians at a point in degrees is a multiple of π: its value is
                // the angle's, in `angles`.
                if x.is_finite() || !matches!(g.kind, crate::exact::ctx::GenKind::AngleValue { .. })
                {
                    values.insert(g.name.clone(), x);
                }
            }
        }
        F64Domain {
            values,
            angles: pt.angles.clone(),
            dens: HashMap::new(),
        }
    }
}

impl F64Domain {
    /// The value in radians of the angle `name` at the point: a declared angle's from its base,
    /// `t·θ` as the product of `t` and `θ` (so that the central differences of the `f64`
    /// column move it with `t`), π itself.
    fn angle_f64(&self, name: &str) -> f64 {
        if name == PI_NAME {
            return std::f64::consts::PI;
        }
        if let Some((t, th)) = split_scaled_angle(name) {
            let tv = self.values.get(t).copied().unwrap_or(0.0);
            return tv * self.angle_f64(th);
        }
        let d = self.dens.get(name).copied().unwrap_or(1);
        self.angles
            .get(&(name.to_string(), d))
            .copied()
            .or_else(|| {
                self.angles
                    .iter()
                    .find(|((n, _), _)| n == name)
                    .map(|(_, v)| *v)
            })
            .or_else(|| self.values.get(name).copied())
            .unwrap_or(0.0)
    }
}

impl Domain for F64Domain {
    type S = f64;

    fn diff_mode(&self) -> DiffMode {
        DiffMode::Numeric
    }

    fn var_value(&self, var: &DiffVar) -> Option<f64> {
        if var.angle {
            let d = self.dens.get(&var.name).copied().unwrap_or(1);
            self.angles
                .get(&(var.name.clone(), d))
                .or_else(|| self.values.get(&var.name))
                .or_else(|| {
                    self.angles
                        .iter()
                        .find(|((n, _), _)| *n == var.name)
                        .map(|(_, v)| v)
                })
                .copied()
        } else {
            self.values.get(&var.name).copied()
        }
    }

    fn set_var_value(&mut self, var: &DiffVar, v: f64) {
        if var.angle {
            let d = self.dens.get(&var.name).copied().unwrap_or(1);
            for ((a, _), x) in self.angles.iter_mut() {
                if *a == var.name {
                    *x = v;
                }
            }
            self.angles.insert((var.name.clone(), d), v);
        }
        self.values.insert(var.name.clone(), v);
    }

    fn rank(&mut self, m: &Mat<f64>) -> Result<f64, DomainError> {
        let (r, c) = m.shape();
        let a = nalgebra::DMatrix::from_row_slice(r, c, m.entries());
        let scale = m.entries().iter().fold(1.0f64, |acc, x| acc.max(x.abs()));
        Ok(a.rank(1e-9 * scale) as f64)
    }

    fn component(&mut self, name: &str, _group: &[String]) -> Result<f64, DomainError> {
        // A symbol the exact evaluation never created has no value at the point: it does not
        // occur in the exact values, so any value serves; zero is used.
        Ok(self.values.get(name).copied().unwrap_or(0.0))
    }

    fn trig(&mut self, a: &AngleVal) -> Result<(f64, f64), DomainError> {
        let mut v = a.pi.to_f64().unwrap_or(f64::NAN) * std::f64::consts::PI;
        for (name, c) in &a.terms {
            v += c.to_f64().unwrap_or(f64::NAN) * self.angle_f64(name);
        }
        Ok((v.cos(), v.sin()))
    }

    fn angle_scalar(&mut self, a: &AngleVal) -> Result<f64, DomainError> {
        let mut v = a.pi.to_f64().unwrap_or(f64::NAN) * std::f64::consts::PI;
        for (name, c) in &a.terms {
            let x = match split_scaled_angle(name) {
                Some(_) => self.angle_f64(name),
                None => self
                    .values
                    .get(name)
                    .copied()
                    .unwrap_or_else(|| self.angle_f64(name)),
            };
            v += c.to_f64().unwrap_or(f64::NAN) * x;
        }
        Ok(v)
    }

    fn failure(&self, _x: &f64) -> Option<ExactError> {
        None
    }

    fn slerp(
        &mut self,
        q0: &Quat<f64>,
        q1: &Quat<f64>,
        t: &f64,
        shortest: bool,
    ) -> Result<Quat<f64>, DomainError> {
        Ok(if shortest {
            geom::slerp_shortest_f64(q0, q1, *t)
        } else {
            geom::slerp_f64(q0, q1, *t)
        })
    }
}

/// Exact evaluation at one rational point of the assumption set, without normal forms: every
/// free component takes a small rational, each unit-constrained group a rational point of its
/// sphere, each angle base a rational point of the circle. Values are plain numbers (numeric
/// radicals live in a scratch context), so a false claim is refuted without expanding it.
pub struct PointDomain {
    /// The scratch context numeric radicals live in.
    pub ctx: Rc<Ctx>,
    /// The base denominator of each angle.
    pub dens: HashMap<String, u32>,
    /// The component groups under a unit constraint.
    pub units: Vec<Vec<String>>,
    /// Which point.
    pub sample: u64,
    /// The value given to each component (and angle used as a number), by name.
    pub values: HashMap<String, Q>,
    /// The cosine and sine given to each angle base `(angle, den)`.
    pub bases: HashMap<(String, u32), (Q, Q)>,
    /// The names in the order they were given values, for display.
    pub order: Vec<String>,
    /// Whether an angle used as a number takes a value of its own (figures), independent of its
    /// base's point on the circle; refutations set it off, since such a point is no real angle.
    pub angle_numbers: bool,
}

impl PointDomain {
    /// The point `sample` for a statement with base denominators `dens` and unit groups `units`.
    pub fn new(dens: HashMap<String, u32>, units: Vec<Vec<String>>, sample: u64) -> Self {
        PointDomain {
            ctx: Rc::new(Ctx::new()),
            dens,
            units,
            sample,
            values: HashMap::new(),
            bases: HashMap::new(),
            order: Vec::new(),
            angle_numbers: true,
        }
    }

    /// A generator of small values that depends on the sample and on `key` only, so that a
    /// symbol's value does not depend on the order in which symbols are met.
    fn rng(&self, key: &str) -> crate::exact::point::Rng {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in key.bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
        crate::exact::point::Rng::new(h ^ self.sample.wrapping_mul(0x9E37_79B9_7F4A_7C15))
    }

    fn spread(&self) -> i64 {
        2 + (self.sample as i64) / 3
    }

    fn value_of(&mut self, name: &str) -> Q {
        if let Some(q) = self.values.get(name) {
            return q.clone();
        }
        if let Some(group) = self
            .units
            .iter()
            .find(|g| g.iter().any(|c| c == name))
            .cloned()
        {
            // Inverse stereographic projection of a rational point: every rational point of
            // the sphere, and only such points.
            let mut rng = self.rng(&group.join(","));
            let spread = self.spread();
            let a: Vec<Q> = (1..group.len())
                .map(|_| rng.small_rational(spread))
                .collect();
            let mut s2 = Q::ZERO;
            for x in &a {
                s2 = s2.add(&x.mul(x));
            }
            let d = Q::ONE.add(&s2);
            for (k, c) in group.iter().enumerate() {
                let v = match a.get(k) {
                    Some(x) => Q::int(2).mul(x).div(&d).unwrap_or(Q::ZERO),
                    None => Q::ONE.sub(&s2).div(&d).unwrap_or(Q::ZERO),
                };
                self.values.insert(c.clone(), v);
                self.order.push(c.clone());
            }
            return self.values.get(name).cloned().unwrap_or(Q::ZERO);
        }
        let spread = self.spread();
        let q = self.rng(name).small_rational(spread);
        self.values.insert(name.to_string(), q.clone());
        self.order.push(name.to_string());
        q
    }

    fn base_of(&mut self, angle: &str, den: u32) -> (Q, Q) {
        let key = (angle.to_string(), den);
        if let Some(b) = self.bases.get(&key) {
            return b.clone();
        }
        let spread = self.spread();
        let mut rng = self.rng(&format!("{angle}/{den}"));
        let mut t = rng.small_rational(spread);
        while t.mul(&t).is_one() {
            t = rng.small_rational(spread);
        }
        let t2 = t.mul(&t);
        let d = Q::ONE.add(&t2);
        let c = Q::ONE.sub(&t2).div(&d).unwrap_or(Q::ONE);
        let s = Q::int(2).mul(&t).div(&d).unwrap_or(Q::ZERO);
        self.bases.insert(key, (c.clone(), s.clone()));
        self.order
            .push(crate::exact::ctx::base_name("cos", angle, den));
        (c, s)
    }

    /// The readable assignments of the point, in the order the symbols were met.
    pub fn shown(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for n in &self.order {
            if let Some(q) = self.values.get(n) {
                out.push((n.clone(), q.to_string()));
                continue;
            }
            for ((angle, den), (c, s)) in &self.bases {
                if crate::exact::ctx::base_name("cos", angle, *den) == *n {
                    out.push((n.clone(), c.to_string()));
                    out.push((
                        crate::exact::ctx::base_name("sin", angle, *den),
                        s.to_string(),
                    ));
                }
            }
        }
        out
    }

    /// The `f64` domain at the same point.
    pub fn f64_domain(&self) -> F64Domain {
        let to = |q: &Q| crate::num::rational_to_f64(&q.to_big());
        let values = self
            .values
            .iter()
            .map(|(k, q)| (k.clone(), to(q)))
            .collect();
        let angles = self
            .bases
            .iter()
            .map(|((a, d), (c, s))| ((a.clone(), *d), to(s).atan2(to(c)) * f64::from(*d)))
            .collect();
        F64Domain {
            values,
            angles,
            dens: self.dens.clone(),
        }
    }
}

impl Domain for PointDomain {
    type S = Ex;

    fn component(&mut self, name: &str, _group: &[String]) -> Result<Ex, DomainError> {
        Ok(Ex::rational(self.value_of(name)))
    }

    fn trig(&mut self, a: &AngleVal) -> Result<(Ex, Ex), DomainError> {
        // t·θ is not independent of t and θ at a point: left to the normal forms.
        if a.terms.keys().any(|k| split_scaled_angle(k).is_some()) {
            return Err(DomainError::Unsupported(
                "an angle scaled by a scalar is not evaluated at rational points",
            ));
        }
        let ctx = self.ctx.clone();
        let dens = self.dens.clone();
        trig_of(a, &dens, &ctx, &mut |name, d| {
            let (c, s) = self.base_of(name, d);
            Ok((Ex::rational(c), Ex::rational(s)))
        })
    }

    fn angle_scalar(&mut self, a: &AngleVal) -> Result<Ex, DomainError> {
        // A rational value of θ beside a rational point of its base's circle is no real angle,
        // so such a point is no witness: for refutations, angles used as numbers are left to
        // the normal forms, whose witnesses put angles at rational numbers of degrees.
        if !self.angle_numbers {
            return Err(DomainError::Unsupported(
                "angles used as numbers are not evaluated at rational points",
            ));
        }
        if !a.pi.is_zero() || a.terms.keys().any(|k| split_scaled_angle(k).is_some()) {
            return Err(DomainError::Angle(ANGLE_AS_NUMBER.into()));
        }
        let mut acc = Ex::zero();
        for (name, c) in &a.terms {
            let v = self.value_of(name);
            acc = acc + Ex::rational(Q::from_big(c.clone())) * Ex::rational(v);
        }
        Ok(acc)
    }

    fn failure(&self, x: &Ex) -> Option<ExactError> {
        x.err().cloned()
    }

    fn slerp(
        &mut self,
        q0: &Quat<Ex>,
        q1: &Quat<Ex>,
        t: &Ex,
        shortest: bool,
    ) -> Result<Quat<Ex>, DomainError> {
        let mut exact = ExactDomain::new(self.ctx.clone(), self.dens.clone());
        exact.slerp(q0, q1, t, shortest)
    }

    fn robust(&mut self, m: &Mat<Ex>) -> Result<Value<Ex>, GeomError> {
        geom::quat_from_matrix_robust(m).map(Value::Quat)
    }
}
