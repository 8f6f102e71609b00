//! `quatlab check --emit-tests`: the witness of a refuted step as a regression test that a
//! library's test suite runs. A port of a rotation-matrix formula with a sign slip in one entry
//! (`tests/data/err/emit-matrix-sign-slip.proof`) is refuted; the emitted pytest module must
//! pass against a float port of the fixed formula and fail against the buggy one, and the
//! emitted Rust test likewise, compiled with `rustc --test`.
//!
//! Without python3 and pytest (or rustc) the test in question is skipped with a message, and
//! fails when `CI=true`, where `.ci/run` installs pytest.

use std::path::Path;
use std::process::Command;

mod common;
use common::{run, scratch};

const PROOF: &str = "tests/data/err/emit-matrix-sign-slip.proof";

fn skip_or_fail(what: &str) {
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{what} is missing; .ci/run installs it");
    }
    eprintln!("skipped: {what} is missing");
}

/// The fixed port and the buggy one, in plain Python: the matrix of a unit quaternion given as
/// `[x, y, z, w]`.
const PORTS_PY: &str = r#"
def fixed(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def buggy(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
"#;

#[test]
fn the_report_is_unchanged_and_one_line_names_the_file_written() {
    let dir = scratch("emit-report");
    let (code, plain, _) = run(&["check", "--format", "json", PROOF]);
    let (code2, with, err) = run(&[
        "check",
        "--format",
        "json",
        PROOF,
        "--emit-tests",
        "pytest",
        "--emit-tests-dir",
        dir.to_str().unwrap(),
    ]);
    assert_eq!((code, code2), (1, 1));
    assert_eq!(plain, with, "the report must not change");
    let file = dir.join("test_emit_matrix_sign_slip_witnesses.py");
    assert_eq!(
        err.trim_end(),
        format!(
            "wrote {}: 1 regression test(s), from line(s) 8 of {PROOF}",
            file.display()
        )
    );
    let py = std::fs::read_to_string(&file).expect("the pytest file");
    // The witness exactly and as f64, the quaternion as [x, y, z, w], both sides there.
    assert!(
        py.contains(r#"("q", [-0.12, -0.72, 0.24, -0.64]),  # quaternion [x, y, z, w]"#),
        "{py}"
    );
    assert!(
        py.contains(r#""q": ["-3/25", "-18/25", "6/25", "-16/25"],"#),
        "{py}"
    );
    assert!(py.contains(r#"["-84/625", "107/125", "-24/125"]"#), "{py}");
    assert!(py.contains(r#"["-84/625", "107/125", "-312/625"]"#), "{py}");
    assert!(py.contains("LINE_8_RHS = [[-0.152, 0.48, 0.864], [-0.1344, 0.856, -0.4992],"));
    // The verified step has no test.
    assert!(!py.contains("test_line_10"));
    // A file without a refuted step: nothing written, nothing said.
    let (_, _, err) = run(&[
        "check",
        "-q",
        "tests/data/ok/basics.proof",
        "--emit-tests",
        "rust",
        "--emit-tests-dir",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(err, "");
    assert!(!dir.join("basics_witnesses.rs").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs pytest on `file` with the function under test `spec`: whether it passed, and its output.
fn pytest(dir: &Path, file: &str, spec: Option<&str>) -> (bool, String) {
    let mut cmd = Command::new("python3");
    cmd.args(["-m", "pytest", "-q", "-p", "no:cacheprovider", file])
        .current_dir(dir)
        .env("PYTHONPATH", dir)
        .env_remove("QUATLAB_UNDER_TEST");
    if let Some(s) = spec {
        cmd.env("QUATLAB_UNDER_TEST", s);
    }
    let out = cmd.output().expect("python3 runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr),
    )
}

#[test]
fn the_pytest_file_passes_against_the_fix_and_fails_against_the_bug() {
    let has_pytest = Command::new("python3")
        .args(["-m", "pytest", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_pytest {
        return skip_or_fail("python3 -m pytest");
    }
    let dir = scratch("emit-pytest");
    let (code, _, err) = run(&[
        "check",
        "-q",
        PROOF,
        "--emit-tests",
        "pytest",
        "--emit-tests-dir",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    std::fs::write(dir.join("ports.py"), PORTS_PY).unwrap();
    let file = "test_emit_matrix_sign_slip_witnesses.py";
    let (ok, out) = pytest(&dir, file, Some("ports:fixed"));
    assert!(ok, "against the fix:\n{out}");
    assert!(out.contains("1 passed"), "{out}");
    let (ok, out) = pytest(&dir, file, Some("ports:buggy"));
    assert!(!ok, "against the bug:\n{out}");
    assert!(out.contains("1 failed"), "{out}");
    assert!(out.contains("line 8: the function returns"), "{out}");
    // Unadopted, the test fails and says what to do.
    let (ok, out) = pytest(&dir, file, None);
    assert!(!ok);
    assert!(out.contains("name the function under test"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Rust ports, as the module the `use` line of the emitted test names.
const PORTS_RS: &str = r#"
pub fn fixed(q: [f64; 4]) -> [[f64; 3]; 3] {
    let [x, y, z, w] = q;
    [[1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
     [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
     [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)]]
}

pub fn buggy(q: [f64; 4]) -> Vec<Vec<f64>> {
    let [x, y, z, w] = q;
    vec![vec![1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
         vec![2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + w * x)],
         vec![2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)]]
}
"#;

/// Compiles the emitted test with its `use` line naming `function` and runs it: whether it
/// passed, and its output.
fn rust_test(dir: &Path, emitted: &str, function: &str) -> (bool, String) {
    let marker = "use UNSET_NAME_THE_FUNCTION_UNDER_TEST as under_test;";
    assert!(emitted.contains(marker), "{emitted}");
    // The one edit of the adoption: the `use` line.
    let adopted = emitted.replace(
        marker,
        &format!("use crate::ports::{function} as under_test;"),
    );
    let sub = dir.join(function);
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(sub.join("witnesses.rs"), adopted).unwrap();
    std::fs::write(sub.join("ports.rs"), PORTS_RS).unwrap();
    std::fs::write(sub.join("main.rs"), "mod ports;\nmod witnesses;\n").unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    let build = Command::new(rustc)
        .args(["--test", "--edition", "2021", "-o"])
        .arg(sub.join("t"))
        .arg(sub.join("main.rs"))
        .output()
        .expect("rustc runs");
    assert!(
        build.status.success(),
        "the emitted test compiles: {}",
        String::from_utf8_lossy(&build.stderr)
    );
    let run = Command::new(sub.join("t")).output().expect("the test runs");
    (
        run.status.success(),
        String::from_utf8_lossy(&run.stdout).into_owned(),
    )
}

#[test]
fn the_rust_test_passes_against_the_fix_and_fails_against_the_bug() {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    if Command::new(&rustc).arg("--version").output().is_err() {
        return skip_or_fail("rustc");
    }
    let dir = scratch("emit-rust");
    let (code, _, err) = run(&[
        "check",
        "-q",
        PROOF,
        "--emit-tests",
        "rust",
        "--emit-tests-dir",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    let emitted = std::fs::read_to_string(dir.join("emit_matrix_sign_slip_witnesses.rs"))
        .expect("the rust file");
    assert!(emitted.contains("let a0: [f64; 4] = [-0.12, -0.72, 0.24, -0.64]; // q"));
    assert!(emitted.contains("/// - q (quaternion [x, y, z, w]) = [-3/25, -18/25, 6/25, -16/25]"));
    let (ok, out) = rust_test(&dir, &emitted, "fixed");
    assert!(ok, "against the fix:\n{out}");
    assert!(out.contains("test witnesses::line_8 ... ok"), "{out}");
    let (ok, out) = rust_test(&dir, &emitted, "buggy");
    assert!(!ok, "against the bug:\n{out}");
    assert!(out.contains("test witnesses::line_8 ... FAILED"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}
