//! The LaTeX writer: the layout tree to LaTeX math mode (broken into an `aligned`
//! environment where it is long), and text escaped for LaTeX's text mode.

use super::*;

/// A formula in LaTeX math mode, broken as [`mathml_broken`] breaks it: one that fits is
/// [`latex`]'s, a longer one an `aligned` environment of its lines (for display math).
pub fn latex_broken(n: &Node, max_em: f32) -> String {
    let lines = break_lines(n, max_em);
    if lines.len() < 2 {
        return latex(n);
    }
    let mut out = String::from("\\begin{aligned}");
    for (i, line) in lines.iter().enumerate() {
        if i > 0 {
            out.push_str(" \\\\ ");
            if line_indent(line) > 0.0 {
                out.push_str("&\\quad ");
            } else {
                out.push('&');
            }
        } else {
            out.push('&');
        }
        let mut l = String::new();
        tex(line, &mut l);
        // A line that begins with a binary operator keeps its spacing (`{} + x`).
        let l = l.trim();
        if l.starts_with('+')
            || l.starts_with('-')
            || l.starts_with("\\cdot")
            || l.starts_with("\\times")
        {
            out.push_str("{} ");
        }
        out.push_str(l);
    }
    out.push_str("\\end{aligned}");
    out
}

/// Escapes text for LaTeX's text mode in the default OT1 encoding (which has no `|`, `<`, `>`
/// or straight quotes, so those are set in math mode or as TeX's opening and closing quotes); every
/// Greek letter of the language and the non-ASCII symbols the reports use become their math-mode
/// forms in `\ensuremath`, and any other character becomes `[U+XXXX]`.
pub fn tex_escape(s: &str) -> String {
    escape_text(s, "\\ensuremath{", "}")
}

/// [`tex_escape`], with the math-mode forms of symbols between `open` and `close`.
fn escape_text(s: &str, open: &str, close: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut prev: Option<char> = None;
    for c in s.chars() {
        let opening = prev.is_none_or(|p| p.is_whitespace() || "([{—–-/".contains(p));
        prev = Some(c);
        match c {
            '\\' => out.push_str("\\ensuremath{\\backslash}"),
            '{' | '}' | '$' | '&' | '#' | '%' | '_' => {
                out.push('\\');
                out.push(c);
            }
            '^' => out.push_str("\\^{}"),
            '~' => out.push_str("\\ensuremath{\\sim}"),
            '<' => out.push_str("\\ensuremath{<}"),
            '>' => out.push_str("\\ensuremath{>}"),
            '|' => out.push_str("\\ensuremath{|}"),
            // A straight double quote opens (``) at the start of a word and closes ('') after one.
            '"' if opening => out.push_str("``"),
            '"' => out.push_str("''"),
            '\'' if opening => out.push('`'),
            c if c.is_ascii() => out.push(c),
            c => match tex_symbol(c) {
                Some(m) => {
                    out.push_str(open);
                    out.push_str(m);
                    out.push_str(close);
                }
                None => match c {
                    '—' => out.push_str("---"),
                    '–' => out.push_str("--"),
                    '‘' => out.push('`'),
                    '’' => out.push('\''),
                    '“' => out.push_str("``"),
                    '”' => out.push_str("''"),
                    'é' => out.push_str("\\'e"),
                    'è' => out.push_str("\\`e"),
                    'ü' => out.push_str("\\\"u"),
                    'ö' => out.push_str("\\\"o"),
                    _ => out.push_str(&format!("[U+{:04X}]", c as u32)),
                },
            },
        }
    }
    out
}

/// The math-mode LaTeX of the non-ASCII symbols the proof language and the reports use: every
/// Greek letter of the language from the one table of letters ([`letters::latex`]), `π`, and
/// the operators, relations and marks.
fn tex_symbol(c: char) -> Option<&'static str> {
    if !c.is_ascii() {
        if let Some(tex) = letters::latex(c) {
            return Some(tex);
        }
    }
    Some(match c {
        'π' => "\\pi",
        '√' => "\\surd",
        '×' => "\\times",
        '·' => "\\cdot",
        '≠' => "\\neq",
        '≤' => "\\leq",
        '≥' => "\\geq",
        '±' => "\\pm",
        '∓' => "\\mp",
        '−' => "-",
        '→' => "\\to",
        '↦' => "\\mapsto",
        '⇒' => "\\Rightarrow",
        '∼' => "\\sim",
        '≈' => "\\approx",
        '°' => "^\\circ",
        '‖' => "\\|",
        '∈' => "\\in",
        // The engine writes an angle as `∠(cos c, sin s)` (an Euler angle list at a witness).
        '∠' => "\\angle",
        '∘' => "\\circ",
        '✓' => "\\checkmark",
        '✗' => "\\times",
        '§' => "\\S",
        '…' => "\\ldots",
        '²' => "^2",
        '³' => "^3",
        '⁻' => "^-",
        '¹' => "^1",
        'ᵀ' => "^{\\mathsf{T}}",
        '⁰' => "^0",
        '⁴' => "^4",
        '⁵' => "^5",
        '⁶' => "^6",
        '⁷' => "^7",
        '⁸' => "^8",
        '⁹' => "^9",
        'ℝ' => "\\mathbb{R}",
        _ => return None,
    })
}

/// A name in math mode: each letter in its form from the table of letters (Greek letters as
/// commands), longer Latin names upright-italic as a unit. A name has nothing but letters,
/// digits, `_` and primes; any other character (which no name the lexer reads can hold) is
/// set as text, `[U+XXXX]` where LaTeX has no form for it.
fn tex_name(s: &str) -> String {
    let out = tex_name_chars(s);
    if s.chars().count() > 1 && s.chars().all(|c| c.is_ascii_alphabetic()) {
        format!("\\mathit{{{out}}}")
    } else {
        out
    }
}

/// The characters of a name in math mode, as [`tex_name`] sets them (also the name of a
/// function in `\operatorname`).
fn tex_name_chars(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        match tex_symbol(c) {
            Some(m) => {
                out.push_str(m);
                out.push(' ');
            }
            None if c == '_' => out.push_str("\\_"),
            None if c.is_ascii() => out.push(c),
            None => {
                out.push_str(&tex_text_in_math(&c.to_string()));
                out.push(' ');
            }
        }
    }
    out.trim_end().to_string()
}

/// Text inside a formula: `\text{…}`, its symbols and letters in `$…$` (which LaTeX, MathJax
/// and KaTeX all read inside `\text`, where `\ensuremath` is LaTeX's alone).
/// The width of the author's TeX, roughly: its text without the control words' names.
pub(super) fn tex_em(s: &str) -> f32 {
    let mut shown = String::new();
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                let word = control_word(&mut chars);
                // A command is about one symbol wide (`\alpha`, `\mathbb`'s letter follows).
                if !word.is_empty() && !TEX_FONT_COMMANDS.contains(&word.as_str()) {
                    shown.push('x');
                }
            }
            '{' | '}' | '^' | '_' => {}
            c => shown.push(c),
        }
    }
    text_em(&shown)
}

/// The name of the control word whose backslash `chars` has just passed (empty for a control
/// symbol such as `\,`), consumed.
fn control_word(chars: &mut std::iter::Peekable<std::str::Chars<'_>>) -> String {
    let mut word = String::new();
    while let Some(&d) = chars.peek().filter(|d| d.is_ascii_alphabetic()) {
        word.push(d);
        chars.next();
    }
    word
}

/// The font commands of math, which draw their argument and nothing themselves.
const TEX_FONT_COMMANDS: &[&str] = &[
    "mathbb",
    "mathbf",
    "mathcal",
    "mathfrak",
    "mathit",
    "mathrm",
    "mathsf",
    "mathtt",
    "boldsymbol",
    "operatorname",
    "text",
    "textrm",
    "textit",
    "textbf",
    "left",
    "right",
];

/// The control words a LaTeX or Markdown handout passes through as the author wrote them,
/// beside [`TEX_FONT_COMMANDS`]: the commands of math mode that the preamble's packages (amsmath, amssymb) define and that
/// cannot change anything outside the formula.
const TEX_MATH_COMMANDS: &[&str] = &[
    "alpha",
    "beta",
    "gamma",
    "delta",
    "epsilon",
    "varepsilon",
    "zeta",
    "eta",
    "theta",
    "vartheta",
    "iota",
    "kappa",
    "lambda",
    "mu",
    "nu",
    "xi",
    "pi",
    "varpi",
    "rho",
    "varrho",
    "sigma",
    "varsigma",
    "tau",
    "upsilon",
    "phi",
    "varphi",
    "chi",
    "psi",
    "omega",
    "Gamma",
    "Delta",
    "Theta",
    "Lambda",
    "Xi",
    "Pi",
    "Sigma",
    "Upsilon",
    "Phi",
    "Psi",
    "Omega",
    "frac",
    "dfrac",
    "tfrac",
    "sqrt",
    "cdot",
    "cdots",
    "ldots",
    "dots",
    "vdots",
    "ddots",
    "times",
    "div",
    "pm",
    "mp",
    "circ",
    "ast",
    "star",
    "le",
    "leq",
    "ge",
    "geq",
    "ne",
    "neq",
    "approx",
    "sim",
    "simeq",
    "cong",
    "equiv",
    "propto",
    "to",
    "mapsto",
    "rightarrow",
    "leftarrow",
    "leftrightarrow",
    "Rightarrow",
    "Leftarrow",
    "Leftrightarrow",
    "iff",
    "implies",
    "in",
    "notin",
    "ni",
    "subset",
    "subseteq",
    "supset",
    "supseteq",
    "cup",
    "cap",
    "setminus",
    "emptyset",
    "varnothing",
    "forall",
    "exists",
    "neg",
    "land",
    "lor",
    "wedge",
    "vee",
    "partial",
    "nabla",
    "infty",
    "sum",
    "prod",
    "int",
    "oint",
    "lim",
    "sup",
    "inf",
    "sin",
    "cos",
    "tan",
    "cot",
    "sec",
    "csc",
    "arcsin",
    "arccos",
    "arctan",
    "sinh",
    "cosh",
    "tanh",
    "exp",
    "log",
    "ln",
    "det",
    "dim",
    "ker",
    "min",
    "max",
    "arg",
    "deg",
    "big",
    "Big",
    "bigl",
    "bigr",
    "Bigl",
    "Bigr",
    "langle",
    "rangle",
    "lvert",
    "rvert",
    "lVert",
    "rVert",
    "vert",
    "Vert",
    "lfloor",
    "rfloor",
    "lceil",
    "rceil",
    "quad",
    "qquad",
    "hat",
    "bar",
    "vec",
    "dot",
    "ddot",
    "tilde",
    "widehat",
    "widetilde",
    "overline",
    "underline",
    "overrightarrow",
    "prime",
    "dagger",
    "top",
    "perp",
    "parallel",
    "angle",
    "degree",
    "ell",
    "hbar",
    "Re",
    "Im",
    "binom",
    "otimes",
    "oplus",
    "colon",
    "mid",
    "nmid",
];

/// Whether the author's TeX can be set as written in a LaTeX (and Markdown) handout: its braces
/// balance, it holds no character that ends math or an alignment cell or starts a comment or a
/// parameter (`$`, `&`, `%`, `#`, `\\`), and every control word is one of math mode's
/// (`TEX_MATH_COMMANDS`). Anything else is set as upright text, so that a handout always
/// compiles.
pub fn tex_passes_through(s: &str) -> bool {
    let mut depth = 0usize;
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '$' | '&' | '%' | '#' => return false,
            '{' => depth += 1,
            '}' => match depth.checked_sub(1) {
                Some(d) => depth = d,
                None => return false,
            },
            '\\' => {
                let word = control_word(&mut chars);
                if word.is_empty() {
                    // A control symbol: spacing, a bar, a brace; not a line break.
                    match chars.next() {
                        Some(',' | ';' | ':' | '!' | ' ' | '|' | '{' | '}') => {}
                        _ => return false,
                    }
                } else if !TEX_MATH_COMMANDS.contains(&word.as_str())
                    && !TEX_FONT_COMMANDS.contains(&word.as_str())
                {
                    return false;
                }
            }
            c if c.is_control() => return false,
            _ => {}
        }
    }
    depth == 0
}

fn tex_text_in_math(s: &str) -> String {
    format!("\\text{{{}}}", escape_text(s, "$", "$"))
}

/// A formula in LaTeX math mode (without the delimiters).
pub fn latex(n: &Node) -> String {
    let mut out = String::new();
    tex(n, &mut out);
    out.trim().to_string()
}

fn tex(n: &Node, out: &mut String) {
    match n {
        Node::Ident { base, sub } => {
            out.push_str(&tex_name(base));
            if let Some(s) = sub {
                out.push_str(&format!("_{{{}}}", tex_name(s)));
            }
        }
        Node::Num(s) => out.push_str(s),
        Node::Op(s) => out.push_str(match s.as_str() {
            "+" => " + ",
            "−" => " - ",
            "·" => " \\cdot ",
            "×" => " \\times ",
            "," => ", ",
            "*" => "*",
            "°" => "^{\\circ}",
            "→" => " \\to ",
            "↦" => " \\mapsto ",
            "⇒" => " \\Rightarrow ",
            "⇔" => " \\Leftrightarrow ",
            other => other,
        }),
        Node::Func(s) => {
            if matches!(s.as_str(), "sin" | "cos" | "tan" | "det") {
                out.push_str(&format!("\\{s} "));
            } else {
                out.push_str(&format!("\\operatorname{{{}}}", tex_name_chars(s)));
            }
        }
        Node::Apply { head, arg } => {
            tex(head, out);
            if !matches!(arg.as_ref(), Node::Fenced { .. }) && !out.ends_with(' ') {
                out.push(' ');
            }
            tex(arg, out);
        }
        Node::Rel(r) => {
            out.push(' ');
            out.push_str(r.latex());
            out.push(' ');
        }
        Node::Text(s) => out.push_str(&tex_text_in_math(s)),
        Node::Tex(s) if tex_passes_through(s) => {
            out.push('{');
            out.push_str(s);
            out.push('}');
        }
        Node::Tex(s) => out.push_str(&tex_text_in_math(s)),
        Node::Times => out.push(' '),
        Node::Row(items) => {
            for (i, item) in items.iter().enumerate() {
                if *item == Node::Times {
                    let spaced = match (
                        i.checked_sub(1).and_then(|j| items.get(j)),
                        items.get(i + 1),
                    ) {
                        (Some(l), Some(r)) => spaced_product(l, r) && !starts_function(r),
                        _ => false,
                    };
                    // TeX spaces a function from the factor before by itself.
                    out.push_str(if spaced { "\\," } else { " " });
                } else {
                    tex(item, out);
                }
            }
        }
        Node::Fenced { open, close, inner } => {
            let (o, c) = match (*open, *close) {
                ("|", "|") => ("\\left\\lvert ", "\\right\\rvert "),
                ("‖", "‖") => ("\\left\\lVert ", "\\right\\rVert "),
                ("[", "]") => ("\\left[", "\\right]"),
                _ => ("\\left(", "\\right)"),
            };
            out.push_str(o);
            tex(inner, out);
            out.push_str(c);
        }
        Node::Frac(a, b) => {
            out.push_str("\\frac{");
            tex(a, out);
            out.push_str("}{");
            tex(b, out);
            out.push('}');
        }
        Node::Sqrt(a) => {
            out.push_str("\\sqrt{");
            tex(a, out);
            out.push('}');
        }
        Node::Sup(a, b) => {
            if let Node::Func(_) = a.as_ref() {
                tex(a, out);
                let t = out.trim_end().len();
                out.truncate(t);
                out.push_str("^{");
            } else if let Node::Ident { sub: Some(_), .. } = a.as_ref() {
                tex(a, out);
                out.push_str("^{");
            } else {
                out.push('{');
                tex(a, out);
                out.push_str("}^{");
            }
            match b.as_ref() {
                Node::Text(t) if t == "T" => out.push_str("\\mathsf{T}"),
                other => tex(other, out),
            }
            out.push('}');
        }
        Node::Sub(a, b) => {
            out.push('{');
            tex(a, out);
            out.push_str("}_{");
            tex(b, out);
            out.push('}');
        }
        Node::Matrix(rows) => {
            out.push_str("\\begin{bmatrix}");
            tex_rows(rows, out);
            out.push_str("\\end{bmatrix}");
        }
        Node::Cases(rows) => {
            out.push_str("\\begin{cases}");
            tex_rows(rows, out);
            out.push_str("\\end{cases}");
        }
    }
}

/// The rows of a table (a matrix or the branches of `cases`) in LaTeX: entries apart by `&`,
/// rows by `\\`.
fn tex_rows(rows: &[Vec<Node>], out: &mut String) {
    for (i, r) in rows.iter().enumerate() {
        if i > 0 {
            out.push_str(" \\\\ ");
        }
        for (j, c) in r.iter().enumerate() {
            if j > 0 {
                out.push_str(" & ");
            }
            tex(c, out);
        }
    }
}
