//! Generators, their relations, and the normal form modulo those relations.
//!
//! Every generator that has a relation has one of the form `g² = r`, where `r` mentions only
//! generators created before `g`. Reducing every `g²` by its rule, from the last generator down,
//! gives a unique normal form that is multilinear in the eliminated generators (the leading
//! monomials `g²` are pairwise coprime, so the relations form a Gröbner basis).
//!
//! **Invariant (soundness):** the quotient ring stays an integral domain except for sign
//! generators `σ² = 1`, which the decision procedures eliminate by substituting `±1`. A square
//! root whose radicand is already a square in the current ring never creates a generator.

use super::coeff::Q;
use super::cyclo;
use super::poly::{Poly, PolyError, Var};
use crate::budget::{self, Exceeded};
use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};
use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt;

/// The most generators one context may hold.
pub const MAX_GENERATORS: usize = 128;
/// The most numeric radicals a tower may hold.
pub const MAX_RADICALS: usize = 16;
/// The most recursive steps of one square-root search in a tower.
pub const SQRT_SEARCH_BUDGET: usize = 1 << 15;
/// The most terms of a radicand whose square root is searched for.
pub const MAX_SQRT_TERMS: usize = 2000;
/// The most term operations (products of terms weighted by coefficient size) one statement
/// may perform: a blow-up becomes an error after a few seconds instead of running on.
pub const WORK_LIMIT: u64 = 200_000_000;

/// The cost of `a · b` in term operations, weighted by the size of the coefficients (a product
/// of two big integers of k words each costs about k² word products).
pub fn mul_cost(a: &Poly, b: &Poly) -> u64 {
    let words = |p: &Poly| -> u64 {
        p.coeffs()
            .iter()
            .map(|c| match c {
                Q::Small(..) => 1,
                // Big-integer arithmetic costs far more than the inline fast path.
                Q::Big(r) => 8 * (1 + (r.numer().bits() + r.denom().bits()) / 64),
            })
            .max()
            .unwrap_or(1)
    };
    let terms = (a.len() as u64).saturating_mul(b.len() as u64);
    terms.saturating_mul(words(a).saturating_mul(words(b)))
}

/// What a generator stands for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GenKind {
    /// A free real symbol (a component of a declared scalar, vector or quaternion).
    Free,
    /// `cos(θ/d)` of an angle's base; free.
    Cos {
        /// The angle's name.
        angle: String,
        /// The base denominator `d`.
        den: u32,
    },
    /// `sin(θ/d)`, with `s² = 1 - c²`.
    Sin {
        /// The angle's name.
        angle: String,
        /// The base denominator `d`.
        den: u32,
        /// The matching cosine generator.
        cos: Var,
    },
    /// The last component of a unit vector or quaternion, with `x_n² = 1 - x_1² - …`.
    Unit {
        /// The other components of the same unit constraint.
        others: Vec<Var>,
    },
    /// A positive square root of a number (its radicand involves only earlier radicals).
    NumRadical,
    /// A non-negative square root of a symbolic value that is not a square.
    SymRadical,
    /// An unknown sign `σ` with `σ² = 1`, from the square root of a symbolic perfect square.
    Sign,
    /// An angle used as a plain real number (independent of its cosine and sine).
    AngleValue {
        /// The angle's name.
        angle: String,
    },
    /// `c = cos(2π/n)`, with the relation `c^deg = r(c)` of its minimal polynomial
    /// (`deg = φ(n)/2`); the generator of the real cyclotomic field of a statement whose
    /// angles are not all multiples of 3° and their halvings (see [`super::cyclo`]).
    Cyclo {
        /// The field's `N` (a multiple of 4).
        n: u64,
        /// The degree of the relation.
        deg: u32,
    },
}

/// The degree of the leading power in generator `g`'s relation: 2 for `g² = r`, `φ(N)/2` for
/// the cyclotomic generator.
fn rel_degree(g: &Gen) -> u32 {
    match g.kind {
        GenKind::Cyclo { deg, .. } => deg,
        _ => 2,
    }
}

/// One generator.
#[derive(Clone, Debug)]
pub struct Gen {
    /// The display name.
    pub name: String,
    /// What it stands for.
    pub kind: GenKind,
    /// `Some(r)` for the relation `g² = r` (`g^d = r` for the cyclotomic generator).
    pub rel: Option<Poly>,
}

/// Errors of exact arithmetic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ExactError {
    /// A polynomial limit.
    Limit(PolyError),
    /// Too many generators or radicals.
    TooManyGenerators,
    /// Division by a value that is exactly zero.
    DivisionByZero,
    /// The square root of a negative number.
    NegativeSqrt(String),
    /// An angle whose sine and cosine are not expressible by square roots here.
    UnsupportedAngle(String),
    /// The sign of a number could not be decided within the precision limit.
    SignUndecided,
    /// A denominator that vanishes for one choice of an unknown sign.
    SignDependentDenominator,
    /// The statement exceeds its memory limit (in bytes; see [`crate::budget`]).
    MemoryLimit(u64),
    /// The statement exceeds its time limit.
    TimeLimit(std::time::Duration),
    /// Anything else, with a message.
    Other(String),
}

impl fmt::Display for ExactError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExactError::Limit(e) => write!(f, "{e}"),
            ExactError::TooManyGenerators => {
                write!(f, "too many symbols and radicals in one context")
            }
            ExactError::DivisionByZero => write!(f, "division by zero"),
            ExactError::NegativeSqrt(s) => write!(f, "square root of a negative number: {s}"),
            ExactError::UnsupportedAngle(s) => write!(f, "{s}"),
            ExactError::SignUndecided => write!(f, "the sign of a number could not be decided"),
            ExactError::SignDependentDenominator => {
                write!(
                    f,
                    "a denominator vanishes for one choice of an unknown sign"
                )
            }
            ExactError::MemoryLimit(b) => write!(f, "{}", Exceeded::Memory(*b)),
            ExactError::TimeLimit(t) => write!(f, "{}", Exceeded::Time(*t)),
            ExactError::Other(s) => write!(f, "{s}"),
        }
    }
}

impl From<PolyError> for ExactError {
    fn from(e: PolyError) -> Self {
        match e {
            PolyError::Budget(x) => x.into(),
            e => ExactError::Limit(e),
        }
    }
}

impl From<Exceeded> for ExactError {
    fn from(e: Exceeded) -> Self {
        match e {
            Exceeded::Memory(b) => ExactError::MemoryLimit(b),
            Exceeded::Time(t) => ExactError::TimeLimit(t),
        }
    }
}

/// A result of exact arithmetic.
pub type XResult<T> = Result<T, ExactError>;

/// A context: the generators and relations that polynomials refer to. Generators are only
/// ever appended, so a polynomial stays meaningful for the life of its context.
#[derive(Default)]
pub struct Ctx {
    data: RefCell<CtxData>,
    /// Term operations performed so far, against [`WORK_LIMIT`]; shared with forks, so that
    /// evaluating at witness points counts against the same budget.
    work: std::rc::Rc<std::cell::Cell<u64>>,
    /// A scratch copy for evaluating at points (see [`Ctx::fork`]).
    point_mode: bool,
    /// Large products already computed; shared with forks.
    products: std::rc::Rc<RefCell<ProductCache>>,
    /// The statement this context started last ([`Ctx::reset_work`]); it ends when the
    /// context is dropped, so that nothing computed after the checker is done runs against a
    /// statement's deadline.
    statement: std::cell::Cell<u64>,
}

impl Drop for Ctx {
    fn drop(&mut self) {
        if !self.point_mode {
            budget::end_statement(self.statement.get());
        }
    }
}

/// The least cost (see [`mul_cost`]) of a product worth remembering.
const CACHE_MIN_COST: u64 = 1 << 16;
/// The most bytes of operands and products the product cache of a context holds.
const CACHE_MAX_BYTES: usize = 64 << 20;

/// Products of large polynomials already computed, before reduction (so that they stay valid
/// whatever relations are imposed later). A `let` is evaluated again wherever it is used, so
/// the same large products recur; remembering them keeps a definition built by repeated
/// doubling from costing its full price at every use. Each product is still charged in full,
/// so the work count, and with it every trace, is the same as without the cache.
#[derive(Default)]
struct ProductCache {
    map: HashMap<(Poly, Poly), Poly>,
    order: std::collections::VecDeque<(Poly, Poly)>,
    bytes: usize,
}

impl ProductCache {
    fn get(&self, a: &Poly, b: &Poly) -> Option<Poly> {
        // The key is built from cheap clones (shared storage).
        self.map.get(&(a.clone(), b.clone())).cloned()
    }

    fn insert(&mut self, a: &Poly, b: &Poly, p: &Poly) {
        let size = a.approx_bytes() + b.approx_bytes() + p.approx_bytes();
        if size > CACHE_MAX_BYTES / 4 {
            return;
        }
        while self.bytes + size > CACHE_MAX_BYTES {
            let Some(k) = self.order.pop_front() else {
                break;
            };
            if let Some(v) = self.map.remove(&k) {
                let freed = k.0.approx_bytes() + k.1.approx_bytes() + v.approx_bytes();
                self.bytes = self.bytes.saturating_sub(freed);
            }
        }
        let key = (a.clone(), b.clone());
        if self.map.insert(key.clone(), p.clone()).is_none() {
            self.order.push_back(key);
            self.bytes += size;
        }
    }
}

#[derive(Default, Clone)]
struct CtxData {
    gens: Vec<Gen>,
    by_name: HashMap<String, Var>,
    radicals: HashMap<Poly, Var>,
    signs: HashMap<Poly, Var>,
    /// For each sign generator σ: the value `r` (and the denominator `d`, if any) such that
    /// the principal root it stands for is `|r / d|`, so that σ = sign(r / d) at a point.
    sign_roots: HashMap<Var, (Poly, Option<Poly>)>,
    /// The cyclotomic generator, its `N` and the minimal polynomial of `cos(2π/N)`.
    cyclo: Option<(Var, u64, std::rc::Rc<cyclo::UPoly>)>,
}

impl fmt::Debug for Ctx {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Ctx({} generators)", self.data.borrow().gens.len())
    }
}

impl Ctx {
    /// An empty context.
    pub fn new() -> Ctx {
        Ctx::default()
    }

    /// A scratch copy for evaluating at a point: the numeric radicals that the point's values
    /// need are added to the copy, never to the context the claims are decided in. At a point
    /// every value is a number, so only the numeric tower (a field) matters there.
    pub fn fork(&self) -> Ctx {
        Ctx {
            data: RefCell::new(self.data.borrow().clone()),
            work: self.work.clone(),
            point_mode: true,
            products: self.products.clone(),
            statement: std::cell::Cell::new(0),
        }
    }

    /// A copy for deciding one statement: generators that the statement adjoins (radicals,
    /// signs, angle bases) stay in the copy, so that one statement never changes how another
    /// is decided. Unlike [`Ctx::fork`] it is not a point context.
    pub fn child(&self) -> Ctx {
        Ctx {
            data: RefCell::new(self.data.borrow().clone()),
            work: self.work.clone(),
            point_mode: self.point_mode,
            // Products are pure polynomial arithmetic, whatever the generators stand for, so
            // the memo of large ones may serve every statement of the section.
            products: self.products.clone(),
            statement: std::cell::Cell::new(0),
        }
    }

    /// The number of generators.
    pub fn len(&self) -> usize {
        self.data.borrow().gens.len()
    }

    /// Whether there are no generators.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A copy of generator `v`.
    pub fn gen(&self, v: Var) -> Option<Gen> {
        self.data.borrow().gens.get(v as usize).cloned()
    }

    /// All generators.
    pub fn gens(&self) -> Vec<Gen> {
        self.data.borrow().gens.clone()
    }

    /// The generator with a given display name.
    pub fn lookup(&self, name: &str) -> Option<Var> {
        self.data.borrow().by_name.get(name).copied()
    }

    fn push(&self, g: Gen) -> XResult<Var> {
        let mut d = self.data.borrow_mut();
        if d.gens.len() >= MAX_GENERATORS {
            return Err(ExactError::TooManyGenerators);
        }
        let v = d.gens.len() as Var;
        d.by_name.entry(g.name.clone()).or_insert(v);
        d.gens.push(g);
        Ok(v)
    }

    /// A new free symbol (or the existing one of that name).
    pub fn free(&self, name: &str) -> XResult<Var> {
        if let Some(v) = self.lookup(name) {
            return Ok(v);
        }
        self.push(Gen {
            name: name.to_string(),
            kind: GenKind::Free,
            rel: None,
        })
    }

    /// A new real value standing for an angle used outside trigonometry.
    pub fn angle_value(&self, angle: &str) -> XResult<Var> {
        if let Some(v) = self.lookup(angle) {
            return Ok(v);
        }
        self.push(Gen {
            name: angle.to_string(),
            kind: GenKind::AngleValue {
                angle: angle.to_string(),
            },
            rel: None,
        })
    }

    /// The cosine and sine generators of `angle/den` (created on first use).
    pub fn angle_base(&self, angle: &str, den: u32) -> XResult<(Var, Var)> {
        let cname = base_name("cos", angle, den);
        let sname = base_name("sin", angle, den);
        if let (Some(c), Some(s)) = (self.lookup(&cname), self.lookup(&sname)) {
            return Ok((c, s));
        }
        let c = self.push(Gen {
            name: cname,
            kind: GenKind::Cos {
                angle: angle.to_string(),
                den,
            },
            rel: None,
        })?;
        let rel = Poly::one().sub(&Poly::var(c).pow(2)?);
        let s = self.push(Gen {
            name: sname,
            kind: GenKind::Sin {
                angle: angle.to_string(),
                den,
                cos: c,
            },
            rel: Some(rel),
        })?;
        Ok((c, s))
    }

    /// The cyclotomic generator `c = cos(2π/N)`, its `N` and the minimal polynomial of `c`,
    /// if the context has one.
    pub fn cyclo(&self) -> Option<(Var, u64, std::rc::Rc<cyclo::UPoly>)> {
        self.data.borrow().cyclo.clone()
    }

    /// Adjoins `c = cos(2π/n)` (`4 | n`) with its minimal polynomial. A context has at most
    /// one such generator, and it must come before every numeric radical (a radical adjoined
    /// below it might lie in the field, which would give the ring zero divisors); otherwise
    /// this is an error.
    pub fn adjoin_cyclo(&self, n: u64) -> XResult<Var> {
        if let Some((v, m, _)) = self.cyclo() {
            if m == n {
                return Ok(v);
            }
            return Err(ExactError::UnsupportedAngle(format!(
                "this statement's exact numbers lie in ℚ(cos(2π/{m})), which does not hold the cosines of the angles of one {n}-th of a turn; write every angle of the statement out in it"
            )));
        }
        if n < 4 || !n.is_multiple_of(4) {
            return Err(ExactError::Other(format!(
                "internal: cyclotomic field of order {n}"
            )));
        }
        let deg = cyclo::euler_phi(n) / 2;
        if deg > cyclo::MAX_DEGREE {
            return Err(ExactError::UnsupportedAngle(format!(
                "the angles of this statement need the field ℚ(cos(2π/{n})) of degree {deg}; at most degree {} is supported (φ(N)/2 for angles of 1/N of a turn)",
                cyclo::MAX_DEGREE
            )));
        }
        if self
            .data
            .borrow()
            .gens
            .iter()
            .any(|g| g.kind == GenKind::NumRadical)
        {
            return Err(ExactError::UnsupportedAngle(
                "this angle needs the cyclotomic field, but square roots of numbers were taken before it in the statement; write the angle out in the statement".into(),
            ));
        }
        let m = cyclo::cos_min_poly(n);
        let d = m.len() - 1;
        let tmp_var = self.len() as Var;
        // c^d = -(m_0 + m_1 c + … + m_{d-1} c^{d-1}).
        let lower: Vec<Q> = m[..d].iter().map(|c| c.neg()).collect();
        let rel = upoly_to_poly(&lower, tmp_var)?;
        let turn = num_rational::BigRational::new(BigInt::from(360), BigInt::from(n));
        let v = self.push(Gen {
            name: format!("cos({})", show_turn(&turn, 1)),
            kind: GenKind::Cyclo { n, deg: d as u32 },
            rel: Some(rel),
        })?;
        self.data.borrow_mut().cyclo = Some((v, n, std::rc::Rc::new(m)));
        Ok(v)
    }

    /// `cos(2πk/N)` in the cyclotomic field (`T_k(c)`).
    pub fn cyclo_cos(&self, k: i64) -> XResult<Poly> {
        let Some((v, n, m)) = self.cyclo() else {
            return Err(ExactError::Other("internal: no cyclotomic field".into()));
        };
        let n = n as i64;
        let mut k = k.rem_euclid(n);
        if k > n / 2 {
            k = n - k;
        }
        self.charge(m.len() as u64 * k as u64)?;
        upoly_to_poly(&cyclo::chebyshev(k as u64, &m), v)
    }

    /// The minimal polynomial over ℚ of a number of the cyclotomic field, written in `x`;
    /// `None` when `p` involves anything but the cyclotomic generator.
    pub fn minimal_polynomial(&self, p: &Poly) -> Option<String> {
        let (v, _, m) = self.cyclo()?;
        if !p.contains(v) {
            return None;
        }
        let u = poly_to_upoly(p, v)?;
        let mp = cyclo::element_min_poly(&u, &m);
        if mp.is_empty() {
            return None;
        }
        // Integer coefficients: scale by the common denominator and the content.
        let mut den = BigInt::one();
        for c in &mp {
            den = Q::lcm_denoms(&den, &c.denom());
        }
        let k = Q::from_big(num_rational::BigRational::from_integer(den));
        let ints: Vec<Q> = mp.iter().map(|c| c.mul(&k)).collect();
        let mut g = BigInt::zero();
        for c in &ints {
            g = num_integer::Integer::gcd(&g, &c.numer());
        }
        let g = Q::from_big(num_rational::BigRational::from_integer(g));
        let x = self.len() as Var;
        let terms: Vec<(Q, String)> = ints
            .iter()
            .enumerate()
            .rev()
            .filter(|(_, c)| !c.is_zero())
            .map(|(e, c)| {
                let body = match e {
                    0 => String::new(),
                    1 => "x".to_string(),
                    2 => "x²".to_string(),
                    3 => "x³".to_string(),
                    _ => format!("x^{e}"),
                };
                (c.div(&g).unwrap_or_else(|| c.clone()), body)
            })
            .collect();
        let _ = x;
        Some(format_terms(&terms))
    }

    /// Imposes `Σ v² = 1` on free generators `vars` by eliminating the last one. Returns false
    /// when a generator already has a relation (the constraint is then not imposed).
    pub fn impose_unit(&self, vars: &[Var]) -> XResult<bool> {
        let Some((&last, others)) = vars.split_last() else {
            return Ok(false);
        };
        let mut d = self.data.borrow_mut();
        for v in vars {
            match d.gens.get(*v as usize) {
                Some(g) if g.kind == GenKind::Free => {}
                _ => return Ok(false),
            }
        }
        let mut rel = Poly::one();
        for o in others {
            if *o > last {
                return Ok(false);
            }
            rel = rel.sub(&Poly::var(*o).pow(2)?);
        }
        if let Some(g) = d.gens.get_mut(last as usize) {
            g.kind = GenKind::Unit {
                others: others.to_vec(),
            };
            g.rel = Some(rel);
        }
        Ok(true)
    }

    /// A new unknown sign `σ`.
    pub fn new_sign(&self) -> XResult<Var> {
        let n = self
            .data
            .borrow()
            .gens
            .iter()
            .filter(|g| g.kind == GenKind::Sign)
            .count();
        self.push(Gen {
            name: format!("σ{}", subscript(n + 1)),
            kind: GenKind::Sign,
            rel: Some(Poly::one()),
        })
    }

    /// The unknown sign of the factor `f` (normalised to a positive leading coefficient): the
    /// same factor always gets the same sign generator, because `sign(f)` is one fixed value
    /// however often it is needed.
    fn sign_of_factor(&self, f: &Poly) -> XResult<Var> {
        if let Some(v) = self.data.borrow().signs.get(f) {
            return Ok(*v);
        }
        let v = self.new_sign()?;
        let mut d = self.data.borrow_mut();
        d.signs.insert(f.clone(), v);
        d.sign_roots.insert(v, (f.clone(), None));
        Ok(v)
    }

    /// The sign of `p` wherever `p ≠ 0`, as a product of `±1` and unknown sign generators:
    /// `sign(c · m · r) = sign(c) · Π sign(v)^e · sign(r)` for the constant `c`, the monomial
    /// factor `m = Π v^e` and the rest `r`. A non-negative radical has sign 1, an unknown sign
    /// is its own sign, a number has its exact sign, and a rest that is visibly positive (a
    /// positive constant plus non-negative terms, `x² + 1`) has sign 1; every other factor gets
    /// the one sign generator of that factor. So `|x y| = |x| |y|` and `√((x² + 1)²) = x² + 1`
    /// hold without any unknown sign left over.
    pub fn sign_poly(&self, p: &Poly) -> XResult<Poly> {
        if p.is_zero() {
            return Ok(Poly::one());
        }
        // The monomial factor: the least exponent of each generator over all terms.
        let mut mono: Vec<(Var, u32)> = Vec::new();
        for v in p.vars() {
            let e = p.terms().map(|t| t.exp(v)).min().unwrap_or(0);
            if e > 0 {
                mono.push((v, e));
            }
        }
        let rest = if mono.is_empty() {
            p.clone()
        } else {
            p.div_exact(&Poly::monomial(Q::ONE, &mono)?)
                .unwrap_or_else(|| p.clone())
        };
        let mut out = Poly::one();
        for (v, e) in mono {
            if e % 2 == 0 {
                continue;
            }
            let kind = self.gen(v).map(|g| g.kind);
            match kind {
                Some(GenKind::NumRadical | GenKind::SymRadical | GenKind::Cyclo { .. }) => {}
                Some(GenKind::Sign) => out = self.mul(&out, &Poly::var(v))?,
                _ => {
                    let s = self.sign_of_factor(&Poly::var(v))?;
                    out = self.mul(&out, &Poly::var(s))?;
                }
            }
        }
        // The rest, with a positive leading coefficient.
        let lc = rest.leading().map(|t| t.coeff.clone()).unwrap_or(Q::ONE);
        let rest = match lc.inv() {
            Some(inv) if !rest.is_zero() => rest.scale(&inv),
            _ => rest,
        };
        if lc.signum() < 0 {
            out = out.neg();
        }
        if rest.as_constant().is_some() || self.visibly_positive(&rest) {
            return Ok(out);
        }
        if self.is_numeric(&rest) {
            if self.sign(&rest)? < 0 {
                out = out.neg();
            }
            return Ok(out);
        }
        let s = self.sign_of_factor(&rest)?;
        self.mul(&out, &Poly::var(s))
    }

    /// Whether `p` is positive for every real value of its generators: a positive constant
    /// term and every other term non-negative (a positive coefficient, even powers of real
    /// generators, any powers of non-negative radicals).
    pub fn visibly_positive(&self, p: &Poly) -> bool {
        if p.constant_term().signum() <= 0 {
            return false;
        }
        let d = self.data.borrow();
        p.terms().all(|t| {
            t.coeff.signum() > 0
                && t.vars().iter().all(|(v, e)| {
                    matches!(
                        d.gens.get(*v as usize).map(|g| &g.kind),
                        Some(GenKind::NumRadical | GenKind::SymRadical | GenKind::Cyclo { .. })
                    ) || (e % 2 == 0
                        && !matches!(
                            d.gens.get(*v as usize).map(|g| &g.kind),
                            Some(GenKind::Sign) | None
                        ))
                })
        })
    }

    /// What sign generator `v` is the sign of: `(r, d)` with σ = sign(r / d).
    pub fn sign_root(&self, v: Var) -> Option<(Poly, Option<Poly>)> {
        self.data.borrow().sign_roots.get(&v).cloned()
    }

    /// Reduces `p` to normal form.
    pub fn reduce(&self, p: &Poly) -> XResult<Poly> {
        let d = self.data.borrow();
        if !needs_reduction(&d.gens, p) {
            return Ok(p.clone());
        }
        reduce_with(&d.gens, p.clone())
    }

    /// Reduces an owned `p` to normal form (no copy when it is already reduced).
    pub(crate) fn reduce_owned(&self, p: Poly) -> XResult<Poly> {
        let d = self.data.borrow();
        if !needs_reduction(&d.gens, &p) {
            return Ok(p);
        }
        reduce_with(&d.gens, p)
    }

    /// `a · b` in normal form.
    pub fn mul(&self, a: &Poly, b: &Poly) -> XResult<Poly> {
        let p = self.product(a, b)?;
        self.reduce_owned(p)
    }

    /// `a · b` as polynomials (not reduced), charged against the work limit; large products
    /// are remembered (in a per-context cache of products).
    pub fn product(&self, a: &Poly, b: &Poly) -> XResult<Poly> {
        let cost = mul_cost(a, b);
        self.charge(cost)?;
        if let Some(p) = self.field_product(a, b)? {
            return Ok(p);
        }
        if cost < CACHE_MIN_COST {
            return Ok(a.mul(b)?);
        }
        if let Some(p) = self.products.borrow().get(a, b) {
            return Ok(p);
        }
        let p = a.mul(b)?;
        self.products.borrow_mut().insert(a, b, &p);
        Ok(p)
    }

    /// `a · b` of owned operands as polynomials (not reduced), charged against the work
    /// limit; see [`Ctx::product`].
    pub(crate) fn product_owned(&self, a: Poly, b: Poly) -> XResult<Poly> {
        let cost = mul_cost(&a, &b);
        if cost < CACHE_MIN_COST || a.len() == 1 || b.len() == 1 {
            self.charge(cost)?;
            if let Some(p) = self.field_product(&a, &b)? {
                return Ok(p);
            }
            return Ok(a.mul_owned(b)?);
        }
        self.product(&a, &b)
    }

    /// Starts a new work budget (the checker gives each statement its own), and with it the
    /// statement's memory and time limits on this thread ([`budget::start_statement`]).
    pub fn reset_work(&self) {
        self.work.set(0);
        self.statement.set(budget::start_statement());
    }

    /// The term operations counted so far.
    pub fn work_used(&self) -> u64 {
        self.work.get()
    }

    /// Sets the term operations counted so far: `set_work_used(WORK_LIMIT - n)` leaves a
    /// budget of `n` for a first, cheap attempt, and restoring the earlier count afterwards
    /// gives the rest of the statement its full budget back.
    pub fn set_work_used(&self, n: u64) {
        self.work.set(n);
    }

    /// Counts `n` term operations against [`WORK_LIMIT`], and checks that the statement is
    /// within its memory and time limits.
    pub fn charge(&self, n: u64) -> XResult<()> {
        let w = self.work.get().saturating_add(n);
        self.work.set(w);
        if w > WORK_LIMIT {
            return Err(ExactError::Other(format!(
                "the computation exceeds the work limit of {WORK_LIMIT} term operations"
            )));
        }
        budget::check()?;
        Ok(())
    }

    /// Whether every generator of `p` is a numeric radical (so `p` is a number).
    pub fn is_numeric(&self, p: &Poly) -> bool {
        let d = self.data.borrow();
        p.vars()
            .iter()
            .all(|v| matches!(d.gens.get(*v as usize), Some(g) if matches!(g.kind, GenKind::NumRadical | GenKind::Cyclo { .. })))
    }

    /// The sign generators that occur in `p`.
    pub fn signs_in(&self, p: &Poly) -> Vec<Var> {
        let d = self.data.borrow();
        p.vars()
            .into_iter()
            .filter(|v| matches!(d.gens.get(*v as usize), Some(g) if g.kind == GenKind::Sign))
            .collect()
    }

    /// Substitutes `σ = ±1` for the given sign generators and reduces.
    pub fn assign_signs(&self, p: &Poly, assignment: &[(Var, i64)]) -> XResult<Poly> {
        let q = p.substitute(&|v| {
            assignment
                .iter()
                .find(|(w, _)| *w == v)
                .map(|(_, s)| Poly::int(*s))
        })?;
        self.reduce(&q)
    }

    // ----- the numeric tower -----

    /// The inverse of a nonzero number in the tower.
    pub fn inv_numeric(&self, x: &Poly) -> XResult<Poly> {
        if let Some(c) = x.as_constant() {
            return c
                .inv()
                .map(Poly::constant)
                .ok_or(ExactError::DivisionByZero);
        }
        let Some(beta) = x.max_var() else {
            return Err(ExactError::DivisionByZero);
        };
        if let Some((cv, _, m)) = self.cyclo() {
            if cv == beta {
                let u = poly_to_upoly(x, cv).ok_or(ExactError::DivisionByZero)?;
                self.charge((m.len() * m.len()) as u64)?;
                let inv = cyclo::uinv(&u, &m).ok_or(ExactError::DivisionByZero)?;
                return upoly_to_poly(&inv, cv);
            }
        }
        let b = self.rel_of(beta)?;
        let parts = x.split_var(beta);
        let u = parts.first().cloned().unwrap_or_default();
        let v = parts.get(1).cloned().unwrap_or_default();
        // (u + vβ)(u - vβ) = u² - b v², which lies lower in the tower.
        let n = self.reduce(&u.mul(&u)?.sub(&b.mul(&v.mul(&v)?)?))?;
        if n.is_zero() {
            return Err(ExactError::DivisionByZero);
        }
        let ninv = self.inv_numeric(&n)?;
        let conj = u.sub(&v.mul(&Poly::var(beta))?);
        self.mul(&conj, &ninv)
    }

    fn rel_of(&self, v: Var) -> XResult<Poly> {
        self.gen(v)
            .and_then(|g| g.rel)
            .ok_or_else(|| ExactError::Other("internal: generator without relation".into()))
    }

    /// Exact quotient `u / b` in the ring, when it can be found.
    fn div_in_ring(&self, u: &Poly, b: &Poly) -> XResult<Option<Poly>> {
        if b.is_zero() {
            return Ok(None);
        }
        self.charge(mul_cost(u, b))?;
        if self.is_numeric(b) {
            let bi = self.inv_numeric(b)?;
            return Ok(Some(self.mul(u, &bi)?));
        }
        // A division stopped by a limit is an error, never "does not divide".
        match u.try_div_exact(b)? {
            Some(q) => Ok(Some(self.reduce(&q)?)),
            None => Ok(None),
        }
    }

    /// The eliminated generators (excluding signs) below `limit`, ascending.
    fn tower_levels(&self) -> Vec<(Var, Poly, bool)> {
        let d = self.data.borrow();
        d.gens
            .iter()
            .enumerate()
            .filter_map(|(i, g)| match (&g.kind, &g.rel) {
                (GenKind::Sign | GenKind::Cyclo { .. }, _) => None,
                (k, Some(r)) => Some((i as Var, r.clone(), *k == GenKind::NumRadical)),
                _ => None,
            })
            .collect()
    }

    /// A square root of `x` (normal form) in the current ring, up to sign, if one exists.
    /// Every root returned has been verified by squaring.
    pub fn sqrt_in_ring(&self, x: &Poly) -> XResult<Option<Poly>> {
        // Deciding whether a large polynomial is a square costs about the square of its size;
        // beyond the limit the root is an error, never a guess (a missed square would make
        // zero tests unsound).
        if x.len() > MAX_SQRT_TERMS {
            return Err(ExactError::Other(format!(
                "the square root of a polynomial with {} terms exceeds the limit of {MAX_SQRT_TERMS} terms",
                x.len()
            )));
        }
        self.charge((x.len() as u64).saturating_mul(x.len() as u64))?;
        let numeric = self.is_numeric(x);
        let levels: Vec<(Var, Poly, bool)> = self
            .tower_levels()
            .into_iter()
            .filter(|(_, _, is_num)| !numeric || *is_num)
            .collect();
        let mut budget = SQRT_SEARCH_BUDGET;
        let r = self.sqrt_rec(x, &levels, &mut budget)?;
        if let Some(r) = &r {
            let sq = self.mul(r, r)?;
            if &sq != x {
                return Ok(None);
            }
        }
        Ok(r)
    }

    fn sqrt_rec(
        &self,
        x: &Poly,
        levels: &[(Var, Poly, bool)],
        budget: &mut usize,
    ) -> XResult<Option<Poly>> {
        // Each step squares, divides and takes polynomial roots of polynomials of this size.
        self.charge(
            (x.len() as u64)
                .saturating_mul(x.len() as u64)
                .saturating_mul(4)
                .max(1),
        )?;
        if *budget == 0 {
            // Giving up must not read as "not a square": that would let a new radical make the
            // ring a non-domain and zero tests unsound.
            return Err(ExactError::Other(format!(
                "the square-root search exceeds its limit of {SQRT_SEARCH_BUDGET} steps (too many independent square roots in one section)"
            )));
        }
        *budget -= 1;
        if x.is_zero() {
            return Ok(Some(Poly::zero()));
        }
        let Some(((beta, b, is_num), lower)) = levels.split_last() else {
            if self.cyclo().is_some() {
                return self.sqrt_over_cyclo(x);
            }
            return Ok(x.try_sqrt_exact()?);
        };
        let beta = *beta;
        if !x.contains(beta) {
            // A symbolic level that shares no variable with x cannot help.
            if !*is_num {
                let bv = b.vars();
                let relevant = x.vars().iter().any(|v| bv.contains(v));
                if !relevant {
                    return self.sqrt_rec(x, lower, budget);
                }
            }
            if let Some(r) = self.sqrt_rec(x, lower, budget)? {
                return Ok(Some(r));
            }
            if let Some(w) = self.div_in_ring(x, b)? {
                if let Some(r) = self.sqrt_rec(&w, lower, budget)? {
                    return Ok(Some(self.mul(&r, &Poly::var(beta))?));
                }
            }
            return Ok(None);
        }
        let parts = x.split_var(beta);
        let u = parts.first().cloned().unwrap_or_default();
        let v = parts.get(1).cloned().unwrap_or_default();
        let n2 = self.reduce(&u.mul(&u)?.sub(&b.mul(&v.mul(&v)?)?))?;
        let Some(n) = self.sqrt_rec(&n2, lower, budget)? else {
            return Ok(None);
        };
        let half = Q::ratio(1, 2);
        for sign in [1i64, -1] {
            let t = u.add(&n.scale(&Q::int(sign))).scale(&half);
            if t.is_zero() {
                continue;
            }
            if let Some(a1) = self.sqrt_rec(&t, lower, budget)? {
                if a1.is_zero() {
                    continue;
                }
                if let Some(a2) = self.div_in_ring(&v, &a1.scale(&Q::int(2)))? {
                    let cand = a1.add(&self.mul(&a2, &Poly::var(beta))?);
                    if self.mul(&cand, &cand)? == *x {
                        return Ok(Some(cand));
                    }
                }
            }
        }
        Ok(None)
    }

    /// A square root of `x` in `ℚ(c)[free symbols]`, `c` the cyclotomic generator, up to sign:
    /// exact for rationals (`√s` lies in `ℚ(cos 2π/N)` exactly when `√p` does for every prime
    /// `p` of the square-free part of `s`: `8 | N` for 2, `p | N` for odd `p`), for
    /// polynomials over ℚ (a monic polynomial over ℚ that is a square over the field is a
    /// square over ℚ, its root being fixed by every automorphism), and for numbers of the
    /// field: proven not a square when their norm is not a rational square, found when they
    /// are a rational multiple of the square of one cosine `cos(2πk/N)`. Anything else is an
    /// error rather than a guess.
    fn sqrt_over_cyclo(&self, x: &Poly) -> XResult<Option<Poly>> {
        let Some((cv, n, m)) = self.cyclo() else {
            return Ok(x.try_sqrt_exact()?);
        };
        if x.is_zero() {
            return Ok(Some(Poly::zero()));
        }
        if let Some(q) = x.as_constant() {
            return self.sqrt_rational_in_cyclo(&q, n);
        }
        if !x.contains(cv) {
            // x = l · m with m monic: a square over the field iff m is one over ℚ and l is a
            // square in the field.
            let Some(l) = x.leading().map(|t| t.coeff.clone()) else {
                return Ok(None);
            };
            let Some(inv) = l.inv() else {
                return Ok(None);
            };
            let Some(r) = x.scale(&inv).try_sqrt_exact()? else {
                return Ok(None);
            };
            let Some(sl) = self.sqrt_rational_in_cyclo(&l, n)? else {
                return Ok(None);
            };
            return Ok(Some(self.mul(&r, &sl)?));
        }
        if let Some(r) = x.try_sqrt_exact()? {
            let r = self.reduce(&r)?;
            if self.mul(&r, &r)? == *x {
                return Ok(Some(r));
            }
        }
        if let Some(u) = poly_to_upoly(x, cv) {
            // A number of the field.
            let norm = cyclo::resultant(&m, &u);
            if norm.signum() < 0 || norm.sqrt_exact().is_none() {
                return Ok(None);
            }
            let half = n / 2;
            for k in 0..=half {
                let t = self.cyclo_cos(k as i64)?;
                if t.is_zero() {
                    continue;
                }
                let t2 = self.mul(&t, &t)?;
                // x = q t² for a rational q?
                let (Some(lx), Some(lt)) = (x.leading(), t2.leading()) else {
                    continue;
                };
                let Some(q) = lx.coeff.div(lt.coeff) else {
                    continue;
                };
                if t2.scale(&q) != *x {
                    continue;
                }
                if let Some(sq) = self.sqrt_rational_in_cyclo(&q, n)? {
                    return Ok(Some(self.mul(&sq, &t)?));
                }
            }
        }
        Err(ExactError::Other(format!(
            "the square root of {} in ℚ(cos(2π/{n})) is not supported (it is not a rational multiple of the square of a cosine of the field)",
            self.display(x)
        )))
    }

    /// `√q` in `ℚ(cos 2π/n)`, if it lies there (up to sign).
    fn sqrt_rational_in_cyclo(&self, q: &Q, n: u64) -> XResult<Option<Poly>> {
        if q.signum() < 0 {
            return Ok(None);
        }
        if q.is_zero() {
            return Ok(Some(Poly::zero()));
        }
        // q = (num · den) / den².
        let s = q.numer() * q.denom();
        let Some((root, primes)) = cyclo::squarefree_primes(&s) else {
            return Ok(None);
        };
        if !primes.iter().all(|p| cyclo::prime_root_in_field(*p, n)) {
            return Ok(None);
        }
        let mut acc = Poly::constant(Q::from_big(num_rational::BigRational::new(root, q.denom())));
        for p in primes {
            let mut r = Poly::zero();
            for (w, k) in cyclo::prime_root_as_cosines(p, n) {
                r = r.add(&self.cyclo_cos(k as i64)?.scale(&w));
            }
            acc = self.mul(&acc, &r)?;
        }
        Ok(Some(acc))
    }

    /// In a multiquadratic extension, `y` is a square exactly when `y` times the product of
    /// some of the symbolic radicands already adjoined is one. Such a `y` must not get a
    /// generator of its own (the ring would stop being a domain); that case is reported as an
    /// error instead of guessed.
    fn check_independent(&self, y: &Poly) -> XResult<()> {
        if self.point_mode && self.is_numeric(y) {
            return Ok(());
        }
        let existing: Vec<(Var, Poly)> = {
            let d = self.data.borrow();
            d.gens
                .iter()
                .enumerate()
                .filter(|(_, g)| g.kind == GenKind::SymRadical)
                .filter_map(|(i, g)| g.rel.clone().map(|r| (i as Var, r)))
                .collect()
        };
        if existing.len() > 10 {
            return Err(ExactError::Other(
                "too many symbolic square roots in one statement (at most 11)".into(),
            ));
        }
        for mask in 1u32..(1 << existing.len()) {
            let mut p = y.clone();
            let mut names = Vec::new();
            for (k, (v, r)) in existing.iter().enumerate() {
                if mask >> k & 1 == 1 {
                    p = self.mul(&p, r)?;
                    names.push(self.display(&Poly::var(*v)));
                }
            }
            if self.sqrt_in_ring(&p)?.is_some() {
                let shown = self.display(y);
                let root = if y.len() > 1 {
                    format!("√({shown})")
                } else {
                    format!("√{shown}")
                };
                return Err(ExactError::Other(format!(
                    "{root} is determined by the square roots already in use ({}); write it in terms of them",
                    names.join(", ")
                )));
            }
        }
        Ok(())
    }

    /// A new radical generator `√r` (the caller has checked that `r` is not a square).
    fn new_radical(&self, r: Poly, numeric: bool) -> XResult<Var> {
        if let Some(v) = self.data.borrow().radicals.get(&r) {
            return Ok(*v);
        }
        self.check_independent(&r)?;
        if numeric {
            let count = self
                .data
                .borrow()
                .gens
                .iter()
                .filter(|g| g.kind == GenKind::NumRadical)
                .count();
            if count >= MAX_RADICALS {
                return Err(ExactError::TooManyGenerators);
            }
        }
        let shown = self.display(&r);
        let name = if r.as_constant().is_some_and(|c| c.is_integer()) {
            format!("√{shown}")
        } else {
            format!("√({shown})")
        };
        let kind = if numeric {
            GenKind::NumRadical
        } else {
            GenKind::SymRadical
        };
        let v = self.push(Gen {
            name,
            kind,
            rel: Some(r.clone()),
        })?;
        self.data.borrow_mut().radicals.insert(r, v);
        Ok(v)
    }

    /// The principal square root of a non-negative number, in radical form.
    pub fn sqrt_numeric(&self, x: &Poly) -> XResult<Poly> {
        let s = self.sign(x)?;
        if s < 0 {
            return Err(ExactError::NegativeSqrt(self.display(x)));
        }
        if s == 0 {
            return Ok(Poly::zero());
        }
        if let Some(r) = self.sqrt_in_ring(x)? {
            return if self.sign(&r)? < 0 {
                Ok(r.neg())
            } else {
                Ok(r)
            };
        }
        // x = a² y with a rational and y a primitive radicand with square-free content.
        let (a, y) = self.split_square_content(x)?;
        if let Some(r) = self.sqrt_in_ring(&y)? {
            let r = if self.sign(&r)? < 0 { r.neg() } else { r };
            return Ok(r.scale(&a));
        }
        let g = self.new_radical(y, true)?;
        Ok(Poly::var(g).scale(&a))
    }

    /// The square root of a symbolic value: `Ok((root, exact_sign))` where `exact_sign` is
    /// false when the root is only known up to sign.
    pub fn sqrt_symbolic(&self, x: &Poly) -> XResult<(Poly, bool)> {
        // The same radicand gives the same non-negative radical every time it is written.
        let (a, y) = self.split_square_content(x)?;
        if let Some(g) = self.data.borrow().radicals.get(&y) {
            return Ok((Poly::var(*g).scale(&a), true));
        }
        if let Some(r) = self.sqrt_in_ring(x)? {
            if self.is_numeric(&r) {
                let r = if self.sign(&r)? < 0 { r.neg() } else { r };
                return Ok((r, true));
            }
            // A root that is one term with even powers of the free symbols and any powers of
            // (non-negative) radicals has a known sign: x², √2 √(x² + 1).
            if let Some(sign) = self.monomial_sign(&r) {
                return Ok((if sign < 0 { r.neg() } else { r }, true));
            }
            return Ok((r, false));
        }
        let g = self.new_radical(y, false)?;
        Ok((Poly::var(g).scale(&a), true))
    }

    /// The sign of a one-term polynomial whose free symbols all have even exponents and whose
    /// other generators are non-negative radicals; `None` otherwise.
    fn monomial_sign(&self, r: &Poly) -> Option<i32> {
        if r.len() != 1 {
            return None;
        }
        let t = r.leading()?;
        let d = self.data.borrow();
        for (v, e) in t.vars() {
            match d.gens.get(v as usize).map(|g| &g.kind) {
                Some(GenKind::NumRadical | GenKind::SymRadical | GenKind::Cyclo { .. }) => {}
                Some(
                    GenKind::Free
                    | GenKind::Cos { .. }
                    | GenKind::Sin { .. }
                    | GenKind::Unit { .. }
                    | GenKind::AngleValue { .. },
                ) if e % 2 == 0 => {}
                _ => return None,
            }
        }
        Some(t.coeff.signum())
    }

    /// Writes `x = a² y` with `a` a positive rational and `y` having integer coefficients
    /// whose content is square-free (as far as trial division finds).
    /// (Public for display: `x = a² y`.)
    pub fn split_square_content(&self, x: &Poly) -> XResult<(Q, Poly)> {
        // Make the coefficients integers: x = y0 / D² with y0 = x D².
        let mut den = BigInt::one();
        for c in x.coeffs() {
            den = Q::lcm_denoms(&den, &c.denom());
        }
        let d2 = Q::from_big(num_rational::BigRational::from_integer(&den * &den));
        let y0 = x.scale(&d2);
        let mut g = BigInt::zero();
        for c in y0.coeffs() {
            g = num_integer::Integer::gcd(&g, &c.numer());
        }
        let g = g.abs();
        let (sq, _rest) = square_part(&g);
        // x = (sq / D)² · (y0 / sq²)
        let sq2 = Q::from_big(num_rational::BigRational::from_integer(&sq * &sq));
        let y = y0.scale(&sq2.inv().unwrap_or(Q::ONE));
        let a = Q::from_big(num_rational::BigRational::new(sq, den));
        Ok((a, y))
    }

    // ----- signs and floats -----

    /// The sign (-1, 0, 1) of a number in the tower.
    pub fn sign(&self, x: &Poly) -> XResult<i32> {
        if let Some(c) = x.as_constant() {
            return Ok(c.signum());
        }
        if !self.is_numeric(x) {
            return Err(ExactError::Other(
                "internal: sign of a symbolic value".into(),
            ));
        }
        let mut prec = 64u32;
        while prec <= 1 << 15 {
            budget::check()?;
            let iv = self.interval(x, prec)?;
            if iv.lo > BigInt::zero() {
                return Ok(1);
            }
            if iv.hi < BigInt::zero() {
                return Ok(-1);
            }
            prec *= 2;
        }
        Err(ExactError::SignUndecided)
    }

    /// The correctly rounded `f64` value of a number in the tower.
    pub fn to_f64(&self, x: &Poly) -> f64 {
        if let Some(c) = x.as_constant() {
            return super::float::rational_to_f64(&c.to_big());
        }
        if !self.is_numeric(x) {
            return f64::NAN;
        }
        let mut prec = 64u32;
        while prec <= 1 << 14 {
            if budget::check().is_err() {
                return f64::NAN;
            }
            let Ok(iv) = self.interval(x, prec) else {
                return f64::NAN;
            };
            let scale = BigInt::one() << (prec as usize);
            let lo = super::float::ratio_to_f64(&iv.lo, &scale);
            let hi = super::float::ratio_to_f64(&iv.hi, &scale);
            if lo == hi {
                return lo;
            }
            prec *= 2;
        }
        f64::NAN
    }

    /// An enclosing interval of a numeric polynomial, with endpoints scaled by `2^prec`.
    fn interval(&self, x: &Poly, prec: u32) -> XResult<Interval> {
        let d = self.data.borrow();
        let mut cache: HashMap<(Var, u32), Interval> = HashMap::new();
        for v in x.vars() {
            radical_interval(&d.gens, v, prec, &mut cache)?;
        }
        Ok(poly_interval(x, prec, &cache))
    }

    // ----- display -----

    /// A number shown over the common denominator of its (displayed) coefficients, as
    /// `(√6 + √2)/4`; a single term or integer coefficients are shown as they are.
    pub fn display_over_denominator(&self, p: &Poly) -> String {
        let d = self.data.borrow();
        let terms = display_terms_cyclo(&d.gens, d.cyclo.as_ref(), p);
        let mut lcm = BigInt::one();
        for (c, _) in &terms {
            lcm = Q::lcm_denoms(&lcm, &c.denom());
        }
        if lcm.is_one() || terms.len() <= 1 {
            return format_terms(&terms) + &elided(p);
        }
        let k = Q::from_big(num_rational::BigRational::from_integer(lcm.clone()));
        let scaled: Vec<(Q, String)> = terms.into_iter().map(|(c, b)| (c.mul(&k), b)).collect();
        format!("({}{})/{}", format_terms(&scaled), elided(p), lcm)
    }

    /// Human-readable form of a polynomial, with radicals and symbol names.
    pub fn display(&self, p: &Poly) -> String {
        let d = self.data.borrow();
        if d.cyclo.is_some() {
            return format_terms(&display_terms_cyclo(&d.gens, d.cyclo.as_ref(), p)) + &elided(p);
        }
        display_poly(&d.gens, p)
    }
}

/// An angle of `k · deg` degrees as written: `20°` when a whole number of degrees, else as a
/// multiple of π (`π/7`, `3π/7`, `45/2°` for halves of degrees stays in π form: `π/8`).
pub fn show_turn(deg: &num_rational::BigRational, k: i64) -> String {
    let a = deg * num_rational::BigRational::from_integer(BigInt::from(k));
    if a.is_integer() {
        return format!("{}°", a.numer());
    }
    let r = a / num_rational::BigRational::from_integer(BigInt::from(180));
    let (nu, de) = (r.numer().clone(), r.denom().clone());
    let num = if nu.is_one() {
        "π".to_string()
    } else if (-&nu).is_one() {
        "-π".to_string()
    } else {
        format!("{nu}π")
    };
    if de.is_one() {
        num
    } else {
        format!("{num}/{de}")
    }
}

/// `cos(kθ)`, `θ = deg` degrees and `0 ≤ kθ ≤ 180°`, by the smaller of its angles as a cosine
/// or a sine: `cos(20°)`, `sin(20°)` for `cos(70°)`, `-cos(20°)` for `cos(160°)`.
fn trig_name(deg: &num_rational::BigRational, k: i64) -> String {
    let a = deg * num_rational::BigRational::from_integer(BigInt::from(k));
    let r = |x: i64| num_rational::BigRational::from_integer(BigInt::from(x));
    let one = num_rational::BigRational::one();
    let show = |x: &num_rational::BigRational| show_turn(x, 1);
    if a <= r(60) {
        format!("cos({})", show(&a))
    } else if a <= r(90) {
        format!("sin({})", show(&(r(90) - &a)))
    } else if a < r(120) {
        format!("-sin({})", show(&(&a - r(90))))
    } else {
        let _ = one;
        format!("-cos({})", show(&(r(180) - &a)))
    }
}

/// The terms of `p` as shown, with the powers of the cyclotomic generator `c = cos θ`
/// rewritten in the basis `1, cos θ, cos 2θ, …` (so `2c² - 1` is shown as `cos(2θ)`).
fn display_terms_cyclo(
    gens: &[Gen],
    cyc: Option<&(Var, u64, std::rc::Rc<cyclo::UPoly>)>,
    p: &Poly,
) -> Vec<(Q, String)> {
    let Some((cv, n, _)) = cyc else {
        return display_terms(gens, p);
    };
    let cv = *cv;
    if !p.contains(cv) {
        return display_terms(gens, p);
    }
    // Group the terms by the rest of their monomial.
    let mut groups: Vec<(Vec<(Var, u32)>, cyclo::UPoly)> = Vec::new();
    for t in p.terms().take(MAX_SHOWN_TERMS) {
        let e = t.exp(cv) as usize;
        let rest: Vec<(Var, u32)> = t.vars().into_iter().filter(|(v, _)| *v != cv).collect();
        let idx = match groups.iter().position(|(r, _)| *r == rest) {
            Some(i) => i,
            None => {
                groups.push((rest, Vec::new()));
                groups.len() - 1
            }
        };
        let u = &mut groups[idx].1;
        if u.len() <= e {
            u.resize(e + 1, Q::ZERO);
        }
        u[e] = u[e].add(t.coeff);
    }
    // The constant rest first.
    groups.sort_by_key(|(r, _)| !r.is_empty());
    let deg = num_rational::BigRational::new(BigInt::from(360), BigInt::from(*n));
    if let [(rest, u)] = groups.as_slice() {
        // ±cos(2πk/N) itself is shown as the cosine or sine of its angle.
        if rest.is_empty() && p.len() > 1 {
            let m = match gens.get(cv as usize).and_then(|g| g.rel.clone()) {
                Some(_) => cyc.map(|c| c.2.clone()),
                None => None,
            };
            if let Some(m) = m {
                let b = cyclo::to_chebyshev(u);
                let nb: cyclo::UPoly = b.iter().map(|x| x.neg()).collect();
                let table = cyclo::cos_table(*n, &m);
                for (k, t) in table.iter().enumerate() {
                    let sign = if *t == b {
                        1
                    } else if *t == nb {
                        -1
                    } else {
                        continue;
                    };
                    return vec![(Q::int(sign), trig_name(&deg, k as i64))];
                }
            }
        }
    }
    let mut out = Vec::new();
    for (rest, u) in groups {
        let (rc, rbody) = match Poly::monomial(Q::ONE, &rest) {
            Ok(m) if !rest.is_empty() => display_terms(gens, &m)
                .into_iter()
                .next()
                .unwrap_or((Q::ONE, String::new())),
            _ => (Q::ONE, String::new()),
        };
        for (j, b) in cyclo::to_chebyshev(&u).into_iter().enumerate() {
            if b.is_zero() {
                continue;
            }
            let mut body = Vec::new();
            if j > 0 {
                body.push(format!("cos({})", show_turn(&deg, j as i64)));
            }
            if !rbody.is_empty() {
                body.push(rbody.clone());
            }
            out.push((b.mul(&rc), body.join(" ")));
        }
    }
    out
}

/// The display name of an angle base generator: `cos θ`, `sin(θ/2)`.
pub fn base_name(f: &str, angle: &str, den: u32) -> String {
    if den == 1 {
        format!("{f} {angle}")
    } else {
        format!("{f}({angle}/{den})")
    }
}

fn subscript(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '0' => '₀',
            '1' => '₁',
            '2' => '₂',
            '3' => '₃',
            '4' => '₄',
            '5' => '₅',
            '6' => '₆',
            '7' => '₇',
            '8' => '₈',
            _ => '₉',
        })
        .collect()
}

/// The largest `s` with `s² | n` found by trial division up to 10⁴, and `n / s²`.
fn square_part(n: &BigInt) -> (BigInt, BigInt) {
    let mut s = BigInt::one();
    let mut rest = n.clone();
    if rest.is_zero() {
        return (s, rest);
    }
    let mut p = 2u32;
    while p < 10_000 {
        let pp = BigInt::from(p) * BigInt::from(p);
        if pp > rest {
            break;
        }
        while (&rest % &pp).is_zero() {
            rest /= &pp;
            s *= p;
        }
        p += if p == 2 { 1 } else { 2 };
    }
    (s, rest)
}

/// Whether some generator of `p` that has a relation occurs squared (otherwise `p` is already
/// in normal form).
fn needs_reduction(gens: &[Gen], p: &Poly) -> bool {
    if p.len() <= 1 && p.as_constant().is_some() || !gens.iter().any(|g| g.rel.is_some()) {
        return false;
    }
    p.vars().into_iter().any(|v| {
        gens.get(v as usize)
            .is_some_and(|g| g.rel.is_some() && p.degree(v) >= rel_degree(g))
    })
}

fn reduce_with(gens: &[Gen], p: Poly) -> XResult<Poly> {
    let mut cur = p;
    let Some(top) = cur.max_var() else {
        return Ok(cur);
    };
    for v in (0..=top).rev() {
        let Some(g) = gens.get(v as usize) else {
            continue;
        };
        let Some(rel) = &g.rel else {
            continue;
        };
        if cur.degree(v) < rel_degree(g) {
            continue;
        }
        let parts = cur.split_var(v);
        if let GenKind::Cyclo { deg, .. } = g.kind {
            cur = reduce_cyclo(v, deg, rel, &parts)?;
            continue;
        }
        let mut acc = Poly::zero();
        let mut rel_pow = Poly::one();
        for (k, c) in parts.iter().enumerate() {
            if k >= 2 && k % 2 == 0 {
                rel_pow = rel_pow.mul(rel)?;
            }
            if c.is_zero() {
                continue;
            }
            let mut t = c.mul(&rel_pow)?;
            if k % 2 == 1 {
                t = t.mul(&Poly::var(v))?;
            }
            acc = acc.try_add(&t)?;
        }
        cur = acc;
    }
    Ok(cur)
}

/// `Σ parts[k] c^k` with every `c^k`, `k ≥ deg`, replaced by its remainder modulo the
/// relation `c^deg = rel(c)`.
fn reduce_cyclo(v: Var, deg: u32, rel: &Poly, parts: &[Poly]) -> XResult<Poly> {
    let d = deg as usize;
    // rel as a dense polynomial in c; the minimal polynomial is c^d - rel.
    let mut m: cyclo::UPoly = vec![Q::ZERO; d + 1];
    for t in rel.terms() {
        let e = t.exp(v) as usize;
        if let Some(slot) = m.get_mut(e) {
            *slot = t.coeff.neg();
        }
    }
    m[d] = Q::ONE;
    let mut acc = Poly::zero();
    // c^k mod m, for k from d on.
    let mut pow: cyclo::UPoly = Vec::new();
    for (k, c) in parts.iter().enumerate() {
        if k < d {
            if !c.is_zero() {
                acc = acc.try_add(&c.mul(&Poly::var(v).pow(k as u32)?)?)?;
            }
            continue;
        }
        pow = if k == d {
            cyclo::urem(
                &{
                    let mut x = vec![Q::ZERO; d];
                    x.push(Q::ONE);
                    x
                },
                &m,
            )
        } else {
            let mut x = vec![Q::ZERO];
            x.extend(pow.iter().cloned());
            cyclo::urem(&x, &m)
        };
        if c.is_zero() {
            continue;
        }
        acc = acc.try_add(&c.mul(&upoly_to_poly(&pow, v)?)?)?;
    }
    Ok(acc)
}

/// A dense polynomial in `c` as a polynomial in generator `v`.
pub(crate) fn upoly_to_poly(p: &[Q], v: Var) -> XResult<Poly> {
    let mut terms = Vec::new();
    for (k, c) in p.iter().enumerate() {
        if !c.is_zero() {
            terms.push((if k == 0 { vec![] } else { vec![(v, k as u32)] }, c.clone()));
        }
    }
    Ok(Poly::from_terms(terms)?)
}

/// `p` as a dense polynomial in `v`, if `v` is its only generator.
pub(crate) fn poly_to_upoly(p: &Poly, v: Var) -> Option<cyclo::UPoly> {
    let mut out: cyclo::UPoly = Vec::new();
    for t in p.terms() {
        let vars = t.vars();
        if vars.iter().any(|(w, _)| *w != v) {
            return None;
        }
        let e = t.exp(v) as usize;
        if out.len() <= e {
            out.resize(e + 1, Q::ZERO);
        }
        out[e] = out[e].add(t.coeff);
    }
    Some(cyclo::trim(out))
}

/// A closed interval `[lo, hi] / 2^prec`.
#[derive(Clone, Debug)]
struct Interval {
    lo: BigInt,
    hi: BigInt,
}

fn floor_div_pow2(x: &BigInt, k: u32) -> BigInt {
    // Arithmetic shift right floors for negative numbers in num-bigint.
    x >> (k as usize)
}

fn ceil_div_pow2(x: &BigInt, k: u32) -> BigInt {
    -((-x) >> (k as usize))
}

fn iv_mul(a: &Interval, b: &Interval, prec: u32) -> Interval {
    let ps = [&a.lo * &b.lo, &a.lo * &b.hi, &a.hi * &b.lo, &a.hi * &b.hi];
    let mut lo = ps[0].clone();
    let mut hi = ps[0].clone();
    for p in &ps[1..] {
        if *p < lo {
            lo = p.clone();
        }
        if *p > hi {
            hi = p.clone();
        }
    }
    Interval {
        lo: floor_div_pow2(&lo, prec),
        hi: ceil_div_pow2(&hi, prec),
    }
}

fn q_interval(c: &Q, prec: u32) -> Interval {
    let n = c.numer() << (prec as usize);
    let d = c.denom();
    let fl = num_integer::Integer::div_floor(&n, &d);
    let ce = -num_integer::Integer::div_floor(&(-&n), &d);
    Interval { lo: fl, hi: ce }
}

fn poly_interval(x: &Poly, prec: u32, vals: &HashMap<(Var, u32), Interval>) -> Interval {
    let mut lo = BigInt::zero();
    let mut hi = BigInt::zero();
    for t in x.terms() {
        let mut acc = q_interval(t.coeff, prec);
        for (v, e) in t.vars() {
            if let Some(iv) = vals.get(&(v, prec)) {
                for _ in 0..e {
                    acc = iv_mul(&acc, iv, prec);
                }
            }
        }
        lo += acc.lo;
        hi += acc.hi;
    }
    Interval { lo, hi }
}

fn radical_interval(
    gens: &[Gen],
    v: Var,
    prec: u32,
    cache: &mut HashMap<(Var, u32), Interval>,
) -> XResult<()> {
    if cache.contains_key(&(v, prec)) {
        return Ok(());
    }
    let Some(g) = gens.get(v as usize) else {
        return Err(ExactError::Other("internal: unknown generator".into()));
    };
    if let GenKind::Cyclo { n, .. } = g.kind {
        let (lo, hi) = cyclo::cos_interval(n, prec);
        cache.insert((v, prec), Interval { lo, hi });
        return Ok(());
    }
    let Some(rel) = &g.rel else {
        return Err(ExactError::Other(
            "internal: radical without radicand".into(),
        ));
    };
    // Evaluate the radicand a little more precisely, then take integer square roots. The
    // cache is keyed by precision too, so a radical shared by several radicands is computed
    // once per precision.
    for w in rel.vars() {
        radical_interval(gens, w, prec + 8, cache)?;
    }
    let r = poly_interval(rel, prec + 8, cache);
    // value·2^prec = sqrt(r/2^(prec+8)) · 2^prec = sqrt(r · 2^(prec-8)).
    let lo_r = if r.lo.is_negative() {
        BigInt::zero()
    } else {
        r.lo.clone()
    };
    let hi_r = if r.hi.is_negative() {
        BigInt::zero()
    } else {
        r.hi.clone()
    };
    let shift = prec as i64 - 8;
    let (lo_s, hi_s) = if shift >= 0 {
        (&lo_r << (shift as usize), &hi_r << (shift as usize))
    } else {
        (
            floor_div_pow2(&lo_r, (-shift) as u32),
            ceil_div_pow2(&hi_r, (-shift) as u32),
        )
    };
    let lo = lo_s.sqrt();
    let hi_root = hi_s.sqrt();
    let hi = if &hi_root * &hi_root == hi_s {
        hi_root
    } else {
        hi_root + 1
    };
    cache.insert((v, prec), Interval { lo, hi });
    Ok(())
}

/// The most terms of a polynomial that are shown; a report of a larger one ends with the
/// number of its terms. Nobody reads a value with thousands of terms, and the text of one with
/// millions would take several times the memory of the value itself (and every report keeps
/// the text of every statement).
pub const MAX_SHOWN_TERMS: usize = 1000;

fn display_poly(gens: &[Gen], p: &Poly) -> String {
    format_terms(&display_terms(gens, p)) + &elided(p)
}

/// What stands for the terms beyond [`MAX_SHOWN_TERMS`]: ` + … (N terms in all)`.
fn elided(p: &Poly) -> String {
    if p.len() > MAX_SHOWN_TERMS {
        format!(" + … ({} terms in all)", p.len())
    } else {
        String::new()
    }
}

/// The terms of `p` as shown: the constant term first (as in `1 + √2` and `1 - cos θ`), each
/// with its coefficient and its product of symbols, products of square roots of integers
/// merged (`√2 √3` as `√6`, `√2 √6` as `2 √3`).
fn display_terms(gens: &[Gen], p: &Poly) -> Vec<(Q, String)> {
    let mut order: Vec<super::poly::Term<'_>> = p.terms().filter(|t| t.is_constant()).collect();
    order.extend(p.terms().filter(|t| !t.is_constant()));
    order.truncate(MAX_SHOWN_TERMS);
    let int_radicand = |v: Var| -> Option<BigInt> {
        let g = gens.get(v as usize)?;
        if g.kind != GenKind::NumRadical {
            return None;
        }
        let c = g.rel.as_ref()?.as_constant()?;
        c.is_integer().then(|| c.numer())
    };
    let mut out = Vec::new();
    for t in order {
        let mut c = t.coeff.clone();
        let mut vars = t.vars();
        let mut factors: Vec<String> = Vec::new();
        let merged: Vec<(Var, BigInt)> = vars
            .iter()
            .filter_map(|(v, _)| int_radicand(*v).map(|r| (*v, r)))
            .collect();
        if merged.len() >= 2 {
            let mut prod = BigInt::one();
            for (_, r) in &merged {
                prod *= r;
            }
            let (sq, rest) = square_part(&prod);
            c = c.mul(&Q::from_big(num_rational::BigRational::from_integer(sq)));
            vars.retain(|(v, _)| !merged.iter().any(|(w, _)| w == v));
            if !rest.is_one() {
                factors.push(format!("√{rest}"));
            }
        }
        for (v, e) in &vars {
            let name = gens
                .get(*v as usize)
                .map_or_else(|| format!("x{v}"), |g| g.name.clone());
            factors.push(match e {
                1 => name,
                2 => format!("{name}²"),
                3 => format!("{name}³"),
                _ => format!("{name}^{e}"),
            });
        }
        out.push((c, factors.join(" ")));
    }
    out
}

fn format_terms(terms: &[(Q, String)]) -> String {
    if terms.is_empty() {
        return "0".to_string();
    }
    let mut out = String::new();
    for (i, (c, body)) in terms.iter().enumerate() {
        let neg = c.signum() < 0;
        let c = if neg { c.neg() } else { c.clone() };
        if i == 0 {
            if neg {
                out.push('-');
            }
        } else {
            out.push_str(if neg { " - " } else { " + " });
        }
        if body.is_empty() {
            out.push_str(&c.to_string());
        } else if c.is_one() {
            out.push_str(body);
        } else if c.is_integer() {
            out.push_str(&format!("{c} {body}"));
        } else {
            // a/b x is written a x/b, and 1/b x as x/b.
            let n = c.numer();
            let d = c.denom();
            if n.is_one() {
                out.push_str(&format!("{body}/{d}"));
            } else {
                out.push_str(&format!("{n} {body}/{d}"));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn num(ctx: &Ctx, n: i64) -> Poly {
        let _ = ctx;
        Poly::int(n)
    }

    #[test]
    fn numeric_square_roots_denest() {
        let ctx = Ctx::new();
        let r8 = ctx.sqrt_numeric(&num(&ctx, 8)).unwrap();
        let r2 = ctx.sqrt_numeric(&num(&ctx, 2)).unwrap();
        assert_eq!(r8, r2.scale(&Q::int(2)));
        let r3 = ctx.sqrt_numeric(&num(&ctx, 3)).unwrap();
        let r6 = ctx.sqrt_numeric(&num(&ctx, 6)).unwrap();
        assert_eq!(ctx.mul(&r2, &r3).unwrap(), r6);
        // √(3 + 2√2) = 1 + √2
        let x = Poly::int(3).add(&r2.scale(&Q::int(2)));
        assert_eq!(ctx.sqrt_numeric(&x).unwrap(), Poly::one().add(&r2));
        // √(2 + √3) = (√6 + √2)/2
        let y = Poly::int(2).add(&r3);
        let expect = r6.add(&r2).scale(&Q::ratio(1, 2));
        assert_eq!(ctx.sqrt_numeric(&y).unwrap(), expect);
        assert_eq!(ctx.len(), 2, "no generator beyond √2 and √3");
    }

    #[test]
    fn nested_radical_found_in_tower() {
        let ctx = Ctx::new();
        let r2 = ctx.sqrt_numeric(&Poly::int(2)).unwrap();
        let a = ctx.sqrt_numeric(&Poly::int(2).add(&r2)).unwrap();
        let n = ctx.len();
        let b = ctx.sqrt_numeric(&Poly::int(2).sub(&r2)).unwrap();
        assert_eq!(ctx.len(), n, "√(2 - √2) lies in ℚ(√2, √(2 + √2))");
        // b² = 2 - √2 and b > 0
        assert_eq!(ctx.mul(&b, &b).unwrap(), Poly::int(2).sub(&r2));
        assert_eq!(ctx.sign(&b).unwrap(), 1);
        // a b = √2
        assert_eq!(ctx.mul(&a, &b).unwrap(), r2);
    }

    #[test]
    fn floats_are_correctly_rounded() {
        let ctx = Ctx::new();
        let r2 = ctx.sqrt_numeric(&Poly::int(2)).unwrap();
        assert_eq!(ctx.to_f64(&r2), std::f64::consts::SQRT_2);
        let x = r2.scale(&Q::ratio(1, 2));
        assert_eq!(ctx.to_f64(&x), std::f64::consts::FRAC_1_SQRT_2);
        assert_eq!(
            ctx.sign(&r2.sub(&Poly::constant(Q::ratio(14142, 10000))))
                .unwrap(),
            1
        );
        assert!(ctx.sqrt_numeric(&Poly::int(-1)).is_err());
    }

    #[test]
    fn huge_values_are_shown_abbreviated() {
        let ctx = Ctx::new();
        let x = Poly::var(ctx.free("x").unwrap());
        let y = Poly::var(ctx.free("y").unwrap());
        // (1 + x)^100 (1 + y)^100 has 101² terms.
        let p = Poly::one()
            .add(&x)
            .pow(100)
            .unwrap()
            .mul(&Poly::one().add(&y).pow(100).unwrap())
            .unwrap();
        assert_eq!(p.len(), 10_201);
        let shown = ctx.display(&p);
        assert!(shown.starts_with("1 + "), "{}", &shown[..40]);
        assert!(shown.ends_with(" + … (10201 terms in all)"));
        assert_eq!(
            shown.matches(" + ").count() + shown.matches(" - ").count(),
            1000
        );
        let small = Poly::one().add(&x);
        assert_eq!(ctx.display(&small), "1 + x");
    }

    #[test]
    fn circle_relation_and_symbolic_roots() {
        let ctx = Ctx::new();
        let (c, s) = ctx.angle_base("θ", 2).unwrap();
        let cp = Poly::var(c);
        let sp = Poly::var(s);
        // c² + s² reduces to 1
        let sum = ctx
            .reduce(&cp.pow(2).unwrap().add(&sp.pow(2).unwrap()))
            .unwrap();
        assert_eq!(sum, Poly::one());
        // √(1 - c²) = ±s
        let (r, exact) = ctx
            .sqrt_symbolic(&Poly::one().sub(&cp.pow(2).unwrap()))
            .unwrap();
        assert!(!exact);
        assert!(r == sp || r == sp.neg());
        // √(4 q_w²) = ±2 q_w
        let w = ctx.free("q_w").unwrap();
        let x = Poly::var(w).pow(2).unwrap().scale(&Q::int(4));
        let (r, exact) = ctx.sqrt_symbolic(&x).unwrap();
        assert!(!exact);
        assert_eq!(ctx.mul(&r, &r).unwrap(), x);
    }
}
