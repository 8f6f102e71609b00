//! The library example in README.md, kept true.

use quatlab::exact::ex::Ex;
use quatlab::geom::{matrix, quat_from_matrix_robust, rot_x, Quat};
use quatlab::scalar::Scalar;

#[test]
fn readme_library_example() {
    let half_turn = rot_x(Ex::from_int(-1), Ex::zero());
    let q = quat_from_matrix_robust(&half_turn).expect("decided");
    assert_eq!(q, Quat::new(Ex::one(), Ex::zero(), Ex::zero(), Ex::zero()));
    assert_eq!(matrix(&q), half_turn);
    let r = (Ex::from_int(3) + Ex::from_int(2) * Ex::from_int(2).sqrt()).sqrt();
    assert_eq!(r, Ex::one() + Ex::from_int(2).sqrt());
    let t = quatlab::check::check_source("t.proof", "quaternion p, q\nclaim (p q)* = q* p*\n");
    assert_eq!(quatlab::check::exit_code(&[t]), 0);
}

/// The text of the fenced block that opens with the line `fence` and follows `after`, up to
/// its closing fence (a line of the fence's backticks alone).
fn block_after<'a>(doc: &'a str, after: &str, fence: &str) -> &'a str {
    let start = doc
        .find(after)
        .unwrap_or_else(|| panic!("README.md has no `{after}`"));
    let rest = &doc[start..];
    let open = rest
        .find(&format!("\n{fence}\n"))
        .unwrap_or_else(|| panic!("README.md has no {fence} block after `{after}`"));
    let body = &rest[open + fence.len() + 2..];
    let ticks: String = fence.chars().take_while(|c| *c == '`').collect();
    let close = body
        .find(&format!("\n{ticks}\n"))
        .unwrap_or_else(|| panic!("the {fence} block after `{after}` is not closed"));
    &body[..close + 1]
}

#[test]
fn readme_literate_example_is_the_file_and_its_report() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md");
    let example =
        std::fs::read_to_string(root.join("examples/conjugate.md")).expect("the example file");
    // The literate example comes first, before the other sections.
    let first_section = readme.find("\n## ").expect("a section");
    assert!(
        readme[first_section..].starts_with("\n## A literate document, checked\n"),
        "the README opens with the literate example"
    );
    // The Markdown shown is the example file, character for character.
    let shown = block_after(&readme, "examples/conjugate.md", "````markdown");
    assert_eq!(shown, example);
    assert!(example.contains("```quatlab\n"), "{example}");
    // The report shown is what the binary prints for it, and the file checks with exit 0.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_quatlab"))
        .args(["check", "examples/conjugate.md"])
        .current_dir(root)
        .output()
        .expect("the binary runs");
    assert_eq!(out.status.code(), Some(0));
    let report = String::from_utf8_lossy(&out.stdout);
    let shown = block_after(
        &readme,
        "`quatlab check examples/conjugate.md` decides",
        "```text",
    );
    assert_eq!(shown.trim_end(), report.trim_end());
    assert!(report.contains("✓ verified"), "{report}");
    assert!(report.contains("✗ erratum"), "{report}");
}
