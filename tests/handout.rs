//! Handouts: snapshots of each format for the `q p q*` proof, the whole lecture in a real
//! headless browser (Debian's `chromium`) and through `pdflatex`, and the atomic writing of
//! the command line.
//!
//! The browser and LaTeX tests skip with a message when the tool is not installed, and fail
//! when `CI=true`, where `.ci/run` installs it.

use quatlab::check::{check_paths, check_source};
use quatlab::handout::{render, Format, Handout, Options};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The handout of one proof file, checked under its path relative to the crate.
fn handout_of(rel: &str, format: Format) -> String {
    let src = std::fs::read_to_string(root().join(rel))
        .unwrap_or_else(|e| panic!("cannot read {rel}: {e}"));
    let f = if rel.ends_with(".md") {
        quatlab::literate::check(rel, &src)
    } else {
        check_source(rel, &src)
    };
    render(&Handout::new(vec![f], &Options::default()), format)
}

fn lecture(format: Format) -> String {
    let files = check_paths(&[root().join("proofs")]);
    render(&Handout::new(files, &Options::default()), format)
}

macro_rules! snap {
    ($name:expr, $value:expr) => {
        insta::with_settings!({ snapshot_path => "../snapshots", prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!($name, $value);
        })
    };
}

#[test]
fn qpq_handout_html() {
    snap!(
        "handout_qpq_html",
        handout_of("proofs/08-qpq-rotation.md", Format::Html)
    );
}

#[test]
fn qpq_handout_md() {
    snap!(
        "handout_qpq_md",
        handout_of("proofs/08-qpq-rotation.md", Format::Md)
    );
}

#[test]
fn qpq_handout_tex() {
    snap!(
        "handout_qpq_tex",
        handout_of("proofs/08-qpq-rotation.md", Format::Tex)
    );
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
    let titles = [
        "Euler transform R_x(45°)",
        "Gimbal lock",
        "Keyframe interpolation",
        "Quaternions — basis",
        "q p q* rotates p",
    ];
    let pos: Vec<usize> = titles
        .iter()
        .map(|t| {
            html.find(&format!("<h2>{t}"))
                .unwrap_or_else(|| panic!("no section {t}"))
        })
        .collect();
    assert!(
        pos.windows(2).all(|w| w[0] < w[1]),
        "sections out of order: {pos:?}"
    );
    // Self-contained: no scripts and nothing fetched.
    assert!(!html.contains("<script"));
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
    // Both figures, as inline SVG.
    assert!(html.contains("<figure id=\"extraction-error\">\n<svg"));
    assert!(html.contains("<figure id=\"interpolation-paths\">\n<svg"));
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
    assert_eq!(html.matches("As written:").count(), errata_count);
}

#[test]
fn markdown_and_latex_carry_the_figures() {
    let md = lecture(Format::Md);
    assert_eq!(md.matches("](data:image/svg+xml;base64,").count(), 2);
    let tex = lecture(Format::Tex);
    assert_eq!(tex.matches("\\begin{tikzpicture}").count(), 2);
    assert!(tex.starts_with("\\documentclass"));
    assert!(tex.trim_end().ends_with("\\end{document}"));
}

// ---------------------------------------------------------------------------------------------
// The command line.

fn quatlab(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_quatlab"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run quatlab: {e}"))
}

fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap_or_else(|e| panic!("cannot create {}: {e}", d.display()));
    d
}

#[test]
fn the_cli_writes_atomically_and_never_over_a_directory_or_a_proof() {
    let d = scratch("cli-atomic");
    let proofs = root().join("proofs");
    let proofs = proofs.to_string_lossy();
    let out = quatlab(&["handout", &proofs, "-o", "lecture.html"], &d);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let written = std::fs::read_to_string(d.join("lecture.html")).unwrap_or_default();
    assert!(written.ends_with("</html>\n"));

    // A directory is refused, and so is a proof file, which is left as it was.
    std::fs::create_dir_all(d.join("out.html")).ok();
    let out = quatlab(&["handout", &proofs, "-o", "out.html"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a directory"));
    let proof = d.join("copy.proof");
    std::fs::write(&proof, "claim 1 = 1\n").ok();
    let out = quatlab(&["handout", "copy.proof", "-o", "copy.proof"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(&proof).ok().as_deref(),
        Some("claim 1 = 1\n")
    );

    // A write that fails (the directory does not exist) leaves nothing behind.
    let out = quatlab(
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
    let out = quatlab(&["handout", "copy.proof", "--format", "md"], &d);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("$$ = 1 $$"));
}

#[test]
fn a_handout_with_failing_steps_is_not_written_unless_allowed() {
    let d = scratch("cli-publishing");
    std::fs::write(
        d.join("slip.proof"),
        "quaternion p, q\nclaim (p q)* = q* p*\nclaim (p q)* = p* q*\n",
    )
    .ok();
    // A refuted step: nothing is written, the failing step is listed, exit status 1.
    let out = quatlab(&["handout", "slip.proof", "-o", "slip.html"], &d);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("nothing written"), "{err}");
    assert!(err.contains("slip.proof:3: refuted"), "{err}");
    assert!(!d.join("slip.html").exists());
    // Nor on standard output.
    let out = quatlab(&["handout", "slip.proof", "--format", "md"], &d);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    // With --allow-failures the handout is written with the step marked, and exits 0.
    let out = quatlab(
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
    assert!(written.contains("refuted"), "{written}");
    // A file with a syntax error is refused with exit status 2.
    std::fs::write(d.join("bad.proof"), "claim p * q = 1\n").ok();
    let out = quatlab(&["handout", "bad.proof", "-o", "bad.html"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(!d.join("bad.html").exists());
}

// ---------------------------------------------------------------------------------------------
// External tools.

/// The path of an executable on `PATH`.
fn which(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// The tool, or `None` after printing why the test is skipped; in CI a missing tool fails.
fn require(names: &[&str], package: &str) -> Option<PathBuf> {
    if let Some(p) = names.iter().find_map(|n| which(n)) {
        return Some(p);
    }
    let msg = format!(
        "{} is not installed (Debian: apt-get install -y {package})",
        names.join(" / ")
    );
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{msg}; .ci/run must install it");
    }
    eprintln!("SKIP: {msg}");
    None
}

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
    let Some(bin) = require(&["chromium", "chromium-browser"], "chromium") else {
        return;
    };
    let d = scratch("browser");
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
    let json = dom
        .split_once("<pre id=\"quatlab-probe\">")
        .and_then(|(_, rest)| rest.split_once("</pre>"))
        .map(|(j, _)| {
            j.replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&amp;", "&")
        })
        .unwrap_or_else(|| {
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
    assert_eq!(v["svgs"].as_u64(), Some(2), "{v}");
    assert_eq!(v["errors"].as_array().map(Vec::len), Some(0), "{v}");
    assert_eq!(
        v["resources"].as_array().map(Vec::len),
        Some(0),
        "nothing is fetched: {v}"
    );
}

fn pdflatex(bin: &Path, dir: &Path, name: &str, tex: &str) {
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
}

#[test]
fn the_latex_handout_and_sheet_compile_with_pdflatex() {
    let Some(bin) = require(
        &["pdflatex"],
        "texlive-latex-base texlive-latex-recommended texlive-fonts-recommended texlive-pictures",
    ) else {
        return;
    };
    let d = scratch("pdflatex");
    pdflatex(&bin, &d, "lecture", &lecture(Format::Tex));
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
        &quatlab::exercises::render(&sheet, Format::Tex),
    );
}
