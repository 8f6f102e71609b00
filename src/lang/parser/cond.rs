//! `if C then A else B` and its conditions: relations between real expressions (`<`, `≤`,
//! `>`, `≥`, `=`, `≠`, chained as `0 < x ≤ 1`) combined with `not`, `and`, `or` (loosest last)
//! and parentheses. An `if` is an operand: its `else` branch extends as far right as an
//! expression goes (`if C then A else B + 1` adds 1 in the `else` branch only), so inside a
//! larger expression it is parenthesised, and `else if` chains need no parentheses.

use super::expr::boxed;
use super::*;
use crate::lang::lexer::Keyword;

impl LineParser<'_> {
    /// `if C then A else B`; the `if` is current.
    pub(super) fn if_expr(&mut self) -> PResult<Expr> {
        let Some(start) = self.bump() else {
            return Err(self.expected_expr());
        };
        self.enter()?;
        let cond = self.cond_or()?;
        if !self.at(&TokenKind::Keyword(Keyword::Then)) {
            return Err(self.error_here(format!(
                "expected `then` after the condition of `if`, found {}: write `if C then A else B`",
                self.found()
            )));
        }
        self.bump();
        let then = self.expr()?;
        if !self.at(&TokenKind::Keyword(Keyword::Else)) {
            return Err(self.error_here(format!(
                "expected `else` after the `then` branch, found {}: an `if` has a value everywhere, `if C then A else B`",
                self.found()
            )));
        }
        self.bump();
        let els = self.expr()?;
        self.leave();
        let span = start.span.to(els.span);
        Ok(Expr::new(
            ExprKind::If {
                cond: Box::new(cond),
                then: boxed(then),
                els: boxed(els),
            },
            span,
        ))
    }

    /// `C or D or …`.
    fn cond_or(&mut self) -> PResult<Cond> {
        let mut lhs = self.cond_and()?;
        while self.at(&TokenKind::Keyword(Keyword::Or)) {
            self.bump();
            let rhs = self.cond_and()?;
            let span = lhs.span.to(rhs.span);
            lhs = Cond {
                kind: CondKind::Or(Box::new(lhs), Box::new(rhs)),
                span,
            };
        }
        Ok(lhs)
    }

    /// `C and D and …`.
    fn cond_and(&mut self) -> PResult<Cond> {
        let mut lhs = self.cond_not()?;
        while self.at(&TokenKind::Keyword(Keyword::And)) {
            self.bump();
            let rhs = self.cond_not()?;
            let span = lhs.span.to(rhs.span);
            lhs = Cond {
                kind: CondKind::And(Box::new(lhs), Box::new(rhs)),
                span,
            };
        }
        Ok(lhs)
    }

    /// `not C`, a parenthesised condition or a relation.
    fn cond_not(&mut self) -> PResult<Cond> {
        let Some(tok) = self.peek() else {
            return Err(self.error_here("expected a condition: a relation such as `x > 0`"));
        };
        if tok.kind == TokenKind::Keyword(Keyword::Not) {
            self.bump();
            self.enter()?;
            let inner = self.cond_not()?;
            self.leave();
            let span = tok.span.to(inner.span);
            return Ok(Cond {
                kind: CondKind::Not(Box::new(inner)),
                span,
            });
        }
        if tok.kind == TokenKind::LParen {
            // `(x > 0 and y > 0)` is a condition; `(a + b) > 0` begins a relation: the
            // condition is tried first and the relation read when it does not parse.
            let saved = (self.pos, self.depth, self.delims.len(), self.soft.len());
            self.bump();
            self.delims.push(Delim::Paren);
            let inner = self.enter().and_then(|()| self.cond_or());
            if let Ok(mut c) = inner {
                if let Some(close) = self.peek().filter(|t| t.kind == TokenKind::RParen) {
                    let after = self.nth(1).map(|t| &t.kind);
                    if after.and_then(rel_of).is_none() {
                        self.bump();
                        self.delims.pop();
                        self.leave();
                        c.span = tok.span.to(close.span);
                        return Ok(c);
                    }
                }
            }
            self.pos = saved.0;
            self.depth = saved.1;
            self.delims.truncate(saved.2);
            self.soft.truncate(saved.3);
        }
        self.relation()
    }

    /// `A REL B`, or a chain `A REL B REL C` (each adjacent pair, joined by `and`).
    fn relation(&mut self) -> PResult<Cond> {
        let mut lhs = self.expr()?;
        let mut out: Option<Cond> = None;
        loop {
            let rel = match self.peek_kind().and_then(rel_of) {
                Some(Rel::Sim) => {
                    return Err(self.error_here(
                        "`~` is not a condition: a condition compares real numbers with `<`, `≤`, `>`, `≥`, `=` or `≠`",
                    ))
                }
                Some(r) => r,
                None if out.is_none() => {
                    return Err(self.error_here(format!(
                        "expected a relation (`<`, `≤`, `>`, `≥`, `=`, `≠`) in the condition, found {}",
                        self.found()
                    )))
                }
                None => break,
            };
            self.bump();
            let rhs = self.expr()?;
            let atom = Cond {
                span: lhs.span.to(rhs.span),
                kind: CondKind::Rel {
                    rel,
                    lhs,
                    rhs: rhs.clone(),
                },
            };
            out = Some(match out {
                None => atom,
                Some(prev) => Cond {
                    span: prev.span.to(atom.span),
                    kind: CondKind::And(Box::new(prev), Box::new(atom)),
                },
            });
            lhs = rhs;
        }
        out.ok_or_else(|| self.expected_expr())
    }
}
