//! The checker: decides every step of a proof file exactly, finds witnesses, tries the usual
//! slips, evaluates in `f64` beside the exact verdict, and builds the [`FileTrace`].

mod hints;
pub mod trace;

use crate::exact::ctx::WORK_LIMIT;
use crate::exact::ctx::{Ctx, GenKind};
use crate::exact::ex::{with_ctx, Ex};
use crate::exact::point::{choose_point, Point, Sample};
use crate::exact::poly::{Poly, Var};
use crate::geom::Quat;
use crate::lang::ast::{
    Assume, ChainItem, Claim, DeclKind, Expr, ExprKind, File, Func, MetaKey, Rel, Stmt, StmtKind,
    Subst,
};
use crate::lang::diag::{render_diagnostic, Diagnostic, SourceMap, Span};
use crate::lang::domain::{ExactDomain, F64Domain, PointDomain};
use crate::lang::eval::{kind_name, scan_angle_denominators, Env, EvalError, Evaluator, Value};
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_traits::ToPrimitive;
use std::collections::HashMap;
use std::rc::Rc;
pub use trace::*;

/// The work budget of the first attempt at a step; a step that needs more is first evaluated
/// at rational points (see `Checker::decide`).
const FIRST_TRY_WORK: u64 = 1_000_000;
/// How many rational points are tried before a large step is expanded.
const POINT_TRIES: u64 = 6;

/// Whether a message reports the work limit.
fn is_work_limit(message: &str) -> bool {
    message.contains("work limit")
}

/// How many random points are tried for a witness before the systematic search.
const WITNESS_TRIES: u64 = 40;
/// How many points of the systematic search (small integers and halves, zero first) follow.
const GRID_TRIES: u64 = 80;
/// How many further random points, with larger values, follow the systematic search.
const WIDE_TRIES: u64 = 40;

/// The message of a step whose sides differ as normal forms but for which no point of the
/// assumption set separating them was found: it is not refuted without a witness.
const NO_WITNESS: &str = "undecided: the two sides differ as normal forms, but no point satisfying every assumption where they differ was found (small integers, halves and random rationals were tried); no verdict is given without a witness";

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
        context: ck.context,
    }
}

/// Checks a file on disk: a `*.md` file as a literate document (see [`crate::literate`]),
/// any other file as a proof file.
pub fn check_path(path: &std::path::Path) -> FileTrace {
    let shown = path.display().to_string();
    match std::fs::read(path) {
        Ok(bytes) => match String::from_utf8(bytes) {
            Ok(src) if crate::literate::is_markdown_path(path) => {
                crate::literate::check(&shown, &src)
            }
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
        context: Vec::new(),
    }
}

/// The state of one section: its context and assumptions.
struct Section {
    /// The section's context: the unit constraints in force and nothing else.
    base: Rc<Ctx>,
    /// The context of the statement being checked, a [`Ctx::child`] of `base`: the radicals,
    /// signs and angle bases one statement adjoins are gone before the next one, so that every
    /// statement is decided as if it were alone in its section.
    ctx: Rc<Ctx>,
    /// The side conditions `e ≠ 0` assumed in this section, with their lines.
    nonzero_src: Vec<(Expr, usize)>,
    /// The side conditions as polynomials in the current statement's context.
    nonzero: Vec<(Expr, Poly)>,
    /// Unit constraints in force: the constrained symbol and its components.
    units: Vec<(String, Vec<String>)>,
}

impl Section {
    fn new() -> Section {
        let base = Rc::new(Ctx::new());
        Section {
            ctx: Rc::new(base.child()),
            base,
            nonzero_src: Vec::new(),
            nonzero: Vec::new(),
            units: Vec::new(),
        }
    }
}

/// A definition or assumption that could not be used: the statements after it that depend on
/// `name` are not judged as if it were absent, but reported as depending on it.
struct Failed {
    /// The name it defines or substitutes.
    name: String,
    /// Its line.
    line: usize,
    /// What it was (`let`, `assume`, `with`).
    what: &'static str,
    /// Whether it ends with the section (assumptions) or persists (definitions).
    scoped: bool,
}

/// Whether two substitution targets overlap: the same symbol, or one a part of the other
/// (`q` and `q_w`, `q_v` and `q_x`).
fn overlaps(a: &str, b: &str) -> bool {
    if a == b {
        return true;
    }
    let part = |p: &str, whole: &str| p.rsplit_once('_').is_some_and(|(base, _)| base == whole);
    if part(a, b) || part(b, a) {
        return true;
    }
    match (a.rsplit_once('_'), b.rsplit_once('_')) {
        (Some((ba, ca)), Some((bb, cb))) if ba == bb => {
            let in_v = |c: &str| matches!(c, "x" | "y" | "z");
            (ca == "v" && in_v(cb)) || (cb == "v" && in_v(ca))
        }
        _ => false,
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
    /// The line of each substitution in `env.substs`.
    subst_lines: Vec<usize>,
    /// Definitions and assumptions that failed.
    failed: Vec<Failed>,
    /// The scene-setting statements, for handouts.
    context: Vec<Context>,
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
            subst_lines: Vec::new(),
            failed: Vec::new(),
            context: Vec::new(),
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
        let mut exprs = Self::stmt_exprs(st);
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
        // Every statement starts from the section's context alone.
        self.sec.ctx = Rc::new(self.sec.base.child());
        self.sec.ctx.reset_work();
        self.refresh_nonzero();
        self.context
            .extend(Context::of_stmt(st, self.src, self.items.len()));
        if self.depends_on_failure(st) {
            return;
        }
        match &st.kind {
            StmtKind::Meta(m) => match m.key {
                MetaKey::Title => self.title = Some(m.text.clone()),
                MetaKey::Source => self.source = Some(m.text.clone()),
                MetaKey::Section => {
                    self.env.substs.clear();
                    self.subst_lines.clear();
                    self.failed.retain(|f| !f.scoped);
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
                let name = l.name.name.clone();
                self.env.lets.insert(name.clone(), l.value.clone());
                self.failed.retain(|f| f.name != name);
                if let Err(e) = self.eval_exact(&l.value) {
                    self.error_item(st.line, "let", &e, self.text(st.span));
                    self.fail_name(&name, st.line, "let", false);
                }
            }
            StmtKind::Assume(a) => self.assume(st, a),
            StmtKind::Claim(c) => self.claim(st, c),
            StmtKind::Show(e) => self.show(st, e),
        }
    }

    fn fail_name(&mut self, name: &str, line: usize, what: &'static str, scoped: bool) {
        self.failed.push(Failed {
            name: name.to_string(),
            line,
            what,
            scoped,
        });
    }

    /// Every name `e` refers to, directly or through the `let`s and substitutions in force.
    fn reachable_names(&self, exprs: &[&Expr]) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for e in exprs {
            crate::lang::eval::collect_names(e, &mut names);
        }
        let mut i = 0;
        while i < names.len() && names.len() < 10_000 {
            let n = names[i].clone();
            let mut more = Vec::new();
            if let Some(le) = self.env.lets.get(&n) {
                crate::lang::eval::collect_names(le, &mut more);
            }
            for (t, v) in &self.env.substs {
                if overlaps(t, &n) {
                    crate::lang::eval::collect_names(v, &mut more);
                }
            }
            for m in more {
                if !names.contains(&m) {
                    names.push(m);
                }
            }
            i += 1;
        }
        names
    }

    /// The expressions a statement evaluates.
    fn stmt_exprs(st: &Stmt) -> Vec<&Expr> {
        let mut exprs: Vec<&Expr> = Vec::new();
        match &st.kind {
            StmtKind::Let(l) => exprs.push(&l.value),
            StmtKind::Assume(Assume::Subst(s)) => exprs.push(&s.value),
            StmtKind::Assume(Assume::NonZero { expr }) => exprs.push(expr),
            StmtKind::Assume(Assume::Unit { arg }) => exprs.push(arg),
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
        exprs
    }

    /// When a statement uses a name whose definition or assumption failed, reports each of its
    /// steps as an error that says so (rather than judging it without that line) and returns
    /// true.
    fn depends_on_failure(&mut self, st: &Stmt) -> bool {
        if self.failed.is_empty() {
            return false;
        }
        let mut exprs = Self::stmt_exprs(st);
        let target;
        if let StmtKind::Assume(Assume::Subst(s)) = &st.kind {
            target = Expr::new(ExprKind::Name(s.target.name.clone()), s.target.span);
            exprs.push(&target);
        }
        if exprs.is_empty() {
            return false;
        }
        let names = self.reachable_names(&exprs);
        let Some(f) = self
            .failed
            .iter()
            .find(|f| names.iter().any(|n| overlaps(n, &f.name)))
        else {
            return false;
        };
        let message = format!(
            "this depends on `{}`, whose {} on line {} could not be used; it is not judged without it",
            f.name, f.what, f.line
        );
        let span = exprs.first().map_or(st.span, |e| e.span);
        let e = EvalError {
            span,
            message,
            kind: crate::lang::eval::ErrorKind::Undeclared,
        };
        match &st.kind {
            StmtKind::Claim(c) => {
                self.items.push(Item::Claim {
                    line: st.line,
                    expr: self.text(c.first.span),
                });
                let steps: Vec<(usize, Rel, Span)> = c
                    .items
                    .iter()
                    .filter_map(|it| match it {
                        ChainItem::Step(s) => Some((s.line, s.rel, s.expr.span)),
                        _ => None,
                    })
                    .collect();
                for (line, rel, sp) in steps {
                    let mut tr = self.empty_trace(line, rel.as_str(), &c.first, sp);
                    tr.against_line = st.line;
                    let tr = self.fail(tr, &e);
                    self.items.push(Item::Step(tr));
                }
            }
            StmtKind::Let(l) => {
                self.error_item(st.line, "let", &e, self.text(st.span));
                let name = l.name.name.clone();
                self.env.lets.insert(name.clone(), l.value.clone());
                self.fail_name(&name, st.line, "let", false);
            }
            StmtKind::Assume(a) => {
                self.error_item(st.line, "assume", &e, self.text(st.span));
                if let Assume::Subst(s) = a {
                    self.fail_name(&s.target.name.clone(), st.line, "assume", true);
                }
            }
            StmtKind::Show(x) => self.error_item(st.line, "show", &e, self.text(x.span)),
            _ => {}
        }
        true
    }

    /// A trace for a step that has not been decided yet.
    fn empty_trace(&self, line: usize, relation: &str, lhs: &Expr, rhs: Span) -> StepTrace {
        StepTrace {
            line,
            relation: relation.into(),
            verdict: Verdict::Error,
            message: String::new(),
            lhs: self.text(lhs.span),
            rhs: self.text(rhs),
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
        }
    }

    /// Evaluates the side conditions in force in the current statement's context (after the
    /// substitutions in force).
    fn refresh_nonzero(&mut self) {
        let src = self.sec.nonzero_src.clone();
        let mut out = Vec::new();
        for (e, _) in src {
            if let Ok(Value::Scalar(x)) = self.eval_exact(&e) {
                if let Some(n) = x.num() {
                    if !n.is_zero() {
                        out.push((e.clone(), n.clone()));
                    }
                }
            }
        }
        self.sec.nonzero = out;
    }

    /// A side condition in force that the substitutions in force make identically zero.
    fn vanishing_condition(&mut self) -> Option<(String, usize)> {
        let src = self.sec.nonzero_src.clone();
        for (e, line) in src {
            if let Ok(Value::Scalar(x)) = self.eval_exact(&e) {
                if x.num().is_some_and(|n| n.is_zero()) {
                    return Some((self.text(e.span), line));
                }
            }
        }
        None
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

    /// Pushes a substitution after checking that its value has the kind of its target, that it
    /// is a substitution at all (its right side does not mention its own symbol), that no
    /// substitution for the same symbol is in force, and that it does not make a side condition
    /// in force identically zero.
    fn push_subst(&mut self, s: &Subst, line: usize) -> Result<(), EvalError> {
        self.check_target(s)?;
        let n = s.target.name.clone();
        if let Some(i) = self.env.substs.iter().rposition(|(t, _)| overlaps(t, &n)) {
            let (t, _) = &self.env.substs[i];
            let other = self.subst_lines.get(i).copied().unwrap_or(line);
            let same = if *t == n {
                format!("`{n}`")
            } else {
                format!("`{t}`, which overlaps `{n}`")
            };
            return Err(EvalError {
                span: s.target.span,
                message: format!(
                    "a second substitution: line {other} already substitutes {same}; assumptions hold together, so one symbol has one substitution (start a new `section:` for another)"
                ),
                kind: crate::lang::eval::ErrorKind::Type,
            });
        }
        let mut direct = Vec::new();
        crate::lang::eval::collect_names(&s.value, &mut direct);
        let through = |me: &Self, d: &str| {
            let e = Expr::new(ExprKind::Name(d.to_string()), s.value.span);
            me.reachable_names(&[&e]).iter().any(|m| overlaps(m, &n))
        };
        if let Some(m) = direct.iter().find(|m| through(self, m)) {
            let via = if overlaps(m, &n) {
                String::new()
            } else {
                format!(" (through `{m}`)")
            };
            return Err(EvalError {
                span: s.value.span,
                message: format!(
                    "the right side mentions `{n}` itself{via}: this is an equation, not a substitution; solve it for `{n}` and substitute the solution"
                ),
                kind: crate::lang::eval::ErrorKind::Type,
            });
        }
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
        self.subst_lines.push(line);
        if let Some((cond, cline)) = self.vanishing_condition() {
            self.env.substs.pop();
            self.subst_lines.pop();
            return Err(EvalError {
                span: s.span,
                message: format!(
                    "the assumptions contradict each other: with this substitution the side condition `{cond} ≠ 0` of line {cline} is identically zero"
                ),
                kind: crate::lang::eval::ErrorKind::Arithmetic,
            });
        }
        self.refresh_nonzero();
        Ok(())
    }

    fn assume(&mut self, st: &Stmt, a: &Assume) {
        match a {
            Assume::Subst(s) => {
                if let Err(e) = self.push_subst(s, st.line) {
                    self.error_item(st.line, "assume", &e, self.text(st.span));
                    self.fail_name(&s.target.name, st.line, "assume", true);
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
                    match self.sec.base.free(g) {
                        Ok(v) => vars.push(v),
                        Err(_) => return,
                    }
                }
                match self.sec.base.impose_unit(&vars) {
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
                        for g in &group {
                            self.fail_name(g, st.line, "assume", true);
                        }
                    }
                }
            }
            Assume::NonZero { expr } => match self.eval_exact(expr) {
                Ok(Value::Scalar(x)) => match x.num() {
                    Some(n) if n.is_zero() => {
                        let mut names = Vec::new();
                        crate::lang::eval::collect_names(expr, &mut names);
                        let by: Vec<usize> = self
                            .env
                            .substs
                            .iter()
                            .zip(&self.subst_lines)
                            .filter(|((t, _), _)| names.iter().any(|m| overlaps(m, t)))
                            .map(|(_, l)| *l)
                            .collect();
                        let message = match by.as_slice() {
                                [] => "this side condition is false: the expression is identically zero".to_string(),
                                [l] => format!("the assumptions contradict each other: under the substitution of line {l} this side condition is identically zero"),
                                ls => format!("the assumptions contradict each other: under the substitutions of lines {} this side condition is identically zero", ls.iter().map(|l| l.to_string()).collect::<Vec<_>>().join(", ")),
                            };
                        let e = EvalError {
                            span: expr.span,
                            message,
                            kind: crate::lang::eval::ErrorKind::Arithmetic,
                        };
                        self.error_item(st.line, "assume", &e, self.text(st.span));
                        for m in names {
                            self.fail_name(&m, st.line, "assume", true);
                        }
                    }
                    Some(n) => {
                        self.sec.nonzero_src.push((expr.clone(), st.line));
                        self.sec.nonzero.push((expr.clone(), n.clone()));
                    }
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
            },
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
        // The first expression must evaluate (with the small budget of a first attempt: one
        // too large to expand is left to the steps, which evaluate it at points first).
        let gens_before = self.sec.ctx.len();
        let used = self.sec.ctx.work_used();
        self.sec
            .ctx
            .set_work_used(used.max(WORK_LIMIT.saturating_sub(FIRST_TRY_WORK)));
        let first = self.eval_exact(&c.first);
        self.sec.ctx.set_work_used(used);
        match first {
            Ok(v) => {
                self.last_eval = Some((c.first.clone(), self.env.substs.len(), gens_before, v))
            }
            Err(e) if is_work_limit(&e.message) => self.last_eval = None,
            Err(e) => {
                self.error_item(st.line, "claim", &e, self.text(c.first.span));
                self.env.substs.truncate(saved);
                self.subst_lines.truncate(saved);
                return;
            }
        }
        // A `with` that could not be used: the steps after it depend on it.
        let mut failed_with: Option<(usize, String)> = None;
        for item in &c.items {
            match item {
                ChainItem::With(w) => {
                    let at = self.items.len();
                    self.context.push(Context::of_with(w, self.src, at));
                    for s in &w.substs {
                        if let Err(e) = self.push_subst(s, w.line) {
                            self.error_item(w.line, "with", &e, self.text(w.span));
                            if failed_with.is_none() {
                                failed_with = Some((w.line, s.target.name.clone()));
                            }
                        }
                    }
                    self.refresh_nonzero();
                }
                ChainItem::Invalid { line, .. } => across.push(*line),
                ChainItem::Step(step) if failed_with.is_some() => {
                    let (wl, wn) = failed_with.clone().unwrap_or_default();
                    let mut tr =
                        self.empty_trace(step.line, step.rel.as_str(), &base.0, step.expr.span);
                    tr.against_line = base.1;
                    let e = EvalError {
                        span: step.expr.span,
                        message: format!("this step depends on the substitution for `{wn}` on line {wl}, which could not be used; it is not judged without it"),
                        kind: crate::lang::eval::ErrorKind::Undeclared,
                    };
                    let tr = self.fail(tr, &e);
                    across.push(step.line);
                    self.items.push(Item::Step(tr));
                }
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
        self.subst_lines.truncate(saved);
        self.refresh_nonzero();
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

    /// Decides `lhs REL rhs`: first with a small work budget; a step that needs more is first
    /// evaluated at rational points of the assumption set, so that a false claim is refuted
    /// there without expanding it, and only a claim that agrees at the points is expanded with
    /// the full budget.
    fn decide(&mut self, lhs_e: &Expr, rhs_e: &Expr, rel: Rel, line: usize) -> StepTrace {
        let ctx = self.sec.ctx.clone();
        let used = ctx.work_used();
        let start = used.max(WORK_LIMIT.saturating_sub(FIRST_TRY_WORK));
        ctx.set_work_used(start);
        let tr = self.decide_expanded(lhs_e, rhs_e, rel, line);
        if !(tr.verdict == Verdict::Error && is_work_limit(&tr.message)) {
            // The statement is charged what the first attempt spent.
            ctx.set_work_used(used.saturating_add(ctx.work_used().saturating_sub(start)));
            return tr;
        }
        ctx.set_work_used(used);
        self.last_eval = None;
        if let Some(tr) = self.refute_at_points(lhs_e, rhs_e, rel, line) {
            return tr;
        }
        self.decide_expanded(lhs_e, rhs_e, rel, line)
    }

    /// Looks for a rational point of the assumption set where the two sides differ, evaluating
    /// them there without normal forms. A refuted `=` or `~` (or a verified `≠`) with that point
    /// as its witness, or `None`. A `=` whose sides take square roots is left to the normal
    /// forms, which tell a sign ambiguity from a refutation.
    fn refute_at_points(
        &mut self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        rel: Rel,
        line: usize,
    ) -> Option<StepTrace> {
        if rel == Rel::Eq && self.takes_roots(&[lhs_e, rhs_e]) {
            return None;
        }
        let units: Vec<Vec<String>> = self.sec.units.iter().map(|(_, g)| g.clone()).collect();
        for sample in 0..POINT_TRIES {
            let mut dom = PointDomain::new(self.dens.clone(), units.clone(), sample);
            let pctx = dom.ctx.clone();
            let env = &self.env;
            let conds_hold = self.sec.nonzero_src.iter().all(|(e, _)| {
                with_ctx(&pctx, || match Evaluator::new(env, &mut dom).eval(e) {
                    Ok(Value::Scalar(x)) => x.zero_status() == Some(false),
                    _ => false,
                })
            });
            if !conds_hold {
                continue;
            }
            let sides = with_ctx(&pctx, || {
                let l = Evaluator::new(env, &mut dom).eval(lhs_e);
                let r = Evaluator::new(env, &mut dom).eval(rhs_e);
                (l, r)
            });
            let (Ok(l), Ok(r)) = sides else {
                continue;
            };
            if matches!(l, Value::Branches(_)) || matches!(r, Value::Branches(_)) {
                return None;
            }
            let Ok((x, y, shape)) = align(l, r) else {
                return None;
            };
            let verdict = with_ctx(&pctx, || {
                let nonzero = |v: Ex| v.zero_status();
                let d: Vec<Option<bool>> = x
                    .iter()
                    .zip(&y)
                    .map(|(a, b)| nonzero(a.clone() - b.clone()))
                    .collect();
                let p: Vec<Option<bool>> = x
                    .iter()
                    .zip(&y)
                    .map(|(a, b)| nonzero(a.clone() + b.clone()))
                    .collect();
                if d.iter().chain(p.iter()).any(|z| z.is_none()) {
                    return None;
                }
                let differs = d.contains(&Some(false));
                let opposite = p.iter().all(|z| *z == Some(true));
                Some(match rel {
                    Rel::Sim => differs && !opposite,
                    _ => differs,
                })
            });
            match verdict {
                None => return None,
                Some(false) => continue,
                Some(true) => {}
            }
            let mut tr = self.empty_trace(line, rel.as_str(), lhs_e, rhs_e.span);
            let w = with_ctx(&pctx, || {
                let show = |v: &[Ex]| {
                    show_components(&v.iter().map(|x| x.display()).collect::<Vec<_>>(), shape)
                };
                let d: Vec<Ex> = x
                    .iter()
                    .zip(&y)
                    .map(|(a, b)| a.clone() - b.clone())
                    .collect();
                let mut residual = show(&d);
                if rel == Rel::Sim {
                    let p: Vec<Ex> = x
                        .iter()
                        .zip(&y)
                        .map(|(a, b)| a.clone() + b.clone())
                        .collect();
                    residual = format!("{residual}; lhs + rhs = {}", show(&p));
                }
                Witness {
                    point: dom.shown(),
                    lhs: show(&x),
                    rhs: show(&y),
                    residual,
                }
            });
            tr.float = self.float_in(lhs_e, rhs_e, dom.f64_domain(), "witness", rel);
            tr.witness = Some(w);
            (tr.verdict, tr.message) = match rel {
                Rel::Ne => (
                    Verdict::Verified,
                    "the two sides differ at the witness point (found before expanding them)"
                        .into(),
                ),
                Rel::Sim => (Verdict::Refuted, "not equal up to sign: the sides differ at the witness point, also after negating one (found before expanding them)".into()),
                Rel::Eq => (
                    Verdict::Refuted,
                    "the two sides differ at the witness point (found before expanding them)"
                        .into(),
                ),
            };
            return Some(tr);
        }
        None
    }

    /// Whether the expressions (through their `let`s and the substitutions in force) take a
    /// square root of something that is not a number.
    fn takes_roots(&self, exprs: &[&Expr]) -> bool {
        let mut all: Vec<Expr> = exprs.iter().map(|e| (*e).clone()).collect();
        for n in self.reachable_names(exprs) {
            if let Some(e) = self.env.lets.get(&n) {
                all.push(e.clone());
            }
            for (t, v) in &self.env.substs {
                if overlaps(t, &n) {
                    all.push(v.clone());
                }
            }
        }
        fn roots(e: &Expr) -> bool {
            // An even power of a norm is a polynomial: `|q|²`.
            if let ExprKind::Pow { base, exp } = &e.kind {
                if let ExprKind::Norm { arg, .. } = &base.kind {
                    if exp % 2 == 0 {
                        return roots(arg);
                    }
                }
            }
            let own = match &e.kind {
                ExprKind::Call { func, .. } => matches!(
                    func,
                    Func::Sqrt
                        | Func::Norm
                        | Func::QuatFromMatrix
                        | Func::QuatFromMatrixRobust
                        | Func::Slerp
                ),
                ExprKind::Norm { .. } => true,
                _ => false,
            };
            let mut child = false;
            crate::lang::eval::for_each_child(e, &mut |c| child = child || roots(c));
            own || child
        }
        all.iter().any(roots)
    }

    /// Decides `lhs REL rhs` by normal forms.
    fn decide_expanded(&mut self, lhs_e: &Expr, rhs_e: &Expr, rel: Rel, line: usize) -> StepTrace {
        let mut tr = self.empty_trace(line, rel.as_str(), lhs_e, rhs_e.span);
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
        let mut ambiguous_sides: Option<(String, Sides)> = None;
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
                Ok(Outcome::SignAmbiguous) => {
                    ambiguous = true;
                    if ambiguous_sides.is_none() {
                        ambiguous_sides = Some((label, sides));
                    }
                }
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
        // With a `±` root, `≠` and `~` are still decided by a point where the principal roots
        // make the sides differ: there the sides are not equal (and not opposite) whatever the
        // sign stands for.
        if ambiguous && failing.is_none() && matches!(rel, Rel::Ne | Rel::Sim) {
            if let Some((label, sides)) = ambiguous_sides.take() {
                if self.witness(&sides, &[], &nonzero, rel).is_some() {
                    failing = Some((label, sides, Vec::new()));
                    ambiguous = false;
                }
            }
        }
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
                let w = self.witness(&sides, &signs, &nonzero, rel);
                (tr.verdict, tr.message) = match &w {
                    Some(_) => (
                        Verdict::Verified,
                        "the two sides differ at the witness point".into(),
                    ),
                    None => (Verdict::Error, NO_WITNESS.into()),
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
                let w = self.witness(&sides, &signs, &nonzero, rel);
                tr.verdict = if w.is_some() {
                    Verdict::Refuted
                } else {
                    Verdict::Error
                };
                tr.message = match (&w, rel) {
                    (Some(_), Rel::Sim) => "not equal up to sign: the sides differ at the witness point, also after negating one".into(),
                    (Some(_), _) => "the two sides differ at the witness point".into(),
                    (None, _) => NO_WITNESS.into(),
                };
                if !label.is_empty() {
                    tr.message = format!("{} ({label})", tr.message);
                }
                if let Some((w, pt)) = w {
                    tr.float = self.float_at_point(lhs_e, rhs_e, &pt, "witness", rel);
                    tr.witness = Some(w);
                }
                if rel == Rel::Eq && tr.verdict == Verdict::Refuted {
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
        // Random small rationals first (the points traces have always shown), then a
        // systematic search over small integers and halves with zero first (a trivial witness
        // such as `u = 0` is found there), then random rationals of growing size.
        let random = (start..start + WITNESS_TRIES).map(Sample::Random);
        let grid = (0..GRID_TRIES).map(Sample::Grid);
        let wide = (start + WITNESS_TRIES..start + WITNESS_TRIES + WIDE_TRIES).map(Sample::Random);
        for sample in random.chain(grid).chain(wide) {
            let Ok(pt) = with_ctx(ctx, || choose_point(ctx, sample, signs)) else {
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
        let mut dom = F64Domain::at(&self.sec.ctx, pt);
        dom.dens = self.dens.clone();
        self.float_in(lhs_e, rhs_e, dom, at, rel)
    }

    /// Both sides in `f64` in the domain `dom`, and the largest difference.
    fn float_in(
        &self,
        lhs_e: &Expr,
        rhs_e: &Expr,
        mut dom: F64Domain,
        at: &str,
        rel: Rel,
    ) -> Option<FloatEval> {
        let l = Evaluator::new(&self.env, &mut dom).eval(lhs_e).ok()?;
        let r = Evaluator::new(&self.env, &mut dom).eval(rhs_e).ok()?;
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

/// Collects the `*.proof` files under `dir`, and the `*.md` files that are proof documents
/// (other Markdown files are skipped).
fn collect_proofs(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            collect_proofs(&p, out);
        } else if p.extension().is_some_and(|x| x == "proof")
            || (crate::literate::is_markdown_path(&p)
                && crate::literate::is_proof_document_file(&p))
        {
            out.push(p);
        }
    }
}
