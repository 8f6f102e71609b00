//! The `figure` statement: `figure KIND(ARG, …)`, each argument an expression, a string (an
//! Euler sequence) or a parameter range `θ from A to B` (`towards B`, `in N steps`).

use super::*;
use crate::lang::lexer::TokenKind;

/// The most steps a figure's range may ask for.
const MAX_FIGURE_STEPS: u32 = 400;

impl LineParser<'_> {
    /// Parses what follows the word `figure`.
    pub(super) fn figure(&mut self) -> PResult<FigureStmt> {
        let Some(tok) = self.peek() else {
            return Err(self.error_here(format!(
                "expected the kind of figure after `figure`: {}",
                kinds_list()
            )));
        };
        let TokenKind::Name(word) = &tok.kind else {
            return Err(self.error_here(format!(
                "expected the kind of figure after `figure`, found {}; the kinds are {}",
                self.found(),
                kinds_list()
            )));
        };
        let Some(kind) = FigureKind::from_name(word) else {
            let close = FigureKind::ALL
                .iter()
                .filter(|k| edit_distance(word, k.name()) <= 3)
                .min_by_key(|k| edit_distance(word, k.name()));
            let msg = match close {
                Some(k) => format!("unknown figure `{word}`; did you mean `{}`?", k.name()),
                None => format!("unknown figure `{word}`; the kinds are {}", kinds_list()),
            };
            return Err(Diagnostic::new(tok.span, msg));
        };
        let name = Ident {
            name: word.clone(),
            span: tok.span,
        };
        self.bump();
        if !self.at(&TokenKind::LParen) {
            return Err(self.error_here(format!(
                "expected `(` after `figure {word}`: {}",
                kind.usage()
            )));
        }
        let open = self.pos;
        // The closing parenthesis of the argument list, and the commas between arguments.
        let mut depth = 0usize;
        let mut close = None;
        let mut commas = Vec::new();
        for (i, t) in self.toks.iter().enumerate().skip(open) {
            match t.kind {
                TokenKind::LParen | TokenKind::LBracket => depth += 1,
                TokenKind::RParen | TokenKind::RBracket => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        close = Some(i);
                        break;
                    }
                }
                TokenKind::Comma if depth == 1 => commas.push(i),
                _ => {}
            }
        }
        let Some(close) = close else {
            return Err(Diagnostic::new(
                self.toks[open].span,
                format!("unmatched `(`: {}", kind.usage()),
            ));
        };
        let mut args = Vec::new();
        let mut start = open + 1;
        for end in commas.iter().copied().chain(std::iter::once(close)) {
            let slice = self.toks.get(start..end).unwrap_or(&[]);
            if slice.is_empty() {
                let at = self.toks.get(end).map_or(self.missing_span(), |t| t.span);
                return Err(Diagnostic::new(
                    at,
                    format!("expected an argument of the figure: {}", kind.usage()),
                ));
            }
            let arg = figure_arg(self.src, slice)?;
            args.push(arg);
            start = end + 1;
        }
        self.pos = close + 1;
        self.end()?;
        Ok(FigureStmt { kind, name, args })
    }
}

fn kinds_list() -> String {
    let names: Vec<String> = FigureKind::ALL
        .iter()
        .map(|k| format!("`{}`", k.name()))
        .collect();
    names.join(", ")
}

fn is_word(t: &Token, word: &str) -> bool {
    matches!(&t.kind, TokenKind::Name(n) if n == word)
}

/// One argument: a string, a range (`NAME from …`) or an expression.
fn figure_arg(src: &str, toks: &[Token]) -> PResult<FigureArg> {
    if let [Token {
        kind: TokenKind::Str(s),
        span,
    }] = toks
    {
        return Ok(FigureArg::Str(s.clone(), *span));
    }
    if toks.len() >= 2 && is_word(&toks[1], "from") {
        return range(src, toks).map(FigureArg::Range);
    }
    let mut lp = LineParser::new(src, toks);
    let e = lp.expr()?;
    if let Some(t) = lp.peek() {
        if is_word(t, "from") {
            return Err(Diagnostic::new(
                t.span,
                "a range is written `NAME from A to B`, with one name before `from`",
            ));
        }
    }
    lp.end()?;
    Ok(FigureArg::Expr(e))
}

/// The position of the first token at nesting depth zero for which `pred` holds.
fn find_top(toks: &[Token], pred: impl Fn(&Token) -> bool) -> Option<usize> {
    let mut depth = 0usize;
    for (i, t) in toks.iter().enumerate() {
        match t.kind {
            TokenKind::LParen | TokenKind::LBracket => depth += 1,
            TokenKind::RParen | TokenKind::RBracket => depth = depth.saturating_sub(1),
            _ if depth == 0 && pred(t) => return Some(i),
            _ => {}
        }
    }
    None
}

/// One expression filling all of `toks`.
fn whole_expr(src: &str, toks: &[Token], what: &str, after: Span) -> PResult<Expr> {
    if toks.is_empty() {
        return Err(Diagnostic::new(
            Span::point(after.end),
            format!("expected {what}"),
        ));
    }
    let mut lp = LineParser::new(src, toks);
    let e = lp.expr()?;
    lp.end()?;
    Ok(e)
}

/// `NAME from A to B [in N steps]`, `NAME from A towards B [in N steps]`.
fn range(src: &str, toks: &[Token]) -> PResult<FigureRange> {
    let (name_tok, from_tok) = (&toks[0], &toks[1]);
    let TokenKind::Name(name) = &name_tok.kind else {
        return Err(Diagnostic::new(
            name_tok.span,
            "a range starts with the name of its parameter, as in `θ from 0° to 180°`",
        ));
    };
    if Func::from_name(name).is_some() {
        return Err(Diagnostic::new(
            name_tok.span,
            format!("`{name}` is a builtin function and cannot be the parameter of a range"),
        ));
    }
    let param = Ident {
        name: name.clone(),
        span: name_tok.span,
    };
    let rest = &toks[2..];
    let Some(to_at) = find_top(rest, |t| is_word(t, "to") || is_word(t, "towards")) else {
        let span = match (rest.first(), rest.last()) {
            (Some(a), Some(b)) => a.span.to(b.span),
            _ => Span::point(from_tok.span.end),
        };
        return Err(Diagnostic::new(
            span,
            format!("expected `to` (or `towards`) in the range: `{name} from A to B`"),
        ));
    };
    let towards = is_word(&rest[to_at], "towards");
    let from = whole_expr(
        src,
        &rest[..to_at],
        "the first value after `from`",
        from_tok.span,
    )?;
    let after_to = &rest[to_at + 1..];
    let in_at = find_top(after_to, |t| is_word(t, "in"));
    let (to_toks, steps) = match in_at {
        Some(k) => {
            let tail = &after_to[k + 1..];
            let steps = match tail {
                [Token {
                    kind: TokenKind::Number(n),
                    span,
                }, w]
                    if is_word(w, "steps") =>
                {
                    let v = if n.is_integer() {
                        n.to_integer().try_into().ok()
                    } else {
                        None
                    };
                    match v {
                        Some(v) if (1..=MAX_FIGURE_STEPS).contains(&v) => (v, *span),
                        _ => {
                            return Err(Diagnostic::new(
                                *span,
                                format!("the number of steps is a whole number from 1 to {MAX_FIGURE_STEPS}"),
                            ))
                        }
                    }
                }
                _ => return Err(Diagnostic::new(
                    after_to[k].span,
                    "expected `in N steps` after the range, as in `θ from 0° to 180° in 60 steps`",
                )),
            };
            (&after_to[..k], Some(steps))
        }
        None => (after_to, None),
    };
    let to = whole_expr(
        src,
        to_toks,
        &format!(
            "the last value after `{}`",
            if towards { "towards" } else { "to" }
        ),
        rest[to_at].span,
    )?;
    let span = name_tok
        .span
        .to(toks.last().map_or(name_tok.span, |t| t.span));
    Ok(FigureRange {
        param,
        from,
        to,
        towards,
        steps,
        span,
    })
}

#[cfg(test)]
mod tests {
    use crate::lang::ast::{FigureArg, FigureKind, StmtKind};

    fn figure(src: &str) -> crate::lang::ast::FigureStmt {
        let (file, diags) = crate::lang::parse(src);
        assert!(diags.is_empty(), "{diags:?}");
        match file.stmts.into_iter().next().map(|s| s.kind) {
            Some(StmtKind::Figure(f)) => f,
            other => panic!("not a figure: {other:?}"),
        }
    }

    #[test]
    fn a_range_reads_from_to_towards_and_steps() {
        let f = figure("figure extraction_error(axis_angle([1, 2, 2]/3, θ), theta from 90° towards 180° in 40 steps)");
        assert_eq!(f.kind, FigureKind::ExtractionError);
        let [FigureArg::Expr(_), FigureArg::Range(r)] = f.args.as_slice() else {
            panic!("{:?}", f.args)
        };
        assert_eq!(r.param.name, "θ");
        assert!(r.towards);
        assert_eq!(r.steps.map(|s| s.0), Some(40));
        assert_eq!(r.from.to_string(), "(° 90)");
        assert_eq!(r.to.to_string(), "(° 180)");
        let f = figure("figure extraction_error(q, s from -1/2 to (1 + 1)/4)");
        let [_, FigureArg::Range(r)] = f.args.as_slice() else {
            panic!("{:?}", f.args)
        };
        assert!(!r.towards && r.steps.is_none());
    }

    #[test]
    fn strings_and_expressions_are_arguments() {
        let f = figure("figure interpolation(euler(\"ZYX\", 0°, 0°, 0°), (1/2, 1/2, 1/2, 1/2), \"ZYX\", [1, 0, 0])");
        assert_eq!(f.args.len(), 4);
        assert!(matches!(&f.args[2], FigureArg::Str(s, _) if s == "ZYX"));
        assert_eq!(f.exprs().len(), 3);
    }

    #[test]
    fn malformed_figures_are_diagnostics_with_their_place() {
        // Each case: the source, where its diagnostic starts (the text there), and its words.
        for (src, at, words) in [
            ("figure", "", "expected the kind of figure"),
            ("figure plot(q)", "plot", "unknown figure `plot`"),
            ("figure rotation q", "q", "expected `(`"),
            ("figure rotation(q, v", "(", "unmatched `(`"),
            ("figure rotation(q,, v)", ", v", "expected an argument"),
            ("figure rotation(q, v) extra", "extra", "unexpected"),
            (
                "figure extraction_error(q, θ from 0° until 90°)",
                "0° until",
                "expected `to`",
            ),
            (
                "figure extraction_error(q, θ from to 90°)",
                " to",
                "expected the first value",
            ),
            (
                "figure extraction_error(q, θ from 0° to 90° in 0 steps)",
                "0 steps",
                "the number of steps",
            ),
            (
                "figure extraction_error(q, θ from 0° to 90° in many)",
                "in many",
                "expected `in N steps`",
            ),
            (
                "figure extraction_error(q, sin from 0° to 90°)",
                "sin",
                "builtin function",
            ),
        ] {
            let (file, diags) = crate::lang::parse(src);
            assert!(file.stmts.is_empty(), "{src}");
            let [d] = diags.as_slice() else {
                panic!("{src}: {diags:?}")
            };
            assert!(d.message.contains(words), "{src}: {}", d.message);
            let col = if at.is_empty() {
                src.len()
            } else {
                src.find(at).unwrap_or(usize::MAX)
            };
            assert_eq!(d.span.start, col, "{src}: {}", d.message);
        }
    }
}
