//! The trace carries syntax: hints are typed slips whose expressions the handouts typeset
//! (never source in backticks), engine values are carried as parsed once where the trace is
//! built, and no handout code parses trace text.

mod common;

use quatlab::check::{check_source, HintKind, Item};
use quatlab::doc::formula::Node;
use quatlab::doc::{layout, Block, Edition, Inline};
use quatlab::handout::{render, Format, Handout, Options};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn checked(path: &str) -> quatlab::check::FileTrace {
    let src = std::fs::read_to_string(root().join(path)).expect("the test input");
    check_source(path, &src)
}

fn handout(path: &str, edition: Edition) -> Handout {
    let opts = Options {
        edition,
        allow_failures: true,
        ..Options::default()
    };
    Handout::new(vec![checked(path)], &opts)
}

const EDITIONS: [Edition; 2] = [Edition::Student, Edition::Instructor];

/// The refuted inputs whose hints are tried here, with the slip each one is.
const SLIPS: [(&str, &str); 3] = [
    ("tests/data/err/hint-double-angle-factor.proof", "double"),
    ("tests/data/err/transposed-matrix.proof", "transpose"),
    ("tests/data/err/product-order.proof", "product"),
];

fn kind_matches(k: &HintKind, slip: &str) -> bool {
    match slip {
        "double" => matches!(k, HintKind::DoubleAngleFactor { .. }),
        "transpose" => matches!(k, HintKind::Transpose { .. }),
        _ => matches!(k, HintKind::ProductOrder { .. }),
    }
}

/// The notes of every step of a laid-out document that start with "Hint: ".
fn hint_notes(blocks: &[Block], out: &mut Vec<Vec<Inline>>) {
    for b in blocks {
        match b {
            Block::Step(s) => out.extend(
                s.notes
                    .iter()
                    .filter(
                        |n| matches!(n.first(), Some(Inline::Text(t)) if t.starts_with("Hint: ")),
                    )
                    .cloned(),
            ),
            Block::Group { blocks, .. } | Block::Quote(blocks) => hint_notes(blocks, out),
            Block::List { items, .. } => items.iter().for_each(|i| hint_notes(i, out)),
            _ => {}
        }
    }
}

fn has_matrix(n: &Node) -> bool {
    match n {
        Node::Matrix(_) => true,
        Node::Row(v) => v.iter().any(has_matrix),
        Node::Fenced { inner, .. } | Node::Sqrt(inner) => has_matrix(inner),
        Node::Apply { head, arg } => has_matrix(head) || has_matrix(arg),
        Node::Frac(a, b) | Node::Sup(a, b) | Node::Sub(a, b) => has_matrix(a) || has_matrix(b),
        _ => false,
    }
}

#[test]
fn each_slip_is_a_hint_of_its_kind_and_the_reports_keep_their_words() {
    for (path, slip) in SLIPS {
        let f = checked(path);
        let s = f.steps().next().expect("a step");
        let h = s
            .hints
            .iter()
            .find(|h| kind_matches(&h.kind, slip))
            .unwrap_or_else(|| panic!("{path}: no {slip} hint among {:?}", s.hints));
        // The English is made from the kind, and quotes its expressions as source.
        let text = h.text();
        assert!(text.contains('`'), "{path}: {text}");
        match &h.kind {
            HintKind::DoubleAngleFactor { written, meant } => {
                assert_eq!(quatlab::lang::to_source(written), "sin θ cos θ");
                assert_eq!(quatlab::lang::to_source(meant), "2 sin θ cos θ");
                assert_eq!(
                    text,
                    "a dropped factor 2 in the double angle: the step holds with `2 sin θ cos θ` in place of `sin θ cos θ` (sin 2θ = 2 sin θ cos θ)"
                );
            }
            HintKind::Transpose { written, .. } => {
                assert!(matches!(written.kind, quatlab::lang::ExprKind::Matrix(_)));
            }
            HintKind::ProductOrder { a, b, .. } => {
                assert_eq!(quatlab::lang::to_source(a), "q");
                assert_eq!(quatlab::lang::to_source(b), "p");
                assert!(text.contains("`p q` in place of `q p`"), "{text}");
            }
            _ => unreachable!(),
        }
        // The rewritten step is syntax too, and holds as source.
        let step = h.step();
        assert!(!step.lhs.is_empty() && !step.rhs.is_empty());
    }
}

#[test]
fn hints_are_typeset_mathematics_in_the_document_tree_of_both_editions() {
    for (path, slip) in SLIPS {
        for edition in EDITIONS {
            let d = layout::handout(&handout(path, edition), edition);
            let mut notes = Vec::new();
            hint_notes(&d.blocks, &mut notes);
            assert!(!notes.is_empty(), "{path} ({edition:?}): no hint");
            for n in &notes {
                for i in n {
                    if let Inline::Text(t) = i {
                        assert!(
                            !t.contains('`'),
                            "{path} ({edition:?}): source in a hint: {t}"
                        );
                    }
                }
                assert!(
                    n.iter().any(|i| matches!(i, Inline::Math(_))),
                    "{path} ({edition:?}): a hint without mathematics: {n:?}"
                );
            }
            if slip == "transpose" {
                assert!(
                    notes
                        .iter()
                        .flatten()
                        .any(|i| matches!(i, Inline::Math(m) if has_matrix(m))),
                    "{path} ({edition:?}): the transposed matrix is not typeset as a matrix"
                );
            }
        }
    }
}

/// The text of the handout from the hint to the end of its paragraph (or line).
fn hint_part(out: &str, end: &str) -> Vec<String> {
    out.match_indices("Hint: ")
        .map(|(i, _)| {
            let rest = &out[i..];
            rest[..rest.find(end).unwrap_or(rest.len())].to_string()
        })
        .collect()
}

#[test]
fn hints_are_mathml_latex_and_markdown_math_not_backticked_source() {
    for (path, slip) in SLIPS {
        for edition in EDITIONS {
            let h = handout(path, edition);
            for format in [Format::Html, Format::Tex, Format::Md] {
                let out = render(&h, format);
                let end = match format {
                    Format::Html => "</p>",
                    _ => "\n",
                };
                let parts = hint_part(&out, end);
                assert!(!parts.is_empty(), "{path} {format:?} {edition:?}: no hint");
                for p in &parts {
                    let what = format!("{path} {format:?} {edition:?}: {p}");
                    match format {
                        Format::Html => {
                            assert!(p.contains("<math"), "no MathML: {what}");
                            assert!(!p.contains('`'), "backticks: {what}");
                            assert!(!p.contains("<code"), "code: {what}");
                        }
                        Format::Tex => {
                            assert!(p.contains('$') || p.contains("\\("), "no math: {what}");
                            assert!(!p.contains("\\texttt"), "code: {what}");
                            assert!(!p.contains('`'), "backticks: {what}");
                        }
                        Format::Md => {
                            assert!(p.contains('$'), "no math: {what}");
                            assert!(!p.contains('`'), "backticks: {what}");
                        }
                    }
                }
                let all = parts.concat();
                match (slip, format) {
                    ("transpose", Format::Html) => assert!(all.contains("<mtable"), "{all}"),
                    ("transpose", _) => assert!(all.contains("\\begin{bmatrix}"), "{all}"),
                    ("double", Format::Html) => assert!(all.contains("<mi>sin</mi>"), "{all}"),
                    ("double", _) => assert!(all.contains("\\sin"), "{all}"),
                    _ => {}
                }
            }
        }
    }
}

/// The hints of the three slips as the Markdown handout of each edition typesets them (the
/// hint notes and the instructor's rewritten steps), pinned.
#[test]
fn hint_handouts_in_markdown() {
    let mut out = String::new();
    for (path, _) in SLIPS {
        for edition in EDITIONS {
            let md = render(&handout(path, edition), Format::Md);
            out.push_str(&format!("## {path} ({})\n", edition.name()));
            for line in md
                .lines()
                .filter(|l| l.contains("Hint: ") || l.contains("step of "))
            {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    common::snapshot_settings().bind(|| insta::assert_snapshot!("hint_handouts_md", out));
}

#[test]
fn the_student_edition_names_no_place_in_the_file_in_a_hint() {
    let src = "quaternion p, q\nclaim (q_v · q_v) p_v = (q_v · p_v) p_v\n";
    let f = check_source("slip.proof", src);
    let s = f.steps().next().expect("a step");
    let slip = s
        .hints
        .iter()
        .find(|h| matches!(h.kind, HintKind::VariableSlip { .. }))
        .unwrap_or_else(|| panic!("no variable slip among {:?}", s.hints));
    assert!(slip.text().contains("(line 2, column"), "{}", slip.text());
    let opts = |edition| Options {
        edition,
        allow_failures: true,
        ..Options::default()
    };
    let student = render(
        &Handout::new(vec![f.clone()], &opts(Edition::Student)),
        Format::Md,
    );
    let instructor = render(
        &Handout::new(vec![f], &opts(Edition::Instructor)),
        Format::Md,
    );
    assert!(!student.contains("column"), "{student}");
    assert!(instructor.contains("(line 2, column"), "{instructor}");
}

#[test]
fn engine_values_are_carried_as_syntax() {
    let src = "quaternion q\nclaim q_w² = q_w\nclaim q / q_w = q / q_w\n";
    let f = check_source("values.proof", src);
    let refuted = f.steps().next().expect("a step");
    let w = refuted.witness.as_ref().expect("a witness");
    assert_eq!(w.math.point.len(), w.point.len());
    assert!(w.math.lhs.0.is_some() && w.math.rhs.0.is_some() && w.math.residual.0.is_some());
    let held = f.steps().nth(1).expect("a second step");
    let c = held.side_conditions.first().expect("a side condition");
    let formula = c.math.0.as_ref().expect("the condition as a formula");
    assert_eq!(formula.rest.len(), 1, "{}", c.text);
}

#[test]
fn a_huge_value_is_elided_in_the_instructor_handout() {
    let f = check_source("huge.proof", "claim (2^1000)^12 = 1\nshow (2^1000)^12\n");
    let show = f
        .items
        .iter()
        .find_map(|i| match i {
            Item::Show(s) => Some(s),
            _ => None,
        })
        .expect("a show");
    assert!(show.exact.len() > 3000);
    let opts = Options {
        edition: Edition::Instructor,
        allow_failures: true,
        ..Options::default()
    };
    let h = Handout::new(vec![f.clone()], &opts);
    for format in [Format::Html, Format::Tex, Format::Md] {
        let out = render(&h, format);
        assert!(
            !out.contains(&show.exact),
            "{format:?}: the value is not elided"
        );
        assert!(out.contains("(3613 digits)"), "{format:?}: {out}");
    }
}

/// The non-test part of a source file (everything before its `#[cfg(test)]` module).
fn code_of(path: &Path) -> String {
    let src = std::fs::read_to_string(path).expect("a source file");
    match src.find("#[cfg(test)]") {
        Some(i) => src[..i].to_string(),
        None => src,
    }
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("a source folder").flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Whether `code` calls `name(` as a function of its own (not as the end of a longer name).
fn calls(code: &str, name: &str) -> bool {
    code.match_indices(&format!("{name}(")).any(|(i, _)| {
        !code[..i]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_alphanumeric() || c == '_')
            && !code[..i].trim_end().ends_with("fn")
    })
}

#[test]
fn no_handout_code_parses_trace_text() {
    // The parser's entry points, and the typesetting helpers that parse their text.
    const PARSERS: [&str; 8] = [
        "parse_formula",
        "parse_expr",
        "lang::parse",
        "parse_node",
        "node_or_text",
        "step_node",
        "step_latex",
        "step_mathml",
    ];
    let mut files = Vec::new();
    rust_files(&root().join("src/doc"), &mut files);
    rust_files(&root().join("src/render"), &mut files);
    assert!(files.len() >= 8, "{files:?}");
    for path in &files {
        let name = path
            .strip_prefix(root())
            .unwrap_or(path)
            .display()
            .to_string();
        let code = code_of(path);
        // `doc/formula.rs` defines the one text entry point (`parse_node`, for exercise
        // sheets, whose questions are text); it is called nowhere else.
        if name.ends_with("doc/formula.rs") {
            assert_eq!(code.matches("parse_expr(").count(), 1, "{name}");
            continue;
        }
        for p in PARSERS {
            assert!(!calls(&code, p), "{name} calls `{p}`");
        }
        // An exercise sheet's formulas are the generator's text, not a trace's: the one
        // caller of the text typesetter `doc::formula::formula`.
        if !name.ends_with("doc/sheet.rs") {
            assert!(!calls(&code, "formula"), "{name} calls `formula`");
            assert!(!calls(&code, "relation"), "{name} calls `relation`");
        }
    }
    // The layout reads the typed trace: the hint kinds' phrases and the carried values.
    let mut layout = code_of(&root().join("src/doc/layout.rs"));
    layout.push_str(&code_of(&root().join("src/doc/layout/steps.rs")));
    assert!(layout.contains("phrases()") && layout.contains("ValueMath"));
}
