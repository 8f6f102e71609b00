//! Soundness by construction: random true identities must be verified, random false ones
//! refuted, and every witness must separate the two sides when this file re-evaluates them
//! itself.
//!
//! True identities are instances of laws (ring, conjugate, norm, inverse and vector laws, and
//! the lecture's identities: Eq. 1, `q p q*` of a pure `p`, the rotation formula, `matrix(q)`
//! of a unit `q`) applied to random sub-expressions over scalars, 3-vectors and quaternions,
//! under random extra assumptions (up to two unit constraints, substitutions by `assume` or in
//! a `with` line, side conditions), with parts named by `let`s, sometimes after a decoy section
//! whose assumptions must not leak, printed as proof-file text in randomly chosen spellings.
//! Each is checked with `=` (verified), `≠` (refuted), `~` against both signs (verified) and
//! as an `erratum` (erratum-holds). False identities are one mutation of a true one: a
//! coefficient changed, a sign flipped, the factors of a product swapped, a conjugate dropped
//! or added, an exponent changed, a variable slip. Each is checked with `=` (refuted), `≠`
//! (verified), `~` (as our own arithmetic decides it) and as an `erratum` inside a chain whose
//! next step is the law (erratum, then verified across it); every witness is re-evaluated.
//!
//! Nothing here asks the engine what is true. The expressions are evaluated by the small
//! evaluator below, in plain `BigRational` arithmetic (extended by the square roots that a
//! witness needs where it leaves out a unit-constrained component), with the Hamilton product
//! as the lecture defines it: `(v1, w1)(v2, w2) = (w1 v2 + w2 v1 + v1 × v2, w1 w2 - v1 · v2)`,
//! quaternions written vector first and scalar last.

use std::cell::Cell;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::rc::Rc;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError, TestRunner};
use quatlab::check::{check_source, Item, StepTrace, Verdict, Witness};
use quatlab::lang::ast::Rel;

// ---------------------------------------------------------------------------------------------
// Exact arithmetic of our own: ℚ(g1, g2) with g1² = r1 and g2² = r2.
// ---------------------------------------------------------------------------------------------

/// The radicands of the two square roots a completed witness may need. A radicand is 0 when
/// its root is not used; otherwise `r1`, `r2` and `r1 r2` are not squares, so ℚ(g1, g2) is a
/// field of degree 4 and an element is zero exactly when its four coordinates are.
#[derive(Debug, PartialEq)]
struct Tower {
    r1: BigRational,
    r2: BigRational,
}

/// An element `c0 + c1 g1 + c2 g2 + c3 g1 g2`. Every element of one evaluation shares one tower.
#[derive(Clone, Debug, PartialEq)]
struct K {
    c: [BigRational; 4],
    t: Rc<Tower>,
}

impl K {
    fn rat(a: BigRational, t: &Rc<Tower>) -> K {
        K {
            c: [
                a,
                BigRational::zero(),
                BigRational::zero(),
                BigRational::zero(),
            ],
            t: t.clone(),
        }
    }

    /// `a g1` or `a g2` (`which` is 1 or 2).
    fn root(which: usize, a: BigRational, t: &Rc<Tower>) -> K {
        let mut k = K::rat(BigRational::zero(), t);
        k.c[which] = a;
        k
    }

    fn is_zero(&self) -> bool {
        self.c.iter().all(Zero::is_zero)
    }

    fn add(&self, o: &K) -> K {
        K {
            c: std::array::from_fn(|i| &self.c[i] + &o.c[i]),
            t: self.t.clone(),
        }
    }

    fn sub(&self, o: &K) -> K {
        self.add(&o.neg())
    }

    fn neg(&self) -> K {
        K {
            c: std::array::from_fn(|i| -&self.c[i]),
            t: self.t.clone(),
        }
    }

    fn mul(&self, o: &K) -> K {
        let (x, y) = (&self.c, &o.c);
        let (r1, r2) = (&self.t.r1, &self.t.r2);
        let c0 = &x[0] * &y[0] + r1 * &x[1] * &y[1] + r2 * &x[2] * &y[2] + r1 * r2 * &x[3] * &y[3];
        let c1 = &x[0] * &y[1] + &x[1] * &y[0] + r2 * (&x[2] * &y[3] + &x[3] * &y[2]);
        let c2 = &x[0] * &y[2] + &x[2] * &y[0] + r1 * (&x[1] * &y[3] + &x[3] * &y[1]);
        let c3 = &x[0] * &y[3] + &x[3] * &y[0] + &x[1] * &y[2] + &x[2] * &y[1];
        K {
            c: [c0, c1, c2, c3],
            t: self.t.clone(),
        }
    }

    /// The conjugate that negates `g1` (`which` = 1) or `g2` (`which` = 2).
    fn sigma(&self, which: usize) -> K {
        let mut k = self.clone();
        k.c[3] = -&k.c[3];
        k.c[which] = -&k.c[which];
        k
    }

    /// The inverse, or `None` for zero: `x⁻¹ = σ1(x) σ2(x) σ1σ2(x) / N(x)` with the rational
    /// norm `N(x) = x σ1(x) σ2(x) σ1σ2(x)`.
    fn inv(&self) -> Option<K> {
        let others = self
            .sigma(1)
            .mul(&self.sigma(2))
            .mul(&self.sigma(1).sigma(2));
        let n = self.mul(&others);
        assert!(
            n.c[1..].iter().all(Zero::is_zero),
            "the norm of an element is rational"
        );
        if n.c[0].is_zero() {
            return None;
        }
        let inv_n = K::rat(BigRational::one() / &n.c[0], &self.t);
        Some(others.mul(&inv_n))
    }

    /// The rational value, if the element is rational.
    fn as_rational(&self) -> Option<&BigRational> {
        self.c[1..].iter().all(Zero::is_zero).then_some(&self.c[0])
    }
}

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(BigInt::from(n), BigInt::from(d))
}

/// The rational square root of `x`, if `x` is the square of a rational.
fn rational_sqrt(x: &BigRational) -> Option<BigRational> {
    if x.is_negative() {
        return None;
    }
    let (n, d) = (x.numer(), x.denom());
    let (sn, sd) = (n.sqrt(), d.sqrt());
    (&sn * &sn == *n && &sd * &sd == *d).then(|| BigRational::new(sn, sd))
}

// ---------------------------------------------------------------------------------------------
// Values and expressions.
// ---------------------------------------------------------------------------------------------

/// The kinds of value the generated expressions have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    S,
    V,
    Q,
}

/// A value: a scalar, a 3-vector, or a quaternion `(x, y, z, w)`.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // Values live only during one evaluation.
enum Val {
    S(K),
    V([K; 3]),
    Q([K; 4]),
}

impl Val {
    fn kind(&self) -> Kind {
        match self {
            Val::S(_) => Kind::S,
            Val::V(_) => Kind::V,
            Val::Q(_) => Kind::Q,
        }
    }

    /// The value as a quaternion: a scalar is `(0, 0, 0, s)`, a vector the pure `(v, 0)`.
    fn to_q(&self) -> [K; 4] {
        match self {
            Val::S(s) => {
                let z = K::rat(BigRational::zero(), &s.t);
                [z.clone(), z.clone(), z, s.clone()]
            }
            Val::V([x, y, z]) => [
                x.clone(),
                y.clone(),
                z.clone(),
                K::rat(BigRational::zero(), &x.t),
            ],
            Val::Q(c) => c.clone(),
        }
    }

    /// The value lifted to `kind` (only scalar → quaternion and vector → quaternion occur).
    fn lift(&self, kind: Kind) -> Val {
        if self.kind() == kind {
            self.clone()
        } else {
            assert_eq!(kind, Kind::Q, "only lifts to a quaternion are defined");
            Val::Q(self.to_q())
        }
    }

    fn comps(&self) -> Vec<K> {
        match self {
            Val::S(s) => vec![s.clone()],
            Val::V(v) => v.to_vec(),
            Val::Q(c) => c.to_vec(),
        }
    }

    fn map2(&self, o: &Val, f: impl Fn(&K, &K) -> K) -> Val {
        let kind = common_kind(self.kind(), o.kind());
        match (self.lift(kind), o.lift(kind)) {
            (Val::S(a), Val::S(b)) => Val::S(f(&a, &b)),
            (Val::V(a), Val::V(b)) => Val::V(std::array::from_fn(|i| f(&a[i], &b[i]))),
            (Val::Q(a), Val::Q(b)) => Val::Q(std::array::from_fn(|i| f(&a[i], &b[i]))),
            _ => unreachable!("lifted to one kind"),
        }
    }

    fn neg(&self) -> Val {
        match self {
            Val::S(s) => Val::S(s.neg()),
            Val::V(v) => Val::V(std::array::from_fn(|i| v[i].neg())),
            Val::Q(c) => Val::Q(std::array::from_fn(|i| c[i].neg())),
        }
    }

    fn scale(&self, s: &K) -> Val {
        match self {
            Val::S(x) => Val::S(x.mul(s)),
            Val::V(v) => Val::V(std::array::from_fn(|i| v[i].mul(s))),
            Val::Q(c) => Val::Q(std::array::from_fn(|i| c[i].mul(s))),
        }
    }

    fn is_zero(&self) -> bool {
        self.comps().iter().all(K::is_zero)
    }
}

/// The kind two values are compared or added in: a scalar or vector meeting a quaternion is a
/// quaternion. A scalar meeting a vector is a type error, which the generator never produces.
fn common_kind(a: Kind, b: Kind) -> Kind {
    match (a, b) {
        _ if a == b => a,
        (Kind::Q, _) | (_, Kind::Q) => Kind::Q,
        _ => panic!("the generator mixed a scalar and a vector"),
    }
}

fn dot3(a: &[K; 3], b: &[K; 3]) -> K {
    a[0].mul(&b[0]).add(&a[1].mul(&b[1])).add(&a[2].mul(&b[2]))
}

fn cross3(a: &[K; 3], b: &[K; 3]) -> [K; 3] {
    [
        a[1].mul(&b[2]).sub(&a[2].mul(&b[1])),
        a[2].mul(&b[0]).sub(&a[0].mul(&b[2])),
        a[0].mul(&b[1]).sub(&a[1].mul(&b[0])),
    ]
}

/// The Hamilton product as the lecture defines it.
fn hamilton(p: &[K; 4], r: &[K; 4]) -> [K; 4] {
    let (v1, w1) = ([p[0].clone(), p[1].clone(), p[2].clone()], &p[3]);
    let (v2, w2) = ([r[0].clone(), r[1].clone(), r[2].clone()], &r[3]);
    let c = cross3(&v1, &v2);
    let v: [K; 3] = std::array::from_fn(|i| w1.mul(&v2[i]).add(&w2.mul(&v1[i])).add(&c[i]));
    let [x, y, z] = v;
    [x, y, z, w1.mul(w2).sub(&dot3(&v1, &v2))]
}

/// The inverse `q* / |q|²`, or `None` for zero.
fn quat_inverse(c: &[K; 4]) -> Option<[K; 4]> {
    let n = c.iter().fold(K::rat(BigRational::zero(), &c[0].t), |s, x| {
        s.add(&x.mul(x))
    });
    let inv = n.inv()?;
    Some([
        c[0].neg().mul(&inv),
        c[1].neg().mul(&inv),
        c[2].neg().mul(&inv),
        c[3].mul(&inv),
    ])
}

/// The lecture's rotation matrix of the unit quaternion symbol `name`, `(x, y, z, w)`:
/// `[[1 - 2(y² + z²), 2(xy - zw), 2(xz + yw)], [2(xy + zw), 1 - 2(x² + z²), 2(yz - xw)],
/// [2(xz - yw), 2(yz + xw), 1 - 2(x² + y²)]]`.
fn rotation_matrix(pt: &Point, name: &str) -> [[K; 3]; 3] {
    let c: Vec<K> = components(name).iter().map(|c| pt.get(c)).collect();
    let (x, y, z, w) = (&c[0], &c[1], &c[2], &c[3]);
    let one = K::rat(BigRational::one(), &pt.t);
    let two = K::rat(q(2, 1), &pt.t);
    let d = |a: &K, b: &K| one.sub(&two.mul(&a.mul(a).add(&b.mul(b))));
    let o = |a: &K, b: &K, c: &K, e: &K, plus: bool| {
        let (p, r) = (a.mul(b), c.mul(e));
        two.mul(&if plus { p.add(&r) } else { p.sub(&r) })
    };
    [
        [d(y, z), o(x, y, z, w, false), o(x, z, y, w, true)],
        [o(x, y, z, w, true), d(x, z), o(y, z, x, w, false)],
        [o(x, z, y, w, false), o(y, z, x, w, true), d(x, y)],
    ]
}

/// The free symbols: scalars `a β` (`β` is also spelled `beta`), vectors `u v`, quaternions `p q`.
const SCALARS: [&str; 2] = ["a", "β"];
const VECTORS: [&str; 2] = ["u", "v"];
const QUATS: [&str; 2] = ["p", "q"];
const VCOMPS: [char; 3] = ['x', 'y', 'z'];
const QCOMPS: [char; 4] = ['x', 'y', 'z', 'w'];

/// The component names of a symbol (`a`, `u_x u_y u_z`, `p_x p_y p_z p_w`).
fn components(sym: &str) -> Vec<String> {
    if SCALARS.contains(&sym) {
        vec![sym.to_string()]
    } else if VECTORS.contains(&sym) {
        VCOMPS.iter().map(|c| format!("{sym}_{c}")).collect()
    } else {
        QCOMPS.iter().map(|c| format!("{sym}_{c}")).collect()
    }
}

fn all_components() -> Vec<String> {
    SCALARS
        .iter()
        .chain(&VECTORS)
        .chain(&QUATS)
        .flat_map(|s| components(s))
        .collect()
}

/// An expression of the generated fragment of the proof language.
#[derive(Clone, Debug, PartialEq)]
enum E {
    /// `n/d` with `d > 0`, as written (not reduced).
    Num(BigInt, BigInt),
    /// A declared symbol of the given kind.
    Sym(&'static str, Kind),
    /// A component `p_x`, `u_z` (a scalar).
    Comp(&'static str, char),
    /// The vector part `q_v`.
    VPart(&'static str),
    /// The quaternion unit `i`, `j` or `k`.
    Unit(char),
    Add(Box<E>, Box<E>),
    Sub(Box<E>, Box<E>),
    Neg(Box<E>),
    /// Juxtaposition: scalar products, scalar multiples, the Hamilton product.
    Mul(Box<E>, Box<E>),
    /// Division by a scalar (never mutated: the divisors come from a fixed list).
    Div(Box<E>, Box<E>),
    Dot(Box<E>, Box<E>),
    Cross(Box<E>, Box<E>),
    Conj(Box<E>),
    /// `|x|²`.
    NormSq(Box<E>),
    /// An integer power of a scalar or a quaternion; a negative one inverts.
    Pow(Box<E>, i32),
    /// `scalar(q)`.
    ScalarOf(Box<E>),
    /// `vector(q)`.
    VectorOf(Box<E>),
    /// `(v, s)`.
    Parts(Box<E>, Box<E>),
    /// `(x, y, z, w)`.
    QLit(Box<[E; 4]>),
    /// `[x, y, z]`.
    VLit(Box<[E; 3]>),
    /// `inverse(q)`.
    Inverse(Box<E>),
    /// A name defined by `let NAME = …` for the expression (never mutated inside, so a name
    /// has one definition in every file).
    Let(&'static str, Box<E>),
    /// `(matrix(q) w)`, or with `true` `(transpose(matrix(q)) w)`, for a unit-constrained
    /// quaternion symbol `q` (for other quaternions the lecture's matrix is not a rotation).
    MatVec(&'static str, bool, Box<E>),
    /// `trace(matrix(q))` for a unit-constrained quaternion symbol.
    MatTrace(&'static str),
    /// `det(matrix(q))` for a unit-constrained quaternion symbol.
    MatDet(&'static str),
}

fn bx(e: E) -> Box<E> {
    Box::new(e)
}
fn add(a: E, b: E) -> E {
    E::Add(bx(a), bx(b))
}
fn sub(a: E, b: E) -> E {
    E::Sub(bx(a), bx(b))
}
fn neg(a: E) -> E {
    E::Neg(bx(a))
}
fn mul(a: E, b: E) -> E {
    E::Mul(bx(a), bx(b))
}
fn div(a: E, b: E) -> E {
    E::Div(bx(a), bx(b))
}
fn dot(a: E, b: E) -> E {
    E::Dot(bx(a), bx(b))
}
fn cross(a: E, b: E) -> E {
    E::Cross(bx(a), bx(b))
}
fn conj(a: E) -> E {
    E::Conj(bx(a))
}
fn normsq(a: E) -> E {
    E::NormSq(bx(a))
}
fn pow(a: E, n: i32) -> E {
    E::Pow(bx(a), n)
}
fn scalar_of(a: E) -> E {
    E::ScalarOf(bx(a))
}
fn vector_of(a: E) -> E {
    E::VectorOf(bx(a))
}
fn inverse(a: E) -> E {
    E::Inverse(bx(a))
}
fn parts(v: E, s: E) -> E {
    E::Parts(bx(v), bx(s))
}
fn int(n: i64) -> E {
    E::Num(BigInt::from(n), BigInt::one())
}
fn zero_vector() -> E {
    E::VLit(Box::new([int(0), int(0), int(0)]))
}

/// How a case spells what the language lets one spell in several ways.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Style {
    /// `dot(a, b)` and `cross(a, b)` for `a · b` and `a × b`.
    functions: bool,
    /// `conj(q)` for `q*`.
    conj_function: bool,
    /// `|x|²`, `‖x‖²` or `||x||^2`.
    bars: u8,
    /// `x²`, `x³`, `x⁻¹` for `x^2`, `x^3`, `x^-1`.
    superscripts: bool,
    /// `0.75` for `3/4` (denominators dividing 100).
    decimals: bool,
    /// `!=` for `≠`.
    ascii_ne: bool,
    /// `beta` for `β`.
    ascii_greek: bool,
}

impl Style {
    fn from_bits(b: u8) -> Style {
        Style {
            functions: b & 1 != 0,
            conj_function: b & 2 != 0,
            bars: ((b >> 2) & 3) % 3,
            superscripts: b & 16 != 0,
            decimals: b & 32 != 0,
            ascii_ne: b & 64 != 0,
            ascii_greek: b & 128 != 0,
        }
    }

    /// A symbol or component name as written.
    fn name(self, n: &str) -> String {
        if self.ascii_greek {
            n.replace('β', "beta")
        } else {
            n.to_string()
        }
    }

    fn ne(self) -> &'static str {
        if self.ascii_ne {
            "!="
        } else {
            "≠"
        }
    }
}

/// `n/d` as a terminating decimal (for `d` dividing 100).
fn decimal(n: &BigInt, d: &BigInt) -> String {
    let h = n * (BigInt::from(100) / d);
    let hundred = BigInt::from(100);
    let a = h.abs();
    let mut s = format!("{}.{:0>2}", &a / &hundred, &a % &hundred);
    while s.ends_with('0') {
        s.pop();
    }
    if s.ends_with('.') {
        s.pop();
    }
    if h.is_negative() {
        format!("(-{s})")
    } else {
        s
    }
}

impl E {
    fn kind(&self) -> Kind {
        match self {
            E::Num(..)
            | E::Comp(..)
            | E::Dot(..)
            | E::NormSq(_)
            | E::ScalarOf(_)
            | E::MatTrace(_)
            | E::MatDet(_) => Kind::S,
            E::Let(_, e) => e.kind(),
            E::MatVec(..) => Kind::V,
            E::Sym(_, k) => *k,
            E::VPart(_) | E::Cross(..) | E::VectorOf(_) | E::VLit(_) => Kind::V,
            E::Unit(_) | E::Conj(_) | E::Parts(..) | E::QLit(_) | E::Inverse(_) => Kind::Q,
            E::Add(a, b) | E::Sub(a, b) => common_kind(a.kind(), b.kind()),
            E::Neg(a) | E::Div(a, _) | E::Pow(a, _) => a.kind(),
            E::Mul(a, b) => match (a.kind(), b.kind()) {
                (Kind::S, k) | (k, Kind::S) => k,
                _ => Kind::Q,
            },
        }
    }

    /// The proof-file text: every compound is parenthesised, so precedence never matters.
    fn src(&self, st: Style) -> String {
        let s = |e: &E| e.src(st);
        // A base or conjugand that ends in an exponent is parenthesised: `x²²` would be read
        // as `x^22`, and `x^2*` as a conjugated exponent.
        let base = |e: &E| match e {
            E::Pow(..) | E::NormSq(_) => format!("({})", e.src(st)),
            _ => e.src(st),
        };
        match self {
            E::Num(n, d) if st.decimals && (BigInt::from(100) % d).is_zero() => decimal(n, d),
            E::Num(n, d) => match (n.is_negative(), d.is_one()) {
                (false, true) => format!("{n}"),
                (true, true) => format!("({n})"),
                _ => format!("({n}/{d})"),
            },
            E::Sym(name, _) => st.name(name),
            E::Comp(name, c) => format!("{}_{c}", st.name(name)),
            E::VPart(name) => format!("{}_v", st.name(name)),
            E::Unit(c) => c.to_string(),
            E::Add(a, b) => format!("({} + {})", s(a), s(b)),
            E::Sub(a, b) => format!("({} - {})", s(a), s(b)),
            E::Neg(a) => format!("(-{})", s(a)),
            E::Mul(a, b) => format!("({} {})", s(a), s(b)),
            E::Div(a, b) => format!("({} / {})", s(a), s(b)),
            E::Dot(a, b) if st.functions => format!("dot({}, {})", s(a), s(b)),
            E::Dot(a, b) => format!("({} · {})", s(a), s(b)),
            E::Cross(a, b) if st.functions => format!("cross({}, {})", s(a), s(b)),
            E::Cross(a, b) => format!("({} × {})", s(a), s(b)),
            E::Conj(a) if st.conj_function => format!("conj({})", s(a)),
            E::Conj(a) => format!("{}*", base(a)),
            E::NormSq(a) => match st.bars {
                0 => format!("|{}|²", s(a)),
                1 => format!("‖{}‖²", s(a)),
                _ => format!("||{}||^2", s(a)),
            },
            E::Pow(a, n) if st.superscripts && matches!(n, -1 | 2 | 3) => {
                let sup = match n {
                    -1 => "⁻¹",
                    2 => "²",
                    _ => "³",
                };
                format!("{}{sup}", base(a))
            }
            E::Pow(a, n) => format!("{}^{n}", base(a)),
            E::ScalarOf(a) => format!("scalar({})", s(a)),
            E::VectorOf(a) => format!("vector({})", s(a)),
            E::Inverse(a) => format!("inverse({})", s(a)),
            E::Let(name, _) => name.to_string(),
            E::MatVec(name, false, w) => format!("(matrix({}) {})", st.name(name), s(w)),
            E::MatVec(name, true, w) => format!("(transpose(matrix({})) {})", st.name(name), s(w)),
            E::MatTrace(name) => format!("trace(matrix({}))", st.name(name)),
            E::MatDet(name) => format!("det(matrix({}))", st.name(name)),
            E::Parts(v, w) => format!("({}, {})", s(v), s(w)),
            E::QLit(c) => format!("({}, {}, {}, {})", s(&c[0]), s(&c[1]), s(&c[2]), s(&c[3])),
            E::VLit(c) => format!("[{}, {}, {}]", s(&c[0]), s(&c[1]), s(&c[2])),
        }
    }

    /// The value at `pt`, or `None` where a division by zero occurs.
    fn eval(&self, pt: &Point) -> Option<Val> {
        let t = &pt.t;
        let scalar = |e: &E| match e.eval(pt) {
            Some(Val::S(s)) => Some(s),
            Some(_) => panic!("a non-scalar where a scalar belongs"),
            None => None,
        };
        let vector = |e: &E| match e.eval(pt) {
            Some(Val::V(v)) => Some(v),
            Some(_) => panic!("a non-vector where a vector belongs"),
            None => None,
        };
        Some(match self {
            E::Num(n, d) => Val::S(K::rat(BigRational::new(n.clone(), d.clone()), t)),
            E::Sym(name, kind) => {
                let c: Vec<K> = components(name).iter().map(|c| pt.get(c)).collect();
                match kind {
                    Kind::S => Val::S(c[0].clone()),
                    Kind::V => Val::V([c[0].clone(), c[1].clone(), c[2].clone()]),
                    Kind::Q => Val::Q([c[0].clone(), c[1].clone(), c[2].clone(), c[3].clone()]),
                }
            }
            E::Comp(name, c) => Val::S(pt.get(&format!("{name}_{c}"))),
            E::VPart(name) => Val::V(std::array::from_fn(|i| {
                pt.get(&format!("{name}_{}", VCOMPS[i]))
            })),
            E::Unit(c) => {
                let at = "ijk".find(*c).expect("a quaternion unit");
                Val::Q(std::array::from_fn(|i| K::rat(q((i == at) as i64, 1), t)))
            }
            E::Add(a, b) => a.eval(pt)?.map2(&b.eval(pt)?, K::add),
            E::Sub(a, b) => a.eval(pt)?.map2(&b.eval(pt)?, K::sub),
            E::Neg(a) => a.eval(pt)?.neg(),
            E::Mul(a, b) => {
                let (x, y) = (a.eval(pt)?, b.eval(pt)?);
                match (&x, &y) {
                    (Val::S(s), _) => y.scale(s),
                    (_, Val::S(s)) => x.scale(s),
                    _ => Val::Q(hamilton(&x.to_q(), &y.to_q())),
                }
            }
            E::Div(a, b) => a.eval(pt)?.scale(&scalar(b)?.inv()?),
            E::Dot(a, b) => Val::S(dot3(&vector(a)?, &vector(b)?)),
            E::Cross(a, b) => Val::V(cross3(&vector(a)?, &vector(b)?)),
            E::Conj(a) => {
                let c = a.eval(pt)?.to_q();
                Val::Q([c[0].neg(), c[1].neg(), c[2].neg(), c[3].clone()])
            }
            E::NormSq(a) => {
                let c = a.eval(pt)?.comps();
                Val::S(
                    c.iter()
                        .fold(K::rat(BigRational::zero(), t), |s, x| s.add(&x.mul(x))),
                )
            }
            E::Pow(a, n) => {
                let x = a.eval(pt)?;
                let base = match (&x, *n < 0) {
                    (Val::S(s), true) => Val::S(s.inv()?),
                    (_, true) => Val::Q(quat_inverse(&x.to_q())?),
                    _ => x,
                };
                let mut acc = Val::S(K::rat(BigRational::one(), t));
                if base.kind() != Kind::S {
                    acc = acc.lift(Kind::Q);
                }
                for _ in 0..n.unsigned_abs() {
                    acc = match (&acc, &base) {
                        (Val::S(p), Val::S(y)) => Val::S(p.mul(y)),
                        _ => Val::Q(hamilton(&acc.to_q(), &base.to_q())),
                    };
                }
                acc
            }
            E::ScalarOf(a) => Val::S(a.eval(pt)?.to_q()[3].clone()),
            E::VectorOf(a) => {
                let c = a.eval(pt)?.to_q();
                Val::V([c[0].clone(), c[1].clone(), c[2].clone()])
            }
            E::Inverse(a) => Val::Q(quat_inverse(&a.eval(pt)?.to_q())?),
            E::Let(_, e) => e.eval(pt)?,
            E::MatVec(name, transposed, w) => {
                let m = rotation_matrix(pt, name);
                let w = vector(w)?;
                Val::V(std::array::from_fn(|i| {
                    (0..3).fold(K::rat(BigRational::zero(), t), |acc, j| {
                        let mij = if *transposed { &m[j][i] } else { &m[i][j] };
                        acc.add(&mij.mul(&w[j]))
                    })
                }))
            }
            E::MatTrace(name) => {
                let m = rotation_matrix(pt, name);
                Val::S(m[0][0].add(&m[1][1]).add(&m[2][2]))
            }
            E::MatDet(name) => {
                let m = rotation_matrix(pt, name);
                let minor = |i: usize, j: usize, k: usize, l: usize| {
                    m[i][j].mul(&m[k][l]).sub(&m[i][l].mul(&m[k][j]))
                };
                Val::S(
                    m[0][0]
                        .mul(&minor(1, 1, 2, 2))
                        .sub(&m[0][1].mul(&minor(1, 0, 2, 2)))
                        .add(&m[0][2].mul(&minor(1, 0, 2, 1))),
                )
            }
            E::Parts(v, w) => {
                let [x, y, z] = vector(v)?;
                Val::Q([x, y, z, scalar(w)?])
            }
            E::QLit(c) => Val::Q([
                scalar(&c[0])?,
                scalar(&c[1])?,
                scalar(&c[2])?,
                scalar(&c[3])?,
            ]),
            E::VLit(c) => Val::V([scalar(&c[0])?, scalar(&c[1])?, scalar(&c[2])?]),
        })
    }

    /// The children of a node; with `mutable`, only those mutations may reach (a divisor is
    /// left alone: changing it would divide by something no assumption declares non-zero).
    fn children_mut(&mut self, mutable: bool) -> Vec<&mut E> {
        match self {
            E::Num(..)
            | E::Sym(..)
            | E::Comp(..)
            | E::VPart(_)
            | E::Unit(_)
            | E::MatTrace(_)
            | E::MatDet(_) => vec![],
            E::Let(_, e) => {
                if mutable {
                    vec![]
                } else {
                    vec![e]
                }
            }
            E::MatVec(_, _, w) => vec![w],
            E::Div(a, b) => {
                if mutable {
                    vec![a]
                } else {
                    vec![a, b]
                }
            }
            E::Neg(a)
            | E::Conj(a)
            | E::NormSq(a)
            | E::Pow(a, _)
            | E::ScalarOf(a)
            | E::VectorOf(a)
            | E::Inverse(a) => vec![a],
            E::Add(a, b)
            | E::Sub(a, b)
            | E::Mul(a, b)
            | E::Dot(a, b)
            | E::Cross(a, b)
            | E::Parts(a, b) => vec![a, b],
            E::QLit(c) => c.iter_mut().collect(),
            E::VLit(c) => c.iter_mut().collect(),
        }
    }

    /// A bound on the degree of the expression's components as polynomials in the free
    /// symbols, counting a quotient's numerator and denominator together (for the sizes the
    /// tests keep to).
    fn degree(&self) -> u32 {
        let d = |e: &E| e.degree();
        match self {
            E::Num(..) | E::Unit(_) => 0,
            E::Sym(..) | E::Comp(..) | E::VPart(_) => 1,
            E::Add(a, b) | E::Sub(a, b) | E::Parts(a, b) => d(a).max(d(b)),
            E::Mul(a, b) | E::Div(a, b) | E::Dot(a, b) | E::Cross(a, b) => d(a) + d(b),
            E::Neg(a) | E::Conj(a) | E::ScalarOf(a) | E::VectorOf(a) | E::Let(_, a) => d(a),
            E::NormSq(a) => 2 * d(a),
            E::Inverse(a) => 3 * d(a),
            E::Pow(a, n) if *n < 0 => 3 * d(a) * n.unsigned_abs(),
            E::Pow(a, n) => d(a) * n.unsigned_abs(),
            E::QLit(c) => c.iter().map(E::degree).max().unwrap_or(0),
            E::VLit(c) => c.iter().map(E::degree).max().unwrap_or(0),
            E::MatVec(_, _, w) => 2 + d(w),
            E::MatTrace(_) => 2,
            E::MatDet(_) => 6,
        }
    }

    /// The number of nodes mutations may reach.
    fn mutable_nodes(&mut self) -> usize {
        1 + self
            .children_mut(true)
            .into_iter()
            .map(|c| c.mutable_nodes())
            .sum::<usize>()
    }

    /// The names of the components the expression mentions.
    fn symbols(&self) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        let mut e = self.clone();
        e.collect_symbols(&mut out);
        out
    }

    fn collect_symbols(&mut self, out: &mut BTreeSet<String>) {
        match self {
            E::Sym(name, _) => out.extend(components(name)),
            E::Comp(name, c) => {
                out.insert(format!("{name}_{c}"));
            }
            E::VPart(name) => out.extend(VCOMPS.iter().map(|c| format!("{name}_{c}"))),
            E::MatVec(name, ..) | E::MatTrace(name) | E::MatDet(name) => {
                out.extend(components(name))
            }
            _ => {}
        }
        for c in self.children_mut(false) {
            c.collect_symbols(out);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Mutations.
// ---------------------------------------------------------------------------------------------

/// The mutations that apply at one node, as `(description, replacement)`.
fn mutations_at(e: &E) -> Vec<(&'static str, E)> {
    let mut out: Vec<(&'static str, E)> = Vec::new();
    match e {
        E::Num(n, d) => {
            out.push(("change a coefficient", E::Num(n + 1, d.clone())));
            out.push(("change a coefficient", E::Num(n.clone(), d + 1)));
            if !n.is_zero() {
                out.push(("flip a sign", E::Num(-n, d.clone())));
            }
        }
        E::Neg(a) => out.push(("flip a sign", (**a).clone())),
        E::Add(a, b) => out.push(("flip a sign", E::Sub(a.clone(), b.clone()))),
        E::Sub(a, b) => out.push(("flip a sign", E::Add(a.clone(), b.clone()))),
        E::Mul(a, b) if !(a.kind() == Kind::S && b.kind() == Kind::S) => out.push((
            "swap the factors of a product",
            E::Mul(b.clone(), a.clone()),
        )),
        E::Cross(a, b) => out.push((
            "swap the factors of a product",
            E::Cross(b.clone(), a.clone()),
        )),
        E::Conj(a) => out.push(("drop a conjugate", (**a).clone())),
        E::Pow(a, n) => out.push(("change an exponent", E::Pow(a.clone(), n + 1))),
        E::Sym(name, k) => {
            let pool: &[&'static str] = match k {
                Kind::S => &SCALARS,
                Kind::V => &VECTORS,
                Kind::Q => &QUATS,
            };
            for o in pool.iter().filter(|o| *o != name) {
                out.push(("a variable slip", E::Sym(o, *k)));
            }
        }
        E::Comp(name, c) => {
            let pool: &[char] = if VECTORS.contains(name) {
                &VCOMPS
            } else {
                &QCOMPS
            };
            for o in pool.iter().filter(|o| *o != c) {
                out.push(("a variable slip", E::Comp(name, *o)));
            }
        }
        _ => {}
    }
    out.push(("flip a sign", neg(e.clone())));
    out.push(("change a coefficient", mul(int(2), e.clone())));
    if e.kind() == Kind::Q && !matches!(e, E::Conj(_)) {
        out.push(("add a conjugate", conj(e.clone())));
    }
    out
}

/// Applies mutation `choice` at the `at`-th mutable node (pre-order); returns its description.
fn mutate(e: &mut E, at: &mut usize, choice: usize) -> Option<&'static str> {
    if *at == 0 {
        let ms = mutations_at(e);
        let (what, new) = ms[choice % ms.len()].clone();
        *e = new;
        return Some(what);
    }
    *at -= 1;
    for c in e.children_mut(true) {
        if let Some(w) = mutate(c, at, choice) {
            return Some(w);
        }
    }
    None
}

// ---------------------------------------------------------------------------------------------
// Cases: assumptions and a claim.
// ---------------------------------------------------------------------------------------------

/// An assumption in force for a claim.
#[derive(Clone, Debug, PartialEq)]
enum Assume {
    /// `assume |x| = 1` for a vector or quaternion symbol.
    Unit(&'static str),
    /// `assume TARGET = VALUE` for a scalar (`β`), a component (`p_w`) or a vector part
    /// (`q_v`); the value mentions neither the target's symbol nor an earlier target.
    Subst(&'static str, E),
    /// `assume D ≠ 0`.
    NonZero(E),
}

/// The components a substitution target replaces.
fn target_components(target: &str) -> Vec<String> {
    match target.strip_suffix("_v") {
        Some(sym) => VCOMPS.iter().map(|c| format!("{sym}_{c}")).collect(),
        None => vec![target.to_string()],
    }
}

/// The symbol a substitution target belongs to (`p` for `p_w`, `β` for `β`).
fn target_symbol(target: &str) -> &str {
    target.split('_').next().unwrap_or(target)
}

/// A claim `lhs = rhs` under some assumptions, made by `law` (and perhaps one mutation).
#[derive(Clone)]
struct Case {
    law: &'static str,
    assumes: Vec<Assume>,
    lhs: E,
    rhs: E,
    style: Style,
    /// The file starts with a decoy section, whose assumptions must not reach the claims.
    decoy: bool,
    /// The `let`s come before the assumptions (in the decoy section, if there is one): a `let`
    /// is evaluated where it is used, with the assumptions in force there.
    lets_first: bool,
    /// How many of the last assumptions (substitutions) are written as one `with` line in
    /// every chain instead.
    with: usize,
    /// The seed of the random points at which this file decides the ground truth.
    seed: u64,
}

/// The decoy section's assumptions: were they to leak into the next section, claims there
/// would change their truth.
const DECOY: &str = "section: decoy\nassume a = 2\nassume |q| = 1\nassume u_z = 0\n";

/// The `let` names.
const LET_NAMES: [&str; 2] = ["h1", "h2"];

/// The `let`s that `e` uses, inner ones first.
fn collect_lets(e: &E, out: &mut Vec<(&'static str, E)>) {
    let mut e = e.clone();
    collect_lets_mut(&mut e, out);
}

fn collect_lets_mut(e: &mut E, out: &mut Vec<(&'static str, E)>) {
    for c in e.children_mut(false) {
        collect_lets_mut(c, out);
    }
    if let E::Let(name, body) = e {
        if !out.iter().any(|(n, _)| n == name) {
            out.push((name, (**body).clone()));
        }
    }
}

/// Makes the `at`-th node (pre-order, `let` bodies included) the body of `let name`.
fn wrap_let(e: &mut E, at: &mut usize, name: &'static str) -> bool {
    if *at == 0 {
        let inner = std::mem::replace(e, int(0));
        *e = E::Let(name, bx(inner));
        return true;
    }
    *at -= 1;
    e.children_mut(false)
        .into_iter()
        .any(|c| wrap_let(c, at, name))
}

fn count_nodes(e: &mut E) -> usize {
    1 + e
        .children_mut(false)
        .into_iter()
        .map(count_nodes)
        .sum::<usize>()
}

impl Case {
    fn unit_symbols(&self) -> Vec<&'static str> {
        self.assumes
            .iter()
            .filter_map(|a| match a {
                Assume::Unit(s) => Some(*s),
                _ => None,
            })
            .collect()
    }

    fn substs(&self) -> impl Iterator<Item = (&'static str, &E)> {
        self.assumes.iter().filter_map(|a| match a {
            Assume::Subst(t, v) => Some((*t, v)),
            _ => None,
        })
    }

    fn substituted(&self) -> BTreeSet<String> {
        self.substs()
            .flat_map(|(t, _)| target_components(t))
            .collect()
    }

    fn nonzero(&self) -> impl Iterator<Item = &E> {
        self.assumes.iter().filter_map(|a| match a {
            Assume::NonZero(d) => Some(d),
            _ => None,
        })
    }

    /// Whether `a` can be added: at most two unit constraints, never a unit constraint and a
    /// substitution on one symbol, one substitution per target, and a substitution's value
    /// mentions neither its own symbol nor an earlier target.
    fn admits(&self, a: &Assume) -> bool {
        let units = self.unit_symbols();
        let substs: Vec<&str> = self.substs().map(|(t, _)| t).collect();
        match a {
            Assume::Unit(s) => {
                units.len() < 2
                    && !units.contains(s)
                    && !substs.iter().any(|t| target_symbol(t) == *s)
            }
            Assume::Subst(t, v) => {
                let mentioned = v.symbols();
                let own = components(target_symbol(t));
                !units.contains(&target_symbol(t))
                    && !substs.iter().any(|o| target_symbol(o) == target_symbol(t))
                    && !own.iter().any(|c| mentioned.contains(c))
                    && !self.substituted().iter().any(|c| mentioned.contains(c))
            }
            Assume::NonZero(_) => true,
        }
    }

    fn e(&self, e: &E) -> String {
        e.src(self.style)
    }

    /// The substitutions written as a `with` line.
    fn with_substs(&self) -> Vec<(&'static str, &E)> {
        self.assumes[self.assumes.len() - self.with..]
            .iter()
            .map(|a| match a {
                Assume::Subst(t, v) => (*t, v),
                _ => panic!("a `with` line holds substitutions only"),
            })
            .collect()
    }

    /// The declarations, the `let`s that `sides` use, and the assumptions (but those written
    /// as a `with` line).
    fn header(&self, sides: &[&E]) -> String {
        let mut lets = Vec::new();
        for e in sides {
            collect_lets(e, &mut lets);
        }
        let lets: String = lets
            .iter()
            .map(|(n, body)| format!("let {n} = {}\n", self.e(body)))
            .collect();
        let mut s = String::from("quaternion p, q\nvector u, v\nscalar a, beta\n");
        if self.decoy {
            s.push_str(DECOY);
        }
        if self.lets_first {
            s.push_str(&lets);
        }
        if self.decoy {
            s.push_str("section: the claims\n");
        }
        let n = self.assumes.len() - self.with;
        for a in &self.assumes[..n] {
            s.push_str(&match a {
                Assume::Unit(x) => format!("assume |{}| = 1\n", self.style.name(x)),
                Assume::Subst(t, v) => format!("assume {} = {}\n", self.style.name(t), self.e(v)),
                Assume::NonZero(d) => format!("assume {} {} 0\n", self.e(d), self.style.ne()),
            });
        }
        if !self.lets_first {
            s.push_str(&lets);
        }
        s
    }

    /// `claim FIRST` and its steps `REL EXPR [erratum "NOTE"]`, with the `with` line if any;
    /// a single step without a `with` line on one line.
    fn chain(&self, first: &E, steps: &[(&str, &E, Option<&str>)]) -> String {
        let with = self.with_substs();
        let mut s = format!("claim {}", self.e(first));
        if !with.is_empty() {
            let substs: Vec<String> = with
                .iter()
                .map(|(t, v)| format!("{} = {}", self.style.name(t), self.e(v)))
                .collect();
            s.push_str(&format!("\n  with {}", substs.join(", ")));
        }
        for (rel, e, erratum) in steps {
            let sep = if steps.len() == 1 && with.is_empty() {
                " "
            } else {
                "\n  "
            };
            s.push_str(&format!("{sep}{rel} {}", self.e(e)));
            if let Some(note) = erratum {
                s.push_str(&format!(" erratum \"{note}\""));
            }
        }
        s.push('\n');
        s
    }

    /// `claim lhs REL rhs`.
    fn claim(&self, rel: &str) -> String {
        self.chain(&self.lhs, &[(rel, &self.rhs, None)])
    }

    /// The same case with other sides.
    fn with_sides(&self, lhs: E, rhs: E) -> Case {
        Case {
            lhs,
            rhs,
            ..self.clone()
        }
    }
}

impl fmt::Debug for Case {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "[{}]\n{}{}",
            self.law,
            self.header(&[&self.lhs, &self.rhs]),
            self.claim("=")
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Points: random ones for the ground truth, completed witnesses for the separation check.
// ---------------------------------------------------------------------------------------------

/// Values of every component, in ℚ(g1, g2).
struct Point {
    t: Rc<Tower>,
    vals: BTreeMap<String, K>,
}

impl Point {
    fn get(&self, name: &str) -> K {
        self.vals
            .get(name)
            .cloned()
            .unwrap_or_else(|| panic!("no value for {name}"))
    }

    /// Replaces every substituted component by its value, in the order of the assumptions.
    /// `None` when a value divides by zero.
    fn substitute(&mut self, case: &Case) -> Option<()> {
        for (target, value) in case.substs() {
            let comps = value.eval(self)?.comps();
            for (c, v) in target_components(target).into_iter().zip(comps) {
                self.vals.insert(c, v);
            }
        }
        Some(())
    }

    /// Both sides, when every side condition is non-zero and both sides evaluate.
    fn sides(&self, case: &Case) -> Option<(Val, Val)> {
        for d in case.nonzero() {
            if d.eval(self)?.is_zero() {
                return None;
            }
        }
        Some((case.lhs.eval(self)?, case.rhs.eval(self)?))
    }
}

/// A small deterministic generator (xorshift64*), for the ground-truth points.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A rational `n/d` with `|n| ≤ 30` and `d ≤ 7`: some 300 values, so that a non-zero
    /// polynomial of moderate degree rarely vanishes at 20 random points.
    fn rat(&mut self) -> BigRational {
        let n = (self.next() % 61) as i64 - 30;
        let d = (self.next() % 7) as i64 + 1;
        q(n, d)
    }
}

/// A random rational point satisfying the case's unit constraints and substitutions (side
/// conditions are checked by [`Point::sides`]). A unit point is the inverse stereographic image
/// of a random rational point, so it is rational and exactly on the sphere.
fn random_point(case: &Case, rng: &mut Rng) -> Option<Point> {
    let t = Rc::new(Tower {
        r1: BigRational::zero(),
        r2: BigRational::zero(),
    });
    let mut vals = BTreeMap::new();
    for c in all_components() {
        vals.insert(c, K::rat(rng.rat(), &t));
    }
    for s in case.unit_symbols() {
        let names = components(s);
        let x: Vec<BigRational> = (0..names.len() - 1).map(|_| rng.rat()).collect();
        let n2: BigRational = x.iter().map(|x| x * x).sum();
        let den = BigRational::one() + &n2;
        let mut coords: Vec<BigRational> = x.iter().map(|x| q(2, 1) * x / &den).collect();
        coords.push((BigRational::one() - &n2) / &den);
        // Rotate the coordinates so that every component is sometimes the "last" one.
        let k = (rng.next() % names.len() as u64) as usize;
        coords.rotate_left(k);
        for (name, v) in names.iter().zip(coords) {
            vals.insert(name.clone(), K::rat(v, &t));
        }
    }
    let mut pt = Point { t, vals };
    pt.substitute(case)?;
    Some(pt)
}

fn same(a: &Val, b: &Val) -> bool {
    let k = common_kind(a.kind(), b.kind());
    a.lift(k) == b.lift(k)
}

/// What our own arithmetic says about a claim.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Truth {
    /// `lhs = rhs`: `false` when the sides differ at some random point (then certainly),
    /// `true` when they agree at 20 random points (then taken as probably true).
    eq: bool,
    /// `lhs ~ rhs` likewise; `None` when the points do not decide it (each point has
    /// `lhs = rhs` or `lhs = -rhs`, but neither holds at all of them).
    sim: Option<bool>,
}

/// The ground truth, or `None` when too few random points satisfy the side conditions.
fn ground_truth(case: &Case) -> Option<Truth> {
    let mut rng = Rng(case.seed | 1);
    let (mut points, mut all_eq, mut all_neg, mut apart) = (0, true, true, false);
    for _ in 0..200 {
        let Some(pt) = random_point(case, &mut rng) else {
            continue;
        };
        let Some((l, r)) = pt.sides(case) else {
            continue;
        };
        let (eq, negated) = (same(&l, &r), same(&l, &r.neg()));
        all_eq &= eq;
        all_neg &= negated;
        apart |= !eq && !negated;
        points += 1;
        if points == 20 {
            break;
        }
    }
    if points < 20 {
        return None;
    }
    let sim = if all_eq || all_neg {
        Some(true)
    } else if apart {
        Some(false)
    } else {
        None
    };
    Some(Truth { eq: all_eq, sim })
}

/// Parses an exact value as the trace prints it: `-2/3`, `[a, b, c]` or `(x, y, z, w)`.
fn parse_value(s: &str) -> Option<Vec<BigRational>> {
    let s = s.trim();
    let inner = s
        .strip_prefix('[')
        .and_then(|t| t.strip_suffix(']'))
        .or_else(|| s.strip_prefix('(').and_then(|t| t.strip_suffix(')')))
        .unwrap_or(s);
    inner.split(',').map(|c| c.trim().parse().ok()).collect()
}

/// Counts of what the step and witness checks did.
#[derive(Default)]
struct WitnessStats {
    /// Steps checked.
    steps: Cell<usize>,
    /// Steps that ran out of the work budget (see [`out_of_budget`]).
    out_of_budget: Cell<usize>,
    /// Steps excluded by [`degree_limit_under_rational_substitution`].
    degree_limit: Cell<usize>,
    /// Witnesses checked.
    checked: Cell<usize>,
    /// Witnesses that left out a component of a unit-constrained symbol.
    completed_on_sphere: Cell<usize>,
    /// Witnesses whose completion needed an irrational square root (computed in ℚ(g1, g2)).
    irrational: Cell<usize>,
    /// Witnesses with two unit-constrained symbols.
    two_spheres: Cell<usize>,
    /// Reported values (lhs, rhs, residuals) found equal to our own.
    values_compared: Cell<usize>,
    /// Reported values that are not plain rationals (not compared).
    values_unparsed: Cell<usize>,
}

fn bump(c: &Cell<usize>) {
    c.set(c.get() + 1);
}

/// The square root of `rest` in the tower being built: rational if `rest` is a square, else a
/// multiple of an existing root, else a new root.
fn adjoin_sqrt(rest: &BigRational, radicands: &mut Vec<BigRational>) -> (usize, BigRational) {
    if let Some(s) = rational_sqrt(rest) {
        return (0, s);
    }
    for (i, r) in radicands.iter().enumerate() {
        // √rest = √(rest r) / r · √r when rest r is a square.
        if let Some(s) = rational_sqrt(&(rest * r)) {
            return (i + 1, s / r);
        }
    }
    assert!(radicands.len() < 2, "at most two unit constraints");
    radicands.push(rest.clone());
    (radicands.len(), BigRational::one())
}

/// Checks that `w` satisfies every assumption of `case` and separates the two sides (for `~`,
/// from both `rhs` and `-rhs`) by our own arithmetic, and that the values the trace reports
/// are ours. Components the witness leaves out did not matter (the engine names only the
/// symbols that occur, and drops a unit-constrained component its normal form eliminated), so
/// the witness is completed in three ways consistent with the assumptions — left-out free
/// components 0, then other values; the rest of a unit sphere's radius on the first or last
/// left-out component, with either sign — and every completion that satisfies the side
/// conditions must separate the sides.
fn check_witness(case: &Case, w: &Witness, sim: bool, stats: &WitnessStats) -> Result<(), String> {
    let known: BTreeSet<String> = all_components().into_iter().collect();
    let substituted = case.substituted();
    let mut given: BTreeMap<String, BigRational> = BTreeMap::new();
    for (name, value) in &w.point {
        if !known.contains(name) {
            return Err(format!("the witness names an unknown symbol {name}"));
        }
        let v: BigRational = value
            .parse()
            .map_err(|_| format!("the witness value {name} = {value} is not a rational"))?;
        if given.insert(name.clone(), v).is_some() {
            return Err(format!("the witness names {name} twice"));
        }
    }
    bump(&stats.checked);

    // The unit-constrained symbols: the given components must leave room on each sphere.
    let units = case.unit_symbols();
    if units.len() == 2 {
        bump(&stats.two_spheres);
    }
    let mut radicands = Vec::new();
    let mut missing: BTreeMap<String, (Vec<String>, (usize, BigRational))> = BTreeMap::new();
    for s in &units {
        let mut rest = BigRational::one();
        let mut left_out = Vec::new();
        for c in components(s) {
            match given.get(&c) {
                Some(v) => rest -= v * v,
                None => left_out.push(c),
            }
        }
        if rest.is_negative() || (left_out.is_empty() && !rest.is_zero()) {
            return Err(format!(
                "the witness is off the unit sphere |{s}| = 1: the given components' squares sum to {}",
                BigRational::one() - &rest
            ));
        }
        if !left_out.is_empty() {
            bump(&stats.completed_on_sphere);
            let root = adjoin_sqrt(&rest, &mut radicands);
            if root.0 != 0 {
                bump(&stats.irrational);
            }
            missing.insert(s.to_string(), (left_out, root));
        }
    }
    let zero = BigRational::zero();
    let t = Rc::new(Tower {
        r1: radicands.first().cloned().unwrap_or_else(|| zero.clone()),
        r2: radicands.get(1).cloned().unwrap_or_else(|| zero.clone()),
    });

    let residuals: Vec<&str> = w.residual.split("; lhs + rhs = ").collect();
    if sim != (residuals.len() == 2) {
        return Err(format!("unexpected residual {:?}", w.residual));
    }
    let reported: Vec<(&str, Option<Vec<BigRational>>)> = [
        ("lhs", w.lhs.as_str()),
        ("rhs", w.rhs.as_str()),
        ("lhs - rhs", residuals[0]),
    ]
    .into_iter()
    .chain(residuals.get(1).map(|s| ("lhs + rhs", *s)))
    .map(|(what, s)| (what, parse_value(s)))
    .collect();

    let mut valid = 0;
    for completion in 0..3 {
        let mut vals = BTreeMap::new();
        let mut free_index = 0;
        for c in all_components() {
            let v = if let Some(v) = given.get(&c) {
                K::rat(v.clone(), &t)
            } else if let Some((left_out, (which, coeff))) =
                missing.values().find(|(l, _)| l.contains(&c))
            {
                let slot = if completion == 1 {
                    left_out.len() - 1
                } else {
                    0
                };
                if left_out[slot] != c {
                    K::rat(zero.clone(), &t)
                } else {
                    let root = if *which == 0 {
                        K::rat(coeff.clone(), &t)
                    } else {
                        K::root(*which, coeff.clone(), &t)
                    };
                    if completion == 2 {
                        root.neg()
                    } else {
                        root
                    }
                }
            } else if substituted.contains(&c) {
                // Filled in by the substitutions below.
                K::rat(zero.clone(), &t)
            } else {
                free_index += 1;
                let v = match completion {
                    0 => zero.clone(),
                    1 => q(free_index, 1),
                    _ => q(-2 * free_index - 1, 3),
                };
                K::rat(v, &t)
            };
            vals.insert(c, v);
        }
        let mut pt = Point { t: t.clone(), vals };
        if pt.substitute(case).is_none() {
            continue;
        }
        for c in &substituted {
            if let Some(v) = given.get(c) {
                if pt.get(c).as_rational() != Some(v) {
                    return Err(format!(
                        "the witness has {c} = {v}, but the substitution gives {:?}",
                        pt.get(c)
                    ));
                }
            }
        }
        let Some((l, r)) = pt.sides(case) else {
            continue;
        };
        valid += 1;
        if same(&l, &r) {
            return Err(format!(
                "the two sides are equal at the witness (completion {completion})"
            ));
        }
        if sim && same(&l, &r.neg()) {
            return Err(format!(
                "lhs = -rhs at the witness of a `~` (completion {completion})"
            ));
        }
        let k = common_kind(l.kind(), r.kind());
        let (l, r) = (l.lift(k), r.lift(k));
        let ours = [l.clone(), r.clone(), l.map2(&r, K::sub), l.map2(&r, K::add)];
        for ((what, rep), mine) in reported.iter().zip(&ours) {
            let Some(rep) = rep else {
                bump(&stats.values_unparsed);
                continue;
            };
            let mine = mine.comps();
            let agree = mine.len() == rep.len()
                && mine
                    .iter()
                    .zip(rep)
                    .all(|(m, r)| m.as_rational() == Some(r));
            if !agree {
                return Err(format!(
                    "the trace reports {what} = {rep:?}, our own arithmetic gives {mine:?} (completion {completion})"
                ));
            }
            bump(&stats.values_compared);
        }
    }
    if valid == 0 {
        return Err("no completion of the witness satisfies the side conditions".into());
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Random expressions.
// ---------------------------------------------------------------------------------------------

/// Integers near 2^31, 2^32, 2^53, 2^62, 2^63, 2^64, √(2^63), 2^127 and beyond.
const BIG: [&str; 14] = [
    "2147483647",
    "4294967297",
    "3037000499",
    "3037000500",
    "9007199254740993",
    "4611686018427387904",
    "9223372036854775807",
    "9223372036854775808",
    "18446744073709551615",
    "18446744073709551617",
    "10000000000000000000",
    "170141183460469231731687303715884105727",
    "170141183460469231731687303715884105728",
    "36472996377170786403",
];

fn num() -> BoxedStrategy<E> {
    prop_oneof![
        6 => (0i64..=3).prop_map(int),
        2 => (-5i64..=5, 2i64..=5).prop_map(|(n, d)| E::Num(BigInt::from(n), BigInt::from(d))),
        // Numbers around the limits of machine integers, for the exact arithmetic's fast
        // paths and their fallbacks.
        1 => (prop::sample::select(BIG.to_vec()), any::<bool>(), any::<bool>(), 1i64..=7)
            .prop_map(|(big, negative, over, small)| {
                let mut n: BigInt = big.parse().expect("a decimal integer");
                if negative {
                    n = -n;
                }
                if over {
                    E::Num(BigInt::from(small), n.abs())
                } else {
                    E::Num(n, BigInt::from(small))
                }
            }),
    ]
    .boxed()
}

fn leaf(kind: Kind) -> BoxedStrategy<E> {
    match kind {
        Kind::S => prop_oneof![
            2 => num(),
            3 => prop::sample::select(SCALARS.to_vec()).prop_map(|s| E::Sym(s, Kind::S)),
            1 => (prop::sample::select(QUATS.to_vec()), prop::sample::select(QCOMPS.to_vec()))
                .prop_map(|(s, c)| E::Comp(s, c)),
            1 => (prop::sample::select(VECTORS.to_vec()), prop::sample::select(VCOMPS.to_vec()))
                .prop_map(|(s, c)| E::Comp(s, c)),
        ]
        .boxed(),
        Kind::V => prop_oneof![
            4 => prop::sample::select(VECTORS.to_vec()).prop_map(|s| E::Sym(s, Kind::V)),
            1 => prop::sample::select(QUATS.to_vec()).prop_map(E::VPart),
            1 => (num(), leaf(Kind::S), num()).prop_map(|(a, b, c)| E::VLit(Box::new([a, b, c]))),
        ]
        .boxed(),
        Kind::Q => prop_oneof![
            5 => prop::sample::select(QUATS.to_vec()).prop_map(|s| E::Sym(s, Kind::Q)),
            1 => prop::sample::select(vec!['i', 'j', 'k']).prop_map(E::Unit),
            1 => (num(), num(), num(), num()).prop_map(|(a, b, c, d)| E::QLit(Box::new([a, b, c, d]))),
        ]
        .boxed(),
    }
}

/// Random expressions of each kind, up to a depth.
#[derive(Clone)]
struct Gen {
    s: BoxedStrategy<E>,
    v: BoxedStrategy<E>,
    q: BoxedStrategy<E>,
}

impl Gen {
    fn new(depth: usize) -> Gen {
        let mut g = Gen {
            s: leaf(Kind::S),
            v: leaf(Kind::V),
            q: leaf(Kind::Q),
        };
        for _ in 0..depth {
            let Gen { s, v, q } = g.clone();
            let s2 = prop_oneof![
                4 => leaf(Kind::S),
                1 => (s.clone(), s.clone()).prop_map(|(a, b)| add(a, b)),
                1 => (s.clone(), s.clone()).prop_map(|(a, b)| sub(a, b)),
                1 => s.clone().prop_map(neg),
                2 => (s.clone(), s.clone()).prop_map(|(a, b)| mul(a, b)),
                1 => (v.clone(), v.clone()).prop_map(|(a, b)| dot(a, b)),
                1 => v.clone().prop_map(normsq),
                1 => q.clone().prop_map(normsq),
                1 => q.clone().prop_map(scalar_of),
                1 => (leaf(Kind::S), 2i32..=3).prop_map(|(a, n)| pow(a, n)),
            ]
            .boxed();
            let v2 = prop_oneof![
                4 => leaf(Kind::V),
                1 => (v.clone(), v.clone()).prop_map(|(a, b)| add(a, b)),
                1 => (v.clone(), v.clone()).prop_map(|(a, b)| sub(a, b)),
                1 => v.clone().prop_map(neg),
                2 => (s.clone(), v.clone()).prop_map(|(a, b)| mul(a, b)),
                1 => (v.clone(), s.clone()).prop_map(|(a, b)| mul(a, b)),
                2 => (v.clone(), v.clone()).prop_map(|(a, b)| cross(a, b)),
                1 => q.clone().prop_map(vector_of),
                1 => (s.clone(), s.clone(), s.clone()).prop_map(|(a, b, c)| E::VLit(Box::new([a, b, c]))),
            ]
            .boxed();
            let q2 = prop_oneof![
                4 => leaf(Kind::Q),
                1 => (q.clone(), q.clone()).prop_map(|(a, b)| add(a, b)),
                1 => (q.clone(), q.clone()).prop_map(|(a, b)| sub(a, b)),
                1 => q.clone().prop_map(neg),
                3 => (q.clone(), q.clone()).prop_map(|(a, b)| mul(a, b)),
                1 => (s.clone(), q.clone()).prop_map(|(a, b)| mul(a, b)),
                1 => (q.clone(), s.clone()).prop_map(|(a, b)| mul(a, b)),
                2 => q.clone().prop_map(conj),
                1 => (leaf(Kind::Q), 2i32..=3).prop_map(|(a, n)| pow(a, n)),
                1 => (v.clone(), s.clone()).prop_map(|(a, b)| parts(a, b)),
                1 => (s.clone(), s.clone(), s.clone(), s.clone())
                    .prop_map(|(a, b, c, d)| E::QLit(Box::new([a, b, c, d]))),
                1 => (q.clone(), v.clone()).prop_map(|(a, b)| add(a, b)),
                1 => (v.clone(), q.clone()).prop_map(|(a, b)| mul(a, b)),
                1 => (v.clone(), v.clone()).prop_map(|(a, b)| mul(a, b)),
            ]
            .boxed();
            g = Gen {
                s: s2,
                v: v2,
                q: q2,
            };
        }
        g
    }
}

// ---------------------------------------------------------------------------------------------
// Laws.
// ---------------------------------------------------------------------------------------------

/// A law instance before extra assumptions: name, assumptions, lhs, rhs.
type Inst = (&'static str, Vec<Assume>, E, E);

fn inst(name: &'static str, l: E, r: E) -> Inst {
    (name, vec![], l, r)
}

/// The divisors that division laws use, each with its `assume D ≠ 0`.
fn divisor() -> BoxedStrategy<E> {
    prop::sample::select(vec![
        E::Sym("a", Kind::S),
        E::Sym("β", Kind::S),
        mul(E::Sym("a", Kind::S), E::Sym("β", Kind::S)),
        add(E::Sym("a", Kind::S), int(1)),
        sub(E::Sym("a", Kind::S), E::Sym("β", Kind::S)),
        normsq(E::Sym("u", Kind::V)),
        normsq(E::Sym("p", Kind::Q)),
        E::Comp("q", 'w'),
    ])
    .boxed()
}

/// The laws, applied to sub-expressions from `g`; division and inverses, whose rational
/// functions grow fast, take theirs from the shallower `small`.
fn laws(g: &Gen, small: &Gen) -> BoxedStrategy<Inst> {
    let (s, v, q) = (g.s.clone(), g.v.clone(), g.q.clone());
    let sv_or_q = prop_oneof![v.clone(), q.clone()].boxed();
    let any_sq = prop_oneof![s.clone(), q.clone()].boxed();
    fn p_sym() -> E {
        E::Sym("p", Kind::Q)
    }
    fn q_sym() -> E {
        E::Sym("q", Kind::Q)
    }
    fn u_sym() -> E {
        E::Sym("u", Kind::V)
    }
    let ring = prop_oneof![
        (q.clone(), q.clone(), q.clone()).prop_map(|(x, y, z)| inst(
            "left distributivity",
            mul(x.clone(), add(y.clone(), z.clone())),
            add(mul(x.clone(), y), mul(x, z))
        )),
        (q.clone(), q.clone(), q.clone()).prop_map(|(x, y, z)| inst(
            "right distributivity",
            mul(add(y.clone(), z.clone()), x.clone()),
            add(mul(y, x.clone()), mul(z, x))
        )),
        (s.clone(), v.clone(), v.clone()).prop_map(|(a, x, y)| inst(
            "scalar distributivity",
            mul(a.clone(), sub(x.clone(), y.clone())),
            sub(mul(a.clone(), x), mul(a, y))
        )),
        (q.clone(), q.clone(), q.clone()).prop_map(|(x, y, z)| inst(
            "associativity",
            mul(mul(x.clone(), y.clone()), z.clone()),
            mul(x, mul(y, z))
        )),
        (s.clone(), sv_or_q.clone()).prop_map(|(a, x)| inst(
            "scalar commutativity",
            mul(a.clone(), x.clone()),
            mul(x, a)
        )),
        (s.clone(), s.clone(), sv_or_q.clone()).prop_map(|(a, b, x)| inst(
            "scalar associativity",
            mul(mul(a.clone(), b.clone()), x.clone()),
            mul(a, mul(b, x))
        )),
        (any_sq.clone(), 2i32..=3).prop_map(|(x, n)| {
            let mut r = x.clone();
            for _ in 1..n {
                r = mul(r, x.clone());
            }
            inst("powers", pow(x, n), r)
        }),
        (q.clone(), q.clone()).prop_map(|(x, y)| inst(
            "subtraction",
            sub(add(x.clone(), y.clone()), y),
            x
        )),
        (v.clone(), q.clone()).prop_map(|(x, y)| inst(
            "a vector is a pure quaternion",
            add(x.clone(), y.clone()),
            parts(add(x, vector_of(y.clone())), scalar_of(y))
        )),
    ];
    let conjugate = prop_oneof![
        (q.clone(), q.clone()).prop_map(|(x, y)| inst(
            "conjugate of a product",
            conj(mul(x.clone(), y.clone())),
            mul(conj(y), conj(x))
        )),
        q.clone()
            .prop_map(|x| inst("double conjugate", conj(conj(x.clone())), x)),
        (q.clone(), q.clone()).prop_map(|(x, y)| inst(
            "conjugate of a sum",
            conj(add(x.clone(), y.clone())),
            add(conj(x), conj(y))
        )),
        (s.clone(), q.clone()).prop_map(|(a, x)| inst(
            "conjugate of a scalar multiple",
            conj(mul(a.clone(), x.clone())),
            mul(a, conj(x))
        )),
        q.clone().prop_map(|x| inst(
            "conjugate by parts",
            conj(x.clone()),
            parts(neg(vector_of(x.clone())), scalar_of(x))
        )),
    ];
    let norm = prop_oneof![
        (q.clone(), q.clone()).prop_map(|(x, y)| inst(
            "norm of a product",
            normsq(mul(x.clone(), y.clone())),
            mul(normsq(x), normsq(y))
        )),
        q.clone()
            .prop_map(|x| inst("q q* = |q|²", mul(x.clone(), conj(x.clone())), normsq(x))),
        q.clone()
            .prop_map(|x| inst("q* q = |q|²", mul(conj(x.clone()), x.clone()), normsq(x))),
        q.clone().prop_map(|x| inst(
            "norm by parts",
            normsq(x.clone()),
            add(
                pow(scalar_of(x.clone()), 2),
                dot(vector_of(x.clone()), vector_of(x))
            )
        )),
        v.clone()
            .prop_map(|x| inst("|v|² = v · v", normsq(x.clone()), dot(x.clone(), x))),
    ];
    let vector = prop_oneof![
        (v.clone(), v.clone(), v.clone()).prop_map(|(a, b, c)| inst(
            "triple cross product",
            cross(a.clone(), cross(b.clone(), c.clone())),
            sub(mul(dot(a.clone(), c.clone()), b.clone()), mul(dot(a, b), c))
        )),
        (v.clone(), v.clone()).prop_map(|(a, b)| inst(
            "a · (a × b) = 0",
            dot(a.clone(), cross(a, b)),
            int(0)
        )),
        (v.clone(), v.clone()).prop_map(|(a, b)| inst(
            "(a × b) · b = 0",
            dot(cross(a, b.clone()), b),
            int(0)
        )),
        (v.clone(), v.clone()).prop_map(|(a, b)| inst(
            "anticommutativity of ×",
            cross(a.clone(), b.clone()),
            neg(cross(b, a))
        )),
        (v.clone(), v.clone(), v.clone()).prop_map(|(a, b, c)| inst(
            "triple product",
            dot(cross(a.clone(), b.clone()), c.clone()),
            dot(a, cross(b, c))
        )),
        (v.clone(), v.clone()).prop_map(|(a, b)| inst(
            "Lagrange's identity",
            normsq(cross(a.clone(), b.clone())),
            sub(mul(normsq(a.clone()), normsq(b.clone())), pow(dot(a, b), 2))
        )),
        (v.clone(), v.clone()).prop_map(|(a, b)| inst(
            "the product of pure quaternions",
            mul(a.clone(), b.clone()),
            parts(cross(a.clone(), b.clone()), neg(dot(a, b)))
        )),
        (v.clone(), v.clone()).prop_map(|(a, b)| inst(
            "a × a = 0",
            cross(add(a.clone(), b.clone()), add(b, a)),
            zero_vector()
        )),
    ];
    let lecture = prop_oneof![
        (q.clone(), q.clone()).prop_map(|(x, y)| inst(
            "Eq. 1: the Hamilton product by parts",
            mul(x.clone(), y.clone()),
            parts(
                add(
                    add(
                        mul(scalar_of(x.clone()), vector_of(y.clone())),
                        mul(scalar_of(y.clone()), vector_of(x.clone()))
                    ),
                    cross(vector_of(x.clone()), vector_of(y.clone()))
                ),
                sub(
                    mul(scalar_of(x.clone()), scalar_of(y.clone())),
                    dot(vector_of(x), vector_of(y))
                )
            )
        )),
        (q.clone(), v.clone()).prop_map(|(x, w)| inst(
            "q p q* of a pure p has scalar part 0",
            scalar_of(mul(mul(x.clone(), parts(w, int(0))), conj(x))),
            int(0)
        )),
        q.clone().prop_map(|x| (
            "q p q* with p_w = 0 has scalar part 0",
            vec![Assume::Subst("p_w", int(0))],
            scalar_of(mul(mul(x.clone(), p_sym()), conj(x))),
            int(0)
        )),
        (q.clone(), v.clone()).prop_map(|(x, w)| {
            let (xv, xw) = (vector_of(x.clone()), scalar_of(x.clone()));
            inst(
                "the rotation formula",
                vector_of(mul(mul(x.clone(), parts(w.clone(), int(0))), conj(x))),
                add(
                    add(
                        mul(
                            sub(pow(xw.clone(), 2), dot(xv.clone(), xv.clone())),
                            w.clone(),
                        ),
                        mul(mul(int(2), dot(xv.clone(), w.clone())), xv.clone()),
                    ),
                    mul(mul(int(2), xw), cross(xv, w)),
                ),
            )
        }),
        Just((
            "q p q* with p_w = 0, by parts",
            vec![Assume::Subst("p_w", int(0))],
            mul(mul(q_sym(), p_sym()), conj(q_sym())),
            parts(
                add(
                    add(
                        mul(
                            sub(pow(E::Comp("q", 'w'), 2), dot(E::VPart("q"), E::VPart("q"))),
                            E::VPart("p")
                        ),
                        mul(
                            mul(int(2), dot(E::VPart("q"), E::VPart("p"))),
                            E::VPart("q")
                        ),
                    ),
                    mul(
                        mul(int(2), E::Comp("q", 'w')),
                        cross(E::VPart("q"), E::VPart("p"))
                    ),
                ),
                int(0)
            )
        )),
    ];
    let unit = prop_oneof![
        v.clone().prop_map(move |w| (
            "unit: matrix(q) w = vector(q (w, 0) q*)",
            vec![Assume::Unit("q")],
            E::MatVec("q", false, bx(w.clone())),
            vector_of(mul(mul(q_sym(), parts(w, int(0))), conj(q_sym())))
        )),
        v.clone().prop_map(move |w| (
            "unit: transpose(matrix(q)) w = vector(q* (w, 0) q)",
            vec![Assume::Unit("q")],
            E::MatVec("q", true, bx(w.clone())),
            vector_of(mul(mul(conj(q_sym()), parts(w, int(0))), q_sym()))
        )),
        v.clone().prop_map(move |w| (
            "unit: matrix(q) (transpose(matrix(q)) w) = w",
            vec![Assume::Unit("q")],
            E::MatVec("q", false, bx(E::MatVec("q", true, bx(w.clone())))),
            w
        )),
        Just((
            "unit: det(matrix(q)) = 1",
            vec![Assume::Unit("q")],
            E::MatDet("q"),
            int(1)
        )),
        Just((
            "unit: trace(matrix(q)) = 4 q_w² - 1",
            vec![Assume::Unit("q")],
            E::MatTrace("q"),
            sub(mul(int(4), pow(E::Comp("q", 'w'), 2)), int(1))
        )),
        Just((
            "unit: q q* = 1",
            vec![Assume::Unit("q")],
            mul(q_sym(), conj(q_sym())),
            int(1)
        )),
        Just((
            "unit: q* q = 1",
            vec![Assume::Unit("q")],
            mul(conj(q_sym()), q_sym()),
            int(1)
        )),
        Just((
            "unit: |q|² = 1",
            vec![Assume::Unit("q")],
            normsq(q_sym()),
            int(1)
        )),
        Just((
            "unit: inverse",
            vec![Assume::Unit("q")],
            inverse(q_sym()),
            conj(q_sym())
        )),
        q.clone().prop_map(move |x| (
            "unit: (q x q*) q = q x",
            vec![Assume::Unit("q")],
            mul(mul(mul(q_sym(), x.clone()), conj(q_sym())), q_sym()),
            mul(q_sym(), x)
        )),
        q.clone().prop_map(move |x| (
            "unit: q* (q x) = x",
            vec![Assume::Unit("q")],
            mul(conj(q_sym()), mul(q_sym(), x.clone())),
            x
        )),
        q.clone().prop_map(move |x| (
            "unit: |q x|² = |x|²",
            vec![Assume::Unit("q")],
            normsq(mul(q_sym(), x.clone())),
            normsq(x)
        )),
        v.clone().prop_map(move |w| (
            "unit: rotation keeps the length",
            vec![Assume::Unit("q")],
            normsq(mul(mul(q_sym(), parts(w.clone(), int(0))), conj(q_sym()))),
            normsq(w)
        )),
        Just((
            "unit: u · u = 1",
            vec![Assume::Unit("u")],
            dot(u_sym(), u_sym()),
            int(1)
        )),
        v.clone().prop_map(move |w| (
            "unit: u × (u × w) = (u · w) u - w",
            vec![Assume::Unit("u")],
            cross(u_sym(), cross(u_sym(), w.clone())),
            sub(mul(dot(u_sym(), w.clone()), u_sym()), w)
        )),
        v.clone().prop_map(move |w| (
            "unit: |u × w|² = |w|² - (u · w)²",
            vec![Assume::Unit("u")],
            normsq(cross(u_sym(), w.clone())),
            sub(normsq(w.clone()), pow(dot(u_sym(), w), 2))
        )),
    ];
    // From here on, the shallow sub-expressions.
    let (s, q) = (small.s.clone(), small.q.clone());
    let sv_or_q = prop_oneof![small.v.clone(), q.clone()].boxed();
    let division = prop_oneof![
        (divisor(), q.clone()).prop_map(|(d, x)| (
            "division: (x d) / d = x",
            vec![Assume::NonZero(d.clone())],
            div(mul(x.clone(), d.clone()), d),
            x
        )),
        (divisor(), sv_or_q.clone()).prop_map(|(d, x)| (
            "division: d (x / d) = x",
            vec![Assume::NonZero(d.clone())],
            mul(d.clone(), div(x.clone(), d)),
            x
        )),
        (divisor(), q.clone(), q.clone()).prop_map(|(d, x, y)| (
            "division: (x + y) / d = x / d + y / d",
            vec![Assume::NonZero(d.clone())],
            div(add(x.clone(), y.clone()), d.clone()),
            add(div(x, d.clone()), div(y, d))
        )),
        (divisor(), q.clone(), q.clone()).prop_map(|(d, x, y)| (
            "division: (x / d) y = (x y) / d",
            vec![Assume::NonZero(d.clone())],
            mul(div(x.clone(), d.clone()), y.clone()),
            div(mul(x, y), d)
        )),
        (divisor(), s.clone()).prop_map(|(d, x)| (
            "division: (x / d)² = x² / d²",
            vec![Assume::NonZero(d.clone())],
            pow(div(x.clone(), d.clone()), 2),
            div(pow(x, 2), pow(d, 2))
        )),
        (divisor(), sv_or_q.clone()).prop_map(|(d, x)| (
            "division: d⁻¹ x = x / d",
            vec![Assume::NonZero(d.clone())],
            mul(pow(d.clone(), -1), x.clone()),
            div(x, d)
        )),
    ];
    // Quaternion inverses need no assumption: an identity of rational functions holds wherever
    // both sides are defined (a sub-expression that is identically zero makes the claim
    // undefined, and the case is skipped).
    let inverses = prop_oneof![
        q.clone().prop_map(|x| inst(
            "inverse",
            mul(inverse(x.clone()), normsq(x.clone())),
            conj(x)
        )),
        q.clone()
            .prop_map(|x| inst("x⁻¹ = inverse(x)", pow(x.clone(), -1), inverse(x))),
        q.clone()
            .prop_map(|x| inst("x⁻¹ x = 1", mul(pow(x.clone(), -1), x), int(1))),
        (q.clone(), q.clone()).prop_map(|(x, y)| inst(
            "(x y)⁻¹ = y⁻¹ x⁻¹",
            pow(mul(x.clone(), y.clone()), -1),
            mul(pow(y, -1), pow(x, -1))
        )),
        q.clone().prop_map(|x| inst(
            "inverse(x) = x* / |x|²",
            inverse(x.clone()),
            div(conj(x.clone()), normsq(x))
        )),
        (q.clone(), q.clone(), v.clone()).prop_map(|(x, y, w)| {
            let p = parts(w, int(0));
            inst(
                "rotations compose",
                mul(
                    mul(x.clone(), mul(mul(y.clone(), p.clone()), conj(y.clone()))),
                    conj(x.clone()),
                ),
                mul(mul(mul(x.clone(), y.clone()), p), conj(mul(x, y))),
            )
        }),
    ];
    prop_oneof![
        1 => inverses,
        3 => ring,
        2 => conjugate,
        2 => norm,
        2 => vector,
        2 => lecture,
        2 => unit,
        2 => division,
    ]
    .boxed()
}

/// The substitutions a case may get on top of its law's assumptions.
fn extra_subst(g: &Gen) -> BoxedStrategy<Assume> {
    prop_oneof![
        g.s.clone().prop_map(|v| Assume::Subst("β", v)),
        g.s.clone().prop_map(|v| Assume::Subst("p_w", v)),
        g.s.clone().prop_map(|v| Assume::Subst("v_z", v)),
        g.v.clone().prop_map(|v| Assume::Subst("q_v", v)),
    ]
    .boxed()
}

/// A true case: a law instance under perhaps more assumptions (a law stays true under more
/// assumptions): up to two unit constraints, a substitution, a side condition. Also a spelling
/// and a seed for the ground-truth points.
/// The largest degree (see [`E::degree`]) of a side: larger cases take the engine seconds,
/// and are left out to keep the test fast.
const MAX_DEGREE: u32 = 16;

fn true_case() -> impl Strategy<Value = Case> {
    let extra_unit = prop_oneof![
        4 => Just(None),
        1 => prop::sample::select(vec!["p", "q", "u", "v"]).prop_map(Some),
    ];
    (
        laws(&Gen::new(DEPTH), &Gen::new(1)),
        extra_unit,
        prop::option::weighted(0.25, extra_subst(&Gen::new(1))),
        prop::option::weighted(0.15, divisor()),
        prop::collection::vec((any::<bool>(), any::<Index>()), 0..=2),
        (any::<u8>(), any::<u8>(), any::<u64>()),
    )
        .prop_map(
            |((law, assumes, lhs, rhs), unit, subst, nonzero, lets, (style, layout, seed))| {
                let mut case = Case {
                    law,
                    assumes,
                    lhs,
                    rhs,
                    style: Style::from_bits(style),
                    decoy: layout & 3 == 0,
                    lets_first: layout & 4 != 0,
                    with: 0,
                    seed,
                };
                let nonzero = nonzero.map(Assume::NonZero);
                for a in [unit.map(Assume::Unit), nonzero, subst]
                    .into_iter()
                    .flatten()
                {
                    if case.admits(&a) {
                        case.assumes.push(a);
                    }
                }
                // The extra substitution (last) may be a `with` line, if no side condition
                // mentions its target (a side condition is not part of the chain).
                if let Some(Assume::Subst(t, _)) = case.assumes.last() {
                    let comps = target_components(t);
                    let free = case
                        .nonzero()
                        .all(|d| !d.symbols().iter().any(|c| comps.contains(c)));
                    case.with = (free && layout & 8 != 0) as usize;
                }
                // A unit quaternion q may also be replaced, in a `with` line, by a rational
                // parametrisation of the sphere, which keeps the constraint.
                let q_free = case
                    .nonzero()
                    .all(|d| !d.symbols().iter().any(|c| c.starts_with("q_")));
                // Its components become quotients of degree 2 in `a` and `β`.
                let small = case.lhs.degree().max(case.rhs.degree()) <= MAX_DEGREE / 3;
                if case.unit_symbols().contains(&"q")
                    && q_free
                    && small
                    && case.with == 0
                    && case.substs().next().is_none()
                    && layout & 16 != 0
                {
                    let (a, b) = (E::Sym("a", Kind::S), E::Sym("β", Kind::S));
                    let r2 = add(pow(a.clone(), 2), pow(b.clone(), 2));
                    let den = add(int(1), r2.clone());
                    let v = E::VLit(Box::new([mul(int(2), a), mul(int(2), b), int(0)]));
                    case.assumes.push(Assume::Subst("q_v", div(v, den.clone())));
                    case.assumes
                        .push(Assume::Subst("q_w", div(sub(int(1), r2), den)));
                    case.with = 2;
                }
                for ((left, at), name) in lets.iter().zip(LET_NAMES) {
                    let side = if *left { &mut case.lhs } else { &mut case.rhs };
                    let mut i = at.index(count_nodes(side));
                    wrap_let(side, &mut i, name);
                }
                case
            },
        )
        .prop_filter("a side of too high a degree", |c| {
            c.lhs.degree().max(c.rhs.degree()) <= MAX_DEGREE
        })
}

/// Up to four candidate mutations of a true case: which side, which node, which mutation.
type Mutations = Vec<(bool, Index, usize)>;

fn mutated_case() -> impl Strategy<Value = (Case, Mutations)> {
    (
        true_case(),
        prop::collection::vec((any::<bool>(), any::<Index>(), 0usize..64), 4),
    )
}

/// The case with one mutation applied, and its description.
fn apply(case: &Case, (left, at, choice): &(bool, Index, usize)) -> (Case, &'static str) {
    let mut case = case.clone();
    let side = if *left { &mut case.lhs } else { &mut case.rhs };
    let mut i = at.index(side.mutable_nodes());
    let what = mutate(side, &mut i, *choice).expect("the index is in range");
    (case, what)
}

// ---------------------------------------------------------------------------------------------
// Running the engine.
// ---------------------------------------------------------------------------------------------

/// Checks the file and returns its steps, which must be `expected` in number.
fn engine_steps(text: &str, expected: usize) -> Result<Vec<StepTrace>, TestCaseError> {
    let start = std::time::Instant::now();
    let trace = check_source("soundness.proof", text);
    // `QUATLAB_SOUNDNESS_SLOW_MS=1000` reports every file that takes longer than that.
    if let Some(ms) = std::env::var("QUATLAB_SOUNDNESS_SLOW_MS")
        .ok()
        .and_then(|m| m.parse::<u128>().ok())
    {
        if start.elapsed().as_millis() > ms {
            eprintln!("slow file ({:?}):\n{text}", start.elapsed());
        }
    }
    if !trace.syntax_errors.is_empty() {
        return Err(fail(format!(
            "syntax errors in\n{text}\n{:?}",
            trace.syntax_errors
        )));
    }
    let steps: Vec<StepTrace> = trace
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Step(s) => Some(s.clone()),
            _ => None,
        })
        .collect();
    if steps.len() != expected {
        return Err(fail(format!(
            "{} steps where {expected} belong in\n{text}\n{}",
            steps.len(),
            steps.iter().map(describe).collect::<Vec<_>>().join("\n")
        )));
    }
    Ok(steps)
}

/// A failure; the first one is also printed at once, since shrinking a slow case can take
/// long.
fn fail(msg: String) -> TestCaseError {
    static REPORTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    if !REPORTED.swap(true, std::sync::atomic::Ordering::Relaxed) {
        eprintln!("first failure (before shrinking):\n{msg}");
    }
    TestCaseError::fail(msg)
}

fn describe(step: &StepTrace) -> String {
    format!(
        "line {} `{}`: {} ({}){}{}",
        step.line,
        step.relation,
        step.verdict.as_str(),
        step.message,
        step.diagnostic
            .as_ref()
            .map(|d| format!("\n{d}"))
            .unwrap_or_default(),
        step.witness
            .as_ref()
            .map(|w| format!(
                "\nwitness {:?}\nlhs {}\nrhs {}\nresidual {}",
                w.point, w.lhs, w.rhs, w.residual
            ))
            .unwrap_or_default()
    )
}

/// Asserts the verdict of a step; for a refuted `=` or `~`, an erratum, or a `≠` that holds,
/// also that it has a witness and that the witness is good.
fn expect(
    step: &StepTrace,
    verdict: Verdict,
    case: &Case,
    text: &str,
    stats: &WitnessStats,
) -> Result<(), TestCaseError> {
    bump(&stats.steps);
    if out_of_budget(step) {
        bump(&stats.out_of_budget);
        return Ok(());
    }
    if degree_limit_under_rational_substitution(step, case) {
        bump(&stats.degree_limit);
        return Ok(());
    }
    if step.verdict != verdict {
        return Err(fail(format!(
            "expected {}, got {}\n[{}]\n{text}\n{}",
            verdict.as_str(),
            step.verdict.as_str(),
            case.law,
            describe(step)
        )));
    }
    let separates = if step.relation.rel() == Some(Rel::Ne) {
        verdict == Verdict::Verified
    } else {
        matches!(verdict, Verdict::Refuted | Verdict::Erratum)
    };
    if separates {
        let Some(w) = step.witness.as_ref() else {
            return Err(fail(format!("no witness:\n{text}\n{}", describe(step))));
        };
        if let Err(msg) = check_witness(case, w, step.relation.rel() == Some(Rel::Sim), stats) {
            return Err(fail(format!(
                "bad witness: {msg}\n[{}]\n{text}\n{}",
                case.law,
                describe(step)
            )));
        }
    }
    Ok(())
}

/// EXCLUSION: a step that ends in "the computation exceeds the work limit" is an honest
/// `error` (a resource limit, not a wrong verdict) and is counted, not asserted; the tests
/// assert that such steps stay rare. Two ways to reach it: a large instance (the budget is
/// weighted by coefficient size, so a cube of a quaternion with 128-bit entries is enough),
/// and a chain `claim A = B erratum "…" = C`, where the budget is per statement: the refuted
/// step `B` and its search for the usual slips can use it up, and the true step `C` then
/// errs although it verifies within budget on its own. Remove the chain case once the budget
/// is per step. In such a chain, when a `with` line replaces every component of a unit
/// quaternion, the check that the replacement keeps the constraint meets the exhausted budget
/// first and reports only "the substitution for the components of q cannot be evaluated",
/// dropping the cause; that message is counted here too.
fn out_of_budget(step: &StepTrace) -> bool {
    step.verdict == Verdict::Error
        && (step.message.contains("exceeds the work limit")
            || step
                .message
                .contains("substitution for the components of q cannot be evaluated"))
}

/// EXCLUSION (to be removed once the engine is fixed): with the unit quaternion `q` replaced
/// by a rational parametrisation of the sphere in a `with` line, a product of five factors
/// already ends in "a degree exceeds the limit of 127", though the degrees involved are small
/// (the minimal case is the ignored test `a_rational_substitution_keeps_degrees_small`).
fn degree_limit_under_rational_substitution(step: &StepTrace, case: &Case) -> bool {
    step.verdict == Verdict::Error
        && step.message.contains("a degree exceeds the limit")
        && case.with_substs().iter().any(|(t, _)| *t == "q_w")
}

/// At most one step in fifty may end out of budget or be excluded.
fn assert_rarely_out_of_budget(stats: &WitnessStats) {
    assert!(
        stats.out_of_budget.get() + stats.degree_limit.get() <= stats.steps.get() / 50,
        "{} of {} steps ran out of the work budget and {} were excluded",
        stats.out_of_budget.get(),
        stats.steps.get(),
        stats.degree_limit.get()
    );
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/soundness.txt",
        ))),
        // A slow case is not shrunk for ever.
        max_shrink_time: 120_000,
        ..Config::default()
    }
}

// ---------------------------------------------------------------------------------------------
// The properties.
// ---------------------------------------------------------------------------------------------

/// Cases per property; `QUATLAB_SOUNDNESS_CASES=5000 cargo test --release --test soundness`
/// runs a longer campaign.
fn cases() -> u32 {
    std::env::var("QUATLAB_SOUNDNESS_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(256)
}

/// The depth of the random sub-expressions the laws are applied to.
const DEPTH: usize = 2;

#[test]
fn true_identities_are_verified() {
    let checked = Cell::new(0usize);
    let undefined = Cell::new(0usize);
    let stats = WitnessStats::default();
    let mut runner = TestRunner::new(config(cases()));
    let result = runner.run(&true_case(), |case| {
        // Our own arithmetic must agree that the law holds: a failure here is a bug in this
        // file, not in the engine.
        match ground_truth(&case) {
            Some(t) => assert!(
                t.eq,
                "the law does not hold in our own arithmetic:\n{case:?}"
            ),
            None => {
                // A sub-expression that vanishes identically under `inverse` or `⁻¹`, or a
                // side condition that the assumptions make zero: the claim is undefined.
                undefined.set(undefined.get() + 1);
                return Ok(());
            }
        }
        let neg_rhs = case.with_sides(case.lhs.clone(), neg(case.rhs.clone()));
        let text = format!(
            "{}{}{}{}{}{}",
            case.header(&[&case.lhs, &case.rhs]),
            case.claim("="),
            case.claim(case.style.ne()),
            case.claim("~"),
            neg_rhs.claim("~"),
            case.chain(&case.lhs, &[("=", &case.rhs, Some("it holds"))]),
        );
        let steps = engine_steps(&text, 5)?;
        expect(&steps[0], Verdict::Verified, &case, &text, &stats)?;
        expect(&steps[1], Verdict::Refuted, &case, &text, &stats)?;
        expect(&steps[2], Verdict::Verified, &case, &text, &stats)?;
        expect(&steps[3], Verdict::Verified, &neg_rhs, &text, &stats)?;
        expect(&steps[4], Verdict::ErratumHolds, &case, &text, &stats)?;
        checked.set(checked.get() + 1);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    eprintln!(
        "true identities: {} checked, {} undefined; {} steps, {} out of budget, {} over the \
         degree limit under a rational substitution",
        checked.get(),
        undefined.get(),
        stats.steps.get(),
        stats.out_of_budget.get(),
        stats.degree_limit.get(),
    );
    assert_rarely_out_of_budget(&stats);
    assert!(
        checked.get() >= cases() as usize * 9 / 10,
        "only {} of {} cases checked",
        checked.get(),
        cases()
    );
}

#[test]
fn false_identities_are_refuted_with_separating_witnesses() {
    let checked = Cell::new(0usize);
    let sim_checked = Cell::new(0usize);
    let skipped = Cell::new(0usize);
    let undefined = Cell::new(0usize);
    let stats = WitnessStats::default();
    let mut runner = TestRunner::new(config(cases()));
    let result = runner.run(&mutated_case(), |(original, mutations)| {
        // The ground truth of a mutated claim, by our own arithmetic: if the sides differ at
        // some random point the claim is certainly false; if they agree at 20 random points it
        // is probably true (swapping a scalar factor, negating a zero, mutating a factor of
        // `a · (a × b)`, …) and the next candidate mutation is tried; when none is false, the
        // case is skipped.
        if ground_truth(&original).is_none() {
            // The law's instance is undefined (see `true_identities_are_verified`).
            undefined.set(undefined.get() + 1);
            return Ok(());
        }
        let mut found = None;
        for m in &mutations {
            let (case, what) = apply(&original, m);
            match ground_truth(&case) {
                Some(t) if !t.eq => {
                    found = Some((case, what, m.0, t));
                    break;
                }
                Some(_) => skipped.set(skipped.get() + 1),
                None => undefined.set(undefined.get() + 1),
            }
        }
        let Some((case, what, left, truth)) = found else {
            return Ok(());
        };
        // The chain `claim A = B erratum = C`: A = C is the law, B the mutated side.
        let (a, b, c) = if left {
            (&original.rhs, &case.lhs, &original.lhs)
        } else {
            (&original.lhs, &case.rhs, &original.rhs)
        };
        let erratum = case.with_sides(a.clone(), b.clone());
        let text = format!(
            "{}{}{}{}{}",
            case.header(&[&case.lhs, &case.rhs, &original.lhs, &original.rhs]),
            case.claim("="),
            case.claim(case.style.ne()),
            case.claim("~"),
            case.chain(a, &[("=", b, Some(what)), ("=", c, None)]),
        );
        let steps = engine_steps(&text, 5)?;
        expect(&steps[0], Verdict::Refuted, &case, &text, &stats)?;
        expect(&steps[1], Verdict::Verified, &case, &text, &stats)?;
        match truth.sim {
            Some(true) => expect(&steps[2], Verdict::Verified, &case, &text, &stats)?,
            Some(false) => {
                expect(&steps[2], Verdict::Refuted, &case, &text, &stats)?;
                sim_checked.set(sim_checked.get() + 1);
            }
            None => {}
        }
        expect(&steps[3], Verdict::Erratum, &erratum, &text, &stats)?;
        expect(&steps[4], Verdict::Verified, &original, &text, &stats)?;
        let across =
            steps[4].against_line == steps[3].against_line && steps[4].across == [steps[3].line];
        if !out_of_budget(&steps[3]) && !out_of_budget(&steps[4]) && !across {
            return Err(fail(format!(
                "the step after the erratum is not checked across it:\n{text}\n{}",
                describe(&steps[4])
            )));
        }
        checked.set(checked.get() + 1);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    eprintln!(
        "false identities: {} checked ({} also refuted up to sign); mutations skipped: {} \
         probably true, {} undefined",
        checked.get(),
        sim_checked.get(),
        skipped.get(),
        undefined.get(),
    );
    eprintln!(
        "{} steps, {} out of budget, {} over the degree limit under a rational substitution; \
         witnesses: {} checked, {} completed on a sphere ({} irrationally), {} with two unit \
         constraints; {} reported values compared, {} not rational",
        stats.steps.get(),
        stats.out_of_budget.get(),
        stats.degree_limit.get(),
        stats.checked.get(),
        stats.completed_on_sphere.get(),
        stats.irrational.get(),
        stats.two_spheres.get(),
        stats.values_compared.get(),
        stats.values_unparsed.get(),
    );
    assert_rarely_out_of_budget(&stats);
    assert!(
        checked.get() >= cases() as usize * 3 / 4,
        "only {} of {} mutated cases were false and checked",
        checked.get(),
        cases()
    );
    assert!(
        sim_checked.get() >= checked.get() / 2,
        "too few `~` refutations checked"
    );
    assert!(
        stats.values_compared.get() >= 3 * stats.checked.get(),
        "too few reported values compared"
    );
}

// ---------------------------------------------------------------------------------------------
// The witness check itself can fail.
// ---------------------------------------------------------------------------------------------

fn fixed_case(assumes: Vec<Assume>, lhs: E, rhs: E) -> Case {
    Case {
        law: "fixed",
        assumes,
        lhs,
        rhs,
        style: Style::default(),
        decoy: false,
        lets_first: false,
        with: 0,
        seed: 1,
    }
}

fn witness(point: &[(&str, &str)], lhs: &str, rhs: &str, residual: &str) -> Witness {
    Witness {
        point: point
            .iter()
            .map(|(n, v)| (n.to_string(), v.to_string()))
            .collect(),
        lhs: lhs.into(),
        rhs: rhs.into(),
        residual: residual.into(),
        angles: Vec::new(),
        exact_point: Default::default(),
        math: Default::default(),
    }
}

#[test]
fn the_witness_check_rejects_bad_witnesses() {
    let stats = WitnessStats::default();
    let p = || E::Sym("p", Kind::Q);
    let q = || E::Sym("q", Kind::Q);
    let doubled = fixed_case(vec![], p(), mul(int(2), p()));
    let full = [("p_x", "1"), ("p_y", "0"), ("p_z", "0"), ("p_w", "0")];
    let good = witness(&full, "(1, 0, 0, 0)", "(2, 0, 0, 0)", "(-1, 0, 0, 0)");
    assert_eq!(check_witness(&doubled, &good, false, &stats), Ok(()));

    // The sides are equal at p = 0.
    let zero = [("p_x", "0"), ("p_y", "0"), ("p_z", "0"), ("p_w", "0")];
    let equal = witness(&zero, "(0, 0, 0, 0)", "(0, 0, 0, 0)", "(0, 0, 0, 0)");
    assert!(check_witness(&doubled, &equal, false, &stats).is_err());

    // A reported value that is not the value there.
    let wrong = witness(&full, "(1, 0, 0, 0)", "(3, 0, 0, 0)", "(-2, 0, 0, 0)");
    assert!(check_witness(&doubled, &wrong, false, &stats).is_err());

    // Off the unit sphere, and on it.
    let unit = fixed_case(vec![Assume::Unit("q")], mul(q(), conj(q())), int(2));
    let off = witness(
        &[("q_x", "1"), ("q_y", "1")],
        "(0, 0, 0, 1)",
        "(0, 0, 0, 2)",
        "(0, 0, 0, -1)",
    );
    assert!(check_witness(&unit, &off, false, &stats).is_err());
    let on = witness(&[], "(0, 0, 0, 1)", "(0, 0, 0, 2)", "(0, 0, 0, -1)");
    assert_eq!(check_witness(&unit, &on, false, &stats), Ok(()));
    let all_four = [("q_x", "0"), ("q_y", "3/5"), ("q_z", "0"), ("q_w", "1/5")];
    let short = witness(&all_four, "(0, 0, 0, 1)", "(0, 0, 0, 2)", "(0, 0, 0, -1)");
    assert!(check_witness(&unit, &short, false, &stats).is_err());

    // A side condition violated at the witness.
    let a = || E::Sym("a", Kind::S);
    let divided = fixed_case(vec![Assume::NonZero(a())], div(p(), a()), p());
    let at_zero = [
        ("a", "0"),
        ("p_x", "1"),
        ("p_y", "0"),
        ("p_z", "0"),
        ("p_w", "0"),
    ];
    let bad = witness(&at_zero, "(1, 0, 0, 0)", "(1, 0, 0, 0)", "(0, 0, 0, 0)");
    assert!(check_witness(&divided, &bad, false, &stats).is_err());

    // A substituted component with another value.
    let pure = fixed_case(vec![Assume::Subst("p_w", int(0))], p(), mul(int(2), p()));
    let unpure = witness(&full, "(1, 0, 0, 0)", "(2, 0, 0, 0)", "(-1, 0, 0, 0)");
    assert_eq!(check_witness(&pure, &unpure, false, &stats), Ok(()));
    let one = [("p_x", "1"), ("p_y", "0"), ("p_z", "0"), ("p_w", "1")];
    let unpure = witness(&one, "(1, 0, 0, 1)", "(2, 0, 0, 2)", "(-1, 0, 0, -1)");
    assert!(check_witness(&pure, &unpure, false, &stats).is_err());

    // For `~`, a point where lhs = -rhs does not separate.
    let negated = fixed_case(vec![], p(), neg(p()));
    let sim = witness(
        &full,
        "(1, 0, 0, 0)",
        "(-1, 0, 0, 0)",
        "(2, 0, 0, 0); lhs + rhs = (0, 0, 0, 0)",
    );
    assert!(check_witness(&negated, &sim, true, &stats).is_err());
}

#[test]
fn the_unit_constraint_example_has_a_good_witness() {
    // `q q* = 2` under `|q| = 1`: the witness names no symbol (nothing matters), and every
    // completion on the sphere separates the sides.
    let q = || E::Sym("q", Kind::Q);
    let case = fixed_case(vec![Assume::Unit("q")], mul(q(), conj(q())), int(2));
    let text = format!("{}{}", case.header(&[]), case.claim("="));
    let steps = engine_steps(&text, 1).expect("one step");
    let stats = WitnessStats::default();
    expect(&steps[0], Verdict::Refuted, &case, &text, &stats).expect("a good witness");
    assert_eq!(stats.checked.get(), 1);
    assert_eq!(stats.completed_on_sphere.get(), 1);
}

/// A true step after an expensive erratum in the same chain. The work budget is per statement,
/// so the refuted step and its search for the usual slips use it up and the true step ends in
/// "the computation exceeds the work limit", although `claim A = C` alone verifies in a
/// fraction of a second. Un-ignore once the budget is per step.
#[test]
#[ignore = "the work budget is shared by the steps of a chain"]
fn a_true_step_after_an_expensive_erratum_is_verified() {
    let x = "((p p) (q^3 (u v)))";
    let text = format!(
        "quaternion p, q\nvector u, v\nscalar a\n\
         claim (|{x}|² |((a - v_y^3) (p + v))|²)\n\
         \x20 = |({x} ((a - v_y^3) (-p + v)))|² erratum \"a flipped sign\"\n\
         \x20 = |({x} ((a - v_y^3) (p + v)))|²\n"
    );
    let trace = check_source("chain.proof", &text);
    let verdicts: Vec<Verdict> = trace.steps().map(|s| s.verdict).collect();
    assert_eq!(verdicts, [Verdict::Erratum, Verdict::Verified], "{text}");
}

/// A product of five factors with the unit quaternion replaced by a rational point of the
/// sphere: both sides are the same expression, of small degree, yet the step ends in "a degree
/// exceeds the limit of 127" (with four factors, or `q q q q q q q q`, it verifies). The unit
/// constraint plays no part. Un-ignore once fractions keep their degrees down.
#[test]
#[ignore = "fractions under a rational substitution exceed the degree limit"]
fn a_rational_substitution_keeps_degrees_small() {
    let text = "quaternion q\nvector u\nscalar a, beta\n\
                claim q (q + u) q q q\n\
                \x20 with q_v = ([2 a, 2 β, 0] / (1 + a^2 + β^2)), \
                q_w = ((1 - a^2 - β^2) / (1 + a^2 + β^2))\n\
                \x20 = q (q + u) q q q\n";
    let trace = check_source("degree.proof", text);
    let verdicts: Vec<Verdict> = trace.steps().map(|s| s.verdict).collect();
    assert_eq!(verdicts, [Verdict::Verified], "{text}");
}

/// The same shared budget seen through a `with` line that replaces the unit quaternion `q` by
/// a rational point of the sphere: after the expensive erratum, the true last step ends in
/// "the substitution for the components of q cannot be evaluated" — the check that the
/// replacement keeps `|q| = 1` meets the exhausted budget, and the message drops that cause.
/// `claim C … = A` alone verifies. Un-ignore once the budget is per step.
#[test]
#[ignore = "the work budget is shared by the steps of a chain, and the message hides it"]
fn a_unit_substitution_after_an_expensive_erratum_is_checked() {
    let with = "  with q_v = ([(2 a), (2 beta), 0] / (1 + (a^2 + beta^2))), \
                q_w = ((1 - (a^2 + beta^2)) / (1 + (a^2 + beta^2)))";
    let x = "((0, a, beta, beta) + [a, a, beta])";
    let text = format!(
        "quaternion p, q\nscalar a, beta\nassume |q| = 1\n\
         claim ‖({x} ((q + p) (beta, a, a, q_x)))‖²\n{with}\n\
         \x20 = (‖{x}‖² ‖((q + p) ((2 beta), a, a, q_x))‖²) erratum \"a changed coefficient\"\n\
         \x20 = (‖{x}‖² ‖((q + p) (beta, a, a, q_x))‖²)\n"
    );
    let trace = check_source("chain.proof", &text);
    let verdicts: Vec<Verdict> = trace.steps().map(|s| s.verdict).collect();
    assert_eq!(verdicts, [Verdict::Erratum, Verdict::Verified], "{text}");
}
