//! The comparison of two flattened sides: normal forms component by component, for every
//! choice of the unknown signs (those the order assumptions decide fixed).

use super::scope::Checker;
use super::sides::{Outcome, Sides};
use crate::exact::ctx::ExactError;
use crate::exact::ex::Ex;
use crate::exact::poly::Var;
use crate::lang::ast::{Rel, RelKind};
use crate::lang::eval::DomainError;

impl Checker<'_> {
    /// Decides the relation on flattened sides: `=` (and `≠`) need every difference to vanish,
    /// `~` every difference or every sum, for each choice of the unknown signs.
    pub(super) fn compare(&self, s: &Sides, rel: Rel) -> Result<Outcome, DomainError> {
        // Sides that are the same normal forms component by component hold for every choice of
        // the signs, without forming their differences (which would copy both).
        if s.lhs.len() == s.rhs.len() && s.lhs.iter().zip(&s.rhs).all(|(a, b)| a.same_as(b)) {
            return Ok(Outcome::Holds);
        }
        let ctx = &self.sec.ctx;
        let diffs: Vec<Ex> = s
            .lhs
            .iter()
            .zip(&s.rhs)
            .map(|(a, b)| a.clone() - b.clone())
            .collect();
        // The sums are needed only for `~`; `=` and `≠` depend on the differences alone.
        let sums: Vec<Ex> = if rel.kind() == RelKind::UpToSign {
            s.lhs
                .iter()
                .zip(&s.rhs)
                .map(|(a, b)| a.clone() + b.clone())
                .collect()
        } else {
            Vec::new()
        };
        let mut signs: Vec<Var> = Vec::new();
        for d in diffs.iter().chain(sums.iter()) {
            if let Some(e) = d.err() {
                return Err(e.clone().into());
            }
            if let Some(n) = d.num() {
                for v in ctx.signs_in(n) {
                    if !signs.contains(&v) {
                        signs.push(v);
                    }
                }
            }
        }
        // Signs that the order assumptions decide (`√(x²) = x` under `x ≥ 0`) are fixed.
        let fixed = self.decided_signs(&signs);
        signs.retain(|v| !fixed.iter().any(|(w, _)| w == v));
        if signs.len() > 10 {
            return Err(DomainError::Argument(
                "too many unknown signs in one step".into(),
            ));
        }
        let zero_under = |xs: &[Ex], asg: &[(Var, i64)]| -> Result<bool, DomainError> {
            for x in xs {
                let Some(n) = x.num() else {
                    return Err(
                        ExactError::Internal(crate::exact::ctx::InternalError::ErrorValue).into(),
                    );
                };
                let p = if asg.is_empty() {
                    n.clone()
                } else {
                    ctx.assign_signs(n, asg)?
                };
                if !p.is_zero() {
                    // A number in the fixed base angle whose normal form is not zero is
                    // nonzero only when its zero test says so; undecided is an error.
                    if ctx.has_fixed(&p) && ctx.is_numeric(&p) {
                        ctx.numeric_is_zero(&p)?;
                    }
                    return Ok(false);
                }
            }
            Ok(true)
        };
        let mut holds_for = 0usize;
        let mut first_fail: Option<Vec<(Var, i64)>> = None;
        let total = 1usize << signs.len();
        for mask in 0..total {
            let asg: Vec<(Var, i64)> = signs
                .iter()
                .enumerate()
                .map(|(i, v)| (*v, if mask >> i & 1 == 1 { -1 } else { 1 }))
                .chain(fixed.iter().cloned())
                .collect();
            let eq = zero_under(&diffs, &asg)?;
            let ok = match rel.kind() {
                RelKind::UpToSign => eq || zero_under(&sums, &asg)?,
                _ => eq,
            };
            if ok {
                holds_for += 1;
            } else if first_fail.is_none() {
                first_fail = Some(asg);
            }
        }
        Ok(if holds_for == total {
            Outcome::Holds
        } else if holds_for == 0 {
            Outcome::Fails {
                signs: first_fail.unwrap_or_default(),
            }
        } else {
            Outcome::SignAmbiguous
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::check::sides::Outcome;
    use crate::check::testing;
    use crate::lang::ast::Rel;

    /// The outcome of comparing the sides of the first step of each claim of `src`.
    fn outcomes(src: &str, rel: Rel) -> Vec<&'static str> {
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        let n = file
            .stmts
            .iter()
            .filter(|s| matches!(s.kind, crate::lang::ast::StmtKind::Claim(_)))
            .count();
        (0..n)
            .map(|k| {
                let s = testing::claim(&file, k);
                testing::enter(&mut ck, s.st);
                let sides = testing::sides(&mut ck, s.lhs, s.rhs);
                match ck.compare(&sides, rel) {
                    Ok(Outcome::Holds) => "holds",
                    Ok(Outcome::Fails { .. }) => "fails",
                    Ok(Outcome::SignAmbiguous) => "sign ambiguous",
                    Err(_) => "error",
                }
            })
            .collect()
    }

    #[test]
    fn equal_normal_forms_hold_and_different_ones_fail() {
        let src = "scalar x, y\nclaim (x + y)^2 = x^2 + 2 x y + y^2\nclaim x y = x^2\n";
        assert_eq!(outcomes(src, Rel::Eq), ["holds", "fails"]);
    }

    #[test]
    fn up_to_sign_also_accepts_the_opposite() {
        let src = "quaternion q\nclaim -q = q\n";
        assert_eq!(outcomes(src, Rel::Eq), ["fails"]);
        assert_eq!(outcomes(src, Rel::Sim), ["holds"]);
    }

    #[test]
    fn an_unknown_sign_is_compared_for_each_choice() {
        // `√(x²)` is `σ x` for the unknown sign σ of `x`: equal to `x` for one choice only.
        let src = "scalar x\nclaim √(x^2) = x\nclaim √(x^2)^2 = x^2\n";
        assert_eq!(outcomes(src, Rel::Eq), ["sign ambiguous", "holds"]);
    }
}
