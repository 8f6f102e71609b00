//! Calls of user functions in the evaluator: the body after substitution (`lang::user_fn`),
//! with a failure inside the body reported at the call.

use super::{err, kind_name, Domain, ErrorKind, EvalError, Evaluator, Value};
use crate::lang::ast::{Expr, Ident};
use crate::lang::diag::{Message, Span};
use crate::lang::user_fn::{expand_call, signature, UserFn};

/// The message for a function's name written without its arguments.
pub(super) fn used_without_arguments(n: &str, f: &UserFn) -> Message {
    let s = signature(n, &f.params);
    Message::text(format!("`{n}` is a function (defined on "))
        .line(f.line)
        .and(format!("): call it with its arguments, as `{s}`"))
}

impl<D: Domain> Evaluator<'_, D> {
    /// `name(args)`: the expansion the checker stored, or one made here (an expression
    /// evaluated outside a statement); a failure inside the body is reported at the call, with
    /// the kinds of the arguments.
    pub(super) fn apply(
        &mut self,
        name: &Ident,
        args: &[Expr],
        expansion: Option<&Expr>,
        span: Span,
    ) -> Result<Value<D::S>, EvalError> {
        let made;
        let body = match expansion {
            Some(b) => b,
            None => {
                made = expand_call(self.env, &name.name, args)
                    .map_err(|m| err(span, ErrorKind::Type, m.to_string()))?;
                &made
            }
        };
        let r = self.eval(body);
        let Err(e) = r else { return r };
        // A failure inside an argument is where the argument is written; the engine's limits
        // and retries keep their place and kind.
        let inside_args = args
            .iter()
            .any(|a| a.span.start <= e.span.start && e.span.end <= a.span.end);
        if inside_args || matches!(e.kind, ErrorKind::WorkLimit | ErrorKind::NeedsField(_)) {
            return Err(e);
        }
        let Some(def) = self.env.fns.get(&name.name) else {
            return Err(e);
        };
        let mut kinds = Vec::new();
        for (p, a) in def.params.iter().zip(args) {
            let k = match self.eval(a) {
                Ok(v) => kind_name(&v).to_string(),
                Err(_) => "no value".to_string(),
            };
            kinds.push(format!("`{}` is {k}", p.name));
        }
        Err(EvalError {
            span,
            message: Message::text(format!(
                "in this call of `{}` (defined on ",
                signature(&name.name, &def.params)
            ))
            .line(def.line)
            .and(format!("), where {}: ", kinds.join(", ")))
            .then(&e.message),
            kind: e.kind,
        })
    }
}
