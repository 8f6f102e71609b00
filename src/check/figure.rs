//! The `figure` statement: the data of a figure, computed from the file's own values with the
//! evaluator (exactly at rational sample points, and in `f64`), carried in the trace as a
//! [`Figure`]. A figure decides nothing; a figure that cannot be computed is an `error` step
//! whose relation is `figure`.

mod samples;

use super::fmt::fmt_f64;
use super::scope::Checker;
use super::trace::{Item, Statement};
use crate::exact::coeff::Q;
use crate::exact::ex::{with_ctx, Ex};
use crate::figure::{Curve, Figure, Panel, Path3, Plot, Space, Style3};
use crate::geom::{self, Mat, Quat, Vec3};
use crate::geom::{Angle, EulerError, EulerSeq};
use crate::lang::ast::{
    DeclKind, Expr, ExprKind, FigureArg, FigureKind, FigureRange, FigureStmt, Func, Stmt,
};
use crate::lang::diag::Span;
use crate::lang::domain::PointDomain;
use crate::lang::eval::{kind_name, Env, ErrorKind, EvalError, Evaluator, Value};
use crate::scalar::Scalar;
use num_rational::BigRational;
use num_traits::ToPrimitive;
use samples::*;
use std::f64::consts::PI;

/// Errors of exactly zero are drawn at this value on the log scale.
const ERROR_FLOOR: f64 = 1e-18;

/// Samples of a range without `in N steps`: intervals of an evenly spaced range, and halvings
/// of the distance (two samples per halving) of a `towards` range.
const DEFAULT_STEPS: u32 = 60;
const DEFAULT_TOWARDS_STEPS: u32 = 60;
/// Samples along `t ∈ [0, 1]` of an interpolation, and along the arc of a rotation.
const INTERPOLATION_STEPS: usize = 40;
const ARC_STEPS: usize = 32;

type FResult<T> = Result<T, EvalError>;

fn ferr(span: Span, message: impl Into<crate::lang::Message>) -> EvalError {
    EvalError {
        span,
        message: message.into(),
        kind: ErrorKind::Type,
    }
}

/// The value of a parameter at one sample.
#[derive(Clone, Debug)]
enum At {
    /// An angle parameter: the cosine and sine of its base `θ/d`, a rational point of the
    /// circle.
    Angle(Q, Q),
    /// A scalar parameter.
    Scalar(Q),
}

/// A parameter: its name, whether it is an angle, and the denominator of its base.
struct Param {
    name: String,
    angle: bool,
    den: u32,
}

/// One end of a range: its value in radians (angles) or as a number (scalars), and for an
/// angle, its exact multiple of π when it has one.
struct End {
    value: f64,
    pi: Option<BigRational>,
    rational: Option<BigRational>,
}

impl Checker<'_> {
    /// Computes a figure and pushes it (or the `error` step that says why it cannot be drawn).
    pub(super) fn figure(&mut self, st: &Stmt, f: &FigureStmt) {
        let r = match f.kind {
            FigureKind::ExtractionError => self.extraction_figure(st, f),
            FigureKind::Interpolation => self.interpolation_figure(st, f),
            FigureKind::Rotation => self.rotation_figure(st, f),
        };
        match r {
            Ok(fig) => self.items.push(Item::Figure(fig)),
            Err(e) => self.error_item(st.line, Statement::Figure, &e, self.text(st.span)),
        }
    }

    /// The statement's arguments as written.
    fn figure_source(&self, st: &Stmt, f: &FigureStmt) -> String {
        let whole = self.text(st.span);
        match whole.find(f.name.name.as_str()) {
            Some(i) => whole[i..].to_string(),
            None => whole,
        }
    }

    /// Evaluates `e` exactly at a rational point where `param` takes `at`, in an environment
    /// where the parameter is declared. Every other free symbol is an error: a figure plots
    /// numbers.
    fn eval_at(
        &self,
        env: &Env,
        e: &Expr,
        param: Option<(&Param, &At)>,
    ) -> FResult<(Value<Ex>, PointDomain)> {
        let units: Vec<Vec<String>> = self.sec.units.iter().map(|(_, g)| g.clone()).collect();
        let mut dom = PointDomain::new(self.dens.clone(), units, 0);
        if let Some((p, at)) = param {
            match at {
                At::Angle(c, s) => {
                    dom.bases
                        .insert((p.name.clone(), p.den), (c.clone(), s.clone()));
                }
                At::Scalar(x) => {
                    dom.values.insert(p.name.clone(), x.clone());
                }
            }
        }
        let pctx = dom.ctx.clone();
        let v = with_ctx(&pctx, || Evaluator::new(env, &mut dom).eval(e))?;
        if let Some(name) = dom.order.first() {
            let only = match param {
                Some((p, _)) => format!(" (only the range's parameter `{}` varies)", p.name),
                None => String::new(),
            };
            return Err(ferr(
                e.span,
                format!(
                    "a figure plots numbers, but this depends on the free symbol `{name}`, which has no value here{only}; give it one with `assume` or `let`"
                ),
            ));
        }
        if let Some(x) = first_failure(&v) {
            return Err(EvalError {
                span: e.span,
                message: x.into(),
                kind: ErrorKind::Arithmetic,
            });
        }
        Ok((v, dom))
    }

    /// A numeric end of a range.
    fn range_end(&mut self, e: &Expr) -> FResult<(bool, End)> {
        let v = self.eval_exact(e)?;
        match v {
            Value::Angle(a) if a.terms.is_empty() => Ok((
                true,
                End {
                    value: a.pi.to_f64().unwrap_or(f64::NAN) * PI,
                    pi: Some(a.pi.clone()),
                    rational: None,
                },
            )),
            Value::Scalar(x) if x.is_numeric() && x.err().is_none() => {
                let rational = x.as_rational().map(|q| q.to_big());
                Ok((
                    false,
                    End {
                        value: with_ctx(&self.sec.ctx, || x.to_f64()),
                        pi: None,
                        rational,
                    },
                ))
            }
            other => Err(ferr(
                e.span,
                format!(
                    "the end of a range is a number or an angle such as `180°`, not {}",
                    describe(&other)
                ),
            )),
        }
    }

    // -----------------------------------------------------------------------------------------
    // extraction_error(PATH, θ from A to B)

    fn extraction_figure(&mut self, st: &Stmt, f: &FigureStmt) -> FResult<Figure> {
        let usage = f.kind.usage();
        let (path, range) = match f.args.as_slice() {
            [FigureArg::Expr(p), FigureArg::Range(r)] => (p, r),
            [FigureArg::Expr(_), other] => {
                return Err(ferr(
                    other.span(),
                    format!(
                        "expected the range of the parameter, as in `θ from 90° to 180°`: {usage}"
                    ),
                ))
            }
            [other, ..] if !matches!(other, FigureArg::Expr(_)) => {
                return Err(ferr(
                    other.span(),
                    format!("expected the path of rotations first: {usage}"),
                ))
            }
            _ => {
                return Err(ferr(
                    f.name.span,
                    format!(
                        "`extraction_error` takes 2 arguments, found {}: {usage}",
                        f.args.len()
                    ),
                ))
            }
        };
        let (env, param, samples, x_of) = self.sweep(st, range)?;
        let end_text = self.text(range.to.span);
        let (mut lecture, mut robust) = (Vec::new(), Vec::new());
        for at in &samples {
            let (v, dom) = self.eval_at(&env, path, Some((&param, at)))?;
            let q = match v {
                Value::Quat(q) => q,
                other => {
                    return Err(ferr(
                        path.span,
                        format!(
                        "the path of `extraction_error` is a quaternion written with `{}`, not {}",
                        param.name,
                        describe(&other)
                    ),
                    ))
                }
            };
            let x = x_of(at);
            let pctx = dom.ctx.clone();
            // A rational unit quaternion (every path without radicals): the same exact values
            // in integers over one denominator. Anything else, and a path that is not unit
            // (whose error is reported below), takes the general exact path.
            if let Some(errs) = with_ctx(&pctx, || RationalQuat::of(&q)).and_then(|r| r.errors()) {
                lecture.push((x, errs.0));
                robust.push((x, errs.1));
                continue;
            }
            let errs = with_ctx(&pctx, || -> FResult<(Option<f64>, Option<f64>)> {
                let n2 = q.norm2() - Ex::one();
                if n2.zero_status() != Some(true) {
                    return Err(ferr(
                        path.span,
                        format!(
                            "the path is not a unit quaternion: at {} = {} its squared norm is {}",
                            param.name,
                            fmt_param(&param, x, range.towards, &end_text),
                            short_number(&(n2 + Ex::one()))
                        ),
                    ));
                }
                Ok(extraction_errors(&q))
            })?;
            lecture.push((x, errs.0));
            robust.push((x, errs.1));
        }
        let unit = if param.angle { "degrees" } else { "" };
        let x_label = if range.towards {
            format!("distance to {} = {end_text}{}", param.name, paren(unit))
        } else {
            format!("{}{}", param.name, paren(unit))
        };
        let worst = |c: &[(f64, Option<f64>)]| c.iter().filter_map(|p| p.1).fold(0.0, f64::max);
        let (wl, wr) = (worst(&lecture), worst(&robust));
        let refused = lecture.iter().filter(|p| p.1.is_none()).count();
        let refused_text = match refused {
            0 => String::new(),
            1 => " At one sample the lecture's extraction gives no number: the rounded matrix has 1 + trace ≤ 0, so q_w = √(1 + trace)/2 is 0 (a half turn, refused) or not a real number; its curve has a gap there.".to_string(),
            n => format!(" At {n} samples the lecture's extraction gives no number: the rounded matrix has 1 + trace ≤ 0, so q_w = √(1 + trace)/2 is 0 (a half turn, refused) or not a real number; its curve has gaps there."),
        };
        let spacing = if range.towards {
            format!(
                "{} samples approaching {} = {end_text}, the distance halving every two samples",
                samples.len(),
                param.name
            )
        } else {
            format!(
                "{} evenly spaced samples of {} from {} to {end_text}",
                samples.len(),
                param.name,
                self.text(range.from.span)
            )
        };
        let caption = format!(
            "The f64 error of the lecture's extraction quat_from_matrix and of the robust extraction quat_from_matrix_robust along the path Q = {} ({spacing}). \
             Each sample is a rational point, so Q is exact there; each extraction is given matrix(Q) correctly rounded to f64, and its error is the largest component difference from the exact Q (up to sign), computed exactly and then rounded. \
             The lecture's error reaches {}, the robust one's {}.{refused_text} Errors of exactly 0 are drawn at 10⁻¹⁸.",
            self.text(path.span),
            fmt_err(wl),
            fmt_err(wr),
        );
        Ok(Figure {
            line: st.line,
            kind: f.kind.name().to_string(),
            source: self.figure_source(st, f),
            title: "Extraction error along a path".to_string(),
            caption,
            panels: vec![Panel::Plot(Plot {
                x_label,
                y_label: "largest component error".to_string(),
                x_log: range.towards,
                y_log: true,
                y_floor: Some(ERROR_FLOOR),
                curves: vec![
                    Curve {
                        label: "lecture's extraction (quat_from_matrix)".to_string(),
                        points: lecture,
                    },
                    Curve {
                        label: "robust extraction (quat_from_matrix_robust)".to_string(),
                        points: robust,
                    },
                ],
            })],
        })
    }

    /// The environment with the range's parameter declared, the parameter, its samples and
    /// the horizontal coordinate of each (degrees for angles; for `towards`, the distance to
    /// the end).
    #[allow(clippy::type_complexity)]
    fn sweep(
        &mut self,
        st: &Stmt,
        r: &FigureRange,
    ) -> FResult<(Env, Param, Vec<At>, Box<dyn Fn(&At) -> f64>)> {
        let (a_angle, a) = self.range_end(&r.from)?;
        let (b_angle, b) = self.range_end(&r.to)?;
        if a_angle != b_angle {
            return Err(ferr(
                r.span,
                "both ends of a range are angles (`0°`, `π/2`) or both are numbers",
            ));
        }
        if !(a.value.is_finite() && b.value.is_finite()) || a.value == b.value {
            return Err(ferr(r.span, "the two ends of a range must differ"));
        }
        let name = r.param.name.clone();
        let kind = if a_angle {
            DeclKind::Angle
        } else {
            DeclKind::Scalar
        };
        if let Some(k) = self.env.decls.get(&name) {
            if *k != kind {
                return Err(ferr(
                    r.param.span,
                    format!(
                        "`{name}` is declared as a {}, but this range runs over {}",
                        k.keyword(),
                        if a_angle { "angles" } else { "numbers" }
                    ),
                ));
            }
        }
        if let Some(i) = self
            .env
            .substs
            .iter()
            .position(|(t, _)| super::scope::overlaps(t, &name))
        {
            let line = self.subst_lines.get(i).copied().unwrap_or(0);
            return Err(ferr(
                r.param.span,
                crate::lang::Message::text(format!("`{name}` has a substitution in force ("))
                    .line(line)
                    .and("); a range's parameter must be free"),
            ));
        }
        let mut env = self.env.clone();
        env.declare(&name, kind);
        // The angles' base denominators, with the parameter declared.
        let saved = std::mem::replace(&mut self.env, env);
        self.dens = self.dens_for(st);
        let env = std::mem::replace(&mut self.env, saved);
        let den = if a_angle {
            self.dens.get(&name).copied().unwrap_or(1).max(1)
        } else {
            1
        };
        let param = Param {
            name,
            angle: a_angle,
            den,
        };
        let steps = r.steps.map(|(n, _)| n).unwrap_or(if r.towards {
            DEFAULT_TOWARDS_STEPS
        } else {
            DEFAULT_STEPS
        });
        // The targets: evenly spaced, or approaching the end geometrically.
        let span = b.value - a.value;
        let targets: Vec<f64> = if r.towards {
            (0..steps)
                .map(|k| b.value - span * 2f64.powf(-(k as f64) / 2.0))
                .collect()
        } else {
            (0..=steps)
                .map(|k| a.value + span * f64::from(k) / f64::from(steps))
                .collect()
        };
        let mut samples = Vec::new();
        for t in targets {
            let at = if a_angle {
                let (c, s) = circle_point(t / f64::from(den));
                At::Angle(c, s)
            } else {
                match BigRational::from_float(t) {
                    Some(x) => At::Scalar(Q::from_big(x)),
                    None => continue,
                }
            };
            samples.push(at);
        }
        // The horizontal coordinate of a sample, from its exact value.
        let towards = r.towards;
        let den_f = f64::from(den);
        let x_of: Box<dyn Fn(&At) -> f64> = if a_angle {
            let (cb, sb) = end_cos_sin(b.pi.as_ref(), den, b.value / den_f);
            Box::new(move |at: &At| match at {
                At::Angle(c, s) => {
                    let (c, s) = (q_f64(c), q_f64(s));
                    if towards {
                        // The angle from the sample to the end, in the base, times d.
                        let d = (sb * c - cb * s).atan2(cb * c + sb * s) * den_f;
                        d.abs().to_degrees()
                    } else {
                        (s.atan2(c) * den_f).to_degrees()
                    }
                }
                At::Scalar(x) => q_f64(x),
            })
        } else {
            let end = b.rational.clone();
            let bv = b.value;
            Box::new(move |at: &At| match at {
                At::Scalar(x) => {
                    if towards {
                        match &end {
                            Some(e) => (e - x.to_big()).to_f64().unwrap_or(f64::NAN).abs(),
                            None => (bv - q_f64(x)).abs(),
                        }
                    } else {
                        q_f64(x)
                    }
                }
                At::Angle(..) => f64::NAN,
            })
        };
        Ok((env, param, samples, x_of))
    }

    // -----------------------------------------------------------------------------------------
    // interpolation(K0, K1[, "SEQ"][, POINT])

    fn interpolation_figure(&mut self, st: &Stmt, f: &FigureStmt) -> FResult<Figure> {
        let usage = f.kind.usage();
        let mut exprs: Vec<&Expr> = Vec::new();
        let mut seq: Option<(String, Span)> = None;
        for a in &f.args {
            match a {
                FigureArg::Expr(e) => exprs.push(e),
                FigureArg::Str(s, span) if seq.is_none() && exprs.len() == 2 => {
                    seq = Some((s.clone(), *span))
                }
                other => return Err(ferr(other.span(), format!("unexpected argument: {usage}"))),
            }
        }
        let (k0, k1, point) = match exprs.as_slice() {
            [k0, k1] => (*k0, *k1, None),
            [k0, k1, p] => (*k0, *k1, Some(*p)),
            _ => {
                return Err(ferr(
                    f.name.span,
                    format!(
                        "`interpolation` takes two keyframes, an optional Euler sequence and an optional point: {usage}"
                    ),
                ))
            }
        };
        // The sequence to lerp in: as given, or the keyframes' own.
        let own = |e: &Expr| match &e.kind {
            ExprKind::Call {
                func: Func::Euler | Func::EulerQuat,
                args,
            } => match args.first().map(|a| &a.kind) {
                Some(ExprKind::Str(s)) => Some(s.clone()),
                _ => None,
            },
            _ => None,
        };
        let seq_text = match (&seq, own(k0), own(k1)) {
            (Some((s, _)), _, _) => s.clone(),
            (None, Some(a), Some(b)) if a == b => a,
            (None, Some(_), Some(_)) => {
                return Err(ferr(
                    k1.span,
                    "the keyframes use different Euler sequences; give the one to lerp in, as in `figure interpolation(K0, K1, \"ZYX\")`",
                ))
            }
            _ => {
                return Err(ferr(
                    f.name.span,
                    format!("give the Euler sequence to lerp the angles in: {usage}"),
                ))
            }
        };
        let seq_span = seq.as_ref().map_or(f.name.span, |(_, s)| *s);
        let es = EulerSeq::parse(&seq_text).map_err(|m| ferr(seq_span, m.to_string()))?;
        let env = self.env.clone();
        let (q0, a0) = self.keyframe(&env, k0, es, &seq_text)?;
        let (q1, a1) = self.keyframe(&env, k1, es, &seq_text)?;
        let p = match point {
            Some(e) => match self.eval_at(&env, e, None)?.0 {
                Value::Vector(v) => with_ctx_f64(&v),
                other => {
                    return Err(ferr(
                        e.span,
                        format!(
                            "the point of `interpolation` is a vector, not {}",
                            describe(&other)
                        ),
                    ))
                }
            },
            None => Vec3::new(1.0, 0.0, 0.0),
        };
        let point_text = point.map_or("[1, 0, 0]".to_string(), |e| self.text(e.span));
        let n = INTERPOLATION_STEPS;
        let euler_q = |t: f64| -> Quat<f64> {
            let half: [Angle<f64>; 3] =
                std::array::from_fn(|i| Angle::of(((1.0 - t) * a0[i] + t * a1[i]) / 2.0));
            geom::euler_quat(es, &half)
        };
        let slerp_q = |t: f64| geom::slerp_shortest_f64(&q0, &q1, t);
        let ts: Vec<f64> = (0..=n).map(|k| k as f64 / n as f64).collect();
        let path = |q: &dyn Fn(f64) -> Quat<f64>| -> Vec<[f64; 3]> {
            ts.iter()
                .map(|t| q(*t).rotate_vector(&p).to_array())
                .collect()
        };
        let speed = |q: &dyn Fn(f64) -> Quat<f64>| -> Vec<(f64, Option<f64>)> {
            let h = 1e-5;
            ts.iter()
                .map(|t| {
                    let (lo, hi) = ((t - h).max(0.0), (t + h).min(1.0));
                    let w = rotation_angle(&q(lo), &q(hi)) / (hi - lo);
                    (*t, Some(w.to_degrees()))
                })
                .collect()
        };
        let (pe, ps) = (path(&euler_q), path(&slerp_q));
        let (se, ss) = (speed(&euler_q), speed(&slerp_q));
        let total = rotation_angle(&q0, &q1).to_degrees();
        let mid = rotation_angle(&euler_q(0.5), &slerp_q(0.5)).to_degrees();
        let range = |c: &[(f64, Option<f64>)]| {
            let v: Vec<f64> = c.iter().filter_map(|p| p.1).collect();
            (
                v.iter().cloned().fold(f64::INFINITY, f64::min),
                v.iter().cloned().fold(0.0, f64::max),
            )
        };
        let (elo, ehi) = range(&se);
        let radius = (p.norm2()).sqrt();
        let deg = |a: &[f64; 3]| {
            let v: Vec<String> = a
                .iter()
                .map(|x| format!("{}°", fmt_f64(x.to_degrees())))
                .collect();
            format!("({})", v.join(", "))
        };
        let caption = format!(
            "The keyframes {} and {}, interpolated over t ∈ [0, 1] by lerp of their {seq_text} Euler angles {} → {} and by slerp along the shorter arc. \
             Left: the path of the point {point_text}, with a dot at every {}th of the time. Right: the angular speed (degrees of rotation per unit of t). \
             Slerp turns at the constant rate {}°; the Euler-angle lerp between {}° and {}°, and at t = 1/2 its orientation is {}° away from slerp's. Computed in f64 from the keyframes' exact values.",
            self.text(k0.span),
            self.text(k1.span),
            deg(&a0),
            deg(&a1),
            n,
            fmt_f64(total),
            fmt_f64(elo),
            fmt_f64(ehi),
            fmt_f64(mid),
        );
        let ends = [pe.first().copied(), pe.last().copied()];
        let mut paths = vec![
            Path3 {
                label: format!("Euler-angle lerp ({seq_text})"),
                style: Style3::Dotted,
                points: pe,
            },
            Path3 {
                label: "slerp".to_string(),
                style: Style3::Dotted,
                points: ps,
            },
        ];
        for (label, end) in ["the point at the first keyframe", "at the second"]
            .iter()
            .zip(ends)
        {
            if let Some(e) = end {
                paths.push(Path3 {
                    label: label.to_string(),
                    style: Style3::Arrow,
                    points: vec![[0.0, 0.0, 0.0], e],
                });
            }
        }
        Ok(Figure {
            line: st.line,
            kind: f.kind.name().to_string(),
            source: self.figure_source(st, f),
            title: "Euler-angle lerp against slerp".to_string(),
            caption,
            panels: vec![
                Panel::Space(Space { radius, paths }),
                Panel::Plot(Plot {
                    x_label: "t".to_string(),
                    y_label: "angular speed (degrees per unit t)".to_string(),
                    x_log: false,
                    y_log: false,
                    y_floor: None,
                    curves: vec![
                        Curve {
                            label: format!("Euler-angle lerp ({seq_text})"),
                            points: se,
                        },
                        Curve {
                            label: "slerp".to_string(),
                            points: ss,
                        },
                    ],
                }),
            ],
        })
    }

    /// A keyframe: its unit quaternion (in `f64`) and its three Euler angles in `seq`, in
    /// radians: the arguments of an `euler(…)` or `euler_quat(…)` call in that sequence as
    /// written, otherwise the angles of the rotation in scipy's ranges.
    fn keyframe(
        &mut self,
        env: &Env,
        e: &Expr,
        seq: EulerSeq,
        seq_text: &str,
    ) -> FResult<(Quat<f64>, [f64; 3])> {
        let (v, dom) = self.eval_at(env, e, None)?;
        let pctx = dom.ctx.clone();
        // The keyframe's exact rotation matrix and its quaternion in f64.
        let (m, q): (Mat<Ex>, Quat<f64>) = with_ctx(&pctx, || match &v {
            Value::Quat(q) => {
                let n2 = q.norm2() - Ex::one();
                if n2.zero_status() != Some(true) {
                    return Err(ferr(
                        e.span,
                        "a keyframe quaternion must be a unit quaternion",
                    ));
                }
                Ok((geom::matrix(q), q.map(|x| x.to_f64())))
            }
            Value::Matrix(m) if m.shape() == (3, 3) => {
                let mf = m.map(|x| x.to_f64());
                let q =
                    geom::quat_from_matrix_robust(&mf).map_err(|g| ferr(e.span, g.to_string()))?;
                Ok((m.clone(), q))
            }
            other => Err(ferr(
                e.span,
                format!(
                    "a keyframe is a unit quaternion or a rotation matrix, not {}",
                    describe(other)
                ),
            )),
        })?;
        // The angles as written, when the keyframe is an Euler call in the sequence.
        if let ExprKind::Call {
            func: Func::Euler | Func::EulerQuat,
            args,
        } = &e.kind
        {
            if let [first, a, b, c] = args.as_slice() {
                if matches!(&first.kind, ExprKind::Str(s) if s == seq_text) {
                    let mut out = [0.0; 3];
                    for (slot, x) in out.iter_mut().zip([a, b, c]) {
                        *slot = match self.eval_exact(x)? {
                            Value::Angle(av) if av.terms.is_empty() => {
                                av.pi.to_f64().unwrap_or(f64::NAN) * PI
                            }
                            other => {
                                return Err(ferr(
                                    x.span,
                                    format!(
                                        "a keyframe's Euler angle is a number of degrees or radians, not {}",
                                        describe(&other)
                                    ),
                                ))
                            }
                        };
                    }
                    return Ok((q, out));
                }
            }
        }
        // Otherwise the angles of the exact rotation, so that gimbal lock is decided exactly.
        let angles = with_ctx(&pctx, || {
            geom::to_euler(seq, &m)
                .map(|a| a.map(|x| x.sin.to_f64().atan2(x.cos.to_f64())))
                .map_err(|e| matches!(e, EulerError::GimbalLock(_)))
        });
        match angles {
            Ok(a) => Ok((q, a)),
            Err(true) => Err(ferr(
                e.span,
                format!("the keyframe is at gimbal lock in {seq_text}: its Euler angles are not unique, so there is nothing to lerp; write it as `euler(\"{seq_text}\", a, b, c)` with the angles you mean"),
            )),
            Err(false) => Err(ferr(
                e.span,
                "the keyframe is not a rotation, so it has no Euler angles",
            )),
        }
    }

    // -----------------------------------------------------------------------------------------
    // rotation(q, v)

    fn rotation_figure(&mut self, st: &Stmt, f: &FigureStmt) -> FResult<Figure> {
        let usage = f.kind.usage();
        let (qe, ve) = match f.args.as_slice() {
            [FigureArg::Expr(q), FigureArg::Expr(v)] => (q, v),
            _ => {
                return Err(ferr(
                    f.name.span,
                    format!("`rotation` takes a quaternion and a vector: {usage}"),
                ))
            }
        };
        let env = self.env.clone();
        let (qv, qdom) = self.eval_at(&env, qe, None)?;
        let Value::Quat(q) = qv else {
            return Err(ferr(
                qe.span,
                format!(
                    "the first argument of `rotation` is a unit quaternion, not {}",
                    describe(&qv)
                ),
            ));
        };
        let (vv, vdom) = self.eval_at(&env, ve, None)?;
        let v = match vv {
            Value::Vector(v) => v,
            other => {
                return Err(ferr(
                    ve.span,
                    format!(
                        "the second argument of `rotation` is a vector, not {}",
                        describe(&other)
                    ),
                ))
            }
        };
        // Both exact values, moved into one context: the quaternion's.
        let qctx = qdom.ctx.clone();
        let vf = with_ctx(&vdom.ctx, || v.map(|x| x.to_f64()));
        let v = with_ctx(&vdom.ctx, || {
            let q3 = v.map(|x| x.as_rational());
            match (q3.x, q3.y, q3.z) {
                (Some(a), Some(b), Some(c)) => {
                    Some(Vec3::new(Ex::rational(a), Ex::rational(b), Ex::rational(c)))
                }
                _ => None,
            }
        });
        let (image_text, image_f, unit) = with_ctx(&qctx, || {
            let unit = (q.norm2() - Ex::one()).zero_status() == Some(true);
            match &v {
                Some(v) => {
                    let w = q.rotate_vector(v);
                    let text = format!("[{}, {}, {}]", w.x.display(), w.y.display(), w.z.display());
                    (Some(text), w.map(|x| x.to_f64()), unit)
                }
                None => {
                    let qf = q.map(|x| x.to_f64());
                    (None, qf.rotate_vector(&vf), unit)
                }
            }
        });
        if !unit {
            return Err(ferr(
                qe.span,
                "a rotation is drawn for a unit quaternion; this one's norm is not 1",
            ));
        }
        let qf: Quat<f64> = with_ctx(&qctx, || q.map(|x| x.to_f64()));
        let axis = qf.vector();
        let s = axis.norm2().sqrt();
        let angle = 2.0 * s.atan2(qf.w);
        let radius = vf.norm2().sqrt().max(1e-12);
        let mut paths = Vec::new();
        let has_axis = s > 0.0;
        if has_axis {
            let u = axis.scale(&(1.0 / s));
            let r = 1.25 * radius;
            paths.push(Path3 {
                label: "the axis".to_string(),
                style: Style3::Dashed,
                points: vec![u.scale(&-r).to_array(), u.scale(&r).to_array()],
            });
            let arc: Vec<[f64; 3]> = (0..=ARC_STEPS)
                .map(|k| {
                    let a = angle * k as f64 / ARC_STEPS as f64 / 2.0;
                    let qs = Quat::from_parts(u.scale(&a.sin()), a.cos());
                    qs.rotate_vector(&vf).to_array()
                })
                .collect();
            paths.push(Path3 {
                label: "the arc swept".to_string(),
                style: Style3::Line,
                points: arc,
            });
        }
        paths.push(Path3 {
            label: format!("v = {}", self.text(ve.span)),
            style: Style3::Arrow,
            points: vec![[0.0; 3], vf.to_array()],
        });
        paths.push(Path3 {
            label: "q v q*".to_string(),
            style: Style3::Arrow,
            points: vec![[0.0; 3], image_f.to_array()],
        });
        let exact = match image_text {
            Some(t) => format!(" Exactly, q v q* = {t}."),
            None => String::new(),
        };
        let about = if has_axis {
            let u = axis.scale(&(1.0 / s));
            format!(
                "a rotation by {}° about the axis ({}, {}, {})",
                fmt_f64(angle.to_degrees()),
                fmt_f64(u.x),
                fmt_f64(u.y),
                fmt_f64(u.z)
            )
        } else {
            "the identity rotation, which has no axis".to_string()
        };
        let caption = format!(
            "The vector v = {} and its image q v q* under q = {}: {about}, with the arc v sweeps, seen in an oblique projection with the coordinate axes and the sphere of radius |v|.{exact}",
            self.text(ve.span),
            self.text(qe.span),
        );
        Ok(Figure {
            line: st.line,
            kind: f.kind.name().to_string(),
            source: self.figure_source(st, f),
            title: "A vector rotated by a quaternion".to_string(),
            caption,
            panels: vec![Panel::Space(Space { radius, paths })],
        })
    }
}

/// The first exact failure inside a value, if any.
fn first_failure(v: &Value<Ex>) -> Option<String> {
    let mut out = None;
    let mut look = |x: &Ex| {
        if out.is_none() {
            out = x.err().map(|e| e.to_string());
        }
    };
    match v {
        Value::Scalar(x) => look(x),
        Value::Vector(a) => a.to_array().iter().for_each(&mut look),
        Value::Quat(q) => q.to_array().iter().for_each(&mut look),
        Value::Matrix(m) => m.entries().iter().for_each(&mut look),
        _ => {}
    }
    out
}

fn describe<T>(v: &Value<T>) -> String {
    kind_name(v)
}

fn paren(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" ({unit})")
    }
}

fn fmt_err(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else {
        format!("{x:.1e}")
    }
}

fn fmt_param(p: &Param, x: f64, towards: bool, end: &str) -> String {
    match (p.angle, towards) {
        (true, false) => format!("{}°", fmt_f64(x)),
        (true, true) => format!("{end} − {}°", fmt_f64(x)),
        (false, false) => fmt_f64(x),
        (false, true) => format!("{end} − {}", fmt_f64(x)),
    }
}

/// An exact number as written when it is short, else its `f64` value.
fn short_number(x: &Ex) -> String {
    let d = x.display();
    if d.chars().count() <= 24 {
        d
    } else {
        format!("about {}", fmt_f64(x.to_f64()))
    }
}

fn q_f64(q: &Q) -> f64 {
    crate::num::rational_to_f64(&q.to_big())
}

fn with_ctx_f64(v: &Vec3<Ex>) -> Vec3<f64> {
    v.map(|x| x.to_f64())
}

/// The cosine and sine of the base `pπ/d` of a range's end: exact at multiples of a quarter
/// turn, else `f64`.
fn end_cos_sin(pi: Option<&BigRational>, den: u32, radians: f64) -> (f64, f64) {
    if let Some(p) = pi {
        let quarters =
            p * BigRational::from_integer(2.into()) / BigRational::from_integer(den.into());
        if quarters.is_integer() {
            let k = quarters.to_integer() % 4i32;
            let k = k.to_i64().unwrap_or(0).rem_euclid(4);
            return match k {
                0 => (1.0, 0.0),
                1 => (0.0, 1.0),
                2 => (-1.0, 0.0),
                _ => (0.0, -1.0),
            };
        }
    }
    (radians.cos(), radians.sin())
}
