//! The audit's own reading of branches: `if C then A else B` and `sign`, `copysign`, `abs`,
//! `min`, `max`, `argmax`, `clamp`, evaluated at the audit's point. A condition is decided by the sign
//! of the difference of its sides (exact for `a + b π`, else by the enclosure); one the numbers
//! do not decide makes the audit abstain.

use super::eval::{Ev, Val};
use super::interval::Q;
use super::num::{Fail, Num};
use crate::lang::ast::{Cond, CondKind, Expr, Func, Rel};
use num_traits::Zero;

fn undecided<T>() -> Result<T, Fail> {
    Err(Fail::Skip(
        "a branch whose condition the audit's numbers do not decide".to_string(),
    ))
}

impl Ev<'_> {
    /// The sign of `a - b`, where decided.
    fn sign_of_difference(&self, a: &Num, b: &Num) -> Result<i32, Fail> {
        match a.sub(b, self.p).sign() {
            Some(s) => Ok(s),
            None => undecided(),
        }
    }

    /// Whether a condition holds at the point.
    fn holds(&mut self, c: &Cond) -> Result<bool, Fail> {
        match &c.kind {
            CondKind::Rel { rel, lhs, rhs } => {
                let a = self.real(lhs)?;
                let b = self.real(rhs)?;
                let s = self.sign_of_difference(&a, &b)?;
                Ok(match rel {
                    Rel::Lt => s < 0,
                    Rel::Le => s <= 0,
                    Rel::Gt => s > 0,
                    Rel::Ge => s >= 0,
                    Rel::Eq => s == 0,
                    Rel::Ne => s != 0,
                    Rel::Sim => return undecided(),
                })
            }
            CondKind::Not(a) => Ok(!self.holds(a)?),
            CondKind::And(a, b) => Ok(self.holds(a)? && self.holds(b)?),
            CondKind::Or(a, b) => Ok(self.holds(a)? || self.holds(b)?),
        }
    }

    /// `if C then A else B` at the point.
    pub(super) fn if_value(&mut self, cond: &Cond, then: &Expr, els: &Expr) -> Result<Val, Fail> {
        if self.holds(cond)? {
            self.eval(then)
        } else {
            self.eval(els)
        }
    }

    /// A piecewise builtin at the point; `None` for any other builtin.
    pub(super) fn piecewise(&mut self, func: Func, args: &[Expr]) -> Option<Result<Val, Fail>> {
        let f = match func {
            Func::Sign
            | Func::Copysign
            | Func::Abs
            | Func::Min
            | Func::Max
            | Func::Argmax
            | Func::Clamp => func,
            _ => return None,
        };
        Some(self.piecewise_value(f, args))
    }

    fn piecewise_value(&mut self, f: Func, args: &[Expr]) -> Result<Val, Fail> {
        let p = self.p;
        let mut xs = Vec::with_capacity(args.len());
        for a in args {
            xs.push(self.real(a)?);
        }
        let zero = Num::rat(Q::zero(), p);
        let int = |n: i64| Num::rat(Q::from_integer(n.into()), p);
        let abs = |me: &Self, x: &Num| -> Result<Num, Fail> {
            Ok(if me.sign_of_difference(x, &zero)? >= 0 {
                x.clone()
            } else {
                x.neg()
            })
        };
        let v = match (f, xs.as_slice()) {
            (Func::Sign, [x]) => int(i64::from(self.sign_of_difference(x, &zero)?)),
            (Func::Abs, [x]) => abs(self, x)?,
            (Func::Copysign, [a, b]) => {
                let m = abs(self, a)?;
                if self.sign_of_difference(b, &zero)? >= 0 {
                    m
                } else {
                    m.neg()
                }
            }
            (Func::Min | Func::Max | Func::Argmax, [first, rest @ ..]) => {
                let mut best = first.clone();
                let mut at = 0i64;
                for (i, x) in rest.iter().enumerate() {
                    let s = self.sign_of_difference(x, &best)?;
                    let better = if f == Func::Min { s < 0 } else { s > 0 };
                    if better {
                        best = x.clone();
                        at = i as i64 + 1;
                    }
                }
                if f == Func::Argmax {
                    int(at)
                } else {
                    best
                }
            }
            // `min(max(x, lo), hi)`: raised to `lo`, then lowered to `hi`.
            (Func::Clamp, [x, lo, hi]) => {
                let raised = if self.sign_of_difference(x, lo)? < 0 {
                    lo.clone()
                } else {
                    x.clone()
                };
                if self.sign_of_difference(&raised, hi)? > 0 {
                    hi.clone()
                } else {
                    raised
                }
            }
            _ => {
                return Err(Fail::Skip(
                    "a call with the wrong number of arguments".to_string(),
                ))
            }
        };
        Ok(Val::Real(v))
    }
}
