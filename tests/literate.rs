//! Literate documents: Markdown files whose `quatlab` blocks are a proof. Line numbers are the
//! `.md` file's everywhere, prose math is parsed but not checked, and a directory scan takes
//! only the Markdown files that have a `quatlab` block.

use quatlab::check::{exit_code, FileTrace, Item, Verdict};
use quatlab::doc::formula::{formula, Node};
use quatlab::doc::{Block, Inline};
use quatlab::driver::{check_path, check_paths};
use quatlab::literate::{self, Document};
use quatlab::render::json_report;
use std::path::{Path, PathBuf};
mod common;
use common::{quatlab, scratch};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn data(rel: &str) -> PathBuf {
    root().join("tests/data").join(rel)
}

fn write(path: &Path, text: &str) {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).ok();
    }
    std::fs::write(path, text).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

fn step_lines(t: &FileTrace) -> Vec<usize> {
    t.steps().map(|s| s.line).collect()
}

fn md_line(path: &Path, line: usize) -> String {
    let src = std::fs::read_to_string(path).unwrap_or_default();
    src.lines().nth(line - 1).unwrap_or("").to_string()
}

#[test]
fn steps_are_reported_at_their_lines_in_the_md_file() {
    let path = data("ok/literate-conjugate.md");
    let t = check_path(&path);
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0);
    assert_eq!(step_lines(&t), [11, 12, 20, 21, 22]);
    for s in t.steps() {
        let text = md_line(&path, s.line);
        let text = text.trim_start();
        assert!(
            text.starts_with("claim") || text.starts_with('='),
            "line {}: {text}",
            s.line
        );
    }
    let claims: Vec<usize> = t
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Claim { line, .. } => Some(*line),
            _ => None,
        })
        .collect();
    assert_eq!(claims, [11, 12, 19]);
    assert_eq!(
        t.title.as_deref(),
        Some("Conjugating a product swaps its factors")
    );
    assert_eq!(
        t.source.as_deref(),
        Some("Lecture 10, \"Quaternion — Conjugation of the quaternion\"")
    );
    let verdicts: Vec<Verdict> = t.steps().map(|s| s.verdict).collect();
    assert_eq!(
        verdicts,
        [
            Verdict::Verified,
            Verdict::Erratum,
            Verdict::Verified,
            Verdict::Verified,
            Verdict::Verified
        ]
    );
}

#[test]
fn prose_math_that_does_not_parse_is_a_warning_with_md_line_column_and_caret() {
    let path = data("err/literate-prose-math.md");
    let t = check_path(&path);
    // The block's syntax error fails the file; the prose math only warns.
    assert_eq!(exit_code(std::slice::from_ref(&t)), 2);
    let at: Vec<(usize, usize)> = t.syntax_errors.iter().map(|e| (e.line, e.column)).collect();
    assert_eq!(at, [(9, 15)]);
    let at: Vec<(usize, usize)> = t.warnings.iter().map(|w| (w.line, w.column)).collect();
    assert_eq!(at, [(4, 38), (5, 17)]);
    for e in &t.warnings {
        let text = md_line(&path, e.line);
        let rendered = e.rendered.to_string();
        let mut lines = rendered.lines();
        let head = lines.next().unwrap_or("");
        assert!(
            head.contains(&format!("literate-prose-math.md:{}:{}: ", e.line, e.column)),
            "{head}"
        );
        // The source line is the `.md` line itself (a quote marker included), and the
        // caret stands under the column.
        assert_eq!(lines.next(), Some(format!("  {text}").as_str()));
        let caret = lines.next().unwrap_or("");
        assert_eq!(caret.find('^'), Some(e.column + 1), "{}", e.rendered);
    }
    let chars: Vec<char> = md_line(&path, 4).chars().collect();
    assert_eq!(chars.get(37), Some(&'('));
    assert_eq!(
        t.warnings[0].message,
        "this math is shown as written: unclosed `(`"
    );
    assert!(t.warnings[1].message.contains("juxtaposition"));
    // Without the block's error the file passes: prose math never fails it.
    let src = std::fs::read_to_string(&path).unwrap_or_default();
    let fixed = quatlab::driver::check_literate(
        "fixed.md",
        &src.replace("claim p q = = q p", "claim p q ≠ q p"),
    );
    assert!(fixed.syntax_errors.is_empty(), "{:?}", fixed.syntax_errors);
    assert_eq!(fixed.warnings.len(), 2);
    assert_eq!(exit_code(std::slice::from_ref(&fixed)), 0);
    // The valid block is still checked.
    assert_eq!(step_lines(&t), [15]);
}

#[test]
fn json_reports_md_line_numbers() {
    let files = check_paths(&[
        data("ok/literate-conjugate.md"),
        data("err/literate-prose-math.md"),
    ]);
    let j = json_report(&files);
    let lines: Vec<u64> = j["files"][0]["steps"]
        .as_array()
        .map(|a| a.iter().filter_map(|s| s["line"].as_u64()).collect())
        .unwrap_or_default();
    assert_eq!(lines, [11, 12, 20, 21, 22], "{j}");
    assert_eq!(
        j["files"][0]["title"].as_str(),
        Some("Conjugating a product swaps its factors")
    );
    let errs = &j["files"][1]["syntax_errors"];
    assert_eq!(errs[0]["line"].as_u64(), Some(9), "{j}");
    assert_eq!(errs[0]["column"].as_u64(), Some(15), "{j}");
}

#[test]
fn a_directory_scan_takes_only_markdown_with_quatlab_blocks() {
    let d = scratch("literate-scan");
    write(&d.join("a.proof"), "claim 1 + 1 = 2\n");
    write(&d.join("b.md"), "# B\n\n```quatlab\nclaim 2 + 2 = 4\n```\n");
    write(
        &d.join("notes.md"),
        "# Notes\n\nNothing to check, $x + y$.\n",
    );
    write(
        &d.join("mentions.md"),
        "# About quatlab\n\nRun `quatlab check`:\n\n```text\nquatlab check proofs\n```\n\n    ```quatlab\n    indented, so code\n",
    );
    write(&d.join("sub/c.md"), "~~~quatlab\nclaim 3 = 3\n~~~\n");
    write(&d.join("sub/readme.txt"), "```quatlab\nclaim 1 = 2\n```\n");
    let files = check_paths(std::slice::from_ref(&d));
    let mut names: Vec<String> = files
        .iter()
        .map(|f| {
            Path::new(&f.path)
                .strip_prefix(&d)
                .map_or(f.path.clone(), |p| p.display().to_string())
        })
        .collect();
    names.sort();
    assert_eq!(names, ["a.proof", "b.md", "sub/c.md"]);
    assert_eq!(exit_code(&files), 0);
    assert!(files.iter().all(|f| f.unreadable.is_none()));
}

#[test]
fn a_markdown_file_without_blocks_named_on_the_command_line_is_refused() {
    let d = scratch("literate-not-a-document");
    let p = d.join("notes.md");
    write(&p, "# Notes\n\nNo blocks here.\n");
    let t = check_path(&p);
    assert!(
        t.unreadable
            .as_deref()
            .is_some_and(|u| u.contains("not a proof document")),
        "{:?}",
        t.unreadable
    );
    assert_eq!(exit_code(std::slice::from_ref(&t)), 2);
}

#[test]
fn blocks_read_as_one_file_even_across_prose() {
    // Declarations, lets and assumptions carry over, and even a chain may go on in the next
    // block, exactly as if the blocks were concatenated.
    let md = "# Carry over\n\n```quatlab\nquaternion p, q\nlet r = p q\nclaim r*\n```\n\nThe chain goes on:\n\n```quatlab\n  = q* p*\n  = (p q)*\n```\n";
    let t = quatlab::driver::check_literate("carry.md", md);
    assert_eq!(step_lines(&t), [12, 13]);
    assert!(t.steps().all(|s| s.verdict == Verdict::Verified));
    assert!(t.syntax_errors.is_empty());
}

#[test]
fn prose_math_need_not_use_declared_names_and_is_not_checked() {
    let md = "# Prose\n\nWith $x y + z$ and $a = b$ (false, but not checked) and $R_x(45°)$.\n\n```quatlab\nclaim 1 = 1\n```\n";
    let t = quatlab::driver::check_literate("prose.md", md);
    assert!(t.syntax_errors.is_empty(), "{:?}", t.syntax_errors);
    assert_eq!(step_lines(&t), [6]);
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0);
}

#[test]
fn crlf_and_a_byte_order_mark_keep_the_lines() {
    let md = "\u{feff}# Windows\r\n\r\nBad $(x$ math.\r\n\r\n```quatlab\r\nquaternion p\r\nclaim p** = p\r\n```\r\n";
    let t = quatlab::driver::check_literate("crlf.md", md);
    assert_eq!(step_lines(&t), [7]);
    assert!(t.steps().all(|s| s.verdict == Verdict::Verified));
    let at: Vec<(usize, usize)> = t.warnings.iter().map(|e| (e.line, e.column)).collect();
    assert_eq!(at, [(3, 6)]);
    assert!(t.syntax_errors.is_empty());
    assert_eq!(t.title.as_deref(), Some("Windows"));
}

#[test]
fn an_unclosed_fence_runs_to_the_end() {
    let md = "# Open\n\n```quatlab\nclaim 2 = 2\n\nclaim 3 ≠ 4\n";
    let t = quatlab::driver::check_literate("open.md", md);
    assert_eq!(step_lines(&t), [4, 6]);
    let doc = Document::parse(md);
    let blocks = doc.proof_blocks();
    assert_eq!(blocks.len(), 1);
    assert_eq!((blocks[0].start_line, blocks[0].end_line), (3, 6));
    assert_eq!(blocks[0].lines, 4..7);
}

#[test]
fn the_document_model_interleaves_prose_and_blocks() {
    let src = std::fs::read_to_string(data("ok/literate-conjugate.md")).unwrap_or_default();
    let doc = Document::parse(&src);
    let kinds: Vec<&str> = doc
        .blocks
        .iter()
        .map(|b| match b {
            Block::Html(_) => "html",
            Block::Para(_) => "paragraph",
            Block::ProofSlot(_) => "proof",
            _ => "other",
        })
        .collect();
    assert_eq!(kinds, ["html", "paragraph", "proof", "paragraph", "proof"]);
    let t = check_path(&data("ok/literate-conjugate.md"));
    let blocks = doc.proof_blocks();
    let per_block: Vec<usize> = blocks
        .iter()
        .map(|b| t.steps().filter(|s| b.contains_line(s.line)).count())
        .collect();
    assert_eq!(per_block, [2, 3]);
}

// ---------------------------------------------------------------------------------------------
// The command line.

#[test]
fn the_cli_checks_and_hands_out_a_markdown_document() {
    let root = root();
    let out = quatlab(&["check", "tests/data/ok/literate-conjugate.md"], &root);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("  20 |   = (p q)(p q)*"), "{text}");

    let out = quatlab(&["check", "tests/data/err/literate-prose-math.md"], &root);
    assert_eq!(out.status.code(), Some(2));

    // A handout shows the document's prose with its checked steps in place.
    let out = quatlab(&["handout", "tests/data/ok/literate-conjugate.md"], &root);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = String::from_utf8_lossy(&out.stdout);
    assert!(html.contains("Conjugating a product swaps its factors"));
    for line in [11, 12, 20, 21, 22] {
        assert!(html.contains(&format!("id=\"f1-l{line}\"")), "line {line}");
    }
    let out = quatlab(
        &[
            "handout",
            "tests/data/ok/literate-conjugate.md",
            "--format",
            "md",
        ],
        &root,
    );
    assert!(out.status.success());
    let md = String::from_utf8_lossy(&out.stdout);
    // The student edition lists the erratum without its source line.
    assert!(
        md.contains("Errata found in the source") && md.contains("In the text"),
        "the erratum is listed: {md}"
    );
    assert!(!md.contains("Line 12"), "{md}");
    assert!(md.contains("Take any two quaternions"), "{md}");
}

#[test]
fn a_handout_never_overwrites_a_literate_document() {
    let d = scratch("literate-handout-target");
    let doc = "# Keep me\n\n```quatlab\nclaim 1 = 1\n```\n";
    write(&d.join("keep.md"), doc);
    write(
        &d.join("other.md"),
        "# Other\n\n```quatlab\nclaim 2 = 2\n```\n",
    );
    let out = quatlab(
        &["handout", "other.md", "--format", "md", "-o", "keep.md"],
        &d,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("refusing to overwrite"));
    assert_eq!(
        std::fs::read_to_string(d.join("keep.md")).ok().as_deref(),
        Some(doc)
    );
    // A Markdown handout may replace an earlier handout (which has no `quatlab` block).
    let out = quatlab(
        &["handout", "other.md", "--format", "md", "-o", "handout.md"],
        &d,
    );
    assert!(out.status.success());
    let out = quatlab(
        &["handout", "other.md", "--format", "md", "-o", "handout.md"],
        &d,
    );
    assert!(out.status.success());
    assert!(!literate::is_proof_document_file(&d.join("handout.md")));
}

// ---------------------------------------------------------------------------------------------
// Robustness: any text is a document, and its proof text keeps the `.md`'s lines and bytes.

mod robustness {
    use super::*;
    use proptest::prelude::*;

    fn piece() -> impl Strategy<Value = &'static str> {
        prop::sample::select(vec![
            "```quatlab\n",
            "~~~ quatlab\n",
            "```\n",
            "~~~\n",
            "> ",
            "- ",
            "1. ",
            "    ",
            "\t",
            "\n",
            "\r\n",
            "$",
            "$$",
            "`",
            "*",
            "|",
            "---\n",
            "# ",
            "source: ",
            "quaternion p, q\n",
            "claim (p q)* = q* p*\n",
            "  = p q\n",
            "(",
            "θ",
            "×",
            "<!-- ",
            " -->",
            "x + y",
            "text ",
        ])
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(1000))]

        #[test]
        fn parsing_never_fails_and_keeps_the_lines(pieces in prop::collection::vec(piece(), 0..40)) {
            let md: String = pieces.concat();
            let doc = Document::parse(&md);
            prop_assert_eq!(doc.proof.len(), md.len());
            let md_lines: Vec<&str> = md.split('\n').collect();
            let proof_lines: Vec<&str> = doc.proof.split('\n').collect();
            prop_assert_eq!(md_lines.len(), proof_lines.len());
            for (m, p) in md_lines.iter().zip(&proof_lines) {
                // A line of the proof text is blank, or the `.md` line with a prefix blanked.
                let kept = p.trim_start();
                prop_assert!(kept.is_empty() || m.ends_with(kept), "{:?} / {:?}", m, p);
            }
            let map = quatlab::lang::SourceMap::new(&md);
            for e in &doc.errors {
                prop_assert!(e.span.end <= md.len());
                prop_assert!(map.line_col(e.span.start).line <= md_lines.len());
            }
            prop_assert_eq!(doc.proof_blocks().len(), doc.proof_blocks);
            prop_assert_eq!(literate::is_proof_document(&md), doc.proof_blocks > 0);
        }

        #[test]
        fn checking_never_fails_and_reports_md_positions(pieces in prop::collection::vec(piece(), 0..30)) {
            let md: String = pieces.concat();
            let t = quatlab::driver::check_literate("fuzz.md", &md);
            let n = md.split('\n').count();
            for e in &t.syntax_errors {
                prop_assert!(e.line >= 1 && e.line <= n, "{:?}", e);
                prop_assert!(e.rendered.to_string().contains('^'));
            }
            for s in t.steps() {
                prop_assert!(s.line >= 1 && s.line <= n);
            }
        }
    }
}

#[test]
fn prose_math_reads_fractions_and_arrows_and_shows_the_rest_as_written() {
    let md = "# T\n\nThe cycle $x → y → z → x$, $θ \\mapsto R_z(θ)$, $\\frac{θ}{2}$ and $\\top$.\n\n```quatlab\nclaim 1 = 1\n```\n";
    let t = quatlab::driver::check_literate("arrows.md", md);
    assert!(t.syntax_errors.is_empty(), "{:?}", t.syntax_errors);
    // Only `\top` is not read: a warning at its column, and the file passes.
    let at: Vec<(usize, usize)> = t.warnings.iter().map(|w| (w.line, w.column)).collect();
    assert_eq!(at, [(3, 67)], "{:?}", t.warnings);
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0);
    let doc = Document::parse(md);
    let maths: Vec<&Node> = match &doc.blocks[0] {
        Block::Para(content) => content
            .iter()
            .filter_map(|i| match i {
                Inline::Math(m) => Some(m),
                _ => None,
            })
            .collect(),
        other => panic!("{other:?}"),
    };
    // The formulas between arrows are read, and the arrows set between them.
    let arrow = |a: &str| Node::Op(a.to_string());
    let cycle = Node::Row(vec![
        formula("x"),
        arrow("→"),
        formula("y"),
        arrow("→"),
        formula("z"),
        arrow("→"),
        formula("x"),
    ]);
    let maps = Node::Row(vec![formula("θ"), arrow("↦"), formula("R_z(θ)")]);
    assert_eq!(
        maths,
        [
            &cycle,
            &maps,
            &formula("\\frac{θ}{2}"),
            &Node::Tex("\\top".into())
        ]
    );
}
