//! Exercise sheets: snapshots of one sheet in each format, determinism, the topics, and an
//! independent exact re-check of every answer in the key.

mod common;

use quatlab::check::{check_source, Verdict};
use quatlab::exercises::{generate, Piece, Sheet, SheetOptions, Topic};
use quatlab::handout::render_sheet as render;
use quatlab::handout::Format;

fn sheet(seed: u64) -> Sheet {
    generate(&SheetOptions {
        topics: Topic::ALL.to_vec(),
        count: 7,
        seed,
    })
    .unwrap_or_else(|e| panic!("{e}"))
}

macro_rules! snap {
    ($name:expr, $value:expr) => {
        common::snapshot_settings().bind(|| insta::assert_snapshot!($name, $value))
    };
}

#[test]
fn sheet_html() {
    snap!("exercises_seed42_html", render(&sheet(42), Format::Html));
}

#[test]
fn sheet_md() {
    snap!("exercises_seed42_md", render(&sheet(42), Format::Md));
}

#[test]
fn sheet_tex() {
    snap!("exercises_seed42_tex", render(&sheet(42), Format::Tex));
}

#[test]
fn the_same_seed_gives_the_same_sheet() {
    assert_eq!(sheet(9), sheet(9));
    assert_ne!(sheet(9), sheet(10));
}

#[test]
fn every_topic_is_on_a_full_sheet_in_order() {
    let s = sheet(1);
    let topics: Vec<Topic> = s.questions.iter().map(|q| q.topic).collect();
    assert_eq!(topics, Topic::ALL.to_vec());
}

/// The first formula of an answer, `LHS = RHS`, re-checked as a claim after the question's
/// definitions, which are read back from the question's `NAME = VALUE` formulas.
#[test]
fn every_answer_in_the_key_checks_exactly() {
    for seed in 0..6 {
        let s = generate(&SheetOptions {
            topics: Topic::ALL.to_vec(),
            count: 14,
            seed,
        })
        .unwrap_or_else(|e| panic!("{e}"));
        for (n, q) in s.questions.iter().enumerate() {
            assert!(
                !q.checked.is_empty(),
                "seed {seed} question {n} was not checked"
            );
            let mut src = String::new();
            for p in &q.intro {
                if let Piece::Math(m) | Piece::Display(m) = p {
                    if let Some((name, value)) = m.split_once(" = ") {
                        if name.chars().all(|c| c.is_alphanumeric()) {
                            src.push_str(&format!("let {name} = {value}\n"));
                        }
                    }
                }
            }
            for part in &q.parts {
                let Some(Piece::Math(a) | Piece::Display(a)) = part.answer.first() else {
                    panic!("an answer without a formula")
                };
                let claim = a
                    .strip_prefix("q = ")
                    .map(|rhs| format!("matrix({rhs}) = M"))
                    .unwrap_or_else(|| a.clone());
                src.push_str(&format!("claim {claim}\n"));
            }
            let f = check_source("<key>", &src);
            assert!(f.syntax_errors.is_empty(), "{src}\n{:?}", f.syntax_errors);
            assert!(f.steps().count() >= q.parts.len(), "{src}");
            for st in f.steps() {
                assert_eq!(
                    st.verdict,
                    Verdict::Verified,
                    "seed {seed} question {n}:\n{src}\n{st:?}"
                );
            }
        }
    }
}

#[test]
fn matrix_to_quaternion_includes_half_turns() {
    let s = generate(&SheetOptions {
        topics: vec![Topic::FromMatrix],
        count: 4,
        seed: 5,
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let halves = s
        .questions
        .iter()
        .filter(|q| q.checked.iter().any(|c| c == "trace(M) = -1"))
        .count();
    assert_eq!(halves, 2);
}

#[test]
fn numbers_are_pleasant() {
    // Denominators of the given quaternions stay small (Pythagorean quadruples up to 7).
    let s = sheet(3);
    for q in &s.questions {
        for p in &q.intro {
            if let Piece::Math(m) = p {
                if let Some((_, den)) = m.rsplit_once(")/") {
                    let d: i64 = den.trim().parse().unwrap_or(0);
                    assert!((2..=7).contains(&d), "{m}");
                }
            }
        }
    }
}
