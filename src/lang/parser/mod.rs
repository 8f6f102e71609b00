//! The parser: tokens to the syntax tree, with every diagnostic.
//!
//! **The parser never fails.** It works line by line: one statement per line, a claim
//! continuing over the following lines that begin with a relation or `with` (blank and
//! comment lines in between are skipped). A line with a syntax error produces one
//! diagnostic and is left out of the tree (inside a chain it becomes
//! [`ChainItem::Invalid`]); parsing resumes on the next line.
//!
//! Expression precedence, loosest first: `+ -`; juxtaposition and `/` (left-associative, one
//! level); unary `-`; `·` and `×` (left-associative); `^` and superscripts; postfix `*`
//! (postfix operators apply left to right). A function written without parentheses takes the
//! next atom with its postfix operators (`cos θ p_v` is `(cos θ) p_v`, `sin 45°` is
//! `sin(45°)`, `sin θ/2` is `(sin θ)/2`).

mod cond;
mod expr;
mod figure;
mod stmt;

use super::ast::*;
use super::diag::{Diagnostic, Span};
use super::lexer::{lex_at, normalize_name, Token, TokenKind};
use expr::rel_of;
use stmt::{Chain, FileParser};

/// The deepest nesting of parentheses, bars, unary minus and functions that the parser
/// accepts; deeper input is an error rather than a stack overflow.
pub const MAX_DEPTH: usize = 100;

/// The most tokens one line may hold; longer lines are an error rather than a risk of deep
/// recursion in later passes over very long operator chains.
pub const MAX_LINE_TOKENS: usize = 2000;

type PResult<T> = Result<T, Diagnostic>;

/// Parses a proof file. Returns every statement that parsed and every diagnostic, sorted by
/// position.
pub fn parse(src: &str) -> (File, Vec<Diagnostic>) {
    let mut p = FileParser {
        src,
        stmts: Vec::new(),
        diags: Vec::new(),
        chain: Chain::None,
        fns: Default::default(),
    };
    let mut offset = 0;
    for (i, raw) in src.split('\n').enumerate() {
        let text = raw.strip_suffix('\r').unwrap_or(raw);
        p.line(text, offset, i + 1);
        offset += raw.len() + 1;
    }
    p.close_chain();
    p.diags.sort_by_key(|d| (d.span.start, d.span.end));
    (File { stmts: p.stmts }, p.diags)
}

/// Parses a single expression (on one line), for example the argument of `quatlab show`.
pub fn parse_expr(src: &str) -> (Option<Expr>, Vec<Diagnostic>) {
    let toks = lex_at(src, 0);
    if let Some(d) = token_error(&toks) {
        return (None, vec![d]);
    }
    if let Some(t) = toks.iter().find(|t| t.kind == TokenKind::Newline) {
        return (
            None,
            vec![Diagnostic::new(t.span, "expected a single line")],
        );
    }
    let mut lp = LineParser::new(src, &toks);
    let r = lp.expr().and_then(|e| lp.finish(e));
    let mut diags = std::mem::take(&mut lp.soft);
    match r {
        Ok(e) => (Some(e), diags),
        Err(d) => {
            diags.push(d);
            (None, diags)
        }
    }
}

/// Parses the prose math `src[span]`: one expression, or a chain of relations between
/// expressions (`|u| = 1`, `(p q)* = q* p*`), with the same syntax as in a proof. Line
/// breaks inside it count as spaces. Spans, of the result and of the diagnostics, are
/// offsets into `src`; bytes of `src[span]` that are not part of the math (the markers of an
/// enclosing block quote on a continuation line) must have been blanked to spaces.
pub fn parse_formula(src: &str, span: Span) -> (Option<Formula>, Vec<Diagnostic>) {
    let Some(text) = src.get(span.start..span.end) else {
        return (
            None,
            vec![Diagnostic::new(span, "the formula is not part of the text")],
        );
    };
    // In a proof `#` starts a comment; inside a formula it would silently cut it short.
    if let Some(i) = text.find('#') {
        let at = span.start + i;
        return (
            None,
            vec![Diagnostic::new(
                Span::new(at, at + 1),
                "`#` cannot stand in a formula (in a proof it starts a comment)",
            )],
        );
    }
    let mut toks = lex_at(text, span.start);
    toks.retain(|t| t.kind != TokenKind::Newline);
    if let Some(d) = token_error(&toks) {
        return (None, vec![d]);
    }
    if toks.is_empty() {
        return (None, vec![Diagnostic::new(span, "expected an expression")]);
    }
    let mut lp = LineParser::new(src, &toks);
    let r = (|| {
        let first = lp.expr()?;
        let mut rest = Vec::new();
        while let Some(rel) = lp.peek_kind().and_then(rel_of) {
            lp.bump();
            rest.push((rel, lp.expr()?));
        }
        lp.end()?;
        Ok(Formula { first, rest })
    })();
    let mut diags = std::mem::take(&mut lp.soft);
    match r {
        Ok(f) => (Some(f), diags),
        Err(d) => {
            diags.push(d);
            (None, diags)
        }
    }
}

/// The first lexer error of a line, or an over-long line.
fn token_error(toks: &[Token]) -> Option<Diagnostic> {
    let err = toks.iter().find_map(|t| match &t.kind {
        TokenKind::Error(m) => Some(Diagnostic::new(t.span, m.clone())),
        _ => None,
    });
    if err.is_some() {
        return err;
    }
    if toks.len() > MAX_LINE_TOKENS {
        let span = match (toks.first(), toks.last()) {
            (Some(a), Some(b)) => a.span.to(b.span),
            _ => Span::default(),
        };
        return Some(Diagnostic::new(
            span,
            format!("this line has more than {MAX_LINE_TOKENS} tokens; split it with `let`"),
        ));
    }
    None
}

/// Suggests how an undeclared name made of declared names was meant: `qp` with `q` and `p`
/// declared gives `q p`; `qp_v` gives `q p_v`, and `q_vp` gives `q_v p`. A part with a
/// subscript is accepted when it is declared itself or when its base is (`p_v` when `p` is
/// declared: a component or part). The split with the fewest parts wins. A name that is
/// itself declared, or that cannot be split into at least two parts, gives `None`.
pub fn suggest_split(name: &str, declared: &[&str]) -> Option<String> {
    if declared.contains(&name) {
        return None;
    }
    let chars: Vec<usize> = name.char_indices().map(|(o, _)| o).collect();
    let n = chars.len();
    if !(2..=64).contains(&n) {
        return None;
    }
    let offset = |i: usize| chars.get(i).copied().unwrap_or(name.len());
    let is_declared = |piece: &str| {
        let norm = normalize_name(piece);
        declared.iter().any(|d| *d == piece || *d == norm)
    };
    let acceptable = |piece: &str| {
        if piece.starts_with('_') || piece.ends_with('_') || piece.starts_with('\'') {
            return false;
        }
        is_declared(piece)
            || piece
                .split_once('_')
                .is_some_and(|(base, _)| is_declared(base))
    };
    // `best[i]` is the shortest split of the first `i` characters into acceptable parts.
    let mut best: Vec<Option<Vec<&str>>> = vec![None; n + 1];
    if let Some(b) = best.get_mut(0) {
        *b = Some(Vec::new());
    }
    for end in 1..=n {
        let mut choice: Option<Vec<&str>> = None;
        for start in 0..end {
            if start == 0 && end == n {
                continue;
            }
            let Some(Some(prefix)) = best.get(start) else {
                continue;
            };
            let Some(piece) = name.get(offset(start)..offset(end)) else {
                continue;
            };
            if acceptable(piece) && choice.as_ref().is_none_or(|c| prefix.len() + 1 < c.len()) {
                let mut v = prefix.clone();
                v.push(piece);
                choice = Some(v);
            }
        }
        if let Some(b) = best.get_mut(end) {
            *b = choice;
        }
    }
    let parts = best.pop().flatten()?;
    (parts.len() >= 2).then(|| parts.join(" "))
}

/// The Levenshtein distance of two short words, for "did you mean" hints.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev.get(j).copied().unwrap_or(0) + usize::from(ca != cb);
            let del = prev.get(j + 1).copied().unwrap_or(0) + 1;
            let ins = cur.get(j).copied().unwrap_or(0) + 1;
            cur.push(sub.min(del).min(ins));
        }
        prev = cur;
    }
    prev.last().copied().unwrap_or(0)
}

/// An open delimiter, innermost last; it decides whether a `|` closes or opens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Delim {
    Paren,
    Bracket,
    Bar,
    DoubleBar,
}

/// The parser of one line's tokens.
pub(super) struct LineParser<'t> {
    pub(super) src: &'t str,
    pub(super) toks: &'t [Token],
    pub(super) pos: usize,
    pub(super) depth: usize,
    pub(super) delims: Vec<Delim>,
    /// Errors that do not stop the line (an infix `*`, parsed as a product).
    pub(super) soft: Vec<Diagnostic>,
    /// The user functions defined before the line, with their arities.
    pub(super) fns: std::collections::HashMap<String, usize>,
}

impl<'t> LineParser<'t> {
    pub(super) fn new(src: &'t str, toks: &'t [Token]) -> LineParser<'t> {
        LineParser {
            src,
            toks,
            pos: 0,
            depth: 0,
            delims: Vec::new(),
            soft: Vec::new(),
            fns: Default::default(),
        }
    }

    // ----- Token access -----

    pub(super) fn peek(&self) -> Option<&'t Token> {
        self.toks.get(self.pos)
    }

    pub(super) fn peek_kind(&self) -> Option<&'t TokenKind> {
        self.peek().map(|t| &t.kind)
    }

    pub(super) fn nth(&self, n: usize) -> Option<&'t Token> {
        self.toks.get(self.pos + n)
    }

    pub(super) fn bump(&mut self) -> Option<&'t Token> {
        let t = self.toks.get(self.pos)?;
        self.pos += 1;
        Some(t)
    }

    pub(super) fn at(&self, kind: &TokenKind) -> bool {
        self.peek_kind() == Some(kind)
    }

    pub(super) fn prev(&self) -> Option<&'t Token> {
        self.pos.checked_sub(1).and_then(|i| self.toks.get(i))
    }

    /// The empty span just after the previous token: where something is missing.
    pub(super) fn missing_span(&self) -> Span {
        Span::point(self.prev().map_or(0, |t| t.span.end))
    }

    pub(super) fn text(&self, span: Span) -> &'t str {
        self.src.get(span.start..span.end).unwrap_or("")
    }

    /// Describes the current token for a message: "end of line", "a string" or `` `x` ``.
    pub(super) fn found(&self) -> String {
        match self.peek() {
            None => "end of line".to_string(),
            Some(Token {
                kind: TokenKind::Str(_),
                ..
            }) => "a string".to_string(),
            Some(t) => format!("`{}`", self.text(t.span)),
        }
    }

    /// An error at the current token (or just after the previous one at the end of a line).
    pub(super) fn error_here(&self, message: impl Into<String>) -> Diagnostic {
        let span = self.peek().map_or(self.missing_span(), |t| t.span);
        Diagnostic::new(span, message)
    }

    pub(super) fn expected_expr(&self) -> Diagnostic {
        match (self.peek(), self.prev()) {
            (None, Some(prev)) => Diagnostic::new(
                self.missing_span(),
                format!("expected an expression after `{}`", self.text(prev.span)),
            ),
            (None, None) => Diagnostic::new(self.missing_span(), "expected an expression"),
            (Some(_), _) => {
                self.error_here(format!("expected an expression, found {}", self.found()))
            }
        }
    }

    pub(super) fn innermost(&self) -> Option<Delim> {
        self.delims.last().copied()
    }

    /// Whether `tok` can start an operand of juxtaposition here. A `|` (or `‖`) closes the
    /// innermost norm when that norm was opened by the same bar, and opens a new one otherwise.
    pub(super) fn starts_operand(&self, tok: &Token) -> bool {
        match &tok.kind {
            TokenKind::Number(_)
            | TokenKind::Pi
            | TokenKind::Name(_)
            | TokenKind::LParen
            | TokenKind::LBracket
            | TokenKind::Sqrt => true,
            TokenKind::Bar => self.innermost() != Some(Delim::Bar),
            TokenKind::DoubleBar => self.innermost() != Some(Delim::DoubleBar),
            _ => false,
        }
    }

    pub(super) fn enter(&mut self) -> PResult<()> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error_here(format!(
                "expression nested too deeply (more than {MAX_DEPTH} levels)"
            )));
        }
        Ok(())
    }

    pub(super) fn leave(&mut self) {
        self.depth = self.depth.saturating_sub(1);
    }
}
