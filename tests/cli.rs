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
    let (code, out, _) = quatlab(&["show", "cos(1°)"]);
    assert_eq!(code, 1, "{out}");
    let (code, _, _) = quatlab(&["show", "a * b"]);
    assert_eq!(code, 2);
}
