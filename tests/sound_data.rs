//! Step-by-step expected verdicts: every `*.proof` file in `tests/data/sound/` marks each step
//! with a trailing comment `# verdict: V` (`verified`, `refuted`, `erratum`, `erratum-holds`,
//! `error`) on the step's own line, and an assumption or other statement that must be an error
//! with `# verdict: error` too. The test checks every step's verdict against the mark on its
//! line, and that every mark is met by a step. These files pin the soundness classes (order
//! with π and angles as numbers, ranges at every kind of end, substitutions against ranges,
//! contradictions, budgets), each verdict decided independently of the checker (by hand or by
//! a high-precision evaluation), so a wrong verdict fails here whatever the snapshot says.

use quatlab::driver::check_path;
use quatlab::render::text_file;
use std::collections::BTreeMap;
use std::path::Path;

mod common;
use common::rel;

/// The marks of a file: line → expected verdict.
fn marks(src: &str) -> BTreeMap<usize, String> {
    let mut out = BTreeMap::new();
    for (i, l) in src.lines().enumerate() {
        if let Some(k) = l.find("# verdict:") {
            let v = l[k + "# verdict:".len()..].trim().to_string();
            out.insert(i + 1, v);
        }
    }
    out
}

fn check_file(path: &Path) -> Vec<String> {
    let src = std::fs::read_to_string(path).unwrap_or_default();
    let want = marks(&src);
    let limits = quatlab::budget::Limits {
        max_time: std::time::Duration::from_secs(120),
        ..quatlab::budget::limits()
    };
    let t = quatlab::budget::with_limits(limits, || check_path(Path::new(&rel(path))));
    let mut problems = Vec::new();
    let mut seen = BTreeMap::new();
    for s in t.steps() {
        let got = s.verdict.as_str().to_string();
        seen.insert(s.line, got.clone());
        match want.get(&s.line) {
            Some(w) if *w == got => {}
            Some(w) => problems.push(format!(
                "{}:{}: expected {w}, got {got}: {}",
                rel(path),
                s.line,
                s.message
            )),
            None => problems.push(format!(
                "{}:{}: a step without a `# verdict:` mark ({got}: {})",
                rel(path),
                s.line,
                s.message
            )),
        }
    }
    for (line, w) in &want {
        if !seen.contains_key(line) {
            problems.push(format!(
                "{}:{line}: marked {w}, but no step was reported on this line",
                rel(path)
            ));
        }
    }
    if !problems.is_empty() {
        problems.push(text_file(&t));
    }
    problems
}

#[test]
fn every_step_has_its_marked_verdict() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/sound");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/data/sound exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "proof"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no files in tests/data/sound");
    let problems: Vec<String> = files.iter().flat_map(|f| check_file(f)).collect();
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
