//! Exact cosines and sines of rational-degree angles against an independent reference: for
//! random angles `p/q` degrees (`q ≤ 360`), the exact `cos` and `sin` (in the 3° family's
//! radicals, in a cyclotomic field, or, beyond the largest field, as the cosine and sine of a
//! fixed base angle) must round to the same `f64` as a 70-digit decimal fixed-point evaluation
//! (π by Machin's formula, then the Taylor series, both with explicit error bounds), whenever
//! that reference is not within its error of a rounding boundary. Every sampled angle is
//! checked, whatever the degree of its field.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use quatlab::exact::ctx::Ctx;
use quatlab::exact::cyclo::{euler_phi, MAX_DEGREE};
use quatlab::exact::trig::cos_sin_degrees;

const DIGITS: u32 = 70;

fn scale() -> BigInt {
    BigInt::from(10).pow(DIGITS)
}

/// `atan(1/x) · 10^DIGITS`, each term truncated (error below one unit per term).
fn atan_inv(x: i64) -> (BigInt, i64) {
    let s = scale();
    let x2 = BigInt::from(x * x);
    let mut p = &s / BigInt::from(x);
    let mut sum = BigInt::zero();
    let mut k = 0i64;
    while !p.is_zero() {
        let t = &p / BigInt::from(2 * k + 1);
        if k % 2 == 0 {
            sum += t;
        } else {
            sum -= t;
        }
        p /= &x2;
        k += 1;
    }
    (sum, 2 * k + 2)
}

/// `(cos, sin)` of `deg` degrees as `10^DIGITS`-scaled integers with an error bound.
fn reference(deg: &BigRational) -> (BigInt, BigInt, BigInt) {
    let s = scale();
    let (a, ea) = atan_inv(5);
    let (b, eb) = atan_inv(239);
    let pi = a * 16 - b * 4;
    let epi = 16 * ea + 4 * eb;
    // Reduce into [0, 360).
    let full = BigRational::from_integer(BigInt::from(360));
    let mut d = deg % &full;
    if d.is_negative() {
        d += &full;
    }
    // x = d π / 180 in fixed point.
    let num: BigInt = &pi * d.numer();
    let x = Integer::div_floor(&num, &(d.denom() * BigInt::from(180)));
    let ex = BigInt::from(epi) * 2 + 2;
    // Taylor series of cos and sin at x (x < 7); terms truncated.
    let mut term = s.clone();
    let mut cos = BigInt::zero();
    let mut sin = BigInt::zero();
    let mut k = 0u32;
    while !term.is_zero() || k < 4 {
        match k % 4 {
            0 => cos += &term,
            1 => sin += &term,
            2 => cos -= &term,
            _ => sin -= &term,
        }
        k += 1;
        term = &term * &x / &s / BigInt::from(k);
    }
    // The truncation errors (one unit per term, growing through the recurrence by at most the
    // largest x^k/k!, below 1000) and the error in x (|d cos/dx| ≤ 1).
    let err = BigInt::from(1000 * (k as i64 + 10)) + ex;
    (cos, sin, err)
}

/// The correctly rounded `f64` of `v · 10^-DIGITS`, if `v ± err` round the same way.
fn rounded(v: &BigInt, err: &BigInt) -> Option<f64> {
    let show = |x: &BigInt| -> f64 {
        let neg = x.is_negative();
        let digits = x.abs().to_string();
        let d = DIGITS as usize;
        let txt = if digits.len() > d {
            format!(
                "{}.{}",
                &digits[..digits.len() - d],
                &digits[digits.len() - d..]
            )
        } else {
            format!("0.{}{}", "0".repeat(d - digits.len()), digits)
        };
        let f: f64 = txt.parse().unwrap_or(f64::NAN);
        if neg {
            -f
        } else {
            f
        }
    };
    let lo = show(&(v - err));
    let hi = show(&(v + err));
    (lo == hi).then_some(lo)
}

/// The degree of the field an angle of `deg` degrees needs.
fn field_degree(deg: &BigRational) -> u64 {
    let turn = deg / BigRational::from_integer(BigInt::from(360));
    let m: u64 = turn.denom().try_into().unwrap_or(u64::MAX);
    let n = m.lcm(&4);
    euler_phi(n) / 2
}

#[test]
fn exact_cosines_round_like_a_70_digit_reference() {
    let mut seed: u64 = 0x0005_eeda_91e5;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        seed >> 33
    };
    let mut checked = 0;
    let mut beyond = 0;
    let mut exact_ties = 0;
    while checked < 160 {
        let q = (next() % 360 + 1) as i64;
        let p = (next() % 2000) as i64 - 1000;
        let deg = BigRational::new(BigInt::from(p), BigInt::from(q));
        let ctx = Ctx::new();
        let (c, s) = cos_sin_degrees(&ctx, &deg).unwrap_or_else(|e| panic!("{p}/{q}°: {e}"));
        if field_degree(&deg) > MAX_DEGREE {
            beyond += 1;
            // cos² + sin² = 1 holds exactly in every representation.
            let one = ctx
                .reduce(&ctx.mul(&c, &c).unwrap().add(&ctx.mul(&s, &s).unwrap()))
                .unwrap();
            assert!(
                one.as_constant() == Some(quatlab::exact::coeff::Q::ONE),
                "{p}/{q}°"
            );
        }
        let (rc, rs, err) = reference(&deg);
        for (name, exact, r) in [("cos", &c, &rc), ("sin", &s, &rs)] {
            let Some(want) = rounded(r, &err) else {
                exact_ties += 1;
                continue;
            };
            let have = ctx.to_f64(exact);
            // -0.0 and 0.0 are the same value.
            assert!(
                have == want,
                "{name}({p}/{q}°): exact rounds to {have:e}, the reference to {want:e}"
            );
        }
        checked += 1;
    }
    assert!(
        beyond > checked / 2,
        "most sampled angles need fields above the limit ({beyond} of {checked})"
    );
    eprintln!("{checked} angles checked, {beyond} beyond the field limit, {exact_ties} values at a rounding tie of the reference");
}

#[test]
fn the_reference_is_accurate() {
    // cos 60° = 1/2 exactly, sin 30° = 1/2.
    let (c, _, err) = reference(&BigRational::from_integer(BigInt::from(60)));
    let half = scale() / 2;
    let d: BigInt = &c - &half;
    assert!(d.abs() <= err);
    let (_, s, err) = reference(&BigRational::from_integer(BigInt::from(30)));
    let d: BigInt = &s - &half;
    assert!(d.abs() <= err);
    assert!(err < BigInt::from(10).pow(10) && err > BigInt::one());
}

/// slerp from 20° to 80° at t = 1/4 turns by 7.5° about the axis, whose half angles lie
/// outside the statement's field ℚ(cos 2π/36): the evaluation fails with a request for the
/// field holding both, and the checker's second pass in that field decides the claim.
#[test]
fn a_failure_asks_for_the_field_it_needs_and_the_retry_uses_it() {
    use quatlab::check::{check_source, Item, Verdict};
    use quatlab::exact::ctx::ExactError;
    use quatlab::exact::ex::with_ctx;
    use quatlab::lang::domain::ExactDomain;
    use quatlab::lang::eval::{Env, ErrorKind, Evaluator};
    use std::collections::HashMap;
    use std::rc::Rc;

    let arc = "slerp(axis_angle([0, 0, 1], 20°), axis_angle([0, 0, 1], 80°), 1/4)";
    let (Some(e), _) = quatlab::lang::parse_expr(arc) else {
        panic!("{arc} does not parse");
    };
    // The statement's field, as the checker prepares it: 20°, 80° and their halves.
    let ctx = Rc::new(Ctx::new());
    quatlab::exact::trig::prepare_field(&ctx, 18, &[]);
    let dens = HashMap::from([("π".to_string(), 18u32)]);
    let mut dom = ExactDomain::new(ctx.clone(), dens.clone());
    let env = Env::default();
    let err = with_ctx(&ctx, || Evaluator::new(&env, &mut dom).eval(&e))
        .expect_err("the arc needs a larger field");
    assert_eq!(err.kind, ErrorKind::NeedsField(144), "{}", err.message);
    assert!(err.message.contains("ℚ(cos(2π/36))"), "{}", err.message);
    assert_eq!(
        ErrorKind::of_exact(&ExactError::WorkLimit),
        ErrorKind::WorkLimit
    );
    // In the field it asked for, the arc evaluates.
    let ctx = Rc::new(Ctx::new());
    quatlab::exact::trig::prepare_field_containing(&ctx, 18, 144);
    let mut dom = ExactDomain::new(ctx.clone(), dens);
    assert!(with_ctx(&ctx, || Evaluator::new(&env, &mut dom).eval(&e)).is_ok());
    // The checker retries in it: a quarter of the arc is 35°, not 40°.
    let src = format!(
        "claim {arc} = axis_angle([0, 0, 1], 35°)\nclaim {arc} = axis_angle([0, 0, 1], 40°)\n"
    );
    let t = check_source("arc.proof", &src);
    let verdicts: Vec<(Verdict, String)> = t
        .items
        .iter()
        .filter_map(|it| match it {
            Item::Step(s) => Some((s.verdict, s.message.to_string())),
            _ => None,
        })
        .collect();
    assert_eq!(verdicts.len(), 2, "{verdicts:?}");
    assert_eq!(verdicts[0].0, Verdict::Verified, "{verdicts:?}");
    assert_eq!(verdicts[1].0, Verdict::Refuted, "{verdicts:?}");
    assert!(t.items.iter().all(|it| match it {
        Item::Step(s) => s.needs_field.is_none(),
        _ => true,
    }));
}
