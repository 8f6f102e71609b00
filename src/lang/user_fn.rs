//! User functions: `let f(x, y) = EXPR`, applied as `f(a, b)`.
//!
//! A function is its parameters and its body, kept in [`Env::fns`]. A call is expanded
//! syntactically: the body with every parameter replaced by the argument's expression
//! ([`expand_calls`], which the checker runs over each statement with the functions in force,
//! storing the result in the call's `expansion`). Every analysis that walks the syntax tree
//! through [`for_each_child`] (names, angles, the laws pass, the evaluator) therefore sees the
//! body after substitution, so the body's other names are resolved as a `let`'s are: where the
//! call is evaluated, with the assumptions in force there. Parameters shadow declared names
//! and `let`s of the same spelling inside the body; a part of a parameter (`q_w` for a
//! parameter `q`) is an error, since the argument may be any expression.
//!
//! A body may call only functions defined before it and never reaches its own function
//! ([`check_definition`]), so expansions end; their size is bounded ([`MAX_EXPANSION_NODES`]).
//! This module knows nothing of evaluation (the audit has its own way of applying a function).

use super::ast::{for_each_child, Cond, CondKind, DeclKind, Expr, ExprKind, Func, Ident};
use super::env::Env;
pub use super::env::UserFn;

/// The most nodes the expansion of one call may have.
const MAX_EXPANSION_NODES: usize = 100_000;

/// The deepest nesting of calls inside calls an expansion follows.
const MAX_CALL_DEPTH: usize = 64;

/// `f(a, b)` as the messages write it: the name and the parameters or arguments.
pub fn signature(name: &str, params: &[Ident]) -> String {
    let ps: Vec<&str> = params.iter().map(|p| p.name.as_str()).collect();
    format!("{name}({})", ps.join(", "))
}

/// Rebuilds `e` with `f` applied to each direct subexpression (the rebuilding counterpart of
/// [`for_each_child`]). A call's expansion is dropped: it is expanded again afterwards.
fn map_children(e: &Expr, f: &mut dyn FnMut(&Expr) -> Expr) -> Expr {
    let bx = |x: &Expr, f: &mut dyn FnMut(&Expr) -> Expr| Box::new(f(x));
    let kind = match &e.kind {
        k @ (ExprKind::Number(_)
        | ExprKind::Pi
        | ExprKind::Unit(_)
        | ExprKind::Name(_)
        | ExprKind::Str(_)) => k.clone(),
        ExprKind::Neg(x) => ExprKind::Neg(bx(x, f)),
        ExprKind::Conj(x) => ExprKind::Conj(bx(x, f)),
        ExprKind::Transpose(x) => ExprKind::Transpose(bx(x, f)),
        ExprKind::Degrees(x) => ExprKind::Degrees(bx(x, f)),
        ExprKind::Pow { base, exp } => ExprKind::Pow {
            base: bx(base, f),
            exp: *exp,
        },
        ExprKind::Norm { arg, style } => ExprKind::Norm {
            arg: bx(arg, f),
            style: *style,
        },
        ExprKind::Binary { op, lhs, rhs } => ExprKind::Binary {
            op: *op,
            lhs: bx(lhs, f),
            rhs: bx(rhs, f),
        },
        ExprKind::Index { base, indices } => ExprKind::Index {
            base: bx(base, f),
            indices: indices.iter().map(&mut *f).collect(),
        },
        ExprKind::Call { func, args } => ExprKind::Call {
            func: *func,
            args: args.iter().map(&mut *f).collect(),
        },
        ExprKind::Quat(parts) => {
            let [x, y, z, w] = &**parts;
            ExprKind::Quat(Box::new([f(x), f(y), f(z), f(w)]))
        }
        ExprKind::QuatParts { vector, scalar } => ExprKind::QuatParts {
            vector: bx(vector, f),
            scalar: bx(scalar, f),
        },
        ExprKind::Vector(items) => ExprKind::Vector(items.iter().map(&mut *f).collect()),
        ExprKind::Matrix(rows) => ExprKind::Matrix(
            rows.iter()
                .map(|r| r.iter().map(&mut *f).collect())
                .collect(),
        ),
        ExprKind::Apply { name, args, .. } => ExprKind::Apply {
            name: name.clone(),
            args: args.iter().map(&mut *f).collect(),
            expansion: None,
        },
        ExprKind::If { cond, then, els } => ExprKind::If {
            cond: Box::new(map_cond(cond, f)),
            then: bx(then, f),
            els: bx(els, f),
        },
    };
    Expr {
        kind,
        span: e.span,
        grouped: e.grouped,
    }
}

/// Rebuilds a condition of `if` with `f` applied to the sides of its relations.
fn map_cond(c: &Cond, f: &mut dyn FnMut(&Expr) -> Expr) -> Cond {
    let kind = match &c.kind {
        CondKind::Rel { rel, lhs, rhs } => CondKind::Rel {
            rel: *rel,
            lhs: f(lhs),
            rhs: f(rhs),
        },
        CondKind::And(a, b) => CondKind::And(Box::new(map_cond(a, f)), Box::new(map_cond(b, f))),
        CondKind::Or(a, b) => CondKind::Or(Box::new(map_cond(a, f)), Box::new(map_cond(b, f))),
        CondKind::Not(a) => CondKind::Not(Box::new(map_cond(a, f))),
    };
    Cond { kind, span: c.span }
}

/// The part `q_x`, `q_y`, `q_z`, `q_w` or `q_v` of a parameter, as the operations that take it
/// from any argument: `vector(A)[1]` … `vector(A)[3]`, `scalar(A)`, `vector(A)` (`vector` and
/// `scalar` take a quaternion or a vector, as the parts of a declared name do). `None` for a
/// name that is not such a part.
fn part_of(_base: &str, part: &str) -> Option<(Func, Option<u32>)> {
    match part {
        "x" => Some((Func::Vector, Some(1))),
        "y" => Some((Func::Vector, Some(2))),
        "z" => Some((Func::Vector, Some(3))),
        "w" => Some((Func::Scalar, None)),
        "v" => Some((Func::Vector, None)),
        _ => None,
    }
}

/// `body` with each parameter replaced by its argument (simultaneously: the arguments are not
/// searched for parameters), and each part of a parameter (`q_x`, `q_w`, `q_v`) by that part
/// of its argument.
fn substitute(body: &Expr, params: &[Ident], args: &[Expr]) -> Expr {
    if let ExprKind::Name(n) = &body.kind {
        if let Some(a) = params.iter().position(|p| &p.name == n) {
            if let Some(arg) = args.get(a) {
                let mut arg = arg.clone();
                // The argument keeps its own grouping; it stands where the parameter stood.
                arg.grouped = true;
                return arg;
            }
        }
        if let Some((base, part)) = n.rsplit_once('_') {
            let at = params.iter().position(|p| p.name == base);
            if let (Some(arg), Some((func, index))) =
                (at.and_then(|a| args.get(a)), part_of(base, part))
            {
                let span = body.span;
                let mut arg = arg.clone();
                arg.grouped = true;
                let call = Expr::new(
                    ExprKind::Call {
                        func,
                        args: vec![arg],
                    },
                    span,
                );
                return match index {
                    Some(i) => Expr::new(
                        ExprKind::Index {
                            base: Box::new(call),
                            indices: vec![Expr::new(
                                ExprKind::Number(num_rational::BigRational::from_integer(i.into())),
                                span,
                            )],
                        },
                        span,
                    ),
                    None => call,
                };
            }
        }
    }
    map_children(body, &mut |c| substitute(c, params, args))
}

fn count_nodes(e: &Expr, budget: &mut usize) {
    *budget = budget.saturating_sub(1);
    if *budget > 0 {
        for_each_child(e, &mut |c| count_nodes(c, budget));
    }
}

/// Why a call has no expansion.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ExpandError {
    /// The name is not a function where the call is (it was redefined without parameters).
    NotAFunction(String),
    /// The call has the wrong number of arguments: the function's signature, how many it
    /// takes and how many it was given.
    Arity {
        /// `f(x, y)`.
        signature: String,
        /// The number of parameters.
        takes: usize,
        /// The number of arguments.
        found: usize,
    },
    /// The calls inside the named function nest more than 64 deep.
    TooDeep(String),
    /// The expansion of a call of the named function has more than [`MAX_EXPANSION_NODES`]
    /// nodes.
    TooLarge(String),
}

impl std::fmt::Display for ExpandError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExpandError::NotAFunction(name) => write!(
                f,
                "`{name}` is not a function here (it was redefined without parameters)"
            ),
            ExpandError::Arity {
                signature,
                takes,
                found,
            } => write!(
                f,
                "`{signature}` takes {takes} argument{}, found {found}",
                if *takes == 1 { "" } else { "s" }
            ),
            ExpandError::TooDeep(name) => write!(
                f,
                "the calls inside `{name}` nest more than {MAX_CALL_DEPTH} deep"
            ),
            ExpandError::TooLarge(name) => write!(
                f,
                "the expansion of `{name}(…)` has more than {MAX_EXPANSION_NODES} nodes; define a `let` for a repeated argument or split the function"
            ),
        }
    }
}

impl std::error::Error for ExpandError {}

/// The expansion of the call `name(args)` with the functions of `env`: the body with the
/// parameters replaced by the arguments, its own calls expanded. The error says why there is
/// none: an unknown function, a wrong number of arguments, an expansion too deep or too large.
pub fn expand_call(env: &Env, name: &str, args: &[Expr]) -> Result<Expr, ExpandError> {
    let mut budget = MAX_EXPANSION_NODES;
    expand_at(env, name, args, 0, &mut budget)
}

/// The expansion of one call; `budget` is the number of nodes the whole expansion may still
/// build (every nested expansion spends its size), so a chain of doublings stops early.
fn expand_at(
    env: &Env,
    name: &str,
    args: &[Expr],
    depth: usize,
    budget: &mut usize,
) -> Result<Expr, ExpandError> {
    let Some(def) = env.fns.get(name) else {
        return Err(ExpandError::NotAFunction(name.to_string()));
    };
    if def.params.len() != args.len() {
        return Err(ExpandError::Arity {
            signature: signature(name, &def.params),
            takes: def.params.len(),
            found: args.len(),
        });
    }
    if depth >= MAX_CALL_DEPTH {
        return Err(ExpandError::TooDeep(name.to_string()));
    }
    let body = substitute(&def.body, &def.params, args);
    let out = expand_inner(env, &body, depth + 1, budget)?;
    let mut left = *budget;
    count_nodes(&out, &mut left);
    *budget = left;
    if left == 0 {
        return Err(ExpandError::TooLarge(name.to_string()));
    }
    Ok(out)
}

fn expand_inner(
    env: &Env,
    e: &Expr,
    depth: usize,
    budget: &mut usize,
) -> Result<Expr, ExpandError> {
    if let ExprKind::Apply { name, args, .. } = &e.kind {
        let args: Vec<Expr> = args
            .iter()
            .map(|a| expand_inner(env, a, depth, budget))
            .collect::<Result<_, _>>()?;
        let body = expand_at(env, &name.name, &args, depth, budget)?;
        return Ok(Expr {
            kind: ExprKind::Apply {
                name: name.clone(),
                args,
                expansion: Some(Box::new(body)),
            },
            span: e.span,
            grouped: e.grouped,
        });
    }
    let mut failure = None;
    if !has_call(e) {
        return Ok(e.clone());
    }
    let out = map_children(e, &mut |c| {
        if failure.is_some() {
            return c.clone();
        }
        match expand_inner(env, c, depth, budget) {
            Ok(x) => x,
            Err(m) => {
                failure = Some(m);
                c.clone()
            }
        }
    });
    match failure {
        Some(m) => Err(m),
        None => Ok(out),
    }
}

/// `e` with every call expanded with the functions of `env`. A call that cannot be expanded
/// keeps no expansion (the evaluator reports why, at the call); `e` is returned unchanged when
/// it has no call.
pub fn expand_calls(env: &Env, e: &Expr) -> Expr {
    if !has_call(e) {
        return e.clone();
    }
    if let ExprKind::Apply { name, args, .. } = &e.kind {
        let args: Vec<Expr> = args.iter().map(|a| expand_calls(env, a)).collect();
        let expansion = expand_call(env, &name.name, &args).ok().map(Box::new);
        return Expr {
            kind: ExprKind::Apply {
                name: name.clone(),
                args,
                expansion,
            },
            span: e.span,
            grouped: e.grouped,
        };
    }
    map_children(e, &mut |c| expand_calls(env, c))
}

/// Whether `e` applies a user function anywhere.
pub fn has_call(e: &Expr) -> bool {
    if matches!(e.kind, ExprKind::Apply { .. }) {
        return true;
    }
    let mut found = false;
    for_each_child(e, &mut |c| found = found || has_call(c));
    found
}

/// Every name written in `e`, calls' names included, the arguments of calls walked (not their
/// expansions).
fn written_names(e: &Expr, out: &mut Vec<(String, crate::lang::Span, bool)>) {
    match &e.kind {
        ExprKind::Name(n) => out.push((n.clone(), e.span, false)),
        ExprKind::Apply { name, args, .. } => {
            out.push((name.name.clone(), name.span, true));
            for a in args {
                written_names(a, out);
            }
        }
        _ => for_each_child(e, &mut |c| written_names(c, out)),
    }
}

/// Whether `n` names something of `env` a body may use: a declared symbol or one of its parts,
/// a `let`, a function, or `I`.
fn known(env: &Env, n: &str) -> bool {
    if n == "I" || env.decls.contains_key(n) || env.lets.contains_key(n) || env.fns.contains_key(n)
    {
        return true;
    }
    match n.rsplit_once('_') {
        Some((base, comp)) => match env.decls.get(base) {
            Some(DeclKind::Quaternion) => matches!(comp, "x" | "y" | "z" | "w" | "v"),
            Some(DeclKind::Vector) => matches!(comp, "x" | "y" | "z"),
            Some(DeclKind::Matrix) => true,
            _ => false,
        },
        None => false,
    }
}

/// The functions `e` reaches, directly or through `let`s and other functions, searched for
/// `target`: the chain of names from `e` to it, if any.
fn path_to(env: &Env, e: &Expr, target: &str) -> Option<Vec<String>> {
    let mut seen: Vec<String> = Vec::new();
    let mut stack: Vec<(String, Vec<String>)> = Vec::new();
    let mut first = Vec::new();
    written_names(e, &mut first);
    for (n, _, _) in first {
        stack.push((n.clone(), vec![n]));
    }
    while let Some((n, path)) = stack.pop() {
        if n == target {
            return Some(path);
        }
        if seen.contains(&n) || seen.len() > 10_000 {
            continue;
        }
        seen.push(n.clone());
        let body = match (env.fns.get(&n), env.lets.get(&n)) {
            (Some(f), _) => &f.body,
            (None, Some(l)) => l,
            _ => continue,
        };
        let mut more = Vec::new();
        written_names(body, &mut more);
        for (m, _, _) in more {
            let mut p = path.clone();
            p.push(m.clone());
            stack.push((m, p));
        }
    }
    None
}

/// Checks the definition `let name(params) = body` against the environment in force before
/// it: distinct parameters that are no function's name, no part of a parameter in the body,
/// every other name defined before the line, and no call that reaches the function itself
/// (recursion). The error is a span and a message.
pub fn check_definition(
    env: &Env,
    name: &Ident,
    params: &[Ident],
    body: &Expr,
) -> Result<(), (crate::lang::Span, String)> {
    for (i, p) in params.iter().enumerate() {
        if params
            .get(..i)
            .is_some_and(|ps| ps.iter().any(|q| q.name == p.name))
        {
            return Err((p.span, format!("the parameter `{}` is named twice", p.name)));
        }
        if p.name == name.name || env.fns.contains_key(&p.name) {
            return Err((
                p.span,
                format!(
                    "the parameter `{}` has the name of a function; functions are not passed as arguments, so give the parameter another name",
                    p.name
                ),
            ));
        }
    }
    let mut names = Vec::new();
    written_names(body, &mut names);
    for (n, span, call) in &names {
        if *n == name.name {
            let what = if *call { "calls" } else { "names" };
            return Err((
                *span,
                format!(
                    "the body of `{}` {what} `{n}` itself: recursion is not supported (a function may use only the functions defined before it)",
                    signature(&name.name, params)
                ),
            ));
        }
        if params.iter().any(|p| p.name == *n) {
            continue;
        }
        if let Some((base, part)) = n.rsplit_once('_') {
            if params.iter().any(|p| p.name == base) && part_of(base, part).is_none() {
                return Err((
                    *span,
                    format!(
                        "`{n}` is not a part of the parameter `{base}`: the parts of a parameter are `{base}_x`, `{base}_y`, `{base}_z`, `{base}_w` and `{base}_v`, those of its argument (the parameter shadows a declared `{base}`)"
                    ),
                ));
            }
        }
        if !known(env, n) {
            return Err((
                *span,
                format!(
                    "`{n}` is not defined before this line: the body of a function may use only the names, `let`s and functions defined before it (so a function cannot call itself or a later function)"
                ),
            ));
        }
    }
    if let Some(path) = path_to(env, body, &name.name) {
        return Err((
            name.span,
            format!(
                "`{}` would reach itself through {}: recursion is not supported",
                name.name,
                path.iter()
                    .map(|p| format!("`{p}`"))
                    .collect::<Vec<_>>()
                    .join(" → ")
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::{parse, StmtKind};

    fn env_with(src: &str) -> (Env, Vec<crate::lang::Stmt>) {
        let (file, diags) = parse(src);
        assert!(diags.is_empty(), "{diags:?}");
        let mut env = Env::default();
        let mut rest = Vec::new();
        for st in file.stmts {
            match &st.kind {
                StmtKind::Decl(d) => d.names.iter().for_each(|n| env.declare(&n.name, d.kind)),
                StmtKind::Let(l) => match &l.params {
                    Some(ps) => {
                        check_definition(&env, &l.name, ps, &l.value).expect("definition");
                        env.fns.insert(
                            l.name.name.clone(),
                            UserFn {
                                params: ps.clone(),
                                body: l.value.clone(),
                                line: st.line,
                            },
                        );
                    }
                    None => {
                        env.lets.insert(l.name.name.clone(), l.value.clone());
                    }
                },
                _ => rest.push(st),
            }
        }
        (env, rest)
    }

    fn show_expansion(src: &str) -> String {
        let (env, rest) = env_with(src);
        let Some(StmtKind::Show(e)) = rest.last().map(|s| &s.kind) else {
            panic!("no show")
        };
        let e = expand_calls(&env, e);
        let ExprKind::Apply {
            expansion: Some(b), ..
        } = &e.kind
        else {
            panic!("not expanded: {e:?}")
        };
        crate::lang::to_source(b)
    }

    #[test]
    fn parameters_are_replaced_simultaneously() {
        let s = show_expansion("scalar x, y\nlet f(x, y) = x - 2 y\nshow f(y, x + 1)\n");
        assert_eq!(s, "y - 2 (x + 1)");
    }

    #[test]
    fn nested_calls_expand_through_earlier_functions() {
        let s = show_expansion(
            "quaternion q\nvector v\nlet rot(q, v) = q v q*\nlet twice(p, u) = rot(p, rot(p, u))\nshow twice(q, v)\n",
        );
        // The body is a call of `rot`, itself expanded: `q rot(q, v) q*`.
        assert_eq!(s, "rot(q, rot(q, v))");
        let (env, rest) = env_with(
            "quaternion q\nvector v\nlet rot(q, v) = q v q*\nlet twice(p, u) = rot(p, rot(p, u))\nshow twice(q, v)\n",
        );
        let Some(StmtKind::Show(e)) = rest.last().map(|s| &s.kind) else {
            panic!("no show")
        };
        let e = expand_calls(&env, e);
        let ExprKind::Apply {
            expansion: Some(outer),
            ..
        } = &e.kind
        else {
            panic!("not expanded")
        };
        let ExprKind::Apply {
            expansion: Some(inner),
            ..
        } = &outer.kind
        else {
            panic!("the inner call is not expanded")
        };
        assert_eq!(crate::lang::to_source(inner), "q rot(q, v) q*");
    }

    #[test]
    fn recursion_and_parts_of_parameters_are_refused() {
        let (file, _) = parse("scalar x\nlet f(x) = f(x) + 1\n");
        let StmtKind::Let(l) = &file.stmts[1].kind else {
            panic!()
        };
        let env = env_with("scalar x\n").0;
        let (_, m) = check_definition(&env, &l.name, l.params.as_deref().unwrap_or(&[]), &l.value)
            .expect_err("recursive");
        assert!(m.contains("recursion"), "{m}");
        // A component of a parameter is that component of the argument; any other `q_…` is not.
        let env = env_with("quaternion q\n").0;
        for (src, ok) in [
            ("let w(q) = q_w q_x + q_v", true),
            ("let w(q) = q_t", false),
        ] {
            let (file, _) = parse(&format!("quaternion q\n{src}\n"));
            let StmtKind::Let(l) = &file.stmts[1].kind else {
                panic!()
            };
            let r = check_definition(&env, &l.name, l.params.as_deref().unwrap_or(&[]), &l.value);
            match r {
                Ok(_) => assert!(ok, "{src} is refused"),
                Err((_, m)) => {
                    assert!(!ok, "{src}: {m}");
                    assert!(m.contains("not a part of the parameter"), "{m}");
                }
            }
        }
        let (file, _) = parse("quaternion q\nlet w(q) = q_x + q_w\n");
        let StmtKind::Let(l) = &file.stmts[1].kind else {
            panic!()
        };
        let params = l.params.as_deref().unwrap_or(&[]);
        let Some(arg) = crate::lang::parser::parse_expr("(1, 2, 3, 4)").0 else {
            panic!("an expression")
        };
        let e = substitute(&l.value, params, &[arg]);
        assert_eq!(
            crate::lang::to_source(&e),
            "vector((1, 2, 3, 4))[1] + scalar((1, 2, 3, 4))"
        );
    }

    #[test]
    fn a_doubling_chain_is_bounded() {
        let mut src = String::from("scalar x\nlet f0(x) = x\n");
        for k in 1..=20 {
            src.push_str(&format!("let f{k}(x) = f{}(x) f{}(x)\n", k - 1, k - 1));
        }
        let (env, _) = env_with(&src);
        let (arg, _) = crate::lang::parse_expr("x");
        let arg = arg.expect("arg");
        let e = expand_call(&env, "f20", &[arg]).expect_err("too large");
        assert!(matches!(e, ExpandError::TooLarge(_)), "{e:?}");
        assert!(e.to_string().contains("nodes"), "{e}");
    }
}
