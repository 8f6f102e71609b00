//! The audit: a second judge of every verdict, sharing no code with the decision procedure.
//!
//! The decision (`check/`, `exact/`, `order/`) is exact; the audit is rigorous in another way:
//! it evaluates the step's syntax tree itself (`eval`) in interval arithmetic of its own
//! (`interval`; exact `a + b π` where values are known in that form), at points it reads
//! from the report's own text. It never makes a verdict; it can only take one away:
//!
//! - a `refuted` step (and an `erratum`, a refutation the file expects) is confirmed at its
//!   witness: every assumption in force must hold there (order assumptions, the ranges of the
//!   angles, with the angle itself inside its range, unit constraints, side conditions;
//!   substitutions are applied by the audit's evaluation) and the relation must fail;
//! - a `≠` verified by a witness is confirmed likewise (the sides differ there);
//! - a verified order step (`<`, `≤`, `>`, `≥`) is probed at a small fixed set of points: the
//!   ends of every range in force (closed ends, and just inside strict ones), inner points of
//!   the ranges, small numbers for scalars and rational unit points for unit quaternions and
//!   vectors; points where the audit does not find every assumption holding are skipped.
//!
//! Where the audit shows rigorously that the decision is wrong (the relation holds at the
//! witness, an assumption fails there, the inequality fails at a probe point), the step
//! becomes an `error` that says it is an internal disagreement and shows the point. Where it
//! cannot evaluate something (a matrix, an elided number) or cannot decide a sign at 1024
//! bits, the verdict stands and the step is recorded as not audited.

pub(crate) mod eval;
pub(crate) mod interval;
pub(crate) mod num;
mod piecewise;
#[doc(hidden)]
pub mod testing;

use crate::check::{StepTrace, Verdict};
use crate::lang::ast::{DeclKind, Expr, ExprKind, Rel};
use eval::{Ev, Val};
use interval::{Prec, Q};
use num::{Fail, Num};
use num_bigint::BigInt;
use num_traits::{One, ToPrimitive, Zero};
use std::collections::HashMap;

/// The precisions tried, in bits, while a sign is not decided.
const PRECISIONS: [u32; 3] = [64, 256, 1024];

/// How many probe points a verified inequality gets.
const PROBES: usize = 48;

/// A fixed scramble of an index (splitmix64), so that the probe points combine the samples of
/// several coordinates without a pattern, the same on every run.
fn mix(i: u64) -> u64 {
    let mut z = i.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The names of a file the audit reads: declarations, `let`s and the substitutions in force.
#[derive(Clone, Copy)]
pub struct Scope<'a> {
    /// The declared symbols and their kinds.
    pub decls: &'a HashMap<String, DeclKind>,
    /// The `let` definitions.
    pub lets: &'a HashMap<String, Expr>,
    /// The substitutions in force, later ones first in priority.
    pub substs: &'a [(String, Expr)],
    /// The user functions (`let f(x) = …`), applied by the audit's own evaluator.
    pub fns: &'a HashMap<String, crate::lang::user_fn::UserFn>,
}

/// An angle range in force: `lo ≤ angle ≤ hi`, the bounds multiples of π.
#[derive(Clone, Debug)]
pub struct Range {
    /// The angle.
    pub angle: String,
    /// The lower bound, a multiple of π.
    pub lo: Q,
    /// Whether the lower bound is excluded.
    pub lo_strict: bool,
    /// The upper bound, a multiple of π.
    pub hi: Q,
    /// Whether the upper bound is excluded.
    pub hi_strict: bool,
    /// No lower bound was written (`assume θ ≤ 90°`): `lo` bounds nothing.
    pub lo_unbounded: bool,
    /// No upper bound was written (`assume θ > 0°`): `hi` bounds nothing.
    pub hi_unbounded: bool,
    /// Its line.
    pub line: usize,
}

/// Everything the audit needs about one step.
#[derive(Clone)]
pub struct Input<'a> {
    /// The left side (the last step that held).
    pub lhs: &'a Expr,
    /// The right side.
    pub rhs: &'a Expr,
    /// The relation.
    pub rel: Rel,
    /// The names in force.
    pub env: Scope<'a>,
    /// The order assumptions in force: `expr > 0` (strict) or `expr ≥ 0`, with their lines.
    pub orders: Vec<(&'a Expr, bool, usize)>,
    /// The angle ranges in force.
    pub ranges: Vec<Range>,
    /// The unit constraints in force: the components whose squares add up to 1.
    pub units: Vec<Vec<String>>,
    /// The side conditions `expr ≠ 0` in force, with their lines.
    pub nonzero: Vec<(&'a Expr, usize)>,
}

/// What the audit concluded about a step.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Audit {
    /// The refutation (or the `≠`) was confirmed at its witness.
    Confirmed,
    /// The verified inequality held at every probe point that satisfies the assumptions.
    Probed,
    /// The audit could not judge the step (why): the verdict stands.
    NotAudited(String),
    /// The audit found the decision wrong (what it found): the step is an error.
    Disagreement(String),
}

impl Audit {
    /// The outcome as the JSON report spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Audit::Confirmed => "confirmed",
            Audit::Probed => "probed",
            Audit::NotAudited(_) => "not-audited",
            Audit::Disagreement(_) => "disagreement",
        }
    }
}

/// How a point gives an angle.
#[derive(Clone, Debug)]
pub enum AngleAt {
    /// Exactly, in degrees.
    Degrees(Q),
    /// As a number of radians, written as an expression (`π/6`).
    Radians(Expr),
    /// By the cosine and sine of its base `angle / den`: the angle is known up to whole
    /// periods `2π den` of the base.
    Base {
        /// The cosine of the base.
        cos: Expr,
        /// The sine of the base.
        sin: Expr,
        /// The denominator of the base.
        den: u32,
    },
}

/// A point as the audit reads it.
#[derive(Clone, Debug, Default)]
pub struct AuditPoint {
    /// The scalars and components, as numeric expressions.
    pub scalars: HashMap<String, Expr>,
    /// The angles.
    pub angles: HashMap<String, AngleAt>,
    /// Coordinates the audit could not read (an elided number).
    pub unreadable: Vec<String>,
}

fn number(x: Q) -> Expr {
    Expr::new(ExprKind::Number(x), Default::default())
}

impl AuditPoint {
    /// The point from the coordinates a witness shows (`x = -2/3`, `cos(θ/2) = 5/13`,
    /// `θ = π/6`) and the exact degrees of its angles. Names the audit does not use (the π
    /// generator, sign generators, scaled angles `t·θ`, which the audit computes from `t` and
    /// `θ`) are left out.
    fn from_shown(
        shown: &[(String, String)],
        degrees: &[(String, Q)],
        decls: &HashMap<String, DeclKind>,
    ) -> AuditPoint {
        let mut pt = AuditPoint::default();
        let mut cs: HashMap<(String, u32), (Option<Expr>, Option<Expr>)> = HashMap::new();
        for (name, text) in shown {
            let parsed = if text.contains('…') {
                None
            } else {
                match crate::lang::parse_expr(text) {
                    (Some(e), d) if d.is_empty() => Some(e),
                    _ => None,
                }
            };
            let Some(e) = parsed else {
                pt.unreadable.push(name.clone());
                continue;
            };
            if let Some((f, angle, den)) = trig_name(name) {
                let slot = cs.entry((angle, den)).or_default();
                if f == "cos" {
                    slot.0 = Some(e);
                } else {
                    slot.1 = Some(e);
                }
                continue;
            }
            match decls.get(name.as_str()) {
                Some(DeclKind::Angle) => {
                    pt.angles.insert(name.clone(), AngleAt::Radians(e));
                }
                // A declared rotation's hidden components `R·x … R·w` are coordinates of
                // the point; other names with `·` are scaled angles.
                _ if name
                    .split_once('·')
                    .is_some_and(|(b, _)| decls.get(b) == Some(&DeclKind::Rotation)) =>
                {
                    pt.scalars.insert(name.clone(), e);
                }
                _ if name.contains('·') || name == "π" || name.starts_with('σ') => {}
                _ => {
                    pt.scalars.insert(name.clone(), e);
                }
            }
        }
        for ((angle, den), (c, s)) in cs {
            if let (Some(cos), Some(sin)) = (c, s) {
                if decls.get(&angle) == Some(&DeclKind::Angle) {
                    pt.angles
                        .entry(angle)
                        .or_insert(AngleAt::Base { cos, sin, den });
                }
            }
        }
        for (angle, d) in degrees {
            pt.angles.insert(angle.clone(), AngleAt::Degrees(d.clone()));
        }
        pt
    }
}

/// `cos θ`, `sin θ`, `cos(θ/2)`: the function, the angle and the denominator of the base.
fn trig_name(name: &str) -> Option<(&'static str, String, u32)> {
    let (f, rest) = if let Some(r) = name.strip_prefix("cos") {
        ("cos", r)
    } else if let Some(r) = name.strip_prefix("sin") {
        ("sin", r)
    } else {
        return None;
    };
    if let Some(a) = rest.strip_prefix(' ') {
        return (!a.is_empty() && !a.contains(' ')).then(|| (f, a.to_string(), 1));
    }
    let inner = rest.strip_prefix('(')?.strip_suffix(')')?;
    let (a, d) = inner.split_once('/')?;
    Some((f, a.to_string(), d.parse().ok()?))
}

/// `atan2(s, c)` exactly at the quarter turns, else as an enclosure.
pub(crate) fn atan2_num(s: &Num, c: &Num, p: Prec) -> Option<Num> {
    let half = Q::new(BigInt::one(), BigInt::from(2));
    match (s.sign()?, c.sign()) {
        (0, Some(1)) => Some(Num::rat(Q::zero(), p)),
        (0, Some(-1)) => Some(Num::pi(p)),
        (1, Some(0)) => Some(Num::exact(Q::zero(), half, p)),
        (-1, Some(0)) => Some(Num::exact(Q::zero(), -half, p)),
        _ => interval::atan2(&s.iv, &c.iv, p).map(Num::inexact),
    }
}

/// A number for a message: exact where known, else about six digits.
fn show(x: &Num) -> String {
    match &x.ex {
        Some((a, b)) if b.is_zero() => a.to_string(),
        Some((a, b)) if a.is_zero() => format!("{b} π"),
        Some((a, b)) => format!("{a} + {b} π"),
        None => format!("≈ {:.6}", x.iv.mid_f64()),
    }
}

fn show_val(v: &Val) -> String {
    let c: Vec<String> = v.components().into_iter().map(show).collect();
    match v {
        Val::Real(_) => c.join(""),
        _ => format!("({})", c.join(", ")),
    }
}

/// The audit's judgement at one point.
struct Judged {
    /// Whether the relation holds there (`None`: not decided).
    rel: Option<bool>,
    /// An assumption that certainly fails there.
    failed: Option<String>,
    /// An assumption the audit could not decide there.
    undecided: Option<String>,
    /// The sides, for messages.
    sides: String,
}

/// The relation between two values, where decided.
fn relation(rel: Rel, l: &Val, r: &Val, p: Prec) -> Result<Option<bool>, Fail> {
    let (l, r) = match (l, r) {
        (Val::Real(a), Val::Quat(_)) => (promote(a, p), r.clone()),
        (Val::Quat(_), Val::Real(b)) => (l.clone(), promote(b, p)),
        _ => (l.clone(), r.clone()),
    };
    if rel.is_order() {
        let (Val::Real(a), Val::Real(b)) = (&l, &r) else {
            return Err(Fail::Skip(
                "an order relation between values that are not numbers".into(),
            ));
        };
        let s = a.sub(b, p).sign();
        return Ok(s.map(|s| match rel {
            Rel::Lt => s < 0,
            Rel::Le => s <= 0,
            Rel::Gt => s > 0,
            _ => s >= 0,
        }));
    }
    let eq = |neg: bool| -> Result<Option<bool>, Fail> {
        let (a, b) = (l.components(), r.components());
        let same_kind = matches!(
            (&l, &r),
            (Val::Real(_), Val::Real(_))
                | (Val::Quat(_), Val::Quat(_))
                | (Val::Vector(_), Val::Vector(_))
        ) || matches!((&l, &r), (Val::Mat(x), Val::Mat(y)) if x.len() == y.len() && x[0].len() == y[0].len());
        if !same_kind || a.len() != b.len() {
            return Err(Fail::Skip("sides of different kinds".into()));
        }
        let mut all_zero = true;
        for (x, y) in a.iter().zip(&b) {
            let d = if neg { x.add(y, p) } else { x.sub(y, p) };
            match d.sign() {
                Some(0) => {}
                Some(_) => return Ok(Some(false)),
                None => all_zero = false,
            }
        }
        Ok(all_zero.then_some(true))
    };
    Ok(match rel {
        Rel::Eq => eq(false)?,
        Rel::Ne => eq(false)?.map(|b| !b),
        _ => match (eq(false)?, eq(true)?) {
            (Some(true), _) | (_, Some(true)) => Some(true),
            (Some(false), Some(false)) => Some(false),
            _ => None,
        },
    })
}

fn promote(a: &Num, p: Prec) -> Val {
    let z = Num::rat(Q::zero(), p);
    Val::Quat([z.clone(), z.clone(), z, a.clone()])
}

/// Whether the angle of a range lies in it at the point (`None`: not decided).
fn range_holds(r: &Range, at: &AngleAt, ev: &mut Ev) -> Result<Option<bool>, Fail> {
    let p = ev.p;
    let lo = Num::exact(Q::zero(), r.lo.clone(), p);
    let hi = Num::exact(Q::zero(), r.hi.clone(), p);
    let inside = |t: &Num| -> Option<bool> {
        let a = t.sub(&lo, p).sign();
        let b = hi.sub(t, p).sign();
        let out = |s: Option<i32>, strict: bool| s.is_some_and(|s| s < 0 || (s == 0 && strict));
        let ok = |s: Option<i32>, strict: bool| s.is_some_and(|s| s > 0 || (s == 0 && !strict));
        let (a_out, a_ok) = if r.lo_unbounded {
            (false, true)
        } else {
            (out(a, r.lo_strict), ok(a, r.lo_strict))
        };
        let (b_out, b_ok) = if r.hi_unbounded {
            (false, true)
        } else {
            (out(b, r.hi_strict), ok(b, r.hi_strict))
        };
        if a_out || b_out {
            Some(false)
        } else if a_ok && b_ok {
            Some(true)
        } else {
            None
        }
    };
    match at {
        AngleAt::Degrees(d) => Ok(inside(&Num::exact(
            Q::zero(),
            d / Q::from_integer(180.into()),
            p,
        ))),
        AngleAt::Radians(e) => Ok(inside(&ev.numeric(e)?)),
        // A one-sided range holds at some turn of every base: the angle is known only up to
        // whole periods there.
        AngleAt::Base { .. } if r.lo_unbounded || r.hi_unbounded => Ok(Some(true)),
        AngleAt::Base { cos, sin, den } => {
            let c = ev.numeric(cos)?;
            let s = ev.numeric(sin)?;
            let Some(phi) = atan2_num(&s, &c, p) else {
                return Ok(None);
            };
            // The angle is den (φ + 2π k) for some integer k. The range is at most a turn wide
            // and the values are 2π den apart, so only the k next to the estimate can fall in
            // it; the estimate only chooses them, each is then tested rigorously.
            let d = f64::from(*den);
            let f = phi.iv.mid_f64();
            let lo_f = r.lo.to_f64().unwrap_or(0.0) * std::f64::consts::PI;
            let k0 = ((lo_f / d - f) / std::f64::consts::TAU).floor() as i64;
            let two_pi = Num::exact(Q::zero(), Q::from_integer(2.into()), p);
            let den_q = Num::rat(Q::from_integer((*den).into()), p);
            let mut all_out = true;
            for k in k0 - 2..=k0 + 3 {
                let t = phi
                    .add(&two_pi.mul(&Num::rat(Q::from_integer(k.into()), p), p), p)
                    .mul(&den_q, p);
                match inside(&t) {
                    Some(true) => return Ok(Some(true)),
                    Some(false) => {}
                    None => all_out = false,
                }
            }
            Ok(all_out.then_some(false))
        }
    }
}

/// The sides and the assumptions at one point and precision.
fn judge(input: &Input, point: &AuditPoint, p: Prec) -> Result<Judged, Fail> {
    let mut ev = Ev::new(input, point, p);
    let l = ev.eval(input.lhs)?;
    let r = ev.eval(input.rhs)?;
    let rel = relation(input.rel, &l, &r, p)?;
    let sides = format!("lhs {}, rhs {}", show_val(&l), show_val(&r));
    let mut failed = None;
    let mut undecided = None;
    for (e, strict, line) in &input.orders {
        match ev.real(e) {
            Ok(x) => match x.sign() {
                Some(s) if s < 0 || (*strict && s == 0) => {
                    failed = Some(format!("the order assumption on line {line}"))
                }
                Some(_) => {}
                None => undecided = Some(format!("the order assumption on line {line}")),
            },
            Err(Fail::DivZero) => {
                failed = Some(format!(
                    "the order assumption on line {line} (a division by 0)"
                ))
            }
            Err(_) => undecided = Some(format!("the order assumption on line {line}")),
        }
    }
    for (e, line) in &input.nonzero {
        match ev.real(e) {
            Ok(x) if x.sign() == Some(0) => {
                failed = Some(format!("the side condition on line {line}"))
            }
            Err(Fail::DivZero) => failed = Some(format!("the side condition on line {line}")),
            _ => {}
        }
    }
    for comps in &input.units {
        let mut sum = Num::rat(Q::zero(), p);
        let mut ok = true;
        for c in comps {
            match ev.real(&Expr::new(ExprKind::Name(c.clone()), Default::default())) {
                Ok(x) => sum = sum.add(&x.mul(&x, p), p),
                Err(_) => ok = false,
            }
        }
        if ok && matches!(sum.sub(&Num::rat(Q::one(), p), p).sign(), Some(s) if s != 0) {
            failed = Some(format!("the unit constraint on {}", comps.join(", ")));
        }
    }
    let used = ev.used_angles.clone();
    for r in &input.ranges {
        // A substitution for the angle replaces it in the step: the range is then the
        // decision's condition on the substituted value (a constant is compared with the
        // bounds there), which the audit does not judge.
        if input.env.substs.iter().any(|(n, _)| *n == r.angle) {
            undecided = Some(format!("the range on line {} under a substitution", r.line));
            continue;
        }
        if !used.contains(&r.angle) {
            continue;
        }
        let at = input_angle(point, &r.angle);
        let verdict = match at {
            Some(at) => range_holds(r, &at, &mut ev),
            None => Ok(None),
        };
        match verdict {
            Ok(Some(true)) => {}
            Ok(Some(false)) => {
                failed = Some(format!(
                    "the range of {} on line {} (the angle itself is outside it)",
                    r.angle, r.line
                ))
            }
            _ => undecided = Some(format!("the range on line {}", r.line)),
        }
    }
    Ok(Judged {
        rel,
        failed,
        undecided,
        sides,
    })
}

/// The angle as the point gives it, unless a substitution replaces it (then the audit's
/// evaluation saw the substituted value, which the range must also contain).
fn input_angle(point: &AuditPoint, angle: &str) -> Option<AngleAt> {
    point.angles.get(angle).cloned()
}

/// Judges a point at growing precisions until the relation and the assumptions are decided
/// (or an assumption certainly fails).
fn judge_until_decided(input: &Input, point: &AuditPoint) -> Result<Judged, Fail> {
    let mut last = Err(Fail::Imprecise);
    for bits in PRECISIONS {
        match judge(input, point, Prec(bits)) {
            Ok(j) if j.failed.is_some() || (j.rel.is_some() && j.undecided.is_none()) => {
                return Ok(j)
            }
            Err(Fail::Imprecise) => last = Err(Fail::Imprecise),
            Err(e) => return Err(e),
            Ok(j) => last = Ok(j),
        }
    }
    last
}

fn show_point(shown: &[(String, String)]) -> String {
    if shown.is_empty() {
        return "(no coordinates)".into();
    }
    shown
        .iter()
        .map(|(n, v)| format!("{n} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Confirms a witness: the assumptions hold there, and the relation holds (`want`) or fails.
fn confirm(input: &Input, point: &AuditPoint, shown: &[(String, String)], want: bool) -> Audit {
    let at = show_point(shown);
    match judge_until_decided(input, point) {
        Err(Fail::Skip(why)) => Audit::NotAudited(why),
        Err(Fail::Imprecise) => Audit::NotAudited("a sign not decided at 1024 bits".into()),
        Err(Fail::DivZero) => Audit::Disagreement(format!(
            "at the witness point {at} a side is undefined (a division by 0)"
        )),
        Ok(j) => {
            if let Some(f) = j.failed {
                return Audit::Disagreement(format!("the witness point {at} does not satisfy {f}"));
            }
            match j.rel {
                Some(h) if h != want => Audit::Disagreement(format!(
                    "at the witness point {at} the relation {} ({})",
                    if h { "holds" } else { "fails" },
                    j.sides
                )),
                Some(_) if j.undecided.is_none() => Audit::Confirmed,
                Some(_) => Audit::NotAudited(format!(
                    "{} is not decided at the witness point",
                    j.undecided.unwrap_or_default()
                )),
                None => Audit::NotAudited("the relation is not decided at 1024 bits".into()),
            }
        }
    }
}

/// The declared symbols an expression depends on, through `let`s and substitutions.
fn symbols(e: &Expr, env: &Scope, out: &mut Vec<String>, seen: &mut Vec<String>, depth: usize) {
    if depth > 200 {
        return;
    }
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match &e.kind {
            ExprKind::Name(n) => {
                if seen.contains(n) {
                    continue;
                }
                seen.push(n.clone());
                for (m, v) in env.substs {
                    if m == n || m.rsplit_once('_').is_some_and(|(b, _)| b == n) {
                        symbols(v, env, out, seen, depth + 1);
                    }
                }
                if let Some(d) = env.lets.get(n) {
                    symbols(d, env, out, seen, depth + 1);
                }
                let base = if env.decls.contains_key(n) {
                    Some(n.as_str())
                } else {
                    n.rsplit_once('_')
                        .map(|(b, _)| b)
                        .filter(|b| env.decls.contains_key(*b))
                };
                if let Some(b) = base {
                    if !out.iter().any(|o| o == b) {
                        out.push(b.to_string());
                    }
                }
            }
            ExprKind::Neg(a)
            | ExprKind::Conj(a)
            | ExprKind::Transpose(a)
            | ExprKind::Degrees(a) => stack.push(a),
            ExprKind::Pow { base, .. } => stack.push(base),
            ExprKind::Norm { arg, .. } => stack.push(arg),
            ExprKind::Binary { lhs, rhs, .. } => {
                stack.push(lhs);
                stack.push(rhs);
            }
            ExprKind::Index { base, indices } => {
                stack.push(base);
                stack.extend(indices.iter());
            }
            ExprKind::Call { args, .. } => stack.extend(args.iter()),
            ExprKind::Apply { name, args, .. } => {
                stack.extend(args.iter());
                // The body's own names, its parameters left out (they are the arguments).
                if let Some(f) = env.fns.get(&name.name) {
                    let params: Vec<String> = f
                        .params
                        .iter()
                        .map(|p| p.name.clone())
                        .filter(|p| !seen.contains(p))
                        .collect();
                    seen.extend(params.iter().cloned());
                    symbols(&f.body, env, out, seen, depth + 1);
                    seen.retain(|s| !params.contains(s));
                }
            }
            ExprKind::Quat(parts) => stack.extend(parts.iter()),
            ExprKind::QuatParts { vector, scalar } => {
                stack.push(vector);
                stack.push(scalar);
            }
            ExprKind::Vector(v) => stack.extend(v.iter()),
            ExprKind::Matrix(rows) => {
                for r in rows {
                    stack.extend(r.iter());
                }
            }
            _ => {}
        }
    }
}

fn syms_of(e: &Expr, env: &Scope) -> Vec<String> {
    let mut out = Vec::new();
    symbols(e, env, &mut out, &mut Vec::new(), 0);
    out
}

fn qr(n: i64, d: i64) -> Q {
    Q::new(BigInt::from(n), BigInt::from(d))
}

/// The values a scalar takes at the probe points.
fn scalar_samples() -> Vec<Q> {
    [
        (0, 1),
        (1, 1),
        (-1, 1),
        (2, 1),
        (-2, 1),
        (1, 2),
        (-1, 2),
        (3, 1),
        (-3, 1),
        (1, 3),
        (10, 1),
        (-10, 1),
        (1, 10),
        (-1, 10),
        (100, 1),
        (5, 2),
        (-5, 2),
    ]
    .iter()
    .map(|&(n, d)| qr(n, d))
    .collect()
}

/// Rational points of the unit sphere in 3 and 4 dimensions.
fn unit_samples(n: usize) -> Vec<Vec<Q>> {
    let rows: Vec<Vec<(i64, i64)>> = if n == 3 {
        vec![
            vec![(1, 1), (0, 1), (0, 1)],
            vec![(0, 1), (1, 1), (0, 1)],
            vec![(0, 1), (0, 1), (1, 1)],
            vec![(2, 3), (-2, 3), (1, 3)],
            vec![(3, 5), (0, 1), (4, 5)],
            vec![(-1, 1), (0, 1), (0, 1)],
            vec![(0, 1), (-3, 5), (4, 5)],
            vec![(0, 1), (0, 1), (-1, 1)],
        ]
    } else {
        vec![
            vec![(0, 1), (0, 1), (0, 1), (1, 1)],
            vec![(1, 1), (0, 1), (0, 1), (0, 1)],
            vec![(0, 1), (1, 1), (0, 1), (0, 1)],
            vec![(0, 1), (0, 1), (1, 1), (0, 1)],
            vec![(1, 2), (1, 2), (1, 2), (1, 2)],
            vec![(-1, 2), (1, 2), (-1, 2), (1, 2)],
            vec![(2, 3), (-2, 3), (1, 3), (0, 1)],
            vec![(0, 1), (0, 1), (0, 1), (-1, 1)],
            vec![(3, 5), (0, 1), (0, 1), (4, 5)],
            vec![(0, 1), (-4, 5), (0, 1), (3, 5)],
        ]
    };
    rows.into_iter()
        .map(|r| r.into_iter().map(|(a, b)| qr(a, b)).collect())
        .collect()
}

/// The angles (in degrees) an angle takes at the probe points: the ends of its range (just
/// inside a strict end) and inner points, or a spread of the circle without a range.
fn angle_samples(r: Option<&Range>) -> Vec<AngleAt> {
    let deg = |x: Q| AngleAt::Degrees(x);
    let Some(r) = r else {
        let mut out: Vec<AngleAt> = [0, 30, 45, 90, 120, 180, 270, -60, 200, 315]
            .iter()
            .map(|&d| deg(qr(d, 1)))
            .collect();
        out.push(AngleAt::Radians(number(Q::one())));
        return out;
    };
    let k = Q::from_integer(180.into());
    let (lo, hi) = (&r.lo * &k, &r.hi * &k);
    let w = &hi - &lo;
    let tiny = &w / Q::from_integer(1000.into());
    let first = if r.lo_strict { &lo + &tiny } else { lo.clone() };
    let last = if r.hi_strict { &hi - &tiny } else { hi.clone() };
    let mut out = vec![deg(first), deg(last)];
    for (n, d) in [
        (1, 2),
        (1, 4),
        (3, 4),
        (1, 3),
        (1, 10),
        (9, 10),
        (1, 100),
        (99, 100),
    ] {
        out.push(deg(&lo + &w * qr(n, d)));
    }
    out
}

/// One coordinate group of the probes: a list of assignments, each a list of `(name, value)`.
enum Coord {
    Scalar(String, Vec<Q>),
    Unit(Vec<String>, Vec<Vec<Q>>),
    Angle(String, Vec<AngleAt>),
}

impl Coord {
    fn len(&self) -> usize {
        match self {
            Coord::Scalar(_, v) => v.len(),
            Coord::Unit(_, v) => v.len(),
            Coord::Angle(_, v) => v.len(),
        }
    }
}

/// Probes a verified inequality at the fixed probe points.
fn probe(input: &Input) -> Audit {
    let env = &input.env;
    // The symbols of the step, and of the order assumptions that share one with it.
    let mut syms = syms_of(input.lhs, env);
    for s in syms_of(input.rhs, env) {
        if !syms.contains(&s) {
            syms.push(s);
        }
    }
    let order_syms: Vec<Vec<String>> = input
        .orders
        .iter()
        .map(|(e, _, _)| syms_of(e, env))
        .collect();
    let mut used = vec![false; input.orders.len()];
    loop {
        let mut grew = false;
        for (i, os) in order_syms.iter().enumerate() {
            if !used[i] && os.iter().any(|s| syms.contains(s)) {
                used[i] = true;
                for s in os {
                    if !syms.contains(s) {
                        syms.push(s.clone());
                        grew = true;
                    }
                }
            }
        }
        if !grew {
            break;
        }
    }
    let orders: Vec<(&Expr, bool, usize)> = input
        .orders
        .iter()
        .zip(&used)
        .filter(|(_, u)| **u)
        .map(|(o, _)| *o)
        .collect();
    let nonzero: Vec<(&Expr, usize)> = input
        .nonzero
        .iter()
        .filter(|(e, _)| syms_of(e, env).iter().all(|s| syms.contains(s)))
        .copied()
        .collect();
    let units: Vec<Vec<String>> = input
        .units
        .iter()
        .filter(|c| {
            c.iter().any(|n| {
                syms.iter()
                    .any(|s| n == s || n.starts_with(&format!("{s}_")))
            })
        })
        .cloned()
        .collect();
    let filtered = Input {
        orders,
        nonzero,
        units: units.clone(),
        ..input.clone()
    };
    // The coordinates.
    let mut coords: Vec<Coord> = Vec::new();
    let mut unit_comps: Vec<String> = Vec::new();
    for u in &units {
        if u.len() != 3 && u.len() != 4 {
            return Audit::NotAudited("a unit constraint the probes do not sample".into());
        }
        unit_comps.extend(u.iter().cloned());
        coords.push(Coord::Unit(u.clone(), unit_samples(u.len())));
    }
    for s in &syms {
        match env.decls.get(s) {
            Some(DeclKind::Scalar) => coords.push(Coord::Scalar(s.clone(), scalar_samples())),
            Some(DeclKind::Angle) => {
                // The narrowest range of the angle.
                let r = input
                    .ranges
                    .iter()
                    .filter(|r| &r.angle == s)
                    .min_by(|a, b| (&a.hi - &a.lo).cmp(&(&b.hi - &b.lo)));
                coords.push(Coord::Angle(s.clone(), angle_samples(r)));
            }
            Some(DeclKind::Quaternion) | Some(DeclKind::Vector) => {
                let parts: &[&str] = if env.decls.get(s) == Some(&DeclKind::Quaternion) {
                    &["x", "y", "z", "w"]
                } else {
                    &["x", "y", "z"]
                };
                for c in parts {
                    let n = format!("{s}_{c}");
                    if !unit_comps.contains(&n) {
                        coords.push(Coord::Scalar(n, scalar_samples()));
                    }
                }
            }
            _ => {
                return Audit::NotAudited("a matrix symbol, which the probes do not sample".into())
            }
        }
    }
    let count = if coords.is_empty() { 1 } else { PROBES };
    let mut tested = 0;
    for i in 0..count {
        let mut pt = AuditPoint::default();
        let mut shown: Vec<(String, String)> = Vec::new();
        for (j, c) in coords.iter().enumerate() {
            let idx = if i == 0 {
                0
            } else {
                (mix((i * 64 + j) as u64) % c.len() as u64) as usize
            };
            match c {
                Coord::Scalar(n, v) => {
                    pt.scalars.insert(n.clone(), number(v[idx].clone()));
                    shown.push((n.clone(), v[idx].to_string()));
                }
                Coord::Unit(ns, v) => {
                    for (n, x) in ns.iter().zip(&v[idx]) {
                        pt.scalars.insert(n.clone(), number(x.clone()));
                        shown.push((n.clone(), x.to_string()));
                    }
                }
                Coord::Angle(n, v) => {
                    let text = match &v[idx] {
                        AngleAt::Degrees(d) => format!("{d}°"),
                        _ => "1 (radian)".to_string(),
                    };
                    pt.angles.insert(n.clone(), v[idx].clone());
                    shown.push((n.clone(), text));
                }
            }
        }
        let mut j = None;
        for bits in [PRECISIONS[0], PRECISIONS[1]] {
            match judge(&filtered, &pt, Prec(bits)) {
                Ok(x) if x.rel.is_some() || x.failed.is_some() => {
                    j = Some(x);
                    break;
                }
                Err(Fail::Skip(why)) => return Audit::NotAudited(why),
                _ => {}
            }
        }
        let Some(j) = j else { continue };
        if j.failed.is_some() || j.undecided.is_some() {
            continue;
        }
        tested += 1;
        if j.rel == Some(false) {
            return Audit::Disagreement(format!(
                "the inequality fails at {}, which satisfies every assumption ({})",
                show_point(&shown),
                j.sides
            ));
        }
    }
    if tested == 0 {
        Audit::NotAudited("no probe point satisfies the assumptions".into())
    } else {
        Audit::Probed
    }
}

/// The point of a witness (or the empty point, for a step about numbers alone).
fn witness_point(tr: &StepTrace, input: &Input) -> Option<(AuditPoint, Vec<(String, String)>)> {
    match &tr.witness {
        Some(w) => {
            let full = &w.exact_point;
            let shown = if full.shown.is_empty() && full.degrees.is_empty() {
                &w.point
            } else {
                &full.shown
            };
            Some((
                AuditPoint::from_shown(shown, &full.degrees, input.env.decls),
                w.point.clone(),
            ))
        }
        None => {
            let mut s = syms_of(input.lhs, &input.env);
            s.extend(syms_of(input.rhs, &input.env));
            s.is_empty().then(|| (AuditPoint::default(), Vec::new()))
        }
    }
}

/// Reviews one decided step: confirms a refutation or a `≠` at its witness, probes a verified
/// inequality. A disagreement makes the step an `error` that says so; the outcome is recorded
/// in the trace.
pub fn review(input: &Input, tr: &mut StepTrace) {
    let audit = match (tr.verdict, input.rel) {
        (Verdict::Refuted, _) | (Verdict::Verified, Rel::Ne) => {
            let want = tr.verdict == Verdict::Verified;
            match witness_point(tr, input) {
                Some((pt, shown)) => confirm(input, &pt, &shown, want),
                None if want => Audit::NotAudited("a `≠` without a witness point".into()),
                None => Audit::NotAudited("a refutation without a witness point".into()),
            }
        }
        (Verdict::Verified, r) if r.is_order() => probe(input),
        _ => return,
    };
    if let Audit::Disagreement(what) = &audit {
        let was = tr.verdict.as_str();
        tr.message = crate::lang::Message::text(format!(
            "internal disagreement: the decision was `{was}` ("
        ))
        .then(&tr.message)
        .and(format!(
            "), but the independent audit finds that {what}; the step is not judged"
        ));
        tr.verdict = Verdict::Error;
    }
    tr.audit = Some(audit);
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::Signed;

    #[test]
    fn trig_names_are_read() {
        assert_eq!(trig_name("cos θ"), Some(("cos", "θ".to_string(), 1)));
        assert_eq!(trig_name("sin(θ/2)"), Some(("sin", "θ".to_string(), 2)));
        assert_eq!(trig_name("cost"), None);
    }

    #[test]
    fn negative_signs() {
        let p = Prec(64);
        let x = Num::rat(qr(-3, 2), p);
        assert_eq!(x.sign(), Some(-1));
        assert!(x.abs().as_rational().is_some_and(|v| v.is_positive()));
    }
}
