//! Handouts as a reader sees them: Debian's headless `chromium` at a 1000 px window measures
//! the lecture handout and a literate document. Every fence beside a matrix must be at least
//! 90 % of the matrix's height, no formula wider than its box, nothing wider than the window;
//! the same measurements again with a fontconfig that offers no math font at all, to show that
//! the math font embedded in the handout is the one in use (and, as a control, that without it
//! the fences do not stretch).
//!
//! The measuring script is added only to a copy of each handout; the handouts themselves have
//! no scripts. Screenshots of both editions of the lecture (student and instructor) and of the
//! literate document go to `target/tmp/browser/`; with `QUATLAB_UPDATE_SCREENSHOT=1` the
//! student edition's also replaces `snapshots/browser-lecture-1000px.png`.
//!
//! Without chromium the test is skipped with a message, and fails when `CI=true`, where
//! `.ci/run` installs it.

mod common;

use quatlab::handout::{check_documents, render, Edition, Format, Handout, Options};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The window width the handouts must fit.
const WIDTH: u32 = 1000;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The lecture's handout, with its literate prose, in one edition.
fn lecture(edition: Edition) -> String {
    let (files, documents) = check_documents(&[root().join("proofs")]);
    let opts = Options {
        edition,
        ..Options::default()
    };
    render(&Handout::with_prose(files, documents, &opts), Format::Html)
}

/// A handout of `paths` (files and literate documents, with their prose) in one edition, and
/// the number of steps it lays out.
fn handout_of(paths: &[PathBuf], edition: Edition) -> (String, usize) {
    let (files, documents) = check_documents(paths);
    let steps = files.iter().map(|f| f.steps().count()).sum();
    let opts = Options {
        edition,
        ..Options::default()
    };
    let html = render(&Handout::with_prose(files, documents, &opts), Format::Html);
    (html, steps)
}

/// A literate document of the kind a lecturer writes: prose with inline math, and proof blocks
/// with matrices, products of matrices, a long polynomial identity and products of functions.
const LITERATE: &str = r#"# Euler transforms, gimbal lock and the product of norms
source: a worked example

Three rotations about the principal axes make one matrix. With the middle angle zero, the
outer two rotations merge, $R_z(α) R_x(0) R_z(γ) = R_z(α + γ)$: one degree of freedom is lost.

```quatlab
angle α, β, γ
claim R_z(α) R_x(0) R_z(γ) = R_z(α + γ)
claim R_z(α) R_x(β)
  = [[cos α, -sin α, 0], [sin α, cos α, 0], [0, 0, 1]] [[1, 0, 0], [0, cos β, -sin β], [0, sin β, cos β]]
  = [[cos α, -sin α cos β, sin α sin β], [sin α, cos α cos β, -cos α sin β], [0, sin β, cos β]]
claim sin(α + β) = sin α cos β + cos α sin β
```

The norm of a product is the product of the norms; written out in components this is Euler's
four-square identity.

```quatlab
quaternion p, q
claim |q p|² = |q|² |p|²
claim (q_w p_w - q_x p_x - q_y p_y - q_z p_z)² + (q_w p_x + q_x p_w + q_y p_z - q_z p_y)² + (q_w p_y - q_x p_z + q_y p_w + q_z p_x)² + (q_w p_z + q_x p_y - q_y p_x + q_z p_w)²
  = (q_w² + q_x² + q_y² + q_z²) (p_w² + p_x² + p_y² + p_z²)
```

A unit quaternion as a rotation matrix:

```quatlab
assume |q| = 1
claim matrix(q)
  = [[1 - 2 (q_y² + q_z²), 2 (q_x q_y - q_w q_z), 2 (q_x q_z + q_w q_y)], [2 (q_x q_y + q_w q_z), 1 - 2 (q_x² + q_z²), 2 (q_y q_z - q_w q_x)], [2 (q_x q_z - q_w q_y), 2 (q_y q_z + q_w q_x), 1 - 2 (q_x² + q_y²)]]
```
"#;

fn literate() -> String {
    let f = quatlab::driver::check_literate("euler-and-norms.md", LITERATE);
    assert!(f.syntax_errors.is_empty(), "{:?}", f.syntax_errors);
    let h = Handout::new(vec![f], &Options::default());
    assert_eq!(
        h.summary().refuted + h.summary().error + h.summary().erratum_holds,
        0,
        "the literate example checks"
    );
    render(&h, Format::Html)
}

/// The measuring script, added to the `<head>` of a copy of the handout. Once the page and its
/// fonts have loaded it measures, and writes the result as JSON into a `<pre>` that
/// `--dump-dom` prints.
const PROBE: &str = r#"<script>
window.addEventListener('load', function () {
  document.fonts.ready.then(function () {
    var W = window.innerWidth;
    var box = function (e) { return e.getBoundingClientRect(); };
    // Matrices: an mtable with a fence on each side in its mrow.
    var fences = [], matrices = 0;
    Array.prototype.forEach.call(document.querySelectorAll('mtable'), function (t) {
      var row = t.parentElement;
      if (!row) return;
      var kids = Array.prototype.slice.call(row.children), i = kids.indexOf(t);
      var open = kids[i - 1], close = kids[i + 1];
      var isFence = function (e) { return e && e.localName === 'mo' && /^[\[\](){}|\u2016\u27E8\u27E9]$/.test(e.textContent.trim()); };
      if (!isFence(open) || !isFence(close)) return;
      matrices++;
      var h = box(t).height;
      [open, close].forEach(function (f) {
        fences.push({ ratio: h > 0 ? box(f).height / h : 0, fence: f.textContent.trim(), table: Math.round(h) });
      });
    });
    fences.sort(function (a, b) { return a.ratio - b.ratio; });
    // Formulas wider than the block that holds them.
    var blocks = 'div, p, li, td, th, header, h1, h2, h3, figure, section, article, body';
    var wide = [];
    var maths = document.querySelectorAll('math');
    Array.prototype.forEach.call(maths, function (m) {
      var c = m.parentElement && m.parentElement.closest(blocks);
      if (!c) return;
      var cs = getComputedStyle(c), cb = box(c), mb = box(m);
      var right = cb.right - parseFloat(cs.paddingRight) - parseFloat(cs.borderRightWidth);
      var over = Math.max(mb.right - right, c.scrollWidth - c.clientWidth);
      if (over > 1) wide.push({ over: Math.round(over), width: Math.round(mb.width), text: m.textContent.slice(0, 80) });
    });
    wide.sort(function (a, b) { return b.over - a.over; });
    // Whether text set in the math font is drawn in it: measured against the monospace fallback.
    var ctx = document.createElement('canvas').getContext('2d');
    var sample = '\uD835\uDEFC\uD835\uDEFD[x+y]=\u221A2';
    ctx.font = '40px "Quatlab Math", monospace';
    var inFont = ctx.measureText(sample).width;
    ctx.font = '40px monospace';
    var inFallback = ctx.measureText(sample).width;
    var face = [];
    document.fonts.forEach(function (f) { face.push(f.family.replace(/"/g, '') + ':' + f.status); });
    var out = {
      width: W,
      height: document.documentElement.scrollHeight,
      text: document.body.innerText,
      scrollWidth: document.documentElement.scrollWidth,
      maths: maths.length,
      matrices: matrices,
      fences: fences.length,
      minFence: fences.length ? fences[0] : null,
      shortFences: fences.filter(function (f) { return f.ratio < 0.9; }).length,
      wide: wide.length,
      widest: wide.slice(0, 5),
      faces: face,
      fontUsed: Math.abs(inFont - inFallback) > 1,
      mathFont: maths.length ? getComputedStyle(maths[0]).fontFamily : ''
    };
    var pre = document.createElement('pre');
    pre.id = 'quatlab-probe';
    pre.textContent = JSON.stringify(out);
    document.body.appendChild(pre);
  });
});
</script>"#;

/// One chromium run with a fresh profile; `fonts` is the fontconfig file to use, if any.
fn chromium(bin: &Path, dir: &Path, fonts: Option<&Path>, args: &[&str]) -> std::process::Output {
    let profile = tempdir(dir, "profile");
    let window = format!("--window-size={WIDTH},2400");
    let profile_arg = format!("--user-data-dir={}", profile.display());
    let mut all = vec![
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        "--no-first-run",
        "--disable-extensions",
        "--force-device-scale-factor=1",
        &window,
        &profile_arg,
    ];
    all.extend_from_slice(args);
    let mut cmd = Command::new(bin);
    cmd.args(&all);
    if let Some(f) = fonts {
        cmd.env("FONTCONFIG_FILE", f);
    }
    cmd.output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", bin.display()))
}

/// A new directory under `dir`.
fn tempdir(dir: &Path, prefix: &str) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = dir.join(format!("{prefix}-{}", N.fetch_add(1, Ordering::Relaxed)));
    std::fs::create_dir_all(&d).unwrap_or_else(|e| panic!("cannot create {}: {e}", d.display()));
    d
}

/// A fontconfig configuration whose only fonts are DejaVu Sans, Serif and Sans Mono (copied
/// into its own directory, leaving DejaVu's math font and every other font out).
fn fonts_without_math(dir: &Path) -> PathBuf {
    let fonts = dir.join("fonts");
    std::fs::create_dir_all(&fonts).unwrap_or_else(|e| panic!("{e}"));
    let mut copied = 0;
    for name in ["DejaVuSans.ttf", "DejaVuSerif.ttf", "DejaVuSansMono.ttf"] {
        let src = Path::new("/usr/share/fonts/truetype/dejavu").join(name);
        if src.is_file() {
            std::fs::copy(&src, fonts.join(name)).unwrap_or_else(|e| panic!("{e}"));
            copied += 1;
        }
    }
    let conf = dir.join("fonts.conf");
    std::fs::write(
        &conf,
        format!(
            "<?xml version=\"1.0\"?>\n<!DOCTYPE fontconfig SYSTEM \"fonts.dtd\">\n<fontconfig>\n  <dir>{}</dir>\n  <cachedir>{}</cachedir>\n</fontconfig>\n",
            fonts.display(),
            dir.join("cache").display()
        ),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    // When fontconfig's tools are installed, confirm that this configuration lists no math font.
    if let Some(fc) = common::which("fc-list") {
        let out = Command::new(fc)
            .args([":", "family"])
            .env("FONTCONFIG_FILE", &conf)
            .output()
            .unwrap_or_else(|e| panic!("{e}"));
        let list = String::from_utf8_lossy(&out.stdout).to_lowercase();
        assert!(
            copied == 0 || list.contains("dejavu"),
            "the fonts are offered: {list}"
        );
        assert!(!list.contains("math"), "a math font is offered: {list}");
    }
    conf
}

/// The measurements of `html` (a copy with the probe added) in chromium.
fn measure(
    bin: &Path,
    dir: &Path,
    name: &str,
    html: &str,
    fonts: Option<&Path>,
) -> serde_json::Value {
    assert!(
        !html.contains("<script"),
        "{name}: the handout has no scripts"
    );
    let page = dir.join(format!("{name}.probed.html"));
    std::fs::write(
        &page,
        html.replacen("<head>", &format!("<head>\n{PROBE}"), 1),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let out = chromium(
        bin,
        dir,
        fonts,
        &[
            "--virtual-time-budget=10000",
            "--dump-dom",
            &format!("file://{}", page.display()),
        ],
    );
    let dom = String::from_utf8_lossy(&out.stdout);
    let json = common::probe_json(&dom).unwrap_or_else(|| {
        panic!(
            "{name}: the probe did not run: {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let v: serde_json::Value =
        serde_json::from_str(&json).unwrap_or_else(|e| panic!("{name}: {e}: {json}"));
    println!(
        "{name}: window {} scrollWidth {} maths {} matrices {} fences {} short {} (min {}) wide {} faces {} font {} used {}",
        v["width"],
        v["scrollWidth"],
        v["maths"],
        v["matrices"],
        v["fences"],
        v["shortFences"],
        v["minFence"],
        v["wide"],
        v["faces"],
        v["mathFont"],
        v["fontUsed"]
    );
    v
}

fn screenshot(bin: &Path, dir: &Path, name: &str, html: &str, fonts: Option<&Path>) -> PathBuf {
    let page = dir.join(format!("{name}.html"));
    std::fs::write(&page, html).unwrap_or_else(|e| panic!("{e}"));
    let shot = dir.join(format!("{name}.png"));
    let out = chromium(
        bin,
        dir,
        fonts,
        &[
            "--virtual-time-budget=5000",
            &format!("--screenshot={}", shot.display()),
            &format!("file://{}", page.display()),
        ],
    );
    let size = std::fs::metadata(&shot).map(|m| m.len()).unwrap_or(0);
    assert!(
        size > 10_000,
        "{name}: no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    println!("screenshot: {}", shot.display());
    shot
}

/// The textbook layout: stretched fences, nothing too wide, the embedded font loaded.
fn assert_typeset(name: &str, v: &serde_json::Value, min_matrices: u64) {
    assert_eq!(v["width"].as_u64(), Some(u64::from(WIDTH)), "{name}: {v}");
    assert!(
        v["matrices"].as_u64().unwrap_or(0) >= min_matrices,
        "{name}: at least {min_matrices} matrices are measured: {v}"
    );
    assert_eq!(
        v["fences"].as_u64(),
        v["matrices"].as_u64().map(|m| 2 * m),
        "{name}: {v}"
    );
    assert_eq!(
        v["shortFences"].as_u64(),
        Some(0),
        "{name}: every fence beside a matrix is at least 90 % of its height: {v}"
    );
    assert_eq!(
        v["wide"].as_u64(),
        Some(0),
        "{name}: no formula is wider than its box: {v}"
    );
    assert!(
        v["scrollWidth"].as_u64().unwrap_or(u64::MAX) <= u64::from(WIDTH),
        "{name}: the page does not overflow the window: {v}"
    );
    let faces: Vec<&str> = v["faces"]
        .as_array()
        .map(|a| a.iter().filter_map(|f| f.as_str()).collect())
        .unwrap_or_default();
    assert!(
        faces.contains(&"Quatlab Math:loaded"),
        "{name}: the embedded math font is loaded: {v}"
    );
    assert_eq!(
        v["fontUsed"],
        serde_json::Value::Bool(true),
        "{name}: text in the math font is drawn in it: {v}"
    );
    assert!(
        v["mathFont"]
            .as_str()
            .is_some_and(|f| f.starts_with("\"Quatlab Math\"")),
        "{name}: {v}"
    );
}

#[test]
fn handouts_are_typeset_like_a_textbook_in_chromium() {
    let Some(bin) = common::require(&["chromium", "chromium-browser"], "chromium") else {
        return;
    };
    let d = common::scratch("browser");
    let no_math = fonts_without_math(&tempdir(&d, "fontconfig"));
    let editions = [
        ("lecture", lecture(Edition::Student), 40),
        ("lecture-instructor", lecture(Edition::Instructor), 40),
        ("literate", literate(), 4),
    ];
    for (name, html, min_matrices) in &editions {
        // With the machine's fonts, and with a fontconfig that offers no math font.
        let v = measure(&bin, &d, name, html, None);
        assert_typeset(name, &v, *min_matrices);
        let v = measure(
            &bin,
            &d,
            &format!("{name}-no-math-font"),
            html,
            Some(&no_math),
        );
        assert_typeset(&format!("{name} without a math font"), &v, *min_matrices);
        screenshot(&bin, &d, name, html, Some(&no_math));
    }

    // The control: the same handout without the embedded font, on the machine with no math
    // font, has no math font to draw with; so the font measured above is the embedded one.
    let (_, html, _) = &editions[2];
    let v = measure(
        &bin,
        &d,
        "literate-control",
        &strip_font_face(html),
        Some(&no_math),
    );
    assert_eq!(
        v["fontUsed"],
        serde_json::Value::Bool(false),
        "without the embedded font, the math font is not available: {v}"
    );
    assert_eq!(v["faces"].as_array().map(Vec::len), Some(0), "{v}");

    if std::env::var("QUATLAB_UPDATE_SCREENSHOT").is_ok_and(|v| v == "1") {
        std::fs::copy(
            d.join("lecture.png"),
            root().join("snapshots/browser-lecture-1000px.png"),
        )
        .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The handout with its `@font-face` rule removed.
fn strip_font_face(html: &str) -> String {
    let start = html.find("@font-face");
    let end = start.and_then(|s| html[s..].find('}').map(|e| s + e + 1));
    match (start, end) {
        (Some(s), Some(e)) => format!("{}{}", &html[..s], &html[e..]),
        _ => panic!("the handout has no @font-face rule"),
    }
}

/// The height a handout takes per step at a 1000 px window: a one-step claim is one displayed
/// equation with its mark at the margin, a chain one aligned display. The lecturer's notes
/// (84 steps, eight common mistakes) in the student edition take at most 110 px a step,
/// nothing is wider than the window, every fence stretches, and the visible text has none of
/// the checker's words. The lecture's handouts (both editions) are measured and printed too.
#[test]
fn a_handout_takes_little_height_per_step_in_chromium() {
    let Some(bin) = common::require(&["chromium", "chromium-browser"], "chromium") else {
        return;
    };
    let d = common::scratch("browser");
    let notes = root().join("examples/rotations-notes.md");
    let cases = [
        ("notes", vec![notes.clone()], Edition::Student, Some(110.0)),
        ("notes-instructor", vec![notes], Edition::Instructor, None),
        (
            "lecture-layout",
            vec![root().join("proofs")],
            Edition::Student,
            None,
        ),
        (
            "lecture-layout-instructor",
            vec![root().join("proofs")],
            Edition::Instructor,
            None,
        ),
    ];
    for (name, paths, edition, limit) in &cases {
        let (html, steps) = handout_of(paths, *edition);
        assert!(steps > 0, "{name}: has steps");
        let v = measure(&bin, &d, name, &html, None);
        let height = v["height"].as_f64().unwrap_or(f64::MAX);
        let per_step = height / steps as f64;
        println!("{name}: height {height} px, {steps} steps, {per_step:.1} px per step");
        screenshot(&bin, &d, name, &html, None);
        assert_typeset(name, &v, 1);
        if let Some(limit) = limit {
            assert!(
                per_step <= *limit,
                "{name}: {per_step:.1} px per step ({height} px for {steps} steps), at most {limit}"
            );
        }
        // The notes have no errata: their student edition speaks to students only.
        if *name == "notes" {
            let text = v["text"].as_str().unwrap_or_default();
            assert!(text.contains("A common mistake"), "{name}: {text}");
            for word in ["refuted", "as the file says", "erratum", "witness"] {
                assert!(
                    !text.contains(word),
                    "{name}: the student edition says {word:?}"
                );
            }
        }
    }
}
