//! Steps whose difference contains unknown signs `σ` (the signs of symbolic roots, `|x| = σ x`),
//! decided by splitting on the signs. At every point, `σ` is the actual sign of its root `r`,
//! so a relation holds wherever the assumptions hold exactly when, for each choice `σ = s`
//! (`s = ±1`), it holds with `σ = s` on the part of the assumption set where `s · r ≥ 0`. A
//! point where `r = 0` belongs to both cases, and there `σ r = 0` for either sign, so the cases
//! cover every point. Each case is proved by a certificate with `s · r ≥ 0` among the
//! hypotheses; a refutation is always a point where the principal roots make the step fail.

use super::certify::{prove, Outcome, MAX_CERT_DEGREE, STEP_WORK};
use super::scope::Checker;
use super::sides::Sides;
use crate::exact::ctx::{Ctx, ExactError, XResult};
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::poly::{Poly, Var};
use crate::lang::ast::{Expr, Rel, RelKind};
use crate::lang::eval::Value;
use crate::order::sos::{certify_with, Budget, Hyp, Opts, Search};
use std::rc::Rc;

/// The most unknown signs split in one step (`2⁴ = 16` cases).
const MAX_SPLIT_SIGNS: usize = 4;

/// Why the unknown signs of a step are not split into cases.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum SignCaseError {
    /// More signs left open by the order assumptions than [`MAX_SPLIT_SIGNS`]: how many.
    TooManySigns(usize),
    /// A sign whose root the context does not know.
    UnknownRoot,
    /// A root that itself contains an unknown sign.
    NestedSign,
    /// The root with the sign of its fraction could not be formed exactly.
    Exact(ExactError),
}

impl std::fmt::Display for SignCaseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SignCaseError::TooManySigns(n) => write!(
                f,
                "sign ambiguity: the difference depends on the unknown signs of {n} square roots, more than the {MAX_SPLIT_SIGNS} that are split into cases; state their signs as order assumptions"
            ),
            SignCaseError::UnknownRoot => {
                write!(f, "sign ambiguity: the root of an unknown sign is not known")
            }
            SignCaseError::NestedSign => write!(
                f,
                "sign ambiguity: the root of an unknown sign contains another unknown sign"
            ),
            SignCaseError::Exact(e) => write!(f, "{e}"),
        }
    }
}

/// One choice of the unknown signs, with the hypotheses `s · r ≥ 0` that it stands for.
#[derive(Clone, Debug)]
pub(super) struct SignCase {
    /// `σ = s` for every sign of the step (those the order assumptions decide included).
    pub(super) assignment: Vec<(Var, i64)>,
    /// `s · r ≥ 0` for the signs that are split.
    pub(super) hyps: Vec<Hyp>,
    /// How the case reads: `σ₁ = -1 (-x ≥ 0)`.
    pub(super) label: String,
}

impl Checker<'_> {
    /// The cases of the unknown signs `signs`: the signs that the order assumptions decide are
    /// fixed, the others split into every combination. `Ok(vec![])` when there is no sign;
    /// an error when there are too many to split, or a root that cannot be stated.
    pub(super) fn sign_cases(&self, signs: &[Var]) -> Result<Vec<SignCase>, SignCaseError> {
        if signs.is_empty() {
            return Ok(Vec::new());
        }
        let ctx = self.sec.ctx.clone();
        let fixed = self.decided_signs(signs);
        let open: Vec<Var> = signs
            .iter()
            .copied()
            .filter(|v| !fixed.iter().any(|(w, _)| w == v))
            .collect();
        if open.len() > MAX_SPLIT_SIGNS {
            return Err(SignCaseError::TooManySigns(open.len()));
        }
        // Each open sign's root, as a polynomial with the sign of the root (`r · d` for `r/d`).
        let mut roots: Vec<(Var, Poly, String)> = Vec::new();
        let gens = ctx.gens();
        for &v in &open {
            let Some((r, d)) = ctx.sign_root(v) else {
                return Err(SignCaseError::UnknownRoot);
            };
            let p = match d {
                Some(d) => ctx.mul(&r, &d).map_err(SignCaseError::Exact)?,
                None => r,
            };
            let name = gens
                .get(v as usize)
                .map_or_else(|| "σ".to_string(), |g| g.name.clone());
            roots.push((v, p, name));
        }
        let mut out = Vec::new();
        for mask in 0..1usize << open.len() {
            let assignment: Vec<(Var, i64)> = roots
                .iter()
                .enumerate()
                .map(|(i, (v, _, _))| (*v, if mask >> i & 1 == 1 { -1 } else { 1 }))
                .chain(fixed.iter().cloned())
                .collect();
            let mut hyps = Vec::new();
            let mut reads = Vec::new();
            for (i, (_, p, name)) in roots.iter().enumerate() {
                let s = if mask >> i & 1 == 1 { -1 } else { 1 };
                // A root may itself contain signs (a root of a product with `|x|`).
                let p = ctx
                    .assign_signs(p, &assignment)
                    .map_err(SignCaseError::Exact)?;
                let p = if s < 0 { p.neg() } else { p };
                if !ctx.signs_in(&p).is_empty() {
                    return Err(SignCaseError::NestedSign);
                }
                let shown = ctx.display(&p);
                reads.push(format!("{name} = {s} ({shown} ≥ 0)"));
                hyps.push(Hyp {
                    poly: p,
                    strict: false,
                    label: shown,
                });
            }
            out.push(SignCase {
                assignment,
                hyps,
                label: reads.join(", "),
            });
        }
        Ok(out)
    }

    /// Whether the sides of an `=` step whose normal forms agree only for some choices of the
    /// unknown signs are equal wherever the assumptions hold: for every choice, each
    /// difference is zero or is proved to vanish where the choice applies (certificates of
    /// `d ≥ 0` and `-d ≥ 0` with the sign hypotheses). `Some(how)` when proved; `None` when
    /// not (too many signs, or a search that finds no certificate).
    pub(super) fn equal_by_sign_cases(&self, sides: &[Sides]) -> Option<String> {
        let ctx = self.sec.ctx.clone();
        let budget = Budget::new(STEP_WORK);
        let mut proved: Vec<String> = Vec::new();
        for s in sides {
            let mut nums: Vec<Poly> = Vec::new();
            let mut signs: Vec<Var> = Vec::new();
            for (a, b) in s.lhs.iter().zip(&s.rhs) {
                let d = with_ctx(&ctx, || a.clone() - b.clone());
                d.err().is_none().then_some(())?;
                let n = d.num()?.clone();
                for v in ctx.signs_in(&n) {
                    if !signs.contains(&v) {
                        signs.push(v);
                    }
                }
                nums.push(n);
            }
            let cases = self.sign_cases(&signs).ok()?;
            for case in &cases {
                let mut hyps = self.sec.order.clone();
                hyps.extend(case.hyps.iter().cloned());
                let mut vanish = false;
                for n in &nums {
                    let p = ctx.assign_signs(n, &case.assignment).ok()?;
                    if p.is_zero() {
                        continue;
                    }
                    if ctx.has_fixed(&p) || ctx.is_numeric(&p) {
                        return None;
                    }
                    for q in [p.clone(), p.neg()] {
                        if !certify_zero_side(&ctx, &q, &hyps, &budget).ok()? {
                            return None;
                        }
                    }
                    vanish = true;
                }
                if vanish {
                    proved.push(case.label.clone());
                }
            }
        }
        Some(if proved.is_empty() {
            "identically equal for every choice of the signs of the square roots".into()
        } else {
            format!(
                "equal wherever the assumptions hold: split on the signs of the square roots, the difference is identically zero in the other cases, and certificates show it is both ≥ 0 and ≤ 0 where {}",
                proved.join("; where ")
            )
        })
    }
}

/// Whether `q ≥ 0` is certified from `hyps`: the cheap certificates, then Gram matrices up to
/// the largest degree, within `budget`.
pub(super) fn certify_zero_side(
    ctx: &Rc<Ctx>,
    q: &Poly,
    hyps: &[Hyp],
    budget: &Budget,
) -> XResult<bool> {
    let first = q.total_degree().div_ceil(2).max(1);
    for (gram, degree) in [(false, first), (true, first), (true, MAX_CERT_DEGREE)] {
        if budget.exhausted() || degree > MAX_CERT_DEGREE {
            break;
        }
        let opts = Opts { gram, budget };
        if let Search::Proved(_) =
            with_ctx(ctx, || certify_with(ctx, q, hyps, false, degree, opts))?
        {
            return Ok(true);
        }
    }
    Ok(false)
}

/// [`prove`] in every sign case: `f` with the case's signs, from `hyps` and the case's sign
/// hypotheses. Without cases, [`prove`] itself.
#[allow(clippy::too_many_arguments)]
pub(super) fn prove_cases(
    ctx: &Rc<Ctx>,
    f: &Poly,
    hyps: &[Hyp],
    cases: &[SignCase],
    strict: bool,
    degree: u32,
    opts: Opts<'_>,
    names: (&str, &str),
) -> XResult<Outcome> {
    if cases.is_empty() {
        return with_ctx(ctx, || prove(ctx, f, hyps, strict, degree, opts, names));
    }
    let mut parts = Vec::new();
    let mut top = 0;
    for case in cases {
        let fs = ctx.assign_signs(f, &case.assignment)?;
        let mut h = hyps.to_vec();
        h.extend(case.hyps.iter().cloned());
        match with_ctx(ctx, || prove(ctx, &fs, &h, strict, degree, opts, names))? {
            Outcome::Proved(cert, never_zero) => {
                top = top.max(cert.degree);
                let what = if strict && never_zero.is_none() {
                    "> 0"
                } else {
                    "≥ 0"
                };
                let mut s = format!(
                    "where {}: {} = {} {what} is {}",
                    case.label,
                    names.0,
                    ctx.display(&fs),
                    cert.describe(ctx)
                );
                if let Some(why) = never_zero {
                    s.push_str(&format!(", and never 0: {why}"));
                }
                parts.push(s);
            }
            Outcome::Undecided(d) => return Ok(Outcome::Undecided(d)),
            Outcome::Cases(..) => return Ok(Outcome::Undecided(degree)),
        }
    }
    Ok(Outcome::Cases(parts.join("; "), top))
}

impl Checker<'_> {
    /// `E² ≤ c²` (and `<`, `≥`, `>` the other way round) for a real `E` and a rational
    /// `c ≥ 0`: proved by certificates of `c - E ≥ 0` and `c + E ≥ 0` (`> 0` for a strict
    /// step), whose product is `c² - E²` (both factors are often of half the degree, as
    /// `1 ± q0 · q1` for unit quaternions). Unknown signs in `E` are split into cases. `Some`
    /// with how it was proved; `None` when the step has another shape, its difference
    /// (`whole`: the difference and its sign cases) has a cheap certificate, or a factor has
    /// no certificate (the step is then decided as usual).
    pub(super) fn square_against_number(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        whole: (&Poly, &[SignCase]),
    ) -> Option<String> {
        use crate::lang::ast::ExprKind;
        let (sq, num) = match rel.kind() {
            RelKind::Order { greater: false, .. } => (lhs_e, rhs_e),
            RelKind::Order { greater: true, .. } => (rhs_e, lhs_e),
            RelKind::Equation | RelKind::Disequation | RelKind::UpToSign => return None,
        };
        let ExprKind::Pow { base, exp: 2 } = &sq.kind else {
            return None;
        };
        let Ok(Value::Scalar(c)) = self.eval_exact(num) else {
            return None;
        };
        let c = c.as_rational()?.sqrt_exact()?;
        if c.signum() < 0 {
            return None;
        }
        let Ok(Value::Scalar(b)) = self.eval_exact(base) else {
            return None;
        };
        let ctx = self.sec.ctx.clone();
        let strict = matches!(rel.kind(), RelKind::Order { strict: true, .. });
        let budget = Budget::new(STEP_WORK);
        // A difference with a cheap certificate of its own is left to the usual search.
        let cheap = Opts {
            gram: false,
            budget: &budget,
        };
        let first = whole.0.total_degree().div_ceil(2).max(1);
        let names = ("", "");
        if !matches!(
            prove_cases(
                &ctx,
                whole.0,
                &self.sec.order,
                whole.1,
                strict,
                first,
                cheap,
                names
            ),
            Ok(Outcome::Undecided(_))
        ) {
            return None;
        }
        let mut how = Vec::new();
        let shown = crate::lang::to_source(base);
        for (k, text) in [
            (-1i64, format!("{c} - ({shown})")),
            (1, format!("{c} + ({shown})")),
        ] {
            let factor = with_ctx(&ctx, || {
                Ex::rational(c.clone()) + Ex::rational(crate::exact::coeff::Q::int(k)) * b.clone()
            });
            factor.err().is_none().then_some(())?;
            let f = ctx.mul(factor.num()?, factor.den()?).ok()?;
            let cases = self.sign_cases(&ctx.signs_in(&f)).ok()?;
            let hyps = self.sec.order.clone();
            let names = (text.as_str(), "");
            let first = f.total_degree().div_ceil(2).max(1);
            let mut done = None;
            for (gram, degree) in [(false, first), (true, first)] {
                if degree > MAX_CERT_DEGREE || budget.exhausted() {
                    break;
                }
                let opts = Opts {
                    gram,
                    budget: &budget,
                };
                match prove_cases(&ctx, &f, &hyps, &cases, strict, degree, opts, names).ok()? {
                    Outcome::Proved(cert, never_zero) => {
                        let mut s = format!(
                            "{text} {} is {}",
                            if strict { "> 0" } else { "≥ 0" },
                            cert.describe(&ctx)
                        );
                        if let Some(why) = never_zero {
                            s.push_str(&format!(" (never 0: {why})"));
                        }
                        done = Some(s);
                    }
                    Outcome::Cases(s, _) => done = Some(format!("{text}: {s}")),
                    Outcome::Undecided(_) => continue,
                }
                break;
            }
            how.push(done?);
        }
        Some(format!(
            "the square of {shown} against {c}²: certificates of both factors of {c}² - ({shown})² = ({c} - ({shown})) ({c} + ({shown})): {}",
            how.join("; ")
        ))
    }
}
