//! The lexer: source text to tokens with byte spans.
//!
//! The lexer never fails and never panics. A character or sequence it cannot make sense of
//! becomes a [`TokenKind::Error`] token carrying the message; the parser reports it. Unicode
//! and ASCII spellings give the same tokens: `×` and `·` are operators (`cross` and `dot` are
//! names that the parser reads as infix operators or as functions), `≠` and `!=`, `π` and
//! `pi`, `°` and `deg`, `−` (U+2212) and `-`, `‖` and `∥`. Superscript digits (`²`, `³`, `⁻¹`)
//! form one [`TokenKind::Sup`] token. Comments (`#` to the end of the line) produce no token.

use super::diag::Span;
use super::letters;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};

/// A token with its span.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    /// What the token is.
    pub kind: TokenKind,
    /// Where it is written.
    pub span: Span,
}

/// The statement keywords that are reserved everywhere.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Keyword {
    /// `let`.
    Let,
    /// `assume`.
    Assume,
    /// `claim`.
    Claim,
    /// `show`.
    Show,
    /// `with`.
    With,
    /// `by`.
    By,
    /// `erratum`.
    Erratum,
    /// `mistake`.
    Mistake,
    /// `if` (of `if C then A else B`).
    If,
    /// `then`.
    Then,
    /// `else`.
    Else,
    /// `and` (of a condition).
    And,
    /// `or` (of a condition).
    Or,
    /// `not` (of a condition).
    Not,
}

impl Keyword {
    /// The keyword as written.
    pub fn as_str(self) -> &'static str {
        match self {
            Keyword::Let => "let",
            Keyword::Assume => "assume",
            Keyword::Claim => "claim",
            Keyword::Show => "show",
            Keyword::With => "with",
            Keyword::By => "by",
            Keyword::Erratum => "erratum",
            Keyword::Mistake => "mistake",
            Keyword::If => "if",
            Keyword::Then => "then",
            Keyword::Else => "else",
            Keyword::And => "and",
            Keyword::Or => "or",
            Keyword::Not => "not",
        }
    }

    fn from_word(word: &str) -> Option<Keyword> {
        Some(match word {
            "let" => Keyword::Let,
            "assume" => Keyword::Assume,
            "claim" => Keyword::Claim,
            "show" => Keyword::Show,
            "with" => Keyword::With,
            "by" => Keyword::By,
            "erratum" => Keyword::Erratum,
            "mistake" => Keyword::Mistake,
            "if" => Keyword::If,
            "then" => Keyword::Then,
            "else" => Keyword::Else,
            "and" => Keyword::And,
            "or" => Keyword::Or,
            "not" => Keyword::Not,
            _ => return None,
        })
    }
}

/// The kinds of token.
#[derive(Clone, Debug, PartialEq)]
pub enum TokenKind {
    /// An exact non-negative number: `3`, `0.25` (as 1/4).
    Number(BigRational),
    /// A name, normalised (`theta_1` is `θ_1`); builtin function names are names too.
    Name(String),
    /// A reserved statement keyword.
    Keyword(Keyword),
    /// A string literal, unquoted (`"…"` or `“…”`; `\"` and `\\` are escapes).
    Str(String),
    /// `π` or `pi`.
    Pi,
    /// `°` or `deg`.
    Degree,
    /// `√`.
    Sqrt,
    /// `+`.
    Plus,
    /// `-` or `−`.
    Minus,
    /// `/`.
    Slash,
    /// `*`.
    Star,
    /// `^`.
    Caret,
    /// `·` or `⋅`.
    Dot,
    /// `×`.
    Cross,
    /// `=`.
    Eq,
    /// `≠` or `!=`.
    Ne,
    /// `~`.
    Tilde,
    /// `<`.
    Lt,
    /// `≤` or `<=`.
    Le,
    /// `>`.
    Gt,
    /// `≥` or `>=`.
    Ge,
    /// `,`.
    Comma,
    /// `:`.
    Colon,
    /// `(`.
    LParen,
    /// `)`.
    RParen,
    /// `[`.
    LBracket,
    /// `]`.
    RBracket,
    /// `|`.
    Bar,
    /// `‖` or `∥`.
    DoubleBar,
    /// A run of superscript digits, possibly with a leading `⁻`: `²` is `Sup(2)`.
    Sup(i64),
    /// `ᵀ`, the superscript transpose.
    SupT,
    /// The end of a line.
    Newline,
    /// Something that is not a token; the message says why.
    Error(String),
}

/// The six Greek letters that have ASCII spellings, and `pi`'s letter.
const GREEK: [(&str, &str); 6] = [
    ("theta", "θ"),
    ("phi", "φ"),
    ("alpha", "α"),
    ("beta", "β"),
    ("gamma", "γ"),
    ("psi", "ψ"),
];

/// Replaces an ASCII Greek spelling at the start of a name (`theta`, `theta1`, `theta_1`,
/// `theta'`) by the letter; other names are returned unchanged.
pub fn normalize_name(name: &str) -> String {
    let base_end = name.find(['_', '\'']).unwrap_or(name.len());
    let base = name.get(..base_end).unwrap_or(name);
    let rest = name.get(base_end..).unwrap_or("");
    let letters_end = base
        .find(|c: char| c.is_ascii_digit())
        .unwrap_or(base.len());
    let letters = base.get(..letters_end).unwrap_or(base);
    let digits = base.get(letters_end..).unwrap_or("");
    if digits.chars().all(|c| c.is_ascii_digit()) {
        for (ascii, greek) in GREEK {
            if letters == ascii {
                return format!("{greek}{digits}{rest}");
            }
        }
    }
    name.to_string()
}

/// Whether `c` can start a name: a letter of the language ([`letters::is_letter`]: Latin and
/// Greek, not `π`).
fn is_name_start(c: char) -> bool {
    letters::is_letter(c)
}

/// Whether `c` can continue a name (or a subscript): a letter or an ASCII digit.
fn is_name_char(c: char) -> bool {
    is_name_start(c) || c.is_ascii_digit()
}

/// The value of a superscript digit.
fn sup_digit(c: char) -> Option<u32> {
    match c {
        '⁰' => Some(0),
        '¹' => Some(1),
        '²' => Some(2),
        '³' => Some(3),
        '⁴' => Some(4),
        '⁵' => Some(5),
        '⁶' => Some(6),
        '⁷' => Some(7),
        '⁸' => Some(8),
        '⁹' => Some(9),
        _ => None,
    }
}

/// The value of a subscript digit (`θ₁` is `θ_1`).
fn sub_digit(c: char) -> Option<char> {
    let d = (c as u32).checked_sub('₀' as u32)?;
    if d <= 9 {
        char::from_digit(d, 10)
    } else {
        None
    }
}

/// The token of a LaTeX command that has a direct equivalent in the language (`\\cdot` is `·`,
/// `\\sin` is `sin`), so that prose math typeset for LaTeX reads; `None` for the others (Greek
/// letters are names, read by the lexer itself).
fn latex_token(cmd: &str) -> Option<TokenKind> {
    use TokenKind as T;
    Some(match cmd {
        "cdot" => T::Dot,
        "times" => T::Cross,
        "pi" => T::Pi,
        "sqrt" => T::Sqrt,
        "neq" | "ne" => T::Ne,
        "le" | "leq" => T::Le,
        "ge" | "geq" => T::Ge,
        "sin" | "cos" | "tan" => T::Name(cmd.to_string()),
        _ => return None,
    })
}

/// What to write instead of a few LaTeX commands.
fn latex_hint(cmd: &str) -> Option<&'static str> {
    Some(match cmd {
        "cdot" => "`·` or `dot`",
        "times" => "`×` or `cross`",
        "theta" => "`θ` or `theta`",
        "phi" => "`φ` or `phi`",
        "alpha" => "`α` or `alpha`",
        "beta" => "`β` or `beta`",
        "gamma" => "`γ` or `gamma`",
        "psi" => "`ψ` or `psi`",
        "pi" => "`π` or `pi`",
        "sqrt" => "`√` or `sqrt`",
        "sin" => "`sin`",
        "cos" => "`cos`",
        "tan" => "`tan`",
        "neq" | "ne" => "`≠` or `!=`",
        "frac" => "`a/b` (or `\\frac{a}{b}`)",
        "circ" => "`°` or `deg`",
        _ => return None,
    })
}

/// Lexes a whole text. Each line break gives a [`TokenKind::Newline`] token.
pub fn lex(src: &str) -> Vec<Token> {
    lex_at(src, 0)
}

/// Lexes `text`, which starts at byte offset `base` of the file; spans are file offsets.
pub fn lex_at(text: &str, base: usize) -> Vec<Token> {
    let mut lx = Lexer {
        text,
        base,
        pos: 0,
        out: Vec::new(),
        braces: 0,
        fracs: Vec::new(),
        denominator: false,
    };
    lx.run();
    lx.out
}

struct Lexer<'a> {
    text: &'a str,
    base: usize,
    pos: usize,
    out: Vec<Token>,
    /// Braces opened after `^` or `√` and not yet closed (each read as a parenthesis).
    braces: usize,
    /// For each open part of a `\\frac`, the brace depth at which it closes and whether it
    /// is the denominator (whose close also closes the parenthesis around the fraction).
    fracs: Vec<(usize, bool)>,
    /// Whether a `\\frac`'s numerator has just closed: its denominator's brace follows.
    denominator: bool,
}

impl Lexer<'_> {
    fn peek(&self) -> Option<char> {
        self.text.get(self.pos..).and_then(|s| s.chars().next())
    }

    fn peek2(&self) -> Option<char> {
        let mut it = self.text.get(self.pos..)?.chars();
        it.next();
        it.next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += c.len_utf8();
        Some(c)
    }

    fn push(&mut self, kind: TokenKind, start: usize) {
        self.out.push(Token {
            kind,
            span: Span::new(self.base + start, self.base + self.pos),
        });
    }

    fn run(&mut self) {
        while let Some(c) = self.peek() {
            let start = self.pos;
            if c == '\n' {
                self.bump();
                self.push(TokenKind::Newline, start);
            } else if c.is_whitespace() {
                self.bump();
            } else if c == '#' {
                while let Some(c) = self.peek() {
                    if c == '\n' {
                        break;
                    }
                    self.bump();
                }
            } else if c == '"' || c == '“' {
                self.string(start);
            } else if c.is_ascii_digit() {
                self.number(start);
            } else if is_name_start(c) {
                self.name(start);
            } else if sup_digit(c).is_some() || c == '⁻' {
                self.superscript(start);
            } else if c == '\\' {
                self.bump();
                self.latex(start);
            } else {
                self.bump();
                let kind = self.punct(c);
                self.push(kind, start);
            }
        }
    }

    /// A single-character (or `!=`, `==`) token, `c` already consumed.
    fn punct(&mut self, c: char) -> TokenKind {
        use TokenKind as T;
        match c {
            '+' => T::Plus,
            '-' | '−' => T::Minus,
            '/' => T::Slash,
            '*' => T::Star,
            '^' => T::Caret,
            '·' | '⋅' => T::Dot,
            '×' => T::Cross,
            '=' if self.peek() == Some('=') => {
                self.bump();
                T::Error("write `=` for equality, not `==`".into())
            }
            '=' => T::Eq,
            '≠' => T::Ne,
            '!' if self.peek() == Some('=') => {
                self.bump();
                T::Ne
            }
            '~' => T::Tilde,
            ',' => T::Comma,
            ':' => T::Colon,
            '(' => T::LParen,
            ')' => T::RParen,
            '[' => T::LBracket,
            ']' => T::RBracket,
            '|' => T::Bar,
            '‖' | '∥' => T::DoubleBar,
            '√' => T::Sqrt,
            '°' => T::Degree,
            'π' => T::Pi,
            'ᵀ' => T::SupT,
            // `x^{-1}` and `\\sqrt{2}` as LaTeX typesets them: a brace right after `^` or `√`
            // groups like a parenthesis; anywhere else braces are not the language's.
            // `\\frac{a}{b}` is `(a)/(b)`: the numerator's brace opens after the command,
            // the denominator's right after the numerator closes.
            '{' if self.denominator => {
                self.denominator = false;
                let at = self.pos - 1;
                self.out.push(Token {
                    kind: T::Slash,
                    span: Span::new(self.base + at, self.base + at),
                });
                self.braces += 1;
                self.fracs.push((self.braces, true));
                T::LParen
            }
            '{' if matches!(self.out.last().map(|t| &t.kind), Some(T::Caret | T::Sqrt)) =>
            {
                self.braces += 1;
                T::LParen
            }
            '}' if self.braces > 0 => {
                match self.fracs.last().copied() {
                    Some((depth, false)) if depth == self.braces => {
                        self.fracs.pop();
                        let mut ahead = self.pos;
                        while self.text[ahead..].starts_with([' ', '\t']) {
                            ahead += 1;
                        }
                        if self.text[ahead..].starts_with('{') {
                            self.denominator = true;
                        } else {
                            // No denominator: close the parenthesis around the fraction too.
                            self.out.push(Token {
                                kind: T::RParen,
                                span: Span::new(self.base + self.pos, self.base + self.pos),
                            });
                        }
                    }
                    Some((depth, true)) if depth == self.braces => {
                        self.fracs.pop();
                        self.out.push(Token {
                            kind: T::RParen,
                            span: Span::new(self.base + self.pos, self.base + self.pos),
                        });
                    }
                    _ => {}
                }
                self.braces -= 1;
                T::RParen
            }
            '{' | '}' => T::Error(format!(
                "unexpected `{c}`; write a vector as `[a, b, c]` and group with `( )`"
            )),
            '≤' => T::Le,
            '≥' => T::Ge,
            '<' | '>' => {
                if self.peek() == Some('=') {
                    self.bump();
                    if c == '<' {
                        T::Le
                    } else {
                        T::Ge
                    }
                } else if c == '<' {
                    T::Lt
                } else {
                    T::Gt
                }
            }
            '≈' => T::Error(
                "`≈` is not a relation; write `=` for an exact identity or `~` for equality up to sign"
                    .into(),
            ),
            ';' => T::Error("unexpected `;`; a statement ends at the end of its line".into()),
            '_' => T::Error("unexpected `_`; a name starts with a letter".into()),
            '.' if self.peek().is_some_and(|c| c.is_ascii_digit()) => {
                T::Error("write a decimal with a leading digit: `0.5`, not `.5`".into())
            }
            '.' => T::Error(
                "`.` is not an operator; write the dot product as `·` or `dot` (a decimal is written `0.5`)"
                    .into(),
            ),
            '”' => T::Error("unexpected closing quote `”`".into()),
            c if c.is_alphabetic() => T::Error(format!(
                "`{c}` is not a letter of the language; a name is written with the Latin letters `a`–`z`, `A`–`Z` and the Greek letters"
            )),
            _ => T::Error(format!("unexpected character `{}`", c.escape_debug())),
        }
    }

    fn string(&mut self, start: usize) {
        let open = self.bump();
        let close = if open == Some('“') { '”' } else { '"' };
        let mut text = String::new();
        loop {
            match self.peek() {
                None | Some('\n') => {
                    self.push(TokenKind::Error("unterminated string".into()), start);
                    return;
                }
                Some('\\') if matches!(self.peek2(), Some('"' | '\\' | '”')) => {
                    self.bump();
                    if let Some(c) = self.bump() {
                        text.push(c);
                    }
                }
                Some(c) if c == close => {
                    self.bump();
                    self.push(TokenKind::Str(text), start);
                    return;
                }
                Some(c) => {
                    self.bump();
                    text.push(c);
                }
            }
        }
    }

    fn digits(&mut self) -> &str {
        let start = self.pos;
        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
            self.bump();
        }
        self.text.get(start..self.pos).unwrap_or("")
    }

    fn number(&mut self, start: usize) {
        let int = self.digits().to_string();
        let mut frac = String::new();
        if self.peek() == Some('.') && self.peek2().is_some_and(|c| c.is_ascii_digit()) {
            self.bump();
            frac = self.digits().to_string();
        }
        let all = format!("{int}{frac}");
        let kind = match BigInt::parse_bytes(all.as_bytes(), 10) {
            Some(numer) => {
                let mut denom = BigInt::one();
                for _ in 0..frac.len() {
                    denom *= 10;
                }
                if denom.is_zero() {
                    TokenKind::Error("invalid number".into())
                } else {
                    TokenKind::Number(BigRational::new(numer, denom))
                }
            }
            None => TokenKind::Error("invalid number".into()),
        };
        self.push(kind, start);
    }

    /// A LaTeX command, its `\\` already read: a Greek letter is a name (`\\theta_1` is `θ_1`),
    /// `\\left` and `\\right` are nothing, `^\\circ` is `°`, a command with an equivalent is
    /// its token, and any other is an error that says what to write.
    fn latex(&mut self, start: usize) {
        let from = self.pos;
        while self.peek().is_some_and(|c| c.is_ascii_alphabetic()) {
            self.bump();
        }
        let cmd = self.text.get(from..self.pos).unwrap_or("").to_string();
        if let Some(greek) = letters::from_latex(&cmd) {
            self.name_from(start, greek.to_string());
            return;
        }
        if cmd == "left" || cmd == "right" {
            return;
        }
        if matches!(cmd.as_str(), "frac" | "dfrac" | "tfrac") {
            let after = self.pos;
            while self.peek().is_some_and(|c| c == ' ' || c == '\t') {
                self.bump();
            }
            if self.peek() != Some('{') {
                self.pos = after;
            } else {
                // The fraction in parentheses (empty ones: nobody wrote them), and its
                // numerator in its own.
                self.out.push(Token {
                    kind: TokenKind::LParen,
                    span: Span::new(self.base + start, self.base + start),
                });
                let at = self.pos;
                self.bump();
                self.braces += 1;
                self.fracs.push((self.braces, false));
                self.push(TokenKind::LParen, at);
                return;
            }
        }
        if cmd == "circ" {
            let caret = self
                .out
                .last()
                .filter(|t| t.kind == TokenKind::Caret && t.span.end == self.base + start)
                .map(|t| t.span.start - self.base);
            if let Some(at) = caret {
                self.out.pop();
                self.push(TokenKind::Degree, at);
                return;
            }
        }
        let kind = match latex_token(&cmd) {
            Some(kind) => kind,
            None => match latex_hint(&cmd) {
                Some(hint) => TokenKind::Error(format!(
                    "latex command `\\{cmd}` is not supported; write {hint}"
                )),
                None if cmd.is_empty() => TokenKind::Error("unexpected character `\\`".into()),
                None => TokenKind::Error(format!("latex command `\\{cmd}` is not supported")),
            },
        };
        self.push(kind, start);
    }

    fn name(&mut self, start: usize) {
        self.name_from(start, String::new());
    }

    /// A name that begins with `head` (already read, from `start`; a Greek letter written as a
    /// LaTeX command) and continues at the current position.
    fn name_from(&mut self, start: usize, head: String) {
        let from = self.pos;
        while self.peek().is_some_and(is_name_char) {
            self.bump();
        }
        let mut name = head + self.text.get(from..self.pos).unwrap_or("");
        // Subscripts: `_` followed by letters or digits, possibly several (`quat_from_matrix`).
        while self.peek() == Some('_') {
            if !self.peek2().is_some_and(is_name_char) {
                self.bump();
                let msg = format!("expected a subscript after `{name}_`");
                self.push(TokenKind::Error(msg), start);
                return;
            }
            self.bump();
            name.push('_');
            while let Some(c) = self.peek().filter(|&c| is_name_char(c)) {
                self.bump();
                name.push(c);
            }
        }
        // Unicode subscript digits: `θ₁` is `θ_1`.
        if self.peek().and_then(sub_digit).is_some() {
            if !name.contains('_') {
                name.push('_');
            }
            while let Some(d) = self.peek().and_then(sub_digit) {
                self.bump();
                name.push(d);
            }
        }
        // Primes: `p'`, `q''`.
        while self.peek() == Some('\'') {
            self.bump();
            name.push('\'');
        }
        let kind = if let Some(kw) = Keyword::from_word(&name) {
            TokenKind::Keyword(kw)
        } else if name == "pi" {
            TokenKind::Pi
        } else if name == "deg" {
            TokenKind::Degree
        } else {
            TokenKind::Name(normalize_name(&name))
        };
        self.push(kind, start);
    }

    fn superscript(&mut self, start: usize) {
        let negative = self.peek() == Some('⁻');
        if negative {
            self.bump();
        }
        let mut value: Option<i64> = Some(0);
        let mut any = false;
        while let Some(d) = self.peek().and_then(sup_digit) {
            self.bump();
            any = true;
            value = value
                .and_then(|v| v.checked_mul(10))
                .and_then(|v| v.checked_add(i64::from(d)));
        }
        let kind = match (any, value) {
            (false, _) => TokenKind::Error("expected superscript digits after `⁻`".into()),
            (true, None) => TokenKind::Error("exponent is too large".into()),
            (true, Some(v)) => TokenKind::Sup(if negative { -v } else { v }),
        };
        self.push(kind, start);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every character there is: a name starts with it exactly when it is a letter of the
    /// language, and then it has a LaTeX form (so no writer meets a letter it cannot set).
    #[test]
    fn the_letters_of_names_are_the_letters_table() {
        let mut accepted = Vec::new();
        for c in (0..=0x10FFFF_u32).filter_map(char::from_u32) {
            if is_name_start(c) {
                accepted.push(c);
                assert!(letters::latex(c).is_some(), "{c:?} has no LaTeX form");
            }
        }
        let table: Vec<char> = letters::letters().collect();
        accepted.sort_unstable();
        let mut sorted = table.clone();
        sorted.sort_unstable();
        assert_eq!(accepted, sorted);
        for c in table {
            let toks = lex(&format!("{c}"));
            assert!(
                matches!(toks.as_slice(), [Token { kind: TokenKind::Name(n), .. }] if *n == c.to_string()),
                "{c}: {toks:?}"
            );
        }
    }

    #[test]
    fn other_letters_are_errors_that_say_which_letters_names_use() {
        for s in ["ℓ", "é", "ж", "ϐ", "xⁿ"] {
            let toks = lex(s);
            let msg = toks.iter().find_map(|t| match &t.kind {
                TokenKind::Error(m) => Some(m.clone()),
                _ => None,
            });
            assert!(
                msg.as_deref()
                    .is_some_and(|m| m.contains("is not a letter of the language")),
                "{s}: {toks:?}"
            );
        }
        // `π` and `ᵀ` keep their tokens.
        assert_eq!(lex("π")[0].kind, TokenKind::Pi);
        assert_eq!(lex("Mᵀ")[1].kind, TokenKind::SupT);
    }

    #[test]
    fn greek_latex_commands_are_the_letters() {
        let name = |s: &str| match lex(s).first().map(|t| &t.kind) {
            Some(TokenKind::Name(n)) => n.clone(),
            other => panic!("{s}: {other:?}"),
        };
        assert_eq!(name("\\vartheta_1"), "ϑ_1");
        assert_eq!(name("\\Gamma"), "Γ");
        assert_eq!(name("\\varsigma"), "ς");
        assert_eq!(name("\\phi"), "φ");
        assert_eq!(name("\\varphi"), "φ");
        assert_eq!(name("\\epsilon"), "ε");
        assert_eq!(name("\\theta"), "θ");
    }
}
