//! Expressions: the precedence levels, postfix operators and exponents, atoms, norms, lists,
//! matrices and function calls.

use super::*;
use crate::lang::ast::*;
use crate::lang::diag::{Diagnostic, Span};
use crate::lang::lexer::{Token, TokenKind};
use crate::lang::spec::ArgKind;
use num_traits::ToPrimitive;

pub(super) fn unit_of(name: &str) -> Option<QuatUnit> {
    match name {
        "i" => Some(QuatUnit::I),
        "j" => Some(QuatUnit::J),
        "k" => Some(QuatUnit::K),
        _ => None,
    }
}

pub(super) fn rel_of(kind: &TokenKind) -> Option<Rel> {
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

pub(super) fn boxed(e: Expr) -> Box<Expr> {
    Box::new(e)
}

impl LineParser<'_> {
    /// `+ -`, the loosest level.
    pub(super) fn expr(&mut self) -> PResult<Expr> {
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
    pub(super) fn term(&mut self) -> PResult<Expr> {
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
    pub(super) fn unary(&mut self) -> PResult<Expr> {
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
    pub(super) fn postfix(&mut self) -> PResult<Expr> {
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
                        if run >= 2 {
                            // Not read as a product: the statement meant a power, and checking
                            // it as `x 2` would refute what was not written.
                            return Err(Diagnostic::new(
                                tok.span.to(last),
                                "`**` is not a power; write `x^2` or `x²`",
                            ));
                        }
                        let msg = "`*` is the conjugate; write a product by juxtaposition: `a b`";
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
                    } else if let Some(star) = self.peek().filter(|t| t.kind == TokenKind::Star) {
                        // `q^*`, the conjugate as it is often typeset.
                        let end = star.span;
                        self.bump();
                        e = Expr::new(ExprKind::Conj(boxed(e)), start.to(end));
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
                // `x^(1/2)`, `q^(t/2)`: an exponent that is not an integer.
                let advice = if self.at(&TokenKind::Slash) {
                    format!(": {FRACTIONAL_POWER}")
                } else {
                    String::new()
                };
                return Err(self.error_here(format!(
                    "expected `)` after the exponent, found {}{advice}",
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
                // `q^t`: a name (or any expression) as the exponent.
                let advice = if self
                    .peek()
                    .is_some_and(|t| matches!(t.kind, TokenKind::Name(_) | TokenKind::Slash))
                {
                    format!(": {FRACTIONAL_POWER}")
                } else {
                    String::new()
                };
                return Err(self.error_here(format!(
                    "expected an integer exponent, `T` or `*` after `^`, found {}{advice}",
                    self.found()
                )));
            };
            self.bump();
            if !n.is_integer() {
                return Err(Diagnostic::new(
                    *span,
                    format!("an exponent must be an integer: {FRACTIONAL_POWER}"),
                ));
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
                } else if let Some(arity) = self.fns.get(name).copied() {
                    self.apply(name, arity, tok.span)
                } else {
                    Ok(Expr::new(ExprKind::Name(name.clone()), tok.span))
                }
            }
            TokenKind::Sqrt => {
                self.bump();
                self.call(Func::Sqrt, tok.span)
            }
            TokenKind::LParen => {
                // A name written right before the parenthesis, as in a call: `lerpp(u, v, t)`.
                let called = self
                    .pos
                    .checked_sub(1)
                    .and_then(|i| self.toks.get(i))
                    .and_then(|t| match &t.kind {
                        TokenKind::Name(n) if t.span.end == tok.span.start => {
                            crate::lang::suggest::function(n).map(|f| (n.clone(), f, t.span))
                        }
                        _ => None,
                    });
                self.bump();
                self.enter()?;
                let (items, close) = self.list(Delim::Paren, tok.span)?;
                self.leave();
                let span = tok.span.to(close);
                if let Some((name, f, at)) = called.filter(|_| items.len() == 3 || items.len() > 4)
                {
                    return Err(Diagnostic::new(
                        at.to(close),
                        format!(
                            "unknown function `{name}`; did you mean the builtin function `{f}`?"
                        ),
                    ));
                }
                let mut it = items.into_iter();
                match (it.next(), it.next(), it.next(), it.next(), it.next()) {
                    (None, ..) => Err(Diagnostic::new(span, "empty parentheses")),
                    (Some(mut e), None, ..) => {
                        e.span = span;
                        // The parentheses the lexer puts around a `\frac` are empty.
                        e.grouped = tok.span.end > tok.span.start;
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
            TokenKind::Keyword(crate::lang::lexer::Keyword::If) => self.if_expr(),
            _ => Err(self.expected_expr()),
        }
    }

    /// `|x|` or `‖x‖`; the opening bar is current. `||x||` (two ASCII bars on each side,
    /// adjacent) is read as `‖x‖`.
    pub(super) fn norm(&mut self, delim: Delim) -> PResult<Expr> {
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
    pub(super) fn list(&mut self, delim: Delim, open: Span) -> PResult<(Vec<Expr>, Span)> {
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

    /// The arguments of `euler`, `euler_quat` and `to_euler` after `(`: the Euler sequence (a
    /// string, checked here) and the rest of the list.
    fn sequence_args(&mut self, func: Func, shown: &str, open: Span) -> PResult<(Vec<Expr>, Span)> {
        let example = if func.spec().arg(1) == Some(ArgKind::Rotation) {
            "(\"ZYX\", M)"
        } else {
            "(\"ZYX\", a, b, c)"
        };
        let Some(Token {
            kind: TokenKind::Str(text),
            span,
        }) = self.peek()
        else {
            return Err(self.error_here(format!(
                "the first argument of `{shown}` is the Euler sequence, a string such as \"ZYX\" (intrinsic) or \"zyx\" (extrinsic): write `{shown}{example}`"
            )));
        };
        let (text, span) = (text.clone(), *span);
        crate::geom::EulerSeq::parse(&text).map_err(|m| Diagnostic::new(span, m))?;
        self.bump();
        let seq = Expr::new(ExprKind::Str(text), span);
        match self.peek() {
            Some(t) if t.kind == TokenKind::Comma => {
                self.bump();
                let (mut rest, end) = self.list(Delim::Paren, open)?;
                rest.insert(0, seq);
                Ok((rest, end))
            }
            Some(t) if t.kind == TokenKind::RParen => {
                self.bump();
                Ok((vec![seq], t.span))
            }
            _ => Err(self.error_here(format!(
                "expected `,` after the Euler sequence, as in `{shown}{example}`, found {}",
                self.found()
            ))),
        }
    }

    /// A user function applied to its parenthesised arguments; without parentheses, the
    /// name alone (the evaluator says it is a function). The name has been consumed.
    fn apply(&mut self, name: &str, arity: usize, name_span: Span) -> PResult<Expr> {
        let ident = Ident {
            name: name.to_string(),
            span: name_span,
        };
        let Some(open) = self.peek().filter(|t| t.kind == TokenKind::LParen) else {
            return Ok(Expr::new(ExprKind::Name(name.to_string()), name_span));
        };
        self.bump();
        self.enter()?;
        let (args, close) = self.list(Delim::Paren, open.span)?;
        self.leave();
        let span = name_span.to(close);
        if args.len() != arity {
            let s = if arity == 1 { "" } else { "s" };
            return Err(Diagnostic::new(
                span,
                format!("`{name}` takes {arity} argument{s}, found {}", args.len()),
            ));
        }
        Ok(Expr::new(
            ExprKind::Apply {
                name: ident,
                args,
                expansion: None,
            },
            span,
        ))
    }

    /// A builtin function applied to parenthesised arguments or, for a one-argument function,
    /// to the next atom; a power written after the name (`sin²`, `sin^2`) applies to the
    /// result. The function's name has been consumed.
    pub(super) fn call(&mut self, func: Func, name_span: Span) -> PResult<Expr> {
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
            if func.takes_sequence() {
                self.sequence_args(func, shown, open.span)?
            } else {
                self.list(Delim::Paren, open.span)?
            }
        } else if arity.is_one() {
            let mut arg = self.signed_postfix()?;
            // `sin 2θ` is the sine of 2θ, as in a textbook: a number written against the name
            // (or π) that follows it, with no space, is one factor of the bare argument.
            let glued = matches!(arg.kind, ExprKind::Number(_))
                && func.spec().arg(0) == Some(ArgKind::Angle)
                && self.peek().is_some_and(|t| {
                    t.span.start == arg.span.end
                        && matches!(t.kind, TokenKind::Name(_) | TokenKind::Pi)
                });
            if glued {
                let factor = self.postfix()?;
                arg = binary(BinOp::Mul, arg, factor);
            }
            let end = arg.span;
            (vec![arg], end)
        } else {
            let names = ["a", "b", "c"];
            let example = names.get(..arity.min).unwrap_or(&names).join(", ");
            let (count, noun) = (arity.count_text(), arity.noun());
            return Err(Diagnostic::new(
                name_span,
                format!("`{shown}` takes {count} {noun}: write `{shown}({example})`"),
            ));
        };
        let span = name_span.to(end);
        if !arity.accepts(args.len()) {
            let (count, noun) = (arity.count_text(), arity.noun());
            let hint = if arity.is_one() && (args.len() == 2 || args.len() == 4) {
                format!("; for a quaternion argument write `{shown}((…))`")
            } else {
                String::new()
            };
            return Err(Diagnostic::new(
                span,
                format!("`{shown}` takes {count} {noun}, found {}{hint}", args.len()),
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

/// What to write for a power whose exponent is not an integer (`q^(1/2)`, `q^t`, `x^0.5`):
/// the forms quatlab evaluates exactly.
const FRACTIONAL_POWER: &str = "powers have integer exponents; for a unit quaternion \
    `q = axis_angle(u, θ)`, `q^t = exp(t log q)` is written `axis_angle(u, t θ)`, and its \
    square root `q^(1/2)` is `(q + 1)/|q + 1|` (for `q ≠ -1`); for a scalar `x ≥ 0`, `x^(1/2)` \
    is `√x`";

/// Why an integer power of an exponent tower is not an integer that fits; its `Display` is
/// the diagnostic's message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PowerError {
    /// `0^exp` with `exp < 0`.
    ZeroToNegative { exp: i64 },
    /// `base^exp` with `exp < 0`: a fraction.
    NotInteger { base: i64, exp: i64 },
    /// Beyond `i64`.
    TooLarge { base: i64, exp: i64 },
}

impl std::fmt::Display for PowerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PowerError::ZeroToNegative { exp } => write!(f, "the exponent 0^{exp} divides by zero"),
            PowerError::NotInteger { base, exp } => {
                write!(f, "an exponent must be an integer, but {base}^{exp} is not")
            }
            PowerError::TooLarge { base, exp } => {
                write!(f, "the exponent {base}^{exp} is too large")
            }
        }
    }
}

/// The message, for diagnostics.
impl From<PowerError> for String {
    fn from(e: PowerError) -> String {
        e.to_string()
    }
}

/// `base^exp` for the integers of an exponent tower, or why it is not an integer that fits.
/// `0^0` is 1, as for integer powers everywhere.
fn fold_power(base: i64, exp: i64) -> Result<i64, PowerError> {
    match (base, exp) {
        (_, 0) | (1, _) => Ok(1),
        (-1, e) => Ok(if e % 2 == 0 { 1 } else { -1 }),
        (0, e) if e > 0 => Ok(0),
        (0, _) => Err(PowerError::ZeroToNegative { exp }),
        (_, e) if e < 0 => Err(PowerError::NotInteger { base, exp }),
        _ => u32::try_from(exp)
            .ok()
            .and_then(|e| base.checked_pow(e))
            .ok_or(PowerError::TooLarge { base, exp }),
    }
}

pub(super) fn binary(op: BinOp, lhs: Expr, rhs: Expr) -> Expr {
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
pub(super) fn bracket(items: Vec<Expr>, span: Span) -> PResult<Expr> {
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
pub(super) fn norm_inside(e: Expr) -> Result<Expr, Span> {
    match e.kind {
        ExprKind::Norm { arg, .. } => Ok(*arg),
        ExprKind::Pow { base, exp: 2 } => match base.kind {
            ExprKind::Norm { arg, .. } => Ok(*arg),
            _ => Err(e.span),
        },
        _ => Err(e.span),
    }
}
