//! Witnesses and floats: points of the assumption set, the exact witness of a refutation with
//! its residual, and the `f64` evaluation reported beside every verdict.

use super::fmt::{fmt_f64, show_components};
use super::scope::Checker;
use super::sides::{align, Sides};
use super::trace::*;
use crate::exact::ctx::GenKind;
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::point::{choose_point_in_ranges, Point, Sample};
use crate::exact::poly::{Poly, Var};
use crate::lang::ast::{Expr, Rel};
use crate::lang::domain::F64Domain;
use crate::lang::eval::{Domain, Evaluator, Value};

/// How many random points are tried for a witness before the systematic search.
const WITNESS_TRIES: u64 = 40;
/// How many points of the systematic search (small integers and halves, zero first) follow.
const GRID_TRIES: u64 = 80;
/// How many further random points, with larger values, follow the systematic search.
const WIDE_TRIES: u64 = 40;
/// How many points with angle bases on a finer grid of the circle come last.
const FINE_TRIES: u64 = 40;

/// The samples a witness is looked for among, from attempt `start`: random small rationals
/// first (the points traces have always shown), then a systematic search over small integers
/// and halves with zero first (a trivial witness such as `u = 0` is found there), then random
/// rationals of growing size, and last angle bases on a finer grid of the circle, for ranges
/// that leave a base only a narrow window.
pub(super) fn witness_samples(start: u64) -> impl Iterator<Item = Sample> {
    let random = (start..start + WITNESS_TRIES).map(Sample::Random);
    let grid = (0..GRID_TRIES).map(Sample::Grid);
    let wide = (start + WITNESS_TRIES..start + WITNESS_TRIES + WIDE_TRIES).map(Sample::Random);
    let fine = (start..start + FINE_TRIES).map(Sample::Fine);
    random.chain(grid).chain(wide).chain(fine)
}

impl Checker<'_> {
    /// A point satisfying the assumptions (and the nonzero conditions), with its attempt.
    pub(super) fn good_point(
        &self,
        signs: &[(Var, i64)],
        nonzero: &[Poly],
        start: u64,
        accept: &dyn Fn(&Point) -> bool,
    ) -> Option<Point> {
        self.good_point_among(&mut witness_samples(start), signs, nonzero, accept)
    }

    /// The first point of `samples` that satisfies the assumptions (and the nonzero
    /// conditions) and `accept`; the samples tried are consumed, so that a caller drawing
    /// several points goes on where the last one was found.
    pub(super) fn good_point_among(
        &self,
        samples: &mut dyn Iterator<Item = Sample>,
        signs: &[(Var, i64)],
        nonzero: &[Poly],
        accept: &dyn Fn(&Point) -> bool,
    ) -> Option<Point> {
        let ctx = &self.sec.ctx;
        // Where a point in degrees puts each angle: into its narrowest two-sided range, else
        // into one period of its base past the bound of a one-sided range (a window only for
        // placing the point; the ranges themselves are checked below).
        let mut ranges = self.range_bounds();
        for r in &self.sec.ranges {
            if ranges.contains_key(&r.angle) || (r.lo_unbounded && r.hi_unbounded) {
                continue;
            }
            let d = self.dens.get(&r.angle).copied().unwrap_or(1).max(1);
            let period = num_rational::BigRational::from_integer((2 * i64::from(d)).into());
            let window = if r.hi_unbounded {
                (r.lo.clone(), &r.lo + &period)
            } else {
                (&r.hi - &period, r.hi.clone())
            };
            ranges.insert(r.angle.clone(), window);
        }
        for sample in samples {
            let Ok(pt) = with_ctx(ctx, || choose_point_in_ranges(ctx, sample, signs, &ranges))
            else {
                continue;
            };
            if !self.point_in_ranges(&pt) {
                continue;
            }
            let ok_conds = nonzero
                .iter()
                .all(|c| with_ctx(ctx, || pt.nonzero(&Ex::poly(ctx, c.clone()))));
            if ok_conds && self.order_holds_at(&pt) && accept(&pt) {
                return Some(pt);
            }
        }
        None
    }

    /// Whether, at a point in degrees, every angle itself (not only its base) lies in every
    /// range in force for it, strict ends strictly: `t θ` and θ as a number see the angle.
    pub(super) fn point_in_ranges(&self, pt: &Point) -> bool {
        let deg180 = num_rational::BigRational::from_integer(180.into());
        pt.degrees.iter().all(|(a, d)| {
            let v = d / &deg180;
            self.sec
                .ranges
                .iter()
                .filter(|r| &r.angle == a)
                .all(|r| r.contains(&v))
        })
    }

    pub(super) fn witness(
        &self,
        s: &Sides,
        signs: &[(Var, i64)],
        nonzero: &[Poly],
        rel: Rel,
    ) -> Option<(Witness, Point)> {
        let ctx = self.sec.ctx.clone();
        let differs = |pt: &Point| -> bool {
            with_ctx(&ctx, || {
                let d_nonzero = s
                    .lhs
                    .iter()
                    .zip(&s.rhs)
                    .any(|(a, b)| pt.nonzero(&(a.clone() - b.clone())));
                match rel {
                    Rel::Sim => {
                        d_nonzero
                            && s.lhs
                                .iter()
                                .zip(&s.rhs)
                                .any(|(a, b)| pt.nonzero(&(a.clone() + b.clone())))
                    }
                    _ => d_nonzero,
                }
            })
        };
        let pt = self.good_point(signs, nonzero, 0, &differs)?;
        let w = with_ctx(&ctx, || {
            let l: Vec<Ex> = s.lhs.iter().map(|a| pt.eval(a)).collect();
            let r: Vec<Ex> = s.rhs.iter().map(|a| pt.eval(a)).collect();
            let d: Vec<String> = l
                .iter()
                .zip(&r)
                .map(|(a, b)| (a.clone() - b.clone()).display())
                .collect();
            let mut residual = show_components(&d, s.shape);
            if rel == Rel::Sim {
                let p: Vec<String> = l
                    .iter()
                    .zip(&r)
                    .map(|(a, b)| (a.clone() + b.clone()).display())
                    .collect();
                residual = format!("{residual}; lhs + rhs = {}", show_components(&p, s.shape));
            }
            let point = self.relevant_point(&pt, s);
            let lhs = show_components(&l.iter().map(|x| x.display()).collect::<Vec<_>>(), s.shape);
            let rhs = show_components(&r.iter().map(|x| x.display()).collect::<Vec<_>>(), s.shape);
            Witness {
                angles: angles_of(&pt, &point, &self.sec.ranges),
                math: WitnessMath::of(&point, &lhs, &rhs, &residual),
                lhs,
                rhs,
                residual,
                point,
                exact_point: WitnessPoint::of(&pt),
            }
        });
        Some((w, pt))
    }

    /// The point's assignments restricted to the generators that occur in the two sides.
    pub(super) fn relevant_point(&self, pt: &Point, s: &Sides) -> Vec<(String, String)> {
        self.point_on(pt, &s.values())
    }

    /// The point's assignments restricted to the generators that occur in `values` (with
    /// those they bring along: the symbols under a square root, the other components of a unit
    /// constraint, an angle beside its scaled multiples).
    pub(super) fn point_on(&self, pt: &Point, values: &[&Ex]) -> Vec<(String, String)> {
        let mut used: Vec<Var> = Vec::new();
        for v in values {
            for p in [v.num(), v.den()].into_iter().flatten() {
                for x in p.vars() {
                    if !used.contains(&x) {
                        used.push(x);
                    }
                }
            }
        }
        let gens = self.sec.ctx.gens();
        // The symbols under a symbolic square root (and under the root an unknown sign stands
        // for) occur too, through it.
        let mut i = 0;
        while i < used.len() {
            let v = used[i];
            let mut more: Vec<Var> = Vec::new();
            if let Some(g) = gens.get(v as usize) {
                // The angle t·θ is t times θ: both are shown with it.
                if let GenKind::Cos { angle, .. } | GenKind::Sin { angle, .. } = &g.kind {
                    if let Some((t, th)) = crate::exact::ctx::split_scaled_angle(angle) {
                        for (j, h) in gens.iter().enumerate() {
                            let hit = match &h.kind {
                                GenKind::Free => h.name == t,
                                GenKind::Cos { angle, .. } | GenKind::AngleValue { angle } => {
                                    angle == th
                                }
                                _ => false,
                            };
                            if hit {
                                more.push(j as Var);
                            }
                        }
                    }
                }
                // The value of an inverse function at an angle follows from the angle: the angle
                // is shown instead.
                if let GenKind::AngleValue { angle } = &g.kind {
                    if let Some(crate::exact::inverse::Named::Wrapped { angle: th, .. }) =
                        crate::exact::inverse::parse_name(angle)
                    {
                        for (j, h) in gens.iter().enumerate() {
                            if matches!(&h.kind, GenKind::Cos { angle, .. } if *angle == th) {
                                more.push(j as Var);
                            }
                        }
                    }
                }
                if g.kind == GenKind::SymRadical {
                    if let Some(r) = &g.rel {
                        more.extend(r.vars());
                    }
                }
                if g.kind == GenKind::Sign {
                    if let Some((r, d)) = self.sec.ctx.sign_root(v) {
                        more.extend(r.vars());
                        if let Some(d) = d {
                            more.extend(d.vars());
                        }
                    }
                }
            }
            for m in more {
                if !used.contains(&m) {
                    used.push(m);
                }
            }
            i += 1;
        }
        // A unit constraint's eliminated component is shown with the others.
        let mut extra = Vec::new();
        for v in &used {
            if let Some(GenKind::Unit { others }) = gens.get(*v as usize).map(|g| &g.kind) {
                extra.extend(others.iter().copied());
            }
            if let Some(GenKind::Sin { cos, .. }) = gens.get(*v as usize).map(|g| &g.kind) {
                extra.push(*cos);
            }
        }
        used.extend(extra);
        let names: Vec<String> = used
            .iter()
            .filter_map(|v| gens.get(*v as usize))
            .filter(|g| {
                !matches!(
                    g.kind,
                    GenKind::NumRadical | GenKind::SymRadical | GenKind::Sign
                )
            })
            .map(|g| g.name.clone())
            .collect();
        let mut out: Vec<(String, String)> = pt
            .shown
            .iter()
            .filter(|(n, _)| names.contains(n))
            .cloned()
            .collect();
        // An angle that occurs only scaled (t·θ) is shown in degrees beside it.
        for v in &used {
            let Some(g) = gens.get(*v as usize) else {
                continue;
            };
            let GenKind::Cos { angle, .. } = &g.kind else {
                continue;
            };
            let Some((_, th)) = crate::exact::ctx::split_scaled_angle(angle) else {
                continue;
            };
            let shown = used.iter().any(|w| {
                matches!(gens.get(*w as usize).map(|h| &h.kind),
                    Some(GenKind::Cos { angle, .. } | GenKind::AngleValue { angle }) if angle == th)
            });
            if shown || out.iter().any(|(n, _)| n == th) || th == crate::exact::ctx::PI_NAME {
                continue;
            }
            if let Some(rad) = pt.angles.get(&(th.to_string(), 0)) {
                let deg = rad.to_degrees();
                let text = if (deg - deg.round()).abs() < 1e-9 {
                    format!("{}°", deg.round())
                } else {
                    format!("{deg:.2}°…")
                };
                out.push((th.to_string(), text.replace("-0°", "0°")));
            }
        }
        // Unknown signs are shown with their chosen value.
        for (i, g) in gens.iter().enumerate() {
            if g.kind == GenKind::Sign && used.contains(&(i as Var)) {
                if let Some(p) = pt.images.get(&(i as Var)) {
                    out.push((g.name.clone(), self.sec.ctx.display(p)));
                }
            }
        }
        out
    }

    pub(super) fn float_at(
        &self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        nonzero: &[Poly],
        rel: Rel,
        on: Option<&[&Ex]>,
    ) -> Option<FloatEval> {
        let pt = self.good_point(&[], nonzero, 0, &|_| true)?;
        let mut f = self.float_at_point(lhs_e, rhs_e, &pt, rel)?;
        // The point behind the numbers: the coordinates the exact values `on` depend on (the
        // sides, or the symbols a step decided without expanding reads; all the point's
        // coordinates when neither is at hand).
        f.at = FloatPoint::Sample(match on {
            Some(v) => self.point_on(&pt, v),
            None => pt.shown.clone(),
        });
        Some(f)
    }

    pub(super) fn float_at_point(
        &self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        pt: &Point,
        rel: Rel,
    ) -> Option<FloatEval> {
        let mut dom = F64Domain::at(&self.sec.ctx, pt);
        dom.dens = self.dens.clone();
        self.float_in(lhs_e, rhs_e, dom, rel)
    }

    /// Both sides in `f64` in the domain `dom` (the witness's), and the largest difference.
    pub(super) fn float_in(
        &self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        mut dom: F64Domain,
        rel: Rel,
    ) -> Option<FloatEval> {
        let l = Evaluator::new(&self.env, &mut dom).eval(lhs_e).ok()?;
        let r = Evaluator::new(&self.env, &mut dom).eval(rhs_e).ok()?;
        let (l, r) = match (l, r) {
            (Value::Branches(a), Value::Branches(b)) => {
                (a.into_iter().next()?.1, b.into_iter().next()?.1)
            }
            (Value::Branches(a), r) => (a.into_iter().next()?.1, r),
            (l, Value::Branches(b)) => (l, b.into_iter().next()?.1),
            (l, r) => (l, r),
        };
        // An angle against a number is that number in radians, as in the exact decision.
        let scaled = |a: &crate::lang::eval::AngleVal| {
            a.terms
                .keys()
                .any(|k| crate::exact::ctx::split_scaled_angle(k).is_some())
                || a.terms
                    .keys()
                    .any(|k| crate::exact::inverse::is_inverse_name(k))
        };
        let (l, r) = match (l, r) {
            (Value::Angle(a), Value::Angle(b)) if scaled(&a) || scaled(&b) => (
                Value::Scalar(dom.angle_scalar(&a).ok()?),
                Value::Scalar(dom.angle_scalar(&b).ok()?),
            ),
            (Value::Angle(a), r) if !matches!(r, Value::Angle(_) | Value::Angles(_)) => {
                (Value::Scalar(dom.angle_scalar(&a).ok()?), r)
            }
            (l, Value::Angle(b)) if !matches!(l, Value::Angle(_) | Value::Angles(_)) => {
                (l, Value::Scalar(dom.angle_scalar(&b).ok()?))
            }
            p => p,
        };
        let (x, y, shape) = align(l, r).ok()?;
        let dm = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let dp = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (a + b).abs())
            .fold(0.0, f64::max);
        // A side that is not a finite number (`NaN`, an infinity) has no difference to report:
        // `f64::max` would pass over a `NaN` and report the other components' difference.
        let finite = x.iter().chain(&y).all(|v| v.is_finite());
        let diff = if !finite {
            f64::NAN
        } else if rel == Rel::Sim {
            dm.min(dp)
        } else {
            dm
        };
        Some(FloatEval {
            at: FloatPoint::Witness,
            lhs: show_components(&x.iter().map(|v| fmt_f64(*v)).collect::<Vec<_>>(), shape),
            rhs: show_components(&y.iter().map(|v| fmt_f64(*v)).collect::<Vec<_>>(), shape),
            diff,
        })
    }
}

/// The angles whose cosine or sine a point shows, as angles in degrees: `("α", "-134.76°…")`.
pub(super) fn angles_of(
    pt: &Point,
    shown: &[(String, String)],
    ranges: &[super::ranges::RangeSrc],
) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for (key, _) in shown {
        let Some(rest) = key.strip_prefix("cos").or_else(|| key.strip_prefix("sin")) else {
            continue;
        };
        let arg = rest.trim().trim_start_matches('(').trim_end_matches(')');
        let (name, den) = match arg.rsplit_once('/') {
            Some((n, d)) => (n, d.parse::<u32>().unwrap_or(0)),
            None => (arg, 1),
        };
        if out.iter().any(|(n, _)| n == name) {
            continue;
        }
        let Some(rad) = pt.angles.get(&(name.to_string(), den)) else {
            continue;
        };
        let deg = in_ranges(rad.to_degrees(), den, name, ranges);
        let text = if (deg - deg.round()).abs() < 1e-9 {
            format!("{}°", deg.round())
        } else {
            format!("{deg:.2}°…")
        };
        out.push((name.to_string(), text.replace("-0°", "0°")));
    }
    out
}

/// The angle `deg` (degrees, as the point's base gives it) moved by whole periods `360° · den`
/// of its base into the ranges of `name` where it lies outside them (the base's values stay:
/// `-90°` under `0° ≤ θ < 270°` is shown as `270°`, `0°` under `θ > 0°` as `360°`). Only for
/// display.
fn in_ranges(deg: f64, den: u32, name: &str, ranges: &[super::ranges::RangeSrc]) -> f64 {
    const TOL: f64 = 1e-7;
    let mine: Vec<&super::ranges::RangeSrc> = ranges.iter().filter(|r| r.angle == name).collect();
    let to_deg = |r: &num_rational::BigRational| crate::num::rational_to_f64(r) * 180.0;
    let inside = |x: f64| {
        mine.iter().all(|r| {
            let (lo, hi) = (to_deg(&r.lo), to_deg(&r.hi));
            let above = r.lo_unbounded
                || if r.lo_strict {
                    x > lo + TOL
                } else {
                    x >= lo - TOL
                };
            let below = r.hi_unbounded
                || if r.hi_strict {
                    x < hi - TOL
                } else {
                    x <= hi + TOL
                };
            above && below
        })
    };
    if den == 0 || inside(deg) {
        return deg;
    }
    let period = 360.0 * f64::from(den);
    let lo = mine
        .iter()
        .filter(|r| !r.lo_unbounded)
        .map(|r| to_deg(&r.lo))
        .fold(f64::NEG_INFINITY, f64::max);
    let hi = mine
        .iter()
        .filter(|r| !r.hi_unbounded)
        .map(|r| to_deg(&r.hi))
        .fold(f64::INFINITY, f64::min);
    let first = if lo.is_finite() {
        deg + ((lo - TOL - deg) / period).ceil() * period
    } else if hi.is_finite() {
        deg + ((hi + TOL - deg) / period).floor() * period
    } else {
        return deg;
    };
    let step = if lo.is_finite() { period } else { -period };
    [first, first + step]
        .into_iter()
        .find(|x| inside(*x))
        .unwrap_or(deg)
}

#[cfg(test)]
mod tests {
    use super::in_ranges;
    use crate::check::ranges::RangeSrc;
    use crate::check::testing;
    use crate::exact::ex::with_ctx;
    use crate::lang::ast::Rel;
    use num_rational::BigRational;

    #[test]
    fn a_witness_is_a_point_where_the_sides_differ() {
        let src = "scalar x, y\nclaim x^2 = x\n";
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        let s = testing::claim(&file, 0);
        testing::enter(&mut ck, s.st);
        let sides = testing::sides(&mut ck, s.lhs, s.rhs);
        let (w, pt) = ck
            .witness(&sides, &[], &[], Rel::Eq)
            .expect("x² ≠ x at most points");
        let ctx = ck.sec.ctx.clone();
        let differ = with_ctx(&ctx, || {
            pt.nonzero(&(sides.lhs[0].clone() - sides.rhs[0].clone()))
        });
        assert!(
            differ,
            "the witness {:?} is not a point where they differ",
            w.point
        );
        // The reported point names only the symbols that occur.
        assert!(
            !w.point.is_empty() && w.point.iter().all(|(n, _)| n == "x"),
            "{:?}",
            w.point
        );
        assert_ne!(w.residual, "0");
    }

    #[test]
    fn no_witness_is_found_where_the_sides_agree() {
        let src = "scalar x, y\nclaim (x + y)^2 = x^2 + 2 x y + y^2\n";
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        let s = testing::claim(&file, 0);
        testing::enter(&mut ck, s.st);
        let sides = testing::sides(&mut ck, s.lhs, s.rhs);
        assert!(ck.witness(&sides, &[], &[], Rel::Eq).is_none());
        // Their floats agree at a sample point up to rounding.
        let f = ck
            .float_at(s.lhs, s.rhs, &[], Rel::Eq, Some(&sides.values()))
            .expect("a sample point");
        assert!(f.diff.is_finite() && f.diff < 1e-9, "{}", f.diff);
    }

    #[test]
    fn a_witness_satisfies_the_assumptions_in_force() {
        let src = "scalar x\nassume x ≥ 3\nclaim x^2 = 9\n";
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        let assume = &file.stmts[1];
        testing::enter(&mut ck, assume);
        let crate::lang::ast::StmtKind::Assume(crate::lang::ast::Assume::Order { expr, strict }) =
            &assume.kind
        else {
            panic!("an order assumption");
        };
        ck.assume_order(assume, expr, *strict);
        let s = testing::claim(&file, 0);
        testing::enter(&mut ck, s.st);
        let sides = testing::sides(&mut ck, s.lhs, s.rhs);
        let (w, pt) = ck
            .witness(&sides, &[], &[], Rel::Eq)
            .expect("x² ≠ 9 for x > 3");
        assert!(ck.order_holds_at(&pt), "{:?} breaks x ≥ 3", w.point);
    }

    #[test]
    fn an_angle_is_shown_inside_its_range() {
        let deg = |d: i64| BigRational::new(d.into(), 180.into());
        let range = RangeSrc {
            angle: "θ".into(),
            lo: deg(0),
            lo_strict: false,
            hi: deg(270),
            hi_strict: false,
            lo_unbounded: false,
            hi_unbounded: false,
            line: 1,
        };
        let ranges = [range];
        assert_eq!(in_ranges(-90.0, 1, "θ", &ranges), 270.0);
        assert_eq!(in_ranges(45.0, 1, "θ", &ranges), 45.0);
        // Where no period of the base lies in the range, the angle stays as it is.
        let mut open = ranges[0].clone();
        open.hi_strict = true;
        assert_eq!(in_ranges(-90.0, 1, "θ", &[open]), -90.0);
        // Another angle's ranges do not move it.
        assert_eq!(in_ranges(-90.0, 1, "φ", &ranges), -90.0);
    }
}
