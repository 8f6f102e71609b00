//! The lecture as executable proofs: every literate document (`*.md`) in `proofs/` checks with
//! exit status 0, every step marked `erratum` is refuted and every other step verified, and the
//! text trace of each file is pinned by a snapshot in the top-level `snapshots/`.

use quatlab::check::{exit_code, Verdict};
use quatlab::driver::check_path;
use quatlab::render::text_file;
use std::path::Path;

mod common;
use common::{rel, snapshot_settings};

#[test]
fn every_lecture_proof_checks() {
    snapshot_settings().bind(|| {
        insta::glob!("../proofs", "*.md", |path| {
            let trace = check_path(Path::new(&rel(path)));
            assert!(
                trace.syntax_errors.is_empty(),
                "{}: {:?}",
                trace.path,
                trace.syntax_errors
            );
            assert_eq!(
                exit_code(std::slice::from_ref(&trace)),
                0,
                "{}",
                text_file(&trace)
            );
            let mut steps = 0;
            for s in trace.steps() {
                steps += 1;
                if s.erratum.is_some() || s.mistake.is_some() {
                    assert_eq!(
                        s.verdict,
                        Verdict::Erratum,
                        "{}:{} is marked erratum or mistake",
                        trace.path,
                        s.line
                    );
                } else {
                    assert_eq!(
                        s.verdict,
                        Verdict::Verified,
                        "{}:{}: {}",
                        trace.path,
                        s.line,
                        s.message
                    );
                }
            }
            assert!(steps > 0, "{} has no steps", trace.path);
            insta::assert_snapshot!(text_file(&trace));
        });
    });
}

#[test]
fn the_lecture_has_its_errata() {
    // The slides' mistakes that the checker confirms, by file: three transposed Euler
    // matrices and their product, the 2π periodicity, the vector-part variable, and the
    // slips of the q p q* proof; and in the first part one more, the lecture's point about
    // the order of rotation stated as the slip a student makes (with the detector's hint).
    let expect = [
        ("proofs/01-euler-transforms.md", 5),
        ("proofs/04-quaternion-basis-and-hamilton-product.md", 1),
        ("proofs/05-conjugate.md", 1),
        ("proofs/08-qpq-rotation.md", 4),
    ];
    for (file, n) in expect {
        let t = check_path(Path::new(file));
        let errata = t.steps().filter(|s| s.verdict == Verdict::Erratum).count();
        assert_eq!(errata, n, "{file}");
    }
}

#[test]
fn the_whole_lecture_is_literate_and_complete() {
    // The lecture is written as literate documents only, and together they keep every check
    // of the lecture: at least 201 verified steps and exactly the 11 errata above (the
    // slides' 10 and the order of rotation).
    let mut docs = Vec::new();
    for entry in std::fs::read_dir("proofs").expect("proofs/ is readable") {
        let path = entry.expect("a directory entry").path();
        assert_ne!(
            path.extension().and_then(|x| x.to_str()),
            Some("proof"),
            "{} is not a literate document",
            path.display()
        );
        if path.extension().is_some_and(|x| x == "md") {
            docs.push(path);
        }
    }
    assert_eq!(docs.len(), 10, "one document per part of the lecture");
    let traces: Vec<_> = docs.iter().map(|p| check_path(p)).collect();
    assert_eq!(exit_code(&traces), 0);
    let count = |v: Verdict| {
        traces
            .iter()
            .flat_map(|t| t.steps())
            .filter(|s| s.verdict == v)
            .count()
    };
    assert!(
        count(Verdict::Verified) >= 201,
        "{}",
        count(Verdict::Verified)
    );
    assert_eq!(count(Verdict::Erratum), 11);
}
