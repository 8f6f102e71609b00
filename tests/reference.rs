//! The language reference, `docs/reference.md`: it checks as a literate proof document with
//! exit status 0, its examples use and its text names every builtin function and every
//! statement keyword, and `quatlab reference` prints it.

use quatlab::check::{exit_code, FileTrace, Summary, Verdict};
use quatlab::driver::check_path;
use quatlab::lang::ast::{ChainItem, DeclKind, Expr, ExprKind, Func, MetaKey, StmtKind};
use quatlab::lang::{lex, Assume, Keyword, TokenKind};
use quatlab::literate::Document;
use std::path::PathBuf;
use std::process::Command;

fn reference_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/reference.md")
}

fn reference_text() -> String {
    let path = reference_path();
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

fn trace() -> FileTrace {
    check_path(&reference_path())
}

/// The text of the part of the document under the `## HEADING`, up to the next `## `.
fn chapter<'a>(doc: &'a str, heading: &str) -> &'a str {
    let start = doc
        .find(&format!("\n## {heading}\n"))
        .unwrap_or_else(|| panic!("the reference has no chapter `## {heading}`"));
    let rest = &doc[start + 1..];
    let end = rest[3..].find("\n## ").map_or(rest.len(), |i| i + 3);
    &rest[..end]
}

#[test]
fn the_reference_checks_with_exit_status_zero() {
    let t = trace();
    let report = quatlab::render::text_file(&t);
    assert!(t.unreadable.is_none(), "{report}");
    assert!(t.syntax_errors.is_empty(), "{report}");
    assert_eq!(exit_code(std::slice::from_ref(&t)), 0, "{report}");
    for s in t.steps() {
        assert!(
            matches!(s.verdict, Verdict::Verified | Verdict::Erratum),
            "line {}: {:?}: {}",
            s.line,
            s.verdict,
            s.message
        );
    }
    assert_eq!(t.title.as_deref(), Some("The quatlab proof language"));
}

#[test]
fn the_reference_has_many_examples_and_steps() {
    let doc = Document::parse(&reference_text());
    assert!(
        doc.proof_blocks >= 30,
        "only {} quatlab blocks",
        doc.proof_blocks
    );
    let t = trace();
    let s = Summary::of(std::slice::from_ref(&t));
    assert!(s.verified >= 160, "only {} verified steps", s.verified);
    assert!(s.erratum >= 15, "only {} confirmed errata", s.erratum);
    assert!(t.steps().count() >= 175, "only {} steps", t.steps().count());
    assert!(
        t.items
            .iter()
            .any(|i| matches!(i, quatlab::check::Item::Show(_))),
        "no show statement"
    );
}

/// Collects every builtin function called in `e`.
fn calls(e: &Expr, out: &mut Vec<Func>) {
    if let ExprKind::Call { func, .. } = &e.kind {
        out.push(*func);
    }
    quatlab::lang::eval::for_each_child(e, &mut |c| calls(c, out));
}

#[test]
fn every_builtin_function_is_documented_and_used() {
    let text = reference_text();
    let builtins = chapter(&text, "Builtin functions");
    let doc = Document::parse(&text);
    let (file, diags) = quatlab::lang::parse(&doc.proof);
    assert!(diags.is_empty(), "{diags:?}");
    let mut used = Vec::new();
    for st in &file.stmts {
        match &st.kind {
            StmtKind::Let(l) => calls(&l.value, &mut used),
            StmtKind::Show(e) => calls(e, &mut used),
            StmtKind::Assume(Assume::Subst(s)) => calls(&s.value, &mut used),
            StmtKind::Assume(Assume::NonZero { expr }) => calls(expr, &mut used),
            StmtKind::Claim(c) => {
                calls(&c.first, &mut used);
                for item in &c.items {
                    match item {
                        ChainItem::Step(s) => calls(&s.expr, &mut used),
                        ChainItem::With(w) => {
                            w.substs.iter().for_each(|s| calls(&s.value, &mut used))
                        }
                        ChainItem::Invalid { .. } => {}
                    }
                }
            }
            _ => {}
        }
    }
    // The builtins are the spec's: `Func::ALL` is declared with the enum, and each name is
    // the one its `BuiltinSpec` gives (the name the parser reads).
    for f in Func::ALL {
        let name = f.spec().name;
        assert_eq!(
            Func::from_name(name),
            Some(f),
            "`{name}` does not parse back"
        );
        assert!(
            builtins.contains(&format!("`{name}(")),
            "the table of builtin functions does not document `{name}`"
        );
        assert!(
            used.contains(&f),
            "no quatlab block of the reference uses `{name}`"
        );
    }
}

#[test]
fn every_statement_keyword_is_documented() {
    let text = reference_text();
    let statements = chapter(&text, "Statements");
    let keywords = [
        "let", "assume", "claim", "show", "with", "by", "erratum", "mistake",
    ];
    let declarations = ["scalar", "vector", "quaternion", "angle", "matrix"];
    let metadata = [MetaKey::Title, MetaKey::Source, MetaKey::Section];
    // The lists are the language's own: each word lexes as a keyword or is a declaration.
    for k in keywords {
        let toks = lex(k);
        assert!(
            matches!(toks.first().map(|t| &t.kind), Some(TokenKind::Keyword(kw)) if kw.as_str() == k),
            "`{k}` is not a keyword"
        );
    }
    assert_eq!(Keyword::Erratum.as_str(), "erratum");
    assert_eq!(Keyword::Mistake.as_str(), "mistake");
    for d in declarations {
        assert!(
            DeclKind::from_keyword(d).is_some(),
            "`{d}` declares nothing"
        );
    }
    // `figure` starts a statement at the beginning of a line.
    let (parsed, diags) =
        quatlab::lang::parse("figure rotation(axis_angle([0, 0, 1], 90°), [1, 0, 0])\n");
    assert!(diags.is_empty(), "{diags:?}");
    assert!(matches!(
        parsed.stmts.first().map(|s| &s.kind),
        Some(StmtKind::Figure(_))
    ));
    let words = keywords
        .iter()
        .map(|k| k.to_string())
        .chain(declarations.iter().map(|d| d.to_string()))
        .chain(std::iter::once("figure".to_string()))
        .chain(metadata.iter().map(|m| format!("{}:", m.as_str())));
    for w in words {
        assert!(
            [" ", "`", "\""]
                .iter()
                .any(|after| statements.contains(&format!("`{w}{after}"))),
            "the chapter on statements does not document `{w}`"
        );
    }
}

#[test]
fn every_kind_of_figure_is_documented_and_used() {
    let text = reference_text();
    let figures = chapter(&text, "Figures");
    let t = trace();
    for k in quatlab::lang::FigureKind::ALL {
        assert!(
            figures.contains(&format!("`figure {}(", k.name())),
            "the chapter on figures does not document `{}`",
            k.name()
        );
        assert!(
            t.items
                .iter()
                .any(|i| matches!(i, quatlab::check::Item::Figure(f) if f.kind == k.name())),
            "no quatlab block of the reference draws a `{}` figure",
            k.name()
        );
    }
}

#[test]
fn quatlab_reference_prints_the_reference() {
    let out = Command::new(env!("CARGO_BIN_EXE_quatlab"))
        .arg("reference")
        .output()
        .expect("the binary runs");
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stderr.is_empty());
    assert_eq!(String::from_utf8_lossy(&out.stdout), reference_text());
}

#[test]
fn every_branch_keyword_is_documented() {
    let text = reference_text();
    let branches = chapter(&text, "Branches and piecewise functions");
    for k in ["if", "then", "else", "and", "or", "not"] {
        let toks = lex(k);
        assert!(
            matches!(toks.first().map(|t| &t.kind), Some(TokenKind::Keyword(kw)) if kw.as_str() == k),
            "`{k}` is not a keyword"
        );
        assert!(
            branches.contains(&format!("`{k}`")),
            "the chapter on branches does not document `{k}`"
        );
    }
}
