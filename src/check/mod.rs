//! The checker: decides every step of a proof file exactly, finds witnesses, tries the usual
//! slips, evaluates in `f64` beside the exact verdict, and builds the [`FileTrace`].

mod hints;
pub mod trace;

use crate::exact::ctx::{Ctx, GenKind};
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::point::{choose_point, Point};
use crate::exact::poly::{Poly, Var};
use crate::geom::Quat;
use crate::lang::ast::{
    Assume, ChainItem, Claim, DeclKind, Expr, ExprKind, File, MetaKey, Rel, Stmt, StmtKind, Subst,
};
use crate::lang::diag::{render_diagnostic, Diagnostic, SourceMap, Span};
use crate::lang::domain::{ExactDomain, F64Domain};
use crate::lang::eval::{kind_name, scan_angle_denominators, Env, EvalError, Evaluator, Value};
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_traits::ToPrimitive;
use std::collections::HashMap;
use std::rc::Rc;
pub use trace::*;

/// How many points are tried for a witness.
const WITNESS_TRIES: u64 = 40;

/// Checks the source of one proof file.
pub fn check_source(path: &str, src: &str) -> FileTrace {
    // A byte-order mark is not part of the text.
    let src = src.strip_prefix('\u{feff}').unwrap_or(src);
    let (file, diags) = crate::lang::parse(src);
    let map = SourceMap::new(src);
    let syntax_errors = diags
        .iter()
        .map(|d| {
            let lc = map.line_col(d.span.start);
            SyntaxError {
                line: lc.line,
                column: lc.col,
                message: d.message.clone(),
                rendered: render_diagnostic(path, src, d),
            }
        })
        .collect();
    let mut ck = Checker::new(path, src);
    ck.run(&file);
    FileTrace {
        path: path.to_string(),
        title: ck.title,
        source: ck.source,
        syntax_errors,
        unreadable: None,
        items: ck.items,
    }
}

/// Checks a file on disk.
pub fn check_path(path: &std::path::Path) -> FileTrace {
    let shown = path.display().to_string();
    match std::fs::read(path) {
        Ok(bytes) => match String::from_utf8(bytes) {
            Ok(src) => check_source(&shown, &src),
            Err(_) => unreadable(&shown, "the file is not valid UTF-8"),
        },
        Err(e) => unreadable(&shown, &format!("cannot read the file: {e}")),
    }
}

fn unreadable(path: &str, why: &str) -> FileTrace {
    FileTrace {
        path: path.to_string(),
        title: None,
        source: None,
        syntax_errors: Vec::new(),
        unreadable: Some(why.to_string()),
        items: Vec::new(),
    }
}

/// The state of one section: its context and assumptions.
struct Section {
    ctx: Rc<Ctx>,
    /// Side conditions `e ≠ 0` in force.
    nonzero: Vec<(Expr, Poly)>,
    /// Unit constraints in force: the constrained symbol and its components.
    units: Vec<(String, Vec<String>)>,
}

impl Section {
    fn new() -> Section {
        Section {
            ctx: Rc::new(Ctx::new()),
            nonzero: Vec::new(),
            units: Vec::new(),
        }
    }
}

struct Checker<'a> {
    path: &'a str,
    src: &'a str,
    env: Env,
    dens: HashMap<String, u32>,
    sec: Section,
    title: Option<String>,
    source: Option<String>,
    items: Vec<Item>,
    /// Within one claim: the last expression of the chain that was evaluated (the first
    /// expression, then each step's right side), the number of substitutions in force and the
    /// number of generators before it was evaluated, and its value, so that the next step's
    /// left side is not evaluated again when that would give the same value.
    last_eval: Option<(Expr, usize, usize, Value<Ex>)>,
}

/// The outcome of comparing two exact values.
enum Outcome {
    Holds,
    Fails { signs: Vec<(Var, i64)> },
    SignAmbiguous,
}

/// A failing branch: its label, its sides and the sign assignment under which it fails.
type Failing = (String, Sides, Vec<(Var, i64)>);

/// Both sides flattened to components, with their shape for display.
struct Sides {
    lhs: Vec<Ex>,
    rhs: Vec<Ex>,
    shape: Shape,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Shape {
    Scalar,
    Vector,
    Quat,
    Matrix(usize, usize),
}

fn flatten<T: Scalar>(v: &Value<T>) -> Option<(Vec<T>, Shape)> {
    match v {
        Value::Scalar(s) => Some((vec![s.clone()], Shape::Scalar)),
        Value::Vector(v) => Some((vec![v.x.clone(), v.y.clone(), v.z.clone()], Shape::Vector)),
        Value::Quat(q) => Some((
            vec![q.x.clone(), q.y.clone(), q.z.clone(), q.w.clone()],
            Shape::Quat,
        )),
        Value::Matrix(m) => Some((m.entries().to_vec(), Shape::Matrix(m.rows(), m.cols()))),
        _ => None,
    }
}

/// Brings two values to a common kind: a scalar or vector meeting a quaternion is embedded.
fn align<T: Scalar>(a: Value<T>, b: Value<T>) -> Result<(Vec<T>, Vec<T>, Shape), String> {
    let embed = |v: Value<T>| -> Value<T> {
        match v {
            Value::Scalar(s) => Value::Quat(Quat::from_scalar(s)),
            Value::Vector(x) => Value::Quat(Quat::from_vector(x)),
            o => o,
        }
    };
    let (a, b) = match (&a, &b) {
        (Value::Quat(_), Value::Scalar(_) | Value::Vector(_)) => (a, embed(b)),
        (Value::Scalar(_) | Value::Vector(_), Value::Quat(_)) => (embed(a), b),
        _ => (a, b),
    };
    let (x, sa) = flatten(&a).ok_or_else(|| format!("cannot compare {}", kind_name(&a)))?;
    let (y, sb) = flatten(&b).ok_or_else(|| format!("cannot compare {}", kind_name(&b)))?;
    if sa != sb {
        return Err(format!(
            "type error: the two sides are {} and {}",
            kind_name(&a),
            kind_name(&b)
        ));
    }
    Ok((x, y, sa))
}

fn show_components(parts: &[String], shape: Shape) -> String {
    match shape {
        Shape::Scalar => parts.first().cloned().unwrap_or_default(),
        Shape::Vector => format!("[{}]", parts.join(", ")),
        Shape::Quat => format!("({})", parts.join(", ")),
        Shape::Matrix(r, c) => {
            let rows: Vec<String> = (0..r)
                .map(|i| format!("[{}]", parts[i * c..(i + 1) * c].join(", ")))
                .collect();
            format!("[{}]", rows.join(", "))
        }
    }
}

fn fmt_f64(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if (1e-4..1e6).contains(&a) {
        let s = format!("{x:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
        if s == "-0" {
            "0".into()
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    }
}

/// A difference in scientific notation with two significant digits.
pub fn fmt_diff(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e-3 {
        fmt_f64(x)
    } else {
        format!("{x:.1e}")
    }
}

impl<'a> Checker<'a> {
    fn new(path: &'a str, src: &'a str) -> Self {
        Checker {
            path,
            src,
            env: Env::default(),
            dens: HashMap::new(),
            sec: Section::new(),
            title: None,
            source: None,
            items: Vec::new(),
            last_eval: None,
        }
    }

    fn text(&self, span: Span) -> String {
        self.src
            .get(span.start..span.end)
            .unwrap_or("")
            .trim()
            .to_string()
    }

    fn render(&self, span: Span, message: &str) -> String {
        render_diagnostic(self.path, self.src, &Diagnostic::new(span, message))
    }

    fn run(&mut self, file: &File) {
        for st in &file.stmts {
            self.stmt(st);
        }
    }

    fn error_item(&mut self, st_line: usize, relation: &str, e: &EvalError, lhs: String) {
        let diagnostic = Some(self.render(e.span, &e.message));
        self.items.push(Item::Step(StepTrace {
            line: st_line,
            relation: relation.into(),
            verdict: Verdict::Error,
            message: e.message.clone(),
            lhs,
            rhs: String::new(),
            against_line: st_line,
            across: Vec::new(),
            by: None,
            erratum: None,
            side_conditions: Vec::new(),
            witness: None,
            hints: Vec::new(),
            recovery: None,
            float: None,
            diagnostic,
        }));
    }

    fn eval_exact(&mut self, e: &Expr) -> Result<Value<Ex>, EvalError> {
        let mut dom = ExactDomain::new(self.sec.ctx.clone(), self.dens.clone());
        let env = &self.env;
        with_ctx(&self.sec.ctx, || Evaluator::new(env, &mut dom).eval(e))
    }

    /// Whether every generator created after the first `n` is a free symbol.
    fn only_free_since(&self, n: usize) -> bool {
        let ctx = &self.sec.ctx;
        (n..ctx.len()).all(|v| ctx.gen(v as Var).is_some_and(|g| g.kind == GenKind::Free))
    }

    fn eval_f64(&self, e: &Expr, pt: &Point) -> Result<Value<f64>, EvalError> {
        let mut dom = F64Domain::at(&self.sec.ctx, pt);
        dom.dens = self.dens.clone();
        Evaluator::new(&self.env, &mut dom).eval(e)
    }

    /// The base denominator of every angle for one statement: the least common multiple of
    /// the denominators its trigonometric arguments use, through the `let`s it refers to and
    /// the substitutions in force. Each statement is decided on its own, so one statement's
    /// `θ/64` does not make another's `cos θ` a polynomial of degree 64.
    fn dens_for(&self, st: &Stmt) -> HashMap<String, u32> {
        let mut exprs: Vec<&Expr> = Vec::new();
        match &st.kind {
            StmtKind::Let(l) => exprs.push(&l.value),
            StmtKind::Assume(Assume::Subst(s)) => exprs.push(&s.value),
            StmtKind::Assume(Assume::NonZero { expr }) => exprs.push(expr),
            StmtKind::Show(e) => exprs.push(e),
            StmtKind::Claim(c) => {
                exprs.push(&c.first);
                for it in &c.items {
                    match it {
                        ChainItem::Step(s) => exprs.push(&s.expr),
                        ChainItem::With(w) => exprs.extend(w.substs.iter().map(|s| &s.value)),
                        ChainItem::Invalid { .. } => {}
                    }
                }
            }
            _ => {}
        }
        exprs.extend(self.env.substs.iter().map(|(_, e)| e));
        // The `let`s reachable from these expressions.
        let mut seen: Vec<String> = Vec::new();
        let mut i = 0;
        while i < exprs.len() {
            let mut names = Vec::new();
            crate::lang::eval::collect_names(exprs[i], &mut names);
            for n in names {
                if !seen.contains(&n) {
                    if let Some(e) = self.env.lets.get(&n) {
                        exprs.push(e);
                    }
                    seen.push(n);
                }
            }
            i += 1;
        }
        let mut out: HashMap<String, BigInt> = HashMap::new();
        for e in exprs {
            scan_angle_denominators(e, &self.env, &mut out);
        }
        out.into_iter()
            .map(|(k, v)| (k, v.to_u32().unwrap_or(u32::MAX).max(1)))
            .collect()
    }

    fn stmt(&mut self, st: &Stmt) {
        self.dens = self.dens_for(st);
        self.sec.ctx.reset_work();
        match &st.kind {
            StmtKind::Meta(m) => match m.key {
                MetaKey::Title => self.title = Some(m.text.clone()),
                MetaKey::Source => self.source = Some(m.text.clone()),
                MetaKey::Section => {
                    self.env.substs.clear();
                    self.sec = Section::new();
                    self.items.push(Item::Section {
                        title: m.text.clone(),
                    });
                }
            },
            StmtKind::Decl(d) => {
                for n in &d.names {
                    self.env.declare(&n.name, d.kind);
                }
            }
            StmtKind::Let(l) => {
                self.env.lets.insert(l.name.name.clone(), l.value.clone());
                if let Err(e) = self.eval_exact(&l.value) {
                    self.error_item(st.line, "let", &e, self.text(st.span));
                }
            }
            StmtKind::Assume(a) => self.assume(st, a),
            StmtKind::Claim(c) => self.claim(st, c),
            StmtKind::Show(e) => self.show(st, e),
        }
    }

    fn check_target(&self, s: &Subst) -> Result<(), EvalError> {
        let n = &s.target.name;
        let declared = self.env.decls.contains_key(n)
            || n.rsplit_once('_')
                .is_some_and(|(b, c)| match self.env.decls.get(b) {
                    Some(DeclKind::Quaternion) => matches!(c, "x" | "y" | "z" | "w" | "v"),
                    Some(DeclKind::Vector) => matches!(c, "x" | "y" | "z"),
                    _ => false,
                });
        if !declared {
            return Err(EvalError {
                span: s.target.span,
                message: format!("`{n}` is not a declared symbol or part of one; only declared scalars, components and vector parts can be substituted"),
                kind: crate::lang::eval::ErrorKind::Undeclared,
            });
        }
        Ok(())
    }

    /// Pushes a substitution after checking that its value has the kind of its target.
    fn push_subst(&mut self, s: &Subst) -> Result<(), EvalError> {
        self.check_target(s)?;
        // The target's kind without the substitution, and the value's kind.
        let target_expr = Expr::new(ExprKind::Name(s.target.name.clone()), s.target.span);
        let before = self.eval_exact(&target_expr)?;
        let value = self.eval_exact(&s.value)?;
        let fits = matches!(
            (&before, &value),
            (Value::Scalar(_), Value::Scalar(_))
                | (Value::Vector(_), Value::Vector(_))
                | (
                    Value::Quat(_),
                    Value::Quat(_) | Value::Vector(_) | Value::Scalar(_)
                )
                | (Value::Angle(_), Value::Angle(_) | Value::Scalar(_))
                | (Value::Matrix(_), Value::Matrix(_))
        );
        if !fits {
            return Err(EvalError {
                span: s.value.span,
                message: format!(
                    "type error: `{}` is {}, but `{}` is {}",
                    s.target.name,
                    kind_name(&before),
                    self.text(s.value.span),
                    kind_name(&value)
                ),
                kind: crate::lang::eval::ErrorKind::Type,
            });
        }
        self.env
            .substs
            .push((s.target.name.clone(), s.value.clone()));
        Ok(())
    }

    fn assume(&mut self, st: &Stmt, a: &Assume) {
        match a {
            Assume::Subst(s) => {
                if let Err(e) = self.push_subst(s) {
                    self.error_item(st.line, "assume", &e, self.text(st.span));
                }
            }
            Assume::Unit { arg } => {
                let group = match &arg.kind {
                    ExprKind::Name(n) => match self.env.decls.get(n) {
                        Some(DeclKind::Vector | DeclKind::Quaternion) => {
                            Some(self.env.components(n))
                        }
                        _ => n
                            .strip_suffix("_v")
                            .filter(|b| self.env.decls.get(*b) == Some(&DeclKind::Quaternion))
                            .map(|b| {
                                let mut c = self.env.components(b);
                                c.pop();
                                c
                            }),
                    },
                    _ => None,
                };
                let Some(group) = group else {
                    let e = EvalError {
                        span: arg.span,
                        message: "a unit constraint names a declared vector or quaternion (or a vector part), as in `assume |u| = 1`".into(),
                        kind: crate::lang::eval::ErrorKind::Type,
                    };
                    self.error_item(st.line, "assume", &e, self.text(st.span));
                    return;
                };
                let mut vars = Vec::new();
                for g in &group {
                    match self.sec.ctx.free(g) {
                        Ok(v) => vars.push(v),
                        Err(_) => return,
                    }
                }
                match self.sec.ctx.impose_unit(&vars) {
                    Ok(true) => {
                        self.sec.units.push((self.text(arg.span), group.clone()));
                    }
                    _ => {
                        let e = EvalError {
                            span: arg.span,
                            message: "this unit constraint cannot be imposed: a component already has a constraint".into(),
                            kind: crate::lang::eval::ErrorKind::Type,
                        };
                        self.error_item(st.line, "assume", &e, self.text(st.span));
                    }
                }
            }
            Assume::NonZero { expr } => {
                match self.eval_exact(expr) {
                    Ok(Value::Scalar(x)) => match x.num() {
                        Some(n) if n.is_zero() => {
                            let e = EvalError { span: expr.span, message: "this side condition is false: the expression is identically zero".into(), kind: crate::lang::eval::ErrorKind::Arithmetic };
                            self.error_item(st.line, "assume", &e, self.text(st.span));
                        }
                        Some(n) => self.sec.nonzero.push((expr.clone(), n.clone())),
                        None => {}
                    },
                    Ok(other) => {
                        let e = EvalError {
                            span: expr.span,
                            message: format!(
                                "type error: a side condition is a scalar, not {}",
                                kind_name(&other)
                            ),
                            kind: crate::lang::eval::ErrorKind::Type,
                        };
                        self.error_item(st.line, "assume", &e, self.text(st.span));
                    }
                    Err(e) => self.error_item(st.line, "assume", &e, self.text(st.span)),
                }
            }
        }
    }

    fn claim(&mut self, st: &Stmt, c: &Claim) {
        self.items.push(Item::Claim {
            line: st.line,
            expr: self.text(c.first.span),
        });
        let saved = self.env.substs.len();
        let mut base: (Expr, usize) = (c.first.clone(), st.line);
        let mut across: Vec<usize> = Vec::new();
        let first_index = self.items.len();
        // The first expression must evaluate.
        let gens_before = self.sec.ctx.len();
        match self.eval_exact(&c.first) {
            Ok(v) => {
                self.last_eval = Some((c.first.clone(), self.env.substs.len(), gens_before, v))
            }
            Err(e) => {
                self.error_item(st.line, "claim", &e, self.text(c.first.span));
                self.env.substs.truncate(saved);
                return;
            }
        }
        for item in &c.items {
            match item {
                ChainItem::With(w) => {
                    for s in &w.substs {
                        if let Err(e) = self.push_subst(s) {
                            self.error_item(w.line, "with", &e, self.text(w.span));
                        }
                    }
                }
                ChainItem::Invalid { line, .. } => across.push(*line),
                ChainItem::Step(step) => {
                    let mut tr = self.decide(&base.0, &step.expr, step.rel, step.line);
                    tr.against_line = base.1;
                    tr.across = across.clone();
                    tr.by = step.by.as_ref().map(|n| n.text.clone());
                    tr.erratum = step.erratum.as_ref().map(|n| n.text.clone());
                    if step.erratum.is_some() {
                        tr.verdict = match tr.verdict {
                            Verdict::Verified => Verdict::ErratumHolds,
                            Verdict::Refuted => Verdict::Erratum,
                            v => v,
                        };
                        if tr.verdict == Verdict::ErratumHolds {
                            tr.message =
                                format!("marked erratum, but the step holds: {}", tr.message);
                        }
                    }
                    let holds = tr.verdict == Verdict::Verified;
                    if holds && step.rel != Rel::Ne {
                        base = (step.expr.clone(), step.line);
                        across.clear();
                    } else if !holds {
                        across.push(step.line);
                    }
                    self.items.push(Item::Step(tr));
                }
            }
        }
        self.last_eval = None;
        self.env.substs.truncate(saved);
        // Whether the chain recovers after each refuted step.
        let steps: Vec<(usize, Verdict, Vec<usize>)> = self.items[first_index..]
            .iter()
            .filter_map(|i| match i {
                Item::Step(s) => Some((s.line, s.verdict, s.across.clone())),
                _ => None,
            })
            .collect();
        for it in self.items[first_index..].iter_mut() {
            if let Item::Step(s) = it {
                if !matches!(s.verdict, Verdict::Refuted | Verdict::Erratum) {
                    continue;
                }
                let later: Vec<&(usize, Verdict, Vec<usize>)> =
                    steps.iter().filter(|(l, _, _)| *l > s.line).collect();
                if later.is_empty() {
                    continue;
                }
                let rec = later
                    .iter()
                    .find(|(_, v, acr)| *v == Verdict::Verified && acr.contains(&s.line));
                s.recovery = Some(match rec {
                    Some((l, _, _)) => {
                        format!("the chain recovers at line {l}: the failure is local to this step")
                    }
                    None => "the chain does not recover after this step".into(),
                });
            }
        }
    }

    /// Decides `lhs REL rhs`.
    fn decide(&mut self, lhs_e: &Expr, rhs_e: &Expr, rel: Rel, line: usize) -> StepTrace {
        let mut tr = StepTrace {
            line,
            relation: rel.as_str().into(),
            verdict: Verdict::Error,
            message: String::new(),
            lhs: self.text(lhs_e.span),
            rhs: self.text(rhs_e.span),
            against_line: line,
            across: Vec::new(),
            by: None,
            erratum: None,
            side_conditions: Vec::new(),
            witness: None,
            hints: Vec::new(),
            recovery: None,
            float: None,
            diagnostic: None,
        };
        if let Some(m) = self.unit_conflict() {
            let e = EvalError {
                span: rhs_e.span,
                message: m,
                kind: crate::lang::eval::ErrorKind::Type,
            };
            return self.fail(tr, &e);
        }
        // The left side is the previous expression of the chain: reuse its value when nothing
        // it depends on has changed since: the same substitutions, and no generator but free
        // symbols created since (a new radical or sign would change what a square root gives).
        let cached = match self.last_eval.take() {
            Some((e, n, g, v))
                if e == *lhs_e && n == self.env.substs.len() && self.only_free_since(g) =>
            {
                Some(v)
            }
            _ => None,
        };
        let lv = match cached {
            Some(v) => v,
            None => match self.eval_exact(lhs_e) {
                Ok(v) => v,
                Err(e) => return self.fail(tr, &e),
            },
        };
        let gens_before = self.sec.ctx.len();
        let rv = match self.eval_exact(rhs_e) {
            Ok(v) => v,
            Err(e) => return self.fail(tr, &e),
        };
        self.last_eval = Some((
            rhs_e.clone(),
            self.env.substs.len(),
            gens_before,
            rv.clone(),
        ));
        // A case split holds when every branch does.
        let pairs = branch_pairs(lv, rv);
        let mut all_conds: Vec<Poly> = Vec::new();
        let mut labelled: Vec<(String, Poly)> = Vec::new();
        let mut failing: Option<Failing> = None;
        let mut ambiguous = false;
        let mut sides_for_float: Option<Sides> = None;
        for (label, a, b) in pairs {
            let (x, y, shape) = match align(a, b) {
                Ok(t) => t,
                Err(m) => {
                    let e = EvalError {
                        span: rhs_e.span,
                        message: m,
                        kind: crate::lang::eval::ErrorKind::Type,
                    };
                    return self.fail(tr, &e);
                }
            };
            let sides = Sides {
                lhs: x,
                rhs: y,
                shape,
            };
            for v in sides.lhs.iter().chain(sides.rhs.iter()) {
                if let Some(e) = v.err() {
                    let e = EvalError {
                        span: rhs_e.span,
                        message: e.to_string(),
                        kind: crate::lang::eval::ErrorKind::Arithmetic,
                    };
                    return self.fail(tr, &e);
                }
                for c in v.conds() {
                    if !all_conds.contains(c) {
                        all_conds.push(c.clone());
                    }
                    if !labelled.iter().any(|(l, p)| *l == label && p == c) {
                        labelled.push((label.clone(), c.clone()));
                    }
                }
            }
            match self.compare(&sides, rel) {
                Ok(Outcome::Holds) => {
                    if sides_for_float.is_none() {
                        sides_for_float = Some(sides);
                    }
                }
                Ok(Outcome::SignAmbiguous) => ambiguous = true,
                Ok(Outcome::Fails { signs }) => {
                    if failing.is_none() {
                        failing = Some((label, sides, signs));
                    }
                }
                Err(m) => {
                    let e = EvalError {
                        span: rhs_e.span,
                        message: m,
                        kind: crate::lang::eval::ErrorKind::Arithmetic,
                    };
                    return self.fail(tr, &e);
                }
            }
        }
        tr.side_conditions = self.side_conditions(&labelled);
        let nonzero: Vec<Poly> = all_conds
            .iter()
            .cloned()
            .chain(self.sec.nonzero.iter().map(|(_, p)| p.clone()))
            .collect();
        if ambiguous && failing.is_none() {
            tr.verdict = Verdict::Error;
            tr.message = match rel {
                Rel::Eq => "sign ambiguity: the two sides agree only for one choice of the sign of a square root; write `~` to compare up to sign".into(),
                _ => "sign ambiguity: the relation depends on the sign of a square root of a symbolic value".into(),
            };
            let span = rhs_e.span;
            tr.diagnostic = Some(self.render(span, &tr.message));
            return tr;
        }
        match (rel, failing) {
            (Rel::Ne, None) => {
                tr.verdict = Verdict::Refuted;
                tr.message = "the two sides are identically equal".into();
                if sides_for_float.is_some() {
                    tr.float = self.float_at(lhs_e, rhs_e, &nonzero, "sample", rel);
                }
            }
            (Rel::Ne, Some((label, sides, signs))) => {
                tr.verdict = Verdict::Verified;
                let w = self.witness(&sides, &signs, &nonzero, rel);
                tr.message = match &w {
                    Some(_) => "the two sides differ at the witness point".into(),
                    None => {
                        "the two sides are not identically equal (no rational witness point found)"
                            .into()
                    }
                };
                if !label.is_empty() {
                    tr.message = format!("{} ({label})", tr.message);
                }
                if let Some((w, pt)) = w {
                    tr.float = self.float_at_point(lhs_e, rhs_e, &pt, "witness", rel);
                    tr.witness = Some(w);
                }
            }
            (_, None) => {
                tr.verdict = Verdict::Verified;
                tr.message = match rel {
                    Rel::Sim => "equal up to sign, identically".into(),
                    _ => "identically equal".into(),
                };
                if sides_for_float.is_some() {
                    tr.float = self.float_at(lhs_e, rhs_e, &nonzero, "sample", rel);
                }
            }
            (_, Some((label, sides, signs))) => {
                tr.verdict = Verdict::Refuted;
                let w = self.witness(&sides, &signs, &nonzero, rel);
                tr.message = match (&w, rel) {
                    (Some(_), Rel::Sim) => "not equal up to sign: the sides differ at the witness point, also after negating one".into(),
                    (Some(_), _) => "the two sides differ at the witness point".into(),
                    (None, _) => "not identically equal (no rational witness point found within the tries)".into(),
                };
                if !label.is_empty() {
                    tr.message = format!("{} ({label})", tr.message);
                }
                if let Some((w, pt)) = w {
                    tr.float = self.float_at_point(lhs_e, rhs_e, &pt, "witness", rel);
                    tr.witness = Some(w);
                }
                if rel == Rel::Eq {
                    tr.hints = hints::find(self, lhs_e, rhs_e);
                }
            }
        }
        tr
    }

    fn fail(&self, mut tr: StepTrace, e: &EvalError) -> StepTrace {
        tr.verdict = Verdict::Error;
        tr.message = e.message.clone();
        tr.diagnostic = Some(self.render(e.span, &e.message));
        tr
    }

    fn side_conditions(&self, conds: &[(String, Poly)]) -> Vec<SideCondition> {
        let mut out: Vec<SideCondition> = conds
            .iter()
            .filter(|(_, c)| !self.never_zero(c))
            .map(|(label, c)| {
                let c = self.simplify_condition(c);
                let assumed = self.sec.nonzero.iter().any(|(_, p)| {
                    let p = self.simplify_condition(p);
                    c.div_exact(&p).is_some_and(|q| q.as_constant().is_some())
                });
                // In a case split, each branch has its own condition.
                let within = if label.is_empty() {
                    String::new()
                } else {
                    format!(", in {label}")
                };
                SideCondition {
                    text: format!("{} ≠ 0{within}", self.sec.ctx.display(&c)),
                    assumed,
                }
            })
            .collect();
        out.dedup();
        out
    }

    /// A substitution that replaces some but not all components of a unit-constrained symbol
    /// would leave the others constrained by a relation that mentions the replaced one, which
    /// the normal form cannot see; such a step is an error rather than a wrong verdict.
    fn unit_conflict(&mut self) -> Option<String> {
        let units = self.sec.units.clone();
        let active = |n: &str| self.env.substs.iter().any(|(k, _)| k == n);
        let mut full: Vec<(String, Vec<String>)> = Vec::new();
        for (shown, comps) in &units {
            let covered = comps
                .iter()
                .filter(|c| {
                    active(c)
                        || c.rsplit_once('_').is_some_and(|(b, k)| {
                            active(b)
                                || (k != "w"
                                    && self.env.decls.get(b) == Some(&DeclKind::Quaternion)
                                    && active(&format!("{b}_v")))
                        })
                })
                .count();
            if covered > 0 && covered < comps.len() {
                return Some(format!(
                    "the unit constraint |{shown}| = 1 and a substitution for only some of its components cannot be combined; substitute all of its components, or state the constraint on the remaining ones"
                ));
            }
            if covered == comps.len() {
                full.push((shown.clone(), comps.clone()));
            }
        }
        // When every component is substituted, the substituted values must themselves satisfy
        // the constraint, or the claim would be decided off the assumption set.
        for (shown, comps) in full {
            let mut sum = Ex::zero();
            for c in &comps {
                let e = Expr::new(ExprKind::Name(c.clone()), Span::new(0, 0));
                match self.eval_exact(&e) {
                    Ok(Value::Scalar(x)) => sum = sum + x.clone() * x,
                    _ => {
                        return Some(format!(
                            "the substitution for the components of {shown} cannot be evaluated"
                        ))
                    }
                }
            }
            let d = sum.clone() - Ex::one();
            if !matches!(d.zero_decision(), Ok(crate::exact::ex::ZeroDecision::Zero)) {
                return Some(format!(
                    "the substitution for {shown} does not keep the unit constraint |{shown}| = 1 (under it |{shown}|² = {}); the step would be decided off the assumptions",
                    sum.display()
                ));
            }
        }
        None
    }

    /// Whether `c` is visibly positive for every real value: a positive constant plus terms
    /// with positive coefficients and even powers only (`1 + a²`). Such a condition is not a
    /// condition and is not reported.
    fn never_zero(&self, c: &Poly) -> bool {
        let c = self.simplify_condition(c);
        let gens = self.sec.ctx.gens();
        let real = |v: Var| {
            matches!(
                gens.get(v as usize).map(|g| &g.kind),
                Some(
                    GenKind::Free
                        | GenKind::Cos { .. }
                        | GenKind::Sin { .. }
                        | GenKind::Unit { .. }
                        | GenKind::AngleValue { .. }
                )
            )
        };
        c.constant_term().signum() > 0
            && c.terms().all(|t| {
                t.coeff.signum() > 0 && t.vars().iter().all(|(v, e)| e % 2 == 0 && real(*v))
            })
    }

    /// A side condition `c ≠ 0` without the factors that never vanish: unknown signs (`σ = ±1`)
    /// and the constant content, so `4 q_w σ₁ ≠ 0` reads `q_w ≠ 0`.
    fn simplify_condition(&self, c: &Poly) -> Poly {
        let mut c = c.clone();
        for v in self.sec.ctx.signs_in(&c) {
            if c.terms().all(|t| t.exp(v) == 1) {
                if let Some(q) = c.div_exact(&Poly::var(v)) {
                    c = q;
                }
            }
        }
        if let Some(lc) = c.leading().map(|t| t.coeff.clone()) {
            if let Some(inv) = lc.inv() {
                c = c.scale(&inv);
            }
        }
        c
    }

    /// Decides the relation on flattened sides: `=` (and `≠`) need every difference to vanish,
    /// `~` every difference or every sum, for each choice of the unknown signs.
    fn compare(&self, s: &Sides, rel: Rel) -> Result<Outcome, String> {
        let ctx = &self.sec.ctx;
        let diffs: Vec<Ex> = s
            .lhs
            .iter()
            .zip(&s.rhs)
            .map(|(a, b)| a.clone() - b.clone())
            .collect();
        // The sums are needed only for `~`; `=` and `≠` depend on the differences alone.
        let sums: Vec<Ex> = if rel == Rel::Sim {
            s.lhs
                .iter()
                .zip(&s.rhs)
                .map(|(a, b)| a.clone() + b.clone())
                .collect()
        } else {
            Vec::new()
        };
        let mut signs: Vec<Var> = Vec::new();
        for d in diffs.iter().chain(sums.iter()) {
            if let Some(e) = d.err() {
                return Err(e.to_string());
            }
            if let Some(n) = d.num() {
                for v in ctx.signs_in(n) {
                    if !signs.contains(&v) {
                        signs.push(v);
                    }
                }
            }
        }
        if signs.len() > 10 {
            return Err("too many unknown signs in one step".into());
        }
        let zero_under = |xs: &[Ex], asg: &[(Var, i64)]| -> Result<bool, String> {
            for x in xs {
                let Some(n) = x.num() else {
                    return Err("internal: error value".into());
                };
                let p = if asg.is_empty() {
                    n.clone()
                } else {
                    ctx.assign_signs(n, asg).map_err(|e| e.to_string())?
                };
                if !p.is_zero() {
                    return Ok(false);
                }
            }
            Ok(true)
        };
        let mut holds_for = 0usize;
        let mut first_fail: Option<Vec<(Var, i64)>> = None;
        let total = 1usize << signs.len();
        for mask in 0..total {
            let asg: Vec<(Var, i64)> = signs
                .iter()
                .enumerate()
                .map(|(i, v)| (*v, if mask >> i & 1 == 1 { -1 } else { 1 }))
                .collect();
            let eq = zero_under(&diffs, &asg)?;
            let ok = match rel {
                Rel::Sim => eq || zero_under(&sums, &asg)?,
                _ => eq,
            };
            if ok {
                holds_for += 1;
            } else if first_fail.is_none() {
                first_fail = Some(asg);
            }
        }
        Ok(if holds_for == total {
            Outcome::Holds
        } else if holds_for == 0 {
            Outcome::Fails {
                signs: first_fail.unwrap_or_default(),
            }
        } else {
            Outcome::SignAmbiguous
        })
    }

    /// A point satisfying the assumptions (and the nonzero conditions), with its attempt.
    fn good_point(
        &self,
        signs: &[(Var, i64)],
        nonzero: &[Poly],
        start: u64,
        accept: &dyn Fn(&Point) -> bool,
    ) -> Option<Point> {
        let ctx = &self.sec.ctx;
        for attempt in start..start + WITNESS_TRIES {
            let Ok(pt) = with_ctx(ctx, || choose_point(ctx, attempt, signs)) else {
                continue;
            };
            let ok_conds = nonzero.iter().all(|c| {
                let v = with_ctx(ctx, || pt.eval(&Ex::poly(ctx, c.clone())));
                v.zero_status() == Some(false)
            });
            if ok_conds && accept(&pt) {
                return Some(pt);
            }
        }
        None
    }

    fn witness(
        &self,
        s: &Sides,
        signs: &[(Var, i64)],
        nonzero: &[Poly],
        rel: Rel,
    ) -> Option<(Witness, Point)> {
        let ctx = self.sec.ctx.clone();
        let differs = |pt: &Point| -> bool {
            with_ctx(&ctx, || {
                let d_nonzero =
                    s.lhs.iter().zip(&s.rhs).any(|(a, b)| {
                        pt.eval(&(a.clone() - b.clone())).zero_status() == Some(false)
                    });
                match rel {
                    Rel::Sim => {
                        d_nonzero
                            && s.lhs.iter().zip(&s.rhs).any(|(a, b)| {
                                pt.eval(&(a.clone() + b.clone())).zero_status() == Some(false)
                            })
                    }
                    _ => d_nonzero,
                }
            })
        };
        let pt = self.good_point(signs, nonzero, 0, &differs)?;
        let w = with_ctx(&ctx, || {
            let l: Vec<Ex> = s.lhs.iter().map(|a| pt.eval(a)).collect();
            let r: Vec<Ex> = s.rhs.iter().map(|a| pt.eval(a)).collect();
            let d: Vec<String> = l
                .iter()
                .zip(&r)
                .map(|(a, b)| (a.clone() - b.clone()).display())
                .collect();
            let mut residual = show_components(&d, s.shape);
            if rel == Rel::Sim {
                let p: Vec<String> = l
                    .iter()
                    .zip(&r)
                    .map(|(a, b)| (a.clone() + b.clone()).display())
                    .collect();
                residual = format!("{residual}; lhs + rhs = {}", show_components(&p, s.shape));
            }
            Witness {
                point: self.relevant_point(&pt, s),
                lhs: show_components(&l.iter().map(|x| x.display()).collect::<Vec<_>>(), s.shape),
                rhs: show_components(&r.iter().map(|x| x.display()).collect::<Vec<_>>(), s.shape),
                residual,
            }
        });
        Some((w, pt))
    }

    /// The point's assignments restricted to the generators that occur in the two sides.
    fn relevant_point(&self, pt: &Point, s: &Sides) -> Vec<(String, String)> {
        let mut used: Vec<Var> = Vec::new();
        for v in s.lhs.iter().chain(s.rhs.iter()) {
            for p in [v.num(), v.den()].into_iter().flatten() {
                for x in p.vars() {
                    if !used.contains(&x) {
                        used.push(x);
                    }
                }
            }
        }
        let gens = self.sec.ctx.gens();
        // The symbols under a symbolic square root (and under the root an unknown sign stands
        // for) occur too, through it.
        let mut i = 0;
        while i < used.len() {
            let v = used[i];
            let mut more: Vec<Var> = Vec::new();
            if let Some(g) = gens.get(v as usize) {
                if g.kind == GenKind::SymRadical {
                    if let Some(r) = &g.rel {
                        more.extend(r.vars());
                    }
                }
                if g.kind == GenKind::Sign {
                    if let Some((r, d)) = self.sec.ctx.sign_root(v) {
                        more.extend(r.vars());
                        if let Some(d) = d {
                            more.extend(d.vars());
                        }
                    }
                }
            }
            for m in more {
                if !used.contains(&m) {
                    used.push(m);
                }
            }
            i += 1;
        }
        // A unit constraint's eliminated component is shown with the others.
        let mut extra = Vec::new();
        for v in &used {
            if let Some(GenKind::Unit { others }) = gens.get(*v as usize).map(|g| &g.kind) {
                extra.extend(others.iter().copied());
            }
            if let Some(GenKind::Sin { cos, .. }) = gens.get(*v as usize).map(|g| &g.kind) {
                extra.push(*cos);
            }
        }
        used.extend(extra);
        let names: Vec<String> = used
            .iter()
            .filter_map(|v| gens.get(*v as usize))
            .filter(|g| {
                !matches!(
                    g.kind,
                    GenKind::NumRadical | GenKind::SymRadical | GenKind::Sign
                )
            })
            .map(|g| g.name.clone())
            .collect();
        let mut out: Vec<(String, String)> = pt
            .shown
            .iter()
            .filter(|(n, _)| names.contains(n))
            .cloned()
            .collect();
        // Unknown signs are shown with their chosen value.
        for (i, g) in gens.iter().enumerate() {
            if g.kind == GenKind::Sign && used.contains(&(i as Var)) {
                if let Some(p) = pt.images.get(&(i as Var)) {
                    out.push((g.name.clone(), self.sec.ctx.display(p)));
                }
            }
        }
        out
    }

    fn float_at(
        &self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        nonzero: &[Poly],
        at: &str,
        rel: Rel,
    ) -> Option<FloatEval> {
        let pt = self.good_point(&[], nonzero, 0, &|_| true)?;
        self.float_at_point(lhs_e, rhs_e, &pt, at, rel)
    }

    fn float_at_point(
        &self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        pt: &Point,
        at: &str,
        rel: Rel,
    ) -> Option<FloatEval> {
        let l = self.eval_f64(lhs_e, pt).ok()?;
        let r = self.eval_f64(rhs_e, pt).ok()?;
        let (l, r) = match (l, r) {
            (Value::Branches(a), Value::Branches(b)) => {
                (a.into_iter().next()?.1, b.into_iter().next()?.1)
            }
            (Value::Branches(a), r) => (a.into_iter().next()?.1, r),
            (l, Value::Branches(b)) => (l, b.into_iter().next()?.1),
            (l, r) => (l, r),
        };
        let (x, y, shape) = align(l, r).ok()?;
        let dm = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let dp = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (a + b).abs())
            .fold(0.0, f64::max);
        let diff = if rel == Rel::Sim { dm.min(dp) } else { dm };
        Some(FloatEval {
            at: at.into(),
            lhs: show_components(&x.iter().map(|v| fmt_f64(*v)).collect::<Vec<_>>(), shape),
            rhs: show_components(&y.iter().map(|v| fmt_f64(*v)).collect::<Vec<_>>(), shape),
            diff,
        })
    }

    fn show(&mut self, st: &Stmt, e: &Expr) {
        let v = match self.eval_exact(e) {
            Ok(v) => v,
            Err(err) => {
                self.error_item(st.line, "show", &err, self.text(e.span));
                return;
            }
        };
        let (vals, shape) = match &v {
            Value::Angle(a) => {
                let deg = &a.pi * num_rational::BigRational::from_integer(BigInt::from(180));
                let txt = if a.terms.is_empty() {
                    format!("{}°", deg)
                } else {
                    self.text(e.span)
                };
                self.items.push(Item::Show(ShowTrace {
                    line: st.line,
                    expr: self.text(e.span),
                    exact: txt,
                    float: String::new(),
                    float_error: None,
                }));
                return;
            }
            Value::Branches(bs) => {
                // A case split is shown branch by branch, each under its own side condition.
                let parts: Vec<String> = bs
                    .iter()
                    .filter_map(|(label, b)| {
                        let (vals, shape) = flatten(b)?;
                        let shown = with_ctx(&self.sec.ctx, || {
                            show_components(
                                &vals.iter().map(|x| x.display()).collect::<Vec<_>>(),
                                shape,
                            )
                        });
                        Some(format!("{label}: {shown}"))
                    })
                    .collect();
                self.items.push(Item::Show(ShowTrace {
                    line: st.line,
                    expr: self.text(e.span),
                    exact: parts.join("; "),
                    float: String::new(),
                    float_error: None,
                }));
                return;
            }
            other => match flatten(other) {
                Some(t) => t,
                None => {
                    let err = EvalError {
                        span: e.span,
                        message: format!("cannot show {}", kind_name(other)),
                        kind: crate::lang::eval::ErrorKind::Type,
                    };
                    self.error_item(st.line, "show", &err, self.text(e.span));
                    return;
                }
            },
        };
        let exact = with_ctx(&self.sec.ctx, || {
            show_components(&vals.iter().map(|x| x.display()).collect::<Vec<_>>(), shape)
        });
        let numeric = vals.iter().all(|x| x.is_numeric());
        let mut conds = Vec::new();
        for x in &vals {
            conds.extend(x.conds().iter().cloned());
        }
        let pt = self.good_point(&[], &conds, 0, &|_| true);
        let fl = pt
            .as_ref()
            .and_then(|p| self.eval_f64(e, p).ok())
            .and_then(|fv| flatten(&fv));
        let (float, float_error) = match fl {
            Some((fs, _)) => {
                let f = show_components(&fs.iter().map(|v| fmt_f64(*v)).collect::<Vec<_>>(), shape);
                let err = if numeric {
                    // f64 − exact, computed exactly (the f64 value is a rational) and then
                    // rounded: the signed rounding error of the largest magnitude.
                    let mut worst = 0.0f64;
                    for (a, b) in fs.iter().zip(&vals) {
                        let Some(fa) = num_rational::BigRational::from_float(*a) else {
                            continue;
                        };
                        let d = with_ctx(&self.sec.ctx, || {
                            (Ex::from_rational(&fa) - b.clone()).to_f64()
                        });
                        if d.abs() > worst.abs() {
                            worst = d;
                        }
                    }
                    Some(fmt_diff(worst))
                } else {
                    None
                };
                (f, err)
            }
            None => (String::new(), None),
        };
        self.items.push(Item::Show(ShowTrace {
            line: st.line,
            expr: self.text(e.span),
            exact,
            float,
            float_error,
        }));
    }
}

/// Pairs up the branches of a case split (or the single values).
fn branch_pairs(a: Value<Ex>, b: Value<Ex>) -> Vec<(String, Value<Ex>, Value<Ex>)> {
    match (a, b) {
        (Value::Branches(xs), Value::Branches(ys)) if xs.len() == ys.len() => xs
            .into_iter()
            .zip(ys)
            .map(|((l, x), (_, y))| (l, x, y))
            .collect(),
        (Value::Branches(xs), y) => xs.into_iter().map(|(l, x)| (l, x, y.clone())).collect(),
        (x, Value::Branches(ys)) => ys.into_iter().map(|(l, y)| (l, x.clone(), y)).collect(),
        (x, y) => vec![(String::new(), x, y)],
    }
}

/// Checks a whole list of paths: files are checked, directories searched for `*.proof` files
/// (sorted by path). The traces come in that order, the paths in the order given.
///
/// Files are checked in parallel, one whole file per task, on as many threads as the process
/// may use (`RAYON_NUM_THREADS` overrides it). Every exact value of a file (its contexts are
/// `Rc`s, and constants use a thread-local default context) lives and dies on the thread that
/// checks it; only the finished [`FileTrace`], plain data, crosses threads.
pub fn check_paths(paths: &[std::path::PathBuf]) -> Vec<FileTrace> {
    use rayon::prelude::*;
    /// One entry of the report: a file to check, or a directory without proof files.
    enum Job {
        File(std::path::PathBuf),
        Empty(String),
    }
    let mut jobs = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut files = Vec::new();
            collect_proofs(p, &mut files);
            files.sort();
            if files.is_empty() {
                jobs.push(Job::Empty(p.display().to_string()));
            }
            jobs.extend(files.into_iter().map(Job::File));
        } else {
            jobs.push(Job::File(p.clone()));
        }
    }
    let run = |j: &Job| match j {
        Job::File(f) => check_path(f),
        Job::Empty(d) => unreadable(d, "the directory holds no *.proof files"),
    };
    // The workers get the stack of a main thread, since checking recurses as deep as the
    // expressions nest. An indexed parallel iterator collects in the order of `jobs`, whichever
    // thread finishes first. Without a pool the files are checked here, one after another.
    match rayon::ThreadPoolBuilder::new().stack_size(8 << 20).build() {
        Ok(pool) => pool.install(|| jobs.par_iter().map(run).collect()),
        Err(_) => jobs.iter().map(run).collect(),
    }
}

fn collect_proofs(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            collect_proofs(&p, out);
        } else if p.extension().is_some_and(|x| x == "proof") {
            out.push(p);
        }
    }
}
