//! The gallery of real rotation bugs, `examples/gallery/`: every file checks with the verdicts
//! pinned here (exit status 0: each bug's claim is an erratum the file expects, refuted with a
//! witness); each witness, read from the JSON report, reproduces the bug in a float port of
//! the library's formula (numpy, `tests/gallery/ports.py`) while the fixed port is right there
//! (`tests/gallery/float_check.py`); and the pytest file that `--emit-tests pytest` writes for
//! the SymPy entry passes against the fixed formula and fails against the buggy one.
//!
//! Without python3 and numpy (or pytest) the tests that need them print a notice and pass,
//! except where `CI` is set, where a missing tool is a failure (`.ci/run` installs scipy, which
//! brings numpy, and pytest).

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

mod common;
use common::{root, run, scratch};

const GALLERY: &str = "examples/gallery";

/// Each gallery file with its verified steps and its confirmed errata; no other verdict.
const EXPECTED: &[(&str, usize, usize)] = &[
    ("01-sympy-to-rotation-matrix.md", 9, 4),
    ("02-pytorch3d-matrix-to-quaternion.md", 6, 1),
    ("03-spatialmath-r2q-half-turn.md", 6, 2),
    ("04-spatialmath-r2q-copy-paste.md", 6, 2),
    ("05-ase-poselib-quat-from-rotation-matrix.md", 6, 1),
    ("06-orix-qu2eu-phi-pi.md", 8, 3),
    ("07-bullet3-getEulerZYX-gimbal-lock.md", 10, 3),
    ("08-glm-slerp-lerp-fallback.md", 7, 3),
    ("09-fastgltf-slerp-negates-both.md", 8, 2),
    ("10-shvdn-slerp-sign-zero.md", 10, 3),
    ("11-sympy-rot-axis3-convention.md", 9, 3),
];

fn python_has(modules: &str) -> bool {
    Command::new("python3")
        .args(["-c", &format!("import {modules}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// A missing tool: a failure where `CI` is set, else a notice.
fn skip_or_fail(what: &str) {
    if std::env::var_os("CI").is_some() {
        panic!("CI is set but {what} is not available: .ci/run installs it (scipy brings numpy)");
    }
    eprintln!("notice: {what} not found; the gallery's float checks are skipped");
}

/// The JSON report of the whole gallery.
fn report() -> (String, serde_json::Value) {
    // The clock is not deterministic (a loaded machine reaches 10 s first), so the time limit
    // of a statement is raised, as in tests/data_driven.rs.
    let (code, json, err) = run(&["check", "--max-seconds", "120", "--format", "json", GALLERY]);
    assert_eq!(code, 0, "every gallery file checks: {err}");
    let v = serde_json::from_str(&json).expect("the JSON report");
    (json, v)
}

#[test]
fn every_gallery_file_checks_with_its_verdicts() {
    let (_, v) = report();
    let mut found: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for f in v["files"].as_array().expect("files") {
        let name = Path::new(f["path"].as_str().expect("a path"))
            .file_name()
            .and_then(|n| n.to_str())
            .expect("a file name")
            .to_string();
        let mut counts = (0, 0);
        for s in f["steps"].as_array().expect("steps") {
            match s["verdict"].as_str() {
                Some("verified") => counts.0 += 1,
                Some("erratum") => {
                    counts.1 += 1;
                    assert!(
                        s["witness"].is_object(),
                        "{name}: a confirmed erratum has its witness"
                    );
                }
                other => panic!("{name}: line {}: verdict {other:?}", s["line"]),
            }
        }
        found.insert(name, counts);
    }
    let expected: BTreeMap<String, (usize, usize)> = EXPECTED
        .iter()
        .map(|(n, v, e)| (n.to_string(), (*v, *e)))
        .collect();
    assert_eq!(found, expected, "(verified, erratum) per gallery file");
    // The index is prose only: not a proof document.
    let index = std::fs::read_to_string(root().join(GALLERY).join("README.md")).expect("index");
    for (name, _, _) in EXPECTED {
        assert!(index.contains(name), "the index lists {name}");
    }
}

#[test]
fn each_witness_reproduces_the_bug_in_float_and_the_fix_is_right_there() {
    if !python_has("numpy") {
        return skip_or_fail("python3 with numpy");
    }
    let (json, _) = report();
    let dir = scratch("gallery-float");
    let path = dir.join("gallery.json");
    std::fs::write(&path, json).expect("the report is written");
    let out = Command::new("python3")
        .arg(root().join("tests/gallery/float_check.py"))
        .arg(&path)
        .output()
        .expect("python3 runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the float check:\n{stdout}\n{stderr}");
    for (name, _, _) in EXPECTED {
        assert!(
            stdout.contains(&format!("{name}: line ")),
            "{name} is checked:\n{stdout}"
        );
    }
    assert!(
        stdout.contains(&format!("{} gallery bugs checked in float", EXPECTED.len())),
        "{stdout}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs pytest on the emitted file with one function under test per step.
fn pytest(dir: &Path, file: &str, under_test: &[(usize, String)]) -> (bool, String) {
    let mut cmd = Command::new("python3");
    cmd.args(["-m", "pytest", "-q", "-p", "no:cacheprovider", file])
        .current_dir(dir)
        .env("PYTHONPATH", root().join("tests/gallery"))
        .env_remove("QUATLAB_UNDER_TEST");
    for (line, spec) in under_test {
        cmd.env(format!("QUATLAB_UNDER_TEST_LINE_{line}"), spec);
    }
    let out = cmd.output().expect("python3 runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr),
    )
}

#[test]
fn the_emitted_pytest_file_passes_against_the_fix_and_fails_against_the_bug() {
    if !python_has("numpy, pytest") {
        return skip_or_fail("python3 with numpy and pytest");
    }
    let dir = scratch("gallery-pytest");
    let source = format!("{GALLERY}/01-sympy-to-rotation-matrix.md");
    let (code, _, err) = run(&[
        "check",
        "-q",
        "--max-seconds",
        "120",
        &source,
        "--emit-tests",
        "pytest",
        "--emit-tests-dir",
        dir.to_str().expect("a path"),
    ]);
    assert_eq!(code, 0, "{err}");
    let file = "test__01_sympy_to_rotation_matrix_witnesses.py";
    let emitted = std::fs::read_to_string(dir.join(file)).expect("the emitted file");
    // Each refuted step's function in tests/gallery/ports.py, found by the step's source.
    let functions = [
        ("sympy_buggy(axis_angle([1, 0, 0], θ)) = R_x(θ)", "sympy_rx"),
        (
            "det(sympy_buggy(axis_angle([1, 0, 0], θ))) = 1",
            "sympy_rx_det",
        ),
        ("sympy_buggy(q) = matrix(q)", "sympy_matrix"),
        ("sympy_buggy(p) = matrix(p/|p|)", "sympy_test_quaternion"),
    ];
    let mut lines: Vec<(usize, &str)> = Vec::new();
    for l in emitted.lines() {
        let Some(rest) = l.strip_prefix("LINE_") else {
            continue;
        };
        let Some((n, src)) = rest.split_once("_SOURCE = ") else {
            continue;
        };
        let src = src.trim_matches('"');
        let (_, f) = functions
            .iter()
            .find(|(s, _)| *s == src)
            .unwrap_or_else(|| panic!("a test for an unexpected step: {src}"));
        lines.push((n.parse().expect("a line number"), f));
    }
    assert_eq!(
        lines.len(),
        functions.len(),
        "one test per erratum:\n{emitted}"
    );
    let with = |suffix: &str| -> Vec<(usize, String)> {
        lines
            .iter()
            .map(|(n, f)| (*n, format!("ports:{f}_{suffix}")))
            .collect()
    };
    let (ok, out) = pytest(&dir, file, &with("fixed"));
    assert!(ok, "against the fix:\n{out}");
    assert!(out.contains("4 passed"), "{out}");
    let (ok, out) = pytest(&dir, file, &with("buggy"));
    assert!(!ok, "against the bug:\n{out}");
    assert!(out.contains("4 failed"), "{out}");
    for (n, _) in &lines {
        assert!(
            out.contains(&format!("line {n}: the function returns")),
            "{out}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
