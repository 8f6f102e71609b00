//! Normal forms of the structural decision: sums of terms, each a rational coefficient times a
//! commutative monomial of scalar atoms times a word of non-commuting letters (quaternions,
//! vectors as pure quaternions, rotation matrices of quaternions). Products are flat: a word is
//! a sequence, so associativity is built in. Every operation here is an identity of the real
//! quaternion (or 3×3 matrix) algebra, listed in [`super::law::Law`] and proven by expansion
//! in the tests, and each application is counted.

use super::law::{Law, Tally};
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use std::collections::BTreeMap;

/// A commuting scalar factor.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Atom {
    /// A free scalar, or a component of a free vector or quaternion (`a`, `q_w`).
    Sym(String),
    /// A scalar-valued expression taken as a whole (`cos(θ/2)`), keyed by its source form.
    Opaque(String),
    /// `|x|` of a free quaternion or vector letter `x` (its square is `x x*`).
    Norm(String),
}

/// A non-commuting factor.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Letter {
    /// A free quaternion, or its conjugate.
    Quat {
        /// The quaternion's name.
        name: String,
        /// Whether it is conjugated.
        conj: bool,
    },
    /// A free vector, as the pure quaternion `(v, 0)` (its conjugate is `-v`).
    Vector {
        /// The vector's name (`v`, or a vector part `q_v`).
        name: String,
    },
    /// `matrix(q)` of a free quaternion, or its transpose `matrix(q)ᵀ = matrix(q*)`.
    Matrix {
        /// The quaternion's name.
        name: String,
        /// Whether it is transposed.
        transposed: bool,
    },
}

/// A monomial of atoms with nonzero exponents, sorted.
pub type Mono = BTreeMap<Atom, i64>;
/// A word of letters.
type Word = Vec<Letter>;

/// A sum of terms `coefficient · monomial · word`, no coefficient zero.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Poly {
    /// The terms, keyed by monomial and word.
    pub terms: BTreeMap<(Mono, Word), BigRational>,
}

/// The rewriter's state: the unit letters, the laws applied so far, the work left and the
/// letters divided by (each a side condition `|x|² ≠ 0`, or `|x| ≠ 0`).
pub struct Rewriter {
    /// The names of the letters with `|x| = 1` in force.
    pub units: Vec<String>,
    /// The laws applied, with their counts.
    pub tally: Tally,
    /// Work units left; a pass that spends them declines.
    pub fuel: u64,
    /// Letters whose squared norm was divided by (`q⁻¹ = q*/|q|²`, an even power of `|q|`).
    pub divided: Vec<String>,
    /// Letters whose norm was divided by an odd power of it (`p / |p|`).
    pub divided_norm: Vec<String>,
}

impl Poly {
    /// The names the terms read: the free scalars and components, the letters (also under a
    /// norm or a matrix), and the keys of the opaque atoms, each once.
    pub fn reads(&self) -> (Vec<String>, Vec<String>) {
        let (mut names, mut opaque) = (Vec::new(), Vec::new());
        let add = |list: &mut Vec<String>, n: &str| {
            if !list.iter().any(|m| m == n) {
                list.push(n.to_string());
            }
        };
        for (m, w) in self.terms.keys() {
            for a in m.keys() {
                match a {
                    Atom::Sym(n) | Atom::Norm(n) => add(&mut names, n),
                    Atom::Opaque(k) => add(&mut opaque, k),
                }
            }
            for l in w {
                match l {
                    Letter::Quat { name, .. }
                    | Letter::Vector { name }
                    | Letter::Matrix { name, .. } => add(&mut names, name),
                }
            }
        }
        (names, opaque)
    }
}

/// The pass gives up (it decides nothing).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Decline;

impl Rewriter {
    /// A rewriter with `fuel` work units and the unit letters `units`.
    pub fn new(units: Vec<String>, fuel: u64) -> Rewriter {
        Rewriter {
            units,
            tally: Tally::default(),
            fuel,
            divided: Vec::new(),
            divided_norm: Vec::new(),
        }
    }

    /// Spends `n` work units.
    pub fn spend(&mut self, n: u64) -> Result<(), Decline> {
        if self.fuel < n {
            self.fuel = 0;
            return Err(Decline);
        }
        self.fuel -= n;
        Ok(())
    }

    fn is_unit(&self, name: &str) -> bool {
        self.units.iter().any(|u| u == name)
    }

    /// `m · |name|^e`, where a unit letter's norm is 1.
    fn mul_norm(&mut self, m: &mut Mono, name: &str, e: i64) {
        if self.is_unit(name) {
            self.tally.add(Law::Unit, 1);
            return;
        }
        add_exp(m, Atom::Norm(name.to_string()), e);
    }

    /// The product of two words, with the cancellations at the junction (`q q* = |q|²`,
    /// `v v = -|v|²`, `matrix(q)ᵀ matrix(q) = I` for a unit `q`): the word and the scalar
    /// factor (sign and monomial) that the cancellations give.
    fn join(&mut self, a: &Word, b: &Word) -> (Word, bool, Mono) {
        let mut w = a.clone();
        let mut m = Mono::new();
        let mut negate = false;
        for l in b {
            let cancel = match (w.last(), l) {
                (Some(Letter::Quat { name: x, conj: c }), Letter::Quat { name: y, conj: d })
                    if x == y && c != d =>
                {
                    Some((x.clone(), false, Law::NormConj))
                }
                (Some(Letter::Vector { name: x }), Letter::Vector { name: y }) if x == y => {
                    Some((x.clone(), true, Law::VectorSquare))
                }
                (
                    Some(Letter::Matrix {
                        name: x,
                        transposed: s,
                    }),
                    Letter::Matrix {
                        name: y,
                        transposed: t,
                    },
                ) if x == y && s != t && self.is_unit(x) => {
                    // Orthogonal: no norm factor (the letter is a unit).
                    w.pop();
                    self.tally.add(Law::Orthogonal, 1);
                    continue;
                }
                _ => None,
            };
            match cancel {
                Some((name, neg, law)) => {
                    w.pop();
                    self.tally.add(law, 1);
                    negate ^= neg;
                    self.mul_norm(&mut m, &name, 2);
                }
                None => w.push(l.clone()),
            }
        }
        (w, negate, m)
    }

    /// `a b`; `scalars` counts the scalar factors moved past letters (they commute).
    pub fn mul(&mut self, a: &Poly, b: &Poly) -> Result<Poly, Decline> {
        let mut out = Poly::default();
        self.spend((a.terms.len() * b.terms.len()) as u64)?;
        for ((ma, wa), ca) in &a.terms {
            for ((mb, wb), cb) in &b.terms {
                if !wa.is_empty() && (!mb.is_empty() || !cb.is_one()) {
                    self.tally.add(Law::ScalarsCommute, 1);
                }
                let (w, neg, mut m) = self.join(wa, wb);
                for (x, e) in ma.iter().chain(mb.iter()) {
                    add_exp(&mut m, x.clone(), *e);
                }
                self.spend(w.len() as u64 + 1)?;
                let c = ca * cb;
                out.add_term(m, w, if neg { -c } else { c });
            }
        }
        Ok(out)
    }

    /// The conjugate of a quaternion (or vector, or scalar) normal form.
    pub fn conj(&mut self, a: &Poly) -> Result<Poly, Decline> {
        if a.terms.len() > 1 {
            self.tally.add(Law::ConjSum, a.terms.len() as u64 - 1);
        }
        let mut out = Poly::default();
        for ((m, w), c) in &a.terms {
            self.spend(w.len() as u64 + 1)?;
            if w.len() > 1 {
                self.tally.add(Law::ConjProduct, w.len() as u64 - 1);
            }
            if !w.is_empty() && (!m.is_empty() || !c.is_one()) {
                self.tally.add(Law::ConjScalar, 1);
            }
            let mut neg = false;
            let mut r = Word::with_capacity(w.len());
            for l in w.iter().rev() {
                r.push(match l {
                    Letter::Quat { name, conj } => {
                        if *conj {
                            self.tally.add(Law::ConjConj, 1);
                        }
                        Letter::Quat {
                            name: name.clone(),
                            conj: !conj,
                        }
                    }
                    Letter::Vector { name } => {
                        self.tally.add(Law::ConjVector, 1);
                        neg = !neg;
                        Letter::Vector { name: name.clone() }
                    }
                    Letter::Matrix { .. } => return Err(Decline),
                });
            }
            out.add_term(m.clone(), r, if neg { -c.clone() } else { c.clone() });
        }
        Ok(out)
    }

    /// The transpose of a matrix normal form (products reverse).
    pub fn transpose(&mut self, a: &Poly) -> Result<Poly, Decline> {
        let mut out = Poly::default();
        for ((m, w), c) in &a.terms {
            self.spend(w.len() as u64 + 1)?;
            if w.len() > 1 {
                self.tally.add(Law::TransposeProduct, w.len() as u64 - 1);
            }
            let mut r = Word::with_capacity(w.len());
            for l in w.iter().rev() {
                match l {
                    Letter::Matrix { name, transposed } => r.push(Letter::Matrix {
                        name: name.clone(),
                        transposed: !transposed,
                    }),
                    _ => return Err(Decline),
                }
            }
            out.add_term(m.clone(), r, c.clone());
        }
        Ok(out)
    }

    /// The inverse of a single term whose monomial is made of norms only (`(p q)⁻¹ = q⁻¹ p⁻¹`,
    /// `q⁻¹ = q*/|q|²`, `v⁻¹ = -v/|v|²`); every letter inverted is a side condition.
    pub fn inverse(&mut self, a: &Poly) -> Result<Poly, Decline> {
        let ((m, w), c) = single(a).ok_or(Decline)?;
        if c.is_zero() || m.keys().any(|x| !matches!(x, Atom::Norm(_))) {
            return Err(Decline);
        }
        self.spend(w.len() as u64 + 1)?;
        for (x, e) in m {
            if let (Atom::Norm(n), true) = (x, *e > 0) {
                let list = if e % 2 == 1 {
                    &mut self.divided_norm
                } else {
                    &mut self.divided
                };
                if !list.iter().any(|d| d == n) {
                    list.push(n.clone());
                }
            }
        }
        let mut mono: Mono = m.iter().map(|(x, e)| (x.clone(), -e)).collect();
        if w.len() > 1 {
            self.tally.add(Law::InverseProduct, w.len() as u64 - 1);
        }
        let mut neg = false;
        let mut r = Word::with_capacity(w.len());
        for l in w.iter().rev() {
            match l {
                Letter::Quat { name, conj } => {
                    self.tally.add(Law::InverseConj, 1);
                    self.divide_by(&mut mono, name);
                    r.push(Letter::Quat {
                        name: name.clone(),
                        conj: !conj,
                    });
                }
                Letter::Vector { name } => {
                    self.tally.add(Law::InverseConj, 1);
                    neg = !neg;
                    self.divide_by(&mut mono, name);
                    r.push(Letter::Vector { name: name.clone() });
                }
                Letter::Matrix { .. } => return Err(Decline),
            }
        }
        let mut out = Poly::default();
        let c = c.recip();
        out.add_term(mono, r, if neg { -c } else { c });
        Ok(out)
    }

    fn divide_by(&mut self, m: &mut Mono, name: &str) {
        if !self.is_unit(name) && !self.divided.iter().any(|d| d == name) {
            self.divided.push(name.to_string());
        }
        self.mul_norm(m, name, -2);
    }

    /// `|a|` of a single term: `|c| · |m| · Π |letter|` (`|p q| = |p| |q|`, `|q*| = |q|`).
    pub fn norm(&mut self, a: &Poly, squared: bool) -> Result<Poly, Decline> {
        let Some(((m, w), c)) = single(a) else {
            if squared && a.terms.keys().all(|(_, w)| w.is_empty()) {
                // A scalar sum: its square.
                return self.mul(a, a);
            }
            return Err(Decline);
        };
        let k = if squared { 2 } else { 1 };
        let mut mono = Mono::new();
        for (x, e) in m {
            let nonneg = matches!(x, Atom::Norm(_)) || e % 2 == 0;
            if !squared && !nonneg {
                return Err(Decline);
            }
            add_exp(&mut mono, x.clone(), e * k);
        }
        self.spend(w.len() as u64 + 1)?;
        if w.len() > 1 {
            self.tally.add(
                if squared {
                    Law::NormSquaredProduct
                } else {
                    Law::NormProduct
                },
                w.len() as u64 - 1,
            );
        }
        for l in w {
            match l {
                Letter::Quat { name, conj } => {
                    if *conj {
                        self.tally.add(Law::NormConjugate, 1);
                    }
                    self.mul_norm(&mut mono, name, k);
                }
                Letter::Vector { name } => self.mul_norm(&mut mono, name, k),
                Letter::Matrix { .. } => return Err(Decline),
            }
        }
        let c = if squared { c * c } else { c.abs() };
        let mut out = Poly::default();
        out.add_term(mono, Word::new(), c);
        Ok(out)
    }

    /// `matrix(±w)` of a word of unit quaternions: `Π matrix(letter)` (`matrix(p q) =
    /// matrix(p) matrix(q)` for unit quaternions, `matrix(q*) = matrix(q)ᵀ`, `matrix(-q) =
    /// matrix(q)`).
    pub fn matrix(&mut self, a: &Poly) -> Result<Poly, Decline> {
        let ((m, w), c) = single(a).ok_or(Decline)?;
        if !m.is_empty() || w.is_empty() || !(c.is_one() || (-c).is_one()) {
            return Err(Decline);
        }
        self.spend(w.len() as u64 + 1)?;
        let mut r = Word::with_capacity(w.len());
        for l in w {
            match l {
                Letter::Quat { name, conj } => {
                    // A single letter needs no unit constraint; a product does.
                    if w.len() > 1 && !self.is_unit(name) {
                        return Err(Decline);
                    }
                    if *conj {
                        self.tally.add(Law::MatrixConj, 1);
                    }
                    r.push(Letter::Matrix {
                        name: name.clone(),
                        transposed: *conj,
                    });
                }
                _ => return Err(Decline),
            }
        }
        if w.len() > 1 {
            self.tally.add(Law::MatrixProduct, w.len() as u64 - 1);
        }
        if !c.is_one() {
            self.tally.add(Law::MatrixNeg, 1);
        }
        let mut out = Poly::default();
        out.add_term(Mono::new(), r, BigRational::one());
        Ok(out)
    }
}

fn single(a: &Poly) -> Option<((&Mono, &Word), &BigRational)> {
    if a.terms.len() != 1 {
        return None;
    }
    a.terms.iter().next().map(|((m, w), c)| ((m, w), c))
}

fn add_exp(m: &mut Mono, x: Atom, e: i64) {
    let v = m.entry(x.clone()).or_insert(0);
    *v += e;
    if *v == 0 {
        m.remove(&x);
    }
}

impl Poly {
    /// The constant `c`.
    pub fn constant(c: BigRational) -> Poly {
        let mut p = Poly::default();
        p.add_term(Mono::new(), Word::new(), c);
        p
    }

    /// One atom.
    pub fn atom(x: Atom) -> Poly {
        let mut m = Mono::new();
        m.insert(x, 1);
        let mut p = Poly::default();
        p.add_term(m, Word::new(), BigRational::one());
        p
    }

    /// One letter.
    pub fn letter(l: Letter) -> Poly {
        let mut p = Poly::default();
        p.add_term(Mono::new(), vec![l], BigRational::one());
        p
    }

    /// Adds `c · m · w`.
    fn add_term(&mut self, m: Mono, w: Word, c: BigRational) {
        if c.is_zero() {
            return;
        }
        let key = (m, w);
        let sum = match self.terms.remove(&key) {
            Some(old) => old + c,
            None => c,
        };
        if !sum.is_zero() {
            self.terms.insert(key, sum);
        }
    }

    /// `self + k · other`.
    pub fn add_scaled(&mut self, other: &Poly, k: &BigRational) {
        for ((m, w), c) in &other.terms {
            self.add_term(m.clone(), w.clone(), c * k);
        }
    }
}
