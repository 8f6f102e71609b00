//! The angles of the inverse trigonometric functions (`atan2`, `asin`, `acos`, `atan`) as
//! names of angle terms: each value of such a function is an angle term whose name starts with
//! [`MARK`], so that the evaluator, the domains and the point search tell it from a declared
//! angle. Three forms:
//!
//! - `∠=d`: exactly `d` degrees (a rational number);
//! - `∠#n`: the `n`-th angle of one evaluation known only by its cosine and sine;
//! - `∠rule:c:o:θ`: the principal value of `rule` at the angle `A = c θ + o π` of the statement,
//!   whose cosine and sine (or the one the function reads) the function's arguments equal: its
//!   value at a point in degrees follows from θ's ([`Rule::fold`]), so witnesses can be found.
//!
//! The separator `·` of scaled angles never occurs in these names.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::Signed;

/// The first character of every inverse-function angle name.
const MARK: char = '∠';

/// Whether `name` is an angle term made by an inverse trigonometric function.
pub fn is_inverse_name(name: &str) -> bool {
    name.starts_with(MARK)
}

/// The principal value rule of an inverse function, as a function of an angle `A` (in
/// degrees) with the cosine and sine the function reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// `atan2` (and `atan`): `A` moved by whole turns into `(-180°, 180°]`.
    Atan2,
    /// `asin`: the angle of `[-90°, 90°]` with the sine of `A`.
    Asin,
    /// `acos`: the angle of `[0°, 180°]` with the cosine of `A`.
    Acos,
}

fn int(k: i64) -> BigRational {
    BigRational::from_integer(BigInt::from(k))
}

impl Rule {
    fn tag(self) -> &'static str {
        match self {
            Rule::Atan2 => "atan2",
            Rule::Asin => "asin",
            Rule::Acos => "acos",
        }
    }

    fn from_tag(t: &str) -> Option<Rule> {
        match t {
            "atan2" => Some(Rule::Atan2),
            "asin" => Some(Rule::Asin),
            "acos" => Some(Rule::Acos),
            _ => None,
        }
    }

    /// The principal value of the function at the angle `a` degrees.
    pub fn fold(self, a: &BigRational) -> BigRational {
        // Into (-180°, 180°] first.
        let turn = int(360);
        let mut r = a % &turn;
        if r > int(180) {
            r -= &turn;
        } else if r <= int(-180) {
            r += &turn;
        }
        match self {
            Rule::Atan2 => r,
            Rule::Acos => r.abs(),
            Rule::Asin => {
                if r > int(90) {
                    int(180) - r
                } else if r < int(-90) {
                    int(-180) - r
                } else {
                    r
                }
            }
        }
    }

    /// The pieces of the rule on the whole-turn window `n` (degrees): `(lo, lo open, hi, hi
    /// open, sign, shift)`, the value being `sign · A + shift` for `A` in the piece.
    fn pieces(self, n: &BigInt) -> Vec<(BigRational, bool, BigRational, bool, i64, BigRational)> {
        let base = BigRational::from_integer(n * BigInt::from(360));
        let at = |k: i64| &base + int(k);
        match self {
            Rule::Atan2 => vec![(at(-180), true, at(180), false, 1, -base.clone())],
            Rule::Acos => vec![
                (at(0), false, at(180), false, 1, -base.clone()),
                (at(-180), false, at(0), false, -1, base.clone()),
            ],
            Rule::Asin => vec![
                (at(-90), false, at(90), false, 1, -base.clone()),
                (at(90), false, at(270), false, -1, at(180)),
            ],
        }
    }

    /// Where every `A` of the range `[lo, hi]` (degrees; `lo_open`, `hi_open` for strict ends)
    /// lies in one piece of the rule: the value is then `sign · A + shift` (degrees) on the
    /// whole range.
    pub fn pinned(
        self,
        lo: &BigRational,
        lo_open: bool,
        hi: &BigRational,
        hi_open: bool,
    ) -> Option<(i64, BigRational)> {
        if lo > hi {
            return None;
        }
        let n0 = (lo / int(360)).floor().to_integer();
        for dn in [-1i64, 0, 1] {
            let n = &n0 + BigInt::from(dn);
            for (a, a_open, b, b_open, sign, shift) in self.pieces(&n) {
                let lo_in = *lo > a || (*lo == a && (!a_open || lo_open));
                let hi_in = *hi < b || (*hi == b && (!b_open || hi_open));
                if lo_in && hi_in {
                    return Some((sign, shift));
                }
            }
        }
        None
    }
}

/// The name of the angle of exactly `deg` degrees.
pub fn exact_name(deg: &BigRational) -> String {
    format!("{MARK}={deg}")
}

/// The name of the `n`-th angle of one evaluation known only by its cosine and sine.
pub fn symbolic_name(n: usize) -> String {
    format!("{MARK}#{n}")
}

/// The name of the principal value of `rule` at `c θ + o π`.
pub fn wrapped_name(rule: Rule, c: &BigRational, o: &BigRational, angle: &str) -> String {
    format!("{MARK}{}:{c}:{o}:{angle}", rule.tag())
}

/// What an inverse-function angle name stands for.
#[derive(Clone, Debug, PartialEq)]
pub enum Named {
    /// Exactly this many degrees.
    Exact(BigRational),
    /// Known only by its cosine and sine, in the evaluation that made it.
    Symbolic,
    /// The principal value of the rule at `c θ + o π`.
    Wrapped {
        /// The rule.
        rule: Rule,
        /// The coefficient `c` of the angle.
        coef: BigRational,
        /// The multiple `o` of π.
        offset: BigRational,
        /// The declared angle θ.
        angle: String,
    },
}

/// Reads an inverse-function angle name; `None` for any other name.
pub fn parse_name(name: &str) -> Option<Named> {
    let rest = name.strip_prefix(MARK)?;
    if let Some(d) = rest.strip_prefix('=') {
        return d.parse::<BigRational>().ok().map(Named::Exact);
    }
    if rest.starts_with('#') {
        return Some(Named::Symbolic);
    }
    let mut parts = rest.splitn(4, ':');
    let rule = Rule::from_tag(parts.next()?)?;
    let coef = parts.next()?.parse::<BigRational>().ok()?;
    let offset = parts.next()?.parse::<BigRational>().ok()?;
    let angle = parts.next()?.to_string();
    Some(Named::Wrapped {
        rule,
        coef,
        offset,
        angle,
    })
}

/// The value in degrees of a wrapped angle at a point where its angle θ is `theta` degrees.
pub fn wrapped_degrees(
    rule: Rule,
    coef: &BigRational,
    offset: &BigRational,
    theta: &BigRational,
) -> BigRational {
    rule.fold(&(coef * theta + offset * int(180)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn the_rules_fold_into_their_principal_ranges_ends_included() {
        let f = |r: Rule, d: i64| r.fold(&int(d));
        assert_eq!(f(Rule::Atan2, 180), int(180));
        assert_eq!(f(Rule::Atan2, -180), int(180));
        assert_eq!(f(Rule::Atan2, 360), int(0));
        assert_eq!(f(Rule::Atan2, -270), int(90));
        assert_eq!(f(Rule::Atan2, 270), int(-90));
        assert_eq!(f(Rule::Acos, -120), int(120));
        assert_eq!(f(Rule::Acos, 180), int(180));
        assert_eq!(f(Rule::Acos, 540), int(180));
        assert_eq!(f(Rule::Asin, 120), int(60));
        assert_eq!(f(Rule::Asin, -120), int(-60));
        assert_eq!(f(Rule::Asin, 270), int(-90));
        assert_eq!(f(Rule::Asin, 90), int(90));
    }

    #[test]
    fn a_range_pins_a_piece_only_when_it_lies_inside_one() {
        let p = |r: Rule, lo: i64, lo_open: bool, hi: i64, hi_open: bool| {
            r.pinned(&int(lo), lo_open, &int(hi), hi_open)
        };
        // (-180°, 180°] is atan2's own range; [-180°, 180°] is not (at -180° it gives 180°).
        assert_eq!(p(Rule::Atan2, -180, true, 180, false), Some((1, int(0))));
        assert_eq!(p(Rule::Atan2, -180, false, 180, false), None);
        assert_eq!(p(Rule::Atan2, 180, true, 540, false), Some((1, int(-360))));
        assert_eq!(p(Rule::Acos, 0, false, 180, false), Some((1, int(0))));
        assert_eq!(p(Rule::Acos, -180, false, 0, false), Some((-1, int(0))));
        assert_eq!(p(Rule::Acos, -90, false, 90, false), None);
        assert_eq!(p(Rule::Asin, 90, false, 270, false), Some((-1, int(180))));
        assert_eq!(p(Rule::Asin, 0, false, 180, true), None);
    }

    #[test]
    fn names_round_trip() {
        assert_eq!(
            parse_name(&exact_name(&q(-45, 2))),
            Some(Named::Exact(q(-45, 2)))
        );
        assert_eq!(parse_name(&symbolic_name(3)), Some(Named::Symbolic));
        let n = wrapped_name(Rule::Acos, &q(1, 2), &q(-1, 1), "θ");
        assert_eq!(
            parse_name(&n),
            Some(Named::Wrapped {
                rule: Rule::Acos,
                coef: q(1, 2),
                offset: q(-1, 1),
                angle: "θ".into()
            })
        );
        assert!(!n.contains('·'));
        assert_eq!(parse_name("θ"), None);
        assert_eq!(
            wrapped_degrees(Rule::Atan2, &q(1, 1), &q(0, 1), &int(360)),
            int(0)
        );
    }
}
