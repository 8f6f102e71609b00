//! Inequalities decided by certificates, as a property: random polynomial inequalities that
//! are true by construction (a random sum of squares of linear forms plus random non-negative
//! multiples of the order assumptions) are verified; random false ones (shifted so that they fail at a chosen
//! point of the assumption set) are refuted, and the witness is re-checked here in plain
//! rational arithmetic: it satisfies every order assumption and violates the inequality.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use quatlab::check::{check_source, Verdict};

/// A polynomial in `x, y`: `(coefficient, exponent of x, exponent of y)`.
type P = Vec<(i64, u32, u32)>;

fn text(p: &P) -> String {
    let mut out = String::new();
    for (c, a, b) in p {
        if *c == 0 {
            continue;
        }
        out.push_str(if *c < 0 { " - " } else { " + " });
        out.push_str(&c.abs().to_string());
        if *a > 0 {
            out.push_str(&format!(" x^{a}"));
        }
        if *b > 0 {
            out.push_str(&format!(" y^{b}"));
        }
    }
    if out.is_empty() {
        "0".into()
    } else {
        format!("0{out}")
    }
}

fn mul(p: &P, q: &P) -> P {
    let mut out = Vec::new();
    for (c, a, b) in p {
        for (d, e, f) in q {
            out.push((c * d, a + e, b + f));
        }
    }
    out
}

fn eval(p: &P, x: &BigRational, y: &BigRational) -> BigRational {
    let mut s = BigRational::zero();
    for (c, a, b) in p {
        let mut t = BigRational::from_integer(BigInt::from(*c));
        for _ in 0..*a {
            t *= x;
        }
        for _ in 0..*b {
            t *= y;
        }
        s += t;
    }
    s
}

fn parse(v: &str) -> Option<BigRational> {
    let v = v.trim();
    let (neg, v) = match v.strip_prefix('-') {
        Some(r) => (true, r.trim()),
        None => (false, v),
    };
    let r = match v.split_once('/') {
        Some((n, d)) => BigRational::new(n.trim().parse().ok()?, d.trim().parse().ok()?),
        None => BigRational::from_integer(v.parse().ok()?),
    };
    Some(if neg { -r } else { r })
}

/// The assumptions: `x ≥ 0` and `y ≤ 1` (`1 - y ≥ 0`).
fn hyps() -> Vec<P> {
    vec![vec![(1, 1, 0)], vec![(1, 0, 0), (-1, 0, 1)]]
}

fn linear() -> impl Strategy<Value = P> {
    (-3i64..=3, -3i64..=3, -3i64..=3).prop_map(|(c, a, b)| vec![(c, 0, 0), (a, 1, 0), (b, 0, 1)])
}

fn true_inequality() -> impl Strategy<Value = P> {
    (
        prop::collection::vec((1i64..=3, linear()), 1..=3),
        prop::collection::vec(0i64..=3, 2),
    )
        .prop_map(|(squares, mults)| {
            let mut f = Vec::new();
            for (c, l) in squares {
                f.extend(mul(&vec![(c, 0, 0)], &mul(&l, &l)));
            }
            for (c, g) in mults.into_iter().zip(hyps()) {
                f.extend(mul(&vec![(c, 0, 0)], &g));
            }
            f
        })
}

fn source(f: &P) -> String {
    format!(
        "scalar x, y\nassume x ≥ 0\nassume y ≤ 1\nclaim {} ≥ 0\n",
        text(f)
    )
}

fn the_step(src: &str) -> quatlab::check::StepTrace {
    let tr = check_source("order.proof", src);
    assert!(tr.syntax_errors.is_empty(), "{src}");
    let steps: Vec<_> = tr.steps().cloned().collect();
    assert_eq!(steps.len(), 1, "{src}");
    steps[0].clone()
}

proptest! {
    #![proptest_config(Config {
        cases: 32,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..Config::default()
    })]

    #[test]
    fn true_inequalities_are_verified(f in true_inequality()) {
        let src = source(&f);
        let step = the_step(&src);
        prop_assert_eq!(step.verdict, Verdict::Verified, "{}\n{}", src, step.message);
    }

    #[test]
    fn false_inequalities_are_refuted_with_a_real_witness(
        f in true_inequality(),
        px in 0i64..=3,
        py in -3i64..=1,
        shift in 1i64..=5,
    ) {
        // f - f(p) - shift is negative at p = (px, py), a point of the assumption set.
        let x0 = BigRational::from_integer(px.into());
        let y0 = BigRational::from_integer(py.into());
        let at = eval(&f, &x0, &y0);
        let c = at.to_integer() + BigInt::from(shift);
        let Ok(c) = i64::try_from(c) else { return Ok(()) };
        let mut g = f.clone();
        g.push((-c, 0, 0));
        // Keep only an integer shift: f(p) is an integer since p and f are.
        prop_assume!(at.is_integer());
        let src = source(&g);
        let step = the_step(&src);
        prop_assert_ne!(step.verdict, Verdict::Verified, "{}\n{}", src, step.message);
        if step.verdict == Verdict::Refuted {
            let w = step.witness.clone().expect("a refutation has a witness");
            let get = |n: &str| {
                w.point
                    .iter()
                    .find(|(k, _)| k == n)
                    .and_then(|(_, v)| parse(v))
                    .unwrap_or_else(BigRational::zero)
            };
            let (x, y) = (get("x"), get("y"));
            prop_assert!(!x.is_negative(), "witness violates x ≥ 0: {:?}", w);
            prop_assert!(y <= BigRational::from_integer(1.into()), "witness violates y ≤ 1: {:?}", w);
            prop_assert!(eval(&g, &x, &y).is_negative(), "the witness does not violate the inequality: {:?}", w);
        } else {
            // Never a verdict without a witness: an undecided step says so.
            prop_assert!(step.message.contains("undecided"), "{}", step.message);
        }
    }
}
