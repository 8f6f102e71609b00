//! Soundness by construction for order: random inequality claims over scalars with interval
//! assumptions, angles with ranges of every kind, angles used as numbers beside π, angles
//! scaled by a scalar and unit quaternions, some built to be tight at a range's end.
//!
//! Nothing here asks the engine what is true. Each claim is evaluated by the small `f64`
//! evaluator below at dense samples of its true domain (every closed end exactly, strict ends
//! just inside, the quarter turns and the simple rational points inside) with a margin for
//! rounding, and
//!
//! - a `verified` claim must hold at every sample (a strict one also at every exact sample:
//!   closed ends, quarter turns and small rationals, where a difference within rounding of 0
//!   is 0, since the values there are numbers of small height);
//! - a `refuted` claim's witness, read from the trace and evaluated here, must satisfy every
//!   assumption (ranges of the angle itself included: the angle that the witness's cosine and
//!   sine give, and its value as a number, must lie in the range; π must be π; a scaled angle's
//!   cosine and sine must be those of `t` times the angle), and the claim must fail there.
//!
//! `error` verdicts are allowed and counted. The run is a deterministic seeded generator (no
//! shrinking: a failure prints its file), `QUATLAB_ORDER_CASES` sets the number of files and
//! `QUATLAB_ORDER_SEED` the seed.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use quatlab::check::{check_source, Item, StepTrace, Verdict, Witness};
use quatlab::lang::ast::Rel;

/// Families whose failures are known and still being fixed: their failures are printed and
/// counted, but do not fail the test. Empty this list once the fixes are merged; every family
/// must then pass.
const KNOWN_FAILING: &[&str] = &[];

const MARGIN: f64 = 1e-9;

// ---------------------------------------------------------------------------------------------
// A deterministic generator.
// ---------------------------------------------------------------------------------------------

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, num: usize, den: usize) -> bool {
        self.below(den) < num
    }
    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

// ---------------------------------------------------------------------------------------------
// Expressions: sums of rational multiples of products of atoms.
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq)]
enum Atom {
    /// A declared scalar: `x`, `y` or `t`.
    Var(&'static str),
    /// `cos(θ/d)` (`true`) or `sin(θ/d)`.
    Trig(bool, u32),
    /// θ as a number, in radians.
    Theta,
    Pi,
    /// `cos(t D°)` or `sin(t D°)`.
    Scaled(bool, i32),
    /// A component of the unit quaternion `q`: 0..4 = w, x, y, z.
    Q(usize),
    /// `sqrt(n)`.
    Sqrt(u32),
}

impl Atom {
    fn src(self) -> String {
        match self {
            Atom::Var(v) => v.to_string(),
            Atom::Trig(c, 1) => format!("{}(θ)", if c { "cos" } else { "sin" }),
            Atom::Trig(c, d) => format!("{}(θ/{d})", if c { "cos" } else { "sin" }),
            Atom::Theta => "θ".into(),
            Atom::Pi => "π".into(),
            Atom::Scaled(c, d) => format!("{}(t {d}°)", if c { "cos" } else { "sin" }),
            Atom::Q(i) => format!("q_{}", ["w", "x", "y", "z"][i]),
            Atom::Sqrt(n) => format!("sqrt({n})"),
        }
    }

    fn eval(self, p: &Pt) -> f64 {
        match self {
            Atom::Var(v) => p.vars.get(v).copied().unwrap_or(f64::NAN),
            Atom::Trig(c, d) => {
                let a = p.theta / d as f64;
                if c {
                    a.cos()
                } else {
                    a.sin()
                }
            }
            Atom::Theta => p.theta,
            Atom::Pi => PI,
            Atom::Scaled(c, d) => {
                let t = p.vars.get("t").copied().unwrap_or(f64::NAN);
                let a = t * d as f64 * PI / 180.0;
                if c {
                    a.cos()
                } else {
                    a.sin()
                }
            }
            Atom::Q(i) => p.q[i],
            Atom::Sqrt(n) => (n as f64).sqrt(),
        }
    }
}

/// A rational `n/d`.
#[derive(Clone, Copy, Debug)]
struct Rat(i64, i64);

impl Rat {
    fn f(self) -> f64 {
        self.0 as f64 / self.1 as f64
    }
    fn src(self) -> String {
        if self.1 == 1 {
            format!("{}", self.0)
        } else {
            format!("{}/{}", self.0, self.1)
        }
    }
}

/// `Σ c · Π atoms`.
#[derive(Clone, Debug)]
struct Poly(Vec<(Rat, Vec<Atom>)>);

impl Poly {
    fn constant(r: Rat) -> Poly {
        Poly(vec![(r, vec![])])
    }
    fn atom(a: Atom) -> Poly {
        Poly(vec![(Rat(1, 1), vec![a])])
    }
    fn term(c: Rat, atoms: Vec<Atom>) -> Poly {
        Poly(vec![(c, atoms)])
    }

    fn src(&self) -> String {
        let mut s = String::new();
        for (i, (c, atoms)) in self.0.iter().enumerate() {
            let neg = c.0 < 0;
            let mag = Rat(c.0.abs(), c.1);
            if i == 0 {
                if neg {
                    s.push('-');
                }
            } else {
                s.push_str(if neg { " - " } else { " + " });
            }
            let one = mag.0 == mag.1;
            if atoms.is_empty() {
                s.push_str(&mag.src());
                continue;
            }
            if !one {
                let _ = write!(s, "({}) ", mag.src());
            }
            // Powers of the same atom are written as a power; θ and π alone are angles, not
            // numbers, so a product containing them is always written with a power or another
            // factor (the generator never makes a monomial that is θ or π alone).
            let mut k = 0;
            let mut first = true;
            while k < atoms.len() {
                let mut e = 1;
                while k + e < atoms.len() && atoms[k + e] == atoms[k] {
                    e += 1;
                }
                if !first {
                    s.push(' ');
                }
                first = false;
                if e == 1 {
                    s.push_str(&atoms[k].src());
                } else {
                    let _ = write!(s, "{}^{e}", atoms[k].src());
                }
                k += e;
            }
        }
        if s.is_empty() {
            s.push('0');
        }
        s
    }

    fn eval(&self, p: &Pt) -> f64 {
        self.0
            .iter()
            .map(|(c, atoms)| c.f() * atoms.iter().map(|a| a.eval(p)).product::<f64>())
            .sum()
    }
}

// ---------------------------------------------------------------------------------------------
// Domains.
// ---------------------------------------------------------------------------------------------

/// A point: the scalars, θ in radians, the quaternion `(w, x, y, z)`.
#[derive(Clone, Debug, Default)]
struct Pt {
    vars: BTreeMap<&'static str, f64>,
    theta: f64,
    q: [f64; 4],
}

/// An interval of a scalar or of θ (in degrees for θ); `None` ends are unbounded.
#[derive(Clone, Debug)]
struct Interval {
    lo: Option<(f64, bool)>,
    hi: Option<(f64, bool)>,
}

impl Interval {
    fn contains(&self, v: f64, tol: f64) -> bool {
        let lo_ok = match self.lo {
            None => true,
            Some((a, strict)) => {
                if strict {
                    v > a + tol
                } else {
                    v >= a - tol
                }
            }
        };
        let hi_ok = match self.hi {
            None => true,
            Some((b, strict)) => {
                if strict {
                    v < b - tol
                } else {
                    v <= b + tol
                }
            }
        };
        lo_ok && hi_ok
    }

    /// Samples: `(value, exact)`; closed ends exactly, strict ends just inside, a dense grid,
    /// and `extra` exact points that lie inside.
    fn samples(&self, dense: usize, extra: &[f64], span: f64) -> Vec<(f64, bool)> {
        // A one-sided interval is sampled over four spans from its end (for θ, four turns: two
        // periods of θ/2 and one of θ/4, so every base angle is met).
        let (lo, hi, dense) = match (self.lo, self.hi) {
            (Some((a, _)), Some((b, _))) => (a, b, dense),
            (Some((a, _)), None) => (a, a + 4.0 * span, 4 * dense),
            (None, Some((b, _))) => (b - 4.0 * span, b, 4 * dense),
            (None, None) => (-span, span, dense),
        };
        let mut out = Vec::new();
        let w = hi - lo;
        for (end, sign) in [(self.lo, 1.0), (self.hi, -1.0)] {
            if let Some((a, strict)) = end {
                if strict {
                    out.push((a + sign * w * 1e-7, false));
                    out.push((a + sign * w * 1e-4, false));
                } else {
                    out.push((a, true));
                }
            }
        }
        for i in 1..dense {
            out.push((lo + w * i as f64 / dense as f64, false));
        }
        for &e in extra {
            if self.contains(e, -1e-12) {
                out.push((e, true));
            }
        }
        out
    }
}

/// A linear order assumption between two scalars: `a ≤ b` (or `<`).
#[derive(Clone, Debug)]
struct Between {
    a: &'static str,
    b: &'static str,
    strict: bool,
}

#[derive(Clone, Debug)]
struct Case {
    family: &'static str,
    decls: Vec<String>,
    assumes: Vec<String>,
    vars: Vec<(&'static str, Interval)>,
    between: Vec<Between>,
    theta: Option<Interval>,
    quat: bool,
    claims: Vec<(Poly, Rel, Poly)>,
}

fn rel_src(r: Rel) -> &'static str {
    match r {
        Rel::Le => "≤",
        Rel::Lt => "<",
        Rel::Ge => "≥",
        Rel::Gt => ">",
        _ => "?",
    }
}

/// Whether `lhs REL rhs` fails at a point with difference `d = lhs - rhs`: beyond the margin,
/// or (for a strict relation at an exact point) within rounding of 0.
fn fails(rel: Rel, d: f64, exact: bool) -> bool {
    // Bring every relation to `e ≥ 0` or `e > 0`.
    let (e, strict) = match rel {
        Rel::Ge => (d, false),
        Rel::Gt => (d, true),
        Rel::Le => (-d, false),
        Rel::Lt => (-d, true),
        _ => return false,
    };
    if e.is_nan() {
        return false;
    }
    e < -MARGIN || (strict && exact && e <= 1e-12)
}

/// Whether the claim fails at a witness, allowing rounding in the witness's favour.
fn fails_at_witness(rel: Rel, d: f64) -> bool {
    let (e, strict) = match rel {
        Rel::Ge => (d, false),
        Rel::Gt => (d, true),
        Rel::Le => (-d, false),
        Rel::Lt => (-d, true),
        _ => return false,
    };
    if strict {
        e <= MARGIN
    } else {
        e < MARGIN
    }
}

impl Case {
    fn text(&self) -> String {
        let mut s = String::from("title: order soundness\nsection: generated\n");
        for d in &self.decls {
            s.push_str(d);
            s.push('\n');
        }
        for a in &self.assumes {
            s.push_str(a);
            s.push('\n');
        }
        for (l, r, rhs) in &self.claims {
            let _ = writeln!(s, "claim {} {} {}", l.src(), rel_src(*r), rhs.src());
        }
        s
    }

    fn satisfies(&self, p: &Pt, tol: f64) -> bool {
        for (v, iv) in &self.vars {
            if !iv.contains(p.vars[v], tol) {
                return false;
            }
        }
        for b in &self.between {
            let (a, c) = (p.vars[b.a], p.vars[b.b]);
            if b.strict {
                if a >= c - tol {
                    return false;
                }
            } else if a > c + tol {
                return false;
            }
        }
        if let Some(r) = &self.theta {
            if !r.contains(p.theta.to_degrees(), tol.max(1e-9)) {
                return false;
            }
        }
        true
    }

    /// Sample points of the domain, each with whether it is exact.
    fn samples(&self, rng: &mut Rng) -> Vec<(Pt, bool)> {
        let mut axes: Vec<Vec<(f64, bool)>> = Vec::new();
        let small: Vec<f64> = (-24..=24).map(|k| k as f64 / 4.0).collect();
        for (_, iv) in &self.vars {
            let mut extra = small.clone();
            extra.extend((-12..=12).map(|k| k as f64 / 3.0));
            axes.push(iv.samples(60, &extra, 4.0));
        }
        if let Some(r) = &self.theta {
            let quarter: Vec<f64> = (-48..=48).map(|k| k as f64 * 15.0).collect();
            let deg = r.samples(240, &quarter, 360.0);
            axes.push(deg.into_iter().map(|(d, e)| (d.to_radians(), e)).collect());
        }
        let quats: Vec<([f64; 4], bool)> = if self.quat {
            let mut out = Vec::new();
            let h = 0.5f64;
            let r = 0.5f64.sqrt();
            for i in 0..4 {
                for s in [1.0, -1.0] {
                    let mut v = [0.0; 4];
                    v[i] = s;
                    out.push((v, true));
                    for j in (i + 1)..4 {
                        for s2 in [1.0, -1.0] {
                            let mut v = [0.0; 4];
                            v[i] = s * r;
                            v[j] = s2 * r;
                            out.push((v, true));
                        }
                    }
                }
            }
            for m in 0..16 {
                let v: [f64; 4] = std::array::from_fn(|i| if m & (1 << i) != 0 { -h } else { h });
                out.push((v, true));
            }
            for _ in 0..200 {
                let v: [f64; 4] = std::array::from_fn(|_| rng.unit() * 2.0 - 1.0);
                let n = v.iter().map(|a| a * a).sum::<f64>().sqrt();
                if n > 0.1 {
                    out.push((v.map(|a| a / n), false));
                }
            }
            out
        } else {
            vec![([1.0, 0.0, 0.0, 0.0], true)]
        };
        let names: Vec<&'static str> = self.vars.iter().map(|(v, _)| *v).collect();
        let mut pts = Vec::new();
        let build = |idx: &[usize], q: [f64; 4]| -> (Pt, bool) {
            let mut p = Pt { q, ..Pt::default() };
            let mut exact = true;
            for (k, &i) in idx.iter().enumerate() {
                let (v, e) = axes[k][i];
                exact &= e;
                if k < names.len() {
                    p.vars.insert(names[k], v);
                } else {
                    p.theta = v;
                }
            }
            (p, exact)
        };
        let total: usize = axes.iter().map(Vec::len).product::<usize>() * quats.len();
        if total <= 20_000 {
            // Every combination.
            let mut idx = vec![0usize; axes.len()];
            loop {
                for &(q, qe) in &quats {
                    let (p, e) = build(&idx, q);
                    pts.push((p, e && qe));
                }
                let mut k = 0;
                while k < idx.len() {
                    idx[k] += 1;
                    if idx[k] < axes[k].len() {
                        break;
                    }
                    idx[k] = 0;
                    k += 1;
                }
                if k == idx.len() {
                    break;
                }
            }
        } else {
            for _ in 0..20_000 {
                let idx: Vec<usize> = axes.iter().map(|a| rng.below(a.len())).collect();
                let &(q, qe) = rng.pick(&quats);
                let (p, e) = build(&idx, q);
                pts.push((p, e && qe));
            }
        }
        pts.retain(|(p, _)| self.satisfies(p, 1e-12));
        pts
    }
}

// ---------------------------------------------------------------------------------------------
// Generating cases.
// ---------------------------------------------------------------------------------------------

fn small_rat(rng: &mut Rng) -> Rat {
    let n = *rng.pick(&[1i64, 1, 1, 2, 3, -1, -1, -2, -3, 1, 5]);
    let d = *rng.pick(&[1i64, 1, 1, 2, 2, 3, 4]);
    Rat(n, d)
}

fn random_poly(rng: &mut Rng, atoms: &[Atom], forbid_single: &[Atom], max_terms: usize) -> Poly {
    let n = 1 + rng.below(max_terms);
    let mut terms = Vec::new();
    for _ in 0..n {
        let deg = rng.below(3);
        let mut m: Vec<Atom> = (0..deg).map(|_| *rng.pick(atoms)).collect();
        if m.len() == 1 && forbid_single.contains(&m[0]) {
            m.push(m[0]);
        }
        m.sort_by_key(|a| format!("{a:?}"));
        terms.push((small_rat(rng), m));
    }
    Poly(terms)
}

fn random_rel(rng: &mut Rng) -> Rel {
    *rng.pick(&[Rel::Le, Rel::Lt, Rel::Ge, Rel::Gt])
}

/// A bound of a scalar: an integer or a half.
fn scalar_bound(rng: &mut Rng) -> f64 {
    (rng.below(9) as f64 - 4.0) / *rng.pick(&[1.0, 1.0, 2.0])
}

fn num_src(v: f64) -> String {
    if v.fract() == 0.0 {
        format!("{}", v as i64)
    } else {
        format!("{}/2", (v * 2.0) as i64)
    }
}

fn le(strict: bool) -> &'static str {
    if strict {
        "<"
    } else {
        "≤"
    }
}

/// A random interval assumption on `v`, or none.
fn scalar_interval(rng: &mut Rng, v: &'static str, out: &mut Vec<String>) -> Interval {
    let a = scalar_bound(rng);
    let mut b = scalar_bound(rng);
    if b <= a {
        b = a + 1.0 + rng.below(3) as f64;
    }
    let (sa, sb) = (rng.chance(1, 3), rng.chance(1, 3));
    match rng.below(5) {
        0 => Interval { lo: None, hi: None },
        1 => {
            out.push(format!(
                "assume {v} {} {}",
                if sa { ">" } else { "≥" },
                num_src(a)
            ));
            Interval {
                lo: Some((a, sa)),
                hi: None,
            }
        }
        2 => {
            out.push(format!("assume {v} {} {}", le(sb), num_src(b)));
            Interval {
                lo: None,
                hi: Some((b, sb)),
            }
        }
        3 => {
            out.push(format!("assume {} {} {v}", num_src(a), le(sa)));
            out.push(format!("assume {v} {} {}", le(sb), num_src(b)));
            Interval {
                lo: Some((a, sa)),
                hi: Some((b, sb)),
            }
        }
        _ => {
            out.push(format!(
                "assume {} {} {v} {} {}",
                num_src(a),
                le(sa),
                le(sb),
                num_src(b)
            ));
            Interval {
                lo: Some((a, sa)),
                hi: Some((b, sb)),
            }
        }
    }
}

fn deg_src(d: i64, as_pi: bool) -> String {
    if !as_pi || d == 0 {
        return format!("{d}°");
    }
    let g = gcd(d.abs(), 180);
    let (n, den) = (d / g, 180 / g);
    let num = match n {
        1 => "π".to_string(),
        -1 => "-π".to_string(),
        n => format!("{n}π"),
    };
    if den == 1 {
        num
    } else {
        format!("{num}/{den}")
    }
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// A random range of θ (in degrees). `numbers`: θ is used as a number, so the range is two-sided.
fn theta_range(rng: &mut Rng, out: &mut Vec<String>, numbers: bool) -> Interval {
    let step = *rng.pick(&[15i64, 30, 45, 90, 90]);
    let named: &[(i64, i64, bool, bool)] = &[
        (0, 180, true, false),
        (90, 270, false, true),
        (-90, 90, true, false),
        (0, 270, true, false),
        (0, 360, false, false),
        (0, 180, false, false),
        (-180, 180, false, false),
        (0, 90, true, true),
        (0, 180, true, true),
    ];
    let (a, b, sa, sb) = if rng.chance(1, 3) {
        *rng.pick(named)
    } else {
        let a = (rng.below(13) as i64 - 6) * step.min(45);
        // Widths narrower than, equal to and wider than a half turn, and the full turn.
        let w = *rng.pick(&[step, 2 * step, 90, 120, 180, 180, 210, 270, 300, 360]);
        (a, a + w.min(360), rng.chance(1, 2), rng.chance(1, 2))
    };
    let as_pi = rng.chance(1, 4);
    if !numbers && rng.chance(1, 4) {
        // One bound: the half line it opens or closes.
        if rng.chance(1, 2) {
            out.push(format!(
                "assume θ {} {}",
                if sa { ">" } else { "≥" },
                deg_src(a, as_pi)
            ));
            return Interval {
                lo: Some((a as f64, sa)),
                hi: None,
            };
        }
        out.push(format!("assume θ {} {}", le(sb), deg_src(b, as_pi)));
        return Interval {
            lo: None,
            hi: Some((b as f64, sb)),
        };
    }
    if rng.chance(1, 5) {
        out.push(format!(
            "assume {} {} θ {} {}",
            deg_src(b, as_pi),
            if sb { ">" } else { "≥" },
            if sa { ">" } else { "≥" },
            deg_src(a, as_pi)
        ));
    } else {
        out.push(format!(
            "assume {} {} θ {} {}",
            deg_src(a, as_pi),
            le(sa),
            le(sb),
            deg_src(b, as_pi)
        ));
    }
    Interval {
        lo: Some((a as f64, sa)),
        hi: Some((b as f64, sb)),
    }
}

/// The exact value of cos or sin of a multiple of 15° as claim source, if it is simple.
fn trig_value_src(cos: bool, deg: i64) -> String {
    let d = deg.rem_euclid(360);
    let (v, sign) = {
        let a = if cos { d } else { (90 - d).rem_euclid(360) };
        // cos a
        let (r, s) = match a {
            0 => ("1", 1),
            30 => ("sqrt(3)/2", 1),
            45 => ("sqrt(2)/2", 1),
            60 => ("1/2", 1),
            90 | 270 => ("0", 1),
            120 => ("1/2", -1),
            135 => ("sqrt(2)/2", -1),
            150 => ("sqrt(3)/2", -1),
            180 => ("1", -1),
            210 => ("sqrt(3)/2", -1),
            225 => ("sqrt(2)/2", -1),
            240 => ("1/2", -1),
            300 => ("1/2", 1),
            315 => ("sqrt(2)/2", 1),
            330 => ("sqrt(3)/2", 1),
            _ => ("", 0),
        };
        (r, s)
    };
    if sign == 0 {
        return format!("{}({deg}°)", if cos { "cos" } else { "sin" });
    }
    if sign < 0 && v != "0" {
        format!("-{v}")
    } else {
        v.to_string()
    }
}

/// A claim about cos(θ/d) or sin(θ/d) at an extreme of the range: `≥ min`, `> min`, `≤ max`,
/// `< max`, true or false depending on whether the extreme is attained.
fn tight_trig_claim(rng: &mut Rng, range: &Interval, d: u32) -> (Poly, Rel, Poly) {
    let cos = rng.chance(1, 2);
    // A half line reaches every value of θ/d within 360° d of its end.
    let reach = 360.0 * d as f64;
    let (a, b) = match (range.lo, range.hi) {
        (Some((a, _)), Some((b, _))) => (a, b),
        (Some((a, _)), None) => (a, a + reach),
        (None, Some((b, _))) => (b - reach, b),
        (None, None) => (0.0, reach),
    };
    // Candidate extremes of the base angle θ/d: the ends and the quarter turns between.
    let mut cands: Vec<f64> = vec![a / d as f64, b / d as f64];
    let mut k = ((a / d as f64) / 90.0).ceil() as i64;
    while (k as f64) * 90.0 <= b / d as f64 {
        cands.push(k as f64 * 90.0);
        k += 1;
    }
    let f = |x: f64| {
        if cos {
            x.to_radians().cos()
        } else {
            x.to_radians().sin()
        }
    };
    let want_min = rng.chance(1, 2);
    let best = cands
        .iter()
        .copied()
        .min_by(|x, y| {
            let (fx, fy) = (f(*x), f(*y));
            if want_min {
                fx.total_cmp(&fy)
            } else {
                fy.total_cmp(&fx)
            }
        })
        .unwrap_or(0.0);
    let atom = Atom::Trig(cos, d);
    let deg = best.round() as i64;
    let mut rhs = Poly(vec![]);
    // The extreme as a number: a radical for multiples of 15° (or the trig of the degree).
    let src = trig_value_src(cos, deg);
    let rhs_atoms: Poly = match src.as_str() {
        "0" => Poly::constant(Rat(0, 1)),
        "1" => Poly::constant(Rat(1, 1)),
        "-1" => Poly::constant(Rat(-1, 1)),
        "1/2" => Poly::constant(Rat(1, 2)),
        "-1/2" => Poly::constant(Rat(-1, 2)),
        "sqrt(3)/2" => Poly::term(Rat(1, 2), vec![Atom::Sqrt(3)]),
        "-sqrt(3)/2" => Poly::term(Rat(-1, 2), vec![Atom::Sqrt(3)]),
        "sqrt(2)/2" => Poly::term(Rat(1, 2), vec![Atom::Sqrt(2)]),
        "-sqrt(2)/2" => Poly::term(Rat(-1, 2), vec![Atom::Sqrt(2)]),
        _ => {
            // Not a simple value (a multiple of 15° that is not one of 30° or 45°): use the
            // value of the nearest quarter turn's neighbour, a plain bound that is not tight.
            Poly::constant(if want_min { Rat(-1, 1) } else { Rat(1, 1) })
        }
    };
    rhs.0.extend(rhs_atoms.0);
    if rng.chance(1, 5) {
        // Nudge it off the extreme, either way.
        rhs.0.push((Rat(*rng.pick(&[1, -1]), 10), vec![]));
    }
    let strict = rng.chance(1, 2);
    let rel = match (want_min, strict) {
        (true, false) => Rel::Ge,
        (true, true) => Rel::Gt,
        (false, false) => Rel::Le,
        (false, true) => Rel::Lt,
    };
    (Poly::atom(atom), rel, rhs)
}

fn gen_case(rng: &mut Rng) -> Case {
    let family = *rng.pick(&[
        "scalar", "scalar", "angle", "angle", "angle", "half", "radians", "scaled", "quat",
    ]);
    let mut c = Case {
        family,
        decls: vec![],
        assumes: vec![],
        vars: vec![],
        between: vec![],
        theta: None,
        quat: false,
        claims: vec![],
    };
    let nclaims = 1 + rng.below(3);
    match family {
        "scalar" => {
            c.decls.push("scalar x, y".into());
            let ix = scalar_interval(rng, "x", &mut c.assumes);
            let two = rng.chance(1, 2);
            c.vars.push(("x", ix.clone()));
            let mut atoms = vec![Atom::Var("x")];
            if two {
                let iy = scalar_interval(rng, "y", &mut c.assumes);
                c.vars.push(("y", iy));
                atoms.push(Atom::Var("y"));
                if rng.chance(1, 4) {
                    let strict = rng.chance(1, 2);
                    c.assumes.push(format!("assume x {} y", le(strict)));
                    c.between.push(Between {
                        a: "x",
                        b: "y",
                        strict,
                    });
                }
            }
            for _ in 0..nclaims {
                if rng.chance(1, 3) {
                    // A bound of the interval itself, tight or nudged.
                    let lo = rng.chance(1, 2);
                    let end = if lo { ix.lo } else { ix.hi };
                    let v = end.map(|(a, _)| a).unwrap_or(0.0);
                    let mut rhs = Poly::constant(Rat((v * 2.0) as i64, 2));
                    if rng.chance(1, 4) {
                        rhs.0.push((Rat(*rng.pick(&[1, -1]), 4), vec![]));
                    }
                    let strict = rng.chance(1, 2);
                    let rel = match (lo, strict) {
                        (true, false) => Rel::Ge,
                        (true, true) => Rel::Gt,
                        (false, false) => Rel::Le,
                        (false, true) => Rel::Lt,
                    };
                    c.claims.push((Poly::atom(Atom::Var("x")), rel, rhs));
                } else {
                    let l = random_poly(rng, &atoms, &[], 3);
                    let r = Poly::constant(small_rat(rng));
                    c.claims.push((l, random_rel(rng), r));
                }
            }
        }
        "angle" | "half" => {
            c.decls.push("angle θ".into());
            let r = theta_range(rng, &mut c.assumes, false);
            c.theta = Some(r.clone());
            let d = if family == "half" { 2 } else { 1 };
            let mut atoms = vec![Atom::Trig(true, d), Atom::Trig(false, d)];
            if d == 2 && rng.chance(1, 2) {
                atoms.push(Atom::Trig(true, 1));
                atoms.push(Atom::Trig(false, 1));
            }
            for _ in 0..nclaims {
                if rng.chance(1, 2) {
                    c.claims.push(tight_trig_claim(rng, &r, d));
                } else {
                    let l = random_poly(rng, &atoms, &[], 3);
                    let rhs = Poly::constant(small_rat(rng));
                    c.claims.push((l, random_rel(rng), rhs));
                }
            }
        }
        "radians" => {
            c.decls.push("angle θ".into());
            let r = theta_range(rng, &mut c.assumes, true);
            c.theta = Some(r);
            let atoms = [Atom::Theta, Atom::Pi, Atom::Trig(true, 1)];
            for _ in 0..nclaims {
                match rng.below(3) {
                    0 => {
                        // θ² or π θ or π² against a small number.
                        let m = rng
                            .pick(&[
                                [Atom::Theta, Atom::Theta],
                                [Atom::Pi, Atom::Theta],
                                [Atom::Pi, Atom::Pi],
                            ])
                            .to_vec();
                        let k = *rng.pick(&[1i64, 2, 3, 4, 9, 10, 10, 20]);
                        c.claims.push((
                            Poly::term(Rat(1, 1), m.clone()),
                            random_rel(rng),
                            Poly::constant(Rat(k, 1)),
                        ));
                    }
                    _ => {
                        let l = random_poly(rng, &atoms, &[Atom::Theta, Atom::Pi], 3);
                        let rhs = Poly::constant(small_rat(rng));
                        c.claims.push((l, random_rel(rng), rhs));
                    }
                }
            }
        }
        "scaled" => {
            c.decls.push("scalar t".into());
            let a = rng.below(3) as f64 - 1.0;
            let b = a + 1.0 + rng.below(2) as f64;
            let (sa, sb) = (rng.chance(1, 3), rng.chance(1, 3));
            c.assumes.push(format!(
                "assume {} {} t {} {}",
                num_src(a),
                le(sa),
                le(sb),
                num_src(b)
            ));
            c.vars.push((
                "t",
                Interval {
                    lo: Some((a, sa)),
                    hi: Some((b, sb)),
                },
            ));
            let deg = *rng.pick(&[90i32, 60, 45, 180, 30]);
            let atoms = [
                Atom::Scaled(true, deg),
                Atom::Scaled(false, deg),
                Atom::Var("t"),
            ];
            for _ in 0..nclaims {
                if rng.chance(1, 3) {
                    let l = Poly::atom(Atom::Scaled(rng.chance(1, 2), deg));
                    let rhs = Poly::constant(*rng.pick(&[
                        Rat(0, 1),
                        Rat(1, 1),
                        Rat(-1, 1),
                        Rat(1, 2),
                        Rat(-1, 2),
                    ]));
                    c.claims.push((l, random_rel(rng), rhs));
                } else {
                    let l = random_poly(rng, &atoms, &[], 2);
                    let rhs = Poly::constant(small_rat(rng));
                    c.claims.push((l, random_rel(rng), rhs));
                }
            }
        }
        _ => {
            c.decls.push("quaternion q".into());
            c.assumes.push("assume |q| = 1".into());
            c.quat = true;
            let atoms = [Atom::Q(0), Atom::Q(1), Atom::Q(2), Atom::Q(3)];
            for _ in 0..nclaims {
                if rng.chance(1, 3) {
                    let i = rng.below(4);
                    let l = Poly::atom(Atom::Q(i));
                    let rhs = Poly::constant(*rng.pick(&[Rat(1, 1), Rat(-1, 1), Rat(1, 2)]));
                    c.claims.push((l, random_rel(rng), rhs));
                } else {
                    let l = random_poly(rng, &atoms, &[], 2);
                    let rhs = Poly::constant(small_rat(rng));
                    c.claims.push((l, random_rel(rng), rhs));
                }
            }
        }
    }
    c
}

// ---------------------------------------------------------------------------------------------
// Witnesses.
// ---------------------------------------------------------------------------------------------

/// Evaluates a displayed exact value (`-2/3`, `√3/2`, `(√6 + √2)/4`, `90°`, `t·π/2`) in `f64`,
/// with the names in `env`; `None` for a form this test does not read (an elided number).
fn value(s: &str, env: &BTreeMap<String, f64>) -> Option<f64> {
    let toks: Vec<char> = s.chars().filter(|c| !c.is_whitespace()).collect();
    let mut p = VParser {
        t: &toks,
        i: 0,
        env,
    };
    let v = p.sum()?;
    (p.i == toks.len()).then_some(v)
}

struct VParser<'a> {
    t: &'a [char],
    i: usize,
    env: &'a BTreeMap<String, f64>,
}

impl VParser<'_> {
    fn peek(&self) -> Option<char> {
        self.t.get(self.i).copied()
    }
    fn sum(&mut self) -> Option<f64> {
        let mut v = self.product()?;
        while let Some(c) = self.peek() {
            if c == '+' || c == '-' {
                self.i += 1;
                let w = self.product()?;
                v = if c == '+' { v + w } else { v - w };
            } else {
                break;
            }
        }
        Some(v)
    }
    fn product(&mut self) -> Option<f64> {
        let mut v = self.unary()?;
        loop {
            match self.peek() {
                Some('/') => {
                    self.i += 1;
                    v /= self.unary()?;
                }
                Some('·') | Some('*') => {
                    self.i += 1;
                    v *= self.unary()?;
                }
                Some(c) if c == '(' || c == '√' || c.is_alphanumeric() => {
                    v *= self.unary()?;
                }
                _ => return Some(v),
            }
        }
    }
    fn unary(&mut self) -> Option<f64> {
        if self.peek() == Some('-') {
            self.i += 1;
            return Some(-self.unary()?);
        }
        let mut v = self.atom()?;
        loop {
            match self.peek() {
                Some('°') => {
                    self.i += 1;
                    v = v.to_radians();
                }
                Some('²') => {
                    self.i += 1;
                    v *= v;
                }
                Some('^') => {
                    self.i += 1;
                    let e = self.atom()?;
                    v = v.powf(e);
                }
                _ => return Some(v),
            }
        }
    }
    fn atom(&mut self) -> Option<f64> {
        let c = self.peek()?;
        if c == '(' {
            self.i += 1;
            let v = self.sum()?;
            if self.peek() != Some(')') {
                return None;
            }
            self.i += 1;
            return Some(v);
        }
        if c == '√' {
            self.i += 1;
            return Some(self.atom()?.sqrt());
        }
        if c.is_ascii_digit() {
            let start = self.i;
            while self.peek().is_some_and(|c| c.is_ascii_digit() || c == '.') {
                self.i += 1;
            }
            let s: String = self.t[start..self.i].iter().collect();
            return s.parse().ok();
        }
        if c == 'π' {
            self.i += 1;
            return Some(PI);
        }
        if c.is_alphabetic() {
            let start = self.i;
            while self.peek().is_some_and(|c| c.is_alphanumeric() || c == '_') {
                self.i += 1;
            }
            let s: String = self.t[start..self.i].iter().collect();
            return self.env.get(&s).copied();
        }
        None
    }
}

/// What the witness check concluded.
enum WitnessCheck {
    /// The witness is a point of the domain where the claim fails.
    Good,
    /// A form this test does not read.
    Skipped(String),
    Bad(String),
}

/// Reads a witness into a point and checks it (see the module's documentation).
fn check_witness(case: &Case, claim: &(Poly, Rel, Poly), w: &Witness) -> WitnessCheck {
    let empty = BTreeMap::new();
    let mut plain: BTreeMap<String, f64> = BTreeMap::new();
    // (function is cos, argument source, value)
    let mut trig: Vec<(bool, String, f64)> = Vec::new();
    for (k, v) in &w.point {
        let key = k.trim();
        let trig_of = |f: &str| {
            key.strip_prefix(f).map(|rest| {
                let rest = rest.trim();
                rest.strip_prefix('(')
                    .and_then(|r| r.strip_suffix(')'))
                    .unwrap_or(rest)
                    .to_string()
            })
        };
        if let Some(arg) = trig_of("cos") {
            let Some(x) = value(v, &empty) else {
                return WitnessCheck::Skipped(format!("{k} = {v}"));
            };
            trig.push((true, arg, x));
        } else if let Some(arg) = trig_of("sin") {
            let Some(x) = value(v, &empty) else {
                return WitnessCheck::Skipped(format!("{k} = {v}"));
            };
            trig.push((false, arg, x));
        } else if key.chars().all(|c| c.is_alphanumeric() || c == '_') {
            match value(v, &empty) {
                Some(x) => {
                    plain.insert(key.to_string(), x);
                }
                // The angle θ shown rounded in degrees beside its cosine and sine.
                None if key == "θ" && v.contains('…') => {}
                None => return WitnessCheck::Skipped(format!("{k} = {v}")),
            }
        }
        // Other keys (`t·π`) are derived values shown for reading.
    }
    if let Some(&p) = plain.get("π") {
        if (p - PI).abs() > 1e-9 {
            return WitnessCheck::Bad(format!("π = {p} at the witness"));
        }
    }
    let mut pt = Pt::default();
    let mut missing = Vec::new();
    for (v, _) in &case.vars {
        match plain.get(*v) {
            Some(&x) => {
                pt.vars.insert(v, x);
            }
            None => {
                // A coordinate the witness leaves out: only allowed if the claim does not use it.
                let used = [&claim.0, &claim.2].iter().any(|p| {
                    p.0.iter().any(|(_, atoms)| {
                        atoms.iter().any(|a| {
                            matches!(a, Atom::Var(n) if n == v)
                                || (*v == "t" && matches!(a, Atom::Scaled(..)))
                        })
                    })
                });
                if used {
                    return WitnessCheck::Skipped(format!("the witness leaves out {v}"));
                }
                missing.push(*v);
            }
        }
    }
    if !missing.is_empty() {
        // Any values that satisfy the assumptions will do: search the samples for some.
        let mut rng = Rng(7);
        let found = case.samples(&mut rng).into_iter().find(|(p, _)| {
            let mut q = pt.clone();
            for v in &missing {
                q.vars.insert(v, p.vars[v]);
            }
            case.satisfies(&q, 0.0)
        });
        let Some((p, _)) = found else {
            return WitnessCheck::Skipped(format!("no values of {missing:?} found"));
        };
        for v in &missing {
            pt.vars.insert(v, p.vars[v]);
        }
    }
    if case.quat {
        let names = ["q_w", "q_x", "q_y", "q_z"];
        let mut missing = Vec::new();
        for (i, n) in names.iter().enumerate() {
            match plain.get(*n) {
                Some(&x) => pt.q[i] = x,
                None => missing.push(i),
            }
        }
        let s: f64 = pt.q.iter().map(|a| a * a).sum();
        match missing.len() {
            0 => {
                if (s - 1.0).abs() > 1e-9 {
                    return WitnessCheck::Bad(format!("|q|² = {s} at the witness"));
                }
            }
            1 => {
                if s > 1.0 + 1e-9 {
                    return WitnessCheck::Bad(format!("|q|² ≥ {s} at the witness"));
                }
                // Both completions must fail.
                let r = (1.0 - s).max(0.0).sqrt();
                for sign in [1.0, -1.0] {
                    let mut p = pt.clone();
                    p.q[missing[0]] = sign * r;
                    let d = claim.0.eval(&p) - claim.2.eval(&p);
                    if !fails_at_witness(claim.1, d) {
                        return WitnessCheck::Bad(format!(
                            "the claim holds at the completion {} = {}",
                            names[missing[0]],
                            sign * r
                        ));
                    }
                }
            }
            _ => return WitnessCheck::Skipped("the witness leaves out two components".into()),
        }
    }
    if let Some(range) = &case.theta {
        // θ as a number, if given; else from the cosine and sine of its base.
        let mut env = BTreeMap::new();
        env.insert("π".to_string(), PI);
        let theta_trig: Vec<&(bool, String, f64)> =
            trig.iter().filter(|(_, a, _)| a.contains('θ')).collect();
        let mut theta = plain.get("θ").copied();
        if theta.is_none() {
            // The base θ/d of the largest d.
            let mut best: Option<(f64, f64, f64)> = None; // (d, cos, sin)
            for (cos, arg, x) in &theta_trig {
                let d = if arg == "θ" {
                    1.0
                } else if let Some(den) = arg.strip_prefix("θ/") {
                    match den.parse::<f64>() {
                        Ok(d) => d,
                        Err(_) => return WitnessCheck::Skipped(format!("the argument {arg}")),
                    }
                } else {
                    return WitnessCheck::Skipped(format!("the argument {arg}"));
                };
                let _ = (cos, x);
                if best.is_none_or(|b| d > b.0) {
                    best = Some((d, f64::NAN, f64::NAN));
                }
            }
            if let Some((d, _, _)) = best {
                let arg = if d == 1.0 {
                    "θ".to_string()
                } else {
                    format!("θ/{d}")
                };
                let c = theta_trig
                    .iter()
                    .find(|(cos, a, _)| *cos && *a == arg)
                    .map(|t| t.2);
                let s = theta_trig
                    .iter()
                    .find(|(cos, a, _)| !*cos && *a == arg)
                    .map(|t| t.2);
                let (Some(c), Some(s)) = (c, s) else {
                    return WitnessCheck::Skipped(format!("only one of cos, sin of {arg}"));
                };
                if (c * c + s * s - 1.0).abs() > 1e-9 {
                    return WitnessCheck::Bad(format!("cos² + sin² of {arg} is not 1"));
                }
                let phi = s.atan2(c).to_degrees() * d;
                // Lift into the range, modulo 360° d.
                let period = 360.0 * d;
                let found = (-4..=4)
                    .map(|k| phi + k as f64 * period)
                    .find(|t| range.contains(*t, 1e-9));
                match found {
                    Some(t) => theta = Some(t.to_radians()),
                    None => {
                        return WitnessCheck::Bad(format!(
                        "the angle {phi}° (modulo {period}°) of the witness is outside the range"
                    ))
                    }
                }
            }
        }
        let Some(theta) = theta else {
            let used = [&claim.0, &claim.2].iter().any(|p| {
                p.0.iter()
                    .any(|(_, a)| a.iter().any(|a| matches!(a, Atom::Theta | Atom::Trig(..))))
            });
            if used {
                return WitnessCheck::Skipped("the witness leaves out θ".into());
            }
            // Any angle of the range will do: take its middle.
            let lo = range.lo.map_or(-180.0, |(a, _)| a);
            let hi = range.hi.map_or(lo + 360.0, |(b, _)| b);
            pt.theta = ((lo + hi) / 2.0).to_radians();
            return finish(case, claim, pt);
        };
        if !range.contains(theta.to_degrees(), 1e-9) {
            return WitnessCheck::Bad(format!(
                "θ = {}° at the witness, outside the range",
                theta.to_degrees()
            ));
        }
        pt.theta = theta;
        env.insert("θ".to_string(), theta);
        for (cos, arg, x) in &theta_trig {
            let Some(a) = value(arg, &env) else {
                return WitnessCheck::Skipped(format!("the argument {arg}"));
            };
            let want = if *cos { a.cos() } else { a.sin() };
            if (want - x).abs() > 1e-9 {
                return WitnessCheck::Bad(format!(
                    "{}({arg}) = {x} at the witness, but θ = {}° there",
                    if *cos { "cos" } else { "sin" },
                    theta.to_degrees()
                ));
            }
        }
    }
    // Scaled angles: their cosine and sine must be those of t times the angle.
    let mut env: BTreeMap<String, f64> = pt.vars.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    env.insert("π".to_string(), PI);
    for (cos, arg, x) in trig.iter().filter(|(_, a, _)| a.contains('t')) {
        let Some(a) = value(arg, &env) else {
            return WitnessCheck::Skipped(format!("the argument {arg}"));
        };
        let want = if *cos { a.cos() } else { a.sin() };
        if (want - x).abs() > 1e-9 {
            return WitnessCheck::Bad(format!(
                "{}({arg}) = {x} at the witness, but t = {:?} there",
                if *cos { "cos" } else { "sin" },
                pt.vars.get("t")
            ));
        }
    }
    finish(case, claim, pt)
}

fn finish(case: &Case, claim: &(Poly, Rel, Poly), pt: Pt) -> WitnessCheck {
    if !case.satisfies(&pt, 0.0) {
        return WitnessCheck::Bad(format!("the witness {pt:?} fails an assumption"));
    }
    let d = claim.0.eval(&pt) - claim.2.eval(&pt);
    if case.quat {
        // Checked at the completions above when a component was left out.
        let s: f64 = pt.q.iter().map(|a| a * a).sum();
        if (s - 1.0).abs() > 1e-9 {
            return WitnessCheck::Good;
        }
    }
    if fails_at_witness(claim.1, d) {
        WitnessCheck::Good
    } else {
        WitnessCheck::Bad(format!("the claim holds at the witness (lhs - rhs = {d})"))
    }
}

// ---------------------------------------------------------------------------------------------
// The run.
// ---------------------------------------------------------------------------------------------

#[derive(Default)]
struct Counts {
    files: AtomicUsize,
    steps: AtomicUsize,
    verified: AtomicUsize,
    refuted: AtomicUsize,
    error: AtomicUsize,
    witnesses: AtomicUsize,
    skipped: AtomicUsize,
    parse_errors: AtomicUsize,
    assumption_errors: AtomicUsize,
    known: AtomicUsize,
}

fn bump(a: &AtomicUsize) {
    a.fetch_add(1, Ordering::Relaxed);
}

fn describe(step: &StepTrace) -> String {
    format!(
        "line {} `{} {} {}`: {} ({}){}",
        step.line,
        step.lhs,
        step.relation,
        step.rhs,
        step.verdict.as_str(),
        step.message,
        step.witness
            .as_ref()
            .map(|w| format!("\n  witness {:?}", w.point))
            .unwrap_or_default()
    )
}

/// Checks one case; the failures found, as messages.
fn run_case(case: &Case, seed: u64, counts: &Counts) -> Vec<String> {
    let text = case.text();
    let trace = check_source("order-soundness.proof", &text);
    bump(&counts.files);
    let mut failures = Vec::new();
    if !trace.syntax_errors.is_empty() {
        bump(&counts.parse_errors);
        failures.push(format!(
            "the generator wrote a file that does not parse:\n{text}{:?}",
            trace.syntax_errors
        ));
        return failures;
    }
    let steps: Vec<&StepTrace> = trace
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Step(s) => Some(s),
            _ => None,
        })
        .collect();
    // The claims are the last lines; an assumption that contradicts the others is an error
    // step on its own line (the generator may write an empty domain).
    let first_claim = text.lines().count() - case.claims.len() + 1;
    let (steps, others): (Vec<&StepTrace>, Vec<&StepTrace>) =
        steps.into_iter().partition(|s| s.line >= first_claim);
    for s in others {
        bump(&counts.assumption_errors);
        if s.verdict != Verdict::Error {
            failures.push(format!(
                "an assumption line has a verdict:\n{text}{}",
                describe(s)
            ));
        }
    }
    if steps.len() != case.claims.len() {
        failures.push(format!(
            "{} steps for {} claims in\n{text}",
            steps.len(),
            case.claims.len()
        ));
        return failures;
    }
    let mut rng = Rng(seed ^ 0x5EED);
    let samples = case.samples(&mut rng);
    for (step, claim) in steps.iter().zip(&case.claims) {
        bump(&counts.steps);
        match step.verdict {
            Verdict::Verified => {
                bump(&counts.verified);
                for (p, exact) in &samples {
                    let d = claim.0.eval(p) - claim.2.eval(p);
                    if fails(claim.1, d, *exact) {
                        failures.push(format!(
                            "verified, but the claim fails at {p:?} (lhs - rhs = {d}, exact point: {exact}):\n{text}{}",
                            describe(step)
                        ));
                        break;
                    }
                }
            }
            Verdict::Refuted => {
                bump(&counts.refuted);
                let Some(w) = &step.witness else {
                    failures.push(format!(
                        "refuted without a witness:\n{text}{}",
                        describe(step)
                    ));
                    continue;
                };
                match check_witness(case, claim, w) {
                    WitnessCheck::Good => bump(&counts.witnesses),
                    WitnessCheck::Skipped(why) => {
                        bump(&counts.skipped);
                        if std::env::var("QUATLAB_ORDER_SKIPPED").is_ok() {
                            eprintln!("skipped witness ({why}):\n{text}{}", describe(step));
                        }
                    }
                    WitnessCheck::Bad(why) => failures.push(format!(
                        "refuted with a bad witness: {why}:\n{text}{}",
                        describe(step)
                    )),
                }
            }
            Verdict::Error => bump(&counts.error),
            other => failures.push(format!(
                "verdict {} for a claim:\n{text}{}",
                other.as_str(),
                describe(step)
            )),
        }
    }
    failures
}

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn order_verdicts_agree_with_our_own_evaluation() {
    let cases = env_usize("QUATLAB_ORDER_CASES", 2000);
    let seed = env_usize("QUATLAB_ORDER_SEED", 20261224) as u64;
    let mut rng = Rng(seed);
    let generated: Vec<(Case, u64)> = (0..cases)
        .map(|_| (gen_case(&mut rng), rng.next()))
        .collect();
    let counts = Counts::default();
    let failures: Mutex<Vec<(&'static str, String)>> = Mutex::new(Vec::new());
    let next = AtomicUsize::new(0);
    let start = std::time::Instant::now();
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some((case, seed)) = generated.get(i) else {
                    break;
                };
                let t = std::time::Instant::now();
                // A statement that is undecided ends by its work budget; the clock limit is
                // lowered here only to keep the run short on a busy machine (an `error` is
                // always allowed).
                let limits = quatlab::budget::Limits {
                    max_time: std::time::Duration::from_millis(250),
                    ..quatlab::budget::limits()
                };
                let f = quatlab::budget::with_limits(limits, || run_case(case, *seed, &counts));
                if std::env::var("QUATLAB_ORDER_SLOW").is_ok() && t.elapsed().as_millis() > 200 {
                    eprintln!("slow case ({:?}):\n{}", t.elapsed(), case.text());
                }
                if !f.is_empty() {
                    let mut all = failures.lock().unwrap_or_else(|e| e.into_inner());
                    all.extend(f.into_iter().map(|m| (case.family, m)));
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap_or_else(|e| e.into_inner());
    let mut by_family: BTreeMap<&str, usize> = BTreeMap::new();
    for (fam, _) in &failures {
        *by_family.entry(fam).or_default() += 1;
    }
    let (known, fatal): (Vec<_>, Vec<_>) = failures
        .iter()
        .partition(|(fam, msg)| KNOWN_FAILING.contains(fam) && !msg.contains("does not parse"));
    counts.known.store(known.len(), Ordering::Relaxed);
    // The first two of each family.
    let mut shown: BTreeMap<&str, usize> = BTreeMap::new();
    for (fam, msg) in &known {
        let n = shown.entry(fam).or_default();
        *n += 1;
        if *n <= 2 {
            eprintln!("known failure [{fam}]: {msg}\n");
        }
    }
    for (fam, msg) in fatal.iter().take(10) {
        eprintln!("FAILURE [{fam}]: {msg}\n");
    }
    let c = |a: &AtomicUsize| a.load(Ordering::Relaxed);
    eprintln!(
        "order soundness: {} files, {} steps in {:?}: {} verified, {} refuted, {} error; \
         witnesses checked {}, skipped {}; parse errors {}; assumption errors {}; failures by family {:?} \
         ({} in the known-failing families {:?})",
        c(&counts.files),
        c(&counts.steps),
        start.elapsed(),
        c(&counts.verified),
        c(&counts.refuted),
        c(&counts.error),
        c(&counts.witnesses),
        c(&counts.skipped),
        c(&counts.parse_errors),
        c(&counts.assumption_errors),
        by_family,
        c(&counts.known),
        KNOWN_FAILING
    );
    assert_eq!(
        c(&counts.parse_errors),
        0,
        "the generator wrote files that do not parse"
    );
    assert!(c(&counts.files) >= 2000.min(cases));
    assert!(
        c(&counts.verified) > 0 && c(&counts.refuted) > 0,
        "both verdicts must occur"
    );
    assert!(fatal.is_empty(), "{} failures (see above)", fatal.len());
}
