//! The command line: exit codes 0 / 1 / 2 and the JSON report's shape, which other tools rely on.

use std::process::Command;

fn quatlab(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_quatlab"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_lecture_exits_zero() {
    let (code, out, _) = quatlab(&["check", "proofs"]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("total summary:"));
    assert!(out.contains("erratum"));
}

#[test]
fn a_refuted_step_exits_one() {
    let (code, out, _) = quatlab(&["check", "tests/data/err/transposed-matrix.proof"]);
    assert_eq!(code, 1);
    assert!(out.contains("refuted"));
    assert!(out.contains("R_z(-90°)"), "{out}");
}

#[test]
fn errors_and_erratum_holds_exit_one() {
    assert_eq!(
        quatlab(&["check", "tests/data/err/sign-ambiguity.proof"]).0,
        1
    );
    assert_eq!(
        quatlab(&["check", "tests/data/err/erratum-holds.proof"]).0,
        1
    );
}

#[test]
fn syntax_errors_unreadable_files_and_bad_arguments_exit_two() {
    let (code, out, _) = quatlab(&["check", "tests/data/err/infix-star.proof"]);
    assert_eq!(code, 2);
    assert!(out.contains("tests/data/err/infix-star.proof:"), "{out}");
    assert_eq!(quatlab(&["check", "no/such/file.proof"]).0, 2);
    assert_eq!(quatlab(&["check"]).0, 2);
    assert_eq!(quatlab(&["frobnicate"]).0, 2);
    assert_eq!(quatlab(&["check", "--format", "yaml", "proofs"]).0, 2);
}

#[test]
fn json_has_the_contract_shape() {
    let (code, out, _) = quatlab(&[
        "check",
        "--format",
        "json",
        "proofs/10-quaternion-matrix.md",
        "tests/data/err/product-order.proof",
    ]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    let files = v["files"].as_array().expect("files");
    assert_eq!(files.len(), 2);
    for f in files {
        assert!(f["path"].is_string());
        assert!(f["title"].is_string() || f["title"].is_null());
        for s in f["steps"].as_array().expect("steps") {
            assert!(s["line"].is_u64());
            assert!(["=", "≠", "~", "let", "assume", "claim", "with", "show"]
                .contains(&s["relation"].as_str().unwrap_or("")));
            assert!(["verified", "refuted", "erratum", "erratum-holds", "error"]
                .contains(&s["verdict"].as_str().unwrap_or("")));
            assert!(s["message"].is_string());
        }
    }
    let sum = &v["summary"];
    for k in ["verified", "refuted", "erratum", "erratum_holds", "error"] {
        assert!(sum[k].is_u64(), "summary.{k}");
    }
    assert_eq!(sum["refuted"], 1);
    let refuted = files[1]["steps"]
        .as_array()
        .and_then(|s| s.iter().find(|s| s["verdict"] == "refuted"))
        .cloned()
        .unwrap_or_default();
    assert!(refuted["witness"]["residual"].is_string());
    assert!(refuted["hints"].as_array().is_some_and(|h| !h.is_empty()));
}

#[test]
fn show_evaluates_an_expression() {
    let (code, out, _) = quatlab(&["show", "cos(22.5°)"]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("√(2 + √2)/2"), "{out}");
    assert!(out.contains("0.92388"), "{out}");
    // Every rational number of degrees is exact; one radian is not.
    let (code, out, _) = quatlab(&["show", "cos(1°)"]);
    assert_eq!(code, 0, "{out}");
    assert!(
        out.contains("cos(1°), a root of 281474976710656 x^48"),
        "{out}"
    );
    assert!(out.contains("(degree 48)"), "{out}");
    let (code, out, _) = quatlab(&["show", "cos(1)"]);
    assert_eq!(code, 1, "{out}");
    let (code, _, _) = quatlab(&["show", "a * b"]);
    assert_eq!(code, 2);
}

#[test]
fn the_file_time_limit_reports_every_remaining_statement() {
    // Each claim is a tight strict inequality on an arc with a strict end, which ends
    // undecided at its work budget after a fraction of a second; with a per-file limit of a
    // tenth of a second, the statements after the first are errors naming the limit, each on
    // its own line.
    let dir = std::env::temp_dir().join(format!("quatlab-file-limit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let path = dir.join("slow.proof");
    let text = "title: slow statements\nangle θ\nassume 0° < θ < 120°\nclaim cos θ > -1/2\nclaim cos θ > -1/2\nlet c = cos θ\nclaim c > -1/2\nshow c\n";
    std::fs::write(&path, text).expect("the file is written");
    let p = path.to_string_lossy().into_owned();
    let (code, out, err) = quatlab(&[
        "check",
        "--format",
        "json",
        "--max-seconds-per-file",
        "0.1",
        &p,
    ]);
    assert_eq!(code, 1, "{out}{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let steps = v["files"][0]["steps"].as_array().expect("steps");
    let lines: Vec<u64> = steps.iter().filter_map(|s| s["line"].as_u64()).collect();
    // Every statement after the first claim appears with its line.
    for line in [5, 6, 7, 8] {
        assert!(lines.contains(&line), "line {line} is missing: {out}");
    }
    let last = steps.last().expect("a step");
    assert_eq!(last["line"], 8, "{out}");
    assert_eq!(last["verdict"], "error", "{out}");
    let msg = last["message"].as_str().unwrap_or_default();
    assert!(msg.contains("--max-seconds-per-file"), "{msg}");
    assert!(msg.contains("time limit of 0.1 s"), "{msg}");
    // No verdict other than an error after the limit.
    for s in steps {
        if s["line"].as_u64().is_some_and(|l| l > 4) {
            assert_eq!(s["verdict"], "error", "{out}");
        }
    }
    // With the default limit the same file is checked in full.
    let (_, out, _) = quatlab(&["check", "--format", "json", &p]);
    assert!(!out.contains("--max-seconds-per-file"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A scratch directory with the files `files` (name, text), removed by the caller.
fn scratch_files(name: &str, files: &[(&str, &str)]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("quatlab-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    for (f, text) in files {
        std::fs::write(dir.join(f), text).expect("the file is written");
    }
    dir
}

/// Verified steps (lines 4, 7 and 9), a refuted step in a chain (line 8) and a refuted claim
/// (line 5), under a section.
const MIXED: &str = "title: mixed\nsection: Products\nquaternion p, q\nclaim (p q)* = q* p*\nclaim (p q)* = p* q*\nclaim |p q|²\n  = (p q)(p q)*\n  = p q p* q*\n  = |p|² |q|²\n";

/// The lines of the report that belong to the step reported at `line`: its own line and the
/// indented lines under it.
fn step_block(report: &str, line: usize) -> String {
    let head = format!("{line:>4} |   =");
    let mut out = Vec::new();
    let mut inside = false;
    for l in report.lines() {
        if l.starts_with(&head) {
            inside = true;
        } else if inside && !l.starts_with("     |") {
            break;
        }
        if inside {
            out.push(l);
        }
    }
    out.join("\n")
}

#[test]
fn failures_shows_only_the_failing_steps_and_the_summary() {
    let dir = scratch_files("failures", &[("mixed.proof", MIXED)]);
    let p = dir.join("mixed.proof").to_string_lossy().into_owned();
    let (code, full, _) = quatlab(&["check", &p]);
    assert_eq!(code, 1, "{full}");
    assert_eq!(full.matches("✓ verified").count(), 3, "{full}");
    assert_eq!(full.matches("✗ refuted").count(), 2, "{full}");
    let (code, out, _) = quatlab(&["check", "--failures", &p]);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.starts_with(&format!("file: {p}\ntitle: mixed\n")),
        "{out}"
    );
    assert!(!out.contains("✓ verified"), "{out}");
    assert_eq!(out.matches("✗ refuted").count(), 2, "{out}");
    // Each refuted step comes after its section and its claim's first line; the verified
    // claim on line 4 and the verified steps on lines 7 and 9 are left out.
    assert_eq!(out.matches("§ Products").count(), 1, "{out}");
    assert!(
        out.contains("   5 | claim (p q)*\n   5 |   = p* q*\n"),
        "{out}"
    );
    assert!(
        out.contains("   6 | claim |p q|²\n   8 |   = p q p* q*\n"),
        "{out}"
    );
    for absent in ["   4 |", "   7 |", "   9 |"] {
        assert!(!out.contains(absent), "{absent} in {out}");
    }
    // The witness stays with the refuted steps.
    assert_eq!(out.matches("witness:").count(), 2, "{out}");
    assert!(
        out.trim_end()
            .ends_with("summary: 3 verified, 2 refuted, 0 erratum, 0 erratum-holds, 0 error"),
        "{out}"
    );
    // Several files: a file with nothing failing is left out, the total counts it.
    let (code, out, _) = quatlab(&[
        "check",
        "--failures",
        "examples/conjugate.md",
        &p,
        "tests/data/err/infix-star.proof",
    ]);
    assert_eq!(code, 2, "{out}");
    assert!(!out.contains("examples/conjugate.md"), "{out}");
    assert!(out.contains(&format!("file: {p}\n")), "{out}");
    assert!(
        out.contains("syntax error:\ntests/data/err/infix-star.proof:9:9:"),
        "{out}"
    );
    assert!(
        out.trim_end().ends_with(
            "total summary: 8 verified, 2 refuted, 1 erratum, 0 erratum-holds, 0 error, 1 syntax error"
        ),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn quiet_shows_only_the_summary_and_the_syntax_errors() {
    let dir = scratch_files("quiet", &[("mixed.proof", MIXED)]);
    let p = dir.join("mixed.proof").to_string_lossy().into_owned();
    for flag in ["--quiet", "-q"] {
        let (code, out, _) = quatlab(&["check", flag, &p]);
        assert_eq!(code, 1, "{out}");
        assert_eq!(
            out,
            "summary: 3 verified, 2 refuted, 0 erratum, 0 erratum-holds, 0 error\n"
        );
    }
    let (code, out, _) = quatlab(&["check", "--quiet", "proofs"]);
    assert_eq!(code, 0, "{out}");
    assert_eq!(out.lines().count(), 1, "{out}");
    assert!(out.starts_with("total summary: "), "{out}");
    // A syntax error is a failure the reader must see: one line each, then the summary.
    let (code, out, _) = quatlab(&["check", "--quiet", "tests/data/err/infix-star.proof"]);
    assert_eq!(code, 2, "{out}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 2, "{out}");
    assert!(
        lines[0].starts_with("tests/data/err/infix-star.proof:9:9: `*` is the conjugate"),
        "{out}"
    );
    assert!(lines[1].ends_with(", 0 error, 1 syntax error"), "{out}");
    let (code, out, _) = quatlab(&["check", "-q", "no/such/file.proof"]);
    assert_eq!(code, 2, "{out}");
    assert!(out.starts_with("no/such/file.proof: "), "{out}");
    assert!(
        out.trim_end().ends_with(", 0 error, 1 file not checked"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_views_are_for_the_text_report() {
    // JSON is always the whole report: a view with it is a wrong command line.
    for flag in ["--failures", "--quiet"] {
        let (code, out, err) = quatlab(&["check", flag, "--format", "json", "proofs"]);
        assert_eq!(code, 2, "{out}");
        assert!(out.is_empty(), "{out}");
        assert!(err.contains("--format json"), "{err}");
    }
    let (code, _, _) = quatlab(&["check", "--failures", "--quiet", "proofs"]);
    assert_eq!(code, 2);
    // The JSON report is the same as ever: every step, with its f64 evaluation.
    let (code, out, _) = quatlab(&["check", "--format", "json", "examples/conjugate.md"]);
    assert_eq!(code, 0, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    let steps = v["files"][0]["steps"].as_array().expect("steps");
    assert_eq!(steps.len(), 5, "{out}");
    assert!(steps.iter().all(|s| s["f64"].is_object()), "{out}");
    assert_eq!(v["summary"]["verified"], 4);
    // The help names literate documents.
    let (code, out, _) = quatlab(&["check", "--help"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("*.proof files and literate *.md documents"),
        "{out}"
    );
    assert!(
        out.contains("--failures") && out.contains("--quiet"),
        "{out}"
    );
    let (_, out, _) = quatlab(&["--help"]);
    assert!(out.contains("literate *.md documents"), "{out}");
    let (_, out, _) = quatlab(&["handout", "--help"]);
    assert!(out.contains("literate *.md documents"), "{out}");
}

#[test]
fn a_syntax_error_is_counted_in_the_summary() {
    let (code, out, _) = quatlab(&["check", "tests/data/err/infix-star.proof"]);
    assert_eq!(code, 2, "{out}");
    assert!(
        out.trim_end().ends_with(
            "summary: 1 verified, 0 refuted, 0 erratum, 0 erratum-holds, 0 error, 1 syntax error"
        ),
        "{out}"
    );
    let dir = scratch_files(
        "syntax",
        &[(
            "two.proof",
            "scalar a\nclaim a ** 2 = a\nclaim a = a\nclaim a *** a = a\n",
        )],
    );
    let p = dir.join("two.proof").to_string_lossy().into_owned();
    let (code, out, _) = quatlab(&["check", &p]);
    assert_eq!(code, 2, "{out}");
    let n = out.matches("\nsyntax error:\n").count();
    assert!(n >= 2, "{out}");
    assert!(
        out.trim_end().ends_with(&format!(", {n} syntax errors")),
        "{out}"
    );
    // The JSON summary keeps its keys: verdicts only.
    let (code, out, _) = quatlab(&["check", "--format", "json", &p]);
    assert_eq!(code, 2, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    let keys: Vec<&String> = v["summary"].as_object().expect("summary").keys().collect();
    assert_eq!(
        keys,
        ["erratum", "erratum_holds", "error", "refuted", "verified"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_f64_line_shows_on_a_refuted_step_not_on_an_agreeing_verified_one() {
    let dir = scratch_files("f64", &[("mixed.proof", MIXED)]);
    let p = dir.join("mixed.proof").to_string_lossy().into_owned();
    let (_, out, _) = quatlab(&["check", &p]);
    for line in [4, 7, 9] {
        let b = step_block(&out, line);
        assert!(b.contains("✓ verified"), "line {line}: {b}");
        assert!(!b.contains("f64"), "line {line}: {b}");
    }
    for line in [5, 8] {
        let b = step_block(&out, line);
        assert!(b.contains("✗ refuted"), "line {line}: {b}");
        assert!(b.contains("witness:"), "line {line}: {b}");
        assert!(
            b.contains("f64 at the witness point: lhs "),
            "line {line}: {b}"
        );
    }
    // A confirmed erratum keeps its f64 line at the witness.
    let (_, out, _) = quatlab(&["check", "examples/conjugate.md"]);
    assert!(
        step_block(&out, 9).contains("f64 at the witness point"),
        "{out}"
    );
    assert!(!step_block(&out, 8).contains("f64"), "{out}");
    // A verified step where f64 disagrees with the exact verdict keeps it: f64 cannot reduce
    // 10^20 degrees modulo a turn.
    let (code, out, _) = quatlab(&["check", "tests/data/ok/review-degrees-written-out.proof"]);
    assert_eq!(code, 0, "{out}");
    let b = step_block(&out, 4);
    assert!(b.contains("✓ verified"), "{b}");
    assert!(
        b.contains("f64 at the sample point: lhs -0.951997, rhs 0.173648"),
        "{b}"
    );
    assert!(!step_block(&out, 7).contains("f64"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}
