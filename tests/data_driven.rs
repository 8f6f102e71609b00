//! Data-driven tests over folders of good and bad inputs: `*.proof` files and literate
//! `*.md` documents. Each file's first line says what the checker must conclude: in a proof
//! file the comment `# expect: ok | warning | refuted | error | erratum-holds | syntax`, in a Markdown
//! file the HTML comment `<!-- expect: … -->` (which a Markdown viewer does not show). Its
//! whole text report is pinned by a snapshot.

use quatlab::check::{exit_code, Verdict};
use quatlab::driver::check_path;
use quatlab::render::text_file;
use std::path::Path;

mod common;
use common::{rel, snapshot_settings};

fn expectation(path: &Path) -> String {
    let src = std::fs::read_to_string(path).unwrap_or_default();
    let first = src.lines().next().unwrap_or("");
    first
        .strip_prefix("# expect: ")
        .or_else(|| {
            first
                .strip_prefix("<!-- expect: ")
                .and_then(|l| l.trim_end().strip_suffix("-->"))
        })
        .unwrap_or("")
        .trim()
        .to_string()
}

fn check_one(path: &Path) -> String {
    let expect = expectation(path);
    // The snapshots pin what stops a runaway statement. The work and memory limits are
    // deterministic; the clock is not (a loaded machine reaches 10 s first), so the time limit
    // is raised here, and a statement the snapshot shows stopped by memory stays so.
    let limits = quatlab::budget::Limits {
        max_time: std::time::Duration::from_secs(120),
        ..quatlab::budget::limits()
    };
    let t = quatlab::budget::with_limits(limits, || check_path(Path::new(&rel(path))));
    let code = exit_code(std::slice::from_ref(&t));
    let has = |v: Verdict| t.steps().any(|s| s.verdict == v);
    match expect.as_str() {
        "ok" => assert_eq!(code, 0, "{}", text_file(&t)),
        // A warning is never a failure: the file passes, and each warning has its place.
        "warning" => {
            assert_eq!(code, 0, "{}", text_file(&t));
            assert!(!t.warnings.is_empty(), "{}", text_file(&t));
            for w in &t.warnings {
                assert!(
                    w.rendered
                        .to_string()
                        .contains(&format!(":{}:{}: ", w.line, w.column)),
                    "{}",
                    w.rendered
                );
                assert!(w.rendered.to_string().contains('^'), "{}", w.rendered);
            }
        }
        "syntax" => {
            assert_eq!(code, 2);
            assert!(!t.syntax_errors.is_empty());
            for e in &t.syntax_errors {
                assert!(
                    e.rendered
                        .to_string()
                        .contains(&format!(":{}:{}: ", e.line, e.column)),
                    "{}",
                    e.rendered
                );
                assert!(e.rendered.to_string().contains('^'), "{}", e.rendered);
            }
        }
        "refuted" => {
            assert_eq!(code, 1);
            assert!(has(Verdict::Refuted), "{}", text_file(&t));
            for s in t.steps().filter(|s| s.verdict == Verdict::Refuted) {
                assert!(
                    s.witness.is_some(),
                    "a refuted step has a witness: {}",
                    text_file(&t)
                );
            }
        }
        "error" => {
            assert_eq!(code, 1);
            assert!(has(Verdict::Error), "{}", text_file(&t));
        }
        "erratum-holds" => {
            assert_eq!(code, 1);
            assert!(has(Verdict::ErratumHolds));
        }
        other => panic!("{}: unknown expectation {other:?}", path.display()),
    }
    text_file(&t)
}

#[test]
fn good_inputs() {
    snapshot_settings().bind(|| {
        insta::glob!("data/ok", "*.{proof,md}", |path| insta::assert_snapshot!(
            check_one(path)
        ))
    });
}

#[test]
fn bad_inputs() {
    snapshot_settings().bind(|| {
        insta::glob!("data/err", "*.{proof,md}", |path| insta::assert_snapshot!(
            check_one(path)
        ))
    });
}
