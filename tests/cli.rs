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
