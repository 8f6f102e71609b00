//! The exact domain: values are normal forms in a context, angles go through their bases'
//! generators, and the order assumptions and ranges in force decide what the values alone do
//! not (the end of `slerp_shortest`, the branch of the robust extraction); the rank of a
//! matrix with the condition under which it holds.

use super::trig_of;
use crate::exact::coeff::Q;
use crate::exact::ctx::{scaled_angle_name, split_scaled_angle, Ctx, ExactError, PI_NAME};
use crate::exact::ex::Ex;
use crate::geom::{self, GeomError, Mat, Quat};
use crate::lang::eval::{AngleVal, DiffMode, DiffVar, Domain, DomainError, Value};
use crate::order::Facts;
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::Zero;
use std::collections::HashMap;
use std::rc::Rc;

/// Exact evaluation in a context.
pub struct ExactDomain {
    /// The context that generators live in.
    pub ctx: Rc<Ctx>,
    /// The base denominator of each angle: `cos(θ/d)` and `sin(θ/d)` are its generators.
    pub dens: HashMap<String, u32>,
    /// The order assumptions in force, as known non-negative values of `ctx`: they decide the
    /// end of `slerp_shortest` and the branch of the robust extraction on symbolic values.
    pub order: Option<Rc<Facts>>,
    /// The angle ranges in force, `lo ≤ θ ≤ hi` with the bounds as multiples of π: they fix
    /// the arc angle of `slerp` between ends with a symbolic relative angle.
    pub ranges: HashMap<String, (BigRational, BigRational)>,
    /// Which ends of the ranges in `ranges` are strict (`-180° < θ`), by angle: they decide
    /// the principal value of an inverse function at an end.
    pub range_open: HashMap<String, (bool, bool)>,
    /// The angles of the inverse functions of this evaluation that are known by their cosine
    /// and sine (`crate::exact::inverse`'s names), with that pair.
    pub derived: Vec<(String, (Ex, Ex))>,
}

impl ExactDomain {
    /// A domain over `ctx`.
    pub fn new(ctx: Rc<Ctx>, dens: HashMap<String, u32>) -> Self {
        ExactDomain {
            ctx,
            dens,
            order: None,
            ranges: HashMap::new(),
            range_open: HashMap::new(),
            derived: Vec::new(),
        }
    }

    /// Whether the order assumptions prove `x ≥ 0` (`x > 0` when `strict`).
    fn order_proves(&self, x: &Ex, strict: bool) -> bool {
        self.order.as_ref().is_some_and(|f| {
            !f.hyps.is_empty() && f.proves(&self.ctx, x, strict, crate::order::BRANCH_DEGREE)
        })
    }

    /// The end `slerp_shortest` interpolates to when the order assumptions decide the sign of
    /// `q0 · q1`: `q1` where `q0 · q1 ≥ 0`, `-q1` where `q0 · q1 < 0`.
    fn shortest_end_by_order(&self, q0: &Quat<Ex>, q1: &Quat<Ex>) -> Option<Quat<Ex>> {
        let dot = q0.dot(q1);
        if self.order_proves(&dot, false) {
            Some(q1.clone())
        } else if self.order_proves(&-dot, true) {
            Some(-q1.clone())
        } else {
            None
        }
    }

    /// Whether the order assumptions show that the robust extraction never takes branch `k`:
    /// another selector is provably larger, or provably at least as large and earlier in
    /// `W, X, Y, Z` (the order that breaks ties).
    fn branch_excluded(&self, branches: &[geom::Branch<Ex>], k: usize) -> bool {
        let Some(bk) = branches.get(k) else {
            return false;
        };
        branches.iter().enumerate().any(|(j, bj)| {
            j != k && {
                let d = bj.selector.clone() - bk.selector.clone();
                (j < k && self.order_proves(&d, false)) || self.order_proves(&d, true)
            }
        })
    }
}

impl Domain for ExactDomain {
    type S = Ex;

    fn diff_mode(&self) -> DiffMode {
        DiffMode::Exact
    }

    fn diff(&mut self, x: &Ex, var: &DiffVar) -> Result<Ex, DomainError> {
        let wrt = if var.angle {
            crate::exact::diff::Wrt::Angle(&var.name)
        } else {
            crate::exact::diff::Wrt::Symbol(&var.name)
        };
        let d = crate::exact::diff::derivative(x, wrt);
        match d.err() {
            Some(e) => Err(e.clone().into()),
            None => Ok(d),
        }
    }

    fn subst_var(&mut self, x: &Ex, var: &DiffVar, img: &Value<Ex>) -> Result<Ex, DomainError> {
        use crate::exact::ctx::GenKind;
        let as_poly = |e: &Ex| -> Result<crate::exact::poly::Poly, DomainError> {
            if let Some(m) = e.err() {
                return Err(m.clone().into());
            }
            let (Some(n), Some(d)) = (e.num(), e.den()) else {
                return Err(DomainError::Argument("no value".into()));
            };
            match d.as_constant().and_then(|c| c.inv()) {
                Some(ic) => Ok(n.scale(&ic)),
                None => Err(DomainError::Argument(format!(
                    "the value substituted for {} after differentiating is not a polynomial",
                    var.name
                ))),
            }
        };
        let mut images = HashMap::new();
        for (i, g) in self.ctx.gens().iter().enumerate() {
            let v = i as crate::exact::poly::Var;
            // The angle t·θ depends on t and on θ: its cosine and sine at t = r are those of
            // r θ, at θ = A those of t A.
            let scaled = match &g.kind {
                GenKind::Cos { angle, den } | GenKind::Sin { angle, den, .. } => {
                    split_scaled_angle(angle)
                        .filter(|(t, th)| {
                            (!var.angle && *t == var.name) || (var.angle && *th == var.name)
                        })
                        .map(|(t, th)| (t.to_string(), th.to_string(), *den))
                }
                _ => None,
            };
            if let Some((t, th, den)) = scaled {
                let inv = BigRational::new(1.into(), BigInt::from(den));
                let part = match img {
                    Value::Scalar(x) if !var.angle => match x.as_rational() {
                        Some(r) => {
                            let k = r.to_big() * &inv;
                            if th == PI_NAME {
                                AngleVal {
                                    terms: Default::default(),
                                    pi: k,
                                }
                            } else {
                                AngleVal {
                                    terms: [(th.clone(), k)].into_iter().collect(),
                                    pi: BigRational::zero(),
                                }
                            }
                        }
                        None => {
                            return Err(DomainError::Argument(format!(
                                "{} is replaced by {} after differentiating, but the angle {t} {th} needs a rational value of {t}",
                                var.name,
                                x.display()
                            )))
                        }
                    },
                    Value::Angle(a) if var.angle => {
                        let mut terms = std::collections::BTreeMap::new();
                        for (n, c) in &a.terms {
                            terms.insert(scaled_angle_name(&t, n), c * &inv);
                        }
                        if !a.pi.is_zero() {
                            terms.insert(scaled_angle_name(&t, PI_NAME), &a.pi * &inv);
                        }
                        AngleVal {
                            terms,
                            pi: BigRational::zero(),
                        }
                    }
                    _ => {
                        return Err(DomainError::Argument(format!(
                            "{} is replaced by a value of another kind; it cannot be substituted after differentiating",
                            var.name
                        )))
                    }
                };
                let (c, sn) = self.trig(&part)?;
                let image = if matches!(g.kind, GenKind::Cos { .. }) {
                    as_poly(&c)?
                } else {
                    as_poly(&sn)?
                };
                images.insert(v, image);
                continue;
            }
            let image = match (&g.kind, img) {
                (GenKind::Free, Value::Scalar(s)) if !var.angle && g.name == var.name => {
                    as_poly(s)?
                }
                (GenKind::Cos { angle, den }, Value::Angle(a)) if var.angle && *angle == var.name => {
                    let part = a.scale(&BigRational::new(1.into(), BigInt::from(*den)));
                    as_poly(&self.trig(&part)?.0)?
                }
                (GenKind::Sin { angle, den, .. }, Value::Angle(a))
                    if var.angle && *angle == var.name =>
                {
                    let part = a.scale(&BigRational::new(1.into(), BigInt::from(*den)));
                    as_poly(&self.trig(&part)?.1)?
                }
                (GenKind::AngleValue { angle }, Value::Angle(a)) if var.angle && *angle == var.name => {
                    as_poly(&self.angle_scalar(a)?)?
                }
                (GenKind::Free | GenKind::Cos { .. } | GenKind::Sin { .. } | GenKind::AngleValue { .. }, _)
                    if g.name == var.name
                        || matches!(&g.kind, GenKind::Cos { angle, .. } | GenKind::Sin { angle, .. } | GenKind::AngleValue { angle } if *angle == var.name) =>
                {
                    return Err(DomainError::Argument(format!(
                        "{} is replaced by a value of another kind; it cannot be substituted after differentiating",
                        var.name
                    )))
                }
                _ => continue,
            };
            images.insert(v, image);
        }
        let out = x.substitute(&|v| images.get(&v).cloned());
        match out.err() {
            Some(e) => Err(e.clone().into()),
            None => Ok(out),
        }
    }

    fn rank(&mut self, m: &Mat<Ex>) -> Result<Ex, DomainError> {
        use crate::exact::ex::ZeroDecision;
        let (rows, cols) = m.shape();
        let mut a: Vec<Vec<Ex>> = m.row_slices().map(<[Ex]>::to_vec).collect();
        let mut rank = 0usize;
        let mut conds: Vec<crate::exact::poly::Poly> = Vec::new();
        for col in 0..cols {
            let mut pivot = None;
            for (r, row) in a.iter().enumerate().skip(rank) {
                match row[col].zero_decision() {
                    Ok(ZeroDecision::Zero) => {}
                    Ok(ZeroDecision::NonZero) => {
                        pivot = Some(r);
                        break;
                    }
                    Ok(ZeroDecision::SignDependent { .. }) => {
                        return Err(DomainError::Argument(
                            "the rank depends on the sign of a square root".into(),
                        ))
                    }
                    Err(e) => return Err(e.into()),
                }
            }
            let Some(p) = pivot else { continue };
            a.swap(rank, p);
            let pv = a[rank][col].clone();
            if !pv.is_numeric() {
                if let Some(n) = pv.num() {
                    if !conds.contains(n) {
                        conds.push(n.clone());
                    }
                }
                for c in pv.conds() {
                    if !conds.contains(c) {
                        conds.push(c.clone());
                    }
                }
            }
            let prow = a[rank].clone();
            for row in a.iter_mut().take(rows).skip(rank + 1) {
                let f = row[col].clone().div(pv.clone());
                for (x, p) in row.iter_mut().zip(&prow).skip(col) {
                    *x = x.clone() - f.clone() * p.clone();
                }
            }
            rank += 1;
        }
        // The rank is `rank` exactly where some `rank`-minor is nonzero, that is where the sum
        // of the squares of the minors is; a single nonzero minor is the condition itself, and
        // a nonzero numeric minor means the rank holds everywhere. Large matrices keep the
        // pivots as the (sufficient) condition.
        let mc = minor_condition(m, rank);
        if let Some(minor_cond) = mc {
            conds = minor_cond;
        }
        for x in m.entries() {
            for c in x.conds() {
                if !conds.contains(c) {
                    conds.push(c.clone());
                }
            }
        }
        let r = Ex::poly(&self.ctx, crate::exact::poly::Poly::int(rank as i64));
        Ok(r.with_conds(&conds))
    }

    fn component(
        &mut self,
        name: &str,
        group: &dyn Fn() -> Vec<String>,
    ) -> Result<Ex, DomainError> {
        // A component is created with its whole group, so one that exists has its group.
        if let Some(v) = self.ctx.lookup(name) {
            return Ok(Ex::gen(&self.ctx, v));
        }
        for g in &group() {
            self.ctx.free(g)?;
        }
        let v = self.ctx.free(name)?;
        Ok(Ex::gen(&self.ctx, v))
    }

    fn trig(&mut self, a: &AngleVal) -> Result<(Ex, Ex), DomainError> {
        let ctx = self.ctx.clone();
        let (a, extra) = super::inverse::split(a);
        let mut z = trig_of(&a, &self.dens, &ctx, &mut |name, d| {
            let (cv, sv) = ctx.angle_base(name, d)?;
            Ok((Ex::gen(&ctx, cv), Ex::gen(&ctx, sv)))
        })?;
        for (name, k) in extra {
            let pair = match self.derived.iter().find(|(n, _)| *n == name) {
                Some((_, p)) => p.clone(),
                None => match super::inverse::expansion(&name) {
                    Some(b) => self.trig(&b)?,
                    None => {
                        return Err(DomainError::Angle(
                            "the cosine and sine of this inverse trigonometric function are known only where it is evaluated (write it out in the statement)".into(),
                        ))
                    }
                },
            };
            z = super::inverse::times_power(z, pair, &k)?;
        }
        Ok(z)
    }

    fn inverse_angle(
        &mut self,
        cos: &Ex,
        sin: &Ex,
        f: crate::lang::eval::Inverse,
    ) -> Result<AngleVal, DomainError> {
        self.inverse_exact(cos, sin, f)
    }

    fn angle_scalar(&mut self, a: &AngleVal) -> Result<Ex, DomainError> {
        let a = &super::inverse::fold_exact(a);
        if a.terms.keys().any(|k| {
            crate::exact::inverse::parse_name(k) == Some(crate::exact::inverse::Named::Symbolic)
        }) {
            return Err(DomainError::Angle(super::inverse::NOT_A_NUMBER.into()));
        }
        // In radians: each angle θ is a real number independent of its cosine and sine, π is
        // the π generator (transcendental, so an indeterminate for zero tests), and the angle
        // `t·θ` is the product of the two.
        let mut acc = Ex::zero();
        if !a.pi.is_zero() {
            let v = self.ctx.angle_value(PI_NAME)?;
            acc = acc + Ex::rational(Q::from_big(a.pi.clone())) * Ex::gen(&self.ctx, v);
        }
        for (name, c) in &a.terms {
            let x = match split_scaled_angle(name) {
                Some((t, theta)) => {
                    let tv = self.ctx.free(t)?;
                    let av = self.ctx.angle_value(theta)?;
                    Ex::gen(&self.ctx, tv) * Ex::gen(&self.ctx, av)
                }
                None => Ex::gen(&self.ctx, self.ctx.angle_value(name)?),
            };
            acc = acc + Ex::rational(Q::from_big(c.clone())) * x;
        }
        Ok(acc)
    }

    fn failure(&self, x: &Ex) -> Option<ExactError> {
        x.err().cloned()
    }

    fn slerp(
        &mut self,
        q0: &Quat<Ex>,
        q1: &Quat<Ex>,
        t: &Ex,
        shortest: bool,
    ) -> Result<Quat<Ex>, DomainError> {
        use crate::exact::ex::ZeroDecision;
        let fname = if shortest { "slerp_shortest" } else { "slerp" };
        // Between symbolic ends the order assumptions may decide the sign of q0 · q1, and so
        // the end: slerp_shortest is then slerp to that end.
        if shortest && q0.dot(q1).compare(&Ex::zero()).is_none() {
            if let Some(end) = self.shortest_end_by_order(q0, q1) {
                return self.slerp(q0, &end, t, false);
            }
            if let Some(end) = self.shortest_end_by_range(q0, q1) {
                return self.slerp(q0, &end, t, false);
            }
        }
        for (name, q) in [("first", q0), ("second", q1)] {
            let n2 = q.norm2();
            if let Some(e) = n2.err() {
                return Err(e.clone().into());
            }
            if !matches!(
                (n2.clone() - Ex::one()).zero_decision(),
                Ok(ZeroDecision::Zero)
            ) {
                return Err(DomainError::Argument(format!(
                    "{fname} interpolates unit quaternions, but the {name} end has |q|² = {}",
                    n2.display()
                )));
            }
        }
        if !t.is_numeric() {
            let end = if shortest {
                match q0.dot(q1).compare(&Ex::zero()) {
                    Some(std::cmp::Ordering::Less) => -q1.clone(),
                    Some(_) => q1.clone(),
                    None => {
                        return Err(DomainError::Argument(format!(
                            "the sign of q0 · q1 = {} is not decided, so slerp_shortest cannot choose between q1 and -q1 (state it as an order assumption, `assume q0 · q1 ≥ 0` or `< 0`, or as ranges of the angles, or use slerp for the arc from q0 to q1 itself)",
                            q0.dot(q1).display()
                        )))
                    }
                }
            } else {
                q1.clone()
            };
            return self.slerp_at_symbol(q0, &end, t, fname);
        }
        let interior = !matches!(t.zero_status(), Some(true))
            && !matches!((t.clone() - Ex::one()).zero_status(), Some(true));
        if shortest {
            if q0.dot(q1).compare(&Ex::zero()).is_none() {
                return Err(DomainError::Argument(format!(
                    "the sign of q0 · q1 = {} is not decided, so slerp_shortest cannot choose between q1 and -q1 (state it as an order assumption, `assume q0 · q1 ≥ 0` or `< 0`, or as ranges of the angles, or use slerp for the arc from q0 to q1 itself)",
                    q0.dot(q1).display()
                )));
            }
        } else if interior {
            // Antipodal ends have no arc between them. Where q0 + q1 vanishes only on part of
            // the assumption set, the division by |q0 + q1| in the halving records the side
            // condition |q0 + q1| ≠ 0 instead.
            match (q0 + q1).norm2().zero_decision() {
                Ok(ZeroDecision::Zero) => return Err(GeomError::SlerpAntipodal.into()),
                Ok(ZeroDecision::SignDependent { .. }) => {
                    return Err(DomainError::Argument(
                        "slerp is not defined between antipodal ends q1 = -q0, and these ends are antipodal for some choices of the unknown signs ±".into(),
                    ))
                }
                Ok(ZeroDecision::NonZero) => {}
                Err(e) => return Err(e.into()),
            }
        }
        // At a t of more than one halving (1/4, 3/8), repeated halving takes square roots:
        // of symbolic values whose signs only the ranges know, or of numbers that need a
        // larger field than the statement's (the halves of 15° beside 20°). Where the arc's
        // angle is an angle of the statement, t times that angle gives the value with no
        // square root at all, so that is tried first.
        let several_halvings = t
            .as_rational()
            .is_some_and(|r| r.denom() > num_bigint::BigInt::from(2));
        // An attempt that fails for want of a larger field passes the request on to what the
        // halving gives (`ExactError::NeedsField`), so the statement is checked again in it.
        let mut asked = None;
        if interior && several_halvings {
            let end =
                if shortest && q0.dot(q1).compare(&Ex::zero()) == Some(std::cmp::Ordering::Less) {
                    -q1.clone()
                } else {
                    q1.clone()
                };
            match self.slerp_exact_angle(q0, &end, t, fname) {
                Ok(v) => return Ok(v),
                Err(e) => asked = e.needed_field(),
            }
        }
        let r = if shortest {
            geom::slerp_shortest(q0, q1, t)
        } else {
            geom::slerp(q0, q1, t)
        };
        let out = match r {
            // Not a dyadic t: between numeric ends whose relative angle is an exact angle, the
            // arc is turned by t times that angle.
            Err(GeomError::SlerpParameter { .. }) if interior => {
                let end = if shortest
                    && q0.dot(q1).compare(&Ex::zero()) == Some(std::cmp::Ordering::Less)
                {
                    -q1.clone()
                } else {
                    q1.clone()
                };
                self.slerp_exact_angle(q0, &end, t, fname)
            }
            r => r.map_err(DomainError::Geom),
        };
        let Some(n) = asked else {
            return out;
        };
        let ctx = self.ctx.clone();
        match out {
            Ok(q) => Ok(q.map(|x| x.clone().map_error(|e| ctx.needing_field(e, n)))),
            Err(DomainError::Exact(e)) => Err(DomainError::Exact(ctx.needing_field(e, n))),
            Err(e) => Err(e),
        }
    }

    fn robust(&mut self, m: &Mat<Ex>) -> Result<Value<Ex>, GeomError> {
        match geom::quat_from_matrix_robust(m) {
            Ok(q) => Ok(Value::Quat(q)),
            Err(GeomError::BranchUndecided) => {
                let branches = geom::robust_branches(m)?;
                // A branch whose selector 4 q_c² is identically zero is never the largest (the
                // four selectors add up to 4), so it is not part of the case split; nor is one
                // that the order assumptions show is never taken.
                let live = |b: &geom::Branch<Ex>| {
                    !matches!(
                        b.selector.zero_decision(),
                        Ok(crate::exact::ex::ZeroDecision::Zero)
                    )
                };
                let mut left: Vec<geom::Branch<Ex>> = branches.into_iter().filter(live).collect();
                let taken: Vec<bool> = (0..left.len())
                    .map(|k| !self.branch_excluded(&left, k))
                    .collect();
                // Assumptions that exclude every branch contradict each other; that is
                // reported where it is detected, and the case split stays.
                if taken.iter().any(|t| *t) {
                    left = left
                        .into_iter()
                        .zip(taken)
                        .filter(|(_, t)| *t)
                        .map(|(b, _)| b)
                        .collect();
                }
                if left.len() == 1 {
                    if let Some(b) = left.pop() {
                        return Ok(Value::Quat(b.q));
                    }
                }
                Ok(Value::Branches(
                    left.into_iter()
                        .map(|b| {
                            (
                                format!(
                                    "the branch where q_{}² is largest",
                                    format!("{:?}", b.largest).to_lowercase()
                                ),
                                Value::Quat(b.q),
                            )
                        })
                        .collect(),
                ))
            }
            Err(e) => Err(e),
        }
    }
}

/// The index sets of size `k` of `0..n`, in order.
fn subsets(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    fn go(start: usize, n: usize, k: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == k {
            out.push(cur.clone());
            return;
        }
        for i in start..n {
            cur.push(i);
            go(i + 1, n, k, cur, out);
            cur.pop();
        }
    }
    go(0, n, k, &mut cur, &mut out);
    out
}

/// The determinant of the submatrix of `m` on `rows` × `cols` (0-based), by [`Mat::det`].
fn minor(m: &Mat<Ex>, rows: &[usize], cols: &[usize]) -> Option<Ex> {
    let sub: Vec<Vec<Ex>> = rows
        .iter()
        .map(|&r| {
            cols.iter()
                .map(|&c| m.get(r + 1, c + 1).cloned().unwrap_or_else(Ex::zero))
                .collect()
        })
        .collect();
    Mat::from_rows(sub).and_then(|s| s.det()).ok()
}

/// The exact condition under which a matrix of generic rank `rank` has that rank (`None` when
/// there are too many minors to list, or a minor cannot be computed).
fn minor_condition(m: &Mat<Ex>, rank: usize) -> Option<Vec<crate::exact::poly::Poly>> {
    use crate::exact::ex::ZeroDecision;
    if rank == 0 {
        return Some(Vec::new());
    }
    let (rows, cols) = m.shape();
    let rs = subsets(rows, rank);
    let cs = subsets(cols, rank);
    if rank > 4 || rs.len() * cs.len() > 400 {
        return None;
    }
    let mut nonzero = Vec::new();
    for r in &rs {
        for c in &cs {
            let d = minor(m, r, c)?;
            match d.zero_decision() {
                Ok(ZeroDecision::Zero) => {}
                Ok(ZeroDecision::NonZero) => {
                    if d.is_numeric() {
                        return Some(Vec::new());
                    }
                    nonzero.push(d);
                }
                _ => return None,
            }
        }
    }
    let cond = match nonzero.len() {
        0 => return None,
        1 => nonzero.pop()?,
        _ => nonzero
            .iter()
            .fold(Ex::zero(), |acc, d| acc + d.clone() * d.clone()),
    };
    if cond.is_numeric() {
        return Some(Vec::new());
    }
    Some(cond.num().cloned().into_iter().collect())
}
