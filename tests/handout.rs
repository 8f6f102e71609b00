//! Handouts: snapshots of each format and edition for a proof file and a literate document, the whole lecture in a real
//! headless browser (Debian's `chromium`) and through `pdflatex`, and the atomic writing of
//! the command line.
//!
//! The browser and LaTeX tests skip with a message when the tool is not installed, and fail
//! when `CI=true`, where `.ci/run` installs it.

mod common;

use quatlab::check::check_source;
use quatlab::driver::check_paths;
use quatlab::handout::{check_documents, render, Edition, Format, Handout, Options};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn opts(edition: Edition) -> Options {
    Options {
        edition,
        ..Options::default()
    }
}

/// The handout of one proof file, checked under its path relative to the crate.
fn handout_of(path: &str, format: Format, edition: Edition) -> String {
    let path = root().join(path);
    let src = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let f = check_source(&common::rel(&path), &src);
    render(&Handout::new(vec![f], &opts(edition)), format)
}

/// The handout of a literate document, with its prose, without figures.
fn literate_of(path: &str, format: Format, edition: Edition) -> String {
    let (files, docs) = check_documents(&[PathBuf::from(path)]);
    let o = Options {
        no_figures: true,
        ..opts(edition)
    };
    render(&Handout::with_prose(files, docs, &o), format)
}

fn lecture(format: Format) -> String {
    lecture_edition(format, Edition::Student)
}

fn lecture_edition(format: Format, edition: Edition) -> String {
    let (files, docs) = check_documents(&[root().join("proofs")]);
    render(&Handout::with_prose(files, docs, &opts(edition)), format)
}

macro_rules! snap {
    ($name:expr, $value:expr) => {
        common::snapshot_settings().bind(|| insta::assert_snapshot!($name, $value))
    };
}

const PROOF: &str = "tests/data/ok/unit-preserving-substitution.proof";
const LITERATE: &str = "tests/data/ok/literate-unit-matrix.md";
/// Every handout format with the name its snapshots carry.
const FORMATS: [(Format, &str); 3] = [
    (Format::Html, "html"),
    (Format::Md, "md"),
    (Format::Tex, "tex"),
];

#[test]
fn proof_handout_student() {
    for (f, name) in FORMATS {
        snap!(
            format!("handout_proof_student_{name}"),
            handout_of(PROOF, f, Edition::Student)
        );
    }
}

#[test]
fn proof_handout_instructor() {
    for (f, name) in FORMATS {
        snap!(
            format!("handout_proof_instructor_{name}"),
            handout_of(PROOF, f, Edition::Instructor)
        );
    }
}

#[test]
fn literate_handout_student() {
    for (f, name) in FORMATS {
        snap!(
            format!("handout_literate_student_{name}"),
            literate_of(LITERATE, f, Edition::Student)
        );
    }
}

#[test]
fn literate_handout_instructor() {
    for (f, name) in FORMATS {
        snap!(
            format!("handout_literate_instructor_{name}"),
            literate_of(LITERATE, f, Edition::Instructor)
        );
    }
}

/// The words of a laid-out document, each formula written `$`, so that what is said can be
/// asserted without depending on how the mathematics is typeset.
fn words(d: &quatlab::doc::Document) -> String {
    use quatlab::doc::{Block, Inline};
    fn inl(out: &mut String, c: &[Inline]) {
        for i in c {
            match i {
                Inline::Text(t) | Inline::Num(t) | Inline::Code(t) => out.push_str(t),
                Inline::Math(_) => out.push('$'),
                Inline::Emph(c) | Inline::Strong(c) | Inline::Link { content: c, .. } => {
                    inl(out, c)
                }
                Inline::Mark { mark, words, .. } => {
                    out.push_str(mark);
                    out.push(' ');
                    out.push_str(words);
                }
                _ => {}
            }
        }
    }
    fn blk(out: &mut String, bs: &[Block]) {
        for b in bs {
            match b {
                Block::Heading { content: c, .. } | Block::Para(c) | Block::Note(c) => inl(out, c),
                Block::Display(_) => out.push('$'),
                Block::List { items, .. } => items.iter().for_each(|i| blk(out, i)),
                Block::Quote(bs) | Block::Group { blocks: bs, .. } => blk(out, bs),
                Block::Step(s) => {
                    out.push_str("[step] ");
                    inl(out, &s.verdict);
                    for n in &s.notes {
                        out.push_str(" | ");
                        inl(out, n);
                    }
                    if let Some(d) = &s.detail {
                        out.push_str(" | ");
                        out.push_str(&d.summary);
                        for (l, v) in &d.rows {
                            out.push_str(&format!(" | {l}: "));
                            inl(out, v);
                        }
                    }
                }
                Block::Detail(d) => out.push_str(&d.summary),
                _ => {}
            }
            out.push('\n');
        }
    }
    let mut out = String::new();
    blk(&mut out, &d.blocks);
    out
}

fn laid_out(src: &str, edition: Edition) -> String {
    let f = check_source("ctx.proof", src);
    words(&quatlab::doc::layout::handout(
        &Handout::new(vec![f], &opts(edition)),
        edition,
    ))
}

#[test]
fn the_handout_states_the_context_of_every_step() {
    let src = "quaternion q\nvector u\nangle θ\nassume |q| = 1\nlet K = matrix(q)\nclaim det(K) = 1\n\
               section: Away from half turns\nassume |q| = 1\nassume q_w ≠ 0\nclaim quat_from_matrix(K) ~ q\n\
               section: Half angles\nassume |u| = 1\nclaim q q*\n  with q_v = sin(θ/2) u, q_w = cos(θ/2)\n  = 1\n";
    let w = laid_out(src, Edition::Student);
    // The declaration takes its unit constraint, with the scope the checker gives it.
    assert!(
        w.contains("Let $ be a quaternion with $ until the first section."),
        "{w}"
    );
    assert!(w.contains("Let $ be a vector."), "{w}");
    assert!(w.contains("Let $ be an angle."), "{w}");
    assert!(w.contains("Let $."), "the let is defined: {w}");
    // Assumptions inside a section hold for the rest of it.
    assert!(
        w.contains("Assume $ for the rest of this section. Assume $ for the rest of this section."),
        "{w}"
    );
    // The side condition is stated at the step that relies on it.
    assert!(w.contains("| Provided $, as assumed."), "{w}");
    // A `with` line is stated inside its chain, before the steps it applies to.
    let with = w
        .find("Substituting $ and $ for the rest of this chain:")
        .unwrap_or_else(|| panic!("{w}"));
    let last_step = w.rfind("[step]").unwrap_or(0);
    assert!(with < last_step, "{w}");
    // The order of the text is the order of the file.
    let decl = w.find("Let $ be a quaternion").unwrap_or(usize::MAX);
    let first_claim = w.find("[step]").unwrap_or(0);
    assert!(decl < first_claim, "{w}");
}

#[test]
fn the_instructor_edition_adds_floats_witnesses_and_residuals() {
    let src = "quaternion p, q\nclaim (p q)* = q* p*\nclaim (p q)* = p* q*  erratum \"the order must swap\"\n";
    let student = laid_out(src, Edition::Student);
    let instructor = laid_out(src, Edition::Instructor);
    for w in [&student, &instructor] {
        // Both explain the erratum.
        assert!(w.contains("Erratum: The order must swap."), "{w}");
    }
    // The student edition says it in plain words, the instructor edition in the checker's.
    assert!(student.contains("✗ wrong as printed"), "{student}");
    assert!(!student.contains("refuted"), "{student}");
    assert!(!student.contains("Line "), "{student}");
    assert!(
        instructor.contains("✗ erratum: refuted, as the file says"),
        "{instructor}"
    );
    for absent in ["witness", "residual", "f64"] {
        assert!(
            !student.contains(absent),
            "{absent} in the student edition: {student}"
        );
        assert!(
            instructor.contains(absent),
            "no {absent} in the instructor edition: {instructor}"
        );
    }
    // In HTML the detail is collapsed, and numbers do not wrap.
    let f = check_source("e.proof", src);
    let html = render(
        &Handout::new(vec![f.clone()], &opts(Edition::Instructor)),
        Format::Html,
    );
    assert!(
        html.contains("<details class=\"detail\"><summary>"),
        "{html}"
    );
    assert!(html.contains("<span class=\"num\">"), "{html}");
    assert!(html.contains(".num {") && html.contains("white-space: nowrap"));
    let html = render(
        &Handout::new(vec![f], &opts(Edition::Student)),
        Format::Html,
    );
    assert!(!html.contains("<details"), "{html}");
}

#[test]
fn an_inequality_is_typeset_with_its_relation() {
    let src = "scalar t\nassume t ≥ 0\nassume t ≤ 1\nclaim t² ≤ t\nclaim t² ≥ t  erratum \"t² < t inside the interval\"\n";
    let f = check_source("o.proof", src);
    let h = Handout::new(vec![f], &opts(Edition::Instructor));
    // Each step is the formula `≤ t`, not its source as code; LaTeX has `\leq` and `\geq`
    // (pdflatex sets no `≤` or `≥` in math mode), in the steps and in the assumptions.
    let tex = render(&h, Format::Tex);
    assert!(tex.contains("\\leq t") && tex.contains("\\geq t"), "{tex}");
    assert!(
        tex.contains("t \\geq 0") && tex.contains("t \\leq 1"),
        "{tex}"
    );
    assert!(!tex.contains('≤') && !tex.contains('≥'), "{tex}");
    let html = render(&h, Format::Html);
    assert!(html.contains("<mo>≤</mo><mi>t</mi>"), "{html}");
    assert!(!html.contains("<code>≤"), "{html}");
}

#[test]
fn a_literate_handout_is_its_prose_with_the_steps_in_place() {
    let md = literate_of(LITERATE, Format::Md, Edition::Student);
    let at = |s: &str| md.find(s).unwrap_or_else(|| panic!("no {s:?} in\n{md}"));
    // The prose, its headings and table, in the document's order, with each block's steps
    // between the paragraphs around it.
    let order = [
        at("A unit quaternion"),
        at("\\begin{aligned}\n\\det"),
        at("## Reading the quaternion back"),
        at("The formula divides by"),
        at("\\begin{aligned}\n\\operatorname{quat\\_from\\_matrix}"),
        at("| symbol | meaning |"),
        at("Substituting"),
    ];
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{order:?}\n{md}");
    // Prose math is typeset, not left as source.
    assert!(md.contains("$M = \\operatorname{matrix}"), "{md}");
    // The title's math is typeset too.
    let html = literate_of(LITERATE, Format::Html, Edition::Student);
    assert!(
        html.contains("<h1>The matrix of a unit quaternion <math>"),
        "{html}"
    );
    // Every step is there with its mark.
    let checked = check_paths(&[PathBuf::from(LITERATE)]);
    let steps = checked[0].steps().count();
    assert_eq!(html.matches("<div class=\"step ok\"").count(), steps);
}

#[test]
fn the_lecture_handout_reads_as_a_document() {
    let html = lecture(Format::Html);
    // The title, the errata up front, then the sections in the lecture's order.
    let errata = html
        .find("Errata found in the source")
        .unwrap_or(usize::MAX);
    let first = html.find("<article id=\"f1\"").unwrap_or(0);
    assert!(errata < first, "the errata come before the first section");
    // The files' headings, with their mathematics typeset (as MathML).
    let titles = [
        "<h2>Euler transform <math>",
        "<h2>Gimbal lock",
        "<h2>Keyframe interpolation",
        "<h2>Quaternions — basis",
        "<h2><math><mrow><mrow><mi>q</mi>",
    ];
    let pos: Vec<usize> = titles
        .iter()
        .map(|t| html.find(t).unwrap_or_else(|| panic!("no section {t}")))
        .collect();
    assert!(
        pos.windows(2).all(|w| w[0] < w[1]),
        "sections out of order: {pos:?}"
    );
    // Self-contained: no scripts and nothing fetched.
    assert!(!html.contains("<script"));
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
    // The lecture's three `figure` statements (extraction near a half turn, Euler-angle lerp
    // against slerp, q p q* in 3D), each as inline SVG.
    assert_eq!(html.matches("<figure id=\"f").count(), 3);
    assert_eq!(html.matches("-figure-").count(), 3);
    assert_eq!(
        html.matches("\">\n<svg").count(),
        3,
        "every figure is drawn as inline SVG"
    );
    // Every erratum of the checker is listed, with its correction.
    let errata_count = check_paths(&[root().join("proofs")])
        .iter()
        .flat_map(|f| {
            f.steps()
                .filter(|s| s.verdict.as_str() == "erratum")
                .map(|_| ())
                .collect::<Vec<_>>()
        })
        .count();
    assert_eq!(html.matches(">As written</div>").count(), errata_count);
}

#[test]
fn markdown_and_latex_carry_the_figures() {
    let md = lecture(Format::Md);
    assert_eq!(md.matches("](<data:image/svg+xml;base64,").count(), 3);
    let tex = lecture(Format::Tex);
    assert_eq!(tex.matches("\\begin{tikzpicture}").count(), 3);
    assert!(tex.starts_with("\\documentclass"));
    assert!(tex.trim_end().ends_with("\\end{document}"));
}

// ---------------------------------------------------------------------------------------------
// The command line.

#[test]
fn the_cli_writes_atomically_and_never_over_a_directory_or_a_proof() {
    let d = common::scratch("cli-atomic");
    let proofs = root().join("proofs");
    let proofs = proofs.to_string_lossy();
    let out = common::quatlab(&["handout", &proofs, "-o", "lecture.html"], &d);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let written = std::fs::read_to_string(d.join("lecture.html")).unwrap_or_default();
    assert!(written.ends_with("</html>\n"));

    // A directory is refused, and so is a proof file, which is left as it was.
    std::fs::create_dir_all(d.join("out.html")).ok();
    let out = common::quatlab(&["handout", &proofs, "-o", "out.html"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a directory"));
    let proof = d.join("copy.proof");
    std::fs::write(&proof, "claim 1 = 1\n").ok();
    let out = common::quatlab(&["handout", "copy.proof", "-o", "copy.proof"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(&proof).ok().as_deref(),
        Some("claim 1 = 1\n")
    );

    // A write that fails (the directory does not exist) leaves nothing behind.
    let out = common::quatlab(
        &["exercises", "--seed", "1", "-o", "missing/sheet.html"],
        &d,
    );
    assert_eq!(out.status.code(), Some(2));
    let leftovers: Vec<_> = std::fs::read_dir(&d)
        .map(|r| r.flatten().map(|e| e.file_name()).collect())
        .unwrap_or_default();
    assert!(
        leftovers
            .iter()
            .all(|n| !n.to_string_lossy().contains(".tmp-")),
        "{leftovers:?}"
    );

    // Without -o the document goes to standard output.
    let out = common::quatlab(&["handout", "copy.proof", "--format", "md"], &d);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("&= 1 &&\\text{✓}"));
}

#[test]
fn a_handout_with_failing_steps_is_not_written_unless_allowed() {
    let d = common::scratch("cli-publishing");
    std::fs::write(
        d.join("slip.proof"),
        "quaternion p, q\nclaim (p q)* = q* p*\nclaim (p q)* = p* q*\n",
    )
    .ok();
    // A refuted step: nothing is written, the failing step is listed, exit status 1.
    let out = common::quatlab(&["handout", "slip.proof", "-o", "slip.html"], &d);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("nothing written"), "{err}");
    assert!(err.contains("slip.proof:3: refuted"), "{err}");
    assert!(!d.join("slip.html").exists());
    // Nor on standard output.
    let out = common::quatlab(&["handout", "slip.proof", "--format", "md"], &d);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    // With --allow-failures the handout is written with the step marked, and exits 0.
    let out = common::quatlab(
        &[
            "handout",
            "slip.proof",
            "-o",
            "slip.html",
            "--allow-failures",
        ],
        &d,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let written = std::fs::read_to_string(d.join("slip.html")).unwrap_or_default();
    // The student edition marks the failing step in plain words.
    assert!(written.contains("title=\"wrong\""), "{written}");
    assert!(!written.contains("refuted"), "{written}");
    // A file with a syntax error is refused with exit status 2.
    std::fs::write(d.join("bad.proof"), "claim p * q = 1\n").ok();
    let out = common::quatlab(&["handout", "bad.proof", "-o", "bad.html"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(!d.join("bad.html").exists());
}

#[test]
fn the_cli_writes_either_edition_of_a_literate_document() {
    let d = common::scratch("cli-editions");
    let md = std::fs::read_to_string(root().join(LITERATE)).unwrap_or_default();
    std::fs::write(d.join("notes.md"), &md).unwrap_or_else(|e| panic!("{e}"));
    let run = |edition: &str, out: &str| {
        let o = common::quatlab(
            &["handout", "notes.md", "--edition", edition, "-o", out],
            &d,
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("({edition} edition)")));
        std::fs::read_to_string(d.join(out)).unwrap_or_default()
    };
    let student = run("student", "student.html");
    let instructor = run("instructor", "instructor.html");
    for html in [&student, &instructor] {
        assert!(
            html.contains("<p>A unit quaternion <math>"),
            "the prose is there: {html}"
        );
        assert!(
            html.contains("<h2>Reading the quaternion back</h2>"),
            "{html}"
        );
    }
    assert!(!student.contains("<details"));
    assert_eq!(instructor.matches("<details class=\"detail\">").count(), 4);
    // The default is the student edition; an unknown edition is a usage error.
    let o = common::quatlab(&["handout", "notes.md", "-o", "default.html"], &d);
    assert!(o.status.success());
    assert_eq!(
        std::fs::read_to_string(d.join("default.html")).unwrap_or_default(),
        student
    );
    let o = common::quatlab(&["handout", "notes.md", "--edition", "teacher"], &d);
    assert_eq!(o.status.code(), Some(2));
}

// ---------------------------------------------------------------------------------------------
// External tools.

/// A script, added only to the copy the browser test loads, that records errors and measures
/// the MathML once the page has loaded.
const PROBE: &str = r#"<script>
window.__quatlabErrors = [];
window.addEventListener('error', function (e) { window.__quatlabErrors.push(String(e.message || e.type)); }, true);
(function () { var orig = console.error; console.error = function () { window.__quatlabErrors.push(Array.prototype.join.call(arguments, ' ')); orig.apply(console, arguments); }; })();
window.addEventListener('load', function () {
  var maths = Array.prototype.slice.call(document.querySelectorAll('math'));
  var sized = maths.filter(function (m) { var r = m.getBoundingClientRect(); return r.width > 0 && r.height > 0; }).length;
  var stacked = false, fr = document.querySelector('mfrac');
  if (fr && fr.children.length === 2) { var a = fr.children[0].getBoundingClientRect(), b = fr.children[1].getBoundingClientRect(); stacked = a.bottom <= b.top + 1 && a.height > 0; }
  var tables = document.querySelectorAll('mtable').length;
  var display = maths.length ? getComputedStyle(maths[0]).display : '';
  var svgs = Array.prototype.slice.call(document.querySelectorAll('figure svg')).filter(function (s) { return s.getBoundingClientRect().width > 0; }).length;
  var resources = performance.getEntriesByType('resource').map(function (r) { return r.name; });
  var pre = document.createElement('pre');
  pre.id = 'quatlab-probe';
  pre.textContent = JSON.stringify({ maths: maths.length, sized: sized, stacked: stacked, tables: tables, display: display, svgs: svgs, errors: window.__quatlabErrors, resources: resources });
  document.body.appendChild(pre);
});
</script>"#;

fn chromium(bin: &Path, args: &[&str]) -> std::process::Output {
    let mut all = vec![
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        "--no-first-run",
        "--disable-extensions",
    ];
    all.extend_from_slice(args);
    Command::new(bin)
        .args(&all)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", bin.display()))
}

#[test]
fn the_lecture_handout_renders_in_a_headless_browser() {
    let Some(bin) = common::require(&["chromium", "chromium-browser"], "chromium") else {
        return;
    };
    let d = common::scratch("browser");
    let html = lecture(Format::Html);
    let page = d.join("lecture.html");
    std::fs::write(&page, &html).unwrap_or_else(|e| panic!("{e}"));

    // A screenshot for a person to look at.
    let shot = d.join("lecture-handout.png");
    let url = format!("file://{}", page.display());
    let out = chromium(
        &bin,
        &[
            "--window-size=1200,1800",
            &format!("--screenshot={}", shot.display()),
            &url,
        ],
    );
    let size = std::fs::metadata(&shot).map(|m| m.len()).unwrap_or(0);
    assert!(
        size > 10_000,
        "no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    println!("screenshot: {}", shot.display());

    // The page's own console, as chromium logs it.
    let out = chromium(
        &bin,
        &[
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=5000",
            "--dump-dom",
            &url,
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    let console: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains(":CONSOLE") || l.contains("Uncaught"))
        .collect();
    assert!(console.is_empty(), "console messages: {console:#?}");
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("<math"),
        "the DOM has no MathML"
    );

    // Measurements from a probed copy.
    let probed = d.join("probed.html");
    std::fs::write(
        &probed,
        html.replacen("<head>", &format!("<head>\n{PROBE}"), 1),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let out = chromium(
        &bin,
        &[
            "--virtual-time-budget=5000",
            "--dump-dom",
            &format!("file://{}", probed.display()),
        ],
    );
    let dom = String::from_utf8_lossy(&out.stdout);
    let json = common::probe_json(&dom).unwrap_or_else(|| {
        panic!(
            "the probe did not run: {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let v: serde_json::Value =
        serde_json::from_str(&json).unwrap_or_else(|e| panic!("{e}: {json}"));
    println!(
        "browser probe: maths {} sized {} tables {} display {} svgs {}",
        v["maths"], v["sized"], v["tables"], v["display"], v["svgs"]
    );
    let maths = v["maths"].as_u64().unwrap_or(0);
    assert!(maths > 200, "{v}");
    assert_eq!(
        v["sized"].as_u64(),
        Some(maths),
        "every math element has a non-zero size: {v}"
    );
    assert_eq!(
        v["stacked"],
        serde_json::Value::Bool(true),
        "a fraction is laid out as a fraction: {v}"
    );
    assert!(
        v["display"].as_str().is_some_and(|d| d.contains("math")),
        "MathML layout is active: {v}"
    );
    assert!(v["tables"].as_u64().unwrap_or(0) > 0, "{v}");
    assert_eq!(v["svgs"].as_u64(), Some(3), "{v}");
    assert_eq!(v["errors"].as_array().map(Vec::len), Some(0), "{v}");
    assert_eq!(
        v["resources"].as_array().map(Vec::len),
        Some(0),
        "nothing is fetched: {v}"
    );
}

#[test]
fn the_instructor_detail_never_breaks_a_number_across_lines() {
    let Some(bin) = common::require(&["chromium", "chromium-browser"], "chromium") else {
        return;
    };
    let d = common::scratch("browser-instructor");
    // Every detail opened, in a narrow window, with a probe that counts the numbers laid out
    // on more than one line (an inline box that wraps has several client rectangles).
    let html = lecture_edition(Format::Html, Edition::Instructor).replace(
        "<details class=\"detail\">",
        "<details class=\"detail\" open>",
    );
    let probe = r#"<script>
window.addEventListener('load', function () {
  var nums = Array.prototype.slice.call(document.querySelectorAll('details .num'));
  var broken = nums.filter(function (n) { return n.getClientRects().length > 1; }).length;
  var shown = nums.filter(function (n) { return n.getBoundingClientRect().width > 0; }).length;
  var pre = document.createElement('pre');
  pre.id = 'quatlab-probe';
  pre.textContent = JSON.stringify({ nums: nums.length, shown: shown, broken: broken });
  document.body.appendChild(pre);
});
</script>"#;
    let page = d.join("instructor.html");
    std::fs::write(
        &page,
        html.replacen("<head>", &format!("<head>\n{probe}"), 1),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let out = chromium(
        &bin,
        &[
            "--window-size=420,900",
            "--virtual-time-budget=5000",
            "--dump-dom",
            &format!("file://{}", page.display()),
        ],
    );
    let dom = String::from_utf8_lossy(&out.stdout);
    let json = common::probe_json(&dom).unwrap_or_else(|| {
        panic!(
            "the probe did not run: {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let v: serde_json::Value =
        serde_json::from_str(&json).unwrap_or_else(|e| panic!("{e}: {json}"));
    println!("instructor probe: {v}");
    let nums = v["nums"].as_u64().unwrap_or(0);
    assert!(nums > 100, "{v}");
    assert_eq!(v["shown"].as_u64(), Some(nums), "{v}");
    assert_eq!(v["broken"].as_u64(), Some(0), "{v}");
}

/// Compiles `tex` as `name.tex` in `dir` with pdflatex, which must succeed without errors;
/// returns the overfull boxes the log reports (`Overfull \hbox (4.3pt too wide) …`).
fn pdflatex(bin: &Path, dir: &Path, name: &str, tex: &str) -> Vec<String> {
    let file = dir.join(format!("{name}.tex"));
    std::fs::write(&file, tex).unwrap_or_else(|e| panic!("{e}"));
    let out = Command::new(bin)
        .args([
            "-interaction=nonstopmode",
            "-halt-on-error",
            "-no-shell-escape",
        ])
        .arg(format!("-output-directory={}", dir.display()))
        .arg(&file)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run pdflatex: {e}"));
    let log = std::fs::read_to_string(dir.join(format!("{name}.log"))).unwrap_or_default();
    let errors: Vec<&str> = log.lines().filter(|l| l.starts_with('!')).collect();
    assert!(
        out.status.success() && errors.is_empty(),
        "pdflatex failed on {name}.tex: {errors:#?}\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let pdf = dir.join(format!("{name}.pdf"));
    assert!(
        std::fs::metadata(&pdf).map(|m| m.len()).unwrap_or(0) > 1000,
        "no PDF"
    );
    println!("pdf: {}", pdf.display());
    log.lines()
        .filter(|l| l.starts_with("Overfull \\hbox"))
        .map(str::to_string)
        .collect()
}

#[test]
fn the_latex_handout_and_sheet_compile_with_pdflatex() {
    let Some(bin) = common::require(
        &["pdflatex"],
        "texlive-latex-base texlive-latex-recommended texlive-fonts-recommended texlive-pictures",
    ) else {
        return;
    };
    let d = common::scratch("pdflatex");
    // Both editions of the lecture, and a literate document with its prose (headings with
    // math, a table, quotes).
    // Neither edition of the lecture runs a line into the margin: chains whose left side and
    // right sides do not fit beside their reasons break, and the instructor's details wrap.
    let overfull = pdflatex(&bin, &d, "lecture", &lecture(Format::Tex));
    assert!(overfull.is_empty(), "the lecture: {overfull:#?}");
    let overfull = pdflatex(
        &bin,
        &d,
        "lecture-instructor",
        &lecture_edition(Format::Tex, Edition::Instructor),
    );
    assert!(
        overfull.is_empty(),
        "the lecture, instructor: {overfull:#?}"
    );
    for edition in [Edition::Student, Edition::Instructor] {
        pdflatex(
            &bin,
            &d,
            &format!("literate-{}", edition.name()),
            &literate_of(LITERATE, Format::Tex, edition),
        );
    }
    let sheet = quatlab::exercises::generate(&quatlab::exercises::SheetOptions {
        topics: quatlab::exercises::Topic::ALL.to_vec(),
        count: 14,
        seed: 2024,
    })
    .unwrap_or_else(|e| panic!("{e}"));
    pdflatex(
        &bin,
        &d,
        "sheet",
        &quatlab::handout::render_sheet(&sheet, Format::Tex),
    );
}

/// A plain proof file's full-line comments are its prose in the handout, in their place; a
/// `$…$` in its title or a `section:` is typeset; comments inside a chain, at the end of a
/// statement and rules of punctuation stay out.
#[test]
fn proof_file_comments_are_prose_and_titles_are_typeset() {
    let d = common::scratch("handout-comments");
    let path = d.join("comments.proof");
    let src = "title: Conjugating by $q$\n\
               section: Lengths under $R_z(α)$\n\
               # We fix a unit quaternion: $|q| = 1$,\n\
               # so *conjugation* preserves lengths.\n\
               \n\
               quaternion p, q\n\
               assume |q| = 1   # a trailing remark\n\
               # ------\n\
               # The claim below is the point.\n\
               claim |q p q*|² = |p|²\n\
               claim q q*\n\
               # inside the chain\n\
               \x20 = 1\n";
    std::fs::write(&path, src).unwrap_or_else(|e| panic!("{e}"));
    let (files, docs) = check_documents(std::slice::from_ref(&path));
    let s = quatlab::check::Summary::of(&files);
    assert_eq!(
        (s.verified, s.refuted, s.error),
        (2, 0, 0),
        "{:?}",
        files[0].items
    );
    let h = Handout::with_prose(files, docs, &opts(Edition::Student));
    let md = render(&h, Format::Md);
    let first = md
        .find("We fix a unit quaternion")
        .unwrap_or_else(|| panic!("the first comment is prose:\n{md}"));
    let second = md
        .find("The claim below is the point.")
        .unwrap_or_else(|| panic!("the second comment is prose:\n{md}"));
    let claim = md
        .find("\\begin{aligned}")
        .unwrap_or_else(|| panic!("a claim:\n{md}"));
    assert!(first < second && second < claim, "in their places:\n{md}");
    assert!(
        md.contains("*conjugation*"),
        "CommonMark in comments:\n{md}"
    );
    for absent in ["inside the chain", "trailing remark", "------"] {
        assert!(!md.contains(absent), "{absent:?} stays out:\n{md}");
    }
    // Math in the section title and the title, typeset in every format.
    assert!(md.contains("## Lengths under $R_{z}"), "{md}");
    let tex = render(&h, Format::Tex);
    assert!(tex.contains("Lengths under $R_{z}"), "{tex}");
    let html = render(&h, Format::Html);
    assert!(
        html.contains("<title>Conjugating by q</title>"),
        "plain text title"
    );
    assert!(!html.contains("$R_z"), "no dollars left in the HTML");
}

#[test]
fn a_handout_shows_no_absolute_path() {
    let d = common::scratch("absolute-paths");
    let lecture = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("proofs");
    let Some(at) = lecture.to_str() else { return };
    for format in ["html", "md", "tex"] {
        for edition in ["instructor", "student"] {
            let out = d.join(format!("lecture-{edition}.{format}"));
            let Some(o) = out.to_str() else { return };
            let r = common::quatlab(
                &[
                    "handout",
                    at,
                    "--format",
                    format,
                    "--edition",
                    edition,
                    "-o",
                    o,
                ],
                &d,
            );
            assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
            let text = std::fs::read_to_string(&out).unwrap_or_default();
            // The instructor sees which file each part comes from; a student sees no file.
            assert_eq!(
                text.contains("01-euler-transforms.md"),
                edition == "instructor",
                "{edition} {format}"
            );
            assert!(!text.contains(at), "the {format} handout shows {at}");
        }
    }
}

/// A one-step claim and a chain of three steps with a justification, in every format.
const ROWS: &str = "angle θ\nclaim cos 30° = √3/2\nclaim cos²θ\n  = 1 - sin²θ  by \"the Pythagorean identity\"\n  = (1 - sin θ) (1 + sin θ)\n";

#[test]
fn a_claim_is_one_displayed_equation_and_a_chain_one_aligned_display() {
    let f = check_source("rows.proof", ROWS);
    let h = Handout::new(vec![f], &opts(Edition::Student));
    assert_eq!(h.summary().verified, 3);

    // HTML: one grid per claim; a row is its left side (first row only), relation and right
    // side, reason and mark, with no "Claim:" line and no line of its own for the mark.
    let html = render(&h, Format::Html);
    assert!(!html.contains("Claim:"), "{html}");
    assert_eq!(html.matches("<div class=\"chain\">").count(), 2, "{html}");
    let rows: Vec<&str> = html
        .split("<div class=\"step ok\"")
        .skip(1)
        .map(|r| &r[..r.find("</p>").unwrap_or(r.len())])
        .collect();
    assert_eq!(rows.len(), 3, "{html}");
    for r in &rows {
        assert!(
            r.contains("<div class=\"rhs ok\"><math displaystyle=\"true\"><mrow><mo>="),
            "{r}"
        );
        assert!(
            r.ends_with("<span class=\"mark ok\" title=\"verified\">✓</span>"),
            "{r}"
        );
    }
    // The first row of each display has the left side; the chain's later rows leave it empty.
    assert!(rows[0].contains("<mi>cos</mi>"), "{}", rows[0]);
    assert!(rows[1].contains("<mi>cos</mi>"), "{}", rows[1]);
    assert!(
        rows[2].contains("\"></div><div class=\"rhs ok\">"),
        "{}",
        rows[2]
    );
    // The reason is in its row, beside the formula.
    assert!(
        rows[1].contains("<div class=\"why ok\">by the Pythagorean identity</div>"),
        "{}",
        rows[1]
    );
    // A fraction on display is display size.
    assert!(
        rows[0].contains("<math displaystyle=\"true\">"),
        "{}",
        rows[0]
    );

    // LaTeX: an align* per display, aligned at the relation, the mark as the row's tag.
    let tex = render(&h, Format::Tex);
    assert_eq!(tex.matches("\\begin{align*}").count(), 2, "{tex}");
    assert!(
        tex.contains("\\cos 30^{\\circ} &= \\frac{\\sqrt{3}}{2}\\tag*{"),
        "{tex}"
    );
    let chain = tex.rsplit("\\begin{align*}").next().unwrap_or_default();
    assert!(chain.contains("&&\\parbox[t]"), "{chain}");
    assert!(chain.contains("by the Pythagorean identity"), "{chain}");
    assert_eq!(chain.matches("\\tag*{").count(), 2, "{chain}");
    assert_eq!(chain.matches(" \\\\\n&= ").count(), 1, "{chain}");

    // Markdown: one aligned block per display, the mark on its row.
    let md = render(&h, Format::Md);
    assert_eq!(md.matches("$$\n\\begin{aligned}").count(), 2, "{md}");
    assert!(
        md.contains("\\cos 30^{\\circ} &= \\frac{\\sqrt{3}}{2} &&\\text{✓}\n\\end{aligned}"),
        "{md}"
    );
    assert!(
        md.contains("&&\\text{by the Pythagorean identity} &&\\text{✓} \\\\\n &= "),
        "{md}"
    );
}

/// Prose math that quatlab does not read is the author's TeX: LaTeX and Markdown set it as
/// written where that is safe, and as text where it could break the document.
#[test]
fn prose_tex_quatlab_does_not_read_is_set_as_written_where_safe() {
    let d = common::scratch("prose-tex");
    let doc = d.join("space.md");
    std::fs::write(
        &doc,
        "# Space\n\nLet $\\mathbb{R}^3$ be space, $\\|v\\|$ a length and $\\input{x}$ a trap.\n\n```quatlab\nclaim 1 + 1 = 2\n```\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let Some(path) = doc.to_str() else { return };
    for format in [Format::Tex, Format::Md] {
        let out = literate_of(path, format, Edition::Student);
        assert!(out.contains("${\\mathbb{R}^3}$"), "{out}");
        assert!(out.contains("${\\|v\\|}$"), "{out}");
        assert!(
            !out.contains("\\input{x}"),
            "an unsafe command is text:\n{out}"
        );
    }
    let html = literate_of(path, Format::Html, Edition::Student);
    assert!(html.contains("<mtext>\\mathbb{R}^3</mtext>"), "{html}");
}
