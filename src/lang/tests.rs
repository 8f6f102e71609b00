//! Tests of the lexer, parser, printer and diagnostics.

use super::*;
use num_rational::BigRational;
use proptest::prelude::*;

/// Parses one expression that must have no diagnostics.
fn expr(src: &str) -> Expr {
    let (e, diags) = parse_expr(src);
    assert!(diags.is_empty(), "{src}: unexpected diagnostics {diags:?}");
    match e {
        Some(e) => e,
        None => unreachable!("no diagnostics but no expression for {src}"),
    }
}

/// The S-expression of a parsed expression.
fn sx(src: &str) -> String {
    expr(src).to_string()
}

/// The source form of a parsed expression; it must parse back to the same tree.
fn src(src: &str) -> String {
    let e = expr(src);
    let printed = to_source(&e);
    assert_eq!(
        expr(&printed).to_string(),
        e.to_string(),
        "{src} printed as {printed} does not round-trip"
    );
    printed
}

/// Every diagnostic of a file, rendered.
fn errors(text: &str) -> String {
    let (_, diags) = parse(text);
    diags
        .iter()
        .map(|d| render_diagnostic("t.proof", text, d))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The statements of a file that must parse without diagnostics.
fn stmts(text: &str) -> Vec<Stmt> {
    let (file, diags) = parse(text);
    assert!(
        diags.is_empty(),
        "unexpected diagnostics:\n{}",
        diags
            .iter()
            .map(|d| render_diagnostic("t.proof", text, d))
            .collect::<Vec<_>>()
            .join("\n")
    );
    file.stmts
}

const EXAMPLE: &str = r#"title: q p q* rotates p about u by θ
source: Lecture 10, "3D rotation through complex numbers — Proof"

quaternion p, q            # declarations
vector u
angle θ
assume p_w = 0             # assumptions hold for every statement after them
assume |u| = 1

claim q p q*
  = (q_v × p_v + q_w p_v, -q_v · p_v) q*            by "p_w = 0, Eq. 1"
  = (q_v × p_v + q_w p_v, -q_v · p_v)(-q_v, q_w)    by "definition of the conjugate"
  with q_v = sin(θ/2) u, q_w = cos(θ/2)
  = ((1 - cos θ)(u · p_v) u + cos θ p_v + sin θ (u × p_v), 0)
"#;

#[test]
fn format_example_parses_without_diagnostics() {
    let s = stmts(EXAMPLE);
    assert_eq!(s.len(), 8);
    let lines: Vec<usize> = s.iter().map(|s| s.line).collect();
    assert_eq!(lines, [1, 2, 4, 5, 6, 7, 8, 10]);
    let StmtKind::Meta(m) = &s[0].kind else {
        unreachable!()
    };
    assert_eq!(m.key, MetaKey::Title);
    assert_eq!(m.text, "q p q* rotates p about u by θ");
    let StmtKind::Meta(m) = &s[1].kind else {
        unreachable!()
    };
    assert_eq!(
        m.text,
        "Lecture 10, \"3D rotation through complex numbers — Proof\""
    );
    let StmtKind::Decl(d) = &s[2].kind else {
        unreachable!()
    };
    assert_eq!(d.kind, DeclKind::Quaternion);
    let names: Vec<&str> = d.names.iter().map(|n| n.name.as_str()).collect();
    assert_eq!(names, ["p", "q"]);
    let StmtKind::Assume(Assume::Subst(sub)) = &s[5].kind else {
        unreachable!()
    };
    assert_eq!(sub.target.name, "p_w");
    let StmtKind::Assume(Assume::Unit { arg }) = &s[6].kind else {
        unreachable!()
    };
    assert_eq!(arg.to_string(), "u");
    let StmtKind::Claim(c) = &s[7].kind else {
        unreachable!()
    };
    assert_eq!(to_source(&c.first), "q p q*");
    assert_eq!(c.items.len(), 4);
    let ChainItem::Step(st) = &c.items[0] else {
        unreachable!()
    };
    assert_eq!(st.line, 11);
    assert_eq!(st.rel, Rel::Eq);
    assert_eq!(
        st.by.as_ref().map(|n| n.text.as_str()),
        Some("p_w = 0, Eq. 1")
    );
    assert_eq!(to_source(&st.expr), "(q_v × p_v + q_w p_v, -q_v · p_v) q*");
    let ChainItem::Step(st) = &c.items[1] else {
        unreachable!()
    };
    assert_eq!(
        to_source(&st.expr),
        "(q_v × p_v + q_w p_v, -q_v · p_v) (-q_v, q_w)"
    );
    let ChainItem::With(w) = &c.items[2] else {
        unreachable!()
    };
    assert_eq!(w.line, 13);
    let substs: Vec<String> = w
        .substs
        .iter()
        .map(|s| format!("{} = {}", s.target.name, to_source(&s.value)))
        .collect();
    assert_eq!(substs, ["q_v = sin(θ/2) u", "q_w = cos(θ/2)"]);
    let ChainItem::Step(st) = &c.items[3] else {
        unreachable!()
    };
    assert_eq!(st.line, 14);
    assert_eq!(st.by, None);
    assert_eq!(
        to_source(&st.expr),
        "((1 - cos θ) (u · p_v) u + cos θ p_v + sin θ (u × p_v), 0)"
    );
    // The claim's span runs from `claim` to the end of its last step.
    let span = s[7].span;
    assert!(EXAMPLE[span.start..span.end].starts_with("claim q p q*"));
    assert!(EXAMPLE[span.start..span.end].ends_with("(u × p_v), 0)"));
}

#[test]
fn precedence() {
    let cases = [
        ("a × b · c", "(· (× a b) c)"),
        ("cos θ p_v", "(* (cos θ) p_v)"),
        ("sin θ/2", "(/ (sin θ) 2)"),
        ("sin(θ/2)", "(sin (/ θ 2))"),
        ("-q_v · p_v", "(neg (· q_v p_v))"),
        (
            "2 sin²(θ/2)(u · p_v) u",
            "(* (* (* 2 (^ (sin (/ θ 2)) 2)) (· u p_v)) u)",
        ),
        (
            "(q_v × p_v + q_w p_v, -q_v · p_v)(-q_v, q_w)",
            "(* (quat (+ (× q_v p_v) (* q_w p_v)) (neg (· q_v p_v))) (quat (neg q_v) q_w))",
        ),
        (
            "R_x(45°) R_y(60°) R_z(-45°)",
            "(* (* (R_x (° 45)) (R_y (° 60))) (R_z (neg (° 45))))",
        ),
        ("[[1, 0], [0, 1]]", "[[1 0] [0 1]]"),
        ("M[2, 1] - M[1, 2]", "(- (index M 2 1) (index M 1 2))"),
        ("(p q)*", "(star (* p q))"),
        ("q* p*", "(* (star q) (star p))"),
        ("q**", "(star (star q))"),
        ("q** p", "(* (star (star q)) p)"),
        ("a b / c d", "(* (/ (* a b) c) d)"),
        ("a - b + c", "(+ (- a b) c)"),
        ("-x²", "(neg (^ x 2))"),
        // `^` groups from the right, and an exponent tower folds to its integer value.
        ("2^3^2", "(^ 2 9)"),
        ("(2^3)^2", "(^ (^ 2 3) 2)"),
        ("x^2^3", "(^ x 8)"),
        ("x^3²", "(^ x 9)"),
        ("x²^3", "(^ x 8)"),
        ("x^2^0", "(^ x 1)"),
        ("x^(2)^3", "(^ x 8)"),
        ("x^(2^3)", "(^ x 8)"),
        ("-2^2", "(neg (^ 2 2))"),
        ("x^-1^2", "(^ x -1)"),
        ("x^(-1)^2", "(^ x 1)"),
        ("x^-1^-1", "(^ x -1)"),
        ("x^-(-1)^3", "(^ x 1)"),
        ("M^T^2", "(^ (^T M) 2)"),
        ("M^2^T", "(^T (^ M 2))"),
        ("sin^2^1 θ", "(^ (sin θ) 2)"),
        ("x^-1", "(^ x -1)"),
        ("x^(-2)", "(^ x -2)"),
        ("x⁻¹", "(^ x -1)"),
        ("q*²", "(^ (star q) 2)"),
        ("M^T", "(^T M)"),
        ("Mᵀ N", "(* (^T M) N)"),
        ("sin^2 θ", "(^ (sin θ) 2)"),
        ("sin 45°", "(sin (° 45))"),
        ("sin 45deg", "(sin (° 45))"),
        ("sin θ²", "(sin (^ θ 2))"),
        ("sin -θ", "(sin (neg θ))"),
        ("√2/2", "(/ (sqrt 2) 2)"),
        ("√(x + 1)", "(sqrt (+ x 1))"),
        ("sqrt(x)", "(sqrt x)"),
        ("sin cos θ", "(sin (cos θ))"),
        ("0.25", "1/4"),
        ("22.5°", "(° 45/2)"),
        ("2π", "(* 2 π)"),
        ("pi/8", "(/ π 8)"),
        (
            "(x + y i)(cos θ + sin θ i)",
            "(* (+ x (* y i)) (+ (cos θ) (* (sin θ) i)))",
        ),
        ("2 q_w (q_v × p_v)", "(* (* 2 q_w) (× q_v p_v))"),
        ("u dot v", "(· u v)"),
        ("u cross v", "(× u v)"),
        ("dot(u, v)", "(dot u v)"),
        ("dot (u, v)", "(dot u v)"),
        ("2 dot(u, v)", "(* 2 (dot u v))"),
        ("u dot (v + w)", "(· u (+ v w))"),
        ("a × -b", "(× a (neg b))"),
        ("theta_1 + θ_1 + θ₁", "(+ (+ θ_1 θ_1) θ_1)"),
        ("alpha beta gamma psi phi", "(* (* (* (* α β) γ) ψ) φ)"),
        ("p'", "p'"),
        ("lerp(p0, p1, t)", "(lerp p0 p1 t)"),
        ("quat_from_matrix_robust(M)", "(quat_from_matrix_robust M)"),
        ("[a, b, c]", "[a b c]"),
        ("(x, y, z, w)", "(quat x y z w)"),
        ("v[1]", "(index v 1)"),
        ("M [1, 2]", "(* M [1 2])"),
        ("x − y", "(- x y)"),
        ("|p q|²", "(^ (| (* p q)) 2)"),
        ("|p|² |q|²", "(* (^ (| p) 2) (^ (| q) 2))"),
        ("|a||b|", "(* (| a) (| b))"),
        ("|a - |b||", "(| (- a (| b)))"),
        ("‖q‖", "(‖ q)"),
        ("||q||", "(‖ q)"),
        ("‖q_v‖²", "(^ (‖ q_v) 2)"),
        ("| |q| |", "(| (| q))"),
        ("‖a‖ ‖b‖", "(* (‖ a) (‖ b))"),
        ("|(a |b|)|", "(| (* a (| b)))"),
        ("i j k", "(* (* i j) k)"),
        ("trace(M)/4", "(/ (trace M) 4)"),
        ("(p q)* = q* p*", ""),
    ];
    for (input, want) in cases {
        if want.is_empty() {
            continue;
        }
        assert_eq!(sx(input), want, "{input}");
    }
}

#[test]
fn one_line_claims_and_relations() {
    let s = stmts("quaternion p, q\nclaim (p q)* = q* p*\nclaim q ~ -q by \"double cover\"\nclaim p q != q p erratum \"not commutative\"\n");
    let StmtKind::Claim(c) = &s[1].kind else {
        unreachable!()
    };
    assert_eq!(c.first.to_string(), "(star (* p q))");
    let ChainItem::Step(st) = &c.items[0] else {
        unreachable!()
    };
    assert_eq!(
        (st.rel, st.expr.to_string()),
        (Rel::Eq, "(* (star q) (star p))".into())
    );
    let StmtKind::Claim(c) = &s[2].kind else {
        unreachable!()
    };
    let ChainItem::Step(st) = &c.items[0] else {
        unreachable!()
    };
    assert_eq!(st.rel, Rel::Sim);
    assert_eq!(
        st.by.as_ref().map(|n| n.text.as_str()),
        Some("double cover")
    );
    let StmtKind::Claim(c) = &s[3].kind else {
        unreachable!()
    };
    let ChainItem::Step(st) = &c.items[0] else {
        unreachable!()
    };
    assert_eq!(st.rel, Rel::Ne);
    assert_eq!(
        st.erratum.as_ref().map(|n| n.text.as_str()),
        Some("not commutative")
    );
}

#[test]
fn one_line_claim_continues_as_a_chain() {
    let s = stmts(
        "claim a = b by \"x\"\n\n  # a comment between steps\n  = c erratum \"slide\" by \"y\"\n  ≠ d\n",
    );
    assert_eq!(s.len(), 1);
    let StmtKind::Claim(c) = &s[0].kind else {
        unreachable!()
    };
    assert_eq!(c.items.len(), 3);
    let ChainItem::Step(st) = &c.items[1] else {
        unreachable!()
    };
    assert_eq!(st.line, 4);
    assert_eq!(st.by.as_ref().map(|n| n.text.as_str()), Some("y"));
    assert_eq!(st.erratum.as_ref().map(|n| n.text.as_str()), Some("slide"));
}

#[test]
fn statements() {
    let s = stmts(
        "section: Euler transforms # a heading\nscalar a, b\nangle theta, φ\nmatrix M\nlet r = axis_angle(u, θ)\nassume ‖q‖ = 1\nassume q_w ≠ 0\nassume a != b\nassume |u|² = 1\nshow R_x(45°) R_y(60°) R_z(-45°)\ntitle: \"quoted\"\n",
    );
    let kinds: Vec<String> = s
        .iter()
        .map(|s| match &s.kind {
            StmtKind::Meta(m) => format!("{}: {}", m.key.as_str(), m.text),
            StmtKind::Decl(d) => format!(
                "{} {}",
                d.kind.keyword(),
                d.names
                    .iter()
                    .map(|n| n.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            StmtKind::Let(l) => format!("let {} = {}", l.name.name, l.value),
            StmtKind::Assume(Assume::Subst(s)) => format!("subst {} {}", s.target.name, s.value),
            StmtKind::Assume(Assume::Unit { arg }) => format!("unit {arg}"),
            StmtKind::Assume(Assume::NonZero { expr }) => format!("nonzero {expr}"),
            StmtKind::Assume(Assume::Order { expr, strict }) => {
                format!("order {expr} {}", if *strict { ">" } else { "≥" })
            }
            StmtKind::Assume(Assume::Range { angle, lo, hi }) => format!(
                "range {} {} {} {} {}",
                lo.value,
                if lo.strict { "<" } else { "≤" },
                angle.name,
                if hi.strict { "<" } else { "≤" },
                hi.value
            ),
            StmtKind::Claim(_) => "claim".to_string(),
            StmtKind::Show(e) => format!("show {e}"),
            StmtKind::Figure(f) => format!("figure {}", f.kind.name()),
        })
        .collect();
    assert_eq!(
        kinds,
        [
            "section: Euler transforms",
            "scalar a, b",
            "angle θ, φ",
            "matrix M",
            "let r = (axis_angle u θ)",
            "unit q",
            "nonzero q_w",
            "nonzero (- a b)",
            "unit u",
            "show (* (* (R_x (° 45)) (R_y (° 60))) (R_z (neg (° 45))))",
            "title: quoted",
        ]
    );
}

#[test]
fn spans_and_lines() {
    let text = "vector u\n\nclaim |u × u| = 0\n";
    let s = stmts(text);
    let StmtKind::Claim(c) = &s[1].kind else {
        unreachable!()
    };
    assert_eq!(s[1].line, 3);
    assert_eq!(&text[c.first.span.start..c.first.span.end], "|u × u|");
    let ExprKind::Norm { arg, .. } = &c.first.kind else {
        unreachable!()
    };
    assert_eq!(&text[arg.span.start..arg.span.end], "u × u");
    let ChainItem::Step(st) = &c.items[0] else {
        unreachable!()
    };
    assert_eq!(&text[st.rel_span.start..st.rel_span.end], "=");
    assert_eq!(&text[st.span.start..st.span.end], "= 0");
    // A grouped expression's span includes its parentheses.
    let e = expr("2 (a + b)");
    let ExprKind::Binary { rhs, .. } = &e.kind else {
        unreachable!()
    };
    assert_eq!(rhs.span, Span::new(2, 9));
}

#[test]
fn numbers_are_exact() {
    let ExprKind::Number(n) = expr("0.1").kind else {
        unreachable!()
    };
    assert_eq!(n, BigRational::new(1.into(), 10.into()));
    let ExprKind::Number(n) = expr("123456789012345678901234567890").kind else {
        unreachable!()
    };
    assert_eq!(n.to_string(), "123456789012345678901234567890");
}

#[test]
fn source_printing() {
    let cases = [
        ("q p q*", "q p q*"),
        ("(p q)*", "(p q)*"),
        ("q**", "q**"),
        ("a × b · c", "a × b · c"),
        ("a × (b · c)", "a × (b · c)"),
        ("cos θ p_v", "cos θ p_v"),
        ("sin θ/2", "sin(θ)/2"),
        ("sin(θ/2)", "sin(θ/2)"),
        ("2 sin²(θ/2)(u · p_v) u", "2 sin²(θ/2) (u · p_v) u"),
        ("sin^2 θ", "sin²θ"),
        ("(sin θ)*", "(sin θ)*"),
        ("-q_v · p_v", "-q_v · p_v"),
        ("(-q_v) · p_v", "(-q_v) · p_v"),
        ("a - (b - c)", "a - (b - c)"),
        ("a + -b", "a + (-b)"),
        ("--a", "-(-a)"),
        ("a (-b)", "a (-b)"),
        ("a / (b c)", "a/(b c)"),
        ("(a/b) c", "a/b c"),
        ("x^2^3", "x⁸"),
        ("(x^2)^3", "(x²)³"),
        ("x^-1", "x⁻¹"),
        ("M^T", "M^T"),
        ("R_x(45°) R_y(60°) R_z(-45°)", "R_x(45°) R_y(60°) R_z(-45°)"),
        ("[[1, 0], [0, 1]]", "[[1, 0], [0, 1]]"),
        ("M[2, 1] - M[1, 2]", "M[2, 1] - M[1, 2]"),
        ("sqrt(2)/2", "√2/2"),
        ("√(x + 1)", "√(x + 1)"),
        ("(√2)²", "(√2)²"),
        ("0.25 + 1.5", "0.25 + 1.5"),
        ("|p q|² = 1", ""),
        ("|p q|²", "|p q|²"),
        ("|p|² |q|²", "|p|² |q|²"),
        ("|a (|b|)|", "|a (|b|)|"),
        ("||q||", "‖q‖"),
        ("| |q| |", "| |q| |"),
        ("(v, w)", "(v, w)"),
        ("dot(u, v) + u dot v", "dot(u, v) + u · v"),
        ("theta", "θ"),
        ("2 3", "2 3"),
        ("a/sin θ", "a/sin θ"),
        ("45°/2", "45°/2"),
        // Lines of the lecture's own derivation.
        (
            "(p_v × q_v + q_w p_v + p_w q_v, p_w q_w - p_v · q_v)",
            "(p_v × q_v + q_w p_v + p_w q_v, p_w q_w - p_v · q_v)",
        ),
        (
            "(2(q_v · p_v)q_v + (q_w^2 - ‖q_v‖^2)p_v + 2q_w(q_v × p_v), 0)",
            "(2 (q_v · p_v) q_v + (q_w² - ‖q_v‖²) p_v + 2 q_w (q_v × p_v), 0)",
        ),
        (
            "((u · p_v)u + cos θ(p_v - (u · p_v)u) + sin θ(u × p_v), 0)",
            "((u · p_v) u + cos θ (p_v - (u · p_v) u) + sin θ (u × p_v), 0)",
        ),
        ("r (q p q*) r*", "r (q p q*) r*"),
        ("(r q) p (r q)*", "r q p (r q)*"),
        ("1/2 (p + p*)", "1/2 (p + p*)"),
        ("4 - 4(q_x^2 + q_y^2 + q_z^2)", "4 - 4 (q_x² + q_y² + q_z²)"),
        ("(1 - t)p_0 + t p_1", "(1 - t) p_0 + t p_1"),
        ("m21 - m12", "m21 - m12"),
        ("2(q_x q_y + q_w q_z)", "2 (q_x q_y + q_w q_z)"),
    ];
    for (input, want) in cases {
        if want.is_empty() {
            continue;
        }
        assert_eq!(src(input), want, "{input}");
    }
}

#[test]
fn suggest_split_finds_declared_names() {
    assert_eq!(suggest_split("qp", &["q", "p"]), Some("q p".into()));
    assert_eq!(suggest_split("qpq", &["q", "p"]), Some("q p q".into()));
    assert_eq!(suggest_split("qp_v", &["q", "p_v"]), Some("q p_v".into()));
    assert_eq!(suggest_split("qp_v", &["q", "p"]), Some("q p_v".into()));
    assert_eq!(suggest_split("q_vp", &["q_v", "p"]), Some("q_v p".into()));
    assert_eq!(suggest_split("q_vp", &["q", "p"]), Some("q_v p".into()));
    assert_eq!(suggest_split("u_xu_y", &["u"]), Some("u_x u_y".into()));
    assert_eq!(suggest_split("q_velocity", &["q"]), None);
    assert_eq!(suggest_split("θu", &["θ", "u"]), Some("θ u".into()));
    assert_eq!(suggest_split("thetau", &["θ", "u"]), Some("theta u".into()));
    assert_eq!(suggest_split("ab", &["ab", "a", "b"]), None);
    assert_eq!(
        suggest_split("abc", &["a", "bc", "b", "c"]),
        Some("a bc".into())
    );
    assert_eq!(suggest_split("xyz", &["x", "y"]), None);
    assert_eq!(suggest_split("", &["x"]), None);
}

#[test]
fn lexer_spellings() {
    let kinds = |s: &str| -> Vec<TokenKind> { lex(s).into_iter().map(|t| t.kind).collect() };
    assert_eq!(
        kinds("× cross"),
        [TokenKind::Cross, TokenKind::Name("cross".into())]
    );
    assert_eq!(kinds("≠ !="), [TokenKind::Ne, TokenKind::Ne]);
    assert_eq!(kinds("π pi"), [TokenKind::Pi, TokenKind::Pi]);
    assert_eq!(kinds("° deg"), [TokenKind::Degree, TokenKind::Degree]);
    assert_eq!(
        kinds("x²³"),
        [TokenKind::Name("x".into()), TokenKind::Sup(23)]
    );
    assert_eq!(
        kinds("‖ ∥ |"),
        [TokenKind::DoubleBar, TokenKind::DoubleBar, TokenKind::Bar]
    );
    assert_eq!(
        kinds("a # comment\nb"),
        [
            TokenKind::Name("a".into()),
            TokenKind::Newline,
            TokenKind::Name("b".into())
        ]
    );
    assert_eq!(kinds("\"a \\\" b\""), [TokenKind::Str("a \" b".into())]);
    assert_eq!(kinds("“curly”"), [TokenKind::Str("curly".into())]);
    assert_eq!(
        kinds("theta_1 gammas"),
        [
            TokenKind::Name("θ_1".into()),
            TokenKind::Name("gammas".into())
        ]
    );
    let spans: Vec<Span> = lex("θ × φ").into_iter().map(|t| t.span).collect();
    assert_eq!(spans, [Span::new(0, 2), Span::new(3, 5), Span::new(6, 8)]);
}

#[test]
fn diagnostic_rendering_counts_characters() {
    let text = "claim θ × φ\n";
    let d = Diagnostic::new(Span::new(9, 11), "here");
    assert_eq!(
        render_diagnostic("f.proof", text, &d),
        "f.proof:1:9: here\n  claim θ × φ\n          ^"
    );
    let d = Diagnostic::new(Span::new(6, 11), "here");
    assert_eq!(
        render_diagnostic("f.proof", text, &d),
        "f.proof:1:7: here\n  claim θ × φ\n        ^^^"
    );
    // Offsets past the end and inside a character are clamped, not a panic.
    let d = Diagnostic::new(Span::new(7, 100), "x");
    assert_eq!(
        render_diagnostic("f.proof", text, &d),
        "f.proof:1:7: x\n  claim θ × φ\n        ^^^^^"
    );
    let map = SourceMap::new("a\r\nbθc\n");
    assert_eq!(map.line_col(6), LineCol { line: 2, col: 3 });
    assert_eq!(map.line_col(5), LineCol { line: 2, col: 2 });
    assert_eq!(map.line_text(1), "a");
}

#[test]
fn error_messages() {
    let cases: &[(&str, &str)] = &[
        (
            "claim a * b = c\n",
            "t.proof:1:9: `*` is the conjugate; write a product by juxtaposition: `a b`\n  claim a * b = c\n          ^",
        ),
        (
            "claim a*b = c\n",
            "t.proof:1:8: `*` is the conjugate; write a product by juxtaposition: `a b`\n  claim a*b = c\n         ^",
        ),
        (
            "claim x**2 = c\n",
            "t.proof:1:8: `**` is not a power; write `x^2` or `x²`\n  claim x**2 = c\n         ^^",
        ),
        (
            "claim q ** 2 = 1\n",
            "t.proof:1:9: `**` is not a power; write `x^2` or `x²`\n  claim q ** 2 = 1\n          ^^",
        ),
        (
            "show q* *p\n",
            "t.proof:1:9: `*` is the conjugate; write a product by juxtaposition: `a b`\n  show q* *p\n          ^",
        ),
        (
            "claim |a| * |b| = 1\n",
            "t.proof:1:11: `*` is the conjugate; write a product by juxtaposition: `a b`\n  claim |a| * |b| = 1\n            ^",
        ),
        (
            "section Euler\n",
            "t.proof:1:1: expected `:` after `section`, as in `section: TEXT`\n  section Euler\n  ^^^^^^^",
        ),
        (
            "clam q p = p q\n",
            "t.proof:1:1: unknown statement `clam`; did you mean `claim`?\n  clam q p = p q\n  ^^^^",
        ),
        (
            "claim (a + b = c\n",
            "t.proof:1:7: unclosed `(`\n  claim (a + b = c\n        ^",
        ),
        (
            "claim (a + b\n",
            "t.proof:1:7: unclosed `(`\n  claim (a + b\n        ^",
        ),
        (
            "claim a =\n",
            "t.proof:1:10: expected an expression after `=`\n  claim a =\n           ^",
        ),
        (
            "claim a = b)\n",
            "t.proof:1:12: unmatched `)`\n  claim a = b)\n             ^",
        ),
        (
            "claim a = b = c\n",
            "t.proof:1:13: unexpected `=`: a line holds one relation; start the next step on its own line\n  claim a = b = c\n              ^",
        ),
        (
            "= a\n",
            "t.proof:1:1: a step line must follow a `claim` (or another step)\n  = a\n  ^",
        ),
        (
            "claim θ × @\n",
            "t.proof:1:11: unexpected character `@`\n  claim θ × @\n            ^",
        ),
        (
            "claim a = b by Eq1\n",
            "t.proof:1:16: expected a string after `by`, as in `by \"…\"`, found `Eq1`\n  claim a = b by Eq1\n                 ^^^",
        ),
        (
            "claim a = b by \"open\n",
            "t.proof:1:16: unterminated string\n  claim a = b by \"open\n                 ^^^^^",
        ),
        (
            "scalar sin\n",
            "t.proof:1:8: `sin` is a builtin function and cannot be declared as a scalar\n  scalar sin\n         ^^^",
        ),
        (
            "claim (a, b, c)\n  = 0\n",
            "t.proof:1:7: a quaternion is `(x, y, z, w)` or `(v, w)`; write a 3-vector as `[a, b, c]`\n  claim (a, b, c)\n        ^^^^^^^^^",
        ),
        (
            "show [[1, 0], [0]]\n",
            "t.proof:1:15: matrix rows must have the same length: row 1 has 2, row 2 has 1\n  show [[1, 0], [0]]\n                ^^^",
        ),
        (
            "claim q p q*\nshow q\n",
            "t.proof:1:7: this claim has no steps; continue it on the next line with `= EXPR`, or write `claim A = B`\n  claim q p q*\n        ^^^^^^",
        ),
        (
            "assume a + b = 1\n",
            "t.proof:1:8: an assumption is `SYM = EXPR`, `|x| = 1` or `EXPR ≠ 0`; this left side is not a symbol\n  assume a + b = 1\n         ^^^^^",
        ),
        (
            "show dot u\n",
            "t.proof:1:6: `dot` takes 2 arguments: write `dot(a, b)`\n  show dot u\n       ^^^",
        ),
        (
            "show sin(a, b)\n",
            "t.proof:1:6: `sin` takes 1 argument, found 2; for a quaternion argument write `sin((…))`\n  show sin(a, b)\n       ^^^^^^^^^",
        ),
        (
            "author: me\n",
            "t.proof:1:1: unknown metadata `author:`; expected `title:`, `source:` or `section:`\n  author: me\n  ^^^^^^",
        ),
        (
            "title:\n",
            "t.proof:1:1: expected text after `title:`\n  title:\n  ^^^^^",
        ),
        (
            "claim x^y = 1\n",
            "t.proof:1:9: expected an integer exponent, `T` or `*` after `^`, found `y`: powers have integer exponents; for a unit quaternion `q = axis_angle(u, θ)`, `q^t = exp(t log q)` is written `axis_angle(u, t θ)`, and its square root `q^(1/2)` is `(q + 1)/|q + 1|` (for `q ≠ -1`); for a scalar `x ≥ 0`, `x^(1/2)` is `√x`\n  claim x^y = 1\n          ^",
        ),
        (
            "show 2^3^9^9\n",
            "t.proof:1:8: the exponent 3^387420489 is too large\n  show 2^3^9^9\n         ^^^^^",
        ),
        (
            "show x^2^-1\n",
            "t.proof:1:8: an exponent must be an integer, but 2^-1 is not\n  show x^2^-1\n         ^^^^",
        ),
        (
            "show x^0^-2\n",
            "t.proof:1:8: the exponent 0^-2 divides by zero\n  show x^0^-2\n         ^^^^",
        ),
        (
            "show x^3^99999999999\n",
            "t.proof:1:8: the exponent 3^99999999999 is too large\n  show x^3^99999999999\n         ^^^^^^^^^^^^^",
        ),
        (
            "claim a == b\n",
            "t.proof:1:9: write `=` for equality, not `==`\n  claim a == b\n          ^^",
        ),
        (
            "show \\frac{a}{b}\n",
            "",
        ),
        (
            "show \\frac a\n",
            "t.proof:1:6: latex command `\\frac` is not supported; write `a/b` (or `\\frac{a}{b}`)\n  show \\frac a\n       ^^^^^",
        ),
        (
            "show sin⁻¹ x\n",
            "t.proof:1:6: `sin` with a negative power would be the inverse function, which is not supported; write `1/sin(x)` for the reciprocal\n  show sin⁻¹ x\n       ^^^^^",
        ),
        (
            "show |a\n",
            "t.proof:1:6: unclosed `|`\n  show |a\n       ^",
        ),
        (
            "\tshow (a\n",
            "t.proof:1:7: unclosed `(`\n  \tshow (a\n  \t     ^",
        ),
        (
            "show (\n",
            "t.proof:1:7: expected an expression after `(`\n  show (\n        ^",
        ),
        (
            "with a = 1\n",
            "t.proof:1:1: a `with` line must follow a `claim`\n  with a = 1\n  ^^^^",
        ),
        (
            "claim a\n  with |u| = 1\n  = a\n",
            "t.proof:2:8: a substitution replaces a name: write `NAME = EXPR`, as in `q_w = cos(θ/2)`\n    with |u| = 1\n         ^^^",
        ),
    ];
    for (text, want) in cases {
        assert_eq!(errors(text), *want, "{text}");
    }
}

#[test]
fn the_parser_recovers_and_reports_every_error() {
    let text = "quaternion p, q\nclaim p q\n  = q p @ by \"wrong\"\n  = (p q\n  = q p\nshow p * q\nfoo bar\nshow q\n";
    let (file, diags) = parse(text);
    assert_eq!(diags.len(), 4, "{diags:?}");
    let lines: Vec<usize> = diags
        .iter()
        .map(|d| SourceMap::new(text).line_col(d.span.start).line)
        .collect();
    assert_eq!(lines, [3, 4, 6, 7]);
    // The claim keeps its good step and marks the two broken ones.
    let StmtKind::Claim(c) = &file.stmts[1].kind else {
        unreachable!()
    };
    let shape: Vec<&str> = c
        .items
        .iter()
        .map(|i| match i {
            ChainItem::Step(_) => "step",
            ChainItem::With(_) => "with",
            ChainItem::Invalid { .. } => "invalid",
        })
        .collect();
    assert_eq!(shape, ["invalid", "invalid", "step"]);
    // `show p * q` is reported but still parsed as a product; `show q` survives.
    assert_eq!(file.stmts.len(), 4);
    let StmtKind::Show(e) = &file.stmts[2].kind else {
        unreachable!()
    };
    assert_eq!(e.to_string(), "(* p q)");
}

#[test]
fn a_misspelt_relation_stays_in_its_chain() {
    let (file, diags) = parse("claim a = b\n  == c\n  = d\n");
    assert_eq!(diags.len(), 1);
    let StmtKind::Claim(c) = &file.stmts[0].kind else {
        unreachable!()
    };
    assert!(matches!(c.items[1], ChainItem::Invalid { line: 2, .. }));
    assert_eq!(c.items.len(), 3);
}

#[test]
fn a_broken_claim_line_does_not_orphan_its_steps() {
    let (file, diags) = parse("claim (a\n  = b\n  = c\n");
    assert_eq!(diags.len(), 1);
    assert!(file.stmts.is_empty());
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let deep = format!("show {}x{}\n", "(".repeat(500), ")".repeat(500));
    let (_, diags) = parse(&deep);
    assert_eq!(diags.len(), 1);
    assert!(diags[0].message.contains("nested too deeply"));
    let minus = format!("show {}x\n", "-".repeat(500));
    assert_eq!(parse(&minus).1.len(), 1);
    let sines = format!("show {}x\n", "sin ".repeat(500));
    assert_eq!(parse(&sines).1.len(), 1);
    let long = format!("show {}\n", vec!["x"; 5000].join(" + "));
    assert!(parse(&long).1[0].message.contains("tokens"));
}

/// Pieces of the language, for random token soups.
const PIECES: &[&str] = &[
    "claim",
    "show",
    "let",
    "assume",
    "with",
    "by",
    "erratum",
    "mistake",
    "title:",
    "section:",
    "scalar",
    "vector",
    "quaternion",
    "angle",
    "matrix",
    "=",
    "≠",
    "!=",
    "~",
    "q",
    "p",
    "q_v",
    "p_w",
    "u",
    "θ",
    "theta",
    "i",
    "j",
    "k",
    "π",
    "pi",
    "0",
    "1",
    "0.25",
    "2",
    "+",
    "-",
    "/",
    "*",
    "^",
    "^T",
    "·",
    "×",
    "dot",
    "cross",
    "(",
    ")",
    "[",
    "]",
    ",",
    "|",
    "‖",
    "||",
    "²",
    "³",
    "⁻¹",
    "√",
    "sqrt",
    "sin",
    "cos",
    "R_x",
    "lerp",
    "°",
    "deg",
    "\"just\"",
    "\"",
    "#",
    "\n",
    "\n  = ",
    "@",
    "_",
    "é",
    "\u{0}",
    "\r\n",
    "\t",
];

fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec((prop::sample::select(PIECES), prop::bool::ANY), 0..40).prop_map(|v| {
        v.into_iter()
            .map(|(p, space)| {
                if space {
                    format!("{p} ")
                } else {
                    p.to_string()
                }
            })
            .collect()
    })
}

fn check_no_panic(text: &str) {
    let _ = lex(text);
    let (file, diags) = parse(text);
    for d in &diags {
        assert!(d.span.start <= d.span.end && d.span.end <= text.len());
        assert!(text.is_char_boundary(d.span.start) && text.is_char_boundary(d.span.end));
        let _ = render_diagnostic("t.proof", text, d);
    }
    for s in &file.stmts {
        if let StmtKind::Show(e) = &s.kind {
            let _ = to_source(e);
            let _ = e.to_string();
        }
    }
    let _ = parse_expr(text);
}

/// Random expression trees in the shapes the parser produces.
fn arb_expr() -> impl Strategy<Value = Expr> {
    let sp = Span::default();
    let leaf = prop_oneof![
        prop::sample::select(vec![
            "a", "b", "q", "p_v", "q_w", "θ", "u_x", "p0", "M", "q'"
        ])
        .prop_map(move |n| Expr::new(ExprKind::Name(n.to_string()), sp)),
        (0i64..100, prop::sample::select(vec![1i64, 1, 2, 4, 10])).prop_map(move |(n, d)| {
            Expr::new(ExprKind::Number(BigRational::new(n.into(), d.into())), sp)
        }),
        Just(Expr::new(ExprKind::Pi, sp)),
        prop::sample::select(vec![QuatUnit::I, QuatUnit::J, QuatUnit::K])
            .prop_map(move |u| Expr::new(ExprKind::Unit(u), sp)),
    ];
    leaf.prop_recursive(5, 48, 4, move |inner| {
        let b = |e: Expr| Box::new(e);
        prop_oneof![
            (
                prop::sample::select(vec![
                    BinOp::Add,
                    BinOp::Sub,
                    BinOp::Mul,
                    BinOp::Div,
                    BinOp::Dot,
                    BinOp::Cross
                ]),
                inner.clone(),
                inner.clone()
            )
                .prop_map(move |(op, l, r)| Expr::new(
                    ExprKind::Binary {
                        op,
                        lhs: b(l),
                        rhs: b(r)
                    },
                    sp
                )),
            inner
                .clone()
                .prop_map(move |e| Expr::new(ExprKind::Neg(b(e)), sp)),
            (inner.clone(), -3i64..5)
                .prop_map(move |(e, exp)| Expr::new(ExprKind::Pow { base: b(e), exp }, sp)),
            inner
                .clone()
                .prop_map(move |e| Expr::new(ExprKind::Conj(b(e)), sp)),
            inner
                .clone()
                .prop_map(move |e| Expr::new(ExprKind::Transpose(b(e)), sp)),
            inner
                .clone()
                .prop_map(move |e| Expr::new(ExprKind::Degrees(b(e)), sp)),
            (inner.clone(), prop::collection::vec(inner.clone(), 1..3)).prop_map(
                move |(e, indices)| Expr::new(
                    ExprKind::Index {
                        base: b(e),
                        indices
                    },
                    sp
                )
            ),
            (
                inner.clone(),
                prop::sample::select(vec![NormStyle::Single, NormStyle::Double])
            )
                .prop_map(move |(e, style)| Expr::new(ExprKind::Norm { arg: b(e), style }, sp)),
            (
                prop::sample::select(vec![
                    Func::Sin,
                    Func::Cos,
                    Func::Sqrt,
                    Func::Dot,
                    Func::RotX,
                    Func::Trace,
                    Func::Lerp
                ]),
                prop::collection::vec(inner.clone(), 3)
            )
                .prop_map(move |(func, mut args)| {
                    args.truncate(func.arity().max);
                    Expr::new(ExprKind::Call { func, args }, sp)
                }),
            prop::collection::vec(inner.clone(), 4).prop_map(move |v| {
                let mut it = v.into_iter();
                match (it.next(), it.next(), it.next(), it.next()) {
                    (Some(x), Some(y), Some(z), Some(w)) => {
                        Expr::new(ExprKind::Quat(Box::new([x, y, z, w])), sp)
                    }
                    _ => Expr::new(ExprKind::Pi, sp),
                }
            }),
            (inner.clone(), inner.clone()).prop_map(move |(v, w)| Expr::new(
                ExprKind::QuatParts {
                    vector: b(v),
                    scalar: b(w)
                },
                sp
            )),
            prop::collection::vec(inner.clone(), 1..4)
                .prop_map(move |v| Expr::new(ExprKind::Vector(v), sp)),
            (1usize..3, prop::collection::vec(inner.clone(), 2..5)).prop_map(move |(rows, v)| {
                let cols = (v.len() / rows).max(1);
                let rows: Vec<Vec<Expr>> = v.chunks(cols).take(rows).map(|c| c.to_vec()).collect();
                let n = rows.first().map_or(0, Vec::len);
                let rows = rows.into_iter().filter(|r| r.len() == n).collect();
                Expr::new(ExprKind::Matrix(rows), sp)
            }),
        ]
    })
}

/// Whether a vector or matrix literal in `e` has a bracketed literal as an entry.
fn nested_brackets(e: &Expr) -> bool {
    let bracketed = |x: &Expr| matches!(x.kind, ExprKind::Vector(_) | ExprKind::Matrix(_));
    let mut found = false;
    visit(e, &mut |x| match &x.kind {
        ExprKind::Vector(items) => found |= items.iter().any(bracketed),
        ExprKind::Matrix(rows) => found |= rows.iter().flatten().any(bracketed),
        _ => {}
    });
    found
}

/// Calls `f` on every node of `e`.
fn visit(e: &Expr, f: &mut dyn FnMut(&Expr)) {
    f(e);
    match &e.kind {
        ExprKind::Neg(a)
        | ExprKind::Conj(a)
        | ExprKind::Transpose(a)
        | ExprKind::Degrees(a)
        | ExprKind::Pow { base: a, .. }
        | ExprKind::Norm { arg: a, .. } => visit(a, f),
        ExprKind::Binary { lhs, rhs, .. } => {
            visit(lhs, f);
            visit(rhs, f);
        }
        ExprKind::Index { base, indices } => {
            visit(base, f);
            indices.iter().for_each(|x| visit(x, f));
        }
        ExprKind::Call { args, .. } | ExprKind::Vector(args) | ExprKind::Apply { args, .. } => {
            args.iter().for_each(|x| visit(x, f))
        }
        ExprKind::Quat(parts) => parts.iter().for_each(|x| visit(x, f)),
        ExprKind::QuatParts { vector, scalar } => {
            visit(vector, f);
            visit(scalar, f);
        }
        ExprKind::Matrix(rows) => rows.iter().flatten().for_each(|x| visit(x, f)),
        ExprKind::If { .. } => crate::lang::ast::for_each_child(e, &mut |x| visit(x, f)),
        ExprKind::Number(_)
        | ExprKind::Pi
        | ExprKind::Unit(_)
        | ExprKind::Name(_)
        | ExprKind::Str(_) => {}
    }
}

proptest! {
    #[test]
    fn arbitrary_strings_never_panic(text in "\\PC*") {
        check_no_panic(&text);
    }

    #[test]
    fn arbitrary_bytes_as_text_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        check_no_panic(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn token_soups_never_panic(text in soup()) {
        check_no_panic(&text);
    }

    #[test]
    fn to_source_round_trips(e in arb_expr()) {
        // A vector or matrix whose first entry is itself bracketed has no source form.
        prop_assume!(!nested_brackets(&e));
        let printed = to_source(&e);
        let (back, diags) = parse_expr(&printed);
        prop_assert!(diags.is_empty(), "{} printed as {}: {:?}", e, printed, diags);
        let back = back.map(|b| b.to_string()).unwrap_or_default();
        prop_assert_eq!(back, e.to_string(), "printed as {}", printed);
    }
}

#[test]
fn grouping_is_recorded_and_takes_no_part_in_equality() {
    use crate::lang::ast::ExprKind;
    let e = expr("(p q) r");
    let ExprKind::Binary { lhs, rhs, .. } = &e.kind else {
        unreachable!("(p q) r is a product: {e}")
    };
    assert!(lhs.grouped && !rhs.grouped && !e.grouped);
    assert_eq!((lhs.span.start, lhs.span.end), (0, 5));
    let e = expr("p (q r)");
    let ExprKind::Binary { lhs, rhs, .. } = &e.kind else {
        unreachable!("p (q r) is a product: {e}")
    };
    assert!(!lhs.grouped && rhs.grouped);
    // A tuple's and a call's parentheses are not a grouping.
    assert!(!expr("(1, 2, 2, 0)").grouped);
    let e = expr("sin(θ/2)");
    let ExprKind::Call { args, .. } = &e.kind else {
        unreachable!("sin(θ/2) is a call: {e}")
    };
    assert!(args.iter().all(|a| !a.grouped));
    // The same tree: grouped or not, the expressions are equal.
    let mut a = expr("p q");
    let b = a.clone();
    a.grouped = true;
    assert_eq!(a, b);
}

#[test]
fn every_relation_has_its_kind() {
    let all = [
        Rel::Eq,
        Rel::Ne,
        Rel::Sim,
        Rel::Lt,
        Rel::Le,
        Rel::Gt,
        Rel::Ge,
    ];
    for (i, r) in all.iter().enumerate() {
        // Distinct relations mean distinct things.
        assert!(
            all[..i].iter().all(|o| o.kind() != r.kind()),
            "{}",
            r.as_str()
        );
        let text = r.as_str();
        match r.kind() {
            RelKind::Order { strict, greater } => {
                assert!(r.is_order());
                assert_eq!(strict, !text.contains('≤') && !text.contains('≥'), "{text}");
                assert_eq!(greater, text.contains('>') || text.contains('≥'), "{text}");
            }
            RelKind::Equation => assert_eq!(text, "="),
            RelKind::Disequation => assert_eq!(text, "≠"),
            RelKind::UpToSign => assert_eq!(text, "~"),
        }
        assert_eq!(r.is_order(), matches!(r.kind(), RelKind::Order { .. }));
    }
}
