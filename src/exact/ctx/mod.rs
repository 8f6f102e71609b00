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

mod display;
mod field;
mod fixed;
mod interval;
mod tower;

use super::coeff::Q;
use super::cyclo;
use super::poly::{Poly, PolyError, Var};
use super::upoly::{self, UPoly};
use crate::budget::{self, Exceeded};
use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};
use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt;

pub use display::{base_name, show_turn, MAX_SHOWN_TERMS};
use display::{format_terms, subscript};
pub use fixed::{FixedBase, FixedZero, MAX_FIXED_MULTIPLE};
use tower::square_part;

/// The most generators one context may hold.
const MAX_GENERATORS: usize = 128;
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
pub(crate) fn mul_cost(a: &Poly, b: &Poly) -> u64 {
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

/// The name of the π generator: π used as a plain number (radians), a transcendental constant
/// that zero tests treat as an indeterminate. No name a user writes can be it.
pub const PI_NAME: &str = "π";

/// The name of the angle `t θ`, a declared scalar `t` times a declared angle `θ` (or times π,
/// `angle` = [`PI_NAME`]): an angle of its own, with its own base, cosine and sine. By Ax's
/// theorem `t`, `θ`, `e^{iθ}` and `e^{itθ}` are algebraically independent apart from the circle
/// relations, so treating it as an independent angle is sound for zero tests both ways. The
/// separator `·` is an operator of the language, so no declared name contains it.
pub fn scaled_angle_name(scalar: &str, angle: &str) -> String {
    format!("{scalar}·{angle}")
}

/// The scalar and the angle of a name made by [`scaled_angle_name`].
pub fn split_scaled_angle(name: &str) -> Option<(&str, &str)> {
    name.split_once('·')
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
    /// `c = cos γ` of a statement's fixed base angle `γ = 360° j/m` (`gcd(j, m) = 1`,
    /// `0 < γ ≤ 45°`): a number, never sampled and never free, but with no relation of its own
    /// (the field `ℚ(cos γ)` is too large to reduce in); see `fixed.rs` for the zero test.
    FixedCos {
        /// The numerator `j` of `γ` as a fraction of a turn.
        j: u64,
        /// The denominator `m` of `γ` as a fraction of a turn.
        m: u64,
        /// `[ℚ(cos γ) : ℚ] = φ(m)/2`.
        field_degree: u64,
    },
    /// `s = sin γ` of the fixed base angle, with `s² = 1 - c²`.
    FixedSin {
        /// The matching cosine generator.
        cos: Var,
    },
}

impl GenKind {
    /// Whether the generator stands for a number: a numeric radical, the cyclotomic
    /// generator, or the cosine or sine of the fixed base angle.
    pub fn is_number(&self) -> bool {
        matches!(
            self,
            GenKind::NumRadical
                | GenKind::Cyclo { .. }
                | GenKind::FixedCos { .. }
                | GenKind::FixedSin { .. }
        )
    }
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
    /// The statement exceeds the deterministic work limit ([`WORK_LIMIT`] term operations).
    WorkLimit,
    /// The statement exceeds its memory limit (in bytes; see [`crate::budget`]).
    MemoryLimit(u64),
    /// The statement exceeds its time limit.
    TimeLimit(std::time::Duration),
    /// A failure (`error`) for want of the cyclotomic field `ℚ(cos 2π/field)`, joined with the
    /// statement's own, which could not be adjoined where the need arose (an angle computed
    /// along the way, such as slerp's `t Ω`, after square roots of numbers were taken): the
    /// checker checks the statement once more from the start, with that field adjoined before
    /// anything else. Made by [`Ctx::needing_field`].
    NeedsField {
        /// The order `N` of the field asked for.
        field: u64,
        /// What failed for want of it.
        error: Box<ExactError>,
    },
    /// A denominator that the tower could not rationalise.
    DenominatorNotRationalised,
    /// A denominator in which the cyclotomic generator meets other generators.
    CyclotomicDenominatorWithSymbols,
    /// More unknown signs than a decision splits on.
    TooManySigns,
    /// The sign of a value that is not a number.
    SymbolicSignUndecided,
    /// A nonzero normal form over the fixed base angle that the degree bound does not prove a
    /// nonzero number and no enclosure separates from zero.
    FixedZeroUndecided(Box<UndecidedZero>),
    /// A radicand with more terms than a square root is searched for.
    SqrtTooManyTerms(usize),
    /// A square-root search that spent its budget of steps.
    SqrtSearchLimit,
    /// A square root of a number of a cyclotomic field that the field's methods do not find.
    SqrtNotInField(Box<RootNotInField>),
    /// More independent symbolic square roots than the subset test takes.
    TooManySymbolicRoots,
    /// A new symbolic root that the roots in use determine.
    DependentRoot(Box<DependentRoot>),
    /// A point whose angle has no radical form.
    PointAngleNotRadical,
    /// A radicand that is negative at the point of an evaluation.
    NegativeRadicandAtPoint,
    /// The derivative of a square root whose radicand is not known.
    UndifferentiableRoot,
    /// A broken invariant of the engine: a bug, never a property of the input.
    Internal(InternalError),
}

/// The details of [`ExactError::FixedZeroUndecided`] (boxed, so that every [`XResult`] stays
/// small).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UndecidedZero {
    /// The number's degree in `cos γ` and `sin γ`.
    pub degree: u32,
    /// The base angle `γ`, as shown.
    pub base: String,
    /// The degree below which a nonzero normal form is a nonzero number.
    pub below: u64,
    /// The degree of `ℚ(cos γ)`.
    pub field_degree: u64,
    /// The degree of the radicals beside it.
    pub radical_degree: u64,
    /// The precision of the last enclosure, in bits.
    pub precision: u32,
}

/// The details of [`ExactError::SqrtNotInField`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RootNotInField {
    /// The radicand, as shown.
    pub radicand: String,
    /// The order `N` of the field `ℚ(cos 2π/N)`.
    pub field: u64,
}

/// The details of [`ExactError::DependentRoot`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DependentRoot {
    /// The new root, as shown.
    pub root: String,
    /// The roots in use that determine it, as shown.
    pub roots: Vec<String>,
}

/// The invariants of the exact engine that a failure can show broken: each is a bug, reported
/// as an error of its statement (never a verdict, never a panic).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InternalError {
    /// An angle's index in the cyclotomic field does not fit.
    AngleIndex,
    /// An operation on values of different contexts.
    DifferentContexts,
    /// The interval sign of a value that is not a number.
    SymbolicSign,
    /// A generator the context does not hold.
    UnknownGenerator,
    /// A sine generator without its cosine.
    SineWithoutCosine,
    /// A radical generator without its radicand.
    RadicalWithoutRadicand,
    /// A cyclotomic field of an order that is not a multiple of 4 from 4 on.
    CyclotomicOrder(u64),
    /// The cyclotomic field used where the context has none.
    NoCyclotomicField,
    /// The values of retired square roots refer to each other without end.
    RetiredRootsDoNotEnd,
    /// A fixed base angle `j/m` of a turn outside `(0, 1/8]`.
    FixedBaseAngle {
        /// The numerator.
        j: u64,
        /// The denominator.
        m: u64,
    },
    /// The fixed base angle used where the context has none.
    NoFixedBase,
    /// The inverse of a number over the fixed base angle (which has no field inverse).
    FixedInverse,
    /// A generator without the relation it should have.
    GeneratorWithoutRelation,
    /// A polynomial gcd that does not divide.
    GcdDoesNotDivide,
    /// A rational point of a unit sphere of the wrong length.
    UnitPointLength,
    /// A scaled angle `t·θ` without its base angle.
    ScaledAngleWithoutBase,
    /// A certificate whose identity does not hold.
    CertificateIdentity,
    /// An error value where a value was checked.
    ErrorValue,
}

impl fmt::Display for InternalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("internal: ")?;
        match self {
            InternalError::AngleIndex => f.write_str("angle index"),
            InternalError::DifferentContexts => f.write_str("values from different contexts"),
            InternalError::SymbolicSign => f.write_str("sign of a symbolic value"),
            InternalError::UnknownGenerator => f.write_str("unknown generator"),
            InternalError::SineWithoutCosine => f.write_str("sine without its cosine"),
            InternalError::RadicalWithoutRadicand => f.write_str("radical without radicand"),
            InternalError::CyclotomicOrder(n) => write!(f, "cyclotomic field of order {n}"),
            InternalError::NoCyclotomicField => f.write_str("no cyclotomic field"),
            InternalError::RetiredRootsDoNotEnd => {
                f.write_str("the values of retired square roots do not end")
            }
            InternalError::FixedBaseAngle { j, m } => {
                write!(f, "fixed base angle {j}/{m} of a turn")
            }
            InternalError::NoFixedBase => f.write_str("no fixed base angle"),
            InternalError::FixedInverse => {
                f.write_str("the inverse of a number in the fixed base angle")
            }
            InternalError::GeneratorWithoutRelation => f.write_str("generator without relation"),
            InternalError::GcdDoesNotDivide => f.write_str("a polynomial gcd does not divide"),
            InternalError::UnitPointLength => f.write_str("a unit point of the wrong length"),
            InternalError::ScaledAngleWithoutBase => f.write_str("a scaled angle without its base"),
            InternalError::CertificateIdentity => {
                f.write_str("a certificate's identity does not hold")
            }
            InternalError::ErrorValue => f.write_str("error value"),
        }
    }
}

impl From<InternalError> for ExactError {
    fn from(e: InternalError) -> Self {
        ExactError::Internal(e)
    }
}

impl ExactError {
    /// The order `N` of the cyclotomic field this failure asks for, if it asks for one.
    pub fn needed_field(&self) -> Option<u64> {
        match self {
            ExactError::NeedsField { field, .. } => Some(*field),
            _ => None,
        }
    }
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
            ExactError::WorkLimit => write!(
                f,
                "the computation exceeds the work limit of {WORK_LIMIT} term operations"
            ),
            ExactError::MemoryLimit(b) => write!(f, "{}", Exceeded::Memory(*b)),
            ExactError::TimeLimit(t) => write!(f, "{}", Exceeded::Time(*t)),
            ExactError::NeedsField { error, .. } => write!(f, "{error}"),
            ExactError::DenominatorNotRationalised => {
                write!(f, "denominator could not be rationalised")
            }
            ExactError::CyclotomicDenominatorWithSymbols => write!(
                f,
                "a denominator that mixes the cosine of an angle that is not a multiple of 3° with symbols is not supported"
            ),
            ExactError::TooManySigns => write!(f, "too many unknown signs"),
            ExactError::SymbolicSignUndecided => {
                write!(f, "the sign of a symbolic value is not decided")
            }
            ExactError::FixedZeroUndecided(u) => {
                let UndecidedZero {
                    degree,
                    base,
                    below,
                    field_degree,
                    radical_degree,
                    precision,
                } = &**u;
                write!(
                f,
                "undecided: this number is a polynomial of degree {degree} in cos γ and sin γ (γ = {base}) that does not reduce to zero, but it lies within 2^-{precision} of zero, and a nonzero normal form is certainly a nonzero number only below degree {below} (the degree {field_degree} of ℚ(cos γ) over twice the degree {radical_degree} of the radicals beside it); it may be zero"
                )
            }
            ExactError::SqrtTooManyTerms(n) => write!(
                f,
                "the square root of a polynomial with {n} terms exceeds the limit of {MAX_SQRT_TERMS} terms"
            ),
            ExactError::SqrtSearchLimit => write!(
                f,
                "the square-root search exceeds its limit of {SQRT_SEARCH_BUDGET} steps (too many independent square roots in one section)"
            ),
            ExactError::SqrtNotInField(r) => write!(
                f,
                "the square root of {} in ℚ(cos(2π/{})) is not supported (it is not a rational multiple of the square of a cosine of the field)",
                r.radicand, r.field
            ),
            ExactError::TooManySymbolicRoots => write!(
                f,
                "too many independent symbolic square roots in one statement (at most 11 whose radicands are not pairwise coprime square-free polynomials in the free symbols)"
            ),
            ExactError::DependentRoot(d) => write!(
                f,
                "{} is determined by the square roots already in use ({}); write it in terms of them",
                d.root,
                d.roots.join(", ")
            ),
            ExactError::PointAngleNotRadical => write!(
                f,
                "this point's angle is not a multiple of 3° or one of its halvings"
            ),
            ExactError::NegativeRadicandAtPoint => write!(f, "a radicand is negative at this point"),
            ExactError::UndifferentiableRoot => write!(
                f,
                "a square root without its radicand cannot be differentiated"
            ),
            ExactError::Internal(e) => write!(f, "{e}"),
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
    cyclo: Option<(Var, u64, std::rc::Rc<UPoly>)>,
    /// The fixed base angle of a statement whose angles lie in a field too large for the
    /// cyclotomic generator: its cosine and sine generators (see `fixed.rs`).
    fixed: Option<(Var, Var)>,
    /// Symbolic radicals refined into products of others ("norms multiply", see
    /// `tower.rs`): each retired generator with its value, a normal form over generators
    /// created after it. A retired generator never occurs in a normal form.
    rewrites: HashMap<Var, Poly>,
    /// Symbolic radicals excluded from the independence test and the square-root search: the
    /// retired ones, and one being retired.
    retired: Vec<Var>,
    /// Polynomials known to be non-negative besides the visible sums of squares: the order
    /// assumptions in force ([`Ctx::set_nonneg`]).
    nonneg: Vec<Poly>,
    /// The radicands whose principal roots have been taken (primitive parts, as
    /// [`Ctx::sqrt_symbolic`] meets them): each is non-negative wherever the values are real,
    /// since every point of the assumption set where a radicand of a generator is negative is
    /// outside the domain ([`Ctx::domain_nonneg`]).
    taken: Vec<Poly>,
    /// Whether the statement's cyclotomic field is the one its failures asked for
    /// ([`Ctx::set_field_requested`]): then they ask for no other.
    field_requested: bool,
    /// The exact cosines and sines of angles in degrees computed so far, by the angle in
    /// `[0, 360)` and the field they were computed in (the cyclotomic field's `N` and the
    /// fixed base angle's generators): see [`Ctx::cached_cos_sin`].
    trig: HashMap<TrigKey, (Poly, Poly)>,
}

/// An angle in degrees in `[0, 360)`, the `N` of the cyclotomic field and the fixed base
/// angle's generators in force.
type TrigKey = (num_rational::BigRational, Option<u64>, Option<(Var, Var)>);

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

    /// The key of an angle `a` in `[0, 360)` degrees in the field in force.
    fn trig_key(&self, a: &num_rational::BigRational) -> TrigKey {
        let d = self.data.borrow();
        (a.clone(), d.cyclo.as_ref().map(|c| c.1), d.fixed)
    }

    /// The cosine and sine of `a` degrees (in `[0, 360)`) computed before in this context (or
    /// the one it was copied from), in the field now in force. The generators they mention
    /// are still those of the context, and the same computation again would find the same
    /// radicals and field and give the same polynomials; so this only spares the work. A
    /// point context ([`Ctx::fork`]) takes square roots differently and uses none.
    pub(crate) fn cached_cos_sin(&self, a: &num_rational::BigRational) -> Option<(Poly, Poly)> {
        if self.point_mode {
            return None;
        }
        let key = self.trig_key(a);
        self.data.borrow().trig.get(&key).cloned()
    }

    /// Remembers the cosine and sine of `a` degrees (see [`Ctx::cached_cos_sin`]).
    pub(crate) fn cache_cos_sin(&self, a: &num_rational::BigRational, v: &(Poly, Poly)) {
        if self.point_mode {
            return;
        }
        let key = self.trig_key(a);
        self.data.borrow_mut().trig.insert(key, v.clone());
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

    /// Whether the context holds a numeric radical.
    pub fn has_num_radicals(&self) -> bool {
        self.data
            .borrow()
            .gens
            .iter()
            .any(|g| g.kind == GenKind::NumRadical)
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
    fn new_sign(&self) -> XResult<Var> {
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
                Some(
                    GenKind::NumRadical
                    | GenKind::SymRadical
                    | GenKind::Cyclo { .. }
                    | GenKind::FixedCos { .. }
                    | GenKind::FixedSin { .. },
                ) => {}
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
        // A rest that is a sum of non-negative terms (`x² + y²`) is positive wherever `p ≠ 0`.
        if rest.as_constant().is_some() || self.visibly_nonnegative(&rest) {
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
        p.constant_term().signum() > 0 && self.visibly_nonnegative(p)
    }

    /// What sign generator `v` is the sign of: `(r, d)` with σ = sign(r / d).
    pub fn sign_root(&self, v: Var) -> Option<(Poly, Option<Poly>)> {
        self.data.borrow().sign_roots.get(&v).cloned()
    }

    /// Reduces `p` to normal form.
    pub fn reduce(&self, p: &Poly) -> XResult<Poly> {
        let d = self.data.borrow();
        if !needs_reduction(&d, p) {
            return Ok(p.clone());
        }
        reduce_with(&d, p.clone())
    }

    /// Reduces an owned `p` to normal form (no copy when it is already reduced).
    pub(crate) fn reduce_owned(&self, p: Poly) -> XResult<Poly> {
        let d = self.data.borrow();
        if !needs_reduction(&d, &p) {
            return Ok(p);
        }
        reduce_with(&d, p)
    }

    /// Whether some symbolic radical has been refined into a product of others, so that a
    /// value computed before may mention it and need reducing again.
    pub(crate) fn has_rewrites(&self) -> bool {
        !self.data.borrow().rewrites.is_empty()
    }

    /// Whether generator `v` is a symbolic radical that has been refined into a product of
    /// others (it no longer occurs in normal forms).
    pub fn is_retired(&self, v: Var) -> bool {
        self.data.borrow().rewrites.contains_key(&v)
    }

    /// The polynomials known to be non-negative in this context besides the visible sums of
    /// squares (the checker passes its order assumptions in force): a square root of a
    /// product of such factors splits into the product of their roots.
    pub fn set_nonneg(&self, polys: Vec<Poly>) {
        self.data.borrow_mut().nonneg = polys;
    }

    /// Whether `p ≥ 0` is known: a number that is non-negative, a polynomial that is visibly
    /// non-negative (every term a positive coefficient times even powers of real generators
    /// and any powers of non-negative radicals, as a sum of squares `p_x² + … + p_w²`), or a
    /// positive multiple of a polynomial passed to [`Ctx::set_nonneg`].
    pub fn known_nonneg(&self, p: &Poly) -> bool {
        if p.is_zero() {
            return true;
        }
        if let Some(c) = p.as_constant() {
            return c.signum() > 0;
        }
        if self.visibly_nonnegative(p) {
            return true;
        }
        if self.is_numeric(p) {
            return self.sign(p).is_ok_and(|s| s >= 0);
        }
        // A positive multiple: the same monic form and the same sign of the leading
        // coefficient (`1 - x` for `x ≤ 1` leads with `-x`).
        let monic = |q: &Poly| -> Option<(Poly, i32)> {
            let lc = q.leading()?.coeff.clone();
            Some((q.scale(&lc.inv()?), lc.signum()))
        };
        let Some(pm) = monic(p) else {
            return false;
        };
        let d = self.data.borrow();
        d.nonneg.iter().any(|h| monic(h).is_some_and(|hm| hm == pm))
    }

    /// Whether `p ≥ 0` holds wherever the values are real: [`Ctx::known_nonneg`], or a
    /// positive multiple of a radicand whose principal root has been taken (being taken).
    /// A point where such a radicand is negative is no point of the statement: there its
    /// root is not a real number (the radicands of the symbolic radicals, from which every
    /// taken root is built, are checked at every point). So a refinement that adjoins `√p`
    /// for such a `p` adds no condition the statement did not already have.
    pub fn domain_nonneg(&self, p: &Poly) -> bool {
        if self.known_nonneg(p) {
            return true;
        }
        let Some(lc) = p.leading().map(|t| t.coeff.clone()) else {
            return true;
        };
        let Some(inv) = lc.inv() else {
            return false;
        };
        let pm = p.scale(&inv);
        let d = self.data.borrow();
        d.taken.iter().any(|h| {
            h.leading().is_some_and(|t| {
                t.coeff.signum() == lc.signum() && t.coeff.inv().is_some_and(|i| h.scale(&i) == pm)
            })
        })
    }

    /// Records that the principal root of `y` is being taken ([`Ctx::domain_nonneg`]);
    /// returns the length to restore if the root cannot be taken after all.
    pub(super) fn mark_taken(&self, y: &Poly) -> usize {
        let mut d = self.data.borrow_mut();
        let n = d.taken.len();
        if !d.taken.contains(y) {
            d.taken.push(y.clone());
        }
        n
    }

    /// Forgets the radicands recorded after `mark` ([`Ctx::mark_taken`]).
    pub(super) fn unmark_taken(&self, mark: usize) {
        self.data.borrow_mut().taken.truncate(mark);
    }

    /// Whether every term of `p` is non-negative for every real value of its generators: a
    /// positive coefficient times even powers of real generators and any powers of
    /// non-negative radicals (no constant term needed, unlike [`Ctx::visibly_positive`]).
    pub fn visibly_nonnegative(&self, p: &Poly) -> bool {
        let d = self.data.borrow();
        p.terms().all(|t| {
            t.coeff.signum() > 0
                && t.vars().iter().all(|(v, e)| {
                    matches!(
                        d.gens.get(*v as usize).map(|g| &g.kind),
                        Some(
                            GenKind::NumRadical
                                | GenKind::SymRadical
                                | GenKind::Cyclo { .. }
                                | GenKind::FixedCos { .. }
                                | GenKind::FixedSin { .. }
                        )
                    ) || (e % 2 == 0
                        && !matches!(
                            d.gens.get(*v as usize).map(|g| &g.kind),
                            Some(GenKind::Sign) | None
                        ))
                })
        })
    }

    /// `a · b` in normal form.
    pub fn mul(&self, a: &Poly, b: &Poly) -> XResult<Poly> {
        let p = self.product(a, b)?;
        self.reduce_owned(p)
    }

    /// `a · b` as polynomials (not reduced), charged against the work limit; large products
    /// are remembered (in a per-context cache of products).
    pub(crate) fn product(&self, a: &Poly, b: &Poly) -> XResult<Poly> {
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
    pub(crate) fn work_used(&self) -> u64 {
        self.work.get()
    }

    /// Sets the term operations counted so far: `set_work_used(WORK_LIMIT - n)` leaves a
    /// budget of `n` for a first, cheap attempt, and restoring the earlier count afterwards
    /// gives the rest of the statement its full budget back.
    pub(crate) fn set_work_used(&self, n: u64) {
        self.work.set(n);
    }

    /// Counts `n` term operations against [`WORK_LIMIT`], and checks that the statement is
    /// within its memory and time limits.
    pub(crate) fn charge(&self, n: u64) -> XResult<()> {
        let w = self.work.get().saturating_add(n);
        self.work.set(w);
        if w > WORK_LIMIT {
            return Err(ExactError::WorkLimit);
        }
        budget::check()?;
        Ok(())
    }

    /// Whether every generator of `p` is a numeric radical (so `p` is a number).
    pub fn is_numeric(&self, p: &Poly) -> bool {
        let d = self.data.borrow();
        !p.any_var(|v| !matches!(d.gens.get(v as usize), Some(g) if g.kind.is_number()))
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
}

/// Whether some generator of `p` that has a relation occurs squared, or a retired radical
/// occurs at all (otherwise `p` is already in normal form).
fn needs_reduction(d: &CtxData, p: &Poly) -> bool {
    let gens = &d.gens;
    if p.len() <= 1 && p.as_constant().is_some() || !gens.iter().any(|g| g.rel.is_some()) {
        return false;
    }
    p.any_var(|v| {
        d.rewrites.contains_key(&v)
            || gens
                .get(v as usize)
                .is_some_and(|g| g.rel.is_some() && p.degree(v) >= rel_degree(g))
    })
}

/// Replaces every retired radical of `p` by its value. Each value mentions only generators
/// created after the one it replaces, so the substitution ends (after at most one round per
/// retired generator, when a value itself mentions one retired later).
fn substitute_retired(rewrites: &HashMap<Var, Poly>, p: Poly) -> XResult<Poly> {
    let mut cur = p;
    for _ in 0..=rewrites.len() {
        if !cur.any_var(|v| rewrites.contains_key(&v)) {
            return Ok(cur);
        }
        cur = cur.substitute(&|v| rewrites.get(&v).cloned())?;
    }
    Err(ExactError::Internal(InternalError::RetiredRootsDoNotEnd))
}

fn reduce_with(d: &CtxData, p: Poly) -> XResult<Poly> {
    let gens = &d.gens;
    let mut cur = if d.rewrites.is_empty() {
        p
    } else {
        substitute_retired(&d.rewrites, p)?
    };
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
    let mut m: UPoly = vec![Q::ZERO; d + 1];
    for t in rel.terms() {
        let e = t.exp(v) as usize;
        if let Some(slot) = m.get_mut(e) {
            *slot = t.coeff.neg();
        }
    }
    m[d] = Q::ONE;
    let mut acc = Poly::zero();
    // c^k mod m, for k from d on.
    let mut pow: UPoly = Vec::new();
    for (k, c) in parts.iter().enumerate() {
        if k < d {
            if !c.is_zero() {
                acc = acc.try_add(&c.mul(&Poly::var(v).pow(k as u32)?)?)?;
            }
            continue;
        }
        pow = if k == d {
            upoly::urem(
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
            upoly::urem(&x, &m)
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
pub(crate) fn poly_to_upoly(p: &Poly, v: Var) -> Option<UPoly> {
    let mut out: UPoly = Vec::new();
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
    Some(upoly::trim(out))
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn requests_for_a_field_join_and_spare_the_work_limit() {
        let ctx = Ctx::new();
        let e = ctx.needing_field(ExactError::DivisionByZero, 36);
        assert_eq!(e.needed_field(), Some(36));
        assert_eq!(e.to_string(), "division by zero");
        // A second request joins the first: the least common multiple of the orders.
        let e = ctx.needing_field(e, 48);
        assert_eq!(
            e,
            ExactError::NeedsField {
                field: 144,
                error: Box::new(ExactError::DivisionByZero)
            }
        );
        // The work limit is answered with a larger budget, not a larger field.
        assert_eq!(
            ctx.needing_field(ExactError::WorkLimit, 36),
            ExactError::WorkLimit
        );
        // A context whose field was asked for asks for no other.
        ctx.set_field_requested();
        assert_eq!(
            ctx.needing_field(ExactError::DivisionByZero, 36),
            ExactError::DivisionByZero
        );
        assert_eq!(
            ctx.child()
                .needing_field(ExactError::SignUndecided, 4)
                .needed_field(),
            None
        );
    }

    #[test]
    fn typed_errors_say_what_they_said_as_text() {
        // The reports print these messages: each variant keeps its wording.
        let cases: Vec<(ExactError, &str)> = vec![
            (ExactError::DenominatorNotRationalised, "denominator could not be rationalised"),
            (
                ExactError::CyclotomicDenominatorWithSymbols,
                "a denominator that mixes the cosine of an angle that is not a multiple of 3° with symbols is not supported",
            ),
            (ExactError::TooManySigns, "too many unknown signs"),
            (
                ExactError::SymbolicSignUndecided,
                "the sign of a symbolic value is not decided",
            ),
            (
                ExactError::FixedZeroUndecided(Box::new(UndecidedZero {
                    degree: 40,
                    base: "1/7°".into(),
                    below: 144,
                    field_degree: 288,
                    radical_degree: 1,
                    precision: 2048,
                })),
                "undecided: this number is a polynomial of degree 40 in cos γ and sin γ (γ = 1/7°) that does not reduce to zero, but it lies within 2^-2048 of zero, and a nonzero normal form is certainly a nonzero number only below degree 144 (the degree 288 of ℚ(cos γ) over twice the degree 1 of the radicals beside it); it may be zero",
            ),
            (
                ExactError::SqrtTooManyTerms(2001),
                "the square root of a polynomial with 2001 terms exceeds the limit of 2000 terms",
            ),
            (
                ExactError::SqrtSearchLimit,
                "the square-root search exceeds its limit of 32768 steps (too many independent square roots in one section)",
            ),
            (
                ExactError::SqrtNotInField(Box::new(RootNotInField {
                    radicand: "2 + 2 cos(30°)".into(),
                    field: 36,
                })),
                "the square root of 2 + 2 cos(30°) in ℚ(cos(2π/36)) is not supported (it is not a rational multiple of the square of a cosine of the field)",
            ),
            (
                ExactError::TooManySymbolicRoots,
                "too many independent symbolic square roots in one statement (at most 11 whose radicands are not pairwise coprime square-free polynomials in the free symbols)",
            ),
            (
                ExactError::DependentRoot(Box::new(DependentRoot {
                    root: "√(y z)".into(),
                    roots: vec!["√y".into(), "√z".into()],
                })),
                "√(y z) is determined by the square roots already in use (√y, √z); write it in terms of them",
            ),
            (
                ExactError::PointAngleNotRadical,
                "this point's angle is not a multiple of 3° or one of its halvings",
            ),
            (ExactError::NegativeRadicandAtPoint, "a radicand is negative at this point"),
            (
                ExactError::UndifferentiableRoot,
                "a square root without its radicand cannot be differentiated",
            ),
        ];
        for (e, text) in cases {
            assert_eq!(e.to_string(), text, "{e:?}");
        }
        // Errors ride in every `XResult` of the hot paths: the details are boxed, so an error
        // is no larger than a message (a `String` and the variant).
        assert!(
            std::mem::size_of::<ExactError>() <= 32,
            "{}",
            std::mem::size_of::<ExactError>()
        );
        let internal = [
            (InternalError::AngleIndex, "angle index"),
            (
                InternalError::DifferentContexts,
                "values from different contexts",
            ),
            (InternalError::SymbolicSign, "sign of a symbolic value"),
            (InternalError::UnknownGenerator, "unknown generator"),
            (InternalError::SineWithoutCosine, "sine without its cosine"),
            (
                InternalError::RadicalWithoutRadicand,
                "radical without radicand",
            ),
            (
                InternalError::CyclotomicOrder(6),
                "cyclotomic field of order 6",
            ),
            (InternalError::NoCyclotomicField, "no cyclotomic field"),
            (
                InternalError::RetiredRootsDoNotEnd,
                "the values of retired square roots do not end",
            ),
            (
                InternalError::FixedBaseAngle { j: 1, m: 4 },
                "fixed base angle 1/4 of a turn",
            ),
            (InternalError::NoFixedBase, "no fixed base angle"),
            (
                InternalError::FixedInverse,
                "the inverse of a number in the fixed base angle",
            ),
            (
                InternalError::GeneratorWithoutRelation,
                "generator without relation",
            ),
            (
                InternalError::GcdDoesNotDivide,
                "a polynomial gcd does not divide",
            ),
            (
                InternalError::UnitPointLength,
                "a unit point of the wrong length",
            ),
            (
                InternalError::ScaledAngleWithoutBase,
                "a scaled angle without its base",
            ),
            (
                InternalError::CertificateIdentity,
                "a certificate's identity does not hold",
            ),
            (InternalError::ErrorValue, "error value"),
        ];
        for (e, text) in internal {
            assert_eq!(ExactError::from(e).to_string(), format!("internal: {text}"));
        }
        // The engine's own failures come out typed.
        let ctx = Ctx::new();
        assert_eq!(
            ctx.adjoin_cyclo(6),
            Err(ExactError::Internal(InternalError::CyclotomicOrder(6)))
        );
        assert_eq!(
            ctx.cyclo_cos(1),
            Err(ExactError::Internal(InternalError::NoCyclotomicField))
        );
    }
}
