//! The independent audit (`quatlab::audit`): a wrong decision, injected through the test-only
//! hook, is caught and becomes an `error` that says it is an internal disagreement; honest
//! verdicts pass it; and over the whole corpus the `f64` column never contradicts a verdict
//! beyond its error bound.

use quatlab::audit::testing::{corrupt_decisions, Corruption};
use quatlab::audit::Audit;
use quatlab::check::{check_source, FileTrace, Verdict};
use quatlab::driver::check_paths;
use quatlab::lang::Rel;
use std::path::{Path, PathBuf};

/// Checks `src` with the decisions corrupted as `kind` (the hook is per thread).
fn corrupted(kind: Corruption, src: &str) -> FileTrace {
    corrupt_decisions(Some(kind));
    let t = check_source("corrupted.proof", src);
    corrupt_decisions(None);
    t
}

fn assert_all_disagree(t: &FileTrace) {
    let steps: Vec<_> = t.steps().collect();
    assert!(!steps.is_empty());
    for s in steps {
        assert_eq!(
            s.verdict,
            Verdict::Error,
            "line {}: {} ({})",
            s.line,
            s.verdict.as_str(),
            s.message
        );
        assert!(
            s.message.starts_with("internal disagreement"),
            "line {}: {}",
            s.line,
            s.message
        );
        assert!(matches!(s.audit, Some(Audit::Disagreement(_))));
    }
}

#[test]
fn a_refutation_where_the_step_holds_is_caught() {
    // Every step here holds; the corrupted decision refutes each at its sample point.
    let src = "scalar x\nclaim 2 < 3\nclaim π^2 ≠ 10\nassume x > 0\nclaim x + 1/x ≥ 2\nclaim x^2 + 1 > x\n";
    let honest = check_source("honest.proof", src);
    assert!(honest.steps().all(|s| s.verdict == Verdict::Verified));
    let t = corrupted(Corruption::RefuteVerified, src);
    assert_all_disagree(&t);
    let m = &t
        .steps()
        .nth(2)
        .map(|s| s.message.clone())
        .unwrap_or_default();
    assert!(m.contains("the relation holds"), "{m}");
}

#[test]
fn a_verified_inequality_that_fails_is_caught() {
    // Every step here is false somewhere on its assumption set; the corrupted decision
    // verifies each, and the probes find a point where it fails (θ = 180°, a closed end).
    let src = "scalar x\nangle θ\nclaim x^2 > 1/4\nclaim x + 1 ≥ 2 x\nsection: r\nassume 0° ≤ θ ≤ 180°\nclaim cos θ > -1\nclaim sin θ > 0\n";
    let honest = check_source("honest.proof", src);
    assert!(
        honest.steps().all(|s| s.verdict == Verdict::Refuted),
        "{:?}",
        honest.steps().map(|s| &s.message).collect::<Vec<_>>()
    );
    let t = corrupted(Corruption::VerifyRefuted, src);
    assert_all_disagree(&t);
    let m = t
        .steps()
        .nth(2)
        .map(|s| s.message.clone())
        .unwrap_or_default();
    assert!(m.contains("θ = 1°") || m.contains("θ = 180°"), "{m}");
}

#[test]
fn a_refutation_at_an_angle_where_the_step_holds_is_caught() {
    // The corrupted decision refutes a true inequality at its sample point, an angle given by
    // its cosine and sine: the audit reads the angle from them and finds the step holding.
    let src = "angle θ\nassume 0° < θ < 90°\nclaim sin θ > 0\n";
    let t = corrupted(Corruption::RefuteVerified, src);
    assert_all_disagree(&t);
}

#[test]
fn honest_verdicts_pass_the_audit() {
    let src = "scalar x, y\nangle θ\nquaternion q\nclaim x^2 + y = y + 2 x\nclaim π^2 ≠ 10\nclaim sqrt(x^2) ≠ x\nclaim |q|^2 ≥ 0\nsection: a\nassume 0° < θ < 90°\nclaim cos θ > 1/2\nclaim cos θ < 1\nclaim sin(θ)^2 + cos(θ)^2 = 1\nsection: b\nassume x > 0\nclaim x + 1/x ≥ 2\nclaim x > 1\n";
    let t = check_source("honest.proof", src);
    let mut audited = 0;
    for s in t.steps() {
        assert!(
            !matches!(s.audit, Some(Audit::Disagreement(_))),
            "line {}: {}",
            s.line,
            s.message
        );
        if matches!(s.audit, Some(Audit::Confirmed | Audit::Probed)) {
            audited += 1;
        }
    }
    assert!(audited >= 6, "{audited} steps audited");
}

/// Wrong decisions quatlab has been found to make: each must come out with its true verdict,
/// or as an error (the audit's internal disagreement among them); never with the wrong verdict.
#[test]
fn known_wrong_decisions_never_stand() {
    let cases: [(&str, Verdict); 4] = [
        // π is a number, not a free symbol: π² ≈ 9.87 > 9.
        ("claim π^2 > 9\n", Verdict::Verified),
        // θ = 0 is outside the range: θ² > 0 on (0°, 90°).
        (
            "angle θ\nassume 0° < θ < 90°\nclaim θ^2 > 0\n",
            Verdict::Verified,
        ),
        // θ = 180° is in the range and cos 180° = -1.
        (
            "angle θ\nassume 0° < θ ≤ 180°\nclaim cos θ > -1\n",
            Verdict::Refuted,
        ),
        // On (0°, 90°) θ > 0, so sqrt(θ²) = θ everywhere: the ≠ is false.
        (
            "angle θ\nassume 0° < θ < 90°\nclaim sqrt(θ^2) ≠ θ\n",
            Verdict::Refuted,
        ),
    ];
    for (src, want) in cases {
        let t = check_source("known.proof", src);
        for s in t.steps() {
            // An error is honest (the audit's disagreement, or a decision that says it cannot
            // tell); a verdict other than the true one is not.
            let honest_error = s.verdict == Verdict::Error;
            assert!(
                s.verdict == want || honest_error,
                "{src}: {} ({}), expected {}",
                s.verdict.as_str(),
                s.message,
                want.as_str()
            );
        }
    }
}

/// The files of the corpus: the data files, the lecture and the reference.
fn corpus() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    vec![
        root.join("tests/data"),
        root.join("proofs"),
        root.join("docs/reference.md"),
    ]
}

/// A number printed by the `f64` column (`1.5`, `-2.3e-17`); the largest magnitude of a
/// printed value `(a, b, c, d)`.
fn magnitude(s: &str) -> f64 {
    s.split([',', '(', ')', '[', ']', ';'])
        .filter_map(|x| x.trim().parse::<f64>().ok())
        .fold(0.0, |m, x| m.max(x.abs()))
}

/// The relative bound within which the `f64` column may differ from the exact verdict.
const REL_BOUND: f64 = 1e-6;

/// Known contradictions, where the `f64` column is wrong and the exact verdict right: `f64`
/// cannot reduce an angle of `10^20` or `2^70` degrees (the product with π/180 keeps no digit
/// of the angle modulo a turn), while exactly `10^20 ≡ 280` and `2^70 ≡ 304 (mod 360)`, so the
/// verified steps are right. Listed by path suffix and line.
const KNOWN_F64_FAILURES: [(&str, usize); 4] = [
    ("tests/data/ok/review-degrees-written-out.proof", 4),
    ("tests/data/ok/review-degrees-written-out.proof", 5),
    ("tests/data/ok/review-degrees-written-out.proof", 6),
    ("tests/data/ok/review-degrees-written-out.proof", 9),
];

#[test]
fn the_f64_column_never_contradicts_a_verdict() {
    let files = check_paths(&corpus());
    let mut problems = Vec::new();
    let mut compared = 0;
    for f in &files {
        for s in f.steps() {
            let (Some(fl), Some(rel)) = (&s.float, s.relation.rel()) else {
                continue;
            };
            if KNOWN_F64_FAILURES
                .iter()
                .any(|(p, l)| f.path.ends_with(p) && *l == s.line)
            {
                continue;
            }
            // A side f64 cannot represent (`10^400` overflows: `NaN` or `inf`) says nothing
            // about the verdict; the report prints it as such, with no difference beside it.
            let not_finite = |x: &str| x.contains("NaN") || x.contains("inf");
            if not_finite(&fl.lhs) || not_finite(&fl.rhs) {
                continue;
            }
            let scale = 1f64.max(magnitude(&fl.lhs)).max(magnitude(&fl.rhs));
            let tol = REL_BOUND * scale;
            let scalar = |x: &str| x.trim().parse::<f64>().ok();
            let at = format!(
                "{}:{}: {} {} {} ({}; f64 lhs {}, rhs {}, diff {})",
                f.path,
                s.line,
                s.lhs,
                rel.as_str(),
                s.rhs,
                s.verdict.as_str(),
                fl.lhs,
                fl.rhs,
                fl.diff
            );
            match (s.verdict, rel) {
                (Verdict::Verified | Verdict::ErratumHolds, Rel::Eq | Rel::Sim) => {
                    compared += 1;
                    if fl.diff.is_nan() || fl.diff > tol {
                        problems.push(format!("a verified equality differs in f64: {at}"));
                    }
                }
                (v, r) if r.is_order() && v != Verdict::Error => {
                    let (Some(l), Some(rr)) = (scalar(&fl.lhs), scalar(&fl.rhs)) else {
                        continue;
                    };
                    compared += 1;
                    // Whether the f64 values satisfy the relation beyond the bound, and
                    // whether they violate it beyond the bound (the printed values give the
                    // order, `diff` its size).
                    let beyond = fl.diff > tol;
                    let (holds, fails) = match r {
                        Rel::Lt | Rel::Le => (l < rr && beyond, l > rr && beyond),
                        _ => (l > rr && beyond, l < rr && beyond),
                    };
                    let verified = matches!(v, Verdict::Verified | Verdict::ErratumHolds);
                    if verified && fails {
                        problems.push(format!("a verified inequality fails in f64: {at}"));
                    }
                    if !verified && holds {
                        problems.push(format!(
                            "a refuted inequality holds in f64 at its witness: {at}"
                        ));
                    }
                }
                _ => {}
            }
        }
    }
    assert!(compared > 500, "only {compared} steps compared");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_corpus_has_no_disagreement() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let files = check_paths(&[root.join("tests/data/sound"), root.join("tests/data/ok")]);
    let found: Vec<String> = files
        .iter()
        .flat_map(|f| {
            f.steps()
                .filter(|s| matches!(s.audit, Some(Audit::Disagreement(_))))
                .map(move |s| format!("{}:{}: {}", f.path, s.line, s.message))
        })
        .collect();
    assert!(found.is_empty(), "{}", found.join("\n"));
}
