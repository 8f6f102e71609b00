//! Inequalities decided by certificates, as a property: random polynomial inequalities that
//! are true by construction are verified; random false ones (shifted so that they fail at a
//! chosen point of the assumption set) are refuted, and the witness is re-checked here in
//! plain rational arithmetic: it satisfies every assumption and violates the inequality.
//!
//! The true ones are a random sum of squares of linear forms, plus random non-negative
//! multiples of the order assumptions, of the assumptions times squares of linear forms, and
//! of products of two assumptions: in two variables (`x ≥ 0`, `y ≤ 1`), in three (and
//! `z ≥ -1`), and on the unit sphere of a quaternion (squares of affine forms in
//! `q_w, q_x, q_y, q_z` plus a multiple of `|q|² - 1`).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use quatlab::check::{check_source, StepTrace, Verdict};

/// A polynomial: `(coefficient, exponents)`, one exponent per variable of its setting.
type P = Vec<(i64, Vec<u32>)>;

/// The terms of `p` collected by monomial, so that the claim stays a short sum.
fn collected(p: &P) -> Vec<(i64, Vec<u32>)> {
    let mut m: std::collections::BTreeMap<Vec<u32>, i64> = std::collections::BTreeMap::new();
    for (c, e) in p {
        *m.entry(e.clone()).or_insert(0) += c;
    }
    m.into_iter().map(|(e, c)| (c, e)).collect()
}

fn text(p: &P, names: &[&str]) -> String {
    let mut out = String::new();
    for (c, e) in collected(p) {
        let (c, e) = (&c, &e);
        if *c == 0 {
            continue;
        }
        out.push_str(if *c < 0 { " - " } else { " + " });
        out.push_str(&c.abs().to_string());
        for (n, k) in names.iter().zip(e) {
            if *k > 0 {
                out.push_str(&format!(" {n}^{k}"));
            }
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
    for (c, a) in p {
        for (d, b) in q {
            out.push((c * d, a.iter().zip(b).map(|(x, y)| x + y).collect()));
        }
    }
    out
}

fn scale(c: i64, p: &P) -> P {
    p.iter().map(|(d, e)| (c * d, e.clone())).collect()
}

fn constant(c: i64, n: usize) -> P {
    vec![(c, vec![0; n])]
}

/// `c₀ + Σ cᵢ vᵢ` in `n` variables.
fn affine(cs: &[i64]) -> P {
    let n = cs.len() - 1;
    let mut p = constant(cs[0], n);
    for (i, c) in cs[1..].iter().enumerate() {
        let mut e = vec![0; n];
        e[i] = 1;
        p.push((*c, e));
    }
    p
}

fn eval(p: &P, at: &[BigRational]) -> BigRational {
    let mut s = BigRational::zero();
    for (c, e) in p {
        let mut t = BigRational::from_integer(BigInt::from(*c));
        for (x, k) in at.iter().zip(e) {
            for _ in 0..*k {
                t *= x;
            }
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

fn q(n: i64) -> BigRational {
    BigRational::from_integer(n.into())
}

/// The order assumptions `x ≥ 0`, `1 - y ≥ 0`, `z + 1 ≥ 0` in the first `n` variables.
fn hyps(n: usize) -> Vec<P> {
    let mut out = Vec::new();
    let mut h = vec![0; n + 1];
    h[1] = 1;
    out.push(affine(&h));
    let mut h = vec![0; n + 1];
    h[0] = 1;
    h[2] = -1;
    out.push(affine(&h));
    if n == 3 {
        out.push(affine(&[1, 0, 0, 1]));
    }
    out
}

const NAMES: [&str; 3] = ["x", "y", "z"];

fn holds(n: usize, at: &[BigRational]) -> bool {
    hyps(n).iter().all(|h| !eval(h, at).is_negative())
}

fn linear(n: usize) -> impl Strategy<Value = P> {
    prop::collection::vec(-3i64..=3, n + 1).prop_map(|cs| affine(&cs))
}

/// A true inequality in `n` (2 or 3) variables under the assumptions [`hyps`].
fn true_inequality(n: usize) -> impl Strategy<Value = P> {
    let k = hyps(n).len();
    (
        prop::collection::vec((1i64..=3, linear(n)), 1..=3),
        prop::collection::vec(0i64..=3, k),
        prop::collection::vec((0i64..=2, linear(n)), k),
        (0i64..=2, 0..k, 0..k),
    )
        .prop_map(move |(squares, mults, square_mults, (pair, i, j))| {
            let h = hyps(n);
            let mut f = Vec::new();
            for (c, l) in squares {
                f.extend(scale(c, &mul(&l, &l)));
            }
            for (c, g) in mults.into_iter().zip(&h) {
                f.extend(scale(c, g));
            }
            // Assumptions times squares, and a product of two assumptions.
            for ((c, l), g) in square_mults.into_iter().zip(&h) {
                f.extend(scale(c, &mul(g, &mul(&l, &l))));
            }
            if i != j {
                f.extend(scale(pair, &mul(&h[i], &h[j])));
            }
            f
        })
}

fn source(n: usize, f: &P) -> String {
    let assume = ["assume x ≥ 0\n", "assume y ≤ 1\n", "assume z ≥ -1\n"];
    format!(
        "scalar {}\n{}claim {} ≥ 0\n",
        NAMES[..n].join(", "),
        assume[..n].concat(),
        text(f, &NAMES[..n])
    )
}

fn the_step(src: &str) -> StepTrace {
    // The work and memory limits are deterministic; the clock is not (a loaded machine
    // reaches 10 s first), so the time limit is raised here.
    let limits = quatlab::budget::Limits {
        max_time: std::time::Duration::from_secs(120),
        ..quatlab::budget::limits()
    };
    let tr = quatlab::budget::with_limits(limits, || check_source("order.proof", src));
    assert!(tr.syntax_errors.is_empty(), "{src}");
    let steps: Vec<_> = tr.steps().cloned().collect();
    assert_eq!(steps.len(), 1, "{src}");
    steps[0].clone()
}

/// The witness's value of each name (a name it leaves out is 0, and must not occur in `g`),
/// and how many names it leaves out.
fn witness_point(
    step: &StepTrace,
    names: &[&str],
    g: &P,
) -> Result<(Vec<BigRational>, usize), String> {
    let w = step
        .witness
        .clone()
        .ok_or_else(|| "a refutation has a witness".to_string())?;
    let mut out = Vec::new();
    let mut missing = 0;
    for (i, n) in names.iter().enumerate() {
        match w.point.iter().find(|(k, _)| k == n) {
            Some((_, v)) => out.push(parse(v).ok_or_else(|| format!("unreadable {n} = {v}"))?),
            None => {
                if collected(g).iter().any(|(c, e)| *c != 0 && e[i] > 0) {
                    return Err(format!("the witness leaves out {n}: {w:?}"));
                }
                out.push(BigRational::zero());
                missing += 1;
            }
        }
    }
    Ok((out, missing))
}

/// `f - f(p) - shift`, negative at `p`, or `None` when the constant does not fit.
fn shifted(f: &P, p: &[BigRational], shift: i64) -> Option<P> {
    let at = eval(f, p);
    if !at.is_integer() {
        return None;
    }
    let c = (at.to_integer() + BigInt::from(shift)).to_i64()?;
    let mut g = f.clone();
    g.push((-c, vec![0; p.len()]));
    Some(g)
}

fn refuted_or_undecided(
    src: &str,
    g: &P,
    names: &[&str],
    valid: impl Fn(&[BigRational], usize) -> Result<(), String>,
) -> Result<(), TestCaseError> {
    let step = the_step(src);
    prop_assert_ne!(step.verdict, Verdict::Verified, "{}\n{}", src, step.message);
    if step.verdict == Verdict::Refuted {
        let (at, missing) = witness_point(&step, names, g).map_err(TestCaseError::fail)?;
        valid(&at, missing).map_err(TestCaseError::fail)?;
        prop_assert!(
            eval(g, &at).is_negative(),
            "the witness does not violate the inequality: {:?}\n{}",
            step.witness,
            src
        );
    } else {
        // Never a verdict without a witness: an undecided step says so.
        prop_assert!(step.message.contains("undecided"), "{}", step.message);
    }
    Ok(())
}

/// The quaternion components, in the order of the exponents of a form.
const Q_NAMES: [&str; 4] = ["q_w", "q_x", "q_y", "q_z"];

/// Rational points of the unit sphere.
fn sphere_points() -> Vec<[BigRational; 4]> {
    let r = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    vec![
        [q(1), q(0), q(0), q(0)],
        [q(0), q(0), q(-1), q(0)],
        [r(3, 5), r(-4, 5), q(0), q(0)],
        [r(1, 2), r(1, 2), r(-1, 2), r(1, 2)],
        [r(2, 3), r(1, 3), r(2, 3), q(0)],
        [q(0), r(2, 7), r(3, 7), r(6, 7)],
    ]
}

/// A form that is non-negative on the unit sphere: a sum of squares of affine forms in the
/// components, plus a multiple of `|q|² - 1` (zero on the sphere, so that the form is not
/// visibly a sum of squares).
fn true_on_the_sphere() -> impl Strategy<Value = P> {
    (
        prop::collection::vec((1i64..=3, linear(4)), 1..=3),
        -3i64..=3,
    )
        .prop_map(|(squares, e)| {
            let mut f = Vec::new();
            for (c, l) in squares {
                f.extend(scale(c, &mul(&l, &l)));
            }
            let mut norm = constant(-1, 4);
            for i in 0..4 {
                let mut x = vec![0; 4];
                x[i] = 2;
                norm.push((1, x));
            }
            f.extend(scale(e, &norm));
            f
        })
}

fn sphere_source(f: &P) -> String {
    format!(
        "quaternion q\nassume |q| = 1\nclaim {} ≥ 0\n",
        text(f, &Q_NAMES)
    )
}

proptest! {
    #![proptest_config(Config {
        cases: 48,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        // A fixed seed: the same cases on every run, so that CI does not depend on luck.
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261224),
        ..Config::default()
    })]

    #[test]
    fn true_inequalities_are_verified(f in true_inequality(2)) {
        let src = source(2, &f);
        let step = the_step(&src);
        prop_assert_eq!(step.verdict, Verdict::Verified, "{}\n{}", src, step.message);
    }

    #[test]
    fn false_inequalities_are_refuted_with_a_real_witness(
        f in true_inequality(2),
        px in 0i64..=3,
        py in -3i64..=1,
        shift in 1i64..=5,
    ) {
        let p = [q(px), q(py)];
        let Some(g) = shifted(&f, &p, shift) else { return Ok(()) };
        refuted_or_undecided(&source(2, &g), &g, &NAMES[..2], |at, _| {
            if holds(2, at) { Ok(()) } else { Err(format!("the witness violates an assumption: {at:?}")) }
        })?;
    }
}

proptest! {
    #![proptest_config(Config {
        cases: 16,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        // A fixed seed: the same cases on every run, so that CI does not depend on luck.
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261224),
        ..Config::default()
    })]

    #[test]
    fn true_inequalities_in_three_variables_are_verified(f in true_inequality(3)) {
        let src = source(3, &f);
        let step = the_step(&src);
        prop_assert_eq!(step.verdict, Verdict::Verified, "{}\n{}", src, step.message);
    }

    #[test]
    fn false_inequalities_in_three_variables_are_refuted(
        f in true_inequality(3),
        px in 0i64..=2,
        py in -2i64..=1,
        pz in -1i64..=2,
        shift in 1i64..=5,
    ) {
        let p = [q(px), q(py), q(pz)];
        let Some(g) = shifted(&f, &p, shift) else { return Ok(()) };
        refuted_or_undecided(&source(3, &g), &g, &NAMES, |at, _| {
            if holds(3, at) { Ok(()) } else { Err(format!("the witness violates an assumption: {at:?}")) }
        })?;
    }

    #[test]
    fn true_forms_on_the_unit_sphere_are_verified(f in true_on_the_sphere()) {
        let src = sphere_source(&f);
        let step = the_step(&src);
        prop_assert_eq!(step.verdict, Verdict::Verified, "{}\n{}", src, step.message);
    }

    #[test]
    fn false_forms_on_the_unit_sphere_are_refuted_on_the_sphere(
        f in true_on_the_sphere(),
        k in 0usize..6,
        shift in 1i64..=5,
    ) {
        // d (f - f(p)) - shift, with d the denominator of f(p): negative at p.
        let p = sphere_points().swap_remove(k);
        let at = eval(&f, &p);
        let Some(d) = at.denom().to_i64() else { return Ok(()) };
        let Some(g) = shifted(&scale(d, &f), &p, shift) else { return Ok(()) };
        refuted_or_undecided(&sphere_source(&g), &g, &Q_NAMES, |at, missing| {
            // A component the witness leaves out does not occur in g, and can make up the
            // norm; with all four given, the norm is 1.
            let n2: BigRational = at.iter().map(|x| x * x).sum();
            let ok = if missing == 0 { n2.is_one() } else { n2 <= BigRational::one() };
            if ok { Ok(()) } else { Err(format!("the witness is not on the unit sphere: {at:?}")) }
        })?;
    }
}

/// Inequality steps end by their work budget, never by the clock: with the time limit raised
/// far above what the budget allows, each of these statements (false ones with a natural
/// witness, strict ones on open ranges, true ones whose searches are too large) has its
/// verdict or an "undecided" error, the same on every run, and none reaches the time limit.
#[test]
fn inequality_searches_end_by_their_work_budget() {
    let limits = quatlab::budget::Limits {
        max_time: std::time::Duration::from_secs(3600),
        ..quatlab::budget::limits()
    };
    let src = "\
quaternion m, n
assume |m| = 1
assume |n| = 1
scalar λ
assume 0 ≤ λ ≤ 1
claim |lerp(m, n, λ)|^2 ≥ 1/2
claim λ (1 - λ) (m · n) ≥ 0
claim |lerp(m, n, λ)|^2 ≤ 1
claim λ (1 - λ) (m · n)^2 ≤ 1/4
claim (m_x n_y - m_y n_x)^2 ≤ 1

section: no range
quaternion p, q
assume |p| = 1
assume |q| = 1
scalar t
claim |lerp(p, q, t)|^2 ≤ 1

section: open range
angle θ
assume 0° < θ < 90°
claim cos θ < 1
claim cos θ > 0
claim sin θ < 1/2

section: contradiction
angle φ
assume 0° ≤ φ ≤ 90°
assume cos φ < 0
claim sin φ ≥ 0

section: vectors
vector a, b
claim a · b ≤ |a|^2 |b|^2
";
    let run = || {
        let tr = quatlab::budget::with_limits(limits, || check_source("budget.proof", src));
        tr.steps()
            .map(|s| (s.line, s.verdict, s.message.clone()))
            .collect::<Vec<_>>()
    };
    let steps = run();
    let expected = [
        (6, Verdict::Refuted),
        (7, Verdict::Refuted),
        (8, Verdict::Verified),
        (9, Verdict::Error),
        // A square against 1: certificates of its factors 1 ∓ (m_x n_y - m_y n_x).
        (10, Verdict::Verified),
        (17, Verdict::Refuted),
        (22, Verdict::Verified),
        (23, Verdict::Verified),
        (24, Verdict::Refuted),
        (29, Verdict::Error),
        (30, Verdict::Error),
        (34, Verdict::Refuted),
    ];
    let got: Vec<(usize, Verdict)> = steps.iter().map(|(l, v, _)| (*l, *v)).collect();
    assert_eq!(got, expected, "{steps:#?}");
    for (line, _, message) in &steps {
        assert!(!message.contains("time limit"), "line {line}: {message}");
    }
    let (_, _, m) = &steps.iter().find(|(l, _, _)| *l == 9).unwrap();
    assert!(m.starts_with("undecided"), "line 9: {m}");
    let (_, _, m) = &steps.iter().find(|(l, _, _)| *l == 29).unwrap();
    assert!(m.contains("lines 28 and 29"), "{m}");
    // Deterministic: the budget, not the clock, decides where a search stops.
    assert_eq!(run(), steps);
}
