//! Every hint, applied as it says, makes its step hold: the hint's rewritten step (with the
//! assumption it names, when it names one) is put in place of the refuted step and checked
//! again, exactly, by the ordinary checker. And each slip the checker knows has a case whose
//! hint names it.

use quatlab::check::{check_source, StepTrace, Verdict};
use quatlab::driver::check_path;
use quatlab::lang::ast::Rel;
use std::path::{Path, PathBuf};

fn files(dir: &str) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    matches!(
                        p.extension().and_then(|e| e.to_str()),
                        Some("proof") | Some("md")
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

/// The file's text with line `line` replaced by the rewritten step (after its assumption),
/// and the line the rewritten step is on.
fn rewritten(
    src: &str,
    line: usize,
    assume: Option<&str>,
    lhs: &str,
    rhs: &str,
) -> (String, usize) {
    let mut out = String::new();
    let mut at = line;
    for (i, l) in src.lines().enumerate() {
        if i + 1 == line {
            if let Some(a) = assume {
                out.push_str(&format!("assume {a}\n"));
                at = line + 1;
            }
            out.push_str(&format!("claim {lhs} = {rhs}\n"));
        } else {
            out.push_str(l);
            out.push('\n');
        }
    }
    (out, at)
}

fn recheck(path: &Path, src: &str) -> Vec<StepTrace> {
    let name = path.to_string_lossy().to_string();
    let t = if name.ends_with(".md") {
        quatlab::driver::check_literate(&name, src)
    } else {
        check_source(&name, src)
    };
    t.steps().cloned().collect()
}

/// Checks every hint of every step of the files in `dir`; returns how many were re-checked.
fn every_hint_holds(dir: &str) -> usize {
    let mut n = 0;
    for path in files(dir) {
        let src = std::fs::read_to_string(&path).unwrap_or_default();
        let t = check_path(&path);
        for s in t.steps() {
            for h in &s.hints {
                let r = &h.step();
                let (text, at) = rewritten(&src, s.line, r.assume.as_deref(), &r.lhs, &r.rhs);
                let steps = recheck(&path, &text);
                let step = steps
                    .iter()
                    .find(|x| x.line == at && x.relation.rel() == Some(Rel::Eq));
                assert!(
                    step.is_some_and(|x| x.verdict == Verdict::Verified),
                    "{}:{}: the hint `{}` rewrites the step to `{} = {}`{}, which does not hold: {:?}",
                    path.display(),
                    s.line,
                    h.text(),
                    r.lhs,
                    r.rhs,
                    r.assume
                        .as_ref()
                        .map(|a| format!(" under `assume {a}`"))
                        .unwrap_or_default(),
                    step.map(|x| (&x.verdict, &x.message))
                );
                n += 1;
            }
        }
    }
    n
}

#[test]
fn every_hint_of_the_bad_inputs_holds_when_applied() {
    let n = every_hint_holds("tests/data/err");
    assert!(n >= 15, "only {n} hints were re-checked");
}

#[test]
fn every_hint_of_the_lecture_holds_when_applied() {
    every_hint_holds("proofs");
}

/// The hints of the one refuted (or error) step of a small file.
fn hints_of(src: &str) -> Vec<String> {
    let t = check_source("t.proof", src);
    t.steps()
        .filter(|s| matches!(s.verdict, Verdict::Refuted | Verdict::Error))
        .flat_map(|s| s.hints.iter().map(|h| h.text()))
        .collect()
}

fn has(hints: &[String], needle: &str) -> bool {
    hints.iter().any(|h| h.contains(needle))
}

#[test]
fn each_slip_has_its_hint() {
    let cases: [(&str, &str); 9] = [
        (
            "claim axis_angle([0, 0, 1], 60°) = (0, 0, √3/2, 1/2)\n",
            "the forgotten half angle: the step holds with `axis_angle([0, 0, 1], 120°)`",
        ),
        (
            "vector u\nangle θ\nassume |u| = 1\nclaim axis_angle(u, θ) = (sin θ u, cos θ)\n",
            "the forgotten half angle",
        ),
        (
            "angle θ\nclaim matrix(axis_angle([0, 0, 1], θ)) = R_z(θ/2)\n",
            "the half angle taken twice",
        ),
        (
            "claim axis_angle([1, 0, 0], 45°) = (sin(45°), 0, 0, cos(45°))\n",
            "the forgotten half angle",
        ),
        (
            "quaternion q, p\nassume |q| = 1\nassume p_w = 0\nclaim (matrix(q) p_v, 0) = q* p q\n",
            "the conjugate on the wrong side: the step holds with `q p q*`",
        ),
        ("quaternion q\nclaim inverse(q) = q*\n", "`assume |q| = 1`"),
        (
            "angle α, γ\nclaim R_z(α) R_x(0) R_z(γ) = R_z(α - γ)\n",
            "the difference of the angles written for their sum",
        ),
        ("claim cos(60) = 1/2\n", "degrees for radians"),
        (
            "angle θ\nclaim sin(2θ) = sin θ cos θ\n",
            "a dropped factor 2 in the double angle",
        ),
    ];
    for (src, needle) in cases {
        let h = hints_of(src);
        assert!(has(&h, needle), "{src}: no hint with {needle:?} in {h:?}");
    }
}

#[test]
fn the_convention_hint_only_when_the_convention_explains_it() {
    // A product with one negated angle is not a matrix in the other convention.
    let h = hints_of("angle α, γ\nclaim R_z(α) R_x(0) R_z(γ) = R_z(α - γ)\n");
    assert!(!has(&h, "row-vector"), "{h:?}");
    // A single rotation with the negated angle is its transpose: the convention explains it.
    let h = hints_of("angle θ\nclaim R_x(θ) = transpose(R_x(-θ))\nclaim R_x(θ) = R_x(-θ)\n");
    assert!(has(&h, "row-vector"), "{h:?}");
}

#[test]
fn no_hint_that_does_not_make_the_step_hold() {
    // Neither half nor double the angle, nor any other slip, explains this step.
    let h = hints_of("claim axis_angle([0, 0, 1], 60°) = (0, 0, 1/3, 1/2)\n");
    assert!(h.is_empty(), "{h:?}");
    // With the unit assumption in force the inverse hint has nothing to add.
    let h = hints_of("quaternion q\nassume |q| = 1\nclaim inverse(q) = -q*\n");
    assert!(!has(&h, "assume |q| = 1"), "{h:?}");
    // A step that is false even for unit quaternions gets no inverse hint.
    let h = hints_of("quaternion q\nclaim inverse(q) = q\n");
    assert!(!has(&h, "assume"), "{h:?}");
}
