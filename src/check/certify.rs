//! Certificates of one inequality: [`prove`] (a strict inequality also from its non-strict
//! certificate and a proof that the difference is never zero), the degree and work limits
//! the searches share, and the unknown signs the order assumptions decide.

use super::scope::Checker;
use crate::exact::poly::{Poly, Var};
use crate::order::sos::{certify_with, Certificate, Hyp, Opts, Search};
use std::rc::Rc;

/// The largest half degree of the monomial bases a certificate search tries.
pub(super) const MAX_CERT_DEGREE: u32 = 3;

/// The work budget of deciding one inequality step: every certificate search it makes (the
/// cheap ones, the Gram matrices of growing degree, the proof that a strict inequality is
/// never an equality) shares it, so a step ends in bounded time, the same on every machine.
pub(super) const STEP_WORK: u64 = 1_500_000_000;

/// The outcome of [`prove`]: a certificate (with, for a strict inequality proved from its
/// non-strict certificate, why the difference is never zero), or the largest degree tried.
pub(super) enum Outcome {
    Proved(Certificate, Option<String>),
    /// Proved in every case of the unknown signs (`check/signs.rs`): how, and the largest
    /// degree used.
    Cases(String, u32),
    Undecided(u32),
}

/// Proves `f ≥ 0` (`f > 0` when `strict`) from `hyps`. A strict inequality is proved by a
/// strict certificate, or by a certificate of `f ≥ 0` together with one that `f = 0` is
/// impossible where the assumptions hold ([`never_zero`]). `names` names `f` and `-f`.
pub(super) fn prove(
    ctx: &Rc<crate::exact::ctx::Ctx>,
    f: &Poly,
    hyps: &[Hyp],
    strict: bool,
    degree: u32,
    opts: Opts<'_>,
    names: (&str, &str),
) -> crate::exact::ctx::XResult<Outcome> {
    let tried = match certify_with(ctx, f, hyps, strict, degree, opts)? {
        Search::Proved(c) => return Ok(Outcome::Proved(c, None)),
        Search::Undecided { degree } => degree,
    };
    if strict {
        if let Search::Proved(c) = certify_with(ctx, f, hyps, false, degree, opts)? {
            if let Some(why) = never_zero(ctx, f, hyps, degree, opts, names)? {
                return Ok(Outcome::Proved(c, Some(why)));
            }
        }
    }
    Ok(Outcome::Undecided(tried))
}

/// Why `f = 0` is impossible where `hyps` hold: with `f ≥ 0` and `-f ≥ 0` added (so `f`
/// times anything is available), a certificate that a strict assumption `g > 0` fails
/// (`-g ≥ 0`, or `-g² ≥ 0`), or of `-1 ≥ 0`.
fn never_zero(
    ctx: &Rc<crate::exact::ctx::Ctx>,
    f: &Poly,
    hyps: &[Hyp],
    degree: u32,
    opts: Opts<'_>,
    names: (&str, &str),
) -> crate::exact::ctx::XResult<Option<String>> {
    let mut with_zero = hyps.to_vec();
    with_zero.push(Hyp {
        poly: f.neg(),
        strict: false,
        label: names.1.to_string(),
    });
    with_zero.push(Hyp {
        poly: f.clone(),
        strict: false,
        label: names.0.to_string(),
    });
    let mut targets: Vec<(Poly, String)> = Vec::new();
    for h in hyps.iter().filter(|h| h.strict) {
        let shown = ctx.display(&h.poly);
        targets.push((h.poly.neg(), format!("against {shown} > 0")));
        let sq = ctx.mul(&h.poly, &h.poly)?;
        targets.push((sq.neg(), format!("against ({shown})² > 0")));
    }
    targets.push((Poly::int(-1), "which is false".to_string()));
    for (t, against) in targets {
        if opts.budget.exhausted() {
            break;
        }
        if let Search::Proved(c) = certify_with(ctx, &t, &with_zero, false, degree, opts)? {
            return Ok(Some(format!(
                "where {} = 0, {} = {} ≥ 0, {against}",
                names.0,
                ctx.display(&t),
                c.describe(ctx)
            )));
        }
    }
    Ok(None)
}

impl Checker<'_> {
    /// The unknown signs among `signs` that the order assumptions in force decide: `σ = 1`
    /// where a certificate shows its root non-negative, `σ = -1` where non-positive.
    pub(super) fn decided_signs(&self, signs: &[Var]) -> Vec<(Var, i64)> {
        if self.sec.order.is_empty() {
            return Vec::new();
        }
        let ctx = self.sec.ctx.clone();
        let facts = self.sec.facts.clone();
        let mut out = Vec::new();
        for &v in signs {
            let Some((r, d)) = ctx.sign_root(v) else {
                continue;
            };
            let p = match d {
                Some(d) => match ctx.mul(&r, &d) {
                    Ok(p) => p,
                    Err(_) => continue,
                },
                None => r,
            };
            if !ctx.signs_in(&p).is_empty() {
                continue;
            }
            let proves = |q: &Poly| facts.proves_poly(&ctx, q, false, MAX_CERT_DEGREE);
            if proves(&p) {
                out.push((v, 1));
            } else if proves(&p.neg()) {
                out.push((v, -1));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::{prove, Outcome, MAX_CERT_DEGREE, STEP_WORK};
    use crate::check::testing;
    use crate::order::sos::{Budget, Hyp, Opts};

    #[test]
    fn a_square_is_proved_and_a_variable_is_not() {
        let src = "scalar x\nclaim x^2 + 1 = x\n";
        let file = testing::parse(src);
        let mut ck = testing::declared(src, &file);
        let s = testing::claim(&file, 0);
        testing::enter(&mut ck, s.st);
        let sides = testing::sides(&mut ck, s.lhs, s.rhs);
        let (sq, x) = (
            sides.lhs[0].num().expect("a polynomial").clone(),
            sides.rhs[0].num().expect("a polynomial").clone(),
        );
        let ctx = ck.sec.ctx.clone();
        let budget = Budget::new(STEP_WORK);
        let opts = Opts {
            gram: true,
            budget: &budget,
        };
        let names = ("f", "-f");
        let proved = |f, hyps: &[Hyp], strict| {
            matches!(
                prove(&ctx, f, hyps, strict, MAX_CERT_DEGREE, opts, names),
                Ok(Outcome::Proved(..))
            )
        };
        // `x² + 1 > 0`, but `x ≥ 0` only under the hypothesis `x ≥ 0`.
        assert!(proved(&sq, &[], true));
        assert!(!proved(&x, &[], false));
        let hyp = Hyp {
            poly: x.clone(),
            strict: false,
            label: "x".into(),
        };
        assert!(proved(&x, std::slice::from_ref(&hyp), false));
        // Strictly, `x > 0` does not follow from `x ≥ 0`.
        assert!(!proved(&x, &[hyp], true));
    }
}
