//! Exact cosines and sines of every rational multiple of π.
//!
//! Every multiple of 3° is reached from 18° and 15° by the addition formulas; each halving of
//! such an angle (22.5°, 7.5°, …) by `cos(x/2) = ±√((1 + cos x)/2)` with the sign from the
//! quadrant: these are shown in radical form. Every other rational angle (20°, 1°, π/7) lies in
//! the real cyclotomic field `ℚ(cos 2π/N)` ([`super::cyclo`]), which a statement adjoins when
//! it needs it, with `N` covering all of its angles ([`prepare_field`]).

use super::coeff::Q;
use super::ctx::{Ctx, ExactError, InternalError, XResult};
use super::poly::Poly;
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// The most halvings of a multiple of 3° that are expanded.
pub const MAX_HALVINGS: u32 = 8;

/// The largest denominator of the π-coefficients of a statement's angles whose angles are all
/// multiples of 3° or their halvings (at most [`MAX_HALVINGS`]): `60 · 2^8`.
const FAMILY_DENOMINATORS: u64 = 60 << MAX_HALVINGS;

/// The largest `N` considered for a field `ℚ(cos 2π/N)`.
const MAX_ORDER: u64 = 1 << 20;

/// Prepares a statement's context for its angles: `den` is the least common multiple of the
/// denominators of the π-coefficients (`r` in `r π`) of the angles the statement writes out,
/// and `angles` those angles themselves (in degrees). When they are all multiples of 3° and
/// their halvings nothing happens (their values are radicals); otherwise the cyclotomic field
/// holding all of them is adjoined before anything else, so that every numeric square root of
/// the statement is taken inside it. When that field is too large, the angles that are not in
/// the radical family go into a cyclotomic field of their own if one of degree at most
/// [`super::cyclo::MAX_DEGREE`] holds them, and are otherwise written as multiples of one
/// fixed base angle: their greatest common divisor after the symmetries that bring each into
/// `[0°, 45°]` (see `exact::ctx::fixed`).
pub fn prepare_field(ctx: &Ctx, den: u64, angles: &[BigRational]) {
    if den == 0 || FAMILY_DENOMINATORS.is_multiple_of(den) || den > MAX_ORDER {
        return;
    }
    // r π is (r/2) of a turn.
    let n = super::cyclo::field_for(2 * den);
    if super::cyclo::euler_phi(n) / 2 <= super::cyclo::MAX_DEGREE {
        let _ = ctx.adjoin_cyclo(n);
        return;
    }
    // The angles outside the radical family, folded into [0°, 45°].
    let mut folded: Vec<BigRational> = Vec::new();
    for a in angles {
        let (r, _) = fold(&reduce_360(a));
        if !in_radical_family(&r) && !folded.contains(&r) {
            folded.push(r);
        }
    }
    if folded.is_empty() {
        return;
    }
    // A small cyclotomic field for them alone, with the radical family above it.
    let mut m: u64 = 1;
    for r in &folded {
        let turn = r / BigRational::from_integer(BigInt::from(360));
        match turn.denom().to_u64().filter(|d| *d <= MAX_ORDER) {
            Some(d) => m = m.lcm(&d),
            None => return,
        }
    }
    let n = super::cyclo::field_for(m);
    if m <= MAX_ORDER && super::cyclo::euler_phi(n) / 2 <= super::cyclo::MAX_DEGREE {
        let _ = ctx.adjoin_cyclo(n);
        return;
    }
    // Their greatest common divisor, as a fraction of a turn.
    let Some(g) = rational_gcd(&folded) else {
        return;
    };
    let kmax = folded
        .iter()
        .filter_map(|r| (r / &g).to_integer().to_u64())
        .max()
        .unwrap_or(0);
    let g = if kmax <= super::ctx::MAX_FIXED_MULTIPLE {
        g
    } else {
        // The parts below 3° (`30° + 1°/7` is 30° in radicals and 1/7°).
        let three = BigRational::from_integer(BigInt::from(3));
        let rests: Vec<BigRational> = folded
            .iter()
            .map(|r| r - (r / &three).floor() * &three)
            .filter(|r| !r.is_zero())
            .collect();
        let Some(g) = rational_gcd(&rests) else {
            return;
        };
        let kmax = rests
            .iter()
            .filter_map(|r| (r / &g).to_integer().to_u64())
            .max()
            .unwrap_or(0);
        if kmax > super::ctx::MAX_FIXED_MULTIPLE {
            // The angles are used one by one: the first fixes the base, and an angle that is
            // not a small multiple of it is an error that says why.
            return;
        }
        g
    };
    let turn = &g / BigRational::from_integer(BigInt::from(360));
    if let (Some(j), Some(m)) = (turn.numer().to_u64(), turn.denom().to_u64()) {
        let _ = ctx.adjoin_fixed(j, m);
    }
}

/// The greatest common divisor of positive rationals (the `gcd` of the numerators over a
/// common denominator).
fn rational_gcd(xs: &[BigRational]) -> Option<BigRational> {
    let mut den = BigInt::one();
    for x in xs {
        den = den.lcm(x.denom());
    }
    let mut g = BigInt::zero();
    for x in xs {
        let n = x.numer() * (&den / x.denom());
        g = g.gcd(&n);
    }
    (!g.is_zero()).then(|| BigRational::new(g, den))
}

/// `a` degrees reduced into `[0, 360)`.
fn reduce_360(deg: &BigRational) -> BigRational {
    let full = BigRational::from_integer(BigInt::from(360));
    let mut a = deg % &full;
    if a.is_negative() {
        a += &full;
    }
    a
}

/// How `cos a` and `sin a` (`a` in `[0, 360)`) are the cosine and sine of an angle `r` in
/// `[0°, 45°]`: by `sin(360° - x) = -sin x`, `cos(180° - x) = -cos x` and
/// `cos(90° - x) = sin x`, applied in that order.
#[derive(Clone, Copy, Debug, Default)]
struct Folding {
    neg_sin: bool,
    neg_cos: bool,
    swap: bool,
}

fn fold(a: &BigRational) -> (BigRational, Folding) {
    let r = |x: i64| BigRational::from_integer(BigInt::from(x));
    let mut f = Folding::default();
    let mut x = a.clone();
    if x > r(180) {
        x = r(360) - x;
        f.neg_sin = true;
    }
    if x > r(90) {
        x = r(180) - x;
        f.neg_cos = true;
    }
    if x > r(45) {
        x = r(90) - x;
        f.swap = true;
    }
    (x, f)
}

/// `(cos a, sin a)` from `(cos r, sin r)` of the folded angle.
fn unfold(f: Folding, c: Poly, s: Poly) -> (Poly, Poly) {
    let (c, s) = if f.swap { (s, c) } else { (c, s) };
    let c = if f.neg_cos { c.neg() } else { c };
    let s = if f.neg_sin { s.neg() } else { s };
    (c, s)
}

/// `(cos, sin)` of `a` degrees (in `[0, 360)`) as a multiple of the context's fixed base
/// angle, which is adjoined (as the folded angle itself) if there is none yet.
fn fixed_cos_sin(ctx: &Ctx, deg: &BigRational, a: &BigRational) -> XResult<(Poly, Poly)> {
    let (r, f) = fold(a);
    let base = match ctx.fixed_base() {
        Some(b) => b,
        None => {
            let turn = &r / BigRational::from_integer(BigInt::from(360));
            let (Some(j), Some(m)) = (turn.numer().to_u64(), turn.denom().to_u64()) else {
                return Err(ExactError::UnsupportedAngle(format!(
                    "the angle {}° is not supported",
                    show_deg(deg)
                )));
            };
            ctx.adjoin_fixed(j, m)?
        }
    };
    let k = &r / base.degrees();
    let small = |k: &BigRational| {
        k.is_integer()
            && k.to_integer()
                .to_u64()
                .is_some_and(|k| k <= super::ctx::MAX_FIXED_MULTIPLE)
    };
    if !small(&k) {
        // r = 3n° + r' with r' in [0°, 3°) a small multiple of the base: the 3n° part in
        // radicals (as `cos(30° + 1°/7)` is written).
        let three = BigRational::from_integer(BigInt::from(3));
        let n = (&r / &three).floor();
        let rest = &r - &n * &three;
        let k2 = &rest / base.degrees();
        if n.is_positive() && small(&k2) {
            let n = n.to_integer().to_i64().unwrap_or(0);
            let k2 = k2.to_integer().to_u64().unwrap_or(0);
            let three_n = cos_sin_multiple_of_3(ctx, n)?;
            let part = ctx.fixed_cos_sin(k2)?;
            let (c, s) = complex_mul(ctx, &three_n, &part)?;
            return Ok(unfold(f, ctx.reduce(&c)?, ctx.reduce(&s)?));
        }
    }
    if !k.is_integer() {
        return Err(ExactError::UnsupportedAngle(format!(
            "the angle {}° is not a multiple (at most {}) of the base angle {} that this statement uses: the angles of a statement whose field has degree above {} are exact only as small multiples of one common base angle, and this statement's angles have none; check such angles in separate statements",
            show_deg(deg),
            super::ctx::MAX_FIXED_MULTIPLE,
            super::ctx::show_turn(&base.degrees(), 1),
            super::cyclo::MAX_DEGREE
        )));
    }
    let k = k.to_integer().to_u64().unwrap_or(u64::MAX);
    let (c, s) = ctx.fixed_cos_sin(k)?;
    Ok(unfold(f, c, s))
}

/// Like [`prepare_field`], for a statement whose failures asked for `ℚ(cos 2π/n)`
/// ([`ExactError::NeedsField`]): adjoins a field that contains it and every angle the
/// statement writes out, with its halves (axis–angle quaternions use `θ/2`), even those that
/// have a radical form: square roots of numbers are not taken over the field. The context's
/// failures then ask for no other field ([`Ctx::set_field_requested`]).
pub fn prepare_field_containing(ctx: &Ctx, den: u64, n: u64) {
    let mut m = n;
    if den != 0 && den <= MAX_ORDER {
        m = m.lcm(&super::cyclo::field_for(4 * den));
    }
    let _ = ctx.adjoin_cyclo(super::cyclo::field_for(m));
    ctx.set_field_requested();
}

/// Exact `(cos, sin)` of an angle given in degrees.
pub fn cos_sin_degrees(ctx: &Ctx, deg: &BigRational) -> XResult<(Poly, Poly)> {
    let full = BigRational::from_integer(BigInt::from(360));
    // Reduce into [0, 360).
    let mut a = deg % &full;
    if a.is_negative() {
        a += &full;
    }
    if let Some(v) = ctx.cached_cos_sin(&a) {
        return Ok(v);
    }
    let turn = &a / &full;
    let m = turn.denom().to_u64().filter(|m| *m <= MAX_ORDER);
    let v = match (ctx.cyclo(), m) {
        // In the statement's cyclotomic field when it holds the angle.
        (Some((_, n, _)), Some(m)) if n % m == 0 => cyclo_cos_sin(ctx, &turn, n),
        (Some((_, n, _)), Some(m)) => {
            // Outside the statement's field, a halving of the 3° family takes square roots
            // that the field may not hold (7.5° beside 20°): a failure here asks for the field
            // holding both, so the statement is checked again in it.
            let both = num_integer::Integer::lcm(&n, &super::cyclo::field_for(m));
            cos_sin_outside_field(ctx, deg, &a, &turn, Some(m))
                .map_err(|e| ctx.needing_field(e, both))
        }
        _ => cos_sin_outside_field(ctx, deg, &a, &turn, m),
    }?;
    // Keyed by the field in force after the computation: where it adjoined the cyclotomic
    // field or the fixed base angle, the same computation in the field it made gives these.
    ctx.cache_cos_sin(&a, &v);
    Ok(v)
}

/// `(cos, sin)` of `deg` degrees (`a` in `[0, 360)`, `turn` its fraction of a turn with
/// denominator `m` when that is at most [`MAX_ORDER`]) where the statement's field, if any,
/// does not hold it: in radicals, in a cyclotomic field of its own, or as a multiple of the
/// fixed base angle.
fn cos_sin_outside_field(
    ctx: &Ctx,
    deg: &BigRational,
    a: &BigRational,
    turn: &BigRational,
    m: Option<u64>,
) -> XResult<(Poly, Poly)> {
    if !in_radical_family(a) {
        let Some(m) = m else {
            return Err(ExactError::UnsupportedAngle(format!(
                "the angle {}° is {} of a turn; angles with a denominator above {MAX_ORDER} are not supported",
                show_deg(deg),
                show_deg(turn)
            )));
        };
        if ctx.fixed_base().is_some() {
            return fixed_cos_sin(ctx, deg, a);
        }
        let n = super::cyclo::field_for(m);
        // A field of degree above the limit, or one that cannot be adjoined below the
        // numeric radicals already taken: the angle as a multiple of a fixed base angle (and
        // should that fail, the failure asks for the field that could not be adjoined).
        let dense_fits = super::cyclo::euler_phi(n) / 2 <= super::cyclo::MAX_DEGREE;
        return match ctx.adjoin_cyclo(n) {
            Ok(_) => cyclo_cos_sin(ctx, turn, n),
            Err(e) if ctx.cyclo().is_some() || (dense_fits && !ctx.has_num_radicals()) => Err(e),
            Err(e) => fixed_cos_sin(ctx, deg, a).map_err(|f| match e.needed_field() {
                Some(n) => ctx.needing_field(f, n),
                None => f,
            }),
        };
    }
    radical_cos_sin(ctx, deg, a)
}

/// Whether `a` degrees is a multiple of 3° halved at most [`MAX_HALVINGS`] times.
pub(crate) fn in_radical_family(a: &BigRational) -> bool {
    let mut scaled = a / BigRational::from_integer(BigInt::from(3));
    for _ in 0..=MAX_HALVINGS {
        if scaled.is_integer() {
            return true;
        }
        scaled *= BigRational::from_integer(BigInt::from(2));
    }
    false
}

/// `(cos, sin)` of `turn` of a full turn in `ℚ(cos 2π/n)`: `cos(2πk/n) = T_k(c)` and
/// `sin(2πk/n) = cos(2π(n/4 - k)/n)`.
fn cyclo_cos_sin(ctx: &Ctx, turn: &BigRational, n: u64) -> XResult<(Poly, Poly)> {
    let k = turn * BigRational::from_integer(BigInt::from(n));
    let k = k
        .to_integer()
        .to_i64()
        .ok_or(ExactError::Internal(InternalError::AngleIndex))?;
    let q = (n / 4) as i64;
    Ok((ctx.cyclo_cos(k)?, ctx.cyclo_cos(q - k)?))
}

/// `(cos, sin)` in radical form of `deg` degrees, `a` its value in `[0, 360)`.
fn radical_cos_sin(ctx: &Ctx, deg: &BigRational, a: &BigRational) -> XResult<(Poly, Poly)> {
    let a = a.clone();
    // Find m with a · 2^m / 3 an integer.
    let three = BigRational::from_integer(BigInt::from(3));
    let mut m = 0u32;
    let mut scaled = &a / &three;
    while !scaled.is_integer() {
        m += 1;
        if m > MAX_HALVINGS {
            return Err(ExactError::UnsupportedAngle(format!(
                "the sine and cosine of {}° are not expressible by square roots (supported: multiples of 3° and their halvings, such as 22.5° and 7.5°)",
                show_deg(deg)
            )));
        }
        scaled *= BigRational::from_integer(BigInt::from(2));
    }
    if m == 0 {
        let k = scaled.to_integer().to_i64().unwrap_or(0);
        return cos_sin_multiple_of_3(ctx, k);
    }
    // cos a and sin a from the doubled angle.
    let doubled = &a * BigRational::from_integer(BigInt::from(2));
    let (c2, _) = radical_cos_sin(
        ctx,
        &doubled,
        &(&doubled % BigRational::from_integer(BigInt::from(360))),
    )?;
    let half = Q::ratio(1, 2);
    let cos_abs = ctx.sqrt_numeric(&Poly::one().add(&c2).scale(&half))?;
    let sin_abs = ctx.sqrt_numeric(&Poly::one().sub(&c2).scale(&half))?;
    let ninety = BigRational::from_integer(BigInt::from(90));
    let quadrant = (&a / &ninety).floor().to_integer().to_i64().unwrap_or(0);
    let (cs, ss) = match quadrant {
        0 => (1, 1),
        1 => (-1, 1),
        2 => (-1, -1),
        _ => (1, -1),
    };
    Ok((signed(cos_abs, cs), signed(sin_abs, ss)))
}

fn signed(p: Poly, s: i32) -> Poly {
    if s < 0 {
        p.neg()
    } else {
        p
    }
}

fn show_deg(d: &BigRational) -> String {
    if d.is_integer() {
        d.numer().to_string()
    } else {
        format!("{}/{}", d.numer(), d.denom())
    }
}

/// `(cos 3k°, sin 3k°)`.
fn cos_sin_multiple_of_3(ctx: &Ctx, k: i64) -> XResult<(Poly, Poly)> {
    let k = k.mod_floor(&120);
    let deg = 3 * k;
    // Reduce to the first octant: a = 90 q + r, r in [0, 90).
    let q = deg / 90;
    let r = deg % 90;
    let (cr, sr) = if r > 45 {
        let (c, s) = first_octant(ctx, 90 - r)?;
        (s, c)
    } else {
        first_octant(ctx, r)?
    };
    Ok(match q {
        0 => (cr, sr),
        1 => (sr.neg(), cr),
        2 => (cr.neg(), sr.neg()),
        _ => (sr, cr.neg()),
    })
}

/// `(cos r°, sin r°)` for `r` a multiple of 3 in `[0, 45]`.
fn first_octant(ctx: &Ctx, r: i64) -> XResult<(Poly, Poly)> {
    let half = Q::ratio(1, 2);
    let quarter = Q::ratio(1, 4);
    let sqrt = |n: i64| ctx.sqrt_numeric(&Poly::int(n));
    match r {
        0 => Ok((Poly::one(), Poly::zero())),
        30 => Ok((sqrt(3)?.scale(&half), Poly::constant(half))),
        45 => {
            let h = sqrt(2)?.scale(&half);
            Ok((h.clone(), h))
        }
        15 => {
            let s6 = sqrt(6)?;
            let s2 = sqrt(2)?;
            Ok((s6.add(&s2).scale(&quarter), s6.sub(&s2).scale(&quarter)))
        }
        18 => {
            let s5 = sqrt(5)?;
            let c = ctx
                .sqrt_numeric(&Poly::int(10).add(&s5.scale(&Q::int(2))))?
                .scale(&quarter);
            Ok((c, s5.sub(&Poly::one()).scale(&quarter)))
        }
        36 => {
            let (c18, s18) = first_octant(ctx, 18)?;
            // cos 36 = 1 - 2 sin² 18, sin 36 = 2 sin 18 cos 18.
            let c = ctx.reduce(&Poly::one().sub(&ctx.mul(&s18, &s18)?.scale(&Q::int(2))))?;
            let s = ctx.mul(&s18, &c18)?.scale(&Q::int(2));
            Ok((c, s))
        }
        _ => {
            // (cos 3° + i sin 3°)^(r/3), with 3° = 18° - 15°.
            let (c18, s18) = first_octant(ctx, 18)?;
            let (c15, s15) = first_octant(ctx, 15)?;
            let c3 = ctx.reduce(&ctx.mul(&c18, &c15)?.add(&ctx.mul(&s18, &s15)?))?;
            let s3 = ctx.reduce(&ctx.mul(&s18, &c15)?.sub(&ctx.mul(&c18, &s15)?))?;
            let mut acc = (Poly::one(), Poly::zero());
            for _ in 0..(r / 3) {
                acc = complex_mul(ctx, &acc, &(c3.clone(), s3.clone()))?;
            }
            Ok(acc)
        }
    }
}

/// `(a + b i)(c + d i)` on pairs of polynomials, reduced.
fn complex_mul(ctx: &Ctx, x: &(Poly, Poly), y: &(Poly, Poly)) -> XResult<(Poly, Poly)> {
    let re = ctx.mul(&x.0, &y.0)?.sub(&ctx.mul(&x.1, &y.1)?);
    let im = ctx.mul(&x.0, &y.1)?.add(&ctx.mul(&x.1, &y.0)?);
    Ok((re, im))
}

/// `π · r` in degrees.
pub fn pi_multiple_to_degrees(r: &BigRational) -> BigRational {
    r * BigRational::from_integer(BigInt::from(180))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg(n: i64, d: i64) -> BigRational {
        BigRational::new(BigInt::from(n), BigInt::from(d))
    }

    fn check_unit(ctx: &Ctx, c: &Poly, s: &Poly) {
        let n = ctx
            .reduce(&ctx.mul(c, c).unwrap().add(&ctx.mul(s, s).unwrap()))
            .unwrap();
        assert_eq!(n, Poly::one());
    }

    #[test]
    fn every_multiple_of_three_degrees_is_exact_and_accurate() {
        let ctx = Ctx::new();
        for k in 0..120 {
            let (c, s) = cos_sin_degrees(&ctx, &deg(3 * k, 1)).unwrap();
            check_unit(&ctx, &c, &s);
            let x = (3 * k) as f64 * std::f64::consts::PI / 180.0;
            assert!((ctx.to_f64(&c) - x.cos()).abs() < 1e-15, "cos {}°", 3 * k);
            assert!((ctx.to_f64(&s) - x.sin()).abs() < 1e-15, "sin {}°", 3 * k);
        }
    }

    #[test]
    fn halvings_are_exact() {
        let ctx = Ctx::new();
        for (n, d) in [(45, 2), (15, 2), (-45, 2), (675, 2), (3, 4)] {
            let (c, s) = cos_sin_degrees(&ctx, &deg(n, d)).unwrap();
            check_unit(&ctx, &c, &s);
            let x = n as f64 / d as f64 * std::f64::consts::PI / 180.0;
            assert!((ctx.to_f64(&c) - x.cos()).abs() < 1e-15);
            assert!((ctx.to_f64(&s) - x.sin()).abs() < 1e-15);
        }
        let (c, _) = cos_sin_degrees(&ctx, &deg(45, 2)).unwrap();
        assert_eq!(ctx.display(&c), "√(2 + √2)/2");
        let (_, s) = cos_sin_degrees(&ctx, &deg(15, 2)).unwrap();
        eprintln!("sin 7.5° = {}", ctx.display(&s));
    }

    #[test]
    fn angles_beyond_the_largest_field_are_multiples_of_a_fixed_base() {
        let ctx = Ctx::new();
        // 1/7° is 1/2520 of a turn: degree φ(2520)/2 = 288, beyond the cyclotomic limit.
        let (c, s) = cos_sin_degrees(&ctx, &deg(1, 7)).unwrap();
        check_unit(&ctx, &c, &s);
        let b = ctx.fixed_base().unwrap();
        assert_eq!((b.j, b.m, b.field_degree), (1, 2520, 288));
        assert_eq!(c, Poly::var(b.cos));
        // 180° - 2/7° folds to 2/7° = 2γ: sin is 2 s c, cos is -(2c² - 1).
        let (c2, s2) = cos_sin_degrees(&ctx, &deg(1258, 7)).unwrap();
        let two_cs = ctx.mul(&c, &s).unwrap().scale(&Q::int(2));
        assert_eq!(s2, two_cs);
        let dbl = ctx.mul(&c, &c).unwrap().scale(&Q::int(2)).sub(&Poly::one());
        assert_eq!(c2, dbl.neg());
        // 270° + 1/7°: cos = sin γ, sin = -cos γ.
        let (c3, s3) = cos_sin_degrees(&ctx, &deg(270 * 7 + 1, 7)).unwrap();
        assert_eq!((c3, s3), (s.clone(), c.neg()));
        // 1/3° is not a multiple of 1/7°: an error that says so.
        match cos_sin_degrees(&ctx, &deg(1, 3)) {
            Err(ExactError::UnsupportedAngle(m)) => assert!(m.contains("base angle"), "{m}"),
            other => panic!("{other:?}"),
        }
        // 44° is 42° in radicals and 2° = 14γ.
        let (c44, _) = cos_sin_degrees(&ctx, &deg(44, 1)).unwrap();
        assert_eq!(ctx.to_f64(&c44), 0.7193398003386512);
        // A multiple above the limit is an error: 1° is 100 times 1/100°, with no part below
        // 3° that is a small multiple.
        let ctx = Ctx::new();
        cos_sin_degrees(&ctx, &deg(1, 100)).unwrap();
        assert!(matches!(
            cos_sin_degrees(&ctx, &deg(1, 1)),
            Err(ExactError::UnsupportedAngle(_))
        ));
    }

    #[test]
    fn the_base_is_the_gcd_of_the_folded_angles() {
        let ctx = Ctx::new();
        // 1/7°, 180° - 1/3° and 90° + 2/7°: folded 1/7°, 1/3°, 2/7°; the gcd is 1/21°.
        let angles = [deg(1, 7), deg(539, 3), deg(632, 7)];
        prepare_field(&ctx, 1260 * 3, &angles);
        let b = ctx.fixed_base().unwrap();
        assert_eq!(b.degrees(), deg(1, 21));
        let (c, _) = cos_sin_degrees(&ctx, &deg(1, 3)).unwrap();
        let (c7, _) = ctx.fixed_cos_sin(7).unwrap();
        assert_eq!(c, c7);
        // The 3° family stays in radicals beside it.
        let (c30, _) = cos_sin_degrees(&ctx, &deg(30, 1)).unwrap();
        assert_eq!(ctx.display(&c30), "√3/2");
    }

    #[test]
    fn half_degrees_are_in_the_field_and_thirds_beyond_it() {
        // 0.5° is 1/720 of a turn: degree 96.
        let ctx = Ctx::new();
        let (c, s) = cos_sin_degrees(&ctx, &deg(1, 2)).unwrap();
        check_unit(&ctx, &c, &s);
        assert_eq!(ctx.to_f64(&c), 0.5f64.to_radians().cos());
        assert_eq!(ctx.to_f64(&s), 0.5f64.to_radians().sin());
        // 2 sin(0.5°) cos(0.5°) = sin(1°), in the same field.
        let (_, s1) = cos_sin_degrees(&ctx, &deg(1, 1)).unwrap();
        let d = ctx.mul(&c, &s).unwrap().scale(&Q::int(2)).sub(&s1);
        assert!(ctx.reduce(&d).unwrap().is_zero());
        // 1/3° is 1/1080 of a turn: degree 144, above the limit: a fixed base angle.
        let ctx = Ctx::new();
        let (c, s) = cos_sin_degrees(&ctx, &deg(1, 3)).unwrap();
        check_unit(&ctx, &c, &s);
        assert!(ctx.cyclo().is_none() && ctx.fixed_base().is_some());
    }

    /// The cosines and sines a context remembers are what computing them again gives: the
    /// same polynomials, with no generator adjoined the second time; in another context the
    /// same angle is computed afresh; and once a cyclotomic field is adjoined, angles are
    /// computed in it as in a context that had the field from the start.
    #[test]
    fn remembered_cosines_are_those_computed_again() {
        let ctx = Ctx::new();
        let first = cos_sin_degrees(&ctx, &deg(75, 1)).unwrap();
        let n = ctx.len();
        assert!(n > 0, "cos 75° takes square roots");
        assert_eq!(cos_sin_degrees(&ctx, &deg(75, 1)).unwrap(), first);
        assert_eq!(cos_sin_degrees(&ctx, &deg(-285, 1)).unwrap(), first);
        assert_eq!(ctx.len(), n);
        let other = Ctx::new();
        let again = cos_sin_degrees(&other, &deg(75, 1)).unwrap();
        assert_eq!(other.display(&again.0), ctx.display(&first.0));
        assert_eq!(other.len(), n);
        // 90° remembered before the field of 20° (of one 18th of a turn) is adjoined; 30° after
        // it is the field's value, as in a context that had the field first.
        let a = Ctx::new();
        let (c90, s90) = cos_sin_degrees(&a, &deg(90, 1)).unwrap();
        assert_eq!((c90.clone(), s90), (Poly::zero(), Poly::one()));
        let _ = cos_sin_degrees(&a, &deg(20, 1)).unwrap();
        assert!(a.cyclo().is_some());
        let (c20, s20) = cos_sin_degrees(&a, &deg(20, 1)).unwrap();
        check_unit(&a, &c20, &s20);
        assert_eq!(cos_sin_degrees(&a, &deg(90, 1)).unwrap().0, c90);
        let b = Ctx::new();
        let _ = cos_sin_degrees(&b, &deg(20, 1)).unwrap();
        let (c30a, _) = cos_sin_degrees(&a, &deg(30, 1)).unwrap();
        let (c30b, _) = cos_sin_degrees(&b, &deg(30, 1)).unwrap();
        assert_eq!(c30a, c30b);
    }

    #[test]
    fn one_degree_is_exact_in_the_cyclotomic_field() {
        let ctx = Ctx::new();
        let (c, s) = cos_sin_degrees(&ctx, &deg(1, 1)).unwrap();
        check_unit(&ctx, &c, &s);
        assert_eq!(ctx.to_f64(&c), 1f64.to_radians().cos());
        // cos 20° = 4 cos³ 20°... : 8 cos³(20°) - 6 cos(20°) - 1 = 0.
        let (c20, _) = cos_sin_degrees(&ctx, &deg(20, 1)).unwrap();
        let c3 = ctx.mul(&ctx.mul(&c20, &c20).unwrap(), &c20).unwrap();
        let z = c3
            .scale(&Q::int(8))
            .sub(&c20.scale(&Q::int(6)))
            .sub(&Poly::one());
        assert!(ctx.reduce(&z).unwrap().is_zero());
        assert_eq!(ctx.display(&c20), "cos(20°)");
        assert_eq!(ctx.minimal_polynomial(&c20).unwrap(), "8 x³ - 6 x - 1");
        // The 3° family in the same field: cos 30° = √3/2, and √3 taken in the field.
        let (c30, _) = cos_sin_degrees(&ctx, &deg(30, 1)).unwrap();
        let r3 = ctx.sqrt_numeric(&Poly::int(3)).unwrap();
        assert_eq!(c30.scale(&Q::int(2)), r3);
        // √7 is not in ℚ(cos 2π/360): a radical above the field, positive.
        let r7 = ctx.sqrt_numeric(&Poly::int(7)).unwrap();
        assert_eq!(ctx.sign(&r7.sub(&c20)).unwrap(), 1);
        assert_eq!(ctx.mul(&r7, &r7).unwrap(), Poly::int(7));
    }

    #[test]
    fn an_angle_outside_the_statements_field_asks_for_the_field_holding_both() {
        // 20° (π/9, with its half 10°) puts the statement in ℚ(cos 2π/36); 7.5° lies outside it
        // and its radicals need √2, which that field does not hold (8 ∤ 36).
        let ctx = Ctx::new();
        prepare_field(&ctx, 18, &[deg(20, 1)]);
        assert_eq!(ctx.cyclo().map(|(_, n, _)| n), Some(36));
        let e = cos_sin_degrees(&ctx, &deg(15, 2)).unwrap_err();
        // 7.5° is 1/48 of a turn: the field holding both is ℚ(cos 2π/144).
        assert_eq!(e.needed_field(), Some(144));
        let ExactError::NeedsField { error, .. } = &e else {
            panic!("{e:?}");
        };
        assert!(error.needed_field().is_none());
        assert_eq!(e.to_string(), error.to_string());
        assert!(e.to_string().contains("ℚ(cos(2π/36))"), "{e}");
        // Another field than the statement's own: both joined.
        let e = ctx.adjoin_cyclo(40).unwrap_err();
        assert_eq!(e.needed_field(), Some(360));
        assert!(
            matches!(&e, ExactError::NeedsField { error, .. } if matches!(**error, ExactError::UnsupportedAngle(_)))
        );
        // In the field asked for, 7.5° is a number of the field.
        let ctx = Ctx::new();
        prepare_field_containing(&ctx, 18, 144);
        assert_eq!(ctx.cyclo().map(|(_, n, _)| n), Some(144));
        let (c, s) = cos_sin_degrees(&ctx, &deg(15, 2)).unwrap();
        check_unit(&ctx, &c, &s);
        let x = 7.5f64.to_radians();
        assert!((ctx.to_f64(&c) - x.cos()).abs() < 1e-15);
        assert!((ctx.to_f64(&s) - x.sin()).abs() < 1e-15);
    }

    #[test]
    fn a_statement_asks_for_a_field_once() {
        // Prepared with the field it asked for (here one that still lacks 7.5°), a statement's
        // failures are final: they ask for nothing.
        let ctx = Ctx::new();
        prepare_field_containing(&ctx, 0, 36);
        assert_eq!(ctx.cyclo().map(|(_, n, _)| n), Some(36));
        let e = cos_sin_degrees(&ctx, &deg(15, 2)).unwrap_err();
        assert_eq!(e.needed_field(), None, "{e:?}");
        assert!(e.to_string().contains("ℚ(cos(2π/36))"), "{e}");
        // Its forks (witness points) inherit that.
        let f = ctx.fork();
        assert_eq!(f.adjoin_cyclo(40).unwrap_err().needed_field(), None);
    }

    #[test]
    fn a_field_after_square_roots_of_numbers_is_asked_for() {
        // √2 first, then 20°: the field cannot go below the radical, so the angle is a
        // multiple of a fixed base angle; were that to fail, the failure would ask for the field.
        let ctx = Ctx::new();
        ctx.sqrt_numeric(&Poly::int(2)).unwrap();
        let e = ctx.adjoin_cyclo(36).unwrap_err();
        assert_eq!(e.needed_field(), Some(36));
        let (c, s) = cos_sin_degrees(&ctx, &deg(20, 1)).unwrap();
        check_unit(&ctx, &c, &s);
        assert!(ctx.fixed_base().is_some());
    }
}
