//! A lecturer's own notes (`examples/rotations-notes.md`): prose, chains and the slips of
//! students marked `mistake`. They check with exit status 0, every mistake is confirmed wrong,
//! and the student edition of their handout keeps the checker's vocabulary out and sets each
//! mistake apart, never among the errata.

use quatlab::check::{exit_code, Verdict};
use quatlab::driver::check_path;
use quatlab::handout::{check_documents, render, Format, Handout, Options};
use std::path::PathBuf;

fn notes() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/rotations-notes.md")
}

#[test]
fn the_notes_check_and_their_mistakes_are_confirmed() {
    let t = check_path(&notes());
    assert!(t.syntax_errors.is_empty(), "{:?}", t.syntax_errors);
    let steps: Vec<_> = t.steps().collect();
    assert!(steps.len() >= 80, "{} steps", steps.len());
    let mistakes: Vec<_> = steps.iter().filter(|s| s.mistake.is_some()).collect();
    assert!(mistakes.len() >= 4, "{} mistakes", mistakes.len());
    for m in &mistakes {
        assert_eq!(
            m.verdict,
            Verdict::Erratum,
            "line {}: {}",
            m.line,
            m.message
        );
    }
    for s in &steps {
        assert!(
            s.verdict == Verdict::Verified || s.mistake.is_some(),
            "line {}: {} {}",
            s.line,
            s.verdict.as_str(),
            s.message
        );
    }
    assert_eq!(exit_code(&[t]), 0);
}

/// `html` without the regions from `open` to `close` (each replaced by a space).
fn without(html: &str, open: &str, close: &str) -> String {
    let mut out = String::new();
    let mut rest = html;
    while let Some(i) = rest.find(open) {
        out.push_str(&rest[..i]);
        out.push(' ');
        rest = match rest[i..].find(close) {
            Some(j) => &rest[i + j + close.len()..],
            None => "",
        };
    }
    out.push_str(rest);
    out
}

/// The visible text of an HTML page: tags, styles and MathML left out.
fn visible_text(html: &str) -> String {
    let page = without(&without(html, "<style", "</style>"), "<math", "</math>");
    let mut text = String::new();
    let mut in_tag = false;
    for c in page.chars() {
        match c {
            '<' => in_tag = true,
            '>' => {
                in_tag = false;
                text.push(' ');
            }
            _ if !in_tag => text.push(c),
            _ => {}
        }
    }
    text
}

#[test]
fn the_student_handout_speaks_to_students() {
    let (files, documents) = check_documents(&[notes()]);
    let h = Handout::with_prose(files, documents, &Options::default());
    let html = render(&h, Format::Html);
    let text = visible_text(&html);
    for word in [
        "refuted",
        "as the file says",
        "erratum",
        "Errata",
        "witness",
        "line 1",
    ] {
        assert!(!text.contains(word), "the student edition says {word:?}");
    }
    assert!(text.matches("A common mistake").count() >= 4);
    // One heading per section: a Markdown heading and the section it starts are one.
    for heading in [
        "Gimbal lock",
        "Unit quaternions",
        "From a quaternion to a matrix",
    ] {
        let n = html.matches(&format!(">{heading}<")).count();
        assert_eq!(n, 1, "{heading:?} appears {n} times as a heading");
    }
}
