//! Natural candidate points: the points a person tries first when looking for a counterexample
//! to an inequality, each checked exactly like any other witness.
//!
//! Every free symbol takes the boundary values of the order assumptions that bound it alone
//! (`0 ≤ λ ≤ 1` gives `0`, `1`, then the midpoint `1/2`), then `0, 1, 1/2, -1, 2, …`; every
//! angle base the rational points of the circle at `0°, 90°, -90°, 180°`, then `53.13…°`
//! (`(3/5, 4/5)`) and the like; every unit vector or quaternion the coordinate axes and their
//! opposites (so two unit quaternions are equal or antipodal), then a few points off the
//! axes. The candidates are combined in layers (every slot's first value, then every
//! combination of the first two, and so on), so that the simplest points come first; the
//! number of points is bounded. Square roots and unknown signs take their values at the
//! point, as in [`crate::exact::point`].

use super::scope::Checker;
use crate::exact::coeff::Q;
use crate::exact::ctx::{split_scaled_angle, PI_NAME};
use crate::exact::ctx::{Ctx, GenKind, XResult};
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::point::{
    choose_point_with, draw_key, needs_degrees, Fixed, Point, Ranges, Sample,
};
use crate::exact::poly::{Poly, Var};
use num_rational::BigRational;
use std::collections::HashSet;
use std::rc::Rc;

/// The most candidate points evaluated for one search.
pub(super) const CANDIDATE_POINTS: usize = 1500;
/// The most combinations enumerated (most of them skipped as already seen) for one search.
const CANDIDATE_STEPS: usize = 200_000;

/// What one slot of a point assigns.
enum Slot {
    /// A free symbol (or an angle used as a number).
    Free(Var, Vec<Q>),
    /// An angle base: its cosine and sine generators, the angle and the base denominator.
    Circle {
        cos: Var,
        sin: Option<Var>,
        angle: String,
        den: u32,
        values: Vec<(Q, Q)>,
    },
    /// The components of a unit vector or quaternion (the constrained one last).
    Unit(Vec<Var>, Vec<Vec<Q>>),
    /// At a point in degrees: an angle's value in degrees (its base, its value as a number and
    /// the scaled angles `t·θ` all follow from it).
    Degrees(String, Vec<BigRational>),
}

impl Slot {
    fn len(&self) -> usize {
        match self {
            Slot::Free(_, v) => v.len(),
            Slot::Circle { values, .. } => values.len(),
            Slot::Unit(_, v) => v.len(),
            Slot::Degrees(_, v) => v.len(),
        }
    }
}

fn q(n: i64, d: i64) -> Q {
    Q::ratio(n, d)
}

/// The values of a free symbol `v`: the roots of the order assumptions that are linear in `v`
/// alone, the midpoints between them, small values, and points near the roots.
fn free_values(v: Var, hyps: &[Poly], pi: Option<Var>) -> Vec<Q> {
    let mut roots: Vec<Q> = Vec::new();
    let mut near: Vec<Q> = Vec::new();
    // `a v + b π + c` (a bound in π, `x ≥ π`): rational values just outside the root's
    // enclosure from `333/106 < π < 355/113`, to two decimals and to integers.
    for h in hyps {
        let Some(p) = pi else {
            break;
        };
        let vars = h.vars();
        if vars.len() != 2 || !vars.contains(&p) || !vars.contains(&v) || h.total_degree() != 1 {
            continue;
        }
        let (mut a, mut b, mut c) = (Q::ZERO, Q::ZERO, Q::ZERO);
        for t in h.terms() {
            if t.is_constant() {
                c = t.coeff.clone();
            } else if t.exp(v) == 1 {
                a = t.coeff.clone();
            } else {
                b = t.coeff.clone();
            }
        }
        let hundred = BigRational::from_integer(100.into());
        for pb in [q(333, 106), q(355, 113)] {
            if let Some(r) = b.mul(&pb).add(&c).neg().div(&a) {
                let r = r.to_big();
                for x in [
                    (&r * &hundred).ceil() / &hundred,
                    (&r * &hundred).floor() / &hundred,
                    r.ceil(),
                    r.floor(),
                ] {
                    near.push(Q::from_big(x));
                }
            }
        }
    }
    for h in hyps {
        if h.vars() != vec![v] || h.total_degree() != 1 {
            continue;
        }
        let (mut a, mut b) = (Q::ZERO, Q::ZERO);
        for t in h.terms() {
            if t.is_constant() {
                b = t.coeff.clone();
            } else {
                a = t.coeff.clone();
            }
        }
        if let Some(r) = b.neg().div(&a) {
            if !roots.contains(&r) {
                roots.push(r);
            }
        }
    }
    let mut out: Vec<Q> = roots.clone();
    let half = q(1, 2);
    for (i, a) in roots.iter().enumerate() {
        for b in &roots[i + 1..] {
            out.push(a.add(b).mul(&half));
        }
    }
    let small = [
        (0, 1),
        (1, 1),
        (1, 2),
        (-1, 1),
        (2, 1),
        (-1, 2),
        (1, 4),
        (3, 4),
        (3, 1),
        (-2, 1),
        (1, 3),
        (2, 3),
        (3, 2),
        (-3, 1),
        (1, 10),
        (9, 10),
    ];
    out.extend(near);
    out.extend(small.iter().map(|&(n, d)| q(n, d)));
    for r in &roots {
        for (n, d) in [
            (1, 1),
            (-1, 1),
            (1, 2),
            (-1, 2),
            (1, 100),
            (-1, 100),
            (10, 1),
        ] {
            out.push(r.add(&q(n, d)));
        }
    }
    let mut seen = Vec::new();
    out.retain(|x| {
        if seen.contains(x) {
            false
        } else {
            seen.push(x.clone());
            true
        }
    });
    out
}

/// Rational points of the circle: the quarter turns, then stereographic parameters `t` with
/// `(cos, sin) = ((1 - t²)/(1 + t²), 2t/(1 + t²))`.
fn circle_values() -> Vec<(Q, Q)> {
    let mut out = vec![
        (Q::ONE, Q::ZERO),
        (Q::ZERO, Q::ONE),
        (Q::ZERO, Q::ONE.neg()),
        (Q::ONE.neg(), Q::ZERO),
    ];
    let ts = [
        (1, 2),
        (1, 3),
        (2, 1),
        (3, 1),
        (-1, 2),
        (-1, 3),
        (-2, 1),
        (-3, 1),
        (1, 10),
        (-1, 10),
        (9, 10),
        (11, 10),
        (10, 1),
        (-10, 1),
        (-9, 10),
        (-11, 10),
        (1, 5),
        (2, 3),
        (3, 2),
        (5, 1),
    ];
    for (n, d) in ts {
        let t = q(n, d);
        let t2 = t.mul(&t);
        let den = Q::ONE.add(&t2);
        let (Some(c), Some(s)) = (Q::ONE.sub(&t2).div(&den), Q::int(2).mul(&t).div(&den)) else {
            continue;
        };
        out.push((c, s));
    }
    out
}

/// Points of the unit sphere in `n` coordinates: the axes and their opposites, then points
/// with two coordinates `3/5, 4/5`, then the diagonal.
fn unit_values(n: usize) -> Vec<Vec<Q>> {
    let mut out = Vec::new();
    let unit = |k: usize, x: Q| {
        let mut v = vec![Q::ZERO; n];
        v[k] = x;
        v
    };
    for k in 0..n {
        out.push(unit(k, Q::ONE));
        out.push(unit(k, Q::ONE.neg()));
    }
    if n >= 2 {
        for k in 0..n {
            let mut v = vec![Q::ZERO; n];
            v[k] = q(3, 5);
            v[(k + 1) % n] = q(4, 5);
            out.push(v.clone());
            v[(k + 1) % n] = q(-4, 5);
            out.push(v);
        }
    }
    match n {
        4 => {
            out.push(vec![q(1, 2); 4]);
            out.push(vec![q(-1, 2), q(1, 2), q(1, 2), q(1, 2)]);
        }
        3 => {
            out.push(vec![q(2, 3), q(2, 3), q(1, 3)]);
            out.push(vec![q(-2, 3), q(2, 3), q(1, 3)]);
        }
        _ => {}
    }
    out
}

/// The natural values in degrees of an angle at a point in degrees: within its range `(lo, hi)`
/// (multiples of π) its ends, midpoint and quarter points and the multiples of 15° inside it;
/// without one, the quarter turns and the common angles. Points outside a strict end are
/// rejected later by the range test.
fn degree_values(range: Option<&(BigRational, BigRational)>) -> Vec<BigRational> {
    let int = |k: i64| BigRational::from_integer(k.into());
    let mut out: Vec<BigRational> = Vec::new();
    match range {
        Some((lo, hi)) => {
            let (l, h) = (lo * int(180), hi * int(180));
            let w = &h - &l;
            for (n, d) in [(1, 2), (1, 4), (3, 4), (0, 1), (1, 1), (1, 8), (7, 8)] {
                out.push(&l + &w * BigRational::new(n.into(), d.into()));
            }
            // Just inside the ends (3°, then 3/4°), for strict ends and narrow windows.
            for k in [
                BigRational::from_integer(3.into()),
                BigRational::new(3.into(), 4.into()),
            ] {
                if k < w {
                    out.push(&l + &k);
                    out.push(&h - &k);
                }
            }
            let mut k = (&l / int(15)).ceil();
            while &k * int(15) <= h && out.len() < 40 {
                out.push(&k * int(15));
                k += int(1);
            }
        }
        None => {
            for k in [
                0, 90, -90, 180, 45, -45, 30, 60, 135, -135, 120, -30, -60, 150, 270,
            ] {
                out.push(int(k));
            }
        }
    }
    let mut seen = Vec::new();
    out.retain(|x| {
        if seen.contains(x) {
            false
        } else {
            seen.push(x.clone());
            true
        }
    });
    out
}

/// The slots of a point in degrees: each angle (by name) its degrees, each free symbol its
/// values, each unit constraint its points.
fn degree_slots(ctx: &Ctx, hyps: &[Poly], ranges: &Ranges) -> Vec<Slot> {
    let gens = ctx.gens();
    let mut in_unit: HashSet<Var> = HashSet::new();
    for g in &gens {
        if let GenKind::Unit { others } = &g.kind {
            in_unit.extend(others.iter().cloned());
        }
    }
    let mut angles: Vec<String> = Vec::new();
    let add = |a: &str, angles: &mut Vec<String>| {
        if a != PI_NAME && !angles.iter().any(|b| b == a) {
            angles.push(a.to_string());
        }
    };
    let mut out = Vec::new();
    for (i, g) in gens.iter().enumerate() {
        let v = i as Var;
        match &g.kind {
            GenKind::Cos { angle, .. } => match split_scaled_angle(angle) {
                Some((_, th)) => add(th, &mut angles),
                None => add(angle, &mut angles),
            },
            GenKind::AngleValue { angle } if !crate::exact::inverse::is_inverse_name(angle) => {
                add(angle, &mut angles)
            }
            GenKind::Free if !in_unit.contains(&v) => {
                out.push(Slot::Free(v, free_values(v, hyps, ctx.lookup(PI_NAME))));
            }
            GenKind::Unit { others } => {
                let mut comps = others.clone();
                comps.push(v);
                let n = comps.len();
                out.push(Slot::Unit(comps, unit_values(n)));
            }
            _ => {}
        }
    }
    sort_slots(&mut out, &gens);
    angles.sort_by(|a, b| draw_key(a).cmp(&draw_key(b)));
    for a in angles {
        let vals = degree_values(ranges.get(&a));
        out.push(Slot::Degrees(a, vals));
    }
    out
}

/// The point in degrees with the values `choice` of `slots`.
fn build_degrees(
    base: &Rc<Ctx>,
    slots: &[Slot],
    choice: &[usize],
    ranges: &Ranges,
) -> XResult<Point> {
    let mut fixed = Fixed::default();
    let gens = base.gens();
    for (slot, &k) in slots.iter().zip(choice) {
        match slot {
            Slot::Free(v, vals) => {
                if let Some(g) = gens.get(*v as usize) {
                    fixed.values.insert(g.name.clone(), vals[k].clone());
                }
            }
            Slot::Degrees(a, vals) => {
                fixed.degrees.insert(a.clone(), vals[k].clone());
            }
            Slot::Unit(comps, vals) => {
                if let Some(last) = comps.last() {
                    fixed.units.insert(*last, vals[k].clone());
                }
            }
            Slot::Circle { .. } => {}
        }
    }
    choose_point_with(base, Sample::Grid(0), &[], ranges, &fixed)
}

/// The slots of the generators of `ctx`.
fn slots(ctx: &Ctx, hyps: &[Poly]) -> Vec<Slot> {
    let gens = ctx.gens();
    let mut in_unit: HashSet<Var> = HashSet::new();
    for g in &gens {
        if let GenKind::Unit { others } = &g.kind {
            in_unit.extend(others.iter().cloned());
        }
    }
    let mut out = Vec::new();
    for (i, g) in gens.iter().enumerate() {
        let v = i as Var;
        match &g.kind {
            GenKind::Free | GenKind::AngleValue { .. } if !in_unit.contains(&v) => {
                out.push(Slot::Free(v, free_values(v, hyps, None)));
            }
            GenKind::Cos { angle, den } => {
                let sin = gens
                    .iter()
                    .position(|h| matches!(&h.kind, GenKind::Sin { cos, .. } if *cos == v))
                    .map(|s| s as Var);
                out.push(Slot::Circle {
                    cos: v,
                    sin,
                    angle: angle.clone(),
                    den: *den,
                    values: circle_values(),
                });
            }
            GenKind::Unit { others } => {
                let mut comps = others.clone();
                comps.push(v);
                let n = comps.len();
                out.push(Slot::Unit(comps, unit_values(n)));
            }
            _ => {}
        }
    }
    sort_slots(&mut out, &gens);
    out
}

/// Puts `slots` in the order of their names ([`draw_key`]), so that the combinations are
/// enumerated in an order that does not depend on the order in which the generators arose
/// (the order of a step's sides).
fn sort_slots(slots: &mut [Slot], gens: &[crate::exact::ctx::Gen]) {
    let name = |s: &Slot| -> String {
        let of = |v: &Var| {
            gens.get(*v as usize)
                .map(|g| g.name.clone())
                .unwrap_or_default()
        };
        match s {
            Slot::Free(v, _) => of(v),
            Slot::Unit(comps, _) => comps.last().map(of).unwrap_or_default(),
            Slot::Circle { angle, .. } | Slot::Degrees(angle, _) => angle.clone(),
        }
    };
    slots.sort_by_cached_key(|s| {
        let n = name(s);
        let (base, k) = draw_key(&n);
        (base.to_string(), k)
    });
}

/// The point with the values `choice` of `slots`, in a fork of `base`.
fn build(base: &Rc<Ctx>, slots: &[Slot], choice: &[usize]) -> XResult<Point> {
    let ctx = Rc::new(base.fork());
    with_ctx(&ctx.clone(), || {
        let mut pt = Point::default();
        for (slot, &k) in slots.iter().zip(choice) {
            match slot {
                Slot::Free(v, vals) => {
                    pt.images.insert(*v, Poly::constant(vals[k].clone()));
                }
                Slot::Circle {
                    cos,
                    sin,
                    angle,
                    den,
                    values,
                } => {
                    let (c, s) = &values[k];
                    pt.images.insert(*cos, Poly::constant(c.clone()));
                    if let Some(sv) = sin {
                        pt.images.insert(*sv, Poly::constant(s.clone()));
                    }
                    let f = |x: &Q| crate::exact::rational_to_f64(&x.to_big());
                    pt.angles
                        .insert((angle.clone(), *den), f(s).atan2(f(c)) * f64::from(*den));
                }
                Slot::Unit(comps, vals) => {
                    for (v, x) in comps.iter().zip(&vals[k]) {
                        pt.images.insert(*v, Poly::constant(x.clone()));
                    }
                }
                Slot::Degrees(..) => {}
            }
        }
        let gens = ctx.gens();
        for (i, g) in gens.iter().enumerate() {
            let v = i as Var;
            match &g.kind {
                GenKind::SymRadical if g.rel.as_ref().is_some_and(|r| ctx.is_pi_numeric(r)) => {}
                GenKind::SymRadical => {
                    let root = pt.root_image(&ctx, g.rel.as_ref())?;
                    pt.images.insert(v, root);
                }
                GenKind::Sign => {
                    // Principal roots, as at every point; a sign tied to no root is `+1`.
                    let s = pt.sign_of(&ctx, v)?.unwrap_or(1);
                    pt.images.insert(v, Poly::int(s));
                }
                _ => {}
            }
        }
        pt.finish(&gens, &ctx);
        Ok(pt)
    })
}

impl Checker<'_> {
    /// The first natural candidate point (see the module) that satisfies every assumption in
    /// force (the side conditions `nonzero` too) and `accept`; at most [`CANDIDATE_POINTS`]
    /// points are tried.
    pub(super) fn candidate_point(
        &self,
        nonzero: &[Poly],
        accept: &dyn Fn(&Point) -> bool,
    ) -> Option<Point> {
        let ctx = &self.sec.ctx;
        let hyps: Vec<Poly> = self.sec.order.iter().map(|h| h.poly.clone()).collect();
        // Where angles are numbers, π is a number or angles are scaled, every candidate is a
        // point in degrees: θ, its cosine and sine and `t·θ` take one real angle's values.
        let ranges = self.range_bounds();
        let degrees = needs_degrees(&ctx.gens());
        let slots = if degrees {
            degree_slots(ctx, &hyps, &ranges)
        } else {
            slots(ctx, &hyps)
        };
        if slots.is_empty() {
            return None;
        }
        let longest = slots.iter().map(Slot::len).max().unwrap_or(0);
        let mut tried = 0usize;
        let mut steps = 0usize;
        for level in 1..=longest {
            // Every combination with indices below `level`, at least one of them `level - 1`.
            let widths: Vec<usize> = slots.iter().map(|s| s.len().min(level)).collect();
            if widths.contains(&0) {
                return None;
            }
            let mut choice = vec![0usize; slots.len()];
            loop {
                steps += 1;
                if steps > CANDIDATE_STEPS || tried >= CANDIDATE_POINTS {
                    return None;
                }
                if crate::budget::check().is_err() {
                    return None;
                }
                let new = choice.iter().any(|&k| k + 1 == level);
                if new {
                    tried += 1;
                    let built = if degrees {
                        with_ctx(ctx, || build_degrees(ctx, &slots, &choice, &ranges))
                    } else {
                        build(ctx, &slots, &choice)
                    };
                    if let Ok(pt) = built {
                        let ok_conds = nonzero
                            .iter()
                            .all(|c| with_ctx(ctx, || pt.nonzero(&Ex::poly(ctx, c.clone()))));
                        if ok_conds
                            && self.point_in_ranges(&pt)
                            && self.order_holds_at(&pt)
                            && accept(&pt)
                        {
                            return Some(pt);
                        }
                    }
                }
                // The next combination (an odometer over `widths`).
                let mut i = 0;
                loop {
                    if i == choice.len() {
                        break;
                    }
                    choice[i] += 1;
                    if choice[i] < widths[i] {
                        break;
                    }
                    choice[i] = 0;
                    i += 1;
                }
                if i == choice.len() {
                    break;
                }
            }
        }
        None
    }
}
