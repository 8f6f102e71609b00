//! Teaching statements: `mistake "…"` (a common mistake shown to students, decided as an
//! erratum is, set apart in a handout and never listed among the errata) and `$…$`
//! mathematics in the notes of steps (`by`, `erratum`, `mistake`), typeset in every handout
//! format.

mod common;

use quatlab::check::{check_source, exit_code, FileTrace, Summary, Verdict};
use quatlab::doc::formula::formula;
use quatlab::doc::Inline;
use quatlab::handout::{render, Edition, Format, Handout, Options};
use quatlab::literate::note_inlines;
use quatlab::render::{json_report, text_file};

fn opts(edition: Edition) -> Options {
    Options {
        edition,
        ..Options::default()
    }
}

fn handout(f: &FileTrace, format: Format, edition: Edition) -> String {
    render(&Handout::new(vec![f.clone()], &opts(edition)), format)
}

/// The part of `s` from the first `from` to the next `to` after it.
fn between<'a>(s: &'a str, from: &str, to: &str) -> &'a str {
    let start = s.find(from).unwrap_or_else(|| panic!("no {from:?} in {s}"));
    let rest = &s[start..];
    let end = rest[from.len()..]
        .find(to)
        .map_or(rest.len(), |i| i + from.len());
    &rest[..end]
}

/// The common-mistake block of a handout: its step and notes, and the correction when it has
/// one (the block ends after the correction's display).
fn mistake_block(html: &str) -> &str {
    let start = html
        .find("<div class=\"common-mistake\">")
        .unwrap_or_else(|| panic!("no mistake block in {html}"));
    let from = html[start..].find("Instead").map_or(start, |i| start + i);
    let end = html[from..]
        .find("</div>\n</div>")
        .map_or(html.len(), |i| from + i);
    &html[start..end]
}

const MISTAKE: &str = "quaternion p, q\n\
claim (p q)*\n  \
  = p* q*   mistake \"the conjugate reverses the order of a product\"\n  \
  = q* p*   by \"the conjugate of a product\"\n";

#[test]
fn a_refuted_mistake_passes_as_an_erratum_does() {
    let t = check_source("m.proof", MISTAKE);
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0, "{}", text_file(&t));
    let steps: Vec<_> = t.steps().collect();
    assert_eq!(steps.len(), 2);
    let m = steps[0];
    assert_eq!(m.line, 3);
    assert_eq!(m.verdict, Verdict::Erratum);
    assert_eq!(
        m.mistake.as_deref(),
        Some("the conjugate reverses the order of a product")
    );
    assert_eq!(m.erratum, None);
    assert!(m.witness.is_some(), "a refuted mistake has its witness");
    // The next step is checked across the mistake, as across an erratum, and the chain
    // recovers there.
    assert_eq!(steps[1].verdict, Verdict::Verified);
    assert_eq!(steps[1].across, vec![3]);
    assert_eq!(steps[1].against_line, 2);
    assert_eq!(steps[1].mistake, None);
    assert!(
        m.recovery
            .as_deref()
            .is_some_and(|r| r.contains("recovers at line 4")),
        "{:?}",
        m.recovery
    );
    // Mistakes count with the errata.
    let s = Summary::of(std::slice::from_ref(&t));
    assert_eq!((s.verified, s.erratum, s.erratum_holds), (1, 1, 0));
}

#[test]
fn the_reports_name_the_mistake() {
    let t = check_source("m.proof", MISTAKE);
    let text = text_file(&t);
    assert!(
        text.contains("✗ mistake (refuted, as the file says)"),
        "{text}"
    );
    assert!(
        text.contains("mistake: the conjugate reverses the order of a product"),
        "{text}"
    );
    assert!(text.contains("1 erratum, 0 erratum-holds"), "{text}");
    let j = json_report(std::slice::from_ref(&t));
    let steps = &j["files"][0]["steps"];
    // The verdict value stays `erratum`; the explanation is an added field.
    assert_eq!(steps[0]["verdict"], "erratum");
    assert_eq!(
        steps[0]["mistake"],
        "the conjugate reverses the order of a product"
    );
    assert!(steps[0].get("erratum").is_none(), "{}", steps[0]);
    // Only a mistake step has the field.
    assert!(steps[1].get("mistake").is_none(), "{}", steps[1]);
    assert_eq!(steps[1]["verdict"], "verified");
    assert_eq!(j["summary"]["erratum"], 1);
}

#[test]
fn a_mistake_that_holds_is_erratum_holds() {
    let src = "quaternion p, q\nclaim (p q)* = q* p*  mistake \"students swap the order\"\n";
    let t = check_source("h.proof", src);
    assert_eq!(exit_code(std::slice::from_ref(&t)), 1, "{}", text_file(&t));
    let s = t.steps().next().unwrap_or_else(|| panic!("no step"));
    assert_eq!(s.verdict, Verdict::ErratumHolds);
    assert!(
        s.message.starts_with("marked mistake, but the step holds"),
        "{}",
        s.message
    );
    let j = json_report(std::slice::from_ref(&t));
    assert_eq!(j["files"][0]["steps"][0]["verdict"], "erratum-holds");
    assert_eq!(j["summary"]["erratum_holds"], 1);
    // It is a failure: listed at the front of a handout, which is not written without
    // `--allow-failures`.
    let h = Handout::new(vec![t.clone()], &opts(Edition::Student));
    assert_eq!(h.errata.len(), 1);
    assert_eq!(h.summary().erratum_holds, 1);
    let html = handout(&t, Format::Html, Edition::Student);
    assert!(!html.contains("A common mistake"), "{html}");
    assert!(
        html.contains("marked mistake, but the step holds"),
        "{html}"
    );
}

#[test]
fn erratum_and_mistake_on_one_step_is_an_error_with_its_position() {
    for (src, col) in [
        (
            "quaternion p, q\nclaim p q = q p  erratum \"a\" mistake \"b\"\n",
            30,
        ),
        (
            "quaternion p, q\nclaim p q = q p  mistake \"b\" erratum \"a\"\n",
            30,
        ),
    ] {
        let t = check_source("both.proof", src);
        assert_eq!(exit_code(std::slice::from_ref(&t)), 2, "{}", text_file(&t));
        let e = t
            .syntax_errors
            .first()
            .unwrap_or_else(|| panic!("no syntax error: {}", text_file(&t)));
        assert_eq!((e.line, e.column), (2, col), "{}", e.rendered);
        assert!(e.message.contains("not both"), "{}", e.message);
        assert!(
            e.rendered.to_string().contains("both.proof:2:30: "),
            "{}",
            e.rendered
        );
        assert!(e.rendered.to_string().contains('^'), "{}", e.rendered);
    }
    // Twice the same is the usual error; a note with no step is one too.
    let t = check_source(
        "twice.proof",
        "quaternion p, q\nclaim p q = q p  mistake \"a\" mistake \"b\"\n",
    );
    assert!(
        t.syntax_errors
            .iter()
            .any(|e| e.message.contains("at most one `mistake`")),
        "{}",
        text_file(&t)
    );
    let t = check_source("alone.proof", "quaternion p\nmistake \"x\"\nclaim p = p\n");
    assert!(
        t.syntax_errors
            .iter()
            .any(|e| e.line == 2 && e.message.contains("`mistake` belongs at the end of a step")),
        "{}",
        text_file(&t)
    );
    let t = check_source("claim.proof", "quaternion p\nclaim p mistake \"x\"\n");
    assert!(
        t.syntax_errors
            .iter()
            .any(|e| e.line == 2 && e.message.contains("`mistake` belongs to a step")),
        "{}",
        text_file(&t)
    );
}

#[test]
fn a_mistake_in_a_literate_document() {
    let md = "# Conjugates\n\nA common slip:\n\n```quatlab\nquaternion p, q\nclaim (p q)*\n  = p* q*   mistake \"the order must be reversed\"\n  = q* p*\n```\n";
    let t = quatlab::driver::check_literate("c.md", md);
    assert!(t.syntax_errors.is_empty(), "{}", text_file(&t));
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0, "{}", text_file(&t));
    let steps: Vec<_> = t.steps().collect();
    assert_eq!(steps[0].line, 8);
    assert_eq!(steps[0].verdict, Verdict::Erratum);
    assert_eq!(
        steps[0].mistake.as_deref(),
        Some("the order must be reversed")
    );
    assert_eq!(steps[1].across, vec![8]);
    // Both notes on one step: the error has the `.md`'s line and column.
    let bad = md.replace(
        "mistake \"the order must be reversed\"",
        "mistake \"x\" erratum \"y\"",
    );
    let t = quatlab::driver::check_literate("c.md", &bad);
    let e = t
        .syntax_errors
        .first()
        .unwrap_or_else(|| panic!("no error: {}", text_file(&t)));
    assert_eq!((e.line, e.column), (8, 25), "{}", e.rendered);
    // The handout of the document sets it apart.
    let (files, docs) = (vec![quatlab::driver::check_literate("c.md", md)], {
        vec![Some(quatlab::literate::Document::parse(md))]
    });
    let h = Handout::with_prose(files, docs, &opts(Edition::Student));
    assert!(h.errata.is_empty());
    let html = render(&h, Format::Html);
    let block = mistake_block(&html);
    assert!(block.contains("The order must be reversed."), "{block}");
}

/// One mistake and one erratum.
const BOTH: &str = "quaternion p, q\n\
claim (p q)*\n  \
  = p* q*   mistake \"the conjugate reverses the order of a product\"\n  \
  = q* p*\n\
claim p q = q p  erratum \"the slide commutes the factors\"\n";

#[test]
fn a_handout_sets_a_mistake_apart_and_lists_only_the_errata() {
    let t = check_source("both.proof", BOTH);
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0, "{}", text_file(&t));
    let h = Handout::new(vec![t.clone()], &opts(Edition::Student));
    assert_eq!(h.errata.len(), 1);
    assert_eq!(h.errata[0].step.line, 5);

    // HTML: the errata section has the erratum only; the mistake stands in its chain.
    let html = handout(&t, Format::Html, Edition::Student);
    let errata = between(&html, "<section class=\"errata\">", "</section>");
    assert!(
        errata.contains("The slide commutes the factors."),
        "{errata}"
    );
    assert!(!errata.contains("reverses the order"), "{errata}");
    assert!(!errata.contains("common mistake"), "{errata}");
    let block = mistake_block(&html);
    assert!(
        block.contains("<p><strong>A common mistake</strong></p>"),
        "{block}"
    );
    assert!(block.contains("id=\"f1-l3\""), "the step itself: {block}");
    assert!(
        block.contains("The conjugate reverses the order of a product."),
        "{block}"
    );
    // The correction follows the explanation.
    let explanation = block.find("reverses the order").unwrap_or(0);
    let instead = block.find("Instead:").unwrap_or(0);
    assert!(explanation < instead, "{block}");
    // No checker vocabulary for students.
    for word in ["refuted", "rratum", "as the file says", "Hint"] {
        assert!(!block.contains(word), "{word} in {block}");
    }
    // The mistake is in its place: after the claim, before the erratum's claim.
    let claim = html.find("<div class=\"claim\">").unwrap_or(usize::MAX);
    let at = html.find("<div class=\"common-mistake\">").unwrap_or(0);
    let erratum_step = html.find("id=\"f1-l5\"").unwrap_or(0);
    assert!(claim < at && at < erratum_step, "{html}");
    assert!(
        html.contains("1 erratum in the source confirmed, 1 common mistake shown to be wrong"),
        "{html}"
    );

    // LaTeX.
    let tex = handout(&t, Format::Tex, Edition::Student);
    let errata = between(&tex, "Errata found in the source", "\\end{itemize}");
    assert!(
        errata.contains("The slide commutes the factors."),
        "{errata}"
    );
    assert!(!errata.contains("reverses the order"), "{errata}");
    let block = between(&tex, "\\textbf{A common mistake}", "\\end{quote}");
    assert!(
        block.contains("The conjugate reverses the order of a product."),
        "{block}"
    );
    assert!(block.contains("\\label{f1-l3}"), "{block}");
    for word in ["refuted", "rratum}}", "as the file says"] {
        assert!(!block.contains(word), "{word} in {block}");
    }

    // Markdown: the mistake is a block quote.
    let md = handout(&t, Format::Md, Edition::Student);
    let errata = between(&md, "## Errata found in the source", "\\begin{aligned}");
    assert!(
        errata.contains("The slide commutes the factors."),
        "{errata}"
    );
    assert!(!errata.contains("reverses the order"), "{errata}");
    let block = between(&md, "> **A common mistake**", "\n\n$$");
    assert!(
        block.contains("> - The conjugate reverses the order of a product."),
        "{block}"
    );
    for word in ["refuted", "rratum", "as the file says"] {
        assert!(!block.contains(word), "{word} in {block}");
    }
}

#[test]
fn the_instructor_edition_names_the_mistake_as_the_checker_decided_it() {
    let t = check_source("both.proof", BOTH);
    let html = handout(&t, Format::Html, Edition::Instructor);
    let block = mistake_block(&html);
    assert!(
        block.contains("mistake: refuted, as the file says"),
        "{block}"
    );
    assert!(block.contains("Instead (line 4):"), "{block}");
    assert!(block.contains("witness"), "{block}");
}

const BY: &str = "quaternion q\nclaim q q* = q_w² + |q_v|²  by \"$q q* = q_w² + |q_v|²$\"\n";

#[test]
fn math_in_a_justification_is_typeset_in_every_format() {
    let t = check_source("by.proof", BY);
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0, "{}", text_file(&t));
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
    // The reports keep the text as written.
    let s = t.steps().next().unwrap_or_else(|| panic!("no step"));
    assert_eq!(s.by.as_deref(), Some("$q q* = q_w² + |q_v|²$"));
    assert!(text_file(&t).contains("by: $q q* = q_w² + |q_v|²$"));

    let html = handout(&t, Format::Html, Edition::Student);
    let verdict = between(&html, "<div class=\"why ok\">", "</div>");
    assert!(verdict.contains(">by <math"), "{verdict}");
    assert!(!verdict.contains('$'), "{verdict}");
    assert!(!verdict.contains("q_w²"), "{verdict}");

    // LaTeX: the machinery's own LaTeX of the formula, between dollars.
    let want =
        quatlab::render::math::latex(&quatlab::doc::formula::formula("q q* = q_w² + |q_v|²"));
    assert!(want.contains("^{2}"), "{want}");
    let tex = handout(&t, Format::Tex, Edition::Student);
    assert!(tex.contains(&format!("}}by ${want}$")), "{want} in {tex}");
    assert!(!tex.contains("q_w²"), "{tex}");
    assert!(!tex.contains('²'), "{tex}");

    let md = handout(&t, Format::Md, Edition::Student);
    assert!(md.contains(&format!("{{by ${want}$")), "{want} in {md}");
    assert!(!md.contains("q\\_w²"), "{md}");
}

#[test]
fn math_in_erratum_and_mistake_notes_is_typeset() {
    let src = "quaternion p, q\n\
claim (p q)*\n  \
  = p* q*   mistake \"the order must be $q* p*$\"\n  \
  = q* p*\n\
claim p q = q p  erratum \"$p q ≠ q p$ in general\"\n";
    let t = check_source("notes.proof", src);
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0, "{}", text_file(&t));
    let want = quatlab::render::math::latex(&quatlab::doc::formula::formula("q* p*"));
    let tex = handout(&t, Format::Tex, Edition::Student);
    let block = between(&tex, "\\textbf{A common mistake}", "\\end{quote}");
    assert!(
        block.contains(&format!("The order must be ${want}$.")),
        "{block}"
    );
    let ne = quatlab::render::math::latex(&quatlab::doc::formula::formula("p q ≠ q p"));
    let errata = between(&tex, "Errata found in the source", "\\end{itemize}");
    assert!(errata.contains(&format!("${ne}$ in general.")), "{errata}");
    assert!(
        tex.contains(&format!("Erratum: ${ne}$ in general.")),
        "{tex}"
    );
    let html = handout(&t, Format::Html, Edition::Student);
    let block = mistake_block(&html);
    assert!(block.contains("The order must be <math"), "{block}");
    // The JSON report keeps the raw text.
    let j = json_report(std::slice::from_ref(&t));
    assert_eq!(
        j["files"][0]["steps"][0]["mistake"],
        "the order must be $q* p*$"
    );
    assert_eq!(
        j["files"][0]["steps"][2]["erratum"],
        "$p q ≠ q p$ in general"
    );
}

#[test]
fn note_math_that_does_not_parse_is_shown_as_written_with_a_warning() {
    let src = "quaternion q\nclaim q q* = |q|²  by \"see $q +$ above\"\n";
    let t = check_source("w.proof", src);
    // A warning, never a failure.
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0, "{}", text_file(&t));
    assert!(t.syntax_errors.is_empty());
    assert_eq!(t.warnings.len(), 1, "{:?}", t.warnings);
    let w = &t.warnings[0];
    assert_eq!(w.line, 2);
    // The column is inside the note, at the formula.
    let note_col = src
        .lines()
        .nth(1)
        .map_or(0, |l| l.find('"').unwrap_or(0) + 1);
    assert!(w.column > note_col, "{w:?}");
    assert!(
        w.message.contains("`by` note does not parse"),
        "{}",
        w.message
    );
    assert!(
        w.rendered
            .to_string()
            .contains(&format!("w.proof:2:{}: ", w.column)),
        "{}",
        w.rendered
    );
    assert!(w.rendered.to_string().contains('^'), "{}", w.rendered);
    let j = json_report(std::slice::from_ref(&t));
    assert_eq!(j["files"][0]["warnings"][0]["line"], 2);
    // The handout shows it as written.
    let html = handout(&t, Format::Html, Edition::Student);
    assert!(html.contains(">by see $q +$ above"), "{html}");
    let tex = handout(&t, Format::Tex, Edition::Student);
    assert!(tex.contains("}by see \\$q +\\$ above"), "{tex}");
    let md = handout(&t, Format::Md, Edition::Student);
    assert!(md.contains("{by see \\$q +\\$ above"), "{md}");
    // In a literate document the warning has the `.md`'s line.
    let doc = format!("# W\n\n```quatlab\n{src}```\n");
    let t = quatlab::driver::check_literate("w.md", &doc);
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0, "{}", text_file(&t));
    assert_eq!(t.warnings.len(), 1, "{:?}", t.warnings);
    assert_eq!(t.warnings[0].line, 5);
    assert!(
        t.warnings[0].rendered.to_string().contains("claim q q*"),
        "{}",
        t.warnings[0].rendered
    );
}

#[test]
fn plain_notes_are_unchanged() {
    let src =
        "quaternion p, q\nclaim (p q)* = q* p*  by \"definition of the conjugate, costs $5\"\n";
    let t = check_source("plain.proof", src);
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
    let html = handout(&t, Format::Html, Edition::Student);
    assert!(
        html.contains(">by definition of the conjugate, costs $5</div>"),
        "{html}"
    );
    let tex = handout(&t, Format::Tex, Edition::Student);
    assert!(
        tex.contains("}by definition of the conjugate, costs \\$5}"),
        "{tex}"
    );
}

#[test]
fn notes_split_into_prose_and_math_as_prose_does() {
    let kinds = |s: &str| -> Vec<String> {
        note_inlines(s)
            .0
            .iter()
            .map(|i| match i {
                Inline::Text(t) => format!("text {t}"),
                // The math of a note is parsed as prose math is.
                Inline::Math(m) => match ["q q*", "|q|²", "q p", "p"]
                    .iter()
                    .find(|t| formula(t) == *m)
                {
                    Some(t) => format!("math {t}"),
                    None => format!("math {m:?}"),
                },
                other => format!("{other:?}"),
            })
            .collect()
    };
    assert_eq!(kinds("no math"), ["text no math"]);
    assert_eq!(
        kinds("by $q q*$ and $|q|²$."),
        ["text by ", "math q q*", "text  and ", "math |q|²", "text ."]
    );
    // A dollar before a space does not open math, nor one after a space close it; `\$` is a
    // dollar.
    assert_eq!(kinds("$5 and $6"), ["text $5 and $6"]);
    assert_eq!(kinds("costs \\$5"), ["text costs $5"]);
    assert_eq!(kinds("$ q$"), ["text $ q$"]);
    assert_eq!(kinds("a $$q p$$ b"), ["text a ", "math q p", "text  b"]);
    // An unclosed dollar is text.
    assert_eq!(kinds("price $q"), ["text price $q"]);
    // A formula that does not parse stays as written, with its diagnostic.
    let (inl, diags) = note_inlines("see $q +$ and $p$");
    assert_eq!(diags.len(), 1);
    assert!(matches!(&inl[0], Inline::Text(t) if t == "see $q +$ and "));
    assert_eq!(inl[1], Inline::Math(formula("p")));
    let (_, diags) = note_inlines("a $#$ b");
    assert_eq!(diags.len(), 1);
}

#[test]
fn a_latex_handout_with_mistakes_and_note_math_compiles() {
    let Some(bin) = common::require(
        &["pdflatex"],
        "texlive-latex-base texlive-latex-recommended texlive-fonts-recommended texlive-pictures",
    ) else {
        return;
    };
    let d = common::scratch("teaching-pdflatex");
    let src = format!("{BOTH}{BY}claim p = p  by \"see $q +$, costs \\\\$5 {{}} % & _ #\"\n")
        .replacen("quaternion q\n", "", 1);
    let t = check_source("all.proof", &src);
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0, "{}", text_file(&t));
    for edition in [Edition::Student, Edition::Instructor] {
        let name = format!("teaching-{}", edition.name());
        let tex = handout(&t, Format::Tex, edition);
        let file = d.join(format!("{name}.tex"));
        std::fs::write(&file, &tex).unwrap_or_else(|e| panic!("{e}"));
        let out = std::process::Command::new(&bin)
            .args([
                "-interaction=nonstopmode",
                "-halt-on-error",
                "-no-shell-escape",
            ])
            .arg(format!("-output-directory={}", d.display()))
            .arg(&file)
            .current_dir(&d)
            .output()
            .unwrap_or_else(|e| panic!("cannot run pdflatex: {e}"));
        let log = std::fs::read_to_string(d.join(format!("{name}.log"))).unwrap_or_default();
        let errors: Vec<&str> = log.lines().filter(|l| l.starts_with('!')).collect();
        assert!(
            out.status.success() && errors.is_empty(),
            "pdflatex failed on {name}.tex: {errors:#?}\n{tex}"
        );
    }
}

#[test]
fn the_command_line_decides_mistakes_as_errata() {
    let d = common::scratch("teaching-cli");
    std::fs::write(d.join("ok.proof"), MISTAKE).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        d.join("holds.proof"),
        "quaternion p, q\nclaim (p q)* = q* p*  mistake \"students swap the order\"\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let out = common::quatlab(&["check", "--format", "json", "ok.proof"], &d);
    assert_eq!(out.status.code(), Some(0));
    let j: serde_json::Value =
        serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(j["files"][0]["steps"][0]["verdict"], "erratum");
    assert_eq!(
        j["files"][0]["steps"][0]["mistake"],
        "the conjugate reverses the order of a product"
    );
    let out = common::quatlab(&["check", "holds.proof"], &d);
    assert_eq!(out.status.code(), Some(1));
    // A handout is written for the refuted mistake, and refused for the one that holds.
    let out = common::quatlab(&["handout", "ok.proof", "-o", "ok.html"], &d);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(d.join("ok.html")).unwrap_or_default();
    assert!(html.contains("A common mistake"));
    assert!(
        !html.contains("Errata found in the source"),
        "no errata to list"
    );
    let out = common::quatlab(&["handout", "holds.proof", "-o", "holds.html"], &d);
    assert_eq!(out.status.code(), Some(1));
    assert!(!d.join("holds.html").exists());
}
