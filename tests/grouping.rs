//! Handouts typeset every expression as the author grouped it: the parentheses written in the
//! source are kept in HTML (MathML), LaTeX and Markdown, even where the algebra makes them
//! redundant, and none are added where the author wrote none.

use quatlab::check::{check_source, exit_code};
use quatlab::handout::{render, Edition, Format, Handout, Options};

const PROOF: &str = "\
title: Grouping
quaternion p, q, r, v, q_1, q_2
scalar a, b
claim (p q) r = p (q r)
claim (q_2 q_1) v (q_2 q_1)* = q_2 (q_1 v q_1*) q_2*
claim (-q) v (-q)* = q v q*
claim (p q) r = (r q) p erratum \"products do not commute\"
let m = (p q) r
claim m = p q r
assume (a b) ≠ 0
claim (a b)/(a b) = 1
claim (a + b) + a
  with a = (2 b)
  = 5 b
";

fn handout(format: Format, edition: Edition) -> String {
    let f = check_source("grouping.proof", PROOF);
    assert_eq!(exit_code(std::slice::from_ref(&f)), 0, "{f:#?}");
    let o = Options {
        edition,
        ..Options::default()
    };
    render(&Handout::new(vec![f], &o), format)
}

/// What a reader sees of each `<math>` element: its text without tags, invisible operators
/// and spaces.
fn maths(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for chunk in html.split("<math").skip(1) {
        let body = chunk.split("</math>").next().unwrap_or("");
        let mut seen = String::new();
        let mut in_tag = true; // the rest of the opening tag
        for c in body.chars() {
            match c {
                '<' => in_tag = true,
                '>' => in_tag = false,
                c if !in_tag && !c.is_whitespace() => seen.push(c),
                _ => {}
            }
        }
        out.push(seen.replace("&#x2062;", "").replace("&#x2061;", ""));
    }
    out
}

#[test]
fn mathml_keeps_the_authors_parentheses() {
    for edition in [Edition::Student, Edition::Instructor] {
        let html = handout(Format::Html, edition);
        let m = maths(&html);
        for want in [
            // The claims' first lines and their steps.
            "(pq)r",
            "=p(qr)",
            "(q2q1)v(q2q1)∗",
            "=q2(q1vq1∗)q2∗",
            "(−q)v(−q)∗",
            "=qvq∗",
            // The erratum, as written, in the list of errata and in its claim.
            "=(rq)p",
            // A `let`, an assumption and a `with` line.
            "m=(pq)r",
            "=pqr",
            "(ab)≠0",
            "(a+b)+a",
            "a=(2b)",
            "=5b",
        ] {
            assert!(m.iter().any(|x| x == want), "no `{want}` in {m:?}");
        }
        // No parentheses where the author wrote none, and a fraction's parts are grouped by
        // its bar.
        for unwanted in ["(p(qr))", "(pq)r)", "(pqr)", "(qvq∗)", "(ab)(ab)"] {
            assert!(
                !m.iter().any(|x| x.contains(unwanted)),
                "`{unwanted}` in {m:?}"
            );
        }
        // The group is one fenced row of its own.
        assert!(
            html.contains("<math displaystyle=\"true\"><mrow><mrow><mo fence=\"true\" stretchy=\"false\">(</mo><mrow><mi>p</mi><mo>&#x2062;</mo><mi>q</mi></mrow><mo fence=\"true\" stretchy=\"false\">)</mo></mrow><mo>&#x2062;</mo><mi>r</mi></mrow></math>"),
            "{html}"
        );
        assert!(
            html.contains("<math displaystyle=\"true\"><mrow><mo>=</mo><mrow><mi>p</mi><mo>&#x2062;</mo><mrow><mo fence=\"true\" stretchy=\"false\">(</mo><mrow><mi>q</mi><mo>&#x2062;</mo><mi>r</mi></mrow>"),
            "{html}"
        );
    }
}

/// The LaTeX of the groupings, as both the LaTeX and the Markdown handouts write it.
const LATEX: [&str; 10] = [
    "\\left(p q\\right) r &",
    "= p \\left(q r\\right)",
    "\\left(q_{2}\\,q_{1}\\right) v {\\left(q_{2}\\,q_{1}\\right)}^{*} &",
    "= q_{2} \\left(q_{1}\\,v q_{1}^{*}\\right) q_{2}^{*}",
    "\\left( - q\\right) v {\\left( - q\\right)}^{*} &",
    "= q v {q}^{*}",
    "= \\left(r q\\right) p",
    "m = \\left(p q\\right) r$",
    "\\left(a b\\right) \\neq 0$",
    "a = \\left(2 b\\right)$",
];

#[test]
fn latex_and_markdown_keep_the_authors_parentheses() {
    for format in [Format::Tex, Format::Md] {
        for edition in [Edition::Student, Edition::Instructor] {
            let out = handout(format, edition);
            for want in LATEX {
                assert!(out.contains(want), "no `{want}` in\n{out}");
            }
            assert!(out.contains("\\frac{a b}{a b}"), "{out}");
            for unwanted in [
                "\\left(p \\left(q",
                "\\left(p q r",
                "\\left(q v",
                "\\left(\\left(",
                "\\frac{\\left(",
            ] {
                assert!(!out.contains(unwanted), "`{unwanted}` in\n{out}");
            }
        }
    }
}

/// The JSON report's sides are the source text: the author's parentheses are there already.
#[test]
fn the_json_sides_are_the_source_text() {
    let f = check_source("grouping.proof", PROOF);
    let sides: Vec<(&str, &str)> = f
        .steps()
        .map(|s| (s.lhs.as_str(), s.rhs.as_str()))
        .collect();
    assert!(sides.contains(&("(p q) r", "p (q r)")), "{sides:?}");
    assert!(sides.contains(&("(-q) v (-q)*", "q v q*")), "{sides:?}");
    let json = serde_json::to_string(&f).unwrap_or_default();
    assert!(json.contains("\"lhs\":\"(p q) r\""), "{json}");
    assert!(!json.contains("lhs_expr"), "{json}");
}
