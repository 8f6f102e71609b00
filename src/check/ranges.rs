//! Angle ranges (`assume 0° ≤ θ < 180°`): the range as data, its sign conditions at a base
//! `θ/d`, its constant angles, the common part of two ranges, membership and how it reads.
//! It names no other file of `check/`.

use crate::lang::eval::AngleVal;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

/// An angle range `lo ≤ θ ≤ hi` in force, its bounds as multiples of π (`hi - lo ≤ 2`).
#[derive(Clone, Debug)]
pub(super) struct RangeSrc {
    pub(super) angle: String,
    pub(super) lo: BigRational,
    pub(super) lo_strict: bool,
    pub(super) hi: BigRational,
    pub(super) hi_strict: bool,
    /// The lower bound was not written (`assume θ ≤ 90°`): `lo` is only the end of a made-up
    /// window of a full turn, and bounds nothing.
    pub(super) lo_unbounded: bool,
    /// The upper bound was not written (`assume θ > 0°`): `hi` is only the end of a made-up
    /// window of a full turn, and bounds nothing.
    pub(super) hi_unbounded: bool,
    /// The line of the range.
    pub(super) line: usize,
}

/// What a [`RangeCond`] says is non-negative (positive when strict).
#[derive(Clone, Debug, PartialEq)]
pub(super) enum CondKind {
    /// `sin(angle)`.
    Sin,
    /// `cos(angle) - cos(k π)`.
    CosAbove(BigRational),
    /// `1 - cos(angle)`: strict, it removes the single point `angle = 0` (modulo 360°).
    OneMinusCos,
}

/// One sign condition of a range at a base `θ/d`: `sin(angle) ≥ 0`; for an arc wider than a
/// half turn, `cos(angle) - cos(k π) ≥ 0`; and `1 - cos(angle) > 0` for a strict end that the
/// others cannot exclude alone.
#[derive(Clone, Debug)]
pub(super) struct RangeCond {
    pub(super) angle: AngleVal,
    pub(super) kind: CondKind,
    pub(super) strict: bool,
    pub(super) label: String,
}

/// A multiple of π in degrees, as text (`45°`, `22.5°`, `100/3°`).
pub(super) fn degrees_text(r: &BigRational) -> String {
    let d = r * BigRational::from_integer(BigInt::from(180));
    if d.is_integer() {
        return format!("{}°", d.numer());
    }
    // A terminating decimal with at most four digits after the point.
    for k in 1..=4u32 {
        let s = &d * BigRational::from_integer(BigInt::from(10u32.pow(k)));
        if s.is_integer() {
            let n = s.numer().abs();
            let p = 10u64.pow(k);
            let (i, f) = (&n / BigInt::from(p), &n % BigInt::from(p));
            let sign = if d.is_negative() { "-" } else { "" };
            return format!("{sign}{i}.{:0w$}°", f, w = k as usize);
        }
    }
    format!("{}/{}°", d.numer(), d.denom())
}

impl RangeSrc {
    /// The sign conditions on the base `φ = θ/d`: the range fixes `θ` within `[lo, hi]`
    /// modulo `360° · d` (the period of the statement's functions of `θ`), that is
    /// `φ ∈ [a, b] = [lo/d, hi/d]` modulo 360°. The closed arc: one of at most a half turn is
    /// the intersection of two half circles, `sin(φ - a) ≥ 0` and `sin(b - φ) ≥ 0`; a wider
    /// one (only at `d = 1`) is `cos(φ - m) ≥ cos(w/2)` about its midpoint `m`, `w` its
    /// width. A strict end `e` removes the one point `φ = e`: where making a condition strict
    /// removes that point and no other of the arc (the ends of a narrower arc, both ends of a
    /// half turn or of a wider arc together), the condition is made strict; otherwise the
    /// strict condition `1 - cos(φ - e) > 0` is added. Of a full turn, whose ends are the same
    /// point, that point is removed only when both ends are strict. A one-sided range (a
    /// bound not written) gives no condition: a real `θ > 0°` takes every angle.
    pub(super) fn conditions(&self, d: u32) -> Vec<RangeCond> {
        // Wider than a full turn (two ranges of one angle together, `θ > 0°` and
        // `θ < 720°`): no condition, as for a one-sided range.
        let wide = &self.hi - &self.lo > BigRational::from_integer(BigInt::from(2));
        if self.lo_unbounded || self.hi_unbounded || d == 0 || wide {
            return Vec::new();
        }
        let dd = BigRational::from_integer(BigInt::from(d));
        let a = &self.lo / &dd;
        let b = &self.hi / &dd;
        let w = &b - &a;
        let coef = BigRational::one() / &dd;
        let base = if d == 1 {
            self.angle.clone()
        } else {
            format!("{}/{d}", self.angle)
        };
        let term = |k: BigRational| -> std::collections::BTreeMap<String, BigRational> {
            [(self.angle.clone(), k)].into_iter().collect()
        };
        // `φ - c` as text.
        let shifted = |c: &BigRational| {
            if c.is_zero() {
                base.clone()
            } else if c.is_negative() {
                format!("{base} + {}", degrees_text(&-c.clone()))
            } else {
                format!("{base} - {}", degrees_text(c))
            }
        };
        // `1 - cos(φ - e) > 0`: φ is not the end `e`.
        let not_at = |e: &BigRational| RangeCond {
            angle: AngleVal {
                terms: term(coef.clone()),
                pi: -e.clone(),
            },
            kind: CondKind::OneMinusCos,
            strict: true,
            label: format!("1 - cos({})", shifted(e)),
        };
        let half = BigRational::new(1.into(), 2.into());
        let one = BigRational::one();
        let two = BigRational::from_integer(BigInt::from(2));
        if w <= one {
            // Exactly a half turn: both conditions are `sin(φ - a)`, whose strict form removes
            // both ends; with one strict end, the closed arc and that end removed alone.
            let mixed = w == one && self.lo_strict != self.hi_strict;
            let lo_label = if a.is_zero() {
                format!("sin({base})")
            } else if a == -half.clone() {
                format!("cos({base})")
            } else if a.is_negative() {
                format!("sin({base} + {})", degrees_text(&-a.clone()))
            } else {
                format!("sin({base} - {})", degrees_text(&a))
            };
            let hi_label = if b == half {
                format!("cos({base})")
            } else if b.is_zero() {
                format!("-sin({base})")
            } else {
                format!("sin({} - {base})", degrees_text(&b))
            };
            let mut out = vec![
                RangeCond {
                    angle: AngleVal {
                        terms: term(coef.clone()),
                        pi: -a.clone(),
                    },
                    kind: CondKind::Sin,
                    strict: self.lo_strict && !mixed,
                    label: lo_label,
                },
                RangeCond {
                    angle: AngleVal {
                        terms: term(-coef.clone()),
                        pi: b.clone(),
                    },
                    kind: CondKind::Sin,
                    strict: self.hi_strict && !mixed,
                    label: hi_label,
                },
            ];
            if mixed {
                out.push(not_at(if self.lo_strict { &a } else { &b }));
            }
            out
        } else if w >= two {
            // A full turn: its two ends are one point, removed only when both are strict.
            if self.lo_strict && self.hi_strict {
                vec![not_at(&a)]
            } else {
                Vec::new()
            }
        } else {
            let m = (&a + &b) * &half;
            let hw = &w * &half;
            let both = self.lo_strict && self.hi_strict;
            let mut out = vec![RangeCond {
                angle: AngleVal {
                    terms: term(coef.clone()),
                    pi: -m.clone(),
                },
                label: format!("cos({}) - cos({})", shifted(&m), degrees_text(&hw)),
                kind: CondKind::CosAbove(hw),
                strict: both,
            }];
            if !both && self.lo_strict {
                out.push(not_at(&a));
            }
            if !both && self.hi_strict {
                out.push(not_at(&b));
            }
            out
        }
    }

    /// The constant angles (multiples of π) that [`RangeSrc::conditions`] uses at base `θ/d`.
    pub(super) fn constants(&self, d: u32) -> Vec<BigRational> {
        self.conditions(d)
            .into_iter()
            .flat_map(|c| {
                let k = match c.kind {
                    CondKind::CosAbove(k) => Some(k),
                    _ => None,
                };
                std::iter::once(c.angle.pi).chain(k)
            })
            .collect()
    }

    /// The ranges `self` and `o` of one angle together, as real numbers: the greater lower
    /// bound and the smaller upper bound; `None` when no real number lies in both. Its line is
    /// the later one.
    pub(super) fn meet(&self, o: &RangeSrc) -> Option<RangeSrc> {
        let two = BigRational::from_integer(BigInt::from(2));
        let pick = |a: (&BigRational, bool, bool), b: (&BigRational, bool, bool), upper: bool| {
            // (value, strict, unbounded)
            match (a.2, b.2) {
                (true, true) => (a.0.clone(), false, true),
                (false, true) => (a.0.clone(), a.1, false),
                (true, false) => (b.0.clone(), b.1, false),
                (false, false) => {
                    let a_wins = if upper { a.0 < b.0 } else { a.0 > b.0 };
                    if a.0 == b.0 {
                        (a.0.clone(), a.1 || b.1, false)
                    } else if a_wins {
                        (a.0.clone(), a.1, false)
                    } else {
                        (b.0.clone(), b.1, false)
                    }
                }
            }
        };
        let (mut lo, lo_strict, lo_unbounded) = pick(
            (&self.lo, self.lo_strict, self.lo_unbounded),
            (&o.lo, o.lo_strict, o.lo_unbounded),
            false,
        );
        let (mut hi, hi_strict, hi_unbounded) = pick(
            (&self.hi, self.hi_strict, self.hi_unbounded),
            (&o.hi, o.hi_strict, o.hi_unbounded),
            true,
        );
        match (lo_unbounded, hi_unbounded) {
            (false, false) => {
                if lo > hi || (lo == hi && (lo_strict || hi_strict)) {
                    return None;
                }
            }
            // The made-up end of a one-sided range: a full turn from the bound.
            (true, false) => lo = &hi - &two,
            (false, true) => hi = &lo + &two,
            (true, true) => {}
        }
        Some(RangeSrc {
            angle: self.angle.clone(),
            lo,
            lo_strict: lo_strict && !lo_unbounded,
            hi,
            hi_strict: hi_strict && !hi_unbounded,
            lo_unbounded,
            hi_unbounded,
            line: self.line.max(o.line),
        })
    }

    /// Whether the angle `v` (a multiple of π) lies in the range as a real number.
    pub(super) fn contains(&self, v: &BigRational) -> bool {
        let above = self.lo_unbounded
            || (if self.lo_strict {
                v > &self.lo
            } else {
                v >= &self.lo
            });
        let below = self.hi_unbounded
            || (if self.hi_strict {
                v < &self.hi
            } else {
                v <= &self.hi
            });
        above && below
    }

    /// The range as written (`0° < θ ≤ 180°`, `θ > 0°`).
    pub(super) fn text(&self) -> String {
        let lo = degrees_text(&self.lo);
        let hi = degrees_text(&self.hi);
        let (l, h) = (
            if self.lo_strict { "<" } else { "≤" },
            if self.hi_strict { "<" } else { "≤" },
        );
        match (self.lo_unbounded, self.hi_unbounded) {
            (false, false) => format!("{lo} {l} {} {h} {hi}", self.angle),
            (false, true) => format!(
                "{} {} {lo}",
                self.angle,
                if self.lo_strict { ">" } else { "≥" }
            ),
            (true, false) => format!("{} {h} {hi}", self.angle),
            (true, true) => format!("{} is an angle", self.angle),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg(d: i64) -> BigRational {
        BigRational::new(BigInt::from(d), BigInt::from(180))
    }

    /// `lo ≤ θ ≤ hi` in degrees, `None` for a bound not written.
    fn range(lo: Option<(i64, bool)>, hi: Option<(i64, bool)>) -> RangeSrc {
        let (l, ls) = lo.unwrap_or((hi.map_or(0, |h| h.0) - 360, false));
        let (h, hs) = hi.unwrap_or((l + 360, false));
        RangeSrc {
            angle: "θ".into(),
            lo: deg(l),
            lo_strict: ls,
            hi: deg(h),
            hi_strict: hs,
            lo_unbounded: lo.is_none(),
            hi_unbounded: hi.is_none(),
            line: 1,
        }
    }

    /// The value of a condition where the base `θ/d` is `phi` degrees (a multiple of 15°, so
    /// the value is 0 or at least about 0.03 away from it: a tolerance tells them apart).
    fn value(c: &RangeCond, d: u32, phi: i64) -> f64 {
        let coef = c.angle.terms.get("θ").cloned().unwrap_or_default();
        let theta = BigRational::from_integer(BigInt::from(phi * i64::from(d)));
        let a = crate::num::rational_to_f64(
            &(coef * theta + &c.angle.pi * BigRational::from_integer(BigInt::from(180))),
        )
        .to_radians();
        match &c.kind {
            CondKind::Sin => a.sin(),
            CondKind::OneMinusCos => 1.0 - a.cos(),
            CondKind::CosAbove(k) => {
                a.cos() - (crate::num::rational_to_f64(k) * std::f64::consts::PI).cos()
            }
        }
    }

    /// Whether some real θ in the range has the base `θ/d = phi` modulo 360°.
    fn member(r: &RangeSrc, d: u32, phi: i64) -> bool {
        let lo = crate::num::rational_to_f64(&r.lo) * 180.0;
        let hi = crate::num::rational_to_f64(&r.hi) * 180.0;
        (-4..=4).any(|k: i64| {
            let t = ((phi + 360 * k) * i64::from(d)) as f64;
            let above = r.lo_unbounded || if r.lo_strict { t > lo } else { t >= lo };
            let below = r.hi_unbounded || if r.hi_strict { t < hi } else { t <= hi };
            above && below
        })
    }

    /// Every kind of arc (narrower than a half turn, a half turn, wider, a full turn, one-sided)
    /// with every kind of end: at every multiple of 15° of the base, the conditions hold exactly
    /// where an angle of the range has that base.
    #[test]
    fn conditions_are_the_range_at_every_base() {
        let ends = [(false, false), (true, false), (false, true), (true, true)];
        let arcs = [
            (0, 90),
            (0, 180),
            (-90, 90),
            (90, 270),
            (0, 270),
            (-45, 225),
            (0, 360),
        ];
        let mut cases = Vec::new();
        for (l, h) in arcs {
            for (ls, hs) in ends {
                cases.push(range(Some((l, ls)), Some((h, hs))));
            }
        }
        for b in [0, 90] {
            for s in [false, true] {
                cases.push(range(Some((b, s)), None));
                cases.push(range(None, Some((b, s))));
            }
        }
        for r in &cases {
            for d in [1u32, 2, 3] {
                let conds = r.conditions(d);
                if r.lo_unbounded || r.hi_unbounded {
                    assert!(conds.is_empty(), "a one-sided range gives no condition");
                }
                for phi in (-24..24).map(|k| 15 * k) {
                    let holds = conds.iter().all(|c| {
                        let v = value(c, d, phi);
                        if c.strict {
                            v > 1e-9
                        } else {
                            v > -1e-9
                        }
                    });
                    assert_eq!(
                        holds,
                        member(r, d, phi),
                        "{} at base θ/{d} = {phi}°: conditions {:?}",
                        r.text(),
                        conds.iter().map(|c| &c.label).collect::<Vec<_>>()
                    );
                }
            }
        }
    }
}
