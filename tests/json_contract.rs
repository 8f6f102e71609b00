//! The JSON report is a contract: for every file of `tests/data` and of `proofs/`, the report
//! `quatlab check --format json FILE` prints is pinned byte for byte in `tests/json/` (the
//! file's path below `tests/`, or below the root for `proofs/`, with `.json` added).
//!
//! A change to the report that is meant is made by rewriting the expected files with
//! `QUATLAB_WRITE_JSON=1 cargo test --test json_contract` and reading their diff.

use quatlab::driver::check_path;
use quatlab::lang::{Message, Part};
use quatlab::render::{json_report, Report};
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every `*.proof` and `*.md` file under `dir` (relative to the root), sorted.
fn inputs(dir: &str) -> Vec<String> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let rd = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        for e in rd {
            let p = e.expect("a directory entry").path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "proof" || x == "md") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(&root().join(dir), &mut files);
    let mut out: Vec<String> = files
        .iter()
        .map(|p| {
            p.strip_prefix(root())
                .unwrap_or(p)
                .to_string_lossy()
                .replace('\\', "/")
        })
        .collect();
    out.sort();
    out
}

/// Where the expected report of `input` (a path from the root) is kept.
fn expected_path(input: &str) -> PathBuf {
    let below = input.strip_prefix("tests/").unwrap_or(input);
    root().join("tests/json").join(format!("{below}.json"))
}

/// The report as the CLI prints it for one file.
fn report(input: &str) -> String {
    // As in the data-driven tests: the work and memory limits are deterministic, the clock is
    // not, so the time limit is raised (no pinned report shows a statement stopped by time).
    let limits = quatlab::budget::Limits {
        max_time: std::time::Duration::from_secs(120),
        ..quatlab::budget::limits()
    };
    let t = quatlab::budget::with_limits(limits, || check_path(Path::new(input)));
    lines_are_typed(input, &t);
    let files = std::slice::from_ref(&t);
    let text = json_report(files).to_string();
    // The view structs are the contract: written directly, they give the same text.
    let direct = serde_json::to_string(&Report::of(files)).unwrap_or_default();
    assert_eq!(direct, text, "{input}: the views and the value differ");
    format!("{text}\n")
}

/// The messages of a trace cite lines only as typed parts ([`Part::Line`], [`Part::Lines`]):
/// the language server moves a cached result by them, so a line written in the words would
/// stay where it was. Words in backticks quote the file and may say anything.
fn lines_are_typed(input: &str, t: &quatlab::check::FileTrace) {
    let cites = |words: &str| {
        let outside: String = words.split('`').step_by(2).collect::<Vec<_>>().join(" ");
        ["line ", "lines "].iter().any(|w| {
            outside.match_indices(w).any(|(i, _)| {
                let boundary = !outside[..i]
                    .chars()
                    .next_back()
                    .is_some_and(char::is_alphanumeric);
                boundary && outside[i + w.len()..].starts_with(|c: char| c.is_ascii_digit())
            })
        })
    };
    let check = |what: &str, m: &Message| {
        for p in m.parts() {
            if let Part::Text(words) = p {
                assert!(
                    !cites(words),
                    "{input}: {what} cites a line in its words: {m}"
                );
            }
        }
    };
    for s in t.steps() {
        check("a step's message", &s.message);
        if let Some(r) = &s.recovery {
            check("a recovery", r);
        }
        if let Some(d) = &s.diagnostic {
            check("a diagnostic", &d.message);
        }
    }
    for w in &t.warnings {
        check("a warning", &w.message);
    }
}

/// Where two texts first differ: the line of their pretty-printed JSON (the reports are one
/// line each) and the byte offset in the text as printed.
fn first_difference(want: &str, got: &str) -> String {
    let offset = want
        .bytes()
        .zip(got.bytes())
        .position(|(a, b)| a != b)
        .unwrap_or(want.len().min(got.len()));
    let context = |s: &str| {
        let mut from = offset.saturating_sub(60).min(s.len());
        while !s.is_char_boundary(from) {
            from -= 1;
        }
        let mut to = (offset + 60).min(s.len());
        while !s.is_char_boundary(to) {
            to += 1;
        }
        s[from..to].to_string()
    };
    let pretty = |s: &str| {
        serde_json::from_str::<serde_json::Value>(s)
            .ok()
            .and_then(|v| serde_json::to_string_pretty(&v).ok())
            .unwrap_or_else(|| s.to_string())
    };
    let (pw, pg) = (pretty(want), pretty(got));
    let line = pw
        .lines()
        .zip(pg.lines())
        .enumerate()
        .find(|(_, (a, b))| a != b)
        .map(|(k, (a, b))| format!("pretty line {}:\n  expected {a}\n  got      {b}", k + 1))
        .unwrap_or_else(|| {
            format!(
                "the pretty forms agree for {} lines (one is longer)",
                pw.lines().count().min(pg.lines().count())
            )
        });
    format!(
        "{line}\n  first differing byte {offset}:\n  expected …{}…\n  got      …{}…",
        context(want),
        context(got)
    )
}

#[test]
fn the_json_report_of_every_test_file_and_proof_is_as_pinned() {
    let mut files = inputs("tests/data");
    files.extend(inputs("proofs"));
    assert!(files.len() > 200, "only {} inputs found", files.len());
    let write = std::env::var_os("QUATLAB_WRITE_JSON").is_some();

    // Each file on its own thread of a few workers (the limits are per thread, so each worker
    // sets its own); a report is as it would be alone.
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<(String, String)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                std::thread::Builder::new()
                    .stack_size(8 << 20)
                    .spawn_scoped(s, || {
                        let mut out = Vec::new();
                        loop {
                            let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                            let Some(f) = files.get(k) else { break };
                            out.push((f.clone(), report(f)));
                        }
                        out
                    })
                    .expect("a worker thread")
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a worker finished"))
            .collect()
    });

    let mut problems = Vec::new();
    for (input, got) in &results {
        let path = expected_path(input);
        if write {
            if let Some(d) = path.parent() {
                std::fs::create_dir_all(d).expect("the directory of an expected report");
            }
            std::fs::write(&path, got).expect("an expected report written");
            continue;
        }
        match std::fs::read_to_string(&path) {
            Ok(want) if want == *got => {}
            Ok(want) => problems.push(format!(
                "{input}: the JSON report differs from {}\n{}",
                path.strip_prefix(root()).unwrap_or(&path).display(),
                first_difference(&want, got)
            )),
            Err(e) => problems.push(format!(
                "{input}: no expected report at {} ({e})",
                path.display()
            )),
        }
    }
    // Every expected report belongs to an input, so none is silently left unchecked.
    let expected: Vec<PathBuf> = files.iter().map(|f| expected_path(f)).collect();
    let mut kept = Vec::new();
    let mut stack = vec![root().join("tests/json")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                kept.push(p);
            }
        }
    }
    for p in kept {
        if !expected.contains(&p) {
            problems.push(format!(
                "{}: an expected report with no input",
                p.strip_prefix(root()).unwrap_or(&p).display()
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "{} of {} reports:\n{}",
        problems.len(),
        results.len(),
        problems.join("\n\n")
    );
}

/// The comparison itself names the first difference.
#[test]
fn a_difference_is_named_by_its_line_and_byte() {
    let want = r#"{"files":[{"path":"a","steps":[{"line":1,"verdict":"verified"}]}]}"#;
    let got = r#"{"files":[{"path":"a","steps":[{"line":1,"verdict":"refuted"}]}]}"#;
    let d = first_difference(want, got);
    let line = |tag: &str| {
        d.lines()
            .find(|l| l.trim_start().starts_with(tag))
            .unwrap_or("")
    };
    assert!(
        line("expected").ends_with("\"verdict\": \"verified\""),
        "{d}"
    );
    assert!(line("got").ends_with("\"verdict\": \"refuted\""), "{d}");
    assert!(d.starts_with("pretty line "), "{d}");
    assert!(
        d.contains(&format!("byte {}", want.find("verified").unwrap_or(0))),
        "{d}"
    );
}
