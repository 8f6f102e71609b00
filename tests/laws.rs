//! Decisions by the laws of the algebra (`src/laws`): every law is an identity the engine
//! verifies by expansion, the pass decides the large shapes without expanding and names the laws
//! it used, and a property test over random products of up to 64 factors and their one-letter
//! mutations shows that what it verifies is true and that no false claim is verified.

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use quatlab::check::{check_source, StepTrace, Verdict};
use quatlab::laws::law::Law;
use quatlab::laws::without_laws;

fn steps(src: &str) -> Vec<StepTrace> {
    check_source("laws.proof", src).steps().cloned().collect()
}

fn names(n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("q{i}")).collect()
}

#[test]
fn every_law_is_verified_by_expansion() {
    for law in Law::ALL {
        let src = law.proof();
        let st = without_laws(|| steps(src));
        assert!(!st.is_empty(), "{law:?}: no steps\n{src}");
        for s in &st {
            assert_eq!(
                s.verdict,
                Verdict::Verified,
                "{law:?} ({}): line {} {}\n{src}",
                law.name(),
                s.line,
                s.message
            );
            assert!(s.laws.is_empty(), "{law:?}: decided by expansion only");
        }
    }
}

#[test]
fn the_identities_the_pass_derives_are_verified_by_expansion() {
    // `(p q) v (p q)* = p (q v q*) p*` follows from flat products and conjugation reversing
    // them; the others combine several laws.
    let src = "quaternion p, q, r\nvector v\nscalar a\n\
        claim (p q) v (p q)* = p (q v q*) p*\n\
        claim (p q r)* = r* q* p*\n\
        claim |p q r|² = |p|² |q|² |r|²\n\
        claim (a p q)* = a q* p*\n\
        claim (p q)⁻¹ = q* p*/(|p|² |q|²)\n\
        claim |p q*| = |p| |q|\n";
    for s in without_laws(|| steps(src)) {
        assert_eq!(
            s.verdict,
            Verdict::Verified,
            "line {}: {}",
            s.line,
            s.message
        );
    }
}

#[test]
fn the_laws_are_not_trusted_blindly_a_false_law_is_refuted() {
    // The same harness refutes the usual slips, so the test above can fail.
    let src = "quaternion p, q\nclaim (p q)* = p* q*\nclaim |p + q|² = |p|² + |q|²\n";
    for s in without_laws(|| steps(src)) {
        assert_eq!(
            s.verdict,
            Verdict::Refuted,
            "line {}: {}",
            s.line,
            s.message
        );
    }
}

fn conj_chain(n: usize) -> String {
    let q = names(n);
    let rev: Vec<String> = q.iter().rev().map(|x| format!("{x}*")).collect();
    format!(
        "quaternion {}\nclaim ({})* = {}\n",
        q.join(", "),
        q.join(" "),
        rev.join(" ")
    )
}

#[test]
fn a_long_conjugate_is_decided_by_the_laws_and_names_them() {
    let st = steps(&conj_chain(16));
    assert_eq!(st.len(), 1);
    assert_eq!(st[0].verdict, Verdict::Verified, "{}", st[0].message);
    assert!(st[0].message.contains("by the laws of the algebra"));
    let texts: Vec<String> = st[0].laws.iter().map(|l| l.text()).collect();
    assert_eq!(
        texts,
        vec!["conjugation reverses products, applied 15 times".to_string()]
    );
}

#[test]
fn a_small_step_is_decided_by_expansion_as_before() {
    let st = steps("quaternion p, q\nclaim (p q)* = q* p*\n");
    assert_eq!(st[0].verdict, Verdict::Verified);
    assert!(st[0].laws.is_empty());
    assert_eq!(st[0].message, "identically equal");
}

#[test]
fn the_laws_shapes_of_the_issue_are_verified_without_expanding() {
    let q = names(8);
    let units: String = q.iter().map(|x| format!("assume |{x}| = 1\n")).collect();
    let mats: Vec<String> = q.iter().map(|x| format!("matrix({x})")).collect();
    let q16 = names(16);
    let p16 = q16.join(" ");
    let mut nested = "v".to_string();
    for x in q16.iter().rev() {
        nested = format!("{x} ({nested}) {x}*");
    }
    let src = format!(
        "quaternion {}\nvector v\n{units}claim matrix({}) = {}\nclaim |{p16}|² = {}\nclaim ({p16}) v ({p16})* = {nested}\n",
        q16.join(", "),
        q.join(" "),
        mats.join(" "),
        q16.iter()
            .map(|x| format!("|{x}|²"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    let st = steps(&src);
    assert_eq!(st.len(), 3);
    for s in &st {
        assert_eq!(
            s.verdict,
            Verdict::Verified,
            "line {}: {}",
            s.line,
            s.message
        );
        assert!(!s.laws.is_empty(), "line {}", s.line);
    }
    assert!(st[0].laws[0].law.starts_with("matrix(p q)"));
}

#[test]
fn a_definition_that_mentions_itself_or_an_angle_makes_the_pass_decline() {
    // `p` is replaced by an expression in an angle: the pass declines and the expansion decides.
    let src = format!(
        "{}angle θ\nassume q1 = (sin(θ/2) [0, 0, 1], cos(θ/2))\nclaim ({})* = {}\n",
        conj_chain(10)
            .lines()
            .next()
            .map(|l| format!("{l}\n"))
            .unwrap_or_default(),
        names(10).join(" "),
        names(10)
            .iter()
            .rev()
            .map(|x| format!("{x}*"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    let st = steps(&src);
    assert!(st.iter().all(|s| s.laws.is_empty()), "{src}");
}

#[test]
fn lets_and_substitutions_are_inlined_as_the_evaluator_reads_them() {
    let q = names(12);
    let half = q[..6].join(" ");
    let rest = q[6..].join(" ");
    let tail: Vec<String> = q[2..].iter().rev().map(|x| format!("{x}*")).collect();
    let src = format!(
        "quaternion {}, r\nlet a = {half}\nlet b = {rest}\nassume r = q1 q2\n\
         claim (a b)* = b* a*\nclaim (r {})* = {} q2* q1*\nclaim (a b)* = a* b*\n",
        q.join(", "),
        q[2..].join(" "),
        tail.join(" ")
    );
    let st = steps(&src);
    for s in &st[..2] {
        assert_eq!(
            s.verdict,
            Verdict::Verified,
            "line {}: {}",
            s.line,
            s.message
        );
        assert!(!s.laws.is_empty(), "line {}", s.line);
    }
    assert_eq!(st[2].verdict, Verdict::Refuted, "{}", st[2].message);
    assert!(st[2].laws.is_empty());
}

#[test]
fn an_inverse_states_its_side_conditions() {
    let q = names(12);
    let inv: Vec<String> = q.iter().rev().map(|x| format!("{x}⁻¹")).collect();
    let src = format!(
        "quaternion {}\nclaim ({})⁻¹ = {}\n",
        q.join(", "),
        q.join(" "),
        inv.join(" ")
    );
    let st = steps(&src);
    assert_eq!(st[0].verdict, Verdict::Verified, "{}", st[0].message);
    assert_eq!(st[0].side_conditions.len(), 12);
    assert_eq!(
        st[0].side_conditions[11].text,
        "q1_x² + q1_y² + q1_z² + q1_w² ≠ 0"
    );
}

// ----- the property test -----

/// A letter of a word: the index of a quaternion and whether it is conjugated.
type Lt = (usize, bool);

fn letter(l: &Lt) -> String {
    format!("q{}{}", l.0 + 1, if l.1 { "*" } else { "" })
}

fn word(w: &[Lt]) -> String {
    w.iter().map(letter).collect::<Vec<_>>().join(" ")
}

/// The conjugate of a letter, as a letter written out.
fn conj_letter(l: &Lt) -> String {
    if l.1 {
        format!("q{}", l.0 + 1)
    } else {
        format!("q{}*", l.0 + 1)
    }
}

/// One of the shapes, true as built: its claim's two sides over the letters `rhs`, which a
/// mutation changes.
fn claim(shape: usize, w: &[Lt], rhs: &[Lt]) -> String {
    let lw = word(w);
    match shape {
        0 => format!(
            "claim ({lw})* = {}",
            rhs.iter()
                .rev()
                .map(conj_letter)
                .collect::<Vec<_>>()
                .join(" ")
        ),
        1 => format!(
            "claim |{lw}|² = {}",
            rhs.iter()
                .map(|l| format!("|{}|²", letter(l)))
                .collect::<Vec<_>>()
                .join(" ")
        ),
        2 => format!(
            "claim ({lw})⁻¹ = {}",
            rhs.iter()
                .rev()
                .map(|l| format!("({})⁻¹", letter(l)))
                .collect::<Vec<_>>()
                .join(" ")
        ),
        3 => format!(
            "claim matrix({lw}) = {}",
            rhs.iter()
                .map(|l| format!("matrix({})", letter(l)))
                .collect::<Vec<_>>()
                .join(" ")
        ),
        _ => format!("claim ({lw}) v ({})* = ({lw}) (v ({lw})*)", word(rhs)),
    }
}

/// A one-letter mutation of `w`, false for the shape: swap two neighbours with different
/// quaternions, flip a conjugate, or put another quaternion in one place (a norm's product
/// commutes and ignores conjugates, so there only the letter changes). `None` where the word
/// offers no such change.
fn mutate(shape: usize, w: &[Lt], kind: usize, at: usize, k: usize) -> Option<Vec<Lt>> {
    let mut m = w.to_vec();
    let i = at % w.len();
    let kind = if shape == 1 { 2 } else { kind % 3 };
    match kind {
        0 => {
            let j = (i..w.len() - 1).find(|&j| w[j].0 != w[j + 1].0)?;
            m.swap(j, j + 1);
        }
        1 => m[i].1 = !m[i].1,
        _ => m[i].0 = (m[i].0 + 1) % k,
    }
    Some(m)
}

fn source(shape: usize, k: usize, body: &str) -> String {
    let qs: Vec<String> = (1..=k).map(|i| format!("q{i}")).collect();
    let mut s = format!("quaternion {}\nvector v\n", qs.join(", "));
    if shape == 3 {
        for q in &qs {
            s.push_str(&format!("assume |{q}| = 1\n"));
        }
    }
    s.push_str(body);
    s.push('\n');
    s
}

fn case() -> impl Strategy<Value = (usize, usize, Vec<Lt>, usize, usize)> {
    (0usize..5, 2usize..6).prop_flat_map(|(shape, k)| {
        // Long words for the shapes that stay cheap when they are expanded or refuted at
        // points; the inverse and the matrix are rational or unit-constrained, and shorter.
        let max = match shape {
            2 | 3 => 12,
            _ => 64,
        };
        (
            Just(shape),
            Just(k),
            prop::collection::vec((0..k, any::<bool>()), 1..=max),
            0usize..3,
            0usize..64,
        )
    })
}

/// The number of cases of the property test.
const CASES: u32 = 40;

#[test]
fn true_shapes_are_verified_and_their_mutations_never_are() {
    use proptest::test_runner::{RngSeed, TestRunner};
    use std::cell::Cell;
    // 40 cases, each a true claim and (where the word allows one) a false mutation of it.
    let mut runner = TestRunner::new(Config {
        cases: CASES,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        // A fixed seed: the same cases on every run, so that CI does not depend on luck.
        rng_seed: RngSeed::Fixed(20261224),
        ..Config::default()
    });
    let (cases, by_laws, mutations, refuted, errors) = (
        Cell::new(0u32),
        Cell::new(0u32),
        Cell::new(0u32),
        Cell::new(0u32),
        Cell::new(0u32),
    );
    let longest = Cell::new(0usize);
    let bump = |c: &Cell<u32>| c.set(c.get() + 1);
    let result = runner.run(&case(), |(shape, k, w, kind, at)| {
        bump(&cases);
        longest.set(longest.get().max(w.len()));
        let src = source(shape, k, &claim(shape, &w, &w));
        let st = steps(&src);
        prop_assert_eq!(st.len(), 1);
        prop_assert_eq!(
            st[0].verdict,
            Verdict::Verified,
            "{}\n{}",
            src,
            st[0].message
        );
        if !st[0].laws.is_empty() {
            bump(&by_laws);
        }
        if let Some(m) = mutate(shape, &w, kind, at, k) {
            bump(&mutations);
            let src = source(shape, k, &claim(shape, &w, &m));
            let st = steps(&src);
            prop_assert_eq!(st.len(), 1);
            prop_assert!(
                matches!(st[0].verdict, Verdict::Refuted | Verdict::Error),
                "{}\n{:?}: {}",
                src,
                st[0].verdict,
                st[0].message
            );
            prop_assert!(st[0].laws.is_empty());
            if st[0].verdict == Verdict::Refuted {
                bump(&refuted);
                prop_assert!(st[0].witness.is_some());
            } else {
                bump(&errors);
            }
        }
        Ok(())
    });
    println!(
        "structural pass property test: {} cases (words of up to {} letters), {} true claims verified ({} by the laws), {} mutations: {} refuted at a witness, {} errors, none verified",
        cases.get(),
        longest.get(),
        cases.get(),
        by_laws.get(),
        mutations.get(),
        refuted.get(),
        errors.get()
    );
    if let Err(e) = result {
        panic!("{e}");
    }
    assert_eq!(cases.get(), CASES);
    assert!(by_laws.get() > 0 && refuted.get() > 0);
}

/// The conjugate of a product of `n` factors with the conjugates of the first two swapped.
fn conj_chain_swapped(n: usize) -> String {
    let q = names(n);
    let mut rev: Vec<String> = q.iter().rev().map(|x| format!("{x}*")).collect();
    rev.swap(n - 2, n - 1);
    format!(
        "quaternion {}\nclaim ({})* = {}\n",
        q.join(", "),
        q.join(" "),
        rev.join(" ")
    )
}

#[test]
fn a_long_flat_product_is_one_level_of_nesting_and_its_mutation_is_refuted() {
    // 64 and 100 factors under a conjugate: the chain of products is evaluated as one level,
    // so the points refute the mutation (with a witness the audit confirms) where the
    // evaluator's nesting limit of 64 stopped it before.
    for n in [64, 100] {
        let st = steps(&conj_chain_swapped(n));
        assert_eq!(st.len(), 1);
        assert_eq!(
            st[0].verdict,
            Verdict::Refuted,
            "n = {n}: {}",
            st[0].message
        );
        assert!(st[0].witness.is_some(), "n = {n}");
        assert!(st[0].laws.is_empty(), "n = {n}");
        assert_eq!(
            st[0].audit,
            Some(quatlab::audit::Audit::Confirmed),
            "n = {n}: {:?}",
            st[0].audit
        );
        let st = steps(&conj_chain(n));
        assert_eq!(
            st[0].verdict,
            Verdict::Verified,
            "n = {n}: {}",
            st[0].message
        );
    }
    // A long sum is a chain too: evaluated, not an error.
    let terms: Vec<String> = (1..=100).map(|i| format!("{i} a")).collect();
    let st = steps(&format!("scalar a\nclaim {} = 5050 a\n", terms.join(" + ")));
    assert_eq!(st[0].verdict, Verdict::Verified, "{}", st[0].message);
}

#[test]
fn real_nesting_still_meets_the_nesting_limit() {
    // Definitions in terms of one another nest: each `let` is a level of its own (two with its
    // product), so the 33rd of them is beyond the limit of 64 levels, an error that says so.
    let mut src = String::from("scalar a, b\nlet d0 = a\n");
    for i in 1..=40 {
        src.push_str(&format!("let d{i} = b d{}\n", i - 1));
    }
    src.push_str("claim d40 = a b^40\nclaim d20 = a b^20\n");
    let t = check_source("deep.proof", &src);
    let text = quatlab::render::text_file(&t);
    assert!(
        text.contains("the expression nests too deeply: more than 64 levels"),
        "{text}"
    );
    // The two claims are on lines 43 and 44 (the `let`s that fail are error steps of their own).
    let at = |line: usize| t.steps().find(|s| s.line == line).map(|s| s.verdict);
    assert_eq!(at(43), Some(Verdict::Error), "{text}");
    assert_eq!(at(44), Some(Verdict::Verified), "{text}");
}

#[test]
fn the_named_sizes_are_decided_by_the_laws_and_smaller_ones_by_expansion() {
    // From the conjugate of a product of four and the squared norm of a product of three, the
    // laws decide (their pass is far cheaper than the expansion); below, the expansion does, as
    // it always has. Either way the step has the f64 sample the expansion gives it: the same
    // point and the same numbers.
    let norm = |n: usize| {
        let q = names(n);
        let rhs: Vec<String> = q.iter().map(|x| format!("|{x}|²")).collect();
        format!(
            "quaternion {}\nclaim |{}|² = {}\n",
            q.join(", "),
            q.join(" "),
            rhs.join(" ")
        )
    };
    for (src, laws) in [
        (conj_chain(4), true),
        (conj_chain(7), true),
        (norm(3), true),
        (norm(4), true),
        (conj_chain(3), false),
        (norm(2), false),
    ] {
        let st = steps(&src);
        assert_eq!(st[0].verdict, Verdict::Verified, "{src}{}", st[0].message);
        assert_eq!(!st[0].laws.is_empty(), laws, "{src}");
        let expanded = without_laws(|| steps(&src));
        assert!(expanded[0].laws.is_empty(), "{src}");
        let (f, g) = (st[0].float.as_ref(), expanded[0].float.as_ref());
        assert!(f.is_some(), "{src}");
        assert_eq!(f, g, "{src}");
    }
}

#[test]
fn the_handout_shows_the_laws_in_the_justification() {
    let dir = std::env::temp_dir().join(format!("quatlab-laws-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    // The conjugate of a product of four (the smallest size the laws decide) and of sixteen.
    for (n, want) in [
        (
            4,
            "by the laws: conjugation reverses products, applied 3 times",
        ),
        (
            16,
            "by the laws: conjugation reverses products, applied 15 times",
        ),
    ] {
        let src = dir.join(format!("conj{n}.proof"));
        std::fs::write(&src, conj_chain(n)).expect("the proof is written");
        let out = dir.join(format!("conj{n}.html"));
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_quatlab"))
            .args(["handout", "--no-figures", "-o"])
            .arg(&out)
            .arg(&src)
            .output()
            .expect("the binary runs");
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let html = std::fs::read_to_string(&out).expect("the handout is written");
        assert!(html.contains(want), "n = {n}: {html}");
    }
}
