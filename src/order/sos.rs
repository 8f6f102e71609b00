//! Positivstellensatz certificates: `f = σ0 + Σ σ_i g_i + Σ σ_ij g_i g_j` modulo the relations
//! of a [`Ctx`] (unit constraints, circles, radicals), with every `σ` a sum of squares and every
//! `g` a known non-negative value (an order assumption, a radical). Cheap certificates are tried
//! first (the normal form is visibly a sum of squares); then Gram matrices over monomial bases
//! of increasing degree, found in floating point by [`super::sdp`], rounded to rationals on
//! the exact affine space of Gram matrices, decided positive semidefinite by an exact
//! `L D Lᵀ`, and the resulting identity checked by the exact engine.

use super::linalg::{self, Affine};
use super::sdp::{self, Family};
use crate::exact::coeff::Q;
use crate::exact::ctx::{Ctx, ExactError, GenKind, XResult};
use crate::exact::poly::{Poly, Var};
use nalgebra::DMatrix;
use std::cell::Cell;
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// The work a search may do, in floating-point and exact operations (an estimate of the
/// multiplications and additions of each step: the Gram system, the barrier method's Newton
/// steps, the exact eliminations and `L D Lᵀ`). A search that has spent it ends undecided:
/// the budget makes its running time bounded and its outcome deterministic.
#[derive(Debug)]
pub struct Budget {
    left: Cell<u64>,
    exhausted: Cell<bool>,
}

/// The budget of one search made through [`certify`] (a branch of the evaluator, a sign).
const SEARCH_WORK: u64 = 400_000_000;

impl Budget {
    /// A budget of `units` operations.
    pub fn new(units: u64) -> Budget {
        Budget {
            left: Cell::new(units),
            exhausted: Cell::new(false),
        }
    }

    /// Spends `n` operations; false (and exhausted from then on) when they are not left.
    pub fn charge(&self, n: u64) -> bool {
        if self.exhausted.get() {
            return false;
        }
        match self.left.get().checked_sub(n) {
            Some(l) => {
                self.left.set(l);
                true
            }
            None => {
                self.left.set(0);
                self.exhausted.set(true);
                false
            }
        }
    }

    /// Whether the budget ran out.
    pub fn exhausted(&self) -> bool {
        self.exhausted.get()
    }
}

/// How a search is made: with Gram matrices or only the cheap certificates, within a budget.
#[derive(Clone, Copy, Debug)]
pub struct Opts<'a> {
    /// Whether Gram matrices are tried (otherwise only the cheap certificates and products of
    /// known non-negative factors).
    pub gram: bool,
    /// The work the search may do.
    pub budget: &'a Budget,
}

/// A known non-negative (or positive, when `strict`) value.
#[derive(Clone, Debug)]
pub struct Hyp {
    /// The value.
    pub poly: Poly,
    /// Whether it is known to be positive.
    pub strict: bool,
    /// How it is shown in a certificate (`x - 1`, `cos(θ/2)`).
    pub label: String,
}

/// One part of a certificate: `mult · Σ c_k p_k²`.
#[derive(Clone, Debug)]
pub struct Part {
    /// The non-negative multiplier (1 for the plain sum of squares).
    pub mult: Poly,
    /// How the multiplier is shown (empty for 1).
    pub label: String,
    /// The weighted squares `c_k p_k²`, `c_k > 0`.
    pub squares: Vec<(Q, Poly)>,
    /// The hypotheses the multiplier is a product of (indices into the search's `hyps`).
    pub uses: Vec<usize>,
}

/// An exact certificate of `f ≥ 0` (or `f > 0`).
#[derive(Clone, Debug)]
pub struct Certificate {
    /// The parts; their sum is `f` in normal form.
    pub parts: Vec<Part>,
    /// Whether the certificate proves `f > 0`.
    pub strict: bool,
    /// The half degree of the monomial bases (0 for a cheap certificate).
    pub degree: u32,
}

impl Certificate {
    /// The indices of the hypotheses the certificate uses, in order.
    pub fn uses(&self) -> Vec<usize> {
        let mut out: Vec<usize> = self.parts.iter().flat_map(|p| p.uses.clone()).collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The certificate as text: `Σ` of its parts.
    pub fn describe(&self, ctx: &Ctx) -> String {
        let mut out = Vec::new();
        for p in &self.parts {
            let sq: Vec<String> = p
                .squares
                .iter()
                .map(|(c, q)| {
                    let body = match q.as_constant() {
                        Some(k) if k.is_one() => String::new(),
                        _ => format!("({})²", ctx.display(q)),
                    };
                    match (c.is_one(), body.is_empty()) {
                        (true, true) => "1".to_string(),
                        (true, false) => body,
                        (false, true) => c.to_string(),
                        (false, false) => format!("{c} {body}"),
                    }
                })
                .collect();
            let s = sq.join(" + ");
            if p.label.is_empty() {
                out.push(s);
            } else if sq.len() == 1 {
                out.push(format!("{s} · ({})", p.label));
            } else {
                out.push(format!("({s}) · ({})", p.label));
            }
        }
        if out.is_empty() {
            "0".into()
        } else {
            out.join(" + ")
        }
    }
}

/// The result of a certificate search.
#[derive(Clone, Debug)]
pub enum Search {
    /// A certificate whose identity the exact engine checked.
    Proved(Certificate),
    /// None found; the largest half degree tried.
    Undecided {
        /// The largest half degree of the monomial bases tried.
        degree: u32,
    },
}

/// The most Gram entries of one search level.
const MAX_ENTRIES: usize = 2500;
/// The largest Gram block.
const MAX_BLOCK: usize = 70;

fn q_to_f64(q: &Q) -> f64 {
    match q {
        Q::Small(n, d) => *n as f64 / *d as f64,
        Q::Big(r) => crate::exact::rational_to_f64(r),
    }
}

/// The best rational approximation of `x` with denominator at most `max_den`.
fn approx(x: f64, max_den: i64) -> Option<Q> {
    if !x.is_finite() || x.abs() > 1e12 {
        return None;
    }
    let neg = x < 0.0;
    let mut v = x.abs();
    let (mut p0, mut q0, mut p1, mut q1) = (0i128, 1i128, 1i128, 0i128);
    for _ in 0..64 {
        let a = v.floor();
        let ai = a as i128;
        let p2 = ai * p1 + p0;
        let q2 = ai * q1 + q0;
        if q2 > max_den as i128 || p2.abs() > i64::MAX as i128 / 4 {
            break;
        }
        p0 = p1;
        q0 = q1;
        p1 = p2;
        q1 = q2;
        let frac = v - a;
        if frac < 1e-15 {
            break;
        }
        v = 1.0 / frac;
    }
    if q1 == 0 {
        return None;
    }
    let n = if neg { -p1 } else { p1 };
    Some(Q::ratio(i64::try_from(n).ok()?, i64::try_from(q1).ok()?))
}

type Mono = Vec<(Var, u32)>;

fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    let mut m: BTreeMap<Var, u32> = a.iter().cloned().collect();
    for (v, e) in b {
        *m.entry(*v).or_insert(0) += e;
    }
    m.into_iter().collect()
}

/// Monomials of degree at most `d` in `vars`, exponents at most 1 in `capped` (generators
/// whose square the relations reduce).
fn basis(vars: &[Var], capped: &BTreeSet<Var>, d: u32) -> Vec<Mono> {
    let mut out = vec![Vec::new()];
    fn rec(
        vars: &[Var],
        capped: &BTreeSet<Var>,
        i: usize,
        left: u32,
        cur: &mut Mono,
        out: &mut Vec<Mono>,
    ) {
        if i == vars.len() || left == 0 {
            return;
        }
        let v = vars[i];
        let max = if capped.contains(&v) { 1 } else { left };
        for e in 1..=max.min(left) {
            cur.push((v, e));
            out.push(cur.clone());
            rec(vars, capped, i + 1, left - e, cur, out);
            cur.pop();
        }
        rec(vars, capped, i + 1, left, cur, out);
    }
    rec(vars, capped, 0, d, &mut Vec::new(), &mut out);
    out.sort_by_key(|m| m.iter().map(|(_, e)| e).sum::<u32>());
    out
}

fn key(p: &Poly, i: usize) -> Option<Vec<u64>> {
    p.term(i).map(|t| {
        let mut w = t.words().to_vec();
        while w.last() == Some(&0) {
            w.pop();
        }
        w
    })
}

/// A `Part` from `mult` and `squares`.
fn part(mult: Poly, label: &str, squares: Vec<(Q, Poly)>, uses: Vec<usize>) -> Part {
    Part {
        mult,
        label: label.to_string(),
        squares,
        uses,
    }
}

/// The cheap certificate: every term `c · m` of the normal form has `c > 0` and `m` a square
/// times non-negative generators (radicals, single variables known non-negative).
fn cheap(ctx: &Ctx, f: &Poly, nonneg_vars: &BTreeMap<Var, NonnegVar>) -> Option<Certificate> {
    let mut groups: BTreeMap<Mono, Vec<(Q, Poly)>> = BTreeMap::new();
    let mut strict = false;
    for t in f.terms() {
        if t.coeff.signum() <= 0 {
            return None;
        }
        let mut odd = Vec::new();
        let mut half = Vec::new();
        for (v, e) in t.vars() {
            if e % 2 == 1 {
                nonneg_vars.get(&v)?;
                odd.push((v, 1));
            }
            if e / 2 > 0 {
                half.push((v, e / 2));
            }
        }
        if t.is_constant() {
            strict = true;
        }
        let p = Poly::monomial(Q::ONE, &half).ok()?;
        groups.entry(odd).or_default().push((t.coeff.clone(), p));
    }
    let mut parts = Vec::new();
    for (odd, squares) in groups {
        let mult = Poly::monomial(Q::ONE, &odd).ok()?;
        let label: Vec<String> = odd
            .iter()
            .filter_map(|(v, _)| nonneg_vars.get(v).map(|(l, _, _)| l.clone()))
            .collect();
        let uses: Vec<usize> = odd
            .iter()
            .filter_map(|(v, _)| nonneg_vars.get(v).and_then(|(_, _, i)| *i))
            .collect();
        parts.push(part(mult, &label.join(") · ("), squares, uses));
    }
    let _ = ctx;
    Some(Certificate {
        parts,
        strict,
        degree: 0,
    })
}

/// Whether `2 m` can lie in the Newton polytope of `f`: for every weight `w` among the total
/// degree, each variable and each pair of variables, `min_w(f) ≤ 2 w(m) ≤ max_w(f)`.
fn in_half_newton(f: &Poly, vars: &[Var], m: &Mono) -> bool {
    let exps: Vec<Vec<u32>> = f
        .terms()
        .map(|t| vars.iter().map(|v| t.exp(*v)).collect())
        .collect();
    let me: Vec<u32> = vars
        .iter()
        .map(|v| m.iter().find(|(w, _)| w == v).map_or(0, |(_, e)| *e))
        .collect();
    let check = |w: &dyn Fn(&[u32]) -> u32| {
        let vals = exps.iter().map(|e| w(e));
        let (lo, hi) = vals.fold((u32::MAX, 0), |(lo, hi), x| (lo.min(x), hi.max(x)));
        let x = 2 * w(&me);
        lo <= x && x <= hi
    };
    if exps.is_empty() {
        return false;
    }
    if !check(&|e: &[u32]| e.iter().sum()) {
        return false;
    }
    for i in 0..vars.len() {
        if !check(&|e: &[u32]| e[i]) {
            return false;
        }
        for j in i + 1..vars.len() {
            if !check(&|e: &[u32]| e[i] + e[j]) {
                return false;
            }
        }
    }
    true
}

/// Checks `Σ parts = f` in normal form.
fn identity_holds(ctx: &Ctx, f: &Poly, parts: &[Part]) -> XResult<bool> {
    let mut total = Poly::zero();
    for p in parts {
        let mut s = Poly::zero();
        for (c, q) in &p.squares {
            let sq = ctx.mul(q, q)?;
            s = s.try_add(&sq.scale(c))?;
        }
        total = total.try_add(&ctx.mul(&p.mult, &s)?)?;
    }
    Ok(ctx.reduce(&total)? == ctx.reduce(f)?)
}

/// A variable known non-negative: its label, whether it is positive, and the hypothesis it
/// is (`None` for a radical).
type NonnegVar = (String, bool, Option<usize>);

struct Block {
    mult: Poly,
    label: String,
    strict: bool,
    basis: Vec<Mono>,
    uses: Vec<usize>,
}

/// Searches for a certificate of `f ≥ 0` (`f > 0` when `strict`) from the non-negative
/// values `hyps`, modulo the relations of `ctx`, with monomial bases of half degree up to
/// `max_degree`.
pub fn certify(
    ctx: &Ctx,
    f: &Poly,
    hyps: &[Hyp],
    strict: bool,
    max_degree: u32,
) -> XResult<Search> {
    let budget = Budget::new(SEARCH_WORK);
    let opts = Opts {
        gram: true,
        budget: &budget,
    };
    certify_with(ctx, f, hyps, strict, max_degree, opts)
}

/// [`certify`] with the options `opts`: the Gram search only when `opts.gram`, and within
/// `opts.budget` (a search that spends it ends undecided, and the budget says so). The
/// certificate's parts name the hypotheses they use by their index in `hyps`.
pub fn certify_with(
    ctx: &Ctx,
    f: &Poly,
    hyps: &[Hyp],
    strict: bool,
    max_degree: u32,
    opts: Opts<'_>,
) -> XResult<Search> {
    let n = hyps.len();
    let mut s = certify_at(ctx, f, hyps, strict, max_degree, 0, opts)?;
    // Radicals known non-negative are appended after the hypotheses: only these are named.
    if let Search::Proved(c) = &mut s {
        for p in &mut c.parts {
            p.uses.retain(|&i| i < n);
        }
    }
    Ok(s)
}

fn certify_at(
    ctx: &Ctx,
    f: &Poly,
    hyps: &[Hyp],
    strict: bool,
    max_degree: u32,
    depth: u32,
    opts: Opts<'_>,
) -> XResult<Search> {
    let f = ctx.reduce(f)?;
    let mut hyps: Vec<Hyp> = hyps
        .iter()
        .map(|h| {
            Ok(Hyp {
                poly: ctx.reduce(&h.poly)?,
                strict: h.strict,
                label: h.label.clone(),
            })
        })
        .collect::<XResult<_>>()?;
    // The variables: those of f and the hypotheses, closed under the relations.
    let mut vars: BTreeSet<Var> = f.vars().into_iter().collect();
    for h in &hyps {
        vars.extend(h.poly.vars());
    }
    // Generators tied to these by a relation (the last component of a unit vector, the sine
    // of a cosine) take part too.
    let all = ctx.gens();
    loop {
        let mut grew = false;
        for (i, g) in all.iter().enumerate() {
            let v = i as Var;
            let mut linked: Vec<Var> = g.rel.as_ref().map(|r| r.vars()).unwrap_or_default();
            match &g.kind {
                GenKind::Unit { others } => linked.extend(others.iter().cloned()),
                GenKind::Sin { cos, .. } => linked.push(*cos),
                _ => {}
            }
            if linked.is_empty() {
                continue;
            }
            let touches = vars.contains(&v) || linked.iter().any(|w| vars.contains(w));
            if touches {
                for w in linked.into_iter().chain([v]) {
                    grew |= vars.insert(w);
                }
            }
        }
        if !grew {
            break;
        }
    }
    let mut capped = BTreeSet::new();
    let mut nonneg_vars: BTreeMap<Var, NonnegVar> = BTreeMap::new();
    for &v in &vars {
        if let Some(g) = ctx.gen(v) {
            if g.rel.is_some() {
                capped.insert(v);
            }
            if matches!(g.kind, GenKind::NumRadical | GenKind::SymRadical) {
                nonneg_vars.insert(v, (g.name.clone(), false, None));
                let p = Poly::var(v);
                if !hyps.iter().any(|h| h.poly == p) {
                    hyps.push(Hyp {
                        poly: p,
                        strict: false,
                        label: g.name.clone(),
                    });
                }
            }
        }
    }
    for (i, h) in hyps.iter().enumerate() {
        if let Some(t) = h.poly.term(0) {
            if h.poly.len() == 1 && t.coeff.is_one() {
                if let [(v, 1)] = t.vars().as_slice() {
                    nonneg_vars
                        .entry(*v)
                        .or_insert_with(|| (h.label.clone(), h.strict, Some(i)));
                }
            }
        }
    }
    // Cheap certificates first.
    if let Some(c) = f.as_constant() {
        if c.signum() > 0 || (c.is_zero() && !strict) {
            let parts = if c.is_zero() {
                Vec::new()
            } else {
                vec![part(
                    Poly::one(),
                    "",
                    vec![(c.clone(), Poly::one())],
                    Vec::new(),
                )]
            };
            return Ok(Search::Proved(Certificate {
                parts,
                strict: c.signum() > 0,
                degree: 0,
            }));
        }
    }
    if let Some(c) = cheap(ctx, &f, &nonneg_vars) {
        if (!strict || c.strict) && identity_holds(ctx, &f, &c.parts)? {
            return Ok(Search::Proved(c));
        }
    }
    // A product of known non-negative factors: `f = g · h` with `g` an assumption (or a
    // product of two) and a certificate of `h ≥ 0`.
    if depth < 2 {
        let mut factors: Vec<(Poly, String, bool, Vec<usize>)> = Vec::new();
        for (i, h) in hyps.iter().enumerate() {
            if h.poly.as_constant().is_none() {
                factors.push((h.poly.clone(), h.label.clone(), h.strict, vec![i]));
            }
            for (j, k) in hyps.iter().enumerate().skip(i + 1) {
                if h.poly.as_constant().is_none() && k.poly.as_constant().is_none() {
                    factors.push((
                        ctx.mul(&h.poly, &k.poly)?,
                        format!("{}) · ({}", h.label, k.label),
                        h.strict && k.strict,
                        vec![i, j],
                    ));
                }
            }
        }
        for (g, label, gs, guses) in factors {
            if strict && !gs {
                continue;
            }
            if !opts.budget.charge((f.len() * g.len()) as u64 + 1) {
                break;
            }
            let Some(h) = f.try_div_exact(&g)? else {
                continue;
            };
            if let Search::Proved(c) =
                certify_at(ctx, &h, &hyps, strict, max_degree, depth + 1, opts)?
            {
                let mut parts = Vec::new();
                for p in c.parts {
                    let mult = ctx.mul(&p.mult, &g)?;
                    let label = if p.label.is_empty() {
                        label.clone()
                    } else {
                        format!("{}) · ({label}", p.label)
                    };
                    let mut uses = p.uses.clone();
                    uses.extend(guses.iter().cloned());
                    parts.push(Part {
                        mult,
                        label,
                        squares: p.squares,
                        uses,
                    });
                }
                if identity_holds(ctx, &f, &parts)? {
                    return Ok(Search::Proved(Certificate {
                        parts,
                        strict: c.strict && gs,
                        degree: c.degree,
                    }));
                }
            }
        }
    }
    if !opts.gram || opts.budget.exhausted() {
        return Ok(Search::Undecided { degree: 0 });
    }
    let vars: Vec<Var> = vars.into_iter().collect();
    // Multipliers: 1, each hypothesis, and products of two.
    let mut mults: Vec<(Poly, String, bool, Vec<usize>)> =
        vec![(Poly::one(), String::new(), true, Vec::new())];
    for (i, h) in hyps.iter().enumerate() {
        mults.push((h.poly.clone(), h.label.clone(), h.strict, vec![i]));
    }
    if hyps.len() <= 8 {
        for i in 0..hyps.len() {
            for j in i + 1..hyps.len() {
                let p = ctx.mul(&hyps[i].poly, &hyps[j].poly)?;
                mults.push((
                    p,
                    format!("{}) · ({}", hyps[i].label, hyps[j].label),
                    hyps[i].strict && hyps[j].strict,
                    vec![i, j],
                ));
            }
        }
    }
    let fdeg = f.total_degree();
    let start = fdeg.div_ceil(2).max(1);
    let mut tried = 0;
    let no_relations = capped.is_empty();
    for d in start..=max_degree.max(start) {
        // First the plain sum of squares (its basis pruned to half the Newton polytope when
        // no relation can cancel terms), then with the multipliers.
        let mut variants: Vec<Vec<Block>> = Vec::new();
        let mut plain = basis(&vars, &capped, d);
        if no_relations {
            plain.retain(|m| in_half_newton(&f, &vars, m));
        }
        variants.push(vec![Block {
            mult: Poly::one(),
            label: String::new(),
            strict: true,
            basis: plain,
            uses: Vec::new(),
        }]);
        if mults.len() > 1 {
            let mut blocks = Vec::new();
            for (m, label, s, uses) in &mults {
                let md = m.total_degree();
                if md > 2 * d {
                    continue;
                }
                let bd = (2 * d - md) / 2;
                blocks.push(Block {
                    mult: m.clone(),
                    label: label.clone(),
                    strict: *s,
                    basis: basis(&vars, &capped, bd),
                    uses: uses.clone(),
                });
            }
            variants.push(blocks);
        }
        let mut any = false;
        for blocks in variants {
            let entries: usize = blocks
                .iter()
                .map(|b| b.basis.len() * (b.basis.len() + 1) / 2)
                .sum();
            if entries > MAX_ENTRIES || blocks.iter().any(|b| b.basis.len() > MAX_BLOCK) {
                continue;
            }
            any = true;
            if let Some(c) = gram_search(ctx, &f, &blocks, strict, d, opts.budget)? {
                return Ok(Search::Proved(c));
            }
            if opts.budget.exhausted() {
                break;
            }
        }
        if !any {
            break;
        }
        tried = d;
        if opts.budget.exhausted() {
            break;
        }
    }
    Ok(Search::Undecided { degree: tried })
}

/// One level of the search: the Gram matrices of `blocks`.
fn gram_search(
    ctx: &Ctx,
    f: &Poly,
    blocks: &[Block],
    strict: bool,
    degree: u32,
    budget: &Budget,
) -> XResult<Option<Certificate>> {
    // Unknowns: the upper triangles of the blocks.
    let mut cols: Vec<(usize, usize, usize)> = Vec::new();
    for (b, bl) in blocks.iter().enumerate() {
        for i in 0..bl.basis.len() {
            for j in i..bl.basis.len() {
                cols.push((b, i, j));
            }
        }
    }
    // Ordered maps: the rows of the system, and so the certificate found, must not depend on
    // the process's hash seed.
    let mut rows: BTreeMap<Vec<u64>, BTreeMap<usize, Q>> = BTreeMap::new();
    let mut cache: HashMap<(usize, Mono), Poly> = HashMap::new();
    for (c, &(b, i, j)) in cols.iter().enumerate() {
        crate::budget::check()?;
        let bl = &blocks[b];
        if !budget.charge(bl.mult.len() as u64 * 4 + 4) {
            return Ok(None);
        }
        let m = mono_mul(&bl.basis[i], &bl.basis[j]);
        let p = match cache.get(&(b, m.clone())) {
            Some(p) => p.clone(),
            None => {
                let mp = Poly::monomial(Q::ONE, &m)?;
                let p = ctx.mul(&bl.mult, &mp)?;
                cache.insert((b, m), p.clone());
                p
            }
        };
        let w = if i == j { Q::ONE } else { Q::int(2) };
        for (k, t) in p.terms().enumerate() {
            if let Some(key) = key(&p, k) {
                let e = rows.entry(key).or_default();
                let v = e.get(&c).cloned().unwrap_or(Q::ZERO).add(&t.coeff.mul(&w));
                if v.is_zero() {
                    e.remove(&c);
                } else {
                    e.insert(c, v);
                }
            }
        }
    }
    let mut rhs: BTreeMap<Vec<u64>, Q> = BTreeMap::new();
    for (k, t) in f.terms().enumerate() {
        if let Some(key) = key(f, k) {
            rhs.insert(key, t.coeff.clone());
        }
    }
    let mut system = Vec::new();
    for (k, r) in &rows {
        system.push((r.clone(), rhs.get(k).cloned().unwrap_or(Q::ZERO)));
    }
    for (k, v) in &rhs {
        if !rows.contains_key(k) {
            // A monomial of f that no Gram entry reaches.
            system.push((BTreeMap::new(), v.clone()));
        }
    }
    let col_of: HashMap<(usize, usize, usize), usize> =
        cols.iter().enumerate().map(|(c, k)| (*k, c)).collect();
    let exact_blocks = |x: &[Q]| -> Vec<Vec<Vec<Q>>> {
        let mut out: Vec<Vec<Vec<Q>>> = blocks
            .iter()
            .map(|b| vec![vec![Q::ZERO; b.basis.len()]; b.basis.len()])
            .collect();
        for (c, &(b, i, j)) in cols.iter().enumerate() {
            out[b][i][j] = x[c].clone();
            out[b][j][i] = x[c].clone();
        }
        out
    };
    let try_point = |aff: &Affine, y: &[Q]| -> XResult<Option<Certificate>> {
        // Exact arithmetic is paid for by the size of its numbers: a rounding with large
        // denominators, or a face whose equations have large coefficients, costs accordingly.
        if !budget.charge(aff.point_work(y)) {
            return Ok(None);
        }
        let x = aff.point(y);
        let mats = exact_blocks(&x);
        let mut parts = Vec::new();
        let mut is_strict = false;
        for (bl, m) in blocks.iter().zip(&mats) {
            crate::budget::check()?;
            let n = m.len() as u64;
            if !budget.charge(n * n * n + 1) {
                return Ok(None);
            }
            let Ok(Some(fac)) = linalg::ldl_within(m, &mut |w| budget.charge(w)) else {
                return Ok(None);
            };
            // A positive definite Gram matrix over a basis that contains 1 is at least its
            // least eigenvalue everywhere; times a positive multiplier, positive.
            if bl.strict
                && bl.basis.iter().any(|m| m.is_empty())
                && fac.iter().all(|(d, _)| d.signum() > 0)
            {
                is_strict = true;
            }
            let mut squares = Vec::new();
            for (d, col) in fac {
                if d.is_zero() {
                    continue;
                }
                let mut p = Poly::zero();
                for (c, mono) in col.iter().zip(&bl.basis) {
                    if !c.is_zero() {
                        p = p.try_add(&Poly::monomial(c.clone(), mono)?)?;
                    }
                }
                squares.push((d, p));
            }
            if !squares.is_empty() {
                parts.push(part(bl.mult.clone(), &bl.label, squares, bl.uses.clone()));
            }
        }
        if strict && !is_strict {
            return Ok(None);
        }
        if !identity_holds(ctx, f, &parts)? {
            return Err(ExactError::Internal(
                crate::exact::ctx::InternalError::CertificateIdentity,
            ));
        }
        Ok(Some(Certificate {
            parts,
            strict: is_strict,
            degree,
        }))
    };
    // Facial reduction: when the largest margin is zero (the inequality is tight somewhere),
    // the kernel of the limit Gram matrices is rounded to rationals and imposed exactly, and
    // the search repeats on that face.
    let mut last_free = usize::MAX;
    for _round in 0..8 {
        let entries: u64 = system.iter().map(|(r, _)| r.len() as u64).sum();
        if !budget.charge(entries.saturating_mul(cols.len() as u64 / 8 + 1)) {
            return Ok(None);
        }
        let Some(aff) = linalg::solve(cols.len(), system.clone()) else {
            return Ok(None);
        };
        // A round that imposed nothing new ends the reduction.
        if aff.free.len() >= last_free {
            return Ok(None);
        }
        last_free = aff.free.len();
        let zero = vec![Q::ZERO; aff.free.len()];
        if let Some(c) = try_point(&aff, &zero)? {
            return Ok(Some(c));
        }
        if aff.free.is_empty() {
            return Ok(None);
        }
        let family = float_family(blocks, &cols, &aff);
        let mut found: Option<Certificate> = None;
        let mut failure: Option<ExactError> = None;
        let mut attempts = 0;
        // One Newton step of the barrier method: the Hessian over the free entries, its
        // Cholesky factor, the blocks' inverses and the line search's factorisations.
        let k = family.dirs.len() as u64;
        let entries: u64 = family.dirs.iter().map(|d| d.len() as u64).sum();
        let cubes: u64 = family.g0.iter().map(|m| (m.nrows() as u64).pow(3)).sum();
        let step_cost = (entries.saturating_mul(entries) / 2)
            .saturating_add(k.saturating_mul(k).saturating_mul(k) / 3)
            .saturating_add(8 * cubes)
            .max(1);
        let stop = || !budget.charge(step_cost) || crate::budget::check().is_err();
        let margin = sdp::maximise_margin(
            &family,
            |y, _t| {
                attempts += 1;
                if attempts > 8 {
                    return true;
                }
                for den in [1i64, 2, 4, 8, 16, 64, 256, 4096, 1 << 16, 1 << 24, 1 << 32] {
                    let yq: Option<Vec<Q>> = y.iter().map(|v| approx(*v, den)).collect();
                    let Some(yq) = yq else { continue };
                    match try_point(&aff, &yq) {
                        Ok(Some(c)) => {
                            found = Some(c);
                            return true;
                        }
                        Ok(None) => {}
                        Err(e) => {
                            failure = Some(e);
                            return true;
                        }
                    }
                }
                false
            },
            &stop,
        );
        if let Some(e) = failure {
            return Err(e);
        }
        crate::budget::check()?;
        if found.is_some() {
            return Ok(found);
        }
        if budget.exhausted() {
            return Ok(None);
        }
        if margin.infeasible && margin.t < -1e-6 {
            return Ok(None);
        }
        // The numerical kernel of each block at the last point, rounded.
        let mats = sdp::evaluate(&family, &margin.y);
        let scale = mats
            .iter()
            .flat_map(|m| m.iter().map(|x| x.abs()))
            .fold(0.0f64, f64::max);
        let mut added = 0;
        // A strict certificate needs a positive definite block over a basis with 1 and a
        // strict multiplier: on a face where each of them is singular there is none.
        let mut strict_possible = false;
        for (b, m) in mats.iter().enumerate() {
            let n = m.nrows() as u64;
            if !budget.charge(10 * n * n * n + 1) {
                return Ok(None);
            }
            let ker = kernel(m, scale);
            let bl = &blocks[b];
            if ker.is_empty() && bl.strict && bl.basis.iter().any(|m| m.is_empty()) {
                strict_possible = true;
            }
            for v in ker {
                for i in 0..v.len() {
                    let mut row = BTreeMap::new();
                    for (j, vj) in v.iter().enumerate() {
                        if vj.is_zero() {
                            continue;
                        }
                        let Some(c) = col_of.get(&(b, i.min(j), i.max(j))) else {
                            continue;
                        };
                        let e: &mut Q = row.entry(*c).or_insert(Q::ZERO);
                        *e = e.add(vj);
                    }
                    row.retain(|_, v: &mut Q| !v.is_zero());
                    if !row.is_empty() {
                        system.push((row, Q::ZERO));
                        added += 1;
                    }
                }
            }
        }
        if added == 0 || (strict && !strict_possible) {
            return Ok(None);
        }
    }
    Ok(None)
}

/// A rational basis of the numerical kernel of a symmetric matrix, in reduced row echelon
/// form with small denominators; `scale` is the size of the largest Gram entry of the family,
/// so that a block whose every eigenvalue is negligible is recognised as zero (its kernel is
/// everything).
///
/// The kernel is the cluster of eigenvalues below `1e-6 · scale` separated from the rest by a
/// gap of at least three orders of magnitude (an interior-point iterate near a face converges
/// to it slowly in the other directions: only a clean cluster is trusted). The echelon form
/// pivots on the largest entry (full pivoting), so that an exact kernel with small
/// denominators is found as such; the denominators allowed and the distance a rounding may
/// move a vector follow from the size of the gap, and a vector that does not round within
/// them is left out. A wrong vector only makes the exact system inconsistent or its face
/// empty: nothing it proposes is trusted without the exact check.
fn kernel(m: &DMatrix<f64>, scale: f64) -> Vec<Vec<Q>> {
    let n = m.nrows();
    if n == 0 {
        return Vec::new();
    }
    let e = m.clone().symmetric_eigen();
    let mut order: Vec<(f64, usize)> = e
        .eigenvalues
        .iter()
        .enumerate()
        .map(|(k, l)| (l.abs(), k))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let tol = 1e-6 * scale.max(1e-12);
    let mut size = 0;
    for k in 1..=n {
        let last = order[k - 1].0;
        if last >= tol {
            break;
        }
        let separated = k == n || order[k].0 > 1e3 * last.max(1e-300);
        if separated {
            size = k;
        }
    }
    if size == 0 {
        return Vec::new();
    }
    if size == n {
        // The whole block vanishes.
        return (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| if i == j { Q::ONE } else { Q::ZERO })
                    .collect()
            })
            .collect();
    }
    let mut rows: Vec<Vec<f64>> = order[..size]
        .iter()
        .map(|&(_, k)| e.eigenvectors.column(k).iter().cloned().collect())
        .collect();
    // Reduced row echelon form with full pivoting.
    let mut pivots: Vec<usize> = Vec::new();
    for r in 0..rows.len() {
        let mut best = (0.0f64, r, 0usize);
        for (i, row) in rows.iter().enumerate().skip(r) {
            for (c, x) in row.iter().enumerate() {
                if !pivots.contains(&c) && x.abs() > best.0 {
                    best = (x.abs(), i, c);
                }
            }
        }
        let (size, p, c) = best;
        if size < 1e-3 {
            rows.truncate(r);
            break;
        }
        rows.swap(r, p);
        let piv = rows[r][c];
        for x in rows[r].iter_mut() {
            *x /= piv;
        }
        let prow = rows[r].clone();
        for (i, row) in rows.iter_mut().enumerate() {
            let fct = row[c];
            if i != r && fct != 0.0 {
                for (x, p) in row.iter_mut().zip(&prow) {
                    *x -= fct * p;
                }
            }
        }
        pivots.push(c);
    }
    // The accuracy of the kernel: an eigenvector cluster of size `ε` below a gap to `λ`
    // approximates the limit kernel to about `√(ε / λ)` (an iterate's distance to the face);
    // rounding with denominators up to `D` means something only when that is well below
    // `1 / D²`.
    let ratio = order[size - 1].0 / order[size].0;
    let accuracy = (4.0 * ratio.sqrt()).max(1e-9);
    let max_den = ((0.1 / accuracy.sqrt()) as i64).clamp(1, 1000);
    rows.iter()
        .filter_map(|row| {
            row.iter()
                .map(|x| {
                    if x.abs() < 1e-9 {
                        return Some(Q::ZERO);
                    }
                    let q = approx(*x, max_den)?;
                    ((q_to_f64(&q) - x).abs() <= accuracy * x.abs().max(1.0)).then_some(q)
                })
                .collect::<Option<Vec<Q>>>()
        })
        .collect()
}

fn float_family(blocks: &[Block], cols: &[(usize, usize, usize)], aff: &Affine) -> Family {
    let x0 = aff.point(&vec![Q::ZERO; aff.free.len()]);
    let mut g0: Vec<DMatrix<f64>> = blocks
        .iter()
        .map(|b| DMatrix::zeros(b.basis.len(), b.basis.len()))
        .collect();
    for (c, &(b, i, j)) in cols.iter().enumerate() {
        let v = q_to_f64(&x0[c]);
        g0[b][(i, j)] = v;
        g0[b][(j, i)] = v;
    }
    let idx: HashMap<usize, usize> = aff.free.iter().enumerate().map(|(i, c)| (*c, i)).collect();
    let mut dirs: Vec<sdp::Direction> = aff
        .free
        .iter()
        .map(|&c| {
            let (b, i, j) = cols[c];
            vec![(b, i, j, 1.0)]
        })
        .collect();
    for (p, row, _) in &aff.rows {
        let (b, i, j) = cols[*p];
        for (c, a) in row {
            if let Some(k) = idx.get(c) {
                dirs[*k].push((b, i, j, -q_to_f64(a)));
            }
        }
    }
    Family { g0, dirs }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x(ctx: &Ctx, n: &str) -> Poly {
        Poly::var(ctx.free(n).expect("var"))
    }

    fn c(n: i64) -> Poly {
        Poly::int(n)
    }

    fn proved(s: &Search) -> &Certificate {
        match s {
            Search::Proved(c) => c,
            Search::Undecided { degree } => panic!("undecided at degree {degree}"),
        }
    }

    #[test]
    fn visible_sums_of_squares_are_cheap() {
        let ctx = Ctx::new();
        let (a, b) = (x(&ctx, "a"), x(&ctx, "b"));
        let f = ctx
            .mul(&a, &a)
            .unwrap()
            .add(&ctx.mul(&b, &b).unwrap().scale(&Q::int(3)));
        let s = certify(&ctx, &f, &[], false, 2).unwrap();
        assert_eq!(proved(&s).degree, 0);
        // Not strict: a² + 3 b² vanishes at 0.
        let s = certify(&ctx, &f, &[], true, 1).unwrap();
        assert!(matches!(s, Search::Undecided { .. }));
        let s = certify(&ctx, &f.add(&c(1)), &[], true, 1).unwrap();
        assert!(proved(&s).strict);
    }

    #[test]
    fn a_square_that_is_not_visible() {
        // a² - 2ab + 2b² = (a - b)² + b².
        let ctx = Ctx::new();
        let (a, b) = (x(&ctx, "a"), x(&ctx, "b"));
        let ab = ctx.mul(&a, &b).unwrap();
        let f = ctx
            .mul(&a, &a)
            .unwrap()
            .sub(&ab.scale(&Q::int(2)))
            .add(&ctx.mul(&b, &b).unwrap().scale(&Q::int(2)));
        let s = certify(&ctx, &f, &[], false, 2).unwrap();
        let cert = proved(&s);
        assert!(cert.degree >= 1);
        assert!(identity_holds(&ctx, &f, &cert.parts).unwrap());
        // a² - 3ab + b² is negative at a = b = 1: no certificate.
        let g = ctx
            .mul(&a, &a)
            .unwrap()
            .sub(&ab.scale(&Q::int(3)))
            .add(&ctx.mul(&b, &b).unwrap());
        let s = certify(&ctx, &g, &[], false, 2).unwrap();
        assert!(matches!(s, Search::Undecided { .. }));
    }

    #[test]
    fn modulo_a_unit_constraint() {
        let ctx = Ctx::new();
        let vs: Vec<Var> = ["w", "x", "y", "z"]
            .iter()
            .map(|n| ctx.free(n).unwrap())
            .collect();
        ctx.impose_unit(&vs).unwrap();
        let p: Vec<Poly> = vs.iter().map(|v| Poly::var(*v)).collect();
        // 1 - w ≥ 0, 1/2 - w x ≥ 0 on the unit sphere.
        for f in [
            c(1).sub(&p[0]),
            Poly::constant(Q::ratio(1, 2)).sub(&ctx.mul(&p[0], &p[1]).unwrap()),
            c(1).sub(&ctx.mul(&p[3], &p[3]).unwrap()),
        ] {
            let s = certify(&ctx, &f, &[], false, 2).unwrap();
            let cert = proved(&s);
            assert!(identity_holds(&ctx, &f, &cert.parts).unwrap());
        }
        // 1/3 - w x is negative at w = x = 1/√2.
        let f = Poly::constant(Q::ratio(1, 3)).sub(&ctx.mul(&p[0], &p[1]).unwrap());
        let s = certify(&ctx, &f, &[], false, 2).unwrap();
        assert!(matches!(s, Search::Undecided { .. }));
    }

    #[test]
    fn with_order_hypotheses() {
        let ctx = Ctx::new();
        let t = x(&ctx, "t");
        let hyps = vec![
            Hyp {
                poly: t.clone(),
                strict: false,
                label: "t".into(),
            },
            Hyp {
                poly: c(1).sub(&t),
                strict: false,
                label: "1 - t".into(),
            },
        ];
        // t - t² = t (1 - t) ≥ 0 on [0, 1].
        let f = t.sub(&ctx.mul(&t, &t).unwrap());
        let s = certify(&ctx, &f, &hyps, false, 2).unwrap();
        assert!(identity_holds(&ctx, &f, &proved(&s).parts).unwrap());
        // Contradiction: t > 1 and t < 0 give -1 ≥ 0.
        let bad = vec![
            Hyp {
                poly: t.sub(&c(1)),
                strict: true,
                label: "t - 1".into(),
            },
            Hyp {
                poly: t.neg(),
                strict: true,
                label: "-t".into(),
            },
        ];
        let s = certify(&ctx, &c(-1), &bad, false, 1).unwrap();
        assert!(identity_holds(&ctx, &c(-1), &proved(&s).parts).unwrap());
        let s = certify(&ctx, &c(-1), &hyps, false, 1).unwrap();
        assert!(matches!(s, Search::Undecided { .. }));
    }

    #[test]
    fn a_tight_cubic_needs_facial_reduction() {
        // 4 (x + y)² + 4 (1 - y) (1 + y)² ≥ 0 under x ≥ 0, y ≤ 1 vanishes at (1, -1), a point
        // of the assumption set, and its certificate is unique: the Gram matrices of the
        // multipliers x and x (1 - y) vanish, and those of 1 and 1 - y are singular. The
        // interior-point iterate converges to that face only slowly; the kernel is imposed
        // exactly, round by round.
        let ctx = Ctx::new();
        let (x, y) = (x(&ctx, "x"), x(&ctx, "y"));
        let (opy, omy) = (c(1).add(&y), c(1).sub(&y));
        let xy = x.add(&y);
        let f = ctx.mul(&xy, &xy).unwrap().scale(&Q::int(4)).add(
            &ctx.mul(&omy, &ctx.mul(&opy, &opy).unwrap())
                .unwrap()
                .scale(&Q::int(4)),
        );
        let hyps = vec![
            Hyp {
                poly: x.clone(),
                strict: false,
                label: "x".into(),
            },
            Hyp {
                poly: omy.clone(),
                strict: false,
                label: "1 - y".into(),
            },
        ];
        let s = certify(&ctx, &f, &hyps, false, 2).unwrap();
        assert!(identity_holds(&ctx, &f, &proved(&s).parts).unwrap());
        // Not strict: it vanishes at (1, -1).
        let s = certify(&ctx, &f, &hyps, true, 2).unwrap();
        assert!(matches!(s, Search::Undecided { .. }));
        // Less 1/100, negative at (1, -1): no certificate.
        let g = f.sub(&Poly::constant(Q::ratio(1, 100)));
        let s = certify(&ctx, &g, &hyps, false, 2).unwrap();
        assert!(matches!(s, Search::Undecided { .. }));
    }

    #[test]
    fn strict_from_a_strict_hypothesis() {
        let ctx = Ctx::new();
        let t = x(&ctx, "t");
        let h = vec![Hyp {
            poly: t.clone(),
            strict: true,
            label: "t".into(),
        }];
        let f = t.scale(&Q::int(2));
        assert!(proved(&certify(&ctx, &f, &h, true, 1).unwrap()).strict);
        let h2 = vec![Hyp {
            strict: false,
            ..h[0].clone()
        }];
        assert!(matches!(
            certify(&ctx, &f, &h2, true, 1).unwrap(),
            Search::Undecided { .. }
        ));
    }
}

#[cfg(test)]
mod larger {
    use super::*;

    #[test]
    fn cauchy_schwarz_in_four_dimensions() {
        let ctx = Ctx::new();
        let a: Vec<Poly> = (0..4)
            .map(|i| Poly::var(ctx.free(&format!("a{i}")).unwrap()))
            .collect();
        let b: Vec<Poly> = (0..4)
            .map(|i| Poly::var(ctx.free(&format!("b{i}")).unwrap()))
            .collect();
        let dot = |u: &[Poly], v: &[Poly]| {
            u.iter()
                .zip(v)
                .fold(Poly::zero(), |s, (x, y)| s.add(&ctx.mul(x, y).unwrap()))
        };
        let ab = dot(&a, &b);
        let f = ctx
            .mul(&dot(&a, &a), &dot(&b, &b))
            .unwrap()
            .sub(&ctx.mul(&ab, &ab).unwrap());
        let s = certify(&ctx, &f, &[], false, 2).unwrap();
        match s {
            Search::Proved(c) => assert!(identity_holds(&ctx, &f, &c.parts).unwrap()),
            Search::Undecided { degree } => panic!("undecided at {degree}"),
        }
    }
}
