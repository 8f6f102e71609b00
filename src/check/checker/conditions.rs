//! The side conditions of the steps as the author wrote them: an assumed one as its `assume`
//! line (`author_conditions`), one nobody assumed as the divisor written in the steps' sides and
//! the `let`s they use (`derived_conditions`).

use crate::check::scope::Checker;
use crate::check::trace::*;
use crate::lang::ast::{BinOp, Expr, ExprKind};
use crate::lang::eval::Value;
use std::collections::HashMap;

impl Checker<'_> {
    /// The assumed side conditions of the steps from `items[from..]` written as the author
    /// wrote them: a condition that an `assume E ≠ 0` in force states is shown as `E ≠ 0`
    /// (`χ ≠ 0`, `‖p‖ ≠ 0`), not as the normal form of `E` (`√(p_x² + …) ≠ 0`). A condition
    /// that is only a multiple of the assumed one keeps its normal form.
    pub(super) fn author_conditions(&mut self, from: usize) {
        self.derived_conditions(from);
        if self.sec.nonzero.is_empty() {
            return;
        }
        let written: Vec<(String, String)> = self
            .sec
            .nonzero
            .iter()
            .map(|(e, p)| {
                let normal = self.sec.ctx.display(&self.simplify_condition(p));
                // `assume a ≠ b` is kept as the relation (its expression `a - b` spans it).
                let text = self.text(e.span);
                let author = if text.contains('≠') || text.contains("!=") {
                    text
                } else {
                    format!("{text} ≠ 0")
                };
                (format!("{normal} ≠ 0"), author)
            })
            .collect();
        for it in self.items.iter_mut().skip(from) {
            let Item::Step(tr) = it else {
                continue;
            };
            for c in tr.side_conditions.iter_mut().filter(|c| c.assumed) {
                let found = written.iter().find_map(|(normal, author)| {
                    let rest = c.text.strip_prefix(normal.as_str())?;
                    (rest.is_empty() || rest.starts_with(", ")).then(|| format!("{author}{rest}"))
                });
                if let Some(text) = found {
                    *c = SideCondition::new(text, true);
                }
            }
        }
    }

    /// The side conditions nobody assumed of the steps from `items[from..]` written as the
    /// author wrote the divisor that produced them: a division `a / D` (or `D⁻¹`) by a scalar
    /// requires `D ≠ 0`, and a condition whose normal form is that of `D` is shown as `D ≠ 0`
    /// as written, with the `let` names the author used (`x/d` gives `d ≠ 0`, not
    /// `x² + y² ≠ 0`; `v/|v|` gives `|v| ≠ 0`, not `√(v_x² + …) ≠ 0`). The divisors are those
    /// of the steps' sides and of the `let`s they use, each evaluated in the statement's
    /// context after its steps are decided (a divisor that evaluates otherwise, as under a
    /// `with`, matches nothing and the condition keeps its normal form). Conditions that no
    /// divisor written produced (a builtin's own, such as `slerp`'s) keep their normal form.
    fn derived_conditions(&mut self, from: usize) {
        /// The most divisors evaluated for one statement.
        const MAX_DIVISORS: usize = 32;
        let mut roots: Vec<Expr> = Vec::new();
        for it in self.items.iter().skip(from) {
            let Item::Step(tr) = it else {
                continue;
            };
            if tr.side_conditions.iter().all(|c| c.assumed) {
                continue;
            }
            roots.extend(tr.lhs.expr.iter().chain(tr.rhs.expr.iter()).cloned());
        }
        if roots.is_empty() {
            return;
        }
        // The divisors in the order they are written, through the `let`s the sides use.
        fn divisors(
            e: &Expr,
            lets: &HashMap<String, Expr>,
            seen: &mut Vec<String>,
            out: &mut Vec<Expr>,
        ) {
            match &e.kind {
                ExprKind::Binary {
                    op: BinOp::Div,
                    rhs,
                    ..
                } => out.push((**rhs).clone()),
                ExprKind::Pow { base, exp: -1 } => out.push((**base).clone()),
                ExprKind::Name(n) if !seen.contains(n) => {
                    seen.push(n.clone());
                    if let Some(v) = lets.get(n) {
                        divisors(v, lets, seen, out);
                    }
                }
                _ => {}
            }
            crate::lang::ast::for_each_child(e, &mut |c| divisors(c, lets, seen, out));
        }
        let mut found: Vec<Expr> = Vec::new();
        let mut seen: Vec<String> = Vec::new();
        for r in &roots {
            divisors(r, &self.env.lets, &mut seen, &mut found);
        }
        let mut written: Vec<(String, String)> = Vec::new();
        for d in found {
            if written.len() >= MAX_DIVISORS {
                break;
            }
            let mut author = self.text(d.span);
            // `x/(x² + y²)`: the divisor without the parentheses that group it.
            if author.starts_with('(') && author.ends_with(')') {
                let inner = &author[1..author.len() - 1];
                let mut depth = 0i32;
                let balanced = inner.chars().all(|ch| {
                    match ch {
                        '(' => depth += 1,
                        ')' => depth -= 1,
                        _ => {}
                    }
                    depth >= 0
                }) && depth == 0;
                if balanced {
                    author = inner.trim().to_string();
                }
            }
            if author.is_empty() || written.iter().any(|(_, a)| *a == author) {
                continue;
            }
            let Ok(Value::Scalar(x)) = self.eval_exact(&d) else {
                continue;
            };
            let Some(num) = x.num().filter(|_| x.err().is_none()) else {
                continue;
            };
            if num.is_zero() || num.as_constant().is_some() {
                continue;
            }
            let normal = self.sec.ctx.display(&self.simplify_condition(num));
            written.push((format!("{normal} ≠ 0"), format!("{author} ≠ 0")));
        }
        if written.is_empty() {
            return;
        }
        for it in self.items.iter_mut().skip(from) {
            let Item::Step(tr) = it else {
                continue;
            };
            for c in tr.side_conditions.iter_mut().filter(|c| !c.assumed) {
                let found = written.iter().find_map(|(normal, author)| {
                    let rest = c.text.strip_prefix(normal.as_str())?;
                    (rest.is_empty() || rest.starts_with(", ")).then(|| format!("{author}{rest}"))
                });
                if let Some(text) = found {
                    *c = SideCondition::new(text, false);
                }
            }
        }
    }
}
