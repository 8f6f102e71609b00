//! Every letter the language accepts appears as itself in every handout format: a proof file and
//! a literate document that use every letter (declared, in claims, with subscripts, in the
//! title, the prose and the justifications) give HTML with the letters themselves, LaTeX and
//! Markdown with each letter's LaTeX form and never a `?` for one, and a PDF (through
//! `pdflatex`) whose text, as `pdftotext` extracts it, has the letters.
//!
//! The set of letters is found by lexing every character there is, not read from the table, so
//! a letter the lexer accepts and the writers cannot set fails here.
//!
//! The LaTeX test skips with a message when `pdflatex` or `pdftotext` is not installed, and
//! fails when `CI=true`, where `.ci/run` installs them.

mod common;

use quatlab::check::Summary;
use quatlab::handout::{check_documents, render, Edition, Format, Handout, Options};
use quatlab::lang::letters;
use quatlab::lang::{lex, TokenKind};
use std::path::Path;
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Every character that the lexer reads, on its own, as a one-letter name.
fn accepted_letters() -> Vec<char> {
    (0..=0x10FFFF_u32)
        .filter_map(char::from_u32)
        .filter(|c| {
            let s = c.to_string();
            matches!(lex(&s).as_slice(), [t] if t.kind == TokenKind::Name(s.clone()))
        })
        .collect()
}

/// The Greek letters among them.
fn greek() -> Vec<char> {
    accepted_letters()
        .into_iter()
        .filter(|c| !c.is_ascii())
        .collect()
}

/// The LaTeX form of a letter; the test fails for a letter without one.
fn tex_of(c: char) -> &'static str {
    letters::latex(c).unwrap_or_else(|| panic!("the lexer accepts {c:?}, which has no LaTeX form"))
}

/// The capitals (and `ο`) that are Latin letters in LaTeX, with the Latin letter.
fn latin_look_alike(c: char) -> Option<char> {
    let tex = tex_of(c);
    let latin = tex
        .strip_prefix("\\mathrm{")
        .and_then(|r| r.strip_suffix('}'));
    match latin {
        Some(l) => l.chars().next(),
        None if tex.len() == 1 => tex.chars().next(),
        None => None,
    }
}

#[test]
fn the_letters_the_lexer_accepts_are_the_table_and_each_has_a_latex_form() {
    let mut accepted = accepted_letters();
    let mut table: Vec<char> = letters::letters().collect();
    accepted.sort_unstable();
    table.sort_unstable();
    assert_eq!(accepted, table);
    let greek = greek();
    // The 24 lower-case letters with `ς` and without `π`, the 24 capitals, and six variants.
    assert_eq!(greek.len(), 54, "{greek:?}");
    for c in "ζηικνξορτυχϑϕϵϱςϖϰΓΔΛΑΟΩ".chars() {
        assert!(greek.contains(&c), "{c}");
    }
    assert!(!greek.contains(&'π'));
    for c in accepted {
        let tex = tex_of(c);
        assert!(
            tex.is_ascii() && !tex.contains('?') && !tex.is_empty(),
            "{c}: {tex}"
        );
    }
    for (c, tex) in [
        ('ϑ', "\\vartheta"),
        ('τ', "\\tau"),
        ('Γ', "\\Gamma"),
        ('ς', "\\varsigma"),
        ('ϰ', "\\varkappa"),
        ('ϕ', "\\phi"),
        ('φ', "\\varphi"),
        ('ε', "\\varepsilon"),
        ('ϵ', "\\epsilon"),
        ('Α', "\\mathrm{A}"),
        ('ο', "o"),
        ('Ο', "\\mathrm{O}"),
    ] {
        assert_eq!(tex_of(c), tex, "{c}");
    }
}

/// A proof file using every Greek letter: the lower-case letters and the variants are angles,
/// the capitals scalars, each in a claim that holds; subscripted names; letters in the title,
/// in the prose and in a justification.
fn proof_source(greek: &[char]) -> String {
    let (capitals, small): (Vec<char>, Vec<char>) = greek.iter().partition(|c| c.is_uppercase());
    let list = |cs: &[char]| {
        cs.iter()
            .map(char::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let all: String = greek.iter().map(|c| format!("{c} ")).collect();
    let mut src = String::from("title: The letters ϑ, τ and Γ\n");
    src.push_str(&format!("# In prose: {}\n", all.trim_end()));
    src.push_str(&format!("angle {}\n", list(&small)));
    src.push_str(&format!("scalar {}\n", list(&capitals)));
    src.push_str("scalar ϑ_x, θ_1, Γ_2, ϰ_ϑ\n");
    for c in &small {
        src.push_str(&format!(
            "claim sin²{c} + cos²{c} = 1   by \"the Pythagorean identity for {c}\"\n"
        ));
    }
    for c in &capitals {
        src.push_str(&format!("claim {c} + {c} = 2 {c}\n"));
    }
    src.push_str("claim ϑ_x + θ_1 + Γ_2 + ϰ_ϑ = ϰ_ϑ + Γ_2 + θ_1 + ϑ_x\n");
    src
}

fn opts(edition: Edition) -> Options {
    Options {
        edition,
        ..Options::default()
    }
}

/// The handout of the proof file, with its prose, in one format and edition; every step
/// verified.
fn proof_handout(format: Format, edition: Edition) -> String {
    let greek = greek();
    // A directory of its own for each call, as the tests run in parallel.
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, Ordering::Relaxed);
    let d = common::scratch(&format!("letters-proof-{n}"));
    let path = d.join("letters.proof");
    std::fs::write(&path, proof_source(&greek)).unwrap_or_else(|e| panic!("{e}"));
    let (files, docs) = check_documents(std::slice::from_ref(&path));
    let s = Summary::of(&files);
    let small = greek.iter().filter(|c| !c.is_uppercase()).count();
    let capitals = greek.len() - small;
    assert_eq!(
        (s.verified, s.refuted, s.error),
        (small + capitals + 1, 0, 0),
        "{files:?}"
    );
    render(&Handout::with_prose(files, docs, &opts(edition)), format)
}

/// A literate document with every Greek letter in its prose math, some written as LaTeX
/// commands, and a block that uses them.
fn literate_handout(dir: &Path, format: Format) -> String {
    let greek = greek();
    let sum: Vec<String> = greek.iter().map(char::to_string).collect();
    let src = format!(
        "# Letters: $ϑ$ and $\\tau$\n\n\
         Every letter in prose math: ${}$, and as commands $\\vartheta + \\varsigma + \\Gamma$.\n\n\
         ```quatlab\n\
         angle ϑ, ς\n\
         scalar Γ\n\
         claim cos²ϑ + sin²ϑ = 1\n\
         claim Γ + Γ = 2 Γ\n\
         ```\n",
        sum.join(" + ")
    );
    let path = dir.join("letters.md");
    std::fs::write(&path, src).unwrap_or_else(|e| panic!("{e}"));
    let (files, docs) = check_documents(std::slice::from_ref(&path));
    let s = Summary::of(&files);
    assert_eq!((s.verified, s.refuted, s.error), (2, 0, 0), "{:?}", files);
    render(
        &Handout::with_prose(files, docs, &opts(Edition::Student)),
        format,
    )
}

/// A LaTeX handout without its `\hypersetup{pdftitle=…}` line.
fn body(tex: &str) -> String {
    let lines: Vec<&str> = tex
        .lines()
        .filter(|l| !l.starts_with("\\hypersetup{pdftitle="))
        .collect();
    assert!(lines.len() < tex.lines().count(), "no pdftitle");
    lines.join("\n")
}

/// What a `?` standing for a letter would look like: a `?` next to math, or in it.
fn question_marks(s: &str) -> Vec<String> {
    s.match_indices('?')
        .map(|(i, _)| {
            let from = s[..i].char_indices().rev().nth(20).map_or(0, |(k, _)| k);
            let to = s[i..]
                .char_indices()
                .nth(20)
                .map_or(s.len(), |(k, _)| i + k);
            s[from..to].to_string()
        })
        .collect()
}

#[test]
fn the_latex_handout_sets_every_letter_as_its_command() {
    for edition in [Edition::Student, Edition::Instructor] {
        let tex = proof_handout(Format::Tex, edition);
        assert!(
            question_marks(&tex).is_empty(),
            "{:?}",
            question_marks(&tex)
        );
        assert!(!tex.contains("[U+"), "a letter as a code point");
        for c in greek() {
            let m = tex_of(c);
            // No letter is left raw for pdflatex (which has no glyph for it in text), except in
            // the title of the PDF's metadata, which hyperref reads as UTF-8.
            assert!(!body(&tex).contains(c), "{c} raw in the .tex");
            // In the declarations and the claims, as math.
            assert!(tex.contains(&format!("${m}$")), "{c}: ${m}$");
            // In the prose and the justifications, in `\ensuremath`.
            assert!(
                tex.contains(&format!("\\ensuremath{{{m}}}")),
                "{c}: \\ensuremath{{{m}}}"
            );
        }
        assert!(tex.contains("\\hypersetup{pdftitle={The letters ϑ, τ and Γ}}"));
        assert!(tex.contains("\\title{The letters \\ensuremath{\\vartheta}, \\ensuremath{\\tau} and \\ensuremath{\\Gamma}}"));
        assert!(tex.contains("the Pythagorean identity for \\ensuremath{\\varsigma}"));
        // Subscripts, and a Greek subscript.
        assert!(tex.contains("\\vartheta_{x}"), "ϑ_x");
        assert!(tex.contains("\\theta_{1}"), "θ_1");
        assert!(tex.contains("\\Gamma_{2}"), "Γ_2");
        assert!(tex.contains("\\varkappa_{\\vartheta}"), "ϰ_ϑ");
        assert!(tex.contains("\\sin^{2} \\vartheta"), "sin²ϑ");
    }
}

#[test]
fn the_markdown_handout_sets_every_letter_in_math_and_keeps_it_in_prose() {
    let md = proof_handout(Format::Md, Edition::Student);
    assert!(question_marks(&md).is_empty(), "{:?}", question_marks(&md));
    for c in greek() {
        let m = tex_of(c);
        assert!(md.contains(&format!("${m}$")), "{c}: ${m}$");
        // The prose line and the justification have the letter itself.
        assert!(
            md.contains(&format!("the Pythagorean identity for {c}")) || c.is_uppercase(),
            "{c} in a justification"
        );
    }
    let prose: String = greek().iter().map(|c| format!("{c} ")).collect();
    assert!(md.contains(prose.trim_end()), "the prose as written");
    assert!(
        md.starts_with("# The letters ϑ, τ and Γ\n"),
        "{}",
        &md[..60]
    );
    assert!(md.contains("$\\varkappa_{\\vartheta}$") || md.contains("\\varkappa_{\\vartheta}"));
}

#[test]
fn the_html_handout_has_every_letter_itself() {
    let html = proof_handout(Format::Html, Edition::Student);
    assert!(question_marks(&html).iter().all(|q| !q.contains("<mi>")));
    for c in greek() {
        assert!(html.contains(&format!("<mi>{c}</mi>")), "<mi>{c}</mi>");
    }
}

#[test]
fn literate_prose_math_sets_every_letter_in_latex_and_markdown() {
    let d = common::scratch("letters-literate");
    let tex = literate_handout(&d, Format::Tex);
    let md = literate_handout(&d, Format::Md);
    for out in [&tex, &md] {
        assert!(question_marks(out).is_empty(), "{:?}", question_marks(out));
        let all: Vec<&str> = greek().into_iter().map(tex_of).collect();
        assert!(
            out.contains(&all.join(" + ")),
            "every letter in one formula"
        );
        assert!(out.contains("\\vartheta + \\varsigma + \\Gamma"));
    }
    assert!(
        !greek().iter().any(|c| body(&tex).contains(*c)),
        "raw letters in the .tex"
    );
}

/// Runs `pdflatex` on `tex` in `dir`, and returns the PDF's text from `pdftotext`.
fn pdf_text(pdflatex: &Path, pdftotext: &Path, dir: &Path, name: &str, tex: &str) -> String {
    let file = dir.join(format!("{name}.tex"));
    std::fs::write(&file, tex).unwrap_or_else(|e| panic!("{e}"));
    let out = Command::new(pdflatex)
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
    // A character pdflatex has no glyph for is dropped with a warning, not an error.
    assert!(
        !log.contains("Missing character"),
        "pdflatex dropped a character:\n{log}"
    );
    let pdf = dir.join(format!("{name}.pdf"));
    let out = Command::new(pdftotext)
        .args(["-enc", "UTF-8"])
        .arg(&pdf)
        .arg("-")
        .output()
        .unwrap_or_else(|e| panic!("cannot run pdftotext: {e}"));
    assert!(
        out.status.success(),
        "pdftotext failed on {}",
        pdf.display()
    );
    String::from_utf8(out.stdout).unwrap_or_else(|e| panic!("pdftotext: {e}"))
}

#[test]
fn the_pdf_has_every_letter_in_its_text() {
    let Some(pdflatex) = common::require(
        &["pdflatex"],
        "texlive-latex-base texlive-latex-recommended texlive-fonts-recommended texlive-pictures",
    ) else {
        return;
    };
    let Some(pdftotext) = common::require(&["pdftotext"], "poppler-utils") else {
        return;
    };
    let d = common::scratch("letters-pdf");
    let mut texts = vec![
        pdf_text(
            &pdflatex,
            &pdftotext,
            &d,
            "letters-instructor",
            &proof_handout(Format::Tex, Edition::Instructor),
        ),
        pdf_text(
            &pdflatex,
            &pdftotext,
            &d,
            "letters-student",
            &proof_handout(Format::Tex, Edition::Student),
        ),
    ];
    let literate = literate_handout(&d, Format::Tex);
    texts.push(pdf_text(&pdflatex, &pdftotext, &d, "literate", &literate));
    let student = &texts[1];
    for text in &texts {
        assert!(!text.contains('?'), "{:?}", question_marks(text));
        // The micro sign and the increment that a glyph name `mu`, `Delta` would give.
        assert!(!text.contains('µ') && !text.contains('∆'), "{text}");
    }
    // Each Greek letter is in the text as itself, in the declaration, the prose, the claim and
    // its justification, except those LaTeX sets as Latin letters (`Α` is the glyph of `A`),
    // which are there as the Latin letter.
    for c in greek() {
        match latin_look_alike(c) {
            None => {
                let n = student.matches(c).count();
                let least = if c.is_uppercase() { 3 } else { 4 };
                assert!(
                    n >= least,
                    "{c} appears {n} times in the PDF's text:\n{student}"
                );
                assert!(texts[2].contains(c), "{c} in the literate PDF");
            }
            Some(l) => assert!(student.contains(l), "{c} as {l}"),
        }
    }
    assert!(student.contains("The letters ϑ, τ and Γ"), "{student}");
    // The title in the PDF's metadata.
    let Some(pdfinfo) = common::require(&["pdfinfo"], "poppler-utils") else {
        return;
    };
    // (A literate document's title has `$ϑ$` and `$\\tau$`.)
    for (pdf, title) in [
        ("letters-student.pdf", "The letters ϑ, τ and Γ"),
        ("literate.pdf", "Letters: ϑ and τ"),
    ] {
        let out = Command::new(&pdfinfo)
            .arg(d.join(pdf))
            .output()
            .unwrap_or_else(|e| panic!("cannot run pdfinfo: {e}"));
        let info = String::from_utf8_lossy(&out.stdout);
        assert!(
            info.lines()
                .any(|l| l.starts_with("Title:") && l.ends_with(title)),
            "{pdf}: {info}"
        );
    }
    // A justification is set to the right of its row, wrapped in its column.
    let words = student.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        words.contains("the Pythagorean identity for ϰ"),
        "{student}"
    );
}

#[test]
fn the_reference_lists_every_greek_letter_with_its_latex_form() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/reference.md");
    let doc = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{e}"));
    for c in greek() {
        let entry = format!("`{c}` `{}`", tex_of(c));
        assert!(doc.contains(&entry), "docs/reference.md has no {entry}");
    }
}

#[test]
fn every_letter_as_a_name_a_subscript_and_a_prime_in_latex() {
    use quatlab::doc::formula::parse_node;
    use quatlab::render::math::latex;
    let tex = |s: &str| latex(&parse_node(s).unwrap_or_else(|| panic!("{s} does not parse")));
    for c in accepted_letters() {
        // The quaternion units are bold, not names.
        if "ijk".contains(c) {
            continue;
        }
        let m = tex_of(c);
        assert_eq!(tex(&c.to_string()), m, "{c}");
        assert_eq!(tex(&format!("{c}_1")), format!("{m}_{{1}}"), "{c}_1");
        assert_eq!(tex(&format!("{c}₂")), format!("{m}_{{2}}"), "{c}₂");
        assert_eq!(
            tex(&format!("ϑ_{c}")),
            format!("\\vartheta_{{{m}}}"),
            "ϑ_{c}"
        );
        // (A space before the prime is nothing in math mode.)
        let primed = tex(&format!("{c}'"));
        assert!(
            primed == format!("{m}'") || primed == format!("{m} '"),
            "{c}': {primed}"
        );
    }
}
