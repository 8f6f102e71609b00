//! Statements: the line-by-line machine of a file (claims continuing over lines, chains),
//! `title:`/`source:`/`section:` lines, declarations, assumptions, claims, steps and substitutions.

use super::expr::{boxed, norm_inside, rel_of, unit_of};
use super::*;
use crate::lang::ast::*;
use crate::lang::diag::{Diagnostic, Span};
use crate::lang::lexer::{lex_at, Keyword, Token, TokenKind};
use num_rational::BigRational;

/// The state of the claim chain that the current line may continue.
pub(super) enum Chain {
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

pub(super) struct FileParser<'s> {
    pub(super) src: &'s str,
    pub(super) stmts: Vec<Stmt>,
    pub(super) diags: Vec<Diagnostic>,
    pub(super) chain: Chain,
    /// The functions defined so far (`let f(x, y) = …`) and their arities: `f(` is a call of
    /// one of them, and nowhere else.
    pub(super) fns: std::collections::HashMap<String, usize>,
}

/// What a non-step line parsed to.
pub(super) enum Parsed {
    Stmt(Stmt),
    Claim(Claim, Span),
}

impl FileParser<'_> {
    pub(super) fn close_chain(&mut self) {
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

    pub(super) fn line(&mut self, text: &str, start: usize, line: usize) {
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
        lp.fns = self.fns.clone();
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
            Ok(Parsed::Stmt(stmt)) => {
                // A name defined with parameters is called from here on; one defined or
                // declared again without them is not.
                match &stmt.kind {
                    StmtKind::Let(l) => match &l.params {
                        Some(ps) => {
                            self.fns.insert(l.name.name.clone(), ps.len());
                        }
                        None => {
                            self.fns.remove(&l.name.name);
                        }
                    },
                    StmtKind::Decl(d) => d.names.iter().for_each(|n| {
                        self.fns.remove(&n.name);
                    }),
                    _ => {}
                }
                self.stmts.push(stmt)
            }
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

/// Whether the `#` at byte `i` of a title's text starts a comment: it stands alone, with a
/// space (or the start of the text) before it and a space (or the end of the line) after it.
/// So `section: #65 r2q` and `title: Bug #3` keep their `#`, and `section: Slerp  # draft`
/// has a comment.
fn is_comment_mark(value: &str, i: usize) -> bool {
    let before = value.get(..i).and_then(|b| b.chars().next_back());
    let after = value.get(i + 1..).and_then(|a| a.chars().next());
    before.is_none_or(char::is_whitespace) && after.is_none_or(char::is_whitespace)
}

/// Recognises `title: TEXT`, `source: TEXT` and `section: TEXT`. The text runs to the end of
/// the line or to a comment: a `#` outside double quotes that stands alone
/// ([`is_comment_mark`]); it is trimmed, and a text that is one quoted string is unquoted.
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
            } else if c == '#' && !in_quote && is_comment_mark(value, i) {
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

impl LineParser<'_> {
    pub(super) fn statement(&mut self, line: usize, line_span: Span) -> PResult<Parsed> {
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
                let params = match self.peek() {
                    Some(open) if open.kind == TokenKind::LParen => {
                        let ps = self.params(&name)?;
                        // The body may name the function only to be told it cannot.
                        self.fns.insert(name.name.clone(), ps.len());
                        Some(ps)
                    }
                    _ => None,
                };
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
                stmt(StmtKind::Let(Let {
                    name,
                    value,
                    params,
                }))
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
            TokenKind::Keyword(kw @ (Keyword::By | Keyword::Erratum | Keyword::Mistake)) => {
                Err(Diagnostic::new(
                    first.span,
                    format!(
                        "`{}` belongs at the end of a step: `= EXPR {} \"…\"`",
                        kw.as_str(),
                        kw.as_str()
                    ),
                ))
            }
            TokenKind::Name(word) => {
                if let Some(kind) = DeclKind::from_keyword(word) {
                    self.bump();
                    return self.decl(kind).and_then(stmt);
                }
                if word == "figure" {
                    self.bump();
                    return self.figure().map(StmtKind::Figure).and_then(stmt);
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
                    "rotation",
                    "title",
                    "source",
                    "section",
                    "figure",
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

    pub(super) fn decl(&mut self, kind: DeclKind) -> PResult<StmtKind> {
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
    /// The parameters of `let NAME(X, Y) = …`, from the open parenthesis to the closing one.
    fn params(&mut self, name: &Ident) -> PResult<Vec<Ident>> {
        self.bump();
        let mut ps = Vec::new();
        loop {
            ps.push(self.ident(&format!("a parameter of `{}`", name.name))?);
            match self.peek_kind() {
                Some(TokenKind::Comma) => {
                    self.bump();
                }
                Some(TokenKind::RParen) => {
                    self.bump();
                    return Ok(ps);
                }
                _ => {
                    return Err(self.error_here(format!(
                        "expected `,` or `)` in the parameters of `{}`, found {}",
                        name.name,
                        self.found()
                    )))
                }
            }
        }
    }

    pub(super) fn ident(&mut self, what: &str) -> PResult<Ident> {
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

    pub(super) fn assume(&mut self) -> PResult<Assume> {
        let lhs = self.expr()?;
        let Some(rel_tok) = self.peek() else {
            return Err(self.error_here(
                "expected a relation: an assumption is `SYM = EXPR`, `|x| = 1`, `EXPR ≠ 0` or `A ≥ B`",
            ));
        };
        let rel = match rel_of(&rel_tok.kind) {
            Some(rel) if rel.kind() == RelKind::UpToSign => {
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
        if rel.is_order() {
            if let Some(second) = self.peek().filter(|t| rel_of(&t.kind).is_some()) {
                return self.range(lhs, rel, rhs, second);
            }
        }
        let rhs = self.finish(rhs)?;
        let span = lhs.span.to(rhs.span);
        let is_num = |e: &Expr, v: i64| matches!(&e.kind, ExprKind::Number(n) if *n == BigRational::from_integer(v.into()));
        match rel.kind() {
            RelKind::Order { strict, greater } => {
                let (pos, neg) = if greater { (lhs, rhs) } else { (rhs, lhs) };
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
            RelKind::Disequation => {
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
            RelKind::Equation | RelKind::UpToSign => {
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

    /// The rest of a range `a ≤ θ ≤ b` (or `b ≥ θ ≥ a`), after its first relation and middle.
    fn range(&mut self, first: Expr, rel: Rel, middle: Expr, second: &Token) -> PResult<Assume> {
        let rel2 = rel_of(&second.kind);
        let up = |r: Rel| matches!(r.kind(), RelKind::Order { greater: false, .. });
        let down = |r: Rel| matches!(r.kind(), RelKind::Order { greater: true, .. });
        let Some(rel2) = rel2.filter(|r| (up(rel) && up(*r)) || (down(rel) && down(*r))) else {
            return Err(Diagnostic::new(
                second.span,
                "a range is `a ≤ θ ≤ b` or `b ≥ θ ≥ a`: both relations point the same way (`<` or `≤`, `>` or `≥`)",
            ));
        };
        self.bump();
        let last = self.expr()?;
        let last = self.finish(last)?;
        let ExprKind::Name(name) = &middle.kind else {
            return Err(Diagnostic::new(
                middle.span,
                "a range is `a ≤ θ ≤ b` for a declared angle θ; the middle is not a name",
            ));
        };
        let angle = Ident {
            name: name.clone(),
            span: middle.span,
        };
        let strict = |r: Rel| matches!(r.kind(), RelKind::Order { strict: true, .. });
        let (lo, hi) = if up(rel) {
            (
                Bound {
                    value: first,
                    strict: strict(rel),
                },
                Bound {
                    value: last,
                    strict: strict(rel2),
                },
            )
        } else {
            (
                Bound {
                    value: last,
                    strict: strict(rel2),
                },
                Bound {
                    value: first,
                    strict: strict(rel),
                },
            )
        };
        Ok(Assume::Range { angle, lo, hi })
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

    /// `REL EXPR [by "…"] [erratum "…" | mistake "…"]` to the end of the line; the relation is current.
    pub(super) fn step(&mut self, rel: Rel, line: usize) -> PResult<Step> {
        let rel_span = self.bump().map_or(self.missing_span(), |t| t.span);
        let expr = self.expr()?;
        let mut by = None;
        let mut erratum = None;
        let mut mistake: Option<Note> = None;
        while let Some(Token {
            kind: TokenKind::Keyword(kw @ (Keyword::By | Keyword::Erratum | Keyword::Mistake)),
            span,
        }) = self.peek()
        {
            self.bump();
            // A step is an erratum of the source or a common mistake shown on purpose, not both.
            let other = match kw {
                Keyword::Erratum if mistake.is_some() => Some(Keyword::Mistake),
                Keyword::Mistake if erratum.is_some() => Some(Keyword::Erratum),
                _ => None,
            };
            if let Some(other) = other {
                return Err(Diagnostic::new(
                    *span,
                    format!(
                        "a step is either an `erratum` (the source is wrong) or a `mistake` (a common mistake shown to students), not both: this step already has `{}`",
                        other.as_str()
                    ),
                ));
            }
            let slot = match kw {
                Keyword::By => &mut by,
                Keyword::Mistake => &mut mistake,
                _ => &mut erratum,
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
            mistake,
            span: Span::new(rel_span.start, end),
            line,
        })
    }

    /// `TARGET = EXPR`.
    pub(super) fn subst(&mut self) -> PResult<Subst> {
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

    /// Rejects `by`/`erratum`/`mistake` where no step precedes them.
    fn reject_notes(&self) -> PResult<()> {
        if let Some(Token {
            kind: TokenKind::Keyword(kw @ (Keyword::By | Keyword::Erratum | Keyword::Mistake)),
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
    pub(super) fn finish(&mut self, e: Expr) -> PResult<Expr> {
        self.reject_notes()?;
        self.end()?;
        Ok(e)
    }

    /// Requires the end of the line.
    pub(super) fn end(&self) -> PResult<()> {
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
}
