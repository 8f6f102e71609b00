//! The audit's numbers: an interval, and beside it the exact value `a + b π` when the value is
//! known in that form (rationals, π, degrees, sums and rational multiples of them, and the
//! rational cosines and sines of multiples of 30°), so that zero and signs of such values are
//! decided exactly.

use super::interval::{self, qadd, qmul, Iv, Prec, Q};
use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};

/// A real number as the audit knows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Num {
    /// A rigorous enclosure.
    pub iv: Iv,
    /// The exact value `a + b π`, when known.
    pub ex: Option<(Q, Q)>,
}

/// Why a computation stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum Fail {
    /// Something the audit does not evaluate (with why): the step is not audited.
    Skip(String),
    /// The enclosure is too wide to go on (a division by an interval around 0): a higher
    /// precision may do.
    Imprecise,
    /// A division by exactly 0 at the point.
    DivZero,
}

fn qi(n: i64) -> Q {
    Q::from_integer(BigInt::from(n))
}

impl Num {
    /// `a + b π` exactly.
    pub fn exact(a: Q, b: Q, p: Prec) -> Num {
        let iv = if b.is_zero() {
            Iv::point(a.clone())
        } else {
            Iv::point(a.clone()).add(&interval::pi(p).mul(&Iv::point(b.clone()), p), p)
        };
        Num {
            iv,
            ex: Some((a, b)),
        }
    }

    /// A rational.
    pub fn rat(a: Q, p: Prec) -> Num {
        Num::exact(a, Q::zero(), p)
    }

    /// π.
    pub fn pi(p: Prec) -> Num {
        Num::exact(Q::zero(), Q::one(), p)
    }

    /// A value known only by its enclosure.
    pub fn inexact(iv: Iv) -> Num {
        Num { iv, ex: None }
    }

    /// The rational value, when the number is one.
    pub fn as_rational(&self) -> Option<&Q> {
        match &self.ex {
            Some((a, b)) if b.is_zero() => Some(a),
            _ => None,
        }
    }

    /// The sign, when decided: exactly for `a + b π` (π is transcendental, so `a + b π = 0`
    /// only for `a = b = 0`), else by the enclosure.
    pub fn sign(&self) -> Option<i32> {
        match &self.ex {
            Some((a, b)) if b.is_zero() => Some(sgn(a)),
            Some((a, b)) if a.is_zero() => Some(sgn(b)),
            Some((a, b)) if sgn(a) == sgn(b) => Some(sgn(a)),
            _ => match self.iv.sign() {
                // An enclosure that is the point 0 of an inexact value would be exact.
                Some(0) if self.ex.is_none() => None,
                s => s,
            },
        }
    }

    /// `-x`.
    pub fn neg(&self) -> Num {
        Num {
            iv: self.iv.neg(),
            ex: self.ex.as_ref().map(|(a, b)| (-a, -b)),
        }
    }

    /// `x + y`.
    pub fn add(&self, o: &Num, p: Prec) -> Num {
        match (&self.ex, &o.ex) {
            (Some((a, b)), Some((c, d))) => Num::exact(qadd(a, c), qadd(b, d), p),
            _ => Num::inexact(self.iv.add(&o.iv, p)),
        }
    }

    /// `x - y`.
    pub fn sub(&self, o: &Num, p: Prec) -> Num {
        self.add(&o.neg(), p)
    }

    /// `x y`.
    pub fn mul(&self, o: &Num, p: Prec) -> Num {
        match (&self.ex, &o.ex) {
            (Some((a, b)), Some((c, d))) if b.is_zero() || d.is_zero() => {
                Num::exact(qmul(a, c), qadd(&qmul(a, d), &qmul(b, c)), p)
            }
            _ => Num::inexact(self.iv.mul(&o.iv, p)),
        }
    }

    /// `x / y`.
    pub fn div(&self, o: &Num, p: Prec) -> Result<Num, Fail> {
        if o.sign() == Some(0) {
            return Err(Fail::DivZero);
        }
        if let (Some((a, b)), Some(c)) = (&self.ex, o.as_rational()) {
            return Ok(Num::exact(a / c, b / c, p));
        }
        let r = o.iv.recip(p).ok_or(Fail::Imprecise)?;
        Ok(Num::inexact(self.iv.mul(&r, p)))
    }

    /// `x^n` for any integer `n`.
    pub fn powi(&self, n: i64, p: Prec) -> Result<Num, Fail> {
        if n.unsigned_abs() > 10_000 {
            return Err(Fail::Skip("a power above the 10,000th".into()));
        }
        let m = n.unsigned_abs() as u32;
        let v = if let Some(a) = self.as_rational() {
            Num::rat(pow_q(a, m), p)
        } else {
            Num::inexact(self.iv.powi(m, p))
        };
        if n < 0 {
            Num::rat(Q::one(), p).div(&v, p)
        } else {
            Ok(v)
        }
    }

    /// `|x|`.
    pub fn abs(&self) -> Num {
        match self.sign() {
            Some(s) if s >= 0 => self.clone(),
            Some(_) => self.neg(),
            None => Num::inexact(self.iv.abs()),
        }
    }

    /// The principal square root (`None` for a certainly negative number).
    pub fn sqrt(&self, p: Prec) -> Option<Num> {
        if let Some(a) = self.as_rational() {
            if a.is_negative() {
                return None;
            }
            if let Some(r) = interval::exact_sqrt(a) {
                return Some(Num::rat(r, p));
            }
        }
        interval::sqrt(&self.iv, p).map(Num::inexact)
    }

    /// `cos x` or `sin x`: exact at the multiples of 30° where they are rational.
    pub fn cos_sin(&self, cos: bool, p: Prec) -> Num {
        if let Some((a, b)) = &self.ex {
            // Whole turns off: b π modulo 2π.
            let two = qi(2);
            let turns = (b / &two).floor();
            if !turns.is_zero() {
                let b = b - &turns * &two;
                return Num::exact(a.clone(), b, p).cos_sin(cos, p);
            }
            if a.is_zero() {
                // x = b π: with j = 6 b, cos(j · 30°) and sin(j · 30°) = cos((3 - j) · 30°).
                let j = b * qi(6);
                if j.is_integer() {
                    let j = j.to_integer();
                    let j = if cos { j } else { BigInt::from(3) - j };
                    let r: i64 = (j % BigInt::from(12)).try_into().unwrap_or(0);
                    let table: [Option<(i64, i64)>; 12] = [
                        Some((1, 1)),
                        None,
                        Some((1, 2)),
                        Some((0, 1)),
                        Some((-1, 2)),
                        None,
                        Some((-1, 1)),
                        None,
                        Some((-1, 2)),
                        Some((0, 1)),
                        Some((1, 2)),
                        None,
                    ];
                    if let Some((n, d)) = table[r.rem_euclid(12) as usize] {
                        return Num::rat(Q::new(n.into(), d.into()), p);
                    }
                }
            }
        }
        Num::inexact(interval::cos_sin(&self.iv, cos, p))
    }
}

fn sgn(x: &Q) -> i32 {
    if x.is_positive() {
        1
    } else if x.is_negative() {
        -1
    } else {
        0
    }
}

fn pow_q(x: &Q, n: u32) -> Q {
    let mut acc = Q::one();
    let mut b = x.clone();
    let mut e = n;
    while e > 0 {
        if e & 1 == 1 {
            acc *= &b;
        }
        e >>= 1;
        if e > 0 {
            b = &b * &b;
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_values_decide_signs() {
        let p = Prec(64);
        let pi = Num::pi(p);
        let c = pi.cos_sin(true, p);
        assert_eq!(c.as_rational(), Some(&qi(-1)));
        assert_eq!(c.add(&Num::rat(qi(1), p), p).sign(), Some(0));
        let nine = Num::rat(qi(9), p);
        assert_eq!(pi.mul(&pi, p).sub(&nine, p).sign(), Some(1));
        let s = Num::exact(Q::zero(), Q::new(1.into(), 6.into()), p).cos_sin(false, p);
        assert_eq!(s.as_rational(), Some(&Q::new(1.into(), 2.into())));
    }
}
