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

use super::ast::*;
use super::diag::{Diagnostic, Span};
use super::lexer::{lex_at, normalize_name, Keyword, Token, TokenKind};
use num_rational::BigRational;
use num_traits::ToPrimitive;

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

/// The state of the claim chain that the current line may continue.
enum Chain {
    /// No claim is open: a step line here is an error.
    None,
    /// A claim is open.
    Open {
        claim: Claim,
        span: Span,
        line: usize,
    },
    /// The claim line had a syntax error: later step lines are parsed for their own errors
    /// but belong to nothing.
    Poisoned,
}

struct FileParser<'s> {
    src: &'s str,
    stmts: Vec<Stmt>,
    diags: Vec<Diagnostic>,
    chain: Chain,
}

/// What a non-step line parsed to.
enum Parsed {
    Stmt(Stmt),
    Claim(Claim, Span),
}

impl FileParser<'_> {
    fn close_chain(&mut self) {
        let chain = std::mem::replace(&mut self.chain, Chain::None);
        if let Chain::Open { claim, span, line } = chain {
            let has_step = claim
                .items
                .iter()
                .any(|i| matches!(i, ChainItem::Step(_) | ChainItem::Invalid { .. }));
            if has_step {
                self.stmts.push(Stmt {
                    kind: StmtKind::Claim(claim),
                    span,
                    line,
                });
            } else {
                self.diags.push(Diagnostic::new(
                    claim.first.span,
                    "this claim has no steps; continue it on the next line with `= EXPR`, or write `claim A = B`",
                ));
            }
        }
    }

    fn line(&mut self, text: &str, start: usize, line: usize) {
        if let Some(meta) = meta_line(text, start, line) {
            self.close_chain();
            match meta {
                Ok(stmt) => self.stmts.push(stmt),
                Err(d) => self.diags.push(d),
            }
            return;
        }
        let toks = lex_at(text, start);
        let (Some(first), Some(last)) = (toks.first(), toks.last()) else {
            return;
        };
        let line_span = first.span.to(last.span);
        let first_kind = first.kind.clone();
        let first_span = first.span;
        // A line that starts with `==` is a misspelt step line, so it stays in the chain.
        let chain_line = matches!(
            first_kind,
            TokenKind::Eq
                | TokenKind::Ne
                | TokenKind::Tilde
                | TokenKind::Lt
                | TokenKind::Le
                | TokenKind::Gt
                | TokenKind::Ge
                | TokenKind::Keyword(Keyword::With)
        ) || (matches!(first_kind, TokenKind::Error(_))
            && self.src.get(first_span.start..first_span.end) == Some("=="));
        let is_claim = first_kind == TokenKind::Keyword(Keyword::Claim);
        if !chain_line {
            self.close_chain();
        }
        if let Some(d) = token_error(&toks) {
            self.diags.push(d);
            if chain_line {
                if let Chain::Open { claim, span, .. } = &mut self.chain {
                    claim.items.push(ChainItem::Invalid {
                        span: line_span,
                        line,
                    });
                    *span = span.to(line_span);
                }
            } else if is_claim {
                self.chain = Chain::Poisoned;
            }
            return;
        }
        let mut lp = LineParser::new(self.src, &toks);
        if chain_line {
            if matches!(self.chain, Chain::None) {
                let msg = if first_kind == TokenKind::Keyword(Keyword::With) {
                    "a `with` line must follow a `claim`"
                } else {
                    "a step line must follow a `claim` (or another step)"
                };
                self.diags.push(Diagnostic::new(first_span, msg));
                return;
            }
            let item = lp.chain_item(line, line_span);
            self.diags.append(&mut lp.soft);
            let item = match item {
                Ok(item) => item,
                Err(d) => {
                    self.diags.push(d);
                    ChainItem::Invalid {
                        span: line_span,
                        line,
                    }
                }
            };
            if let Chain::Open { claim, span, .. } = &mut self.chain {
                claim.items.push(item);
                *span = span.to(line_span);
            }
            return;
        }
        let parsed = lp.statement(line, line_span);
        self.diags.append(&mut lp.soft);
        match parsed {
            Ok(Parsed::Stmt(stmt)) => self.stmts.push(stmt),
            Ok(Parsed::Claim(claim, span)) => {
                self.chain = Chain::Open { claim, span, line };
            }
            Err(d) => {
                self.diags.push(d);
                if is_claim {
                    self.chain = Chain::Poisoned;
                }
            }
        }
    }
}

/// Recognises `title: TEXT`, `source: TEXT` and `section: TEXT`. The text runs to the end of
/// the line or to a `#` outside double quotes; it is trimmed, and a text that is one quoted
/// string is unquoted.
fn meta_line(text: &str, start: usize, line: usize) -> Option<PResult<Stmt>> {
    let indent = text.len() - text.trim_start().len();
    let t = text.get(indent..)?;
    for key in [MetaKey::Title, MetaKey::Source, MetaKey::Section] {
        let Some(rest) = t.strip_prefix(key.as_str()) else {
            continue;
        };
        let after = rest.trim_start();
        let Some(value) = after.strip_prefix(':') else {
            continue;
        };
        let key_start = start + indent;
        let key_span = Span::new(key_start, key_start + key.as_str().len());
        let value_start = key_start + key.as_str().len() + (rest.len() - after.len()) + 1;
        let mut in_quote = false;
        let mut cut = value.len();
        for (i, c) in value.char_indices() {
            if c == '"' {
                in_quote = !in_quote;
            } else if c == '#' && !in_quote {
                cut = i;
                break;
            }
        }
        let v = value.get(..cut).unwrap_or("");
        let lead = v.len() - v.trim_start().len();
        let trimmed = v.trim();
        if trimmed.is_empty() {
            return Some(Err(Diagnostic::new(
                key_span,
                format!("expected text after `{}:`", key.as_str()),
            )));
        }
        let unquoted = trimmed
            .strip_prefix('"')
            .and_then(|s| s.strip_suffix('"'))
            .filter(|s| !s.contains('"'))
            .unwrap_or(trimmed);
        return Some(Ok(Stmt {
            kind: StmtKind::Meta(Meta {
                key,
                text: unquoted.to_string(),
            }),
            span: Span::new(key_start, value_start + lead + trimmed.len()),
            line,
        }));
    }
    None
}

/// An open delimiter, innermost last; it decides whether a `|` closes or opens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Delim {
    Paren,
    Bracket,
    Bar,
    DoubleBar,
}

/// The parser of one line's tokens.
struct LineParser<'t> {
    src: &'t str,
    toks: &'t [Token],
    pos: usize,
    depth: usize,
    delims: Vec<Delim>,
    /// Errors that do not stop the line (an infix `*`, parsed as a product).
    soft: Vec<Diagnostic>,
}

fn unit_of(name: &str) -> Option<QuatUnit> {
    match name {
        "i" => Some(QuatUnit::I),
        "j" => Some(QuatUnit::J),
        "k" => Some(QuatUnit::K),
        _ => None,
    }
}

fn rel_of(kind: &TokenKind) -> Option<Rel> {
    match kind {
        TokenKind::Eq => Some(Rel::Eq),
        TokenKind::Ne => Some(Rel::Ne),
        TokenKind::Tilde => Some(Rel::Sim),
        TokenKind::Lt => Some(Rel::Lt),
        TokenKind::Le => Some(Rel::Le),
        TokenKind::Gt => Some(Rel::Gt),
        TokenKind::Ge => Some(Rel::Ge),
        _ => None,
    }
}

fn boxed(e: Expr) -> Box<Expr> {
    Box::new(e)
}

impl<'t> LineParser<'t> {
    fn new(src: &'t str, toks: &'t [Token]) -> LineParser<'t> {
        LineParser {
            src,
            toks,
            pos: 0,
            depth: 0,
            delims: Vec::new(),
            soft: Vec::new(),
        }
    }

    // ----- Token access -----

    fn peek(&self) -> Option<&'t Token> {
        self.toks.get(self.pos)
    }

    fn peek_kind(&self) -> Option<&'t TokenKind> {
        self.peek().map(|t| &t.kind)
    }

    fn nth(&self, n: usize) -> Option<&'t Token> {
        self.toks.get(self.pos + n)
    }

    fn bump(&mut self) -> Option<&'t Token> {
        let t = self.toks.get(self.pos)?;
        self.pos += 1;
        Some(t)
    }

    fn at(&self, kind: &TokenKind) -> bool {
        self.peek_kind() == Some(kind)
    }

    fn prev(&self) -> Option<&'t Token> {
        self.pos.checked_sub(1).and_then(|i| self.toks.get(i))
    }

    /// The empty span just after the previous token: where something is missing.
    fn missing_span(&self) -> Span {
        Span::point(self.prev().map_or(0, |t| t.span.end))
    }

    fn text(&self, span: Span) -> &'t str {
        self.src.get(span.start..span.end).unwrap_or("")
    }

    /// Describes the current token for a message: "end of line", "a string" or `` `x` ``.
    fn found(&self) -> String {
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
    fn error_here(&self, message: impl Into<String>) -> Diagnostic {
        let span = self.peek().map_or(self.missing_span(), |t| t.span);
        Diagnostic::new(span, message)
    }

    fn expected_expr(&self) -> Diagnostic {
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

    fn innermost(&self) -> Option<Delim> {
        self.delims.last().copied()
    }

    /// Whether `tok` can start an operand of juxtaposition here. A `|` (or `‖`) closes the
    /// innermost norm when that norm was opened by the same bar, and opens a new one otherwise.
    fn starts_operand(&self, tok: &Token) -> bool {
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

    fn enter(&mut self) -> PResult<()> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error_here(format!(
                "expression nested too deeply (more than {MAX_DEPTH} levels)"
            )));
        }
        Ok(())
    }

    fn leave(&mut self) {
        self.depth = self.depth.saturating_sub(1);
    }

    // ----- Statements -----

    fn statement(&mut self, line: usize, line_span: Span) -> PResult<Parsed> {
        let Some(first) = self.peek() else {
            return Err(self.expected_expr());
        };
        let stmt = |kind| {
            Ok(Parsed::Stmt(Stmt {
                kind,
                span: line_span,
                line,
            }))
        };
        match &first.kind {
            TokenKind::Keyword(Keyword::Let) => {
                self.bump();
                let name = self.ident("defined with `let`")?;
                if !self.at(&TokenKind::Eq) {
                    return Err(self.error_here(format!(
                        "expected `=` after `let {}`, found {}",
                        name.name,
                        self.found()
                    )));
                }
                self.bump();
                let value = self.expr()?;
                let value = self.finish(value)?;
                stmt(StmtKind::Let(Let { name, value }))
            }
            TokenKind::Keyword(Keyword::Assume) => {
                self.bump();
                let a = self.assume()?;
                stmt(StmtKind::Assume(a))
            }
            TokenKind::Keyword(Keyword::Show) => {
                self.bump();
                let e = self.expr()?;
                let e = self.finish(e)?;
                stmt(StmtKind::Show(e))
            }
            TokenKind::Keyword(Keyword::Claim) => {
                self.bump();
                let first = self.expr()?;
                let mut items = Vec::new();
                if let Some(rel) = self.peek_kind().and_then(rel_of) {
                    let step = self.step(rel, line)?;
                    items.push(ChainItem::Step(step));
                } else {
                    self.reject_notes()?;
                    self.end()?;
                }
                Ok(Parsed::Claim(Claim { first, items }, line_span))
            }
            TokenKind::Keyword(kw @ (Keyword::By | Keyword::Erratum)) => Err(Diagnostic::new(
                first.span,
                format!(
                    "`{}` belongs at the end of a step: `= EXPR {} \"…\"`",
                    kw.as_str(),
                    kw.as_str()
                ),
            )),
            TokenKind::Name(word) => {
                if let Some(kind) = DeclKind::from_keyword(word) {
                    self.bump();
                    return self.decl(kind).and_then(stmt);
                }
                if ["title", "source", "section"].contains(&word.as_str()) {
                    return Err(Diagnostic::new(
                        first.span,
                        format!("expected `:` after `{word}`, as in `{word}: TEXT`"),
                    ));
                }
                if matches!(self.nth(1).map(|t| &t.kind), Some(TokenKind::Colon)) {
                    return Err(Diagnostic::new(
                        first.span,
                        format!(
                            "unknown metadata `{word}:`; expected `title:`, `source:` or `section:`"
                        ),
                    ));
                }
                let keywords = [
                    "claim",
                    "show",
                    "let",
                    "assume",
                    "scalar",
                    "vector",
                    "quaternion",
                    "angle",
                    "matrix",
                    "title",
                    "source",
                    "section",
                ];
                let close = keywords
                    .iter()
                    .filter(|k| word.chars().count() >= 3 && edit_distance(word, k) <= 2)
                    .min_by_key(|k| edit_distance(word, k));
                let msg = match close {
                    Some(k) => format!("unknown statement `{word}`; did you mean `{k}`?"),
                    None => format!(
                        "unknown statement `{word}`; a line starts with `claim`, `show`, `let`, `assume`, a declaration (`scalar`, `vector`, `quaternion`, `angle`) or `title:`"
                    ),
                };
                Err(Diagnostic::new(first.span, msg))
            }
            _ => Err(self.error_here(format!(
                "expected a statement such as `claim` or `show`, found {}",
                self.found()
            ))),
        }
    }

    fn decl(&mut self, kind: DeclKind) -> PResult<StmtKind> {
        let what = format!("declared as a {}", kind.keyword());
        let mut names = vec![self.ident(&what)?];
        loop {
            match self.peek_kind() {
                None => break,
                Some(TokenKind::Comma) => {
                    self.bump();
                    names.push(self.ident(&what)?);
                }
                Some(TokenKind::Name(_)) => {
                    return Err(self.error_here("expected `,` between declared names"));
                }
                Some(_) => {
                    return Err(self.error_here(format!(
                        "expected `,` or the end of the line, found {}",
                        self.found()
                    )));
                }
            }
        }
        Ok(StmtKind::Decl(Decl { kind, names }))
    }

    /// A name that a statement introduces; builtin and reserved names are rejected.
    fn ident(&mut self, what: &str) -> PResult<Ident> {
        let Some(tok) = self.peek() else {
            return Err(self.error_here(format!("expected a name to be {what}")));
        };
        let msg = match &tok.kind {
            TokenKind::Name(name) => {
                if Func::from_name(name).is_some() {
                    format!("`{name}` is a builtin function and cannot be {what}")
                } else if unit_of(name).is_some() {
                    format!("`{name}` is a quaternion unit and cannot be {what}")
                } else {
                    self.bump();
                    return Ok(Ident {
                        name: name.clone(),
                        span: tok.span,
                    });
                }
            }
            TokenKind::Pi => format!("`{}` is reserved and cannot be {what}", self.text(tok.span)),
            TokenKind::Keyword(kw) => {
                format!("`{}` is a keyword and cannot be {what}", kw.as_str())
            }
            _ => format!("expected a name to be {what}, found {}", self.found()),
        };
        Err(Diagnostic::new(tok.span, msg))
    }

    fn assume(&mut self) -> PResult<Assume> {
        let lhs = self.expr()?;
        let Some(rel_tok) = self.peek() else {
            return Err(self.error_here(
                "expected a relation: an assumption is `SYM = EXPR`, `|x| = 1`, `EXPR ≠ 0` or `A ≥ B`",
            ));
        };
        let rel = match rel_of(&rel_tok.kind) {
            Some(Rel::Sim) => {
                return Err(Diagnostic::new(
                    rel_tok.span,
                    "an assumption uses `=`, `≠`, `<`, `≤`, `>` or `≥`, not `~`",
                ))
            }
            Some(rel) => rel,
            None => {
                return Err(self.error_here(format!(
                    "expected `=` or `≠` in the assumption, found {}",
                    self.found()
                )))
            }
        };
        self.bump();
        let rhs = self.expr()?;
        let rhs = self.finish(rhs)?;
        let span = lhs.span.to(rhs.span);
        let is_num = |e: &Expr, v: i64| matches!(&e.kind, ExprKind::Number(n) if *n == BigRational::from_integer(v.into()));
        match rel {
            Rel::Lt | Rel::Le | Rel::Gt | Rel::Ge => {
                let (pos, neg) = if matches!(rel, Rel::Gt | Rel::Ge) {
                    (lhs, rhs)
                } else {
                    (rhs, lhs)
                };
                let strict = matches!(rel, Rel::Lt | Rel::Gt);
                if is_num(&neg, 0) {
                    return Ok(Assume::Order { expr: pos, strict });
                }
                let expr = Expr::new(
                    ExprKind::Binary {
                        op: BinOp::Sub,
                        lhs: boxed(pos),
                        rhs: boxed(neg),
                    },
                    span,
                );
                Ok(Assume::Order { expr, strict })
            }
            Rel::Ne => {
                if is_num(&rhs, 0) {
                    Ok(Assume::NonZero { expr: lhs })
                } else {
                    let expr = Expr::new(
                        ExprKind::Binary {
                            op: BinOp::Sub,
                            lhs: boxed(lhs),
                            rhs: boxed(rhs),
                        },
                        span,
                    );
                    Ok(Assume::NonZero { expr })
                }
            }
            _ => {
                if let ExprKind::Name(name) = lhs.kind {
                    return Ok(Assume::Subst(Subst {
                        target: Ident {
                            name,
                            span: lhs.span,
                        },
                        value: rhs,
                        span,
                    }));
                }
                match norm_inside(lhs) {
                    Ok(arg) if is_num(&rhs, 1) => Ok(Assume::Unit { arg }),
                    Ok(_) => Err(Diagnostic::new(
                        rhs.span,
                        "a unit constraint is `|x| = 1`; other norms are not supported",
                    )),
                    Err(lhs_span) => Err(Diagnostic::new(
                        lhs_span,
                        "an assumption is `SYM = EXPR`, `|x| = 1` or `EXPR ≠ 0`; this left side is not a symbol",
                    )),
                }
            }
        }
    }

    /// A step line or a `with` line.
    fn chain_item(&mut self, line: usize, line_span: Span) -> PResult<ChainItem> {
        if self.at(&TokenKind::Keyword(Keyword::With)) {
            self.bump();
            let mut substs = vec![self.subst()?];
            loop {
                match self.peek_kind() {
                    None => break,
                    Some(TokenKind::Comma) => {
                        self.bump();
                        substs.push(self.subst()?);
                    }
                    Some(_) => {
                        return Err(self.error_here(format!(
                            "expected `,` between substitutions, found {}",
                            self.found()
                        )))
                    }
                }
            }
            return Ok(ChainItem::With(With {
                substs,
                span: line_span,
                line,
            }));
        }
        let rel = self.peek_kind().and_then(rel_of);
        match rel {
            Some(rel) => Ok(ChainItem::Step(self.step(rel, line)?)),
            None => Err(self.error_here("expected a relation `=`, `≠` or `~`")),
        }
    }

    /// `REL EXPR [by "…"] [erratum "…"]` to the end of the line; the relation is current.
    fn step(&mut self, rel: Rel, line: usize) -> PResult<Step> {
        let rel_span = self.bump().map_or(self.missing_span(), |t| t.span);
        let expr = self.expr()?;
        let mut by = None;
        let mut erratum = None;
        while let Some(Token {
            kind: TokenKind::Keyword(kw @ (Keyword::By | Keyword::Erratum)),
            span,
        }) = self.peek()
        {
            self.bump();
            let slot = if *kw == Keyword::By {
                &mut by
            } else {
                &mut erratum
            };
            if slot.is_some() {
                return Err(Diagnostic::new(
                    *span,
                    format!("a step has at most one `{}`", kw.as_str()),
                ));
            }
            match self.peek() {
                Some(Token {
                    kind: TokenKind::Str(text),
                    span: s,
                }) => {
                    self.bump();
                    *slot = Some(Note {
                        text: text.clone(),
                        span: *s,
                    });
                }
                _ => {
                    return Err(self.error_here(format!(
                        "expected a string after `{}`, as in `{} \"…\"`, found {}",
                        kw.as_str(),
                        kw.as_str(),
                        self.found()
                    )))
                }
            }
        }
        self.end()?;
        let end = self.prev().map_or(rel_span.end, |t| t.span.end);
        Ok(Step {
            rel,
            rel_span,
            expr,
            by,
            erratum,
            span: Span::new(rel_span.start, end),
            line,
        })
    }

    /// `TARGET = EXPR`.
    fn subst(&mut self) -> PResult<Subst> {
        let lhs = self.expr()?;
        let target =
            match lhs.kind {
                ExprKind::Name(name) => Ident {
                    name,
                    span: lhs.span,
                },
                _ => return Err(Diagnostic::new(
                    lhs.span,
                    "a substitution replaces a name: write `NAME = EXPR`, as in `q_w = cos(θ/2)`",
                )),
            };
        if !self.at(&TokenKind::Eq) {
            return Err(self.error_here(format!(
                "expected `=` after `{}` in the substitution, found {}",
                target.name,
                self.found()
            )));
        }
        self.bump();
        let value = self.expr()?;
        let span = target.span.to(value.span);
        Ok(Subst {
            target,
            value,
            span,
        })
    }

    /// Rejects `by`/`erratum` where no step precedes them.
    fn reject_notes(&self) -> PResult<()> {
        if let Some(Token {
            kind: TokenKind::Keyword(kw @ (Keyword::By | Keyword::Erratum)),
            span,
        }) = self.peek()
        {
            return Err(Diagnostic::new(
                *span,
                format!(
                    "`{}` belongs to a step: `= EXPR {} \"…\"`",
                    kw.as_str(),
                    kw.as_str()
                ),
            ));
        }
        Ok(())
    }

    /// Requires the end of the line and returns `e`.
    fn finish(&mut self, e: Expr) -> PResult<Expr> {
        self.reject_notes()?;
        self.end()?;
        Ok(e)
    }

    /// Requires the end of the line.
    fn end(&self) -> PResult<()> {
        let Some(tok) = self.peek() else {
            return Ok(());
        };
        let t = self.text(tok.span);
        let msg = match &tok.kind {
            TokenKind::RParen | TokenKind::RBracket => format!("unmatched `{t}`"),
            TokenKind::Bar | TokenKind::DoubleBar => format!("unmatched `{t}`"),
            TokenKind::Eq
            | TokenKind::Ne
            | TokenKind::Tilde
            | TokenKind::Lt
            | TokenKind::Le
            | TokenKind::Gt
            | TokenKind::Ge => format!(
                "unexpected `{t}`: a line holds one relation; start the next step on its own line"
            ),
            TokenKind::Comma => "unexpected `,`; commas separate entries inside `( )` and `[ ]` and substitutions after `with`".to_string(),
            TokenKind::Str(_) => "unexpected string; a justification is written `by \"…\"`".to_string(),
            TokenKind::Keyword(kw) => format!(
                "unexpected `{}`; a statement starts its own line",
                kw.as_str()
            ),
            _ => format!("unexpected `{t}`"),
        };
        Err(Diagnostic::new(tok.span, msg))
    }

    // ----- Expressions -----

    /// `+ -`, the loosest level.
    fn expr(&mut self) -> PResult<Expr> {
        self.enter()?;
        let mut lhs = self.term()?;
        loop {
            let op = match self.peek_kind() {
                Some(TokenKind::Plus) => BinOp::Add,
                Some(TokenKind::Minus) => BinOp::Sub,
                _ => break,
            };
            self.bump();
            let rhs = self.term()?;
            lhs = binary(op, lhs, rhs);
        }
        self.leave();
        Ok(lhs)
    }

    /// Juxtaposition and `/`, one left-associative level.
    fn term(&mut self) -> PResult<Expr> {
        let mut lhs = self.unary()?;
        while let Some(tok) = self.peek() {
            if tok.kind == TokenKind::Slash {
                self.bump();
                let rhs = self.unary()?;
                lhs = binary(BinOp::Div, lhs, rhs);
            } else if self.starts_operand(tok) {
                let rhs = self.dotcross()?;
                lhs = binary(BinOp::Mul, lhs, rhs);
            } else {
                break;
            }
        }
        Ok(lhs)
    }

    /// Unary minus.
    fn unary(&mut self) -> PResult<Expr> {
        let Some(tok) = self.peek() else {
            return Err(self.expected_expr());
        };
        if tok.kind == TokenKind::Minus {
            self.enter()?;
            self.bump();
            let operand = self.unary()?;
            self.leave();
            let span = tok.span.to(operand.span);
            return Ok(Expr::new(ExprKind::Neg(boxed(operand)), span));
        }
        self.dotcross()
    }

    /// The infix `·`/`dot` or `×`/`cross` at the current token, if any. A `dot` or `cross`
    /// immediately followed by `(` is a function call, not an operator.
    fn infix_dotcross(&self) -> Option<BinOp> {
        let tok = self.peek()?;
        let name_op = |op| {
            let call = matches!(self.nth(1), Some(n) if n.kind == TokenKind::LParen && n.span.start == tok.span.end);
            (!call).then_some(op)
        };
        match &tok.kind {
            TokenKind::Dot => Some(BinOp::Dot),
            TokenKind::Cross => Some(BinOp::Cross),
            TokenKind::Name(n) if n == "dot" => name_op(BinOp::Dot),
            TokenKind::Name(n) if n == "cross" => name_op(BinOp::Cross),
            _ => None,
        }
    }

    /// `·` and `×`, left-associative. The right operand may carry a unary minus
    /// (`a × -b` is `a × (-b)`).
    fn dotcross(&mut self) -> PResult<Expr> {
        let mut lhs = self.postfix()?;
        while let Some(op) = self.infix_dotcross() {
            self.bump();
            let rhs = self.signed_postfix()?;
            lhs = binary(op, lhs, rhs);
        }
        Ok(lhs)
    }

    /// A postfix-level operand with an optional leading minus.
    fn signed_postfix(&mut self) -> PResult<Expr> {
        match self.peek() {
            Some(tok) if tok.kind == TokenKind::Minus => {
                self.enter()?;
                self.bump();
                let operand = self.signed_postfix()?;
                self.leave();
                let span = tok.span.to(operand.span);
                Ok(Expr::new(ExprKind::Neg(boxed(operand)), span))
            }
            _ => self.postfix(),
        }
    }

    /// An atom followed by postfix operators: `^n`, `^T`, superscripts, `*`, `°`, `[r, c]`.
    fn postfix(&mut self) -> PResult<Expr> {
        let mut e = self.primary()?;
        while let Some(tok) = self.peek() {
            let start = e.span;
            match &tok.kind {
                TokenKind::Star => {
                    // A run of adjacent stars is read at once: `q**` is a double conjugate,
                    // `x**2` an attempt at a power.
                    let mut run = 1;
                    while let (Some(a), Some(b)) = (self.nth(run - 1), self.nth(run)) {
                        if b.kind != TokenKind::Star || b.span.start != a.span.end {
                            break;
                        }
                        run += 1;
                    }
                    let last = self.nth(run - 1).map_or(tok.span, |t| t.span);
                    let next = self.nth(run);
                    let next_operand = next.is_some_and(|n| self.starts_operand(n));
                    let attached_before = tok.span.start == e.span.end;
                    let attached_after = next.is_some_and(|n| n.span.start == last.end);
                    if next_operand && (!attached_before || attached_after) {
                        let msg = if run >= 2 {
                            "`**` is not a power; write `x^2` or `x²`"
                        } else {
                            "`*` is the conjugate; write a product by juxtaposition: `a b`"
                        };
                        self.soft.push(Diagnostic::new(tok.span.to(last), msg));
                        self.pos += run;
                        break;
                    }
                    for _ in 0..run {
                        if let Some(star) = self.bump() {
                            e = Expr::new(ExprKind::Conj(boxed(e)), start.to(star.span));
                        }
                    }
                }
                TokenKind::Caret => {
                    self.bump();
                    if let Some(t) = self
                        .peek()
                        .filter(|t| t.kind == TokenKind::Name("T".into()))
                    {
                        self.bump();
                        e = Expr::new(ExprKind::Transpose(boxed(e)), start.to(t.span));
                    } else {
                        let (exp, span) = self.int_exponent()?;
                        e = Expr::new(
                            ExprKind::Pow {
                                base: boxed(e),
                                exp,
                            },
                            start.to(span),
                        );
                    }
                }
                TokenKind::Sup(n) => {
                    self.bump();
                    let (exp, span) = self.exponent_tail(*n, tok.span)?;
                    e = Expr::new(
                        ExprKind::Pow {
                            base: boxed(e),
                            exp,
                        },
                        start.to(span),
                    );
                }
                TokenKind::SupT => {
                    self.bump();
                    e = Expr::new(ExprKind::Transpose(boxed(e)), start.to(tok.span));
                }
                TokenKind::Degree => {
                    self.bump();
                    e = Expr::new(ExprKind::Degrees(boxed(e)), start.to(tok.span));
                }
                TokenKind::LBracket if tok.span.start == e.span.end => {
                    self.bump();
                    let (indices, close) = self.list(Delim::Bracket, tok.span)?;
                    if indices.is_empty() || indices.len() > 2 {
                        return Err(Diagnostic::new(
                            tok.span.to(close),
                            format!(
                                "an index is `M[r, c]` or `v[i]`, found {} indices",
                                indices.len()
                            ),
                        ));
                    }
                    e = Expr::new(
                        ExprKind::Index {
                            base: boxed(e),
                            indices,
                        },
                        start.to(close),
                    );
                }
                _ => break,
            }
        }
        Ok(e)
    }

    /// An integer exponent after `^`: `2`, `-1`, `(-1)`, or a tower of them. `^` groups from
    /// the right, so `2^3^2` is `2^(3^2) = 2^9`, and the exponent of an exponent is folded to
    /// its integer value here (`3^2` is 9); a unary minus is looser than `^`, so `x^-1^2` is
    /// `x^(-(1^2))`. Superscripts continue a tower like `^` does: `x^3²` is `x^9`.
    fn int_exponent(&mut self) -> PResult<(i64, Span)> {
        self.enter()?;
        let r = self.int_exponent_inner();
        self.leave();
        r
    }

    fn int_exponent_inner(&mut self) -> PResult<(i64, Span)> {
        let start = self.peek().map_or(self.missing_span(), |t| t.span);
        if self.at(&TokenKind::Minus) {
            self.bump();
            let (v, span) = self.int_exponent()?;
            let span = start.to(span);
            let v = v
                .checked_neg()
                .ok_or_else(|| Diagnostic::new(span, "exponent is too large"))?;
            return Ok((v, span));
        }
        let (v, span) = if self.at(&TokenKind::LParen) {
            self.bump();
            let (v, _) = self.int_exponent()?;
            if !self.at(&TokenKind::RParen) {
                return Err(self.error_here(format!(
                    "expected `)` after the exponent, found {}",
                    self.found()
                )));
            }
            let end = self.bump().map_or(start, |t| t.span);
            (v, start.to(end))
        } else {
            let Some(Token {
                kind: TokenKind::Number(n),
                span,
            }) = self.peek()
            else {
                return Err(self.error_here(format!(
                    "expected an integer exponent or `T` after `^`, found {}",
                    self.found()
                )));
            };
            self.bump();
            if !n.is_integer() {
                return Err(Diagnostic::new(*span, "an exponent must be an integer"));
            }
            let Some(v) = n.to_integer().to_i64() else {
                return Err(Diagnostic::new(*span, "exponent is too large"));
            };
            (v, *span)
        };
        self.exponent_tail(v, span)
    }

    /// The rest of a tower of exponents after a base `base` written at `span`: `^e` (not
    /// `^T`) or a superscript raises `base` to the power of everything after it (`^` groups
    /// from the right), folded to an integer. Without either, `base` itself.
    fn exponent_tail(&mut self, base: i64, span: Span) -> PResult<(i64, Span)> {
        let (e, end) = match self.peek() {
            Some(Token {
                kind: TokenKind::Caret,
                ..
            }) if !matches!(self.nth(1), Some(t) if t.kind == TokenKind::Name("T".into())) => {
                self.bump();
                self.int_exponent()?
            }
            Some(Token {
                kind: TokenKind::Sup(n),
                span: sup,
            }) => {
                self.bump();
                self.enter()?;
                let r = self.exponent_tail(*n, *sup);
                self.leave();
                r?
            }
            _ => return Ok((base, span)),
        };
        let span = span.to(end);
        let v = fold_power(base, e).map_err(|m| Diagnostic::new(span, m))?;
        Ok((v, span))
    }

    fn primary(&mut self) -> PResult<Expr> {
        let Some(tok) = self.peek() else {
            return Err(self.expected_expr());
        };
        match &tok.kind {
            TokenKind::Number(n) => {
                self.bump();
                Ok(Expr::new(ExprKind::Number(n.clone()), tok.span))
            }
            TokenKind::Pi => {
                self.bump();
                Ok(Expr::new(ExprKind::Pi, tok.span))
            }
            TokenKind::Name(name) => {
                self.bump();
                if let Some(u) = unit_of(name) {
                    Ok(Expr::new(ExprKind::Unit(u), tok.span))
                } else if let Some(f) = Func::from_name(name) {
                    self.call(f, tok.span)
                } else {
                    Ok(Expr::new(ExprKind::Name(name.clone()), tok.span))
                }
            }
            TokenKind::Sqrt => {
                self.bump();
                self.call(Func::Sqrt, tok.span)
            }
            TokenKind::LParen => {
                self.bump();
                self.enter()?;
                let (items, close) = self.list(Delim::Paren, tok.span)?;
                self.leave();
                let span = tok.span.to(close);
                let mut it = items.into_iter();
                match (it.next(), it.next(), it.next(), it.next(), it.next()) {
                    (None, ..) => Err(Diagnostic::new(span, "empty parentheses")),
                    (Some(mut e), None, ..) => {
                        e.span = span;
                        Ok(e)
                    }
                    (Some(v), Some(w), None, ..) => Ok(Expr::new(
                        ExprKind::QuatParts {
                            vector: boxed(v),
                            scalar: boxed(w),
                        },
                        span,
                    )),
                    (Some(x), Some(y), Some(z), Some(w), None) => {
                        Ok(Expr::new(ExprKind::Quat(Box::new([x, y, z, w])), span))
                    }
                    (Some(_), Some(_), Some(_), None, _) => Err(Diagnostic::new(
                        span,
                        "a quaternion is `(x, y, z, w)` or `(v, w)`; write a 3-vector as `[a, b, c]`",
                    )),
                    _ => Err(Diagnostic::new(
                        span,
                        "a quaternion is `(x, y, z, w)` or `(v, w)`; too many components",
                    )),
                }
            }
            TokenKind::LBracket => {
                self.bump();
                self.enter()?;
                let (items, close) = self.list(Delim::Bracket, tok.span)?;
                self.leave();
                let span = tok.span.to(close);
                bracket(items, span)
            }
            TokenKind::Bar => self.norm(Delim::Bar),
            TokenKind::DoubleBar => self.norm(Delim::DoubleBar),
            _ => Err(self.expected_expr()),
        }
    }

    /// `|x|` or `‖x‖`; the opening bar is current. `||x||` (two ASCII bars on each side,
    /// adjacent) is read as `‖x‖`.
    fn norm(&mut self, delim: Delim) -> PResult<Expr> {
        let Some(open) = self.bump() else {
            return Err(self.expected_expr());
        };
        self.enter()?;
        self.delims.push(delim);
        let inner = self.expr()?;
        let bar = self.text(open.span);
        let Some(close) = self.peek().filter(|t| t.kind == open.kind) else {
            return Err(match self.peek() {
                None
                | Some(Token {
                    kind: TokenKind::Eq | TokenKind::Ne | TokenKind::Tilde,
                    ..
                }) => Diagnostic::new(open.span, format!("unclosed `{bar}`")),
                Some(_) => self.error_here(format!(
                    "expected `{bar}` to close the norm, found {}",
                    self.found()
                )),
            });
        };
        self.bump();
        self.delims.pop();
        self.leave();
        let span = open.span.to(close.span);
        let style = if delim == Delim::Bar {
            NormStyle::Single
        } else {
            NormStyle::Double
        };
        if style == NormStyle::Single
            && inner.span.start == open.span.end
            && inner.span.end == close.span.start
        {
            if let ExprKind::Norm {
                style: NormStyle::Single,
                ..
            } = &inner.kind
            {
                if let ExprKind::Norm { arg, .. } = inner.kind {
                    return Ok(Expr::new(
                        ExprKind::Norm {
                            arg,
                            style: NormStyle::Double,
                        },
                        span,
                    ));
                }
            }
        }
        Ok(Expr::new(
            ExprKind::Norm {
                arg: boxed(inner),
                style,
            },
            span,
        ))
    }

    /// A comma-separated list after an opening `(` or `[` (already consumed), through its
    /// closing delimiter. Returns the items and the closing token's span.
    fn list(&mut self, delim: Delim, open: Span) -> PResult<(Vec<Expr>, Span)> {
        let (close_kind, open_text, close_text) = match delim {
            Delim::Bracket => (TokenKind::RBracket, "[", "]"),
            _ => (TokenKind::RParen, "(", ")"),
        };
        self.delims.push(delim);
        let mut items = Vec::new();
        if let Some(t) = self.peek().filter(|t| t.kind == close_kind) {
            self.bump();
            self.delims.pop();
            return Ok((items, t.span));
        }
        loop {
            items.push(self.expr()?);
            match self.peek() {
                Some(t) if t.kind == TokenKind::Comma => {
                    self.bump();
                }
                Some(t) if t.kind == close_kind => {
                    self.bump();
                    self.delims.pop();
                    return Ok((items, t.span));
                }
                None
                | Some(Token {
                    kind: TokenKind::Eq | TokenKind::Ne | TokenKind::Tilde,
                    ..
                }) => {
                    return Err(Diagnostic::new(open, format!("unclosed `{open_text}`")));
                }
                Some(_) => {
                    return Err(self.error_here(format!(
                        "expected `,` or `{close_text}`, found {}",
                        self.found()
                    )));
                }
            }
        }
    }

    /// A builtin function applied to parenthesised arguments or, for a one-argument function,
    /// to the next atom; a power written after the name (`sin²`, `sin^2`) applies to the
    /// result. The function's name has been consumed.
    fn call(&mut self, func: Func, name_span: Span) -> PResult<Expr> {
        self.enter()?;
        let shown = self.text(name_span);
        let mut power = None;
        match self.peek() {
            Some(Token {
                kind: TokenKind::Sup(n),
                span,
            }) => {
                self.bump();
                power = Some(self.exponent_tail(*n, *span)?);
            }
            Some(Token {
                kind: TokenKind::Caret,
                ..
            }) => {
                self.bump();
                power = Some(self.int_exponent()?);
            }
            _ => {}
        }
        if let Some((n, span)) = power {
            if n < 0 {
                return Err(Diagnostic::new(
                    name_span.to(span),
                    format!("`{shown}` with a negative power would be the inverse function, which is not supported; write `1/{shown}(x)` for the reciprocal"),
                ));
            }
        }
        let arity = func.arity();
        let (args, end) = if let Some(open) = self.peek().filter(|t| t.kind == TokenKind::LParen) {
            self.bump();
            self.list(Delim::Paren, open.span)?
        } else if arity == 1 {
            let arg = self.signed_postfix()?;
            let end = arg.span;
            (vec![arg], end)
        } else {
            let names = ["a", "b", "c"];
            let example = names.get(..arity).unwrap_or(&names).join(", ");
            return Err(Diagnostic::new(
                name_span,
                format!("`{shown}` takes {arity} arguments: write `{shown}({example})`"),
            ));
        };
        let span = name_span.to(end);
        if args.len() != arity {
            let plural = if arity == 1 { "argument" } else { "arguments" };
            let hint = if arity == 1 && (args.len() == 2 || args.len() == 4) {
                format!("; for a quaternion argument write `{shown}((…))`")
            } else {
                String::new()
            };
            return Err(Diagnostic::new(
                span,
                format!(
                    "`{shown}` takes {arity} {plural}, found {}{hint}",
                    args.len()
                ),
            ));
        }
        let mut e = Expr::new(ExprKind::Call { func, args }, span);
        if let Some((exp, _)) = power {
            e = Expr::new(
                ExprKind::Pow {
                    base: boxed(e),
                    exp,
                },
                span,
            );
        }
        self.leave();
        Ok(e)
    }
}

/// `base^exp` for the integers of an exponent tower, or why it is not an integer that fits.
/// `0^0` is 1, as for integer powers everywhere.
fn fold_power(base: i64, exp: i64) -> Result<i64, String> {
    match (base, exp) {
        (_, 0) | (1, _) => Ok(1),
        (-1, e) => Ok(if e % 2 == 0 { 1 } else { -1 }),
        (0, e) if e > 0 => Ok(0),
        (0, _) => Err(format!("the exponent 0^{exp} divides by zero")),
        (_, e) if e < 0 => Err(format!(
            "an exponent must be an integer, but {base}^{exp} is not"
        )),
        _ => u32::try_from(exp)
            .ok()
            .and_then(|e| base.checked_pow(e))
            .ok_or_else(|| format!("the exponent {base}^{exp} is too large")),
    }
}

fn binary(op: BinOp, lhs: Expr, rhs: Expr) -> Expr {
    let span = lhs.span.to(rhs.span);
    Expr::new(
        ExprKind::Binary {
            op,
            lhs: boxed(lhs),
            rhs: boxed(rhs),
        },
        span,
    )
}

/// A bracketed list: a matrix when its first entry is a bracketed row, else a vector.
fn bracket(items: Vec<Expr>, span: Span) -> PResult<Expr> {
    if items.is_empty() {
        return Err(Diagnostic::new(
            span,
            "empty brackets; a vector needs at least one entry",
        ));
    }
    if !matches!(items.first().map(|e| &e.kind), Some(ExprKind::Vector(_))) {
        return Ok(Expr::new(ExprKind::Vector(items), span));
    }
    let mut rows: Vec<Vec<Expr>> = Vec::with_capacity(items.len());
    for item in items {
        match item.kind {
            ExprKind::Vector(row) => {
                if let Some(first) = rows.first() {
                    if first.len() != row.len() {
                        return Err(Diagnostic::new(
                            item.span,
                            format!(
                                "matrix rows must have the same length: row 1 has {}, row {} has {}",
                                first.len(),
                                rows.len() + 1,
                                row.len()
                            ),
                        ));
                    }
                }
                rows.push(row);
            }
            _ => {
                return Err(Diagnostic::new(
                    item.span,
                    "a matrix is written row by row: every entry must be a row `[…]`",
                ))
            }
        }
    }
    Ok(Expr::new(ExprKind::Matrix(rows), span))
}

/// The `x` of `|x|`, `‖x‖` or `|x|²`; otherwise the expression's span.
fn norm_inside(e: Expr) -> Result<Expr, Span> {
    match e.kind {
        ExprKind::Norm { arg, .. } => Ok(*arg),
        ExprKind::Pow { base, exp: 2 } => match base.kind {
            ExprKind::Norm { arg, .. } => Ok(*arg),
            _ => Err(e.span),
        },
        _ => Err(e.span),
    }
}
