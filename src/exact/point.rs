//! Rational points on the assumption set, for witnesses and sample evaluations.
//!
//! Free symbols take small rationals; an angle's base `(cos, sin)` takes the rational point
//! `((1 - t²)/(1 + t²), 2t/(1 + t²))` of the circle; a unit vector or quaternion takes the
//! inverse stereographic projection of a rational point, which reaches every rational point of
//! `S²` and `S³`. Numeric radicals keep their exact values; a symbolic radical takes the exact
//! square root of its radicand's value. A nonzero polynomial vanishes on few such points
//! (Schwartz–Zippel), so a handful of tries finds a witness, which is then checked exactly.

use super::coeff::Q;
use super::ctx::{split_scaled_angle, Ctx, ExactError, GenKind, InternalError, XResult, PI_NAME};
use super::ex::Ex;
use super::poly::{Poly, Var};
use num_rational::BigRational;
use std::collections::HashMap;
use std::rc::Rc;

/// A point: exact numeric values of generators, plus what an `f64` evaluation needs.
#[derive(Clone, Debug, Default)]
pub struct Point {
    /// The exact image of each assigned generator (numbers in the context's tower).
    pub images: HashMap<Var, Poly>,
    /// The real value of each angle, for `f64` trigonometry, keyed by the angle's name and the
    /// denominator of its base (`θ` with base `θ/2`): the angle in radians consistent with the
    /// exact cosine and sine of that base at the point.
    pub angles: HashMap<(String, u32), f64>,
    /// Readable assignments, in generator order: `(name, value)`.
    pub shown: Vec<(String, String)>,
    /// The scratch context the images live in (a fork of the claim's context).
    pub ctx: Option<Rc<Ctx>>,
    /// At a point in degrees, each angle's value in degrees (the base `θ/d` is a `d`-th of it).
    pub degrees: HashMap<String, BigRational>,
}

/// A small deterministic generator, so that traces are the same on every machine.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03)
    }

    /// The next raw value.
    fn next_u64(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A value in `lo..=hi`.
    pub fn range(&mut self, lo: i64, hi: i64) -> i64 {
        let span = (hi - lo + 1).max(1) as u64;
        lo + (self.next_u64() % span) as i64
    }

    /// A small nonzero rational, pleasant by hand (`2`, `-1/3`, `3/2` …).
    pub fn small_rational(&mut self, spread: i64) -> Q {
        loop {
            let n = self.range(-spread, spread);
            let d = self.range(1, 3);
            if n != 0 {
                return Q::ratio(n, d);
            }
        }
    }
}

fn q_to_f64(q: &Q) -> f64 {
    super::float::rational_to_f64(&q.to_big())
}

/// Which point to choose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sample {
    /// Random small nonzero rationals; the spread grows with the attempt.
    Random(u64),
    /// The systematic search: every value from `0, ±1, ±2, ±1/2, 3, …`, zero everywhere first.
    Grid(u64),
    /// Random small values as in `Random`, but points on the circle with a finer stereographic
    /// parameter `n/m` (`m` up to 24, every other sample near zero): angle bases in narrow
    /// windows, such as the range `0° ≤ θ ≤ 180°` seen by the base `θ/6`, which small
    /// rationals of denominator 3 miss.
    Fine(u64),
    /// The values of `Random` with the same attempt, except that each unit vector or
    /// quaternion is projected from either pole (its constrained component negated at random):
    /// from one pole alone, the constrained component is negative wherever the other values
    /// are large, so an assumption such as `q_w > 0` is met by few random samples.
    Poles(u64),
}

/// The values of the systematic search, zero first.
const GRID: [(i64, i64); 9] = [
    (0, 1),
    (1, 1),
    (-1, 1),
    (2, 1),
    (-2, 1),
    (1, 2),
    (-1, 2),
    (3, 1),
    (-3, 1),
];

/// Chooses a point for every generator of `ctx` (unknown signs take the actual sign of their
/// root at the point, else `signs`, default `+1`). `Sample::Random(0)` uses small values.
#[cfg(test)]
pub fn choose_point(base: &Rc<Ctx>, sample: Sample, signs: &[(Var, i64)]) -> XResult<Point> {
    choose_point_in_ranges(base, sample, signs, &HashMap::new())
}

/// The ranges `lo ≤ θ ≤ hi` of angles (bounds as multiples of π) that a point in degrees
/// must respect with the angle itself, not only with its base (`θ` and `θ + 360° d` share
/// the base `θ/d`, but not `t θ`).
pub type Ranges = HashMap<String, (BigRational, BigRational)>;

/// [`choose_point`], where a point in degrees puts each angle with a range into it when one
/// turn of its base allows (the caller checks it with [`Point::degrees`]).
pub fn choose_point_in_ranges(
    base: &Rc<Ctx>,
    sample: Sample,
    signs: &[(Var, i64)],
    ranges: &Ranges,
) -> XResult<Point> {
    choose_point_with(base, sample, signs, ranges, &Fixed::default())
}

/// Values a point must take instead of drawing them: angles in degrees (at a point in
/// degrees), free symbols by name, unit constraints by the constrained component.
#[derive(Clone, Debug, Default)]
pub struct Fixed {
    /// An angle's value in degrees.
    pub degrees: HashMap<String, BigRational>,
    /// A free symbol's value.
    pub values: HashMap<String, Q>,
    /// The components of a unit constraint (the others, then the constrained one), keyed by
    /// the constrained component.
    pub units: HashMap<Var, Vec<Q>>,
}

/// [`choose_point_in_ranges`] with some values fixed (the natural candidates).
pub fn choose_point_with(
    base: &Rc<Ctx>,
    sample: Sample,
    signs: &[(Var, i64)],
    ranges: &Ranges,
    fixed: &Fixed,
) -> XResult<Point> {
    let ctx = &Rc::new(base.fork());
    super::ex::with_ctx(ctx, || choose_in(ctx, sample, signs, ranges, fixed))
}

/// Draws the values of one point.
struct Draw {
    rng: Rng,
    sample: Sample,
    spread: i64,
}

impl Draw {
    fn value(&mut self) -> Q {
        match self.sample {
            Sample::Random(_) | Sample::Poles(_) | Sample::Fine(_) => {
                self.rng.small_rational(self.spread)
            }
            Sample::Grid(0) => Q::ZERO,
            Sample::Grid(k) => {
                // Mostly small values, with zero often, so that few coordinates are nonzero.
                let i = self
                    .rng
                    .range(0, (GRID.len() as i64 - 1).min(1 + k as i64 / 4));
                let (n, d) = GRID[i as usize];
                Q::ratio(n, d)
            }
        }
    }

    /// A base angle in degrees for a point in degrees: multiples of 15° (of 3° on the finer
    /// grid), quarter turns first in the systematic search.
    fn degrees(&mut self) -> BigRational {
        const GRID_DEG: [i64; 9] = [0, 90, -90, 45, -45, 30, 60, 180, 120];
        let k = match self.sample {
            Sample::Random(_) | Sample::Poles(_) => 15 * self.rng.range(-11, 12),
            Sample::Grid(0) => 0,
            Sample::Grid(k) => {
                let i = self
                    .rng
                    .range(0, (GRID_DEG.len() as i64 - 1).min(1 + k as i64 / 4));
                GRID_DEG[i as usize]
            }
            Sample::Fine(_) => 3 * self.rng.range(-59, 60),
        };
        BigRational::from_integer(k.into())
    }

    /// The stereographic parameter of a point on the circle (`t = ±1` is a quarter turn of
    /// the base, avoided in random samples; the systematic search takes it too).
    fn circle(&mut self) -> Q {
        match self.sample {
            Sample::Random(_) | Sample::Poles(_) => {
                let mut t = self.value();
                while t.mul(&t).is_one() {
                    t = self.value();
                }
                t
            }
            Sample::Grid(_) => self.value(),
            // Alternately anywhere on the circle and near the base's zero (`|t| ≤ 2/m`),
            // where the windows of bases with large denominators lie.
            Sample::Fine(k) => {
                let m = self.rng.range(2, 24);
                let n = if k % 2 == 0 {
                    self.rng.range(-3 * m, 3 * m)
                } else {
                    self.rng.range(-2, 2)
                };
                Q::ratio(n, m)
            }
        }
    }
}

/// Whether a point must put its angles at rational numbers of degrees: where an angle is used
/// as a number (beside its cosine and sine or not), where π is used as a number, and where an
/// angle `t·θ` is scaled by a scalar. A rational value of θ beside a rational point of its
/// base's circle is no real angle (`θ = 1/2` with `cos θ = 3/5`), and a rational value of θ
/// alone says nothing of its range in radians; in degrees, θ = (d/180) π exactly, a value in
/// the π generator with algebraic coefficients, and `t·θ` is `t` times it.
pub fn needs_degrees(gens: &[super::ctx::Gen]) -> bool {
    gens.iter().any(|g| match &g.kind {
        GenKind::Cos { angle, .. } => split_scaled_angle(angle).is_some(),
        GenKind::AngleValue { .. } => true,
        _ => false,
    })
}

/// Where a value drawn for `name` (a symbol's component, an angle) stands in the order in which
/// a point draws its values: by name, the components of one symbol in their order `x, y, z, w`
/// and a matrix's entries row by row. The order in which the generators arose is the order of a
/// step's sides, so drawing in it would give `p q = q p` swapped another point; drawing in this
/// order gives both ways round the same one.
pub fn draw_key(name: &str) -> (&str, u8) {
    for sep in ['_', '·'] {
        if let Some((base, c)) = name.rsplit_once(sep) {
            if let Some(k) = ["x", "y", "z", "w"].iter().position(|x| *x == c) {
                return (base, k as u8);
            }
        }
    }
    (name, 0)
}

/// The name a generator's value is drawn under: its own, or its angle's (a scaled angle
/// `t·θ` is drawn with θ).
pub fn drawn_name(g: &super::ctx::Gen) -> &str {
    match &g.kind {
        GenKind::Cos { angle, .. } | GenKind::Sin { angle, .. } | GenKind::AngleValue { angle } => {
            split_scaled_angle(angle).map_or(angle.as_str(), |(_, th)| th)
        }
        _ => &g.name,
    }
}

/// The generators of `gens` in the order a point assigns them: those whose values are drawn
/// (free symbols, unit constraints, angle bases, angles as numbers) by [`draw_key`] of
/// [`drawn_name`], then the others (numbers, sines, square roots, unknown signs), whose values
/// follow from earlier generators, in the order they arose.
fn draw_order(gens: &[super::ctx::Gen]) -> Vec<usize> {
    let drawn = |g: &super::ctx::Gen| {
        matches!(
            g.kind,
            GenKind::Free | GenKind::Unit { .. } | GenKind::Cos { .. } | GenKind::AngleValue { .. }
        )
    };
    let mut first: Vec<usize> = (0..gens.len()).filter(|&i| drawn(&gens[i])).collect();
    // Generators with one key (an angle's base, the scaled angles of it, its value as a
    // number) in that order.
    first.sort_by(|&a, &b| {
        let rank = |g: &super::ctx::Gen| match &g.kind {
            GenKind::Cos { angle, .. } if split_scaled_angle(angle).is_none() => 0,
            GenKind::Cos { .. } => 1,
            _ => 2,
        };
        draw_key(drawn_name(&gens[a]))
            .cmp(&draw_key(drawn_name(&gens[b])))
            .then(rank(&gens[a]).cmp(&rank(&gens[b])))
    });
    first.extend((0..gens.len()).filter(|&i| !drawn(&gens[i])));
    first
}

fn deg_to_rad(d: &BigRational) -> f64 {
    super::float::rational_to_f64(d).to_radians()
}

fn choose_in(
    ctx: &Rc<Ctx>,
    sample: Sample,
    signs: &[(Var, i64)],
    ranges: &Ranges,
    fixed: &Fixed,
) -> XResult<Point> {
    let (seed, spread) = match sample {
        Sample::Random(a) | Sample::Poles(a) => (a.wrapping_add(1), 2 + (a as i64) / 3),
        Sample::Grid(k) => (k.wrapping_add(1) ^ 0x6772_6964, 1),
        Sample::Fine(k) => (k.wrapping_add(1) ^ 0x6669_6e65, 2),
    };
    let mut draw = Draw {
        rng: Rng::new(seed),
        sample,
        spread,
    };
    // The poles of `Sample::Poles`, drawn apart so that its other values are those of
    // `Sample::Random`.
    let mut poles = Rng::new(seed ^ 0x706f_6c65);
    let gens = ctx.gens();
    let mut pt = Point::default();
    let mut done: Vec<bool> = vec![false; gens.len()];
    let degrees = needs_degrees(&gens);
    // Values are drawn in an order of names, not of the generators' creation (`draw_order`).
    let order = draw_order(&gens);
    let in_unit: std::collections::HashSet<Var> = gens
        .iter()
        .filter_map(|g| match &g.kind {
            GenKind::Unit { others } => Some(others.iter().copied()),
            _ => None,
        })
        .flatten()
        .collect();
    // In degrees: every angle at a rational number of degrees (its base a multiple of 3°
    // and its halvings, so the values are radicals), the scalars of scaled angles drawn
    // first, so that `t·θ` is `t` times `θ`.
    let mut deg_of: HashMap<String, BigRational> = HashMap::new();
    let mut pre: HashMap<String, Q> = HashMap::new();
    // An angle with a base `θ/d` is drawn as `d` times a multiple of the grid, so that its
    // base is on the grid, whichever of its generators draws it.
    let den_of = |th: &str| -> i64 {
        gens.iter()
            .find_map(|g| match &g.kind {
                GenKind::Cos { angle, den } if angle == th => Some(i64::from(*den)),
                _ => None,
            })
            .unwrap_or(1)
    };
    if degrees {
        for g in order.iter().map(|&i| &gens[i]) {
            if let GenKind::Cos { angle, den } = &g.kind {
                match split_scaled_angle(angle) {
                    Some((t, th)) => {
                        if !pre.contains_key(t) {
                            let x = match fixed.values.get(t) {
                                Some(x) => x.clone(),
                                None => draw.value(),
                            };
                            pre.insert(t.to_string(), x);
                        }
                        if th != PI_NAME && !deg_of.contains_key(th) {
                            let b = match fixed.degrees.get(th) {
                                Some(b) => b.clone(),
                                None => {
                                    draw.degrees() * BigRational::from_integer(den_of(th).into())
                                }
                            };
                            deg_of.insert(th.to_string(), b);
                        }
                    }
                    None => {
                        if !deg_of.contains_key(angle) {
                            let b = match fixed.degrees.get(angle) {
                                Some(b) => b.clone(),
                                None => draw.degrees() * BigRational::from_integer((*den).into()),
                            };
                            deg_of.insert(angle.clone(), b);
                        }
                    }
                }
            }
            if let GenKind::AngleValue { angle } = &g.kind {
                if angle != PI_NAME
                    && !deg_of.contains_key(angle)
                    && !super::inverse::is_inverse_name(angle)
                {
                    let b = match fixed.degrees.get(angle) {
                        Some(b) => b.clone(),
                        None => draw.degrees() * BigRational::from_integer(den_of(angle).into()),
                    };
                    deg_of.insert(angle.clone(), b);
                }
            }
        }
    }
    // An angle that an inverse function's value depends on (`atan2(sin θ, cos θ)`) is also
    // drawn a turn away, so that points outside the principal range are met (and, moved into a
    // closed range below, its lower end).
    if degrees {
        let turns = |k: u64| [0i64, -360, 360][(k % 3) as usize];
        let shift = match sample {
            Sample::Random(a) | Sample::Poles(a) => turns(a),
            Sample::Grid(k) => turns(k) * i64::from(k > 0),
            Sample::Fine(k) => turns(k + 1),
        };
        for g in &gens {
            let GenKind::AngleValue { angle } = &g.kind else {
                continue;
            };
            if let Some(super::inverse::Named::Wrapped { angle: th, .. }) =
                super::inverse::parse_name(angle)
            {
                if !fixed.degrees.contains_key(&th) {
                    if let Some(d) = deg_of.get_mut(&th) {
                        *d += BigRational::from_integer(shift.into());
                    }
                }
            }
        }
    }
    // An angle with a range is moved by whole periods of its base into it where it can be:
    // the base's values stay, the angle itself (as a number and in t·θ) is then in range.
    for (a, d) in deg_of.iter_mut() {
        let Some((lo, hi)) = ranges.get(a) else {
            continue;
        };
        let period = BigRational::from_integer((360 * den_of(a)).into());
        let deg180 = BigRational::from_integer(180.into());
        let (l, h) = (lo * &deg180, hi * &deg180);
        if l <= *d && *d <= h {
            continue;
        }
        let k = ((&l - &*d) / &period).ceil();
        let moved = &*d + k * &period;
        if moved <= h {
            *d = moved;
        }
    }
    for (a, d) in &deg_of {
        pt.angles.insert((a.clone(), 0), deg_to_rad(d));
    }
    pt.degrees = deg_of.clone();
    let pi_var = if degrees {
        Some(ctx.angle_value(PI_NAME)?)
    } else {
        None
    };
    for &i in &order {
        let g = &gens[i];
        let v = i as Var;
        if done[i] {
            continue;
        }
        match &g.kind {
            GenKind::Free if pre.contains_key(&g.name) => {
                let q = pre.get(&g.name).cloned().unwrap_or(Q::ZERO);
                pt.images.insert(v, Poly::constant(q));
            }
            GenKind::AngleValue { angle } if degrees => {
                // θ in radians: its degrees times π/180, with π the (transcendental) π
                // generator, left as it is.
                if angle != PI_NAME {
                    // The principal value of an inverse function at `c θ + o π` follows from
                    // θ's degrees.
                    let d = if super::inverse::is_inverse_name(angle) {
                        match super::inverse::parse_name(angle) {
                            Some(super::inverse::Named::Wrapped {
                                rule,
                                coef,
                                offset,
                                angle: th,
                            }) => match deg_of.get(&th) {
                                Some(t) => super::inverse::wrapped_degrees(rule, &coef, &offset, t),
                                None => return Err(ExactError::PointAngleNotRadical),
                            },
                            _ => return Err(ExactError::PointAngleNotRadical),
                        }
                    } else {
                        deg_of.get(angle).cloned().unwrap_or_default()
                    };
                    let k = Q::from_big(d.clone() / BigRational::from_integer(180.into()));
                    let p = match pi_var {
                        Some(pv) => Poly::var(pv).scale(&k),
                        None => Poly::zero(),
                    };
                    pt.images.insert(v, p);
                    pt.angles.insert((angle.clone(), 0), deg_to_rad(&d));
                }
            }
            GenKind::Cos { angle, den } if degrees => {
                let deg = match split_scaled_angle(angle) {
                    Some((t, th)) => {
                        let tv = pre.get(t).cloned().unwrap_or(Q::ZERO).to_big();
                        let d = if th == PI_NAME {
                            BigRational::from_integer(180.into())
                        } else {
                            deg_of.get(th).cloned().unwrap_or_default()
                        };
                        tv * d
                    }
                    None => deg_of.get(angle).cloned().unwrap_or_default(),
                };
                let base = &deg / BigRational::from_integer((*den).into());
                if !super::trig::in_radical_family(&base) {
                    return Err(ExactError::PointAngleNotRadical);
                }
                let (c, s) = super::trig::cos_sin_degrees(ctx, &base)?;
                pt.images.insert(v, c);
                if let Some(sv) = gens
                    .iter()
                    .position(|h| matches!(&h.kind, GenKind::Sin { cos, .. } if *cos == v))
                {
                    pt.images.insert(sv as Var, s);
                    done[sv] = true;
                }
                pt.angles.insert((angle.clone(), *den), deg_to_rad(&deg));
            }
            GenKind::Free | GenKind::AngleValue { .. } => {
                let q = match fixed.values.get(&g.name) {
                    Some(q) => q.clone(),
                    None => draw.value(),
                };
                // A component of a unit constraint takes its value with the constraint's
                // point; the value drawn for it is spent, so those drawn after it stay.
                if !in_unit.contains(&v) {
                    pt.images.insert(v, Poly::constant(q));
                }
            }
            GenKind::Cos { angle, den } => {
                let t = draw.circle();
                let t2 = t.mul(&t);
                let d = Q::ONE.add(&t2);
                let c = Q::ONE.sub(&t2).div(&d).unwrap_or(Q::ONE);
                let s = Q::int(2).mul(&t).div(&d).unwrap_or(Q::ZERO);
                pt.images.insert(v, Poly::constant(c.clone()));
                if let Some(sv) = gens
                    .iter()
                    .position(|h| matches!(&h.kind, GenKind::Sin { cos, .. } if *cos == v))
                {
                    pt.images.insert(sv as Var, Poly::constant(s.clone()));
                    done[sv] = true;
                }
                let base = q_to_f64(&s).atan2(q_to_f64(&c));
                pt.angles.insert((angle.clone(), *den), base * *den as f64);
            }
            GenKind::Sin { .. } => {
                // Reached only if the cosine was not created first, which cannot happen.
                return Err(ExactError::Internal(InternalError::SineWithoutCosine));
            }
            GenKind::Unit { others } if fixed.units.contains_key(&v) => {
                let vals = fixed.units.get(&v).cloned().unwrap_or_default();
                if vals.len() != others.len() + 1 {
                    return Err(ExactError::Internal(InternalError::UnitPointLength));
                }
                for (o, x) in others.iter().chain(std::iter::once(&v)).zip(vals) {
                    pt.images.insert(*o, Poly::constant(x));
                    done[*o as usize] = true;
                }
            }
            GenKind::Unit { others } => {
                let n = others.len();
                let a: Vec<Q> = (0..n).map(|_| draw.value()).collect();
                let mut s2 = Q::ZERO;
                for x in &a {
                    s2 = s2.add(&x.mul(x));
                }
                let d = Q::ONE.add(&s2);
                for (k, o) in others.iter().enumerate() {
                    let val = Q::int(2).mul(&a[k]).div(&d).unwrap_or(Q::ZERO);
                    pt.images.insert(*o, Poly::constant(val));
                }
                let mut last = Q::ONE.sub(&s2).div(&d).unwrap_or(Q::ZERO);
                if matches!(sample, Sample::Poles(_)) && poles.range(0, 1) == 1 {
                    last = last.neg();
                }
                pt.images.insert(v, Poly::constant(last));
            }
            // Numbers: never sampled (the fixed base angle's cosine and sine included).
            GenKind::NumRadical
            | GenKind::Cyclo { .. }
            | GenKind::FixedCos { .. }
            | GenKind::FixedSin { .. } => {}
            // A root of a number in π (`√π`) is a number: it keeps its value.
            GenKind::SymRadical if g.rel.as_ref().is_some_and(|r| ctx.is_pi_numeric(r)) => {}
            GenKind::SymRadical => {
                let root = pt.root_image(ctx, g.rel.as_ref())?;
                pt.images.insert(v, root);
            }
            GenKind::Sign => {
                let s = pt
                    .sign_of(ctx, v)?
                    .unwrap_or_else(|| signs.iter().find(|(w, _)| *w == v).map_or(1, |(_, s)| *s));
                pt.images.insert(v, Poly::int(s));
            }
        }
        done[i] = true;
    }
    pt.finish(&gens, ctx);
    Ok(pt)
}

impl Point {
    /// The value of `p` at this point, reduced in `ctx`.
    fn value_of(&self, ctx: &Ctx, p: &Poly) -> XResult<Poly> {
        ctx.reduce(&p.substitute(&|w| self.images.get(&w).cloned())?)
    }

    /// The image at this point of the square root of a symbolic `radicand` (`None` for the
    /// root of 0): the principal root of its value there, an error where the value is
    /// negative.
    pub(crate) fn root_image(&self, ctx: &Ctx, radicand: Option<&Poly>) -> XResult<Poly> {
        let val = match radicand {
            Some(r) => self.value_of(ctx, r)?,
            None => Poly::zero(),
        };
        if ctx.sign(&val)? < 0 {
            return Err(ExactError::NegativeRadicandAtPoint);
        }
        ctx.sqrt_numeric(&val)
    }

    /// The value at this point of the unknown sign `v`: the sign of the root it was written
    /// for (over its denominator, if any), evaluated at the point, so that the exact values at
    /// a witness are the principal roots, as in `f64`. `None` for a sign tied to no root.
    /// Every point, drawn or a natural candidate, takes an unknown sign's value from here.
    pub(crate) fn sign_of(&self, ctx: &Ctx, v: Var) -> XResult<Option<i64>> {
        let Some((root, den)) = ctx.sign_root(v) else {
            return Ok(None);
        };
        let sr = ctx.sign(&self.value_of(ctx, &root)?)?;
        let sd = match &den {
            Some(d) => ctx.sign(&self.value_of(ctx, d)?)?,
            None => 1,
        };
        Ok(Some(if sr * sd < 0 { -1 } else { 1 }))
    }

    /// Records the readable assignments of the images, in generator order (unknown signs and
    /// symbolic radicals are not shown: they follow from the others), and the context the
    /// images live in.
    pub(crate) fn finish(&mut self, gens: &[super::ctx::Gen], ctx: &Rc<Ctx>) {
        for (i, g) in gens.iter().enumerate() {
            if let Some(p) = self.images.get(&(i as Var)) {
                if matches!(g.kind, GenKind::Sign | GenKind::SymRadical) {
                    continue;
                }
                // The value of an inverse function follows from its angle's.
                if matches!(&g.kind, GenKind::AngleValue { angle } if super::inverse::is_inverse_name(angle))
                {
                    continue;
                }
                self.shown.push((g.name.clone(), ctx.display(p)));
            }
        }
        self.ctx = Some(ctx.clone());
    }

    /// The exact value of `x` at this point.
    pub fn eval(&self, x: &Ex) -> Ex {
        match &self.ctx {
            Some(c) => super::ex::with_ctx(c, || {
                x.rehome(c).substitute(&|v| self.images.get(&v).cloned())
            }),
            None => x.substitute(&|v| self.images.get(&v).cloned()),
        }
    }

    /// Whether `x` is certainly nonzero at this point: a nonzero number, or (at a point in
    /// degrees) a nonzero polynomial in the π generator whose coefficients are numbers, which is
    /// nonzero because π is transcendental.
    pub fn nonzero(&self, x: &Ex) -> bool {
        use crate::scalar::Scalar;
        let v = self.eval(x);
        match v.zero_status() {
            Some(false) => return true,
            Some(true) => return false,
            None => {}
        }
        let Some(ctx) = self.ctx.as_ref() else {
            return false;
        };
        let (Some(num), Some(den)) = (v.num(), v.den()) else {
            return false;
        };
        if v.err().is_some() || num.is_zero() || ctx.has_fixed(num) || ctx.has_fixed(den) {
            return false;
        }
        let gens = ctx.gens();
        let ok = |p: &Poly| {
            p.vars().into_iter().all(|w| {
                matches!(
                    gens.get(w as usize).map(|g| &g.kind),
                    Some(GenKind::NumRadical | GenKind::Cyclo { .. })
                ) || matches!(gens.get(w as usize).map(|g| &g.kind), Some(GenKind::AngleValue { angle }) if angle == PI_NAME)
            })
        };
        if ok(num) && ok(den) {
            return true;
        }
        // A root of a number in π (`√π`): the sign of a certified enclosure.
        ctx.is_pi_numeric(num) && ctx.is_pi_numeric(den) && matches!(v.sign(), Ok(s) if s != 0)
    }

    /// The `f64` value of generator `v` at this point.
    pub fn f64_of(&self, ctx: &Ctx, v: Var) -> f64 {
        self.images.get(&v).map_or(f64::NAN, |p| ctx.to_f64(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scalar::Scalar;
    use std::collections::HashSet;

    #[test]
    fn points_in_degrees_are_real_angles() {
        // θ as a number beside its base, and the scaled angle t·θ: every point puts θ at a
        // rational number of degrees, its radian value a multiple of π, and t·θ at t times θ.
        let ctx = Rc::new(Ctx::new());
        let (c, _) = ctx.angle_base("θ", 2).unwrap();
        let theta = ctx.angle_value("θ").unwrap();
        let t = ctx.free("t").unwrap();
        let (ct, st) = ctx
            .angle_base(&crate::exact::ctx::scaled_angle_name("t", "θ"), 1)
            .unwrap();
        let mut checked = 0;
        for attempt in 0..20 {
            let Ok(pt) = choose_point(&ctx, Sample::Random(attempt), &[]) else {
                continue;
            };
            let pctx = pt.ctx.clone().unwrap();
            let rad = pt.angles[&("θ".to_string(), 0)];
            let tv = pctx.to_f64(&pt.images[&t]);
            let f = |v: Var| pctx.to_f64(&pt.images[&v]);
            assert!((f(c) - (rad / 2.0).cos()).abs() < 1e-12);
            assert!((f(ct) - (tv * rad).cos()).abs() < 1e-12);
            assert!((f(st) - (tv * rad).sin()).abs() < 1e-12);
            // θ in radians is (degrees/180) π, with π the π generator.
            let img = &pt.images[&theta];
            let pi = pctx.angle_value(PI_NAME).unwrap();
            let k = img.div_exact(&Poly::var(pi)).unwrap();
            assert!((pctx.to_f64(&k) * std::f64::consts::PI - rad).abs() < 1e-12);
            checked += 1;
        }
        assert!(checked > 5, "{checked}");
    }

    #[test]
    fn an_unknown_sign_is_the_sign_of_its_factor_at_the_point() {
        // sign(x - y) is an unknown sign σ; at every point σ is the sign of x - y there.
        let ctx = Rc::new(Ctx::new());
        let x = ctx.free("x").unwrap();
        let y = ctx.free("y").unwrap();
        let f = Poly::var(x).sub(&Poly::var(y));
        let sign = ctx.sign_poly(&f).unwrap();
        let sigma = ctx.signs_in(&sign)[0];
        let mut seen = HashSet::new();
        for attempt in 0..20 {
            let pt = choose_point(&ctx, Sample::Random(attempt), &[]).unwrap();
            let pctx = pt.ctx.clone().unwrap();
            let d = pctx.to_f64(&pt.images[&x]) - pctx.to_f64(&pt.images[&y]);
            if d == 0.0 {
                continue;
            }
            let s = pt.sign_of(&pctx, sigma).unwrap();
            assert_eq!(s, Some(if d < 0.0 { -1 } else { 1 }), "attempt {attempt}");
            assert_eq!(pt.images[&sigma], Poly::int(s.unwrap()));
            seen.insert(s);
        }
        assert_eq!(seen.len(), 2, "both signs occur: {seen:?}");
    }

    #[test]
    fn points_satisfy_the_relations() {
        let ctx = Rc::new(Ctx::new());
        let (c, s) = ctx.angle_base("θ", 2).unwrap();
        let u: Vec<Var> = ["u_x", "u_y", "u_z"]
            .iter()
            .map(|n| ctx.free(n).unwrap())
            .collect();
        assert!(ctx.impose_unit(&u).unwrap());
        for attempt in 0..10 {
            let pt = choose_point(&ctx, Sample::Random(attempt), &[]).unwrap();
            let one = Ex::gen(&ctx, c) * Ex::gen(&ctx, c) + Ex::gen(&ctx, s) * Ex::gen(&ctx, s);
            assert_eq!(pt.eval(&one).as_rational(), Some(Q::ONE));
            let mut n = Ex::zero();
            for v in &u {
                // Evaluate the squares through the free images, not the relation.
                let x = Ex::poly(&ctx, pt.images[v].clone());
                n = n + x.clone() * x;
            }
            assert_eq!(n.as_rational(), Some(Q::ONE));
        }
    }

    #[test]
    fn points_from_either_pole_are_on_the_sphere_and_give_the_constrained_component_both_signs() {
        let ctx = Rc::new(Ctx::new());
        let q: Vec<Var> = ["q_x", "q_y", "q_z", "q_w"]
            .iter()
            .map(|n| ctx.free(n).unwrap())
            .collect();
        assert!(ctx.impose_unit(&q).unwrap());
        let (mut random, mut poles) = (HashSet::new(), HashSet::new());
        for attempt in 0..40 {
            for (sample, signs) in [
                (Sample::Random(attempt), &mut random),
                (Sample::Poles(attempt), &mut poles),
            ] {
                let pt = choose_point(&ctx, sample, &[]).unwrap();
                let mut n = Ex::zero();
                for v in &q {
                    let x = Ex::poly(&ctx, pt.images[v].clone());
                    n = n + x.clone() * x;
                }
                assert_eq!(n.as_rational(), Some(Q::ONE), "{sample:?}");
                // The constrained component: the generator of the unit constraint.
                let gens = ctx.gens();
                let c = q
                    .iter()
                    .copied()
                    .find(|v| matches!(gens[*v as usize].kind, GenKind::Unit { .. }))
                    .unwrap();
                let w = pt.eval(&Ex::gen(&ctx, c)).sign().unwrap();
                signs.insert(w);
            }
        }
        // From one pole the constrained component is negative wherever the others are large;
        // from either pole it takes both signs.
        assert!(poles.contains(&1) && poles.contains(&-1), "{poles:?}");
        assert!(random.len() <= poles.len(), "{random:?} {poles:?}");
    }
}
